"""Display names and colours of the methods, shared by the experiment figures."""

from __future__ import annotations

LABELS = {
    "estimator": "feature-matching estimator (this paper)",
    "tracker": "progress tracker (phase.method=tracker)",
    "time_based": "time-based (mean training duration)",
    "piecewise_linear": "piecewise linear between thigh extrema",
    "phase_portrait": "thigh phase portrait",
}


def method_colours(methods, plot_cfg) -> dict:
    """One colour per method from ``plot.palette``, in the fixed order of :data:`LABELS`."""
    import seaborn as sns

    order = [m for m in LABELS if m in set(methods)] + [m for m in methods if m not in LABELS]
    pal = sns.color_palette(plot_cfg.palette, n_colors=max(len(order), 1))
    return {m: pal[i] for i, m in enumerate(order)}


#: a line style and marker per method, so the methods stay apart in grey print and for any palette
STYLES = {
    "estimator": ("-", "o"),
    "tracker": ("-", "^"),
    "time_based": ("-.", "v"),
    "piecewise_linear": (":", "s"),
    "phase_portrait": ("--", "D"),
}


def method_style(method: str) -> dict:
    """``linestyle`` and ``marker`` keyword arguments for ``method``'s line."""
    ls, mk = STYLES.get(method, ("-", "."))
    return {"linestyle": ls, "marker": mk}


def label(method: str) -> str:
    return LABELS.get(method, method)
