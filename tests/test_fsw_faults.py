"""Flight module (gs_fsw_*): sequencing, fallback, and fault handling (NaN sensors,
non-unit quaternions, dt faults, missed cycles) with the documented safe output."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, PLAN_RESERVE_S, GeoslewError, SOFT

J_A = (0.0109, 0.05, 0.05)
QF = (0.5, 0.5, 0.5, 0.5)
BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])


def _name(b, st):
    return b.status_name(st)


def _spun_up(b, controller="natural", **cfg):
    """An instance that has planned (a budget that plans in one step, reserve 1 s) and run 30
    good cycles from rest at identity."""
    cfg.setdefault("plan_budget", 4096)
    f = b.fsw(J=J_A, **cfg)
    f.command(controller, QF, 120.0, plan_reserve=1.0)
    for k in range(30):
        st, o = f.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
        assert st == 0
    return f, o


def _plan_done(f, t0_ms=0, q=(1, 0, 0, 0), w=(0, 0, 0), max_steps=2000):
    """Step at 10 Hz from t0_ms while the module is in its PLAN phase; (next stamp, out)."""
    t = t0_ms
    for _ in range(max_steps):
        st, o = f.step(t, q, w)
        t += 100
        if o.phase != 5:
            return t, o
    raise AssertionError("still planning")


def _finite(o):
    return all(math.isfinite(x) for x in [*o.torque, *o.dipole, *o.q_d, *o.w_d, o.angle_err, o.w_err, o.t_man])


@BINDINGS
def test_natural_plans_onboard_and_tracks(b):
    f, o = _spun_up(b)
    assert o.phase == 2 and o.fallback == 0 and o.plan_status == 0
    assert np.linalg.norm(list(o.w_d)) > 1e-3   # a moving reference
    assert np.all(np.abs(list(o.torque)) <= 1e-3 * (1 + 1e-6))  # float32(1e-3) is 1e-3 + 4.7e-11


@BINDINGS
@pytest.mark.parametrize("bad", [
    {"q": (float("nan"), 0, 0, 0)}, {"q": (1.2, 0, 0, 0)}, {"q": (0, 0, 0, 0)},
    {"w": (0, float("inf"), 0)}, {"w": (0, 0, float("nan"))}, {"w": (20.0, 0, 0)},
])
def test_bad_sensor_gives_safe_output(b, bad):
    f, o = _spun_up(b)
    prev = np.array(list(o.torque))
    args = {"q": (1, 0, 0, 0), "w": (0, 0, 0)}
    args.update(bad)
    st, o = f.step(3000, args["q"], args["w"])
    assert _name(b, st) == "GS_ERR_SENSOR" and o.status == st
    assert _finite(o)
    u = np.array(list(o.torque))
    step = 1e-2 * 0.1
    expect = np.sign(prev) * np.maximum(np.abs(prev) - step, 0.0)
    assert np.allclose(u, expect, atol=1e-9)
    assert np.all(np.abs(u) <= np.abs(prev) + 1e-12)
    assert list(o.dipole) == [0.0, 0.0, 0.0]
    assert o.faults == 1
    # the next good sample resumes normal tracking
    st, o = f.step(3100, (1, 0, 0, 0), (0, 0, 0))
    assert st == 0 and o.phase == 2


@BINDINGS
def test_nan_stream_ramps_torque_to_zero_and_never_emits_nan(b):
    f, _ = _spun_up(b)
    for k in range(30, 60):
        st, o = f.step(100 * k, (float("nan"),) * 4, (float("nan"),) * 3, (float("nan"),) * 3, (float("nan"),) * 3)
        assert _name(b, st) == "GS_ERR_SENSOR" and _finite(o)
    assert list(o.torque) == [0.0, 0.0, 0.0]


@BINDINGS
def test_dt_faults(b):
    f, o = _spun_up(b)           # last stamp 2900 ms
    st, o = f.step(2900, (1, 0, 0, 0), (0, 0, 0))          # repeated stamp
    assert _name(b, st) == "GS_ERR_DT" and _finite(o)
    st, o = f.step(2800, (1, 0, 0, 0), (0, 0, 0))          # backwards
    assert _name(b, st) == "GS_ERR_DT"
    st, o = f.step(2920, (1, 0, 0, 0), (0, 0, 0))          # far too early (0.02 s)
    assert _name(b, st) == "GS_ERR_DT"
    st, o = f.step(3000, (1, 0, 0, 0), (0, 0, 0))          # on time again
    assert st == 0
    st, o = f.step(3300, (1, 0, 0, 0), (0, 0, 0))          # two missed cycles: bridged
    assert st == 0 and o.missed == 2
    st, o = f.step(3300 + 60_000, (1, 0, 0, 0), (0, 0, 0))  # a minute gap: far too large
    assert _name(b, st) == "GS_ERR_DT" and _finite(o)
    st, o = f.step(3400 + 60_000, (1, 0, 0, 0), (0, 0, 0))  # clock re-synchronised
    assert st == 0
    assert o.faults == 4


@BINDINGS
def test_missed_cycles_keep_reference_on_time(b):
    """Dropping cycles re-anchors the stepper: the reference equals the one of a run with
    no drops at the same time stamp."""
    f1 = b.fsw(J=J_A, plan_budget=4096)
    f2 = b.fsw(J=J_A, plan_budget=4096)
    for f in (f1, f2):
        f.command("natural", QF, 120.0)
    for k in range(202):  # 200 % 7 == 4 is dropped, 201 is not: end on a common stamp
        _, o1 = f1.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
        if k % 7 not in (3, 4):
            _, o2 = f2.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
    assert o2.missed > 0
    tol = 1e-12 if b is DOUBLE else 1e-5
    assert np.allclose(list(o1.q_d), list(o2.q_d), atol=tol)
    assert np.allclose(list(o1.w_d), list(o2.w_d), atol=tol)


@BINDINGS
def test_not_init_and_null(b):
    inst = b.ffi.new("gs_fsw_t *")
    out = b.ffi.new("gs_fsw_out_t *")
    inp = b.ffi.new("gs_fsw_in_t *")
    st = b.lib.gs_fsw_step(inst, inp, out)
    assert _name(b, st) == "GS_ERR_NOT_INIT" and out.status == st and list(out.torque) == [0, 0, 0]
    assert _name(b, b.lib.gs_fsw_step(inst, inp, b.ffi.NULL)) == "GS_ERR_NULL"
    f, _ = _spun_up(b)
    st = b.lib.gs_fsw_step(f.inst, b.ffi.NULL, out)
    assert _name(b, st) == "GS_ERR_NULL" and _finite(out)


def test_fallback_when_plan_fails():
    """A rate bound too small for any exact root: the planner fails, the module flies
    quaternion feedback and says why."""
    f = FLOAT.fsw(J=J_A, w_max=1e-4)
    f.command("natural", QF, 120.0)
    _, o = _plan_done(f)
    assert o.status == 0 and o.phase == 1 and o.fallback == 1
    assert FLOAT.status_name(o.plan_status) in ("GS_ERR_RATE_LIMIT", "GS_ERR_NO_FEASIBLE_PLAN", "GS_ERR_RANGE")
    assert list(o.q_d) == pytest.approx([0.5, 0.5, 0.5, 0.5]) and list(o.w_d) == [0, 0, 0]


def test_fallback_when_reference_exceeds_wheels():
    """A 10 s natural-motion slew needs more wheel momentum / spin-up than Table 4.2 gives."""
    f = FLOAT.fsw(J=J_A, w_max=2.0, plan_budget=4096)
    f.command("natural", QF, 25.0, plan_reserve=1.0)   # T - tau - plan_reserve = 4 s
    _, o = _plan_done(f)
    assert o.status == 0 and o.phase == 1 and o.fallback == 2 and o.plan_status == 0


def test_fallback_when_tau_leaves_no_time():
    f = FLOAT.fsw(J=J_A)
    f.command("natural", QF, 15.0)          # T <= tau
    st, o = f.step(0, (1, 0, 0, 0), (0, 0, 0))
    assert o.phase == 1 and o.fallback == 1 and FLOAT.status_name(o.plan_status) == "GS_ERR_TIME"


def test_fallback_on_tracking_error():
    """The body does not follow (the plant is frozen at identity): beyond track_err_max the
    module drops to quaternion feedback."""
    f = FLOAT.fsw(J=J_A, track_err_max=0.05, plan_budget=4096)
    f.command("natural", QF, 120.0)
    phases = []
    for k in range(400):
        _, o = f.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
        phases.append(o.phase)
    assert phases[0] == 5 and 2 in phases and phases[-1] == 1 and o.fallback == 3


def test_phase_switch_at_T_minus_tau_and_pure_spin_end():
    f = FLOAT.fsw(J=J_A, plan_budget=4096)
    f.command("natural", QF, 120.0)
    seen = {}
    for k in range(1201):
        _, o = f.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
        seen.setdefault(o.phase, k)
    reserve = PLAN_RESERVE_S["natural"]
    assert seen[5] == 0 and seen[2] == round(reserve / 0.1) and seen[3] == 1000
    g = FLOAT.fsw(J=J_A, w_max=0.2, plan_budget=4096)
    g.command("spin", QF, 120.0, spin_v=5.236e-3, end="spin")
    for k in range(1001):
        _, o = g.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
    assert o.phase == 4 and o.fallback == 0
    assert list(o.w_d) == pytest.approx([5.236e-3, 0, 0], abs=1e-9)


def test_command_validation():
    f = FLOAT.fsw(J=J_A)
    for kw, status in ((dict(controller="qf", q_f=(1.3, 0, 0, 0), T=100.0), "GS_ERR_NOT_UNIT"),
                       (dict(controller="qf", q_f=QF, T=-1.0), "GS_ERR_TIME"),
                       (dict(controller=7, q_f=QF, T=100.0), "GS_ERR_CONFIG"),
                       (dict(controller="natural", q_f=QF, T=100.0, end="spin"), "GS_ERR_CONFIG"),
                       (dict(controller="spin", q_f=QF, T=100.0, spin_v=0.0), "GS_ERR_RANGE")):
        with pytest.raises(GeoslewError) as e:
            f.command(**kw)
        assert e.value.name == status


def test_cfg_validation():
    for kw, status in (({"dt": 0.0}, "GS_ERR_DT"), ({"dt": 11.0}, "GS_ERR_DT"),
                       ({"J": (0.01, -1.0, 0.05)}, "GS_ERR_INERTIA"), ({"J_plan": (0.01, 0.0, 0.05)}, "GS_ERR_INERTIA"),
                       ({"h_max": 0.0}, "GS_ERR_RANGE"), ({"spinup_frac": 1.5}, "GS_ERR_RANGE"),
                       ({"k_desat": 1.0, "dipole_max": 0.0}, "GS_ERR_RANGE"), ({"max_missed": 1000}, "GS_ERR_CONFIG"),
                       ({"tau": float("nan")}, "GS_ERR_NONFINITE")):
        with pytest.raises(GeoslewError) as e:
            FLOAT.fsw(**{"J": J_A, **kw})
        assert e.value.name == status


def test_desaturation_dipole_law_and_saturation():
    """eq 5.50: u_des = -k (h_w - h_wd), m = sat(B x u_des / |B|^2); m x B = u_des's part
    perpendicular to B."""
    f = DOUBLE.fsw(J=J_A, k_desat=1e-4, dipole_max=0.2)
    B = np.array([2e-5, -1e-5, 3e-5])
    h = np.array([1e-3, -2e-3, 0.5e-3])
    _, o = f.step(0, (1, 0, 0, 0), (0, 0, 0), h, B)
    m = np.array(list(o.dipole))
    ud = -1e-4 * h
    assert np.max(np.abs(m)) < 0.2  # not saturated
    assert np.allclose(m, np.clip(np.cross(B, ud) / (B @ B), -0.2, 0.2), rtol=1e-12)
    perp = ud - (ud @ B) / (B @ B) * B
    assert np.allclose(np.cross(m, B), perp, rtol=1e-9, atol=1e-18)
    g = DOUBLE.fsw(J=J_A, k_desat=10.0, dipole_max=0.2)
    _, o = g.step(0, (1, 0, 0, 0), (0, 0, 0), h, B)
    assert np.max(np.abs(list(o.dipole))) == pytest.approx(0.2)
    _, o = g.step(100, (1, 0, 0, 0), (0, 0, 0), h, (0.0, 0.0, 0.0))   # no field: no dipole
    assert list(o.dipole) == [0.0, 0.0, 0.0]
    st, o = g.step(200, (1, 0, 0, 0), (0, 0, 0), h, (float("nan"), 0.0, 0.0))
    assert DOUBLE.status_name(st) == "GS_ERR_SENSOR" and list(o.dipole) == [0.0, 0.0, 0.0]


def test_orbital_frame_adds_w_oi():
    """Holding the orbit-frame attitude: w_d is the orbit rate seen in body axes."""
    w_oi = np.array([0.0, 0.0, 1.1e-3])
    f = DOUBLE.fsw(J=J_A, orbital_frame=1)
    f.command("qf", (1, 0, 0, 0), 100.0)
    q = np.array([math.cos(0.3), 0.0, math.sin(0.3), 0.0])
    _, o = f.step(0, q, (0, 0, 0), q_oi=q, w_oi_I=w_oi)
    from pyharness.reference.quat import conj, rotate
    assert np.allclose(list(o.w_d), rotate(conj(q), w_oi), atol=1e-15)
    assert o.angle_err == pytest.approx(0.0, abs=1e-12)
    st, o = f.step(100, q, (0, 0, 0), q_oi=(2.0, 0, 0, 0), w_oi_I=w_oi)
    assert DOUBLE.status_name(st) == "GS_ERR_SENSOR"


def _timing_model(b, dt_cfg: float, max_missed: int, d: int) -> tuple[bool, int]:
    """The timing rule of fsw.h in the build's own precision: (accepted, cycles missed)."""
    r = b.dtype.type
    dt = r(d) * r(0.001)
    c = r(dt_cfg)
    if dt < r(0.5) * c or dt > (r(max_missed) + r(1.5)) * c:
        return False, 0
    n = int(dt / c + r(0.5))
    return True, max(n - 1, 0)


@BINDINGS
@pytest.mark.parametrize("dt_cfg", [0.1, 0.0125, 0.25, 0.003, 1.0])
def test_integer_timing_path_classifies_gaps_as_the_float_rule(b, dt_cfg):
    """gs_fsw_step takes a nominal gap by integer compares against a range derived at init;
    every gap up to past the accept limit must get the float rule's verdict and count."""
    max_missed = 3
    top = int((max_missed + 2.0) * dt_cfg * 1000) + 3
    gaps = range(1, top) if top < 2500 else sorted(
        {d for k in (0.5, 1.0, 2.0, 3.0, 4.0, 4.5) for d in range(int(k * dt_cfg * 1000) - 4, int(k * dt_cfg * 1000) + 5)})
    for d in gaps:
        f = b.fsw(J=J_A, dt=dt_cfg, max_missed=max_missed)
        st0, _ = f.step(1000, (1, 0, 0, 0), (0, 0, 0))
        assert st0 == 0
        st, o = f.step(1000 + d, (1, 0, 0, 0), (0, 0, 0))
        ok, missed = _timing_model(b, dt_cfg, max_missed, d)
        assert (st == 0) == ok, f"gap {d} ms at dt {dt_cfg} s: status {_name(b, st)}"
        if ok:
            assert o.missed == missed, f"gap {d} ms at dt {dt_cfg} s"
