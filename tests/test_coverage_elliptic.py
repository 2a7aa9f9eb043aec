"""Elliptic kernels (include/geoslew/elliptic.h): the edge cases the coverage gate (issue 10)
found untested, on the float, soft (GS_SOFT_KERNELS) and double builds. Each asserts a
status with the output left untouched, or a value against scipy.special / the exact
identity it must meet.

- AGM with a zero argument is 0; among subnormals the two means are adjacent numbers and
  the AGM ends when their mean rounds onto one of them (still between the two).
- Carlson RF/RD/RJ refuse any pairwise sum below GS_ELL_ARG_MIN, whichever pair it is.
- RD(x, x, x) = RJ(x, x, x, x) = x^-3/2 overflows the double range for x = 1e-250
  (GS_ERR_NONFINITE); RD(0, y, y) = 3 pi / (4 y^3/2) likewise.
- RJ with a caller's delta that makes 1 + e <= 0 in an RC correction is GS_ERR_RANGE; a
  delta inconsistent with x, y, z, p whose correction is infinite (d^2 underflows) ends in
  RC's duplication cap (GS_ERR_NO_CONVERGENCE), never in a non-finite GS_OK.
- Jacobi: the phase form on the separatrix is GS_ERR_RANGE; a chain changed after its init
  (a non-finite table entry, a non-finite agm) gives GS_ERR_NONFINITE, output untouched.
"""

from __future__ import annotations

import math

import pytest
import scipy.special as sp

from pyharness.flight import DOUBLE, FLOAT, SOFT

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}


def _tiny(b) -> float:
    return 5e-324 if b.ctype == "double" else 2.0 ** -149


def _call(b, func, *args):
    o = b.ffi.new("gs_real_t *", 123.0)
    st = getattr(b.lib, func)(*args, o)
    return st, o[0]


@pytest.mark.parametrize("name", BUILDS)
def test_agm_zero_argument_and_adjacent_subnormals(name: str) -> None:
    b = BUILDS[name]
    for a_, b_ in ((0.0, 1.0), (1.0, 0.0), (0.0, 0.0)):
        st, v = _call(b, "gs_ell_agm", a_, b_)
        assert st == b.lib.GS_OK and v == 0.0
    t = _tiny(b)
    # (2t + 3t)/2 = 2.5t rounds (to even) onto 2t: once onto the smaller, once onto the larger
    for a_, b_ in ((2 * t, 3 * t), (3 * t, 2 * t), (4 * t, 5 * t), (5 * t, 4 * t)):
        st, v = _call(b, "gs_ell_agm", a_, b_)
        assert st == b.lib.GS_OK
        assert min(a_, b_) <= v <= max(a_, b_)


@pytest.mark.parametrize("name", BUILDS)
def test_carlson_every_pairwise_sum_checked(name: str) -> None:
    b = BUILDS[name]
    for x, y, z in ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)):
        for func, args in (("gs_ell_rf", (x, y, z)), ("gs_ell_rj", (x, y, z, 1.0)),
                           ("gs_ell_rj_delta", (x, y, z, 1.0, 1.0))):
            assert _call(b, func, *args) == (b.lib.GS_ERR_RANGE, 123.0), (func, args)
    # the same arguments permuted, all pairwise sums in range: RF is symmetric
    ref = sp.elliprf(0.0, 1.0, 2.0)
    tol = 1e-13 if b.ctype == "double" else 1e-6
    for args in ((0.0, 1.0, 2.0), (1.0, 0.0, 2.0), (2.0, 1.0, 0.0)):
        st, v = _call(b, "gs_ell_rf", *args)
        assert st == b.lib.GS_OK and v == pytest.approx(ref, rel=tol)


def test_rd_rj_overflow_is_nonfinite_in_double() -> None:
    b = DOUBLE
    x = 1e-250
    assert _call(b, "gs_ell_rd", x, x, x) == (b.lib.GS_ERR_NONFINITE, 123.0)
    assert _call(b, "gs_ell_rd", 0.0, x, x) == (b.lib.GS_ERR_NONFINITE, 123.0)
    assert _call(b, "gs_ell_rj", x, x, x, x) == (b.lib.GS_ERR_NONFINITE, 123.0)
    # 1e-100: x^-3/2 = 1e150 is in range and exact
    for func, args in (("gs_ell_rd", (1e-100,) * 3), ("gs_ell_rj", (1e-100,) * 4)):
        st, v = _call(b, func, *args)
        assert st == b.lib.GS_OK and v == pytest.approx(1e150, rel=1e-13)


@pytest.mark.parametrize("name", BUILDS)
def test_rj_delta_inconsistent_with_the_arguments(name: str) -> None:
    b = BUILDS[name]
    # e = delta / d^2 with d = (sqrt2 + 1)^3: 1 + e < 0 in the first RC correction
    assert _call(b, "gs_ell_rj_delta", 1.0, 1.0, 1.0, 2.0, -1.0e6) == (b.lib.GS_ERR_RANGE, 123.0)
    # the consistent delta = (p - x)(p - y)(p - z) = 1 gives RJ
    st, v = _call(b, "gs_ell_rj_delta", 1.0, 1.0, 1.0, 2.0, 1.0)
    assert st == b.lib.GS_OK
    assert v == pytest.approx(sp.elliprj(1.0, 1.0, 1.0, 2.0), rel=1e-12 if b.ctype == "double" else 1e-5)
    # tiny x = y = z, p = 2x: d^2 underflows to 0, so a delta far from the consistent
    # (p - x)^3 = x^3 makes e infinite; RC(1, inf) cannot converge and the duplication cap
    # ends it
    s = 1e-200 if b.ctype == "double" else 1e-20
    assert _call(b, "gs_ell_rj_delta", s, s, s, 2 * s, 1.0) == (b.lib.GS_ERR_NO_CONVERGENCE, 123.0)
    # x = y = z = p: no duplication step at all, RJ = x^-3/2
    st, v = _call(b, "gs_ell_rj", s, s, s, s)
    assert st == b.lib.GS_OK and v == pytest.approx(s ** -1.5, rel=1e-12 if b.ctype == "double" else 1e-5)


def _chain(b, mc: float = 0.3):
    jc = b.ffi.new("gs_ell_jacobi_t *")
    assert b.lib.gs_ell_jacobi_init(jc, mc) == b.lib.GS_OK
    return jc


@pytest.mark.parametrize("name", BUILDS)
def test_jacobi_phase_separatrix_and_changed_chain(name: str) -> None:
    b = BUILDS[name]
    o = b.ffi.new("gs_real_t[3]", [7.0, 7.0, 7.0])
    sc = b.ffi.new("gs_real_t[2]", [7.0, 7.0])
    jc = _chain(b, 0.0)                       # the separatrix: no Landen phase
    assert b.lib.gs_ell_jacobi_phase(jc, 0.5, o, sc) == b.lib.GS_ERR_RANGE
    assert list(o) == [7.0] * 3 and list(sc) == [7.0] * 2
    # a chain whose table was changed after its init: the outputs are not finite
    jc = _chain(b)
    jc.en[0] = math.inf
    assert b.lib.gs_ell_jacobi_reduced(jc, 0.5, o) == b.lib.GS_ERR_NONFINITE
    assert b.lib.gs_ell_jacobi(jc, 0.5, o) == b.lib.GS_ERR_NONFINITE
    assert b.lib.gs_ell_jacobi_phase(jc, 0.5, o, sc) == b.lib.GS_ERR_NONFINITE
    assert list(o) == [7.0] * 3 and list(sc) == [7.0] * 2
    # a non-finite agm: the tiny-argument form keeps sn, cn, dn finite but not the phase
    jc = _chain(b)
    jc.agm = math.inf
    assert b.lib.gs_ell_jacobi_phase(jc, 1e-30, o, sc) == b.lib.GS_ERR_NONFINITE
    assert list(o) == [7.0] * 3 and list(sc) == [7.0] * 2
    # the unchanged chain: sn^2 + cn^2 = 1 and the phase is (sin, cos) of r pi / (2K)
    jc = _chain(b)
    assert b.lib.gs_ell_jacobi_phase(jc, 0.5, o, sc) == b.lib.GS_OK
    tol = 1e-13 if b.ctype == "double" else 1e-6
    assert o[0] ** 2 + o[1] ** 2 == pytest.approx(1.0, abs=tol)
    assert sc[0] == pytest.approx(math.sin(0.5 * math.pi / (2 * jc.K)), abs=tol)
    assert sc[1] == pytest.approx(math.cos(0.5 * math.pi / (2 * jc.K)), abs=tol)


@pytest.mark.parametrize("name", BUILDS)
def test_rj_cap_for_extreme_p(name: str) -> None:
    """elliptic.h: GS_ERR_NO_CONVERGENCE "only for extreme argument ratios". p does not move
    the duplication's limit (set by x, y, z), so with p = ARG_MAX and x, y, z near ARG_MIN
    the spread, dominated by p, needs more than GS_ELL_DUP_MAX = 40 quarterings; with p
    near x, y, z the same RJ converges."""
    b = BUILDS[name]
    d = b.ctype == "double"
    s, big = (1e-280, 1e100) if d else (1e-20, 1e10)
    for x in (s, 0.0):
        assert _call(b, "gs_ell_rj", x, s, s, big) == (b.lib.GS_ERR_NO_CONVERGENCE, 123.0)
        assert _call(b, "gs_ell_rj_delta", x, s, s, big, big ** 3) == (b.lib.GS_ERR_NO_CONVERGENCE, 123.0)
    st, v = _call(b, "gs_ell_rj", 1.0, 2.0, 3.0, 4.0)
    assert st == b.lib.GS_OK and v == pytest.approx(sp.elliprj(1.0, 2.0, 3.0, 4.0), rel=1e-13 if d else 2e-6)


@pytest.mark.parametrize("name", BUILDS)
def test_rj_next_refuses_a_step_count_below_one(name: str) -> None:
    """gs_ell_rj_next with steps < 1 is GS_ERR_RANGE and leaves the run as it was: the
    next call with steps >= 1 finishes it to the one-shot RJ's bits."""
    b = BUILDS[name]
    x, y, z, p = 0.5, 1.0, 2.0, 1.5
    s = b.ffi.new("gs_ell_rj_run_t *")
    assert b.lib.gs_ell_rj_start(s, x, y, z, p, (p - x) * (p - y) * (p - z)) == b.lib.GS_OK
    assert b.lib.gs_ell_rj_next(s, 1) == b.lib.GS_PENDING
    before = bytes(b.ffi.buffer(s))
    for steps in (0, -1, -2 ** 31):
        assert b.status_name(b.lib.gs_ell_rj_next(s, steps)) == "GS_ERR_RANGE"
        assert bytes(b.ffi.buffer(s)) == before
    assert b.lib.gs_ell_rj_next(s, 40) == b.lib.GS_OK
    o = b.ffi.new("gs_real_t *")
    assert b.lib.gs_ell_rj_end(s, o) == b.lib.GS_OK
    assert (o[0], ) == (_call(b, "gs_ell_rj", x, y, z, p)[1], )
    assert o[0] == pytest.approx(sp.elliprj(x, y, z, p), rel=1e-13 if b.ctype == "double" else 2e-6)


@pytest.mark.parametrize("name", BUILDS)
def test_rj_with_p_far_above_x_y_z(name: str) -> None:
    """RJ with p up to 1e12 times max(x, y, z): the duplication runs 25 to 40 steps, where
    4^-3n alone underflows float (below 1e-45 from n = 25 on) while the RC corrections'
    e = 4^-3n delta / d^2 stays near 1/64; elliptic.c forms e as a product of three bounded
    factors, so the float RJ meets the header's 2e-6 (it was 2e-3 to 8 % off before). The
    double build stops at its duplication cap for the most extreme ratio (GS_ERR_NO_CONVERGENCE,
    documented), never a wrong GS_OK."""
    b = BUILDS[name]
    d = b.ctype == "double"
    cases = [(1e-3, 2e-3, 5e-4, 1e9), (0.0, 2e-3, 5e-4, 1e9), (1.0, 2.0, 3.0, 1e8), (0.5, 1.0, 0.25, 1e6),
             (3e-7, 1e-6, 2e-6, 5e9)]
    for x, y, z, p in cases:
        st, v = _call(b, "gs_ell_rj", x, y, z, p)
        assert st == b.lib.GS_OK, (x, y, z, p)
        assert v == pytest.approx(sp.elliprj(x, y, z, p), rel=1e-13 if d else 2e-6), (x, y, z, p)
        st, v2 = _call(b, "gs_ell_rj_delta", x, y, z, p, (p - x) * (p - y) * (p - z))
        assert st == b.lib.GS_OK and v2 == pytest.approx(v, rel=1e-13 if d else 1e-6)
    st, v = _call(b, "gs_ell_rj", 1e-12, 5e-17, 3e-18, 2e9)     # p / max = 2e21
    if d:
        assert (st, v) == (b.lib.GS_ERR_NO_CONVERGENCE, 123.0)
    else:
        assert st == b.lib.GS_OK and v == pytest.approx(sp.elliprj(1e-12, 5e-17, 3e-18, 2e9), rel=2e-6)
