"""The MCAP writer's own checks (``mcap_format._check_recording``): each structural fault of a Recording is
refused naming the channel, the field and what was expected, and the limits themselves are accepted (one
marker frame, one IMU sample, no IMU sample in a mocap-only recording, a first timestamp of 0 s)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from io_builders import make_recording

from obstacle_phase.io import mcap_format as mf
from obstacle_phase.io.recording import ANKLE_FROM_MARKER, ImuSamples, Recording, RecordingError, no_imu

M, I = mf.MARKERS_TOPIC, mf.IMU_TOPIC


def _markers(rec: Recording, **kw) -> Recording:
    return dataclasses.replace(rec, markers=dataclasses.replace(rec.markers, **kw))


def _imu(rec: Recording, **kw) -> Recording:
    return dataclasses.replace(rec, imu=dataclasses.replace(rec.imu, **kw))


def _refused(tmp_path, rec: Recording, pattern: str) -> str:
    with pytest.raises(RecordingError, match=pattern) as exc:
        mf.write_recording(tmp_path / "t.mcap", rec)
    assert list(tmp_path.iterdir()) == []
    return str(exc.value)


def _short(frames: int, samples: int) -> Recording:
    """A recording cut to ``frames`` marker frames and ``samples`` IMU samples."""
    rec = make_recording(duration_s=0.5)
    rec = _markers(rec, t_s=rec.markers.t_s[:frames], xyz_mm=rec.markers.xyz_mm[:frames])
    return _imu(rec, t_s=rec.imu.t_s[:samples], free_acc_mps2=rec.imu.free_acc_mps2[:samples],
                quat_wxyz=rec.imu.quat_wxyz[:samples], gyro_radps=rec.imu.gyro_radps[:samples])


@pytest.mark.parametrize("t_s", [np.zeros((3, 2)), np.float64(0.0), np.empty(0)], ids=["2-D", "0-D", "empty"])
def test_marker_times_must_be_one_dimensional_with_a_frame(tmp_path, t_s):
    rec = make_recording()
    rec = _markers(rec, t_s=t_s)
    _refused(tmp_path, rec, rf"channel {M}: t_s: expected a 1-D array of at least 1 frame")


def test_one_marker_frame_and_one_imu_sample_are_enough(tmp_path):
    back = mf.read_recording(mf.write_recording(tmp_path / "t.mcap", _short(1, 1)))
    assert len(back.markers.t_s) == 1 and len(back.imu.t_s) == 1


@pytest.mark.parametrize("frames", [-1, +1], ids=["one-frame-fewer", "one-frame-more"])
def test_marker_positions_must_match_the_frames_and_names(tmp_path, frames):
    rec = make_recording()
    xyz = rec.markers.xyz_mm
    xyz = xyz[:frames] if frames < 0 else np.concatenate([xyz, xyz[-1:]])
    _refused(tmp_path, _markers(rec, xyz_mm=xyz), rf"channel {M}: xyz_mm: expected shape \(F, M, 3\)")


def test_marker_names_must_be_unique(tmp_path):
    rec = make_recording()
    names = [*rec.markers.names, rec.markers.names[0]]
    xyz = np.concatenate([rec.markers.xyz_mm, rec.markers.xyz_mm[:, :1]], axis=1)
    _refused(tmp_path, _markers(rec, names=names, xyz_mm=xyz), rf"channel {M}: names: expected unique marker")


@pytest.mark.parametrize("field,width", [("free_acc_mps2", 3), ("quat_wxyz", 4), ("gyro_radps", 3)])
@pytest.mark.parametrize("delta", [-1, +1], ids=["narrower", "wider"])
def test_each_imu_array_must_have_its_width(tmp_path, field, width, delta):
    rec = make_recording()
    n = len(rec.imu.t_s)
    msg = _refused(tmp_path, _imu(rec, **{field: np.ones((n, width + delta))}),
                   rf"channel {I}: {field}: expected shape \({n}, {width}\) with at least 1 sample")
    assert f"got ({n}, {width + delta})" in msg


def test_imu_arrays_must_have_one_row_per_timestamp(tmp_path):
    rec = make_recording()
    _refused(tmp_path, _imu(rec, gyro_radps=rec.imu.gyro_radps[:-1]), rf"channel {I}: gyro_radps: expected shape")


def test_an_imu_channel_without_samples_is_refused_unless_the_recording_is_mocap_only(tmp_path):
    rec = make_recording()
    _refused(tmp_path, dataclasses.replace(rec, imu=no_imu()), rf"channel {I}: t_s: expected shape \(0,\) with "
             "at least 1 sample")
    mocap_only = dataclasses.replace(rec, imu=no_imu(), meta=dataclasses.replace(
        rec.meta, extra={"ankle_height_source": ANKLE_FROM_MARKER}))
    back = mf.read_recording(mf.write_recording(tmp_path / "m.mcap", mocap_only))
    assert len(back.imu.t_s) == 0
    # a mocap-only recording's IMU arrays still need their shapes; the message names its own minimum
    bad = dataclasses.replace(mocap_only, imu=ImuSamples(t_s=np.empty(0), free_acc_mps2=np.empty((0, 2)),
                                                          quat_wxyz=np.empty((0, 4)), gyro_radps=np.empty((0, 3))))
    with pytest.raises(RecordingError, match=r"free_acc_mps2: expected shape \(0, 3\) with at least 0 sample"):
        mf.write_recording(tmp_path / "b.mcap", bad)


@pytest.mark.parametrize("topic", ["markers", "imu"])
def test_timestamps_must_be_finite_and_start_at_or_after_zero(tmp_path, topic):
    rec = make_recording(offset_s=0.0)
    edit, name = (_markers, M) if topic == "markers" else (_imu, I)
    t = getattr(rec, topic).t_s
    assert t[0] == 0.0
    mf.write_recording(tmp_path / "ok.mcap", rec)  # 0 s is allowed
    (tmp_path / "ok.mcap").unlink()
    neg = t.copy()
    neg[0] = -0.5  # only the first one is negative (the others stay >= 0)
    _refused(tmp_path, edit(rec, t_s=neg), rf"channel {name}: t_s: expected finite timestamps >= 0 s")
    if topic == "markers":  # the IMU's NaN is caught by its finite-values check first
        nan = t.copy()
        nan[3] = np.nan
        _refused(tmp_path, edit(rec, t_s=nan), rf"channel {name}: t_s: expected finite timestamps >= 0 s")


@pytest.mark.parametrize("topic", ["markers", "imu"])
def test_a_repeated_or_backward_timestamp_is_named_by_its_first_index(tmp_path, topic):
    rec = make_recording()
    edit, name = (_markers, M) if topic == "markers" else (_imu, I)
    t = getattr(rec, topic).t_s.copy()
    t[7] = t[6] - 0.001  # backwards at index 7 ...
    t[30] = t[29]  # ... and repeated at index 30: the first is named
    msg = _refused(tmp_path, edit(rec, t_s=t), rf"channel {name}: t_s: expected strictly increasing")
    assert msg.endswith(f"got {t[7]!r} s after {t[6]!r} s at index 7")


def test_an_integer_meta_field_refuses_a_float(tmp_path):
    rec = make_recording()
    bad = dataclasses.replace(rec, meta=dataclasses.replace(rec.meta, schema_version=1.5))
    _refused(tmp_path, bad, r"field schema_version: expected an integer, got 1\.5")

