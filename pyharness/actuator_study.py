"""Solar-sail actuator study (thesis Section 5.6; docs/derivations.md §13).

From a torque history of a sail run (the control torque the closed loop applied, or the
reference's own demand ``J dw_d/dt + w_d x J w_d``), the actuators that would produce it:

- sliding masses (eq 5.51/5.52): the CoM/CoP offset ``r_m/p = [0, r2, r3]`` with
  ``N2 = r3 F1``, ``N3 = -r2 F1`` for the SRP force ``F`` in body axes, and the travel
  ``y = r2 m_sc/m_sm``, ``z = r3 m_sc/m_sm`` of a mass ``m_sm``;
- control vanes (eq 5.53): ``|N_v| = l_v eta P (1 au/|r_sun|)^2 A_v cos^2 theta`` for a vane of
  area ``A_v`` at the moment arm ``l_v`` whose normal makes the angle ``theta`` with the Sun
  line (eta = 2); the thesis's sizing ``A_v = N_max / (2 l_v P (1 au/|r_sun|)^2)`` (theta = 0);
- magnetorquers (eq 5.4/5.50): the least-norm dipole ``M = B x N / |B|^2`` giving the part
  of ``N`` normal to the field (``M x B``), the along-field part being out of their reach.

The formulas are plain numpy functions of arrays (tested against hand-computed values);
:func:`study` applies them to a `closed_loop.Result` kept with its record and flight log,
so any case's run (whatever its gains, and whether or not it met its constraints) feeds it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from pyharness.cases import load_cases
from pyharness.environment.constants import ASTRONOMICAL_UNIT_M
from pyharness.environment.orbit import rtn_quaternion
from pyharness.environment.torques import ideal_sail_force_and_torque
from pyharness.reference.quat import conj as quat_conj
from pyharness.reference.quat import mul as quat_mul
from pyharness.reference.quat import rotate as quat_rotate

#: eta of eq 5.53 for a perfectly reflecting vane
VANE_ETA = 2.0
#: P of eq 5.53, the nominal solar radiation pressure at 1 au [N/m^2] (thesis Section 5.6.2)
P_1AU_N_M2 = float(load_cases()["environment_constants"]["solar_pressure_1au_N_m2"])
#: the thesis's four-vane configuration (Section 5.6.2)
VANES = 4
#: |F1| below this fraction of its run maximum: the sail is edge-on, no sliding-mass torque
EDGE_ON_FRACTION = 1e-3
#: gs_fsw_phase_t of quaternion feedback (include/geoslew/fsw.h)
PHASE_QF = 1
#: samples within this many control steps of a phase change are left out of the reference
#: demand (the reference rate jumps where one reference joins the next)
SWITCH_GUARD_STEPS = 2


# --------------------------------------------------------------------------- formulas

def reference_torque_demand(t_s: np.ndarray, w_d: np.ndarray, J_diag) -> np.ndarray:
    """``N = J dw_d/dt + w_d x J w_d`` (eq 4.1 with the reference rate, body axes) [N m];
    ``dw_d/dt`` by second-order central differences (np.gradient)."""
    t = np.asarray(t_s, dtype=float)
    w = np.asarray(w_d, dtype=float)
    J = np.asarray(J_diag, dtype=float)
    if len(t) < 2:
        return np.zeros_like(w)
    dw = np.gradient(w, t, axis=0)
    return J * dw + np.cross(w, J * w)


def sliding_mass_offset(N_B: np.ndarray, F_B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq 5.51 solved for ``r_m/p = [0, r2, r3]``: ``r3 = N2/F1``, ``r2 = -N3/F1``.

    Returns ``(r, N1_sm)``: the offsets (…, 3) [m] (NaN where F1 = 0) and the roll torque the
    offset then produces, ``N1 = r2 F3 - r3 F2`` (the torque not independently commanded)."""
    N = np.asarray(N_B, dtype=float)
    F = np.asarray(F_B, dtype=float)
    F1 = F[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        r3 = np.where(F1 != 0.0, N[..., 1] / F1, np.nan)
        r2 = np.where(F1 != 0.0, -N[..., 2] / F1, np.nan)
    r = np.stack([np.zeros_like(r2), r2, r3], axis=-1)
    return r, r2 * F[..., 2] - r3 * F[..., 1]


def sliding_mass_travel(r_B: np.ndarray, m_sm_kg: float, m_sc_kg: float) -> np.ndarray:
    """Eq 5.52 inverted: the displacement ``[0, y, z] = r m_sc / m_sm`` [m] of a mass m_sm."""
    return np.asarray(r_B, dtype=float) * (float(m_sc_kg) / float(m_sm_kg))


def sliding_mass_for_travel(r_max_m: float, travel_m: float, m_sc_kg: float) -> float:
    """Eq 5.52: the mass [kg] that gives the offset r_max when moved by travel_m."""
    return float(r_max_m) * float(m_sc_kg) / float(travel_m)


def vane_pressure_N_m2(sun_distance_m) -> np.ndarray:
    """``eta P (1 au / |r_sun|)^2`` of eq 5.53 [N/m^2]."""
    d = np.asarray(sun_distance_m, dtype=float)
    return VANE_ETA * P_1AU_N_M2 * (ASTRONOMICAL_UNIT_M / d) ** 2


def vane_area_for_torque(N_Nm, arm_m: float, sun_distance_m) -> np.ndarray:
    """The thesis's sizing (eq 5.53, Sun along the vane normal): ``A_v = N / (2 l_v P (1 au/r)^2)``
    [m^2]."""
    return np.asarray(N_Nm, dtype=float) / (float(arm_m) * vane_pressure_N_m2(sun_distance_m))


def vane_angle_rad(N_Nm, area_m2: float, arm_m: float, sun_distance_m) -> np.ndarray:
    """Eq 5.53 for the Sun-line angle theta of a vane normal giving the torque magnitude N:
    ``N = l_v eta P (1 au/r)^2 A_v cos^2 theta``; NaN where N exceeds the vane's maximum."""
    n = np.abs(np.asarray(N_Nm, dtype=float))
    n_max = float(arm_m) * vane_pressure_N_m2(sun_distance_m) * float(area_m2)
    c2 = n / n_max
    with np.errstate(invalid="ignore"):
        return np.where(c2 <= 1.0, np.arccos(np.sqrt(np.minimum(c2, 1.0))), np.nan)


def magnetorquer_dipole(N_B: np.ndarray, B_B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-norm dipole for a torque (eq 5.4, ``N = M x B``): ``M = B x N / |B|^2`` [A m^2].

    Returns ``(M, N_par)``: the dipole and the along-field torque |N . B^| [N m] no dipole
    can give (M x B reproduces N - (N . B^) B^). Zero field: NaN dipole."""
    N = np.asarray(N_B, dtype=float)
    B = np.asarray(B_B, dtype=float)
    b2 = np.sum(B * B, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        M = np.where(b2 > 0.0, np.cross(B, N) / b2, np.nan)
        n_par = np.abs(np.sum(N * B, axis=-1)) / np.sqrt(b2[..., 0])
    return M, n_par


# --------------------------------------------------------------------------- one run

@dataclass
class StudyInputs:
    """Body-axis histories of a sail run at the control-cycle starts."""

    t_s: np.ndarray              # (N,)
    torque_closed_loop_Nm: np.ndarray   # (N, 3) control torque applied
    torque_reference_Nm: np.ndarray     # (N, 3) J dw_d/dt + w_d x J w_d (NaN near phase changes)
    srp_force_B_N: np.ndarray    # (N, 3)
    srp_torque_B_Nm: np.ndarray  # (N, 3)
    field_B_T: np.ndarray        # (N, 3) (zero around the Sun)
    sun_distance_m: np.ndarray   # (N,)
    dipole_applied_Am2: np.ndarray  # (N, 3) the eq 5.50 desaturation dipole the run applied


def inputs_from_run(res, environment=None) -> StudyInputs:
    """Histories of a `closed_loop.run(..., keep_record=True)` result of a sail case: the
    SRP force and field along the recorded (inertial) attitude and orbit."""
    from pyharness.closed_loop import make_environment
    from pyharness.vehicles import load_vehicle

    rec, log = res.record, res.fsw_log
    if rec is None or log is None:
        raise ValueError("the run was not kept with its record (keep_record=True)")
    vehicle = load_vehicle(res.scenario.vehicle)
    env = environment or make_environment(vehicle, res.environment)
    n = len(rec.control_torque_Nm)
    t = rec.t_s[:n]
    r, v, q = rec.r_I_m[:n], rec.v_I_m_s[:n], rec.q[:n]
    if res.scenario.orbit_frame:   # the record holds body -> RTN; back to body -> inertial
        q = np.array([quat_mul(rtn_quaternion(r[k], v[k]), q[k]) for k in range(n)])
    sample = env.sample(t, r, with_density=False)
    d_B = quat_rotate(quat_conj(q), -sample.sun_unit)
    F, Nsrp = ideal_sail_force_and_torque(d_B, sample.sun_distance_m, vehicle.sail_characteristic_acceleration_m_s2,
                                          vehicle.mass_kg, vehicle.sail_normal_B, vehicle.cop_offset_B_m,
                                          sample.eclipse)
    if not env.switches.srp:
        F, Nsrp = np.zeros_like(F), np.zeros_like(Nsrp)
    B_B = quat_rotate(quat_conj(q), sample.field_T)
    m = min(n, len(log["t_s"]))
    J = np.diag(vehicle.inertia_kgm2)
    Nref = np.full((n, 3), np.nan)
    Nref[:m] = reference_torque_demand(log["t_s"][:m], log["w_d"][:m], J)
    ph = log["phase"][:m]
    change = np.nonzero(np.diff(ph) != 0)[0]
    for k in change:
        Nref[max(0, k - SWITCH_GUARD_STEPS + 1):k + SWITCH_GUARD_STEPS + 1] = np.nan
    Nref[:SWITCH_GUARD_STEPS] = np.nan   # the first samples difference the command-time rate
    # after a fallback the module holds q_f at rest (quaternion feedback): no reference to
    # demand; a run that fell back has no planned reference at all (its PLAN-phase hold is
    # not the manoeuvre), so its reference demand is left out whole
    Nref[:m][ph == PHASE_QF] = np.nan
    if res.fallback != "none":
        Nref[:] = np.nan
    return StudyInputs(t, np.asarray(rec.control_torque_Nm, dtype=float), Nref, F, Nsrp, B_B,
                       np.asarray(sample.sun_distance_m, dtype=float),
                       np.asarray(rec.magnetorquer_dipole_Am2, dtype=float))


def _nanmax(a) -> float:
    a = np.asarray(a, dtype=float)
    return float(np.nanmax(a)) if a.size and np.any(np.isfinite(a)) else float("nan")


def _nanpct(a, p: float) -> float:
    a = np.asarray(a, dtype=float)
    return float(np.nanpercentile(a, p)) if a.size and np.any(np.isfinite(a)) else float("nan")


def thesis_figures(vehicle_key: str) -> dict[str, Any]:
    """The thesis's Section 5.6 figures for the sail (thesis_cases.json actuator_study)."""
    a = load_cases()["solar_sail"]["actuator_study"]
    return a["geocentric" if "geocentric" in vehicle_key or vehicle_key == "sail_A" else "heliocentric"]


def _travel_and_mass(vehicle_key: str, th: dict[str, Any]) -> tuple[float, float]:
    """(travel [m], thesis mass [kg]) of the thesis's sliding-mass example for the sail."""
    for k, val in th.items():
        if k.startswith("sliding_mass_kg_at_"):
            return float(k[len("sliding_mass_kg_at_"):].rstrip("m")), float(val)
    raise KeyError("no sliding-mass figure for this sail")


def summarise(inp: StudyInputs, vehicle, source: str) -> dict[str, Any]:
    """The actuator figures of one run for one torque source ("closed_loop" or "reference")."""
    N = inp.torque_closed_loop_Nm if source == "closed_loop" else inp.torque_reference_Nm
    key = vehicle.name
    th = thesis_figures(key)
    arm = float(th["vane_moment_arm_m"])
    travel, m_thesis = _travel_and_mass(key, th)
    ok = np.all(np.isfinite(N), axis=1)
    Nn = np.where(ok[:, None], N, 0.0)
    peak = _nanmax(np.abs(N))                        # largest component (the thesis's "maximum torque")
    n_perp = np.hypot(Nn[:, 1], Nn[:, 2])            # the j, k torque the masses / vanes must give
    F1 = np.abs(inp.srp_force_B_N[:, 0])
    f1_max = _nanmax(F1)
    lit = F1 > EDGE_ON_FRACTION * f1_max if f1_max > 0 else np.zeros_like(F1, dtype=bool)
    r, n1 = sliding_mass_offset(Nn, inp.srp_force_B_N)
    r_t = np.where((lit & ok)[:, None], r, np.nan)
    r_hist_max = _nanmax(np.abs(r_t[:, 1:]))
    r_thesis_rule = peak / f1_max if f1_max > 0 else float("nan")   # N_max / F1_max
    y = sliding_mass_travel(r_t, m_thesis, vehicle.mass_kg)
    over = np.abs(y[:, 1:]) > travel
    dist = _nanmax(np.abs(inp.srp_torque_B_Nm))
    d_sun = inp.sun_distance_m
    d_min = float(np.min(d_sun))
    a_each = float(vane_area_for_torque(peak, arm, d_min))
    theta = vane_angle_rad(np.where(ok, n_perp, np.nan), a_each, arm, d_sun)
    out: dict[str, Any] = {
        "source": source,
        "samples": int(np.sum(ok)),
        "peak_torque_nm": peak,
        "p99_torque_nm": _nanpct(np.max(np.abs(N), axis=1), 99.0),
        "peak_transverse_torque_nm": _nanmax(np.where(ok, n_perp, np.nan)),
        "max_srp_disturbance_nm": dist,
        "sliding_mass": {
            "max_f1_srp_n": f1_max,
            "required_offset_m": r_thesis_rule,
            "max_offset_history_m": r_hist_max,
            "p95_offset_history_m": _nanpct(np.abs(r_t[:, 1:]), 95.0),
            "edge_on_fraction": float(1.0 - np.mean(lit)) if len(lit) else 0.0,
            "travel_m": travel,
            "mass_at_travel_kg": sliding_mass_for_travel(r_thesis_rule, travel, vehicle.mass_kg),
            "thesis_mass_kg": m_thesis,
            "max_displacement_thesis_mass_m": _nanmax(np.abs(y[:, 1:])),
            "fraction_beyond_travel": float(np.mean(np.any(over, axis=1))) if len(over) else 0.0,
            "max_roll_torque_coupled_nm": _nanmax(np.abs(np.where(lit & ok, n1, np.nan))),
            "disturbance_offset_m": dist / f1_max if f1_max > 0 else float("nan"),
        },
        "control_vane": {
            "moment_arm_m": arm,
            "area_each_m2": a_each,
            "area_total_m2": VANES * a_each,
            "area_fraction_of_sail": VANES * a_each / float(np.sum(vehicle.faces.areas_m2) / 2.0),
            "area_to_cancel_disturbance_m2": float(vane_area_for_torque(dist, arm, d_min)),
            "min_sun_angle_rad": float(np.nanmin(theta)) if np.any(np.isfinite(theta)) else float("nan"),
            "median_sun_angle_rad": float(np.nanmedian(theta)) if np.any(np.isfinite(theta)) else float("nan"),
        },
    }
    if np.any(np.linalg.norm(inp.field_B_T, axis=1) > 0.0):
        M, npar = magnetorquer_dipole(Nn, inp.field_B_T)
        M = np.where(ok[:, None], M, np.nan)
        mmax = float(load_cases()["vehicles"]["sail_A_magnetorquers"]["max_dipole_Am2_per_axis"])
        m_row = np.max(np.abs(M[ok]), axis=1) if np.any(ok) else np.zeros(0)
        out["magnetorquer"] = {
            "max_dipole_am2": _nanmax(m_row),
            "median_dipole_am2": float(np.median(m_row)) if m_row.size else float("nan"),
            "limit_am2": mmax,
            "fraction_over_limit": float(np.mean(m_row > mmax)) if m_row.size else 0.0,
            "max_along_field_torque_nm": _nanmax(np.where(ok, npar, np.nan)),
            "max_desat_dipole_applied_am2": _nanmax(np.abs(inp.dipole_applied_Am2)),
        }
    else:
        out["magnetorquer"] = None
    return out


def histories(inp: StudyInputs, vehicle, source: str) -> dict[str, np.ndarray]:
    """Time histories for the plots: offsets, travel of the thesis's mass, vane angle, dipole."""
    N = inp.torque_closed_loop_Nm if source == "closed_loop" else inp.torque_reference_Nm
    th = thesis_figures(vehicle.name)
    travel, m_thesis = _travel_and_mass(vehicle.name, th)
    r, _ = sliding_mass_offset(N, inp.srp_force_B_N)
    # the plotted vane is sized on the 99th percentile of |N| (the closed loop's phase-switch
    # spikes would leave every other sample near 90 degrees)
    p99 = _nanpct(np.max(np.abs(N), axis=1), 99.0)
    a_each = float(vane_area_for_torque(p99, float(th["vane_moment_arm_m"]), float(np.min(inp.sun_distance_m))))
    theta = vane_angle_rad(np.hypot(N[:, 1], N[:, 2]), a_each, float(th["vane_moment_arm_m"]), inp.sun_distance_m)
    out = {"t_s": inp.t_s, "torque_nm": N, "offset_m": r, "travel_m": sliding_mass_travel(r, m_thesis, vehicle.mass_kg),
           "travel_limit_m": travel, "vane_angle_rad": theta, "p99_torque_nm": p99}
    if np.any(np.linalg.norm(inp.field_B_T, axis=1) > 0.0):
        out["dipole_am2"] = magnetorquer_dipole(N, inp.field_B_T)[0]
    return out
