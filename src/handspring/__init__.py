"""handspring: fast planar simulation of gymnasts in contact with apparatus.

Layers (nothing flows back up): ``spec`` builds a model description,
``engine`` holds the compiled flat-array model and forward dynamics,
``forces`` the force elements, ``integrate`` the compiled hybrid integrator,
``models`` the papers' models, ``trials`` the trial files, ``viz`` the plots,
``cli`` the command line.
"""

__version__ = "0.1.0"

import warnings as _warnings

from numba.core.errors import NumbaIRAssumptionWarning as _NumbaIRAssumptionWarning

# numba's own pedantic IR check (it asks to be reported) flags the small overloads the kernels
# inline, the fused-subtree hooks of engine/fused.py, while it compiles them; the compiled code
# is right (tests/engine/test_fused.py). It names the kernel's file, not a module, so the
# category is ignored as a whole.
_warnings.filterwarnings("ignore", category=_NumbaIRAssumptionWarning)
