"""Configuration of the real-time phase estimator (METHOD section 6). Owned by ``obstacle_phase.phase``.

Every constant of the method is a field here with the paper's value, or METHOD's reading where the paper
gives none (the paper names A, k, num_cycles, c, l1 but never gives their values; the defaults below are
the ones this project measured to work, see ``obstacle_phase.phase.estimator``). No Hydra import: a control
loop builds ``PhaseConfig()`` directly.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import ClassVar

from obstacle_phase.config_base import check, param, validate


class LocalCost(enum.StrEnum):
    """The DTW's local cost (``PhaseConfig.local_cost``)."""

    segment = "segment"
    abs = "abs"
    squared = "squared"


class Normalisation(enum.StrEnum):
    """How a prefix end's accumulated cost is normalised (``PhaseConfig.normalisation``)."""

    path = "path"
    sum = "sum"
    none = "none"


class TyMode(enum.StrEnum):
    """How the vertical translation t_y is set (``PhaseConfig.ty_mode``)."""

    aligned = "aligned"
    search = "search"
    none = "none"


class SearchMode(enum.StrEnum):
    """How (t_y, s_y, s_x) are searched (``PhaseConfig.search``)."""

    heuristic = "heuristic"
    grid = "grid"


class EstimatorMethod(enum.StrEnum):
    """What :func:`obstacle_phase.phase.make_estimator` builds (``PhaseConfig.method``)."""

    paper = "paper"
    tracker = "tracker"


#: the largest sample counts and grid sizes accepted (each sets memory preallocated per estimator)
_MAX_N = 100000


@dataclass
class OnsetConfig:
    """The swing onset detector (``obstacle_phase.phase.onset``, section ``phase.onset``), shared by every method."""

    rise_deg: float = param(0.2, doc="onset (obstacle_phase.phase.onset) = the smoothed thigh has stayed "
                            "this much above the running minimum of the smoothed thigh, and rising, for "
                            "confirm_s seconds", gt=0.0, le=180.0)
    noise_factor: float = param(2.0, doc="... and at least this many times the standard deviation of the "
                                "smoothed level (noise estimated from the pre-onset samples)", ge=0.0,
                                le=1e6)
    confirm_s: float = param(0.01, doc="the onset condition must hold this long, seconds (one sample "
                             "suffices at rates below 1 / this)", ge=0.0, le=60.0)
    smooth_s: float = param(0.015, doc="time constant of the causal exponentially weighted local linear "
                            "fit the detector smooths with, s", gt=0.0, le=60.0)
    min_slope_deg_s: float = param(0.0, doc="the fitted slope must exceed this (deg/s) ...", ge=0.0,
                                   le=1e6)
    slope_noise_factor: float = param(3.0, doc="... and this many standard deviations of the fitted "
                                      "slope (0: no noise term)", ge=0.0, le=1e6)
    fast_smooth_s: float = param(0.005, doc="a second, faster fit (time constant, s) whose slope counts "
                                 "when it exceeds fast_slope_noise_factor of its own standard "
                                 "deviations: the slow fit's slope lags a curved rise by 2 smooth_s",
                                 gt=0.0, le=60.0)
    fast_slope_noise_factor: float = param(4.0, doc="see fast_smooth_s", ge=0.0, le=1e6)

    def __post_init__(self) -> None:
        validate(self, "phase.onset")


@dataclass
class TrackerConfig:
    """The progress tracker (``obstacle_phase.phase.tracker``, section ``phase.tracker``; docs/notes/tracker.md
    for the measurements)."""

    expected_swing_s: float = param(0.5, doc="expected swing duration when the caller gives none (the "
                                    "rate prior's centre), s", gt=0.0, le=60.0)
    progress_max: float = param(1.1, doc="progress grid: from 0 to this, in steps of "
                                "progress_step (share of the swing)", ge=1.0, le=100.0)
    progress_step: float = param(0.005, doc="see progress_max", gt=0.0, le=0.05)
    rate_points: int = param(9, doc="rate grid: this many log-spaced values between the factors times "
                             "1 / expected swing duration", ge=1, le=10000)
    rate_min_factor: float = param(0.6, doc="see rate_points", gt=0.0, le=1.0)
    rate_max_factor: float = param(1.6, doc="see rate_points", ge=1.0, le=1e3)
    rate_prior_sd: float = param(0.12, doc="log-normal rate prior: sd of log(rate / nominal)", gt=0.0,
                                 le=1e3)
    progress_diffusion_per_sqrt_s: float = param(0.02, doc="random walk of progress (share of the "
                                                 "swing), per sqrt(second)", ge=0.0, le=1e3)
    rate_diffusion_per_sqrt_s: float = param(0.3, doc="random walk of log rate, per sqrt(second)",
                                             ge=0.0, le=1e3)
    amplitude_points: int = param(9, doc="amplitude grid (the rise is this times the reference's)",
                                  ge=1, le=10000)
    amplitude_min: float = param(0.85, doc="see amplitude_points", gt=0.0, le=1.0)
    amplitude_max: float = param(1.15, doc="see amplitude_points", ge=1.0, le=1e3)
    amplitude_prior_sd: float = param(0.08, doc="sd of the amplitude prior", gt=0.0, le=1e3)
    amplitude_tails: list[float] = param(factory=lambda: [0.625, 0.75, 1.3, 1.5, 1.75],
                                         doc="amplitudes added beyond the grid's [amplitude_min, "
                                         "amplitude_max] (coarser tails: a swing far from the "
                                         "reference's rise)", gt=0.0, le=1e3, max_items=100)
    amplitude_prior_floor: float = param(0.02, doc="share of the amplitude prior spread evenly over the "
                                         "grid (a heavy tail: a swing far from the reference's rise "
                                         "is still tracked)", ge=0.0, le=1.0)
    model_sd_deg: float = param(1.5, doc="reference mismatch: sd of a value error, deg ...", gt=0.0,
                                le=1e3)
    model_slope_s: float = param(0.0, doc="... plus this times the reference's slope (deg/s), s",
                                 ge=0.0, le=1e3)
    model_corr_s: float = param(0.03, doc="... and its correlation time, s: samples closer than this "
                                "are not independent evidence against it", ge=0.0, le=1e3)
    outlier_share: float = param(0.001, doc="share of uniform likelihood (a surprising sample cannot "
                                 "empty the belief)", gt=0.0, lt=1.0)
    onset_hazard_per_s: float = param(20.0, doc="onset as a change point: after the last minimum, the "
                                      "swing starts at this rate (per second) ...", gt=0.0, le=1e6)
    onset_probability: float = param(0.3, doc="... and is confirmed (progress reported) once its "
                                     "posterior probability exceeds this", gt=0.0, lt=1.0)
    start_level_shift_sigma: float = param(1.0, doc="the swing's start level = the smoothed level at "
                                           "the minimum plus this many noise sigmas (the running minimum "
                                           "of a noisy level is biased low)", ge=-100.0, le=100.0)
    quantile: float = param(0.5, doc="progress reported = this quantile of the posterior progress (0: "
                            "the posterior mean)", ge=0.0, lt=1.0)

    def __post_init__(self) -> None:
        validate(self, "phase.tracker")


@dataclass
class PhaseConfig:
    # --- sequences (paper II-C-1, METHOD 6) ---
    n: int = param(50, doc="CS resampled to this many points (n)", ge=4, le=_MAX_N)
    l1: int = param(10, doc="length of the transition prepended to RS and CS (l1), samples", ge=1, le=_MAX_N)
    sin_amplitude_deg: float = param(2.0, doc="Case 1 sinusoid amplitude A, degrees", ge=-180.0, le=180.0)
    sin_decay_k: float = param(3.0, doc="Case 1 decay factor k (per unit of t)", ge=0.0, le=1e6)
    sin_num_cycles: float = param(1.0, doc="Case 1 number of oscillation cycles (t runs over [0, num_cycles])",
                                  gt=0.0, le=1e6)
    lin_decay_c: float = param(0.1, doc="Case 2 decay factor c (per extension sample)", ge=0.0, le=1e6)
    long_progress_threshold: float = param(0.3, doc="progress above which the long extension may take over "
                                           "(30 %)", gt=0.0, lt=1.0)
    long_consecutive_updates: int = param(5, doc="consecutive updates above the threshold before switching to "
                                          "the long extension (5)", ge=1, le=_MAX_N)
    short_first_updates: int = param(3, doc="first updates of a swing that always use the short extension (3)",
                                     ge=0, le=_MAX_N)
    long_window_samples: int = param(15, doc="Case 2: the admissible match ends lie within this many RS "
                                     "samples of the end predicted from the last best match (METHOD: \"the "
                                     "extension of RS is then taken around the last best match's position\")",
                                     ge=1, le=_MAX_N)

    # --- match (paper II-C-2, METHOD 6) ---
    local_cost: LocalCost = param(LocalCost.segment, doc="local cost of the DTW: segment (absolute difference "
                                  "to the piecewise-linear reference), abs (paper: absolute difference to the "
                                  "reference's samples) or squared (tslearn's)")
    normalisation: Normalisation = param(Normalisation.path, doc="how a prefix end's accumulated cost is "
                                         "normalised: path (mean cost per warping-path cell), sum (divided by N "
                                         "+ e + 1) or none")
    band_min_samples: float = param(2.0, doc="the warping path is kept within a band around the line of slope "
                                    "s_x (RS samples per CS sample): half width = max(band_min_samples, "
                                    "band_fraction * matched length), in RS samples; <= 0 fraction and a huge "
                                    "minimum switch the band off", ge=1.0, le=1e9)
    band_fraction: float = param(0.05, doc="see band_min_samples: the band's half width as a share of the "
                                 "matched length", ge=0.0, le=1e6)
    warp_penalty_deg: float = param(1.0, doc="soft band: degrees added to a cell's cost per RS sample it lies "
                                    "off the band's centre line", ge=0.0, le=1e6)
    ty_mode: TyMode = param(TyMode.search, doc="t_y: aligned sets t_y so that f(RS_1) = CS_1 (METHOD: t_y from "
                            "the aligned start values); search also searches an offset of up to ty_range_deg "
                            "around it; none keeps the reference's own start (t_y = 0 at s_y = 1: no "
                            "translation, for comparison)")
    ty_range_deg: float = param(3.0, doc="ty_mode=search: the offset searched either side of the aligned t_y, "
                                "degrees", ge=0.0, le=360.0)
    ty_shrink_deg: float = param(0.5, doc="start differences well below this (deg) are shrunk toward no "
                                 "translation: d -> d^3 / (d^2 + ty_shrink^2)", ge=0.0, le=360.0)
    align_samples: int = param(3, doc="how many raw samples after onset are averaged for the start value used "
                               "by the t_y alignment", ge=1, le=_MAX_N)
    align_skip_first: bool = param(False, doc="... counted after the swing's first sample (the running "
                                   "minimum, biased low by the search with noise)")

    # --- parameter search (paper II-C-3) ---
    search: SearchMode = param(SearchMode.heuristic, doc="heuristic or grid: how (t_y, s_y, s_x) are searched")
    sy_min: float = param(0.8, doc="lower bound of the vertical scale s_y", gt=0.0, le=1.0)
    sy_max: float = param(1.25, doc="upper bound of the vertical scale s_y", ge=1.0, le=100.0)
    sy_prior_deg: float = param(1.0, doc="prior on s_y: degrees added to the normalised cost per unit of |s_y "
                                "- 1| (an amplitude change must be paid for by a better fit, so that s_y stays 1 "
                                "while the swing has not yet shown its amplitude)", ge=0.0, le=1e6)
    sy_grid_step: float = param(0.025, doc="grid step of s_y (search=grid)", gt=0.0, le=100.0)
    sy_step: float = param(0.0, doc="heuristic: s_y step on the first short_first_updates updates (0: s_y held "
                           "at 1 while CS is too short to show an amplitude), and the finest step of its compass "
                           "search", ge=0.0, le=100.0)
    sy_min_step: float = param(0.02, doc="heuristic: the finest s_y step while tracking (0.02 = sy_track_step: "
                               "the compass runs one level; a second one at 0.01 cost 30 % more DTW passes per "
                               "update for no accuracy on the default trials, against the 150 Hz latency goal)", gt=0.0,
                               le=100.0)
    sy_scan_points: int = param(4, doc="heuristic: s_y values of the global scan run on every update after the "
                                "first ones (0: none)", ge=0, le=_MAX_N)
    sy_scan_per_update: int = param(1, doc="... of which this many are tried per update, rotating (every value "
                                    "is visited every few updates)", ge=1, le=_MAX_N)
    sy_track_step: float = param(0.02, doc="heuristic: first s_y step while tracking (after the first updates)",
                                 gt=0.0, le=100.0)
    sx_grid_step_samples: float = param(2.0, doc="grid step of s_x in matched RS samples (s_x n)", gt=0.0,
                                        le=1e6)
    sx_probe_samples: float = param(4.0, doc="heuristic: windows this many RS samples either side of the "
                                    "predicted one are tried on every update", gt=0.0, le=1e6)
    tie_iterations: int = param(1, doc="heuristic: how many times the window n' = s_x n is moved to the end its "
                                "match found (s_x tied to the match) per candidate s_y", ge=0, le=_MAX_N)
    ty_grid_points: int = param(7, doc="number of t_y offsets on the grid when ty_mode = search", ge=1,
                                le=_MAX_N)
    coarse_points: int = param(12, doc="heuristic: s_x values of the coarse global scan run on the first "
                               "updates and when the match degrades", ge=2, le=_MAX_N)
    rescan_cost_deg: float = param(1.0, doc="heuristic: a match whose normalised cost exceeds this (deg per "
                                   "path cell) triggers the coarse scan on the next update", gt=0.0, le=1e6)
    max_evaluations: int = param(80, doc="heuristic: at most this many DTW evaluations per update", ge=1,
                                 le=_MAX_N)

    # --- swing onset and stream hygiene ---
    onset: OnsetConfig = field(default_factory=OnsetConfig)
    restart_drop_deg: float = param(0.5, doc="a new lower minimum this far below the swing's start before "
                                    "restart_max_progress restarts the swing (a false onset), degrees", gt=0.0,
                                    le=180.0)
    restart_max_progress: float = param(0.15, doc="see restart_drop_deg: the false-onset check runs up to this "
                                        "progress", ge=0.0, lt=1.0)
    restart_mean_samples: int = param(3, doc="the false-onset check compares the mean of this many recent raw "
                                      "samples (the newest included) with the swing's start", ge=1, le=_MAX_N)
    max_abs_thigh_deg: float = param(180.0, doc="samples with |thigh| above this are rejected as implausible, "
                                     "degrees", gt=0.0, le=1e6)
    reference_thigh_min_deg: float = param(-90.0, doc="references outside these physical ranges are refused at "
                                           "construction, degrees: the thigh (hip) moves in about [-30, 125] and "
                                           "the knee in [-10, 150] (passive flexion to ~160); the thigh bounds "
                                           "(horizontal backwards, 25 deg past the hip's end of range) leave "
                                           "room for sensor offsets and pelvis tilt", ge=-360.0, le=360.0)
    reference_thigh_max_deg: float = param(150.0, doc="see reference_thigh_min_deg", ge=-360.0, le=360.0)
    reference_knee_min_deg: float = param(-20.0, doc="see reference_thigh_min_deg", ge=-360.0, le=360.0)
    reference_knee_max_deg: float = param(160.0, doc="see reference_thigh_min_deg", ge=-360.0, le=360.0)
    max_gap_s: float = param(1.0, doc="a sample more than this after the previous one ends the swing (no "
                             "crossing has such a gap), s", gt=0.0, le=1e6)
    max_forward_gap_s: float = param(0.2, doc="timestamps (obstacle_phase.phase.stream.SampleGate): a sample "
                                     "more than this after the last accepted one is rejected as a bad time (5 "
                                     "periods at 25 Hz, a third of a crossing swing), s", gt=0.0, le=1e6)
    timing_confirm_samples: int = param(2, doc="a rejected time is one rejected sample; this many rejected "
                                        "samples that follow each other plausibly (each 0 < dt <= "
                                        "max_forward_gap_s after the one before) are a clock that restarted or "
                                        "jumped: the newest starts a new stream", ge=1, le=_MAX_N)
    max_swing_samples: int = param(2048, doc="raw samples kept per swing (preallocated; when full, every other "
                                   "sample is dropped)", ge=16, le=10_000_000)
    monotone: bool = param(True, doc="progress never decreases within a swing")

    # --- which method obstacle_phase.phase.make_estimator builds ---
    method: EstimatorMethod = param(EstimatorMethod.paper, doc="paper (the paper's DTW feature match, "
                                    "PhaseEstimator) or tracker (obstacle_phase.phase.tracker)")

    # --- the tracker (obstacle_phase.phase.tracker) ---
    tracker: TrackerConfig = field(default_factory=TrackerConfig)

    #: flat names of earlier versions -> their nested place (refused with the new name: config_base.renamed)
    RENAMED_PREFIXES: ClassVar[dict[str, str]] = {"phase.tracker_": "phase.tracker.",
                                                  "phase.onset_": "phase.onset."}

    def __post_init__(self) -> None:
        s = "phase"
        validate(self, s)
        for joint in ("thigh", "knee"):
            lo, hi = getattr(self, f"reference_{joint}_min_deg"), getattr(self, f"reference_{joint}_max_deg")
            check(lo < hi, s, f"reference_{joint}_min_deg", f"< reference_{joint}_max_deg (= {hi})", lo)
        check(self.sy_min_step <= self.sy_track_step, s, "sy_min_step", "0 < sy_min_step <= sy_track_step",
              self.sy_min_step)
