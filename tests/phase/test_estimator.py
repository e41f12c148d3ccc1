"""PhaseEstimator API, onset, extension rule, robustness (issue 3, sections 1 and 3)."""

import itertools
import math

import numpy as np
import profiles as P
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from method_checks import assert_a_bad_sample_is_held, assert_imports_no_heavy_modules, thigh_streams

from obstacle_phase.phase import PhaseConfig, PhaseEstimator, run_stream
from obstacle_phase.phase.config import PhaseConfig as _PC  # noqa: F401  (same object, imported by path)

PROF = P.SwingProfile(duration_s=0.8, min_deg=-12.0, peak_deg=60.0, peak_at=0.7, end_deg=40.0)
REF_THIGH, REF_KNEE = P.reference(PROF)


@pytest.fixture(scope="module")
def est():
    return PhaseEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE)


def test_importing_the_estimator_pulls_in_neither_torch_nor_snakemake_nor_hydra():
    assert_imports_no_heavy_modules("obstacle_phase.phase", "obstacle_phase.phase.baselines")


def test_update_returns_the_documented_fields(est):
    t, y, _ = P.stream(PROF)
    est.reset()
    for ti, yi in zip(t, y):
        e = est.update(ti, yi)
    assert isinstance(e.progress, float) and 0.95 <= e.progress <= 1.0
    assert isinstance(e.knee_command_deg, float)
    assert e.valid is True and e.reason == ""
    assert isinstance(e.match_end, int) and est.config.l1 <= e.match_end < est.config.l1 + REF_THIGH.size
    t_y, s_y, s_x = e.params
    assert all(math.isfinite(v) for v in (t_y, s_y, s_x))
    assert est.config.sy_min <= s_y <= est.config.sy_max and s_x > 0
    assert e.extension == "long" and e.onset and e.in_swing and e.swing_index == 0


def test_progress_is_zero_before_onset_and_onset_is_found_within_a_few_percent(est):
    t, y, tp = P.stream(PROF)
    r = run_stream(est, t, y)
    pre = tp == 0
    assert np.all(r["progress"][pre] == 0.0)
    first = int(np.argmax(r["onset"]))
    # the thigh must rise by onset.rise_deg from a zero-velocity minimum: a delay of a few samples
    assert 0 < tp[first] < 0.05
    assert not r["onset"][:first].any()


def test_knee_command_is_the_reference_knee_at_the_progress_index(est):
    t, y, _ = P.stream(PROF)
    r = run_stream(est, t, y)
    idx = np.round(r["progress"] * (REF_KNEE.size - 1)).astype(int)
    np.testing.assert_array_equal(r["knee_command_deg"], REF_KNEE[idx])


def test_extension_is_short_for_the_first_three_updates_and_long_after_five_above_30_percent(est):
    t, y, _ = P.stream(PROF)
    est.reset()
    history = [est.update(a, b) for a, b in zip(t, y)]
    swing = [e for e in history if e.onset]
    c = est.config
    assert all(e.extension == "short" for e in swing[: c.short_first_updates])
    above = 0
    for prev, e in itertools.pairwise(swing):
        above = above + 1 if prev.progress > c.long_progress_threshold else 0
        expected = "long" if above >= c.long_consecutive_updates else "short"
        assert e.extension == expected
    assert swing[-1].extension == "long"


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), 1e12, -500.0, "x", None])
def test_a_bad_sample_is_reported_and_leaves_the_estimate_unchanged(est, bad):
    assert_a_bad_sample_is_held(est, PROF, bad)


@pytest.mark.parametrize("dt", [0.0, -0.01, -0.9])
def test_repeated_or_backwards_time_is_rejected(est, dt):
    # (a clock that goes back and on from there is a restart, a new stream: tests/phase/test_timestamps.py)
    t, y, _ = P.stream(PROF)
    est.reset()
    for a, b in zip(t[:60], y[:60]):
        good = est.update(a, b)
    e = est.update(t[59] + dt, y[60])
    assert not e.valid and "time" in e.reason
    assert e.progress == good.progress and e.match_end == good.match_end


def test_a_constant_stream_never_starts_a_swing(est):
    est.reset()
    for i in range(300):
        e = est.update(i / 150.0, 12.5)
        assert e.valid and e.progress == 0.0 and not e.onset


@pytest.mark.parametrize("bad_ref", [[1.0] * 7, [[1.0] * 10] * 2, [1.0] * 9 + [float("nan")], "abc", None])
def test_a_bad_reference_raises_one_line_naming_the_argument(bad_ref):
    with pytest.raises(ValueError, match="reference_thigh_deg") as err:
        PhaseEstimator(reference_thigh_deg=bad_ref, reference_knee_deg=REF_KNEE)
    assert "\n" not in str(err.value)


def test_buffers_are_allocated_once_not_per_update(est):
    bufs = [est._buf.t, est._buf.v, est._cs, *est._work, est._scratch, est._out]
    ids = [id(b) for b in bufs]
    t, y, _ = P.stream(PROF)
    run_stream(est, t, y)
    run_stream(est, t, y)
    assert [id(b) for b in (est._buf.t, est._buf.v, est._cs, *est._work, est._scratch, est._out)] == ids


def test_a_long_swing_keeps_working_when_the_sample_buffer_fills():
    cfg = PhaseConfig(max_swing_samples=64)
    e = PhaseEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE, config=cfg)
    t, y, tp = P.stream(PROF, rate_hz=400.0)  # 390 samples into a 64-sample buffer
    r = run_stream(e, t, y)
    assert r["valid"].all()
    on = r["onset"]
    assert np.sqrt(np.mean((r["progress"][on] - tp[on]) ** 2)) < 0.03


def test_grid_search_config_runs_the_exhaustive_search():
    e = PhaseEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                       config=PhaseConfig(search="grid"))
    t, y, tp = P.stream(PROF)
    r = run_stream(e, t[::3], y[::3])
    evals = [e.update(t[-1] + 1.0, y[-1]).evaluations]
    assert evals[0] > 300  # every grid point was tried
    assert np.sqrt(np.mean((r["progress"] - tp[::3]) ** 2)) < 0.02


def test_run_stream_returns_one_value_per_sample_and_latencies():
    e = PhaseEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE)
    t, y, _ = P.stream(PROF)
    r = run_stream(e, t, y)
    for key in ("progress", "knee_command_deg", "valid", "latency_s", "onset", "match_end"):
        assert r[key].shape == t.shape
    assert np.all(r["latency_s"] > 0)
    with pytest.raises(ValueError, match="same length"):
        run_stream(e, t, y[:-1])


# ---------------------------------------------------------------- property tests (hypothesis)
# Hypothesis draws the structure (kinds, sizes, where the bad samples go, their values); the bulk values come
# from a NumPy generator seeded by a drawn integer, which keeps thousands of examples within seconds.
@st.composite
def _references(draw):
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    m = draw(st.integers(8, 300))
    shape = draw(st.sampled_from(["swing", "random", "constant"]))
    if shape == "swing":
        ref = P.SwingProfile(peak_deg=draw(st.floats(5, 90))).thigh_at(np.linspace(0, 1, m))
    elif shape == "random":
        ref = rng.uniform(-90, 120, m)
    else:
        ref = np.full(m, draw(st.floats(-90, 120)))
    return ref, np.linspace(0, 90, draw(st.integers(2, 200)))


def _check_stream(e, stream, monotone):
    last = e.last
    for t, y in zip(*stream):
        out = e.update(t, y)
        for v in (out.progress, out.knee_command_deg, out.cost, *out.params):
            assert math.isfinite(v)
        assert 0.0 <= out.progress <= 1.0
        good_value = math.isfinite(t) and math.isfinite(y) and abs(y) <= e.config.max_abs_thigh_deg
        # a bad value is always rejected; a good value with a bad time is rejected or starts a new stream
        # (stream.SampleGate, tested on its own in test_timestamps.py)
        if not good_value:
            assert not out.valid
        if not out.valid:
            # a rejected sample leaves every field of the estimate as it was
            assert out._replace(valid=True, reason="") == last._replace(valid=True, reason="")
            assert out.reason
            assert good_value or "time" in out.reason or "thigh" in out.reason or "number" in out.reason
        else:
            # within one detected swing progress never decreases (a false onset that is abandoned early
            # returns to the pre-onset state, onset=False, and the next onset is a new swing)
            if monotone and out.onset and last.onset and out.swing_index == last.swing_index:
                assert out.progress >= last.progress
        last = out


_SHARED = {}


def _shared(monotone):
    if monotone not in _SHARED:
        _SHARED[monotone] = PhaseEstimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                           config=PhaseConfig(monotone=monotone))
    return _SHARED[monotone]


@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream=thigh_streams(), monotone=st.booleans())
def test_update_never_raises_never_returns_nan_and_rejects_exactly_the_bad_samples(stream, monotone):
    e = _shared(monotone)
    e.reset()
    _check_stream(e, stream, monotone)


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ref=_references(), stream=thigh_streams(), monotone=st.booleans())
def test_any_reference_of_length_8_or_more_gives_finite_progress_in_range(ref, stream, monotone):
    _check_stream(PhaseEstimator(reference_thigh_deg=ref[0], reference_knee_deg=ref[1],
                                 config=PhaseConfig(monotone=monotone)), stream, monotone)
