"""The sound foot's ZUPT height on a constructed foot path with a known height (no real data)."""

import numpy as np
from scipy.spatial.transform import Rotation

from obstacle_phase.realimu.config import AwindaConfig
from obstacle_phase.realimu.foot import foot_height_mm, stride_peaks_mm


def _load_motion():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("realimu_motion", Path(__file__).with_name("motion.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


M = _load_motion()


def _foot(bias=(0.0, 0.0, 0.0), seed=0):
    swings, dur = M.schedule(3, seed)
    t, sig = M.walk(swings, dur)
    mount = Rotation.from_rotvec([0.3, -0.5, 0.9])
    q, acc = M.foot_imu(sig["right_foot_pitch_deg"], sig["right_foot_acc_z_mps2"], mount, bias)
    acc = acc + np.random.default_rng(seed).normal(0, 0.02, size=acc.shape)
    true_peaks = [f for leg, _, _, _, f, _ in swings if leg == "right"]
    return t, q, acc, sig["right_foot_height_m"] * 1000.0, true_peaks


def test_zupt_height_recovers_a_known_foot_path_with_a_biased_accelerometer():
    # the left foot sensor of the real laps reads ~2 m/s^2 too much standing still: the bias must go
    t, q, acc, true_mm, true_peaks = _foot(bias=(0.5, -0.4, 2.2))
    h, stance = foot_height_mm(t, q, acc, 40.0, AwindaConfig())
    peaks = stride_peaks_mm(h, stance)
    assert len(peaks) == len(true_peaks)  # every swing lies between two stances (standing at both ends)
    for (s, e, pk), ref in zip(peaks, true_peaks, strict=True):
        assert abs(pk - ref) < 0.02 * ref + 3.0  # 40 Hz trapezoid double integration: within 2 % + 3 mm
    assert np.all(h[stance] == 0.0)
    # the true foot rests where the detector says so (stance never inside a true swing's middle)
    assert np.all(true_mm[stance] < 15.0)
    assert np.sqrt(np.mean((h - true_mm) ** 2)) < 10.0


def test_without_bias_removal_the_stance_detector_misses_the_rests():
    """The bias matters for the stance test (the free acceleration must be small at rest), not for the
    per-stride height, whose linear velocity correction removes a constant bias: the real left foot sensor
    (2.0-2.4 m/s^2 of free acceleration at rest) gave no stance at all in one session before its bias was removed."""
    from obstacle_phase.io.awinda import angular_velocity_radps
    from obstacle_phase.kinematics import zupt_mask
    from obstacle_phase.realimu.foot import free_acc_enu_mps2

    cfg = AwindaConfig()
    t, q, acc, _, _ = _foot(bias=(0.5, -0.4, 2.2))
    _, stance = foot_height_mm(t, q, acc, 40.0, cfg)
    raw = zupt_mask(angular_velocity_radps(q, t), 40.0, cfg.zupt_gyro_threshold_radps, cfg.zupt_window_s,
                    cfg.zupt_min_stance_s, free_acc_mps2=free_acc_enu_mps2(q, acc),
                    acc_threshold_mps2=cfg.zupt_acc_threshold_mps2)
    assert stance.mean() > 0.4 and raw.mean() < 0.5 * stance.mean()
