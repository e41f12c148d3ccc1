"""Timestamps never lock a progress method up (issue 11): far-future outliers, clock jumps and restarts.

Every method goes through the shared :class:`obstacle_phase.phase.stream.SampleGate`, so each test runs on
the paper's estimator, the baselines and the tracker.
"""

import math

import numpy as np
import profiles as P
import pytest
from hypothesis import HealthCheck, given, settings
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
    # the clock restarts at 0 s (more than a swing back) without reset(): the next crossing is tracked
    t2, y2, _ = P.stream(PROF, t0_s=0.2)
    second = _feed(e, t2, y2)
    assert all(s.valid for s in second[1:])
    assert "restart" in second[0].reason or second[0].valid
    assert second[0].progress == 0.0 and not second[0].onset
    assert second[-1].progress > 0.9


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
    g = SampleGate(max_forward_gap_s=0.2, restart_backward_s=1.0, timing_confirm_samples=2, max_held_samples=4)
    assert g.check(10.0, 1.0)[2] == ACCEPT
    assert g.check(10.1, 1.0)[2] == ACCEPT
    assert g.check(10.35, 1.0)[2] == REJECT  # 0.25 s forward > 0.2 s
    assert g.check(10.2, 1.0)[2] == ACCEPT  # the outlier did not move the clock
    assert g.check(10.2, 1.0)[2:] == (REJECT, "time not increasing")
    assert g.check(10.25, float("nan"))[2] == REJECT  # a bad value ...
    assert g.last_t == 10.2  # ... leaves the clock alone
    assert g.check(9.1, 1.0)[2] == NEW_STREAM  # back 1.1 s > 1 s: a restart
    assert g.last_t == 9.1
    # held on bad times at most max_held_samples samples in a row, whatever they are
    acts = [g.check(9.1 + 10.0 * (k + 1), 1.0)[2] for k in range(5)]
    assert acts == [REJECT] * 4 + [NEW_STREAM]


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


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(times=_timestamps(), max_held=st.integers(0, 6), name=st.sampled_from(METHODS))
def test_no_sequence_of_timestamps_freezes_the_output_longer_than_max_held_samples(times, max_held, name):
    e = _make(name, PhaseConfig(max_held_samples=max_held))
    rng = np.random.default_rng(len(times))
    run = worst = 0
    for t in times:
        out = e.update(t, float(rng.uniform(-20.0, 60.0)))
        assert math.isfinite(out.progress) and 0.0 <= out.progress <= 1.0
        run = 0 if out.valid else run + 1
        worst = max(worst, run)
    assert worst <= max_held
