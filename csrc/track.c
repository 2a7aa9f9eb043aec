/* PD tracking law with actuator limits and coast switch (see include/geoslew/track.h). */
#include "geoslew/track.h"

#include <stddef.h>
#include <string.h>

#include "quat_inline.h"
#include "track_internal.h"

#define GS_TRACK_MAGIC 0x7A4C3B01u

/* The integrator's configuration (track.h): k_i >= 0, 0 <= i_max <= u_max, i_zone >= 0,
 * and a positive bound and zone whenever the integrator is on. Finite values checked by the caller. */
static gs_status_t track_check_integral(const gs_track_cfg_t *cfg)
{
    if (cfg->k_i < GS_R(0.0) || cfg->i_max < GS_R(0.0) || cfg->i_zone < GS_R(0.0) ||
        cfg->i_max > cfg->u_max ||
        (cfg->k_i > GS_R(0.0) && (!(cfg->i_max > GS_R(0.0)) || !(cfg->i_zone > GS_R(0.0))))) {
        return GS_ERR_RANGE;
    }
    return GS_OK;
}

/* Integral action with anti-windup (track.h, docs/derivations.md §7): update z from the
 * short-way error vector sq (= s q_e,vec) and the rate error we over dt, then the integral
 * torque u_int. The
 * state z is bounded by z_max_i = i_max / (k_i J_i), so |u_int_i| <= i_max. Runs only with
 * k_i > 0, the error angle below i_zone and the torque on (not coasting); an axis whose last
 * command was limited keeps z_i unless the update shrinks |z_i|. */
static void track_integral(const gs_track_t *tr, const gs_real_t sq[3], const gs_real_t we[3],
                           gs_real_t angle_err, int32_t coasting, gs_real_t dt, gs_real_t z[3], gs_real_t u_int[3])
{
    const gs_track_cfg_t *cfg = &tr->cfg;
    gs_real_t zn, zmax, disc, r, c = GS_R(0.0);
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        z[i] = tr->z[i];
        u_int[i] = GS_R(0.0);
    }
    if (!gs_lt(GS_R(0.0), cfg->k_i)) { return; }
    /* slowest root r of the PD loop theta'' + k_w theta' + k_q/2 theta = 0; the integrand
     * s q_e + w_e / (2 r) vanishes along that mode (no windup on the approach) */
    disc = cfg->k_w * cfg->k_w - GS_R(2.0) * cfg->k_q;
    r = GS_R(0.5) * (cfg->k_w - ((disc > GS_R(0.0)) ? gs_sqrt(disc) : GS_R(0.0)));
    if (r > GS_R(0.0)) { c = GS_R(0.5) / r; }
    for (i = 0u; i < 3u; ++i) {
        zmax = cfg->i_max / (cfg->k_i * cfg->J[i]);
        if (coasting == 0 && gs_lt(angle_err, cfg->i_zone)) {
            zn = z[i] + (sq[i] + c * we[i]) * dt;
            if ((((uint32_t)tr->limited_prev >> i) & 1u) == 0u || gs_fabs(zn) < gs_fabs(z[i])) {
                z[i] = gs_clamp_finite(zn, -zmax, zmax);
            }
        }
        u_int[i] = -cfg->k_i * cfg->J[i] * z[i];
    }
}

/* gs_track_cfg_t is GST_CFG_REALS reals and nothing else (asserted): its finiteness is one
 * loop over them (read through memcpy: the run spans every member) instead of an inlined
 * test per field (flash of the flight images). */
#define GST_CFG_REALS 12u
_Static_assert(sizeof(gs_track_cfg_t) == GST_CFG_REALS * sizeof(gs_real_t) &&
               offsetof(gs_track_cfg_t, i_zone) == (GST_CFG_REALS - 1u) * sizeof(gs_real_t),
               "gs_track_cfg_t must be GST_CFG_REALS consecutive reals");

gs_status_t gs_track_check_cfg(const gs_track_cfg_t *cfg)
{
    if (cfg == 0) { return GS_ERR_NULL; }
    if (!gsq_reals_finite_at(cfg, GST_CFG_REALS)) { return GS_ERR_NONFINITE; }
    if (!(cfg->J[0] > GS_R(0.0)) || !(cfg->J[1] > GS_R(0.0)) || !(cfg->J[2] > GS_R(0.0))) {
        return GS_ERR_INERTIA;
    }
    /* the largest PD torque, J_i (2 GS_RATE_MAX k_w + k_q) (|w_e,i| <= 2 GS_RATE_MAX,
     * |q_e,i| <= 1), with a factor 2 of margin, must be finite: no accepted configuration
     * can give a non-finite torque (review finding: J0 = FLT_MAX, k_w = 10 gave u = -Inf) */
    if (!gs_isfinite(GS_R(2.0) * gs_max(cfg->J[0], gs_max(cfg->J[1], cfg->J[2])) *
                     (GS_R(2.0) * GS_RATE_MAX * cfg->k_w + cfg->k_q))) {
        return GS_ERR_RANGE;
    }
    if (cfg->k_w < GS_R(0.0) || cfg->k_q < GS_R(0.0) || !(cfg->u_max > GS_R(0.0)) ||
        !(cfg->du_max > GS_R(0.0)) || cfg->coast_off < GS_R(0.0) || cfg->coast_on < cfg->coast_off) {
        return GS_ERR_RANGE;
    }
    return track_check_integral(cfg);
}

/* The PD law itself (eq 4.80, short way), on validated unit quaternions and finite rates. */
static void track_law(const gs_track_cfg_t *cfg, const gs_real_t q[4], const gs_real_t w[3],
                      const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t u[3],
                      gs_real_t *w_err, gs_real_t *angle_err, gs_real_t sq[3], gs_real_t we_out[3])
{
    gs_real_t qdc[4], qe[4], we[3], kq, vn;
    uint32_t i;
    gsq_conj(q_d, qdc);
    gsq_mul_unit(qdc, q, qe);
    kq = (qe[0] < GS_R(0.0)) ? -cfg->k_q : cfg->k_q;
    for (i = 0u; i < 3u; ++i) { we[i] = w[i] - w_d[i]; }
    for (i = 0u; i < 3u; ++i) {
        u[i] = -cfg->J[i] * (cfg->k_w * we[i] + kq * qe[i + 1u]);
    }
    if (w_err != 0) { *w_err = gsv_norm(we); }
    if (angle_err != 0) {
        vn = gsv_norm(&qe[1]);
        *angle_err = GS_R(2.0) * gs_atan2_unit(vn, gs_fabs(qe[0]));
    }
    if (sq != 0) {
        for (i = 0u; i < 3u; ++i) { sq[i] = (qe[0] < GS_R(0.0)) ? -qe[i + 1u] : qe[i + 1u]; }
    }
    if (we_out != 0) { gs_copy(we, we_out, 3u); }
}

/* Validate the law's inputs: unit q, q_d (re-normalised into qn, qdn), finite w, w_d
 * within GS_RATE_MAX. */
static gs_status_t track_inputs(const gs_real_t q[4], const gs_real_t w[3], const gs_real_t q_d[4],
                                const gs_real_t w_d[3], gs_real_t qn[4], gs_real_t qdn[4])
{
    gs_status_t st;
    if (q == 0 || w == 0 || q_d == 0 || w_d == 0) { return GS_ERR_NULL; }
    st = gsq_check_unit(q, qn);
    if (st == GS_OK) { st = gsq_check_unit(q_d, qdn); }
    if (st != GS_OK) { return st; }
    if (!gs_all_finite(w, 3u) || !gs_all_finite(w_d, 3u)) { return GS_ERR_NONFINITE; }
    if (!gsv_rates_ok(w) || !gsv_rates_ok(w_d)) { return GS_ERR_RANGE; }
    return GS_OK;
}

gs_status_t gs_track_pd(const gs_track_cfg_t *cfg, const gs_real_t q[4], const gs_real_t w[3],
                        const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t u[3],
                        gs_real_t *w_err, gs_real_t *angle_err)
{
    gs_real_t qn[4], qdn[4], r[5];
    gs_status_t st;
    if (u == 0) { return GS_ERR_NULL; }
    st = gs_track_check_cfg(cfg);
    if (st == GS_OK) { st = track_inputs(q, w, q_d, w_d, qn, qdn); }
    if (st != GS_OK) { return st; }
    r[3] = GS_R(0.0);
    r[4] = GS_R(0.0);
    track_law(cfg, qn, w, qdn, w_d, r, (w_err != 0) ? &r[3] : 0, (angle_err != 0) ? &r[4] : 0, 0, 0);
    /* output check: cannot fail for an accepted cfg (the torque bound of gs_track_check_cfg) */
    st = gsq_finite(r, 5u);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-1 */
    gs_copy(r, u, 3u);
    if (w_err != 0) { *w_err = r[3]; }
    if (angle_err != 0) { *angle_err = r[4]; }
    return GS_OK;
}

/* The limits on a validated cfg, finite u_cmd, u_prev and dt > 0 (no status: cannot fail).
 * r is finite: a clamp of the finite u_cmd between bounds of which at most one is
 * infinite (du_max dt may overflow: then only the saturation acts). */
static void track_limit(const gs_track_cfg_t *cfg, const gs_real_t u_cmd[3], const gs_real_t u_prev[3],
                        gs_real_t dt, gs_real_t u[3], int32_t *limited)
{
    const gs_real_t step = cfg->du_max * dt;
    gs_real_t r[3];
    uint32_t mask = 0u;
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        r[i] = gs_clamp_finite(gs_clamp_finite(u_cmd[i], -cfg->u_max, cfg->u_max), u_prev[i] - step, u_prev[i] + step);
        if (gs_same_bits(r[i], u_cmd[i]) == 0) { mask |= 1u << i; }
    }
    gs_copy(r, u, 3u);
    *limited = (int32_t)mask;
}

gs_status_t gs_track_limit(const gs_track_cfg_t *cfg, const gs_real_t u_cmd[3], const gs_real_t u_prev[3],
                           gs_real_t dt, gs_real_t u[3], int32_t *limited)
{
    gs_real_t r[3];
    int32_t mask;
    gs_status_t st;
    if (u_cmd == 0 || u_prev == 0 || u == 0) { return GS_ERR_NULL; }
    st = gs_track_check_cfg(cfg);
    if (st != GS_OK) { return st; }
    if (!gs_isfinite(dt) || !(dt > GS_R(0.0))) { return GS_ERR_DT; }
    if (!gs_all_finite(u_cmd, 3u) || !gs_all_finite(u_prev, 3u)) { return GS_ERR_NONFINITE; }
    track_limit(cfg, u_cmd, u_prev, dt, r, &mask);
    gs_copy(r, u, 3u);
    if (limited != 0) { *limited = mask; }
    return GS_OK;
}

gs_status_t gs_track_init(gs_track_t *tr, const gs_track_cfg_t *cfg)
{
    gs_status_t st;
    if (tr == 0) { return GS_ERR_NULL; }
    st = gs_track_check_cfg(cfg);
    if (st != GS_OK) { return st; }
    tr->cfg = *cfg;
    tr->magic = GS_TRACK_MAGIC;
    return gs_track_reset(tr, 0);
}

gs_status_t gs_track_reset(gs_track_t *tr, const gs_real_t u_prev[3])
{
    uint32_t i;
    if (tr == 0) { return GS_ERR_NULL; }
    if (tr->magic != GS_TRACK_MAGIC) { return GS_ERR_NOT_INIT; }
    if (u_prev != 0) {
        if (!gs_all_finite(u_prev, 3u)) { return GS_ERR_NONFINITE; }
        for (i = 0u; i < 3u; ++i) {
            if (gs_fabs(u_prev[i]) > tr->cfg.u_max) { return GS_ERR_RANGE; }
        }
        gs_copy(u_prev, tr->u_prev, 3u);
    } else {
        tr->u_prev[0] = GS_R(0.0); tr->u_prev[1] = GS_R(0.0); tr->u_prev[2] = GS_R(0.0);
    }
    tr->coasting = 0;
    return gs_track_reset_integral(tr);
}

gs_status_t gs_track_reset_integral(gs_track_t *tr)
{
    if (tr == 0) { return GS_ERR_NULL; }
    if (tr->magic != GS_TRACK_MAGIC) { return GS_ERR_NOT_INIT; }
    tr->z[0] = GS_R(0.0); tr->z[1] = GS_R(0.0); tr->z[2] = GS_R(0.0);
    tr->limited_prev = 0;
    return GS_OK;
}

gs_status_t gs_track_step(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                          const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                          int32_t coast_allowed, gs_track_out_t *out)
{
    gs_real_t qn[4], qdn[4];
    gs_status_t st;
    if (tr == 0 || out == 0 || q == 0 || w == 0 || q_d == 0 || w_d == 0) { return GS_ERR_NULL; }
    if (tr->magic != GS_TRACK_MAGIC) { return GS_ERR_NOT_INIT; }
    if (!gs_isfinite(dt) || !(dt > GS_R(0.0))) { return GS_ERR_DT; }
    st = track_inputs(q, w, q_d, w_d, qn, qdn);
    if (st != GS_OK) { return st; }
    return gst_track_step_trusted(tr, qn, w, qdn, w_d, dt, coast_allowed, 0, out);
}

gs_status_t gst_track_step_trusted(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                                   const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                                   int32_t coast_allowed, const gs_real_t *u_ff, gs_track_out_t *out)
{
    const gs_real_t zero[3] = {GS_R(0.0), GS_R(0.0), GS_R(0.0)};
    return gst_track_step_ff(tr, q, w, q_d, w_d, (u_ff != 0) ? u_ff : zero, dt, coast_allowed, out);
}

gs_status_t gst_track_step_ff(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                              const gs_real_t q_d[4], const gs_real_t w_d[3], const gs_real_t u_ff[3],
                              gs_real_t dt, int32_t coast_allowed, gs_track_out_t *out)
{
    gs_track_out_t o;
    gs_real_t zero[3] = {GS_R(0.0), GS_R(0.0), GS_R(0.0)};
    gs_real_t sq[3], we[3], z[3];
    int32_t coasting;
    uint32_t i;
    gs_status_t st;
    track_law(&tr->cfg, q, w, q_d, w_d, o.u_pd, &o.w_err, &o.angle_err, sq, we);
    coasting = tr->coasting;
    if (coast_allowed == 0 || gs_lt(GS_R(0.0), tr->cfg.coast_off) == 0) {
        coasting = 0;
    } else if (coasting != 0) {
        if (gs_lt(tr->cfg.coast_on, o.w_err) != 0) { coasting = 0; }
    } else if (gs_lt(o.w_err, tr->cfg.coast_off) != 0) {
        coasting = 1;
    } else {
        /* torque on and staying on */
    }
    track_integral(tr, sq, we, o.angle_err, coasting, dt, z, o.u_int);
    for (i = 0u; i < 3u; ++i) { o.u_pd[i] += o.u_int[i] + u_ff[i]; }
    track_limit(&tr->cfg, coasting != 0 ? zero : o.u_pd, tr->u_prev, dt, o.u, &o.limited);
    /* output check: u_pd (with the bounded integral torque) also while coasting (review
     * finding: u_pd = -Inf), and u (finite for an instance changed only by init, reset and
     * step); w_err and angle_err are bounded by the validated rates */
    st = gsq_finite(o.u_pd, 3u);
    if (st == GS_OK) { st = gsq_finite(o.u, 3u); }
    if (st != GS_OK) { return st; }
    o.coasting = coasting;
    tr->coasting = coasting;
    gs_copy(z, tr->z, 3u);
    tr->limited_prev = o.limited;
    gs_copy(o.u, tr->u_prev, 3u);
    *out = o;
    return GS_OK;
}
