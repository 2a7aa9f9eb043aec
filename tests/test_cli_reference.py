"""`geoslew reference natural|spin`: output against the double reference, and bad input.

In-process through `pyharness.cli.main` (fast) and as a subprocess `python -m pyharness`
(the real entry point: exit codes, one stderr line, no traceback).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pyharness import cli
from pyharness.flight import FLOAT, GeoslewError
from pyharness.reference import natural as rnat
from pyharness.reference import spin as rspin

ROOT = Path(__file__).resolve().parents[1]
NAT = ["reference", "natural", "--J1", "0.0109", "--Js", "0.05", "--w0", "0.01", "-0.004", "0.006"]
SPIN = ["reference", "spin", "--v", "0.2", "--zeta", "0.05", "--psi", "-0.03", "--beta", "1.0"]
Q0 = ["--q0", "0.5", "0.5", "-0.5", "0.5"]
T = ["--t", "0", "12.5", "100", "400"]
TS = np.array([0.0, 12.5, 100.0, 400.0])


def run(capsys, argv):
    code = cli.main(argv)
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def samples(out: str):
    d = json.loads(out)
    assert d["status"] == "ok"
    t = np.array([s["t_s"] for s in d["samples"]])
    q = np.array([s["q"] for s in d["samples"]])
    w = np.array([s["w_rad_s"] for s in d["samples"]])
    assert q.shape == (len(t), 4) and w.shape == (len(t), 3)
    return t, q, w


@pytest.mark.parametrize("double,tol", [(False, 1e-5), (True, 1e-12)])
def test_natural_json_matches_reference(capsys, double, tol):
    code, out, err = run(capsys, NAT + Q0 + T + ["--json"] + (["--double"] if double else []))
    assert code == 0 and err == ""
    t, q, w = samples(out)
    np.testing.assert_array_equal(t, TS)
    qr, wr = rnat.natural_motion(0.0109, 0.05, [0.01, -0.004, 0.006], TS, [0.5, 0.5, -0.5, 0.5])
    assert np.max(np.abs(q - qr)) <= tol
    assert np.max(np.abs(w - wr)) <= tol
    if not double:  # float32 values, not the double ones
        assert np.max(np.abs(q - qr)) > 0.0


@pytest.mark.parametrize("double,tol", [(False, 1e-5), (True, 1e-12)])
def test_spin_json_matches_reference(capsys, double, tol):
    code, out, err = run(capsys, SPIN + Q0 + T + ["--json"] + (["--double"] if double else []))
    assert code == 0 and err == ""
    _, q, w = samples(out)
    qr, wr = rspin.spin_repoint(0.2, 0.05, -0.03, 1.0, TS, [0.5, 0.5, -0.5, 0.5])
    assert np.max(np.abs(q - qr)) <= tol
    assert np.max(np.abs(w - wr)) <= tol


def test_default_q0_is_identity_and_table_output(capsys):
    code, out, err = run(capsys, NAT + ["--t", "0", "50"])
    assert code == 0 and err == ""
    lines = out.strip().splitlines()
    assert "float" in lines[0]
    assert lines[1].split()[:5] == ["t", "[s]", "q0", "q1", "q2"]
    rows = [ln.split() for ln in lines[3:]]
    assert len(rows) == 2 and all(len(r) == 8 for r in rows)
    assert [float(x) for x in rows[0][:5]] == [0.0, 1.0, 0.0, 0.0, 0.0]
    qr, _ = rnat.natural_motion(0.0109, 0.05, [0.01, -0.004, 0.006], [50.0])
    np.testing.assert_allclose([float(x) for x in rows[1][1:5]], qr[0], atol=1e-5)


def test_edge_rates_are_fine(capsys):
    """w2 = w3 = 0, c = 0, w = 0 and the spin M = 0 member are valid references."""
    for w0 in (["0.3", "0", "0"], ["0", "0.02", "-0.01"], ["0", "0", "0"], ["-0.05", "0.01", "0"]):
        code, out, _ = run(capsys, NAT[:-3] + w0 + ["--t", "0", "10", "--json"])
        assert code == 0
        _, q, _ = samples(out)
        qr, _ = rnat.natural_motion(0.0109, 0.05, [float(x) for x in w0], [0.0, 10.0])
        assert np.max(np.abs(q - qr)) <= 1e-5
    code, out, _ = run(capsys, ["reference", "spin", "--v", "0.1", "--zeta", "0", "--psi", "0", "--beta", "0",
                                "--t", "3", "--json"])
    assert code == 0
    _, q, _ = samples(out)
    np.testing.assert_allclose(q[0], [np.cos(0.15), np.sin(0.15), 0, 0], atol=1e-6)


BAD = [
    # (argv, the argument the message must name)
    (NAT[:3] + ["nan"] + NAT[4:] + T, "--J1"),
    (NAT[:3] + ["inf"] + NAT[4:] + T, "--J1"),
    (NAT[:3] + ["-inf"] + NAT[4:] + T, "--J1"),
    (NAT[:3] + ["0"] + NAT[4:] + T, "--J1"),
    (NAT[:3] + ["-0.01"] + NAT[4:] + T, "--J1"),
    (NAT[:3] + ["1e-2x"] + NAT[4:] + T, "--J1"),
    (NAT[:3] + ["0.2"] + NAT[4:] + T, "--J1"),  # J1 > 2 Js
    (NAT[:5] + ["0"] + NAT[6:] + T, "--Js"),
    (NAT[:5] + ["-0.05"] + NAT[6:] + T, "--Js"),
    (NAT[:7] + ["nan"] + NAT[8:] + T, "--w0"),
    (NAT[:8] + ["abc"] + NAT[9:] + T, "--w0"),
    (NAT[:7] + ["11"] + NAT[8:] + T, "--w0"),
    (NAT[:7] + T, "--w0"),  # too few components
    (NAT + ["--q0", "0", "0", "0", "0"] + T, "--q0"),
    (NAT + ["--q0", "1", "1", "0", "0"] + T, "--q0"),
    (NAT + ["--q0", "1", "0", "nan", "0"] + T, "--q0"),
    (NAT + ["--q0", "1", "0", "0"] + T, "--q0"),
    (NAT + ["--t", "-1"], "--t"),
    (NAT + ["--t", "0", "5", "-0.5"], "--t"),
    (NAT + ["--t", "nan"], "--t"),
    (NAT + ["--t", "1e30"], "--t"),
    (NAT + ["--t", "1e9"], "--t"),  # past the float build's phase limit
    (NAT, "--t"),  # missing
    (SPIN[:3] + ["nan"] + SPIN[4:] + T, "--v"),
    (SPIN[:3] + ["12"] + SPIN[4:] + T, "--v"),
    (SPIN[:5] + ["-11"] + SPIN[6:] + T, "--zeta"),
    (SPIN[:7] + ["inf"] + SPIN[8:] + T, "--psi"),
    (SPIN[:9] + ["1e6"] + T, "--beta"),
    (SPIN[:9] + ["x"] + T, "--beta"),
    (SPIN + ["--q0", "2", "0", "0", "0"] + T, "--q0"),
    (SPIN + ["--t", "-3"], "--t"),
]


@pytest.mark.parametrize("argv,arg", BAD, ids=[" ".join(a[1:]) for a, _ in BAD])
def test_bad_input_exit_2_one_line_naming_the_argument(capsys, argv, arg):
    code, out, err = run(capsys, argv)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert arg in lines[0], lines[0]
    assert "Traceback" not in err


def test_c_status_errors_map_to_exit_2_naming_the_argument(capsys, monkeypatch):
    """A refusal by the C library itself (here forced) is reported like any bad input."""
    def refuse(*_a, **_k):
        raise GeoslewError("gs_natural_init", -5, "GS_ERR_INERTIA", "inertia non-positive or non-physical")

    monkeypatch.setattr(FLOAT, "natural", refuse)
    code, _, err = run(capsys, NAT + T)
    assert code == 2
    assert err.strip().splitlines() == ["geoslew: error: --J1/--Js: gs_natural_init: inertia non-positive or "
                                        "non-physical (GS_ERR_INERTIA)"]


def _subprocess(argv):
    return subprocess.run([sys.executable, "-m", "pyharness", *argv], capture_output=True, text=True, cwd=ROOT,
                          timeout=60)


def test_subprocess_json_and_bad_input():
    res = _subprocess(NAT + Q0 + T + ["--json"])
    assert res.returncode == 0, res.stderr
    _, q, _ = samples(res.stdout)
    qr, _ = rnat.natural_motion(0.0109, 0.05, [0.01, -0.004, 0.006], TS, [0.5, 0.5, -0.5, 0.5])
    assert np.max(np.abs(q - qr)) <= 1e-5
    for argv, arg in [(NAT[:3] + ["nan"] + NAT[4:] + T, "--J1"), (SPIN + ["--t", "-1"], "--t"),
                      (["reference", "natural"], "--w0")]:
        res = _subprocess(argv)
        assert res.returncode == 2
        assert "Traceback" not in res.stderr
        lines = res.stderr.strip().splitlines()
        assert len(lines) == 1 and arg in lines[0], res.stderr
