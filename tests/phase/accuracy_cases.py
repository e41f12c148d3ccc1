"""Progress errors of every method on the same clean 150 Hz streams of the default test trials.

One place for the streams, the references and the methods that ``test_accuracy.py`` scores and
``expected_accuracy.py`` writes into ``tests/data/expected_accuracy.csv``. True progress = elapsed share of the
segment (thigh minimum to knee minimum); errors are pooled over every update of the default test trials
(``obstacle_phase.pipeline.default_data()``), including the samples before onset, in share of the cycle.

Cases: ``exact`` (the reference is the true trajectory), ``pred`` (a prediction-shaped reference drawn from a
seeded generator within the issue's bounds: amplitude +-10 %, offset +-3 deg, end value +-4 deg, peak +-3 %),
``amp+`` / ``amp-`` (the rise +-10 %: METHOD section 6's worst case) and ``pred_noise1`` (``pred`` with 1 deg
of white noise on the thigh).
"""

from __future__ import annotations

import csv
from pathlib import Path

import default_trials as D
import numpy as np
import profiles as P

from obstacle_phase.phase import PhaseConfig, run_stream
from obstacle_phase.rng import stage_rng
from obstacle_phase.sim.experiments import make_method

TABLE = Path(__file__).resolve().parents[1] / "data" / "expected_accuracy.csv"
#: the project's estimators and the baselines they must beat (``sim.experiments.make_method`` names)
ESTIMATORS = ("estimator", "tracker")
BASELINES = ("time_based", "piecewise_linear", "phase_portrait")
#: case -> (reference perturbation, thigh noise sigma in deg)
CASES = {"exact": ("exact", 0.0), "pred": ("pred", 0.0), "amp+": ("amp+", 0.0), "amp-": ("amp-", 0.0),
         "pred_noise1": ("pred", 1.0)}
COLUMNS = ("method", "case", "rmse_pct", "p99_pct", "max_pct")


def errors(method: str, case: str, trials=None, config: PhaseConfig | None = None) -> np.ndarray:
    """Progress error (estimate - truth, share of the cycle) of ``method`` on ``case``, every update pooled.

    The references and the noise are drawn from one generator per case, so every method gets the same
    streams."""
    shape, sigma_deg = CASES[case]
    rng = stage_rng(0, "tests-phase-accuracy", shape, str(sigma_deg))
    cfg = config or PhaseConfig()
    errs = []
    for tr in trials or D.test_trials():
        ref = tr.ref_thigh_deg
        if shape == "amp+":
            ref = P.perturb_reference(ref, 0.1, 0.0, 0.0, 0.0)
        elif shape == "amp-":
            ref = P.perturb_reference(ref, -0.1, 0.0, 0.0, 0.0)
        elif shape == "pred":
            ref = P.perturb_reference(ref, *P.random_perturbation(rng))
        y = tr.thigh_deg + (rng.normal(0.0, sigma_deg, tr.t_s.size) if sigma_deg else 0.0)
        est = make_method(method, ref, tr.ref_knee_deg, phase_cfg=cfg,
                          mean_train_duration_s=D.mean_train_duration_s())
        errs.append(run_stream(est, tr.t_s, y)["progress"] - tr.progress)
    return np.concatenate(errs)


def rmse(e: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.asarray(e) ** 2)))


def scores(e: np.ndarray) -> dict[str, float]:
    """RMSE, 99th percentile and worst absolute error, in % of the cycle (rounded as the table holds them)."""
    a = np.abs(e)
    return {"rmse_pct": round(100 * rmse(e), 3), "p99_pct": round(100 * float(np.percentile(a, 99)), 3),
            "max_pct": round(100 * float(a.max()), 3)}


def read_table(path: Path = TABLE) -> dict[tuple[str, str], dict[str, float]]:
    """(method, case) -> the expected scores of the checked-in table."""
    with path.open(newline="", encoding="utf-8") as fh:
        return {(r["method"], r["case"]): {k: float(r[k]) for k in COLUMNS[2:]} for r in csv.DictReader(fh)}
