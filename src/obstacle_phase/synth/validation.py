"""How closely the synthetic crossing swings resemble real ones.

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
#: it drew +5.8 deg where 120 trials per height give +1.1 (docs/notes/realism.md). 60 (120 per height, the real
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


def _swing_curves(job) -> dict:
    """One noise-free trial's trailing and leading target segments (a worker's job of :func:`synthetic_swings`)."""
    from obstacle_phase.synth.draws import clearing_sim

    subject, cfg, seed, height_mm, i = job
    sim = clearing_sim(subject, cfg, seed, "realism", subject.id, height_mm, i)
    t = sim["t_s"]
    swings = {s.kind: s for s in sim["plan"]["swings"]}
    out = {}
    for role, leg, kind, t_from in (("trailing", "L", "trail", swings["lead"].t_land_s),
                                    ("leading", "R", "lead", swings["approach"].t_land_s)):
        # Xu's hip angle is relative to the pelvis: the model's is its thigh angle less the pelvic tilt
        th = np.rad2deg(sim["legs"][leg]["theta"] - sim.get("pelvic_tilt_rad", 0.0))
        ka = np.rad2deg(sim["legs"][leg]["kappa"])
        summ = sim["summary"][kind]
        t0, t1 = _segment(t, th, ka, t_from, summ["t_thigh_peak_s"], summ["t_knee_peak_s"])
        i0, i1 = t0 / cfg.sim_dt_s, t1 / cfg.sim_dt_s
        out[role] = (resample_swing(th, i0, i1), resample_swing(ka, i0, i1))
    return out


def synthetic_swings(cfg: SynthConfig, subjects: Sequence, height_mm: float, n_per_subject: int,
                     seed: int, workers: int = 1) -> dict:
    """Noise-free synthetic swings at one obstacle height: ``{role: {"thigh": (n, 101), "knee": (n, 101)}}``.

    Trailing = the left (trailing) leg's target segment as the workflow segments it; leading = the same
    definition on the right leg around its crossing swing. Trial ``i`` of subject ``s`` draws from
    ``stage_rng(seed, "realism", s.id, height_mm, i)`` (a draw the clearance solve refuses: drawn again,
    :func:`obstacle_phase.synth.draws.clearing_draw`); ``workers`` processes draw them (the same curves).
    """
    from obstacle_phase.synth.draws import map_draws

    cfg = dataclasses.replace(cfg, obstacle_height_mm_min=float(height_mm),
                              obstacle_height_mm_max=float(height_mm))
    jobs = [(subject, cfg, seed, int(height_mm), i) for subject in subjects for i in range(n_per_subject)]
    done = map_draws(_swing_curves, jobs, workers)
    return {role: {"thigh": np.array([d[role][0] for d in done]), "knee": np.array([d[role][1] for d in done])}
            for role in ROLES}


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
                  progress=None, workers: int = 1) -> tuple[pd.DataFrame, dict]:
    """The realism table (:data:`TABLE_COLUMNS`) and the curves behind it (``{height: {"real": {group: ...},
    "synthetic": {role: ...}}}``) for the figure (the synthetic trials drawn in ``workers`` processes)."""
    groups = {k: v for k, v in subject_groups(xu.subject.unique()).items() if v}
    rows, curves = [], {}
    for h in heights_mm:
        synth = synthetic_swings(cfg, subjects, h, n_per_subject, seed, workers)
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
                   "speed during it, feet events from the toe and heel markers; one trial: the target is the "
                   f"synthetic population's mean +- {SINGLE_TRIAL_TOL_SD:g} SD. Kiel walks through the crossing, a "
                   "synthetic trial stops one step after it (the pelvis speed ratio compares the two protocols)")


def _timing_row(job) -> dict:
    """One trial's row of :func:`synthetic_timing` (a worker's job)."""
    from obstacle_phase.synth.draws import clearing_sim

    subject, cfg, seed, i = job
    return _timing_of(clearing_sim(subject, cfg, seed, "realism", "duration", subject.id, i), subject, i)


def _timing_of(sim: dict, subject, i: int) -> dict:
    """:func:`synthetic_timing`'s row of one trial's kinematics."""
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
        # the foot's own events: it leaves at t_off, lands flat at t_land (the model has no heel strike)
        row[f"{role}_airborne_s"] = swings[kind].t_land_s - swings[kind].t_off_s
        for event, t_e in (("toe_off", swings[kind].t_off_s), ("landing", swings[kind].t_land_s)):
            row[f"{role}_knee_{event}_deg"] = float(np.rad2deg(np.interp(t_e, t, sim["legs"][leg]["kappa"])))
    row["double_support_s"] = swings["trail"].t_off_s - swings["lead"].t_land_s
    return row


def synthetic_timing(cfg: SynthConfig, subjects: Sequence, n_per_subject: int, seed: int,
                     workers: int = 1) -> pd.DataFrame:
    """Synthetic swing timing, one row per trial: ``{trailing,leading}_duration_s`` (target segment: thigh
    minimum to knee minimum, s), ``{trailing,leading}_pelvis_speed_mps`` (mean forward pelvis speed over
    that segment), ``{trailing,leading}_airborne_s`` (the foot's toe-off to its landing),
    ``{trailing,leading}_knee_{toe_off,landing}_deg`` and ``double_support_s`` (lead landing to trailing
    toe-off), obstacle heights drawn as configured. Trial ``i`` of subject ``s`` draws from
    ``stage_rng(seed, "realism", "duration", s.id, i)`` (a refused draw drawn again), in ``workers`` processes."""
    from obstacle_phase.synth.draws import map_draws

    jobs = [(subject, cfg, seed, i) for subject in subjects for i in range(n_per_subject)]
    return pd.DataFrame(map_draws(_timing_row, jobs, workers))


def awinda_durations(angles: pd.DataFrame, real_cfg) -> np.ndarray:
    """Durations (s) of the Awinda crossing swings in ``angles``, found as the real-crossing experiment finds
    them (:func:`obstacle_phase.swings.detect_awinda_crossings`), both legs pooled (see
    :data:`DURATION_POPULATION` for why they stand for the leading swing only)."""
    from obstacle_phase.swings import detect_awinda_crossings

    return np.array([c.end_t_s - c.onset_t_s for c in detect_awinda_crossings(angles, real_cfg)])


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
    population (:func:`synthetic_timing`): per role ``swing_duration_s`` (the target segment) and
    ``airborne_s`` (toe-off to heel strike; synthetic: to the flat landing), and (role ``trailing``)
    ``double_support_s`` (lead heel strike to trailing toe-off), ``trail_lead_duration_ratio`` and
    ``pelvis_speed_trail_over_lead`` (the pelvis' mean forward speed during the trailing swing over that during
    the lead swing); each holds when the real value is within
    :data:`SINGLE_TRIAL_TOL_SD` synthetic SDs of the synthetic mean (``value``: that distance in SDs)."""
    pairs = [(role, "swing_duration_s", real[role]["duration_s"], timing[f"{role}_duration_s"]) for role in ROLES]
    pairs += [(role, "airborne_s", real[role]["heel_strike_t_s"] - real[role]["toe_off_t_s"],
               timing[f"{role}_airborne_s"]) for role in ROLES]
    pairs.append(("trailing", "double_support_s",
                  real["trailing"]["toe_off_t_s"] - real["leading"]["heel_strike_t_s"], timing["double_support_s"]))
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


# ------------------------------------------------------------- feet and pelvis over the obstacle (Kiel recording)

#: the segment's thigh and knee peaks are searched this far (s) either side of the toe passing the near edge
CROSSING_PEAK_WINDOW_S = 0.6
#: the joint angles are smoothed by a Gaussian of this SD (s) to find the segment's ends (a marker-noise blip
#: must not end the walk from a peak to its minimum early); the measures use the unsmoothed curves
SEGMENT_SMOOTHING_S = 0.01
FOOT_ROLES = ("leading", "trailing")
#: the standing pelvis height is its median over the recording's first seconds (both the Kiel subject and
#: the synthetic trials stand at least 1 s before walking)
STANDING_S = 0.5
#: the loading response's knee flexion is its maximum within this of the landing (the knee minimum), s
LOADING_WINDOW_S = 0.3
#: published bands (generator docstring): toe clearance, Sci Rep 2022 (older adults: lead 148/169/184, trailing
#: 129/134/149 mm at obstacles of 10/20/30 % of leg length); minimum malleolus-obstacle distance, J Sports Sci
#: Med 2014;13:724 (lead 16-17 cm, trailing 8-11 cm)
PUBLISHED_TOE_CLEARANCE_MM = {"leading": (148.0, 184.0), "trailing": (129.0, 149.0)}
PUBLISHED_MALLEOLUS_MM = {"leading": (160.0, 170.0), "trailing": (80.0, 110.0)}
#: timing shares: one real crossing has no between-trial SD; 0.10 of the swing is ~3 x the Xu knee-peak timing
#: SD (0.023-0.034)
FOOT_SHARE_TOL = 0.10
#: pelvis-to-obstacle distance at the toe-over times: the model draws the approach distance uniformly over 200
#: mm (100-300 mm, METHOD section 1): a synthetic median within half of that of the one real crossing
PELVIS_DISTANCE_TOL_MM = 100.0
KIEL_FOOT_POPULATION = ("Kiel 2021 validation recording (kiel2021-obstacle-bids, sub-pp003 obstacleHigh): one subject, "
                   "one crossing, right leg leading; marker heights (toe marker on the shoe); obstacle a bar "
                   "between two markers, length assumed; synthetic: the default trials (every subject, heights "
                   "150-300 mm drawn)")


def _first_crossing_s(t: np.ndarray, x: np.ndarray, x_edge: float) -> float:
    """First time (interpolated) at which ``x`` passes ``x_edge`` going forward (NaN if never)."""
    ok = np.isfinite(x)
    k = np.flatnonzero(ok[:-1] & ok[1:] & (x[:-1] < x_edge) & (x[1:] >= x_edge))
    if not k.size:
        return float("nan")
    i = int(k[0])
    return float(t[i] + (x_edge - x[i]) / (x[i + 1] - x[i]) * (t[i + 1] - t[i]))


def _walk_to_minimum(y: np.ndarray, i: int, step: int) -> int:
    """From index ``i``, step (-1 back / +1 on) while ``y`` keeps falling; the local minimum's index."""
    while 0 <= i + step < len(y) and np.isfinite(y[i + step]) and y[i + step] < y[i]:
        i += step
    return i


def crossing_segment(t: np.ndarray, thigh_deg: np.ndarray, knee_deg: np.ndarray, t_over_s: float,
                     airborne: tuple[float, float] | None = None) -> tuple[float, float]:
    """(thigh-minimum, knee-minimum) times of the swing whose toe passes the obstacle at ``t_over_s``: METHOD
    section 3's segment (the thigh minimum before its flexion peak, the knee minimum after its peak), the peaks
    within :data:`CROSSING_PEAK_WINDOW_S` of ``t_over_s`` (and, where known, ``airborne`` = (toe-off,
    landing) times, s: the synthetic swings)."""
    from scipy.ndimage import gaussian_filter1d

    dt = float(np.median(np.diff(t)))
    sm = [gaussian_filter1d(np.nan_to_num(np.asarray(a, float), nan=np.nanmean(a)), SEGMENT_SMOOTHING_S / dt)
          for a in (thigh_deg, knee_deg)]
    near = np.abs(t - t_over_s) <= CROSSING_PEAK_WINDOW_S
    if airborne is not None:
        near &= (t >= airborne[0]) & (t <= airborne[1])
    win = np.flatnonzero(near)
    i_th = int(win[np.argmax(sm[0][win])])
    i_kn = int(win[np.argmax(sm[1][win])])
    return float(t[_walk_to_minimum(sm[0], i_th, -1)]), float(t[_walk_to_minimum(sm[1], i_kn, +1)])


def foot_crossing_measures(t: np.ndarray, thigh_deg: np.ndarray, knee_deg: np.ndarray, toe_xz: np.ndarray,
                           ankle_xz: np.ndarray, box: tuple[float, float, float],
                           airborne: tuple[float, float] | None = None) -> dict:
    """One crossing swing's foot over the obstacle ``box`` = (near edge x, far edge x, top z), mm:

    ``toe_clearance_mm`` (lowest toe height above the top while the toe is over the obstacle, the heights at
    the edges interpolated), ``malleolus_obstacle_mm`` (nearest approach of the malleolus to the obstacle's
    side-view rectangle; 0 = inside it), ``toe_over_share`` / ``toe_peak_share`` (share of the segment,
    :func:`crossing_segment`, at which the toe passes the near edge / is highest), ``t_over_s`` and the
    segment ``t0_s``, ``t1_s``. NaN measures where the toe never passes the near edge."""
    x0, x1, top = box
    t_over = _first_crossing_s(t, toe_xz[:, 0], x0)
    keys = ("toe_clearance_mm", "malleolus_obstacle_mm", "toe_over_share", "toe_peak_share", "t_over_s", "t0_s",
            "t1_s")
    if not np.isfinite(t_over):
        return dict.fromkeys(keys, float("nan"))
    t0, t1 = crossing_segment(t, thigh_deg, knee_deg, t_over, airborne)
    seg = (t >= t0) & (t <= t1)
    if seg.sum() < 3:  # no swing around the toe's passage (peaks not where a swing has them)
        return dict.fromkeys(keys, float("nan")) | {"t_over_s": t_over}
    heights = [np.interp(_first_crossing_s(t, toe_xz[:, 0], xe), t, toe_xz[:, 1]) for xe in (x0, x1)
               if np.isfinite(_first_crossing_s(t, toe_xz[:, 0], xe))]
    over = seg & (toe_xz[:, 0] >= x0) & (toe_xz[:, 0] <= x1)
    heights += list(toe_xz[over, 1])
    ank = ankle_xz[seg]
    gap_x = np.maximum(np.maximum(x0 - ank[:, 0], ank[:, 0] - x1), 0.0)
    toe_seg = np.where(np.isfinite(toe_xz[seg, 1]), toe_xz[seg, 1], -np.inf)
    return {"toe_clearance_mm": float(np.nanmin(heights) - top),
            "malleolus_obstacle_mm": float(np.nanmin(np.hypot(gap_x, np.maximum(ank[:, 1] - top, 0.0)))),
            "toe_over_share": (t_over - t0) / (t1 - t0),
            "toe_peak_share": float((t[seg][np.argmax(toe_seg)] - t0) / (t1 - t0)),
            "t_over_s": t_over, "t0_s": t0, "t1_s": t1}


def crossing_measures(t: np.ndarray, legs: dict, pelvis_xz: np.ndarray, box: tuple[float, float, float],
                      pelvic_tilt_deg: np.ndarray | None = None) -> dict:
    """Feet and pelvis of one crossing: ``legs`` = ``{"leading": {...}, "trailing": {...}}``, each with
    ``thigh_deg``, ``knee_deg``, ``toe_xz``, ``ankle_xz`` (optionally ``airborne``). Returns ``{role: foot measures + pelvis_to_obstacle_mm
    (pelvis x minus the near edge at the toe-over time: < 0 = pelvis before the obstacle) +
    pelvis_rise_at_toe_over_mm (pelvis height then above its standing height, the median over the first
    :data:`STANDING_S`) + loading_knee_flexion_deg (the knee's flexion within :data:`LOADING_WINDOW_S` after
    the segment's end, the landing)}`` and ``"crossing"``: ``pelvis_excursion_mm`` (peak-to-peak pelvis height from the
    lead segment's start to the trailing segment's end), ``pelvis_drop_at_lead_landing_mm`` (standing height
    minus the height at the lead segment's end), ``lead_ankle_ahead_of_pelvis_at_landing_mm`` and, where
    given, ``pelvic_tilt_range_deg`` / ``pelvic_tilt_mean_deg`` over the span."""
    out = {}
    for role in FOOT_ROLES:
        leg = legs[role]
        m = foot_crossing_measures(t, leg["thigh_deg"], leg["knee_deg"], leg["toe_xz"], leg["ankle_xz"], box,
                                   leg.get("airborne"))
        m["pelvis_to_obstacle_mm"] = (float(np.interp(m["t_over_s"], t, pelvis_xz[:, 0]) - box[0])
                                      if np.isfinite(m["t_over_s"]) else float("nan"))
        out[role] = m
    span = (t >= out["leading"]["t0_s"]) & (t <= out["trailing"]["t1_s"])
    nan = float("nan")
    z_stand = float(np.nanmedian(pelvis_xz[t <= t[0] + STANDING_S, 1]))
    for m in out.values():
        m["pelvis_rise_at_toe_over_mm"] = (float(np.interp(m["t_over_s"], t, pelvis_xz[:, 1])) - z_stand
                                           if np.isfinite(m["t_over_s"]) else nan)
    for role in FOOT_ROLES:  # loading response after the landing: knee flexion from the segment's end
        m, knee = out[role], np.asarray(legs[role]["knee_deg"], float)
        after = (t >= m["t1_s"]) & (t <= m["t1_s"] + LOADING_WINDOW_S)
        m["loading_knee_flexion_deg"] = (float(np.nanmax(knee[after]) - np.interp(m["t1_s"], t, knee))
                                         if after.any() else nan)
    if pelvic_tilt_deg is not None:  # posterior tilt at mid-swing: the ends' mean minus the swing's minimum
        for m in out.values():
            seg = (t >= m["t0_s"]) & (t <= m["t1_s"])
            m["pelvic_tilt_posterior_deg"] = (
                float(0.5 * (np.interp(m["t0_s"], t, pelvic_tilt_deg) + np.interp(m["t1_s"], t, pelvic_tilt_deg))
                      - np.nanmin(pelvic_tilt_deg[seg])) if seg.any() else nan)
    t_land = out["leading"]["t1_s"]
    cross = {"pelvis_excursion_mm": float(np.nanmax(pelvis_xz[span, 1]) - np.nanmin(pelvis_xz[span, 1]))
             if span.any() else nan,
             "pelvis_drop_at_lead_landing_mm": (z_stand - float(np.interp(t_land, t, pelvis_xz[:, 1]))
                                                if np.isfinite(t_land) else nan),
             "lead_ankle_ahead_of_pelvis_at_landing_mm": (
                 float(np.interp(t_land, t, legs["leading"]["ankle_xz"][:, 0]) - np.interp(t_land, t, pelvis_xz[:, 0]))
                 if np.isfinite(t_land) else nan)}
    if pelvic_tilt_deg is not None and span.any():
        cross["pelvic_tilt_range_deg"] = float(np.nanmax(pelvic_tilt_deg[span]) - np.nanmin(pelvic_tilt_deg[span]))
        cross["pelvic_tilt_mean_deg"] = float(np.nanmean(pelvic_tilt_deg[span]))
    out["crossing"] = cross
    return out


def kiel_measures(motion_tsv, config=None, floor_slope_mm_per_mm: float | None = None) -> dict:
    """:func:`crossing_measures` of the Kiel recording (right leg leading: :mod:`obstacle_phase.datasets.kiel`,
    :func:`~obstacle_phase.datasets.kiel.crossing_kinematics`)."""
    from obstacle_phase.datasets.kiel import crossing_kinematics

    k = crossing_kinematics(motion_tsv, config, floor_slope_mm_per_mm)
    box = (0.0, k["length_mm"], k["top_mm"])
    legs = {role: k[side] for role, side in (("leading", "R"), ("trailing", "L"))}
    return crossing_measures(k["t_s"], legs, k["pelvis_xz"], box, k["pelvic_tilt_deg"])


def _crossing_measure(job) -> dict:
    """One default trial's :func:`crossing_measures` (a worker's job of :func:`synthetic_crossing_measures`)."""
    from obstacle_phase.synth.draws import clearing_sim

    subject, cfg, seed, i = job
    return _crossing_measure_of(clearing_sim(subject, cfg, seed, "synth", str(subject.id), i))


def _crossing_measure_of(sim: dict) -> dict:
    """:func:`crossing_measures` of one trial's kinematics."""
    plan = sim["plan"]
    legs = {}
    swings = {s.kind: s for s in plan["swings"]}
    for role, leg, kind in (("leading", "R", "lead"), ("trailing", "L", "trail")):
        d = sim["legs"][leg]
        legs[role] = {"thigh_deg": np.rad2deg(d["theta"]), "knee_deg": np.rad2deg(d["kappa"]),
                      "toe_xz": d["toe_xz"], "ankle_xz": d["ankle_xz"],
                      "airborne": (swings[kind].t_off_s, swings[kind].t_land_s)}
    # the model's posterior tilt (rad) as the Kiel measure's pelvic tilt (deg, anterior positive)
    tilt = -np.rad2deg(sim["pelvic_tilt_rad"]) if "pelvic_tilt_rad" in sim else None
    return crossing_measures(sim["t_s"], legs, sim["pelvis_xz"], (plan["x_near"], plan["x_far"], plan["height"]),
                             tilt)


def synthetic_crossing_measures(cfg: SynthConfig, subjects: Sequence, seed: int,
                                n_per_subject: int | None = None, workers: int = 1) -> list[dict]:
    """:func:`crossing_measures` of the default synthetic trials (trial ``i`` of subject ``s``: the kinematics
    of ``stage_rng(seed, "synth", s.id, i)``, as the data stage draws them, a refused draw drawn again as
    there), one dict per trial, drawn in ``workers`` processes; the pelvis is the model's iliac-crest point,
    the foot its sole's toe tip and its malleolus."""
    from obstacle_phase.synth.draws import map_draws

    n = cfg.trials_per_subject if n_per_subject is None else n_per_subject
    return map_draws(_crossing_measure, [(subject, cfg, seed, i) for subject in subjects for i in range(n)], workers)


def peaks_of(sim: dict) -> dict:
    """One trial's crossing peaks (:data:`obstacle_phase.synth.coupling.PEAKS`, ``obstacle_height_mm``) from its kinematics."""
    sm = sim["summary"]
    return {"obstacle_height_mm": sim["plan"]["height"],
            "lead_thigh_peak_deg": sm["lead"]["peak_thigh_deg"], "lead_knee_peak_deg": sm["lead"]["peak_knee_deg"],
            "thigh_peak_deg": sm["trail"]["peak_thigh_deg"], "knee_peak_deg": sm["trail"]["peak_knee_deg"]}


def _default_trial_measures(job) -> tuple[dict, dict | None, dict]:
    """One default trial's timing row, crossing measures (the first ``trials_per_subject`` only) and crossing
    peaks (a worker's job of :func:`default_trial_measures`)."""
    from obstacle_phase.synth.draws import clearing_sim

    subject, cfg, seed, i = job
    sim = clearing_sim(subject, cfg, seed, "synth", str(subject.id), i)
    return (_timing_of(sim, subject, i), _crossing_measure_of(sim) if i < cfg.trials_per_subject else None,
            peaks_of(sim))


def default_trial_measures(cfg: SynthConfig, subjects: Sequence, seed: int, n_per_subject: int,
                           workers: int = 1) -> tuple[pd.DataFrame, list[dict], pd.DataFrame]:
    """What the realism rows measure on the default trials, each trial drawn once: :func:`synthetic_timing`'s
    rows and :func:`obstacle_phase.synth.coupling.synthetic_pairs`' peaks of ``n_per_subject`` trials per
    subject, and :func:`synthetic_crossing_measures` of the first ``cfg.trials_per_subject`` of them. Trial
    ``i`` of subject ``s``: ``stage_rng(seed, "synth", s.id, i)`` as the data stage draws it (a refused draw
    drawn again), in ``workers`` processes."""
    from obstacle_phase.synth.draws import map_draws

    done = map_draws(_default_trial_measures, [(s, cfg, seed, i) for s in subjects for i in range(n_per_subject)],
                     workers)
    return (pd.DataFrame([d[0] for d in done]), [d[1] for d in done if d[1] is not None],
            pd.DataFrame([d[2] for d in done]))


#: the foot rows pool every obstacle height (``height_mm`` 0), as the duration rows: the Kiel obstacle is one
#: height (~205 mm marker height), the synthetic default trials draw theirs (150-300 mm)
FOOT_HEIGHT_MM = 0
#: pelvis heights: within this of the one Kiel crossing. A stated choice: one crossing gives no between-trial
#: SD; 25 mm is half the model's former cap on the pelvis drop (``pelvis_max_drop_mm`` 50, "a few centimetres")
PELVIS_HEIGHT_TOL_MM = 25.0


#: the posterior pelvic tilt at mid-swing: within 1 deg of the Kiel crossing's (the generator takes it from there;
#: the row checks that the swing's thigh carries it: a 1 deg tilt moves the toe ~12 mm at a 700 mm radius)
PELVIC_TILT_TOL_DEG = 1.0
#: the loading response's knee flexion: within the knee's peak tolerance of the Xu rows (:data:`RMSE_TARGET_DEG`)
LOADING_FLEXION_TOL_DEG = RMSE_TARGET_DEG["knee"]


def _band(lo: float, hi: float, real: float) -> tuple[float, float]:
    return min(lo, real), max(hi, real)


def foot_rows(real: dict, synth: list[dict], young_adult_share: float) -> pd.DataFrame:
    """Rows (:data:`TABLE_COLUMNS`, ``height_mm`` :data:`FOOT_HEIGHT_MM`, ``joint`` ``toe``/``malleolus``/
    ``pelvis``) comparing the feet and pelvis over the obstacle: ``real`` = :func:`kiel_measures`, ``synth`` =
    :func:`synthetic_crossing_measures`. Per role:

    - ``clearance_min_mm`` (toe) / ``obstacle_distance_min_mm`` (malleolus): the synthetic minimum over the
      trials; target > 0 (every foot above the obstacle, every malleolus outside it);
    - ``clearance_median_mm`` (toe): target the published band (Sci Rep 2022, older adults) with its lower
      end times ``young_adult_share`` (young adults clear less: the generator's own share), widened to the
      Kiel value; ``obstacle_distance_median_mm`` (malleolus): the published band (J Sports Sci Med 2014)
      widened to the Kiel value;
    - ``over_share`` / ``peak_share`` (toe): median share of the segment at which the toe passes the near edge /
      is highest, within :data:`FOOT_SHARE_TOL` of Kiel's;
    - ``to_obstacle_at_toe_over_mm`` (pelvis): within :data:`PELVIS_DISTANCE_TOL_MM`; ``rise_at_toe_over_mm``
      (pelvis, above standing): within :data:`PELVIS_HEIGHT_TOL_MM`; ``tilt_posterior_mid_swing_deg`` (pelvis:
      the segment ends' mean tilt minus the swing's most posterior) within :data:`PELVIC_TILT_TOL_DEG`;
      ``loading_flexion_deg`` (knee, after the role's landing) within :data:`LOADING_FLEXION_TOL_DEG`.

    Role ``crossing``: pelvis ``excursion_mm``, ``drop_at_lead_landing_mm``, ``lead_ankle_ahead_at_landing_mm``
    (within :data:`PELVIS_HEIGHT_TOL_MM` / :data:`PELVIS_DISTANCE_TOL_MM`) and ``tilt_range_deg`` (synthetic /
    real ratio in :data:`SD_RATIO_RANGE`; the model's pelvis does not tilt where it has no tilt: 0)."""
    rows = []
    n_s = len(synth)

    def arr(role, key):
        v = np.array([s[role].get(key, np.nan) for s in synth], float)
        return v[np.isfinite(v)]

    def add(role, joint, measure, r, s, value, target, holds):
        rows.append({"height_mm": FOOT_HEIGHT_MM, "role": role, "subjects": "kiel sub-pp003", "joint": joint,
                     "measure": measure, "real": float(r), "synthetic": float(s), "value": float(value),
                     "target": target, "holds": bool(holds), "n_real": 1, "n_synthetic": n_s,
                     "real_population": KIEL_FOOT_POPULATION})

    for role in FOOT_ROLES:
        rr = real[role]
        c = arr(role, "toe_clearance_mm")
        add(role, "toe", "clearance_min_mm", rr["toe_clearance_mm"], c.min(), c.min(), "> 0 (every trial)",
            c.min() > 0 and len(c) == n_s)
        lo, hi = PUBLISHED_TOE_CLEARANCE_MM[role]
        lo, hi = _band(young_adult_share * lo, hi, rr["toe_clearance_mm"])
        med = float(np.median(c))
        add(role, "toe", "clearance_median_mm", rr["toe_clearance_mm"], med, med, f"{lo:.0f}-{hi:.0f}",
            lo <= med <= hi)
        m = arr(role, "malleolus_obstacle_mm")
        add(role, "malleolus", "obstacle_distance_min_mm", rr["malleolus_obstacle_mm"], m.min(), m.min(),
            "> 0 (every trial)", m.min() > 0 and len(m) == n_s)
        lo, hi = _band(*PUBLISHED_MALLEOLUS_MM[role], rr["malleolus_obstacle_mm"])
        med = float(np.median(m))
        add(role, "malleolus", "obstacle_distance_median_mm", rr["malleolus_obstacle_mm"], med, med,
            f"{lo:.0f}-{hi:.0f}", lo <= med <= hi)
        for key, measure in (("toe_over_share", "over_share"), ("toe_peak_share", "peak_share")):
            med = float(np.median(arr(role, key)))
            add(role, "toe", measure, rr[key], med, med - rr[key], f"|synthetic - real| <= {FOOT_SHARE_TOL:g}",
                abs(med - rr[key]) <= FOOT_SHARE_TOL)
        for key, measure, tol in (("pelvis_to_obstacle_mm", "to_obstacle_at_toe_over_mm", PELVIS_DISTANCE_TOL_MM),
                                  ("pelvis_rise_at_toe_over_mm", "rise_at_toe_over_mm", PELVIS_HEIGHT_TOL_MM)):
            med = float(np.median(arr(role, key)))
            add(role, "pelvis", measure, rr[key], med, med - rr[key], f"|synthetic - real| <= {tol:g}",
                abs(med - rr[key]) <= tol)
        med = float(np.median(arr(role, "loading_knee_flexion_deg")))
        add(role, "knee", "loading_flexion_deg", rr["loading_knee_flexion_deg"], med,
            med - rr["loading_knee_flexion_deg"], f"|synthetic - real| <= {LOADING_FLEXION_TOL_DEG:g}",
            abs(med - rr["loading_knee_flexion_deg"]) <= LOADING_FLEXION_TOL_DEG)
        if "pelvic_tilt_posterior_deg" in rr:
            v = arr(role, "pelvic_tilt_posterior_deg")
            med = float(np.median(v)) if len(v) else 0.0
            add(role, "pelvis", "tilt_posterior_mid_swing_deg", rr["pelvic_tilt_posterior_deg"], med,
                med - rr["pelvic_tilt_posterior_deg"], f"|synthetic - real| <= {PELVIC_TILT_TOL_DEG:g}",
                abs(med - rr["pelvic_tilt_posterior_deg"]) <= PELVIC_TILT_TOL_DEG)
    rc = real["crossing"]
    for key, measure, tol in (("pelvis_excursion_mm", "excursion_mm", PELVIS_HEIGHT_TOL_MM),
                              ("pelvis_drop_at_lead_landing_mm", "drop_at_lead_landing_mm", PELVIS_HEIGHT_TOL_MM),
                              ("lead_ankle_ahead_of_pelvis_at_landing_mm", "lead_ankle_ahead_at_landing_mm",
                               PELVIS_DISTANCE_TOL_MM)):
        med = float(np.median(arr("crossing", key)))
        add("crossing", "pelvis", measure, rc[key], med, med - rc[key], f"|synthetic - real| <= {tol:g}",
            abs(med - rc[key]) <= tol)
    if "pelvic_tilt_range_deg" in rc:
        t = arr("crossing", "pelvic_tilt_range_deg")
        med = float(np.median(t)) if len(t) else 0.0
        lo, hi = SD_RATIO_RANGE
        ratio = med / rc["pelvic_tilt_range_deg"]
        add("crossing", "pelvis", "tilt_range_deg", rc["pelvic_tilt_range_deg"], med, ratio,
            f"{lo:g}-{hi:g} x real", lo <= ratio <= hi)
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)
