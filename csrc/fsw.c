/* Flight module: manoeuvre sequencing, the control step (include/geoslew/fsw.h). Init, reset
 * and command acceptance are in fsw_cmd.c, the timing rule in
 * fsw_timing.c, the desaturation law in fsw_desat.c; the plan adapters and the PLAN phase's
 * sub-steps (gsf_start_manoeuvre, gsf_plan_work) in fsw_plan.c. */
#include "geoslew/fsw.h"

#include "fsw_desat.h"
#include "fsw_internal.h"
#include "fsw_optimal.h"
#include "fsw_plan.h"
#include "fsw_timing.h"
#include "geoslew/quat.h"
#include "quat_inline.h"
#include "track_internal.h"

/* The free phase about body x (quaternion feedback to a spin, §18, and an axis target's TRACK,
 * HOLD and SPIN, §21): |(p0, p1)| below which body x is taken as opposite its target and the
 * set-point's twist as the identity (free_phase_ref). */
#define GS_QF_SPIN_N_MIN GS_R(1.0e-6)
/* th / (4 pi) below this converts to int32 exactly (float mantissa 2^23 in float). */
#define GS_FSW_TURNS_MAX GS_R(8388608.0)

static const gs_real_t k_qid[4] = {GS_R(1.0), GS_R(0.0), GS_R(0.0), GS_R(0.0)};

/* Fall back to quaternion feedback towards the goal (fsw_internal.h). */
void gsf_fall_back(gs_fsw_t *fsw, int32_t reason)
{
    /* before the START sub-step the goal is not latched yet (gsf_plan_goal) */
    if (fsw->planning == GS_FSW_PLANNING_START) { gsf_plan_goal(fsw); }
    fsw->fallback = reason;
    fsw->planning = 0;
    fsw->st_sync = 0;
    gsf_set_phase(fsw, (int32_t)GS_FSW_PHASE_QF);
}

/* Quaternion feedback to the target's spin state (GS_FSW_CTRL_QF with GS_FSW_END_SPIN,
 * docs/derivations.md §18): a regulator, no path and no clock. */
static int qf_spin(const gs_fsw_t *fsw)
{
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_QF && fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? 1 : 0;
}

static void progress_out(const gs_fsw_t *fsw, gs_fsw_out_t *out)
{
    gs_plan_progress_t pr;
    out->plan_work = 0u; out->plan_cap = 0u;
    out->plan_stage = (int32_t)GS_PLAN_STAGE_IDLE;
    out->plan_cycles = fsw->plan_cycles;
    if (fsw->plan_begun != 0 && gsf_plan_progress(fsw, &pr) == GS_OK) {   /* GCOVR_EXCL_BR_LINE COV-62 */
        out->plan_work = pr.work_used; out->plan_cap = pr.work_cap; out->plan_stage = pr.stage;
    }
}

static void zero_out(gs_fsw_out_t *out, gs_status_t st)
{
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        out->torque[i] = GS_R(0.0); out->dipole[i] = GS_R(0.0); out->w_d[i] = GS_R(0.0);
    }
    gs_copy(k_qid, out->q_d, 4u);
    out->angle_err = GS_R(0.0); out->w_err = GS_R(0.0); out->t_man = GS_R(0.0);
    out->status = (int32_t)st;
    out->phase = (int32_t)GS_FSW_PHASE_IDLE;
    out->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    out->plan_status = (int32_t)GS_OK;
    out->coasting = 0;
    out->missed = 0u; out->faults = 0u;
    out->plan_work = 0u; out->plan_cap = 0u; out->plan_stage = (int32_t)GS_PLAN_STAGE_IDLE; out->plan_cycles = 0u;
}

/* Safe output: torque towards zero within the rate limit, no dipole. */
static gs_status_t safe_out(gs_fsw_t *fsw, gs_fsw_out_t *out, gs_status_t st)
{
    const gs_real_t step = fsw->cfg.du_max * fsw->cfg.dt;
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        gs_real_t u = fsw->u[i];
        u = (u > step) ? u - step : ((u < -step) ? u + step : GS_R(0.0));
        fsw->u[i] = u;
        fsw->track.u_prev[i] = u;
        out->torque[i] = u;
        out->dipole[i] = GS_R(0.0);
    }
    fsw->track.coasting = 0;
    ++fsw->faults;
    gs_copy(fsw->q_d, out->q_d, 4u);
    gs_copy(fsw->w_d, out->w_d, 3u);
    out->angle_err = GS_R(0.0);
    out->w_err = GS_R(0.0);
    out->t_man = (fsw->phase == (int32_t)GS_FSW_PHASE_IDLE) ? GS_R(0.0)
                 : (gs_real_t)(uint32_t)(fsw->t_prev_ms - fsw->t0_ms) * GS_R(0.001); /* wrapping difference */
    out->status = (int32_t)st;
    out->phase = fsw->phase;
    out->fallback = fsw->fallback;
    out->plan_status = fsw->plan_status;
    out->coasting = 0;
    out->missed = fsw->missed;
    out->faults = fsw->faults;
    progress_out(fsw, out);
    return st;
}

static int sensors_ok(const gs_fsw_cfg_t *cfg, const gs_fsw_in_t *in, gs_real_t q[4], gs_real_t q_oi[4])
{
    if (gsq_check_unit(in->q, q) != GS_OK) { return 0; }
    if (!gs_all_finite(in->w, 3u)) { return 0; }
    if (!gsv_rates_ok(in->w)) { return 0; }
    if (gs_lt(GS_R(0.0), cfg->k_desat) && (!gs_all_finite(in->h_w, 3u) || !gs_all_finite(in->b_B, 3u))) { return 0; }
    if (cfg->orbital_frame != 0) {
        if (gsq_check_unit(in->q_oi, q_oi) != GS_OK || !gs_all_finite(in->w_oi_I, 3u) ||
            !gsv_rates_ok(in->w_oi_I)) {
            return 0;
        }
    }
    return 1;
}

/* q_d = g (x) [c, s, 0, 0] (g and the twist unit, so q_d is unit). */
static void twist_mul(const gs_real_t g[4], gs_real_t c, gs_real_t s, gs_real_t q_d[4])
{
#ifdef GS_FIXED_KERNELS
    gs_real_t e[4];
    e[0] = c; e[1] = s; e[2] = GS_R(0.0); e[3] = GS_R(0.0);
    gsq_mul_unit(g, e, q_d);   /* the Q30 kernel: no float arithmetic on Cortex-M3 */
#else
    /* g (x) [c, s, 0, 0] without the products by zero (the flash budget of the minimal image) */
    q_d[0] = c * g[0] - s * g[1]; q_d[1] = c * g[1] + s * g[0];
    q_d[2] = c * g[2] + s * g[3]; q_d[3] = c * g[3] - s * g[2];
#endif
}

/* Spin-end reference q_goal (x) exp(v (t - t_switch) e_x), w_d = v e_x. The phase is reduced
 * modulo 4 pi with the turn count validated in floating point before its conversion: t_man is
 * at most 2^32 ms and v at most GS_RATE_MAX, so the count stays below 3.5e6 (< 2^23)
 * unless t_switch = T - tau is hugely negative (a stabilisation time tau far beyond T),
 * where the phase is taken as is (tests/test_fsw_edges.py).
 * Without the clock (clocked 0: quaternion feedback to a spin, docs/derivations.md §18, and an
 * axis target, §21) q_d is q_goal, whose phase free_phase_ref then sets. q_goal is unit
 * (gs_fsw_command), so q_d is unit. */
static void spin_end_ref(const gs_fsw_t *fsw, int32_t clocked, gs_real_t t_man, gs_real_t q_d[4], gs_real_t w_d[3])
{
    if (clocked != 0) {
        gs_real_t s, c;
        const gs_real_t four_pi = GS_R(2.0) * GS_TWO_PI;
        gs_real_t th = fsw->cmd.spin_v * (t_man - fsw->t_switch);
        const gs_real_t turns = th / four_pi;
        if (gs_abs_lt(turns, GS_FSW_TURNS_MAX) != 0) {
            th -= four_pi * (gs_real_t)(int32_t)turns;
        }
        gs_sincos(GS_R(0.5) * th, &s, &c);
        twist_mul(fsw->q_goal, c, s, q_d);
    } else {
        gs_copy(fsw->q_goal, q_d, 4u);
    }
    w_d[0] = fsw->cmd.spin_v; w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
}

/* A set-point with its phase about body x free: an axis target's in TRACK, HOLD and SPIN
 * (docs/derivations.md §21), quaternion feedback to a spin's (§18). With p = q_r* (x) q and
 * n = |(p0, p1)|, the twist t = [p0, p1, 0, 0] / n makes q_r (x) t the member of the spin orbit
 * {q_r (x) exp(phi/2 e_x)} nearest the measured attitude q, so the error has no body-x part
 * (only the direction of body x, and so its planned path, and the rate are regulated). n below
 * GS_QF_SPIN_N_MIN is body x opposite q_r's (every phase equally near): t is then the identity.
 * The body rate is expressed in the turned axes, R(t)^T w_r (w_r = v e_x is unchanged). q and
 * q_r are unit (sensors_ok, the reference's own normalisation), so q_d is unit. With
 * GS_FSW_OPTIMAL a nonzero u (the sail family's J dw/dt in q_r's axes, §24) is turned alike. */
static void free_phase_ref(const gs_real_t q[4], gs_real_t q_d[4], gs_real_t w_d[3], gs_real_t *u)
{
    gs_real_t g[4], p[4], n;
#ifdef GS_FIXED_KERNELS
    gs_real_t w[3];
    gsq_conj(q_d, g);
    gsq_mul_unit(g, q, p);   /* p = q_r* (x) q, the Q30 kernel (flash of the Cortex-M3 image) */
#else
    /* p0, p1 of p = q_r* (x) q */
    p[0] = q_d[0] * q[0] + q_d[1] * q[1] + q_d[2] * q[2] + q_d[3] * q[3];
    p[1] = q_d[0] * q[1] - q_d[1] * q[0] - q_d[2] * q[3] + q_d[3] * q[2];
#endif
    gs_copy(q_d, g, 4u);
    n = gs_sqrt(p[0] * p[0] + p[1] * p[1]);
    if (gs_lt(GS_QF_SPIN_N_MIN, n) != 0) {
        const gs_real_t inv = GS_R(1.0) / n;
        p[0] *= inv; p[1] *= inv;
    } else {
        p[0] = GS_R(1.0); p[1] = GS_R(0.0);
    }
    twist_mul(g, p[0], p[1], q_d);
#ifdef GS_FIXED_KERNELS
    p[1] = -p[1]; p[2] = GS_R(0.0); p[3] = GS_R(0.0);   /* t* */
    gsq_rotate_unit(p, w_d, w);
    gs_copy(w, w_d, 3u);
#if GS_FSW_OPTIMAL
    if (u != 0) { gsq_rotate_unit(p, u, w); gs_copy(w, u, 3u); }
#else
    (void)u;
#endif
#else
    {   /* R(t)^T w_r = [w0, cos phi w1 + sin phi w2, cos phi w2 - sin phi w1], cos phi = t0^2 - t1^2,
         * sin phi = 2 t0 t1 */
        const gs_real_t cp = p[0] * p[0] - p[1] * p[1], sp = GS_R(2.0) * p[0] * p[1];
        const gs_real_t w1 = w_d[1], w2 = w_d[2];
        w_d[1] = cp * w1 + sp * w2;
        w_d[2] = cp * w2 - sp * w1;
#if GS_FSW_OPTIMAL
        if (u != 0) {
            const gs_real_t u1 = u[1];
            u[1] = cp * u1 + sp * u[2];
            u[2] = cp * u[2] - sp * u1;
        }
#else
        (void)u;
#endif
    }
#endif
}

/* Sample the stepper's motion (hold in PLAN, the plan in TRACK) at motion time t. The
 * first TRACK sample takes over st_ahead (set up by the GS_FSW_PLANNING_STEPPER sub-step, fsw_plan.c)
 * when it was set up for this t: its grid t0 equal to t (formed from the same stamp by the
 * same float operations, fsw_plan.c track_stepper_ahead); otherwise (a late or missed step, a
 * resynchronised clock) the stepper is set up here. st_ahead is never stepped and ref does
 * not change until the next manoeuvre (whose start clears st_ahead_ok), so st_ahead stays
 * exactly what gs_coning_stepper_init(ref, t0, dt) gives. */
static gs_status_t sample_ref(gs_fsw_t *fsw, const gs_coning_t *mot, gs_real_t t, gs_real_t q_d[4], gs_real_t w_d[3])
{
    gs_status_t st = GS_OK;
#if GS_FSW_ASYM
    if (mot == &fsw->ref && fsw->plan_asym != 0) { return gsf_plan_sample(fsw, t, q_d, w_d); }
#endif
    if (fsw->st_sync == 0) {
        if (mot == &fsw->ref && fsw->st_ahead_ok != 0 && t == fsw->st_ahead.t0) {
            fsw->st = fsw->st_ahead;
        } else {
            st = gs_coning_stepper_init(mot, t, fsw->cfg.dt, &fsw->st);
        }
        fsw->st_sync = (st == GS_OK) ? 1 : 0;
    }
    fsw->st.mot = mot;
    if (st == GS_OK) { st = gs_coning_stepper_next(&fsw->st, q_d, w_d); }   /* GCOVR_EXCL_BR_LINE COV-93 */
    return st;
}

/* The outputs not checked before: q_d and w_d are the reference fsw_control checked finite
 * before the tracking law (and copied since), so they are not checked again. */
static int out_finite(const gs_fsw_out_t *o)
{
    return gs_all_finite(o->torque, 3u) && gs_all_finite(o->dipole, 3u) && /* GCOVR_EXCL_BR_LINE COV-42 */
           gs_isfinite(o->angle_err) && gs_isfinite(o->w_err) && gs_isfinite(o->t_man); /* GCOVR_EXCL_BR_LINE COV-42 */
}

#if GS_FSW_QF_RATE_LIMIT
/* Saturation-aware quaternion feedback to a spin state (docs/derivations.md §22): a
 * rate-limited set-point in the QF phase. The linear law's commanded transverse rate about the
 * pure spin is delta = w_off - (k_q / k_w) q_e,vec (body axes, components y, z: q_e = q_d* (x) q
 * has no body-x part here and its scalar part is n >= 0, §18; w_off the orbit frame's rate,
 * zero without orbital_frame; k_w, k_q the QF gains). With a = k_w delta the commanded rate
 * becomes w_r = w_lim_qf a / max(|a|, lim), lim = k_w w_lim_qf: delta itself while
 * |delta| <= w_lim_qf, else capped at w_lim_qf in delta's direction (the attitude term
 * saturated at L = k_w w_lim_qf / k_q, Wie's rate-limited quaternion feedback). wo is w_off
 * with its y, z components replaced by w_r; the caller forms the rate set-point w_d + wo, its
 * gyroscopic feed-forward (fsw_desat.c gsf_frame_feedforward) and runs the tracking law with
 * k_q = 0 (the attitude term is inside the rate set-point): u = -J k_w (w - w_d - wo) +
 * u_ff(w_d, wo). lim > 0 (the caller's condition), so each a_i / max(|a|, lim) is in [-1, 1]:
 * wo is finite, its y, z part within w_lim_qf. q, q_d unit, w_off within GS_RATE_MAX
 * (checked by the caller). Out of line (one call, QF phase only): a symbol of its own, so that
 * tests/test_flight_image.py sees it in the full flight image and not in the minimal one
 * (compile-time feature GS_FSW_QF_RATE_LIMIT, fsw.h). */
static GS_NOINLINE void qf_rate_limit(const gs_fsw_t *fsw, gs_real_t lim, const gs_real_t q[4], const gs_real_t q_d[4],
                          const gs_real_t w_off[3], gs_real_t wo[3])
{
    const gs_real_t k_w = fsw->track.cfg.k_w;
    gs_real_t qdc[4], qe[4], m;
    uint32_t i;
    gsq_conj(q_d, qdc);
    gsq_mul_unit(qdc, q, qe);
    wo[0] = w_off[0];
    for (i = 1u; i < 3u; ++i) { wo[i] = k_w * w_off[i] - fsw->cfg.k_q_qf * qe[i + 1u]; }
    m = gs_max(gs_sqrt(wo[1] * wo[1] + wo[2] * wo[2]), lim);
    for (i = 1u; i < 3u; ++i) { wo[i] = (wo[i] / m) * fsw->cfg.w_lim_qf; }
}
#endif /* GS_FSW_QF_RATE_LIMIT */

/* The control part of a step (phase changes, reference, tracking law, desaturation,
 * outputs), out of line so that its locals are not on the stack while the step plans. */
static GS_NOINLINE gs_status_t fsw_control(gs_fsw_t *fsw, const gs_fsw_in_t *in, const gs_real_t q_rel[4],
                                           const gs_real_t w_off[3], gs_real_t dt, gs_fsw_out_t *out)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_track_out_t to;
    gs_real_t w_dt[3], q_d[4], w_d[3], u_ff[3] = {GS_R(0.0), GS_R(0.0), GS_R(0.0)};
    const gs_real_t *wp = w_off;   /* the frame rate of the set-point (rate-limited QF: wo) */
#if GS_FSW_QF_RATE_LIMIT
    gs_real_t wo[3], lim;
#endif
    gs_real_t t_man = GS_R(0.0), t_late;
    int32_t coast_ok = 1, ff;
    const int32_t qs = qf_spin(fsw);   /* quaternion feedback to a spin state (§18) */
    const int32_t axis = (fsw->cmd.target == (int32_t)GS_FSW_TARGET_AXIS) ? 1 : 0;   /* an axis target (§21) */
    gs_status_t st;
    uint32_t i;

    /* phase changes due by the clock */
    if (fsw->phase != (int32_t)GS_FSW_PHASE_IDLE) {
        t_man = (gs_real_t)(uint32_t)(in->t_ms - fsw->t0_ms) * GS_R(0.001); /* wrapping difference */
    }
    t_late = t_man + GS_R(0.25) * cfg->dt;
    if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN && !gs_lt(t_late, fsw->t_ref)) {
        if (fsw->planning != 0 && fsw->planning != GS_FSW_PLANNING_STEPPER) {
            fsw->plan_status = (int32_t)GS_ERR_TIME;
            gsf_fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN_TIME);
        } else {   /* the plan is final (a stepper sub-step still due is not needed now) */
            fsw->planning = 0;
            fsw->plan_status = (int32_t)GS_OK;
            fsw->st_sync = 0;
            gsf_set_phase(fsw, (int32_t)GS_FSW_PHASE_TRACK);
        }
    }
    /* quaternion feedback to a spin (END_SPIN) holds its set-point with the spin end's gains from T - tau (§18) */
    if ((fsw->phase == (int32_t)GS_FSW_PHASE_TRACK || (fsw->phase == (int32_t)GS_FSW_PHASE_QF && qs != 0)) &&
        !gs_lt(t_late, fsw->t_switch)) {
        gsf_set_phase(fsw, (fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? (int32_t)GS_FSW_PHASE_SPIN
                                                                  : (int32_t)GS_FSW_PHASE_HOLD);
    }

    /* reference for this cycle */
    gs_copy(q_rel, q_d, 4u);
    w_d[0] = GS_R(0.0); w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN || fsw->phase == (int32_t)GS_FSW_PHASE_TRACK) {
        const int32_t track = (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK) ? 1 : 0;
        /* motion time >= 0: the PLAN -> TRACK change is taken up to dt/4 early */
        const int32_t eigen = (track != 0 && fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) ? 1 : 0;
        if (eigen != 0) {
#if GS_FSW_EIGEN
            st = gs_eigen_track_ref(&fsw->eigen, cfg->J, fsw->track.cfg.k_w, gs_max(t_man - fsw->t_ref, GS_R(0.0)),
                                    cfg->dt, q_d, w_d);
#else
            st = GS_ERR_CONFIG;   /* unreachable: gs_fsw_command refuses EIGEN in this build */
#endif
        } else if (track != 0 && (gsf_opt_active(fsw) || gsf_opt_spin(fsw))) {   /* burns, coast, burns (fsw_optimal.h) */
            st = gsf_opt_reference(fsw, gs_max(t_man - fsw->t_ref, GS_R(0.0)), q_d, w_d, u_ff, &coast_ok);
        } else {
            st = sample_ref(fsw, track ? &fsw->ref : &fsw->hold,
                            track ? gs_max(t_man - fsw->t_ref, GS_R(0.0)) : t_man, q_d, w_d);
        }
        if (st != GS_OK) {
            fsw->plan_status = (int32_t)st;
            gsf_fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN);
        }
    }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_SPIN || (fsw->phase == (int32_t)GS_FSW_PHASE_QF && qs != 0)) {
        /* the pure spin; no clock (its phase free, below) for quaternion feedback to it (§18) and
         * for an axis target, whose phase about body x is not commanded (docs/derivations.md §21) */
        spin_end_ref(fsw, (qs == 0 && axis == 0) ? 1 : 0, t_man, q_d, w_d);
    } else if (fsw->phase == (int32_t)GS_FSW_PHASE_QF || fsw->phase == (int32_t)GS_FSW_PHASE_HOLD) {
        gs_copy(fsw->q_goal, q_d, 4u);
        w_d[0] = GS_R(0.0); w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    } else { /* PLAN, TRACK, IDLE: the reference set above */ }
    /* no phase about body x commanded: quaternion feedback to a spin (QF, SPIN; §18) and an axis
     * target (TRACK, HOLD, SPIN; its fallback to QF keeps its goal; §21) */
    if (fsw->phase != (int32_t)GS_FSW_PHASE_IDLE && fsw->phase != (int32_t)GS_FSW_PHASE_PLAN &&
        (qs != 0 || (axis != 0 && fsw->phase != (int32_t)GS_FSW_PHASE_QF))) {
        /* the sail family's J dw/dt is turned with the set-point (§24) */
        free_phase_ref(q_rel, q_d, w_d, (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && gsf_opt_spin(fsw)) ? u_ff : 0);
    }

    /* control */
    ff = (cfg->ff_ref != 0 && fsw->phase == (int32_t)GS_FSW_PHASE_TRACK &&
          fsw->cmd.controller == (int32_t)GS_FSW_CTRL_SPIN) ? 1 : 0;   /* the plan's own torque (§23) */
#if GS_FSW_OPTIMAL
    if (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && gsf_opt_spin(fsw)) {
        /* the sail family's optimal execution: the warped reference's whole torque, always (§24);
         * TRACK keeps u_ff below (wp is w_off: no QF phase) */
        gsf_opt_spin_ff(cfg, w_d, w_off, u_ff);
        ff = 0;
    }
#endif
#if GS_FSW_QF_RATE_LIMIT
    lim = fsw->track.cfg.k_w * cfg->w_lim_qf;
    if (qs != 0 && fsw->phase == (int32_t)GS_FSW_PHASE_QF && gs_lt(GS_R(0.0), lim) != 0) {
        qf_rate_limit(fsw, lim, q_rel, q_d, w_off, wo);   /* saturation-aware QF to a spin (§22) */
        fsw->track.cfg.k_q = GS_R(0.0);   /* the attitude term is in the rate set-point (QF phase, §22) */
        wp = wo;
    }
#endif /* without the feature gs_fsw_init refuses w_lim_qf > 0 (fsw.h): wp is w_off */
    if (ff != 0 || wp != w_off || (cfg->orbital_frame != 0 && (fsw->phase == (int32_t)GS_FSW_PHASE_SPIN ||
                                                    fsw->phase == (int32_t)GS_FSW_PHASE_HOLD || qs != 0))) {
        /* the reference is fixed in the orbit frame (or turns at the rate-limited set-point, §22), or
         * spin repointing's planned coning, turning at b about body x relative to it (ff_ref, §23);
         * without orbital_frame w_off is zero */
        gsf_frame_feedforward(cfg, w_d, wp, (ff != 0) ? fsw->ref.b : GS_R(0.0), u_ff);
    } else if (fsw->phase != (int32_t)GS_FSW_PHASE_TRACK) {
        /* the optimal execution's burn torque is fed forward in TRACK only */
        u_ff[0] = GS_R(0.0); u_ff[1] = GS_R(0.0); u_ff[2] = GS_R(0.0);
    } else { /* TRACK: u_ff as the reference set it */ }
    if (cfg->orbital_frame != 0 || wp != w_off) {
        for (i = 0u; i < 3u; ++i) { w_dt[i] = w_d[i] + wp[i]; }
    } else {
        gs_copy(w_d, w_dt, 3u);   /* w_off is zero */
    }
    /* q_rel and in->w were validated by sensors_ok, dt by the timing check; the reference
     * is checked here (finite, rates within GS_RATE_MAX), so the tracking law runs without
     * re-validating (track_internal.h); coasting only in TRACK */
    if (!gs_all_finite(q_d, 4u) || !gs_all_finite(w_dt, 3u)) { return safe_out(fsw, out, GS_ERR_NONFINITE); }
    if (!gsv_rates_ok(w_dt)) { return safe_out(fsw, out, GS_ERR_RANGE); }
    st = gst_track_step_trusted(&fsw->track, q_rel, in->w, q_d, w_dt, dt,
                                (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK) ? coast_ok : 0, u_ff, &to);
    if (st != GS_OK) { return safe_out(fsw, out, st); }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && gs_lt(GS_R(0.0), cfg->track_err_max) &&
        gs_lt(cfg->track_err_max, to.angle_err)) {
        gsf_fall_back(fsw, (int32_t)GS_FSW_FALLBACK_TRACKING);
    }

    /* outputs, checked whole before GS_OK (nothing non-finite is ever reported as good;
     * on a failed check safe_out overwrites all of *out) */
    gsf_desat_dipole(cfg, in->h_w, in->b_B, out->dipole);   /* eq 5.50 */
    gs_copy(to.u, out->torque, 3u);
    gs_copy(q_d, out->q_d, 4u);
    gs_copy(w_dt, out->w_d, 3u);
    out->angle_err = to.angle_err;
    out->w_err = to.w_err;
    out->t_man = t_man;
    if (!out_finite(out)) { return safe_out(fsw, out, GS_ERR_NONFINITE); }   /* GCOVR_EXCL_BR_LINE COV-42 */
    gs_copy(to.u, fsw->u, 3u);
    gs_copy(q_d, fsw->q_d, 4u);
    gs_copy(w_dt, fsw->w_d, 3u);
    out->status = (int32_t)GS_OK;
    out->phase = fsw->phase;
    out->fallback = fsw->fallback;
    out->plan_status = fsw->plan_status;
    out->coasting = to.coasting;
    out->missed = fsw->missed;
    out->faults = fsw->faults;
    progress_out(fsw, out);
    return GS_OK;
}

gs_status_t gs_fsw_step(gs_fsw_t *fsw, const gs_fsw_in_t *in, gs_fsw_out_t *out)
{
    const gs_fsw_cfg_t *cfg;
    gs_real_t q[4], q_oi[4], qc[4], q_rel[4], w_off[3], w_rel[3];
    gs_real_t dt = GS_R(0.0);
    gs_status_t st;
    uint32_t i;

    if (out == 0) { return GS_ERR_NULL; }
    if (fsw == 0) { zero_out(out, GS_ERR_NULL); return GS_ERR_NULL; }
    if (fsw->magic != GS_FSW_MAGIC) { zero_out(out, GS_ERR_NOT_INIT); return GS_ERR_NOT_INIT; }
    cfg = &fsw->cfg;
    if (in == 0) { return safe_out(fsw, out, GS_ERR_NULL); }

    st = gsf_timing_step(fsw, in->t_ms, &dt);
    if (st != GS_OK) { return safe_out(fsw, out, st); }

    /* sensors */
    if (!sensors_ok(cfg, in, q, q_oi)) {
        fsw->st_sync = 0;
        return safe_out(fsw, out, GS_ERR_SENSOR);
    }
    if (cfg->orbital_frame != 0) {
        gsq_conj(q_oi, qc);
        gsq_mul_unit(qc, q, q_rel);
        gsq_conj(q, qc);
        gsq_rotate_unit(qc, in->w_oi_I, w_off);     /* R(q)^T w_oi: orbit-frame rate in body axes */
    } else {
        gs_copy(q, q_rel, 4u);
        w_off[0] = GS_R(0.0); w_off[1] = GS_R(0.0); w_off[2] = GS_R(0.0);
    }

    if (fsw->cmd_pending != 0) {
        fsw->cmd_pending = 0;
        for (i = 0u; i < 3u; ++i) { w_rel[i] = in->w[i] - w_off[i]; }  /* rate relative to the plan frame */
        fsw->t0_ms = in->t_ms;
        fsw->track.coasting = 0;
        fsw->i_phase = -1;   /* a new manoeuvre starts its integrator from zero (gsf_set_phase) */
#if GS_FSW_OPTIMAL
        fsw->w_off_n = gsv_norm(w_off);   /* the frame rate the sail family's burns leave torque for (§24) */
#endif
        gsf_start_manoeuvre(fsw, q_rel, w_rel);   /* validation and set-up only: no planning work */
        if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN && !(fsw->t_ref > GS_R(0.0))) { gsf_plan_in_command_step(fsw); }
    } else if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN && fsw->planning != 0) {
        gsf_plan_work(fsw);
    } else { /* no command, no planning work this step */ }

    return fsw_control(fsw, in, q_rel, w_off, dt, out);
}
