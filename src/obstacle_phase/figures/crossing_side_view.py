"""The crossing side view: every default synthetic trial's foot paths over its obstacle, the Kiel crossing
beside (no paper figure: a check that the default data's feet go over the obstacle, not through it)."""

from __future__ import annotations

from pathlib import Path

from obstacle_phase.figures.common import apply_style, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/crossing_side_view.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Crossing side view (not a paper figure): toe tip, heel and lateral malleolus paths of every default "
           "synthetic crossing swing in its obstacle's frame (leading above, trailing below; a swing with a foot "
           "point inside the obstacle's side-view box in red), the Kiel crossing beside when that dataset is "
           "present.")


def plot_crossing_side_view(paths: list[dict], kiel: list[dict], plot_cfg, png: Path) -> str:
    """Draw ``paths`` (:func:`obstacle_phase.synth.side_view.side_view_paths` rows) and ``kiel``
    (:func:`obstacle_phase.synth.side_view.kiel_paths`, or empty) into ``png``; returns the caption."""
    from obstacle_phase.synth.side_view import draw_side_view, side_view_facts

    apply_style(plot_cfg)
    fig = draw_side_view(paths, kiel)
    caption = f"{CAPTION} {side_view_facts(paths, kiel)}"
    save_figure(fig, plot_cfg, png=png, caption=caption)
    return caption
