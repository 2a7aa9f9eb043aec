"""Edges of the eigen-axis design and its evaluators (csrc/eigen.c, docs/derivations.md §14),
issue 10's coverage gate: limits the precision cannot represent, a turn beyond the largest
one the limits reach in T, a coast rate above GS_RATE_MAX, a torque rate over its limit
with the torque within it, a momentum that overflows, and instances changed after their
design. Refusals leave the outputs untouched. On the three builds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError
from pyharness.reference import eigen as ref

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
SHRINK = {"float": 1 - 1e-5, "soft": 1 - 1e-5, "double": 1 - 1e-12}
# relative error of the design's parameters against the reference (as in tests/test_eigen.py)
REL = {"float": 2e-5, "soft": 2e-5, "double": 1e-9}
J_A = [0.0109, 0.05, 0.05]


def _rot(theta, e=(1.0, 0.0, 0.0)):
    e = np.asarray(e, dtype=float) / np.linalg.norm(e)
    return [math.cos(0.5 * theta), *(math.sin(0.5 * theta) * e)]


def _design(b, J, u, du, q_f, T, frac=1.0):
    """(status name, gs_eigen_t) of gs_eigen_design from q_i = identity; the output starts
    as a sentinel pattern (T = 12.5) that a refusal must leave."""
    req = b.ffi.new("gs_eigen_req_t *")
    req.J, req.u_max, req.du_max, req.frac = list(J), u, du, frac
    req.q_i, req.q_f, req.T = [1.0, 0.0, 0.0, 0.0], list(q_f), T
    p = b.ffi.new("gs_eigen_t *")
    p.T, p.theta = 12.5, 12.5
    return b.status_name(b.lib.gs_eigen_design(req, p)), p


def _refused(b, want, *args):
    st, p = _design(b, *args)
    assert st == want, args
    assert (float(p.T), float(p.theta), int(p.magic)) == (12.5, 12.5, 0)


@ALL
def test_limits_the_precision_cannot_represent_are_refused(build):
    """u_max / du_max overflowing (t_j), the acceleration limit underflowing to 0 (1 / a
    overflowing), or the jerk limit du_max / |J e| overflowing: GS_ERR_RANGE before any
    design."""
    b = BUILDS[build]
    fi = np.finfo(b.dtype)
    big, tiny = float(fi.max), float(fi.tiny)
    _refused(b, "GS_ERR_RANGE", [1.0, 1.0, 1.0], big ** 0.75, tiny, _rot(1.0), 10.0)
    _refused(b, "GS_ERR_RANGE", [big ** 0.75] * 3, tiny, tiny, _rot(1.0), 10.0)
    _refused(b, "GS_ERR_RANGE", [1e-20] * 3, 1.0, big, _rot(1.0), 10.0)   # the jerk limit overflows


@ALL
def test_turn_beyond_the_largest_reachable_is_refused(build):
    """t_j = u/du = 1 s >= T/4 (T = 4 s): the largest turn is the triangle of s = T/4,
    j T^3 / 32 = 2 rad; 3 rad is refused (GS_ERR_RANGE), as by the reference."""
    b = BUILDS[build]
    _refused(b, "GS_ERR_RANGE", [1.0, 1.0, 1.0], 1.0, 1.0, _rot(3.0), 4.0)
    with pytest.raises(ValueError):
        ref.design([1.0, 1.0, 1.0], 1.0, 1.0, [1, 0, 0, 0], _rot(3.0), 4.0, 1.0, SHRINK[build])
    st, p = _design(b, [1.0, 1.0, 1.0], 1.0, 1.0, _rot(1.9), 4.0)   # just inside: a triangle
    assert st == "GS_OK" and float(p.t_r) == pytest.approx(0.5 * float(p.t_b), rel=1e-6)


@ALL
def test_coast_rate_above_the_rate_bound_is_refused(build):
    """3 rad in 0.2 s with huge limits: w_c about 15 rad/s > GS_RATE_MAX."""
    b = BUILDS[build]
    _refused(b, "GS_ERR_RANGE", [1.0, 1.0, 1.0], 1e6, 1e8, _rot(3.0), 0.2)


@ALL
def test_torque_rate_over_its_limit_alone_is_refused(build):
    """A small slew about an axis off the principal ones (triangle regime, a_pk below the
    acceleration limit): the gyroscopic term 2 G w_c a_pk puts the torque-rate bound over
    du_max while the torque bound is within u_max; refused with GS_ERR_RANGE."""
    b = BUILDS[build]
    J, q_f = [0.01, 0.05, 0.1], _rot(0.05, (1.0, 1.0, 0.0))
    r = ref.design(J, 1e-3, 1e-4, [1, 0, 0, 0], q_f, 120.0, 1.0, SHRINK[build])
    Je = np.array(J) * r.e
    m, G = np.max(np.abs(Je)), np.max(np.abs(np.cross(r.e, Je)))
    assert m * r.a_pk + G * r.w_c ** 2 <= 1e-3
    assert m * r.a_pk / r.t_r + 2.0 * G * r.w_c * r.a_pk > 1e-4
    _refused(b, "GS_ERR_RANGE", J, 1e-3, 1e-4, q_f, 120.0)


@ALL
def test_momentum_overflow_is_nonfinite(build):
    """J at 0.9 of the largest real with limits at the largest: the profile is within the
    limits but the momentum bound J w_c overflows: GS_ERR_NONFINITE, output untouched."""
    b = BUILDS[build]
    big = float(np.finfo(b.dtype).max)
    _refused(b, "GS_ERR_NONFINITE", [0.9 * big] * 3, big, big, _rot(3.1), 4.5)


def _changed(b, field, value, index=None):
    p = b.eigen(J_A, 1e-3, 1e-2, [1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], 120.0, 0.8)
    if index is None:
        setattr(p.inst, field, value)
    else:
        getattr(p.inst, field)[index] = value
    return p


@ALL
def test_instances_changed_after_their_design_are_caught(build):
    """Each evaluator checks its own outputs: an angle, axis or inertia overwritten with a
    non-finite value after the design gives GS_ERR_NONFINITE with the outputs untouched."""
    b = BUILDS[build]
    ffi = b.ffi
    # profile: phi = theta after T
    p = _changed(b, "theta", float("nan"))
    f = ffi.new(f"{b.ctype} *", 7.0)
    assert b.status_name(b.lib.gs_eigen_profile(p.inst, 200.0, f, ffi.NULL, ffi.NULL)) == "GS_ERR_NONFINITE"
    assert f[0] == 7.0
    # eval: the rate along e
    p = _changed(b, "e", float("inf"), 0)
    q, w = ffi.new(f"{b.ctype}[4]", [7.0] * 4), ffi.new(f"{b.ctype}[3]", [7.0] * 3)
    assert b.status_name(b.lib.gs_eigen_eval(p.inst, 50.0, q, w, ffi.NULL)) == "GS_ERR_NONFINITE"
    assert list(q) == [7.0] * 4 and list(w) == [7.0] * 3
    # track_ref: the feed-forward through the designed inertia
    p = _changed(b, "J", float("inf"), 1)
    J_g = ffi.new(f"{b.ctype}[3]", J_A)
    q, w = ffi.new(f"{b.ctype}[4]", [7.0] * 4), ffi.new(f"{b.ctype}[3]", [7.0] * 3)
    assert b.status_name(b.lib.gs_eigen_track_ref(p.inst, J_g, 0.6, 50.0, 0.1, q, w)) == "GS_ERR_NONFINITE"
    assert list(q) == [7.0] * 4 and list(w) == [7.0] * 3
    # the same instances unchanged evaluate
    with pytest.raises(GeoslewError):
        _changed(b, "e", float("nan"), 2).eval(10.0)
    assert np.all(np.isfinite(_changed(b, "theta", 1.0).eval(10.0)[0]))


# micro-slews whose cubic root is far below the iteration's start s_hi (found by a sweep:
# in float32 the Newton step leaves the bracket and the bisection safeguard takes over)
MICRO = [([3.5086690093005486, 0.00918317773026784, 0.03928208886402247],
          [-0.4163396141424548, 0.9047907324698705, 0.08952684587511708],
          8.473639641696324e-06, 88.330336574602, 1.1690110075265703, 0.0016307590732563264, 0.9383233177525304),
         ([0.0015898096646370023, 0.011897526699695099, 0.029931801376475036],
          [0.9067307877361223, -0.021694994226301494, 0.42115152356005114],
          1.5097761649935128e-06, 121.02295942597685, 4.11684696540829, 0.009641752802669233, 0.5498009199245483)]


@ALL
@pytest.mark.parametrize("case", range(len(MICRO)))
def test_micro_slews_match_the_reference(build, case):
    """Slews of 1e-6 .. 1e-5 rad in the triangle regime, the root of the cubic orders of
    magnitude below s_hi: the safeguarded Newton iteration converges (within
    GS_EIGEN_ITER_MAX) to the reference's burn, the peaks within the limits."""
    b = BUILDS[build]
    J, e, th, T, u, du, frac = MICRO[case]
    q_f = _rot(th, e)
    p = b.eigen(J, u, du, [1, 0, 0, 0], q_f, T, frac).params
    r = ref.design(J, u, du, [1, 0, 0, 0], q_f, T, frac, SHRINK[build])
    # the soft build's Q30 relative rotation resolves the angle to a few 1e-9 rad absolute
    # (1.5e-8 measured here): a relative error of that over theta in everything designed from it
    rel = {"float": 2e-5, "soft": 2e-5, "double": 1e-9}[build] + (3e-8 / th if build == "soft" else 0.0)
    assert 0 < p["iters"] <= 40
    assert p["t_r"] == pytest.approx(0.5 * p["t_b"], rel=1e-6)
    assert p["t_b"] == pytest.approx(r.t_b, rel=rel) and p["w_c"] == pytest.approx(r.w_c, rel=rel)
    assert p["u_peak"] <= u and p["du_peak"] <= du


@ALL
def test_unreachable_slew_at_the_edge_is_refused(build):
    """A 4.5e-5 rad slew in 5.2 s under tiny limits (found by a sweep): the designed burn
    does not fit twice in T; GS_ERR_RANGE, as the reference finds it unreachable."""
    b = BUILDS[build]
    J, e, th, T, u, du, frac = ([1.31189742487606, 1.5678919922340158, 0.002004679172641314],
                                [0.03613475949946943, 0.994967901025444, -0.09345135143451778],
                                4.498765567600982e-05, 5.210370619995898, 1.5024407330808837e-05,
                                2.0536880612642e-05, 0.9368228554002694)
    _refused(b, "GS_ERR_RANGE", J, u, du, _rot(th, e), T, frac)
    with pytest.raises(ValueError):
        ref.design(J, u, du, [1, 0, 0, 0], _rot(th, e), T, frac, SHRINK[build])


def _vs_reference(b, build, J, u, du, q_f, T, frac=1.0):
    """gs_eigen_design against the reference designed on the C's own angle (the soft build's
    Q30 quaternion product rounds a micro-slew's angle by ~1e-9 rad): (status, params, ref)."""
    st, p = _design(b, J, u, du, q_f, T, frac)
    if st != "GS_OK":
        return st, p, None
    e = [float(x) for x in p.e]
    r = ref.design(J, u, du, [1, 0, 0, 0], _rot(float(p.theta), e), T, frac, SHRINK[build])
    return st, p, r


@ALL
def test_micro_slew_under_huge_limits_is_designed(build):
    """Regression (was GS_ERR_NO_CONVERGENCE on the three builds): a 1e-6 rad slew under limits
    1e30 N m and 1e20 N m/s. The cubic's root, about sqrt(theta / (j T)) = 3e-15 s, is 56
    halvings below T / 4, where Newton used to start (far above the root it halves s a step:
    40 steps did not reach it); it now starts at s_up = sqrt(2 theta / (j T)), an upper
    bound within sqrt(2) of the root (docs/derivations.md §14), and converges in a few steps."""
    b = BUILDS[build]
    st, p, r = _vs_reference(b, build, [1.0, 1.0, 1.0], 1e30, 1e20, _rot(1e-6), 1000.0)
    assert st == "GS_OK" and 0 < int(p.iters) <= 8
    assert float(p.theta) == pytest.approx(1e-6, rel=1e-2)
    assert 0.0 < r.t_b < 1e-12 and float(p.t_r) == pytest.approx(float(p.t_b) / 2, rel=1e-6)
    for k in ("t_b", "w_c", "a_pk"):
        assert float(getattr(p, k)) == pytest.approx(getattr(r, k), rel=REL[build]), k


@ALL
def test_extreme_limits_design_wherever_the_reference_does(build):
    """Seeded sweep (cheap: 150 designs a build) over limits 1e-25 .. 1e30 N m, torque-rate
    ratios 1e-10 .. 1e10, angles 1e-6 .. 3 rad and T 1e-2 .. 1e6 s on J = 1 (no gyroscopic
    term): wherever the reference designs a slew with a margin (2 t_b <= 0.99 T, the coast
    rate within GS_RATE_MAX = 10 rad/s), the C designs it too, within its iteration cap by far, to the
    reference's burn and coast rate; and it never reports GS_ERR_NO_CONVERGENCE."""
    b = BUILDS[build]
    rng = np.random.default_rng(20261215)
    lo_u = -25.0 if build == "double" else -15.0
    designed = 0
    for _ in range(150):
        th = float(10 ** rng.uniform(-6, math.log10(3.0)))
        u = float(10 ** rng.uniform(lo_u, 30))
        du = u * float(10 ** rng.uniform(-10, 10))
        T = float(10 ** rng.uniform(-2, 6))
        if not (float(np.finfo(b.dtype).tiny) < du < float(np.finfo(b.dtype).max) / 10):
            continue
        e = rng.normal(size=3)
        st, p = _design(b, [1.0, 1.0, 1.0], u, du, _rot(th, e), T)
        assert st != "GS_ERR_NO_CONVERGENCE", (th, u, du, T)
        try:
            r = ref.design([1.0, 1.0, 1.0], u, du, [1, 0, 0, 0], _rot(th, e), T, 1.0, SHRINK[build])
        except ValueError:
            continue   # beyond the largest turn the limits reach in T
        if not (2.0 * r.t_b <= 0.99 * T and r.w_c <= 0.99 * 10.0):
            continue
        st, p, r = _vs_reference(b, build, [1.0, 1.0, 1.0], u, du, _rot(th, e), T)
        assert st == "GS_OK", (th, u, du, T)
        assert 0 <= int(p.iters) <= 8
        rel = REL[build] + 2e-15 / r.w_c   # the reference's root search stops at |dw| <= 1e-15 rad/s
        for k in ("t_b", "w_c"):
            assert float(getattr(p, k)) == pytest.approx(getattr(r, k), rel=rel), (k, th, u, du, T)
        designed += 1
    assert designed >= 40


@ALL
def test_ramp_time_that_underflows_is_refused(build):
    """A jerk limit so large against the acceleration limit that t_j = u_max / du_max
    underflows to 0 (the jerk limit itself finite): the trapezoid would have no ramp
    (t_r = 0); refused with GS_ERR_RANGE, output untouched."""
    b = BUILDS[build]
    big = float(np.finfo(b.dtype).max)
    u, T = (1e-16, 1e5) if build == "double" else (1e-8, 100.0)
    assert float(np.asarray(u, b.dtype) / np.asarray(0.5 * big, b.dtype)) == 0.0
    _refused(b, "GS_ERR_RANGE", [1.0, 1.0, 1.0], u, 0.5 * big, _rot(1e-8), T)


@pytest.mark.parametrize("build, u, du, T, th", [
    ("float", 790360.9579443056, 974525018978.1897, 0.08451326936483383, 9.591291018296033e-05),
    ("double", 9.271761347951993e-10, 4.955504568099296e-14, 152010.35622393526, 0.0332811600984149)])
def test_cubic_converged_step_outside_the_bracket_keeps_the_iterate(build, u, du, T, th):
    """The cubic's last Newton step, within the tolerance, lands outside the bracket (found by
    a search of the iteration in numpy float32 / float64): the iterate is kept, not the step;
    the design still matches the reference."""
    b = BUILDS[build]
    st, p, r = _vs_reference(b, build, [1.0, 1.0, 1.0], u, du, _rot(th), T)
    assert st == "GS_OK" and 0 < int(p.iters) <= 8
    rel = REL[build] + 2e-15 / r.w_c
    for k in ("t_b", "w_c"):
        assert float(getattr(p, k)) == pytest.approx(getattr(r, k), rel=rel), k
