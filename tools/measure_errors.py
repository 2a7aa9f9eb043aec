#!/usr/bin/env python3
"""Worst errors of the C flight library against the double reference: the figures source.

    .venv/bin/python tools/measure_errors.py [--n 400] [--seed 1] [--markdown]

Prints, for the float32 flight build and the double build, the worst error found over `n`
seeded random inputs plus the explicit edge cases (w3 = 0, w2 = w3 = 0, c = 0, w = 0,
M = 0, alpha = 0) for every comparison of tests/test_c_vs_reference.py (same measures, from
pyharness.compare), the batch-recurrence drift over 10,000 samples, the float error at
longer phases, and arm-none-eabi-size of the ARM objects when they are built.
The tests assert the bounds; this script only measures.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pyharness import compare as cmp  # noqa: E402
from pyharness.flight import DOUBLE, FLOAT, SOFT  # noqa: E402

PHASE = 30.0
EDGE_W0 = [[0, 0, 0], [0.3, 0, 0], [-0.3, 0, 0], [0.05, -0.02, 0], [0, 0.04, -0.03], [-0.01, -0.004, 0.006]]
EDGE_SPIN = [(0.2, 0, 0, 0.3), (0.2, 0.05, -0.2, 1.0), (0.2, 0, 0.1, 0), (-0.1, 0.05, -0.03, -2.5)]


class Inputs:
    """Seeded random inputs with negative components and zeroed components mixed in."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def quat(self) -> np.ndarray:
        q = self.rng.normal(size=4)
        return q / np.linalg.norm(q)

    def rates(self) -> np.ndarray:
        w = self.rng.uniform(-1, 1, 3) * 10 ** self.rng.uniform(-3, 0)
        w[self.rng.random(3) < 0.15] = 0.0
        return w

    def axisym(self) -> tuple[float, float]:
        J1 = 10 ** self.rng.uniform(-2.5, 0.7)
        return J1, J1 * self.rng.uniform(0.5, 10)

    def principal(self) -> np.ndarray:
        J2, J3 = self.rng.uniform(0.01, 1, 2)
        J1 = self.rng.uniform(max(abs(J2 - J3) * 1.001, 5e-3), (J2 + J3) * 0.999)
        return self.rng.permutation([J1, J2, J3])

    def spin(self) -> tuple[float, float, float, float]:
        v, zeta, psi = self.rates()
        return v, zeta, psi, float(self.rng.uniform(-7, 7))


def _times(rate: float, frac: float = 1.0, phase: float = PHASE, n: int = 16) -> np.ndarray:
    return np.linspace(0.0, frac * (phase / rate if rate > 0 else 1e4), n)


def _spin_rate(v, zeta, psi) -> float:
    return max(float(np.hypot(v, zeta)), cmp.spin_phase_rate(v, zeta, psi))


def measure(b, n: int, seed: int) -> dict[str, float]:
    rnd = Inputs(seed)
    W: dict[str, float] = {}

    def up(key: str, err: float) -> None:
        W[key] = max(W.get(key, 0.0), float(err))

    for _ in range(n):
        p, q = rnd.quat(), rnd.quat()
        up("quat_mul", cmp.quat_mul(b, p, q))
        up("quat_conj", cmp.quat_conj(b, q))
        up("quat_normalize", cmp.quat_normalize(b, rnd.rng.normal(size=4) * 10 ** rnd.rng.uniform(-30, 30)))
        up("quat_exp", cmp.quat_exp(b, rnd.rng.uniform(-10, 10, 3)))
        up("quat_log (rel, branches -64..64)", cmp.quat_log(b, q, int(rnd.rng.integers(-64, 65))))
        up("quat_rotate (rel |v|)", cmp.quat_rotate(b, q, rnd.rng.uniform(-5, 5, 3)))
        up("quat_to_dcm", cmp.quat_to_dcm(b, q))
        up("quat_error", cmp.quat_error(b, p, q))
        up("quat_angle [rad]", cmp.quat_angle(b, p, q))
        up("quat_from_cone_clock", cmp.quat_from_cone_clock(b, rnd.rng.uniform(0, np.pi), rnd.rng.uniform(-6.28, 6.28)))

        (J1, Js), w0 = rnd.axisym(), rnd.rates()
        eq, ew = cmp.natural(b, J1, Js, w0, rnd.quat(), _times(float(np.linalg.norm(w0))))
        up("natural q (|w|t<=30)", eq)
        up("natural w (rel)", ew)
        up("spin_from_natural", cmp.spin_from_natural(b, J1, Js, w0, rnd.quat()))
        v, zeta, psi, beta = rnd.spin()
        t = _times(_spin_rate(v, zeta, psi))
        eq, ew = cmp.spin(b, v, zeta, psi, beta, rnd.quat(), t)
        up("spin q (phases<=30)", eq)
        up("spin w (rel)", ew)
        J = rnd.principal()
        up("torque (rel S)", cmp.torque(b, J, v, zeta, psi, beta, t))
        up("F2 (rel T S^2)", cmp.f2(b, J, v, zeta, psi, beta, float(t[-1]) * rnd.rng.random()))
        w = rnd.rates()
        nw = float(np.linalg.norm(w))
        up("pure spin q (|w|t<=30)", cmp.pure_spin(b, w, rnd.quat(), rnd.rng.random() * min(PHASE / nw if nw else 1e4, 1e4)))

    for w0 in EDGE_W0:  # explicit edge cases
        for J1, Js in ((0.0109, 0.05), (0.1, 0.05), (0.05, 0.05)):
            eq, ew = cmp.natural(b, J1, Js, w0, [0.5, 0.5, -0.5, 0.5], _times(float(np.linalg.norm(w0))))
            up("natural q (|w|t<=30)", eq)
            up("natural w (rel)", ew)
            up("spin_from_natural", cmp.spin_from_natural(b, J1, Js, w0, [0.5, 0.5, -0.5, 0.5]))
    for v, zeta, psi, beta in EDGE_SPIN:
        t = _times(_spin_rate(v, zeta, psi))
        eq, ew = cmp.spin(b, v, zeta, psi, beta, [1, 0, 0, 0], t)
        up("spin q (phases<=30)", eq)
        up("spin w (rel)", ew)
        up("torque (rel S)", cmp.torque(b, [0.03, 0.05, 0.06], v, zeta, psi, beta, t))
        up("F2 (rel T S^2)", cmp.f2(b, [0.03, 0.05, 0.06], v, zeta, psi, beta, float(t[-1])))
    return W


def phase_growth(b, seed: int) -> dict[float, float]:
    """Worst natural-motion q error against the largest phase reached (float degrades)."""
    rnd = Inputs(seed)
    out = {}
    for phase in (30.0, 100.0, 300.0, 1000.0, 2000.0):
        worst = 0.0
        for _ in range(40):
            (J1, Js), w0 = rnd.axisym(), rnd.rates()
            rate = cmp.natural_phase_rate(J1, Js, w0)
            if rate == 0.0:
                continue
            eq, _ = cmp.natural(b, J1, Js, w0, rnd.quat(), _times(rate, phase=phase, n=40))
            worst = max(worst, eq)
        out[phase] = worst
    return out


def drift(b, seed: int, cases: int = 30) -> dict[str, float]:
    rnd = Inputs(seed)
    W: dict[str, float] = {}
    for k in range(cases):
        phase = 10 ** rnd.rng.uniform(0, np.log10(300.0))
        if k % 2 == 0:
            (J1, Js), w0 = rnd.axisym(), rnd.rates()
            rate = cmp.natural_phase_rate(J1, Js, w0)
            if rate == 0.0:
                continue
            d = cmp.recurrence_drift(b, "natural", dict(J1=J1, Js=Js, w0=w0, q_i=rnd.quat()), 0.0,
                                     phase / rate / 10_000, 10_000)
        else:
            v, zeta, psi, beta = rnd.spin()
            rate = cmp.spin_phase_rate(v, zeta, psi)
            if rate == 0.0:
                continue
            d = cmp.recurrence_drift(b, "spin", dict(v=v, zeta=zeta, psi=psi, beta=beta, q_i=rnd.quat()), 0.0,
                                     phase / rate / 10_000, 10_000)
        for key, value in d.items():
            W[key] = max(W.get(key, 0.0), value)
    nma = cmp.recurrence_drift(b, "natural", dict(J1=0.0109, Js=0.05, w0=[0.01, -0.004, 0.006], q_i=[1, 0, 0, 0]),
                               0.0, 0.1, 10_000)
    W["NM-A-like 10 Hz x 1000 s vs_direct"] = nma["vs_direct"]
    return W


def arm_sizes() -> str:
    tool = shutil.which("arm-none-eabi-size")
    libs = [ROOT / "build" / c / "libgeoslew.a" for c in ("cortex-m3", "cortex-m4f")]
    if tool is None or not all(p.exists() for p in libs):
        return "(ARM objects not built: run `make arm`)"
    parts = []
    for lib in libs:
        txt = subprocess.run([tool, str(lib)], capture_output=True, text=True, check=True).stdout
        rows = [r.split() for r in txt.splitlines()[1:] if r.strip()]
        total = sum(int(r[0]) for r in rows)
        parts.append(f"{lib.parent.name}: {total} B text, {sum(int(r[1]) + int(r[2]) for r in rows)} B data+bss\n"
                     + "\n".join(f"  {r[5]:14s} {int(r[0]):6d}" for r in rows))
    return "\n".join(parts)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=400, help="random inputs per comparison (default 400)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    a = ap.parse_args()
    sep = " | " if a.markdown else "  "

    builds = {"float32": FLOAT, "soft": SOFT, "double": DOUBLE}
    head = sep.join([f"{'comparison':34s}"] + [f"{k:>9s}" for k in builds])
    w = {k: measure(b, a.n, a.seed) for k, b in builds.items()}
    print(f"C vs double reference, worst over {a.n} random inputs + edge cases (seed {a.seed});")
    print("soft = float32 with the integer kernels Cortex-M3 runs (GS_SOFT_KERNELS)")
    print(head)
    if a.markdown:
        print("|".join(["---"] * 4))
    for key in w["float32"]:
        print(sep.join([f"{key:34s}"] + [f"{w[k][key]:9.2e}" for k in builds]))
    print("bounds asserted by the tests: float32 and soft 1e-5, double 1e-12")

    print("\nnatural-motion q error against the largest phase reached (float32 / soft)")
    pf, ps = phase_growth(FLOAT, a.seed), phase_growth(SOFT, a.seed)
    for phase, err in pf.items():
        print(f"  phase <= {phase:6.0f} rad: {err:.2e} / {ps[phase]:.2e}")

    d = {k: drift(b, a.seed) for k, b in builds.items()}
    print("\nbatch recurrence (sample_grid) over 10,000 samples, total phase 1..300 rad (max q component diff)")
    print(head.replace("comparison", "          "))
    for key in d["float32"]:
        print(sep.join([f"{key:34s}"] + [f"{d[k][key]:9.2e}" for k in builds]))

    print("\nARM objects (arm-none-eabi-size)")
    print(arm_sizes())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
