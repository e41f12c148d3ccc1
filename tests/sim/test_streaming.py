"""Streaming in simulated time: what the estimator sees is decided by its latency (METHOD section 7)."""

from dataclasses import dataclass

import numpy as np
import pytest

from obstacle_phase.rng import stage_rng
from obstacle_phase.sim.streaming import (
    add_thigh_noise,
    resample_swing,
    simulate_stream,
    true_progress,
    warm_up,
)


@dataclass
class Swing:
    t_s: np.ndarray
    thigh_deg: np.ndarray
    knee_deg: np.ndarray
    onset_t_s: float
    end_t_s: float


@dataclass
class Est:
    progress: float
    knee_command_deg: float
    valid: bool


def linear_swing(t0=0.0, t1=1.0, native_hz=120.0, onset=0.2, end=1.0):
    t = np.arange(round((t1 - t0) * native_hz) + 1) / native_hz + t0
    return Swing(t, 10.0 + 20.0 * t, 5.0 + 40.0 * t, onset, end)


class FakeClock:
    """A wall clock the test double advances by its own 'computation time'."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


class OracleEstimator:
    """A test double of the estimator interface: reports the true progress of the sample's instant, taking
    ``cost_s`` of (fake) wall time per update."""

    def __init__(self, onset, end, clock=None, cost_s=0.0):
        self.onset, self.end, self.clock, self.cost_s = onset, end, clock, cost_s
        self.seen = []
        self.resets = 0

    def reset(self):
        self.seen = []
        self.resets += 1

    def update(self, t_s, thigh_deg):
        if self.clock is not None:
            self.clock.now += self.cost_s
        self.seen.append((t_s, thigh_deg))
        p = float(true_progress(t_s, self.onset, self.end))
        return Est(p, 5.0 + 40.0 * t_s, t_s >= self.onset)


def test_resample_puts_samples_on_the_rate_grid_and_interpolates_linearly():
    s = resample_swing(linear_swing(), 25.0)
    assert s.t_s.size == 26  # 0, 0.04, ..., 1.0
    np.testing.assert_allclose(np.diff(s.t_s), 0.04, atol=1e-12)
    np.testing.assert_allclose(s.thigh_deg, 10.0 + 20.0 * s.t_s, atol=1e-9)  # exact for a linear signal
    np.testing.assert_allclose(s.knee_true_deg, 5.0 + 40.0 * s.t_s, atol=1e-9)


def test_resample_rejects_non_increasing_time():
    sw = linear_swing()
    sw.t_s[5] = sw.t_s[4]
    with pytest.raises(ValueError, match="t_s must increase"):
        resample_swing(sw, 50.0)


def test_fast_estimator_sees_every_sample_in_order():
    s = resample_swing(linear_swing(), 150.0)
    est = OracleEstimator(s.onset_t_s, s.end_t_s)
    r = simulate_stream(est, s, latency_mode="fixed", fixed_latency_s=0.0005)
    np.testing.assert_array_equal(r.sample_index, np.arange(s.t_s.size))
    assert r.n_skipped == 0
    # idle between samples: every update starts when its sample arrives
    np.testing.assert_allclose(r.done_t_s - r.sample_t_s, 0.0005, atol=1e-12)


def test_measured_latency_makes_the_estimator_take_the_newest_sample_and_skip_the_rest():
    s = resample_swing(linear_swing(), 100.0)  # 10 ms period
    clock = FakeClock()
    est = OracleEstimator(s.onset_t_s, s.end_t_s, clock=clock, cost_s=0.023)
    r = simulate_stream(est, s, latency_mode="measured", clock=clock)
    # t=0 -> busy to 0.023 (newest: sample 2) -> 0.046 (sample 4) -> 0.069 (sample 6) -> 0.092 (sample 9)
    np.testing.assert_array_equal(r.sample_index[:5], [0, 2, 4, 6, 9])
    np.testing.assert_allclose(r.measured_latency_s, 0.023, atol=1e-12)
    assert r.n_skipped == s.t_s.size - r.n_updates > 0
    assert [t for t, _ in est.seen] == list(s.t_s[r.sample_index])


def test_fixed_latency_mode_ignores_the_measured_time_but_records_it():
    s = resample_swing(linear_swing(), 100.0)
    clock = FakeClock()
    est = OracleEstimator(s.onset_t_s, s.end_t_s, clock=clock, cost_s=0.023)
    r = simulate_stream(est, s, latency_mode="fixed", fixed_latency_s=0.001, clock=clock)
    assert r.n_skipped == 0
    np.testing.assert_allclose(r.measured_latency_s, 0.023, atol=1e-12)
    np.testing.assert_allclose(r.latency_s, 0.001)


def test_progress_is_scored_against_the_true_progress_of_the_same_instant_even_when_skipping():
    s = resample_swing(linear_swing(), 50.0)
    clock = FakeClock()
    est = OracleEstimator(s.onset_t_s, s.end_t_s, clock=clock, cost_s=0.05)
    r = simulate_stream(est, s, latency_mode="measured", clock=clock)
    np.testing.assert_allclose(r.progress, r.true_progress, atol=1e-12)
    np.testing.assert_allclose(r.true_knee_deg, 5.0 + 40.0 * r.sample_t_s, atol=1e-9)
    assert np.all(r.in_swing == (r.sample_t_s >= 0.2))


def test_simulation_resets_the_estimator_and_warm_up_leaves_it_reset():
    s = resample_swing(linear_swing(), 25.0)
    est = OracleEstimator(s.onset_t_s, s.end_t_s)
    warm_up(est, s)
    assert est.seen == [] and est.resets == 2
    simulate_stream(est, s, latency_mode="fixed")
    assert est.resets == 3 and len(est.seen) == s.t_s.size


def test_bad_latency_mode_is_rejected():
    s = resample_swing(linear_swing(), 25.0)
    with pytest.raises(ValueError, match="latency_mode"):
        simulate_stream(OracleEstimator(0.2, 1.0), s, latency_mode="wallclock")


def test_noise_has_the_requested_sigma_and_is_reproducible_from_the_seed():
    s = resample_swing(linear_swing(t1=200.0, end=200.0), 100.0)  # 20001 samples
    a = add_thigh_noise(s, 1.5, stage_rng(0, "noise", "x"))
    b = add_thigh_noise(s, 1.5, stage_rng(0, "noise", "x"))
    c = add_thigh_noise(s, 1.5, stage_rng(1, "noise", "x"))
    np.testing.assert_array_equal(a.thigh_deg, b.thigh_deg)
    assert not np.array_equal(a.thigh_deg, c.thigh_deg)
    resid = a.thigh_deg - a.thigh_true_deg
    # sample sd of 20001 normals has relative sd 1/sqrt(2K) = 0.5 %; 3 % is six of those
    assert abs(resid.std() / 1.5 - 1.0) < 0.03
    assert abs(resid.mean()) < 4 * 1.5 / np.sqrt(resid.size)
    np.testing.assert_array_equal(a.thigh_true_deg, s.thigh_true_deg)
    assert a.sigma_deg == 1.5


def test_true_progress_clips_to_the_cycle():
    np.testing.assert_allclose(true_progress([0.0, 0.2, 0.6, 1.0, 1.5], 0.2, 1.0), [0, 0, 0.5, 1, 1])
    with pytest.raises(ValueError, match="end_t_s"):
        true_progress(0.5, 1.0, 1.0)
