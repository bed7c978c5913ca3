"""The classifier's settings: every threshold of the decision rules, its margin width, and the
feature-extraction parameters, as named fields of one frozen :class:`ClassifierSettings`.

Each ``*_width`` is the distance from its threshold at which a rule's margin reaches 0 or 1
(:mod:`pglsolver.analysis.rules`). ``docs/classify.md`` lists where each value comes from.
The features (:func:`pglsolver.analysis.features.extract_features`,
:func:`pglsolver.analysis.amplitude.amplitude_features`) and the rules take the settings whole:
this class holds the one set of defaults. Light (numpy only), as :data:`CLASSIFIER_VERSION`,
which the workflow reads while it builds its DAG.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Version of the features and rules; stamped in every label file (``classifier_version``) so
#: that a workflow reruns classify when it changes. "2": roll vs domain by the flat-state
#: amplitude, localised states on psi = 0, converged only for status ok.
CLASSIFIER_VERSION = "2"


@dataclass(frozen=True)
class ClassifierSettings:
    """Named thresholds of the decision rules and their margin widths (lengths in model units).

    ``ClassifierSettings(**overrides)`` rejects unknown keys, non-numbers and values ≤ 0 with a
    ValueError naming the key and value: every threshold here is a positive fraction, length,
    count or amplitude, and every ``*_width`` divides a margin.
    """

    #: none: mean |psi|^2 below this
    none_abs2: float = 1e-4
    #: ... margin width in decades of mean |psi|^2
    none_abs2_width: float = 1.0
    #: flat: std(A)/a_sat below this (and no spots)
    flat_modulation: float = 0.08
    flat_modulation_width: float = 0.04
    #: a periodic pattern: ring power in the peaks at least this ...
    periodic_concentration: float = 0.7
    periodic_concentration_width: float = 0.2
    #: ... and at least this many wavelengths across the box
    min_periods: float = 2.5
    min_periods_width: float = 1.0
    #: orientational order psi_n needed for an n-fold pattern
    order_min: float = 0.6
    order_width: float = 0.3
    #: disordered stripes: local coherence of grad A at least this (below: labyrinth) ...
    coherence_min: float = 0.72
    #: ... margin width on two phases, and on one phase (stripes told from cells)
    coherence_width: float = 0.15
    one_phase_coherence_width: float = 0.3
    #: ... cells (hexagons/squares) at most this
    cell_coherence_max: float = 0.15
    cell_coherence_width: float = 0.15
    #: a disordered (not periodic) wave pattern is labelled with at most this confidence
    disordered_confidence_max: float = 0.5
    #: mixed: area fraction with a local fold other than the main one ...
    mixed_fraction: float = 0.2
    mixed_fraction_width: float = 0.15
    #: ... unless the stripe coherence is at least this (zig-zag / wavy rolls split the peak)
    mixed_coherence_max: float = 0.8
    mixed_coherence_width: float = 0.05
    #: two phases: minority area fraction at least this
    minor_fraction: float = 0.03
    minor_fraction_width: float = 0.02
    #: domain pattern (field only): area fraction of plateaus |A| > 0.8 a_sat at least this
    plateau_min: float = 0.5
    plateau_width: float = 0.1
    #: super-oscillons: spots covering at most this area fraction
    spot_area_max: float = 0.25
    spot_area_width: float = 0.1
    #: labyrinth: mean |A/a_sat| after coarse-graining below this (domains narrower than it)
    labyrinth_contrast: float = 0.35
    labyrinth_contrast_width: float = 0.2
    #: decorated interface: length ratio at least this ...
    decorated_ratio: float = 1.06
    decorated_ratio_width: float = 0.05
    #: ... and undulation amplitude at least this (length)
    decorated_amplitude: float = 1.2
    decorated_amplitude_width: float = 0.5
    #: roll vs domain pattern, against the flat-state amplitude a of the run's omega, gamma:
    #: a domain pattern swings (q99 - q01)/(2a) less than this (middle of the tuning part's gap
    #: between labyrinths <= 1.375 and rolls >= 1.636; `make_validation_set.py tune`) ...
    swing_max: float = 1.50
    swing_width: float = 0.15
    #: ... and has at least this area fraction on the plateaus | |A|/a - 1 | < plateau_band
    #: (tuning gap: rolls <= 0.308, labyrinths >= 0.545)
    plateau_a_min: float = 0.43
    plateau_a_width: float = 0.1
    #: a domain pattern with at least this still-plateau fraction has wide flat domains
    #: (interface, decorated interface, super-oscillons), below it a labyrinth (tuning gap:
    #: labyrinths <= 0.201, interfaces and super-oscillons >= 0.797)
    still_interface_min: float = 0.5
    still_interface_width: float = 0.15
    #: a roll pattern (not domains): stripes if the coherence of grad A is at least this,
    #: cells below cell_coherence_max, in between mixed (rolls and cells; tuning gap: mixed 0.407,
    #: rolls >= 0.571)
    roll_coherence_min: float = 0.5
    roll_coherence_width: float = 0.1
    #: without omega, gamma (field only) a disordered stripes/labyrinth label gets at most this
    field_only_confidence_max: float = 0.6
    #: localised states on a quiet psi = 0 background: quiet area fraction at least this
    quiet_min: float = 0.5
    quiet_width: float = 0.15
    # feature extraction (read by extract_features and amplitude_features)
    smooth_length: float = 0.5
    coarse_length: float = 6.0
    spot_threshold: float = 0.5
    spot_max_radius: float = 8.0
    ring_width: float = 0.25
    peak_rel: float = 0.1
    active_level: float = 0.35
    #: quiet: |psi_s| below this fraction of max |psi_s|
    quiet_level: float = 0.1
    #: plateau of the flat state: | |A|/a - 1 | below this
    plateau_band: float = 0.3
    #: still plateau: |grad A| below this times a k_ref (k_ref: fastest k of psi = 0)
    still_gradient: float = 0.25

    def __init__(self, **overrides: Any) -> None:
        names = {f.name: f for f in dataclasses.fields(type(self))}
        for key in overrides:
            if key not in names:
                raise ValueError(
                    f"ClassifierSettings: unknown key {key!r}; known keys: {', '.join(names)}"
                )
        for name, f in names.items():
            value = overrides.get(name, f.default)
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"ClassifierSettings: {name}={value!r} is not a number") from None
            if not np.isfinite(value):
                raise ValueError(f"ClassifierSettings: {name}={value!r} must be finite")
            if value <= 0:
                raise ValueError(f"ClassifierSettings: {name}={value!r} must be > 0")
            object.__setattr__(self, name, value)

    def as_json(self) -> str:
        """Every setting, defaults included, as sorted JSON: the ``classifier_settings``
        attribute of a label file, so a label says what it was decided with."""
        return json.dumps(dataclasses.asdict(self), sort_keys=True)
