"""No output may be an input: every command that writes files refuses an output path that resolves to one of
its inputs (or to another output), or a folder where a file is expected, in one line, before writing anything."""

import os
import shutil

import pytest

from obstacle_phase.cli import main
from obstacle_phase.config_base import ConfigError
from obstacle_phase.outputs import check_outputs


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err.strip().splitlines()
    return code, err


@pytest.fixture
def rec(tmp_path, synthetic_mcap):
    p = tmp_path / "in" / "trial_001.mcap"
    p.parent.mkdir()
    shutil.copy(synthetic_mcap, p)
    return p


@pytest.fixture(scope="module")
def synthetic_mcap(tmp_path_factory):
    from obstacle_phase.config import SubjectConfig
    from obstacle_phase.io.mcap_format import write_recording
    from obstacle_phase.rng import stage_rng
    from obstacle_phase.synth.config import SynthConfig
    from obstacle_phase.synth.generator import generate_trial

    trial = generate_trial(SubjectConfig(id="T"), "trial_001", SynthConfig(), stage_rng(0, "test_outputs", "rec"))
    path = tmp_path_factory.mktemp("rec") / "trial_001.mcap"
    write_recording(path, trial.recording)
    return path


def _unchanged(path, before: bytes):
    assert path.read_bytes() == before


def test_replay_refuses_a_figure_or_out_that_is_its_recording_or_model(capsys, rec, tmp_path):
    """`replay REC --out r.mcap --figure REC` replaced the recording with a PNG and exited 0."""
    before = rec.read_bytes()
    model = tmp_path / "model.onnx"
    model.write_bytes(b"not read")
    for argv in (["--out", tmp_path / "r.mcap", "--figure", rec], ["--out", rec, "--figure", "none"],
                 ["--out", tmp_path / "in" / ".." / "in" / rec.name], ["--out", tmp_path / "r.mcap", "--figure", model]):
        code, err = run(capsys, "replay", rec, "--model", model, *argv)
        assert code == 1 and len(err) == 1 and "is the input" in err[0], err
    _unchanged(rec, before)
    assert not (tmp_path / "r.mcap").exists()


def test_replay_refuses_a_symlink_to_its_recording_a_folder_and_two_outputs_on_one_path(capsys, rec, tmp_path):
    link = tmp_path / "link.png"
    os.symlink(rec, link)
    hard = tmp_path / "hard.png"
    os.link(rec, hard)
    before = rec.read_bytes()
    cases = [(["--out", tmp_path / "r.mcap", "--figure", link], "is the input RECORDING"),
             (["--out", tmp_path / "r.mcap", "--figure", hard], "is the input RECORDING"),
             (["--out", tmp_path, "--figure", "none"], "is a folder; expected a file path"),
             (["--out", tmp_path / "r.mcap", "--figure", tmp_path / "r.mcap"], "both are")]
    for argv, says in cases:
        code, err = run(capsys, "replay", rec, "--model", tmp_path / "missing.onnx", *argv)
        assert code == 1 and len(err) == 1 and says in err[0], err
    _unchanged(rec, before)


def test_osl_replay_refuses_a_log_that_is_its_recording_or_a_folder(capsys, rec, tmp_path):
    """`osl-replay REC --offline --log REC` replaced the recording with the CSV and exited 0."""
    before = rec.read_bytes()
    for log, says in ((rec, "is the input RECORDING"), (tmp_path, "is a folder")):
        code, err = run(capsys, "osl-replay", rec, "--offline", "--log", log, "--model", tmp_path / "m.onnx")
        assert code == 1 and len(err) == 1 and err[0].startswith("error: osl-replay --log") and says in err[0], err
    _unchanged(rec, before)


def test_import_refuses_an_output_that_is_one_of_its_inputs_or_an_out_dir_that_is_a_file(capsys, tmp_path):
    out_dir = tmp_path / "raw"
    (out_dir / "S").mkdir(parents=True)
    mocap = out_dir / "S" / "t.mcap"  # a marker export named like the recording the import would write
    mocap.write_text("not a trc")
    common = ["--subject", "S", "--obstacle-height-mm", 100, "--obstacle-length-mm", 100, "--obstacle-distance-mm",
              300]
    code, err = run(capsys, "import", "--mocap", mocap, "--trial", "t", "--out-dir", out_dir, "--force", *common)
    assert code == 1 and len(err) == 1 and "is the input --mocap" in err[0], err
    assert mocap.read_text() == "not a trc"
    a_file = tmp_path / "file"
    a_file.write_text("x")
    code, err = run(capsys, "import", "--mocap", tmp_path / "m.trc", "--trial", "t", "--out-dir", a_file, *common)
    assert code == 1 and len(err) == 1 and "--out-dir" in err[0] and "is a file; expected a folder" in err[0], err


def test_export_onnx_refuses_an_out_that_is_the_model(capsys, tmp_path):
    model = tmp_path / "model.pt"
    model.write_bytes(b"weights")
    link = tmp_path / "model.onnx"
    os.symlink(model, link)
    code, err = run(capsys, "export-onnx", model, "--out", link)
    assert code == 1 and len(err) == 1 and "is the input MODEL.pt" in err[0], err
    assert model.read_bytes() == b"weights"


def test_the_check_itself():
    check_outputs("x", [("--a", "/nonexistent/a"), ("--b", None)], [("IN", "/nonexistent/b")])
    with pytest.raises(ConfigError, match=r"^x --a /tmp/\.\./tmp/q: is the input IN \(/tmp/q\)"):
        check_outputs("x", [("--a", "/tmp/../tmp/q")], [("IN", "/tmp/q")])
