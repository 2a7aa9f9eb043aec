"""The spin-repointing reference's own torque fed forward in TRACK (gs_fsw_cfg_t ff_ref, issue 14,
docs/derivations.md §23), against an independent numpy reference: Euler's equation for the
set-point the module flies, u_ff = J dw_d/dt + w x J w - J (w_d x w_off), w = w_d + w_off, with
dw_d/dt from central differences of the module's own set-point output (no C formula reused).
Open loop: the measured state is held, so two instances that differ only in ff_ref differ in
torque by exactly the feed-forward. The 16 sail cases are `make table-sails`."""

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
TRACK = 2
# a large torque and torque-rate bound: no saturation, so the PD parts of the two runs are equal
CFG = dict(J=tuple(J), dt=DT, k_w_qf=0.2, k_q_qf=0.02, k_w_track=0.5, k_q_track=0.1, u_max=1.0, du_max=100.0,
           h_max=1.0, tau=20.0, w_max=0.2, plan_budget=cl.SIL_PLAN_BUDGET)
V, T = 0.05, 200.0
QF = (math.cos(0.4), 0.0, math.sin(0.4) * 0.6, math.sin(0.4) * 0.8)
Q0 = (1.0, 0.0, 0.0, 0.0)
W0 = (V, 0.0, 0.0)
Q_OI = (math.cos(0.3), math.sin(0.3), 0.0, 0.0)
W_OI = (0.0, 0.0, 1.1e-3)   # orbit-frame rate [rad/s, inertial]


def _run(binding, ff: int, n: int, orbital: bool, axis: bool, on_set_point: bool = False):
    """n steps of two instances in lockstep, ff_ref = ff and 0, fed the same measured state:
    held at the start, or (on_set_point) the ff instance's set-point of the step before (a body
    that follows the plan, so that an axis target's free phase keeps its twist, §21)."""
    fs = [binding.fsw(**dict(CFG, ff_ref=v, orbital_frame=1 if orbital else 0)) for v in (ff, 0)]
    kw = dict(axis=rotate(np.asarray(QF), np.array([1.0, 0.0, 0.0]))) if axis else {}
    for f in fs:
        f.command("spin", QF, T, spin_v=V, plan_reserve=2.0, **kw)
    frame = dict(q_oi=Q_OI, w_oi_I=W_OI) if orbital else {}
    q_oi = np.asarray(Q_OI) if orbital else np.array([1.0, 0.0, 0.0, 0.0])
    q, w = np.asarray(Q0), np.asarray(W0)
    ph, u, wd, qs = [], [[], []], [[], []], []
    for k in range(n):
        qs.append(q)
        for j, f in enumerate(fs):
            st, o = f.step(100 * k, q, w, **frame)
            assert st == 0 and o.fallback == 0
            if j == 0:
                ph.append(int(o.phase))
                # the body on this step's set-point, turned on by its relative rate over dt
                w_next = np.array(list(o.w_d))
                w_rel = w_next - (rotate(conj(q), np.asarray(W_OI)) if orbital else 0.0)
                q_next = mul(q_oi, mul(np.array(list(o.q_d)), exp(DT * w_rel)))
            u[j].append([float(x) for x in o.torque])
            wd[j].append([float(x) for x in o.w_d])
        if on_set_point and ph[-1] == TRACK:
            q, w = q_next / np.linalg.norm(q_next), w_next
    return ph, np.asarray(u[0]), np.asarray(u[1]), np.asarray(wd[0]), np.asarray(wd[1]), np.asarray(qs)


def _w_off(orbital: bool, qs: np.ndarray) -> np.ndarray:
    """R(q)^T w_oi: the orbit frame's rate in body axes at each measured attitude."""
    if not orbital:
        return np.zeros((len(qs), 3))
    return np.array([rotate(conj(q), np.asarray(W_OI)) for q in qs])


def ff_reference(w_dt: np.ndarray, w_off: np.ndarray, dt: float) -> np.ndarray:
    """u_ff at samples 2 .. n-3 of a set-point sequence w_dt = w_d + w_off [rad/s, body]
    (dw_d/dt by the five-point central difference: relative error (b dt)^4 / 30 for a rate
    turning at b)."""
    w_d = w_dt - w_off
    dw = (-w_d[4:] + 8.0 * w_d[3:-1] - 8.0 * w_d[1:-3] + w_d[:-4]) / (12.0 * dt)
    w = w_dt[2:-2]
    return J * dw + np.cross(w, J * w) - J * np.cross(w_d[2:-2], w_off[2:-2])


@BINDINGS
@pytest.mark.parametrize("orbital,axis", [(False, False), (True, False), (True, True)],
                         ids=["inertial", "orbit-frame", "orbit-frame-axis"])
def test_feedforward_is_eulers_torque_of_the_set_point(binding, orbital, axis):
    n = 400
    ph1, u1, u0, wd1, wd0, qs = _run(binding, 1, n, orbital, axis, on_set_point=axis)
    np.testing.assert_array_equal(wd0, wd1)        # the same set-point: only the torque differs
    track = np.array([i for i in range(2, n - 2) if all(p == TRACK for p in ph1[i - 2:i + 3])])
    assert len(track) > 300
    ref = ff_reference(wd1, _w_off(orbital, qs), DT)[track - 2]
    got = (u1 - u0)[track]
    scale = float(np.max(np.linalg.norm(ref, axis=1)))
    assert scale > 1e-7                             # a torque worth feeding forward (nanosat: ~1e-6 N m)
    # rounding: the set-point's (eps |w|) over dt in the differences, the two torques' (eps |u|)
    # in their difference; the difference formula's own (b dt)^4 / 30 (b dt < 0.05 here) is
    # within 1e-7 of the torque
    eps = 2.0 ** -52 if binding is DOUBLE else 2.0 ** -23
    w_max = float(np.max(np.abs(wd1)))
    tol = 8.0 * eps * (float(np.max(np.abs(u0)) + np.max(np.abs(u1))) + float(J.max()) * w_max / DT) + 1e-7 * scale
    if axis:   # the body integrated at the set-point's rate: the twist moves by O((w dt)^2) a step
        tol += 1e-5 * scale
    np.testing.assert_allclose(got, ref, rtol=0, atol=tol)


@BINDINGS
def test_off_is_the_law_without_it_and_other_phases_are_unchanged(binding):
    """Any nonzero ff_ref is on (the same torque as ff_ref = 1), on differs from off in TRACK,
    and outside TRACK (the late HOLD) ff_ref changes nothing."""
    n = 2000   # past T - tau = 180 s: the spin end
    ph1, u1, u0, _, _, _ = _run(binding, 1, n, True, False)
    _, u7, _, _, _, _ = _run(binding, 7, n, True, False)
    np.testing.assert_array_equal(u1, u7)
    hold = [i for i, p in enumerate(ph1) if p == 3]   # HOLD from T - tau (end at rest)
    track = [i for i, p in enumerate(ph1) if p == TRACK]
    assert len(hold) > 100 and track
    assert np.max(np.abs(u1[track] - u0[track])) > 1e-7
    late = hold[50:]   # the rate limit's memory of TRACK's torque has gone
    np.testing.assert_array_equal(u1[late], u0[late])


def test_designed_on_for_the_sails_spin_repointing_only():
    """The design rule (gain_design.design): on for the bandwidth-capped sails' spin repointing,
    off for quaternion feedback to the spin state and for the nanosats."""
    sail = load_vehicle("sail_B")
    p = gain_design.params_for(sail.name, "spin")
    assert gain_design.design(sail, 2500.0, 0.0, 0.1, p, spin_v=0.00785).get("ff_ref") == 1
    pq = gain_design.params_for(sail.name, "qf")
    assert "ff_ref" not in gain_design.design(sail, 2500.0, 0.0, 0.1, pq, spin_v=0.00785, qf_end_spin=True)
    nano = load_vehicle("nanosat_A")
    pn = gain_design.params_for(nano.name, "spin", "natural")
    assert "ff_ref" not in gain_design.design(nano, 200.0, 20.0, 0.1, pn, spin_v=0.05)


@BINDINGS
def test_other_controllers_ignore_it(binding):
    """ff_ref is spin repointing's: natural motion's TRACK flies bit for bit the same torque."""
    sc = cl.scenario("NM-A")
    us = []
    for ff in (0, 1):
        f = binding.fsw(**dict(CFG, ff_ref=ff))
        f.command("natural", sc.qf, 40.0, plan_reserve=0.0)
        u, ph = [], []
        for k in range(150):
            st, o = f.step(100 * k, sc.q0, (0.0, 0.0, 0.0))
            assert st == 0 and o.fallback == 0
            u.append([float(x) for x in o.torque])
            ph.append(int(o.phase))
        assert ph.count(TRACK) > 100
        us.append(np.asarray(u))
    assert np.max(np.abs(us[0])) > 0.0
    np.testing.assert_array_equal(us[0], us[1])
