"""What the mocap importers (``trc.py``, ``c3d.py``) share: lab names -> canonical markers, units, vertical axis.

The vertical axis of a lab frame is not fixed (OpenSim files are y-up, Cortex setups often
z-up), so it is detected from the data: the axis along which the pelvis (iliac) markers sit
highest and vary least (see :func:`detect_vertical_axis`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from obstacle_phase.errors import RecordingError
from obstacle_phase.io.config import ImportConfig
from obstacle_phase.io.recording import MARKERS, MarkerFrames

AXES = ("x", "y", "z")

#: bound on a coordinate in the file's own unit (100 m in mm, 100 km in m): no capture volume comes near it,
#: so a value beyond is a damaged number ('78.19' -> '78e19'), which alone would decide the detected vertical
#: axis. A wrong unit header is found by the leg-length check of the importer instead.
MAX_ABS_POSITION = 1e5

#: length units seen in .trc / .c3d headers -> factor to mm
UNIT_TO_MM = {"mm": 1.0, "millimeters": 1.0, "millimetres": 1.0, "cm": 10.0, "m": 1000.0, "meters": 1000.0,
              "metres": 1000.0}


@dataclass
class MocapData:
    """Canonical markers of one mocap export: ``markers`` (F frames, M = len(MARKERS)), mm, lab frame."""

    markers: MarkerFrames
    rate_hz: float
    vertical_axis: str
    source: str


def normalize_label(label: str) -> str:
    """Label compared case- and punctuation-blind, without a c3d ``Subject:`` prefix."""
    label = label.strip().split(":")[-1]
    return re.sub(r"[\s._\-]", "", label).upper()


def map_markers(labels: list[str], config: ImportConfig, path: Path) -> list[int]:
    """Index in ``labels`` of each canonical marker (order of :data:`MARKERS`).

    Raises :class:`RecordingError` naming the file and the marker when none of its aliases is in the file.
    """
    norm = [normalize_label(lab) for lab in labels]
    out = []
    missing = []
    for m in MARKERS:
        for alias in config.marker_aliases[m]:
            key = normalize_label(alias)
            if key in norm:
                out.append(norm.index(key))
                break
        else:
            missing.append(m)
    if missing:
        expected = (f"one of {config.marker_aliases[missing[0]]}" if len(missing) == 1 else
                    "; ".join(f"{m}: one of {config.marker_aliases[m]}" for m in missing))
        raise RecordingError(f"{path}: marker{'s' if len(missing) > 1 else ''} {', '.join(missing)}: missing "
                             f"(expected {expected}; among the file's labels {labels}; add the lab's names under "
                             "marker_aliases in a YAML file passed with --import-config)")
    return out


def unit_factor_mm(unit: str, path: Path, field: str = "Units") -> float:
    """Factor from the file's length unit to mm; :class:`RecordingError` for an unknown unit."""
    key = unit.strip().lower()
    if key not in UNIT_TO_MM:
        raise RecordingError(f"{path}: field {field}: expected a length unit mm, cm or m, got {unit!r}")
    return UNIT_TO_MM[key]


def detect_vertical_axis(xyz_mm: np.ndarray, path: Path) -> str:
    """The lab's vertical axis (``"x"``, ``"y"``, ``"z"``, or ``"-y"`` etc. if it points down) from canonical
    markers ``xyz_mm`` (F, len(MARKERS), 3), mm.

    The pelvis markers sit highest and vary least along the vertical: for each axis the score is the iliac
    markers' mean height above the malleoli divided by the iliac markers' pooled spread (both sides, all
    frames), in absolute value. Measuring height relative to the malleoli makes the test independent of the lab origin; pooling
    both sides makes the medio-lateral axis (iliac markers ~250 mm apart) score low, and walking makes the
    progression axis spread over metres. The vertical scores ~30 (≈850 mm / ≈30 mm); the others stay near 0.
    """
    idx = {m: i for i, m in enumerate(MARKERS)}
    iliac = xyz_mm[:, [idx["R_ILIAC"], idx["L_ILIAC"]], :].reshape(-1, 3)
    mall = xyz_mm[:, [idx["R_MALLEOLUS"], idx["L_MALLEOLUS"]], :].reshape(-1, 3)
    if np.isnan(iliac).all(axis=0).any() or np.isnan(mall).all(axis=0).any():
        raise RecordingError(f"{path}: markers R_ILIAC/L_ILIAC/R_MALLEOLUS/L_MALLEOLUS: expected visible in "
                             "some frames (needed to detect the vertical axis)")
    above = np.nanmean(iliac, axis=0) - np.nanmean(mall, axis=0)
    spread = np.nanstd(iliac, axis=0) + 1.0  # +1 mm: a perfectly still synthetic marker cannot divide by 0
    score = np.abs(above) / spread
    best = int(np.argmax(score))
    # the pelvis is ~850 mm above the ankles and moves ~30 mm: require at least 3 spreads, and a clear winner
    if score[best] < 3.0 or np.sort(score)[-2] > 0.5 * score[best]:
        raise RecordingError(f"{path}: vertical axis: expected one axis with the pelvis clearly above the "
                             f"ankles and steady, got scores x={score[0]:.2f} y={score[1]:.2f} z={score[2]:.2f}")
    # a lab whose vertical axis points down (pelvis at negative values) is recorded as "-<axis>"
    return AXES[best] if above[best] > 0 else f"-{AXES[best]}"


def mocap_from_arrays(t_s: np.ndarray, labels: list[str], xyz: np.ndarray, factor_mm: float, rate_hz: float,
                      config: ImportConfig, path: Path) -> MocapData:
    """Canonical :class:`MocapData` from a file's labels and (F, L, 3) positions in the file's unit."""
    from obstacle_phase.io._bounds import MAX_TIMESTAMP_S

    t = np.asarray(t_s, dtype=float)
    late = ~(np.abs(t) <= MAX_TIMESTAMP_S)
    if late.any():
        i = int(np.flatnonzero(late)[0])
        raise RecordingError(f"{path}: frame {i}: time {t[i]:.6g} s (rate {rate_hz:g} Hz); expected a time within "
                             f"+-{MAX_TIMESTAMP_S:g} s (check the rate and the first frame number)")
    cols = map_markers(labels, config, path)
    xyz_mm = np.asarray(xyz, dtype=float)[:, cols, :] * factor_mm
    raw = np.asarray(xyz, dtype=float)[:, cols, :]
    far = np.abs(np.nan_to_num(raw, nan=0.0)) > MAX_ABS_POSITION
    if far.any():
        f, m, a = np.argwhere(far)[0]
        raise RecordingError(f"{path}: marker {MARKERS[m]} ({labels[cols[m]]!r}), frame {f}: expected coordinates "
                             f"within +-{MAX_ABS_POSITION:g} (file units) of the lab origin, or missing; got "
                             f"{float(raw[f, m, a]):.6g} on {AXES[a]}")
    # a required marker that is never visible would only fail far downstream (no angle, no event)
    unseen = [f"{m} ({labels[c]!r})" for m, c, seen in zip(MARKERS, cols, (~np.isnan(xyz_mm)).any(axis=(0, 2)))
              if not seen]
    if unseen:
        raise RecordingError(f"{path}: marker{'s' if len(unseen) > 1 else ''} {', '.join(unseen)}: missing in "
                             "every frame (expected each required marker visible in some frames)")
    axis = detect_vertical_axis(xyz_mm, path)
    return MocapData(markers=MarkerFrames(t_s=np.asarray(t_s, dtype=float), names=list(MARKERS),
                                          xyz_mm=xyz_mm),
                     rate_hz=float(rate_hz), vertical_axis=axis, source=path.name)
