"""One obstacle-crossing cycle of the trailing leg per trial, the network's fixed-length arrays, and the split.

Implements METHOD section 3 (paper section II-A, Fig. 3):

- **Target "Angle" segment**: from the trailing thigh's minimum before it swings forward over the obstacle
  (``onset_t_s``) to the next minimum of the trailing knee angle, the knee straight again at landing
  (``end_t_s``). The crossing swing is the one with the trial's largest trailing knee flexion.
- **Pre-angle**: the thigh over a window of ``segment.pre_fraction`` (20 %) of the target's length, ending at the
  thigh minimum (``pre_start_t_s`` .. ``onset_t_s``).
- **Ankle window**: the sound ankle's (IMU) height from its minimum as it lifts to cross to its minimum at
  landing (``ankle_start_t_s`` .. ``ankle_end_t_s``); the crossing is the trial's highest ankle lift.

Detection is made robust for noisy recordings: the signals are smoothed (Savitzky-Golay, ``detect_smooth_s``)
*for detection only*, minima must stand out by a prominence (config), and each extremum's time is refined to a
fraction of a frame by a parabola through the smoothed samples. The arrays themselves are cut from the
unsmoothed angles and resampled (linear interpolation on time) to fixed lengths.

The arrays are a :class:`obstacle_phase.model.data.Dataset` (the container the model and search stages read).
The train/test split is by trial, stratified by subject, drawn from ``stage_rng(seed, "split")`` and recorded
in both outputs (``split`` column / array, ``split_seed``). Test trials are never seen by the search or
training.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.signal import find_peaks, savgol_filter

from obstacle_phase.errors import DataError
from obstacle_phase.model.data import MATRICES, Dataset
from obstacle_phase.rng import stage_rng

log = logging.getLogger(__name__)

SEGMENT_COLUMNS = ["trial_id", "subject", "split", "onset_t_s", "end_t_s", "pre_start_t_s", "ankle_start_t_s",
                   "ankle_end_t_s", "swing_duration_s", "onset_knee_deg", "leg_length_mm", "obstacle_height_mm",
                   "obstacle_length_mm", "obstacle_distance_mm", "mocap_rate_hz", "imu_rate_hz", "source",
                   "split_seed"]


# --------------------------------------------------------------------------------------------- detection


@dataclass
class CycleTimes:
    """The event times (s, mocap clock) of one trial's crossing cycle."""

    onset_t_s: float
    end_t_s: float
    pre_start_t_s: float
    ankle_start_t_s: float
    ankle_end_t_s: float

    @property
    def swing_duration_s(self) -> float:
        return self.end_t_s - self.onset_t_s


def smooth_for_detection(y: np.ndarray, rate_hz: float, window_s: float) -> np.ndarray:
    """Savitzky-Golay smoothing (cubic, window ``window_s``); shape (T,) -> (T,). Detection only."""
    n = len(y)
    w = max(5, round(window_s * rate_hz) | 1)  # odd, at least 5 samples for a cubic
    if n < w:
        return np.asarray(y, float)
    return savgol_filter(np.asarray(y, float), w, polyorder=3, mode="interp")


def _refine_extremum_t(t: np.ndarray, y: np.ndarray, i: int) -> float:
    """Sub-frame time of the extremum at sample ``i``: vertex of the parabola through i-1, i, i+1."""
    if i <= 0 or i >= len(y) - 1:
        return float(t[i])
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    den = y0 - 2 * y1 + y2
    if den == 0:
        return float(t[i])
    off = float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))
    dt = t[i + 1] - t[i] if off > 0 else t[i] - t[i - 1]
    return float(t[i] + off * dt)


def detect_cycle(t_s: np.ndarray, thigh_deg: np.ndarray, knee_deg: np.ndarray, ankle_height_mm: np.ndarray,
                 cfg, *, trial_id: str = "") -> CycleTimes:
    """Find the crossing cycle's events in one trial (METHOD section 3).

    Parameters
    ----------
    t_s : (T,) mocap times, s. thigh_deg, knee_deg : (T,) trailing-leg angles, deg.
    ankle_height_mm : (T,) sound-ankle height (IMU strapdown, on the mocap times), mm.
    cfg : :class:`obstacle_phase.config.SegmentConfig`.

    Raises
    ------
    DataError
        An event cannot be found (the recording stops too early, no prominent minimum): names the trial.
    """
    t = np.asarray(t_s, float)
    if len(t) < 10:
        raise DataError(f"{trial_id}: only {len(t)} frames; expected a whole crossing cycle")
    rate = 1.0 / float(np.median(np.diff(t)))
    th = smooth_for_detection(thigh_deg, rate, cfg.detect_smooth_s)
    kn = smooth_for_detection(knee_deg, rate, cfg.detect_smooth_s)

    # the crossing swing: the trial's largest trailing knee flexion
    i_peak = int(np.argmax(kn))
    # onset: the last prominent thigh minimum before that peak (the thigh then rises over the obstacle)
    mins, _ = find_peaks(-th[: i_peak + 1], prominence=cfg.thigh_min_prominence_deg)
    if len(mins):
        i_on = int(mins[-1])
    else:
        i_on = int(np.argmin(th[: i_peak + 1]))
        if i_on == 0:
            raise DataError(f"{trial_id}: thigh_deg: no minimum before the crossing swing (knee peak at "
                            f"{t[i_peak]:.2f} s); expected the recording to start before swing onset")
    # end: the first prominent knee minimum after the peak (knee straight again at landing)
    kmins, _ = find_peaks(-kn, prominence=cfg.knee_min_prominence_deg)
    after = kmins[kmins > i_peak]
    if not len(after):
        raise DataError(f"{trial_id}: knee_deg: no knee minimum after the crossing swing (knee peak at "
                        f"{t[i_peak]:.2f} s, recording ends {t[-1]:.2f} s); expected the knee to straighten "
                        "again before the end (segment.knee_min_prominence_deg)")
    i_end = int(after[0])
    # a knee that straightens onto a plateau (held at full extension) has no single minimum: take the first
    # instant it comes within knee_plateau_tolerance_deg of the minimum, the moment it is straight again
    near = np.flatnonzero(kn[i_peak:i_end + 1] <= kn[i_end] + cfg.knee_plateau_tolerance_deg)
    i_first = i_peak + int(near[0])
    onset = _refine_extremum_t(t, th, i_on)
    end = _refine_extremum_t(t, kn, i_end) if i_first >= i_end - 1 else float(t[i_first])
    pre_start = onset - cfg.pre_fraction * (end - onset)
    if pre_start < t[0]:
        raise DataError(f"{trial_id}: thigh_deg: the pre-angle window starts at {pre_start:.2f} s, before the "
                        f"recording ({t[0]:.2f} s); expected {cfg.pre_fraction:g} of the swing before onset")

    # ankle window: around the sound ankle's highest lift, framed by the prominent minima either side (the
    # flat stances of the ZUPT-levelled height); the lift is the last sample still within the tolerance of the
    # minimum before, the landing the first sample back within it after
    # (the IMU height is a double integral, smooth already, and exactly flat in stance: smoothing it would
    # only ring at the sharp lift-off and landing)
    a = np.asarray(ankle_height_mm, float)
    i_top = int(np.argmax(a))
    tol = cfg.ankle_min_tolerance_mm
    lows, _ = find_peaks(np.concatenate([[-np.inf], -a, [-np.inf]]), prominence=cfg.ankle_min_prominence_mm,
                         plateau_size=1)
    lows = lows - 1  # undo the padding (which lets a minimum sit on the first or last sample)
    before_lows, after_lows = lows[lows < i_top], lows[lows > i_top]
    if not len(before_lows) or not len(after_lows):
        raise DataError(f"{trial_id}: ankle_height_mm: the sound ankle's crossing lift (peak at {t[i_top]:.2f} "
                        "s) is not framed by a minimum on both sides; expected the lift and landing inside the "
                        "recording (segment.ankle_min_prominence_mm)")
    lo_b, lo_a = a[before_lows[-1]], a[after_lows[0]]
    seg_b = a[before_lows[-1]:i_top + 1]
    i_lift = before_lows[-1] + int(np.flatnonzero(seg_b <= lo_b + tol)[-1])
    seg_a = a[i_top:after_lows[0] + 1]
    i_land = i_top + int(np.flatnonzero(seg_a <= lo_a + tol)[0])
    return CycleTimes(onset, end, pre_start, float(t[i_lift]), float(t[i_land]))


def resample(t_s: np.ndarray, y: np.ndarray, t0: float, t1: float, n: int) -> np.ndarray:
    """``y`` on ``n`` evenly spaced instants from ``t0`` to ``t1`` inclusive (linear interpolation): (n,)."""
    return np.interp(np.linspace(t0, t1, n), t_s, y)


# ----------------------------------------------------------------------------------------------- split


def split_trials(trial_ids: list[str], subjects: list[str], test_fraction: float, seed: int) -> dict[str, str]:
    """Train/test label per trial, stratified by subject, from ``stage_rng(seed, "split")``.

    In each subject ``round(test_fraction * n)`` trials (at least one, and at least one left for training
    when the subject has two or more) go to the test set. Trials are sorted first, so the split depends only
    on the seed and the set of trials, not on their order.
    """
    rng = stage_rng(seed, "split")
    out: dict[str, str] = {}
    by_subject: dict[str, list[str]] = {}
    for tid, sub in zip(trial_ids, subjects, strict=True):
        by_subject.setdefault(str(sub), []).append(str(tid))
    for sub in sorted(by_subject):
        ids = sorted(by_subject[sub])
        n = len(ids)
        n_test = round(test_fraction * n)
        n_test = min(max(n_test, 1), n - 1) if n >= 2 else 0
        perm = rng.permutation(n)
        test = {ids[i] for i in perm[:n_test]}
        for tid in ids:
            out[tid] = "test" if tid in test else "train"
    return out


# --------------------------------------------------------------------------------------------- dataset


@dataclass
class Swing:
    """One trial's native-rate samples from ``pre_start_t_s`` to ``end_t_s`` for streaming simulations.

    ``t_s``, ``thigh_deg``, ``knee_deg`` (T,) on the mocap clock; ``onset_t_s``/``end_t_s`` the target
    segment's bounds (s).
    """

    trial_id: str
    t_s: np.ndarray
    thigh_deg: np.ndarray
    knee_deg: np.ndarray
    onset_t_s: float
    end_t_s: float


def swing_stream(angles_df: pd.DataFrame, segment_row) -> Swing:
    """The native-rate samples of one segmented trial (a row of ``segments.parquet``, Series or namedtuple)."""
    get = segment_row.__getitem__ if isinstance(segment_row, (pd.Series, dict)) else (
        lambda k: getattr(segment_row, k))
    tid = str(get("trial_id"))
    a = angles_df[angles_df["trial_id"] == tid]
    if a.empty:
        raise DataError(f"angles: trial {tid} not found; expected it in the angles table")
    t = a["t_s"].to_numpy(float)
    eps = 1e-9
    m = (t >= float(get("pre_start_t_s")) - eps) & (t <= float(get("end_t_s")) + eps)
    return Swing(tid, t[m], a["thigh_deg"].to_numpy(float)[m], a["knee_deg"].to_numpy(float)[m],
                 float(get("onset_t_s")), float(get("end_t_s")))


def segment_dataset(angles_path: Path, trials_path: Path, cfg, seed: int, segments_out: Path,
                    dataset_out: Path) -> tuple[pd.DataFrame, Dataset]:
    """Segment every usable trial and write ``segments.parquet`` and ``dataset.npz`` (rule ``segment``).

    Parameters
    ----------
    angles_path, trials_path : outputs of the ``angles`` rule (trials with a status other than ``ok`` are left
        out).
    cfg : :class:`obstacle_phase.config.SegmentConfig`. seed : the root seed (split from ``stage_rng``).

    Raises
    ------
    DataError
        A cycle cannot be detected in a trial, or too few trials to split (fewer than 2 on either side); the
        message names the file or trial.
    """
    angles_path, trials_path = Path(angles_path), Path(trials_path)
    for p in (angles_path, trials_path):
        if not p.exists():
            raise FileNotFoundError(f"{p}: not found")
    angles = pd.read_parquet(angles_path)
    trials = pd.read_csv(trials_path, dtype={"subject": str, "trial": str, "trial_id": str})
    need = {"trial_id", "t_s", "thigh_deg", "knee_deg", "ankle_height_mm"}
    if not need <= set(angles.columns):
        raise DataError(f"{angles_path}: columns {sorted(need - set(angles.columns))} missing")
    usable = trials[trials["status"] == "ok"]
    groups = dict(tuple(angles.groupby("trial_id", sort=False)))
    rows, arrays = [], {k: [] for k in MATRICES}
    for tr in usable.itertuples(index=False):
        g = groups.get(tr.trial_id)
        if g is None:
            raise DataError(f"{angles_path}: trial {tr.trial_id} listed ok in {trials_path} but has no angles")
        g = g.sort_values("t_s")
        t = g["t_s"].to_numpy(float)
        thigh = g["thigh_deg"].to_numpy(float)
        knee = g["knee_deg"].to_numpy(float)
        ankle = g["ankle_height_mm"].to_numpy(float)
        c = detect_cycle(t, thigh, knee, ankle, cfg, trial_id=tr.trial_id)
        if c.ankle_end_t_s > c.onset_t_s:
            # METHOD 3: the sound leg lands before the trailing leg lifts; if not, the input is late
            log.warning("%s: sound ankle lands at %.3f s, after trailing swing onset %.3f s", tr.trial_id,
                        c.ankle_end_t_s, c.onset_t_s)
        arrays["ankle_height_mm"].append(resample(t, ankle, c.ankle_start_t_s, c.ankle_end_t_s,
                                                  cfg.ankle_length))
        arrays["pre_thigh_deg"].append(resample(t, thigh, c.pre_start_t_s, c.onset_t_s, cfg.pre_length))
        arrays["thigh_deg"].append(resample(t, thigh, c.onset_t_s, c.end_t_s, cfg.out_length))
        arrays["knee_deg"].append(resample(t, knee, c.onset_t_s, c.end_t_s, cfg.out_length))
        rows.append({
            "trial_id": tr.trial_id, "subject": str(tr.subject), "onset_t_s": c.onset_t_s, "end_t_s": c.end_t_s,
            "pre_start_t_s": c.pre_start_t_s, "ankle_start_t_s": c.ankle_start_t_s,
            "ankle_end_t_s": c.ankle_end_t_s, "swing_duration_s": c.swing_duration_s,
            "onset_knee_deg": float(np.interp(c.onset_t_s, t, knee)), "leg_length_mm": float(tr.leg_length_mm),
            "obstacle_height_mm": tr.obstacle_height_mm, "obstacle_length_mm": tr.obstacle_length_mm,
            "obstacle_distance_mm": tr.obstacle_distance_mm, "mocap_rate_hz": tr.mocap_rate_hz,
            "imu_rate_hz": tr.imu_rate_hz, "source": tr.source,
        })
    seg = pd.DataFrame(rows)
    labels = split_trials(seg["trial_id"].tolist() if len(seg) else [],
                          seg["subject"].tolist() if len(seg) else [], cfg.test_fraction, seed)
    n_train = sum(v == "train" for v in labels.values())
    n_test = sum(v == "test" for v in labels.values())
    if n_train < 2 or n_test < 2:
        raise DataError(f"{trials_path}: {len(seg)} usable trials give {n_train} train / {n_test} test; expected "
                        "at least 2 on each side of the split (segment.test_fraction="
                        f"{cfg.test_fraction:g})")
    seg["split"] = seg["trial_id"].map(labels)
    seg["split_seed"] = int(seed)
    seg = seg[SEGMENT_COLUMNS]
    ds = Dataset(
        trial_id=seg["trial_id"].to_numpy(str), subject=seg["subject"].to_numpy(str),
        split=seg["split"].to_numpy(str),
        ankle_height_mm=np.asarray(arrays["ankle_height_mm"]), pre_thigh_deg=np.asarray(arrays["pre_thigh_deg"]),
        leg_length_mm=seg["leg_length_mm"].to_numpy(float), thigh_deg=np.asarray(arrays["thigh_deg"]),
        knee_deg=np.asarray(arrays["knee_deg"]), swing_duration_s=seg["swing_duration_s"].to_numpy(float),
        onset_knee_deg=seg["onset_knee_deg"].to_numpy(float), split_seed=int(seed),
    )
    Path(segments_out).parent.mkdir(parents=True, exist_ok=True)
    seg.to_parquet(segments_out, index=False)
    ds.to_npz(Path(dataset_out))
    log.info("segment: %d trials, %d train / %d test (split seed %d)", len(seg), n_train, n_test, seed)
    return seg, ds
