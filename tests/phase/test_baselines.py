"""Baselines on clean streams behave as their papers say (issue 3, section 4)."""

import math

import default_trials as D
import numpy as np
import profiles as P
import pytest

from obstacle_phase.phase import run_stream
from obstacle_phase.phase.baselines import (
    PhasePortraitEstimator,
    PiecewiseLinearEstimator,
    TimeBasedEstimator,
)

PROF = P.SwingProfile(duration_s=0.8, min_deg=-12.0, peak_deg=60.0, peak_at=0.7, end_deg=40.0)
TH, KN = P.reference(PROF)


def _rmse(e):
    return float(np.sqrt(np.mean(e**2)))


def test_time_based_is_exact_at_the_mean_duration_and_drifts_linearly_when_the_swing_is_faster():
    # Kang et al. 2021 via the paper II-C: TBE "struggles with dynamic changes in walking speed"
    t, y, tp = P.stream(PROF)
    r = run_stream(TimeBasedEstimator(reference_knee_deg=KN, mean_swing_duration_s=PROF.duration_s), t, y)
    on = r["onset"]
    assert np.max(np.abs(r["progress"][on] - tp[on])) < 0.005
    fast = P.SwingProfile(duration_s=0.64, min_deg=-12.0, peak_deg=60.0, peak_at=0.7, end_deg=40.0)
    t, y, tp = P.stream(fast)
    r = run_stream(TimeBasedEstimator(reference_knee_deg=KN, mean_swing_duration_s=PROF.duration_s), t, y)
    mid = (tp > 0.2) & (tp < 0.95)
    # a 20 % shorter swing: estimate = 0.8 x true progress, the error growing linearly with progress
    np.testing.assert_allclose(r["progress"][mid], 0.8 * tp[mid], atol=0.01)


def test_piecewise_linear_is_exact_at_the_extrema_and_wrong_in_between():
    # Cheng et al. 2024 (paper's introduction): linear interpolation between extrema "introduces a certain
    # degree of error in the predicted progression"
    t, y, tp = P.stream(PROF)
    r = run_stream(PiecewiseLinearEstimator(reference_thigh_deg=TH, reference_knee_deg=KN), t, y)
    i_peak = int(np.argmax(y))
    assert abs(r["progress"][i_peak] - tp[i_peak]) < 0.02
    assert abs(r["progress"][-1] - 1.0) < 0.01
    mid = (tp > 0.2) & (tp < 0.6)
    err = np.abs(r["progress"][mid] - tp[mid])
    # the thigh rises like a half cosine, not linearly: several % off mid-rise
    assert err.max() > 0.05 and err.max() < 0.25


def test_phase_portrait_phase_rises_monotonically_and_nearly_linearly_across_speeds():
    # Quintero et al. 2018: the thigh phase-portrait angle is monotone in time and nearly linear in it
    for dur in (0.7, 0.8, 0.9):
        prof = P.SwingProfile(duration_s=dur, min_deg=-12.0, peak_deg=60.0, peak_at=0.7, end_deg=40.0)
        t, y, tp = P.stream(prof)
        est = PhasePortraitEstimator(reference_thigh_deg=TH, reference_knee_deg=KN, mean_swing_duration_s=0.8,
                                     config=None)
        est.config.monotone = False  # look at the raw phase variable
        r = run_stream(est, t, y)
        on = r["onset"]
        p = r["progress"][on]
        assert np.all(np.diff(p) >= -1e-9)
        assert _rmse(p - tp[on]) < 0.08


@pytest.mark.parametrize("cls", ["time", "pwl", "portrait"])
def test_baselines_reject_bad_samples_like_the_estimator(cls):
    est = {"time": lambda: TimeBasedEstimator(reference_knee_deg=KN, mean_swing_duration_s=0.8),
           "pwl": lambda: PiecewiseLinearEstimator(reference_thigh_deg=TH, reference_knee_deg=KN),
           "portrait": lambda: PhasePortraitEstimator(reference_thigh_deg=TH, reference_knee_deg=KN,
                                                      mean_swing_duration_s=0.8)}[cls]()
    t, y, _ = P.stream(PROF)
    for a, b in zip(t[:70], y[:70]):
        good = est.update(a, b)
    for bad_t, bad_y in ((t[70], float("nan")), (t[70], float("inf")), (t[69], y[70]), (t[70], 1e9)):
        e = est.update(bad_t, bad_y)
        assert not e.valid and e._replace(valid=True, reason="") == good
    assert math.isfinite(est.update(t[70], y[70]).progress)


def _default_trial_rmse():
    from obstacle_phase.phase import PhaseEstimator

    mean_d = D.mean_train_duration_s()
    errs = {}
    for tr in D.test_trials():
        for name, est in (("dtw", PhaseEstimator(reference_thigh_deg=tr.ref_thigh_deg,
                                                 reference_knee_deg=tr.ref_knee_deg)),
                          ("time", TimeBasedEstimator(reference_knee_deg=tr.ref_knee_deg,
                                                      mean_swing_duration_s=mean_d)),
                          ("pwl", PiecewiseLinearEstimator(reference_thigh_deg=tr.ref_thigh_deg,
                                                           reference_knee_deg=tr.ref_knee_deg)),
                          ("portrait", PhasePortraitEstimator(reference_thigh_deg=tr.ref_thigh_deg,
                                                              reference_knee_deg=tr.ref_knee_deg,
                                                              mean_swing_duration_s=mean_d))):
            r = run_stream(est, tr.t_s, tr.thigh_deg)
            errs.setdefault(name, []).append(r["progress"] - tr.progress)
    return {k: _rmse(np.concatenate(v)) for k, v in errs.items()}


def test_baselines_on_the_default_trials_are_worse_than_the_estimator_but_sane():
    rmse = _default_trial_rmse()
    for name in ("time", "pwl"):
        assert rmse["dtw"] < rmse[name] < 0.25, rmse
    assert rmse["portrait"] < 0.25, rmse


def test_the_phase_portrait_baseline_is_worse_than_the_estimator_on_the_default_trials():
    # with the trailing swing durations drawn as the Awinda laps vary (issue 10) the portrait is worse again:
    # 1.44 % against 0.87 % progress RMSE (it was a strict xfail at 0.76 % vs 0.88 % with the fixed durations)
    rmse = _default_trial_rmse()
    assert rmse["dtw"] < rmse["portrait"], rmse
