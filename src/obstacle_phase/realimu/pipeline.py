"""The real-IMU run as library calls (rules in workflow/rules/awinda.smk): sessions -> pairs -> dataset -> GA
(small budget, train tests only) -> networks -> held-out tables."""

from __future__ import annotations

import pandas as pd

from obstacle_phase.realimu.sessions import load_session, pairs_table


def session_tables(root, test: str, split: str, cfg) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """``(angles, pairs, level)`` of one test."""
    a = load_session(root, test, cfg)
    p, lv = pairs_table(a, cfg, split)
    return a, p, lv


def ga_config(cfg, ga_cfg):
    from dataclasses import replace

    return replace(ga_cfg, population=int(cfg.ga_population), generations=int(cfg.ga_generations),
                   elites=min(int(ga_cfg.elites), int(cfg.ga_population) - 1), stream_rate_hz=40.0)


def train_models(ds, genome, model_cfg, train_cfg, seed: int, n_seeds: int):
    from obstacle_phase.model.data import from_dataset
    from obstacle_phase.model.stages import train_final

    train = from_dataset(ds, "train", where="awinda dataset")
    return [train_final(train, genome, model_cfg, train_cfg, seed, s) for s in range(n_seeds)]


def predictions(test, predictors) -> dict:
    from obstacle_phase.model.stages import predict_test

    return predict_test(test, predictors, list(range(len(predictors))))


def read_sessions(paths: list[str]) -> dict[str, pd.DataFrame]:
    out = {}
    for p in paths:
        a = pd.read_parquet(p)
        out[str(a["test"].iloc[0])] = a
    return out


def _side(sessions_path, pairs_path, level_path=None):
    a = pd.read_parquet(sessions_path)
    sessions = {str(k): g.reset_index(drop=True) for k, g in a.groupby("test", sort=False)}
    pairs = pd.read_csv(pairs_path, dtype={"test": str, "pair_id": str})
    level = pd.read_csv(level_path, dtype={"test": str}) if level_path else None
    return sessions, pairs, level


def train_dataset(sessions_path, pairs_path, cfg):
    """The train tests' dataset (every row ``split == "train"``)."""
    from obstacle_phase.realimu.dataset import build_dataset

    sessions, pairs, _ = _side(sessions_path, pairs_path)
    return build_dataset(sessions, pairs, cfg)[0]


def held_out(inp, cfg):
    """``(train, test, test_sessions, test_pairs, test_level)``: the test pairs' windows use the train tests'
    pre-swing window (:func:`obstacle_phase.realimu.dataset.pre_window_s`)."""
    from obstacle_phase.model.data import from_dataset
    from obstacle_phase.realimu.dataset import build_dataset

    tr_s, tr_p, _ = _side(inp.train_sessions, inp.train_pairs)
    te_s, te_p, te_l = _side(inp.test_sessions, inp.test_pairs, inp.test_level)
    ds, rows = build_dataset({**tr_s, **te_s}, pd.concat([tr_p, te_p], ignore_index=True), cfg)
    test_rows = rows[rows["split"] == "test"].reset_index(drop=True)
    return (from_dataset(ds, "train", where="awinda"), from_dataset(ds, "test", where="awinda"), te_s, test_rows,
            te_l)
