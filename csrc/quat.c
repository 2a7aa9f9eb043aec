#include "geoslew/quat.h"
#include "quat_inline.h"

gs_status_t gs_quat_mul(const gs_real_t p[4], const gs_real_t q[4], gs_real_t out[4])
{
    gs_real_t r[4];
    if (p == 0 || q == 0 || out == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(p, 4u) || !gs_all_finite(q, 4u)) { return GS_ERR_NONFINITE; }
    gsq_mul(p, q, r);
    return gsq_put_finite(r, out, 4u);   /* GS_ERR_NONFINITE on overflow */
}

gs_status_t gs_quat_conj(const gs_real_t q[4], gs_real_t out[4])
{
    gs_real_t r[4];
    if (q == 0 || out == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(q, 4u)) { return GS_ERR_NONFINITE; }
    gsq_conj(q, r);
    return gsq_put_finite(r, out, 4u);
}

gs_status_t gs_quat_normalize(const gs_real_t q[4], gs_real_t out[4])
{
    gs_real_t m, n, s[4], k;
    uint32_t i;
    if (q == 0 || out == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(q, 4u)) { return GS_ERR_NONFINITE; }
    /* scale by the largest magnitude first so neither huge nor tiny inputs over/underflow */
    m = GS_R(0.0);
    for (i = 0u; i < 4u; ++i) { m = gs_max(m, gs_fabs(q[i])); }
    if (!(m > GS_R(0.0))) { return GS_ERR_ZERO_NORM; }
    for (i = 0u; i < 4u; ++i) { s[i] = q[i] / m; }
    n = gs_sqrt(gsq_dot4(s, s));   /* in [1, 2]: the largest |s_i| is 1 */
    k = GS_R(1.0) / n;
    for (i = 0u; i < 4u; ++i) { s[i] *= k; }
    return gsq_put_finite(s, out, 4u);
}

gs_status_t gs_quat_exp(const gs_real_t v[3], gs_real_t out[4])
{
    gs_real_t r[4];
    if (v == 0 || out == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(v, 3u)) { return GS_ERR_NONFINITE; }
    if (!(gsv_norm(v) <= GS_PHASE_MAX)) { return GS_ERR_RANGE; }
    gsq_exp(v, r);
    return gsq_put_finite(r, out, 4u);
}

gs_status_t gs_quat_log(const gs_real_t q[4], int32_t branch, gs_real_t out[3])
{
    gs_real_t u[4], e[3], r[3], m, nv, ne, theta;
    gs_status_t st;
    if (q == 0 || out == 0) { return GS_ERR_NULL; }
    st = gsq_check_unit(q, u);
    if (st != GS_OK) { return st; }
    if (branch > GS_LOG_BRANCH_MAX || branch < -GS_LOG_BRANCH_MAX) { return GS_ERR_RANGE; }
    /* |q_v| and its direction scaled by the largest component, so that a tiny vector part
     * (squares underflowing) keeps its axis instead of collapsing onto body x */
    m = gs_max(gs_fabs(u[1]), gs_max(gs_fabs(u[2]), gs_fabs(u[3])));
    nv = GS_R(0.0);
    e[0] = GS_R(1.0); e[1] = GS_R(0.0); e[2] = GS_R(0.0);
    if (m > GS_R(0.0)) {
        e[0] = u[1] / m; e[1] = u[2] / m; e[2] = u[3] / m;
        ne = gs_sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        nv = m * ne;
        e[0] /= ne; e[1] /= ne; e[2] /= ne;
    }
    theta = GS_R(2.0) * gs_atan2(nv, u[0]) + GS_TWO_PI * (gs_real_t)branch;
    if (m > GS_R(0.0)) {
        r[0] = theta * e[0]; r[1] = theta * e[1]; r[2] = theta * e[2];
    } else {
        r[0] = theta; r[1] = GS_R(0.0); r[2] = GS_R(0.0);
    }
    return gsq_put_finite(r, out, 3u);   /* |r| <= 2 pi (1 + GS_LOG_BRANCH_MAX) */
}

gs_status_t gs_quat_rotate(const gs_real_t q[4], const gs_real_t v[3], gs_real_t out[3])
{
    gs_real_t u[4], r[3];
    gs_status_t st;
    if (q == 0 || v == 0 || out == 0) { return GS_ERR_NULL; }
    st = gsq_check_unit(q, u);
    if (st != GS_OK) { return st; }
    if (!gs_all_finite(v, 3u)) { return GS_ERR_NONFINITE; }
    gsq_rotate(u, v, r);
    return gsq_put_finite(r, out, 3u);   /* GS_ERR_NONFINITE on overflow */
}

gs_status_t gs_quat_to_dcm(const gs_real_t q[4], gs_real_t dcm[9])
{
    gs_real_t u[4], d[9];
    gs_real_t w, x, y, z;
    gs_status_t st;
    if (q == 0 || dcm == 0) { return GS_ERR_NULL; }
    st = gsq_check_unit(q, u);
    if (st != GS_OK) { return st; }
    w = u[0]; x = u[1]; y = u[2]; z = u[3];
    d[0] = GS_R(1.0) - GS_R(2.0) * (y * y + z * z);
    d[1] = GS_R(2.0) * (x * y - w * z);
    d[2] = GS_R(2.0) * (x * z + w * y);
    d[3] = GS_R(2.0) * (x * y + w * z);
    d[4] = GS_R(1.0) - GS_R(2.0) * (x * x + z * z);
    d[5] = GS_R(2.0) * (y * z - w * x);
    d[6] = GS_R(2.0) * (x * z - w * y);
    d[7] = GS_R(2.0) * (y * z + w * x);
    d[8] = GS_R(1.0) - GS_R(2.0) * (x * x + y * y);
    return gsq_put_finite(d, dcm, 9u);
}

gs_status_t gs_quat_error(const gs_real_t q_d[4], const gs_real_t q[4], gs_real_t q_e[4])
{
    gs_real_t a[4], b[4], r[4];
    gs_status_t st;
    if (q_d == 0 || q == 0 || q_e == 0) { return GS_ERR_NULL; }
    st = gsq_check_unit(q_d, a);
    if (st != GS_OK) { return st; }
    st = gsq_check_unit(q, b);
    if (st != GS_OK) { return st; }
    gsq_conj(a, a);
    gsq_mul(a, b, r);
    if (r[0] < GS_R(0.0)) { r[0] = -r[0]; r[1] = -r[1]; r[2] = -r[2]; r[3] = -r[3]; }
    return gsq_put_finite(r, q_e, 4u);
}

gs_status_t gs_quat_angle(const gs_real_t p[4], const gs_real_t q[4], gs_real_t *angle)
{
    gs_real_t e[4], a;
    gs_status_t st;
    if (p == 0 || q == 0 || angle == 0) { return GS_ERR_NULL; }
    st = gs_quat_error(p, q, e);
    if (st != GS_OK) { return st; }
    /* atan2 form keeps full precision for small angles, unlike acos(|p.q|); e[0] >= 0, so
     * the angle lies in [0, pi] */
    a = GS_R(2.0) * gs_atan2(gs_sqrt(e[1] * e[1] + e[2] * e[2] + e[3] * e[3]), e[0]);
    return gsq_put_finite(&a, angle, 1u);
}

gs_status_t gs_quat_from_cone_clock(gs_real_t cone, gs_real_t clock, gs_real_t out[4])
{
    gs_real_t sh, ch, sk, ck, r[4];
    if (out == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(cone) || !gs_isfinite(clock)) { return GS_ERR_NONFINITE; }
    if (cone < GS_R(0.0) || cone > GS_PI || gs_fabs(clock) > GS_TWO_PI) { return GS_ERR_RANGE; }
    gs_sincos(GS_R(0.5) * cone, &sh, &ch);
    gs_sincos(clock, &sk, &ck);
    r[0] = ch;
    r[1] = GS_R(0.0);
    r[2] = -sh * sk;
    r[3] = sh * ck;
    return gsq_put_finite(r, out, 4u);
}
