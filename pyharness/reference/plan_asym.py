"""Reference planner for a body with three principal inertias: brute-force multi-start least
squares (the baseline the onboard planner, include/geoslew/plan_asym.h, is measured against).

No scalar reduction exists for an asymmetric body (docs/derivations.md §6 needs J2 = J3), so the
reference searches the initial body rate w0 directly: ``n_starts`` seeded starting points
uniform in the ball |w0| <= w_max, each refined by ``scipy.optimize.least_squares``
(Levenberg-Marquardt) on the rotation-vector residual ``log(q(T)* ⊗ q_f)`` (short way), with
q(T) from the double closed form of reference/asym.py (independent of the C). Converged
points (residual below 1e-9 rad) inside the rate bound are deduplicated; the roots are
returned by increasing kinetic energy.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from . import quat
from .asym import AsymMotion

__all__ = ["asym_residual", "asym_roots_multistart"]

RES_TOL = 1e-9


def asym_residual(J, w0, q_i, q_f, T):
    """Rotation vector [rad] from the attitude reached at T to q_f (body axes, short way)."""
    q, _ = AsymMotion(J, w0, q_i).eval(float(T))
    e = quat.mul(quat.conj(q[0]), np.asarray(q_f, dtype=np.float64))
    if e[0] < 0:
        e = -e
    return quat.log(e)


def asym_roots_multistart(J, q_i, q_f, T, w_max, n_starts=64, seed=0):
    """All distinct roots found from ``n_starts`` seeded starts: list of dicts
    ``{w0, energy, residual_rad}`` sorted by energy (empty when none converged)."""
    J = np.asarray(J, dtype=np.float64)
    rng = np.random.default_rng(seed)
    roots: list[dict] = []
    for _ in range(n_starts):
        d = rng.normal(size=3)
        x0 = d / np.linalg.norm(d) * w_max * rng.uniform() ** (1.0 / 3.0)
        try:
            sol = least_squares(lambda w: asym_residual(J, w, q_i, q_f, T), x0, method="lm",
                                xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400)
        except (ValueError, FloatingPointError):
            continue
        w = sol.x
        res = float(np.linalg.norm(sol.fun))
        if not np.all(np.isfinite(w)) or res > RES_TOL or np.linalg.norm(w) > w_max:
            continue
        if any(np.linalg.norm(w - r["w0"]) < 1e-7 * max(w_max, 1e-12) + 1e-12 for r in roots):
            continue
        roots.append({"w0": w, "energy": 0.5 * float(np.sum(J * w * w)), "residual_rad": res})
    roots.sort(key=lambda r: r["energy"])
    return roots
