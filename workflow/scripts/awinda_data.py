"""Rule awinda_data: one side of the subject split (train / test): every named test's angles, foot heights,
lead -> trail pairs and level strides."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    import pandas as pd

    from obstacle_phase.realimu.config import AwindaConfig
    from obstacle_phase.realimu.pipeline import session_tables
    from obstacle_phase.tables import write_table

    cfg = run.cfg("awinda", AwindaConfig)
    side = run.wildcards.side
    angles, pairs, level = [], [], []
    for test in run.progress(list(run.params["tests"]), desc=f"awinda {side} sessions"):
        a, p, lv = session_tables(run.params["root"], test, side, cfg)
        angles.append(a)
        pairs.append(p)
        level.append(lv)
    out = Path(run.output.sessions)
    out.parent.mkdir(parents=True, exist_ok=True)
    pd.concat(angles, ignore_index=True).to_parquet(out, index=False)
    write_table(pd.concat(pairs, ignore_index=True), Path(run.output.pairs), float_format="%.6g")
    write_table(pd.concat(level, ignore_index=True), Path(run.output.level), float_format="%.6g")


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
