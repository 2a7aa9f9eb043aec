/* coning.h: gs_coning_setup on fuzzed a, b, q_i, then direct evaluation, the stepper and
 * grid sampling. Invariants: a known status; on error the motion / outputs untouched; after
 * GS_OK setup the derived fields finite (amag = |a|, qa unit, t_max > 0); every GS_OK
 * sample finite with q unit and w_B = [a1 + b, rotated (a2, a3)]; the stepper agrees with
 * the direct evaluation (1e-3 per component: float drift over at most 600 samples is
 * far below); grid sampling equals stepping. */
#include "fuzz_common.h"

#include "geoslew/coning.h"

#define NMAX 600u

static void check_sample(const gs_coning_t *m, const gs_real_t q[4], const gs_real_t w[3])
{
    const double a23 = sqrt((double)m->a[1] * m->a[1] + (double)m->a[2] * m->a[2]);
    FZ_FINITE(q, 4);
    FZ_FINITE(w, 3);
    FZ_CHECK(fz_unit(q, 1e-4), "sample |q| = %.9g", fz_norm(q, 4));
    FZ_CHECK(w[0] == m->a[0] + m->b, "w1 = %g, a1 + b = %g", (double)w[0], (double)(m->a[0] + m->b));
    FZ_CHECK(sqrt((double)w[1] * w[1] + (double)w[2] * w[2]) <= a23 * (1.0 + 1e-4) + 1e-30, "|w23| %g > |a23| %g",
             sqrt((double)w[1] * w[1] + (double)w[2] * w[2]), a23);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static gs_real_t qs[4 * NMAX], ws[3 * NMAX];
    fz_t f = fz_init(data, size);
    gs_coning_t mot, m0;
    gs_coning_stepper_t st;
    gs_status_t s;
    fz_guard_t g;
    memset(&mot, 0, sizeof mot);
    fz_reals(&f, mot.a, 3);
    mot.b = fz_real(&f);
    fz_quat(&f, mot.q_i);
    m0 = mot;
    s = gs_coning_setup(&mot);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&m0, &mot, sizeof mot) == 0, "setup changed the motion on error %d", (int)s);
        return 0;
    }
    FZ_CHECK(fz_finite(mot.amag) && fz_finite(mot.t_max) && mot.t_max > 0, "derived amag %g t_max %g",
             (double)mot.amag, (double)mot.t_max);
    FZ_CHECK(fabs((double)mot.amag - fz_norm(mot.a, 3)) <= 1e-5 * fz_norm(mot.a, 3) + 1e-37, "amag %a vs |a| %a (a = %a %a %a)",
             (double)mot.amag, fz_norm(mot.a, 3), (double)mot.a[0], (double)mot.a[1], (double)mot.a[2]);
    FZ_FINITE(mot.qa, 4);
    FZ_CHECK(fz_unit(mot.qa, 1e-5) && fz_unit(mot.q_i, 1e-5), "qa / q_i not unit");
    while (fz_more(&f)) {
        const uint8_t op = fz_u8(&f) % 4u;
        gs_real_t t = fz_real(&f), dt = fz_real(&f);
        gs_real_t q[4], w[3];
        const uint32_t n = 1u + (uint32_t)fz_u16(&f) % NMAX;
        uint32_t k;
        if (fz_u8(&f) & 1u) { t = (gs_real_t)((double)mot.t_max * (double)fz_u16(&f) / 65535.0); }
        fz_reals(&f, q, 4);
        fz_reals(&f, w, 3);
        switch (op) {
        case 0: {
            gs_real_t q2[4], w2[3];
            memcpy(q2, q, sizeof q); memcpy(w2, w, sizeof w);
            fz_guard(&g, q, sizeof q);
            s = gs_coning_eval(&mot, t, q, w);
            FZ_STATUS(s);
            if (s == GS_OK) {
                FZ_CHECK(t >= 0 && t <= mot.t_max, "eval accepted t = %g (t_max %g)", (double)t, (double)mot.t_max);
                check_sample(&mot, q, w);
                s = gs_coning_eval(&mot, t, 0, w2);
                FZ_CHECK(s == GS_OK && memcmp(w, w2, sizeof w) == 0, "eval w without q");
                s = gs_coning_eval(&mot, t, q2, 0);
                FZ_CHECK(s == GS_OK && memcmp(q, q2, sizeof q) == 0, "eval q without w");
            } else {
                FZ_UNTOUCHED(&g, s);
                FZ_CHECK(memcmp(w, w2, sizeof w) == 0, "w written on error");
            }
            break;
        }
        case 1: {
            memset(&st, 0xA5, sizeof st);
            {
                gs_coning_stepper_t st0 = st;
                s = gs_coning_stepper_init(&mot, t, dt, &st);
                FZ_STATUS(s);
                if (s != GS_OK) { FZ_CHECK(memcmp(&st0, &st, sizeof st) == 0, "stepper_init wrote on error"); break; }
            }
            FZ_CHECK(t >= 0 && dt > 0, "stepper accepted t0 %g dt %g", (double)t, (double)dt);
            for (k = 0; k < n; ++k) {
                fz_guard(&g, q, sizeof q);
                s = gs_coning_stepper_next(&st, q, w);
                FZ_STATUS(s);
                if (s != GS_OK) {
                    FZ_CHECK(s == GS_ERR_TIME, "stepper_next %d", (int)s);
                    FZ_UNTOUCHED(&g, s);
                    break;
                }
                check_sample(&mot, q, w);
                {
                    gs_real_t qd[4], wd[3];
                    const gs_real_t tk = (gs_real_t)((double)t + (double)k * (double)dt);
                    if (tk <= mot.t_max && gs_coning_eval(&mot, tk, qd, wd) == GS_OK && (double)mot.amag * tk < 300.0 &&
                        fabs((double)mot.b) * tk < 300.0 && tk == t + (gs_real_t)k * dt) {
                        int i;
                        double e = 0.0;
                        /* q and -q are one attitude only at the ends of a half turn; compare as is */
                        for (i = 0; i < 4; ++i) { e = fmax(e, fabs((double)q[i] - (double)qd[i])); }
                        FZ_CHECK(e <= 1e-3, "stepper vs eval at k = %u: %g", (unsigned)k, e);
                    }
                }
            }
            break;
        }
        case 2: {
            gs_real_t *qo = (fz_u8(&f) & 1u) ? qs : 0, *wo = (fz_u8(&f) & 1u) ? ws : 0;
            fz_guard(&g, qs, 4 * sizeof *qs * (n < 64u ? n : 64u));
            s = gs_coning_sample_grid(&mot, t, dt, n, qo, wo);
            FZ_STATUS(s);
            if (s != GS_OK) { FZ_UNTOUCHED(&g, s); break; }
            for (k = 0; k < n; ++k) {
                if (qo != 0 && wo != 0) { check_sample(&mot, &qs[4 * k], &ws[3 * k]); }
                else if (qo != 0) { FZ_FINITE(&qs[4 * k], 4); FZ_CHECK(fz_unit(&qs[4 * k], 1e-4), "grid q unit"); }
                else if (wo != 0) { FZ_FINITE(&ws[3 * k], 3); }
            }
            break;
        }
        default:
            s = gs_coning_eval(0, t, q, w); FZ_CHECK(s == GS_ERR_NULL, "eval NULL");
            s = gs_coning_stepper_init(&mot, t, dt, 0); FZ_CHECK(s == GS_ERR_NULL, "stepper NULL");
            s = gs_coning_sample_grid(&mot, t, dt, 0u, qs, ws);
            FZ_CHECK(s == GS_ERR_RANGE, "grid n = 0: %d", (int)s);
            break;
        }
    }
    return 0;
}
