"""Swings found in real recordings: the Awinda laps' crossings and every swing, the Kiel crossing's two swings.

The segment is the Xu one (METHOD section 3): a swing is a thigh peak (prominence 10 deg, peaks at least 0.5 s
apart, :func:`thigh_peaks`); :func:`swing_bounds` gives its onset (the thigh minimum in the window before the
peak), its knee peak (:func:`knee_peak_near`) and its end (the first knee minimum after the knee peak).
:func:`awinda_swings` and :func:`detect_awinda_crossings` read the Awinda laps' sagittal angles
(:func:`obstacle_phase.io.awinda.sagittal_angles`) with one scan (:func:`_awinda_leg_swings`);
:func:`kiel_swings` reads a Kiel OMC recording's markers. The real-crossing experiment
(:mod:`obstacle_phase.sim.real`) streams the crossings; the generator's validation compares the swings.

``cfg`` of the Awinda functions: any object with the fields ``awinda_window_s``, ``awinda_thigh_peak_min_deg``,
``awinda_thigh_peak_max_deg``, ``awinda_knee_peak_min_deg``, ``awinda_pass_gap_s`` and
``awinda_trail_max_delay_s`` (:class:`obstacle_phase.sim.config.RealConfig`'s, documented there).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.signal import find_peaks

from obstacle_phase.errors import DataError
from obstacle_phase.io.bids import BidsUnitWarning, position_factor_mm, read_bids_mocap, read_bids_motion
from obstacle_phase.kinematics import leg_angles_deg, parse_vertical_axis, sagittal_frame
from obstacle_phase.segmentation import smooth_for_detection

#: the sagittal angles' columns the Awinda functions read
AWINDA_COLUMNS = ("t_s", "left_thigh_deg", "right_thigh_deg", "left_knee_deg", "right_knee_deg")


@dataclass
class AwindaCrossing:
    """One crossing swing found in an Awinda recording (times in s on the recording's clock)."""

    leg: str
    role: str
    pass_index: int
    stream_start_t_s: float
    onset_t_s: float
    peak_t_s: float
    end_t_s: float
    thigh_peak_deg: float
    knee_peak_deg: float


def thigh_peaks(x: np.ndarray, rate_hz: float, prominence: float = 10.0) -> np.ndarray:
    """Indices of the peaks of ``x`` (sampled at ``rate_hz``) standing out by ``prominence``, at least 0.5 s
    apart: the swings of a thigh angle."""
    return find_peaks(x, prominence=prominence, distance=max(1, int(0.5 * rate_hz)))[0]


def _first_minimum(x: np.ndarray, start: int, stop: int, prominence: float = 3.0) -> int:
    """Index of the first minimum of ``x`` after ``start`` (up to ``stop``) standing out by ``prominence``; the
    lowest sample of the range when there is none."""
    seg = x[start:stop + 1]
    mins = find_peaks(-seg, prominence=prominence)[0]
    return start + int(mins[0] if mins.size else np.argmin(seg))


def knee_peak_near(kn: np.ndarray, p: int, w: int) -> int:
    """Index of the knee's peak of the swing whose thigh peaks at ``p``: the knee peaks mid-swing, before the
    thigh does (and not in the next swing), so it is searched from ``w // 2`` samples before ``p`` to
    ``w // 4`` after."""
    k_lo, k_hi = max(0, p - w // 2), min(len(kn) - 1, p + w // 4)
    return k_lo + int(np.argmax(kn[k_lo:k_hi + 1]))


def swing_bounds(th: np.ndarray, kn: np.ndarray, p: int, w: int) -> tuple[int, int, int]:
    """``(onset, knee_peak, end)`` sample indices of the swing whose thigh peaks at ``p`` (the Xu segment):
    onset = the thigh minimum in the ``w`` samples before ``p``, the knee peak (:func:`knee_peak_near`), end =
    the first knee minimum (prominence 3 deg) within ``w`` samples after the knee peak."""
    lo = max(0, p - w)
    k_peak = knee_peak_near(kn, p, w)
    end = _first_minimum(kn, k_peak, min(len(kn) - 1, k_peak + w))
    onset = lo + int(np.argmin(th[lo:p + 1]))
    return onset, k_peak, end


def _awinda_leg_swings(angles: pd.DataFrame, cfg) -> Iterator[tuple]:
    """The one scan of the Awinda ``angles``: per leg (left, right) ``(leg, t_s, thigh_deg, knee_deg, swings)``
    with ``swings`` the list of ``(thigh peak, onset, knee peak, end, is_crossing)`` sample indices of every
    thigh peak (:func:`thigh_peaks`, :func:`swing_bounds` with a window of ``cfg.awinda_window_s``);
    ``is_crossing``: the thigh peak in ``[awinda_thigh_peak_min_deg, awinda_thigh_peak_max_deg]`` and the knee
    peak at least ``awinda_knee_peak_min_deg``."""
    for col in AWINDA_COLUMNS:
        if col not in angles.columns:
            raise DataError(f"Awinda angles: column '{col}' missing (expected sagittal_angles' table)")
    t = angles["t_s"].to_numpy(float)
    rate = round(1.0 / float(np.median(np.diff(t))), 6)
    w = round(cfg.awinda_window_s * rate)
    for leg in ("left", "right"):
        th = angles[f"{leg}_thigh_deg"].to_numpy(float)
        kn = angles[f"{leg}_knee_deg"].to_numpy(float)
        swings = []
        for p in thigh_peaks(th, rate, 10.0):
            onset, k_peak, end = swing_bounds(th, kn, p, w)
            is_crossing = bool(cfg.awinda_thigh_peak_min_deg <= th[p] <= cfg.awinda_thigh_peak_max_deg
                               and kn[k_peak] >= cfg.awinda_knee_peak_min_deg)
            swings.append((p, onset, k_peak, end, is_crossing))
        yield leg, t, th, kn, swings


def detect_awinda_crossings(angles: pd.DataFrame, cfg) -> list[AwindaCrossing]:
    """Crossing swings of both legs in ``angles`` (:func:`obstacle_phase.io.awinda.sagittal_angles`).

    A swing is a peak of a thigh angle (prominence 10 deg, peaks at least 0.5 s apart); it is a crossing when
    its thigh peak lies in ``[awinda_thigh_peak_min_deg, awinda_thigh_peak_max_deg]`` (level walking peaks at
    20-40 deg, crossings at 45-90: the dataset's README) and the knee flexes to at least
    ``awinda_knee_peak_min_deg`` within ``awinda_window_s`` of it (leg lifts while standing, at the start
    of the recording, raise the thigh with a nearly straight knee; level swings flex the knee to ~60-66 deg).
    The knee peak is searched from half ``awinda_window_s`` before the thigh peak to a quarter after (the knee
    peaks mid-swing, before the thigh). Its bounds follow the Xu definition: onset = the thigh minimum in the
    ``awinda_window_s`` before the peak, end = the first knee minimum (prominence 3 deg) after the knee's
    peak (the knee straight at landing, before its loading-response flexion);
    the stream starts at the end of the same leg's previous swing (the knee minimum after its previous thigh
    peak: heel strike), so it carries the whole preceding stance.

    Roles. The laps carry no role labels these files can be aligned to better than ~1 s, so roles are inferred
    from the steps: a crossing is ``trailing`` when the other leg's crossing came at most
    ``awinda_trail_max_delay_s`` before it (peak to peak: the step before), and ``leading`` otherwise (the
    first leg over its obstacle). Crossings closer than ``awinda_pass_gap_s`` (peak to peak) are numbered as
    one pass over an obstacle group (``pass_index``). On the Awinda laps (Test 4) every crossing leads: at each
    obstacle one leg steps high (thigh peak 60-79 deg, knee 81-92) and the other leg's next swing, 0.77-0.95 s
    later, is a level one (thigh peak 31-40 deg, knee 57-72: not a crossing by the thresholds above); the
    Dot sensors' logged foot heights say the same (docs/notes/realism.md, "Swing durations"). An earlier rule (the
    leg lifting first in a pass leads, the other leg's crossings of the pass trail) called the second leg's
    high steps at later obstacles (2.1-4.3 s after the first leg's) trailing.
    """
    found = []
    for leg, t, th, kn, swings in _awinda_leg_swings(angles, cfg):
        prev_end = None
        for p, onset, k_peak, end, is_crossing in swings:
            if is_crossing and prev_end is not None and prev_end < onset and end > k_peak:
                found.append(AwindaCrossing(leg, "", -1, float(t[prev_end]), float(t[onset]), float(t[p]),
                                            float(t[end]), float(th[p]), float(kn[k_peak])))
            prev_end = end
    found.sort(key=lambda c: c.peak_t_s)
    pass_index, last = -1, None
    for c in found:
        if last is None or c.peak_t_s - last.peak_t_s > cfg.awinda_pass_gap_s:
            pass_index += 1
        c.pass_index = pass_index
        trails = (last is not None and last.leg != c.leg
                  and c.peak_t_s - last.peak_t_s <= cfg.awinda_trail_max_delay_s)
        c.role = "trailing" if trails else "leading"
        last = c
    return found


def awinda_swings(angles: pd.DataFrame, cfg) -> pd.DataFrame:
    """Every swing of both legs in the Awinda ``angles`` (:func:`obstacle_phase.io.awinda.sagittal_angles`),
    bounded as :func:`detect_awinda_crossings` bounds crossings (thigh peaks of
    prominence 10 deg; onset = thigh minimum in the ``awinda_window_s`` before, end = first knee minimum after
    the knee peak): columns ``leg``, ``onset_t_s``, ``end_t_s``, ``duration_s``, ``thigh_peak_deg``,
    ``knee_peak_deg``, ``crossing`` (thigh and knee peaks in the crossing bands of ``cfg``) and
    ``after_crossing`` (the first swing of the other leg after a crossing swing: where a two-limb crossing's
    trailing swing would be)."""
    rows = []
    for leg, t, th, kn, swings in _awinda_leg_swings(angles, cfg):
        for p, onset, k_peak, end, is_crossing in swings:
            rows.append({"leg": leg, "onset_t_s": float(t[onset]), "peak_t_s": float(t[p]),
                         "end_t_s": float(t[end]), "duration_s": float(t[end] - t[onset]),
                         "thigh_peak_deg": float(th[p]), "knee_peak_deg": float(kn[k_peak]),
                         "crossing": is_crossing})
    df = pd.DataFrame(rows).sort_values("peak_t_s").reset_index(drop=True)
    after = np.zeros(len(df), bool)
    for i in np.flatnonzero(df["crossing"].to_numpy()):
        later = np.flatnonzero((df.index > i) & (df["leg"] != df.at[i, "leg"]))
        if later.size:
            after[later[0]] = True
    df["after_crossing"] = after
    return df


def kiel_swings(motion_tsv, window_s: float = 0.8, smoothing_s: float = 0.05, foot_points=("{s}Toe", "{s}Heel"),
                floor_band_mm: float = 20.0, slow_mps: float = 0.2) -> dict:
    """Each leg's crossing swing in the Kiel OMC recording ``motion_tsv``
    (:func:`obstacle_phase.datasets.kiel.omc_files`'s ``motion``): ``{role: {"leg", "onset_t_s", "end_t_s",
    "duration_s", "pelvis_speed_mps", "knee_peak_deg", "toe_off_t_s", "heel_strike_t_s"}}``, roles
    ``trailing`` / ``leading``.

    Angles: METHOD section 2's marker angles of the canonical markers (:func:`obstacle_phase.io.bids.
    read_bids_mocap`: iliac crest, virtual knee, malleolus; occluded virtual-knee frames interpolated
    linearly), smoothed for detection over ``smoothing_s``. A leg's crossing swing is its thigh peak
    (prominence 10 deg) with the highest knee flexion within half ``window_s`` before to a quarter after it;
    onset = the thigh minimum in the ``window_s`` before the peak, end = the first knee minimum (prominence 3
    deg) after the knee peak (the Xu / Awinda segment). The leg whose crossing swing comes first leads.
    Pelvis speed: the mean iliac markers' forward velocity, averaged over the swing. Foot events from the toe
    and heel markers (``foot_points``, ``{s}`` = ``l`` / ``r``): a marker is on the ground within
    ``floor_band_mm`` of its lowest level (5th percentile of its height) while slower than ``slow_mps``
    forward; toe-off = the toe's last frame on the ground before the knee peak, heel strike = the heel's first
    after it (first contact: a heel that touches and bounces counts at its touch).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BidsUnitWarning)  # the m-that-is-mm correction, reported by import
        bm = read_bids_mocap(motion_tsv)
        motion = read_bids_motion(motion_tsv)
        factor = position_factor_mm(motion)
    mk, rate = bm.mocap.markers, float(bm.mocap.rate_hz)
    t = np.asarray(mk.t_s, float)

    def gaps_filled(xyz, what: str) -> np.ndarray:  # marker gaps linearly interpolated
        xyz = np.array(xyz, float)
        ok = np.isfinite(xyz).all(axis=1)
        if ok.sum() < 2:
            raise DataError(f"{motion_tsv}: {what}: expected it visible in the recording")
        for c in range(3):
            xyz[~ok, c] = np.interp(t[~ok], t[ok], xyz[ok, c])
        return xyz

    def filled(name: str) -> np.ndarray:
        return gaps_filled(mk.marker(name), f"marker {name}")

    pelvis = 0.5 * (filled("L_ILIAC") + filled("R_ILIAC"))
    fwd, up = sagittal_frame(pelvis, filled("R_MALLEOLUS"), parse_vertical_axis(bm.mocap.vertical_axis), 200.0,
                             trial_id=str(motion_tsv))
    speed = np.gradient(smooth_for_detection(pelvis @ fwd, rate, smoothing_s), t) / 1000.0
    w = round(window_s * rate)
    points = motion.tracked_points("POS")

    def on_ground(point: str) -> np.ndarray:
        if point not in points:
            raise DataError(f"{motion_tsv}: tracked point {point}: missing (expected it for the foot events)")
        xyz = gaps_filled(np.array(motion.xyz(point, "POS"), float) * factor, f"tracked point {point}")
        z = smooth_for_detection(xyz @ up, rate, smoothing_s)
        v = np.gradient(smooth_for_detection(xyz @ fwd, rate, smoothing_s), t) / 1000.0
        return (z < np.percentile(z, 5) + floor_band_mm) & (np.abs(v) < slow_mps)

    found = {}
    for s in ("L", "R"):
        thigh, knee = leg_angles_deg(filled(f"{s}_ILIAC"), filled(f"{s}_EPICONDYLE"), filled(f"{s}_MALLEOLUS"),
                                     fwd, up)
        th, kn = smooth_for_detection(thigh, rate, smoothing_s), smooth_for_detection(knee, rate, smoothing_s)
        best = None
        for p in thigh_peaks(th, rate, 10.0):
            k_peak = knee_peak_near(kn, p, w)
            if best is None or kn[k_peak] > kn[best[1]]:
                best = (p, k_peak)
        if best is None:
            raise DataError(f"{motion_tsv}: marker angles of leg {s}: expected a swing (thigh peak)")
        onset, k_peak, end = swing_bounds(th, kn, best[0], w)
        toe, heel = (on_ground(f.format(s=s.lower())) for f in foot_points)
        before, after = np.flatnonzero(toe[:k_peak]), k_peak + np.flatnonzero(heel[k_peak:])
        if not before.size or not after.size:
            raise DataError(f"{motion_tsv}: foot markers of leg {s}: expected the foot on the ground before and "
                            "after its crossing swing")
        found[s] = {"leg": s, "onset_t_s": float(t[onset]), "end_t_s": float(t[end]),
                    "duration_s": float(t[end] - t[onset]),
                    "pelvis_speed_mps": float(speed[onset:end + 1].mean()), "knee_peak_deg": float(kn[k_peak]),
                    "toe_off_t_s": float(t[before[-1]]), "heel_strike_t_s": float(t[after[0]])}
    lead = min(found, key=lambda s: found[s]["onset_t_s"])
    return {"leading": found[lead], "trailing": found["R" if lead == "L" else "L"]}
