"""Spin planner (include/geoslew/plan.h): paths the coverage gate (issue 10) found untested,
on the float, soft (GS_SOFT_KERNELS) and double builds.

- A cost that overflows: the roots and family members of a problem are those of the same
  problem with J scaled (h_n and the rate bound depend on ratios of J only), but F2 grows
  as J^2 and is +Inf beyond the type's range (J x 1e23 in float, x 1e170 in double). Such
  candidates are dropped wherever their cost is taken (the count of a near-bound root, the
  offer, a family point, the least-effort measure after F2), so no plan is left and
  gs_plan_spin refuses with the outputs untouched, where the unscaled problem plans:
  GS_ERR_NO_FEASIBLE_PLAN when a root was counted from the bracket estimate (well inside the
  bound), GS_ERR_RATE_LIMIT when the only root is near the bound (counted from its exact
  rates and cost, so not counted) or only family members exist.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
ID = (1.0, 0.0, 0.0, 0.0)
J = np.array([1.0, 1.2, 1.5])
SCALE = {"float": 1e23, "soft": 1e23, "double": 1e170}
_QF = np.array([math.cos(0.6), 0.3 * math.sin(0.6), 0.8 * math.sin(0.6), 0.52 * math.sin(0.6)])
QF = _QF / np.linalg.norm(_QF)
# w_max just above the least-F2 root's |w| (ratio ~0.995, inside the near-bound band of 2 %):
# that root is counted from its exact rates and cost (J_COUNT), not from the bracket estimate
W_NEAR = 0.021123489


def _refused_untouched(b, req):
    out = b.ffi.new("gs_plan_spin_out_t *")
    out.v, out.zeta, out.F2, out.effort, out.roots_found = 7.0, 7.0, 7.0, 7.0, 77
    st = b.status_name(b.lib.gs_plan_spin(req, out))
    assert (out.v, out.zeta, out.F2, out.effort, out.roots_found) == (7.0, 7.0, 7.0, 7.0, 77)
    return st


@ALL
@pytest.mark.parametrize("cost", ["F2", "effort"])
@pytest.mark.parametrize("target,w_max,status", [("attitude", W_NEAR, "GS_ERR_RATE_LIMIT"),
                                                 ("attitude", 0.05, "GS_ERR_NO_FEASIBLE_PLAN"),
                                                 ("axis", 0.05, "GS_ERR_RATE_LIMIT")],
                         ids=["near-bound", "inside", "axis"])
def test_overflowing_cost_leaves_no_plan(build, cost, target, w_max, status):
    b = BUILDS[build]
    kw = {"q_f": QF} if target == "attitude" else {"axis": (0.2, 1.0, 0.3)}
    r = b.plan_spin(J, 0.01, ID, 100.0, w_max, cost=cost, **kw)
    assert r["angle_error_rad"] <= 1e-3 and math.isfinite(r["F2"]) and r["F2"] > 0.0
    # the plan's root is near the bound (the band of the count from exact rates), or not
    near = abs(math.hypot(r["v"], r["zeta"]) / w_max - 1.0) < 0.02
    assert near == (w_max == W_NEAR)
    req = b._spin_req(J * SCALE[build], 0.01, ID, 100.0, w_max, cost=cost, **kw)
    assert _refused_untouched(b, req) == status
