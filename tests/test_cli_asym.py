"""`geoslew reference natural --J J1 J2 J3` (any body, asym.h) against the double reference
(pyharness/reference/asym.py), and its bad-input exits."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pyharness import cli
from pyharness.reference.asym import AsymMotion
from tests._schemas import validate

ARGS = ["reference", "natural", "--J", "0.0109", "0.05", "0.042", "--w0", "0.01", "-0.004", "0.006",
        "--q0", "0.5", "0.5", "-0.5", "0.5", "--t", "0", "12.5", "100", "400"]


def run(capsys, argv):
    code = cli.main(argv)
    cap = capsys.readouterr()
    return code, cap.out, cap.err


@pytest.mark.parametrize("double", [False, True])
def test_reference_natural_any_body(capsys, double):
    code, out, _ = run(capsys, ARGS + ["--json"] + (["--double"] if double else []))
    assert code == 0
    d = json.loads(out)
    validate(d)
    assert d["status"] == "ok" and d["family"] == "asym" and 0 < d["m_complementary"] <= 1
    t = np.array([s["t_s"] for s in d["samples"]])
    q = np.array([s["q"] for s in d["samples"]])
    w = np.array([s["w_rad_s"] for s in d["samples"]])
    qr, wr = AsymMotion([0.0109, 0.05, 0.042], [0.01, -0.004, 0.006], [0.5, 0.5, -0.5, 0.5]).eval(t)
    tol = 1e-10 if double else 2e-5
    assert np.max(np.abs(q - qr)) < tol and np.max(np.abs(w - wr)) < tol
    code, out, _ = run(capsys, ARGS)
    assert code == 0 and "closed form: asym" in out


@pytest.mark.parametrize("extra, word", [
    (["--J", "1", "2", "5"], "--J"),
    (["--J", "1", "2", "2.5", "--J1", "1", "--Js", "2"], "--J"),
    (["--J", "1", "-2", "2.5"], "--J"),
])
def test_reference_natural_any_body_bad_input(capsys, extra, word):
    argv = ["reference", "natural", *extra, "--w0", "0.1", "0", "0.1", "--t", "0"]
    try:
        code = cli.main(argv)
    except SystemExit as e:  # argparse type errors
        code = e.code
    cap = capsys.readouterr()
    assert code == 2
    assert word in cap.err and "Traceback" not in cap.err


def test_plan_natural_any_body(capsys):
    argv = ["plan", "natural", "--J", "0.0109", "0.0504", "0.0506", "--q0", "0.208", "0.622", "0.431", "0.620",
            "--qf", "1", "0", "0", "0", "--T", "100", "--json"]
    code, out, _ = run(capsys, argv)
    assert code == 0
    d = json.loads(out)
    validate(d)  # the keys of the axisymmetric `plan natural`
    assert d["status"] == "ok" and d["plan_status"] == "GS_OK" and d["angle_error_rad"] < 1e-4
    assert d["t_s"] == 100.0 and d["energy_j"] > 0 and "branch" not in d
    q0 = np.array([0.208, 0.622, 0.431, 0.620])
    q, _ = AsymMotion([0.0109, 0.0504, 0.0506], d["w0_rad_s"], q0 / np.linalg.norm(q0)).eval(100.0)
    assert abs(abs(float(np.dot(q[0], [1, 0, 0, 0]))) - 1) < 1e-8
    code, _, err = run(capsys, argv[:-1] + ["--w-max", "1e-4"])
    assert code == 3 and "no feasible plan" in err
    code, out, _ = run(capsys, argv + ["--w-max", "1e-4"])
    d = json.loads(out)
    validate(d)
    assert code == 3 and d["status"] == "no_feasible_plan" and d["plan_status"].startswith("GS_ERR_")
    code, _, err = run(capsys, ["plan", "natural", "--J", "1", "2", "5", "--qf", "1", "0", "0", "0", "--T", "10"])
    assert code == 2 and "--J" in err
