"""The headline table (rows from :func:`obstacle_phase.sim.headline.headline_table`) as CSV and Markdown."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from obstacle_phase.tables import write_table


def write_headline(table: pd.DataFrame, csv: Path, md: Path) -> None:
    """CSV (exact values) and Markdown with a preamble stating the data source and the trials skipped."""
    write_table(table, csv, None, float_format="%.6g")
    shown = table.copy()
    shown["holds"] = shown["holds"].map({True: "yes", False: "NO"}).fillna("")
    for c in [c for c in ("paper_value", "project_value", "project_sd", "baseline_value") if c in shown]:
        shown[c] = shown[c].map(lambda v: "" if pd.isna(v) else f"{v:.4g}")
    source = ", ".join(sorted(set(table["source"])))
    skipped = table.loc[table["claim"].str.startswith("trials used"), "detail"]
    head = (f"# Headline numbers: the paper beside this run\n\nData source: **{source}**. "
            f"{skipped.iloc[0] if len(skipped) else ''}.\n\n")
    Path(md).write_text(head + shown.drop(columns=["source"]).to_markdown(index=False) + "\n", encoding="utf-8")
