"""Optimal execution of natural motion (issue 12 item 1): the burn design of csrc/burn.c
against the independent double reference pyharness/reference/burn.py, the bounds of the
burn profile (never above u_max or du_max), and the closed loop: the optimal execution
beats the tau execution on every NM case and meets the final constraints
(docs/derivations.md §15)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import Phase, example, given, settings
from hypothesis import strategies as st

from pyharness import closed_loop as cl
from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference import burn as rb

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
BOTH = pytest.mark.parametrize("build", list(BUILDS))
# relative agreement of the design with the reference: float32 rounding of the closed form
# (a handful of operations, each 6e-8) against the reference's 1e-13 root search
TOL = {"float": 2e-6, "soft": 2e-6, "double": 1e-9}
U_MAX, DU_MAX = 1e-3, 1e-2   # nanosat wheels (Table 4.2)

H_S = st.floats(1e-6, 1e-2)            # momentum bounds [N m s]
D_FRAC = st.floats(0.0, 0.2)           # D = frac * H: the turning rate |b| <= 0.2 rad/s
LIM_S = st.floats(0.3, 1.0)            # fraction of the limits given to the burn


def _design(b, H, D, u, du, t_min=0.0):
    out = b.ffi.new("gs_burn_t *")
    status = b.lib.gs_burn_design(H, D, u, du, t_min, out)
    return status, out


def _warp(b, burn, T, t):
    r, g, s = (b.ffi.new(f"{b.ctype} *") for _ in range(3))
    assert b.lib.gs_burn_warp(burn, T, t, r, g, s) == b.lib.GS_OK
    return float(r[0]), float(g[0]), float(s[0])


@BOTH
@settings(max_examples=30, deadline=None, phases=(Phase.explicit, Phase.generate))
@given(H=H_S, frac=D_FRAC, lim=LIM_S)
def test_design_matches_the_reference_and_meets_the_limits(build, H, frac, lim):
    b = BUILDS[build]
    D = frac * H
    u, du = lim * U_MAX, lim * DU_MAX
    status, c = _design(b, H, D, u, du)
    assert status == b.lib.GS_OK
    ref = rb.design(H, D, u, du)
    # least time: the same duration as the reference's root search
    assert c.t_b == pytest.approx(ref.t_b, rel=TOL[build] * 10)
    assert 0.0 < c.t_r <= 0.5 * c.t_b * (1 + TOL[build])
    assert c.g_max == pytest.approx(1.0 / (c.t_b - c.t_r), rel=TOL[build])
    # the bounds of the profile (reference formulas on the C's burn): never above the limits
    cb = rb.Burn(float(c.t_b), float(c.t_r), float(c.g_max))
    assert rb.torque_bound(cb, H) <= u * (1 + 4 * TOL[build])
    assert rb.rate_bound(cb, H, D) <= du * (1 + 4 * TOL[build])


@BOTH
@settings(max_examples=10, deadline=None, phases=(Phase.explicit, Phase.generate))
@given(H=H_S, frac=D_FRAC, T=st.floats(30.0, 600.0))
# long burns, t_b = 0.22 T, 0.40 T and 0.42 T (the fixed point's contraction is slowest near T/2)
@example(H=5e-3, frac=0.1, T=30.0)
@example(H=1e-2, frac=0.0, T=42.0)
@example(H=8e-3, frac=0.0, T=33.0)
def test_sampled_profile_never_exceeds_the_limits(build, H, frac, T):
    """The feed-forward torque g(t) H sampled on a fine grid over the whole manoeuvre (both
    burns), and its finite differences, stay within u_max and du_max; the warp agrees with
    the reference's quadrature."""
    b = BUILDS[build]
    D = frac * H
    c = b.ffi.new("gs_burn_t *")
    s = b.ffi.new(f"{b.ctype} *")
    status = b.lib.gs_burn_plan(H, D, T, U_MAX, DU_MAX, c, s)
    planned = rb.plan(H, D, T, U_MAX, DU_MAX)
    if planned is None:
        assert status == b.lib.GS_ERR_TIME
        return
    # every fixed point the reference finds (t_b below 0.499 T) the C finds too, long burns
    # included (the examples): the torque-bound regime's closed-form start is exact up to
    # rounding, and the rate-bound regime contracts fast (t_b about the square root of the
    # scale). Only within about 1e-4 of T / 2 is a plan refused (GS_ERR_TIME, or in float32
    # GS_ERR_NO_CONVERGENCE: the rounded start creeps at a contraction near 1), which
    # tests/test_burn_edges.py checks
    assert b.status_name(status) == "GS_OK", (planned[0].t_b / T)
    ref, s_ref = planned
    assert float(s[0]) == pytest.approx(T / (T - float(c.t_b)), rel=10 * TOL[build])
    assert float(s[0]) - 1.0 == pytest.approx(s_ref - 1.0, rel=2e-4, abs=10 * TOL[build])
    # the fixed point, lengthened by the C's relative 1e-4 (burn.c: its own scale's burn is
    # stretched onto it)
    assert ref.t_b * (1 - 10 * TOL[build]) <= c.t_b <= ref.t_b * (1 + 1.5e-4)
    Hs, Ds = H * float(s[0]), D * float(s[0]) ** 2
    t_b = float(c.t_b)
    # the times as the build represents them (the differences below use what was evaluated)
    # steps of at least 200 units of the build's time resolution near T
    n = int(np.clip(t_b / (200.0 * float(np.spacing(np.dtype(b.dtype).type(T)))), 21, 401))
    ts = np.concatenate([np.linspace(0.0, t_b, n), np.linspace(T - t_b, T, n)]).astype(b.dtype).astype(float)
    g = np.array([_warp(b, c, T, t)[1] for t in ts])
    u = np.abs(g) * Hs
    assert np.all(u <= U_MAX * (1 + 1e-5))
    for k in (slice(0, n), slice(n, 2 * n)):
        dts = np.diff(ts[k])
        du = np.abs(np.diff(u[k]))[dts > 0] / dts[dts > 0]
        # finite differences of a piecewise-linear g (float32: times rounded to 1/200 of a step)
        assert np.all(du <= DU_MAX * (1 + (1e-6 if build == "double" else 1.5e-2)))
    T_b = float(np.dtype(b.dtype).type(T))
    ulp = float(np.spacing(np.dtype(b.dtype).type(T)))   # the time resolution of the build near T
    for t in (0.3 * t_b, 0.8 * t_b, 0.5 * T, T - 0.4 * t_b, T):
        t = float(np.dtype(b.dtype).type(t))
        r, gg, sig = _warp(b, c, T_b, t)
        rr, gr, sr = rb.warp(rb.Burn(float(c.t_b), float(c.t_r), float(c.g_max)), T_b, t)
        assert r == pytest.approx(rr, abs=20 * TOL[build] + 4 * ulp * float(c.g_max))
        assert gg == pytest.approx(gr, rel=20 * TOL[build], abs=4 * ulp * float(c.g_max) / float(c.t_r))
        assert sig == pytest.approx(sr, abs=20 * TOL[build] * T)
    # sigma(T) = T - t_b: the coast's arrival
    assert _warp(b, c, T, T)[2] == pytest.approx(T - t_b, abs=4 * TOL[build] * T)


@BOTH
def test_burns_that_do_not_fit_are_refused(build):
    b = BUILDS[build]
    c = b.ffi.new("gs_burn_t *")
    s = b.ffi.new(f"{b.ctype} *")
    assert b.lib.gs_burn_plan(7.8e-3, 0.0, 10.0, U_MAX, DU_MAX, c, s) == b.lib.GS_ERR_TIME
    assert rb.plan(7.8e-3, 0.0, 10.0, U_MAX, DU_MAX) is None


@BOTH
def test_stretched_burn_keeps_its_ramps(build):
    b = BUILDS[build]
    _, c = _design(b, 6e-4, 1e-6, U_MAX, DU_MAX)
    _, d = _design(b, 6e-4, 1e-6, U_MAX, DU_MAX, t_min=2.0 * c.t_b)
    assert d.t_b == pytest.approx(2.0 * c.t_b, rel=1e-6) and d.t_r == c.t_r
    assert d.g_max < c.g_max
    status, z = _design(b, 0.0, 0.0, U_MAX, DU_MAX)
    assert status == b.lib.GS_OK and z.t_b == 0.0


#: the NM cases of axisymmetric spacecraft (NM-A..E); NM-F..J (spacecraft B, three distinct
#: inertias) plan the asymmetric family, which the optimal execution does not fly (fsw.h)
NM = [n for n in cl.scenario_names() if n.startswith("NM-") and n <= "NM-E"]
#: the least accumulated body torque, rest to rest in 120 s, disturbance-free (CasADi/IPOPT,
#: re-integrated; docs/derivations.md §11) [N m s]
OPTIMUM_BODY_NMS = {"NM-A": 1.352e-3, "NM-B": 1.144e-3, "NM-C": 1.217e-3, "NM-D": 1.877e-3, "NM-E": 1.194e-3}


@pytest.mark.parametrize("case", NM)
def test_optimal_execution_beats_tau_on_every_nm_case(case):
    """Disturbance-free, host closed loop: the optimal execution meets the final constraints,
    with less accumulated body torque than the tau execution, and its commands stay within
    u_max and du_max dt."""
    sc = cl.scenario(case)
    opt = cl.run(replace(sc, execution="optimal"), "natural", environment="ideal")
    tau = cl.run(sc, "natural", environment="ideal", keep_record=False)
    assert opt.status == "ok" and opt.fallback == "none", (opt.final_q_error_max, opt.final_rate_rad_s)
    assert opt.accumulated_torque_Nms < tau.accumulated_torque_Nms
    # the target: within 1.05x the numerical optimum (docs/derivations.md §11 figures)
    assert opt.accumulated_torque_Nms <= 1.05 * OPTIMUM_BODY_NMS[case], opt.accumulated_torque_Nms
    u = np.asarray(opt.record.control_torque_Nm, dtype=float)
    assert np.max(np.abs(u)) <= U_MAX * (1 + 1e-6)
    assert np.max(np.abs(np.diff(u, axis=0))) <= DU_MAX * 0.1 * (1 + 1e-5)
    # coasting for the full T: torque-free except the burns and the PD's residual
    quiet = np.mean(np.linalg.norm(u, axis=1) < 2e-5)
    assert quiet > 0.9


def _nanosat_command(b, J, controller: int, execution: int):
    """A flight module for inertia J with nanosat-A's actuators and gains, and a 120 s command
    to q_f = [0.5, 0.5, 0.5, 0.5] with `controller` and `execution` (not yet sent)."""
    f = b.fsw(J=J, dt=0.1, k_w_qf=0.2, k_q_qf=0.02, k_w_track=1.8, k_q_track=0.8,
              u_max=U_MAX, du_max=DU_MAX, h_max=7e-3, tau=20.0)
    cmd = b.ffi.new("gs_fsw_cmd_t *")
    cmd.controller, cmd.q_f, cmd.T, cmd.execution = controller, [0.5, 0.5, 0.5, 0.5], 120.0, execution
    return f, cmd


def test_optimal_execution_is_refused_for_other_controllers():
    with pytest.raises(ValueError):
        cl.run(cl.scenario("NM-A"), "qf", execution="optimal")
    b = FLOAT
    f, cmd = _nanosat_command(b, (0.0109, 0.05, 0.05), controller=3, execution=1)
    assert b.lib.gs_fsw_command(f.inst, cmd) == b.lib.GS_ERR_CONFIG
    cmd.controller = 1
    assert b.lib.gs_fsw_command(f.inst, cmd) == b.lib.GS_OK
    assert not math.isnan(float(cmd.T))


@pytest.mark.parametrize("b", [FLOAT], ids=["float"])
def test_optimal_execution_is_refused_for_an_asymmetric_planning_inertia(b):
    """The optimal execution rescales the axisymmetric family's motion: a planning inertia with
    three distinct moments (spacecraft B, NM-F..J) is refused at command time with
    GS_ERR_CONFIG and nothing latched; the tau execution of the same command is accepted."""
    f, cmd = _nanosat_command(b, (0.0109, 0.0504, 0.0506), controller=1, execution=1)
    assert b.lib.gs_fsw_command(f.inst, cmd) == b.lib.GS_ERR_CONFIG
    cmd.execution = 0
    assert b.lib.gs_fsw_command(f.inst, cmd) == b.lib.GS_OK
    with pytest.raises(Exception):
        cl.run(cl.scenario("NM-F"), "natural", environment="ideal", execution="optimal", duration_s=1.0)
