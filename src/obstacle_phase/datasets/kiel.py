"""The Kiel validation recording (BIDS-motion, ``kiel2021-obstacle-bids``) through import -> angles -> segment.

Subject sub-pp003, task ``obstacleHigh``: Qualisys markers at 199.86 Hz, about 7 s of walking over an
obstacle; the right leg leads (its toe passes the obstacle 0.7 s before the left one), so the pipeline's
trailing leg is the left one, as its convention wants. The recording is imported mocap-only (the IMU file's
angular rates are the repeated-ACC export bug: ``io/bids.py``): the sound-ankle height comes from the right
malleolus marker, the knee points are virtual (functional knee centres of the thigh and shank clusters), and
the recording's ``meta.extra`` says both.

What the dataset does not give is stated, not invented: the participant table has ids only, so the leg
length is measured from the markers (:func:`leg_length_mm`); the obstacle's height is measured from its two
markers; its length along the walking direction is not in the data (``obstacle_length_mm`` is the caller's,
recorded as assumed, and unused by ``angles`` and ``segment``); the approach distance is measured
(:func:`approach_distance_mm`).

The Snakemake rules (``workflow/rules/kiel.smk``) exist only when the dataset is in ``data/external``.
"""

from __future__ import annotations

import csv
import logging
import os
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.io.bids import (
    BidsUnitWarning,
    position_factor_mm,
    read_bids_mocap,
    read_bids_motion,
    sidecar_paths,
)
from obstacle_phase.io.importer import TrialInfo, build_recording
from obstacle_phase.io.mcap_format import read_recording, write_recording
from obstacle_phase.io.raw_index import MANIFEST_COLUMNS
from obstacle_phase.kinematics import leg_angles_deg
from obstacle_phase.segmentation import SEGMENT_COLUMNS, detect_cycle

log = logging.getLogger(__name__)

NAME = "kiel2021-obstacle-bids"
SUBJECT = "pp003"
#: the obstacle's length along the walking direction is not in the dataset (two markers sit on its top ends):
#: this assumed value fills the recording's obstacle_length_mm (a bar obstacle), which angles and segment do
#: not use; the recording's ``trial_notes`` say it is assumed
ASSUMED_OBSTACLE_LENGTH_MM = 20.0
#: trial name -> the OMC motion file below the dataset root
TRIALS = {"obstacleHigh": "motion_systemvalidation/sub-pp003/motion/sub-pp003_task-obstacleHigh_tracksys-omc_motion.tsv"}


def omc_files(root: str | os.PathLike, trial: str = "obstacleHigh") -> dict[str, Path]:
    """The three files of one OMC recording: ``motion`` (.tsv), ``channels`` (.tsv), ``sidecar`` (.json)."""
    motion = Path(root) / TRIALS[trial]
    channels, sidecar = sidecar_paths(motion)
    return {"motion": motion, "channels": channels, "sidecar": sidecar}


def leg_length_mm(markers) -> float:
    """Leg length (mm) from canonical markers: per side, the median iliac -> knee plus knee -> malleolus
    distance over the frames (segment lengths do not change with flexion); the mean of both sides."""
    out = []
    for s in ("R", "L"):
        il, kn, ma = (markers.marker(f"{s}_{m}") for m in ("ILIAC", "EPICONDYLE", "MALLEOLUS"))
        out.append(np.nanmedian(np.linalg.norm(kn - il, axis=1)) + np.nanmedian(np.linalg.norm(ma - kn, axis=1)))
    return float(np.mean(out))


def approach_distance_mm(motion, vertical_axis: str, factor_mm: float, toe: str = "lToe",
                         obstacle: tuple[str, str] = ("obst1", "obst2")) -> float:
    """Horizontal distance (mm) from the trailing toe, at its slowest in the second before it crosses (its
    last stance), to the line through the two obstacle markers."""
    vi = "xyz".index(vertical_axis.lstrip("-"))
    h = [i for i in range(3) if i != vi]
    pts = motion.tracked_points("POS")
    for p in (toe, *obstacle):
        if p not in pts:
            raise DataError(f"{motion.path}: tracked point {p}: missing (expected it to measure the approach "
                            "distance)")
    a, b = (np.nanmedian(motion.xyz(o, "POS")[:, h], axis=0) * factor_mm for o in obstacle)
    line = (b - a) / np.linalg.norm(b - a)
    normal = np.array([-line[1], line[0]])
    toe_xy = motion.xyz(toe, "POS")[:, h] * factor_mm
    d = (toe_xy - a) @ normal
    start_side = np.sign(np.nanmedian(d[: max(1, len(d) // 10)]))
    crossed = np.flatnonzero(np.sign(d) == -start_side)
    if not len(crossed):
        raise DataError(f"{motion.path}: tracked point {toe}: never crosses the obstacle line")
    speed = np.linalg.norm(np.gradient(toe_xy, axis=0), axis=1) * motion.rate_hz
    # the toe's last stance before it crosses: its slowest frame in the last second before the crossing
    k0 = max(0, crossed[0] - round(motion.rate_hz))
    window = speed[k0: crossed[0]]
    if not np.isfinite(window).any():
        raise DataError(f"{motion.path}: tracked point {toe}: not visible in the second before it crosses")
    return float(abs(d[k0 + int(np.nanargmin(window))]))


def import_kiel(motion_tsv: str | os.PathLike, recording_out: str | os.PathLike, manifest_out: str | os.PathLike,
                obstacle_length_mm: float = ASSUMED_OBSTACLE_LENGTH_MM, config=None) -> Path:
    """Import the Kiel OMC recording ``motion_tsv`` (``omc_files(root)['motion']``) mocap-only into
    ``recording_out`` (.mcap) and write a one-row manifest (``io/raw_index`` columns) for the ``angles``
    stage. The manifest names the recording ``<subject>/<trial>.mcap`` relative to its own folder (where the
    workflow keeps it; ``kinematics.resolve_recording_path``), so a job may write both to temporary names
    first. Returns ``recording_out``."""
    files = {"motion": Path(motion_tsv)}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", BidsUnitWarning)
        bm = read_bids_mocap(files["motion"], config)
        motion = read_bids_motion(files["motion"])
        factor = position_factor_mm(motion)
    for w in caught[:1]:
        log.warning("%s", w.message)  # the unit correction, once
    if bm.obstacle_markers_height_mm is None:
        raise DataError(f"{files['motion']}: tracked points obst*: missing (expected the obstacle markers)")
    info = TrialInfo(subject=SUBJECT, trial="obstacleHigh",
                     obstacle_height_mm=round(bm.obstacle_markers_height_mm, 1),
                     obstacle_length_mm=float(obstacle_length_mm),
                     obstacle_distance_mm=round(approach_distance_mm(motion, bm.mocap.vertical_axis, factor), 1),
                     lead_limb="right", leg_length_mm=round(leg_length_mm(bm.mocap.markers), 1),
                     notes={"leg_length_mm": "measured from the markers (iliac-knee + knee-malleolus, median)",
                            "obstacle_height_mm": "measured: obstacle markers obst1/obst2",
                            "obstacle_distance_mm": "measured: trailing toe lToe to the obstacle line",
                            "obstacle_length_mm": "not in the dataset: assumed, unused by angles and segment"})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        rec = build_recording(files["motion"], None, info, None, config)
    out = Path(recording_out)
    write_recording(out, rec)
    read_recording(out)  # what was written reads back under the reader's validation
    manifest_out = Path(manifest_out)
    manifest_out.parent.mkdir(parents=True, exist_ok=True)
    row = {"trial_id": rec.meta.trial_id, "subject": SUBJECT, "trial": "obstacleHigh",
           "path": f"{SUBJECT}/obstacleHigh.mcap", "truth_path": "", "obstacle_height_mm": info.obstacle_height_mm,
           "obstacle_length_mm": info.obstacle_length_mm, "obstacle_distance_mm": info.obstacle_distance_mm,
           "status": "ok"}
    row = {k: row[k] for k in MANIFEST_COLUMNS if k in row}
    with open(manifest_out, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=MANIFEST_COLUMNS)
        w.writeheader()
        w.writerow(row)
    log.info("kiel: %s (leg length %.0f mm, obstacle %.0f mm high, approach %.0f mm)", out,
             info.leg_length_mm, info.obstacle_height_mm, info.obstacle_distance_mm)
    return out


def segment_kiel(angles_path: str | os.PathLike, trials_path: str | os.PathLike, cfg, seed: int,
                 segments_out: str | os.PathLike) -> pd.DataFrame:
    """The crossing cycle of each converted trial (``segmentation.detect_cycle``, METHOD section 3), as rows
    of :data:`~obstacle_phase.segmentation.SEGMENT_COLUMNS` with ``split`` = ``real`` (a validation recording,
    in no train/test split); written to ``segments_out`` (parquet)."""
    angles = pd.read_parquet(angles_path)
    trials = pd.read_csv(trials_path, dtype={"subject": str, "trial": str, "trial_id": str})
    rows = []
    for tr in trials[trials["status"] == "ok"].itertuples(index=False):
        g = angles[angles["trial_id"] == tr.trial_id].sort_values("t_s")
        if g.empty:
            raise DataError(f"{angles_path}: trial {tr.trial_id}: no angles (expected it, listed ok in "
                            f"{trials_path})")
        t, th, kn = (g[c].to_numpy(float) for c in ("t_s", "thigh_deg", "knee_deg"))
        c = detect_cycle(t, th, kn, g["ankle_height_mm"].to_numpy(float), cfg, trial_id=tr.trial_id)
        rows.append({
            "trial_id": tr.trial_id, "subject": str(tr.subject), "split": "real", "onset_t_s": c.onset_t_s,
            "end_t_s": c.end_t_s, "pre_start_t_s": c.pre_start_t_s, "ankle_start_t_s": c.ankle_start_t_s,
            "ankle_end_t_s": c.ankle_end_t_s, "swing_duration_s": c.swing_duration_s,
            "onset_knee_deg": float(np.interp(c.onset_t_s, t, kn)), "leg_length_mm": float(tr.leg_length_mm),
            "obstacle_height_mm": tr.obstacle_height_mm, "obstacle_length_mm": tr.obstacle_length_mm,
            "obstacle_distance_mm": tr.obstacle_distance_mm, "mocap_rate_hz": tr.mocap_rate_hz,
            "imu_rate_hz": tr.imu_rate_hz, "source": tr.source, "split_seed": int(seed),
        })
    if not rows:
        raise DataError(f"{trials_path}: no trial converted; expected the Kiel recording")
    seg = pd.DataFrame(rows)[SEGMENT_COLUMNS]
    Path(segments_out).parent.mkdir(parents=True, exist_ok=True)
    seg.to_parquet(segments_out, index=False)
    for r in seg.itertuples(index=False):
        log.info("kiel segment %s: onset %.3f s, end %.3f s (swing %.3f s), pre-angle from %.3f s", r.trial_id,
                 r.onset_t_s, r.end_t_s, r.swing_duration_s, r.pre_start_t_s)
    return seg


# ------------------------------------------------------------------ feet and pelvis over the obstacle
#: a foot is flat on the floor where its heel and toe markers both move slower than this, mm/s
FLAT_FOOT_SPEED_MM_S = 50.0


def floor_slope(feet: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]], rate_hz: float,
                where: str) -> float:
    """The floor's height change per mm along the walk: a straight line fitted to the heel heights where a foot
    is flat (heel and toe both slower than :data:`FLAT_FOOT_SPEED_MM_S`). ``feet``: per foot (forward position
    of the heel (N,), heel height (N,), heel (N, 3), toe (N, 3)), mm. ``where`` names the markers in the error
    raised when the flat frames span less than 500 mm of the walk."""
    s_all, z_all = [], []
    for s, z, heel, toe in feet:
        v = np.maximum(*(np.linalg.norm(np.gradient(p, axis=0), axis=1) * rate_hz for p in (heel, toe)))
        flat = np.isfinite(v) & np.isfinite(z) & (v < FLAT_FOOT_SPEED_MM_S)
        s_all.append(s[flat])
        z_all.append(z[flat])
    s_all, z_all = np.concatenate(s_all), np.concatenate(z_all)
    span = float(np.ptp(s_all)) if len(s_all) else 0.0
    if len(s_all) < 20 or span < 500.0:
        raise DataError(f"{where}: flat-foot frames (heel and toe slower than {FLAT_FOOT_SPEED_MM_S:g} mm/s) span "
                        f"{span:.0f} mm of the walk; expected >= 500 mm to fit the floor's slope")
    return float(np.polyfit(s_all, z_all, 1)[0])


def crossing_kinematics(motion_tsv: str | os.PathLike, config=None,
                        floor_slope_mm_per_mm: float | None = None) -> dict:
    """The Kiel crossing in the obstacle's sagittal frame, for the foot-clearance and pelvis measures of
    :mod:`obstacle_phase.sim.realism`.

    Forward axis ``x`` = the horizontal normal of the line through the two obstacle markers (pointing the
    way the pelvis travels), origin on that line, so the obstacle's near edge is ``x = 0``; ``z`` = the lab's
    vertical with the floor's slope along ``x`` removed (the lab floor falls ~7 mm per m along the walk: a
    straight line fitted to the heel markers' heights where a foot is flat, :data:`FLAT_FOOT_SPEED_MM_S`;
    only its slope is removed, so heights stay in the lab's zero; ``floor_slope_mm_per_mm`` given: that slope
    instead, for a recording without flat-foot frames). Returns ``t_s``; per side ``"R"``/``"L"``:
    ``thigh_deg``, ``knee_deg`` (METHOD section 2, from the canonical markers of
    :func:`obstacle_phase.io.bids.read_bids_mocap`: ASIS, virtual knee, malleolus), ``toe_xz``, ``ankle_xz``,
    ``heel_xz`` (N, 2); ``pelvis_xz`` (the mean of the four ASIS/PSIS markers), ``pelvic_tilt_deg`` (the
    ASIS-PSIS midpoints' line above the horizontal, anterior tilt positive: ASIS below PSIS), the obstacle's
    ``top_mm`` (mean obstacle-marker height) and ``length_mm`` (assumed, :data:`ASSUMED_OBSTACLE_LENGTH_MM`).
    Marker gaps stay NaN. Heights are those of the markers (the toe marker sits on the shoe, not at its sole).
    """
    path = Path(motion_tsv)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)
        motion = read_bids_motion(path)
        factor = position_factor_mm(motion)
        bm = read_bids_mocap(path, config)
    if bm.mocap.vertical_axis != "z":
        raise DataError(f"{path}: vertical axis: expected z up (the Kiel lab), detected {bm.mocap.vertical_axis}")
    need = ("lToe", "rToe", "lHeel", "rHeel", "lAsis", "rAsis", "lPsis", "rPsis", "obst1", "obst2")
    have = motion.tracked_points("POS")
    for p in need:
        if p not in have:
            raise DataError(f"{path}: tracked point {p}: missing (expected it to measure the crossing)")
    pts = {p: motion.xyz(p, "POS") * factor for p in need}
    o1, o2 = (np.nanmedian(pts[p], axis=0) for p in ("obst1", "obst2"))
    line = np.array([o2[0] - o1[0], o2[1] - o1[1]])
    line /= np.linalg.norm(line)
    normal = np.array([line[1], -line[0]])
    pelvis = np.mean([pts[p] for p in ("lAsis", "rAsis", "lPsis", "rPsis")], axis=0)
    ok = np.isfinite(pelvis[:, :2]).all(axis=1)
    travel = pelvis[ok][-1, :2] - pelvis[ok][0, :2]
    if travel @ normal < 0:
        normal = -normal

    def fwd(xyz: np.ndarray) -> np.ndarray:
        return (xyz[:, :2] - o1[:2]) @ normal

    if floor_slope_mm_per_mm is None:
        slope = floor_slope(
            [(fwd(pts[f"{s}Heel"]), pts[f"{s}Heel"][:, 2], pts[f"{s}Heel"], pts[f"{s}Toe"]) for s in "lr"],
            motion.rate_hz, f"{path}: tracked points lHeel/rHeel")
    else:
        slope = float(floor_slope_mm_per_mm)

    def xz(xyz: np.ndarray) -> np.ndarray:
        s = fwd(xyz)
        return np.stack([s, xyz[:, 2] - slope * s], axis=1)

    mk = bm.mocap.markers
    out = {"t_s": motion.t_s, "top_mm": float(0.5 * (o1[2] + o2[2])), "length_mm": ASSUMED_OBSTACLE_LENGTH_MM,
           "floor_slope_mm_per_mm": slope, "rate_hz": float(motion.rate_hz), "pelvis_xz": xz(pelvis)}
    fwd3 = np.array([normal[0], normal[1], 0.0])
    up = np.array([0.0, 0.0, 1.0])
    for side, s in (("R", "r"), ("L", "l")):
        thigh, knee = leg_angles_deg(mk.marker(f"{side}_ILIAC"), mk.marker(f"{side}_EPICONDYLE"),
                                     mk.marker(f"{side}_MALLEOLUS"), fwd3, up)
        out[side] = {"thigh_deg": thigh, "knee_deg": knee, "toe_xz": xz(pts[f"{s}Toe"]),
                     "heel_xz": xz(pts[f"{s}Heel"]), "ankle_xz": xz(mk.marker(f"{side}_MALLEOLUS"))}
    asis = 0.5 * (pts["lAsis"] + pts["rAsis"])
    psis = 0.5 * (pts["lPsis"] + pts["rPsis"])
    d = asis - psis
    out["pelvic_tilt_deg"] = np.degrees(np.arctan2(-d[:, 2], d[:, :2] @ normal))
    return out
