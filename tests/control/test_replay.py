"""`obstacle-phase replay`: the recording's channels + the controller's as MCAP, a figure, the Foxglove layout."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

jsonschema = pytest.importorskip("jsonschema")

from obstacle_phase.control import ControllerConfig
from obstacle_phase.control.replay import SCHEMAS

REPO = Path(__file__).resolve().parents[2]


def _messages(path):
    from mcap.reader import make_reader

    out = {}
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages():
            out.setdefault(channel.topic, []).append((schema, message))
    return out


def test_replay_writes_every_channel_and_the_controllers_decisions(synthetic_recording, mean_model, tmp_path):
    rec, trial = synthetic_recording
    out, png = tmp_path / "replay.mcap", tmp_path / "replay.png"
    res = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "replay", str(rec), "--out", str(out),
                          "--model", str(mean_model), "--figure", str(png)], capture_output=True, text=True,
                         check=False)
    assert res.returncode == 0, res.stderr
    assert "1 crossing(s) entered" in res.stdout
    src, rep = _messages(rec), _messages(out)
    for topic, msgs in src.items():  # the recording's own channels, unchanged
        assert [m.data for _, m in rep[topic]] == [m.data for _, m in msgs]
        assert [m.log_time for _, m in rep[topic]] == [m.log_time for _, m in msgs]
    frames = len(rep["/control/inputs"])
    assert frames == len(rep["/control/command"]) > 0.9 * len(src["/mocap/markers"])
    assert len(rep["/control/prediction"]) == 1
    for topic in SCHEMAS:
        for schema, m in rep[topic]:
            jsonschema.validate(json.loads(m.data), json.loads(schema.data))
    cmds = [json.loads(m.data) for _, m in rep["/control/command"]]
    states = [c["state"] for c in cmds]
    assert "crossing" in states and "level_swing" in states and "fault" not in states
    # the crossing is where the recording's trailing crossing swing is (generator's events, mocap clock)
    t_cross = [c["t_s"] for c in cmds if c["state"] == "crossing"]
    # entered once the thigh has risen swing_confirm_rise_deg above its minimum (the truth's time of that,
    # + 2 mocap frames: the replay's thigh comes from noisy markers)
    t_min = trial.events["trail_thigh_min_t_s"]
    tt, th = trial.truth["t_s"].to_numpy(), trial.truth["thigh_deg"].to_numpy()
    t_rise = tt[(tt >= t_min) & (th >= np.interp(t_min, tt, th) + ControllerConfig().swing_confirm_rise_deg)][0]
    assert t_min <= t_cross[0] <= t_rise + 2.0 / trial.recording.meta.mocap_rate_hz
    assert len(rep["/control/match"]) == len(t_cross)
    # control messages are stamped with their frame's mocap time, like the markers
    assert all(m.log_time == round(json.loads(m.data)["t_s"] * 1e9) for _, m in rep["/control/command"])
    assert png.exists() and png.stat().st_size > 10_000
    # written through a temporary file (0600 from mkstemp), then given the mode the umask says, like the figure
    assert out.stat().st_mode & 0o777 == png.stat().st_mode & 0o777 == 0o666 & ~_umask()


def _umask() -> int:
    m = os.umask(0)
    os.umask(m)
    return m


def test_foxglove_layout_names_only_channels_and_fields_the_replay_writes():
    layout = json.loads((REPO / "docs" / "foxglove_layout.json").read_text())
    panels = layout["configById"]
    assert any(k.startswith("Plot!") for k in panels) and any(k.startswith("StateTransitions!") for k in panels)
    refs = [p["value"] for cfg in panels.values() for p in cfg.get("paths", [])]
    refs += [cfg["topicPath"] for cfg in panels.values() if "topicPath" in cfg]
    for ref in refs:
        topic, _, field = ref.partition(".")
        if topic in SCHEMAS:
            assert field == "" or field in SCHEMAS[topic]["properties"], ref
        else:
            assert topic in ("/mocap/markers", "/imu/right_ankle", "/trial"), ref

    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])

    assert sorted(leaves(layout["layout"])) == sorted(panels)


def test_replay_refuses_to_overwrite_its_recording_and_names_a_missing_model(synthetic_recording, mean_model,
                                                                             tmp_path):
    rec, _ = synthetic_recording
    same = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "replay", str(rec), "--out", str(rec),
                           "--model", str(mean_model), "--figure", "none"], capture_output=True, text=True,
                          check=False)
    assert same.returncode == 1 and "--out" in same.stderr and "is the input RECORDING" in same.stderr
    missing = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "replay", str(rec), "--out",
                              str(tmp_path / "r.mcap"), "--model", str(tmp_path / "model.onnx")],
                             capture_output=True, text=True, check=False)
    assert missing.returncode == 1 and "export-onnx" in missing.stderr
    assert not (tmp_path / "r.mcap").exists()


def test_replay_with_an_onnx_model_never_imports_torch(synthetic_recording, mean_model, tmp_path):
    rec, _ = synthetic_recording
    out = tmp_path / "replay.mcap"
    code = f"""
import sys, importlib.abc
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] == "torch":
            raise ImportError("torch is blocked in this test")
sys.meta_path.insert(0, Block())
from obstacle_phase.cli import main
rc = main(["replay", {str(rec)!r}, "--out", {str(out)!r}, "--model", {str(mean_model)!r}, "--figure", "none"])
assert rc == 0 and "torch" not in sys.modules
"""
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr[-2000:]
    assert out.exists()


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "obstacle_phase.cli", *map(str, args)], capture_output=True,
                          text=True, check=False, timeout=300, cwd=cwd)


def test_replay_to_an_output_under_a_file_is_a_one_line_error_before_anything_is_read(synthetic_recording, mean_model,
                                                                                      tmp_path):
    """`replay --out afile/o.mcap`, afile a file, used to end in a FileExistsError traceback."""
    rec, _ = synthetic_recording
    (tmp_path / "afile").write_text("x")
    for opt in ("--out", "--figure"):
        other = {"--out": tmp_path / "o.mcap", "--figure": tmp_path / "f.png"}
        other[opt] = tmp_path / "afile" / "sub" / "x"
        res = _cli("replay", rec, "--out", other["--out"], "--figure", other["--figure"], "--model", mean_model,
                   cwd=tmp_path)
        lines = res.stderr.strip().splitlines()
        assert res.returncode == 1 and len(lines) == 1, res.stderr[-2000:]
        assert lines[0].startswith(f"error: replay {opt} ") and "afile is a file; expected a folder" in lines[0]
    assert (tmp_path / "afile").read_text() == "x" and sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_a_leg_length_of_0_on_the_command_line_is_refused_not_replaced_by_the_recordings(synthetic_recording,
                                                                                        mean_model, tmp_path):
    """`--leg-length-mm 0` used to be taken as "not given": the recording's leg length was used and the replay
    exited 0."""
    rec, _ = synthetic_recording
    res = _cli("replay", rec, "--out", tmp_path / "o.mcap", "--figure", "none", "--model", mean_model,
               "--leg-length-mm", "0", cwd=tmp_path)
    assert res.returncode == 1 and res.stderr.strip() == ("error: control.leg_length_mm: expected a finite number > 0 "
                                                         "and <= 3000, got 0.0"), res.stderr[-2000:]
    assert not (tmp_path / "o.mcap").exists()
