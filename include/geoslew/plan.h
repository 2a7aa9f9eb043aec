/**
 * @file plan.h
 * @brief Onboard planner: exact natural-motion and spin-repointing plans (docs/derivations.md §6).
 *
 * Both families end in q(T) = q_i (x) exp(T a) (x) exp(T (b0 + b1 a_x) e_x): natural
 * motion a = J w(0)/Js, b0 = 0, b1 = (Js - J1)/J1; spin repointing a = [-psi, zeta sin beta,
 * zeta cos beta], b0 = v, b1 = -1. With Q = q_i* (x) q_f = [q0..q3], A = |(q0, q1)|,
 * gamma = atan2(q1, q0) and chi = gamma - phi/2, every exact solution is a root of one
 * smooth scalar equation in chi on a branch n of the quaternion logarithm:
 *   h_n(chi) = (theta(chi) + 2 pi n) A sin(chi) / D(chi) - s(chi) = 0,
 *   D = sqrt(1 - A^2 cos^2 chi), theta = 2 atan2(D, A cos chi), s = T a_x = (2 (gamma - chi) - T b0) / b1.
 * The planner scans chi on a uniform grid (GS_PLAN_GRID_PER_TURN points per turn, sin/cos
 * by recurrence, one atan2 per point shared by all branches), brackets sign changes (and
 * near-double roots through a parabolic vertex test), refines each bracket by Illinois
 * secant steps, polishes the full quaternion residual by Gauss-Newton in working precision,
 * and keeps the cheapest root that meets the rate bound and the attitude constraint.
 *
 * Work bound per plan: at most GS_PLAN_GRID_MAX grid points (each one atan2 + one sqrt,
 * plus a multiply-add per branch), GS_PLAN_ROOTS_MAX roots refined with at most
 * GS_PLAN_REFINE_MAX scalar evaluations and GS_PLAN_GN_MAX Gauss-Newton steps (4 forward
 * evaluations each), and GS_PLAN_CHECK_POINTS + GS_PLAN_REFINE_MAX constraint samples per
 * root whose cost beats the best feasible one so far. No heap, no recursion.
 */
#ifndef GEOSLEW_PLAN_H
#define GEOSLEW_PLAN_H

#include "geoslew/config.h"

#include "geoslew/types.h"

#define GS_PLAN_GRID_PER_TURN 32u
#define GS_PLAN_GRID_MAX 4096u
#define GS_PLAN_BRANCH_MAX 128
#define GS_PLAN_ROOTS_MAX 512u
#define GS_PLAN_REFINE_MAX 40u
#define GS_PLAN_GN_MAX 4u
#define GS_PLAN_CHECK_POINTS 128u
#define GS_PLAN_CONTINUUM_GRID 96u

/** Attitude constraint on a body boresight over the whole manoeuvre [0, T]. */
typedef enum {
    GS_CONE_NONE = 0,      /**< unconstrained */
    GS_CONE_KEEP_OUT = 1,  /**< boresight stays outside the cone */
    GS_CONE_KEEP_IN = 2    /**< boresight stays inside the cone */
} gs_cone_kind_t;

typedef struct {
    gs_cone_kind_t kind;
    gs_real_t boresight_B[3];  /**< boresight, body axes (any non-zero length) */
    gs_real_t axis_R[3];       /**< cone axis, reference-frame axes (any non-zero length) */
    gs_real_t half_angle;      /**< cone half angle [rad], 0 < half_angle < pi */
} gs_cone_t;

typedef struct {
    gs_real_t J1, Js;          /**< axisymmetric inertia diag(J1, Js, Js) [kg m^2] */
    gs_real_t q_i[4];          /**< start attitude (unit) */
    gs_real_t q_f[4];          /**< target attitude (unit; q_f and -q_f are the same) */
    gs_real_t T;               /**< arrival time [s] (the manoeuvre's T - tau), > 0 */
    gs_real_t w_max;           /**< bound on |w(0)| (2-norm) [rad/s], > 0 */
    gs_cone_t cone;            /**< attitude constraint (kind GS_CONE_NONE for none) */
} gs_plan_natural_req_t;

typedef struct {
    gs_real_t w0[3];           /**< planned body rate at t = 0 [rad/s] */
    gs_real_t q_T[4];          /**< attitude the reference reaches at T */
    gs_real_t angle_error;     /**< angle between q_T and q_f [rad] */
    gs_real_t energy;          /**< kinetic energy 1/2 w.Jw [J] */
    gs_real_t cone_margin;     /**< worst angular margin to the cone over [0, T] [rad] (0 when unconstrained) */
    uint32_t roots_found;      /**< exact roots found inside the rate bound */
    uint32_t iterations;       /**< refinement iterations (secant + Gauss-Newton) */
    uint32_t evaluations;      /**< scalar-equation plus forward-model evaluations */
    int32_t branch;            /**< logarithm branch n of the chosen root */
} gs_plan_natural_out_t;

typedef enum {
    GS_TARGET_ATTITUDE = 0,    /**< reach q_f */
    GS_TARGET_AXIS = 1         /**< point body x along axis_R; final spin phase free */
} gs_target_kind_t;

/** What a spin-repointing plan minimises over the exact roots. */
typedef enum {
    GS_PLAN_COST_F2 = 0,       /**< F2 = integral of |N|^2 (the thesis's objective, eq 5.44) */
    GS_PLAN_COST_EFFORT = 1    /**< sqrt(T F2) + |J (w(0) - w_start)| + |J (w(T) - w_end)| [N m s]:
                                    a bound on the accumulated torque of the reference (Cauchy-
                                    Schwarz) plus the momentum changes to join it and to leave it */
} gs_plan_cost_t;

typedef struct {
    gs_real_t J[3];            /**< principal inertias [kg m^2], body x first */
    gs_real_t v;               /**< spin rate about body x [rad/s] (ignored when v_free) */
    gs_real_t q_i[4];          /**< start attitude (unit) */
    gs_target_kind_t target;
    gs_real_t q_f[4];          /**< target attitude (GS_TARGET_ATTITUDE) */
    gs_real_t axis_R[3];       /**< target direction of body x, reference axes (GS_TARGET_AXIS) */
    gs_real_t T;               /**< arrival time [s], > 0 */
    gs_real_t w_max;           /**< bound on |w| = sqrt(v^2 + zeta^2) [rad/s]; |psi| is bounded by
                                    w_max + |v| J1 / min(J2, J3) (|v| -> w_max when v is free) */
    int32_t v_free;            /**< nonzero: v is a free parameter (GS_TARGET_ATTITUDE only) */
    gs_cone_t cone;            /**< attitude constraint */
    int32_t cost;              /**< gs_plan_cost_t (0: F2) */
    gs_real_t w_start[3];      /**< body rate before the manoeuvre [rad/s] (GS_PLAN_COST_EFFORT) */
    gs_real_t w_end[3];        /**< body rate wanted after it [rad/s] (GS_PLAN_COST_EFFORT) */
} gs_plan_spin_req_t;

typedef struct {
    gs_real_t v, zeta, psi, beta;  /**< planned spin-family parameters [rad/s, rad/s, rad/s, rad] */
    gs_real_t q_T[4];          /**< attitude reached at T */
    gs_real_t angle_error;     /**< attitude error at T [rad] (axis target: body-x pointing error) */
    gs_real_t F2;              /**< integral of |N|^2 over [0, T] [N^2 m^2 s] */
    gs_real_t effort;          /**< the GS_PLAN_COST_EFFORT measure of the chosen plan [N m s] */
    gs_real_t cone_margin;     /**< worst angular margin to the cone [rad] */
    uint32_t roots_found;      /**< exact roots (or continuum branches) inside the bounds */
    uint32_t iterations;
    uint32_t evaluations;
    int32_t branch;
} gs_plan_spin_out_t;

/** Least-energy natural motion from q_i reaching q_f at T.
 *  GS_ERR_NONFINITE / GS_ERR_NOT_UNIT / GS_ERR_INERTIA / GS_ERR_TIME (T <= 0) /
 *  GS_ERR_ZERO_NORM (zero cone axis or boresight) / GS_ERR_RANGE (w_max <= 0, unknown cone
 *  kind, half angle outside (0, pi), or w_max T needing more than GS_PLAN_GRID_MAX grid
 *  points or GS_PLAN_ROOTS_MAX roots) for bad input; GS_ERR_RATE_LIMIT when no exact
 *  root lies within w_max; GS_ERR_NO_FEASIBLE_PLAN when roots exist but none keeps the cone
 *  constraint. *out is written only on GS_OK. */
gs_status_t gs_plan_natural(const gs_plan_natural_req_t *req, gs_plan_natural_out_t *out);

/** Least-F2 (or least-effort, req->cost) spin-repointing plan. Statuses as gs_plan_natural,
 *  plus GS_ERR_CONFIG for v_free with an axis target, an unknown target kind or cost, GS_ERR_ZERO_NORM for a zero
 *  axis_R, and GS_ERR_RATE_LIMIT when a fixed |v| >= w_max (any sign of v is allowed). */
gs_status_t gs_plan_spin(const gs_plan_spin_req_t *req, gs_plan_spin_out_t *out);

#endif /* GEOSLEW_PLAN_H */
