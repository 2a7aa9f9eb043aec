"""SE(2) wheeled robot of Chapter 3 (docs/derivations.md §10): optimal motions, planner, unit speed.

Independent double-precision reference, written from the formulas with ``scipy.special``
(``ellipj``, ``ellipkinc``, ``ellipeinc``; scipy's parameter is m = k², and ``ellipj`` is
NaN for m > 1, hence the reciprocal (Jacobi real) transform of docs/derivations.md §10 for m > 1).
It never calls the C library.

Model: X' = v cos θ, Y' = v sin θ, θ' = ω on t ∈ [0, 1] (t = τ/T), cost
J = ½∫₀¹ (v² + c ω²) dt.  Pontryagin: v = λ1, ω = λ3/c, H = ½(λ1² + λ3²/c), Casimir
M = λ1² + λ2²; along an extremal v² + c ω² = 2H so **J = H**.

The body costate is λ1 = √M sin ψ, λ2 = √M cos ψ with ψ = θ + ψ0, ψ0 = atan2(λ1(0), λ2(0)):
the spatial force (0, √M) of the "force frame" is rotated by -ψ0 into the world frame, and
c ψ'' = -M sin ψ cos ψ (a pendulum in 2ψ).  With m = M/(2H), α = √(2H/c):

- m < 1 (circulating): ψ = s am(α t + u0 | m), s = sign ω, u0 = F(s ψ0 | m);
  force frame X_f = s √(2Hc/M)(dn u0 - dn u), Y_f = √(2Hc/M)[(u - E(am u)) - (u0 - E(am u0))].
- m > 1 (oscillating, μ = 2H/M = 1/m, w = √(M/c) t + w0): ψ = ψc + arcsin(√μ sn(w|μ)),
  ψc ∈ {0, π}; X_f = √(2Hc/M)(cn w0 - cn w), Y_f = √c[(w - E(am w|μ)) - (w0 - E(am w0|μ))].

The thesis's family (force along +Y, start heading +X, v(0) = 0) is ψ0 = 0, s = +1: the
printed (3.13)/(3.14) and (3.28)/(3.29) with the typos of docs/derivations.md §10 corrected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, least_squares
from scipy.special import ellipeinc, ellipj, ellipkinc, elliprd, elliprf

__all__ = [
    "motion",
    "extremal",
    "endpoint",
    "truth",
    "Solution",
    "FE",
    "am",
    "path",
    "solution_from",
    "free_ratio",
    "plan_free",
    "plan_fixed",
    "reach_boundary",
    "unit_speed",
    "unit_speed_truth",
    "path_clearance",
]

TWO_PI = 2.0 * math.pi


def _wrap(a):
    """Angle in (-π, π]."""
    return (np.asarray(a) + math.pi) % TWO_PI - math.pi


# --------------------------------------------------------------------------- motions
def _ellipj(u, m):
    """scipy ``ellipj`` (sn, cn, dn, am), polished near m = 1.

    Cephes switches to a first-order expansion in 1 - m above m = 1 - 1e-9, which is off by
    O((1 - m) u²) for the long near-separatrix arcs the planner meets (1 - m ~ 1e-12 at
    u ~ 15); there am(u|m) is refined by Newton on F(am|m) = u (``ellipkinc`` keeps 1 - m
    exact) and sn, cn, dn = sin am, cos am, √(cos² am + (1 - m) sin² am).
    """
    sn, cn, dn, ph = ellipj(u, m)
    if m <= 0.99:
        return sn, cn, dn, ph
    u = np.asarray(u, dtype=np.float64)
    mp = 1.0 - m
    ph = np.array(ph, dtype=np.float64)
    for _ in range(30):
        s_, c_ = np.sin(ph), np.cos(ph)
        d_ = np.sqrt(c_ * c_ + mp * s_ * s_)
        step = (ellipkinc(ph, m) - u) * d_
        ph = ph - step
        if np.all(np.abs(step) <= 1e-16 * np.maximum(1.0, np.abs(ph))):
            break
    s_, c_ = np.sin(ph), np.cos(ph)
    return s_, c_, np.sqrt(c_ * c_ + mp * s_ * s_), ph


def extremal(l0, c, t):
    """Closed-form extremal from the initial costate ``l0 = (λ1, λ2, λ3)`` and weight ``c``.

    Returns a dict of arrays ``X, Y, theta, v, omega`` at the scaled times ``t`` (t ∈ [0, 1]
    is the thesis's scaled time; nothing here needs t <= 1).  Start pose (0, 0, 0).
    """
    l1, l2, l3 = (float(x) for x in l0)
    c = float(c)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    M = l1 * l1 + l2 * l2
    H = 0.5 * (l1 * l1 + l3 * l3 / c)
    if H <= 0.0:
        z = np.zeros_like(t)
        return dict(X=z, Y=z.copy(), theta=z.copy(), v=z.copy(), omega=z.copy())
    psi0 = math.atan2(l1, l2)
    if M == 0.0:   # pure rotation in place
        w = l3 / c
        return dict(X=np.zeros_like(t), Y=np.zeros_like(t), theta=w * t, v=np.zeros_like(t),
                    omega=np.full_like(t, w))
    m = M / (2.0 * H)
    if m < 1.0:
        s = 1.0 if l3 >= 0.0 else -1.0
        alpha = math.sqrt(2.0 * H / c)
        u0 = float(ellipkinc(s * psi0, m))
        u = alpha * t + u0
        sn, cn, dn, ph = _ellipj(u, m)
        _, _, dn0, ph0 = _ellipj(u0, m)
        psi = s * ph
        scale = math.sqrt(2.0 * H * c / M)
        Xf = s * scale * (dn0 - dn)
        Yf = scale * ((u - ellipeinc(ph, m)) - (u0 - ellipeinc(ph0, m)))
        omega = s * alpha * dn
    else:
        mu = 2.0 * H / M
        rate = math.sqrt(M / c)
        # oscillation centre: the equilibrium of c ψ'' = -(M/2) sin 2ψ nearest to ψ0
        psic = 0.0 if math.cos(psi0) >= 0.0 else math.pi
        d0 = float(_wrap(psi0 - psic))
        # sn w0 = sin(d0)/√μ = ±λ1/√(2H), cn w0 = λ3/√(2Hc) (exact at the turning point λ3 = 0)
        sphi = (l1 if psic == 0.0 else -l1) / math.sqrt(2.0 * H)
        cphi = l3 / math.sqrt(2.0 * H * c)
        phi0 = math.atan2(sphi, cphi)
        w0 = float(ellipkinc(phi0, mu))
        w = rate * t + w0
        sn, cn, dn, ph = _ellipj(w, mu)
        _, cn0, _, ph0 = _ellipj(w0, mu)
        psi = psic + np.arcsin(np.clip(math.sqrt(mu) * sn, -1.0, 1.0))
        scale = math.sqrt(2.0 * H * c / M)
        Xf = scale * (cn0 - cn)
        Yf = math.sqrt(c) * ((w - ellipeinc(ph, mu)) - (w0 - ellipeinc(ph0, mu)))
        omega = math.sqrt(2.0 * H / c) * cn
        psi0 = psic + d0      # same direction, the branch of ψ the oscillation is on
    theta = psi - psi0
    v = math.sqrt(M) * np.sin(psi)
    cb, sb = math.cos(psi0), math.sin(psi0)
    X = cb * Xf + sb * Yf
    Y = -sb * Xf + cb * Yf
    return dict(X=X, Y=Y, theta=theta, v=v, omega=omega)


def motion(H, M, c, t):
    """The thesis's optimal motion for (H, M, c): force along +Y, heading +X, v(0) = 0.

    m = M/(2H) < 1 uses (3.13)/(3.14), m > 1 the transformed (3.28)/(3.29) (corrected).
    """
    if H <= 0.0 or M < 0.0 or c <= 0.0:
        raise ValueError("need H > 0, M >= 0, c > 0")
    return extremal((0.0, math.sqrt(M), math.sqrt(2.0 * H * c)), c, t)


def endpoint(l0, c):
    """(X, Y, θ) at t = 1 of :func:`extremal`."""
    r = extremal(l0, c, [1.0])
    return np.array([r["X"][0], r["Y"][0], r["theta"][0]])


# --------------------------------------------------------------------------- truth
def _rhs(c):
    def f(_t, y):
        l1, l2, l3, _X, _Y, th = y
        v, w = l1, l3 / c
        return [l2 * l3 / c, -l1 * l3 / c, -l1 * l2, v * math.cos(th), v * math.sin(th), w]
    return f


def truth(l0, c, t, rtol=1e-12, atol=1e-14):
    """Integration of the costate equations (3.11) with the kinematics (DOP853).

    Independent of every elliptic function above.  Returns the same dict as :func:`extremal`.
    """
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    y0 = [float(l0[0]), float(l0[1]), float(l0[2]), 0.0, 0.0, 0.0]
    tend = float(max(t.max(), 1e-300))
    sol = solve_ivp(_rhs(float(c)), (0.0, tend), y0, method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    l1, l2, l3, X, Y, th = sol.y
    return dict(X=X, Y=Y, theta=th, v=l1, omega=l3 / float(c))


# --------------------------------------------------------------------------- planning
def FE(phi, mp):
    """Incomplete integrals (F(φ|m), E(φ|m), D = F - E) with m = 1 - mp, any real φ.

    Carlson form with the winding count n = round(φ/π), r = φ - nπ:
    F = 2nK + sin r RF(cos²r, cos²r + mp sin²r, 1),
    D = (m/3)[2n RD(0, mp, 1) + sin³r RD(cos²r, cos²r + mp sin²r, 1)],
    so m near 1 keeps its complement exactly and F - E has no cancellation at small m.
    (Checked against ``ellipkinc``/``ellipeinc`` in the tests.)
    """
    phi = np.asarray(phi, dtype=np.float64)
    m = 1.0 - mp
    n = np.floor(phi / math.pi + 0.5)
    r = phi - n * math.pi
    sr, cr = np.sin(r), np.cos(r)
    c2 = cr * cr
    y = c2 + mp * sr * sr
    rf = elliprf(c2, y, 1.0)
    rd = elliprd(c2, y, 1.0)
    K = float(elliprf(0.0, mp, 1.0))
    RD0 = float(elliprd(0.0, mp, 1.0))
    F = 2.0 * n * K + sr * rf
    D = (m / 3.0) * (2.0 * n * RD0 + sr ** 3 * rd)
    return F, F - D, D


def am(u, mp):
    """Jacobi amplitude am(u|m), m = 1 - mp, continuous in u.

    u = 2nK + r with |r| <= K; φ = nπ + φ_r, F(φ_r|m) = r solved on [-π/2, π/2] by Newton
    (step (F - r) dn) safeguarded by bisection, from scipy's ``ellipj`` phase.  Robust down to
    m' ~ 1e-18, where Cephes' near-separatrix expansion is not.
    """
    u = np.atleast_1d(np.asarray(u, dtype=np.float64))
    K = float(elliprf(0.0, mp, 1.0))
    n = np.floor(u / (2.0 * K) + 0.5)
    r = u - 2.0 * K * n
    lo = np.full_like(r, -0.5 * math.pi)
    hi = np.full_like(r, 0.5 * math.pi)
    ph = np.clip(np.array(ellipj(r, 1.0 - mp)[3], dtype=np.float64), lo, hi)
    ph = np.where(np.isfinite(ph), ph, 0.0)
    for _ in range(200):
        s_, c_ = np.sin(ph), np.cos(ph)
        d_ = np.sqrt(c_ * c_ + mp * s_ * s_)
        f = FE(ph, mp)[0] - r
        lo = np.where(f < 0.0, ph, lo)
        hi = np.where(f > 0.0, ph, hi)
        new = ph - f * d_
        bad = ~((new > lo) & (new < hi))
        new = np.where(bad, 0.5 * (lo + hi), new)
        done = np.abs(new - ph) <= 4e-16 * np.maximum(1.0, np.abs(ph))
        ph = new
        if np.all(done | (hi - lo <= 4e-16)):
            break
    return n * math.pi + ph


@dataclass
class Solution:
    """One exact solution of the thesis family (force +Y, heading +X, v(0) = 0).

    Internal form (what the endpoint is evaluated from, keeping 1 - m exactly):
    ``regime`` "circulating" (m < 1) or "oscillating" (m > 1, μ = 1/m), ``mp`` = 1 - m
    (circulating) or 1 - μ (oscillating), ``ang`` the end amplitude (Θ = am(α) circulating,
    ψ1 = am(w1|μ) oscillating), ``scale`` = √(c/m) (circulating) or √c (oscillating), and
    ``flip`` = (sv, sr) of the quadrant reduction.  ``H, M, c`` follow; cost J = H.
    """
    H: float
    M: float
    c: float
    regime: str
    branch: int
    cost: float
    mp: float = 0.0
    ang: float = 0.0
    scale: float = 0.0
    flip: tuple = field(default=(1, 1))
    err: float = 0.0
    l0: tuple = field(default=(0.0, 0.0, 0.0))


def solution_from(regime, mp, ang, scale, branch=0, flip=(1, 1)):
    """(H, M, c) of an internal form (see :class:`Solution`)."""
    F = float(FE(ang, mp)[0])
    if regime == "circulating":
        m = 1.0 - mp
        c = m * scale * scale
        H = 0.5 * F * F * c
        M = 2.0 * H * m
    else:
        mu = 1.0 - mp
        c = scale * scale
        M = c * F * F
        H = 0.5 * mu * M
    sol = Solution(H, M, c, regime, branch, H, mp, ang, scale, tuple(flip))
    l0 = (0.0, math.sqrt(M), math.sqrt(2.0 * H * c))
    sol.l0 = _unflip_l0(l0, *flip)
    return sol


def path(sol, t):
    """Samples X, Y, θ, v, ω at scaled t of a :class:`Solution` (internal form, exact m')."""
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    mp, sc = sol.mp, sol.scale
    F1 = float(FE(sol.ang, mp)[0])
    u = F1 * t
    ph = am(u, mp)
    s_, c_ = np.sin(ph), np.cos(ph)
    dn = np.sqrt(c_ * c_ + mp * s_ * s_)
    D = FE(ph, mp)[2]
    if sol.regime == "circulating":
        m = 1.0 - mp
        X = sc * m * s_ * s_ / (1.0 + dn)
        Y = sc * D
        th = ph
        v = math.sqrt(sol.M) * s_
        om = F1 * dn
    else:
        mu = 1.0 - mp
        X = sc * math.sqrt(mu) * (1.0 - c_)
        Y = sc * D
        th = np.arcsin(np.clip(math.sqrt(mu) * s_, -1.0, 1.0))
        v = math.sqrt(2.0 * sol.H) * s_
        om = math.sqrt(2.0 * sol.H / sol.c) * c_
    sv, sr = sol.flip
    Y, th, om = sr * Y, sr * th, sr * om
    return dict(X=sv * X, Y=sv * Y, theta=th, v=sv * v, omega=om)


def _quadrant(X, Y, th):
    """Reduce a target to X >= 0, Y >= 0 by v -> -v ((X,Y,θ) -> (-X,-Y,θ)) and the
    reflection about the X axis ((X,Y,θ) -> (X,-Y,-θ)).  Returns (X', Y', θ', sv, sr)."""
    sv = 1.0
    if X < 0.0:
        X, Y, sv = -X, -Y, -1.0
    sr = 1.0
    if Y < 0.0:
        Y, th, sr = -Y, -th, -1.0
    return X, Y, th, sv, sr


def _unflip_l0(l0, sv, sr):
    """Initial costate of the unreduced problem from the reduced one."""
    l1, l2, l3 = l0
    if sr < 0:          # reflection about X: λ2 -> -λ2, λ3 -> -λ3
        l2, l3 = -l2, -l3
    if sv < 0:          # v -> -v: λ1 -> -λ1, λ2 -> -λ2
        l1, l2 = -l1, -l2
    return (l1, l2, l3)


def free_ratio(regime, mp, ang):
    """X/Y at the end of the thesis family: circulating m sin²Θ/((1 + dn) D(Θ)),
    oscillating √μ(1 - cos ψ1)/D(ψ1|μ)."""
    D = float(FE(ang, mp)[2])
    s_, c_ = math.sin(ang), math.cos(ang)
    if regime == "circulating":
        dn = math.sqrt(c_ * c_ + mp * s_ * s_)
        return (1.0 - mp) * s_ * s_ / ((1.0 + dn) * D)
    return math.sqrt(1.0 - mp) * (1.0 - c_) / D


def _osc_psi1(mu, thw, j):
    """j-th amplitude ψ1 > 0 (increasing) with √μ sin ψ1 = sin θ."""
    a = math.asin(max(-1.0, min(1.0, math.sin(thw) / math.sqrt(mu))))
    half, odd = divmod(j, 2)
    if thw >= 0.0:
        base = a if odd == 0 else math.pi - a
    else:
        base = math.pi - a if odd == 0 else TWO_PI + a
    return base + TWO_PI * half


def _roots_1d(f, lo, hi, n):
    """All sign changes of f on a grid of n cells of [lo, hi], refined by brentq."""
    xs = np.linspace(lo, hi, n + 1)
    fs = [f(x) for x in xs]
    out = []
    for i in range(n):
        a, b = fs[i], fs[i + 1]
        if not (np.isfinite(a) and np.isfinite(b)):
            continue
        if a == 0.0:
            out.append(xs[i])
        elif a * b < 0.0:
            out.append(brentq(f, xs[i], xs[i + 1], xtol=1e-14, rtol=1e-15, maxiter=200))
    return out


Z_MAX = 40.0   # m' = e^-z down to 4e-18


def plan_free(X, Y, theta, k_max=12, n_grid=400):
    """All solutions (H, M, c) of the thesis family reaching (X, Y, θ) at t = 1.

    Per winding branch the problem is one equation in one unknown (docs/derivations.md §10): with
    Θ = θ + 2πk (circulating) the ratio X/Y = m sin²Θ/((1 + dn)(F(Θ|m) - E(Θ|m))) fixes m,
    then s = √(c/m) = X/(1 - dn), c = m s², α = F(Θ|m), H = α²c/2, M = 2Hm.  Oscillating: ψ1
    with sin ψ1 = sin θ/√μ on each crossing j, X/Y = √μ(1 - cos ψ1)/(F(ψ1|μ) - E(ψ1|μ))
    fixes μ, then √c = X/(√μ(1 - cos ψ1)), M = c F(ψ1|μ)², H = μM/2.  The unknown is
    z = -ln(1 - m) (or -ln(1 - μ)) on a grid of ``n_grid`` cells of [1e-9, 40], roots by
    brentq.  Returns the solutions sorted by cost (J = H).
    """
    X, Y, theta = float(X), float(Y), float(theta)
    Xr, Yr, th, sv, sr = _quadrant(X, Y, theta)
    sols: list[Solution] = []
    if Xr <= 0.0 or Yr <= 0.0:
        return sols
    R = Xr / Yr
    th0 = th % TWO_PI
    for k in range(0, k_max + 1):
        Th = th0 + TWO_PI * k
        if Th <= 1e-12:
            continue
        f = lambda z, Th=Th: free_ratio("circulating", math.exp(-z), Th) - R
        for z in _roots_1d(f, 1e-9, Z_MAX, n_grid):
            mp = math.exp(-z)
            sn, cn = math.sin(Th), math.cos(Th)
            dn = math.sqrt(cn * cn + mp * sn * sn)
            s = Xr * (1.0 + dn) / ((1.0 - mp) * sn * sn)
            sols.append(solution_from("circulating", mp, Th, s, k, (sv, sr)))
    thw = float(_wrap(th))
    if abs(thw) < 0.5 * math.pi:
        s2 = math.sin(thw) ** 2
        for j in range(0, 2 * k_max + 2):
            # μ in (sin²θ, 1): 1 - μ = (1 - sin²θ) e^-z
            g = lambda z: (1.0 - s2) * math.exp(-z)
            f = lambda z, j=j: free_ratio("oscillating", g(z), _osc_psi1(1.0 - g(z), thw, j)) - R
            for z in _roots_1d(f, 1e-9, Z_MAX, n_grid):
                mp = g(z)
                ps = _osc_psi1(1.0 - mp, thw, j)
                if ps <= 1e-12:
                    continue
                sc = Xr / (math.sqrt(1.0 - mp) * (1.0 - math.cos(ps)))
                sols.append(solution_from("oscillating", mp, ps, sc, j, (sv, sr)))
    out = []
    for s in sols:
        e = path(s, [1.0])
        s.err = float(max(abs(e["X"][0] - X), abs(e["Y"][0] - Y), abs(_wrap(e["theta"][0] - theta))))
        if s.err < 1e-8 * max(1.0, abs(X), abs(Y)):
            out.append(s)
    out.sort(key=lambda s: s.cost)
    return out


def plan_fixed(X, Y, theta, c, n_starts=400, seed=0, scale=None):
    """Least-cost extremal of the whole Pontryagin family for a fixed weight ``c``.

    The force direction is free (v(0) need not be 0): the unknowns are the initial costate
    (λ1, λ2, λ3), found by least squares (scipy ``least_squares``, trust region) on the
    closed-form endpoint residual (X, Y, wrapped θ) from ``n_starts`` seeded random starts,
    each polished and re-checked.  Returns the solutions found (deduplicated) sorted by cost.
    """
    rng = np.random.default_rng(seed)
    tgt = np.array([X, Y, theta], dtype=float)
    d = math.hypot(X, Y)
    sc = scale if scale is not None else max(1.0, d)

    def res(p):
        e = endpoint(p, c)
        return np.array([e[0] - X, e[1] - Y, float(_wrap(e[2] - theta))])

    found = []
    for _ in range(n_starts):
        p0 = rng.normal(size=3) * sc * np.array([1.0, 1.0, math.sqrt(c)]) * rng.choice([0.5, 2.0, 6.0])
        try:
            r = least_squares(res, p0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=200)
        except (ValueError, FloatingPointError):
            continue
        if not np.all(np.isfinite(r.x)) or np.max(np.abs(r.fun)) > 1e-10:
            continue
        l1, l2, l3 = r.x
        H = 0.5 * (l1 * l1 + l3 * l3 / c)
        if any(abs(H - f.H) <= 1e-9 * max(1.0, H) for f in found):
            continue
        M = l1 * l1 + l2 * l2
        th_end = extremal(r.x, c, [1.0])["theta"][0]
        found.append(Solution(H, M, c, "circulating" if M < 2 * H else "oscillating",
                              int(round((th_end - theta) / TWO_PI)), H,
                              err=float(np.max(np.abs(r.fun))), l0=tuple(r.x)))
    found.sort(key=lambda s: s.cost)
    return found


def reach_boundary(theta, k=0, n=200):
    """Directions X/Y reachable at heading θ by the thesis family on branch k (circulating):
    the curve of (1 - dn)/(F - E) over m ∈ (0, 1), returned as (m, ratio) arrays.  Every
    point on the ray X/Y = ratio is reached (the scale s = √(c/m) is free)."""
    Th = (theta % TWO_PI) + TWO_PI * k
    ms = -np.expm1(-np.linspace(1e-6, 30.0, n))
    return ms, np.array([_circ_ratio(m, Th) for m in ms])


def path_clearance(X, Y, obstacles):
    """Least (distance to centre - radius) over the samples and circle obstacles."""
    best = math.inf
    for ox, oy, r in obstacles:
        best = min(best, float(np.min(np.hypot(np.asarray(X) - ox, np.asarray(Y) - oy) - r)))
    return best


# --------------------------------------------------------------------------- unit speed
def _d_inc(ph, m):
    """D(φ|m) = F(φ|m) - E(φ|m) = (m/3) sin³φ RD(cos²φ, 1 - m sin²φ, 1), extended by its
    half-period nπ -> 2n D(π/2|m) (Carlson; no cancellation of F against E for small m)."""
    ph = np.asarray(ph, dtype=np.float64)
    n = np.round(ph / math.pi)
    r = ph - n * math.pi
    s, c = np.sin(r), np.cos(r)
    return (m / 3.0) * (2.0 * n * elliprd(0.0, 1.0 - m, 1.0) + s ** 3 * elliprd(c * c, 1.0 - m * s * s, 1.0))


def unit_speed(l0, t):
    """Unit-speed extremal (v = 1, J = ½∫ω²): real closed forms (pendulum / elastica).

    λ3' = -λ2 with λ1 = √M cos(θ - β): φ = θ - β - π obeys φ'' = -√M sin φ, energy
    H = ½λ3² + λ1 = ½φ'² - √M cos φ.  With ω0 = M^{1/4}, k² = (H + √M)/(2√M):
    k² < 1 (oscillation): sin(φ/2) = k sn(u|k²), u = ω0 t + u0, cos φ = 2dn² - 1, so
    ∫cos φ = (2E(am u) - u)/ω0, ∫sin φ = -2k cn u/ω0;
    k² > 1 (rotation): φ/2 = am(v|1/k²), v = kω0 t + v0, ∫cos φ = ((1-2k²)v + 2k²E(am v))/(kω0),
    ∫sin φ = -2k dn v/ω0.  M = 0: constant curvature.
    """
    l1, l2, l3 = (float(x) for x in l0)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    M = l1 * l1 + l2 * l2
    if M == 0.0:
        th = l3 * t
        X = t * np.sinc(th / (2 * math.pi)) * np.cos(th / 2) if l3 != 0 else t.copy()
        Y = t * np.sinc(th / (2 * math.pi)) * np.sin(th / 2) if l3 != 0 else np.zeros_like(t)
        return dict(X=X, Y=Y, theta=th, omega=np.full_like(t, l3))
    sM = math.sqrt(M)
    beta = math.atan2(l2, l1)           # p = R(θ)λ = √M (cos β, sin β): λ1 = √M cos(θ-β), λ2 = -√M sin(θ-β)
    phi0 = float(_wrap(-beta - math.pi))
    H = 0.5 * l3 * l3 + l1
    w0 = M ** 0.25
    k2 = (H + sM) / (2.0 * sM)
    if k2 <= 0.0:   # at rest in the stable equilibrium: a straight line
        z = np.zeros_like(t)
        return dict(X=t.copy(), Y=z, theta=z.copy(), omega=z.copy())
    if k2 < 1.0:
        k = math.sqrt(k2)
        s0 = math.sin(phi0 / 2) / k
        c0 = l3 / (2.0 * k * w0)      # k² cn² u0 = (H + √M cos φ0)/(2√M) = λ3²/(4√M)
        u0 = float(ellipkinc(math.atan2(s0, c0), k2))
        u = w0 * t + u0
        sn, cn, dn, ph = _ellipj(u, k2)
        _, cn0, _, ph0 = _ellipj(u0, k2)
        # (2 ΔE - Δu)/ω0 with E = F - D, F(am u) = u: t - 2 ΔD/ω0 (the first form cancels)
        A = t - 2 * (_d_inc(ph, k2) - _d_inc(ph0, k2)) / w0
        B = -2 * k * (cn - cn0) / w0
        phi = 2 * np.arcsin(np.clip(k * sn, -1, 1))
        # continuity: sin(φ/2) = k sn, cos(φ/2) = dn > 0 keeps φ in (-π, π)
        omega = 2 * k * w0 * cn
    else:
        k = math.sqrt(k2)
        q = 1.0 / k2
        sg = 1.0 if l3 >= 0 else -1.0
        v0 = float(ellipkinc(sg * phi0 / 2, q))
        v = k * w0 * t + v0
        sn, cn, dn, ph = _ellipj(v, q)
        sn0, _, dn0, ph0 = _ellipj(v0, q)
        # ((1 - 2k²)Δv + 2k² ΔE)/(kω0) with ΔE = Δv - ΔD: t - 2k ΔD/ω0 (each term of the first
        # form is k² times the path); dn - dn0 = q (sn0² - sn²)/(dn + dn0)
        A = t - 2 * k * (_d_inc(ph, q) - _d_inc(ph0, q)) / w0
        B = -sg * 2 * k * q * (sn0 - sn) * (sn0 + sn) / (dn + dn0) / w0
        phi = sg * 2 * ph
        omega = sg * 2 * k * w0 * dn
    theta = phi - phi0
    # frame e1 = -p/|p| = (cos(β+π), sin(β+π)), heading φ relative to e1
    g = beta + math.pi
    X = math.cos(g) * A - math.sin(g) * B
    Y = math.sin(g) * A + math.cos(g) * B
    return dict(X=X, Y=Y, theta=theta, omega=omega)


def unit_speed_truth(l0, t, rtol=1e-12, atol=1e-14):
    """Integration of (3.38) with X' = cos θ, Y' = sin θ, θ' = λ3."""
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))

    def f(_t, y):
        l1, l2, l3, _X, _Y, th = y
        return [l2 * l3, -l1 * l3, -l2, math.cos(th), math.sin(th), l3]
    sol = solve_ivp(f, (0.0, float(t.max())), [float(l0[0]), float(l0[1]), float(l0[2]), 0, 0, 0],
                    method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    return dict(X=sol.y[3], Y=sol.y[4], theta=sol.y[5], omega=sol.y[2])
