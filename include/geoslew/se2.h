/**
 * @file se2.h
 * @brief SE(2) wheeled robot of Chapter 3: exact optimal motions, the resumable planner with
 *        circle obstacles, the reachable set, and the unit-speed (elastica) motion.
 *
 * Model (docs/derivations.md §10): X' = v cos θ, Y' = v sin θ, θ' = ω on the
 * scaled time t = τ/T ∈ [0, 1], cost J = ½∫₀¹ (v² + c ω²) dt. Pontryagin: v = λ1,
 * ω = λ3/c, H = ½(λ1² + λ3²/c), M = λ1² + λ2² (Casimir), and J = H along an extremal.
 * Frames: world X, Y [m] with the start pose at the origin heading +X; θ [rad] from +X.
 * Velocities returned by the evaluators are real-time [m/s], [rad/s] (scaled ones / T).
 *
 * The thesis's family ("force along +Y", v(0) = 0) in its internal form keeps the
 * complementary parameter m' exactly (the planner meets roots with 1 - m ~ 1e-12):
 * - circulating (m = M/2H < 1): θ = am(u|m), u = αt, α = √(2H/c), X = s m sn²/(1 + dn),
 *   Y = s (F - E)(am u|m), s = √(c/m);
 * - oscillating (m > 1, μ = 2H/M): w = √(M/c) t, θ = arcsin(√μ sn(w|μ)),
 *   X = √c √μ (1 - cn w), Y = √c (F - E)(am w|μ).
 * Other quadrants follow by v -> -v ((X,Y,θ) -> (-X,-Y,θ)) and the reflection about X
 * ((X,Y,θ) -> (X,-Y,-θ)). The general extremal (any initial costate) is the same curve
 * shifted in u and rotated (gs_se2_motion_init_costate).
 *
 * Elliptic kernels: elliptic.h (Landen sn/cn/dn on m', Carlson RF/RD); E and F of any
 * amplitude are reduced by nπ (F = 2nK + F(r), F - E = (m/3)(2n RD(0,m',1) + sin³r RD(...))).
 */
#ifndef GEOSLEW_SE2_H
#define GEOSLEW_SE2_H

#include "geoslew/config.h"

#include "geoslew/types.h"
#include "geoslew/elliptic.h"

/** Regimes of an extremal. */
#define GS_SE2_CIRCULATING 0   /**< m < 1: θ = am, monotonic */
#define GS_SE2_OSCILLATING 1   /**< m > 1: θ swings, |θ| < arcsin √μ */

/** Largest circulating branch (full extra turns k = 0..GS_SE2_BRANCH_MAX); oscillating
 *  crossings j = 0..2 GS_SE2_BRANCH_MAX + 1. */
#define GS_SE2_BRANCH_MAX 12
/** Scan cells per branch, z = -ln m' = Z_MIN + (Z_MAX - Z_MIN)(i/CELLS)^2. */
#define GS_SE2_SCAN_CELLS 48
/** Refinement steps per bracketed root (Illinois regula falsi with bisection fallback). */
#define GS_SE2_REFINE_MAX 60
/** Golden-section steps of a fold search: three scan values of one sign with an extremum
 *  between them may hide two close roots; the extremum is located and, when it has the
 *  other sign, both roots are bracketed. */
#define GS_SE2_FOLD_MAX 40
/** Solutions kept per plan (the cheapest; the count of all found is reported). */
#define GS_SE2_SOL_MAX 24
/** Circle obstacles per request. */
#define GS_SE2_OBST_MAX 8
/** Samples of the collision check per segment (with the speed-bound margin, see below). */
#define GS_SE2_CHECK_SAMPLES 256
/** Waypoint candidates for a two-segment plan: directions around the obstacle x radii x
 *  waypoint headings. */
#define GS_SE2_WP_DIRS 12
#define GS_SE2_WP_RADII 2     /**< waypoint distances from the obstacle per direction */
#define GS_SE2_WP_HEADINGS 3  /**< waypoint headings per position */
/** Work cap of one plan [units] without obstacles / with obstacles (GS_ERR_WORK_CAP). One
 *  unit is one ratio evaluation (K by AGM, RD(0, m', 1), one RF, one RD), one endpoint of the
 *  fixed-c shooting, or one collision-check sample (about 2,000 / 30,000 instructions on
 *  Cortex-M4F / M3 per ratio evaluation, measured through geoslew bench). */
#define GS_SE2_CAP_FREE 8000u     /**< work cap without obstacles [units] */
#define GS_SE2_CAP_OBST 400000u   /**< work cap with obstacles [units] */
/** Fixed-c search: seeds of the Newton shooting on the initial costate (Halton points,
 *  logistic-mapped, at three scales), Newton iterations per seed (4 units each: the endpoint
 *  and a forward-difference Jacobian), and its work cap. */
#define GS_SE2_FIXED_SEEDS 120    /**< seeds of the fixed-c shooting */
#define GS_SE2_FIXED_ITER 30      /**< Newton iterations per seed */
#define GS_SE2_CAP_FIXED 16000u   /**< work cap of the fixed-c search [units] */
/** Largest overshoot of a resume budget [units]. */
#define GS_SE2_STEP_UNITS_MAX 1u
/** Largest |X|, |Y| of a target or obstacle [m], largest T [s], c range. */
#define GS_SE2_POS_MAX GS_R(1.0e3)   /**< largest |X|, |Y| of a target or obstacle [m] */
#define GS_SE2_T_MAX GS_R(1.0e6)     /**< largest duration T [s] */
#define GS_SE2_C_MIN GS_R(1.0e-6)    /**< smallest weight c */
#define GS_SE2_C_MAX GS_R(1.0e6)     /**< largest weight c */
/** z = -ln m' range of the scan: m' down to e^-Z_MAX (float: 1e-9, the Carlson argument
 *  floor GS_ELL_ARG_MIN with margin; double: 4e-18); Z_MIN close to 0 because an
 *  oscillating branch can have its root just beside the fold at z = 0 (mu = sin^2 theta). */
#ifdef GS_REAL_DOUBLE
#define GS_SE2_Z_MIN 1.0e-12   /**< smallest z = -ln m' of the scan */
#define GS_SE2_Z_MAX 40.0      /**< largest z = -ln m' of the scan */
/** Smallest m' accepted by the evaluators. */
#define GS_SE2_MP_MIN 1.0e-30
/** Final check: endpoint of the forward model within this of the target [m, rad]. */
#define GS_SE2_END_TOL 1.0e-9
#else
#define GS_SE2_Z_MIN 1.0e-9f   /**< smallest z = -ln m' of the scan */
#define GS_SE2_Z_MAX 20.5f     /**< largest z = -ln m' of the scan */
#define GS_SE2_MP_MIN 1.0e-9f  /**< smallest m' accepted by the evaluators */
#define GS_SE2_END_TOL 2.0e-5f /**< final endpoint check [m, rad] */
#endif

/** A solution of the thesis family in internal form (see the file comment). */
typedef struct {
    gs_real_t H;        /**< Hamiltonian (scaled time), = cost J */
    gs_real_t M;        /**< Casimir λ1² + λ2² */
    gs_real_t c;        /**< weight of ω² in the cost */
    gs_real_t cost;     /**< J = ½∫₀¹(v² + c ω²) dt = H (scaled time) */
    int32_t regime;     /**< GS_SE2_CIRCULATING or GS_SE2_OSCILLATING */
    int32_t branch;     /**< circulating: extra full turns k; oscillating: crossing index j */
    gs_real_t mp;       /**< 1 - m (circulating) or 1 - μ (oscillating), in (0, 1] */
    int32_t nhalf;      /**< end amplitude = nhalf π + r (am(α|m) or am(w1|μ)) */
    gs_real_t r;        /**< |r| <= π/2 */
    gs_real_t scale;    /**< √(c/m) (circulating) or √c (oscillating) [m] */
    int32_t sv;         /**< +1, or -1 when driven backwards (X, Y, v negated) */
    int32_t sr;         /**< +1, or -1 when reflected about X (Y, θ, ω negated) */
    int32_t family;     /**< 0: thesis family (the internal form above); 1: general extremal of
                             the fixed-c search, given by l0 and c (mp..sr unused) */
    gs_real_t l0[3];    /**< initial costate (λ1, λ2, λ3) (scaled time); family 1 */
} gs_se2_sol_t;

/** An evaluable extremal (no pointers; caller-owned). */
typedef struct {
    gs_ell_jacobi_t jc;   /**< Landen chain of m' */
    gs_real_t K;          /**< K(m') */
    gs_real_t D0;         /**< RD(0, m', 1)/3 */
    gs_real_t m;          /**< 1 - m' */
    int32_t regime;       /**< GS_SE2_CIRCULATING or GS_SE2_OSCILLATING */
    gs_real_t rate;       /**< du/dt (scaled): α or √(M/c) */
    gs_real_t u0;         /**< start argument */
    int32_t end_exact;    /**< 1: the end amplitude below is exact (thesis family from a plan) */
    int32_t end_n;        /**< exact end amplitude end_n π + end_r (when end_exact) */
    gs_real_t end_r;      /**< remainder of the exact end amplitude, |end_r| <= π/2 [rad] */
    gs_real_t scale;      /**< length scale of the force frame [m] */
    gs_real_t vsc;        /**< v = vsc sn (scaled time) */
    gs_real_t wsc;        /**< ω = wsc dn|cn (scaled time) */
    gs_real_t dir;        /**< +1 / -1: circulating direction (mirror of the force frame) */
    gs_real_t psi_base;   /**< ψ(0) on the branch of the oscillation / rotation */
    gs_real_t cr;         /**< cos ψ0: world = R(-ψ0) (force frame) */
    gs_real_t sr_;        /**< sin ψ0 */
    gs_real_t P0[2];      /**< force-frame point at u0 */
    gs_real_t fx;         /**< thesis-family flip of X (+-1) */
    gs_real_t fy;         /**< thesis-family flip of Y (+-1) */
    gs_real_t fth;        /**< thesis-family flip of θ (+-1) */
    gs_real_t T;          /**< duration [s] */
    gs_real_t H;          /**< Hamiltonian (scaled time) */
    gs_real_t M;          /**< Casimir λ1² + λ2² */
    gs_real_t c;          /**< weight of ω² in the cost */
    int32_t ready;        /**< 1 after a successful init */
} gs_se2_motion_t;

/** Pose and velocities at one time. */
typedef struct {
    gs_real_t X;            /**< position [m] */
    gs_real_t Y;            /**< position [m] */
    gs_real_t theta;        /**< heading [rad] (continuous, θ(0) = 0) */
    gs_real_t v;            /**< speed [m/s] (real time) */
    gs_real_t omega;        /**< turn rate [rad/s] (real time) */
} gs_se2_state_t;

/** A circle obstacle [m]. */
typedef struct {
    gs_real_t x;   /**< centre X [m] */
    gs_real_t y;   /**< centre Y [m] */
    gs_real_t r;   /**< radius [m], > 0 */
} gs_se2_circle_t;

/** Plan request: reach (X, Y, θ) at T from the origin heading +X. */
typedef struct {
    gs_real_t X;             /**< target X [m] */
    gs_real_t Y;             /**< target Y [m] */
    gs_real_t theta;         /**< target heading [rad] (taken modulo 2π) */
    gs_real_t T;             /**< duration [s], (0, GS_SE2_T_MAX] */
    gs_real_t c;             /**< 0: c free, the thesis family with (H, M, c) unknown; in
                                  [GS_SE2_C_MIN, GS_SE2_C_MAX]: the weight is fixed and the whole
                                  Pontryagin family (force direction free, v(0) free) is searched */
    uint32_t n_obst;         /**< 0..GS_SE2_OBST_MAX */
    gs_se2_circle_t obst[GS_SE2_OBST_MAX];  /**< circle obstacles, the first n_obst used */
} gs_se2_plan_req_t;

/** Plan result. */
typedef struct {
    uint32_t n_found;        /**< exact single-segment solutions found (all branches) */
    int32_t n_seg;           /**< 1, or 2 (through waypoint) */
    gs_se2_sol_t seg[2];     /**< segment 2 in the frame of the waypoint pose */
    gs_real_t waypoint[3];   /**< X, Y, θ of the joint (n_seg = 2) */
    gs_real_t cost;          /**< total J in the scaled time of the whole plan: Σ H_i T/T_i */
    int32_t collision_free;  /**< 1 when no obstacle is touched (always 1 without obstacles) */
    gs_real_t clearance;     /**< least distance to an obstacle surface minus margin [m] (1e30 none) */
    gs_real_t end_err;       /**< forward-model endpoint error max(|dX|, |dY|, |dθ|) */
} gs_se2_plan_out_t;

/** Planner stages. */
#define GS_SE2_STAGE_SETUP 0     /**< begun, nothing done */
#define GS_SE2_STAGE_SCAN 1      /**< scanning the branches for roots */
#define GS_SE2_STAGE_CHECK 2     /**< checking solutions (endpoint, obstacles) */
#define GS_SE2_STAGE_WAYPOINT 3  /**< searching two-segment plans through waypoints */
#define GS_SE2_STAGE_DONE 4      /**< finished (see the status) */

/** Progress for telemetry. */
typedef struct {
    uint32_t work_used;   /**< units spent so far */
    uint32_t work_cap;    /**< hard cap of this plan [units] */
    int32_t stage;        /**< GS_SE2_STAGE_* */
    uint32_t roots;       /**< solutions found so far */
} gs_se2_progress_t;

/** Scan state of one single-segment search (internal). */
typedef struct {
    gs_real_t X;             /**< target X of this search [m] */
    gs_real_t Y;             /**< target Y of this search [m] */
    gs_real_t theta;         /**< target heading of this search [rad] */
    gs_real_t Xr;            /**< |X| after the sign flips [m] */
    gs_real_t R;             /**< target ratio X/Y */
    gs_real_t thw;           /**< heading of the current branch wrapped to (-π, π] [rad] */
    gs_real_t th0;           /**< heading of the current branch reduced to (0, 2π] [rad] */
    int32_t sv;              /**< +1, or -1 when driven backwards */
    int32_t sr;              /**< +1, or -1 when reflected about X */
    int32_t branch;          /**< 0..2*BRANCH_MAX+... flat index */
    int32_t cell;            /**< scan cell of the current branch */
    gs_real_t z_prev;        /**< z of the previous scan point */
    gs_real_t g_prev;        /**< residual g at z_prev */
    int32_t rf_active;       /**< 1 while a root refinement is in progress */
    int32_t rf_iter;         /**< refinement steps taken */
    int32_t rf_branch;       /**< branch of the root being refined */
    gs_real_t rf_a;          /**< bracket end a (z) */
    gs_real_t rf_b;          /**< bracket end b (z) */
    gs_real_t rf_ga;         /**< residual at rf_a */
    gs_real_t rf_gb;         /**< residual at rf_b */
    gs_real_t z_prev2;       /**< z of the scan point before the previous one */
    gs_real_t g_prev2;       /**< residual at z_prev2 */
    int32_t gs_active;       /**< 1 while a fold search (golden section on sgn g) runs */
    int32_t gs_iter;         /**< fold-search steps taken */
    int32_t gs_next;         /**< interior point evaluated next (0 = c, 1 = d) */
    gs_real_t gs_a;          /**< fold-search interval end a (z) */
    gs_real_t gs_b;          /**< fold-search interval end b (z) */
    gs_real_t gs_c;          /**< interior point c (z) */
    gs_real_t gs_d;          /**< interior point d (z) */
    gs_real_t gs_fc;         /**< sgn-weighted residual at gs_c */
    gs_real_t gs_fd;         /**< sgn-weighted residual at gs_d */
    gs_real_t gs_sgn;        /**< sign of the residual on the three scan points */
    gs_real_t gs_za;         /**< first of the three scan points (z) */
    gs_real_t gs_zb;         /**< last of the three scan points (z) */
    gs_real_t gs_ga;         /**< residual at gs_za */
    gs_real_t gs_gb;         /**< residual at gs_zb */
    int32_t q_n;             /**< pending brackets (after a fold) */
    gs_real_t q_a;           /**< pending bracket end a (z) */
    gs_real_t q_b;           /**< pending bracket end b (z) */
    gs_real_t q_ga;          /**< residual at q_a */
    gs_real_t q_gb;          /**< residual at q_b */
    uint32_t found;          /**< solutions found (all branches) */
    uint32_t nsol;           /**< solutions kept in sol (the cheapest) */
    gs_se2_sol_t sol[GS_SE2_SOL_MAX];  /**< kept solutions */
    int32_t done;            /**< 1 when every branch is scanned */
} gs_se2_search_t;

/** Resumable planner instance (all state inside, no pointers). */
typedef struct {
    gs_se2_plan_req_t req;     /**< the validated request */
    int32_t status;            /**< gs_status_t: GS_PENDING while running */
    int32_t stage;             /**< GS_SE2_STAGE_* */
    uint32_t work_used;        /**< units spent so far */
    uint32_t work_cap;         /**< hard cap of this plan [units] */
    gs_se2_search_t s;         /**< the current search */
    uint32_t n_found0;         /**< solutions found by the single-segment search */
    /* check stage */
    uint32_t ci;               /**< solution being checked */
    uint32_t ck;               /**< sample index */
    gs_real_t clr;             /**< clearance so far */
    uint32_t clr_obst;         /**< obstacle of the least clearance */
    gs_real_t chk_err;         /**< endpoint error of the last check */
    gs_se2_motion_t mo;        /**< motion being checked */
    /* waypoint stage */
    int32_t wp_idx;            /**< waypoint candidate index */
    int32_t wp_part;           /**< step within a candidate: 0 pose, 1 search, 2 check first segment, 3 second */
    int32_t wp_obst;           /**< obstacle the least-cost path met */
    int32_t wp_any;            /**< 1 once a solution reached the target (collision or not) */
    gs_se2_sol_t wp_first;     /**< first segment of the current candidate */
    gs_real_t wp_err1;         /**< endpoint error of the first segment */
    gs_real_t wp_clr1;         /**< clearance of the first segment [m] */
    gs_real_t wp_pose[3];      /**< waypoint pose X [m], Y [m], θ [rad] */
    int32_t best_valid;        /**< 1 when best holds a collision-free plan */
    gs_se2_plan_out_t best;    /**< cheapest collision-free plan so far */
    gs_se2_plan_out_t out;     /**< the final result */
    int32_t begun;             /**< 1 after a successful begin */
    /* fixed-c search */
    int32_t fx_seed;           /**< seed index of the fixed-c shooting */
    int32_t fx_iter;           /**< Newton iteration of this seed */
    int32_t fx_phase;          /**< 0 residual, 1..3 Jacobian columns */
    gs_real_t fx_l[3];         /**< current initial costate (λ1, λ2, λ3) */
    gs_real_t fx_r[3];         /**< endpoint residual (X, Y, θ) at fx_l */
    gs_real_t fx_J[9];         /**< forward-difference Jacobian d fx_r / d fx_l (row-major) */
} gs_se2_planner_t;

/**
 * Thesis-family motion for given (H, M, c): force along +Y, heading +X, v(0) = 0, both
 * regimes (m = M/(2H) < 1 and > 1; m = 1 exactly is the separatrix, accepted).
 * @param mo  motion to fill (written only on GS_OK)
 * @param H   Hamiltonian > 0 (scaled time)
 * @param M   Casimir >= 0
 * @param c   weight in [GS_SE2_C_MIN, GS_SE2_C_MAX]
 * @param T   duration [s] in (0, GS_SE2_T_MAX]
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE (non-positive or too large,
 *         |1 - m| below GS_SE2_MP_MIN but nonzero), or an elliptic-kernel status.
 */
gs_status_t gs_se2_motion_init(gs_se2_motion_t *mo, gs_real_t H, gs_real_t M, gs_real_t c, gs_real_t T);

/**
 * Motion of a planner solution (exact m' and end amplitude).
 * @param mo   motion to fill; @param sol a solution from a plan; @param T duration [s]
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE.
 */
gs_status_t gs_se2_motion_from_sol(gs_se2_motion_t *mo, const gs_se2_sol_t *sol, gs_real_t T);

/**
 * General extremal of the whole Pontryagin family from the initial costate (λ1, λ2, λ3)
 * (force direction free, v(0) = λ1), weight c.
 * @param mo  motion to fill; @param l0 costate (|λ| <= 1e6); @param c weight; @param T [s]
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE (zero costate, c or T out of range).
 */
gs_status_t gs_se2_motion_init_costate(gs_se2_motion_t *mo, const gs_real_t l0[3], gs_real_t c, gs_real_t T);

/**
 * Pose and velocities at real time tau in [0, T].
 * @param mo   initialised motion; @param tau [s]; @param out state (written on GS_OK)
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT, GS_ERR_NONFINITE, GS_ERR_TIME (tau < 0 or > T),
 *         or an elliptic-kernel status.
 */
gs_status_t gs_se2_motion_eval(const gs_se2_motion_t *mo, gs_real_t tau, gs_se2_state_t *out);

/**
 * Begin a plan: req->c = 0, the thesis family with (H, M, c) unknown (one root per winding
 * branch, least cost J = H, obstacles by another branch or a two-segment waypoint plan);
 * req->c > 0, the weight fixed and the whole Pontryagin family searched (Newton shooting on
 * the initial costate, solutions of family 1; obstacles by another root only).
 * Validates and copies the request; no heavy work.
 * @param p    planner instance (caller-owned; written only on GS_OK)
 * @param req  request (not aliased with p)
 * @return GS_OK when started, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE (position beyond
 *         GS_SE2_POS_MAX, |theta| > 1e3, T, c outside {0} u [GS_SE2_C_MIN, GS_SE2_C_MAX],
 *         n_obst, radius <= 0, an obstacle covering the start or the target).
 */
gs_status_t gs_se2_planner_begin(gs_se2_planner_t *p, const gs_se2_plan_req_t *req);

/**
 * Spend at most budget (>= 1) units, overshoot <= GS_SE2_STEP_UNITS_MAX.
 * @param p       planner begun by gs_se2_planner_begin
 * @param budget  work units to spend, >= 1
 * @return GS_PENDING while unfinished; GS_OK when done and checked; GS_ERR_NO_FEASIBLE_PLAN
 *         (no root, or no collision-free plan), GS_ERR_WORK_CAP, GS_ERR_NO_CONVERGENCE
 *         (final endpoint check failed), GS_ERR_RANGE (budget 0), GS_ERR_NOT_INIT.
 *         Once final, the same status again without work.
 */
gs_status_t gs_se2_planner_resume(gs_se2_planner_t *p, uint32_t budget);

/**
 * Progress for telemetry.
 * @param p    planner
 * @param out  progress (written on GS_OK)
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT.
 */
gs_status_t gs_se2_planner_progress(const gs_se2_planner_t *p, gs_se2_progress_t *out);

/**
 * Result, written only when the plan finished with GS_OK.
 * @param p    planner
 * @param out  result (untouched unless GS_OK)
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT, or the planner's status.
 */
gs_status_t gs_se2_planner_result(const gs_se2_planner_t *p, gs_se2_plan_out_t *out);

/**
 * One-shot plan: begin + resume(cap) + result. The planner instance is caller-owned
 * (it is large: sizeof(gs_se2_planner_t)).
 * @param p    planner instance (scratch)
 * @param req  request (as gs_se2_planner_begin)
 * @param out  result (untouched unless GS_OK)
 * @return as begin / resume / result.
 */
gs_status_t gs_se2_plan(gs_se2_planner_t *p, const gs_se2_plan_req_t *req, gs_se2_plan_out_t *out);

/**
 * Reachable-set boundary for a final heading θ (thesis family, circulating branch k): the
 * ratio X/Y = m sin²Θ/((1 + dn)(F - E)(Θ|m)), Θ = (θ mod 2π) + 2πk, at n values of
 * z = -ln m' uniform in [GS_SE2_Z_MIN, GS_SE2_Z_MAX]; every point of the ray X/Y = ratio
 * (X, Y > 0) is reached. Oscillating branches (|θ| < π/2) by gs_se2_reach_osc.
 * @param theta heading [rad]; @param k branch 0..GS_SE2_BRANCH_MAX; @param n samples 2..1024
 * @param z_out, ratio_out caller buffers of n (not aliased)
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE.
 */
gs_status_t gs_se2_reach_ratio(gs_real_t theta, int32_t k, uint32_t n, gs_real_t *z_out, gs_real_t *ratio_out);

/**
 * Unit-speed extremal (v = 1, J = ½∫ω² dt; §10 "unit speed"): real closed forms of the
 * pendulum φ'' = -√M sin φ (φ = θ - β - π, β the force direction): k² = (H + √M)/(2√M);
 * k² < 1: sin(φ/2) = k sn(M^¼ t + u0 | k²); k² > 1: φ/2 = am(k M^¼ t + v0 | 1/k²);
 * X, Y by E(am) (elastica). Evaluated at scaled times (v = 1 per unit t).
 * @param l0 initial costate (λ1, λ2, λ3), |λ| <= 1e6; @param t scaled time in [0, 1e3]
 * @param out X, Y, θ, v = 1, ω
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE, GS_ERR_TIME, kernel statuses.
 */
gs_status_t gs_se2_unit_eval(const gs_real_t l0[3], gs_real_t t, gs_se2_state_t *out);

#endif /* GEOSLEW_SE2_H */
