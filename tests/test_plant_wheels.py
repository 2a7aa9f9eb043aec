"""Reaction-wheel limits are never exceeded, whatever the commands (hypothesis)."""

import numpy as np
from hypothesis import given, settings, strategies as st

from pyharness.environment import SpaceEnvironment
from pyharness.plant import Plant, initial_state, simulate
from pyharness.vehicles import load_vehicle

NANOSAT = load_vehicle("nanosat_B")
SPEC = NANOSAT.wheels
DT = 0.1
CYCLES = 15
EPS = 1e-15

torque = st.floats(-5e-3, 5e-3, allow_nan=False)
commands = st.lists(st.lists(torque, min_size=3, max_size=3), min_size=CYCLES, max_size=CYCLES)
momentum = st.floats(-SPEC.max_momentum_Nms, SPEC.max_momentum_Nms)
rate = st.floats(-0.2, 0.2)


def _run(mode, cmds, h0, w0, disturbances):
    env = SpaceEnvironment.for_vehicle(NANOSAT)
    env = env if disturbances else env.ideal()
    plant = Plant(NANOSAT, initial_state(NANOSAT, w_B_rad_s=w0, h_w_B_Nms=h0), wheel_limit_mode=mode)
    sequence = iter(np.array(cmds))
    return simulate(plant, env, lambda t, m: next(sequence), CYCLES * DT, control_dt_s=DT, substeps=2)


def _at_momentum_limit(rec):
    """(N, 3) True where the momentum limit cut the motor torque in that cycle."""
    end = rec.h_w_B_Nms[1:]
    return np.abs(np.abs(end) - SPEC.max_momentum_Nms) <= 1e-12


@settings(max_examples=40, deadline=None)
@given(commands, st.lists(momentum, min_size=3, max_size=3), st.lists(rate, min_size=3, max_size=3),
       st.sampled_from(["body_torque", "motor_torque"]), st.booleans())
def test_wheel_limits_hold_under_any_command(cmds, h0, w0, mode, disturbances):
    rec = _run(mode, cmds, h0, w0, disturbances)
    # momentum (speed) limit: always, at every cycle boundary, and h_w is linear inside a cycle
    assert np.all(np.abs(rec.h_w_B_Nms) <= SPEC.max_momentum_Nms + EPS)
    limited = rec.wheel_torque_on_body_Nm if mode == "body_torque" else rec.wheel_motor_torque_Nm
    free = ~_at_momentum_limit(rec)
    # torque limit, and rate limit between consecutive cycles, wherever the momentum limit did not act
    assert np.all((np.abs(limited) <= SPEC.max_torque_Nm + EPS) | ~free)
    previous = np.vstack([np.zeros(3), limited[:-1]])
    step = SPEC.torque_rate_limit_Nm_s * DT
    ok = np.abs(limited - previous) <= step + 1e-15
    assert np.all(ok | ~free)
    # the motor torque is the momentum change
    np.testing.assert_allclose(-np.diff(rec.h_w_B_Nms, axis=0) / DT, rec.wheel_motor_torque_Nm, atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.lists(st.floats(-9e-4, 9e-4), min_size=3, max_size=3), min_size=CYCLES, max_size=CYCLES))
def test_commands_within_the_limits_are_applied_exactly(steps):
    """Commands under the torque limit that change by less than the rate limit per cycle,
    from wheels far from their momentum limit, are applied unchanged (body-torque mode)."""
    cmds = np.clip(np.cumsum(np.array(steps), axis=0), -9e-4, 9e-4)   # clipping keeps steps <= 9e-4
    assert np.all(np.abs(np.diff(np.vstack([np.zeros(3), cmds]), axis=0)) <= SPEC.torque_rate_limit_Nm_s * DT)
    rec = _run("body_torque", cmds.tolist(), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], False)
    np.testing.assert_allclose(rec.wheel_torque_on_body_Nm, cmds, rtol=0, atol=1e-18)
