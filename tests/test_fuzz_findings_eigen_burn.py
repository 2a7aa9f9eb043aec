"""Regression tests of the findings of the fuzz harnesses eigen, burn and ell_rj (fuzz/README.md),
fixed in csrc/burn.c, csrc/eigen.c and csrc/elliptic.c, on the float, soft and double cffi
builds. Each case is the fuzzer's input (or its double-range analogue: the same failure one
exponent range further out) with an assertion that failed before the fix."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT

BUILDS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])


def _dbl(b) -> bool:
    return b is DOUBLE


def _normal_min(b) -> float:
    return 2.2250738585072014e-308 if _dbl(b) else 1.1754943508222875e-38


def _real_max(b) -> float:
    return 1.7976931348623157e308 if _dbl(b) else 3.4028234663852886e38


def _burn_bounds(burn, H: float, D: float) -> tuple[Fraction, Fraction]:
    """Torque g_max H and rate (g_max / t_r) H + g_max^2 D of burn.h, exactly (no overflow)."""
    g, tr = Fraction(burn.g_max), Fraction(burn.t_r)
    return g * Fraction(H), g / tr * Fraction(H) + g * g * Fraction(D)


def _design(b, H, D, u, du, t_min=0.0):
    burn = b.ffi.new("gs_burn_t *")
    return b.lib.gs_burn_design(H, D, u, du, t_min, burn), burn


@BUILDS
def test_burn_design_bounds_hold_at_the_ends_of_the_range(b):
    """fuzz_burn: the optimum g* was formed from H^2 (underflowed at H = D = u_lim = du_lim =
    FLT_MIN: rate 1.33 du_lim) and from the quotient g*^2 (overflowed at H = 2.1e-38,
    du_lim = 7.5e37: g = u_lim / H, rate 5 du_lim); both GS_OK burns broke the rate bound of
    burn.h. Now g* = sqrt(du_lim) sqrt(2) / sqrt(H + 2 D + sqrt(H) sqrt(H + 8 D))."""
    tiny = _normal_min(b)
    scale = 1e-269 if _dbl(b) else 1.0          # the double build's analogue of 2.1e-38, 7.5e37
    cases = [(tiny, tiny, tiny, tiny),
             (2.1e-38 * (1e-269 if _dbl(b) else 1.0), 0.0, math.pi, 7.5e37 / scale),
             (6.7e-4, 1e-6, 9e-4, 9e-3)]        # a nanosat burn: unchanged
    for H, D, u, du in cases:
        st, burn = _design(b, H, D, u, du)
        assert st == b.lib.GS_OK, (H, D, u, du)
        torque, rate = _burn_bounds(burn, H, D)
        assert torque <= Fraction(u) * (1 + Fraction(1, 10**5)), (H, D, u, du, float(torque / Fraction(u)))
        assert rate <= Fraction(du) * (1 + Fraction(1, 10**5)), (H, D, u, du, float(rate / Fraction(du)))
        assert 0 < burn.t_r <= burn.t_b / 2 and math.isfinite(burn.g_max)


@BUILDS
def test_burn_design_rejects_ramps_and_plateaus_outside_the_range(b):
    """fuzz_burn: H = 0 with t_min = 2^-141 s gave GS_OK with g_max = +inf; a subnormal ramp
    t_r = 2.8e-44 s (du_lim = FLT_MAX) broke the rate bound by 2 % (its rounding). Both are
    GS_ERR_RANGE now, the burn untouched."""
    t_min = 2.0 ** -1060 if _dbl(b) else 2.0 ** -141
    for args in ((0.0, 0.0, 1.0, 1.0, t_min), (2.6e-7, 100.0, 9.7e-6, _real_max(b), 0.0)):
        burn = b.ffi.new("gs_burn_t *")
        burn.t_b, burn.t_r, burn.g_max = 7.0, 1.0, 0.25
        assert b.lib.gs_burn_design(*args, burn) == b.lib.GS_ERR_RANGE, args
        assert (burn.t_b, burn.t_r, burn.g_max) == (7.0, 1.0, 0.25)


def _short_burn(b, t_b: float, t_r: float):
    burn = b.ffi.new("gs_burn_t *")
    burn.t_b, burn.t_r = t_b, t_r
    burn.g_max = 1.0 / (burn.t_b - burn.t_r)       # as gs_burn_design sets it (in gs_real_t)
    if not _dbl(b):
        burn.g_max = float(np.float32(1.0) / (np.float32(burn.t_b) - np.float32(burn.t_r)))
    return burn


@BUILDS
def test_burn_eval_of_a_short_burn_is_finite_and_exact(b):
    """fuzz_burn: a burn of gs_burn_design with t_b = 1e-20 s, t_r = 5e-21 s (g_max = 2e20 /s)
    gave GS_OK with r = g = NaN at t = 0: the slope g_max / t_r overflowed (inf * 0); and the
    plateau's sigma = g_max (t_r^2 / 6 + ...) underflowed to 0 for t_b = 2.3e-23 s. Now r, g,
    sigma are finite and equal the trapezoid's values (relative 1e-5)."""
    f = 1e-140 if _dbl(b) else 1.0
    r, g, s = (b.ffi.new("gs_real_t *") for _ in range(3))
    for t_b, t_r in ((1e-20 * f, 5e-21 * f), (2.3e-23 * f, 4.2e-24 * f)):
        burn = _short_burn(b, t_b, t_r)
        tb, tr, gm = burn.t_b, burn.t_r, burn.g_max
        for frac in (0.0, 0.25, 0.5, 0.75, 1.0):
            t = float((np.float64 if _dbl(b) else np.float32)(frac * tb))   # the time the library sees
            assert b.lib.gs_burn_eval(burn, t, r, g, s) == b.lib.GS_OK
            assert all(math.isfinite(v) for v in (r[0], g[0], s[0])), (t_b, frac)
            # the trapezoid in exact arithmetic
            T, TR, GM, TB = (Fraction(v) for v in (t, tr, gm, tb))
            if T <= TR:
                ge, se = GM * T / TR, GM * T ** 3 / (6 * TR)
            elif TB - T <= TR:
                v = TB - T
                ge, se = GM * v / TR, T - TB / 2 + GM * v ** 3 / (6 * TR)
            else:
                u = T - TR
                ge, se = GM, GM * (TR ** 2 / 6 + TR * u / 2 + u ** 2 / 2)
            assert abs(Fraction(g[0]) - ge) <= Fraction(1, 10**5) * GM, (t_b, frac, g[0], float(ge))
            assert abs(Fraction(s[0]) - se) <= Fraction(1, 10**5) * TB, (t_b, frac, s[0], float(se))
        assert b.lib.gs_burn_eval(burn, 0.0, r, g, s) == b.lib.GS_OK and (r[0], g[0], s[0]) == (0.0, 0.0, 0.0)


@BUILDS
def test_rj_next_on_a_run_with_its_step_count_out_of_range(b):
    """fuzz_ell_rj (timeout): a run with state 1 and n outside [0, GS_ELL_DUP_MAX] (a corrupted
    copy) ran gs_ell_rj_next's loop `steps` times (INT32_MAX: a hang, and n++ overflowed).
    Now GS_ERR_NOT_INIT at once, the run untouched; a run gs_ell_rj_start set up is unchanged."""
    lib, ffi = b.lib, b.ffi
    s = ffi.new("gs_ell_rj_run_t *")
    out = ffi.new("gs_real_t *")
    for n in (41, -1, 2**31 - 1, -2**31):
        assert lib.gs_ell_rj_start(s, 0.2, 0.7, 1.0, 1.7, 1.5 * 1.0 * 0.7) == lib.GS_OK
        s.n = n
        s.x = float("nan")      # never converges: only the bound on n ends the loop
        before = bytes(ffi.buffer(s))
        assert lib.gs_ell_rj_next(s, 2**31 - 1) == lib.GS_ERR_NOT_INIT, n
        assert bytes(ffi.buffer(s)) == before
    assert lib.gs_ell_rj_start(s, 0.2, 0.7, 1.0, 1.7, 1.5 * 1.0 * 0.7) == lib.GS_OK
    assert lib.gs_ell_rj_next(s, 2**31 - 1) == lib.GS_OK and 0 < s.n <= 40
    assert lib.gs_ell_rj_end(s, out) == lib.GS_OK and out[0] > 0


def _eigen(b, J, u_max, du_max, T, q_f, frac=0.8):
    r = b.ffi.new("gs_eigen_req_t *")
    r.J, r.u_max, r.du_max, r.frac = J, u_max, du_max, frac
    r.q_i, r.q_f, r.T = [1.0, 0.0, 0.0, 0.0], q_f, T
    p = b.ffi.new("gs_eigen_t *")
    return b.lib.gs_eigen_design(r, p), p


@BUILDS
def test_eigen_track_ref_feed_forward_with_gains_beyond_the_range(b):
    """fuzz_eigen: gs_eigen_track_ref formed k_w J_g, which overflowed to +inf for a large
    body (J_g = 1e36 kg m^2, k_w = 1e3 /s in float: 1e39), so the feed-forward read as 0 and
    w_d = w(t). Now u_ff / J_g / k_w: w_d - w(t) equals J e phi'' + w x J w over k_w J_g."""
    lib, ffi = b.lib, b.ffi
    big = 1e270 if _dbl(b) else 1.0
    J = [1e36 * big, 2e36 * big, 3e36 * big]
    st, p = _eigen(b, J, 1e34 * big, 1e34 * big, 120.0, [0.5, 0.5, 0.5, 0.5])
    assert st == lib.GS_OK
    k_w, t, dt = 1e3, 0.25 * p.t_b, 0.1 * p.t_b   # in the spin-up
    J_g = ffi.new("gs_real_t[3]", J)
    q_d, w_d = ffi.new("gs_real_t[4]"), ffi.new("gs_real_t[3]")
    w = ffi.new("gs_real_t[3]")
    d0, d1 = ffi.new("gs_real_t *"), ffi.new("gs_real_t *")
    assert lib.gs_eigen_track_ref(p, J_g, k_w, t, dt, q_d, w_d) == lib.GS_OK
    assert lib.gs_eigen_eval(p, t, ffi.NULL, w, ffi.NULL) == lib.GS_OK
    assert lib.gs_eigen_profile(p, t, ffi.NULL, d0, ffi.NULL) == lib.GS_OK
    assert lib.gs_eigen_profile(p, t + dt, ffi.NULL, d1, ffi.NULL) == lib.GS_OK
    dd = (d1[0] - d0[0]) / dt
    assert dd != 0.0                                  # t is in the spin-up: a feed-forward to apply
    wv = np.array([w[i] for i in range(3)])
    Jw = np.array([p.J[i] for i in range(3)]) * wv
    g = np.cross(wv, Jw)
    for i in range(3):
        ff = (p.J[i] * p.e[i] * dd + g[i]) / J[i] / k_w
        assert abs((w_d[i] - w[i]) - ff) <= 1e-3 * abs(ff) + 1e-6 * abs(w[i]), (i, w_d[i] - w[i], ff)


@BUILDS
def test_eigen_profile_never_extrapolates_the_spin_down(b):
    """fuzz_eigen (soft): at t just at the rounded T - t_b, T - t exceeded t_b and the burn was
    evaluated past its end; with a tiny ramp (t_r = u_max / du_max = 3.3e-40 s, jerk 3e38
    rad/s^3) the cubic gave phi = 8.7e24 rad. Now phi stays in [0, theta] and within w_c (T - t)
    of theta. The test looks for an arrival T whose T - t_b rounds down (so that the probed t
    lies past the burn's start), over u_max, and asserts it found some."""
    lib, ffi = b.lib, b.ffi
    ft = np.float64 if _dbl(b) else np.float32
    du = 1e308 if _dbl(b) else 3e38
    c, s = math.cos(1.69 / 2), math.sin(1.69 / 2)
    phi, dphi = ffi.new("gs_real_t *"), ffi.new("gs_real_t *")
    probed = 0
    for u_max in np.linspace(0.05, 0.2, 61):
        T = 8183.0
        st, p = _eigen(b, [1.0, 1.0, 1.0], float(u_max), du, T, [c, s * 0.6, s * 0.8, 0.0])
        assert st == lib.GS_OK and p.t_r < 1e-30
        t0 = ft(p.T) - ft(p.t_b)
        for t in (np.nextafter(t0, ft(-np.inf)), t0, np.nextafter(t0, ft(np.inf))):
            if t >= t0 and Fraction(float(p.T)) - Fraction(float(t)) > Fraction(p.t_b):
                probed += 1          # the spin-down branch at T - t > t_b: the case of the finding
            assert lib.gs_eigen_profile(p, float(t), phi, dphi, ffi.NULL) == lib.GS_OK
            assert 0.0 <= phi[0] <= p.theta and 0.0 <= dphi[0] <= p.w_c * (1 + 1e-6), (u_max, t, phi[0], dphi[0])
            assert p.theta - phi[0] <= p.w_c * (float(p.T) - float(t)) * (1 + 1e-3) + 1e-6 * p.theta, (u_max, t, phi[0])
        if probed >= 4:
            break
    assert probed >= 4


@BUILDS
def test_burn_eval_of_a_rectangular_burn(b):
    """A burn with t_r = 0 (valid: 0 <= t_r <= t_b / 2; not one gs_burn_design returns) is the
    rectangle g = g_max on (0, t_b): the ramp's t / t_r and v / t_r are taken as 0 there
    (no 0 / 0), so r goes 0 -> 1 linearly and sigma = g_max t^2 / 2."""
    burn = b.ffi.new("gs_burn_t *")
    burn.t_b, burn.t_r, burn.g_max = 2.0, 0.0, 0.5
    r, g, s = (b.ffi.new("gs_real_t *") for _ in range(3))
    for t, want in ((0.0, (0.0, 0.0, 0.0)), (1.0, (0.5, 0.5, 0.25)), (1.5, (0.75, 0.5, 0.5625)), (2.0, (1.0, 0.0, 1.0))):
        assert b.lib.gs_burn_eval(burn, t, r, g, s) == b.lib.GS_OK
        assert (r[0], g[0], s[0]) == pytest.approx(want, abs=1e-6), t
