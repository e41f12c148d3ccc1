"""The experiment figures draw from their tables alone and carry the paper figure they reproduce."""

import numpy as np
import pandas as pd
import pytest
from matplotlib import image as mpimg

from obstacle_phase.config import PlotConfig
from obstacle_phase.figures.fig6 import plot_fig6
from obstacle_phase.figures.headline import write_headline
from obstacle_phase.figures.noise_baselines import plot_noise_baselines
from obstacle_phase.figures.rate import plot_rate
from obstacle_phase.sim.config import METHODS

PLOT = PlotConfig(dpi=60)


def noise_summary():
    rows = []
    for m_i, m in enumerate(METHODS):
        for s in (0.05, 0.975, 1.9, 2.825):
            rows.append({"sigma_deg": s, "method": m, "progress_rmse": 0.01 * (1 + m_i) + 0.002 * s,
                         "progress_rmse_sd": 0.001, "accuracy": 0.99 - 0.01 * s, "accuracy_sd": 0.01,
                         "tolerance": 0.05})
    return pd.DataFrame(rows)


def test_fig6_png_and_pdf_with_the_inset(tmp_path):
    p = np.linspace(0, 0.8, 40)
    inset = {"cs_progress": p, "cs_noisy_deg": 50 * p + np.sin(30 * p), "cs_true_deg": 50 * p,
             "matched_progress": p[:30], "matched_deg": 52 * p[:30], "rs_progress": np.linspace(0, 1, 100),
             "rs_deg": 55 * np.linspace(0, 1, 100), "sigma_deg": np.float64(2.825), "trial_id": np.str_("A/3"),
             "update_error": np.float64(0.04)}
    plot_fig6(noise_summary(), inset, PLOT, png=tmp_path / "f.png", pdf=tmp_path / "f.pdf")
    assert mpimg.imread(tmp_path / "f.png").shape[1] >= 7 * 60 * 0.9
    pdf = (tmp_path / "f.pdf").read_bytes()
    assert pdf[:4] == b"%PDF" and b"Fig. 6" in pdf  # the caption sits in the PDF's title metadata


def _lines_by_label(ax) -> dict:
    """``{legend label: (x, y)}`` of one axis: each method's data line (an errorbar's or a plain line)."""
    out = {}
    for handle, lab in zip(*ax.get_legend_handles_labels(), strict=True):
        line = handle.lines[0] if hasattr(handle, "lines") else handle  # ErrorbarContainer -> its data line
        assert lab not in out, f"{lab} drawn twice"
        out[lab] = (np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float))
    return out


@pytest.mark.parametrize("which", ["rate", "noise"])
def test_method_figures_draw_one_line_per_method(tmp_path, which, monkeypatch):
    """Each panel holds one line per method, labelled with the method's name, whose points are the table's:
    a method left out, drawn twice, or drawn from another column fails."""
    from obstacle_phase.figures import noise_baselines as noise_mod
    from obstacle_phase.figures import rate as rate_mod
    from obstacle_phase.figures._methods import label

    module = rate_mod if which == "rate" else noise_mod
    drawn = []
    save = module.save_figure
    monkeypatch.setattr(module, "save_figure", lambda fig, *a, **k: (drawn.append(fig), save(fig, *a, **k)))
    if which == "rate":
        rows = [{"rate_hz": r, "method": m, "accuracy": 0.9 - 0.01 * i, "accuracy_sd": 0.0,
                 "progress_rmse": 0.02 + 0.001 * i + 1e-5 * r, "progress_rmse_sd": 0.001,
                 "knee_rmse_deg": 3.0 + i, "knee_rmse_deg_sd": 0.2, "tolerance": 0.05}
                for r in (25.0, 150.0) for i, m in enumerate(METHODS)]
        table, x, panels = pd.DataFrame(rows), "rate_hz", [("accuracy", 100), ("progress_rmse", 100),
                                                            ("knee_rmse_deg", 1)]
        plot_rate(table, PLOT, png=tmp_path / "r.png")
    else:
        table, x, panels = noise_summary(), "sigma_deg", [("progress_rmse", 100), ("accuracy", 100)]
        plot_noise_baselines(table, PLOT, png=tmp_path / "r.png")
    assert mpimg.imread(tmp_path / "r.png").shape[0] > 100
    (fig,) = drawn
    axes = [ax for ax in fig.axes if ax.get_legend_handles_labels()[1]]
    assert len(axes) == len(panels)
    for ax, (key, scale) in zip(axes, panels, strict=True):
        lines = _lines_by_label(ax)
        assert sorted(lines) == sorted(label(m) for m in METHODS), (key, sorted(lines))
        for m in METHODS:
            g = table[table["method"] == m].sort_values(x)
            np.testing.assert_allclose(lines[label(m)][0], g[x], err_msg=f"{key} {m}")
            np.testing.assert_allclose(lines[label(m)][1], scale * g[key], err_msg=f"{key} {m}")


def test_headline_markdown_states_the_source_and_verdicts(tmp_path):
    t = pd.DataFrame({"claim": ["knee angle normalised RMSE", "trials used (skipped listed in detail)"],
                      "paper_value": [6.78, np.nan], "project_value": [7.5, 40.0], "project_sd": [0.3, np.nan],
                      "unit": ["% of range", "trials"], "holds": [False, None], "source": "raw",
                      "detail": ["x", "skipped: A/1 (skipped: bad file)"]})
    write_headline(t, tmp_path / "h.csv", tmp_path / "h.md")
    md = (tmp_path / "h.md").read_text()
    assert "Data source: **raw**" in md and "A/1 (skipped: bad file)" in md and "| NO " in md
    back = pd.read_csv(tmp_path / "h.csv")
    assert back.project_value.tolist() == [7.5, 40.0]
