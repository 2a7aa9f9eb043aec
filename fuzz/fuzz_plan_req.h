/* Shared by fuzz_plan.c and fuzz_planner.c: fuzzed planner requests and the invariants of a
 * GS_OK plan (see fuzz_plan.c). */
#ifndef GEOSLEW_FUZZ_PLAN_REQ_H
#define GEOSLEW_FUZZ_PLAN_REQ_H

#include "fuzz_common.h"

#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/quat.h"
#include "geoslew/spin.h"

#define MISS_MAX 1.0e-3

static void read_cone(fz_t *f, gs_cone_t *c)
{
    const uint8_t k = fz_u8(f);
    c->kind = (k < 0xC0u) ? 0 : (int32_t)(k % 4u);   /* mostly unconstrained; 3 is unknown */
    fz_reals(f, c->boresight_B, 3);
    fz_reals(f, c->axis_R, 3);
    c->half_angle = fz_real(f);
}

static gs_real_t read_T(fz_t *f)
{
    return (fz_u8(f) & 1u) ? fz_pos(f) : (gs_real_t)(1.0 + (double)fz_u16(f) * (500.0 / 65535.0));
}

static gs_real_t read_wmax(fz_t *f)
{
    return (fz_u8(f) & 1u) ? fz_pos(f) : (gs_real_t)(1e-3 + (double)fz_u16(f) * (0.5 / 65535.0));
}

static void read_natural(fz_t *f, gs_plan_natural_req_t *r)
{
    memset(r, 0, sizeof *r);
    r->J1 = fz_pos(f);
    r->Js = fz_pos(f);
    fz_quat(f, r->q_i);
    fz_quat(f, r->q_f);
    r->T = read_T(f);
    r->w_max = read_wmax(f);
    read_cone(f, &r->cone);
}

/** Invariants of a GS_OK natural-motion plan. */
static void check_natural(const gs_plan_natural_req_t *r, const gs_plan_natural_out_t *o)
{
    FZ_FINITE(o->w0, 3);
    FZ_FINITE(o->q_T, 4);
    FZ_CHECK(fz_norm(o->w0, 3) <= (double)r->w_max * (1.0 + 1e-5), "|w0| %g > w_max %g", fz_norm(o->w0, 3), (double)r->w_max);
    FZ_CHECK(fz_unit(o->q_T, 1e-4), "q_T not unit");
    FZ_CHECK(fz_finite(o->angle_error) && o->angle_error >= 0, "angle_error %g", (double)o->angle_error);
#ifdef GS_PLAN_ANGLE_TOL
    FZ_CHECK(o->angle_error <= GS_PLAN_ANGLE_TOL, "angle_error %g above GS_PLAN_ANGLE_TOL", (double)o->angle_error);
#endif
    FZ_CHECK(fz_finite(o->energy) && o->energy >= 0, "energy %g", (double)o->energy);
    FZ_CHECK(fz_finite(o->cone_margin), "cone margin %g", (double)o->cone_margin);
    if (r->cone.kind != 0) { FZ_CHECK(o->cone_margin >= 0, "GS_OK plan violates the cone: margin %g", (double)o->cone_margin); }
    /* plan.h: roots_found >= 1 on GS_OK (the rest plan, w0 = 0 and q_i = +-q_f, counts 1) */
    FZ_CHECK(o->roots_found >= 1u, "GS_OK with no root (T %a w_max %a, q_i %a %a %a %a, q_f %a %a %a %a)", (double)r->T, (double)r->w_max,
             (double)r->q_i[0], (double)r->q_i[1], (double)r->q_i[2], (double)r->q_i[3], (double)r->q_f[0], (double)r->q_f[1], (double)r->q_f[2], (double)r->q_f[3]);
    {
        /* re-fly with the reference module */
        gs_natural_cfg_t nc;
        gs_natural_t nm;
        gs_real_t q[4], ang;
        nc.J1 = r->J1; nc.Js = r->Js;
        memcpy(nc.w0, o->w0, sizeof nc.w0);
        memcpy(nc.q_i, r->q_i, sizeof nc.q_i);
        if (gs_natural_init(&nm, &nc) == GS_OK && gs_natural_eval(&nm, r->T, q, 0) == GS_OK &&
            gs_quat_angle(q, r->q_f, &ang) == GS_OK) {
            FZ_CHECK(ang <= MISS_MAX, "GS_OK natural plan misses q_f by %g rad (reported %g; J1 %a Js %a T %a w_max %a w0 %a %a %a t_max %a)",
                     (double)ang, (double)o->angle_error, (double)r->J1, (double)r->Js, (double)r->T, (double)r->w_max,
                     (double)o->w0[0], (double)o->w0[1], (double)o->w0[2], (double)nm.motion.t_max);
        }
    }
}

static void read_spin(fz_t *f, gs_plan_spin_req_t *r)
{
    const uint8_t mode = fz_u8(f);
    memset(r, 0, sizeof *r);
    r->J[0] = fz_pos(f); r->J[1] = fz_pos(f); r->J[2] = fz_pos(f);
    r->v = (fz_u8(f) & 1u) ? fz_real(f) : (gs_real_t)((double)(int16_t)fz_u16(f) * (0.5 / 32768.0));
    fz_quat(f, r->q_i);
    r->target = (mode & 0x40u) ? ((mode & 0x20u) ? 2 : 1) : 0;
    fz_quat(f, r->q_f);
    fz_reals(f, r->axis_R, 3);
    r->T = read_T(f);
    r->w_max = read_wmax(f);
    r->v_free = ((mode & 0x0Fu) == 1u) ? 1 : 0;
    read_cone(f, &r->cone);
    r->cost = (mode & 0x80u) ? 1 : (((mode & 0x0Fu) == 2u) ? 5 : 0);
    fz_reals(f, r->w_start, 3);
    fz_reals(f, r->w_end, 3);
}

/** Invariants of a GS_OK spin-repointing plan. */
static void check_spin(const gs_plan_spin_req_t *r, const gs_plan_spin_out_t *o)
{
    FZ_CHECK(fz_finite(o->v) && fz_finite(o->zeta) && fz_finite(o->psi) && fz_finite(o->beta), "parameters finite");
    FZ_FINITE(o->q_T, 4);
    FZ_CHECK(o->zeta >= 0, "zeta %g", (double)o->zeta);
    FZ_CHECK(sqrt((double)o->v * o->v + (double)o->zeta * o->zeta) <= (double)r->w_max * (1.0 + 1e-5),
             "|w| %g > w_max %g (v %a zeta %a, v_free %d target %d J %a %a %a T %a)", sqrt((double)o->v * o->v + (double)o->zeta * o->zeta), (double)r->w_max,
             (double)o->v, (double)o->zeta, (int)r->v_free, (int)r->target, (double)r->J[0], (double)r->J[1], (double)r->J[2], (double)r->T);
    if (!r->v_free) { FZ_CHECK(o->v == r->v, "v %g changed to %g", (double)r->v, (double)o->v); }
    FZ_CHECK(fz_unit(o->q_T, 1e-4), "q_T not unit");
    FZ_CHECK(fz_finite(o->angle_error) && o->angle_error >= 0, "angle_error %g", (double)o->angle_error);
#ifdef GS_PLAN_ANGLE_TOL
    FZ_CHECK(o->angle_error <= GS_PLAN_ANGLE_TOL, "angle_error %g above GS_PLAN_ANGLE_TOL", (double)o->angle_error);
#endif
    FZ_CHECK(fz_finite(o->F2) && o->F2 >= 0 && fz_finite(o->effort) && o->effort >= 0, "F2 %g effort %g", (double)o->F2, (double)o->effort);
    FZ_CHECK(fz_finite(o->cone_margin), "cone margin");
    if (r->cone.kind != 0) { FZ_CHECK(o->cone_margin >= 0, "GS_OK spin plan violates the cone: margin %g", (double)o->cone_margin); }
    /* plan.h: roots_found >= 1 on GS_OK (the pure spin about body x counts 1) */
    FZ_CHECK(o->roots_found >= 1u, "GS_OK with no root (T %a w_max %a, q_i %a %a %a %a, q_f %a %a %a %a)", (double)r->T, (double)r->w_max,
             (double)r->q_i[0], (double)r->q_i[1], (double)r->q_i[2], (double)r->q_i[3], (double)r->q_f[0], (double)r->q_f[1], (double)r->q_f[2], (double)r->q_f[3]);
    {
        gs_spin_cfg_t sc;
        gs_spin_t sp;
        gs_real_t q[4], ang;
        sc.v = o->v; sc.zeta = o->zeta; sc.psi = o->psi; sc.beta = o->beta;
        memcpy(sc.q_i, r->q_i, sizeof sc.q_i);
        if (gs_spin_init(&sp, &sc) == GS_OK && gs_spin_eval(&sp, r->T, q, 0) == GS_OK) {
            if (r->target == 0) {
                if (gs_quat_angle(q, r->q_f, &ang) == GS_OK) {
                    FZ_CHECK(ang <= MISS_MAX, "GS_OK spin plan misses q_f by %g rad (reported %g)", (double)ang, (double)o->angle_error);
                }
            } else {
                const gs_real_t ex[3] = {1, 0, 0};
                gs_real_t bx[3];
                const double an = fz_norm(r->axis_R, 3);
                if (gs_quat_rotate(q, ex, bx) == GS_OK && an > 0 && isfinite(an)) {
                    const double c = ((double)bx[0] * r->axis_R[0] + (double)bx[1] * r->axis_R[1] + (double)bx[2] * r->axis_R[2]) / an;
                    const double e = acos(fmin(1.0, fmax(-1.0, c / fz_norm(bx, 3))));
                    FZ_CHECK(e <= MISS_MAX + 1e-3, "GS_OK axis plan misses the axis by %g rad (reported %g; J %a %a %a v %a T %a w_max %a axis %a %a %a -> v %a zeta %a psi %a beta %a q_T %a %a %a %a)",
                             e, (double)o->angle_error, (double)r->J[0], (double)r->J[1], (double)r->J[2], (double)r->v, (double)r->T, (double)r->w_max,
                             (double)r->axis_R[0], (double)r->axis_R[1], (double)r->axis_R[2], (double)o->v, (double)o->zeta, (double)o->psi, (double)o->beta,
                             (double)o->q_T[0], (double)o->q_T[1], (double)o->q_T[2], (double)o->q_T[3]);
                }
            }
        }
    }
}

#endif /* GEOSLEW_FUZZ_PLAN_REQ_H */
