"""Reports of closed-loop runs: thesis-vs-ours tables (text and CSV) and plots like the
thesis's Figs 4.3-4.8 (body rates, quaternions, control torques, wheel momentum; the switch
to stabilisation at T - tau as a dotted vertical line), PNG through matplotlib's Agg.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Sequence

import numpy as np

from pyharness.closed_loop import Result


def saving_percent(base: float | None, new: float | None) -> float | None:
    if base is None or new is None or base == 0.0:
        return None
    return 100.0 * (base - new) / base


def _fmt(x, spec: str = ".4f") -> str:
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    return format(x, spec)


def format_table(title: str, header: Sequence[str], rows: Sequence[Sequence], specs: Sequence[str] | None = None) -> str:
    specs = specs or [""] * len(header)
    cells = [[_fmt(v, s) if s else _fmt(v) if not isinstance(v, float) else _fmt(v, ".4f")
              for v, s in zip(r, specs)] for r in rows]
    widths = [max(len(h), *(len(c[i]) for c in cells)) if cells else len(h) for i, h in enumerate(header)]
    line = "  ".join(h.rjust(w) for h, w in zip(header, widths))
    out = [title, line, "-" * len(line)]
    out += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    return "\n".join(out)


def write_csv(path: Path, header: Sequence[str], rows: Sequence[Sequence]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if v is None else v for v in r])


def plot_run(result: Result, out_dir: Path | str, prefix: str | None = None) -> list[Path]:
    """Four PNGs for one run (needs result.record): rates, quaternions, torques, wheel momentum."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rec, log = result.record, result.fsw_log
    if rec is None or log is None:
        raise ValueError("run with keep_record=True to plot")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    prefix = prefix or f"{result.scenario.name}_{result.controller}"
    title = (f"{result.scenario.name}, {result.controller}, T = {result.scenario.T_s:g} s, "
             f"IN = {result.accumulated_torque_Nms:.4f} N m s")
    t, tc = rec.t_s, rec.t_s[:-1]
    panels = [
        ("rates", "body rate (rad/s)", t, rec.w_B_rad_s, ["w1", "w2", "w3"], log["w_d"], "w_d"),
        ("quaternions", "quaternion", t, rec.q * np.sign(rec.q @ np.asarray(result.scenario.qf))[:, None],
         ["q0", "q1", "q2", "q3"], log["q_d"] * np.sign(log["q_d"] @ np.asarray(result.scenario.qf))[:, None], "q_d"),
        ("torques", "control torque (N m)", tc, rec.control_torque_Nm, ["N1", "N2", "N3"], None, None),
        ("wheel_momentum", "wheel momentum (N m s)", t, rec.h_w_B_Nms, ["h1", "h2", "h3"], None, None),
    ]
    paths = []
    for key, ylabel, tt, y, names, ref, refname in panels:
        fig, ax = plt.subplots(figsize=(7, 4))
        for i, n in enumerate(names):
            line, = ax.plot(tt, y[:, i], label=n)
            if ref is not None:
                ax.plot(log["t_s"], ref[:, i], ":", color=line.get_color(), linewidth=1,
                        label=f"{refname}{i + (0 if key == 'quaternions' else 1)}")
        if result.switch_time_s is not None:
            ax.axvline(result.switch_time_s, linestyle=":", color="k", linewidth=1.2)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        p = out / f"{prefix}_{key}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    return paths
