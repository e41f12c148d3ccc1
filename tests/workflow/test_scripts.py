"""Scripts declare nothing their rule already says, and a failed run keeps every earlier output.

Every ``workflow/scripts/*.py`` ends in ``stage_main(main, snakemake=globals().get("snakemake"))``; run on its
own it takes its rule's job from the Snakefile (:func:`obstacle_phase.workflow_io.snakefile_job`). The
standalone runs work in a copy of the repository (``PYTHONPATH=<copy>/src``), never in the real ``results/``.
"""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from obstacle_phase import paths as P
from obstacle_phase.errors import ConfigError
from obstacle_phase.workflow_io import snakefile_job, split_argv

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = sorted((REPO / "workflow" / "scripts").glob("*.py"))
#: wildcard values for the rules that have wildcards
WILDCARDS = {"noise_chunk": {"chunk": "1"}, "real_chunk": {"chunk": "1"}, "train": {"model_seed": "0"},
             "export_onnx": {"model_seed": "0"}, "awinda_data": {"side": "train"},
             "awinda_train": {"model_seed": "0"}}


def _stage_main_calls(path: Path) -> list[ast.Call]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) == "stage_main"]


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_script_passes_its_rule_nothing_but_main_and_snakemake(script):
    calls = _stage_main_calls(script)
    assert len(calls) == 1, script
    call = calls[0]
    assert [ast.unparse(a) for a in call.args] == ["main"]
    assert [(k.arg, ast.unparse(k.value)) for k in call.keywords] == [("snakemake", "globals().get('snakemake')")]


@pytest.fixture(scope="module")
def every_rule_root(tmp_path_factory):
    """The repository's workflow (linked) with an empty Xu workbook and empty Kiel files, so that the rules
    defined only when the external data are present (``realism``, ``kiel_*``) are defined too; building a job
    reads no input. The empty files do not verify against the dataset registry's pins, so the fixture uses
    them as a user's unverified dataset (``OBSTACLE_PHASE_EXTERNAL=unverified``: one warning each)."""
    root = tmp_path_factory.mktemp("every_rule")
    for name in ("Snakefile", "workflow", "conf", "src"):
        (root / name).symlink_to(REPO / name)
    book = root / P.XU_ROOT / "Datasets" / "AB01" / "Left.xlsx"  # a name the registry pins
    book.parent.mkdir(parents=True)
    book.write_bytes(b"")
    kiel = root / P.KIEL_ROOT / "motion_systemvalidation" / "sub-pp003" / "motion"  # the kiel_* rules
    kiel.mkdir(parents=True)
    for suffix in ("motion.tsv", "channels.tsv", "motion.json"):
        (kiel / f"sub-pp003_task-obstacleHigh_tracksys-omc_{suffix}").write_bytes(b"")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(P.EXTERNAL_ENV, "unverified")
        yield root


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_standalone_job_is_the_snakefile_rule(script, every_rule_root):
    rule, _inp, out, params, logs, threads, wc = snakefile_job(script, ["experiment=quick"],
                                                              WILDCARDS.get(script.stem, {}), every_rule_root)
    assert rule == script.stem
    assert out, "every rule writes something"
    assert len(logs) == 1 and logs[0].startswith(f"{P.LOGS}/{rule}")
    assert wc == WILDCARDS.get(rule, {})
    assert threads >= 1
    for v in params.values():
        assert not callable(v)


def test_job_paths_come_from_paths_py():
    _, inp, out, params, logs, _, wc = snakefile_job(REPO / "workflow/scripts/noise_chunk.py",
                                                     ["experiment=quick"], {"chunk": "1"})
    assert out["chunk"] == P.NOISE_CHUNK.format(chunk=1)
    assert logs == [f"{P.LOGS}/noise_chunk_1.log"]
    assert dict(inp) == {"angles": P.ANGLES, "segments": P.SEGMENTS, "predictions": P.PREDICTIONS}
    assert wc == {"chunk": "1"}
    _, inp, _, params, _, _, _ = snakefile_job(REPO / "workflow/scripts/noise_sweep.py", ["noise.n_chunks=3"], {})
    assert list(inp["chunks"]) == P.numbered(P.NOISE_CHUNK, 3)
    _, _, _, params, _, _, _ = snakefile_job(REPO / "workflow/scripts/ga_search.py", [], {})
    assert params["checkpoint_dir"] == P.GA_CHECKPOINT_DIR
    _, inp, _, _, _, _, _ = snakefile_job(REPO / "workflow/scripts/table1.py", ["data=raw"], {})
    assert inp["subjects"] == P.subjects_for("raw")


def test_wildcards_are_required_and_checked():
    with pytest.raises(ConfigError, match=r"rule noise_chunk: wildcard\(s\) \['chunk'\] not given"):
        snakefile_job(REPO / "workflow/scripts/noise_chunk.py", [], {})
    with pytest.raises(ConfigError, match=r"unknown wildcard\(s\) \['seed'\]"):
        snakefile_job(REPO / "workflow/scripts/noise_chunk.py", [], {"chunk": "0", "seed": "1"})
    assert split_argv(["a.b=1", "wildcards.chunk=2"]) == (["a.b=1"], {"chunk": "2"})
    with pytest.raises(ConfigError, match="expected wildcards.NAME=VALUE"):
        split_argv(["wildcards.chunk"])


# ------------------------------------------------------------------ standalone runs that fail keep old outputs


@pytest.fixture(scope="module")
def copy(tmp_path_factory, copy_repo):
    """A copy of the repository with one synthetic trial per subject and its angles, written standalone."""
    root = copy_repo(tmp_path_factory.mktemp("repo"))
    env = dict(os.environ, PYTHONPATH=str(root / "src"))
    for args in (["synthesize.py", "synth.trials_per_subject=1"], ["angles.py"]):
        proc = _run(root, env, *args)
        assert proc.returncode == 0, proc.stderr[-2000:]
    return root, env


def _run(root, env, script, *args):
    return subprocess.run([sys.executable, f"workflow/scripts/{script}", *args], cwd=root, env=env,
                          capture_output=True, text=True, check=False, timeout=600)


def _snapshot(root: Path, *rel: str) -> dict[str, bytes]:
    return {r: (root / r).read_bytes() for r in rel}


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if ".tmp" in p.name)


def test_angles_with_a_missing_manifest_keeps_the_earlier_angles(copy):
    root, env = copy
    before = _snapshot(root, P.ANGLES, P.TRIALS)
    manifest = root / P.SYNTH_MANIFEST
    saved = manifest.read_bytes()
    manifest.unlink()
    try:
        proc = _run(root, env, "angles.py")
    finally:
        manifest.write_bytes(saved)
    assert proc.returncode == 1
    assert proc.stderr.strip().splitlines() == [
        (f"error: rule angles: input {P.SYNTH_MANIFEST}: missing (written by rule synthesize); build it first: "
         f"snakemake -c2 {P.SYNTH_MANIFEST}")]
    assert _snapshot(root, P.ANGLES, P.TRIALS) == before
    assert _leftovers((root / P.ANGLES).parent) == []


def test_a_missing_input_names_the_command_with_this_runs_overrides(copy):
    root, env = copy
    proc = _run(root, env, "noise_sweep.py", "experiment=quick")
    assert proc.returncode == 1
    (line,) = proc.stderr.strip().splitlines()
    assert line.startswith("error: rule noise_sweep: input results/noise/chunk_0.csv: missing (and 1 more) "
                           "(written by rule noise_chunk); build it first: snakemake -c2 results/noise/chunk_0.csv")
    assert line.endswith(""" --config 'overrides=["experiment=quick"]'""")


def test_help_and_cfg_job_print_and_run_nothing(copy):
    root, env = copy
    before = sorted(p.name for p in (root / P.LOGS).iterdir())
    # the package imported from elsewhere (the checkout's src/): the script still runs in its own workflow folder
    other = dict(env, PYTHONPATH=str(REPO / "src"))
    proc = _run(root, other, "angles.py", "--help")
    assert proc.returncode == 0 and proc.stderr == ""
    text = " ".join(proc.stdout.split())
    assert text.startswith("usage: python workflow/scripts/angles.py [--help] [--cfg job]")
    assert f"on its own, in {root}:" in text and "rule angles output: results/angles/angles.parquet" in text
    assert "log: results/logs/angles.log (standalone: <log>.standalone.log)" in text
    proc = _run(root, env, "angles.py", "--cfg", "job", "angles.gap_fill_max_frames=7", "experiment=quick")
    assert proc.returncode == 0, proc.stderr
    cfg = yaml.safe_load(proc.stdout)
    assert cfg["angles"]["gap_fill_max_frames"] == 7 and cfg["synth"]["trials_per_subject"] == 8
    assert set(cfg) >= {"seed", "data", "synth", "angles", "noise"}
    for bad, expected in ((["--cfg"], "--cfg: expected `--cfg job`"), (["--cfg", "hydra"], "--cfg: expected"),
                          (["--verbose"], "--verbose: unknown option"),
                          (["--cfg", "job", "angles.gap_fill_max_frames=-1"], "angles.gap_fill_max_frames")):
        proc = _run(root, env, "angles.py", *bad)
        assert proc.returncode == 1 and proc.stdout == "", bad
        (line,) = proc.stderr.strip().splitlines()
        assert line.startswith("error: ") and expected in line and "Lexer" not in line, line
    assert sorted(p.name for p in (root / P.LOGS).iterdir()) == before  # nothing ran, no log written


def test_index_raw_after_a_subjects_error_keeps_the_earlier_manifest(copy):
    root, env = copy
    raw = ["data.source=raw", f"data.raw_dir={P.SYNTH_DIR}"]
    proc = _run(root, env, "index_raw.py", *raw)
    assert proc.returncode == 0, proc.stderr[-2000:]
    before = _snapshot(root, P.RAW_INDEX_MANIFEST, P.RAW_INDEX_SUBJECTS)
    subjects = root / P.SYNTH_SUBJECTS
    saved = subjects.read_bytes()
    subjects.write_text("id,gender\nA,Male\n", encoding="utf-8")  # columns missing
    try:
        proc = _run(root, env, "index_raw.py", *raw)
    finally:
        subjects.write_bytes(saved)
    assert proc.returncode == 1
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and "subjects.csv" in last
    assert _snapshot(root, P.RAW_INDEX_MANIFEST, P.RAW_INDEX_SUBJECTS) == before
    assert _leftovers((root / P.RAW_INDEX_MANIFEST).parent) == []


def test_a_run_that_succeeds_replaces_its_outputs(copy):
    root, env = copy
    out = root / P.TRIALS
    old = out.stat().st_mtime_ns
    proc = _run(root, env, "angles.py", "angles.gap_fill_max_frames=10")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert out.stat().st_mtime_ns > old
    assert _leftovers(out.parent) == []
    log = f"{P.LOGS}/angles.standalone.log"
    assert (root / log).exists()
    lines = proc.stderr.strip().splitlines()
    assert lines[0] == f"rule angles: log {log}"
    assert re.fullmatch(rf"rule angles: done in [0-9.]+ s \(log: {re.escape(log)}\)", lines[-1])


def test_table_writing_and_simulation_modules_do_not_import_matplotlib():
    """Issue 9 item 4: the simulation rules write tables through ``obstacle_phase.tables``; importing what they
    use must not set up a plotting backend."""
    code = ("import sys\n"
            "import obstacle_phase.tables, obstacle_phase.sim.experiments, obstacle_phase.sim.headline\n"
            "import obstacle_phase.figures.headline, obstacle_phase.figures.table1, obstacle_phase.workflow_io\n"
            "import obstacle_phase.model.stages, obstacle_phase.phase\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'matplotlib'))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                          env=dict(os.environ, PYTHONPATH=str(REPO / "src")))
    assert proc.stdout.strip() == "[]"
    sim_scripts = ("rate_sim", "noise_chunk", "noise_sweep", "noise_inset", "evaluate", "headline")
    for name in sim_scripts:
        assert "figures.common" not in (REPO / "workflow" / "scripts" / f"{name}.py").read_text(), name
