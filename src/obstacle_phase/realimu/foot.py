"""The sound foot's height from its IMU: free acceleration, zero-velocity updates, per-stride drift removal.

The Awinda exports carry the sensor's acceleration (sensor frame, gravity included) and the Xsens filter's
orientation (sensor -> ENU, z up), no gyroscope. So:

1. free acceleration = the acceleration rotated into ENU by the quaternion, minus gravity (9.80665 m/s^2 up),
   after removing the accelerometer's bias, estimated in the sensor frame as the median of ``acc - R^T g`` over
   the samples whose angular rate alone says the foot rests (the left foot sensor 00B4AB23 reads about
   11.7-13.3 m/s^2 in Tests 4 and 6, free acceleration 1.6-2.4 m/s^2 at rest, above the stance test's
   2 m/s^2: without the correction one session had no stance at all);
2. stance (zero velocity) from the data: the angular rate derived from consecutive quaternions
   (:func:`obstacle_phase.io.awinda.angular_velocity_radps`) and the free acceleration both small over a
   window (:func:`obstacle_phase.kinematics.zupt_mask`, gaitmap's ``ShoeZuptDetector`` rule);
3. strapdown: the vertical free acceleration integrated twice between consecutive stances, velocity and
   height each brought back to zero at the next stance by a linear correction over that stride
   (:func:`obstacle_phase.kinematics.strapdown_height_m`): the drift is removed per stride.

Libraries considered: gaitmap's ZUPT trajectory methods (``RtsKalman``, ``ForwardBackwardIntegration``)
integrate a gyroscope to get the orientation and expect gyroscope columns, which these exports lack; imufusion
and ahrs estimate orientation only (no position), and the Xsens filter's orientation is already in the file.
The project's own ZUPT detector and integrator (the synthetic pipeline's) do the rest.
"""

from __future__ import annotations

import itertools

import numpy as np

from obstacle_phase.errors import DataError

G_MPS2 = 9.80665


def free_acc_enu_mps2(quat_wxyz: np.ndarray, acc_mps2: np.ndarray) -> np.ndarray:
    """(S, 3) acceleration in ENU with gravity removed, m/s^2 (the quaternion maps sensor -> ENU, w first)."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(quat_wxyz, float)
    acc = np.asarray(acc_mps2, float)
    return Rotation.from_quat(q[:, [1, 2, 3, 0]]).apply(acc) - np.array([0.0, 0.0, G_MPS2])


def accelerometer_bias_mps2(quat_wxyz: np.ndarray, acc_mps2: np.ndarray, still: np.ndarray) -> np.ndarray:
    """(3,) sensor-frame accelerometer bias, m/s^2: the median of ``acc - R^T (0, 0, g)`` over ``still``."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(quat_wxyz, float)[still]
    expected = Rotation.from_quat(q[:, [1, 2, 3, 0]]).inv().apply([0.0, 0.0, G_MPS2])
    return np.median(np.asarray(acc_mps2, float)[still] - expected, axis=0)


def foot_height_mm(t_s, quat_wxyz, acc_mps2, rate_hz: float, cfg) -> tuple[np.ndarray, np.ndarray]:
    """``(height_mm (S,), stance (S,) bool)`` of one foot sensor: 0 in every stance, per-stride drift removed.

    ``cfg``: anything with ``zupt_gyro_threshold_radps``, ``zupt_acc_threshold_mps2``, ``zupt_window_s``,
    ``zupt_min_stance_s`` (:class:`obstacle_phase.realimu.config.AwindaConfig`).
    """
    from obstacle_phase.io.awinda import angular_velocity_radps
    from obstacle_phase.kinematics import strapdown_height_m, zupt_mask

    t = np.asarray(t_s, float)
    q = np.asarray(quat_wxyz, float)
    gyro = angular_velocity_radps(q, t)
    still = zupt_mask(gyro, float(rate_hz), cfg.zupt_gyro_threshold_radps, cfg.zupt_window_s, cfg.zupt_min_stance_s)
    if not still.any():
        raise DataError("foot IMU: no stance detected (awinda.zupt_gyro_threshold_radps); expected the foot to "
                        "rest between strides")
    acc = np.asarray(acc_mps2, float) - accelerometer_bias_mps2(q, acc_mps2, still)
    free = free_acc_enu_mps2(q, acc)
    stance = zupt_mask(gyro, float(rate_hz), cfg.zupt_gyro_threshold_radps, cfg.zupt_window_s,
                       cfg.zupt_min_stance_s, free_acc_mps2=free, acc_threshold_mps2=cfg.zupt_acc_threshold_mps2)
    if not stance.any():
        raise DataError("foot IMU: no stance detected (awinda.zupt_gyro_threshold_radps, "
                        "awinda.zupt_acc_threshold_mps2); expected the foot to rest between strides")
    return 1000.0 * strapdown_height_m(t, free[:, 2], stance), stance


def stride_peaks_mm(height_mm: np.ndarray, stance: np.ndarray) -> list[tuple[int, int, float]]:
    """``(start, end, peak_mm)`` of each swing between two stances (first and last partial swings left out)."""
    from obstacle_phase.kinematics import _runs

    runs = _runs(np.asarray(stance, bool))
    out = []
    for (_, e0), (s1, _) in itertools.pairwise(runs):
        out.append((e0 - 1, s1, float(np.max(height_mm[e0 - 1:s1 + 1]))))
    return out


def stride_closure_mm(t_s, acc_vertical_mps2, stance) -> np.ndarray:
    """Per stride: the height (mm) the ZUPT-corrected velocity integrates to at the next stance, before the
    per-stride linear height correction removes it (0 for a perfect sensor on level ground): the drift."""
    from obstacle_phase.kinematics import _cumtrapz, _runs

    t = np.asarray(t_s, float)
    a = np.asarray(acc_vertical_mps2, float)
    runs = _runs(np.asarray(stance, bool))
    out = []
    for (_, e0), (s1, _) in itertools.pairwise(runs):
        tt = t[e0 - 1:s1 + 1]
        frac = (tt - tt[0]) / (tt[-1] - tt[0])
        v = _cumtrapz(a[e0 - 1:s1 + 1], tt)
        v -= v[-1] * frac
        out.append(1000.0 * _cumtrapz(v, tt)[-1])
    return np.asarray(out)
