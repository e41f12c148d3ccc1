"""The crossing side view: every trial's foot paths in the obstacle's frame, the inside flag, the figure."""

import dataclasses

import numpy as np

from obstacle_phase.config import DataConfig
from obstacle_phase.synth.config import SolveConfig, SynthConfig
from obstacle_phase.synth.side_view import plot_side_view, side_view_paths


def test_paths_are_in_the_obstacle_frame_and_flag_a_foot_inside_the_box(tmp_path):
    cfg = dataclasses.replace(SynthConfig(), trials_per_subject=2, solve=SolveConfig(enabled=False))
    paths = side_view_paths(cfg, DataConfig().subjects[1:], seed=0)
    assert [p["role"] for p in paths] == ["leading", "trailing"] * 2
    for p in paths:
        x0, x1, h = p["box"]
        assert x0 == 0.0 and 140.0 <= x1 <= 270.0 and 150.0 <= h <= 300.0
        # every swing starts behind the near edge and ends past the far one
        assert p["toe"][0, 0] < 0.0 < x1 < p["heel"][-1, 0]
        assert p["inside"] == (p["distance_mm"] < 0.0)
    # the solve keeps every foot point out of the box where the drawn curves put some inside
    solved = side_view_paths(dataclasses.replace(cfg, solve=SolveConfig(enabled=True)), DataConfig().subjects[1:],
                             seed=0)
    assert any(p["inside"] for p in paths) and not any(p["inside"] for p in solved)
    cap = plot_side_view(paths, [], tmp_path / "side.png")
    assert "not a paper figure" in cap and (tmp_path / "side.png").stat().st_size > 20_000
    assert np.isfinite([p["distance_mm"] for p in paths]).all()
