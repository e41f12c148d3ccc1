"""Figures are laid out for people: no text box of a saved figure overlaps another, the caption sits below
every axis label, and a legend never covers a curve of its axes.

``figures.common.save_figure`` checks every figure it saves (``layout_problems`` on the drawn figure, from
matplotlib's ``get_window_extent``) and warns with ``FigureLayoutWarning``; pyproject's pytest settings turn
that warning into an error, so every test that draws a figure checks its layout too. Here: the check itself,
and the figures whose layout was fixed, drawn from small inputs of realistic shape.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest

from obstacle_phase.config import PlotConfig
from obstacle_phase.figures.common import FigureLayoutWarning, layout_problems, plt, save_figure

PLOT = PlotConfig(dpi=80)


def _drawn(fig):
    fig.draw_without_rendering()
    return layout_problems(fig, curves=True)


def test_overlapping_texts_are_found():
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.set_xlabel("gait progress (%)")
    ax.text(0.5, 0.5, "a label", transform=ax.transAxes)
    ax.text(0.52, 0.5, "another label", transform=ax.transAxes)
    problems = _drawn(fig)
    plt.close(fig)
    assert any("'a label' overlaps 'another label'" in p for p in problems), problems


def test_an_axis_label_under_a_caption_is_found():
    """The old footer: a caption written at the figure's foot over a low x label."""
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.set_xlabel("noise level (deg)")
    fig.subplots_adjust(bottom=0.12)
    fig.text(0.01, 0.005, "Reproduces the paper's Fig. 6: a caption of three lines. " * 3, fontsize=7,
             va="bottom", wrap=True)
    problems = _drawn(fig)
    plt.close(fig)
    assert any("noise level (deg)" in p for p in problems), problems


def test_a_legend_over_a_curve_is_found_and_a_clear_one_is_not():
    x = np.linspace(0, 100, 50)
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot(x, 50 + 40 * np.sin(x / 16), label="knee")
    ax.legend(loc="center")
    assert any("covers" in p for p in _drawn(fig))
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.6 * (hi - lo))
    ax.legend(loc="upper right")
    assert _drawn(fig) == []
    plt.close(fig)


def test_save_figure_puts_a_long_caption_below_a_low_axis_label(tmp_path):
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot([0, 1], [0, 1], label="line")
    ax.set_xlabel("sampling rate (Hz)")
    fig.subplots_adjust(bottom=0.1)  # no room for a caption
    h = fig.get_size_inches()[1]
    with warnings.catch_warnings():
        warnings.simplefilter("error", FigureLayoutWarning)
        save_figure(fig, PLOT, png=tmp_path / "f.png", caption="A caption long enough to wrap. " * 12)
    assert fig.get_size_inches()[1] > h  # the figure grew to hold the caption
    assert (tmp_path / "f.png").stat().st_size > 1000


def test_save_figure_warns_on_overlapping_texts(tmp_path):
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.set_title("title")
    ax.text(0.5, 1.02, "a text over the title", transform=ax.transAxes, ha="center")
    with pytest.warns(FigureLayoutWarning, match="overlaps"):
        save_figure(fig, PLOT, png=tmp_path / "f.png", caption="caption")


# ------------------------------------------------------------------------- the figures whose layout was fixed
def _capture(monkeypatch):
    """The figures save_figure closes, kept open for a look after saving."""
    kept = []
    monkeypatch.setattr(plt, "close", kept.append)
    return kept


def _swing(n=101, peak=100.0, start=40.0, end=8.0):
    x = np.linspace(0, 1, n)
    return start + (end - start) * x + (peak - start) * np.sin(np.pi * x) ** 2 * (1 - 0.3 * x)


def test_fig5_legend_clear_of_the_curves(tmp_path, monkeypatch):
    from obstacle_phase.figures.fig5 import plot_fig5

    rng = np.random.default_rng(0)
    n, seeds = 8, 2
    knee = np.stack([_swing(peak=95 + 10 * k / n) for k in range(n)])
    thigh = np.stack([_swing(peak=60 + 5 * k / n, start=-15, end=25) for k in range(n)])
    pred = {"thigh_true_deg": thigh, "knee_true_deg": knee,
            "thigh_pred_deg": thigh + rng.normal(0, 2, (seeds, n, 101)),
            "knee_pred_deg": knee + rng.normal(0, 2, (seeds, n, 101))}
    kept = _capture(monkeypatch)
    plot_fig5(pred, PLOT, png=tmp_path / "f5.png", metrics={"thigh": (9.1, 0.988), "knee": (6.0, 0.987)})
    assert _drawn(kept[0]) == []


def test_fig6_inset_in_percent_with_cs_and_rs_named(tmp_path, monkeypatch):
    from obstacle_phase.figures.fig6 import plot_fig6

    sig = np.round(np.arange(0.05, 3.0, 0.025 * 8), 3)
    summary = pd.DataFrame({"sigma_deg": sig, "method": "estimator", "progress_rmse": 0.05 + 0.02 * sig ** 1.5,
                            "progress_rmse_sd": 0.004})
    p = np.linspace(-0.1, 0.55, 40)
    inset = {"cs_progress": p, "cs_noisy_deg": -10 + 80 * p + np.sin(40 * p), "cs_true_deg": -10 + 80 * p,
             "matched_progress": p[5:], "matched_deg": -9 + 82 * p[5:], "rs_progress": np.linspace(0, 1, 100),
             "rs_deg": -10 + 70 * np.sin(np.pi * np.linspace(0, 1, 100) * 0.9), "sigma_deg": 2.825,
             "trial_id": "B/trial_007", "update_error": 0.31}
    kept = _capture(monkeypatch)
    plot_fig6(summary, inset, PLOT, png=tmp_path / "f6.png")
    fig = kept[0]
    assert _drawn(fig) == []
    inset_ax = fig.axes[0].child_axes[0]
    assert "%" in inset_ax.get_xlabel() and "%" in fig.axes[0].get_ylabel()
    assert inset_ax.get_xlim()[1] > 50  # progress in %, not a share
    legend = " ".join(t.get_text() for t in inset_ax.get_legend().get_texts())
    assert "current sequence" in legend and "reference sequence" in legend


def test_rate_and_noise_captions_name_the_tracker():
    from obstacle_phase.figures import noise_baselines, rate

    for mod in (rate, noise_baselines):
        assert "tracker (phase.method=tracker" in mod.CAPTION


def test_replay_caption_names_the_method_run(tmp_path, monkeypatch):
    from obstacle_phase.control.controller import Command
    from obstacle_phase.figures.replay import plot_replay

    t = np.arange(0, 4, 1 / 100)
    thigh = 20 * np.sin(2 * np.pi * t)
    inputs = {"t_s": t, "thigh_deg": thigh, "knee_deg": 30 + 20 * np.sin(2 * np.pi * t + 1),
              "ankle_height_mm": 80 + 60 * np.clip(np.sin(2 * np.pi * t), 0, None)}
    states = np.where(t < 1, "stance", np.where(t < 2, "level_swing", np.where(t < 3, "crossing", "stance")))
    commands = [Command(float(a), str(s), 30.0, 0.5 if s == "crossing" else 0.0, True)
                for a, s in zip(t, states)]
    for method, words in (("tracker", "progress tracker"), ("paper", "DTW feature-matching estimator")):
        kept = _capture(monkeypatch)
        plot_replay(inputs, commands, [(2.0, 0, thigh[:50], thigh[:50], 300.0)], "A/trial_001",
                    tmp_path / f"r_{method}.png", PLOT, method=method)
        texts = [x.get_text() for x in kept[0].texts]
        assert any(words in x and f"phase.method={method}" in x for x in texts), texts
        assert _drawn(kept[0]) == []
