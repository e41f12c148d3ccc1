"""Every field of every config, walked from the schema: an out-of-range and a wrong-type value are refused.

The README says "a value of the wrong type or out of range fails at compose time". The walk below is generated
from the dataclasses (a new field is covered without editing this file): every field of the composed
:class:`obstacle_phase.config.Config` (nested sections, the Table I rows of ``data.subjects``), of
:class:`obstacle_phase.control.ControllerConfig` (built in Python or from the CLI flags: construction is its
compose time) and of :class:`obstacle_phase.io.config.ImportConfig` (through its YAML file, ``--import-config``).
For each field, every value breaking its rules (both bounds, the exclusive limits themselves, choices, both
ends of a length or list size; an unknown key of a mapping) and a value of the wrong type must each give one
line naming the field's full name, and every value exactly at an inclusive limit (and every choice) must pass
the field's rules. The first out-of-range value and the wrong type go through the whole compose; the other
cases rebuild the field's section (the same ``__post_init__``), which keeps the walk to seconds. The walk is
checked against validator mutants (upper bounds forgotten, lower bounds forgotten, inclusive limits made
exclusive): each must fail the walk of every field it touches.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing

import pytest
import yaml

from obstacle_phase import config_base
from obstacle_phase.config import Config, ConfigError, compose_config
from obstacle_phase.config_base import _RULES, expectation, field_types, option_enum, rules_of
from obstacle_phase.control import ControllerConfig
from obstacle_phase.errors import RecordingError
from obstacle_phase.io.config import ImportConfig, load_import_config
from obstacle_phase.phase.config import PhaseConfig

#: nested sections not walked again where they reappear: the controller's ``phase`` is the composed config's
#: ``phase`` section (same class, walked there with its full name ``phase.<field>``)
NOT_AGAIN = {(ControllerConfig, "phase"): PhaseConfig}

#: fields with no range or choice of their own, and why; everything else must have a rule (the walk fails on a
#: new field without one). A bool's two values are its whole range: only its wrong-type case applies.
NO_RANGE_OK = "bool"


def _default(cls: type, f: dataclasses.Field):
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    return None


def _walk(cls: type, prefix: str):
    """(full key, annotation, rules, doc) of every leaf field of dataclass ``cls``, recursively (each field's
    default goes to ``DEFAULTS``)."""
    hints = field_types(cls)
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        key = f"{prefix}.{f.name}" if prefix else f.name
        if NOT_AGAIN.get((cls, f.name)) is tp:
            continue
        if dataclasses.is_dataclass(tp):
            yield from _walk(tp, key)
            continue
        args = typing.get_args(tp)
        if typing.get_origin(tp) is list and args and dataclasses.is_dataclass(args[0]):
            DEFAULTS[key] = _default(cls, f)
            yield key, tp, rules_of(cls, f), f.metadata.get("doc", "")  # the list itself: its size rules
            yield from _walk(args[0], f"{key}.0")  # its items, as the first one
            continue
        DEFAULTS[key] = _default(cls, f)
        yield key, tp, rules_of(cls, f), f.metadata.get("doc", "")


DEFAULTS: dict[str, object] = {}
COMPOSED = list(_walk(Config, ""))
CONTROL = list(_walk(ControllerConfig, "control"))
IMPORT = list(_walk(ImportConfig, "import"))
ALL = [("compose", *x) for x in COMPOSED] + [("control", *x) for x in CONTROL] + [("import", *x) for x in IMPORT]
IDS = [x[1] for x in ALL]


def _is_int(tp) -> bool:
    return tp is int or int in typing.get_args(tp)


def _numbers(tp, meta: dict) -> list[tuple[object, bool, str]]:
    """(value, accepted?, what) at and just outside each numeric bound: an inclusive limit (``ge``/``le``) is
    accepted, an exclusive one (``gt``/``lt``) refused, and a value just beyond either bound refused. Both
    bounds of a field are tried, not only the first."""
    out = []
    is_int = _is_int(tp) or typing.get_args(tp) == (int,)
    for key, sign in (("ge", -1), ("gt", -1), ("le", 1), ("lt", 1)):
        if key not in meta:
            continue
        b = meta[key]
        if is_int:
            if float(b).is_integer():
                out.append((int(b), key in ("ge", "le"), f"{key} {b} itself"))
            beyond = (math.floor(b) - 1 if float(b).is_integer() else math.floor(b)) if sign < 0 else (
                math.ceil(b) + 1 if float(b).is_integer() else math.ceil(b))
            out.append((int(beyond), False, f"beyond {key} {b}"))
        else:
            out.append((float(b), key in ("ge", "le"), f"{key} {b} itself"))
            # just beyond: a relative step of 1e-6 (every bound is a round number, far from float resolution)
            out.append((float(b) + sign * 1e-6 * max(1.0, abs(float(b))), False, f"just beyond {key} {b}"))
    return out


def _cases(cls_default, tp, meta: dict) -> list[tuple[object, bool, str]]:
    """Every value the walk tries for one field: (value, accepted?, what). ``cls_default`` is the field's
    default (a valid item for the list-size cases)."""
    _, is_list = option_enum(tp)
    if typing.get_origin(tp) is dict:
        return [({"NOPE": {}}, False, "an unknown key")]  # a mapping's rule is its keys
    if tp is bool:
        return []
    if "in" in meta:
        wrong = "nope" if all(isinstance(c, str) for c in meta["in"]) else max(meta["in"]) + 1
        items = [(wrong, False, "not a choice")] + [(c, True, f"choice {c!r}") for c in meta["in"]]
    elif "min_len" in meta or "max_len" in meta:
        lo, hi = meta.get("min_len", 0), meta.get("max_len")
        items = [("x" * lo, True, f"min_len {lo}")]
        if lo > 0:
            items.append(("x" * (lo - 1), False, f"below min_len {lo}"))
        if hi is not None:
            items += [("x" * hi, True, f"max_len {hi}"), ("x" * (hi + 1), False, f"above max_len {hi}")]
    else:
        items = _numbers(tp, meta)
    if not is_list:
        return items
    lo, hi = meta.get("min_items", 0), meta.get("max_items")
    n = max(1, lo) if hi is None else min(max(1, lo), hi)
    out = [([v] * n, ok, f"{n} item(s) {what}") for v, ok, what in items]  # the items' rules at a valid size
    good = list(cls_default)[:1] if cls_default else [v for v, ok, _ in items if ok][:1]
    if good and not dataclasses.is_dataclass(good[0]):
        if lo >= 1:
            out += [(good * lo, True, f"min_items {lo}"), (good * (lo - 1), False, f"below min_items {lo}")]
        if hi is not None:
            out += [(good * hi, True, f"max_items {hi}"), (good * (hi + 1), False, f"above max_items {hi}")]
    elif lo >= 1:
        out.append(([], False, f"below min_items {lo}"))
    return out


def _wrong_type(tp):
    if typing.get_origin(tp) is dict:
        return [1]
    if typing.get_origin(tp) in (list, tuple):
        return "abc"
    choices, _ = option_enum(tp)
    if tp is str or choices is not None:
        return [1, 2]
    return "abc"


def _override_text(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "[" + ",".join(_override_text(x) for x in v) + "]"
    if isinstance(v, str):
        return v if v else '""'
    return repr(v)


@functools.cache
def _default_config() -> Config:
    from omegaconf import OmegaConf

    return OmegaConf.to_object(compose_config([]))


def _owner(where: str, key: str):
    """The default object holding field ``key`` (a section of the composed config, a Table I row, ...)."""
    obj = _default_config() if where == "compose" else ControllerConfig() if where == "control" else ImportConfig()
    parts = key.split(".")[:-1] if where == "compose" else key.split(".")[1:-1]
    for p in parts:
        obj = obj[int(p)] if p.isdigit() else getattr(obj, p)
    return obj


def _make(where: str, key: str, value, tmp_path, direct: bool = False):
    """Make the config holding ``key = value`` where it is made (compose, ControllerConfig, import YAML); with
    ``direct``, rebuild the section holding the field from the defaults with ``dataclasses.replace``: the same
    ``__post_init__`` (``config_base.validate``, then the rules between fields) that composing runs, without
    Hydra's ~0.05 s a compose, so every bound of every field can be tried."""
    if direct:
        return dataclasses.replace(_owner(where, key), **{key.rsplit(".", 1)[-1]: value})
    if where == "compose":
        return compose_config([f"{key}={_override_text(value)}"])
    name = key.split(".", 1)[1]
    if where == "control":
        return ControllerConfig(**{name: value})
    path = tmp_path / "import.yaml"
    path.write_text(yaml.safe_dump({name: value}), encoding="utf-8")
    return load_import_config(path)


def _refusal(where: str, key: str, value, tmp_path, what: str = "", direct: bool = False) -> str:
    """The one-line refusal of ``key = value`` where the config is made; fails if it is accepted."""
    exc_type = RecordingError if where == "import" and not direct else ConfigError
    with pytest.raises(exc_type) as exc:
        _make(where, key, value, tmp_path, direct)
        pytest.fail(f"{key} = {value!r} ({what}) accepted")
    msg = str(exc.value)
    if where == "import" and not direct:
        path = tmp_path / "import.yaml"
        assert msg.startswith(f"{path}: "), msg  # the file first
        return msg[len(f"{path}: "):]
    return msg


def _by_own_rules(owner, msg: str) -> bool:
    """``msg`` is the validator's refusal of one of ``owner``'s fields by that field's own rules."""
    cls = type(owner)
    for f in dataclasses.fields(cls):
        _, is_list = option_enum(field_types(cls).get(f.name))
        head = msg.split(": expected ", 1)[0]
        if (head == f.name or head.endswith(f".{f.name}")) and msg.startswith(
                f"{head}: expected {expectation(rules_of(cls, f), is_list)}, got "):
            return True
    return False


def _accept(where: str, key: str, tp, meta: dict, value, tmp_path, what: str) -> None:
    """``key = value`` passes the validator's rules. A rule between fields may still refuse it (a ``_min`` at
    the top of its range is above the default ``_max``): that refusal is no field's own-rule message, which is
    what a validator that got an inclusive limit wrong would give."""
    try:
        _make(where, key, value, tmp_path, direct=True)
    except ConfigError as exc:
        if _by_own_rules(_owner(where, key), str(exc)):
            pytest.fail(f"{key} = {value!r} ({what}) refused by the validator's own rules: {exc}")


def _names(key: str) -> tuple[str, ...]:
    # a Table I row's own check names its field data.subjects.<field> (a row does not know its index)
    return (key, key.replace(".0.", "."))


def test_the_walk_covers_every_section_nested_fields_and_lists():
    keys = set(IDS)
    for expected in ("seed", "data.source", "data.subjects", "data.subjects.0.height_cm",
                     "synth.trials_per_subject", "phase.n", "phase.local_cost", "rate.methods", "real.heights_mm", "plot.style",
                     "control.trigger", "control.level_thigh_deg", "import.ahrs_gain", "import.marker_aliases"):
        assert expected in keys, expected
    sections = {k.split(".")[0] for k in keys if "." in k}
    assert sections >= {f.name for f in dataclasses.fields(Config) if f.name != "seed"} | {"control", "import"}


@pytest.mark.parametrize("where, key, tp, meta, doc", ALL, ids=IDS)
def test_every_field_has_a_doc_and_a_rule(where, key, tp, meta, doc):
    assert doc, f"{key}: no doc (param(..., doc=...))"
    has_rule = any(k in meta for k in _RULES) or typing.get_origin(tp) is dict
    assert has_rule or tp is bool, f"{key}: no rule (bounds, choices, length or list size)"


def _own_rules(key: str, tp, meta: dict) -> tuple[str, ...]:
    """How the validator's refusal of ``key`` by its own rules begins (``<key>: expected <its rules>, got``)."""
    if typing.get_origin(tp) is dict:
        return tuple(f"{n}: expected " for n in _names(key))  # a mapping's keys: its own wording
    _, is_list = option_enum(tp)
    return tuple(f"{n}: expected {expectation(meta, is_list)}, got " for n in _names(key))


def _refused_cases(where, key, tp, meta, tmp_path, compose_first: bool = False) -> int:
    """Every out-of-range case of one field is refused by the field's own rules, in one line naming it (not by
    a rule between fields that happens to refuse it too); the number of cases tried. The first case goes
    through the whole compose (``compose_first``), every case through the section's own construction."""
    bad = [(v, what) for v, ok, what in _cases(DEFAULTS.get(key), tp, meta) if not ok]
    if not bad:
        assert tp is bool, f"{key}: no out-of-range value (NO_RANGE_OK: {NO_RANGE_OK})"
    for i, (value, what) in enumerate(bad):
        for direct in ((False, True) if compose_first and i == 0 else (True,)):
            msg = _refusal(where, key, value, tmp_path, what, direct)
            assert "\n" not in msg and msg.startswith(_own_rules(key, tp, meta)), (what, msg)
            assert "np." not in msg and "<" not in msg.split(", got ")[-1], msg
    return len(bad)


def _accepted_cases(where, key, tp, meta, tmp_path) -> int:
    """Every value exactly at an inclusive limit (and every choice) of one field is accepted."""
    good = [(v, what) for v, ok, what in _cases(DEFAULTS.get(key), tp, meta) if ok]
    dataclasses.replace(_owner(where, key))  # the defaults themselves pass
    for value, what in good:
        _accept(where, key, tp, meta, value, tmp_path, what)
    return len(good)


@pytest.mark.parametrize("where, key, tp, meta, doc", ALL, ids=IDS)
def test_every_field_out_of_range_is_refused_naming_it(where, key, tp, meta, doc, tmp_path):
    # both bounds, the exclusive limits themselves, sizes and lengths on both sides
    _refused_cases(where, key, tp, meta, tmp_path, compose_first=True)


@pytest.mark.parametrize("where, key, tp, meta, doc", ALL, ids=IDS)
def test_every_field_at_its_inclusive_limits_is_accepted(where, key, tp, meta, doc, tmp_path):
    _accepted_cases(where, key, tp, meta, tmp_path)


def _forget(*keys):
    def mutant(x, meta):
        return ORIGINAL_ITEM_OK(x, {k: v for k, v in meta.items() if k not in keys})
    return mutant


def _exclusive(x, meta):
    swap = {"ge": "gt", "le": "lt"}
    return ORIGINAL_ITEM_OK(x, {swap.get(k, k): v for k, v in meta.items()})


ORIGINAL_ITEM_OK = config_base._item_ok

#: validator mutants and the fields each must make the walk fail on: every field whose rules the mutant touches
MUTANTS = {
    "forgets upper bounds": (_forget("le", "lt"), ("le", "lt"), _refused_cases),
    "forgets lower bounds": (_forget("ge", "gt"), ("ge", "gt"), _refused_cases),
    "inclusive limits made exclusive": (_exclusive, ("ge", "le"), _accepted_cases),
}


@pytest.mark.parametrize("mutant", list(MUTANTS))
def test_the_walk_fails_on_every_field_a_validator_mutant_breaks(mutant, monkeypatch, tmp_path):
    """The walk can fail: with the validator's ``_item_ok`` mutated, the walk of every field whose rules the
    mutant touches fails (not just a few hand-written cases)."""
    fn, keys, walk = MUTANTS[mutant]
    touched = [x for x in ALL if any(k in x[3] for k in keys) and "in" not in x[3]
               and "min_len" not in x[3] and "max_len" not in x[3]]
    assert len(touched) > 100, len(touched)
    monkeypatch.setattr(config_base, "_item_ok", fn)
    survived = []
    for where, key, tp, meta, _doc in touched:
        try:
            walk(where, key, tp, meta, tmp_path)
        except (Exception, pytest.fail.Exception):  # noqa: BLE001, S112  # any failure of the walk kills it
            continue
        survived.append(key)
    assert not survived, f"the walk passes {len(survived)} field(s) with the mutant: {survived[:10]}"


@pytest.mark.parametrize("where, key, tp, meta, doc", ALL, ids=IDS)
def test_every_field_of_the_wrong_type_is_refused_naming_it(where, key, tp, meta, doc, tmp_path):
    msg = _refusal(where, key, _wrong_type(tp), tmp_path)
    assert "\n" not in msg and msg.startswith(tuple(f"{n}: expected " for n in _names(key))), msg
