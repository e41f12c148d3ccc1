"""Streamed samples: the one sample validation every progress method shares, the swing's sample buffer, and
:func:`run_stream`.

:class:`SampleGate` decides, for each ``(t_s, thigh_deg)`` fed to ``update``, whether the sample is used,
rejected (the estimator holds its last good estimate and reports why) or starts a new stream (the estimator
forgets its swing, as after ``reset()``, and uses the sample as the first of the new stream). The paper's
estimator, the baselines and the tracker all call it, so every method rejects the same samples.

Timestamps: a bad timestamp is ONE rejected sample, never a new clock; only a clock that restarted or
jumped, and goes on from its new time, starts a new stream (the safety contract of ``docs/control.md``):

- a sample ``dt`` after the last accepted one with ``0 < dt <= max_forward_gap_s`` is used (default 0.2 s: 5
  periods at 25 Hz, the slowest rate of the paper, 30 at 150 Hz, and about a third of a crossing swing, 0.4-0.8
  s: no within-swing gap of a working stream is that long, and a prediction across a longer one would be a
  guess);
- a non-finite, repeated, earlier or far-ahead (beyond ``max_forward_gap_s``) time is a rejected sample: the
  gate's clock stays where it was, so the next real sample follows the last accepted one (one sample stamped
  1e30 s, +1000 s or 0 s, or any number of repeated times, costs those samples and nothing else);
- a rejected time starts a *candidate clock*; when ``timing_confirm_samples`` rejected samples follow each
  other plausibly (each ``0 < dt <= max_forward_gap_s`` after the previous one of the same candidate), the
  clock itself has restarted or jumped (a reboot, a clock reset, a long dropout) and the newest of them starts
  a new stream (a clock that is behind the last accepted sample by at most ``max_forward_gap_s``, after an
  accepted sample that was stamped a little ahead or a small clock correction, is not a restart: it is waited
  for, at most that long, and goes on as the same stream). Up to :data:`CANDIDATE_CLOCKS` candidates are followed at once (a new one replaces the least
  confirmed, oldest first), so a restarted clock is found even when up to ``CANDIDATE_CLOCKS - 1`` outliers
  come between its samples. Hence no sequence of timestamps freezes the output for good: from any state, a
  clean stretch (each sample ``0 < dt <= max_forward_gap_s`` after the one before) is used from its
  ``timing_confirm_samples``-th sample on, or, when it starts at most ``max_forward_gap_s`` behind the last
  accepted sample, once it has passed that sample's time;
- a sample with a good time and a bad value (non-finite, or ``|thigh| > max_abs_thigh_deg``) is rejected, but
  its time, when it follows the clock plausibly, moves the clock on (:attr:`SampleGate.clock_t`): a dropout of
  values with a running clock is not a time jump, and the first good sample after it is used however long the
  dropout was (the methods' own ``max_gap_s`` decides whether their swing survives it). A sample whose time is
  not a number carries no time: it leaves the gate's state alone.
"""

from __future__ import annotations

import math
import time

import numpy as np

#: what :meth:`SampleGate.check` says about a sample
ACCEPT, REJECT, NEW_STREAM = 0, 1, 2
#: candidate clocks followed at once (see module)
CANDIDATE_CLOCKS = 4


class SampleGate:
    """The shared sample validation (see module). ``check`` never raises.

    Parameters (the :class:`~obstacle_phase.phase.config.PhaseConfig` fields of the same names):
    max_abs_thigh_deg, max_forward_gap_s, timing_confirm_samples; and ``min_interval_s`` (default 0: off; the
    crossing controller's ``min_sample_interval_s``): a sample less than this after the last accepted one is
    rejected and starts no candidate clock (a clock in another unit, e.g. ks or one scaled to subnormal
    numbers, would otherwise be taken as a valid stream on which no swing is ever seen).

    Attributes: ``last_t`` (time of the last accepted sample, s; -inf since reset), ``clock_t`` (the latest
    time the clock is known to have reached: ``last_t``, or later by the good times of samples rejected for
    their values), ``jump_s`` (on NEW_STREAM: the new time minus the old ``last_t``, s; negative: a restart).
    """

    __slots__ = ("_cand_n", "_cand_t", "_n_cand", "clock_t", "jump_s", "last_t", "max_abs_deg",
                 "max_forward_gap_s", "min_interval_s", "timing_confirm_samples")

    def __init__(self, max_abs_thigh_deg: float = 180.0, max_forward_gap_s: float = 0.2,
                 timing_confirm_samples: int = 2, min_interval_s: float = 0.0):
        self.max_abs_deg = float(max_abs_thigh_deg)
        self.max_forward_gap_s = float(max_forward_gap_s)
        self.min_interval_s = float(min_interval_s)
        self.timing_confirm_samples = int(timing_confirm_samples)
        self._cand_t = [math.nan] * CANDIDATE_CLOCKS
        self._cand_n = [0] * CANDIDATE_CLOCKS
        self.reset()

    @classmethod
    def from_config(cls, c, min_interval_s: float = 0.0) -> SampleGate:
        return cls(c.max_abs_thigh_deg, c.max_forward_gap_s, c.timing_confirm_samples, min_interval_s)

    def reset(self) -> None:
        """A new stream: the next sample with a finite time is accepted whatever its time."""
        self.last_t = -math.inf
        self.clock_t = -math.inf
        self.jump_s = 0.0
        self._clear_candidates()

    def _clear_candidates(self) -> None:
        self._n_cand = 0
        for j in range(CANDIDATE_CLOCKS):
            self._cand_n[j] = 0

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
        last = self.last_t
        dt = t - last
        if not (math.isfinite(v) and abs(v) <= self.max_abs_deg):
            dc = t - self.clock_t
            if 0.0 < dc <= self.max_forward_gap_s:  # a good time: the clock runs on through a value dropout
                self.clock_t = t
            if not math.isfinite(v):
                return t, v, REJECT, "thigh angle is not finite"
            return t, v, REJECT, f"|thigh angle| above {self.max_abs_deg:g} deg"
        if 0.0 < dt < self.min_interval_s:
            return t, v, REJECT, (f"time step {dt:.3g} s below the shortest sample interval {self.min_interval_s:g} s "
                                  "(a clock in another unit?)")
        if 0.0 < dt <= self.max_forward_gap_s or last == -math.inf:
            self._accept(t)
            return t, v, ACCEPT, ""
        if dt > 0.0 and 0.0 < t - self.clock_t <= self.max_forward_gap_s:  # after a dropout of values
            self._accept(t)
            return t, v, ACCEPT, ""
        return self._timing(t, v, dt)

    def _timing(self, t: float, v: float, dt: float) -> tuple[float, float, int, str]:
        """A rejected time: one more sample of the candidate clock it follows plausibly, or a new candidate."""
        gap = self.max_forward_gap_s
        ct, cn = self._cand_t, self._cand_n
        best = -1
        for j in range(self._n_cand):  # the plausible candidate with the most samples
            dc = t - ct[j]
            if 0.0 < dc <= gap and (best < 0 or cn[j] > cn[best]):
                best = j
        if best < 0:
            if self._n_cand < CANDIDATE_CLOCKS:
                best = self._n_cand
                self._n_cand += 1
            else:  # replace the least confirmed candidate (the first of them: the oldest)
                best = min(range(CANDIDATE_CLOCKS), key=cn.__getitem__)
                # keep the newest candidates at the end: the replaced slot moves there
                del ct[best]
                del cn[best]
                ct.append(math.nan)
                cn.append(0)
                best = CANDIDATE_CLOCKS - 1
            cn[best] = 0
        cn[best] += 1
        ct[best] = t
        if cn[best] >= self.timing_confirm_samples and not -gap <= dt <= 0.0:
            self.jump_s = dt
            self._accept(t)
            if dt < 0.0:
                return t, v, NEW_STREAM, f"clock went back {-dt:.3g} s and went on from there (a restart): new stream"
            return t, v, NEW_STREAM, f"clock jumped {dt:.3g} s and went on from there: new stream"
        if dt > 0.0:
            return t, v, REJECT, f"time jumped {dt:.3g} s (more than max_forward_gap_s)"
        if dt == 0.0:
            return t, v, REJECT, "time not increasing (repeated)"
        return t, v, REJECT, f"time not increasing (back {-dt:.3g} s)"

    def _accept(self, t: float) -> None:
        self.last_t = t
        self.clock_t = t
        if self._n_cand:
            self._clear_candidates()


class CheckedSamples:
    """The gate of a method whose caller has checked every sample with its own :class:`SampleGate` (the crossing
    controller): the caller feeds it only the samples that gate accepted (floats, times increasing) and resets
    it when that gate starts a new stream, so every sample is accepted as it comes and one gate decides for
    both. Set with :func:`feed_checked`."""

    __slots__ = ()

    def reset(self) -> None:
        pass

    def check(self, t_s: float, thigh_deg: float) -> tuple[float, float, int, str]:
        return t_s, thigh_deg, ACCEPT, ""


_CHECKED = CheckedSamples()


def feed_checked(method):
    """``method`` (a progress method with a sample gate: every method of :mod:`obstacle_phase.phase`) from now
    on takes its samples as checked by its caller's gate (:class:`CheckedSamples`); returns it."""
    if not isinstance(getattr(method, "_gate", None), SampleGate | CheckedSamples):
        raise TypeError(f"feed_checked: {type(method).__name__} has no sample gate")
    method._gate = _CHECKED
    return method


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
