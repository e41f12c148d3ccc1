"""Issue 12: recordings the writer never writes are refused on reading; output paths that cannot be written are
one line; earlier outputs survive a refused run.

Cases 6 (reader), 11 (output paths, subjects.csv, ``imu_rate_hz=1e12``) and the smaller ones (file mode,
``info DIR``).
"""

from __future__ import annotations

import os
import shutil
import stat

import pytest
from io_builders import FIXTURES, make_recording
from test_mcap_format import _bodies, _write_raw

from obstacle_phase.cli import main
from obstacle_phase.io import mcap_format as mf
from obstacle_phase.io.recording import RecordingError
from obstacle_phase.io.subjects import read_subjects

TRIAL = ["--subject", "A", "--trial", "t03", "--obstacle-height-mm", "200", "--obstacle-length-mm", "150",
         "--obstacle-distance-mm", "120"]
IMPORT = ["import", "--mocap", str(FIXTURES / "cortex_tab_zup.trc"), "--imu", str(FIXTURES / "xsens_mtmanager_old.csv"),
          *TRIAL]


def _one_line(exc) -> str:
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


# ------------------------------------------------------------------- 6: what the writer never writes
@pytest.fixture
def bodies():
    """The messages write_recording writes for a 0.5 s recording, to edit and write raw."""
    return _bodies(make_recording(duration_s=0.5))


def _set_trial(b, **fields):
    b[mf.TRIAL_TOPIC][0][1].update(fields)
    return b


def _literal_in_imu(b, literal):
    b[mf.IMU_TOPIC][3][1]["gyro_radps"]["y"] = literal
    return b


def _literal_in_markers(b, literal):
    b[mf.MARKERS_TOPIC][2][1]["markers"][1]["z_mm"] = literal
    return b


_BODY = "message body: expected numbers or null, got the non-JSON literal"


@pytest.mark.parametrize("edit, expected", [
    (lambda b: _literal_in_imu(b, float("nan")), f"channel /imu/right_ankle: {_BODY} NaN"),
    (lambda b: _literal_in_imu(b, float("inf")), f"channel /imu/right_ankle: {_BODY} Infinity"),
    (lambda b: _literal_in_markers(b, float("-inf")), f"channel /mocap/markers: {_BODY} -Infinity"),
    (lambda b: _literal_in_markers(b, float("nan")), f"channel /mocap/markers: {_BODY} NaN"),
    (lambda b: _set_trial(b, imu_rate_hz=0), "field imu_rate_hz: expected a rate in (0, 10000] Hz, got 0"),
    (lambda b: _set_trial(b, mocap_rate_hz=-5), "field mocap_rate_hz: expected a rate in (0, 10000] Hz, got -5"),
    (lambda b: _set_trial(b, imu_rate_hz=1e12), "field imu_rate_hz: expected a rate in (0, 10000] Hz, got 1e+12"),
    (lambda b: _set_trial(b, leg_length_mm=-890), "field leg_length_mm: expected a length > 0 mm, got -890"),
    (lambda b: _set_trial(b, obstacle_height_mm=-1), "field obstacle_height_mm: expected a length >= 0 mm"),
    (lambda b: _set_trial(b, subject="../../etc"),
     "field subject: expected a name of letters, digits, '_', '-', '.' (not a path), got '../../etc'"),
    (lambda b: _set_trial(b, trial="a/b"), "field trial: expected a name of letters"),
])
def test_case6_reader_refuses_what_the_writer_never_writes(tmp_path, bodies, edit, expected):
    path = tmp_path / "t.mcap"
    _write_raw(path, edit(bodies))
    with pytest.raises(RecordingError) as exc:
        mf.read_recording(path)
    msg = _one_line(exc)
    assert msg.startswith(f"{path}: ") and expected in msg, msg


@pytest.mark.parametrize("field, value", [("imu_rate_hz", 1e12), ("mocap_rate_hz", 0.0), ("leg_length_mm", -890.0),
                                          ("subject", "../../etc")])
def test_case6_writer_refuses_the_same_and_writes_nothing(tmp_path, field, value):
    rec = make_recording(duration_s=0.5)
    setattr(rec.meta, field, value)
    with pytest.raises(RecordingError, match=f"field {field}: expected"):
        mf.write_recording(tmp_path / "t.mcap", rec)
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------------------- 11: output paths
def test_case11_output_mcap_path_that_is_a_folder(tmp_path):
    (tmp_path / "t.mcap").mkdir()
    (tmp_path / "t.mcap" / "keep.txt").write_text("earlier")
    with pytest.raises(RecordingError) as exc:
        mf.write_recording(tmp_path / "t.mcap", make_recording(duration_s=0.5))
    assert _one_line(exc) == f"{tmp_path / 't.mcap'}: file: is a folder (expected the path of a .mcap file to write)"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["keep.txt", "t.mcap"]


def test_case11_out_dir_that_is_a_file(tmp_path, capsys):
    shutil.copy(FIXTURES / "subjects.csv", tmp_path / "subjects.csv")
    (tmp_path / "out").write_text("earlier output")
    rc = main([*IMPORT, "--subjects", str(tmp_path / "subjects.csv"), "--out-dir", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1, err
    # refused before anything is read (obstacle_phase.outputs.check_outputs): names the option and the path
    assert err.startswith(f"error: import --out-dir {tmp_path / 'out'}: is a file; expected a folder"), err
    assert (tmp_path / "out").read_text() == "earlier output"


def test_case11_out_dir_without_write_permission(tmp_path, capsys, monkeypatch):
    raw = tmp_path / "raw"
    raw.mkdir()
    shutil.copy(FIXTURES / "subjects.csv", raw / "subjects.csv")
    if os.geteuid() == 0:  # root writes anywhere: make the temporary file's creation fail as it would
        import tempfile

        def denied(*a, **k):
            raise PermissionError(13, "Permission denied")

        monkeypatch.setattr(tempfile, "mkstemp", denied)
        (raw / "A").mkdir()
    else:
        (raw / "A").mkdir(mode=0o555)
    rc = main([*IMPORT, "--out-dir", str(raw)])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1, err
    assert f"{raw / 'A' / 't03.mcap'}: folder {raw / 'A'}: cannot be written (Permission denied)" in err
    assert sorted(p.name for p in raw.rglob("*")) == ["A", "subjects.csv"]


def test_case11_earlier_recordings_survive_a_refused_import(tmp_path, capsys):
    raw = tmp_path / "raw"
    raw.mkdir()
    shutil.copy(FIXTURES / "subjects.csv", raw / "subjects.csv")
    assert main([*IMPORT, "--out-dir", str(raw)]) == 0
    before = (raw / "A" / "t03.mcap").read_bytes()
    bad = tmp_path / "cut.csv"
    bad.write_text((FIXTURES / "xsens_mtmanager_old.csv").read_text()[:-9])
    args = [a if a != str(FIXTURES / "xsens_mtmanager_old.csv") else str(bad) for a in IMPORT]
    assert main([*args, "--out-dir", str(raw), "--force"]) == 1
    assert "expected the last row to end with a line break" in capsys.readouterr().err
    assert (raw / "A" / "t03.mcap").read_bytes() == before
    assert sorted(p.name for p in raw.rglob("*")) == ["A", "subjects.csv", "t03.mcap"]


@pytest.mark.parametrize("body, expected", [
    ("id,gender,height_cm,mass_kg,leg_length_mm,age_yr\nA,Männlich,175,72,890,21\n".encode("latin-1"),
     "line 2: not UTF-8 text (byte 0xe4); expected a UTF-8 CSV"),
])
def test_case11_latin1_subjects_csv_is_one_line(tmp_path, body, expected):
    p = tmp_path / "subjects.csv"
    p.write_bytes(body)
    with pytest.raises(RecordingError) as exc:
        read_subjects(p)
    assert _one_line(exc) == f"{p}: {expected} (in Excel: save as 'CSV UTF-8')"


def test_case11_unreadable_subjects_csv_is_one_line(tmp_path, monkeypatch):
    p = tmp_path / "subjects.csv"
    shutil.copy(FIXTURES / "subjects.csv", p)
    from pathlib import Path

    real = Path.read_bytes

    def denied(self):
        if self == p:
            raise PermissionError(13, "Permission denied")
        return real(self)

    monkeypatch.setattr(Path, "read_bytes", denied)
    with pytest.raises(RecordingError) as exc:
        read_subjects(p)
    assert _one_line(exc) == f"{p}: file: unreadable (Permission denied); expected a readable subjects table"


# --------------------------------------------------------------------------------------------- smaller
def test_recordings_are_written_with_the_umask_not_0600(tmp_path):
    old = os.umask(0o022)
    try:
        p = mf.write_recording(tmp_path / "t.mcap", make_recording(duration_s=0.5))
    finally:
        os.umask(old)
    assert stat.S_IMODE(p.stat().st_mode) == 0o644


def test_info_on_a_folder_says_so(tmp_path, capsys):
    assert main(["info", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"error: {tmp_path}: file: is a folder (expected an MCAP recording file") and \
        err.count("\n") == 1



# ------------------------------------------------------------------------ 8: skip_bad_trials in index_raw
def test_case8_skip_bad_trials_skips_a_corrupt_mcap_in_index_raw_and_angles_lists_it(tmp_path):
    import dataclasses

    import pandas as pd

    from obstacle_phase.config import Config
    from obstacle_phase.io.raw_index import write_raw_manifest
    from obstacle_phase.kinematics import compute_angles_dataset
    from obstacle_phase.synth import write_synthetic_dataset

    cfg = Config()
    raw = tmp_path / "raw"
    subject = cfg.data.subjects[0]
    write_synthetic_dataset(raw, dataclasses.replace(cfg.synth, trials_per_subject=1), [subject], seed=0)
    bad = raw / str(subject.id) / "t99.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n junk")
    out = tmp_path / "index"
    with pytest.raises(RecordingError, match="t99.mcap: file: unreadable MCAP"):  # the default still stops
        write_raw_manifest(raw, out / "manifest.csv", out / "subjects.csv")
    assert not out.exists() or list(out.iterdir()) == []

    rows = write_raw_manifest(raw, out / "manifest.csv", out / "subjects.csv", skip_bad_trials=True)
    status = {r["trial_id"]: r["status"] for r in rows}
    assert len(status) == 2 and sum(s == "ok" for s in status.values()) == 1
    reason = status[f"{subject.id}/t99"]
    assert reason.startswith(f"skipped: {bad}: file: unreadable MCAP") and "\n" not in reason
    listed = pd.read_csv(out / "manifest.csv")
    assert list(listed["status"]) == [status[t] for t in listed["trial_id"]]

    _, trials = compute_angles_dataset(out / "manifest.csv", cfg.angles, skip_bad_trials=True,
                                       angles_out=tmp_path / "a.parquet", trials_out=tmp_path / "t.csv")
    got = dict(zip(trials["trial_id"], trials["status"]))
    assert got[f"{subject.id}/t99"] == reason and list(got.values()).count("ok") == 1
    # the same manifest without skip_bad_trials stops at that trial, naming it
    with pytest.raises(RecordingError, match=f"trial {subject.id}/t99: skipped: "):
        compute_angles_dataset(out / "manifest.csv", cfg.angles, skip_bad_trials=False,
                               angles_out=tmp_path / "b.parquet", trials_out=tmp_path / "u.csv")
    assert not (tmp_path / "b.parquet").exists()


def test_case8_index_with_every_recording_bad_is_refused(tmp_path):
    from obstacle_phase.io.raw_index import write_raw_manifest

    raw = tmp_path / "raw"
    (raw / "A").mkdir(parents=True)
    shutil.copy(FIXTURES / "subjects.csv", raw / "subjects.csv")
    (raw / "A" / "t01.mcap").write_bytes(b"junk")
    with pytest.raises(RecordingError, match=r"recordings: none usable \(1 skipped, e.g. .*t01.mcap: file: "):
        write_raw_manifest(raw, tmp_path / "o" / "manifest.csv", tmp_path / "o" / "subjects.csv",
                           skip_bad_trials=True)
    assert not (tmp_path / "o").exists()
