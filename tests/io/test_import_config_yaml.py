"""Import-config YAML (issue 12 item 12): a type error names the field; ``5e-2`` (a string to PyYAML) is a number."""

from __future__ import annotations

import pytest

from obstacle_phase.errors import RecordingError
from obstacle_phase.io.config import load_import_config


def test_scientific_notation_without_a_dot_is_a_number(tmp_path):
    f = tmp_path / "import.yaml"
    f.write_text("ahrs_gain: 5e-2\nimu_rate_hz: 4e1\n", encoding="utf-8")
    cfg = load_import_config(f)
    assert cfg.ahrs_gain == 0.05 and cfg.imu_rate_hz == 40.0


@pytest.mark.parametrize("text, field", [
    ("ahrs_init_s: [1, 2]\n", "ahrs_init_s"),
    ("gravity_mps2: heavy\n", "gravity_mps2"),
    ("ahrs_gain: true\n", "ahrs_gain"),
    ("trc_time_tolerance_frames: .nan\n", "trc_time_tolerance_frames"),
])
def test_a_wrong_type_names_the_file_and_the_field(tmp_path, text, field):
    f = tmp_path / "import.yaml"
    f.write_text(text, encoding="utf-8")
    with pytest.raises(RecordingError) as exc:
        load_import_config(f)
    assert str(exc.value).startswith(f"{f}: import.{field}: expected a finite number, got ")


def test_a_number_out_of_range_still_names_the_field(tmp_path):
    f = tmp_path / "import.yaml"
    f.write_text("ahrs_gain: 5e0\n", encoding="utf-8")
    with pytest.raises(RecordingError, match=r"import\.ahrs_gain: expected a finite number > 0 and < 1, got 5\.0"):
        load_import_config(f)
