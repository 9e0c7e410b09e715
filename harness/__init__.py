"""icerisk harness: everything that flies (JSBSim session, native model, pilot, campaigns).

Public entry points: :func:`harness.trim` (trim the aircraft at a flight condition) and
:func:`harness.modes` (its classical modes from the linearised model), both defined in
:mod:`harness.trim`.
"""

from harness.trim import modes, trim

__version__ = "0.1.0"
__all__ = ["__version__", "modes", "trim"]
