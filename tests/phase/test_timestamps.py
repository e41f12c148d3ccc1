"""Timestamps never lock a progress method up: far-future outliers, repeats, zeros, clock jumps and restarts.

Every method goes through the shared :class:`obstacle_phase.phase.stream.SampleGate`, so each test runs on
the paper's estimator, the baselines and the tracker.
"""

import math

import numpy as np
import profiles as P
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from obstacle_phase.phase import PhaseConfig, PhaseEstimator
from obstacle_phase.phase import baselines as B
from obstacle_phase.phase.stream import ACCEPT, NEW_STREAM, REJECT, SampleGate

PROF = P.SwingProfile(duration_s=0.8, min_deg=-12.0, peak_deg=60.0, peak_at=0.7, end_deg=40.0)
REF_THIGH, REF_KNEE = P.reference(PROF)
METHODS = ["estimator", "time_based", "piecewise_linear", "phase_portrait", "tracker"]
_CACHE = {}


def _make(name, config=None):
    key = (name, repr(config))
    if key not in _CACHE:
        c = config or PhaseConfig()
        if name == "estimator":
            e = PhaseEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE, config=c)
        elif name == "time_based":
            e = B.TimeBasedEstimator(reference_knee_deg=REF_KNEE, mean_swing_duration_s=PROF.duration_s,
                                     config=c)
        elif name == "piecewise_linear":
            e = B.PiecewiseLinearEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                           config=c)
        elif name == "phase_portrait":
            e = B.PhasePortraitEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                         mean_swing_duration_s=PROF.duration_s, config=c)
        else:
            from obstacle_phase.phase.tracker import ProgressTracker

            e = ProgressTracker(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                expected_swing_s=PROF.duration_s, config=c)
        _CACHE[key] = e
    e = _CACHE[key]
    e.reset()
    return e


def _feed(e, t, y):
    return [e.update(a, b) for a, b in zip(t, y)]


@pytest.mark.parametrize("name", METHODS)
@pytest.mark.parametrize("bad_dt", [1e30, 1000.0, 0.25])
def test_one_far_future_timestamp_is_rejected_and_the_swing_goes_on(name, bad_dt):
    t, y, _ = P.stream(PROF)
    e = _make(name)
    i = int(np.searchsorted(t, 1.3 + 0.3 * PROF.duration_s))  # 30 % into the swing
    before = _feed(e, t[:i], y[:i])[-1]
    bad = e.update(t[i - 1] + bad_dt, y[i])
    assert not bad.valid and "jumped" in bad.reason
    assert bad._replace(valid=True, reason="") == before._replace(valid=True, reason="")
    after = _feed(e, t[i:], y[i:])
    assert all(a.valid for a in after)
    # the swing was not ended or frozen by the outlier: progress runs on to the end of the swing
    assert after[-1].progress > 0.9 and after[-1].swing_index == before.swing_index


@pytest.mark.parametrize("name", METHODS)
def test_a_clock_that_restarts_starts_a_new_stream_by_itself(name):
    t, y, _ = P.stream(PROF, t0_s=5.0)
    e = _make(name)
    first = _feed(e, t, y)
    assert first[-1].progress > 0.9
    # the clock restarts at 0 s without reset(): its first sample is held (a single earlier time is only a bad
    # timestamp), the second, following it, confirms the restart; the next crossing is tracked
    t2, y2, _ = P.stream(PROF, t0_s=0.2)
    second = _feed(e, t2, y2)
    assert not second[0].valid and "not increasing" in second[0].reason
    assert all(s.valid for s in second[1:])
    assert second[1].progress == 0.0 and not second[1].onset
    assert second[-1].progress > 0.9


@pytest.mark.parametrize("name", METHODS)
@pytest.mark.parametrize("bad", ["repeat5", "zero", "back0.5", "nan_time", "glitch_run"])
def test_bad_timestamps_inside_a_swing_are_rejected_samples_never_a_new_stream(name, bad):
    """Five repeated times, one sample stamped 0, one half a second early, non-finite times, a run of
    far-future outliers: each is rejected and the swing goes on (the stream is never restarted by them)."""
    t, y, _ = P.stream(PROF)
    e = _make(name)
    i = int(np.searchsorted(t, 1.3 + 0.3 * PROF.duration_s))  # 30 % into the swing
    before = _feed(e, t[:i], y[:i])[-1]
    bad_t = {"repeat5": [t[i - 1]] * 5, "zero": [0.0], "back0.5": [t[i - 1] - 0.5],
             "nan_time": [math.nan, math.inf, -math.inf], "glitch_run": [1e30, t[i - 1] + 1000.0, 1e30, 5e29]}[bad]
    held = [e.update(b, y[i]) for b in bad_t]
    assert all(not h.valid for h in held)
    assert all(h.progress == before.progress and h.swing_index == before.swing_index for h in held)
    after = _feed(e, t[i:], y[i:])
    assert all(a.valid for a in after)
    assert after[-1].progress > 0.9 and after[-1].swing_index == before.swing_index


@pytest.mark.parametrize("name", METHODS)
def test_a_dropout_of_values_with_a_running_clock_keeps_the_swing(name):
    """0.25 s of NaN thigh samples (longer than max_forward_gap_s) with good times: the first good sample
    after it is used at once and the swing goes on."""
    t, y, _ = P.stream(PROF)
    e = _make(name)
    i = int(np.searchsorted(t, 1.3 + 0.3 * PROF.duration_s))
    j = int(np.searchsorted(t, t[i] + 0.25))
    before = _feed(e, t[:i], y[:i])[-1]
    held = _feed(e, t[i:j], np.full(j - i, math.nan))
    assert all(not h.valid and h.progress == before.progress for h in held)
    after = _feed(e, t[j:], y[j:])
    assert all(a.valid for a in after)
    assert after[-1].progress > 0.9 and after[-1].swing_index == before.swing_index


@pytest.mark.parametrize("name", METHODS)
@pytest.mark.parametrize("jump_s", [1000.0, 0.5, -0.5])
def test_a_clock_that_jumps_and_goes_on_costs_one_held_sample_then_a_new_stream(name, jump_s):
    t, y, _ = P.stream(PROF)
    e = _make(name)
    _feed(e, t[:20], y[:20])  # pre-swing
    t2, y2, _ = P.stream(PROF, t0_s=t[19] + jump_s + 0.2 * PROF.duration_s)  # starts jump_s after t[19]
    out = _feed(e, t2, y2)
    assert not out[0].valid  # one held sample ...
    assert all(o.valid for o in out[1:])  # ... then the new clock is followed
    assert out[-1].progress > 0.9


def test_the_gate_rules_one_by_one():
    g = SampleGate(max_forward_gap_s=0.2, timing_confirm_samples=2)
    assert g.check(10.0, 1.0)[2] == ACCEPT
    assert g.check(10.1, 1.0)[2] == ACCEPT
    assert g.check(10.35, 1.0)[2] == REJECT  # 0.25 s forward > 0.2 s
    assert g.check(10.2, 1.0)[2] == ACCEPT  # the outlier did not move the clock
    assert g.check(10.2, 1.0)[2:] == (REJECT, "time not increasing (repeated)")
    assert g.check(10.25, float("nan"))[2] == REJECT  # a bad value ...
    assert g.last_t == 10.2 and g.clock_t == 10.25  # ... is not used, but its good time moves the clock on
    assert g.check(float("nan"), 1.0)[2] == REJECT and g.clock_t == 10.25  # no time: nothing moves
    assert g.check(10.4, 1.0)[2] == ACCEPT  # 0.2 s after the last accepted, 0.15 s after the clock
    # any number of repeats, zeros and outliers in a row: each one rejected sample, never a new stream
    bad = [10.4] * 20 + [0.0, 1e30, -1e30, 0.0, 10.3, 1e30, 0.0, 5.0, 1e30]
    assert [g.check(b, 1.0)[2] for b in bad] == [REJECT] * len(bad)
    assert g.check(10.41, 1.0)[2] == ACCEPT and g.last_t == 10.41
    # a clock restart: back, then on from there: the second sample confirms it
    assert g.check(9.1, 1.0)[2] == REJECT
    assert g.check(9.11, 1.0)[2] == NEW_STREAM and g.last_t == 9.11 and g.jump_s == pytest.approx(9.11 - 10.41)
    # a restart found between outliers (up to CANDIDATE_CLOCKS - 1 of them between two of its samples)
    acts = [g.check(x, 1.0)[2] for x in [0.0, 1e30, -5.0, 77.0, 0.01]]
    assert acts == [REJECT] * 4 + [NEW_STREAM] and g.last_t == 0.01


_TIMES = st.one_of(st.floats(-1e30, 1e30, allow_nan=False, allow_infinity=False),
                   st.sampled_from([0.0, 1e30, -1e30, 1000.0, -1000.0]))


@st.composite
def _timestamps(draw):
    """Regular stretches, far jumps either way, repeats and arbitrary finite values, interleaved."""
    n = draw(st.integers(1, 120))
    t = [draw(_TIMES)]
    for _ in range(n - 1):
        kind = draw(st.sampled_from(["step", "step", "repeat", "jump", "any"]))
        if kind == "step":
            t.append(t[-1] + draw(st.sampled_from([1 / 150, 1 / 25, 0.19, 0.21])))
        elif kind == "repeat":
            t.append(t[-1])
        elif kind == "jump":
            t.append(t[-1] + draw(st.sampled_from([-1e30, -1000.0, -1.5, -0.5, 0.5, 1000.0, 1e30])))
        else:
            t.append(draw(_TIMES))
    return t


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(times=_timestamps(), confirm=st.integers(1, 4), name=st.sampled_from(METHODS))
def test_no_sequence_of_timestamps_freezes_the_output_for_good(times, confirm, name):
    """Whatever came before, a clean stretch is used from its timing_confirm_samples-th sample on, or (when it
    starts less than max_forward_gap_s behind the last accepted sample) once it has passed that sample."""
    e = _make(name, PhaseConfig(timing_confirm_samples=confirm))
    rng = np.random.default_rng(len(times))
    for t in times:
        out = e.update(t, float(rng.uniform(-20.0, 60.0)))
        assert math.isfinite(out.progress) and 0.0 <= out.progress <= 1.0
    t0 = float(np.clip(times[-1], -1e6, 1e6)) + 0.1
    wait = confirm - 1 + int(0.2 * 150) + 1
    clean = [e.update(t0 + k / 150.0, 5.0) for k in range(wait + 5)]
    assert all(c.valid for c in clean[wait:])


@example(bad_dt=0.1)
@example(bad_dt=-0.1)
@example(bad_dt=-1e30)
@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(bad_dt=st.one_of(st.floats(-1e30, 1e30), st.sampled_from([0.0, 1e-9, 0.2, 0.21, -0.2, -50.0])))
def test_one_bad_time_in_a_clean_stream_is_one_rejected_sample_never_a_new_stream(bad_dt):
    """A clean 150 Hz stream with one bad timestamp put into it: never a new stream; the bad sample is the one
    rejected, except a time a little ahead (within max_forward_gap_s: it cannot be told from a real one), after
    which the real samples are held until they pass it (at most max_forward_gap_s)."""
    g = SampleGate(max_forward_gap_s=0.2, timing_confirm_samples=2)
    clean = 50.0 + np.arange(80) / 150.0
    acts = []
    for k, t in enumerate(clean):
        if k == 20:
            acts.append(g.check(clean[19] + bad_dt, 1.0)[2])
        acts.append(g.check(t, 1.0)[2])
    assert NEW_STREAM not in acts
    if not 0.0 < bad_dt <= 0.2:
        assert acts[20] == REJECT and acts.count(REJECT) == 1
    else:
        assert acts.count(REJECT) <= int(bad_dt * 150) + 1 and acts[-5:] == [ACCEPT] * 5


def test_a_method_fed_checked_samples_takes_them_as_they_come_and_refuses_nothing_else():
    """The controller checks samples with its own gate and feeds a method only those it accepted."""
    from obstacle_phase.phase.stream import feed_checked

    e = feed_checked(B.PhasePortraitEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                              mean_swing_duration_s=PROF.duration_s))
    t, y, _ = P.stream(PROF)
    out = _feed(e, t, y)
    assert all(o.valid for o in out) and out[-1].progress > 0.9
    with pytest.raises(TypeError, match="no sample gate"):
        feed_checked(object())
