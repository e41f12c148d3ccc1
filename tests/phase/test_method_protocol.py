"""``phase.PhaseMethod``: the estimator and every baseline are one kind of object to their callers."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from obstacle_phase.phase import Estimate, PhaseConfig, PhaseEstimator, PhaseMethod, make_estimator
from obstacle_phase.phase.baselines import (
    PhasePortraitEstimator,
    PiecewiseLinearEstimator,
    TimeBasedEstimator,
)
from obstacle_phase.phase.tracker import ProgressTracker

#: the order every method's constructor takes its arguments in (phase/method.py); each takes those it needs
ORDER = ("reference_thigh_deg", "reference_knee_deg", "mean_swing_duration_s", "expected_swing_s", "config",
         "peak_drop_deg")
BUILDERS = [PhaseEstimator, ProgressTracker, TimeBasedEstimator, PiecewiseLinearEstimator, PhasePortraitEstimator,
            make_estimator]


def test_the_estimator_the_tracker_and_the_baselines_are_phase_methods():
    thigh = 40 * np.sin(np.linspace(0, np.pi, 100))
    knee = 60 * np.sin(np.linspace(0, np.pi, 100))
    methods = [PhaseEstimator(reference_thigh_deg=thigh, reference_knee_deg=knee, config=PhaseConfig()),
               TimeBasedEstimator(reference_knee_deg=knee, mean_swing_duration_s=0.8),
               PiecewiseLinearEstimator(reference_thigh_deg=thigh, reference_knee_deg=knee),
               PhasePortraitEstimator(reference_thigh_deg=thigh, reference_knee_deg=knee, mean_swing_duration_s=0.8),
               ProgressTracker(reference_thigh_deg=thigh, reference_knee_deg=knee, expected_swing_s=0.8)]
    for m in methods:
        assert isinstance(m, PhaseMethod), type(m).__name__
        m.reset()
        assert isinstance(m.update(0.0, 1.0), Estimate)
    assert not isinstance(object(), PhaseMethod)


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_every_constructor_takes_keywords_only_in_the_shared_order(build):
    params = [p for p in inspect.signature(build).parameters.values() if p.name != "self"]
    assert params and all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in params), params
    names = [p.name for p in params]
    assert set(names) <= set(ORDER), names
    assert names == sorted(names, key=ORDER.index)
    # every method reads its references from these two names (the time-based one needs only the knee)
    assert "reference_knee_deg" in names


def test_a_positional_reference_is_refused():
    thigh = 40 * np.sin(np.linspace(0, np.pi, 100))
    with pytest.raises(TypeError):
        PiecewiseLinearEstimator(thigh, thigh)
