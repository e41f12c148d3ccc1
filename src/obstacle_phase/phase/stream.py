"""Streamed samples: the one sample validation every progress method shares, the swing's sample buffer, and
:func:`run_stream`.

:class:`SampleGate` decides, for each ``(t_s, thigh_deg)`` fed to ``update``, whether the sample is used,
rejected (the estimator holds its last good estimate and reports why) or starts a new stream (the estimator
forgets its swing, as after ``reset()``, and uses the sample as the first of the new stream). The paper's
estimator, the baselines and the tracker all call it, so every method rejects the same samples.

Timestamps (one far-future timestamp used to be accepted, end the swing, and from then on every real
sample was "time not increasing": the knee command froze until ``reset()``):

- a sample ``dt`` after the last accepted one with ``0 < dt <= max_forward_gap_s`` is used;
- a forward jump beyond ``max_forward_gap_s`` (default 0.2 s: 5 periods at 25 Hz, the slowest rate of the paper,
  30 at 150 Hz, and about a third of a crossing swing, 0.4-0.8 s: no within-swing gap of a working stream is
  that long, and a prediction across a longer one would be a guess) is rejected as a bad timestamp, and so is
  a repeated or slightly earlier time;
- a clock that goes back by more than ``restart_backward_s`` (default 1 s, longer than any crossing swing) has
  restarted: the sample starts a new stream at once;
- a rejected timestamp is remembered: when ``timing_confirm_samples`` consecutive rejected samples follow each
  other plausibly (each ``0 < dt <= max_forward_gap_s`` after the previous one), the clock itself has jumped
  (a long dropout, a clock reset by less than a swing) and the newest of them starts a new stream. A single
  outlier (1e30 s, +1000 s) is only one rejected sample: the next real one follows the last accepted sample;
- whatever the timestamps, after ``max_held_samples`` consecutive timing rejections the next sample with a
  finite time starts a new stream, so no sequence of timestamps freezes the output for more than that many
  samples (at 25 Hz, default 4 samples = 0.16 s; at 150 Hz 27 ms).

A non-finite time, a non-finite or implausible angle (``|thigh| > max_abs_thigh_deg``) is rejected and leaves
the gate's state alone: such a sample carries no time to judge.
"""

from __future__ import annotations

import math
import time

import numpy as np

#: what :meth:`SampleGate.check` says about a sample
ACCEPT, REJECT, NEW_STREAM = 0, 1, 2


class SampleGate:
    """The shared sample validation (see module). ``check`` never raises.

    Parameters (the :class:`~obstacle_phase.phase.config.PhaseConfig` fields of the same names):
    max_abs_thigh_deg, max_forward_gap_s, restart_backward_s, timing_confirm_samples, max_held_samples.
    """

    __slots__ = ("_cand_n", "_cand_t", "_held", "last_t", "max_abs_deg", "max_forward_gap_s", "max_held_samples",
                 "restart_backward_s", "timing_confirm_samples")

    def __init__(self, max_abs_thigh_deg: float = 180.0, max_forward_gap_s: float = 0.2,
                 restart_backward_s: float = 1.0, timing_confirm_samples: int = 2, max_held_samples: int = 4):
        self.max_abs_deg = float(max_abs_thigh_deg)
        self.max_forward_gap_s = float(max_forward_gap_s)
        self.restart_backward_s = float(restart_backward_s)
        self.timing_confirm_samples = int(timing_confirm_samples)
        self.max_held_samples = int(max_held_samples)
        self.reset()

    @classmethod
    def from_config(cls, c) -> SampleGate:
        return cls(c.max_abs_thigh_deg, c.max_forward_gap_s, c.restart_backward_s, c.timing_confirm_samples,
                   c.max_held_samples)

    def reset(self) -> None:
        """A new stream: the next sample with a finite time is accepted whatever its time."""
        #: time of the last accepted sample, s (-inf: none since reset)
        self.last_t = -math.inf
        self._cand_t = math.nan
        self._cand_n = 0
        self._held = 0

    def check(self, t_s, thigh_deg) -> tuple[float, float, int, str]:
        """``(t, v, action, reason)``: ``action`` is ACCEPT, REJECT (``reason`` says why) or NEW_STREAM (the
        caller restarts its stream with this sample; ``reason`` says why). The gate's clock has already moved
        to ``t`` for ACCEPT and NEW_STREAM."""
        try:
            t = float(t_s)
            v = float(thigh_deg)
        except (TypeError, ValueError, OverflowError):
            return 0.0, 0.0, REJECT, "sample is not a number"
        if not math.isfinite(t):
            return t, v, REJECT, "time is not finite"
        if not math.isfinite(v):
            return t, v, REJECT, "thigh angle is not finite"
        if abs(v) > self.max_abs_deg:
            return t, v, REJECT, f"|thigh angle| above {self.max_abs_deg:g} deg"
        last = self.last_t
        dt = t - last
        if 0.0 < dt <= self.max_forward_gap_s or last == -math.inf:
            self._accept(t)
            return t, v, ACCEPT, ""
        if dt < -self.restart_backward_s:
            self._accept(t)
            return t, v, NEW_STREAM, f"clock went back {-dt:.3g} s (a restart): new stream"
        # a timing problem: a plausible run of such samples is a clock that jumped, not outliers
        dc = t - self._cand_t
        if self._cand_n > 0 and 0.0 < dc <= self.max_forward_gap_s:
            self._cand_n += 1
        else:
            self._cand_n = 1
        self._cand_t = t
        self._held += 1
        if self._cand_n >= self.timing_confirm_samples:
            self._accept(t)
            return t, v, NEW_STREAM, f"clock jumped {dt:.3g} s and went on from there: new stream"
        if self._held > self.max_held_samples:
            self._accept(t)
            return t, v, NEW_STREAM, f"{self._held - 1} samples held on bad times: new stream"
        if dt > 0.0:
            return t, v, REJECT, f"time jumped {dt:.3g} s (more than max_forward_gap_s)"
        return t, v, REJECT, "time not increasing"

    def _accept(self, t: float) -> None:
        self.last_t = t
        self._cand_t = math.nan
        self._cand_n = 0
        self._held = 0


class SwingBuffer:
    """The raw samples of the current swing (times s, angles deg) in two preallocated arrays, shared by the paper's
    estimator and the tracker. ``t[:k]``, ``v[:k]`` hold the samples since the swing's first one (``start``);
    when full, ``append`` keeps every other sample first (the time span is kept, the density halves: CS is
    resampled by time, so a long swing costs a fixed memory and never an allocation).
    """

    __slots__ = ("k", "t", "v")

    def __init__(self, capacity: int):
        #: sample times, s
        self.t = np.empty(int(capacity))
        #: thigh angles, deg
        self.v = np.empty(int(capacity))
        #: number of samples held
        self.k = 0

    def clear(self) -> None:
        self.k = 0

    def start(self, t: float, v: float) -> None:
        """The swing (if one starts) starts at this sample: it becomes the only one held."""
        self.t[0] = t
        self.v[0] = v
        self.k = 1

    def append(self, t: float, v: float) -> None:
        k = self.k
        if k == self.t.size:  # full: keep every other sample (CS is resampled by time anyway)
            half = (k + 1) // 2
            self.t[:half] = self.t[0:k:2]
            self.v[:half] = self.v[0:k:2]
            k = half
        self.t[k] = t
        self.v[k] = v
        self.k = k + 1


def run_stream(estimator, t_s, thigh_deg, reset: bool = True) -> dict[str, np.ndarray]:
    """Call ``estimator.update`` once per sample and collect the results.

    Parameters
    ----------
    estimator : a :class:`obstacle_phase.phase.PhaseEstimator` or any baseline of
        :mod:`obstacle_phase.phase.baselines` (anything with ``reset()`` and ``update(t_s, thigh_deg)``
        returning an object with ``progress``, ``knee_command_deg``, ``valid``).
    t_s : (K,) sample times, s.
    thigh_deg : (K,) thigh angles, degrees (bad samples are passed on; the estimator rejects them).
    reset : call ``estimator.reset()`` first (one stream = one crossing).

    Returns
    -------
    dict of (K,) arrays: ``progress`` (0..1), ``knee_command_deg`` (deg), ``valid`` (bool), ``latency_s``
    (wall time of each ``update`` call, s, from ``time.perf_counter``), ``onset`` (bool: the estimate belongs to
    a detected swing) and ``match_end`` (int, -1 where the estimator has none).
    """
    t_s = np.asarray(t_s, dtype=np.float64).ravel()
    thigh_deg = np.asarray(thigh_deg, dtype=np.float64).ravel()
    if t_s.shape != thigh_deg.shape:
        raise ValueError(f"run_stream: t_s and thigh_deg must have the same length, got {t_s.size} and "
                         f"{thigh_deg.size}")
    k = t_s.size
    progress = np.zeros(k)
    knee = np.zeros(k)
    valid = np.zeros(k, dtype=bool)
    latency = np.zeros(k)
    onset = np.zeros(k, dtype=bool)
    match_end = np.full(k, -1, dtype=np.int64)
    if reset:
        estimator.reset()
    clock = time.perf_counter
    update = estimator.update
    for i in range(k):
        t0 = clock()
        e = update(t_s[i], thigh_deg[i])
        latency[i] = clock() - t0
        progress[i] = e.progress
        knee[i] = e.knee_command_deg
        valid[i] = e.valid
        onset[i] = getattr(e, "onset", False)
        match_end[i] = getattr(e, "match_end", -1)
    return {"progress": progress, "knee_command_deg": knee, "valid": valid, "latency_s": latency,
            "onset": onset, "match_end": match_end}
