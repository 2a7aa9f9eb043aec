"""C tracking law (gs_track_*) against the Python reference controller on hypothesis states."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness.flight import DOUBLE, FLOAT, GeoslewError, SOFT
from pyharness.reference import control
from pyharness.reference.quat import conj, mul

J_A = (0.0109, 0.05, 0.05)

unit = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
    lambda v: np.linalg.norm(v) > 0.1).map(lambda v: np.asarray(v) / np.linalg.norm(v))
rate = st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3).map(np.asarray)
gain = st.floats(0.0, 5.0)
inertia = st.lists(st.floats(1e-3, 10.0), min_size=3, max_size=3)


@settings(max_examples=300, deadline=None)
@given(J=inertia, k_w=gain, k_q=gain, q=unit, w=rate, q_d=unit, w_d=rate)
def test_pd_matches_reference_double(J, k_w, k_q, q, w, q_d, w_d):
    u_c, we_c, ang_c = DOUBLE.track_pd(J, k_w, k_q, q, w, q_d, w_d)
    u_r, we_r, ang_r = control.pd_torque(J, k_w, k_q, q, w, q_d, w_d)
    scale = max(J) * (k_w + k_q) + 1e-30
    assert np.allclose(u_c, u_r, rtol=1e-12, atol=1e-13 * scale)
    assert we_c == pytest.approx(we_r, rel=1e-12, abs=1e-15)
    assert ang_c == pytest.approx(ang_r, abs=1e-7)


@settings(max_examples=300, deadline=None)
@given(k_w=gain, k_q=gain, q=unit, w=rate, q_d=unit, w_d=rate)
def test_pd_matches_reference_float(k_w, k_q, q, w, q_d, w_d):
    u_c, _, _ = FLOAT.track_pd(J_A, k_w, k_q, q, w, q_d, w_d)
    u_r, _, _ = control.pd_torque(J_A, k_w, k_q, q, w, q_d, w_d)
    scale = 0.05 * (k_w * 1.0 + k_q) + 1e-30
    # near q_e0 = 0 the short-way sign may legitimately differ between float and double
    qe0 = float(np.dot(q_d, q))
    if abs(qe0) > 1e-5:
        assert np.allclose(u_c, u_r, rtol=1e-5, atol=2e-6 * scale)


def test_short_way_sign():
    """A 350 deg error about x is fed back as -10 deg (the short way), not +350."""
    th = math.radians(350.0)
    q = np.array([math.cos(th / 2), math.sin(th / 2), 0.0, 0.0])
    u, _, ang = DOUBLE.track_pd(J_A, 0.0, 1.0, q, (0, 0, 0), (1, 0, 0, 0), (0, 0, 0))
    assert ang == pytest.approx(math.radians(10.0), abs=1e-12)
    assert u[0] > 0.0  # pushes back towards +x rotation, the short way
    u2, _, _ = DOUBLE.track_pd(J_A, 0.0, 1.0, -q, (0, 0, 0), (1, 0, 0, 0), (0, 0, 0))
    assert np.allclose(u, u2)


limit_vec = st.lists(st.floats(-5e-3, 5e-3), min_size=3, max_size=3)
prev_vec = st.lists(st.floats(-1e-3, 1e-3), min_size=3, max_size=3)


@settings(max_examples=300, deadline=None)
@given(u=limit_vec, p=prev_vec, dt=st.floats(1e-3, 2.0))
def test_limit_matches_reference(u, p, dt):
    got, mask = DOUBLE.track_limit(u, p, dt, 1e-3, 1e-2)
    ref = control.limit(u, p, dt, 1e-3, 1e-2)
    assert np.array_equal(got, ref)
    assert np.all(np.abs(got) <= 1e-3)
    assert np.all(np.abs(got - np.asarray(p)) <= 1e-2 * dt + 1e-18)
    for i in range(3):
        assert bool(mask & (1 << i)) == (got[i] != u[i])


@pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
def test_track_step_sequence_with_coast_matches_reference(binding):
    rng = np.random.default_rng(5)
    cfg = binding._track_cfg(J_A, 1.81, 0.83, 1e-3, 1e-2, 1e-4, 2e-4)
    tr = binding.ffi.new("gs_track_t *")
    binding.call("gs_track_init", tr, cfg)
    ref = control.ReferenceController(J_A, 1.81, 0.83, 1e-3, 1e-2, 1e-4, 2e-4)
    out = binding.ffi.new("gs_track_out_t *")
    coasted = 0
    for k in range(400):
        q = rng.normal(size=4); q /= np.linalg.norm(q)
        dq = np.concatenate([[1.0], rng.normal(scale=1e-3, size=3)]); dq /= np.linalg.norm(dq)
        w_d = rng.normal(scale=0.01, size=3)
        w = w_d + rng.normal(size=3) * (3e-4 if k % 40 < 20 else 5e-5)
        a = [binding.array(x, n) for x, n in ((q, 4), (w, 3), (dq, 4), (w_d, 3))]
        q_d = mul(q, conj(dq))
        a[2] = binding.array(q_d, 4)
        binding.call("gs_track_step", tr, *[binding.ptr(x) for x in a], 0.1, 1, out)
        u_ref = ref.step(q, w, q_d, w_d, 0.1, True)
        assert bool(out.coasting) == ref.coasting
        coasted += ref.coasting
        atol = 1e-15 if binding is DOUBLE else 2e-8  # float: cancellation in q_d* (x) q
        assert np.allclose(list(out.u), u_ref, rtol=0.0, atol=atol), k
    assert 20 < coasted < 380  # both branches of the hysteresis were exercised


@pytest.mark.parametrize("bad, status", [
    ((float("nan"), 0, 0, 0), "GS_ERR_NONFINITE"),
    ((1.1, 0, 0, 0), "GS_ERR_NOT_UNIT"),
])
def test_pd_rejects_bad_quaternion(bad, status):
    with pytest.raises(GeoslewError) as e:
        FLOAT.track_pd(J_A, 1, 1, bad, (0, 0, 0), (1, 0, 0, 0), (0, 0, 0))
    assert e.value.name == status


def test_pd_rejects_huge_rate_and_limit_rejects_bad_dt():
    with pytest.raises(GeoslewError) as e:
        FLOAT.track_pd(J_A, 1, 1, (1, 0, 0, 0), (11.0, 0, 0), (1, 0, 0, 0), (0, 0, 0))
    assert e.value.name == "GS_ERR_RANGE"
    for dt in (0.0, -0.1, float("nan")):
        with pytest.raises(GeoslewError) as e:
            FLOAT.track_limit((0, 0, 0), (0, 0, 0), dt, 1e-3, 1e-2)
        assert e.value.name == "GS_ERR_DT"


def test_track_cfg_validation():
    for kw, status in (({"J": (0, 1, 1)}, "GS_ERR_INERTIA"), ({"k_w": -1.0}, "GS_ERR_RANGE"),
                       ({"u_max": 0.0}, "GS_ERR_RANGE"), ({"coast_off": 2e-4, "coast_on": 1e-4}, "GS_ERR_RANGE"),
                       ({"du_max": float("inf")}, "GS_ERR_NONFINITE")):
        args = dict(J=J_A, k_w=1.0, k_q=1.0, u_max=1e-3, du_max=1e-2, coast_off=0.0, coast_on=0.0)
        args.update(kw)
        cfg = FLOAT._track_cfg(**args)
        tr = FLOAT.ffi.new("gs_track_t *")
        assert FLOAT.status_name(FLOAT.lib.gs_track_init(tr, cfg)) == status


@pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
def test_track_step_integral_matches_reference(binding):
    """Integral action with anti-windup (bounded z, zone, conditional integration on limited
    axes, reset) against the independent double reference, step by step."""
    rng = np.random.default_rng(11)
    k_i, i_max, i_zone = 0.05, 2e-4, 0.1
    cfg = binding._track_cfg(J_A, 0.6, 0.12, 1e-3, 1e-2)
    cfg.k_i, cfg.i_max, cfg.i_zone = k_i, i_max, i_zone
    tr = binding.ffi.new("gs_track_t *")
    binding.call("gs_track_init", tr, cfg)
    ref = control.ReferenceController(J_A, 0.6, 0.12, 1e-3, 1e-2, k_i=k_i, i_max=i_max, i_zone=i_zone)
    out = binding.ffi.new("gs_track_out_t *")
    q_d = np.array([0.5, 0.5, -0.5, 0.5])
    bias = np.array([0.02, -0.01, 0.015])   # a persistent error: the integrator reaches its bound
    saw_bound = saw_limited = saw_frozen = 0
    for k in range(600):
        if k == 300:
            binding.call("gs_track_reset_integral", tr)
            ref.reset_integral()
        dq = np.concatenate([[1.0], bias * (10.0 if k % 100 < 10 else 1.0) + rng.normal(scale=2e-3, size=3)])
        dq /= np.linalg.norm(dq)
        q = mul(q_d, dq)
        w = rng.normal(scale=1e-3, size=3)
        a = [binding.array(x, n) for x, n in ((q, 4), (w, 3), (q_d, 4), (np.zeros(3), 3))]
        binding.call("gs_track_step", tr, *[binding.ptr(x) for x in a], 0.1, 0, out)
        u_ref = ref.step(q, w, q_d, np.zeros(3), 0.1, False)
        atol = 1e-15 if binding is DOUBLE else 5e-8
        assert np.allclose(list(out.u), u_ref, rtol=0.0, atol=atol), k
        assert np.allclose(list(tr.z), ref.z, rtol=1e-4 if binding is not DOUBLE else 1e-12, atol=1e-9), k
        u_int = np.array(list(out.u_int))
        assert np.all(np.abs(u_int) <= i_max * (1 + 1e-6))
        saw_bound += bool(np.any(np.abs(u_int) >= i_max * (1 - 1e-6)))
        saw_limited += out.limited != 0
        saw_frozen += bool(np.any(ref.limited_prev))
    assert saw_bound > 10 and saw_limited > 5 and saw_frozen > 5
    binding.call("gs_track_reset", tr, binding.ffi.NULL)
    assert list(tr.z) == [0.0, 0.0, 0.0]


def test_track_integral_cfg_validation():
    for kw, status in (({"k_i": -1.0}, "GS_ERR_RANGE"), ({"k_i": 0.1, "i_max": 0.0, "i_zone": 0.1}, "GS_ERR_RANGE"),
                       ({"k_i": 0.1, "i_max": 1e-4, "i_zone": 0.0}, "GS_ERR_RANGE"),
                       ({"k_i": 0.1, "i_max": 2e-3, "i_zone": 0.1}, "GS_ERR_RANGE"),
                       ({"i_max": -1e-4}, "GS_ERR_RANGE"), ({"i_zone": -0.1}, "GS_ERR_RANGE"),
                       ({"i_zone": float("nan")}, "GS_ERR_NONFINITE"), ({"k_i": 0.1, "i_max": 1e-4, "i_zone": 0.1}, "GS_OK")):
        cfg = FLOAT._track_cfg(J_A, 1.0, 1.0, 1e-3, 1e-2)
        for k, v in kw.items():
            setattr(cfg, k, v)
        tr = FLOAT.ffi.new("gs_track_t *")
        assert FLOAT.status_name(FLOAT.lib.gs_track_init(tr, cfg)) == status


@pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
@pytest.mark.parametrize("k_w,k_q,coast", [(0.3, 0.12, False), (0.6, 0.0, False), (0.6, 0.12, True)],
                         ids=["underdamped", "k_q=0", "coasting"])
def test_track_integral_edges_match_reference(binding, k_w, k_q, coast):
    """The integrator's corners against the independent reference, step by step: an
    underdamped PD (k_w^2 < 2 k_q: the slowest root's real part is k_w / 2), no attitude gain
    (r = 0: the rate term of the integrand off), and coasting cycles (no update while the
    torque is off), with torque-limited axes whose update only may shrink |z|."""
    rng = np.random.default_rng(5)
    k_i, i_max, i_zone = 0.05, 2e-4, 1.0
    cfg = binding._track_cfg(J_A, k_w, k_q, 1e-3, 1e-2, *((2e-3, 4e-3) if coast else (0.0, 0.0)))
    cfg.k_i, cfg.i_max, cfg.i_zone = k_i, i_max, i_zone
    tr = binding.ffi.new("gs_track_t *")
    binding.call("gs_track_init", tr, cfg)
    ref = control.ReferenceController(J_A, k_w, k_q, 1e-3, 1e-2, *((2e-3, 4e-3) if coast else (0.0, 0.0)),
                                      k_i=k_i, i_max=i_max, i_zone=i_zone)
    out = binding.ffi.new("gs_track_out_t *")
    q_d = np.array([0.5, 0.5, -0.5, 0.5])
    saw_coast = saw_shrink = 0
    for k in range(300):
        bias = np.array([0.02, -0.01, 0.015]) * (1.0 if (k // 40) % 2 == 0 else -1.0)
        dq = np.concatenate([[1.0], bias * (20.0 if k % 40 < 6 else 1.0) + rng.normal(scale=2e-3, size=3)])
        dq /= np.linalg.norm(dq)
        q = mul(q_d, dq)
        w = rng.normal(scale=1e-3 if not coast or k % 20 < 10 else 1e-4, size=3)
        a = [binding.array(x, n) for x, n in ((q, 4), (w, 3), (q_d, 4), (np.zeros(3), 3))]
        z_before = np.array(list(tr.z))
        limited_before = int(tr.limited_prev)
        binding.call("gs_track_step", tr, *[binding.ptr(x) for x in a], 0.1, 1 if coast else 0, out)
        u_ref = ref.step(q, w, q_d, np.zeros(3), 0.1, coast)
        atol = 1e-15 if binding is DOUBLE else 5e-8
        assert np.allclose(list(out.u), u_ref, rtol=0.0, atol=atol), k
        # float32: z sums 300 updates (about 1e-7 of z_max = i_max / (k_i J_1) = 0.37 apart)
        assert np.allclose(list(tr.z), ref.z, rtol=1e-4 if binding is not DOUBLE else 1e-12,
                           atol=1e-7 if binding is not DOUBLE else 1e-12), k
        assert out.coasting == ref.coasting
        saw_coast += bool(out.coasting)
        z = np.array(list(tr.z))
        saw_shrink += bool(limited_before and np.any((np.abs(z) < np.abs(z_before)) & ((limited_before >> np.arange(3)) & 1 == 1)))
    assert (saw_coast > 0) == coast
    # a limited axis whose update shrinks |z| (the torque saturates on the excursions; not
    # with k_q = 0, nor while the coasting cycles keep the integrator still)
    assert saw_shrink > 0 or k_q == 0.0 or coast
