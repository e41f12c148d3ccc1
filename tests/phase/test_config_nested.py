"""The tracker's and the onset detector's settings are the nested sections ``phase.tracker.*`` and
``phase.onset.*``; the flat names of earlier versions (``phase.tracker_quantile``, ``phase.onset_rise_deg``)
are refused with one line naming the new one."""

import pytest

from obstacle_phase.config import compose_config, default_group_yaml
from obstacle_phase.config_base import from_dict
from obstacle_phase.errors import ConfigError
from obstacle_phase.phase.config import PhaseConfig, TrackerConfig


def test_the_tracker_section_is_nested_and_overridable():
    cfg = compose_config(["phase.tracker.quantile=0.4", "phase.tracker.rate_points=5", "phase.onset.rise_deg=0.3"])
    assert cfg.phase.tracker.quantile == 0.4 and cfg.phase.tracker.rate_points == 5
    assert cfg.phase.onset.rise_deg == 0.3
    assert PhaseConfig().tracker == TrackerConfig()
    assert "tracker:\n  # expected swing duration" in default_group_yaml("phase")


@pytest.mark.parametrize("old, new", [("tracker_quantile", "phase.tracker.quantile"),
                                      ("tracker_amplitude_tails", "phase.tracker.amplitude_tails"),
                                      ("onset_rise_deg", "phase.onset.rise_deg")])
def test_an_old_flat_name_is_refused_naming_the_new_one(old, new):
    msg = f"phase.{old}: renamed to {new}"
    with pytest.raises(ConfigError, match=msg.replace(".", r"\.")):
        compose_config([f"phase.{old}=0.4"])
    with pytest.raises(ConfigError, match=msg.replace(".", r"\.")):
        from_dict(PhaseConfig, {old: 0.4})


def test_a_bad_tracker_value_names_its_nested_field():
    with pytest.raises(ConfigError, match=r"phase\.tracker\.quantile"):
        compose_config(["phase.tracker.quantile=1.5"])
