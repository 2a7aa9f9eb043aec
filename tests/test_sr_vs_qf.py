"""tools/sr_vs_qf.py (`make sr-vs-qf`, issue 14): its per-phase split of a recorded run, on one
short case (SR-B/2, 1,200 s, both controllers: a few seconds), and the set-point demand on a
motion with a known torque."""

from __future__ import annotations

import importlib.util
import json
import re
from pathlib import Path

import numpy as np
import pytest

from tests._schemas import TOOL_SCHEMAS, validate

TOOL = Path(__file__).resolve().parents[1] / "tools" / "sr_vs_qf.py"


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("sr_vs_qf", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def case(tool):
    return tool.measure_case("SR-B/2", factors=False)


def test_setpoint_demand_is_eulers_torque(tool):
    """A constant coning rate demands |w x J w|; a rate ramp J dw/dt; a step at a phase change
    is not a torque (it is reported as a step)."""
    J = np.array([4340.0, 2171.0, 2171.0])
    w = np.tile([0.02, 0.003, -0.001], (5, 1))
    d = tool.setpoint_demand(w, np.zeros(5, int), J, 0.1)
    assert d == pytest.approx(np.full(5, np.linalg.norm(np.cross(w[0], J * w[0]))), rel=1e-12)
    ramp = np.zeros((5, 3))
    ramp[:, 1] = 1e-4 * np.arange(5)
    d = tool.setpoint_demand(ramp, np.zeros(5, int), J, 0.1)
    assert d[:4] == pytest.approx(np.full(4, J[1] * 1e-3), rel=1e-9)
    assert d[4] == 0.0
    step = np.zeros((4, 3))
    step[2:, 2] = 1e-3
    assert np.all(tool.setpoint_demand(step, np.array([2, 2, 4, 4]), J, 0.1) == 0.0)


def test_phase_split_adds_up(case):
    """The phases partition the run: durations sum to T and the per-phase IN to the run's IN;
    each controller flies its phases in order; on sail A (a small disturbance) the IN is the
    inertial momentum change to 2 % (the inertial attitude and rate are rebuilt correctly)."""
    for key, phases in (("sr", ("plan", "track", "spin")), ("qf", ("qf", "spin"))):
        run = case["runs"][key]
        ph = run["phases"]
        assert [s["into"] for s in run["steps"]] == list(phases)
        assert sum(ph[p]["duration_s"] for p in phases) == pytest.approx(case["t_s"], abs=1e-6)
        assert sum(ph[p]["in_nms"] for p in phases) == pytest.approx(run["in_nms"], rel=1e-9)
        assert ph["all"]["dh_inertial_nms"] == pytest.approx(run["in_nms"], rel=0.02)
        assert ph["all"]["disturbance_nms"] < 0.01 * run["in_nms"]
    # the plan ends with a transverse rate the pure spin does not have: a step into SPIN of at
    # least J_t * 1e-3 rad/s, the regulator's far smaller (it has converged to the spin state)
    sr, qf = case["manoeuvre"]["sr"], case["manoeuvre"]["qf"]
    assert sr["step_out_nms"] > 2.0 and qf["step_out_nms"] < 0.2 * sr["step_out_nms"]
    # without the plan's torque fed forward TRACK's PD law lagged the plan by 2 |u| / (J_t k_q)
    # (measured to 20 %); with it (ff_ref, the sails' design, docs/derivations.md §23) the
    # hand-over error is a small fraction of that lag
    sw = case["runs"]["sr"]["spin_switch"]
    assert sw["angle_err_rad"] < 0.2 * sw["pd_lag_rad"]
    assert case["sr_over_qf"] == pytest.approx(case["runs"]["sr"]["in_nms"] / case["runs"]["qf"]["in_nms"])


def test_document_and_table(tool, case):
    doc = json.loads(json.dumps(tool.document([case])))
    assert (doc["command"], doc["schema_version"], doc["status"]) == ("sr_vs_qf", 1, "ok")
    validate(doc, TOOL_SCHEMAS)   # the CLI's envelope and style, tools/schemas/sr_vs_qf.schema.json
    assert doc["qf_cheaper"] == (1 if case["sr_over_qf"] > 1.0 else 0)
    lines = tool.table([case]).splitlines()
    assert len(lines) == 3 and lines[2].startswith("| SR-B/2 | ")
    cells = [re.split(r"(?<!\\)\|", ln) for ln in lines]   # the table's own bars, not escaped ones
    assert len(cells[0]) == len(cells[1]) == len(cells[2]) == 16


def test_cli_rejects_unknown_case(tool, tmp_path, capsys):
    out = tmp_path / "sr_vs_qf.json"
    assert tool.run_tool("sr_vs_qf", tool.main, ["--cases", "SR-X/9", "--json", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sr_vs_qf: error: --cases: unknown case SR-X/9") and err.count("\n") == 1
    assert not out.exists()
