"""The progress tracker (phase.method=tracker, issue 11): interface, robustness, monotone output, accuracy."""

import math

import numpy as np
import profiles as P
import pytest
from hypothesis import HealthCheck, given, settings
from method_checks import assert_a_bad_sample_is_held, assert_imports_no_heavy_modules, thigh_streams

from obstacle_phase.phase import PhaseConfig, PhaseEstimator, make_estimator, run_stream
from obstacle_phase.phase.config import TrackerConfig
from obstacle_phase.phase.tracker import ProgressTracker

PROF = P.SwingProfile(duration_s=0.8, min_deg=-12.0, peak_deg=60.0, peak_at=0.7, end_deg=40.0)
REF_THIGH, REF_KNEE = P.reference(PROF)


@pytest.fixture(scope="module")
def trk():
    return ProgressTracker(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                           expected_swing_s=PROF.duration_s)


def _rmse(x):
    return float(np.sqrt(np.mean(np.square(x))))


def test_importing_the_tracker_pulls_in_neither_torch_nor_snakemake_nor_hydra():
    assert_imports_no_heavy_modules("obstacle_phase.phase.tracker")


def test_make_estimator_builds_the_method_the_config_names():
    assert isinstance(make_estimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                     config=PhaseConfig(method="tracker")), ProgressTracker)
    assert isinstance(make_estimator(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                                     config=PhaseConfig()), PhaseEstimator)


def test_progress_is_zero_before_onset_then_follows_the_swing_within_5_percent(trk):
    # exact reference, noise-free, 150 Hz: every in-swing update within 5 % once the rise is confirmed
    t, y, p = P.stream(PROF)
    r = run_stream(trk, t, y)
    assert np.all(r["progress"][t < 1.3 - 0.02] == 0.0)  # nothing before the minimum
    on = r["onset"]
    first = int(np.argmax(on))
    assert 1.3 <= t[first] <= 1.3 + 0.1 * PROF.duration_s  # the rise is confirmed within 10 % of the swing
    err = r["progress"][on] - p[on]
    assert np.max(np.abs(err)) < 0.05, np.max(np.abs(err))
    assert r["progress"][-1] > 0.97


def test_progress_never_decreases_within_a_swing_even_under_noise(trk):
    rng = np.random.default_rng(3)
    t, y, _ = P.stream(PROF, sigma_deg=3.0, rng=rng)
    r = run_stream(trk, t, y)
    p = r["progress"][r["onset"]]
    assert np.all(np.diff(p) >= 0.0)


def test_a_false_onset_past_the_early_restart_window_is_dropped_when_the_thigh_falls_below_the_start(trk):
    # the stream opens on a rise like a swing's start (30 -> 40 deg in 0.2 s: the tracker takes it for an
    # onset and its progress passes restart_max_progress), then the stance's long descent to the real
    # minimum at 1.3 s. The descent lies far below the false start, where the reference never goes, so the
    # tracker must restart and follow the real swing (before the fix it ran on to 0.9 on the motion model and
    # stayed there: 91 % error)
    t = np.arange(0.0, 1.3 + PROF.duration_s + 1e-9, 1.0 / 150.0)
    p = np.clip((t - 1.3) / PROF.duration_s, 0.0, 1.0)
    y = PROF.thigh_at((t - 1.3) / PROF.duration_s)
    pre = t < 1.3
    tp = t[pre]
    y[pre] = np.where(tp < 0.2, 30.0 + 10.0 * np.sin(0.5 * np.pi * tp / 0.2) ** 2,
                      40.0 - 52.0 * np.sin(0.5 * np.pi * np.clip((tp - 0.2) / 1.1, 0.0, 1.0)) ** 2)
    r = run_stream(trk, t, y)
    assert r["progress"][pre].max() > PhaseConfig().restart_max_progress  # the false onset was taken
    sw = t >= 1.3
    err = r["progress"][sw] - p[sw]
    assert np.max(np.abs(err)) < 0.05, np.max(np.abs(err))


def test_noise_is_averaged_better_than_by_the_papers_estimator():
    # sigma 2 deg at 150 Hz on 6 random profiles, exact reference: the tracker, which averages the noise over
    # its belief, must at least halve the paper's estimator's pooled RMSE (a single-path DTW follows the noise);
    # both under 10 %
    rng = np.random.default_rng(11)
    errs = {"tracker": [], "paper": []}
    for k in range(6):
        prof = P.random_profile(np.random.default_rng(100 + k))
        rt, rk = P.reference(prof)
        t, y, p = P.stream(prof, sigma_deg=2.0, rng=rng)
        for name, est in (("tracker", ProgressTracker(reference_thigh_deg=rt, reference_knee_deg=rk,
                                                      expected_swing_s=prof.duration_s)),
                          ("paper", PhaseEstimator(reference_thigh_deg=rt, reference_knee_deg=rk))):
            r = run_stream(est, t, y)
            m = (t >= 1.3) & (t <= 1.3 + prof.duration_s)
            errs[name].append(r["progress"][m] - p[m])
    rm = {k: _rmse(np.concatenate(v)) for k, v in errs.items()}
    assert rm["tracker"] < 0.5 * rm["paper"] and rm["paper"] < 0.10, rm


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), 1e12, "x", None])
def test_a_bad_sample_is_reported_and_leaves_the_estimate_unchanged(trk, bad):
    assert_a_bad_sample_is_held(trk, PROF, bad)


def test_a_bad_reference_or_duration_raises_one_line_naming_it():
    with pytest.raises(ValueError, match="reference_thigh_deg"):
        ProgressTracker(reference_thigh_deg=[1.0, 2.0], reference_knee_deg=REF_KNEE)
    with pytest.raises(ValueError, match="expected_swing_s"):
        ProgressTracker(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE, expected_swing_s=0.0)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream=thigh_streams(max_samples=120, rates_hz=(25.0, 40.0, 150.0), faults=("value", "time")))
def test_update_never_raises_never_returns_nan_and_holds_on_bad_samples(trk, stream):
    trk.reset()
    last = trk.last
    for t, y in zip(*stream):
        out = trk.update(t, y)
        assert math.isfinite(out.progress) and 0.0 <= out.progress <= 1.0
        assert math.isfinite(out.knee_command_deg)
        good_value = math.isfinite(y) and abs(y) <= trk.config.max_abs_thigh_deg
        if not good_value:
            assert not out.valid
        if not out.valid:
            assert out._replace(valid=True, reason="") == last._replace(valid=True, reason="") and out.reason
        elif out.onset and last.onset and out.swing_index == last.swing_index:
            assert out.progress >= last.progress
        last = out


def test_the_occupied_ranges_drop_no_mass_the_full_grid_would_keep():
    # each update visits only each row's occupied cells; the same update over every cell of the grid (ranges
    # set to the whole row) must give the same belief, reservoir and output, at every update of a noisy swing
    from obstacle_phase.phase import tracker as T

    tr = ProgressTracker(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                         expected_swing_s=PROF.duration_s)
    seen = []

    def checked(f, i, *sample):
        full_f, full_i = f.copy(), i.copy()
        bel, lo, hi, res = T._carve.py_func(f, i)[0]
        full = T._carve.py_func(full_f, full_i)[0]
        full.lo[:] = 0
        full.hi[:] = bel.shape[2] - 1
        ok_full = T._step_kernel(full_f, full_i, *sample)
        ok = T._step_kernel(f, i, *sample)
        out, out_full = T._carve.py_func(f, i)[2].out, T._carve.py_func(full_f, full_i)[2].out
        assert ok == ok_full
        np.testing.assert_allclose(bel, full.bel, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(res, full.res, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(out, out_full, rtol=1e-9, atol=1e-12)
        inside = np.zeros(bel.shape, dtype=bool)
        for si, ri in np.ndindex(lo.shape):
            inside[si, ri, lo[si, ri]:hi[si, ri] + 1] = True
        assert not np.any(bel[~inside]), "mass outside the occupied ranges"
        seen.append(int(inside.sum()))
        return ok

    rng = np.random.default_rng(5)
    t, y, _ = P.stream(PROF, sigma_deg=1.0, rng=rng)
    orig = T._step
    T._step_kernel, T._step = orig, checked
    try:
        run_stream(tr, t, y)
    finally:
        T._step = orig
        del T._step_kernel
    assert len(seen) > 100 and min(seen) < tr._bel.size / 4  # the check ran, and the ranges do prune


@pytest.mark.parametrize("gain", [0.7, 1.45])
def test_a_swing_whose_rise_is_far_from_the_references_is_still_tracked_by_the_amplitude_tails(gain):
    # a rise 0.7x / 1.45x the reference's lies beyond the core amplitude grid (0.85-1.15): the tails keep the
    # progress RMSE under 9 %; with no tails it is at least 1.5x that (progress pinned near the reference's
    # peak while the thigh is beyond any amplitude the grid holds)
    big = P.SwingProfile(duration_s=0.8, min_deg=-12.0, peak_deg=-12.0 + 72.0 * gain, peak_at=0.7,
                         end_deg=-12.0 + 52.0 * gain)
    t, y, p = P.stream(big)
    on = (p > 0) & (p < 1)
    rmse = {}
    for name, cfg in [("tails", PhaseConfig()),
                      ("none", PhaseConfig(tracker=TrackerConfig(amplitude_tails=[], amplitude_prior_floor=0.0)))]:
        tr = ProgressTracker(reference_thigh_deg=REF_THIGH, reference_knee_deg=REF_KNEE,
                             expected_swing_s=PROF.duration_s, config=cfg)
        rmse[name] = _rmse(run_stream(tr, t, y)["progress"][on] - p[on])
    assert rmse["tails"] < 0.09, rmse
    assert rmse["none"] > 1.5 * rmse["tails"], rmse
