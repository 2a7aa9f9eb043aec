/**
 * @file elliptic.h
 * @brief Elliptic kernels of the math layer: AGM, complete K(m) from m' = 1 - m, Jacobi
 *        sn/cn/dn by descending Landen, Carlson RF, RD, RJ (and RC, which RJ needs).
 *
 * Written for the asymmetric free rigid body (docs/derivations.md §9) and the
 * SE(2) closed forms (§10). Every function is total: NULL, NaN/Inf and out-of-domain inputs
 * give a status and leave the outputs untouched; GS_OK means every output is finite.
 * No heap, no recursion; every loop has a fixed cap (below), enforced.
 *
 * Parameters are taken as the complementary parameter m' = 1 - m in [0, 1] so that the
 * neighbourhood of the separatrix (m -> 1) keeps its digits: pass m' computed directly
 * (e.g. docs/derivations.md §9 gives m' in closed form), never 1 - m.
 *
 * Iteration caps and stopping rules (chosen from the error targets, float32 1e-7 relative,
 * double 1e-15 relative, checked against scipy.special in tests/test_elliptic.py):
 * - AGM / Landen: stop when |a - b| <= GS_ELL_AGM_TOL a; the next mean is then within
 *   GS_ELL_AGM_TOL^2/16 relative of the limit (quadratic convergence). GS_ELL_AGM_TOL is
 *   3e-4 (float) / 1e-8 (double). Steps taken, measured (float / double): m' = 1: 1/1,
 *   0.97: 2/3, 0.5: 3/4, 0.1: 4/5, 1e-2: 4/5, 1e-4: 5/6, 1e-6: 6/7, 1e-9: 6/7, 1e-12: 6/7,
 *   1e-30: 8/9; the cap GS_ELL_LANDEN_MAX = 12 covers every normal m' > 0.
 * - Carlson duplication: Carlson's rule (Numer. Algorithms 10, 1995): stop when
 *   4^-n Q < |A_n| with Q = (3r)^(-1/6) (RF), (r/4)^(-1/6) (RD, RJ), (3r)^(-1/8) (RC) times
 *   the initial spread, r = 1e-8 (float) / 1e-16 (double); the truncated series is then
 *   within about r relative. Inside RJ, RC(1, 1 + e_m) is its series for |e| < 0.02 (float)
 *   / 1e-3 (double). Cap GS_ELL_DUP_MAX = 40: GS_ERR_NO_CONVERGENCE if reached (only
 *   for extreme argument ratios).
 * Accuracy (tests/test_elliptic.py): K 5e-8 / 2e-16 relative; sn, cn, dn 4e-7 + 1.2e-7 |u|
 * (float, the argument's own rounding) / 1e-14 (double); RF, RD 3e-7 / 7e-16 relative (RC within 1.2e-6 / 2e-13);
 * RJ 2e-6 / 9e-15 for p >= 1e-4 max(x, y, z), p far above x, y, z included (measured on
 * float up to p = 1e22 max(x, y, z): 6e-7; the RC corrections' e = 4^-3n delta / d^2 is
 * formed without 4^-3n, which underflows float). Outside that range the float RJ is NOT
 * within 2e-6: for p below 1e-4 max(x, y, z) 1 + e cancels (measured: 5.6e-6 at 1e-5,
 * 4.3e-5 at 1e-8, 3e-3 at 1e-12, 10-45 % below 1e-15), and when (p - x)(p - y)(p - z) is
 * not a normal float (arguments below about 1e-12) delta itself is lost (up to 8 %);
 * gs_ell_rj_delta with a caller's cancellation-free delta has the same 1 + e limit.
 */
#ifndef GEOSLEW_ELLIPTIC_H
#define GEOSLEW_ELLIPTIC_H

#include "geoslew/config.h"

#include "geoslew/types.h"

/** Largest number of Landen (AGM) steps; also the size of the Jacobi chain. */
#define GS_ELL_LANDEN_MAX 12
/** Largest number of Carlson duplication steps. */
#define GS_ELL_DUP_MAX 40
/** Largest accepted argument of a Carlson integral [dimensionless], and the smallest
 *  accepted pairwise sum of its arguments (GS_ERR_RANGE outside: the integral is not
 *  finite, or its value or intermediates would over-/underflow in gs_real_t). */
#ifdef GS_REAL_DOUBLE
#define GS_ELL_ARG_MAX 1.0e100    /**< largest Carlson argument */
#define GS_ELL_ARG_MIN 1.0e-280   /**< smallest Carlson argument (pairwise sum) */
#else
#define GS_ELL_ARG_MAX 1.0e10f    /**< largest Carlson argument */
#define GS_ELL_ARG_MIN 1.0e-20f   /**< smallest Carlson argument (pairwise sum) */
#endif
/** Largest |u| accepted by gs_ell_jacobi: the reduction u = 2K j + r keeps
 *  |j| <= 2^20 and the absolute error of r is about ulp(u). */
#define GS_ELL_JACOBI_J_MAX 1048576
/** Below this |phase| (sn of the Landen-scaled argument) the Jacobi functions use their
 *  Taylor series (sn = u, cn = 1 - u^2/2, dn = 1 - m u^2/2, relative error < 1e-16 double
 *  / 1e-12 float) instead of the cn/sn recurrence, which would overflow for tiny |u|. */
#ifdef GS_REAL_DOUBLE
#define GS_ELL_TINY_U 1.0e-8
#else
#define GS_ELL_TINY_U 1.0e-5f
#endif

/** Precomputed descending-Landen chain for one parameter m' (caller-owned, no pointers).
 *  Fields are read-only after gs_ell_jacobi_init. */
typedef struct {
    gs_real_t mc;                        /**< complementary parameter m' in [0, 1] */
    gs_real_t m;                         /**< parameter m = 1 - m' (informational) */
    gs_real_t K;                         /**< quarter period K(m); 0 when m' = 0 (K infinite) */
    gs_real_t agm;                       /**< AGM(1, sqrt(m')) = pi/(2K); 0 when m' = 0 */
    gs_real_t em[GS_ELL_LANDEN_MAX];     /**< arithmetic means a_i of the chain */
    gs_real_t en[GS_ELL_LANDEN_MAX];     /**< geometric means b_i of the chain */
    int32_t steps;                       /**< Landen steps used; 0 on the separatrix m' = 0 */
    int32_t ready;                       /**< 1 after a successful init */
} gs_ell_jacobi_t;

/**
 * Arithmetic-geometric mean AGM(a, b).
 * @param a, b  finite, a >= 0, b >= 0, max(a, b) <= GS_ELL_ARG_MAX
 * @param out   the mean (0 when a or b is 0)
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE (negative or too large),
 *         GS_ERR_NO_CONVERGENCE (cap GS_ELL_LANDEN_MAX: double only, for ratios b/a below
 *         about 1e-200; every float ratio of the accepted range converges).
 */
gs_status_t gs_ell_agm(gs_real_t a, gs_real_t b, gs_real_t *out);

/**
 * Complete elliptic integral of the first kind K(m) = pi/(2 AGM(1, sqrt(m'))).
 * @param mc   complementary parameter m' = 1 - m, 0 < m' <= 1 (m' = 0: K is infinite)
 * @param out  K [dimensionless]
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE (m' <= 0 or m' > 1).
 */
gs_status_t gs_ell_kc(gs_real_t mc, gs_real_t *out);

/**
 * Prepare the Landen chain for the parameter m' (0 <= m' <= 1; m' = 0 is the separatrix,
 * where sn = tanh, cn = dn = sech and nothing is periodic).
 * @param jc  chain to fill (written only on GS_OK)
 * @param mc  m' = 1 - m
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE (m' < 0 or > 1).
 */
gs_status_t gs_ell_jacobi_init(gs_ell_jacobi_t *jc, gs_real_t mc);

/**
 * sn, cn, dn of an already reduced argument |r| <= 1.0625 K (no reduction; on the
 * separatrix any |r| <= 40, where sech r is still a normal float).
 * @param jc   an initialised chain
 * @param r    argument [dimensionless]
 * @param out  {sn r, cn r, dn r}
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT, GS_ERR_NONFINITE, GS_ERR_RANGE.
 */
gs_status_t gs_ell_jacobi_reduced(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3]);

/**
 * As gs_ell_jacobi_reduced (|r| <= 1.0625 K, not on the separatrix), and also the sine and
 * cosine of the Landen phase x = r pi/(2K) (the first step of the descent), from which
 * sin(k pi r/K) follow by recurrence for Fourier series in the period (asym.c).
 * @param jc   an initialised chain with m' > 0
 * @param r    reduced argument
 * @param out  {sn r, cn r, dn r}
 * @param sc   {sin x, cos x}
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT, GS_ERR_NONFINITE, GS_ERR_RANGE.
 */
gs_status_t gs_ell_jacobi_phase(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3], gs_real_t sc[2]);

/**
 * sn, cn, dn of any u with |u| <= 2K GS_ELL_JACOBI_J_MAX (separatrix: |u| <= 40):
 * u = 2K j + r, |r| <= K, sn u = (-1)^j sn r, cn u = (-1)^j cn r, dn u = dn r.
 * The error grows as ulp(u): reduce large arguments with split constants in the caller.
 * @param jc   an initialised chain
 * @param u    argument
 * @param out  {sn u, cn u, dn u}; may not alias jc
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT, GS_ERR_NONFINITE, GS_ERR_RANGE.
 */
gs_status_t gs_ell_jacobi(const gs_ell_jacobi_t *jc, gs_real_t u, gs_real_t out[3]);

/**
 * One-shot sn, cn, dn (gs_ell_jacobi_init + gs_ell_jacobi).
 * @param u    argument (range as gs_ell_jacobi)
 * @param mc   m' = 1 - m in [0, 1]
 * @param out  {sn, cn, dn}
 * @return as gs_ell_jacobi_init and gs_ell_jacobi.
 */
gs_status_t gs_ell_sncndn(gs_real_t u, gs_real_t mc, gs_real_t out[3]);

/**
 * Carlson RF(x, y, z) = 1/2 int_0^inf dt / sqrt((t+x)(t+y)(t+z)).
 * @param x, y, z  finite, >= 0, <= GS_ELL_ARG_MAX, at most one zero, every pairwise sum
 *                 >= GS_ELL_ARG_MIN
 * @param out      RF
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE, GS_ERR_NO_CONVERGENCE.
 */
gs_status_t gs_ell_rf(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t *out);

/**
 * Carlson RD(x, y, z) = 3/2 int_0^inf dt / ((t+z) sqrt((t+x)(t+y)(t+z))) = RJ(x, y, z, z).
 * @param x, y  finite, >= 0, x + y >= GS_ELL_ARG_MIN, <= GS_ELL_ARG_MAX
 * @param z     finite, >= GS_ELL_ARG_MIN, <= GS_ELL_ARG_MAX
 * @param out   RD
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE, GS_ERR_NO_CONVERGENCE.
 */
gs_status_t gs_ell_rd(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t *out);

/**
 * Carlson RC(x, y) = RF(x, y, y) for y > 0 (the Cauchy principal value is not provided).
 * @param x  finite, >= 0, <= GS_ELL_ARG_MAX
 * @param y  finite, >= GS_ELL_ARG_MIN, <= GS_ELL_ARG_MAX
 * @param out RC
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE, GS_ERR_NO_CONVERGENCE.
 */
gs_status_t gs_ell_rc(gs_real_t x, gs_real_t y, gs_real_t *out);

/**
 * Carlson RJ(x, y, z, p) = 3/2 int_0^inf dt / ((t+p) sqrt((t+x)(t+y)(t+z))) for p > 0.
 * @param x, y, z  as gs_ell_rf
 * @param p        finite, >= GS_ELL_ARG_MIN, <= GS_ELL_ARG_MAX
 * @param out      RJ
 * @return GS_OK, GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_RANGE, GS_ERR_NO_CONVERGENCE.
 */
gs_status_t gs_ell_rj(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p, gs_real_t *out);

/**
 * RJ with delta = (p - x)(p - y)(p - z) supplied by the caller in a cancellation-free form
 * (docs/derivations.md §9: delta = n(1+n)(n+m) sn^6 r for the precession integral). delta must equal
 * that product up to rounding; it is used only in the RC correction terms.
 * @param x, y, z, p  as gs_ell_rj
 * @param delta       (p - x)(p - y)(p - z), finite
 * @param out         RJ
 * @return as gs_ell_rj.
 */
gs_status_t gs_ell_rj_delta(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p, gs_real_t delta,
                            gs_real_t *out);

/** Resumable Carlson RJ (gs_ell_rj_start / gs_ell_rj_next / gs_ell_rj_end): the duplication
 *  of gs_ell_rj_delta a few steps per call, its state here (docs/derivations.md §16). The
 *  same operations in the same order as gs_ell_rj_delta, which runs these three calls, so
 *  the result is the same bit for bit. No pointers, copyable. */
typedef struct {
    gs_real_t x;             /**< the duplicated argument x */
    gs_real_t y;             /**< the duplicated argument y */
    gs_real_t z;             /**< the duplicated argument z */
    gs_real_t p;             /**< the duplicated argument p */
    gs_real_t delta;         /**< (p - x)(p - y)(p - z) of the original arguments */
    gs_real_t a;             /**< duplicated mean */
    gs_real_t q;             /**< convergence bound Q (the Q factor times the initial spread) */
    gs_real_t f;             /**< 4^-n */
    gs_real_t sum;           /**< the RC terms summed so far */
    gs_real_t X;             /**< a0 - x of the original arguments */
    gs_real_t Y;             /**< a0 - y of the original arguments */
    gs_real_t Z;             /**< a0 - z of the original arguments */
    int32_t n;               /**< duplication steps done */
    int32_t state;           /**< 0 not started or failed, 1 duplicating, 2 converged */
} gs_ell_rj_run_t;

/**
 * Start a resumable RJ with delta (as gs_ell_rj_delta): validate and set up.
 * @param s           run state to fill
 * @param x, y, z, p  as gs_ell_rj
 * @param delta       (p - x)(p - y)(p - z), finite
 * @return GS_OK (started: the duplication steps follow, gs_ell_rj_next); GS_ERR_NULL,
 *         GS_ERR_NONFINITE, GS_ERR_RANGE as gs_ell_rj_delta (then *s is untouched).
 */
gs_status_t gs_ell_rj_start(gs_ell_rj_run_t *s, gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p,
                            gs_real_t delta);

/**
 * At most `steps` duplication steps of a started RJ.
 * @param s      run state (gs_ell_rj_start)
 * @param steps  most duplication steps this call (>= 1; GS_ELL_DUP_MAX in all)
 * @return GS_OK (converged: gs_ell_rj_end); GS_PENDING (more steps needed); GS_ERR_NULL;
 *         GS_ERR_NOT_INIT (not started, or failed, or a run whose n is outside
 *         [0, GS_ELL_DUP_MAX]: not one gs_ell_rj_start set up; the run is then untouched);
 *         GS_ERR_RANGE (steps < 1);
 *         GS_ERR_NO_CONVERGENCE (GS_ELL_DUP_MAX steps) or an RC failure as gs_ell_rj_delta
 *         (then s->state = 0).
 */
gs_status_t gs_ell_rj_next(gs_ell_rj_run_t *s, int32_t steps);

/**
 * RJ of a converged run (the series after the duplication).
 * @param s    run state (gs_ell_rj_next returned GS_OK)
 * @param out  RJ
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NOT_INIT (not converged); GS_ERR_NONFINITE.
 */
gs_status_t gs_ell_rj_end(const gs_ell_rj_run_t *s, gs_real_t *out);

#endif /* GEOSLEW_ELLIPTIC_H */
