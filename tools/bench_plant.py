"""Simulation speed of the full-environment closed loop (issue 11): real-time factor of one
worker (one process), Python plant model against the compiled twin (pyharness/csim), same
manoeuvres in the same run. A benchmark figure, not a test."""

from __future__ import annotations

import json
import time

import numpy as np

from pyharness import closed_loop as cl
from pyharness import plant
from pyharness.dispersions import random_manoeuvre


def main() -> int:
    rng = np.random.default_rng(7)
    mans = [random_manoeuvre(rng) for _ in range(4)]
    orig = plant.simulate
    out = {}
    for compiled in (False, True):
        cl.simulate = lambda *a, _c=compiled, **k: orig(*a, compiled=_c, **k)
        sim = wall = cpu = 0.0
        for ctrl in ("natural", "qf"):
            for q0, qf, T in mans:
                t, c = time.perf_counter(), time.process_time()
                cl.run(cl.custom("nanosat_A", q0, qf, T), ctrl, keep_record=False)
                wall += time.perf_counter() - t
                cpu += time.process_time() - c
                sim += T
        # wall: on this shared machine other jobs take the core too; cpu: this process's own
        # CPU time, the real-time factor of one worker that has its core
        out["compiled" if compiled else "python"] = {"simulated_s": sim, "wall_s": wall, "cpu_s": cpu,
                                                     "realtime_factor_wall": sim / wall,
                                                     "realtime_factor_cpu": sim / cpu}
    cl.simulate = orig
    out["speedup_cpu"] = out["compiled"]["realtime_factor_cpu"] / out["python"]["realtime_factor_cpu"]
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
