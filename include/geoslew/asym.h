/**
 * @file asym.h
 * @brief Torque-free motion of a rigid body with three principal inertias: the closed form
 *        of docs/derivations.md §9 (thesis Lemma 5 corrected).
 *
 * Body axes are principal axes, J = diag(J[0], J[1], J[2]) [kg m^2] in any order. From the
 * body rate w_B(0) [rad/s] and the start attitude q_i (body -> inertial, docs/derivations.md §1):
 *   w(t)   = Jacobi sn/cn/dn of u = lambda t + u0 in the work frame (intermediate axis y),
 *   q(t)   = q_IH (x) q_HB(t), q_HB from the momentum direction in a triad with its pole
 *            >= 45 degrees from h, and the precession angle
 *   phi(t) = Omega t + kappa [P(r(t)) - P(r(0))], P from Carlson RJ (no atan2, no pi jumps).
 * The elliptic kernels are the math layer's (elliptic.h), taking m' = 1 - m computed in
 * closed form from compensated (double-double) energy terms, so the neighbourhood of the
 * separatrix keeps its digits (m' down to 1e-9 in double, 1e-6 and below in float32).
 *
 * Degenerate cases take exact families instead (field `kind`):
 * - GS_ASYM_KIND_SPIN: w(0) = 0 or along a principal axis (at most one nonzero component),
 *   q(t) = q_i (x) exp(w0 t) (docs/derivations.md §4);
 * - GS_ASYM_KIND_AXISYM: two inertias within GS_ASYM_AXI_TOL relative (their mean is used),
 *   the axisymmetric family of natural.h (docs/derivations.md §2) in a permuted body frame;
 * - the exact separatrix (m' = 0 after rounding, not a pure spin): GS_ERR_RANGE.
 */
#ifndef GEOSLEW_ASYM_H
#define GEOSLEW_ASYM_H

#include "geoslew/config.h"

#include "geoslew/elliptic.h"
#include "geoslew/natural.h"

/** Relative inertia difference below which two inertias count as equal (axisymmetric
 *  family with their mean; the error this adds is below tol x phase [rad]): about one
 *  float32 ulp, 1e-13 in double. */
#ifdef GS_REAL_DOUBLE
#define GS_ASYM_AXI_TOL 1.0e-13
#else
#define GS_ASYM_AXI_TOL 1.2e-7f
#endif

/** Smallest angular momentum |J w0| [N m s] of the elliptic closed form (three distinct
 *  inertias; GS_ERR_RANGE below): its energy terms J_i (J_i - J_j) w_i^2 are of size
 *  h^2 GS_ASYM_AXI_TOL at least, and stay normal numbers with a full mantissa of headroom
 *  only above sqrt(min normal / (eps GS_ASYM_AXI_TOL)) (float 9e-13, double 3e-140). Below
 *  it they underflowed: GS_OK samples with |q| = 0.9994 at |w0_i| = 7e-21 rad/s (issue 10
 *  fuzzing). Pure spins and axisymmetric bodies have no such floor. */
#ifdef GS_REAL_DOUBLE
#define GS_ASYM_H_MIN 1.0e-139
#else
#define GS_ASYM_H_MIN 1.0e-12f
#endif

/** Fourier path for the precession integral P(r) = sum_k b_k sin(k pi r/K) (docs/derivations.md §9,
 *  "Fourier alternative"): b_k from a 16-point sine transform of P at init; used when
 *  |kappa| times the two last coefficients stays below max(GS_ASYM_FOURIER_TOL [rad],
 *  16 eps |kappa| max|P|) (the samples' own rounding floor; m not near 1), else the
 *  Carlson RJ path (near the separatrix). Up to GS_ASYM_FOURIER_MAX terms. */
#define GS_ASYM_FOURIER_N 16       /**< points of the sine transform at init */
#define GS_ASYM_FOURIER_MAX 15     /**< most Fourier terms kept */
#ifdef GS_REAL_DOUBLE
#define GS_ASYM_FOURIER_TOL 1.0e-13   /**< Fourier tail accepted [rad] */
#else
#define GS_ASYM_FOURIER_TOL 1.0e-7f   /**< Fourier tail accepted [rad] */
#endif

/** Cubic Hermite table of the precession integral on [0, K] (docs/derivations.md §9,
 *  "Hermite table near the separatrix"), float builds only: where the Fourier series does
 *  not converge in GS_ASYM_FOURIER_MAX terms (m' below about 0.05), gs_asym_init tabulates
 *  G(r) = P(r) - r (1 - Pi/K) and h G'(r) at GS_ASYM_HERM_N + 1 equally spaced nodes (one
 *  Carlson RJ each, at init), and a sample interpolates instead of evaluating RJ. The
 *  interpolation error is h^4/384 max|G^(4)| (h = K/GS_ASYM_HERM_N); |kappa| times it,
 *  measured against the double formula: 1.8e-6 rad at m' = 1e-6, 6.7e-6 rad at m' = 1e-9,
 *  below 5e-7 rad for m' >= 1e-4 (half of it in the quaternion). The double build keeps the
 *  RJ path (its 1e-10 target would need thousands of nodes): GS_ASYM_HERM_N is 1 there and
 *  the table is unused. */
#ifdef GS_REAL_DOUBLE
#define GS_ASYM_HERM_N 1
#else
#define GS_ASYM_HERM_N 64
#endif

#define GS_ASYM_KIND_ASYM 0    /**< three distinct inertias: elliptic closed form */
#define GS_ASYM_KIND_SPIN 1    /**< constant rate about a principal axis (or at rest) */
#define GS_ASYM_KIND_AXISYM 2  /**< axisymmetric family (natural.h) */

/** Request of gs_asym_init: inertias, initial rate and attitude. */
typedef struct {
    gs_real_t J[3];      /**< principal inertias [kg m^2], positive, triangle inequality */
    gs_real_t w0[3];     /**< body rate at t = 0 [rad/s], |w0_i| <= GS_RATE_MAX */
    gs_real_t q_i[4];    /**< attitude at t = 0 (unit within GS_QUAT_NORM_TOL, re-normalised) */
} gs_asym_cfg_t;

/** A sample of the elliptic closed form in progress (csrc/asym_internal.h gsa_eval_begin /
 *  gsa_eval_next: the phase, the precession integral's Carlson RJ a few duplication steps a
 *  call, then the attitude; docs/derivations.md §16). gs_asym_eval runs the same pieces at
 *  once on a copy of its own; the staged set-up keeps the sample at t = 0 here. */
typedef struct {
    gs_ell_rj_run_t rj;      /**< the RJ of the precession integral in progress */
    gs_real_t t;             /**< sample time [s] */
    gs_real_t r;             /**< reduced phase r = u - 2K j */
    gs_real_t scd[3];        /**< sn, cn, dn of r */
    gs_real_t sc[2];         /**< sin, cos of the Landen phase r pi/(2K) */
    gs_real_t pr;            /**< P(r), the precession integral */
    gs_real_t w[3];          /**< body rate [rad/s] (after the attitude's first half) */
    gs_real_t nt[3];         /**< the momentum direction in the triad (first half) */
    gs_real_t hz[4];         /**< er, ei (the nutation half angle), sin, cos of the half precession (first half) */
    int32_t j;               /**< half periods 2K taken out of u */
    int32_t stage;           /**< 0 idle, 1 RJ in progress, 2 the attitude's first half next, 3 one-shot (not ASYM), 4 its second half next */
} gs_asym_run_t;

/** Derived motion (read-only after gs_asym_init; no pointers, copyable). */
typedef struct {
    gs_asym_cfg_t cfg;       /**< the validated request (q_i re-normalised) */
    int32_t kind;            /**< GS_ASYM_KIND_* */
    gs_real_t h;             /**< angular momentum |J w| [N m s] */
    gs_real_t energy;        /**< kinetic energy 1/2 w.Jw [J] */
    gs_real_t t_max;         /**< largest t [s] with every phase under GS_PHASE_MAX */
    gs_real_t mc;            /**< m' = 1 - m of the rate motion (1 for SPIN/AXISYM) */
    /* elliptic closed form (kind ASYM) */
    gs_ell_jacobi_t jc;      /**< Landen chain for m' */
    gs_real_t amp[3];        /**< a_x, s a_y, s a_z [rad/s] */
    gs_real_t lam;           /**< u = lam t + u0: lam [1/s] */
    gs_real_t u0;            /**< u at t = 0 */
    gs_real_t k2_hi;         /**< 2K, high part (exact reduction of u by 2K) */
    gs_real_t k2_lo;         /**< 2K, low part */
    gs_real_t rj_c[3];       /**< n/3, n, n(1+n)(n+m) */
    gs_real_t p_slope;       /**< 1 - Pi(-n|m)/K */
    gs_real_t omega;         /**< precession phi = omega t + kappa (P(r) - P0): omega [rad/s] */
    gs_real_t kappa;         /**< precession coefficient kappa */
    gs_real_t p0;            /**< P(r(0)) */
    int32_t n_four;          /**< Fourier terms used for P (0: the RJ path) */
    gs_real_t four_b[GS_ASYM_FOURIER_MAX]; /**< b_1 .. b_n_four */
    int32_t n_herm;          /**< Hermite intervals used for P (0: not used; float builds only) */
    gs_real_t herm_inv_h;    /**< n_herm / K: node index per unit of r */
    gs_real_t herm_g[GS_ASYM_HERM_N + 1];  /**< G(r_k) = P(r_k) - r_k (1 - Pi/K) at r_k = k K/n_herm */
    gs_real_t herm_d[GS_ASYM_HERM_N + 1];  /**< h G'(r_k) = -h n sn^2/(1 + n sn^2) at the nodes */
    gs_real_t eps;           /**< (A_x - A_y)/(A_x + A_y), pole z only */
    gs_real_t jn[3];         /**< J_k/M per triad axis (a, b, p) [s] */
    gs_real_t q_ih[4];       /**< constant left factor q_i (x) q_HB(0)* */
    gs_real_t q_e[4];        /**< body -> triad (ASYM) or body -> natural frame (AXISYM) */
    int32_t w_axis[3];       /**< body index of work axis x, y, z */
    gs_real_t w_sign[3];     /**< sign of work axis k along that body axis */
    int32_t t_axis[3];       /**< work index of triad axis a, b, p */
    gs_real_t t_sign[3];     /**< sign of triad axis k along that work axis */
    int32_t pole;            /**< work index of the pole: 0 (x) or 2 (z) */
    /* axisymmetric family (kind AXISYM) */
    gs_natural_t nat;        /**< motion in the natural frame (symmetry axis its x) */
    int32_t n_axis[3];       /**< body index of natural-frame axis k */
    gs_real_t n_sign[3];     /**< sign of natural-frame axis k */
    /* staged set-up (csrc/asym_internal.h gsa_init_begin / gsa_init_next): the set-up done
     * a stage per call, its intermediate values kept here */
    int32_t ini_stage;       /**< next set-up stage (0: set up, or failed) */
    int32_t ini_k;           /**< sample, table entry, coefficient or node in progress */
    int32_t ini_fourier;     /**< nonzero: build the Fourier / Hermite tables */
    int32_t ini_nt;          /**< Fourier terms above the tolerance so far */
    gs_real_t ini_g;         /**< energy term e_y of the work frame [J kg m^2] */
    gs_real_t ini_ex;        /**< energy term e_x of the work frame [J kg m^2] */
    gs_real_t ini_ez;        /**< energy term e_z of the work frame [J kg m^2] */
    gs_real_t ini_m;         /**< parameter m of the rate motion */
    gs_real_t ini_js;        /**< power of two scaling J in the elliptic set-up (js max J <= 2^20; docs/derivations.md §9) */
    gs_real_t ini_tol;       /**< Fourier convergence tolerance */
    gs_real_t ini_tail;      /**< |kappa b_k| summed over the last two coefficients */
    gs_real_t ini_pj[GS_ASYM_FOURIER_N];      /**< P at the sine-transform points */
    gs_real_t ini_sn[2 * GS_ASYM_FOURIER_N];  /**< sin(pi j/N) of the sine transform */
    int32_t ini_next;        /**< set-up stage that takes the RJ in ev.rj once it converges */
    gs_asym_run_t ev;        /**< the set-up's RJ and sample at t = 0; a staged sample's state */
} gs_asym_t;

/**
 * Validate cfg and derive the motion (all work here: about 3 RF/RJ evaluations). The
 * request is checked in full first and the motion then built in *a itself (no copy of
 * gs_asym_t on the stack). The elliptic set-up runs on J scaled by a power of two
 * (docs/derivations.md §9, "Scaling of the inertias"), so any finite inertias whose |J w0|
 * and energy are finite are accepted (bit for bit the motion of the unscaled body).
 * @param a    motion to fill (written only on GS_OK, with one exception: should an elliptic
 *             kernel of the set-up fail after every check of the request passed, which no
 *             known input does (tools/coverage_exceptions.md COV-81), *a is left not
 *             initialised and gs_asym_eval refuses it with GS_ERR_NOT_INIT)
 * @param cfg  inertias, w(0), q(0); may lie inside *a
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_INERTIA (non-positive or violating
 *         the triangle inequality); GS_ERR_RANGE (|w0_i| > GS_RATE_MAX, or the exact
 *         separatrix m' = 0 that is not a pure spin, or three distinct inertias with
 *         |J w0| js below GS_ASYM_H_MIN, js the power of two with js max J in (2^4, 2^20]
 *         or 1 when max J <= 2^20, or m' below GS_ELL_ARG_MIN, or the rate motion's
 *         lambda^2 below the smallest normal number: rates too slow to resolve);
 *         GS_ERR_NOT_UNIT (q_i).
 */
gs_status_t gs_asym_init(gs_asym_t *a, const gs_asym_cfg_t *cfg);

/**
 * Direct sample q(t), w_B(t) at 0 <= t <= a->t_max (no state, any order of times).
 * @param a  an initialised motion
 * @param t  time since the start [s]
 * @param q  attitude body -> inertial (unit), may be NULL
 * @param w  body rate [rad/s] in body axes, may be NULL
 * @return GS_OK; GS_ERR_NULL (a); GS_ERR_NOT_INIT; GS_ERR_NONFINITE (t); GS_ERR_TIME
 *         (t < 0 or t > t_max). On error q, w are untouched.
 */
gs_status_t gs_asym_eval(const gs_asym_t *a, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

#endif /* GEOSLEW_ASYM_H */
