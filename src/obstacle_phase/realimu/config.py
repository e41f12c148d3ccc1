"""Configuration of the real-IMU system on the Awinda laps (section ``awinda``; docs/awinda.md).

Every threshold here was read off the train tests only (Tests 4, 6, 7, 8 by default); the test tests are
streamed and scored, never looked at to choose a value.
"""

from __future__ import annotations

from dataclasses import dataclass

from obstacle_phase.config_base import check, param, validate
from obstacle_phase.sim.config import METHODS, Method


def _methods() -> list[Method]:
    return list(METHODS)


@dataclass
class AwindaConfig:
    train_tests: list[str] = param(factory=lambda: ["Test 4", "Test 6", "Test 7", "Test 8"],
                                   doc="upstream folders (Data/Awinda IMUs/<name>) the GA, training and every "
                                   "tuning choice see", min_items=1, max_items=1000, min_len=1, max_len=200)
    test_tests: list[str] = param(factory=lambda: ["Test 9", "Test 10"], doc="upstream folders held out and "
                                  "scored (never seen by a decision)", min_items=1, max_items=1000, min_len=1,
                                  max_len=200)
    window_s: float = param(0.8, doc="a swing's bounds are searched this far either side of its thigh peak, s",
                            gt=0.0, le=10.0)
    swing_prominence_deg: float = param(10.0, doc="a swing is a thigh peak standing out by this much, degrees",
                                        gt=0.0, le=90.0)
    lead_thigh_peak_min_deg: float = param(60.0, doc="a leading (first-over) swing's thigh peaks above this "
                                           "(train tests: lead peaks 64-109 deg, trailing 37-64), degrees",
                                           gt=0.0, le=180.0)
    lead_knee_peak_min_deg: float = param(85.0, doc="... and its knee above this, degrees", ge=0.0, le=180.0)
    trail_knee_peak_min_deg: float = param(95.0, doc="the trailing swing (the other leg's next swing) flexes "
                                           "its knee above this (level swings: 60-72 deg), degrees", ge=0.0,
                                           le=180.0)
    trail_delay_s_min: float = param(0.4, doc="the trailing thigh peak follows the leading one by at least "
                                     "this, s", ge=0.0, le=10.0)
    trail_delay_s_max: float = param(1.4, doc="... and at most this (train tests: 0.8-1.1 s), s", gt=0.0,
                                     le=10.0)
    level_thigh_peak_max_deg: float = param(45.0, doc="a level stride's thigh peak stays below this, degrees",
                                            gt=0.0, le=180.0)
    level_knee_peak_max_deg: float = param(85.0, doc="... and its knee below this, degrees", gt=0.0, le=180.0)
    zupt_gyro_threshold_radps: float = param(1.0, doc="foot stance: angular rate (from the quaternions) below "
                                             "this over zupt_window_s, rad/s", gt=0.0, le=100.0)
    zupt_acc_threshold_mps2: float = param(2.0, doc="... and free acceleration below this, m/s^2", gt=0.0,
                                           le=100.0)
    zupt_window_s: float = param(0.15, doc="stance test window, s (6 samples at 40 Hz)", gt=0.0, le=5.0)
    zupt_min_stance_s: float = param(0.05, doc="shorter stance runs are dropped, s", ge=0.0, le=5.0)
    leg_length_mm: float = param(900.0, doc="leg length given to the network (not measured in these laps: "
                                 "one constant, so it carries no information)", gt=0.0, le=3000.0)
    ankle_length: int = param(40, doc="points of the sound foot's height window (its lift, ~1 s at 40 Hz)",
                              ge=4, le=1000)
    pre_length: int = param(8, doc="points of the trailing thigh's pre-swing window", ge=2, le=1000)
    out_length: int = param(100, doc="points of the predicted trailing thigh / knee (the phase reference)",
                            ge=8, le=1000)
    pre_fraction: float = param(0.2, doc="pre-swing window as a share of the train tests' median trailing "
                                "swing duration (the paper's 20 %)", gt=0.0, le=2.0)
    n_model_seeds: int = param(3, doc="networks trained (seeds 0..n-1); every table reports their mean",
                               ge=1, le=50)
    ga_population: int = param(6, doc="GA population on the train tests (a small budget)", ge=2, le=200)
    ga_generations: int = param(3, doc="GA generations on the train tests", ge=1, le=200)
    rates_hz: list[float] = param(factory=lambda: [40.0, 25.0, 20.0], doc="stream rates: 40 Hz native, lower "
                                  "rates down-sampled (never up-sampled), Hz", min_items=1, max_items=20,
                                  gt=0.0, le=40.0)
    sigmas_deg: list[float] = param(factory=lambda: [0.0, 0.05, 0.5, 1.0, 2.0, 3.0], doc="added thigh noise "
                                    "on top of the sensors' own, degrees (at 40 Hz)", min_items=1, max_items=100,
                                    ge=0.0, le=20.0)
    noise_seeds: int = param(2, doc="noise draws per level and crossing", ge=1, le=100)
    methods: list[Method] = param(factory=_methods, doc="progress methods streamed (must include estimator)",
                                  min_items=1, max_items=len(METHODS))
    tolerance: float = param(0.05, doc="accuracy tolerance, share of the swing", gt=0.0, lt=1.0)
    fixed_latency_s: float = param(0.0005, doc="latency of every update (fixed: tables independent of the "
                                   "machine's load), s", ge=0.0, le=1.0)
    trigger: str = param("thigh", doc="controller trigger replayed over the test sessions (control.trigger)",
                         min_len=1, max_len=40)

    def __post_init__(self) -> None:
        s = "awinda"
        validate(self, s)
        check(self.trail_delay_s_min < self.trail_delay_s_max, s, "trail_delay_s_min",
              "0 <= min < trail_delay_s_max", self.trail_delay_s_min)
        check("estimator" in self.methods, s, "methods", "a list including 'estimator'", self.methods)
        overlap = sorted(set(self.train_tests) & set(self.test_tests))
        check(not overlap, s, "test_tests", "no folder also in train_tests", overlap)
