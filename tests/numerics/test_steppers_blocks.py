"""BlockOperator: the pairwise, row-chunked products equal the component-by-component sums.

The operator promises each sum formed in the order C00 x0 + C01 x1 (then added to the target),
so the comparison is exact (bit for bit), which is what keeps a run's fields unchanged by the
way the products are laid out. Chunks are made small here, so several (and a ragged last one)
are exercised.
"""

import numpy as np
import pytest

from pglsolver.numerics import operators
from pglsolver.numerics.operators import BlockOperator, row_chunks

NY, NKX = 10, 7  # a spectrum (ncomp, 10, 7) complex, (ncomp, 10, 14) as floats


@pytest.fixture
def parts(rng, monkeypatch):
    """A 2×2 block on components (0, 1) and a 1×1 block on 2, in chunks of 4, 4 and 2 rows."""
    monkeypatch.setattr(operators, "CHUNK_DOUBLES", 47)  # 10 · 14 / 47 ≈ 3 chunks
    K = 9  # distinct k² values, scattered over the half spectrum
    inverse = rng.integers(0, K, size=(NY, NKX))
    M2, M1 = rng.standard_normal((K, 2, 2)), rng.standard_normal((K, 1, 1))
    op = BlockOperator([((0, 1), M2), ((2,), M1)], inverse)
    C = np.zeros((NY, NKX, 3, 3))  # the dense per-mode matrix, for the reference
    C[..., :2, :2], C[..., 2:, 2:] = M2[inverse], M1[inverse]
    C = np.repeat(np.moveaxis(C, (-2, -1), (0, 1)), 2, axis=-1)  # (3, 3, NY, 2 NKX)
    x, y = (rng.standard_normal((3, NY, 2 * NKX)) for _ in range(2))
    tmp = np.empty((4, max(r.stop - r.start for r in op.chunks), 2 * NKX))
    return op, C, x, y, tmp


def reference(C: np.ndarray, x: np.ndarray) -> np.ndarray:
    """C x component by component, each sum in the order C_i0 x_0 + C_i1 x_1."""
    return np.array(
        [C[0, 0] * x[0] + C[0, 1] * x[1], C[1, 1] * x[1] + C[1, 0] * x[0], C[2, 2] * x[2]]
    )


def test_chunks_cover_rows_once():
    for ny, width in [(10, 14), (12, 14), (256, 258), (7, 100000), (1000, 2)]:
        rows = np.concatenate([np.arange(ny)[r] for r in row_chunks(ny, width)])
        assert rows.tolist() == list(range(ny))


def test_parts_use_several_chunks(parts):
    op = parts[0]
    assert [r.stop - r.start for r in op.chunks] == [4, 4, 2]


def test_out_of_place_and_in_place(parts):
    op, C, x, _, tmp = parts
    want = reference(C, x)
    out = np.full_like(x, np.nan)
    op.apply(x, out, tmp)
    assert np.array_equal(out, want)
    x2 = x.copy()
    op.apply(x2, x2, tmp)  # in place, and through a second view of the same memory
    assert np.array_equal(x2, want)
    x3 = x.copy()
    op.apply(x3, x3.view(), tmp)
    assert np.array_equal(x3, want)


def test_accumulate_and_base(parts):
    op, C, x, y, tmp = parts
    want = y + reference(C, x)
    acc = y.copy()
    op.apply(x, acc, tmp, accumulate=True)
    assert np.array_equal(acc, want)
    out = np.full_like(x, np.nan)
    op.apply(x, out, tmp, base=y)
    assert np.array_equal(out, want)
    assert not np.array_equal(want, reference(C, x))  # y did count


def test_non_adjacent_pair_refused(rng):
    inverse = np.zeros((4, 3), dtype=int)
    with pytest.raises(ValueError, match=r"adjacent components, not \(0, 2\)"):
        BlockOperator([((0, 2), rng.standard_normal((1, 2, 2)))], inverse)
