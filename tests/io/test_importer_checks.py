"""The importer's checks of what the user states about a trial, at their limits (a surviving mutant of
``_check_info``: docs/notes/mutation.md)."""

import pytest

from obstacle_phase.io.importer import TrialInfo, _check_info
from obstacle_phase.io.recording import RecordingError


@pytest.mark.parametrize("name", ["obstacle_height_mm", "obstacle_length_mm"])
@pytest.mark.parametrize("value", [0.0, -0.5, float("nan")])
def test_an_obstacle_size_of_zero_or_less_is_refused_naming_the_field(name, value):
    info = TrialInfo("S01", "t01", **{"obstacle_height_mm": 150.0, "obstacle_length_mm": 200.0,
                                      "obstacle_distance_mm": 0.0, name: value})
    with pytest.raises(RecordingError, match=rf"^trial t01: field {name}: expected a length > 0 mm"):
        _check_info(info, "trial t01")


def test_the_smallest_sizes_and_a_zero_distance_pass():
    _check_info(TrialInfo("S01", "t01", 1e-3, 1e-3, 0.0), "trial t01")
