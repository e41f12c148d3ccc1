# Real crossings: the estimator and the baselines on public datasets fetched into
# data/external/<name>/ (`obstacle-phase datasets fetch NAME --from DIR`). Presence is decided here, at parse
# time: `all` builds these targets only when the data are there, so a fresh clone still runs offline; the
# named target `real` asks for them and says what to fetch when they are missing.

XU_BOOKS = P.xu_workbooks()
REAL_CHUNKS = P.numbered(P.REAL_CHUNK, CFG.real.n_chunks)
REAL_XU_TARGETS = [P.REAL_TABLE, P.REAL_TRIALS, P.REAL_FIG]
AWINDA_FILES = P.awinda_files()
REAL_AWINDA_TARGETS = [P.REAL_IMU_TABLE, P.REAL_IMU_TRIALS]
# the real fields each script reads (a change to any other field reruns none of them)
REAL_XU_FIELDS = [k for k in section_dict(CFG, "real") if not k.startswith("awinda_")]
REAL_GATHER_FIELDS = [
    "rates_hz",
    "rate_sigmas_deg",
    "sigmas_deg",
    "noise_rate_hz",
    "methods",
]
REAL_GATHER_FIELDS += ["tolerance", "latency_mode"]
REAL_AWINDA_FIELDS = [k for k in section_dict(CFG, "real") if k.startswith("awinda_")]
REAL_AWINDA_FIELDS += ["reference_length", "methods", "tolerance", "latency_mode"]
REAL_AWINDA_FIELDS += ["fixed_latency_s"]


# what `real` builds: every real-data output whose dataset is present (the realism rule is defined when the
# Xu workbooks are)
REAL_TARGETS = (REAL_XU_TARGETS if XU_BOOKS else []) + (
    REAL_AWINDA_TARGETS if AWINDA_FILES else []
)
if XU_BOOKS and "realism" in workflow._rules:
    REAL_TARGETS += [P.REALISM_CSV, P.REALISM_FIG]


rule real_chunk:
    input:
        workbooks=XU_BOOKS,
    output:
        chunk=P.REAL_CHUNK,
    log:
        log_path("real_chunk_{chunk}"),
    benchmark:
        bench_path("real_chunk_{chunk}")
    conda:
        ENV
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        **stage("phase", real=REAL_XU_FIELDS),
        seed=SEED,
    script:
        "../scripts/real_chunk.py"


rule real_phase:
    input:
        chunks=REAL_CHUNKS,
    output:
        table=report(
            P.REAL_TABLE, caption="../report/real_phase.rst", category="Real crossings"
        ),
        trials=P.REAL_TRIALS,
    log:
        log_path("real_phase"),
    benchmark:
        bench_path("real_phase")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage(real=REAL_GATHER_FIELDS),
    script:
        "../scripts/real_phase.py"


rule real_fig:
    input:
        table=P.REAL_TABLE,
    output:
        png=report(
            P.REAL_FIG,
            caption="../report/real_phase_figure.rst",
            category="Real crossings",
        ),
    log:
        log_path("real_fig"),
    benchmark:
        bench_path("real_fig")
    conda:
        ENV
    resources:
        mem_mb=800,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/real_fig.py"


rule real_imu:
    input:
        files=AWINDA_FILES,
    output:
        table=report(
            P.REAL_IMU_TABLE,
            caption="../report/real_imu_phase.rst",
            category="Real crossings",
        ),
        trials=P.REAL_IMU_TRIALS,
    log:
        log_path("real_imu"),
    benchmark:
        bench_path("real_imu")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        **stage("phase", real=REAL_AWINDA_FIELDS),
    script:
        "../scripts/real_imu.py"


rule real:
    input:
        # the Kiel figure (workflow/rules/kiel.smk, included later) when its data are present
        lambda wc: need_external(
            REAL_TARGETS + globals().get("KIEL_TARGETS", []),
            "xu2025-cross-obstacle",
            "awinda-obstacle-laps",
            "kiel2021-obstacle-bids",
        ),


ALL_TARGETS.extend(REAL_TARGETS)
