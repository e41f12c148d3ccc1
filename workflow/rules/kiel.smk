# The Kiel BIDS-motion recording (sub-pp003, obstacleHigh) through import -> angles -> segment, mocap only,
# and a Fig. 3-style plot of its trailing swing. Built only when the dataset is in
# data/external/ (`obstacle-phase datasets fetch kiel2021-obstacle-bids --from ../shared/datasets/...`), so
# `all` still runs offline on a fresh clone without it.

KIEL_OMC = sorted(
    P.external_files(P.KIEL_ROOT, P.KIEL_OMC_GLOB),
    key=lambda f: not f.endswith("_motion.tsv"),  # the motion file first
)
KIEL_TARGETS = []

if len(KIEL_OMC) == 3:

    rule kiel_import:
        input:
            omc=KIEL_OMC,
        output:
            recording=P.KIEL_RECORDING,
            manifest=P.KIEL_MANIFEST,
        log:
            log_path("kiel_import"),
        benchmark:
            bench_path("kiel_import")
        conda:
            ENV
        resources:
            mem_mb=1000,
            runtime=5,
        script:
            "../scripts/kiel_import.py"

    rule kiel_angles:
        input:
            manifest=P.KIEL_MANIFEST,
        output:
            angles=P.KIEL_ANGLES,
            trials=P.KIEL_TRIALS,
        log:
            log_path("kiel_angles"),
        benchmark:
            bench_path("kiel_angles")
        conda:
            ENV
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            **stage("angles", data=["skip_bad_trials"]),
        script:
            "../scripts/angles.py"

    rule kiel_segment:
        input:
            angles=P.KIEL_ANGLES,
            trials=P.KIEL_TRIALS,
        output:
            segments=P.KIEL_SEGMENTS,
        log:
            log_path("kiel_segment"),
        benchmark:
            bench_path("kiel_segment")
        conda:
            ENV
        resources:
            mem_mb=500,
            runtime=2,
        params:
            **stage("segment"),
            seed=SEED,
        script:
            "../scripts/kiel_segment.py"

    rule kiel_fig:
        input:
            angles=P.KIEL_ANGLES,
            segments=P.KIEL_SEGMENTS,
            trials=P.KIEL_TRIALS,
        output:
            png=report(
                P.KIEL_FIG, caption="../report/real_kiel_swing.rst", category="Figures"
            ),
        log:
            log_path("kiel_fig"),
        benchmark:
            bench_path("kiel_fig")
        conda:
            ENV
        resources:
            mem_mb=1000,
            runtime=2,
        params:
            **stage("plot"),
        script:
            "../scripts/kiel_fig.py"

    KIEL_TARGETS.append(P.KIEL_FIG)
    ALL_TARGETS.extend(KIEL_TARGETS)
