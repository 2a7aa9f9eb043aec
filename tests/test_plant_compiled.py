"""The harness-side compiled plant (pyharness/csim) against the Python model of
pyharness.plant, the reference: same state, disturbance torques and accumulated torque."""

from __future__ import annotations

import numpy as np
import pytest

from pyharness import csim
from pyharness.environment.space_environment import SpaceEnvironment
from pyharness.plant import Plant, initial_state, simulate
from pyharness.vehicles import load_vehicle

pytestmark = pytest.mark.skipif(not csim.available(), reason="compiled plant not built (make setup)")


def _run(vehicle_name: str, compiled: bool, dipole: bool = False):
    v = load_vehicle(vehicle_name)
    state = initial_state(v, q=(0.9, 0.1, -0.3, 0.3), w_B_rad_s=(0.01, -0.02, 0.005), h_w_B_Nms=(1e-3, 0, -1e-3)
                          if v.wheels is not None else (0, 0, 0))
    if vehicle_name == "nanosat_B":   # a full inertia tensor
        J = np.asarray(v.inertia_kgm2) + np.array([[0, 8e-4, -5e-4], [8e-4, 0, 3e-4], [-5e-4, 3e-4, 0]])
        from dataclasses import replace
        v = replace(v, inertia_kgm2=J)
    rng = np.random.default_rng(3)

    def ctrl(t, m):
        from pyharness.plant import Command
        return Command(rng.normal(scale=3e-4, size=3), rng.normal(scale=0.5, size=3) if dipole else None)

    return simulate(Plant(v, state), SpaceEnvironment.for_vehicle(v), ctrl, 30.0, compiled=compiled)


@pytest.mark.parametrize("vehicle", ["nanosat_A", "nanosat_B", "sail_A"])
def test_compiled_plant_matches_python_model(vehicle):
    a = _run(vehicle, False, dipole=vehicle == "sail_A")
    b = _run(vehicle, True, dipole=vehicle == "sail_A")
    # the same expressions in the same order: agreement to double rounding
    for x, y in ((a.q, b.q), (a.w_B_rad_s, b.w_B_rad_s), (a.h_w_B_Nms, b.h_w_B_Nms), (a.r_I_m, b.r_I_m)):
        assert np.allclose(x, y, rtol=1e-12, atol=1e-15 * max(1.0, float(np.max(np.abs(x)))))
    assert np.allclose(a.accumulated_torque_Nms, b.accumulated_torque_Nms, rtol=1e-12, atol=1e-18)
    for k in a.disturbance_torques_Nm:
        assert np.allclose(a.disturbance_torques_Nm[k], b.disturbance_torques_Nm[k], rtol=1e-12, atol=1e-20)
    assert np.allclose(a.magnetorquer_torque_Nm, b.magnetorquer_torque_Nm, rtol=1e-12, atol=1e-20)
    assert np.any(a.disturbance_torques_Nm["gravity_gradient"] != 0.0)
