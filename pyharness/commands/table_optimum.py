"""`geoslew table optimum`: NM-A..E, rest to rest in 120 s, disturbance-free: the thesis's
natural-motion IN, our flown controllers and the numerical optimum (pyharness.optimum), each
as IN and as a ratio to the optimum, in both accountings (body torque, the thesis's IN; motor
torque of zero-momentum wheels).

Every column is flown by the C flight module: the eigen-axis column is the `--controller eigen` run (issue 12 item 2,
include/geoslew/eigen.h); the optimal execution of natural motion (issue 12 item 1:
`closed_loop.run(replace(scenario, execution="optimal"), ...)`) has its IN and its ratio to the optimum
("optimal_execution/opt", the last column).
The ten optimum solves take several minutes each on a loaded two-core machine.
"""

from __future__ import annotations

from dataclasses import replace

from pathlib import Path

from tqdm import tqdm

from pyharness import closed_loop as cl
from pyharness.cases import load_cases

CASES = ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"]
HEADER = ["case", "accounting", "thesis_NM", "natural_tau", "optimal_execution", "eigen_axis", "QF", "optimum",
          "natural_tau/opt", "QF/opt", "thesis_NM/opt", "optimum_check", "eigen_axis/opt", "optimal_execution/opt"]


def build(progress: bool = True, cases: list[str] | None = None) -> tuple[str, list[str], list[list], list]:
    from pyharness import optimum as opt

    cases = cases or CASES
    thesis = load_cases()["natural_motion"]["cases"]
    rows: list[list] = []
    optima = []
    jobs = [(n, acc) for n in cases for acc in ("body", "motor")]
    flown: dict = {}
    for n, acc in tqdm(jobs, desc="table optimum", disable=not progress, leave=False):
        if n not in flown:
            sc = cl.scenario(n)
            flown[n] = {c: cl.run(sc, c, environment="ideal", keep_record=False) for c in ("natural", "qf", "eigen")}
            flown[n]["natural_optimal"] = cl.run(replace(sc, execution="optimal"), "natural", environment="ideal",
                                                 keep_record=False)
        o = opt.solve(opt.manoeuvre_for_case(n), acc, starts=1)
        optima.append(o)
        key = "accumulated_torque_Nms" if acc == "body" else "accumulated_motor_torque_Nms"
        nat, qf = getattr(flown[n]["natural"], key), getattr(flown[n]["qf"], key)
        eig = getattr(flown[n]["eigen"], key)   # issue 12 item 2: the eigen-axis controller
        oex = getattr(flown[n]["natural_optimal"], key)   # issue 12 item 1: the optimal execution
        th = thesis[n]["IN_natural"] if acc == "body" else None
        check = o.primer.get("test", "") + ("" if o.status == "ok" else f" ({o.status})")
        rows.append([n, acc, th, nat, oex, eig, qf, o.in_nms, nat / o.in_nms, qf / o.in_nms,
                     (th / o.in_nms) if th is not None else None, check, eig / o.in_nms, oex / o.in_nms])
    title = ("Least accumulated torque, rest to rest in 120 s, disturbance-free (--env ideal): IN [N m s] and "
             "ratio to the numerical optimum (CasADi/IPOPT, re-integrated; a local optimum)")
    return title, HEADER, rows, optima


def plot(rows: list[list], directory: Path) -> Path:
    """Bar plot of IN / optimum per case and controller, one panel per accounting."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, acc in zip(axes, ("body", "motor")):
        sel = [r for r in rows if r[1] == acc]
        x = np.arange(len(sel))
        series = [("thesis NM", 10), ("natural (tau)", 8), ("QF", 9), ("eigen-axis", 12), ("optimal execution", 13)]
        width = 0.16
        for k, (label, col) in enumerate(series):
            vals = [r[col] if r[col] is not None else np.nan for r in sel]
            ax.bar(x + (k - (len(series) - 1) / 2) * width, vals, width, label=label)
        ax.axhline(1.0, color="k", lw=1, ls="--", label="optimum")
        ax.set_xticks(x, [r[0] for r in sel])
        ax.set_title(f"{acc} torque")
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("IN / optimum")
    axes[0].legend(loc="upper left")
    fig.suptitle("Accumulated torque against the numerical optimum (T = 120 s, no disturbances)")
    fig.tight_layout()
    path = directory / "table_optimum.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
