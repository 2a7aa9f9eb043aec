/**
 * @file plan_asym.h
 * @brief Least-energy natural-motion planner for a body with three principal inertias
 *        (issue 13), resumable and bounded (the pattern of docs/derivations.md §6 and the
 *        resumable planner interface: begin / resume(budget) / progress / result).
 *
 * There is no scalar reduction for an asymmetric body (docs/derivations.md §6 needs J2 = J3), so the
 * planner continues exact roots of the axisymmetrised body J_axi (the two nearest inertias
 * replaced by their mean) along J(s) = J_axi + s (J - J_axi), s: 0 -> 1, with Newton on the
 * attitude residual r(w0) = 2 sgn(e0) vec(e), e = q(T; J(s), w0)* (x) q_i* (x) q_f, where
 * q(T) is the closed form of asym.h. Seeds: up to GS_PLAN_ASYM_SEEDS least-energy roots of
 * the axisymmetrised problem from gs_plan_natural (the second with the rate bound just
 * below the first root's |w0|). The Jacobian is finite-difference at each seed and Broyden
 * updated; a Newton step that does not reduce |r| halves the continuation step (down to
 * 1/GS_PLAN_ASYM_DS_DIV). Each converged root at s = 1 passes the final check: |w0| <=
 * w_max (the axisymmetric planner's rate bound), the cone over GS_PLAN_ASYM_CHECK_POINTS
 * samples of [0, T], and the attitude error at T below GS_PLAN_ASYM_ANGLE_TOL. The least
 * kinetic energy passing root is the plan.
 *
 * Work units: a stage of a step of the continuation or check counts GS_PLAN_ASYM_STAGE_UNITS: a forward-model
 * evaluation (asym init without the Fourier set-up, then one sample) is done a stage per call
 * (its set-up stages, asym.c gsa_init_next, then the sample at T: at most
 * GS_PLAN_ASYM_UNIT_STAGES), a chunk of GS_PLAN_ASYM_CHUNK check samples is one stage. The seeds are
 * planned by the resumable axisymmetric planner embedded in the instance (gs_planner_t,
 * begun with one unit, then resumed with what is left of each budget, its own units counted
 * one for one), so no resume call does a whole seed plan. resume(budget) may overshoot its
 * budget by at most GS_PLAN_ASYM_STEP_UNITS_MAX units. The hard cap per plan is
 * GS_PLAN_ASYM_CAP steps of the continuation and check (each at most GS_PLAN_ASYM_UNIT_STAGES
 * units), plus the seed planner's own cap
 * (GS_PLAN_CAP_NATURAL) per seed.
 */
#ifndef GEOSLEW_PLAN_ASYM_H
#define GEOSLEW_PLAN_ASYM_H

#include "geoslew/config.h"

#include "geoslew/asym.h"
#include "geoslew/plan.h"

#define GS_PLAN_ASYM_SEEDS 2u           /**< axisymmetrised roots continued */
#define GS_PLAN_ASYM_SEED_UNITS 1u      /**< work units of beginning one seed plan (the seed planner's own units follow) */
#define GS_PLAN_ASYM_STEP_UNITS_MAX GS_PLAN_STEP_UNITS_MAX  /**< largest overshoot of a resume budget [units] (the seed planner's) */
#define GS_PLAN_ASYM_UNIT_STAGES 75u    /**< most work units (stages: set-up stages, the sample at T in pieces) of one step of the continuation or check: 12 + 3 x 21, each of its three Carlson RJ at most 21 calls of 2 duplication steps (docs/derivations.md §16) */
#define GS_PLAN_ASYM_STAGE_UNITS 2u     /**< work units one stage counts (a stage, about one elliptic integral, costs about two of the seed planner's units) */
#define GS_PLAN_ASYM_CAP 160u           /**< hard work cap per plan [steps of the continuation and check, each up to GS_PLAN_ASYM_UNIT_STAGES units] (GS_ERR_WORK_CAP) */
/** Most units one plan can spend, seeds included (a resume budget that finishes any plan). */
#define GS_PLAN_ASYM_WORK_MAX (GS_PLAN_ASYM_CAP * GS_PLAN_ASYM_UNIT_STAGES * GS_PLAN_ASYM_STAGE_UNITS + GS_PLAN_ASYM_SEEDS * (GS_PLAN_CAP_NATURAL + GS_PLAN_STEP_UNITS_MAX) + GS_PLAN_ASYM_STEP_UNITS_MAX)
#define GS_PLAN_ASYM_NEWTON_MAX 8u      /**< Newton iterations per continuation step */
#define GS_PLAN_ASYM_DS_DIV 64          /**< smallest continuation step 1/64 */
#define GS_PLAN_ASYM_CHECK_POINTS 64u   /**< samples of [0, T] in the final cone check */
#define GS_PLAN_ASYM_CHUNK 8u           /**< check samples per work unit */
#ifdef GS_REAL_DOUBLE
#define GS_PLAN_ASYM_ANGLE_TOL 1.0e-9   /**< final attitude error [rad] */
#define GS_PLAN_ASYM_NEWTON_TOL 1.0e-11 /**< |r| accepted at s = 1 [rad] */
#define GS_PLAN_ASYM_PATH_TOL 1.0e-6    /**< |r| accepted at intermediate s [rad] */
#else
#define GS_PLAN_ASYM_ANGLE_TOL 1.0e-4f  /**< final attitude error [rad] */
#define GS_PLAN_ASYM_NEWTON_TOL 1.0e-5f /**< |r| accepted at s = 1 [rad] */
#define GS_PLAN_ASYM_PATH_TOL 1.0e-3f   /**< |r| accepted at intermediate s [rad] */
#endif

/** Planner stages (gs_plan_progress_t.stage). */
#define GS_PLAN_ASYM_STAGE_SETUP 0      /**< begun, nothing done */
#define GS_PLAN_ASYM_STAGE_SEED 1       /**< axisymmetrised seed roots */
#define GS_PLAN_ASYM_STAGE_JACOBIAN 2   /**< finite-difference Jacobian at a seed */
#define GS_PLAN_ASYM_STAGE_NEWTON 3     /**< continuation with Newton/Broyden */
#define GS_PLAN_ASYM_STAGE_CHECK 4      /**< final check of a converged root */
#define GS_PLAN_ASYM_STAGE_DONE 5       /**< finished (see the status) */

/** Progress for telemetry (the fields of the resumable interface's gs_plan_progress_t). */
typedef struct {
    uint32_t work_used;        /**< units spent so far, seeds included */
    uint32_t work_cap;         /**< most units the plan can spend (GS_PLAN_ASYM_CAP x GS_PLAN_ASYM_UNIT_STAGES x GS_PLAN_ASYM_STAGE_UNITS plus the seed planner's cap per seed) */
    int32_t stage;             /**< GS_PLAN_ASYM_STAGE_* */
    uint32_t roots;            /**< roots passed so far */
} gs_asym_plan_progress_t;

/** Plan request (gs_asym_planner_begin, gs_plan_asym). */
typedef struct {
    gs_real_t J[3];            /**< principal inertias [kg m^2] (body axes), triangle inequality */
    gs_real_t q_i[4];          /**< start attitude (unit) */
    gs_real_t q_f[4];          /**< target attitude (unit; q_f and -q_f are the same) */
    gs_real_t T;               /**< arrival time [s], > 0 */
    gs_real_t w_max;           /**< bound on |w(0)| (2-norm) [rad/s], > 0, <= GS_RATE_MAX */
    gs_cone_t cone;            /**< attitude constraint over [0, T] (kind GS_CONE_NONE for none) */
} gs_plan_asym_req_t;

/** The plan (gs_asym_planner_result, gs_plan_asym). */
typedef struct {
    gs_real_t w0[3];           /**< planned body rate at t = 0 [rad/s] */
    gs_real_t q_T[4];          /**< attitude the reference reaches at T */
    gs_real_t angle_error;     /**< angle between q_T and q_f [rad] */
    gs_real_t energy;          /**< kinetic energy 1/2 w.Jw [J] */
    gs_real_t cone_margin;     /**< worst angular margin to the cone over the samples [rad] (0 unconstrained) */
    uint32_t roots_found;      /**< roots continued to s = 1 that passed the final check */
    uint32_t iterations;       /**< Newton iterations */
    uint32_t evaluations;      /**< forward-model evaluations */
} gs_plan_asym_out_t;

/** Planner instance (caller-owned; no pointers into caller memory). */
typedef struct {
    gs_plan_asym_req_t req;    /**< the validated request */
    int32_t started;           /**< 1 after a successful begin */
    int32_t status;            /**< GS_PENDING while running, then the final status */
    int32_t stage;             /**< GS_PLAN_ASYM_STAGE_* */
    uint32_t work_used;        /**< units spent so far */
    uint32_t seed;             /**< current seed index */
    uint32_t n_seeds;          /**< seeds obtained */
    gs_real_t seeds[GS_PLAN_ASYM_SEEDS][3];  /**< seed rates w0 of the axisymmetrised roots [rad/s] */
    gs_real_t J_axi[3];        /**< axisymmetrised inertias */
    gs_real_t q_mpf[4];        /**< q_i* (x) q_f */
    int32_t isym;              /**< symmetry axis of J_axi */
    /* continuation state of the current seed */
    gs_real_t s;               /**< continuation parameter, 0 -> 1 */
    gs_real_t ds;              /**< continuation step */
    gs_real_t x[3];            /**< current w0 [rad/s] */
    gs_real_t r[3];            /**< attitude residual at x [rad] */
    gs_real_t rn;              /**< |r| */
    gs_real_t jac[9];          /**< dr/dw0 (row-major), Broyden updated */
    gs_real_t x_acc[3];        /**< last accepted point on the path */
    uint32_t fd_k;             /**< finite-difference column in progress */
    uint32_t newton_k;         /**< Newton iterations at this s */
    uint32_t check_k;          /**< check samples done */
    gs_real_t margin;          /**< worst cone margin so far */
    gs_real_t s_t;             /**< path parameter the Newton iteration is solving at */
    gs_asym_t mot;             /**< motion of the root being checked */
    /* results */
    int32_t have_best;         /**< 1 when best holds a passing root */
    gs_plan_asym_out_t best;   /**< least-energy passing root so far */
    uint32_t iterations;       /**< Newton iterations so far */
    uint32_t evaluations;      /**< forward-model evaluations so far */
    uint32_t roots;            /**< roots passed so far */
    int32_t last_error;        /**< most telling failure status, for the final error */
    int32_t seed_begun;        /**< nonzero while seed_pl plans seed n_seeds */
    uint32_t seed_work;        /**< units the seed planner spent, all seeds */
    gs_planner_t seed_pl;      /**< resumable axisymmetric planner for the seeds (plan.h) */
    /* the forward evaluation in progress, a stage per work unit */
    int32_t ev_stage;          /**< 0: none; 1: set-up stages of mot; 2: its sample at T begins; 3: the sample's next pieces */
    int32_t ev_site;           /**< the Newton step waiting for it (0: none) */
    gs_real_t ev_x[3];         /**< its rate w0 [rad/s] (Newton) */
    gs_real_t ev_d[3];         /**< the Newton step it tries [rad/s] */
    uint32_t sub_used;         /**< work units (stages) spent on the continuation and check */
} gs_asym_planner_t;

/**
 * Validate and start a plan (no heavy work).
 * @param p    planner (left not started on error)
 * @param req  request
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_INERTIA; GS_ERR_NOT_UNIT (q_i, q_f);
 *         GS_ERR_TIME (T <= 0); GS_ERR_RANGE (w_max <= 0 or > GS_RATE_MAX, a bad cone).
 */
gs_status_t gs_asym_planner_begin(gs_asym_planner_t *p, const gs_plan_asym_req_t *req);

/**
 * Spend at most `budget` work units (budget >= 1; overshoot <= GS_PLAN_ASYM_STEP_UNITS_MAX).
 * @param p       planner begun by gs_asym_planner_begin
 * @param budget  work units to spend, >= 1
 * @return GS_PENDING while unfinished; GS_OK when done and checked; or the final error
 *         (GS_ERR_NO_FEASIBLE_PLAN, GS_ERR_NO_CONVERGENCE, GS_ERR_RATE_LIMIT, GS_ERR_WORK_CAP).
 *         Once final, further calls return the same status with no work. GS_ERR_NOT_INIT
 *         for a planner never begun, GS_ERR_RANGE for budget 0, GS_ERR_NULL.
 */
gs_status_t gs_asym_planner_resume(gs_asym_planner_t *p, uint32_t budget);

/**
 * Progress for telemetry.
 * @param p    planner
 * @param out  progress (written on GS_OK)
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT.
 */
gs_status_t gs_asym_planner_progress(const gs_asym_planner_t *p, gs_asym_plan_progress_t *out);

/**
 * The plan, when finished with GS_OK.
 * @param p    planner
 * @param out  the plan (untouched unless GS_OK)
 * @return GS_OK; otherwise the planner's status (GS_PENDING or the final error), or
 *         GS_ERR_NULL, GS_ERR_NOT_INIT.
 */
gs_status_t gs_asym_planner_result(const gs_asym_planner_t *p, gs_plan_asym_out_t *out);

/**
 * One-shot: begin + resume(GS_PLAN_ASYM_WORK_MAX) + result (the planner instance on the stack).
 * @param req  request (as gs_asym_planner_begin)
 * @param out  the plan (untouched unless GS_OK)
 * @return as gs_asym_planner_begin / resume / result.
 */
gs_status_t gs_plan_asym(const gs_plan_asym_req_t *req, gs_plan_asym_out_t *out);

#endif /* GEOSLEW_PLAN_ASYM_H */
