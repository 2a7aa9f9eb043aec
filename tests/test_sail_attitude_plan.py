"""Full-attitude spin-repointing plans of the solar-sail cases (issue 14; docs/derivations.md §17).

The flight module's least-effort spin plan of every SR case (axis target off: the whole
attitude q_f, not only body x) used to fail: SR-A/1, SR-D/1, SR-E/1, SR-G/1 with GS_ERR_RANGE
(more than the 512 roots the planner counted; the count only limited the plan, the work cap
bounds it) and SR-D/2 with GS_ERR_NO_FEASIBLE_PLAN (q_i* q_f a rotation about body x: the scalar
equation has no roots there, only jumps; the exact plans are the closed-form whole-turn family).
Each case's outcome is asserted on the float, soft and double builds, for the emulated cores'
plan reserve and the host's, against the independent forward model of pyharness.reference.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pyharness import closed_loop
from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.plan_bench import sail_attitude_requests
from pyharness.reference import plan as ref_plan
from pyharness.reference import quat as rq
from pyharness.reference import spin as rs

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
TOL = {"float": 1e-3, "soft": 1e-3, "double": 1e-9}   # GS_PLAN_ANGLE_TOL per build
RESERVES = {"emulated": None, "host": closed_loop.SAIL_SIL_ATTITUDE_PLAN_RESERVE_S}


def _plan(b, r, cost="effort"):
    p = b.planner_spin(r["J"], r["v"], r["q_i"], r["T"], r["w_max"], q_f=r["q_f"], cost=cost,
                       w_start=r["w_start"], w_end=r["w_end"])
    while True:
        st = p.resume(4096)
        if st != "GS_PENDING":
            return st, p


@ALL
@pytest.mark.parametrize("reserve", list(RESERVES))
def test_every_sr_full_attitude_plan_is_ok(build, reserve):
    """All 16 SR cases plan GS_OK within GS_PLAN_CAP_SPIN, and the plan's motion (the
    reference's closed form of the spin family) reaches q_f within the build's tolerance with
    |w| <= w_max."""
    b = BUILDS[build]
    for r in sail_attitude_requests(RESERVES[reserve]):
        st, p = _plan(b, r)
        prog = p.progress()
        assert st == "GS_OK", (r["name"], st, prog)
        assert prog["work_used"] <= int(b.lib.GS_PLAN_CAP_SPIN)
        o = p.result()
        qT, _ = rs.spin_repoint(o["v"], o["zeta"], o["psi"], o["beta"], r["T"], np.asarray(r["q_i"]))
        assert rq.angle_between(qT, np.asarray(r["q_f"])) <= TOL[build] + 1e-6, r["name"]
        assert o["v"] ** 2 + o["zeta"] ** 2 <= r["w_max"] ** 2 * (1 + 1e-5), r["name"]


@ALL
def test_rotation_about_body_x_plans_the_whole_turn_family(build):
    """SR-D (q_f a half turn about body x from q_0 = 1: q_i* q_f stays a rotation about x): the
    least-F2 plan is the reference's least member of the degenerate families (|T a| = 2 pi k,
    pyharness.reference.plan.spin_roots_bruteforce, family=True), within 1e-5 relative."""
    b = BUILDS[build]
    for r in (x for x in sail_attitude_requests() if x["name"].startswith("SR-D")):
        ref = ref_plan.spin_roots_bruteforce(np.array(r["J"]), r["v"], r["q_i"], r["q_f"], r["T"], r["w_max"])
        assert ref and ref[0]["family"], r["name"]
        st, p = _plan(b, r, cost="F2")
        assert st == "GS_OK", (r["name"], st)
        o = p.result()
        assert abs(o["F2"] - ref[0]["F2"]) <= 1e-5 * ref[0]["F2"], (r["name"], o["F2"], ref[0]["F2"])
        assert o["zeta"] == pytest.approx(ref[0]["zeta"], rel=1e-4)


@ALL
def test_x_rotation_with_no_whole_turn_within_the_bound_is_a_rate_limit(build):
    """The family needs a whole turn |T a| = 2 pi k with a transverse rate inside the bound: with
    w_max just above v (zeta_max = 1e-4 rad/s, T zeta_max = 0.1 rad) none exists, and the plan
    ends GS_ERR_RATE_LIMIT or GS_ERR_NO_FEASIBLE_PLAN, never GS_OK with a miss."""
    b = BUILDS[build]
    v = 0.02
    w_max = float(np.hypot(v, 1e-4))
    q_f = [0.0, 1.0, 0.0, 0.0]
    r = {"J": [3.0, 2.0, 2.0], "v": v, "q_i": [1.0, 0.0, 0.0, 0.0], "q_f": q_f, "T": 1000.0, "w_max": w_max,
         "w_start": [v, 0.0, 0.0], "w_end": [v, 0.0, 0.0]}
    st, _ = _plan(b, r)
    assert st in ("GS_ERR_RATE_LIMIT", "GS_ERR_NO_FEASIBLE_PLAN")


@ALL
@pytest.mark.parametrize("name", ["SR-A/1", "SR-D/1", "SR-D/2", "SR-E/1", "SR-G/1"])
def test_flight_module_flies_the_full_attitude_plan(build, name):
    """Through the flight module on the host (the spin controller, axis target off, the host's
    plan reserve): the plan finishes GS_OK and the module does not fall back (the cases that
    used to fail). Only the planning phase and a few seconds of tracking are flown."""
    sc = dataclasses.replace(closed_loop.scenario(name), axis_target=False)
    res = closed_loop.run(sc, "spin", end="spin", keep_record=False, binding=BUILDS[build],
                          duration_s=closed_loop.SAIL_SIL_ATTITUDE_PLAN_RESERVE_S + 1.0)
    assert res.fallback == "none", (name, res.fallback, res.plan_status)
    assert res.plan_status == 0


@ALL
def test_whole_turn_family_of_an_asymmetric_body(build):
    """J2 != J3: the family's cost depends on its free direction beta (the planner tries four);
    the least-F2 plan to a half turn about body x equals the reference's least member (its beta
    by a 2048-point scan) within 1e-5 relative, and reaches q_f."""
    b = BUILDS[build]
    J, v, T, w_max = [3.0, 2.0, 2.6], 0.02, 900.0, 0.03
    q_i, q_f = [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]
    ref = ref_plan.spin_roots_bruteforce(np.array(J), v, q_i, q_f, T, w_max)
    assert ref and ref[0]["family"]
    o = b.plan_spin(J, v, q_i, T, w_max, q_f=q_f)
    assert abs(o["F2"] - ref[0]["F2"]) <= 1e-5 * ref[0]["F2"]
    qT, _ = rs.spin_repoint(o["v"], o["zeta"], o["psi"], o["beta"], T, np.asarray(q_i))
    assert rq.angle_between(qT, np.asarray(q_f)) <= TOL[build] + 1e-6
