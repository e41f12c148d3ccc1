# Real-time simulations (rate, noise), headline table, report (paper section IV, METHOD 7-8).
# Simulation rules take only rate/noise/phase (+ seed) params; plotting rules take only plot params, so a
# plotting change reruns plotting rules alone and a noise.* change reruns the noise rules and what reads them.

NOISE_CHUNKS = P.numbered(P.NOISE_CHUNK, CFG.noise.n_chunks)


wildcard_constraints:
    chunk=r"\d+",


rule rate_sim:
    input:
        angles=P.ANGLES,
        segments=P.SEGMENTS,
        predictions=P.PREDICTIONS,
        # rate.stream_inputs: the network re-predicts from its inputs sampled at each rate
        models=(
            P.numbered(P.MODEL_PT, CFG.train.n_seeds) if CFG.rate.stream_inputs else []
        ),
    output:
        table=report(
            P.RATE_TABLE, caption="../report/rate_accuracy.rst", category="Tables"
        ),
        trials=P.RATE_TRIALS,
        latency=report(
            P.RATE_LATENCY, caption="../report/rate_latency.rst", category="Tables"
        ),
    log:
        log_path("rate_sim"),
    benchmark:
        bench_path("rate_sim")
    conda:
        ENV
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        **stage("rate", "phase"),
    script:
        "../scripts/rate_sim.py"


rule fig_rate:
    input:
        table=P.RATE_TABLE,
    output:
        png=report(P.RATE_FIG, caption="../report/rate_figure.rst", category="Figures"),
    log:
        log_path("fig_rate"),
    benchmark:
        bench_path("fig_rate")
    conda:
        ENV
    resources:
        mem_mb=800,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/fig_rate.py"


rule noise_chunk:
    input:
        angles=P.ANGLES,
        segments=P.SEGMENTS,
        predictions=P.PREDICTIONS,
    output:
        chunk=P.NOISE_CHUNK,
    log:
        log_path("noise_chunk_{chunk}"),
    benchmark:
        bench_path("noise_chunk_{chunk}")
    conda:
        ENV
    resources:
        mem_mb=1500,
        runtime=60,
    params:
        **stage("phase", noise=all_but("noise", "inset_sigma_deg")),
        seed=SEED,
    script:
        "../scripts/noise_chunk.py"


rule noise_sweep:
    input:
        chunks=NOISE_CHUNKS,
    output:
        table=report(
            P.NOISE_TABLE, caption="../report/noise_sweep.rst", category="Tables"
        ),
        summary=report(
            P.NOISE_SUMMARY, caption="../report/noise_summary.rst", category="Tables"
        ),
    log:
        log_path("noise_sweep"),
    benchmark:
        bench_path("noise_sweep")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage(noise=["tolerance"]),
    script:
        "../scripts/noise_sweep.py"


rule noise_inset:
    input:
        angles=P.ANGLES,
        segments=P.SEGMENTS,
        predictions=P.PREDICTIONS,
        chunks=NOISE_CHUNKS,
    output:
        inset=P.NOISE_INSET,
    log:
        log_path("noise_inset"),
    benchmark:
        bench_path("noise_inset")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage(
            "phase",
            noise=["inset_sigma_deg", "rate_hz", "latency_mode", "fixed_latency_s"],
        ),
        seed=SEED,
    script:
        "../scripts/noise_inset.py"


rule fig6:
    input:
        summary=P.NOISE_SUMMARY,
        inset=P.NOISE_INSET,
    output:
        png=report(P.FIG6_PNG, caption="../report/fig6.rst", category="Figures"),
        pdf=P.FIG6_PDF,
    log:
        log_path("fig6"),
    benchmark:
        bench_path("fig6")
    conda:
        ENV
    resources:
        mem_mb=800,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/fig6.py"


rule fig_noise_baselines:
    input:
        summary=P.NOISE_SUMMARY,
    output:
        png=report(
            P.NOISE_BASELINES_FIG,
            caption="../report/noise_baselines.rst",
            category="Figures",
        ),
    log:
        log_path("fig_noise_baselines"),
    benchmark:
        bench_path("fig_noise_baselines")
    conda:
        ENV
    resources:
        mem_mb=800,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/fig_noise_baselines.py"


rule headline:
    input:
        # the rows "on real crossings", when the datasets are present (workflow/rules/real.smk)
        **P.real_headline_inputs(),
        # the real-IMU system's held-out rows, when the Awinda split is planned (awinda_common.smk)
        **({"awinda_headline": P.AWINDA_OUTPUTS["headline"]} if AWINDA_TARGETS else {}),
        angle_accuracy=P.ANGLE_TABLE,
        rate_table=P.RATE_TABLE,
        noise_table=P.NOISE_TABLE,
        trials=P.TRIALS,
    output:
        csv=report(P.HEADLINE_CSV, caption="../report/headline.rst", category="Tables"),
        md=P.HEADLINE_MD,
    log:
        log_path("headline"),
    benchmark:
        bench_path("headline")
    conda:
        ENV
    resources:
        mem_mb=500,
        runtime=2,
    params:
        **stage("paper", rate=["tolerance"], noise=["tolerance"]),
    script:
        "../scripts/headline.py"


rule rate_table:
    input:
        P.RATE_TABLE,
        P.RATE_FIG,


rule noise_table:
    input:
        P.NOISE_TABLE,
        P.NOISE_SUMMARY,
        P.NOISE_BASELINES_FIG,


ALL_TARGETS.extend(
    [
        P.RATE_TABLE,
        P.RATE_LATENCY,
        P.RATE_FIG,
        P.NOISE_TABLE,
        P.NOISE_SUMMARY,
        P.FIG6_PNG,
        P.FIG6_PDF,
        P.NOISE_BASELINES_FIG,
        P.HEADLINE_CSV,
        P.HEADLINE_MD,
    ]
)
