"""Harness-side compiled plant (issue 11, simulation speed): the right-hand side,
disturbance torques and RK4 of `pyharness.plant` in C (`plant_rhs.c`, built by
`pyharness/csim/_build.py` into `_plant_c`). The Python model in `pyharness.plant` is the
reference; `tests/test_plant_compiled.py` checks the two against each other.
`available()` is False when the extension has not been built; the plant then runs the
Python model."""

from __future__ import annotations

from pyharness.environment.constants import EARTH_ROTATION_RATE_RAD_S

try:  # pragma: no cover - depends on the build
    from pyharness.csim._plant_c import ffi, lib
except ImportError:  # pragma: no cover
    ffi = lib = None

NF_MAX = 16


def available() -> bool:
    return lib is not None


def pack_constants(c) -> list[float]:
    """Flat constants of plant_rhs.c from a `plant._Constants`."""
    if len(c.faces) > NF_MAX:
        raise ValueError(f"the compiled plant takes at most {NF_MAX} faces, got {len(c.faces)}")
    out = [*c.j, *c.j_inv, c.mu, c.j2_coef, float(c.gravity_gradient), float(c.magnetic), float(c.drag),
           float(c.ideal_sail), c.mass, c.drag_coefficient, *c.cop, *c.residual_dipole, *c.sail_normal,
           EARTH_ROTATION_RATE_RAD_S, float(len(c.faces))]
    for f in c.faces:
        out.extend(f)
    return out


class CompiledPlant:
    """Buffers for one run: constants, held values, state."""

    def __init__(self, constants) -> None:
        vals = pack_constants(constants)
        self.c = ffi.new("double[]", vals)
        self.h = ffi.new("double[18]")
        self.y = ffi.new("double[17]")
        self.d = ffi.new("double[18]")

    def set_held(self, held, zero3) -> None:
        h = self.h
        h[0], h[1], h[2] = held.field_I
        h[3] = held.density
        h[4], h[5], h[6] = held.sun_to_sc_I
        h[7] = held.srp_pressure
        h[8], h[9], h[10] = held.motor
        h[11], h[12], h[13] = held.actuator
        h[14], h[15], h[16] = held.dipole
        h[17] = 0.0 if held.dipole is zero3 else 1.0

    def rk4(self, y: list, step: float, n: int) -> list:
        self.y[0:17] = y
        lib.gsh_plant_rk4(self.c, self.h, self.y, step, n)
        return list(self.y)

    def disturbances(self, y: list) -> tuple:
        self.y[0:17] = y
        lib.gsh_plant_disturbances(self.c, self.h, self.y, self.d)
        d = list(self.d)
        return tuple(tuple(d[3 * i:3 * i + 3]) for i in range(6))
