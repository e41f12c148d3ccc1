"""How closely the synthetic crossing swings resemble real ones (issue 10, section 3).

Real population: the Xu 2025 crossings (:func:`obstacle_phase.datasets.xu.load_xu_swings`) at each obstacle
height, both limbs pooled. Xu does not say which limb led, its knee-peak timing does not separate two
groups (see :mod:`obstacle_phase.datasets.xu`) and the Awinda laps' role labels are too few to assign them
(:data:`REAL_POPULATION`), so the same pooled population stands for both synthetic roles, trailing and
leading; the table says so in ``real_population``. Subjects AB07 and AB08 are held out of every
calibration decision (:data:`HELD_OUT_SUBJECTS`): rows are given for the calibration subjects, the held-out
ones and all of them (``subjects`` column).

The swing compared is METHOD.md section 3's target segment on both sides: from the thigh (hip) minimum before
the limb swings forward to the knee minimum at landing, resampled to :data:`SWING_POINTS` points (share of the
swing 0..1). Synthetic swings come from the generator's noise-free kinematics with the obstacle height fixed
at each compared height (the other draws as configured).

Measures, per (height, role, subjects) and joint (``knee``, ``thigh``), with their targets:

- ``mean_curve_rmse_deg``: RMSE between the synthetic and real mean curves; the thigh after removing a
  constant offset (the mean difference: Xu's hip angle is relative to the pelvis, the synthetic thigh angle to the
  vertical). Target: knee <= 5 deg, thigh <= 4 deg.
- ``peak_share``: median over trials of the peak's timing as a share of the swing. Target: within 0.03.
- ``peak_deg``: median peak value (thigh: above the swing's starting value, the offset-free quantity).
  Target: within the joint's RMSE target (5 / 4 deg) of the real median.
- ``sd_ratio``: between-trial SD envelope (mean over the swing of the pointwise SD; thigh curves minus each
  trial's mean, removing the per-trial pelvis offset) synthetic / real. Target: 0.7-1.4.
- ``early_rise_deg`` (thigh only): rise of the mean curve over the first :data:`EARLY_SHARE` of the swing, the
  plateau check. Target: at least half the real rise.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd

from obstacle_phase.rng import stage_rng
from obstacle_phase.synth.config import SynthConfig

SWING_POINTS = 101
HEIGHTS_MM = (150, 225, 300)
ROLES = ("trailing", "leading")
HELD_OUT_SUBJECTS = ("AB07", "AB08")
EARLY_SHARE = 0.10
RMSE_TARGET_DEG = {"knee": 5.0, "thigh": 4.0}
PEAK_SHARE_TOL = 0.03
SD_RATIO_RANGE = (0.7, 1.4)
#: synthetic trials per subject and height. With 12 (24 per height) the median knee peak of the synthetic
#: sample had a sampling SD of about 1.8 deg (knee peak SD ~7 deg), a third of its 5 deg tolerance: at 225 mm
#: it drew +5.8 deg where 120 trials per height give +1.1 (docs/realism.md). 60 (120 per height, the real
#: calibration sample is 225 per height) brings that SD below 1 deg.
SYNTH_TRIALS_PER_SUBJECT = 60
REAL_POPULATION = ("Xu 2025 crossings at this height, both limbs pooled, for both roles: chosen from the data, "
                   "which do not separate the roles (within a subject and height the two limbs' mean knee-peak "
                   "timing differs by 0.016 of the swing, SD within a limb 0.017, unimodal; peaks by 5 deg); the "
                   "Awinda laps' leading and trailing swings (one subject, 5 + 6 crossings, roles from the leg "
                   "order) differ by 6 / 5 deg mean-curve RMSE (knee / thigh) on another segmentation, too few "
                   "and too different to assign Xu limbs to roles")

TABLE_COLUMNS = ["height_mm", "role", "subjects", "joint", "measure", "real", "synthetic", "value", "target",
                 "holds", "n_real", "n_synthetic", "real_population"]


def resample_swing(curve: np.ndarray, start: float, end: float, n: int = SWING_POINTS) -> np.ndarray:
    """``curve`` between (fractional) indices ``start`` and ``end``, linearly resampled to ``n`` points."""
    x = np.linspace(start, end, n)
    return np.interp(x, np.arange(len(curve)), curve)


def real_swings(table: pd.DataFrame, height_mm: int, subjects: Iterable[str] | None = None) -> dict:
    """Swing curves of the Xu table at one height: ``{"thigh": (n, 101), "knee": (n, 101)}`` in degrees."""
    rows = table[table.height_mm == height_mm]
    if subjects is not None:
        rows = rows[rows.subject.isin(list(subjects))]
    thigh = [resample_swing(r.hip_deg, r.swing_start_idx, r.swing_end_idx) for r in rows.itertuples()]
    knee = [resample_swing(r.knee_deg, r.swing_start_idx, r.swing_end_idx) for r in rows.itertuples()]
    return {"thigh": np.array(thigh).reshape(-1, SWING_POINTS),
            "knee": np.array(knee).reshape(-1, SWING_POINTS)}


def _segment(t: np.ndarray, thigh: np.ndarray, knee: np.ndarray, t_from: float, t_thigh_peak: float,
             t_knee_peak: float) -> tuple[float, float]:
    """(thigh-minimum time, next knee-minimum time): the target segment of METHOD section 3."""
    win = (t >= t_from) & (t <= t_thigh_peak)
    t0 = float(t[win][np.argmin(thigh[win])])
    i_pk = int(np.searchsorted(t, t_knee_peak))
    rising = np.flatnonzero(np.diff(knee[i_pk:]) >= 0)
    i1 = i_pk + (int(rising[0]) if rising.size else len(t) - 1 - i_pk)
    return t0, float(t[i1])


def synthetic_swings(cfg: SynthConfig, subjects: Sequence, height_mm: float, n_per_subject: int,
                     seed: int) -> dict:
    """Noise-free synthetic swings at one obstacle height: ``{role: {"thigh": (n, 101), "knee": (n, 101)}}``.

    Trailing = the left (trailing) leg's target segment as the workflow segments it; leading = the same
    definition on the right leg around its crossing swing. Trial ``i`` of subject ``s`` draws from
    ``stage_rng(seed, "realism", s.id, height_mm, i)``.
    """
    from obstacle_phase.synth.generator import simulate

    cfg = dataclasses.replace(cfg, obstacle_height_mm_min=float(height_mm),
                              obstacle_height_mm_max=float(height_mm))
    out = {role: {"thigh": [], "knee": []} for role in ROLES}
    for subject in subjects:
        for i in range(n_per_subject):
            sim = simulate(subject, cfg, stage_rng(seed, "realism", subject.id, int(height_mm), i))
            t = sim["t_s"]
            swings = {s.kind: s for s in sim["plan"]["swings"]}
            for role, leg, kind, t_from in (("trailing", "L", "trail", swings["lead"].t_land_s),
                                            ("leading", "R", "lead", swings["approach"].t_land_s)):
                th = np.rad2deg(sim["legs"][leg]["theta"])
                ka = np.rad2deg(sim["legs"][leg]["kappa"])
                summ = sim["summary"][kind]
                t0, t1 = _segment(t, th, ka, t_from, summ["t_thigh_peak_s"], summ["t_knee_peak_s"])
                i0, i1 = t0 / cfg.sim_dt_s, t1 / cfg.sim_dt_s
                out[role]["thigh"].append(resample_swing(th, i0, i1))
                out[role]["knee"].append(resample_swing(ka, i0, i1))
    return {role: {j: np.array(v) for j, v in d.items()} for role, d in out.items()}


def _peak(curves: np.ndarray, joint: str) -> tuple[float, float]:
    """Median peak value (thigh: above its starting value) and median peak share over trials."""
    idx = np.argmax(curves, axis=1)
    val = curves[np.arange(len(curves)), idx]
    if joint == "thigh":
        val = val - curves[:, 0]
    return float(np.median(val)), float(np.median(idx / (curves.shape[1] - 1)))


def _sd_envelope(curves: np.ndarray, joint: str) -> float:
    if joint == "thigh":
        curves = curves - curves.mean(axis=1, keepdims=True)
    return float(np.mean(np.std(curves, axis=0, ddof=1)))


def compare(real: dict, synth: dict) -> list[dict]:
    """Measures of one synthetic population against one real one (see the module docstring)."""
    rows = []
    for joint in ("knee", "thigh"):
        r, s = real[joint], synth[joint]
        rm, sm = r.mean(axis=0), s.mean(axis=0)
        diff = sm - rm
        if joint == "thigh":
            diff = diff - diff.mean()
        rmse = float(np.sqrt(np.mean(diff**2)))
        tol = RMSE_TARGET_DEG[joint]
        rows.append({"joint": joint, "measure": "mean_curve_rmse_deg", "real": np.nan, "synthetic": np.nan,
                     "value": rmse, "target": f"<= {tol:g}", "holds": rmse <= tol})
        (rp, rt), (sp, st) = _peak(r, joint), _peak(s, joint)
        rows.append({"joint": joint, "measure": "peak_deg", "real": rp, "synthetic": sp, "value": sp - rp,
                         "target": f"|synthetic - real| <= {tol:g}", "holds": abs(sp - rp) <= tol})
        rows.append({"joint": joint, "measure": "peak_share", "real": rt, "synthetic": st, "value": st - rt,
                     "target": f"|synthetic - real| <= {PEAK_SHARE_TOL:g}",
                     "holds": abs(st - rt) <= PEAK_SHARE_TOL + 1e-9})  # shares on a 0.01 grid
        rsd, ssd = _sd_envelope(r, joint), _sd_envelope(s, joint)
        ratio = ssd / rsd
        lo, hi = SD_RATIO_RANGE
        rows.append({"joint": joint, "measure": "sd_ratio", "real": rsd, "synthetic": ssd, "value": ratio,
                         "target": f"{lo:g}-{hi:g}", "holds": lo <= ratio <= hi})
        if joint == "thigh":
            k = round(EARLY_SHARE * (SWING_POINTS - 1))
            rr, sr = float(rm[k] - rm[0]), float(sm[k] - sm[0])
            rows.append({"joint": joint, "measure": "early_rise_deg", "real": rr, "synthetic": sr,
                         "value": sr / rr, "target": ">= 0.5 x real", "holds": sr >= 0.5 * rr})
    return rows


def subject_groups(subjects: Sequence[str]) -> dict[str, list[str]]:
    """``{"calibration": [...], "held_out": [...], "all": [...]}`` of the subjects present."""
    subjects = sorted(subjects)
    return {"calibration": [s for s in subjects if s not in HELD_OUT_SUBJECTS],
            "held_out": [s for s in subjects if s in HELD_OUT_SUBJECTS],
            "all": list(subjects)}


def realism_table(xu: pd.DataFrame, cfg: SynthConfig, subjects: Sequence, seed: int,
                  n_per_subject: int = SYNTH_TRIALS_PER_SUBJECT, heights_mm: Sequence[int] = HEIGHTS_MM,
                  progress=None) -> tuple[pd.DataFrame, dict]:
    """The realism table (:data:`TABLE_COLUMNS`) and the curves behind it (``{height: {"real": {group: ...},
    "synthetic": {role: ...}}}``) for the figure."""
    groups = {k: v for k, v in subject_groups(xu.subject.unique()).items() if v}
    rows, curves = [], {}
    for h in heights_mm:
        synth = synthetic_swings(cfg, subjects, h, n_per_subject, seed)
        curves[h] = {"synthetic": synth, "real": {}}
        for group, members in groups.items():
            real = real_swings(xu, h, members)
            if len(real["knee"]) < 2:
                continue
            curves[h]["real"][group] = real
            for role in ROLES:
                for row in compare(real, synth[role]):
                    rows.append(dict(height_mm=int(h), role=role, subjects=f"{group} ({','.join(members)})",
                                     n_real=len(real["knee"]), n_synthetic=len(synth[role]["knee"]),
                                     real_population=REAL_POPULATION, **row))
        if progress is not None:
            progress(h)
    return pd.DataFrame(rows, columns=TABLE_COLUMNS), curves


# --------------------------------------------------------------------------- swing durations (Awinda, Kiel)

#: the duration rows pool every obstacle height (``height_mm`` 0): the Awinda laps' heights (H1-H3) are not
#: aligned to the crossings, Kiel has one obstacle, the synthetic heights are drawn as configured
DURATION_HEIGHT_MM = 0
#: the CV ratio's target, as the SD envelope ratio's
DURATION_CV_RATIO_RANGE = SD_RATIO_RANGE
#: the mean's tolerance, in standard errors of the real mean
DURATION_MEAN_TOL_SE = 2.0
#: a single real swing (Kiel) holds when it is within this many synthetic between-trial SDs of the synthetic
#: mean (a plausible draw of the synthetic population: about its central 95 %)
SINGLE_TRIAL_TOL_SD = 2.0
DURATION_POPULATION = ("Awinda laps (awinda-obstacle-laps, Data/Awinda IMUs/Test 4: one subject, 40 Hz, heights "
                       "H1-H3 pooled): every high crossing swing found by "
                       "obstacle_phase.sim.real.detect_awinda_crossings (thigh minimum to knee minimum, as the Xu "
                       "segment), both legs pooled, against the synthetic LEADING swing only: in these laps one "
                       "leg steps high per obstacle and the other leg's next swing is a level-walking one "
                       "(awinda_swings: thigh peak 34 deg, knee 63 deg, 0.61 s, as the level swings), so the laps "
                       "hold no trailing crossing swing; nothing held out (11 crossings)")
KIEL_POPULATION = ("Kiel recording (kiel2021-obstacle-bids, sub-pp003 obstacleHigh, Qualisys 200 Hz, one "
                   "crossing of a 205 mm obstacle, right leg leading): each leg's crossing swing (thigh minimum "
                   "to knee minimum, marker angles crest-knee-malleolus) and the pelvis (iliac markers) forward "
                   "speed during it; one trial: the target is the synthetic population's mean +- "
                   f"{SINGLE_TRIAL_TOL_SD:g} SD")


def synthetic_timing(cfg: SynthConfig, subjects: Sequence, n_per_subject: int, seed: int) -> pd.DataFrame:
    """Synthetic swing timing, one row per trial: ``{trailing,leading}_duration_s`` (target segment: thigh
    minimum to knee minimum, s) and ``{trailing,leading}_pelvis_speed_mps`` (mean forward pelvis speed over
    that segment), obstacle heights drawn as configured. Trial ``i`` of subject ``s`` draws from
    ``stage_rng(seed, "realism", "duration", s.id, i)``."""
    from obstacle_phase.synth.generator import simulate

    rows = []
    for subject in subjects:
        for i in range(n_per_subject):
            sim = simulate(subject, cfg, stage_rng(seed, "realism", "duration", subject.id, i))
            t = sim["t_s"]
            px_mps = np.gradient(sim["pelvis_xz"][:, 0], t) / 1000.0
            swings = {s.kind: s for s in sim["plan"]["swings"]}
            row = {"subject": str(subject.id), "trial": i}
            for role, leg, kind, t_from in (("trailing", "L", "trail", swings["lead"].t_land_s),
                                            ("leading", "R", "lead", swings["approach"].t_land_s)):
                summ = sim["summary"][kind]
                t0, t1 = _segment(t, np.rad2deg(sim["legs"][leg]["theta"]), np.rad2deg(sim["legs"][leg]["kappa"]),
                                  t_from, summ["t_thigh_peak_s"], summ["t_knee_peak_s"])
                on = (t >= t0) & (t <= t1)
                row[f"{role}_duration_s"] = t1 - t0
                row[f"{role}_pelvis_speed_mps"] = float(px_mps[on].mean())
            rows.append(row)
    return pd.DataFrame(rows)


def awinda_swings(angles: pd.DataFrame, real_cfg) -> pd.DataFrame:
    """Every swing of both legs in the Awinda ``angles`` (:func:`obstacle_phase.io.awinda.sagittal_angles`),
    bounded as :func:`obstacle_phase.sim.real.detect_awinda_crossings` bounds crossings (thigh peaks of
    prominence 10 deg; onset = thigh minimum in the ``awinda_window_s`` before, end = first knee minimum after
    the knee peak): columns ``leg``, ``onset_t_s``, ``end_t_s``, ``duration_s``, ``thigh_peak_deg``,
    ``knee_peak_deg``, ``crossing`` (thigh and knee peaks in the crossing bands of ``real_cfg``) and
    ``after_crossing`` (the first swing of the other leg after a crossing swing: where a two-limb crossing's
    trailing swing would be)."""
    from obstacle_phase.sim.real import _first_minimum, _peaks

    t = angles["t_s"].to_numpy(float)
    rate = round(1.0 / float(np.median(np.diff(t))), 6)
    w = round(real_cfg.awinda_window_s * rate)
    rows = []
    for leg in ("left", "right"):
        th = angles[f"{leg}_thigh_deg"].to_numpy(float)
        kn = angles[f"{leg}_knee_deg"].to_numpy(float)
        for p in _peaks(th, rate, 10.0):
            lo = max(0, p - w)
            k_lo, k_hi = max(0, p - w // 2), min(len(t) - 1, p + w // 4)
            k_peak = k_lo + int(np.argmax(kn[k_lo:k_hi + 1]))
            end = _first_minimum(kn, k_peak, min(len(t) - 1, k_peak + w))
            onset = lo + int(np.argmin(th[lo:p + 1]))
            rows.append({"leg": leg, "onset_t_s": float(t[onset]), "peak_t_s": float(t[p]),
                         "end_t_s": float(t[end]), "duration_s": float(t[end] - t[onset]),
                         "thigh_peak_deg": float(th[p]), "knee_peak_deg": float(kn[k_peak]),
                         "crossing": bool(real_cfg.awinda_thigh_peak_min_deg <= th[p]
                                          <= real_cfg.awinda_thigh_peak_max_deg
                                          and kn[k_peak] >= real_cfg.awinda_knee_peak_min_deg)})
    df = pd.DataFrame(rows).sort_values("peak_t_s").reset_index(drop=True)
    after = np.zeros(len(df), bool)
    for i in np.flatnonzero(df["crossing"].to_numpy()):
        later = np.flatnonzero((df.index > i) & (df["leg"] != df.at[i, "leg"]))
        if later.size:
            after[later[0]] = True
    df["after_crossing"] = after
    return df


def awinda_durations(angles: pd.DataFrame, real_cfg) -> np.ndarray:
    """Durations (s) of the Awinda crossing swings in ``angles``, found as the real-crossing experiment finds
    them (:func:`obstacle_phase.sim.real.detect_awinda_crossings`), both legs pooled (see
    :data:`DURATION_POPULATION` for why they stand for the leading swing only)."""
    from obstacle_phase.sim.real import detect_awinda_crossings

    return np.array([c.end_t_s - c.onset_t_s for c in detect_awinda_crossings(angles, real_cfg)])


def kiel_swings(motion_tsv, window_s: float = 0.8, smoothing_s: float = 0.05) -> dict:
    """Each leg's crossing swing in the Kiel OMC recording ``motion_tsv``
    (:func:`obstacle_phase.datasets.kiel.omc_files`'s ``motion``): ``{role: {"leg", "onset_t_s", "end_t_s",
    "duration_s", "pelvis_speed_mps", "knee_peak_deg"}}``, roles ``trailing`` / ``leading``.

    Angles: METHOD section 2's marker angles of the canonical markers (:func:`obstacle_phase.io.bids.
    read_bids_mocap`: iliac crest, virtual knee, malleolus; occluded virtual-knee frames interpolated
    linearly), smoothed for detection over ``smoothing_s``. A leg's crossing swing is its thigh peak
    (prominence 10 deg) with the highest knee flexion within half ``window_s`` before to a quarter after it;
    onset = the thigh minimum in the ``window_s`` before the peak, end = the first knee minimum (prominence 3
    deg) after the knee peak (the Xu / Awinda segment). The leg whose crossing swing comes first leads.
    Pelvis speed: the mean iliac markers' forward velocity, averaged over the swing.
    """
    import warnings

    from obstacle_phase.errors import DataError
    from obstacle_phase.io.bids import BidsUnitWarning, read_bids_mocap
    from obstacle_phase.kinematics import leg_angles_deg, parse_vertical_axis, sagittal_frame
    from obstacle_phase.segmentation import smooth_for_detection
    from obstacle_phase.sim.real import _first_minimum, _peaks

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)  # the m-that-is-mm correction, reported by import
        bm = read_bids_mocap(motion_tsv)
    mk, rate = bm.mocap.markers, float(bm.mocap.rate_hz)
    t = np.asarray(mk.t_s, float)

    def filled(name: str) -> np.ndarray:
        xyz = np.array(mk.marker(name), float)
        ok = np.isfinite(xyz).all(axis=1)
        if ok.sum() < 2:
            raise DataError(f"{motion_tsv}: marker {name}: expected it visible in the recording")
        for c in range(3):
            xyz[~ok, c] = np.interp(t[~ok], t[ok], xyz[ok, c])
        return xyz

    pelvis = 0.5 * (filled("L_ILIAC") + filled("R_ILIAC"))
    fwd, up = sagittal_frame(pelvis, filled("R_MALLEOLUS"), parse_vertical_axis(bm.mocap.vertical_axis), 200.0,
                             trial_id=str(motion_tsv))
    speed = np.gradient(smooth_for_detection(pelvis @ fwd, rate, smoothing_s), t) / 1000.0
    w = round(window_s * rate)
    found = {}
    for s in ("L", "R"):
        thigh, knee = leg_angles_deg(filled(f"{s}_ILIAC"), filled(f"{s}_EPICONDYLE"), filled(f"{s}_MALLEOLUS"),
                                     fwd, up)
        th, kn = smooth_for_detection(thigh, rate, smoothing_s), smooth_for_detection(knee, rate, smoothing_s)
        best = None
        for p in _peaks(th, rate, 10.0):
            k_lo, k_hi = max(0, p - w // 2), min(len(t) - 1, p + w // 4)
            k_peak = k_lo + int(np.argmax(kn[k_lo:k_hi + 1]))
            if best is None or kn[k_peak] > kn[best[1]]:
                best = (p, k_peak)
        if best is None:
            raise DataError(f"{motion_tsv}: marker angles of leg {s}: expected a swing (thigh peak)")
        p, k_peak = best
        lo = max(0, p - w)
        onset = lo + int(np.argmin(th[lo:p + 1]))
        end = _first_minimum(kn, k_peak, min(len(t) - 1, k_peak + w))
        found[s] = {"leg": s, "onset_t_s": float(t[onset]), "end_t_s": float(t[end]),
                    "duration_s": float(t[end] - t[onset]),
                    "pelvis_speed_mps": float(speed[onset:end + 1].mean()), "knee_peak_deg": float(kn[k_peak])}
    lead = min(found, key=lambda s: found[s]["onset_t_s"])
    return {"leading": found[lead], "trailing": found["R" if lead == "L" else "L"]}


def duration_rows(real: np.ndarray, synth: dict, subjects: str) -> pd.DataFrame:
    """Rows (:data:`TABLE_COLUMNS`) comparing the Awinda crossing swings' durations (``real``, s) with the
    synthetic LEADING swing's (``synth[role]``, s; see :data:`DURATION_POPULATION`): ``swing_duration_mean_s``
    (target: within :data:`DURATION_MEAN_TOL_SE` standard errors of the real mean) and ``swing_duration_cv``
    (synthetic / real coefficient of variation between trials, target :data:`DURATION_CV_RATIO_RANGE`)."""
    rows = []
    r, s = np.asarray(real, float), np.asarray(synth["leading"], float)
    if len(r) < 2 or len(s) < 2:
        return pd.DataFrame(rows, columns=TABLE_COLUMNS)
    tol = DURATION_MEAN_TOL_SE * r.std(ddof=1) / np.sqrt(len(r))
    base = {"height_mm": DURATION_HEIGHT_MM, "role": "leading", "subjects": subjects, "joint": "swing",
            "n_real": len(r), "n_synthetic": len(s), "real_population": DURATION_POPULATION}
    diff = float(s.mean() - r.mean())
    rows.append(base | {"measure": "swing_duration_mean_s", "real": float(r.mean()), "synthetic": float(s.mean()),
                        "value": diff, "target": f"|synthetic - real| <= {tol:.3f} ({DURATION_MEAN_TOL_SE:g} SE)",
                        "holds": abs(diff) <= tol})
    rcv, scv = r.std(ddof=1) / r.mean(), s.std(ddof=1) / s.mean()
    lo, hi = DURATION_CV_RATIO_RANGE
    rows.append(base | {"measure": "swing_duration_cv", "real": float(rcv), "synthetic": float(scv),
                        "value": float(scv / rcv), "target": f"{lo:g}-{hi:g} x real",
                        "holds": lo <= scv / rcv <= hi})
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


def kiel_rows(real: dict, timing: pd.DataFrame, subjects: str) -> pd.DataFrame:
    """Rows (:data:`TABLE_COLUMNS`) placing the one Kiel crossing (:func:`kiel_swings`) in the synthetic
    population (:func:`synthetic_timing`): per role ``swing_duration_s``, and (role ``trailing``)
    ``trail_lead_duration_ratio`` and ``pelvis_speed_trail_over_lead`` (the pelvis' mean forward speed during
    the trailing swing over that during the lead swing); each holds when the real value is within
    :data:`SINGLE_TRIAL_TOL_SD` synthetic SDs of the synthetic mean (``value``: that distance in SDs)."""
    pairs = [(role, "swing_duration_s", real[role]["duration_s"], timing[f"{role}_duration_s"]) for role in ROLES]
    pairs.append(("trailing", "trail_lead_duration_ratio",
                  real["trailing"]["duration_s"] / real["leading"]["duration_s"],
                  timing["trailing_duration_s"] / timing["leading_duration_s"]))
    # does the pelvis slow while the trailing leg crosses? (relative: the absolute speeds are the published
    # crossing speeds' for the synthetic subjects, the Kiel subject's own for Kiel)
    pairs.append(("trailing", "pelvis_speed_trail_over_lead",
                  real["trailing"]["pelvis_speed_mps"] / real["leading"]["pelvis_speed_mps"],
                  timing["trailing_pelvis_speed_mps"] / timing["leading_pelvis_speed_mps"]))
    rows = []
    for role, measure, r, s in pairs:
        s = np.asarray(s, float)
        z = float((r - s.mean()) / s.std(ddof=1))
        rows.append({"height_mm": DURATION_HEIGHT_MM, "role": role, "subjects": subjects, "joint": "swing",
                     "measure": measure, "real": float(r), "synthetic": float(s.mean()), "value": z,
                     "target": f"|real - synthetic mean| <= {SINGLE_TRIAL_TOL_SD:g} synthetic SD",
                     "holds": abs(z) <= SINGLE_TRIAL_TOL_SD, "n_real": 1, "n_synthetic": len(s),
                     "real_population": KIEL_POPULATION})
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)
