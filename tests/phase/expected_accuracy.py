"""Regenerate ``tests/data/expected_accuracy.csv``: every method's progress error on every accuracy case.

    python tests/phase/expected_accuracy.py          # writes the table (review its diff before committing)
    python tests/phase/expected_accuracy.py --check  # prints the largest change against the table, writes nothing

``test_accuracy.py`` derives its bounds from this table: an estimator's measured RMSE must stay within
``RELATIVE_TOLERANCE`` of its row (a regression, or an improvement the table has not been told about), and must
beat the strongest baseline's measured RMSE on the same streams by the stated margin. Run it after a change
that moves the default data or a method on purpose, and say why in the commit.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import accuracy_cases as A


def measure() -> list[dict]:
    rows = []
    for method in A.ESTIMATORS + A.BASELINES:
        for case in A.CASES:
            rows.append({"method": method, "case": case, **A.scores(A.errors(method, case))})
            print(f"{method:17s} {case:12s} " + " ".join(f"{k} {rows[-1][k]:.3f}" for k in A.COLUMNS[2:]),
                  flush=True)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the table, write nothing")
    args = ap.parse_args(argv)
    rows = measure()
    if args.check:
        old = A.read_table()
        worst = max(abs(r["rmse_pct"] - old[(r["method"], r["case"])]["rmse_pct"]) for r in rows)
        print(f"largest RMSE change against {A.TABLE.name}: {worst:.3f} points")
        return 0
    A.TABLE.parent.mkdir(parents=True, exist_ok=True)
    with A.TABLE.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=A.COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {A.TABLE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
