"""Algebraic invariants of the reference: quaternion algebra, product forms, families."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness.reference import natural, quat, spin

finite = dict(allow_nan=False, allow_infinity=False)
unit_q = st.lists(st.floats(-1, 1, **finite), min_size=4, max_size=4).filter(
    lambda v: np.linalg.norm(v) > 0.1
).map(lambda v: quat.normalize(np.array(v)))
vec = st.lists(st.floats(-30, 30, **finite), min_size=3, max_size=3).map(np.array)
rate = st.floats(-0.15, 0.15, **finite)
rates = st.tuples(rate, rate, rate).map(np.array)
inertia = st.tuples(st.floats(0.005, 0.5, **finite), st.floats(0.05, 1.95, **finite)).map(
    lambda p: (p[0] * p[1], p[0])
)
T = np.linspace(0.0, 400.0, 201)
EX = np.array([1.0, 0.0, 0.0])


def su2(q):
    q0, q1, q2, q3 = q
    return np.array([[q0 + 1j * q1, q2 + 1j * q3], [-q2 + 1j * q3, q0 - 1j * q1]])


# ---------------------------------------------------------------- quaternion algebra


def test_hamilton_units():
    i, j, k, one = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3], np.eye(4)[0]
    assert np.array_equal(quat.mul(i, j), k)
    assert np.array_equal(quat.mul(j, k), i)
    assert np.array_equal(quat.mul(k, i), j)
    assert np.array_equal(quat.mul(i, i), -one)


@settings(max_examples=50, deadline=None)
@given(unit_q, unit_q, unit_q)
def test_mul_su2_homomorphism_and_associativity(p, q, r):
    assert np.allclose(su2(p) @ su2(q), su2(quat.mul(p, q)), atol=1e-15)
    assert np.allclose(quat.mul(quat.mul(p, q), r), quat.mul(p, quat.mul(q, r)), atol=1e-15)
    assert np.allclose(quat.mul(p, quat.conj(p)), [1, 0, 0, 0], atol=1e-15)
    assert np.allclose(quat.error(p, p), [1, 0, 0, 0], atol=1e-15)
    assert np.allclose(quat.error(p, q), quat.mul(quat.conj(p), q), atol=0)


@settings(max_examples=50, deadline=None)
@given(unit_q, unit_q, vec)
def test_rotate_and_dcm(p, q, v):
    R = quat.to_dcm(q)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)
    assert np.allclose(quat.rotate(q, v), R @ v, atol=1e-13)
    # R(q) v = vec(q ⊗ [0, v] ⊗ q*)
    qv = quat.mul(quat.mul(q, np.concatenate([[0.0], v])), quat.conj(q))
    assert np.allclose(qv[1:], R @ v, atol=1e-13) and abs(qv[0]) < 1e-13
    # composition: R(p ⊗ q) = R(p) R(q);  R(-q) = R(q)
    assert np.allclose(quat.to_dcm(quat.mul(p, q)), quat.to_dcm(p) @ R, atol=1e-14)
    assert np.allclose(quat.to_dcm(-q), R, atol=0)


def test_rotate_convention_body_to_inertial():
    # a +90 deg turn about z takes body x to inertial y
    q = quat.exp([0, 0, np.pi / 2])
    assert np.allclose(quat.rotate(q, [1, 0, 0]), [0, 1, 0], atol=1e-15)


def test_rotate_batches():
    qs = quat.exp(np.array([[0, 0, np.pi / 2], [np.pi, 0, 0]]))
    out = quat.rotate(qs, np.array([1.0, 0, 0]))
    assert out.shape == (2, 3) and np.allclose(out, [[0, 1, 0], [1, 0, 0]], atol=1e-15)


@pytest.mark.parametrize("bad", [[0, 0, 0, 0], [np.nan, 1, 0, 0], [np.inf, 0, 0, 0]])
def test_normalize_rejects_zero_and_nonfinite(bad):
    with pytest.raises(ValueError):
        quat.normalize(bad)
    with pytest.raises(ValueError):
        quat.normalize(np.array([[1.0, 0, 0, 0], bad]))


def test_normalize_unit():
    q = quat.normalize([3.0, 0, 4.0, 0])
    assert np.allclose(q, [0.6, 0, 0.8, 0], atol=0)


@settings(max_examples=50, deadline=None)
@given(unit_q, unit_q)
def test_angle_between_sign_insensitive_and_consistent(p, q):
    a = quat.angle_between(p, q)
    assert 0.0 <= a <= np.pi
    assert quat.angle_between(p, -q) == pytest.approx(a, abs=1e-15)
    assert quat.angle_between(-p, q) == pytest.approx(a, abs=1e-15)
    assert quat.angle_between(q, p) == pytest.approx(a, abs=1e-15)
    assert a == pytest.approx(2 * np.arccos(min(1.0, abs(float(p @ q)))), abs=1e-7)
    # it is the rotation angle of the relative rotation
    e = quat.error(p, q)
    assert a == pytest.approx(min(np.linalg.norm(quat.log(e)), np.linalg.norm(quat.log(-e))), abs=1e-12)
    assert quat.angle_between(p, p) == 0.0 or quat.angle_between(p, p) < 1e-15


def test_angle_between_small_angles_are_accurate():
    p = quat.normalize(np.array([0.3, -0.4, 0.5, 0.6]))
    for d in (1e-6, 1e-9, 1e-12):
        q = quat.mul(p, quat.exp([0.0, d, 0.0]))
        assert quat.angle_between(p, q) == pytest.approx(d, rel=1e-6)


@settings(max_examples=60, deadline=None)
@given(unit_q, st.integers(-4, 4))
def test_exp_log_round_trip_with_branches(q, n):
    u = quat.log(q, n)
    assert np.allclose(quat.exp(u), (-1) ** n * q, atol=1e-14)
    theta = 2 * np.arctan2(np.linalg.norm(q[1:]), q[0])
    assert np.linalg.norm(u) == pytest.approx(abs(theta + 2 * np.pi * n), abs=1e-13)
    # log(-q, n) = log(q, -n-1): both signs are covered by the integer branches
    # (wherever the axis is defined, i.e. q_vec != 0)
    if np.linalg.norm(q[1:]) > 1e-12:
        assert np.allclose(quat.log(-q, n), quat.log(q, -n - 1), atol=1e-13)
    # principal branch angle in [0, 2π]
    assert 0.0 <= np.linalg.norm(quat.log(q)) <= 2 * np.pi * (1 + 1e-15)


@settings(max_examples=60, deadline=None)
@given(vec)
def test_log_recovers_rotation_vector_on_its_branch(v):
    rho = np.linalg.norm(v)
    if rho < 1e-9 or abs(np.sin(rho / 2)) < 1e-6:
        return  # axis ill defined at multiples of 2π
    n = int(np.floor(rho / (2 * np.pi)))
    branch = n if n % 2 == 0 else -n - 1
    assert np.allclose(quat.log(quat.exp(v), branch), v, atol=1e-11 * max(1, rho))


def test_exp_log_special_values():
    assert np.array_equal(quat.exp([0.0, 0, 0]), [1, 0, 0, 0])
    assert np.array_equal(quat.log([1.0, 0, 0, 0]), [0, 0, 0])
    assert np.allclose(quat.log([-1.0, 0, 0, 0]), [2 * np.pi, 0, 0])
    assert np.allclose(quat.exp(quat.log([-1.0, 0, 0, 0], 1)), [1, 0, 0, 0])
    assert np.allclose(quat.exp([1e-20, 0, 0]), [1, 5e-21, 0, 0], rtol=1e-15, atol=0)
    # batches and per-element branches
    qs = quat.exp(np.array([[0.1, 0, 0], [0, 0.2, 0]]))
    us = quat.log(qs, np.array([0, 1]))
    assert np.allclose(us[0], [0.1, 0, 0]) and np.allclose(us[1], [0, 0.2 + 2 * np.pi, 0])


@settings(max_examples=50, deadline=None)
@given(st.floats(0, np.pi, **finite), st.floats(-2 * np.pi, 2 * np.pi, **finite))
def test_from_cone_clock(cone, clock):
    q = quat.from_cone_clock(cone, clock)
    d = np.array([np.cos(cone), np.sin(cone) * np.cos(clock), np.sin(cone) * np.sin(clock)])
    assert np.allclose(quat.rotate(q, EX), d, atol=1e-15)
    assert np.allclose(q, quat.exp(cone * np.array([0, -np.sin(clock), np.cos(clock)])), atol=1e-15)


# ---------------------------------------------------------------- motions


@settings(max_examples=40, deadline=None)
@given(inertia, rates, unit_q)
def test_natural_motion_equals_product_form(J, w0, q_i):
    J1, Js = J
    q, _ = natural.natural_motion(J1, Js, w0, T, q_i)
    a = np.array([J1, Js, Js]) * w0 / Js
    sigma2 = w0[0] * (Js - J1) / Js
    prod = quat.mul(q_i, quat.mul(quat.exp(T[:, None] * a), quat.exp(sigma2 * T[:, None] * EX)))
    assert np.max(np.abs(q - prod)) <= 1e-12


@settings(max_examples=40, deadline=None)
@given(inertia, rates, unit_q)
def test_natural_motion_equals_its_spin_family_member(J, w0, q_i):
    J1, Js = J
    q, w = natural.natural_motion(J1, Js, w0, T, q_i)
    v, zeta, psi, beta = spin.natural_to_spin(J1, Js, w0)
    qs, ws = spin.spin_repoint(v, zeta, psi, beta, T, q_i)
    assert np.max(np.abs(q - qs)) <= 1e-12
    assert np.max(np.abs(w - ws)) <= 1e-13  # angle (v + ψ)t vs σ2 t rounds differently
    # and the member needs no torque
    assert np.max(np.abs(spin.spin_torque((J1, Js, Js), v, zeta, psi, beta, T))) <= 1e-17 * max(1.0, Js)


@settings(max_examples=40, deadline=None)
@given(inertia, rates, unit_q)
def test_natural_motion_norm_momentum_energy(J, w0, q_i):
    J1, Js = J
    Jv = np.array([J1, Js, Js])
    q, w = natural.natural_motion(J1, Js, w0, T, q_i)
    assert np.max(np.abs(np.linalg.norm(q, axis=-1) - 1)) <= 1e-14
    H = quat.rotate(q, Jv * w)  # inertial angular momentum is constant
    assert np.max(np.abs(H - H[0])) <= 1e-14
    E = 0.5 * np.sum(Jv * w * w, -1)
    assert np.allclose(E, natural.natural_energy(J1, Js, w0), rtol=1e-13, atol=1e-20)
    assert np.allclose(q[0], q_i, atol=1e-16) and np.allclose(w[0], w0, rtol=0, atol=1e-16)


def test_natural_params_values_and_edges():
    J1, Js = 0.0109, 0.05
    p = natural.natural_params(J1, Js, [0.02, 0.03, -0.04])
    assert p["M"] == pytest.approx(np.hypot(J1 * 0.02, Js * 0.05))
    assert p["sigma1"] == pytest.approx(0.05)
    assert p["sigma2"] == pytest.approx(0.02 * (Js - J1) / Js)
    assert p["B"] == pytest.approx(np.arctan2(0.03, -0.04))
    assert p["y"] == pytest.approx(J1 * 0.02 / p["M"]) and p["r"] == pytest.approx(Js * 0.05 / p["M"])
    assert p["y"] ** 2 + p["r"] ** 2 == pytest.approx(1.0)
    p = natural.natural_params(J1, Js, [-0.02, 0.0, 0.0])  # pure spin about x
    assert p["r"] == 0.0 and p["y"] == -1.0 and p["sigma1"] == 0.0
    p = natural.natural_params(J1, Js, [0.0, 0.0, 0.0])
    assert p["M"] == 0.0 and p["r"] == 0.0 and np.isfinite(p["y"])
    q, w = natural.natural_motion(J1, Js, [0.0, 0.0, 0.0], T)
    assert np.array_equal(q, np.tile([1.0, 0, 0, 0], (T.size, 1))) and not w.any()
    p = natural.natural_params(J1, Js, [0.0, 0.03, 0.0])  # w3 = 0: B = π/2
    assert p["B"] == pytest.approx(np.pi / 2)


def test_pure_spin_about_x_is_an_x_rotation():
    q, _ = natural.natural_motion(0.0109, 0.05, [0.07, 0.0, 0.0], T)
    assert np.allclose(q, quat.exp(0.07 * T[:, None] * EX), atol=1e-15)


@settings(max_examples=40, deadline=None)
@given(rate, st.floats(0, 0.05, **finite), rate, st.floats(-np.pi, np.pi, **finite), unit_q)
def test_spin_repoint_product_form_and_norm(v, zeta, psi, beta, q_i):
    q, w = spin.spin_repoint(v, zeta, psi, beta, T, q_i)
    u = np.array([-psi, zeta * np.sin(beta), zeta * np.cos(beta)])
    prod = quat.mul(q_i, quat.mul(quat.exp(T[:, None] * u), quat.exp((v + psi) * T[:, None] * EX)))
    assert np.max(np.abs(q - prod)) <= 1e-12
    assert np.max(np.abs(np.linalg.norm(q, axis=-1) - 1)) <= 1e-14
    assert np.allclose(np.linalg.norm(w, axis=-1), np.hypot(v, zeta), rtol=1e-15)


@settings(max_examples=30, deadline=None)
@given(rates, unit_q)
def test_pure_spin_closed_form(w, q0):
    q = spin.pure_spin(w, T, q0)
    assert np.allclose(q, quat.mul(q0, quat.exp(T[:, None] * w)), atol=1e-13)
    assert np.max(np.abs(np.linalg.norm(q, axis=-1) - 1)) <= 1e-14


def test_natural_to_spin_values():
    v, z, p, b = spin.natural_to_spin(0.0109, 0.05, [0.02, 0.0, -0.03])
    assert (v, z) == (0.02, 0.03) and p == pytest.approx(-0.0109 * 0.02 / 0.05) and b == pytest.approx(np.pi)
    assert v + p == pytest.approx(natural.natural_params(0.0109, 0.05, [0.02, 0.0, -0.03])["sigma2"])
