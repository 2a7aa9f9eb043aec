"""Hypothesis strategies shared by the C-library tests (test_c_*.py).

Inputs cover negative components and the edge cases of docs/derivations.md §2/§3: w3 = 0,
w2 = w3 = 0 (pure spin about x), c = 0, w = 0, and for the spin family M = 0 and alpha = 0.
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from pyharness.flight import DOUBLE, FLOAT, SOFT

BINDINGS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}


def _flush(x: float, tiny: float) -> float:
    """Physically meaningless magnitudes (a rate of 1e-200 rad/s) become exact zeros: their
    squares underflow in float32 below ~1e-19, which is a representation limit, not an
    error of the formulas (zero itself is an edge case and is drawn on purpose)."""
    return 0.0 if abs(x) < tiny else x


# a rate component: zero, small, or up to 1 rad/s either sign (GS_RATE_MAX is 10)
rate = st.one_of(
    st.just(0.0),
    st.floats(-1.0, 1.0),
    st.floats(-1e-3, 1e-3),
).map(lambda x: _flush(x, 1e-9))

EDGE_PATTERNS = ("general", "w3=0", "w2=w3=0", "c=0", "w=0")


@st.composite
def body_rate(draw) -> np.ndarray:
    w = np.array([draw(rate), draw(rate), draw(rate)])
    pattern = draw(st.sampled_from(EDGE_PATTERNS))
    if pattern == "w3=0":
        w[2] = 0.0
    elif pattern == "w2=w3=0":
        w[1:] = 0.0
    elif pattern == "c=0":
        w[0] = 0.0
    elif pattern == "w=0":
        w[:] = 0.0
    return w


@st.composite
def axisym_inertia(draw) -> tuple[float, float]:
    """(J1, Js) with 0 < J1 <= 2 Js: prolate, oblate and near-spherical bodies."""
    J1 = draw(st.floats(3e-3, 5.0))
    ratio = draw(st.one_of(st.just(1.0), st.just(0.5), st.floats(0.5, 10.0)))
    return J1, J1 * ratio


@st.composite
def principal_inertia(draw) -> np.ndarray:
    """Three positive inertias obeying the triangle inequality, in any order."""
    J2 = draw(st.floats(0.01, 1.0))
    J3 = draw(st.floats(0.01, 1.0))
    J1 = draw(st.floats(max(abs(J2 - J3) * 1.001, 5e-3), (J2 + J3) * 0.999))
    perm = draw(st.permutations([J1, J2, J3]))
    return np.array(perm)


SPECIAL_QUATS = [
    [1.0, 0.0, 0.0, 0.0],
    [-1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, -1.0],
    [0.5, -0.5, 0.5, -0.5],
    [-0.9999, 0.0141, 0.0, 0.0],
]


@st.composite
def unit_quat(draw) -> np.ndarray:
    if draw(st.integers(0, 5)) == 0:
        q = np.array(draw(st.sampled_from(SPECIAL_QUATS)), dtype=float)
    else:
        q = np.array([_flush(draw(st.floats(-1.0, 1.0)), 1e-12) for _ in range(4)])
        if np.linalg.norm(q) < 1e-2:
            q = np.array([1.0, q[1], q[2], q[3]])
    return q / np.linalg.norm(q)


@st.composite
def spin_params(draw) -> tuple[float, float, float, float]:
    """(v, zeta, psi, beta), including M = 0 (psi = zeta = 0) and alpha = 0 (psi = -v)."""
    v, zeta, psi = draw(rate), draw(rate), draw(rate)
    beta = draw(st.one_of(st.just(0.0), st.floats(-7.0, 7.0)))
    case = draw(st.sampled_from(("general", "M=0", "alpha=0", "zeta=0")))
    if case == "M=0":
        zeta = psi = 0.0
    elif case == "alpha=0":
        psi = -v
    elif case == "zeta=0":
        zeta = 0.0
    return v, zeta, psi, beta


# share of the time span; 0 is drawn on purpose, absurdly small spans (1e-30 s, whose F2
# is a float32 subnormal) are flushed to it
fraction = st.one_of(st.just(1.0), st.just(0.0), st.floats(0.0, 1.0)).map(lambda x: _flush(x, 1e-6))
