"""What every progress method of the project is: the paper's DTW estimator and the baselines alike.

A control loop or a simulation holds a :class:`PhaseMethod` and calls ``update`` once per sample; nothing
else of the object is needed. ``update`` never raises: a sample it cannot use is reported in the returned
:class:`~obstacle_phase.phase.estimator.Estimate` (``valid=False`` with a ``reason``) and the last good
estimate is held.

Every method is built with keyword arguments only, in one order, each taking those it needs:
``reference_thigh_deg`` (the predicted thigh over the swing, deg), ``reference_knee_deg`` (the knee the command
is read from, deg), the swing duration (``mean_swing_duration_s`` of the training swings for the baselines,
``expected_swing_s``, the rate prior's centre, for the tracker), ``config`` (:class:`PhaseConfig`, None:
defaults), then the method's own tuning (``peak_drop_deg``). The paper's estimator:
``PhaseEstimator(reference_thigh_deg=..., reference_knee_deg=..., config=...)``.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from obstacle_phase.phase.estimator import Estimate


@runtime_checkable
class PhaseMethod(Protocol):
    """A real-time gait-progress method."""

    def reset(self) -> None:
        """Forget the stream: the next sample starts a new one."""

    def update(self, t_s, thigh_deg) -> Estimate:
        """The estimate after the sample (time ``t_s`` in seconds, thigh angle in degrees)."""
