"""`geoslew env`: output shape, values and refusals."""

import json
import math

import numpy as np
import pytest

from pyharness.cli import main

BASE = ["env", "--vehicle", "nanosat_A", "--altitude-km", "600", "--inclination-deg", "98",
        "--epoch", "2024-03-20T03:06:00Z", "--q", "1", "0", "0", "0", "--duration", "300", "--step", "60"]


def _run(capsys, args):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_output(capsys):
    code, out, err = _run(capsys, BASE + ["--json"])
    assert code == 0, err
    payload = json.loads(out)
    assert payload["status"] == "ok"
    samples = payload["samples"]
    assert [s["t_s"] for s in samples] == [0, 60, 120, 180, 240, 300]
    first = samples[0]
    assert set(first) == {"t_s", "r_m", "v_m_s", "b_field_t", "sun_unit", "density_kg_m3", "eclipse", "torques_nm"}
    assert set(first["torques_nm"]) == {"gravity_gradient", "magnetic", "drag", "srp"}
    np.testing.assert_allclose(first["r_m"], [6978137.0, 0, 0])
    assert first["density_kg_m3"] == pytest.approx(1.454e-13)
    assert first["eclipse"] is False
    assert math.degrees(math.acos(first["sun_unit"][0])) < 0.1
    for s in samples:
        assert np.linalg.norm(s["r_m"]) == pytest.approx(6978137.0, rel=1e-4)
        assert 1.5e-5 < np.linalg.norm(s["b_field_t"]) < 5e-5
        assert np.linalg.norm(s["torques_nm"]["magnetic"]) <= 0.01 * np.linalg.norm(s["b_field_t"]) * (1 + 1e-12)
    # attitude held: at identity, r along body x at t = 0 -> no gravity-gradient torque
    np.testing.assert_allclose(first["torques_nm"]["gravity_gradient"], 0.0, atol=1e-25)
    assert np.linalg.norm(samples[-1]["torques_nm"]["gravity_gradient"]) > 1e-9


def test_eclipse_reported_on_the_night_side(capsys):
    args = [a if a != "98" else "0" for a in BASE] + ["--arg-lat-deg", "180", "--json"]
    code, out, _ = _run(capsys, args)
    samples = json.loads(out)["samples"]
    assert code == 0 and samples[0]["eclipse"] is True
    assert samples[0]["torques_nm"]["srp"] == [0.0, 0.0, 0.0]


def test_table_output(capsys):
    code, out, _ = _run(capsys, BASE)
    assert code == 0
    lines = out.strip().splitlines()
    assert "eclipse" in lines[1] and len(lines) == 3 + 6


def test_heliocentric_sail(capsys):
    args = ["env", "--vehicle", "sail_B", "--inclination-deg", "0", "--epoch", "2024-03-20T03:06:00Z",
            "--q", "1", "0", "0", "0", "--duration", "100", "--step", "50", "--json"]
    code, out, err = _run(capsys, args)
    assert code == 0, err
    s = json.loads(out)["samples"][0]
    assert np.linalg.norm(s["r_m"]) == pytest.approx(0.24 * 1.495978707e11)
    np.testing.assert_allclose(s["sun_unit"], [-1, 0, 0])
    assert s["b_field_t"] == [0.0, 0.0, 0.0] and s["density_kg_m3"] == 0.0
    # the sail normal (body x) faces the Sun: SRP force along x, torque r_mp x F
    srp = np.array(s["torques_nm"]["srp"])
    assert np.linalg.norm(srp) == pytest.approx(math.sqrt(2) * 0.2475 * 2.43, rel=1e-2)


@pytest.mark.parametrize("change, message", [
    (("--vehicle", "hubble"), "unknown vehicle"),
    (("--q", "1", "1", "0", "0"), "quaternion norm"),
    (("--step", "0"), "--step"),
    (("--duration", "-5"), "--duration"),
    (("--epoch", "yesterday"), "ISO 8601"),
    (("--inclination-deg", "200"), "0..180"),
    (("--altitude-km", "-3"), "--altitude-km"),
    (("--step", "1e-3"), "samples"),
    (("--q", "nan", "0", "0", "0"), "not finite"),
])
def test_bad_input_exits_2_with_one_line(capsys, change, message):
    args = list(BASE)
    i = args.index(change[0])
    width = 5 if change[0] == "--q" else 2
    args[i:i + width] = list(change)
    code, out, err = _run(capsys, args)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and message in err


def test_heliocentric_refuses_an_altitude(capsys):
    args = ["env", "--vehicle", "sail_B", "--altitude-km", "600", "--inclination-deg", "0", "--epoch", "2024-01-01",
            "--q", "1", "0", "0", "0", "--duration", "10", "--step", "5"]
    code, _, err = _run(capsys, args)
    assert code == 2 and "orbits the Sun" in err


def test_igrf_and_msis_options(capsys):
    pytest.importorskip("ppigrf")
    pytest.importorskip("pymsis")
    code, out, err = _run(capsys, BASE + ["--field", "igrf", "--atmosphere", "msis", "--json"])
    assert code == 0, err
    s = json.loads(out)["samples"][0]
    assert 1.5e-5 < np.linalg.norm(s["b_field_t"]) < 5e-5
    assert 1e-14 < s["density_kg_m3"] < 1e-12
