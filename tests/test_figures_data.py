"""Table I and Fig. 3 from small hand-made tables: right numbers, right files, labelled, captioned."""

from __future__ import annotations

import pandas as pd
import pytest
from matplotlib import image as mpimg
from test_segmentation import _write_inputs

from obstacle_phase.config import PlotConfig, SegmentConfig
from obstacle_phase.errors import DataError
from obstacle_phase.figures.fig3 import CAPTION as FIG3_CAPTION
from obstacle_phase.figures.fig3 import plot_fig3
from obstacle_phase.figures.table1 import write_table1
from obstacle_phase.segmentation import segment_dataset


def _subjects(path):
    pd.DataFrame([
        {"id": "A", "gender": "Male", "height_cm": 175, "mass_kg": 72, "leg_length_mm": 890, "age_yr": 21},
        {"id": "B", "gender": "Female", "height_cm": 170, "mass_kg": 65, "leg_length_mm": 850, "age_yr": 20},
    ]).to_csv(path, index=False)
    return path


def test_table1_reproduces_the_paper_rows_with_trial_counts(tmp_path):
    _, trials = _write_inputs(tmp_path, n_per_subject=3)
    t = pd.read_csv(trials)
    t.loc[t.index[-1], "status"] = "skipped: A/trial_002: marker L_EPICONDYLE missing"
    t.to_csv(trials, index=False)
    df = write_table1(_subjects(tmp_path / "subjects.csv"), trials, tmp_path / "t1.csv", tmp_path / "t1.md")
    back = pd.read_csv(tmp_path / "t1.csv")
    assert back.to_dict("records")[0] == {"id": "A", "gender": "Male", "height_cm": 175, "mass_kg": 72,
                                          "leg_length_cm": 89, "age_yr": 21, "trials": 3, "trials_skipped": 0,
                                          "source": "synthetic"}
    assert list(df["trials"]) == [3, 2] and list(df["trials_skipped"]) == [0, 1]
    md = (tmp_path / "t1.md").read_text()
    assert "TABLE I" in md and "Leg length (cm)" in md and "| B    | Female" in md


def test_table1_unknown_subject_fails_naming_both_files(tmp_path):
    _, trials = _write_inputs(tmp_path, n_per_subject=2, subjects=("A", "C"))
    with pytest.raises(DataError, match=r"trials\.csv: subject\(s\) \['C'\] not in .*subjects\.csv"):
        write_table1(_subjects(tmp_path / "subjects.csv"), trials, tmp_path / "t1.csv", tmp_path / "t1.md")


def test_fig3_writes_png_and_pdf_with_a_caption_naming_fig3(tmp_path):
    angles, trials = _write_inputs(tmp_path, n_per_subject=4)
    segment_dataset(angles, trials, SegmentConfig(), 0, tmp_path / "s.parquet", tmp_path / "d.npz")
    png, pdf = tmp_path / "fig3.png", tmp_path / "fig3.pdf"
    caption = plot_fig3(angles, tmp_path / "s.parquet", PlotConfig(dpi=60), png=png, pdf=pdf)
    assert caption.startswith(FIG3_CAPTION) and "Fig. 3" in caption
    assert "8 trials" in caption and "20 %" in caption  # this run's facts after the caption
    img = mpimg.imread(png)
    assert img.shape[0] > 100 and img.shape[1] > 100
    # the magenta and green lines are both drawn (pixels close to their colours)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    assert ((r > 0.7) & (g < 0.35) & (b > 0.7)).sum() > 50
    assert ((g > 0.5) & (r < 0.25) & (b < 0.35)).sum() > 50
    assert pdf.read_bytes()[:4] == b"%PDF"
