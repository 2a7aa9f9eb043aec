"""Each kernel run on the emulated Cortex-M3 and Cortex-M4F against the host float build.

Same C, same float32 semantics; the transcendental functions differ (newlib's libm on the
target, glibc's on the host), so results agree to a few float ulps, not bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from pyharness import pil
from pyharness.flight import FLOAT, Cone, GeoslewError
from tests._pil_common import require, target  # noqa: F401  (fixture)

J1, JS = 0.0109, 0.05
TOL = 1e-6


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


Q_I = _unit([0.3, -0.5, 0.7, 0.4])
W0 = [0.02, -0.013, 0.031]


def test_natural_direct(target):
    target.natural_init(J1, JS, W0, Q_I)
    ref = FLOAT.natural(J1, JS, W0, Q_I)
    for t in (0.0, 0.1, 37.25, 119.9, 400.0):
        q, w = target.natural_eval(t)
        qh, wh = ref.eval(t)
        np.testing.assert_allclose(q, qh, atol=TOL)
        np.testing.assert_allclose(w, wh, atol=TOL)
        assert target.last.instructions > 0


def test_natural_recurrence(target):
    target.natural_init(J1, JS, W0, Q_I)
    target.stepper_init("natural", 0.0, 0.1)
    ref = FLOAT.natural(J1, JS, W0, Q_I)
    qh, wh = ref.sample_grid(0.0, 0.1, 60)
    for k in range(60):
        q, w = target.stepper_next()
        np.testing.assert_allclose(q, qh[k], atol=TOL)
        np.testing.assert_allclose(w, wh[k], atol=TOL)


def test_spin_direct(target):
    target.spin_init(0.05, 0.02, -0.01, 0.3, Q_I)
    ref = FLOAT.spin(0.05, 0.02, -0.01, 0.3, Q_I)
    for t in (0.0, 12.5, 250.0):
        q, w = target.spin_eval(t)
        qh, wh = ref.eval(t)
        np.testing.assert_allclose(q, qh, atol=TOL)
        np.testing.assert_allclose(w, wh, atol=TOL)


def test_errors_cross_the_mailbox(target):
    with pytest.raises(GeoslewError) as exc:
        target.natural_init(-1.0, JS, W0, Q_I)
    assert exc.value.name == "GS_ERR_INERTIA"
    target.natural_init(J1, JS, W0, Q_I)
    with pytest.raises(GeoslewError) as exc:
        target.natural_eval(-1.0)
    assert exc.value.name == "GS_ERR_TIME"
    assert target.call("GS_TGT_CMD_COUNT") == -100  # GS_TGT_BAD_COMMAND


def _plan_cases():
    rng = np.random.default_rng(7)
    return [(_unit(rng.normal(size=4)), _unit(rng.normal(size=4)), float(rng.uniform(50, 400))) for _ in range(3)]


def test_plan_natural(target):
    for q_i, q_f, T in _plan_cases():
        h = FLOAT.plan_natural(J1, JS, q_i, q_f, T, 0.05)
        r = target.plan_natural(J1, JS, q_i, q_f, T, 0.05)
        assert r["branch"] == h["branch"] and r["roots_found"] == h["roots_found"]
        np.testing.assert_allclose(r["w0"], h["w0"], atol=TOL)
        np.testing.assert_allclose(r["q_T"], h["q_T"], atol=TOL)
        assert abs(r["energy_J"] - h["energy_J"]) <= 1e-5 * h["energy_J"] + 1e-12
    cone = Cone("keep-out", (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 0.3)
    q_i, q_f, T = _plan_cases()[0]
    try:
        h = FLOAT.plan_natural(J1, JS, q_i, q_f, T, 0.05, cone=cone)
    except GeoslewError as exc:
        with pytest.raises(GeoslewError) as texc:
            target.plan_natural(J1, JS, q_i, q_f, T, 0.05, cone=cone)
        assert texc.value.status == exc.status
    else:
        r = target.plan_natural(J1, JS, q_i, q_f, T, 0.05, cone=cone)
        np.testing.assert_allclose(r["w0"], h["w0"], atol=TOL)
        assert abs(r["cone_margin_rad"] - h["cone_margin_rad"]) < 1e-5


def test_plan_spin(target):
    J = (J1, JS, JS)
    for q_i, q_f, T in _plan_cases()[:2]:
        h = FLOAT.plan_spin(J, 5.236e-3, q_i, T, 0.05, q_f=q_f)
        r = target.plan_spin(J, 5.236e-3, q_i, T, 0.05, q_f=q_f)
        for k in ("v", "zeta", "psi"):
            assert abs(r[k] - h[k]) <= TOL, k
        assert abs(np.cos(r["beta"] - h["beta"]) - 1.0) < 1e-9
        np.testing.assert_allclose(r["q_T"], h["q_T"], atol=TOL)
        assert abs(r["F2"] - h["F2"]) <= 1e-4 * abs(h["F2"]) + 1e-15


def test_track_step(target):
    ffi, lib = FLOAT.ffi, FLOAT.lib
    cfg = ffi.new("gs_track_cfg_t *")
    cfg.J = [J1, JS, JS]
    cfg.k_w, cfg.k_q, cfg.u_max, cfg.du_max = 1.81, 0.83, 1e-3, 1e-2
    tr = ffi.new("gs_track_t *")
    FLOAT.check("gs_track_init", lib.gs_track_init(tr, cfg))
    target.track_init((J1, JS, JS), 1.81, 0.83, 1e-3, 1e-2)
    out = ffi.new("gs_track_out_t *")
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, qd = _unit(rng.normal(size=4)), _unit(rng.normal(size=4))
        w, wd = rng.normal(scale=0.01, size=3), rng.normal(scale=0.01, size=3)
        arrs = [np.ascontiguousarray(a, dtype=np.float32) for a in (q, w, qd, wd)]
        FLOAT.check("gs_track_step", lib.gs_track_step(tr, *[FLOAT.ptr(a) for a in arrs], 0.1, 0, out))
        r = target.track_step(q, w, qd, wd, 0.1)
        np.testing.assert_allclose(r["u"], list(out.u), atol=1e-9)
        np.testing.assert_allclose(r["u_pd"], list(out.u_pd), rtol=1e-5, atol=1e-10)
        assert abs(r["angle_err"] - out.angle_err) < TOL
        assert r["limited"] == out.limited


def test_block_counter_matches_per_instruction_hook(target):
    """The cheap block-hook count equals a per-instruction count, except for instructions
    inside IT blocks whose condition failed: the code hook skips those, the core issues them."""
    target.natural_init(J1, JS, W0, Q_I)
    target.stepper_init("natural", 0.0, 0.1)
    target.stepper_next()
    for _ in range(3):
        n_code = pil.count_with_code_hook(target, "GS_TGT_STEPPER_NEXT")
        n_block = target.last.instructions
        assert n_block >= n_code
        # both cores have IT blocks (on Cortex-M4F a few, since the stepper's state and
        # output checks of issue 10)
        assert n_block - n_code < (0.02 if target.core == "cortex-m4f" else 0.2) * n_block
        assert target.last.cycles_est >= n_block


def test_measured_stack_within_static_bound(target):
    rep = pil.stack_report(target.core)
    above = rep["frames"]["gs_target_dispatch"]["frame"]
    target.natural_init(J1, JS, W0, Q_I)
    checks = [("gs_natural_eval", lambda: target.natural_eval(33.0)),
              ("gs_plan_natural", lambda: target.plan_natural(J1, JS, Q_I, _unit([0, 1, 1, 0]), 150.0, 0.05))]
    for name, fn in checks:
        fn()
        used = target.last.stack_bytes
        assert used is not None and 0 < used <= rep["entries"][name]["stack_bytes"] + above, (name, used)


def test_cpu_model_is_the_target_core():
    """The M4F image (FPU instructions) must not run on the Cortex-M3 model."""
    require("cortex-m4f")
    with pytest.raises(pil.PilError):
        t = pil.Target("cortex-m3", elf=pil.image_path("cortex-m4f"))
        t.natural_init(J1, JS, W0, Q_I)
        t.natural_eval(1.0)
