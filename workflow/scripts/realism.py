"""Rule realism: the generator's swings against the real Xu 2025 crossings (table + figure)."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    import pandas as pd

    from obstacle_phase.config import DataConfig, PlotConfig
    from obstacle_phase.datasets.xu import load_xu_swings
    from obstacle_phase.figures.realism import plot_realism
    from obstacle_phase.synth.validation import (
        ROLES,
        SYNTH_TRIALS_PER_SUBJECT,
        awinda_durations,
        default_trial_measures,
        duration_rows,
        kiel_rows,
        realism_table,
    )
    from obstacle_phase.swings import kiel_swings
    from obstacle_phase.synth.config import SynthConfig

    # the subjects of the workbooks the rule was given (pinned and verified), never every folder present
    books = run.input.workbooks if isinstance(run.input.workbooks, (list, tuple)) else [run.input.workbooks]
    xu = load_xu_swings(Path(run.input.xu_root), sorted({Path(b).parent.name for b in books}))
    bar = run.progress(total=3, desc="realism heights")
    table, curves = realism_table(xu, run.cfg("synth", SynthConfig), run.cfg("data", DataConfig).subjects,
                                  seed=run.seed, progress=lambda h: bar.update(1), workers=run.threads)
    bar.close()
    synth_cfg, subjects = run.cfg("synth", SynthConfig), run.cfg("data", DataConfig).subjects
    awinda, kiel = [str(f) for f in run.input.awinda], [str(f) for f in run.input.kiel]
    pairs = [str(f) for f in run.input.awinda_pairs]
    # the default trials' timing, feet and peaks, each trial drawn once (the clearance solve is the cost)
    timing, crossings, synth_peaks = (
        default_trial_measures(synth_cfg, subjects, run.seed, SYNTH_TRIALS_PER_SUBJECT, workers=run.threads)
        if awinda or kiel or pairs else (None, None, None))
    if awinda:  # swing durations against the Awinda laps', when that dataset is present
        from obstacle_phase.io.awinda import load_awinda_session, sagittal_angles
        from obstacle_phase.sim.config import RealConfig

        mapping = next(f for f in awinda if f.endswith(".xml"))
        session = Path(next(f for f in awinda if f.endswith(".txt"))).parent
        real = awinda_durations(sagittal_angles(load_awinda_session(session, mapping)), run.cfg("real", RealConfig))
        synth = {role: timing[f"{role}_duration_s"].to_numpy(float) for role in ROLES}
        table = pd.concat([table, duration_rows(real, synth, f"awinda {session.name}")], ignore_index=True)
    if kiel:  # the one Kiel crossing's swing durations and pelvis speeds, when that dataset is present
        motion = next(f for f in kiel if f.endswith("_motion.tsv"))
        table = pd.concat([table, kiel_rows(kiel_swings(motion), timing, "kiel sub-pp003")], ignore_index=True)
        # feet and pelvis over the obstacle against the Kiel crossing
        from obstacle_phase.synth.validation import foot_rows, kiel_measures

        table = pd.concat([table, foot_rows(kiel_measures(motion), crossings, synth_cfg.young_adult_clearance_share)],
                          ignore_index=True)
    if pairs:  # the two crossing swings' coupling against the Awinda lead -> trail pairs
        from obstacle_phase.realimu.config import AwindaConfig
        from obstacle_phase.synth.coupling import coupling_rows, real_pairs

        awinda_cfg = run.cfg("awinda", AwindaConfig)
        root = Path(pairs[-1]).parents[2]  # <root>/Analysis/Setup/myIMUMappings.xml
        real = real_pairs(root, awinda_cfg)
        table = pd.concat([table, coupling_rows(real, synth_peaks, awinda_cfg.train_tests, awinda_cfg.test_tests)],
                          ignore_index=True)
    table.to_csv(run.output.table, index=False)
    plot_realism(curves, run.cfg("plot", PlotConfig), Path(run.output.png))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
