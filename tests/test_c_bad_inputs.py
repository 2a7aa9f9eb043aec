"""Bad inputs for every public C function, both builds, through the raw cffi `lib`.

Each public function has a :class:`Spec` (here for the issue-2 core; other modules add
theirs in ``tests/_bad_inputs_<module>.py`` exporting ``SPECS``, merged below):

- ``make(b)`` builds a *valid* argument list with every output buffer pre-filled with a
  sentinel (777.25, or the byte 0x5A for structs);
- ``bad`` lists mutations of that list (NaN, +-Inf, zero or negative inertia, zero-norm and
  non-unit quaternions, huge and negative t, out-of-range values) with the specific status
  each must give.

For every case the test checks the status *and* that every output is byte-for-byte
untouched. The valid call must return GS_OK, write its outputs and write nothing non-finite
(so the sentinel check can fail). Every pointer argument set to NULL must give GS_ERR_NULL
(outputs untouched), except those documented as optional, which must then give GS_OK.
``test_every_public_function_has_bad_input_cases`` fails when a function in the cdef, or a
``gs_status_t gs_*(`` declaration in include/geoslew/*.h, has no Spec here.
"""

from __future__ import annotations

import importlib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

from pyharness.flight import Binding, DOUBLE, FLOAT, SOFT

ROOT = Path(__file__).resolve().parents[1]
BINDINGS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
BOTH = pytest.mark.parametrize("build", ["float", "soft", "double"])
SENTINEL = 777.25          # exactly representable in float and double
SENTINEL_BYTE = b"\x5a"
NAN, INF = math.nan, math.inf
NONFINITE = (NAN, INF, -INF)

Mutation = Callable[[Binding, list], Any]


@dataclass
class Spec:
    make: Callable[[Binding], list]
    outputs: tuple[int, ...]
    bad: list[tuple[str, Mutation, str]] = field(default_factory=list)
    optional_null: tuple[int, ...] = ()
    inout: tuple[int, ...] = ()  # optional pointers whose NULL may leave the outputs as they were


# -- building arguments --------------------------------------------------------------------
def arr(b: Binding, values) -> Any:
    return b.ffi.new(f"{b.ctype}[{len(values)}]", [float(v) for v in values])


def out(b: Binding, n: int) -> Any:
    return arr(b, [SENTINEL] * n)


def struct(b: Binding, ctype: str) -> Any:
    p = b.ffi.new(ctype)
    b.ffi.buffer(p)[:] = SENTINEL_BYTE * b.ffi.sizeof(p[0])
    return p


def snapshot(b: Binding, x: Any) -> bytes | None:
    if isinstance(x, b.ffi.CData) and x != b.ffi.NULL:
        return bytes(b.ffi.buffer(x))
    return None


def huge(b: Binding) -> float:
    return float(np.finfo(b.dtype).max)


def phase_max(b: Binding) -> float:
    """GS_PHASE_MAX of include/geoslew/types.h (a #define, not visible through cffi)."""
    return 1024.0 if b.ctype == "float" else 1.0e6


def val(b: Binding, v):
    return v(b) if callable(v) else v


# mutations: element i[j] of an array argument, a field (possibly indexed) of a struct
# argument, a scalar argument, or any callable
def set_elem(i: int, j: int, v) -> Mutation:
    def m(b, a):
        a[i][j] = val(b, v)
    return m


def set_arr(i: int, values) -> Mutation:
    def m(b, a):
        for j, x in enumerate(values):
            a[i][j] = val(b, x)
    return m


def set_field(i: int, name: str, v, j: int | None = None) -> Mutation:
    def m(b, a):
        if j is None:
            setattr(a[i], name, val(b, v))
        else:
            getattr(a[i], name)[j] = val(b, v)
    return m


def set_field_arr(i: int, name: str, values) -> Mutation:
    def m(b, a):
        f = getattr(a[i], name)
        for j, x in enumerate(values):
            f[j] = val(b, x)
    return m


def set_arg(i: int, v) -> Mutation:
    def m(b, a):
        a[i] = val(b, v)
    return m


def nonfinite_elems(i: int, n: int, what: str) -> list:
    return [(f"{what}[{j}]={v}", set_elem(i, j, v), "GS_ERR_NONFINITE") for j in range(n) for v in NONFINITE]


def nonfinite_fields(i: int, name: str, n: int | None = None) -> list:
    if n is None:
        return [(f"{name}={v}", set_field(i, name, v), "GS_ERR_NONFINITE") for v in NONFINITE]
    return [(f"{name}[{j}]={v}", set_field(i, name, v, j), "GS_ERR_NONFINITE") for j in range(n) for v in NONFINITE]


def nonfinite_arg(i: int, what: str) -> list:
    return [(f"{what}={v}", set_arg(i, v), "GS_ERR_NONFINITE") for v in NONFINITE]


NON_UNIT = {
    "zero-norm": [0.0, 0.0, 0.0, 0.0],
    "norm 1.01": [1.01, 0.0, 0.0, 0.0],
    "norm 0.5": [0.25, 0.25, 0.25, 0.25],
    "norm 2": [1.0, 1.0, 1.0, 1.0],
    "tiny": [1e-30, 0.0, 0.0, 0.0],
}


def bad_unit_elems(i: int, what: str) -> list:
    cases = nonfinite_elems(i, 4, what)
    cases += [(f"{what} {k}", set_arr(i, q), "GS_ERR_NOT_UNIT") for k, q in NON_UNIT.items()]
    cases += [(f"{what} huge", set_arr(i, [huge, 0, 0, 0]), "GS_ERR_NOT_UNIT")]
    # inside GS_QUAT_NORM_TOL (1e-3) the input is accepted and re-normalised
    cases += [(f"{what} norm 1+5e-4 accepted", set_arr(i, [1.0005, 0.0, 0.0, 0.0]), "GS_OK")]
    return cases


def bad_unit_fields(i: int, name: str) -> list:
    cases = nonfinite_fields(i, name, 4)
    cases += [(f"{name} {k}", set_field_arr(i, name, q), "GS_ERR_NOT_UNIT") for k, q in NON_UNIT.items()]
    cases += [(f"{name} norm 1+5e-4 accepted", set_field_arr(i, name, [1.0005, 0, 0, 0]), "GS_OK")]
    return cases


def time_cases(i: int, what: str = "t", huge_status: str = "GS_ERR_TIME") -> list:
    return nonfinite_arg(i, what) + [
        (f"{what}=-1", set_arg(i, -1.0), "GS_ERR_TIME"),
        (f"{what}=-1e-30", set_arg(i, -1e-30), "GS_ERR_TIME"),
        (f"{what}=1e30", set_arg(i, 1e30), huge_status),
        (f"{what}=max", set_arg(i, huge), huge_status),
    ]


# -- valid instances -------------------------------------------------------------------------
Q_I = [0.5, 0.5, -0.5, 0.5]
W0 = [0.1, -0.05, 0.02]


def coning(b: Binding) -> Any:
    m = struct(b, "gs_coning_t *")
    m.a = [0.02, -0.05, 0.01]
    m.b = 0.07
    m.q_i = Q_I
    assert b.lib.gs_coning_setup(m) == b.lib.GS_OK
    return m


def natural_cfg(b: Binding) -> Any:
    c = b.ffi.new("gs_natural_cfg_t *")
    c.J1, c.Js, c.w0, c.q_i = 0.0109, 0.05, W0, Q_I
    return c


def natural_inst(b: Binding) -> Any:
    nm = struct(b, "gs_natural_t *")
    assert b.lib.gs_natural_init(nm, natural_cfg(b)) == b.lib.GS_OK
    return nm


def spin_cfg(b: Binding) -> Any:
    c = b.ffi.new("gs_spin_cfg_t *")
    c.v, c.zeta, c.psi, c.beta, c.q_i = 0.2, 0.05, -0.03, 1.0, Q_I
    return c


def spin_inst(b: Binding) -> Any:
    sp = struct(b, "gs_spin_t *")
    assert b.lib.gs_spin_init(sp, spin_cfg(b)) == b.lib.GS_OK
    return sp


def stepper(b: Binding, t0: float = 0.0, dt: float = 0.5) -> tuple[Any, Any]:
    m = coning(b)
    st = struct(b, "gs_coning_stepper_t *")
    assert b.lib.gs_coning_stepper_init(m, t0, dt, st) == b.lib.GS_OK
    return m, st


def stepper_at_end(b: Binding, a: list) -> None:
    """Replace the stepper by one whose next sample lies past t_max."""
    m2 = coning(b)
    t_max = float(m2.t_max)
    st2 = struct(b, "gs_coning_stepper_t *")
    assert b.lib.gs_coning_stepper_init(m2, t_max, t_max * 0.5, st2) == b.lib.GS_OK
    q, w = out(b, 4), out(b, 3)
    assert b.lib.gs_coning_stepper_next(st2, q, w) == b.lib.GS_OK  # t = t_max: the last one
    a[0] = st2
    a.append(m2)  # keep the motion alive (the stepper points at it)


def zeroed_stepper(b: Binding, a: list) -> None:
    st = b.ffi.new("gs_coning_stepper_t *")  # all zero: never initialised, mot = NULL
    a[0] = st


GRID_N = 5


def t_max_of(inst: Any) -> float:
    """t_max of a gs_coning_t, or of the motion inside a gs_natural_t / gs_spin_t."""
    return float(inst.t_max) if hasattr(inst, "t_max") else float(inst.motion.t_max)


def grid_past_t_max(dt: int) -> Mutation:
    def m(b, a):  # dt itself is allowed, but the grid's last sample t0 + (n-1) dt is not
        a[dt] = 0.5 * t_max_of(a[0])
    return m


def grid_cases(t0: int, dt: int, n: int) -> list:
    return nonfinite_arg(t0, "t0") + nonfinite_arg(dt, "dt") + [
        ("t0=-1", set_arg(t0, -1.0), "GS_ERR_TIME"),
        ("dt=0", set_arg(dt, 0.0), "GS_ERR_TIME"),
        ("dt=-0.1", set_arg(dt, -0.1), "GS_ERR_TIME"),
        ("t0=1e30", set_arg(t0, 1e30), "GS_ERR_TIME"),
        ("dt=1e30", set_arg(dt, 1e30), "GS_ERR_TIME"),
        ("grid end past t_max", grid_past_t_max(dt), "GS_ERR_TIME"),
        ("n=0", set_arg(n, 0), "GS_ERR_RANGE"),
    ]


def rate_field_cases(i: int, name: str, n: int) -> list:
    return [(f"{name}[{j}]={v}", set_field(i, name, v, j), "GS_ERR_RANGE") for j in range(n) for v in (10.5, -11.0, 1e30)]


def inertia3_cases(i: int) -> list:
    cases = nonfinite_elems(i, 3, "J")
    for j in range(3):
        cases += [(f"J[{j}]=0", set_elem(i, j, 0.0), "GS_ERR_INERTIA"),
                  (f"J[{j}]=-0.05", set_elem(i, j, -0.05), "GS_ERR_INERTIA"),
                  (f"J[{j}]=1 (triangle)", set_elem(i, j, 1.0), "GS_ERR_INERTIA")]
    return cases


J3 = [0.03, 0.05, 0.06]


# -- the specs ---------------------------------------------------------------------------------
def _specs() -> dict[str, Spec]:
    S: dict[str, Spec] = {}
    S["gs_quat_mul"] = Spec(
        lambda b: [arr(b, Q_I), arr(b, [0.9, 0.1, -0.3, 0.3]), out(b, 4)], (2,),
        nonfinite_elems(0, 4, "p") + nonfinite_elems(1, 4, "q") + [
            ("overflow", lambda b, a: (set_arr(0, [huge, huge, 0, 0])(b, a), set_arr(1, [huge, huge, 0, 0])(b, a)),
             "GS_ERR_NONFINITE"),
            # no unit requirement: a zero-norm factor is a valid (zero) product
            ("zero-norm factor is valid", set_arr(0, [0, 0, 0, 0]), "GS_OK"),
        ])
    S["gs_quat_conj"] = Spec(lambda b: [arr(b, Q_I), out(b, 4)], (1,), nonfinite_elems(0, 4, "q"))
    S["gs_quat_normalize"] = Spec(
        lambda b: [arr(b, [3.0, 0.0, -4.0, 0.0]), out(b, 4)], (1,),
        nonfinite_elems(0, 4, "q") + [
            ("zero-norm", set_arr(0, [0, 0, 0, 0]), "GS_ERR_ZERO_NORM"),
            ("-0 everywhere", set_arr(0, [-0.0, -0.0, -0.0, -0.0]), "GS_ERR_ZERO_NORM"),
            ("huge is fine", set_arr(0, [huge, huge, huge, huge]), "GS_OK"),
            ("tiny is fine", set_arr(0, [1e-30, 0, 0, 0]), "GS_OK"),
        ])
    S["gs_quat_exp"] = Spec(
        lambda b: [arr(b, [0.3, -0.2, 0.1]), out(b, 4)], (1,),
        nonfinite_elems(0, 3, "v") + [
            ("|v| > GS_PHASE_MAX", set_arr(0, [lambda b: 1.1 * phase_max(b), 0, 0]), "GS_ERR_RANGE"),
            ("|v| = GS_PHASE_MAX accepted", set_arr(0, [0, phase_max, 0]), "GS_OK"),
            ("|v| huge", set_arr(0, [huge, huge, 0]), "GS_ERR_RANGE"),
        ])
    S["gs_quat_log"] = Spec(
        lambda b: [arr(b, Q_I), 0, out(b, 3)], (2,),
        bad_unit_elems(0, "q") + [
            ("branch=65", set_arg(1, 65), "GS_ERR_RANGE"),
            ("branch=-65", set_arg(1, -65), "GS_ERR_RANGE"),
            ("branch=INT32_MAX", set_arg(1, 2**31 - 1), "GS_ERR_RANGE"),
            ("branch=INT32_MIN", set_arg(1, -(2**31)), "GS_ERR_RANGE"),
            ("branch=64 accepted", set_arg(1, 64), "GS_OK"),
        ])
    S["gs_quat_rotate"] = Spec(
        lambda b: [arr(b, Q_I), arr(b, [1.0, -2.0, 0.5]), out(b, 3)], (2,),
        bad_unit_elems(0, "q") + nonfinite_elems(1, 3, "v") + [
            ("v overflow", set_arr(1, [huge, huge, huge]), "GS_ERR_NONFINITE"),
        ])
    S["gs_quat_to_dcm"] = Spec(lambda b: [arr(b, Q_I), out(b, 9)], (1,), bad_unit_elems(0, "q"))
    S["gs_quat_error"] = Spec(
        lambda b: [arr(b, Q_I), arr(b, [0.9, 0.1, -0.3, 0.3]), out(b, 4)], (2,),
        bad_unit_elems(0, "q_d") + bad_unit_elems(1, "q"))
    S["gs_quat_angle"] = Spec(
        lambda b: [arr(b, Q_I), arr(b, [0.9, 0.1, -0.3, 0.3]), out(b, 1)], (2,),
        bad_unit_elems(0, "p") + bad_unit_elems(1, "q"))
    S["gs_quat_from_cone_clock"] = Spec(
        lambda b: [0.7, -1.2, out(b, 4)], (2,),
        nonfinite_arg(0, "cone") + nonfinite_arg(1, "clock") + [
            ("cone<0", set_arg(0, -0.01), "GS_ERR_RANGE"),
            ("cone>pi", set_arg(0, 3.2), "GS_ERR_RANGE"),
            ("clock>2pi", set_arg(1, 6.3), "GS_ERR_RANGE"),
            ("clock<-2pi", set_arg(1, -6.3), "GS_ERR_RANGE"),
            ("cone huge", set_arg(0, huge), "GS_ERR_RANGE"),
        ])

    # coning
    def coning_raw(b):
        m = struct(b, "gs_coning_t *")
        m.a, m.b, m.q_i = [0.02, -0.05, 0.01], 0.07, Q_I
        return [m]

    S["gs_coning_setup"] = Spec(
        coning_raw, (0,),
        nonfinite_fields(0, "a", 3) + nonfinite_fields(0, "b") + bad_unit_fields(0, "q_i")
        + rate_field_cases(0, "a", 3) + [
            ("b=20.5", set_field(0, "b", 20.5), "GS_ERR_RANGE"),
            ("b=-1e30", set_field(0, "b", -1e30), "GS_ERR_RANGE"),
        ])
    S["gs_coning_eval"] = Spec(lambda b: [coning(b), 12.5, out(b, 4), out(b, 3)], (2, 3),
                               time_cases(1), optional_null=(2, 3))
    S["gs_coning_stepper_init"] = Spec(
        lambda b: [coning(b), 0.0, 0.5, struct(b, "gs_coning_stepper_t *")], (3,),
        [c for c in grid_cases(1, 2, 99) if not c[0].startswith(("n=", "grid end"))])

    def next_args(b):
        m, st = stepper(b)
        return [st, out(b, 4), out(b, 3), m]  # the trailing m keeps the motion alive

    S["gs_coning_stepper_next"] = Spec(
        next_args, (0, 1, 2),
        [("grid past t_max", stepper_at_end, "GS_ERR_TIME"),
         ("never initialised (mot NULL)", zeroed_stepper, "GS_ERR_NULL")],
        optional_null=(1, 2))
    S["gs_coning_sample_grid"] = Spec(
        lambda b: [coning(b), 0.0, 0.5, GRID_N, out(b, 4 * GRID_N), out(b, 3 * GRID_N)], (4, 5),
        grid_cases(1, 2, 3), optional_null=(4, 5))

    # natural motion
    def nat_init_args(b):
        return [struct(b, "gs_natural_t *"), natural_cfg(b)]

    nat_bad = nonfinite_fields(1, "J1") + nonfinite_fields(1, "Js") + nonfinite_fields(1, "w0", 3) + [
        ("J1=0", set_field(1, "J1", 0.0), "GS_ERR_INERTIA"),
        ("J1=-0.01", set_field(1, "J1", -0.01), "GS_ERR_INERTIA"),
        ("Js=0", set_field(1, "Js", 0.0), "GS_ERR_INERTIA"),
        ("Js=-0.05", set_field(1, "Js", -0.05), "GS_ERR_INERTIA"),
        ("J1 > 2 Js", set_field(1, "J1", 0.11), "GS_ERR_INERTIA"),
        ("huge inertia (h, energy overflow)",
         lambda b, a: (set_field(1, "J1", lambda b: huge(b) / 2)(b, a), set_field(1, "Js", lambda b: huge(b) / 2)(b, a),
                       set_field_arr(1, "w0", [3.0, 3.0, 3.0])(b, a)),
         "GS_ERR_NONFINITE"),
        ("huge inertia, small rates is fine",
         lambda b, a: (set_field(1, "J1", lambda b: huge(b) / 2)(b, a), set_field(1, "Js", lambda b: huge(b) / 2)(b, a)),
         "GS_OK"),
    ] + rate_field_cases(1, "w0", 3) + bad_unit_fields(1, "q_i")
    S["gs_natural_init"] = Spec(nat_init_args, (0,), nat_bad)
    S["gs_natural_eval"] = Spec(lambda b: [natural_inst(b), 12.5, out(b, 4), out(b, 3)], (2, 3),
                                time_cases(1), optional_null=(2, 3))
    S["gs_natural_sample_grid"] = Spec(
        lambda b: [natural_inst(b), 0.0, 0.5, GRID_N, out(b, 4 * GRID_N), out(b, 3 * GRID_N)], (4, 5),
        grid_cases(1, 2, 3), optional_null=(4, 5))

    # spin family
    spin_bad = []
    for name in ("v", "zeta", "psi", "beta"):
        spin_bad += nonfinite_fields(1, name)
    for name in ("v", "zeta", "psi"):
        spin_bad += [(f"{name}={x}", set_field(1, name, x), "GS_ERR_RANGE") for x in (10.5, -10.5, 1e30)]
    spin_bad += [("beta=64.1 pi", set_field(1, "beta", 64.1 * math.pi), "GS_ERR_RANGE"),
                 ("beta=-1e30", set_field(1, "beta", -1e30), "GS_ERR_RANGE")]
    spin_bad += bad_unit_fields(1, "q_i")
    S["gs_spin_init"] = Spec(lambda b: [struct(b, "gs_spin_t *"), spin_cfg(b)], (0,), spin_bad)
    S["gs_spin_eval"] = Spec(lambda b: [spin_inst(b), 12.5, out(b, 4), out(b, 3)], (2, 3),
                             time_cases(1), optional_null=(2, 3))
    S["gs_spin_sample_grid"] = Spec(
        lambda b: [spin_inst(b), 0.0, 0.5, GRID_N, out(b, 4 * GRID_N), out(b, 3 * GRID_N)], (4, 5),
        grid_cases(1, 2, 3), optional_null=(4, 5))

    def big_spin(b, a):
        """Huge (finite, triangle-respecting) inertias and rates near GS_RATE_MAX: N and F2
        overflow."""
        set_arr(1, [lambda b: huge(b) / 2] * 3)(b, a)
        c = spin_cfg(b)
        c.v, c.zeta, c.psi = 9.0, 9.0, 9.0
        sp = struct(b, "gs_spin_t *")
        assert b.lib.gs_spin_init(sp, c) == b.lib.GS_OK
        a[0] = sp

    S["gs_spin_torque"] = Spec(
        lambda b: [spin_inst(b), arr(b, J3), 12.5, out(b, 3)], (3,),
        inertia3_cases(1) + time_cases(2) + [("torque overflows", big_spin, "GS_ERR_NONFINITE")])
    S["gs_spin_f2"] = Spec(
        lambda b: [spin_inst(b), arr(b, J3), 12.5, out(b, 1)], (3,),
        inertia3_cases(1) + time_cases(2, "T") + [("F2 overflows", big_spin, "GS_ERR_NONFINITE")])
    S["gs_spin_from_natural"] = Spec(
        lambda b: [0.0109, 0.05, arr(b, W0), arr(b, Q_I), struct(b, "gs_spin_cfg_t *")], (4,),
        nonfinite_arg(0, "J1") + nonfinite_arg(1, "Js") + nonfinite_elems(2, 3, "w0") + [
            ("J1=0", set_arg(0, 0.0), "GS_ERR_INERTIA"),
            ("J1=-1", set_arg(0, -1.0), "GS_ERR_INERTIA"),
            ("Js=0", set_arg(1, 0.0), "GS_ERR_INERTIA"),
            ("Js=-1", set_arg(1, -1.0), "GS_ERR_INERTIA"),
            ("J1 > 2 Js", set_arg(0, 0.11), "GS_ERR_INERTIA"),
        ] + [(f"w0[{j}]={x}", set_elem(2, j, x), "GS_ERR_RANGE") for j in range(3) for x in (10.5, -1e30)]
        + bad_unit_elems(3, "q_i"))
    S["gs_purespin_eval"] = Spec(
        lambda b: [arr(b, W0), arr(b, Q_I), 12.5, out(b, 4)], (3,),
        nonfinite_elems(0, 3, "w") + bad_unit_elems(1, "q0") + time_cases(2)
        + [(f"w[{j}]={x}", set_elem(0, j, x), "GS_ERR_RANGE") for j in range(3) for x in (10.5, -1e30)])
    return S


SPECS: dict[str, Spec] = _specs()
for _mod in sorted(Path(__file__).parent.glob("_bad_inputs_*.py")):
    SPECS.update(importlib.import_module(_mod.stem).SPECS)

NOT_STATUS_FUNCTIONS = {"gs_status_str",  # tested by test_status_strings
                        # the math layer's integer kernels return values, not statuses;
                        # their NaN/Inf/negative handling is in test_fixed_kernels.py
                        "gs_fx_from_real", "gs_fx_to_real", "gs_fx_sincos", "gs_fx_qmul", "gs_fx_qrotate",
                        "gs_fx_atan2_unit", "gs_fx_sqrt"}


def public_functions(b: Binding) -> set[str]:
    return {n for n in dir(b.lib) if n.startswith("gs_") and callable(getattr(b.lib, n))}


def header_functions() -> set[str]:
    names = set()
    for h in (ROOT / "include" / "geoslew").glob("*.h"):
        names |= set(re.findall(r"^\s*(?:gs_status_t|const char \*)\s*(gs_\w+)\s*\(", h.read_text(), re.M))
    return names


# -- the tests ----------------------------------------------------------------------------------
@BOTH
def test_every_public_function_has_bad_input_cases(build):
    b = BINDINGS[build]
    in_lib = public_functions(b)
    missing_spec = sorted(in_lib - set(SPECS) - NOT_STATUS_FUNCTIONS)
    assert not missing_spec, f"public C functions without bad-input cases: {missing_spec}"
    missing_cdef = sorted(header_functions() - in_lib)
    assert not missing_cdef, f"declared in include/geoslew but missing from pyharness/cdef.h: {missing_cdef}"
    stale = sorted(set(SPECS) - in_lib)
    assert not stale, f"specs for functions not in the library: {stale}"


def _call(b: Binding, name: str, args: list, n_params: int) -> int:
    return int(getattr(b.lib, name)(*args[:n_params]))


def _n_params(b: Binding, name: str) -> int:
    return len(b.ffi.typeof(b.ffi.addressof(b.lib, name)).args)


def _finite_outputs(b: Binding, args: list, outputs) -> bool:
    """No NaN/Inf in the gs_real_t output arrays (struct outputs are checked field-wise by
    the modules' own tests)."""
    for i in outputs:
        x = args[i]
        if x == b.ffi.NULL or b.ffi.typeof(x).item.cname != b.ctype:
            continue
        if not np.all(np.isfinite(np.frombuffer(b.ffi.buffer(x), dtype=b.dtype))):
            return False
    return True


def _names(b: Binding):
    return sorted(n for n in public_functions(b) if n in SPECS)


@BOTH
@pytest.mark.parametrize("name", _names(FLOAT))
def test_valid_call_writes_its_outputs(build, name):
    """The baseline the bad cases mutate must succeed, so a sentinel check can fail."""
    b, spec = BINDINGS[build], SPECS[name]
    args = spec.make(b)
    before = [snapshot(b, args[i]) for i in spec.outputs]
    assert _call(b, name, args, _n_params(b, name)) == b.lib.GS_OK
    after = [snapshot(b, args[i]) for i in spec.outputs]
    assert not spec.outputs or any(x != y for x, y in zip(before, after)), "valid call wrote no output"
    assert _finite_outputs(b, args, spec.outputs), "valid call wrote a non-finite value"


@BOTH
@pytest.mark.parametrize("name", _names(FLOAT))
def test_bad_inputs_give_their_status_and_leave_outputs_untouched(build, name):
    b, spec = BINDINGS[build], SPECS[name]
    n = _n_params(b, name)
    assert spec.bad, f"{name} has no bad-input cases"
    failures = []
    for label, mutate, status_name in spec.bad:
        args = spec.make(b)
        mutate(b, args)
        expected = getattr(b.lib, status_name)
        before = [snapshot(b, args[i]) for i in spec.outputs]
        got = _call(b, name, args, n)
        if got != expected:
            failures.append(f"{label}: {b.status_name(got)} instead of {status_name}")
            continue
        after = [snapshot(b, args[i]) for i in spec.outputs]
        if expected != b.lib.GS_OK and before != after:
            failures.append(f"{label}: an output was written on error")
        if expected == b.lib.GS_OK and not _finite_outputs(b, args, spec.outputs):
            failures.append(f"{label}: non-finite output on GS_OK")
    assert not failures, f"{name} ({build}):\n  " + "\n  ".join(failures)


@BOTH
@pytest.mark.parametrize("name", _names(FLOAT))
def test_null_pointers(build, name):
    b, spec = BINDINGS[build], SPECS[name]
    n = _n_params(b, name)
    ftype = b.ffi.typeof(b.ffi.addressof(b.lib, name))
    pointer_args = [i for i, t in enumerate(ftype.args) if t.kind == "pointer"]
    failures = []
    for i in pointer_args:
        args = spec.make(b)
        args[i] = b.ffi.NULL
        outs = [j for j in spec.outputs if j != i]
        before = [snapshot(b, args[j]) for j in outs]
        got = _call(b, name, args, n)
        want = b.lib.GS_OK if i in spec.optional_null else b.lib.GS_ERR_NULL
        if got != want:
            failures.append(f"arg {i} NULL: {b.status_name(got)} instead of {b.status_name(want)}")
        elif want != b.lib.GS_OK and [snapshot(b, args[j]) for j in outs] != before:
            failures.append(f"arg {i} NULL: an output was written")
        elif (want == b.lib.GS_OK and i not in spec.inout and outs
              and [snapshot(b, args[j]) for j in outs] == before):
            failures.append(f"arg {i} NULL (optional): the other outputs were not written")
    assert not failures, f"{name} ({build}):\n  " + "\n  ".join(failures)


@BOTH
def test_status_strings(build):
    b = BINDINGS[build]
    codes = {n: getattr(b.lib, n) for n in dir(b.lib) if n in ("GS_OK", "GS_PENDING") or n.startswith("GS_ERR_")}
    assert len(set(codes.values())) == len(codes) >= 17
    texts = {}
    for n, c in codes.items():
        p = b.lib.gs_status_str(c)
        assert p != b.ffi.NULL
        s = b.ffi.string(p).decode()
        assert s and s != "unknown status", n
        texts[n] = s
    assert len(set(texts.values())) == len(texts), texts
    for c in (2, -16, -999, 2**31 - 1):
        p = b.lib.gs_status_str(c)
        assert p != b.ffi.NULL and b.ffi.string(p).decode() == "unknown status"
