"""`geoslew se2 plan|reach` and `geoslew table 3`: JSON shape (validated against
pyharness/schemas/se2_*.schema.json; the keys issue 15 specifies keep their names), plots,
exit codes 0 / 2 / 3."""

from __future__ import annotations

import json
import math

import pytest

from pyharness.cli import main
from tests._schemas import validate

PI3 = str(math.pi / 3)
PI2 = str(math.pi / 2)


def _json(capsys, argv, code=0):
    assert main(argv + ["--json"]) == code
    doc = json.loads(capsys.readouterr().out)
    validate(doc)
    return doc


def test_plan_free_json_keys_and_thesis_parameters(capsys):
    out = _json(capsys, ["se2", "plan", "--to", "0.4", "2", PI2, "--double"])
    assert out["command"] == "se2 plan" and out["schema_version"] == 1 and out["status"] == "ok"
    assert out["plan_status"] == "GS_OK"
    assert set(out) >= {"H", "M", "c", "branch", "cost", "collision_free", "samples"}
    assert abs(out["H"] - 2.8901) < 1e-4 and abs(out["c"] - 0.16338) < 1e-5 and out["cost"] == out["H"]
    s = out["samples"]
    assert set(s[0]) == {"t", "X", "Y", "theta", "v", "omega"} and len(s) == 101
    assert abs(s[-1]["X"] - 0.4) < 1e-9 and abs(s[-1]["Y"] - 2.0) < 1e-9 and abs(s[-1]["theta"] - math.pi / 2) < 1e-9
    assert s[0]["v"] == 0.0 and s[-1]["t"] == 1.0


def test_plan_T_scales_time_only(capsys):
    a = _json(capsys, ["se2", "plan", "--to", "0.4", "2", PI2, "--double"])
    b = _json(capsys, ["se2", "plan", "--to", "0.4", "2", PI2, "--double", "--T", "4"])
    assert b["samples"][-1]["t"] == 4.0 and abs(b["samples"][50]["X"] - a["samples"][50]["X"]) < 1e-12
    assert abs(b["samples"][50]["v"] * 4 - a["samples"][50]["v"]) < 1e-9


def test_plan_obstacle_case_and_plot(capsys, tmp_path):
    out = _json(capsys, ["se2", "plan", "--to", "1", "3", PI3, "--obstacle", "0.66", "1.52", "0.3", "--plot", str(tmp_path)])
    assert out["collision_free"] and out["heading_error_rad"] < 1e-6 and out["clearance_m"] > 0
    assert out["n_segments"] == len(out["segments"]) and sum(s["duration_s"] for s in out["segments"]) == 1.0
    assert all(math.hypot(r["X"] - 0.66, r["Y"] - 1.52) > 0.3 for r in out["samples"])
    png = tmp_path / "se2_plan.png"
    assert png.stat().st_size > 10_000


def test_plan_fixed_weight_searches_the_whole_family(capsys):
    out = _json(capsys, ["se2", "plan", "--to", "0.4", "2", PI2, "--c", "0.16338", "--double"])
    assert out["c"] == 0.16338 and out["status"] == "ok" and "l0" in out
    # the thesis family's solution for this c is (within the rounding of c) the least-cost one
    assert abs(out["H"] - 2.8901) < 1e-3 and out["end_error_m"] < 1e-8


def test_plan_unreachable_exits_3(capsys):
    assert main(["se2", "plan", "--to", "0.7", "1", PI2]) == 3
    assert "2/pi" in capsys.readouterr().err
    out = _json(capsys, ["se2", "plan", "--to", "0.7", "1", PI2], code=3)
    assert out["status"] == "no_feasible_plan" and out["plan_status"] == "GS_ERR_NO_FEASIBLE_PLAN"


@pytest.mark.parametrize("argv", [["--to", "1", "nan", "0"], ["--to", "1", "2", "0", "--c", "-1"],
                                  ["--to", "1", "2", "0", "--c", "abc"], ["--to", "1", "2", "0", "--T", "0"],
                                  ["--to", "1", "2", "0", "--obstacle", "0", "0.1", "0.5"],
                                  ["--to", "1", "2", "0", "--obstacle", "1", "2", "0.1"],
                                  ["--to", "1", "2", "0", "--obstacle", "3", "3", "-1"]])
def test_plan_bad_input_exits_2(capsys, argv):
    assert main(["se2", "plan"] + argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_reach_json_and_plot(capsys, tmp_path):
    out = _json(capsys, ["se2", "reach", "--theta", PI2])
    assert out["command"] == "se2 reach" and abs(out["circulating"][0]["ratio_max"] - 2 / math.pi) < 1e-3
    assert main(["se2", "reach", "--theta", "0.7", "--grid", "21", "--plot", str(tmp_path)]) == 0
    assert (tmp_path / "se2_reach.png").stat().st_size > 10_000


def test_table_3(capsys, tmp_path):
    assert main(["table", "3", "--csv", str(tmp_path / "t3.csv")]) == 0
    text = capsys.readouterr().out
    assert "3.5912, 7.1824, 0.0324" in text and "7.0794, 14.387, 0.45909" in text
    assert "[0.50, 0.66]" in text and "collision free" in text
