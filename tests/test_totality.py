"""Totality of the math layer, quaternion, coning, natural, spin and tracking modules (issue 10).

Regression tests for the review's findings 3 and 4 in these modules, each on every host
build (float, soft = GS_SOFT_KERNELS, double; the integer kernels on the float builds that
have them), and the sanitizer run of tests/c/totality.c: the review's inputs plus a seeded
adversarial stream through every public function of gsmath.h, quat.h, coning.h, natural.h,
spin.h, track.h and types.h, built with UBSan (float-cast-overflow included) and ASan, no
recover and without the -fwrapv of the cffi builds, so that any undefined behaviour fails.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT

ROOT = Path(__file__).resolve().parents[1]
BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
KERNELS = pytest.mark.parametrize("build", ["float", "soft"])  # the integer kernels: float32 builds
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
T_CAP = 3.0e38  # GS_CONING_T_CAP (include/geoslew/coning.h)


def big(b) -> float:
    return float(np.finfo(b.dtype).max)


def ok(b, status) -> None:
    assert status == b.lib.GS_OK, b.status_name(status)


def status(b, name: str) -> int:
    return getattr(b.lib, name)


# -- finding 3: the Q30 conversions at the int32 extremes of the scale exponent -------------
@KERNELS
def test_fx_conversions_at_extreme_exponents(build):
    lib = BUILDS[build].lib
    # |x| < 2^(e+1) fails for every x at e = INT32_MIN: saturation; e = INT32_MAX rounds to 0
    assert lib.gs_fx_from_real(1.0, INT32_MIN) == INT32_MAX
    assert lib.gs_fx_from_real(-1.0, INT32_MIN) == -INT32_MAX
    assert lib.gs_fx_from_real(1.0, INT32_MAX) == 0
    assert lib.gs_fx_from_real(3.4e38, INT32_MAX) == 0
    assert lib.gs_fx_to_real(1, INT32_MAX) == math.inf
    assert lib.gs_fx_to_real(-1, INT32_MAX) == -math.inf
    assert lib.gs_fx_to_real(INT32_MAX, INT32_MIN) == 0.0
    assert math.copysign(1.0, lib.gs_fx_to_real(-1, INT32_MIN)) == -1.0
    assert lib.gs_fx_to_real(INT32_MIN, 0) == -2.0
    # large but ordinary exponents keep their exact results
    assert lib.gs_fx_from_real(2.0**127, 150) == 128
    assert lib.gs_fx_from_real(1.1754944e-38, -300) == INT32_MAX
    assert lib.gs_fx_to_real(1, 157) == 2.0**127
    assert lib.gs_fx_to_real(1, 158) == math.inf


# -- totality of the quaternion kernels outside their unit contract ------------------------
@KERNELS
@pytest.mark.parametrize("q", [[1.9, 1.9, 1.9, 1.9], [1.0, 1.0, 0.0, 0.0], [1.5, -0.2, 0.3, 0.1], [1e30, 0, 0, 1],
                               [math.nan, 0, 0, 1], [math.inf, 0, 0, 0]])
def test_fx_qrotate_outside_its_range_gives_nan(build, q):
    # a non-unit q overflowed int32 in the Q30 sums; now the result is NaN (documented)
    b = BUILDS[build]
    qa, v = np.array(q, np.float32), np.array([0.5, -2.0, 1.25], np.float32)
    o = np.zeros(3, np.float32)
    b.lib.gs_fx_qrotate(b.ptr(qa), b.ptr(v), b.ptr(o))
    assert np.all(np.isnan(o))
    b.lib.gs_fx_qrotate(b.ptr(np.array([1, 0, 0, 0], np.float32)), b.ptr(np.array([math.inf, 0, 0], np.float32)),
                        b.ptr(o))
    assert np.all(np.isnan(o))


@KERNELS
@pytest.mark.parametrize("q", [[1.9, 1.9, 1.9, 1.9], [3.0, 0.0, 0.0, 0.0], [0.5, 1.2, -0.1, 0.9], [0, 0, 0, math.inf],
                               [math.nan, 0, 0, 0]])
def test_fx_qmul_outside_its_range_gives_nan(build, q):
    # either factor outside the range is enough
    b = BUILDS[build]
    p, qq = np.array([0.5, 0.5, -0.5, 0.5], np.float32), np.array(q, np.float32)
    for x, y in ((p, qq), (qq, p)):
        o = np.zeros(4, np.float32)
        b.lib.gs_fx_qmul(b.ptr(x), b.ptr(y), b.ptr(o))
        assert np.all(np.isnan(o))


@KERNELS
def test_fx_qmul_unit_boundary_stays_on_the_integer_path(build):
    # norm 1.001 (the edge of GS_QUAT_NORM_TOL) is inside the integer range: Q30 accuracy
    b = BUILDS[build]
    p = np.array([1.001, 0, 0, 0], np.float32)
    q = (np.array([0.5, 0.5, -0.5, 0.5]) * 1.001).astype(np.float32)
    o = np.zeros(4, np.float32)
    b.lib.gs_fx_qmul(b.ptr(p), b.ptr(q), b.ptr(o))
    np.testing.assert_allclose(o, p[0].astype(np.float64) * q.astype(np.float64), atol=6e-8)


@KERNELS
def test_fx_atan2_total(build):
    lib = BUILDS[build].lib
    for y, x in [(math.nan, 1.0), (1.0, math.nan), (math.inf, 1.0), (1.0, -math.inf)]:
        assert math.isnan(lib.gs_fx_atan2_unit(y, x))
    for y, x in [(0.3, -0.9), (-0.3, -0.9), (1e-20, -1.0), (-2.5, -1e-3), (0.0, -1.0), (-0.0, -1.0), (1.0, -0.0)]:
        y32, x32 = float(np.float32(y)), float(np.float32(x))
        assert abs(lib.gs_fx_atan2_unit(y32, x32) - math.atan2(y32, x32)) <= 2.5e-7
    assert lib.gs_fx_atan2_unit(0.0, -0.0) == 0.0


# -- finding 4: tracking law with a configuration whose torque overflows ------------------------
def _track_cfg(b, J0=0.0109, k_w=1.8):
    c = b.ffi.new("gs_track_cfg_t *")
    c.J, c.k_w, c.k_q, c.u_max, c.du_max = [J0, 0.05, 0.05], k_w, 0.8, 1e-3, 1e-2
    c.coast_off, c.coast_on = 0.5, 0.6   # coasting while |w_e| < 0.5 rad/s
    return c


@ALL
def test_track_cfg_with_overflowing_pd_torque_rejected(build):
    # review: J0 = FLT_MAX, k_w = 10 was accepted and gs_track_pd returned u = -Inf (NaN in
    # the double build); the type's largest value in each build
    b = BUILDS[build]
    cfg = _track_cfg(b, J0=big(b), k_w=10.0)
    R = status(b, "GS_ERR_RANGE")
    assert b.lib.gs_track_check_cfg(cfg) == R
    tr = b.ffi.new("gs_track_t *")
    before = bytes(b.ffi.buffer(tr))
    assert b.lib.gs_track_init(tr, cfg) == R
    assert bytes(b.ffi.buffer(tr)) == before
    q, w = b.array([0.9, 0.1, -0.3, 0.3]), b.array([0.01, -0.02, 0.003])
    qd, wd = b.array([0.5, 0.5, -0.5, 0.5]), b.array([0, 0, 0])
    u = b.array([7.0, 7.0, 7.0])
    assert b.lib.gs_track_pd(cfg, b.ptr(q), b.ptr(w), b.ptr(qd), b.ptr(wd), b.ptr(u), b.ffi.NULL, b.ffi.NULL) == R
    assert list(u) == [7.0, 7.0, 7.0]
    limited = b.ffi.new("int32_t *", 5)
    assert b.lib.gs_track_limit(cfg, b.ptr(w), b.ptr(wd), 0.1, b.ptr(u), limited) == R
    # a large but bounded inertia is fine, and gives a finite torque
    cfg2 = _track_cfg(b, J0=big(b) / 1e3, k_w=10.0)
    ok(b, b.lib.gs_track_check_cfg(cfg2))
    ok(b, b.lib.gs_track_pd(cfg2, b.ptr(q), b.ptr(w), b.ptr(qd), b.ptr(wd), b.ptr(u), b.ffi.NULL, b.ffi.NULL))
    assert np.all(np.isfinite(u))


@ALL
def test_track_step_checks_u_pd_while_coasting(build):
    # review: gs_track_step returned u_pd = -Inf while coasting (the torque command itself
    # was zero, so the limiter did not see it). Init now rejects that configuration; an
    # instance whose cfg is changed to it after init gets GS_ERR_NONFINITE, state untouched.
    b = BUILDS[build]
    tr = b.ffi.new("gs_track_t *")
    ok(b, b.lib.gs_track_init(tr, _track_cfg(b)))
    q, w = b.array([0.9, 0.1, -0.3, 0.3]), b.array([0.01, -0.02, 0.003])
    qd, wd = b.array([0.5, 0.5, -0.5, 0.5]), b.array([0, 0, 0])
    out = b.ffi.new("gs_track_out_t *")
    ok(b, b.lib.gs_track_step(tr, b.ptr(q), b.ptr(w), b.ptr(qd), b.ptr(wd), 0.1, 1, out))
    assert out.coasting == 1 and np.all(np.isfinite(list(out.u_pd)))
    tr.cfg.J[0] = big(b)
    tr.cfg.k_w = 10.0
    w[:] = [0.3, -0.2, 0.1]   # |w_e| = 0.37 < coast_off: still coasting, k_w w_e J0 overflows
    state, sent = bytes(b.ffi.buffer(tr)), bytes(b.ffi.buffer(out))
    st = b.lib.gs_track_step(tr, b.ptr(q), b.ptr(w), b.ptr(qd), b.ptr(wd), 0.1, 1, out)
    assert st == status(b, "GS_ERR_NONFINITE"), b.status_name(st)
    assert bytes(b.ffi.buffer(tr)) == state and bytes(b.ffi.buffer(out)) == sent


# -- finding 4: coning with a subnormal rate ----------------------------------------------------
@ALL
def test_coning_t_max_finite_for_a_subnormal_rate(build):
    # review: b = 1.03e-40 gave t_max = +Inf, and gs_coning_sample_grid with t0 = dt =
    # 7.5e37 returned NaN samples from k = 125 on
    b = BUILDS[build]
    m = b.ffi.new("gs_coning_t *")
    m.a, m.b, m.q_i = [0.0, 0.0, 0.0], 1.03e-40, [1.0, 0.0, 0.0, 0.0]
    ok(b, b.lib.gs_coning_setup(m))
    assert m.t_max == pytest.approx(T_CAP) and math.isfinite(m.t_max)
    # the whole grid inside t_max: k_max = floor((t_max - t0) / dt) in the build's arithmetic
    n = int(np.floor((b.dtype.type(m.t_max) - b.dtype.type(7.5e37)) / b.dtype.type(7.5e37))) + 1
    assert n in (3, 4)
    q, w = b.array(np.full(4 * 200, 5.0)), b.array(np.full(3 * 200, 5.0))
    ok(b, b.lib.gs_coning_sample_grid(m, 7.5e37, 7.5e37, n, b.ptr(q), b.ptr(w)))
    assert np.all(np.isfinite(q[: 4 * n])) and np.all(np.isfinite(w[: 3 * n]))
    assert np.all(q[4 * n:] == 5.0)
    for bad_n in (n + 1, 126, 200):
        q[:], w[:] = 5.0, 5.0
        assert b.lib.gs_coning_sample_grid(m, 7.5e37, 7.5e37, bad_n, b.ptr(q), b.ptr(w)) == status(b, "GS_ERR_TIME")
        assert np.all(q == 5.0) and np.all(w == 5.0)
    # the same through the spin family: alpha = v + psi subnormal
    sp, cfg = b.ffi.new("gs_spin_t *"), b.ffi.new("gs_spin_cfg_t *")
    cfg.v, cfg.zeta, cfg.psi, cfg.beta, cfg.q_i = 1.03e-40, 0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0]
    ok(b, b.lib.gs_spin_init(sp, cfg))
    assert math.isfinite(sp.motion.t_max) and sp.motion.t_max <= T_CAP * (1 + 1e-7)


@ALL
def test_coning_changed_after_setup_never_gives_nonfinite_ok(build):
    # the review's NaN samples reproduced by a t_max set to +Inf after setup: the stepper
    # and the grid check the motion's fields at init, eval checks its sample
    b = BUILDS[build]
    m = b.ffi.new("gs_coning_t *")
    m.a, m.b, m.q_i = [0.0, 0.0, 0.0], 1.03e-40, [1.0, 0.0, 0.0, 0.0]
    ok(b, b.lib.gs_coning_setup(m))
    m.t_max = math.inf
    h = 7.5e37 if build != "double" else 7.5e306    # 126 h overflows the type
    q, w = b.array(np.full(4 * 200, 5.0)), b.array(np.full(3 * 200, 5.0))
    st = b.lib.gs_coning_sample_grid(m, h, h, 200, b.ptr(q), b.ptr(w))
    assert st == status(b, "GS_ERR_NONFINITE"), b.status_name(st)
    assert np.all(q == 5.0) and np.all(w == 5.0)
    stp = b.ffi.new("gs_coning_stepper_t *")
    assert b.lib.gs_coning_stepper_init(m, h, h, stp) == status(b, "GS_ERR_NONFINITE")
    # direct evaluation on a motion with a NaN derived field
    q4, w3 = b.array([5.0] * 4), b.array([5.0] * 3)
    m2 = b.ffi.new("gs_coning_t *")
    m2.a, m2.b, m2.q_i = [0.01, 0.02, -0.03], 0.05, [1.0, 0.0, 0.0, 0.0]
    ok(b, b.lib.gs_coning_setup(m2))
    for field, j in (("qa", 1), ("a", 2)):
        m3 = b.ffi.new("gs_coning_t *", m2[0])
        getattr(m3, field)[j] = math.nan
        q4[:], w3[:] = 5.0, 5.0
        assert b.lib.gs_coning_eval(m3, 1.0, b.ptr(q4), b.ptr(w3)) == status(b, "GS_ERR_NONFINITE")
        assert np.all(q4 == 5.0) and np.all(w3 == 5.0)
    # an unwanted part is neither computed nor checked: a enters w only, qa enters q only
    m3 = b.ffi.new("gs_coning_t *", m2[0])
    m3.a[2] = math.nan
    ok(b, b.lib.gs_coning_eval(m3, 1.0, b.ptr(q4), b.ffi.NULL))
    assert np.all(np.isfinite(q4))
    m3 = b.ffi.new("gs_coning_t *", m2[0])
    m3.qa[1] = math.nan
    ok(b, b.lib.gs_coning_eval(m3, 1.0, b.ffi.NULL, b.ptr(w3)))
    assert np.all(np.isfinite(w3))


_FIELD_CASES = [("a", 0, 10.5), ("a", 1, -11.0), ("a", 2, 1e30), ("b", None, 20.5), ("amag", None, 25.0),
                ("t_max", None, -1.0), ("t_max", None, 3.1e38), ("q_i", 0, 1.01), ("qa", 3, -1.5),
                ("q_i", 2, math.nan), ("amag", None, math.inf)]


@ALL
@pytest.mark.parametrize("field, j, v", _FIELD_CASES)
def test_stepper_init_checks_the_motion_bounds(build, field, j, v):
    # the stepper's samples are written unchecked (the hot path), so its init checks the
    # bounds that keep them finite; a motion changed since setup beyond them is refused
    b = BUILDS[build]
    m = b.ffi.new("gs_coning_t *")
    m.a, m.b, m.q_i = [0.01, 0.02, -0.03], 0.05, [1.0, 0.0, 0.0, 0.0]
    ok(b, b.lib.gs_coning_setup(m))
    stp = b.ffi.new("gs_coning_stepper_t *")
    ok(b, b.lib.gs_coning_stepper_init(m, 0.0, 0.1, stp))
    if j is None:
        setattr(m, field, v)
    else:
        getattr(m, field)[j] = v
    before = bytes(b.ffi.buffer(stp))
    expect = "GS_ERR_NONFINITE" if not math.isfinite(v) else "GS_ERR_RANGE"
    assert b.lib.gs_coning_stepper_init(m, 0.0, 0.1, stp) == status(b, expect)
    assert bytes(b.ffi.buffer(stp)) == before
    q = b.array([5.0] * 8)
    assert b.lib.gs_coning_sample_grid(m, 0.0, 0.1, 2, b.ptr(q), b.ffi.NULL) == status(b, expect)
    assert np.all(q == 5.0)


@ALL
def test_natural_init_reports_overflowing_momentum_or_energy(build):
    b = BUILDS[build]
    cfg = b.ffi.new("gs_natural_cfg_t *")
    nm = b.ffi.new("gs_natural_t *")
    cfg.q_i = [1.0, 0.0, 0.0, 0.0]
    cfg.J1, cfg.Js, cfg.w0 = 1.0, big(b), [0.0, 10.0, 0.0]          # h = Js |a| overflows
    assert b.lib.gs_natural_init(nm, cfg) == status(b, "GS_ERR_NONFINITE")
    cfg.J1, cfg.Js, cfg.w0 = 1.0, big(b) / 20.0, [0.0, 10.0, 0.0]   # h finite, energy Js w^2/2 not
    assert b.lib.gs_natural_init(nm, cfg) == status(b, "GS_ERR_NONFINITE")
    assert bytes(b.ffi.buffer(nm)) == bytes(b.ffi.sizeof(nm[0]))


# -- undefined behaviour: the sanitizer run ----------------------------------------------------------
DRIVER = ROOT / "tests" / "c" / "totality.c"
SOURCES = ["gsmath.c", "quat.c", "coning.c", "coning_setup.c", "natural.c", "spin.c", "track.c", "status.c", "eigen.c"]
# the build configuration lives in geoslew/config.h (rendered per build, as for the cffi builds)
CONFIG = {"float": {}, "soft": {"fixed_kernels": True}, "double": {"real_double": True}}
SANITIZE = ["-fsanitize=undefined,float-cast-overflow,address", "-fno-sanitize-recover=all", "-fno-wrapv"]


@ALL
def test_no_undefined_behaviour_under_sanitizers(build, tmp_path):
    cc = shutil.which("gcc") or shutil.which("clang") or shutil.which("cc")
    assert cc, "a C compiler is needed (the cffi builds need one too)"
    exe = tmp_path / f"totality_{build}"
    from pyharness._build_ffi import write_config

    write_config(tmp_path / "include", real_double=CONFIG[build].get("real_double", False),
                 fixed_kernels=CONFIG[build].get("fixed_kernels", False))
    cmd = [cc, "-std=c11", "-O1", "-g", *SANITIZE, "-Wall", "-Wextra", "-Werror",
           "-Wno-unused-parameter", "-I", str(tmp_path / "include"), "-I", str(ROOT / "include"), "-I", str(ROOT / "csrc"), str(DRIVER),
           *[str(ROOT / "csrc" / s) for s in SOURCES], "-lm", "-o", str(exe)]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    r = subprocess.run([str(exe), "20000"], capture_output=True, text=True, timeout=300,
                       env={"UBSAN_OPTIONS": "print_stacktrace=1", "ASAN_OPTIONS": "detect_leaks=0"})
    assert r.returncode == 0, r.stderr[-4000:]
    assert "no violation" in r.stdout


# -- branches the rest of the suite does not reach ------------------------------------------
@ALL
def test_track_step_coast_hysteresis(build):
    # torque off below coast_off, held off up to coast_on, back on above it; no coasting
    # when coast_off = 0 even with coasting allowed
    b = BUILDS[build]
    tr = b.ffi.new("gs_track_t *")
    cfg = _track_cfg(b)
    cfg.coast_off, cfg.coast_on = 0.01, 0.02
    ok(b, b.lib.gs_track_init(tr, cfg))
    q, qd, wd = b.array([1.0, 0, 0, 0]), b.array([1.0, 0, 0, 0]), b.array([0, 0, 0])
    out = b.ffi.new("gs_track_out_t *")
    seq = [(0.005, 1), (0.015, 1), (0.019, 1), (0.03, 0), (0.015, 0), (0.005, 1)]
    for w_err, coasting in seq:
        w = b.array([w_err, 0, 0])
        ok(b, b.lib.gs_track_step(tr, b.ptr(q), b.ptr(w), b.ptr(qd), b.ptr(wd), 0.1, 1, out))
        assert out.coasting == coasting, (w_err, coasting)
    cfg.coast_off, cfg.coast_on = 0.0, 0.0
    ok(b, b.lib.gs_track_init(tr, cfg))
    w = b.array([0.0, 0, 0])
    ok(b, b.lib.gs_track_step(tr, b.ptr(q), b.ptr(w), b.ptr(qd), b.ptr(wd), 0.1, 1, out))
    assert out.coasting == 0
