"""A recording through the controller, written as MCAP beside the recording's own channels.

``replay_recording("trial.mcap", predictor, "replay.mcap")`` reads the recording, derives the controller's
inputs exactly as the workflow does (:func:`obstacle_phase.kinematics.trial_angles`: trailing thigh and knee
from the markers, the sound ankle's height from its IMU by strapdown integration with zero-velocity updates;
that height is computed over the whole recording, so it is the offline estimate, not a causal one), steps a
:class:`~obstacle_phase.control.CrossingController` on every mocap frame and writes ``replay.mcap``: every
channel of the recording copied unchanged (same schemas, same timestamps), plus

``/control/inputs`` (schema ``obstacle_phase.ControlInputs``)
    per frame: ``t_s``, ``thigh_deg``, ``knee_deg`` (measured), ``ankle_height_mm`` (what the controller saw);
``/control/command`` (``obstacle_phase.ControlCommand``)
    per frame: ``state`` and ``state_code`` (0 stance, 1 level swing, 2 crossing, 3 fault), ``knee_set_point_deg``,
    ``progress``, ``valid``, ``reason``, ``armed``, ``trigger``, ``crossing_index``, ``ankle_rise_mm``;
``/control/match`` (``obstacle_phase.ControlMatch``)
    per crossing frame: the estimator's best match ``match_end``, ``cost_deg``, ``t_y_deg``, ``s_y``, ``s_x``;
``/control/prediction`` (``obstacle_phase.ControlPrediction``)
    one message per crossing entry: ``crossing_index``, the predicted ``thigh_deg`` and ``knee_deg`` arrays
    (over the swing, ``out_length`` points) and ``entry_us``.

Every control message is stamped with its frame's mocap time (ns), like ``/mocap/markers``, so Foxglove shows
the raw signals and every decision on one time axis (``docs/foxglove_layout.json`` opens them as plots).
The file is written to a temporary name and renamed: an error leaves no partial output.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from obstacle_phase.control.config import ControllerConfig
from obstacle_phase.control.controller import STATES, CrossingController

_JSON_SCHEMA = "https://json-schema.org/draft/2020-12/schema"
_NUM = {"type": "number"}
_NUM_OR_NULL = {"type": ["number", "null"]}


def _schema(title: str, description: str, props: dict) -> dict:
    return {"$schema": _JSON_SCHEMA, "title": title, "description": description, "type": "object",
            "properties": props, "required": list(props)}


SCHEMAS = {
    "/control/inputs": _schema("obstacle_phase.ControlInputs", "What the controller saw at one mocap frame.", {
        "t_s": _NUM, "thigh_deg": _NUM_OR_NULL, "knee_deg": _NUM_OR_NULL, "ankle_height_mm": _NUM_OR_NULL}),
    "/control/command": _schema("obstacle_phase.ControlCommand", "The controller's output at one frame.", {
        "t_s": _NUM, "state": {"type": "string", "enum": list(STATES)},
        "state_code": {"type": "integer", "description": "0 stance, 1 level_swing, 2 crossing, 3 fault"},
        "knee_set_point_deg": _NUM, "progress": _NUM, "valid": {"type": "boolean"}, "reason": {"type": "string"},
        "armed": {"type": "boolean"}, "trigger": {"type": "string"}, "crossing_index": {"type": "integer"},
        "ankle_rise_mm": _NUM_OR_NULL}),
    "/control/match": _schema("obstacle_phase.ControlMatch", "The crossing estimator's best match (DTW).", {
        "t_s": _NUM, "match_end": {"type": "integer"}, "cost_deg": _NUM, "t_y_deg": _NUM, "s_y": _NUM, "s_x": _NUM}),
    "/control/prediction": _schema("obstacle_phase.ControlPrediction",
                                   "The predictor's trajectories at a crossing entry (deg over the swing).", {
        "t_s": _NUM, "crossing_index": {"type": "integer"},
        "thigh_deg": {"type": "array", "items": _NUM}, "knee_deg": {"type": "array", "items": _NUM},
        "entry_us": _NUM}),
}


def _num(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def recording_inputs(path: Path | str, angles_cfg=None):
    """``(recording, DataFrame t_s, thigh_deg, knee_deg, ankle_height_mm)`` of one recording (mocap frames)."""
    from obstacle_phase.config import AnglesConfig
    from obstacle_phase.io.mcap_format import read_recording
    from obstacle_phase.kinematics import trial_angles

    rec = read_recording(path)
    return rec, trial_angles(rec, angles_cfg or AnglesConfig())


def run_controller(controller: CrossingController, t_s, thigh_deg, ankle_height_mm, knee_deg=None,
                   flags=None) -> tuple[list, list]:
    """Step ``controller`` over the arrays; returns (commands, predictions): one ``Command`` per sample and a
    ``(t_s, crossing_index, thigh_deg, knee_deg, entry_us)`` per crossing entry."""
    cmds, preds = [], []
    n = len(t_s)
    for i in range(n):
        c = controller.step(t_s[i], thigh_deg[i], ankle_height_mm[i],
                            crossing_flag=bool(flags[i]) if flags is not None else False,
                            knee_deg=None if knee_deg is None else knee_deg[i])
        cmds.append(c)
        if c.entered and controller.prediction is not None:
            th, kn = controller.prediction
            preds.append((c.t_s, c.crossing_index, th, kn, c.entry_us))
    return cmds, preds


def write_replay(source: Path | str, out: Path | str, inputs, commands: list, predictions: list) -> Path:
    """``out``: every channel of ``source`` copied, plus the control channels (module docstring)."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    source, out = Path(source), Path(out)
    if out.resolve() == source.resolve():
        from obstacle_phase.errors import DataError

        raise DataError(f"{out}: the replay would overwrite its recording; expected another --out path")
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    try:
        umask = os.umask(0)  # mkstemp creates 0600; a replay is a file like any other: the umask decides
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as fh, open(source, "rb") as src:
            w = Writer(fh)
            w.start(profile="", library="obstacle_phase.control.replay")
            schema_ids, channel_ids = {}, {}
            for schema, channel, message in make_reader(src).iter_messages(log_time_order=False):
                if channel.id not in channel_ids:
                    if schema is not None and schema.id not in schema_ids:
                        schema_ids[schema.id] = w.register_schema(schema.name, schema.encoding, schema.data)
                    channel_ids[channel.id] = w.register_channel(
                        channel.topic, channel.message_encoding, schema_ids[schema.id] if schema else 0,
                        dict(channel.metadata))
                w.add_message(channel_ids[channel.id], log_time=message.log_time,
                              publish_time=message.publish_time, sequence=message.sequence, data=message.data)
            ch = {}
            for topic, s in SCHEMAS.items():
                sid = w.register_schema(s["title"], "jsonschema", json.dumps(s).encode())
                ch[topic] = w.register_channel(topic, "json", sid)

            def put(topic, t, body, seq):
                ns = max(0, round(float(t) * 1e9))
                w.add_message(ch[topic], log_time=ns, publish_time=ns, sequence=seq,
                              data=json.dumps(body, allow_nan=False).encode())

            t_arr = np.asarray(inputs["t_s"], float)
            th, kn, an = (np.asarray(inputs[k], float) for k in ("thigh_deg", "knee_deg", "ankle_height_mm"))
            k_match = 0
            for i, c in enumerate(commands):
                t = float(t_arr[i])
                put("/control/inputs", t, {"t_s": t, "thigh_deg": _num(th[i]), "knee_deg": _num(kn[i]),
                                           "ankle_height_mm": _num(an[i])}, i)
                put("/control/command", t, {
                    "t_s": t, "state": c.state, "state_code": STATES.index(c.state),
                    "knee_set_point_deg": float(c.knee_set_point_deg), "progress": float(c.progress),
                    "valid": bool(c.valid), "reason": c.reason, "armed": bool(c.armed), "trigger": c.trigger,
                    "crossing_index": int(c.crossing_index), "ankle_rise_mm": _num(c.ankle_rise_mm)}, i)
                if c.state == "crossing" or c.entered:
                    p = tuple(c.match_params) + (0.0, 1.0, 0.0)[len(c.match_params):]
                    put("/control/match", t, {"t_s": t, "match_end": int(c.match_end),
                                              "cost_deg": float(c.match_cost_deg), "t_y_deg": float(p[0]),
                                              "s_y": float(p[1]), "s_x": float(p[2])}, k_match)
                    k_match += 1
            for j, (t, idx, pth, pkn, us) in enumerate(predictions):
                put("/control/prediction", t, {"t_s": float(t), "crossing_index": int(idx),
                                               "thigh_deg": [float(x) for x in pth],
                                               "knee_deg": [float(x) for x in pkn], "entry_us": float(us)}, j)
            w.finish()
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return out


def replay_recording(recording: Path | str, predictor, out: Path | str, config: ControllerConfig | None = None,
                     figure: Path | str | None = None, angles_cfg=None) -> dict:
    """Run the controller over ``recording`` and write ``out`` (and ``figure``, a PNG, when given).

    ``config.leg_length_mm`` is taken from the recording's metadata when ``config`` is None. Returns a summary:
    trial id, frames, crossings entered, swings, faults (with their reasons) and the paths written.
    """
    rec, df = recording_inputs(recording, angles_cfg)
    if config is None:
        config = ControllerConfig(leg_length_mm=float(rec.meta.leg_length_mm))
    ctl = CrossingController(predictor, config)
    inputs = {k: df[k].to_numpy(float) for k in ("t_s", "thigh_deg", "knee_deg", "ankle_height_mm")}
    cmds, preds = run_controller(ctl, inputs["t_s"], inputs["thigh_deg"], inputs["ankle_height_mm"],
                                 knee_deg=inputs["knee_deg"])
    written = [write_replay(recording, out, inputs, cmds, preds)]
    trial_id = rec.meta.trial_id
    if figure is not None:
        from obstacle_phase.figures.replay import plot_replay

        written.append(plot_replay(inputs, cmds, preds, trial_id, Path(figure), method=config.phase.method))
    reasons = sorted({c.reason for c in cmds if c.state == "fault"})
    return {"trial_id": trial_id, "frames": len(cmds), "crossings": len(preds),
            "swings": max((c.swing_count for c in cmds), default=0), "faults": reasons,
            "written": [str(p) for p in written]}
