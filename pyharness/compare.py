"""C flight library (FLOAT or DOUBLE build) beside the double-precision reference.

Shared by ``tests/test_c_vs_reference.py``, ``tests/test_c_invariants.py``,
``tools/measure_errors.py`` (the figures of the closing note) and ``geoslew demo``.

Every function takes a :class:`pyharness.flight.Binding` and plain inputs, rounds the inputs
to the binding's precision first (:func:`seen`) -- the values the C code actually receives --
gives the *same* rounded values to :mod:`pyharness.reference`, and returns an error measure
(a non-negative float). So the measure is the C code's own error, not the rounding of its
inputs.

Error measures (all dimensionless):

- quaternions, DCMs, unit vectors: the largest absolute component difference;
- rotation vectors (``log``): largest component difference / max(1, |u_ref|);
- rates: largest component difference / the largest rate parameter (max|w0|, or
  max(|v|, |zeta|, |psi|) for the spin family, whose w1 is formed as -psi + (v + psi));
- torque: largest component difference / S, ``S = Jmax ζ (ζ + |α| + |v|)``, a bound on
  every component of N (eq 5.43);
- F2: absolute difference / (T S²), since ``F2 <= 3 T S²``.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from pyharness.flight import Binding
from pyharness.reference import natural as rnat
from pyharness.reference import quat as rq
from pyharness.reference import spin as rspin

Vec = Sequence[float] | np.ndarray


def seen(b: Binding, x: Vec | float) -> np.ndarray:
    """The values the C build receives: ``x`` rounded to its gs_real_t, back as float64."""
    return np.asarray(x, dtype=np.float64).astype(b.dtype).astype(np.float64)


def _s(b: Binding, x: float) -> float:
    return float(seen(b, x))


def _maxabs(a: np.ndarray, r: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(r)))) if np.size(a) else 0.0


def _sign_aligned(c: np.ndarray, r: np.ndarray) -> float:
    """Quaternion error up to the q/-q ambiguity (used where the API fixes a sign itself)."""
    return min(_maxabs(c, r), _maxabs(c, -r))


# -- quaternion algebra -------------------------------------------------------------------
def quat_mul(b: Binding, p: Vec, q: Vec) -> float:
    p, q = seen(b, p), seen(b, q)
    return _maxabs(b.quat_mul(p, q), rq.mul(p, q))


def quat_conj(b: Binding, q: Vec) -> float:
    q = seen(b, q)
    return _maxabs(b.quat_conj(q), rq.conj(q))


def quat_normalize(b: Binding, q: Vec) -> float:
    q = seen(b, q)
    # q/|q| is scale-invariant: pre-scaling by max|q_i| keeps the reference's plain
    # sqrt(q.q) out of under/overflow for the 1e-300 .. 1e300 inputs this is tested with
    return _maxabs(b.quat_normalize(q), rq.normalize(q / np.max(np.abs(q))))


def quat_exp(b: Binding, v: Vec) -> float:
    v = seen(b, v)
    return _maxabs(b.quat_exp(v), rq.exp(v))


def quat_log(b: Binding, q: Vec, branch: int) -> float:
    q = seen(b, q)
    r = rq.log(q, branch)
    return _maxabs(b.quat_log(q, branch), r) / max(1.0, float(np.linalg.norm(r)))


def quat_rotate(b: Binding, q: Vec, v: Vec) -> float:
    q, v = seen(b, q), seen(b, v)
    r = rq.rotate(q, v)
    return _maxabs(b.quat_rotate(q, v), r) / max(1.0, float(np.linalg.norm(v)))


def quat_to_dcm(b: Binding, q: Vec) -> float:
    q = seen(b, q)
    return _maxabs(b.quat_to_dcm(q), rq.to_dcm(rq.normalize(q)))


def quat_error(b: Binding, q_d: Vec, q: Vec) -> float:
    """C returns the short-way sign (q_e0 >= 0); the reference the raw product."""
    q_d, q = seen(b, q_d), seen(b, q)
    c = b.quat_error(q_d, q)
    r = rq.error(rq.normalize(q_d), rq.normalize(q))
    if c[0] < 0.0:
        raise AssertionError(f"gs_quat_error returned q_e0 = {c[0]} < 0")
    return _sign_aligned(c, r)


def quat_angle(b: Binding, p: Vec, q: Vec) -> float:
    p, q = seen(b, p), seen(b, q)
    return abs(b.quat_angle(p, q) - float(rq.angle_between(rq.normalize(p), rq.normalize(q))))


def quat_from_cone_clock(b: Binding, cone: float, clock: float) -> float:
    cone, clock = _s(b, cone), _s(b, clock)
    return _maxabs(b.quat_from_cone_clock(cone, clock), rq.from_cone_clock(cone, clock))


# -- references -------------------------------------------------------------------------
def natural_phase_rate(J1: float, Js: float, w0: Vec) -> float:
    """Largest angular rate among the phases the C code evaluates, max(|a|, |b|) [rad/s]."""
    c, w2, w3 = (float(x) for x in w0)
    a = np.array([J1 * c / Js, w2, w3])
    return max(float(np.linalg.norm(a)), abs(c * (Js - J1) / Js))


def spin_phase_rate(v: float, zeta: float, psi: float) -> float:
    return max(float(np.hypot(psi, zeta)), abs(v + psi))


def natural(b: Binding, J1: float, Js: float, w0: Vec, q_i: Vec, t: Vec) -> tuple[float, float]:
    """(quaternion error, relative rate error) of gs_natural_eval at the times t."""
    J1, Js, w0, q_i, t = _s(b, J1), _s(b, Js), seen(b, w0), seen(b, q_i), seen(b, t)
    qc, wc = b.natural(J1, Js, w0, q_i).eval(t)
    qr, wr = rnat.natural_motion(J1, Js, w0, t, rq.normalize(q_i))
    return _maxabs(qc, qr), _maxabs(wc, wr) / max(1e-300, float(np.max(np.abs(w0))))


def spin(b: Binding, v: float, zeta: float, psi: float, beta: float, q_i: Vec, t: Vec) -> tuple[float, float]:
    """(quaternion error, relative rate error) of gs_spin_eval at the times t."""
    v, zeta, psi, beta = (_s(b, x) for x in (v, zeta, psi, beta))
    q_i, t = seen(b, q_i), seen(b, t)
    qc, wc = b.spin(v, zeta, psi, beta, q_i).eval(t)
    qr, wr = rspin.spin_repoint(v, zeta, psi, beta, t, rq.normalize(q_i))
    # w1 is formed as a1 + b = -psi + (v + psi), so its error scales with |psi| too
    return _maxabs(qc, qr), _maxabs(wc, wr) / max(1e-300, abs(v), abs(zeta), abs(psi))


def pure_spin(b: Binding, w: Vec, q0: Vec, t: float) -> float:
    w, q0, t = seen(b, w), seen(b, q0), _s(b, t)
    return _maxabs(b.purespin_eval(w, q0, t), rspin.pure_spin(w, t, rq.normalize(q0)))


def torque_scale(J: Vec, v: float, zeta: float, psi: float) -> float:
    return float(np.max(J)) * abs(zeta) * (abs(zeta) + abs(v + psi) + abs(v))


def torque(b: Binding, J: Vec, v: float, zeta: float, psi: float, beta: float, t: Vec) -> float:
    """Largest |N_C - N_ref| over the times t, divided by the torque scale S."""
    J, t = seen(b, J), seen(b, t)
    v, zeta, psi, beta = (_s(b, x) for x in (v, zeta, psi, beta))
    ref = b.spin(v, zeta, psi, beta)
    nc = np.array([ref.torque(J, float(tk)) for tk in np.atleast_1d(t)])
    nr = rspin.spin_torque(J, v, zeta, psi, beta, np.atleast_1d(t))
    s = torque_scale(J, v, zeta, psi)
    return _maxabs(nc, nr) / s if s > 0.0 else _maxabs(nc, nr)


def f2(b: Binding, J: Vec, v: float, zeta: float, psi: float, beta: float, T: float) -> float:
    """|F2_C - F2_ref| / (T S²)."""
    J = seen(b, J)
    v, zeta, psi, beta, T = (_s(b, x) for x in (v, zeta, psi, beta, T))
    c = b.spin(v, zeta, psi, beta).f2(J, T)
    r = rspin.F2(J, v, zeta, psi, beta, T)
    s = T * torque_scale(J, v, zeta, psi) ** 2
    return abs(c - r) / s if s > 0.0 else abs(c - r)


def spin_from_natural(b: Binding, J1: float, Js: float, w0: Vec, q_i: Vec) -> float:
    """Largest error of (v, zeta, psi) relative to max|w0|, beta wrapped to (-pi, pi], and q_i."""
    J1, Js, w0, q_i = _s(b, J1), _s(b, Js), seen(b, w0), seen(b, q_i)
    c = b.spin_from_natural(J1, Js, w0, q_i)
    v, zeta, psi, beta = rspin.natural_to_spin(J1, Js, w0)
    scale = max(1e-300, float(np.max(np.abs(w0))))
    e_rates = max(abs(c["v"] - v), abs(c["zeta"] - zeta), abs(c["psi"] - psi)) / scale
    d = (c["beta"] - beta + np.pi) % (2.0 * np.pi) - np.pi
    return max(e_rates, abs(float(d)), _maxabs(c["q_i"], rq.normalize(q_i)))


def recurrence_drift(b: Binding, kind: str, params: dict, t0: float, dt: float, n: int) -> dict[str, float]:
    """Batch recurrence (gs_*_sample_grid) against direct evaluation on the same grid.

    ``kind`` is "natural" (params J1, Js, w0, q_i) or "spin" (v, zeta, psi, beta, q_i).
    Returns the largest quaternion-component differences: ``vs_direct`` (against the C
    build's own gs_*_eval at the grid times), ``vs_reference`` (against the double
    reference at the same times) and ``direct_vs_reference`` (for scale), plus the rate
    difference ``w_vs_direct`` relative to the largest rate.
    """
    p = {k: (seen(b, v) if np.ndim(v) else _s(b, v)) for k, v in params.items()}
    t0, dt = _s(b, t0), _s(b, dt)
    ref = b.natural(**p) if kind == "natural" else b.spin(**p)
    qg, wg = ref.sample_grid(t0, dt, n)
    # the grid times exactly as the C code forms them: t0 + (gs_real_t)k * dt in gs_real_t
    k = np.arange(n).astype(b.dtype)
    tk = (b.dtype.type(t0) + k * b.dtype.type(dt)).astype(np.float64)
    qd, wd = ref.eval(tk)
    if kind == "natural":
        qr, _ = rnat.natural_motion(p["J1"], p["Js"], p["w0"], tk, rq.normalize(p["q_i"]))
        wscale = float(np.max(np.abs(p["w0"])))
    else:
        qr, _ = rspin.spin_repoint(p["v"], p["zeta"], p["psi"], p["beta"], tk, rq.normalize(p["q_i"]))
        wscale = max(abs(p["v"]), abs(p["zeta"]), abs(p["psi"]))
    return {
        "vs_direct": _maxabs(qg, qd),
        "vs_reference": _maxabs(qg, qr),
        "direct_vs_reference": _maxabs(qd, qr),
        "w_vs_direct": _maxabs(wg, wd) / max(1e-300, wscale),
    }
