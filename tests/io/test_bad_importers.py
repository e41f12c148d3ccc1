"""Issue 12: damaged or inconsistent real exports are refused with one line, never imported as wrong data.

Each case asserts the class of outcome: a ``RecordingError`` of one line naming the file, the field and what
was expected; through ``obstacle-phase import``, exit status 1 and nothing written. RuntimeWarnings are errors
here: a refusal must not be preceded by NumPy warnings on the terminal.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from io_builders import FIXTURES

from obstacle_phase.cli import main
from obstacle_phase.io.recording import RecordingError
from obstacle_phase.io.trc import read_trc
from obstacle_phase.io.xsens import read_xsens

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

TRIAL = ["--subject", "A", "--trial", "t03", "--obstacle-height-mm", "200", "--obstacle-length-mm", "150",
         "--obstacle-distance-mm", "120"]


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def _refused(fn, path, expected):
    with pytest.raises(RecordingError) as exc:
        fn(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}") and expected in msg, msg
    assert "\n" not in msg
    return msg


def _import_refused(raw, capsys, mocap, imu, expected):
    rc = main(["import", "--mocap", str(mocap), "--imu", str(imu), *TRIAL, "--out-dir", str(raw)])
    err = capsys.readouterr().err
    assert rc == 1 and err.startswith("error: ") and err.count("\n") == 1, err
    assert expected in err, err
    assert sorted(p.name for p in raw.rglob("*")) == ["subjects.csv"]  # nothing written
    return err


# ------------------------------------------------------------------------------- 1: files cut mid-row
def _cut_in_last_row(text: str, where: str) -> str:
    body = text.rstrip("\n")
    last = body.rfind("\n") + 1
    if where == "mid-number":  # inside the last cell's number
        end = len(body.rstrip("\t,"))
        return body[: end - 3]
    return body[: last + (len(body) - last) // 2]  # mid-row


@pytest.mark.parametrize("name", ["cortex_tab_zup.trc", "opensim_comma_m_yup.trc"])
@pytest.mark.parametrize("where", ["mid-number", "mid-row"])
def test_case1_trc_cut_in_its_last_row_is_refused(tmp_path, name, where):
    text = (FIXTURES / name).read_text()
    p = _write(tmp_path, name, _cut_in_last_row(text, where))
    n_lines = text.count("\n")
    _refused(read_trc, p, f"line {n_lines}: expected the last data row to end with a line break")


@pytest.mark.parametrize("name", ["xsens_mtmanager_new.txt", "xsens_mtmanager_old.csv", "xsens_wxyz_samplefine.txt"])
@pytest.mark.parametrize("where", ["mid-number", "mid-row"])
def test_case1_xsens_cut_in_its_last_row_is_refused(tmp_path, name, where):
    text = (FIXTURES / name).read_text()
    p = _write(tmp_path, name, _cut_in_last_row(text, where))
    _refused(read_xsens, p, f"line {text.count(chr(10))}: expected the last row to end with a line break")


def test_case1_xsens_cut_at_a_row_boundary_is_the_intact_prefix(tmp_path):
    text = (FIXTURES / "xsens_mtmanager_new.txt").read_text()
    lines = text.split("\n")
    p = _write(tmp_path, "x.txt", "\n".join(lines[:-6]) + "\n")  # 5 whole rows fewer
    full, cut = read_xsens(FIXTURES / "xsens_mtmanager_new.txt"), read_xsens(p)
    assert len(cut.imu.t_s) == 25
    np.testing.assert_array_equal(cut.imu.t_s, full.imu.t_s[:25])
    np.testing.assert_array_equal(cut.imu.quat_wxyz, full.imu.quat_wxyz[:25])


# --------------------------------------------------------------------- 2: swapped packets, not a wrap
def _swap_rows(text: str, i: int) -> str:
    lines = text.split("\n")
    lines[i], lines[i + 1] = lines[i + 1], lines[i]
    return "\n".join(lines)


@pytest.mark.parametrize("name, row, column", [
    ("xsens_mtmanager_old.csv", 10, "Counter"),
    ("xsens_mtmanager_new.txt", 20, "SampleTimeFine"),  # checked first: it also orders the packets
    ("xsens_wxyz_samplefine.txt", 8, "SampleTimeFine"),
])
def test_case2_swapped_packets_are_refused_not_read_as_a_counter_wrap(tmp_path, name, row, column):
    p = _write(tmp_path, name, _swap_rows((FIXTURES / name).read_text(), row))
    _refused(read_xsens, p, f"line {row + 2}, column {column}: expected increasing")
    msg = _refused(read_xsens, p, "a jump backwards")
    assert "packets out of order" in msg


# --------------------------------------------------- 3: wrong units, mismatched durations, too little data
def test_case3_units_m_over_millimetre_data_is_refused_at_import(raw, tmp_path, capsys):
    text = (FIXTURES / "cortex_tab_zup.trc").read_text().replace("\tmm\t", "\tm\t", 1)
    p = _write(tmp_path, "cortex_tab_zup.trc", text)
    err = _import_refused(raw, capsys, p, FIXTURES / "xsens_mtmanager_old.csv",
                          f"{p}: field Units: the iliac-to-malleolus distance (median 8.8")
    # the fixture's pelvis-to-ankle distance is ~881 mm, the subject's leg 890 mm: off by ~1000x
    assert "x subject A's leg length 890 mm" in err and "expected 0.5-2 x" in err
    assert re.search(r" is 99\d x subject", err), err


def _old_export(n: int, rate_hz: float = 120.0, acc=(0.0, 3.355, 9.218)) -> str:
    lines = [f"// Sample rate: {rate_hz:.1f}Hz", "Counter,Acc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z,"]
    for i in range(n):
        lines.append(f"{1000 + i},{acc[0]:.5f},{acc[1]:.5f},{acc[2]:.5f},0.001,-0.002,0.0005,")
    return "\n".join(lines) + "\n"


def test_case3_durations_that_differ_tenfold_are_refused_naming_both(raw, tmp_path, capsys):
    imu = _write(tmp_path, "long.csv", _old_export(480))  # 3.99 s against the mocap's 0.383 s
    err = _import_refused(raw, capsys, FIXTURES / "cortex_tab_zup.trc", imu,
                          "duration: mocap 0.383 s and IMU 3.992 s; expected the two exports of one trial")
    assert str(imu) in err


def test_case3_one_sample_imu_file_is_refused(tmp_path):
    p = _write(tmp_path, "one.csv", _old_export(1))
    _refused(read_xsens, p, "data: expected at least 2 samples")


@pytest.mark.parametrize("labels, expected", [
    (["L.Ankle.Lat"], "marker L_MALLEOLUS ('L.Ankle.Lat'): missing in every frame"),
    (["R.ASIS", "L.Ankle.Lat"], "markers R_ILIAC ('R.ASIS'), L_MALLEOLUS ('L.Ankle.Lat'): missing in every frame"),
])
def test_case3_required_marker_nan_in_every_frame_is_refused(tmp_path, labels, expected):
    lines = (FIXTURES / "cortex_tab_zup.trc").read_text().split("\n")
    names = lines[3].split("\t")
    for lab in labels:
        c = names.index(lab)
        for r in range(6, 30):
            cells = lines[r].split("\t")
            if len(cells) > c:
                cells[c: c + 3] = ["NaN"] * min(3, len(cells) - c)
            lines[r] = "\t".join(cells)
    p = _write(tmp_path, "x.trc", "\n".join(lines))
    _refused(read_trc, p, expected)


# ---------------------------------------------------------------- 4: header rate against SampleTimeFine
def test_case4_header_rate_disagreeing_with_sample_time_fine_is_refused(tmp_path):
    text = (FIXTURES / "xsens_mtmanager_new.txt").read_text().replace("Update Rate: 100.0Hz", "Update Rate: 60.0Hz")
    p = _write(tmp_path, "x.txt", text)
    _refused(read_xsens, p, "header Update Rate / Sample rate: 60 Hz disagrees with SampleTimeFine (100 Hz")


@pytest.mark.parametrize("rate", ["0.0", "1e12", "-5"])
def test_case4_header_rate_out_of_range_is_refused(tmp_path, rate):
    text = (FIXTURES / "xsens_mtmanager_old.csv").read_text().replace("120.0Hz", f"{rate}Hz")
    p = _write(tmp_path, "x.csv", text)
    _refused(read_xsens, p, "line 2, field Sample rate: expected a rate in (0, 10000] Hz")


# ------------------------------------------------------------------- 10: headers with runs of tabs
def _double_tabbed(lines: list[str], key_line: bool) -> list[str]:
    lines = list(lines)
    lines[2] = lines[2].replace("\t", "\t\t", 4)  # like rajagopal_walk.trc: '60.0<TAB><TAB>60.0 ...'
    if key_line:
        lines[1] = lines[1].replace("\t", "\t\t")
    return lines


@pytest.mark.parametrize("key_line", [False, True])
def test_case10_header_values_separated_by_two_tabs_parse(tmp_path, key_line):
    lines = (FIXTURES / "cortex_tab_zup.trc").read_text().split("\n")
    p = _write(tmp_path, "rajagopal_walk.trc", "\n".join(_double_tabbed(lines, key_line)))
    a, b = read_trc(FIXTURES / "cortex_tab_zup.trc"), read_trc(p)
    assert b.rate_hz == a.rate_hz == 60.0
    np.testing.assert_array_equal(b.markers.xyz_mm, a.markers.xyz_mm)
    np.testing.assert_array_equal(b.markers.t_s, a.markers.t_s)


def test_case10_a_header_really_lacking_num_markers_keeps_the_message(tmp_path):
    lines = (FIXTURES / "cortex_tab_zup.trc").read_text().split("\n")
    lines[1] = lines[1].replace("\tNumMarkers", "")
    cells = lines[2].split("\t")
    lines[2] = "\t".join(cells[:3] + cells[4:])
    p = _write(tmp_path, "x.trc", "\n".join(_double_tabbed(lines, False)))
    _refused(read_trc, p, "line 3, field NumMarkers: missing")


# --------------------------------------------------------- 11 (importers): zero acceleration, AHRS path
def test_case11_all_zero_acceleration_without_orientation_is_one_line(tmp_path):
    p = _write(tmp_path, "zero.csv", _old_export(48, acc=(0.0, 0.0, 0.0)))
    _refused(read_xsens, p, "columns Acc_X/Acc_Y/Acc_Z: expected gravity (~9.81 m/s^2) in the first 0.2 s")


# ---------------------------------------------------------------- smaller: every missing marker named
def test_every_missing_marker_is_named_with_the_import_config_hint(tmp_path, raw, capsys):
    lines = (FIXTURES / "cortex_tab_zup.trc").read_text().split("\n")
    lines[3] = lines[3].replace("L.Ankle.Lat", "L.Foot").replace("R.ASIS", "R.Hip")
    p = _write(tmp_path, "x.trc", "\n".join(lines))
    err = _import_refused(raw, capsys, p, FIXTURES / "xsens_mtmanager_old.csv",
                          f"{p}: markers R_ILIAC, L_MALLEOLUS: missing (expected R_ILIAC: one of [")
    assert "; L_MALLEOLUS: one of [" in err and "passed with --import-config" in err


def test_a_coordinate_far_outside_any_lab_is_refused_not_used_for_the_vertical_axis(tmp_path):
    # '78.19' with its '.' damaged to 'e' is 7.8e20 mm: alone it used to flip the detected axis from z to -y
    text = (FIXTURES / "cortex_tab_zup.trc").read_text()
    p = _write(tmp_path, "x.trc", text.replace("\t615.00\t78.19\t80.33\t", "\t615.00\t78e19\t80.33\t", 1))
    _refused(read_trc, p, "marker L_MALLEOLUS ('L.Ankle.Lat'), frame 5: expected coordinates within +-100000 "
                          "(file units) of the lab origin, or missing; got 7.8e+20 on y")
