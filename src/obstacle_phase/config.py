"""Structured configs for every stage, registered with Hydra's ConfigStore, and the one composer.

The workflow composes the config once (``workflow/rules/common.smk``) with :func:`compose_config` and hands
each rule only its own stage's section through ``params:``; a script rebuilds its section's dataclass with
:func:`obstacle_phase.config_base.from_dict`. Each stage's dataclass lives beside the code it configures
(``phase/config.py``, ``synth/config.py``, ...) so that the estimator can be configured without Hydra; this
module gathers them into :class:`Config`.

Values live in ``conf/`` (one group per stage, ``experiment/`` for whole-run presets); defaults here are the
schema's and equal the ``default`` group files.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from obstacle_phase.config_base import check, from_dict, param, to_dict, validate  # noqa: F401
from obstacle_phase.errors import ConfigError
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.paths import REPO_ROOT
from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.search.config import GAConfig
from obstacle_phase.sim.config import NoiseConfig, RateConfig, RealConfig
from obstacle_phase.realimu.config import AwindaConfig
from obstacle_phase.synth.config import SynthConfig

#: the repository's conf/ folder (absolute: Hydra's initialize() breaks inside Snakemake script: rules)
CONF_DIR = REPO_ROOT / "conf"


#: the limits every text of the config keeps to (ids, paths, names)
_TEXT = {"min_len": 1, "max_len": 200}


@dataclass
class SubjectConfig:
    """One row of the paper's Table I."""

    id: str = param("A", doc="subject id (a folder name of the recordings)", **_TEXT)
    gender: str = param("Male", doc="as the paper's Table I", **_TEXT)
    height_cm: float = param(175.0, doc="body height, cm", gt=50.0, lt=250.0)
    mass_kg: float = param(72.0, doc="body mass, kg", gt=20.0, lt=300.0)
    leg_length_mm: float = param(890.0, doc="leg length, mm", gt=300.0, lt=1500.0)
    age_yr: float = param(21.0, doc="age, years", ge=0.0, le=120.0)

    def __post_init__(self) -> None:
        validate(self, "data.subjects")


def _table1() -> list[SubjectConfig]:
    return [
        SubjectConfig("A", "Male", 175.0, 72.0, 890.0, 21.0),
        SubjectConfig("B", "Female", 170.0, 65.0, 850.0, 20.0),
    ]


class DataSource(enum.StrEnum):
    """Where the recordings come from (``data.source``)."""

    synthetic = "synthetic"
    raw = "raw"



@dataclass
class DataConfig:
    source: DataSource = param(DataSource.synthetic, doc="synthetic (the embedded generator writes the "
                               "recordings under results/) or raw (read data/raw/)")
    raw_dir: str = param("data/raw", doc="folder of the real recordings (data=raw)", **_TEXT)
    skip_bad_trials: bool = param(False, doc="a trial that fails conversion is listed and skipped instead of "
                                  "stopping the run")
    subjects: list[SubjectConfig] = param(factory=_table1, doc="subjects of the synthetic data (Table I); real "
                                          "recordings take theirs from <raw_dir>/subjects.csv",
                                          min_items=1, max_items=1000)

    def __post_init__(self) -> None:
        validate(self, "data")


@dataclass
class AnglesConfig:
    """Joint angles and ankle height (METHOD section 2), rule ``angles``."""

    gap_fill_max_frames: int = param(12, doc="marker gaps up to this many frames are filled by cubic "
                                     "interpolation; longer ones fail the trial", ge=0, le=10000)
    zupt_gyro_threshold_radps: float = param(
        2.0, doc="zero-velocity detector: gyro-norm threshold over a window, rad/s (gaitmap's ZUPT detectors "
        "use 0.15 s windows); an ankle IMU's shank still turns ~1 rad/s over the flat foot, so this limit is "
        "loose and the acceleration limit does most of the work", gt=0.0, le=100.0)
    zupt_acc_threshold_mps2: float = param(0.4, doc="zero-velocity detector: free-acceleration-norm threshold, "
                                           "m/s^2", gt=0.0, le=100.0)
    zupt_window_s: float = param(0.15, doc="zero-velocity detector window, s", gt=0.0, le=10.0)
    zupt_min_stance_s: float = param(0.05, doc="stances shorter than this are not trusted as zero-velocity "
                                     "updates (a brief slow-down mid-swing), s", ge=0.0, le=10.0)
    min_walk_distance_mm: float = param(200.0, doc="the pelvis must travel at least this far horizontally for "
                                        "the walking direction to be detected, mm", gt=0.0, le=100000.0)

    def __post_init__(self) -> None:
        validate(self, "angles")


@dataclass
class SegmentConfig:
    """Segmentation of the crossing cycle and the network's arrays (METHOD section 3), rule ``segment``."""

    pre_fraction: float = param(0.2, doc="pre-angle window as a share of the target segment's length",
                                gt=0.0, lt=1.0)
    out_length: int = param(100, doc="fixed length of the network's output arrays, samples", ge=8, le=10000)
    ankle_length: int = param(100, doc="fixed length of the ankle-height input, samples", ge=8, le=10000)
    pre_length: int = param(20, doc="fixed length of the pre-angle input, samples", ge=2, le=10000)
    test_fraction: float = param(0.25, doc="share of trials held out for testing (never seen by search or "
                                 "training)", gt=0.0, lt=1.0)
    detect_smooth_s: float = param(0.1, doc="Savitzky-Golay smoothing window used only to find the extrema "
                                   "(the arrays keep the raw signals), s", gt=0.0, le=10.0)
    thigh_min_prominence_deg: float = param(3.0, doc="a thigh minimum must stand out by this much to count "
                                            "(noise makes shallow wiggles), degrees", gt=0.0, le=180.0)
    knee_min_prominence_deg: float = param(5.0, doc="a knee minimum must stand out by this much to count, "
                                           "degrees", gt=0.0, le=180.0)
    knee_plateau_tolerance_deg: float = param(0.05, doc="a knee held straight after landing sits on a plateau: "
                                              "the end is where it first comes this close to it, degrees",
                                              ge=0.0, le=180.0)
    ankle_min_tolerance_mm: float = param(0.3, doc="the ankle's lift / landing is the sample nearest the "
                                          "crossing within this of the minimum either side, mm", ge=0.0,
                                          le=1000.0)
    ankle_min_prominence_mm: float = param(60.0, doc="the minima framing the ankle's crossing lift must stand "
                                           "out by this much (a swing can dip mid-way), mm", gt=0.0, le=2000.0)

    def __post_init__(self) -> None:
        validate(self, "segment")


@dataclass
class PaperConfig:
    """Every number the paper claims (abstract, section IV), read only by the rules ``evaluate`` (the angle
    table's paper columns) and ``headline`` (each claim beside this run's value): a change here reruns those
    two and no simulation."""

    knee_nrmse_pct: float = param(6.78, doc="normalised RMSE of the predicted knee angle, percent of the range",
                                  gt=0.0, lt=100.0)
    thigh_nrmse_pct: float = param(8.71, doc="normalised RMSE of the predicted thigh angle, percent of the "
                                   "range", gt=0.0, lt=100.0)
    knee_r: float = param(0.985, doc="Pearson r of the predicted knee angle", gt=0.0, le=1.0)
    thigh_r: float = param(0.963, doc="Pearson r of the predicted thigh angle", gt=0.0, le=1.0)
    rate_accuracy: float = param(1.0, doc="phase accuracy at every sampling rate from 25 to 150 Hz, share of "
                                 "updates", gt=0.0, le=1.0)
    noise_no_effect_below_sigma_deg: float = param(1.0, doc="no effect of noise below this sigma, degrees",
                                                   gt=0.0, le=30.0)
    noise_progress_rmse_max: float = param(0.024, doc="progress RMSE within this up to the sweep's largest "
                                           "sigma, share of the cycle", gt=0.0, lt=1.0)
    noise_no_effect_tolerance: float = param(0.005, doc="'no effect' holds when the estimator's progress RMSE "
                                             "at every level below the bound exceeds the lowest level's by at "
                                             "most this, share of the cycle (0.005 = half a percent)",
                                             ge=0.0, lt=1.0)

    def __post_init__(self) -> None:
        validate(self, "paper")


class PlotStyle(enum.StrEnum):
    """seaborn's styles."""

    white = "white"
    dark = "dark"
    whitegrid = "whitegrid"
    darkgrid = "darkgrid"
    ticks = "ticks"


class PlotContext(enum.StrEnum):
    """seaborn's contexts (font sizes)."""

    paper = "paper"
    notebook = "notebook"
    talk = "talk"
    poster = "poster"


class PlotPalette(enum.StrEnum):
    """seaborn's named palettes."""

    deep = "deep"
    muted = "muted"
    pastel = "pastel"
    bright = "bright"
    dark = "dark"
    colorblind = "colorblind"


@dataclass
class PlotConfig:
    """Plotting options only: a change here reruns the plotting rules and nothing else. (Every figure rule
    writes PNG and PDF: its outputs name the files, so the formats are no option.)"""

    dpi: int = param(150, doc="resolution of the PNG figures, dots per inch", ge=30, le=1200)
    style: PlotStyle = param(PlotStyle.whitegrid, doc="seaborn style")
    context: PlotContext = param(PlotContext.paper, doc="seaborn context (font sizes)")
    palette: PlotPalette = param(PlotPalette.colorblind, doc="seaborn palette for one colour per method")
    width_in: float = param(7.0, doc="figure width, inches (heights follow each figure's layout)", gt=0.0,
                            le=40.0)

    def __post_init__(self) -> None:
        validate(self, "plot")


@dataclass
class Config:
    seed: int = param(0, doc="the root seed; every stage derives its generators from it (stage_rng)", ge=0,
                      le=2**32 - 1)
    data: DataConfig = field(default_factory=DataConfig)
    synth: SynthConfig = field(default_factory=SynthConfig)
    angles: AnglesConfig = field(default_factory=AnglesConfig)
    segment: SegmentConfig = field(default_factory=SegmentConfig)
    phase: PhaseConfig = field(default_factory=PhaseConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    ga: GAConfig = field(default_factory=GAConfig)
    paper: PaperConfig = field(default_factory=PaperConfig)
    rate: RateConfig = field(default_factory=RateConfig)
    noise: NoiseConfig = field(default_factory=NoiseConfig)
    real: RealConfig = field(default_factory=RealConfig)
    awinda: AwindaConfig = field(default_factory=AwindaConfig)
    plot: PlotConfig = field(default_factory=PlotConfig)

    def __post_init__(self) -> None:
        validate(self, "")


_registered = False


def register_configs() -> None:
    """Register :class:`Config` as the schema ``base_config`` in Hydra's ConfigStore (idempotent)."""
    global _registered
    if _registered:
        return
    from hydra.core.config_store import ConfigStore

    ConfigStore.instance().store(name="base_config", node=Config)
    _registered = True


def compose_config(overrides: list[str] | None = None, config_dir: Path | str | None = None):
    """Compose ``conf/config.yaml`` with Hydra ``overrides`` and validate every field.

    Returns the OmegaConf DictConfig (resolved, typed). A wrong type or an out-of-range value raises
    :class:`ConfigError` naming the field, before any job runs.
    """
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    register_configs()
    conf_dir = str(Path(config_dir or CONF_DIR).resolve())
    overrides = [str(o) for o in (overrides or [])]
    _check_renamed(overrides)
    _check_group_options(overrides, Path(conf_dir))
    try:
        cfg = _compose_hydra(conf_dir, overrides)
    except OmegaConfBaseException as exc:
        raise ConfigError(_override_message(exc, overrides) or _one_line(exc)) from None
    except Exception as exc:  # Hydra's own override/compose errors
        if type(exc).__module__.startswith(("hydra", "omegaconf")):
            raise ConfigError(_override_message(exc, overrides) or _one_line(exc)) from None
        raise
    try:
        OmegaConf.to_object(cfg)  # runs every section's __post_init__ range checks
    except OmegaConfBaseException as exc:
        cause = exc.__cause__ if isinstance(exc.__cause__, ConfigError) else None
        raise (cause or ConfigError(_one_line(exc))) from None
    return cfg


#: Hydra's composition of the group choices, by (conf dir, group overrides, conf files' stamps)
_COMPOSED: dict = {}


def _hydra_compose(conf_dir: str, overrides: list[str]):
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    if GlobalHydra.instance().is_initialized():
        GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=conf_dir, version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


def _compose_hydra(conf_dir: str, overrides: list[str]):
    """Hydra's ``compose`` of ``conf_dir``'s ``config.yaml`` with ``overrides``, the same config and errors.

    Hydra takes ~0.5 s to build the defaults tree and load the group files, every call. The composition of the
    group choices (``experiment=quick``, ``data=raw``) is cached (keyed by the conf files' sizes and times), and
    the value overrides (``phase.n=30``) are applied to a copy by Hydra's own override code, as ``compose``
    applies them after the defaults. Anything else (sweeps, packages, ``hydra.*``) goes through ``compose``.
    """
    import copy

    try:
        from hydra._internal.config_loader_impl import ConfigLoaderImpl
        from hydra.core.override_parser.overrides_parser import OverridesParser

        apply = ConfigLoaderImpl._apply_overrides_to_config
    except (ImportError, AttributeError):  # pragma: no cover - another Hydra: compose every time
        return _hydra_compose(conf_dir, overrides)
    parsed = OverridesParser.create().parse_overrides(overrides)
    groups, values = [], []
    for text, o in zip(overrides, parsed, strict=True):
        is_value = (o.package is None and not o.is_sweep_override() and not o.is_hydra_override()
                    and "/" not in o.key_or_group and not (Path(conf_dir) / o.key_or_group).is_dir())
        (values if is_value else groups).append((text, o))
    stamp = tuple(sorted((str(p), p.stat().st_mtime_ns, p.stat().st_size) for p in Path(conf_dir).rglob("*.yaml")))
    key = (conf_dir, tuple(t for t, _ in groups), stamp)
    if key not in _COMPOSED:
        if len(_COMPOSED) > 16:
            _COMPOSED.clear()
        _COMPOSED[key] = _hydra_compose(conf_dir, [t for t, _ in groups])
    cfg = copy.deepcopy(_COMPOSED[key])
    apply([o for _, o in values], cfg)
    return cfg


def schema_field(key: str, root: type | None = None):
    """``(annotation, rules)`` of the schema field a dotted override key names (``phase.n``,
    ``data.subjects.0.id``), or None when the key names no field."""
    import dataclasses
    import typing

    from obstacle_phase.config_base import field_types, rules_of

    cls: Any = root or Config
    tp: Any = None
    meta: dict = {}
    for part in key.split("."):
        if part.isdigit() and typing.get_origin(tp) is list:
            tp = typing.get_args(tp)[0]
            cls = tp
            continue
        if not dataclasses.is_dataclass(cls):
            return None
        fields = {f.name: f for f in dataclasses.fields(cls)}
        if part not in fields:
            return None
        tp, meta = field_types(cls).get(part), rules_of(cls, fields[part])
        cls = tp
    return tp, meta


def _override_message(exc: Exception, overrides: list[str]) -> str | None:
    """Hydra's "Error merging override K=V: ..." as ``"K: expected <type and rules>, got 'V'"``."""
    from obstacle_phase.config_base import type_expectation

    head = str(exc).split("\n")[0]
    for o in overrides:
        if head not in (f"Error merging override {o}", f"Error merging override {o}:") and not head.startswith(
                f"Error merging override {o}: "):
            continue
        key, eq, value = o.lstrip("+").partition("=")
        if not eq or key.startswith("~"):
            return None
        found = schema_field(key)
        if found is None:
            return None
        return f"{key}: expected {type_expectation(*found)}, got {value!r}"
    return None


def _check_renamed(overrides: list[str]) -> None:
    """An override of a field an earlier version named flat (``phase.tracker_quantile=0.4``): one line naming
    its nested name (``phase.tracker.quantile``)."""
    from obstacle_phase.config_base import field_types, renamed

    sections = field_types(Config)
    for o in overrides:
        section, _, name = o.lstrip("+~").partition("=")[0].partition(".")
        moved = renamed(sections[section], name) if section in sections and "." not in name else None
        if moved:
            raise ConfigError(moved)


def _check_group_options(overrides: list[str], conf_dir: Path) -> None:
    """A group override (``experiment=quikc``, ``data=rwa``) must name a file of the group: one line if not.

    (Hydra would ignore an unknown option of an ``optional`` group and bury the others' in its search path.)
    """
    for o in overrides:
        key, sep, value = o.lstrip("+~").partition("=")
        folder = conf_dir / key
        if not sep or "." in key or not folder.is_dir() or value in ("", "null"):
            continue
        options = sorted(f.stem for f in folder.glob("*.yaml"))
        if value not in options:
            raise ConfigError(f"config: {key}={value}: no such option of group {key}; expected one of "
                              f"{', '.join(options)}")


def snakemake_overrides(config: dict) -> list[str]:
    """A Snakemake run's ``--config`` as Hydra overrides (``workflow/rules/common.smk``).

    ``overrides=[...]`` is the documented form; ``overrides=noise.rate_hz=150`` (one string) counts as a list of
    one, and every other key ``K=V`` (``--config seed=1``) becomes the override ``K=V``, so no key is ignored.
    A nested mapping, as a ``--configfile`` YAML writes it (``noise: {sigma_deg_step: 0.5}``), becomes one
    override per leaf (``noise.sigma_deg_step=0.5``).
    """
    out: list[str] = []
    for key, value in config.items():
        if key == "overrides":
            values = [value] if isinstance(value, str) else value
            if not isinstance(values, (list, tuple)) or not all(isinstance(v, str) for v in values):
                raise ConfigError(f"--config overrides: expected a list of Hydra overrides such as "
                                  f'\'overrides=["noise.rate_hz=150"]\', got {value!r}')
            out.extend(values)
        else:
            out.extend(f"{k}={_hydra_value(v)}" for k, v in _leaves(str(key), value))
    return out


def _leaves(key: str, value) -> list[tuple[str, Any]]:
    """``(dotted key, value)`` of every leaf below ``key`` of a nested mapping (a list is one leaf)."""
    if not isinstance(value, dict):
        return [(key, value)]
    if not value:
        raise ConfigError(f"config: {key}: an empty mapping sets nothing; expected {key}: {{FIELD: VALUE}}")
    return [leaf for k, v in value.items() for leaf in _leaves(f"{key}.{k}", v)]


def _hydra_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(_hydra_value(x) for x in v) + "]"
    if isinstance(v, dict):  # an item of a list of mappings (data.subjects): Hydra's {k:v,...}
        return "{" + ",".join(f"{k}:{_hydra_value(x)}" for k, x in v.items()) + "}"
    if v is None:
        return "null"
    return str(v)


def compose_for_snakemake(config: dict):
    """:func:`compose_config` of a Snakemake run's ``--config``; a bad value exits with one line ``error: ...``
    (a Snakefile that raised would print Snakemake's traceback)."""
    try:
        return compose_config(snakemake_overrides(config))
    except ConfigError as exc:
        raise SystemExit(f"error: {' '.join(str(exc).split())}") from None


def _one_line(exc: Exception) -> str:
    parts = [str(exc)]
    cause = exc.__cause__ or exc.__context__
    while cause is not None and len(parts) < 3:
        parts.append(str(cause).split("\n")[0])
        cause = cause.__cause__ or cause.__context__
    # OmegaConf's chained messages repeat the first with unfilled templates ('$VALUE'): keep the filled ones
    text = " ".join(": ".join(dict.fromkeys(p for p in parts if p and "$VALUE" not in p)).split())
    return f"config: {text}"


def section_dict(cfg, name: str) -> dict:
    """One stage's resolved section as a plain dict (what a rule's ``params:`` carries)."""
    from omegaconf import OmegaConf

    return OmegaConf.to_container(cfg[name], resolve=True, enum_to_str=True)


def load_config_object(overrides: list[str] | None = None) -> Config:
    """The composed config as :class:`Config` dataclasses (for library users and standalone scripts)."""
    from omegaconf import OmegaConf

    return OmegaConf.to_object(compose_config(overrides))


#: stage sections with a ``conf/<section>/default.yaml`` group file (the data group's default is ``synthetic``)
SECTIONS = ("data", "synth", "angles", "segment", "phase", "model", "train", "ga", "paper", "rate",
            "noise", "real", "awinda", "plot")


def default_group_yaml(section: str) -> str:
    """The text of ``conf/<section>/default.yaml``: the schema's defaults, so the file and code agree."""
    import dataclasses
    import textwrap

    import yaml

    obj = getattr(Config(), section)
    body = to_dict(obj)
    head = (f"# {section}: defaults of the schema (obstacle_phase.config.Config.{section}).\n"
            "# Regenerate with `python -m obstacle_phase.config --write-defaults` after changing the schema;\n"
            "# tests/test_config.py checks that this file and the schema agree.\n")
    def fields_yaml(o, values: dict, indent: str) -> list[str]:
        out = []
        for f in dataclasses.fields(o):
            doc = f.metadata.get("doc", "")
            if doc:
                out.append("".join(f"{indent}# {line}\n" for line in textwrap.wrap(doc, 108 - len(indent))))
            value = getattr(o, f.name)
            if dataclasses.is_dataclass(value):  # a nested section: its fields, each with its doc
                out.append(f"{indent}{f.name}:\n")
                out += fields_yaml(value, values[f.name], indent + "  ")
            else:
                out.append(textwrap.indent(yaml.safe_dump({f.name: values[f.name]}, sort_keys=False), indent))
        return out

    return "".join([head, *fields_yaml(obj, body, "")])


def _group_file(section: str) -> Path:
    return CONF_DIR / section / ("synthetic.yaml" if section == "data" else "default.yaml")


def write_default_groups() -> list[Path]:
    written = []
    for section in SECTIONS:
        path = _group_file(section)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(default_group_yaml(section), encoding="utf-8")
        written.append(path)
    return written


if __name__ == "__main__":
    import sys

    if "--write-defaults" in sys.argv:
        for p in write_default_groups():
            print(p)
    else:
        print("usage: python -m obstacle_phase.config --write-defaults", file=sys.stderr)
        sys.exit(2)
