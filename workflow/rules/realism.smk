# Realism of the synthetic crossings against the real Xu 2025 ones. Built only when
# the dataset is present in data/external/ (`obstacle-phase datasets fetch xu2025-cross-obstacle`), so
# `all` still runs on a fresh clone without it.

XU_WORKBOOKS = P.xu_workbooks()


# the Awinda lead -> trail pairs of the coupling rows: every test of the split, when all of them are present
# (present_tests and session_files come from awinda_common.smk)
_REALISM_AWINDA_TESTS = list(CFG.awinda.train_tests) + list(CFG.awinda.test_tests)
REALISM_AWINDA_PAIRS = (
    session_files(P.AWINDA_ROOT, _REALISM_AWINDA_TESTS)
    if set(_REALISM_AWINDA_TESTS) <= set(present_tests(P.AWINDA_ROOT))
    else []
)

if XU_WORKBOOKS:

    rule realism:
        input:
            xu_root=P.XU_ROOT,
            workbooks=XU_WORKBOOKS,
            # the Awinda laps, when present: swing durations (none on a machine without them)
            awinda=P.awinda_files(),
            # the Kiel recording's three OMC files, when present: its crossing's swing durations, feet and
            # pelvis over the obstacle
            kiel=P.external_files(P.KIEL_ROOT, P.KIEL_OMC_GLOB),
            # the Awinda laps' lead -> trail pairs (calibration and held-out sessions), when present: the
            # coupling of the two crossing swings
            awinda_pairs=REALISM_AWINDA_PAIRS,
        output:
            table=report(
                P.REALISM_CSV, caption="../report/realism_table.rst", category="Tables"
            ),
            png=report(
                P.REALISM_FIG,
                caption="../report/realism_figure.rst",
                category="Figures",
            ),
        log:
            log_path("realism"),
        benchmark:
            bench_path("realism")
        conda:
            ENV
        resources:
            mem_mb=1500,
            runtime=10,
        params:
            **stage(
                "synth",
                "plot",
                "awinda",
                data=["subjects"],
                real=[k for k in section_dict(CFG, "real") if k.startswith("awinda_")],
            ),
            seed=SEED,
        script:
            "../scripts/realism.py"

    ALL_TARGETS.extend([P.REALISM_CSV, P.REALISM_FIG])
