"""Numerical "truth": high-accuracy integration of rigid-body attitude motion.

Independent of every closed form in :mod:`pyharness.reference`: only Euler's equations
``J dw/dt = -w × J w`` (principal axes) and the kinematics ``dq/dt = ½ q ⊗ [0, w]``
(docs/derivations.md §1), integrated by ``scipy.integrate.solve_ivp`` (DOP853).  The quaternion is
not renormalised during or after the integration (its norm drift is part of the error).

Tolerances: rtol = 1e-12 and atol = 1e-14 by default.  Outputs at ``t_eval`` come from
DOP853's 7th-order dense output.  Against the closed forms of :mod:`pyharness.reference`
the worst difference measured was 7.6e-12 per quaternion component (200 random
axisymmetric cases, |w_i| <= 0.15 rad/s, 360 s; tests/test_reference_truth.py), well inside
the 1e-9 target.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

__all__ = ["torque_free", "prescribed_rates"]

RTOL = 1e-12
ATOL = 1e-14


def _qdot(q, w):
    """½ q ⊗ [0, w]."""
    q0, q1, q2, q3 = q
    w1, w2, w3 = w
    return 0.5 * np.array(
        [
            -q1 * w1 - q2 * w2 - q3 * w3,
            q0 * w1 + q2 * w3 - q3 * w2,
            q0 * w2 - q1 * w3 + q3 * w1,
            q0 * w3 + q1 * w2 - q2 * w1,
        ]
    )


def _times(t_eval):
    t = np.asarray(t_eval, dtype=np.float64)
    if t.ndim != 1 or t.size == 0:
        raise ValueError("t_eval must be a non-empty 1-D array")
    if np.any(t < 0) or np.any(np.diff(t) < 0):
        raise ValueError("t_eval must be non-negative and non-decreasing (the start is t = 0)")
    return t


def _solve(rhs, y0, t, rtol, atol):
    tf = float(t[-1])
    if tf == 0.0:
        return np.repeat(np.asarray(y0, dtype=np.float64)[None, :], t.size, axis=0)
    sol = solve_ivp(rhs, (0.0, tf), y0, method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"integration failed: {sol.message}")
    return sol.y.T


def torque_free(J, w0, q0, t_eval, rtol=RTOL, atol=ATOL):
    """Torque-free rigid body from ``(q0, w0)`` at ``t = 0``.

    ``J``: the three principal inertias (body axes are principal axes); ``t_eval``: 1-D,
    non-negative, non-decreasing times.  Returns ``(q (N, 4), w (N, 3))``.  Raises
    RuntimeError if the integrator fails (e.g. rates of ~1e-150 rad/s and below make
    DOP853's error norm underflow to 0/0 in scipy: pass 0 for such rates).
    """
    J = np.asarray(J, dtype=np.float64)
    if J.shape != (3,) or not np.all(J > 0):
        raise ValueError("J must be three positive principal inertias")
    t = _times(t_eval)
    y0 = np.concatenate([np.asarray(q0, dtype=np.float64), np.asarray(w0, dtype=np.float64)])
    if y0.shape != (7,):
        raise ValueError("q0 must have 4 and w0 3 components")

    def rhs(_t, y):
        q, w = y[:4], y[4:]
        h = J * w
        wdot = -np.cross(w, h) / J
        return np.concatenate([_qdot(q, w), wdot])

    y = _solve(rhs, y0, t, rtol, atol)
    return y[:, :4], y[:, 4:]


def prescribed_rates(w_of_t, q0, t_eval, rtol=RTOL, atol=ATOL):
    """Kinematics only: integrate ``dq/dt = ½ q ⊗ [0, w(t)]`` from ``q0`` at ``t = 0``.

    ``w_of_t`` is called with a **scalar** float ``t`` and must return the body rate as a
    3-sequence.  Returns ``q`` with shape ``(N, 4)``.
    """
    t = _times(t_eval)
    y0 = np.asarray(q0, dtype=np.float64)
    if y0.shape != (4,):
        raise ValueError("q0 must have 4 components")

    def rhs(tt, q):
        return _qdot(q, np.asarray(w_of_t(float(tt)), dtype=np.float64))

    return _solve(rhs, y0, t, rtol, atol)
