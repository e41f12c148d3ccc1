"""The composed config: types and ranges caught at compose time, conf/ files equal to the schema."""

import re

import pytest

from obstacle_phase.config import SECTIONS, ConfigError, _group_file, compose_config, default_group_yaml


@pytest.mark.parametrize("section", SECTIONS)
def test_conf_group_file_equals_schema_defaults(section):
    assert _group_file(section).read_text(encoding="utf-8") == default_group_yaml(section), (
        f"conf/{section} is stale: run `python -m obstacle_phase.config --write-defaults`"
    )


def test_override_changes_only_the_named_field():
    base = compose_config([])
    cfg = compose_config(["phase.n=30"])
    assert cfg.phase.n == 30
    assert base.phase.n != 30
    assert cfg.angles == base.angles


@pytest.mark.parametrize(
    "override, field",
    [
        ("phase.n=abc", "phase.n"),
        ("phase.n=2", "phase.n"),
        ("segment.test_fraction=1.5", "segment.test_fraction"),
        ("data.source=somewhere", "data.source"),
        ("angles.gap_fill_max_frames=-1", "angles.gap_fill_max_frames"),
    ],
)
def test_bad_value_fails_at_compose_time_naming_the_field(override, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.") if "abc" not in override else "phase.n"):
        compose_config([override])


def test_data_raw_group_switches_the_source():
    assert compose_config(["data=raw"]).data.source == "raw"


def test_a_mistyped_preset_fails_naming_the_group_and_its_options():
    with pytest.raises(ConfigError) as exc:
        compose_config(["experiment=quikc"])
    assert str(exc.value) == "config: experiment=quikc: no such option of group experiment; expected one of paper, quick"
    with pytest.raises(ConfigError, match="no such option of group data; expected one of raw, synthetic"):
        compose_config(["data=rwa"])
    assert compose_config(["experiment=quick"]).synth.trials_per_subject == 8


@pytest.mark.parametrize(
    "config, overrides",
    [
        ({"overrides": ["noise.rate_hz=150", "seed=1"]}, ["noise.rate_hz=150", "seed=1"]),
        ({"overrides": "noise.rate_hz=150"}, ["noise.rate_hz=150"]),  # one string: a list of one
        ({"seed": 1}, ["seed=1"]),  # any other key K=V is the override K=V, never ignored
        ({"noise.rate_hz": 100.0, "rate.stream_inputs": False}, ["noise.rate_hz=100.0", "rate.stream_inputs=false"]),
        ({"rate.rates_hz": [25, 50]}, ["rate.rates_hz=[25,50]"]),
        ({}, []),
    ],
)
def test_snakemake_config_keys_become_overrides(config, overrides):
    from obstacle_phase.config import snakemake_overrides

    assert snakemake_overrides(config) == overrides


def test_snakemake_config_is_composed_or_exits_with_one_line():
    from obstacle_phase.config import compose_for_snakemake

    assert compose_for_snakemake({"seed": 1}).seed == 1
    assert compose_for_snakemake({"overrides": "noise.rate_hz=120"}).noise.rate_hz == 120.0
    with pytest.raises(SystemExit) as exc:
        compose_for_snakemake({"overrides": ["experiment=quikc"]})
    assert str(exc.value.code).startswith("error: config: experiment=quikc: no such option")
    with pytest.raises(SystemExit) as exc:
        compose_for_snakemake({"sed": 1})
    assert str(exc.value.code).startswith("error: config:") and "sed" in str(exc.value.code)
    with pytest.raises(SystemExit, match="overrides: expected a list of Hydra overrides"):
        compose_for_snakemake({"overrides": {"a": 1}})


def test_paper_claims_live_in_the_paper_section_only():
    cfg = compose_config([])
    assert cfg.paper.knee_nrmse_pct == 6.78 and cfg.paper.noise_progress_rmse_max == 0.024
    for section in SECTIONS:
        if section != "paper":
            assert not [k for k in cfg[section] if str(k).startswith("paper")], section


# ------------------------------------------------------------- every field: tests/test_config_walk.py


def test_the_cached_composition_equals_hydras_own():
    """compose_config caches the composition of the group choices and applies value overrides by Hydra's
    own code: the same config as a fresh Hydra compose, for group, value and mixed overrides."""
    from omegaconf import OmegaConf

    from obstacle_phase.config import CONF_DIR, _hydra_compose

    for overrides in ([], ["phase.n=30"], ["experiment=quick"], ["synth.trials_per_subject=5", "experiment=quick"],
                      ["data=raw", "seed=3"], ["rate.rates_hz=[25,50]", "plot.style=ticks"],
                      ["phase.local_cost=abs", "++phase.extra=1"]):
        cached = OmegaConf.to_container(compose_config(overrides))
        assert cached == OmegaConf.to_container(_hydra_compose(str(CONF_DIR), overrides)), overrides
    a, b = compose_config(["phase.n=30"]), compose_config([])
    assert a.phase.n == 30 and b.phase.n == 50  # the cached base is copied, never changed


def test_string_options_are_enums_equal_to_their_strings():
    from obstacle_phase.config import section_dict
    from obstacle_phase.phase.config import LocalCost, PhaseConfig

    cfg = compose_config(["phase.local_cost=abs"])
    assert cfg.phase.local_cost is LocalCost.abs and cfg.phase.local_cost == "abs"
    assert type(section_dict(cfg, "phase")["local_cost"]) is str  # a rule's params stay plain strings
    assert PhaseConfig(local_cost="squared").local_cost is LocalCost.squared


@pytest.mark.parametrize("override, message", [
    ("noise.sigma_deg_step=1e-12", "noise.sigma_deg_step: expected a step giving at most 10000 levels"),
    ("noise.sigma_deg_max=inf", "noise.sigma_deg_max: expected a finite number"),
    ("noise.rate_hz=inf", "noise.rate_hz: expected a finite number > 0 and <= 10000, got inf"),
    ("rate.rates_hz=[1e9]", "rate.rates_hz: expected a list of at least 1 and at most 100 items"),
    ("noise.n_chunks=100000", "noise.n_chunks: expected a finite number >= 1 and <= 256"),
    ("plot.style=nope", "plot.style: expected one of 'white'"),
    ("phase.local_cost=nope", "phase.local_cost: expected one of 'segment', 'abs', 'squared', got 'nope'"),
    ("phase.n=abc", "phase.n: expected an integer >= 4 and <= 100000, got 'abc'"),
    ("plot.formats=[]", "config: Could not override 'plot.formats'"),  # a dead field, removed: unknown
    ("seed=-1", "seed: expected a finite number >= 0 and <= 4294967295, got -1"),
    ("seed=4294967296", "seed: expected a finite number >= 0 and <= 4294967295, got 4294967296"),
    ("noise.sigma_deg_min=2.0", "noise.sigma_deg_min: expected <= sigma_deg_max"),
    ("rate.methods=[time_based]", "rate.methods: expected a list including 'estimator'"),
])
def test_issue_12_values_that_used_to_pass_compose_time(override, message):
    extra = ["noise.sigma_deg_max=1.0"] if "sigma_deg_min" in override else []
    with pytest.raises(ConfigError, match="^" + re.escape(message)):
        compose_config([override, *extra])


def test_the_generated_defaults_carry_the_docs_as_comments():
    text = _group_file("noise").read_text(encoding="utf-8")
    assert "# sampling rate of the noisy streams, Hz\nrate_hz: 150.0\n" in text
