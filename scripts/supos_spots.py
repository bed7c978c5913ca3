"""Fig. supos (b): the effective forcing γ0 + w on the walls of the stored supos states, and
spots seeded into (a)'s final state at γ0 = 1.75, run long, their area against t.

    python scripts/supos_spots.py forcing     # seconds; needs results/paper/sequences/supos_*.nc
    python scripts/supos_spots.py spots T [i ...]  # start i of STARTS (all) to t = 5000 + T
    python scripts/supos_spots.py figure      # docs/figures/supos_b_spots.png from the runs

Walls are the pixels where the locked amplitude A = Re(ψ e^{-iθ}) (θ of the flat states,
eq1) is below half the flat amplitude R = √(s−1); w is the model's own eq. w
(pglsolver.numerics.models.pgle.PGLE.w) of the stored field. Spots are discs of the other
phase (ψ → ψ tanh((d − r)/ℓ), ℓ = √2/R) placed in the flat domains at r + 3 from the walls.
Writes results/supos_spots/*.nc and *.json and docs/figures/supos_b_spots.png.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import ndimage

from pglsolver.numerics.grid import Domain, Grid
from pglsolver.numerics.models import PGLEParams, build_model
from pglsolver.numerics.models.pgle import eq1_flat_frame

SEQ = Path("results/paper/sequences")
OUT = Path("results/supos_spots")
#: (spots, radius) of each start
STARTS = ((4, 5.0), (4, 10.0))


def _params(a) -> PGLEParams:
    return PGLEParams(omega=float(a["omega"]), gamma=float(a["gamma"]), b=float(a["b"]),
                      eps=float(a["eps"]), r0=float(a["r0"]), w_norm=str(a["w_norm"]))


def _final(ds: xr.Dataset) -> np.ndarray:
    return np.array([ds["psi_re"].values, ds["psi_im"].values])


def _locked(p: PGLEParams, X: np.ndarray) -> tuple[np.ndarray, float]:
    R, theta = eq1_flat_frame(p)
    return X[0] * math.cos(theta) + X[1] * math.sin(theta), R


def forcing() -> dict:
    """γ0 + w on the walls (mean, 10-90 % range) and γ0 + the box mean of w (the uniform
    estimate) of the final state of supos (a), (b), (c)."""
    out = {}
    for name in ("supos_a", "supos_b", "supos_c"):
        ds = xr.load_dataset(SEQ / f"{name}.nc")
        a = ds.attrs
        p = _params(a)
        grid = Grid(Domain(float(a["Lx"]), float(a["Ly"]), int(a["Nx"]), int(a["Ny"])))
        X = _final(ds)
        w = build_model("pgle", p, grid).w(X)
        A, R = _locked(p, X)
        wall = np.abs(A) < R / 2
        g = p.gamma + w[wall]
        out[name] = {"gamma0": p.gamma, "t": float(a["t_reached"]), "wall_mean": float(g.mean()),
                     "wall_p10": float(np.percentile(g, 10)),
                     "wall_p90": float(np.percentile(g, 90)),
                     "uniform": float(p.gamma + w.mean()), "wall_fraction": float(wall.mean())}
        print(name, json.dumps(out[name]))
    return out


def seed(X: np.ndarray, p: PGLEParams, L: float, n: int, r: float) -> np.ndarray:
    """``n`` spots of radius ``r`` of the other phase in the flat domains of X, centred
    r + 3 from the walls, at least 2r + 10 apart (periodic distances)."""
    A, R = _locked(p, X)
    N = A.shape[0]
    h = L / N
    dist = ndimage.distance_transform_edt(np.abs(A) >= R / 2) * h
    cand = np.argwhere(np.abs(dist - (r + 3)) < h)
    rng = np.random.default_rng(1)
    rng.shuffle(cand)
    centres: list[np.ndarray] = []
    for c in cand:
        xy = c[::-1] * h
        d = [np.linalg.norm((xy - q + L / 2) % L - L / 2) for q in centres]
        if all(dd >= 2 * r + 10 for dd in d):
            centres.append(xy)
        if len(centres) == n:
            break
    x = (np.arange(N) + 0.5) * h - h / 2
    Xm, Ym = np.meshgrid(x, x)
    f = np.ones_like(A)
    ell = math.sqrt(2) / R
    for cx, cy in centres:
        d = np.hypot((Xm - cx + L / 2) % L - L / 2, (Ym - cy + L / 2) % L - L / 2)
        f *= np.tanh((d - r) / ell)
    return X * f


def spot_areas(ds: xr.Dataset, p: PGLEParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """At each snapshot: the number and total area of the small domains (below 5 % of the
    box) of either phase: the spots, while they stay apart from the large domains."""
    L = float(ds.attrs["Lx"])
    cell = (L / ds.sizes["x"]) ** 2
    t, count, area = ds["t_snap"].values, [], []
    for i in range(t.size):
        X = np.array([ds["psi_re_snap"].values[i], ds["psi_im_snap"].values[i]])
        A, _ = _locked(p, X)
        n_i, a_i = 0, 0.0
        for mask in (A < 0, A > 0):
            lab, k = ndimage.label(mask)
            sizes = ndimage.sum(mask, lab, range(1, k + 1)) * cell
            small = sizes[sizes < 0.05 * L * L]
            n_i, a_i = n_i + small.size, a_i + float(small.sum())
        count.append(n_i)
        area.append(a_i)
    return t, np.array(count), np.array(area)


def spots(t_more: float, which: list[int]) -> None:
    from pglsolver.io import write_atomic
    from pglsolver.study.sequence import run_sequence

    OUT.mkdir(parents=True, exist_ok=True)
    base = xr.load_dataset(SEQ / "supos_a.nc")
    a = base.attrs
    p = PGLEParams(omega=1.2, gamma=1.75, b=4.0, eps=0.002, r0=40.0, w_norm="none")
    L = float(a["Lx"])
    t0 = float(a["t_reached"])
    for n, r in (STARTS[i] for i in which):
        tag = f"n{n}_r{r:g}"
        X = seed(_final(base), p, L, n, r)
        start = base.copy()
        start["psi_re"].values[...] = X[0]
        start["psi_im"].values[...] = X[1]
        init = OUT / f"start_{tag}.nc"
        write_atomic(start, init)
        times = [float(t) for t in np.arange(t0 + 250.0, t0 + t_more + 1, 250.0)]
        run = {"model": "pgle", "omega": 1.2, "gamma": 1.75, "b": 4.0, "eps": 0.002, "r0": 40.0,
               "w_norm": "none", "L": L, "N": int(a["Nx"]), "dt": 0.1, "stepper": "split",
               "init": str(init), "t_end": t_more, "seed": 1}
        ds = run_sequence(run, times, OUT / f"run_{tag}.nc", series_every=50.0)
        t, count, area = spot_areas(ds, p)
        result = {"spots": n, "radius": r, "t": t.tolist(), "count": count.tolist(),
                  "area": area.tolist(), "wall_time": float(ds.attrs["wall_time"])}
        print(tag, "area", area[0], "->", area[-1], "count", count[0], "->", count[-1],
              "wall", ds.attrs["wall_time"], flush=True)
        (OUT / f"spots_{tag}.json").write_text(json.dumps(result, indent=1))


def figure(results: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pglsolver.figures.style import provenance, save

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    for k, r in enumerate(results.values()):
        lab = f"{r['spots']} spots, radius {r['radius']:g}"
        ax.plot(r["t"], r["area"], "-o", ms=3, color=f"C{k}", label=lab)
        bx.plot(r["t"], r["count"], "-o", ms=3, color=f"C{k}", label=lab)
    ax.set_xlabel("t")
    ax.set_ylabel("area of the small domains (spots)")
    bx.set_xlabel("t")
    bx.set_ylabel("number of small domains")
    ax.legend(fontsize=8)
    fig.suptitle("Spots seeded into supos (a)'s state (t = 5000), γ0 = 1.75, ε = 0.002, "
                 "r0 = 40, L = 160, w_norm none")
    save(fig, "docs/figures/supos_b_spots.png", 90, provenance())


if __name__ == "__main__":
    if sys.argv[1] == "forcing":
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / "forcing.json").write_text(json.dumps(forcing(), indent=1))
    elif sys.argv[1] == "figure":
        figure({p.stem: json.loads(p.read_text()) for p in sorted(OUT.glob("spots_*.json"))})
    elif sys.argv[1] == "spots":
        spots(float(sys.argv[2]), [int(i) for i in sys.argv[3:]] or list(range(len(STARTS))))


def snapshots(tag: str, times: list[float]) -> None:
    """The run ``tag``'s snapshots nearest ``times`` as docs/figures/supos_b_spots_<tag>.png."""
    from pglsolver.figures.sequence import sequence_figure
    from pglsolver.figures.style import provenance

    ds = xr.load_dataset(OUT / f"run_{tag}.nc")
    idx = sorted({int(np.argmin(abs(ds["t_snap"].values - t))) for t in times})
    sub = ds.isel(t_snap=idx)
    sequence_figure(sub, f"docs/figures/supos_b_spots_{tag}.png", dpi=70, meta=provenance(),
                    title=f"Fig. supos (b) from (a)'s state with spots ({tag}), γ0 = 1.75")


if __name__ == "__main__" and sys.argv[1] == "snapshots":
    snapshots(sys.argv[2], [float(t) for t in sys.argv[3:]])
