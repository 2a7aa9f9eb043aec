"""Feed-forward burns of the optimal execution of natural motion, in double precision
(docs/derivations.md §15), written from the formulas, never from csrc/burn.c.

A burn is the normalised torque shape g(t) = dr/dt on [0, t_b], a symmetric trapezoid with
ramps t_r and plateau g_max = 1/(t_b - t_r); r = integral of g rises 0 -> 1, sigma =
integral of r. The feed-forward torque of a motion with momentum bound H and turning bound D
is g(t) J N_w(sigma(t)), so |u_i| <= g_max H and |du_i/dt| <= (g_max/t_r) H + g_max^2 D.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.integrate import quad
from scipy.optimize import brentq, minimize_scalar


@dataclass(frozen=True)
class Burn:
    t_b: float      # duration [s]
    t_r: float      # ramp [s]
    g_max: float    # plateau of dr/dt [1/s]


def torque_bound(b: Burn, H: float) -> float:
    """Largest |u_i| of the burn [N m]."""
    return b.g_max * H


def rate_bound(b: Burn, H: float, D: float) -> float:
    """Largest |du_i/dt| of the burn [N m/s]."""
    return (b.g_max / b.t_r) * H + b.g_max ** 2 * D if b.t_r > 0 else (0.0 if H == 0 else math.inf)


def design(H: float, D: float, u_lim: float, du_lim: float, t_min: float = 0.0) -> Burn:
    """The least-time trapezoid meeting both bounds, found as the least t_b for which some
    ramp t_r in (0, t_b/2] is feasible (a root search, not the closed form of the C), then
    lengthened to t_min keeping its ramps."""
    if H == 0.0:
        t_b = t_min
        return Burn(t_b, 0.5 * t_b, 2.0 / t_b if t_b > 0 else 0.0)

    def feasible_ramp(t_b: float) -> float | None:
        # |u| bound: t_r <= t_b - H/u_lim; rate bound decreasing in (t_b - t_r) and increasing
        # then decreasing in t_r: scan the admissible interval densely and refine
        hi = min(0.5 * t_b, t_b - H / u_lim)
        if hi <= 0:
            return None

        def neg_slack(t_r: float) -> float:
            g = 1.0 / (t_b - t_r)
            return (g / t_r) * H + g * g * D - du_lim

        res = minimize_scalar(neg_slack, bounds=(hi * 1e-9, hi), method="bounded",
                              options={"xatol": 1e-14 * max(hi, 1e-300)})
        cands = [float(res.x), hi]
        best = min(cands, key=neg_slack)
        return best if neg_slack(best) <= 0 else None

    lo, hi = 1e-12, 1.0
    while feasible_ramp(hi) is None:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if feasible_ramp(mid) is None:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-13 * hi:
            break
    t_b = hi
    t_r = feasible_ramp(t_b)
    if t_min > t_b:
        t_b = t_min
    return Burn(t_b, t_r, 1.0 / (t_b - t_r))


def shape(b: Burn, t: float) -> float:
    """g(t) = dr/dt of the up-burn (0 outside [0, t_b])."""
    if t <= 0.0 or t >= b.t_b:
        return 0.0
    return b.g_max * min(1.0, t / b.t_r, (b.t_b - t) / b.t_r)


def up(b: Burn, t: float) -> tuple[float, float]:
    """(r, sigma) of the up-burn at t, by quadrature of the shape."""
    t = min(max(t, 0.0), b.t_b)
    pts = [p for p in (b.t_r, b.t_b - b.t_r) if 0.0 < p < t]
    r = quad(lambda x: shape(b, x), 0.0, t, points=pts or None)[0] if t > 0 else 0.0
    s = quad(lambda y: quad(lambda x: shape(b, x), 0.0, y, points=[p for p in pts if p < y] or None)[0],
             0.0, t, points=pts or None, limit=200)[0] if t > 0 else 0.0
    return r, s


def warp(b: Burn, T: float, t: float) -> tuple[float, float, float]:
    """(r, dr/dt, sigma) of the manoeuvre of length T at t."""
    t = min(max(t, 0.0), T)
    if t < b.t_b:
        r, s = up(b, t)
        return r, shape(b, t), s
    if t > T - b.t_b:
        r, s = up(b, T - t)
        return r, -shape(b, T - t), (T - b.t_b) - s
    return 1.0, 0.0, t - 0.5 * b.t_b


def plan(H0: float, D0: float, T: float, u_lim: float, du_lim: float) -> tuple[Burn, float] | None:
    """The fixed point t_b = design(H0 s, D0 s^2).t_b, s = T/(T - t_b), by a root search
    (None when the two burns cannot fit in T)."""
    def f(t_b: float) -> float:
        s = T / (T - t_b)
        return design(H0 * s, D0 * s * s, u_lim, du_lim).t_b - t_b

    if H0 == 0:
        return design(0.0, 0.0, u_lim, du_lim), 1.0
    if f(0.499 * T) > 0:   # no fixed point with the burns inside the manoeuvre
        return None
    t_b = brentq(f, 0.0, 0.499 * T, xtol=1e-13)
    s = T / (T - t_b)
    return design(H0 * s, D0 * s * s, u_lim, du_lim, t_b), s
