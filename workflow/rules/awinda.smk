# The paper's whole system on the Awinda laps (docs/awinda.md): sessions -> pairs (per side of the subject
# split) -> GA (small budget) and networks on the train tests -> held-out experiments. Planned only when the
# dataset is in data/external/ (a fresh clone runs offline); the named target `awinda` says what to fetch.
# The split is checked at parse time: a named folder that is absent leaves these rules out of `all` and makes
# the target `awinda` fail with that one line.


rule awinda_data:
    input:
        files=lambda wc: session_files(P.AWINDA_ROOT, AWINDA_TESTS[wc.side]),
    output:
        sessions=P.AWINDA_SESSIONS,
        pairs=P.AWINDA_PAIRS,
        level=P.AWINDA_LEVEL,
    log:
        log_path("awinda_data_{side}"),
    wildcard_constraints:
        side="train|test",
    conda:
        ENV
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
    conda:
        ENV
    threads: 2
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        **stage(
            "ga",
            "model",
            "phase",
            train=all_but("train", "n_seeds"),
            awinda=AWINDA_DS_FIELDS + ["ga_population", "ga_generations"],
        ),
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
    conda:
        ENV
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
    conda:
        ENV
    resources:
        mem_mb=2000,
        runtime=15,
    params:
        **stage(
            "phase", "paper", model=["knee_blend_fraction"], awinda=AWINDA_EVAL_FIELDS
        ),
        seed=SEED,
    script:
        "../scripts/awinda_eval.py"


rule awinda:
    input:
        _awinda_targets,


ALL_TARGETS.extend(AWINDA_TARGETS)
