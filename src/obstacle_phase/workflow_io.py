"""The thin layer every ``workflow/scripts/*.py`` runs through, under Snakemake or on its own.

A script declares nothing its rule already says: it ends in ``stage_main(main, snakemake=globals().get(
"snakemake"))``. Under Snakemake (``script:`` rules) the injected ``snakemake`` object gives inputs, outputs,
params, log and threads. Run standalone (``python workflow/scripts/angles.py angles.gap_fill_max_frames=10``),
the run is built from the Snakefile's own job, the way pypsa-eur's ``mock_snakemake`` does it: the workflow is
loaded with the command line's Hydra overrides as ``config={"overrides": [...]}``, the rule whose ``script:``
is this file is taken by name, and its wildcards are filled from ``wildcards.NAME=VALUE`` arguments. So a
rule and its standalone run cannot disagree on paths, params or which config sections they carry.

Standalone, the workflow folder is the one the script lies in (``<root>/workflow/scripts/x.py``), so a copy of
the workflow runs in the copy; ``--help`` says how to run the script and which rule it is, ``--cfg job``
prints the resolved config for the overrides given (Hydra's flag) and runs nothing, and an input that is not
there yet is one line naming the ``snakemake`` command that builds it.

Either way :func:`stage_main`:
- sets up logging to the rule's log file (standalone: ``<log>.standalone.log``, named on stderr at the start
  and the end) and stderr, and gives a progress bar that writes there;
- hands ``main`` temporary output paths beside the real ones and renames them into place only when ``main``
  returned, so a failed run leaves every earlier output as it was and removes only what it wrote itself;
- turns the expected errors (bad recordings, bad config, bad data: any :class:`UserFacingError`) into one
  line ``error: <message>`` and exit status 1.
"""

from __future__ import annotations

import functools
import logging
import os
import sys
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from obstacle_phase.config_base import from_dict
from obstacle_phase.errors import ConfigError, DataError, UserFacingError
from obstacle_phase.paths import REPO_ROOT

log = logging.getLogger("obstacle_phase")


class _Names(dict):
    """dict with attribute access, like Snakemake's ``Namedlist``."""

    def __getattr__(self, key: str) -> Any:
        try:
            return self[key]
        except KeyError as exc:
            raise AttributeError(key) from exc


@dataclass
class StageRun:
    stage: str
    input: _Names
    output: _Names
    params: dict
    log: Path | None
    threads: int = 1
    wildcards: _Names = field(default_factory=_Names)
    _log_stream: Any = None

    @property
    def seed(self) -> int:
        return int(self.params.get("seed", 0))

    def cfg(self, section: str, cls: type):
        """Stage section ``section`` rebuilt as dataclass ``cls`` (range checks run again here).

        A rule's params carry only the fields its script reads (``stage(section=[...])`` in
        ``workflow/rules/common.smk``); the fields not carried take the schema's defaults, not this run's values.
        """
        return from_dict(cls, self.params[section])

    def progress(self, iterable: Iterable | None = None, *, total: int | None = None, desc: str = ""):
        """A tqdm progress bar written to the rule's log (and stderr when run standalone)."""
        from tqdm.auto import tqdm

        stream = self._log_stream or sys.stderr
        return tqdm(iterable, total=total, desc=desc, file=stream, mininterval=2.0, ascii=True,
                    dynamic_ncols=False, ncols=100)


def _setup_logging(log_path: Path | None):
    root = logging.getLogger()
    for h in list(root.handlers):
        root.removeHandler(h)
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s")
    stream = None
    if log_path is not None:
        log_path.parent.mkdir(parents=True, exist_ok=True)
        stream = open(log_path, "w", buffering=1, encoding="utf-8")  # noqa: SIM115 - lives for the run
        fh = logging.StreamHandler(stream)
        fh.setFormatter(fmt)
        root.addHandler(fh)
    sh = logging.StreamHandler(sys.stderr)
    sh.setFormatter(fmt)
    sh.setLevel(logging.WARNING if log_path is not None else logging.INFO)
    root.addHandler(sh)
    root.setLevel(logging.INFO)
    return stream


def _names(nl) -> _Names:
    out = _Names()
    for k, v in nl.items():
        out[k] = list(v) if isinstance(v, (list, tuple)) else v
    return out


def _from_snakemake(smk) -> StageRun:
    params = {k: v for k, v in smk.params.items()}
    log_path = Path(smk.log[0]) if len(smk.log) else None
    return StageRun(smk.rule, _names(smk.input), _names(smk.output), params, log_path, int(smk.threads),
                    _names(smk.wildcards))


def split_argv(argv: list[str]) -> tuple[list[str], dict[str, str]]:
    """Command-line arguments -> (Hydra overrides, wildcards from ``wildcards.NAME=VALUE``)."""
    overrides, wildcards = [], {}
    for a in argv:
        if a.startswith("wildcards."):
            k, sep, v = a[len("wildcards."):].partition("=")
            if not sep or not k:
                raise ConfigError(f"argument {a!r}: expected wildcards.NAME=VALUE")
            wildcards[k] = v
        else:
            overrides.append(a)
    return overrides, wildcards


@functools.lru_cache(maxsize=4)
def _workflow(overrides: tuple[str, ...], root: Path):
    import snakemake.api  # noqa: F401 - imports snakemake.workflow in the order it needs
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, DAGSettings, OutputSettings, ResourceSettings

    with SnakemakeApi(OutputSettings()) as api:
        wf_api = api.workflow(ResourceSettings(), ConfigSettings(config={"overrides": list(overrides)}),
                              snakefile=root / "Snakefile", workdir=root)
        try:
            wf = wf_api._workflow  # the loaded workflow (private in Snakemake's API, as mock_snakemake uses it)
        except SystemExit as exc:  # the Snakefile's one-line config error (config.compose_for_snakemake)
            text = str(exc.code)
            raise ConfigError(text.removeprefix("error: ")) from None
        wf.dag_settings = DAGSettings(rerun_triggers=[])
    return wf


def _script_rules(wf, name: str) -> list:
    """The rules whose ``script:`` is ``name``; of several (angles.py: angles, kiel_angles), the one named
    after it."""
    rules = [r for r in wf.rules if r.script is not None and Path(str(r.script)).name == name]
    if len(rules) > 1:
        rules = [r for r in rules if r.name == Path(name).stem]
    return rules


def snakefile_job(script: str | Path, overrides: list[str], wildcards: dict[str, str],
                  root: Path = REPO_ROOT):
    """The Snakefile's own job for ``script``: ``(rule name, input, output, params, log, threads, wildcards)``.

    Loads ``root/Snakefile`` with ``config={"overrides": overrides}`` (as ``snakemake --config`` would), takes
    the rule whose ``script:`` is ``script`` and builds its job for ``wildcards`` (pypsa-eur's
    ``mock_snakemake``, on Snakemake's 9.x API). A wildcard the rule needs and the command line does not give
    raises :class:`ConfigError` naming it; so does a bad override (raised while the Snakefile composes it).
    """
    name = Path(script).name
    wf = _workflow(tuple(overrides), Path(root).resolve())
    from snakemake.dag import DAG  # after snakemake.api (import order)
    from snakemake.jobs import Job

    rules = _script_rules(wf, name)
    if len(rules) != 1:
        raise ConfigError(f"{name}: expected exactly one rule with script {name!r} in {root}/Snakefile with "
                          f"this config, found {[r.name for r in rules]} (a rule defined only when its data "
                          "are present needs them first)")
    rule = rules[0]
    missing = [w for w in rule.wildcard_names if w not in wildcards]
    if missing:
        raise ConfigError(f"rule {rule.name}: wildcard(s) {missing} not given; expected "
                          + " ".join(f"wildcards.{w}=VALUE" for w in missing))
    unknown = sorted(set(wildcards) - set(rule.wildcard_names))
    if unknown:
        raise ConfigError(f"rule {rule.name}: unknown wildcard(s) {unknown}; it has {sorted(rule.wildcard_names)}")
    job = Job(rule, DAG(wf, rules=[rule]), dict(wildcards))
    return (rule.name, _names(job.input), _names(job.output), {k: v for k, v in job.params.items()},
            [str(x) for x in job.log], int(job.threads), _names(job.wildcards))


def script_root(script: str | Path) -> Path:
    """The workflow folder of a standalone script: ``<root>`` of ``<root>/workflow/scripts/<name>.py`` when it
    holds a Snakefile (a checkout or a copy of the workflow), else the installed package's checkout."""
    root = Path(script).resolve().parents[2]
    return root if (root / "Snakefile").is_file() else REPO_ROOT


def standalone_help(script: str | Path, root: Path) -> str:
    """``--help`` of a standalone script: how to run it, and its rule's job when the workflow loads."""
    name = Path(script).name
    lines = [f"usage: python workflow/scripts/{name} [--help] [--cfg job] [KEY=VALUE ...] [wildcards.NAME=VALUE ...]",
             "",
             f"Runs the Snakefile's job for {name} on its own, in {root}: the same inputs, outputs and params as",
             "`snakemake` would give it. Arguments:",
             "  KEY=VALUE              a Hydra override of the config (noise.sigma_deg_step=0.5, experiment=quick)",
             "  wildcards.NAME=VALUE   a wildcard of the rule's output (wildcards.chunk=0)",
             "  --cfg job              print the resolved config for these overrides and run nothing",
             "  --help, -h             this text"]
    try:
        rules = _script_rules(_workflow((), root), name)
    except UserFacingError:
        rules = []
    if len(rules) != 1:
        return "\n".join(lines)
    (rule,) = rules
    lines += ["", f"rule {rule.name}" + (f" (wildcards: {', '.join(sorted(rule.wildcard_names))})"
                                           if rule.wildcard_names else ""),
              "  output: " + ", ".join(str(o) for o in rule.output),
              "  log:    " + (", ".join(str(x) for x in rule.log) + " (standalone: <log>.standalone.log)"
                            if rule.log else "none")]
    return "\n".join(lines)


def resolved_config_yaml(overrides: list[str]) -> str:
    """The composed config for ``overrides`` as YAML (``--cfg job``)."""
    from omegaconf import OmegaConf

    from obstacle_phase.config import compose_config

    return OmegaConf.to_yaml(compose_config(list(overrides)), resolve=True)


def _producer(path: str, root: Path, overrides: list[str]) -> str | None:
    """The rule of the workflow (with ``overrides``) that writes ``path``, if one does."""
    try:
        wf = _workflow(tuple(overrides), root)
    except UserFacingError:
        return None
    for r in wf.rules:
        if r.name != "all" and r.is_producer(path):
            return r.name
    return None


def missing_inputs_message(rule: str, inp: dict, root: Path, overrides: list[str]) -> str | None:
    """One line for a standalone job whose inputs are not all there yet: the first missing one, the rule that
    writes it and the ``snakemake`` command that builds it (with this run's overrides)."""
    missing = [str(p) for v in inp.values() for p in _paths(v) if not (root / p).exists()]
    if not missing:
        return None
    first = missing[0]
    producer = _producer(first, root, overrides)
    config = (" --config 'overrides=[" + ",".join(f'"{o}"' for o in overrides) + "]'") if overrides else ""
    more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
    by = f" (written by rule {producer})" if producer else ""
    return (f"rule {rule}: input {first}: missing{more}{by}; build it first: snakemake -c2 {first}{config}")


def _standalone(script: str | Path, argv: list[str], root: Path | None = None) -> StageRun:
    root = script_root(script) if root is None else root
    overrides, wildcards = split_argv(argv)
    rule, inp, out, params, logs, threads, wc = snakefile_job(script, overrides, wildcards, root=root)
    message = missing_inputs_message(rule, inp, root, overrides)
    if message:
        raise DataError(message)
    threads = int(os.environ.get("OBSTACLE_PHASE_THREADS", min(threads, os.cpu_count() or 1)))
    log_path = None
    if logs:
        lp = Path(logs[0])
        log_path = lp.with_name(f"{lp.stem}.standalone{lp.suffix}")
    return StageRun(rule, inp, out, params, log_path, threads, wc)


def _paths(v) -> list[Path]:
    return [Path(p) for p in (v if isinstance(v, (list, tuple)) else [v])]


def _temporary(path: Path) -> Path:
    """Where this run writes ``path`` until it succeeds: beside it, same suffix (writers may key on it)."""
    return path.with_name(f"{path.stem}.tmp{os.getpid()}{path.suffix}")


def _stage_outputs(run: StageRun) -> list[tuple[Path, Path]]:
    """Point ``run.output`` at temporary paths; returns the (temporary, final) pairs."""
    pairs = []
    for k, v in list(run.output.items()):
        tmp = []
        for final in _paths(v):
            final.parent.mkdir(parents=True, exist_ok=True)
            t = _temporary(final)
            pairs.append((t, final))
            tmp.append(str(t))
        run.output[k] = tmp if isinstance(v, (list, tuple)) else tmp[0]
    return pairs


def _remove(paths: Iterable[Path]) -> None:
    import shutil

    for p in paths:
        try:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            elif p.exists() or p.is_symlink():
                p.unlink()
        except OSError:  # pragma: no cover - best effort, the error itself is what matters
            pass


def _commit(pairs: list[tuple[Path, Path]]) -> None:
    missing = [str(final) for t, final in pairs if not t.exists()]
    if missing:
        raise RuntimeError(f"the stage returned without writing {missing}")
    for t, final in pairs:
        os.replace(t, final)


def stage_main(
    main: Callable[[StageRun], None],
    stage: str | None = None,
    *,
    snakemake=None,
    argv: list[str] | None = None,
    **declared: Any,
) -> None:
    """Run ``main(run)`` as its rule's job; see the module docstring for what it takes care of.

    ``stage`` and ``declared`` (the old ``sections=``, ``inputs=``, ``outputs=``, ``wildcards=``) are not
    used: the rule is the one declaration. They are accepted so that a script written the old way still
    runs; ``tests/workflow/test_scripts.py`` fails on any script that still passes them.
    """
    standalone = snakemake is None
    if not standalone:
        run = _from_snakemake(snakemake)  # Snakemake already runs us in the workflow's workdir
    else:
        script = sys.argv[0] if argv is None else main.__code__.co_filename
        args = list(sys.argv[1:] if argv is None else argv)
        root = script_root(script)
        os.chdir(root)
        try:
            if {"-h", "--help"} & set(args):
                print(standalone_help(script, root))
                sys.exit(0)
            if "--cfg" in args:
                i = args.index("--cfg")
                if args[i + 1:i + 2] != ["job"]:
                    raise ConfigError("--cfg: expected `--cfg job` (print the resolved config)")
                overrides, _ = split_argv(args[:i] + args[i + 2:])
                print(resolved_config_yaml(overrides), end="")
                sys.exit(0)
            flags = [a for a in args if a.startswith("-")]
            if flags:
                raise ConfigError(f"{flags[0]}: unknown option (expected KEY=VALUE overrides, "
                                  "wildcards.NAME=VALUE, --cfg job or --help)")
            run = _standalone(script, args, root)
        except UserFacingError as exc:
            print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
            sys.exit(1)
    run._log_stream = _setup_logging(run.log)
    if standalone and run.log is not None:
        print(f"rule {run.stage}: log {run.log}", file=sys.stderr)
    pairs = _stage_outputs(run)
    t0 = time.perf_counter()
    log.info("stage %s: start (threads=%d)", run.stage, run.threads)
    where = f" (log: {run.log})" if standalone and run.log is not None else ""
    try:
        main(run)
        _commit(pairs)
    except UserFacingError as exc:
        msg = " ".join(str(exc).split())
        log.error("%s", msg)
        _remove(t for t, _ in pairs)
        print(f"error: {msg}{where}", file=sys.stderr)
        sys.exit(1)
    except BaseException:
        log.error("stage %s failed:\n%s", run.stage, traceback.format_exc())
        _remove(t for t, _ in pairs)
        if where:
            print(f"rule {run.stage}: failed{where}", file=sys.stderr)
        raise
    took = time.perf_counter() - t0
    log.info("stage %s: done in %.1f s", run.stage, took)
    if standalone:
        print(f"rule {run.stage}: done in {took:.1f} s{where}", file=sys.stderr)
