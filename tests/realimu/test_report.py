"""The Awinda whole-system headline: a network row holds only when it is as good as the paper AND beats the mean
trajectory of the train pairs beside it (the same rule as the synthetic prediction rows)."""

import pandas as pd
import pytest

from obstacle_phase.config import PaperConfig
from obstacle_phase.realimu.report import headline
from obstacle_phase.sim.headline import awinda_system_rows


def _tables(net_pct, mean_pct, net_r, mean_r):
    angle = pd.DataFrame([{"joint": j, "nrmse_pct_mean": net_pct, "nrmse_pct_sd": 0.1, "mean_traj_nrmse_pct": mean_pct,
                           "ratio_to_mean": net_pct / mean_pct, "ratio_adjusted": 1.0, "ratio_raw": 1.0,
                           "r_mean": net_r, "r_sd": 0.01, "mean_traj_r": mean_r, "n_test_pairs": 20, "n_seeds": 2}
                          for j in ("knee", "thigh")])
    rate = pd.DataFrame([{"rate_hz": hz, "reference": "network", "method": "estimator", "accuracy": 1.0,
                          "progress_rmse": 0.02} for hz in (25.0, 40.0)])
    noise = pd.DataFrame([{"method": "estimator", "reference": "network", "sigma_deg": s, "progress_rmse": 0.02}
                          for s in (0.05, 3.0)])
    trigger = pd.DataFrame([{"test": "all", "crossings": 10, "entered": 9, "missed": 1, "level_strides": 30,
                             "false_entries": 0}])
    return angle, rate, noise, trigger


def _row(df, start):
    (i,) = [k for k, c in enumerate(df["claim"]) if c.startswith(start)]
    return df.iloc[i]


@pytest.mark.parametrize("mean_pct, mean_r, holds", [(8.0, 0.990, True), (5.0, 0.999, False)])
def test_a_network_row_holds_only_when_it_also_beats_the_mean_trajectory(mean_pct, mean_r, holds):
    # the network is better than the paper in both cases (5.0 % <= 6.78 %, r 0.995 >= 0.985); with a mean
    # trajectory that is as good (5.0 %, r 0.999) it holds nothing
    df = headline(*_tables(5.0, mean_pct, 0.995, mean_r), PaperConfig(), tests="9-10")
    knee = _row(df, "knee normalised RMSE (network)")
    assert bool(knee["holds"]) is holds and knee["baseline_value"] == mean_pct
    assert ("does NOT beat" in knee["detail"]) is (not holds)
    r = _row(df, "knee Pearson r (network)")
    assert bool(r["holds"]) is holds and r["baseline_value"] == mean_r
    # the main table's Awinda rows carry the same verdict and baseline
    rows = {row["claim"].split(": ", 1)[1]: row for row in awinda_system_rows(df)}
    assert rows["knee normalised RMSE (network)"]["holds"] is holds
    assert rows["knee Pearson r (network)"]["baseline_value"] == mean_r
