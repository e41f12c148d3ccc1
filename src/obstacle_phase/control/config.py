"""Configuration of the continuous-gait obstacle-crossing controller. NumPy only.

Every number carries its unit in its name. ``ControllerConfig()`` holds defaults for the synthetic data's
scale (leg ~850-900 mm, crossing swings 0.6-0.9 s); a user sets at least ``leg_length_mm`` and the trigger.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from obstacle_phase.config_base import check, param, validate
from obstacle_phase.phase.config import EstimatorMethod, PhaseConfig


class Trigger(enum.StrEnum):
    """How a crossing is announced (``ControllerConfig.trigger``): one of the three triggers (flag, ankle,
    thigh) or a set of them (both = flag and ankle, flag_thigh, ankle_thigh, all three)."""

    flag = "flag"
    ankle = "ankle"
    both = "both"
    thigh = "thigh"
    flag_thigh = "flag_thigh"
    ankle_thigh = "ankle_thigh"
    all = "all"


_TRIGGER_SETS = {"flag": ("flag",), "ankle": ("ankle",), "both": ("flag", "ankle"), "thigh": ("thigh",),
                 "flag_thigh": ("flag", "thigh"), "ankle_thigh": ("ankle", "thigh"),
                 "all": ("flag", "ankle", "thigh")}


def trigger_set(trigger) -> frozenset:
    """The triggers ("flag", "ankle", "thigh") a ``ControllerConfig.trigger`` value turns on."""
    return frozenset(_TRIGGER_SETS[str(trigger)])


def normative_level_swing(n: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """A level-walking swing from the thigh minimum to heel strike: ``(thigh_deg, knee_deg)``, n points each.

    Smooth curves with the landmarks of normal level walking at self-selected speed (Winter, *Biomechanics
    and Motor Control of Human Movement*, 4th ed. 2009, gait tables; Perry & Burnfield 2010): thigh (to the
    vertical, flexion +) from about -12 deg at its minimum near toe-off up to about +25 deg at 75 % of the swing,
    easing back to +21 deg at heel strike; knee from about 38 deg at toe-off to its swing peak of about 62 deg
    at 30 % of the swing and back to about 3 deg at heel strike. Used only where no measured level stride is
    given (the level-walking swing's reference, :attr:`ControllerConfig.level_thigh_deg`).
    """
    u = np.linspace(0.0, 1.0, n)
    rise = np.sin(0.5 * np.pi * np.clip(u / 0.75, 0.0, 1.0)) ** 2
    thigh = -12.0 + 37.0 * rise - 4.0 * np.clip((u - 0.75) / 0.25, 0.0, 1.0) ** 2
    up = np.clip(u / 0.3, 0.0, 1.0)
    down = np.clip((u - 0.3) / 0.7, 0.0, 1.0)
    knee = np.where(u <= 0.3, 38.0 + 24.0 * np.sin(0.5 * np.pi * up),
                    62.0 - 59.0 * (0.5 - 0.5 * np.cos(np.pi * down)))
    return thigh, knee


def _level_thigh() -> list[float]:
    return [float(x) for x in normative_level_swing()[0]]


def _level_knee() -> list[float]:
    return [float(x) for x in normative_level_swing()[1]]


#: knee set points are knee angles in this range, degrees
_KNEE = {"ge": -10.0, "le": 120.0}


@dataclass
class ControllerConfig:
    # --- the wearer ---
    leg_length_mm: float = param(870.0, doc="leg length, mm (the predictor's input; the clinical ASIS-malleolus "
                                 "measure)", gt=0.0, le=3000.0)

    # --- crossing trigger ---
    trigger: Trigger = param(Trigger.both, doc="flag (the paper's assumption: the caller says a crossing comes, "
                             "step(..., crossing_flag=True)), ankle (the sound ankle rising more than "
                             "trigger_ankle_rise_mm above its ground level: the sound leg crossed first, the "
                             "prosthetic leg trails), both (flag and ankle), thigh (the prosthetic leg's own "
                             "swing: its thigh rising faster than trigger_thigh_rate_deg_s or above "
                             "trigger_thigh_deg, entered mid-swing), flag_thigh, ankle_thigh or all")
    trigger_ankle_rise_mm: float = param(200.0, doc="automatic trigger: the sound ankle's rise above ground that "
                                         "marks an obstacle step, mm. Level walking lifts the malleolus well "
                                         "under this; a crossing of a 150-300 mm obstacle lifts it 300-500 mm",
                                         gt=0.0, le=3000.0)
    max_thigh_rate_deg_s: float = param(2000.0, doc="a thigh sample further than this rate (plus "
                                        "spike_slack_deg) from both the previous sample and the last one used is "
                                        "a spike and rejected, deg/s (a swing's thigh moves at up to ~600 deg/s; "
                                        "a real jump of the signal costs one sample: the next one is near it)",
                                        gt=0.0, le=1e6)
    spike_slack_deg: float = param(5.0, doc="see max_thigh_rate_deg_s (sensor noise), deg", ge=0.0, le=360.0)
    max_ankle_rate_mm_s: float = param(10000.0, doc="the same spike test for the sound ankle height, mm/s (the "
                                       "malleolus rises at up to ~2 m/s over an obstacle), with "
                                       "ankle_spike_slack_mm", gt=0.0, le=1e7)
    ankle_spike_slack_mm: float = param(20.0, doc="see max_ankle_rate_mm_s, mm", ge=0.0, le=1e5)
    max_abs_ankle_mm: float = param(3000.0, doc="sound ankle heights beyond +-this are implausible and ignored, "
                                    "mm (as a non-finite one: the lift tracking never sees them)", gt=0.0,
                                    le=1e5)
    ankle_ground_tolerance_mm: float = param(15.0, doc="the sound ankle counts as on the ground within this of "
                                             "its ground level, mm", gt=0.0, le=3000.0)
    ankle_still_speed_mm_s: float = param(100.0, doc="the sound ankle has landed once its height moves slower "
                                          "than this ...", gt=0.0, le=1e5)
    ankle_still_s: float = param(0.05, doc="... for this long, s (and is below half its peak rise)", ge=0.0,
                                 le=60.0)
    ankle_ground_tau_s: float = param(1.0, doc="time constant of the ground level's tracking while on the "
                                      "ground, s", gt=0.0, le=3600.0)
    max_ankle_lift_s: float = param(3.0, doc="a sound-ankle lift longer than this (a real one lasts about "
                                    "1 s) was a wrong ground level (one bad height taken as the landing): the "
                                    "ground is levelled again at the current height and the lift dropped, so no "
                                    "height makes the trigger wait for good, s", gt=0.0, le=3600.0)
    armed_timeout_s: float = param(3.0, doc="a crossing armed by a trigger is dropped if no trailing swing "
                                   "starts within this, s", gt=0.0, le=3600.0)
    trigger_thigh_rate_deg_s: float = param(199.0, doc="thigh trigger: a level swing whose thigh rises faster "
                                            "than this over the last trigger_thigh_rate_window_s is an obstacle "
                                            "crossing, deg/s. Set on the Awinda laps' second pass only (34-58 s, "
                                            "both legs; the other passes held out, docs/notes/control_measurements.md): "
                                            "its level strides rise at <= 166 deg/s, its crossing strides at >= "
                                            "232 deg/s; 199 is the middle", gt=0.0, le=1e4)
    trigger_thigh_rate_window_s: float = param(0.05, doc="the time base of that rate, s (two samples at 40 Hz, "
                                               "eight at 150 Hz: sample noise at high rates does not count)",
                                               gt=0.0, le=10.0)
    trigger_thigh_deg: float = param(48.5, doc="... or whose thigh rises above this, deg (a slow high lift). "
                                     "Same pass: level strides peak at <= 37.2 deg, crossing strides at >= 59.9 "
                                     "deg; 48.5 is the middle", gt=0.0, le=180.0)

    # --- the predictor's inputs at crossing entry (as segmentation cuts them) ---
    pre_fraction: float = param(0.2, doc="the pre-angle window is this share of the expected crossing swing, "
                                "before the swing's onset", gt=0.0, lt=1.0)
    expected_crossing_swing_s: float = param(0.72, doc="expected crossing swing duration, s (sets the pre-angle "
                                             "window's length: pre_fraction times this)", gt=0.0, le=60.0)
    entry_replay_s: float = param(0.15, doc="samples of the thigh kept before the onset and replayed into the "
                                  "new estimator at entry, s", gt=0.0, le=60.0)

    # --- swings ---
    swing_confirm_rise_deg: float = param(8.0, doc="a swing onset counts once the thigh has risen this far above "
                                          "the onset's minimum, deg (a plateau's wiggle in stance is not a "
                                          "swing); the swing still starts at the minimum", ge=0.0, le=180.0)
    swing_confirm_max_s: float = param(0.3, doc="an onset not confirmed within this is dropped and the search "
                                       "starts again, s", gt=0.0, le=60.0)
    level_end_drop_deg: float = param(3.0, doc="a level swing ends when the thigh has fallen this far below its "
                                      "swing maximum (terminal swing: the thigh extends toward heel strike; a "
                                      "stance wobble that rose past the confirmation ends at once), deg",
                                      gt=0.0, le=180.0)
    end_progress: float = param(0.98, doc="a swing ends when its progress reaches this", gt=0.0, le=1.0)
    max_level_swing_s: float = param(1.2, doc="... or after this long since its onset, s (level walking)",
                                     gt=0.0, le=60.0)
    max_crossing_swing_s: float = param(1.6, doc="... or after this long since its onset, s (crossing)", gt=0.0,
                                        le=60.0)
    level_thigh_deg: list[float] = param(factory=_level_thigh, doc="level-walking swing reference for the "
                                         "phase-portrait estimator (thigh minimum .. heel strike), deg",
                                         ge=-360.0, le=360.0, min_items=8, max_items=100000)
    level_knee_deg: list[float] = param(factory=_level_knee, doc="the knee of the level-walking swing "
                                        "reference, deg", ge=-360.0, le=360.0, min_items=2, max_items=100000)
    level_swing_s: float = param(0.45, doc="duration of the level-walking reference swing, s", gt=0.0, le=60.0)

    # --- set points and faults ---
    stance_knee_deg: float = param(5.0, doc="knee set point in stance, deg", **_KNEE)
    safe_knee_deg: float = param(5.0, doc="knee set point held on a fault, deg (extended: the leg can bear "
                                 "weight)", **_KNEE)
    max_invalid_s: float = param(0.1, doc="outside a crossing, a fault is raised when no valid estimate has come "
                                 "for this long (on the sample clock), s", gt=0.0, le=60.0)
    fault_hold_s: float = param(0.5, doc="a fault ends by itself (back to stance and level walking) after this "
                                "long of clean samples (the sample clock's time between consecutive accepted "
                                "samples, summed), s", ge=0.0, le=3600.0)

    # --- the safety contract (docs/control.md), enforced on every command whatever the state ---
    knee_min_deg: float = param(0.0, doc="every knee command (stance, level walking, crossing and fault set points "
                                "alike) is clamped to [knee_min_deg, knee_max_deg], deg", ge=-10.0, le=180.0)
    knee_max_deg: float = param(130.0, doc="see knee_min_deg (the default data's crossings reach 128 deg)",
                                ge=0.0, le=180.0)
    max_knee_rate_deg_s: float = param(800.0, doc="the knee command moves no faster than this on the sample clock, "
                                       "deg/s (the recorded knee of the default walk moves at up to 690 deg/s)",
                                       gt=0.0, le=1e5)
    min_sample_interval_s: float = param(1e-4, doc="a sample less than this after the last one used is rejected "
                                         "(as a repeated time: a clock in another unit, e.g. ks, or scaled to "
                                         "subnormal numbers, is reported on every step, not taken as a valid stream "
                                         "on which no swing is ever seen), s; 1e-4 is a tenth of the 1 kHz period, "
                                         "0 turns it off", ge=0.0, le=1.0)
    max_crossing_dropout_s: float = param(0.3, doc="a crossing goes on through a dropout (rejected samples, or no "
                                          "samples) up to this long, its set point held; a longer one ends the "
                                          "crossing (a fault: the command ramps to safe_knee_deg), s", gt=0.0,
                                          le=60.0)

    #: the progress estimator's config (both the crossing estimator and the level-walking baseline). The
    #: crossing runs ``phase.method=tracker`` by default: the paper's DTW estimator (``method="paper"``) does
    #: not fit the 150 Hz budget (step p99 95 us against the tracker's 39 us, benchmarks/controller_latency.py)
    #: and follows the knee less closely on the synthetic walk (docs/notes/control_measurements.md)
    phase: PhaseConfig = field(default_factory=lambda: PhaseConfig(method=EstimatorMethod.tracker))

    def __post_init__(self) -> None:
        s = "control"
        validate(self, s)
        check(self.trigger_ankle_rise_mm > self.ankle_ground_tolerance_mm, s, "trigger_ankle_rise_mm",
              "> ankle_ground_tolerance_mm", self.trigger_ankle_rise_mm)
        check(self.trigger_ankle_rise_mm < self.max_abs_ankle_mm, s, "trigger_ankle_rise_mm", "< max_abs_ankle_mm",
              self.trigger_ankle_rise_mm)
        check(self.knee_max_deg > self.knee_min_deg, s, "knee_max_deg", "> knee_min_deg", self.knee_max_deg)
        check(self.min_sample_interval_s < self.phase.max_forward_gap_s, s, "min_sample_interval_s",
              "< phase.max_forward_gap_s", self.min_sample_interval_s)
        for name in ("stance_knee_deg", "safe_knee_deg"):
            value = getattr(self, name)
            check(self.knee_min_deg <= value <= self.knee_max_deg, s, name, "inside [knee_min_deg, knee_max_deg]",
                  value)
