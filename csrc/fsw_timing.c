/* Flight module: control-step timing (csrc/fsw_timing.h). */
#include "fsw_timing.h"

#include "geoslew/gsmath.h"

/* The timing rule on a gap of d ms (d > 0): 0 for one nominal period, 1 for an accepted
 * gap that needs a resync (missed cycles or jitter beyond 0.1 %; *n periods), -1 too short,
 * -2 too long. All compares are in floating point before the one conversion to integer,
 * whose argument is then within [0.5, max_missed + 2] (<= 102). */
static int32_t timing_check(const gs_fsw_cfg_t *cfg, uint32_t d, uint32_t *n)
{
    const gs_real_t dt = (gs_real_t)d * GS_R(0.001);
    if (dt < GS_R(0.5) * cfg->dt) { return -1; }
    if (dt > ((gs_real_t)cfg->max_missed + GS_R(1.5)) * cfg->dt) { return -2; }
    {
        const gs_real_t nr = dt / cfg->dt + GS_R(0.5);   /* in [0, max_missed + 2]: checked above */
        *n = (uint32_t)nr;
    }
    return (*n != 1u || gs_fabs(dt - cfg->dt) > GS_R(1.0e-3) * cfg->dt) ? 1 : 0;
}

void gsf_timing_nominal_range(const gs_fsw_cfg_t *cfg, uint32_t *lo, uint32_t *hi)
{
    /* dt <= 10 s (gs_fsw_init), so c <= 1e4 and the conversions below are in range */
    const gs_real_t c = cfg->dt * GS_R(1000.0);
    const uint32_t from = (c > GS_R(5.0)) ? (uint32_t)(c * GS_R(0.998)) - 3u : 1u;
    const uint32_t to = (uint32_t)(c * GS_R(1.002)) + 3u;
    uint32_t d, n;
    *lo = 1u; *hi = 0u;
    for (d = from; d <= to; ++d) {
        if (timing_check(cfg, d, &n) == 0) {
            if (*lo > *hi) { *lo = d; }
            *hi = d;
        }
    }
}

gs_status_t gsf_timing_step(gs_fsw_t *fsw, uint32_t t_ms, gs_real_t *dt)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_real_t gap = cfg->dt;
    int32_t resync = 0;
    uint32_t d, n = 1u;
    if (fsw->have_prev != 0) {
        d = t_ms - fsw->t_prev_ms;
        if (d == 0u || d > 0x7FFFFFFFu) { return GS_ERR_DT; }
        gap = (gs_real_t)d * GS_R(0.001);
        if (d < fsw->d_nom_lo || d > fsw->d_nom_hi) {   /* integer compares on the nominal path */
            const int32_t tc = timing_check(cfg, d, &n);
            if (tc == -1) { return GS_ERR_DT; }
            if (tc == -2) {
                fsw->t_prev_ms = t_ms;
                fsw->st_sync = 0;
                return GS_ERR_DT;
            }
            if (n > 1u) { fsw->missed += n - 1u; }
            resync = (tc != 0) ? 1 : 0;
        }
    }
    fsw->t_prev_ms = t_ms;
    fsw->have_prev = 1;
    if (resync != 0) { fsw->st_sync = 0; }
    *dt = gap;
    return GS_OK;
}
