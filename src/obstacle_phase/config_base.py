"""Functions shared by every stage's structured config. No Hydra import: the estimator's config uses this too.

A field is declared with its rules: ``name: float = param(0.05, doc="...", gt=0, le=1)`` (:func:`param`, a
``dataclasses.field`` whose metadata holds ``doc``, ``ge``/``gt``/``le``/``lt``, ``min_len``/``max_len`` of a
text and, for lists, ``min_items``/``max_items``; bounds of a list apply to each item). A string option is an
:class:`enum.StrEnum` (member names equal to their values, so that ``key=value`` overrides, YAML and plain
string comparisons keep working) and the field is annotated with it: its choices are the enum's values, in
one place (``in`` rules are derived from the annotation; a plain string of a valid value is turned into the
member). A section's ``__post_init__`` calls :func:`validate` (the one generic check: finite numbers, bounds,
choices, list sizes), then :func:`check` for the rules that relate two fields. Types are enforced by OmegaConf at compose time; the rules
when the composed config becomes objects (``OmegaConf.to_object``), which
:func:`obstacle_phase.config.compose_config` does, so a bad value fails at compose time with the field's full
name. The ``doc`` strings are written as comments into the generated ``conf/*/default.yaml``.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import math
import numbers
import types
import typing
from typing import Any, TypeVar

import numpy as np

from obstacle_phase.errors import ConfigError

_RULES = ("ge", "gt", "le", "lt", "in", "min_items", "max_items", "min_len", "max_len")
_MISSING: Any = dataclasses.MISSING


def param(default: Any = _MISSING, *, factory=None, doc: str = "", **rules: Any):
    """A config field with its documentation and rules (see the module docstring)."""
    unknown = set(rules) - set(_RULES)
    if unknown:
        raise TypeError(f"param: unknown rule(s) {sorted(unknown)}; expected some of {_RULES}")
    meta = {"doc": " ".join(doc.split()), **rules}
    if factory is not None:
        return dataclasses.field(default_factory=factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def plain(x: Any) -> Any:
    """``x`` with NumPy scalars and arrays as Python values and enum members as their values (so that messages
    never show ``np.float64(...)`` or ``<Method.estimator: ...>``)."""
    if isinstance(x, enum.Enum):
        return x.value
    if isinstance(x, dict):
        return {plain(k): plain(v) for k, v in x.items()}
    if hasattr(x, "tolist") and callable(x.tolist):
        return x.tolist()
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    return x


def expectation(meta: dict, is_list: bool = False) -> str:
    """The rules of a field in words, e.g. ``a finite number > 0 and <= 1``."""
    words = []
    for key, op in (("ge", ">="), ("gt", ">"), ("le", "<="), ("lt", "<")):
        if key in meta:
            words.append(f"{op} {meta[key]:g}" if isinstance(meta[key], float) else f"{op} {meta[key]}")
    item = ""
    if "in" in meta:
        item = "one of " + ", ".join(repr(c) for c in meta["in"])
    elif "min_len" in meta or "max_len" in meta:
        item = f"a text of {meta.get('min_len', 0)} to {meta.get('max_len', 'any number of')} characters"
    elif words:
        item = "a finite number " + " and ".join(words)
    if not is_list:
        return item or "a value"
    size = []
    if "min_items" in meta:
        size.append(f"at least {meta['min_items']}")
    if "max_items" in meta:
        size.append(f"at most {meta['max_items']}")
    text = "a list of " + (" and ".join(size) + " items" if size else "items")
    return text + (f", each {item}" if item else "")


def _item_ok(x: Any, meta: dict) -> bool:
    if "in" in meta:
        return x in meta["in"]
    if "min_len" in meta or "max_len" in meta:
        return isinstance(x, str) and meta.get("min_len", 0) <= len(x) <= meta.get("max_len", len(x))
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        return not any(k in meta for k in ("ge", "gt", "le", "lt"))
    if not math.isfinite(float(x)):
        return False
    return (("ge" not in meta or x >= meta["ge"]) and ("gt" not in meta or x > meta["gt"])
            and ("le" not in meta or x <= meta["le"]) and ("lt" not in meta or x < meta["lt"]))


@functools.cache
def field_types(cls: type) -> dict[str, Any]:
    """The resolved annotations of dataclass ``cls`` (``from __future__ import annotations`` leaves strings)."""
    try:
        return typing.get_type_hints(cls)
    except Exception:  # noqa: BLE001  # pragma: no cover - a forward ref we cannot resolve: no enum rules
        return {}


def option_enum(tp: Any) -> tuple[type[enum.Enum] | None, bool]:
    """``(Enum, is_list)`` when ``tp`` is an enum or a list of one, else ``(None, is_list)``."""
    is_list = typing.get_origin(tp) in (list, tuple)
    if is_list and typing.get_args(tp):
        tp = typing.get_args(tp)[0]
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        return tp, is_list
    return None, is_list


def rules_of(cls: type, f: dataclasses.Field) -> dict:
    """The field's rules, with ``in`` derived from its enum annotation."""
    choices, _ = option_enum(field_types(cls).get(f.name))
    if choices is None:
        return dict(f.metadata)
    return {**f.metadata, "in": tuple(m.value for m in choices)}


def _to_member(choices: type[enum.Enum], x: Any) -> Any:
    if isinstance(x, str) and not isinstance(x, choices) and x in choices._value2member_map_:
        return choices(x)
    return x


def validate(obj: Any, section: str) -> None:
    """Check every :func:`param` field of dataclass ``obj`` against its rules; :class:`ConfigError`
    ``"<section>.<field>: expected <rules>, got <value>"`` for the first that breaks one. A string option given
    as a plain string of a valid value becomes the enum member."""
    cls = type(obj)
    for f in dataclasses.fields(obj):
        meta = rules_of(cls, f)
        tp = field_types(cls).get(f.name)
        if not any(k in meta for k in _RULES) and tp not in (float, bool, int, str) and not _optional(tp):
            continue
        v = getattr(obj, f.name)
        choices, _ = option_enum(tp)
        if choices is not None:
            v = [_to_member(choices, x) for x in v] if isinstance(v, (list, tuple)) else _to_member(choices, v)
            setattr(obj, f.name, v)
        name = f"{section}.{f.name}" if section else f.name
        if v is None and _optional(tp):
            continue
        if not _type_ok(v, tp):
            raise ConfigError(f"{name}: expected {type_expectation(tp, meta)}, got {plain(v)!r}")
        if isinstance(v, (list, tuple)):
            n = len(v)
            ok = ("min_items" not in meta or n >= meta["min_items"]) and (
                "max_items" not in meta or n <= meta["max_items"])
            if not ok or not all(_item_ok(x, meta) for x in v):
                raise ConfigError(f"{name}: expected {expectation(meta, True)}, got {plain(v)!r}")
        elif not _item_ok(v, meta):
            raise ConfigError(f"{name}: expected {expectation(meta) if meta else 'a finite number'}, "
                              f"got {plain(v)!r}")


def _optional(tp: Any) -> bool:
    return typing.get_origin(tp) in (typing.Union, types.UnionType) and type(None) in typing.get_args(tp)


def _scalar_ok(x: Any, tp: Any) -> bool:
    if tp is bool:
        return isinstance(x, (bool, np.bool_))  # a NumPy bool counts (a flag computed with NumPy)
    if tp is int:
        return (isinstance(x, numbers.Integral) and not isinstance(x, bool)) or (
            isinstance(x, float) and x.is_integer())
    if tp is float:
        return isinstance(x, numbers.Real) and not isinstance(x, bool)
    if tp is str or (isinstance(tp, type) and issubclass(tp, enum.Enum)):
        return isinstance(x, str)
    return True


def _type_ok(v: Any, tp: Any) -> bool:
    """``v`` has the plain type annotation ``tp`` asks for (bool, int, float, str, an enum, a list of those,
    optional); other annotations (dicts, nested sections) are checked by their own rules."""
    if tp is None:
        return True
    args = [a for a in typing.get_args(tp) if a is not type(None)]
    if _optional(tp):
        return v is None or _type_ok(v, args[0])
    if typing.get_origin(tp) in (list, tuple):
        return isinstance(v, (list, tuple)) and all(_scalar_ok(x, args[0]) for x in v) if args else True
    return _scalar_ok(v, tp)


#: how a value of each plain type is named in a wrong-type message
_KINDS = {bool: "true or false", int: "an integer", float: "a finite number", str: "a text"}


def type_expectation(tp: Any, meta: dict) -> str:
    """What a value of annotation ``tp`` with rules ``meta`` must be, in words (for a wrong-type message)."""
    choices, is_list = option_enum(tp)
    if choices is not None:
        return expectation({**meta, "in": tuple(m.value for m in choices)}, is_list)
    args = [a for a in typing.get_args(tp) if a is not type(None)]
    optional = _optional(tp)
    item = args[0] if (is_list or optional) and args else tp
    kind = _KINDS.get(item, "a value")
    text = expectation(meta, is_list)
    if "a finite number" in text:
        text = text.replace("a finite number", kind)
    elif is_list:
        text += f", each {kind}" if "each" not in text else ""
    elif text == "a value":
        text = kind
    return text + (" or null" if optional else "")


def check(ok: bool, section: str, name: str, expected: str, got: Any) -> None:
    """Raise :class:`ConfigError` ``"<section>.<name>: expected <expected>, got <got!r>"`` unless ``ok``."""
    if not ok:
        raise ConfigError(f"{section}.{name}: expected {expected}, got {plain(got)!r}")


T = TypeVar("T")


def from_dict(cls: type[T], values: dict | None) -> T:
    """Build config dataclass ``cls`` from a plain dict (as a Snakemake rule's ``params`` carries it).

    Nested dataclass fields are built recursively; unknown keys raise :class:`ConfigError`. Range checks run
    through the class's ``__post_init__``.
    """
    if values is None:
        return cls()
    if isinstance(values, cls):
        return values
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(values) - set(names)
    for key in sorted(unknown):
        moved = renamed(cls, key)
        if moved:
            raise ConfigError(moved)
    if unknown:
        raise ConfigError(f"{cls.__name__}: unknown field(s) {sorted(unknown)}; expected some of {sorted(names)}")
    kwargs = {}
    hints = field_types(cls)
    for key, val in values.items():
        typ = hints.get(key)
        if dataclasses.is_dataclass(typ) and isinstance(val, dict):
            kwargs[key] = from_dict(typ, val)
        elif (
            isinstance(val, list)
            and getattr(typ, "__args__", None)
            and dataclasses.is_dataclass(typ.__args__[0])
        ):
            kwargs[key] = [from_dict(typ.__args__[0], v) if isinstance(v, dict) else v for v in val]
        else:
            kwargs[key] = val
    return cls(**kwargs)


def renamed(cls: type, key: str) -> str | None:
    """The one-line error for ``key``, a flat field name of an earlier version that section ``cls`` moved into
    a nested section (its ``RENAMED_PREFIXES``: ``{"phase.tracker_": "phase.tracker."}``, or whole names in
    ``RENAMED_FIELDS``), naming the new key; None when ``key`` is no such name."""
    for old, new in getattr(cls, "RENAMED_PREFIXES", {}).items():
        section, _, prefix = old.rpartition(".")
        if key.startswith(prefix) and len(key) > len(prefix):
            return f"{section}.{key}: renamed to {new}{key[len(prefix):]}"
    # whole names (``RENAMED_FIELDS``: ``{"synth.solve_enabled": "synth.solve.enabled"}``)
    for old, new in getattr(cls, "RENAMED_FIELDS", {}).items():
        section, _, name = old.rpartition(".")
        if key == name:
            return f"{section}.{key}: renamed to {new}"
    return None


def to_dict(obj: Any) -> dict:
    """A config dataclass as a plain, YAML/JSON-friendly dict (enum members as their values)."""
    return plain(dataclasses.asdict(obj))
