"""The generic validator on annotations the schema does not use yet (optional fields, tuples of options): the
mutants of ``config_base`` that the schema walk cannot see (docs/notes/mutation.md)."""

from __future__ import annotations

import dataclasses

import pytest

from obstacle_phase.config_base import ConfigError, option_enum, param, validate
from obstacle_phase.phase.config import LocalCost


@dataclasses.dataclass
class _Optional:
    n: int | None = param(None, doc="an optional count", ge=1, le=10)

    def __post_init__(self):
        validate(self, "opt")


def test_an_optional_field_takes_none_or_a_value_of_its_type_within_its_bounds():
    assert _Optional().n is None and _Optional(3).n == 3
    with pytest.raises(ConfigError, match=r"^opt\.n: expected an integer"):
        _Optional("abc")
    with pytest.raises(ConfigError, match=r"^opt\.n: expected a finite number >= 1 and <= 10, got 11$"):
        _Optional(11)


def test_a_tuple_of_options_is_a_list_of_that_enum():
    assert option_enum(tuple[LocalCost, ...]) == (LocalCost, True)
    assert option_enum(list[LocalCost]) == (LocalCost, True)
    assert option_enum(LocalCost) == (LocalCost, False)
    assert option_enum(int) == (None, False)


def test_a_wrong_type_message_keeps_the_fields_own_rules():
    from obstacle_phase.config_base import type_expectation

    assert type_expectation(str, {"min_len": 1, "max_len": 64}) == "a text of 1 to 64 characters"
    assert type_expectation(bool, {}) == "true or false"
    assert type_expectation(int, {"ge": 1, "le": 10}) == "an integer >= 1 and <= 10"
    assert type_expectation(int | None, {"ge": 1}) == "an integer >= 1 or null"
