"""Spin-repointing family, pure spin, theoretical torque and the cost F2 (docs/derivations.md §3-§5).

All are the explicit (printed, corrected) formulas, evaluated in double precision.

Spin repointing (Lemma 6, eq 5.32/5.33, c = 1): ``w1 = v``, ``w2 = ζ sin(αt + β)``,
``w3 = ζ cos(αt + β)``, ``α = v + ψ``, ``M = sqrt(ψ² + ζ²)``:

    q0 = cos(αt/2) cos(Mt/2) + (ψ/M) sin(αt/2) sin(Mt/2)
    q1 = sin(αt/2) cos(Mt/2) - (ψ/M) cos(αt/2) sin(Mt/2)
    q2 = (ζ/M) sin(αt/2 + β) sin(Mt/2)
    q3 = (ζ/M) cos(αt/2 + β) sin(Mt/2)

``sin(Mt/2)/M`` is evaluated as ``(t/2) sinc`` so ``M = 0`` (ψ = ζ = 0) needs no branch.
"""

from __future__ import annotations

import numpy as np

from . import quat

__all__ = [
    "spin_repoint",
    "pure_spin",
    "spin_torque",
    "F2",
    "F2_quadrature",
    "natural_to_spin",
]


def _sin_over(M, t):
    """``sin(M t / 2) / M`` with the limit ``t/2`` at ``M = 0``."""
    return 0.5 * t * np.sinc(M * t / (2.0 * np.pi))


def _spin_q_w(v, zeta, psi, beta, t):
    """Broadcasting core of :func:`spin_repoint` (all arguments may be arrays)."""
    v, zeta, psi, beta, t = (np.asarray(a, dtype=np.float64) for a in (v, zeta, psi, beta, t))
    alpha = v + psi
    M = np.hypot(psi, zeta)
    S = _sin_over(M, t)  # sin(Mt/2)/M
    C = np.cos(0.5 * M * t)
    ha = 0.5 * alpha * t
    ca, sa = np.cos(ha), np.sin(ha)
    q = np.stack(
        [
            ca * C + psi * sa * S,
            sa * C - psi * ca * S,
            zeta * np.sin(ha + beta) * S,
            zeta * np.cos(ha + beta) * S,
        ],
        axis=-1,
    )
    th = alpha * t + beta
    w = np.stack([v * np.ones_like(th), zeta * np.sin(th), zeta * np.cos(th)], axis=-1)
    return q, w


def spin_repoint(v, zeta, psi, beta, t, q_i=None):
    """Spin-repointing motion (docs/derivations.md §3) from ``q_i`` (default identity).

    ``v, zeta, psi, beta`` scalars; ``t`` any shape (typically (N,)).  Returns ``(q, w)``
    with shapes ``t.shape + (4,)`` and ``t.shape + (3,)``, ``q(t) = q_i ⊗ q_5.33(t)``.
    """
    q, w = _spin_q_w(float(v), float(zeta), float(psi), float(beta), t)
    if q_i is not None:
        q = quat.mul(np.asarray(q_i, dtype=np.float64), q)
    return q, w


def pure_spin(w, t, q0=None):
    """Constant-rate rotation (Lemma 7, eq 5.37): ``q(t) = q0 ⊗ q_5.37(t)``.

    ``q_5.37 = [cos(Λt), w sin(Λt)/(2Λ)]`` with ``Λ = |w|/2`` (limit ``w t/2`` at ``w = 0``).
    ``w`` shape (3,), ``t`` any shape; returns shape ``t.shape + (4,)``.
    """
    w = np.asarray(w, dtype=np.float64)
    if w.shape != (3,):
        raise ValueError("w must have shape (3,)")
    t = np.asarray(t, dtype=np.float64)
    lam = 0.5 * np.linalg.norm(w)
    # sin(Λt)/(2Λ) = (t/2) sinc(Λt/π)
    s = 0.5 * t * np.sinc(lam * t / np.pi)
    q = np.concatenate([np.cos(lam * t)[..., None], s[..., None] * w], axis=-1)
    if q0 is not None:
        q = quat.mul(np.asarray(q0, dtype=np.float64), q)
    return q


def _J(J):
    J = np.asarray(J, dtype=np.float64)
    if J.shape != (3,) or not np.all(J > 0):
        raise ValueError("J must be three positive principal inertias (J1, J2, J3)")
    return J


def spin_torque(J, v, zeta, psi, beta, t):
    """Theoretical torque ``N = J dw/dt + w × J w`` along the spin-repointing motion (eq 5.43).

    With ``θ = αt + β``: ``N1 = (J3 - J2) ζ² sinθ cosθ``, ``N2 = ζ cosθ (J2 α + (J1 - J3) v)``,
    ``N3 = -ζ sinθ (J3 α + (J1 - J2) v)``.  Returns shape ``t.shape + (3,)``.
    """
    J1, J2, J3 = _J(J)
    alpha = float(v) + float(psi)
    zeta = float(zeta)
    v = float(v)
    th = alpha * np.asarray(t, dtype=np.float64) + float(beta)
    s, c = np.sin(th), np.cos(th)
    return np.stack(
        [
            (J3 - J2) * zeta**2 * s * c,
            zeta * c * (J2 * alpha + (J1 - J3) * v),
            -zeta * s * (J3 * alpha + (J1 - J2) * v),
        ],
        axis=-1,
    )


def F2(J, v, zeta, psi, beta, T):
    """Closed-form ``F2 = ∫0..T |N|² dt`` (eq 5.44 as corrected in docs/derivations.md §5).

    The printed form is

        ζ²/(32α) [ ζ² (4Tα + sin4β - sin4(Tα+β)) J1² δ1²
                 + 8 (2Tα - sin2β + sin2(Tα+β)) J2² (α - v δ2)²
                 + 8 (2Tα + sin2β - sin2(Tα+β)) J3² (α + v δ3)² ].

    It is evaluated through the exact identities
    ``sin4(Tα+β) - sin4β = 2 cos(4β + 2Tα) sin(2Tα)`` and
    ``sin2(Tα+β) - sin2β = 2 cos(2β + Tα) sin(Tα)``, with ``sin(kTα)/α = kT sinc``, which
    removes the 1/α and gives the α → 0 limit ``T |N(θ = β)|²`` continuously (and avoids
    the cancellation of the printed form at small α).  All arguments but ``J`` broadcast.
    The error is at rounding level relative to ``T max_θ |N(θ)|²``; relative accuracy is
    lost only when ``|N|`` stays near zero over the whole interval (e.g. ``αT ≈ 0`` with
    ``sin 2β ≈ 0``), where the bracketed terms cancel.
    """
    J1, J2, J3 = _J(J)
    v, zeta, psi, beta, T = (np.asarray(a, dtype=np.float64) for a in (v, zeta, psi, beta, T))
    alpha = v + psi
    d1 = (J2 - J3) / J1
    d2 = (J3 - J1) / J2
    d3 = (J1 - J2) / J3
    Ta = T * alpha
    s4 = 2.0 * T * np.cos(4.0 * beta + 2.0 * Ta) * np.sinc(2.0 * Ta / np.pi)  # (sin4(Tα+β)-sin4β)/(2α)
    s2 = 2.0 * T * np.cos(2.0 * beta + Ta) * np.sinc(Ta / np.pi)  # (sin2(Tα+β)-sin2β)/α
    out = (zeta**2 / 32.0) * (
        zeta**2 * (4.0 * T - 2.0 * s4) * J1**2 * d1**2
        + 8.0 * (2.0 * T + s2) * J2**2 * (alpha - v * d2) ** 2
        + 8.0 * (2.0 * T - s2) * J3**2 * (alpha + v * d3) ** 2
    )
    return float(out) if out.ndim == 0 else out


def F2_printed(J, v, zeta, psi, beta, T):
    """Eq 5.44 exactly as printed (corrected bracket), for checking; fails at α = 0."""
    J1, J2, J3 = _J(J)
    v = float(v)
    alpha = v + float(psi)
    d1 = (J2 - J3) / J1
    d2 = (J3 - J1) / J2
    d3 = (J1 - J2) / J3
    Ta = T * alpha
    return (zeta**2 / (32.0 * alpha)) * (
        zeta**2 * (4 * Ta + np.sin(4 * beta) - np.sin(4 * (Ta + beta))) * J1**2 * d1**2
        + 8 * (2 * Ta - np.sin(2 * beta) + np.sin(2 * (Ta + beta))) * J2**2 * (alpha - v * d2) ** 2
        + 8 * (2 * Ta + np.sin(2 * beta) - np.sin(2 * (Ta + beta))) * J3**2 * (alpha + v * d3) ** 2
    )


def F2_quadrature(J, v, zeta, psi, beta, T, nodes_per_panel=16):
    """``∫0..T |N|² dt`` by composite Gauss-Legendre quadrature of :func:`spin_torque`.

    ``|N|²`` is a trigonometric polynomial in ``θ = αt + β`` of degree 4, so panels are
    sized to at most 0.5 rad of ``4|α| t`` (and at least 8 panels): with 16 nodes per panel
    the quadrature error is at rounding level.  Independent of the closed form.
    """
    T = float(T)
    if T == 0.0:
        return 0.0
    alpha = float(v) + float(psi)
    panels = max(8, int(np.ceil(4.0 * abs(alpha) * abs(T) / 0.5)))
    x, wts = np.polynomial.legendre.leggauss(nodes_per_panel)
    edges = np.linspace(0.0, T, panels + 1)
    a, b = edges[:-1, None], edges[1:, None]
    t = 0.5 * (b - a) * x[None, :] + 0.5 * (a + b)
    N = spin_torque(J, v, zeta, psi, beta, t.ravel())
    f = np.sum(N * N, axis=-1).reshape(t.shape)
    return float(np.sum(0.5 * (b - a) * f * wts[None, :]))


def natural_to_spin(J1, Js, w0):
    """Spin-family parameters ``(v, ζ, ψ, β)`` of the natural motion with rate ``w0``.

    docs/derivations.md §3: ``v = c``, ``ζ = σ1``, ``ψ = -J1 c / Js``, ``β = B = atan2(w2, w3)``
    (then ``α = σ2``), so ``spin_repoint(v, ζ, ψ, β, t) == natural_motion(J1, Js, w0, t)``.
    """
    w = np.asarray(w0, dtype=np.float64)
    if w.shape != (3,):
        raise ValueError("w0 must have shape (3,)")
    c, w2, w3 = (float(x) for x in w)
    return c, float(np.hypot(w2, w3)), -float(J1) * c / float(Js), float(np.arctan2(w2, w3))
