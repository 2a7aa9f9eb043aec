"""The flight module's compile-time features (geoslew/config.h: GS_FSW_ASYM, GS_FSW_EIGEN, GS_FSW_OPTIMAL,
GS_FSW_QF_RATE_LIMIT; fsw.h "Compile-time features"): the library built on the host with all OFF, as the
minimal flight image is, stays total. A command that needs a compiled-out feature is refused with
GS_ERR_CONFIG (the eigen-axis controller; a natural command on a planning inertia that is not
axisymmetric about body x), so is a configuration that needs one (w_lim_qf > 0, the saturation-aware
QF to a spin state: gs_fsw_init, instance unchanged), everything else still flies, gs_fsw_t loses the compiled-out
members and gs_sizeof agrees with the consumer's sizeof; a contradicting -D is a #error.
A direct host compile of csrc/ (a few seconds), the configuration rendered by
pyharness/_config_h.py as CMake renders it."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from pyharness._config_h import write_config

ROOT = Path(__file__).resolve().parents[1]

PROBE = r"""
#include <stdio.h>
#include <string.h>
#include "geoslew/build_info.h"
#include "geoslew/fsw.h"

static gs_fsw_cfg_t cfg_for(const float J[3], const float Jp[3])
{
    gs_fsw_cfg_t c;
    memset(&c, 0, sizeof c);
    memcpy(c.J, J, sizeof c.J);
    memcpy(c.J_plan, Jp, sizeof c.J_plan);
    c.dt = 0.1f; c.k_w_qf = 0.2095f; c.k_q_qf = 0.0222f; c.k_w_track = 1.81f; c.k_q_track = 0.83f;
    c.u_max = 1e-3f; c.du_max = 1e-2f; c.h_max = 7e-3f; c.w_max = 0.2f; c.tau = 20.0f;
    c.spinup_frac = 0.5f; c.max_missed = 5u; c.plan_budget = 4096u;
    return c;
}

static gs_fsw_cmd_t cmd_for(int32_t controller)
{
    gs_fsw_cmd_t m;
    memset(&m, 0, sizeof m);
    m.controller = controller; m.end = 0; m.target = 0;
    m.q_f[0] = 0.9238795f; m.q_f[3] = 0.3826834f;   /* 45 deg about z */
    m.T = 120.0f; m.spin_v = 5.236e-3f; m.plan_reserve = 2.0f; m.axis[0] = 1.0f;
    return m;
}

int main(void)
{
    static const float JA[3] = {0.0109f, 0.05f, 0.05f}, JB[3] = {0.0109f, 0.0504f, 0.0506f}, Z[3] = {0};
    static gs_fsw_t f, g;
    gs_fsw_cfg_t c;
    gs_fsw_in_t in;
    gs_fsw_out_t out;
    gs_fsw_cmd_t m;
    uint32_t n = 0u, k;
    int st;

    /* asymmetric body */
    c = cfg_for(JB, Z);
    printf("init_asym %d\n", (int)gs_fsw_init(&f, &c));
    m = cmd_for(GS_FSW_CTRL_NATURAL);
    printf("natural_asym %d pending %d\n", (int)gs_fsw_command(&f, &m), (int)f.cmd_pending);
    m = cmd_for(GS_FSW_CTRL_EIGEN);
    printf("eigen_asym %d pending %d\n", (int)gs_fsw_command(&f, &m), (int)f.cmd_pending);
    m = cmd_for(GS_FSW_CTRL_SPIN);
    printf("spin_asym %d\n", (int)gs_fsw_command(&f, &m));
    m = cmd_for(GS_FSW_CTRL_QF);
    printf("qf_asym %d\n", (int)gs_fsw_command(&f, &m));
    /* the saturation-aware QF to a spin state (w_lim_qf > 0) refused by gs_fsw_init, instance
     * unchanged; w_lim_qf = 0 (the linear law) accepted, and QF to a spin state latched */
    memcpy(&g, &f, sizeof g);
    c.w_lim_qf = 1.0e-3f;
    st = (int)gs_fsw_init(&f, &c);
    printf("init_wlim %d unchanged %d\n", st, memcmp(&g, &f, sizeof g) == 0 ? 1 : 0);
    c.w_lim_qf = -1.0e-3f;
    printf("init_wlim_neg %d\n", (int)gs_fsw_init(&f, &c));
    c.w_lim_qf = 0.0f;
    printf("init_wlim0 %d\n", (int)gs_fsw_init(&f, &c));
    m = cmd_for(GS_FSW_CTRL_QF);
    m.end = GS_FSW_END_SPIN;
    printf("qf_spin %d\n", (int)gs_fsw_command(&f, &m));
    /* axisymmetric gain inertia, asymmetric planning inertia: the planning inertia decides */
    c = cfg_for(JA, JB);
    gs_fsw_init(&f, &c);
    m = cmd_for(GS_FSW_CTRL_NATURAL);
    printf("natural_jplan_asym %d\n", (int)gs_fsw_command(&f, &m));

    /* axisymmetric body: the natural controller plans and tracks */
    c = cfg_for(JA, Z);
    gs_fsw_init(&f, &c);
    m = cmd_for(GS_FSW_CTRL_EIGEN);
    printf("eigen_axi %d\n", (int)gs_fsw_command(&f, &m));
    m = cmd_for(GS_FSW_CTRL_NATURAL);
    m.execution = GS_FSW_EXEC_OPTIMAL;
    printf("optimal_axi %d pending %d\n", (int)gs_fsw_command(&f, &m), (int)f.cmd_pending);
    m = cmd_for(GS_FSW_CTRL_NATURAL);
    printf("natural_axi %d\n", (int)gs_fsw_command(&f, &m));
    memset(&in, 0, sizeof in);
    in.q[0] = 1.0f; in.q_oi[0] = 1.0f;
    st = 0;
    for (k = 0u; k < 40u; ++k) {
        in.t_ms = 100u * k;
        st |= (int)gs_fsw_step(&f, &in, &out);
    }
    printf("track %d phase %d fallback %d plan_status %d\n", st, (int)out.phase, (int)out.fallback, (int)out.plan_status);

    st = (int)gs_sizeof(GS_SIZEOF_FSW, &n);
    printf("sizeof %d %u %u\n", st, (unsigned)n, (unsigned)sizeof(gs_fsw_t));
    printf("config %d %d %d %d\n", (int)GS_FSW_ASYM, (int)GS_FSW_EIGEN, (int)GS_FSW_OPTIMAL,
           (int)GS_FSW_QF_RATE_LIMIT);
    return 0;
}
"""


@pytest.fixture(scope="module")
def features_off(tmp_path_factory):
    """The library and the probe compiled with GS_FSW_ASYM, GS_FSW_EIGEN, GS_FSW_OPTIMAL and
    GS_FSW_QF_RATE_LIMIT off; its output."""
    tmp = tmp_path_factory.mktemp("fsw_features")
    inc = tmp / "include"
    write_config(inc, real_double=False, fixed_kernels=False, fsw_asym=False, fsw_eigen=False, fsw_optimal=False,
                 fsw_qf_rate_limit=False)
    (tmp / "probe.c").write_text(PROBE)
    exe = tmp / "probe"
    warn = ["-Wall", "-Wextra", "-Wconversion", "-Wdouble-promotion", "-Wshadow", "-Wstrict-prototypes", "-Werror"]
    subprocess.run(["cc", "-std=c11", "-O1", *warn, f"-I{inc}", f"-I{ROOT / 'include'}", f"-I{ROOT / 'csrc'}",
                    str(tmp / "probe.c"), *sorted(str(p) for p in (ROOT / "csrc").glob("*.c")), "-lm", "-o", str(exe)],
                   check=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    return {line.split()[0]: line.split()[1:] for line in out.strip().split("\n")}, inc


def test_compiled_out_features_are_refused_with_gs_err_config(features_off):
    from pyharness.flight import FLOAT

    r, _ = features_off
    ok, config = 0, int(FLOAT.lib.GS_ERR_CONFIG)
    assert r["config"] == ["0", "0", "0", "0"]
    assert int(r["init_asym"][0]) == ok
    # refused at command time, nothing latched (on error the instance is unchanged)
    assert r["natural_asym"] == [str(config), "pending", "0"]
    assert r["eigen_asym"] == [str(config), "pending", "0"]
    assert int(r["natural_jplan_asym"][0]) == config
    assert int(r["eigen_axi"][0]) == config
    assert r["optimal_axi"] == [str(config), "pending", "0"]
    # the saturation-aware QF to a spin state: refused at init (instance unchanged), a negative
    # bound still out of range, the linear law (w_lim_qf = 0) accepted and QF to a spin flies
    assert r["init_wlim"] == [str(config), "unchanged", "1"]
    assert int(r["init_wlim_neg"][0]) == int(FLOAT.lib.GS_ERR_RANGE)
    assert int(r["init_wlim0"][0]) == ok and int(r["qf_spin"][0]) == ok
    # what the minimal build flies: spin and QF on any body, natural motion on an axisymmetric one
    assert int(r["spin_asym"][0]) == ok and int(r["qf_asym"][0]) == ok
    assert int(r["natural_axi"][0]) == ok
    step_or, _, phase, _, fallback, _, plan_status = r["track"]
    assert int(step_or) == ok and int(phase) == int(FLOAT.lib.GS_FSW_PHASE_TRACK)
    assert int(fallback) == int(FLOAT.lib.GS_FSW_FALLBACK_NONE) and int(plan_status) == ok


def test_compiled_out_members_shrink_gs_fsw_t_and_gs_sizeof_agrees(features_off):
    from pyharness.flight import FLOAT

    r, _ = features_off
    st, lib_n, consumer_n = (int(x) for x in r["sizeof"])
    assert st == 0 and lib_n == consumer_n
    full = int(FLOAT.ffi.sizeof("gs_fsw_t"))
    # without the asymmetric planner and reference and the eigen-axis profile
    assert consumer_n < full - int(FLOAT.ffi.sizeof("gs_eigen_t"))


@pytest.mark.parametrize("define", ["-DGS_FSW_ASYM", "-DGS_FSW_EIGEN=1", "-DGS_FSW_OPTIMAL", "-DGS_FSW_QF_RATE_LIMIT"])
def test_a_contradicting_define_is_an_error(features_off, tmp_path, define):
    _, inc = features_off
    src = tmp_path / "x.c"
    src.write_text('#include "geoslew/fsw.h"\nint gs_x(void);\nint gs_x(void) { return 0; }\n')
    run = subprocess.run(["cc", "-std=c11", "-c", define, f"-I{inc}", f"-I{ROOT / 'include'}", str(src), "-o",
                          str(tmp_path / "x.o")], capture_output=True, text=True)
    assert run.returncode != 0 and "contradicts this geoslew's build" in run.stderr
    agree = subprocess.run(["cc", "-std=c11", "-c", define.replace("=1", "") + "=0", f"-I{inc}", f"-I{ROOT / 'include'}",
                            str(src), "-o", str(tmp_path / "x.o")], capture_output=True, text=True)
    assert agree.returncode == 0, agree.stderr
