"""What every progress method of the project is and stands on: the paper's DTW estimator, the tracker and the
baselines alike.

A control loop or a simulation holds a :class:`PhaseMethod` and calls ``update`` once per sample; nothing
else of the object is needed. ``update`` never raises: a sample it cannot use is reported in the returned
:class:`Estimate` (``valid=False`` with a ``reason``) and the last good estimate is held.

Every method is built with keyword arguments only, in one order, each taking those it needs:
``reference_thigh_deg`` (the predicted thigh over the swing, deg), ``reference_knee_deg`` (the knee the command
is read from, deg), the swing duration (``mean_swing_duration_s`` of the training swings for the baselines,
``expected_swing_s``, the rate prior's centre, for the tracker), ``config`` (:class:`PhaseConfig`, None:
defaults), then the method's own tuning (``peak_drop_deg``). The paper's estimator:
``PhaseEstimator(reference_thigh_deg=..., reference_knee_deg=..., config=...)``.

The floor every method is built on (the methods, :mod:`~obstacle_phase.phase.estimator`,
:mod:`~obstacle_phase.phase.tracker` and :mod:`~obstacle_phase.phase.baselines`, import none of each other):

- :class:`Estimate`, the result of every ``update``;
- :func:`checked_reference`: a reference trajectory as every method accepts it (finite, 1-D, long enough, in
  the joint's physical range);
- :class:`GatedMethod`: the prologue of every ``update`` (the shared :class:`~obstacle_phase.phase.stream.
  SampleGate`; a rejected sample repeats the last estimate; a new stream resets the method; a gap longer than
  ``max_gap_s`` ends the swing), so that every method treats a sample the same way.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from obstacle_phase.errors import DataError
from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.phase.stream import NEW_STREAM, REJECT, SampleGate


class Estimate(NamedTuple):
    """One update's result. Angles in degrees, progress as a share of the crossing swing (0..1)."""

    #: gait progress in the current crossing swing, 0 before onset
    progress: float
    #: predicted knee at the progress index, degrees
    knee_command_deg: float
    #: False for a rejected sample; every other field then holds the last good estimate
    valid: bool
    #: best match end, 0-based index into RS' (extension included); -1 before the first match
    match_end: int
    #: (t_y deg, s_y, s_x) of the best match
    params: tuple
    #: "short" (Case 1), "long" (Case 2) or "none" before onset
    extension: str
    #: why the sample was rejected ("" when valid)
    reason: str = ""
    #: the swing has started (onset detected) at or before this sample
    onset: bool = False
    #: index of the swing since reset (increments at each onset, restarts included); -1 before the first
    swing_index: int = -1
    #: normalised DTW cost of the best match (mean absolute difference per path cell, degrees)
    cost: float = 0.0
    #: DTW evaluations spent on this update
    evaluations: int = 0

    @property
    def in_swing(self) -> bool:
        """Alias of :attr:`onset`: the estimate belongs to a detected swing."""
        return self.onset


@runtime_checkable
class PhaseMethod(Protocol):
    """A real-time gait-progress method."""

    def reset(self) -> None:
        """Forget the stream: the next sample starts a new one."""

    def update(self, t_s, thigh_deg) -> Estimate:
        """The estimate after the sample (time ``t_s`` in seconds, thigh angle in degrees)."""


def checked_reference(values, name: str, min_len: int, config: PhaseConfig) -> np.ndarray:
    """``values`` as a contiguous float64 array: ``ValueError`` unless a finite 1-D array of at least
    ``min_len`` numbers, :class:`~obstacle_phase.errors.DataError` (one line) unless in the config's physical
    range of its joint (``reference_thigh_min_deg`` ...; the joint is the knee when ``name`` says so): a
    reference of 1e29 deg is not a gait."""
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a 1-D array of numbers, got {type(values).__name__}") from None
    if arr.ndim != 1 or arr.size < min_len or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected a finite 1-D array of at least {min_len} values, "
                         f"got shape {arr.shape} with {int(np.sum(~np.isfinite(arr)))} non-finite values")
    arr = np.ascontiguousarray(arr)
    joint = "knee" if "knee" in name else "thigh"
    lo, hi = getattr(config, f"reference_{joint}_min_deg"), getattr(config, f"reference_{joint}_max_deg")
    if arr.size and (arr.min() < lo or arr.max() > hi):
        raise DataError(f"{name}: expected degrees in [{lo:g}, {hi:g}] (phase.reference_{joint}_min_deg/max_deg), "
                        f"got values from {float(arr.min()):.6g} to {float(arr.max()):.6g}")
    return arr


class GatedMethod:
    """The ``update`` every method shares: the sample gate, then the method's own step.

    A subclass sets ``reference_knee_deg`` and calls :meth:`_init_gate` in its constructor, calls
    :meth:`_reset_stream` in its ``reset``, and implements :meth:`_on_gap` (a gap longer than ``max_gap_s``
    cannot lie inside one crossing swing: forget the swing, look for a new onset) and :meth:`_advance` (one
    accepted sample: the new :class:`Estimate`).
    """

    reference_knee_deg: np.ndarray

    def _init_gate(self, config: PhaseConfig) -> None:
        self._gate = SampleGate.from_config(config)
        self._max_gap = float(config.max_gap_s)

    def _reset_stream(self) -> None:
        """A new stream: the gate forgets its clock; no swing, no estimate yet (the idle one)."""
        self._gate.reset()
        self._last_t = -math.inf
        self._in_swing = False
        self._swing_index = -1
        self._last = self._idle()

    def _idle(self) -> Estimate:
        """The estimate outside a swing: progress 0, the reference knee's first value."""
        return Estimate(0.0, float(self.reference_knee_deg[0]), True, -1, (0.0, 1.0, 0.0), "none",
                        swing_index=self._swing_index)

    @property
    def last(self) -> Estimate:
        """The most recent estimate (the one a rejected sample repeats)."""
        return self._last

    def update(self, t_s, thigh_deg) -> Estimate:
        """Feed one sample (time s, thigh angle deg); return the current :class:`Estimate`. Never raises."""
        t, v, action, problem = self._gate.check(t_s, thigh_deg)
        if action == REJECT:
            return self._last._replace(valid=False, reason=problem)
        if action == NEW_STREAM:  # the clock restarted or jumped (stream.SampleGate): as after reset()
            self.reset()
            self._gate.check(t, v)
        prev_t = self._last_t
        try:
            if t - prev_t > self._max_gap and prev_t > -math.inf:
                self._on_gap()
            self._last_t = t
            est = self._advance(t, v, prev_t)
        except Exception as exc:  # noqa: BLE001  # pragma: no cover - defensive: a control loop must never see an exception
            return self._last._replace(valid=False, reason=f"internal error: {type(exc).__name__}")
        self._last = est
        return est

    def reset(self) -> None:  # pragma: no cover - every method has its own
        raise NotImplementedError

    def _on_gap(self) -> None:  # pragma: no cover - every method has its own
        raise NotImplementedError

    def _advance(self, t: float, v: float, prev_t: float) -> Estimate:  # pragma: no cover - every method has its own
        raise NotImplementedError
