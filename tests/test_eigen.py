"""Eigen-axis rate-limited bang-coast-bang slew (include/geoslew/eigen.h, docs/derivations.md §14):
the C design and profile against the independent reference (pyharness/reference/eigen.py) on
all three builds, its limits, its arrival, and the flight module's eigen controller."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness import closed_loop as cl
from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError
from pyharness.reference import eigen as ref
from pyharness.reference import quat as rq

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
# float32: the profile's parameters carry ~1e-7 relative error, the angle ~1e-6 rad
# (phi up to pi, a few float operations); double ~1e-12
REL = {"float": 2e-5, "soft": 2e-5, "double": 1e-9}
ANG = {"float": 3e-6, "soft": 3e-6, "double": 1e-11}
# the C design takes its limits this much inside frac u_max, frac du_max (eigen.c GS_EIGEN_SHRINK)
SHRINK = {"float": 1 - 1e-5, "soft": 1 - 1e-5, "double": 1 - 1e-12}


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1).map(_unit)
inertias = st.lists(st.floats(0.005, 2.0), min_size=3, max_size=3)


@settings(max_examples=40, deadline=None)
@given(J=inertias, q_i=quats, q_f=quats, T=st.floats(5.0, 2000.0), u_max=st.floats(1e-4, 0.1),
       du_ratio=st.floats(1.0, 200.0), frac=st.floats(0.3, 1.0))
@pytest.mark.parametrize("build", list(BUILDS))
def test_design_matches_reference_and_keeps_its_limits(build, J, q_i, q_f, T, u_max, du_ratio, frac):
    b = BUILDS[build]
    du_max = u_max * du_ratio
    try:
        r = ref.design(J, u_max, du_max, q_i, q_f, T, frac, SHRINK[build])
    except ValueError:
        r = None
    try:
        p = b.eigen(J, u_max, du_max, q_i, q_f, T, frac)
    except GeoslewError as exc:
        # refused: only when the reference cannot fly it either (or at the edge of
        # reachability, where the coast is within rounding of zero)
        assert exc.name == "GS_ERR_RANGE"
        if r is not None and T - 2.0 * r.t_b >= 1e-4 * T:
            # the documented gyroscopic check: the bound |J_i e_i| a_pk + w_c^2 |(e x J e)_i|
            # (and its rate) over the limit
            Je, c = r.J * r.e, np.abs(np.cross(r.e, r.J * r.e))
            u_b = np.max(np.abs(Je)) * r.a_pk + r.w_c ** 2 * np.max(c)
            du_b = np.max(np.abs(Je)) * r.a_pk / r.t_r + 2 * r.w_c * r.a_pk * np.max(c)
            assert u_b > u_max * (1 - 1e-5) or du_b > du_max * (1 - 1e-5)
        return
    assert r is not None, "C accepted a slew the reference finds unreachable"
    P = p.params
    if r.theta < 1e-6:
        return
    assert abs(P["theta"] - r.theta) <= ANG[build]
    # the angle's absolute error (the Q30 relative rotation of the soft build: ~1e-9 per
    # component) is a relative error ANG / theta of everything designed from it
    rel = REL[build] + ANG[build] / r.theta
    assert abs(P["w_c"] - r.w_c) <= rel * r.w_c + 1e-12
    assert abs(P["t_b"] - r.t_b) <= rel * r.t_b + 1e-6 * T * (build != "double")
    assert 2.0 * P["t_b"] <= T
    # the reported peaks are within the limits, and so is the sampled reference torque
    assert P["u_peak"] <= u_max and P["du_peak"] <= du_max
    ts = np.concatenate([np.linspace(0.0, T, 401), np.linspace(0.0, P["t_b"], 101),
                         np.linspace(T - P["t_b"], T, 101)])
    # the knots (t_b, T - t_b, ...) and t itself are resolved to a few float ulps of T: a
    # sample next to a knot sees the neighbouring segment's slope over that time
    dt = 1e-6 * T if build != "double" else 1e-12 * T
    jerk = r.a_pk / r.t_r
    for t in ts[::7]:
        f, df, ddf = p.profile(float(t))
        rf, rdf, rddf = (float(x) for x in r.profile(t))
        assert abs(f - rf) <= ANG[build] + rel * abs(rf) + r.w_c * dt
        assert abs(df - rdf) <= rel * r.w_c + r.a_pk * dt + 1e-12
        assert abs(ddf - rddf) <= rel * r.a_pk + jerk * dt + 1e-12
    tau = r.body_torque(ts)
    assert np.max(np.abs(tau)) <= u_max * (1.0 + 1e-9)
    # torque rate: finite differences on a fine grid of the spin-up (its largest slope)
    tt = np.linspace(0.0, r.t_b, 2001)
    du = np.diff(r.body_torque(tt), axis=0) / np.diff(tt)[:, None]
    assert np.max(np.abs(du)) <= du_max * (1.0 + 1e-6)
    # arrival: q_f at T, at rest (also after T)
    for t in (T, T + 10.0):
        q, w, dw = p.eval(t)
        assert float(rq.angle_between(q, q_f)) <= 10 * ANG[build] + 2e-6 * (build != "double")
        assert np.all(w == 0.0) and np.all(dw == 0.0)
    q0, w0, _ = p.eval(0.0)
    assert float(rq.angle_between(q0, q_i)) <= 10 * ANG[build] + 2e-6 * (build != "double")
    assert np.all(w0 == 0.0)


@pytest.mark.parametrize("build", list(BUILDS))
def test_small_slew_takes_the_cubic_and_identity_gives_no_motion(build):
    b = BUILDS[build]
    J = [0.0109, 0.05, 0.05]
    q_f = [math.cos(0.005), 0.0, math.sin(0.005), 0.0]
    p = b.eigen(J, 1e-3, 1e-2, [1, 0, 0, 0], q_f, 120.0, 0.8)
    r = ref.design(J, 1e-3, 1e-2, [1, 0, 0, 0], q_f, 120.0, 0.8, SHRINK[build])
    assert p.params["iters"] > 0 and p.params["t_r"] == pytest.approx(p.params["t_b"] / 2, rel=1e-6)
    assert p.params["w_c"] == pytest.approx(r.w_c, rel=REL[build])
    z = b.eigen(J, 1e-3, 1e-2, [1, 0, 0, 0], [1, 0, 0, 0], 120.0, 0.8)
    assert z.params["theta"] == 0.0 and z.profile(50.0) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("build", list(BUILDS))
def test_track_ref_folds_the_feed_forward_into_the_rate(build):
    b = BUILDS[build]
    J = np.array([0.0109, 0.05, 0.05])
    p = b.eigen(J, 1e-3, 1e-2, [1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], 120.0, 0.8)
    r = ref.design(J, 1e-3, 1e-2, [1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], 120.0, 0.8, SHRINK[build])
    k_w, dt = 0.6, 0.1
    for t in (0.0, 0.3, 50.0, 119.5):
        q_d, w_d = p.track_ref(J, k_w, t, dt)
        q, w, _ = r.eval(t)
        acc = (float(r.profile(t + dt)[1]) - float(r.profile(t)[1])) / dt
        u_ff = J * r.e * acc + np.cross(w, J * w)
        assert np.allclose(w_d, w + u_ff / (k_w * J), atol=REL[build] * 0.05, rtol=0)
        assert float(rq.angle_between(q_d, q)) <= 10 * ANG[build] + 2e-6 * (build != "double")
    _, w_nf = p.track_ref(J, 0.0, 0.3, dt)
    assert np.allclose(w_nf, p.eval(0.3)[1])


def test_eigen_controller_nm_a_is_within_5_percent_of_the_motor_optimum():
    """NM-A, disturbance-free: motor-torque IN within 1.05x the optimum of docs/derivations.md
    §11 (1.449e-3 N m s), final constraints met, no fallback."""
    r = cl.run(cl.scenario("NM-A"), "eigen", environment="ideal", keep_record=False)
    assert r.meets_constraints and r.fallback == "none" and r.plan_status == 0
    assert r.accumulated_motor_torque_Nms <= 1.05 * 1.449e-3
    assert r.max_torque_Nm <= 1e-3


def test_eigen_controller_limits_and_config():
    sc = cl.scenario("NM-A")
    # wheel momentum below the slew's J_i |e_i| w_c: actuator-limit fallback to QF
    r = cl.run(sc, "eigen", environment="ideal", keep_record=False, fsw_overrides={"h_max": 1e-4})
    assert r.fallback == "limits"
    # a slew the torque limits cannot fly in T: the design's status, plan fallback
    r = cl.run(cl.scenario("NM-A", 2.0), "eigen", environment="ideal", keep_record=False)
    assert r.fallback == "plan" and r.plan_status == FLOAT.lib.GS_ERR_RANGE
    f = FLOAT.fsw(J=(0.0109, 0.05, 0.05))
    with pytest.raises(GeoslewError, match="GS_ERR_CONFIG"):
        f.command("eigen", [1, 0, 0, 0], 100.0, spin_v=0.01, end="spin")


@pytest.mark.parametrize("core", ["cortex-m4f", "cortex-m3"])
def test_eigen_flight_step_on_the_emulated_cores(core):
    """NM-A with the eigen-axis controller as emulated Cortex-M code (flight configuration:
    plan_reserve 0.5 s): every step within the issue's budget (3,000 M4F / 15,000 M3,
    measured 1,930 / 11,813), the run as on the host build the core matches (M4F: FLOAT,
    M3: SOFT, the same integer kernels), constraints met."""
    from pyharness import pil
    from tests._pil_common import require

    require(core)
    b = pil.PilBinding(core)
    sc = cl.scenario("NM-A")
    r = cl.run(sc, "eigen", binding=b, keep_record=False, environment="ideal")
    h = cl.run(sc, "eigen", binding=FLOAT if core == "cortex-m4f" else SOFT, keep_record=False, environment="ideal",
               plan_reserve_s=0.5, fsw_overrides={"plan_budget": 0})
    b.target.run("nop", "GS_TGT_NOP")   # the mailbox round trip, netted out as in geoslew bench
    overhead = b.target.last.instructions
    worst = max(s.instructions for s in b.last_fsw.stats) - overhead
    assert worst <= {"cortex-m4f": 3000, "cortex-m3": 15000}[core]
    assert r.meets_constraints and r.fallback == "none" and r.fsw_faults == 0
    assert r.accumulated_motor_torque_Nms == pytest.approx(h.accumulated_motor_torque_Nms, rel=1e-3)
    qh, qr = np.array(h.final_q), np.array(r.final_q)
    assert 2.0 * np.arccos(min(1.0, abs(float(qh @ qr)))) <= 1e-5


def test_table_optimum_fills_the_eigen_axis_column(monkeypatch):
    """`geoslew table optimum` assembly (the ten optimum solves replaced by a fixed figure,
    the flown runs real): the eigen-axis column is the eigen controller's IN in each
    accounting and eigen_axis/opt its ratio."""
    from types import SimpleNamespace

    from pyharness import optimum as opt
    from pyharness.commands import table_optimum

    monkeypatch.setattr(opt, "solve", lambda m, acc, starts=1: SimpleNamespace(
        in_nms=1.449e-3, primer={"test": "ipopt_kkt"}, status="ok"))
    _, header, rows, _ = table_optimum.build(progress=False, cases=["NM-A"])
    assert all(len(r) == len(header) for r in rows)
    r = cl.run(cl.scenario("NM-A"), "eigen", environment="ideal", keep_record=False)
    col, ratio = header.index("eigen_axis"), header.index("eigen_axis/opt")
    body, motor = rows
    assert body[col] == r.accumulated_torque_Nms and motor[col] == r.accumulated_motor_torque_Nms
    assert motor[ratio] == pytest.approx(r.accumulated_motor_torque_Nms / 1.449e-3) and motor[ratio] <= 1.05


@pytest.mark.parametrize("build", list(BUILDS))
def test_cubic_converges_when_newton_lands_on_the_bracket_end(build):
    """Regression (make test, hypothesis): in double the Newton step landed on the bracket's
    end at convergence, the safeguard bisected the whole bracket, and the 40-step cap gave
    GS_ERR_NO_CONVERGENCE; convergence is now checked before the safeguard."""
    q_i = _unit([0.59375, -0.7946572348021812, 0.0390625, 0.0])
    q_f = _unit([-0.96269696, 0.26810052, 0.0, 0.0365606])
    J, u_max = [0.140625, 1.0, 1.0], 0.09072553305576596
    p = BUILDS[build].eigen(J, u_max, u_max * 78.890625, q_i, q_f, 648.0, 0.5)
    r = ref.design(J, u_max, u_max * 78.890625, q_i, q_f, 648.0, 0.5, SHRINK[build])
    assert 0 < p.params["iters"] <= 10
    assert p.params["w_c"] == pytest.approx(r.w_c, rel=REL[build] + ANG[build] / r.theta)
