"""The Awinda whole-system rows in the main headline (sim.headline.awinda_system_rows)."""

import numpy as np
import pandas as pd
import pytest

from obstacle_phase.errors import DataError
from obstacle_phase.sim.headline import AWINDA_SYSTEM_PREFIX, awinda_system_rows


def _awinda_table():
    rows = [
        ("knee normalised RMSE (network)", 6.78, 6.26, 0.62, "%", True),
        ("knee normalised RMSE (mean trajectory, no inputs)", np.nan, 7.43, 0.0, "%", np.nan),
        ("thigh normalised RMSE (network)", 8.71, 6.75, 0.03, "%", True),
        ("thigh normalised RMSE (mean trajectory, no inputs)", np.nan, 6.86, 0.0, "%", np.nan),
        ("best method, network reference, 40 Hz: progress RMSE <= 4 %", 4, 4.18, np.nan, "%", False),
        ("knee Pearson r (network)", 0.985, 0.987, 0.001, "", True),
    ]
    df = pd.DataFrame(rows, columns=["claim", "paper_value", "project_value", "project_sd", "unit", "holds"])
    df["source"] = "awinda Test 9+Test 10"
    df["detail"] = "x"
    # as read back from the CSV: booleans and blanks
    return pd.read_csv(pd.io.common.StringIO(df.to_csv(index=False)))


def test_every_row_is_carried_prefixed_with_its_verdict():
    rows = awinda_system_rows(_awinda_table())
    assert len(rows) == 6
    assert all(r["claim"].startswith(AWINDA_SYSTEM_PREFIX) for r in rows)
    assert [r["holds"] for r in rows] == [True, None, True, None, False, True]
    assert [r["unit"] for r in rows] == ["%", "%", "%", "%", "%", ""]


def test_a_network_rmse_row_carries_the_mean_trajectory_of_its_joint():
    rows = {r["claim"][len(AWINDA_SYSTEM_PREFIX):]: r for r in awinda_system_rows(_awinda_table())}
    assert rows["knee normalised RMSE (network)"]["baseline_value"] == pytest.approx(7.43)
    assert rows["thigh normalised RMSE (network)"]["baseline_value"] == pytest.approx(6.86)
    assert "baseline_value" not in rows["best method, network reference, 40 Hz: progress RMSE <= 4 %"]


def test_no_table_adds_no_rows_and_a_wrong_table_is_one_line():
    assert awinda_system_rows(None) == []
    with pytest.raises(DataError, match="column"):
        awinda_system_rows(pd.DataFrame({"claim": ["x"]}))
