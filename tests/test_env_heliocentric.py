"""The heliocentric environment of sail B (issue 14, thesis Sections 5.1.1 and 5.1.4), checked
against formulas written independently of pyharness.environment: the heliocentric ecliptic
frame and the circular orbit at 0.24 au, the Sun direction and distance, no geomagnetic
field, atmosphere or shadow, the ideal-sail pressure at the sail's distance (eqs 5.5-5.7,
from P = 4.563e-6 N/m^2 at 1 au) as the plant holds it, the SRP torque (eq 5.8) and the
gravity gradient with mu_sun, through the plant's loop (Python and compiled models)."""

import math

import numpy as np
import pytest

from pyharness import csim
from pyharness.environment import SpaceEnvironment
from pyharness.environment.orbit import rtn_quaternion, rtn_quaternion_scalar
from pyharness.plant import Plant, initial_state, simulate
from pyharness.reference.quat import rotate
from pyharness.vehicles import load_vehicle

AU = 1.495_978_707e11            # IAU 2012
MU_SUN = 1.327e20                # thesis Section 5.1.4
P_1AU = 4.563e-6                 # thesis eq 5.7
SAIL_B = load_vehicle("sail_B")


def test_orbit_is_circular_in_the_ecliptic_at_0_24_au():
    s = initial_state(SAIL_B)
    r, v = s.r_I_m, s.v_I_m_s
    assert np.linalg.norm(r) == pytest.approx(0.24 * AU, rel=1e-12)
    assert np.linalg.norm(v) == pytest.approx(math.sqrt(MU_SUN / (0.24 * AU)), rel=1e-12)
    assert abs(r @ v) < 1e-6 * np.linalg.norm(r) * np.linalg.norm(v)
    h = np.cross(r, v)
    np.testing.assert_allclose(h / np.linalg.norm(h), [0, 0, 1], atol=1e-12)  # ecliptic, prograde
    # the RTN frame's rate: the mean motion, ~1.7e-6 rad/s (thesis: "of the order 1e-6 rad/s")
    n = np.linalg.norm(h) / (r @ r)
    assert n == pytest.approx(math.sqrt(MU_SUN / (0.24 * AU) ** 3), rel=1e-12)
    assert 1e-6 < n < 2e-6


def test_sample_sun_direction_distance_and_no_field_air_or_shadow():
    env = SpaceEnvironment.for_vehicle(SAIL_B)
    rng = np.random.default_rng(3)
    r = rng.normal(size=(5, 3)) * 0.3 * AU
    smp = env.sample(np.arange(5) * 100.0, r)
    d = np.linalg.norm(r, axis=1)
    np.testing.assert_allclose(smp.sun_distance_m, d, rtol=1e-14)
    np.testing.assert_allclose(smp.sun_unit, -r / d[:, None], atol=1e-15)
    assert not np.any(smp.eclipse)
    assert np.all(smp.field_T == 0.0) and np.all(smp.density_kg_m3 == 0.0)


def test_plant_srp_pressure_matches_eq_5_7_at_the_sail_distance():
    """The plant holds m a_c (au/d)^2; an ideal sail of area A feels 2 P A (au/d)^2 at normal
    incidence (eqs 5.5-5.7). For sail B, Table 5.1's a_c and mass agree with its area to 0.2 %
    (2 P A = 0.1405 N, m a_c = 0.1402 N), so the two independent figures must agree to 0.5 %."""
    from pyharness.plant import _sample_ahead
    from pyharness.plant_dynamics import _constants
    env = SpaceEnvironment.for_vehicle(SAIL_B)
    s = initial_state(SAIL_B)
    held = _sample_ahead(env, SAIL_B, _constants(SAIL_B, env), 0.0, s.r_I_m, s.v_I_m_s, 0.1, 3, False, False)
    pressure = held[0][3]
    area = 15394.0
    expected = 2.0 * P_1AU * area * (AU / np.linalg.norm(s.r_I_m)) ** 2
    assert pressure == pytest.approx(expected, rel=5e-3)
    # the thesis's actuator study: F1 = 2.43 N at 0.24 au (thesis_cases.json actuator_study)
    assert pressure == pytest.approx(2.43, rel=5e-3)


@pytest.mark.parametrize("compiled", [False, True] if csim.available() else [False])
def test_loop_torques_equal_eq_5_8_and_the_mu_sun_gravity_gradient(compiled):
    """Body x tilted 30 deg from the Sun line (the cone angle of SR-F): the plant's recorded
    SRP torque is r_cop x F0 cos^2(30 deg) n and its gravity gradient 3 mu/r^3 r_B x J r_B."""
    half = math.radians(30.0) / 2.0
    s0 = initial_state(SAIL_B)
    q_oi = rtn_quaternion(s0.r_I_m, s0.v_I_m_s)
    # body x along the anti-Sun direction (radial, +R) turned 30 deg about N
    from pyharness.reference.quat import mul
    q = mul(q_oi, np.array([math.cos(half), 0.0, 0.0, math.sin(half)]))
    plant = Plant(SAIL_B, initial_state(SAIL_B, q=q))
    env = SpaceEnvironment.for_vehicle(SAIL_B)
    rec = simulate(plant, env, None, 1.0, control_dt_s=0.1, compiled=compiled)
    r = s0.r_I_m
    d = np.linalg.norm(r)
    f0 = SAIL_B.mass_kg * SAIL_B.sail_characteristic_acceleration_m_s2 * (AU / d) ** 2   # m F0, eqs 5.5-5.6
    force_B = f0 * math.cos(2 * half) ** 2 * np.array([1.0, 0.0, 0.0])
    srp = np.cross(SAIL_B.cop_offset_B_m, force_B)
    np.testing.assert_allclose(rec.disturbance_torques_Nm["srp"][0], srp, rtol=1e-9)
    r_B = rotate(np.array([q[0], -q[1], -q[2], -q[3]]), r)
    gg = 3 * MU_SUN / d ** 5 * np.cross(r_B, SAIL_B.inertia_kgm2 @ r_B)
    np.testing.assert_allclose(rec.disturbance_torques_Nm["gravity_gradient"][0], gg, rtol=1e-9, atol=1e-20)
    assert np.all(rec.disturbance_torques_Nm["magnetic"] == 0.0) and np.all(rec.disturbance_torques_Nm["drag"] == 0.0)
    # the SRP torque dominates: ~0.5 N m (thesis: max SRP disturbance 0.61 N m per axis)
    assert 0.4 < np.max(np.abs(srp)) < 0.62


def test_orbit_follows_the_circular_kepler_motion():
    s = initial_state(SAIL_B)
    env = SpaceEnvironment.for_vehicle(SAIL_B).ideal()
    plant = Plant(SAIL_B, s)
    rec = simulate(plant, env, None, 600.0, control_dt_s=1.0)
    n = math.sqrt(MU_SUN / (0.24 * AU) ** 3)
    th = n * 600.0
    expected = 0.24 * AU * np.array([math.cos(th), math.sin(th), 0.0])
    assert np.linalg.norm(rec.r_I_m[-1] - expected) < 1e-6 * 0.24 * AU * th


def test_rtn_quaternion_on_floats_equals_the_vectorised_one():
    rng = np.random.default_rng(5)
    for _ in range(200):
        r, v = rng.normal(size=3) * 7e6, rng.normal(size=3) * 7e3
        np.testing.assert_allclose(rtn_quaternion_scalar(r, v), rtn_quaternion(r, v), atol=1e-15)
