"""The genetic search: operators, fitness terms, checkpoint/resume, and thread-count independence."""

import numpy as np
import pandas as pd
import pytest
from model_toy import toy_dataset

from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import from_dataset
from obstacle_phase.model.genome import gene_bounds
from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.search.config import GAConfig
from obstacle_phase.search.fitness import SearchContext, stream_of_trial
from obstacle_phase.search.ga import next_population, rank_order, run_search, select_parents

MC = ModelConfig(widths=[8, 16], out_queries=[1, 2])


def tiny_ctx(seed=0, **ga):
    """A tiny but complete search: every operator runs (elite, crossover and mutation children)."""
    trials = from_dataset(toy_dataset(16, seed=1), "train")
    ga_cfg = GAConfig(**{"population": 5, "elites": 1, "generations": 3, "crossover_fraction": 0.5, **ga})
    return SearchContext(trials, ga_cfg, MC, TrainConfig(max_epochs=12, patience_epochs=4), PhaseConfig(), seed)


def test_next_generation_has_elites_crossover_and_mutation_children_in_bounds():
    ga = GAConfig(population=20, elites=3, crossover_fraction=0.8, mutation_rate=0.1)
    bounds = gene_bounds(ModelConfig())
    rng = np.random.default_rng(0)
    pop = rng.integers(bounds[:, 0], bounds[:, 1] + 1, size=(20, len(bounds)))
    fit = rng.random(20)
    new, source = next_population(pop, fit, ga, bounds, np.random.default_rng(1))
    assert new.shape == pop.shape
    assert source[:3].tolist() == rank_order(fit)[:3].tolist() and np.all(source[3:] == -1)
    assert np.array_equal(new[:3], pop[rank_order(fit)[:3]])
    assert np.all((new >= bounds[:, 0]) & (new <= bounds[:, 1]))
    # 14 scattered-crossover children: every gene comes from some member of the population
    for child in new[3:17]:
        assert all(child[j] in pop[:, j] for j in range(len(bounds)))


def test_selection_favours_fitter_candidates():
    fit = np.arange(20, dtype=float)  # 0 is best
    counts = np.bincount(np.concatenate([select_parents(fit, 31, np.random.default_rng(s)) for s in range(50)]),
                         minlength=20)
    assert counts[:5].sum() > counts[-5:].sum() * 1.5
    assert counts.sum() == 31 * 50


def test_stream_of_trial_spans_the_pre_window_and_the_swing():
    pre = np.linspace(-5.0, -10.0, 20)
    thigh = np.linspace(-10.0, 30.0, 100)
    t, y = stream_of_trial(pre, thigh, 1.0, 0.2, 150.0)
    assert t[0] == pytest.approx(-0.2) and t[-1] == pytest.approx(1.0, abs=1 / 150)
    assert np.allclose(np.diff(t), 1 / 150)
    assert y[np.argmin(np.abs(t))] == pytest.approx(-10.0, abs=0.1)


@pytest.fixture(scope="module")
def uninterrupted():
    return run_search(tiny_ctx(), threads=1)


def test_fitness_is_the_weighted_sum_of_the_terms_kept_for_every_candidate(uninterrupted):
    h = uninterrupted.history
    assert len(h) == 5 * 3 and h.generation.tolist() == sorted(h.generation.tolist())
    ga = tiny_ctx().ga
    assert np.allclose(h.fitness, ga.w_progress * h.progress_rmse_pct + ga.w_angle * h.angle_rmse_deg
                       + ga.w_time * h.inference_cost_ms)
    assert np.all(np.isfinite(h[["progress_rmse_pct", "angle_rmse_deg", "inference_cost_ms"]].to_numpy()))
    assert (h.progress_rmse_pct > 0).all() and (h.angle_rmse_deg > 0).all()
    # elitism: the best fitness never gets worse from one generation to the next
    best = h.groupby("generation").fitness.min().to_numpy()
    assert np.all(np.diff(best) <= 0)
    assert uninterrupted.best_row["fitness"] == pytest.approx(h[h.generation == 2].fitness.min())


def test_changing_a_weight_changes_the_ranking_input(uninterrupted):
    ctx = tiny_ctx(generations=1, w_time=0.0)
    h = run_search(ctx, threads=1).history
    first = uninterrupted.history[uninterrupted.history.generation == 0]
    assert np.allclose(h.fitness, first.progress_rmse_pct + first.angle_rmse_deg)


def test_interrupted_search_resumes_and_ends_like_an_uninterrupted_one(uninterrupted, tmp_path):
    class Killed(Exception):
        pass

    def kill_after_first(g):
        if g == 0:
            raise Killed

    with pytest.raises(Killed):
        run_search(tiny_ctx(), threads=1, checkpoint_dir=tmp_path, on_generation=kill_after_first)
    assert (tmp_path / "state.json").exists()
    resumed = run_search(tiny_ctx(), threads=1, checkpoint_dir=tmp_path)
    assert resumed.resumed_from_generation == 1
    pd.testing.assert_frame_equal(resumed.history, uninterrupted.history)
    assert np.array_equal(resumed.best_vector, uninterrupted.best_vector)


def test_checkpoint_of_another_seed_is_not_resumed(tmp_path):
    run_search(tiny_ctx(seed=0, generations=1), threads=1, checkpoint_dir=tmp_path)
    other = run_search(tiny_ctx(seed=1, generations=1), threads=1, checkpoint_dir=tmp_path)
    assert other.resumed_from_generation == 0


def test_same_seed_gives_the_same_csv_on_one_and_two_processes(uninterrupted, tmp_path):
    two = run_search(tiny_ctx(), threads=2)
    a, b = tmp_path / "one.csv", tmp_path / "two.csv"
    uninterrupted.history.to_csv(a, index=False)
    two.history.to_csv(b, index=False)
    assert a.read_text() == b.read_text()
    assert np.array_equal(two.best_vector, uninterrupted.best_vector)


def test_search_killed_mid_run_resumes_from_its_checkpoint(uninterrupted, tmp_path):
    """A real SIGKILL (no cleanup runs) after the first generation's checkpoint, then a resumed run."""
    import json
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    script = (
        "from test_ga import tiny_ctx\n"
        "from obstacle_phase.search.ga import run_search\n"
        "import time\n"
        f"run_search(tiny_ctx(), threads=1, checkpoint_dir={str(tmp_path)!r}, on_generation=lambda g: time.sleep(600))\n"
    )
    # the child imports this test module and the toy dataset (tests/model) as the test session does
    helpers = [str(Path(__file__).parent), str(Path(__file__).parents[1] / "model")]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(helpers + [os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.Popen([sys.executable, "-c", script], env=env)
    state = tmp_path / "state.json"
    try:
        deadline = time.time() + 300  # generous: the machine may be shared
        while not state.exists() and time.time() < deadline and proc.poll() is None:
            time.sleep(0.2)
        assert state.exists(), "the first generation's checkpoint never appeared"
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    assert {r["generation"] for r in json.loads(state.read_text())["rows"]} == {0}
    resumed = run_search(tiny_ctx(), threads=1, checkpoint_dir=tmp_path)
    assert resumed.resumed_from_generation == 1
    pd.testing.assert_frame_equal(resumed.history, uninterrupted.history)


def test_search_on_a_dataset_too_small_to_split_is_a_one_line_data_error():
    from obstacle_phase.errors import DataError
    from obstacle_phase.search.stage import search_dataset

    ds = toy_dataset(4, seed=0)
    ds.split[:] = "test"
    ds.split[0] = "train"
    with pytest.raises(DataError, match=r"1 training trial\(s\) is too few to split") as exc:
        search_dataset(ds, tiny_ctx().ga, MC, TrainConfig(max_epochs=2), PhaseConfig(), 0, 0.2)
    assert "\n" not in str(exc.value)


def test_a_longer_search_continues_a_shorter_ones_checkpoint(uninterrupted, tmp_path):
    run_search(tiny_ctx(generations=2), threads=1, checkpoint_dir=tmp_path)
    longer = run_search(tiny_ctx(generations=3), threads=1, checkpoint_dir=tmp_path)
    assert longer.resumed_from_generation == 2
    pd.testing.assert_frame_equal(longer.history, uninterrupted.history)
    shorter = run_search(tiny_ctx(generations=1), threads=1, checkpoint_dir=tmp_path)
    assert shorter.resumed_from_generation == 1
    pd.testing.assert_frame_equal(shorter.history, uninterrupted.history[uninterrupted.history.generation == 0])


def test_checkpoint_fingerprint_covers_the_code(monkeypatch):
    import obstacle_phase.search.ga as ga_mod

    ctx = tiny_ctx()
    before = ga_mod.fingerprint(ctx)
    monkeypatch.setattr(ga_mod, "_code_digest", lambda: "edited")
    assert ga_mod.fingerprint(ctx) != before
