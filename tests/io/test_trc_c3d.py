"""Mocap importers: .trc fixtures with every quirk of FORMATS.md, and a .c3d written by ezc3d."""

from __future__ import annotations

import numpy as np
import pytest
from io_builders import FIXTURES, fixture_maker

from obstacle_phase.io.c3d import read_c3d
from obstacle_phase.io.config import ImportConfig, load_import_config
from obstacle_phase.io.markers import detect_vertical_axis
from obstacle_phase.io.recording import MARKERS, RecordingError
from obstacle_phase.io.trc import read_trc

M = {m: i for i, m in enumerate(MARKERS)}


def test_cortex_tab_file_reads_with_every_quirk():
    d = read_trc(FIXTURES / "cortex_tab_zup.trc")
    xyz = d.markers.xyz_mm
    assert xyz.shape == (24, len(MARKERS), 3) and d.rate_hz == 60.0
    assert d.vertical_axis == "z"
    # times from Frame# (numbered from 1) and DataRate, not the rounded Time column (0.017, 0.033 ...)
    np.testing.assert_allclose(d.markers.t_s, np.arange(24) / 60.0, rtol=0, atol=1e-12)
    # R.Knee.Lat (lateral epicondyle) wins over R.Knee (a knee-centre marker 40 mm medial)
    assert xyz[0, M["R_EPICONDYLE"]].tolist() == [540.0, -95.0, 500.0]
    # empty cells -> NaN (frames 5-7 of L.Knee.Lat), and only there
    assert np.isnan(xyz[5:8, M["L_EPICONDYLE"]]).all()
    assert not np.isnan(xyz[[4, 8], M["L_EPICONDYLE"]]).any()
    # the short row (frame 10) lacks its last marker, L.Ankle.Lat
    assert np.isnan(xyz[10, M["L_MALLEOLUS"]]).all() and not np.isnan(xyz[10, M["R_MALLEOLUS"]]).any()
    assert np.isnan(xyz).sum() == 4 * 3  # nothing else went missing (trailing tabs ignored)


def test_opensim_comma_metres_y_up_frames_from_zero():
    d = read_trc(FIXTURES / "opensim_comma_m_yup.trc")
    assert d.markers.xyz_mm.shape == (20, 6, 3) and d.rate_hz == 100.0
    assert d.vertical_axis == "y"
    np.testing.assert_allclose(d.markers.t_s, np.arange(20) / 100.0, atol=1e-12)
    # metres -> mm: RASI at frame 0 is (0.53, 0.96, 0.125) m
    np.testing.assert_allclose(d.markers.xyz_mm[0, M["R_ILIAC"]], [530.0, 960.0, 125.0], atol=1e-9)
    assert np.isnan(d.markers.xyz_mm[3:5, M["R_MALLEOLUS"]]).all()  # "NaN" cells
    assert np.isnan(d.markers.xyz_mm).sum() == 6


def _edit(tmp_path, name, fn):
    lines = (FIXTURES / name).read_text().split("\n")
    lines = fn(lines)
    p = tmp_path / name
    p.write_text("\n".join(lines))
    return p


def test_time_column_that_disagrees_with_frame_numbers_is_rejected(tmp_path):
    def shift(lines):
        cells = lines[12].split("\t")
        cells[1] = "0.200"  # frame 7 at 60 Hz is 0.100 s
        lines[12] = "\t".join(cells)
        return lines

    p = _edit(tmp_path, "cortex_tab_zup.trc", shift)
    with pytest.raises(RecordingError) as exc:
        read_trc(p)
    assert str(exc.value).startswith(f"{p}: line 13, field Time: expected 0.100000 s from Frame# 7")


def test_truncated_trc_names_numframes(tmp_path):
    p = _edit(tmp_path, "cortex_tab_zup.trc", lambda lines: lines[:20])
    with pytest.raises(RecordingError, match=r"field NumFrames: expected 24 data rows .*got 14 \(truncated"):
        read_trc(p)


def test_unknown_units_and_unmapped_marker(tmp_path):
    def units(lines):
        lines[2] = lines[2].replace("\tmm\t", "\tinch\t")
        return lines

    with pytest.raises(RecordingError, match=r"field Units: expected a length unit mm, cm or m, got 'inch'"):
        read_trc(_edit(tmp_path, "cortex_tab_zup.trc", units))

    def rename(lines):
        lines[3] = lines[3].replace("L.Ankle.Lat", "L.Foot.Out")
        return lines

    p = _edit(tmp_path, "cortex_tab_zup.trc", rename)
    with pytest.raises(RecordingError) as exc:
        read_trc(p)
    assert str(exc.value).startswith(f"{p}: marker L_MALLEOLUS: missing (expected one of")


def test_marker_map_from_yaml_overrides_one_marker(tmp_path):
    def rename(lines):
        lines[3] = lines[3].replace("L.Ankle.Lat", "L.Foot.Out")
        return lines

    p = _edit(tmp_path, "cortex_tab_zup.trc", rename)
    yml = tmp_path / "lab.yaml"
    yml.write_text("marker_aliases:\n  L_MALLEOLUS: [L.Foot.Out]\n")
    cfg = load_import_config(yml)
    assert cfg.marker_aliases["L_MALLEOLUS"] == ["L.Foot.Out"]
    assert cfg.marker_aliases["R_MALLEOLUS"] == ImportConfig().marker_aliases["R_MALLEOLUS"]
    d = read_trc(p, cfg)
    assert not np.isnan(d.markers.xyz_mm[0, M["L_MALLEOLUS"]]).any()
    bad = tmp_path / "bad.yaml"
    bad.write_text("ahrs_gain: 5\n")
    with pytest.raises(RecordingError, match=r"bad\.yaml: import\.ahrs_gain: expected a finite number > 0 and < 1"):
        load_import_config(bad)


@pytest.mark.parametrize("up, sign", [(0, 1), (1, 1), (2, 1), (1, -1)])
def test_vertical_axis_is_detected_whatever_the_lab_frame(up, sign):
    rng = np.random.default_rng(up)
    f = 200
    t = np.arange(f) / 100.0
    base = {"R_ILIAC": (125, 950), "L_ILIAC": (-125, 950), "R_EPICONDYLE": (95, 500),
            "L_EPICONDYLE": (-95, 500), "R_MALLEOLUS": (85, 80), "L_MALLEOLUS": (-85, 80)}
    xyz = np.empty((f, 6, 3))
    others = [a for a in range(3) if a != up]
    for m, (lat, h) in base.items():
        xyz[:, M[m], up] = sign * (h + 20 * np.sin(2 * np.pi * 1.8 * t) + rng.normal(0, 1, f))
        xyz[:, M[m], others[0]] = -3000 + 1200 * t  # progression (lab origin far away)
        xyz[:, M[m], others[1]] = 400 + lat  # lateral, origin off-centre
    assert detect_vertical_axis(xyz, FIXTURES) == ("" if sign > 0 else "-") + "xyz"[up]


def _write_c3d(path, labels, pts_m, rate, residual_mask):
    import ezc3d

    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = ["m"]
    f = pts_m.shape[0]
    pts = np.ones((4, len(labels), f))
    pts[:3] = np.transpose(pts_m, (2, 1, 0))
    c["data"]["points"] = pts
    res = np.zeros((1, len(labels), f))
    res[0][residual_mask.T] = -1.0
    c["data"]["meta_points"] = {"residuals": res, "camera_masks": np.zeros((7, len(labels), f), dtype=bool)}
    c.write(str(path))


def test_c3d_written_by_ezc3d_reads_with_rate_units_and_occlusion(tmp_path):
    walk = fixture_maker().walk
    f, rate = 50, 150.0
    t = np.arange(f) / rate
    labels = ["Sub01:RASI", "Sub01:LASI", "Sub01:RKNE", "Sub01:LKNE", "Sub01:RANK", "Sub01:LANK", "Sub01:T10"]
    pts = ["R_ILIAC", "L_ILIAC", "R_EPICONDYLE", "L_EPICONDYLE", "R_MALLEOLUS", "L_MALLEOLUS", "C7"]
    # x forward, y left, z up, metres
    xyz = np.stack([walk(p, t) * [1, -1, 1] / 1000.0 for p in pts], axis=1)
    occluded = np.zeros((f, len(labels)), dtype=bool)
    occluded[20:23, 2] = True  # RKNE hidden for 3 frames
    path = tmp_path / "trial.c3d"
    _write_c3d(path, labels, xyz, rate, occluded)
    d = read_c3d(path)
    assert d.markers.xyz_mm.shape == (f, 6, 3) and d.rate_hz == rate and d.vertical_axis == "z"
    np.testing.assert_allclose(d.markers.t_s, t, atol=1e-12)
    assert np.isnan(d.markers.xyz_mm[20:23, M["R_EPICONDYLE"]]).all()
    assert np.isnan(d.markers.xyz_mm).sum() == 9
    # c3d stores float32: 1 mm in metres keeps ~1e-4 mm resolution
    np.testing.assert_allclose(d.markers.xyz_mm[0, M["R_ILIAC"]], xyz[0, 0] * 1000, atol=1e-3)


def test_corrupt_c3d_is_one_line_error(tmp_path):
    p = tmp_path / "bad.c3d"
    p.write_bytes(b"\x02P" + b"\x00" * 100)
    with pytest.raises(RecordingError) as exc:
        read_c3d(p)
    assert str(exc.value).startswith(f"{p}: ") and "\n" not in str(exc.value)


def test_vertical_axis_that_cannot_be_told_is_an_error(tmp_path):
    rng = np.random.default_rng(1)
    xyz = rng.normal(0.0, 300.0, (100, 6, 3))  # markers scattered: no pelvis above the ankles anywhere
    with pytest.raises(RecordingError, match=r"vertical axis: expected one axis with the pelvis clearly above"):
        detect_vertical_axis(xyz, tmp_path / "x.trc")
