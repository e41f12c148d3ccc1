"""The README's results table, generated from a whole run's ``results/tables/headline.md``.

``python -m obstacle_phase.readme`` (after ``snakemake -c2 all``) rewrites the block between the README's
``<!-- results:start`` and ``<!-- results:end -->`` markers from the run's headline table: one row per claim,
the paper's value, this version's, whether it holds. ``--check`` exits 1 when the README's block differs from
the run's instead. ``--run-note TEXT`` replaces the ``Run:`` line under the table that says how the run was
made (date, command, machine load); without it the README's own line is kept. ``--figure PNG`` also copies
a figure of that run to ``docs/figures/overview.png``, the README's opening figure. tests/test_readme_results.py
checks the block is this module's rendering and that its claims and paper values are the configured ones.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
from pathlib import Path

START = "<!-- results:start"
END = "<!-- results:end -->"
#: the table's columns in the README
HEADER = ["claim", "paper", "this version", "mean trajectory", "holds"]


def parse_headline_md(text: str) -> list[dict[str, str]]:
    """The rows of the Markdown table of a ``headline.md`` (as written by ``figures.headline.write_headline``),
    each a dict of its column names to the cell text; one-line errors on anything else."""
    lines = [ln for ln in text.splitlines() if ln.startswith("|")]
    if len(lines) < 3:
        raise ValueError("headline.md: no Markdown table (expected the headline rule's output)")
    names = [c.strip() for c in lines[0].strip("|").split("|")]
    need = {"claim", "paper_value", "project_value", "project_sd", "unit", "holds"}
    if not need <= set(names):
        raise ValueError(f"headline.md: columns {sorted(need - set(names))} missing (have {names})")
    rows = []
    for ln in lines[2:]:
        cells = [c.strip() for c in ln.strip().strip("|").split("|")]
        if len(cells) != len(names):
            raise ValueError(f"headline.md: row {ln[:60]!r}: expected {len(names)} cells, got {len(cells)}")
        rows.append(dict(zip(names, cells)))
    return rows


def _value(v: str, sd: str, unit: str) -> str:
    if not v:
        return ""
    unit = {"% of range": "%", "% of updates": "%", "% of cycle": "%"}.get(unit, unit)
    sep = "" if unit == "%" else " "
    text = f"{v} ± {sd}" if sd else v
    return f"{text}{sep}{unit}" if unit else text


def results_table(rows: list[dict[str, str]]) -> str:
    """The README's table of the headline rows: claim, the paper's value, this version's (± SD over model
    seeds where there is one) with its unit, the mean trajectory's value a prediction row must beat (the
    ``baseline_value`` column, where the headline has one), and whether the claim holds (**no** in bold)."""
    out = ["| " + " | ".join(HEADER) + " |", "| " + " | ".join("---" for _ in HEADER) + " |"]
    for r in rows:
        claim = r["claim"].strip()
        if claim.startswith("trials used"):
            continue  # said in the line under the table
        holds = {"yes": "yes", "NO": "**no**"}.get(r["holds"], r["holds"])
        unit = r["unit"]
        paper = _value(r["paper_value"], "", unit)
        mine = _value(r["project_value"], r["project_sd"], unit)
        mean = _value(r.get("baseline_value", ""), "", unit)
        out.append(f"| {claim} | {paper} | {mine} | {mean} | {holds} |")
    return "\n".join(out) + "\n"


def trials_line(rows: list[dict[str, str]], text: str) -> str:
    """The data source and trials used, from the headline's preamble and its closing row."""
    m = re.search(r"Data source: \*\*([^*]+)\*\*", text)
    used = [r for r in rows if r["claim"].startswith("trials used")]
    n = used[0]["project_value"] if used else "?"
    skipped = used[0].get("detail", "") if used else ""
    return f"Data: {m.group(1) if m else 'unknown'}, {n} trials ({skipped or 'skipped: none'})."


def block(headline_md: str, run_note: str) -> str:
    """The README block: the table, then the data line and the run note."""
    rows = parse_headline_md(headline_md)
    note = " ".join(run_note.split())
    return f"\n{results_table(rows)}\n{trials_line(rows, headline_md)}\n" + (f"Run: {note}\n" if note else "")


def readme_blocks(readme: str) -> tuple[int, int]:
    """Start (after the start marker's line) and end (the end marker) offsets of the README's results block."""
    if START not in readme or END not in readme:
        raise ValueError(f"README.md: no results block (expected {START} ... --> and {END})")
    start = readme.index("-->", readme.index(START)) + len("-->")
    return start, readme.index(END)


def run_note_of(readme: str) -> str:
    """The run note of the README's current block: its ``Run:`` line, without the word."""
    s, e = readme_blocks(readme)
    notes = [ln.removeprefix("Run:").strip() for ln in readme[s:e].splitlines() if ln.startswith("Run:")]
    return notes[-1] if notes else ""


def readme_with_results(readme: str, headline_md: str, run_note: str | None = None) -> str:
    """README text with its results block rewritten from ``headline_md`` (the run note kept unless given)."""
    s, e = readme_blocks(readme)
    note = run_note_of(readme) if run_note is None else run_note
    return readme[:s] + block(headline_md, note) + readme[e:]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m obstacle_phase.readme", description=__doc__.split("\n\n")[0])
    p.add_argument("--headline", default="results/tables/headline.md", help="the run's headline table")
    p.add_argument("--readme", default="README.md")
    p.add_argument("--run-note", default=None, help="how the run was made (date, command, load): replaces "
                   "the README's line under the table")
    p.add_argument("--check", action="store_true", help="exit 1 if the README's block differs from the run's")
    p.add_argument("--figure", default=None, metavar="PNG", help="copy this figure to docs/figures/overview.png "
                   "(e.g. results/figures/replay_A_trial_001.png from obstacle-phase replay)")
    args = p.parse_args(argv)
    headline, readme_path = Path(args.headline), Path(args.readme)
    if not headline.is_file():
        print(f"error: {headline}: not found; run `snakemake -c2 all` (or `snakemake -c2 headline`) first",
              file=sys.stderr)
        return 1
    readme = readme_path.read_text(encoding="utf-8")
    try:
        new = readme_with_results(readme, headline.read_text(encoding="utf-8"), args.run_note)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if args.check:
        if new != readme:
            print(f"error: {readme_path}: results table differs from {headline}: run `python -m "
                  "obstacle_phase.readme`", file=sys.stderr)
            return 1
        return 0
    readme_path.write_text(new, encoding="utf-8")
    print(readme_path)
    if args.figure:
        figure = Path(args.figure)
        if not figure.is_file():
            print(f"error: {figure}: not found", file=sys.stderr)
            return 1
        dest = readme_path.parent / "docs" / "figures" / "overview.png"
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(figure, dest)
        print(dest)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
