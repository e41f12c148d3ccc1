"""The generator's validation against the real crossings lives in :mod:`obstacle_phase.synth.validation`;
this name is the same module (every name, private ones too), kept for existing imports."""

import sys

from obstacle_phase.synth import validation as _validation

sys.modules[__name__] = _validation
