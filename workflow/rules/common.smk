# Compose the Hydra config once. Each job's params carry only its own stage's resolved section, so a
# change to one stage's parameters reruns that stage and what depends on it, nothing upstream.
import sys
from pathlib import Path

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from obstacle_phase import paths as P  # noqa: E402
from obstacle_phase.config import compose_for_snakemake, section_dict  # noqa: E402
from obstacle_phase.io.raw_index import find_recordings  # noqa: E402

# --config overrides=[...] (or any other key K=V, taken as the override K=V); a bad value exits with one line
CFG = compose_for_snakemake(config)


def verify_external():
    """Every dataset in data/external/ verified against the registry's sha256 pins before anything is planned:
    one line ``error: <file>: ...`` for a dataset that does not verify; one warning line per dataset with
    files the registry does not pin (left out) and per folder that is no registered dataset. The rules read
    only pinned, verified files (``P.external_files``)."""
    import os

    from obstacle_phase.datasets.registry import check_external
    from obstacle_phase.errors import DataError

    if os.environ.get(P.EXTERNAL_ENV, "").lower() == "off":
        return
    try:
        check_external(P.EXTERNAL)
    except DataError as exc:
        raise SystemExit(f"error: {' '.join(str(exc).split())}") from None


verify_external()
SEED = int(CFG.seed)
ENV = "../envs/obstacle-phase.yaml"

# each rules file appends the outputs `rule all` builds
ALL_TARGETS = []


def stage(*names, **fields):
    """A job's params: the resolved config sections ``names`` whole, and of each ``section=[field, ...]`` only
    those fields. A rule carries exactly what its script reads, so a change to anything else never reruns it
    (Snakemake's params trigger); the script's ``run.cfg`` fills the rest with the schema's defaults.
    """
    out = {n: section_dict(CFG, n) for n in names}
    for n, keep in fields.items():
        d = section_dict(CFG, n)
        out[n] = {k: d[k] for k in keep}
    return out


def all_but(section, *drop):
    """The fields of ``section`` other than ``drop`` (for ``stage(section=all_but(section, ...))``)."""
    return [k for k in section_dict(CFG, section) if k not in drop]


def log_path(name):
    return f"{P.LOGS}/{name}.log"


def bench_path(name):
    return f"{P.BENCHMARKS}/{name}.tsv"


def need_external(targets, *names):
    """Input of a target built from external datasets: ``targets``, or an error naming the fetch command of
    each dataset ``names`` when none of them is present in data/external/ (decided at parse time).
    """
    from snakemake.exceptions import WorkflowError

    if targets:
        return targets
    fetch = "; ".join(f"obstacle-phase datasets fetch {n} --from DIR" for n in names)
    raise WorkflowError(
        f"no dataset present in {P.EXTERNAL}/ for this target; fetch it first: {fetch}"
    )
