"""What the Xsens-format readers share (:mod:`obstacle_phase.io.xsens`, :mod:`obstacle_phase.io.awinda`):
the MT Manager text table (``//`` header lines, one header row, tab / comma / semicolon separated) and the
angular velocity from consecutive orientations (exports with quaternions and no gyroscope)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from obstacle_phase.errors import RecordingError
from obstacle_phase.io._bounds import CUT_CHECK_ROWS, check_last_row_not_cut

_RATE_RE = re.compile(r"^//\s*(update rate|sample rate)\s*:\s*([0-9.eE+-]+)\s*hz", re.IGNORECASE)
#: Xsens IMUs sample at most at 1 kHz (MTi-600 2 kHz): a header rate above this is not a rate
_MAX_RATE_HZ = 10_000.0


def find_columns(columns: list[str], names: tuple[str, ...]) -> list[int] | None:
    """Indices of ``names`` in ``columns`` (case-insensitive), or None when one of them is missing."""
    lower = [c.lower() for c in columns]
    if all(n.lower() in lower for n in names):
        return [lower.index(n.lower()) for n in names]
    return None


def parse_table(path: Path) -> tuple[float | None, list[str], np.ndarray, list[int]]:
    """An Xsens text export's header rate (Hz or None), column names, (N, C) float values (NaN for empty or
    text cells) and each row's line number; raises :class:`RecordingError` (one line: file, line, field)."""
    try:
        text = path.read_text(encoding="utf-8-sig", errors="replace")
    except OSError as exc:
        raise RecordingError(f"{path}: file: unreadable ({exc.strerror}); expected an Xsens export") from None
    lines = text.splitlines()
    rate = None
    i = 0
    while i < len(lines) and (lines[i].startswith("//") or not lines[i].strip()):
        m = _RATE_RE.match(lines[i].strip())
        if m:
            try:
                rate = float(m.group(2))
            except ValueError:
                rate = math.nan
            if not (math.isfinite(rate) and 0 < rate <= _MAX_RATE_HZ):
                raise RecordingError(f"{path}: line {i + 1}, field {m.group(1)}: expected a rate in (0, "
                                     f"{_MAX_RATE_HZ:g}] Hz, got {lines[i].strip()!r}")
        i += 1
    if i >= len(lines):
        raise RecordingError(f"{path}: header row: missing (expected a column header after the // lines)")
    head = lines[i]
    delim = "\t" if "\t" in head else ("," if "," in head else ";" if ";" in head else "\t")
    columns = [c.strip() for c in head.split(delim)]
    while columns and columns[-1] == "":
        columns.pop()  # trailing delimiter
    if "" in columns:
        raise RecordingError(f"{path}: line {i + 1}: expected a name for every column, got an empty one at "
                             f"column {columns.index('') + 1}")
    n_col = len(columns)
    rows = []
    line_nos = []
    recent: list[list[str]] = []  # the cells of the last rows, for the cut-number check
    for k, ln in enumerate(lines[i + 1:], i + 2):
        if not ln.strip():
            continue
        cells = [c.strip() for c in ln.split(delim)]
        recent.append(cells)
        if len(recent) > CUT_CHECK_ROWS + 1:
            del recent[0]
        while len(cells) > n_col and cells[-1] == "":
            cells.pop()
        if len(cells) > n_col:
            raise RecordingError(f"{path}: line {k}: expected at most {n_col} cells (header), got {len(cells)}")
        cells += [""] * (n_col - len(cells))
        line_nos.append(k)
        try:
            rows.append([float(c) if c else math.nan for c in cells])
        except ValueError:
            # only the columns we use must be numeric; text columns (UTC strings, Status words) become NaN
            rows.append([_maybe_float(c) for c in cells])
    if not rows:
        raise RecordingError(f"{path}: data: no samples (expected rows after the header)")
    if not text.endswith(("\n", "\r")):
        # a file cut inside its last row: short rows are padded and a cut number still parses, so a last row
        # without its line break is never trusted
        raise RecordingError(f"{path}: line {line_nos[-1]}: expected the last row to end with a line break "
                             "(the file looks cut mid-row; export it again)")
    if len(rows) < 2:
        raise RecordingError(f"{path}: data: expected at least 2 samples (a rate and a motion), got "
                             f"{len(rows)}")
    check_last_row_not_cut(path, recent[:-1], recent[-1], line_nos[-1], columns)
    return rate, columns, np.array(rows, dtype=float), line_nos


def _maybe_float(c: str) -> float:
    try:
        return float(c) if c else math.nan
    except ValueError:
        return math.nan


def rotations(quat_wxyz: np.ndarray):
    """scipy Rotations (sensor -> global) of (S, 4) quaternions w, x, y, z."""
    from scipy.spatial.transform import Rotation  # scipy.spatial on first use: the table reader needs none

    return Rotation.from_quat(quat_wxyz[:, [1, 2, 3, 0]])


def angular_velocity_radps(quat_wxyz: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """(S, 3) angular velocity in the sensor frame, rad/s, from consecutive orientations (sensor -> global);
    sample i holds the rotation from i to i + 1 (the last sample repeats the one before)."""
    rot = rotations(quat_wxyz)
    if len(t_s) < 2:
        return np.zeros((len(t_s), 3))
    rel = (rot[:-1].inv() * rot[1:]).as_rotvec() / np.diff(t_s)[:, None]
    return np.vstack([rel, rel[-1:]])
