"""The libFuzzer harnesses (fuzz/, `make fuzz`): corpus replay and a short smoke run.

Each harness asserts its invariants itself (abort on violation) and is built with ASan,
UBSan and float-cast-overflow, no recover, in the float, soft (GS_SOFT_KERNELS) and double
(GS_REAL_DOUBLE) configurations, into build/fuzz-<config>/ (`make fuzz-build`, which
`make test` runs first; this module builds them itself when they are missing). Replaying
runs every input of fuzz/corpus/<harness>/ once (the regression inputs of the findings
included); the smoke run fuzzes FUZZ_SMOKE_SECONDS per harness and configuration with new
inputs and crash artifacts written under tmp_path only. Also here: the regression tests of
the findings fixed in csrc/ (fuzz/README.md), on the three cffi builds.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ("float", "soft", "double")
HARNESSES = ("status", "gsmath", "quat", "coning", "natural", "spin", "plan", "planner", "track", "fsw",
             "elliptic", "asym", "plan_asym", "se2", "build_info", "eigen", "burn", "ell_rj")
SMOKE_SECONDS = int(os.environ.get("FUZZ_SMOKE_SECONDS", "1"))
ENV = dict(os.environ, UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1",
           ASAN_OPTIONS="abort_on_error=1:detect_leaks=0")


def binary(config: str, harness: str) -> Path:
    return ROOT / "build" / f"fuzz-{config}" / f"fuzz_{harness}"


@pytest.fixture(scope="module", autouse=True)
def built() -> None:
    """Build the harnesses when missing or stale (make is a no-op when they are current)."""
    subprocess.run(["make", "-s", "fuzz-build"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)


def run(cmd: list[str], tmp_path: Path, timeout: float) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=tmp_path, env=ENV, capture_output=True, text=True, timeout=timeout)


def tail(p: subprocess.CompletedProcess[str]) -> str:
    return "\n".join((p.stdout + p.stderr).splitlines()[-40:])


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("harness", HARNESSES)
def test_fuzz_corpus_replay_and_smoke(harness: str, config: str, tmp_path: Path) -> None:
    """libFuzzer first executes every input of the corpus (INITED: the replay, regression
    inputs of the findings included), then fuzzes until FUZZ_SMOKE_SECONDS; new inputs and
    crash artifacts go to tmp_path only (the first corpus directory is the writable one)."""
    corpus = ROOT / "fuzz" / "corpus" / harness
    assert corpus.is_dir() and any(corpus.iterdir()), f"no corpus for {harness}"
    new = tmp_path / "new"
    new.mkdir()
    # a fixed seed: the smoke run mutates the same way on every machine (its length is still a time)
    p = run([str(binary(config, harness)), f"-max_total_time={SMOKE_SECONDS}", "-seed=1", "-max_len=512", "-timeout=25",
             f"-artifact_prefix={tmp_path}/", str(new), str(corpus)], tmp_path, timeout=180)
    inited = "INITED" in p.stderr
    assert p.returncode == 0, f"fuzz_{harness} ({config}) on fuzz/corpus/{harness}:\n{tail(p)}"
    assert inited and "Done" in p.stderr, tail(p)
    # every corpus input was read (libFuzzer reports the count it loaded)
    n = len(list(corpus.iterdir()))
    assert re.search(rf"\s{n} files found in {re.escape(str(corpus))}", p.stderr), tail(p)


BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}


@pytest.mark.parametrize("name", BUILDS)
def test_tiny_rates_keep_unit_axis_and_length(name: str) -> None:
    """Finding (fuzz_coning, fuzz_natural): |a| below 1e-19 rad/s squared to zero in float,
    so gs_coning_setup gave amag = 0 (or a non-unit axis) and natural samples with |q| = 0.948
    on the soft build. Now |a| is taken from a scaled by its largest component."""
    b = BUILDS[name]
    w = 2.0 ** -75
    ref = b.natural(2.0 ** -27, 2.0 ** -27, [w, w, w], [0.5, 0.5, 0.5, 0.5])
    q, _ = ref.sample_grid(0.0, 1.0e20, 300)
    assert np.all(np.abs(np.linalg.norm(q.astype(np.float64), axis=1) - 1.0) < 1e-5)
    q1, _ = ref.eval(1.0e20)
    assert abs(np.linalg.norm(q1.astype(np.float64)) - 1.0) < 1e-5
    # |a| itself: sqrt(3) 2^-75 (the squares are subnormal in float32)
    assert abs(float(ref.inst.motion.amag) / (math.sqrt(3.0) * w) - 1.0) < 1e-6
    assert ref.t_max > 4e25   # 2 GS_PHASE_MAX / |a|


def test_cordic_half_angle_never_negative() -> None:
    """Finding (fuzz_fsw, soft build): the CORDIC half angle (gs_fx_atan2_unit, the tracking
    error telemetry under GS_FIXED_KERNELS) ended a few Q30 units below 0 for a vector part
    near 1.9e-9, so angle_err came out -5.6e-9 rad (3,725 of these 200,000 inputs before the
    fix); it is now clamped at 0 for y >= 0, and the tracking law's angle stays >= 0."""
    lib = FLOAT.lib
    y = np.arange(200000, dtype=np.float64) * 1e-12
    r = np.array([lib.gs_fx_atan2_unit(float(np.float32(v)), 1.0) for v in y])
    assert np.all(r >= 0.0)
    assert np.max(np.abs(r - np.arctan2(y.astype(np.float32), 1.0))) <= 1.2e-7
    q = np.array([1.0, 1.9e-9, 0.0, 0.0])
    for b in (FLOAT, SOFT, DOUBLE):
        for eps in (0.0, 1e-12, 1e-9, 3e-8, 1e-7):
            qd = np.array([1.0, eps, 0.0, 0.0])
            _, _, ang = b.track_pd([1.0, 1.0, 1.0], 1.0, 1.0, q, [0.0, 0.0, 0.0], qd / np.linalg.norm(qd), [0.0, 0.0, 0.0])
            assert ang >= 0.0


def test_fx_qmul_saturated_inputs_defined() -> None:
    """Finding (fuzz_gsmath): gs_fx_qmul of inputs outside its unit contract (saturated Q30
    components) overflowed int64 in its sums (fixed on branch total: NaN outside the integer
    range). The UB itself is caught by the replayed corpus under UBSan; here the saturated
    case gives NaN (not a wrong finite product) and the unit products stay exact to 6e-8."""
    ffi, lib = FLOAT.ffi, FLOAT.lib
    p = ffi.new("float[4]", [-2.0, 2.0, 2.0, 2.0])
    q = ffi.new("float[4]", [2.0, 2.0, 2.0, 2.0])
    o = ffi.new("float[4]")
    lib.gs_fx_qmul(p, q, o)
    assert all(np.isnan(o[i]) for i in range(4))
    rng = np.random.default_rng(3)
    for _ in range(200):
        a, c = rng.normal(size=4), rng.normal(size=4)
        a /= np.linalg.norm(a)
        c /= np.linalg.norm(c)
        pa, pc = ffi.new("float[4]", a.astype(np.float32).tolist()), ffi.new("float[4]", c.astype(np.float32).tolist())
        lib.gs_fx_qmul(pa, pc, o)
        x, y = a.astype(np.float32).astype(np.float64), c.astype(np.float32).astype(np.float64)
        want = np.array([x[0] * y[0] - x[1] * y[1] - x[2] * y[2] - x[3] * y[3],
                         x[0] * y[1] + x[1] * y[0] + x[2] * y[3] - x[3] * y[2],
                         x[0] * y[2] - x[1] * y[3] + x[2] * y[0] + x[3] * y[1],
                         x[0] * y[3] + x[1] * y[2] - x[2] * y[1] + x[3] * y[0]])
        assert np.max(np.abs(np.array([o[i] for i in range(4)]) - want)) <= 6e-8


# ---- findings of the harnesses elliptic, asym (issue 10, gate) -------------------------------

@pytest.mark.parametrize("name", BUILDS)
def test_agm_of_subnormal_arguments_between_them(name: str) -> None:
    """Finding (fuzz_elliptic, float): gs_ell_agm(2^-149, 1.3125 2^-144) returned GS_OK with 0
    (sqrt(a b) of the product underflowed), outside [min(a, b), max(a, b)]; the geometric mean
    is now sqrt(a) sqrt(b). The mean of any positive pair lies between them."""
    b = BUILDS[name]
    ffi, lib = b.ffi, b.lib
    real = "double" if name == "double" else "float"
    dt = np.float64 if name == "double" else np.float32
    o = ffi.new(f"{real} *")
    tiny = 4.9406564584124654e-324 if name == "double" else 2.0 ** -149
    pairs = [(2.0 ** -149, 1.3125 * 2.0 ** -144), (tiny, 32 * tiny), (1e-30, 1e-20), (1.0, 2.0)]
    if name != "double":
        pairs.append((tiny, 1.0))   # double: a ratio of 5e-324 is beyond the cap (GS_ERR_NO_CONVERGENCE, documented)
    for a, c in pairs:
        assert lib.gs_ell_agm(a, c, o) == lib.GS_OK
        lo, hi = float(dt(min(a, c))), float(dt(max(a, c)))
        assert lo <= o[0] <= hi, (a, c, o[0])
        assert o[0] > 0.0


@pytest.mark.parametrize("name", BUILDS)
def test_asym_momentum_of_tiny_rates(name: str) -> None:
    """Finding (fuzz_asym): h = |J w| was the root of a sum of squares that underflowed for
    tiny momenta (float: h 6 % low at |J w| ~ 4e-23, h = 0 on the soft build at 1.2e-24);
    now scaled by the largest component. Pure spin: h = J w to rounding."""
    b = BUILDS[name]
    dt = np.float64 if name == "double" else np.float32
    for w in (2.0 ** -75, 1e-30, 3e-40 if name == "double" else 3e-39):
        r = b.asym([0.15, 0.16, 0.2], [w, 0.0, 0.0])
        assert r.family == "spin"
        assert float(r.inst.h) == pytest.approx(float(dt(0.15)) * float(dt(w)), rel=1e-6)


@pytest.mark.parametrize("name", BUILDS)
def test_asym_elliptic_form_refuses_underflowing_momentum(name: str) -> None:
    """Finding (fuzz_asym, float and soft): three distinct inertias with |w0_i| = 7e-21 rad/s
    gave GS_OK samples with |q| = 0.9994 (the energy terms J_i (J_i - J_j) w_i^2 underflow).
    Below GS_ASYM_H_MIN (float 1e-12, double 1e-139 N m s) the elliptic closed form is now
    GS_ERR_RANGE; just above it the samples are unit quaternions and conserve |J w|."""
    b = BUILDS[name]
    J = [0.1379, 0.1637, 0.1953]
    q0 = [0.5, 0.5, 0.5, 0.5]
    w_bad = 2.0 ** -67
    h_min = 1e-139 if name == "double" else 1e-12
    if name == "double":
        w_bad = 1e-141
    with pytest.raises(GeoslewError) as e:
        b.asym(J, [w_bad, w_bad, w_bad], q0)
    assert e.value.name == "GS_ERR_RANGE"
    w_ok = 4.0 * h_min / 0.1637
    r = b.asym(J, [w_ok, w_ok, w_ok], q0)
    assert r.family == "asym"
    for t in np.linspace(0.0, min(r.t_max, 1e3 / w_ok), 7):
        q, wt = r.eval(float(t))
        assert abs(np.linalg.norm(q.astype(np.float64)) - 1.0) < 1e-5
        h = np.linalg.norm(np.array(J) * wt.astype(np.float64))
        assert h == pytest.approx(float(r.inst.h), rel=1e-4)


@pytest.mark.parametrize("name", BUILDS)
def test_se2_samples_untouched_when_not_finite(name: str) -> None:
    """Finding (fuzz_se2, make test's smoke run): gs_se2_motion_eval wrote the state, then
    returned GS_ERR_NONFINITE (H = M = c = 0.7071, T = 2^-133 s: the turn rate omega/T
    overflows at tau = 0); gs_se2_unit_eval likewise. Both now check a local state before
    writing it (regression input fuzz/corpus/se2/regress-eval-untouched-subnormal-T)."""
    b = BUILDS[name]
    ffi, lib = b.ffi, b.lib
    h = float(np.float32(0.70710678))
    T = 1e-310 if name == "double" else 2.0 ** -133
    mo = ffi.new("gs_se2_motion_t *")
    assert lib.gs_se2_motion_init(mo, h, h, h, T) == lib.GS_OK
    st = ffi.new("gs_se2_state_t *")
    st.X, st.Y, st.theta, st.v, st.omega = 1.0, 2.0, 3.0, 4.0, 5.0
    assert lib.gs_se2_motion_eval(mo, 0.0, st) == lib.GS_ERR_NONFINITE
    assert (st.X, st.Y, st.theta, st.v, st.omega) == (1.0, 2.0, 3.0, 4.0, 5.0)
    # a normal duration samples the same motion finitely
    assert lib.gs_se2_motion_init(mo, h, h, h, 1.0) == lib.GS_OK
    assert lib.gs_se2_motion_eval(mo, 0.5, st) == lib.GS_OK
    assert all(np.isfinite(v) for v in (st.X, st.Y, st.theta, st.v, st.omega))
