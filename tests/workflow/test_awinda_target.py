"""The `awinda` target end to end on a small fixture in the upstream layout (constructed sessions, no real
data), in a temporary copy of the repository; and the split's one-line refusal of an absent test."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from obstacle_phase import paths as P

REPO = Path(__file__).resolve().parents[2]
OVERRIDES = ['awinda.train_tests=["Test 6","Test 7"]', 'awinda.test_tests=["Test 9"]', "awinda.ga_population=2",
             "awinda.ga_generations=1", "awinda.n_model_seeds=1", "awinda.sigmas_deg=[0.0,1.0]",
             "awinda.noise_seeds=1", "awinda.rates_hz=[40.0,20.0]", "awinda.methods=[estimator,time_based]",
             "train.max_epochs=40", "train.patience_epochs=5"]


def _motion():
    spec = importlib.util.spec_from_file_location("realimu_motion", REPO / "tests" / "realimu" / "motion.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _copy(root: Path) -> Path:
    shutil.copy(REPO / "Snakefile", root / "Snakefile")
    for d in ("workflow", "conf", "src"):
        shutil.copytree(REPO / d, root / d, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake",
                                                                             "results"))
    return root


def _smk(root: Path, *args, overrides=OVERRIDES):
    cmd = [sys.executable, "-m", "snakemake", *args, "--directory", str(root), "-s", str(root / "Snakefile")]
    if overrides:
        cmd += ["--config", "overrides=[" + ",".join("'" + o + "'" for o in overrides) + "]"]
    # the fixture is laid out like the real dataset but is not its pinned bytes: used as unverified
    env = dict(os.environ, PYTHONPATH=str(root / "src"), **{P.EXTERNAL_ENV: "unverified"})
    return subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=1500, check=False)


@pytest.fixture(scope="module")
def fixture_repo(tmp_path_factory):
    root = _copy(tmp_path_factory.mktemp("awinda_repo"))
    m = _motion()
    for k, test in enumerate(("Test 6", "Test 7", "Test 9", "Test 12")):  # Test 12: present, never named
        m.write_session(root / P.AWINDA_ROOT, test, n_blocks=3, seed=k)
    return root


def test_awinda_target_builds_every_output_on_the_fixture(fixture_repo):
    proc = _smk(fixture_repo, "-c2", "awinda")
    assert proc.returncode == 0, proc.stderr[-3000:]
    for path in P.AWINDA_OUTPUTS.values():
        assert (fixture_repo / path).stat().st_size > 0, path
    pairs = pd.read_csv(fixture_repo / P.AWINDA_OUTPUTS["pairs"])
    assert set(pairs["test"]) == {"Test 9"} and len(pairs) == 3  # three constructed pairs, held out only
    train = pd.read_csv(fixture_repo / P.AWINDA_PAIRS.format(side="train"))
    assert set(train["test"]) == {"Test 6", "Test 7"}  # Test 12 nobody named is never read
    angle = pd.read_csv(fixture_repo / P.AWINDA_OUTPUTS["angle_accuracy"])
    assert set(angle["joint"]) == {"knee", "thigh"} and (angle["mean_traj_nrmse_pct"] > 0).all()
    rate = pd.read_csv(fixture_repo / P.AWINDA_OUTPUTS["rate_accuracy"])
    assert set(rate["rate_hz"]) == {40.0, 20.0} and set(rate["reference"]) == {"network", "mean"}
    assert set(rate.loc[rate["rate_hz"] == 20.0, "sampling"]) == {"down-sampled from 40 Hz"}
    trig = pd.read_csv(fixture_repo / P.AWINDA_OUTPUTS["trigger"])
    tot = trig[trig["test"] == "all"].iloc[0]
    assert tot["crossings"] == 3 and tot["entered"] + tot["missed"] == 3
    head = (fixture_repo / P.AWINDA_OUTPUTS["headline_md"]).read_text()
    assert "held-out subjects" in head and "mean trajectory" in head
    assert "unverified" in proc.stderr  # the fixture's Test 6/7/9 are not pinned by the registry


def test_changing_the_test_split_leaves_the_train_side_alone(fixture_repo):
    proc = _smk(fixture_repo, "-n", "awinda", overrides=[o for o in OVERRIDES if "test_tests" not in o]
                + ['awinda.test_tests=["Test 12"]'])
    assert proc.returncode == 0, proc.stderr[-2000:]
    text = proc.stdout + proc.stderr
    assert "rule awinda_eval" in text or "awinda_eval" in text
    for rule in ("awinda_ga", "awinda_train"):
        assert f"rule {rule}:" not in text, rule


def test_an_absent_named_test_fails_in_one_line(fixture_repo):
    proc = _smk(fixture_repo, "-n", "awinda", overrides=[o for o in OVERRIDES if "test_tests" not in o]
                + ['awinda.test_tests=["Test 10"]'])
    assert proc.returncode != 0
    assert "awinda.test_tests: folder 'Test 10' absent" in proc.stdout + proc.stderr
