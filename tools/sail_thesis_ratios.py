"""SR-F/1 (spin repointing) and SR-D/1 (the pure-spin benchmark) against the thesis (issue 14, session 7).

The two ratios of Tables 5.4 / 5.6 that the sail sections of the README left unexplained: SR-F/1
S.R. (ours 2,734 against the thesis's 4,240 N m s) and SR-D/1 P.S. (ours 8,949 against 30,000).
Every flight is the tables' run (`pyharness.commands.table_sails.fly`: host float32 build, full
environment, the designed gains, sail B's 10 N m / 1 N m/s actuator) with ONE factor changed;
the harness-side flights reuse `tools/sail_readings.py` (`HarnessSpinTracker`, `fly_plan`).
Nothing in the default path changes. The studies:

- ``impulse``: arithmetic on the thesis's own figures and ours, no flight beyond the tables'
  runs: the swing theta of body x (start to target), J1 v, and the least impulse of any
  manoeuvre that starts and ends in the pure spin about body x, 2 J1 v sin(theta / 2) (the spin
  momentum turned through theta; disturbances aside, docs/derivations.md §7); IN over it.
- ``integrands``: the thesis's IN read differently on the recorded tables' runs (S.R. and P.S.,
  10 sail-B cases each): the 2-norm (ours), the 1-norm |N1| + |N2| + |N3|, the max-norm, the
  disturbance-inclusive |N + d|, the cancelling |N - d| and the scalar sum |N| + |d|.
- ``flip``: SR-D with the sail normal flipped (q_f = [0 0 1 0] or [0 0 0 1], a half turn about
  body y or z: body x to -x) instead of the printed [0 1 0 0] (a half turn about body x, which
  leaves body x where it is); S.R. and P.S.
- ``scalar_last``: every sail-B case with q0 and q_f read as [q1 q2 q3 q0] (the convention under
  which D's printed [0 1 0 0] is a flip); S.R. and P.S.
- ``f_swing``: SR-F/1 and SR-F/2 with the target a rotation about body y by 30 (the text's
  example, alpha = 30 deg), 35 (the printed cos(7 pi / 72)), 50, 60 and 70 deg; S.R. and P.S.
- ``f2_actuator``: SR-F/1's least-F2 root (the thesis's objective, eq 5.44/5.45; the only sail-B
  case besides F/2 where it is another root than the flight module's least-effort one) on the
  harness with the thesis's actuator as Section 5.1.3 states it (1 N m/s, torque bound lifted x1e6),
  and on the vehicle's 10 N m actuator over a 4 x 3 grid of gains.
- ``ps_sign``: the P.S. benchmark of SR-D on the harness with the thesis's error of eq 4.81 (the
  vector part of q_d* (x) q, no short-way sign) against the short-way error; sign changes counted.
- ``ps_bound``: SR-D's P.S. with the thesis's Section 5.4 pure-spin gains (2.1 / 0.036) and the
  torque bound at 3-30 N m (the 1 N m/s rate limit kept): where the loop turns into a limit cycle.

    python tools/sail_thesis_ratios.py [--studies impulse,flip,...] [--json PATH] [--no-progress]

Writes one JSON object (the CLI's envelope, pyharness.commands.common.json_document: ``"command":
"sail_thesis_ratios"``, ``"schema_version"``, ``"status": "ok"``; schema
tools/schemas/sail_thesis_ratios.schema.json) and prints
markdown tables (IN [N m s], ours / thesis in brackets, ``*`` a run that misses its final
constraints). `make sail-thesis-ratios`: about 5 minutes of CPU (101 flights of 1-8 s; 265 s measured).
"""

from __future__ import annotations

import contextlib
import importlib.util
import math
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

import numpy as np

from pyharness import closed_loop as cl
from pyharness.commands import table_sails as ts
from pyharness.commands.common import OneLineParser, check_output_file, pick_names, run_tool, write_json
from pyharness.reference.quat import rotate

#: a factor of 1.5 either way: the issue's target band of ours / thesis
BAND = 1.5
SAIL_B = ["SR-D/1", "SR-D/2", "SR-E/1", "SR-E/2", "SR-F/1", "SR-F/2", "SR-G/1", "SR-G/2", "SR-H/1", "SR-H/2"]
#: the flips of SR-D: a half turn about body y and about body z (body x to -x)
FLIPS = {"y": (0.0, 0.0, 1.0, 0.0), "z": (0.0, 0.0, 0.0, 1.0)}
#: swings of SR-F's target about body y [deg]: 30 (alpha of the text's example), 35 (printed), others
F_SWINGS_DEG = (30.0, 35.0, 50.0, 60.0, 70.0)
#: factors on the designed TRACK gains (k_w, k_q) of the least-F2 grid on the vehicle's actuator
F2_KW = (0.25, 0.5, 2.0, 4.0)
F2_KQ = (0.25, 1.0, 4.0)
PS_BOUNDS_NM = (3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0)
COMMAND = "sail_thesis_ratios"
STUDIES = ("impulse", "integrands", "flip", "scalar_last", "f_swing", "f2_actuator", "ps_sign", "ps_bound")


def _sail_readings():
    """tools/sail_readings.py as a module (its harness tracker and plan flights)."""
    if "sail_readings" in sys.modules:
        return sys.modules["sail_readings"]
    spec = importlib.util.spec_from_file_location("sail_readings", Path(__file__).resolve().parent / "sail_readings.py")
    mod = importlib.util.module_from_spec(spec)   # type: ignore[arg-type]
    sys.modules["sail_readings"] = mod
    spec.loader.exec_module(mod)   # type: ignore[union-attr]
    return mod


# ---------------------------------------------------------------------------------------------
# pieces (pure, tested in tests/test_sail_thesis_ratios.py)

def body_x(q: Sequence[float]) -> np.ndarray:
    """Body x in the frame q maps body axes into (q scalar first, unit)."""
    q = np.asarray(q, dtype=float)
    return rotate(q / np.linalg.norm(q), np.array([1.0, 0.0, 0.0]))


def swing_rad(q0: Sequence[float], qf: Sequence[float]) -> float:
    """Angle [rad] between body x at q0 and at qf."""
    a, b = body_x(q0), body_x(qf)
    return float(math.atan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))


def least_impulse_nms(J1: float, v: float, theta: float) -> float:
    """2 J1 v sin(theta / 2) [N m s]: the least impulse that turns the spin momentum J1 v through
    theta (start and end in the pure spin about body x; |H_f - H_0| for |H_0| = |H_f| = J1 v)."""
    return 2.0 * J1 * v * math.sin(0.5 * theta)


def scalar_last(q: Sequence[float]) -> tuple[float, float, float, float]:
    """A printed [a b c d] read as [q1 q2 q3 q0], returned scalar first: (d, a, b, c)."""
    a, b, c, d = (float(x) for x in q)
    return (d, a, b, c)


def y_rotation(deg: float) -> tuple[float, float, float, float]:
    """The rotation about body y by -deg (SR-F's printed form [cos(h) 0 -sin(h) 0], h = deg / 2)."""
    h = 0.5 * math.radians(deg)
    return (math.cos(h), 0.0, -math.sin(h), 0.0)


def integrands(u: np.ndarray, d: np.ndarray, dt: np.ndarray) -> dict[str, float]:
    """IN [N m s] of a recorded run read six ways: per-cycle control torque u (N, 3) and total
    disturbance torque d (N, 3) held over dt (N,): "two" the integral of |u| (the thesis's "norm
    of the control torque vector", ours), "one" |u1| + |u2| + |u3|, "max" max_i |u_i|, "plus_d"
    |u + d| (the net external torque), "minus_d" |u - d|, "sum_d" |u| + |d|."""
    u, d, dt = np.asarray(u, float), np.asarray(d, float), np.asarray(dt, float)
    n = lambda a: np.linalg.norm(a, axis=1)   # noqa: E731
    return {"two": float(n(u) @ dt), "one": float(np.abs(u).sum(axis=1) @ dt), "max": float(np.abs(u).max(axis=1) @ dt),
            "plus_d": float(n(u + d) @ dt), "minus_d": float(n(u - d) @ dt), "sum_d": float((n(u) + n(d)) @ dt)}


def record_integrands(r: cl.Result) -> dict[str, float]:
    """`integrands` of a recorded closed-loop run (its control torque and summed disturbances)."""
    rec = r.record
    d = sum(rec.disturbance_torques_Nm.values())
    return integrands(rec.control_torque_Nm, d, np.diff(rec.t_s))


def in_band(ratio: float | None) -> bool:
    return ratio is not None and 1.0 / BAND <= ratio <= BAND


def _thesis(name: str, ctrl: str) -> float | None:
    v = ts.thesis_row(name)["IN_pure_spin" if ctrl == "spintarget" else "IN_spin_repoint"]
    return None if v is None else float(v)


def _ratio(x: float, th: float | None) -> float | None:
    return None if th is None else x / th


# ---------------------------------------------------------------------------------------------
# flights

@contextlib.contextmanager
def targets(q0: Callable | None = None, qf: Callable | None = None) -> Iterator[None]:
    """Within the block the tables fly every case with q0 -> q0(q0) and q_f -> qf(q_f) (callables
    on the printed quaternions; None leaves that end as printed). `table_sails.fly` and
    `fly_pure_spin` take the case from `flown_scenario`, so the P.S. goal follows the new q_f."""
    orig = ts.flown_scenario

    def patched(name: str) -> cl.Scenario:
        sc = orig(name)
        kw: dict[str, Any] = {}
        if q0 is not None:
            kw["q0"] = tuple(float(x) for x in q0(sc.q0))
        if qf is not None:
            kw["qf"] = tuple(float(x) for x in qf(sc.qf))
        return replace(sc, **kw)

    ts.flown_scenario = patched   # type: ignore[assignment]
    try:
        yield
    finally:
        ts.flown_scenario = orig   # type: ignore[assignment]


@contextlib.contextmanager
def torque_bound(u_max_nm: float) -> Iterator[None]:
    """Within the block sail B's actuator has the torque bound u_max_nm (plant and flight module;
    the 1 N m/s rate limit kept; tools/sail_readings.py's vehicles_patched)."""

    def patched(v: Any) -> Any:
        if v.torque_actuator is not None:
            v = replace(v, torque_actuator=replace(v.torque_actuator, max_torque_Nm=float(u_max_nm)))
        return v

    with _sail_readings().vehicles_patched(patched):
        yield


def _fig(r: cl.Result, name: str, ctrl: str) -> dict[str, Any]:
    th = _thesis(name, ctrl)
    u = r.record.control_torque_Nm if r.record is not None else np.zeros((1, 3))
    return {"case": name, "controller": ctrl, "in_nms": float(r.accumulated_torque_Nms), "thesis_in_nms": th,
            "ratio": _ratio(float(r.accumulated_torque_Nms), th), "meets": bool(r.meets_constraints),
            "final_q_error_max": float(r.final_q_error_max), "peak_torque_nm": float(np.abs(u).max()),
            "fallback": r.fallback}


def fly(name: str, ctrl: str) -> cl.Result:
    return ts.fly(name, ctrl)[0]


def study_tables(cases: Sequence[str], progress) -> dict[tuple[str, str], cl.Result]:
    return {(n, c): fly(n, c) for n, c in progress([(n, c) for n in cases for c in ("spin", "spintarget")], "tables' runs")}


def study_impulse(runs: dict) -> list[dict[str, Any]]:
    """The least impulse of every sail-B case against the thesis's S.R. and P.S. and ours."""
    from pyharness.vehicles import load_vehicle
    J1 = float(load_vehicle("sail_B").inertia_kgm2[0, 0])
    rows = []
    for name in SAIL_B:
        sc = ts.flown_scenario(name)
        th = swing_rad(sc.q0, sc.qf)
        b = least_impulse_nms(J1, float(sc.spin_v), th)
        row: dict[str, Any] = {"case": name, "v_rad_s": float(sc.spin_v), "t_s": float(sc.T_s), "swing_rad": th,
                               "j1v_nms": J1 * float(sc.spin_v), "least_impulse_nms": b}
        for ctrl, key in (("spin", "sr"), ("spintarget", "ps")):
            t = _thesis(name, ctrl)
            ours = runs.get((name, ctrl))
            row[f"thesis_{key}_nms"] = t
            row[f"thesis_{key}_over_j1v"] = None if t is None else t / row["j1v_nms"]
            row[f"thesis_{key}_over_bound"] = None if t is None or b < 1.0 else t / b
            row[f"ours_{key}_nms"] = None if ours is None else float(ours.accumulated_torque_Nms)
            row[f"ours_{key}_over_bound"] = None if ours is None or b < 1.0 else float(ours.accumulated_torque_Nms) / b
        rows.append(row)
    return rows


def study_integrands(runs: dict) -> list[dict[str, Any]]:
    rows = []
    for (name, ctrl), r in runs.items():
        th = _thesis(name, ctrl)
        ig = record_integrands(r)
        rows.append({"case": name, "controller": ctrl, "thesis_in_nms": th, "meets": bool(r.meets_constraints),
                     **{f"{k}_nms": v for k, v in ig.items()}, **{f"{k}_ratio": _ratio(v, th) for k, v in ig.items()}})
    return rows


def study_flip(progress) -> list[dict[str, Any]]:
    out = []
    for (axis, qf), name, ctrl in progress([(f, n, c) for f in FLIPS.items() for n in ("SR-D/1", "SR-D/2")
                                            for c in ("spin", "spintarget")], "flip"):
        with targets(qf=lambda _q, qf=qf: qf):
            r = fly(name, ctrl)
        out.append({**_fig(r, name, ctrl), "flip_axis": axis, "qf": list(qf),
                    "swing_rad": swing_rad(ts.flown_scenario(name).q0, qf)})
    return out


def study_scalar_last(progress) -> list[dict[str, Any]]:
    out = []
    for name, ctrl in progress([(n, c) for n in SAIL_B for c in ("spin", "spintarget")], "scalar last"):
        with targets(q0=scalar_last, qf=scalar_last):
            sc = ts.flown_scenario(name)
            r = fly(name, ctrl)
        out.append({**_fig(r, name, ctrl), "swing_rad": swing_rad(sc.q0, sc.qf)})
    return out


def study_f_swing(progress) -> list[dict[str, Any]]:
    out = []
    for deg, name, ctrl in progress([(g, n, c) for g in F_SWINGS_DEG for n in ("SR-F/1", "SR-F/2")
                                     for c in ("spin", "spintarget")], "F swing"):
        with targets(qf=lambda _q, deg=deg: y_rotation(deg)):
            r = fly(name, ctrl)
        out.append({**_fig(r, name, ctrl), "swing_deg": deg})
    return out


def study_f2_actuator(progress) -> list[dict[str, Any]]:
    """SR-F/1's least-F2 root on the harness: the thesis's actuator (1 N m/s, bound lifted), the
    thesis's and the designed gains; the vehicle's actuator over the F2_KW x F2_KQ grid."""
    sr = _sail_readings()
    name = "SR-F/1"
    v = cl.load_vehicle("sail_B").torque_actuator
    out = []
    jobs: list[tuple[str, Any, float | None]] = [("thesis", sr.THESIS_SR_GAINS, 1e6 * v.max_torque_Nm),
                                                 ("designed", None, 1e6 * v.max_torque_Nm), ("designed", None, None)]
    base = None
    for label, gains, bound in progress(jobs, "least F2"):
        ctx = torque_bound(bound) if bound is not None else contextlib.nullcontext()
        with ctx:
            f = sr.fly_plan(name, "F2", gains)
        if label == "designed" and bound is None:
            base = (f["k_w_per_s"], f["k_q_per_s2"])
        out.append(_plan_fig(f, label, 1.0, 1.0, bound))
    assert base is not None
    for a, b in progress([(a, b) for a in F2_KW for b in F2_KQ], "least F2 grid"):
        f = sr.fly_plan(name, "F2", (a * base[0], b * base[1]))
        out.append(_plan_fig(f, "designed", a, b, None))
    return out


def _plan_fig(f: dict[str, Any], gains: str, a: float, b: float, bound: float | None) -> dict[str, Any]:
    return {"case": f["case"], "gains": gains, "k_w_factor": a, "k_q_factor": b, "k_w_per_s": f["k_w_per_s"],
            "k_q_per_s2": f["k_q_per_s2"], "torque_bound_nm": bound, "in_nms": f["in_nms"],
            "ratio": f["ratio_to_thesis"], "meets": bool(f["meets"]), "final_q_error_max": f["final_q_error_max"],
            "peak_torque_nm": f["peak_torque_nm"], "join_in_nms": f["plan"]["join_in_nms"],
            "path_in_nms": f["plan"]["path_in_nms"], "zeta_rad_s": f["plan"]["zeta_rad_s"]}


class PureSpinTracker:
    """The thesis's PD law (eq 4.80, no gyroscopic term, no integral, no feed-forward) tracking the
    P.S. benchmark's reference q_d(t) = q_g (x) exp(v (t - T + tau) e_x), w_d = v e_x (+ the RTN
    frame's rate) from t = 0 on the harness side; `sign` "short": the short-way error (as the flight
    module), "vector": the vector part of q_d* (x) q as eq 4.81 prints it. Counts the sign
    changes of the error's scalar part (`flips`). Command limited per axis at u_max, du_max dt."""

    def __init__(self, J, gains: tuple[float, float], dt: float, u_max: float, du_max: float, q_g, v: float,
                 t_sw: float, sign: str) -> None:
        if sign not in ("short", "vector"):
            raise ValueError(f"sign must be 'short' or 'vector', not {sign!r}")
        self.J, (self.k_w, self.k_q), self.dt = np.asarray(J, float), gains, dt
        self.u_max, self.du_max, self.q_g, self.v, self.t_sw, self.sign = u_max, du_max, np.asarray(q_g, float), v, t_sw, sign
        self.u, self.flips, self._s = np.zeros(3), 0, None

    def error(self, q_rel: np.ndarray, q_d: np.ndarray) -> np.ndarray:
        qe = cl.quat_mul(cl.quat_conj(q_d / np.linalg.norm(q_d)), q_rel / np.linalg.norm(q_rel))
        s = bool(qe[0] >= 0.0)
        if self._s is not None and s != self._s:
            self.flips += 1
        self._s = s
        return np.asarray(qe[1:] if (s or self.sign == "vector") else -qe[1:], dtype=float)

    def __call__(self, t_s: float, m):
        from pyharness.reference.control import limit
        q_rel = cl.quat_mul(cl.quat_conj(m.q_rtn_to_inertial), m.q)
        w_off = cl.quat_rotate(cl.quat_conj(m.q), m.w_oi_I_rad_s)
        h = 0.5 * self.v * (t_s - self.t_sw)
        q_d = cl.quat_mul(self.q_g, np.array([math.cos(h), math.sin(h), 0.0, 0.0]))
        w_e = m.w_B_rad_s - (np.array([self.v, 0.0, 0.0]) + w_off)
        u = -self.J * (self.k_w * w_e + self.k_q * self.error(q_rel, q_d))
        self.u = limit(u, self.u, self.dt, self.u_max, self.du_max)
        return self.u.copy()


def fly_pure_spin_harness(name: str, sign: str) -> dict[str, Any]:
    """The tables' P.S. scenario of `name` (`pure_spin_run_args`: goal, designed gains and tau)
    flown by `PureSpinTracker`; IN and final errors against the goal's spin at T."""
    from pyharness.plan_bench import _Commanded, _ConfigProbe
    from pyharness.plant import Plant, initial_state, simulate
    sc, args = ts.pure_spin_run_args(name)
    probe = _ConfigProbe(None)
    try:
        cl.run(sc, "spintarget", keep_record=False, binding=probe, **args)  # type: ignore[arg-type]
    except _Commanded:
        pass
    cfg, vehicle, v = probe.cfg, cl.load_vehicle(sc.vehicle), float(sc.spin_v)
    tau = float(cfg["tau"])
    ctrl = PureSpinTracker(cfg["J"], args["gains"], 0.1, float(cfg["u_max"]), float(cfg["du_max"]), sc.qf, v,
                           sc.T_s - tau, sign)
    state = initial_state(vehicle, q=sc.q0, altitude_m=sc.altitude_m, inclination_rad=sc.inclination_rad,
                          arg_lat_rad=sc.arg_lat_rad)
    cl.orbit_frame_start(state, sc.q0)   # q0 relative to the RTN frame, co-rotating, then the spin
    state.w_B_rad_s = state.w_B_rad_s + np.array([v, 0.0, 0.0])
    rec = cl._relative_to_orbit(simulate(Plant(vehicle, state), cl.make_environment(vehicle, "full"), ctrl, sc.T_s,
                                         control_dt_s=0.1, substeps=2))
    h = 0.5 * v * tau
    target = cl.quat_mul(np.asarray(sc.qf, float), np.array([math.cos(h), math.sin(h), 0.0, 0.0]))
    qT = rec.q[-1] if float(rec.q[-1] @ target) >= 0.0 else -rec.q[-1]
    u = rec.control_torque_Nm
    th = _thesis(name, "spintarget")
    IN = float(rec.accumulated_torque_Nms[-1])
    return {"case": name, "sign": sign, "in_nms": IN, "ratio": _ratio(IN, th), "thesis_in_nms": th,
            "final_q_error_max": float(np.max(np.abs(qT - target))), "sign_changes": int(ctrl.flips),
            "body_x_torque_nms": float(np.abs(u[:, 0]).sum() * 0.1),
            "transverse_torque_nms": float(np.linalg.norm(u[:, 1:], axis=1).sum() * 0.1)}


def study_ps_sign(progress) -> list[dict[str, Any]]:
    return [fly_pure_spin_harness(n, s) for n, s in progress([(n, s) for n in ("SR-D/1", "SR-D/2")
                                                              for s in ("short", "vector")], "P.S. error sign")]


def study_ps_bound(progress) -> list[dict[str, Any]]:
    out = []
    for name, b in progress([(n, b) for n in ("SR-D/1", "SR-D/2") for b in PS_BOUNDS_NM], "P.S. torque bound"):
        with torque_bound(b):
            r = ts.fly_pure_spin(name, gains=ts.THESIS_PS_GAINS)[0]
        u = r.record.control_torque_Nm
        out.append({**_fig(r, name, "spintarget"), "torque_bound_nm": b,
                    "mean_torque_nm": float(np.linalg.norm(u, axis=1).mean())})
    return out


# ---------------------------------------------------------------------------------------------
# output

def _f(x: float | None, digits: int = 4) -> str:
    if x is None:
        return "-"
    return f"{x:,.0f}" if abs(x) >= 1000 else f"{x:.{digits}g}"


def _fr(x: float, ratio: float | None, meets: bool = True) -> str:
    return f"{_f(x)} ({'-' if ratio is None else f'{ratio:.2f}'}){'' if meets else ' *'}"


def markdown(out: dict[str, Any]) -> str:
    lines: list[str] = []
    if "impulse" in out:
        lines += ["| case | swing [rad] | J1 v | least impulse 2 J1 v sin(θ/2) | thesis S.R. / J1 v | thesis S.R. / bound | "
                  "ours S.R. / bound | thesis P.S. / J1 v | thesis P.S. / bound | ours P.S. / bound |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for r in out["impulse"]:
            lines.append(f"| {r['case']} | {r['swing_rad']:.3f} | {_f(r['j1v_nms'])} | {_f(r['least_impulse_nms'])} | "
                         f"{_f(r['thesis_sr_over_j1v'], 3)} | {_f(r['thesis_sr_over_bound'], 3)} | {_f(r['ours_sr_over_bound'], 3)} | "
                         f"{_f(r['thesis_ps_over_j1v'], 3)} | {_f(r['thesis_ps_over_bound'], 3)} | {_f(r['ours_ps_over_bound'], 3)} |")
        lines.append("")
    if "integrands" in out:
        keys = ("two", "one", "max", "plus_d", "minus_d", "sum_d")
        lines += ["| case | run | thesis | " + " | ".join(keys) + " |", "| --- | --- | --- |" + " --- |" * len(keys)]
        for r in out["integrands"]:
            lines.append(f"| {r['case']} | {'S.R.' if r['controller'] == 'spin' else 'P.S.'} | {_f(r['thesis_in_nms'])} | "
                         + " | ".join(_fr(r[f'{k}_nms'], r[f'{k}_ratio']) for k in keys) + " |")
        for ctrl in ("spin", "spintarget"):
            rs = [r for r in out["integrands"] if r["controller"] == ctrl and r["thesis_in_nms"] is not None]
            lines.append(f"| within 1.5x | {'S.R.' if ctrl == 'spin' else 'P.S.'} | {len(rs)} | "
                         + " | ".join(str(sum(in_band(r[f'{k}_ratio']) for r in rs)) for k in keys) + " |")
        lines.append("")
    for key, label in (("flip", "flip"), ("scalar_last", "scalar last"), ("f_swing", "F swing")):
        if key in out:
            lines += [f"| case | {label} | run | IN (ours / thesis) | peak per-axis torque [N m] |", "| --- | --- | --- | --- | --- |"]
            for r in out[key]:
                tag = r.get("flip_axis") or (f"{r['swing_deg']:g} deg" if "swing_deg" in r else f"swing {r['swing_rad']:.3f}")
                lines.append(f"| {r['case']} | {tag} | {'S.R.' if r['controller'] == 'spin' else 'P.S.'} | "
                             f"{_fr(r['in_nms'], r['ratio'], r['meets'])} | {r['peak_torque_nm']:.3g} |")
            lines.append("")
    if "f2_actuator" in out:
        lines += ["| case | gains | k_w x, k_q x | torque bound [N m] | IN (ours / thesis) | peak [N m] | final max \\|Δq\\| |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        for r in out["f2_actuator"]:
            lines.append(f"| {r['case']} | {r['gains']} | {r['k_w_factor']:g}, {r['k_q_factor']:g} | "
                         f"{'10 (vehicle)' if r['torque_bound_nm'] is None else _f(r['torque_bound_nm'])} | "
                         f"{_fr(r['in_nms'], r['ratio'], r['meets'])} | {r['peak_torque_nm']:.3g} | {r['final_q_error_max']:.1e} |")
        lines.append("")
    if "ps_sign" in out:
        lines += ["| case | error | IN (ours / thesis) | sign changes | body-x torque | transverse torque | final max \\|Δq\\| |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        for r in out["ps_sign"]:
            lines.append(f"| {r['case']} | {r['sign']} | {_fr(r['in_nms'], r['ratio'])} | {r['sign_changes']} | "
                         f"{_f(r['body_x_torque_nms'])} | {_f(r['transverse_torque_nms'])} | {r['final_q_error_max']:.1e} |")
        lines.append("")
    if "ps_bound" in out:
        lines += ["| case | torque bound [N m] | IN (ours / thesis) | mean \\|N\\| [N m] |", "| --- | --- | --- | --- |"]
        for r in out["ps_bound"]:
            lines.append(f"| {r['case']} | {r['torque_bound_nm']:g} | {_fr(r['in_nms'], r['ratio'], r['meets'])} | "
                         f"{r['mean_torque_nm']:.3g} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=COMMAND, description=__doc__.splitlines()[0])
    ap.add_argument("--studies", default=",".join(STUDIES), help="comma-separated (or all): " + ", ".join(STUDIES))
    ap.add_argument("--json", default=None, help="write the JSON object to this file")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    studies = pick_names(a.studies, STUDIES, "--studies", what="study name")
    out_path = check_output_file(a.json, "--json") if a.json is not None else None   # before the runs
    from tqdm import tqdm

    def progress(jobs, desc):
        return tqdm(jobs, desc=desc, disable=a.no_progress, file=sys.stderr, leave=False)

    out: dict[str, Any] = {}
    runs = study_tables(SAIL_B, progress) if {"impulse", "integrands"} & set(studies) else {}
    if "impulse" in studies:
        out["impulse"] = study_impulse(runs)
    if "integrands" in studies:
        out["integrands"] = study_integrands(runs)
    table = {"flip": study_flip, "scalar_last": study_scalar_last, "f_swing": study_f_swing,
             "f2_actuator": study_f2_actuator, "ps_sign": study_ps_sign, "ps_bound": study_ps_bound}
    for s in studies:
        if s in table:
            out[s] = table[s](progress)
    if out_path is not None:
        write_json(out_path, COMMAND, {"status": "ok", "band": BAND, **out})
    print(markdown(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(run_tool(COMMAND, main))
