/* Internal: the flight module's momentum desaturation (csrc/fsw_desat.c; not installed). */
#ifndef GEOSLEW_FSW_DESAT_H
#define GEOSLEW_FSW_DESAT_H

#include "geoslew/fsw.h"

/** Magnetorquer dipole of the cross-product desaturation law (thesis eq 5.50,
 *  docs/derivations.md §7): u_des = -k_desat (h_w - h_wd), m = sat(B x u_des / |B|^2,
 *  dipole_max) per axis; zero when k_desat = 0, when |B|^2 <= 1e-20 T^2 or when the
 *  quotient is not finite. Never writes a non-finite value.
 *  @param cfg  validated configuration (k_desat [1/s], h_wd [N m s], dipole_max [A m^2])
 *  @param h_w  wheel momentum [N m s, body], finite (checked by the step when k_desat > 0)
 *  @param b_B  magnetic field [T, body], finite (likewise)
 *  @param dip  out: dipole [A m^2, body] (may not alias h_w or b_B) */
void gsf_desat_dipole(const gs_fsw_cfg_t *cfg, const gs_real_t h_w[3], const gs_real_t b_B[3], gs_real_t dip[3]);

#endif /* GEOSLEW_FSW_DESAT_H */
