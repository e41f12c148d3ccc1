"""Xsens MT Manager 2022 / Awinda exports (io/awinda.py): reading, sessions, sagittal angles, bad input."""

from __future__ import annotations

from pathlib import Path

import dataset_writers as W
import numpy as np
import pytest

from obstacle_phase.io.awinda import (
    AWINDA_DEFAULT_RATE_HZ,
    load_awinda_session,
    read_awinda_txt,
    read_imu_mapping,
    sagittal_angles,
)
from obstacle_phase.io.config import ImportConfig
from obstacle_phase.io.recording import RecordingError
from obstacle_phase.io.xsens import read_xsens

#: the fetched copy (``obstacle-phase datasets fetch``, as .ci/run does), else the mirror beside the clone
SHARED_AWINDA = next((p for p in (Path(__file__).resolve().parents[2] / "data" / "external" / "awinda-obstacle-laps",
                                  Path(__file__).resolve().parents[3] / "shared" / "datasets" / "awinda-obstacle-laps")
                      if p.is_dir()), Path("none"))


@pytest.fixture
def session(tmp_path):
    return W.write_awinda_session(tmp_path, drop={"00B4AB25": [300]})


def test_read_one_export_counter_wrap_rate_and_quaternions(session):
    data, _, (t, _, _) = session
    s = read_awinda_txt(next(data.glob("*_00B4AB2B.txt")))
    assert s.rate_hz == AWINDA_DEFAULT_RATE_HZ == 40.0
    assert s.device_id == "00B4AB2B" and s.header["Coordinate system"] == "ENU"
    # the counter starts at 65000 and wraps at 65536: unwrapped it is consecutive
    assert s.packet_counter[0] == 65000 and np.all(np.diff(s.packet_counter) == 1)
    np.testing.assert_allclose(s.t_s, t, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(s.quat_wxyz, axis=1), 1.0, atol=1e-12)
    assert s.acc_mps2.shape == (len(t), 3) and s.acc is s.acc_mps2 and s.quat is s.quat_wxyz
    # standing still: the measured specific force is gravity (written with 0.05 m/s^2 noise)
    assert abs(np.linalg.norm(s.acc_mps2[:40].mean(axis=0)) - 9.81) < 0.05


def test_dropped_packet_is_a_gap_in_time(session):
    data, _, (t, _, _) = session
    s = read_awinda_txt(next(data.glob("*_00B4AB25.txt")))
    assert len(s.t_s) == len(t) - 1
    k = int(np.flatnonzero(np.diff(s.t_s) > 1.5 / 40.0)[0])
    assert k == 299 and s.t_s[k + 1] - s.t_s[k] == pytest.approx(2 / 40.0)


def test_mapping_capitalisation_and_session_segments(session):
    data, mapping, _ = session
    m = read_imu_mapping(mapping)
    assert m["00B4AB2D"] == "left_thigh" and m["00B4AB31"] == "right_upper_arm"
    s = load_awinda_session(data, mapping)
    assert sorted(s) == ["left_shank", "left_thigh", "pelvis", "right_shank", "right_thigh"]
    assert s["left_thigh"].device_id == "00B4AB2D"


def test_sagittal_angles_match_the_written_motion_through_a_turn(session):
    """Each sensor has its own random mounting and the walk turns by 180 deg: the angles are the written ones
    (tolerance 1 deg: 6-decimal quaternions, a slerped dropped packet, and the turn's small pull on the
    flexion axis estimate)."""
    data, mapping, (t, _, truth) = session
    df = sagittal_angles(load_awinda_session(data, mapping))
    assert list(df.columns) == ["t_s", "packet_counter", "left_thigh_deg", "left_shank_deg", "left_knee_deg",
                                "right_thigh_deg", "right_shank_deg", "right_knee_deg"]
    np.testing.assert_allclose(df["t_s"], t, atol=1e-12)
    for side in ("left", "right"):
        for seg in ("thigh", "shank"):
            err = np.abs(df[f"{side}_{seg}_deg"].to_numpy() - truth[f"{side}_{seg}"])
            assert err.max() < 1.0, (side, seg, err.max())
        knee_true = truth[f"{side}_thigh"] - truth[f"{side}_shank"]
        assert np.abs(df[f"{side}_knee_deg"].to_numpy() - knee_true).max() < 1.5


def test_xsens_importer_accepts_an_awinda_export(session):
    """``obstacle-phase import --imu MT_...txt``: orientation from the quaternions, angular rate derived."""
    data, _, (t, heading, truth) = session
    f = next(data.glob("*_00B4AB2B.txt"))
    with pytest.raises(RecordingError, match="header Update Rate / Sample rate: missing.*--imu-rate-hz"):
        read_xsens(f)
    d = read_xsens(f, ImportConfig(imu_rate_hz=40.0))
    assert d.orientation_source == "file:quaternion" and d.gyro_source == "derived:quaternion"
    np.testing.assert_allclose(d.imu.t_s, t, atol=1e-12)
    # the angular speed from the quaternions is the written motion's (thigh flexion + the turn), rad/s
    ang = np.radians(truth["right_thigh"])
    speed_true = np.hypot(np.gradient(ang, t), np.gradient(heading, t))
    got = np.linalg.norm(d.imu.gyro_radps, axis=1)
    # forward differences vs central: compare on the midpoints, within 5 % of the peak speed, away from the
    # motion's kinks (walk fade-in at 2-3 s, turn at 12-13.5 s) where np.gradient halves the rate
    mid = 0.5 * (speed_true[:-1] + speed_true[1:])
    smooth = np.min(np.abs(t[:-1, None] - np.array([2.0, 3.0, 12.0, 13.5])[None, :]), axis=1) > 0.1
    assert smooth.mean() > 0.9
    assert np.abs(got[:-1] - mid)[smooth].max() < 0.05 * speed_true.max()


def _one_file(tmp_path, edit):
    counter = np.arange(100, 180)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (80, 1))
    acc = np.tile([0.0, 0.0, 9.81], (80, 1))
    counter, acc, q = edit(counter.copy(), acc.copy(), q.copy())
    return W.write_awinda_txt(tmp_path / "MT_x_00B4AB2B.txt", counter, acc, q)


def _set(a, i, v):
    a[i] = v
    return a


@pytest.mark.parametrize("edit, expected", [
    (lambda c, a, q: (_set(c, slice(40, None), c[40:] + 50), a, q),
     "line 54, column PacketCounter: expected the next packet (a step of 1 to 10), got 139 -> 190"),
    (lambda c, a, q: (_set(c, 40, 139), a, q),
     "line 54, column PacketCounter: expected the next packet (a step of 1 to 10), got 139 -> 139"),
    (lambda c, a, q: (c, a, _set(q, 10, [0.9, 0.0, 0.0, 0.0])),
     "line 24, column Quat_q0..Quat_q3: expected a unit quaternion (norm 1 +- 0.01), got norm 0.9000"),
])
def test_bad_awinda_export_is_one_line_error(tmp_path, edit, expected):
    p = _one_file(tmp_path, edit)
    with pytest.raises(RecordingError) as exc:
        read_awinda_txt(p)
    msg = str(exc.value)
    assert msg.startswith(f"{p}: ") and expected in msg and "\n" not in msg, msg


def test_missing_column_names_it(tmp_path):
    p = _one_file(tmp_path, lambda c, a, q: (c, a, q))
    p.write_text(p.read_text().replace("\tQuat_q3\n", "\tQuat_w\n"))
    with pytest.raises(RecordingError, match=r"MT_x_00B4AB2B\.txt: column Quat_q3: missing \(expected the "
                                             r"Awinda export columns PacketCounter Acc_X"):
        read_awinda_txt(p)


def test_session_without_a_shank_names_the_segment(session):
    data, mapping, _ = session
    next(data.glob("*_00B4AB27.txt")).unlink()
    with pytest.raises(RecordingError, match="segment right_shank: missing"):
        sagittal_angles(load_awinda_session(data, mapping))


def test_bad_mapping_xml(tmp_path):
    p = tmp_path / "m.xml"
    p.write_text("<OpenSimDocument><ExperimentalSensor name='_1'>")
    with pytest.raises(RecordingError, match=r"m\.xml: file: not valid XML"):
        read_imu_mapping(p)


@pytest.mark.skipif(not SHARED_AWINDA.is_dir(), reason="no ../shared/datasets/awinda-obstacle-laps")
def test_real_laps_crossing_strides_stand_out_in_the_thigh():
    """The real laps: level strides peak at 20-40 deg thigh flexion, obstacle crossings at 45-90 deg
    (../shared/datasets/README.md); the knee stays within -10..140 deg. The walk starts after the standing
    period (12-19 s); before it the subject raises each leg twice (75-82 deg thigh, ~40 deg knee): left out."""
    from scipy.signal import find_peaks

    s = load_awinda_session(SHARED_AWINDA / "Data" / "Awinda IMUs" / "Test 4",
                            SHARED_AWINDA / "Analysis" / "Setup" / "myIMUMappings.xml")
    df = sagittal_angles(s)
    for side in ("left", "right"):
        th = df[f"{side}_thigh_deg"].to_numpy()
        peaks, _ = find_peaks(th, distance=30, prominence=10)
        peaks = peaks[df["t_s"].to_numpy()[peaks] > 20.0]
        level = th[peaks][th[peaks] < 45]
        high = th[peaks][th[peaks] >= 45]
        assert len(level) >= 20 and 20 <= np.median(level) <= 40, (side, np.median(level))
        assert len(high) >= 5 and np.all(high <= 90), (side, high)
        knee_at = [df[f"{side}_knee_deg"].to_numpy()[max(0, i - 20): i + 20].max() for i in peaks[th[peaks] >= 50]]
        assert np.all(np.array(knee_at) > 75), (side, knee_at)  # crossings: the knee folds too
        knee = df[f"{side}_knee_deg"].to_numpy()
        assert -10 < knee.min() and knee.max() < 140
