"""What a user meets first: a named target whose dataset is missing, a nested ``--configfile``, and the files
that must never show up for ``git add`` (the OSL environment, the user's own recordings).

Snakemake runs in a temporary copy of the repository (Snakefile, workflow/, conf/, src/): a fresh clone's
view, with no dataset in data/external/.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from obstacle_phase import paths as P
from obstacle_phase.config import compose_config, snakemake_overrides
from obstacle_phase.errors import ConfigError

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def fresh(tmp_path_factory, copy_repo):
    return copy_repo(tmp_path_factory.mktemp("fresh"))


def smk(root: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", "-n", *args], cwd=root, capture_output=True,
                          text=True, check=False, timeout=300, env=dict(os.environ, PYTHONPATH=str(root / "src")))


@pytest.mark.parametrize("target, dataset", [
    ("realism", "xu2025-cross-obstacle"),
    (P.REALISM_CSV, "xu2025-cross-obstacle"),
    ("real_phase", "xu2025-cross-obstacle"),
    ("real_imu", "awinda-obstacle-laps"),
    ("kiel_fig", "kiel2021-obstacle-bids"),
])
def test_a_target_without_its_dataset_is_one_line_naming_the_fetch(fresh, target, dataset):
    proc = smk(fresh, target)
    assert proc.returncode == 1
    (line,) = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
    assert line == (f"error: target {target} needs the dataset {dataset} in data/external/{dataset}/, which is "
                    f"not there; fetch it first: obstacle-phase datasets fetch {dataset}; add --from DIR to copy "
                    "a local mirror")


def test_real_without_any_dataset_is_one_line(fresh):
    proc = smk(fresh, "real")
    assert proc.returncode == 1
    (line,) = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
    assert line.startswith("error: target real needs at least one public dataset in data/external/")
    assert "obstacle-phase datasets fetch xu2025-cross-obstacle (or awinda-obstacle-laps, kiel2021-obstacle-bids)" \
        in line


def test_the_other_targets_still_plan(fresh):
    proc = smk(fresh, "table1", "headline")
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_a_nested_configfile_sets_the_fields_it_names(fresh, tmp_path):
    nested = tmp_path / "mine.yaml"
    nested.write_text("noise:\n  sigma_deg_step: 0.5\n  n_chunks: 3\nsynth:\n  trials_per_subject: 4\n"
                      "overrides: [experiment=quick]\n")
    proc = smk(fresh, "noise_table", "--configfile", str(nested))
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-2000:]
    assert "noise_chunk                3" in proc.stdout + proc.stderr  # the file's n_chunks, not the preset's 2
    overrides = snakemake_overrides({"noise": {"sigma_deg_step": 0.5, "n_chunks": 3}, "seed": 2,
                                     "overrides": ["experiment=quick"]})
    assert overrides == ["noise.sigma_deg_step=0.5", "noise.n_chunks=3", "seed=2", "experiment=quick"]
    cfg = compose_config(overrides)
    assert (cfg.noise.sigma_deg_step, cfg.noise.n_chunks, cfg.seed) == (0.5, 3, 2)
    # a list of mappings (data.subjects) as YAML writes it
    subjects = [{"id": "X", "gender": "Male", "height_cm": 180.0, "mass_kg": 80.0, "leg_length_mm": 900.0,
                 "age_yr": 30.0}]
    cfg = compose_config(snakemake_overrides({"data": {"subjects": subjects}}))
    assert [s.id for s in cfg.data.subjects] == ["X"] and cfg.data.subjects[0].leg_length_mm == 900.0


def test_a_nested_configfile_with_a_bad_field_is_one_line(fresh, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("noise:\n  sigma_deg_stepp: 0.5\n")
    proc = smk(fresh, "noise_table", "--configfile", str(bad))
    assert proc.returncode == 1
    (line,) = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
    assert line.startswith("error: ") and "noise.sigma_deg_stepp" in line
    with pytest.raises(ConfigError, match="noise: an empty mapping"):
        snakemake_overrides({"noise": {}})


@pytest.mark.skipif(shutil.which("git") is None or not (REPO / ".git").exists(), reason="not a git checkout")
@pytest.mark.parametrize("path, ignored", [
    (".venv-osl/bin/python", True),
    ("data/raw/A/t01.mcap", True),
    ("data/raw/subjects.csv", True),
    ("data/raw/.gitkeep", False),
    ("data/external/xu2025-cross-obstacle/Datasets/AB01/Left.xlsx", True),
    ("src/obstacle_phase/cli.py", False),
])
def test_gitignore(path, ignored):
    proc = subprocess.run(["git", "check-ignore", "--no-index", "-q", path], cwd=REPO, check=False)
    assert proc.returncode == (0 if ignored else 1), path
