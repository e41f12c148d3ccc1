"""Each rule's params are exactly the config fields its script reads (issue 9 item 2).

Snakemake reruns a job when its params differ from the last run's (the params trigger), so the rules whose
params change with a field are the rules that rerun for it. For a sample of fields of every section, the set
of rules whose job params change is compared with the rules that read the field. The dry-run side (what a
finished run plans) is ``tests/workflow/test_end_to_end.py``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from obstacle_phase import paths as P
from obstacle_phase.errors import ConfigError
from obstacle_phase.workflow_io import snakefile_job

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = sorted((REPO / "workflow" / "scripts").glob("*.py"))
WILDCARDS = {"noise_chunk": {"chunk": "0"}, "real_chunk": {"chunk": "0"}, "train": {"model_seed": "0"},
             "export_onnx": {"model_seed": "0"}, "awinda_data": {"side": "train"},
             "awinda_train": {"model_seed": "0"}}
BASE = ["experiment=quick"]
PLOT_RULES = {"fig3", "fig5", "ga_history", "fig_rate", "fig6", "fig_noise_baselines"}

#: a field of each section -> the rules that read it
READERS = {
    "paper.noise_progress_rmse_max=0.03": {"headline", "awinda_eval"},
    "paper.rate_accuracy=0.99": {"headline", "awinda_eval"},
    "paper.knee_r=0.9": {"evaluate", "headline", "awinda_eval"},
    "noise.inset_sigma_deg=2.0": {"noise_inset"},
    "noise.tolerance=0.04": {"noise_chunk", "noise_sweep", "headline"},
    "noise.rate_hz=100": {"noise_chunk", "noise_inset"},
    "noise.seeds_per_level=1": {"noise_chunk"},
    "rate.tolerance=0.04": {"rate_sim", "headline"},
    "rate.fixed_latency_s=0.001": {"rate_sim"},
    "data.skip_bad_trials=true": {"angles", "index_raw"},
    "data.raw_dir=elsewhere": {"index_raw"},
    "synth.trials_per_subject=9": {"synthesize"},
    "angles.zupt_window_s=0.2": {"angles"},
    "segment.pre_fraction=0.25": {"segment", "ga_search"},
    "segment.test_fraction=0.3": {"segment"},
    "train.n_seeds=3": set(),  # how many train jobs there are: read by the Snakefile, no script
    "train.learning_rate=0.002": {"ga_search", "train", "awinda_ga", "awinda_train"},
    "ga.mutation_rate=0.2": {"ga_search", "awinda_ga"},
    "model.seq_length=16": {"ga_search", "train", "awinda_ga", "awinda_train"},
    "phase.n=30": {"ga_search", "rate_sim", "noise_chunk", "noise_inset", "real_chunk", "real_imu", "awinda_ga",
                   "awinda_eval"},
    "real.rates_hz=[25.0]": {"real_chunk", "real_phase"},
    "real.perturb_timing_sd=0.05": {"real_chunk"},
    "real.awinda_pass_gap_s=3.0": {"real_imu"},
    "real.awinda_trail_max_delay_s=1.0": {"real_imu"},
    "real.tolerance=0.04": {"real_chunk", "real_phase", "real_imu"},
    # the headline names the held-out tests; with the dataset present awinda_data[test]'s `tests` param changes too
    "awinda.test_tests=[\"Test 10\"]": {"awinda_eval"},
    "awinda.zupt_window_s=0.2": {"awinda_data", "awinda_ga", "awinda_train", "awinda_eval"},
    "awinda.ga_population=4": {"awinda_ga"},
    "awinda.noise_seeds=1": {"awinda_eval"},
    "plot.dpi=99": PLOT_RULES | {"real_fig", "realism", "crossing_side_view"},
    "seed=1": {"synthesize", "segment", "ga_search", "train", "noise_chunk", "noise_inset", "real_chunk", "realism",
               "awinda_ga", "awinda_train", "awinda_eval"},
}


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    """The repository's workflow (linked) with the external data absent, as on a fresh clone."""
    r = tmp_path_factory.mktemp("params")
    for name in ("Snakefile", "workflow", "conf", "src"):
        (r / name).symlink_to(REPO / name)
    return r


def _params(root: Path, overrides: list[str]) -> dict[str, dict]:
    out = {}
    for script in SCRIPTS:
        try:
            rule, _, _, params, _, _, _ = snakefile_job(script, overrides, WILDCARDS.get(script.stem, {}), root)
        except ConfigError as exc:  # a data-gated rule is not defined on a fresh clone
            if "expected exactly one rule" in str(exc):
                continue
            raise
        out[rule] = params
    return out


@pytest.fixture(scope="module")
def base_params(root):
    return _params(root, BASE)


@pytest.mark.parametrize("override", list(READERS))
def test_a_field_changes_the_params_of_exactly_its_readers(root, base_params, override):
    changed = _params(root, [*BASE, override])
    assert set(changed) == set(base_params)
    # rules defined only when their external data are present (real_*) count where they are defined
    assert {r for r in changed if changed[r] != base_params[r]} == READERS[override] & set(base_params)


def test_every_rule_seen(base_params):
    assert {"synthesize", "angles", "segment", "ga_search", "train", "predict", "evaluate", "rate_sim",
            "noise_chunk", "noise_sweep", "noise_inset", "headline", *PLOT_RULES} <= set(base_params)
    assert "paper" not in {k for r, p in base_params.items() if r not in ("evaluate", "headline", "awinda_eval")
                           for k in p}
    assert base_params["ga_search"]["checkpoint_dir"] == P.GA_CHECKPOINT_DIR
