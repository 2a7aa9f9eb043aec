"""Edges of the flight module (csrc/fsw.c, fsw_desat.c, fsw_optimal.c), issue 10's coverage
gate: command refusals, the safe output's ramp on both signs, sensor faults of the
desaturation and orbit-frame inputs, the tracking fallback, the desaturation dipole's
corners, instances changed after their init, the spin end with a phase beyond the turn
count, and the optimal execution's refusals and coarse cycles. On the three builds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError

J_A = (0.0109, 0.05, 0.05)
QF = (0.5, 0.5, 0.5, 0.5)
BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
NAN, INF = float("nan"), float("inf")
TRACK, HOLD, SPIN, QF_PHASE, PLAN = 2, 3, 4, 1, 5


def _finite(o):
    return all(math.isfinite(x) for x in [*o.torque, *o.dipole, *o.q_d, *o.w_d, o.angle_err, o.w_err, o.t_man])


def _poke(b, inst, old, new):
    """Overwrite every occurrence of the reals `old` in the (opaque) instance with `new`: an
    instance changed after its init; returns the number of occurrences."""
    buf = b.ffi.buffer(inst)
    raw = bytes(buf)
    o, n = np.asarray(old, b.dtype).tobytes(), np.asarray(new, b.dtype).tobytes()
    count = raw.count(o)
    buf[:] = raw.replace(o, n)
    return count


def _run(f, n, t0=0, q=(1, 0, 0, 0), w=(0, 0, 0), **kw):
    for k in range(n):
        st, o = f.step(t0 + 100 * k, q, w, **kw)
        assert st == 0, f.b.status_name(st)
    return t0 + 100 * n, o


@BINDINGS
def test_axis_whose_norm_overflows_is_refused(b):
    """A finite axis whose norm overflows the real type: GS_ERR_ZERO_NORM (no direction)."""
    f = b.fsw(J=J_A)
    big = float(np.finfo(b.dtype).max)
    with pytest.raises(GeoslewError, match="GS_ERR_ZERO_NORM"):
        f.command("spin", QF, 120.0, spin_v=0.01, axis=(big, big, 0.0))
    f.command("spin", QF, 120.0, spin_v=0.01, axis=(1.0, 2.0, 0.0))   # the same command, a normal axis


@BINDINGS
def test_reset_of_an_instance_with_a_broken_tracker(b):
    """gs_fsw_reset resets the tracking law first: its own check (a tracker whose magic was
    overwritten) is the status, GS_ERR_NOT_INIT."""
    f = b.fsw(J=J_A)
    buf = b.ffi.buffer(f.inst)
    raw = bytes(buf)
    magic = (0x7A4C3B01).to_bytes(4, "little")
    assert raw.count(magic) == 1
    buf[:] = raw.replace(magic, bytes(4))
    assert b.status_name(b.lib.gs_fsw_reset(f.inst)) == "GS_ERR_NOT_INIT"


@BINDINGS
def test_safe_output_ramps_both_signs_by_the_rate_limit(b):
    """du_max dt = 1e-4 N m below the saturated torque: on a sensor fault every axis ramps
    towards zero by exactly that step, whatever its sign."""
    f = b.fsw(J=J_A, du_max=1e-3)
    f.command("qf", (math.cos(1.0), 0.0, math.sin(1.0) * 0.6, -math.sin(1.0) * 0.8), 120.0)
    t, o = _run(f, 40)
    prev = np.array(list(o.torque))
    assert np.min(prev) < -1e-4 and np.max(prev) > 1e-4
    st, o = f.step(t, (NAN, 0, 0, 0), (0, 0, 0))
    assert b.status_name(st) == "GS_ERR_SENSOR" and _finite(o)
    step = float(np.asarray(1e-3, b.dtype) * np.asarray(0.1, b.dtype))
    expect = np.sign(prev) * np.maximum(np.abs(prev) - step, 0.0)
    assert np.allclose(list(o.torque), expect, rtol=0, atol=1e-7 * 1e-3)


@BINDINGS
@pytest.mark.parametrize("bad", [{"h_w": (NAN, 0, 0)}, {"h_w": (0, 0, INF)}, {"b_B": (0, INF, 0)},
                                 {"b_B": (NAN, 0, 0)}])
def test_desaturation_inputs_are_sensors_when_desaturating(b, bad):
    """With k_desat > 0 the wheel momentum and the field are inputs of the step: a
    non-finite one is a sensor fault (safe output); with k_desat = 0 they are not read."""
    f = b.fsw(J=J_A, k_desat=0.01, dipole_max=0.2)
    f.command("qf", QF, 120.0)
    t, _ = _run(f, 3, b_B=(2e-5, 0, 0))
    st, o = f.step(t, (1, 0, 0, 0), (0, 0, 0), **bad)
    assert b.status_name(st) == "GS_ERR_SENSOR" and list(o.dipole) == [0.0, 0.0, 0.0]
    g = b.fsw(J=J_A)
    g.command("qf", QF, 120.0)
    assert g.step(0, (1, 0, 0, 0), (0, 0, 0), **bad)[0] == 0


@BINDINGS
@pytest.mark.parametrize("bad", [{"q_oi": (1.2, 0, 0, 0)}, {"w_oi_I": (0, NAN, 0)}, {"w_oi_I": (0, 0, 20.0)}])
def test_orbit_frame_inputs_are_sensors_in_the_orbit_frame(b, bad):
    f = b.fsw(J=J_A, orbital_frame=1)
    f.command("qf", QF, 120.0)
    good = {"q_oi": (1, 0, 0, 0), "w_oi_I": (0, 0, 1e-3)}
    t, _ = _run(f, 3, **good)
    st, o = f.step(t, (1, 0, 0, 0), (0, 0, 0), **{**good, **bad})
    assert b.status_name(st) == "GS_ERR_SENSOR" and _finite(o)
    assert f.step(t + 100, (1, 0, 0, 0), (0, 0, 0), **good)[0] == 0


@BINDINGS
def test_tracking_error_beyond_the_bound_falls_back(b):
    """TRACK with track_err_max = 0.2 rad: an attitude 1 rad off the reference falls back to
    quaternion feedback (GS_FSW_FALLBACK_TRACKING) on that step; within the bound it tracks."""
    f = b.fsw(J=J_A, track_err_max=0.2, plan_budget=4096)
    f.command("natural", QF, 120.0, plan_reserve=1.0)
    t, o = _run(f, 15)
    assert o.phase == TRACK and o.fallback == 0
    st, o = f.step(t, (math.cos(0.5), math.sin(0.5), 0, 0), (0, 0, 0))
    assert st == 0 and o.angle_err > 0.2
    assert o.phase == QF_PHASE and o.fallback == 3


@BINDINGS
def test_desaturation_dipole_corners(b):
    """eq 5.50 m = B x (-k (h - h_d)) / |B|^2, clamped per axis to +-dipole_max: both clamps;
    no field (|B|^2 below 1e-20 T^2): no dipole; a momentum error that overflows: no dipole
    (never a non-finite command)."""
    big = float(np.finfo(b.dtype).max)
    f = b.fsw(J=J_A, k_desat=1.0, dipole_max=0.05)
    f.command("qf", (1, 0, 0, 0), 120.0)
    st, o = f.step(0, (1, 0, 0, 0), (0, 0, 0), h_w=(0.0, 1e-3, 1e-3), b_B=(2e-5, 0, 0))
    # B x ud = 2e-5 x (0, -1e-3, -1e-3) = (0, 2e-8, -2e-8) / 4e-10 = (0, 50, -50) -> clamped
    assert st == 0 and list(o.dipole) == pytest.approx([0.0, 0.05, -0.05], abs=1e-9)
    st, o = f.step(100, (1, 0, 0, 0), (0, 0, 0), h_w=(0.0, 1e-3, 1e-3), b_B=(0, 0, 0))
    assert st == 0 and list(o.dipole) == [0.0, 0.0, 0.0]
    g = b.fsw(J=J_A, k_desat=1.0, dipole_max=0.05, h_wd=(0.0, -big, 0.0))
    g.command("qf", (1, 0, 0, 0), 120.0)
    st, o = g.step(0, (1, 0, 0, 0), (0, 0, 0), h_w=(0.0, big, 0.0), b_B=(2e-5, 0, 0))
    assert st == 0 and list(o.dipole) == [0.0, 0.0, 0.0] and _finite(o)


@BINDINGS
def test_goal_changed_after_the_command_gives_the_safe_output(b):
    """The step checks the reference it hands the tracking law: a goal quaternion overwritten
    with NaN (an instance changed after its command) gives GS_ERR_NONFINITE and the safe
    output, and the tracking law's own check catches an inertia overwritten with inf."""
    f = b.fsw(J=J_A)
    f.command("qf", QF, 120.0)
    t, _ = _run(f, 3)
    assert _poke(b, f.inst, QF, (NAN, 0.5, 0.5, 0.5)) >= 1
    st, o = f.step(t, (1, 0, 0, 0), (0, 0, 0))
    assert b.status_name(st) == "GS_ERR_NONFINITE" and o.faults == 1
    assert np.all(np.isfinite(list(o.torque))) and list(o.dipole) == [0.0, 0.0, 0.0]
    g = b.fsw(J=J_A)
    g.command("qf", QF, 120.0)
    t, _ = _run(g, 3)
    assert _poke(b, g.inst, J_A, (INF, 0.05, 0.05)) >= 1
    st, o = g.step(t, (1, 0, 0, 0), (0, 0, 0))
    assert b.status_name(st) == "GS_ERR_NONFINITE" and _finite(o) and o.faults == 1


@BINDINGS
def test_spin_end_phase_beyond_the_turn_count(b):
    """A stabilisation time far beyond T (tau = 1e30 s, so t_switch = -1e30 s): the spin end
    starts at once and its phase v (t - t_switch) is beyond the int32 turn count; it is
    taken as is: a unit quaternion reference, rate v e_x, torque within u_max."""
    f = b.fsw(J=J_A, tau=1e30)
    f.command("spintarget", QF, 120.0, spin_v=0.01, end="spin")
    for k in range(5):
        st, o = f.step(100 * k, (1, 0, 0, 0), (0.01, 0, 0))
        assert st == 0 and _finite(o)
    assert o.phase == SPIN
    assert abs(np.linalg.norm(list(o.q_d)) - 1.0) < 1e-5
    assert list(o.w_d) == pytest.approx([0.01, 0.0, 0.0], rel=1e-6)
    assert np.all(np.abs(list(o.torque)) <= 1e-3 * (1 + 1e-6))


def _optimal(b, T=120.0, **cfg):
    cfg.setdefault("plan_budget", 4096)
    f = b.fsw(J=J_A, **cfg)
    f.command("natural", QF, T, plan_reserve=1.0, execution="optimal")
    return f


@BINDINGS
def test_optimal_execution_whose_burns_do_not_fit_falls_back(b):
    """u_max = 1e-5 N m: the planned motion exists but its two burns (about H / u_max long)
    do not fit in T (gs_burn_plan GS_ERR_TIME): plan fallback to quaternion feedback with
    that status."""
    f = _optimal(b, u_max=1e-5)
    _, o = _run(f, 15)
    assert o.phase == QF_PHASE and o.fallback == 1 and b.status_name(o.plan_status) == "GS_ERR_TIME"


@BINDINGS
@pytest.mark.parametrize("J,h_max", [(J_A, 1e-5), (J_A, 5e-4), ((0.0109, 0.05, 0.08), 9e-4)],
                         ids=["axial", "transverse", "third-axis"])
def test_optimal_execution_over_the_momentum_limit_falls_back(b, J, h_max):
    """h_max below the rescaled motion's momentum on one axis (the planning inertia
    axisymmetric, the vehicle's third moment 0.08 in the last case): limits fallback
    (GS_FSW_FALLBACK_LIMITS); with h_max at 1.3e-3 the same manoeuvre tracks."""
    for h, phase, fallback in ((h_max, QF_PHASE, 2), (1.3e-3, TRACK, 0)):
        f = b.fsw(J=J, J_plan=J_A, h_max=h, plan_budget=4096)
        f.command("natural", QF, 120.0, plan_reserve=1.0, execution="optimal")
        _, o = _run(f, 15)
        assert (o.phase, o.fallback) == (phase, fallback)


@BINDINGS
@pytest.mark.parametrize("axis", [(1.0, 0.0, 0.0), (1.0, 0.6, 0.0)], ids=["x", "xy"])
def test_optimal_execution_with_coarse_cycles(b, axis):
    """dt = 5 s, a 2.5 rad slew in 40 s (planned in the command step): the transverse rate
    turns by more than 0.1 rad over half a cycle (the direct sin/cos, not the series).
    Every command stays within u_max and du_max dt, the reference within GS_RATE_MAX,
    and the manoeuvre tracks without fallback."""
    e = np.asarray(axis) / np.linalg.norm(axis)
    f = b.fsw(J=J_A, dt=5.0, plan_budget=4096, k_w_track=0.1, k_q_track=0.005, tau=5.0)
    f.command("natural", (math.cos(1.25), *(math.sin(1.25) * e)), 40.0, plan_reserve=0.0, execution="optimal")
    prev = np.zeros(3)
    for k in range(7):
        st, o = f.step(5000 * k, (1, 0, 0, 0), (0, 0, 0))
        assert st == 0 and _finite(o)
        u = np.array(list(o.torque))
        assert np.all(np.abs(u) <= 1e-3 * (1 + 1e-6))
        assert np.all(np.abs(u - prev) <= 1e-2 * 5.0 * (1 + 1e-6))
        prev = u
        assert o.phase == TRACK and o.fallback == 0


@BINDINGS
@pytest.mark.parametrize("u_max,fallback,status", [(4.4, 1, "GS_ERR_RANGE"), (4.65, 2, "GS_OK"), (6.2, 0, "GS_OK")],
                         ids=["rescaled-out-of-range", "rescaled-over-rate", "fits"])
def test_optimal_execution_of_a_fast_slew(b, u_max, fallback, status):
    """3 rad in 0.4 s (w_max = GS_RATE_MAX, h_max out of the way): burns of about 0.1 s with
    u_max = 4.4 N m scale the motion's rates (T / (T - t_b)) past what the coning motion
    accepts (its set-up refuses: plan fallback, GS_ERR_RANGE); at 4.65 N m past GS_RATE_MAX
    on the sum of the rates (limits fallback); at 6.2 N m it fits and tracks."""
    f = b.fsw(J=J_A, dt=0.01, w_max=10.0, h_max=100.0, u_max=u_max, du_max=100.0 * u_max, tau=0.0,
              plan_budget=4096, k_w_qf=2.0, k_q_qf=2.0, k_w_track=5.0, k_q_track=5.0)
    f.command("natural", (math.cos(1.5), 0.0, 0.6 * math.sin(1.5), 0.8 * math.sin(1.5)), 0.4, plan_reserve=0.0,
              execution="optimal")
    st, o = f.step(0, (1, 0, 0, 0), (0, 0, 0))
    assert st == 0 and _finite(o)
    assert (o.fallback, b.status_name(o.plan_status)) == (fallback, status)
    assert o.phase == (TRACK if fallback == 0 else QF_PHASE)


@BINDINGS
def test_spin_end_in_the_orbit_frame(b):
    """The spin end held in the orbit frame (orbital_frame = 1): the reference rate is the
    spin v e_x plus the orbit frame's rate in body axes (identity attitudes: w_oi itself),
    its gyroscopic feed-forward enters the torque, which stays within u_max."""
    f = b.fsw(J=J_A, orbital_frame=1)
    f.command("spintarget", QF, 120.0, spin_v=0.01, end="spin")
    for k in range(5):
        st, o = f.step(100 * k, (1, 0, 0, 0), (0.01, 0, 1e-3), q_oi=(1, 0, 0, 0), w_oi_I=(0, 0, 1e-3))
        assert st == 0 and _finite(o) and o.phase == SPIN
    assert list(o.w_d) == pytest.approx([0.01, 0.0, 1e-3], rel=1e-6, abs=1e-9)
    assert np.all(np.abs(list(o.torque)) <= 1e-3 * (1 + 1e-6))


@BINDINGS
def test_hold_in_the_orbit_frame(b):
    """An eigen-axis slew of 0.02 rad in 3 s in the orbit frame, then the hold: q_f fixed in
    the orbit frame, the reference rate the frame's rate in body axes, torque within u_max."""
    f = b.fsw(J=J_A, orbital_frame=1)
    f.command("eigen", (math.cos(0.01), 0.0, math.sin(0.01), 0.0), 3.0, plan_reserve=0.0)
    for k in range(40):
        st, o = f.step(100 * k, (1, 0, 0, 0), (0, 0, 1e-3), q_oi=(1, 0, 0, 0), w_oi_I=(0, 0, 1e-3))
        assert st == 0 and _finite(o) and o.fallback == 0
        assert np.all(np.abs(list(o.torque)) <= 1e-3 * (1 + 1e-6))
    assert o.phase == HOLD
    assert list(o.w_d) == pytest.approx([0.0, 0.0, 1e-3], rel=1e-6, abs=1e-9)
    assert list(o.q_d) == pytest.approx([math.cos(0.01), 0.0, math.sin(0.01), 0.0], abs=1e-6)


@BINDINGS
@pytest.mark.parametrize("bad, status", [(INF, "GS_ERR_NONFINITE"), (20.0, "GS_ERR_RANGE")])
def test_qf_spin_rate_changed_after_the_command_gives_the_safe_output(b, bad, status):
    """Quaternion feedback to a spin (qf, end spin): its attitude set-point has a free phase
    and does not depend on the spin rate, so a rate v overwritten after the command (inf, or
    20 rad/s beyond GS_RATE_MAX) leaves q_d finite and only the rate reference bad: the
    step's reference check gives the status and the safe output."""
    v = 0.0123
    f = b.fsw(J=J_A)
    f.command("qf", QF, 120.0, spin_v=v, end="spin")
    t, o = _run(f, 3)
    assert o.phase == QF_PHASE and float(o.w_d[0]) == pytest.approx(v, rel=1e-6)
    assert _poke(b, f.inst, [v], [bad]) >= 1
    st, o = f.step(t, (1, 0, 0, 0), (0, 0, 0))
    assert b.status_name(st) == status and o.faults == 1
    assert np.all(np.isfinite(list(o.torque))) and list(o.dipole) == [0.0, 0.0, 0.0]
    assert all(math.isfinite(x) for x in o.q_d)
