"""Mutation testing (cosmic-ray) of the modules whose checks everything else leans on: a benchmark of the tests,
not a CI gate.

    pip install cosmic-ray
    python benchmarks/mutation.py                       # every target, a seeded sample of 40 mutants each
    python benchmarks/mutation.py --targets config_base --max-mutants 0   # every mutant of one target

Each target is a module (or some of its functions) and the subset of the test suite that is meant to catch
its faults, run with ``-x`` (a mutant is killed at its first failing test). The mutants come from cosmic-ray's
operators less those that only make equivalent or unbounded work here: decorators (removing numba's
``@njit`` changes speed, not results), the variable inserter/replacer (thousands of mutants) and the binary
operators beyond + <-> -, * <-> / and ** (an ``a + b`` made ``a << b`` on floats only raises). A seeded sample
of ``--max-mutants`` per target keeps a run to about an hour on a loaded two-core machine; ``0`` runs all.

Everything runs in a copy of the repository in a temporary folder (cosmic-ray edits the module on disk), with
a numba cache of its own. Prints, per target, the mutants killed / survived / timed out and the kill rate,
and writes the surviving mutants (file, line, operator, diff) to ``--out`` (default
``results/mutation/survivors.md``).
"""

from __future__ import annotations

import argparse
import ast
import json
import random
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Target:
    module: str  # path below the repository root
    tests: tuple[str, ...]  # pytest arguments: the tests meant to kill its mutants
    functions: tuple[str, ...] = ()  # only mutants inside these functions (none: the whole module)


TARGETS = {
    "config_base": Target("src/obstacle_phase/config_base.py",
                          ("tests/test_config_base.py", "tests/test_config_walk.py", "tests/test_config.py")),
    "controller": Target("src/obstacle_phase/control/controller.py", ("tests/control/test_controller.py",)),
    "dtw": Target("src/obstacle_phase/phase/dtw.py",
                  ("tests/phase/test_dtw.py", "tests/phase/test_dtw_simd.py")),
    "readers": Target("src/obstacle_phase/io/mcap_format.py",
                      ("tests/io/test_bad_recordings.py", "tests/io/test_mcap_format.py",
                       "tests/io/test_recording_writer_checks.py"),
                      ("_check_recording", "_check_meta_value")),
    "importer": Target("src/obstacle_phase/io/importer.py",
                       ("tests/io/test_bad_importers.py", "tests/io/test_import_cli.py"),
                       ("_check_info", "_check_leg_length", "_check_durations")),
}

#: operators left out (see the module docstring): regular expressions on cosmic-ray's operator names
EXCLUDED_OPERATORS = (
    r"core/RemoveDecorator",
    r"core/VariableInserter",
    r"core/VariableReplacer",
    r"core/ReplaceBinaryOperator_(?!(Add_Sub|Sub_Add|Mul_Div|Div_Mul|Pow_Mul)$).*",
)


def copy_repo(dest: Path) -> Path:
    ignore = shutil.ignore_patterns(".git", "results", ".snakemake", "__pycache__", "*.egg-info", "external",
                                    ".pytest_cache", "mutants")
    shutil.copytree(REPO, dest, ignore=ignore)
    return dest


def line_ranges(path: Path, functions: tuple[str, ...]) -> list[tuple[int, int]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [(n.lineno, n.end_lineno or n.lineno) for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.name in functions]


def run_target(name: str, target: Target, root: Path, args) -> dict:
    import re

    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    work = root / ".mutation" / name
    work.mkdir(parents=True, exist_ok=True)
    cfg, db = work / "config.toml", work / "session.sqlite"
    test_cmd = " ".join([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                         *target.tests])
    cfg.write_text("\n".join([
        "[cosmic-ray]",
        f'module-path = "{target.module}"',
        f"timeout = {float(args.timeout_s)}",
        "excluded-modules = []",
        f"test-command = {json.dumps(test_cmd)}",
        "[cosmic-ray.distributor]",
        'name = "local"',
    ]) + "\n", encoding="utf-8")
    env = {**__import__("os").environ, "PYTHONPATH": str(root / "src"),
           "NUMBA_CACHE_DIR": str(root / ".mutation" / "numba"), "OBSTACLE_PHASE_CACHE": str(work / "cache")}
    subprocess.run(["cosmic-ray", "init", str(cfg), str(db)], cwd=root, env=env, check=True)
    ranges = line_ranges(root / target.module, target.functions) if target.functions else None
    excluded = re.compile("|".join(f"(?:{e})" for e in EXCLUDED_OPERATORS))
    with use_db(str(db), WorkDB.Mode.open) as wdb:
        items = list(wdb.pending_work_items)
        keep = []
        for item in items:
            m = item.mutations[0]
            inside = ranges is None or any(a <= m.start_pos[0] <= b for a, b in ranges)
            if inside and not excluded.match(m.operator_name):
                keep.append(item)
        rng = random.Random(args.seed)
        sample = rng.sample(keep, args.max_mutants) if args.max_mutants and len(keep) > args.max_mutants else keep
        chosen = {i.job_id for i in sample}
        for item in items:
            if item.job_id not in chosen:
                wdb.set_result(item.job_id, WorkResult(output="not sampled", worker_outcome=WorkerOutcome.SKIPPED))
    print(f"{name}: {len(items)} mutants, {len(keep)} after the operator/function filter, {len(chosen)} run",
          flush=True)
    t0 = time.perf_counter()
    subprocess.run(["cosmic-ray", "exec", str(cfg), str(db)], cwd=root, env=env, check=True)
    wall_s = time.perf_counter() - t0
    counts = {"killed": 0, "survived": 0, "timeout": 0, "incompetent": 0}
    survivors = []
    with use_db(str(db), WorkDB.Mode.open) as wdb:
        for item, result in wdb.completed_work_items:
            if item.job_id not in chosen or result is None:
                continue
            if result.worker_outcome != WorkerOutcome.NORMAL:
                counts["incompetent"] += 1  # the mutant could not be applied or the run broke
            elif result.test_outcome.name == "KILLED":
                counts["killed"] += 1
            elif result.test_outcome.name == "SURVIVED":
                counts["survived"] += 1
                m = item.mutations[0]
                survivors.append({"target": name, "module": target.module, "line": m.start_pos[0],
                                  "operator": m.operator_name, "occurrence": m.occurrence,
                                  "diff": result.diff or ""})
            else:
                counts["incompetent"] += 1
    # cosmic-ray counts a mutant stopped at the timeout as killed (the tests noticed: they hung)
    run = counts["killed"] + counts["survived"]
    rate = counts["killed"] / run if run else float("nan")
    print(f"{name}: killed {counts['killed']}, survived {counts['survived']}, not counted {counts['incompetent']}; "
          f"kill rate {100 * rate:.1f} % ({wall_s:.0f} s)", flush=True)
    return {"target": name, **counts, "kill_rate": rate, "wall_s": wall_s, "survivors": survivors}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", default=",".join(TARGETS), help=f"comma-separated, of {', '.join(TARGETS)}")
    ap.add_argument("--max-mutants", type=int, default=40, help="seeded sample per target (0: all)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout-s", type=float, default=300.0, help="per mutant (cosmic-ray counts it as killed)")
    ap.add_argument("--out", type=Path, default=REPO / "results" / "mutation" / "survivors.md")
    args = ap.parse_args(argv)
    if shutil.which("cosmic-ray") is None:
        print("mutation: cosmic-ray: not found (expected: pip install cosmic-ray)", file=sys.stderr)
        return 2
    names = [n.strip() for n in args.targets.split(",") if n.strip()]
    unknown = [n for n in names if n not in TARGETS]
    if unknown:
        print(f"mutation: --targets: unknown {unknown} (expected some of {', '.join(TARGETS)})", file=sys.stderr)
        return 2
    results = []
    with tempfile.TemporaryDirectory(prefix="obstacle-phase-mutation-") as tmp:
        root = copy_repo(Path(tmp) / "repo")
        for n in names:
            results.append(run_target(n, TARGETS[n], root, args))
    killed = sum(r["killed"] for r in results)
    run = killed + sum(r["survived"] for r in results)
    print(f"all: killed {killed} of {run} ({100 * killed / max(run, 1):.1f} %)")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    lines = ["# Surviving mutants", "", "| target | killed | survived | kill rate |", "| --- | --- | --- | --- |"]
    lines += [f"| {r['target']} | {r['killed']} | {r['survived']} | {100 * r['kill_rate']:.1f} % |" for r in results]
    for r in results:
        for s in r["survivors"]:
            lines += ["", f"## {s['module']}:{s['line']} {s['operator']} #{s['occurrence']}", "", "```diff",
                      s["diff"].strip(), "```"]
    args.out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
