"""Eigen-axis rest-to-rest slew with a rate-limited bang-coast-bang rate profile
(docs/derivations.md §14), independent double-precision reference of include/geoslew/eigen.h.

Written from the derivation, not from the C: the coast rate is found by root bracketing
(``scipy.optimize.brentq``) of the arrival condition theta = w (T - t_b(w)), and the
profile is the exact double antiderivative of the piecewise-linear acceleration
(``scipy.interpolate.PPoly``), so neither the C's closed form of the quadratic nor its
Newton iteration of the cubic, nor its mirrored evaluation, is reused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PPoly
from scipy.optimize import brentq

from pyharness.reference import quat as rq


@dataclass
class EigenProfile:
    """A designed profile: axis e (body), angle theta, burn t_b, ramp t_r, coast rate w_c."""

    J: np.ndarray
    q_i: np.ndarray
    e: np.ndarray
    theta: float
    T: float
    t_r: float
    t_b: float
    a_pk: float
    w_c: float
    acc: PPoly
    rate: PPoly
    angle: PPoly

    def profile(self, t):
        """phi, phi', phi'' at t (arrays), constant after T."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.T)
        return self.angle(t), self.rate(t), self.acc(t)

    def eval(self, t: float):
        """q(t), w(t) [body], w'(t) of the slew at one time."""
        f, df, ddf = (float(x) for x in self.profile(t))
        q = rq.mul(self.q_i, np.concatenate([[np.cos(f / 2)], self.e * np.sin(f / 2)]))
        return q, df * self.e, ddf * self.e

    def body_torque(self, t):
        """The reference's body torque J e phi'' + phi'^2 (e x J e) [N m], rows per t."""
        _, df, ddf = self.profile(t)
        Je = self.J * self.e
        return np.outer(ddf, Je) + np.outer(df ** 2, np.cross(self.e, Je))

    def motor_in(self) -> float:
        """Accumulated motor torque with zero-momentum wheels, integral of |J e phi''| = 2 |J e| w_c."""
        return 2.0 * float(np.linalg.norm(self.J * self.e)) * self.w_c


def burn_time(w: float, a: float, j: float) -> float:
    """Shortest rest-to-w burn with |phi''| <= a, |phi'''| <= j: triangular acceleration
    2 sqrt(w / j) below w = a^2 / j, else trapezoidal w / a + a / j."""
    return 2.0 * np.sqrt(w / j) if w <= a * a / j else w / a + a / j


def design(J, u_max: float, du_max: float, q_i, q_f, T: float, frac: float = 1.0,
           shrink: float = 1.0) -> EigenProfile:
    """The least-coast-rate profile arriving at T (docs/derivations.md §14) with
    |phi''| <= shrink frac u_max / max|J_i e_i| and the jerk <= shrink frac du_max / max|J_i e_i|
    (the C build takes shrink = 1 - 1e-5 in float, 1 - 1e-12 in double: GS_EIGEN_SHRINK)."""
    J = np.asarray(J, dtype=float)
    q_i, q_f = rq.normalize(q_i), rq.normalize(q_f)
    Q = rq.mul(rq.conj(q_i), q_f)
    if Q[0] < 0:
        Q = -Q
    n = float(np.linalg.norm(Q[1:]))
    e = Q[1:] / n if n > 1e-12 else np.array([1.0, 0.0, 0.0])
    theta = 2.0 * np.arctan2(n, Q[0]) if n > 1e-12 else 0.0
    m = float(np.max(np.abs(J * e)))
    a, j = shrink * frac * u_max / m, shrink * frac * du_max / m
    if theta == 0.0:
        z = PPoly(np.zeros((1, 1)), [0.0, T])
        return EigenProfile(J, q_i, e, 0.0, T, 0.0, 0.0, 0.0, 0.0, z, z, z)

    def miss(w: float) -> float:   # theta reached by coast rate w, minus theta
        return w * (T - burn_time(w, a, j)) - theta

    # the arrival angle grows with w while 2 t_b <= T; its largest value is at 2 t_b = T
    w_hi = brentq(lambda w: 2.0 * burn_time(w, a, j) - T, 0.0, a * T + j * T * T)
    if miss(w_hi) < 0.0:
        raise ValueError("slew not reachable in T under the limits")
    w_c = brentq(miss, 0.0, w_hi, xtol=1e-15, rtol=1e-15)
    t_b = burn_time(w_c, a, j)
    t_r = min(a / j, t_b / 2.0)
    a_pk = w_c / (t_b - t_r)
    # acceleration knots: spin-up trapezoid, coast, spin-down mirrored (negated)
    knots = [0.0, t_r, t_b - t_r, t_b, T - t_b, T - t_b + t_r, T - t_r, T]
    vals = [0.0, a_pk, a_pk, 0.0, 0.0, -a_pk, -a_pk, 0.0]
    x, c1, c0 = [knots[0]], [], []
    for k in range(len(knots) - 1):
        h = knots[k + 1] - knots[k]
        if h <= 0.0:
            continue
        c1.append((vals[k + 1] - vals[k]) / h)
        c0.append(vals[k])
        x.append(knots[k + 1])
    acc = PPoly(np.array([c1, c0]), np.array(x))
    rate = acc.antiderivative()
    angle = rate.antiderivative()
    return EigenProfile(J, q_i, e, float(theta), float(T), float(t_r), float(t_b), float(a_pk), float(w_c),
                        acc, rate, angle)
