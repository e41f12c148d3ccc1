"""Each figure's caption is written once: the figure module's ``CAPTION``, which the saved figure's footer
starts with and which the report's ``workflow/report/<name>.rst`` holds word for word.

``python tests/workflow/test_captions.py`` rewrites the .rst files from the modules (after a caption is edited).
"""

from __future__ import annotations

import importlib
import inspect
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "workflow" / "report"

#: report caption file -> the figure module whose CAPTION it holds (every figure a rule marks for the report)
FIGURE_CAPTIONS = {
    "crossing_side_view.rst": "crossing_side_view",
    "fig3.rst": "fig3",
    "fig5.rst": "fig5",
    "fig6.rst": "fig6",
    "ga_history.rst": "ga_history",
    "noise_baselines.rst": "noise_baselines",
    "rate_figure.rst": "rate",
    "real_kiel_swing.rst": "kiel_swing",
    "real_phase_figure.rst": "real_phase",
    "realism_figure.rst": "realism",
}


def _caption(module: str) -> str:
    return importlib.import_module(f"obstacle_phase.figures.{module}").CAPTION


def rst_text(caption: str) -> str:
    """The .rst file's text for ``caption``: the same words, wrapped at 110 characters."""
    return textwrap.fill(caption, 110, break_long_words=False, break_on_hyphens=False) + "\n"


@pytest.mark.parametrize("rst, module", sorted(FIGURE_CAPTIONS.items()))
def test_the_report_caption_is_the_figures_caption(rst, module):
    text = (REPORT / rst).read_text()
    assert " ".join(text.split()) == _caption(module), (
        f"workflow/report/{rst} differs from obstacle_phase.figures.{module}.CAPTION; edit the CAPTION and run "
        "python tests/workflow/test_captions.py")


@pytest.mark.parametrize("module", sorted(set(FIGURE_CAPTIONS.values())))
def test_the_figure_saves_its_caption(module):
    # the footer is CAPTION, or CAPTION followed by this run's facts: no other caption text in the module
    src = inspect.getsource(importlib.import_module(f"obstacle_phase.figures.{module}"))
    calls = src.split("save_figure(")[1:]
    assert calls, f"{module}: no save_figure call"
    for call in calls:
        assert "caption=CAPTION)" in call or "caption=caption)" in call, f"{module}: save_figure(...{call[:80]}"
    if "caption=caption)" in src:
        assert 'caption = f"{CAPTION} ' in src or 'caption = (f"{CAPTION} ' in src, module


def test_every_figure_marked_for_the_report_has_its_caption_here():
    from obstacle_phase.paths import REPO_ROOT
    from obstacle_phase.workflow_io import _workflow

    wf = _workflow((), REPO_ROOT)
    figures = {Path(f.flags["report"].caption).name for r in wf.rules for f in r.output
               if "report" in getattr(f, "flags", {}) and str(f).endswith(".png")}
    assert figures, "no figure marked for the report"
    assert figures <= set(FIGURE_CAPTIONS), sorted(figures - set(FIGURE_CAPTIONS))


if __name__ == "__main__":
    for rst, module in FIGURE_CAPTIONS.items():
        (REPORT / rst).write_text(rst_text(_caption(module)))
        print(REPORT / rst)
