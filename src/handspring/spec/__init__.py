"""Builder layer: describe a planar model in Python, compile it to flat arrays."""

import warnings as _warnings

from numba.core.errors import NumbaIRAssumptionWarning as _NumbaIRAssumptionWarning

from handspring.spec.compile import ModelIndex, compile_model
from handspring.spec.elements import (
    Body,
    Constant,
    CoordinateLimit,
    CoordinateSpring,
    FunctionOf,
    ModelSpec,
    MuscleLine,
    Planar,
    PointContact,
    PointSpring,
    Prismatic,
    PseudoCoulombFriction,
    Revolute,
    TimeFunction,
    TorqueActuator,
    TwoStateFriction,
)

__all__ = [
    "Body", "Constant", "CoordinateLimit", "CoordinateSpring", "FunctionOf", "ModelIndex", "ModelSpec", "MuscleLine", "Planar",
    "PointContact", "PointSpring", "Prismatic", "PseudoCoulombFriction", "Revolute", "TimeFunction", "TorqueActuator",
    "TwoStateFriction", "compile_model",
]

# numba's own pedantic IR check (it asks to be reported) flags the small kernels the others
# inline, the fused-subtree hooks of engine/fused.py, while it compiles them; the compiled code
# is right (tests/dynamics/test_fusion.py). It names the kernel's file, not a module, so the
# category is ignored as a whole, here, where every model is built before its kernels compile.
_warnings.filterwarnings("ignore", category=_NumbaIRAssumptionWarning)
