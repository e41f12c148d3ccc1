# Prediction network, genetic architecture search, training, prediction, evaluation.
# dataset -> ga_search (history, best genome) -> train (one job per model seed) -> predict (test trials)
# -> evaluate (angle table) and fig5; ga_history plots the search. The test trials are never seen before
# predict. Named targets: fig5, ga, angle_table.

N_MODEL_SEEDS = int(CFG.train.n_seeds)


wildcard_constraints:
    model_seed=r"\d+",


rule ga_search:
    input:
        dataset=P.DATASET,
    output:
        history=report(
            P.GA_HISTORY, caption="../report/ga_history_csv.rst", category="GA search"
        ),
        best=P.GA_BEST,
    log:
        log_path("ga_search"),
    benchmark:
        bench_path("ga_search")
    conda:
        ENV
    threads: 2
    resources:
        mem_mb=3000,
        runtime=40,
    params:
        **stage(
            "ga",
            "model",
            "phase",
            train=all_but("train", "n_seeds"),
            segment=["pre_fraction"],
        ),
        seed=SEED,
        checkpoint_dir=P.GA_CHECKPOINT_DIR,
    script:
        "../scripts/ga_search.py"


rule train:
    input:
        dataset=P.DATASET,
        best=P.GA_BEST,
    output:
        model=P.MODEL_PT,
    log:
        log_path("train_seed{model_seed}"),
    benchmark:
        bench_path("train_seed{model_seed}")
    conda:
        ENV
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        **stage("model", train=all_but("train", "n_seeds")),
        seed=SEED,
    script:
        "../scripts/train.py"


rule export_onnx:
    input:
        model=P.MODEL_PT,
    output:
        onnx=P.MODEL_ONNX,
    log:
        log_path("export_onnx_seed{model_seed}"),
    benchmark:
        bench_path("export_onnx_seed{model_seed}")
    conda:
        ENV
    resources:
        mem_mb=1500,
        runtime=5,
    script:
        "../scripts/export_onnx.py"


rule predict:
    input:
        dataset=P.DATASET,
        models=P.numbered(P.MODEL_PT, N_MODEL_SEEDS),
    output:
        predictions=P.PREDICTIONS,
    log:
        log_path("predict"),
    benchmark:
        bench_path("predict")
    conda:
        ENV
    resources:
        mem_mb=1500,
        runtime=5,
    script:
        "../scripts/predict.py"


rule evaluate:
    input:
        predictions=P.PREDICTIONS,
        dataset=P.DATASET,
    output:
        csv=report(
            P.ANGLE_TABLE, caption="../report/angle_accuracy.rst", category="Tables"
        ),
        md=P.ANGLE_TABLE_MD,
    log:
        log_path("evaluate"),
    benchmark:
        bench_path("evaluate")
    conda:
        ENV
    resources:
        mem_mb=500,
        runtime=2,
    params:
        **stage(paper=["knee_nrmse_pct", "thigh_nrmse_pct", "knee_r", "thigh_r"]),
    script:
        "../scripts/evaluate.py"


rule fig5:
    input:
        predictions=P.PREDICTIONS,
        table=P.ANGLE_TABLE,
    output:
        png=report(P.FIG5_PNG, caption="../report/fig5.rst", category="Figures"),
        pdf=P.FIG5_PDF,
    log:
        log_path("fig5"),
    benchmark:
        bench_path("fig5")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/fig5.py"


rule ga_history:
    input:
        history=P.GA_HISTORY,
    output:
        png=report(
            P.GA_HISTORY_PNG, caption="../report/ga_history.rst", category="Figures"
        ),
        pdf=P.GA_HISTORY_PDF,
    log:
        log_path("ga_history"),
    benchmark:
        bench_path("ga_history")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/ga_history.py"


rule ga:
    input:
        P.GA_HISTORY,
        P.GA_BEST,
        P.GA_HISTORY_PNG,
    localrule: True


rule angle_table:
    input:
        P.ANGLE_TABLE,
        P.ANGLE_TABLE_MD,
    localrule: True


ALL_TARGETS.extend(
    [
        *P.numbered(P.MODEL_ONNX, N_MODEL_SEEDS),
        P.GA_HISTORY,
        P.GA_BEST,
        P.GA_HISTORY_PNG,
        P.GA_HISTORY_PDF,
        P.PREDICTIONS,
        P.ANGLE_TABLE,
        P.ANGLE_TABLE_MD,
        P.FIG5_PNG,
        P.FIG5_PDF,
    ]
)
