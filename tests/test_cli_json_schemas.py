"""Every `--json` output follows the one JSON style and validates against the schema its
command ships (pyharness/schemas/<command>.schema.json, jsonschema Draft 2020-12); the CLI
behaves: --version, --help without importing any command, no traceback on a closed pipe,
output paths checked before any work, nothing written unless asked."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pyharness import __version__, cli
from pyharness.commands.common import EXIT_PIPE, emit_json, f32
from tests._schemas import validate

ROOT = Path(__file__).resolve().parent.parent
NAT_REF = ["reference", "natural", "--J1", "0.0109", "--Js", "0.05", "--w0", "0.01", "-0.004", "0.006",
           "--t", "0", "25", "50"]
SPIN_REF = ["reference", "spin", "--v", "0.2", "--zeta", "0.05", "--psi", "-0.03", "--beta", "1.0", "--t", "0", "10"]
PLAN_NAT = ["plan", "natural", "--J1", "0.0109", "--Js", "0.05", "--qf", "0.5", "0.5", "0.5", "0.5", "--T", "100"]
PLAN_SPIN = ["plan", "spin", "--J", "0.0109", "0.05", "0.05", "--v", "5.236e-3", "--T", "100"]
ENV = ["env", "--vehicle", "nanosat_A", "--altitude-km", "600", "--inclination-deg", "98",
       "--epoch", "2024-03-20T03:06:00Z", "--q", "1", "0", "0", "0", "--duration", "20", "--step", "10"]


def _json(capsys, argv: list[str], code: int = 0) -> dict:
    assert cli.main(argv + ["--json"]) == code
    out = capsys.readouterr().out
    doc = json.loads(out)
    validate(doc)
    assert doc["command"] == " ".join(a for a in argv[:2] if not a.startswith("-") and a[0].isalpha()
                                      and a in ("reference", "plan", "natural", "spin", "env", "simulate"))
    return doc


def _shortest_f32(x: float) -> bool:
    """x is the shortest decimal of a float32 (0.1 for float32(0.1), not 0.10000000149011612)."""
    return f32(x) == x


@pytest.mark.parametrize("argv", [NAT_REF, SPIN_REF], ids=["natural", "spin"])
def test_reference_json(capsys, argv):
    doc = _json(capsys, argv)
    assert doc["real_type"] == "float32" and len(doc["samples"]) == len(argv) - argv.index("--t") - 1
    values = [x for s in doc["samples"] for x in (s["t_s"], *s["q"], *s["w_rad_s"])]
    assert all(_shortest_f32(x) for x in values), "float32 values not printed at float32 precision"
    d = _json(capsys, argv + ["--double"])
    assert d["real_type"] == "float64"
    assert not all(_shortest_f32(x) for s in d["samples"] for x in s["q"])  # double digits kept


def test_plan_json(capsys):
    doc = _json(capsys, PLAN_NAT)
    assert doc["status"] == "ok" and doc["plan_status"] == "GS_OK" and doc["energy_j"] > 0
    assert isinstance(doc["branch"], int)  # --J1/--Js only (the schema does not require it: --J has none)
    doc = _json(capsys, PLAN_SPIN + ["--qf", "0.5", "0.5", "0.5", "0.5", "--k", "2"])
    assert doc["objective_rad"] == pytest.approx(doc["angle_error_rad"] + 2 * doc["f2_n2m2s"], rel=1e-6)
    _json(capsys, PLAN_SPIN + ["--axis", "0", "1", "0"])
    doc = _json(capsys, PLAN_NAT[:-2] + ["--T", "100", "--w-max", "1e-4"], code=3)
    assert doc["status"] == "no_feasible_plan" and doc["plan_status"].startswith("GS_ERR_")


def test_env_json(capsys):
    doc = _json(capsys, ENV)
    assert [s["t_s"] for s in doc["samples"]] == [0.0, 10.0, 20.0]


def test_simulate_json_has_the_final_rate_that_decides_its_status(capsys):
    doc = _json(capsys, ["simulate", "NM-A", "--controller", "natural"])
    ok = doc["final_q_error_max"] <= doc["q_tol"] and doc["final_rate_rad_s"] <= doc["w_tol_rad_s"]
    assert doc["status"] == ("ok" if ok else "constraints_not_met")
    assert doc["final_rate_rad_s"] == pytest.approx(float(np.linalg.norm(doc["final_w_rad_s"])), rel=1e-12)
    assert doc["plan_status"] == "GS_OK"


def _leaves(parser: argparse.ArgumentParser, prefix: str = ""):
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield prefix.strip(), parser
        return
    for name, p in subs[0].choices.items():
        yield from _leaves(p, f"{prefix} {name}")


def test_every_json_command_ships_a_schema():
    from pyharness.commands.common import schema_path

    json_cmds = [name for name, p in _leaves(cli.build_parser())
                 if any("--json" in a.option_strings for a in p._actions)]
    assert {"reference natural", "plan spin", "simulate", "bench", "env", "se2 plan", "se2 reach"} <= set(json_cmds)
    missing = [c for c in json_cmds if not schema_path(c).exists()]
    assert not missing, f"commands with --json but no pyharness/schemas/<command>.schema.json: {missing}"


def test_issue_specified_keys_are_allowed_only_where_listed():
    """The snake_case rule's one exception: keys an issue spells out (common.ISSUE_KEYS; issue
    15's se2 plan keys), for that command only; any other non-snake key is still refused."""
    from pyharness.commands.common import ISSUE_KEYS, bad_json_keys

    assert set(ISSUE_KEYS) == {"se2 plan"}
    assert ISSUE_KEYS["se2 plan"] == {"H", "M", "c", "branch", "cost", "collision_free", "samples",
                                      "t", "X", "Y", "theta", "v", "omega"}
    doc = {"command": "se2 plan", "H": 1.0, "M": 2.0, "samples": [{"t": 0.0, "X": 0.0, "Y": 0.0}]}
    assert bad_json_keys(doc) == []
    assert bad_json_keys(dict(doc, T_s=1.0)) == ["/T_s"]            # not issue-specified
    assert bad_json_keys(dict(doc, command="plan natural")) == ["/H", "/M", "/samples[0]/X", "/samples[0]/Y"]


def test_emit_json_style(capsys):
    emit_json("x y", {"status": "ok", "a_rad": np.float32(0.1), "v": np.array([1 / 3], dtype=np.float32),
                      "d": 1 / 3, "bad": float("nan")})
    doc = json.loads(capsys.readouterr().out)
    assert list(doc)[:3] == ["command", "schema_version", "status"]
    assert doc["a_rad"] == 0.1 and doc["v"] == [0.33333334] and doc["d"] == 1 / 3 and doc["bad"] is None
    with pytest.raises(TypeError):
        emit_json({"status": "ok"})          # no command named
    with pytest.raises(TypeError):
        emit_json("x", {"status": 0})        # status must be a name


# -- CLI behaviour ----------------------------------------------------------------------------
def _geoslew(*argv: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pyharness", *argv], capture_output=True, text=True, **kw)


def test_version_and_help_import_no_command():
    r = _geoslew("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"geoslew {__version__}"
    code = ("import sys; from pyharness import cli\n"
            "try:\n    cli.main(['--help'])\nexcept SystemExit:\n    pass\n"
            "heavy = [m for m in ('numpy', 'scipy', 'scipy.optimize', 'pyharness.flight', 'matplotlib') if m in sys.modules]\n"
            "print('HEAVY', heavy)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "HEAVY []" in r.stdout, r.stdout[-500:]
    for name in ("plan", "simulate", "reference", "bench", "env", "table", "demo"):
        assert name in r.stdout


def test_closed_pipe_gives_no_traceback():
    t = [str(x) for x in range(0, 4000, 1)]
    p = subprocess.Popen([sys.executable, "-m", "pyharness", *NAT_REF[:-4], "--t", *t],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.readline()
    p.stdout.close()  # what `| head -1` does
    err = p.stderr.read().decode()
    assert p.wait() == EXIT_PIPE and "Traceback" not in err and err == ""


@pytest.mark.parametrize("argv,flag", [(["simulate", "NM-A", "--plot"], "--plot"),
                                       (["table", "4.4", "--no-progress", "--csv"], "--csv"),
                                       (["demo", "--plot"], "--plot")])
def test_unwritable_output_paths_fail_before_any_work(tmp_path, argv, flag):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    r = _geoslew(*argv, str(blocker / "sub" / "x"), timeout=60, cwd=tmp_path)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and flag in lines[0] and "Traceback" not in r.stderr
    assert r.stdout == ""  # refused before the run printed anything
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_commands_write_no_files_unless_asked(tmp_path):
    r = _geoslew("simulate", "NM-A", "--controller", "qf", "--env", "ideal", "--T", "30", cwd=tmp_path)
    assert r.returncode in (0, 1) and list(tmp_path.iterdir()) == []
    r = _geoslew("simulate", "NM-A", "--controller", "qf", "--env", "ideal", "--T", "30",
                 "--plot", str(tmp_path / "plots"), "--json", cwd=tmp_path)
    doc = json.loads(r.stdout)
    validate(doc)
    assert doc["plots"] and all(Path(p).parent == tmp_path / "plots" for p in doc["plots"])
