"""Baseline gait-progress estimators the paper names but never measures (METHOD section 7), with the same
streaming interface as :class:`obstacle_phase.phase.PhaseEstimator`: ``reset()``, ``update(t_s, thigh_deg) ->
Estimate`` (never raises; a bad sample gives ``valid=False`` and repeats the last estimate).

All three use the estimator's swing-onset detector (:mod:`obstacle_phase.phase.onset`), so they differ from it
only in how progress is computed after onset:

- :class:`TimeBasedEstimator`: time-based estimation (TBE), progress = elapsed time since onset over the mean
  training swing duration. The paper (II-C, citing Kang et al. 2021) argues TBE "struggles with dynamic changes
  in walking speed": its error grows linearly with time whenever the swing is shorter or longer than the mean.
- :class:`PiecewiseLinearEstimator`: piecewise-linear interpolation between thigh extrema, the sub-phase
  progress of Cheng et al. 2024 (the paper's ref. cheng2024automatic, criticised in its introduction because
  "linear piecewise interpolation ... introduces a certain degree of error"): progress runs linearly in thigh
  angle from the swing's minimum (0) to the expected maximum (at the reference's peak progress), and after the
  observed peak linearly from it to the expected end value (1). Exact at the extrema, wrong in between by the
  thigh's non-linearity.
- :class:`PhasePortraitEstimator`: the thigh phase-portrait phase variable of Quintero et al. 2018 (IEEE
  T-RO 34(3):686, "Continuous-phase control of a powered knee-ankle prosthesis"): phi = atan2(z (Theta +
  Gamma), theta + gamma) with theta the thigh angle, Theta its time integral, gamma and Gamma centring the
  orbit and z = |theta_max - theta_min| / |Theta_max - Theta_min| scaling it to a circle. Quintero et al.
  take the shifts and scale from the previous stride; a crossing has no previous crossing, so they are taken
  from the reference (its expected extrema, with the integral over the mean training duration), and phi is
  mapped to progress through the reference's own phi-progress curve. Their claim: phi rises monotonically and
  nearly linearly in time across speeds.
"""

from __future__ import annotations

import math

import numpy as np

from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.phase.method import Estimate, GatedMethod, checked_reference
from obstacle_phase.phase.onset import ONSET, OnsetDetector

__all__ = ["PhasePortraitEstimator", "PiecewiseLinearEstimator", "TimeBasedEstimator"]


class _Baseline(GatedMethod):
    """Sample hygiene, onset, monotone progress and knee command shared by the baselines."""

    name = "baseline"

    def __init__(self, reference_knee_deg, config: PhaseConfig | None):
        self.config = config or PhaseConfig()
        self.reference_knee_deg = checked_reference(reference_knee_deg, "reference_knee_deg", 2, self.config)
        c = self.config
        self._onset = OnsetDetector.from_config(c)
        self._init_gate(c)
        self.reset()

    def reset(self) -> None:
        self._onset.reset()
        self._reset_stream()
        self._t0 = 0.0
        self._v0 = 0.0
        self._progress = 0.0
        self._reset_swing()

    def _reset_swing(self) -> None:  # per-swing state of a subclass
        pass

    # ----------------------------------------------------------------- update (GatedMethod.update)
    def _on_gap(self) -> None:
        self._in_swing = False  # a gap this long cannot be inside one swing (as the estimator)
        self._onset.rearm()

    def _advance(self, t: float, v: float, prev_t: float) -> Estimate:
        if not self._in_swing:
            if self._onset.step(t, v) != ONSET:
                return self._idle()
            self._in_swing = True
            self._swing_index += 1
            self._t0, self._v0 = self._onset.min_t, self._onset.min_v
            self._progress = 0.0
            self._reset_swing()
            self._start(self._t0, self._v0)
        p = float(self._progress_at(t, v))
        if not math.isfinite(p):
            p = self._progress
        p = min(1.0, max(0.0, p))
        if self.config.monotone:
            p = max(p, self._progress)
        self._progress = p
        mk = self.reference_knee_deg.size
        return Estimate(p, float(self.reference_knee_deg[round(p * (mk - 1))]), True, -1, (0.0, 1.0, 0.0),
                        "none", "", True, self._swing_index)

    def _start(self, t0: float, v0: float) -> None:
        pass

    def _progress_at(self, t: float, v: float) -> float:
        raise NotImplementedError


class TimeBasedEstimator(_Baseline):
    """Progress = (t - t_onset) / mean training swing duration (see module).

    Parameters
    ----------
    reference_knee_deg : (m_knee,) knee trajectory the command is read from, degrees.
    mean_swing_duration_s : mean duration of the training swings, s (> 0).
    """

    name = "time_based"

    def __init__(self, *, reference_knee_deg, mean_swing_duration_s: float, config: PhaseConfig | None = None):
        d = float(mean_swing_duration_s)
        if not (math.isfinite(d) and d > 0):
            raise ValueError(f"mean_swing_duration_s: expected a finite duration > 0 s, got {mean_swing_duration_s!r}")
        self.mean_swing_duration_s = d
        super().__init__(reference_knee_deg, config)

    def _progress_at(self, t: float, v: float) -> float:
        return (t - self._t0) / self.mean_swing_duration_s


class PiecewiseLinearEstimator(_Baseline):
    """Linear interpolation of progress in thigh angle between the extrema (see module).

    Parameters
    ----------
    reference_thigh_deg : (m,) expected thigh trajectory over the swing (its maximum, the progress there and
        its end value are the interpolation nodes), degrees.
    reference_knee_deg : (m_knee,) knee trajectory the command is read from, degrees.
    peak_drop_deg : the observed peak is confirmed once the thigh has fallen this far below it.
    """

    name = "piecewise_linear"

    def __init__(self, *, reference_thigh_deg, reference_knee_deg, config: PhaseConfig | None = None,
                 peak_drop_deg: float = 0.5):
        rs = checked_reference(reference_thigh_deg, "reference_thigh_deg", 8, config or PhaseConfig())
        i_peak = int(np.argmax(rs))
        self.peak_progress = i_peak / (rs.size - 1)
        self.rise_deg = float(rs[i_peak] - rs[0])
        self.end_drop_deg = float(rs[i_peak] - rs[-1])
        self.peak_drop_deg = float(peak_drop_deg)
        super().__init__(reference_knee_deg, config)

    def _reset_swing(self) -> None:
        self._max_v = -math.inf
        self._falling = False

    def _progress_at(self, t: float, v: float) -> float:
        self._max_v = max(self._max_v, v)
        # the peak is confirmed by a fall from the running maximum once at least half the expected rise is
        # done (a hesitation early in the rise is not the thigh's maximum)
        if (not self._falling and self._max_v - self._v0 >= 0.5 * self.rise_deg
                and v < self._max_v - max(self.peak_drop_deg, 3.0 * self._onset.noise_sigma_deg())):
            self._falling = True
        pp = self.peak_progress
        if not self._falling:
            rise = max(1e-06, self.rise_deg)
            return min(pp, pp * (v - self._v0) / rise)
        drop = max(1e-06, self.end_drop_deg)
        return pp + (1.0 - pp) * (self._max_v - v) / drop


class PhasePortraitEstimator(_Baseline):
    """Quintero et al. 2018 thigh phase-portrait phase variable, mapped to progress (see module).

    Parameters
    ----------
    reference_thigh_deg : (m,) expected thigh trajectory over the swing, degrees.
    reference_knee_deg : (m_knee,) knee trajectory the command is read from, degrees.
    mean_swing_duration_s : mean training swing duration, s: the time scale of the integral.
    """

    name = "phase_portrait"

    def __init__(self, *, reference_thigh_deg, reference_knee_deg, mean_swing_duration_s: float,
                 config: PhaseConfig | None = None):
        rs = checked_reference(reference_thigh_deg, "reference_thigh_deg", 8, config or PhaseConfig())
        d = float(mean_swing_duration_s)
        if not (math.isfinite(d) and d > 0):
            raise ValueError(f"mean_swing_duration_s: expected a finite duration > 0 s, got {mean_swing_duration_s!r}")
        self.mean_swing_duration_s = d
        m = rs.size
        dt = d / (m - 1)
        integ = np.concatenate([[0.0], np.cumsum((rs[1:] + rs[:-1]) / 2.0 * dt)])  # deg s, onset = 0
        self._gamma = -(rs.max() + rs.min()) / 2.0
        self._Gamma = -(integ.max() + integ.min()) / 2.0
        span = abs(integ.max() - integ.min())
        self._z = abs(rs.max() - rs.min()) / span if span > 1e-9 else 1.0
        phi = np.unwrap(self._phase(rs, integ))
        # the orbit's direction depends on the sign convention; progress is read off a rising curve
        self._sign = 1.0 if phi[-1] >= phi[0] else -1.0
        self._phi_raw0 = float(phi[0])
        self._phi_ref = np.maximum.accumulate(self._sign * (phi - phi[0]))
        self._p_ref = np.linspace(0.0, 1.0, m)
        super().__init__(reference_knee_deg, config)

    def _phase(self, theta, integ):
        return np.arctan2(self._z * (integ + self._Gamma), theta + self._gamma)

    def _reset_swing(self) -> None:
        self._integ = 0.0
        self._prev_t = 0.0
        self._prev_v = 0.0
        self._phi_prev = None

    def _start(self, t0: float, v0: float) -> None:
        # the reference's integral starts at its own minimum; start the measured one at the same point
        self._prev_t, self._prev_v = t0, v0
        self._phi_prev = self._phi_raw0

    def _progress_at(self, t: float, v: float) -> float:
        if t > self._prev_t:
            self._integ += (v + self._prev_v) / 2.0 * (t - self._prev_t)
        self._prev_t, self._prev_v = t, v
        phi = math.atan2(self._z * (self._integ + self._Gamma), v + self._gamma)
        # unwrap against the previous phase so the angle is continuous through +-pi
        prev = self._phi_prev if self._phi_prev is not None else phi
        while phi - prev > math.pi:
            phi -= 2.0 * math.pi
        while phi - prev < -math.pi:
            phi += 2.0 * math.pi
        self._phi_prev = phi
        rel = self._sign * (phi - self._phi_raw0)
        return float(np.interp(rel, self._phi_ref, self._p_ref))
