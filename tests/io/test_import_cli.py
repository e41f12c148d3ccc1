"""`obstacle-phase import` / `info` end to end, and the raw-recordings index of rule index_raw."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
from io_builders import FIXTURES, make_recording, write_walk_c3d

from obstacle_phase.cli import SUBCOMMANDS, main
from obstacle_phase.io.mcap_format import read_recording, write_recording
from obstacle_phase.io.raw_index import MANIFEST_COLUMNS, write_raw_manifest
from obstacle_phase.io.recording import RecordingError

TRIAL = ["--subject", "A", "--trial", "t03", "--obstacle-height-mm", "200", "--obstacle-length-mm", "150",
         "--obstacle-distance-mm", "120", "--imu-clock-offset-s", "0.05"]


@pytest.mark.parametrize("mocap, imu, frames, rate_hz, samples, imu_hz, axis", [
    ("cortex_tab_zup.trc", "xsens_mtmanager_old.csv", 24, 60.0, 48, 120.0, "z"),
    ("opensim_comma_m_yup.trc", "xsens_mtmanager_new.txt", 20, 100.0, 30, 100.0, "y"),
    ("opensim_comma_m_yup.trc", "xsens_wxyz_samplefine.txt", 20, 100.0, 20, 100.0, "y"),
])
def test_import_writes_a_recording_that_reads_back(raw, capsys, mocap, imu, frames, rate_hz, samples, imu_hz,
                                                   axis):
    rc = main(["import", "--mocap", str(FIXTURES / mocap), "--imu", str(FIXTURES / imu), *TRIAL,
               "--out-dir", str(raw)])
    assert rc == 0
    out = raw / "A" / "t03.mcap"
    assert capsys.readouterr().out.strip() == str(out)
    rec = read_recording(out)
    assert rec.markers.xyz_mm.shape == (frames, 6, 3) and len(rec.imu.t_s) == samples
    assert rec.meta.mocap_rate_hz == rate_hz and rec.meta.imu_rate_hz == imu_hz
    np.testing.assert_allclose(np.diff(rec.markers.t_s), 1 / rate_hz, atol=1e-9)
    np.testing.assert_allclose(np.diff(rec.imu.t_s), 1 / imu_hz, atol=1e-9)
    m = rec.meta
    assert (m.subject, m.trial, m.leg_length_mm, m.vertical_axis) == ("A", "t03", 890.0, axis)
    assert (m.obstacle_height_mm, m.obstacle_length_mm, m.obstacle_distance_mm) == (200.0, 150.0, 120.0)
    assert m.imu_clock_offset_s == 0.05 and m.source == f"{mocap}+{imu}"

    assert main(["info", str(out)]) == 0
    info = capsys.readouterr().out
    assert f"/mocap/markers {frames:>12} {rate_hz:>9.3f}" in info
    assert f"/imu/right_ankle {samples:>10} {imu_hz:>9.3f}" in info


def test_import_of_a_c3d(raw, tmp_path):
    f, rate = 40, 120.0
    write_walk_c3d(tmp_path / "t.c3d", f, rate)
    assert main(["import", "--mocap", str(tmp_path / "t.c3d"), "--imu", str(FIXTURES / "xsens_mtmanager_new.txt"),
                 *TRIAL, "--out-dir", str(raw)]) == 0
    rec = read_recording(raw / "A" / "t03.mcap")
    assert rec.markers.xyz_mm.shape == (f, 6, 3) and rec.meta.mocap_rate_hz == rate
    assert rec.meta.vertical_axis == "z"


@pytest.mark.parametrize("change, expected", [
    (["--subject", "C"], "subjects.csv: subject 'C': unknown (expected one of A, B)"),
    (["--obstacle-height-mm", "-5"], "field obstacle_height_mm: expected a length > 0 mm, got -5.0"),
    (["--trial", "../escape"], "field trial: expected a name of letters"),
])
def test_bad_import_is_one_line_exit_1_and_writes_nothing(raw, capsys, change, expected):
    args = list(TRIAL)
    for flag, value in zip(change[::2], change[1::2]):
        args[args.index(flag) + 1] = value
    rc = main(["import", "--mocap", str(FIXTURES / "cortex_tab_zup.trc"),
               "--imu", str(FIXTURES / "xsens_mtmanager_old.csv"), *args, "--out-dir", str(raw)])
    err = capsys.readouterr().err
    assert rc == 1 and err.startswith("error: ") and expected in err and err.count("\n") == 1
    assert sorted(p.name for p in raw.rglob("*")) == ["subjects.csv"]


def test_import_without_subjects_file_names_it(tmp_path, capsys):
    rc = main(["import", "--mocap", str(FIXTURES / "cortex_tab_zup.trc"),
               "--imu", str(FIXTURES / "xsens_mtmanager_old.csv"), *TRIAL, "--out-dir", str(tmp_path)])
    assert rc == 1
    assert capsys.readouterr().err.startswith(f"error: {tmp_path / 'subjects.csv'}: file: missing")


def test_existing_recording_is_kept_without_force(raw, capsys):
    args = ["import", "--mocap", str(FIXTURES / "cortex_tab_zup.trc"),
            "--imu", str(FIXTURES / "xsens_mtmanager_old.csv"), *TRIAL, "--out-dir", str(raw)]
    assert main(args) == 0
    assert main(args) == 1
    assert "file: exists" in capsys.readouterr().err
    assert main([*args, "--force"]) == 0


def test_info_on_a_truncated_file(tmp_path, capsys):
    p = write_recording(tmp_path / "t.mcap", make_recording(duration_s=1.0))
    p.write_bytes(p.read_bytes()[:-200])
    assert main(["info", str(p)]) == 1
    assert capsys.readouterr().err.startswith(f"error: {p}: file: ")


def test_cli_runs_as_a_subprocess_with_exit_codes(raw):
    ok = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "import", "--mocap",
                         str(FIXTURES / "opensim_comma_m_yup.trc"), "--imu", str(FIXTURES / "xsens_mtmanager_new.txt"),
                         *TRIAL, "--out-dir", str(raw)], check=False, capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert read_recording(raw / "A" / "t03.mcap").markers.xyz_mm.shape[0] == 20
    bad = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "info", str(raw / "A" / "nope.mcap")],
                         check=False, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and bad.stderr.startswith("error: ") and bad.stderr.count("\n") == 1


def test_cli_module_does_not_import_heavy_packages():
    code = ("import sys, obstacle_phase.cli; heavy = [m for m in ('torch', 'snakemake', 'pandas', 'mcap', "
            "'ezc3d', 'ahrs', 'hydra') if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == ""
    assert {"import", "info"} <= set(SUBCOMMANDS)


# ----------------------------------------------------------------------------------------------- raw index
def _add(raw, subject, trial, **meta):
    rec = make_recording(duration_s=0.5)
    rec.meta.subject, rec.meta.trial = subject, trial
    for k, v in meta.items():
        setattr(rec.meta, k, v)
    return write_recording(raw / subject / f"{trial}.mcap", rec)


def test_raw_manifest_lists_every_valid_recording(raw, tmp_path):
    _add(raw, "A", "t02", obstacle_height_mm=250.0)
    _add(raw, "A", "t01")
    _add(raw, "B", "t01", leg_length_mm=850.0)
    manifest, subjects = tmp_path / "out" / "manifest.csv", tmp_path / "out" / "subjects.csv"
    rows = write_raw_manifest(raw, manifest, subjects)
    with open(manifest) as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames) == MANIFEST_COLUMNS
        got = list(reader)
    assert [r["trial_id"] for r in got] == ["A/t01", "A/t02", "B/t01"] == [r["trial_id"] for r in rows]
    assert got[1]["obstacle_height_mm"] == "250.0" and got[0]["truth_path"] == ""
    assert got[0]["path"].endswith("A/t01.mcap")
    assert subjects.read_text().splitlines()[0] == "id,gender,height_cm,mass_kg,leg_length_mm,age_yr"


@pytest.mark.parametrize("setup, expected", [
    (lambda raw: _add(raw, "C", "t01"), "C/t01.mcap: channel /trial: field subject: 'C' unknown in"),
    (lambda raw: _add(raw, "A", "t01", leg_length_mm=700.0), "field leg_length_mm: expected 890 mm"),
    (lambda raw: (raw / "subjects.csv").unlink() or _add(raw, "A", "t01"), "subjects.csv: file: missing"),
    (lambda raw: None, "recordings: none found"),
    (lambda raw: (raw / "A").mkdir() or (raw / "A" / "t09.mcap").write_bytes(b"\x89MCAP0\r\n junk"),
     "t09.mcap: file: unreadable MCAP"),
])
def test_raw_manifest_refuses_bad_input_and_writes_nothing(raw, tmp_path, setup, expected):
    setup(raw)
    out = tmp_path / "out"
    with pytest.raises(RecordingError) as exc:
        write_raw_manifest(raw, out / "manifest.csv", out / "subjects.csv")
    assert expected in str(exc.value) and "\n" not in str(exc.value)
    assert not out.exists() or list(out.iterdir()) == []
