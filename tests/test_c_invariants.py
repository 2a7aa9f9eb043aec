"""Invariants of the C flight library (both builds), independent of the reference values.

- unit norm of every quaternion the library produces;
- q / -q equivalence (exact where the arithmetic is sign-symmetric);
- exp/log round trips on every branch, exp(log(q, n)) = (-1)^n q;
- the natural motion equals its spin-family member (gs_spin_from_natural), which needs no
  torque for J = diag(J1, Js, Js);
- the batch recurrence (gs_*_sample_grid, gs_coning_stepper_*) against direct evaluation
  over 10,000 samples.

Recurrence drift, stated: the stepper advances cos/sin of both half-phases by angle
addition with one Newton renormalisation per step and re-evaluates them directly every
GS_CONING_ANCHOR = 1000 samples. Each step adds a few roundings to the phase, so the drift
grows over a 1000-sample segment to ~1000 x 2.5 u and is reset at the next anchor: it is
bounded, independent of the number of samples. Measured over 10,000 samples (random
natural and spin motions, total phase 1..300 rad, and NM-A-like rates at 10 Hz): float32
~1e-5 .. 2e-5 per quaternion component (asserted <= 6e-5), double ~5e-15 .. 5e-14
(asserted <= 1e-12). At the anchors the grid equals direct evaluation (the same expression;
measured difference 0, asserted <= 2e-6 / 1e-13), which shows the drift is reset and cannot
accumulate. Note the float drift is about the size of the 1e-5 direct-evaluation bound:
GS_CONING_ANCHOR trades it against one sin/cos pair per anchor. tools/measure_errors.py
prints the figures.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _c_strategies import BINDINGS, axisym_inertia, body_rate, fraction, spin_params, unit_quat
from pyharness import compare as cmp

BOTH = pytest.mark.parametrize("build", ["float", "soft", "double"])
SETTINGS = settings(max_examples=150, deadline=None)
NORM_TOL = {"float": 1e-6, "soft": 1e-6, "double": 1e-14}
TOL = {"float": 1e-5, "soft": 1e-5, "double": 1e-12}
DRIFT_TOL = {"float": 6e-5, "soft": 6e-5, "double": 1e-12}
ANCHOR_TOL = {"float": 1e-7, "soft": 1e-7, "double": 1e-15}  # at a rotation's own anchor
N_GRID = 10_000

DRIFT: dict[tuple[str, str], float] = {}


@pytest.fixture(scope="module", autouse=True)
def _print_drift():
    yield
    print("\nrecurrence vs direct over 10,000 samples (this run):")
    for (what, build), err in sorted(DRIFT.items()):
        print(f"  {what:34s} {build:6s} {err:.3e}")


def _rec(build, what, err):
    DRIFT[(what, build)] = max(DRIFT.get((what, build), 0.0), float(err))
    return err


def norm_err(q: np.ndarray) -> float:
    return float(np.max(np.abs(np.linalg.norm(np.atleast_2d(q), axis=-1) - 1.0)))


# -- unit norm ---------------------------------------------------------------------------
@BOTH
@SETTINGS
@given(J=axisym_inertia(), w0=body_rate(), q_i=unit_quat(), p=spin_params(), frac=fraction,
       v=st.lists(st.floats(-20.0, 20.0), min_size=3, max_size=3), q2=unit_quat())
def test_unit_norm_everywhere(build, J, w0, q_i, p, frac, v, q2):
    b, tol = BINDINGS[build], NORM_TOL[build]
    nm = b.natural(J[0], J[1], w0, q_i)
    t = np.linspace(0.0, frac * nm.t_max if nm.t_max < 1e30 else 1e4 * frac, 25)
    assert norm_err(nm.eval(t)[0]) <= tol
    sp = b.spin(*p, q_i=q_i)
    t = np.linspace(0.0, frac * sp.t_max if sp.t_max < 1e30 else 1e4 * frac, 25)
    assert norm_err(sp.eval(t)[0]) <= tol
    assert norm_err(b.quat_exp(v)) <= tol
    assert norm_err(b.quat_mul(q_i, q2)) <= 4 * tol
    assert norm_err(b.quat_error(q_i, q2)) <= 4 * tol
    assert norm_err(b.quat_normalize(np.array(q2) * 37.0)) <= tol
    assert norm_err(b.purespin_eval(w0, q_i, 50.0 * frac)) <= tol
    assert norm_err(b.quat_from_cone_clock(frac * np.pi, 6.0 * frac - 3.0)) <= tol


@BOTH
def test_unit_norm_along_the_whole_grid(build):
    b = BINDINGS[build]
    nm = b.natural(0.0109, 0.05, [0.3, -0.2, 0.1], [0.5, 0.5, -0.5, 0.5])
    q, _ = nm.sample_grid(0.0, nm.t_max / N_GRID, N_GRID)
    assert norm_err(q) <= NORM_TOL[build]


# -- q / -q --------------------------------------------------------------------------------
@BOTH
@SETTINGS
@given(p=unit_quat(), q=unit_quat(), v=st.lists(st.floats(-5.0, 5.0), min_size=3, max_size=3),
       n=st.integers(-63, 63))
def test_sign_equivalence(build, p, q, v, n):
    b = BINDINGS[build]
    p, q = cmp.seen(b, p), cmp.seen(b, q)
    assert np.array_equal(b.quat_rotate(-q, v), b.quat_rotate(q, v))
    assert np.array_equal(b.quat_to_dcm(-q), b.quat_to_dcm(q))
    e = b.quat_error(p, q)
    if e[0] != 0.0:  # at q_e0 = 0 both signs are the short way
        assert np.array_equal(b.quat_error(p, -q), e)
        assert np.array_equal(b.quat_error(-p, q), e)
    assert b.quat_angle(p, -q) == b.quat_angle(p, q) == b.quat_angle(-p, q)
    assert np.array_equal(b.quat_mul(-p, q), -b.quat_mul(p, q))
    # log(-q, n) = log(q, -n-1): the same rotation vectors cover both signs (for q_v != 0;
    # at q_v = 0 the axis is body x by convention for either sign)
    if not np.any(q[1:] != 0.0):
        return
    u1, u2 = b.quat_log(-q, n), b.quat_log(q, -n - 1)
    assert np.max(np.abs(u1 - u2)) <= TOL[build] * max(1.0, float(np.linalg.norm(u2)))


@BOTH
@SETTINGS
@given(J=axisym_inertia(), w0=body_rate(), q_i=unit_quat(), frac=fraction)
def test_motion_from_minus_q_i_is_minus_q(build, J, w0, q_i, frac):
    b = BINDINGS[build]
    q_i = cmp.seen(b, q_i)
    a, m = b.natural(J[0], J[1], w0, q_i), b.natural(J[0], J[1], w0, -q_i)
    t = np.linspace(0.0, min(a.t_max, 1e4) * frac, 10)
    qa, wa = a.eval(t)
    qm, wm = m.eval(t)
    assert np.array_equal(qm, -qa) and np.array_equal(wm, wa)


# -- exp / log --------------------------------------------------------------------------------
@BOTH
@SETTINGS
@given(q=unit_quat(), n=st.one_of(st.integers(-2, 2), st.integers(-64, 64)))
def test_exp_of_log_is_plus_minus_q(build, q, n):
    b = BINDINGS[build]
    q = cmp.seen(b, q)
    u = b.quat_log(q, n)
    back = b.quat_exp(u)
    expect = q / np.linalg.norm(q) * (-1.0) ** n
    # exp evaluates cos/sin of |u|/2 (up to 65 pi): its rounding scales with |u|
    assert np.max(np.abs(back - expect)) <= TOL[build] * 0.1 * (1.0 + float(np.linalg.norm(u)))


@BOTH
@SETTINGS
@given(axis=unit_quat(), angle=st.floats(0.0, 6.0), n=st.integers(-64, 64))
def test_log_of_exp_recovers_the_rotation_vector(build, axis, angle, n):
    b = BINDINGS[build]
    e = np.asarray(axis[1:]) if np.linalg.norm(axis[1:]) > 1e-3 else np.array([0.0, 0.0, 1.0])
    e = e / np.linalg.norm(e)
    v = cmp.seen(b, angle * e)
    q = b.quat_exp(v)
    u0 = b.quat_log(q, 0)
    assert np.max(np.abs(u0 - v)) <= TOL[build] * 0.2
    if angle > 1e-3:  # branch n adds 2 pi n along the same axis
        vn = v + 2.0 * np.pi * n * v / np.linalg.norm(v)
        assert np.max(np.abs(b.quat_log(q, n) - vn)) <= TOL[build] * (1.0 + 2 * np.pi * abs(n)) * 0.2


@BOTH
def test_log_identity_and_minus_identity(build):
    b = BINDINGS[build]
    assert np.array_equal(b.quat_log([1, 0, 0, 0], 0), [0, 0, 0])
    np.testing.assert_allclose(b.quat_log([-1, 0, 0, 0], 0), [2 * np.pi, 0, 0], rtol=1e-7)
    np.testing.assert_allclose(b.quat_log([1, 0, 0, 0], -1), [-2 * np.pi, 0, 0], rtol=1e-7)


@BOTH
@pytest.mark.parametrize("tiny", [1e-30, -1e-30, 3e-21])
def test_log_keeps_the_axis_of_a_tiny_vector_part(build, tiny):
    """Regression: squares of a vector part below ~1e-22 underflow in float32; the axis
    must still be the vector part's, not +x (which put log(-1 - tiny e_x) 4 pi away)."""
    b = BINDINGS[build]
    for axis in range(3):
        q = np.array([-1.0, 0.0, 0.0, 0.0])
        q[1 + axis] = tiny
        u = b.quat_log(q, 0)
        expect = np.zeros(3)
        expect[axis] = 2.0 * np.pi * np.sign(tiny)
        np.testing.assert_allclose(u, expect, rtol=1e-6, atol=1e-6)
        assert np.max(np.abs(b.quat_exp(u) - q)) <= 1e-6


# -- natural motion == its spin-family member ------------------------------------------------
@BOTH
@SETTINGS
@given(J=axisym_inertia(), w0=body_rate(), q_i=unit_quat(), frac=fraction)
def test_natural_equals_its_spin_member(build, J, w0, q_i, frac):
    b = BINDINGS[build]
    J1, Js = float(cmp.seen(b, J[0])), float(cmp.seen(b, J[1]))
    w0, q_i = cmp.seen(b, w0), cmp.seen(b, q_i)
    nm = b.natural(J1, Js, w0, q_i)
    cfg = b.spin_from_natural(J1, Js, w0, q_i)
    sp = b.spin(cfg["v"], cfg["zeta"], cfg["psi"], cfg["beta"], cfg["q_i"])
    n = float(np.linalg.norm(w0))
    t = np.linspace(0.0, frac * (30.0 / n if n > 0 else 1e4), 20)
    qn, wn = nm.eval(t)
    qs, ws = sp.eval(t)
    assert np.max(np.abs(qn - qs)) <= TOL[build]
    assert np.max(np.abs(wn - ws)) <= TOL[build] * max(1e-300, float(np.max(np.abs(w0))))
    # ... and it is torque-free for J = diag(J1, Js, Js)
    Jv = [J1, Js, Js]
    S = cmp.torque_scale(Jv, cfg["v"], cfg["zeta"], cfg["psi"])
    rel = 1e-14 if build == "double" else 1e-6  # N cancels to rounding: J2 alpha = -(J1 - J3) v
    for tk in t[::5]:
        assert np.max(np.abs(sp.torque(Jv, float(tk)))) <= rel * S
    T = float(t[-1])
    assert sp.f2(Jv, T) <= 3.0 * rel**2 * T * S**2  # F2 = int |N|^2 <= 3 T (rel S)^2


# -- batch recurrence vs direct evaluation -----------------------------------------------------
def _grid_check(b, build, ref, dt, label):
    q, w = ref.sample_grid(0.0, dt, N_GRID)
    k = np.arange(N_GRID).astype(b.dtype)
    tk = (k * b.dtype.type(dt)).astype(np.float64)  # t0 + k dt exactly as the C forms it
    qd, wd = ref.eval(tk)
    drift = np.max(np.abs(q - qd), axis=1)
    # bounded: each rotation is re-anchored every GS_CONING_ANCHOR samples
    # (test_stepper_reanchors_each_rotation)
    assert _rec(build, f"{label} q, max over grid", drift.max()) <= DRIFT_TOL[build]
    return q, w, qd, wd


@BOTH
@settings(max_examples=12, deadline=None)
@given(J=axisym_inertia(), w0=body_rate().filter(lambda w: np.linalg.norm(w) > 1e-3), q_i=unit_quat(),
       phase=st.floats(1.0, 300.0))
def test_natural_grid_recurrence_vs_direct(build, J, w0, q_i, phase):
    b = BINDINGS[build]
    ref = b.natural(J[0], J[1], w0, q_i)
    dt = phase / cmp.natural_phase_rate(J[0], J[1], w0) / N_GRID
    _, w, _, wd = _grid_check(b, build, ref, dt, "natural")
    assert np.max(np.abs(w - wd)) <= DRIFT_TOL[build] * 2 * float(np.max(np.abs(w0)))


@BOTH
@settings(max_examples=12, deadline=None)
@given(p=spin_params().filter(lambda p: cmp.spin_phase_rate(p[0], p[1], p[2]) > 1e-3), q_i=unit_quat(),
       phase=st.floats(1.0, 300.0))
def test_spin_grid_recurrence_vs_direct(build, p, q_i, phase):
    b = BINDINGS[build]
    ref = b.spin(*p, q_i=q_i)
    dt = phase / cmp.spin_phase_rate(p[0], p[1], p[2]) / N_GRID
    _grid_check(b, build, ref, dt, "spin")


@BOTH
def test_thesis_like_grid_drift(build):
    """NM-A-like rates, 10 Hz over 1000 s (10,000 samples)."""
    b = BINDINGS[build]
    ref = b.natural(0.0109, 0.05, [0.01, -0.004, 0.006], [1, 0, 0, 0])
    _grid_check(b, build, ref, 0.1, "NM-A-like 10 Hz")


@BOTH
@pytest.mark.parametrize("which", ["a", "b"])
def test_stepper_reanchors_each_rotation(build, which):
    """exp(t a) is re-anchored on a direct evaluation at k % GS_CONING_ANCHOR == 0 and
    exp(b t e_x) half a period later (so that no sample pays for both): with the other
    rotation switched off, the drift from direct evaluation is reset at the rotation's own
    anchors and not just before them."""
    b = BINDINGS[build]
    ffi, lib = b.ffi, b.lib
    mot = ffi.new("gs_coning_t *")
    mot.a = [0.12, -0.2, 0.15] if which == "a" else [0.0, 0.0, 0.0]
    mot.b = 0.0 if which == "a" else 0.25
    mot.q_i = [0.5, 0.5, -0.5, 0.5]
    assert lib.gs_coning_setup(mot) == 0
    n, dt = 4000, 0.1
    q = np.zeros(4 * n, b.dtype)
    assert lib.gs_coning_sample_grid(mot, 0.0, dt, n, b.ptr(q), ffi.NULL) == 0
    qd, qk = np.zeros((n, 4)), np.zeros(4, b.dtype)
    for k in range(n):
        assert lib.gs_coning_eval(mot, float(b.dtype.type(k) * b.dtype.type(dt)), b.ptr(qk), ffi.NULL) == 0
        qd[k] = qk
    drift = np.max(np.abs(q.reshape(n, 4) - qd), axis=1)
    N = int(lib.GS_CONING_ANCHOR)
    at = np.arange(N if which == "a" else N // 2, n, N)
    assert _rec(build, f"coning {which} only, at its anchors", drift[at].max()) <= ANCHOR_TOL[build]
    assert drift[at].max() < 0.1 * drift[at - 1].max()


@BOTH
def test_stepper_api_matches_sample_grid(build):
    """gs_coning_stepper_init/next give exactly the samples of gs_coning_sample_grid."""
    b = BINDINGS[build]
    ffi, lib = b.ffi, b.lib
    ref = b.spin(0.2, 0.05, -0.03, 1.0, [0.5, 0.5, -0.5, 0.5])
    mot = ffi.addressof(ref.inst, "motion")
    n, t0, dt = 2500, 3.0, 0.05
    qg = np.zeros((n, 4), dtype=b.dtype)
    wg = np.zeros((n, 3), dtype=b.dtype)
    assert lib.gs_coning_sample_grid(mot, t0, dt, n, b.ptr(qg), b.ptr(wg)) == lib.GS_OK
    st_ = ffi.new("gs_coning_stepper_t *")
    assert lib.gs_coning_stepper_init(mot, t0, dt, st_) == lib.GS_OK
    qs = np.zeros((n, 4), dtype=b.dtype)
    ws = np.zeros((n, 3), dtype=b.dtype)
    for k in range(n):
        assert lib.gs_coning_stepper_next(st_, b.ptr(qs[k]), b.ptr(ws[k])) == lib.GS_OK
    assert st_.k == n
    assert np.array_equal(qs, qg) and np.array_equal(ws, wg)
    # the natural/spin wrappers are the same recurrence
    q2, w2 = ref.sample_grid(t0, dt, n)
    assert np.array_equal(q2, qg.astype(np.float64)) and np.array_equal(w2, wg.astype(np.float64))
