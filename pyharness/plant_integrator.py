"""Fixed-step RK4 of the plant (split out of pyharness/plant.py, issue 11): `n` steps of
`step` seconds on the flat state list, the attitude quaternion re-normalised after each."""

from __future__ import annotations

import math


def _rk4(rhs, y: list, step: float, n: int) -> list:
    half = 0.5 * step
    sixth = step / 6.0
    for _ in range(n):
        k1 = rhs(y)
        k2 = rhs([a + half * b for a, b in zip(y, k1)])
        k3 = rhs([a + half * b for a, b in zip(y, k2)])
        k4 = rhs([a + step * b for a, b in zip(y, k3)])
        y = [a + sixth * (b1 + 2.0 * (b2 + b3) + b4) for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4)]
        s = 1.0 / math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3])
        y[0] *= s
        y[1] *= s
        y[2] *= s
        y[3] *= s
    return y
