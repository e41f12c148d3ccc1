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
        # the clearance solve costs 1-2 s of CPU per trial: the synthetic trials are drawn in two processes
        threads: 2
        resources:
            mem_mb=1500,
            runtime=30,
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


# The crossing side view: every default synthetic trial's foot paths over its obstacle (written by rule
# synthesize), the Kiel crossing beside when that dataset is present. Built with the synthetic data only.
if CFG.data.source == "synthetic":

    rule crossing_side_view:
        input:
            paths=P.SYNTH_SIDE_VIEW,
            # the Kiel recording's OMC files, when present (none on a fresh clone)
            kiel=P.external_files(P.KIEL_ROOT, P.KIEL_OMC_GLOB),
        output:
            png=report(
                P.CROSSING_SIDE_VIEW_FIG,
                caption="../report/crossing_side_view.rst",
                category="Figures",
            ),
        log:
            log_path("crossing_side_view"),
        benchmark:
            bench_path("crossing_side_view")
        conda:
            ENV
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            **stage("plot"),
        script:
            "../scripts/crossing_side_view.py"

    ALL_TARGETS.append(P.CROSSING_SIDE_VIEW_FIG)
