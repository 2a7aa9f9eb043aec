/* Coning motion: the set-up gs_coning_setup (include/geoslew/coning.h), once per plan. Apart
 * from coning.c (evaluation, the stepper, grids: the control step) so that images can build
 * it for size (tools/target/image.mk compiles it at -Os on Cortex-M4F). */
#include "geoslew/coning.h"
#include "quat_inline.h"

/* Below this |a| [rad/s] the squares in |a| leave the normal range (float: |a_i| < 1.1e-19). */
#ifdef GS_REAL_DOUBLE
#define GS_CONING_TINY_RATE 1.0e-150
#else
#define GS_CONING_TINY_RATE 1.0e-18f
#endif

gs_status_t gs_coning_setup(gs_coning_t *mot)
{
    gs_real_t qi[4], ahat[4], amag, rmax;
    gs_status_t st;
    if (mot == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(mot->a, 3u) || !gs_isfinite(mot->b)) { return GS_ERR_NONFINITE; }
    st = gsq_check_unit(mot->q_i, qi);
    if (st != GS_OK) { return st; }
    if (gs_fabs(mot->a[0]) > GS_RATE_MAX || gs_fabs(mot->a[1]) > GS_RATE_MAX ||
        gs_fabs(mot->a[2]) > GS_RATE_MAX || gs_fabs(mot->b) > GS_R(2.0) * GS_RATE_MAX) {
        return GS_ERR_RANGE;
    }
    amag = gsv_norm(mot->a);
    ahat[0] = GS_R(0.0);
    ahat[1] = GS_R(1.0); ahat[2] = GS_R(0.0); ahat[3] = GS_R(0.0);   /* a = 0: body x */
    if (amag >= GS_CONING_TINY_RATE) {
        ahat[1] = mot->a[0] / amag; ahat[2] = mot->a[1] / amag; ahat[3] = mot->a[2] / amag;
    } else {
        /* squares below the normal range: |a| and a/|a| from a scaled by its largest
         * component, so that tiny rates keep their length and a unit axis */
        const gs_real_t m = gs_max(gs_fabs(mot->a[0]), gs_max(gs_fabs(mot->a[1]), gs_fabs(mot->a[2])));
        amag = GS_R(0.0);
        if (m > GS_R(0.0)) {
            gs_real_t s[3], n;
            s[0] = mot->a[0] / m; s[1] = mot->a[1] / m; s[2] = mot->a[2] / m;
            n = gsv_norm(s);
            amag = m * n;
            ahat[1] = s[0] / n; ahat[2] = s[1] / n; ahat[3] = s[2] / n;
        }
    }
    gs_copy(qi, mot->q_i, 4u);
    gsq_mul(qi, ahat, mot->qa);
    mot->amag = amag;
    rmax = gs_max(amag, gs_fabs(mot->b));
    /* both half-phases |a| t/2, |b| t/2 stay under GS_PHASE_MAX; capped at GS_CONING_T_CAP
     * (rates below 2 GS_PHASE_MAX / GS_CONING_T_CAP, subnormal ones included, would give
     * a t_max beyond the float range) so that every grid time t0 + k dt <= t_max is finite */
    mot->t_max = (rmax > GS_R(2.0) * GS_PHASE_MAX / GS_CONING_T_CAP) ? GS_R(2.0) * GS_PHASE_MAX / rmax
                                                                     : GS_CONING_T_CAP;
    return GS_OK;
}
