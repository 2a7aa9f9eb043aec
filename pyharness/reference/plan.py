"""Reference planners, to check the onboard (C) planner -- not to fly (docs/derivations.md §6).

Both families end in the same shape (docs/derivations.md §6)::

    q_i* ⊗ q(T) = exp(u) ⊗ exp(φ(u_x) e_x)

- natural motion: ``u = T J w(0) / Js`` (``J = diag(J1, Js, Js)``), ``φ(s) = κ s``,
  ``κ = (Js - J1)/J1``;
- spin repointing: ``u = T [-ψ, ζ sin β, ζ cos β]``, ``φ(s) = T v - s``.

With the relative target ``Q = q_i* ⊗ q_f`` and ``s = u_x`` fixed, ``exp(u) = ±Q ⊗
exp(-φ(s) e_x)``, so ``u = log_m(P(s))`` with ``P(s) = Q ⊗ exp(-φ(s) e_x)`` for an integer
branch ``m`` (:func:`quat.log`: ``log_m`` = principal angle + 2πm; ``exp(log_m P) = (-1)^m P``,
so even ``m`` reach ``+q_f`` and odd ``m`` reach ``-q_f``, and negative ``m`` are the
branches of ``-P``: the integers ``m`` cover both signs of ``q_f`` and every branch).  What is
left is the scalar equation

    g_m(s) = [log_m(P(s))]_x - s = 0,

whose roots ``(m, s)`` are *all* the exact solutions.

Brute force (``*_roots_bruteforce``): every admissible branch ``m`` and a dense uniform
scan of ``s`` over its admissible interval; sign changes are bracketed and refined with
``scipy.optimize.brentq``.  Scan density: ``P(s)`` moves along a great circle of S³ at
``|dφ/ds| / 2`` rad per unit ``s``; on that circle ``|vec P| ≥ ρ = sqrt(Q2² + Q3²)``
(the scalar part is ``Q0 cos(φ/2) + Q1 sin(φ/2)``), and ``g_m`` is smooth with features no
narrower than ~ρ in ``φ`` (the axis of ``P`` turns fastest where ``P`` passes closest to
±1).  The scan step is therefore ``Δφ ≤ min(2π/density, ρ/16)`` with ``density = 2048``
samples per turn of ``φ`` by default (and at least ``density + 1`` samples), which resolves
both the sign changes and the extrema of ``g_m``.  In addition every local minimum of
``|g_m|`` between samples of equal sign is probed by a bounded scalar minimisation, so a
pair of close roots inside one scan interval (a near-tangency) is still found.  ``g_m`` is
continuous wherever ``vec P ≠ 0``, i.e. everywhere unless ``ρ = 0`` (``Q`` a pure rotation
about body x); sign changes at a jump are discarded by the residual check ``|g| ≤ 1e-9``.
Each root is verified forwards (closed-form motion at ``T`` against ``q_f``, angle error
``< 1e-9`` rad) and the list is deduplicated.  Completeness is checked in
tests/test_reference_plan.py against a 4x denser scan.

Degenerate targets: if ``Q`` is a pure x-rotation (``ρ <= 1e-14``: the body x-axis ends
where it started, e.g. SR-D, ``[1,0,0,0] -> [0,1,0,0]``) the isolated roots are pure
x-spins and, at the points where ``P(s) = ±1``, the solutions form *continuous* families
(``u = 2πn e`` with any axis ``e`` of the right x-component).  These are enumerated
analytically and each family is returned once, flagged ``family=True``.

Global optimisers (``*_global``) reproduce the thesis's method, a stochastic global search
(``scipy.optimize.differential_evolution``) over the free parameters; they are what the
onboard planner's speed and quality are compared with.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
from scipy.optimize import brentq, differential_evolution, least_squares, minimize, minimize_scalar

from . import quat
from .natural import _natural_q_w, natural_energy, natural_motion
from .spin import F2 as _F2
from .spin import _spin_q_w, spin_repoint

__all__ = [
    "natural_roots_bruteforce",
    "spin_roots_bruteforce",
    "natural_global",
    "spin_global",
    "spin_axis_bruteforce",
]

TWO_PI = 2.0 * np.pi
EX = np.array([1.0, 0.0, 0.0])
DEFAULT_DENSITY = 2048
VERIFY_TOL = 1e-9  # rad, forward check of every returned root
MAX_SAMPLES = 2_000_000


def _unit(q):
    return quat.normalize(np.asarray(q, dtype=np.float64))


def _xrot(phi):
    """exp(phi e_x) for an array of angles."""
    h = 0.5 * np.asarray(phi, dtype=np.float64)
    z = np.zeros_like(h)
    return np.stack([np.cos(h), np.sin(h), z, z], axis=-1)


def _branch_range(u_max):
    """Integers m with |θ + 2πm| <= u_max for some θ in [0, 2π]."""
    return range(int(np.ceil(-u_max / TWO_PI - 1.0 - 1e-12)), int(np.floor(u_max / TWO_PI + 1e-12)) + 1)


class _Equation:
    """``g_m(s) = [log_m(Q ⊗ exp(-φ(s) e_x))]_x - s`` with ``φ(s) = phi0 + slope s``."""

    def __init__(self, Q, phi0, slope):
        self.Q = np.asarray(Q, dtype=np.float64)
        self._Qt = tuple(float(x) for x in self.Q)
        self.phi0 = float(phi0)
        self.slope = float(slope)

    def theta_e(self, s):
        P = quat.mul(self.Q, _xrot(-(self.phi0 + self.slope * np.asarray(s, dtype=np.float64))))
        nv = np.linalg.norm(P[..., 1:], axis=-1)
        theta = 2.0 * np.arctan2(nv, P[..., 0])
        safe = np.where(nv > 0.0, nv, 1.0)
        e = np.where((nv > 0.0)[..., None], P[..., 1:] / safe[..., None], EX)
        return theta, e

    def u(self, s, m):
        theta, e = self.theta_e(s)
        return (theta + TWO_PI * m)[..., None] * e

    def g(self, s, m):
        """Scalar ``g_m(s)`` (pure ``math``, for the root refinement); same formula as ``u``."""
        h = 0.5 * (self.phi0 + self.slope * s)
        c, x = math.cos(h), -math.sin(h)  # exp(-φ e_x) = [c, x, 0, 0]
        q0, q1, q2, q3 = self._Qt
        p0 = q0 * c - q1 * x
        p1 = q0 * x + q1 * c
        p2 = q2 * c + q3 * x
        p3 = q3 * c - q2 * x
        nv = math.sqrt(p1 * p1 + p2 * p2 + p3 * p3)
        ex = p1 / nv if nv > 0.0 else 1.0
        return (2.0 * math.atan2(nv, p0) + TWO_PI * m) * ex - s


def _scan_roots(eq, s_lo, s_hi, branches, density, rho):
    """All roots (m, s) of g_m on [s_lo, s_hi] for m in branches; see the module docstring."""
    if s_hi < s_lo:
        return [], 0
    dphi = TWO_PI / density
    if rho > 0.0:
        dphi = min(dphi, rho / 16.0)
    n = int(np.ceil(abs(eq.slope) * (s_hi - s_lo) / dphi)) + 1
    n = max(n, density + 1)
    if n > MAX_SAMPLES:
        warnings.warn(
            f"target within {rho:.1e} of a pure x-rotation: scan capped at {MAX_SAMPLES} samples, "
            "completeness not guaranteed",
            RuntimeWarning,
            stacklevel=3,
        )
        n = MAX_SAMPLES
    s = np.linspace(s_lo, s_hi, n)
    theta, e = eq.theta_e(s)
    ex = e[:, 0]
    roots = []
    for m in branches:
        g = (theta + TWO_PI * m) * ex - s
        f = lambda x, m=m: eq.g(x, m)  # noqa: E731
        cand = []
        zero = np.nonzero(g == 0.0)[0]
        cand += [(m, float(s[i])) for i in zero]
        sc = np.nonzero(g[:-1] * g[1:] < 0.0)[0]
        for i in sc:
            r = brentq(f, s[i], s[i + 1], xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
            cand.append((m, r))
        # close root pairs inside one interval: local minima of |g| between equal signs
        ag = np.abs(g)
        i = np.arange(1, n - 1)
        same = (g[i - 1] * g[i] > 0.0) & (g[i] * g[i + 1] > 0.0)
        lmin = same & (ag[i] < ag[i - 1]) & (ag[i] <= ag[i + 1])
        lmin &= ag[i] <= 2.0 * (np.abs(g[i - 1] - g[i]) + np.abs(g[i + 1] - g[i]))
        for j in i[lmin]:
            sg = np.sign(g[j])
            res = minimize_scalar(
                lambda x, m=m, sg=sg: sg * eq.g(x, m),
                bounds=(s[j - 1], s[j + 1]),
                method="bounded",
                options={"xatol": 1e-15 * max(1.0, abs(s[j])), "maxiter": 500},
            )
            if res.fun <= 0.0:
                xm = float(res.x)
                if res.fun == 0.0:
                    cand.append((m, xm))
                    continue
                for a, b in ((s[j - 1], xm), (xm, s[j + 1])):
                    if f(a) * f(b) < 0.0:
                        cand.append((m, brentq(f, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps)))
        # residual check: a sign change across a jump of log_m is not a root
        roots += [(mm, x) for mm, x in cand if abs(eq.g(x, mm)) <= 1e-9]
    return roots, n


DEGENERATE_RHO = 1e-14


def _rho(Q):
    return float(np.hypot(Q[2], Q[3]))


def _degenerate_warning(rho, slope=1.0):
    if rho <= DEGENERATE_RHO and slope == 0.0:
        warnings.warn(
            "relative target is a pure rotation about body x and φ does not depend on s "
            "(spherical body): the solution families are two-dimensional and are not returned",
            RuntimeWarning,
            stacklevel=3,
        )


def _families(Q, phi0, slope, s_lo, s_hi, u_max):
    """Continuous solution families of a degenerate target (Q a pure x-rotation).

    Then ``P(s) = exp((γ - φ(s)) e_x)``, ``γ = 2 atan2(Q1, Q0)``, is an x-rotation for every s,
    so away from ``P = ±1`` every root is a pure x-spin (found by the scan), while at
    ``φ(s_j) = γ - 2πj`` (``P = (-1)^j``) every ``u = 2πn e`` with ``2πn e_x = s_j`` solves
    the equation: ``u = [s_j, R sin β', R cos β']``, ``R = sqrt((2πn)² - s_j²)``, any β'.
    Yields ``(n, s_j, R)`` for ``n >= 1`` with ``|s_j| < 2πn <= u_max``.
    """
    if slope == 0.0:
        return
    gamma = 2.0 * np.arctan2(Q[1], Q[0])
    # s_j = (gamma - 2π j - phi0) / slope within [s_lo, s_hi]
    ja = (gamma - phi0 - slope * s_lo) / TWO_PI
    jb = (gamma - phi0 - slope * s_hi) / TWO_PI
    for j in range(int(np.ceil(min(ja, jb) - 1e-12)), int(np.floor(max(ja, jb) + 1e-12)) + 1):
        sj = (gamma - TWO_PI * j - phi0) / slope
        if not (s_lo - 1e-12 * max(1.0, abs(s_lo)) <= sj <= s_hi + 1e-12 * max(1.0, abs(s_hi))):
            continue
        for n in range(1, int(np.floor(u_max / TWO_PI + 1e-12)) + 1):
            R2 = (TWO_PI * n) ** 2 - sj * sj
            if R2 > 0.0:
                yield n, sj, float(np.sqrt(R2))


def _dedupe(items, key):
    """Drop items whose key is within 1e-10 (relative to max(1, |key|)) of a kept one."""
    keyed = sorted(((np.asarray(key(it), dtype=np.float64), it) for it in items), key=lambda p: p[0][0])
    kept = []
    for k, it in keyed:
        tol = 1e-10 * max(1.0, float(np.max(np.abs(k))))
        dup = False
        for k2, _ in reversed(kept):
            if k[0] - k2[0] > 1e-10 * max(1.0, float(np.max(np.abs(k2)))) + tol:
                break
            if np.max(np.abs(k - k2)) <= tol:
                dup = True
                break
        if not dup:
            kept.append((k, it))
    return [it for _, it in kept]


# ---------------------------------------------------------------- natural motion


def natural_roots_bruteforce(J1, Js, q_i, q_f, T, w_max, density=DEFAULT_DENSITY):
    """All exact natural-motion solutions from ``q_i`` to ``q_f`` (either sign) in time ``T``
    with ``|w(0)|_2 <= w_max`` (2-norm of the initial body rate).

    Returns a list of dicts ``{w0, energy, branch, angle_error, s, u, family}`` sorted by
    kinetic energy ``½ Σ Ji wi²``: ``w0`` the initial rate (rad/s), ``branch`` the integer
    ``m`` of the module docstring (even: reaches ``+q_f``; odd: ``-q_f``), ``angle_error`` the
    rotation angle (rad) between ``natural_motion(T)`` and ``q_f`` (always < 1e-9),
    ``s = u_x``, ``u = T J w0 / Js``.  ``family`` is False for isolated roots; for a
    degenerate target (see :func:`_families`: ``q_i* ⊗ q_f`` a pure x-rotation) each
    continuous family is returned once with ``family=True``, ``branch = n`` (``|u| = 2πn``)
    and the member with ``w2 = 0, w3 > 0``; turning ``(w2, w3)`` by any angle about body x
    gives the other members, all with the same energy.

    Admissible region: ``|w0| <= w_max`` implies ``|s| <= T J1 w_max / Js`` (scan interval)
    and ``|u| <= T w_max max(J1, Js) / Js`` (branch range); roots are then filtered by
    ``|w0| <= w_max (1 + 1e-12)`` exactly.  ``density``: samples per 2π of ``φ`` (see module
    docstring).
    """
    J1, Js, T, w_max = float(J1), float(Js), float(T), float(w_max)
    if T <= 0 or w_max < 0:
        raise ValueError("need T > 0 and w_max >= 0")
    q_i, q_f = _unit(q_i), _unit(q_f)
    Q = quat.mul(quat.conj(q_i), q_f)
    rho = _rho(Q)
    kappa = (Js - J1) / J1
    _degenerate_warning(rho, kappa)
    degenerate = rho <= DEGENERATE_RHO
    eq = _Equation(Q, 0.0, kappa)
    S = T * J1 * w_max / Js
    U = T * w_max * max(J1, Js) / Js
    raw, _ = _scan_roots(eq, -S, S, _branch_range(U), density, 0.0 if degenerate else rho)
    cands = [(eq.u(s, m), int(m), float(s), False) for m, s in raw]
    if degenerate:
        cands += [(np.array([sj, 0.0, R]), n, sj, True) for n, sj, R in _families(Q, 0.0, kappa, -S, S, U)]
    out = []
    for u, m, s, fam in cands:
        w0 = np.array([Js * u[0] / (T * J1), u[1] / T, u[2] / T])
        if np.linalg.norm(w0) > w_max * (1.0 + 1e-12):
            continue
        qT, _ = natural_motion(J1, Js, w0, T, q_i)
        err = float(quat.angle_between(qT, q_f))
        if err >= VERIFY_TOL:
            continue
        out.append(dict(w0=w0, energy=natural_energy(J1, Js, w0), branch=m, angle_error=err, s=s, u=u,
                        family=fam))
    out = _dedupe(out, key=lambda d: d["w0"])
    out.sort(key=lambda d: d["energy"])
    return out


# ---------------------------------------------------------------- spin repointing


def _spin_bounds(J, v, w_max, psi_max):
    """``ζ_max = sqrt(w_max² - v²)`` and ``ψ_max`` (default ``w_max + |v| J1 / min(J2, J3)``)."""
    zeta_max = float(np.sqrt(max(w_max * w_max - v * v, 0.0)))
    if psi_max is None:
        psi_max = w_max + abs(v) * J[0] / min(J[1], J[2])
    return zeta_max, float(psi_max)


def _u_to_spin(u, T):
    u = np.asarray(u, dtype=np.float64)
    return np.hypot(u[..., 1], u[..., 2]) / T, -u[..., 0] / T, np.arctan2(u[..., 1], u[..., 2])


def spin_roots_bruteforce(J, v, q_i, q_f, T, w_max, psi_max=None, density=DEFAULT_DENSITY):
    """All exact spin-repointing solutions ``(ζ, ψ, β)`` from ``q_i`` to ``q_f`` in time ``T``.

    Bounds: the body rate has constant norm ``|w(t)| = sqrt(v² + ζ²)`` along the family, so
    ``max_t |w(t)| <= w_max`` is ``ζ <= sqrt(w_max² - v²)`` (no solution with ``ζ > 0`` if
    ``|v| >= w_max``).  ψ does not enter ``|w|`` but sets how fast the transverse rate turns
    in the body (``α = v + ψ``); it is bounded by ``|ψ| <= psi_max`` so the root set is
    finite.  The default ``psi_max = w_max + |v| J1 / min(J2, J3)`` keeps the torque-free
    value of an axisymmetric body, ``ψ = -J1 v / Js`` (docs/derivations.md §3), inside the bounds with a
    margin of ``w_max``.  ``ζ >= 0`` is the convention (``(ζ, β)`` and ``(-ζ, β + π)`` are
    the same motion).

    Returns dicts ``{zeta, psi, beta, F2, branch, angle_error, s, u, family}`` sorted by
    ``F2`` (eq 5.44 via :func:`spin.F2`, with the principal inertias ``J = (J1, J2, J3)``; the
    kinematics do not depend on ``J``).  ``angle_error`` compares ``spin_repoint(T)`` with
    ``q_f`` (always < 1e-9 rad).  See the module docstring for the method.  For a degenerate
    target (``q_i* ⊗ q_f`` a pure x-rotation, e.g. SR-D) each continuous family (ζ, ψ fixed,
    β free; see :func:`_families`) is returned once, ``family=True``, ``branch = n``, at its
    least-F2 β (for ``J2 = J3`` F2 does not depend on β).
    """
    J = np.asarray(J, dtype=np.float64)
    v, T, w_max = float(v), float(T), float(w_max)
    if T <= 0 or w_max < 0:
        raise ValueError("need T > 0 and w_max >= 0")
    zeta_max, psi_max = _spin_bounds(J, v, w_max, psi_max)
    q_i, q_f = _unit(q_i), _unit(q_f)
    Q = quat.mul(quat.conj(q_i), q_f)
    rho = _rho(Q)
    degenerate = rho <= DEGENERATE_RHO
    eq = _Equation(Q, T * v, -1.0)
    S = T * psi_max
    U = T * np.hypot(psi_max, zeta_max)
    raw, _ = _scan_roots(eq, -S, S, _branch_range(U), density, 0.0 if degenerate else rho)
    cands = [(eq.u(s, m), int(m), float(s), False) for m, s in raw]
    if degenerate:
        for n, sj, R in _families(Q, T * v, -1.0, -S, S, U):
            if R / T > zeta_max * (1.0 + 1e-12) or abs(sj / T) > psi_max * (1.0 + 1e-12):
                continue
            beta = _least_F2_beta(J, v, R / T, -sj / T, T)
            cands.append((np.array([sj, R * np.sin(beta), R * np.cos(beta)]), n, sj, True))
    out = []
    for u, m, s, fam in cands:
        zeta, psi, beta = (float(x) for x in _u_to_spin(u, T))
        if zeta > zeta_max * (1.0 + 1e-12) or abs(psi) > psi_max * (1.0 + 1e-12):
            continue
        qT, _ = spin_repoint(v, zeta, psi, beta, T, q_i)
        err = float(quat.angle_between(qT, q_f))
        if err >= VERIFY_TOL:
            continue
        out.append(
            dict(zeta=zeta, psi=psi, beta=beta, F2=float(_F2(J, v, zeta, psi, beta, T)), branch=m,
                 angle_error=err, s=s, u=u, family=fam)
        )
    out = _dedupe(out, key=lambda d: d["u"])
    out.sort(key=lambda d: d["F2"])
    return out


def _least_F2_beta(J, v, zeta, psi, T, n=2048):
    """β minimising F2 at fixed (ζ, ψ).

    F2 is a trigonometric polynomial of degree 4 in β (at most 4 minima per turn; for
    ``J2 = J3`` it does not depend on β and 0 is returned).  It is sampled at ``n`` points of
    [-π, π) and the minimum refined by the vertex of the parabola through the three samples
    around it (error O(h³) in β, far below anything visible in F2 at a minimum).
    """
    if J[1] == J[2]:
        return 0.0
    h = TWO_PI / n
    b = -np.pi + h * np.arange(n)
    f = _F2(J, v, zeta, psi, b, T)
    i = int(np.argmin(f))
    fm, f0, fp = f[i - 1], f[i], f[(i + 1) % n]
    den = fm - 2.0 * f0 + fp
    off = 0.5 * (fm - fp) / den if den > 0.0 else 0.0
    return float(b[i] + h * float(np.clip(off, -1.0, 1.0)))


# ---------------------------------------------------------------- global optimisers (thesis)


class _Counter:
    def __init__(self, fun):
        self.fun = fun
        self.n = 0

    def __call__(self, x):
        x = np.asarray(x, dtype=np.float64)
        self.n += 1 if x.ndim == 1 else x.shape[-1]
        return self.fun(x)


def _seeds(seed, restarts):
    return np.random.SeedSequence(seed).spawn(int(restarts))


def natural_global(J1, Js, q_i, q_f, T, w_max, seed=None, restarts=1, maxiter=100, popsize=15, tol=1e-8,
                   polish=True, accept=VERIFY_TOL):
    """The thesis's method: global stochastic search for ``w(0)``, then a local polish.

    ``scipy.optimize.differential_evolution`` over the box ``[-w_max, w_max]^3`` minimises the
    final attitude error ``angle_between(natural_motion(T), q_f)`` (rad, sign-insensitive),
    vectorised over the population.  The polish (``polish=True``) is a bounded
    ``least_squares`` on the smooth residual ``sign(e0) vec(e)``, ``e = q_f* ⊗ q(T)``
    (``|vec e| = sin(angle/2)``, same zero set; the angle itself is a cone at a root, on
    which a gradient polish stalls).  Up to ``restarts`` runs with independent seeds
    (spawned from ``seed``), stopping at the first whose error is below ``accept``.

    Returns ``{w0, error, energy, evaluations, wall_time, success, runs, de_error}``:
    ``evaluations`` counts single-motion evaluations (population members and polish calls,
    including finite-difference Jacobians) over all runs; ``wall_time`` in seconds.
    """
    J1, Js, T, w_max = float(J1), float(Js), float(T), float(w_max)
    q_i, q_f = _unit(q_i), _unit(q_f)
    qfc = quat.conj(q_f)

    def final_err_quat(W):  # W (..., 3)
        q, _ = _natural_q_w(J1, Js, W, T)
        return quat.mul(qfc, quat.mul(q_i, q))

    def angle(x):  # x (3,) or (3, S)
        e = final_err_quat(np.moveaxis(x, 0, -1))
        return 2.0 * np.arctan2(np.linalg.norm(e[..., 1:], axis=-1), np.abs(e[..., 0]))

    def resid(x):
        e = final_err_quat(x)
        return np.copysign(1.0, e[0]) * e[1:]

    f_de = _Counter(angle)
    f_ls = _Counter(resid)
    t0 = time.perf_counter()
    best = None
    runs = 0
    for ss in _seeds(seed, restarts):
        runs += 1
        res = differential_evolution(
            f_de, [(-w_max, w_max)] * 3, maxiter=maxiter, popsize=popsize, tol=tol, polish=False,
            rng=np.random.default_rng(ss), vectorized=True, updating="deferred",
        )
        x, de_err = res.x, float(res.fun)
        if polish:
            ls = least_squares(f_ls, x, bounds=(-w_max, w_max), xtol=1e-15, ftol=1e-15, gtol=1e-15,
                               max_nfev=200)
            if float(angle(ls.x)) <= de_err:
                x = ls.x
        err = float(angle(x))
        if best is None or err < best[1]:
            best = (x, err, de_err)
        if err < accept:
            break
    wall = time.perf_counter() - t0
    x, err, de_err = best
    return dict(w0=np.array(x), error=err, energy=natural_energy(J1, Js, x), evaluations=f_de.n + f_ls.n,
                wall_time=wall, success=err < accept, runs=runs, de_error=de_err)


def spin_global(J, v, q_i, q_f, T, k, w_max, seed=None, restarts=1, maxiter=100, popsize=15, tol=1e-8,
                psi_max=None, polish=True, accept=VERIFY_TOL):
    """The thesis's method for spin repointing (eq 5.45): minimise ``F1 + k F2`` over
    ``(ζ, ψ, β)`` with ``differential_evolution``.

    ``F1`` is the final attitude error as an **angle** (rad, sign-insensitive:
    ``angle_between(spin_repoint(T), q_f)``; the thesis's ``|q_f - q(T)|`` is sign-sensitive),
    ``F2`` eq 5.44 (:func:`spin.F2`), ``k`` the weight (units rad / (N² m² s)).  Box:
    ``ζ ∈ [0, sqrt(w_max² - v²)]``, ``ψ ∈ [-psi_max, psi_max]`` (default
    ``w_max + |v| J1 / min(J2, J3)``), ``β ∈ [-π, π]`` (the bounds of :func:`spin_roots_bruteforce`).  Polish: for ``k = 0`` a
    bounded ``least_squares`` on the smooth residual ``sign(e0) vec(e)``, ``e = q_f* ⊗ q(T)``
    (same zero set as F1, which is a cone at a root where a gradient polish stalls near
    1e-6 rad); for ``k > 0`` L-BFGS-B on ``F1 + k F2`` itself (what DE's own polish does).  Up to ``restarts`` runs, stopping at the
    first with ``F1 < accept``.

    Returns ``{zeta, psi, beta, F1, F2, objective, error, evaluations, wall_time, success,
    runs}`` (``error`` = ``F1``).
    """
    J = np.asarray(J, dtype=np.float64)
    v, T, k, w_max = float(v), float(T), float(k), float(w_max)
    zeta_max, psi_max = _spin_bounds(J, v, w_max, psi_max)
    q_i, q_f = _unit(q_i), _unit(q_f)
    qfc = quat.conj(q_f)

    def parts(x):
        z, p, b = x[0], x[1], x[2]
        q, _ = _spin_q_w(v, z, p, b, T)
        e = quat.mul(qfc, quat.mul(q_i, q))
        F1 = 2.0 * np.arctan2(np.linalg.norm(e[..., 1:], axis=-1), np.abs(e[..., 0]))
        return F1, _F2(J, v, z, p, b, T)

    def obj(x):
        F1, F2v = parts(x)
        return F1 + k * F2v

    def resid(x):
        q, _ = _spin_q_w(v, x[0], x[1], x[2], T)
        e = quat.mul(qfc, quat.mul(q_i, q))
        return np.copysign(1.0, e[0]) * e[1:]

    f = _Counter(obj)
    f_ls = _Counter(resid)
    bounds = [(0.0, zeta_max), (-psi_max, psi_max), (-np.pi, np.pi)]
    t0 = time.perf_counter()
    best = None
    runs = 0
    for ss in _seeds(seed, restarts):
        runs += 1
        res = differential_evolution(
            f, bounds, maxiter=maxiter, popsize=popsize, tol=tol, polish=False,
            rng=np.random.default_rng(ss), vectorized=True, updating="deferred",
        )
        x = res.x
        if polish and k == 0.0:
            lo, hi = np.array(bounds).T
            ls = least_squares(f_ls, np.clip(x, lo, hi), bounds=(lo, hi), xtol=1e-15, ftol=1e-15, gtol=1e-15,
                               max_nfev=200)
            if float(obj(ls.x)) <= res.fun:
                x = ls.x
        elif polish:
            loc = minimize(lambda y: float(f(y)), x, method="L-BFGS-B", bounds=bounds)
            if loc.fun <= res.fun:
                x = loc.x
        F1, F2v = (float(a) for a in parts(x))
        if best is None or F1 + k * F2v < best[1] + k * best[2]:
            best = (np.array(x), F1, F2v)
        if F1 < accept:
            break
    wall = time.perf_counter() - t0
    x, F1, F2v = best
    return dict(zeta=float(x[0]), psi=float(x[1]), beta=float(x[2]), F1=F1, F2=F2v, objective=F1 + k * F2v,
                error=F1, evaluations=f.n + f_ls.n, wall_time=wall, success=F1 < accept, runs=runs)


# ---------------------------------------------------------------- axis-only target (solar sail)


def _axis_quat(axis_ref):
    a = np.asarray(axis_ref, dtype=np.float64)
    n = np.linalg.norm(a)
    if a.shape != (3,) or not np.isfinite(n) or n == 0.0:
        raise ValueError("axis_ref must be a finite non-zero 3-vector")
    a = a / n
    return quat.from_cone_clock(np.arccos(np.clip(a[0], -1.0, 1.0)), np.arctan2(a[2], a[1])), a


def spin_axis_bruteforce(J, v, q_i, axis_ref, T, w_max, psi_max=None, n_scan=4096, refine=True):
    """Least-F2 spin repointing that points body x along ``axis_ref`` at ``T``, final spin
    phase free (solar sail: only the sail normal direction matters).

    The targets are ``q_f(μ) = q_f0 ⊗ exp(μ e_x)`` for any phase ``μ`` (``q_f0`` =
    :func:`quat.from_cone_clock` of ``axis_ref``, in the frame that ``q`` maps body
    components into).  For this family the scalar equation of the module docstring needs no
    root finding: substituting ``λ = μ - T v + s`` gives ``u = log_m(Q0 ⊗ exp(λ e_x))``,
    ``Q0 = q_i* ⊗ q_f0``, for **any** ``λ``, and then ``μ = λ + T v - u_x``.  So the exact
    solution set is the union over branches ``m`` of the explicit curves ``λ -> u_m(λ)``,
    ``λ ∈ [0, 2π)`` (``λ + 2π`` maps branch ``m`` to ``-m-1``), and the phase μ is a function
    on each curve.  The curves are scanned at ``n_scan`` values of ``λ`` (more if ``Q0`` is near
    a pure x-rotation, by the density rule of the module docstring); the feasible point
    (bounds of :func:`spin_roots_bruteforce`) of least F2 is then refined by a bounded scalar
    minimisation (``minimize_scalar``, method "bounded") over the neighbouring scan interval
    of its curve.  Scanning μ directly and calling :func:`spin_roots_bruteforce` for each μ
    gives the same set (checked in the tests), at a few thousand times the cost.

    Returns a dict ``{zeta, psi, beta, F2, mu, branch, lam, q_f, angle_error, axis_error,
    scan}`` for the best member: ``q_f`` its full target ``q_f0 ⊗ exp(μ e_x)``, ``μ`` in
    [0, 2π), ``lam`` its λ on branch ``m`` (may leave [0, 2π) by up to one scan step after
    refinement), ``angle_error`` the angle between ``spin_repoint(T)`` and ``q_f``, ``axis_error``
    the angle between body x at ``T`` and ``axis_ref``.  ``scan = {lam (n,), branches (b,),
    mu (b, n), F2 (b, n)}`` holds F2 and μ along every branch curve (NaN where infeasible).
    Returns ``None`` if no feasible member exists.
    """
    J = np.asarray(J, dtype=np.float64)
    v, T, w_max = float(v), float(T), float(w_max)
    zeta_max, psi_max = _spin_bounds(J, v, w_max, psi_max)
    q_i = _unit(q_i)
    q_f0, a = _axis_quat(axis_ref)
    Q0 = quat.mul(quat.conj(q_i), q_f0)
    rho = _rho(Q0)
    n = int(n_scan)
    if rho > DEGENERATE_RHO:
        n = max(n, int(np.ceil(TWO_PI / (rho / 16.0))))
    n = min(n, MAX_SAMPLES)
    lam = TWO_PI * np.arange(n) / n
    eq = _Equation(Q0, 0.0, 1.0)  # P(λ) = Q0 ⊗ exp(-φ e_x) with φ = -λ
    theta, e = eq.theta_e(-lam)
    branches = list(_branch_range(T * np.hypot(psi_max, zeta_max)))
    tol = 1.0 + 1e-12

    def member(lmb, m):
        u = eq.u(-np.asarray(lmb, dtype=np.float64), m)
        zeta, psi, beta = _u_to_spin(u, T)
        ok = (zeta <= zeta_max * tol) & (np.abs(psi) <= psi_max * tol)
        return u, zeta, psi, beta, ok

    F2s = np.full((len(branches), n), np.nan)
    mus = np.full((len(branches), n), np.nan)
    for bi, m in enumerate(branches):
        u = (theta + TWO_PI * m)[:, None] * e
        zeta, psi, beta = _u_to_spin(u, T)
        ok = (zeta <= zeta_max * tol) & (np.abs(psi) <= psi_max * tol)
        F2s[bi, ok] = _F2(J, v, zeta[ok], psi[ok], beta[ok], T)
        mus[bi, ok] = np.mod(lam[ok] + T * v - u[ok, 0], TWO_PI)
    if not np.any(np.isfinite(F2s)):
        return None
    bi, j = np.unravel_index(np.nanargmin(F2s), F2s.shape)
    m = branches[bi]
    lam_best = lam[j]
    if refine:
        h = TWO_PI / n
        big = float(np.nanmax(F2s)) * 10.0 + 1.0

        def cost(x):
            _, z, p, b, ok = member(x, m)
            return float(_F2(J, v, z, p, b, T)) if ok else big

        res = minimize_scalar(cost, bounds=(lam_best - h, lam_best + h), method="bounded",
                              options={"xatol": 1e-13})
        if res.fun <= F2s[bi, j]:
            lam_best = float(res.x)
    u, zeta, psi, beta, ok = member(lam_best, m)
    zeta, psi, beta = float(zeta), float(psi), float(beta)
    mu = float(np.mod(lam_best + T * v - u[0], TWO_PI))
    q_f = quat.mul(q_f0, _xrot(mu))
    qT, _ = spin_repoint(v, zeta, psi, beta, T, q_i)
    xb = quat.rotate(qT, EX)
    return dict(
        zeta=zeta, psi=psi, beta=beta, F2=float(_F2(J, v, zeta, psi, beta, T)), mu=mu, branch=int(m),
        lam=float(lam_best), q_f=q_f, angle_error=float(quat.angle_between(qT, q_f)),
        axis_error=float(np.arctan2(np.linalg.norm(np.cross(xb, a)), xb @ a)),
        scan=dict(lam=lam, branches=np.array(branches), mu=mus, F2=F2s),
    )
