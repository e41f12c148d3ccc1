"""The ``obstacle-phase`` command line: a table of subcommands.

Each subcommand is a :class:`Subcommand` in :data:`SUBCOMMANDS`: a help line, a function adding its
arguments to an :class:`argparse.ArgumentParser`, and a function running it (``args -> exit status``). To add
one, write the two functions and add an entry to the table; keep heavy imports (torch, snakemake, pandas)
inside the run function so that ``obstacle-phase --help`` stays fast.

Paths: every command reads and writes relative to the working directory, the workflow folder it is run in
(``data/raw``, ``data/external``, ``results/...``), never relative to the installed package's folder; the
global ``--root DIR`` runs a command as if started in ``DIR`` (``git -C``), paths on its command line included.

Errors a user can cause (:mod:`obstacle_phase.errors`: ``RecordingError``, ``ConfigError``,
``DataError``, a missing file) print one line ``error: <message>`` to stderr and exit with status 1.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from obstacle_phase import __version__
from obstacle_phase.datasets import registry as reg
from obstacle_phase.errors import DataError, UserFacingError
from obstacle_phase.outputs import check_outputs
from obstacle_phase.paths import EXTERNAL_ENV

# The modules above are the standard library's and the package's light ones (no NumPy); every other import
# stays in the command that needs it, so that ``obstacle-phase --help`` does not load NumPy, numba, pandas,
# torch or onnxruntime (the module docstring).


@dataclass(frozen=True)
class Subcommand:
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


# ------------------------------------------------------------------------------------------------ import
def _import_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--mocap", required=True, metavar="FILE",
                   help="marker export: .trc (Cortex/OpenSim), .c3d, or BIDS *_motion.tsv (with its channels.tsv "
                        "and motion.json)")
    p.add_argument("--imu", default=None, metavar="FILE",
                   help="right-ankle IMU: Xsens MT Manager text/CSV export or BIDS IMU *_motion.tsv; without it "
                        "the recording is mocap-only (ankle height from the malleolus marker)")
    p.add_argument("--subject", required=True, help="subject id, a row of --subjects")
    p.add_argument("--trial", required=True, help="trial name (the output file's stem)")
    p.add_argument("--subjects", default=None, metavar="CSV",
                   help="subjects table (id, gender, height_cm, mass_kg, leg_length_mm, age_yr); "
                        "default <out-dir>/subjects.csv")
    p.add_argument("--obstacle-height-mm", type=float, required=True)
    p.add_argument("--obstacle-length-mm", type=float, required=True)
    p.add_argument("--obstacle-distance-mm", type=float, required=True,
                   help="approach distance from the trailing toe to the obstacle, mm")
    p.add_argument("--lead-limb", choices=("right", "left"), default="right")
    p.add_argument("--imu-clock-offset-s", type=float, default=0.0,
                   help="IMU time minus mocap time for the same instant, s (default 0)")
    p.add_argument("--imu-rate-hz", type=float, default=None,
                   help="rate of an Xsens export whose header states none (MT Manager 2022 Awinda: 40 Hz there)")
    p.add_argument("--import-config", metavar="YAML", default=None,
                   help="overrides of ImportConfig (marker_aliases, ahrs_gain, ...)")
    p.add_argument("--out-dir", default="data/raw", help="recordings folder (default data/raw)")
    p.add_argument("--force", action="store_true", help="overwrite an existing recording")


def _import_run(args: argparse.Namespace) -> int:
    from obstacle_phase.io.config import load_import_config
    from obstacle_phase.io.importer import TrialInfo, import_trial

    config = load_import_config(args.import_config)
    if args.imu_rate_hz is not None:
        config = dataclasses.replace(config, imu_rate_hz=args.imu_rate_hz)
    info = TrialInfo(subject=args.subject, trial=args.trial, obstacle_height_mm=args.obstacle_height_mm,
                     obstacle_length_mm=args.obstacle_length_mm, obstacle_distance_mm=args.obstacle_distance_mm,
                     lead_limb=args.lead_limb, imu_clock_offset_s=args.imu_clock_offset_s)
    subjects = args.subjects or str(Path(args.out_dir) / "subjects.csv")
    check_outputs("import", [("output", Path(args.out_dir) / args.subject / f"{args.trial}.mcap")],
                  [("--mocap", args.mocap), ("--imu", args.imu), ("--subjects", subjects),
                   ("--import-config", args.import_config)], [("--out-dir", args.out_dir)])
    out = import_trial(args.mocap, args.imu, info, subjects, args.out_dir, config, overwrite=args.force)
    print(out)
    return 0


# -------------------------------------------------------------------------------------------------- info
def _info_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE.mcap", help="a trial recording")


def _info_run(args: argparse.Namespace) -> int:
    from obstacle_phase.io.mcap_format import summarize_recording
    from obstacle_phase.io.recording import ANKLE_FROM_MARKER

    s = summarize_recording(args.file)
    m = s["meta"]
    print(f"{s['path']}: trial {s['trial_id']} (source: {s['source']}, schema version {m['schema_version']})")
    w = max(18, *(len(t) for t in s["channels"]))
    print(f"{'channel':<{w}} {'messages':>8} {'rate_hz':>9} {'duration_s':>11} {'start_s':>9}")
    for topic, c in s["channels"].items():
        line = f"{topic:<{w}} {c['messages']:>8}"
        if "rate_hz" in c:
            line += f" {c['rate_hz']:>9.3f} {c['duration_s']:>11.3f} {c['start_s']:>9.3f}"
        elif topic == "/imu/right_ankle" and s["mocap_only"]:
            line += "  (mocap-only recording: no IMU)"
        print(line)
    print(f"markers: {', '.join(s['markers'])}")
    if s["mocap_only"]:
        imu = f"no IMU (ankle height from the {ANKLE_FROM_MARKER.removesuffix(' (no IMU)')})"
    else:
        imu = f"IMU {m['imu_rate_hz']:g} Hz; IMU clock offset {m['imu_clock_offset_s']:g} s"
    print(f"nominal rates: mocap {m['mocap_rate_hz']:g} Hz, {imu}; mocap vertical axis {m['vertical_axis']}"
          + ("" if s["mocap_only"] else " (IMU: ENU z up)"))
    print(f"obstacle: height {m['obstacle_height_mm']:g} mm, length {m['obstacle_length_mm']:g} mm, "
          f"distance {m['obstacle_distance_mm']:g} mm; lead limb {m['lead_limb']}; "
          f"leg length {m['leg_length_mm']:g} mm")
    return 0


# ---------------------------------------------------------------------------------------------- datasets
def _datasets_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("action", choices=("list", "fetch"), help="list: present and verified; fetch: get one")
    p.add_argument("name", nargs="?", default=None,
                   help="dataset to fetch: xu2025-cross-obstacle, kiel2021-obstacle-bids, awinda-obstacle-laps")
    p.add_argument("--from", dest="mirror", metavar="DIR", default=None,
                   help="copy from a local mirror folder (e.g. ../shared/datasets/NAME) instead of git")
    p.add_argument("--dir", dest="datasets_dir", metavar="DIR", default=None,
                   help="datasets folder (default data/external below the workflow folder, --root)")
    p.add_argument("--root", dest="datasets_dir", default=None, help=argparse.SUPPRESS)  # the old name of --dir
    p.add_argument("--url", default=None, help="git URL instead of the registry's upstream (a mirror repository)")
    p.add_argument("--force", action="store_true", help="replace a copy that does not verify")


def _datasets_run(args: argparse.Namespace) -> int:
    if args.action == "list":
        if args.name is not None or args.mirror is not None or args.url is not None:
            raise DataError("datasets list: arguments: expected none besides --dir")
        for name, spec in reg.DATASETS.items():
            v = reg.verify(name, reg.dataset_root(name, args.datasets_dir))
            print(f"{name:<24} {v.status:<34} {v.root}")
            print(f"{'':<24} {spec.upstream_url} @ {spec.commit[:12]}; {len(spec.files)} files, "
                  f"{spec.size_bytes / 1e6:.1f} MB; {spec.licence}")
        return 0
    if args.name is None:
        raise DataError(f"datasets fetch: NAME: missing (expected one of {', '.join(reg.DATASETS)})")
    if args.mirror is not None:
        root = reg.fetch_from_mirror(args.name, args.mirror, args.datasets_dir, force=args.force)
    else:
        root = reg.fetch_upstream(args.name, args.datasets_dir, force=args.force, url=args.url)
    print(f"{root}: {reg.verify(args.name, root).status}")
    return 0


# --------------------------------------------------------------------------------------------- rulegraph
README_DAG_START = "<!-- rulegraph:start"
README_DAG_END = "<!-- rulegraph:end -->"


def _rulegraph_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--check", action="store_true",
                   help="exit 1 if README.md's rule graph differs from the workflow's, instead of rewriting it")


def readme_with_rulegraph(readme: str, mermaid: str) -> str:
    """README text with the block between the rulegraph markers replaced by ``mermaid`` (a fenced block)."""
    start = readme.index(README_DAG_START)
    start_end = readme.index("-->", start) + len("-->")
    end = readme.index(README_DAG_END)
    block = "\n```mermaid\n" + mermaid.strip() + "\n```\n"
    return readme[:start_end] + block + readme[end:]


def workflow_rulegraph_mermaid(repo_root) -> str:
    """``snakemake --rulegraph mermaid-js`` of the workflow with the default config."""
    # the graph of a fresh clone: the rules gated on data/external/ stay out whatever this tree holds
    out = subprocess.run(["snakemake", "--rulegraph", "mermaid-js"], cwd=repo_root, check=True,
                         capture_output=True, text=True, env=dict(os.environ, **{EXTERNAL_ENV: "off"})).stdout
    # Snakemake numbers nodes and orders edges differently from run to run (set order): rebuild the graph
    # with nodes named by rule and edges sorted, so the README changes only when the workflow does.
    names = dict(re.findall(r"^\s*(id\d+)\[([^\]]+)\]", out, flags=re.MULTILINE))
    edges = sorted({(names[a], names[b]) for a, b in re.findall(r"^\s*(id\d+) --> (id\d+)", out, flags=re.MULTILINE)
                    if names[b] != "all"})  # every final output feeds `all`: those edges say nothing
    lines = ["flowchart LR"] + [f"    {a} --> {b}" for a, b in edges]
    return "\n".join(lines) + "\n"


def _rulegraph_run(args: argparse.Namespace) -> int:
    root = Path.cwd()  # the workflow folder (main() has changed into --root)
    readme_path = root / "README.md"
    if not (root / "Snakefile").is_file() or not readme_path.is_file():
        raise FileNotFoundError(f"{root}: no Snakefile and README.md (run in the workflow folder or give --root)")
    readme = readme_path.read_text(encoding="utf-8")
    new = readme_with_rulegraph(readme, workflow_rulegraph_mermaid(root))
    if args.check:
        if new != readme:
            print("error: README.md rule graph is stale: run `obstacle-phase rulegraph`", file=sys.stderr)
            return 1
        return 0
    readme_path.write_text(new, encoding="utf-8")
    print(readme_path)
    return 0


# ------------------------------------------------------------------------------------------- export-onnx
def _export_onnx_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", metavar="MODEL.pt", help="a trained model (results/model/seed<N>/model.pt)")
    p.add_argument("--out", default=None, metavar="FILE.onnx", help="output (default: model.onnx beside MODEL.pt)")


def _export_onnx_run(args: argparse.Namespace) -> int:
    from obstacle_phase.model.onnx import export_onnx
    model = Path(args.model)
    if not model.exists():
        raise FileNotFoundError(f"{model}: not found")
    out = Path(args.out) if args.out else model.with_suffix(".onnx")
    check_outputs("export-onnx", [("--out", out)], [("MODEL.pt", model)])
    print(export_onnx(model, out))
    return 0


# ------------------------------------------------------------------------------------------------ replay
DEFAULT_MODEL = "results/model/seed0/model.onnx"


def _controller_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--model", default=DEFAULT_MODEL, metavar="MODEL",
                   help=f"the predictor: .onnx (onnxruntime, no torch) or .pt (default {DEFAULT_MODEL})")
    p.add_argument("--leg-length-mm", type=float, default=None,
                   help="the wearer's leg length, mm (default: the recording's)")
    p.add_argument("--trigger", choices=("flag", "ankle", "both"), default="ankle",
                   help="how a crossing is announced: the sound ankle's rise (default; a recording carries no "
                        "flag), a flag, or both")
    p.add_argument("--trigger-ankle-rise-mm", type=float, default=None,
                   help="sound-ankle rise above ground that triggers a crossing, mm (default 200)")
    # no argparse choices: PhaseConfig checks the value against its EstimatorMethod (one list of the methods,
    # and building the parser does not import the phase package and numba)
    p.add_argument("--phase-method", default=None, metavar="METHOD",
                   help="the crossing's progress estimator (phase.method): tracker (default) or paper (the "
                        "paper's DTW estimator)")


def _controller_config(args: argparse.Namespace, leg_length_mm: float):
    from obstacle_phase.control import ControllerConfig

    # (a given 0 is the user's value, refused by the config; only a missing one is the recording's)
    leg = args.leg_length_mm if args.leg_length_mm is not None else leg_length_mm
    kw = {"leg_length_mm": float(leg), "trigger": args.trigger}
    if args.trigger_ankle_rise_mm is not None:
        kw["trigger_ankle_rise_mm"] = float(args.trigger_ankle_rise_mm)
    if args.phase_method is not None:
        from obstacle_phase.phase.config import PhaseConfig

        kw["phase"] = PhaseConfig(method=args.phase_method)
    return ControllerConfig(**kw)


def _load_model(path_text: str):
    from obstacle_phase.model.onnx import load_predictor

    path = Path(path_text)
    if not path.exists():
        hint = " (export it: obstacle-phase export-onnx results/model/seed0/model.pt)" if path.suffix == ".onnx" else ""
        raise FileNotFoundError(f"{path}: model not found{hint}")
    return load_predictor(path)


def _replay_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("recording", metavar="RECORDING.mcap", help="a trial recording (obstacle-phase import)")
    p.add_argument("--out", required=True, metavar="REPLAY.mcap",
                   help="output: the recording's channels + the controller's (open in Foxglove with "
                        "docs/foxglove_layout.json)")
    p.add_argument("--figure", default=None, metavar="PNG",
                   help="also draw the replay (default results/figures/replay_<trial>.png; 'none' to skip)")
    _controller_arguments(p)


def _replay_run(args: argparse.Namespace) -> int:
    from obstacle_phase.control.replay import replay_recording
    from obstacle_phase.io.mcap_format import summarize_recording
    rec = Path(args.recording)
    if not rec.exists():
        raise FileNotFoundError(f"{rec}: not found")
    s = summarize_recording(rec)
    trial = str(s["trial_id"]).replace("/", "_")
    figure = None if args.figure == "none" else Path(args.figure or f"results/figures/replay_{trial}.png")
    check_outputs("replay", [("--out", args.out), ("--figure", figure)], [("RECORDING", rec), ("--model", args.model)])
    predictor = _load_model(args.model)
    res = replay_recording(rec, predictor, Path(args.out), _controller_config(args, s["meta"]["leg_length_mm"]),
                           figure=figure)
    print(f"{res['trial_id']}: {res['frames']} frames, {res['swings']} swings, {res['crossings']} crossing(s) "
          f"entered, {len(res['faults'])} fault reason(s){': ' + '; '.join(res['faults']) if res['faults'] else ''}")
    for p in res["written"]:
        print(p)
    return 0


# -------------------------------------------------------------------------------------------- osl-replay
def _osl_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("recording", metavar="RECORDING.mcap", help="a trial recording standing in for the IMUs")
    p.add_argument("--offline", action="store_true",
                   help="actuators in opensourceleg's offline mode (no hardware); without it the real knee "
                        "actuator follows the controller (a bench test on the leg)")
    p.add_argument("--log", default="osl_knee_log.csv", metavar="CSV",
                   help="every commanded knee position (default osl_knee_log.csv)")
    p.add_argument("--rate-hz", type=float, default=150.0, help="loop rate, Hz (default 150)")
    p.add_argument("--port", default="/dev/ttyACM0", help="knee actuator's serial port (not used --offline)")
    p.add_argument("--gear-ratio", type=float, default=41.4, help="knee actuator's gear ratio (OSL: 41.4)")
    p.add_argument("--knee-zero-rad", type=float, default=0.0,
                   help="actuator output position of the straight knee after homing, rad")
    p.add_argument("--max-s", type=float, default=None, help="stop after this long, s (default: whole recording)")
    _controller_arguments(p)


def _osl_run(args: argparse.Namespace) -> int:
    from obstacle_phase.control.osl import (
        RecordingSource,
        check_actuator_arguments,
        osl_replay,
        require_opensourceleg,
    )

    check_actuator_arguments(rate_hz=args.rate_hz, gear_ratio=args.gear_ratio, knee_zero_rad=args.knee_zero_rad,
                             max_s=args.max_s)
    rec = Path(args.recording)
    if not rec.exists():
        raise FileNotFoundError(f"{rec}: not found")
    check_outputs("osl-replay", [("--log", args.log)], [("RECORDING", rec), ("--model", args.model)])
    require_opensourceleg()
    predictor = _load_model(args.model)
    leg = RecordingSource(rec).meta.leg_length_mm
    res = osl_replay(rec, predictor, Path(args.log), offline=args.offline, rate_hz=args.rate_hz,
                     config=_controller_config(args, leg), port=args.port, gear_ratio=args.gear_ratio,
                     knee_zero_rad=args.knee_zero_rad, max_s=args.max_s)
    print(f"{res['ticks']} ticks at {res['rate_hz']:g} Hz ({'offline' if args.offline else 'actuator ' + args.port}): "
          f"{res['crossings']} crossing(s) entered, {len(res['faults'])} fault reason(s); controller step p50 "
          f"{res['step_p50_us']:.0f} us, p99 {res['step_p99_us']:.0f} us")
    print(res["log"])
    return 0


#: name -> subcommand; later stages add their entries here
SUBCOMMANDS: dict[str, Subcommand] = {
    "import": Subcommand("turn a mocap export (.trc/.c3d) and an Xsens export into data/raw/<subject>/<trial>.mcap",
                         _import_arguments, _import_run),
    "info": Subcommand("print a recording's channels, frame counts, rates and duration",
                       _info_arguments, _info_run),
    "datasets": Subcommand("list the public crossing datasets in data/external, or fetch one (git or --from DIR)",
                           _datasets_arguments, _datasets_run),
    "rulegraph": Subcommand("write the workflow's rule graph (mermaid) into README.md, or --check it",
                            _rulegraph_arguments, _rulegraph_run),
    "export-onnx": Subcommand("write MODEL.onnx (onnxruntime, no torch needed to predict) from a trained model.pt",
                              _export_onnx_arguments, _export_onnx_run),
    "replay": Subcommand("run the crossing controller over a recording: REPLAY.mcap (+ a figure) with every decision",
                         _replay_arguments, _replay_run),
    "osl-replay": Subcommand("drive the controller in the Open-Source Leg's SoftRealtimeLoop from a recording "
                             "(--offline: no hardware); logs every knee command", _osl_arguments, _osl_run),
}


ROOT_HELP = ("the workflow folder (a checkout or copy of the workflow): every relative path of a command, "
             "its defaults (data/raw, data/external, results/...) and the paths given on the command line, is "
             "taken from it, as if the command were started there (default: the working directory)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="obstacle-phase", description="Obstacle-crossing gait phase and trajectory tools.",
        epilog="Paths: the commands read and write below the working directory (data/raw, data/external, "
               "results/), not below the installed package: run them in the workflow folder, or pass --root.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument("--root", metavar="DIR", default=None, help=ROOT_HELP)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, cmd in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=cmd.help, description=cmd.help)
        cmd.add_arguments(p)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 a reported error, 2 bad usage).

    With ``--root DIR`` the command runs in ``DIR`` (and the working directory is restored afterwards)."""
    args = build_parser().parse_args(argv)
    cwd = os.getcwd()
    try:
        if args.root is not None:
            if not os.path.isdir(args.root):
                raise FileNotFoundError(f"--root {args.root}: not a folder (expected the workflow folder)")
            os.chdir(args.root)
        return SUBCOMMANDS[args.command].run(args)
    except UserFacingError as exc:
        text = " ".join(str(exc).split())
        print(f"error: {text}", file=sys.stderr)
        return 1
    finally:
        os.chdir(cwd)


if __name__ == "__main__":
    sys.exit(main())
