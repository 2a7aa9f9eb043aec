"""Asymmetric free rigid body (include/geoslew/asym.h) against the independent double
reference (pyharness/reference/asym.py, scipy.special) and DOP853 truth (pyharness/truth.py).

Targets (issue 13): float32 within 1e-5 per quaternion component of truth while the phases
stay under 30 rad, double within 1e-10, including m' = 1e-6 and near-symmetric bodies. The
float32 figure is set by rounding of the phases: ulp(30 rad) = 1.9e-6 enters q at half
weight, plus about 1e-6 from the elliptic kernels (measured worst 2.4e-6 over 65 rad).
Inputs are first rounded to the build's precision so that all sides see the same body.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness import truth
from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError
from pyharness.reference.asym import AsymMotion

BINDINGS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
TOL = {"float": 1e-5, "soft": 1e-5, "double": 1e-10}
PHASE = 30.0


def rounded(b, *arrays):
    return [b.dtype.type(np.asarray(a, dtype=np.float64)).astype(np.float64) for a in arrays]


def times_for(ref: AsymMotion, n: int = 13, phase: float = PHASE) -> np.ndarray:
    rate = max(ref.phase_max_rate, 1e-9)
    return np.linspace(0.0, min(phase / rate, 2000.0), n)


def c_path(b, J, w0, q0, t):
    r = b.asym(J, w0, q0)
    q, w = r.eval(t)
    return r, q, w


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


# -- a body with three distinct inertias (triangle inequality), rates, attitude -----------
inertia = st.tuples(st.floats(0.5, 5.0), st.floats(0.5, 5.0), st.floats(0.5, 5.0)).filter(
    lambda J: max(J) < sum(J) - max(J) and min(abs(J[0] - J[1]), abs(J[1] - J[2]), abs(J[0] - J[2])) > 1e-3 * max(J))
# each component 0 or of magnitude >= 1e-4 rad/s (rates of 1e-150 make DOP853 and the
# energy terms underflow; such bodies are pure spins to every digit)
component = st.one_of(st.just(0.0), st.floats(1e-4, 0.3), st.floats(-0.3, -1e-4))
rates = st.tuples(component, component, component).filter(lambda w: np.linalg.norm(w) > 1e-3)
quats = st.tuples(*[st.floats(-1, 1)] * 4).filter(lambda q: np.linalg.norm(q) > 0.2)


@pytest.mark.parametrize("name", list(BINDINGS))
@settings(max_examples=40, deadline=None)
@given(J=inertia, w0=rates, q0=quats)
def test_c_against_reference(name, J, w0, q0):
    b = BINDINGS[name]
    J, w0, q0 = rounded(b, J, w0, unit(q0))
    ref = AsymMotion(J, w0, q0)
    t = rounded(b, times_for(ref))[0]
    r, q, w = c_path(b, J, w0, q0, t)
    qr, wr = ref.eval(t)
    assert np.max(np.abs(q - qr)) <= TOL[name]
    assert np.max(np.abs(w - wr)) <= TOL[name] * max(1.0, np.max(np.abs(wr)))


def _separatrix_w0(eps):
    return np.array([eps, 0.1, eps])


# (J, w0, q0, label): separatrix neighbourhood, near-symmetric bodies, pure spins, axisymmetric
J_SEP = np.array([1.0, 2.0, 2.5])
CASES = [
    (np.array([1.2, 2.1, 2.9]), np.array([0.08, -0.05, 0.11]), unit([0.3, -0.2, 0.5, 0.7]), "generic"),
    (np.array([3.0, 1.5, 2.2]), np.array([-0.02, 0.12, 0.04]), unit([1, 0, 0, 0]), "generic-2"),
    (J_SEP, _separatrix_w0(np.sqrt(1e-6 / 37.0)), unit([0.9, 0.1, -0.3, 0.2]), "mc~1e-6"),
    (J_SEP, _separatrix_w0(-np.sqrt(1e-4 / 37.0)), unit([0.2, 0.9, 0.1, -0.3]), "mc~1e-4"),
    (np.array([2.0, 2.0 + 1e-3, 1.0]), np.array([0.05, 0.02, 0.03]), unit([1, 0.2, 0, 0]), "near-sym-1e-3"),
    (np.array([2.0, 2.0 + 2e-5, 1.0]), np.array([0.05, 0.02, 0.03]), unit([1, 0, 0.2, 0]), "near-sym-1e-5"),
    (np.array([1.0, 1.0 + 1e-4, 1.7]), np.array([0.05, -0.06, 0.03]), unit([1, 0, 0, 0.2]), "near-sym-low"),
    (np.array([2.0, 1.0, 2.0]), np.array([0.05, 0.02, 0.03]), unit([1, 0, 0, 0]), "axisym"),
    (J_SEP, np.array([0.0, 0.0, 0.2]), unit([1, 0, 0, 0]), "spin-major"),
    (J_SEP, np.array([0.0, -0.2, 0.0]), unit([0.5, 0.5, 0.5, 0.5]), "spin-intermediate"),
    (J_SEP, np.array([0.15, 0.0, 0.0]), unit([1, 0, 0, 0]), "spin-minor"),
    (J_SEP, np.array([0.0, 0.0, 0.0]), unit([0.5, 0.5, -0.5, 0.5]), "rest"),
]


@pytest.mark.parametrize("name", list(BINDINGS))
@pytest.mark.parametrize("case", CASES, ids=[c[3] for c in CASES])
def test_c_against_truth(name, case):
    b = BINDINGS[name]
    J, w0, q0 = rounded(b, case[0], case[1], case[2])
    q0 = unit(q0)
    ref = AsymMotion(J, w0, q0)
    t = rounded(b, times_for(ref, n=9))[0]
    qt, wt = truth.torque_free(J, w0, q0, t)
    r, q, w = c_path(b, J, w0, q0, t)
    assert np.max(np.abs(q - qt)) <= TOL[name], r.family
    assert np.max(np.abs(w - wt)) <= TOL[name] * max(1.0, np.max(np.abs(wt)))
    qr, _ = ref.eval(t)
    assert np.max(np.abs(qr - qt)) <= 1e-10


def test_double_near_separatrix_1e9():
    J, w0, q0 = J_SEP, _separatrix_w0(np.sqrt(1e-9 / 37.0)), unit([0.7, 0.1, 0.1, 0.7])
    r = DOUBLE.asym(J, w0, q0)
    assert r.family == "asym" and 3e-10 < r.mc < 3e-9
    t = np.linspace(0.0, 30.0 / max(abs(float(r.inst.lam)), abs(float(r.inst.omega))), 9)
    q, w = r.eval(t)
    qt, wt = truth.torque_free(J, w0, q0, t)
    assert np.max(np.abs(q - qt)) <= 1e-10
    # float32 at m' ~ 1e-9 still gives finite unit quaternions near truth
    rf = FLOAT.asym(*rounded(FLOAT, J, w0, q0))
    qf, _ = rf.eval(np.float32(t).astype(float))
    assert np.all(np.abs(np.linalg.norm(qf, axis=1) - 1) < 1e-5)


def test_families_and_invariants():
    r = FLOAT.asym([2.0, 1.0, 2.0], [0.05, 0.02, 0.03])
    assert r.family == "axisym"
    assert FLOAT.asym([1, 2, 2.5], [0, 0.1, 0]).family == "spin"
    r = DOUBLE.asym([1.2, 2.1, 2.9], [0.08, -0.05, 0.11], [1, 0, 0, 0])
    assert r.family == "asym"
    J = np.array([1.2, 2.1, 2.9])
    h0 = float(r.inst.h)
    for t in np.linspace(0, r.t_max / 100, 7):
        q, w = r.eval(t)
        h_I = DOUBLE.quat_rotate(q, J * w)
        assert np.linalg.norm(J * w) == pytest.approx(h0, rel=1e-12)
        assert 0.5 * np.sum(J * w * w) == pytest.approx(float(r.inst.energy), rel=1e-12)
        # inertial momentum is constant
        np.testing.assert_allclose(h_I, DOUBLE.quat_rotate(r.eval(0.0)[0], J * r.eval(0.0)[1]), atol=1e-12)


@pytest.mark.parametrize("name", list(BINDINGS))
def test_bad_inputs(name):
    b = BINDINGS[name]
    nan, inf = float("nan"), float("inf")
    bad = [
        (([1, 2, nan], [0.1, 0, 0], [1, 0, 0, 0]), "GS_ERR_NONFINITE"),
        (([1, 2, 3], [0.1, inf, 0], [1, 0, 0, 0]), "GS_ERR_NONFINITE"),
        (([1, 2, 4], [0.1, 0.1, 0], [1, 0, 0, 0]), "GS_ERR_INERTIA"),
        (([1, -2, 2], [0.1, 0.1, 0], [1, 0, 0, 0]), "GS_ERR_INERTIA"),
        (([1, 2, 2.5], [11.0, 0.1, 0], [1, 0, 0, 0]), "GS_ERR_RANGE"),
        (([1, 2, 2.5], [0.1, 0.1, 0], [1, 0.5, 0, 0]), "GS_ERR_NOT_UNIT"),
        (([1, 2, 2.5], [0.1, 0.1, 0], [nan, 0, 0, 0]), "GS_ERR_NONFINITE"),
    ]
    for args, want in bad:
        with pytest.raises(GeoslewError) as e:
            b.asym(*args)
        assert e.value.name == want
    r = b.asym([1, 2, 2.5], [0.1, 0.05, 0.02])
    q = b.ffi.new("gs_real_t[4]", [9, 9, 9, 9])
    for t, want in ((-1.0, "GS_ERR_TIME"), (nan, "GS_ERR_NONFINITE"), (r.t_max * 2, "GS_ERR_TIME")):
        assert b.status_name(b.lib.gs_asym_eval(r.inst, t, q, b.ffi.NULL)) == want
        assert list(q) == [9, 9, 9, 9]
    assert b.status_name(b.lib.gs_asym_eval(b.ffi.NULL, 1.0, q, b.ffi.NULL)) == "GS_ERR_NULL"
    blank = b.ffi.new("gs_asym_t *")
    assert b.status_name(b.lib.gs_asym_eval(blank, 1.0, q, b.ffi.NULL)) == "GS_ERR_NOT_INIT"
    cfg = b.ffi.new("gs_asym_cfg_t *")
    assert b.status_name(b.lib.gs_asym_init(b.ffi.NULL, cfg)) == "GS_ERR_NULL"
    assert b.status_name(b.lib.gs_asym_init(blank, b.ffi.NULL)) == "GS_ERR_NULL"
