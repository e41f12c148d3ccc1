"""Loader for the Xu 2025 CROSS_OBSTACLE_DATASET (Huang et al. 2025, arXiv 2504.19149).

Reads ``Datasets/ABxx/{Left,Right}.xlsx`` exactly as the upstream repository publishes them
(github.com/Hanyang-Xu/CROSS_OBSTACLE_DATASET): one workbook per subject and limb, sheets ``hip_angle``,
``knee_angle``, ``ankle_angle`` (and force/moment sheets this loader ignores), each column one trial whose first
row is the obstacle-height label (``h0``, ``h75``, ``h150``, ``h225``, ``h300``) followed by 101 rows of one
time-normalised gait cycle of that limb, heel strike to heel strike, in degrees.

The swing of each cycle is delimited the way METHOD.md section 3 delimits the trailing leg's target segment:
``swing_start_idx`` = the hip angle's minimum (searched in the window of :data:`SWING_START_WINDOW`, the
published cycles put it at 36-58 % of the cycle), ``swing_end_idx`` = the knee angle's minimum in the window of
:data:`SWING_END_WINDOW` (the knee straight again at landing, 95-100 % of the cycle).

Roles. The dataset does not say which limb led. The loader infers it only where the data separate the two:
within one (subject, height), pooling both limbs' trials, the knee-peak timing (share of the swing) is sorted and
split at its widest gap; if that gap is at least :data:`ROLE_GAP_SHARE` of the swing and each side holds at
least :data:`ROLE_MIN_TRIALS` trials, the earlier-peaking side is ``trailing`` (the trailing foot leaves about
45 cm before the obstacle and the leading foot lands about 28 cm past it, BIOMECH.md, J Sports Sci Med 2014;
13:724, so the trailing knee peaks over the obstacle earlier in its swing) and the later side ``leading``.
Otherwise every trial of that (subject, height) is ``unknown``.

Every value is checked before use: inside the plausible joint range of its sheet (:data:`ANGLE_RANGES_DEG`),
and each cycle spanning at least :data:`MIN_EXCURSION_DEG` (a sheet in radians); a refusal names the file,
sheet, column and row. In the published AB01-AB08 the knee-peak shares
are unimodal (about 0.45-0.56 of the swing at every height, no gap near 0.10), so every row is ``unknown``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError

#: angle sheets read, and the column each fills
ANGLE_SHEETS = {"hip_angle": "hip_deg", "knee_angle": "knee_deg", "ankle_angle": "ankle_deg"}
#: height labels the dataset uses, and their obstacle heights
HEIGHT_LABELS_MM = {"h0": 0, "h75": 75, "h150": 150, "h225": 225, "h300": 300}
#: points per time-normalised gait cycle
CYCLE_POINTS = 101
#: workbook per limb
LIMB_FILES = {"left": "Left.xlsx", "right": "Right.xlsx"}
#: cycle-index window (inclusive start, exclusive end) searched for the hip minimum that starts the swing
SWING_START_WINDOW = (30, 80)
#: cycle-index window searched for the knee minimum that ends the swing
SWING_END_WINDOW = (85, CYCLE_POINTS)
#: plausible joint angles per sheet, deg: a value outside (1e30, -200) is no joint angle. The published
#: AB01-AB08 span hip -35..92, knee -11..146, ankle -34..28 deg
ANGLE_RANGES_DEG = {"hip_angle": (-60.0, 150.0), "knee_angle": (-30.0, 170.0), "ankle_angle": (-70.0, 70.0)}
#: smallest excursion (max - min) of one gait cycle per sheet, deg: a cycle in radians spans about 1/57 of
#: its excursion in degrees (the published cycles span at least hip 37, knee 57, ankle 17 deg)
MIN_EXCURSION_DEG = {"hip_angle": 10.0, "knee_angle": 20.0, "ankle_angle": 5.0}
#: smallest gap in knee-peak share (of the swing) that separates leading from trailing trials
ROLE_GAP_SHARE = 0.10
#: fewest trials on each side of that gap
ROLE_MIN_TRIALS = 3

COLUMNS = [
    "subject",
    "limb",
    "trial",
    "height_mm",
    "hip_deg",
    "knee_deg",
    "ankle_deg",
    "swing_start_idx",
    "swing_end_idx",
    "role",
]

_SUBJECT_RE = re.compile(r"^AB\d\d$")


def _column_letter(index: int) -> str:
    """Spreadsheet column letter of a 0-based column index (0 -> A, 26 -> AA)."""
    letters = ""
    index += 1
    while index:
        index, rem = divmod(index - 1, 26)
        letters = chr(ord("A") + rem) + letters
    return letters


def _read_workbook(path: Path) -> dict[str, np.ndarray | list]:
    """Height labels and the (101, n_trials) angle arrays of one workbook, checked."""
    try:
        sheets = pd.read_excel(path, sheet_name=None, header=None, engine="openpyxl")
    except FileNotFoundError:
        raise
    except Exception as exc:  # openpyxl raises several types for a non-workbook
        raise DataError(f"{path}: not a readable .xlsx workbook ({exc}); expected the Xu 2025 layout") from exc
    missing = [s for s in ANGLE_SHEETS if s not in sheets]
    if missing:
        raise DataError(
            f"{path}: sheet {missing[0]!r} missing; expected sheets {', '.join(ANGLE_SHEETS)} "
            f"(found {', '.join(sheets) or 'none'})"
        )
    labels: list[str] | None = None
    out: dict[str, np.ndarray | list] = {}
    first = next(iter(ANGLE_SHEETS))
    for sheet in ANGLE_SHEETS:
        frame = sheets[sheet].dropna(axis=1, how="all")
        if frame.shape[1] == 0:
            raise DataError(f"{path}: sheet {sheet!r} has no trial columns; expected one column per trial")
        sheet_labels = [str(v).strip() for v in frame.iloc[0].tolist()]
        if labels is None:
            labels = sheet_labels
        elif len(sheet_labels) != len(labels):
            col = min(len(sheet_labels), len(labels))
            raise DataError(
                f"{path}: sheet {sheet!r} column {_column_letter(col)}: {len(sheet_labels)} trial columns; "
                f"expected {len(labels)} as in sheet {first!r}"
            )
        values = np.empty((CYCLE_POINTS, len(sheet_labels)))
        for j, label in enumerate(sheet_labels):
            where = f"{path}: sheet {sheet!r} column {_column_letter(j)}"
            if label not in HEIGHT_LABELS_MM:
                raise DataError(
                    f"{where}: height label {label!r} unknown; expected one of {', '.join(HEIGHT_LABELS_MM)}"
                )
            if label != labels[j]:
                raise DataError(f"{where}: height label {label!r}; expected {labels[j]!r} as in sheet {first!r}")
            cycle = pd.to_numeric(frame.iloc[1:, j], errors="coerce").to_numpy(dtype=float)
            n_points = int(np.isfinite(cycle).sum())
            if len(cycle) != CYCLE_POINTS or n_points != CYCLE_POINTS:
                raise DataError(
                    f"{where}: cycle of {n_points} numeric points; expected {CYCLE_POINTS} (heel strike to heel "
                    "strike)"
                )
            lo, hi = ANGLE_RANGES_DEG[sheet]
            far = ~((cycle >= lo) & (cycle <= hi))
            if far.any():
                k = int(np.flatnonzero(far)[0])
                raise DataError(f"{where}, row {k + 2}: {cycle[k]:.6g}; expected a joint angle in [{lo:g}, {hi:g}] "
                                "deg")
            span = float(cycle.max() - cycle.min())
            if span < MIN_EXCURSION_DEG[sheet]:
                raise DataError(f"{where}: the cycle spans {span:.3g}; expected at least {MIN_EXCURSION_DEG[sheet]:g} "
                                "deg over a gait cycle (radians?)")
            values[:, j] = cycle
        out[sheet] = values
    out["labels"] = labels or []
    return out


def swing_bounds(hip_deg: np.ndarray, knee_deg: np.ndarray) -> tuple[int, int]:
    """Swing start (hip minimum) and end (knee minimum near the end) indices of one 101-point cycle."""
    a, b = SWING_START_WINDOW
    start = a + int(np.argmin(hip_deg[a:b]))
    c, d = SWING_END_WINDOW
    end = c + int(np.argmin(knee_deg[c:d]))
    return start, end


def knee_peak_share(knee_deg: np.ndarray, start: int, end: int) -> float:
    """Timing of the knee peak within the swing, as a share of the swing (0 = start, 1 = end)."""
    return float(np.argmax(knee_deg[start : end + 1])) / max(end - start, 1)


def infer_roles(shares: np.ndarray) -> np.ndarray:
    """Roles of one (subject, height)'s trials from their knee-peak shares (see the module docstring)."""
    shares = np.asarray(shares, dtype=float)
    roles = np.full(len(shares), "unknown", dtype=object)
    if len(shares) < 2 * ROLE_MIN_TRIALS:
        return roles
    order = np.argsort(shares, kind="stable")
    sorted_shares = shares[order]
    gaps = np.diff(sorted_shares)
    cut = int(np.argmax(gaps))
    n_low = cut + 1
    if gaps[cut] >= ROLE_GAP_SHARE and n_low >= ROLE_MIN_TRIALS and len(shares) - n_low >= ROLE_MIN_TRIALS:
        roles[order[:n_low]] = "trailing"
        roles[order[n_low:]] = "leading"
    return roles


def xu_subjects(root: Path) -> list[str]:
    """Subject folders (``ABxx``) present under ``root/Datasets``, sorted."""
    base = Path(root) / "Datasets"
    if not base.is_dir():
        raise FileNotFoundError(f"{base}: folder missing; expected the Xu 2025 'Datasets/ABxx' layout")
    return sorted(p.name for p in base.iterdir() if p.is_dir() and _SUBJECT_RE.match(p.name))


def load_xu_swings(root: Path, subjects: Iterable[str] | None = None) -> pd.DataFrame:
    """Tidy table of the Xu 2025 gait cycles: one row per (subject, limb, trial).

    Parameters
    ----------
    root : folder holding ``Datasets/`` (e.g. ``data/external/xu2025-cross-obstacle``).
    subjects : subject ids to read (``'AB01'``...); default every ``ABxx`` folder present.

    Returns
    -------
    DataFrame with columns :data:`COLUMNS`: ``trial`` is the 0-based column order in the sheets, ``hip_deg``,
    ``knee_deg``, ``ankle_deg`` are float64 arrays of 101 points, ``swing_start_idx`` / ``swing_end_idx`` from
    :func:`swing_bounds`, ``role`` from :func:`infer_roles`. Raises :class:`DataError` (one line: file, sheet and
    column, what was expected) on a malformed workbook, ``FileNotFoundError`` on a missing one.
    """
    root = Path(root)
    subjects = xu_subjects(root) if subjects is None else list(subjects)
    rows = []
    for subject in subjects:
        folder = root / "Datasets" / subject
        for limb, name in LIMB_FILES.items():
            path = folder / name
            if not path.is_file():
                raise FileNotFoundError(f"{path}: workbook missing; expected Datasets/{subject}/{name}")
            book = _read_workbook(path)
            for j, label in enumerate(book["labels"]):
                hip = book["hip_angle"][:, j].copy()
                knee = book["knee_angle"][:, j].copy()
                start, end = swing_bounds(hip, knee)
                rows.append(
                    {
                        "subject": subject,
                        "limb": limb,
                        "trial": j,
                        "height_mm": HEIGHT_LABELS_MM[label],
                        "hip_deg": hip,
                        "knee_deg": knee,
                        "ankle_deg": book["ankle_angle"][:, j].copy(),
                        "swing_start_idx": start,
                        "swing_end_idx": end,
                        "role": "unknown",
                    }
                )
    table = pd.DataFrame(rows, columns=COLUMNS)
    if len(table) == 0:
        return table
    table["trial"] = table["trial"].astype(int)
    table["height_mm"] = table["height_mm"].astype(int)
    for (_, _), group in table.groupby(["subject", "height_mm"], sort=False):
        shares = [
            knee_peak_share(r.knee_deg, r.swing_start_idx, r.swing_end_idx) for r in group.itertuples()
        ]
        table.loc[group.index, "role"] = infer_roles(np.array(shares))
    return table


def write_xu_workbook(path: Path, columns: dict[str, list[tuple[str, np.ndarray]]]) -> None:
    """Write a workbook in the published layout (for test fixtures built without the real files).

    ``columns`` maps a sheet name to its trial columns, each ``(height_label, values)``: the label goes in the
    first row, the values below it. Sheets are written in the given order.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with pd.ExcelWriter(path, engine="openpyxl") as writer:
        for sheet, trials in columns.items():
            width = max((len(v) for _, v in trials), default=0)
            data = {}
            for j, (label, values) in enumerate(trials):
                col = [label, *[float(v) for v in values]] + [None] * (width - len(values))
                data[j] = col
            pd.DataFrame(data).to_excel(writer, sheet_name=sheet, header=False, index=False)
