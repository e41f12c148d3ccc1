"""The README's results table is the rendering of a run's ``headline.md`` (``python -m obstacle_phase.readme``)
and states the claims the current code and config make.

The table itself comes from a whole run, too long for a test; what is checked here: the rendering (a
headline written by the headline rule comes out as the README's rows), that the README's block has exactly
that form, and that its claims and the paper's values are those the headline code makes with the default
config now. A changed claim, a changed paper value or a changed default rate or noise range fails here until
the table is regenerated from a new run.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from obstacle_phase import readme as rd
from obstacle_phase.config import NoiseConfig, PaperConfig, RateConfig
from obstacle_phase.figures.headline import write_headline
from obstacle_phase.sim.config import METHODS
from obstacle_phase.sim.headline import headline_table
from obstacle_phase.sim.levels import sigma_levels

ROOT = Path(__file__).resolve().parents[1]


def _toy_headline(tmp_path) -> str:
    """The headline.md the headline rule writes for toy tables over the default rates and noise levels."""
    rate_cfg, noise_cfg = RateConfig(), NoiseConfig()
    angle = pd.DataFrame({"joint": ["knee", "thigh", "knee", "thigh"], "model_seed": [0, 0, 1, 1],
                          "nrmse_pct": [6.0, 9.0, 6.5, 9.5], "r": [0.99, 0.96, 0.98, 0.95]})
    rate = pd.DataFrame([{"rate_hz": r, "method": m, "accuracy": 0.8, "accuracy_sd": 0.01, "latency_mode": "fixed",
                          "n_skipped": 0} for r in rate_cfg.rates_hz for m in METHODS])
    sweep = pd.DataFrame([{"sigma_deg": float(s), "seed": seed, "trial_id": "A/1", "method": m, "model_seed": 0,
                           "progress_rmse": 0.05 + 0.01 * s, "progress_max_error": 0.1, "accuracy": 0.8,
                           "knee_rmse_deg": 1.0, "n_updates": 50}
                          for s in sigma_levels(noise_cfg) for seed in (0, 1) for m in METHODS])
    trials = pd.DataFrame({"trial_id": ["A/1", "A/2"], "source": "synthetic", "status": "ok"})
    table = headline_table(angle, rate, sweep, trials, paper_cfg=PaperConfig(), rate_cfg=rate_cfg,
                           noise_cfg=noise_cfg)
    write_headline(table, tmp_path / "headline.csv", tmp_path / "headline.md")
    return (tmp_path / "headline.md").read_text(encoding="utf-8")


def _readme_rows(readme: str) -> list[list[str]]:
    s, e = rd.readme_blocks(readme)
    lines = [ln for ln in readme[s:e].splitlines() if ln.startswith("|")]
    assert lines and lines[0] == "| " + " | ".join(rd.HEADER) + " |", lines[:1]
    return [[c.strip() for c in ln.strip("|").split("|")] for ln in lines[2:]]


def test_a_headline_renders_as_one_row_per_claim(tmp_path):
    md = _toy_headline(tmp_path)
    rows = rd.parse_headline_md(md)
    text = rd.readme_with_results(f"intro\n{rd.START} (x) -->\nold\n{rd.END}\noutro\n", md, "on a 2-core machine")
    assert text.startswith("intro\n") and text.endswith(f"{rd.END}\noutro\n") and "\nold\n" not in text
    table = _readme_rows(text)
    assert len(table) == len(rows) - 1  # the trials row becomes the line under the table
    knee = next(r for r in table if r[0] == "knee angle normalised RMSE")
    assert knee[:3] == ["knee angle normalised RMSE", "6.78%", "6.25 ± 0.3536%"]
    assert {r[4] for r in table} <= {"yes", "**no**", ""} and any(r[4] == "**no**" for r in table)
    assert "Data: synthetic, 2 trials (skipped: none)." in text and "Run: on a 2-core machine" in text
    # a second rendering keeps the README's run note
    assert rd.readme_with_results(text, md) == text


def test_a_file_that_is_no_headline_fails_in_one_line():
    with pytest.raises(ValueError, match="headline.md: no Markdown table"):
        rd.parse_headline_md("# Headline\n\nnothing\n")
    with pytest.raises(ValueError, match=r"columns \['holds'"):
        rd.parse_headline_md("| claim | paper_value | project_value | project_sd | unit |\n|---|---|---|---|---|\n"
                             "| a | 1 | 2 | 3 | % |\n")


def test_the_readme_table_has_the_generated_form_and_says_how_it_was_run():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    rows = _readme_rows(readme)
    assert rows, "README.md: the results table is empty; run `python -m obstacle_phase.readme` after a run"
    assert all(len(r) == 5 and r[4] in {"yes", "**no**", ""} for r in rows), rows
    s, e = rd.readme_blocks(readme)
    assert "\nData: " in readme[s:e] and rd.run_note_of(readme), "README.md: the results block has no Data/Run line"


def test_the_readme_table_states_the_claims_the_code_makes_now(tmp_path):
    """Every claim of the default config's headline (the synthetic reproduction rows and the tracker's) is a
    row of the README's table with the same paper value; the rows on real crossings come from the datasets."""
    expected = {r["claim"]: r for r in rd.parse_headline_md(_toy_headline(tmp_path))}
    readme = {r[0]: r for r in _readme_rows((ROOT / "README.md").read_text(encoding="utf-8"))}
    for claim, row in expected.items():
        if claim.startswith("trials used"):
            continue
        assert claim in readme, (f"README.md results table: no row {claim!r}; regenerate it from a run "
                                 "(python -m obstacle_phase.readme)")
        want = rd._value(row["paper_value"], "", row["unit"])
        assert readme[claim][1] == want, f"README.md: {claim!r}: paper value {readme[claim][1]!r}, config {want!r}"
    extra = [c for c in readme if c not in expected and "on real" not in c]
    assert not extra, f"README.md results table: rows the headline code no longer makes: {extra}"


def test_the_mean_trajectory_column_shows_the_baseline_a_prediction_row_must_beat():
    md = ("| claim | paper_value | project_value | project_sd | baseline_value | unit | holds | detail |\n"
          "|---|---|---|---|---|---|---|---|\n"
          "| knee angle normalised RMSE | 6.78 | 6.99 | 1.18 | 8.41 | % of range | NO | x |\n"
          "| phase accuracy at every rate 25-150 Hz (worst rate) | 100 | 64.06 | 4.1 |  | % of updates | NO | x |\n")
    rows = [[c.strip() for c in ln.strip("|").split("|")] for ln in rd.results_table(rd.parse_headline_md(md))
            .splitlines()[2:]]
    assert rows[0] == ["knee angle normalised RMSE", "6.78%", "6.99 ± 1.18%", "8.41%", "**no**"]
    assert rows[1][3] == ""
