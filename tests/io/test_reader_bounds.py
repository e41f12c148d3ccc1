"""Readers bound their numbers before any linear algebra (issue 20 item 7): each red-team case as a test.

BIDS (a 1e200 thigh-cluster marker made the Kabsch SVD hang; 1e30 coordinates; rad/s labelled deg/s; a
SamplingFrequency half or double the file's own), Awinda/Xsens (stuck or inverted quaternions, a cut last
number, accelerations of 1e30), .trc (a cut last number, a time column at 2e10 s), Xu (1e30, -200 deg,
radians). Every refusal is one line naming the file.
"""

from __future__ import annotations

import signal
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "fixtures"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sim"))
import dataset_writers as W
from xu_fixture import xu_table

from obstacle_phase.datasets.xu import load_xu_swings, write_xu_workbook
from obstacle_phase.errors import DataError
from obstacle_phase.io._bounds import number_format
from obstacle_phase.io.awinda import read_awinda_txt
from obstacle_phase.io.bids import BidsUnitWarning, read_bids_imu, read_bids_mocap
from obstacle_phase.io.recording import RecordingError
from obstacle_phase.io.trc import read_trc
from obstacle_phase.io.xsens import read_xsens

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


def _one_line(exc_info, path) -> str:
    msg = str(exc_info.value)
    assert "\n" not in msg and str(path) in msg, msg
    return msg


class _Deadline:
    """Fail (not hang) if the block runs longer than ``seconds``: the 1e200 marker hung for 13 min."""

    def __init__(self, seconds: int):
        self.seconds = seconds

    def __enter__(self):
        def boom(*_):
            raise TimeoutError(f"took longer than {self.seconds} s")

        self.old = signal.signal(signal.SIGALRM, boom)
        signal.alarm(self.seconds)

    def __exit__(self, *exc):
        signal.alarm(0)
        signal.signal(signal.SIGALRM, self.old)


def _set_cell(path: Path, column: str, row: int, text: str) -> None:
    """Replace one cell of a BIDS motion.tsv (``row`` 0-based among the data rows; the file has a header)."""
    lines = path.read_text().split("\n")
    head = lines[0].split("\t")
    cells = lines[row + 1].split("\t")
    cells[head.index(column)] = text
    lines[row + 1] = "\t".join(cells)
    path.write_text("\n".join(lines))


# ----------------------------------------------------------------------------------------------- BIDS
@pytest.mark.parametrize("value", ["1e200", "1e30", "-1e30", "inf"])
def test_a_huge_thigh_cluster_coordinate_is_one_line_and_quick(tmp_path, value):
    path, _, _, _ = W.write_bids_omc(tmp_path)
    _set_cell(path, "lTh2_POS_y", 300, value)
    with _Deadline(60), pytest.raises(RecordingError) as exc, warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        read_bids_mocap(path)
    msg = _one_line(exc, path)
    assert "lTh2_POS_y" in msg and ("line 302" in msg or "sample 301" in msg)


def test_the_bids_mocap_still_reads_without_damage(tmp_path):
    path, _, _, _ = W.write_bids_omc(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        got = read_bids_mocap(path)
    assert np.isfinite(got.mocap.markers.xyz_mm).all()


def _imu_with_gyro_unit(tmp_path, unit: str, scale: float):
    path, _, truth = W.write_bids_imu(tmp_path)
    ch = path.with_name(path.name.replace("_motion.tsv", "_channels.tsv"))
    lines = ch.read_text().split("\n")
    lines = [ln.replace("\trad/s\t", f"\t{unit}\t") for ln in lines]
    ch.write_text("\n".join(lines))
    if scale != 1.0:
        rows = path.read_text().split("\n")
        head = rows[0].split("\t")
        cols = [i for i, h in enumerate(head) if "_ANGVEL_" in h]
        for k in range(1, len(rows)):
            if rows[k]:
                cells = rows[k].split("\t")
                for i in cols:
                    cells[i] = repr(float(cells[i]) * scale)
                rows[k] = "\t".join(cells)
        path.write_text("\n".join(rows))
    return path, truth


def test_a_gyro_in_rad_s_labelled_deg_s_is_converted_with_a_warning(tmp_path):
    path, truth = _imu_with_gyro_unit(tmp_path, "deg/s", 1.0)  # rad/s values, labelled deg/s
    with pytest.warns(BidsUnitWarning, match=r"ANGVEL.*says 'deg/s' but sensor rightAnkle's rates are in rad/s"):
        got = read_bids_imu(path)
    np.testing.assert_allclose(got.imu.gyro_radps, truth["rightAnkle"][1], atol=1e-9)
    path2, truth2 = _imu_with_gyro_unit(tmp_path / "b", "deg/s", float(np.degrees(1.0)))  # honest deg/s
    with warnings.catch_warnings():
        warnings.simplefilter("error", BidsUnitWarning)  # no unit warning for the gyro
        warnings.filterwarnings("ignore", message=".*ACC.*", category=BidsUnitWarning)
        got2 = read_bids_imu(path2)
    np.testing.assert_allclose(got2.imu.gyro_radps, truth2["rightAnkle"][1], atol=1e-6)


def test_a_gyro_spike_beyond_any_body_segment_is_refused(tmp_path):
    path, _, _ = W.write_bids_imu(tmp_path)
    _set_cell(path, "rightAnkle_ANGVEL_y", 500, "1e30")
    with pytest.raises(RecordingError) as exc, warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        read_bids_imu(path)
    assert "rightAnkle_ANGVEL_y" in _one_line(exc, path)


@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_a_sampling_frequency_half_or_double_the_files_own_is_refused(tmp_path, factor):
    import json

    path, _, _, _ = W.write_bids_omc(tmp_path)
    js = path.with_name(path.name.replace("_motion.tsv", "_motion.json"))
    side = json.loads(js.read_text())
    n_rows = len(path.read_text().strip().split("\n")) - 1
    true_rate = side["SamplingFrequency"]
    side["SamplingFrequency"] = true_rate * factor
    js.write_text(json.dumps(side))
    with pytest.raises(RecordingError, match=r"column sampling_frequency") as exc:
        read_bids_mocap(path)
    _one_line(exc, path.parent)
    # without the per-channel column: the recording's duration says so
    ch = path.with_name(path.name.replace("_motion.tsv", "_channels.tsv"))
    ch.write_text("\n".join("\t".join(c for i, c in enumerate(ln.split("\t")) if i != 3)
                            for ln in ch.read_text().split("\n")))
    side["RecordingDuration"] = n_rows / true_rate
    js.write_text(json.dumps(side))
    with pytest.raises(RecordingError, match=rf"RecordingDuration .* \(the rate looks {factor:g}x off\)"):
        read_bids_mocap(path)


# --------------------------------------------------------------------------------------- Awinda / Xsens
def _awinda(tmp_path):
    data, _, _ = W.write_awinda_session(tmp_path)
    return next(data.glob("MT_*_00B4AB2B.txt"))  # a thigh sensor (the pelvis stays still in the fixture)


def _rewrite_rows(path: Path, fn) -> None:
    lines = path.read_text().split("\n")
    first = next(i for i, ln in enumerate(lines) if ln.startswith("PacketCounter")) + 1
    rows = [ln.split("\t") for ln in lines[first:] if ln]
    fn(rows)
    path.write_text("\n".join(lines[:first] + ["\t".join(r) for r in rows]) + "\n")


def test_the_awinda_fixture_reads(tmp_path):
    s = read_awinda_txt(_awinda(tmp_path))
    assert len(s.t_s) > 100


def test_a_stuck_awinda_quaternion_is_refused(tmp_path):
    path = _awinda(tmp_path)

    def stick(rows):
        for r in rows[400:440]:  # one second of walking with the orientation frozen
            r[4:8] = rows[399][4:8]

    _rewrite_rows(path, stick)
    with pytest.raises(RecordingError, match=r"the same quaternion for 10 samples .* while the accelerometer moves") \
            as exc:
        read_awinda_txt(path)
    _one_line(exc, path)


@pytest.mark.parametrize("span", ["part", "whole"])
def test_an_inverted_awinda_quaternion_is_refused(tmp_path, span):
    path = _awinda(tmp_path)

    def invert(rows):  # the conjugate: global -> sensor instead of sensor -> global
        for r in rows[300:600] if span == "part" else rows:
            r[5:8] = [f"{-float(v):.6f}" for v in r[5:8]]

    _rewrite_rows(path, invert)
    want = "turns .* since the sample before" if span == "part" else "deg from the accelerometer's gravity"
    with pytest.raises(RecordingError, match=want) as exc:
        read_awinda_txt(path)
    _one_line(exc, path)


def test_an_awinda_export_cut_mid_number_is_refused(tmp_path):
    path = _awinda(tmp_path)
    text = path.read_text().rstrip("\n")
    cut = text[: text.rindex("\t") + 4] + "\n"  # the last quaternion cut to its first characters
    path.write_text(cut)
    with pytest.raises(RecordingError, match=r"column Quat_q3: .* expected a number with 6 decimal\(s\) as in every "
                                             r"row before it \(the file looks cut mid-number") as exc:
        read_awinda_txt(path)
    _one_line(exc, path)


def test_an_awinda_acceleration_of_1e30_is_refused(tmp_path):
    path = _awinda(tmp_path)

    def spike(rows):
        rows[200][2] = "1e30"

    _rewrite_rows(path, spike)
    with pytest.raises(RecordingError, match=r"column Acc_Y: 1e\+30; expected an acceleration in m/s\^2 within "
                                             r"\+-200") as exc:
        read_awinda_txt(path)
    _one_line(exc, path)


def test_an_xsens_gyro_spike_is_refused(tmp_path):
    src = FIXTURES / "xsens_mtmanager_new.txt"
    lines = src.read_text().split("\n")
    head_i = next(i for i, ln in enumerate(lines) if not ln.startswith("//") and ln.strip())
    head = lines[head_i].split("\t")
    cells = lines[head_i + 5].split("\t")
    cells[head.index("Gyr_Z")] = "3e4"
    lines[head_i + 5] = "\t".join(cells)
    path = tmp_path / src.name
    path.write_text("\n".join(lines))
    with pytest.raises(RecordingError, match=r"column Gyr_Z: 30000; expected an angular rate in rad/s") as exc:
        read_xsens(path)
    _one_line(exc, path)


# ----------------------------------------------------------------------------------------------- .trc
def _trc(path: Path, n: int = 150, rate_hz: float = 60.0, t0_s: float = 0.0) -> Path:
    """A Cortex-style .trc of ``n`` frames (the fixture's markers walking forward at 1.3 m/s), %.2f values."""
    lines = (FIXTURES / "cortex_tab_zup.trc").read_text().split("\n")
    first = [float(v) for v in lines[6].split("\t")[2:] if v.strip()]
    head = lines[:5]
    head[2] = head[2].replace("        24", f"{n:10d}")
    rows = []
    for k in range(n):
        xyz = np.array(first).reshape(-1, 3)
        xyz[:, 0] += 1300.0 * k / rate_hz
        xyz[:, 2] += 10.0 * np.sin(2 * np.pi * k / rate_hz)
        rows.append(f"{k + 1}\t{t0_s + k / rate_hz:.3f}\t" + "\t".join(f"{v:.2f}" for v in xyz.ravel()) + "\t")
    path.write_text("\n".join(head + [""] + rows) + "\n")
    return path


def test_a_trc_cut_mid_number_is_refused(tmp_path):
    path = _trc(tmp_path / "walk.trc")
    d = read_trc(path)
    assert d.markers.t_s.shape == (150,)
    text = path.read_text().rstrip("\n")
    cells = text.split("\n")[-1].rstrip("\t").split("\t")
    assert number_format(cells[-1]) == (True, 2, False)
    cut = text.rstrip("\t")[:-4] + "\n"  # "79.31" -> "7"
    path.write_text(cut)
    with pytest.raises(RecordingError, match=r"line 156, column L.Ankle.Lat Z: .*expected a number with 2 "
                                             r"decimal\(s\)") as exc:
        read_trc(path)
    _one_line(exc, path)


@pytest.mark.parametrize("t0_s", [2e10, -3e12])
def test_a_trc_time_column_far_from_zero_is_one_line(tmp_path, t0_s):
    path = _trc(tmp_path / "late.trc", t0_s=t0_s)
    with pytest.raises(RecordingError, match=r"field Time: .* expected a time within \+-1e\+06 s") as exc:
        read_trc(path)
    _one_line(exc, path)


def test_a_trc_frame_number_of_1e30_is_one_line(tmp_path):
    path = _trc(tmp_path / "frames.trc")
    lines = path.read_text().split("\n")
    cells = lines[-2].split("\t")
    cells[0] = "1e30"
    lines[-2] = "\t".join(cells)
    path.write_text("\n".join(lines))
    with pytest.raises(RecordingError) as exc:
        read_trc(path)
    assert "Frame#" in _one_line(exc, path)


# ------------------------------------------------------------------------------------------------- Xu
def _xu(root: Path, edit) -> Path:
    table = xu_table(subjects=("AB01",), heights=(150,), trials_per_group=3)
    for (subject, limb), g in table.groupby(["subject", "limb"]):
        labels = [f"h{int(h)}" for h in g["height_mm"]]
        sheets = {sheet: list(zip(labels, [np.array(v, float) for v in g[col]])) for sheet, col in
                  (("hip_angle", "hip_deg"), ("knee_angle", "knee_deg"), ("ankle_angle", "ankle_deg"))}
        if limb == "right":
            edit(sheets)
        write_xu_workbook(root / "Datasets" / subject / f"{limb.capitalize()}.xlsx", sheets)
    return root


def test_the_xu_fixture_reads(tmp_path):
    assert len(load_xu_swings(_xu(tmp_path, lambda s: None))) == 8


@pytest.mark.parametrize("sheet, value, match", [
    ("knee_angle", 1e30, r"sheet 'knee_angle' column B, row 42: 1e\+30; expected a joint angle in \[-30, 170\] deg"),
    ("knee_angle", -200.0, r"sheet 'knee_angle' column B, row 42: -200; expected a joint angle in \[-30, 170\]"),
    ("hip_angle", float("inf"), r"sheet 'hip_angle' column B"),
])
def test_xu_values_outside_a_joints_range_are_refused(tmp_path, sheet, value, match):
    def edit(sheets):
        label, cyc = sheets[sheet][1]
        cyc = cyc.copy()
        cyc[40] = value
        sheets[sheet][1] = (label, cyc)

    root = _xu(tmp_path, edit)
    with pytest.raises(DataError, match=match) as exc:
        load_xu_swings(root)
    _one_line(exc, root / "Datasets" / "AB01" / "Right.xlsx")


def test_an_xu_sheet_in_radians_is_refused(tmp_path):
    def edit(sheets):
        sheets["knee_angle"] = [(label, np.radians(c)) for label, c in sheets["knee_angle"]]

    root = _xu(tmp_path, edit)
    with pytest.raises(DataError, match=r"sheet 'knee_angle' column A: the cycle spans .*; expected at least 20 deg "
                                        r"over a gait cycle \(radians\?\)"):
        load_xu_swings(root)


def test_an_awinda_export_in_g_is_refused(tmp_path):
    path = _awinda(tmp_path)

    def in_g(rows):
        for r in rows:
            r[1:4] = [f"{float(v) / 9.80665:.6f}" for v in r[1:4]]

    _rewrite_rows(path, in_g)
    with pytest.raises(RecordingError, match=r"columns Acc_X/Acc_Y/Acc_Z: median norm 1; expected about 9.81 .* "
                                             r"\(exported in g\?\)") as exc:
        read_awinda_txt(path)
    _one_line(exc, path)


def test_an_xsens_rate_that_puts_samples_past_1e6_s_is_one_line(tmp_path):
    src = FIXTURES / "xsens_mtmanager_old.csv"  # a counter and the header's rate, no SampleTimeFine
    path = tmp_path / src.name
    path.write_text(src.read_text().replace("// Sample rate: 120.0Hz", "// Sample rate: 1e-6Hz"))
    with pytest.raises(RecordingError, match=r"expected a time within \+-1e\+06 s of the first sample") as exc:
        read_xsens(path)
    _one_line(exc, path)


def test_a_mocap_time_beyond_1e6_s_is_one_line(tmp_path):
    from obstacle_phase.io.config import ImportConfig
    from obstacle_phase.io.markers import mocap_from_arrays

    d = read_trc(_trc(tmp_path / "walk.trc"))
    labels = list(d.markers.names)
    with pytest.raises(RecordingError, match=r"frame 0: time 2e\+10 s .*expected a time within") as exc:
        mocap_from_arrays(d.markers.t_s + 2e10, labels, d.markers.xyz_mm, 1.0, 60.0, ImportConfig(),
                          tmp_path / "walk.c3d")
    _one_line(exc, tmp_path / "walk.c3d")
