"""Behaviour that the coverage gate (`make coverage`, issue 10) found untested: each test
asserts a property of the result, on the float, soft (GS_SOFT_KERNELS) and double builds.

- SE(2) thesis family on the separatrix m = 1 (se2.h: "m = 1 exactly is the separatrix,
  accepted"): the heading is the Gudermannian gd(u) = atan(sinh u) of u = sqrt(M/c) tau,
  the Hamiltonian 1/2 (v^2 + c omega^2) is conserved, and past |u| = 40 (sech below the
  normal range) the sample is GS_ERR_RANGE.
- The asymmetric planner is covariant under a cyclic relabelling of the body axes (a
  rotation by 120 degrees about (1, 1, 1)): the same manoeuvre gives the same least energy
  and |w0| whichever pair of inertias is the near-symmetric one (plan_asym.c's three
  symmetry-axis cases).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError, Se2

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}


@pytest.mark.parametrize("name", BUILDS)
def test_se2_separatrix_heading_is_the_gudermannian(name: str) -> None:
    s = Se2(BUILDS[name])
    H, M, c = 1.0, 2.0, 1.0                      # m = M / (2 H) = 1 exactly
    tau = np.linspace(0.0, 1.0, 11)
    r = s.motion(H, M, c, tau, T=1.0)
    u = np.sqrt(M / c) * tau
    tol = 1e-12 if name == "double" else 2e-6
    np.testing.assert_allclose(r["theta"], np.arctan(np.sinh(u)), atol=tol)
    np.testing.assert_allclose(0.5 * (r["v"] ** 2 + c * r["omega"] ** 2), H, rtol=10 * tol)
    assert np.all(np.diff(r["theta"]) > 0) and np.all(r["theta"] < np.pi / 2)
    # u = sqrt(2000) tau: inside |u| <= 40 the heading is within rounding of pi/2, beyond it
    # the sample is refused
    r = s.motion(1000.0, 2000.0, 1.0, [0.5, 0.85], T=1.0)
    np.testing.assert_allclose(r["theta"], np.pi / 2, atol=1e-6)
    with pytest.raises(GeoslewError) as e:
        s.motion(1000.0, 2000.0, 1.0, [0.95], T=1.0)
    assert e.value.name == "GS_ERR_RANGE"


def _R(q: np.ndarray) -> np.ndarray:
    return Rotation.from_quat([q[1], q[2], q[3], q[0]]).as_matrix()


def _q(R: np.ndarray) -> np.ndarray:
    x = Rotation.from_matrix(R).as_quat()
    return np.array([x[3], x[0], x[1], x[2]])


@pytest.mark.parametrize("name", BUILDS)
def test_plan_asym_covariant_under_cyclic_relabelling_of_axes(name: str) -> None:
    b = BUILDS[name]
    J = np.array([1.0, 1.02, 1.6])                   # nearest pair J0, J1: symmetry axis z
    q_i = np.array([1.0, 0.0, 0.0, 0.0])
    q_f = _q(Rotation.from_rotvec([0.3, 0.5, -0.4]).as_matrix())
    C = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])   # v' = C v
    plans = []
    for k in range(3):                                 # the symmetry axis moves z -> y -> x
        Ck = np.linalg.matrix_power(C, k)
        plans.append(b.plan_asym(Ck @ J, _q(_R(q_i) @ Ck.T), _q(_R(q_f) @ Ck.T), 60.0, 0.2))
    tol = 1e-12 if name == "double" else 2e-6
    e0, w0 = plans[0]["energy"], np.linalg.norm(plans[0]["w0"])
    for k, p in enumerate(plans):
        assert p["roots_found"] >= 1
        assert p["angle_error"] <= (1e-9 if name == "double" else 1e-4)
        assert p["energy"] == pytest.approx(e0, rel=tol), k
        assert np.linalg.norm(p["w0"]) == pytest.approx(w0, rel=tol), k
        # the planned rates are the same body rates in the relabelled axes
        np.testing.assert_allclose(p["w0"], np.linalg.matrix_power(C, k) @ plans[0]["w0"], atol=50 * tol * w0)


@pytest.mark.parametrize("name", BUILDS)
def test_agm_iteration_cap(name: str) -> None:
    """elliptic.h: GS_ERR_NO_CONVERGENCE from gs_ell_agm only for extreme ratios (double:
    1e-250 needs more than GS_ELL_LANDEN_MAX steps, 1e-200 does not; the output untouched);
    every float ratio of the accepted range converges
    within GS_ELL_LANDEN_MAX steps, and so does the Landen chain of the smallest m'."""
    b = BUILDS[name]
    real = "double" if name == "double" else "float"
    o = b.ffi.new(f"{real} *", 7.0)
    if name == "double":
        assert b.lib.gs_ell_agm(1.0, 1e-300, o) == b.lib.GS_ERR_NO_CONVERGENCE
        assert o[0] == 7.0
        assert b.lib.gs_ell_agm(1.0, 1e-250, o) == b.lib.GS_ERR_NO_CONVERGENCE and o[0] == 7.0
        assert b.lib.gs_ell_agm(1.0, 1e-200, o) == b.lib.GS_OK and 1e-200 < o[0] < 1.0
        tiny = 5e-324
    else:
        assert b.lib.gs_ell_agm(1e10, 2.0 ** -149, o) == b.lib.GS_OK and 2.0 ** -149 < o[0] < 1e10
        tiny = 2.0 ** -149
    jc = b.ffi.new("gs_ell_jacobi_t *")
    assert b.lib.gs_ell_jacobi_init(jc, tiny) == b.lib.GS_OK
    assert 1 <= jc.steps <= 12 and jc.K > 0   # GS_ELL_LANDEN_MAX = 12
