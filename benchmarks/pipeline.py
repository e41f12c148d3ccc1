"""Pipeline benchmark: wall time and peak memory of the workflow, and the scheduler keeping to its cores.

In a temporary copy of the repository (Snakefile, workflow/, conf/, src/; nothing in the working tree's
results/ is touched) it runs, and prints one line each:

1. ``snakemake -c2 all --verbose`` from nothing (goal: within 20 minutes, peak memory under 4 GB on a
   2-core machine with the default config), and the most free cores the scheduler reported before a job
   selection (its ``--verbose`` resources lines: at most 2, else the Snakemake release oversubscribes);
2. the noise sweep alone (``noise_chunk`` jobs and what reads them, ``--forcerun noise_chunk``) with ``-c1``
   and then with ``-c2``, and the speedup of ``-c2`` over ``-c1`` (goal: at least 1.6x).

Peak memory is the largest sum of resident set sizes over snakemake's whole process tree (every job's
Python), sampled every 0.2 s with psutil. The machine's load average (``os.getloadavg``) is printed before
and after: a figure measured beside other work says so.

    python benchmarks/pipeline.py                       # default config (the paper's sizes)
    python benchmarks/pipeline.py --overrides experiment=quick
    python benchmarks/pipeline.py --overrides experiment=quick --sweep-overrides noise.sigma_deg_step=0.025 \
        noise.seeds_per_level=5 noise.n_chunks=8      # the paper's sweep size on the quick data and model
    python benchmarks/pipeline.py --external data/external --keep   # with the public datasets; keeps the copy
                                                                    # (its results/tables/headline.md)
"""

from __future__ import annotations

import argparse
import ast
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil

REPO = Path(__file__).resolve().parents[1]


def copy_repo(dest: Path, external: Path | None = None) -> Path:
    shutil.copy(REPO / "Snakefile", dest / "Snakefile")
    for d in ("workflow", "conf", "src"):
        shutil.copytree(REPO / d, dest / d, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info",
                                                                             ".snakemake"))
    if external is not None:
        shutil.copytree(external, dest / "data" / "external")
    return dest


def most_free_cores(log_text: str) -> int | None:
    """The largest ``_cores`` the scheduler reported free before a job selection (``--verbose`` log)."""
    found = [int(ast.literal_eval(m)["_cores"])
             for m in re.findall(r"Resources before job selection: (\{[^}]*\})", log_text)]
    return max(found) if found else None


def load() -> str:
    return "load average " + " / ".join(f"{x:.2f}" for x in os.getloadavg()) + " (1 / 5 / 15 min)"


def tree_rss_bytes(proc: psutil.Process) -> int:
    total = 0
    try:
        procs = [proc, *proc.children(recursive=True)]
    except psutil.NoSuchProcess:
        return 0
    for p in procs:
        try:
            total += p.memory_info().rss
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return total


def timed_run(cmd: list[str], cwd: Path, env: dict) -> tuple[float, int, int]:
    """Run ``cmd``; return (wall s, peak tree RSS bytes, exit status)."""
    t0 = time.perf_counter()
    with open(cwd / "benchmark_snakemake.log", "a", encoding="utf-8") as log:
        log.write(f"\n$ {' '.join(cmd)}\n")
        log.flush()
        popen = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=log, stderr=subprocess.STDOUT)
        ps = psutil.Process(popen.pid)
        peak = 0
        while popen.poll() is None:
            peak = max(peak, tree_rss_bytes(ps))
            time.sleep(0.2)
    return time.perf_counter() - t0, peak, popen.returncode


def snakemake_cmd(root: Path, cores: int, targets: list[str], overrides: list[str], extra=()) -> list[str]:
    cmd = [sys.executable, "-m", "snakemake", f"-c{cores}", *targets, "--directory", str(root), "-s",
           str(root / "Snakefile"), *extra]
    if overrides:
        cmd += ["--config", "overrides=[" + ",".join(f'"{o}"' for o in overrides) + "]"]
    return cmd


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--overrides", nargs="*", default=[], help="Hydra overrides, e.g. experiment=quick")
    ap.add_argument("--sweep-overrides", nargs="*", default=[],
                    help="extra overrides for the timed noise sweep only, e.g. noise.sigma_deg_step=0.025 "
                         "noise.seeds_per_level=5 noise.n_chunks=8 (the default sweep on quick data)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copy and print its path")
    ap.add_argument("--external", type=Path, default=None,
                    help="a data/external folder to copy in (the public datasets: the real-data outputs are built)")
    args = ap.parse_args(argv)

    tmp = Path(tempfile.mkdtemp(prefix="obstacle_phase_bench_"))
    root = copy_repo(tmp, args.external)
    env = dict(os.environ, PYTHONPATH=str(root / "src"))
    label = " ".join(args.overrides) or "default config"
    datasets = "with the datasets of " + str(args.external) if args.external else "no real datasets"
    print(f"pipeline benchmark ({label}, {datasets}) in {root}; {os.cpu_count()} cores; {load()}", flush=True)
    try:
        wall, peak, rc = timed_run(snakemake_cmd(root, 2, ["all"], args.overrides, extra=["--verbose"]), root, env)
        print(f"snakemake -c2 all (from nothing): {wall:.1f} s wall, peak {peak / 2**20:.0f} MiB"
              f"{'' if rc == 0 else f'  FAILED (exit {rc}), see {root}/benchmark_snakemake.log'}", flush=True)
        free = most_free_cores((root / "benchmark_snakemake.log").read_text(encoding="utf-8", errors="replace"))
        print(f"scheduler: at most {free} free cores before a job selection (of 2: "
              f"{'kept to its cores' if free is not None and free <= 2 else 'OVERSUBSCRIBED'}); {load()}",
              flush=True)
        if rc != 0:
            return rc
        times = {}
        for cores in (1, 2):
            cmd = snakemake_cmd(root, cores, ["results/tables/noise_sweep.csv"], [*args.overrides, *args.sweep_overrides],
                                extra=["--forcerun", "noise_chunk"])
            wall, peak, rc = timed_run(cmd, root, env)
            times[cores] = wall
            print(f"noise sweep (--forcerun noise_chunk) -c{cores}: {wall:.1f} s wall, peak {peak / 2**20:.0f} MiB"
                  f"{'' if rc == 0 else f'  FAILED (exit {rc})'}", flush=True)
            if rc != 0:
                return rc
        sweep = " ".join(args.sweep_overrides) or "same config"
        print(f"noise sweep ({sweep}) speedup -c2 over -c1: {times[1] / times[2]:.2f}x; {load()}", flush=True)
    finally:
        if args.keep:
            print(f"kept {root}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
