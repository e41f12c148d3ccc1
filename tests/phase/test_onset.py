"""Swing onset detector (obstacle_phase.phase.onset, METHOD section 6): delay independent of the rate, no
false onsets on noise, a bounded delay on a noisy swing, and never a NaN or an exception."""

from __future__ import annotations

import math

import numpy as np
import profiles as P
import pytest

from obstacle_phase.phase import PhaseConfig
from obstacle_phase.phase.onset import NEW_MIN, ONSET, PENDING, OnsetDetector
from obstacle_phase.rng import stage_rng

T0_S = 1.3  # onset instant of the profile streams (profiles.stream)


def _detector() -> OnsetDetector:
    return OnsetDetector.from_config(PhaseConfig())


def _first_onset(t, y):
    """(confirmation time, swing start time) of the first onset, (inf, nan) if none."""
    d = _detector()
    for ti, yi in zip(t, y):
        if d.step(float(ti), float(yi)) == ONSET:
            return float(ti), d.min_t
    return math.inf, math.nan


def _still_then_swing(prof, rate_hz, sigma_deg=0.0, rng=None, still_s=1.0):
    """A still thigh for ``still_s`` (held at the profile's value 20 % of the swing before onset, as a
    controller sees during stance), then the profile's pre-window and swing; onset at T0_S."""
    dur = prof.duration_s
    t = np.arange(T0_S - 0.2 * dur - still_s, T0_S + dur + 1e-9, 1.0 / rate_hz)
    p = np.maximum((t - T0_S) / dur, -0.2)
    y = prof.thigh_at(p)
    if sigma_deg:
        y = y + rng.normal(0.0, sigma_deg, t.size)
    return t, y


def test_onset_delay_in_seconds_does_not_grow_with_a_lower_rate():
    # Counting the confirmation in samples made it 3 samples = 120 ms at 25 Hz but 20 ms at 150 Hz: on these
    # swings the old detector's delay at 25 Hz exceeded its 150 Hz delay by 80-113 ms (mean 101 ms), at
    # 50 Hz by 33-47 ms. Confirmed in seconds, the delay at a rate r can exceed the 150 Hz one only by
    # sampling: the condition first holds somewhere between two samples (on average half a period late),
    # and at low rates the fast fit's two-point slope is too noisy to count, so the slow fit's slope takes
    # one more sample: 1.5 periods on average (bound 1.75 / r), at most 2.5 periods on any one swing.
    excess = {25.0: [], 50.0: [], 100.0: []}
    for prof in P.profiles(6, "onset-rate"):
        t, y, _ = P.stream(prof, 150.0)
        ref, start = _first_onset(t, y)
        assert 0.0 < ref - T0_S < 0.05, "150 Hz: confirmed 0-50 ms after the minimum on a clean swing"
        assert abs(start - T0_S) < 0.01, "the swing starts at the minimum, not at the confirmation"
        for rate, ex in excess.items():
            t, y, _ = P.stream(prof, rate)
            conf, start = _first_onset(t, y)
            ex.append(conf - ref)
            assert abs(start - T0_S) <= 1.0 / rate + 1e-9, rate
    for rate, ex in excess.items():
        assert max(ex) <= 2.5 / rate and min(ex) >= -1.0 / rate, (rate, ex)
        assert np.mean(ex) <= 1.75 / rate, (rate, ex)


def test_no_false_onset_on_a_still_thigh_with_3_deg_noise():
    # 120 s of white noise (sigma 3 deg) at 150 Hz on a still thigh. The thresholds are 2 standard
    # deviations of the smoothed level above its running minimum and 3 of the fitted slope, held 10 ms: over
    # 600 s (seed 3) the detector fires 2 times (0.2 per minute), the old raw-sample rule (2 sigma above the
    # raw running minimum for 3 samples) 3305 times. Seeded, so the count is exact; at 0.2 per minute a
    # 120 s window holds at most one such event for any seed with probability ~94 % (Poisson, mean 0.4),
    # so the bound is "at most 1", far below the old rule's ~660 in the same window.
    rng = stage_rng(0, "tests-phase-onset", "still-noise")
    rate_hz, dur_s = 150.0, 120.0
    t = np.arange(int(rate_hz * dur_s)) / rate_hz
    y = 12.0 + rng.normal(0.0, 3.0, t.size)
    d = _detector()
    false = 0
    for ti, yi in zip(t, y):
        if d.step(float(ti), float(yi)) == ONSET:
            false += 1
            d.rearm()
    assert false <= 1
    assert d.noise_sigma_deg() == pytest.approx(3.0, rel=0.05), "white-noise estimate (MAD of 2nd differences)"


@pytest.mark.parametrize("sigma_deg", [0.5, 1.0])
def test_onset_on_a_noisy_swing_within_the_slope_bound(sigma_deg):
    # The bound: the slow fit's slope must exceed 3 of its standard deviations (at 150 Hz and tau = 15 ms,
    # sigma_b = sigma * sqrt(var factor); with this noise the fast fit's test, 4 of its own larger standard
    # deviations, passes later), and on a rise c t^2 the slope of an exponentially weighted linear fit lags
    # the true one by 2 tau; add the 10 ms confirmation and two samples. So the delay is at most
    # t_s + 2 tau + 10 ms + 2/150 s, t_s the instant the clean thigh's slope first exceeds 3 sigma_b plus
    # one sigma_b (the fitted slope's own noise: it is then above the threshold 84 % of the time), taken
    # from the clean profile. At 3 deg, 4 sigma_b is ~260 deg/s, above the peak thigh speed of the slower
    # swings: there the slope test finds the onset late (known limit; the default trials rise faster). Each swing follows 1 s of still thigh: false onsets there (rearmed, as the
    # estimator does) are counted; the long-run rate is 0.2 per minute (see the still-thigh test), so the
    # ~9 s of still thigh per level expect 0.03 and one is allowed (the seeds give 1 at 1 deg, 0.5 s into the still period).
    c = PhaseConfig()
    rate = 150.0
    probe = _detector()
    for k in range(400):  # steady-state variance factors of the fit at this rate
        probe.step(k / rate, 0.0)
    var_b = probe._fit.var_b
    false = 0
    for i, prof in enumerate(P.profiles(8, "onset-noisy")):
        rng = stage_rng(0, "tests-phase-onset", "noisy-swing", str(sigma_deg), i)
        t, y = _still_then_swing(prof, rate, sigma_deg, rng)
        d = _detector()
        conf = math.inf
        for ti, yi in zip(t, y):
            if d.step(float(ti), float(yi)) == ONSET:
                if ti < T0_S:
                    false += 1
                    d.rearm()
                    continue
                conf = float(ti)
                break
        # the clean thigh's slope along the swing, deg/s
        tc = np.arange(T0_S, T0_S + prof.duration_s, 1e-3)
        slope = np.gradient(prof.thigh_at((tc - T0_S) / prof.duration_s), tc)
        sigma_b = sigma_deg * math.sqrt(var_b)
        thr = max(c.onset.min_slope_deg_s, c.onset.slope_noise_factor * sigma_b) + sigma_b
        t_s = float(tc[np.argmax(slope > thr)] - T0_S)
        bound = t_s + 2 * c.onset.smooth_s + c.onset.confirm_s + 2 / rate
        assert conf - T0_S <= bound, f"profile {i}: delay {conf - T0_S:.3f} s > bound {bound:.3f} s"
        assert abs(d.min_t - T0_S) < 0.1 * prof.duration_s, "the swing starts near the minimum"
    assert false <= 1


def test_never_raises_or_returns_nan_for_any_input():
    d = _detector()
    rng = np.random.default_rng(5)
    vals = [math.nan, math.inf, -math.inf, 1e308, -1e308, 0.0, 5.0, 5.0, 5.0]
    t = 0.0
    for k in range(3000):
        t += float(rng.choice([0.0, -0.01, 1e-9, 0.006, 0.04, 3.0]))
        v = float(rng.choice(vals)) if k % 3 == 0 else float(rng.normal(0, 50))
        code = d.step(t, v)
        assert code in (NEW_MIN, PENDING, ONSET)
        assert math.isfinite(d.noise_sigma_deg())
        assert math.isfinite(d.level_deg) and math.isfinite(d.slope_deg_s)
        if code == ONSET:
            d.rearm()
        if k % 500 == 0:
            d.reset()
