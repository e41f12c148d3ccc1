"""Xsens MT Manager exports: old and new layouts, and free acceleration derived from a known motion."""

from __future__ import annotations

import numpy as np
import pytest
from io_builders import FIXTURES
from scipy.spatial.transform import Rotation

from obstacle_phase.io.recording import RecordingError
from obstacle_phase.io.xsens import read_xsens


def test_new_tab_export_with_counter_wrap_quaternion_and_free_acc():
    d = read_xsens(FIXTURES / "xsens_mtmanager_new.txt")
    assert d.rate_hz == 100.0 and len(d.imu.t_s) == 30
    # PacketCounter runs 65520 .. 65535, 0 .. 13: the wrap must not break the 10 ms steps
    np.testing.assert_allclose(np.diff(d.imu.t_s), 0.01, atol=1e-12)
    assert d.orientation_source == "file:quaternion" and d.free_acc_source == "file"
    np.testing.assert_allclose(d.imu.quat_wxyz[0], [0.984808, 0.173648, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(d.imu.free_acc_mps2[0], [0.0, -0.003, 0.002], atol=1e-9)
    assert d.imu.gyro_radps.shape == (30, 3)


def test_old_comma_export_without_orientation_goes_through_the_ahrs():
    d = read_xsens(FIXTURES / "xsens_mtmanager_old.csv")
    assert d.rate_hz == 120.0 and len(d.imu.t_s) == 48
    np.testing.assert_allclose(d.imu.t_s[-1], 47 / 120.0, atol=1e-12)
    assert d.orientation_source == "ahrs:madgwick" and d.free_acc_source == "derived"
    # the fixture rests tilted 20 deg about x; the tilt from gravity is exact up to the 0.01 m/s^2 noise
    # (atan(0.01 / 9.81) ~ 0.06 deg), and the free acceleration of a resting sensor is that noise
    tilt_deg = np.degrees(Rotation.from_quat(d.imu.quat_wxyz[:, [1, 2, 3, 0]]).as_euler("xyz")[:, 0])
    np.testing.assert_allclose(tilt_deg, 20.0, atol=0.2)
    assert np.abs(d.imu.free_acc_mps2).max() < 0.05


def test_wxyz_quaternion_and_rate_from_sample_time_fine_wrapping():
    d = read_xsens(FIXTURES / "xsens_wxyz_samplefine.txt")
    assert d.rate_hz == 100.0 and len(d.imu.t_s) == 20
    np.testing.assert_allclose(np.diff(d.imu.t_s), 0.01, atol=1e-12)  # through the 2^32 wrap
    assert d.orientation_source == "file:quaternion" and d.free_acc_source == "file"
    np.testing.assert_allclose(d.imu.free_acc_mps2[3], [0.01, 0.0, -0.02])


def _known_motion(rate_hz=100.0, duration_s=10.0, g=9.81):
    """Orientation and free acceleration prescribed analytically; what an ideal IMU would measure."""
    t = np.arange(round(duration_s * rate_hz)) / rate_hz

    def ramp(t):  # still for 0.3 s (the filter's initialisation), then motion fading in over 1 s
        return np.clip((t - 0.3) / 1.0, 0, 1)[..., None]

    def rot(t):  # yaw, pitch, roll (deg), Z-Y-X: like a shank swinging and rolling
        ypr = np.stack([30 * np.sin(2 * np.pi * 0.5 * t), 10 * np.sin(2 * np.pi * 1.1 * t),
                        15 * np.sin(2 * np.pi * 0.8 * t)], -1) * ramp(t)
        return Rotation.from_euler("ZYX", ypr, degrees=True)

    free = np.stack([1.5 * np.sin(2 * np.pi * 1.0 * t), 0.8 * np.sin(2 * np.pi * 0.7 * t),
                     2.0 * np.sin(2 * np.pi * 1.5 * t)], -1) * ramp(t)
    h = 1e-5
    gyro = (rot(t - h / 2).inv() * rot(t + h / 2)).as_rotvec() / h  # body rate, central difference
    acc = rot(t).inv().apply(free + [0.0, 0.0, g])  # specific force in the sensor frame
    return t, acc, gyro, free, rot(t)


def _write_old_export(path, rate_hz, acc, gyro, euler_deg=None):
    cols = ["Counter", "Acc_X", "Acc_Y", "Acc_Z", "Gyr_X", "Gyr_Y", "Gyr_Z"]
    if euler_deg is not None:
        cols += ["Roll", "Pitch", "Yaw"]
    lines = [f"// Sample rate: {rate_hz:.1f}Hz", "// Scenario: 5.9", ",".join(cols) + ","]
    for i in range(len(acc)):
        vals = [str((60000 + i) % 65536), *(f"{v:.6f}" for v in acc[i]), *(f"{v:.6f}" for v in gyro[i])]
        if euler_deg is not None:
            vals += [f"{v:.4f}" for v in euler_deg[i]]
        lines.append(",".join(vals) + ",")
    path.write_text("\n".join(lines) + "\n")


def test_derived_free_acceleration_of_a_known_motion_matches(tmp_path):
    t, acc, gyro, free_true, rot_true = _known_motion()
    p = tmp_path / "motion.csv"
    _write_old_export(p, 100.0, acc, gyro)
    d = read_xsens(p)
    assert d.orientation_source == "ahrs:madgwick"
    np.testing.assert_allclose(d.imu.t_s, t, atol=1e-9)  # counter wraps at 65536 after 5.5 s
    rot_est = Rotation.from_quat(d.imu.quat_wxyz[:, [1, 2, 3, 0]])
    err = (rot_est * rot_true.inv()).as_rotvec()
    tilt_deg = np.degrees(np.hypot(err[:, 0], err[:, 1]))
    # Madgwick (gain 0.033) lets the linear acceleration (up to 2.4 m/s^2, i.e. a 14 deg apparent tilt of
    # gravity) pull the estimate only slowly: bound 2 deg, a seventh of what a filter that trusts the
    # accelerometer's direction would show (and the tilt that the free-acceleration bounds below allow)
    assert tilt_deg.max() < 2.0
    e = d.imu.free_acc_mps2 - free_true
    rmse = np.sqrt((e**2).mean(axis=0))
    # a tilt error d moves g sin(d) into the horizontal (9.81 sin 2deg = 0.34 m/s^2 peak) but only
    # g (1 - cos d) + |a_h| sin d into the vertical (0.006 + 1.7 * 0.035 = 0.065 m/s^2 peak): bound the
    # RMSE at half those peaks. A wrong frame convention (conjugate quaternion) gives errors of m/s^2.
    assert rmse[2] < 0.03, rmse
    assert rmse[:2].max() < 0.17, rmse


def test_euler_columns_give_the_orientation(tmp_path):
    _, acc, gyro, free_true, rot_true = _known_motion(duration_s=2.0)
    ypr = rot_true.as_euler("ZYX", degrees=True)
    p = tmp_path / "euler.csv"
    _write_old_export(p, 100.0, acc, gyro, euler_deg=ypr[:, ::-1])  # Roll, Pitch, Yaw columns
    d = read_xsens(p)
    assert d.orientation_source == "file:euler"
    err_deg = np.degrees((Rotation.from_quat(d.imu.quat_wxyz[:, [1, 2, 3, 0]]) * rot_true.inv()).magnitude())
    assert err_deg.max() < 1e-3  # only the 4-decimal rounding of the file
    np.testing.assert_allclose(d.imu.free_acc_mps2, free_true, atol=2e-4)


@pytest.mark.parametrize("edit, expected", [
    (lambda s: s.replace("Gyr_Y", "Gyro_Y"), "column Gyr_Y: missing (expected angular rate in rad/s)"),
    (lambda s: s.replace("// Sample rate: 120.0Hz\n", ""), "header Update Rate / Sample rate: missing"),
    (lambda s: s.replace("\n1003,", "\n1002,"), "line 9, column Counter: expected increasing packet counters, got 1002 again"),
])
def test_bad_xsens_export_is_one_line_error(tmp_path, edit, expected):
    p = tmp_path / "bad.csv"
    p.write_text(edit((FIXTURES / "xsens_mtmanager_old.csv").read_text()))
    with pytest.raises(RecordingError) as exc:
        read_xsens(p)
    assert str(exc.value).startswith(f"{p}: ") and expected in str(exc.value), str(exc.value)
    assert "\n" not in str(exc.value)


def test_empty_acc_cell_names_line_and_column(tmp_path):
    lines = (FIXTURES / "xsens_mtmanager_new.txt").read_text().split("\n")
    cells = lines[15].split("\t")
    cells[3] = ""  # Acc_Y
    lines[15] = "\t".join(cells)
    p = tmp_path / "x.txt"
    p.write_text("\n".join(lines))
    with pytest.raises(RecordingError, match=r"x\.txt: line 16, column Acc_Y: expected a number"):
        read_xsens(p)
