"""Asymmetric free rigid body (include/geoslew/asym.h, docs/derivations.md §9): the cases
the coverage gate (issue 10) found untested, on the float, soft (GS_SOFT_KERNELS) and double
builds, through gs_asym_init / gs_asym_eval.

- Every ordering of the inertias and every sign pattern of the rates, including the bodies
  whose body -> triad frame is a half turn (the trace of the signed permutation is -1, so
  Shepperd's method takes its x or y branch): against the independent double reference
  (pyharness/reference/asym.py).
- Rates so small against the spin that the energy terms e_z underflow (amplitudes 0, n = 0,
  no precession integral): the motion is the spin about the third axis to every digit.
- Near the unstable spin about the middle axis: m' below the smallest Carlson argument is
  GS_ERR_RANGE (the instance untouched); just above it the motion is set up and keeps
  |J w| and the energy; the exact separatrix is GS_ERR_RANGE.
- Inertias so large that |J w| or the energy overflows (GS_ERR_NONFINITE), momenta below
  GS_ASYM_H_MIN (GS_ERR_RANGE); inertias whose products J_x J_y J_z overflow (1e13 and up in
  float) are set up on J scaled by a power of two: bit for bit the motion of the body 2^-k J.
- Instances changed after their init (kind, h, t_max, the spin's attitude) are refused
  (GS_ERR_NOT_INIT, GS_ERR_TIME, GS_ERR_NONFINITE), outputs untouched.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference import quat
from pyharness.reference.asym import AsymMotion

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
TOL = {"float": 2e-5, "soft": 2e-5, "double": 1e-10}


def _rounded(b, x):
    return b.dtype.type(np.asarray(x, dtype=np.float64)).astype(np.float64)


def _assert_invariants_along(b, a, ts, J, h0, q, w, tol: float, atol_scale: float) -> None:
    """Sample the motion a at the times ts (every call GS_OK) and check that each sample
    keeps |J w| = a.h, the energy a.energy and the inertial momentum h0 (q rotates J w to h0)."""
    qa, wa = np.empty((len(ts), 4)), np.empty((len(ts), 3))
    for k, t in enumerate(ts):
        assert b.lib.gs_asym_eval(a, float(t), q, w) == b.lib.GS_OK
        qa[k], wa[k] = list(q), list(w)
    hb = J * wa
    np.testing.assert_allclose(np.linalg.norm(hb, axis=1), float(a.h), rtol=tol)
    np.testing.assert_allclose(0.5 * np.sum(hb * wa, axis=1), float(a.energy), rtol=2 * tol)
    np.testing.assert_allclose(quat.rotate(qa, hb), np.broadcast_to(h0, hb.shape), atol=atol_scale * tol * float(a.h))


def _init(b, J, w0, q_i=(1.0, 0.0, 0.0, 0.0)):
    cfg = b.ffi.new("gs_asym_cfg_t *")
    cfg.J, cfg.w0, cfg.q_i = list(J), list(w0), list(q_i)
    a = b.ffi.new("gs_asym_t *")
    a.kind, a.t_max = 77, 5.0                     # so that "untouched" can be seen
    return b.status_name(b.lib.gs_asym_init(a, cfg)), a


def _eval(b, a, t):
    q = b.ffi.new("gs_real_t[4]", [9.0] * 4)
    w = b.ffi.new("gs_real_t[3]", [9.0] * 3)
    st = b.status_name(b.lib.gs_asym_eval(a, float(t), q, w))
    return st, np.array(list(q)), np.array(list(w))


def _against_reference(b, name, J, w0, n=5):
    J, w0 = _rounded(b, J), _rounded(b, w0)
    st, a = _init(b, J, w0)
    assert st == "GS_OK", (J, w0)
    ref = AsymMotion(J, w0)
    ts = np.linspace(0.0, min(20.0 / max(ref.phase_max_rate, 1e-9), 200.0), n)
    qr, wr = ref.eval(ts)
    for k, t in enumerate(ts):
        st, q, w = _eval(b, a, t)
        assert st == "GS_OK"
        assert float(quat.angle_between(q, qr[k])) <= 2 * TOL[name], (J, w0, t)
        np.testing.assert_allclose(w, wr[k], atol=TOL[name] * max(1.0, float(np.max(np.abs(w0)))))
    return a


@pytest.mark.parametrize("name", BUILDS)
def test_every_axis_order_and_rate_sign(name: str) -> None:
    b = BUILDS[name]
    kinds = set()
    for perm in itertools.permutations(range(3)):
        J = [[1.0, 1.5, 2.0][i] for i in perm]
        for sg in itertools.product((1.0, -1.0), repeat=3):
            a = _against_reference(b, name, J, np.multiply(sg, [0.1, 0.2, 0.3]), n=2)
            kinds.add(int(a.pole))
    # the polhode about the largest axis with the rate on it negative: a half-turn frame
    for w0 in ([0.1, 0.1, -0.18], [0.1, -0.1, -0.18], [-0.1, 0.1, -0.18]):
        a = _against_reference(b, name, [2.0, 1.5, 1.0], w0)
        assert int(a.pole) == 2
        kinds.add(int(a.pole))
    assert kinds == {0, 2}


@pytest.mark.parametrize("name", BUILDS)
def test_rates_whose_energy_terms_underflow(name: str) -> None:
    b = BUILDS[name]
    tiny = 1e-170 if b.ctype == "double" else 1e-25     # squares below the subnormal range
    for J in ([1.0, 1.5, 2.0], [2.0, 1.5, 1.0]):
        for w0 in ([tiny, tiny, 0.5], [-tiny, tiny, -0.5], [0.5, tiny, -tiny]):
            st, a = _init(b, J, w0)
            assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM
            for t in (0.0, 1.0, 7.5):
                st, q, w = _eval(b, a, t)
                assert st == "GS_OK"
                # the spin: q = exp(t w0), w = w0 (the tiny components below resolution)
                assert float(quat.angle_between(q, quat.exp(t * np.asarray(w0)))) <= TOL[name]
                np.testing.assert_allclose(w, w0, atol=TOL[name])


@pytest.mark.parametrize("name", BUILDS)
def test_near_the_middle_axis_spin(name: str) -> None:
    b = BUILDS[name]
    d = b.ctype == "double"
    J = [1.0, 2.0, 3.0]
    # m' ~ 3 (w_small / w_mid)^2 below GS_ELL_ARG_MIN: refused, instance untouched
    small = 1e-150 if d else 1e-12
    for w0 in ([0.0, 1.0, small], [small, 1.0, 0.0], [small, 1.0, small], [-small, 1.0, small]):
        st, a = _init(b, J, w0)
        assert st == "GS_ERR_RANGE", w0
        assert (int(a.kind), float(a.t_max)) == (77, 5.0)
    # above it: set up, |J w| and the energy kept along the motion
    ok = 1e-130 if d else 1e-9
    for w0 in ([0.0, 1.0, ok], [ok, 1.0, 0.0], [ok, -1.0, ok]):
        st, a = _init(b, J, w0)
        assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM, w0
        assert 0.0 < float(a.mc) < 1e-12
        h0, e0 = float(a.h), float(a.energy)
        for t in (0.0, 3.0, 11.0):
            st, q, w = _eval(b, a, t)
            assert st == "GS_OK"
            assert np.linalg.norm(np.multiply(J, w)) == pytest.approx(h0, rel=10 * TOL[name])
            assert 0.5 * float(np.dot(J, w * w)) == pytest.approx(e0, rel=10 * TOL[name])
    # the exact separatrix: 2 (2 - 5) + 6 (6 - 5) = 0
    for w0 in ([1.0, 0.1, 1.0], [1.0, -0.1, -1.0]):
        st, a = _init(b, [2.0, 5.0, 6.0], w0)
        assert st == "GS_ERR_RANGE"
        assert (int(a.kind), float(a.t_max)) == (77, 5.0)


@pytest.mark.parametrize("name", BUILDS)
def test_momentum_out_of_range(name: str) -> None:
    b = BUILDS[name]
    d = b.ctype == "double"
    big = 1e307 if d else 1e37
    # |J w| overflows: 2e38 x 10 (float), 2e307 x 10 (double)
    assert _init(b, [10 * big, 15 * big, 20 * big], [10.0, 10.0, 10.0])[0] == "GS_ERR_NONFINITE"
    # |J w| = 2.7e38 is finite, the energy 1/2 sum J w^2 = 2.25e39 is not (float; x1e269 double)
    assert _init(b, [big, 1.5 * big, 2 * big], [10.0, 10.0, 10.0])[0] == "GS_ERR_NONFINITE"
    # an axisymmetric pair whose sum overflows: the mean inertia Js of the natural form is not
    # finite (GS_ERR_NONFINITE from gs_natural_init)
    top = 1.7e308 if d else 3e38
    for w0 in ([1e-30, 1e-30, 0.0], [0.0, 1e-30, 1e-30]):
        st, a = _init(b, [top / 3, top, top], w0)
        assert st == "GS_ERR_NONFINITE" and (int(a.kind), float(a.t_max)) == (77, 5.0)
    # huge inertias with tiny rates: the energy terms J (J_a - J_b) w^2 underflow to 0
    # (e_x = 0: the precondition (J_z - J_y) e_x > 0 of the elliptic form fails)
    for s in (1e30, 1e-30) if not d else (1e300, 1e-300):
        st, a = _init(b, [s, 1.5 * s, 2 * s], [1e-20, 2e-20, 3e-20] if not d else [1e-160, 2e-160, 3e-160])
        assert st == "GS_ERR_RANGE" and (int(a.kind), float(a.t_max)) == (77, 5.0)
    # below GS_ASYM_H_MIN (1e-12 float, 1e-139 double)
    low = 1e-150 if d else 1e-13
    st, a = _init(b, [1.0, 1.5, 2.0], [low, low, low])
    assert st == "GS_ERR_RANGE" and (int(a.kind), float(a.t_max)) == (77, 5.0)


@pytest.mark.parametrize("name", BUILDS)
def test_instances_changed_after_init(name: str) -> None:
    b = BUILDS[name]
    J = [1.0, 1.5, 2.0]
    for w0 in ([0.1, 0.2, 0.3], [0.2, 0.0, 0.0], [0.1, 0.2, 0.1]):        # asym, spin, axisym (J0 = J2)
        Jw = [1.0, 1.5, 1.0] if w0 == [0.1, 0.2, 0.1] else J
        for field, value in (("kind", 7), ("kind", -1), ("h", -1.0), ("t_max", 0.0), ("t_max", math.nan)):
            st, a = _init(b, Jw, w0)
            assert st == "GS_OK"
            setattr(a, field, value)
            st, q, w = _eval(b, a, 0.5)
            assert st == "GS_ERR_NOT_INIT" and np.all(q == 9.0) and np.all(w == 9.0)
    # the axisymmetric form past its own time limit: the natural motion refuses the time
    st, a = _init(b, [1.0, 1.5, 1.0], [0.1, 0.2, 0.1])
    assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_AXISYM
    t_lim = float(a.t_max)
    a.t_max = 4.0 * t_lim
    st, q, w = _eval(b, a, 2.0 * t_lim)
    assert st == "GS_ERR_TIME" and np.all(q == 9.0) and np.all(w == 9.0)
    # a spin whose attitude was overwritten with an infinity: the output is not finite
    st, a = _init(b, J, [0.2, 0.0, 0.0])
    assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_SPIN
    a.cfg.q_i = [math.inf, 0.0, 0.0, 0.0]
    st, q, w = _eval(b, a, 1.0)
    assert st == "GS_ERR_NONFINITE" and np.all(q == 9.0) and np.all(w == 9.0)


@pytest.mark.parametrize("name", BUILDS)
def test_near_spin_bodies_keep_their_invariants(name: str) -> None:
    """300 seeded bodies spinning about one axis with transverse rates 1e-7..1e-2 of it
    (m near 0 and m' near 1, where rounding can put m' a little above 1; phases that reduce
    to just above K): along 40 samples |J w| and 1/2 w.Jw keep their initial values and the
    inertial momentum R(q) J w is constant."""
    b = BUILDS[name]
    rng = np.random.default_rng(1)
    cfg = b.ffi.new("gs_asym_cfg_t *")
    a = b.ffi.new("gs_asym_t *")
    q = b.ffi.new("gs_real_t[4]")
    w = b.ffi.new("gs_real_t[3]")
    tol = 1e-12 if b.ctype == "double" else 2e-5
    n_ok = 0
    for _ in range(300):
        J = np.sort(rng.uniform(0.5, 2.0, 3))
        if J[2] > J[0] + J[1]:
            continue
        e = 10 ** rng.uniform(-7, -2)
        wz = rng.choice([-1, 1]) * rng.uniform(0.1, 1)
        Jp = rng.permutation(J)
        cfg.J = list(Jp)
        cfg.w0 = [e * rng.choice([-1, 1]), e * rng.uniform(-1, 1), wz]
        cfg.q_i = [1.0, 0.0, 0.0, 0.0]
        assert b.lib.gs_asym_init(a, cfg) == b.lib.GS_OK
        n_ok += 1
        Jr = _rounded(b, Jp)
        h0 = Jr * np.array(list(cfg.w0))
        ts = np.linspace(0, min(float(a.t_max), 50.0), 40)
        _assert_invariants_along(b, a, ts, Jr, h0, q, w, tol, atol_scale=2.0)
    assert n_ok > 200


@pytest.mark.parametrize("name", BUILDS)
def test_phase_crossing_an_odd_multiple_of_k(name: str) -> None:
    """Near the middle-axis spin (w0 = (e, 1, e), J = (1, 2, 3)) the Fourier series of P is
    not kept, and float builds use the Hermite table of P on [0, K]. At consecutive times
    around lam t + u0 = (2j + 1) K the reduced phase falls on either side of +-K (rounding
    may put it a few ulps beyond); every sample keeps |J w|, the energy and the inertial
    momentum."""
    b = BUILDS[name]
    tol = 1e-12 if b.ctype == "double" else 2e-5
    cfg = b.ffi.new("gs_asym_cfg_t *")
    a = b.ffi.new("gs_asym_t *")
    q = b.ffi.new("gs_real_t[4]")
    w = b.ffi.new("gs_real_t[3]")
    K = b.ffi.new("gs_real_t *")
    J = np.array([1.0, 2.0, 3.0])
    for e in (1e-2, 3e-3, 1e-3, 1e-4, 1e-5):
        cfg.J, cfg.w0, cfg.q_i = list(J), [e, 1.0, e], [1.0, 0.0, 0.0, 0.0]
        assert b.lib.gs_asym_init(a, cfg) == b.lib.GS_OK and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM
        assert b.lib.gs_ell_kc(a.mc, K) == b.lib.GS_OK
        h0 = J * _rounded(b, [e, 1.0, e])
        lam, u0 = float(a.lam), float(a.u0)
        for j in range(-3, 4):
            tc = ((2 * j + 1) * float(K[0]) - u0) / lam
            if not 0.0 < tc < float(a.t_max):
                continue
            tc = b.dtype.type(tc)
            ts = tc + np.arange(-150, 150, dtype=b.dtype) * np.spacing(tc)
            _assert_invariants_along(b, a, ts, J, h0, q, w, tol, atol_scale=4.0)


# bodies whose unscaled set-up overflowed (J_x J_y J_z, (J_z - J_y) e_x beyond the largest
# real from 2^43 (float) / 2^341 (double)), and scales around the 2^20 threshold
SCALES = {"float": (21, 40, 43, 60, 100, 120), "soft": (21, 43, 100), "double": (21, 43, 341, 600, 1000)}


@pytest.mark.parametrize("name", BUILDS)
def test_inertia_scaled_by_a_power_of_two(name: str) -> None:
    """gs_asym_init runs the elliptic set-up on J scaled by a power of two (exact): a body
    2^k J has |J w| and the energy 2^k times those of J, and the same motion bit for bit
    (every derived field and every sample), for scales whose unscaled set-up overflowed
    (J ~ 1e13 gave GS_ERR_NONFINITE). Below the documented floor (|J w| js < GS_ASYM_H_MIN,
    js max J <= 2^20) it is GS_ERR_RANGE with the instance untouched."""
    b = BUILDS[name]
    ts = (0.0, 0.7, 3.1, 17.0, 60.0)
    for J0, w0 in (([1.0, 1.5, 2.0], [0.3, 0.2, 0.1]), ([2.0, 1.5, 1.0], [0.1, 0.1, -0.18]),
                   ([1.0, 2.0, 3.0], [1e-3, 1.0, 1e-3])):
        st, a0 = _init(b, J0, w0)
        assert st == "GS_OK" and int(a0.kind) == b.lib.GS_ASYM_KIND_ASYM
        ref = [_eval(b, a0, t) for t in ts]
        for k in SCALES[name]:
            st, a = _init(b, [math.ldexp(x, k) for x in J0], w0)
            assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM, (J0, k)
            assert float(a.h) == math.ldexp(float(a0.h), k)
            assert float(a.energy) == math.ldexp(float(a0.energy), k)
            for f in ("mc", "lam", "u0", "omega", "kappa", "t_max", "n_four", "pole"):
                assert getattr(a, f) == getattr(a0, f), (J0, k, f)
            for t, (st0, q0, w0_) in zip(ts, ref):
                st, q, w = _eval(b, a, t)
                assert st == st0 == "GS_OK"
                assert np.array_equal(q, q0) and np.array_equal(w, w0_), (J0, k, t)
    # the floor on the scaled momentum: J = 2^61 (1, 1.5, 2) is scaled by 2^-48 (max 2^13),
    # so rates ~1e-17 (float) give |J w| ~ 70 but |J w| js ~ 1e-13 < GS_ASYM_H_MIN
    tiny = 1e-145 if b.ctype == "double" else 1e-17
    st, a = _init(b, [math.ldexp(x, 61) for x in (1.0, 1.5, 2.0)], [3 * tiny, 2 * tiny, tiny])
    assert st == "GS_ERR_RANGE" and (int(a.kind), float(a.t_max)) == (77, 5.0)
    st, a = _init(b, [math.ldexp(x, 61) for x in (1.0, 1.5, 2.0)], [300 * tiny, 200 * tiny, 100 * tiny])
    assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM


def _tampered(b, J, w0, **fields):
    st, a = _init(b, J, w0)
    assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM
    for f, v in fields.items():
        if isinstance(v, tuple):
            getattr(a, f)[v[0]] = v[1]
        else:
            setattr(a, f, v)
    return a


@pytest.mark.parametrize("name", BUILDS)
def test_elliptic_samples_of_changed_instances(name: str) -> None:
    """The sample's own failures, reached through instances changed after their init (as
    test_instances_changed_after_init): each is refused with outputs untouched, by
    gs_asym_eval and (same checks) the staged sample."""
    b = BUILDS[name]
    J, w0 = [1.0, 1.5, 2.0], [0.3, 0.2, 0.1]
    # P by the Carlson RJ (tables dropped) with a NaN in its delta: the RJ refuses to start
    a = _tampered(b, J, w0, n_four=0, n_herm=0, rj_c=(2, math.nan))
    for t in (0.7, 3.1):
        st, q, w = _eval(b, a, t)
        assert st == "GS_ERR_NONFINITE" and np.all(q == 9.0) and np.all(w == 9.0)
    # the same with n so large that RJ's p = 1 + n sn^2 is near GS_ELL_ARG_MAX: in double
    # (1e100) the duplication does not converge in GS_ELL_DUP_MAX steps; in float (1e10) it does
    if b.ctype == "double":
        a = _tampered(b, J, w0, n_four=0, n_herm=0, rj_c=(1, 1e95))
        a.rj_c[2] = 0.0
        st, q, w = _eval(b, a, 0.7)
        assert st == "GS_ERR_NO_CONVERGENCE" and np.all(q == 9.0) and np.all(w == 9.0)
    # 2K changed to 8K: the reduced phase at u = 1.5 K lies beyond 1.0625 K, which the
    # Landen phase refuses (GS_ERR_RANGE)
    a = _tampered(b, J, w0)
    K = float(a.k2_hi) / 2.0
    a.k2_hi = 8.0 * K
    t = (1.5 * K - float(a.u0)) / float(a.lam)
    if t < 0.0:
        t += 8.0 * K / abs(float(a.lam))
    st, q, w = _eval(b, a, t)
    assert st == "GS_ERR_RANGE" and np.all(q == 9.0) and np.all(w == 9.0)
    # a rate sign changed to an infinity: the attitude stays finite, the rate does not
    a = _tampered(b, J, w0, w_sign=(0, math.inf))
    st, q, w = _eval(b, a, 0.7)
    assert st == "GS_ERR_NONFINITE" and np.all(q == 9.0) and np.all(w == 9.0)


@pytest.mark.parametrize("name", ("float", "soft"))
def test_rate_motion_too_slow_to_resolve(name: str) -> None:
    """Large near-axisymmetric inertias with rates near the floor (|J w| ~ 1e-11 at J ~ 8e5,
    rates ~ 3e-17 rad/s): lambda^2 = (J_z - J_y) e_x / (J_x J_y J_z) is not a normal float
    (it rounded to 0, so kappa = k_lambda / lambda was infinite and the set-up failed after
    writing the instance). Refused with GS_ERR_RANGE before the instance is written; 1e4
    times the rates (lambda ~ 2e-19 1/s, lambda^2 normal) are set up and keep |J w| and the
    energy."""
    b = BUILDS[name]
    J = [788699.5135495384, 788700.8372563538, 788700.6556693899]
    w0 = np.array([-7.617315916473866e-19, -3.349964377078988e-17, 2.332164124174605e-19])
    st, a = _init(b, J, w0)
    assert st == "GS_ERR_RANGE" and (int(a.kind), float(a.t_max)) == (77, 5.0)
    st, a = _init(b, J, 1e4 * w0)
    assert st == "GS_OK" and int(a.kind) == b.lib.GS_ASYM_KIND_ASYM
    Jr, wr = _rounded(b, J), _rounded(b, 1e4 * w0)
    for t in (0.0, 1e3, 1e5):
        st, q, w = _eval(b, a, t)
        assert st == "GS_OK"
        assert np.linalg.norm(Jr * w) == pytest.approx(float(a.h), rel=1e-4)
        assert 0.5 * float(np.dot(Jr, w * w)) == pytest.approx(float(a.energy), rel=1e-4)
    assert float(np.linalg.norm(Jr * wr)) == pytest.approx(float(a.h), rel=1e-6)
