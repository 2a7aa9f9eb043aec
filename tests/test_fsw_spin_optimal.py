"""The sail family's optimal execution (GS_FSW_CTRL_SPIN, axis target, END_SPIN with
GS_FSW_EXEC_OPTIMAL; issue 14, docs/derivations.md §24) against an independent numpy reference,
on the three builds. Open loop, the body flown on the module's own set-point (so that the axis
target's free phase keeps its twist, §21) and with TRACK gains of 1e-9 (the PD part is then
below 1e-9 of the torque: the torque command is the feed-forward). Checked from the formulas,
no C formula reused: the rate about body x stays v; the rate set-point has no step into TRACK
or into the spin end; body x moves as the set-point's rate says, dx/dt = R(q_d) (w_d x e_x)
(twist-free); its path is the tau execution's plan's path (only the transverse rotation is
warped) and it arrives where that plan arrives; the torque is Euler's torque of the flown
set-point, J dw_d/dt + w x J w - J (w_d x w_off), and stays within 0.9 u_max and du_max. The
refusals: the command without the axis target or END_SPIN (GS_ERR_CONFIG, instance unchanged),
and burns that do not fit (the tau execution, bit for bit). The 16 sail cases are README's
"Solar sails: spin repointing without rate steps" (`make table-sails`)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness import gain_design
from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference.quat import conj, exp, mul, rotate
from pyharness.vehicles import load_vehicle

BINDINGS = pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
J = np.array([0.0109, 0.05, 0.05])
DT = 0.1
PLAN, TRACK, SPIN = 5, 2, 4
EX = np.array([1.0, 0.0, 0.0])
# burns of a few seconds: H0 = J_t zeta ~ 1e-3 N m s against 0.9 u_max; the TRACK loop negligible
CFG = dict(J=tuple(J), dt=DT, k_w_qf=0.2, k_q_qf=0.02, k_w_track=0.5, k_q_track=0.1, k_w_ref=1e-9, k_q_ref=1e-9,
           u_max=4e-4, du_max=2e-4, h_max=1.0, tau=20.0, w_max=0.2, plan_budget=cl.SIL_PLAN_BUDGET)
V, T = 0.05, 120.0
QF = (math.cos(0.6), 0.0, math.sin(0.6) * 0.6, math.sin(0.6) * 0.8)
AXIS = rotate(np.asarray(QF), EX)
Q0 = (1.0, 0.0, 0.0, 0.0)
Q_OI = (math.cos(0.3), math.sin(0.3), 0.0, 0.0)
W_OI = (0.0, 0.0, 1.1e-3)   # orbit-frame rate [rad/s, inertial]
N = int(round(T / DT)) - int(round(CFG["tau"] / DT)) + 30   # into the spin end


def _fly(binding, execution: str, orbital: bool, n: int = N, w_oi=W_OI, v: float = V, axis=AXIS,
         reserve: float = 3.0, **cfg):
    """n steps on the set-point: the body at step k + 1 is the set-point of step k turned on by its
    relative rate over dt (PLAN: the pure spin from the start attitude). Returns phases, torques,
    set-points q_d, w_d (as output: w_d + w_off) and the plan frame's rate in body axes."""
    f = binding.fsw(**dict(CFG, orbital_frame=1 if orbital else 0, **cfg))
    f.command("spin", QF, T, spin_v=v, end="spin", axis=axis, plan_reserve=reserve, execution=execution)
    frame = dict(q_oi=Q_OI, w_oi_I=w_oi) if orbital else {}
    q_oi = np.asarray(Q_OI) if orbital else np.array([1.0, 0.0, 0.0, 0.0])
    q_rel = np.asarray(Q0)
    ph, u, qd, wd, wo = [], [], [], [], []
    for k in range(n):
        q = mul(q_oi, q_rel)
        w_off = rotate(conj(q), np.asarray(w_oi)) if orbital else np.zeros(3)
        w = (np.array([v, 0.0, 0.0]) + w_off) if not ph or ph[-1] == PLAN else np.asarray(wd[-1])
        st, o = f.step(100 * k, q, w, **frame)
        assert st == 0 and o.fallback == 0
        ph.append(int(o.phase))
        u.append([float(x) for x in o.torque])
        qd.append([float(x) for x in o.q_d])
        wd.append([float(x) for x in o.w_d])
        wo.append(w_off)
        if ph[-1] != PLAN:
            q_rel = mul(np.asarray(qd[-1]), exp(DT * (np.asarray(wd[-1]) - w_off)))
        else:   # the hold's pure spin relative to the plan frame
            q_rel = mul(q_rel, exp(DT * np.array([v, 0.0, 0.0])))
        q_rel = q_rel / np.linalg.norm(q_rel)
    return np.asarray(ph), np.asarray(u), np.asarray(qd), np.asarray(wd), np.asarray(wo)


def _body_x(qs: np.ndarray) -> np.ndarray:
    return np.array([rotate(q, EX) for q in qs])


@BINDINGS
@pytest.mark.parametrize("orbital", [False, True], ids=["inertial", "orbit-frame"])
def test_warped_reference_against_the_formulas(binding, orbital):
    ph, u, qd, wdt, wo = _fly(binding, "optimal", orbital)
    ph_t, u_t, qd_t, wdt_t, wo_t = _fly(binding, "tau", orbital)
    wd = wdt - wo   # the set-point's rate relative to the plan frame
    tr = np.nonzero(ph == TRACK)[0]
    assert len(tr) > 900 and ph[tr[0] - 1] == PLAN and ph[tr[-1] + 1] == SPIN
    assert np.array_equal(ph, ph_t)   # the same phases: the burns end at T - tau
    eps = 2.0 ** -52 if binding is DOUBLE else 2.0 ** -23
    # the spin about body x is not warped
    np.testing.assert_allclose(wd[tr, 0], V, rtol=0, atol=16 * eps * V)
    zeta = float(np.max(np.linalg.norm(wd[tr][:, 1:], axis=1)))
    assert zeta > 1e-3
    # no rate step into TRACK nor into the spin end; the tau execution steps by its zeta at both
    steps = [np.linalg.norm(w[i] - w[i - 1]) for w, i in ((wd, tr[0]), (wd, tr[-1] + 1))]
    steps_t = [np.linalg.norm((wdt_t - wo_t)[i] - (wdt_t - wo_t)[i - 1]) for i in (tr[0], tr[-1] + 1)]
    # (the last TRACK sample is one cycle before the warp's end, r(T_a - dt) ~ g_max dt^2 / (2 t_r))
    per_cycle = float(np.max(np.linalg.norm(np.diff(wd[tr], axis=0), axis=1)))
    assert max(steps) <= per_cycle and max(steps) < 2e-3 * zeta and min(steps_t) > 0.5 * zeta
    # body x moves as the set-point's rate says (the twist about body x drops out):
    # dx/dt = R(q_d) (w_d x e_x) relative to the plan frame, central differences
    x = _body_x(qd)
    i = tr[2:-2]
    dx = (x[i + 1] - x[i - 1]) / (2 * DT)
    pred = np.array([rotate(qd[k], np.cross(wd[k], EX)) for k in i])
    # (the difference's truncation x''' dt^2 / 6 in the burns' ramps, x''' ~ zeta dg/dt: 5.5e-6 = 4e-4 zeta here)
    np.testing.assert_allclose(dx, pred, rtol=0, atol=1e-3 * zeta + 64 * eps / DT)
    # the path of body x is the tau plan's (only the transverse rotation warped), and it arrives
    # where the tau plan arrives (the plan's arrival q_goal: the spin end's set-point)
    x_t = _body_x(qd_t)[tr]
    d = np.min(np.linalg.norm(x[tr][:, None, :] - x_t[None, ::2, :], axis=2), axis=1)
    assert float(np.max(d)) < 2.0 * zeta * DT
    s = tr[-1] + 1
    assert float(np.linalg.norm(x[s] - _body_x(qd_t[s:s + 1])[0])) < (1e-4 if binding is not DOUBLE else 1e-9)
    # the torque is Euler's torque of the flown set-point (cycle mean of J dw/dt by the forward
    # difference, the gyroscopic and frame terms at the step): the PD part is below 1e-9 of it
    j = tr[1:-1]
    w = wdt[j]
    ref = J * (wd[j + 1] - wd[j]) / DT + np.cross(w, J * w) - J * np.cross(wd[j], wo[j])
    scale = float(np.max(np.linalg.norm(ref, axis=1)))
    assert scale > 0.2 * CFG["u_max"]   # the burns are a torque worth feeding forward
    np.testing.assert_allclose(u[j], ref, rtol=0, atol=5e-3 * scale + 64 * eps * float(J.max()) * V / DT)
    # within the burns' share of the actuator (0.9 u_max, 0.9 du_max per step: the burn torque's turning and the coning growth budgeted, §24)
    assert float(np.max(np.abs(u[tr]))) <= 0.9 * CFG["u_max"] * (1 + 1e-3)
    assert float(np.max(np.abs(np.diff(u[tr[0] - 1:tr[-1] + 1], axis=0)))) <= 0.9 * CFG["du_max"] * DT * (1 + 1e-3)


# plans the tau execution flies (plan check passed) whose burns the set-up refuses: the
# rescaled transverse momentum over h_max (J_t zeta = 6.42e-4 N m s, s = 1.04); the orbit
# frame's torque (1.1e-5 N m of precession and 1.6e-5 of |w_oi|^2 terms at 0.02 rad/s) leaving
# under 5 % of u_max, or the reference torque's turning under 5 % of du_max; burns too long to
# fit in T_a (gs_burn_plan GS_ERR_TIME); the rate scale's iteration not settled (spin_setup)
REFUSALS = {
    "momentum": dict(orbital=False, h_max=6.6e-4),
    "torque": dict(orbital=True, w_oi=(0.0, 0.0, 0.02), u_max=1.2e-5, spinup_frac=1.0),
    "burn time": dict(orbital=False, u_max=1.6e-5, du_max=1e-4, spinup_frac=1.0),
    "torque rate": dict(orbital=True, w_oi=(0.0, 0.0, 0.011), u_max=3e-5, du_max=1.5e-6, spinup_frac=1.0),
    # long burns (s ~ 1.5-1.8) still lengthening after GS_FSW_SPIN_BURN_ITER designs (the fixed
    # point's iteration contracts slowly there; 3.2e-5 to 3.8e-5 N m by a numpy emulation of it)
    # a spin near GS_RATE_MAX (10 rad/s): |v| + s zeta above it
    "rate": dict(orbital=False, v=9.995, w_max=10.0, u_max=1.0, du_max=1.0, h_max=10.0),
    # body x already on target, inertially: the plan is the pure spin (zeta = 0), nothing to burn
    "no swing": dict(orbital=False, axis=(1.0, 0.0, 0.0)),
    "no fixed point": dict(orbital=False, u_max=3.5e-5, du_max=1.2e-4, spinup_frac=1.0),
}


@BINDINGS
@pytest.mark.parametrize("why", list(REFUSALS))
def test_burns_that_do_not_fit_fly_the_tau_execution(binding, why):
    """The set-up refuses the burns and the manoeuvre is the tau execution bit for bit (no
    fallback: the plan is flown, with the tau execution's rate step into TRACK)."""
    kw = dict(REFUSALS[why])
    orbital = kw.pop("orbital")
    a = _fly(binding, "optimal", orbital, n=300, **kw)
    b = _fly(binding, "tau", orbital, n=300, **kw)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    tr = np.nonzero(a[0] == TRACK)[0]
    assert len(tr) > 100
    if why != "no swing":   # the tau execution's rate step into TRACK
        assert float(np.linalg.norm((a[3] - a[4])[tr[0]] - (a[3] - a[4])[tr[0] - 1])) > 1e-2


@BINDINGS
@pytest.mark.parametrize("what", ["attitude target", "end at rest"])
def test_optimal_spin_needs_the_axis_target_and_the_spin_end(binding, what):
    """GS_ERR_CONFIG and the instance unchanged; the same command with both is accepted."""
    b = binding
    f = b.fsw(**CFG)
    cmd = b.ffi.new("gs_fsw_cmd_t *")
    cmd.controller, cmd.q_f, cmd.T, cmd.spin_v, cmd.execution = 2, list(QF), T, V, 1
    cmd.end, cmd.target, cmd.axis = 1, 1, list(AXIS)
    if what == "attitude target":
        cmd.target = 0
    else:
        cmd.end = 0
    before = bytes(b.ffi.buffer(f.inst))
    assert b.lib.gs_fsw_command(f.inst, cmd) == b.lib.GS_ERR_CONFIG
    assert bytes(b.ffi.buffer(f.inst)) == before
    cmd.end, cmd.target = 1, 1
    assert b.lib.gs_fsw_command(f.inst, cmd) == b.lib.GS_OK


def test_designed_for_the_sail_family_only():
    """gain_design.spin_execution: optimal for the sails' spin repointing with the axis target
    ending in the spin, tau otherwise (nanosats, attitude target, rest, other controllers); the
    nil-swing TRACK gains with it where the disturbance is the loop's load (sail B, not sail A)."""
    ps = {n: gain_design.params_for(n, "spin", "natural") for n in ("sail_A", "sail_B", "nanosat_A")}
    assert gain_design.spin_execution(ps["sail_A"], "spin", True, "spin") == "optimal"
    assert gain_design.spin_execution(ps["sail_B"], "spin", True, "spin") == "optimal"
    assert gain_design.spin_execution(ps["nanosat_A"], "spin", True, "spin") == "tau"
    assert gain_design.spin_execution(ps["sail_B"], "spin", False, "spin") == "tau"
    assert gain_design.spin_execution(ps["sail_B"], "spin", True, "rest") == "tau"
    assert gain_design.spin_execution(ps["sail_B"], "natural", True, "spin") == "tau"
    for name, soft in (("sail_B", True), ("sail_A", False)):
        veh = load_vehicle(name)
        kw = dict(spin_v=0.0209, swing_rad=1.6)
        d0 = gain_design.design(veh, 4000.0, 600.0, 0.1, ps[name], **kw)
        d1 = gain_design.design(veh, 4000.0, 600.0, 0.1, ps[name], spin_optimal=True, **kw)
        assert "k_w_ref" not in d0
        assert ("k_w_ref" in d1) is soft
        if soft:
            assert d1["k_q_ref"] < d1["k_q_track"]


@BINDINGS
def test_coarse_cycles_and_a_missed_step_in_a_burn(binding):
    """dt = 1 s: the set-point's axes turn by d ~ v dt / 2 = 0.025 rad a half cycle (above the
    first-order range: sine and cosine); a step 2 s late inside the first burn (the warp kept from
    the step before is for another stamp: evaluated afresh). No fallback, no rate step into TRACK,
    the torque Euler's of the set-point to the cycle-mean's accuracy."""
    b = binding
    f = b.fsw(**dict(CFG, dt=1.0, u_max=1e-4, du_max=2e-5, orbital_frame=0, w_max=0.06))
    f.command("spin", QF, 240.0, spin_v=V, end="spin", axis=AXIS, plan_reserve=15.0, execution="optimal")
    q_rel, w = np.asarray(Q0), np.array([V, 0.0, 0.0])
    ph, wd, u, ts = [], [], [], []
    t_ms = 0
    for k in range(120):
        t_ms += 3000 if k == 24 else 1000   # one late step in the first burn
        st, o = f.step(t_ms, mul(q_rel, np.array([1.0, 0.0, 0.0, 0.0])), w)
        assert st == 0 and o.fallback == 0
        ph.append(int(o.phase)); wd.append(np.array(list(o.w_d))); u.append(np.array(list(o.torque)))
        ts.append(t_ms)
        if ph[-1] == PLAN:
            q_rel = mul(q_rel, exp((3.0 if k + 1 == 24 else 1.0) * np.array([V, 0.0, 0.0])))
        else:
            q_rel = mul(np.array(list(o.q_d)), exp(wd[-1] * ((3.0 if k + 1 == 24 else 1.0))))
            w = wd[-1]
        q_rel = q_rel / np.linalg.norm(q_rel)
    ph, wd, u = np.asarray(ph), np.asarray(wd), np.asarray(u)
    tr = np.nonzero(ph == TRACK)[0]
    assert len(tr) > 80 and tr[0] < 24
    zeta = float(np.max(np.linalg.norm(wd[tr][:, 1:], axis=1)))
    assert float(np.linalg.norm(wd[tr[0]] - wd[tr[0] - 1])) < 0.05 * zeta   # no step (r(0) = 0)
    j = np.array([i for i in tr[1:60] if ts[i + 1] - ts[i] == 1000 and ts[i] - ts[i - 1] == 1000])
    ref = J * (wd[j + 1] - wd[j]) / 1.0 + np.cross(wd[j], J * wd[j])
    scale = float(np.max(np.linalg.norm(ref, axis=1)))
    assert scale > 0.1 * 1e-4
    np.testing.assert_allclose(u[j], ref, rtol=0, atol=3e-2 * scale)
