"""The C flight library against the independent double-precision reference.

Both builds are compared with :mod:`pyharness.reference` through :mod:`pyharness.compare`,
which first rounds every input to the build's gs_real_t and hands the *same* rounded values
to the reference, so what is measured is the C code's own arithmetic error.

Bound for the float32 flight build: 1e-5 per quaternion component while |w| t <= 30 rad
-------------------------------------------------------------------------------------
The references are evaluated as q = q_i (x) exp(t a) (x) exp(b t e_x) (coning.c): two
sin/cos pairs of the half-phases |a| t/2 and b t/2, then about a dozen products and sums of
numbers bounded by 1. With float32 unit roundoff u = 2^-24 ~ 6e-8:

- For natural motion |a| <= 2|w| (J1 <= 2 Js) and |b| <= |w|, so |w| t <= 30 rad keeps both
  half-phases under 30 rad. Forming a phase costs a few roundings of the rate (the inertia
  ratio J1/Js, |a| = sqrt(...)) and one of the product with t: relative error <= ~4u, i.e.
  an absolute phase error <= 30 * 4 * 6e-8 ~ 7e-6 rad in the very worst alignment, typically
  a third of that.
- sinf/cosf add <= 1 ulp (6e-8) and each quaternion component is 1-Lipschitz in each
  half-phase, and the composition adds ~10 u ~ 6e-7.

The worst case is therefore ~ 8e-6 and a typical one ~ 2e-6, so 1e-5 is a justified bound
with its margin coming from the rarely aligned rounding errors. For the spin family the
phases are |a| = M = sqrt(psi^2 + zeta^2) and |alpha|, which psi decouples from |w|, so the
same bound is stated for max(|w|, M, |alpha|) t <= 30 rad. Rates are bounded relative to
the rate scale (w components are the same sines times the inputs): 1e-5. The torque is
bounded relative to S = Jmax zeta (zeta + |alpha| + |v|), which bounds each component of N,
and F2 relative to T S^2 (F2 <= 3 T S^2). Beyond these phases the float error grows in
proportion to the phase (measured ~6e-8, about one u, per rad: 5.6e-5 at 1000 rad;
GS_PHASE_MAX = 1024 rad on the half-phases caps it near 1e-4), which
tools/measure_errors.py prints.

Bound for the double build: 1e-12, with the same argument giving ~30 * 10 * 1.1e-16 ~ 3e-14.
The double build is also checked out to phases of 1000 rad (error ~1e-13 there).

Worst errors seen by this module are printed at the end with ``pytest -s``; the figures
for the closing note come from ``tools/measure_errors.py``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _c_strategies import (
    BINDINGS,
    axisym_inertia,
    body_rate,
    fraction,
    principal_inertia,
    spin_params,
    unit_quat,
)
from pyharness import compare as cmp
from pyharness.flight import DOUBLE, FLOAT, SOFT

FLOAT_TOL = 1e-5
DOUBLE_TOL = 1e-12
PHASE = 30.0  # rad: the |w| t of the float bound
N_T = 16      # times per example
SETTINGS = settings(max_examples=200, deadline=None)

TOL = {"float": FLOAT_TOL, "soft": FLOAT_TOL, "double": DOUBLE_TOL}
BOTH = pytest.mark.parametrize("build", ["float", "soft", "double"])

WORST: dict[tuple[str, str], float] = {}


def record(build: str, what: str, err: float) -> float:
    key = (what, build)
    WORST[key] = max(WORST.get(key, 0.0), float(err))
    return err


@pytest.fixture(scope="module", autouse=True)
def _print_worst():
    yield
    print("\nworst C-vs-reference errors (this run):")
    for (what, build), err in sorted(WORST.items()):
        print(f"  {what:28s} {build:6s} {err:.3e}")


def times(rate: float, frac: float, phase: float = PHASE, cap: float = 1.0e4) -> np.ndarray:
    t_end = frac * (phase / rate if rate > 0.0 else cap)
    return np.linspace(0.0, min(t_end, cap), N_T)


# -- quaternion algebra --------------------------------------------------------------------
vec3 = st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3).map(np.array)


@BOTH
@SETTINGS
@given(p=unit_quat(), q=unit_quat(), v=vec3)
def test_quat_products_rotations(build, p, q, v):
    b, tol = BINDINGS[build], TOL[build]
    assert record(build, "quat_mul", cmp.quat_mul(b, p, q)) <= tol
    assert record(build, "quat_conj", cmp.quat_conj(b, q)) == 0.0
    assert record(build, "quat_rotate (rel |v|)", cmp.quat_rotate(b, q, v)) <= tol
    assert record(build, "quat_to_dcm", cmp.quat_to_dcm(b, q)) <= tol
    assert record(build, "quat_error", cmp.quat_error(b, p, q)) <= tol
    assert record(build, "quat_angle [rad]", cmp.quat_angle(b, p, q)) <= tol


@BOTH
@SETTINGS
@given(q=st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda x: max(map(abs, x)) > 0),
       scale_exp=st.integers(-30, 30))
def test_quat_normalize(build, q, scale_exp):
    b = BINDINGS[build]
    q = np.array(q) * 10.0**scale_exp
    if not np.any(cmp.seen(b, q) != 0.0):
        q = np.array([1.0, 0.0, 0.0, 0.0])  # every component underflowed to zero (a bad-input case)
    assert record(build, "quat_normalize", cmp.quat_normalize(b, q)) <= TOL[build]


@BOTH
@SETTINGS
@given(v=st.one_of(vec3, vec3.map(lambda x: x * 1e-4), st.just(np.zeros(3))),
       q=unit_quat(), branch=st.one_of(st.integers(-2, 2), st.integers(-64, 64)))
def test_quat_exp_log(build, v, q, branch):
    b = BINDINGS[build]
    assert record(build, "quat_exp", cmp.quat_exp(b, v)) <= TOL[build]
    assert record(build, "quat_log (rel max(1,|u|))", cmp.quat_log(b, q, branch)) <= TOL[build]


@BOTH
@SETTINGS
@given(cone=st.floats(0.0, np.pi), clock=st.floats(-2 * np.pi, 2 * np.pi))
def test_quat_from_cone_clock(build, cone, clock):
    b = BINDINGS[build]
    assert record(build, "quat_from_cone_clock", cmp.quat_from_cone_clock(b, cone, clock)) <= TOL[build]


# -- natural motion ------------------------------------------------------------------------
@BOTH
@SETTINGS
@given(J=axisym_inertia(), w0=body_rate(), q_i=unit_quat(), frac=fraction)
def test_natural_motion(build, J, w0, q_i, frac):
    """|w| t <= 30 rad (phases <= 60 rad)."""
    b = BINDINGS[build]
    t = times(float(np.linalg.norm(w0)), frac)
    eq, ew = cmp.natural(b, J[0], J[1], w0, q_i, t)
    assert record(build, "natural q", eq) <= TOL[build]
    assert record(build, "natural w (rel)", ew) <= TOL[build]


@SETTINGS
@given(J=axisym_inertia(), w0=body_rate(), q_i=unit_quat(), frac=fraction)
def test_natural_motion_double_long(J, w0, q_i, frac):
    """The double build holds 1e-12 out to phases of 1000 rad."""
    rate = cmp.natural_phase_rate(J[0], J[1], w0)
    eq, ew = cmp.natural(DOUBLE, J[0], J[1], w0, q_i, times(rate, frac, phase=1000.0, cap=1e6))
    assert record("double", "natural q, phase<=1000", eq) <= DOUBLE_TOL
    assert ew <= DOUBLE_TOL


@BOTH
@SETTINGS
@given(J=axisym_inertia(), w0=body_rate(), q_i=unit_quat())
def test_spin_from_natural(build, J, w0, q_i):
    b = BINDINGS[build]
    assert record(build, "spin_from_natural", cmp.spin_from_natural(b, J[0], J[1], w0, q_i)) <= TOL[build]


# -- spin family, pure spin, torque, F2 ------------------------------------------------------
def spin_rate(v, zeta, psi):
    return max(float(np.hypot(v, zeta)), cmp.spin_phase_rate(v, zeta, psi))


@BOTH
@SETTINGS
@given(p=spin_params(), q_i=unit_quat(), frac=fraction)
def test_spin_repointing(build, p, q_i, frac):
    b = BINDINGS[build]
    v, zeta, psi, beta = p
    eq, ew = cmp.spin(b, v, zeta, psi, beta, q_i, times(spin_rate(v, zeta, psi), frac))
    assert record(build, "spin q", eq) <= TOL[build]
    assert record(build, "spin w (rel)", ew) <= TOL[build]


@SETTINGS
@given(p=spin_params(), q_i=unit_quat(), frac=fraction)
def test_spin_repointing_double_long(p, q_i, frac):
    v, zeta, psi, beta = p
    t = times(cmp.spin_phase_rate(v, zeta, psi), frac, phase=1000.0, cap=1e6)
    eq, ew = cmp.spin(DOUBLE, v, zeta, psi, beta, q_i, t)
    assert record("double", "spin q, phase<=1000", eq) <= DOUBLE_TOL
    assert ew <= DOUBLE_TOL


@BOTH
@SETTINGS
@given(w=body_rate(), q0=unit_quat(), frac=fraction)
def test_pure_spin(build, w, q0, frac):
    b = BINDINGS[build]
    n = float(np.linalg.norm(w))
    t = frac * min(PHASE / n if n > 0 else 1e4, 1e4)
    assert record(build, "pure spin q", cmp.pure_spin(b, w, q0, t)) <= TOL[build]


@BOTH
@SETTINGS
@given(J=principal_inertia(), p=spin_params(), frac=fraction)
def test_spin_torque(build, J, p, frac):
    b = BINDINGS[build]
    v, zeta, psi, beta = p
    t = times(spin_rate(v, zeta, psi), frac)
    assert record(build, "torque (rel S)", cmp.torque(b, J, v, zeta, psi, beta, t)) <= TOL[build]


@BOTH
@SETTINGS
@given(J=principal_inertia(), p=spin_params(), frac=fraction)
def test_spin_f2(build, J, p, frac):
    b = BINDINGS[build]
    v, zeta, psi, beta = p
    T = float(times(spin_rate(v, zeta, psi), frac)[-1])
    assert record(build, "F2 (rel T S^2)", cmp.f2(b, J, v, zeta, psi, beta, T)) <= TOL[build]


# -- explicit edge cases (always run, whatever hypothesis draws) -------------------------------
EDGE_W0 = {
    "w=0": [0.0, 0.0, 0.0],
    "w2=w3=0": [0.3, 0.0, 0.0],
    "w2=w3=0, c<0": [-0.3, 0.0, 0.0],
    "w3=0": [0.05, -0.02, 0.0],
    "c=0": [0.0, 0.04, -0.03],
    "general": [-0.01, -0.004, 0.006],
}


@BOTH
@pytest.mark.parametrize("name", sorted(EDGE_W0))
def test_natural_edge_cases(build, name):
    b = BINDINGS[build]
    w0 = np.array(EDGE_W0[name])
    q_i = np.array([0.5, 0.5, -0.5, 0.5])
    for J1, Js in ((0.0109, 0.05), (0.1, 0.05), (0.05, 0.05)):
        eq, ew = cmp.natural(b, J1, Js, w0, q_i, times(float(np.linalg.norm(w0)), 1.0))
        assert record(build, "natural q", eq) <= TOL[build], (name, J1, Js)
        assert record(build, "natural w (rel)", ew) <= TOL[build], (name, J1, Js)
        assert cmp.spin_from_natural(b, J1, Js, w0, q_i) <= TOL[build]


EDGE_SPIN = {
    "M=0": (0.2, 0.0, 0.0, 0.3),
    "alpha=0": (0.2, 0.05, -0.2, 1.0),
    "zeta=0": (0.2, 0.0, 0.1, 0.0),
    "all zero": (0.0, 0.0, 0.0, 0.0),
    "negative": (-0.1, 0.05, -0.03, -2.5),
}


@BOTH
@pytest.mark.parametrize("name", sorted(EDGE_SPIN))
def test_spin_edge_cases(build, name):
    b = BINDINGS[build]
    v, zeta, psi, beta = EDGE_SPIN[name]
    t = times(spin_rate(v, zeta, psi), 1.0)
    J = [0.03, 0.05, 0.06]
    eq, ew = cmp.spin(b, v, zeta, psi, beta, [1, 0, 0, 0], t)
    assert eq <= TOL[build] and ew <= TOL[build]
    assert cmp.torque(b, J, v, zeta, psi, beta, t) <= TOL[build]
    for T in (0.0, 1e-3, float(t[-1])):
        assert cmp.f2(b, J, v, zeta, psi, beta, T) <= TOL[build], T


def test_float_error_grows_with_phase_as_stated():
    """The bound is phase-limited: at 30 rad the float error is well inside 1e-5; at
    1000 rad it has grown, within 1.5e-7 per rad (measured slope ~6e-8 per rad)."""
    w0 = np.array([0.05, -0.02, 0.03])
    J1, Js = 0.0109, 0.05
    n = float(np.linalg.norm(w0))
    e30, _ = cmp.natural(FLOAT, J1, Js, w0, [1, 0, 0, 0], np.linspace(0, 30 / n, 400))
    e1000, _ = cmp.natural(FLOAT, J1, Js, w0, [1, 0, 0, 0], np.linspace(0, 1000 / n, 4000))
    assert e30 <= FLOAT_TOL
    assert e1000 <= 1000 * 1.5e-7
    assert e1000 > e30
