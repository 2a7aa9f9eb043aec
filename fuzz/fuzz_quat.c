/* quat.h: every function on fuzzed arguments (unit, near-unit, raw, NaN/Inf). Invariants:
 * a known status; on error every output byte untouched; on GS_OK outputs finite and in
 * range (unit quaternions from normalize/exp/error/from_cone_clock, an orthonormal DCM, a
 * rotation that keeps |v|, q_e0 >= 0, angle in [0, pi], |log| = theta + 2 pi n); outputs
 * that alias an input give the same result as separate buffers. */
#include "fuzz_common.h"

#include "geoslew/quat.h"

#define UNIT_TOL (64.0 * FZ_EPS)

static void fill(fz_t *f, gs_real_t *o, size_t n)
{
    /* the output buffer's previous contents: anything, to see that errors leave it alone */
    size_t i;
    for (i = 0; i < n; ++i) { o[i] = fz_real(f); }
}

static int in_unit(const gs_real_t q[4]) { return fz_all_finite(q, 4) && fz_unit(q, (double)GS_QUAT_NORM_TOL); }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    do {
        const uint8_t op = fz_u8(&f) % 11u;
        gs_real_t p[4], q[4], v[3], out[9], alias[9];
        gs_real_t cone, clock, angle;
        int32_t branch;
        fz_guard_t g;
        gs_status_t st, st2;
        int i;
        fz_quat(&f, p);
        fz_quat(&f, q);
        fz_reals(&f, v, 3);
        fill(&f, out, 9);
        fz_guard(&g, out, sizeof out);
        switch (op) {
        case 0:
            st = gs_quat_mul(p, q, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                FZ_FINITE(out, 4);
                memcpy(alias, p, sizeof p);
                st2 = gs_quat_mul(alias, q, alias);
                FZ_CHECK(st2 == GS_OK && memcmp(alias, out, 4 * sizeof *out) == 0, "gs_quat_mul out = p alias");
                memcpy(alias, q, sizeof q);
                st2 = gs_quat_mul(p, alias, alias);
                FZ_CHECK(st2 == GS_OK && memcmp(alias, out, 4 * sizeof *out) == 0, "gs_quat_mul out = q alias");
                if (in_unit(p) && in_unit(q)) { FZ_CHECK(fz_unit(out, 3.0 * (double)GS_QUAT_NORM_TOL), "mul of units not unit"); }
            }
            if (fz_all_finite(p, 4) && fz_all_finite(q, 4) && fz_norm(p, 4) < 1e10 && fz_norm(q, 4) < 1e10) {
                FZ_CHECK(st == GS_OK, "gs_quat_mul of moderate finite input: %d", (int)st);
            }
            break;
        case 1:
            st = gs_quat_conj(p, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                FZ_FINITE(out, 4);
                FZ_CHECK(out[0] == p[0] && out[1] == -p[1] && out[2] == -p[2] && out[3] == -p[3], "conj");
            }
            break;
        case 2:
            st = gs_quat_normalize(p, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                FZ_FINITE(out, 4);
                FZ_CHECK(fz_unit(out, UNIT_TOL), "normalize: |out| = %.17g", fz_norm(out, 4));
                memcpy(alias, p, sizeof p);
                st2 = gs_quat_normalize(alias, alias);
                FZ_CHECK(st2 == GS_OK && memcmp(alias, out, 4 * sizeof *out) == 0, "normalize alias");
            } else if (fz_all_finite(p, 4)) {
                FZ_CHECK(st == GS_ERR_ZERO_NORM, "normalize finite input: %d", (int)st);
            }
            break;
        case 3:
            st = gs_quat_exp(v, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                FZ_FINITE(out, 4);
                FZ_CHECK(fz_unit(out, UNIT_TOL), "exp: |out| = %.17g", fz_norm(out, 4));
                FZ_CHECK(fz_norm(v, 3) <= (double)GS_PHASE_MAX * (1.0 + 4.0 * FZ_EPS), "exp accepted |v| = %g", fz_norm(v, 3));
            }
            break;
        case 4:
            branch = (fz_u8(&f) & 1u) ? fz_i32(&f) : (int32_t)(int8_t)fz_u8(&f);
            st = gs_quat_log(p, branch, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                const double n = fz_norm(out, 3);
                FZ_FINITE(out, 3);
                FZ_CHECK(branch <= GS_LOG_BRANCH_MAX && branch >= -GS_LOG_BRANCH_MAX, "log branch %d accepted", (int)branch);
                FZ_CHECK(in_unit(p), "log accepted a non-unit q");
                /* |u| = |theta + 2 pi n|, theta in [0, 2 pi] */
                FZ_CHECK(n <= 2.0 * M_PI * (fabs((double)branch) + 1.0) * (1.0 + 1e-5) + 1e-5, "|log| = %g on branch %d", n, (int)branch);
            }
            break;
        case 5:
            st = gs_quat_rotate(p, v, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                /* both norms on one scale: no overflow near the top of the range */
                gs_real_t vs[3], os[3];
                double m = 0.0, vn, on;
                for (i = 0; i < 3; ++i) { m = fmax(m, fmax(fabs((double)v[i]), fabs((double)out[i]))); }
                if (!(m > 0.0)) { m = 1.0; }
                for (i = 0; i < 3; ++i) { vs[i] = (gs_real_t)((double)v[i] / m); os[i] = (gs_real_t)((double)out[i] / m); }
                vn = fz_norm(vs, 3); on = fz_norm(os, 3);
                FZ_FINITE(out, 3);
                FZ_CHECK(in_unit(p), "rotate accepted a non-unit q");
                FZ_CHECK(fabs(on - vn) <= 1e-5 * vn + 1e-30 / m, "rotate |v| %.9g -> %.9g (scale %g)", vn, on, m);
                memcpy(alias, v, sizeof v);
                st2 = gs_quat_rotate(p, alias, alias);
                FZ_CHECK(st2 == GS_OK && memcmp(alias, out, 3 * sizeof *out) == 0, "rotate alias");
            }
            break;
        case 6:
            st = gs_quat_to_dcm(p, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                int r, c;
                FZ_FINITE(out, 9);
                FZ_CHECK(in_unit(p), "dcm accepted a non-unit q");
                for (r = 0; r < 3; ++r) {
                    for (c = 0; c < 3; ++c) {
                        double d = 0.0;
                        for (i = 0; i < 3; ++i) { d += (double)out[3 * r + i] * (double)out[3 * c + i]; }
                        FZ_CHECK(fabs(d - (r == c ? 1.0 : 0.0)) <= 1e-5, "dcm not orthonormal (%d,%d) %g", r, c, d);
                    }
                }
            }
            break;
        case 7:
            st = gs_quat_error(p, q, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                FZ_FINITE(out, 4);
                FZ_CHECK(in_unit(p) && in_unit(q), "error accepted a non-unit input");
                FZ_CHECK(out[0] >= 0, "q_e0 = %g < 0", (double)out[0]);
                FZ_CHECK(fz_unit(out, 1e-5), "q_e not unit: %.9g", fz_norm(out, 4));
                memcpy(alias, q, sizeof q);
                st2 = gs_quat_error(p, alias, alias);
                FZ_CHECK(st2 == GS_OK && memcmp(alias, out, 4 * sizeof *out) == 0, "error alias q");
                memcpy(alias, p, sizeof p);
                st2 = gs_quat_error(alias, q, alias);
                FZ_CHECK(st2 == GS_OK && memcmp(alias, out, 4 * sizeof *out) == 0, "error alias q_d");
            }
            break;
        case 8:
            angle = fz_real(&f);
            {
                const gs_real_t a0 = angle;
                st = gs_quat_angle(p, q, &angle);
                FZ_STATUS(st);
                if (st == GS_OK) {
                    FZ_CHECK(fz_finite(angle) && angle >= 0 && (double)angle <= M_PI * (1.0 + 4.0 * FZ_EPS), "angle %g", (double)angle);
                } else {
                    FZ_CHECK(memcmp(&a0, &angle, sizeof angle) == 0, "angle written on error");
                }
            }
            break;
        case 9:
            cone = fz_real(&f);
            clock = fz_real(&f);
            st = gs_quat_from_cone_clock(cone, clock, out);
            FZ_STATUS(st);
            if (st == GS_OK) {
                FZ_FINITE(out, 4);
                FZ_CHECK(fz_unit(out, 1e-5), "cone/clock quaternion not unit %.9g", fz_norm(out, 4));
                FZ_CHECK(cone >= 0 && (double)cone <= M_PI * (1 + 4 * FZ_EPS) && fabs((double)clock) <= 2 * M_PI * (1 + 4 * FZ_EPS), "range accepted");
            }
            break;
        default:
            /* NULL arguments */
            st = gs_quat_mul(0, q, out); FZ_CHECK(st == GS_ERR_NULL, "mul NULL");
            st = gs_quat_rotate(p, 0, out); FZ_CHECK(st == GS_ERR_NULL, "rotate NULL");
            st = gs_quat_angle(p, q, 0); FZ_CHECK(st == GS_ERR_NULL, "angle NULL");
            st = gs_quat_log(p, 0, 0); FZ_CHECK(st == GS_ERR_NULL, "log NULL");
            st = gs_quat_from_cone_clock(0, 0, 0); FZ_CHECK(st == GS_ERR_NULL, "cone NULL");
            break;
        }
        if (st != GS_OK) { FZ_UNTOUCHED(&g, st); }
        (void)i;
    } while (fz_more(&f));
    return 0;
}
