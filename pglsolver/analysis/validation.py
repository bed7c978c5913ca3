"""The labelled validation set of the classifier: solver runs, invariance copies, evaluation.

Solver members (:func:`pglsolver.analysis.validation_runs.catalogue`) are final fields of runs
in every region of Fig. phase, at points of the paper and of the density model; they are
computed once by ``scripts/make_validation_set.py``, labelled by looking at their pictures, and
stored compressed in ``pglsolver/data/validation.nc`` with their part (held_out / tuning /
ambiguous). :func:`evaluation_parts` adds random invariance copies of the held-out runs and
held-out synthetic members (:mod:`pglsolver.analysis.synthetic`); every part is evaluated on
its own. The picture of the set: :func:`pglsolver.figures.validation.gallery`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from pglsolver.analysis.classify import ClassifierSettings, Label, classify, theory_point
from pglsolver.analysis.patterns import class_names, flag_attrs, flag_table, pattern_code
from pglsolver.analysis.synthetic import Member, synthetic_members
from pglsolver.analysis.validation_runs import catalogue, split
from pglsolver.io import CONVENTIONS, history_line, read_psi, write_atomic
from pglsolver.numerics.models import DEFAULT_MODEL

DATA_PATH = Path(__file__).resolve().parents[1] / "data" / "validation.nc"

#: The mesh of the stored fields (coarser runs are resampled spectrally, exactly).
STORE_N = 128
#: int16 packing of the stored fields: |psi| must stay below 32767 * PACK_SCALE.
PACK_SCALE = 1e-4
#: Per-member parameters stored with the fields (NaN / "" where a model has no such parameter).
_NUM_KEYS = ("omega", "gamma", "b", "eps", "q", "r0", "zeta", "rho0", "beta", "t_reached")
_STR_KEYS = ("model", "w_norm", "init", "status")


def _load_stored(path: Path) -> dict[str, tuple[np.ndarray, tuple[float, float], dict]]:
    """The fields and run attributes of the members already in the data file, by name."""
    out: dict[str, tuple[np.ndarray, tuple[float, float], dict]] = {}
    for m in solver_members(path):
        out[m.name] = (m.psi, m.box, m.attrs)
    return out


def store_solver_members(runs_dir: str | Path, path: str | Path = DATA_PATH) -> Path:
    """Write every member of :func:`pglsolver.analysis.validation_runs.catalogue` into the data
    file, with its eye label, group and part (:func:`~pglsolver.analysis.validation_runs.split`).

    A member's run file is ``runs_dir/<name>.nc``; a member without one keeps the field already
    stored in ``path``. Fields are resampled to STORE_N, packed as int16 (scale PACK_SCALE) and
    zlib-compressed (a few MB for ~100 members).
    """
    cat = catalogue()
    parts = split([(n, i.label, i.ambiguous) for n, i in cat.items()])
    old = _load_stored(Path(path))
    rows = []
    for name, info in cat.items():
        f = Path(runs_dir) / f"{name}.nc"
        if f.exists():
            ds, psi, box = read_psi(f)
            attrs = dict(ds.attrs)
        elif name in old:
            psi, box, attrs = old[name]
        else:
            continue
        if psi.shape[0] > STORE_N or psi.shape[1] > STORE_N:
            raise ValueError(f"{name}: mesh {psi.shape} is finer than STORE_N={STORE_N}")
        psi = resample(psi, STORE_N) if psi.shape != (STORE_N, STORE_N) else psi
        if np.abs(psi).max() >= 32767 * PACK_SCALE:
            raise ValueError(f"{name}: max |psi| = {np.abs(psi).max():.3g} too large to pack")
        rows.append((name, info, parts[name], psi, box, attrs))
    n = len(rows)
    arr = np.stack([r[3] for r in rows])
    data = {
        "psi_re": (("member", "y", "x"), arr.real, {"long_name": "Re psi", "units": "1"}),
        "psi_im": (("member", "y", "x"), arr.imag, {"long_name": "Im psi", "units": "1"}),
        "Lx": ("member", [r[4][0] for r in rows], {"long_name": "box size in x", "units": "1"}),
        "Ly": ("member", [r[4][1] for r in rows], {"long_name": "box size in y", "units": "1"}),
        "label": ("member", np.array([pattern_code(r[1].label) for r in rows], np.int8),
                  {**flag_attrs(), "long_name": "pattern class given by eye"}),
        "ambiguous": ("member", np.array([r[1].ambiguous for r in rows], np.int8),
                      {"long_name": "eye label is a convention (roll/domain crossover)"}),
    }  # fmt: skip
    for key, values in (("name", [r[0] for r in rows]), ("group", [r[1].group for r in rows]),
                        ("region", [r[1].note for r in rows]), ("part", [r[2] for r in rows])):
        data[key] = ("member", np.array(values, dtype=object), {"long_name": key})  # fmt: skip
    for key in _NUM_KEYS:
        vals = [float(r[5].get(key, np.nan)) for r in rows]
        data[key] = ("member", np.array(vals), {"long_name": f"run parameter {key}"})
    for key in _STR_KEYS:
        vals = [str(r[5].get(key, DEFAULT_MODEL if key == "model" else "")) for r in rows]
        data[key] = ("member", np.array(vals, dtype=object), {"long_name": f"run {key}"})
    ds = xr.Dataset(data, coords={"member": np.arange(n)})
    ds.attrs = {
        "Conventions": CONVENTIONS,
        "title": "pglsolver classifier validation set: labelled solver runs",
        "history": history_line("scripts/make_validation_set.py store"),
        "comment": "labels given by a person looking at the pictures (docs/validation_gallery.png);"
                   " part: held_out / tuning / ambiguous by validation_runs.split",
    }  # fmt: skip
    pack = {"dtype": "int16", "scale_factor": PACK_SCALE, "_FillValue": np.int16(-32768),
            "zlib": True, "complevel": 9}  # fmt: skip
    return write_atomic(ds, path, encoding={"psi_re": pack, "psi_im": pack})


def solver_members(path: str | Path = DATA_PATH) -> list[Member]:
    """The labelled solver runs of the stored set (empty list if the file is missing).

    ``attrs`` holds the run parameters, ``part`` (held_out / tuning / ambiguous; absent in a file
    written before version 2), ``group`` and ``region``.
    """
    path = Path(path)
    if not path.exists():
        return []
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    keys = [k for k in (*_NUM_KEYS, *_STR_KEYS, "region", "part", "group") if k in ds]
    names = flag_table(ds.label.attrs, f"{path}: label")  # the file's own table
    out = []
    for i in range(ds.sizes["member"]):
        psi = ds.psi_re.values[i] + 1j * ds.psi_im.values[i]
        attrs = {k: ds[k].values[i].item() for k in keys}
        label = names[int(ds.label.values[i])]
        box = (float(ds.Lx.values[i]), float(ds.Ly.values[i]))
        out.append(Member(str(ds.name.values[i]), label, psi, box, "solver", attrs))
    return out


def resample(psi: np.ndarray, n: int) -> np.ndarray:
    """Spectral (Fourier) resampling of a periodic field onto an n × n mesh."""
    ny, nx = psi.shape
    f = np.fft.fftshift(np.fft.fft2(psi))
    out = np.zeros((n, n), complex)
    m = min(n, ny, nx)
    cy, cx, co = ny // 2, nx // 2, n // 2
    out[co - m // 2 : co - m // 2 + m, co - m // 2 : co - m // 2 + m] = f[
        cy - m // 2 : cy - m // 2 + m, cx - m // 2 : cx - m // 2 + m
    ]
    return np.fft.ifft2(np.fft.ifftshift(out)) * (n * n) / (ny * nx)


def invariance_copies(m: Member, rng: np.random.Generator, n_copies: int = 6) -> list[Member]:
    """Copies of a solver member: translated, mirrored, rotated by 90°, ψ → -ψ, 5 % noise,
    resampled to another mesh — each copy a random combination of these."""
    out = []
    amp = float(np.sqrt(np.mean(np.abs(m.psi) ** 2)))
    for j in range(n_copies):
        psi = np.roll(m.psi, tuple(rng.integers(0, m.psi.shape[0], 2)), axis=(0, 1))
        box = m.box
        if rng.uniform() < 0.5:
            psi = psi[:, ::-1]
        if rng.uniform() < 0.5:
            psi, box = psi.T, (box[1], box[0])
        if rng.uniform() < 0.5:
            psi = -psi
        n = int(rng.choice([64, 96, 128, 192, 256]))
        if box[0] / n > 2.5:
            n = 128
        psi = resample(psi, n) if n != psi.shape[0] else psi
        if rng.uniform() < 0.7:
            psi = psi + 0.05 * amp * (rng.standard_normal(psi.shape)
                                      + 1j * rng.standard_normal(psi.shape))  # fmt: skip
        out.append(Member(f"{m.name}_copy{j}", m.label, psi, box, "solver-copy", m.attrs))
    return out


#: The parts of :func:`evaluation_parts`, in the order ``pgl classify --evaluate`` prints them.
PARTS = ("held_out", "tuning", "ambiguous", "copies", "synthetic")


def evaluation_parts(
    n_synthetic: int = 10, synthetic_seed: int = 1, copies: int = 6, path: str | Path = DATA_PATH
) -> dict[str, list[Member]]:
    """The evaluation set by part: the stored solver runs split into held_out / tuning /
    ambiguous (:func:`pglsolver.analysis.validation_runs.split`), ``copies`` random invariance
    copies of each held-out run, and synthetic members of ``synthetic_seed`` (≠ 0, the seed the
    field-only rules were developed on)."""
    rng = np.random.default_rng(4242)
    parts: dict[str, list[Member]] = {k: [] for k in PARTS}
    for m in solver_members(path):
        part = str(m.attrs.get("part", "held_out"))
        parts[part].append(m)
        if part == "held_out":
            parts["copies"].extend(invariance_copies(m, rng, copies))
    parts["synthetic"] = list(synthetic_members(n_synthetic, seed=synthetic_seed))
    return parts


def validation_members(
    n_synthetic: int = 10, synthetic_seed: int = 1, copies: int = 6, path: str | Path = DATA_PATH
) -> list[Member]:
    """All members of :func:`evaluation_parts` in one list."""
    parts = evaluation_parts(n_synthetic, synthetic_seed, copies, path)
    return [m for k in PARTS for m in parts[k]]


def classify_member(m: Member, settings: ClassifierSettings | None = None) -> Label:
    """Classify a member, with the run's ω, γ, b where it is a plain eq1 run (theory_point)."""
    point = theory_point(m.attrs)
    if point is None:
        return classify(m.psi, m.box, settings=settings)
    omega, gamma, b = point
    return classify(m.psi, m.box, omega=omega, gamma=gamma, b=b, settings=settings)


@dataclass
class Evaluation:
    """Accuracy and confusion matrix of the classifier on a set of members."""

    classes: list[str]
    matrix: np.ndarray  # [true, predicted]
    wrong: list[tuple[str, str, str]]
    confidence: list[float] = field(default_factory=list)

    @property
    def accuracy(self) -> float:
        return float(np.trace(self.matrix) / max(self.matrix.sum(), 1))

    def recall(self) -> dict[str, float]:
        rows = self.matrix.sum(axis=1)
        return {c: float(self.matrix[i, i] / rows[i]) for i, c in enumerate(self.classes)
                if rows[i] > 0}  # fmt: skip

    def table(self) -> str:
        """The confusion matrix as text (rows: true class, columns: predicted)."""
        short = [c[:6] for c in self.classes]
        lines = ["true \\ predicted".ljust(22) + " ".join(s.rjust(6) for s in short) + "  recall"]
        rec = self.recall()
        for i, c in enumerate(self.classes):
            if self.matrix[i].sum() == 0:
                continue
            row = " ".join(f"{v:6d}" for v in self.matrix[i])
            lines.append(f"{c:22s}{row}  {rec[c]:.3f}")
        return "\n".join(lines)


def evaluate(members: list[Member], settings: ClassifierSettings | None = None) -> Evaluation:
    """Classify every member and compare with its label (a row and a column per class)."""
    classes = list(class_names())
    mat = np.zeros((len(classes), len(classes)), int)
    wrong, conf = [], []
    for m in members:
        lab = classify_member(m, settings)
        mat[classes.index(m.label), classes.index(lab.pattern)] += 1
        conf.append(lab.confidence)
        if lab.pattern != m.label:
            wrong.append((m.name, m.label, lab.pattern))
    return Evaluation(classes, mat, wrong, conf)
