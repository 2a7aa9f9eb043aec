/* plan.h: gs_plan_natural and gs_plan_spin on fuzzed requests (inertia, attitudes, T,
 * w_max, cones, targets, v free, cost, join/leave rates). Invariants: a known status;
 * *out untouched on error; a GS_OK plan finite and in range: rates within w_max, q_T unit,
 * angle_error >= 0 (and within GS_PLAN_ANGLE_TOL where plan.h documents one), energy / F2 /
 * effort >= 0, cone margin >= 0 under a cone, at least one root; and the plan re-flown by
 * the public reference modules (gs_natural / gs_spin, independent of the planner's own
 * forward model) reaches the target within 1e-3 rad (the review's slender-body misses were
 * up to pi). Bounded time: the campaign's -timeout (FUZZ_TIMEOUT s) turns a hang into a
 * finding; with the resumable planner (GS_PLAN_CAP_*) the work is checked against its cap
 * in fuzz_planner.c. */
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

static void natural(fz_t *f)
{
    gs_plan_natural_req_t req;
    gs_plan_natural_out_t out;
    fz_guard_t g;
    gs_status_t s;
    memset(&req, 0, sizeof req);
    req.J1 = fz_pos(f);
    req.Js = fz_pos(f);
    fz_quat(f, req.q_i);
    fz_quat(f, req.q_f);
    req.T = read_T(f);
    req.w_max = read_wmax(f);
    read_cone(f, &req.cone);
    fz_reals(f, (gs_real_t *)&out, 8);
    fz_guard(&g, &out, sizeof out);
    s = gs_plan_natural(&req, &out);
    FZ_STATUS(s);
    if (s != GS_OK) { FZ_UNTOUCHED(&g, s); return; }
    FZ_FINITE(out.w0, 3);
    FZ_FINITE(out.q_T, 4);
    FZ_CHECK(fz_norm(out.w0, 3) <= (double)req.w_max * (1.0 + 1e-5), "|w0| %g > w_max %g", fz_norm(out.w0, 3), (double)req.w_max);
    FZ_CHECK(fz_unit(out.q_T, 1e-4), "q_T not unit");
    FZ_CHECK(fz_finite(out.angle_error) && out.angle_error >= 0, "angle_error %g", (double)out.angle_error);
#ifdef GS_PLAN_ANGLE_TOL
    FZ_CHECK(out.angle_error <= GS_PLAN_ANGLE_TOL, "angle_error %g above GS_PLAN_ANGLE_TOL", (double)out.angle_error);
#endif
    FZ_CHECK(fz_finite(out.energy) && out.energy >= 0, "energy %g", (double)out.energy);
    FZ_CHECK(fz_finite(out.cone_margin), "cone margin %g", (double)out.cone_margin);
    if (req.cone.kind != 0) { FZ_CHECK(out.cone_margin >= 0, "GS_OK plan violates the cone: margin %g", (double)out.cone_margin); }
    FZ_CHECK(out.roots_found >= 1u, "GS_OK with no root");
    {
        /* re-fly with the reference module */
        gs_natural_cfg_t nc;
        gs_natural_t nm;
        gs_real_t q[4], ang;
        nc.J1 = req.J1; nc.Js = req.Js;
        memcpy(nc.w0, out.w0, sizeof nc.w0);
        memcpy(nc.q_i, req.q_i, sizeof nc.q_i);
        if (gs_natural_init(&nm, &nc) == GS_OK && gs_natural_eval(&nm, req.T, q, 0) == GS_OK &&
            gs_quat_angle(q, req.q_f, &ang) == GS_OK) {
            FZ_CHECK(ang <= MISS_MAX, "GS_OK natural plan misses q_f by %g rad (reported %g)", (double)ang, (double)out.angle_error);
        }
    }
}

static void spin(fz_t *f)
{
    gs_plan_spin_req_t req;
    gs_plan_spin_out_t out;
    fz_guard_t g;
    gs_status_t s;
    const uint8_t mode = fz_u8(f);
    memset(&req, 0, sizeof req);
    req.J[0] = fz_pos(f); req.J[1] = fz_pos(f); req.J[2] = fz_pos(f);
    req.v = (fz_u8(f) & 1u) ? fz_real(f) : (gs_real_t)((double)(int16_t)fz_u16(f) * (0.5 / 32768.0));
    fz_quat(f, req.q_i);
    req.target = (mode & 0x40u) ? ((mode & 0x20u) ? 2 : 1) : 0;
    fz_quat(f, req.q_f);
    fz_reals(f, req.axis_R, 3);
    req.T = read_T(f);
    req.w_max = read_wmax(f);
    req.v_free = ((mode & 0x0Fu) == 1u) ? 1 : 0;
    read_cone(f, &req.cone);
    req.cost = (mode & 0x80u) ? 1 : (((mode & 0x0Fu) == 2u) ? 5 : 0);
    fz_reals(f, req.w_start, 3);
    fz_reals(f, req.w_end, 3);
    fz_reals(f, (gs_real_t *)&out, 8);
    fz_guard(&g, &out, sizeof out);
    s = gs_plan_spin(&req, &out);
    FZ_STATUS(s);
    if (s != GS_OK) { FZ_UNTOUCHED(&g, s); return; }
    FZ_CHECK(fz_finite(out.v) && fz_finite(out.zeta) && fz_finite(out.psi) && fz_finite(out.beta), "parameters finite");
    FZ_FINITE(out.q_T, 4);
    FZ_CHECK(out.zeta >= 0, "zeta %g", (double)out.zeta);
    FZ_CHECK(sqrt((double)out.v * out.v + (double)out.zeta * out.zeta) <= (double)req.w_max * (1.0 + 1e-5),
             "|w| %g > w_max %g", sqrt((double)out.v * out.v + (double)out.zeta * out.zeta), (double)req.w_max);
    if (!req.v_free) { FZ_CHECK(out.v == req.v, "v %g changed to %g", (double)req.v, (double)out.v); }
    FZ_CHECK(fz_unit(out.q_T, 1e-4), "q_T not unit");
    FZ_CHECK(fz_finite(out.angle_error) && out.angle_error >= 0, "angle_error %g", (double)out.angle_error);
#ifdef GS_PLAN_ANGLE_TOL
    FZ_CHECK(out.angle_error <= GS_PLAN_ANGLE_TOL, "angle_error %g above GS_PLAN_ANGLE_TOL", (double)out.angle_error);
#endif
    FZ_CHECK(fz_finite(out.F2) && out.F2 >= 0 && fz_finite(out.effort) && out.effort >= 0, "F2 %g effort %g", (double)out.F2, (double)out.effort);
    FZ_CHECK(fz_finite(out.cone_margin), "cone margin");
    if (req.cone.kind != 0) { FZ_CHECK(out.cone_margin >= 0, "GS_OK spin plan violates the cone: margin %g", (double)out.cone_margin); }
    FZ_CHECK(out.roots_found >= 1u, "GS_OK with no root");
    {
        gs_spin_cfg_t sc;
        gs_spin_t sp;
        gs_real_t q[4], ang;
        sc.v = out.v; sc.zeta = out.zeta; sc.psi = out.psi; sc.beta = out.beta;
        memcpy(sc.q_i, req.q_i, sizeof sc.q_i);
        if (gs_spin_init(&sp, &sc) == GS_OK && gs_spin_eval(&sp, req.T, q, 0) == GS_OK) {
            if (req.target == 0) {
                if (gs_quat_angle(q, req.q_f, &ang) == GS_OK) {
                    FZ_CHECK(ang <= MISS_MAX, "GS_OK spin plan misses q_f by %g rad (reported %g)", (double)ang, (double)out.angle_error);
                }
            } else {
                const gs_real_t ex[3] = {1, 0, 0};
                gs_real_t bx[3];
                const double an = fz_norm(req.axis_R, 3);
                if (gs_quat_rotate(q, ex, bx) == GS_OK && an > 0 && isfinite(an)) {
                    const double c = ((double)bx[0] * req.axis_R[0] + (double)bx[1] * req.axis_R[1] + (double)bx[2] * req.axis_R[2]) / an;
                    const double e = acos(fmin(1.0, fmax(-1.0, c / fz_norm(bx, 3))));
                    FZ_CHECK(e <= MISS_MAX + 1e-3, "GS_OK axis plan misses the axis by %g rad (reported %g)", e, (double)out.angle_error);
                }
            }
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    if (fz_u8(&f) & 1u) { spin(&f); } else { natural(&f); }
    return 0;
}
