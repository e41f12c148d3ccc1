"""The heuristic search against the exhaustive grid on the default test trials (issue 3, section 3)."""

import default_trials as D
import numpy as np
import pytest

from obstacle_phase.phase import PhaseConfig, PhaseEstimator, run_stream
from obstacle_phase.phase.dtw import Band, make_work
from obstacle_phase.phase.search import OUT_LEN, SearchSpec, grid_search, make_scratch, pack_spec, unpack_spec


@pytest.fixture(scope="module")
def costs():
    """(heuristic cost, grid cost) per in-swing update, both on exactly the heuristic's inputs."""
    c = PhaseConfig()
    pairs = []
    for tr in D.test_trials():
        est = PhaseEstimator(reference_thigh_deg=tr.ref_thigh_deg, reference_knee_deg=tr.ref_knee_deg,
                             config=c)
        seen = {}
        orig = est._heuristic_search

        def spy(*args, _orig=orig, _seen=seen):
            _orig(*args)
            _seen["args"] = args

        est._heuristic_search = spy
        for t, y in zip(tr.t_s, tr.thigh_deg):
            o = est.update(t, y)
            args = seen.pop("args", None)
            if not o.onset or args is None:
                continue
            pb = args[0]
            out = np.zeros(OUT_LEN)
            # the grid without t_y offsets (one t_y: the aligned value)
            spec = pack_spec(SearchSpec(c.sy_min, c.sy_max, c.sy_prior_deg, c.sx_probe_samples, c.tie_iterations,
                                        False, 0.0, c.max_evaluations, c.sy_grid_step, c.sx_grid_step_samples, 1,
                                        Band(c.band_min_samples, c.band_fraction, c.warp_penalty_deg,
                                             est._cost_mode, est._norm)))
            grid_search(pb, spec, make_work(1, pb.rs.size), make_scratch(), out)
            pairs.append((o.cost, out[0]))
    return np.array(pairs)


def test_heuristic_finds_a_cost_within_1_percent_of_the_grid_on_the_default_trials(costs):
    h, g = costs[:, 0], costs[:, 1]
    assert len(h) > 500
    # the heuristic's continuous s_x and s_y can beat the grid's steps, never lose by more than its 1 % goal on
    # average; per update it is within 1 % of the grid or better for most (> 80 %) of the updates
    assert h.mean() <= 1.01 * g.mean()
    assert np.median(h / np.maximum(g, 1e-12)) <= 1.01
    assert np.mean(h <= 1.01 * g + 1e-9) > 0.8


def test_heuristic_progress_is_as_accurate_as_the_grid():
    trials = D.test_trials()[:6]
    err = {}
    for search in ("heuristic", "grid"):
        cfg = PhaseConfig(search=search)
        e = [run_stream(PhaseEstimator(reference_thigh_deg=tr.ref_thigh_deg, reference_knee_deg=tr.ref_knee_deg,
                                       config=cfg), tr.t_s, tr.thigh_deg)["progress"] - tr.progress
             for tr in trials]
        err[search] = float(np.sqrt(np.mean(np.concatenate(e) ** 2)))
    assert err["heuristic"] <= err["grid"] + 0.001


def test_a_packed_spec_unpacks_to_the_same_fields():
    spec = SearchSpec(0.8, 1.25, 1.0, 4.0, 1, True, 3.0, 80, 0.025, 2.0, 7, Band(2.0, 0.05, 1.0, 2, 0))
    assert unpack_spec(pack_spec(spec)) == spec
