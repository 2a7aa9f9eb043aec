"""The numerical least-torque optimum (pyharness.optimum): it re-integrates to the target,
keeps the actuator limits and has the structure of docs/derivations.md §11. A 60 s NM-A-like
slew on a coarse mesh keeps this to seconds; `geoslew optimum NM-A` runs the full-size
problem."""

from __future__ import annotations

import json

import numpy as np

from pyharness import optimum as opt


def test_optimum_reintegrates_to_target_within_limits():
    m = opt.Manoeuvre((0.0109, 0.05, 0.05), (1.0, 0.0, 0.0, 0.0), (0.5, 0.5, 0.5, 0.5), 60.0, 1e-3, 1e-2, "NM-A@60")
    r = opt.solve(m, "body", starts=1, end_step_s=0.1, mid_step_s=3.0, refine_passes=0)
    assert r.status == "ok", r.ipopt
    # verified by solve_ivp on the continuous control, not on the discretisation
    assert r.final_angle_error_rad <= 1e-6 and r.final_rate_rad_s <= 1e-6
    assert r.max_torque_Nm <= m.u_max_Nm * (1.0 + 1e-6)
    assert r.max_torque_rate_Nm_s <= m.du_max_Nm_s * (1.0 + 1e-6)
    # a burn at each end of at most a few seconds, torque-free in between
    assert r.coast_fraction > 0.85
    assert 0.0 < r.burn_s[0] < 5.0 and 0.0 < r.burn_s[1] < 5.0
    # the burns give and take back the momentum of the coast: IN >= 2 |J w| on the coast
    mid = len(r.w_rad_s) // 2
    h_coast = float((np.array([0.0109, 0.05, 0.05]) * r.w_rad_s[mid]) @ (np.array([0.0109, 0.05, 0.05]) * r.w_rad_s[mid])) ** 0.5
    assert r.in_nms >= 2.0 * h_coast * (1.0 - 1e-6)
    assert r.in_nms <= 2.0 * h_coast * 1.05
    assert r.primer["test"] == "ipopt_kkt" and r.primer["inf_du"] < 1e-6
    # the CLI's JSON of this result follows its shipped schema
    from pyharness.commands.optimum import to_json
    from tests._schemas import validate

    doc = json.loads(json.dumps({"command": "optimum", "schema_version": 1, **to_json(r)}, default=float))
    validate(doc)


def test_optimum_cli_refuses_bad_input_in_one_line(capsys):
    from pyharness import cli

    assert cli.main(["optimum", "--vehicle", "nanosat_A", "--q0", "1", "0", "0", "0", "--T", "60"]) == 2
    assert "needs --vehicle, --q0, --qf and --T" in capsys.readouterr().err
    assert cli.main(["optimum", "NM-A", "--starts", "0"]) == 2
    assert cli.main(["optimum", "NM-Z"]) == 2
