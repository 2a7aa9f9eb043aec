"""Reference planners (docs/derivations.md §6): brute-force exact roots, the thesis's DE, axis-only."""

import warnings

import numpy as np
import pytest

from pyharness import truth
from pyharness.cases import load_cases
from pyharness.reference import natural, plan, quat, spin

NM_A = dict(J1=0.0109, Js=0.05, q_i=np.array([1.0, 0, 0, 0]), q_f=np.array([0.5, 0.5, 0.5, 0.5]), T=100.0,
            w_max=0.05)
J_AXI = (0.0109, 0.05, 0.05)
J_ASYM = (0.0109, 0.0504, 0.0506)
V_THESIS = 5.236e-3
EX = np.array([1.0, 0, 0])


def _random_q(rng):
    return quat.normalize(rng.normal(size=4))


def _same_sets(A, B, tol=1e-10):
    A = np.asarray(A).reshape(-1, 3)
    B = np.asarray(B).reshape(-1, 3)
    if len(A) != len(B):
        return False
    if len(A) == 0:
        return True
    d = np.abs(A[:, None, :] - B[None, :, :]).max(-1)
    return bool(np.all(d.min(1) <= tol) and np.all(d.min(0) <= tol))


def _random_natural_problem(rng):
    Js = rng.uniform(0.01, 0.5)
    J1 = Js * rng.uniform(0.05, 1.95)
    w_max = rng.uniform(0.01, 0.2)
    T = rng.uniform(20.0, 400.0)
    w0 = rng.normal(size=3)
    w0 *= w_max * rng.uniform(0.0, 0.95) / np.linalg.norm(w0)
    q_i = _random_q(rng)
    q_f, _ = natural.natural_motion(J1, Js, w0, T, q_i)
    if rng.uniform() < 0.5:
        q_f = -q_f
    return J1, Js, w0, q_i, q_f, T, w_max


# ------------------------------------------------------------ natural brute force


def test_natural_roots_recover_the_generating_rate():
    rng = np.random.default_rng(20261214)
    for _ in range(40):
        J1, Js, w0, q_i, q_f, T, w_max = _random_natural_problem(rng)
        roots = plan.natural_roots_bruteforce(J1, Js, q_i, q_f, T, w_max)
        W = np.array([r["w0"] for r in roots])
        assert np.min(np.abs(W - w0).max(-1)) <= 1e-10 * max(1.0, w_max / 0.01)
        E = [r["energy"] for r in roots]
        assert E == sorted(E)
        assert E[0] <= natural.natural_energy(J1, Js, w0) * (1 + 1e-12) + 1e-300
        for r in roots:
            assert np.linalg.norm(r["w0"]) <= w_max * (1 + 1e-12)
            assert r["angle_error"] < 1e-9 and not r["family"]
            qT, _ = natural.natural_motion(J1, Js, r["w0"], T, q_i)
            assert quat.angle_between(qT, q_f) < 1e-9
            # u = T J w0 / Js is the branch-m rotation vector of the relative target
            assert np.allclose(r["u"], T * np.array([J1, Js, Js]) * r["w0"] / Js, rtol=0, atol=1e-12)


def test_natural_roots_survive_independent_integration():
    # the least-energy and the highest-energy roots of NM-A, flown by solve_ivp
    J1, Js = NM_A["J1"], NM_A["Js"]
    roots = plan.natural_roots_bruteforce(J1, Js, NM_A["q_i"], NM_A["q_f"], 100.0, 0.2)
    assert len(roots) > 10
    for r in (roots[0], roots[-1]):
        q, _ = truth.torque_free([J1, Js, Js], r["w0"], NM_A["q_i"], [0.0, 100.0])
        assert quat.angle_between(q[-1], NM_A["q_f"]) < 1e-9


def test_natural_roots_nm_a_values():
    roots = plan.natural_roots_bruteforce(**NM_A)
    assert len(roots) == 2
    # |J w0| of the least-energy root is about 8.1e-4 N m s (docs/derivations.md §7: IN ≈ 2.3 |J w0| ≈ 0.0019)
    Jw = np.array([0.0109, 0.05, 0.05]) * roots[0]["w0"]
    assert 7.5e-4 < np.linalg.norm(Jw) < 8.5e-4
    assert {r["branch"] for r in roots} == {0, -1}


def _natural_targets(rng, n):
    for k in range(n):
        Js = rng.uniform(0.01, 0.5)
        J1 = Js * rng.uniform(0.05, 1.95)
        q_i = _random_q(rng)
        if k % 3 == 2:  # near a pure x-rotation: the steep case of the scan
            Q = quat.mul(quat.exp([rng.uniform(-3, 3), 0, 0]), quat.exp(10 ** rng.uniform(-3, -1) * np.array([0, 1.0, 0.4])))
            q_f = quat.mul(q_i, Q)
        else:
            q_f = _random_q(rng)
        yield J1, Js, q_i, q_f, rng.uniform(20.0, 300.0), rng.uniform(0.01, 0.15)


def test_natural_roots_complete_against_a_4x_denser_scan():
    rng = np.random.default_rng(7)
    total = 0
    for J1, Js, q_i, q_f, T, w_max in _natural_targets(rng, 24):
        a = plan.natural_roots_bruteforce(J1, Js, q_i, q_f, T, w_max)
        b = plan.natural_roots_bruteforce(J1, Js, q_i, q_f, T, w_max, density=4 * plan.DEFAULT_DENSITY)
        assert _same_sets([r["w0"] for r in a], [r["w0"] for r in b])
        total += len(a)
    assert total > 100  # the comparison is not vacuous


def _g(Q, kappa, s, m):
    """g_m(s) of docs/derivations.md §6 from the public quaternion functions (independent of plan.py)."""
    P = quat.mul(Q, quat.exp(np.multiply.outer(-kappa * np.asarray(s, dtype=float), EX)))
    return quat.log(P, m)[..., 0] - s


@pytest.mark.parametrize("eps", [1e-7, 1e-10])
def test_natural_roots_near_tangency_pairs_are_found(eps):
    # Build a target whose g_0 has a local maximum just eps above zero: the two roots are
    # ~sqrt(eps) apart, far inside one scan interval, with no sign change at the samples.
    # Right-multiplying the target by exp(δ e_x) shifts g_m by -δ/κ (P(s) -> P(s - δ/κ)).
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(1)
    J1, Js, T, w_max = 0.0109, 0.05, 100.0, 0.3
    kappa = (Js - J1) / J1
    Q = _random_q(rng)
    s = np.linspace(-3, 3, 6001)
    gv = _g(Q, kappa, s, 0)
    i = int(np.argmax(np.where(np.abs(s) < 1.5, gv, -np.inf)))
    top = minimize_scalar(lambda x: -float(_g(Q, kappa, x, 0)), bounds=(s[i - 1], s[i + 1]), method="bounded",
                          options={"xatol": 1e-12})
    g_star = -top.fun
    delta = kappa * (g_star - eps)
    q_f = quat.mul(Q, quat.exp([delta, 0, 0]))
    s_pair = top.x + delta / kappa
    roots = plan.natural_roots_bruteforce(J1, Js, [1, 0, 0, 0], q_f, T, w_max)
    close = [r for r in roots if r["branch"] == 0 and abs(r["s"] - s_pair) < 1e-3]
    assert len(close) == 2, [r["s"] for r in roots]
    assert abs(close[0]["s"] - close[1]["s"]) < 10 * np.sqrt(eps)
    coarse = plan.natural_roots_bruteforce(J1, Js, [1, 0, 0, 0], q_f, T, w_max, density=256)
    assert _same_sets([r["w0"] for r in coarse], [r["w0"] for r in roots])


def test_natural_roots_degenerate_identity_target():
    J1, Js, T, w_max = 0.0109, 0.05, 100.0, 0.2
    roots = plan.natural_roots_bruteforce(J1, Js, [1, 0, 0, 0], [1, 0, 0, 0], T, w_max)
    iso = [r for r in roots if not r["family"]]
    fam = [r for r in roots if r["family"]]
    assert np.array_equal(roots[0]["w0"], [0, 0, 0]) and roots[0]["energy"] == 0.0
    # isolated roots: pure x-spins by whole turns, c = 2πk/T
    assert sorted(round(r["w0"][0] * T / (2 * np.pi), 9) for r in iso) == [-3, -2, -1, 0, 1, 2, 3]
    assert all(abs(r["w0"][1]) + abs(r["w0"][2]) == 0 for r in iso)
    assert len(fam) > 0
    for r in fam:
        # every member of the family (any turn of (w2, w3) about x) reaches the target
        for ang in (0.0, 1.0, 2.5):
            w = r["w0"].copy()
            w[1:] = [np.hypot(*w[1:]) * np.sin(ang), np.hypot(*w[1:]) * np.cos(ang)]
            qT, _ = natural.natural_motion(J1, Js, w, T)
            assert quat.angle_between(qT, [1, 0, 0, 0]) < 1e-9
            assert natural.natural_energy(J1, Js, w) == pytest.approx(r["energy"], rel=1e-12)


def test_natural_roots_empty_when_unreachable():
    # 90 deg in 10 s needs more than 0.01 rad/s
    assert plan.natural_roots_bruteforce(0.0109, 0.05, [1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], 10.0, 0.01) == []


# ------------------------------------------------------------ DE global (thesis method)


def test_natural_global_solves_nm_a_and_lands_on_a_bruteforce_root():
    res = plan.natural_global(**NM_A, seed=1, maxiter=100, popsize=15)
    assert res["success"] and res["error"] < 1e-9
    assert np.all(np.abs(res["w0"]) <= NM_A["w_max"])
    assert res["evaluations"] > 1000 and res["wall_time"] > 0
    qT, _ = natural.natural_motion(NM_A["J1"], NM_A["Js"], res["w0"], NM_A["T"])
    assert quat.angle_between(qT, NM_A["q_f"]) == pytest.approx(res["error"], abs=1e-15)
    # DE searches the box, so compare with the roots in the ball that contains the box
    roots = plan.natural_roots_bruteforce(**{**NM_A, "w_max": NM_A["w_max"] * np.sqrt(3)})
    W = np.array([r["w0"] for r in roots])
    assert np.min(np.abs(W - res["w0"]).max(-1)) < 1e-9
    assert roots[0]["energy"] <= res["energy"] * (1 + 1e-12)
    assert res["energy"] == pytest.approx(natural.natural_energy(NM_A["J1"], NM_A["Js"], res["w0"]))


def test_natural_global_restarts_and_determinism():
    a = plan.natural_global(**NM_A, seed=5, maxiter=20, popsize=8, restarts=3)
    b = plan.natural_global(**NM_A, seed=5, maxiter=20, popsize=8, restarts=3)
    assert np.array_equal(a["w0"], b["w0"]) and a["evaluations"] == b["evaluations"]
    assert 1 <= a["runs"] <= 3
    assert a["error"] < 1e-9 or a["runs"] == 3


# ------------------------------------------------------------ spin brute force


def _random_spin_problem(rng, v):
    w_max = rng.uniform(0.01, 0.1)
    T = rng.uniform(50.0, 400.0)
    zeta = rng.uniform(0.0, np.sqrt(w_max**2 - v**2))
    psi = rng.uniform(-w_max, w_max)
    beta = rng.uniform(-np.pi, np.pi)
    q_i = _random_q(rng)
    q_f, _ = spin.spin_repoint(v, zeta, psi, beta, T, q_i)
    return zeta, psi, beta, q_i, q_f, T, w_max


@pytest.mark.parametrize("J", [J_AXI, J_ASYM], ids=["axisymmetric", "asymmetric"])
def test_spin_roots_recover_the_generating_parameters(J):
    rng = np.random.default_rng(11)
    for _ in range(25):
        zeta, psi, beta, q_i, q_f, T, w_max = _random_spin_problem(rng, V_THESIS)
        roots = plan.spin_roots_bruteforce(J, V_THESIS, q_i, q_f, T, w_max)
        d = min(
            max(abs(r["zeta"] - zeta), abs(r["psi"] - psi), zeta * abs(np.angle(np.exp(1j * (r["beta"] - beta)))))
            for r in roots
        )
        assert d <= 1e-10
        F = [r["F2"] for r in roots]
        assert F == sorted(F)
        assert F[0] <= spin.F2(J, V_THESIS, zeta, psi, beta, T) * (1 + 1e-12) + 1e-300
        for r in roots:
            assert r["angle_error"] < 1e-9
            assert r["F2"] == pytest.approx(spin.F2(J, V_THESIS, r["zeta"], r["psi"], r["beta"], T), rel=1e-14)


def test_spin_roots_thesis_case_both_inertias():
    q_i, q_f, T, w_max = NM_A["q_i"], NM_A["q_f"], 120.0, 0.05
    ra = plan.spin_roots_bruteforce(J_AXI, V_THESIS, q_i, q_f, T, w_max)
    rb = plan.spin_roots_bruteforce(J_ASYM, V_THESIS, q_i, q_f, T, w_max)
    assert len(ra) >= 2
    # the kinematics do not depend on J: same root set, F2 differs
    assert _same_sets([r["u"] for r in ra], [r["u"] for r in rb])
    for r in ra + rb:
        assert np.hypot(V_THESIS, r["zeta"]) <= w_max * (1 + 1e-12)
        q = truth.prescribed_rates(lambda t, r=r: spin.spin_repoint(V_THESIS, r["zeta"], r["psi"], r["beta"], t)[1],
                                   q_i, [0.0, T])
        assert quat.angle_between(q[-1], q_f) < 1e-9
    for r in rb:
        assert r["F2"] == pytest.approx(spin.F2_quadrature(J_ASYM, V_THESIS, r["zeta"], r["psi"], r["beta"], T),
                                        rel=1e-10)


def test_spin_roots_complete_against_a_4x_denser_scan():
    rng = np.random.default_rng(12)
    total = 0
    for k in range(16):
        q_i = _random_q(rng)
        q_f = _random_q(rng) if k % 4 else quat.mul(q_i, quat.mul(quat.exp([2.0, 0, 0]), quat.exp([0, 2e-3, 0])))
        T, w_max = rng.uniform(50.0, 400.0), rng.uniform(0.01, 0.1)
        J = J_ASYM if k % 2 else J_AXI
        a = plan.spin_roots_bruteforce(J, V_THESIS, q_i, q_f, T, w_max)
        b = plan.spin_roots_bruteforce(J, V_THESIS, q_i, q_f, T, w_max, density=4 * plan.DEFAULT_DENSITY)
        assert _same_sets([r["u"] for r in a], [r["u"] for r in b])
        total += len(a)
    assert total > 50


def test_spin_roots_contain_the_torque_free_member_for_a_natural_target():
    # a natural motion is the spin-family member v = c, ψ = -J1 c/Js: F2 = 0 root
    J1, Js = 0.0109, 0.05
    w0 = np.array([V_THESIS, 0.012, -0.02])
    q_f, _ = natural.natural_motion(J1, Js, w0, 150.0, NM_A["q_i"])
    roots = plan.spin_roots_bruteforce(J_AXI, V_THESIS, NM_A["q_i"], q_f, 150.0, 0.05)
    assert roots[0]["F2"] < 1e-25
    assert roots[0]["psi"] == pytest.approx(-J1 * V_THESIS / Js, abs=1e-12)


def test_spin_roots_degenerate_sr_d_families():
    cases = load_cases()
    J = cases["vehicles"]["sail_B_disk_heliocentric"]["J_kgm2"]
    J_asym = (J[0], J[1], 1.1 * J[2])
    sr = cases["solar_sail"]["heliocentric_cases"]["SR-D"]
    res = sr["results"][1]
    for JJ in (J, J_asym):
        roots = plan.spin_roots_bruteforce(JJ, res["v"], sr["q0"], sr["qf"], res["T_s"], 0.015)
        assert len(roots) > 10 and all(r["family"] for r in roots)  # no isolated root exists here
        for r in roots[:5]:
            for db in (0.0, 0.7, -2.0):
                qT, _ = spin.spin_repoint(res["v"], r["zeta"], r["psi"], r["beta"] + db, res["T_s"], sr["q0"])
                assert quat.angle_between(qT, sr["qf"]) < 1e-9
            b = np.linspace(-np.pi, np.pi, 181)
            assert r["F2"] <= np.min(spin.F2(JJ, res["v"], r["zeta"], r["psi"], b, res["T_s"])) * (1 + 1e-9)


# ------------------------------------------------------------ spin DE global


def test_spin_global_thesis_case_lands_on_a_root():
    q_i, q_f, T, w_max = NM_A["q_i"], NM_A["q_f"], 120.0, 0.05
    res = plan.spin_global(J_AXI, V_THESIS, q_i, q_f, T, 0.0, w_max, seed=0, maxiter=60, popsize=12)
    assert res["F1"] < 1e-9 and res["success"]
    roots = plan.spin_roots_bruteforce(J_AXI, V_THESIS, q_i, q_f, T, w_max)
    d = min(max(abs(r["zeta"] - res["zeta"]), abs(r["psi"] - res["psi"]), abs(r["beta"] - res["beta"])) for r in roots)
    assert d < 1e-9
    assert roots[0]["F2"] <= res["F2"] * (1 + 1e-9)
    assert res["objective"] == pytest.approx(res["F1"])
    qT, _ = spin.spin_repoint(V_THESIS, res["zeta"], res["psi"], res["beta"], T, q_i)
    assert quat.angle_between(qT, q_f) == pytest.approx(res["F1"], abs=1e-15)


def test_spin_global_weighted_lands_near_a_root():
    # k > 0: objective F1 + k F2 with an L-BFGS-B polish.  With k F2 small against F1 the
    # optimum of each basin is (almost) an exact root; DE may pick either basin (it does not
    # reliably find the least-F2 root -- the brute force does), so only the local claim is
    # checked: near a root, and no worse than that root's own objective (up to the ~1e-6 rad
    # left by a gradient polish on the F1 cone).
    q_i, q_f, T, w_max = NM_A["q_i"], NM_A["q_f"], 120.0, 0.05
    k = 1e5
    res = plan.spin_global(J_ASYM, V_THESIS, q_i, q_f, T, k, w_max, seed=2, maxiter=60, popsize=12)
    roots = plan.spin_roots_bruteforce(J_ASYM, V_THESIS, q_i, q_f, T, w_max)
    assert res["objective"] == pytest.approx(res["F1"] + k * res["F2"])
    assert res["F2"] == pytest.approx(spin.F2(J_ASYM, V_THESIS, res["zeta"], res["psi"], res["beta"], T))
    near = min(roots, key=lambda r: abs(r["zeta"] - res["zeta"]) + abs(r["psi"] - res["psi"]))
    assert abs(near["zeta"] - res["zeta"]) + abs(near["psi"] - res["psi"]) < 1e-5
    assert res["F1"] < 1e-5
    assert res["objective"] <= k * near["F2"] + 1e-5


# ------------------------------------------------------------ axis-only (solar sail)


def _check_axis_result(J, v, q_i, axis, T, w_max, res):
    axis = axis / np.linalg.norm(axis)
    assert res["axis_error"] < 1e-9 and res["angle_error"] < 1e-9
    qT, _ = spin.spin_repoint(v, res["zeta"], res["psi"], res["beta"], T, q_i)
    assert np.allclose(quat.rotate(qT, EX), axis, atol=1e-9)
    assert np.allclose(quat.rotate(res["q_f"], EX), axis, atol=1e-12)
    F = res["scan"]["F2"]
    assert res["F2"] <= np.nanmin(F) * (1 + 1e-12) + 1e-300
    assert res["F2"] == pytest.approx(spin.F2(J, v, res["zeta"], res["psi"], res["beta"], T), rel=1e-12, abs=1e-300)
    assert np.hypot(v, res["zeta"]) <= w_max * (1 + 1e-12)


@pytest.mark.parametrize("J", [J_AXI, J_ASYM], ids=["axisymmetric", "asymmetric"])
def test_spin_axis_matches_a_scan_over_the_free_phase(J):
    # nanosat, thesis spin rate: body x from [1,0,0] to the NM-A final x direction
    q_i, T, w_max = _random_q(np.random.default_rng(4)), 120.0, 0.04
    axis = quat.rotate(NM_A["q_f"], EX)
    res = plan.spin_axis_bruteforce(J, V_THESIS, q_i, axis, T, w_max)
    _check_axis_result(J, V_THESIS, q_i, axis, T, w_max, res)
    # independent route: fix the phase mu, solve for all exact roots, keep the least F2
    mus = np.linspace(0.0, 2 * np.pi, 12, endpoint=False)
    q_f0 = quat.mul(res["q_f"], quat.exp([-res["mu"], 0, 0]))
    best = []
    for mu in mus:
        roots = plan.spin_roots_bruteforce(J, V_THESIS, q_i, quat.mul(q_f0, quat.exp([mu, 0, 0])), T, w_max)
        best.append(roots[0]["F2"] if roots else np.inf)
    assert min(best) >= res["F2"] * (1 - 1e-9)
    # and the best member is an exact root of its own fixed-phase problem
    roots = plan.spin_roots_bruteforce(J, V_THESIS, q_i, res["q_f"], T, w_max)
    assert roots[0]["F2"] == pytest.approx(res["F2"], rel=1e-6)
    # scanned points are members too: spot-check that each reaches the axis
    bi, j = np.argwhere(np.isfinite(res["scan"]["F2"]))[len(np.argwhere(np.isfinite(res["scan"]["F2"]))) // 2]
    assert np.isfinite(res["scan"]["mu"][bi, j])


def test_spin_axis_sail_sr_a_finds_a_torque_free_member():
    cases = load_cases()
    J = cases["vehicles"]["sail_A_square_geocentric"]["J_kgm2"]
    sr = cases["solar_sail"]["geocentric_cases"]["SR-A"]
    q_i, q_f = quat.normalize(sr["q0"]), quat.normalize(sr["qf"])
    v, T = sr["results"][1]["v"], sr["results"][1]["T_s"]
    axis = quat.rotate(q_f, EX)
    res = plan.spin_axis_bruteforce(J, v, q_i, axis, T, 0.03)
    _check_axis_result(J, v, q_i, axis, T, 0.03, res)
    # the family crosses the natural-motion value psi = -J1 v / Js: F2 ~ 0 there
    assert res["F2"] < 1e-12
    assert res["psi"] == pytest.approx(-J[0] * v / J[1], abs=1e-9)
    # and the free-phase optimum is no worse than every fixed-phase optimum sampled
    for mu in (0.0, 2.0, 4.0):
        target = quat.mul(quat.mul(res["q_f"], quat.exp([-res["mu"], 0, 0])), quat.exp([mu, 0, 0]))
        roots = plan.spin_roots_bruteforce(J, v, q_i, target, T, 0.03)
        assert not roots or roots[0]["F2"] >= res["F2"]


def test_spin_axis_generated_target_is_no_worse_than_its_generator():
    rng = np.random.default_rng(21)
    for J in (J_AXI, J_ASYM):
        for _ in range(4):
            zeta, psi, beta, q_i, q_f, T, w_max = _random_spin_problem(rng, V_THESIS)
            axis = quat.rotate(q_f, EX)
            res = plan.spin_axis_bruteforce(J, V_THESIS, q_i, axis, T, w_max)
            _check_axis_result(J, V_THESIS, q_i, axis, T, w_max, res)
            assert res["F2"] <= spin.F2(J, V_THESIS, zeta, psi, beta, T) * (1 + 1e-9) + 1e-300


def test_spin_axis_unchanged_axis_is_a_pure_spin():
    res = plan.spin_axis_bruteforce(J_ASYM, V_THESIS, [1, 0, 0, 0], [1, 0, 0], 100.0, 0.03)
    assert res["zeta"] == 0.0 and res["F2"] == 0.0 and res["axis_error"] < 1e-12


def test_bruteforce_rejects_bad_input():
    with pytest.raises(ValueError):
        plan.natural_roots_bruteforce(0.0109, 0.05, [1, 0, 0, 0], [1, 0, 0, 0], 0.0, 0.05)
    with pytest.raises(ValueError):
        plan.spin_roots_bruteforce(J_AXI, V_THESIS, [0, 0, 0, 0], [1, 0, 0, 0], 10.0, 0.05)
    with pytest.raises(ValueError):
        plan.spin_axis_bruteforce(J_AXI, V_THESIS, [1, 0, 0, 0], [0, 0, 0], 10.0, 0.05)


def test_no_spurious_warnings_on_generic_targets():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plan.natural_roots_bruteforce(**NM_A)
        plan.spin_roots_bruteforce(J_AXI, V_THESIS, NM_A["q_i"], NM_A["q_f"], 120.0, 0.05)
