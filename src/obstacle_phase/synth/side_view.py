"""One look at the crossings: every synthetic trial's foot paths over its obstacle, the Kiel crossing beside.

:func:`side_view_paths` gives the toe, heel and malleolus paths of each crossing swing in the obstacle's
frame (x from the obstacle's near edge, z above the floor, mm) with the trial's box and the least distance
of any foot point to it; :func:`plot_side_view` draws them (leading swings above, trailing below; synthetic
on the left, the Kiel crossing on the right when given). Not a figure of the paper.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

POINTS = ("toe", "heel", "ankle")
ROLES = {"leading": ("lead", "R"), "trailing": ("trail", "L")}


def trial_paths(sim: dict, trial: str) -> list[dict]:
    """The two crossing swings' paths of one trial's kinematics (:func:`side_view_paths`' rows)."""
    from obstacle_phase.synth.swing_solve import foot_box_distance_mm

    plan, t = sim["plan"], sim["t_s"]
    x0 = plan["x_near"]
    box = (0.0, float(plan["x_far"] - x0), float(plan["height"]))
    out = []
    for role, (kind, leg) in ROLES.items():
        sw = next(w for w in plan["swings"] if w.kind == kind)
        on = (t >= sw.t_off_s) & (t <= sw.t_land_s)
        d = sim["legs"][leg]
        pts = {p: d[f"{p}_xz"][on] - np.array([x0, 0.0]) for p in POINTS}
        dist = foot_box_distance_mm(pts["ankle"], pts["heel"], pts["toe"], box)
        out.append({"role": role, "trial": trial, "box": box, **pts, "distance_mm": dist, "inside": bool(dist < 0.0)})
    return out


def side_view_paths(cfg, subjects: Sequence, seed: int) -> list[dict]:
    """Per default trial (drawn as the dataset draws it, a refused draw drawn again) and role: ``role``,
    ``trial``, ``box`` (0, length, height), ``toe``/``heel``/``ankle`` (N, 2) over the swing, ``inside`` (any
    foot point inside the box) and ``distance_mm`` (least signed distance of toe, heel and malleolus to the
    box)."""
    from obstacle_phase.synth.draws import clearing_sim, trial_name

    out = []
    for s in subjects:
        for i in range(cfg.trials_per_subject):
            out += trial_paths(clearing_sim(s, cfg, seed, "synth", str(s.id), i), f"{s.id}/{trial_name(i)}")
    return out


def save_paths(paths: list[dict], npz: Path) -> None:
    """Write :func:`side_view_paths`' rows to ``npz`` (read back by :func:`load_paths`)."""
    arrays = {"role": np.array([p["role"] for p in paths]), "trial": np.array([p["trial"] for p in paths]),
              "box": np.array([p["box"] for p in paths], float).reshape(-1, 3),
              "distance_mm": np.array([p["distance_mm"] for p in paths], float)}
    for k, p in enumerate(paths):
        arrays.update({f"{q}_{k}": np.asarray(p[q], float) for q in POINTS})
    npz = Path(npz)
    npz.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(npz, **arrays)


def load_paths(npz) -> list[dict]:
    """The rows :func:`save_paths` wrote."""
    with np.load(npz) as z:
        return [{"role": str(role), "trial": str(trial), "box": tuple(float(v) for v in box),
                 **{q: z[f"{q}_{k}"] for q in POINTS}, "distance_mm": float(dist), "inside": bool(dist < 0.0)}
                for k, (role, trial, box, dist) in enumerate(zip(z["role"], z["trial"], z["box"], z["distance_mm"],
                                                                 strict=True))]


def kiel_paths(motion_tsv) -> list[dict]:
    """The Kiel crossing's paths in the same form (one per role; its segment from toe-off to landing is the
    span where the foot is off the floor by more than 20 mm)."""
    from obstacle_phase.datasets.kiel import crossing_kinematics
    from obstacle_phase.synth.swing_solve import foot_box_distance_mm

    k = crossing_kinematics(motion_tsv)
    box = (0.0, float(k["length_mm"]), float(k["top_mm"]))
    out = []
    for role, (_, side) in ROLES.items():
        leg = k[side]
        toe, heel = leg["toe_xz"], leg["heel_xz"]
        off = np.minimum(toe[:, 1], heel[:, 1]) - np.nanmin(np.minimum(toe[:, 1], heel[:, 1])) > 20.0
        near = np.abs(toe[:, 0]) < 1500.0
        idx = np.flatnonzero(off & near)
        if idx.size == 0:
            continue
        # the one run of airborne frames that passes the obstacle
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        run = max(runs, key=lambda r: np.ptp(toe[r, 0]))
        pts = {p: leg[f"{p}_xz"][run] for p in POINTS}
        dist = foot_box_distance_mm(pts["ankle"], pts["heel"], pts["toe"], box)
        out.append({"role": role, "trial": "Kiel sub-pp003", "box": box, **pts, "distance_mm": dist,
                    "inside": bool(dist < 0.0)})
    return out


def draw_side_view(paths: list[dict], kiel: list[dict]):
    """The figure of the paths (module docstring), not saved."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    ncol = 2 if kiel else 1
    fig, axes = plt.subplots(2, ncol, figsize=(6.5 * ncol, 7.5), squeeze=False, sharey=True)
    colours = {"toe": "tab:blue", "heel": "tab:orange", "ankle": "tab:green"}
    names = {"toe": "toe tip", "heel": "heel", "ankle": "lateral malleolus"}
    for r, role in enumerate(ROLES):
        for c, (group, title) in enumerate(((paths, "synthetic, every default trial"), (kiel, "Kiel crossing"))[:ncol]):
            ax = axes[r, c]
            rows = [p for p in group if p["role"] == role]
            n_in = sum(p["inside"] for p in rows)
            for p in rows:
                x0, x1, h = p["box"]
                ax.add_patch(Rectangle((x0, 0.0), x1 - x0, h, fill=False, lw=0.6, ec="0.5", alpha=0.5))
                for q in POINTS:
                    ax.plot(p[q][:, 0], p[q][:, 1], color="tab:red" if p["inside"] else colours[q],
                            lw=0.6 if group is paths else 1.5, alpha=0.35 if group is paths else 1.0)
            ax.set_title(f"{role}: {title} ({len(rows)} swing(s), {n_in} with a foot point inside the box)",
                         fontsize=9)
            ax.set_xlabel("forward from the obstacle's near edge (mm)")
            ax.set_xlim(-900, 1300)
            ax.set_ylim(-20, 900)
            if c == 0:
                ax.set_ylabel("height above the floor (mm)")
    handles = [plt.Line2D([], [], color=colours[q], label=names[q]) for q in POINTS]
    handles += [plt.Line2D([], [], color="tab:red", label="swing with a foot point inside the box"),
                Rectangle((0, 0), 1, 1, fill=False, ec="0.5", label="obstacle (side view)")]
    # the legend above the panels: the saved figure's caption goes below them
    fig.legend(handles=handles, loc="upper center", ncol=5, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def side_view_facts(paths: list[dict], kiel: list[dict]) -> str:
    """The figure's facts: how many swings, how many with a foot point inside, the least distance."""
    n = sum(p["inside"] for p in paths)
    least = min((p["distance_mm"] for p in paths), default=float("nan"))
    return (f"{len(paths)} synthetic crossing swings, {n} with a foot point inside the box (least distance of a "
            f"foot point to it {least:.0f} mm)" + ("; the Kiel crossing beside." if kiel else "."))


def plot_side_view(paths: list[dict], kiel: list[dict], png: Path) -> str:
    """Draw the paths (module docstring) into ``png``; returns the caption."""
    import matplotlib.pyplot as plt

    fig = draw_side_view(paths, kiel)
    png = Path(png)
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return "Crossing side view (not a paper figure): " + side_view_facts(paths, kiel)
