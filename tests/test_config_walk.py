"""Every field of every config, walked from the schema: an out-of-range and a wrong-type value are refused.

The README says "a value of the wrong type or out of range fails at compose time". The walk below is generated
from the dataclasses (a new field is covered without editing this file): every field of the composed
:class:`obstacle_phase.config.Config` (nested sections, the Table I rows of ``data.subjects``), of
:class:`obstacle_phase.control.ControllerConfig` (built in Python or from the CLI flags: construction is its
compose time) and of :class:`obstacle_phase.io.config.ImportConfig` (through its YAML file, ``--import-config``).
For each field, a value breaking its rule (bounds, choices, length, list size; an unknown key of a mapping)
and a value of the wrong type must each give one line naming the field's full name.
"""

from __future__ import annotations

import dataclasses
import typing

import pytest
import yaml

from obstacle_phase.config import Config, ConfigError, compose_config
from obstacle_phase.config_base import _RULES, field_types, option_enum, rules_of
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


def _walk(cls: type, prefix: str):
    """(full key, annotation, rules, doc) of every leaf field of dataclass ``cls``, recursively."""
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
            yield key, tp, rules_of(cls, f), f.metadata.get("doc", "")  # the list itself: its size rules
            yield from _walk(args[0], f"{key}.0")  # its items, as the first one
            continue
        yield key, tp, rules_of(cls, f), f.metadata.get("doc", "")


COMPOSED = list(_walk(Config, ""))
CONTROL = list(_walk(ControllerConfig, "control"))
IMPORT = list(_walk(ImportConfig, "import"))
ALL = [("compose", *x) for x in COMPOSED] + [("control", *x) for x in CONTROL] + [("import", *x) for x in IMPORT]
IDS = [x[1] for x in ALL]


def _is_int(tp) -> bool:
    return tp is int or int in typing.get_args(tp)


def _out_of_range(tp, meta: dict):
    """A value (Python) breaking the field's rule; None for a bool."""
    _, is_list = option_enum(tp)
    if typing.get_origin(tp) is dict:
        return {"NOPE": {}}  # a mapping's rule is its keys
    if tp is bool:
        return None
    one = None
    if "in" in meta:
        choices = meta["in"]
        one = "nope" if all(isinstance(c, str) for c in choices) else max(choices) + 1
    elif "min_len" in meta:
        one = ""
    else:
        for key, delta in (("gt", 0), ("ge", -1), ("lt", 0), ("le", 1)):
            if key in meta:
                if _is_int(tp) or typing.get_args(tp) == (int,):
                    one = int(meta[key]) + delta
                else:
                    one = float(meta[key]) + delta * max(1.0, abs(float(meta[key])))
                break
    if is_list:
        if one is not None:
            return [one] * max(1, meta.get("min_items", 1))  # only the item breaks its rule, not the size
        return [] if meta.get("min_items", 0) >= 1 else None
    return one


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


def _refusal(where: str, key: str, value, tmp_path) -> str:
    """The one-line refusal of ``key = value`` where the config is made; fails if it is accepted."""
    if where == "compose":
        with pytest.raises(ConfigError) as exc:
            compose_config([f"{key}={_override_text(value)}"])
        return str(exc.value)
    name = key.split(".", 1)[1]
    if where == "control":
        with pytest.raises(ConfigError) as exc:
            ControllerConfig(**{name: value})
        return str(exc.value)
    path = tmp_path / "import.yaml"
    path.write_text(yaml.safe_dump({name: value}), encoding="utf-8")
    with pytest.raises(RecordingError) as exc:
        load_import_config(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}: "), msg  # the file first
    return msg[len(f"{path}: "):]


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


@pytest.mark.parametrize("where, key, tp, meta, doc", ALL, ids=IDS)
def test_every_field_out_of_range_is_refused_naming_it(where, key, tp, meta, doc, tmp_path):
    bad = _out_of_range(tp, meta)
    if bad is None:
        assert tp is bool, f"{key}: no out-of-range value (NO_RANGE_OK: {NO_RANGE_OK})"
        return
    msg = _refusal(where, key, bad, tmp_path)
    assert "\n" not in msg and msg.startswith(tuple(f"{n}: expected " for n in _names(key))), msg
    assert "np." not in msg and "<" not in msg.split(", got ")[-1], msg


@pytest.mark.parametrize("where, key, tp, meta, doc", ALL, ids=IDS)
def test_every_field_of_the_wrong_type_is_refused_naming_it(where, key, tp, meta, doc, tmp_path):
    msg = _refusal(where, key, _wrong_type(tp), tmp_path)
    assert "\n" not in msg and msg.startswith(tuple(f"{n}: expected " for n in _names(key))), msg
