# A target that needs a public dataset, asked for by name on a machine without that dataset, stops here with
# one line naming the command that fetches it (Snakemake itself would say "No rule to produce realism" for a
# rule defined only when its data are present, or print an input function's traceback for `real`). Decided
# at parse time, from the targets on the snakemake command line; included after the rules it checks.

DATASET_TARGETS = {
    # dataset: (present, the rule names and files that need it)
    "xu2025-cross-obstacle": (
        bool(P.xu_workbooks()),
        [
            "realism",
            P.REALISM_CSV,
            P.REALISM_FIG,
            "real_chunk",
            "real_phase",
            "real_fig",
        ]
        + [P.REAL_TABLE, P.REAL_TRIALS, P.REAL_FIG],
    ),
    "awinda-obstacle-laps": (
        bool(P.awinda_files()),
        ["real_imu", P.REAL_IMU_TABLE, P.REAL_IMU_TRIALS],
    ),
    "kiel2021-obstacle-bids": (
        len(P.external_files(P.KIEL_ROOT, P.KIEL_OMC_GLOB)) == 3,
        ["kiel_import", "kiel_angles", "kiel_segment", "kiel_fig", P.KIEL_FIG],
    ),
}


def requested_targets():
    """The targets named on the snakemake command line (empty when the workflow is loaded another way)."""
    if Path(sys.argv[0]).name not in ("snakemake", "__main__.py"):
        return set()
    return {a for a in sys.argv[1:] if not a.startswith("-")}


def fetch_hint(names):
    names = list(names)
    others = f" (or {', '.join(names[1:])})" if len(names) > 1 else ""
    return f"obstacle-phase datasets fetch {names[0]}{others}; add --from DIR to copy a local mirror"


def check_requested_datasets():
    asked = requested_targets()
    for name, (present, targets) in DATASET_TARGETS.items():
        hit = sorted(asked & set(targets))
        if hit and not present:
            raise SystemExit(
                f"error: target {hit[0]} needs the dataset {name} in {P.EXTERNAL}/{name}/, which is not "
                f"there; fetch it first: {fetch_hint([name])}"
            )
    if "real" in asked and not any(present for present, _ in DATASET_TARGETS.values()):
        raise SystemExit(
            f"error: target real needs at least one public dataset in {P.EXTERNAL}/, and none is there; "
            f"fetch one first: {fetch_hint(DATASET_TARGETS)}"
        )


check_requested_datasets()
