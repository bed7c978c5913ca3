"""Synthetic fields of every pattern class, built analytically (the classifier's test patterns).

Copies that are translated, rotated by arbitrary angles, mirrored, sign-flipped, noisy or
sampled on another mesh (:class:`Transform`) are exact fields of the same pattern, not
interpolated pixel images. Periodic patterns use wavevectors on the box's reciprocal lattice
(snapped to the nearest lattice vector after rotation), so every member is a smooth periodic
field.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from pglsolver.analysis.patterns import class_names, pattern_code
from pglsolver.analysis.spectrum import gradient_periodic


@dataclass(frozen=True)
class Transform:
    """A symmetry operation or perturbation applied analytically to a synthetic pattern.

    ``angle`` (rad) rotates the wavevectors (periodic patterns; others rotate by the nearest
    multiple of 90°), ``shift`` translates (physical lengths, with wrap-around), ``mirror``
    reflects x → -x, ``flip`` maps ψ → -ψ, ``noise`` adds complex white noise of that fraction
    of the pattern amplitude, ``n`` and ``length`` set mesh and box size.
    """

    n: int = 128
    length: float = 100.0
    angle: float = 0.0
    shift: tuple[float, float] = (0.0, 0.0)
    mirror: bool = False
    flip: bool = False
    noise: float = 0.0


@dataclass
class Member:
    """One labelled field of the validation set."""

    name: str
    label: str
    psi: np.ndarray
    box: tuple[float, float]
    source: str = "synthetic"
    attrs: dict = field(default_factory=dict)


def _coords(t: Transform) -> tuple[np.ndarray, np.ndarray]:
    x = np.arange(t.n) * (t.length / t.n)
    X, Y = np.meshgrid(x, x)
    X = (X - t.shift[0]) % t.length
    Y = (Y - t.shift[1]) % t.length
    if t.mirror:
        X = (-X) % t.length
    return X, Y


def _lattice(k: np.ndarray, length: float) -> np.ndarray:
    """Nearest wavevector of the box's reciprocal lattice (keeps the field periodic)."""
    dk = 2 * np.pi / length
    return np.round(np.asarray(k) / dk) * dk


def _rot(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def _waves(X, Y, ks, phases) -> list[np.ndarray]:
    return [np.cos(k[0] * X + k[1] * Y + p) for k, p in zip(ks, phases, strict=True)]


def _quarter_turns(X, Y, t: Transform) -> tuple[np.ndarray, np.ndarray]:
    """Non-periodic-lattice patterns rotate by the nearest multiple of 90°."""
    q = int(np.round(t.angle / (np.pi / 2))) % 4
    for _ in range(q):
        X, Y = Y, (-X) % t.length
    return X, Y


def _random_field(X, Y, k0: float, rng: np.random.Generator, L: float, nmodes: int = 40):
    """Sum of plane waves with |k| ≈ k0 and random directions/phases (isotropic ring)."""
    g = np.zeros_like(X)
    for _ in range(nmodes):
        phi = rng.uniform(0, 2 * np.pi)
        kk = k0 * rng.uniform(0.85, 1.15)
        k = _lattice([kk * np.cos(phi), kk * np.sin(phi)], L)
        if not np.any(k):
            continue
        g += np.cos(k[0] * X + k[1] * Y + rng.uniform(0, 2 * np.pi))
    return g


def _distance(f: np.ndarray, L: float) -> np.ndarray:
    """Approximate signed distance to the zero line of a smooth periodic ``f``: f / |∇f|."""
    g = np.hypot(*gradient_periodic(f, (L, L)))
    return f / np.maximum(g, 1e-6 * g.max())


@dataclass
class Draw:
    """The mesh and the draws every synthetic pattern starts from, in this order.

    ``X``, ``Y``: the mesh after the transform's shift and mirror; ``L``: the box side;
    ``amp``: the amplitude, the scale of the transform's noise too (the generator of a
    near-zero field lowers it); ``k0``: a wavenumber (wavelength 7–12); ``R``: the rotation of
    the wavevectors; ``phases``: three phases. ``rng`` draws the pattern's further parameters;
    ``t`` and ``seed`` are the transform and the pattern's seed.
    """

    rng: np.random.Generator
    t: Transform
    seed: int
    X: np.ndarray
    Y: np.ndarray
    L: float
    amp: float
    k0: float
    R: np.ndarray
    phases: np.ndarray


#: A generator: ``(A, B)`` of ψ = e^{iθ0}(A + iB) from the draws (B None: 0.1 A).
SyntheticGenerator = Callable[[Draw], tuple[np.ndarray, "np.ndarray | None"]]
#: Class name -> the generator of its synthetic fields (:func:`synthetic_pattern`).
SYNTHETIC_PATTERNS: dict[str, SyntheticGenerator] = {}


def synthetic_pattern(name: str) -> Callable[[SyntheticGenerator], SyntheticGenerator]:
    """Decorator: the function makes the synthetic fields of the registered class ``name``
    (:data:`SYNTHETIC_PATTERNS`; ValueError for a class that is not registered)."""
    pattern_code(name)

    def add(fn: SyntheticGenerator) -> SyntheticGenerator:
        SYNTHETIC_PATTERNS[name] = fn
        return fn

    return add


@synthetic_pattern("none")
def _none(d: Draw) -> tuple[np.ndarray, None]:
    d.amp = 1e-3
    return np.zeros_like(d.X), None


@synthetic_pattern("flat")
def _flat(d: Draw) -> tuple[np.ndarray, None]:
    return d.amp * np.ones_like(d.X), None


@synthetic_pattern("stripes")
def _stripes(d: Draw) -> tuple[np.ndarray, None]:
    k = _lattice(d.R @ [d.k0, 0.0], d.L)
    sat = d.rng.uniform(0.2, 2.0)
    c = _waves(d.X, d.Y, [k], d.phases[:1])[0]
    if d.rng.uniform() < 0.5:
        return d.amp * np.tanh(sat * c) / np.tanh(sat), None  # stripes about psi = 0
    return d.amp * (1 + d.rng.uniform(0.2, 0.5) * c), None  # stripes on a flat state


def _hexagonal(d: Draw) -> tuple[list[np.ndarray], list[float]]:
    """The three wavevectors of a hexagonal lattice (on the box's lattice) and their phases."""
    k1 = _lattice(d.R @ [d.k0, 0.0], d.L)
    k2 = _lattice(d.R @ [d.k0 * np.cos(2 * np.pi / 3), d.k0 * np.sin(2 * np.pi / 3)], d.L)
    ph = d.phases
    return [k1, k2, -k1 - k2], [ph[0], ph[1], -ph[0] - ph[1]]


@synthetic_pattern("hexagons")
def _hexagons(d: Draw) -> tuple[np.ndarray, None]:
    ks, ph = _hexagonal(d)
    up = 1.0 if d.rng.uniform() < 0.5 else -1.0
    return d.amp * (1 + up * d.rng.uniform(0.12, 0.3) * sum(_waves(d.X, d.Y, ks, ph))), None


@synthetic_pattern("squares")
def _squares(d: Draw) -> tuple[np.ndarray, None]:
    k1 = _lattice(d.R @ [d.k0, 0.0], d.L)
    k2 = np.array([-k1[1], k1[0]])
    return d.amp * 0.5 * sum(_waves(d.X, d.Y, [k1, k2], d.phases[:2])), None


def _walls(d: Draw, decorated: bool) -> tuple[np.ndarray, None]:
    """Domains of the two phases: an (undulating) interface pair across the box or a round
    domain; ``decorated``: saturated, steep undulations."""
    X, Y = _quarter_turns(d.X, d.Y, d.t)
    L, rng = d.L, d.rng
    w = rng.uniform(1.0, 2.0)
    variant = 0 if decorated else int(rng.integers(0, 3))
    if variant == 2:  # a round domain of the other phase
        r0 = rng.uniform(0.15, 0.3) * L
        dx = (X - L / 2 + L / 2) % L - L / 2
        dy = (Y - L / 2 + L / 2) % L - L / 2
        return d.amp * np.tanh((np.hypot(dx, dy) - r0) / w), None
    # two interfaces across the box, straight, bent or undulating
    if decorated:
        m = int(rng.integers(max(2, round(L / 25)), max(3, round(L / 10)) + 1))
        u = rng.uniform(0.2, 0.4) * L / m  # saturated, steep undulations
    else:
        m, u = 1, (0.0 if variant == 0 else rng.uniform(0.02, 0.06) * L)
    f = np.cos(2 * np.pi * (X - u * np.sin(2 * np.pi * m * Y / L + d.phases[0])) / L
               + d.phases[1])  # fmt: skip
    return d.amp * np.tanh(_distance(f, L) / w), None


@synthetic_pattern("interface")
def _interface(d: Draw) -> tuple[np.ndarray, None]:
    return _walls(d, decorated=False)


@synthetic_pattern("decorated_interface")
def _decorated_interface(d: Draw) -> tuple[np.ndarray, None]:
    return _walls(d, decorated=True)


@synthetic_pattern("labyrinth")
def _labyrinth(d: Draw) -> tuple[np.ndarray, None]:
    X, Y = _quarter_turns(d.X, d.Y, d.t)
    lam = d.rng.uniform(10.0, 18.0)
    g = _random_field(X, Y, 2 * np.pi / lam, np.random.default_rng(d.seed + 1000), d.L)
    return d.amp * np.tanh(g / (d.rng.uniform(0.25, 1.0) * g.std())), None


@synthetic_pattern("super_oscillons")
def _super_oscillons(d: Draw) -> tuple[np.ndarray, np.ndarray]:
    X, Y = _quarter_turns(d.X, d.Y, d.t)
    L, rng, amp = d.L, d.rng, d.amp
    nspot = int(rng.integers(1, 5))
    rs = rng.uniform(2.5, 4.0)
    A = amp * np.ones_like(X)
    B = np.zeros_like(X)
    centres: list[tuple[float, float]] = []
    while len(centres) < nspot:
        c = rng.uniform(0, L, 2)
        if all(np.hypot(*(((c - q) + L / 2) % L - L / 2)) > 6 * rs for q in centres):
            centres.append((c[0], c[1]))
    for cx, cy in centres:
        dx = (X - cx + L / 2) % L - L / 2
        dy = (Y - cy + L / 2) % L - L / 2
        r = np.hypot(dx, dy)
        A += amp * (-2.0 * np.exp(-((r / rs) ** 2)) + 0.25 * np.exp(-((r / (2.5 * rs)) ** 2))
                    * np.cos(1.2 * r / rs))  # fmt: skip
        B += 0.3 * amp * np.exp(-((r / rs) ** 2))
    return A, B


@synthetic_pattern("mixed")
def _mixed(d: Draw) -> tuple[np.ndarray, None]:
    ks, ph = _hexagonal(d)
    a1 = d.rng.uniform(0.15, 0.3)
    hexa = a1 * sum(_waves(d.X, d.Y, ks, ph))
    stri = 2 * a1 * _waves(d.X, d.Y, ks[:1], ph[:1])[0]
    Xq, _ = _quarter_turns(d.X, d.Y, d.t)
    win = 0.5 * (1 + np.tanh(np.cos(2 * np.pi * Xq / d.L) / 0.15))
    return d.amp * (1 + win * hexa + (1 - win) * stri), None


def synthetic(kind: str, t: Transform | None = None, seed: int = 0) -> tuple[np.ndarray, tuple]:
    """A synthetic field of class ``kind`` under transform ``t``; returns (ψ, box).

    ``seed`` draws the pattern's own parameters (wavelength, amplitudes, orientation, ...); the
    transform acts on top, so members with one seed and different transforms are copies of one
    pattern. The class's generator (:data:`SYNTHETIC_PATTERNS`) makes the field from the
    :class:`Draw`.
    """
    if kind not in SYNTHETIC_PATTERNS:
        raise ValueError(f"kind={kind!r}: no synthetic pattern of that class")
    t = t or Transform()
    rng = np.random.default_rng(seed)
    X, Y = _coords(t)
    amp = rng.uniform(0.6, 1.4)
    theta0 = rng.uniform(-0.6, 0.6)
    k0 = 2 * np.pi / rng.uniform(7.0, 12.0)
    R = _rot(rng.uniform(0, 2 * np.pi) + t.angle)
    d = Draw(rng, t, seed, X, Y, t.length, amp, k0, R, rng.uniform(0, 2 * np.pi, 3))
    A, B = SYNTHETIC_PATTERNS[kind](d)
    if B is None:
        B = 0.1 * A
    psi = np.exp(1j * theta0) * (A + 1j * B)
    if t.flip:
        psi = -psi
    if t.noise:
        nrng = np.random.default_rng(seed + 7919 * (1 + int(t.noise * 1e3)))
        psi = psi + t.noise * d.amp * (
            nrng.standard_normal(psi.shape) + 1j * nrng.standard_normal(psi.shape)
        )
    return psi, (t.length, t.length)


def random_transform(rng: np.random.Generator) -> Transform:
    """A random combination of the invariances the classifier must respect."""
    n = int(rng.choice([64, 96, 128, 192, 256, 384, 512]))
    length = float(rng.choice([80.0, 100.0, 128.0, 160.0]))
    if length / n > 1.6:
        n = int(2 ** np.ceil(np.log2(length / 1.6)))
    return Transform(
        n=n,
        length=length,
        angle=float(rng.uniform(0, 2 * np.pi)),
        shift=(float(rng.uniform(0, length)), float(rng.uniform(0, length))),
        mirror=bool(rng.uniform() < 0.5),
        flip=bool(rng.uniform() < 0.5),
        noise=float(rng.choice([0.0, 0.05])),
    )


def synthetic_members(
    n_per_class: int, seed: int = 0, classes: tuple[str, ...] | None = None
) -> Iterator[Member]:
    """``n_per_class`` synthetic members of each of ``classes`` (default: every pattern class,
    :func:`~pglsolver.analysis.patterns.class_names`) with random transforms.

    Seeds of different ``seed`` values do not overlap, so ``seed=0`` (tuning) and ``seed=1``
    (held out) are independent sets of patterns.
    """
    rng = np.random.default_rng(10_000 + seed)
    for ci, kind in enumerate(class_names() if classes is None else classes):
        for j in range(n_per_class):
            s = 1_000_000 * (seed + 1) + 1000 * ci + j
            t = random_transform(rng)
            psi, box = synthetic(kind, t, seed=s)
            yield Member(f"syn_{kind}_{seed}_{j}", kind, psi, box, "synthetic", {"seed": s})
