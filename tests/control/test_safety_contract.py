"""The controller's safety contract (docs/control.md), as a property and as the red team's cases.

Property: a synthetic walk with crossings (tests/control/walks.py) with bad timestamps, repeats, zeros, clock
restarts and jumps, dropouts, NaN/inf/spike samples and far-future glitches injected anywhere in its first part;
at every step the knee command is finite, inside [knee_min_deg, knee_max_deg] and moves no faster than
max_knee_rate_deg_s on the controller's clock; at the end every crossing after the last injection is entered (no
lock-up). Then each case the red team found, as a named regression test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from walks import OraclePredictor, synthetic_walk

from obstacle_phase.config_base import ConfigError
from obstacle_phase.control import STATES, ControllerConfig, CrossingController

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

N_TRIALS = 4
RATE_HZ = 150.0
_WALK = {}


def _walk():
    if not _WALK:
        w, truths, ds = synthetic_walk(N_TRIALS)
        _WALK.update(w=w, truths=truths, ds=ds, ctl=CrossingController(OraclePredictor(ds), ControllerConfig()))
    return _WALK["w"], _WALK["truths"], _WALK["ds"], _WALK["ctl"]


@pytest.fixture(scope="module")
def walk():
    return _walk()


def check_step(cfg, prev, c):
    """The contract's per-step invariants between two consecutive commands."""
    k = c.knee_set_point_deg
    assert type(k) is float and math.isfinite(k), c
    assert cfg.knee_min_deg <= k <= cfg.knee_max_deg, c
    assert c.state in STATES
    if prev is not None:
        dt = c.t_s - prev.t_s if math.isfinite(c.t_s) and math.isfinite(prev.t_s) else 0.0
        assert abs(k - prev.knee_set_point_deg) <= cfg.max_knee_rate_deg_s * max(dt, 0.0) + 1e-9, (prev, c)


def drive(ctl, samples, cfg=None):
    """Feed ``(t, thigh, ankle)`` samples; check every step; return the commands."""
    cfg = cfg or ctl.config
    ctl.reset()
    out, prev = [], None
    for t, v, h in samples:
        c = ctl.step(t, v, h)
        check_step(cfg, prev, c)
        out.append(c)
        prev = c
    return out


def clean_samples(w, lo=0, hi=None):
    hi = len(w["t_s"]) if hi is None else hi
    return list(zip(w["t_s"][lo:hi].tolist(), w["thigh_deg"][lo:hi].tolist(), w["ankle_height_mm"][lo:hi].tolist(),
                    strict=True))


def entered_crossings(cmds, orig_t):
    """Original walk times of the steps that entered a crossing."""
    return [orig_t[i] for i, c in enumerate(cmds) if c.entered]


def crossing_entered(entries_t, tr) -> bool:
    return any(tr["onset_t_s"] - 0.05 <= e <= tr["onset_t_s"] + 0.3 for e in entries_t)


# ------------------------------------------------------------------------------------------------ property
KINDS = ("bad_time", "repeat", "zero", "restart", "jump", "dropout", "nan_run", "bad_value", "bad_ankle",
         "far_future")


@st.composite
def injections(draw):
    """A sorted list of (sample index, kind, parameter) in the walk's first 55 % (its last crossings stay clean
    and must be entered)."""
    w, _, _, _ = _walk()
    n = len(w["t_s"])
    k = draw(st.integers(1, 12))
    items = []
    for _ in range(k):
        i = draw(st.integers(1, int(0.55 * n)))
        kind = draw(st.sampled_from(KINDS))
        if kind == "bad_time":
            p = draw(st.sampled_from([math.nan, math.inf, -math.inf, 1e30, -1e30, 1000.0, -0.5, -1e-3, 0.1]))
        elif kind == "repeat":
            p = draw(st.integers(1, 200))
        elif kind == "restart":
            p = draw(st.sampled_from([0.0, -100.0, 3.0])) + draw(st.floats(0.0, 2.0))
        elif kind == "jump":
            p = draw(st.sampled_from([0.25, 0.5, 3.0, 1000.0]))
        elif kind in ("dropout", "nan_run"):
            p = draw(st.floats(0.02, 0.8))
        elif kind == "bad_value":
            p = draw(st.sampled_from([math.nan, math.inf, -math.inf, 1e6, -500.0, 179.0, -179.0]))
        elif kind == "bad_ankle":
            p = draw(st.sampled_from([math.nan, math.inf, 1e30, -1e30, 5000.0, 1000.0, -400.0]))
        else:  # far_future
            p = draw(st.sampled_from([1e6, 1e30, 1e9]))
        items.append((i, kind, p))
    return sorted(items, key=lambda x: x[0])


def corrupt(w, items):
    """The corrupted sample sequence, each sample's original walk time, and the original time after which the
    walk is clean again."""
    t0, th, an = w["t_s"], w["thigh_deg"], w["ankle_height_mm"]
    n = len(t0)
    shift = 0.0  # the fed clock = original time + shift (restarts and jumps move it for good)
    todo = {}
    for i, kind, p in items:
        todo.setdefault(i, []).append((kind, p))
    samples, orig = [], []
    skip_until = -math.inf
    nan_until = -math.inf
    repeat_left, repeat_t = 0, math.nan
    last_bad = 0.0
    for i in range(n):
        t = float(t0[i])
        for kind, p in todo.get(i, ()):
            last_bad = max(last_bad, t)
            if kind == "restart":
                shift = p - t
            elif kind == "jump":
                shift += p
            elif kind == "dropout":
                skip_until = t + p
                last_bad = max(last_bad, t + p)
            elif kind == "nan_run":
                nan_until = t + p
                last_bad = max(last_bad, t + p)
            elif kind == "repeat":
                repeat_left, repeat_t = p, (samples[-1][0] if samples else t + shift)
                last_bad = max(last_bad, t + p / RATE_HZ)
        if t < skip_until:
            continue
        ft, fv, fh = t + shift, float(th[i]), float(an[i])
        if t < nan_until:
            fv = math.nan
        if repeat_left > 0:
            ft = repeat_t
            repeat_left -= 1
        for kind, p in todo.get(i, ()):
            if kind == "bad_time":
                ft = p if not math.isfinite(p) or abs(p) > 100 else ft + p
            elif kind == "zero":
                ft = 0.0
            elif kind == "bad_value":
                fv = p
            elif kind == "bad_ankle":
                fh = p
            elif kind == "far_future":
                ft = ft + p
        samples.append((ft, fv, fh))
        orig.append(t)
    return samples, orig, last_bad


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                               HealthCheck.function_scoped_fixture])
@given(items=injections())
def test_whatever_the_samples_the_command_is_finite_in_range_rate_limited_and_the_controller_never_locks_up(items):
    w, truths, _, ctl = _walk()
    samples, orig, last_bad = corrupt(w, items)
    cmds = drive(ctl, samples)
    cfg = ctl.config
    entries_t = entered_crossings(cmds, orig)
    # every crossing whose sound-leg lift starts after the last injection (and the fault hold after it) is entered
    later = [tr for tr in truths if tr["ankle_start_t_s"] - 0.3 > last_bad + cfg.fault_hold_s + 0.2]
    assert later, "the walk's last crossing must stay clean"
    for tr in later:
        assert crossing_entered(entries_t, tr), (tr, items)
    assert cmds[-1].state != "fault"


# ------------------------------------------------------------------------------------- the red team's cases
def _mid_crossing(w, tr, share=0.5):
    return int(np.searchsorted(w["t_s"], tr["onset_t_s"] + share * (tr["end_t_s"] - tr["onset_t_s"])))


def _with(samples, i, new):
    return samples[:i] + list(new) + samples[i:]


@pytest.mark.parametrize("glitch", [1e30, 1000.0])
def test_one_far_future_timestamp_is_one_rejected_sample_not_a_lasting_fault(walk, glitch):
    """One sample stamped 1e30 s (or +1000 s) used to put the controller in fault for good (or for 1000 s)."""
    w, truths, _, ctl = walk
    s = clean_samples(w)
    i = _mid_crossing(w, truths[0])
    s[i] = (s[i][0] + glitch if glitch < 1e29 else glitch, s[i][1], s[i][2])
    cmds = drive(ctl, s)
    assert not cmds[i].valid and cmds[i].state == "crossing"
    assert not any(c.state == "fault" for c in cmds)
    assert sum(c.entered for c in cmds) == N_TRIALS


def test_after_a_clock_restart_at_0_the_next_crossings_are_entered(walk):
    """After the clock restarted at 0 no crossing was entered until it passed its old maximum."""
    w, truths, _, ctl = walk
    s = clean_samples(w)
    i = int(np.searchsorted(w["t_s"], truths[1]["start_t_s"]))
    t_i = s[i][0]
    s = s[:i] + [(t - t_i, v, h) for t, v, h in s[i:]]
    cmds = drive(ctl, s)
    orig = w["t_s"].tolist()
    ent = entered_crossings(cmds, orig)
    assert all(crossing_entered(ent, tr) for tr in truths)
    assert not any(c.state == "fault" for c in cmds)


def test_five_repeated_timestamps_mid_crossing_hold_the_set_point_and_the_crossing_goes_on(walk):
    """Five repeated times (42 ms at 120 Hz) used to start a new stream: the knee fell 109 -> 46 deg in one step."""
    w, truths, _, ctl = walk
    s = clean_samples(w)
    i = _mid_crossing(w, truths[0], 0.3)
    t_prev = s[i - 1][0]
    s = s[:i] + [(t_prev, v, h) for _, v, h in s[i:i + 5]] + s[i + 5:]
    cmds = drive(ctl, s)
    held = cmds[i:i + 5]
    assert all(not c.valid and c.state == "crossing" for c in held)
    assert all(c.knee_set_point_deg == cmds[i - 1].knee_set_point_deg for c in held)
    after = cmds[i + 5:_mid_crossing(w, truths[0], 0.9)]
    assert all(c.valid and c.state == "crossing" for c in after)
    assert not any(c.state == "fault" for c in cmds) and sum(c.entered for c in cmds) == N_TRIALS


def test_a_clock_stuck_mid_crossing_ends_the_crossing_after_the_dropout_limit_and_ramps_to_the_safe_knee(walk):
    """200 samples (1.3 s) all stamped with the same time inside a crossing: no usable time, yet the crossing
    must not hold its flexed knee for good. Each such step counts as a sample period: after
    max_crossing_dropout_s the crossing ends and the command ramps to the safe knee; the next crossings are
    entered."""
    w, truths, _, ctl = walk
    cfg = ctl.config
    s = clean_samples(w)
    i = _mid_crossing(w, truths[0], 0.4)
    t_stuck = s[i - 1][0]
    s = s[:i] + [(t_stuck, v, h) for _, v, h in s[i:i + 200]] + s[i + 200:]
    cmds = drive(ctl, s)  # (rate limit checked at every step on Command.t_s)
    stuck = cmds[i:i + 200]
    n_fault = next(k for k, c in enumerate(stuck) if c.state == "fault")
    assert abs(n_fault - cfg.max_crossing_dropout_s * RATE_HZ) <= 2
    assert stuck[n_fault].reason.startswith("dropout of")
    assert stuck[-1].knee_set_point_deg == cfg.safe_knee_deg  # ramped down while the clock was stuck
    assert stuck[n_fault].knee_set_point_deg > 40.0  # (not a jump: it was still flexed when the fault began)
    ent = entered_crossings(cmds, w["t_s"].tolist())
    assert all(crossing_entered(ent, tr) for tr in truths[1:])


def test_one_sample_stamped_0_mid_crossing_is_one_rejected_sample(walk):
    """One sample stamped 0 used to fault the crossing: 113.8 -> 5.0 deg in one step."""
    w, truths, _, ctl = walk
    s = clean_samples(w)
    i = _mid_crossing(w, truths[0])
    s[i] = (0.0, s[i][1], s[i][2])
    cmds = drive(ctl, s)
    assert not cmds[i].valid and cmds[i].state == "crossing"
    assert cmds[i].knee_set_point_deg == cmds[i - 1].knee_set_point_deg
    assert all(c.valid and c.state == "crossing" for c in cmds[i + 1:_mid_crossing(w, truths[0], 0.9)])
    assert not any(c.state == "fault" for c in cmds)


def test_a_250_ms_gap_in_the_samples_mid_crossing_holds_and_resumes(walk):
    """0.25 s without samples (longer than phase.max_forward_gap_s) inside a crossing: the crossing goes on."""
    w, truths, _, ctl = walk
    s = clean_samples(w)
    i = _mid_crossing(w, truths[0], 0.4)
    j = int(np.searchsorted(w["t_s"], w["t_s"][i] + 0.25))
    s = s[:i] + s[j:]
    cmds = drive(ctl, s)
    assert not any(c.state == "fault" for c in cmds)
    resumed = cmds[i + 1:i + 1 + int(0.1 * RATE_HZ)]  # (the first sample after the gap is held: a jump)
    assert all(c.valid and c.state == "crossing" for c in resumed)
    assert resumed[-1].progress > cmds[i - 1].progress


@pytest.mark.parametrize("spike", [-100.0, 179.0, 120.0])
@pytest.mark.parametrize("share", [0.3, 0.6])
def test_one_thigh_spike_mid_crossing_is_rejected_and_the_command_follows_the_clean_run(walk, spike, share):
    """A single plausible-range thigh value far from its neighbours (-100 deg at 30 % of the crossing made the
    tracker restart the swing: the command fell 82 deg below the clean run's) is a spike: rejected."""
    w, truths, _, ctl = walk
    clean = drive(ctl, clean_samples(w))
    s = clean_samples(w)
    i = _mid_crossing(w, truths[0], share)
    s[i] = (s[i][0], spike, s[i][2])
    cmds = drive(ctl, s)
    assert not cmds[i].valid and "thigh spike" in cmds[i].reason and cmds[i].state == "crossing"
    k1 = np.array([c.knee_set_point_deg for c in cmds])
    k0 = np.array([c.knee_set_point_deg for c in clean])
    # the progress method had one sample less: the command stays within 8 deg of the clean run's (a few deg
    # measured; without the spike test 82 deg)
    assert np.max(np.abs(k1 - k0)) < 8.0


def test_a_real_jump_of_the_thigh_signal_costs_one_sample(walk):
    """A sensor offset of 40 deg from one sample on is not a spike for long: the sample after it is near it."""
    w, _, _, ctl = walk
    s = clean_samples(w, 0, 400)
    s = s[:200] + [(t, v + 40.0, h) for t, v, h in s[200:]]
    cmds = drive(ctl, s)
    assert not cmds[200].valid and all(c.valid for c in cmds[201:])


def test_one_sound_ankle_spike_neither_arms_nor_faults(walk):
    w, truths, _, ctl = walk
    s = clean_samples(w)
    i = int(np.searchsorted(w["t_s"], truths[0]["start_t_s"] + 0.5))  # standing
    s[i] = (s[i][0], s[i][1], 1000.0)
    cmds = drive(ctl, s)
    assert not any(c.state == "fault" for c in cmds) and not cmds[i + 1].armed
    assert sum(c.entered for c in cmds) == N_TRIALS


class _OffsetPredictor(OraclePredictor):
    """A model whose metadata was tampered with: its knee comes out 25 deg too high (peaks near 150 deg)."""

    def predict(self, *a, **k):
        thigh, knee = super().predict(*a, **k)
        return thigh, knee + 25.0


def test_a_prediction_above_the_knee_range_is_clamped_to_knee_max_deg(walk):
    w, _, ds, _ = walk
    cfg = ControllerConfig(knee_max_deg=120.0)
    ctl = CrossingController(_OffsetPredictor(ds), cfg)
    cmds = drive(ctl, clean_samples(w), cfg)
    knee = np.array([c.knee_set_point_deg for c in cmds])
    assert knee.max() == 120.0  # the prediction asked for more; the command stopped at the range's end
    assert sum(c.entered for c in cmds) == N_TRIALS


def test_the_set_point_never_moves_faster_than_the_rate_limit_on_a_clean_walk(walk):
    w, _, _, ctl = walk
    cmds = drive(ctl, clean_samples(w))  # drive checks the rate at every step
    knee = np.array([c.knee_set_point_deg for c in cmds])
    rate = np.abs(np.diff(knee)) * RATE_HZ
    # the limit is reached (the stance -> swing set point changes are ramps now), not exceeded
    assert rate.max() == pytest.approx(ctl.config.max_knee_rate_deg_s)
    assert sum(c.entered for c in cmds) == N_TRIALS


@pytest.mark.parametrize("target", [math.nan, math.inf, 1e9, -1e9])
def test_a_non_finite_or_absurd_target_never_reaches_the_command(walk, target):
    """Whatever a state computes as its set point, the output stage holds or clamps it."""
    w, _, _, ctl = walk
    cfg = ctl.config
    ctl.reset()
    prev = None
    for k, (t, v, h) in enumerate(clean_samples(w, 0, 400)):
        if k == 200:
            ctl._set_point = target
        c = ctl._command(t, True) if k >= 200 else ctl.step(t, v, h)
        check_step(cfg, prev, c)
        prev = c


def test_the_knee_range_and_the_set_points_are_checked_together():
    from obstacle_phase.config_base import ConfigError

    with pytest.raises(ConfigError, match="control.knee_max_deg"):
        ControllerConfig(knee_min_deg=50.0, knee_max_deg=40.0)
    with pytest.raises(ConfigError, match="control.safe_knee_deg"):
        ControllerConfig(knee_min_deg=10.0, safe_knee_deg=5.0, stance_knee_deg=12.0)


def test_one_bad_ankle_height_with_a_time_ahead_does_not_stop_later_crossings_being_entered():
    """Found by the property test: a -400 mm sound-ankle height on a sample stamped 0.1 s ahead was taken as the
    landing, the ground level stayed 400 mm low, the ankle never 'landed' again and the next two crossings were
    never armed. A lift longer than ``max_ankle_lift_s`` now levels the ground again."""
    items = [(1, "bad_time", math.nan)] * 3 + [(294, "bad_ankle", -400.0), (294, "bad_time", 0.1)]
    w, truths, _, ctl = _walk()
    samples, orig, last_bad = corrupt(w, items)
    entries_t = entered_crossings(drive(ctl, samples), orig)
    later = [tr for tr in truths if tr["ankle_start_t_s"] - 0.3 > last_bad + ctl.config.fault_hold_s + 0.2]
    assert len(later) >= 2
    for tr in later:
        assert crossing_entered(entries_t, tr), tr


# ------------------------------------------------------------------------------------- second red-team round
def test_a_reset_mid_crossing_ramps_the_knee_from_where_it_was_never_a_jump(walk):
    """reset() at the flexed knee of a crossing used to restart the output stage at the stance knee: the command
    fell 63.7 -> 5.0 deg in one step. The last command is kept: the knee ramps to the stance knee."""
    w, truths, _, _ = walk
    cfg = ControllerConfig()
    ctl = CrossingController(OraclePredictor(_WALK["ds"]), cfg)
    s = clean_samples(w)
    cmds = []
    for t, v, h in s:
        c = ctl.step(t, v, h)
        cmds.append(c)
        if c.state == "crossing" and c.knee_set_point_deg > 60.0:
            break
    flexed = cmds[-1].knee_set_point_deg
    ctl.reset()
    i = len(cmds)
    after = [ctl.step(t, v, h) for t, v, h in s[i:]]
    assert after[0].state == "stance" and after[0].knee_set_point_deg == flexed  # no time has passed on the new clock
    prev = cmds[-1]
    for c in after:  # (the first step after the reset starts the new clock: checked from the second on)
        check_step(cfg, prev if prev is not cmds[-1] else None, c)
        prev = c
    knee = np.array([c.knee_set_point_deg for c in after])
    t = np.array([c.t_s for c in after])
    k = int(np.argmax(knee <= cfg.stance_knee_deg + 1e-9))
    assert k > 0 and t[k] - t[0] >= (flexed - cfg.stance_knee_deg) / cfg.max_knee_rate_deg_s - 1e-9
    # and the walk goes on: the later crossings are entered
    assert sum(c.entered for c in after) == N_TRIALS - 1


class OnsetKneeRecording(OraclePredictor):
    def __init__(self, ds):
        super().__init__(ds)
        self.onset_knees = []

    def predict(self, ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg=None):
        self.onset_knees.append(onset_knee_deg)
        return super().predict(ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg)


@pytest.mark.parametrize("glitch", [1e9, -500.0, 400.0, 180.0, -90.0])
def test_a_glitched_measured_knee_is_never_the_predictions_onset_knee(walk, glitch):
    """An encoder value that no knee command could be (outside [knee_min_deg, knee_max_deg]) used to be
    blended into the prediction's start: with the exported network every crossing became a fault ("crossing
    estimator not built"), safe knee mid-swing. The last set point is taken instead, as with no encoder."""
    w, truths, ds, _ = walk
    cfg = ControllerConfig()
    pred = OnsetKneeRecording(ds)
    ctl = CrossingController(pred, cfg)
    cmds = [ctl.step(t, v, h, knee_deg=glitch) for t, v, h in clean_samples(w)]
    assert sum(c.entered for c in cmds) == N_TRIALS and not any(c.state == "fault" for c in cmds)
    assert len(pred.onset_knees) == N_TRIALS
    assert all(cfg.knee_min_deg <= k <= cfg.knee_max_deg for k in pred.onset_knees), pred.onset_knees
    # a plausible measured knee is still the one used
    pred2 = OnsetKneeRecording(ds)
    ctl2 = CrossingController(pred2, cfg)
    for (t, v, h), kn in zip(clean_samples(w), w["knee_deg"].tolist(), strict=True):
        ctl2.step(t, v, h, knee_deg=kn)
    assert len(pred2.onset_knees) == N_TRIALS
    for k, tr in zip(pred2.onset_knees, truths, strict=True):
        near = np.abs(w["t_s"] - tr["onset_t_s"]) < 0.2
        assert w["knee_deg"][near].min() - 1e-9 <= k <= w["knee_deg"][near].max() + 1e-9


class ReshapedPredictor(OraclePredictor):
    def __init__(self, ds, reshape):
        super().__init__(ds)
        self.reshape = reshape

    def predict(self, *args, **kwargs):
        return self.reshape(*super().predict(*args, **kwargs))


@pytest.mark.parametrize("reshape", [lambda th, kn: (th, kn[:10]), lambda th, kn: (th[:60], kn[:60]),
                                     lambda th, kn: (th[:, None], kn[:, None])],
                         ids=["knee_shorter", "both_shorter_than_declared", "columns"])
def test_a_prediction_whose_curves_are_not_of_the_declared_length_faults_with_the_reason(walk, reshape):
    """A predictor returning a thigh of 100 points and a knee of 10 used to be taken: every crossing ran on a
    knee reference of the wrong length (its knee peaked at 39.8 deg where the recorded crossing's is above 100)."""
    w, _, ds, _ = walk
    cmds = drive(CrossingController(ReshapedPredictor(ds, reshape), ControllerConfig()), clean_samples(w))
    assert not any(c.entered for c in cmds)
    faults = [c for c in cmds if c.state == "fault"]
    assert faults and all("predictor refused its inputs: the prediction's thigh" in c.reason for c in faults)
    assert sum(1 for a, b in zip(cmds, cmds[1:]) if a.state != "fault" and b.state == "fault") == N_TRIALS


@pytest.mark.parametrize("scale", [1e-3, 1e-300])
def test_a_clock_in_another_unit_is_reported_on_every_step_not_taken_as_a_valid_walk(walk, scale):
    """The walk's times scaled by 1e-3 (a clock in ks) or 1e-300 (subnormal steps): every sample used to be
    accepted as valid, and no swing was ever seen (the onset needs 10 ms of clock): a walk of 3232 steps with
    valid=True and no reason, the knee in stance. Intervals below min_sample_interval_s are rejected now: the
    steps are reported (valid False, a reason), nothing is entered and the command stays in range."""
    w, _, _, ctl = walk
    cmds = drive(ctl, [(t * scale, v, h) for t, v, h in clean_samples(w)])
    assert not any(c.entered for c in cmds)
    invalid = [c for c in cmds if not c.valid]
    assert len(invalid) > 0.9 * len(cmds) and all(c.reason for c in invalid)
    assert any("below the shortest sample interval" in c.reason for c in invalid)


def test_the_shortest_sample_interval_is_checked_against_the_longest_gap():
    from obstacle_phase.phase.config import PhaseConfig

    with pytest.raises(ConfigError, match="control.min_sample_interval_s"):
        ControllerConfig(min_sample_interval_s=0.5, phase=PhaseConfig(max_forward_gap_s=0.2))
    assert ControllerConfig(min_sample_interval_s=0.0).min_sample_interval_s == 0.0
