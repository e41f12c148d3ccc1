"""BIDS-motion recordings (io/bids.py): OMC and IMU files, unit checks, the export bug, virtual knee points,
mocap-only import, the Kiel recording through import -> angles -> segment, bad input."""

from __future__ import annotations

import warnings
from pathlib import Path

import dataset_writers as W
import numpy as np
import pytest

from obstacle_phase.cli import main
from obstacle_phase.config import AnglesConfig, PlotConfig, SegmentConfig
from obstacle_phase.io.bids import BidsUnitWarning, read_bids_imu, read_bids_mocap, read_bids_motion
from obstacle_phase.io.mcap_format import read_recording
from obstacle_phase.io.recording import ANKLE_FROM_MARKER, RecordingError, is_mocap_only
from obstacle_phase.kinematics import leg_angles_deg, trial_angles

REPO = Path(__file__).resolve().parents[2]
#: the fetched copy (``obstacle-phase datasets fetch``, as .ci/run does), else the mirror beside the clone
SHARED_KIEL = next((p for p in (REPO / "data" / "external" / "kiel2021-obstacle-bids",
                                REPO.parent / "shared" / "datasets" / "kiel2021-obstacle-bids") if p.is_dir()), None)
FWD, UP = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
OMC = "sub-pp003_task-obstacleHigh_tracksys-omc"


def _read_mocap_warnings(path, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        bm = read_bids_mocap(path, **kw)
    return bm, [w for w in caught if issubclass(w.category, BidsUnitWarning)]


@pytest.mark.parametrize("header_row", [True, False])
def test_omc_says_m_holds_mm_converted_with_one_warning(tmp_path, header_row):
    path, _, pts, _ = W.write_bids_omc(tmp_path, units="m", scale=1.0, header_row=header_row)
    bm, caught = _read_mocap_warnings(path)
    assert len(caught) == 1 and "says 'm' but the data are in 'mm'" in str(caught[0].message)
    assert str(path.with_name(f"{OMC}_channels.tsv")) in str(caught[0].message)
    assert bm.mocap.vertical_axis == "z" and bm.mocap.rate_hz == 199.86
    m = bm.mocap.markers
    np.testing.assert_allclose(m.marker("L_ILIAC"), pts["lAsis"], atol=1e-9)
    np.testing.assert_allclose(m.marker("R_MALLEOLUS"), pts["rAnk"], atol=1e-9)
    assert bm.landmarks["L_ILIAC"] == "marker lAsis" and bm.landmarks["R_MALLEOLUS"] == "marker rAnk"
    assert bm.obstacle_markers_height_mm == pytest.approx(205.0)


@pytest.mark.parametrize("units, scale", [("mm", 1.0), ("m", 0.001), ("cm", 0.1)])
def test_consistent_units_are_taken_as_declared_without_warning(tmp_path, units, scale):
    path, _, pts, _ = W.write_bids_omc(tmp_path, units=units, scale=scale)
    bm, caught = _read_mocap_warnings(path)
    assert caught == []
    np.testing.assert_allclose(bm.mocap.markers.marker("L_ILIAC"), pts["lAsis"], atol=1e-6)


def test_virtual_knee_gives_the_marker_angles(tmp_path):
    """No epicondyle marker: the functional knee centre of the clusters lies on the knee's flexion axis, so
    the sagittal thigh and knee angles equal those of the true lateral epicondyle (planar fixture: to 1e-6
    deg), and its sagittal position is the knee centre's (to 1e-6 mm)."""
    path, _, pts, _ = W.write_bids_omc(tmp_path)
    bm, _ = _read_mocap_warnings(path)
    m = bm.mocap.markers
    assert bm.landmarks["L_EPICONDYLE"].startswith("virtual: functional knee centre (SCoRE) of thigh cluster "
                                                   "lTh1/lTh2/lTh3/lTh4 and shank cluster lSk1/lSk2/lSk3/lSk4")
    for s in ("l", "r"):
        kn = m.marker(f"{s.upper()}_EPICONDYLE")
        np.testing.assert_allclose(kn[:, [0, 2]], pts[f"{s}KneeC"][:, [0, 2]], atol=1e-6)
        th, k = leg_angles_deg(m.marker(f"{s.upper()}_ILIAC"), kn, m.marker(f"{s.upper()}_MALLEOLUS"), FWD, UP)
        th0, k0 = leg_angles_deg(pts[f"{s}Asis"], pts[f"{s}Epi"], pts[f"{s}Ank"], FWD, UP)
        np.testing.assert_allclose(th, th0, atol=1e-6)
        np.testing.assert_allclose(k, k0, atol=1e-6)


def test_occluded_malleolus_is_filled_from_the_shank_cluster(tmp_path):
    path, _, pts, _ = W.write_bids_omc(tmp_path, occlude={"rAnk": slice(300, 380)})
    bm, _ = _read_mocap_warnings(path)
    assert "80 occluded frames filled rigidly from shank cluster rSk1/rSk2/rSk3/rSk4" in bm.landmarks["R_MALLEOLUS"]
    np.testing.assert_allclose(bm.mocap.markers.marker("R_MALLEOLUS"), pts["rAnk"], atol=1e-6)


def test_marker_names_from_the_import_config(tmp_path):
    """A lab whose pelvis markers are named otherwise adds the names (--import-config)."""
    from obstacle_phase.io.config import ImportConfig, _default_aliases

    path, _, pts, _ = W.write_bids_omc(tmp_path)
    for f in tmp_path.glob(f"{OMC}_*.tsv"):
        f.write_text(f.read_text().replace("lAsis", "pelvisFrontLeft"))
    with pytest.raises(RecordingError, match=r"marker L_ILIAC: missing \(expected one of .* among the tracked "
                                             r"points \[.*'pelvisFrontLeft'"):
        _read_mocap_warnings(path)
    aliases = {**_default_aliases(), "L_ILIAC": ["pelvisFrontLeft"]}
    bm, _ = _read_mocap_warnings(path, config=ImportConfig(marker_aliases=aliases))
    np.testing.assert_allclose(bm.mocap.markers.marker("L_ILIAC"), pts["lAsis"], atol=1e-9)


def _subjects(tmp_path):
    p = tmp_path / "subjects.csv"
    p.write_text("id,gender,height_cm,mass_kg,leg_length_mm,age_yr\npp003,n/a,180,75,880,30\n")
    return p


TRIAL = ["--subject", "pp003", "--trial", "obstacleHigh", "--obstacle-height-mm", "205",
         "--obstacle-length-mm", "20", "--obstacle-distance-mm", "190"]


def test_cli_import_mocap_only_and_the_angles_stage(tmp_path, capsys):
    path, _, pts, _ = W.write_bids_omc(tmp_path / "bids")
    out = tmp_path / "raw"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        assert main(["import", "--mocap", str(path), *TRIAL, "--subjects", str(_subjects(tmp_path)),
                     "--out-dir", str(out)]) == 0
    rec = read_recording(out / "pp003" / "obstacleHigh.mcap")
    assert is_mocap_only(rec.meta) and rec.meta.extra["ankle_height_source"] == ANKLE_FROM_MARKER
    assert len(rec.imu.t_s) == 0 and rec.meta.imu_rate_hz == rec.meta.mocap_rate_hz == 199.86
    assert rec.meta.extra["landmarks"]["L_EPICONDYLE"].startswith("virtual: functional knee centre")
    assert any("says 'm' but the data are in 'mm'" in n for n in rec.meta.extra["mocap_notes"])
    df = trial_angles(rec, AnglesConfig())
    z = pts["rAnk"][:, 2]
    np.testing.assert_allclose(df["ankle_height_mm"], z - np.percentile(z, 5), atol=1e-6)
    assert main(["info", str(out / "pp003" / "obstacleHigh.mcap")]) == 0
    info = capsys.readouterr().out
    assert "/imu/right_ankle          0  (mocap-only recording: no IMU)" in info and "IMU 199.86 Hz" not in info


def test_cli_import_config_adds_lab_names(tmp_path, capsys):
    """``--import-config`` names a pelvis marker and the clusters the defaults do not know."""
    path, _, pts, _ = W.write_bids_omc(tmp_path / "bids")
    for f in (tmp_path / "bids").glob(f"{OMC}_*.tsv"):
        f.write_text(f.read_text().replace("lAsis", "pelvisFL").replace("lTh", "thighL"))
    cfg = tmp_path / "map.yaml"
    cfg.write_text("marker_aliases:\n  L_ILIAC: [pelvisFL]\nknee_clusters:\n"
                   "  L: {thigh: [thighL1, thighL2, thighL3, thighL4], shank: [lSk1, lSk2, lSk3, lSk4]}\n"
                   "  R: {thigh: [rTh1, rTh2, rTh3, rTh4], shank: [rSk1, rSk2, rSk3, rSk4]}\n")
    args = ["import", "--mocap", str(path), *TRIAL, "--subjects", str(_subjects(tmp_path)), "--out-dir",
            str(tmp_path / "raw")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        assert main(args) == 1
        assert "marker L_ILIAC: missing" in capsys.readouterr().err
        assert main([*args, "--import-config", str(cfg)]) == 0
    rec = read_recording(tmp_path / "raw" / "pp003" / "obstacleHigh.mcap")
    assert rec.meta.extra["landmarks"]["L_ILIAC"] == "marker pelvisFL"
    assert "thighL1/thighL2/thighL3/thighL4" in rec.meta.extra["landmarks"]["L_EPICONDYLE"]
    np.testing.assert_allclose(rec.markers.marker("L_ILIAC"), pts["lAsis"], atol=1e-6)


def test_imu_file_acc_in_g_converted_and_a_valid_imu_input(tmp_path):
    path, _, truth = W.write_bids_imu(tmp_path, acc_units="m/s^2", in_g=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        x = read_bids_imu(path)
    msgs = [str(w.message) for w in caught if issubclass(w.category, BidsUnitWarning)]
    assert len(msgs) == 1 and "says 'm/s^2' but the data are in g" in msgs[0]
    acc, gyro = truth["rightAnkle"]
    np.testing.assert_allclose(x.imu.gyro_radps, gyro, atol=1e-9)
    assert x.orientation_source == "ahrs:madgwick" and x.source.endswith("#rightAnkle")
    # the acceleration is converted from g exactly: free acceleration + gravity is the rotated specific force,
    # whose norm is the written one's (to float rounding of the file)
    g = np.linalg.norm(x.imu.free_acc_mps2 + [0.0, 0.0, 9.81], axis=1)
    np.testing.assert_allclose(g, np.linalg.norm(acc, axis=1), rtol=1e-9)
    assert x.rate_hz == 200.0
    path2, _, _ = W.write_bids_imu(tmp_path / "ok", acc_units="m/s^2", in_g=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        read_bids_imu(path2)
    assert not [w for w in caught if issubclass(w.category, BidsUnitWarning)]


def test_cli_import_with_a_bids_imu(tmp_path):
    omc, _, _, _ = W.write_bids_omc(tmp_path / "bids", rate_hz=200.0)
    imu, _, _ = W.write_bids_imu(tmp_path / "bids")
    out = tmp_path / "raw"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        assert main(["import", "--mocap", str(omc), "--imu", str(imu), *TRIAL, "--subjects",
                     str(_subjects(tmp_path)), "--out-dir", str(out)]) == 0
    rec = read_recording(out / "pp003" / "obstacleHigh.mcap")
    assert not is_mocap_only(rec.meta) and len(rec.imu.t_s) == 1200 and rec.meta.imu_rate_hz == 200.0
    assert rec.meta.extra["ankle_height_source"] == "imu" and rec.meta.extra["imu_notes"]


def test_repeated_acc_export_bug_is_refused(tmp_path, capsys):
    path, _, _ = W.write_bids_imu(tmp_path, repeat_acc_bug=True)
    with pytest.raises(RecordingError) as exc:
        read_bids_imu(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}: channels rightAnkle_ANGVEL_x, rightAnkle_ANGVEL_y, rightAnkle_ANGVEL_z: "
                          "refused, they repeat rightAnkle's ACC channels (the repeated-ACC export bug: "
                          "ANGVEL/MAGN equal ACC in 2 of 2 sensors)")
    omc, _, _, _ = W.write_bids_omc(tmp_path / "bids")
    out = tmp_path / "raw"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        assert main(["import", "--mocap", str(omc), "--imu", str(path), *TRIAL, "--subjects",
                     str(_subjects(tmp_path)), "--out-dir", str(out)]) == 1
    assert "repeated-ACC export bug" in capsys.readouterr().err
    assert not list(out.rglob("*.mcap"))  # nothing partial written


def _edit(path: Path, name: str, edit):
    f = path.with_name(path.name.replace("_motion.tsv", name))
    f.write_text(edit(f.read_text()))


@pytest.mark.parametrize("edit, expected", [
    (lambda p: _edit(p, "_channels.tsv", lambda s: "\n".join(s.split("\n")[:-2]) + "\n"),
     "line 1 (header), column 84: expected the channel names of"),
    (lambda p: _edit(p, "_motion.tsv", lambda s: s.replace("lHeel_POS_y", "lHeel_POS_Y", 1)),
     "line 1 (header), column 5: expected the channel names of"),
    (lambda p: _edit(p, "_motion.tsv", lambda s: "\n".join(ln.rsplit("\t", 1)[0] for ln in s.split("\n")[1:])),
     "line 1: expected 84 columns (the channels of"),
    (lambda p: _edit(p, "_motion.tsv", lambda s: s.replace("\n", "\nabc\t", 2).replace("\nabc\t", "\n", 1)),
     "line 3: expected 84 columns"),
    (lambda p: _edit(p, "_channels.tsv", lambda s: s.replace("\tm\t", "\tfurlong\t")),
     "column units (POS): expected m, cm or mm, got 'furlong'"),
    (lambda p: _edit(p, "_motion.json", lambda s: s.replace('"SamplingFrequency"', '"Rate"')),
     "_motion.json: field SamplingFrequency: expected a rate > 0 Hz, got None"),
    (lambda p: p.with_name(f"{OMC}_channels.tsv").unlink(), "_channels.tsv: file: missing"),
])
def test_bad_bids_input_is_one_line(tmp_path, edit, expected):
    path, _, _, _ = W.write_bids_omc(tmp_path)
    edit(path)
    with pytest.raises(RecordingError) as exc:
        _read_mocap_warnings(path)
    msg = str(exc.value)
    assert expected in msg and "\n" not in msg, msg


def test_units_that_cannot_be_reconciled(tmp_path):
    """Positions 100 x too small for mm (cm/s-scale speeds, a hand's width of extent) fit none of m, cm, mm: an
    error naming the unit."""
    path, _, _, _ = W.write_bids_omc(tmp_path, units="mm", scale=0.01)
    with pytest.raises(RecordingError, match=r"_channels\.tsv: column units \(POS\): declared 'mm' gives a marker "
                                             r"speed of .* m/s; expected 0\.3-8\.0 m/s in one of m, cm, mm"):
        _read_mocap_warnings(path)
    imu, _, _ = W.write_bids_imu(tmp_path / "imu", acc_units="g", in_g=False)  # says g, holds m/s^2
    with pytest.warns(BidsUnitWarning, match="says 'g' but the data are in m/s\\^2"):
        assert read_bids_imu(imu).rate_hz == 200.0
    imu, _, _ = W.write_bids_imu(tmp_path / "imu2", acc_units="km/h", in_g=False)
    with pytest.raises(RecordingError, match=r"column units \(ACC\): expected m/s\^2 or g, got 'km/h'"):
        read_bids_imu(imu)


def test_non_numeric_cell_names_line_and_column(tmp_path):
    path, _, _, _ = W.write_bids_omc(tmp_path)
    lines = path.read_text().split("\n")
    cells = lines[5].split("\t")
    cells[3] = "oops"
    lines[5] = "\t".join(cells)
    path.write_text("\n".join(lines))
    with pytest.raises(RecordingError, match=r"line 6, column lHeel_POS_x: expected a number or n/a, got 'oops'"):
        read_bids_motion(path)


def test_kiel_layout_through_import_angles_segment_and_figure(tmp_path):
    """The Kiel functions of the workflow on a fixture in the upstream layout: the recording is mocap-only
    with measured leg length, obstacle height and approach distance; the segment is the left (trailing)
    crossing swing; the figure is written."""
    import pandas as pd

    from obstacle_phase.datasets.kiel import import_kiel, omc_files, segment_kiel
    from obstacle_phase.figures.kiel_swing import plot_kiel_swing
    from obstacle_phase.kinematics import compute_angles_dataset

    root = W.write_kiel_dataset(tmp_path / "kiel2021-obstacle-bids")
    out = tmp_path / "kiel"
    rec_path = import_kiel(omc_files(root)["motion"], out / "pp003" / "obstacleHigh.mcap", out / "manifest.csv")
    rec = read_recording(rec_path)
    # segments 430 + 420 mm; the virtual knee sits on the flexion axis between the lateral clusters, off the
    # knee centre sideways, and the iliac marker is 35 mm lateral of the hip: 3-D lengths are a little longer
    assert 850 <= rec.meta.leg_length_mm <= 1000 and rec.meta.obstacle_height_mm == pytest.approx(205.0)
    assert rec.meta.extra["trial_notes"]["obstacle_length_mm"].startswith("not in the dataset")
    compute_angles_dataset(out / "manifest.csv", AnglesConfig(), False, out / "angles.parquet", out / "trials.csv")
    seg = segment_kiel(out / "angles.parquet", out / "trials.csv", SegmentConfig(), 0, out / "segments.parquet")
    row = seg.iloc[0]
    assert row["split"] == "real" and row["trial_id"] == "pp003/obstacleHigh"
    # the written motion's left crossing: its largest knee flexion, onset at the thigh minimum before it
    t, _, truth = W.bids_walk(199.86)
    i_peak = int(np.argmax(truth["l"]["knee_deg"]))
    before = (t > t[i_peak] - 1.1) & (t <= t[i_peak])
    t_on = t[before][np.argmin(truth["l"]["thigh_deg"][before])]
    assert abs(row["onset_t_s"] - t_on) < 0.02 and t[i_peak] < row["end_t_s"] < t[i_peak] + 1.1
    a = pd.read_parquet(out / "angles.parquet")
    in_swing = a[(a.t_s >= row["onset_t_s"]) & (a.t_s <= row["end_t_s"])]
    assert in_swing["knee_deg"].max() > 90  # the crossing's knee flexion, not a level stride's (~63)
    png = out / "real_kiel_swing.png"
    caption = plot_kiel_swing(out / "angles.parquet", out / "segments.parquet", out / "trials.csv", PlotConfig(),
                              png)
    assert png.stat().st_size > 10_000 and caption.startswith("Fig. 3 reproduced on a real crossing")


@pytest.mark.skipif(SHARED_KIEL is None, reason="no ../shared/datasets/kiel2021-obstacle-bids")
def test_real_kiel_recording(tmp_path):
    """The real file: says m, holds mm (one warning); no knee marker (virtual, residual < 15 mm); its IMU file
    has the repeated-ACC bug (refused); the left (trailing) crossing swing has > 80 deg knee flexion."""
    from obstacle_phase.datasets.kiel import import_kiel, omc_files
    from obstacle_phase.io.importer import read_imu

    files = omc_files(SHARED_KIEL)
    bm, caught = _read_mocap_warnings(files["motion"])
    assert len(caught) == 1 and "says 'm' but the data are in 'mm'" in str(caught[0].message)
    for s in ("L", "R"):
        resid = float(bm.landmarks[f"{s}_EPICONDYLE"].rsplit("residual ", 1)[1].split(" mm")[0])
        assert resid < 15.0
    with pytest.raises(RecordingError, match="repeated-ACC export bug"):
        read_imu(str(files["motion"]).replace("omc_motion", "imu_motion"))
    out = tmp_path / "kiel"
    rec = read_recording(import_kiel(files["motion"], out / "pp003" / "obstacleHigh.mcap", out / "m.csv"))
    df = trial_angles(rec, AnglesConfig())
    late = df[df.t_s > 4.6]  # the left toe passes the obstacle at 4.9 s
    assert late["knee_deg"].max() > 80 and rec.meta.obstacle_height_mm == pytest.approx(205, abs=3)
