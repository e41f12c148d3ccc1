"""The `real` target on small fixture datasets laid out like the real ones, and `all` without them.

Everything runs in a temporary copy of the repository (Snakefile, workflow/, conf/, src/): the fixture
workbooks are written there in the Xu 2025 layout (``Datasets/ABxx/{Left,Right}.xlsx``) by the loader's own
writer from synthetic cycles, never from the real files.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from obstacle_phase import paths as P
from obstacle_phase.datasets.xu import write_xu_workbook

REPO = Path(__file__).resolve().parents[2]
import dataset_writers as W
from xu_fixture import walk_angles, xu_table

#: a small real-crossing run: two rates at sigma 0, one noise level, two methods, one chunk
OVERRIDES = ["real.rates_hz=[25.0,100.0]", "real.rate_sigmas_deg=[0.0]", "real.sigmas_deg=[0.0,2.0]",
             "real.noise_rate_hz=100.0", "real.n_chunks=1", "real.methods=[estimator,time_based]",
             "real.heights_mm=[150,300]"]
REAL_RULES = {"real_chunk", "real_phase", "real_fig", "real_imu", "real"}
#: the fixture walk's crossings: right leads at strides 6 and 10, left at 15 (the other leg trails each)
AWINDA_CROSSINGS = [("right", 6), ("left", 6), ("right", 10), ("left", 10), ("left", 15), ("right", 16)]


def write_xu_fixture(root: Path) -> pd.DataFrame:
    """Xu-layout workbooks for AB01 (tuning) and AB07 (held out), every height, three trials per height."""
    table = xu_table(subjects=("AB01", "AB07"), heights=(75, 150, 225, 300), trials_per_group=3)
    for (subject, limb), g in table.groupby(["subject", "limb"]):
        labels = [f"h{int(h)}" for h in g["height_mm"]]
        sheets = {sheet: list(zip(labels, g[col])) for sheet, col in
                  (("hip_angle", "hip_deg"), ("knee_angle", "knee_deg"), ("ankle_angle", "ankle_deg"))}
        write_xu_workbook(root / P.XU_ROOT / "Datasets" / subject / f"{limb.capitalize()}.xlsx", sheets)
    return table


def write_awinda_fixture(root: Path) -> None:
    """An Awinda session in the mirror's layout (MT_*.txt per sensor + myIMUMappings.xml) whose thigh and
    shank sensors move as a 1 Hz walk with crossing strides (after 2 s of standing, for the static window)."""
    import numpy as np
    from scipy.spatial.transform import Rotation

    base = root / P.AWINDA_ROOT
    data = base / "Data" / "Awinda IMUs" / "Test 4"
    data.mkdir(parents=True)
    (base / "Analysis" / "Setup").mkdir(parents=True)
    W.write_awinda_mapping(base / "Analysis" / "Setup" / "myIMUMappings.xml")
    walk = walk_angles(AWINDA_CROSSINGS, duration_s=22.0, start_s=3.0)
    t = walk["t_s"].to_numpy()
    fade = np.clip((t - 2.0) / 1.0, 0.0, 1.0)  # stand still first
    rng = np.random.default_rng(0)
    heading = np.full(t.size, 0.4)
    for dev, (_, _, seg) in W.AWINDA_SENSORS.items():
        angle = fade * walk[f"{seg}_deg"].to_numpy() if seg != "pelvis" else np.zeros(t.size)
        rot = W._segment_rotation(heading, angle) * Rotation.from_rotvec(rng.normal(size=3))
        q = rot.as_quat()[:, [3, 0, 1, 2]]
        acc = rot.inv().apply([0.0, 0.0, 9.81])
        W.write_awinda_txt(data / f"MT_2026-06-18_12h51_01210270-000-000_{dev}.txt", np.arange(t.size) + 100,
                           acc, q, dev)


def smk(root: Path, *args: str, overrides=OVERRIDES, env_extra=None, timeout=900):
    cmd = [sys.executable, "-m", "snakemake", *args, "--directory", str(root), "-s", str(root / "Snakefile")]
    if overrides:
        cmd += ["--config", "overrides=[" + ",".join(f'"{o}"' for o in overrides) + "]"]
    # the fixtures are laid out like the real datasets but are not their pinned bytes: used as unverified
    env = dict(os.environ, PYTHONPATH=str(root / "src"), **{P.EXTERNAL_ENV: "unverified", **(env_extra or {})})
    return subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=timeout, check=False)


def planned(proc) -> set[str]:
    text = proc.stdout + proc.stderr
    block = text.split("Job stats:")[-1] if "Job stats:" in text else ""
    rules = set()
    for line in block.splitlines()[3:]:
        parts = line.split()
        if not parts or parts[0] == "total":
            break
        rules.add(parts[0])
    return rules


@pytest.fixture(scope="module")
def fresh(tmp_path_factory, copy_repo):
    return copy_repo(tmp_path_factory.mktemp("fresh"))


def test_all_without_datasets_plans_no_real_rule_and_real_says_what_to_fetch(fresh):
    proc = smk(fresh, "-n", "all")
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    rules = planned(proc)
    assert "rate_sim" in rules and not rules & (REAL_RULES | {"realism"})
    proc = smk(fresh, "-n", "real")
    assert proc.returncode != 0
    assert "obstacle-phase datasets fetch xu2025-cross-obstacle" in proc.stdout + proc.stderr


def test_all_with_datasets_includes_the_real_rules_unless_switched_off(tmp_path, copy_repo):
    root = copy_repo(tmp_path)
    write_xu_fixture(root)
    with_data = planned(smk(root, "-n", "all"))
    assert {"real_chunk", "real_phase", "real_fig"} <= with_data
    off = smk(root, "-n", "all", env_extra={P.EXTERNAL_ENV: "off"})
    assert off.returncode == 0 and not planned(off) & REAL_RULES


def test_real_target_builds_table_and_figure_on_fixture_workbooks(tmp_path, copy_repo):
    root = copy_repo(tmp_path)
    write_xu_fixture(root)
    write_awinda_fixture(root)
    # the realism rule (helper realism's) is part of `real` when present; this test is about the real_* rules
    assert {"real_chunk", "real_phase", "real_fig", "real_imu", "realism"} <= planned(smk(root, "-n", "real"))
    proc = smk(root, "-c2", P.REAL_TABLE, P.REAL_FIG, P.REAL_IMU_TABLE)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    table = pd.read_csv(root / P.REAL_TABLE)
    # two subjects: splits all, tuning (AB01) and held_out (AB07); 3 conditions x 2 references x 2 methods each
    assert set(table["split"]) == {"all", "tuning", "held_out"}
    assert set(table.loc[table.split == "held_out", "subjects"]) == {"AB07"}
    assert len(table) == 3 * 3 * 2 * 2
    assert set(zip(table["rate_hz"], table["sigma_deg"])) == {(25.0, 0.0), (100.0, 0.0), (100.0, 2.0)}
    assert table["progress_rmse"].between(0, 1).all() and table["accuracy"].between(0, 1).all()
    trials = pd.read_csv(root / P.REAL_TRIALS)
    # one trial per (subject, limb, height) streams: 2 x 2 x 2 heights
    assert trials["key"].nunique() == 8
    assert (root / P.REAL_FIG).stat().st_size > 10_000
    for rule in ("real_chunk_0", "real_phase", "real_fig", "real_imu"):
        assert (root / P.LOGS / f"{rule}.log").exists()
    imu = pd.read_csv(root / P.REAL_IMU_TABLE)
    # six crossings found through the sensor files: per (leg, role) and over all, both methods
    assert set(zip(imu["leg"], imu["role"])) == {("all", "all"), ("left", "leading"), ("left", "trailing"),
                                                 ("right", "leading"), ("right", "trailing")}
    assert set(imu.loc[imu.leg == "all", "n_trials"]) == {6}
    assert set(imu["rate_hz"]) == {40.0}
