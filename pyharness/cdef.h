/* cffi declarations of the public geoslew API. They mirror include/geoslew/ *.h; the cffi
 * extension is compiled against the real headers, so any mismatch fails the build.
 * gs_real_t is declared by the builder (float, or double for the GS_REAL_DOUBLE module). */

typedef enum {
    GS_PENDING = 1, GS_OK = 0, GS_ERR_NULL = -1, GS_ERR_NONFINITE = -2, GS_ERR_NOT_UNIT = -3,
    GS_ERR_ZERO_NORM = -4, GS_ERR_INERTIA = -5, GS_ERR_TIME = -6, GS_ERR_RANGE = -7,
    GS_ERR_NOT_INIT = -8, GS_ERR_NO_FEASIBLE_PLAN = -9, GS_ERR_NO_CONVERGENCE = -10,
    GS_ERR_RATE_LIMIT = -11, GS_ERR_CONFIG = -12, GS_ERR_SENSOR = -13, GS_ERR_DT = -14,
    GS_ERR_WORK_CAP = -15
} gs_status_t;
const char *gs_status_str(gs_status_t status);

/* quat.h */
gs_status_t gs_quat_mul(const gs_real_t p[4], const gs_real_t q[4], gs_real_t out[4]);
gs_status_t gs_quat_conj(const gs_real_t q[4], gs_real_t out[4]);
gs_status_t gs_quat_normalize(const gs_real_t q[4], gs_real_t out[4]);
gs_status_t gs_quat_exp(const gs_real_t v[3], gs_real_t out[4]);
gs_status_t gs_quat_log(const gs_real_t q[4], int32_t branch, gs_real_t out[3]);
gs_status_t gs_quat_rotate(const gs_real_t q[4], const gs_real_t v[3], gs_real_t out[3]);
gs_status_t gs_quat_to_dcm(const gs_real_t q[4], gs_real_t dcm[9]);
gs_status_t gs_quat_error(const gs_real_t q_d[4], const gs_real_t q[4], gs_real_t q_e[4]);
gs_status_t gs_quat_angle(const gs_real_t p[4], const gs_real_t q[4], gs_real_t *angle);
gs_status_t gs_quat_from_cone_clock(gs_real_t cone, gs_real_t clock, gs_real_t out[4]);

/* coning.h */
#define GS_CONING_ANCHOR ...
typedef struct {
    gs_real_t a[3]; gs_real_t b; gs_real_t q_i[4];
    gs_real_t amag; gs_real_t qa[4]; gs_real_t t_max;
} gs_coning_t;
typedef struct { uint32_t k; ...; } gs_coning_stepper_t;
gs_status_t gs_coning_setup(gs_coning_t *mot);
gs_status_t gs_coning_eval(const gs_coning_t *mot, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);
gs_status_t gs_coning_stepper_init(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt, gs_coning_stepper_t *st);
gs_status_t gs_coning_stepper_next(gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3]);
gs_status_t gs_coning_sample_grid(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt, uint32_t n,
                                  gs_real_t *q_out, gs_real_t *w_out);

/* natural.h */
typedef struct { gs_real_t J1; gs_real_t Js; gs_real_t w0[3]; gs_real_t q_i[4]; } gs_natural_cfg_t;
typedef struct {
    gs_natural_cfg_t cfg; gs_coning_t motion;
    gs_real_t sigma1; gs_real_t sigma2; gs_real_t h; gs_real_t energy;
} gs_natural_t;
gs_status_t gs_natural_init(gs_natural_t *nm, const gs_natural_cfg_t *cfg);
gs_status_t gs_natural_eval(const gs_natural_t *nm, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);
gs_status_t gs_natural_sample_grid(const gs_natural_t *nm, gs_real_t t0, gs_real_t dt, uint32_t n,
                                   gs_real_t *q_out, gs_real_t *w_out);

/* spin.h */
typedef struct { gs_real_t v; gs_real_t zeta; gs_real_t psi; gs_real_t beta; gs_real_t q_i[4]; } gs_spin_cfg_t;
typedef struct { gs_spin_cfg_t cfg; gs_coning_t motion; gs_real_t alpha; } gs_spin_t;
gs_status_t gs_spin_init(gs_spin_t *sp, const gs_spin_cfg_t *cfg);
gs_status_t gs_spin_eval(const gs_spin_t *sp, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);
gs_status_t gs_spin_sample_grid(const gs_spin_t *sp, gs_real_t t0, gs_real_t dt, uint32_t n,
                                gs_real_t *q_out, gs_real_t *w_out);
gs_status_t gs_spin_torque(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t t, gs_real_t N[3]);
gs_status_t gs_spin_f2(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t T, gs_real_t *F2);
gs_status_t gs_spin_from_natural(gs_real_t J1, gs_real_t Js, const gs_real_t w0[3],
                                 const gs_real_t q_i[4], gs_spin_cfg_t *out);
gs_status_t gs_purespin_eval(const gs_real_t w[3], const gs_real_t q0[4], gs_real_t t, gs_real_t q[4]);

/* plan.h */
#define GS_PLAN_GRID_PER_TURN ...
#define GS_PLAN_GRID_MAX ...
#define GS_PLAN_BRANCH_MAX ...
#define GS_PLAN_REFINE_MAX ...
#define GS_PLAN_GN_MAX ...
#define GS_PLAN_CHECK_POINTS ...
#define GS_PLAN_CONTINUUM_GRID ...
typedef enum { GS_CONE_NONE = 0, GS_CONE_KEEP_OUT = 1, GS_CONE_KEEP_IN = 2 } gs_cone_kind_t;
typedef struct { int32_t kind; gs_real_t boresight_B[3]; gs_real_t axis_R[3]; gs_real_t half_angle; } gs_cone_t;
typedef struct {
    gs_real_t J1; gs_real_t Js; gs_real_t q_i[4]; gs_real_t q_f[4]; gs_real_t T; gs_real_t w_max; gs_cone_t cone;
} gs_plan_natural_req_t;
typedef struct {
    gs_real_t w0[3]; gs_real_t q_T[4]; gs_real_t angle_error; gs_real_t energy; gs_real_t cone_margin;
    uint32_t roots_found; uint32_t iterations; uint32_t evaluations; int32_t branch;
} gs_plan_natural_out_t;
typedef enum { GS_TARGET_ATTITUDE = 0, GS_TARGET_AXIS = 1 } gs_target_kind_t;
typedef struct {
    gs_real_t J[3]; gs_real_t v; gs_real_t q_i[4]; int32_t target; gs_real_t q_f[4];
    gs_real_t axis_R[3]; gs_real_t T; gs_real_t w_max; int32_t v_free; gs_cone_t cone;
    int32_t cost; gs_real_t w_start[3]; gs_real_t w_end[3];
} gs_plan_spin_req_t;
typedef enum { GS_PLAN_COST_F2 = 0, GS_PLAN_COST_EFFORT = 1 } gs_plan_cost_t;
typedef struct {
    gs_real_t v; gs_real_t zeta; gs_real_t psi; gs_real_t beta; gs_real_t q_T[4]; gs_real_t angle_error;
    gs_real_t F2; gs_real_t effort; gs_real_t cone_margin; uint32_t roots_found; uint32_t iterations; uint32_t evaluations; int32_t branch;
} gs_plan_spin_out_t;
gs_status_t gs_plan_natural(const gs_plan_natural_req_t *req, gs_plan_natural_out_t *out);
gs_status_t gs_plan_spin(const gs_plan_spin_req_t *req, gs_plan_spin_out_t *out);

/* track.h */
typedef struct {
    gs_real_t J[3]; gs_real_t k_w; gs_real_t k_q; gs_real_t u_max; gs_real_t du_max;
    gs_real_t coast_off; gs_real_t coast_on;
    gs_real_t k_i; gs_real_t i_max; gs_real_t i_zone;
} gs_track_cfg_t;
typedef struct { gs_track_cfg_t cfg; gs_real_t u_prev[3]; int32_t coasting; uint32_t magic;
                 gs_real_t z[3]; int32_t limited_prev; } gs_track_t;
typedef struct {
    gs_real_t u[3]; gs_real_t u_pd[3]; gs_real_t w_err; gs_real_t angle_err; int32_t coasting; int32_t limited;
    gs_real_t u_int[3];
} gs_track_out_t;
gs_status_t gs_track_check_cfg(const gs_track_cfg_t *cfg);
gs_status_t gs_track_pd(const gs_track_cfg_t *cfg, const gs_real_t q[4], const gs_real_t w[3],
                        const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t u[3],
                        gs_real_t *w_err, gs_real_t *angle_err);
gs_status_t gs_track_limit(const gs_track_cfg_t *cfg, const gs_real_t u_cmd[3], const gs_real_t u_prev[3],
                           gs_real_t dt, gs_real_t u[3], int32_t *limited);
gs_status_t gs_track_init(gs_track_t *tr, const gs_track_cfg_t *cfg);
gs_status_t gs_track_reset(gs_track_t *tr, const gs_real_t u_prev[3]);
gs_status_t gs_track_step(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                          const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                          int32_t coast_allowed, gs_track_out_t *out);
gs_status_t gs_track_reset_integral(gs_track_t *tr);

/* fsw.h */
typedef enum { GS_FSW_CTRL_QF = 0, GS_FSW_CTRL_NATURAL = 1, GS_FSW_CTRL_SPIN = 2, GS_FSW_CTRL_PURESPIN = 3, GS_FSW_CTRL_SPINTARGET = 4, GS_FSW_CTRL_EIGEN = 5 } gs_fsw_ctrl_t;
typedef enum { GS_FSW_END_REST = 0, GS_FSW_END_SPIN = 1 } gs_fsw_end_t;
typedef enum { GS_FSW_PHASE_IDLE = 0, GS_FSW_PHASE_QF = 1, GS_FSW_PHASE_TRACK = 2, GS_FSW_PHASE_HOLD = 3,
               GS_FSW_PHASE_SPIN = 4, GS_FSW_PHASE_PLAN = 5 } gs_fsw_phase_t;
typedef enum { GS_FSW_FALLBACK_NONE = 0, GS_FSW_FALLBACK_PLAN = 1, GS_FSW_FALLBACK_LIMITS = 2,
               GS_FSW_FALLBACK_TRACKING = 3, GS_FSW_FALLBACK_PLAN_MISS = 4,
               GS_FSW_FALLBACK_PLAN_TIME = 5 } gs_fsw_fallback_t;
typedef enum { GS_FSW_TARGET_ATTITUDE = 0, GS_FSW_TARGET_AXIS = 1 } gs_fsw_target_t;
#define GS_FSW_PLAN_BUDGET_DEFAULT ...
#define GS_FSW_PLAN_BUDGET_MAX ...
typedef struct {
    gs_real_t J[3]; gs_real_t J_plan[3]; gs_real_t dt;
    gs_real_t k_w_qf, k_q_qf; gs_real_t k_w_track, k_q_track;
    gs_real_t u_max; gs_real_t du_max; gs_real_t h_max; gs_real_t w_max; gs_real_t tau;
    gs_real_t spinup_frac; gs_real_t track_err_max; gs_real_t coast_off, coast_on;
    gs_real_t k_desat; gs_real_t dipole_max; gs_real_t h_wd[3];
    uint32_t max_missed; int32_t orbital_frame; uint32_t plan_budget;
    gs_real_t k_i_qf, k_i_hold; gs_real_t i_max; gs_real_t i_zone;
    gs_real_t k_w_ref, k_q_ref;   /* srd2: TRACK-phase gains (0: k_*_track) */
    gs_real_t w_lim_qf;           /* satqf: saturation-aware QF rate bound [rad/s] (0: off) */
    int32_t ff_ref;               /* srff: nonzero: the spin reference's own torque fed forward in TRACK (0: off) */
} gs_fsw_cfg_t;
typedef struct {
    int32_t controller; int32_t end; gs_real_t q_f[4]; gs_real_t T; gs_real_t spin_v;
    int32_t target; gs_real_t axis[3]; gs_real_t plan_reserve;
    int32_t execution;
} gs_fsw_cmd_t;
typedef struct {
    uint32_t t_ms; gs_real_t q[4]; gs_real_t w[3]; gs_real_t h_w[3]; gs_real_t b_B[3];
    gs_real_t q_oi[4]; gs_real_t w_oi_I[3];
} gs_fsw_in_t;
typedef struct {
    gs_real_t torque[3]; gs_real_t dipole[3]; gs_real_t q_d[4]; gs_real_t w_d[3];
    gs_real_t angle_err; gs_real_t w_err; gs_real_t t_man;
    int32_t status; int32_t phase; int32_t fallback; int32_t plan_status; int32_t coasting;
    uint32_t missed; uint32_t faults;
    uint32_t plan_work; uint32_t plan_cap; int32_t plan_stage; uint32_t plan_cycles;
} gs_fsw_out_t;
typedef struct { ...; } gs_fsw_t;
gs_status_t gs_fsw_init(gs_fsw_t *fsw, const gs_fsw_cfg_t *cfg);
gs_status_t gs_fsw_reset(gs_fsw_t *fsw);
gs_status_t gs_fsw_command(gs_fsw_t *fsw, const gs_fsw_cmd_t *cmd);
gs_status_t gs_fsw_step(gs_fsw_t *fsw, const gs_fsw_in_t *in, gs_fsw_out_t *out);

/* build_info.h (packaging): how the library was built, sizeof of the public structs */
typedef struct {
    int32_t version_major; int32_t version_minor; int32_t version_patch;
    int32_t real_double; int32_t fixed_kernels; uint32_t sizeof_real; uint32_t sizeof_count;
} gs_build_info_t;
#define GS_SIZEOF_COUNT ...
gs_status_t gs_build_info(gs_build_info_t *info);
gs_status_t gs_sizeof(int32_t type_id, uint32_t *bytes);
/* elliptic.h (asym: elliptic kernels of the math layer) */
typedef struct {
    gs_real_t mc; gs_real_t m; gs_real_t K; gs_real_t agm;
    gs_real_t em[12]; gs_real_t en[12];
    int32_t steps; int32_t ready;
} gs_ell_jacobi_t;
gs_status_t gs_ell_agm(gs_real_t a, gs_real_t b, gs_real_t *out);
gs_status_t gs_ell_kc(gs_real_t mc, gs_real_t *out);
gs_status_t gs_ell_jacobi_init(gs_ell_jacobi_t *jc, gs_real_t mc);
gs_status_t gs_ell_jacobi_reduced(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3]);
gs_status_t gs_ell_jacobi(const gs_ell_jacobi_t *jc, gs_real_t u, gs_real_t out[3]);
gs_status_t gs_ell_jacobi_phase(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3], gs_real_t sc[2]);
gs_status_t gs_ell_sncndn(gs_real_t u, gs_real_t mc, gs_real_t out[3]);
gs_status_t gs_ell_rf(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t *out);
gs_status_t gs_ell_rd(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t *out);
gs_status_t gs_ell_rc(gs_real_t x, gs_real_t y, gs_real_t *out);
gs_status_t gs_ell_rj(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p, gs_real_t *out);
gs_status_t gs_ell_rj_delta(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p, gs_real_t delta,
                            gs_real_t *out);

/* asym.h (asym: asymmetric free rigid body) */
#define GS_ASYM_KIND_ASYM 0
#define GS_ASYM_KIND_SPIN 1
#define GS_ASYM_KIND_AXISYM 2
typedef struct { gs_real_t J[3]; gs_real_t w0[3]; gs_real_t q_i[4]; } gs_asym_cfg_t;
typedef struct {
    gs_asym_cfg_t cfg; int32_t kind; gs_real_t h; gs_real_t energy; gs_real_t t_max; gs_real_t mc;
    gs_real_t lam; gs_real_t u0; gs_real_t omega; gs_real_t kappa; int32_t pole; int32_t n_four;
    /* covasym (issue 10 coverage): fields the tests of changed instances set */
    gs_real_t rj_c[3]; int32_t n_herm; gs_real_t k2_hi; gs_real_t w_sign[3]; gs_real_t amp[3]; gs_real_t ini_js;
    ...;
} gs_asym_t;
gs_status_t gs_asym_init(gs_asym_t *a, const gs_asym_cfg_t *cfg);
gs_status_t gs_asym_eval(const gs_asym_t *a, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/* plan_asym.h (asym: planner for a body with three principal inertias) */
#define GS_PLAN_ASYM_CAP 160
#define GS_PLAN_ASYM_UNIT_STAGES 75
#define GS_PLAN_ASYM_STAGE_UNITS 2
#define GS_PLAN_ASYM_STEP_UNITS_MAX 4
typedef struct { uint32_t work_used; uint32_t work_cap; int32_t stage; uint32_t roots; } gs_asym_plan_progress_t;
typedef struct {
    gs_real_t J[3]; gs_real_t q_i[4]; gs_real_t q_f[4]; gs_real_t T; gs_real_t w_max; gs_cone_t cone;
} gs_plan_asym_req_t;
typedef struct {
    gs_real_t w0[3]; gs_real_t q_T[4]; gs_real_t angle_error; gs_real_t energy; gs_real_t cone_margin;
    uint32_t roots_found; uint32_t iterations; uint32_t evaluations;
} gs_plan_asym_out_t;
typedef struct { int32_t started; int32_t status; int32_t stage; uint32_t work_used; uint32_t n_seeds;
    uint32_t seed; gs_real_t seeds[2][3]; gs_real_t s; gs_real_t x[3]; gs_real_t rn; int32_t last_error; uint32_t roots;
    uint32_t evaluations; int32_t ev_stage; int32_t ev_site; gs_asym_t mot; ...; } gs_asym_planner_t;
gs_status_t gs_asym_planner_begin(gs_asym_planner_t *p, const gs_plan_asym_req_t *req);
gs_status_t gs_asym_planner_resume(gs_asym_planner_t *p, uint32_t budget);
gs_status_t gs_asym_planner_progress(const gs_asym_planner_t *p, gs_asym_plan_progress_t *out);
gs_status_t gs_asym_planner_result(const gs_asym_planner_t *p, gs_plan_asym_out_t *out);
gs_status_t gs_plan_asym(const gs_plan_asym_req_t *req, gs_plan_asym_out_t *out);
/* se2.h (se2: SE(2) wheeled robot, Chapter 3) */
#define GS_SE2_CIRCULATING ...
#define GS_SE2_OSCILLATING ...
#define GS_SE2_BRANCH_MAX ...
#define GS_SE2_SCAN_CELLS ...
#define GS_SE2_SOL_MAX ...
#define GS_SE2_OBST_MAX ...
#define GS_SE2_CHECK_SAMPLES ...
#define GS_SE2_CAP_FREE ...
#define GS_SE2_CAP_OBST ...
#define GS_SE2_STAGE_DONE ...
typedef struct {
    gs_real_t H; gs_real_t M; gs_real_t c; gs_real_t cost; int32_t regime; int32_t branch;
    gs_real_t mp; int32_t nhalf; gs_real_t r; gs_real_t scale; int32_t sv; int32_t sr;
    int32_t family; gs_real_t l0[3];
} gs_se2_sol_t;
typedef struct { ...; } gs_se2_motion_t;
typedef struct { gs_real_t X; gs_real_t Y; gs_real_t theta; gs_real_t v; gs_real_t omega; } gs_se2_state_t;
typedef struct { gs_real_t x; gs_real_t y; gs_real_t r; } gs_se2_circle_t;
typedef struct {
    gs_real_t X; gs_real_t Y; gs_real_t theta; gs_real_t T; gs_real_t c; uint32_t n_obst; gs_se2_circle_t obst[...];
} gs_se2_plan_req_t;
typedef struct {
    uint32_t n_found; int32_t n_seg; gs_se2_sol_t seg[2]; gs_real_t waypoint[3]; gs_real_t cost;
    int32_t collision_free; gs_real_t clearance; gs_real_t end_err;
} gs_se2_plan_out_t;
typedef struct { uint32_t work_used; uint32_t work_cap; int32_t stage; uint32_t roots; } gs_se2_progress_t;
typedef struct { ...; } gs_se2_search_t;   /* opaque: gs_sizeof / build_info.h only */
typedef struct { int32_t stage; uint32_t work_used; uint32_t work_cap; ...; } gs_se2_planner_t;   /* fields the tests change after begin */
gs_status_t gs_se2_motion_init(gs_se2_motion_t *mo, gs_real_t H, gs_real_t M, gs_real_t c, gs_real_t T);
gs_status_t gs_se2_motion_from_sol(gs_se2_motion_t *mo, const gs_se2_sol_t *sol, gs_real_t T);
gs_status_t gs_se2_motion_init_costate(gs_se2_motion_t *mo, const gs_real_t l0[3], gs_real_t c, gs_real_t T);
gs_status_t gs_se2_motion_eval(const gs_se2_motion_t *mo, gs_real_t tau, gs_se2_state_t *out);
gs_status_t gs_se2_planner_begin(gs_se2_planner_t *p, const gs_se2_plan_req_t *req);
gs_status_t gs_se2_planner_resume(gs_se2_planner_t *p, uint32_t budget);
gs_status_t gs_se2_planner_progress(const gs_se2_planner_t *p, gs_se2_progress_t *out);
gs_status_t gs_se2_planner_result(const gs_se2_planner_t *p, gs_se2_plan_out_t *out);
gs_status_t gs_se2_plan(gs_se2_planner_t *p, const gs_se2_plan_req_t *req, gs_se2_plan_out_t *out);
gs_status_t gs_se2_reach_ratio(gs_real_t theta, int32_t k, uint32_t n, gs_real_t *z_out, gs_real_t *ratio_out);
gs_status_t gs_se2_unit_eval(const gs_real_t l0[3], gs_real_t t, gs_se2_state_t *out);
/* plan.h: resumable planner */
#define GS_PLAN_BRANCH_CHUNK ...
#define GS_PLAN_FAMILY_CHUNK ...
#define GS_PLAN_FAMILY_BRANCH_MAX ...
#define GS_PLAN_FAMILY_GOLDEN_MAX ...
#define GS_PLAN_CONE_CHUNK ...
#define GS_PLAN_UNITS_FORWARD ...
#define GS_PLAN_STEP_UNITS_MAX ...
#define GS_PLAN_UNIT_INSN_M4F ...
#define GS_PLAN_UNIT_INSN_M3 ...
#define GS_PLAN_CAP_NATURAL ...
#define GS_PLAN_CAP_SPIN ...
#define GS_PLAN_CAP_FAMILY ...
#define GS_PLAN_CAP_VFREE ...
#define GS_PLAN_MODE_NATURAL ...
#define GS_PLAN_MODE_SPIN ...
#define GS_PLAN_MODE_FAMILY ...
#define GS_PLAN_MODE_VFREE ...
typedef enum {
    GS_PLAN_STAGE_IDLE = 0, GS_PLAN_STAGE_SETUP = 1, GS_PLAN_STAGE_SCAN = 2, GS_PLAN_STAGE_REFINE = 3,
    GS_PLAN_STAGE_FAMILY = 4, GS_PLAN_STAGE_CHECK = 5, GS_PLAN_STAGE_DONE = 6
} gs_plan_stage_t;
typedef struct { uint32_t work_used; uint32_t work_cap; int32_t stage; uint32_t roots; } gs_plan_progress_t;
typedef struct { ...; } gs_planner_t;
gs_status_t gs_planner_begin_natural(gs_planner_t *p, const gs_plan_natural_req_t *req);
gs_status_t gs_planner_begin_spin(gs_planner_t *p, const gs_plan_spin_req_t *req);
gs_status_t gs_planner_resume(gs_planner_t *p, uint32_t budget);
gs_status_t gs_planner_progress(const gs_planner_t *p, gs_plan_progress_t *out);
gs_status_t gs_planner_result_natural(const gs_planner_t *p, gs_plan_natural_out_t *out);
gs_status_t gs_planner_result_spin(const gs_planner_t *p, gs_plan_spin_out_t *out);

/* ---- plan.h private structs (docs, issue 16 item 7): opaque, gs_sizeof / build_info.h only ---- */
typedef struct { ...; } gs_plan_problem_t;
typedef struct { ...; } gs_plan_bracket_t;
typedef struct { ...; } gs_plan_job_t;
typedef struct { ...; } gs_plan_driver_t;

/* ---- eigen.h (issue 12 item 2: eigen-axis rate-limited bang-coast-bang profile) ---- */
#define GS_EIGEN_ITER_MAX ...
typedef struct {
    gs_real_t J[3]; gs_real_t u_max; gs_real_t du_max; gs_real_t frac;
    gs_real_t q_i[4]; gs_real_t q_f[4]; gs_real_t T;
} gs_eigen_req_t;
typedef struct {
    gs_real_t J[3]; gs_real_t q_i[4]; gs_real_t e[3]; gs_real_t theta; gs_real_t T;
    gs_real_t t_r; gs_real_t t_b; gs_real_t a_pk; gs_real_t jerk; gs_real_t w_c; gs_real_t th_b;
    gs_real_t u_peak; gs_real_t du_peak; gs_real_t h_peak; uint32_t iters; uint32_t magic;
} gs_eigen_t;
gs_status_t gs_eigen_design(const gs_eigen_req_t *req, gs_eigen_t *p);
gs_status_t gs_eigen_profile(const gs_eigen_t *p, gs_real_t t, gs_real_t *phi, gs_real_t *dphi, gs_real_t *ddphi);
gs_status_t gs_eigen_eval(const gs_eigen_t *p, gs_real_t t, gs_real_t q[4], gs_real_t w[3], gs_real_t dw[3]);
gs_status_t gs_eigen_track_ref(const gs_eigen_t *p, const gs_real_t J_g[3], gs_real_t k_w, gs_real_t t,
                               gs_real_t dt, gs_real_t q_d[4], gs_real_t w_d[3]);

/* ---- burn.h (issue 12: optimal execution of natural motion, feed-forward burns) ---- */
typedef enum { GS_FSW_EXEC_TAU = 0, GS_FSW_EXEC_OPTIMAL = 1 } gs_fsw_exec_t;
typedef struct { gs_real_t t_b; gs_real_t t_r; gs_real_t g_max; } gs_burn_t;
gs_status_t gs_burn_design(gs_real_t H, gs_real_t D, gs_real_t u_lim, gs_real_t du_lim, gs_real_t t_min,
                           gs_burn_t *b);
gs_status_t gs_burn_eval(const gs_burn_t *b, gs_real_t t, gs_real_t *r, gs_real_t *g, gs_real_t *sigma);
gs_status_t gs_burn_warp(const gs_burn_t *b, gs_real_t T, gs_real_t t, gs_real_t *r, gs_real_t *g,
                         gs_real_t *sigma);
gs_status_t gs_burn_plan(gs_real_t H0, gs_real_t D0, gs_real_t T, gs_real_t u_lim, gs_real_t du_lim,
                         gs_burn_t *b, gs_real_t *scale);

/* ---- m3asym (issue 10: the resumable Carlson RJ of elliptic.h; the staged sample's state of asym.h) ---- */
typedef struct {
    gs_real_t x; gs_real_t y; gs_real_t z; gs_real_t p; gs_real_t delta; gs_real_t a; gs_real_t q;
    gs_real_t f; gs_real_t sum; gs_real_t X; gs_real_t Y; gs_real_t Z; int32_t n; int32_t state;
} gs_ell_rj_run_t;
typedef struct { ...; } gs_asym_run_t;   /* opaque: gs_sizeof / build_info.h only */
gs_status_t gs_ell_rj_start(gs_ell_rj_run_t *s, gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p,
                            gs_real_t delta);
gs_status_t gs_ell_rj_next(gs_ell_rj_run_t *s, int32_t steps);
gs_status_t gs_ell_rj_end(const gs_ell_rj_run_t *s, gs_real_t *out);
