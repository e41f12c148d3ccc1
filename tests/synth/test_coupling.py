"""The two crossing swings coupled (``synth.coupling``): the draws, the within-recording / within-height
correlations and the realism rows."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from obstacle_phase.config import DataConfig
from obstacle_phase.synth.config import CouplingConfig, SolveConfig, SynthConfig
from obstacle_phase.synth.coupling import PAIRS, coupling_rows, synthetic_pairs, within_correlations
from obstacle_phase.synth.generator import _coupled_z


def test_the_coupled_draws_keep_unit_variance_and_carry_the_lead_thigh_draw():
    rng = np.random.default_rng(3)
    c = CouplingConfig()
    z = [_coupled_z({"trail": rng.standard_normal(3), "lead": rng.standard_normal(3)}, c) for _ in range(20000)]
    lead = np.array([d["lead"] for d in z])
    trail = np.array([d["trail"] for d in z])
    # the factor (lead thigh) and the timing draws untouched, every coupled draw of unit SD
    assert np.allclose([lead[:, 1].std(), lead[:, 0].std(), trail[:, 0].std(), trail[:, 1].std()], 1.0, atol=0.02)
    for x, w in ((lead[:, 0], c.lead_knee_on_lead_thigh), (trail[:, 0], c.trail_knee_on_lead_thigh),
                 (trail[:, 1], c.trail_thigh_on_lead_thigh)):
        assert np.corrcoef(x, lead[:, 1])[0, 1] == pytest.approx(w, abs=0.02)
    assert abs(np.corrcoef(trail[:, 2], lead[:, 1])[0, 1]) < 0.03


def test_without_weights_the_draws_are_left_as_drawn():
    z = {"trail": np.array([0.1, -0.2, 0.3]), "lead": np.array([1.0, 2.0, 3.0])}
    out = _coupled_z(z, CouplingConfig(0.0, 0.0, 0.0))
    assert out is z


def test_within_recording_correlations_remove_what_differs_between_recordings():
    rng = np.random.default_rng(0)
    rows = []
    for k, level in enumerate((0.0, 30.0, 60.0)):  # recordings differ in every peak together
        for _ in range(40):
            rows.append({"test": f"T{k}", "lead_thigh_peak_deg": level + rng.normal(),
                         "lead_knee_peak_deg": level + rng.normal(), "thigh_peak_deg": level + rng.normal(),
                         "knee_peak_deg": level + rng.normal()})
    df = pd.DataFrame(rows)
    pooled = np.corrcoef(df.lead_thigh_peak_deg, df.knee_peak_deg)[0, 1]
    assert pooled > 0.9 and abs(within_correlations(df, "test")[PAIRS[1]]) < 0.2


@pytest.fixture(scope="module")
def synth_peaks():
    # the coupling of the drawn gains, on the drawn curves (the solve off: 60 solved trials would cost ~2 min
    # of CPU; the solved data's coupling is measured by the realism rows)
    subjects = DataConfig().subjects
    drawn = SynthConfig(solve=SolveConfig(enabled=False))
    return (synthetic_pairs(drawn, subjects, 0, 30),
            synthetic_pairs(dataclasses.replace(drawn, coupling=CouplingConfig(0.0, 0.0, 0.0)), subjects, 0, 30))


def test_the_default_coupling_ties_the_trailing_knee_to_the_lead_swing_and_none_leaves_it_free(synth_peaks):
    coupled, free = (within_correlations(p, "obstacle_height_mm") for p in synth_peaks)
    # real calibration recordings: lead thigh -> trailing knee 0.84, lead knee -> trailing knee 0.76
    assert coupled[("lead_thigh_peak_deg", "knee_peak_deg")] > 0.65
    assert coupled[("lead_knee_peak_deg", "knee_peak_deg")] > 0.5
    assert free[("lead_thigh_peak_deg", "knee_peak_deg")] < 0.4


def test_coupling_rows_hold_within_the_tolerance_and_keep_the_held_out_recordings_apart(synth_peaks):
    synth = synth_peaks[0]
    rng = np.random.default_rng(1)
    rows = []
    for split, test in (("train", "T6"), ("train", "T7"), ("test", "T9")):
        f = rng.standard_normal(30)
        rows += [{"split": split, "test": test, "lead_thigh_peak_deg": a, "lead_knee_peak_deg": a + 0.3 * b,
                  "thigh_peak_deg": c, "knee_peak_deg": a + 0.5 * d}
                 for a, b, c, d in zip(f, rng.standard_normal(30), rng.standard_normal(30), rng.standard_normal(30),
                                       strict=True)]
    t = coupling_rows(pd.DataFrame(rows), synth, ["T6", "T7"], ["T9"])
    assert len(t) == 8 and set(t.subjects) == {"awinda T6, T7 (calibration)", "awinda T9 (held out)"}
    assert (t.holds == ((t.synthetic - t.real).abs() <= 0.15)).all()
    assert np.allclose(t.value, t.synthetic - t.real)
