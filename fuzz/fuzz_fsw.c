/* fsw.h: gs_fsw_init on a fuzzed configuration (a nominal one with fuzzed fields, or all
 * fuzzed), then fuzzed sequences of commands, resets and control steps. Measurements come
 * either from the fuzzer (any bits, stamps anywhere) or from a small rigid-body plant that
 * the torques drive (so that the manoeuvres plan, track, hold and spin). Invariants:
 *  - every status known; out->status is the returned status; init / command leave *fsw
 *    byte-for-byte unchanged on error; a step on a never-initialised instance is
 *    GS_ERR_NOT_INIT with the zero output;
 *  - every step: torque finite, |torque_i| <= u_max, |torque_i - previous_i| <= du_max dt
 *    (dt the accepted gap, or the configured period on the first step and on faults; 4 ulp
 *    allowance); dipole finite within dipole_max; q_d unit, w_d finite, angle_err in
 *    [0, pi], w_err >= 0, t_man >= 0; phase, fallback, plan_status in range; in the QF and
 *    SPIN phases (inertial frame, no fallback) w_d = [v, 0, 0] with 0 <= v <= GS_RATE_MAX (QF at rest, QF to
 *    a spin state, docs/derivations.md §18, and the spin end), in the QF phase with w_lim_qf > 0 a
 *    transverse part of at most w_lim_qf (saturation-aware QF to a spin state, §22);
 *  - a non-OK step gives the safe output: zero dipole, torque moved towards zero;
 *  - a GS_OK step only on a gap the timing rule accepts;
 *  - planning out of the control step: one step spends at most the configured budget
 *    (cfg.plan_budget, or GS_FSW_PLAN_BUDGET_DEFAULT) + GS_PLAN_STEP_UNITS_MAX - 1 units, a
 *    plan never more than its GS_PLAN_CAP_*; the stage is a gs_plan_stage_t.
 * Time: each step (planning included) within the campaign's -timeout. */
#include "fuzz_common.h"

#include "geoslew/fsw.h"

typedef struct {
    double q[4], w[3];
} plant_t;

static gs_real_t *cfg_field(gs_fsw_cfg_t *c, unsigned i)
{
    gs_real_t *const f[] = {
        &c->J[0], &c->J[1], &c->J[2], &c->J_plan[0], &c->J_plan[1], &c->J_plan[2], &c->dt,
        &c->k_w_qf, &c->k_q_qf, &c->k_w_track, &c->k_q_track, &c->u_max, &c->du_max, &c->h_max,
        &c->w_max, &c->tau, &c->spinup_frac, &c->track_err_max, &c->coast_off, &c->coast_on,
        &c->k_desat, &c->dipole_max, &c->h_wd[0], &c->h_wd[1], &c->h_wd[2],
        &c->w_lim_qf,   /* saturation-aware quaternion feedback (docs/derivations.md §22) */
    };
    return f[i % (sizeof f / sizeof f[0])];
}

static void read_cfg(fz_t *f, gs_fsw_cfg_t *c)
{
    const uint8_t mode = fz_u8(f);
    unsigned i, n;
    memset(c, 0, sizeof *c);
    c->J[0] = GS_R(0.0109); c->J[1] = GS_R(0.05); c->J[2] = GS_R(0.05);
    c->dt = GS_R(0.1);
    c->k_w_qf = GS_R(0.2); c->k_q_qf = GS_R(0.03);
    c->k_w_track = GS_R(1.0); c->k_q_track = GS_R(0.8);
    c->u_max = GS_R(1.0e-3); c->du_max = GS_R(1.0e-2); c->h_max = GS_R(7.0e-3);
    c->w_max = GS_R(0.05); c->tau = GS_R(5.0); c->spinup_frac = GS_R(0.5);
    c->track_err_max = GS_R(0.3);
    c->dipole_max = GS_R(0.2);
    c->max_missed = 5u;
    c->orbital_frame = (mode & 1u) ? 1 : 0;
    if (mode & 2u) { c->k_desat = GS_R(0.01); }
    if (mode & 4u) { c->coast_off = GS_R(1.0e-4); c->coast_on = GS_R(2.0e-4); }
    if (mode & 8u) { c->J[0] = GS_R(0.05); c->J[1] = GS_R(0.05); c->J[2] = GS_R(0.0109); }
    if (mode >= 0xF0u) {
        for (i = 0; i < 26u; ++i) { *cfg_field(c, i) = fz_real(f); }
        c->max_missed = fz_u32(f);
        c->orbital_frame = fz_i32(f);
        c->plan_budget = fz_u32(f);
        c->ff_ref = fz_i32(f);   /* the spin reference's torque fed forward in TRACK (§23) */
        return;
    }
    n = (mode >> 4) & 7u;          /* up to 7 fuzzed fields */
    for (i = 0; i < n; ++i) {
        const uint8_t k = fz_u8(f);
        *cfg_field(c, k) = fz_real(f);
    }
    if (mode & 0x80u) { c->max_missed = fz_u8(f); }
    {
        const uint8_t b = fz_u8(f);
        c->plan_budget = (b < 0x80u) ? 0u : ((b < 0xF0u) ? (uint32_t)(b - 0x7Fu) * 8u : fz_u32(f));
        c->ff_ref = (int32_t)(b & 1u);   /* the spin reference's torque fed forward in TRACK (§23) */
    }
}

static void read_cmd(fz_t *f, gs_fsw_cmd_t *c)
{
    const uint8_t m = fz_u8(f);
    c->controller = (m & 0x80u) ? fz_i32(f) : (int32_t)(m % 6u);   /* 4: GS_FSW_CTRL_SPINTARGET, 5: GS_FSW_CTRL_EIGEN */
    c->end = (m & 0x40u) ? (int32_t)((m >> 2) % 3u) : 0;
    c->execution = (m & 0x20u) ? (int32_t)((m >> 4) % 3u) : 0;   /* issue 12: 0 tau, 1 optimal, 2 unknown */
    fz_quat(f, c->q_f);
    c->T = (fz_u8(f) & 1u) ? fz_real(f) : (gs_real_t)(6.0 + (double)fz_u16(f) * (60.0 / 65535.0));
    c->spin_v = (fz_u8(f) & 1u) ? fz_real(f) : (gs_real_t)((double)(1 + fz_u8(f)) * 2e-3);
    {
        const uint8_t t = fz_u8(f);
        c->target = (t < 0xC0u) ? 0 : ((t < 0xF8u) ? 1 : fz_i32(f));
        fz_reals(f, c->axis, 3);
        c->plan_reserve = (t & 1u) ? fz_real(f) : (gs_real_t)((double)c->T * (double)fz_u8(f) / 512.0);
    }
}

static void plant_step(plant_t *p, const gs_fsw_cfg_t *c, const gs_real_t u[3], double dt)
{
    double v[3], n, s, e[4], r[4];
    int i;
    for (i = 0; i < 3; ++i) { v[i] = p->w[i] * dt; }
    n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    s = (n > 1e-12) ? sin(0.5 * n) / n : 0.5;
    e[0] = cos(0.5 * n); e[1] = s * v[0]; e[2] = s * v[1]; e[3] = s * v[2];
    r[0] = p->q[0] * e[0] - p->q[1] * e[1] - p->q[2] * e[2] - p->q[3] * e[3];
    r[1] = p->q[0] * e[1] + p->q[1] * e[0] + p->q[2] * e[3] - p->q[3] * e[2];
    r[2] = p->q[0] * e[2] - p->q[1] * e[3] + p->q[2] * e[0] + p->q[3] * e[1];
    r[3] = p->q[0] * e[3] + p->q[1] * e[2] - p->q[2] * e[1] + p->q[3] * e[0];
    n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (i = 0; i < 4; ++i) { p->q[i] = r[i] / n; }
    for (i = 0; i < 3; ++i) {
        const double J = (fz_finite(c->J[i]) && c->J[i] > 0) ? (double)c->J[i] : 1.0;
        p->w[i] = fmax(-5.0, fmin(5.0, p->w[i] + (double)u[i] / J * dt));
    }
}

static int known_cap(uint32_t c)
{
    return c == 0u || c == GS_PLAN_CAP_NATURAL || c == GS_PLAN_CAP_SPIN || c == GS_PLAN_CAP_FAMILY || c == GS_PLAN_CAP_VFREE ||
           c == GS_PLAN_ASYM_CAP * GS_PLAN_ASYM_UNIT_STAGES * GS_PLAN_ASYM_STAGE_UNITS + GS_PLAN_ASYM_SEEDS * GS_PLAN_CAP_NATURAL;   /* asymmetric natural family (issue 13) */
}

/* planning work: within the plan's cap, and at most the per-cycle budget (+ the largest
 * action) spent by one step */
static void check_plan_work(const gs_fsw_cfg_t *c, const gs_fsw_out_t *o, uint32_t prev_work)
{
    const uint32_t budget = (c->plan_budget == 0u) ? GS_FSW_PLAN_BUDGET_DEFAULT : c->plan_budget;
    const uint32_t spent = (o->plan_work >= prev_work) ? o->plan_work - prev_work : o->plan_work;
    FZ_CHECK(known_cap(o->plan_cap), "plan_cap %u", (unsigned)o->plan_cap);
    FZ_CHECK(o->plan_cap == 0u || o->plan_work <= o->plan_cap + GS_PLAN_STEP_UNITS_MAX - 1u, "plan_work %u beyond cap %u",
             (unsigned)o->plan_work, (unsigned)o->plan_cap);
    FZ_CHECK(spent <= budget + GS_PLAN_STEP_UNITS_MAX - 1u, "one step spent %u planning units (budget %u)", (unsigned)spent, (unsigned)budget);
    FZ_CHECK(o->plan_stage >= 0 && o->plan_stage <= 6, "plan_stage %d", (int)o->plan_stage);
}

static void check_out(const gs_fsw_cfg_t *c, const gs_fsw_out_t *o, gs_status_t st, const gs_real_t prev[3],
                      double dt_used)
{
    const double step = (double)c->du_max * dt_used;
    int i;
    FZ_STATUS(st);
    FZ_CHECK(o->status == (int32_t)st, "out->status %d vs returned %d", (int)o->status, (int)st);
    FZ_FINITE(o->torque, 3);
    FZ_FINITE(o->dipole, 3);
    FZ_FINITE(o->q_d, 4);
    FZ_FINITE(o->w_d, 3);
    for (i = 0; i < 3; ++i) {
        const double u = o->torque[i], d = fabs(u - (double)prev[i]);
        FZ_CHECK(fabs(u) <= (double)c->u_max, "axis %d: |torque| %.9g > u_max %.9g (status %d, phase %d)", i, u, (double)c->u_max, (int)st, (int)o->phase);
        FZ_CHECK(d <= step * (1.0 + 4.0 * FZ_EPS) + 4.0 * FZ_EPS * (fabs(u) + fabs((double)prev[i])) + 4.0 * FZ_DENORM,
                 "axis %d: torque step %.9g > du_max dt %.9g (status %d, phase %d)", i, d, step, (int)st, (int)o->phase);
        FZ_CHECK(fabs((double)o->dipole[i]) <= (double)c->dipole_max || (c->k_desat <= 0 && o->dipole[i] == 0),
                 "axis %d: dipole %g beyond %g", i, (double)o->dipole[i], (double)c->dipole_max);
    }
    FZ_CHECK(fz_unit(o->q_d, 1e-3), "q_d |q| = %.9g", fz_norm(o->q_d, 4));
    FZ_CHECK(fz_finite(o->angle_err) && o->angle_err >= 0 && (double)o->angle_err <= M_PI * (1 + 4 * FZ_EPS), "angle_err %g", (double)o->angle_err);
    FZ_CHECK(fz_finite(o->w_err) && o->w_err >= 0, "w_err %g", (double)o->w_err);
    FZ_CHECK(fz_finite(o->t_man) && o->t_man >= 0, "t_man %g", (double)o->t_man);
    FZ_CHECK(o->phase >= 0 && o->phase <= 5 && o->fallback >= 0 && o->fallback <= 5, "phase %d fallback %d", (int)o->phase, (int)o->fallback);
    FZ_CHECK(fz_status_known((gs_status_t)o->plan_status, 1), "plan_status %d", (int)o->plan_status);
    FZ_CHECK(o->coasting == 0 || o->coasting == 1, "coasting %d", (int)o->coasting);
    if (st == GS_OK && c->orbital_frame == 0 && o->fallback == 0 &&
        (o->phase == (int32_t)GS_FSW_PHASE_QF || o->phase == (int32_t)GS_FSW_PHASE_SPIN)) {
        /* quaternion feedback (at rest, or to a spin state: docs/derivations.md §18) and the
         * spin end regulate to a rate about body x only: w_d = [v, 0, 0], 0 <= v <= GS_RATE_MAX
         * (not on a fallback step: a tracking fallback reports QF with the step's track reference) */
        /* saturation-aware quaternion feedback to a spin state (w_lim_qf > 0, QF phase, §22): a
         * transverse rate set-point of at most w_lim_qf */
        const double wt = hypot((double)o->w_d[1], (double)o->w_d[2]);
        const int qlim = (o->phase == (int32_t)GS_FSW_PHASE_QF && c->w_lim_qf > 0) ? 1 : 0;
        FZ_CHECK(((qlim == 0 && o->w_d[1] == 0 && o->w_d[2] == 0) ||
                  (qlim != 0 && wt <= (double)c->w_lim_qf * (1.0 + 8.0 * FZ_EPS) + 4.0 * FZ_DENORM)) &&
                 o->w_d[0] >= 0 && (double)o->w_d[0] <= (double)GS_RATE_MAX,
                 "phase %d: w_d = [%g, %g, %g] (w_lim_qf %g)", (int)o->phase, (double)o->w_d[0], (double)o->w_d[1],
                 (double)o->w_d[2], (double)c->w_lim_qf);
    }
    if (st != GS_OK) {
        for (i = 0; i < 3; ++i) {
            FZ_CHECK(o->dipole[i] == 0, "safe output with a dipole");
            FZ_CHECK(fabs((double)o->torque[i]) <= fabs((double)prev[i]) && (o->torque[i] == 0 || (o->torque[i] > 0) == (prev[i] > 0)),
                     "safe output torque %g not towards zero from %g", (double)o->torque[i], (double)prev[i]);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static gs_fsw_t fsw, fsw0;
    fz_t f = fz_init(data, size);
    gs_fsw_cfg_t cfg;
    gs_fsw_in_t in;
    gs_fsw_out_t out;
    gs_real_t prev[3] = {0, 0, 0};
    plant_t pl;
    uint32_t t_ms, t_prev = 0u, prev_work = 0u;
    int have_prev = 0, steps = 0;
    gs_status_t s;
    read_cfg(&f, &cfg);
    memset(&fsw, 0, sizeof fsw);
    s = gs_fsw_step(&fsw, 0, &out);
    FZ_CHECK(s == GS_ERR_NOT_INIT && out.status == (int32_t)GS_ERR_NOT_INIT && out.torque[0] == 0, "step before init %d", (int)s);
    memset(&fsw, 0xC3, sizeof fsw);
    fsw0 = fsw;
    s = gs_fsw_init(&fsw, &cfg);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&fsw, &fsw0, sizeof fsw) == 0, "init changed *fsw on error %d", (int)s);
        return 0;
    }
    FZ_CHECK(cfg.u_max > 0 && cfg.du_max > 0 && cfg.dt > 0 && fz_finite(cfg.u_max), "init accepted bad limits");
    memset(&in, 0, sizeof in);
    pl.q[0] = 1; pl.q[1] = 0; pl.q[2] = 0; pl.q[3] = 0;
    pl.w[0] = 0; pl.w[1] = 0; pl.w[2] = 0;
    {
        gs_real_t q0[4];
        int i;
        fz_quat(&f, q0);
        if (fz_unit(q0, 1e-3)) { for (i = 0; i < 4; ++i) { pl.q[i] = q0[i]; } }
    }
    t_ms = fz_u32(&f);
    in.q_oi[0] = 1;
    while (fz_more(&f) && steps < 2000) {
        const uint8_t op = fz_u8(&f);
        if (op < 0x30u) {
            gs_fsw_cmd_t cmd;
            read_cmd(&f, &cmd);
            fsw0 = fsw;
            s = gs_fsw_command(&fsw, &cmd);
            FZ_STATUS(s);
            if (s != GS_OK) { FZ_CHECK(memcmp(&fsw, &fsw0, sizeof fsw) == 0, "command changed *fsw on error %d", (int)s); }
        } else if (op < 0x34u) {
            s = gs_fsw_reset(&fsw);
            FZ_CHECK(s == GS_OK, "reset %d", (int)s);
            prev[0] = prev[1] = prev[2] = 0;
            have_prev = 0;
        } else {
            /* a run of steps: plant-driven (0x34..0xDF) or fuzzed measurements */
            const int plant = op < 0xE0u;
            const unsigned n = plant ? 1u + fz_u8(&f) : 1u + (fz_u8(&f) & 7u);
            unsigned k;
            for (k = 0; k < n && steps < 2000; ++k, ++steps) {
                uint32_t d;
                double dt_used;
                int i, use_null = 0;
                if (plant) {
                    const uint8_t jit = (k == 0u) ? fz_u8(&f) : 0u;
                    d = (uint32_t)lrint((double)cfg.dt * 1000.0);
                    if (jit >= 0xF0u) { d = d * (uint32_t)(jit - 0xEEu); }      /* missed cycles */
                    else if (jit >= 0xE8u) { d = fz_u32(&f); }
                    for (i = 0; i < 4; ++i) { in.q[i] = (gs_real_t)pl.q[i]; }
                    for (i = 0; i < 3; ++i) { in.w[i] = (gs_real_t)pl.w[i]; }
                    in.h_w[0] = GS_R(1e-3); in.b_B[0] = GS_R(2e-5); in.b_B[1] = GS_R(1e-5);
                    in.w_oi_I[2] = GS_R(1.1e-3);
                } else {
                    d = (fz_u8(&f) & 1u) ? fz_u32(&f) : (uint32_t)lrint((double)cfg.dt * 1000.0);
                    fz_quat(&f, in.q);
                    fz_reals(&f, in.w, 3);
                    fz_reals(&f, in.h_w, 3);
                    fz_reals(&f, in.b_B, 3);
                    fz_quat(&f, in.q_oi);
                    fz_reals(&f, in.w_oi_I, 3);
                    use_null = (fz_u8(&f) == 0xFFu);
                }
                t_ms += d;
                in.t_ms = t_ms;
                s = gs_fsw_step(&fsw, use_null ? 0 : &in, &out);
                /* the rate limit's period: the accepted gap, else the configured period */
                dt_used = (double)cfg.dt;
                if (have_prev && s == GS_OK) {
                    const uint32_t gap = t_ms - t_prev;
                    const double g = (double)((gs_real_t)gap * GS_R(0.001));
                    dt_used = fmax(dt_used, g);
                    FZ_CHECK(g >= 0.5 * (double)cfg.dt * (1 - 1e-6) && g <= ((double)cfg.max_missed + 1.5) * (double)cfg.dt * (1 + 1e-6),
                             "GS_OK step on a gap of %u ms (dt %g, max_missed %u)", (unsigned)gap, (double)cfg.dt, (unsigned)cfg.max_missed);
                }
                check_out(&cfg, &out, s, prev, dt_used);
                check_plan_work(&cfg, &out, prev_work);
                prev_work = out.plan_work;
                for (i = 0; i < 3; ++i) { prev[i] = out.torque[i]; }
                /* mirror the documented clock rule */
                if (!use_null) {
                    if (!have_prev) { have_prev = 1; t_prev = t_ms; }
                    else if (s != GS_ERR_DT) { t_prev = t_ms; }
                    else {
                        const uint32_t gap = t_ms - t_prev;
                        if (gap != 0u && gap <= 0x7FFFFFFFu && (double)gap * 1e-3 > 0.5 * (double)cfg.dt) { t_prev = t_ms; }
                    }
                }
                if (plant) { plant_step(&pl, &cfg, out.torque, (double)d * 1e-3 > 100.0 ? 100.0 : (double)d * 1e-3); }
            }
        }
    }
    return 0;
}
