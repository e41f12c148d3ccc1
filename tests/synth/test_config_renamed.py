"""The solve's and the coupling's settings are the nested sections ``synth.solve.*`` and ``synth.coupling.*``;
a flat name (``synth.solve_enabled``, ``synth.coupling_lead_knee_on_lead_thigh``, or the bare field name
``synth.lead_knee_on_lead_thigh``) is refused with one line naming the nested one, from the command line
and from a config file alike."""

import pytest

from obstacle_phase.config import compose_config
from obstacle_phase.config_base import from_dict
from obstacle_phase.errors import ConfigError
from obstacle_phase.synth.config import SynthConfig


@pytest.mark.parametrize("old, new", [("solve_enabled", "synth.solve.enabled"),
                                      ("solve_grid_step", "synth.solve.grid_step"),
                                      ("coupling_lead_knee_on_lead_thigh", "synth.coupling.lead_knee_on_lead_thigh"),
                                      ("trail_knee_on_lead_thigh", "synth.coupling.trail_knee_on_lead_thigh"),
                                      ("toe_clearance_min_mm", "synth.solve.toe_clearance_min_mm")])
def test_a_flat_name_is_refused_in_one_line_naming_the_nested_one(old, new):
    msg = f"synth.{old}: renamed to {new}"
    with pytest.raises(ConfigError) as err:
        compose_config([f"synth.{old}=1"])
    assert str(err.value) == msg
    with pytest.raises(ConfigError) as err:
        from_dict(SynthConfig, {old: 1})
    assert str(err.value) == msg


def test_the_nested_names_still_work_and_an_unknown_name_is_not_called_renamed():
    cfg = compose_config(["synth.solve.grid_step=4", "synth.coupling.trail_knee_on_lead_thigh=0.5"])
    assert cfg.synth.solve.grid_step == 4 and cfg.synth.coupling.trail_knee_on_lead_thigh == 0.5
    with pytest.raises(ConfigError) as err:
        from_dict(SynthConfig, {"solve_nonsense": 1})
    assert "renamed" not in str(err.value) and "solve_nonsense" in str(err.value)
