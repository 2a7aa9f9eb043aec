"""Independent double-precision reference of the tracking law (docs/derivations.md §7, eq 4.80-4.81),
written from the formulas to check the C `gs_track_*` functions.

    q_e = q_d* (x) q,  s = sign(q_e0) (+1 at 0),  w_e = w - w_d
    u   = -k_w J w_e - k_q J s q_e,vec          (J = diag of principal inertias)
    u   = clip(clip(u, -u_max, u_max), u_prev - du_max dt, u_prev + du_max dt)

Integral action with anti-windup (track.h; the hold phases and quaternion feedback):

    r    = (k_w - sqrt(max(k_w^2 - 2 k_q, 0))) / 2     (slowest root of the PD loop)
    z_i <- clip(z_i + (s q_e,i + w_e,i / (2 r)) dt, -z_max_i, z_max_i),  z_max_i = i_max / (k_i J_i)
           only while angle < i_zone, the torque is on (not coasting), and, on an axis whose
           previous limited command differed from its request, only if |z_i| shrinks
    u    = u_pd - k_i J z                    (then the limits as above)

Units: rad/s, N m, s; quaternions scalar first, body -> reference frame.
"""

from __future__ import annotations

import numpy as np

from pyharness.reference.quat import conj, mul, normalize


def pd_torque(J, k_w: float, k_q: float, q, w, q_d, w_d) -> tuple[np.ndarray, float, float]:
    """Raw PD torque [N m], |w - w_d| [rad/s], error angle [rad] (0..pi)."""
    J = np.asarray(J, dtype=float)
    qe = mul(conj(normalize(np.asarray(q_d, dtype=float))), normalize(np.asarray(q, dtype=float)))
    s = -1.0 if qe[0] < 0.0 else 1.0
    we = np.asarray(w, dtype=float) - np.asarray(w_d, dtype=float)
    u = -k_w * J * we - k_q * J * s * qe[1:]
    angle = 2.0 * np.arctan2(np.linalg.norm(qe[1:]), abs(qe[0]))
    return u, float(np.linalg.norm(we)), float(angle)


def limit(u_cmd, u_prev, dt: float, u_max: float, du_max: float) -> np.ndarray:
    """Per-axis saturation at u_max, then the torque-rate limit du_max [N m/s] over dt [s]."""
    u = np.clip(np.asarray(u_cmd, dtype=float), -u_max, u_max)
    step = du_max * dt
    p = np.asarray(u_prev, dtype=float)
    return np.clip(u, p - step, p + step)


def short_way_error(q, q_d) -> np.ndarray:
    """s q_e,vec: the vector part of q_d* (x) q with the sign that makes the scalar >= 0."""
    qe = mul(conj(normalize(np.asarray(q_d, dtype=float))), normalize(np.asarray(q, dtype=float)))
    return -qe[1:] if qe[0] < 0.0 else qe[1:]


class ReferenceController:
    """Stateful reference: PD (+ optional integral) + limits + coast hysteresis, one call per cycle."""

    def __init__(self, J, k_w: float, k_q: float, u_max: float, du_max: float,
                 coast_off: float = 0.0, coast_on: float = 0.0, k_i: float = 0.0, i_max: float = 0.0,
                 i_zone: float = 0.0) -> None:
        self.J, self.k_w, self.k_q = np.asarray(J, dtype=float), k_w, k_q
        self.u_max, self.du_max = u_max, du_max
        self.coast_off, self.coast_on = coast_off, coast_on
        self.k_i, self.i_max, self.i_zone = k_i, i_max, i_zone
        self.u_prev = np.zeros(3)
        self.coasting = False
        self.z = np.zeros(3)
        self.limited_prev = np.zeros(3, dtype=bool)

    def reset_integral(self) -> None:
        self.z = np.zeros(3)
        self.limited_prev = np.zeros(3, dtype=bool)

    def step(self, q, w, q_d, w_d, dt: float, coast_allowed: bool = False) -> np.ndarray:
        u, werr, angle = pd_torque(self.J, self.k_w, self.k_q, q, w, q_d, w_d)
        if not coast_allowed or self.coast_off <= 0.0:
            self.coasting = False
        elif self.coasting:
            self.coasting = not (werr > self.coast_on)
        else:
            self.coasting = werr < self.coast_off
        if self.k_i > 0.0:
            if not self.coasting and angle < self.i_zone:
                z_max = self.i_max / (self.k_i * self.J)
                r = 0.5 * (self.k_w - np.sqrt(max(self.k_w**2 - 2.0 * self.k_q, 0.0)))
                c = 0.5 / r if r > 0.0 else 0.0
                we = np.asarray(w, dtype=float) - np.asarray(w_d, dtype=float)
                zn = self.z + (short_way_error(q, q_d) + c * we) * dt
                grow = self.limited_prev & ~(np.abs(zn) < np.abs(self.z))
                self.z = np.where(grow, self.z, np.clip(zn, -z_max, z_max))
            u = u - self.k_i * self.J * self.z
        request = np.zeros(3) if self.coasting else u
        self.u_prev = limit(request, self.u_prev, dt, self.u_max, self.du_max)
        self.limited_prev = self.u_prev != request
        return self.u_prev.copy()


def qf_rate_limited_spin_torque(J, k_w: float, k_q: float, w_lim: float, v: float, q, w, q_f,
                                w_off=(0.0, 0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """Saturation-aware quaternion feedback to the spin state of q_f at v about body x
    (docs/derivations.md §18, §22), before the actuator limits: (raw torque [N m], rate set-point
    [rad/s]), body axes. q is the attitude relative to the frame of q_f (the orbit frame, whose
    rate in body axes is w_off; zero for an inertial target), w the body rate [rad/s].

        p = q_f* (x) q,  t = [p0, p1, 0, 0] / |(p0, p1)|,  q_d = q_f (x) t,  q_e = q_d* (x) q
        a = k_w w_off,yz - k_q q_e,yz                       (transverse: q_e has no x part)
        w_r = w_lim a / max(|a|, k_w w_lim)                 (delta = a / k_w capped at w_lim)
        w_o = [w_off,x, w_r],  w_s = v e_x + w_o            (the rate set-point)
        u = -k_w J (w - w_s) - J (v e_x x w_o) + w_s x J w_s   (the set-point's gyroscopic torque)
    """
    J = np.asarray(J, dtype=float)
    q_f = normalize(np.asarray(q_f, dtype=float))
    q = normalize(np.asarray(q, dtype=float))
    w_off = np.asarray(w_off, dtype=float)
    p = mul(conj(q_f), q)
    n = float(np.hypot(p[0], p[1]))
    t = np.array([p[0] / n, p[1] / n, 0.0, 0.0]) if n > 1e-6 else np.array([1.0, 0.0, 0.0, 0.0])
    qe = mul(conj(mul(q_f, t)), q)
    a = k_w * w_off[1:] - k_q * qe[2:]
    w_r = w_lim * a / max(float(np.linalg.norm(a)), k_w * w_lim)
    w_o = np.array([w_off[0], w_r[0], w_r[1]])
    w_d = np.array([v, 0.0, 0.0])
    w_s = w_d + w_o
    u = -k_w * J * (np.asarray(w, dtype=float) - w_s) - J * np.cross(w_d, w_o) + np.cross(w_s, J * w_s)
    return u, w_s
