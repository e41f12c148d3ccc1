"""The installed Snakemake keeps to ``--cores`` on a DAG of the workflow's shape.

Snakemake 9.10-9.15 had a scheduler bug (snakemake/snakemake#3913, #3815): a lone ready job was not deducted
from the free cores but was credited back when it ended, so after two single jobs ``-c2`` ran four jobs at
once, and on the workflow's own DAG up to seven. This test runs a toy workflow of the same shape (two lone jobs
one after the other, then a fan-out of one-core jobs, a fan-out of two-core jobs and a join) under ``--cores 2``;
every job writes its start and end times, and at no instant may the running jobs' threads add up to more than
the cores given; and the free cores the scheduler reports (``--verbose``: "Resources before job selection")
never exceed them (under 9.15 they grew 2 -> 3 -> 4).
"""

import ast
import re
import subprocess
import sys

CORES = 2
JOB_S = 0.6

SNAKEFILE = f"""
rule all:
    input: "join.txt"

rule lone_a:
    output: "t/lone_a.t"
    shell: "python {{workflow.basedir}}/job.py {{output}} 1 {JOB_S}"

rule lone_b:
    input: "t/lone_a.t"
    output: "t/lone_b.t"
    shell: "python {{workflow.basedir}}/job.py {{output}} 1 {JOB_S}"

rule chunk:
    input: "t/lone_b.t"
    output: "t/chunk_{{i}}.t"
    threads: 1
    shell: "python {{workflow.basedir}}/job.py {{output}} {{threads}} {JOB_S}"

rule train:
    input: "t/lone_b.t"
    output: "t/train_{{i}}.t"
    threads: 2
    shell: "python {{workflow.basedir}}/job.py {{output}} {{threads}} {JOB_S}"

rule join:
    input: expand("t/chunk_{{i}}.t", i=range(6)), expand("t/train_{{i}}.t", i=range(2))
    output: "join.txt"
    shell: "cat {{input}} > {{output}}"
"""

JOB = """import sys, time
out, threads, seconds = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
start = time.time()
time.sleep(seconds)
with open(out, "w") as f:
    f.write(f"{threads} {start!r} {time.time()!r}\\n")
"""


def _max_threads_running(intervals: list[tuple[int, float, float]]) -> int:
    """Largest sum of threads of the jobs running at one instant (an end before a start at the same time)."""
    events = sorted([(s, 1, n) for n, s, _ in intervals] + [(e, 0, -n) for n, _, e in intervals])
    running = peak = 0
    for _, _, n in events:
        running += n
        peak = max(peak, running)
    return peak


def free_cores(log: str) -> list[int]:
    """The scheduler's free ``_cores`` before each job selection, from a ``snakemake --verbose`` log."""
    return [int(ast.literal_eval(m)["_cores"]) for m in re.findall(r"Resources before job selection: (\{[^}]*\})",
                                                                     log)]


def test_overlap_count_sees_concurrent_jobs():
    """The overlap count itself: two one-core jobs side by side and a two-core job after them make 2, one job
    starting as another ends does not overlap it."""
    assert _max_threads_running([(1, 0.0, 1.0), (1, 0.5, 1.5), (2, 1.5, 2.5)]) == 2
    assert _max_threads_running([(1, 0.0, 1.0), (1, 0.2, 1.2), (1, 0.4, 1.4)]) == 3
    assert _max_threads_running([(2, 0.0, 1.0), (1, 0.5, 0.6)]) == 3


def test_snakemake_runs_no_more_jobs_than_cores(tmp_path):
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    (tmp_path / "job.py").write_text(JOB)
    r = subprocess.run([sys.executable, "-m", "snakemake", "--cores", str(CORES), "--directory", str(tmp_path),
                        "-s", str(tmp_path / "Snakefile"), "--verbose", "all"],
                       check=False, capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr[-2000:]
    intervals = []
    for f in sorted((tmp_path / "t").glob("*.t")):
        n, s, e = f.read_text().split()
        intervals.append((int(n), float(s), float(e)))
    assert len(intervals) == 10
    peak = _max_threads_running(intervals)
    assert peak <= CORES, f"jobs using {peak} cores ran at once under --cores {CORES}: {sorted(intervals)}"
    # the fan-out did run in parallel (a serial scheduler would pass the bound and test nothing of the sharing)
    assert peak == CORES
    cores = free_cores(r.stdout + r.stderr)
    assert cores and max(cores) <= CORES, f"free cores before job selection: {cores}"
