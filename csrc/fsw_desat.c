/* Flight module: momentum desaturation through the magnetorquers and the orbit-frame
 * feedforward of the sails (csrc/fsw_desat.h). */
#include "fsw_desat.h"

#include "geoslew/gsmath.h"
#include "quat_inline.h"

/* |B|^2 [T^2] below which no dipole is commanded. */
#define GS_FSW_B2_MIN GS_R(1.0e-20)

void gsf_desat_dipole(const gs_fsw_cfg_t *cfg, const gs_real_t h_w[3], const gs_real_t b_B[3], gs_real_t dip[3])
{
    uint32_t i;
    dip[0] = GS_R(0.0); dip[1] = GS_R(0.0); dip[2] = GS_R(0.0);
    if (gs_lt(GS_R(0.0), cfg->k_desat) != 0) {
        gs_real_t ud[3], b2 = gsv_dot(b_B, b_B);
        for (i = 0u; i < 3u; ++i) { ud[i] = -cfg->k_desat * (h_w[i] - cfg->h_wd[i]); }
        if (gs_lt(GS_FSW_B2_MIN, b2) != 0) {
            const gs_real_t inv_b2 = GS_R(1.0) / b2;   /* one division (software on Cortex-M3) */
            gsv_cross(b_B, ud, dip);
            for (i = 0u; i < 3u; ++i) { dip[i] *= inv_b2; }
        }
        if (gs_all_finite(dip, 3u) != 0) {
            for (i = 0u; i < 3u; ++i) { dip[i] = gs_clamp_finite(dip[i], -cfg->dipole_max, cfg->dipole_max); }
        } else {
            dip[0] = GS_R(0.0); dip[1] = GS_R(0.0); dip[2] = GS_R(0.0);
        }
    }
}

void gsf_frame_feedforward(const gs_fsw_cfg_t *cfg, const gs_real_t w_rel[3], const gs_real_t w_off[3],
                           gs_real_t b, gs_real_t u_ff[3])
{
    gs_real_t c[3], wr[3], jw[3], g[3], wb[3];
    uint32_t i;
    gs_copy(w_off, wb, 3u);
    wb[0] -= b;   /* dw_rel/dt - w_rel x w_off = w_rel x (b e_x - w_off) (§23) */
    gsv_cross(w_rel, wb, c);
    for (i = 0u; i < 3u; ++i) {
        wr[i] = w_rel[i] + w_off[i];
        jw[i] = cfg->J[i] * wr[i];
    }
    gsv_cross(wr, jw, g);
    for (i = 0u; i < 3u; ++i) { u_ff[i] = g[i] - cfg->J[i] * c[i]; }
}
