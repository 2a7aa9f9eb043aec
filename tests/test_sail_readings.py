"""tools/sail_readings.py (issue 14): the pieces of the readings tool on one short case (SR-F/2,
T = 1,000 s, about a second per flight). The full tool is `make sail-readings` (not in make test)."""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from pyharness import closed_loop as cl
from tests._schemas import TOOL_SCHEMAS, validate

ROOT = Path(__file__).resolve().parents[1]
CASE = "SR-F/2"


@pytest.fixture(scope="module")
def sr():
    spec = importlib.util.spec_from_file_location("sail_readings", ROOT / "tools" / "sail_readings.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["sail_readings"] = mod   # dataclasses look the module up while the file runs
    spec.loader.exec_module(mod)
    yield mod
    sys.modules.pop("sail_readings", None)


def test_patches_apply_and_restore(sr):
    v0 = cl.load_vehicle("sail_B")
    with sr.rate_limit_lifted(10.0):
        v = cl.load_vehicle("sail_B")
        assert v.torque_actuator.torque_rate_limit_Nm_s == pytest.approx(10.0 * v0.torque_actuator.torque_rate_limit_Nm_s)
        assert v.torque_actuator.max_torque_Nm == v0.torque_actuator.max_torque_Nm
    a0 = cl.load_vehicle("sail_A")
    with sr.rate_limit_lifted(10.0, torque=True):
        w = cl.load_vehicle("sail_A").wheels
        assert w.max_torque_Nm == pytest.approx(10.0 * a0.wheels.max_torque_Nm)
        assert w.max_momentum_Nms == a0.wheels.max_momentum_Nms
    assert cl.load_vehicle("sail_B").torque_actuator == v0.torque_actuator
    plant = cl.Plant
    with sr.start_at_rest() as spin:
        spin.append(0.01)
        assert cl.Plant is not plant
    assert cl.Plant is plant


def test_plan_demand_against_the_planner(sr):
    """The least-F2 plan's F2 is at most the least-effort plan's (its objective), and the path IN
    of the reference (numpy, double) is bounded by Cauchy-Schwarz, int |N| <= sqrt(T F2), with the
    C build's F2: checks the request and the reference evaluation against the planner."""
    req = sr.plan_request(CASE)
    assert req["T"] > 0.0 and np.allclose(req["w_start"], [req["v"], 0.0, 0.0])
    eff = sr.reference_demand(req, "effort")
    f2 = sr.reference_demand(req, "F2")
    assert f2["f2_n2m2s"] <= eff["f2_n2m2s"] * (1.0 + 1e-4) + 1e-6
    for d in (eff, f2):
        assert d["angle_error_rad"] < 1e-3
        assert d["path_in_nms"] <= math.sqrt(req["T"] * d["f2_n2m2s"]) * (1.0 + 1e-3) + 1e-6
        assert d["in_nms"] == pytest.approx(d["path_in_nms"] + d["join_in_nms"])


def test_harness_tracker_matches_the_flight_module(sr):
    """The harness PD tracker flying the module's own least-effort plan reproduces the module's
    integral-free run (same plan, gains, phases, limits): IN within 1 %, final error alike."""
    c = sr._no_integral(CASE)
    h = sr.fly_plan(CASE, "effort")
    assert h["in_nms"] == pytest.approx(c.accumulated_torque_Nms, rel=1e-2)
    assert h["final_q_error_max"] == pytest.approx(c.final_q_error_max, rel=0.2, abs=2e-5)
    assert [h["k_w_per_s"], h["k_q_per_s2"]] == pytest.approx(list(c.gains))


def test_one_reading_row_and_json(sr, tmp_path):
    rows = sr.measure([CASE], ["table"], progress=False)
    assert len(rows) == 1 and rows[0]["reading"] == "table" and rows[0]["plan_status"] == "GS_OK"
    norms = rows[0]["in_norms_nms"]
    assert norms["l2_nms"] == pytest.approx(rows[0]["in_nms"], rel=1e-2)   # cycle sum vs the plant's RK4 integral
    assert norms["l1_nms"] >= norms["l2_nms"]
    assert sum(rows[0]["in_by_phase_nms"].values()) == pytest.approx(norms["l2_nms"])
    obj = sr.to_json(rows, ["table"])
    assert obj["spin_up"][0]["j1_v_nms"] == pytest.approx(188650.0 * 0.00785)   # sail B J1 (Table 5.1) x v
    assert (obj["command"], obj["schema_version"], obj["status"]) == ("sail_readings", 1, "ok")
    assert obj["runs_meeting_constraints"] == int(rows[0]["meets"])
    validate(obj, TOOL_SCHEMAS)   # the CLI's envelope and style, tools/schemas/sail_readings.schema.json
    p = tmp_path / "r.json"
    p.write_text(json.dumps(obj, default=sr._plain))
    assert json.loads(p.read_text())["runs"][0]["case"] == CASE
    md = sr.markdown(rows, ["table"])
    assert md.count("\n") == 3 and CASE in md and "within 1.5x and meets | | 0 of 0" in md
