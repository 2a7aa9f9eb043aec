/* Asymmetric-body natural-motion planner (plan_asym.h): continuation from the roots of the
 * axisymmetrised body with Newton/Broyden on the attitude residual; resumable. */
#include "geoslew/plan_asym.h"
#include <stddef.h>
#include "asym_internal.h"
#include "inertia.h"
#include "quat_inline.h"

/* Unit 3-vector of v (GS_ERR_NONFINITE / GS_ERR_ZERO_NORM). */
static gs_status_t pa_unit3(const gs_real_t v[3], gs_real_t o[3])
{
    gs_real_t n;
    if (!gs_all_finite(v, 3u)) { return GS_ERR_NONFINITE; }
    n = gsv_norm(v);
    if (!(n > GS_R(0.0)) || !gs_isfinite(n)) { return GS_ERR_ZERO_NORM; }
    o[0] = v[0] / n; o[1] = v[1] / n; o[2] = v[2] / n;
    return GS_OK;
}

/* Body -> natural-frame quaternion for the cyclic frame (isym, isym+1, isym+2). */
static void pa_frame_quat(int32_t isym, gs_real_t q[4])
{
    /* a cyclic permutation of the axes is a rotation by 120 degrees about (1,1,1)/sqrt3 */
    const gs_real_t h = GS_R(0.5);
    if (isym == 0) { q[0] = GS_R(1.0); q[1] = q[2] = q[3] = GS_R(0.0); }
    else if (isym == 1) { q[0] = h; q[1] = -h; q[2] = -h; q[3] = -h; } /* rows e1, e2, e0 */
    else { q[0] = h; q[1] = h; q[2] = h; q[3] = h; }                    /* rows e2, e0, e1 */
}

/* Residual r = 2 sgn(e0) vec(q(T)* (x) q_mpf) at w0 = x on J(s): one forward evaluation,
 * done a stage per call (p->ev_stage): the first call begins the set-up of p->mot (x and s
 * are read only then), later calls do its next stage (1), then the sample at T a piece a
 * call (2: begin, 3: next; docs/derivations.md §16), the last writes r. GS_PENDING until
 * then. */
static gs_status_t pa_residual(gs_asym_planner_t *p, const gs_real_t x[3], gs_real_t s, gs_real_t r[3])
{
    gs_real_t qT[4], e[4], k;
    gs_status_t st;
    int32_t i;
    if (p->ev_stage == 0) {
        gs_asym_cfg_t cfg;
        p->evaluations++;
        for (i = 0; i < 3; ++i) {
            /* J(1) is the request's J to the bit (not J_axi + (J - J_axi), which may round):
             * the final check then sets up the very motion of the converged residual */
            cfg.J[i] = (s >= GS_R(1.0)) ? p->req.J[i] : p->J_axi[i] + s * (p->req.J[i] - p->J_axi[i]);
            cfg.w0[i] = x[i];
        }
        if (!gsv_rates_ok(cfg.w0)) { return GS_ERR_RANGE; }
        cfg.q_i[0] = GS_R(1.0); cfg.q_i[1] = cfg.q_i[2] = cfg.q_i[3] = GS_R(0.0);
        st = gsa_init_begin(&p->mot, &cfg, 0);
        if (st == GS_PENDING) { p->ev_stage = 1; return GS_PENDING; }
        if (st != GS_OK) { return st; }
        p->ev_stage = 2;   /* a spin or an axisymmetric motion: set up at once, its sample now */
    } else if (p->ev_stage == 1) {
        st = gsa_init_next(&p->mot);
        if (st == GS_OK) { p->ev_stage = 2; return GS_PENDING; }
        if (st != GS_PENDING) { p->ev_stage = 0; }
        return st;
    } else {
        /* ev_stage 2 or 3: the sample at T in progress */
    }
    if (p->ev_stage == 2) {
        /* set up: its sample at T follows, a piece a call (asym_internal.h gsa_eval_begin) */
        st = gsa_eval_begin(&p->mot, &p->mot.ev, p->req.T);
        if (st == GS_PENDING) { p->ev_stage = 3; } else { p->ev_stage = 0; }
        return st;   /* never GS_OK: the attitude comes from gsa_eval_next */
    } else {
        st = gsa_eval_next(&p->mot, &p->mot.ev, qT, 0);
        if (st == GS_PENDING) { return st; }
        p->ev_stage = 0;
        if (st != GS_OK) { return st; }
    }
    gsq_conj(qT, qT);
    gsq_mul(qT, p->q_mpf, e);
    k = (e[0] >= GS_R(0.0)) ? GS_R(2.0) : GS_R(-2.0);
    r[0] = k * e[1]; r[1] = k * e[2]; r[2] = k * e[3];
    return gs_all_finite(r, 3u) ? GS_OK : GS_ERR_NONFINITE; /* GCOVR_EXCL_BR_LINE COV-28 */
}

/* Solve A d = b (3x3, Cramer); nonzero when A is singular to working precision. */
static int pa_solve3(const gs_real_t A[9], const gs_real_t b[3], gs_real_t d[3])
{
    gs_real_t c0 = A[4] * A[8] - A[5] * A[7];
    gs_real_t c1 = A[5] * A[6] - A[3] * A[8];
    gs_real_t c2 = A[3] * A[7] - A[4] * A[6];
    gs_real_t det = A[0] * c0 + A[1] * c1 + A[2] * c2, scale = GS_R(0.0);
    int32_t i;
    for (i = 0; i < 9; ++i) { scale = gs_max(scale, gs_fabs(A[i])); }
    if (!(gs_fabs(det) > GS_R(1.0e-12) * scale * scale * scale) || !gs_isfinite(det)) { return 1; }
    d[0] = (b[0] * c0 + b[1] * (A[2] * A[7] - A[1] * A[8]) + b[2] * (A[1] * A[5] - A[2] * A[4])) / det;
    d[1] = (b[0] * c1 + b[1] * (A[0] * A[8] - A[2] * A[6]) + b[2] * (A[2] * A[3] - A[0] * A[5])) / det;
    d[2] = (b[0] * c2 + b[1] * (A[1] * A[6] - A[0] * A[7]) + b[2] * (A[0] * A[4] - A[1] * A[3])) / det;
    return gs_all_finite(d, 3u) ? 0 : 1;
}

static gs_real_t pa_tol(gs_real_t s)
{
    return (s >= GS_R(1.0)) ? GS_PLAN_ASYM_NEWTON_TOL : GS_PLAN_ASYM_PATH_TOL;
}

static void pa_fail_seed(gs_asym_planner_t *p, int32_t why)
{
    if (p->last_error != (int32_t)GS_ERR_NO_FEASIBLE_PLAN) { p->last_error = why; }
    p->seed++;
    p->stage = GS_PLAN_ASYM_STAGE_JACOBIAN;
    p->fd_k = 0u;
    p->ev_stage = 0;
    p->ev_site = 0;
    if (p->seed < p->n_seeds) {
        p->s = GS_R(0.0); p->ds = GS_R(1.0); p->s_t = GS_R(1.0);
        gs_copy(p->seeds[p->seed], p->x, 3u);
        gs_copy(p->x, p->x_acc, 3u);
    } else {
        p->stage = GS_PLAN_ASYM_STAGE_DONE;
    }
}

gs_status_t gs_asym_planner_begin(gs_asym_planner_t *p, const gs_plan_asym_req_t *req)
{
    gs_plan_asym_req_t rq;
    gs_real_t qi[4], qf[4], d01, d12, d02, b[3], ax[3];
    gs_status_t st;
    int32_t i, lo, hi, isym;
    if (p == 0 || req == 0) { return GS_ERR_NULL; }
    st = gsi_check_principal(req->J);
    if (st != GS_OK) { return st; }
    if (!gs_isfinite(req->T) || !gs_isfinite(req->w_max)) { return GS_ERR_NONFINITE; }
    st = gsq_check_unit(req->q_i, qi);
    if (st == GS_OK) { st = gsq_check_unit(req->q_f, qf); }
    if (st != GS_OK) { return st; }
    if (!(req->T > GS_R(0.0))) { return GS_ERR_TIME; }
    if (!(req->w_max > GS_R(0.0)) || req->w_max > GS_RATE_MAX) { return GS_ERR_RANGE; }
    b[0] = GS_R(1.0); b[1] = b[2] = GS_R(0.0);
    ax[0] = GS_R(1.0); ax[1] = ax[2] = GS_R(0.0);
    if (req->cone.kind != GS_CONE_NONE) {
        if (req->cone.kind != GS_CONE_KEEP_OUT && req->cone.kind != GS_CONE_KEEP_IN) { return GS_ERR_RANGE; }
        st = pa_unit3(req->cone.boresight_B, b);
        if (st == GS_OK) { st = pa_unit3(req->cone.axis_R, ax); }
        if (st != GS_OK) { return st; }
        if (!gs_isfinite(req->cone.half_angle)) { return GS_ERR_NONFINITE; }
        if (!(req->cone.half_angle > GS_R(0.0) && req->cone.half_angle < GS_PI)) { return GS_ERR_RANGE; }
    }
    /* validated: from here on *p is written in place (no instance-sized copy on the stack);
     * the request is copied first, so that it may lie inside *p */
    rq = *req;
    /* zeroed but for the motion mot (about 1 KB: gsa_init_begin sets it up, memset
     * included, before any read), which keeps the begin sub-step within a control step's
     * budget on Cortex-M4F */
    memset(p, 0, offsetof(gs_asym_planner_t, mot));
    memset((unsigned char *)p + offsetof(gs_asym_planner_t, have_best), 0,
           sizeof *p - offsetof(gs_asym_planner_t, have_best));
    p->mot.kind = -1;
    p->mot.t_max = GS_R(0.0);
    p->mot.ini_stage = 0;
    p->mot.ev.stage = 0;
    p->req = rq;
    gs_copy(qi, p->req.q_i, 4u);
    gs_copy(qf, p->req.q_f, 4u);
    if (rq.cone.kind != GS_CONE_NONE) {
        gs_copy(b, p->req.cone.boresight_B, 3u);
        gs_copy(ax, p->req.cone.axis_R, 3u);
    }
    /* axisymmetrise: the two nearest inertias get their mean; the third is the symmetry axis */
    d01 = gs_fabs(rq.J[0] - rq.J[1]); d12 = gs_fabs(rq.J[1] - rq.J[2]); d02 = gs_fabs(rq.J[0] - rq.J[2]);
    if (d12 <= d01 && d12 <= d02) { isym = 0; lo = 1; hi = 2; }
    else if (d02 <= d01) { isym = 1; lo = 0; hi = 2; }
    else { isym = 2; lo = 0; hi = 1; }
    p->isym = isym;
    for (i = 0; i < 3; ++i) { p->J_axi[i] = p->req.J[i]; }
    p->J_axi[lo] = p->J_axi[hi] = GS_R(0.5) * (p->req.J[lo] + p->req.J[hi]);
    gsq_conj(qi, qi);
    gsq_mul(qi, qf, p->q_mpf);
    p->status = (int32_t)GS_PENDING;
    p->stage = GS_PLAN_ASYM_STAGE_SEED;
    p->last_error = (int32_t)GS_ERR_NO_CONVERGENCE;
    p->margin = GS_R(0.0);
    p->started = 1;
    return GS_OK;
}

/* Seed p->n_seeds of the axisymmetrised body by the resumable planner p->seed_pl: the
 * first call begins it (the request below), later calls resume it with `budget` units.
 * Returns the units spent (the begin counts GS_PLAN_ASYM_SEED_UNITS). */
static uint32_t pa_seed(gs_asym_planner_t *p, uint32_t budget)
{
    gs_plan_natural_req_t nr;
    gs_plan_natural_out_t no;
    gs_plan_progress_t pr;
    gs_status_t st;
    uint32_t before, spent, used = GS_PLAN_ASYM_SEED_UNITS;
    int32_t k, o1 = (p->isym + 1) % 3, o2 = (p->isym + 2) % 3;
    if (p->seed_begun == 0) {
        gs_real_t qe[4], qc[4];
        memset(&nr, 0, sizeof nr);
        nr.J1 = p->J_axi[p->isym];
        nr.Js = p->J_axi[o1];
        pa_frame_quat(p->isym, qe);
        gsq_conj(qe, qc);
        /* plan from identity to q_mpf in the natural frame: q_n(0) = qe*, q_n(T) = q_mpf qe* */
        gs_copy(qc, nr.q_i, 4u);
        gsq_mul(p->q_mpf, qc, nr.q_f);
        nr.T = p->req.T;
        nr.w_max = p->req.w_max;
        if (p->n_seeds > 0u) {
            nr.w_max = gsv_norm(p->seeds[0]) * GS_R(0.999);
        }
        nr.cone.kind = GS_CONE_NONE;
        if (nr.w_max > GS_R(0.0)) {
            st = gs_planner_begin_natural(&p->seed_pl, &nr);
        } else {
            st = GS_ERR_RATE_LIMIT;
        }
        if (st == GS_OK) {
            p->seed_begun = 1;
            return GS_PLAN_ASYM_SEED_UNITS;
        }
    } else {
        before = (gs_planner_progress(&p->seed_pl, &pr) == GS_OK) ? pr.work_used : 0u; /* GCOVR_EXCL_BR_LINE COV-28 */
        st = gs_planner_resume(&p->seed_pl, budget);
        spent = (gs_planner_progress(&p->seed_pl, &pr) == GS_OK && pr.work_used >= before) ? pr.work_used - before : 1u; /* GCOVR_EXCL_BR_LINE COV-28 */
        if (spent == 0u) { spent = 1u; }
        p->seed_work += spent;
        if (st == GS_PENDING) { return spent; }
        p->seed_begun = 0;
        if (st == GS_OK) { st = gs_planner_result_natural(&p->seed_pl, &no); }
        if (st == GS_OK) {
            p->seeds[p->n_seeds][p->isym] = no.w0[0];
            p->seeds[p->n_seeds][o1] = no.w0[1];
            p->seeds[p->n_seeds][o2] = no.w0[2];
            p->n_seeds++;
        }
        used = spent;
    }
    if (st != GS_OK && p->n_seeds == 0u) { p->last_error = (int32_t)st; }
    k = (int32_t)p->n_seeds;
    if (st != GS_OK || k >= (int32_t)GS_PLAN_ASYM_SEEDS) {
        if (p->n_seeds == 0u) { p->stage = GS_PLAN_ASYM_STAGE_DONE; return used; }
        p->seed = 0u;
        p->s = GS_R(0.0); p->ds = GS_R(1.0); p->s_t = GS_R(1.0);
        gs_copy(p->seeds[0], p->x, 3u);
        gs_copy(p->x, p->x_acc, 3u);
        p->fd_k = 0u;
        p->stage = GS_PLAN_ASYM_STAGE_JACOBIAN;
    }
    return used;
}

/* Finite-difference column fd_k (0: the base residual) at s_t; nonzero while its
 * evaluation is in progress. */
static int pa_jacobian(gs_asym_planner_t *p)
{
    gs_real_t xh[3], rh[3];
    gs_real_t h = GS_R(1.0e-4) * p->req.w_max;
    uint32_t k = p->fd_k;
    gs_status_t st;
#ifdef GS_REAL_DOUBLE
    h = 1.0e-7 * p->req.w_max;
#endif
    if (k == 0u) {
        st = pa_residual(p, p->x, p->s_t, p->r);
        if (st == GS_PENDING) { return 1; }
        if (st != GS_OK) { pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE); return 0; }
        p->rn = gsv_norm(p->r);
        p->fd_k = 1u;
        return 0;
    }
    gs_copy(p->x, xh, 3u);
    xh[k - 1u] += h;
    st = pa_residual(p, xh, p->s_t, rh);
    if (st == GS_PENDING) { return 1; }
    if (st != GS_OK) { pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE); return 0; }
    p->jac[0 + (k - 1u)] = (rh[0] - p->r[0]) / h;
    p->jac[3 + (k - 1u)] = (rh[1] - p->r[1]) / h;
    p->jac[6 + (k - 1u)] = (rh[2] - p->r[2]) / h;
    if (k == 3u) {
        p->stage = GS_PLAN_ASYM_STAGE_NEWTON;
        p->newton_k = 0u;
    } else {
        p->fd_k = k + 1u;
    }
    return 0;
}

/* Halve the continuation step from the last accepted point; recompute the Jacobian. */
static void pa_backtrack(gs_asym_planner_t *p)
{
    p->ds *= GS_R(0.5);
    if (p->ds < GS_R(1.0) / (gs_real_t)GS_PLAN_ASYM_DS_DIV) {
        pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE);
        return;
    }
    gs_copy(p->x_acc, p->x, 3u);
    p->s_t = gs_min(GS_R(1.0), p->s + p->ds);
    p->fd_k = 0u;
    p->ev_stage = 0;
    p->ev_site = 0;
    p->stage = GS_PLAN_ASYM_STAGE_JACOBIAN;
}

/* One Newton step at s_t (or, converged, the move to the next s); nonzero while its
 * evaluation is in progress (p->ev_site: 1 the residual at the next s, 2 at the trial point
 * p->ev_x = x - p->ev_d). */
static int pa_newton(gs_asym_planner_t *p)
{
    gs_real_t xn[3], rn_v[3], rn, dx2, jd[3];
    const gs_real_t *d = p->ev_d;
    gs_status_t st;
    int32_t i;
    if (p->ev_site == 0) {
        if (p->rn <= pa_tol(p->s_t)) {
            /* converged at s_t */
            p->s = p->s_t;
            gs_copy(p->x, p->x_acc, 3u);
            if (p->s >= GS_R(1.0)) {
                p->stage = GS_PLAN_ASYM_STAGE_CHECK;
                p->check_k = 0u;
                p->margin = GS_R(0.0);
                return 0;
            }
            p->ds = gs_min(GS_R(2.0) * p->ds, GS_R(1.0) - p->s);
            p->s_t = gs_min(GS_R(1.0), p->s + p->ds);
            p->ev_site = 1;
        } else {
            if (p->newton_k >= GS_PLAN_ASYM_NEWTON_MAX || pa_solve3(p->jac, p->r, p->ev_d) != 0) { pa_backtrack(p); return 0; }
            for (i = 0; i < 3; ++i) { p->ev_x[i] = p->x[i] - p->ev_d[i]; }
            p->newton_k++;
            p->iterations++;
            p->ev_site = 2;
        }
    }
    if (p->ev_site == 1) {
        st = pa_residual(p, p->x, p->s_t, p->r);
        if (st == GS_PENDING) { return 1; }
        p->ev_site = 0;
        if (st != GS_OK) { pa_backtrack(p); return 0; }
        p->rn = gsv_norm(p->r);
        p->newton_k = 0u;
        return 0;
    }
    st = pa_residual(p, p->ev_x, p->s_t, rn_v);
    if (st == GS_PENDING) { return 1; }
    p->ev_site = 0;
    if (st != GS_OK) { pa_backtrack(p); return 0; }
    gs_copy(p->ev_x, xn, 3u);
    rn = gsv_norm(rn_v);
    if (!(rn < p->rn)) { pa_backtrack(p); return 0; }
    /* Broyden: jac += ((r_new - r) - jac dx) dx^T / dx.dx, dx = -d */
    dx2 = gsv_dot(d, d);
    if (dx2 > GS_R(0.0)) {
        for (i = 0; i < 3; ++i) {
            jd[i] = (rn_v[i] - p->r[i]) + (p->jac[3 * i] * d[0] + p->jac[3 * i + 1] * d[1] + p->jac[3 * i + 2] * d[2]);
        }
        for (i = 0; i < 3; ++i) {
            p->jac[3 * i] -= jd[i] * d[0] / dx2;
            p->jac[3 * i + 1] -= jd[i] * d[1] / dx2;
            p->jac[3 * i + 2] -= jd[i] * d[2] / dx2;
        }
    }
    gs_copy(xn, p->x, 3u);
    gs_copy(rn_v, p->r, 3u);
    p->rn = rn;
    return 0;
}

/* Final check of the root at s = 1: unit 0 sets up the motion, then chunks of samples. */
static int pa_check(gs_asym_planner_t *p)
{
    gs_real_t q[4], qb[4], d[3], c, ang, mg;
    gs_asym_cfg_t cfg;
    gs_status_t st;
    uint32_t k, end;
    int32_t i;
    if (p->check_k == 0u) {
        /* the motion's set-up, a stage per call (p->ev_stage) */
        if (p->ev_stage == 0) {
            if (gsv_norm(p->x) > p->req.w_max) {
                p->last_error = (int32_t)GS_ERR_NO_FEASIBLE_PLAN;
                pa_fail_seed(p, (int32_t)GS_ERR_NO_FEASIBLE_PLAN);
                return 0;
            }
            for (i = 0; i < 3; ++i) { cfg.J[i] = p->req.J[i]; cfg.w0[i] = p->x[i]; }
            gs_copy(p->req.q_i, cfg.q_i, 4u);
            p->evaluations++;
            st = gsa_init_begin(&p->mot, &cfg, 0);
            if (st == GS_PENDING) { p->ev_stage = 1; return 1; }
        } else {
            st = gsa_init_next(&p->mot);
            if (st == GS_PENDING) { return 1; }
            p->ev_stage = 0;
        }
        if (st != GS_OK) { pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE); return 0; } /* GCOVR_EXCL_BR_LINE COV-102 */
        p->check_k = 1u;
        if (p->req.cone.kind == GS_CONE_NONE) { p->check_k = GS_PLAN_ASYM_CHECK_POINTS + 1u; }
        return 0;
    }
    if (p->check_k <= GS_PLAN_ASYM_CHECK_POINTS) {
        end = p->check_k + GS_PLAN_ASYM_CHUNK;
        if (end > GS_PLAN_ASYM_CHECK_POINTS + 1u) { end = GS_PLAN_ASYM_CHECK_POINTS + 1u; } /* GCOVR_EXCL_BR_LINE COV-23 */
        for (k = p->check_k; k < end; ++k) {
            gs_real_t t = p->req.T * ((gs_real_t)k - GS_R(1.0)) / ((gs_real_t)GS_PLAN_ASYM_CHECK_POINTS - GS_R(1.0)); /* k >= 1 */
            st = gs_asym_eval(&p->mot, t, q, 0);
            if (st != GS_OK) { pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE); return 0; }
            gsq_rotate(q, p->req.cone.boresight_B, d);
            c = gs_clamp(gsv_dot(d, p->req.cone.axis_R), GS_R(-1.0), GS_R(1.0));
            ang = gs_acos(c);
            mg = (p->req.cone.kind == GS_CONE_KEEP_OUT) ? ang - p->req.cone.half_angle : p->req.cone.half_angle - ang;
            if (k == 1u || mg < p->margin) { p->margin = mg; }
        }
        p->check_k = end;
        return 0;
    }
    /* attitude at T (a piece a call: p->ev_stage 0 begins, 1 continues), energy, cone verdict */
    if (p->ev_stage == 0) {
        st = gsa_eval_begin(&p->mot, &p->mot.ev, p->req.T);
        if (st == GS_PENDING) { p->ev_stage = 1; return 1; } /* GCOVR_EXCL_BR_LINE COV-102 */
    } else {
        st = gsa_eval_next(&p->mot, &p->mot.ev, q, 0);
        if (st == GS_PENDING) { return 1; }
        p->ev_stage = 0;
    }
    if (st != GS_OK) { pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE); return 0; } /* GCOVR_EXCL_BR_LINE COV-102 */
    gs_copy(p->req.q_f, qb, 4u);
    {
        gs_real_t dq = gs_fabs(gsq_dot4(q, qb));
        gs_real_t vx[3], e[4], qc[4];
        gsq_conj(q, qc);
        gsq_mul(qc, qb, e);
        vx[0] = e[1]; vx[1] = e[2]; vx[2] = e[3];
        ang = GS_R(2.0) * gs_atan2(gsv_norm(vx), dq);
    }
    if (!(ang <= GS_PLAN_ASYM_ANGLE_TOL)) { pa_fail_seed(p, (int32_t)GS_ERR_NO_CONVERGENCE); return 0; } /* GCOVR_EXCL_BR_LINE COV-103 */
    if (p->req.cone.kind != GS_CONE_NONE && p->margin < GS_R(0.0)) {
        p->last_error = (int32_t)GS_ERR_NO_FEASIBLE_PLAN;
        pa_fail_seed(p, (int32_t)GS_ERR_NO_FEASIBLE_PLAN);
        return 0;
    }
    p->roots++;
    if (!p->have_best || p->mot.energy < p->best.energy) {
        p->have_best = 1;
        gs_copy(p->x, p->best.w0, 3u);
        gs_copy(q, p->best.q_T, 4u);
        p->best.angle_error = ang;
        p->best.energy = p->mot.energy;
        p->best.cone_margin = (p->req.cone.kind == GS_CONE_NONE) ? GS_R(0.0) : p->margin;
    }
    pa_fail_seed(p, p->last_error); /* next seed (not a failure: the status is kept) */
    return 0;
}

/* the search is over (stage DONE): the final status, and the plan's counters when there is one */
static gs_status_t pa_finish(gs_asym_planner_t *p)
{
    p->status = (p->have_best != 0) ? (int32_t)GS_OK : p->last_error;
    if (p->have_best != 0) {
        p->best.roots_found = p->roots;
        p->best.iterations = p->iterations;
        p->best.evaluations = p->evaluations;
    }
    return (gs_status_t)p->status;
}

gs_status_t gs_asym_planner_resume(gs_asym_planner_t *p, uint32_t budget)
{
    uint32_t spent = 0u, cost;
    int pend;
    if (p == 0) { return GS_ERR_NULL; }
    if (p->started != 1) { return GS_ERR_NOT_INIT; }
    if (p->status != (int32_t)GS_PENDING) { return (gs_status_t)p->status; }
    if (budget == 0u) { return GS_ERR_RANGE; }
    while (spent < budget) {
        if (p->stage == GS_PLAN_ASYM_STAGE_DONE) { return pa_finish(p); }
        if (p->work_used >= GS_PLAN_ASYM_CAP) {
            p->status = (int32_t)GS_ERR_WORK_CAP;
            return GS_ERR_WORK_CAP;
        }
        cost = GS_PLAN_ASYM_STAGE_UNITS;
        pend = 0;
        if (p->stage == GS_PLAN_ASYM_STAGE_SEED) {
            /* the seed planner's units do not count against GS_PLAN_ASYM_CAP (it has its own) */
            spent += pa_seed(p, budget - spent);
            continue;
        }
        switch (p->stage) {
        case GS_PLAN_ASYM_STAGE_JACOBIAN: pend = pa_jacobian(p); break;
        case GS_PLAN_ASYM_STAGE_NEWTON: pend = pa_newton(p); break;
        case GS_PLAN_ASYM_STAGE_CHECK: pend = pa_check(p); break;
        default: p->stage = GS_PLAN_ASYM_STAGE_DONE; break;
        }
        /* the cap counts steps of the continuation and check; the budget their stages */
        if (pend == 0) { p->work_used += 1u; }
        p->sub_used += cost;
        spent += cost;
    }
    /* a stage that ended the search with the budget's last units reports its result now, not
     * GS_PENDING in stage DONE (found by fuzz_plan_asym, double build) */
    if (p->stage == GS_PLAN_ASYM_STAGE_DONE) { return pa_finish(p); }
    return GS_PENDING;
}

gs_status_t gs_asym_planner_progress(const gs_asym_planner_t *p, gs_asym_plan_progress_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->started != 1) { return GS_ERR_NOT_INIT; }
    out->work_used = p->sub_used + p->seed_work;
    out->work_cap = GS_PLAN_ASYM_CAP * GS_PLAN_ASYM_UNIT_STAGES * GS_PLAN_ASYM_STAGE_UNITS + GS_PLAN_ASYM_SEEDS * GS_PLAN_CAP_NATURAL;
    out->stage = p->stage;
    out->roots = p->roots;
    return GS_OK;
}

gs_status_t gs_asym_planner_result(const gs_asym_planner_t *p, gs_plan_asym_out_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->started != 1) { return GS_ERR_NOT_INIT; }
    if (p->status != (int32_t)GS_OK) { return (gs_status_t)p->status; }
    *out = p->best;
    return GS_OK;
}

gs_status_t gs_plan_asym(const gs_plan_asym_req_t *req, gs_plan_asym_out_t *out)
{
    gs_asym_planner_t p;
    gs_status_t st;
    if (req == 0 || out == 0) { return GS_ERR_NULL; }
    st = gs_asym_planner_begin(&p, req);
    if (st != GS_OK) { return st; }
    st = gs_asym_planner_resume(&p, GS_PLAN_ASYM_WORK_MAX);
    if (st == GS_PENDING) { st = gs_asym_planner_resume(&p, GS_PLAN_ASYM_STEP_UNITS_MAX); } /* GCOVR_EXCL_BR_LINE COV-27 */
    if (st != GS_OK) { return (st == GS_PENDING) ? GS_ERR_WORK_CAP : st; } /* GCOVR_EXCL_BR_LINE COV-27 */
    return gs_asym_planner_result(&p, out);
}
