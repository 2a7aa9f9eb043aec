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
 * Axis targets (sail family, spin phase free) and v free have a continuum of exact
 * solutions per branch (and spin-rate index m): the planner visits the branches in order of a
 * closed-form lower bound of their cost (F2 >= T z^2 min(g2^2, g3^2), z >= |u|_min sqrt(1 - A^2)
 * / T, |T u_x| <= A |u|, and the rate bound; docs/derivations.md §6), searches a branch by a
 * GS_PLAN_CONTINUUM_GRID-point scan plus at most GS_PLAN_FAMILY_GOLDEN_MAX golden-section
 * steps, and stops as soon as no unvisited branch can beat the best plan found. Costs within
 * a tolerance (1e-6 of the best plus 1e-10 of T (J w_max^2)^2) tie and are broken by the
 * smaller |w|^2.
 *
 * Work: the planner is resumable (gs_planner_begin_* / gs_planner_resume / gs_planner_result_*):
 * all state lives in a caller-owned gs_planner_t, work is counted in units (below) against a
 * hard cap per mode (GS_PLAN_CAP_*, GS_ERR_WORK_CAP when reached), and a resume call stops
 * after its budget. Every plan ends in a final check made on the outputs as reported (the
 * natural w0, or the spin v, zeta, psi, beta, flown as gs_natural_init / gs_spin_init set them
 * up): the forward model re-evaluated at T must reach the target within GS_PLAN_ANGLE_TOL
 * (axis target: the body-x pointing error against the unit axis), the reported rates must meet
 * the bound (|w| computed scaled by its largest component, so no square underflows: exact up
 * to 4 eps of w_max) and every output must be finite; otherwise GS_ERR_NO_CONVERGENCE, never a
 * wrong GS_OK. No heap, no recursion, no pointers into caller memory kept between calls.
 *
 * Scale limits (validated in floating point at begin): w_max >= GS_PLAN_W_MAX_MIN (else
 * GS_ERR_RANGE: below it the squared rates of the search leave the normal range of float32);
 * axis_R, the cone axis and boresight are normalised after scaling by their largest |component|,
 * so any finite non-zero vector is accepted (1e222 in double, 2^127 or 2^-121 in float).
 * Built with GS_PLAN_FLIGHT defined (the flight image, tools/target/image.mk), the planner is the
 * flight module's only: no cone check and no free v (a request with either is GS_ERR_CONFIG).
 */
#ifndef GEOSLEW_PLAN_H
#define GEOSLEW_PLAN_H

#include "geoslew/config.h"

#include "geoslew/coning.h"
#include "geoslew/types.h"

/** Grid points of the h_n scan per turn (2 pi) of chi (docs/derivations.md §6). */
#define GS_PLAN_GRID_PER_TURN 32u
/** Largest grid of the h_n scan [points]; a request needing more is GS_ERR_RANGE. */
#define GS_PLAN_GRID_MAX 4096u
/** Largest |n| of the logarithm branches scanned (and of the axial-root index m) for the
 *  exact-root modes; a request with more than 2 GS_PLAN_BRANCH_MAX + 1 branches is GS_ERR_RANGE. */
#define GS_PLAN_BRANCH_MAX 128
/** Largest |branch| of the continuum families (their branches are visited in order of a cost
 *  lower bound, so most are never searched). */
#define GS_PLAN_FAMILY_BRANCH_MAX 512
/** Illinois secant steps per bracket (half of it: golden-section steps of the cone check). */
#define GS_PLAN_REFINE_MAX 40u
/** Gauss-Newton steps polishing one root on the full quaternion residual. */
#define GS_PLAN_GN_MAX 4u
/** Samples of the cone check over [0, T] (before its golden-section refinement). */
#define GS_PLAN_CHECK_POINTS 128u
/** Grid points of chi over one turn per continuum-family branch (axis target, v free). */
#define GS_PLAN_CONTINUUM_GRID 96u
/** Smallest accepted rate bound w_max [rad/s] (GS_ERR_RANGE below; about 2e-4 arcsec/s): its
 *  square 1e-18 and those of the rates near the bound stay normal in float32. */
#ifdef GS_REAL_DOUBLE
#define GS_PLAN_W_MAX_MIN (1.0e-9)
#else
#define GS_PLAN_W_MAX_MIN (1.0e-9f)
#endif

/* ---- work accounting of the resumable planner (docs/derivations.md §6) ----
 * One work unit is about one scalar-equation evaluation (one sin/cos pair, one sqrt, one
 * atan2). Every atomic action of the planner is charged its units:
 *   h_n scan: a grid point 1; GS_PLAN_BRANCH_CHUNK branch tests at one point 1; a bracket's
 *     estimate 1; a vertex test 1; a refinement step 1; a near-bound root counted exactly 4 (rates 1, bound 3; least effort: 3 more, F2 and the effort measure in two actions)
 *   candidate: its rates 1; a forward-model evaluation (Gauss-Newton residual or Jacobian
 *     column) GS_PLAN_UNITS_FORWARD in two actions (set-up 1, evaluation 2); a Gauss-Newton
 *     step's solve 1; bound and cost 3 (least effort: 3 more); cone check:
 *     set-up 1, GS_PLAN_CONE_CHUNK samples 1, a golden-section step 1, the margin (two arc
 *     cosines) and the acceptance 1 (an action of its own: with the last golden-section step
 *     it was one unit of up to 7,645 instructions on Cortex-M3)
 *   families: GS_PLAN_FAMILY_CHUNK branch lower bounds 1; a family point 1 + 1 (rates) + 3 (cost; least effort: 3 more, the effort measure in an action of its own)
 *   final check: forward model at T GS_PLAN_UNITS_FORWARD (set-up 1, attitude at T 1, its miss 1), rate bound 1, F2 3, outputs 3
 *   F2 (spin plans) is always two actions: the bound with zeta and beta 1, gsp_f2 2 (a bound
 *   that fails ends the 3 units in one action)
 * A resume call runs actions while its spending is below its budget, so it spends at most
 * budget + GS_PLAN_STEP_UNITS_MAX - 1 units; a plan never spends more than its cap (an action
 * that could cross it is not started: GS_ERR_WORK_CAP). GS_PLAN_UNIT_INSN_M4F / _M3 bound
 * the instructions per unit of one action on each core, measured under PIL (images of
 * tools/target, tests/test_pil_planner.py; geoslew bench, plan_modes, every mode, budget 1:
 * worst per unit and worst resume(1) call 825 M4F / 5,903 M3, the cone check's set-up; before
 * the cone margin had an action of its own, 932 / 7,645 for one unit); per action over the SR
 * cases of the flight module 924 M4F / 6,784 M3 (README, issue 10, bounded steps). */
/** Branch tests of the h_n scan charged as one work unit (at one grid point). */
#define GS_PLAN_BRANCH_CHUNK 4
/** Family branch lower bounds per unit (one: two were ~5,400 instructions on Cortex-M3, the
 *  costliest family action after F2 was split). */
#define GS_PLAN_FAMILY_CHUNK 1
/** Cone-check samples charged as one work unit. */
#define GS_PLAN_CONE_CHUNK 2u
/** Work units of one forward-model evaluation (set-up 1 + evaluation 2, two actions). */
#define GS_PLAN_UNITS_FORWARD 3u
/** Most work units one planner action is charged: a resume call overshoots its budget by
 *  at most GS_PLAN_STEP_UNITS_MAX - 1, and an action is not started when it could cross the cap. */
#define GS_PLAN_STEP_UNITS_MAX 4u
/** Golden-section steps per family branch (from a bracket of two grid steps). */
#define GS_PLAN_FAMILY_GOLDEN_MAX 24u
/** Bound on the instructions per work unit of one action on Cortex-M4F (worst measured 825,
 *  the cone check's set-up; PIL: tests/test_pil_planner.py, geoslew bench plan_modes). */
#define GS_PLAN_UNIT_INSN_M4F 1000u
/** Bound on the instructions per work unit of one action on Cortex-M3 (worst measured 5,903,
 *  the cone check's set-up; no FPU; PIL as GS_PLAN_UNIT_INSN_M4F). */
#define GS_PLAN_UNIT_INSN_M3 6500u
/** Hard caps on the total work of one plan [units], per mode; reaching one ends the plan with
 *  GS_ERR_WORK_CAP. */
#define GS_PLAN_CAP_NATURAL 200000u
/** Work cap of a full-attitude spin-repointing plan (GS_PLAN_MODE_SPIN) [units]. */
#define GS_PLAN_CAP_SPIN 200000u
/** Work cap of an axis-target (sail family) plan (GS_PLAN_MODE_FAMILY) [units]. */
#define GS_PLAN_CAP_FAMILY 12000u
/** Work cap of a v-free spin plan (GS_PLAN_MODE_VFREE) [units]. */
#define GS_PLAN_CAP_VFREE 60000u
/** Final check: largest attitude error at T [rad] of a GS_OK plan (axis target: body-x
 *  pointing error), re-evaluated by the forward model. */
#ifdef GS_REAL_DOUBLE
#define GS_PLAN_ANGLE_TOL (1.0e-9)
#else
#define GS_PLAN_ANGLE_TOL (1.0e-3f)
#endif
/** Planning modes (each has its own cap): natural motion (exact roots, GS_PLAN_CAP_NATURAL). */
#define GS_PLAN_MODE_NATURAL 1
/** Planning mode: spin repointing to a full attitude, fixed v (exact roots, GS_PLAN_CAP_SPIN). */
#define GS_PLAN_MODE_SPIN 2
/** Planning mode: spin repointing to an axis target (continuum family, GS_PLAN_CAP_FAMILY). */
#define GS_PLAN_MODE_FAMILY 3
/** Planning mode: spin repointing with a free v: continuum family, GS_PLAN_CAP_VFREE. */
#define GS_PLAN_MODE_VFREE 4

/** Attitude constraint on a body boresight over the whole manoeuvre [0, T]. */
typedef enum {
    GS_CONE_NONE = 0,      /**< unconstrained */
    GS_CONE_KEEP_OUT = 1,  /**< boresight stays outside the cone */
    GS_CONE_KEEP_IN = 2    /**< boresight stays inside the cone */
} gs_cone_kind_t;

/** Cone constraint: keep a body boresight out of (or inside) a cone fixed in the reference
 *  frame over [0, T]; checked on GS_PLAN_CHECK_POINTS samples refined by golden section. */
typedef struct {
    int32_t kind;              /**< gs_cone_kind_t */
    gs_real_t boresight_B[3];  /**< boresight, body axes (any non-zero length) */
    gs_real_t axis_R[3];       /**< cone axis, reference-frame axes (any non-zero length) */
    gs_real_t half_angle;      /**< cone half angle [rad], 0 < half_angle < pi */
} gs_cone_t;

/** Natural-motion planning request (gs_plan_natural, gs_planner_begin_natural; read only). */
typedef struct {
    gs_real_t J1;              /**< axial inertia of diag(J1, Js, Js), body x [kg m^2], > 0 */
    gs_real_t Js;              /**< transverse inertia of diag(J1, Js, Js), body y and z [kg m^2], > 0 */
    gs_real_t q_i[4];          /**< start attitude (unit) */
    gs_real_t q_f[4];          /**< target attitude (unit; q_f and -q_f are the same) */
    gs_real_t T;               /**< arrival time [s] (the manoeuvre's T - tau), > 0 */
    gs_real_t w_max;           /**< bound on |w(0)| (2-norm) [rad/s], GS_PLAN_W_MAX_MIN to GS_RATE_MAX */
    gs_cone_t cone;            /**< attitude constraint (kind GS_CONE_NONE for none) */
} gs_plan_natural_req_t;

/** Natural-motion plan (written only on GS_OK). */
typedef struct {
    gs_real_t w0[3];           /**< planned body rate at t = 0 [rad/s, body axes] */
    gs_real_t q_T[4];          /**< attitude the reference reaches at T */
    gs_real_t angle_error;     /**< angle between q_T and q_f [rad] */
    gs_real_t energy;          /**< kinetic energy 1/2 w.Jw [J] */
    gs_real_t cone_margin;     /**< worst angular margin to the cone over [0, T] [rad] (0 when unconstrained) */
    uint32_t roots_found;      /**< exact solutions found inside the rate bound: the roots of h_n
                                    the scan counted; >= 1 on GS_OK (the chosen plan is one: a rest
                                    plan or an axial root, which the scan does not count, gives 1) */
    uint32_t iterations;       /**< refinement iterations (secant + Gauss-Newton) */
    uint32_t evaluations;      /**< scalar-equation plus forward-model evaluations */
    int32_t branch;            /**< logarithm branch n of the chosen root */
} gs_plan_natural_out_t;

/** What a spin-repointing plan reaches (gs_plan_spin_req_t.target). */
typedef enum {
    GS_TARGET_ATTITUDE = 0,    /**< reach q_f */
    GS_TARGET_AXIS = 1         /**< point body x along axis_R; final spin phase free */
} gs_target_kind_t;

/** What a spin-repointing plan minimises over the exact roots (N: the reference's torque,
 *  docs/derivations.md §5). */
typedef enum {
    GS_PLAN_COST_F2 = 0,       /**< F2 = integral of |N|^2 (the thesis's objective, eq 5.44; docs/derivations.md §5) */
    GS_PLAN_COST_EFFORT = 1    /**< sqrt(T F2) + |J (w(0) - w_start)| + |J (w(T) - w_end)| [N m s]:
                                    a bound on the accumulated torque of the reference (Cauchy-
                                    Schwarz) plus the momentum changes to join it and to leave it */
} gs_plan_cost_t;

/** Spin-repointing planning request (gs_plan_spin, gs_planner_begin_spin; read only). */
typedef struct {
    gs_real_t J[3];            /**< principal inertias [kg m^2], body x first */
    gs_real_t v;               /**< spin rate about body x [rad/s] (ignored when v_free) */
    gs_real_t q_i[4];          /**< start attitude (unit) */
    int32_t target;            /**< gs_target_kind_t */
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

/** Spin-repointing plan (written only on GS_OK): the family member a = [-psi, zeta sin beta,
 *  zeta cos beta], b0 = v, b1 = -1 (docs/derivations.md §3 and §6). */
typedef struct {
    gs_real_t v;               /**< planned spin rate about body x [rad/s] (the request's v unless v_free) */
    gs_real_t zeta;            /**< planned transverse (coning) rate [rad/s] */
    gs_real_t psi;             /**< planned rate parameter psi [rad/s]: the transverse rate turns at alpha = v + psi */
    gs_real_t beta;            /**< planned phase of the transverse rate at t = 0 [rad] */
    gs_real_t q_T[4];          /**< attitude reached at T */
    gs_real_t angle_error;     /**< attitude error at T [rad] (axis target: body-x pointing error) */
    gs_real_t F2;              /**< integral of |N|^2 over [0, T] [N^2 m^2 s] (docs/derivations.md §5) */
    gs_real_t effort;          /**< the GS_PLAN_COST_EFFORT measure of the chosen plan [N m s] */
    gs_real_t cone_margin;     /**< worst angular margin to the cone [rad] */
    uint32_t roots_found;      /**< exact roots (or continuum branches with a feasible member)
                                    inside the bounds; >= 1 on GS_OK (as gs_plan_natural_out_t:
                                    a pure spin about body x, an axial root, counts 1) */
    uint32_t iterations;       /**< refinement iterations (secant, Gauss-Newton, golden section) */
    uint32_t evaluations;      /**< scalar-equation plus forward-model evaluations */
    int32_t branch;            /**< logarithm branch n of the chosen plan */
} gs_plan_spin_out_t;

/* ---- resumable planner (docs/derivations.md §6) ------------------------------------ */

/** Planning stages, reported in gs_plan_progress_t.stage. */
typedef enum {
    GS_PLAN_STAGE_IDLE = 0,    /**< never begun, or begin failed */
    GS_PLAN_STAGE_SETUP = 1,   /**< request validated, nothing computed yet */
    GS_PLAN_STAGE_SCAN = 2,    /**< grid scan of h_n counting roots (pass 0) */
    GS_PLAN_STAGE_REFINE = 3,  /**< grid scan refining the roots that can win (pass 1, 2, axial roots) */
    GS_PLAN_STAGE_FAMILY = 4,  /**< continuum family search (axis target or v free) */
    GS_PLAN_STAGE_CHECK = 5,   /**< final forward-model check of the chosen plan */
    GS_PLAN_STAGE_DONE = 6     /**< finished; the final status is kept */
} gs_plan_stage_t;

/** Planning progress, for telemetry. Work is counted in work units (see GS_PLAN_UNIT_*). */
typedef struct {
    uint32_t work_used;   /**< units spent so far */
    uint32_t work_cap;    /**< hard cap for this plan (per mode, GS_PLAN_CAP_*) */
    int32_t  stage;       /**< gs_plan_stage_t */
    uint32_t roots;       /**< roots (or family branches) counted so far */
} gs_plan_progress_t;

/** Private: the planning problem q(T) = q_i (x) exp(T a) (x) exp(T (b0 + b1 a_x) e_x) and the
 *  best feasible root so far (docs/derivations.md §6). Not part of the API; fields may change. */
typedef struct {
    int32_t kind;               /**< 1 natural, 2 spin */
    int32_t mode;               /**< GS_PLAN_MODE_* */
    gs_real_t qi[4];            /**< start attitude, normalised */
    gs_real_t qf[4];            /**< target attitude, normalised (axis target: body x along the axis, the shortest rotation from the identity) */
    gs_real_t Q[4];             /**< relative attitude qi* (x) qf */
    gs_real_t T;                /**< arrival time [s] */
    gs_real_t b0;               /**< constant part of the spin rate about body x [rad/s] (0: natural, v: spin) */
    gs_real_t b1;               /**< coefficient of a_x in the spin rate: (Js - J1)/J1 natural, -1 spin */
    gs_real_t J[3];             /**< principal inertias [kg m^2], body x first */
    gs_real_t v;                /**< spin rate (spin plans) [rad/s] */
    gs_real_t w_max;            /**< rate bound [rad/s] */
    gs_real_t psi_max;          /**< spin plans: bound on |psi| [rad/s] */
    int32_t effort;             /**< spin plans: minimise the effort measure instead of F2 */
    int32_t v_free;             /**< nonzero: v is a free parameter, GS_PLAN_MODE_VFREE */
    int32_t axis_target;        /**< nonzero: axis target (GS_PLAN_MODE_FAMILY) */
    gs_real_t axis[3];          /**< axis target, unit, reference axes */
    gs_real_t w_start[3];       /**< body rate before the manoeuvre [rad/s] (effort measure) */
    gs_real_t w_end[3];         /**< body rate wanted after it [rad/s] (effort measure) */
    gs_real_t A;                /**< |(Q0, Q1)|, at most 1 */
    gs_real_t gamma;            /**< atan2(Q1, Q0) [rad] */
    gs_real_t Dmin;             /**< sqrt(1 - A^2), the least D(chi) */
    gs_real_t s_max;            /**< bound on |s| = T |a_x| [rad] */
    gs_real_t rot_max;          /**< bound on |u| = T |a| (rotation angle of exp(T a)) [rad] */
    gs_cone_t cone;             /**< attitude constraint, unit vectors */
    gs_real_t cos_cone;         /**< cos of the cone half angle */
    int32_t have;               /**< nonzero once a feasible plan has been accepted */
    gs_real_t est_min;          /**< least cost estimate of the roots counted by the first scan pass */
    gs_real_t best_cost;        /**< cost of the best plan (F2 [N^2 m^2 s] or effort [N m s]) */
    gs_real_t best_a[3];        /**< a of the best plan [rad/s] */
    gs_real_t best_b0;          /**< b0 of the best plan [rad/s] */
    gs_real_t best_margin;      /**< cone margin of the best plan [rad] */
    gs_real_t best_rate2;       /**< |w|^2 of the best plan [rad^2/s^2] (breaks cost ties) */
    gs_real_t ctol;             /**< costs closer than this tie (broken by the smaller |w|^2) */
    int32_t best_n;             /**< logarithm branch of the best plan */
    uint32_t roots;             /**< roots (or family branches) counted */
    uint32_t iters;             /**< refinement iterations */
    uint32_t evals;             /**< scalar-equation and forward-model evaluations */
    gs_real_t f2_zeta;          /**< F2 in two actions: |(a_y, a_z)| of the member being costed [rad/s] */
    gs_real_t f2_beta;          /**< F2 in two actions: atan2(a_y, a_z) of that member [rad] */
} gs_plan_problem_t;

/** Private: a bracket of h_n waiting to be refined, with |theta + 2 pi n| (u) and s at its ends. */
typedef struct {
    gs_real_t xa;               /**< chi at the first end [rad] */
    gs_real_t ha;               /**< h_n at xa */
    gs_real_t ua;               /**< |theta + 2 pi n| at xa [rad] */
    gs_real_t sa;               /**< s at xa [rad] */
    gs_real_t xb;               /**< chi at the second end [rad] */
    gs_real_t hb;               /**< h_n at xb */
    gs_real_t ub;               /**< |theta + 2 pi n| at xb [rad] */
    gs_real_t sb;               /**< s at xb [rad] */
    int32_t n;                  /**< logarithm branch */
} gs_plan_bracket_t;

/** Private: one candidate's pipeline (refine -> rates -> Gauss-Newton polish -> offer with
 *  the cone check), one bounded action per call. */
typedef struct {
    int32_t step;               /**< pipeline step due next (plan.c J_*); 0: idle */
    int32_t n;                  /**< logarithm branch of the candidate */
    int32_t count_only;         /**< nonzero: refine a near-bound root only to count it */
    gs_real_t xa;               /**< Illinois bracket: first end [rad] */
    gs_real_t ha;               /**< h_n at xa (halved by the Illinois rule) */
    gs_real_t xb;               /**< Illinois bracket: second end [rad] */
    gs_real_t hb;               /**< h_n at xb */
    gs_real_t x;                /**< current chi iterate [rad] */
    int32_t side;               /**< end replaced by the last Illinois step (-1, 0, 1) */
    uint32_t it;                /**< Illinois steps taken, <= GS_PLAN_REFINE_MAX */
    gs_real_t a[3];             /**< candidate a [rad/s] */
    gs_real_t b0;               /**< candidate b0 [rad/s] */
    gs_real_t r[3];             /**< quaternion residual (vector part of qf* (x) q(T)) at a */
    gs_real_t Jm[3][3];         /**< forward-difference Jacobian of r with respect to a [s] */
    gs_real_t best;             /**< |r| at a */
    gs_real_t h;                /**< base difference step of the Jacobian [rad/s] */
    gs_real_t tp[3];            /**< trial point of the forward model [rad/s] */
    gs_real_t gstep;            /**< difference step of the current Jacobian column [rad/s] */
    uint32_t gn_it;             /**< Gauss-Newton steps taken, <= GS_PLAN_GN_MAX */
    uint32_t col;               /**< Jacobian column due next, 0..2 */
    int32_t fwd;                /**< 1: the forward model at tp is set up in mot, evaluation next */
    gs_real_t cost;             /**< candidate cost (F2 [N^2 m^2 s] or effort [N m s]) */
    gs_coning_t mot;            /**< the candidate motion (forward model, cone check) */
    gs_coning_stepper_t stp;    /**< stp.mot is re-pointed at mot on every action */
    gs_real_t sgn;              /**< cone check: 1 keep-out, -1 keep-in */
    gs_real_t dt;               /**< cone check: sample spacing T / (GS_PLAN_CHECK_POINTS - 1) [s] */
    gs_real_t worst;            /**< cone check: worst sgn cos(boresight, axis) so far */
    gs_real_t lo;               /**< cone golden section: lower end [s] */
    gs_real_t hi;               /**< cone golden section: upper end [s] */
    gs_real_t x1;               /**< cone golden section: inner point 1 [s] */
    gs_real_t x2;               /**< cone golden section: inner point 2 [s] */
    gs_real_t g1;               /**< sgn cos at x1 */
    gs_real_t g2;               /**< sgn cos at x2 */
    uint32_t ck;                /**< cone samples taken, <= GS_PLAN_CHECK_POINTS */
    uint32_t kw;                /**< index of the worst cone sample */
    uint32_t cit;               /**< cone golden-section steps, <= GS_PLAN_REFINE_MAX / 2 */
} gs_plan_job_t;

/** Private: the driver loops (grid scan, axial roots, spherical branches, family search). */
typedef struct {
    int32_t step;               /**< driver step due next (plan.c D_*) */
    int32_t ret;                /**< family point: step to return to after its cost (plan.c R_*) */
    int32_t pass;               /**< scan pass: 0 counts roots, 1 refines those that can win, 2 refines all */
    gs_real_t threshold;        /**< pass >= 1: largest cost estimate refined */
    int32_t nlo;                /**< lowest branch scanned */
    int32_t nhi;                /**< highest branch scanned */
    int32_t n;                  /**< branch due next */
    int32_t m;                  /**< axial-root index, or v-free spin-rate visiting index, due next */
    int32_t mlo;                /**< lowest v-free spin-rate index */
    int32_t mhi;                /**< highest v-free spin-rate index; h_n scan: last branch tested at the current grid point */
    int32_t mmax;               /**< largest |m| of the axial roots, <= GS_PLAN_BRANCH_MAX */
    uint32_t npts;              /**< grid points of the scan, <= GS_PLAN_GRID_MAX */
    uint32_t k;                 /**< grid point due next */
    gs_real_t chi_lo;           /**< first grid point [rad] */
    gs_real_t dchi;             /**< grid step [rad] */
    gs_real_t chi;              /**< current grid point [rad] */
    gs_real_t sc;               /**< sin chi (recurrence, re-anchored every 64 points) */
    gs_real_t cc;               /**< cos chi */
    gs_real_t dsc;              /**< sin dchi */
    gs_real_t dcc;              /**< cos dchi */
    gs_real_t th;               /**< theta at the current point [rad] */
    gs_real_t f;                /**< A sin(chi) / D at the current point */
    gs_real_t s;                /**< s at the current point [rad] */
    gs_real_t thp;              /**< theta at the previous point [rad] */
    gs_real_t sp;               /**< s at the previous point [rad] */
    gs_real_t fp;               /**< f at the previous point */
    gs_real_t thpp;             /**< theta two points back [rad] */
    gs_real_t spp;              /**< s two points back [rad] */
    gs_real_t fpp;              /**< f two points back */
    gs_plan_bracket_t pend[2];  /**< brackets waiting to be processed */
    uint32_t npend;             /**< brackets in pend */
    uint32_t ipend;             /**< bracket due next */
    /* family search */
    uint32_t done_bits[33];     /**< branches visited (axis target), by visiting index */
    int32_t idx;                /**< family: branch visiting index due next */
    int32_t pick_idx;           /**< axis target: visiting index of the least lower bound, -1 none */
    int32_t pick_n;             /**< branch being searched */
    int32_t pick_m;             /**< spin-rate index being searched (v free) */
    gs_real_t pick_lb;          /**< least cost lower bound among the unvisited branches */
    gs_real_t lo;               /**< family golden section: lower end [rad] */
    gs_real_t hi;               /**< family golden section: upper end [rad] */
    gs_real_t x1;               /**< family golden section: inner point 1 [rad] */
    gs_real_t x2;               /**< family golden section: inner point 2 [rad] */
    gs_real_t f1;               /**< cost at x1 */
    gs_real_t f2;               /**< cost at x2 */
    gs_real_t fbest;            /**< least cost on the branch's grid */
    gs_real_t chib;             /**< chi of fbest [rad] */
    uint32_t gk;                /**< family grid point due next, <= GS_PLAN_CONTINUUM_GRID */
    uint32_t git;               /**< family golden-section steps, <= GS_PLAN_FAMILY_GOLDEN_MAX */
    int32_t found;              /**< nonzero once the branch's grid has a feasible point */
    gs_real_t px;               /**< family point chi [rad] */
    gs_real_t pa[3];            /**< a at px [rad/s] */
    gs_real_t pb0;              /**< b0 at px [rad/s] */
    gs_real_t pcost;            /**< cost at px */
    int32_t pok;                /**< nonzero: px meets the rate bound with a finite cost */
    gs_real_t zk;               /**< lower-bound constant sqrt(1 - A^2) */
    gs_real_t gc2;              /**< lower-bound constant J2 + J1 - J3 [kg m^2] */
    gs_real_t gc3;              /**< lower-bound constant J3 + J1 - J2 [kg m^2] */
    gs_real_t qT[4];            /**< final check: attitude reached at T */
    gs_real_t err;              /**< final check: attitude error at T [rad] */
} gs_plan_driver_t;

/** Planner instance: all state of one resumable plan, caller-owned, no pointers into caller
 *  memory (it may be copied between calls). Fields are private; use the functions below. */
typedef struct {
    uint32_t magic;             /**< set by a successful begin */
    int32_t status;             /**< GS_PENDING while running, else the final status */
    int32_t stage;              /**< gs_plan_stage_t */
    uint32_t work_used;         /**< work units spent [units] */
    uint32_t work_cap;          /**< hard cap of this plan's mode [units] (GS_PLAN_CAP_*) */
    gs_plan_problem_t pb;       /**< the problem and the best plan so far */
    gs_plan_driver_t drv;       /**< the driver loops */
    gs_plan_job_t job;          /**< the candidate pipeline */
    gs_plan_natural_out_t nat_out;  /**< result of a finished natural-motion plan */
    gs_plan_spin_out_t spin_out;    /**< result of a finished spin plan */
} gs_planner_t;

/** Start a natural-motion plan (same request and input statuses as gs_plan_natural); no heavy
 *  work (validation and set-up only, at most a few dozen floating-point operations).
 *  @param p    planner instance (caller-owned; overwritten, also on error)
 *  @param req  request: inertia [kg m^2], attitudes (reference frame), T [s], w_max [rad/s], cone;
 *              read only, copied (not referenced after the call)
 *  @return GS_OK when started (then call gs_planner_resume), GS_ERR_NULL, or the input statuses
 *          of gs_plan_natural; on error *p is left not started (gs_planner_resume then returns
 *          GS_ERR_NOT_INIT). See docs/derivations.md §6. */
gs_status_t gs_planner_begin_natural(gs_planner_t *p, const gs_plan_natural_req_t *req);

/** Start a spin-repointing plan (full attitude, axis target / sail family, or v free).
 *  @param p    planner instance (caller-owned; overwritten, also on error)
 *  @param req  request (units as gs_plan_spin_req_t); read only, copied (not referenced after the call)
 *  @return GS_OK when started, GS_ERR_NULL, or the input statuses of gs_plan_spin; on error
 *          *p is left not started. See docs/derivations.md §6. */
gs_status_t gs_planner_begin_spin(gs_planner_t *p, const gs_plan_spin_req_t *req);

/** Spend at most `budget` work units on the plan (overshoot at most GS_PLAN_STEP_UNITS_MAX - 1).
 *  @param p       a begun planner (may have been copied since the last call)
 *  @param budget  work units for this call, >= 1 (0 on an unfinished plan is GS_ERR_RANGE, no work)
 *  @return GS_PENDING while unfinished; GS_OK when done and the final check passed (within
 *          GS_PLAN_ANGLE_TOL); otherwise the final error: GS_ERR_RATE_LIMIT (no root within
 *          the rate bound), GS_ERR_NO_FEASIBLE_PLAN (roots, none keeping the cone),
 *          GS_ERR_NO_CONVERGENCE (the final check failed: miss above GS_PLAN_ANGLE_TOL, rate
 *          bound not met, or the forward model not evaluable), GS_ERR_WORK_CAP (the mode's
 *          GS_PLAN_CAP_* reached; the root count itself is not limited: every counted root
 *          costs work, docs/derivations.md §17), GS_ERR_NONFINITE (an output would not be finite). Once final, further calls return
 *          the same status and do no work. GS_ERR_NULL; GS_ERR_NOT_INIT for a planner never
 *          begun or whose begin failed. See docs/derivations.md §6. */
gs_status_t gs_planner_resume(gs_planner_t *p, uint32_t budget);

/** Progress of a plan, for telemetry (read only: no work is done).
 *  @param p    planner (begun or not)
 *  @param out  progress (written only on GS_OK)
 *  @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT for a planner never begun (*out untouched). */
gs_status_t gs_planner_progress(const gs_planner_t *p, gs_plan_progress_t *out);

/** Result of a finished natural-motion plan (a copy; the planner is not changed).
 *  @param p    planner
 *  @param out  the plan (units as gs_plan_natural_out_t), written only on GS_OK
 *  @return GS_OK when finished with GS_OK and begun by gs_planner_begin_natural; otherwise the
 *          planner's status (GS_PENDING, the final error), GS_ERR_CONFIG for a spin plan,
 *          GS_ERR_NOT_INIT, GS_ERR_NULL. */
gs_status_t gs_planner_result_natural(const gs_planner_t *p, gs_plan_natural_out_t *out);

/** Result of a finished spin plan (a copy; the planner is not changed).
 *  @param p    planner
 *  @param out  the plan (units as gs_plan_spin_out_t), written only on GS_OK
 *  @return as gs_planner_result_natural, GS_ERR_CONFIG for a natural plan. */
gs_status_t gs_planner_result_spin(const gs_planner_t *p, gs_plan_spin_out_t *out);

/** Least-energy natural motion from q_i reaching q_f at T, in one call: begin + resume up to
 *  GS_PLAN_CAP_NATURAL units + result (docs/derivations.md §6); the planner lives on the
 *  caller's stack (sizeof(gs_planner_t)). Not for a control step: use the resumable planner.
 *  @param req  request: J1, Js [kg m^2], q_i, q_f (reference frame, unit), T [s], w_max [rad/s], cone
 *  @param out  the plan, written only on GS_OK: w0 [rad/s, body], q_T, angle_error [rad], energy [J]
 *  @return never GS_PENDING (one resume of GS_PLAN_CAP_NATURAL + GS_PLAN_STEP_UNITS_MAX units
 *          ends every plan);
 *          GS_OK: the final check met (q_f reached within GS_PLAN_ANGLE_TOL by the forward model
 *          of w0 as gs_natural_init flies it, the scaled rate bound, finite outputs);
 *          bad input, at begin: GS_ERR_NULL (req or out); GS_ERR_NONFINITE (J1, Js, T, w_max,
 *          q_i, q_f, a cone vector or half angle); GS_ERR_NOT_UNIT (q_i or q_f beyond
 *          GS_QUAT_NORM_TOL of unit); GS_ERR_INERTIA (J1 or Js <= 0, J1 > 2 Js); GS_ERR_TIME
 *          (T <= 0); GS_ERR_ZERO_NORM (zero cone axis or boresight); GS_ERR_CONFIG (a cone in
 *          a GS_PLAN_FLIGHT build); GS_ERR_RANGE (w_max < GS_PLAN_W_MAX_MIN or > GS_RATE_MAX,
 *          unknown cone kind, half angle outside (0, pi), w_max T needing more than
 *          GS_PLAN_GRID_MAX grid points or 2 GS_PLAN_BRANCH_MAX + 1 branches);
 *          no plan, after the search: GS_ERR_RATE_LIMIT (no exact root within w_max);
 *          GS_ERR_NO_FEASIBLE_PLAN (roots within w_max exist, none keeps the cone constraint or
 *          has a finite cost); GS_ERR_NO_CONVERGENCE (the best root misses q_f by more than
 *          GS_PLAN_ANGLE_TOL, or the final check on the reported outputs fails);
 *          GS_ERR_NONFINITE (an output would not be finite); GS_ERR_WORK_CAP (the mode's cap
 *          GS_PLAN_CAP_NATURAL spent first). out is untouched on every status but GS_OK. */
gs_status_t gs_plan_natural(const gs_plan_natural_req_t *req, gs_plan_natural_out_t *out);

/** Least-F2 (or least-effort, req->cost) spin-repointing plan in one call (begin + resume up to
 *  the mode's cap + result; docs/derivations.md §6).
 *  @param req  request (units as gs_plan_spin_req_t; body axes for J and rates, reference
 *              frame for attitudes and axis_R)
 *  @param out  the plan, written only on GS_OK
 *  @return never GS_PENDING; the statuses of gs_plan_natural with these changes:
 *          GS_ERR_NONFINITE also for J, a fixed v, axis_R, and (least effort) w_start or
 *          w_end; GS_ERR_INERTIA for J not positive or breaking the triangle inequality;
 *          GS_ERR_CONFIG for an unknown target kind or cost, v_free with an axis target, and
 *          (GS_PLAN_FLIGHT builds) v_free or a cone; GS_ERR_ZERO_NORM also for a zero axis_R;
 *          GS_ERR_RATE_LIMIT also at begin when a fixed |v| >= w_max (any sign of v is
 *          allowed); GS_ERR_RANGE as gs_plan_natural (the axis family accepts up to
 *          2 GS_PLAN_FAMILY_BRANCH_MAX + 1 branches, v free also bounds the spin-rate
 *          indices); GS_ERR_NO_FEASIBLE_PLAN also when no member of the family (axis target, v
 *          free) keeps the constraint; GS_ERR_WORK_CAP when the mode's cap
 *          (GS_PLAN_CAP_SPIN, GS_PLAN_CAP_FAMILY or GS_PLAN_CAP_VFREE) is spent first, e.g. an
 *          axis target whose members within the bound cannot be flown (|psi| > GS_RATE_MAX,
 *          or in float phases beyond 2 GS_PHASE_MAX: ranked last, docs/derivations.md §17).
 *          out is untouched on every status but GS_OK. */
gs_status_t gs_plan_spin(const gs_plan_spin_req_t *req, gs_plan_spin_out_t *out);

#endif /* GEOSLEW_PLAN_H */
