/* Harness-side compiled twin of pyharness/plant.py's right-hand side, disturbance torques
 * and RK4 (NOT flight code: csrc/ is the flight library). Double precision, the same
 * expressions in the same order as the Python model, which stays the reference it is
 * checked against (tests/test_plant_compiled.py).
 *
 * Constants c[] (see pyharness/csim/__init__.py for the packing):
 *   0..8 J (row-major), 9..17 J^-1, 18 mu, 19 j2_coef, 20 gravity_gradient, 21 magnetic,
 *   22 drag, 23 ideal_sail, 24 mass, 25 drag_coefficient, 26..28 cop, 29..31 residual dipole,
 *   32..34 sail normal, 35 earth rotation rate, 36 number of faces (<= 16),
 *   37.. faces (nx, ny, nz, area, cx, cy, cz) each.
 * Held h[]: 0..2 field_I, 3 density, 4..6 sun_to_sc_I, 7 srp_pressure, 8..10 motor tau,
 *   11..13 actuator torque, 14..16 dipole, 17 dipole present (0/1).
 * State y[17]: q(4), w(3), h_w(3), r(3), v(3), accumulated |N_c| integral.
 */
#include <math.h>

#define NF_MAX 16

typedef struct { double x, y, z; } v3;

static v3 mk(double x, double y, double z) { v3 r; r.x = x; r.y = y; r.z = z; return r; }
static v3 cross(v3 a, v3 b)
{
    return mk(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

static void dcm(const double *y, double m[9])
{
    const double q0 = y[0], q1 = y[1], q2 = y[2], q3 = y[3];
    const double s = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
    m[0] = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * s; m[1] = 2.0 * (q1 * q2 - q0 * q3) * s; m[2] = 2.0 * (q1 * q3 + q0 * q2) * s;
    m[3] = 2.0 * (q1 * q2 + q0 * q3) * s; m[4] = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * s; m[5] = 2.0 * (q2 * q3 - q0 * q1) * s;
    m[6] = 2.0 * (q1 * q3 - q0 * q2) * s; m[7] = 2.0 * (q2 * q3 + q0 * q1) * s; m[8] = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * s;
}

static v3 to_body(const double m[9], double x, double y, double z)
{
    return mk(m[0] * x + m[3] * y + m[6] * z, m[1] * x + m[4] * y + m[7] * z, m[2] * x + m[5] * y + m[8] * z);
}

static void flux(v3 d, double pressure, const double *c, v3 *force, v3 *torque)
{
    const int nf = (int)c[36];
    const double *f = c + 37;
    double wsum = 0.0, cx = 0.0, cy = 0.0, cz = 0.0, k;
    v3 cop = mk(c[26], c[27], c[28]), t1, t2;
    int i;
    for (i = 0; i < nf && i < NF_MAX; ++i, f += 7) {
        double cc = -(f[0] * d.x + f[1] * d.y + f[2] * d.z);
        if (cc > 0.0) {
            double w = f[3] * cc;
            wsum += w; cx += w * f[4]; cy += w * f[5]; cz += w * f[6];
        }
    }
    k = pressure * wsum;
    *force = mk(k * d.x, k * d.y, k * d.z);
    t1 = cross(cop, *force);
    t2 = cross(mk(pressure * cx, pressure * cy, pressure * cz), d);
    *torque = mk(t1.x + t2.x, t1.y + t2.y, t1.z + t2.z);
}

/* out[0..17]: gg, mag, drag, srp, mtq, force (body); returns nonzero when a force is present */
static int disturbances(const double *y, const double m[9], const double *c, const double *h, v3 out[6])
{
    const double x = y[10], yy = y[11], z = y[12];
    const v3 zero = mk(0.0, 0.0, 0.0);
    int have_force = 0, i;
    for (i = 0; i < 6; ++i) { out[i] = zero; }
    if (c[20] != 0.0) {
        v3 rb = to_body(m, x, yy, z), jr;
        const double *j = c;
        double r2, k;
        jr = mk(j[0] * rb.x + j[1] * rb.y + j[2] * rb.z, j[3] * rb.x + j[4] * rb.y + j[5] * rb.z,
                j[6] * rb.x + j[7] * rb.y + j[8] * rb.z);
        r2 = x * x + yy * yy + z * z;
        k = 3.0 * c[18] / (r2 * r2 * sqrt(r2));
        jr = cross(rb, jr);
        out[0] = mk(k * jr.x, k * jr.y, k * jr.z);
    }
    if (c[21] != 0.0 || h[17] != 0.0) {
        v3 bb = to_body(m, h[0], h[1], h[2]);
        if (c[21] != 0.0) { out[1] = cross(mk(c[29], c[30], c[31]), bb); }
        if (h[17] != 0.0) { out[4] = cross(mk(h[14], h[15], h[16]), bb); }
    }
    if (c[22] != 0.0) {
        const double we = c[35];
        v3 vb = to_body(m, y[13] + we * yy, y[14] - we * x, y[15]);
        double speed = sqrt(vb.x * vb.x + vb.y * vb.y + vb.z * vb.z);
        if (speed > 0.0) {
            double inv = -1.0 / speed;
            flux(mk(vb.x * inv, vb.y * inv, vb.z * inv), 0.5 * h[3] * speed * speed * c[25], c, &out[5], &out[2]);
            have_force = 1;
        }
    }
    if (h[7] != 0.0) {
        v3 db = to_body(m, h[4], h[5], h[6]), f;
        if (c[23] != 0.0) {
            double ci = db.x * c[32] + db.y * c[33] + db.z * c[34];
            double k = h[7] * ci * fabs(ci);
            f = mk(k * c[32], k * c[33], k * c[34]);
            out[3] = cross(mk(c[26], c[27], c[28]), f);
        } else {
            flux(db, h[7], c, &f, &out[3]);
        }
        out[5] = mk(out[5].x + f.x, out[5].y + f.y, out[5].z + f.z);
        have_force = 1;
    }
    return have_force;
}

static void rhs(const double *c, const double *h, int attitude_dependent, const double *y, double *dy)
{
    const double q0 = y[0], q1 = y[1], q2 = y[2], q3 = y[3], w1 = y[4], w2 = y[5], w3 = y[6];
    const double h1 = y[7], h2 = y[8], h3 = y[9], x = y[10], yy = y[11], z = y[12];
    const double *j = c, *ji = c + 9;
    const double tau1 = h[8], tau2 = h[9], tau3 = h[10];
    double m[9];
    v3 d[6];
    int have_force = 0, i;
    double nw1, nw2, nw3, nc1, nc2, nc3, l1, l2, l3, t1, t2, t3, r2, r, g, ax, ay, az;
    if (attitude_dependent) {
        dcm(y, m);
        have_force = disturbances(y, m, c, h, d);
    } else {
        for (i = 0; i < 6; ++i) { d[i] = mk(0.0, 0.0, 0.0); }
    }
    nw1 = -tau1 - (w2 * h3 - w3 * h2);
    nw2 = -tau2 - (w3 * h1 - w1 * h3);
    nw3 = -tau3 - (w1 * h2 - w2 * h1);
    nc1 = nw1 + d[4].x + h[11];
    nc2 = nw2 + d[4].y + h[12];
    nc3 = nw3 + d[4].z + h[13];
    l1 = j[0] * w1 + j[1] * w2 + j[2] * w3;
    l2 = j[3] * w1 + j[4] * w2 + j[5] * w3;
    l3 = j[6] * w1 + j[7] * w2 + j[8] * w3;
    t1 = -(w2 * l3 - w3 * l2) + nc1 + d[0].x + d[1].x + d[2].x + d[3].x;
    t2 = -(w3 * l1 - w1 * l3) + nc2 + d[0].y + d[1].y + d[2].y + d[3].y;
    t3 = -(w1 * l2 - w2 * l1) + nc3 + d[0].z + d[1].z + d[2].z + d[3].z;
    r2 = x * x + yy * yy + z * z;
    r = sqrt(r2);
    g = -c[18] / (r2 * r);
    ax = g * x; ay = g * yy; az = g * z;
    if (c[19] != 0.0) {
        double k = c[19] / (r2 * r2 * r), z5 = 5.0 * z * z / r2;
        ax += k * x * (1.0 - z5);
        ay += k * yy * (1.0 - z5);
        az += k * z * (3.0 - z5);
    }
    if (have_force) {
        const double inv_mass = 1.0 / c[24];
        ax += (m[0] * d[5].x + m[1] * d[5].y + m[2] * d[5].z) * inv_mass;
        ay += (m[3] * d[5].x + m[4] * d[5].y + m[5] * d[5].z) * inv_mass;
        az += (m[6] * d[5].x + m[7] * d[5].y + m[8] * d[5].z) * inv_mass;
    }
    dy[0] = -0.5 * (q1 * w1 + q2 * w2 + q3 * w3);
    dy[1] = 0.5 * (q0 * w1 + q2 * w3 - q3 * w2);
    dy[2] = 0.5 * (q0 * w2 - q1 * w3 + q3 * w1);
    dy[3] = 0.5 * (q0 * w3 + q1 * w2 - q2 * w1);
    dy[4] = ji[0] * t1 + ji[1] * t2 + ji[2] * t3;
    dy[5] = ji[3] * t1 + ji[4] * t2 + ji[5] * t3;
    dy[6] = ji[6] * t1 + ji[7] * t2 + ji[8] * t3;
    dy[7] = tau1; dy[8] = tau2; dy[9] = tau3;
    dy[10] = y[13]; dy[11] = y[14]; dy[12] = y[15];
    dy[13] = ax; dy[14] = ay; dy[15] = az;
    dy[16] = sqrt(nc1 * nc1 + nc2 * nc2 + nc3 * nc3);
}

/* n RK4 steps of `step` seconds on y[17] in place, the quaternion re-normalised after each. */
void gsh_plant_rk4(const double *c, const double *h, double *y, double step, int n)
{
    const double half = 0.5 * step, sixth = step / 6.0;
    const int att = (c[20] != 0.0 || c[21] != 0.0 || c[22] != 0.0 || h[7] != 0.0 || h[17] != 0.0);
    double k1[17], k2[17], k3[17], k4[17], t[17], s;
    int i, it;
    for (it = 0; it < n; ++it) {
        rhs(c, h, att, y, k1);
        for (i = 0; i < 17; ++i) { t[i] = y[i] + half * k1[i]; }
        rhs(c, h, att, t, k2);
        for (i = 0; i < 17; ++i) { t[i] = y[i] + half * k2[i]; }
        rhs(c, h, att, t, k3);
        for (i = 0; i < 17; ++i) { t[i] = y[i] + step * k3[i]; }
        rhs(c, h, att, t, k4);
        for (i = 0; i < 17; ++i) { y[i] = y[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]); }
        s = 1.0 / sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]);
        y[0] *= s; y[1] *= s; y[2] *= s; y[3] *= s;
    }
}

/* Disturbance torques at y (gg, mag, drag, srp, mtq, force: 18 doubles, body axes). */
void gsh_plant_disturbances(const double *c, const double *h, const double *y, double *out)
{
    double m[9];
    v3 d[6];
    int i;
    dcm(y, m);
    (void)disturbances(y, m, c, h, d);
    for (i = 0; i < 6; ++i) { out[3 * i] = d[i].x; out[3 * i + 1] = d[i].y; out[3 * i + 2] = d[i].z; }
}
