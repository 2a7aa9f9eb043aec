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


def actuator_limits(vehicle) -> tuple[float, float, float]:
    w = vehicle.wheels
    if w is not None:
        return w.max_torque_Nm, w.torque_rate_limit_Nm_s, w.max_momentum_Nms
    act = vehicle.torque_actuator
    return (act.max_torque_Nm if act.max_torque_Nm is not None else 1e3), act.torque_rate_limit_Nm_s, 1e12


def design(vehicle, T_s: float, tau_s: float, dt_s: float, p: DesignParams) -> dict[str, float]:
    """gs_fsw_cfg_t gain fields for `vehicle` and a manoeuvre of T_s with hold tau_s."""
    u_max, _du_max, h_max = actuator_limits(vehicle)
    J_max = float(np.max(np.linalg.eigvalsh(np.asarray(vehicle.inertia_kgm2, dtype=float))))
    a = u_max / J_max
    w_cap = W_DT_MAX / dt_s
    w_qf = min(p.c_T / min(T_s, p.T_qf_cap_s), math.sqrt(2.0 * a / p.theta_sat_rad), w_cap)
    w_h = min(p.c_tau / max(tau_s, 1e-3), w_cap)
    out = {
        "k_w_qf": 2.0 * p.zeta_qf * w_qf, "k_q_qf": 2.0 * w_qf ** 2,
        "k_w_track": 2.0 * p.zeta_hold * w_h, "k_q_track": 2.0 * w_h ** 2,
        "k_i_qf": p.c_i * 2.0 * w_qf ** 3, "k_i_hold": p.c_i_hold * 2.0 * w_h ** 3,
        "i_max": p.f_i * u_max if (p.c_i > 0 or p.c_i_hold > 0) else 0.0,
        "i_zone": p.i_zone_rad if (p.c_i > 0 or p.c_i_hold > 0) else 0.0,
        "w_max": min(0.2, h_max / J_max),
    }
    return out


def stored() -> dict[str, Any]:
    try:
        return json.loads(resources.files("pyharness.data").joinpath("vehicle_gains.json").read_text())
    except FileNotFoundError:
        return {}


def params_for(vehicle_name: str, controller: str) -> DesignParams:
    """The stored robust tuning of a vehicle and controller (defaults when none is stored)."""
    entry = stored().get("vehicles", {}).get(vehicle_name, {}).get(controller)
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
