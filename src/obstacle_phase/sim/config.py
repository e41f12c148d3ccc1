"""Configuration of the real-time simulations (METHOD section 7). Owned by ``obstacle_phase.sim``.

Latency and reproducibility. The paper (section IV) lets the estimator's own computation time decide which
samples it sees; ``rate.latency_mode="measured"`` (the default of the sampling-rate simulation) does exactly
that with ``time.perf_counter`` around every update, so the samples skipped can differ between machines and
runs. ``"fixed"`` replaces the measured latency with ``fixed_latency_s`` (the measured value is still
recorded), which makes every table a pure function of the config and seed. The noise sweep is about noise,
not latency, so it defaults to ``"fixed"``: its tables are byte-identical for the same seed on any machine.
The rate table is byte-identical too whenever no update's measured latency exceeds a sample period (then
nothing is skipped in either mode); the reproducibility tests pin ``rate.latency_mode=fixed``.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from obstacle_phase.config_base import check, param, validate


class Method(enum.StrEnum):
    """The estimator, the tracker and the paper's unmeasured baselines (METHOD section 7), by the
    names the tables use."""

    estimator = "estimator"
    tracker = "tracker"
    time_based = "time_based"
    piecewise_linear = "piecewise_linear"
    phase_portrait = "phase_portrait"


class LatencyMode(enum.StrEnum):
    """measured: the estimator's own latency decides what it sees (the paper's method); fixed: a fixed latency."""

    measured = "measured"
    fixed = "fixed"


class ReferenceKind(enum.StrEnum):
    """The real-data experiment's references (``real.references``)."""

    loo_mean = "loo_mean"
    loo_perturbed = "loo_perturbed"


METHODS = tuple(m.value for m in Method)
LATENCY_MODES = tuple(m.value for m in LatencyMode)


def _methods() -> list[Method]:
    return list(Method)


#: the largest sampling rate a simulation streams at, Hz (a rate sets the samples held in memory)
MAX_RATE_HZ = 10000.0
#: the largest number of noise levels a sweep may have (each level is seeds x trials x methods streams)
MAX_NOISE_LEVELS = 10000


@dataclass
class RateConfig:
    rates_hz: list[float] = param(factory=lambda: [25.0, 50.0, 75.0, 100.0, 125.0, 150.0],
                                  doc="sampling rates the test trials are streamed at, Hz", gt=0.0,
                                  le=MAX_RATE_HZ, min_items=1, max_items=100)
    tolerance: float = param(0.05, doc="share of updates within this absolute progress error counts as "
                             "accurate (5 % of the cycle)", gt=0.0, lt=1.0)
    latency_mode: LatencyMode = param(LatencyMode.measured, doc="measured (the estimator's own latency decides "
                                      "what it sees, the paper's method) or fixed")
    fixed_latency_s: float = param(0.0005, doc="latency of every update when latency_mode=fixed, seconds",
                                   ge=0.0, le=1.0)
    methods: list[Method] = param(factory=_methods, doc="progress methods streamed (must include estimator)",
                                  min_items=1, max_items=len(METHODS))
    stream_inputs: bool = param(True, doc="the network's inputs (sound-ankle IMU height, pre-thigh, onset "
                                "knee) are sampled at the rate too and every model re-predicts (paper section "
                                "IV streams IMU and joint data); false: predictions.npz as is")

    def __post_init__(self) -> None:
        validate(self, "rate")
        check("estimator" in self.methods, "rate", "methods", "a list including 'estimator'", self.methods)


@dataclass
class NoiseConfig:
    sigma_deg_min: float = param(0.05, doc="Gaussian noise sigma on the streamed thigh angle: smallest level, "
                                 "degrees (0.05..3.0 by 0.025 = 119 levels, section IV)", ge=0.0, le=30.0)
    sigma_deg_max: float = param(3.0, doc="largest noise level, degrees", ge=0.0, le=30.0)
    sigma_deg_step: float = param(0.025, doc="step between noise levels, degrees (at most "
                                  f"{MAX_NOISE_LEVELS} levels)", gt=0.0, le=30.0)
    seeds_per_level: int = param(5, doc="noise seeds per level; noise seed j uses the network trained with "
                                 "model seed j mod S", ge=1, le=1000)
    rate_hz: float = param(150.0, doc="sampling rate of the noisy streams, Hz", gt=0.0, le=MAX_RATE_HZ)
    n_chunks: int = param(8, doc="the sweep's levels are split into this many chunks, each its own job",
                          ge=1, le=256)
    tolerance: float = param(0.05, doc="accuracy tolerance, share of the cycle", gt=0.0, lt=1.0)
    latency_mode: LatencyMode = param(LatencyMode.fixed, doc="the sweep is about noise, so the latency is fixed "
                                      "by default (byte-identical tables on any machine)")
    fixed_latency_s: float = param(0.0005, doc="latency of every update when latency_mode=fixed, seconds",
                                   ge=0.0, le=1.0)
    methods: list[Method] = param(factory=_methods, doc="progress methods streamed (must include estimator)",
                                  min_items=1, max_items=len(METHODS))
    inset_sigma_deg: float = param(2.825, doc="Fig. 6's inset shows the worst match at this sigma (the nearest "
                                   "level of the sweep), degrees", ge=0.0, le=30.0)

    def __post_init__(self) -> None:
        s = "noise"
        validate(self, s)
        check(self.sigma_deg_min <= self.sigma_deg_max, s, "sigma_deg_min", "<= sigma_deg_max",
              self.sigma_deg_min)
        n_levels = (self.sigma_deg_max - self.sigma_deg_min) / self.sigma_deg_step + 1
        check(n_levels <= MAX_NOISE_LEVELS, s, "sigma_deg_step",
              f"a step giving at most {MAX_NOISE_LEVELS} levels from sigma_deg_min to sigma_deg_max",
              self.sigma_deg_step)
        check("estimator" in self.methods, s, "methods", "a list including 'estimator'", self.methods)


@dataclass
class RealConfig:
    """The real-crossing experiments: Xu 2025 swings put on a clock, Awinda laps.

    Sources of the numbers (see :mod:`obstacle_phase.sim.real` for the full reasoning):

    - ``cycle_duration_s_min/max``: the Xu curves are time-normalised (no absolute time). Level walking at a
      comfortable speed takes about 1.0-1.1 s per stride (Perry & Burnfield, Gait Analysis, 2nd ed. 2010:
      cadence ~105-115 steps/min); crossing slows walking to 0.64-0.80 m/s at obstacles of 10-30 % of leg
      length (Sci Rep 2022, doi 10.1038/s41598-022-06631-8) against ~1.3 m/s level, and the crossing swing
      lengthens with height (Huang et al. 2025, arXiv 2504.19149). 1.1-1.6 s spans a normal stride to a
      markedly slowed crossing stride.
    - perturbation sizes: one scale on (amplitude, offset, timing) chosen so that the perturbed reference's
      thigh error against the true swing comes to the paper's network error (normalised RMSE 8.71 % thigh,
      abstract): measured on every trial of AB01-AB06 (the held-out AB07-AB08 take no part in any choice),
      thigh 8.7 %, knee 7.7 % (paper 6.78 %; the leave-one-out mean alone: 3.7 % and 3.6 %). The table
      reports the value reached per reference kind (``ref_thigh_nrmse_pct``, ``ref_knee_nrmse_pct``).
    """

    heights_mm: list[int] = param(factory=lambda: [75, 150, 225, 300], doc="the Xu obstacle heights streamed "
                                  "(h0 is level walking, not a crossing), mm", min_items=1, max_items=5,
                                  **{"in": (0, 75, 150, 225, 300)})
    cycle_duration_s_min: float = param(1.1, doc="each trial's gait-cycle duration is drawn uniformly from this "
                                        "range, seconds (see the class docstring)", gt=0.0, le=60.0)
    cycle_duration_s_max: float = param(1.6, doc="see cycle_duration_s_min", gt=0.0, le=60.0)
    rates_hz: list[float] = param(factory=lambda: [25.0, 40.0, 50.0, 75.0, 100.0, 125.0, 150.0],
                                  doc="sensor rates, each streamed at every noise level of rate_sigmas_deg, Hz",
                                  gt=0.0, le=MAX_RATE_HZ, min_items=1, max_items=100)
    rate_sigmas_deg: list[float] = param(factory=lambda: [0.0, 1.0, 3.0], doc="noise levels streamed at every "
                                         "rate of rates_hz, degrees", ge=0.0, le=30.0, max_items=100)
    sigmas_deg: list[float] = param(factory=lambda: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0], doc="noise levels on "
                                    "the streamed thigh at noise_rate_hz (the noise sweep's range 0-3 deg and "
                                    "rate, coarser steps), degrees", ge=0.0, le=30.0, min_items=1,
                                    max_items=MAX_NOISE_LEVELS)
    noise_rate_hz: float = param(150.0, doc="sampling rate of the noise levels' streams, Hz", gt=0.0,
                                 le=MAX_RATE_HZ)
    trials_per_group: int = param(1, doc="streamed trials per (subject, limb, height), drawn with the seed; the "
                                  "reference uses all the others", ge=1, le=1000)
    seeds_per_level: int = param(1, doc="noise seeds per level and trial (the noise sweep's seeds_per_level, "
                                 "fewer allowed)", ge=1, le=1000)
    references: list[ReferenceKind] = param(factory=lambda: list(ReferenceKind), doc="reference kinds: loo_mean "
                                            "(leave-one-out mean of the same subject, limb and height) and "
                                            "loo_perturbed (that mean perturbed as the network errs)",
                                            min_items=1, max_items=len(ReferenceKind))
    perturb_amplitude_sd: float = param(0.077, doc="perturbation of the reference, one draw per trial and "
                                        "joint: amplitude factor about the start value N(1, sd)", ge=0.0, le=10.0)
    perturb_offset_sd_deg: float = param(2.9, doc="... constant offset N(0, sd), degrees", ge=0.0, le=180.0)
    perturb_timing_sd: float = param(0.038, doc="... timing warp of the peak N(0, sd), share of the swing "
                                     "(< 0.2: a monotone warp)", ge=0.0, lt=0.2)
    reference_length: int = param(100, doc="reference length (points over the swing), as segment.out_length",
                                  ge=8, le=10000)
    held_out_subjects: list[str] = param(factory=lambda: ["AB07", "AB08"], doc="subjects held out of every "
                                         "tuning decision and reported separately", min_len=1, max_len=200,
                                         max_items=1000)
    methods: list[Method] = param(factory=_methods, doc="progress methods streamed (must include estimator)",
                                  min_items=1, max_items=len(METHODS))
    tolerance: float = param(0.05, doc="accuracy tolerance, share of the cycle", gt=0.0, lt=1.0)
    latency_mode: LatencyMode = param(LatencyMode.fixed, doc="latency as in the rate simulation (measured: the "
                                      "paper's method; fixed: fixed_latency_s per update). Fixed by default, as "
                                      "the noise sweep: on a loaded machine the measured mode let the load skip "
                                      "up to 10 % of the estimator's 150 Hz samples (load "
                                      "7.6 on 2 cores), so the table would depend on what else ran; the "
                                      "measured latency is still recorded")
    fixed_latency_s: float = param(0.0005, doc="latency of every update when latency_mode=fixed, seconds",
                                   ge=0.0, le=1.0)
    n_chunks: int = param(4, doc="the noise levels are split into this many jobs", ge=1, le=256)
    awinda_thigh_peak_min_deg: float = param(45.0, doc="Awinda laps: a crossing stride's thigh peak exceeds "
                                             "this (level walking peaks at 20-40 deg), degrees", gt=0.0,
                                             le=180.0)
    awinda_thigh_peak_max_deg: float = param(100.0, doc="... and stays below this (larger peaks are "
                                             "artefacts), degrees", gt=0.0, le=180.0)
    awinda_knee_peak_min_deg: float = param(70.0, doc="... and its knee flexes at least this much (standing leg "
                                            "lifts keep the knee near 40 deg; level swings reach 60-66 deg in "
                                            "these laps), degrees", ge=0.0, le=180.0)
    awinda_window_s: float = param(0.8, doc="swing bounds are searched this far either side of the thigh / knee "
                                   "peak, s", gt=0.0, le=60.0)
    awinda_pass_gap_s: float = param(2.5, doc="crossings whose thigh peaks are closer than this form one pass "
                                     "(numbered in the table's `pass` column), s", gt=0.0, le=600.0)
    awinda_trail_max_delay_s: float = param(1.2, doc="a crossing is trailing when the other leg's crossing "
                                            "thigh peak came at most this long before it (the next step: on "
                                            "the Awinda laps the other leg's next thigh peak follows a crossing "
                                            "by 0.77-0.95 s, the one after by 2.1-2.5 s); otherwise it leads, s",
                                            gt=0.0, le=60.0)

    def __post_init__(self) -> None:
        s = "real"
        validate(self, s)
        check(self.cycle_duration_s_min <= self.cycle_duration_s_max, s, "cycle_duration_s_min",
              "0 < min <= cycle_duration_s_max", self.cycle_duration_s_min)
        check("estimator" in self.methods, s, "methods", "a list including 'estimator'", self.methods)
        check(self.awinda_thigh_peak_min_deg < self.awinda_thigh_peak_max_deg, s, "awinda_thigh_peak_min_deg",
              "0 < min < awinda_thigh_peak_max_deg", self.awinda_thigh_peak_min_deg)
