"""Real exports -> one trial recording (``obstacle-phase import``).

A mocap file (``.trc`` or ``.c3d``), an Xsens MT Manager export of the right-ankle IMU and the trial's
metadata (subject from a ``subjects.csv``, obstacle size in mm, lead limb, IMU clock offset) become one
:class:`~obstacle_phase.io.recording.Recording`, written to ``<out_dir>/<subject>/<trial>.mcap``. Each sensor
keeps its own clock (both start at 0 s at their first sample); ``imu_clock_offset_s`` (IMU time minus mocap
time for the same instant, s) is the user's, e.g. from a synchronisation event.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

from obstacle_phase.errors import RecordingError
from obstacle_phase.io.config import ImportConfig
from obstacle_phase.io.markers import MocapData
from obstacle_phase.io.recording import Recording, TrialMeta
from obstacle_phase.io.subjects import read_subjects

#: subject ids and trial names become path components: keep them portable
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")

MOCAP_SUFFIXES = (".trc", ".c3d", ".tsv")

#: accepted ratio of the markers' iliac-crest-to-malleolus distance (median over frames, both sides) to the
#: subject's leg length: the two differ by the landmark offsets (~5 %) and knee flexion in swing (~10 %); a
#: wrong length unit in the header is off by 10x or 1000x. The import refuses (it does not guess a unit).
LEG_RATIO_RANGE = (0.5, 2.0)
#: the mocap and IMU exports of one trial must last within this factor of each other (the IMU is usually
#: started a little before and stopped a little after the mocap); beyond it they are not the same trial
MAX_DURATION_RATIO = 3.0


@dataclass
class TrialInfo:
    """What the user states about one trial (lengths in mm, offset in s)."""

    subject: str
    trial: str
    obstacle_height_mm: float
    obstacle_length_mm: float
    obstacle_distance_mm: float
    lead_limb: str = "right"
    imu_clock_offset_s: float = 0.0
    #: the leg length when there is no subjects table (e.g. measured from the markers), mm
    leg_length_mm: float | None = None
    #: how each value was obtained (recorded in ``meta.extra['trial_notes']``)
    notes: dict | None = None


def read_mocap(path: str | os.PathLike, config: ImportConfig | None = None) -> MocapData:
    """A ``.trc``, ``.c3d`` or BIDS ``*_motion.tsv`` file (chosen by suffix) as canonical markers in mm."""
    path = Path(path)
    suffix = path.suffix.lower()
    if not path.is_file():
        raise RecordingError(f"{path}: file: missing (expected a mocap export .trc, .c3d or BIDS _motion.tsv)")
    if suffix == ".tsv":
        from obstacle_phase.io.bids import read_bids_mocap

        return read_bids_mocap(path, config).mocap
    if suffix == ".trc":
        from obstacle_phase.io.trc import read_trc

        return read_trc(path, config)
    if suffix == ".c3d":
        from obstacle_phase.io.c3d import read_c3d

        return read_c3d(path, config)
    raise RecordingError(f"{path}: file type: expected a mocap export ending in .trc, .c3d or _motion.tsv, "
                         f"got {suffix!r}")


def _check_info(info: TrialInfo, where: str) -> None:
    for name in ("subject", "trial"):
        v = getattr(info, name)
        if not isinstance(v, str) or not _NAME_RE.match(v):
            raise RecordingError(f"{where}: field {name}: expected a name of letters, digits, '_', '-', '.', "
                                 f"got {v!r}")
    for name, low in (("obstacle_height_mm", 0.0), ("obstacle_length_mm", 0.0)):
        v = getattr(info, name)
        if not (math.isfinite(v) and v > low):
            raise RecordingError(f"{where}: field {name}: expected a length > 0 mm, got {v!r}")
    if not (math.isfinite(info.obstacle_distance_mm) and info.obstacle_distance_mm >= 0):
        raise RecordingError(f"{where}: field obstacle_distance_mm: expected a distance >= 0 mm, "
                             f"got {info.obstacle_distance_mm!r}")
    if info.lead_limb not in ("right", "left"):
        raise RecordingError(f"{where}: field lead_limb: expected 'right' or 'left', got {info.lead_limb!r}")
    if not math.isfinite(info.imu_clock_offset_s):
        raise RecordingError(f"{where}: field imu_clock_offset_s: expected a finite number of seconds")


def _check_leg_length(mocap: MocapData, path: Path, leg_mm: float, subject: str,
                      subjects_path: Path | str) -> None:
    """Refuse markers whose scale disagrees with the subject's leg length (see :data:`LEG_RATIO_RANGE`)."""
    import numpy as np

    m = mocap.markers
    d = np.concatenate([np.linalg.norm(m.marker(f"{s}_ILIAC") - m.marker(f"{s}_MALLEOLUS"), axis=1)
                        for s in ("R", "L")])
    d = d[np.isfinite(d)]
    field = {".c3d": "POINT:UNITS", ".tsv": "units (channels.tsv)"}.get(path.suffix.lower(), "Units")
    if d.size == 0:
        raise RecordingError(f"{path}: markers ILIAC/MALLEOLUS: expected a frame where a side's iliac and "
                             "malleolus markers are both visible (to check the length unit)")
    seg = float(np.median(d))
    ratio = seg / leg_mm
    lo, hi = LEG_RATIO_RANGE
    if not lo <= ratio <= hi:
        raise RecordingError(f"{path}: field {field}: the iliac-to-malleolus distance (median {seg:.4g} mm) is "
                             f"{ratio:.3g} x subject {subject}'s leg length {leg_mm:g} mm in {subjects_path}; "
                             f"expected {lo:g}-{hi:g} x (a wrong length unit in the header?)")


def _check_durations(mocap: MocapData, xs, mocap_path: Path, imu_path: Path) -> None:
    """Refuse a mocap and an IMU export whose durations differ by more than :data:`MAX_DURATION_RATIO`."""
    dm = float(mocap.markers.t_s[-1] - mocap.markers.t_s[0])
    di = float(xs.imu.t_s[-1] - xs.imu.t_s[0])
    if not (dm > 0 and di > 0 and max(dm, di) <= MAX_DURATION_RATIO * min(dm, di)):
        raise RecordingError(f"{mocap_path} + {imu_path}: duration: mocap {dm:.3f} s and IMU {di:.3f} s; "
                             f"expected the two exports of one trial to last within {MAX_DURATION_RATIO:g}x of "
                             "each other")


def read_imu(path: str | os.PathLike, config: ImportConfig | None = None):
    """An Xsens MT Manager export, or a BIDS IMU ``*_motion.tsv`` (by suffix), as
    :class:`~obstacle_phase.io.xsens.XsensData`."""
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: file: missing (expected an IMU export: Xsens .txt/.csv or BIDS "
                             "_motion.tsv)")
    if path.name.endswith("_motion.tsv"):
        from obstacle_phase.io.bids import read_bids_imu

        return read_bids_imu(path, config)
    from obstacle_phase.io.xsens import read_xsens

    return read_xsens(path, config)


def build_recording(mocap_path: str | os.PathLike, imu_path: str | os.PathLike | None, info: TrialInfo,
                    subjects_path: str | os.PathLike | None, config: ImportConfig | None = None) -> Recording:
    """Read the two exports and the subject's row, and assemble the trial's :class:`Recording`.

    The leg length comes from ``subjects_path`` (an unknown subject is a one-line error naming that file), or
    from ``info.leg_length_mm`` when ``subjects_path`` is None;
    rates are the files' own (.trc DataRate / c3d POINT:RATE / BIDS SamplingFrequency, Xsens header rate);
    the mocap vertical axis is the detected one; the IMU's global frame is ENU (z up). ``imu_path`` None:
    a mocap-only recording (no IMU samples; the ``angles`` stage takes the sound-ankle height from the
    R_MALLEOLUS marker, ``meta.extra['ankle_height_source']`` says so). A BIDS mocap file records how each
    landmark was found (``meta.extra['landmarks']``: a marker, or a virtual knee point) and any unit it
    corrected.
    """
    from obstacle_phase.io.recording import ANKLE_FROM_MARKER, no_imu

    config = config or ImportConfig()
    _check_info(info, f"trial {info.subject}/{info.trial}")
    if subjects_path is None:
        if info.leg_length_mm is None or not (math.isfinite(info.leg_length_mm) and info.leg_length_mm > 0):
            raise RecordingError(f"trial {info.subject}/{info.trial}: field leg_length_mm: expected a length > 0 "
                                 f"mm when no subjects table is given, got {info.leg_length_mm!r}")
        leg = float(info.leg_length_mm)
    else:
        leg = float(read_subjects(subjects_path).get(info.subject).leg_length_mm)
    extra: dict = {"mocap_file": Path(mocap_path).name, "vertical_axis_detected": True}
    if info.notes:
        extra["trial_notes"] = dict(info.notes)
    if Path(mocap_path).suffix.lower() == ".tsv" and Path(mocap_path).is_file():
        from obstacle_phase.io.bids import read_bids_mocap

        bm = read_bids_mocap(mocap_path, config)
        mocap = bm.mocap
        extra["landmarks"] = bm.landmarks
        if bm.notes:
            extra["mocap_notes"] = bm.notes
        if bm.obstacle_markers_height_mm is not None:
            extra["obstacle_markers_height_mm"] = round(bm.obstacle_markers_height_mm, 1)
    else:
        mocap = read_mocap(mocap_path, config)
    _check_leg_length(mocap, Path(mocap_path), leg, info.subject,
                      Path(subjects_path) if subjects_path is not None else "the trial's leg_length_mm")
    if imu_path is None:
        imu, imu_rate = no_imu(), float(mocap.rate_hz)  # the ankle-height signal is the marker's
        extra["imu_file"] = None
        extra["ankle_height_source"] = ANKLE_FROM_MARKER
    else:
        xs = read_imu(imu_path, config)
        _check_durations(mocap, xs, Path(mocap_path), Path(imu_path))
        imu, imu_rate = xs.imu, float(xs.rate_hz)
        extra.update({"imu_file": Path(imu_path).name, "imu_orientation_source": xs.orientation_source,
                      "imu_free_acc_source": xs.free_acc_source, "imu_gyro_source": xs.gyro_source,
                      "ankle_height_source": "imu"})
        if xs.notes:
            extra["imu_notes"] = xs.notes
    meta = TrialMeta(
        subject=info.subject,
        trial=info.trial,
        leg_length_mm=leg,
        obstacle_height_mm=float(info.obstacle_height_mm),
        obstacle_length_mm=float(info.obstacle_length_mm),
        obstacle_distance_mm=float(info.obstacle_distance_mm),
        lead_limb=info.lead_limb,
        mocap_rate_hz=float(mocap.rate_hz),
        imu_rate_hz=imu_rate,
        imu_clock_offset_s=float(info.imu_clock_offset_s),
        vertical_axis=mocap.vertical_axis,
        source=Path(mocap_path).name + (f"+{Path(imu_path).name}" if imu_path is not None else ""),
        extra=extra,
    )
    return Recording(meta=meta, markers=mocap.markers, imu=imu)


def import_trial(mocap_path: str | os.PathLike, imu_path: str | os.PathLike | None, info: TrialInfo,
                 subjects_path: str | os.PathLike | None, out_dir: str | os.PathLike = "data/raw",
                 config: ImportConfig | None = None, overwrite: bool = False) -> Path:
    """Import one trial and write ``<out_dir>/<subject>/<trial>.mcap`` atomically; returns that path.

    An existing file is kept (``RecordingError``) unless ``overwrite``. Nothing is written when any input is
    bad.
    """
    from obstacle_phase.io.mcap_format import read_recording, write_recording

    _check_info(info, f"trial {info.subject}/{info.trial}")
    out = Path(out_dir) / info.subject / f"{info.trial}.mcap"
    if out.exists() and not overwrite:
        raise RecordingError(f"{out}: file: exists (expected a new trial; pass --force to overwrite)")
    rec = build_recording(mocap_path, imu_path, info, subjects_path, config)
    write_recording(out, rec)
    try:
        read_recording(out)  # what was written must read back under the reader's validation
    except RecordingError:
        out.unlink(missing_ok=True)
        raise
    return out
