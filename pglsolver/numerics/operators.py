"""The linear operators of the steppers: block diagonal in components, diagonal in k.

:class:`BlockOperator` applies per-k real (m × m) blocks (m ≤ 2) to a float view of a spectrum,
pairwise and in cache-sized row chunks (:func:`row_chunks`), or with the compiled kernels of
:mod:`pglsolver.numerics.kernels`. Used by :mod:`pglsolver.numerics.steppers`.
"""

from __future__ import annotations

import numpy as np

#: doubles in one row chunk of one coefficient plane (128 KiB): a chunk's operands and work
#: arrays then stay in the L2 cache between its passes (measured best at N = 128 to 512)
CHUNK_DOUBLES = 16384


def row_chunks(ny: int, width: int) -> list[slice]:
    """Row slices of a (…, ny, width) float spectrum: equal chunks, each nearest
    :data:`CHUNK_DOUBLES` a plane (one chunk up to 1.5 × that)."""
    n = min(ny, max(1, round(ny * width / CHUNK_DOUBLES)))
    rows = -(-ny // n)
    return [slice(a, min(a + rows, ny)) for a in range(0, ny, rows)]


class BlockOperator:
    """A linear operator, block diagonal in components, diagonal in k, real coefficients.

    Coefficients are stored repeated twice along the last axis, so they multiply the float view
    of a complex spectrum (real × real instead of complex × complex). A 2×2 block acts on
    adjacent components as a pair: its diagonal (C00, C11) and off-diagonal (C01, C10) are
    views of the stored block, the latter multiplying the pair with its components swapped, so
    each product is one numpy pass over both components. The passes run chunk by chunk of rows
    (:func:`row_chunks`), which keeps each chunk in cache between passes. Every sum is formed in
    the same order as component by component, so the results are the same bit for bit.

    With compiled kernels (``kern``) each block is kept once per mode instead, as planes
    (m·m, Ny, Nkx) (:attr:`planes`), and each product is one compiled pass
    (:mod:`pglsolver.numerics.kernels._compiled`). Coefficients are rounded to ``dtype``.
    """

    def __init__(
        self,
        blocks: list[tuple[tuple[int, ...], np.ndarray]],
        inverse: np.ndarray,
        dtype: np.dtype | type = np.float64,
        kern=None,
    ):
        self.kern = kern
        self.blocks = []
        #: compiled path: per block (first component, m, planes (m·m, Ny, Nkx))
        self.planes: list[tuple[int, int, np.ndarray]] = []
        self.chunks = row_chunks(inverse.shape[0], 2 * inverse.shape[1])
        #: per block: (first component, [per chunk: coefficient views]); 1×1: (C,), 2×2: (D, O)
        self._parts: list[tuple[int, list[tuple[np.ndarray, ...]]]] = []
        for idx, C in blocks:
            if len(idx) == 2 and idx[1] != idx[0] + 1:
                raise ValueError(f"a 2x2 block must act on adjacent components, not {idx}")
            full = C[inverse]  # (Ny, Nkx, m, m)
            if kern is not None:
                m = len(idx)
                planes = np.moveaxis(full, (-2, -1), (0, 1)).reshape(m * m, *inverse.shape)
                self.planes.append((idx[0], m, np.ascontiguousarray(planes, dtype=dtype)))
                continue
            full = np.repeat(np.moveaxis(full, (-2, -1), (0, 1)), 2, axis=-1)
            full = np.ascontiguousarray(full, dtype=dtype)
            self.blocks.append((idx, full))
            if len(idx) == 1:
                views = [(full[0, 0, r],) for r in self.chunks]
            else:
                planes = full.reshape(4, *full.shape[2:])  # C00, C01, C10, C11
                diag, off = planes[::3], planes[1:3]  # (C00, C11), (C01, C10)
                views = [(diag[:, r], off[:, r]) for r in self.chunks]
            self._parts.append((idx[0], views))

    def double(self) -> None:
        """Multiply every coefficient by 2 in place (exact: a power of two)."""
        for _, C in self.blocks:
            C *= 2
        for _, _, P in self.planes:
            P *= 2

    def apply(
        self,
        x: np.ndarray,
        out: np.ndarray,
        tmp: np.ndarray,
        accumulate: bool = False,
        base: np.ndarray | None = None,
    ) -> None:
        """out ← C x, out += C x (``accumulate``) or out ← base + C x, on float views
        (ncomp, Ny, 2 Nkx); ``out`` may be ``x`` when neither accumulating nor given ``base``;
        ``tmp``: work array (4, rows, 2 Nkx), rows ≥ the longest of :attr:`chunks`."""
        add = accumulate or base is not None
        src = out if base is None else base
        if self.kern is not None:
            for i, m, P in self.planes:
                op = self.kern.op2 if m == 2 else self.kern.op1
                op(P, x[i : i + m], out[i : i + m], src[i : i + m], add)
            return
        for i, views in self._parts:
            for r, cv in zip(self.chunks, views, strict=True):
                n = r.stop - r.start
                if len(cv) == 1:  # 1×1 block
                    if add:
                        np.multiply(cv[0], x[i, r], out=tmp[0, :n])
                        np.add(src[i, r], tmp[0, :n], out=out[i, r])
                    else:
                        np.multiply(cv[0], x[i, r], out=out[i, r])
                    continue
                diag, off = cv
                xp, op = x[i : i + 2, r], out[i : i + 2, r]
                ta, tb = tmp[:2, :n], tmp[2:, :n]
                np.multiply(off, xp[::-1], out=tb)  # first: op may be xp
                if add:
                    np.multiply(diag, xp, out=ta)
                    ta += tb
                    np.add(src[i : i + 2, r], ta, out=op)
                else:
                    np.multiply(diag, xp, out=op)
                    op += tb
