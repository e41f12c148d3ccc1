# The Awinda laps' setup (the subject split, each rule's config fields) and the functions the rules of
# awinda.smk call: kept apart from the rules (snakemake --lint).
from obstacle_phase.realimu.config import AwindaConfig  # noqa: E402
from obstacle_phase.realimu.sessions import (
    present_tests,
    resolve_split,
    session_files,
)  # noqa: E402

AWINDA_CFG = AwindaConfig(**section_dict(CFG, "awinda"))
# present: the dataset verifies (its pinned mapping passes the registry's check, which refuses a dataset whose
# pinned files differ) and holds test folders; the named folders the registry does not pin are still read
# (resolve_split warns), which the registry's own file filter would leave out
AWINDA_PRESENT = bool(
    P.external_files(P.AWINDA_ROOT, "Analysis/Setup/myIMUMappings.xml")
) and bool(present_tests(P.AWINDA_ROOT))
AWINDA_TARGETS = []
AWINDA_ERROR = ""
AWINDA_TESTS = {"train": [], "test": []}
if AWINDA_PRESENT:
    from obstacle_phase.errors import ConfigError  # noqa: E402

    try:
        AWINDA_SPLIT = resolve_split(P.AWINDA_ROOT, AWINDA_CFG)
    except ConfigError as exc:
        AWINDA_ERROR = str(exc)
    else:
        AWINDA_TESTS = {
            "train": list(AWINDA_SPLIT.train),
            "test": list(AWINDA_SPLIT.test),
        }
        AWINDA_TARGETS = list(P.AWINDA_OUTPUTS.values())
# what each side's job reads of the section (the lists of tests go in as `tests`, so a change to one side's
# list reruns only that side)
AWINDA_DATA_FIELDS = [
    k
    for k in section_dict(CFG, "awinda")
    if k.startswith(("window_s", "swing_", "lead_", "trail_", "level_", "zupt_"))
]
AWINDA_DS_FIELDS = AWINDA_DATA_FIELDS + [
    "leg_length_mm",
    "ankle_length",
    "pre_length",
    "out_length",
    "pre_fraction",
]
AWINDA_EVAL_FIELDS = [
    k
    for k in section_dict(CFG, "awinda")
    if k not in ("ga_population", "ga_generations")
]
AWINDA_SEEDS = list(range(AWINDA_CFG.n_model_seeds))


def _awinda_side(side):
    return {
        "sessions": P.AWINDA_SESSIONS.format(side=side),
        "pairs": P.AWINDA_PAIRS.format(side=side),
        "level": P.AWINDA_LEVEL.format(side=side),
    }


def _awinda_targets(wc):
    if AWINDA_ERROR:
        from snakemake.exceptions import WorkflowError

        raise WorkflowError(AWINDA_ERROR)
    return need_external(AWINDA_TARGETS, "awinda-obstacle-laps")
