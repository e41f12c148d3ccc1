"""Awinda sessions -> both legs' angles, both feet's heights, lead -> trail crossing pairs and level strides.

Layout: the upstream repository's, below the dataset root: ``Data/Awinda IMUs/<Test N>/MT_*_<ID>.txt`` (one
file per sensor) and ``Analysis/Setup/myIMUMappings.xml``. Every ``Test N`` folder present is a session; which
ones are used is the config's choice (:func:`resolve_split`): a named folder that is absent is an error, a
named folder the dataset registry does not pin is used with one warning line, a folder nobody named is never
read.

Pairs (:func:`detect_pairs`) come from the angles, not from the Dot labels (about 1 s off): every swing of
either leg is a thigh peak (prominence ``awinda.swing_prominence_deg``) with its Xu-style bounds
(:func:`obstacle_phase.swings.swing_bounds`: onset at the thigh minimum before the peak, end at the first
knee minimum after the knee's peak). A swing **leads** when its thigh peak exceeds
``lead_thigh_peak_min_deg`` and its knee ``lead_knee_peak_min_deg``; the **trailing** swing is the very next
swing of either leg when it is the other leg's, comes ``trail_delay_s_min``..``trail_delay_s_max`` after it
(peak to peak) and flexes the knee beyond ``trail_knee_peak_min_deg`` (the trailing limb flexes the knee far
more than the hip). In a pair the trailing leg plays the prosthesis and the leading one the sound side, so a
session gives pairs with either leg as the prosthesis. A trailing swing is never also a lead. **Level
strides** are the swings of neither kind with a thigh peak below ``level_thigh_peak_max_deg`` and a knee
below ``level_knee_peak_max_deg``: the "not a crossing" cases for the trigger.
"""

from __future__ import annotations

import logging
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from obstacle_phase.errors import ConfigError, DataError

log = logging.getLogger(__name__)

SESSIONS_DIR = "Data/Awinda IMUs"
MAPPING_XML = "Analysis/Setup/myIMUMappings.xml"
DATASET_NAME = "awinda-obstacle-laps"
LEGS = ("left", "right")


# ------------------------------------------------------------------------------------------ folders, split
def present_tests(root: str | os.PathLike) -> list[str]:
    """The ``Test N`` folder names under ``root/Data/Awinda IMUs`` holding ``MT_*.txt`` exports, sorted by N."""
    base = Path(root) / SESSIONS_DIR
    if not base.is_dir():
        return []
    names = [p.name for p in base.iterdir() if p.is_dir() and any(p.glob("MT_*.txt"))]
    return sorted(names, key=_test_key)


def _test_key(name: str):
    digits = "".join(c for c in name if c.isdigit())
    return (int(digits) if digits else 10**9, name)


def is_pinned_test(root: str | os.PathLike, test: str) -> bool:
    """True when every file of the test folder is one the dataset registry pins
    (:func:`obstacle_phase.datasets.registry.is_pinned`; the root must be the dataset's folder,
    ``.../awinda-obstacle-laps``). Whether their contents match the sha256 is the registry's verification."""
    from obstacle_phase.datasets.registry import is_pinned

    root = Path(root)
    return root.name == DATASET_NAME and is_pinned(root / SESSIONS_DIR / test, base=root.parent)


@dataclass(frozen=True)
class Split:
    train: tuple[str, ...]
    test: tuple[str, ...]
    unverified: tuple[str, ...]

    def of(self, test: str) -> str:
        return "train" if test in self.train else "test"

    @property
    def tests(self) -> tuple[str, ...]:
        return self.train + self.test


def resolve_split(root: str | os.PathLike, cfg, warn=None) -> Split:
    """``awinda.train_tests`` / ``awinda.test_tests`` checked against the folders present under ``root``.

    Raises :class:`ConfigError` (one line) for a named folder that is absent; a named folder the registry does
    not pin is used, with one warning line each (``warn``, default ``logging.warning``).
    """
    have = set(present_tests(root))
    for field_name in ("train_tests", "test_tests"):
        for name in getattr(cfg, field_name):
            if name not in have:
                raise ConfigError(f"awinda.{field_name}: folder {name!r} absent under "
                                  f"{Path(root) / SESSIONS_DIR} (present: {', '.join(sorted(have, key=_test_key)) or 'none'})")
    named = list(cfg.train_tests) + list(cfg.test_tests)
    unverified = tuple(n for n in named if not is_pinned_test(root, n))
    say = warn or log.warning
    for n in unverified:
        say(f"awinda: {n}: unverified (the dataset registry pins no file of this folder; used because it was "
            "named)")
    return Split(tuple(cfg.train_tests), tuple(cfg.test_tests), unverified)


def session_files(root: str | os.PathLike, tests) -> list[str]:
    """The files a run over ``tests`` reads (each test's ``MT_*.txt`` and the mapping), sorted."""
    root = Path(root)
    out = [str(p) for t in tests for p in sorted((root / SESSIONS_DIR / t).glob("MT_*.txt"))]
    return out + [str(root / MAPPING_XML)]


# ------------------------------------------------------------------------------------------ one session
def load_session(root: str | os.PathLike, test: str, cfg) -> pd.DataFrame:
    """Both legs' sagittal angles and both feet's heights of one test on its packet grid (40 Hz).

    Columns: ``t_s``, ``packet_counter``, ``{left,right}_{thigh,shank,knee}_deg``
    (:func:`obstacle_phase.io.awinda.sagittal_angles`), ``{left,right}_foot_height_mm`` and
    ``{left,right}_foot_stance`` (:func:`obstacle_phase.realimu.foot.foot_height_mm`, moved onto the grid by
    packet counter).
    """
    from obstacle_phase.io.awinda import load_awinda_session, sagittal_angles
    from obstacle_phase.realimu.foot import foot_height_mm

    root = Path(root)
    session = load_awinda_session(root / SESSIONS_DIR / test, root / MAPPING_XML)
    angles = sagittal_angles(session)
    grid = angles["packet_counter"].to_numpy(float)
    for leg in LEGS:
        name = f"{leg}_foot"
        if name not in session:
            raise DataError(f"{root / SESSIONS_DIR / test}: segment {name}: missing (expected both foot sensors "
                            "for the sound foot's height)")
        s = session[name]
        h, stance = foot_height_mm(s.t_s, s.quat_wxyz, s.acc_mps2, s.rate_hz, cfg)
        pc = s.packet_counter.astype(float)
        angles[f"{leg}_foot_height_mm"] = np.interp(grid, pc, h)
        angles[f"{leg}_foot_stance"] = np.interp(grid, pc, stance.astype(float)) > 0.5
    angles.insert(0, "test", test)
    return angles


# ------------------------------------------------------------------------------------------ pairs
@dataclass
class SwingEvent:
    """One swing of one leg (indices into the session's grid; times on its clock, s)."""

    leg: str
    start: int  # stream start: the end of the same leg's previous swing (heel strike), or -1
    onset: int
    knee_peak: int
    peak: int
    end: int
    thigh_peak_deg: float
    knee_peak_deg: float


def find_swings(angles: pd.DataFrame, cfg) -> list[SwingEvent]:
    """Every swing of both legs (thigh peaks), sorted by peak time."""
    from obstacle_phase.swings import swing_bounds, thigh_peaks

    t = angles["t_s"].to_numpy(float)
    rate = round(1.0 / float(np.median(np.diff(t))), 6)
    w = max(2, round(cfg.window_s * rate))
    out = []
    for leg in LEGS:
        th = angles[f"{leg}_thigh_deg"].to_numpy(float)
        kn = angles[f"{leg}_knee_deg"].to_numpy(float)
        prev_end = -1
        for p in thigh_peaks(th, rate, cfg.swing_prominence_deg):
            onset, k_peak, end = swing_bounds(th, kn, int(p), w)
            out.append(SwingEvent(leg, prev_end, onset, k_peak, int(p), end, float(th[p]), float(kn[k_peak])))
            prev_end = end
    out.sort(key=lambda s: s.peak)
    return out


def _usable(s: SwingEvent) -> bool:
    return 0 <= s.start < s.onset < s.knee_peak <= s.end and s.onset < s.peak


def detect_pairs(angles: pd.DataFrame, cfg) -> tuple[list[tuple[SwingEvent, SwingEvent]], list[SwingEvent]]:
    """``(pairs, level)``: the lead -> trail crossing pairs and the level strides (module docstring)."""
    for col in ("t_s", *(f"{leg}_{j}_deg" for leg in LEGS for j in ("thigh", "knee"))):
        if col not in angles.columns:
            raise DataError(f"Awinda angles: column '{col}' missing (expected load_session's table)")
    t = angles["t_s"].to_numpy(float)
    swings = find_swings(angles, cfg)
    pairs, used = [], set()
    for i, s in enumerate(swings[:-1]):
        if i in used:
            continue
        if s.thigh_peak_deg < cfg.lead_thigh_peak_min_deg or s.knee_peak_deg < cfg.lead_knee_peak_min_deg:
            continue
        n = swings[i + 1]
        delay = t[n.peak] - t[s.peak]
        if (n.leg != s.leg and cfg.trail_delay_s_min <= delay <= cfg.trail_delay_s_max
                and n.knee_peak_deg >= cfg.trail_knee_peak_min_deg and n.thigh_peak_deg < s.thigh_peak_deg
                and _usable(n) and s.onset < s.end):
            pairs.append((s, n))
            used.update((i, i + 1))
    level = [s for i, s in enumerate(swings) if i not in used and _usable(s)
             and s.thigh_peak_deg < cfg.level_thigh_peak_max_deg and s.knee_peak_deg < cfg.level_knee_peak_max_deg]
    return pairs, level


PAIR_COLUMNS = ["pair_id", "test", "split", "prosthesis", "sound", "lead_onset_t_s", "lead_peak_t_s",
                "lead_end_t_s", "lead_thigh_peak_deg", "lead_knee_peak_deg", "stream_start_t_s", "onset_t_s",
                "peak_t_s", "end_t_s", "thigh_peak_deg", "knee_peak_deg", "swing_duration_s", "delay_s"]
LEVEL_COLUMNS = ["stride_id", "test", "split", "leg", "stream_start_t_s", "onset_t_s", "peak_t_s", "end_t_s",
                 "thigh_peak_deg", "knee_peak_deg"]


def pairs_table(angles: pd.DataFrame, cfg, split: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The session's pairs and level strides as tables (:data:`PAIR_COLUMNS`, :data:`LEVEL_COLUMNS`)."""
    test = str(angles["test"].iloc[0]) if "test" in angles.columns else "session"
    t = angles["t_s"].to_numpy(float)
    pairs, level = detect_pairs(angles, cfg)
    rows = []
    for k, (a, b) in enumerate(pairs):
        rows.append({"pair_id": f"{test}/{k:03d}", "test": test, "split": split, "prosthesis": b.leg,
                     "sound": a.leg, "lead_onset_t_s": t[a.onset], "lead_peak_t_s": t[a.peak],
                     "lead_end_t_s": t[a.end], "lead_thigh_peak_deg": a.thigh_peak_deg,
                     "lead_knee_peak_deg": a.knee_peak_deg, "stream_start_t_s": t[b.start],
                     "onset_t_s": t[b.onset], "peak_t_s": t[b.peak], "end_t_s": t[b.end],
                     "thigh_peak_deg": b.thigh_peak_deg, "knee_peak_deg": b.knee_peak_deg,
                     "swing_duration_s": t[b.end] - t[b.onset], "delay_s": t[b.peak] - t[a.peak]})
    lv = [{"stride_id": f"{test}/L{k:03d}", "test": test, "split": split, "leg": s.leg,
           "stream_start_t_s": t[s.start], "onset_t_s": t[s.onset], "peak_t_s": t[s.peak], "end_t_s": t[s.end],
           "thigh_peak_deg": s.thigh_peak_deg, "knee_peak_deg": s.knee_peak_deg} for k, s in enumerate(level)]
    return (pd.DataFrame(rows, columns=PAIR_COLUMNS), pd.DataFrame(lv, columns=LEVEL_COLUMNS))


def as_dict(s: SwingEvent) -> dict:
    return asdict(s)
