"""The continuous-gait obstacle-crossing controller: NumPy and numba at run time, no torch.

::

    from obstacle_phase.control import ControllerConfig, CrossingController
    from obstacle_phase.model.onnx import OnnxPredictor
    ctl = CrossingController(OnnxPredictor.load("model.onnx"), ControllerConfig(leg_length_mm=880.0))
    cmd = ctl.step(t_s, thigh_deg, ankle_height_mm)   # cmd.state, cmd.knee_set_point_deg, cmd.reason, ...

:mod:`~obstacle_phase.control.controller` (the FSM), :mod:`~obstacle_phase.control.config`,
:mod:`~obstacle_phase.control.replay` (a recording through the controller, MCAP and figure out) and
:mod:`~obstacle_phase.control.osl` (the Open-Source Leg adapter, ``[osl]`` extra).
"""

from obstacle_phase.control.config import ControllerConfig, normative_level_swing
from obstacle_phase.control.controller import STATES, Command, CrossingController

__all__ = ["STATES", "Command", "ControllerConfig", "CrossingController", "normative_level_swing"]
