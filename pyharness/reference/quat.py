"""Quaternion algebra for the double-precision reference (docs/derivations.md §1).

Conventions: scalar-first Hamilton quaternions ``q = [q0, q1, q2, q3]`` (``i*j = k``);
``q`` maps body components to inertial (reference) components, ``v_I = R(q) v_B``, and the
kinematics are ``dq/dt = 1/2 q ⊗ [0, w]``.

Every function accepts arrays with leading (batch) axes, the last axis holding the
quaternion (4) or vector (3) components, and broadcasts them numpy-style.  Results are
float64 arrays.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "mul",
    "conj",
    "normalize",
    "exp",
    "log",
    "rotate",
    "to_dcm",
    "error",
    "angle_between",
    "from_cone_clock",
]


def _q(q) -> np.ndarray:
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,):
        raise ValueError(f"expected quaternion(s) with last axis 4, got shape {a.shape}")
    return a


def _v(v) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    if a.shape[-1:] != (3,):
        raise ValueError(f"expected vector(s) with last axis 3, got shape {a.shape}")
    return a


def mul(p, q) -> np.ndarray:
    """Hamilton product ``p ⊗ q``."""
    p = _q(p)
    q = _q(q)
    p0, p1, p2, p3 = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
            p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
            p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0,
        ],
        axis=-1,
    )


def conj(q) -> np.ndarray:
    """Conjugate ``[q0, -q1, -q2, -q3]`` (the inverse of a unit quaternion)."""
    q = _q(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def normalize(q) -> np.ndarray:
    """``q / |q|``; raises ValueError if any norm is zero or not finite."""
    q = _q(q)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if not np.all(np.isfinite(n)) or np.any(n == 0.0):
        raise ValueError("cannot normalise a quaternion with zero or non-finite norm")
    return q / n


def _half_sinc(x: np.ndarray) -> np.ndarray:
    """``sin(x/2) / x`` with its limit 1/2 at x = 0 (no cancellation near 0)."""
    return 0.5 * np.sinc(x / (2.0 * np.pi))


def exp(v) -> np.ndarray:
    """Rotation vector -> unit quaternion ``[cos(|v|/2), sin(|v|/2) v/|v|]``; exp(0) = 1."""
    v = _v(v)
    n = np.linalg.norm(v, axis=-1)
    s = _half_sinc(n)[..., None]
    return np.concatenate([np.cos(0.5 * n)[..., None], s * v], axis=-1)


def log(q, branch=0) -> np.ndarray:
    """Unit quaternion -> rotation vector, on branch ``branch`` (any integer, may be < 0).

    The principal rotation is ``θ e`` with ``θ = 2 atan2(|q_vec|, q0) ∈ [0, 2π]`` and
    ``e = q_vec / |q_vec|``; branch ``n`` returns ``(θ + 2πn) e``.  Because
    ``exp((θ + 2πn) e) = [cos(θ/2 + πn), sin(θ/2 + πn) e] = (-1)^n q``, this gives exactly

        exp(log(q, n)) = (-1)^n q        (for unit q),

    so even branches represent ``q`` and odd branches ``-q`` (the same attitude).  Also
    ``log(-q, n) = log(q, -n - 1)`` whenever ``q_vec != 0``, so the set ``{log(q, n) : n ∈ Z}`` already contains every
    rotation vector of both signs of ``q``.

    The scale of ``q`` is ignored (only its direction matters).  When ``q_vec = 0`` exactly
    (``q = ±|q|``) the axis is undefined; ``e = [1, 0, 0]`` is used then, which keeps the
    identity above true (``log([1,0,0,0], 0) = 0``, ``log([-1,0,0,0], 0) = [2π, 0, 0]``).
    ``branch`` broadcasts against the leading axes of ``q``.
    """
    q = _q(q)
    qv = q[..., 1:]
    nv = np.linalg.norm(qv, axis=-1)
    theta = 2.0 * np.arctan2(nv, q[..., 0])
    safe = nv > 0.0
    e = np.where(safe[..., None], qv / np.where(safe, nv, 1.0)[..., None], np.array([1.0, 0.0, 0.0]))
    ang = theta + 2.0 * np.pi * np.asarray(branch, dtype=np.float64)
    return ang[..., None] * e


def rotate(q, v) -> np.ndarray:
    """``R(q) v``: body components -> inertial components (``q ⊗ [0, v] ⊗ q*``)."""
    q = _q(q)
    v = _v(v)
    q0 = q[..., :1]
    qv = q[..., 1:]
    n2 = np.sum(q * q, axis=-1, keepdims=True)
    t = 2.0 * np.cross(qv, v)
    # R v for the unit quaternion q/|q|:  v + (q0 t + qv × t) / |q|^2
    return v + (q0 * t + np.cross(qv, t)) / n2


def to_dcm(q) -> np.ndarray:
    """Direction cosine matrix ``R(q)`` (shape (..., 3, 3)), ``v_I = R v_B``; q is unit."""
    q = _q(q)
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    r = np.empty(q.shape[:-1] + (3, 3))
    r[..., 0, 0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    r[..., 0, 1] = 2.0 * (q1 * q2 - q0 * q3)
    r[..., 0, 2] = 2.0 * (q1 * q3 + q0 * q2)
    r[..., 1, 0] = 2.0 * (q1 * q2 + q0 * q3)
    r[..., 1, 1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    r[..., 1, 2] = 2.0 * (q2 * q3 - q0 * q1)
    r[..., 2, 0] = 2.0 * (q1 * q3 - q0 * q2)
    r[..., 2, 1] = 2.0 * (q2 * q3 + q0 * q1)
    r[..., 2, 2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return r


def error(q_d, q) -> np.ndarray:
    """Body-frame tracking error ``q_e = q_d* ⊗ q`` (eq 4.81)."""
    return mul(conj(q_d), q)


def angle_between(p, q) -> np.ndarray:
    """Rotation angle (rad, in [0, π]) between the attitudes ``p`` and ``q``.

    Equals ``2 acos(min(1, |p·q|))`` for unit quaternions, computed robustly as
    ``2 atan2(|vec(p* ⊗ q)|, |scalar(p* ⊗ q)|)``; insensitive to the sign of either argument.
    """
    e = mul(conj(p), q)
    return 2.0 * np.arctan2(np.linalg.norm(e[..., 1:], axis=-1), np.abs(e[..., 0]))


def from_cone_clock(cone, clock) -> np.ndarray:
    """Rotation by ``cone`` about the axis ``[0, -sin(clock), cos(clock)]``.

    It takes body x to ``d = [cos cone, sin cone cos clock, sin cone sin clock]``
    (``rotate(from_cone_clock(c, k), [1, 0, 0]) == d``).
    """
    cone = np.asarray(cone, dtype=np.float64)
    clock = np.asarray(clock, dtype=np.float64)
    cone, clock = np.broadcast_arrays(cone, clock)
    h = 0.5 * cone
    s = np.sin(h)
    return np.stack([np.cos(h), np.zeros_like(h), -s * np.sin(clock), s * np.cos(clock)], axis=-1)
