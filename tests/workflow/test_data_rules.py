"""End to end: ``snakemake fig3 table1`` from nothing in a temporary copy of the repository, the standalone
script runs with Hydra overrides, and a recording with a marker gap longer than the limit failing cleanly.

The copy includes ``src/`` and runs with ``PYTHONPATH=<copy>/src`` so that standalone scripts (which work
from the repository root of the package they import) write into the copy, never into the real ``results/``.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow

TRIALS_PER_SUBJECT = 4


@pytest.fixture(scope="module")
def built(tmp_path_factory, copy_repo):
    """A copy of the repository in which ``snakemake -c2 fig3 table1`` has run with 4 trials per subject."""
    root = copy_repo(tmp_path_factory.mktemp("repo"))
    env = dict(os.environ, PYTHONPATH=str(root / "src"))
    cmd = [sys.executable, "-m", "snakemake", "-c2", "fig3", "table1", "--directory", str(root), "-s",
           str(root / "Snakefile"), "--config", f'overrides=["synth.trials_per_subject={TRIALS_PER_SUBJECT}"]']
    proc = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, check=False, timeout=1800)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return root, env


def test_fig3_and_table1_built_from_nothing(built):
    root, _ = built
    from obstacle_phase import paths as P
    from obstacle_phase.model.data import load_dataset

    t1 = pd.read_csv(root / P.TABLE1_CSV)
    assert list(t1["id"]) == ["A", "B"]
    assert list(t1["trials"]) == [TRIALS_PER_SUBJECT, TRIALS_PER_SUBJECT]
    assert list(t1["leg_length_cm"]) == [89, 85]
    assert "TABLE I" in (root / P.TABLE1_MD).read_text()
    from matplotlib import image as mpimg

    assert mpimg.imread(root / P.FIG3_PNG).shape[0] > 200
    assert (root / P.FIG3_PDF).read_bytes()[:4] == b"%PDF"
    ds = load_dataset(root / P.DATASET)
    assert len(ds) == 2 * TRIALS_PER_SUBJECT
    assert set(ds.split) == {"train", "test"}
    for rule in ("synthesize", "angles", "segment", "table1", "fig3"):
        assert (root / P.LOGS / f"{rule}.log").exists(), rule
        assert (root / P.BENCHMARKS / f"{rule}.tsv").exists(), rule


def test_standalone_angles_run_with_a_hydra_override(built):
    root, env = built
    out = root / "results" / "angles" / "angles.parquet"
    before = pd.read_parquet(out)
    out.unlink()
    proc = subprocess.run([sys.executable, "workflow/scripts/angles.py", "angles.gap_fill_max_frames=10"],
                          cwd=root, env=env, capture_output=True, text=True, check=False, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    after = pd.read_parquet(out)
    assert len(after) == len(before)
    # the synthetic occlusions are a few frames, so a limit of 10 frames fills them the same way as 12
    np.testing.assert_allclose(after["knee_deg"], before["knee_deg"], atol=1e-9)
    assert (root / "results" / "logs" / "angles.standalone.log").exists()


def test_standalone_bad_config_value_fails_at_compose_time(built):
    root, env = built
    proc = subprocess.run([sys.executable, "workflow/scripts/angles.py", "angles.gap_fill_max_frames=-1"],
                          cwd=root, env=env, capture_output=True, text=True, check=False, timeout=600)
    assert proc.returncode == 1
    assert proc.stderr.strip().splitlines()[-1].startswith("error: angles.gap_fill_max_frames: expected")


def test_marker_gap_longer_than_the_limit_fails_with_one_line_and_no_output(built):
    root, env = built
    from obstacle_phase.io.mcap_format import read_recording, write_recording

    manifest = pd.read_csv(root / "results" / "raw" / "manifest.csv")
    src = root / manifest["path"].iloc[1]
    rec = read_recording(src)
    i = rec.markers.names.index("L_EPICONDYLE")
    n = len(rec.markers.t_s)
    rec.markers.xyz_mm[n // 2:n // 2 + 30, i, :] = np.nan  # 30 frames > gap_fill_max_frames=12
    write_recording(src, rec)
    for p in ("angles.parquet", "trials.csv"):
        (root / "results" / "angles" / p).unlink(missing_ok=True)
    proc = subprocess.run([sys.executable, "workflow/scripts/angles.py"], cwd=root, env=env,
                          capture_output=True, text=True, check=False, timeout=600)
    assert proc.returncode == 1
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith(f"error: {manifest['trial_id'].iloc[1]}: marker L_EPICONDYLE missing for 0.25 s")
    assert "longer than angles.gap_fill_max_frames=12" in last
    assert not (root / "results" / "angles" / "angles.parquet").exists()
    assert not (root / "results" / "angles" / "trials.csv").exists()
