"""The vehicle gain design rule (pyharness/gain_design.py): its caps and scaling, the stored
per-vehicle parameters, and a default path that does not depend on a scenario's name."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from pyharness import closed_loop as cl
from pyharness import gain_design as gd
from pyharness.vehicles import load_vehicle


@pytest.mark.parametrize("vehicle", ["nanosat_A", "nanosat_B"])
def test_design_rule_scaling_and_caps(vehicle):
    v = load_vehicle(vehicle)
    p = gd.params_for(vehicle, "qf")
    assert p != gd.DesignParams() or gd.stored()["vehicles"][vehicle]["qf"]   # a stored tuning exists
    g = {T: gd.design(v, T, 20.0, 0.1, p) for T in (60.0, 120.0, 300.0, 600.0)}
    w = {T: math.sqrt(g[T]["k_q_qf"] / 2.0) for T in g}
    a = v.wheels.max_torque_Nm / max(v.inertia_kgm2.diagonal())
    for T in g:   # torque-authority and control-period caps, damping
        assert w[T] <= math.sqrt(2.0 * a / p.theta_sat_rad) * (1 + 1e-12) and w[T] * 0.1 <= gd.W_DT_MAX
        assert g[T]["k_w_qf"] == pytest.approx(2.0 * p.zeta_qf * w[T])
        assert 0.0 < g[T]["i_max"] <= v.wheels.max_torque_Nm and g[T]["k_i_qf"] > 0.0
    assert w[120.0] >= w[300.0] == w[600.0]          # slower for longer T, down to the cap of T_qf_cap
    assert w[300.0] == pytest.approx(p.c_T / p.T_qf_cap_s)
    hold = gd.design(v, 120.0, 20.0, 0.1, gd.params_for(vehicle, "natural"))
    assert math.sqrt(hold["k_q_track"] / 2.0) == pytest.approx(gd.params_for(vehicle, "natural").c_tau / 20.0)


def test_default_gains_do_not_depend_on_the_scenario_name():
    sc = cl.scenario("NM-A")
    renamed = replace(sc, name="my manoeuvre")
    a = cl.run(sc, "qf", keep_record=False)
    b = cl.run(renamed, "qf", keep_record=False)
    assert a.gains == b.gains and a.accumulated_torque_Nms == b.accumulated_torque_Nms and a.meets_constraints
    tuned = cl.run(sc, "qf", gains="thesis-tuned", keep_record=False)
    assert tuned.gains != a.gains     # the per-case table gains are only taken on request
