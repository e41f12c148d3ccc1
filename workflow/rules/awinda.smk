# The paper's whole system on the Awinda laps (docs/awinda.md): sessions -> pairs (per side of the subject
# split) -> GA (small budget) and networks on the train tests -> held-out experiments. Planned only when the
# dataset is in data/external/ (a fresh clone runs offline); the named target `awinda` says what to fetch.
# The split is checked at parse time: a named folder that is absent leaves these rules out of `all` and makes
# the target `awinda` fail with that one line.
from obstacle_phase.realimu.config import AwindaConfig  # noqa: E402
from obstacle_phase.realimu.sessions import present_tests, resolve_split, session_files  # noqa: E402

AWINDA_CFG = AwindaConfig(**section_dict(CFG, "awinda"))
# present: the dataset verifies (its pinned mapping passes the registry's check, which refuses a dataset whose
# pinned files differ) and holds test folders; the named folders the registry does not pin are still read
# (resolve_split warns), which the registry's own file filter would leave out
AWINDA_PRESENT = bool(P.external_files(P.AWINDA_ROOT, "Analysis/Setup/myIMUMappings.xml")) and bool(
    present_tests(P.AWINDA_ROOT)
)
AWINDA_TARGETS = []
AWINDA_ERROR = ""
AWINDA_TESTS = {"train": [], "test": []}
if AWINDA_PRESENT:
    from obstacle_phase.errors import ConfigError  # noqa: E402

    try:
        AWINDA_SPLIT = resolve_split(P.AWINDA_ROOT, AWINDA_CFG)
    except ConfigError as exc:
        AWINDA_ERROR = str(exc)
    else:
        AWINDA_TESTS = {"train": list(AWINDA_SPLIT.train), "test": list(AWINDA_SPLIT.test)}
        AWINDA_TARGETS = list(P.AWINDA_OUTPUTS.values())
# what each side's job reads of the section (the lists of tests go in as `tests`, so a change to one side's
# list reruns only that side)
AWINDA_DATA_FIELDS = [k for k in section_dict(CFG, "awinda") if k.startswith(("window_s", "swing_", "lead_",
                      "trail_", "level_", "zupt_"))]
AWINDA_DS_FIELDS = AWINDA_DATA_FIELDS + ["leg_length_mm", "ankle_length", "pre_length", "out_length",
                                         "pre_fraction"]
AWINDA_EVAL_FIELDS = [k for k in section_dict(CFG, "awinda") if k not in ("ga_population", "ga_generations")]
AWINDA_SEEDS = list(range(AWINDA_CFG.n_model_seeds))


def _awinda_side(side):
    return {"sessions": P.AWINDA_SESSIONS.format(side=side), "pairs": P.AWINDA_PAIRS.format(side=side),
            "level": P.AWINDA_LEVEL.format(side=side)}


rule awinda_data:
    input:
        files=lambda wc: session_files(P.AWINDA_ROOT, AWINDA_TESTS[wc.side]),
    output:
        sessions=P.AWINDA_SESSIONS,
        pairs=P.AWINDA_PAIRS,
        level=P.AWINDA_LEVEL,
    wildcard_constraints:
        side="train|test",
    log:
        log_path("awinda_data_{side}"),
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        **stage(awinda=AWINDA_DATA_FIELDS),
        tests=lambda wc: AWINDA_TESTS[wc.side],
        root=P.AWINDA_ROOT,
    script:
        "../scripts/awinda_data.py"


rule awinda_ga:
    input:
        **{k: v for k, v in _awinda_side("train").items() if k != "level"},
    output:
        history=P.AWINDA_GA_HISTORY,
        best=P.AWINDA_GA_BEST,
    log:
        log_path("awinda_ga"),
    threads: 2
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        **stage("ga", "model", "phase", train=all_but("train", "n_seeds"),
                awinda=AWINDA_DS_FIELDS + ["ga_population", "ga_generations"]),
        seed=SEED,
    script:
        "../scripts/awinda_ga.py"


rule awinda_train:
    input:
        **{k: v for k, v in _awinda_side("train").items() if k != "level"},
        best=P.AWINDA_GA_BEST,
    output:
        model=P.AWINDA_MODEL,
    log:
        log_path("awinda_train_{model_seed}"),
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        **stage("model", train=all_but("train", "n_seeds"), awinda=AWINDA_DS_FIELDS),
        seed=SEED,
    script:
        "../scripts/awinda_train.py"


rule awinda_eval:
    input:
        **{f"train_{k}": v for k, v in _awinda_side("train").items()},
        **{f"test_{k}": v for k, v in _awinda_side("test").items()},
        models=expand(P.AWINDA_MODEL, model_seed=AWINDA_SEEDS),
    output:
        **P.AWINDA_OUTPUTS,
    log:
        log_path("awinda_eval"),
    resources:
        mem_mb=2000,
        runtime=15,
    params:
        **stage("phase", "paper", model=["knee_blend_fraction"], awinda=AWINDA_EVAL_FIELDS),
        seed=SEED,
    script:
        "../scripts/awinda_eval.py"


def _awinda_targets(wc):
    if AWINDA_ERROR:
        from snakemake.exceptions import WorkflowError

        raise WorkflowError(AWINDA_ERROR)
    return need_external(AWINDA_TARGETS, "awinda-obstacle-laps")


rule awinda:
    input:
        _awinda_targets,


ALL_TARGETS.extend(AWINDA_TARGETS)
