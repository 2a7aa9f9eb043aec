/* eigen.h: gs_eigen_design on fuzzed requests (inertias, limits, frac, attitudes and T raw,
 * special or drawn inside their documented domains), then gs_eigen_profile, gs_eigen_eval
 * and gs_eigen_track_ref at fuzzed times on the designed profile, on a profile whose fields
 * were changed after its design, and on one never designed. Invariants: a known status;
 * every output untouched on error (byte copies; the profile too when the design fails);
 * GS_ERR_NULL for NULL arguments, GS_ERR_NOT_INIT for a profile never designed,
 * GS_ERR_TIME for t < 0; a GS_OK design:
 *  - every field finite, J, T and q_i those of the request (q_i normalised), iters within
 *    GS_EIGEN_ITER_MAX, e unit, theta in [0, pi] and the angle between q_i and q_f;
 *  - 0 <= t_r <= t_b / 2 (t_r > 0 unless theta = 0), 2 t_b <= T, 0 <= w_c <= GS_RATE_MAX,
 *    th_b = w_c t_b / 2, u_peak <= u_max, du_peak <= du_max, the sized terms max_i |J_i e_i|
 *    a_pk and max_i |J_i e_i| jerk within frac u_max, frac du_max (up to rounding),
 *    h_peak = max_i |J_i e_i| w_c, and u_peak, du_peak the documented bounds of a_pk, jerk, w_c;
 *  - the profile on a grid of [0, T]: phi in [0, theta], non-decreasing, Lipschitz with w_c
 *    (|phi'| <= w_c), 0 <= phi' <= w_c, |phi''| <= a_pk (rounding allowances), phi(T) = theta,
 *    phi' = phi'' = 0 at rest (t = 0 and t >= T), and q(T) = q_f up to its sign;
 *  - eval: q unit and q_i (x) [cos(phi/2), e sin(phi/2)], w = phi' e, dw = phi'' e bit for
 *    bit against gs_eigen_profile, NULL outputs giving the same values;
 *  - track_ref: q_d = the eval's q bit for bit, w_d = w(t) + u_ff / (k_w J_g) with
 *    u_ff = J e (phi'(t + dt) - phi'(t)) / dt + w x J w (w_d = w(t) when k_w = 0). */
#include "fuzz_common.h"

#include "geoslew/eigen.h"
#include "geoslew/quat.h"

#ifdef GS_REAL_DOUBLE
#define EG_TOL 1e-9
#else
#define EG_TOL 2e-5
#endif

/* anything (raw, special, moderate) or a value on a log scale inside [lo, hi] */
static gs_real_t arg_log(fz_t *f, double lo, double hi) { return fz_real_log(f, 0x50u, 0x50u, lo, hi); }

static double dot4(const gs_real_t a[4], const gs_real_t b[4])
{
    return (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2] + (double)a[3] * b[3];
}

/* the angle as the library measures it: 2 atan2(|vec|, |scalar|) of q_i* (x) q_f in double */
static double q_angle_atan(const gs_real_t a[4], const gs_real_t b[4])
{
    const double na = fz_norm(a, 4), nb = fz_norm(b, 4);
    double A[4], B[4], w, x, y, z;
    int i;
    for (i = 0; i < 4; ++i) { A[i] = (double)a[i] / na; B[i] = (double)b[i] / nb; }
    /* conj(A) (x) B */
    w = A[0] * B[0] + A[1] * B[1] + A[2] * B[2] + A[3] * B[3];
    x = A[0] * B[1] - A[1] * B[0] - A[2] * B[3] + A[3] * B[2];
    y = A[0] * B[2] + A[1] * B[3] - A[2] * B[0] - A[3] * B[1];
    z = A[0] * B[3] - A[1] * B[2] + A[2] * B[1] - A[3] * B[0];
    return 2.0 * atan2(sqrt(x * x + y * y + z * z), fabs(w));
}

static void check_design(const gs_eigen_req_t *rq, const gs_eigen_t *p)
{
    const double pi = M_PI;
    double m = 0.0, G = 0.0, c[3], Je[3];
    int i;
    FZ_FINITE(p->J, 3); FZ_FINITE(p->q_i, 4); FZ_FINITE(p->e, 3);
    FZ_CHECK(fz_finite(p->theta) && fz_finite(p->T) && fz_finite(p->t_r) && fz_finite(p->t_b) &&
             fz_finite(p->a_pk) && fz_finite(p->jerk) && fz_finite(p->w_c) && fz_finite(p->th_b) &&
             fz_finite(p->u_peak) && fz_finite(p->du_peak) && fz_finite(p->h_peak), "non-finite design field");
    FZ_CHECK(memcmp(p->J, rq->J, sizeof p->J) == 0 && p->T == rq->T, "J or T not those of the request");
    FZ_CHECK(p->iters <= GS_EIGEN_ITER_MAX, "iters %u", (unsigned)p->iters);
    FZ_CHECK(fz_unit(p->q_i, 1e-6) && fabs(dot4(p->q_i, rq->q_i) / fz_norm(rq->q_i, 4) - 1.0) <= 1e-6,
             "q_i not the request's, normalised");
    FZ_CHECK(fabs(fz_norm(p->e, 3) - 1.0) <= EG_TOL, "|e| = %.9g", fz_norm(p->e, 3));
    FZ_CHECK(p->theta >= 0 && (double)p->theta <= pi * (1.0 + 4 * FZ_EPS), "theta %g", (double)p->theta);
    {
        const double th = q_angle_atan(rq->q_i, rq->q_f);
        /* the soft build's Q30 product: 6e-8 per component, so 2e-7 in the angle */
        FZ_CHECK(fabs(th - (double)p->theta) <= 4 * EG_TOL + 1e-11, "theta %.9g vs angle(q_i, q_f) %.9g", (double)p->theta, th);
    }
    FZ_CHECK(p->t_r >= 0 && (double)p->t_r <= 0.5 * (double)p->t_b && 2.0 * (double)p->t_b <= (double)p->T,
             "t_r %g t_b %g T %g", (double)p->t_r, (double)p->t_b, (double)p->T);
    FZ_CHECK(p->theta == 0 ? (p->t_b == 0 && p->w_c == 0) : (p->t_r > 0), "t_r %g with theta %g", (double)p->t_r, (double)p->theta);
    FZ_CHECK(p->w_c >= 0 && p->w_c <= GS_RATE_MAX && p->a_pk >= 0 && p->jerk >= 0, "w_c %g a_pk %g jerk %g",
             (double)p->w_c, (double)p->a_pk, (double)p->jerk);
    FZ_CHECK(p->th_b == (gs_real_t)(GS_R(0.5) * p->w_c * p->t_b), "th_b");
    FZ_CHECK(p->u_peak <= rq->u_max && p->du_peak <= rq->du_max, "u_peak %g > %g or du_peak %g > %g",
             (double)p->u_peak, (double)rq->u_max, (double)p->du_peak, (double)rq->du_max);
    for (i = 0; i < 3; ++i) { Je[i] = (double)p->J[i] * p->e[i]; m = fmax(m, fabs(Je[i])); }
    c[0] = p->e[1] * Je[2] - p->e[2] * Je[1];
    c[1] = p->e[2] * Je[0] - p->e[0] * Je[2];
    c[2] = p->e[0] * Je[1] - p->e[1] * Je[0];
    for (i = 0; i < 3; ++i) { G = fmax(G, fabs(c[i])); }
    if (p->theta > 0) {
        const double w = p->w_c, a = p->a_pk, j = p->jerk;
        const double up = m * a + G * w * w, dup = m * j + 2.0 * G * w * a;
        /* (the library forms e x J e in gs_real_t: a cancellation of up to 4 eps max_i J_i
         * in each component of G, e.g. for near-equal inertias; and J_i e_i below the
         * normal range, inertias under ~1e-38 kg m^2 in float, round by FZ_DENORM / 2, so m
         * and G by FZ_DENORM) */
        const double Jmax = fmax(fmax((double)p->J[0], (double)p->J[1]), (double)p->J[2]);
        FZ_CHECK(fabs(up - (double)p->u_peak) <= 1e3 * FZ_EPS * up + 8 * FZ_EPS * Jmax * w * w + 2 * FZ_DENORM * (a + w * w) + 1e3 * FZ_DENORM,
                 "u_peak %.9g vs bound %.9g (m a %a G w^2 %a; J %a %a %a e %a %a %a w_c %a a_pk %a)", (double)p->u_peak, up, m * a, G * w * w,
                 (double)p->J[0], (double)p->J[1], (double)p->J[2], (double)p->e[0], (double)p->e[1], (double)p->e[2], w, a);
        FZ_CHECK(fabs(dup - (double)p->du_peak) <= 1e3 * FZ_EPS * dup + 16 * FZ_EPS * Jmax * w * a + 2 * FZ_DENORM * (j + 2 * w * a) + 1e3 * FZ_DENORM,
                 "du_peak %.9g vs bound %.9g", (double)p->du_peak, dup);
        /* the parts the design sizes, m a_pk and m jerk, within frac of the limits (up to
         * rounding); the gyroscopic terms G w_c^2, 2 G w_c a_pk only within the limits */
        /* (a subnormal ramp time t_r = u_max / du_max, for du_max above 1e38 u_max in float,
         * has a relative rounding of FZ_DENORM / t_r, and jerk = a_pk / t_r with it) */
        FZ_CHECK(m * a <= (double)rq->frac * rq->u_max * (1.0 + 1e3 * FZ_EPS) + FZ_DENORM * (1 + a) &&
                 m * j <= (double)rq->frac * rq->du_max * (1.0 + 1e3 * FZ_EPS + 2 * FZ_DENORM / (double)p->t_r) + FZ_DENORM * (1 + j),
                 "m a_pk %a, m jerk %a above frac %a of the limits %a %a (ratios - 1: %.3g %.3g; iters %u)", m * a, m * j,
                 (double)rq->frac, (double)rq->u_max, (double)rq->du_max, m * a / ((double)rq->frac * rq->u_max) - 1.0,
                 m * j / ((double)rq->frac * rq->du_max) - 1.0, (unsigned)p->iters);
        FZ_CHECK(fabs(m * w - (double)p->h_peak) <= 1e3 * FZ_EPS * m * w + 1e3 * FZ_DENORM, "h_peak %.9g vs %.9g", (double)p->h_peak, m * w);
    } else {
        FZ_CHECK(p->u_peak == 0 && p->du_peak == 0 && p->h_peak == 0, "peaks of a zero slew");
    }
}

/* the profile on a grid of [0, T] (and beyond T) */
static void check_grid(const gs_eigen_t *p, const gs_real_t q_f[4], uint32_t n)
{
    const double th = p->theta, wc = p->w_c, T = p->T;
    /* absolute rounding of phi: the pieces are within a few ulps of theta (w_c T <= 2 theta) */
    const double ph_tol = 256 * FZ_EPS * th + 64 * FZ_TINY;
    double prev_t = 0.0, prev_phi = 0.0;
    uint32_t k;
    gs_status_t s;
    for (k = 0; k <= n; ++k) {
        const gs_real_t t = (gs_real_t)(T * ((double)k / (double)n));
        gs_real_t phi = -1, dphi = -1, ddphi = -1;
        s = gs_eigen_profile(p, t, &phi, &dphi, &ddphi);
        FZ_CHECK(s == GS_OK, "profile at t = %a: %d", (double)t, (int)s);
        FZ_CHECK(fz_finite(phi) && fz_finite(dphi) && fz_finite(ddphi), "profile non-finite");
        FZ_CHECK(phi >= -ph_tol && (double)phi <= th + ph_tol, "phi %.9g outside [0, theta %.9g] at t %g", (double)phi, th, (double)t);
        FZ_CHECK(dphi >= -ph_tol / T && (double)dphi <= wc * (1.0 + 16 * FZ_EPS) + FZ_TINY, "phi' %.9g (w_c %.9g) at t %g",
                 (double)dphi, wc, (double)t);
        FZ_CHECK(fabs((double)ddphi) <= (double)p->a_pk * (1.0 + 16 * FZ_EPS) + FZ_TINY, "phi'' %.9g (a_pk %.9g)", (double)ddphi,
                 (double)p->a_pk);
        if (k > 0) {
            const double dph = (double)phi - prev_phi, dtt = (double)t - prev_t;
            FZ_CHECK(dph >= -ph_tol, "phi decreasing: %.9g -> %.9g at t %g", prev_phi, (double)phi, (double)t);
            FZ_CHECK(dph <= wc * dtt * (1.0 + 1e-4) + ph_tol, "phi jumps by %.9g over %.9g s (w_c %.9g) at t %a (t_b %a t_r %a T %a)",
                     dph, dtt, wc, (double)t, (double)p->t_b, (double)p->t_r, T);
        } else {
            FZ_CHECK(phi == 0 && dphi == 0 && ddphi == 0, "not at rest at t = 0");
        }
        prev_t = t; prev_phi = phi;
    }
    {
        gs_real_t phi, dphi, ddphi, q[4];
        s = gs_eigen_profile(p, p->T, &phi, &dphi, &ddphi);
        FZ_CHECK(s == GS_OK && phi == p->theta && dphi == 0 && ddphi == 0, "not at rest on theta at T");
        s = gs_eigen_eval(p, p->T, q, 0, 0);
        FZ_CHECK(s == GS_OK, "eval at T: %d", (int)s);
        FZ_CHECK(q_angle_atan(q, q_f) <= 8 * EG_TOL + 1e-11, "q(T) misses q_f by %.9g rad", q_angle_atan(q, q_f));
    }
}

static void check_eval_at(const gs_eigen_t *p, gs_real_t t, int designed, fz_t *f)
{
    gs_real_t phi, dphi, ddphi, q[4], w[3], dw[3], q2[4], w2[3], dw2[3];
    fz_guard_t gq, gw, gd, g1, g2, g3;
    gs_status_t s, s2;
    fz_reals(f, q, 4); fz_reals(f, w, 3); fz_reals(f, dw, 3);
    phi = fz_real(f); dphi = fz_real(f); ddphi = fz_real(f);
    fz_guard(&gq, q, sizeof q); fz_guard(&gw, w, sizeof w); fz_guard(&gd, dw, sizeof dw);
    fz_guard(&g1, &phi, sizeof phi); fz_guard(&g2, &dphi, sizeof dphi); fz_guard(&g3, &ddphi, sizeof ddphi);
    s = gs_eigen_profile(p, t, &phi, &dphi, &ddphi);
    FZ_STATUS(s);
    s2 = gs_eigen_eval(p, t, q, w, dw);
    FZ_STATUS(s2);
    if (designed && fz_finite(t) && t < 0) { FZ_CHECK(s == GS_ERR_TIME && s2 == GS_ERR_TIME, "t < 0: %d %d", (int)s, (int)s2); }
    if (designed && !fz_finite(t)) { FZ_CHECK(s == GS_ERR_NONFINITE && s2 == GS_ERR_NONFINITE, "t %g: %d %d", (double)t, (int)s, (int)s2); }
    if (s != GS_OK) {
        FZ_UNTOUCHED(&g1, s); FZ_UNTOUCHED(&g2, s); FZ_UNTOUCHED(&g3, s);
    } else {
        FZ_CHECK(fz_finite(phi) && fz_finite(dphi) && fz_finite(ddphi), "profile GS_OK non-finite");
    }
    if (s2 != GS_OK) {
        FZ_UNTOUCHED(&gq, s2); FZ_UNTOUCHED(&gw, s2); FZ_UNTOUCHED(&gd, s2);
        return;
    }
    FZ_FINITE(q, 4); FZ_FINITE(w, 3); FZ_FINITE(dw, 3);
    /* the same outputs without the others */
    memcpy(q2, gq.copy, sizeof q2); memcpy(w2, gw.copy, sizeof w2); memcpy(dw2, gd.copy, sizeof dw2);
    FZ_CHECK(gs_eigen_eval(p, t, q2, 0, 0) == GS_OK && memcmp(q, q2, sizeof q) == 0, "eval q alone");
    FZ_CHECK(gs_eigen_eval(p, t, 0, w2, 0) == GS_OK && memcmp(w, w2, sizeof w) == 0, "eval w alone");
    FZ_CHECK(gs_eigen_eval(p, t, 0, 0, dw2) == GS_OK && memcmp(dw, dw2, sizeof dw) == 0, "eval dw alone");
    FZ_CHECK(gs_eigen_eval(p, t, 0, 0, 0) == GS_OK, "eval no outputs");
    if (!designed) { return; }
    /* a designed profile: the eval is the profile along e from q_i */
    FZ_CHECK(s == GS_OK, "eval GS_OK, profile %d", (int)s);
    {
        gs_real_t r1 = 0, r2 = 0, r3 = 0;
        int i;
        FZ_CHECK(gs_eigen_profile(p, t, &r1, 0, 0) == GS_OK && r1 == phi, "profile phi alone");
        FZ_CHECK(gs_eigen_profile(p, t, 0, &r2, 0) == GS_OK && r2 == dphi, "profile phi' alone");
        FZ_CHECK(gs_eigen_profile(p, t, 0, 0, &r3) == GS_OK && r3 == ddphi, "profile phi'' alone");
        FZ_CHECK(gs_eigen_profile(p, t, 0, 0, 0) == GS_OK, "profile no outputs");
        for (i = 0; i < 3; ++i) {
            FZ_CHECK(w[i] == dphi * p->e[i] && dw[i] == ddphi * p->e[i], "w, dw not phi' e, phi'' e (axis %d)", i);
        }
        /* (q_i is unit to the library's one Newton step: 1e-6) */
        FZ_CHECK(fz_unit(q, EG_TOL > 1e-6 ? EG_TOL : 1e-6), "|q| = %.12g", fz_norm(q, 4));
        {
            /* q_i (x) [cos(phi/2), e sin(phi/2)] in double */
            const double h = 0.5 * (double)phi, sh = sin(h), r[4] = {cos(h), p->e[0] * sh, p->e[1] * sh, p->e[2] * sh};
            const double *a = 0;
            double o[4], err = 0.0;
            double qi[4];
            for (i = 0; i < 4; ++i) { qi[i] = (double)p->q_i[i]; }
            a = qi;
            o[0] = a[0] * r[0] - a[1] * r[1] - a[2] * r[2] - a[3] * r[3];
            o[1] = a[0] * r[1] + a[1] * r[0] + a[2] * r[3] - a[3] * r[2];
            o[2] = a[0] * r[2] - a[1] * r[3] + a[2] * r[0] + a[3] * r[1];
            o[3] = a[0] * r[3] + a[1] * r[2] - a[2] * r[1] + a[3] * r[0];
            for (i = 0; i < 4; ++i) { err = fmax(err, fabs(o[i] - (double)q[i])); }
            FZ_CHECK(err <= 4 * EG_TOL, "q off the eigen-axis rotation by %.9g (phi %.9g t %a T %a theta %a t_b %a t_r %a)", err, (double)phi, (double)t,
                     (double)p->T, (double)p->theta, (double)p->t_b, (double)p->t_r);
        }
        if (t >= p->T) { FZ_CHECK(phi == p->theta && dphi == 0 && ddphi == 0, "not at rest after T"); }
    }
}

static void check_track_at(const gs_eigen_t *p, gs_real_t t, int designed, fz_t *f)
{
    gs_real_t J_g[3], k_w, dt, q_d[4], w_d[3];
    fz_guard_t gq, gw;
    gs_status_t s;
    const uint8_t mode = fz_u8(f);
    J_g[0] = fz_pos(f); J_g[1] = fz_pos(f); J_g[2] = fz_pos(f);
    if (mode & 1u) { memcpy(J_g, p->J, sizeof J_g); }
    k_w = (mode & 2u) ? (gs_real_t)((double)(fz_u8(f) % 40u) * 0.05) : fz_real(f);
    dt = (mode & 4u) ? (gs_real_t)ldexp(1.0, -(int)(fz_u8(f) % 12u)) : fz_real(f);
    fz_reals(f, q_d, 4); fz_reals(f, w_d, 3);
    fz_guard(&gq, q_d, sizeof q_d); fz_guard(&gw, w_d, sizeof w_d);
    s = gs_eigen_track_ref(p, J_g, k_w, t, dt, q_d, w_d);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_UNTOUCHED(&gq, s); FZ_UNTOUCHED(&gw, s);
        if (designed && fz_finite(t) && t < 0) { FZ_CHECK(s == GS_ERR_TIME, "t < 0: %d", (int)s); }
        return;
    }
    FZ_FINITE(q_d, 4); FZ_FINITE(w_d, 3);
    FZ_CHECK(fz_finite(t) && t >= 0 && fz_finite(dt) && dt > 0 && fz_finite(k_w) && k_w >= 0 && J_g[0] > 0 && J_g[1] > 0 && J_g[2] > 0,
             "track_ref GS_OK on t %g dt %g k_w %g J_g %g %g %g", (double)t, (double)dt, (double)k_w, (double)J_g[0],
             (double)J_g[1], (double)J_g[2]);
    if (!designed) { return; }
    {
        gs_real_t q[4], w[3], d0, d1;
        int i;
        FZ_CHECK(gs_eigen_eval(p, t, q, w, 0) == GS_OK, "eval at a track_ref time");
        FZ_CHECK(memcmp(q, q_d, sizeof q) == 0, "q_d differs from the eval's q");
        if (k_w == 0) {
            FZ_CHECK(memcmp(w, w_d, sizeof w) == 0, "k_w = 0: w_d differs from w(t)");
            return;
        }
        FZ_CHECK(gs_eigen_profile(p, t, 0, &d0, 0) == GS_OK && gs_eigen_profile(p, t + dt, 0, &d1, 0) == GS_OK, "profile");
        {
            /* w_d in double from the library's phi'(t), phi'(t + dt) */
            const double dd = ((double)d1 - (double)d0) / (double)dt;
            double Jw[3], g[3], ww[3];
            for (i = 0; i < 3; ++i) { ww[i] = (double)w[i]; Jw[i] = (double)p->J[i] * ww[i]; }
            g[0] = ww[1] * Jw[2] - ww[2] * Jw[1];
            g[1] = ww[2] * Jw[0] - ww[0] * Jw[2];
            g[2] = ww[0] * Jw[1] - ww[1] * Jw[0];
            for (i = 0; i < 3; ++i) {
                /* k_w J_g in long double (its range covers the double build's products) */
                const long double kjl = (long double)k_w * (long double)J_g[i];
                const long double kj = kjl;
                const double a = (double)p->J[i] * (double)p->e[i] * dd, ff = (double)(((long double)a + g[i]) / kjl);
                const double mag = fabs(ww[i]) + (double)(((long double)fabs(a) + 2.0L * fabsl((long double)ww[0] * Jw[1]) +
                                                           2.0L * fabsl((long double)ww[1] * Jw[2]) + 2.0L * fabsl((long double)ww[2] * Jw[0]) +
                                                           2.0L * fabsl((long double)ww[0] * Jw[2]) + 2.0L * fabsl((long double)ww[1] * Jw[0]) +
                                                           2.0L * fabsl((long double)ww[2] * Jw[1])) / kjl);
                const double ref = ww[i] + ff;
                if (!isfinite(ref) || !isfinite(mag)) { continue; }
                /* rounding of (phi'(t+dt) - phi'(t)) / dt and the product terms, and the
                 * subnormal results of the products, divided by k_w J_g; the quotient
                 * u_ff / J_g below the normal range (J_g near the largest real) carries an
                 * absolute FZ_DENORM, which / k_w amplifies for gains below 1; a subnormal
                 * mean acceleration (dt near the largest real) an absolute FZ_DENORM, times J e */
                FZ_CHECK(fabsl((long double)w_d[i] - ref) <= 64 * FZ_EPS * mag + 1e3L * FZ_DENORM / (kj < 1 ? kj : 1) +
                                                           2 * FZ_DENORM / (long double)k_w +
                                                           2 * fabsl((long double)p->J[i] * (long double)p->e[i]) * FZ_DENORM / kj,
                         "w_d[%d] %.9g vs %.9g (mag %.3g; w %a a %a g %a kj %a dd %a d0 %a d1 %a dt %a)", i, (double)w_d[i], ref, mag,
                         ww[i], a, g[i], (double)kj, dd, (double)d0, (double)d1, (double)dt);
            }
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_eigen_req_t rq;
    gs_eigen_t p, p0, pt;
    fz_guard_t g;
    gs_status_t s;
    int i;
    const uint8_t mode = fz_u8(&f);
    memset(&rq, 0, sizeof rq);
    for (i = 0; i < 3; ++i) { rq.J[i] = arg_log(&f, 1e-4, 1e4); }
    if (mode & 1u) { rq.J[1] = rq.J[0]; }   /* axisymmetric, and (with bit 2) a sphere */
    if (mode & 2u) { rq.J[2] = rq.J[0]; }
    rq.u_max = arg_log(&f, 1e-6, 10.0);
    rq.du_max = arg_log(&f, 1e-6, 100.0);
    rq.frac = (mode & 4u) ? (gs_real_t)((1.0 + (double)fz_u8(&f)) / 256.0) : fz_real(&f);
    fz_quat(&f, rq.q_i);
    fz_quat(&f, rq.q_f);
    if ((mode & 0x18u) == 0x08u) { memcpy(rq.q_f, rq.q_i, sizeof rq.q_f); }   /* no slew */
    if ((mode & 0x18u) == 0x10u) {   /* a small slew from q_i about a fuzzed axis */
        const double ang = ldexp((double)fz_u16(&f) / 65536.0, -(int)(fz_u8(&f) % 48u));
        const gs_real_t ax[3] = {fz_real(&f), fz_real(&f), fz_real(&f)};
        gs_real_t r[4];
        const double n = fz_norm(ax, 3);
        if (n > 0 && isfinite(n)) {
            r[0] = (gs_real_t)cos(0.5 * ang);
            for (i = 0; i < 3; ++i) { r[1 + i] = (gs_real_t)((double)ax[i] / n * sin(0.5 * ang)); }
            (void)gs_quat_mul(rq.q_i, r, rq.q_f);
        }
    }
    rq.T = arg_log(&f, 1e-3, (double)GS_EIGEN_T_MAX);
    memset(&p, (int)fz_u8(&f), sizeof p);
    p0 = p;
    s = gs_eigen_design(&rq, &p);
    FZ_STATUS(s);
    FZ_CHECK(gs_eigen_design(0, &p0) == GS_ERR_NULL && gs_eigen_design(&rq, 0) == GS_ERR_NULL, "design NULL");
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&p, &p0, sizeof p) == 0, "design wrote the profile on error %d", (int)s);
        /* a profile never designed (unless the fuzzed bytes happen to be the magic) */
        while (fz_more(&f)) {
            const gs_real_t t = fz_real(&f);
            check_eval_at(&p, t, 0, &f);
            check_track_at(&p, t, 0, &f);
        }
        {
            gs_eigen_t z;
            gs_real_t x = 0;
            memset(&z, 0, sizeof z);
            FZ_CHECK(gs_eigen_profile(&z, 0, &x, 0, 0) == GS_ERR_NOT_INIT, "profile on a zeroed instance");
        }
        return 0;
    }
    check_design(&rq, &p);
    FZ_CHECK(gs_eigen_profile(0, 0, 0, 0, 0) == GS_ERR_NULL && gs_eigen_eval(0, 0, 0, 0, 0) == GS_ERR_NULL, "NULL profile");
    {
        gs_real_t J_g[3] = {1, 1, 1}, q_d[4], w_d[3];
        FZ_CHECK(gs_eigen_track_ref(&p, 0, 1, 0, 1, q_d, w_d) == GS_ERR_NULL &&
                 gs_eigen_track_ref(&p, J_g, 1, 0, 1, 0, w_d) == GS_ERR_NULL &&
                 gs_eigen_track_ref(&p, J_g, 1, 0, 1, q_d, 0) == GS_ERR_NULL &&
                 gs_eigen_track_ref(0, J_g, 1, 0, 1, q_d, w_d) == GS_ERR_NULL, "track_ref NULL");
    }
    check_grid(&p, rq.q_f, 16u + (uint32_t)(fz_u8(&f) % 48u));
    pt = p;
    while (fz_more(&f)) {
        const uint8_t op = fz_u8(&f);
        gs_real_t t;
        if (op & 1u) {
            /* a time inside the profile, or near one of its switching times */
            const double base[4] = {0.0, (double)p.t_r, (double)p.t_b, (double)p.T - (double)p.t_b};
            t = (gs_real_t)(base[(op >> 1) & 3u] + (double)p.T * (double)(int16_t)fz_u16(&f) / 32768.0 * ldexp(1.0, -(int)(fz_u8(&f) % 24u)));
        } else {
            t = fz_real(&f);
        }
        if ((op & 0xE0u) == 0xE0u) {
            /* a field changed after the design (the magic kept): any status, no UB */
            fz_guard(&g, &pt, sizeof pt);
            {
                gs_real_t *fields = (gs_real_t *)(void *)&pt;
                const size_t nf = offsetof(gs_eigen_t, iters) / sizeof(gs_real_t);
                fields[fz_u8(&f) % nf] = fz_real(&f);
            }
            check_eval_at(&pt, t, 0, &f);
            check_track_at(&pt, t, 0, &f);
        } else {
            fz_guard(&g, &p, sizeof p);
            check_eval_at(&p, t, 1, &f);
            check_track_at(&p, t, 1, &f);
            FZ_CHECK(fz_untouched(&g), "the profile changed");
        }
    }
    return 0;
}
