/* track.h: configuration check, the pure PD law and limits, and sequences of
 * gs_track_step with fuzzed measurements, references, periods and coast flags.
 * Invariants: a known status; outputs / state untouched on error; GS_OK outputs finite;
 * angle_err in [0, pi], w_err >= 0; gs_track_limit: |u_i - u_prev_i| <= du_max dt and
 * |u_i| <= u_max whenever |u_prev_i| <= u_max (rounding allowance 4 ulp); every step's
 * torque within u_max and within du_max dt of the previous step's torque; resets, and
 * gs_track_reset_integral clearing z and the anti-windup memory only (GS_ERR_NOT_INIT and
 * the instance untouched when it was never initialised). */
#include "fuzz_common.h"

#include "geoslew/track.h"

static void read_cfg(fz_t *f, gs_track_cfg_t *c)
{
    c->J[0] = fz_pos(f); c->J[1] = fz_pos(f); c->J[2] = fz_pos(f);
    c->k_w = fz_pos(f); c->k_q = fz_pos(f);
    c->u_max = fz_pos(f); c->du_max = fz_pos(f);
    c->coast_off = fz_pos(f); c->coast_on = fz_pos(f);
    if (fz_u8(f) & 1u) { c->coast_off = 0; c->coast_on = 0; }
}

static double ulp4(double x) { return 4.0 * FZ_EPS * fabs(x) + 2.0 * FZ_DENORM; }

static void check_limited(const gs_track_cfg_t *c, const gs_real_t u[3], const gs_real_t prev[3], gs_real_t dt)
{
    const double step = (double)c->du_max * (double)dt;
    int i;
    FZ_FINITE(u, 3);
    for (i = 0; i < 3; ++i) {
        const double d = fabs((double)u[i] - (double)prev[i]);
        FZ_CHECK(d <= step + ulp4(step) + ulp4(prev[i]) + ulp4(u[i]), "axis %d: |u - u_prev| = %.9g > du_max dt = %.9g", i, d, step);
        if (fabs((double)prev[i]) <= (double)c->u_max) {
            FZ_CHECK(fabs((double)u[i]) <= (double)c->u_max, "axis %d: |u| = %.9g > u_max = %.9g", i, (double)u[i], (double)c->u_max);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_track_cfg_t cfg;
    gs_track_t tr, tr0;
    gs_status_t s;
    fz_guard_t g;
    read_cfg(&f, &cfg);
    s = gs_track_check_cfg(&cfg);
    FZ_STATUS(s);
    memset(&tr, 0x33, sizeof tr);
    tr0 = tr;
    {
        const gs_status_t si = gs_track_init(&tr, &cfg);
        FZ_CHECK(si == s, "init %d vs check_cfg %d", (int)si, (int)s);
        if (si != GS_OK) { FZ_CHECK(memcmp(&tr, &tr0, sizeof tr) == 0, "init wrote on error"); }
    }
    {
        /* steps before a successful init */
        gs_track_t raw;
        gs_track_out_t o;
        const gs_real_t q[4] = {1, 0, 0, 0}, w[3] = {0, 0, 0};
        memset(&raw, 0, sizeof raw);
        s = gs_track_step(&raw, q, w, q, w, GS_R(0.1), 0, &o);
        FZ_CHECK(s == GS_ERR_NOT_INIT, "step before init: %d", (int)s);
    }
    while (fz_more(&f)) {
        const uint8_t op = fz_u8(&f) % 4u;
        gs_real_t q[4], w[3], qd[4], wd[3], u[3], up[3], dt, we, ae;
        int32_t lim = -77;
        fz_quat(&f, q);
        fz_quat(&f, qd);
        fz_reals(&f, w, 3);
        fz_reals(&f, wd, 3);
        if (fz_u8(&f) & 1u) { int i; for (i = 0; i < 3; ++i) { w[i] = (gs_real_t)ldexp((double)(int8_t)fz_u8(&f), -6); wd[i] = (gs_real_t)ldexp((double)(int8_t)fz_u8(&f), -7); } }
        dt = fz_real(&f);
        fz_reals(&f, u, 3);
        fz_reals(&f, up, 3);
        we = fz_real(&f); ae = fz_real(&f);
        switch (op) {
        case 0: {
            const gs_real_t we0 = we, ae0 = ae;
            fz_guard(&g, u, sizeof u);
            s = gs_track_pd(&cfg, q, w, qd, wd, u, &we, &ae);
            FZ_STATUS(s);
            if (s == GS_OK) {
                FZ_FINITE(u, 3);
                FZ_CHECK(fz_finite(we) && we >= 0, "w_err %g", (double)we);
                FZ_CHECK(fz_finite(ae) && ae >= 0 && (double)ae <= M_PI * (1 + 4 * FZ_EPS), "angle_err %g", (double)ae);
            } else {
                FZ_UNTOUCHED(&g, s);
                FZ_CHECK(memcmp(&we, &we0, sizeof we) == 0 && memcmp(&ae, &ae0, sizeof ae) == 0, "pd wrote errors on error");
            }
            break;
        }
        case 1: {
            gs_real_t r[3];
            memcpy(r, u, sizeof r);
            fz_guard(&g, r, sizeof r);
            if (gs_track_check_cfg(&cfg) != GS_OK) { break; }   /* the pure limit takes a checked cfg */
            s = gs_track_limit(&cfg, u, up, dt, r, &lim);
            FZ_STATUS(s);
            if (s == GS_OK) {
                check_limited(&cfg, r, up, dt);
                FZ_CHECK(lim >= 0 && lim <= 7, "limited mask %d", (int)lim);
            } else {
                FZ_UNTOUCHED(&g, s);
                FZ_CHECK(lim == -77, "limited written on error");
            }
            break;
        }
        case 2: {
            gs_track_t before = tr;
            const uint8_t how = fz_u8(&f);
            if (how & 2u) {
                /* gs_track_reset_integral: z = 0 and the anti-windup memory cleared, the rest kept */
                s = gs_track_reset_integral(&tr);
                FZ_STATUS(s);
                FZ_CHECK(gs_track_reset_integral(0) == GS_ERR_NULL, "reset_integral NULL");
                if (s != GS_OK) {
                    FZ_CHECK(s == GS_ERR_NOT_INIT && memcmp(&before, &tr, sizeof tr) == 0, "reset_integral %d changed the state", (int)s);
                } else {
                    FZ_CHECK(tr.z[0] == 0 && tr.z[1] == 0 && tr.z[2] == 0 && tr.limited_prev == 0, "integrator not cleared");
                    memset(before.z, 0, sizeof before.z);
                    before.limited_prev = tr.limited_prev;
                    FZ_CHECK(memcmp(&before, &tr, sizeof tr) == 0, "reset_integral changed more than the integrator");
                }
                break;
            }
            s = gs_track_reset(&tr, (how & 1u) ? up : 0);
            FZ_STATUS(s);
            if (s != GS_OK) { FZ_CHECK(memcmp(&before, &tr, sizeof tr) == 0 || s == GS_ERR_NOT_INIT, "reset changed state on error %d", (int)s); }
            break;
        }
        default: {
            gs_track_t before = tr;
            gs_track_out_t o, o0;
            memset(&o, 0x44, sizeof o);
            o0 = o;
            if (fz_u8(&f) & 1u) { dt = (gs_real_t)((double)(1 + fz_u8(&f)) * 0.01); }
            s = gs_track_step(&tr, q, w, qd, wd, dt, (int32_t)(fz_u8(&f) & 1u), &o);
            FZ_STATUS(s);
            if (s != GS_OK) {
                FZ_CHECK(memcmp(&before, &tr, sizeof tr) == 0, "step changed the state on error %d", (int)s);
                FZ_CHECK(memcmp(&o, &o0, sizeof o) == 0, "step wrote *out on error %d", (int)s);
                break;
            }
            FZ_FINITE(o.u, 3);
            FZ_FINITE(o.u_pd, 3);
            FZ_CHECK(fz_finite(o.w_err) && o.w_err >= 0, "w_err %g", (double)o.w_err);
            FZ_CHECK(fz_finite(o.angle_err) && o.angle_err >= 0 && (double)o.angle_err <= M_PI * (1 + 4 * FZ_EPS), "angle_err %g", (double)o.angle_err);
            FZ_CHECK(o.limited >= 0 && o.limited <= 7 && (o.coasting == 0 || o.coasting == 1), "flags");
            check_limited(&tr.cfg, o.u, before.u_prev, dt);
            FZ_CHECK(memcmp(tr.u_prev, o.u, sizeof o.u) == 0, "u_prev is not the command");
            break;
        }
        }
    }
    return 0;
}
