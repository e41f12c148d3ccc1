"""The experiment rules' wiring, without running them: every rule declares what the issue requires, the
noise sweep fans out into ``noise.n_chunks`` jobs, and the SLURM profile parses and dry-runs the DAG.

Dry runs happen in a temporary copy of the repository (Snakefile, workflow/, conf/, src/) so that whatever
sits in the working tree's ``results/`` does not change what they plan.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
RULES = REPO / "workflow" / "rules" / "experiments.smk"
EXPERIMENT_RULES = ("rate_sim", "fig_rate", "noise_chunk", "noise_sweep", "noise_inset", "fig6",
                    "fig_noise_baselines", "headline")


@pytest.fixture(scope="module")
def copy(tmp_path_factory, copy_repo):
    return copy_repo(tmp_path_factory.mktemp("repo"))


def dry_run(root: Path, *args: str, overrides=("experiment=quick",)) -> dict[str, int]:
    """``snakemake -n`` in ``root``; returns the planned job count per rule (the 'Job stats' table)."""
    cmd = [sys.executable, "-m", "snakemake", "-n", "--directory", str(root), "-s", str(root / "Snakefile"),
           *args]
    if overrides:
        cmd += ["--config", "overrides=[" + ",".join(f'"{o}"' for o in overrides) + "]"]
    env = dict(os.environ, PYTHONPATH=str(root / "src"))
    proc = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=600, check=False)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    return job_counts(proc.stdout + proc.stderr)


def job_counts(text: str) -> dict[str, int]:
    counts: dict[str, int] = {}
    block = text.split("Job stats:")[-1] if "Job stats:" in text else ""
    for line in block.splitlines():
        m = re.match(r"^(\w+)\s+(\d+)\s*$", line.strip())
        if m and m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
        if line.strip().startswith("total"):
            break
    return counts


def rule_blocks() -> dict[str, str]:
    text = RULES.read_text()
    parts = re.split(r"^rule (\w+):\n", text, flags=re.MULTILINE)
    return {parts[i]: parts[i + 1] for i in range(1, len(parts), 2)}


def directive(block: str, name: str) -> str:
    """The body of directive ``name`` in a rule's text (up to the next directive, in any order)."""
    return re.split(r"\n    \w+:", block.split(f"{name}:", 1)[1])[0]


@pytest.mark.parametrize("rule", EXPERIMENT_RULES)
def test_every_experiment_rule_has_log_benchmark_resources_and_a_thin_script(rule):
    block = rule_blocks()[rule]
    for key in ("log:", "benchmark:", "mem_mb=", "runtime=", "conda:", "script:"):
        assert key in block, f"rule {rule}: no {key}"
    assert "config[" not in block and "CFG" not in directive(block, "params"), \
        f"rule {rule}: params must come from stage(...)/SEED only"


def test_plotting_rules_take_only_the_plot_section():
    blocks = rule_blocks()
    for rule in ("fig_rate", "fig6", "fig_noise_baselines"):
        params = directive(blocks[rule], "params")
        assert params.split() == ['**stage("plot"),'], rule


def test_the_quick_dag_plans_every_experiment_rule_and_one_job_per_noise_chunk(copy):
    counts = dry_run(copy, "all")
    from obstacle_phase.config import compose_config

    n_chunks = int(compose_config(["experiment=quick"]).noise.n_chunks)
    assert counts.get("noise_chunk") == n_chunks
    for rule in EXPERIMENT_RULES:
        assert counts.get(rule, 0) >= 1, f"{rule} not planned: {counts}"


def test_noise_n_chunks_sets_the_number_of_chunk_jobs(copy):
    counts = dry_run(copy, "noise_table", overrides=("experiment=quick", "noise.n_chunks=5"))
    assert counts["noise_chunk"] == 5 and counts["noise_sweep"] == 1


@pytest.mark.parametrize("target", ["rate_table", "noise_table", "headline", "fig6"])
def test_named_targets_resolve(copy, target):
    counts = dry_run(copy, target)
    assert counts, f"{target}: nothing planned"


def test_slurm_profile_parses_and_dry_runs_the_dag(copy):
    prof = yaml.safe_load((REPO / "workflow" / "profiles" / "slurm" / "config.yaml").read_text())
    assert prof["executor"] == "slurm"
    assert {"mem_mb", "runtime"} <= set(prof["default-resources"])
    counts = dry_run(copy, "all", "--workflow-profile", str(copy / "workflow" / "profiles" / "slurm"))
    assert counts.get("noise_chunk", 0) >= 1 and counts.get("headline") == 1


def test_experiment_presets_compose():
    from obstacle_phase.config import compose_config
    from obstacle_phase.sim.levels import sigma_levels

    quick = compose_config(["experiment=quick"])
    paper = compose_config(["experiment=paper"])
    assert 2.825 in sigma_levels(quick.noise).tolist()  # Fig. 6's inset level survives the coarse sweep
    assert sigma_levels(paper.noise).size == 119
    assert paper.ga.population == 20 and paper.ga.generations == 20 and paper.ga.elites == 3
