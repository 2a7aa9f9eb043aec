"""Bit-identity of the staged asymmetric work (issue 10, docs/derivations.md §16): the
resumable Carlson RJ (elliptic.h gs_ell_rj_start / next / end) gives the one-shot
gs_ell_rj_delta's result to the bit whatever the steps a call, and the asymmetric planner
resumed one stage a step (the flight module's budget 2: every set-up and sample RJ two
duplication steps a step) gives the one-shot gs_plan_asym's plan to the bit, in the three
host builds. Seconds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT

BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
JB = (0.0109, 0.0504, 0.0506)   # spacecraft B


def _rj_staged(b, args, steps):
    s = b.ffi.new("gs_ell_rj_run_t *")
    out = b.ffi.new("gs_real_t *")
    st = b.lib.gs_ell_rj_start(s, *args)
    if st != 0:
        return st, None, 0
    st, calls = b.lib.GS_PENDING, 0
    while st == b.lib.GS_PENDING:
        st = b.lib.gs_ell_rj_next(s, steps)
        calls += 1
        assert calls <= 41   # GS_ELL_DUP_MAX (40) steps at most
    if st != 0:
        return st, None, calls
    assert b.lib.gs_ell_rj_end(s, out) == 0
    return st, out[0], calls


@BINDINGS
def test_resumable_rj_is_the_one_shot_rj_to_the_bit(b):
    rng = np.random.default_rng(13)
    one = b.ffi.new("gs_real_t *")
    single = []
    for _ in range(60):
        x, y = rng.uniform(0.0, 2.0, 2)
        z = float(rng.uniform(0.5, 1.5))
        p = float(rng.uniform(0.05, 3.0))
        delta = (p - x) * (p - y) * (p - z)
        args = (float(x), float(y), z, p, float(delta))
        st1 = b.lib.gs_ell_rj_delta(*args, one)
        for steps in (1, 2, 3, 40):
            st, v, calls = _rj_staged(b, args, steps)
            assert st == st1
            if st == 0:
                assert v == one[0] and np.signbit(v) == np.signbit(one[0]), (args, steps)
                if steps == 1:
                    single.append(calls)
    assert max(single) >= 3   # a duplication step a call: several calls
    # the precession integral's form (x = cn^2 = 0 at sn = 1, p = 1 + n)
    for n, mc in ((0.3, 1e-3), (2.5, 0.4), (1e-6, 0.9)):
        args = (0.0, mc, 1.0, 1.0 + n, n * (1.0 + n) * (n + 1.0 - mc))
        assert b.lib.gs_ell_rj_delta(*args, one) == 0
        assert _rj_staged(b, args, 2)[1] == one[0]


@BINDINGS
def test_resumable_rj_statuses(b):
    lib = b.lib
    s = b.ffi.new("gs_ell_rj_run_t *")
    out = b.ffi.new("gs_real_t *")
    assert lib.gs_ell_rj_start(b.ffi.NULL, 1.0, 1.0, 1.0, 1.0, 0.0) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_next(b.ffi.NULL, 1) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_end(b.ffi.NULL, out) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_next(s, 1) == lib.GS_ERR_NOT_INIT          # never started
    assert lib.gs_ell_rj_start(s, -1.0, 1.0, 1.0, 1.0, 0.0) == lib.GS_ERR_RANGE and s.state == 0   # untouched
    assert lib.gs_ell_rj_start(s, 1.0, 1.0, 1.0, float("nan"), 0.0) == lib.GS_ERR_NONFINITE
    assert lib.gs_ell_rj_start(s, 1.0, 1.0, 1.0, 1e-300 if b is DOUBLE else 0.0, 0.0) == lib.GS_ERR_RANGE
    assert lib.gs_ell_rj_start(s, 0.2, 0.7, 1.0, 1.7, (1.5 * 1.0 * 0.7)) == 0
    assert lib.gs_ell_rj_end(s, out) == lib.GS_ERR_NOT_INIT            # not converged yet
    assert lib.gs_ell_rj_next(s, 0) == lib.GS_ERR_RANGE
    assert lib.gs_ell_rj_end(s, b.ffi.NULL) == lib.GS_ERR_NULL
    st = lib.gs_ell_rj_next(s, 1)
    while st == lib.GS_PENDING:
        st = lib.gs_ell_rj_next(s, 1)
    assert st == 0 and lib.gs_ell_rj_next(s, 1) == 0                  # converged stays converged
    assert lib.gs_ell_rj_end(s, out) == 0 and np.isfinite(out[0])


def _plan_staged(b, req, budget):
    p = b.ffi.new("gs_asym_planner_t *")
    out = b.ffi.new("gs_plan_asym_out_t *")
    assert b.lib.gs_asym_planner_begin(p, req) == 0
    st, calls = b.lib.GS_PENDING, 0
    while st == b.lib.GS_PENDING:
        st = b.lib.gs_asym_planner_resume(p, budget)
        calls += 1
        assert calls < 20_000
    if st == 0:
        assert b.lib.gs_asym_planner_result(p, out) == 0
    return st, out, calls


def _fields(o):
    return (list(o.w0), list(o.q_T), o.angle_error, o.energy, o.cone_margin, o.roots_found, o.iterations,
            o.evaluations)


@BINDINGS
def test_planner_one_stage_a_step_is_the_one_shot_plan_to_the_bit(b):
    """Budget 2 = one stage (a set-up stage, two RJ duplication steps or a piece of the
    sample at T) a call, as in the flight module."""
    rng = np.random.default_rng(7)
    n_ok = 0
    for k in range(5 if b is SOFT else 7):
        qi, qf = rng.normal(size=4), rng.normal(size=4)
        if k == 0:   # q_f = q_i: the roots are spins and axisymmetric motions, set up at once
            qi = qf = np.array([1.0, 0.0, 0.0, 0.0])
        req = b.ffi.new("gs_plan_asym_req_t *")
        req.J = list(JB)
        req.q_i, req.q_f = list(qi / np.linalg.norm(qi)), list(qf / np.linalg.norm(qf))
        req.T, req.w_max = float(rng.uniform(60.0, 200.0)), 0.05
        one = b.ffi.new("gs_plan_asym_out_t *")
        st1 = b.lib.gs_plan_asym(req, one)
        st2, out, calls = _plan_staged(b, req, 2)
        assert st2 == st1, k
        if st1 == 0:
            n_ok += 1
            assert _fields(out) == _fields(one), k
            assert calls > 10 * one.evaluations   # many staged calls per forward evaluation
    assert n_ok >= 2


@BINDINGS
def test_set_up_at_a_zero_initial_phase(b):
    """w0 with no middle-axis component starts at u0 = 0: the set-up's last stage samples
    t = 0 afresh (asym.c FIN) and the motion still matches the independent reference."""
    from pyharness.reference.asym import AsymMotion

    J, w0, q0 = (1.0, 1.5, 2.0), (0.03, 0.0, 0.02), (1.0, 0.0, 0.0, 0.0)
    m = b.asym(J, w0, q0)
    ref = AsymMotion(J, w0, q0)
    tol = 1e-10 if b is DOUBLE else 2e-5
    for t in (0.0, 7.5, 60.0):
        q, w = m.eval(t)
        qr, wr = ref.eval(t)
        qr = qr.reshape(4) * (1.0 if float(qr.reshape(4) @ np.ravel(q)) >= 0 else -1.0)
        assert np.allclose(np.ravel(q), qr, atol=tol) and np.allclose(np.ravel(w), wr.reshape(3), atol=tol), t


@BINDINGS
def test_resumable_rj_refuses_bad_use(b):
    """The resumable RJ's statuses (elliptic.h): NULL pointers, a run never started or whose
    start was refused (the state untouched), steps < 1 (refused, the run unchanged: it then
    ends with the one-shot value), the end before convergence, and a finished run (next keeps
    GS_OK, end gives the same value)."""
    lib, ffi = b.lib, b.ffi
    args = (0.3, 0.7, 1.1, 1.9, (1.9 - 0.3) * (1.9 - 0.7) * (1.9 - 1.1))
    one = ffi.new("gs_real_t *")
    assert lib.gs_ell_rj_delta(*args, one) == lib.GS_OK
    out = ffi.new("gs_real_t *", -7.0)
    s = ffi.new("gs_ell_rj_run_t *")                      # zeroed: never started
    assert lib.gs_ell_rj_start(ffi.NULL, *args) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_next(ffi.NULL, 2) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_end(ffi.NULL, out) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_next(s, 2) == lib.GS_ERR_NOT_INIT
    assert lib.gs_ell_rj_end(s, out) == lib.GS_ERR_NOT_INIT and out[0] == -7.0
    for bad, want in (((math.nan,) + args[1:], lib.GS_ERR_NONFINITE),
                      (args[:3] + (math.inf, args[4]), lib.GS_ERR_NONFINITE),
                      (args[:4] + (math.nan,), lib.GS_ERR_NONFINITE),
                      (args[:3] + (0.0, args[4]), lib.GS_ERR_RANGE),
                      ((-1.0,) + args[1:], lib.GS_ERR_RANGE)):
        before = bytes(ffi.buffer(s))
        assert lib.gs_ell_rj_start(s, *bad) == want
        assert bytes(ffi.buffer(s)) == before
    assert lib.gs_ell_rj_start(s, *args) == lib.GS_OK
    assert lib.gs_ell_rj_next(s, 1) == lib.GS_PENDING
    assert lib.gs_ell_rj_end(s, ffi.NULL) == lib.GS_ERR_NULL
    assert lib.gs_ell_rj_end(s, out) == lib.GS_ERR_NOT_INIT and out[0] == -7.0
    for steps in (0, -1, -(2 ** 31)):
        before = bytes(ffi.buffer(s))
        assert lib.gs_ell_rj_next(s, steps) == lib.GS_ERR_RANGE
        assert bytes(ffi.buffer(s)) == before
    st, calls = lib.GS_PENDING, 0
    while st == lib.GS_PENDING:
        st = lib.gs_ell_rj_next(s, 1)
        calls += 1
        assert calls <= 41
    assert st == lib.GS_OK
    assert lib.gs_ell_rj_end(s, out) == lib.GS_OK and out[0] == one[0]
    assert lib.gs_ell_rj_next(s, 3) == lib.GS_OK and lib.gs_ell_rj_next(s, 0) == lib.GS_OK
    assert lib.gs_ell_rj_end(s, out) == lib.GS_OK and out[0] == one[0]
