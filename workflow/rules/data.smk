# Recordings -> joint angles -> segmented crossing cycles, and the outputs that rest on them alone
# (Table I, Fig. 3). With data.source=synthetic the generator writes the recordings under results/raw;
# with data.source=raw the recordings under data/raw/ are indexed instead.

MANIFEST = P.manifest_for(CFG.data.source)


rule synthesize:
    output:
        manifest=P.SYNTH_MANIFEST,
        subjects=P.SYNTH_SUBJECTS,
        # the crossing swings' foot paths over the obstacle, for the side-view figure (rule crossing_side_view)
        side_view=P.SYNTH_SIDE_VIEW,
    log:
        log_path("synthesize"),
    benchmark:
        bench_path("synthesize")
    conda:
        ENV
    # the clearance solve costs 1-2 s of CPU per trial: the trials are drawn in two processes (same bytes)
    threads: 2
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        **stage("synth", data=["subjects"]),
        seed=SEED,
        # the recordings are written beside the manifest
        out_dir=lambda wildcards, output: str(Path(output.manifest).parent),
    script:
        "../scripts/synthesize.py"


rule index_raw:
    input:
        recordings=(
            [str(p) for p in find_recordings(CFG.data.raw_dir)]
            if CFG.data.source == "raw"
            else []
        ),
        subjects=P.raw_subjects(CFG.data.raw_dir) if CFG.data.source == "raw" else [],
    output:
        manifest=P.RAW_INDEX_MANIFEST,
        subjects=P.RAW_INDEX_SUBJECTS,
    log:
        log_path("index_raw"),
    benchmark:
        bench_path("index_raw")
    conda:
        ENV
    resources:
        mem_mb=500,
        runtime=5,
    params:
        # skip_bad_trials: a corrupt recording is listed as skipped instead of stopping the run
        **stage(data=["raw_dir", "skip_bad_trials"]),
    script:
        "../scripts/index_raw.py"


rule angles:
    input:
        manifest=MANIFEST,
    output:
        angles=P.ANGLES,
        trials=P.TRIALS,
    log:
        log_path("angles"),
    benchmark:
        bench_path("angles")
    conda:
        ENV
    resources:
        mem_mb=2000,
        runtime=15,
    params:
        **stage("angles", data=["skip_bad_trials"]),
    script:
        "../scripts/angles.py"


rule segment:
    input:
        angles=P.ANGLES,
        trials=P.TRIALS,
    output:
        segments=P.SEGMENTS,
        dataset=P.DATASET,
    log:
        log_path("segment"),
    benchmark:
        bench_path("segment")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage("segment"),
        seed=SEED,
    script:
        "../scripts/segment.py"


rule table1:
    input:
        subjects=P.subjects_for(CFG.data.source),
        trials=P.TRIALS,
    output:
        csv=report(P.TABLE1_CSV, caption="../report/table1.rst", category="Tables"),
        md=P.TABLE1_MD,
    log:
        log_path("table1"),
    benchmark:
        bench_path("table1")
    conda:
        ENV
    resources:
        mem_mb=500,
        runtime=2,
    script:
        "../scripts/table1.py"


rule fig3:
    input:
        angles=P.ANGLES,
        segments=P.SEGMENTS,
    output:
        png=report(P.FIG3_PNG, caption="../report/fig3.rst", category="Figures"),
        pdf=P.FIG3_PDF,
    log:
        log_path("fig3"),
    benchmark:
        bench_path("fig3")
    conda:
        ENV
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        **stage("plot"),
    script:
        "../scripts/fig3.py"


ALL_TARGETS.extend([P.TABLE1_CSV, P.TABLE1_MD, P.FIG3_PNG, P.FIG3_PDF, P.DATASET])
