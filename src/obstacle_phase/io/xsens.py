"""Xsens MT Manager text / CSV exports (MTw, MTi, older MTx) -> IMU samples.

Header lines start with ``//``; the rate is on ``// Update Rate: 100.0Hz`` (newer) or ``// Sample rate:
120.0Hz`` (older). Then one header row, tab or comma separated (detected), lines possibly ending with a
trailing delimiter. Columns used:

- time: ``PacketCounter`` (older: ``Counter``; wraps at 65536) with the header's rate, else
  ``SampleTimeFine`` (1e-4 s ticks, wraps at 2^32), else row index / rate;
- ``Acc_X/Y/Z`` (m/s^2, sensor frame), required, and ``Gyr_X/Y/Z`` (rad/s, sensor frame), required unless the
  file has quaternions: MT Manager 2022 / Awinda exports (``io/awinda.py``) have ``Quat_q0..q3`` but no
  gyroscope, and no rate line (``ImportConfig.imu_rate_hz``, ``--imu-rate-hz``, gives it); their angular
  rate is derived from consecutive quaternions;
- orientation sensor->global (ENU, z up): ``Quat_q0..q3`` or ``Quat_w/x/y/z``, else ``Roll/Pitch/Yaw`` or
  ``Euler_X/Y/Z`` (deg, Xsens' Z-Y-X convention), else estimated (below);
- free acceleration: ``FreeAcc_X/Y/Z`` or ``FreeAcc_E/N/U``, else derived (below).

Everything else (``Mag_*``, ``Status``, ``RSSI``, ``UTC_*``, all-zero ``Latitude/Longitude/Altitude``,
``Mat[i][j]``) is ignored.

Where the export has no orientation it is estimated with the Madgwick filter of the ``ahrs`` package
(Garcia, https://github.com/Mayitzin/ahrs, MIT; Madgwick, Harrison & Vaidyanathan 2011, "Estimation of IMU
and MARG orientation using a gradient descent algorithm", IEEE ICORR), IMU-only (no magnetometer: indoor
magnetic fields near force plates and treadmills are unreliable, and heading does not affect the vertical),
initialised from gravity over the first ``ImportConfig.ahrs_init_s`` s (trials start standing). Heading is
therefore relative to the sensor's initial yaw; the z (up) axis is absolute. Free acceleration is then
``R(q) @ acc - (0, 0, g)`` with ``g = ImportConfig.gravity_mps2`` on the ENU z axis.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from obstacle_phase.errors import RecordingError
from obstacle_phase.io._bounds import (
    MAX_ABS_ACC_MPS2,
    MAX_GYRO_RADPS,
    MAX_TIMESTAMP_S,
    check_abs_bound,
    check_gravity_units,
    check_orientations,
)
from obstacle_phase.io._tables import angular_velocity_radps, find_columns, parse_table
from obstacle_phase.io.config import ImportConfig
from obstacle_phase.io.recording import ImuSamples

_QUAT_SETS = (("Quat_q0", "Quat_q1", "Quat_q2", "Quat_q3"), ("Quat_w", "Quat_x", "Quat_y", "Quat_z"))
_EULER_SETS = (("Roll", "Pitch", "Yaw"), ("Euler_X", "Euler_Y", "Euler_Z"))
_FREE_SETS = (("FreeAcc_X", "FreeAcc_Y", "FreeAcc_Z"), ("FreeAcc_E", "FreeAcc_N", "FreeAcc_U"))
#: a counter step this large (half the counter's range) is a jump backwards (packets out of order), not
#: dropped packets: 32768 packets are 5.5 min at 100 Hz
_COUNTER_MAX_STEP = 65536 // 2
_FINE_MAX_STEP = 2**31
#: header rate and SampleTimeFine must agree within this fraction (the ticks are exact: 100 per sample at 100 Hz)
_RATE_AGREEMENT = 0.02
#: specific force at rest is gravity; below this mean norm (m/s^2) the tilt cannot be initialised from it
_MIN_GRAVITY_NORM_MPS2 = 5.0


@dataclass
class XsensData:
    """One Xsens export: ``imu`` on the IMU's clock (0 at the first sample), and how each part was obtained."""

    imu: ImuSamples
    rate_hz: float
    #: "file:quaternion", "file:euler" or "ahrs:madgwick"
    orientation_source: str
    #: "file" or "derived"
    free_acc_source: str
    source: str
    #: "file" or "derived:quaternion" (exports without Gyr_* columns)
    gyro_source: str = "file"
    #: what the reader noticed and corrected (e.g. a unit), for the recording's metadata
    notes: list = field(default_factory=list)


def _required(path: Path, columns: list[str], values: np.ndarray, names: tuple[str, ...], line_nos: list[int],
              what: str) -> np.ndarray:
    idx = find_columns(columns, names)
    if idx is None:
        missing = [n for n in names if n.lower() not in [c.lower() for c in columns]]
        raise RecordingError(f"{path}: column {missing[0]}: missing (expected {what})")
    out = values[:, idx]
    return _finite(path, out, [columns[j] for j in idx], line_nos, what)


def _finite(path: Path, out: np.ndarray, names: list[str], line_nos: list[int], what: str) -> np.ndarray:
    bad = ~np.isfinite(out)
    if bad.any():
        r, c = np.argwhere(bad.reshape(len(out), -1))[0]
        raise RecordingError(f"{path}: line {line_nos[r]}, column {names[c]}: expected a number ({what})")
    return out


def _clock_steps(path: Path, c: np.ndarray, modulus: int, max_step: int, name: str, line_nos: list[int],
                 what: str) -> np.ndarray:
    """Forward steps of a wrapping counter; a repeat or a jump backwards (a step of half the range or more:
    swapped packets would otherwise read as a wrap, i.e. a phantom gap of minutes) is refused."""
    steps = np.diff(c) % modulus
    bad = np.flatnonzero((steps == 0) | (steps >= max_step))
    if bad.size:
        k = int(bad[0]) + 1
        got = "again" if steps[k - 1] == 0 else f"after {c[k - 1]:.0f} (a jump backwards: packets out of order?)"
        raise RecordingError(f"{path}: line {line_nos[k]}, column {name}: expected increasing {what}, got "
                             f"{c[k]:.0f} {got}")
    return steps


def _timestamps(path: Path, columns: list[str], values: np.ndarray, rate: float | None,
                line_nos: list[int], default_rate_hz: float | None = None) -> tuple[np.ndarray, float]:
    """IMU clock (s, 0 at the first sample) and the rate (Hz); ``default_rate_hz`` stands in for a header
    without a rate when there is no SampleTimeFine column."""
    if rate is None and default_rate_hz is not None and find_columns(columns, ("SampleTimeFine",)) is None:
        rate = float(default_rate_hz)
    counter = find_columns(columns, ("PacketCounter",)) or find_columns(columns, ("Counter",))
    fine = find_columns(columns, ("SampleTimeFine",))
    fine_steps = None
    if fine is not None:
        f = _finite(path, values[:, fine[0]], ["SampleTimeFine"], line_nos, "sample time")
        if np.any((f < 0) | (f >= 2**32) | (f != np.round(f))):
            k = int(np.flatnonzero((f < 0) | (f >= 2**32) | (f != np.round(f)))[0])
            raise RecordingError(f"{path}: line {line_nos[k]}, column SampleTimeFine: expected a whole number of "
                                 f"1e-4 s ticks in [0, 2^32), got {f[k]!r}")
        fine_steps = _clock_steps(path, f, 2**32, _FINE_MAX_STEP, "SampleTimeFine", line_nos, "sample times")
        fine_rate = 1e4 / float(np.median(fine_steps))
        if rate is not None and abs(fine_rate - rate) > _RATE_AGREEMENT * rate:
            raise RecordingError(f"{path}: header Update Rate / Sample rate: {rate:g} Hz disagrees with "
                                 f"SampleTimeFine ({fine_rate:g} Hz from its median step of "
                                 f"{float(np.median(fine_steps)):g} ticks of 1e-4 s); expected them to agree "
                                 f"within {_RATE_AGREEMENT:.0%}")
    if counter is not None and rate is not None:
        name = columns[counter[0]]
        c = _finite(path, values[:, counter[0]], [name], line_nos, "packet counter")
        if np.any((c < 0) | (c >= 65536) | (c != np.round(c))):
            k = int(np.flatnonzero((c < 0) | (c >= 65536) | (c != np.round(c)))[0])
            raise RecordingError(f"{path}: line {line_nos[k]}, column {name}: expected a whole packet counter in "
                                 f"[0, 65535], got {c[k]!r}")
        steps = _clock_steps(path, c, 65536, _COUNTER_MAX_STEP, name, line_nos, "packet counters")
        return np.concatenate([[0.0], np.cumsum(steps)]) / rate, rate
    if fine_steps is not None:
        t = np.concatenate([[0.0], np.cumsum(fine_steps)]) * 1e-4
        return t, (rate if rate is not None else 1e4 / float(np.median(fine_steps)))
    if rate is None:
        raise RecordingError(f"{path}: header Update Rate / Sample rate: missing (expected '// Update Rate: "
                             "<Hz>Hz' when there is no SampleTimeFine column, or the rate as --imu-rate-hz)")
    return np.arange(len(values)) / rate, rate


def _tilt_quaternion(acc_mean: np.ndarray) -> np.ndarray:
    """wxyz quaternion sensor->global with zero heading that maps the measured gravity direction onto +z."""
    from scipy.spatial.transform import Rotation

    rot, _ = Rotation.align_vectors([[0.0, 0.0, 1.0]], [acc_mean / np.linalg.norm(acc_mean)])
    x, y, z, w = rot.as_quat()
    return np.array([w, x, y, z])


def estimate_orientation(t_s: np.ndarray, acc_mps2: np.ndarray, gyro_radps: np.ndarray,
                         config: ImportConfig | None = None) -> np.ndarray:
    """Orientation sensor->global (ENU, z up), wxyz (S, 4), with ahrs' Madgwick IMU filter.

    Parameters
    ----------
    t_s : (S,) IMU clock, s (uneven steps, e.g. dropped packets, are integrated with their own dt).
    acc_mps2 : (S, 3) specific force, sensor frame, m/s^2. gyro_radps : (S, 3) angular rate, sensor frame.
    """
    from ahrs.filters import Madgwick

    config = config or ImportConfig()
    n = len(t_s)
    rate = 1.0 / float(np.median(np.diff(t_s))) if n > 1 else 100.0
    n_init = max(1, round(config.ahrs_init_s * rate))
    q = np.empty((n, 4))
    q[0] = _tilt_quaternion(acc_mps2[:n_init].mean(axis=0))
    filt = Madgwick(gain=config.ahrs_gain, frequency=rate)
    dt = np.diff(t_s)
    for i in range(1, n):
        q[i] = filt.updateIMU(q[i - 1], gyr=gyro_radps[i], acc=acc_mps2[i], dt=float(dt[i - 1]))
    return q


def free_acceleration(quat_wxyz: np.ndarray, acc_mps2: np.ndarray, gravity_mps2: float = 9.81) -> np.ndarray:
    """Free acceleration (S, 3), global ENU frame, m/s^2: sensor acc rotated by ``quat_wxyz``, minus g on z."""
    from scipy.spatial.transform import Rotation

    rot = Rotation.from_quat(quat_wxyz[:, [1, 2, 3, 0]])
    return rot.apply(acc_mps2) - np.array([0.0, 0.0, gravity_mps2])


def read_xsens(path: str | os.PathLike, config: ImportConfig | None = None) -> XsensData:
    """Read an MT Manager export into :class:`ImuSamples` (free acceleration, orientation, angular rate).

    Returns
    -------
    XsensData with ``imu.t_s`` (S,) s from 0, ``imu.free_acc_mps2`` (S, 3) ENU, ``imu.quat_wxyz`` (S, 4)
    sensor->ENU, ``imu.gyro_radps`` (S, 3) sensor frame.
    """
    from scipy.spatial.transform import Rotation

    config = config or ImportConfig()
    path = Path(path)
    rate, columns, values, line_nos = parse_table(path)
    t_s, rate = _timestamps(path, columns, values, rate, line_nos, config.imu_rate_hz)
    if not (math.isfinite(rate) and rate > 0):
        raise RecordingError(f"{path}: rate: expected a rate > 0 Hz from the header or SampleTimeFine, got {rate}")
    if not np.all(np.abs(t_s) <= MAX_TIMESTAMP_S):
        k = int(np.flatnonzero(~(np.abs(t_s) <= MAX_TIMESTAMP_S))[0])
        raise RecordingError(f"{path}: line {line_nos[k]}: time {t_s[k]:.6g} s at {rate:g} Hz; expected a time within "
                             f"+-{MAX_TIMESTAMP_S:g} s of the first sample (check the rate)")
    acc = _required(path, columns, values, ("Acc_X", "Acc_Y", "Acc_Z"), line_nos, "acceleration in m/s^2")
    check_abs_bound(path, acc, MAX_ABS_ACC_MPS2, "an acceleration in m/s^2", line_nos, ["Acc_X", "Acc_Y", "Acc_Z"])
    has_quat = any(find_columns(columns, names) is not None for names in _QUAT_SETS)
    if find_columns(columns, ("Gyr_X", "Gyr_Y", "Gyr_Z")) is None and has_quat:
        gyr = None  # Awinda / MT Manager 2022: derived from the quaternions below
    else:
        gyr = _required(path, columns, values, ("Gyr_X", "Gyr_Y", "Gyr_Z"), line_nos, "angular rate in rad/s")
        check_abs_bound(path, gyr, MAX_GYRO_RADPS, "an angular rate in rad/s", line_nos, ["Gyr_X", "Gyr_Y", "Gyr_Z"])

    quat = None
    for names in _QUAT_SETS:
        if find_columns(columns, names) is not None:
            quat = _required(path, columns, values, names, line_nos, "orientation quaternion")
            norm = np.linalg.norm(quat, axis=1, keepdims=True)
            if np.any(np.abs(norm - 1) > 0.01):
                k = int(np.flatnonzero(np.abs(norm[:, 0] - 1) > 0.01)[0])
                raise RecordingError(f"{path}: line {line_nos[k]}, column {names[0]}: expected a unit quaternion, "
                                     f"got norm {norm[k, 0]:.4f}")
            quat = quat / norm
            check_orientations(path, quat, t_s, acc, line_nos, rate)
            orientation = "file:quaternion"
            break
    else:
        for names in _EULER_SETS:
            if find_columns(columns, names) is not None:
                rpy = _required(path, columns, values, names, line_nos, "Euler angles in deg")
                # Xsens Euler: R = Rz(yaw) Ry(pitch) Rx(roll), sensor -> global
                x, y, z, w = Rotation.from_euler("ZYX", rpy[:, ::-1], degrees=True).as_quat().T
                quat = np.stack([w, x, y, z], axis=1)
                orientation = "file:euler"
                break
        else:
            n_init = max(1, round(config.ahrs_init_s * rate))
            g_norm = float(np.linalg.norm(acc[:n_init].mean(axis=0)))
            if not g_norm >= _MIN_GRAVITY_NORM_MPS2:
                raise RecordingError(f"{path}: columns Acc_X/Acc_Y/Acc_Z: expected gravity (~9.81 m/s^2) in the "
                                     f"first {config.ahrs_init_s:g} s to initialise the orientation (the export "
                                     f"has none), got a mean norm of {g_norm:.3g} m/s^2")
            quat = estimate_orientation(t_s, acc, gyr, config)
            orientation = "ahrs:madgwick"

    check_gravity_units(path, acc, ["Acc_X", "Acc_Y", "Acc_Z"])
    gyro_source = "file"
    if gyr is None:
        gyr = angular_velocity_radps(quat, t_s)
        gyro_source = "derived:quaternion"
    free = None
    for names in _FREE_SETS:
        if find_columns(columns, names) is not None:
            free = _required(path, columns, values, names, line_nos, "free acceleration in m/s^2")
            check_abs_bound(path, free, MAX_ABS_ACC_MPS2, "a free acceleration in m/s^2", line_nos, list(names))
            free_source = "file"
            break
    if free is None:
        free = free_acceleration(quat, acc, config.gravity_mps2)
        free_source = "derived"
    imu = ImuSamples(t_s=t_s, free_acc_mps2=free, quat_wxyz=quat, gyro_radps=gyr)
    return XsensData(imu=imu, rate_hz=float(rate), orientation_source=orientation, free_acc_source=free_source,
                     source=path.name, gyro_source=gyro_source)
