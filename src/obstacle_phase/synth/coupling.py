"""The coupling of the two crossing swings: real lead -> trail pairs against the synthetic trials.

Real: the Awinda laps' lead -> trail pairs (:func:`obstacle_phase.realimu.sessions.pairs_table`), the
calibration recordings (``awinda.train_tests``, the only ones the generator's coupling weights were chosen on)
and the held-out ones (``awinda.test_tests``, reported apart). Within a recording the obstacle is the same, so the
correlations between the lead thigh / knee peaks and the trailing thigh / knee peaks are taken within each
recording (peaks less their recording's mean). Synthetic: the same peaks of the generator's crossing swings, within
an obstacle height (residuals of a straight-line fit on the height). A row holds when the synthetic correlation
is within :data:`CORRELATION_TOL` of the real one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

#: (lead peak, trailing peak) pairs compared
PAIRS = (("lead_thigh_peak_deg", "thigh_peak_deg"), ("lead_thigh_peak_deg", "knee_peak_deg"),
         ("lead_knee_peak_deg", "thigh_peak_deg"), ("lead_knee_peak_deg", "knee_peak_deg"))
PEAKS = ("lead_thigh_peak_deg", "lead_knee_peak_deg", "thigh_peak_deg", "knee_peak_deg")
CORRELATION_TOL = 0.15
COUPLING_HEIGHT_MM = 0
POPULATION = ("Awinda laps (awinda-obstacle-laps) lead -> trail pairs, one subject, IMU thigh and knee peaks; "
              "correlation within a recording (real) / within an obstacle height (synthetic)")


def _label(col: str) -> str:
    return {"lead_thigh_peak_deg": "lead thigh", "lead_knee_peak_deg": "lead knee",
            "thigh_peak_deg": "trailing thigh", "knee_peak_deg": "trailing knee"}[col]


def real_pairs(root, awinda_cfg) -> pd.DataFrame:
    """Every lead -> trail pair of the configured recordings (Test folders) (:data:`PEAKS`, ``test``, ``split`` train/test)."""
    from obstacle_phase.realimu.sessions import load_session, pairs_table

    tables = []
    for split, tests in (("train", awinda_cfg.train_tests), ("test", awinda_cfg.test_tests)):
        for test in tests:
            pairs, _ = pairs_table(load_session(root, test, awinda_cfg), awinda_cfg, split)
            tables.append(pairs)
    return pd.concat(tables, ignore_index=True)


def _pair_peaks(job) -> dict:
    """One trial's crossing peaks (a worker's job of :func:`synthetic_pairs`)."""
    from obstacle_phase.synth.draws import clearing_sim

    s, cfg, seed, i = job
    from obstacle_phase.synth.validation import peaks_of

    return peaks_of(clearing_sim(s, cfg, seed, "synth", str(s.id), i))


def synthetic_pairs(cfg, subjects: Sequence, seed: int, n_per_subject: int, workers: int = 1) -> pd.DataFrame:
    """The crossing swings' peaks of ``n_per_subject`` synthetic trials per subject (:data:`PEAKS`,
    ``obstacle_height_mm``); drawn as the dataset draws them (``stage_rng(seed, "synth", subject, index)``, the
    clearance solve as configured, a refused draw drawn again), in ``workers`` processes."""
    from obstacle_phase.synth.draws import map_draws

    jobs = [(s, cfg, seed, i) for s in subjects for i in range(n_per_subject)]
    return pd.DataFrame(map_draws(_pair_peaks, jobs, workers))


def within_correlations(peaks: pd.DataFrame, by: str) -> dict[tuple[str, str], float]:
    """Correlation of each of :data:`PAIRS` after removing ``by``: a recording's mean (``by`` = ``test``) or a
    straight-line fit on the obstacle height (``by`` = ``obstacle_height_mm``)."""
    x = peaks[list(PEAKS)].to_numpy(float)
    if by == "obstacle_height_mm":
        a = np.c_[np.ones(len(peaks)), peaks[by].to_numpy(float)]
        x = x - a @ np.linalg.lstsq(a, x, rcond=None)[0]
    else:
        x = x - peaks.groupby(by)[list(PEAKS)].transform("mean").to_numpy(float)
    c = np.corrcoef(x.T)
    return {(a_, b_): float(c[PEAKS.index(a_), PEAKS.index(b_)]) for a_, b_ in PAIRS}


def coupling_rows(real: pd.DataFrame, synth: pd.DataFrame, train_tests: Sequence[str],
                  test_tests: Sequence[str]) -> pd.DataFrame:
    """Realism rows (:data:`obstacle_phase.synth.validation.TABLE_COLUMNS`), one per pair and real group."""
    from obstacle_phase.synth.validation import TABLE_COLUMNS

    syn = within_correlations(synth, "obstacle_height_mm")
    rows = []
    for split, tests, name in (("train", train_tests, "calibration"), ("test", test_tests, "held out")):
        g = real[real["split"] == split]
        if len(g) < 3:
            continue
        rc = within_correlations(g, "test")
        for pair in PAIRS:
            diff = syn[pair] - rc[pair]
            rows.append({"height_mm": COUPLING_HEIGHT_MM, "role": "coupling",
                         "subjects": f"awinda {', '.join(tests)} ({name})",
                         "joint": f"{_label(pair[0])} -> {_label(pair[1])}", "measure": "peak_correlation",
                         "real": rc[pair], "synthetic": syn[pair], "value": diff,
                         "target": f"|synthetic - real| <= {CORRELATION_TOL:g}",
                         "holds": bool(abs(diff) <= CORRELATION_TOL), "n_real": len(g), "n_synthetic": len(synth),
                         "real_population": POPULATION})
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)
