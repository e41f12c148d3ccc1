"""The Awinda laps' crossing and level strides per foot, labelled by the Movella Dot system recorded beside the
Awinda sensors, on the Awinda clock: made from a fetched copy of the dataset when the tests run (the dataset's
labels are never committed), or written to a CSV to look at:

    python tests/data/awinda_dot_labels.py [DATASET_ROOT] [--out awinda_dot_labels.csv]
    # DATASET_ROOT default data/external/awinda-obstacle-laps

How the labels are made (nothing here reads a thigh sensor, the signal the controller's thigh trigger uses):

1. Each ``Data/Dot IMUs/Test N/FeatureLog_IMU1|2_*.csv`` (IMU1 = left foot, IMU2 = right foot, the dataset's
   sensor map) holds one row per stride window of that foot: ``Ground_Truth`` (the terrain the experimenters
   labelled: ``Level_Walk``, ``Height<h>_Depth<d>`` or ``NA``), ``Start_Packet``/``End_Packet`` (Dot packets,
   60 Hz) and ``Max_Height_m``, the Dot foot sensor's own peak foot height in that window.
2. A window is a **crossing** of that foot when its ``Ground_Truth`` is an obstacle and the Dot foot rose at
   least ``CROSSING_MIN_M`` (0.2 m). Over the six tests the Dot's level windows peak at 0.07-0.11 m (1st-99th
   percentile; 2 of 348 above 0.15 m), the obstacle windows above 0.2 m at 0.24-1.5 m (median 0.47 m); the
   obstacle label also covers the level stride just before or after a crossing, which stays below 0.15 m (one
   obstacle window lies between). A window is **level** when its ``Ground_Truth`` is ``Level_Walk`` and it
   rose less than ``LEVEL_MAX_M`` (0.15 m). Everything else (``NA``, obstacle windows in between) is left out.
3. The Dot packets are put on the Awinda clock by one offset per test: ``t_s = packet / 60 + offset_s``.
   The offset is found from the Awinda FOOT sensors (the same feet, a different system): every Awinda foot
   swing whose strapdown height (:func:`obstacle_phase.realimu.foot.foot_height_mm`) peaks above 200 mm is a
   high stride; the offset is the one that puts the most Dot high windows' centres (both feet) within 0.3 s
   of a high stride of the same foot, refined to the median of those matched differences. The table records
   the offset, how many Dot high windows matched and the largest matched residual of each test.

``tests/realimu/test_thigh_trigger_dot_labels.py`` calls :func:`labels` on the fetched dataset.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
from types import SimpleNamespace

import numpy as np

REPO = Path(__file__).resolve().parents[2]
DOT_RATE_HZ = 60.0
CROSSING_MIN_M = 0.2
LEVEL_MAX_M = 0.15
AWINDA_HIGH_MM = 200.0
MATCH_S = 0.3
FEET = {"left": "IMU1", "right": "IMU2"}
COLUMNS = ["test", "leg", "kind", "ground_truth", "window", "t0_s", "t1_s", "dot_max_height_m", "offset_s",
           "sync_matched", "sync_high_windows", "sync_max_residual_s"]


def dot_windows(folder: Path, leg: str) -> list[dict]:
    (path,) = sorted(folder.glob(f"FeatureLog_{FEET[leg]}_*.csv"))
    with path.open(encoding="utf-8") as fh:
        return [{"window": int(r["Window_Number"]), "gt": r["Ground_Truth"], "p0": int(r["Start_Packet"]),
                 "p1": int(r["End_Packet"]), "h_m": float(r["Max_Height_m"])} for r in csv.DictReader(fh)]


def awinda_high_strides_s(folder: Path, mapping: Path, leg: str) -> np.ndarray:
    from obstacle_phase.io.awinda import load_awinda_session
    from obstacle_phase.realimu.foot import foot_height_mm, stride_peaks_mm

    cfg = SimpleNamespace(zupt_gyro_threshold_radps=1.0, zupt_acc_threshold_mps2=2.0, zupt_window_s=0.15,
                          zupt_min_stance_s=0.05)
    f = load_awinda_session(folder, mapping)[f"{leg}_foot"]
    t = np.asarray(f.t_s, float)
    h, stance = foot_height_mm(f.t_s, f.quat_wxyz, f.acc_mps2, float(f.rate_hz), cfg)
    return np.array([t[a + int(np.argmax(h[a:b + 1]))] for a, b, peak in stride_peaks_mm(h, stance)
                     if peak > AWINDA_HIGH_MM])


def sync_offset_s(dot_high: dict, awinda_high: dict) -> tuple[float, int, int, float]:
    """(offset_s, matched, high windows, largest matched residual_s) over both feet."""
    def residuals(off):
        return np.concatenate([np.min(np.abs(awinda_high[leg][:, None] - (dot_high[leg][None, :] + off)), axis=0)
                               for leg in FEET if dot_high[leg].size and awinda_high[leg].size])

    cands = np.concatenate([(awinda_high[leg][:, None] - dot_high[leg][None, :]).ravel() for leg in FEET])
    best = max(cands, key=lambda off: int(np.sum(residuals(off) < MATCH_S)))
    diffs = []
    for leg in FEET:
        d = awinda_high[leg][:, None] - (dot_high[leg][None, :] + best)
        j = np.argmin(np.abs(d), axis=0)
        dd = d[j, np.arange(d.shape[1])]
        diffs.extend((dd[np.abs(dd) < MATCH_S] + best).tolist())
    off = float(np.median(diffs))
    res = residuals(off)
    ok = res < MATCH_S
    return off, int(ok.sum()), int(res.size), float(res[ok].max())


def labels(root: Path, tests=None) -> list[dict]:
    """The table's rows for ``tests`` (``"Test N"`` folder names; default every Dot folder of the dataset)."""
    mapping = root / "Analysis" / "Setup" / "myIMUMappings.xml"
    rows = []
    if tests is None:
        tests = sorted((p.name for p in (root / "Data" / "Dot IMUs").iterdir() if p.is_dir()),
                       key=lambda n: int("".join(c for c in n if c.isdigit())))
    for test in tests:
        wins = {leg: dot_windows(root / "Data" / "Dot IMUs" / test, leg) for leg in FEET}
        dot_high = {leg: np.array([(w["p0"] + w["p1"]) / 2 / DOT_RATE_HZ for w in wins[leg]
                                   if w["h_m"] >= CROSSING_MIN_M]) for leg in FEET}
        aw = {leg: awinda_high_strides_s(root / "Data" / "Awinda IMUs" / test, mapping, leg) for leg in FEET}
        off, matched, n_high, worst = sync_offset_s(dot_high, aw)
        print(f"{test}: offset {off:.3f} s, {matched} of {n_high} Dot high windows within {MATCH_S} s of an "
              f"Awinda high stride (largest {worst:.3f} s)", flush=True)
        for leg in FEET:
            for w in wins[leg]:
                obstacle = w["gt"].startswith("Height")
                if obstacle and w["h_m"] >= CROSSING_MIN_M:
                    kind = "crossing"
                elif w["gt"] == "Level_Walk" and w["h_m"] < LEVEL_MAX_M:
                    kind = "level"
                else:
                    continue
                rows.append({"test": test, "leg": leg, "kind": kind, "ground_truth": w["gt"], "window": w["window"],
                             "t0_s": round(w["p0"] / DOT_RATE_HZ + off, 3),
                             "t1_s": round(w["p1"] / DOT_RATE_HZ + off, 3), "dot_max_height_m": w["h_m"],
                             "offset_s": round(off, 3), "sync_matched": matched, "sync_high_windows": n_high,
                             "sync_max_residual_s": round(worst, 3)})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="write the Dot stride labels of the Awinda laps to a CSV")
    ap.add_argument("root", nargs="?", type=Path, default=REPO / "data" / "external" / "awinda-obstacle-laps")
    ap.add_argument("--out", type=Path, default=Path("awinda_dot_labels.csv"))
    args = ap.parse_args(argv)
    rows = labels(args.root)
    with args.out.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {len(rows)} labels to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
