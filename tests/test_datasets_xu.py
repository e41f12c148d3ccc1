"""The Xu 2025 loader on small workbooks in the published layout, written here (never the real files)."""

import os
from pathlib import Path

import numpy as np
import pytest

from obstacle_phase.datasets.xu import (
    CYCLE_POINTS,
    load_xu_swings,
    write_xu_workbook,
)
from obstacle_phase.errors import DataError

X = np.linspace(0.0, 1.0, CYCLE_POINTS)


def cycle(start_frac=0.5, knee_peak_share=0.5, height_gain=1.0):
    """One plausible 101-point cycle: hip minimum at ``start_frac``, knee minimum at the end."""
    hip = 20 * np.cos(2 * np.pi * (X - start_frac + 0.5)) * height_gain + 10
    knee = np.full(CYCLE_POINTS, 10.0)
    s = round(start_frac * (CYCLE_POINTS - 1))
    swing = np.linspace(0, 1, CYCLE_POINTS - s)
    peak = knee_peak_share
    knee[s:] = 5 + 90 * height_gain * np.exp(-(((swing - peak) / 0.2) ** 2))
    knee[-1] = 1.0
    ankle = 5 * np.sin(2 * np.pi * X)
    return hip, knee, ankle


def write_subject(root, subject, labels, shares=None, limbs=("Left", "Right"), mutate=None):
    shares = shares or [0.5] * len(labels)
    for limb in limbs:
        trials = {"hip_angle": [], "knee_angle": [], "ankle_angle": [], "force": []}
        for label, share in zip(labels, shares):
            hip, knee, ankle = cycle(knee_peak_share=share)
            trials["hip_angle"].append((label, hip))
            trials["knee_angle"].append((label, knee))
            trials["ankle_angle"].append((label, ankle))
            trials["force"].append((label, np.zeros(CYCLE_POINTS)))
        if mutate:
            mutate(limb, trials)
        write_xu_workbook(Path(root) / "Datasets" / subject / f"{limb}.xlsx", trials)


def test_one_row_per_subject_limb_trial_with_heights_and_101_point_curves(tmp_path):
    write_subject(tmp_path, "AB01", ["h0", "h150", "h300"])
    write_subject(tmp_path, "AB02", ["h75", "h225"])
    table = load_xu_swings(tmp_path)
    assert len(table) == 2 * 3 + 2 * 2
    assert list(table.query("subject == 'AB01' and limb == 'left'").height_mm) == [0, 150, 300]
    assert list(table.query("subject == 'AB02' and limb == 'right'").trial) == [0, 1]
    for col in ("hip_deg", "knee_deg", "ankle_deg"):
        assert all(a.shape == (CYCLE_POINTS,) and a.dtype == np.float64 for a in table[col])
    hip, knee, _ = cycle()
    np.testing.assert_allclose(table.hip_deg.iloc[0], hip)
    np.testing.assert_allclose(table.knee_deg.iloc[0], knee)


def test_subjects_argument_reads_only_those(tmp_path):
    write_subject(tmp_path, "AB01", ["h150"])
    write_subject(tmp_path, "AB02", ["h150"])
    assert set(load_xu_swings(tmp_path, subjects=["AB02"]).subject) == {"AB02"}


def test_swing_starts_at_hip_minimum_and_ends_at_final_knee_minimum(tmp_path):
    write_subject(tmp_path, "AB01", ["h150"])
    row = load_xu_swings(tmp_path).iloc[0]
    assert row.swing_start_idx == int(np.argmin(row.hip_deg[30:80])) + 30 == 50
    assert row.swing_end_idx == 100


def test_roles_unknown_when_knee_peak_timing_is_unimodal(tmp_path):
    write_subject(tmp_path, "AB01", ["h150"] * 4, shares=[0.48, 0.5, 0.52, 0.5])
    assert set(load_xu_swings(tmp_path).role) == {"unknown"}


def test_roles_split_when_knee_peak_timing_separates_earlier_is_trailing(tmp_path):
    shares = [0.35, 0.37, 0.36, 0.6, 0.62, 0.61]
    write_subject(tmp_path, "AB01", ["h225"] * 6, shares=shares)
    table = load_xu_swings(tmp_path)
    left = table[table.limb == "left"]
    assert list(left.role) == ["trailing"] * 3 + ["leading"] * 3


@pytest.mark.parametrize(
    "mutate, expected",
    [
        (lambda limb, t: t.pop("knee_angle"), "sheet 'knee_angle' missing"),
        (lambda limb, t: t["hip_angle"].__setitem__(1, ("h100", t["hip_angle"][1][1])),
         "sheet 'hip_angle' column B: height label 'h100' unknown; expected one of h0"),
        (lambda limb, t: t["ankle_angle"].__setitem__(0, ("h150", t["ankle_angle"][0][1][:100])),
         "sheet 'ankle_angle' column A: cycle of 100 numeric points; expected 101"),
        (lambda limb, t: t["knee_angle"].pop(), "sheet 'knee_angle' column B: 1 trial columns; expected 2"),
        (lambda limb, t: t["knee_angle"].__setitem__(1, ("h300", t["knee_angle"][1][1])),
         "sheet 'knee_angle' column B: height label 'h300'; expected 'h150'"),
    ],
    ids=["missing-sheet", "unknown-height", "short-cycle", "missing-column", "label-mismatch"],
)
def test_bad_workbook_is_one_line_naming_file_field_and_expectation(tmp_path, mutate, expected):
    write_subject(tmp_path, "AB01", ["h150", "h150"],
                  mutate=lambda limb, t: mutate(limb, t) if limb == "Right" else None)
    with pytest.raises(DataError) as err:
        load_xu_swings(tmp_path)
    message = str(err.value)
    assert "\n" not in message
    assert "Right.xlsx" in message and expected in message


def test_missing_workbook_names_it(tmp_path):
    write_subject(tmp_path, "AB01", ["h150"], limbs=("Left",))
    with pytest.raises(FileNotFoundError, match="Right.xlsx"):
        load_xu_swings(tmp_path)


REPO = Path(__file__).resolve().parents[1]
#: $OBSTACLE_PHASE_XU_ROOT, else the fetched copy (``obstacle-phase datasets fetch``, as .ci/run does), else the
#: mirror beside the clone
REAL = Path(os.environ.get("OBSTACLE_PHASE_XU_ROOT") or next(
    (p for p in (REPO / "data" / "external" / "xu2025-cross-obstacle",
                 REPO.parent / "shared" / "datasets" / "xu2025-cross-obstacle") if p.is_dir()), REPO / "none"))


@pytest.mark.skipif(not (REAL / "Datasets").is_dir(), reason="Xu 2025 data not present")
def test_real_workbook_reads_with_swings_in_the_published_ranges():
    table = load_xu_swings(REAL, subjects=["AB01"])
    assert set(table.limb) == {"left", "right"}
    assert set(table.height_mm) == {0, 75, 150, 225, 300}
    # README: swing starts near the hip minimum at about 45-60 % of the cycle, ends ~100 %: the median start in
    # that band, every start within 15 points below and 5 above it (the README's "about"; a wrong column or a
    # cycle cut elsewhere moves the starts by tens of points)
    assert 45 <= table.swing_start_idx.median() <= 60, table.swing_start_idx.median()
    assert table.swing_start_idx.between(30, 65).all()
    assert table.swing_end_idx.between(90, 100).all()
