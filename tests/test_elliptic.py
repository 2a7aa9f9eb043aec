"""Elliptic kernels of the math layer (include/geoslew/elliptic.h) against scipy.special
(ellipk/ellipkm1, ellipj, elliprf, elliprd, elliprj) on the float, soft and double builds.

Near the separatrix scipy's ellipj takes m = 1 - m' and loses m' below about 1e-6, so there
the truth is a 50-digit Landen descent on m' itself (tests/_ell_decimal.py).

Tolerances: float32 results are held to a few float32 ulps of O(1) values (2^-24 = 6e-8)
plus the argument's own rounding, ulp(u) |d sn/du| <= 6e-8 |u|; double to 1e-13.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.special as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness.flight import DOUBLE, FLOAT, SOFT

import _ell_decimal as ed

BINDINGS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE, GS_ERR_NOT_INIT = 0, -1, -2, -7, -8


def is_double(b) -> bool:
    return b.ctype == "double"


def tol(b, scale: float = 1.0) -> float:
    return (1e-13 if is_double(b) else 6e-7) * scale


def rnd(b, x: float) -> float:
    return float(b.dtype.type(x))


def jac(b, u: float, mc: float) -> tuple[int, np.ndarray]:
    o = b.ffi.new("gs_real_t[3]")
    st_ = b.lib.gs_ell_sncndn(u, mc, o)
    return st_, np.array(list(o))


@pytest.mark.parametrize("name", list(BINDINGS))
def test_k_against_scipy(name):
    b = BINDINGS[name]
    out = b.ffi.new("gs_real_t *")
    for mc in np.logspace(-15, 0, 31):
        mc = rnd(b, mc)
        assert b.lib.gs_ell_kc(mc, out) == GS_OK
        assert out[0] == pytest.approx(sp.ellipkm1(mc), rel=tol(b, 0.5))
    agm = b.ffi.new("gs_real_t *")
    assert b.lib.gs_ell_agm(1.0, rnd(b, 0.25), agm) == GS_OK
    assert agm[0] == pytest.approx(math.pi / (2 * sp.ellipkm1(0.0625)), rel=tol(b, 0.5))


@pytest.mark.parametrize("name", list(BINDINGS))
@pytest.mark.parametrize("mc", [1.0, 0.97, 0.5, 0.1, 1e-2, 1e-3])
def test_jacobi_against_scipy(name, mc):
    b = BINDINGS[name]
    m = 1.0 - mc
    K = sp.ellipk(m)
    for u in np.linspace(-6 * K, 6 * K, 97):
        u = rnd(b, u)
        st_, o = jac(b, u, mc)
        assert st_ == GS_OK
        ref = np.array(sp.ellipj(u, m)[:3])
        assert np.max(np.abs(o - ref)) <= tol(b) + (0 if is_double(b) else 1.2e-7 * abs(u))


@pytest.mark.parametrize("name", list(BINDINGS))
@pytest.mark.parametrize("mc", [1e-4, 1e-6, 1e-9, 1e-12, 1e-20])
def test_jacobi_near_separatrix(name, mc):
    b = BINDINGS[name]
    mc = rnd(b, mc)
    K = ed.k_of_mc(mc)
    jc = b.ffi.new("gs_ell_jacobi_t *")
    assert b.lib.gs_ell_jacobi_init(jc, mc) == GS_OK
    assert jc.K == pytest.approx(K, rel=tol(b, 0.5))
    o = b.ffi.new("gs_real_t[3]")
    for u in np.linspace(-3 * K, 3 * K, 25):
        u = rnd(b, u)
        assert b.lib.gs_ell_jacobi(jc, u, o) == GS_OK
        ref = np.array(ed.sncndn(u, mc))
        assert np.max(np.abs(np.array(list(o)) - ref)) <= tol(b, 2) + (0 if is_double(b) else 1.2e-7 * abs(u))


@pytest.mark.parametrize("name", list(BINDINGS))
def test_jacobi_separatrix_and_tiny_argument(name):
    b = BINDINGS[name]
    for u in (-30.0, -2.0, -1e-20, 0.0, 1e-30, 0.5, 7.0, 39.0):
        st_, o = jac(b, u, 0.0)
        assert st_ == GS_OK
        assert o == pytest.approx([math.tanh(u), 1 / math.cosh(u), 1 / math.cosh(u)], rel=tol(b), abs=1e-30)
    st_, _ = jac(b, 41.0, 0.0)
    assert st_ == GS_ERR_RANGE
    for mc in (1.0, 0.3, 1e-9):
        for u in (1e-30, -1e-12, 3e-6, -2e-5):
            u = rnd(b, u)
            st_, o = jac(b, u, rnd(b, mc))
            assert st_ == GS_OK and np.all(np.isfinite(o))
            assert o[0] == pytest.approx(u, rel=tol(b))
            assert o[1] == pytest.approx(1.0 - u * u / 2, abs=tol(b))
            assert o[2] == pytest.approx(1.0 - (1.0 - mc) * u * u / 2, abs=tol(b))


@pytest.mark.parametrize("name", list(BINDINGS))
@settings(max_examples=60, deadline=None)
@given(u=st.floats(-200, 200), lmc=st.floats(-12, 0))
def test_jacobi_identities(name, u, lmc):
    b = BINDINGS[name]
    mc = rnd(b, 10.0 ** lmc)
    u = rnd(b, u)
    st_, (s, c, d) = jac(b, u, mc)
    assert st_ == GS_OK
    assert abs(s * s + c * c - 1) <= tol(b, 4)
    assert abs(d * d + (1 - mc) * s * s - 1) <= tol(b, 4)
    assert d > 0


def _carlson(b, name, *args):
    out = b.ffi.new("gs_real_t *")
    st_ = getattr(b.lib, name)(*args, out)
    return st_, out[0]


@pytest.mark.parametrize("name", list(BINDINGS))
@settings(max_examples=80, deadline=None)
@given(lx=st.floats(-6, 1), ly=st.floats(-6, 1), lz=st.floats(-6, 1), lp=st.floats(-3, 1),
       zero=st.booleans())
def test_carlson_against_scipy(name, lx, ly, lz, lp, zero):
    b = BINDINGS[name]
    x, y, z, p = (rnd(b, 10.0 ** v) for v in (lx, ly, lz, lp))
    if zero:
        x = 0.0
    st_, v = _carlson(b, "gs_ell_rf", x, y, z)
    assert st_ == GS_OK and v == pytest.approx(sp.elliprf(x, y, z), rel=tol(b, 2))
    st_, v = _carlson(b, "gs_ell_rd", x, y, z)
    assert st_ == GS_OK and v == pytest.approx(sp.elliprd(x, y, z), rel=tol(b, 2))
    st_, v = _carlson(b, "gs_ell_rc", x, y)
    assert st_ == GS_OK and v == pytest.approx(sp.elliprc(x, y), rel=tol(b, 2))
    # RJ in float: the RC corrections lose digits as 1 + e -> 0, i.e. for p far below
    # x, y, z (p >= 1e-3 here; docs/derivations.md §9 uses p = 1 + n sn^2 >= 1)
    st_, v = _carlson(b, "gs_ell_rj", x, y, z, p)
    assert st_ == GS_OK and v == pytest.approx(sp.elliprj(x, y, z, p), rel=tol(b, 10))
    delta = (p - x) * (p - y) * (p - z)
    st_, v = _carlson(b, "gs_ell_rj_delta", x, y, z, p, rnd(b, delta))
    assert st_ == GS_OK and v == pytest.approx(sp.elliprj(x, y, z, p), rel=tol(b, 10))


@pytest.mark.parametrize("name", list(BINDINGS))
def test_bad_inputs_give_status_and_leave_outputs(name):
    b = BINDINGS[name]
    nan, inf = float("nan"), float("inf")
    out = b.ffi.new("gs_real_t *", 123.0)
    cases = [
        ("gs_ell_agm", (nan, 1.0), GS_ERR_NONFINITE), ("gs_ell_agm", (-1.0, 1.0), GS_ERR_RANGE),
        ("gs_ell_kc", (0.0,), GS_ERR_RANGE), ("gs_ell_kc", (1.5,), GS_ERR_RANGE),
        ("gs_ell_kc", (-1e-9,), GS_ERR_RANGE), ("gs_ell_kc", (inf,), GS_ERR_NONFINITE),
        ("gs_ell_rf", (0.0, 0.0, 1.0), GS_ERR_RANGE), ("gs_ell_rf", (-1.0, 1.0, 1.0), GS_ERR_RANGE),
        ("gs_ell_rf", (1.0, nan, 1.0), GS_ERR_NONFINITE), ("gs_ell_rf", (1e200 if is_double(b) else 1e30, 1.0, 1.0), GS_ERR_RANGE),
        ("gs_ell_rd", (1.0, 1.0, 0.0), GS_ERR_RANGE), ("gs_ell_rd", (0.0, 0.0, 1.0), GS_ERR_RANGE),
        ("gs_ell_rc", (1.0, 0.0), GS_ERR_RANGE), ("gs_ell_rc", (inf, 1.0), GS_ERR_NONFINITE),
        ("gs_ell_rj", (1.0, 1.0, 1.0, 0.0), GS_ERR_RANGE), ("gs_ell_rj", (1.0, 1.0, 1.0, -2.0), GS_ERR_RANGE),
        ("gs_ell_rj", (1.0, 1.0, 1.0, nan), GS_ERR_NONFINITE),
        ("gs_ell_rj_delta", (1.0, 1.0, 1.0, 2.0, inf), GS_ERR_NONFINITE),
    ]
    for func, args, want in cases:
        assert getattr(b.lib, func)(*args, out) == want, (func, args)
        assert out[0] == 123.0
        assert getattr(b.lib, func)(*args, b.ffi.NULL) == GS_ERR_NULL
    o = b.ffi.new("gs_real_t[3]", [7.0, 7.0, 7.0])
    for u, mc, want in ((1.0, -0.1, GS_ERR_RANGE), (1.0, 1.1, GS_ERR_RANGE), (nan, 0.5, GS_ERR_NONFINITE),
                        (1.0, nan, GS_ERR_NONFINITE), (1e30, 0.5, GS_ERR_RANGE)):
        assert b.lib.gs_ell_sncndn(u, mc, o) == want
        assert list(o) == [7.0, 7.0, 7.0]
    jc = b.ffi.new("gs_ell_jacobi_t *")
    assert b.lib.gs_ell_jacobi(jc, 0.5, o) == GS_ERR_NOT_INIT
    assert b.lib.gs_ell_jacobi_init(jc, 0.5) == GS_OK
    assert b.lib.gs_ell_jacobi_reduced(jc, 2.0 * jc.K, o) == GS_ERR_RANGE
    assert b.lib.gs_ell_jacobi(b.ffi.NULL, 0.5, o) == GS_ERR_NULL
    assert b.lib.gs_ell_jacobi_init(b.ffi.NULL, 0.5) == GS_ERR_NULL
