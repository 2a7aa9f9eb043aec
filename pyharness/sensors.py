"""Attitude sensors of the harness: ideal by default, optional seeded gyro and attitude noise.

Gyro: w_meas = w + b + n, with n ~ N(0, sigma_g^2) per axis and per sample, and a bias b
that starts at `gyro_bias_rad_s` and random-walks with density `gyro_bias_walk_rad_s_sqrt_s`
(b += N(0, sigma_b^2 dt)). Attitude: q_meas = q (x) exp(dtheta), a small body-frame
rotation dtheta ~ N(0, sigma_q^2) per axis. All noise comes from one seeded generator,
so a run is reproducible; `Sensors()` is ideal and returns the true values.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pyharness.reference.quat import exp as quat_exp
from pyharness.reference.quat import mul as quat_mul


@dataclass
class Sensors:
    gyro_noise_std_rad_s: float = 0.0
    gyro_bias_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(3))
    gyro_bias_walk_rad_s_sqrt_s: float = 0.0
    attitude_noise_std_rad: float = 0.0
    seed: int | None = None

    def __post_init__(self) -> None:
        for name in ("gyro_noise_std_rad_s", "gyro_bias_walk_rad_s_sqrt_s", "attitude_noise_std_rad"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value}")
        self.reset()

    def reset(self) -> None:
        """Restart the noise sequence and the bias from their initial values."""
        self._rng = np.random.default_rng(self.seed)
        self._bias = np.array(self.gyro_bias_rad_s, dtype=float).reshape(3)

    @property
    def is_ideal(self) -> bool:
        return (self.gyro_noise_std_rad_s == 0.0 and self.gyro_bias_walk_rad_s_sqrt_s == 0.0
                and self.attitude_noise_std_rad == 0.0 and not np.any(self._bias))

    @property
    def current_gyro_bias_rad_s(self) -> np.ndarray:
        return self._bias.copy()

    def measure_rate(self, w_B_rad_s: np.ndarray, dt_s: float) -> np.ndarray:
        """Gyro reading (rad/s, body) of the true rate; `dt_s` is the time since the last call."""
        w = np.asarray(w_B_rad_s, dtype=float)
        if self.gyro_bias_walk_rad_s_sqrt_s > 0.0 and dt_s > 0.0:
            self._bias = self._bias + self._rng.normal(0.0, self.gyro_bias_walk_rad_s_sqrt_s * np.sqrt(dt_s), 3)
        out = w + self._bias
        if self.gyro_noise_std_rad_s > 0.0:
            out = out + self._rng.normal(0.0, self.gyro_noise_std_rad_s, 3)
        return out

    def measure_attitude(self, q: np.ndarray) -> np.ndarray:
        """Attitude reading (body -> inertial quaternion) of the true attitude."""
        q = np.asarray(q, dtype=float)
        if self.attitude_noise_std_rad == 0.0:
            return q.copy()
        return quat_mul(q, quat_exp(self._rng.normal(0.0, self.attitude_noise_std_rad, 3)))
