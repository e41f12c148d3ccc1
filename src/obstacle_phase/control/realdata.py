"""The controller over real continuous walks: the Awinda laps.

:func:`awinda_inputs` turns one MT Manager recording (8 Xsens MTw2 at 40 Hz: thighs, shanks, feet, pelvis, torso)
into the controller's inputs for a chosen prosthetic side: that side's thigh and knee
(:func:`obstacle_phase.io.awinda.sagittal_angles`) and the other (sound) foot's height
(:func:`obstacle_phase.realimu.foot.foot_height_mm`), by strapdown integration of its IMU's vertical free
acceleration (the sensor's acceleration, its bias removed, rotated into ENU by its quaternion, gravity removed)
with zero-velocity updates (:func:`obstacle_phase.kinematics.zupt_mask` on the
angular rate derived from the quaternions, there is no gyroscope column, and the free acceleration;
:func:`obstacle_phase.kinematics.strapdown_height_m`). Like the replay's, that height is an offline estimate.

:func:`stride_outcomes` scores a run: each prosthetic stride (a thigh maximum of prominence
``min_prominence_deg``) is a crossing stride when its peak exceeds ``crossing_peak_deg`` (the dataset's own
description: crossing strides peak at 45-90 deg, level strides at 20-40 deg; the Dot labels are about 1 s off),
and the controller's state at that peak says what it did: ``hits`` (crossing strides run as crossings),
``misses`` (crossing strides run as level walking or stance) and ``false_alarms`` (level strides run as
crossings).
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np


def awinda_inputs(folder: Path | str, mapping_xml: Path | str, prosthetic: str = "left",
                  gyro_threshold_radps: float = 1.0, acc_threshold_mps2: float = 2.0, window_s: float = 0.15,
                  min_stance_s: float = 0.05) -> dict:
    """``{t_s, thigh_deg, knee_deg, ankle_height_mm, rate_hz}`` of one recording, the sound side = the other."""
    from obstacle_phase.errors import DataError
    from obstacle_phase.io.awinda import load_awinda_session, sagittal_angles
    from obstacle_phase.realimu.foot import foot_height_mm

    if prosthetic not in ("left", "right"):
        raise DataError(f"prosthetic: expected 'left' or 'right', got {prosthetic!r}")
    sound = "right" if prosthetic == "left" else "left"
    session = load_awinda_session(folder, mapping_xml)
    if f"{sound}_foot" not in session:
        raise DataError(f"{folder}: no {sound}_foot sensor in the recording; expected it for the sound ankle height")
    angles = sagittal_angles(session)
    foot = session[f"{sound}_foot"]
    # the accelerometer's bias removed first (realimu.foot: the left foot sensor reads 11.7-13.3 m/s^2 at rest,
    # without it Test 6 has no stance below acc_threshold_mps2 at all)
    cfg = SimpleNamespace(zupt_gyro_threshold_radps=gyro_threshold_radps, zupt_acc_threshold_mps2=acc_threshold_mps2,
                          zupt_window_s=window_s, zupt_min_stance_s=min_stance_s)
    height_mm, _ = foot_height_mm(foot.t_s, foot.quat_wxyz, foot.acc_mps2, float(foot.rate_hz), cfg)
    t = angles["t_s"].to_numpy(float)
    return {"t_s": t, "thigh_deg": angles[f"{prosthetic}_thigh_deg"].to_numpy(float),
            "knee_deg": angles[f"{prosthetic}_knee_deg"].to_numpy(float),
            "ankle_height_mm": np.interp(t, np.asarray(foot.t_s, float), height_mm), "rate_hz": float(foot.rate_hz)}


def stride_outcomes(t_s, thigh_deg, states, crossing_peak_deg: float = 45.0, min_prominence_deg: float = 15.0,
                    min_distance_s: float = 0.5) -> dict:
    """Hits, misses and false alarms of a run (module docstring), with the stride times of each."""
    from scipy.signal import find_peaks

    t = np.asarray(t_s, float)
    th = np.asarray(thigh_deg, float)
    st = np.asarray(states)
    rate = 1.0 / float(np.median(np.diff(t)))
    peaks, _ = find_peaks(th, prominence=min_prominence_deg, distance=max(1, round(min_distance_s * rate)))
    out = {"strides": len(peaks), "crossing_strides": 0, "hits": [], "misses": [], "false_alarms": []}
    for i in peaks:
        crossing = th[i] > crossing_peak_deg
        out["crossing_strides"] += int(crossing)
        ran_crossing = st[i] == "crossing"
        if crossing and ran_crossing:
            out["hits"].append(float(t[i]))
        elif crossing:
            out["misses"].append(float(t[i]))
        elif ran_crossing:
            out["false_alarms"].append(float(t[i]))
    return out


def walking_passes(folder: Path | str, mapping_xml: Path | str, min_pass_s: float = 3.0,
                   smooth_s: float = 1.0) -> list[tuple[float, float]]:
    """The laps' straight passes, ``[(t0_s, t1_s), ...]``, from the pelvis sensor's heading: the heading (of the
    sensor axis that stays most horizontal) smoothed over ``smooth_s``, rounded to half turns from its start;
    a pass is a run of one half-turn count lasting ``min_pass_s`` or more (the turns between are left out)."""
    from scipy.ndimage import median_filter
    from scipy.spatial.transform import Rotation

    from obstacle_phase.errors import DataError
    from obstacle_phase.io.awinda import load_awinda_session

    session = load_awinda_session(folder, mapping_xml)
    if "pelvis" not in session:
        raise DataError(f"{folder}: no pelvis sensor in the recording; expected it for the walking direction")
    p = session["pelvis"]
    t = np.asarray(p.t_s, float)
    rot = Rotation.from_quat(np.asarray(p.quat_wxyz)[:, [1, 2, 3, 0]])
    axes = [rot.apply(a) for a in np.eye(3)]
    v = min(axes, key=lambda a: float(np.median(np.abs(a[:, 2]))))
    heading = np.degrees(np.unwrap(np.arctan2(v[:, 1], v[:, 0])))
    heading = median_filter(heading, size=max(1, round(smooth_s * float(p.rate_hz))), mode="nearest")
    half_turns = np.round((heading - heading[0]) / 180.0).astype(int)
    out, i0 = [], 0
    for i in range(1, len(t) + 1):
        if i == len(t) or half_turns[i] != half_turns[i0]:
            if t[i - 1] - t[i0] >= min_pass_s:
                out.append((float(t[i0]), float(t[i - 1])))
            i0 = i
    return out


def stride_thigh_features(t_s, thigh_deg, rate_window_s: float = 0.05, min_prominence_deg: float = 15.0,
                          min_distance_s: float = 0.5):
    """Per stride (thigh maximum, as :func:`stride_outcomes` finds them): ``(t_peak_s, peak_deg,
    max_rate_deg_s)``, the rate the fastest rise between the preceding minimum and the peak, each sample
    against the latest one at least ``rate_window_s`` before it (what the controller's "thigh" trigger
    compares with ``trigger_thigh_rate_deg_s``)."""
    from scipy.signal import find_peaks

    t = np.asarray(t_s, float)
    th = np.asarray(thigh_deg, float)
    rate = 1.0 / float(np.median(np.diff(t)))
    peaks, _ = find_peaks(th, prominence=min_prominence_deg, distance=max(1, round(min_distance_s * rate)))
    rows = []
    for i in peaks:
        j = i
        while j > 0 and th[j - 1] < th[j]:
            j -= 1
        best = 0.0
        for k in range(j + 1, i + 1):
            back = int(np.searchsorted(t, t[k] - rate_window_s, side="right")) - 1
            if back >= 0:
                best = max(best, (th[k] - th[back]) / (t[k] - t[back]))
        rows.append((float(t[i]), float(th[i]), best))
    return np.array(rows).reshape(-1, 3)


def outcomes_by_pass(outcomes: dict, passes, crossing_peaks_s) -> list[dict]:
    """:func:`stride_outcomes` split by pass: ``[{"pass", "t0_s", "t1_s", "crossings", "hits", "misses",
    "false_alarms"}]``, plus a row ``"outside"`` for strides in no pass (standing, turns)."""
    passes = [(float(a), float(b)) for a, b in passes]

    def row(name, lo, hi, sel):
        return {"pass": name, "t0_s": lo, "t1_s": hi, "crossings": len(sel(crossing_peaks_s)),
                "hits": len(sel(outcomes["hits"])), "misses": len(sel(outcomes["misses"])),
                "false_alarms": len(sel(outcomes["false_alarms"]))}

    rows = [row(str(k + 1), t0, t1, lambda x, t0=t0, t1=t1: [v for v in x if t0 <= v <= t1])
            for k, (t0, t1) in enumerate(passes)]
    rows.append(row("outside", math.nan, math.nan,
                    lambda x: [v for v in x if not any(a <= v <= b for a, b in passes)]))
    return rows
