"""Gains for a vehicle, not for a case (issue 11): a design rule from the vehicle, its
actuators and the manoeuvre, with per-vehicle parameters from a robust tuning.

Small-angle model of one axis under the tracking law (track.h, docs/derivations.md §7), theta the
error angle (q_e,vec = theta / 2), K = k J:

    theta'' + k_w theta' + (k_q / 2) theta = d / J        (PD: natural frequency w_n,
                                                            damping zeta: k_q = 2 w_n^2,
                                                            k_w = 2 zeta w_n)

Design rule (`design`):

- Quaternion feedback: the loop must settle the whole manoeuvre inside T, so its bandwidth
  scales with 1/T: w_qf = c_T / min(T, T_cap) (a long manoeuvre keeps the bandwidth of
  T_cap, which the disturbance rejection needs), zeta_qf (the thesis's NM-A gains are w_n = 0.105 rad/s,
  zeta = 1.0 at T = 120 s, c_T = 12.6). Two caps: the torque authority, w_qf^2 theta_sat / 2
  <= a = u_max / J_max (the response stays linear up to an error angle theta_sat instead of
  saturating into a long coast), and the control period, w dt <= 0.2.
- Hold phase (natural motion): the hold loop must settle the tracking residual inside tau:
  w_hold = c_tau / tau, zeta_hold, capped by w dt <= 0.2. The same gains track the
  reference on [0, T - tau).
- Integral action (track.h): k_i = c_i 2 w^3 (an integrator root near c_i w in the
  linearised loop), bounded by i_max = f_i u_max, active inside i_zone.
- Planning bound w_max = min(0.2, h_max / J_max) (the wheel momentum).
- Slow, torque-poor vehicles (the solar sails, issue 14; `theta_sat_track_rad` > 0): both
  loops are also capped so that they stay linear up to an error angle theta_sat, by the
  torque, J w^2 theta_sat / 2 <= u_max (as for quaternion feedback), and by the torque rate, J w^3 theta_sat <= du_max (sail
  B's actuator is rate-limited, 1 N m/s: above that bandwidth the rate limit turns the PD
  loop into a limit cycle); and the hold time is tau = max(tau, min(max(tau_frac T, tau_min), T/2)), the time the
  vehicle needs to leave the reference's transverse rate zeta (a constant of the spin
  family, J zeta of momentum) for the final pure spin. A manoeuvre ending in a pure spin
  fixed in the orbit frame (`theta_hold_rad` > 0) needs the hold stiff enough to make the
  precession torque d = |w_oi| J_1 v from an error below theta_hold: w^2 >= d / (J_t theta_hold).
  Spin repointing on these vehicles also feeds the planned reference's own torque forward in
  TRACK (`ff_ref` = 1, docs/derivations.md §23): their capped PD loop would make it from a lag
  theta = 2 |N| / (J_t k_q) that the spin end then pays as a rate step.

The dimensionless parameters (c_T, zeta_qf, c_tau, zeta_hold, c_i, i_zone, f_i) are chosen
per vehicle and controller by `python -m pyharness.gain_design --vehicle V` over a seeded
distribution of manoeuvres (random q0, qf; T in [60, 600] s; full environment), to the
largest in-spec fraction and then the least median IN, and stored in
pyharness/data/vehicle_gains.json. `closed_loop.run` uses them by default for any
manoeuvre. The per-case gains of pyharness/data/tuned_gains.json are kept only to
reproduce the thesis's tables, where the thesis tuned per case.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from dataclasses import asdict, dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

OUT = Path(__file__).resolve().parent / "data" / "vehicle_gains.json"
#: largest w dt of a design (10 samples per radian of the fastest closed-loop mode)
W_DT_MAX = 0.2


@dataclass(frozen=True)
class DesignParams:
    c_T: float = 16.0          # QF bandwidth x T [rad]
    T_qf_cap_s: float = 150.0  # QF bandwidth no lower than c_T / T_qf_cap_s (disturbance rejection)
    theta_sat_rad: float = 0.5  # QF stays linear (unsaturated) up to this error angle
    zeta_qf: float = 1.0
    c_tau: float = 18.0        # hold bandwidth x tau [rad]
    zeta_hold: float = 1.3
    c_i: float = 8.0           # integrator gain k_i = c_i 2 w^3
    c_i_hold: float = 0.0      # integrator of the hold phase (natural motion), same form
    i_zone_rad: float = 0.03
    f_i: float = 0.02          # i_max = f_i u_max
    # slow, torque-poor vehicles (the sails, issue 14); 0 keeps the rule above unchanged
    theta_sat_track_rad: float = 0.0  # track/hold loop linear up to this error: torque and torque-rate caps
    tau_frac: float = 0.0      # hold time tau = max(tau, tau_frac T, tau_min_s): time to leave the reference for the end state
    tau_min_s: float = 0.0
    theta_hold_rad: float = 0.0  # spin end: the hold keeps the precession torque's offset below this angle


def qf_spin_gains(vehicle, k_w: float, k_q: float, spin_v: float, t_qf_s: float,
                  theta_lin_rad: float) -> tuple[float, float]:
    """Quaternion-feedback gains (k_w, k_q) for a manoeuvre ending in a pure spin at spin_v
    about body x (docs/derivations.md §18), from the rest-to-rest design (k_w, k_q).

    The spin momentum H = J1 v makes the transverse loop gyroscopic. Small swing, body axes,
    theta = theta2 + i theta3 the swing error, the set-point turning at v with the body,
    sigma = (J1 - J_t) v / J_t: the PD law u = -J (k_w (w - v e_x) + k_q q_e) gives

        s^2 + (k_w + i (v - sigma)) s + (v sigma + k_q / 2 + i v k_w) = 0,

    whose slow (precession) root decays at about (J_t k_q / 2)(J_t k_w) / ((J_t k_w)^2 + H^2):
    slower than the rest-to-rest loop once H exceeds J_t k_w, fastest for J_t k_w = H. The
    rule: damping k_w >= H / J_t, and the stiffness k_q raised (never lowered) until the
    slow root decays at alpha = ln(pi / theta_lin) / t_qf, i.e. a swing of up to pi is inside
    the hold's linear range theta_lin by the end of the quaternion-feedback phase t_qf
    (T - tau). The slow root's decay rises with k_q only towards k_w / 2, so the damping is
    also at least 6 alpha (which keeps the k_q it needs near 12 alpha^2 instead of growing
    without bound as alpha nears k_w / 2). Roots by numpy, k_q by bisection."""
    J = np.sort(np.linalg.eigvalsh(np.asarray(vehicle.inertia_kgm2, dtype=float)))
    J1 = float(np.asarray(vehicle.inertia_kgm2, dtype=float)[0, 0])
    J_t = float(np.mean([x for x in J if abs(x - J1) > 1e-12 * J1] or [J1]))
    H = J1 * spin_v
    sigma = (J1 - J_t) * spin_v / J_t
    alpha = math.log(math.pi / theta_lin_rad) / max(t_qf_s, 1e-3)
    k_w = max(k_w, H / J_t, 6.0 * alpha)
    alpha = min(alpha, 0.45 * k_w)

    def decay(kq: float) -> float:
        r = np.roots([1.0, k_w + 1j * (spin_v - sigma), spin_v * sigma + kq / 2.0 + 1j * spin_v * k_w])
        return float(-np.max(r.real))

    if decay(k_q) >= alpha:
        return k_w, k_q
    lo, hi = k_q, max(k_q, 1e-12)
    while decay(hi) < alpha and hi < 1e6:
        hi *= 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if decay(mid) < alpha else (lo, mid)
    return k_w, hi


#: saturation-aware quaternion feedback (docs/derivations.md §22): the commanded rate covers
#: the swing this many times over the quaternion-feedback phase (the approach's linear tail)
QF_RATE_SWING_MARGIN = 1.5


def qf_rate_limit(vehicle, spin_v: float, t_qf_s: float, swing_rad: float | None = None,
                  hold_rate_rad_s: float = 0.0, theta_lin_rad: float = 0.0) -> float:
    """gs_fsw_cfg_t.w_lim_qf [rad/s] of quaternion feedback to a pure spin at spin_v about body
    x (docs/derivations.md §22), from the vehicle and the manoeuvre, never from a case.

    Turning the spin momentum H = J1 v at an inertial rate w takes the transverse torque H w,
    which turns with the body at v: against the per-axis bound u_max the largest mean torque
    along a fixed direction is (4 / pi) u_max (the box-saturated torque, u_max (|cos| + |sin|)
    averaged over a turn), so the authority is w_auth = (4 / pi) u_max / H. Holding body x on
    its target direction a, fixed in the orbit frame, takes the frame's precession rate
    w_hold = |w_oi x a| (`hold_rate_rad_s`, 0 for an inertial target); the swing (start to
    target direction of body x, pi when not given; at least the hold's linear range
    theta_lin_rad, the cone a disturbance may open when there is nothing to repoint) in the
    quaternion-feedback phase t_qf_s (T - tau) takes swing / t_qf_s more. The bound is

        w_lim = min(w_auth, w_hold + QF_RATE_SWING_MARGIN max(swing, theta_lin) / t_qf_s):

    no faster than needed (the torque, and the IN, grow with it), never beyond what the
    actuator turns. 0 (the linear law) without a spin."""
    if not spin_v or spin_v <= 0.0:
        return 0.0
    u_max = actuator_limits(vehicle)[0]
    J1 = float(np.asarray(vehicle.inertia_kgm2, dtype=float)[0, 0])
    w_auth = (4.0 / math.pi) * u_max / (J1 * spin_v)
    sw = max(math.pi if swing_rad is None else float(swing_rad), float(theta_lin_rad))
    w_need = float(hold_rate_rad_s) + QF_RATE_SWING_MARGIN * sw / max(t_qf_s, 1e-3)
    return float(min(w_auth, w_need, 10.0))


def actuator_limits(vehicle) -> tuple[float, float, float]:
    w = vehicle.wheels
    if w is not None:
        return w.max_torque_Nm, w.torque_rate_limit_Nm_s, w.max_momentum_Nms
    act = vehicle.torque_actuator
    return (act.max_torque_Nm if act.max_torque_Nm is not None else 1e3), act.torque_rate_limit_Nm_s, 1e12


def orbit_rate(vehicle) -> float:
    """Mean motion [rad/s] of the vehicle's default circular orbit (the RTN frame's rate)."""
    from pyharness.environment.constants import EARTH_EQUATORIAL_RADIUS_M, MU_EARTH_M3_S2, MU_SUN_M3_S2
    if vehicle.central_body == "earth":
        r = EARTH_EQUATORIAL_RADIUS_M + float(vehicle.default_altitude_m or 0.0)
        return math.sqrt(MU_EARTH_M3_S2 / r ** 3)
    return math.sqrt(MU_SUN_M3_S2 / float(vehicle.default_radius_m) ** 3)


def srp_torque_bound(vehicle) -> float:
    """Largest SRP torque [N m] of an ideal sail: |r_cp| m a_c (au / r)^2 (eqs 5.5-5.8, the
    force along the normal at normal incidence; r the default heliocentric radius, 1 au for a
    geocentric sail); 0 for a vehicle of the faces model."""
    if vehicle.srp_model != "ideal_sail":
        return 0.0
    au = 1.495978707e11
    r = float(vehicle.default_radius_m) if vehicle.central_body == "sun" else au
    f = vehicle.mass_kg * vehicle.sail_characteristic_acceleration_m_s2 * (au / r) ** 2
    return float(np.linalg.norm(vehicle.cop_offset_B_m)) * f


@dataclass(frozen=True)
class NilSwingGains:
    """The nil-swing rule's TRACK (or QF) phase gains and what they promise
    (`nil_swing_gains`, docs/derivations.md §19)."""
    k_w: float             # rate gain [1/s]
    k_q: float             # attitude gain [1/s^2]
    cone_peak_rad: float   # predicted peak cone 2 |theta_ss| of the disturbance with these gains
    capped: bool           # the stiffness the cone bound needs exceeds the track loop's (w_track^2):
    #                        the bound theta_lin is then not promised and `design` does not soften


def nil_swing_gains(vehicle, p: DesignParams, w_track: float, spin_v: float,
                    t_track_s: float) -> NilSwingGains | None:
    """Gains of the phase before the spin end (spin repointing's TRACK, quaternion feedback's
    QF) of a manoeuvre whose swing of body x is inside the hold's linear range theta_lin
    (docs/derivations.md §19). Nothing is to be repointed; what the loop meets is the
    disturbance, constant in body axes (a sail's SRP torque d, at most `srp_torque_bound`).
    Small swing theta about the spinning set-point (§18's model, g = v^2 (J1 - J_t) / J_t):
    the steady offset is

        theta_ss = (d / J_t) / (g + k_q / 2 + i v k_w),

    and the loop supplies the fraction |k_q / 2 + i v k_w| / |g + k_q / 2 + i v k_w| of d; the
    gyroscopic torque w x J w = v^2 (J1 - J_t) theta of the coning body carries the rest. The
    softest loop whose cone stays inside theta_lin (an undamped start from the pure spin peaks at
    2 |theta_ss|): k_q / 2 = max(0, 2 d / (J_t theta_lin) - g), and little damping, k_w = 4 /
    t_track (the nutation decays by e^-2 over the phase t_track = T - tau; the end hold damps
    the rest): the damping term is in quadrature with g and only adds torque.

    Never stiffer than the track loop (w_track): when the bound needs k_q / 2 > w_track^2 the
    gains are capped there, `capped` is True and `cone_peak_rad` (2 |theta_ss| with the capped
    gains) exceeds theta_lin: the cone bound is not promised, and `design` then keeps the track
    loop's own gains (the phase is flown as a repointing). None without a disturbance bound,
    a linear range or a spin."""
    d = srp_torque_bound(vehicle)
    th = p.theta_sat_track_rad
    if d <= 0.0 or th <= 0.0 or not spin_v:
        return None
    inertia = np.asarray(vehicle.inertia_kgm2, dtype=float)
    J1 = float(inertia[0, 0])
    J = np.linalg.eigvalsh(inertia)
    J_t = float(np.mean([x for x in J if abs(x - J1) > 1e-12 * J1] or [J1]))
    g = spin_v ** 2 * (J1 - J_t) / J_t
    need = max(0.0, 2.0 * d / (J_t * th) - g)
    half_kq = min(need, w_track ** 2)
    k_w = min(4.0 / max(t_track_s, 1e-3), 2.0 * p.zeta_hold * w_track)
    peak = 2.0 * (d / J_t) / abs(g + half_kq + 1j * spin_v * k_w) if (g + half_kq) > 0.0 or k_w > 0.0 else math.inf
    return NilSwingGains(k_w=k_w, k_q=2.0 * half_kq, cone_peak_rad=float(peak), capped=need > w_track ** 2)


def _soft_track_optimal(vehicle, spin_v: float, spin_optimal: bool) -> bool:
    """The sail family's optimal execution takes the nil-swing TRACK gains (docs/derivations.md
    §24) when what its TRACK loop meets is the disturbance: its bound exceeds the precession
    torque |w_oi| J_1 v of the spin momentum carried with the orbit frame, the feed-forward that
    runs the reference near the actuator limit (sail A: 9.3e-4 against 0.035-0.094 N m, the
    stiff loop kept; sail B: 0.85 against 6.7e-3 N m)."""
    if not spin_optimal or not spin_v:
        return False
    J1 = float(np.asarray(vehicle.inertia_kgm2, dtype=float)[0, 0])
    return srp_torque_bound(vehicle) > orbit_rate(vehicle) * J1 * abs(spin_v)


def spin_execution(p: DesignParams, controller: str, axis_target: bool, end: str) -> str:
    """The designed execution (gs_fsw_cmd_t.execution) of a manoeuvre: "optimal" for spin
    repointing with the axis target ending in the spin (the sail family) on a bandwidth-capped
    vehicle (`theta_sat_track_rad` > 0: the sails, as `ff_ref`), whose reference then starts
    and ends without a rate step (burns, docs/derivations.md §24; the flight module flies the
    tau execution when the burns do not fit); "tau" otherwise (natural motion's optimal
    execution, §15, stays a choice of the caller)."""
    if controller == "spin" and axis_target and end == "spin" and p.theta_sat_track_rad > 0.0:
        return "optimal"
    return "tau"


def design(vehicle, T_s: float, tau_s: float, dt_s: float, p: DesignParams,
           spin_v: float | None = None, qf_end_spin: bool = False,
           swing_rad: float | None = None, hold_rate_rad_s: float = 0.0,
           spin_optimal: bool = False) -> dict[str, float]:
    """gs_fsw_cfg_t gain fields for `vehicle` and a manoeuvre of T_s with hold tau_s
    (`spin_v`: the manoeuvre ends in a pure spin at that rate, relative to the orbit frame;
    `qf_end_spin`: the quaternion feedback ends in that spin, its gains by `qf_spin_gains`;
    `swing_rad`: the manoeuvre's swing of body x, the angle between body x at the start and
    its target direction: at most the hold's linear range theta_sat_track_rad, the phase before
    the spin end takes `nil_swing_gains` (docs/derivations.md §19), for both controllers that
    end in the spin: spin repointing's TRACK phase (k_w_ref, k_q_ref) and quaternion feedback's
    QF phase (k_w_qf, k_q_qf, in place of `qf_spin_gains`: like for like, both know q0 and
    q_f, and with the rate limit off, w_lim_qf = 0: the same linear law as spin repointing's);
    not when the rule's stiffness is capped (`NilSwingGains.capped`). Otherwise, with
    `qf_end_spin`, the swing and `hold_rate_rad_s`, the orbit frame's precession rate of the
    target direction, size the saturation-aware quaternion feedback's w_lim_qf
    (`qf_rate_limit`, §22). `spin_optimal`: spin repointing flies the sail family's optimal
    execution (§24: no rate steps, the whole reference torque fed forward), so its TRACK loop
    needs no stiffness for lag and takes `nil_swing_gains` whatever the swing when the loop's
    load is the disturbance (`_soft_track_optimal`; the rule applies: a disturbance bound and a
    linear range, not capped)."""
    u_max, _du_max, h_max = actuator_limits(vehicle)
    J_max = float(np.max(np.linalg.eigvalsh(np.asarray(vehicle.inertia_kgm2, dtype=float))))
    a = u_max / J_max
    w_cap = W_DT_MAX / dt_s
    w_qf = min(p.c_T / min(T_s, p.T_qf_cap_s), math.sqrt(2.0 * a / p.theta_sat_rad), w_cap)
    if p.tau_frac > 0.0:   # at most half the manoeuvre (a short custom manoeuvre keeps a reference)
        tau_s = max(tau_s, min(max(p.tau_frac * T_s, p.tau_min_s), 0.5 * T_s))
    w_h = min(p.c_tau / max(tau_s, 1e-3), w_cap)
    if p.theta_sat_track_rad > 0.0:
        # the loop stays linear for an error angle theta_sat: J w^2 theta_sat / 2 <= u_max (the QF rule)
        # and its torque rate J w^3 theta_sat <= du_max (a rate-limited actuator, sail B)
        th = p.theta_sat_track_rad
        w_h = min(w_h, math.sqrt(2.0 * a / th), (_du_max / (J_max * th)) ** (1.0 / 3.0))
        w_qf = min(w_qf, math.sqrt(2.0 * a / th), (_du_max / (J_max * th)) ** (1.0 / 3.0))
    if p.theta_hold_rad > 0.0 and spin_v:
        # a spin about body x held fixed in the rotating orbit frame needs the torque
        # d = |w_oi| J_1 v (the spin momentum precessing with the frame), which the PD law
        # without a gyroscopic term (thesis Section 5.4) makes from an error:
        # k_q J_t theta / 2 = d, so w^2 = k_q / 2 >= d / (J_t theta_hold)
        J_eig = np.linalg.eigvalsh(np.asarray(vehicle.inertia_kgm2, dtype=float))
        d = orbit_rate(vehicle) * J_max * spin_v
        w_h = max(w_h, min(math.sqrt(d / (float(J_eig[0]) * p.theta_hold_rad)), w_cap))
    out = {
        "k_w_qf": 2.0 * p.zeta_qf * w_qf, "k_q_qf": 2.0 * w_qf ** 2,
        "k_w_track": 2.0 * p.zeta_hold * w_h, "k_q_track": 2.0 * w_h ** 2,
        "k_i_qf": p.c_i * 2.0 * w_qf ** 3, "k_i_hold": p.c_i_hold * 2.0 * w_h ** 3,
        "i_max": p.f_i * u_max if (p.c_i > 0 or p.c_i_hold > 0) else 0.0,
        "i_zone": p.i_zone_rad if (p.c_i > 0 or p.c_i_hold > 0) else 0.0,
        "w_max": min(0.2, h_max / J_max),
    }
    if qf_end_spin and spin_v:
        th_lin = p.theta_sat_track_rad if p.theta_sat_track_rad > 0.0 else p.theta_sat_rad
        out["k_w_qf"], out["k_q_qf"] = qf_spin_gains(vehicle, out["k_w_qf"], out["k_q_qf"], spin_v,
                                                     T_s - tau_s, th_lin)
        if p.theta_sat_track_rad > 0.0:
            # the rate-limited set-point (§22) is the sails' benchmark (the bandwidth-capped
            # vehicles, as ff_ref below); the nanosats' flight image is built without it
            # (GS_FSW_QF_RATE_LIMIT off) and keeps the linear law
            out["w_lim_qf"] = qf_rate_limit(vehicle, spin_v, T_s - tau_s, swing_rad, hold_rate_rad_s, th_lin)
    nil = (nil_swing_gains(vehicle, p, w_h, spin_v, T_s - tau_s)
           if swing_rad is not None and spin_v and p.theta_sat_track_rad > 0.0
           and (swing_rad <= p.theta_sat_track_rad or _soft_track_optimal(vehicle, spin_v, spin_optimal and not qf_end_spin))
           else None)
    if nil is not None and not nil.capped:
        if qf_end_spin:   # the regulator's QF phase: the same rule and law (like for like, §19)
            out["k_w_qf"], out["k_q_qf"] = nil.k_w, nil.k_q
            out["w_lim_qf"] = 0.0
        else:             # spin repointing's TRACK phase
            out["k_w_ref"], out["k_q_ref"] = nil.k_w, nil.k_q
    if p.theta_sat_track_rad > 0.0 and spin_v and not qf_end_spin:
        out["ff_ref"] = 1   # spin repointing's TRACK: the plan's own torque fed forward (§23)
    if p.tau_frac > 0.0:
        out["tau"] = tau_s
    out.update(desat_design(vehicle))
    return out


def pure_spin_benchmark_gains(vehicle, T_s: float, tau_s: float, dt_s: float, p: DesignParams,
                              spin_v: float) -> dict[str, float]:
    """Gains of the thesis's pure-spin benchmark flown by a sail (GS_FSW_CTRL_SPINTARGET: the
    target's pure spin tracked from t = 0, docs/derivations.md §12 and §20): gs_fsw_cfg_t
    fields k_w_track, k_q_track (the SPIN phase's gains), k_i_hold, i_max, i_zone, and tau.

    The whole manoeuvre is the spin end's loop, so the stiffness, integral action and hold
    time are the vehicle's spin-end design (`design`: k_q_track, k_i_hold, tau). But that loop
    now starts a swing of up to pi rad, far outside the hold's linear range, with the torque
    saturated: the saturated PD loop u / J = -k_w w - k_q q_e slides along its switching line
    w = -(k_q / k_w) q_e, and following it (dq_e/dt = cos(theta/2) w / 2) needs the angular
    acceleration (k_q / k_w)^2 sin(theta/2) cos(theta/2) / 2, at most (k_q / k_w)^2 / 4 (at
    theta = pi/2). Within the actuator's a = u_max / J_t the swing slides in without
    overshoot when k_w >= k_q / (2 sqrt(a)); the damping is raised to that when the hold's
    own k_w is below it, capped at W_DT_MAX / dt (the thesis's pure-spin k_w = 2.1 at 10 Hz is
    at that cap). docs/derivations.md §20. From the vehicle, T and v only, never from a case."""
    out = design(vehicle, T_s, tau_s, dt_s, p, spin_v=spin_v)
    u_max = actuator_limits(vehicle)[0]
    inertia = np.asarray(vehicle.inertia_kgm2, dtype=float)
    J1 = float(inertia[0, 0])
    J = np.linalg.eigvalsh(inertia)
    J_t = float(np.mean([x for x in J if abs(x - J1) > 1e-12 * J1] or [J1]))
    k_w = min(max(out["k_w_track"], out["k_q_track"] / (2.0 * math.sqrt(u_max / J_t))), W_DT_MAX / dt_s)
    res = {"k_w_track": k_w, "k_q_track": out["k_q_track"], "k_i_hold": out["k_i_hold"], "i_max": out["i_max"],
           "i_zone": out["i_zone"], "tau": out.get("tau", tau_s)}
    return res


def desat_design(vehicle) -> dict[str, float]:
    """Magnetorquer desaturation of eq 5.50 (u_des = -K_desat (h_w - h_wd), dipole
    M = B x u_des / |B|^2 saturated at M_max per axis), for a vehicle with magnetorquers
    and wheels: K_desat = M_max B_eq / h_max, so that the dipole reaches its limit when the
    wheel momentum reaches the wheels' limit, with B_eq = mu_m / r^3 the dipole field on the
    magnetic equator at the vehicle's orbit radius (the weakest field of the orbit, eq 4.7),
    h_wd = 0. Empty for a vehicle without them (sail B, heliocentric: no field)."""
    if vehicle.magnetorquers is None or vehicle.wheels is None or vehicle.central_body != "earth":
        return {}
    from pyharness.environment.constants import EARTH_DIPOLE_STRENGTH_WB_M, EARTH_EQUATORIAL_RADIUS_M
    r = EARTH_EQUATORIAL_RADIUS_M + float(vehicle.default_altitude_m or 0.0)
    b_eq = EARTH_DIPOLE_STRENGTH_WB_M / r ** 3
    m_max = vehicle.magnetorquers.max_dipole_Am2
    return {"k_desat": m_max * b_eq / vehicle.wheels.max_momentum_Nms, "dipole_max": m_max}


def stored() -> dict[str, Any]:
    try:
        return json.loads(resources.files("pyharness.data").joinpath("vehicle_gains.json").read_text())
    except FileNotFoundError:
        return {}


def params_for(vehicle_name: str, controller: str, fallback: str | None = None) -> DesignParams:
    """The stored robust tuning of a vehicle and controller (else of `fallback`, else the
    defaults)."""
    entries = stored().get("vehicles", {}).get(vehicle_name, {})
    entry = entries.get(controller) or (entries.get(fallback) if fallback else None)
    return DesignParams(**entry) if entry else DesignParams()


# --------------------------------------------------------------------------- robust tuning

def _runs(vehicle: str, controller: str, p: DesignParams, manoeuvres) -> list:
    from pyharness import closed_loop as cl
    out = []
    for q0, qf, T in manoeuvres:
        r = cl.run(cl.custom(vehicle, q0, qf, T), controller, design=p, keep_record=False)
        out.append(r)
    return out


def tune(vehicle: str, controller: str, n: int, seed: int) -> tuple[DesignParams, dict[str, Any]]:
    from pyharness.dispersions import random_manoeuvre
    rng = np.random.default_rng(seed)
    manoeuvres = [random_manoeuvre(rng) for _ in range(n)]
    base = DesignParams()
    if controller == "qf":
        grid = [replace(base, c_T=cT, T_qf_cap_s=cap) for cT, cap in itertools.product((10.0, 12.6, 16.0), (100.0, 150.0))]
    else:
        grid = [replace(base, c_tau=ct, zeta_hold=z) for ct, z in itertools.product((9.0, 13.0, 18.0), (1.3, 1.9))]
    best = None
    table = []
    for p in grid:
        rs = _runs(vehicle, controller, p, manoeuvres)
        frac = float(np.mean([r.meets_constraints for r in rs]))
        med = float(np.median([r.accumulated_torque_Nms for r in rs]))
        table.append({"params": asdict(p), "in_spec_fraction": frac, "median_in_nms": med})
        key = (-frac, med)
        if best is None or key < best[0]:
            best = (key, p)
        print(f"{vehicle} {controller} {asdict(p)}: in spec {frac:.3f}, median IN {med:.5f}", flush=True)
    return best[1], {"n": n, "seed": seed, "grid": table}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="robust per-vehicle tuning of the design rule")
    ap.add_argument("--vehicle", nargs="+", default=["nanosat_A", "nanosat_B"])
    ap.add_argument("--controller", nargs="+", default=["qf", "natural"])
    ap.add_argument("--n", type=int, default=16)
    ap.add_argument("--seed", type=int, default=2026)
    a = ap.parse_args(argv)
    data = stored() or {"description": "per-vehicle parameters of pyharness.gain_design (robust tuning over "
                                       "random q0, qf, T in [60, 600] s, full environment)", "vehicles": {}}
    for v in a.vehicle:
        for c in a.controller:
            p, info = tune(v, c, a.n, a.seed)
            data["vehicles"].setdefault(v, {})[c] = asdict(p)
            data.setdefault("tuning", {}).setdefault(v, {})[c] = info
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
