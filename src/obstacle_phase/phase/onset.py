"""Swing onset detection shared by the estimator and the baselines (METHOD section 6: "the trailing thigh
starts to rise from its minimum").

The detector works on a short causal smoothing of the thigh: an exponentially weighted local linear fit
(time constant ``smooth_s`` seconds, weights ``exp(-(t_now - t_i) / smooth_s)``) gives at each sample a level
``a`` and a slope ``b`` (deg/s) at the current instant, updated in O(1) by recursive weighted sums (no buffer,
no allocation, any sample spacing). The fitted level has no lag on a ramp, and on a quadratic minimum
``c (t - t0)^2`` it is the same parabola shifted by the constant ``-2 c smooth_s^2`` (the linear-fit residual
of ``u^2`` under shift-invariant weights), so the running minimum of the SMOOTHED level falls at the signal's
minimum ``t0``, not one smoothing delay after it.

Onset is confirmed when, for at least ``confirm_s`` seconds (counted from the last sample at which it did not
hold, so one sample suffices at rates below ``1 / confirm_s``; never before the noise estimate exists, i.e.
before the third sample since :meth:`OnsetDetector.reset`), both hold:

- level: ``a > a_min + max(rise_deg, noise_factor * sigma_a)``, ``a_min`` the running minimum of ``a``;
- rising: the slope of the fit exceeds ``max(min_slope_deg_s, slope_noise_factor * sigma_b)``, or the slope
  of a second, faster fit (``fast_smooth_s``) exceeds ``max(min_slope_deg_s, fast_slope_noise_factor *
  sigma_b_fast)``. The slow fit's slope lags a curved rise by ``2 smooth_s`` (the linear-fit slope of ``u^2``
  is ``-4 smooth_s``); the fast one barely lags but is noisier, so on clean data the fast test passes first
  and under noise the slow one does (the rise is sustained, not a blip),

where ``sigma_a`` and ``sigma_b`` are the exact standard deviations of the fitted level and slope under white
noise of level sigma (weighted least squares: ``sigma^2 (X'WX)^-1 X'W^2X (X'WX)^-1``), and sigma is estimated
online from the raw pre-onset samples (mean absolute second difference / 1.954, exact for white noise; the
thigh's own curvature adds under 0.1 deg at 100-150 Hz, but about 0.7 deg at 25 Hz, which makes the fast test
useless there and costs a low rate one more sample). Thresholds on the smoothed signal scale with the smoothed
signal's own noise, so the running minimum of noise alone (2-3 sigma below the signal for raw samples) no
longer meets them (white noise of sigma 3 deg at 150 Hz: 0.1-0.2 false onsets per minute, the old raw-sample
rule about 330), and the confirmation time does not depend on the sampling rate.

The swing starts at the sample where the smoothed level made its last new minimum (``NEW_MIN``; ``min_t``,
``min_v`` hold its time and raw value); the detection delay only costs the updates until confirmation, never
a shifted start.

Measured (sim library, default test trials, reference = true thigh, fixed latency): phase accuracy at 25 /
50 / 150 Hz 79.9 / 96.9 / 100 % with the sample-count rule, 88.5 / 100 / 100 % with this one; progress
RMSE at 150 Hz for sigma 0.5 / 1 / 2 / 3 deg (3 noise seeds) 1.42 / 1.82 / 4.55 / 6.79 % before, 1.33 / 1.95 / 3.36 / 5.79 % after. The rest of the 25 Hz error is the match on a CS of 3-5
samples (updates 3-5 of the swing), not the onset.

Every method is O(1) per sample, allocates nothing and never raises or returns NaN, whatever it is fed
(a non-finite sample, or one beyond 1e6 deg, is ignored).
"""

from __future__ import annotations

import math
from dataclasses import fields

from obstacle_phase.phase.config import OnsetConfig

#: codes returned by :meth:`OnsetDetector.step`
NEW_MIN, PENDING, ONSET = 0, 1, 2

# variance factors are held at or above this share of sigma^2: a two-sample fit is exact (zero residual
# freedom) but its level is still one noisy sample
_MIN_VAR_FACTOR = 1e-6


# samples beyond this are ignored (no thigh angle is; the sums of squares stay far from overflow)
_MAX_ABS_DEG = 1e6


def _config_default(name: str):
    return {f.name: f.default for f in fields(OnsetConfig)}[name]


class _EwLinearFit:
    """Exponentially weighted linear fit of the samples so far, evaluated at the newest sample (see module).

    Sums over past samples i of w_i f(u_i), u_i = t_i - t_now, w_i = exp(-(t_now - t_i) / tau_s): shifting
    t_now by dt maps u -> u - dt, so every sum is updated in O(1). ``var_a`` and ``var_b`` are the variances
    of the fitted level and slope per unit noise variance.
    """

    __slots__ = ("level", "q0", "qu", "quu", "s0", "slope", "su", "suu", "suv", "sv", "tau_s", "var_a", "var_b")

    def __init__(self, tau_s: float):
        self.tau_s = float(tau_s)
        self.clear()

    def clear(self) -> None:
        self.s0 = self.su = self.suu = self.sv = self.suv = 0.0
        self.q0 = self.qu = self.quu = 0.0
        self.level = 0.0
        self.slope = 0.0
        self.var_a = self.var_b = math.inf

    def update(self, dt: float, v: float) -> None:
        """Add sample v, dt seconds after the previous one (inf: the first one)."""
        if not dt > 0.0:
            dt = 0.0
        if dt == math.inf or self.tau_s <= 0.0 or dt > 50.0 * self.tau_s:
            self.clear()  # nothing older is left with any weight
            d = 0.0
            dt = 0.0
        else:
            d = math.exp(-dt / self.tau_s)
        d2 = d * d
        s0, su, suu, sv, suv = self.s0, self.su, self.suu, self.sv, self.suv
        self.s0 = d * s0 + 1.0
        self.su = d * (su - dt * s0)
        self.suu = d * (suu - 2.0 * dt * su + dt * dt * s0)
        self.sv = d * sv + v
        self.suv = d * (suv - dt * sv)
        q0, qu, quu = self.q0, self.qu, self.quu
        self.q0 = d2 * q0 + 1.0
        self.qu = d2 * (qu - dt * q0)
        self.quu = d2 * (quu - 2.0 * dt * qu + dt * dt * q0)
        s0, su, suu = self.s0, self.su, self.suu
        det = s0 * suu - su * su
        if det > 1e-12 * s0 * s0 * self.tau_s * self.tau_s:
            b = (s0 * self.suv - su * self.sv) / det
            self.slope = b
            self.level = (self.sv - b * su) / s0
            # C = A^-1 Q A^-1 with A = [[s0, su], [su, suu]], Q = [[q0, qu], [qu, quu]]
            i00, i01, i11 = suu / det, -su / det, s0 / det
            q0, qu, quu = self.q0, self.qu, self.quu
            r00 = i00 * q0 + i01 * qu
            r01 = i00 * qu + i01 * quu
            r10 = i01 * q0 + i11 * qu
            r11 = i01 * qu + i11 * quu
            self.var_a = max(r00 * i00 + r01 * i01, _MIN_VAR_FACTOR)
            self.var_b = max(r10 * i01 + r11 * i11, 0.0)
        else:  # one sample (or all at one instant): a level, no slope yet
            self.level = self.sv / s0
            self.slope = 0.0
            self.var_a = self.q0 / (s0 * s0)
            self.var_b = math.inf


class OnsetDetector:
    """Smoothed-level, slope and time-confirmed onset detector (see module). Feed valid samples only.

    Parameters
    ----------
    rise_deg
        Smallest rise of the smoothed level above its running minimum, degrees (``onset.rise_deg``).
    noise_factor
        The rise must also exceed this many standard deviations of the smoothed level
        (``onset.noise_factor``).
    confirm_samples
        Accepted for the existing positional call sites and ignored: confirmation is in seconds
        (``confirm_s``) so that it does not depend on the rate.
    confirm_s, smooth_s, min_slope_deg_s, slope_noise_factor, fast_smooth_s, fast_slope_noise_factor
        ``onset.confirm_s``, ``onset.smooth_s``, ``onset.min_slope_deg_s``, ``onset.slope_noise_factor``,
        ``onset.fast_smooth_s``, ``onset.fast_slope_noise_factor`` of
        :class:`obstacle_phase.phase.config.OnsetConfig`; ``None`` takes that field's default.

    Attributes
    ----------
    min_t, min_v
        Time (s) and raw value (deg) of the sample where the swing would start (the last ``NEW_MIN``).
    level_deg, slope_deg_s
        The smoothed level and slope at the newest sample.
    """

    def __init__(self, rise_deg: float, noise_factor: float, confirm_samples: int | None = None, *,
                 confirm_s: float | None = None, smooth_s: float | None = None,
                 min_slope_deg_s: float | None = None, slope_noise_factor: float | None = None,
                 fast_smooth_s: float | None = None, fast_slope_noise_factor: float | None = None):
        def pick(value, name):
            return float(_config_default(name) if value is None else value)

        self.rise_deg = float(rise_deg)
        self.noise_factor = float(noise_factor)
        self.confirm_samples = confirm_samples  # unused, see the class docstring
        self.confirm_s = pick(confirm_s, "confirm_s")
        self.smooth_s = pick(smooth_s, "smooth_s")
        self.min_slope_deg_s = pick(min_slope_deg_s, "min_slope_deg_s")
        self.slope_noise_factor = pick(slope_noise_factor, "slope_noise_factor")
        self.fast_smooth_s = pick(fast_smooth_s, "fast_smooth_s")
        self.fast_slope_noise_factor = pick(fast_slope_noise_factor, "fast_slope_noise_factor")
        self._fit = _EwLinearFit(self.smooth_s)
        self._fast = _EwLinearFit(self.fast_smooth_s)
        self.reset()

    @classmethod
    def from_config(cls, c) -> OnsetDetector:
        """The detector of a :class:`~obstacle_phase.phase.config.PhaseConfig` (its ``onset`` section)."""
        o = c.onset
        return cls(o.rise_deg, o.noise_factor, confirm_s=o.confirm_s, smooth_s=o.smooth_s,
                   min_slope_deg_s=o.min_slope_deg_s, slope_noise_factor=o.slope_noise_factor,
                   fast_smooth_s=o.fast_smooth_s, fast_slope_noise_factor=o.fast_slope_noise_factor)

    @property
    def level_deg(self) -> float:
        return self._fit.level

    @property
    def slope_deg_s(self) -> float:
        return self._fit.slope

    def reset(self) -> None:
        """Forget everything, the noise estimate included."""
        self._nv = 0
        self._v1 = self._v2 = 0.0
        self._d2_sum = 0.0
        self._d2_count = 0
        self._t_last = -math.inf
        self._fit.clear()
        self._fast.clear()
        self.rearm()

    def rearm(self) -> None:
        """Look for a new onset from the next sample on (the noise estimate and the smoothing are kept)."""
        self.min_t = math.nan
        self.min_v = math.inf
        self._smin = math.inf
        self._cond_since = math.nan  # time of the last sample at which the onset condition did not hold

    def noise_sigma_deg(self) -> float:
        """Noise level (deg) estimated from the samples seen while searching (0 until three samples)."""
        return self._d2_sum / self._d2_count / 1.954 if self._d2_count else 0.0

    def _slope_ok(self, fit: _EwLinearFit, factor: float, sigma: float) -> bool:
        if fit.var_b == math.inf:
            return False
        return fit.slope > max(self.min_slope_deg_s, factor * sigma * math.sqrt(fit.var_b))

    def step(self, t: float, v: float) -> int:
        """One sample: NEW_MIN (a new minimum of the smoothed level, the swing would start here), PENDING or
        ONSET."""
        t = float(t)
        v = float(v)
        if not (math.isfinite(t) and math.isfinite(v)) or abs(v) > _MAX_ABS_DEG:
            return PENDING  # not an angle: ignored, so no sum can overflow
        if self._nv >= 2:
            self._d2_sum += abs(v - 2.0 * self._v1 + self._v2)
            self._d2_count += 1
        self._v2, self._v1 = self._v1, v
        self._nv += 1
        dt = t - self._t_last
        self._t_last = t
        self._fit.update(dt, v)
        self._fast.update(dt, v)
        a = self._fit.level
        if a < self._smin:
            self._smin = a
            self._cond_since = t
            self.min_t = t
            self.min_v = v
            return NEW_MIN
        if self._d2_count == 0:
            # no noise estimate yet (fewer than three samples since reset): a threshold that scales with the
            # noise cannot be judged, and two samples cannot tell a rise from one noisy sample
            self._cond_since = t
            return PENDING
        sigma = self.noise_sigma_deg()
        rise = max(self.rise_deg, self.noise_factor * sigma * math.sqrt(self._fit.var_a))
        # the slow fit's slope lags a curved rise by 2 smooth_s; the fast one does not, but is noisier: it
        # counts when its own, stricter noise test passes (on clean data), the slow one when the noise
        # buries the fast one
        rising = (self._slope_ok(self._fit, self.slope_noise_factor, sigma)
                  or self._slope_ok(self._fast, self.fast_slope_noise_factor, sigma))
        if not (a > self._smin + rise and rising):
            self._cond_since = t
            return PENDING
        if self._cond_since != self._cond_since:  # never failed since rearming: count from here
            self._cond_since = t
        return ONSET if t - self._cond_since >= self.confirm_s - 1e-9 else PENDING
