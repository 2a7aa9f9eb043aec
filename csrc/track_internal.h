/* Internal entry of the tracking law for the flight module (not installed). */
#ifndef GEOSLEW_TRACK_INTERNAL_H
#define GEOSLEW_TRACK_INTERNAL_H

#include "geoslew/track.h"

/** gs_track_step without the input validation, for callers that have validated q, q_d
 *  (unit), w, w_d (finite, within GS_RATE_MAX) and dt (> 0) themselves: gs_fsw_step.
 *  tr must be initialised. The outputs are still checked finite (GS_ERR_NONFINITE, state
 *  and *out untouched). u_ff (may be 0: none) is a finite feedforward torque [N m, body]
 *  added to the PD and integral torque before the limits (the flight module's orbit-frame
 *  spin end, docs/derivations.md §7); it is not applied while coasting. */
gs_status_t gst_track_step_trusted(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                                   const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                                   int32_t coast_allowed, const gs_real_t *u_ff, gs_track_out_t *out);

/** gst_track_step_trusted with a feed-forward torque u_ff [N m, body] (finite, checked by
 *  the caller) added to the PD and integral torque before the limits (and held off with
 *  them while coasting): the optimal execution's burns (csrc/fsw_optimal.c). The reported
 *  u_pd includes u_ff. */
gs_status_t gst_track_step_ff(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                              const gs_real_t q_d[4], const gs_real_t w_d[3], const gs_real_t u_ff[3],
                              gs_real_t dt, int32_t coast_allowed, gs_track_out_t *out);

#endif /* GEOSLEW_TRACK_INTERNAL_H */
