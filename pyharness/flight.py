"""Thin wrapper over the compiled C flight library (cffi API mode).

numpy in, numpy out; every non-zero `gs_status_t` becomes a `GeoslewError` naming the C
function and the status. `FLOAT` wraps the float32 flight build, `SOFT` the float32 build
with the integer kernels of cores without an FPU (GS_SOFT_KERNELS: what Cortex-M3 runs),
`DOUBLE` the GS_REAL_DOUBLE build used for error studies. Raw `ffi`/`lib` stay reachable
for tests.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType
from typing import Any, Sequence

import numpy as np

from pyharness import _geoslew_d, _geoslew_f, _geoslew_s

ArrayLike = Sequence[float] | np.ndarray


class GeoslewError(RuntimeError):
    """A geoslew C function returned an error status."""

    def __init__(self, func: str, status: int, name: str, text: str) -> None:
        super().__init__(f"{func}: {text} ({name})")
        self.func = func
        self.status = status
        self.name = name


class Binding:
    """One compiled build of the C library (float or double gs_real_t)."""

    def __init__(self, module: ModuleType, dtype: type) -> None:
        self.ffi = module.ffi
        self.lib = module.lib
        self.dtype = np.dtype(dtype)
        self.ctype = "float" if self.dtype == np.float32 else "double"
        self._names = {getattr(self.lib, n): n for n in dir(self.lib) if n in ("GS_OK", "GS_PENDING") or n.startswith("GS_ERR_")}

    # -- plumbing -------------------------------------------------------------
    def status_name(self, status: int) -> str:
        return self._names.get(status, f"status {status}")

    def check(self, func: str, status: int) -> None:
        if status != 0:
            text = self.ffi.string(self.lib.gs_status_str(status)).decode()
            raise GeoslewError(func, int(status), self.status_name(status), text)

    def array(self, values: ArrayLike | float, n: int | None = None) -> np.ndarray:
        a = np.ascontiguousarray(np.asarray(values, dtype=np.float64).astype(self.dtype))
        if n is not None and a.shape != (n,):
            raise ValueError(f"expected {n} values, got shape {a.shape}")
        return a

    def ptr(self, a: np.ndarray) -> Any:
        return self.ffi.cast(f"{self.ctype} *", self.ffi.from_buffer(a))

    def call(self, func: str, *args: Any) -> None:
        self.check(func, getattr(self.lib, func)(*args))

    def _unary(self, func: str, x: ArrayLike, n_in: int, n_out: int, *extra: Any) -> np.ndarray:
        a = self.array(x, n_in)
        out = np.zeros(n_out, dtype=self.dtype)
        self.call(func, self.ptr(a), *extra, self.ptr(out))
        return out.astype(np.float64)

    # -- quat -----------------------------------------------------------------
    def quat_mul(self, p: ArrayLike, q: ArrayLike) -> np.ndarray:
        a, b = self.array(p, 4), self.array(q, 4)
        out = np.zeros(4, dtype=self.dtype)
        self.call("gs_quat_mul", self.ptr(a), self.ptr(b), self.ptr(out))
        return out.astype(np.float64)

    def quat_conj(self, q: ArrayLike) -> np.ndarray:
        return self._unary("gs_quat_conj", q, 4, 4)

    def quat_normalize(self, q: ArrayLike) -> np.ndarray:
        return self._unary("gs_quat_normalize", q, 4, 4)

    def quat_exp(self, v: ArrayLike) -> np.ndarray:
        return self._unary("gs_quat_exp", v, 3, 4)

    def quat_log(self, q: ArrayLike, branch: int = 0) -> np.ndarray:
        a = self.array(q, 4)
        out = np.zeros(3, dtype=self.dtype)
        self.call("gs_quat_log", self.ptr(a), int(branch), self.ptr(out))
        return out.astype(np.float64)

    def quat_rotate(self, q: ArrayLike, v: ArrayLike) -> np.ndarray:
        a, b = self.array(q, 4), self.array(v, 3)
        out = np.zeros(3, dtype=self.dtype)
        self.call("gs_quat_rotate", self.ptr(a), self.ptr(b), self.ptr(out))
        return out.astype(np.float64)

    def quat_to_dcm(self, q: ArrayLike) -> np.ndarray:
        return self._unary("gs_quat_to_dcm", q, 4, 9).reshape(3, 3)

    def quat_error(self, q_d: ArrayLike, q: ArrayLike) -> np.ndarray:
        a, b = self.array(q_d, 4), self.array(q, 4)
        out = np.zeros(4, dtype=self.dtype)
        self.call("gs_quat_error", self.ptr(a), self.ptr(b), self.ptr(out))
        return out.astype(np.float64)

    def quat_angle(self, p: ArrayLike, q: ArrayLike) -> float:
        a, b = self.array(p, 4), self.array(q, 4)
        out = self.ffi.new(f"{self.ctype} *")
        self.call("gs_quat_angle", self.ptr(a), self.ptr(b), out)
        return float(out[0])

    def quat_from_cone_clock(self, cone: float, clock: float) -> np.ndarray:
        out = np.zeros(4, dtype=self.dtype)
        self.call("gs_quat_from_cone_clock", cone, clock, self.ptr(out))
        return out.astype(np.float64)

    # -- references -----------------------------------------------------------
    def natural(self, J1: float, Js: float, w0: ArrayLike, q_i: ArrayLike = (1, 0, 0, 0)) -> "Reference":
        cfg = self.ffi.new("gs_natural_cfg_t *")
        cfg.J1, cfg.Js = J1, Js
        cfg.w0 = list(self.array(w0, 3))
        cfg.q_i = list(self.array(q_i, 4))
        inst = self.ffi.new("gs_natural_t *")
        self.call("gs_natural_init", inst, cfg)
        return Reference(self, inst, "natural")

    def spin(self, v: float, zeta: float, psi: float, beta: float, q_i: ArrayLike = (1, 0, 0, 0)) -> "Reference":
        cfg = self.ffi.new("gs_spin_cfg_t *")
        cfg.v, cfg.zeta, cfg.psi, cfg.beta = v, zeta, psi, beta
        cfg.q_i = list(self.array(q_i, 4))
        inst = self.ffi.new("gs_spin_t *")
        self.call("gs_spin_init", inst, cfg)
        return Reference(self, inst, "spin")

    def spin_from_natural(self, J1: float, Js: float, w0: ArrayLike, q_i: ArrayLike = (1, 0, 0, 0)) -> dict[str, Any]:
        a, b = self.array(w0, 3), self.array(q_i, 4)
        out = self.ffi.new("gs_spin_cfg_t *")
        self.call("gs_spin_from_natural", J1, Js, self.ptr(a), self.ptr(b), out)
        return {"v": out.v, "zeta": out.zeta, "psi": out.psi, "beta": out.beta, "q_i": np.array(list(out.q_i))}

    def purespin_eval(self, w: ArrayLike, q0: ArrayLike, t: float) -> np.ndarray:
        a, b = self.array(w, 3), self.array(q0, 4)
        out = np.zeros(4, dtype=self.dtype)
        self.call("gs_purespin_eval", self.ptr(a), self.ptr(b), t, self.ptr(out))
        return out.astype(np.float64)

    # -- planner --------------------------------------------------------------
    def _cone(self, dst: Any, cone: "Cone | None") -> None:
        if cone is None:
            dst.kind = self.lib.GS_CONE_NONE
            return
        dst.kind = self.lib.GS_CONE_KEEP_OUT if cone.kind == "keep-out" else self.lib.GS_CONE_KEEP_IN
        dst.boresight_B = list(self.array(cone.boresight_B, 3))
        dst.axis_R = list(self.array(cone.axis_R, 3))
        dst.half_angle = float(cone.half_angle_rad)

    def plan_natural(self, J1: float, Js: float, q_i: ArrayLike, q_f: ArrayLike, T: float,
                     w_max: float, cone: "Cone | None" = None) -> dict[str, Any]:
        """Least-energy natural motion reaching q_f at T (see include/geoslew/plan.h)."""
        req = self._natural_req(J1, Js, q_i, q_f, T, w_max, cone)
        out = self.ffi.new("gs_plan_natural_out_t *")
        self.call("gs_plan_natural", req, out)
        return self._natural_out(out)

    def _natural_req(self, J1: float, Js: float, q_i: ArrayLike, q_f: ArrayLike, T: float,
                     w_max: float, cone: "Cone | None" = None) -> Any:
        req = self.ffi.new("gs_plan_natural_req_t *")
        req.J1, req.Js, req.T, req.w_max = J1, Js, T, w_max
        req.q_i = list(self.array(q_i, 4))
        req.q_f = list(self.array(q_f, 4))
        self._cone(req.cone, cone)
        return req

    def _natural_out(self, out: Any) -> dict[str, Any]:
        return {
            "w0": np.array(list(out.w0)), "q_T": np.array(list(out.q_T)),
            "angle_error_rad": float(out.angle_error), "energy_J": float(out.energy),
            "cone_margin_rad": float(out.cone_margin), "roots_found": int(out.roots_found),
            "iterations": int(out.iterations), "evaluations": int(out.evaluations), "branch": int(out.branch),
        }

    def plan_spin(self, J: ArrayLike, v: float | None, q_i: ArrayLike, T: float, w_max: float,
                  q_f: ArrayLike | None = None, axis: ArrayLike | None = None,
                  cone: "Cone | None" = None, cost: str = "F2", w_start: ArrayLike = (0.0, 0.0, 0.0),
                  w_end: ArrayLike = (0.0, 0.0, 0.0)) -> dict[str, Any]:
        """Least-F2 spin-repointing plan; v=None frees the spin rate; axis= for a sail target;
        cost="effort" minimises sqrt(T F2) + |J (w(0) - w_start)| + |J (w(T) - w_end)|."""
        req = self._spin_req(J, v, q_i, T, w_max, q_f, axis, cone, cost, w_start, w_end)
        out = self.ffi.new("gs_plan_spin_out_t *")
        self.call("gs_plan_spin", req, out)
        return self._spin_out(out)

    def _spin_req(self, J: ArrayLike, v: float | None, q_i: ArrayLike, T: float, w_max: float,
                  q_f: ArrayLike | None = None, axis: ArrayLike | None = None,
                  cone: "Cone | None" = None, cost: str = "F2", w_start: ArrayLike = (0.0, 0.0, 0.0),
                  w_end: ArrayLike = (0.0, 0.0, 0.0)) -> Any:
        if cost not in ("F2", "effort"):
            raise ValueError(f"cost must be F2 or effort, not {cost!r}")
        if (q_f is None) == (axis is None):
            raise ValueError("give exactly one of q_f and axis")
        req = self.ffi.new("gs_plan_spin_req_t *")
        req.J = list(self.array(J, 3))
        req.v = 0.0 if v is None else v
        req.v_free = 1 if v is None else 0
        req.q_i = list(self.array(q_i, 4))
        req.T, req.w_max = T, w_max
        if axis is not None:
            req.target = self.lib.GS_TARGET_AXIS
            req.axis_R = list(self.array(axis, 3))
            req.q_f = [1.0, 0.0, 0.0, 0.0]
        else:
            req.target = self.lib.GS_TARGET_ATTITUDE
            req.q_f = list(self.array(q_f, 4))
        self._cone(req.cone, cone)
        req.cost = self.lib.GS_PLAN_COST_EFFORT if cost == "effort" else self.lib.GS_PLAN_COST_F2
        req.w_start = list(self.array(w_start, 3))
        req.w_end = list(self.array(w_end, 3))
        return req

    def _spin_out(self, out: Any) -> dict[str, Any]:
        return {
            "v": float(out.v), "zeta": float(out.zeta), "psi": float(out.psi), "beta": float(out.beta),
            "q_T": np.array(list(out.q_T)), "angle_error_rad": float(out.angle_error), "F2": float(out.F2),
            "effort_Nms": float(out.effort),
            "cone_margin_rad": float(out.cone_margin), "roots_found": int(out.roots_found),
            "iterations": int(out.iterations), "evaluations": int(out.evaluations), "branch": int(out.branch),
        }

    # -- resumable planner (gs_planner_*) -----------------------------------------------------
    def planner_natural(self, *args: Any, **kw: Any) -> "Planner":
        """A begun natural-motion planner (arguments as plan_natural); raises on a bad request."""
        p = Planner(self, "natural")
        self.call("gs_planner_begin_natural", p.ptr, self._natural_req(*args, **kw))
        return p

    def planner_spin(self, *args: Any, **kw: Any) -> "Planner":
        """A begun spin planner (arguments as plan_spin); raises on a bad request."""
        p = Planner(self, "spin")
        self.call("gs_planner_begin_spin", p.ptr, self._spin_req(*args, **kw))
        return p


    # -- tracking law and flight module (track.h, fsw.h) -------------------------
    def _track_cfg(self, J: ArrayLike, k_w: float, k_q: float, u_max: float, du_max: float,
                   coast_off: float = 0.0, coast_on: float = 0.0) -> Any:
        cfg = self.ffi.new("gs_track_cfg_t *")
        cfg.J = list(self.array(J, 3))
        cfg.k_w, cfg.k_q, cfg.u_max, cfg.du_max = k_w, k_q, u_max, du_max
        cfg.coast_off, cfg.coast_on = coast_off, coast_on
        return cfg

    def track_pd(self, J: ArrayLike, k_w: float, k_q: float, q: ArrayLike, w: ArrayLike,
                 q_d: ArrayLike, w_d: ArrayLike) -> tuple[np.ndarray, float, float]:
        """Raw PD torque of eq 4.80 (short way), |w - w_d| and the error angle."""
        cfg = self._track_cfg(J, k_w, k_q, 1.0, 1.0)
        a, b, c, d = self.array(q, 4), self.array(w, 3), self.array(q_d, 4), self.array(w_d, 3)
        u = np.zeros(3, dtype=self.dtype)
        we, ang = self.ffi.new(f"{self.ctype} *"), self.ffi.new(f"{self.ctype} *")
        self.call("gs_track_pd", cfg, self.ptr(a), self.ptr(b), self.ptr(c), self.ptr(d), self.ptr(u), we, ang)
        return u.astype(np.float64), float(we[0]), float(ang[0])

    def track_limit(self, u_cmd: ArrayLike, u_prev: ArrayLike, dt: float, u_max: float,
                    du_max: float) -> tuple[np.ndarray, int]:
        """Per-axis saturation then torque-rate limit; returns (u, bit mask of limited axes)."""
        cfg = self._track_cfg((1.0, 1.0, 1.0), 0.0, 0.0, u_max, du_max)
        a, b = self.array(u_cmd, 3), self.array(u_prev, 3)
        u = np.zeros(3, dtype=self.dtype)
        mask = self.ffi.new("int32_t *")
        self.call("gs_track_limit", cfg, self.ptr(a), self.ptr(b), dt, self.ptr(u), mask)
        return u.astype(np.float64), int(mask[0])

    def fsw(self, **cfg: Any) -> "Fsw":
        """A flight-module instance; keyword arguments are gs_fsw_cfg_t fields."""
        return Fsw(self, **cfg)

    # -- build report (build_info.h) -------------------------------------------
    def build_info(self) -> dict[str, Any]:
        """gs_build_info and gs_sizeof of this build: version, real type, kernels, struct sizes."""
        info = self.ffi.new("gs_build_info_t *")
        self.call("gs_build_info", info)
        n = self.ffi.new("uint32_t *")
        sizes = []
        for type_id in range(1, int(info.sizeof_count) + 1):
            self.call("gs_sizeof", type_id, n)
            sizes.append(int(n[0]))
        return {"version": f"{info.version_major}.{info.version_minor}.{info.version_patch}",
                "real_double": bool(info.real_double), "fixed_kernels": bool(info.fixed_kernels),
                "sizeof_real": int(info.sizeof_real), "sizeof": sizes}

    def asym(self, J: ArrayLike, w0: ArrayLike, q_i: ArrayLike = (1, 0, 0, 0)) -> "AsymReference":
        """Torque-free motion of any rigid body (asym.h, docs/derivations.md §9): J principal inertias."""
        cfg = self.ffi.new("gs_asym_cfg_t *")
        cfg.J = list(self.array(J, 3))
        cfg.w0 = list(self.array(w0, 3))
        cfg.q_i = list(self.array(q_i, 4))
        inst = self.ffi.new("gs_asym_t *")
        self.call("gs_asym_init", inst, cfg)
        return AsymReference(self, inst, "asym")

    def plan_asym(self, J: ArrayLike, q_i: ArrayLike, q_f: ArrayLike, T: float, w_max: float,
                  cone: "Cone | None" = None) -> dict[str, Any]:
        """Least-energy natural motion for any body (plan_asym.h, one-shot gs_plan_asym)."""
        req = self.ffi.new("gs_plan_asym_req_t *")
        req.J = list(self.array(J, 3))
        req.q_i, req.q_f = list(self.array(q_i, 4)), list(self.array(q_f, 4))
        req.T, req.w_max = T, w_max
        self._cone(req.cone, cone)
        out = self.ffi.new("gs_plan_asym_out_t *")
        self.call("gs_plan_asym", req, out)
        return {"w0": np.array(list(out.w0)), "q_T": np.array(list(out.q_T)),
                "angle_error": float(out.angle_error), "energy": float(out.energy),
                "cone_margin": float(out.cone_margin), "roots_found": int(out.roots_found),
                "iterations": int(out.iterations), "evaluations": int(out.evaluations)}

    def eigen(self, J: ArrayLike, u_max: float, du_max: float, q_i: ArrayLike, q_f: ArrayLike, T: float,
              frac: float = 1.0) -> "EigenProfile":
        """Eigen-axis rate-limited bang-coast-bang profile (eigen.h, gs_eigen_design)."""
        req = self.ffi.new("gs_eigen_req_t *")
        req.J = list(self.array(J, 3))
        req.u_max, req.du_max, req.frac = u_max, du_max, frac
        req.q_i, req.q_f = list(self.array(q_i, 4)), list(self.array(q_f, 4))
        req.T = T
        inst = self.ffi.new("gs_eigen_t *")
        self.call("gs_eigen_design", req, inst)
        return EigenProfile(self, inst)

@dataclass(frozen=True)
class Cone:
    """Attitude constraint: body boresight outside ("keep-out") or inside ("keep-in") a cone
    of half angle `half_angle_rad` about `axis_R` (reference frame), over the whole plan."""

    kind: str
    boresight_B: tuple[float, float, float]
    axis_R: tuple[float, float, float]
    half_angle_rad: float

    def __post_init__(self) -> None:
        if self.kind not in ("keep-out", "keep-in"):
            raise ValueError(f"cone kind must be keep-out or keep-in, not {self.kind!r}")



@dataclass
class Reference:
    """An initialised natural-motion or spin-repointing reference (C instance)."""

    binding: Binding
    inst: Any
    kind: str

    def eval(self, t: float | ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Direct evaluation at each t: (q (N,4), w (N,3)); scalar t gives (4,), (3,)."""
        b = self.binding
        ts = np.atleast_1d(np.asarray(t, dtype=np.float64))
        q = np.zeros((ts.size, 4), dtype=b.dtype)
        w = np.zeros((ts.size, 3), dtype=b.dtype)
        fn = getattr(b.lib, f"gs_{self.kind}_eval")
        for k, tk in enumerate(ts):
            b.check(f"gs_{self.kind}_eval", fn(self.inst, float(tk), b.ptr(q[k]), b.ptr(w[k])))
        if np.ndim(t) == 0:
            return q[0].astype(np.float64), w[0].astype(np.float64)
        return q.astype(np.float64), w.astype(np.float64)

    def sample_grid(self, t0: float, dt: float, n: int) -> tuple[np.ndarray, np.ndarray]:
        """n samples on t0 + k dt through the recurrence path."""
        b = self.binding
        q = np.zeros((n, 4), dtype=b.dtype)
        w = np.zeros((n, 3), dtype=b.dtype)
        b.call(f"gs_{self.kind}_sample_grid", self.inst, t0, dt, n, b.ptr(q), b.ptr(w))
        return q.astype(np.float64), w.astype(np.float64)

    def torque(self, J: ArrayLike, t: float) -> np.ndarray:
        b = self.binding
        a = b.array(J, 3)
        out = np.zeros(3, dtype=b.dtype)
        b.call("gs_spin_torque", self.inst, b.ptr(a), t, b.ptr(out))
        return out.astype(np.float64)

    def f2(self, J: ArrayLike, T: float) -> float:
        b = self.binding
        a = b.array(J, 3)
        out = b.ffi.new(f"{b.ctype} *")
        b.call("gs_spin_f2", self.inst, b.ptr(a), T, out)
        return float(out[0])

    @property
    def t_max(self) -> float:
        return float(self.inst.motion.t_max)


#: gs_fsw_cfg_t defaults (nanosat wheels of Table 4.2, 10 Hz, tau = 20 s, no coast/desat).
FSW_DEFAULTS: dict[str, Any] = {
    "J_plan": (0.0, 0.0, 0.0), "dt": 0.1, "k_w_qf": 0.2095, "k_q_qf": 0.0222,
    "k_w_track": 1.81, "k_q_track": 0.83, "u_max": 1e-3, "du_max": 1e-2, "h_max": 7e-3,
    "w_max": 0.2, "tau": 20.0, "spinup_frac": 0.5, "track_err_max": 0.0, "coast_off": 0.0,
    "coast_on": 0.0, "k_desat": 0.0, "dipole_max": 0.0, "h_wd": (0.0, 0.0, 0.0),
    "max_missed": 5, "orbital_frame": 0,
    # planning out of the control step: work units per step (0: GS_FSW_PLAN_BUDGET_DEFAULT)
    "plan_budget": 0,
    "k_i_qf": 0.0, "k_i_hold": 0.0, "i_max": 0.0, "i_zone": 0.0,
    "k_w_ref": 0.0, "k_q_ref": 0.0,   # TRACK-phase gains; 0: k_*_track (docs/derivations.md §19)
    "w_lim_qf": 0.0,   # saturation-aware quaternion feedback's rate bound; 0: off (docs/derivations.md §22)
    "ff_ref": 0,   # nonzero: the spin reference's own torque fed forward in TRACK; 0: off (docs/derivations.md §23)
}
#: Default gs_fsw_cmd_t.plan_reserve [s] per controller for a flight computer: the time from
#: the command to the start of the planned reference, sized for the nanosat manoeuvres'
#: planning work (at most ~210 units natural, ~250 spin at w_max T = 7.2 rad: ~105 and ~130
#: steps at the default budget of 2 units, GS_FSW_PLAN_BUDGET_DEFAULT, plus the planning
#: sub-steps) with margin (README, "Planning out of the control step"); the closed-form pure
#: spin needs only its sub-steps.
PLAN_RESERVE_S = {"qf": 0.0, "natural": 12.0, "spin": 16.0, "purespin": 0.5, "spintarget": 0.0, "eigen": 0.5}
#: natural motion of a body that is not axisymmetric about body x (fsw.h GS_FSW_AXI_TOL):
#: two axisymmetric seed plans, the continuation a stage of a forward evaluation per step
#: and the reference's staged set-up (plan_asym.h, asym.c), every Carlson RJ two duplication
#: steps a step (docs/derivations.md §16): NM-F..J take at most 303 steps at budget 2 on
#: either core (30.3 s at 10 Hz, README issue 10), hence 35 s
PLAN_RESERVE_ASYM_S = 35.0
#: fsw.h GS_FSW_AXI_TOL (float build): planning inertias within it are axisymmetric about x
FSW_AXI_TOL = 1.0e-5


def plans_asymmetric(J_plan: ArrayLike) -> bool:
    """True when the flight module's natural controller plans the asymmetric family for this
    planning inertia (|J2 - J3| > GS_FSW_AXI_TOL max(J2, J3), fsw.h)."""
    j = [float(x) for x in J_plan]
    return abs(j[1] - j[2]) > FSW_AXI_TOL * max(j[1], j[2])

CONTROLLERS = {"qf": 0, "natural": 1, "spin": 2, "purespin": 3, "spintarget": 4, "eigen": 5}
#: gs_fsw_cmd_t.execution (gs_fsw_exec_t): natural motion (issue 12), the sail family (issue 14).
EXECUTIONS = {"tau": 0, "optimal": 1}
PHASES = {0: "idle", 1: "qf", 2: "track", 3: "hold", 4: "spin", 5: "plan"}
FALLBACKS = {0: "none", 1: "plan", 2: "limits", 3: "tracking", 4: "plan_miss", 5: "plan_time"}
#: gs_plan_stage_t names (plan.h)
PLAN_STAGES = {0: "idle", 1: "setup", 2: "scan", 3: "refine", 4: "family", 5: "check", 6: "done"}


def plan_reserve_for(controller: str | int, plan_reserve: float | None) -> float:
    """gs_fsw_cmd_t.plan_reserve: the given one, else PLAN_RESERVE_S of the controller."""
    if plan_reserve is not None:
        return float(plan_reserve)
    names = {v: k for k, v in CONTROLLERS.items()}
    return PLAN_RESERVE_S.get(controller if isinstance(controller, str) else names.get(int(controller), "qf"), 0.0)


def fsw_config(**cfg: Any) -> dict[str, Any]:
    """gs_fsw_cfg_t fields: FSW_DEFAULTS updated by cfg; J (principal inertias) required."""
    vals = dict(FSW_DEFAULTS)
    unknown = set(cfg) - set(vals) - {"J"}
    if unknown:
        raise TypeError(f"unknown gs_fsw_cfg_t fields: {sorted(unknown)}")
    vals.update(cfg)
    if "J" not in vals:
        raise TypeError("J (principal inertias) is required")
    return vals


class Fsw:
    """gs_fsw_t instance (include/geoslew/fsw.h): init on construction, `command`, `step`.

    `step` never raises on a fault: it returns (status, out) where out is the raw
    gs_fsw_out_t (read fields directly: out.torque, out.phase, ...).
    """

    def __init__(self, binding: Binding, **cfg: Any) -> None:
        self.b = binding
        vals = fsw_config(**cfg)
        c = binding.ffi.new("gs_fsw_cfg_t *")
        for k, v in vals.items():
            if k in ("J", "J_plan", "h_wd"):
                setattr(c, k, [float(x) for x in v])
            else:
                setattr(c, k, v)
        self.cfg = c
        self.inst = binding.ffi.new("gs_fsw_t *")
        binding.call("gs_fsw_init", self.inst, c)
        self.inp = binding.ffi.new("gs_fsw_in_t *")
        self.inp.q_oi = [1.0, 0.0, 0.0, 0.0]
        self.out = binding.ffi.new("gs_fsw_out_t *")
        self._step = binding.lib.gs_fsw_step

    def reset(self) -> None:
        self.b.call("gs_fsw_reset", self.inst)

    def command(self, controller: str | int, q_f: ArrayLike, T: float, spin_v: float = 0.0,
                end: str = "rest", axis: ArrayLike | None = None, plan_reserve: float | None = None,
                execution: str = "tau") -> None:
        """Latch a manoeuvre; `axis` (spin controller) points body x along it instead of
        reaching q_f (GS_FSW_TARGET_AXIS: the sail family, spin phase free); `plan_reserve`
        [s] defaults to PLAN_RESERVE_S of the controller; `execution`: "tau" (the thesis's,
        default) or "optimal" (GS_FSW_EXEC_OPTIMAL: natural motion with feed-forward burns for
        the full T, docs/derivations.md §15; spin repointing with `axis` and end="spin", the
        sail family: burns in place of the reference's rate steps, §24)."""
        cmd = self.b.ffi.new("gs_fsw_cmd_t *")
        cmd.controller = CONTROLLERS[controller] if isinstance(controller, str) else int(controller)
        cmd.end = {"rest": 0, "spin": 1}[end]
        cmd.q_f = [float(x) for x in q_f]
        cmd.T, cmd.spin_v = T, spin_v
        if axis is not None:
            cmd.target = 1
            cmd.axis = [float(x) for x in axis]
        cmd.plan_reserve = plan_reserve_for(controller, plan_reserve)
        cmd.execution = EXECUTIONS[execution]
        self.b.call("gs_fsw_command", self.inst, cmd)

    def step(self, t_ms: int, q: ArrayLike, w: ArrayLike, h_w: ArrayLike = (0.0, 0.0, 0.0),
             b_B: ArrayLike = (0.0, 0.0, 0.0), q_oi: ArrayLike | None = None,
             w_oi_I: ArrayLike | None = None) -> tuple[int, Any]:
        i = self.inp
        i.t_ms = int(t_ms) & 0xFFFFFFFF
        i.q = [float(x) for x in q]
        i.w = [float(x) for x in w]
        i.h_w = [float(x) for x in h_w]
        i.b_B = [float(x) for x in b_B]
        if q_oi is not None:
            i.q_oi = [float(x) for x in q_oi]
        if w_oi_I is not None:
            i.w_oi_I = [float(x) for x in w_oi_I]
        st = int(self._step(self.inst, i, self.out))
        return st, self.out

ASYM_KINDS = {0: "asym", 1: "spin", 2: "axisym"}


class AsymReference(Reference):
    """An initialised asymmetric-body motion (gs_asym_t); eval only (no grid path)."""

    @property
    def t_max(self) -> float:
        return float(self.inst.t_max)

    @property
    def family(self) -> str:
        """Which closed form the C chose: asym (elliptic), spin or axisym."""
        return ASYM_KINDS[int(self.inst.kind)]

    @property
    def mc(self) -> float:
        """Complementary parameter m' of the rate motion (1 for spin/axisym)."""
        return float(self.inst.mc)


FLOAT = Binding(_geoslew_f, np.float32)
#: float32 with GS_SOFT_KERNELS: the integer math and stepper kernels that Cortex-M3 runs
SOFT = Binding(_geoslew_s, np.float32)
DOUBLE = Binding(_geoslew_d, np.float64)


# --------------------------------------------------------------------------- se2 (issue 15)
SE2_REGIMES = {0: "circulating", 1: "oscillating"}


def _se2_sol_dict(s: Any) -> dict[str, Any]:
    return dict(H=float(s.H), M=float(s.M), c=float(s.c), cost=float(s.cost),
                regime=SE2_REGIMES.get(int(s.regime), "?"), branch=int(s.branch), mp=float(s.mp),
                nhalf=int(s.nhalf), r=float(s.r), scale=float(s.scale), sv=int(s.sv), sr=int(s.sr),
                family=int(s.family), l0=[float(x) for x in s.l0])


class Se2:
    """SE(2) robot of the C library (se2.h) through one binding: motions, planner, reach, unit speed."""

    def __init__(self, binding: Binding) -> None:
        self.b = binding
        self.ffi, self.lib = binding.ffi, binding.lib

    def _state(self, st: Any) -> dict[str, float]:
        return dict(X=float(st.X), Y=float(st.Y), theta=float(st.theta), v=float(st.v), omega=float(st.omega))

    def _sample(self, mo: Any, tau: ArrayLike) -> dict[str, np.ndarray]:
        st = self.ffi.new("gs_se2_state_t *")
        rows = []
        for t in np.atleast_1d(np.asarray(tau, dtype=float)):
            self.b.call("gs_se2_motion_eval", mo, float(t), st)
            rows.append((st.X, st.Y, st.theta, st.v, st.omega))
        a = np.array(rows, dtype=float).reshape(-1, 5)
        return dict(X=a[:, 0], Y=a[:, 1], theta=a[:, 2], v=a[:, 3], omega=a[:, 4])

    def motion(self, H: float, M: float, c: float, tau: ArrayLike, T: float = 1.0) -> dict[str, np.ndarray]:
        mo = self.ffi.new("gs_se2_motion_t *")
        self.b.call("gs_se2_motion_init", mo, float(H), float(M), float(c), float(T))
        return self._sample(mo, tau)

    def motion_costate(self, l0: ArrayLike, c: float, tau: ArrayLike, T: float = 1.0) -> dict[str, np.ndarray]:
        mo = self.ffi.new("gs_se2_motion_t *")
        self.b.call("gs_se2_motion_init_costate", mo, self.b.ptr(self.b.array(l0, 3)), float(c), float(T))
        return self._sample(mo, tau)

    def sol_path(self, sol: dict[str, Any], tau: ArrayLike, T: float) -> dict[str, np.ndarray]:
        s = self.ffi.new("gs_se2_sol_t *")
        for k in ("H", "M", "c", "cost", "mp", "r", "scale"):
            setattr(s, k, float(sol[k]))
        s.regime = 0 if sol["regime"] == "circulating" else 1
        for k in ("branch", "nhalf", "sv", "sr"):
            setattr(s, k, int(sol[k]))
        s.family = int(sol.get("family", 0))
        s.l0 = [float(x) for x in sol.get("l0", (0.0, 0.0, 0.0))]
        mo = self.ffi.new("gs_se2_motion_t *")
        self.b.call("gs_se2_motion_from_sol", mo, s, float(T))
        return self._sample(mo, tau)

    def _req(self, X: float, Y: float, theta: float, T: float, obstacles: Any = (), c: float = 0.0) -> Any:
        q = self.ffi.new("gs_se2_plan_req_t *")
        q.X, q.Y, q.theta, q.T, q.c = float(X), float(Y), float(theta), float(T), float(c)
        obstacles = list(obstacles)
        q.n_obst = len(obstacles)
        if len(obstacles) > int(self.lib.GS_SE2_OBST_MAX):
            raise GeoslewError("gs_se2_planner_begin", -7, "GS_ERR_RANGE", "too many obstacles")
        for i, (ox, oy, r) in enumerate(obstacles):
            q.obst[i].x, q.obst[i].y, q.obst[i].r = float(ox), float(oy), float(r)
        return q

    def planner(self) -> Any:
        return self.ffi.new("gs_se2_planner_t *")

    def plan(self, X: float, Y: float, theta: float, T: float = 1.0, obstacles: Any = (),
             budget: int | None = None, c: float | None = None) -> dict[str, Any]:
        """Plan through begin / resume(budget) / result (c None: thesis family, c free; a
        number: fixed weight, whole family); returns the result as a dict with `status`
        (name), `work_used`, `resumes`."""
        p = self.planner()
        q = self._req(X, Y, theta, T, obstacles, 0.0 if c is None else c)
        self.b.call("gs_se2_planner_begin", p, q)
        resumes = 0
        while True:
            st = int(self.lib.gs_se2_planner_resume(p, int(budget) if budget else int(self.lib.GS_SE2_CAP_OBST) + 1))
            resumes += 1
            if st != int(self.lib.GS_PENDING):
                break
        out = self.ffi.new("gs_se2_plan_out_t *")
        prog = self.ffi.new("gs_se2_progress_t *")
        self.b.call("gs_se2_planner_progress", p, prog)
        res: dict[str, Any] = dict(status=self.b.status_name(st), work_used=int(prog.work_used), resumes=resumes)
        if st == 0:
            self.b.call("gs_se2_planner_result", p, out)
            res.update(n_found=int(out.n_found), n_seg=int(out.n_seg),
                       seg=[_se2_sol_dict(out.seg[i]) for i in range(int(out.n_seg))],
                       waypoint=[float(x) for x in out.waypoint], cost=float(out.cost),
                       collision_free=bool(out.collision_free), clearance=float(out.clearance),
                       end_err=float(out.end_err))
        return res

    def reach_ratio(self, theta: float, k: int = 0, n: int = 200) -> tuple[np.ndarray, np.ndarray]:
        z = np.zeros(n, dtype=self.b.dtype)
        r = np.zeros(n, dtype=self.b.dtype)
        self.b.call("gs_se2_reach_ratio", float(theta), int(k), int(n), self.b.ptr(z), self.b.ptr(r))
        return z.astype(float), r.astype(float)

    def unit(self, l0: ArrayLike, t: ArrayLike) -> dict[str, np.ndarray]:
        st = self.ffi.new("gs_se2_state_t *")
        l = self.b.array(l0, 3)
        rows = []
        for x in np.atleast_1d(np.asarray(t, dtype=float)):
            self.b.call("gs_se2_unit_eval", self.b.ptr(l), float(x), st)
            rows.append((st.X, st.Y, st.theta, st.omega))
        a = np.array(rows, dtype=float).reshape(-1, 4)
        return dict(X=a[:, 0], Y=a[:, 1], theta=a[:, 2], omega=a[:, 3])
class Planner:
    """Thin wrapper of a caller-owned gs_planner_t (include/geoslew/plan.h): `resume(budget)`
    returns the status name ("GS_PENDING" until done), `progress()` the telemetry, `result()`
    the plan dict of plan_natural / plan_spin (raises GeoslewError unless finished with GS_OK),
    `run(budget)` resumes until final and returns the number of calls."""

    def __init__(self, binding: Binding, kind: str) -> None:
        self.b = binding
        self.kind = kind
        self.ptr = binding.ffi.new("gs_planner_t *")

    def resume(self, budget: int) -> str:
        return self.b.status_name(int(self.b.lib.gs_planner_resume(self.ptr, int(budget))))

    def run(self, budget: int, max_calls: int = 100_000_000) -> int:
        n = 0
        while n < max_calls and self.resume(budget) == "GS_PENDING":
            n += 1
        return n + 1

    def progress(self) -> dict[str, int]:
        out = self.b.ffi.new("gs_plan_progress_t *")
        self.b.check("gs_planner_progress", self.b.lib.gs_planner_progress(self.ptr, out))
        return {"work_used": int(out.work_used), "work_cap": int(out.work_cap), "stage": int(out.stage),
                "roots": int(out.roots)}

    def result(self) -> dict[str, Any]:
        if self.kind == "natural":
            out = self.b.ffi.new("gs_plan_natural_out_t *")
            self.b.call("gs_planner_result_natural", self.ptr, out)
            return self.b._natural_out(out)
        out = self.b.ffi.new("gs_plan_spin_out_t *")
        self.b.call("gs_planner_result_spin", self.ptr, out)
        return self.b._spin_out(out)



class EigenProfile:
    """A designed gs_eigen_t (eigen.h): the scalar profile, the slew, the PD reference."""

    FIELDS = ("theta", "T", "t_r", "t_b", "a_pk", "jerk", "w_c", "th_b", "u_peak", "du_peak", "h_peak")

    def __init__(self, binding: Binding, inst: Any) -> None:
        self.b = binding
        self.inst = inst

    @property
    def params(self) -> dict[str, Any]:
        d = {k: float(getattr(self.inst, k)) for k in self.FIELDS}
        d["e"] = np.array(list(self.inst.e), dtype=float)
        d["iters"] = int(self.inst.iters)
        return d

    def profile(self, t: float) -> tuple[float, float, float]:
        ffi = self.b.ffi
        f, df, ddf = (ffi.new(f"{self.b.ctype} *") for _ in range(3))
        self.b.call("gs_eigen_profile", self.inst, t, f, df, ddf)
        return float(f[0]), float(df[0]), float(ddf[0])

    def eval(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q, w, dw = (np.zeros(n, dtype=self.b.dtype) for n in (4, 3, 3))
        self.b.call("gs_eigen_eval", self.inst, t, self.b.ptr(q), self.b.ptr(w), self.b.ptr(dw))
        return q.astype(float), w.astype(float), dw.astype(float)

    def track_ref(self, J_g: ArrayLike, k_w: float, t: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
        a = self.b.array(J_g, 3)
        q, w = np.zeros(4, dtype=self.b.dtype), np.zeros(3, dtype=self.b.dtype)
        self.b.call("gs_eigen_track_ref", self.inst, self.b.ptr(a), k_w, t, dt, self.b.ptr(q), self.b.ptr(w))
        return q.astype(float), w.astype(float)
