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

#include "geoslew/config.h"

#include "geoslew/types.h"

/**
 * @brief Hamilton product out = p (x) q.
 * @param[in]  p   left factor, any finite quaternion.
 * @param[in]  q   right factor, any finite quaternion.
 * @param[out] out the product; may alias p or q.
 * @return GS_OK; GS_ERR_NULL for a NULL pointer; GS_ERR_NONFINITE on non-finite input or
 *         overflow.
 */
gs_status_t gs_quat_mul(const gs_real_t p[4], const gs_real_t q[4], gs_real_t out[4]);

/**
 * @brief Conjugate out = q* = [q0, -q1, -q2, -q3].
 * @param[in]  q   finite quaternion.
 * @param[out] out the conjugate; may alias q.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE.
 */
gs_status_t gs_quat_conj(const gs_real_t q[4], gs_real_t out[4]);

/**
 * @brief Normalisation out = q / ‖q‖ (scaled by its largest component first, so huge and
 *        subnormal q work).
 * @param[in]  q   finite quaternion.
 * @param[out] out the unit quaternion; may alias q.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_ZERO_NORM when q = 0.
 */
gs_status_t gs_quat_normalize(const gs_real_t q[4], gs_real_t out[4]);

/**
 * @brief Rotation vector to unit quaternion, [cos(|v|/2), sin(|v|/2) v/|v|]
 *        (docs/derivations.md §1).
 * @param[in]  v   rotation vector [rad], |v| <= GS_PHASE_MAX.
 * @param[out] out the unit quaternion.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_RANGE when |v| > GS_PHASE_MAX.
 */
gs_status_t gs_quat_exp(const gs_real_t v[3], gs_real_t out[4]);

/**
 * @brief Unit quaternion to rotation vector on a branch of the logarithm.
 *
 * u = (theta + 2 pi n) e with theta = 2 atan2(|q_v|, q0) in [0, 2 pi] and e = q_v/|q_v|, so
 * that exp(u) = (-1)^n q (docs/derivations.md §6). For |q_v| = 0 the axis is body x.
 * @param[in]  q      unit quaternion (re-normalised).
 * @param[in]  branch n, |n| <= GS_LOG_BRANCH_MAX.
 * @param[out] out    rotation vector u [rad].
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT; GS_ERR_RANGE when
 *         |n| > GS_LOG_BRANCH_MAX.
 */
gs_status_t gs_quat_log(const gs_real_t q[4], int32_t branch, gs_real_t out[3]);

/**
 * @brief Rotate a vector: out = R(q) v (body -> reference frame for an attitude q).
 * @param[in]  q   unit attitude quaternion (re-normalised).
 * @param[in]  v   finite vector (any unit).
 * @param[out] out the rotated vector, same unit as v; may alias v.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT.
 */
gs_status_t gs_quat_rotate(const gs_real_t q[4], const gs_real_t v[3], gs_real_t out[3]);

/**
 * @brief Direction cosine matrix R(q), v_I = R v_B.
 * @param[in]  q   unit attitude quaternion (re-normalised).
 * @param[out] dcm the 3x3 matrix, row-major.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT.
 */
gs_status_t gs_quat_to_dcm(const gs_real_t q[4], gs_real_t dcm[9]);

/**
 * @brief Short-way tracking error q_e = q_d* (x) q (body-frame error), sign chosen so that
 *        q_e0 >= 0 (docs/derivations.md §1).
 * @param[in]  q_d desired attitude, unit.
 * @param[in]  q   attitude, unit.
 * @param[out] q_e the error quaternion; may alias either input.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT.
 */
gs_status_t gs_quat_error(const gs_real_t q_d[4], const gs_real_t q[4], gs_real_t q_e[4]);

/**
 * @brief Rotation angle between two attitudes, insensitive to the sign of either.
 * @param[in]  p     unit attitude.
 * @param[in]  q     unit attitude.
 * @param[out] angle the angle [rad, 0..pi].
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT.
 */
gs_status_t gs_quat_angle(const gs_real_t p[4], const gs_real_t q[4], gs_real_t *angle);

/**
 * @brief Attitude that turns body x to d = [cos cone, sin cone cos clock, sin cone sin clock]
 *        by the rotation of `cone` about [0, -sin clock, cos clock].
 * @param[in]  cone  angle from body x [rad], 0..pi.
 * @param[in]  clock angle about body x [rad], |clock| <= 2 pi.
 * @param[out] out   the unit attitude quaternion.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_RANGE outside those ranges.
 */
gs_status_t gs_quat_from_cone_clock(gs_real_t cone, gs_real_t clock, gs_real_t out[4]);

#endif /* GEOSLEW_QUAT_H */
