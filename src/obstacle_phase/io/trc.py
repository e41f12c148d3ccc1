"""Motion Analysis Cortex / OpenSim ``.trc`` (Track Row Column) marker files.

Layout and quirks::

    PathFileType  4  (X/Y/Z)  <file name>
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
    60.00     60.00           900    41          mm     60.00         1                       900
    Frame#  Time  R.ASIS  <empty>  <empty>  L.ASIS ...
            X1  Y1  Z1  X2 ...
    (blank line)
    1  0.000000  617.24 ...

Tab separated (Cortex, OpenSim) or comma separated (some tools): the delimiter is detected from the second
line. Counts may be space padded; lines may end with a trailing delimiter; each marker name is followed by two
empty cells; a missing marker is an empty cell or ``NaN``; a data row may be shorter than the header (its
missing trailing markers are occluded). Units ``mm``, ``cm`` or ``m``. Timestamps are derived from ``Frame#``
and ``DataRate`` (the Time column is rounded, e.g. 0.017 s at 60 Hz) and checked against Time within
``ImportConfig.trc_time_tolerance_frames`` of a frame; the frame numbering may start at 0 or 1
(``OrigDataStartFrame``). The vertical axis is detected (:func:`obstacle_phase.io.markers.detect_vertical_axis`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from obstacle_phase.errors import RecordingError
from obstacle_phase.io._bounds import CUT_CHECK_ROWS, MAX_TIMESTAMP_S, check_last_row_not_cut
from obstacle_phase.io.config import ImportConfig
from obstacle_phase.io.markers import MocapData, mocap_from_arrays, unit_factor_mm

_HEADER_KEYS = ("DataRate", "NumFrames", "NumMarkers", "Units")
_MISSING = {"", "nan", "-nan", "NaN", "NAN", "null"}


def _cell_float(text: str) -> float:
    if text in _MISSING or text.lower() == "nan":
        return math.nan
    return float(text)


def _header_values(key_line: str, value_line: str, delim: str) -> dict[str, str]:
    """Header key -> value of lines 2 and 3.

    Some writers separate the values (or keys) with runs of tabs (``60.0<TAB><TAB>60.0 ...``, e.g. the
    MATLAB writer of OpenSim's ``rajagopal_walk.trc``): when the cells do not pair one to one, runs of the
    delimiter collapse. A key that is absent stays absent (and is reported as missing).
    """
    def split(line: str) -> list[str]:
        c = [x.strip() for x in line.split(delim)]
        while c and c[-1] == "":
            c.pop()
        return c

    keys, vals = split(key_line), split(value_line)
    if len(keys) != len(vals) or "" in keys:
        keys = [k for k in keys if k]
        collapsed = [v for v in vals if v]
        if len(collapsed) == len(keys):
            vals = collapsed
    return {k: v for k, v in zip(keys, vals) if k}


def read_trc(path: str | os.PathLike, config: ImportConfig | None = None) -> MocapData:
    """Read a ``.trc`` file into canonical markers in mm with detected vertical axis.

    Returns
    -------
    MocapData with ``markers.t_s`` (F,) s from Frame#/DataRate (0 at frame OrigDataStartFrame's numbering
    origin), ``markers.xyz_mm`` (F, 6, 3) mm (NaN where missing), ``rate_hz`` = DataRate.

    Raises
    ------
    RecordingError
        one line naming the file, the line/field and what was expected.
    """
    config = config or ImportConfig()
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig", errors="replace")
    except OSError as exc:
        raise RecordingError(f"{path}: file: unreadable ({exc.strerror}); expected a .trc marker file") from None
    lines = text.splitlines()
    if len(lines) < 5 or not lines[0].startswith("PathFileType"):
        raise RecordingError(f"{path}: line 1: expected a .trc header starting with 'PathFileType'")
    delim = "\t" if "\t" in lines[1] else ","

    def cells(line: str) -> list[str]:
        return [c.strip() for c in line.split(delim)]

    header = _header_values(lines[1], lines[2], delim)
    for k in _HEADER_KEYS:
        if k not in header or not header[k]:
            raise RecordingError(f"{path}: line 3, field {k}: missing (expected the .trc header values)")
    try:
        rate_hz = float(header["DataRate"])
        n_frames = int(float(header["NumFrames"]))
        n_markers = int(float(header["NumMarkers"]))
    except ValueError:
        raise RecordingError(f"{path}: line 3: expected numbers for DataRate, NumFrames, NumMarkers, got "
                             f"{header['DataRate']!r}, {header['NumFrames']!r}, {header['NumMarkers']!r}") from None
    if not (rate_hz > 0 and math.isfinite(rate_hz)):
        raise RecordingError(f"{path}: line 3, field DataRate: expected a rate > 0 Hz, got {header['DataRate']!r}")
    factor = unit_factor_mm(header["Units"], path)

    name_row = cells(lines[3])
    if len(name_row) < 2 or name_row[0] != "Frame#":
        raise RecordingError(f"{path}: line 4: expected 'Frame#', 'Time' then marker names")
    # each name sits at column 2 + 3 i, followed by two empty cells
    labels = [name_row[c] for c in range(2, len(name_row), 3) if name_row[c]]
    stray = [c for c in range(2, len(name_row)) if (c - 2) % 3 and name_row[c]]
    if stray:
        raise RecordingError(f"{path}: line 4, column {stray[0] + 1}: expected two empty cells after each "
                             f"marker name, got {name_row[stray[0]]!r}")
    if len(labels) != n_markers:
        raise RecordingError(f"{path}: line 3, field NumMarkers: expected {len(labels)} (names on line 4), "
                             f"got {n_markers}")

    # data starts after the X1/Y1/Z1 row and the (usually present) blank line
    start = 5
    while start < len(lines) and not lines[start].strip():
        start += 1
    rows = [(i + 1, ln) for i, ln in enumerate(lines[start:], start) if ln.strip()]
    if len(rows) != n_frames:
        raise RecordingError(f"{path}: field NumFrames: expected {n_frames} data rows (header), got {len(rows)}"
                             + (" (truncated file?)" if len(rows) < n_frames else ""))
    width = 2 + 3 * n_markers
    frame_no = np.empty(n_frames, dtype=np.int64)
    time_col = np.empty(n_frames)
    xyz = np.full((n_frames, width - 2), np.nan)
    for r, (line_no, ln) in enumerate(rows):
        c = cells(ln)
        while len(c) > width and c[-1] == "":
            c.pop()  # trailing delimiter(s)
        if len(c) > width:
            raise RecordingError(f"{path}: line {line_no}: expected at most {width} cells "
                                 f"(Frame#, Time, 3 x {n_markers} markers), got {len(c)}")
        try:
            frame = float(c[0])
            frame_no[r] = int(frame) if abs(frame) < 2.0**62 else np.iinfo(np.int64).max
            time_col[r] = float(c[1])
        except (ValueError, IndexError, OverflowError):
            raise RecordingError(f"{path}: line {line_no}, field Frame#/Time: expected numbers, got "
                                 f"{c[:2]!r}") from None
        try:
            # a short row: the markers past its end are missing (occluded)
            xyz[r, : len(c) - 2] = [_cell_float(v) for v in c[2:]]
        except ValueError as exc:
            raise RecordingError(f"{path}: line {line_no}: expected numbers, empty cells or NaN for marker "
                                 f"coordinates, {exc}") from None
    if not text.endswith(("\n", "\r")):
        # a file cut inside its last row: a short row would pass as occluded markers and a cut number
        # ("-411.456" -> "-41") as a value, so a last row without its line break is never trusted
        raise RecordingError(f"{path}: line {rows[-1][0]}: expected the last data row to end with a line break "
                             "(the file looks cut mid-row; export it again)")
    if len(rows) > 2:  # cut mid-number, then given a line break: the last row's number formats
        names = ["Frame#", "Time"] + [f"{lab} {ax}" for lab in labels for ax in "XYZ"]
        check_last_row_not_cut(path, [cells(ln) for _, ln in rows[-CUT_CHECK_ROWS - 1:-1]], cells(rows[-1][1]),
                               rows[-1][0], names)
    bad_t = ~(np.abs(time_col) <= MAX_TIMESTAMP_S)
    if bad_t.any():
        i = int(np.flatnonzero(bad_t)[0])
        raise RecordingError(f"{path}: line {rows[i][0]}, field Time: {time_col[i]!r}; expected a time within "
                             f"+-{MAX_TIMESTAMP_S:g} s")
    bad_f = ~(np.abs(frame_no / rate_hz) <= MAX_TIMESTAMP_S)
    if bad_f.any():
        i = int(np.flatnonzero(bad_f)[0])
        raise RecordingError(f"{path}: line {rows[i][0]}, field Frame#: {frame_no[i]}; expected a frame number "
                             f"within +-{MAX_TIMESTAMP_S:g} s at DataRate {rate_hz:g} Hz")
    if n_frames and np.any(np.diff(frame_no) <= 0):
        i = int(np.flatnonzero(np.diff(frame_no) <= 0)[0]) + 1
        raise RecordingError(f"{path}: line {rows[i][0]}, field Frame#: expected strictly increasing frame "
                             f"numbers, got {frame_no[i]} after {frame_no[i - 1]}")
    if n_frames == 0:
        raise RecordingError(f"{path}: field NumFrames: expected at least one frame")
    # frame numbering origin: OrigDataStartFrame is 0 or 1 depending on the exporter; the first row's Time
    # says which frame number is t = 0 (Time is rounded, so round to whole frames)
    origin = frame_no[0] - round(time_col[0] * rate_hz)
    t_s = (frame_no - origin) / rate_hz
    tol_s = config.trc_time_tolerance_frames / rate_hz
    off = np.abs(t_s - time_col)
    if np.any(off > tol_s):
        i = int(np.argmax(off > tol_s))
        raise RecordingError(f"{path}: line {rows[i][0]}, field Time: expected {t_s[i]:.6f} s from Frame# "
                             f"{frame_no[i]} at DataRate {rate_hz:g} Hz within half a frame, got {time_col[i]!r}")
    return mocap_from_arrays(t_s, labels, xyz.reshape(n_frames, n_markers, 3), factor, rate_hz, config, path)
