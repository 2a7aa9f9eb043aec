"""`geoslew plan`: JSON shape, exit codes 0 / 2 (bad input) / 3 (no feasible plan)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from pyharness.cli import main

NAT = ["plan", "natural", "--J1", "0.0109", "--Js", "0.05", "--q0", "1", "0", "0", "0",
       "--qf", "0.5", "0.5", "0.5", "0.5", "--T", "100"]
SPIN = ["plan", "spin", "--J", "0.0109", "0.05", "0.05", "--v", "5.236e-3", "--q0", "1", "0", "0", "0", "--T", "100"]


def _json(capsys, argv):
    assert main(argv + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_natural_json_keys_and_values(capsys):
    out = _json(capsys, NAT)
    assert set(out) >= {"status", "w0_rad_s", "q_final", "angle_error_rad", "energy_j", "roots_found", "iterations"}
    assert out["status"] == "ok" and len(out["w0_rad_s"]) == 3 and len(out["q_final"]) == 4
    assert out["angle_error_rad"] < 1e-5
    assert abs(abs(np.dot(out["q_final"], [0.5] * 4)) - 1.0) < 1e-6


def test_natural_keep_out_moon_cone(capsys):
    out = _json(capsys, ["plan", "natural", "--J1", "0.0109", "--Js", "0.05", "--qf", "-0.45", "-0.23", "0.57", "0.65",
                         "--T", "100", "--keep-out", "1", "0", "0", "-0.495", "0.81", "0.317", "58"])
    assert out["cone_margin_rad"] >= 0.0 and out["angle_error_rad"] < 1e-5


def test_spin_json_keys(capsys):
    out = _json(capsys, SPIN + ["--qf", "0.5", "0.5", "0.5", "0.5"])
    assert set(out) >= {"status", "v_rad_s", "zeta_rad_s", "psi_rad_s", "beta_rad", "q_final", "angle_error_rad", "f2_n2m2s"}
    out = _json(capsys, SPIN + ["--axis", "0", "1", "0"])
    assert out["angle_error_rad"] < 1e-5


def test_human_table(capsys):
    assert main(NAT) == 0
    text = capsys.readouterr().out
    assert "natural-motion plan" in text and "energy_j" in text


def test_no_feasible_plan_exits_3(capsys):
    assert main(NAT + ["--w-max", "1e-4"]) == 3
    err = capsys.readouterr().err
    assert "no feasible plan" in err and "w(0)" in err


@pytest.mark.parametrize("argv,needle", [
    (["plan", "natural", "--J1", "nan", "--Js", "0.05", "--qf", "1", "0", "0", "0", "--T", "100"], "--J1"),
    (["plan", "natural", "--J1", "-1", "--Js", "0.05", "--qf", "1", "0", "0", "0", "--T", "100"], "--J1"),
    (NAT[:-1] + ["0"], "--T"),
    (["plan", "natural", "--J1", "0.0109", "--Js", "0.05", "--qf", "2", "0", "0", "0", "--T", "100"], "--qf"),
    (["plan", "natural", "--J1", "0.0109", "--Js", "0.05", "--qf", "1", "x", "0", "0", "--T", "100"], "--qf"),
    (NAT + ["--keep-out", "0", "0", "0", "1", "0", "0", "10"], "--keep-out"),
    (SPIN + ["--axis", "0", "0", "0"], "--axis"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err


def test_module_entry_point_subprocess():
    p = subprocess.run([sys.executable, "-m", "pyharness"] + NAT + ["--json"], capture_output=True, text=True, check=False)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["status"] == "ok"
    p = subprocess.run([sys.executable, "-m", "pyharness"] + NAT[:-1] + ["-5"], capture_output=True, text=True, check=False)
    assert p.returncode == 2 and "Traceback" not in p.stderr
