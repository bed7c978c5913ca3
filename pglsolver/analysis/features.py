"""Features of a final field ψ on a periodic box, for the pattern classifier.

Everything is periodic (the box is a torus) and uses physical lengths, so the features do not
depend on the mesh, on a translation or on the sign of ψ. :func:`extract_features` computes
them all for one field, as a flat ``dict[str, float]`` (names and units: :data:`FEATURE_INFO`),
in named steps: the axis θ (:func:`estimate_theta`), the phase-locked part A, the structure
factor (:mod:`pglsolver.analysis.spectrum`), the phases and their topology on the torus
(:mod:`pglsolver.analysis.topology`), interfaces, spots, stripe coherence and the local fold.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np
import scipy.fft as sfft

from pglsolver.analysis.amplitude import AMPLITUDE_INFO, still_plateaus, swing_and_plateaus
from pglsolver.analysis.settings import ClassifierSettings
from pglsolver.analysis.spectrum import (
    Peaks,
    gradient_periodic,
    k_squared,
    local_fold,
    orientational_order,
    peak_angles,
    smooth_periodic,
    spectral_peaks,
    structure_factor,
)
from pglsolver.analysis.topology import euler_number, interface_length, periodic_label

#: long_name and units of every feature that :func:`extract_features` returns.
FEATURE_INFO: dict[str, tuple[str, str]] = {
    "mean_abs2": ("spatial mean of |psi|^2", "1"),
    "var_abs2": ("spatial variance of |psi|^2", "1"),
    "theta": ("phase of the phase-locked axis: A = Re(psi exp(-i theta))", "rad"),
    "axis_coherence": ("|<psi^2>| / <|psi|^2>: how well psi lies on one axis", "1"),
    "a_sat": ("saturated amplitude of A (99th percentile of |A|, smoothed)", "1"),
    "modulation": ("std of smoothed A relative to a_sat", "1"),
    "k_dom": ("dominant wavenumber of the structure factor", "1/length"),
    "k_mean": ("power-weighted mean wavenumber of the structure factor", "1/length"),
    "n_peaks": ("number of structure-factor peaks on the dominant ring", "1"),
    "peak_angle": ("angle of the strongest peak, modulo 360/n_peaks", "degree"),
    "peak_min_separation": ("smallest angle between neighbouring peaks", "degree"),
    "concentration": ("fraction of ring power in the (<= 6) strongest peaks", "1"),
    "psi2": ("orientational order |<exp(2 i phi_k)>| on the dominant ring", "1"),
    "psi4": ("orientational order |<exp(4 i phi_k)>| on the dominant ring", "1"),
    "psi6": ("orientational order |<exp(6 i phi_k)>| on the dominant ring", "1"),
    "frac_plus": ("area fraction of the + phase (A > 0)", "1"),
    "frac_minus": ("area fraction of the - phase (A < 0)", "1"),
    "frac_minor": ("area fraction of the minority phase", "1"),
    "n_domains": ("connected domains of both phases on the torus", "1"),
    "n_domains_minor": ("connected domains of the minority phase on the torus", "1"),
    "euler_minor": ("Euler characteristic of the minority phase on the torus", "1"),
    "interface_length": ("length of the A = 0 line per area", "1/length"),
    "wall_width": ("width of the walls: area with |A| < a_sat/2 per interface length", "length"),
    "plateau_fraction": ("area fraction where |A| > 0.8 a_sat", "1"),
    "undulation_amp": ("rms distance of the interface from its coarse-grained line", "length"),
    "coarse_contrast": ("mean |A/a_sat| after coarse-graining: large domains keep it near 1", "1"),
    "length_ratio": ("interface length / coarse-grained interface length", "1"),
    "n_spots": ("localised spots deviating from the background, on the torus", "1"),
    "spot_area": ("area fraction of the spots", "1"),
    "quiet_fraction": ("area fraction where |psi_s| < quiet_level max |psi_s|", "1"),
    "converged": ("1 if the run's status is ok, 0 if provisional / not_converged", "1"),
    "hex_skewness": ("skewness of A (>0: up hexagons / spots, <0: down)", "1"),
    "stripe_coherence": ("local alignment of grad A (structure tensor): 1 stripes, 0 cells", "1"),
    "local_fold_main": ("most common local number of active wave directions", "1"),
    "local_fold_other": ("area fraction of regions with another active count", "1"),
    **AMPLITUDE_INFO,
}

#: Below this axis coherence the field's own axis is noise: a known θ is taken as it is.
THETA_MIN_COHERENCE = 0.05
#: a_sat is this percentile of |A| (robust against a few overshooting cells).
A_SAT_PERCENTILE = 99
#: Walls: |A| < WALL_LEVEL a_sat; plateaus: |A| > PLATEAU_LEVEL a_sat.
WALL_LEVEL = 0.5
PLATEAU_LEVEL = 0.8
#: Width (in units of a_sat) of the weight exp(-(A/w)²/2) |∇A| that picks the interface cells.
INTERFACE_WEIGHT_WIDTH = 0.25
#: Distances to the coarse line are capped at this many coarse lengths.
MAX_DISTANCE = 3
#: length_ratio where the coarse-grained field has no line left (the domains vanished).
NO_COARSE_LINE_RATIO = 10.0
#: A spot covers at least MIN_SPOT_AREA smoothing areas smooth_length² (smaller: noise).
MIN_SPOT_AREA = 4
#: Guard of divisions by a vanishing length, gradient or standard deviation.
_TINY = 1e-12


def estimate_theta(psi: np.ndarray) -> tuple[float, float]:
    """Phase θ of the principal axis of the (Re ψ, Im ψ) cloud and its coherence.

    θ = ½ arg <ψ²> lies in (-π/2, π/2]; it is unchanged by ψ → -ψ. The coherence
    ``|<ψ²>| / <|ψ|²>`` is 1 when every value lies on one line through 0 and 0 for an isotropic
    cloud.
    """
    m2 = np.mean(psi * psi)
    p = float(np.mean(np.abs(psi) ** 2))
    coh = float(abs(m2) / p) if p > 0 else 0.0
    return float(0.5 * np.angle(m2)), coh


def phase_locked(psi: np.ndarray, theta: float) -> np.ndarray:
    """The phase-locked component A = Re(ψ e^{-iθ})."""
    return (psi * np.exp(-1j * theta)).real


def _axis(psi: np.ndarray, theta: float | None) -> tuple[float, float]:
    """θ of the field's axis, with the sign convention of a known ``theta``; its coherence."""
    th, coh = estimate_theta(psi)
    if theta is not None and np.isfinite(theta):
        d = (th - theta + np.pi / 2) % np.pi - np.pi / 2  # same axis, sign convention of theta
        th = float(theta + d) if coh > THETA_MIN_COHERENCE else float(theta)
    return th, coh


def _spectral_features(
    psi_s: np.ndarray, fpsi_s: np.ndarray, box: tuple[float, float], ring_width: float,
    peak_rel: float,
) -> tuple[Peaks, dict[str, float]]:  # fmt: skip
    """Peaks of the structure factor of the smoothed field (noise above the smoothing scale is
    filtered) and the features k_dom … psi6."""
    s = structure_factor(psi_s, spectrum=fpsi_s)
    pk = spectral_peaks(s, box, ring_width=ring_width, peak_rel=peak_rel)
    order = orientational_order(s, box, pk.ring)
    angle, sep = peak_angles(pk.kvec)
    return pk, {
        "k_dom": pk.k_dom,
        "k_mean": pk.k_mean,
        "n_peaks": float(len(pk.kvec)),
        "peak_angle": angle,
        "peak_min_separation": sep,
        "concentration": pk.concentration,
        "psi2": order[2],
        "psi4": order[4],
        "psi6": order[6],
    }


def _coarse_features(
    an: np.ndarray, fan: np.ndarray, grad: tuple[np.ndarray, np.ndarray],
    box: tuple[float, float], coarse_length: float, frac_plus: float, length: float,
) -> dict[str, float]:  # fmt: skip
    """The undulations of the normalised A (``an``, its rfft2 ``fan`` and gradient, its interface
    ``length`` per area) against the line coarse-grained over ``coarse_length``."""
    area = box[0] * box[1]
    fac = fan * np.exp(-0.5 * coarse_length**2 * k_squared(an.shape, box, True))
    ac = sfft.irfft2(fac, s=an.shape)
    feats = {"coarse_contrast": float(np.abs(ac).mean())}
    # the coarse line is the level of ac that keeps the phase areas (a smoothed disk shrinks)
    ac = ac - float(np.quantile(ac, 1.0 - frac_plus))
    gcx, gcy = gradient_periodic(ac, box, spectrum=fac)
    gc = np.hypot(gcx, gcy)
    w = np.exp(-0.5 * (an / INTERFACE_WEIGHT_WIDTH) ** 2) * np.hypot(*grad)
    wsum = float(w.sum())
    if wsum > _TINY and length * area > 1e-9:
        dist = np.minimum(np.abs(ac) / np.maximum(gc, _TINY), MAX_DISTANCE * coarse_length)
        feats["undulation_amp"] = float(np.sqrt((w * dist**2).sum() / wsum))
        lc = interface_length(ac, box)
        feats["length_ratio"] = length / lc if lc > _TINY else NO_COARSE_LINE_RATIO
    else:
        feats["undulation_amp"] = 0.0
        feats["length_ratio"] = 1.0
    return feats


def _spot_features(
    a: np.ndarray, minor: np.ndarray, scale: float, box: tuple[float, float],
    smooth_length: float, spot_threshold: float, spot_max_radius: float,
) -> dict[str, float]:  # fmt: skip
    """Localised spots: deviations from the majority phase's median level."""
    area = box[0] * box[1]
    cell = area / a.size
    bg = float(np.median(a[~minor])) if (~minor).any() else 0.0  # majority phase's level
    dev = np.abs(a - bg) > spot_threshold * scale
    lab_s, n_s = periodic_label(dev)
    if n_s:
        sizes = np.bincount(lab_s.ravel())[1:] * cell
        small = (sizes >= MIN_SPOT_AREA * smooth_length**2) & (sizes <= np.pi * spot_max_radius**2)
        n_s = int(small.sum())
        spot_area = float(sizes[small].sum() / area)
    else:
        spot_area = 0.0
    return {"n_spots": float(n_s), "spot_area": spot_area}


def _skewness(a: np.ndarray) -> float:
    """The skewness of A."""
    sd = float(a.std())
    return float(np.mean((a - a.mean()) ** 3) / sd**3) if sd > _TINY else 0.0


def _stripe_coherence(
    grad: tuple[np.ndarray, np.ndarray], box: tuple[float, float], k_dom: float
) -> float:
    """Local alignment of ∇A: its structure tensor averaged over half a wavelength π/k_dom."""
    if k_dom <= 0:
        return 0.0
    sig = np.pi / k_dom
    z = smooth_periodic((grad[0] + 1j * grad[1]) ** 2, box, sig)  # (Jxx - Jyy) + 2i Jxy
    tr = smooth_periodic(grad[0] ** 2 + grad[1] ** 2, box, sig)
    coh_map = np.abs(z) / np.maximum(tr, _TINY * max(float(tr.max()), 1e-300))
    return float((coh_map * tr).sum() / max(float(tr.sum()), 1e-300))


#: Which step (:class:`FieldFeatures`) computes each feature, in the order of the flat dict.
_STEP_OF: dict[str, str] = {
    **dict.fromkeys(("mean_abs2", "var_abs2", "theta", "axis_coherence"), "_basic"),
    **dict.fromkeys(("a_sat", "modulation", "quiet_fraction"), "_smooth"),
    **dict.fromkeys(("k_dom", "k_mean", "n_peaks", "peak_angle", "peak_min_separation",
                     "concentration", "psi2", "psi4", "psi6"), "_spectral"),
    **dict.fromkeys(("frac_plus", "frac_minus", "frac_minor"), "_fractions"),
    **dict.fromkeys(("n_domains", "n_domains_minor", "euler_minor"), "_topology"),
    **dict.fromkeys(("interface_length", "wall_width"), "_walls"),
    "plateau_fraction": "_plateaus",
    **dict.fromkeys(("coarse_contrast", "undulation_amp", "length_ratio"), "_coarse"),
    **dict.fromkeys(("n_spots", "spot_area"), "_spots"),
    "hex_skewness": "_skew",
    "stripe_coherence": "_stripes",
    **dict.fromkeys(("local_fold_main", "local_fold_other"), "_fold"),
}  # fmt: skip


#: Which maker of :class:`FieldFeatures` makes each intermediate array.
_MAKER_OF: dict[str, str] = {
    **dict.fromkeys(("_th", "_coh"), "_make_axis"),
    **dict.fromkeys(("_fpsi_s", "_psi_s", "_a", "_a_sat", "_scale"), "_make_smoothed"),
    **dict.fromkeys(("_pk", "_spectral_values"), "_make_peaks"),
    **dict.fromkeys(("_plus", "_fp", "_minor"), "_make_minor"),
    **dict.fromkeys(("_an", "_fan", "_grad"), "_make_an"),
}


class FieldFeatures(Mapping[str, float]):
    """The features of one field, each step computed when one of its features is first read.

    A read-only mapping name -> value with the keys of :func:`extract_features`, in its order;
    the rules (:func:`pglsolver.analysis.rules.decide`) read only the features their branch
    needs, so a label decided on it costs only those steps (the in-run labels of the
    label-stability stop). Every step is the code :func:`extract_features` runs, on the same
    arrays: a feature read here equals the one in the full dict bit for bit. Parameters as for
    :func:`extract_features`.
    """

    def __init__(
        self,
        psi: np.ndarray,
        box: tuple[float, float],
        *,
        theta: float | None = None,
        settings: ClassifierSettings | None = None,
        amplitude: tuple[float | None, float | None, float | None] | None = None,
    ) -> None:
        self.psi = np.asarray(psi, dtype=complex)
        self.box = box
        self.theta0 = theta
        self.st = settings or ClassifierSettings()
        #: (ω, γ, b) of the amplitude features (:mod:`pglsolver.analysis.amplitude`); None: not
        #: among the features
        self.point = amplitude
        self._steps = dict(_STEP_OF)
        if amplitude is not None:
            self._steps.update(dict.fromkeys(("a_theory", "swing_a", "plateau_a"), "_swing"))
            self._steps["still_plateau_a"] = "_still"
        self._values: dict[str, float] = {}
        self._arrays: dict[str, object] = {}

    def __getitem__(self, name: str) -> float:
        if name not in self._values:
            if name not in self._steps:
                raise KeyError(name)
            with np.errstate(all="ignore"):  # a flat or vanishing field divides by ~0
                self._values.update(getattr(self, self._steps[name])())
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._steps)

    def describes(
        self,
        psi: np.ndarray,
        box: tuple[float, float],
        theta: float | None,
        settings: ClassifierSettings,
        amplitude: tuple[float | None, float | None, float | None] | None,
    ) -> bool:
        """Whether these are the features of exactly this field, box, phase, settings and
        point: then every value computed so far is the one a new instance would compute."""
        return (
            tuple(self.box) == tuple(box) and self.theta0 == theta and self.st == settings
            and self.point == amplitude and self.psi.shape == np.shape(psi)
            and np.array_equal(self.psi, psi)
        )  # fmt: skip

    def __len__(self) -> int:
        return len(self._steps)

    def as_dict(self) -> dict[str, float]:
        """Every feature (all steps computed), in the order of :func:`extract_features` and then
        the amplitude features."""
        return {name: self[name] for name in self._steps}

    def computed(self) -> dict[str, float]:
        """The features computed so far (in the order they were)."""
        return dict(self._values)

    # intermediate arrays, each made once ------------------------------------------------------
    def _array(self, name: str) -> object:
        if name not in self._arrays:
            self._arrays.update(getattr(self, _MAKER_OF[name])())
        return self._arrays[name]

    def _make_axis(self) -> dict[str, object]:
        return dict(zip(("_th", "_coh"), _axis(self.psi, self.theta0), strict=True))

    def _make_smoothed(self) -> dict[str, object]:
        psi, box, st = self.psi, self.box, self.st
        fpsi_s = sfft.fft2(psi) * np.exp(-0.5 * st.smooth_length**2 * k_squared(psi.shape, box,
                                                                               False))  # fmt: skip
        psi_s = sfft.ifft2(fpsi_s)
        a = phase_locked(psi_s, self._array("_th"))
        a_sat = float(np.percentile(np.abs(a), A_SAT_PERCENTILE))
        scale = a_sat if a_sat > 0 else 1.0
        return {"_fpsi_s": fpsi_s, "_psi_s": psi_s, "_a": a, "_a_sat": a_sat, "_scale": scale}

    def _make_peaks(self) -> dict[str, object]:
        st = self.st
        pk, spectral = _spectral_features(self._array("_psi_s"), self._array("_fpsi_s"),
                                          self.box, st.ring_width, st.peak_rel)  # fmt: skip
        return {"_pk": pk, "_spectral_values": spectral}

    def _make_minor(self) -> dict[str, object]:
        plus = self._array("_a") > 0
        fp = float(plus.mean())
        return {"_plus": plus, "_fp": fp, "_minor": plus if fp <= 0.5 else ~plus}

    def _make_an(self) -> dict[str, object]:
        an = np.clip(self._array("_a") / self._array("_scale"), -1.0, 1.0)  # normalised A
        fan = sfft.rfft2(an)
        return {"_an": an, "_fan": fan, "_grad": gradient_periodic(an, self.box, spectrum=fan)}

    # the steps ------------------------------------------------------------------------------
    def _basic(self) -> dict[str, float]:
        abs2 = np.abs(self.psi) ** 2
        return {"mean_abs2": float(abs2.mean()), "var_abs2": float(abs2.var()),
                "theta": self._array("_th"), "axis_coherence": self._array("_coh")}  # fmt: skip

    def _smooth(self) -> dict[str, float]:
        a, scale = self._array("_a"), self._array("_scale")
        mod_s = np.abs(self._array("_psi_s"))
        return {"a_sat": self._array("_a_sat"), "modulation": float(a.std() / scale),
                "quiet_fraction": float((mod_s < self.st.quiet_level * float(mod_s.max()))
                                        .mean())}  # fmt: skip

    def _spectral(self) -> dict[str, float]:
        return dict(self._array("_spectral_values"))

    def _fractions(self) -> dict[str, float]:
        fp = self._array("_fp")
        return {"frac_plus": fp, "frac_minus": 1.0 - fp, "frac_minor": min(fp, 1.0 - fp)}

    def _topology(self) -> dict[str, float]:
        plus, fp = self._array("_plus"), self._array("_fp")
        _, n_p = periodic_label(plus)
        _, n_m = periodic_label(~plus)
        return {"n_domains": float(n_p + n_m), "n_domains_minor": float(n_p if fp <= 0.5 else n_m),
                "euler_minor": float(euler_number(self._array("_minor")))}  # fmt: skip

    def _walls(self) -> dict[str, float]:
        an = self._array("_an")
        length = interface_length(an, self.box)
        walls = float((np.abs(an) < WALL_LEVEL).mean())
        return {"interface_length": length,
                "wall_width": walls / length if length > _TINY else 0.0}  # fmt: skip

    def _plateaus(self) -> dict[str, float]:
        return {"plateau_fraction": float((np.abs(self._array("_an")) > PLATEAU_LEVEL).mean())}

    def _coarse(self) -> dict[str, float]:
        return _coarse_features(self._array("_an"), self._array("_fan"), self._array("_grad"),
                                self.box, self.st.coarse_length, self._array("_fp"),
                                self["interface_length"])  # fmt: skip

    def _spots(self) -> dict[str, float]:
        st = self.st
        return _spot_features(self._array("_a"), self._array("_minor"), self._array("_scale"),
                              self.box, st.smooth_length, st.spot_threshold,
                              st.spot_max_radius)  # fmt: skip

    def _skew(self) -> dict[str, float]:
        return {"hex_skewness": _skewness(self._array("_a"))}

    def _stripes(self) -> dict[str, float]:
        k_dom = self._array("_pk").k_dom
        return {"stripe_coherence": _stripe_coherence(self._array("_grad"), self.box, k_dom)}

    def _swing(self) -> dict[str, float]:
        omega, gamma, _ = self.point
        out = swing_and_plateaus(self.psi, omega, gamma, settings=self.st)
        del out["still_plateau_a"]
        return out

    def _still(self) -> dict[str, float]:
        omega, gamma, b = self.point
        if b is None or self["plateau_a"] != self["plateau_a"]:  # NaN: no flat state
            return {"still_plateau_a": float("nan")}
        return {"still_plateau_a": still_plateaus(self.psi, self.box, omega, gamma, b,
                                                  settings=self.st)}  # fmt: skip

    def _fold(self) -> dict[str, float]:
        pk = self._array("_pk")
        main, other = local_fold(self._array("_fpsi_s"), self.box, pk.kvec, pk.k_dom,
                                 self.st.active_level)  # fmt: skip
        return {"local_fold_main": main, "local_fold_other": other}


def extract_features(
    psi: np.ndarray,
    box: tuple[float, float],
    *,
    theta: float | None = None,
    settings: ClassifierSettings | None = None,
) -> dict[str, float]:
    """All classifier features of one field (see :data:`FEATURE_INFO` for names and units).

    Parameters
    ----------
    psi
        Complex field, shape (Ny, Nx), on a periodic box ``box = (Lx, Ly)``.
    theta
        Phase of the flat states if known; it fixes only the sign convention of A (which phase
        is "+"); the axis itself is always estimated from the field.
    settings
        The classifier's settings (default ``ClassifierSettings()``, the one set of defaults);
        the extraction reads these of its fields:

    smooth_length
        Gaussian smoothing (physical length) applied before thresholding (noise, mesh).
    coarse_length
        Coarse-graining length of the interface, against which undulations are measured.
    spot_threshold
        A spot is where the smoothed A deviates from the background by this fraction of a_sat,
    spot_max_radius
        ... in a connected region no larger than a disk of this radius (length).
    ring_width, peak_rel
        Ring and peak height of :func:`pglsolver.analysis.spectrum.spectral_peaks`.
    active_level
        Envelope level of an active direction (:func:`pglsolver.analysis.spectrum.local_fold`).
    quiet_level
        Quiet (ψ ≈ 0) where the smoothed |ψ| is below this fraction of its maximum.
    """
    return FieldFeatures(psi, box, theta=theta, settings=settings).as_dict()
