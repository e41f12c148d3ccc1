"""Bounds the readers share: physically plausible ranges, timestamps, a cut last number, IMU orientations.

Every limit is a named constant with its unit in its name; each check raises one
:class:`~obstacle_phase.errors.RecordingError` line naming the file, the line (or sample) and column, and
what was expected. The checks run on the numbers as read, before any linear algebra.

A cut last number: a text export cut inside its last row and then given a line break (a copy that stopped,
an editor that adds the final newline) still parses: ``-410.85`` cut to ``-41``. Exporters write each column
with a fixed number of decimals (MT Manager, Cortex, Qualisys), so :func:`check_last_row_not_cut` compares
the last row's cells with the same column in the rows before it: where those all have one number format
(digits after the point, exponent or not), a last-row cell in another format, or a last row with fewer cells
(empty ones included: an occluded marker is an empty cell, a cut row has fewer) than every row before it, is
a cut.
"""

from __future__ import annotations

import re

import numpy as np

from obstacle_phase.errors import RecordingError

#: a timestamp beyond this is no recording (about 11.6 days from the file's own origin), s
MAX_TIMESTAMP_S = 1.0e6
#: an acceleration component beyond this is no human motion (IMU ranges: MTw2 +-160 m/s^2, others +-16 g),
#: m/s^2
MAX_ABS_ACC_MPS2 = 200.0
#: an angular rate beyond this is no body segment (IMU gyro ranges are about +-35 rad/s, 2000 deg/s), rad/s
MAX_GYRO_RADPS = 40.0
#: the median accelerometer norm of a worn IMU (gravity dominates at walking pace) lies in this range, m/s^2:
#: an export in g reads about 1
ACC_MEDIAN_NORM_RANGE_MPS2 = (4.9, 19.6)
#: an orientation that turns faster than this between two samples is no body segment (IMU gyro ranges are
#: about +-35 rad/s; the fastest of the 48 real Awinda exports reaches 15 rad/s), rad/s
MAX_ORIENTATION_RATE_RADPS = 40.0
#: a quaternion repeated bit for bit for this long is a stuck sensor (no real export repeats one even once),
#: s
QUAT_STUCK_MAX_S = 0.25
#: a repeated quaternion counts as stuck when the accelerometer moves meanwhile: the summed standard deviation
#: of its three axes above this (a sensor lying still may repeat its orientation; its noise is about 0.1),
#: m/s^2
STUCK_MOVING_ACC_STD_MPS2 = 0.5
#: during the quietest second the accelerometer (gravity) and the vertical the quaternion puts in the sensor
#: frame agree within this (real Awinda exports: at most 3.4 deg; an inverted, i.e. conjugated, quaternion
#: is typically tens of degrees off), deg
MAX_GRAVITY_ANGLE_DEG = 15.0
#: rows before the last whose number format per column is compared with the last row's
CUT_CHECK_ROWS = 200
#: the check runs only with at least this many rows before the last: a writer of significant digits (%g,
#: trailing zeros dropped) keeps a column's format by chance over a few rows (0.9^20 = 12 % of columns over
#: 20 rows of the real Kiel file) but not over 100 (3e-5)
CUT_CHECK_MIN_ROWS = 100

_NUMBER_RE = re.compile(r"^[+-]?(\d*)(\.(\d*))?([eE][+-]?\d+)?$")


def number_format(cell: str) -> tuple[bool, int, bool] | None:
    """(has a decimal point, digits after it, has an exponent) of a number as written; None for other text."""
    m = _NUMBER_RE.match(cell.strip())
    if not m or not (m.group(1) or m.group(3)):
        return None
    return m.group(2) is not None, len(m.group(3) or ""), m.group(4) is not None


def check_last_row_not_cut(path, previous: list[list[str]], last: list[str], last_line: int,
                           columns: list[str] | None = None) -> None:
    """:class:`RecordingError` when the last row looks cut (module docstring). ``previous``: the cells of up to
    :data:`CUT_CHECK_ROWS` rows before it; ``columns`` names the cells (else 1-based numbers)."""
    if len(previous) < CUT_CHECK_MIN_ROWS:
        return
    if all(row and not row[-1].strip() for row in previous):  # every row ends with a delimiter: not a cell
        previous = [row[:-1] for row in previous]
        last = last[:-1] if last and not last[-1].strip() else last
    if len(last) < min(len(row) for row in previous):
        raise RecordingError(f"{path}: line {last_line}: {len(last)} cells, fewer than every row before it; "
                             "expected a whole last row (the file looks cut mid-row; export it again)")
    for j, cell in enumerate(last):
        if not cell.strip():
            continue
        want = number_format(previous[-1][j]) if j < len(previous[-1]) else None
        if want is None or any(j >= len(row) or number_format(row[j]) != want for row in reversed(previous)):
            continue  # a text column, or one without a fixed format: nothing to compare
        got = number_format(cell)
        if got != want:
            name = columns[j] if columns and j < len(columns) else f"{j + 1}"
            digits = f"{want[1]} decimal(s)" if want[0] else "no decimal point"
            raise RecordingError(f"{path}: line {last_line}, column {name}: {cell.strip()!r}; expected a number "
                                 f"with {digits}{' and an exponent' if want[2] else ''} as in every row before "
                                 "it (the file looks cut mid-number; export it again)")


def check_abs_bound(path, values: np.ndarray, limit: float, what: str, lines=None, columns=None) -> None:
    """:class:`RecordingError` at the first non-finite value of ``values`` (N, C), or one beyond +-``limit``
    (``what`` names the quantity and unit); ``lines`` (N,) numbers the rows, ``columns`` (C,) names them."""
    v = np.asarray(values, dtype=float).reshape(len(values), -1)
    bad = ~np.isfinite(v) | (np.abs(v) > limit)
    if bad.any():
        r, c = (int(i) for i in np.argwhere(bad)[0])
        where = f"line {lines[r]}" if lines is not None else f"sample {r + 1}"
        col = f", column {columns[c]}" if columns is not None else ""
        x = v[r, c]
        raise RecordingError(f"{path}: {where}{col}: {float(x):.6g}; expected {what} within +-{limit:g}")


def check_orientations(path, quat_wxyz: np.ndarray, t_s: np.ndarray, acc_mps2: np.ndarray | None, lines,
                       rate_hz: float) -> None:
    """Unit quaternions (S, 4), sensor -> global with z up, against what a body segment can do: no run of
    bit-identical quaternions :data:`QUAT_STUCK_MAX_S` long while the accelerometer moves, no turn faster than
    :data:`MAX_ORIENTATION_RATE_RADPS` between samples (``t_s`` their times), and, with ``acc_mps2`` (S, 3),
    the accelerometer's gravity within :data:`MAX_GRAVITY_ANGLE_DEG` of the quaternion's vertical over the
    quietest second (an inverted orientation)."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(quat_wxyz, dtype=float)
    n = len(q)
    if n < 2:
        return
    same = np.all(q[1:] == q[:-1], axis=1)
    run = max(2, int(np.ceil(QUAT_STUCK_MAX_S * rate_hz)))
    if same.sum() >= run - 1:
        # runs of `run` equal quaternions (run - 1 consecutive True in `same`) while the accelerometer moves
        c = np.convolve(same.astype(int), np.ones(run - 1, dtype=int), mode="valid")
        for k in np.flatnonzero(c == run - 1):
            k = int(k)
            moving = acc_mps2 is None or float(np.std(acc_mps2[k:k + run], axis=0).sum()) > \
                STUCK_MOVING_ACC_STD_MPS2
            if moving:
                raise RecordingError(f"{path}: line {lines[k]}, columns Quat_q0..Quat_q3: the same quaternion for "
                                     f"{run} samples ({run / rate_hz:.2g} s) from here while the accelerometer "
                                     "moves; expected a changing orientation (a stuck sensor repeats one; at most "
                                     f"{QUAT_STUCK_MAX_S:g} s)")
    dt = np.diff(np.asarray(t_s, dtype=float))
    # the angle between consecutive unit quaternions: 2 arccos |q_i . q_i+1| (either sign is the same rotation)
    dot = np.minimum(np.abs(np.einsum("ij,ij->i", q[:-1], q[1:])), 1.0)
    rate = 2.0 * np.arccos(dot) / np.where(dt > 0, dt, np.nan)
    fast = ~(rate <= MAX_ORIENTATION_RATE_RADPS)
    if fast.any():
        k = int(np.flatnonzero(fast)[0]) + 1
        raise RecordingError(f"{path}: line {lines[k]}, columns Quat_q0..Quat_q3: the orientation turns "
                             f"{float(np.degrees(rate[k - 1] * dt[k - 1])):.0f} deg since the sample before "
                             f"({float(rate[k - 1]):.0f} rad/s); expected at most {MAX_ORIENTATION_RATE_RADPS:g} "
                             "rad/s (a jump or an inverted quaternion)")
    if acc_mps2 is None:
        return
    a = np.asarray(acc_mps2, dtype=float)
    w = round(rate_hz)
    if w < 2 or n < w:
        return
    # the quietest second: least summed standard deviation of the three accelerometer axes
    c1 = np.cumsum(np.vstack([np.zeros((1, 3)), a]), axis=0)
    c2 = np.cumsum(np.vstack([np.zeros((1, 3)), a * a]), axis=0)
    mean = (c1[w:] - c1[:-w]) / w
    var = np.maximum((c2[w:] - c2[:-w]) / w - mean * mean, 0.0)
    i = int(np.argmin(np.sqrt(var).sum(axis=1)))
    g = mean[i]
    up = Rotation.from_quat(q[i:i + w, [1, 2, 3, 0]]).inv().apply([0.0, 0.0, 1.0]).mean(axis=0)
    if np.linalg.norm(g) < 1e-6 or np.linalg.norm(up) < 1e-6:
        return
    ang = float(np.degrees(np.arccos(np.clip(np.dot(g, up) / np.linalg.norm(g) / np.linalg.norm(up), -1, 1))))
    if ang > MAX_GRAVITY_ANGLE_DEG:
        raise RecordingError(f"{path}: lines {lines[i]}-{lines[i + w - 1]}, columns Quat_q0..Quat_q3: the "
                             f"quaternions' vertical is {ang:.0f} deg from the accelerometer's gravity in the "
                             f"quietest second; expected within {MAX_GRAVITY_ANGLE_DEG:g} deg (an inverted or "
                             "foreign orientation)")


def check_gravity_units(path, acc_mps2: np.ndarray, columns) -> None:
    """The accelerometer's median norm is about gravity in m/s^2 (:data:`ACC_MEDIAN_NORM_RANGE_MPS2`); an
    export in g (median norm about 1) or in another unit is one line."""
    norm = float(np.median(np.linalg.norm(np.asarray(acc_mps2, dtype=float), axis=1)))
    lo, hi = ACC_MEDIAN_NORM_RANGE_MPS2
    if not lo <= norm <= hi:
        raise RecordingError(f"{path}: columns {'/'.join(columns)}: median norm {norm:.3g}; expected about 9.81 "
                             f"(gravity, {lo:g}-{hi:g}) in m/s^2" + (" (exported in g?)" if 0.5 <= norm <= 2 else ""))
