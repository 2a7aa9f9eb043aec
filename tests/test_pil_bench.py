"""`geoslew bench --json` shape and consistency (a reduced manoeuvre set: the figures
themselves are benchmark output, not test thresholds)."""

from __future__ import annotations

import json

from pyharness import cli, pil
from pyharness.commands.bench import KERNELS, PLANNING_MODES, SPIN_END_MODES
from tests._pil_common import require


def test_bench_json(capsys):
    for core in pil.CORES:
        require(core)
    assert cli.main(["bench", "--json", "--n", "2", "--while-planning", "NM-A", "--sr-cases", "SR-F/2"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["while_planning_cases"] == ["NM-A"]
    for core in pil.CORES:
        wp = out["flight_step_while_planning"][core.replace("-", "_")]
        # NM-A plans the axisymmetric family; the spin target is a sail mode (end in a spin)
        assert set(wp) == set(PLANNING_MODES) - {"natural_asym"} - set(SPIN_END_MODES)
        for mode, r in wp.items():
            assert 0 < r["median_instructions"] <= r["instructions"] and r["steps_max"] >= 1, (core, mode)
            assert [c["case"] for c in r["cases"]] == ["NM-A"]
            assert r["cases"][0]["steps"] == r["steps_max"]
        # a plan takes many steps, the closed-form pure spin only its sub-steps
        assert wp["natural"]["steps_max"] > wp["purespin"]["steps_max"]
    assert set(out["kernels"]) == set(KERNELS)
    for k in KERNELS:
        m3, m4 = out["kernels"][k]["cortex_m3"], out["kernels"][k]["cortex_m4f"]
        for r in (m3, m4):
            assert set(r) == {"instructions", "cycles_est"}
            assert 0 < r["instructions"] <= r["cycles_est"] < 10 * r["instructions"]
        assert m3["instructions"] > m4["instructions"], k  # soft float costs more
    assert out["kernels"]["sample_natural_recurrence"]["cortex_m4f"]["instructions"] < \
        out["kernels"]["sample_natural_direct"]["cortex_m4f"]["instructions"]
    img = out["image"]
    for key in ("text", "data", "bss", "stack_max"):
        assert isinstance(img[f"{key}_bytes"], int) and img[f"{key}_bytes"] >= 0
    assert img["text_bytes"] == max(pil.image_sizes(c)["text"] for c in pil.CORES)
    from tests._schemas import validate

    validate(out)  # pyharness/schemas/bench.schema.json
    assert "cycle" in out["cycle_model"].lower()


def test_bench_rejects_bad_n(capsys):
    assert cli.main(["bench", "--n", "0"]) == 2
    assert cli.main(["bench", "--while-planning", "NM-Z"]) == 2


def test_binding_for_targets():
    from pyharness.flight import FLOAT

    assert pil.binding_for("host") is FLOAT
    b = pil.binding_for("cortex-m4f")
    assert isinstance(b, pil.PilBinding) and b.target.core == "cortex-m4f"
