"""The sail tools under tools/ (issue 14: sr_vs_qf, sail_readings, sail_pure_spin_readings,
nil_swing_phases, bench_sail_planning) follow the `geoslew` CLI's conventions: ONE JSON object
with the CLI's envelope (`command` = the tool's name, `schema_version`, `status` a name;
pyharness.commands.common.json_document) validated against the tool's schema in tools/schemas/,
and bad input (an unknown case, reading or core, an unwritable output path, an unknown flag)
as one line on stderr with exit code 2, before any flight, never a traceback.

Cheap: argument handling needs no flight (closed_loop.run is replaced by one that fails the
test), the envelopes are checked on SR-F/2 (T = 1,000 s, about a second per flight)."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from pyharness import closed_loop as cl
from pyharness import pil
from tests._schemas import TOOL_SCHEMAS, validate

ROOT = Path(__file__).resolve().parents[1]
TOOLS = ("sr_vs_qf", "sail_readings", "sail_pure_spin_readings", "nil_swing_phases", "bench_sail_planning")
BAD_CASE = "SR-X/9"
CHEAP = "SR-F/2"


def _load(name: str):
    key = f"_geoslew_tool_{name}"
    if key in sys.modules:
        return sys.modules[key]
    spec = importlib.util.spec_from_file_location(key, ROOT / "tools" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[key] = mod   # dataclasses look the module up while the file runs
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture()
def no_flight(monkeypatch):
    """Any flight (or emulator start) fails the test: the arguments are checked before."""
    def refuse(*_a, **_k):
        raise AssertionError("a flight was started before the arguments were checked")
    monkeypatch.setattr(cl, "run", refuse)
    monkeypatch.setattr(pil, "Target", refuse)


def _one_line_error(err: str, prog: str, *words: str) -> None:
    assert err.startswith(f"{prog}: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, (w, err)


@pytest.mark.parametrize("name", TOOLS)
def test_unknown_case_is_one_line_and_exit_2_from_the_command_line(name, tmp_path):
    """As a program (what `make` runs): exit 2, one line naming the case, nothing on stdout,
    no traceback (before: a KeyError traceback from nil_swing_phases and
    sail_pure_spin_readings)."""
    argv = [BAD_CASE] if name == "nil_swing_phases" else ["--cases", BAD_CASE]
    p = subprocess.run([sys.executable, str(ROOT / "tools" / f"{name}.py"), *argv], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    assert p.stdout == ""
    _one_line_error(p.stderr, name, BAD_CASE, "unknown case")
    assert list(tmp_path.iterdir()) == []


def _bad_arguments(blocked: Path) -> list[tuple[str, list[str], tuple[str, ...]]]:
    """(tool, argv, words the error names); `blocked` is a file, so blocked/x.json cannot be written."""
    out = str(blocked / "x.json")
    return [
        ("sr_vs_qf", ["--cases", CHEAP, "--json", out], ("--json", "cannot write")),
        ("sr_vs_qf", ["--cases", " , "], ("--cases", "no case")),
        ("sr_vs_qf", ["--bogus"], ("unrecognized arguments",)),
        ("sail_readings", ["--cases", CHEAP, "--readings", "table,nope"], ("--readings", "nope")),
        ("sail_readings", ["--cases", CHEAP, "--plan-flights", BAD_CASE], ("--plan-flights", BAD_CASE)),
        ("sail_readings", ["--cases", CHEAP, "--sweep-cases", BAD_CASE], ("--sweep-cases", BAD_CASE)),
        ("sail_readings", ["--cases", CHEAP, "--json", out], ("--json", "cannot write")),
        ("sail_pure_spin_readings", ["--cases", CHEAP, "--readings", "t_a_T"], ("--readings", "t_a_T")),
        ("sail_pure_spin_readings", ["--cases", CHEAP, "--json", out], ("--json", "cannot write")),
        ("nil_swing_phases", [CHEAP, "--out", out], ("--out", "cannot write")),
        ("nil_swing_phases", [CHEAP, "--nope"], ("unrecognized arguments", "--nope")),
        ("bench_sail_planning", ["--cases", CHEAP, "--cores", "cortex-m7"], ("--cores", "cortex-m7")),
        ("bench_sail_planning", ["--cases", CHEAP, "--out", out], ("--out", "cannot write")),
    ]


@pytest.mark.parametrize("k", range(13))
def test_bad_arguments_are_refused_before_any_flight(k, tmp_path, capsys, no_flight):
    blocked = tmp_path / "a_file"
    blocked.write_text("")
    name, argv, words = _bad_arguments(blocked)[k]
    mod = _load(name)
    assert mod.run_tool(name, mod.main, argv) == 2
    cap = capsys.readouterr()
    _one_line_error(cap.err, name, *words)
    assert cap.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_every_tool_schema_is_a_schema_of_its_tool():
    """One Draft 2020-12 schema per tool, named and keyed by the tool's name (its COMMAND), with
    the envelope's three fields required first."""
    names = sorted(p.name.removesuffix(".schema.json") for p in TOOL_SCHEMAS.glob("*.schema.json"))
    assert names == sorted(TOOLS + ("sail_thesis_ratios",))
    for name in TOOLS + ("sail_thesis_ratios",):
        s = json.loads((TOOL_SCHEMAS / f"{name}.schema.json").read_text())
        jsonschema.Draft202012Validator.check_schema(s)
        assert s["properties"]["command"] == {"const": name} and s["required"][:3] == ["command", "schema_version",
                                                                                       "status"]
        assert _load(name).COMMAND == name


def test_nil_swing_phases_json_on_stdout_and_in_the_file(tmp_path, capsys):
    """`--json` prints ONE object (the CLI's emit_json), `--out` writes the same object; phases
    keyed by their gs_fsw_phase_t names (snake_case, pyharness.flight.PHASES)."""
    mod = _load("nil_swing_phases")
    out = tmp_path / "sub" / "nil.json"
    assert mod.run_tool("nil_swing_phases", mod.main, [CHEAP, "--json", "--out", str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    validate(doc, TOOL_SCHEMAS)
    assert json.loads(out.read_text()) == doc
    assert (doc["command"], doc["status"]) == ("nil_swing_phases", "ok")
    c = doc["cases"][0]
    assert c["case"] == CHEAP and set(c["spin"]["phases"]) == {"plan", "track", "spin"}
    assert set(c["qf"]["phases"]) == {"qf", "spin"}
    for run in (c["spin"], c["qf"]):
        assert sum(p["in_nms"] for p in run["phases"].values()) == pytest.approx(run["in_nms"], rel=1e-9)
    assert c["sr_over_qf"] == pytest.approx(c["spin"]["in_nms"] / c["qf"]["in_nms"])


def test_sail_pure_spin_readings_json(tmp_path, capsys):
    """The P.S. readings tool on its cheapest path (one case, one reading, the eigen extra):
    the file validates, status ok with exit 0, the summary counts that reading."""
    mod = _load("sail_pure_spin_readings")
    out = tmp_path / "ps.json"
    assert mod.run_tool("sail_pure_spin_readings", mod.main,
                        ["--cases", CHEAP, "--readings", "designed_t0", "--json", str(out), "--no-progress"]) == 0
    doc = json.loads(out.read_text())
    validate(doc, TOOL_SCHEMAS)
    assert (doc["command"], doc["schema_version"], doc["status"]) == ("sail_pure_spin_readings", 1, "ok")
    row = doc["cases"][0]
    assert list(row["readings"]) == ["designed_t0"] and "eigen_axis_extra" in row
    f = row["readings"]["designed_t0"]
    assert f["ratio_to_thesis"] == pytest.approx(f["in_nms"] / row["thesis_in_ps_nms"])
    assert doc["summary"]["cases"] == 1 and doc["summary"]["meets"] == int(f["meets_constraints"])
    assert list(doc["readings"]) == ["designed_t0"]
    assert CHEAP in capsys.readouterr().out


def test_schemas_refuse_what_the_convention_refuses():
    """The schemas are not empty shells: the old command names, a status that is not a name of
    the tool's, and sr_vs_qf's undefined PD lag without its note are refused."""
    doc = {"command": "sr_vs_qf", "schema_version": 1, "status": "ok", "qf_cheaper": 0, "cases": []}
    validate(doc, TOOL_SCHEMAS)
    with pytest.raises(AssertionError):
        validate({**doc, "status": "constraints_not_met"}, TOOL_SCHEMAS)
    with pytest.raises(AssertionError):
        validate({**doc, "command": "sr-vs-qf"}, TOOL_SCHEMAS)   # no schema of that name
    s = json.loads((TOOL_SCHEMAS / "sr_vs_qf.schema.json").read_text())
    switch = s["properties"]["cases"]["items"]["properties"]["runs"]["additionalProperties"]["properties"]["spin_switch"]
    v = jsonschema.Draft202012Validator(switch)
    base = {"t_s": 900.0, "angle_err_rad": 1e-4, "w_err_rad_s": 1e-3, "pd_lag_k_q_per_s2": 0.0, "pd_lag_gains": "ref"}
    assert v.is_valid({**base, "pd_lag_rad": None, "pd_lag_note": "not defined: k_q = 0"})
    assert not v.is_valid({**base, "pd_lag_rad": None})
    assert v.is_valid({**base, "pd_lag_rad": 2.6e-3, "pd_lag_k_q_per_s2": 0.0266, "pd_lag_gains": "track"})
    assert not v.is_valid({**base, "pd_lag_rad": 2.6e-3, "pd_lag_note": "a lag needs no note"})


def test_sail_thesis_ratios_refuses_before_any_flight_and_writes_the_envelope(tmp_path, capsys, monkeypatch,
                                                                               no_flight):
    """tools/sail_thesis_ratios.py (session 7): an unknown study or an unwritable --json is one
    line and exit 2 before any flight; its file has the envelope and validates (the studies
    replaced by cheap stand-ins: the flights are the make target's, not the suite's)."""
    mod = _load("sail_thesis_ratios")
    blocked = tmp_path / "a_file"
    blocked.write_text("")
    for argv, words in ((["--studies", "flip,nope"], ("--studies", "nope")),
                        (["--studies", "flip", "--json", str(blocked / "x.json")], ("--json", "cannot write"))):
        assert mod.run_tool("sail_thesis_ratios", mod.main, argv) == 2
        cap = capsys.readouterr()
        _one_line_error(cap.err, "sail_thesis_ratios", *words)
        assert cap.out == ""
    row = {"case": "SR-D/1", "in_nms": 1.0, "ratio": 1.0, "meets": True}
    monkeypatch.setattr(mod, "study_flip", lambda progress: [row])
    monkeypatch.setattr(mod, "markdown", lambda out: "table")
    out = tmp_path / "r.json"
    assert mod.run_tool("sail_thesis_ratios", mod.main, ["--studies", "flip", "--json", str(out), "--no-progress"]) == 0
    doc = json.loads(out.read_text())
    validate(doc, TOOL_SCHEMAS)
    assert (doc["command"], doc["status"], doc["flip"]) == ("sail_thesis_ratios", "ok", [row])
    with pytest.raises(AssertionError):
        validate({**doc, "nope": []}, TOOL_SCHEMAS)


@pytest.mark.parametrize("table", ["5.4", "5.6"])
def test_sail_table_refuses_a_case_list_before_any_flight(table, capsys, no_flight):
    """`geoslew table 5.4 / 5.6` fly every SR case of the table: `--cases` is refused in one line
    with exit 2 (it was silently ignored, the whole table flown)."""
    from pyharness import cli

    assert cli.main(["table", table, "--cases", "SR-A/1"]) == 2
    cap = capsys.readouterr()
    _one_line_error(cap.err, "geoslew", "--cases")
    assert cap.out == ""
