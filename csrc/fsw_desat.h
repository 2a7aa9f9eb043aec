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

/** Feedforward torque of a reference that is stationary in the rotating orbit frame (the
 *  spin end and hold of the orbital-frame option: the sails of Chapter 5), from Euler's
 *  equation for the reference motion, docs/derivations.md §7:
 *  u_ff = -J (w_rel x w_off) + w_r x (J w_r), w_r = w_rel + w_off, with w_rel the
 *  reference's rate relative to the orbit frame (constant in body axes: the pure spin v e_x,
 *  or zero) and w_off the orbit frame's rate in body axes. For an axisymmetric body spinning
 *  at v this is w_off x J_1 v e_x, the precession torque of the spin momentum carried with
 *  the frame, which the PD law alone would make from an attitude error.
 *  With b != 0 the reference is a coning motion turning at b about body x (TRACK of spin
 *  repointing with cfg->ff_ref, docs/derivations.md §23): w_rel is then not constant in body
 *  axes, dw_rel/dt = w_rel x b e_x, and u_ff gains J dw_rel/dt, i.e.
 *  u_ff = J (w_rel x (b e_x - w_off)) + w_r x (J w_r).
 *  @param cfg    validated configuration (J [kg m^2])
 *  @param w_rel  reference rate relative to the orbit frame [rad/s, body], finite
 *  @param w_off  orbit-frame rate [rad/s, body], finite
 *  @param b      the reference's rate of turn about body x [rad/s], finite; 0 for a reference
 *                fixed in the frame
 *  @param u_ff   out: torque [N m, body] (may not alias the inputs) */
void gsf_frame_feedforward(const gs_fsw_cfg_t *cfg, const gs_real_t w_rel[3], const gs_real_t w_off[3],
                           gs_real_t b, gs_real_t u_ff[3]);

#endif /* GEOSLEW_FSW_DESAT_H */
