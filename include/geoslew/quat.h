/**
 * @file quat.h
 * @brief Quaternion algebra: scalar-first [q0 q1 q2 q3], Hamilton product (i*j = k).
 *
 * Attitude quaternions map body components to inertial (reference-frame) ones:
 * v_I = R(q) v_B, with kinematics dq/dt = 1/2 q (x) [0, w_B].
 * Every function validates its inputs, computes into locals and writes its outputs only
 * on GS_OK, so on any error the caller's previous outputs stay valid. Outputs may alias
 * inputs unless stated. Quaternion inputs documented as "unit" must have
 * |‖q‖ - 1| <= GS_QUAT_NORM_TOL (GS_ERR_NOT_UNIT otherwise) and are re-normalised.
 * Every result is checked finite before it is written (GS_ERR_NONFINITE otherwise), so
 * GS_OK always means finite outputs.
 */
#ifndef GEOSLEW_QUAT_H
#define GEOSLEW_QUAT_H

#include "geoslew/types.h"

/** out = p (x) q. GS_ERR_NONFINITE on non-finite input or overflow. */
gs_status_t gs_quat_mul(const gs_real_t p[4], const gs_real_t q[4], gs_real_t out[4]);

/** out = q* (conjugate). */
gs_status_t gs_quat_conj(const gs_real_t q[4], gs_real_t out[4]);

/** out = q / ‖q‖ (scaled by its largest component first, so huge and subnormal q work).
 *  GS_ERR_ZERO_NORM when q = 0. */
gs_status_t gs_quat_normalize(const gs_real_t q[4], gs_real_t out[4]);

/** Rotation vector v [rad] -> unit quaternion [cos(|v|/2), sin(|v|/2) v/|v|].
 *  GS_ERR_RANGE when |v| > GS_PHASE_MAX. */
gs_status_t gs_quat_exp(const gs_real_t v[3], gs_real_t out[4]);

/** Unit quaternion -> rotation vector [rad] on branch n: u = (theta + 2 pi n) e with
 *  theta = 2 atan2(|q_v|, q0) in [0, 2 pi] and e = q_v/|q_v|, so that
 *  exp(u) = (-1)^n q. For |q_v| = 0 the axis is taken as body x.
 *  GS_ERR_RANGE when |n| > GS_LOG_BRANCH_MAX. */
gs_status_t gs_quat_log(const gs_real_t q[4], int32_t branch, gs_real_t out[3]);

/** out = R(q) v (body -> reference frame for an attitude q). q unit. */
gs_status_t gs_quat_rotate(const gs_real_t q[4], const gs_real_t v[3], gs_real_t out[3]);

/** Direction cosine matrix R(q), row-major 3x3 (v_I = R v_B). q unit. */
gs_status_t gs_quat_to_dcm(const gs_real_t q[4], gs_real_t dcm[9]);

/** Short-way tracking error q_e = q_d* (x) q (body-frame error), sign chosen so q_e0 >= 0.
 *  Both inputs unit. */
gs_status_t gs_quat_error(const gs_real_t q_d[4], const gs_real_t q[4], gs_real_t q_e[4]);

/** Rotation angle [rad, 0..pi] between two attitudes, insensitive to the sign of either. */
gs_status_t gs_quat_angle(const gs_real_t p[4], const gs_real_t q[4], gs_real_t *angle);

/** Attitude that turns body x to d = [cos cone, sin cone cos clock, sin cone sin clock]
 *  by the rotation of `cone` [rad] about [0, -sin clock, cos clock].
 *  GS_ERR_RANGE unless 0 <= cone <= pi and |clock| <= 2 pi. */
gs_status_t gs_quat_from_cone_clock(gs_real_t cone, gs_real_t clock, gs_real_t out[4]);

#endif /* GEOSLEW_QUAT_H */
