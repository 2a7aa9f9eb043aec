"""Axisymmetric torque-free ("natural") motion, explicit formulas (docs/derivations.md §2).

Body x is the symmetry axis, ``J = diag(J1, Js, Js)``, ``w(0) = [c, w2, w3]``.  This module
evaluates the printed closed form of Lemma 4 (eq 4.37/4.38/4.48) with the corrections of
docs/derivations.md §2 -- it deliberately does *not* use the product form
``exp(t a) ⊗ exp(σ2 t e_x)``, which is what the C flight code uses; the tests compare the two.

    M  = |J w(0)|,  σ1 = sqrt(w2² + w3²),  σ2 = c (Js - J1)/Js,  B = atan2(w2, w3)
    x  = σ2 t / 2,  φ = M t / Js,  y = J1 c / M,  r = Js σ1 / M,  z = x + B
    q0 = cos x cos(φ/2) - y sin x sin(φ/2)
    q1 = sin x cos(φ/2) + y cos x sin(φ/2)
    q2 = r sin(φ/2) sin z
    q3 = r sin(φ/2) cos z
    w  = [c, σ1 sin(σ2 t + B), σ1 cos(σ2 t + B)]

A general start attitude is the left product ``q(t) = q_i ⊗ q_mp(t)`` (docs/derivations.md §1).

Edge cases: for ``w2 = w3 = 0`` (spin about x) ``σ1 = r = 0``, ``y = sign(c)`` and B is
arbitrary (atan2(0, 0) = 0 is used); for ``w(0) = 0`` ``M = 0`` makes ``y, r`` 0/0, but
``sin(φ/2) = 0`` identically, so any finite values give the identity -- ``y = 1, r = 0`` is
used (the pure-spin limit).  ``c = 0`` needs nothing special.
"""

from __future__ import annotations

import numpy as np

from . import quat

__all__ = ["natural_params", "natural_motion", "natural_energy"]


def _w0(w0) -> np.ndarray:
    w = np.asarray(w0, dtype=np.float64)
    if w.shape[-1:] != (3,):
        raise ValueError(f"w0 must have last axis 3, got shape {w.shape}")
    return w


def _params(J1, Js, w):
    """Vectorised parameters; ``w`` has shape (..., 3)."""
    J1 = float(J1)
    Js = float(Js)
    if not (J1 > 0.0 and Js > 0.0):
        raise ValueError("inertias must be positive")
    c, w2, w3 = w[..., 0], w[..., 1], w[..., 2]
    sigma1 = np.hypot(w2, w3)
    M = np.hypot(J1 * c, Js * sigma1)
    sigma2 = c * (Js - J1) / Js
    B = np.arctan2(w2, w3)
    pos = M > 0.0
    Msafe = np.where(pos, M, 1.0)
    y = np.where(pos, J1 * c / Msafe, 1.0)
    r = np.where(pos, Js * sigma1 / Msafe, 0.0)
    return M, sigma1, sigma2, B, y, r


def natural_params(J1, Js, w0) -> dict:
    """``{M, sigma1, sigma2, B, y, r}`` of docs/derivations.md §2 for ``w0 = [c, w2, w3]``.

    Scalars (as 0-d arrays converted to float) for a single ``w0`` of shape (3,), arrays
    for a batch of shape (..., 3).  See the module docstring for the limits used at
    ``σ1 = 0`` and ``w0 = 0``.
    """
    w = _w0(w0)
    M, s1, s2, B, y, r = _params(J1, Js, w)
    out = dict(M=M, sigma1=s1, sigma2=s2, B=B, y=y, r=r)
    if w.ndim == 1:
        out = {k: float(v) for k, v in out.items()}
    return out


def _natural_q_w(J1, Js, w, t):
    """Quaternion and rates; ``w`` (..., 3) broadcasts against ``t`` (...)."""
    M, sigma1, sigma2, B, y, r = _params(J1, Js, w)
    t = np.asarray(t, dtype=np.float64)
    x = 0.5 * sigma2 * t
    half_phi = 0.5 * (M / float(Js)) * t
    cx, sx = np.cos(x), np.sin(x)
    cp, sp = np.cos(half_phi), np.sin(half_phi)
    z = x + B
    q = np.stack(
        [
            cx * cp - y * sx * sp,
            sx * cp + y * cx * sp,
            r * sp * np.sin(z),
            r * sp * np.cos(z),
        ],
        axis=-1,
    )
    ang = sigma2 * t + B
    c = w[..., 0] * np.ones_like(ang)
    wt = np.stack([c, sigma1 * np.sin(ang), sigma1 * np.cos(ang)], axis=-1)
    return q, wt


def natural_motion(J1, Js, w0, t, q_i=None):
    """Natural motion from ``q_i`` (default identity) with initial body rate ``w0``.

    ``t``: times (s), any shape, typically (N,).  Returns ``(q, w)`` with shapes
    ``t.shape + (4,)`` and ``t.shape + (3,)``: ``q(t) = q_i ⊗ q_mp(t)`` and the body rates
    (unchanged by the left product).
    """
    w = _w0(w0)
    if w.ndim != 1:
        raise ValueError("natural_motion takes a single w0 of shape (3,)")
    t = np.asarray(t, dtype=np.float64)
    q, wt = _natural_q_w(J1, Js, w, t)
    if q_i is not None:
        q = quat.mul(np.asarray(q_i, dtype=np.float64), q)
    return q, wt


def natural_energy(J1, Js, w0):
    """Kinetic energy ``½ (J1 w1² + Js w2² + Js w3²)`` (J); broadcasts over (..., 3)."""
    w = _w0(w0)
    e = 0.5 * (float(J1) * w[..., 0] ** 2 + float(Js) * (w[..., 1] ** 2 + w[..., 2] ** 2))
    return float(e) if w.ndim == 1 else e
