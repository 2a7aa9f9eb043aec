"""Reference closed forms vs numerical truth (solve_ivp DOP853, rtol 1e-12).

Target: at most 1e-9 per quaternion component over at least 300 s.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from pyharness import truth
from pyharness.reference import natural, quat, spin

TOL = 1e-9
T_END = 360.0
T = np.linspace(0.0, T_END, 241)

finite = dict(allow_nan=False, allow_infinity=False)


def phys(lo, hi):
    """Floats in [lo, hi], magnitudes below 1e-12 flushed to 0.

    Rates like 1e-160 rad/s are physically zero, and they make DOP853's error norm
    underflow to 0/0 inside scipy (the truth then raises rather than returning)."""
    return st.floats(lo, hi, **finite).map(lambda x: 0.0 if abs(x) < 1e-12 else x)


rate = phys(-0.15, 0.15)
unit_q = st.lists(st.floats(-1, 1, **finite), min_size=4, max_size=4).filter(
    lambda v: np.linalg.norm(v) > 0.1
).map(lambda v: quat.normalize(np.array(v)))
# Js in [0.005, 0.5] kg m^2, J1/Js in [0.05, 1.95] (prolate and oblate, J1 <= 2 Js physical)
inertia = st.tuples(st.floats(0.005, 0.5, **finite), st.floats(0.05, 1.95, **finite)).map(
    lambda p: (p[0] * p[1], p[0])
)


def _check_natural(J1, Js, w0, q_i, t=T):
    q_ref, w_ref = natural.natural_motion(J1, Js, w0, t, q_i)
    q0 = np.array([1.0, 0, 0, 0]) if q_i is None else q_i
    q_tru, w_tru = truth.torque_free([J1, Js, Js], w0, q0, t)
    eq = np.max(np.abs(q_ref - q_tru))
    ew = np.max(np.abs(w_ref - w_tru))
    assert eq <= TOL, (J1, Js, w0, eq)
    assert ew <= 1e-11, (J1, Js, w0, ew)
    return eq


@settings(max_examples=40, deadline=None)
@given(inertia, st.tuples(rate, rate, rate), unit_q)
def test_natural_motion_matches_truth_random(J, w0, q_i):
    _check_natural(J[0], J[1], np.array(w0), q_i)


NM_A = (0.0109, 0.05)
EDGE_CASES = [
    ("w3 = 0", NM_A, [0.02, -0.03, 0.0]),
    ("w3 = 0, c < 0", NM_A, [-0.04, 0.01, 0.0]),
    ("w2 = w3 = 0", NM_A, [0.07, 0.0, 0.0]),
    ("w2 = w3 = 0, c < 0", NM_A, [-0.07, 0.0, 0.0]),
    ("c = 0", NM_A, [0.0, 0.03, -0.02]),
    ("c = 0, w2 = 0", NM_A, [0.0, 0.0, -0.05]),
    ("w = 0", NM_A, [0.0, 0.0, 0.0]),
    ("all negative", NM_A, [-0.03, -0.02, -0.04]),
    ("oblate J1 > Js", (0.09, 0.05), [0.05, -0.04, 0.03]),
    ("sphere J1 = Js", (0.05, 0.05), [0.05, -0.04, 0.03]),
    ("fast", NM_A, [0.15, -0.12, 0.1]),
]


@pytest.mark.parametrize("name,J,w0", EDGE_CASES, ids=[c[0] for c in EDGE_CASES])
def test_natural_motion_matches_truth_edge_cases(name, J, w0):
    q_i = quat.normalize(np.array([-0.124, 0.705, 0.698, 0.039]))  # NM-B start
    for qi in (None, q_i):
        q0 = np.array([1.0, 0, 0, 0]) if qi is None else qi
        q_ref, w_ref = natural.natural_motion(J[0], J[1], w0, T, qi)
        q_tru, w_tru = truth.torque_free([J[0], J[1], J[1]], w0, q0, T)
        assert np.max(np.abs(q_ref - q_tru)) <= TOL
        assert np.max(np.abs(w_ref - w_tru)) <= 1e-11


def test_natural_motion_long_horizon_thesis_vehicle():
    # 600 s, NM-A vehicle, rates of the size a 100 s plan uses
    t = np.linspace(0.0, 600.0, 601)
    _check_natural(0.0109, 0.05, np.array([0.031, -0.027, 0.012]), None, t)


spin_rate = phys(-0.05, 0.05)


def _check_spin(v, zeta, psi, beta, q_i):
    q_ref, w_ref = spin.spin_repoint(v, zeta, psi, beta, T, q_i)
    q_tru = truth.prescribed_rates(lambda t: spin.spin_repoint(v, zeta, psi, beta, t)[1], q_i, T)
    err = np.max(np.abs(q_ref - q_tru))
    assert err <= TOL, (v, zeta, psi, beta, err)
    # rates as printed in docs/derivations.md §3
    th = (v + psi) * T + beta
    assert np.allclose(w_ref, np.stack([np.full_like(T, v), zeta * np.sin(th), zeta * np.cos(th)], -1),
                       rtol=0, atol=1e-15)


@settings(max_examples=25, deadline=None)
@given(spin_rate, phys(0.0, 0.05), spin_rate, phys(-np.pi, np.pi), unit_q)
def test_spin_repoint_matches_prescribed_rate_truth(v, zeta, psi, beta, q_i):
    _check_spin(v, zeta, psi, beta, q_i)


@pytest.mark.parametrize(
    "v,zeta,psi,beta",
    [
        (5.236e-3, 0.0, 0.0, 0.3),  # M = 0: pure spin about x
        (5.236e-3, 0.02, -5.236e-3, 1.0),  # alpha = 0
        (0.0, 0.03, 0.0, -2.0),  # v = 0, psi = 0
        (0.0209, 0.01, 0.004, 2.5),  # sail spin rate
        (-0.01, 0.0, 0.02, 0.0),  # zeta = 0, psi != 0
    ],
)
def test_spin_repoint_edge_cases(v, zeta, psi, beta):
    _check_spin(v, zeta, psi, beta, np.array([1.0, 0, 0, 0]))


@settings(max_examples=20, deadline=None)
@given(st.tuples(rate, rate, rate), unit_q)
def test_pure_spin_matches_truth(w, q0):
    w = np.array(w)
    q_ref = spin.pure_spin(w, T, q0)
    # constant rates: kinematics under a constant w, and a spherical body (rates constant)
    q_kin = truth.prescribed_rates(lambda t: w, q0, T)
    q_sph, w_sph = truth.torque_free([0.1, 0.1, 0.1], w, q0, T)
    assert np.max(np.abs(q_ref - q_kin)) <= TOL
    assert np.max(np.abs(q_ref - q_sph)) <= TOL
    assert np.allclose(w_sph, w, rtol=0, atol=1e-14)


def test_pure_spin_zero_rate_is_constant():
    q0 = quat.normalize(np.array([0.3, -0.2, 0.5, 0.1]))
    assert np.array_equal(spin.pure_spin(np.zeros(3), T, q0), np.broadcast_to(q0, (T.size, 4)))


J_SETS = [(0.0109, 0.05, 0.05), (0.0109, 0.0504, 0.0506), (4340.0, 2171.0, 2171.0), (1.0, 2.0, 2.7)]


@settings(max_examples=40, deadline=None)
@given(
    st.sampled_from(J_SETS),
    spin_rate,
    phys(0.0, 0.05),
    spin_rate,
    phys(-np.pi, np.pi),
    st.floats(1.0, 5000.0, **finite),
)
def test_F2_closed_form_matches_quadrature(J, v, zeta, psi, beta, Tf):
    a = spin.F2(J, v, zeta, psi, beta, Tf)
    b = spin.F2_quadrature(J, v, zeta, psi, beta, Tf)
    # scale: T max_θ |N(θ)|², the size of the terms the closed form adds (its error is
    # absolute in this scale; it loses relative accuracy only where |N| stays ~0 all along)
    J1, J2, J3 = J
    alpha = v + psi
    scale = Tf * (((J3 - J2) * zeta**2 / 2) ** 2 + zeta**2 * (J2 * alpha + (J1 - J3) * v) ** 2
                  + zeta**2 * (J3 * alpha + (J1 - J2) * v) ** 2)
    assert abs(a - b) <= 1e-12 * scale + 1e-300, (a, b)
    alpha = v + psi
    if abs(alpha) > 1e-3:  # where the printed form is well conditioned, it agrees too
        c = spin.F2_printed(J, v, zeta, psi, beta, Tf)
        assert abs(a - c) <= 1e-9 * scale


@pytest.mark.parametrize("J", J_SETS)
def test_F2_alpha_zero_limit(J):
    v, zeta, beta, Tf = 5.236e-3, 0.02, 0.7, 300.0
    N0 = spin.spin_torque(J, v, zeta, -v, beta, 0.0)
    limit = Tf * float(N0 @ N0)
    assert spin.F2(J, v, zeta, -v, beta, Tf) == pytest.approx(limit, rel=1e-14)
    assert spin.F2_quadrature(J, v, zeta, -v, beta, Tf) == pytest.approx(limit, rel=1e-12)
    # continuity through alpha = 0 (the printed form would be 0/0 there)
    for d in (1e-12, 1e-9, 1e-6):
        assert spin.F2(J, v, zeta, -v + d, beta, Tf) == pytest.approx(
            spin.F2_quadrature(J, v, zeta, -v + d, beta, Tf), rel=1e-10
        )


def test_F2_zero_for_the_natural_member_and_axisymmetric_zero_zeta():
    # the natural motion needs no torque (docs/derivations.md §3 last bullet)
    J1, Js = 0.0109, 0.05
    v, z, p, b = spin.natural_to_spin(J1, Js, [0.03, -0.02, 0.01])
    assert spin.F2((J1, Js, Js), v, z, p, b, 200.0) == pytest.approx(0.0, abs=1e-25)
    assert spin.F2((0.0109, 0.0504, 0.0506), 0.01, 0.0, 0.004, 0.2, 100.0) == 0.0


@settings(max_examples=20, deadline=None)
@given(st.sampled_from(J_SETS), spin_rate, phys(0.0, 0.05), spin_rate,
       phys(-np.pi, np.pi))
def test_spin_torque_matches_euler_finite_differences(J, v, zeta, psi, beta):
    J = np.array(J)
    t = np.linspace(0.0, 400.0, 97)
    h = 1e-3

    def w(x):
        return spin.spin_repoint(v, zeta, psi, beta, x)[1]

    wdot = (w(t - 2 * h) - 8 * w(t - h) + 8 * w(t + h) - w(t + 2 * h)) / (12 * h)  # O(h^4)
    N_fd = J * wdot + np.cross(w(t), J * w(t))
    N = spin.spin_torque(J, v, zeta, psi, beta, t)
    scale = np.max(J) * 0.05 * 0.1 + 1e-30
    assert np.max(np.abs(N - N_fd)) <= 1e-9 * scale


@pytest.mark.parametrize("J", J_SETS[:2] + [(1.0, 2.0, 2.7)])
def test_spin_torque_drives_euler_equations_to_the_family_rates(J):
    # Integrate J dw/dt = N(t) - w x J w with the theoretical torque: the rates must follow
    # w1 = v, w2 = zeta sin(theta), w3 = zeta cos(theta), and the attitude the closed form.
    J = np.array(J)
    v, zeta, psi, beta = 5.236e-3, 0.021, -0.013, 0.4
    t = np.linspace(0.0, 400.0, 81)
    q_ref, w_ref = spin.spin_repoint(v, zeta, psi, beta, t)

    def rhs(tt, y):
        q, w = y[:4], y[4:]
        N = spin.spin_torque(J, v, zeta, psi, beta, tt)
        wd = (N - np.cross(w, J * w)) / J
        qd = 0.5 * quat.mul(q, np.concatenate([[0.0], w]))
        return np.concatenate([qd, wd])

    y0 = np.concatenate([[1.0, 0, 0, 0], w_ref[0]])
    sol = solve_ivp(rhs, (0, t[-1]), y0, method="DOP853", t_eval=t, rtol=1e-12, atol=1e-14)
    assert np.max(np.abs(sol.y[4:].T - w_ref)) <= 1e-11
    assert np.max(np.abs(sol.y[:4].T - q_ref)) <= TOL


def test_truth_rejects_bad_time_grids():
    with pytest.raises(ValueError):
        truth.torque_free([1, 1, 1], [0, 0, 0], [1, 0, 0, 0], [1.0, 0.5])
    with pytest.raises(ValueError):
        truth.prescribed_rates(lambda t: [0, 0, 0], [1, 0, 0, 0], [-1.0, 0.0])


def test_truth_starts_at_t0_and_handles_time_zero_only():
    q, w = truth.torque_free([1, 2, 3], [0.1, 0, 0], [1, 0, 0, 0], [0.0])
    assert np.array_equal(q, [[1, 0, 0, 0]]) and np.array_equal(w, [[0.1, 0, 0]])
    # a grid not starting at 0 still integrates from t = 0
    t = np.array([50.0, 100.0])
    q1, _ = truth.torque_free([0.0109, 0.05, 0.05], [0.03, 0.01, 0.0], [1, 0, 0, 0], t)
    q2, _ = natural.natural_motion(0.0109, 0.05, [0.03, 0.01, 0.0], t)
    assert np.max(np.abs(q1 - q2)) <= TOL


def test_truth_asymmetric_body_conserves_momentum_and_energy():
    # a check of the integrator itself, for an asymmetric body (no closed form used)
    J = np.array([0.0109, 0.0504, 0.0506])
    w0 = np.array([0.02, -0.05, 0.04])
    q, w = truth.torque_free(J, w0, [1.0, 0, 0, 0], T)
    H = quat.rotate(q, J * w)
    assert np.max(np.abs(H - H[0])) <= 1e-12 * np.linalg.norm(J * w0) * 1e3
    E = 0.5 * np.sum(J * w * w, -1)
    assert np.max(np.abs(E - E[0])) <= 1e-12 * E[0]
    assert np.max(np.abs(np.linalg.norm(q, axis=-1) - 1)) <= 1e-10
