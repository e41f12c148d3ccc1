"""End to end on the quick config: ``snakemake -c2 all`` from nothing builds every table and figure; the
report builds; a plotting change reruns only plotting rules and a ``noise.*`` change only the noise rules; a
run killed with SIGKILL and rerun with ``--rerun-incomplete`` gives byte-identical tables (so two runs with
the same seed do); another ``seed=`` changes them.

Runs happen in temporary copies of the repository (Snakefile, workflow/, conf/, src/ with
``PYTHONPATH=<copy>/src``), never in the working tree. Every run pins ``rate.latency_mode=fixed``: with the
default measured latency, which samples the estimator skips depends on the machine's speed at that moment
(``obstacle_phase.sim.config``), and these tests are about the workflow's reproducibility.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from obstacle_phase import paths as P

REPO = Path(__file__).resolve().parents[2]
OVERRIDES = ["experiment=quick", "rate.latency_mode=fixed"]
PLOT_RULES = {"fig3", "fig5", "ga_history", "fig_rate", "fig6", "fig_noise_baselines", "crossing_side_view", "all"}
NOISE_RULES = {"noise_chunk", "noise_sweep", "noise_inset", "headline", "fig6", "fig_noise_baselines", "all"}
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def make_copy(tmp_path_factory, copy_repo):
    """``make_copy(root)``: a fresh copy of the repository's code, always from one snapshot taken when the
    module starts, so that runs compared with each other run the same code even while the working tree
    changes."""
    snapshot = copy_repo(tmp_path_factory.mktemp("snapshot"))
    return lambda root: copy_repo(root, snapshot)


def smk(root: Path, *args: str, overrides=OVERRIDES) -> list[str]:
    cmd = [sys.executable, "-m", "snakemake", *args, "--directory", str(root), "-s", str(root / "Snakefile")]
    if overrides:
        cmd += ["--config", "overrides=[" + ",".join(f'"{o}"' for o in overrides) + "]"]
    return cmd


def env_for(root: Path) -> dict:
    return dict(os.environ, PYTHONPATH=str(root / "src"))


def run(root: Path, *args: str, overrides=OVERRIDES, timeout=1800) -> subprocess.CompletedProcess:
    proc = subprocess.run(smk(root, *args, overrides=overrides), cwd=root, env=env_for(root),
                          capture_output=True, text=True, timeout=timeout, check=False)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    return proc


def text(proc: subprocess.CompletedProcess) -> str:
    """Everything Snakemake printed (its job listing goes to stderr or stdout depending on the version)."""
    return proc.stdout + proc.stderr


def planned_rules(text: str) -> dict[str, int]:
    counts: dict[str, int] = {}
    for line in text.split("Job stats:")[-1].splitlines() if "Job stats:" in text else []:
        m = re.match(r"^(\w+)\s+(\d+)\s*$", line.strip())
        if m and m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
        if line.strip().startswith("total"):
            break
    return counts


def tables(root: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((root / P.TABLES).glob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def reference(tmp_path_factory, make_copy):
    """An uninterrupted ``snakemake -c2 all`` on the quick config, from nothing."""
    root = make_copy(tmp_path_factory.mktemp("reference"))
    t0 = time.perf_counter()
    run(root, "-c2", "all")
    print(f"quick DAG -c2 all: {time.perf_counter() - t0:.0f} s")
    return root


def test_all_builds_every_experiment_output_from_nothing(reference):
    from obstacle_phase.config import compose_config
    from obstacle_phase.sim.levels import sigma_levels

    cfg = compose_config(OVERRIDES)
    rate = pd.read_csv(reference / P.RATE_TABLE)
    methods = list(cfg.rate.methods)
    assert set(zip(rate.rate_hz, rate.method)) == {(float(r), m) for r in cfg.rate.rates_hz for m in methods}
    assert rate[["progress_rmse", "progress_max_error", "accuracy", "knee_rmse_deg"]].notna().all().all()
    assert ((rate.accuracy >= 0) & (rate.accuracy <= 1)).all()
    sweep = pd.read_csv(reference / P.NOISE_TABLE)
    n_test = pd.read_csv(reference / P.RATE_TRIALS).trial_id.nunique()
    assert len(sweep) == sigma_levels(cfg.noise).size * cfg.noise.seeds_per_level * n_test * len(methods)
    for col in ("sigma_deg", "seed", "trial_id", "method", "progress_rmse", "progress_max_error", "accuracy"):
        assert col in sweep.columns
    head = pd.read_csv(reference / P.HEADLINE_CSV)
    # 7 claims + the trials row by the paper's method; the tracker's 3 phase claims beside them when it runs
    tracker = head.claim.str.contains(r"\[tracker", regex=True)
    assert (~tracker).sum() == 8 and tracker.sum() == (3 if "tracker" in methods else 0)
    assert set(head.source) == {"synthetic"}
    assert head.project_value.notna().all()
    md = (reference / P.HEADLINE_MD).read_text()
    assert "synthetic" in md and "6.78" in md
    for fig in (P.FIG6_PNG, P.RATE_FIG, P.NOISE_BASELINES_FIG):
        from matplotlib import image as mpimg

        assert mpimg.imread(reference / fig).shape[0] > 200, fig
    assert (reference / P.FIG6_PDF).read_bytes()[:4] == b"%PDF"
    with np.load(reference / P.NOISE_INSET) as z:
        assert float(z["sigma_deg"]) == pytest.approx(2.825)
        assert z["cs_noisy_deg"].size == z["cs_true_deg"].size > 0
    for rule in ("rate_sim", "noise_chunk_0", "noise_sweep", "noise_inset", "fig6", "headline"):
        assert (reference / P.BENCHMARKS / f"{rule}.tsv").exists(), rule
        assert (reference / P.LOGS / f"{rule}.log").exists(), rule


def test_report_has_every_figure_and_table_with_a_caption(reference):
    run(reference, "--report", str(reference / P.REPORT_HTML))
    html = (reference / P.REPORT_HTML).read_text(errors="replace")
    for name in ("fig6_noise.png", "rate_accuracy.csv", "noise_sweep.csv", "headline.csv", "noise_baselines.png"):
        assert name in html, name
    assert "Fig. 6" in html
    assert "genetic architecture search" in html  # the front page, workflow/report/workflow.rst


def planned_with_reasons(text: str) -> dict[str, list[str]]:
    """Rule -> the 'reason:' lines of its planned jobs, from a dry run's job listing."""
    out: dict[str, list[str]] = {}
    rule = None
    for line in text.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):", line)
        if m:
            rule = m.group(1)
            out.setdefault(rule, [])
        elif rule and line.strip().startswith("reason:"):
            out[rule].append(line.strip())
    return out


def params_changed(text: str) -> set[str]:
    """Rules with a job whose reasons include changed params (Snakemake joins a job's reasons with '; ')."""
    return {r for r, reasons in planned_with_reasons(text).items()
            if any("Params have changed" in x for x in reasons)}


#: a change of one claim of the paper -> every job the dry run plans (no simulation reruns)
PAPER_RERUNS = {
    "paper.noise_progress_rmse_max=0.03": {"headline", "all"},
    "paper.knee_r=0.9": {"evaluate", "fig5", "headline", "all"},
    "noise.inset_sigma_deg=2.0": {"noise_inset", "fig6", "all"},
}


@pytest.mark.parametrize("override", list(PAPER_RERUNS))
def test_a_verdict_or_inset_field_plans_no_simulation(reference, override):
    """Issue 9: ``noise.paper_progress_rmse_max`` used to plan all noise_chunk jobs again; a claim of the
    paper now lives in ``paper:`` and reruns the verdict alone."""
    out = text(run(reference, "-n", "all", overrides=[*OVERRIDES, override]))
    assert set(planned_rules(out)) == PAPER_RERUNS[override], planned_with_reasons(out)
    # the jobs whose params changed are the first readers; the others follow from their inputs
    assert params_changed(out) <= PAPER_RERUNS[override], planned_with_reasons(out)


def test_a_plotting_option_reruns_only_plotting_rules(reference):
    """Snakemake's params trigger after ``plot.dpi=99``: only plotting rules changed params, and the dry run
    plans nothing else. (``--list-changes params`` cannot show this in Snakemake 9.27: it also lists one
    output of every unchanged job, because ``ParamsChange.__or__`` keeps the files of an empty change.)"""
    out = text(run(reference, "-n", "all", overrides=[*OVERRIDES, "plot.dpi=99"]))
    assert params_changed(out) == PLOT_RULES - {"all"}, planned_with_reasons(out)
    assert set(planned_rules(out)) <= PLOT_RULES, planned_rules(out)


def test_a_noise_option_reruns_only_the_noise_rules(reference):
    out = text(run(reference, "-n", "all", overrides=[*OVERRIDES, "noise.seeds_per_level=1"]))
    # Snakemake gives one reason per job: jobs downstream of the chunks show "input updated" instead
    changed = params_changed(out)
    assert "noise_chunk" in changed and changed <= {"noise_chunk", "noise_sweep", "noise_inset", "headline"}, \
        planned_with_reasons(out)
    planned = planned_rules(out)
    assert planned["noise_chunk"] >= 1 and set(planned) <= NOISE_RULES, planned


def test_killed_run_rerun_gives_the_uninterrupted_runs_tables(reference, tmp_path, make_copy):
    """SIGKILL while the first noise chunk runs; --unlock, rerun with --rerun-incomplete; every table is
    byte-identical to the uninterrupted run's.

    The reference is a separate, uninterrupted run with the same seed, so this also checks that two runs
    with the same seed give byte-identical tables.
    """
    root = make_copy(tmp_path / "killed")
    proc = subprocess.Popen(smk(root, "-c2", "all"), cwd=root, env=env_for(root), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    started = root / P.LOGS / "noise_chunk_0.log"
    deadline = time.monotonic() + 1800
    while proc.poll() is None and not started.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be killed mid-DAG"
    time.sleep(0.5)  # well inside the chunk: its output is not written yet
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    assert not (root / P.NOISE_TABLE).exists()
    # a SIGKILLed Snakemake cannot remove its lock: --unlock is the documented first step of the rerun
    run(root, "--unlock")
    run(root, "-c2", "all", "--rerun-incomplete")
    got, want = tables(root), tables(reference)
    assert set(got) == set(want)
    for name in want:
        assert got[name] == want[name], f"{name} differs after kill + rerun"


def test_another_seed_changes_the_tables(reference, tmp_path):
    """A new root seed reruns every seeded stage (dry run), and the noise stage's tables change with it.

    Rerunning the whole DAG would take another few minutes; instead the noise chunks are forced to rerun on
    the reference's data and predictions with ``seed=1`` (``--rerun-triggers mtime`` keeps the upstream).
    """
    ov = [*OVERRIDES, "seed=1"]
    planned = planned_rules(text(run(reference, "-n", "all", overrides=ov)))
    assert {"synthesize", "segment", "noise_chunk", "noise_inset"} <= set(planned), planned
    root = tmp_path / "seed1"
    shutil.copytree(reference, root, symlinks=True)
    run(root, "-c2", "noise_table", "--forcerun", "noise_chunk", "--rerun-triggers", "mtime", overrides=ov)
    a = pd.read_csv(reference / P.NOISE_TABLE)
    b = pd.read_csv(root / P.NOISE_TABLE)
    assert list(a.columns) == list(b.columns) and len(a) == len(b)
    est = a.method == "estimator"
    assert not np.allclose(a.loc[est, "progress_rmse"], b.loc[est, "progress_rmse"])
