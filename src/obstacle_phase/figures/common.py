"""Shared plotting plumbing: one style, one way to save a figure (PNG + PDF, caption in the metadata).

Plotting modules in this package draw only: they take tables/arrays already computed by the library.
:func:`save_figure` puts the caption below everything else drawn (the figure grows to make room) and warns
(:class:`FigureLayoutWarning`) when two text boxes of the saved figure overlap (:func:`layout_problems`); the
test suite turns that warning into an error. ``layout_problems(fig, curves=True)`` also finds legends over the
points of a curve.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: workflow jobs and CI have no display

import matplotlib.pyplot as plt

from obstacle_phase.tables import write_table  # noqa: F401 - its old home; tables live in obstacle_phase.tables


def apply_style(plot_cfg) -> None:
    """Seaborn theme from ``plot.style`` / ``plot.context``."""
    import seaborn as sns

    sns.set_theme(style=plot_cfg.style, context=plot_cfg.context)


def headroom(ax, share: float) -> None:
    """Raise ``ax``'s top by ``share`` of its data range: room for a legend above every curve."""
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + share * (hi - lo))


class FigureLayoutWarning(UserWarning):
    """Two text boxes of a saved figure overlap, or a legend covers a drawn curve."""


#: the caption's font size (points) and its gap to what is drawn above it (inches)
CAPTION_FONTSIZE = 7
CAPTION_GAP_IN = 0.08


def _wrap(text_artist, words: list[str], width_px: float, renderer) -> str:
    """``words`` broken into lines no wider than ``width_px`` when drawn as ``text_artist``."""
    lines, line = [], ""
    for w in words:
        trial = f"{line} {w}" if line else w
        text_artist.set_text(trial)
        if line and text_artist.get_window_extent(renderer).width > width_px:
            lines.append(line)
            line = w
        else:
            line = trial
    lines.append(line)
    return "\n".join(lines)


def _drawn_bottom_px(fig, renderer, skip) -> float:
    """Lowest pixel of everything drawn on ``fig`` but ``skip`` (axes with their labels, texts, legends)."""
    boxes = [ax.get_tightbbox(renderer) for ax in fig.axes]
    boxes += [a.get_window_extent(renderer) for a in (*fig.texts, *fig.legends) if a is not skip
              and a.get_visible() and (not hasattr(a, "get_text") or a.get_text())]
    return min((b.y0 for b in boxes if b is not None), default=fig.bbox.height)


def place_caption(fig, caption: str, dpi: float | None = None):
    """Write ``caption`` across the foot of ``fig``, wrapped to its width, and grow the figure downwards until
    the caption sits below every axes, label and text drawn (the axes keep their size in inches). ``dpi``: the
    resolution it will be saved at (text widths are measured there)."""
    if dpi is not None:
        fig.set_dpi(dpi)
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()
    text = fig.text(0.01, 0.0, "", fontsize=CAPTION_FONTSIZE, ha="left", va="bottom", style="italic")
    text.set_text(_wrap(text, caption.split(), 0.96 * fig.bbox.width, renderer))
    for _ in range(3):
        fig.draw_without_rendering()
        dpi = fig.dpi
        pad_px = 0.04 * dpi
        text.set_y(pad_px / fig.bbox.height)
        top_px = text.get_window_extent(renderer).y1 + CAPTION_GAP_IN * dpi
        need_px = top_px - _drawn_bottom_px(fig, renderer, text)
        if need_px <= 0.5:
            break
        w_in, h_in = fig.get_size_inches()
        grow_in = need_px / dpi
        positions = [(ax, ax.get_position()) for ax in fig.axes if ax.get_axes_locator() is None]
        fig.set_size_inches(w_in, h_in + grow_in)
        for ax, p in positions:  # same size in inches, moved up by the growth
            ax.set_position([p.x0, (p.y0 * h_in + grow_in) / (h_in + grow_in), p.width,
                             p.height * h_in / (h_in + grow_in)])
        for t in fig.texts:
            if t is not text:
                _, y = t.get_position()
                t.set_y((y * h_in + grow_in) / (h_in + grow_in))
    return text


def _tick_labels(ax) -> list:
    out = []
    for axis in (ax.xaxis, ax.yaxis):
        if not axis.get_visible():
            continue
        for tick in axis._update_ticks():  # the ticks drawn (inside the view limits)
            out += [lab for lab, on in ((tick.label1, tick.label1.get_visible()),
                                        (tick.label2, tick.label2.get_visible())) if on]
    return out


def text_boxes(fig) -> list[tuple[str, object]]:
    """(name, display bbox) of every text drawn on ``fig``: titles, axis and tick labels, texts, the caption,
    and each legend as one box. Call after drawing (``savefig`` or ``fig.draw_without_rendering()``)."""
    renderer = fig.canvas.get_renderer()
    boxes, in_legends = [], set()
    legends = [lg for lg in (*fig.legends, *(ax.get_legend() for ax in fig.axes)) if lg is not None]
    for lg in legends:
        if lg.get_visible():
            boxes.append((f"legend {[t.get_text() for t in lg.get_texts()][:3]}", lg.get_window_extent(renderer)))
            in_legends |= {id(t) for t in lg.findobj(lambda a: hasattr(a, "get_text"))}
    texts = list(fig.texts)
    if getattr(fig, "_suptitle", None) is not None:
        texts.append(fig._suptitle)
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label, *ax.texts]
        texts += _tick_labels(ax)
    seen = set()
    for t in texts:
        if id(t) in seen or id(t) in in_legends or not t.get_visible() or not t.get_text().strip():
            continue
        seen.add(id(t))
        boxes.append((repr(t.get_text()[:40]), t.get_window_extent(renderer)))
    return boxes


def layout_problems(fig, tolerance_px: float = 1.0, curves: bool = False) -> list[str]:
    """What is wrong with the drawn ``fig``'s layout: pairs of overlapping text boxes (by more than
    ``tolerance_px`` both ways) and, with ``curves``, legends over the points of a curve of their own axes."""
    boxes = text_boxes(fig)
    problems = []
    for i, (na, a) in enumerate(boxes):
        for nb, b in boxes[i + 1:]:
            w = min(a.x1, b.x1) - max(a.x0, b.x0)
            h = min(a.y1, b.y1) - max(a.y0, b.y0)
            if w > tolerance_px and h > tolerance_px:
                problems.append(f"{na} overlaps {nb}")
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes if curves else ():
        lg = ax.get_legend()
        if lg is None or not lg.get_visible():
            continue
        box = lg.get_window_extent(renderer)
        for line in ax.get_lines():
            xy = line.get_xydata()
            if not line.get_visible() or len(xy) < 2:
                continue
            pts = line.get_transform().transform(xy)
            inside = ((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1))
            if inside.any():
                problems.append(f"legend {[t.get_text() for t in lg.get_texts()][:2]} covers {int(inside.sum())} "
                                f"point(s) of the curve {line.get_label()!r}")
    return problems


def save_figure(fig, plot_cfg, *, png: Path | None = None, pdf: Path | None = None, caption: str = "") -> None:
    """Save ``fig`` to the given paths (PNG at ``plot.dpi``) with ``caption`` as a footer and in metadata.

    The caption names the paper figure reproduced, so a reader of the file alone knows what it shows; it is
    placed below everything drawn (:func:`place_caption`). A layout problem (:func:`layout_problems`) of the
    saved figure is a :class:`FigureLayoutWarning`.
    """
    if caption:
        place_caption(fig, caption, plot_cfg.dpi)
    for path, fmt in ((png, "png"), (pdf, "pdf")):
        if path is None:
            continue
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {"Title": caption[:200]} if fmt == "pdf" else {"Description": caption}
        fig.savefig(path, format=fmt, dpi=plot_cfg.dpi, metadata=meta)
    fig.draw_without_rendering()
    problems = layout_problems(fig)
    if problems:
        where = png or pdf or "figure"
        warnings.warn(FigureLayoutWarning(f"{where}: " + "; ".join(problems)), stacklevel=2)
    plt.close(fig)

