"""Independent double-precision reference for the geoslew guidance (docs/derivations.md).

Written from the formulas, never from the C flight code, so that the C can be checked
against it:

- :mod:`.quat`     quaternion algebra (scalar-first Hamilton, body -> inertial);
- :mod:`.natural`  axisymmetric natural motion, explicit formulas (docs/derivations.md §2);
- :mod:`.spin`     spin repointing, pure spin, theoretical torque, F2 (docs/derivations.md §3-§5);
- :mod:`.plan`     brute-force exact-root planners and the thesis's global optimiser
                   (docs/derivations.md §6), to check the onboard planner;
- :mod:`.eigen`    eigen-axis rate-limited bang-coast-bang slew (docs/derivations.md §14).

The numerical truth they are tested against is :mod:`pyharness.truth`.
"""

import importlib
from typing import Any

__all__ = ["quat", "natural", "spin", "plan", "eigen"]


def __getattr__(name: str) -> Any:
    """Import the submodules on first use (plan needs scipy.optimize: keep it off the
    start-up path of the command line)."""
    if name in __all__:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
