/* Totality driver for the math layer, quaternions, coning, natural, spin and tracking
 * modules: every public function of gsmath.h, quat.h, coning.h, natural.h, spin.h, track.h,
 * eigen.h and types.h called on the review's inputs and on a seeded stream of adversarial ones
 * (NaN, +-Inf, +-0, subnormals, the extremes of the type, raw bit patterns, near-unit and
 * far-from-unit quaternions, instances changed after their init). Built and run by
 * tests/test_totality.py with UBSan (float-cast-overflow included) and ASan, no recover,
 * without -fwrapv, in the float, soft (GS_SOFT_KERNELS) and double configurations: any
 * undefined behaviour aborts. The driver itself asserts the error model on every call:
 * a known status; GS_OK outputs finite (and in their documented range where one is
 * stated); on error every output byte-for-byte untouched.
 *
 *   totality [iterations]      (default 20000 per function)
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geoslew/coning.h"
#include "geoslew/eigen.h"
#include "geoslew/gsmath.h"
#include "geoslew/natural.h"
#include "geoslew/quat.h"
#include "geoslew/spin.h"
#include "geoslew/track.h"
#include "geoslew/types.h"

typedef gs_real_t R;
#define EPS ((sizeof(R) == 4) ? (double)FLT_EPSILON : DBL_EPSILON)

static unsigned long n_calls;
static const char *where = "";

#define FAIL(...)                                                                  \
    do {                                                                           \
        fprintf(stderr, "totality: %s: ", where);                                  \
        fprintf(stderr, __VA_ARGS__);                                              \
        fprintf(stderr, "\n");                                                     \
        abort();                                                                   \
    } while (0)

/* -- inputs ---------------------------------------------------------------------------- */
static uint64_t rng_state = UINT64_C(0x9E3779B97F4A7C15);

static uint64_t rnd64(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

static uint32_t rnd(uint32_t n) { return (uint32_t)(rnd64() >> 33) % n; }

static double unif(double lo, double hi) { return lo + (hi - lo) * ((double)(rnd64() >> 11) / 9007199254740992.0); }

static R special(void)
{
    static const double v[] = {
        0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 10.0, -10.0, 10.000001, 20.0, 1e-3, 1.0005, 0.999,
        1e-40, -1e-40, 1.4e-45, 1.03e-40, 1e-30, 1e-300, 1e30, -1e30, 3e38, 3.4028234e38,
        -3.4028234e38, 7.5e37, 1e300, 1024.0, 1e6, 4e9, 6.283185307179586, 3.141592653589793,
    };
    const uint32_t n = (uint32_t)(sizeof v / sizeof v[0]);
    const uint32_t k = rnd(n + 5u);
    if (k == n) { return (R)NAN; }
    if (k == n + 1u) { return (R)INFINITY; }
    if (k == n + 2u) { return (R)-INFINITY; }
    if (k == n + 3u) { return (R)(sizeof(R) == 4 ? FLT_MAX : DBL_MAX); }
    if (k == n + 4u) { return (R)(sizeof(R) == 4 ? FLT_MIN : DBL_MIN); }
    return (R)v[k];
}

static R raw_bits(void)
{
    R x;
    if (sizeof(R) == 4) {
        uint32_t b = (uint32_t)rnd64();
        memcpy(&x, &b, sizeof x);
    } else {
        uint64_t b = rnd64();
        memcpy(&x, &b, sizeof x);
    }
    return x;
}

/* Any value: mostly plausible magnitudes, often the edges. */
static R rval(void)
{
    switch (rnd(8u)) {
    case 0u: return special();
    case 1u: return raw_bits();
    case 2u: return (R)unif(-2.0, 2.0);
    case 3u: return (R)unif(-25.0, 25.0);
    case 4u: return (R)((rnd(2u) ? -1.0 : 1.0) * pow(10.0, unif(-45.0, 38.5)));
    default: return (R)unif(-1.2, 1.2);
    }
}

/* A rate: mostly inside GS_RATE_MAX. */
static R rrate(void) { return (rnd(4u) == 0u) ? rval() : (R)unif(-10.0, 10.0) * (R)(rnd(3u) == 0u ? 1e-3 : 1.0); }

static void rquat(R q[4])
{
    uint32_t i;
    const uint32_t k = rnd(6u);
    if (k == 0u) {
        for (i = 0u; i < 4u; ++i) { q[i] = rval(); }
    } else {
        double v[4], n = 0.0;
        for (i = 0u; i < 4u; ++i) { v[i] = (rnd(5u) == 0u) ? 0.0 : unif(-1.0, 1.0); n += v[i] * v[i]; }
        if (n == 0.0) { v[0] = 1.0; n = 1.0; }
        n = sqrt(n) * ((k == 1u) ? unif(0.998, 1.002) : 1.0);
        for (i = 0u; i < 4u; ++i) { q[i] = (R)(v[i] / n); }
        if (k == 2u) { q[rnd(4u)] = rval(); }
    }
}

static void rvec(R v[3], int rates)
{
    uint32_t i;
    for (i = 0u; i < 3u; ++i) { v[i] = rates ? rrate() : rval(); }
}

/* -- checks ------------------------------------------------------------------------------ */
static int finite_n(const R *x, size_t n)
{
    size_t i;
    for (i = 0u; i < n; ++i) {
        if (!isfinite(x[i])) { return 0; }
    }
    return 1;
}

static void check_status(gs_status_t s)
{
    ++n_calls;
    if (!(s == GS_OK || (s < 0 && s >= -15))) { FAIL("unknown status %d", (int)s); }
    if (strlen(gs_status_str(s)) == 0u) { FAIL("empty status string"); }
}

/* Up to 4 outputs per call, snapshotted before and compared after an error. */
typedef struct {
    void *p[4];
    size_t n[4];
    unsigned char before[4][1024];
    uint32_t k;
} outs_t;

static void outs_add(outs_t *o, void *p, size_t n)
{
    if (p == 0) { return; }
    if (n > sizeof o->before[0]) { FAIL("output too large for the snapshot"); }
    memset(p, 0x5A, n);
    o->p[o->k] = p;
    o->n[o->k] = n;
    memcpy(o->before[o->k], p, n);
    o->k++;
}

static void outs_untouched(const outs_t *o, gs_status_t s)
{
    uint32_t i;
    if (s == GS_OK) { return; }
    for (i = 0u; i < o->k; ++i) {
        if (memcmp(o->before[i], o->p[i], o->n[i]) != 0) { FAIL("status %d but output %u was written", (int)s, i); }
    }
}

static void unit_range(const R q[4])
{
    const double n = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    if (!(fabs(n - 1.0) <= 1e-4)) { FAIL("GS_OK quaternion of norm %.9g", n); }
}

/* -- the math layer --------------------------------------------------------------------- */
static void math_layer(unsigned long iters)
{
    unsigned long it;
    where = "gsmath.h inline helpers";
    for (it = 0u; it < iters; ++it) {
        const R x = rval(), y = rval(), z = rval();
        R s, c, v[5];
        volatile int sink;
        gs_sincos(x, &s, &c);
        v[0] = gs_sqrt(x); v[1] = gs_atan2(y, x); v[2] = gs_acos(x); v[3] = gs_fabs(x); v[4] = gs_sinc(x);
        (void)v;
        sink = gs_isfinite(x) + gs_same_bits(x, y) + gs_lt(x, y) + gs_abs_le(x, y) + gs_abs_lt(x, y);
        (void)sink;
        if (isfinite(x) && isfinite(y) && isfinite(z)) {
            (void)gs_clamp_finite(x, y, z);
            (void)gs_atan2_unit(y, gs_fabs(x));
        }
        (void)gs_min(x, y); (void)gs_max(x, y); (void)gs_clamp(x, y, z);
        (void)gs_rsqrt_near1(x);
        if (isfinite(x) && gs_same_bits(x, x) == 0) { FAIL("gs_same_bits(x, x) = 0"); }
        if (gs_isfinite(x) != (isfinite(x) ? 1 : 0)) { FAIL("gs_isfinite"); }
    }
#ifndef GS_REAL_DOUBLE
    where = "integer kernels";
    {
        /* the review's cases: exponents at the int32 extremes */
        static const int32_t es[] = {INT32_MIN, INT32_MIN + 1, -301, -300, -200, -127, 0, 127, 128, 200, 300, 301,
                                     INT32_MAX - 1, INT32_MAX};
        static const int32_t vs[] = {INT32_MIN, -INT32_MAX, -1, 0, 1, INT32_MAX};
        size_t i, j;
        for (i = 0u; i < sizeof es / sizeof es[0]; ++i) {
            for (j = 0u; j < sizeof vs / sizeof vs[0]; ++j) { (void)gs_fx_to_real(vs[j], es[i]); }
            if (gs_fx_from_real(1.0f, es[i]) == INT32_MIN) { FAIL("gs_fx_from_real gave INT32_MIN"); }
            (void)gs_fx_from_real(-FLT_MAX, es[i]);
            (void)gs_fx_from_real(NAN, es[i]);
        }
        if (gs_fx_from_real(1.0f, INT32_MIN) != INT32_MAX) { FAIL("gs_fx_from_real(1, INT32_MIN) does not saturate"); }
        if (gs_fx_from_real(1.0f, INT32_MAX) != 0) { FAIL("gs_fx_from_real(1, INT32_MAX) != 0"); }
        if (!(gs_fx_to_real(1, INT32_MAX) == INFINITY)) { FAIL("gs_fx_to_real(1, INT32_MAX) != +Inf"); }
        if (!(gs_fx_to_real(1, INT32_MIN) == 0.0f)) { FAIL("gs_fx_to_real(1, INT32_MIN) != 0"); }
    }
    for (it = 0u; it < iters; ++it) {
        const float x = (float)rval(), y = (float)rval();
        const int32_t e = (rnd(4u) == 0u) ? (int32_t)(uint32_t)rnd64() : (int32_t)rnd(400u) - 200;
        const int32_t v = (int32_t)(uint32_t)rnd64();
        float s, c, p[4], q[4], o[4], w[3], ow[3], r;
        gs_q30_t fx = gs_fx_from_real(x, e);
        if (fx == INT32_MIN) { FAIL("gs_fx_from_real(%a, %d) = INT32_MIN", (double)x, (int)e); }
        (void)gs_fx_to_real(v, e);
        gs_fx_sincos(x, &s, &c);
        if (isfinite(x) ? !(fabsf(s) <= 1.0f && fabsf(c) <= 1.0f) : !(isnan(s) && isnan(c))) {
            FAIL("gs_fx_sincos(%a) = %a, %a", (double)x, (double)s, (double)c);
        }
        r = gs_fx_sqrt(x);
        if (x >= 0.0f && !(r == sqrtf(x))) { FAIL("gs_fx_sqrt(%a) = %a", (double)x, (double)r); }
        r = gs_fx_atan2_unit(y, x);
        if (isfinite(x) && isfinite(y)) {
            if (!(fabsf(r) <= 3.1415930f)) { FAIL("gs_fx_atan2_unit(%a, %a) = %a", (double)y, (double)x, (double)r); }
            if (!(x == 0.0f && y == 0.0f) && fabsf(r - atan2f(y, x)) > ((x < 0.0f) ? 5e-7f : 2.5e-7f)) {
                FAIL("gs_fx_atan2_unit(%a, %a) = %a, atan2f %a", (double)y, (double)x, (double)r, (double)atan2f(y, x));
            }
        } else if (!isnan(r)) {
            FAIL("gs_fx_atan2_unit of a non-finite input = %a", (double)r);
        }
        rquat(p); rquat(q); rvec(w, 0);
        gs_fx_qmul(p, q, o);
        gs_fx_qrotate(q, w, ow);
        gs_fx_qmul(p, q, p);           /* aliasing */
        gs_fx_qrotate(q, w, w);
        (void)o; (void)ow;
    }
#endif
}

/* -- quat.h ------------------------------------------------------------------------------ */
static void quat(unsigned long iters)
{
    unsigned long it;
    where = "quat.h";
    for (it = 0u; it < iters; ++it) {
        R p[4], q[4], v[3], o4[4], o3[3], d[9], a;
        outs_t o;
        gs_status_t s;
        int32_t br = (rnd(4u) == 0u) ? (int32_t)(uint32_t)rnd64() : (int32_t)rnd(140u) - 70;
        rquat(p); rquat(q); rvec(v, 0);
        if (rnd(3u) == 0u) { v[0] = (R)unif(-2000.0, 2000.0); }

        memset(&o, 0, sizeof o); outs_add(&o, o4, sizeof o4);
        s = gs_quat_mul(p, q, o4); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !finite_n(o4, 4u)) { FAIL("gs_quat_mul"); }

        memset(&o, 0, sizeof o); outs_add(&o, o4, sizeof o4);
        s = gs_quat_conj(q, o4); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !finite_n(o4, 4u)) { FAIL("gs_quat_conj"); }

        memset(&o, 0, sizeof o); outs_add(&o, o4, sizeof o4);
        s = gs_quat_normalize(p, o4); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK) { unit_range(o4); }

        memset(&o, 0, sizeof o); outs_add(&o, o4, sizeof o4);
        s = gs_quat_exp(v, o4); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK) { unit_range(o4); }

        memset(&o, 0, sizeof o); outs_add(&o, o3, sizeof o3);
        s = gs_quat_log(q, br, o3); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !finite_n(o3, 3u)) { FAIL("gs_quat_log"); }

        memset(&o, 0, sizeof o); outs_add(&o, o3, sizeof o3);
        s = gs_quat_rotate(q, v, o3); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !finite_n(o3, 3u)) { FAIL("gs_quat_rotate"); }

        memset(&o, 0, sizeof o); outs_add(&o, d, sizeof d);
        s = gs_quat_to_dcm(q, d); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !finite_n(d, 9u)) { FAIL("gs_quat_to_dcm"); }

        memset(&o, 0, sizeof o); outs_add(&o, o4, sizeof o4);
        s = gs_quat_error(p, q, o4); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK) { unit_range(o4); if (!(o4[0] >= 0)) { FAIL("gs_quat_error: q_e0 < 0"); } }

        memset(&o, 0, sizeof o); outs_add(&o, &a, sizeof a);
        s = gs_quat_angle(p, q, &a); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !(a >= 0 && a <= (R)3.1415930)) { FAIL("gs_quat_angle = %g", (double)a); }

        memset(&o, 0, sizeof o); outs_add(&o, o4, sizeof o4);
        s = gs_quat_from_cone_clock(rval(), rval(), o4); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK) { unit_range(o4); }
        /* aliasing */
        (void)gs_quat_mul(p, q, p); (void)gs_quat_normalize(q, q); (void)gs_quat_rotate(q, v, v);
    }
}

/* -- coning.h, natural.h, spin.h ---------------------------------------------------------- */
static void tamper(R *fields, size_t n)
{
    if (rnd(4u) == 0u) { fields[rnd((uint32_t)n)] = rval(); }
}

static void sample_checks(const gs_coning_t *mot, int tampered)
{
    R q[4], w[3], qg[4 * 6], wg[3 * 6];
    gs_coning_stepper_t st;
    outs_t o;
    gs_status_t s;
    const R t = (rnd(3u) == 0u) ? rval() : (R)unif(0.0, 1.0) * mot->t_max;
    const R t0 = (rnd(3u) == 0u) ? rval() : (R)unif(0.0, 1.0) * mot->t_max;
    const R dt = (rnd(3u) == 0u) ? rval() : (R)pow(10.0, unif(-6.0, 2.0)) * (R)(rnd(2u) ? 1.0 : 1e30);
    const uint32_t n = 1u + rnd(6u);
    uint32_t k;
    (void)tampered;

    memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q); outs_add(&o, w, sizeof w);
    s = gs_coning_eval(mot, t, q, w); check_status(s); outs_untouched(&o, s);
    if (s == GS_OK && !(finite_n(q, 4u) && finite_n(w, 3u))) { FAIL("gs_coning_eval non-finite"); }
    (void)gs_coning_eval(mot, t, 0, w); (void)gs_coning_eval(mot, t, q, 0);

    memset(&o, 0, sizeof o); outs_add(&o, qg, sizeof qg); outs_add(&o, wg, sizeof wg);
    s = gs_coning_sample_grid(mot, t0, dt, n, qg, wg); check_status(s); outs_untouched(&o, s);
    if (s == GS_OK && !(finite_n(qg, 4u * n) && finite_n(wg, 3u * n))) { FAIL("gs_coning_sample_grid non-finite"); }

    memset(&st, 0, sizeof st);
    s = gs_coning_stepper_init(mot, t0, dt, &st); check_status(s);
    if (s == GS_OK) {
        if (rnd(4u) == 0u) { st.k = (uint32_t)rnd64(); }
        for (k = 0u; k < 300u; ++k) {
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q); outs_add(&o, w, sizeof w);
            s = gs_coning_stepper_next(&st, q, w); check_status(s); outs_untouched(&o, s);
            if (s == GS_OK && !(finite_n(q, 4u) && finite_n(w, 3u))) { FAIL("gs_coning_stepper_next non-finite"); }
            if (s != GS_OK) { break; }
        }
    }
}

static void coning(unsigned long iters)
{
    unsigned long it;
    for (it = 0u; it < iters; ++it) {
        gs_coning_t m, m0;
        gs_natural_cfg_t nc;
        gs_natural_t nm, nm0;
        gs_spin_cfg_t sc, sco;
        gs_spin_t sp, sp0;
        R J[3], N[3], F2, w0[3], qi[4];
        outs_t o;
        gs_status_t s;

        where = "coning.h";
        memset(&m, 0, sizeof m);
        rvec(m.a, 1); m.b = rrate(); rquat(m.q_i);
        if (rnd(8u) == 0u) { m.b = (R)1.03e-40; m.a[0] = m.a[1] = m.a[2] = 0; }   /* the review's case */
        m0 = m;
        s = gs_coning_setup(&m); check_status(s);
        if (s != GS_OK && memcmp(&m, &m0, sizeof m) != 0) { FAIL("gs_coning_setup wrote on error"); }
        if (s == GS_OK) {
            if (!(isfinite(m.t_max) && m.t_max > 0 && m.t_max <= GS_CONING_T_CAP)) { FAIL("t_max = %g", (double)m.t_max); }
            if (m.b == (R)1.03e-40) {   /* t0 = dt = 7.5e37: every accepted grid finite */
                sample_checks(&m, 0);
                (void)gs_coning_sample_grid(&m, (R)7.5e37, (R)7.5e37, 200u, 0, 0);
            }
            sample_checks(&m, 0);
            tamper(&m.a[0], sizeof m / sizeof(R));
            sample_checks(&m, 1);
        }

        where = "natural.h";
        memset(&nc, 0, sizeof nc);
        nc.J1 = (rnd(3u) == 0u) ? rval() : (R)unif(1e-3, 10.0);
        nc.Js = (rnd(3u) == 0u) ? rval() : (R)unif(1e-3, 10.0);
        rvec(nc.w0, 1); rquat(nc.q_i);
        memset(&nm, 0x5A, sizeof nm); nm0 = nm;
        s = gs_natural_init(&nm, &nc); check_status(s);
        if (s != GS_OK && memcmp(&nm, &nm0, sizeof nm) != 0) { FAIL("gs_natural_init wrote on error"); }
        if (s == GS_OK) {
            R q[4], w[3], qg[8], wg[6];
            if (!finite_n(&nm.sigma1, 4u)) { FAIL("gs_natural_init non-finite"); }
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q); outs_add(&o, w, sizeof w);
            s = gs_natural_eval(&nm, (R)unif(0.0, 1.0) * nm.motion.t_max, q, w); check_status(s); outs_untouched(&o, s);
            memset(&o, 0, sizeof o); outs_add(&o, qg, sizeof qg); outs_add(&o, wg, sizeof wg);
            s = gs_natural_sample_grid(&nm, rval(), rval(), 2u, qg, wg); check_status(s); outs_untouched(&o, s);
            if (s == GS_OK && !(finite_n(qg, 8u) && finite_n(wg, 6u))) { FAIL("gs_natural_sample_grid non-finite"); }
        }

        where = "spin.h";
        memset(&sc, 0, sizeof sc);
        sc.v = rrate(); sc.zeta = rrate(); sc.psi = rrate(); sc.beta = (rnd(3u) == 0u) ? rval() : (R)unif(-7.0, 7.0);
        rquat(sc.q_i);
        memset(&sp, 0x5A, sizeof sp); sp0 = sp;
        s = gs_spin_init(&sp, &sc); check_status(s);
        if (s != GS_OK && memcmp(&sp, &sp0, sizeof sp) != 0) { FAIL("gs_spin_init wrote on error"); }
        if (s == GS_OK) {
            R q[4], w[3];
            J[0] = (rnd(4u) == 0u) ? rval() : (R)unif(0.01, 1.0);
            J[1] = (rnd(4u) == 0u) ? rval() : (R)unif(0.01, 1.0);
            J[2] = (rnd(4u) == 0u) ? rval() : (R)unif(0.01, 1.0);
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q); outs_add(&o, w, sizeof w);
            s = gs_spin_eval(&sp, (R)unif(0.0, 1.0) * sp.motion.t_max, q, w); check_status(s); outs_untouched(&o, s);
            memset(&o, 0, sizeof o); outs_add(&o, N, sizeof N);
            s = gs_spin_torque(&sp, J, (rnd(3u) == 0u) ? rval() : (R)unif(0.0, 1.0) * sp.motion.t_max, N);
            check_status(s); outs_untouched(&o, s);
            if (s == GS_OK && !finite_n(N, 3u)) { FAIL("gs_spin_torque non-finite"); }
            memset(&o, 0, sizeof o); outs_add(&o, &F2, sizeof F2);
            s = gs_spin_f2(&sp, J, (rnd(3u) == 0u) ? rval() : (R)unif(0.0, 1.0) * sp.motion.t_max, &F2);
            check_status(s); outs_untouched(&o, s);
            if (s == GS_OK && !(isfinite(F2) && F2 >= 0)) { FAIL("gs_spin_f2 = %g", (double)F2); }
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q); outs_add(&o, w, sizeof w);
            s = gs_spin_sample_grid(&sp, rval(), rval(), 1u, q, w); check_status(s); outs_untouched(&o, s);
        }
        rvec(w0, 1); rquat(qi);
        memset(&o, 0, sizeof o); outs_add(&o, &sco, sizeof sco);
        s = gs_spin_from_natural(rval(), rval(), w0, qi, &sco); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK && !finite_n(&sco.v, 8u)) { FAIL("gs_spin_from_natural non-finite"); }
        {
            R q[4];
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q);
            s = gs_purespin_eval(w0, qi, rval(), q); check_status(s); outs_untouched(&o, s);
            if (s == GS_OK) { unit_range(q); }
        }
    }
}

/* -- track.h ------------------------------------------------------------------------------- */
static void rcfg(gs_track_cfg_t *c)
{
    memset(c, 0, sizeof *c);   /* fields added later (the integrator) start disabled */
    c->J[0] = (rnd(4u) == 0u) ? rval() : (R)unif(1e-3, 1.0);
    c->J[1] = (rnd(4u) == 0u) ? rval() : (R)unif(1e-3, 1.0);
    c->J[2] = (rnd(4u) == 0u) ? rval() : (R)unif(1e-3, 1.0);
    c->k_w = (rnd(4u) == 0u) ? rval() : (R)unif(0.0, 5.0);
    c->k_q = (rnd(4u) == 0u) ? rval() : (R)unif(0.0, 5.0);
    c->u_max = (rnd(4u) == 0u) ? rval() : (R)unif(1e-4, 1e-1);
    c->du_max = (rnd(4u) == 0u) ? rval() : (R)unif(1e-4, 1.0);
    c->coast_off = (rnd(2u) == 0u) ? (R)0 : (R)unif(0.0, 0.01);
    c->coast_on = c->coast_off * (R)unif(1.0, 2.0);
    if (rnd(8u) == 0u) { c->J[0] = (R)(sizeof(R) == 4 ? FLT_MAX : DBL_MAX); c->k_w = 10; }   /* the review's case */
}

static void track(unsigned long iters)
{
    unsigned long it;
    where = "track.h";
    for (it = 0u; it < iters; ++it) {
        gs_track_cfg_t c;
        gs_track_t tr, tr0;
        gs_track_out_t out;
        R q[4], w[3], qd[4], wd[3], u[3], up[3], we, ae, dt;
        int32_t lim;
        outs_t o;
        gs_status_t s, sc;
        uint32_t k, i;
        rcfg(&c);
        rquat(q); rquat(qd); rvec(w, 1); rvec(wd, 1); rvec(up, 0);
        dt = (rnd(4u) == 0u) ? rval() : (R)unif(1e-3, 1.0);
        sc = gs_track_check_cfg(&c); check_status(sc);

        memset(&o, 0, sizeof o); outs_add(&o, u, sizeof u); outs_add(&o, &we, sizeof we); outs_add(&o, &ae, sizeof ae);
        s = gs_track_pd(&c, q, w, qd, wd, u, &we, &ae); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK) {
            if (sc != GS_OK) { FAIL("gs_track_pd accepted a cfg check_cfg rejects"); }
            if (!(finite_n(u, 3u) && isfinite(we) && we >= 0 && ae >= 0 && ae <= (R)3.1415930)) { FAIL("gs_track_pd outputs"); }
        }

        memset(&o, 0, sizeof o); outs_add(&o, u, sizeof u); outs_add(&o, &lim, sizeof lim);
        s = gs_track_limit(&c, w, up, dt, u, &lim); check_status(s); outs_untouched(&o, s);
        if (s == GS_OK) {
            if (!finite_n(u, 3u)) { FAIL("gs_track_limit non-finite"); }
            for (i = 0u; i < 3u; ++i) {
                const double step = (double)c.du_max * (double)dt;
                if (fabs((double)u[i] - (double)up[i]) > step * (1.0 + 1e-6) + 2.0 * EPS * fabs((double)up[i]) + 1e-30) { FAIL("gs_track_limit rate: u %a u_prev %a u_cmd %a step %a u_max %a", (double)u[i], (double)up[i], (double)w[i], step, (double)c.u_max); }
                if (fabs((double)up[i]) <= (double)c.u_max && fabs((double)u[i]) > (double)c.u_max) { FAIL("gs_track_limit u_max"); }
            }
        }

        memset(&tr, 0x5A, sizeof tr); tr0 = tr;
        s = gs_track_init(&tr, &c); check_status(s);
        if (s != GS_OK) {
            if (memcmp(&tr, &tr0, sizeof tr) != 0) { FAIL("gs_track_init wrote on error"); }
            continue;
        }
        s = gs_track_reset(&tr, (rnd(2u) == 0u) ? up : 0); check_status(s);
        if (rnd(4u) == 0u) { tamper(&tr.cfg.J[0], 9u); }
        for (k = 0u; k < 20u; ++k) {
            tr0 = tr;
            memset(&o, 0, sizeof o); outs_add(&o, &out, sizeof out);
            s = gs_track_step(&tr, q, w, qd, wd, dt, (int32_t)rnd(2u), &out); check_status(s); outs_untouched(&o, s);
            if (s != GS_OK) {
                if (memcmp(&tr, &tr0, sizeof tr) != 0) { FAIL("gs_track_step changed the state on error"); }
                break;
            }
            if (!(finite_n(out.u, 3u) && finite_n(out.u_pd, 3u) && isfinite(out.w_err) && isfinite(out.angle_err))) {
                FAIL("gs_track_step non-finite output");
            }
            rvec(w, 1);
        }
    }
}

/* -- eigen.h ------------------------------------------------------------------------------- */
static void eigen(unsigned long iters)
{
    unsigned long k;
    where = "eigen.h";
    for (k = 0; k < iters; ++k) {
        gs_eigen_req_t req;
        gs_eigen_t p;
        outs_t o;
        gs_status_t s;
        uint32_t i;
        for (i = 0u; i < 3u; ++i) { req.J[i] = (rnd(4u) == 0u) ? rval() : (R)unif(0.001, 3.0); }
        req.u_max = (rnd(4u) == 0u) ? rval() : (R)unif(1e-5, 0.1);
        req.du_max = (rnd(4u) == 0u) ? rval() : (R)unif(1e-4, 1.0);
        req.frac = (rnd(4u) == 0u) ? rval() : (R)unif(0.0, 1.0);
        req.T = (rnd(4u) == 0u) ? rval() : (R)unif(0.0, 3000.0);
        rquat(req.q_i); rquat(req.q_f);
        memset(&o, 0, sizeof o); outs_add(&o, &p, sizeof p);
        s = gs_eigen_design(&req, &p); check_status(s); outs_untouched(&o, s);
        if (s != GS_OK) { continue; }
        if (!(finite_n(p.e, 3u) && isfinite(p.theta) && isfinite(p.w_c) && isfinite(p.t_b) && isfinite(p.a_pk) &&
              p.u_peak <= req.u_max && p.du_peak <= req.du_max && 2 * p.t_b <= p.T)) {
            FAIL("gs_eigen_design GS_OK out of its contract");
        }
        for (i = 0u; i < 4u; ++i) {
            R q[4], w[3], dw[3], f, df, ddf, qd[4], wd[3], Jg[3];
            const R t = (rnd(3u) == 0u) ? rval() : (R)unif(0.0, 1.2 * (double)p.T);
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q); outs_add(&o, w, sizeof w); outs_add(&o, dw, sizeof dw);
            s = gs_eigen_eval(&p, t, q, w, dw); check_status(s); outs_untouched(&o, s);
            if (s == GS_OK) { unit_range(q); if (!(finite_n(w, 3u) && finite_n(dw, 3u))) { FAIL("gs_eigen_eval"); } }
            memset(&o, 0, sizeof o); outs_add(&o, &f, sizeof f); outs_add(&o, &df, sizeof df); outs_add(&o, &ddf, sizeof ddf);
            s = gs_eigen_profile(&p, t, &f, &df, &ddf); check_status(s); outs_untouched(&o, s);
            if (s == GS_OK && !(isfinite(f) && isfinite(df) && isfinite(ddf))) { FAIL("gs_eigen_profile"); }
            rvec(Jg, 0);
            memset(&o, 0, sizeof o); outs_add(&o, qd, sizeof qd); outs_add(&o, wd, sizeof wd);
            s = gs_eigen_track_ref(&p, Jg, rval(), t, rval(), qd, wd); check_status(s); outs_untouched(&o, s);
            if (s == GS_OK) { unit_range(qd); if (!finite_n(wd, 3u)) { FAIL("gs_eigen_track_ref"); } }
        }
        tamper(&p.theta, 11u);   /* an instance changed after its design: still total */
        {
            R q[4];
            memset(&o, 0, sizeof o); outs_add(&o, q, sizeof q);
            s = gs_eigen_eval(&p, rval(), q, 0, 0); check_status(s); outs_untouched(&o, s);
        }
    }
}

int main(int argc, char **argv)
{
    const unsigned long iters = (argc > 1) ? strtoul(argv[1], 0, 10) : 20000ul;
    math_layer(iters * 5u);
    quat(iters);
    coning(iters / 4u);
    track(iters);
    eigen(iters / 4u);
    where = "types.h";
    {
        int s;
        for (s = -40; s <= 40; ++s) { check_status(s == 0 || (s < 0 && s >= -15) ? (gs_status_t)s : GS_OK); (void)gs_status_str((gs_status_t)s); }
    }
    printf("totality: %lu checked calls, no violation\n", n_calls);
    return 0;
}
