"""The least accumulated torque of a rest-to-rest manoeuvre, computed numerically
(docs/derivations.md §11): CasADi + IPOPT multiple shooting, verified by re-integration.

Problem (SI units, body axes, no disturbances): rigid body `J dw/dt = -w x (J w) + N`,
`dq/dt = 1/2 q (x) [0, w]`, from `q_i` at rest to `±q_f` at rest in time `T`, minimising
the accumulated torque IN = integral of |u|_2 dt, with per-axis limits |u_i| <= u_max and
(optionally) |du_i/dt| <= du_max. Two accountings:

- ``body``: u is the total torque on the body, N = u.
- ``motor``: u is the wheel motor torque dh_w/dt of zero-momentum wheels,
  N = -u - w x h_w (the limits apply to the motor torque).

Transcription: multiple shooting on a graded mesh (fine intervals at both ends, where the
burns are, coarse in the middle), RK4 substeps inside each interval; with the rate limit
the torque is a state and its rate the (piecewise-constant) control, without it the torque
is the piecewise-constant control. The non-smooth |u| is smoothed as sqrt(|u|^2 + eps^2)
- eps and eps is driven down by continuation; then the mesh is refined where the torque
changes (burn edges) and the problem re-solved, warm-started. The starting guess is the
torque-free natural motion of the least-|h| exact root for the full T (body accounting)
or the constant-rate eigen-axis rotation (motor accounting), from the independent
reference (`pyharness.reference`).

Verification: the optimal control is re-integrated with scipy's solve_ivp (DOP853, rtol
1e-11) as the continuous-time control it represents (piecewise linear torque with the
rate limit, piecewise constant without), and IN and the final attitude and rate errors
are measured on that trajectory, not on the discretisation.

Optimality: IPOPT converges to a LOCAL optimum. The result says which check was made:
the first-order KKT residuals IPOPT reports at the solution (a multiplier test), and,
from the multipliers of the shooting constraints (the discrete costates), a primer-vector
test of the minimum principle on each interval: the torque must minimise
|u| + p.u over the box |u_i| <= u_max (p the primer, the costate of w through J^-1; body
accounting, the control is the torque) or, with the rate limit, the torque rate must be
bang-bang or singular on the sign of the costate of u. Several natural-motion roots are
tried as starting points and the least IN is kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Sequence

import numpy as np

from pyharness.reference import quat

Accounting = Literal["body", "motor"]

#: Smoothing continuation of |u| (relative to u_max).
EPS_SCHEDULE = (1e-2, 1e-4)
#: Width of the fine mesh at each end [s] and its interval [s].
END_WIDTH_S = 1.5
END_STEP_S = 0.05
#: Coarse interval in the middle [s] (at most; the count is rounded up).
MID_STEP_S = 2.0
#: RK4 substeps per shooting interval.
SUBSTEPS = 2
#: Mesh refinement passes after the first solve.
REFINE_PASSES = 1


@dataclass(frozen=True)
class Manoeuvre:
    """A rest-to-rest manoeuvre and the actuator limits it is flown with."""

    inertia_kgm2: tuple[float, float, float]
    q_i: tuple[float, float, float, float]
    q_f: tuple[float, float, float, float]
    T_s: float
    u_max_Nm: float
    du_max_Nm_s: float | None          # None: no torque-rate limit
    name: str = "custom"


@dataclass
class Optimum:
    """The computed optimum and its verification."""

    manoeuvre: Manoeuvre
    accounting: Accounting
    status: str                         # "ok", or "not_converged" / "verification_failed"
    in_nms: float                       # IN of the re-integrated trajectory (the accounting's torque)
    in_body_nms: float                  # body-torque IN of the same trajectory
    in_motor_nms: float                 # motor-torque IN (zero-momentum wheels) of the same trajectory
    final_angle_error_rad: float        # re-integrated attitude error at T
    final_rate_rad_s: float             # re-integrated |w(T)|
    max_torque_Nm: float                # max_i |u_i| (<= u_max)
    max_torque_rate_Nm_s: float         # max_i |du_i/dt| (<= du_max with the rate limit)
    burn_s: tuple[float, float]         # duration of the first and last burn (|u| > 1e-3 u_max)
    coast_fraction: float               # fraction of T with |u| <= 1e-3 u_max
    intervals: int
    ipopt: dict                         # IPOPT status, iterations, KKT residuals
    primer: dict                        # the minimum-principle test
    start: str                          # the starting guess that won
    t_s: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    u_Nm: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))
    w_rad_s: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))


# ------------------------------------------------------------------ mesh and dynamics


def graded_mesh(T: float, end_step_s: float = END_STEP_S, mid_step_s: float = MID_STEP_S) -> np.ndarray:
    """Node times: fine (end_step_s) over END_WIDTH_S at both ends, coarse (at most
    mid_step_s) between."""
    w = min(END_WIDTH_S, T / 4.0)
    n_end = max(4, int(math.ceil(w / end_step_s)))
    n_mid = max(4, int(math.ceil((T - 2.0 * w) / mid_step_s)))
    a = np.linspace(0.0, w, n_end + 1)
    b = np.linspace(w, T - w, n_mid + 1)
    c = np.linspace(T - w, T, n_end + 1)
    return np.concatenate([a, b[1:], c[1:]])


def refine_mesh(t: np.ndarray, u: np.ndarray, u_max: float) -> np.ndarray:
    """Halve the intervals where the torque changes by more than 2% of u_max (burn edges)
    and their neighbours."""
    du = np.max(np.abs(np.diff(u, axis=0)), axis=1) if u.shape[0] == t.size else np.zeros(t.size - 1)
    mark = du > 0.02 * u_max
    mark = mark | np.roll(mark, 1) | np.roll(mark, -1)
    out = [t[0]]
    for k in range(t.size - 1):
        if mark[k]:
            out.append(0.5 * (t[k] + t[k + 1]))
        out.append(t[k + 1])
    return np.asarray(out)


def _rhs_np(x: np.ndarray, u: np.ndarray, J: np.ndarray, accounting: Accounting) -> np.ndarray:
    q, w = x[0:4], x[4:7]
    dq = 0.5 * quat.mul(q, np.concatenate([[0.0], w]))
    if accounting == "body":
        N = u
        dh = np.zeros(0)
    else:
        h = x[7:10]
        N = -u - np.cross(w, h)
        dh = u
    dw = (N - np.cross(w, J * w)) / J
    return np.concatenate([dq, dw, dh])


# ------------------------------------------------------------------ starting guesses


def _least_momentum_roots(m: Manoeuvre, count: int = 3) -> list[np.ndarray]:
    """Initial rates of the `count` least-|J w0| exact natural-motion roots (axisymmetrised
    body), from the independent reference planner."""
    from pyharness.reference.plan import natural_roots_bruteforce

    J = np.asarray(m.inertia_kgm2, dtype=float)
    J1, Js = float(J[0]), float(0.5 * (J[1] + J[2]))
    angle = float(quat.angle_between(np.asarray(m.q_i), np.asarray(m.q_f)))
    w_max = max(4.0 * (angle + 2.0 * math.pi) / m.T_s * max(1.0, J1 / Js), 1e-4)
    roots = natural_roots_bruteforce(J1, Js, m.q_i, m.q_f, m.T_s, w_max)
    roots.sort(key=lambda r: float(np.linalg.norm(np.array([J1, Js, Js]) * r["w0"])))
    return [r["w0"] for r in roots[:count]]


def _guess_natural(m: Manoeuvre, t: np.ndarray, w0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """States along the natural motion with initial rate w0 (axisymmetrised), rate ramped
    in and out over the end meshes; torque zero."""
    from pyharness.reference.natural import natural_motion

    J = np.asarray(m.inertia_kgm2, dtype=float)
    J1, Js = float(J[0]), float(0.5 * (J[1] + J[2]))
    q, w = natural_motion(J1, Js, w0, t, np.asarray(m.q_i, dtype=float))
    ramp = np.clip(np.minimum(t, m.T_s - t) / 0.5, 0.0, 1.0)[:, None]
    return q, w * ramp


def _guess_eigen(m: Manoeuvre, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Constant-rate eigen-axis rotation (the short way), rate ramped at the ends."""
    Q = quat.mul(quat.conj(np.asarray(m.q_i, dtype=float)), np.asarray(m.q_f, dtype=float))
    if Q[0] < 0.0:
        Q = -Q
    a = quat.log(Q) / m.T_s
    q = quat.mul(np.asarray(m.q_i, dtype=float), quat.exp(t[:, None] * a[None, :]))
    ramp = np.clip(np.minimum(t, m.T_s - t) / 0.5, 0.0, 1.0)[:, None]
    return q, np.broadcast_to(a, (t.size, 3)) * ramp


# ------------------------------------------------------------------ the NLP


def _solve_nlp(m: Manoeuvre, accounting: Accounting, t: np.ndarray, q_g: np.ndarray, w_g: np.ndarray,
               u_g: np.ndarray, h_g: np.ndarray | None, *, max_iter: int = 3000):
    """One IPOPT solve on mesh t, with the continuation on eps inside (SX graph, exact
    Hessian). Returns a dict of arrays and IPOPT's figures."""
    import casadi as ca

    J = np.asarray(m.inertia_kgm2, dtype=float)
    rate = m.du_max_Nm_s is not None
    umax = m.u_max_Nm
    # scales: torque by u_max, rates by the guess's largest rate, wheel momentum by u_max T
    w_sc = max(float(np.max(np.abs(w_g))), 1e-3)
    h_sc = umax * m.T_s
    motor = accounting == "motor"
    nx = 10 if motor else 7
    Jd = ca.DM(J)

    def f(x, u):
        q, w = x[0:4], x[4:7]
        dq = 0.5 * ca.vertcat(-q[1] * w[0] - q[2] * w[1] - q[3] * w[2],
                              q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                              q[0] * w[1] - q[1] * w[2] + q[3] * w[0],
                              q[0] * w[2] + q[1] * w[1] - q[2] * w[0])
        Jw = Jd * w
        if not motor:
            return ca.vertcat(dq, (u - ca.cross(w, Jw)) / Jd)
        hw = x[7:10]
        return ca.vertcat(dq, (-u - ca.cross(w, hw) - ca.cross(w, Jw)) / Jd, u)

    N = t.size - 1
    h = np.diff(t)
    nu = N + 1 if rate else N
    # one shooting interval as an SX function, mapped over the mesh (fast derivatives)
    xs = ca.SX.sym("x", nx)
    ua_s = ca.SX.sym("ua", 3)       # scaled torque at the interval start
    ub_s = ca.SX.sym("ub", 3)       # scaled torque at its end (= ua without the rate limit)
    hs = ca.SX.sym("h")
    sc = ca.DM(np.concatenate([np.ones(4), np.full(3, w_sc), np.full(3, h_sc)])[:nx])
    x = xs * sc
    hsub = hs / SUBSTEPS
    slope = (ub_s - ua_s) * umax / hs
    for j in range(SUBSTEPS):
        ta = j * hsub
        u_a = ua_s * umax + slope * ta
        u_m = ua_s * umax + slope * (ta + 0.5 * hsub)
        u_b = ua_s * umax + slope * (ta + hsub)
        k1 = f(x, u_a)
        k2 = f(x + 0.5 * hsub * k1, u_m)
        k3 = f(x + 0.5 * hsub * k2, u_m)
        k4 = f(x + hsub * k3, u_b)
        x = x + hsub / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    F = ca.Function("interval", [xs, ua_s, ub_s, hs], [x / sc]).map(N, "serial")
    es = ca.SX.sym("eps")
    vs = ca.SX.sym("v", 3)
    Nrm = ca.Function("norm", [vs, es], [ca.sqrt(ca.sumsqr(vs) + es ** 2) - es]).map(nu, "serial")
    Xs = ca.MX.sym("X", nx, N + 1)
    Us = ca.MX.sym("U", 3, nu)
    eps = ca.MX.sym("eps")
    hrow = ca.DM(h).T
    if rate:
        Xe = F(Xs[:, :N], Us[:, :N], Us[:, 1:], hrow)
        n = Nrm(Us, eps)
        cost = ca.sum2(0.5 * hrow * (n[:, :N] + n[:, 1:]))
        dU = Us[:, 1:] - Us[:, :N]
        lim = np.tile(m.du_max_Nm_s * h / umax, (3, 1))
        g_all = ca.vertcat(ca.vec(Xe - Xs[:, 1:]), ca.vec(dU))
        lbg = [np.zeros(nx * N), (-lim).T.ravel()]
        ubg = [np.zeros(nx * N), lim.T.ravel()]
    else:
        Xe = F(Xs[:, :N], Us, Us, hrow)
        cost = ca.sum2(hrow * Nrm(Us, eps))
        g_all = ca.vec(Xe - Xs[:, 1:])
        lbg = [np.zeros(nx * N)]
        ubg = [np.zeros(nx * N)]
    g = [g_all]
    scale = np.asarray(sc).ravel()
    qf = np.asarray(m.q_f, dtype=float)
    if float(np.dot(q_g[-1], qf)) < 0.0:
        qf = -qf
    # bounds on the variables: the boundary conditions and the torque box
    lbx = -np.inf * np.ones((nx, N + 1)); ubx = np.inf * np.ones((nx, N + 1))
    lbx[0:4, 0] = ubx[0:4, 0] = np.asarray(m.q_i, dtype=float)
    lbx[4:7, 0] = ubx[4:7, 0] = 0.0
    lbx[0:4, N] = ubx[0:4, N] = qf
    lbx[4:7, N] = ubx[4:7, N] = 0.0
    if motor:
        lbx[7:10, 0] = ubx[7:10, 0] = 0.0
    lbu = -np.ones((3, nu)); ubu = np.ones((3, nu))
    if rate:
        lbu[:, 0] = ubu[:, 0] = 0.0
        lbu[:, N] = ubu[:, N] = 0.0
    z = ca.veccat(Xs, Us)
    nlp = {"x": z, "f": cost / m.T_s, "g": g_all, "p": eps}
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.max_iter": max_iter,
            "ipopt.tol": 1e-10, "ipopt.acceptable_tol": 1e-8, "ipopt.sb": "yes",
            "ipopt.mu_strategy": "adaptive"}
    solver = ca.nlpsol("optimum", "ipopt", nlp, opts)
    x0 = np.zeros((nx, N + 1))
    x0[0:4] = q_g.T
    x0[4:7] = (w_g / w_sc).T
    if motor:
        x0[7:10] = ((h_g if h_g is not None else np.zeros((N + 1, 3))) / h_sc).T
    u0g = (u_g / umax).T if u_g is not None else np.zeros((3, nu))
    # CasADi's veccat is column-major
    z0 = np.concatenate([x0.T.ravel(), u0g.T.ravel()])
    lbz = np.concatenate([lbx.T.ravel(), lbu.T.ravel()])
    ubz = np.concatenate([ubx.T.ravel(), ubu.T.ravel()])
    lam_g0 = None
    res = None
    for e in EPS_SCHEDULE:
        args = dict(x0=z0, lbx=lbz, ubx=ubz, lbg=np.concatenate(lbg), ubg=np.concatenate(ubg), p=e)
        if lam_g0 is not None:
            args["lam_g0"] = lam_g0
        res = solver(**args)
        z0 = np.asarray(res["x"]).ravel()
        lam_g0 = res["lam_g"]
    stats = solver.stats()
    zv = np.asarray(res["x"]).ravel()
    xv = zv[: nx * (N + 1)].reshape(N + 1, nx).T * scale[:, None]
    uv = zv[nx * (N + 1):].reshape(nu, 3) * umax
    out = dict(t=t, q=xv[0:4].T, w=xv[4:7].T, u=uv, ok=bool(stats.get("success", False)),
               ipopt_status=str(stats.get("return_status", "")), iterations=int(stats.get("iter_count", -1)),
               lam=np.asarray(res["lam_g"]).ravel(), nx=nx, rate=rate, w_sc=w_sc, h_sc=h_sc, scale=scale)
    if motor:
        out["h"] = xv[7:10].T
    it = stats.get("iterations", {})
    out["kkt"] = ({"inf_pr": float(it["inf_pr"][-1]), "inf_du": float(it["inf_du"][-1])} if it else {})
    return out


# ------------------------------------------------------------------ verification


def _control(t: np.ndarray, u: np.ndarray, rate: bool):
    """The continuous control the solution represents: piecewise linear between nodes
    (rate limit) or piecewise constant per interval."""
    if rate:
        def fn(s):
            return np.array([np.interp(s, t, u[:, i]) for i in range(3)])
    else:
        def fn(s):
            k = int(np.clip(np.searchsorted(t, s, side="right") - 1, 0, u.shape[0] - 1))
            return u[k]
    return fn


def reintegrate(m: Manoeuvre, accounting: Accounting, t: np.ndarray, u: np.ndarray, rate: bool) -> dict:
    """Integrate the control with solve_ivp interval by interval (DOP853, rtol 1e-11) and
    measure IN (both accountings), the final errors and the limits actually used."""
    from scipy.integrate import solve_ivp

    J = np.asarray(m.inertia_kgm2, dtype=float)
    ctrl = _control(t, u, rate)
    nx = 7 if accounting == "body" else 10
    x = np.zeros(nx)
    x[0:4] = m.q_i
    in_acc = 0.0
    in_body = 0.0
    in_motor = 0.0
    # accumulate the two norms as extra states
    def rhs(s, y):
        xx = y[:nx]
        uu = ctrl(s)
        dx = _rhs_np(xx, uu, J, accounting)
        if accounting == "body":
            nb = np.linalg.norm(uu)
            # motor torque of zero-momentum wheels producing body torque u: tau = -u - w x h_w,
            # h_w = -J w (total momentum zero from rest)
            w = xx[4:7]
            tau = -uu + np.cross(w, J * w)
            nm = np.linalg.norm(tau)
        else:
            w, hw = xx[4:7], xx[7:10]
            nb = np.linalg.norm(-uu - np.cross(w, hw))
            nm = np.linalg.norm(uu)
        return np.concatenate([dx, [nb, nm]])

    y = np.concatenate([x, [0.0, 0.0]])
    for k in range(t.size - 1):
        r = solve_ivp(rhs, (t[k], t[k + 1]), y, method="DOP853", rtol=1e-11, atol=1e-14)
        y = r.y[:, -1]
    q_T = y[0:4] / np.linalg.norm(y[0:4])
    in_body, in_motor = float(y[nx]), float(y[nx + 1])
    in_acc = in_body if accounting == "body" else in_motor
    err = float(quat.angle_between(q_T, np.asarray(m.q_f, dtype=float)))
    if rate:
        du = np.max(np.abs(np.diff(u, axis=0)) / np.diff(t)[:, None]) if t.size > 1 else 0.0
    else:
        du = float("inf") if np.any(np.abs(np.diff(u, axis=0)) > 0) else 0.0
    return dict(in_nms=in_acc, in_body_nms=in_body, in_motor_nms=in_motor, angle_error_rad=err,
                rate_rad_s=float(np.linalg.norm(y[4:7])), max_torque_Nm=float(np.max(np.abs(u))),
                max_torque_rate_Nm_s=float(du))


# ------------------------------------------------------------------ optimality test


def primer_test(m: Manoeuvre, sol: dict, accounting: Accounting) -> dict:
    """Minimum-principle test from the shooting multipliers (body accounting, no rate
    limit): on each interval the torque must minimise |u| + p.u over the box, with p the
    primer J^-1-weighted costate of w. Reports the largest relative gap between the
    Hamiltonian of the solution's torque and the box minimum, over all intervals.

    With the rate limit or the motor accounting the test reported is the KKT residual of
    IPOPT only (say so)."""
    if accounting != "body" or sol["rate"]:
        return {"test": "ipopt_kkt", "note": "first-order KKT residuals at the solution (multiplier test)",
                **sol["kkt"]}
    from scipy.optimize import minimize

    t, u, lam = sol["t"], sol["u"], sol["lam"]
    N = t.size - 1
    h = np.diff(t)
    J = np.asarray(m.inertia_kgm2, dtype=float)
    nx = sol["nx"]
    lam_c = lam[: N * nx].reshape(N, nx)
    # IPOPT's Lagrangian is f + lam.g with f = sum h_k |v_k| / T (v = u / u_max) and
    # g_k = x_e(x_k, v_k) / scale - x_{k+1}; to first order d(w_e / w_sc)/dv_k = h_k u_max / (J w_sc),
    # so on interval k the torque must minimise |v| + p_k.v with the primer
    # p_k = T u_max lam_w,k / (J w_sc).
    p = lam_c[:, 4:7] * (m.T_s * m.u_max_Nm / sol["w_sc"]) / J[None, :]
    gap = 0.0
    worst = 0.0
    umax = m.u_max_Nm
    for k in range(N):
        uk = u[k]
        Hs = np.linalg.norm(uk) / umax + p[k] @ uk / umax
        # the box minimum of the convex |v| + p.v over v = u/umax in [-1, 1]^3: 0 at v = 0
        # when |p| <= 1, else on the box; L-BFGS-B from the clipped -p direction
        pk = p[k]
        res = minimize(lambda v: np.sqrt(v @ v + 1e-24) + pk @ v, np.clip(-2.0 * pk, -1.0, 1.0),
                       method="L-BFGS-B", bounds=[(-1.0, 1.0)] * 3)
        Hmin = min(0.0, float(res.fun))
        g = Hs - Hmin
        if g > gap:
            gap, worst = g, t[k]
    return {"test": "primer", "note": "minimum principle on every interval from the shooting multipliers",
            "max_hamiltonian_gap": float(gap), "at_t_s": float(worst),
            "max_primer_norm_on_coast": float(np.max(np.linalg.norm(p[np.linalg.norm(u, axis=1) < 1e-3 * umax],
                                                                    axis=1), initial=0.0)),
            **sol["kkt"]}


# ------------------------------------------------------------------ driver


def solve(m: Manoeuvre, accounting: Accounting = "body", *, starts: int = 2, end_step_s: float = END_STEP_S,
          mid_step_s: float = MID_STEP_S, refine_passes: int = REFINE_PASSES) -> Optimum:
    """The least-IN rest-to-rest manoeuvre (a local optimum, the best of `starts` starts).
    The mesh arguments trade accuracy for time (the defaults reproduce docs/derivations.md
    §11 to 0.2%)."""
    if m.T_s <= 0 or m.u_max_Nm <= 0 or (m.du_max_Nm_s is not None and m.du_max_Nm_s <= 0):
        raise ValueError("need T > 0, u_max > 0 and du_max > 0 (or None)")
    rate = m.du_max_Nm_s is not None
    t0 = graded_mesh(m.T_s, end_step_s, mid_step_s)
    guesses: list[tuple[str, np.ndarray, np.ndarray]] = []
    if accounting == "body":
        for i, w0 in enumerate(_least_momentum_roots(m, starts)):
            q, w = _guess_natural(m, t0, w0)
            guesses.append((f"natural root {i} (least |h| first)", q, w))
    q, w = _guess_eigen(m, t0)
    guesses.append(("eigen-axis", q, w))
    if accounting == "motor":
        guesses = guesses[-1:] + guesses[:-1]
    best = None
    for label, q, w in guesses[: max(starts, 1)]:
        J = np.asarray(m.inertia_kgm2, dtype=float)
        nu = t0.size if rate else t0.size - 1
        h_g = -(J * w) if accounting == "motor" else None
        sol = _solve_nlp(m, accounting, t0, q, w, np.zeros((nu, 3)), h_g)
        t = t0
        for _ in range(refine_passes):
            t_new = refine_mesh(t, sol["u"] if rate else np.vstack([sol["u"], sol["u"][-1]]), m.u_max_Nm)
            if t_new.size == t.size:
                break
            qn = np.stack([np.interp(t_new, t, sol["q"][:, i]) for i in range(4)], axis=1)
            qn /= np.linalg.norm(qn, axis=1, keepdims=True)
            wn = np.stack([np.interp(t_new, t, sol["w"][:, i]) for i in range(3)], axis=1)
            if rate:
                un = np.stack([np.interp(t_new, t, sol["u"][:, i]) for i in range(3)], axis=1)
            else:
                idx = np.clip(np.searchsorted(t, t_new[:-1], side="right") - 1, 0, t.size - 2)
                un = sol["u"][idx]
            hn = (np.stack([np.interp(t_new, t, sol["h"][:, i]) for i in range(3)], axis=1)
                  if accounting == "motor" else None)
            sol = _solve_nlp(m, accounting, t_new, qn, wn, un, hn)
            t = t_new
        ver = reintegrate(m, accounting, sol["t"], sol["u"], rate)
        if best is None or (sol["ok"] and ver["in_nms"] < best[1]["in_nms"]) or (not best[0]["ok"] and sol["ok"]):
            best = (sol, ver, label)
    sol, ver, label = best
    u = sol["u"]
    tt = sol["t"]
    un = np.linalg.norm(u, axis=1)
    active = un > 1e-3 * m.u_max_Nm
    if rate:      # torque at the nodes: a node is coasting when its torque is ~0
        weights = np.gradient(tt)
        times = tt
    else:         # torque per interval
        weights = np.diff(tt)
        times = tt[:-1]
    coast = float(np.sum(weights[~active]) / m.T_s)
    idle = np.where(~active[1:-1])[0] + 1
    if idle.size:
        first = float(times[idle[0]] - tt[0])
        last = float(tt[-1] - (times[idle[-1]] + (0.0 if rate else weights[idle[-1]])))
    else:
        first = last = float(m.T_s)
    verified = ver["angle_error_rad"] <= 1e-6 and ver["rate_rad_s"] <= 1e-6
    status = "ok" if (sol["ok"] and verified) else ("verification_failed" if sol["ok"] else "not_converged")
    return Optimum(
        manoeuvre=m, accounting=accounting, status=status, in_nms=ver["in_nms"], in_body_nms=ver["in_body_nms"],
        in_motor_nms=ver["in_motor_nms"], final_angle_error_rad=ver["angle_error_rad"],
        final_rate_rad_s=ver["rate_rad_s"], max_torque_Nm=ver["max_torque_Nm"],
        max_torque_rate_Nm_s=ver["max_torque_rate_Nm_s"], burn_s=(first, last), coast_fraction=coast,
        intervals=int(tt.size - 1),
        ipopt={"return_status": sol["ipopt_status"], "success": sol["ok"], "iterations": sol["iterations"],
               **sol["kkt"]},
        primer=primer_test(m, sol, accounting), start=label, t_s=tt, u_Nm=u, w_rad_s=sol["w"])


def manoeuvre_for_case(name: str, *, rate_limit: bool = True, T_s: float | None = None) -> Manoeuvre:
    """A thesis case (NM-A...) flown by its vehicle's wheels, rest to rest."""
    from pyharness.closed_loop import scenario
    from pyharness.vehicles import load_vehicle

    sc = scenario(name, T_s)
    v = load_vehicle(sc.vehicle)
    return manoeuvre_for(v, sc.q0, sc.qf, sc.T_s, rate_limit=rate_limit, name=name)


def manoeuvre_for(vehicle, q0: Sequence[float], qf: Sequence[float], T_s: float, *, rate_limit: bool = True,
                  name: str = "custom") -> Manoeuvre:
    """A manoeuvre of a vehicle with reaction wheels (its torque and rate limits)."""
    w = vehicle.wheels
    if w is None:
        raise ValueError(f"vehicle {vehicle.name} has no reaction wheels")
    J = np.diag(vehicle.inertia_kgm2)
    q0 = np.asarray(q0, dtype=float) / np.linalg.norm(q0)
    qf = np.asarray(qf, dtype=float) / np.linalg.norm(qf)
    return Manoeuvre(tuple(float(x) for x in J), tuple(float(x) for x in q0), tuple(float(x) for x in qf),
                     float(T_s), float(w.max_torque_Nm), float(w.torque_rate_limit_Nm_s) if rate_limit else None,
                     name)
