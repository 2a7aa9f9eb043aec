"""Edges of the burn design (csrc/burn.c, docs/derivations.md §15), issue 10's coverage
gate: the zero and the stretched zero-momentum burn, burns built by hand (rectangular ramps,
an inconsistent plateau: the clamps), durations the precision cannot represent (refused
with GS_ERR_RANGE, outputs untouched), the planner's closed-form start skipped, and the
fixed point within 1e-4 of T/2 (GS_ERR_TIME). On the three builds."""

from __future__ import annotations

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference import burn as rb

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
U_MAX, DU_MAX = 1e-3, 1e-2
SENTINEL = 12.5   # written into the outputs before a refused call: must stay


def _burn(b, t_b, t_r, g_max):
    p = b.ffi.new("gs_burn_t *")
    p.t_b, p.t_r, p.g_max = t_b, t_r, g_max
    return p


def _eval(b, burn, t):
    r, g, s = (b.ffi.new(f"{b.ctype} *") for _ in range(3))
    assert b.lib.gs_burn_eval(burn, t, r, g, s) == b.lib.GS_OK
    return float(r[0]), float(g[0]), float(s[0])


def _warp(b, burn, T, t):
    r, g, s = (b.ffi.new(f"{b.ctype} *") for _ in range(3))
    assert b.lib.gs_burn_warp(burn, T, t, r, g, s) == b.lib.GS_OK
    return float(r[0]), float(g[0]), float(s[0])


def _design(b, H, D, u, du, t_min=0.0):
    p = _burn(b, SENTINEL, SENTINEL, SENTINEL)
    return b.status_name(b.lib.gs_burn_design(H, D, u, du, t_min, p)), p


def _plan(b, H, D, T, u=U_MAX, du=DU_MAX):
    p = _burn(b, SENTINEL, SENTINEL, SENTINEL)
    s = b.ffi.new(f"{b.ctype} *", SENTINEL)
    st = b.status_name(b.lib.gs_burn_plan(H, D, T, u, du, p, s))
    return st, p, float(s[0])


def _untouched(p, *scalars):
    assert (float(p.t_b), float(p.t_r), float(p.g_max)) == (SENTINEL,) * 3
    assert all(x == SENTINEL for x in scalars)


@ALL
def test_zero_burn_is_the_arrived_motion(build):
    """H = 0, t_min = 0: the zero burn (t_b = 0) evaluates as arrived (r = 1, no torque) and
    its warp is the coast sigma = t from the start."""
    b = BUILDS[build]
    st, z = _design(b, 0.0, 0.0, U_MAX, DU_MAX)
    assert st == "GS_OK" and (z.t_b, z.t_r, z.g_max) == (0.0, 0.0, 0.0)
    for t in (0.0, 3.0):
        assert _eval(b, z, t) == (1.0, 0.0, 0.0)
    r, g, s = _warp(b, z, 50.0, 20.0)
    assert (r, g) == (1.0, 0.0) and s == pytest.approx(20.0)


@ALL
def test_stretched_zero_momentum_burn_is_the_reference_triangle(build):
    """H = 0 with t_min > 0: no ramp of its own, the triangle of length t_min (t_r = t_min/2,
    g_max = 2/t_min), as the reference designs it; r reaches 1 at t_b."""
    b = BUILDS[build]
    st, d = _design(b, 0.0, 0.0, U_MAX, DU_MAX, t_min=8.0)
    ref = rb.design(0.0, 0.0, U_MAX, DU_MAX, t_min=8.0)
    assert st == "GS_OK"
    assert (float(d.t_b), float(d.t_r), float(d.g_max)) == pytest.approx((ref.t_b, ref.t_r, ref.g_max), rel=1e-7)
    assert _eval(b, d, 8.0)[0] == pytest.approx(1.0, abs=1e-6)
    assert _eval(b, d, 4.0) == pytest.approx((0.5, 0.25, 2.0 / 3.0), rel=1e-6)


@ALL
def test_rectangular_burn_built_by_hand(build):
    """A checked burn may have no ramps (t_r = 0, gs_burn_eval's contract): the rectangle
    g = g_max, r = g_max t, sigma = g_max t^2 / 2 on (0, t_b)."""
    b = BUILDS[build]
    p = _burn(b, 2.0, 0.0, 0.5)
    for t in (0.5, 1.0, 1.5):
        assert _eval(b, p, t) == pytest.approx((0.5 * t, 0.5, 0.25 * t * t), rel=1e-6)


@ALL
def test_inconsistent_plateau_is_clamped(build):
    """A hand-built burn whose plateau is not 1 / (t_b - t_r) (g_max = 10 on t_b = 2, t_r = 1)
    passes the check; the clamps keep r in [0, 1] and sigma in [0, t_b / 2]."""
    b = BUILDS[build]
    p = _burn(b, 2.0, 1.0, 10.0)
    assert _eval(b, p, 1.0) == (1.0, 10.0, 1.0)     # r = 5, sigma = 5/3 clamped
    r, g, s = _eval(b, p, 1.1)                       # ramp down: r = 1 - 5 * 0.81 < 0
    assert r == 0.0 and g == pytest.approx(9.0, rel=1e-6) and 0.0 <= s <= 1.0


@ALL
def test_warp_clamps_times_before_the_start(build):
    b = BUILDS[build]
    st, d = _design(b, 6e-4, 1e-6, U_MAX, DU_MAX)
    assert st == "GS_OK"
    assert _warp(b, d, 120.0, -5.0) == _warp(b, d, 120.0, 0.0) == (0.0, 0.0, 0.0)


def _extremes(b):
    fi = np.finfo(b.dtype)
    return float(fi.max), float(fi.tiny), float(fi.smallest_subnormal)


@ALL
def test_unrepresentable_durations_are_refused(build):
    """GS_ERR_RANGE, outputs untouched, when the least-time burn has no positive finite
    duration in this precision: the acceleration overflowing (a subnormal momentum, huge
    limits), its inverse overflowing (a huge momentum, a tiny torque), a duration above
    GS_BURN_T_MAX, and no ramp left (D g^2 rounding onto du_lim)."""
    b = BUILDS[build]
    big, tiny, sub = _extremes(b)
    for args in [(sub, 0.0, big, big), (big ** 0.5 * 1e3, 0.0, tiny, 1.0), (1.0, 0.0, 1e-7, 1.0),
                 (tiny, 1.0, 1.0, 1e-2)]:
        st, p = _design(b, *args)
        assert st == "GS_ERR_RANGE", args
        _untouched(p)


@ALL
def test_plan_refuses_what_design_refuses(build):
    """The planner's own checks (T above GS_BURN_T_MAX) and the design's (a negative turning
    bound, no torque-rate margin, durations out of range after the closed form's start is
    skipped for a non-finite H0 / u_lim or turning term): refused, outputs untouched."""
    b = BUILDS[build]
    big, tiny, _ = _extremes(b)
    cases = [((1e-3, 0.0, 2e6), "GS_ERR_RANGE"), ((1e-3, -1.0, 100.0), "GS_ERR_RANGE"),
             ((big ** 0.5 * 1e3, 0.0, 100.0, tiny * 1e3, 1e-2), "GS_ERR_RANGE"),
             ((1e-10, big, 100.0), "GS_ERR_RANGE"),
             ((1e-20, 0.0, 1e-30), "GS_ERR_TIME")]
    for args, want in cases:
        st, p, s = _plan(b, *args)
        assert st == want, args
        _untouched(p, s)
    st, p, s = _plan(b, 1e-3, 0.0, 100.0, 1e-3, 0.0)
    assert st == "GS_ERR_RANGE"
    _untouched(p, s)


@ALL
@pytest.mark.parametrize("H,D", [(1e-3, 1e-1), (1e-3, 1.0), (1e-4, 1e-2)])
def test_plan_without_the_torque_bound_start_matches_the_reference(build, H, D):
    """D0 u_lim^2 / H0^2 above du_lim: the torque-bound regime has no ramp (its closed form
    is skipped); the iteration from t = 0 still finds the reference's fixed point."""
    b = BUILDS[build]
    assert D * U_MAX ** 2 / H ** 2 > DU_MAX
    st, p, s = _plan(b, H, D, 120.0)
    ref, s_ref = rb.plan(H, D, 120.0, U_MAX, DU_MAX)
    assert st == "GS_OK"
    assert ref.t_b <= float(p.t_b) <= ref.t_b * (1 + 1.5e-4)
    assert s - 1.0 == pytest.approx(s_ref - 1.0, rel=2e-4)
    cb = rb.Burn(float(p.t_b), float(p.t_r), float(p.g_max))
    assert rb.torque_bound(cb, H * s) <= U_MAX * (1 + 1e-5)
    assert rb.rate_bound(cb, H * s, D * s * s) <= DU_MAX * (1 + 1e-5)


@ALL
@pytest.mark.parametrize("frac", [0.49997, 0.49998])
def test_fixed_point_within_the_margin_of_half_T_is_refused(build, frac):
    """Torque-bound regime (D0 = 0): the closed form gives the fixed point t_b = frac T at the
    first design; lengthened by the relative 1e-4 it no longer fits twice in T: GS_ERR_TIME,
    outputs untouched. (0.4999 T still fits: GS_OK with t_b just below T / 2.)"""
    b = BUILDS[build]
    T, tr = 100.0, U_MAX / DU_MAX

    def h_for(f):   # t_b (T - t_b) = q T + t_r (T - t_b), H0 = q u_max
        tb = f * T
        return (tb * (T - tb) - tr * (T - tb)) / T * U_MAX

    st, p, s = _plan(b, h_for(frac), 0.0, T)
    assert st == "GS_ERR_TIME"
    _untouched(p, s)
    st, p, s = _plan(b, h_for(0.4999), 0.0, T)
    assert st == "GS_OK" and 0.4999 * T <= float(p.t_b) < 0.5 * T
    assert s == pytest.approx(T / (T - float(p.t_b)), rel=1e-6)


@ALL
def test_zero_momentum_plan_is_the_zero_burn(build):
    """H0 = 0 (a motion at rest): the zero burn at scale 1, as the reference plans it."""
    b = BUILDS[build]
    st, p, s = _plan(b, 0.0, 0.0, 100.0)
    ref, s_ref = rb.plan(0.0, 0.0, 100.0, U_MAX, DU_MAX)
    assert st == "GS_OK" and (float(p.t_b), float(p.t_r), float(p.g_max), s) == (ref.t_b, ref.t_r, ref.g_max, s_ref)


@ALL
def test_closed_form_start_skipped_when_it_overflows_or_underflows(build):
    """The torque-bound start is taken only when its quadratic is finite with a positive
    root: a ramp t_r = u_lim / du_lim that overflows is then refused by the design
    (GS_ERR_RANGE, untouched); a discriminant that overflows, or a root that underflows to
    0 (a subnormal T), starts the iteration from t = 0 instead, which plans the burn
    designed for its own scale (huge limits: the design of the reference) or refuses it
    (burns longer than a subnormal T: GS_ERR_TIME, untouched)."""
    b = BUILDS[build]
    big, tiny, sub = _extremes(b)
    st, p, s = _plan(b, 1e-3, 0.0, 100.0, big ** 0.75, tiny)       # t_r = u / du overflows
    assert st == "GS_ERR_RANGE"
    _untouched(p, s)
    st, p, s = _plan(b, 1e-3, 0.0, 1e5, big ** 0.75, 1.0)          # (T + t_r)^2 overflows
    assert st == "GS_OK"
    d = rb.design(1e-3 * s, 0.0, big ** 0.75, 1.0)
    assert float(p.t_b) == pytest.approx(d.t_b, rel=2e-4) and float(p.t_r) == pytest.approx(d.t_r, rel=1e-5)
    assert s == pytest.approx(1e5 / (1e5 - float(p.t_b)), rel=1e-6)
    st, p, s = _plan(b, 1e-20, 0.0, sub * 64, 1e-3, 1e3)           # T (q + t_r) underflows to 0
    assert st == "GS_ERR_TIME"
    _untouched(p, s)


@ALL
def test_slow_contraction_next_to_half_T_is_refused(build):
    """Torque-bound regime, fixed point at 0.49999 T: the contraction there is
    (t_b - t_r) / (T - t_b), about 1 - 1e-4. In double the closed-form start is the fixed
    point (converged at once), lengthened by 1e-4 it no longer fits: GS_ERR_TIME; in
    float32 the rounded start creeps and GS_BURN_PLAN_ITER_MAX iterations do not settle
    within 1e-5: GS_ERR_NO_CONVERGENCE. Either way refused, outputs untouched."""
    b = BUILDS[build]
    T, tr = 100.0, U_MAX / DU_MAX
    tb = 0.49999 * T
    st, p, s = _plan(b, (tb * (T - tb) - tr * (T - tb)) / T * U_MAX, 0.0, T)
    assert st == ("GS_ERR_TIME" if build == "double" else "GS_ERR_NO_CONVERGENCE")
    _untouched(p, s)
