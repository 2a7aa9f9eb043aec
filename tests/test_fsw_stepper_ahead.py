"""The tracking stepper set up ahead of the PLAN -> TRACK step (fsw.c track_stepper_ahead,
the planning sub-step GS_FSW_PLANNING_STEPPER): the first TRACK step takes it over instead
of setting the stepper up itself, and the reference flown is the same, bit for bit, as
when it is set up in the TRACK step (the path taken when the sub-step could not run ahead)."""

from __future__ import annotations

import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT

J_A = (0.0109, 0.05, 0.05)
QF = (0.5, 0.5, 0.5, 0.5)
ID, W0 = (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
BAD_Q = (2.0, 0.0, 0.0, 0.0)   # not unit: GS_ERR_SENSOR, the step does no planning work
RESERVE_S = 3.0                # the plan (budget 4096) finishes long before it


def _fly(b, faults=range(0), late_ms=0):
    """Natural manoeuvre at 10 Hz from rest at identity; rows (k, phase, plan_status, q_d,
    w_d) of the good steps; the steps k in `faults` have a bad attitude (no planning work);
    the PLAN -> TRACK step's stamp (k = 10 R) is late_ms late."""
    f = b.fsw(J=J_A, plan_budget=4096)
    f.command("natural", QF, 120.0, plan_reserve=RESERVE_S)
    rows = []
    for k in range(80):
        st, o = f.step(100 * k + (late_ms if k == round(10 * RESERVE_S) else 0), BAD_Q if k in faults else ID, W0)
        if k in faults:
            assert b.status_name(st) == "GS_ERR_SENSOR"
            continue
        assert st == 0, b.status_name(st)
        rows.append((k, int(o.phase), b.status_name(o.plan_status), tuple(o.q_d), tuple(o.w_d)))
    return rows


@pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
def test_stepper_set_up_ahead_flies_the_same_reference(b):
    ahead = _fly(b)
    k_check = max(r[0] for r in ahead if r[2] == "GS_PENDING")  # the check: the stepper sub-step is due
    k_track = min(r[0] for r in ahead if r[1] == 2)              # PLAN -> TRACK (t_man = R)
    assert k_track == round(10 * RESERVE_S) and k_check + 2 < k_track
    assert all(r[1] == 5 and r[2] == "GS_OK" for r in ahead if k_check < r[0] < k_track)
    # the same, with the stepper sub-step kept from running until the PLAN -> TRACK step
    # (bad attitudes from the step after the check on): too late to set up ahead, so TRACK
    # sets its stepper up itself; the plan is still on time (no GS_ERR_TIME)
    late = _fly(b, faults=range(k_check + 1, k_track))
    assert max(r[0] for r in late if r[2] == "GS_PENDING") == k_check
    track_a = [r[3:] for r in ahead if r[1] == 2]
    track_l = [r[3:] for r in late if r[1] == 2]
    assert all(r[2] == "GS_OK" for r in late if r[0] >= k_track)
    assert len(track_a) >= 40 and track_a == track_l


@pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
def test_stepper_set_up_ahead_for_another_stamp_is_not_taken(b):
    """The PLAN -> TRACK step 3 ms late (jitter: the clock resynchronises): the stepper set up
    ahead for the nominal stamp is not taken over; TRACK flies from the late stamp's motion
    time, the same as when nothing was set up ahead."""
    ahead = _fly(b)
    k_check = max(r[0] for r in ahead if r[2] == "GS_PENDING")
    k_track = min(r[0] for r in ahead if r[1] == 2)
    late_ahead = _fly(b, late_ms=3)
    late_none = _fly(b, faults=range(k_check + 1, k_track), late_ms=3)
    track_n = [r[3:] for r in ahead if r[1] == 2]
    track_a = [r[3:] for r in late_ahead if r[1] == 2]
    track_l = [r[3:] for r in late_none if r[1] == 2]
    assert len(track_a) >= 40 and track_a == track_l
    assert track_a[0] != track_n[0]   # 3 ms further along the reference than the nominal run


@pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
def test_no_stepper_ahead_beyond_its_step_bound(b):
    """A reserve beyond GS_FSW_AHEAD_STEPS_MAX control periods (500 s at 1 kHz): nothing is
    set up ahead, and the plan is still final after the stepper sub-step."""
    f = b.fsw(J=J_A, plan_budget=4096, dt=0.001)
    f.command("natural", QF, 1000.0, plan_reserve=500.0)
    statuses = []
    for k in range(12):
        st, o = f.step(k, ID, W0)
        assert st == 0
        statuses.append(b.status_name(o.plan_status))
    assert statuses[0] == "GS_PENDING" and statuses[-1] == "GS_OK" and o.phase == 5


@pytest.mark.parametrize("b", [FLOAT, DOUBLE], ids=["float", "double"])
def test_check_in_the_plan_to_track_step_ends_the_planning(b):
    """The check itself kept until the PLAN -> TRACK step (bad attitudes from its step on):
    the plan is final in that step (no GS_ERR_TIME, no stepper sub-step left over) and TRACK
    flies the same reference."""
    ahead = _fly(b)
    k_check = max(r[0] for r in ahead if r[2] == "GS_PENDING")
    k_track = min(r[0] for r in ahead if r[1] == 2)
    late = _fly(b, faults=range(k_check, k_track))
    first = [r for r in late if r[0] == k_track][0]
    assert first[1] == 2 and first[2] == "GS_OK"
    assert [r[3:] for r in late if r[1] == 2] == [r[3:] for r in ahead if r[1] == 2]
