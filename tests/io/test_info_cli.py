"""`obstacle-phase info`: every channel of a file (a replay's /control/* too); no IMU rate without an IMU."""

from __future__ import annotations

import dataclasses
import re
from types import SimpleNamespace

import numpy as np
from io_builders import make_recording

from obstacle_phase.cli import main
from obstacle_phase.control.replay import SCHEMAS, write_replay
from obstacle_phase.io.mcap_format import write_recording
from obstacle_phase.io.recording import ANKLE_FROM_MARKER, no_imu


def _row(out: str, topic: str) -> list[str]:
    (line,) = [ln for ln in out.splitlines() if ln.split()[:1] == [topic]]
    return line.split()


def test_info_lists_the_control_channels_of_a_replay(tmp_path, capsys):
    rec = make_recording(duration_s=2.0, mocap_hz=100.0)
    src = write_recording(tmp_path / "A" / "t01.mcap", rec)
    t = rec.markers.t_s
    n = len(t)
    cmd = SimpleNamespace(state="stance", knee_set_point_deg=5.0, progress=0.0, valid=True, reason="", armed=True,
                          trigger="", crossing_index=-1, ankle_rise_mm=0.0, entered=False)
    inputs = {"t_s": t, "thigh_deg": np.zeros(n), "knee_deg": np.zeros(n), "ankle_height_mm": np.zeros(n)}
    out = write_replay(src, tmp_path / "replay.mcap", inputs, [cmd] * n, [(t[50], 0, [1.0, 2.0], [3.0, 4.0], 9.0)])
    assert main(["info", str(out)]) == 0
    text = capsys.readouterr().out
    listed = [ln.split()[0] for ln in text.splitlines()[2:] if ln.startswith("/")]
    assert listed == ["/mocap/markers", "/imu/right_ankle", "/trial", *SCHEMAS]
    inputs_row = _row(text, "/control/inputs")
    assert inputs_row[1] == str(n) and float(inputs_row[2]) == 100.0  # messages, rate_hz from the log times
    assert _row(text, "/control/command")[1] == str(n)
    assert _row(text, "/control/match")[1:] == ["0"]  # no crossing: an empty channel, no rate
    assert _row(text, "/control/prediction")[1:] == ["1"]  # one message: no rate either
    assert "nan" not in text


def test_info_on_a_mocap_only_recording_reports_no_imu_rate(tmp_path, capsys):
    rec = make_recording(duration_s=2.0, mocap_hz=199.86)
    meta = dataclasses.replace(rec.meta, imu_rate_hz=199.86, extra={"ankle_height_source": ANKLE_FROM_MARKER})
    path = tmp_path / "A" / "t01.mcap"
    write_recording(path, dataclasses.replace(rec, meta=meta, imu=no_imu()))
    assert main(["info", str(path)]) == 0
    text = capsys.readouterr().out
    assert _row(text, "/imu/right_ankle")[:2] == ["/imu/right_ankle", "0"]
    assert "(mocap-only recording: no IMU)" in text
    assert re.search(r"nominal rates: mocap 199\.86 Hz, no IMU \(ankle height from the marker R_MALLEOLUS\)", text)
    assert not re.search(r"IMU [0-9.]+ Hz", text) and "nan" not in text
