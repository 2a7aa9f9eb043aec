"""The math layer's integer kernels (gsmath.h, csrc/gsmath.c) against numpy.

They replace sinf/cosf and sqrtf on cores without an FPU (Cortex-M3), so they are held to
what those functions give: the square root must be correctly rounded (bit-equal to numpy's
float32 sqrt, which is IEEE correctly rounded), sin/cos within float32 rounding of the exact
value. The kernels are compiled into every float32 build; FLOAT exercises them directly
and SOFT is the build that routes gs_sqrt/gs_sincos and the coning stepper through them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness.flight import FLOAT, SOFT

LIB, FFI = FLOAT.lib, FLOAT.ffi

# Float32 rounding of a result in [-1, 1] is at most 2^-25 = 3.0e-8; the reduction (Q40)
# and the Q30 polynomials add below 5e-9. Beyond 7e4 rad the pi/2 constant's Q40
# truncation times the quadrant count dominates: 5e-7 up to 2^22 rad.
SINCOS_TOL = 4.5e-8
SINCOS_TOL_LARGE = 6e-7


def fx_sincos(x: float) -> tuple[float, float]:
    s, c = FFI.new("float *"), FFI.new("float *")
    LIB.gs_fx_sincos(float(np.float32(x)), s, c)
    return s[0], c[0]


def f32(x: float) -> float:
    return float(np.float32(x))


positive_float32 = st.floats(min_value=0.0, allow_nan=False, allow_infinity=False, width=32)


@settings(max_examples=3000, deadline=None)
@given(positive_float32)
def test_sqrt_is_correctly_rounded(x):
    assert LIB.gs_fx_sqrt(x) == float(np.sqrt(np.float32(x)))


def test_sqrt_bit_exact_on_a_dense_sweep():
    # every float32 in [1, 4) at a stride, plus their neighbours: both exponent parities
    bits = np.arange(0x3F800000, 0x40800000, 997, dtype=np.uint32)
    xs = np.concatenate([bits, bits + 1]).view(np.float32)
    got = np.array([LIB.gs_fx_sqrt(float(x)) for x in xs], dtype=np.float32)
    assert np.array_equal(got, np.sqrt(xs))


def test_sqrt_special_values():
    assert LIB.gs_fx_sqrt(0.0) == 0.0
    assert math.copysign(1.0, LIB.gs_fx_sqrt(-0.0)) == -1.0
    assert LIB.gs_fx_sqrt(math.inf) == math.inf
    for bad in (-1.0, -1e-30, -math.inf, math.nan):
        assert math.isnan(LIB.gs_fx_sqrt(bad))
    tiny = float(np.float32(1e-45))  # smallest subnormal
    assert LIB.gs_fx_sqrt(tiny) == float(np.sqrt(np.float32(tiny)))


@settings(max_examples=3000, deadline=None)
@given(st.one_of(st.floats(-7e4, 7e4, width=32), st.floats(-2.0**-10, 2.0**-10, width=32)))
def test_sincos_within_float_rounding(x):
    s, c = fx_sincos(x)
    assert abs(s - math.sin(x)) <= SINCOS_TOL
    assert abs(c - math.cos(x)) <= SINCOS_TOL


@settings(max_examples=1500, deadline=None)
@given(st.floats(-0.78125, 0.78125, width=32).filter(lambda x: x != 0.0))
def test_sin_keeps_relative_precision_without_reduction(x):
    # sin x = x S(x^2): no absolute floor, as sinf (gsq_exp and gs_sinc divide by x)
    s, _ = fx_sincos(x)
    assert abs(s - math.sin(x)) <= 1.2e-7 * abs(math.sin(x))


@settings(max_examples=500, deadline=None)
@given(st.floats(-2.0**22, 2.0**22, exclude_min=True, exclude_max=True, width=32))
def test_sincos_large_arguments(x):
    s, c = fx_sincos(x)
    assert abs(s - math.sin(x)) <= SINCOS_TOL_LARGE
    assert abs(c - math.cos(x)) <= SINCOS_TOL_LARGE


@pytest.mark.parametrize("x", [1e7, -3e9, 1e20, 3.4e38])
def test_sincos_beyond_range_stays_bounded(x):
    s, c = fx_sincos(x)
    assert abs(s) <= 1.0 and abs(c) <= 1.0
    assert abs(s * s + c * c - 1.0) < 1e-6


def test_sincos_nonfinite_gives_nan():
    for bad in (math.nan, math.inf, -math.inf):
        s, c = fx_sincos(bad)
        assert math.isnan(s) and math.isnan(c)


def test_sincos_exact_points():
    assert fx_sincos(0.0) == (0.0, 1.0)
    s, _ = fx_sincos(-0.0)
    assert math.copysign(1.0, s) == -1.0
    for k in range(-8, 9):  # multiples of pi/2 as float32: within rounding of the exact value
        x = f32(k * math.pi / 2)
        s, c = fx_sincos(x)
        assert abs(s - math.sin(x)) <= SINCOS_TOL and abs(c - math.cos(x)) <= SINCOS_TOL


@settings(max_examples=2000, deadline=None)
@given(st.integers(-20, 20), st.floats(-1.9990234375, 1.9990234375, width=32))
def test_q30_conversions(e, frac):
    x = f32(frac * 2.0**e)
    v = LIB.gs_fx_from_real(x, e)
    assert abs(v - x * 2.0 ** (30 - e)) <= 0.5
    # to_real is the float32 rounding of the exact value v 2^(e-30)
    assert LIB.gs_fx_to_real(v, e) == f32(v * 2.0 ** (e - 30))


def test_q30_saturates_out_of_range():
    assert LIB.gs_fx_from_real(5.0, 0) == 2**31 - 1
    assert LIB.gs_fx_from_real(-5.0, 0) == -(2**31 - 1)
    assert LIB.gs_fx_from_real(math.nan, 0) == 2**31 - 1
    assert LIB.gs_fx_from_real(1e-40, 0) == 0  # subnormal


def test_soft_build_routes_the_math_layer_through_the_kernels():
    # The SOFT build's public quaternion exp uses gs_sincos; its result differs from the
    # libm build's in the last bits on some inputs, and matches the integer kernel exactly.
    rng = np.random.default_rng(7)
    differ = 0
    for _ in range(400):
        v = rng.uniform(-3, 3, 3).astype(np.float32)
        qf, qs = FLOAT.quat_exp(v), SOFT.quat_exp(v)
        n = float(np.linalg.norm(v.astype(np.float32)))
        differ += int(not np.array_equal(qf, qs))
        assert np.max(np.abs(qf - qs)) < 2e-7
        _, c = fx_sincos(f32(0.5 * n))
        assert abs(qs[0] - c) < 2.5e-7  # |v| itself may differ by an ulp from numpy
    assert differ > 0


def _unit(v: np.ndarray) -> np.ndarray:
    return (v / np.linalg.norm(v)).astype(np.float32)


@settings(max_examples=2000, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=8, max_size=8).filter(
    lambda v: np.linalg.norm(v[:4]) > 1e-3 and np.linalg.norm(v[4:]) > 1e-3))
def test_q30_quaternion_product(v):
    # operands rounded to Q30 (4.7e-10 each), products summed exactly in 64 bits, the
    # result rounded to float32 (3e-8 for components up to 1)
    p, q = _unit(np.array(v[:4])), _unit(np.array(v[4:]))
    o = np.zeros(4, np.float32)
    ptr = FLOAT.ptr
    LIB.gs_fx_qmul(ptr(p), ptr(q), ptr(o))
    p64, q64 = p.astype(np.float64), q.astype(np.float64)
    exact = np.array([
        p64[0] * q64[0] - p64[1] * q64[1] - p64[2] * q64[2] - p64[3] * q64[3],
        p64[0] * q64[1] + p64[1] * q64[0] + p64[2] * q64[3] - p64[3] * q64[2],
        p64[0] * q64[2] - p64[1] * q64[3] + p64[2] * q64[0] + p64[3] * q64[1],
        p64[0] * q64[3] + p64[1] * q64[2] - p64[2] * q64[1] + p64[3] * q64[0],
    ])
    assert np.max(np.abs(o - exact)) <= 6e-8
    LIB.gs_fx_qmul(ptr(p), ptr(q), ptr(p))  # o aliasing p
    assert np.array_equal(p, o)


@settings(max_examples=2000, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3),
       st.lists(st.floats(-1, 1), min_size=3, max_size=3), st.integers(-30, 3))
def test_q30_rotation(qv, vv, scale):
    # v scaled by its largest component into Q28 (3.7e-9 of it), q into Q30; the result
    # rounded to float32 (up to 6e-8 |v|: a component can be as large as |v|)
    q = _unit(np.array(qv))
    v = (np.array(vv) * 2.0**scale).astype(np.float32)
    o = np.zeros(3, np.float32)
    ptr = FLOAT.ptr
    LIB.gs_fx_qrotate(ptr(q), ptr(v), ptr(o))
    q64, v64 = q.astype(np.float64), v.astype(np.float64)
    t = 2.0 * np.cross(q64[1:], v64)
    exact = v64 + q64[0] * t + np.cross(q64[1:], t)
    assert np.max(np.abs(o - exact)) <= 7e-8 * float(np.linalg.norm(v64)) + 1e-37  # subnormal v counts as 0


@settings(max_examples=3000, deadline=None)
@given(st.floats(0.0, 1e6, width=32), st.floats(0.0, 1e6, width=32))
def test_cordic_half_angle(y, x):
    # 30 CORDIC steps on inputs scaled to [2^28, 2^29): 2^-28 of rotation-angle residue
    # plus the rounding of the shifts, under 6e-8 rad; the result is a float32 (up to 6e-8
    # for angles near pi/2)
    got = LIB.gs_fx_atan2_unit(y, x)
    assert abs(got - math.atan2(y, x)) <= 1.2e-7


def test_cordic_half_angle_edges():
    assert abs(LIB.gs_fx_atan2_unit(0.0, 1.0)) <= 1e-8
    assert abs(LIB.gs_fx_atan2_unit(1.0, 0.0) - math.pi / 2) <= 1.2e-7
    assert abs(LIB.gs_fx_atan2_unit(1.0, 1.0) - math.pi / 4) <= 1.2e-7
    assert abs(LIB.gs_fx_atan2_unit(1e-6, 1.0) - 1e-6) <= 1e-8  # a tracking error of 2e-6 rad


@pytest.mark.parametrize("y, x", [(float(np.float32(1.17e-38)), float(np.float32(1.1755e-38))),
                                  (1.1754942e-38, 1.1754944e-38), (1e-45, 1e-45), (1e-30, 3e-39)])
def test_cordic_half_angle_tiny_and_subnormal(y, x):
    y, x = f32(y), f32(x)
    assert abs(LIB.gs_fx_atan2_unit(y, x) - math.atan2(y, x)) <= 1.2e-7
