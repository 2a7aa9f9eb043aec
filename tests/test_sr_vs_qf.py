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


def test_pd_lag_takes_the_track_phases_own_gains(tool):
    """The TRACK phase flies (k_w_ref, k_q_ref) when k_w_ref > 0 (fsw.h; the nil-swing rule of
    docs/derivations.md §19 on SR-D/1, D/2), else k_*_track; the lag 2 |u| / (J_t k_q) is taken
    with that k_q and is not defined (None) for k_q = 0."""
    cfg = {"k_w_track": 0.05, "k_q_track": 1.2e-3, "k_w_ref": 0.0, "k_q_ref": 0.0}
    assert tool.track_gains(cfg) == {"k_w_per_s": 0.05, "k_q_per_s2": 1.2e-3, "source": "track"}
    assert tool.track_gains({**cfg, "k_w_ref": 1e-3, "k_q_ref": 9e-5}) == {"k_w_per_s": 1e-3, "k_q_per_s2": 9e-5,
                                                                            "source": "ref"}
    assert tool.pd_lag(0.5, 2000.0, 1e-3) == pytest.approx(2 * 0.5 / (2000.0 * 1e-3))
    assert tool.pd_lag(0.5, 2000.0, 0.0) is None
    # the flown configuration (nothing flown): SR-D/1's rule is k_q = 0, SR-D/2's a softer k_q than
    # the track loop's; the repointing cases and explicit gains keep k_*_track
    d1, d2, b2 = (tool.flown_config(tool.flown_scenario(n), "spin", "full") for n in ("SR-D/1", "SR-D/2", "SR-B/2"))
    g1, g2, gb = tool.track_gains(d1), tool.track_gains(d2), tool.track_gains(b2)
    assert (g1["source"], g1["k_q_per_s2"]) == ("ref", 0.0) and g1["k_w_per_s"] == d1["k_w_ref"] > 0.0
    assert g2["source"] == "ref" and 0.0 < g2["k_q_per_s2"] == d2["k_q_ref"] < 0.2 * d2["k_q_track"]
    assert gb == {"k_w_per_s": b2["k_w_track"], "k_q_per_s2": b2["k_q_track"], "source": "track"}
    ex = tool.flown_config(tool.flown_scenario("SR-D/1"), "spin", "full", gains=(0.01, 2e-4))
    assert tool.track_gains(ex) == {"k_w_per_s": 0.01, "k_q_per_s2": 2e-4, "source": "track"}


def test_switch_lag_follows_the_gains_it_is_given(tool, case):
    """On the flown SR-B/2 run: the reported lag uses the TRACK gains of the run (k_q_track
    there), halves with twice the k_q, and with k_q = 0 is None with a note."""
    r, track = tool._run("SR-B/2", "spin", "full")
    J = np.diag(tool.load_vehicle(r.scenario.vehicle).inertia_kgm2).astype(float)
    sw = tool.phase_split(r, J, 0.1, track)["switch"]
    assert sw == case["runs"]["sr"]["spin_switch"]
    assert (sw["pd_lag_gains"], sw["pd_lag_k_q_per_s2"]) == ("track", track["k_q_per_s2"])
    stiff = tool.phase_split(r, J, 0.1, {**track, "k_q_per_s2": 2 * track["k_q_per_s2"], "source": "ref"})["switch"]
    assert stiff["pd_lag_rad"] == pytest.approx(0.5 * sw["pd_lag_rad"], rel=1e-12)
    none = tool.phase_split(r, J, 0.1, {**track, "k_q_per_s2": 0.0, "source": "ref"})["switch"]
    assert none["pd_lag_rad"] is None and "not defined" in none["pd_lag_note"] and "k_q_ref" in none["pd_lag_note"]
    assert "pd_lag_note" not in sw
