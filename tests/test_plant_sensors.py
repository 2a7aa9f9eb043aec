"""Sensors: ideal by default, seeded gyro noise and bias, attitude noise."""

import numpy as np
import pytest

from pyharness.environment import SpaceEnvironment
from pyharness.plant import Plant, initial_state, simulate
from pyharness.reference.quat import angle_between
from pyharness.sensors import Sensors
from pyharness.vehicles import load_vehicle


def test_ideal_sensors_return_the_truth():
    s = Sensors()
    assert s.is_ideal
    w = np.array([0.1, -0.2, 0.3])
    q = np.array([0.5, 0.5, 0.5, 0.5])
    np.testing.assert_array_equal(s.measure_rate(w, 0.1), w)
    np.testing.assert_array_equal(s.measure_attitude(q), q)


def test_gyro_noise_and_bias_statistics():
    s = Sensors(gyro_noise_std_rad_s=1e-4, gyro_bias_rad_s=np.array([1e-3, 0.0, -2e-3]), seed=7)
    readings = np.array([s.measure_rate(np.zeros(3), 0.1) for _ in range(4000)])
    np.testing.assert_allclose(readings.mean(axis=0), [1e-3, 0.0, -2e-3], atol=1e-5)
    np.testing.assert_allclose(readings.std(axis=0), 1e-4, rtol=0.05)


def test_bias_random_walk_grows_like_sqrt_time():
    walks = []
    for seed in range(200):
        s = Sensors(gyro_bias_walk_rad_s_sqrt_s=1e-5, seed=seed)
        for _ in range(100):
            s.measure_rate(np.zeros(3), 0.1)
        walks.append(s.current_gyro_bias_rad_s)
    assert np.std(np.array(walks)) == pytest.approx(1e-5 * np.sqrt(10.0), rel=0.1)


def test_attitude_noise_size_and_reproducibility():
    q = np.array([0.9, 0.1, -0.3, 0.3])
    q /= np.linalg.norm(q)
    a = Sensors(attitude_noise_std_rad=1e-3, seed=3)
    b = Sensors(attitude_noise_std_rad=1e-3, seed=3)
    qa = np.array([a.measure_attitude(q) for _ in range(2000)])
    qb = np.array([b.measure_attitude(q) for _ in range(2000)])
    np.testing.assert_array_equal(qa, qb)
    angles = angle_between(qa, q)
    # the angle of a 3-D Gaussian rotation vector: rms = sqrt(3) sigma
    assert np.sqrt(np.mean(angles**2)) == pytest.approx(np.sqrt(3) * 1e-3, rel=0.05)
    a.reset()
    np.testing.assert_array_equal(a.measure_attitude(q), qa[0])


def test_bad_sensor_parameters_are_refused():
    with pytest.raises(ValueError):
        Sensors(gyro_noise_std_rad_s=-1.0)


def test_noisy_sensors_feed_the_controller_not_the_plant():
    vehicle = load_vehicle("nanosat_A")
    seen = []
    plant = Plant(vehicle, initial_state(vehicle, w_B_rad_s=(0.01, 0.0, 0.0)))
    sensors = Sensors(gyro_noise_std_rad_s=1e-3, seed=1)
    rec = simulate(plant, SpaceEnvironment.for_vehicle(vehicle).ideal(),
                   lambda t, m: seen.append(m.w_B_rad_s) or np.zeros(3), 2.0, sensors=sensors)
    seen = np.array(seen)
    assert np.std(seen[:, 1]) > 1e-4
    np.testing.assert_allclose(rec.w_B_rad_s[:, 1], 0.0, atol=1e-15)   # the truth is untouched
