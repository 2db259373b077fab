/*
 * test_model_sweep.c - vlLathe, vlTrajectory and vlSweep through the API,
 * voxelised and read back against the semantics documented at the top of
 * src/model/sweep.c, computed here independently:
 *
 *   lathe       axis x = z = 1/2, r the distance from it, u = 1 - 2 (r - gap),
 *               v = y, w = theta / 2 pi with theta = atan2(dz, -dx) in
 *               [0, 2 pi); 0 outside the template.  A solid template gives
 *               the annulus gap <= r <= gap + 1/2 (exact); a random one,
 *               nearest texel, checks orientation (exact); a two-slice
 *               volume checks the turning direction (exact)
 *   sweeps      along LINE, CIRCLE, BEZIER2, BEZIER3, BSPLINE: the nearest
 *               curve point C (found here by closed forms, or by dense
 *               sampling and golden-section refinement), tangent T, up U
 *               (the up function's vector or y, made orthogonal to T),
 *               H = U x T, scale S; u = 1/2 + d.H/S0, v = 1/2 + d.U/S1,
 *               w = s (the fraction of the length); 0 beyond the ends.
 *               Templates linear in the texel indices (and, for the line,
 *               a two-slice volume), so the linear filter gives a closed
 *               form; tolerance 1e-6 (the library's curve search and ours
 *               agree to far better than that, values are O(100)).
 *               Points where the answer hangs on a knife edge (u or v
 *               within 1e-6 of 0 or 1, two near-equal nearest points, an
 *               end plane within 1e-6) are skipped; at least a third of
 *               the points of each sweep are checked and some are 0.
 *   errors      degenerate trajectories, ids taken or unknown
 */
#include "model_util.h"

#define PI 3.14159265358979323846
#define N 8                                           /* points a side: i/7 */

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross(double r[3], const double a[3], const double b[3])
{
    double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(r, t, sizeof t);
}
static double norm(double a[3])
{
    double l = sqrt(dot(a, a));
    if (l > 0)
        for (int i = 0; i < 3; i++)
            a[i] /= l;
    return l;
}

static double grid(int i) { return mu_coord(0, 1, N, i); }

/* ---- lathe ---------------------------------------------------------------------- */

#define LW 8
#define LH 5
static unsigned char lpix[LW * LH];

static double lathe_r(const double p[3]) { return hypot(p[0] - 0.5, p[2] - 0.5); }

static void test_lathe(void **state)
{
    (void)state;
    unsigned char solid[16];
    memset(solid, 255, sizeof solid);
    uint32_t seed = 31;
    for (int i = 0; i < LW * LH; i++)
        lpix[i] = (unsigned char)(256 * mu_rnd(&seed));
    int vdim[3] = {2, 2, 2};
    double slices[8] = {10, 10, 10, 10, 20, 20, 20, 20};
    const char *fs = vlt_path("solid.pgm"), *fr = vlt_path("lathe.pgm"), *fv = vlt_path("lathe3d.vlb");
    const char *out = vlt_path("lathe.vlb");
    mu_write_pgm(fs, 4, 4, solid);
    mu_write_pgm(fr, LW, LH, lpix);
    mu_write_vlb(fv, vdim, 1, VL_DOUBLE, slices, NULL);
    const double gap = 0.1, gap2 = 0.05;

    mu_begin();
    vlLoad(1, (char *)fs);
    vlLoad(2, (char *)fr);
    vlLoad(3, (char *)fv);
    assert_vlerror(ERR_OK);
    mu_vox_unit(VL_O | VL_R | VL_G, N, out);
    vlObject();
    vlLathe(VL_O, 1, gap, VL_TRUE);
    assert_vlerror(ERR_OK);
    vlInterpolationType(VL_NN, 0, 0);
    vlLathe(VL_R, 2, gap2, VL_TRUE);
    vlLathe(VL_G, 3, 0, VL_FALSE);
    vlLathe(VL_B, 1, -0.1, VL_TRUE);
    assert_vlerror(ERR_BADPARAMS);                    /* negative gap */
    vlLathe(VL_B, 9, 0.1, VL_TRUE);
    assert_vlerror(ERR_BADID);
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    int in = 0, out_n = 0, checked_r = 0, checked_g = 0;
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double p[3] = {grid(i), grid(j), grid(k)}, rr = lathe_r(p);
                /* the solid template: an annulus of radii [gap, gap + 1/2] */
                if (fabs(rr - gap) > 1e-9 && fabs(rr - gap - 0.5) > 1e-9) {
                    int inside = rr >= gap && rr <= gap + 0.5;
                    in += inside, out_n += !inside;
                    MU_NEAR(mu_at(&r, i, j, k, 0), inside ? 1 : 0, 1e-12, "solid, p (%g %g %g) r %g", p[0], p[1], p[2], rr);
                }
                /* the random template, nearest texel */
                double u = 1 - 2 * (rr - gap2), v = p[1], want = 0;
                double tu = u * LW, tv = v * LH;
                if (!(fabs(tu - floor(tu + 0.5)) < 1e-7 && tu > 0.5 && tu < LW - 0.5) &&
                    !(fabs(tv - floor(tv + 0.5)) < 1e-7 && tv > 0.5 && tv < LH - 0.5) &&
                    fabs(u) > 1e-9 && fabs(u - 1) > 1e-9) {
                    if (u >= 0 && u <= 1) {
                        int c = (int)tu, row = (int)tv;
                        c = c > LW - 1 ? LW - 1 : c;
                        row = row > LH - 1 ? LH - 1 : row;
                        want = lpix[(LH - 1 - row) * LW + c] / 255.0;
                    }
                    checked_r++;
                    MU_NEAR(mu_at(&r, i, j, k, 1), want, 1e-12, "random, p (%g %g %g) uv (%g %g)", p[0], p[1], p[2], u, v);
                }
                /* the volume: slice 0 for theta in [0, pi), slice 1 for [pi, 2 pi) */
                double theta = atan2(p[2] - 0.5, 0.5 - p[0]);
                if (theta < 0)
                    theta += 2 * PI;
                if (fabs(theta - PI) > 1e-9 && theta > 1e-9 && fabs(rr - 0.5) > 1e-9) {
                    double g = rr <= 0.5 ? (theta < PI ? 10 : 20) : 0;
                    checked_g++;
                    MU_NEAR(mu_at(&r, i, j, k, 2), g, 0, "volume, p (%g %g %g) theta %g", p[0], p[1], p[2], theta);
                }
            }
    assert_true(in > 50 && out_n > 50);
    assert_true(checked_r > N * N * N / 2 && checked_g > N * N * N / 2);
    mu_vlb_free(&r);
}

/* ---- trajectories --------------------------------------------------------------- */

typedef struct curve {
    vlenum type;
    double data[1 + 3 * 8];
    int m;                                            /* control points */
} curve;

/* C(tau) and C'(tau) of a Bezier curve or uniform cubic B-spline */
static void curve_eval(const curve *c, double tau, double C[3], double D[3])
{
    double w[4], dw[4];
    const double *P = c->data;
    int np = 0, first = 0;
    double k = 1;
    if (c->type == VL_BEZIER2) {
        double s = tau, r = 1 - s;
        np = 3;
        w[0] = r * r, w[1] = 2 * r * s, w[2] = s * s;
        dw[0] = -2 * r, dw[1] = 2 * (r - s), dw[2] = 2 * s;
    } else if (c->type == VL_BEZIER3) {
        double s = tau, r = 1 - s;
        np = 4;
        w[0] = r * r * r, w[1] = 3 * r * r * s, w[2] = 3 * r * s * s, w[3] = s * s * s;
        dw[0] = -3 * r * r, dw[1] = 3 * r * r - 6 * r * s, dw[2] = 6 * r * s - 3 * s * s, dw[3] = 3 * s * s;
    } else {                                          /* B-spline: m - 3 pieces */
        int pieces = c->m - 3;
        double x = tau * pieces;
        first = (int)floor(x);
        first = first < 0 ? 0 : first > pieces - 1 ? pieces - 1 : first;
        double s = x - first;
        P = c->data + 1;
        np = 4;
        k = pieces;
        /* the uniform cubic B-spline basis, (1/6) [1 s s^2 s^3] M */
        w[0] = (1 - 3 * s + 3 * s * s - s * s * s) / 6;
        w[1] = (4 - 6 * s * s + 3 * s * s * s) / 6;
        w[2] = (1 + 3 * s + 3 * s * s - 3 * s * s * s) / 6;
        w[3] = s * s * s / 6;
        dw[0] = (-3 + 6 * s - 3 * s * s) / 6;
        dw[1] = (-12 * s + 9 * s * s) / 6;
        dw[2] = (3 + 6 * s - 9 * s * s) / 6;
        dw[3] = 3 * s * s / 6;
    }
    for (int a = 0; a < 3; a++) {
        C[a] = D[a] = 0;
        for (int m = 0; m < np; m++) {
            C[a] += w[m] * P[3 * (first + m) + a];
            D[a] += k * dw[m] * P[3 * (first + m) + a];
        }
    }
}

static double dist2_at(const curve *c, double tau, const double p[3])
{
    double C[3], D[3];
    curve_eval(c, tau, C, D);
    double d[3] = {p[0] - C[0], p[1] - C[1], p[2] - C[2]};
    return dot(d, d);
}

/* (C(tau) - p) . C'(tau): zero at an interior nearest point, negative
 * before it, positive after */
static double slope_at(const curve *c, double tau, const double p[3])
{
    double C[3], D[3];
    curve_eval(c, tau, C, D);
    double d[3] = {C[0] - p[0], C[1] - p[1], C[2] - p[2]};
    return dot(d, D);
}

/* nearest tau by dense sampling, then bisection on the slope inside the
 * samples either side (a root, so precise to rounding); *ambiguous when
 * another local minimum, well apart, is within 1e-6 of it */
static double nearest_tau(const curve *c, const double p[3], int *ambiguous)
{
    enum { M = 4000 };
    static double d2[M + 1];
    int best = 0;
    for (int i = 0; i <= M; i++) {
        d2[i] = dist2_at(c, (double)i / M, p);
        if (d2[i] < d2[best])
            best = i;
    }
    *ambiguous = 0;
    for (int i = 0; i <= M; i++) {
        int localmin = (i == 0 || d2[i] <= d2[i - 1]) && (i == M || d2[i] <= d2[i + 1]);
        if (localmin && abs(i - best) > M / 20 && d2[i] - d2[best] < 1e-6)
            *ambiguous = 1;
    }
    double lo = fmax(0, (best - 1.0) / M), hi = fmin(1, (best + 1.0) / M);
    if (slope_at(c, lo, p) >= 0)
        return lo;                                    /* only at tau = 0 */
    if (slope_at(c, hi, p) <= 0)
        return hi;                                    /* only at tau = 1 */
    for (int it = 0; it < 200 && hi - lo > 1e-16; it++) {
        double mid = 0.5 * (lo + hi);
        if (slope_at(c, mid, p) > 0)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* ---- the sweep expected at p ------------------------------------------------------- */

typedef struct sweep_case {
    const char *name;
    vlenum type;
    double *data;
    void (*scale)(vlfloat s[2], vlfloat t);
    void (*up)(vlvector u, vlfloat t);
    int volume;                                       /* the template is the two-slice volume */
} sweep_case;

/* the templates: 2D, value 20 + 30 col + 7 row with row 0 at the top; and
 * a 7 x 5 x 2 volume, slice k = a_k + b_k i + c_k j */
#define TW 7
#define TH 5
static double tmpl2d(double x, double y) { return 20 + 30 * x + 7 * (TH - 1 - y); }
static double slice3d(int k, double x, double y) { return k ? 500 - 20 * x + 9 * y : 100 + 10 * x + 40 * y; }

/* the template at (u, v, w) through the linear filter; 0 outside */
static double template_at(int volume, double u, double v, double w)
{
    if (!(u >= 0 && u <= 1 && v >= 0 && v <= 1 && w >= 0 && w <= 1))
        return 0;
    double x = mu_clamp(u * TW - 0.5, 0, TW - 1), y = mu_clamp(v * TH - 0.5, 0, TH - 1);
    if (!volume)
        return tmpl2d(x, y);
    double z = mu_clamp(w * 2 - 0.5, 0, 1);
    return (1 - z) * slice3d(0, x, y) + z * slice3d(1, x, y);
}

/* The circle's basis: e1 the axis least aligned with n (x, y, z on ties)
 * made orthogonal to n, e2 = n x e1. */
static void circle_basis(const double *data, double n[3], double e1[3], double e2[3])
{
    memcpy(n, data + 3, 3 * sizeof *n);
    norm(n);
    int a = 0;
    if (fabs(n[1]) < fabs(n[a])) a = 1;
    if (fabs(n[2]) < fabs(n[a])) a = 2;
    double ax[3] = {0, 0, 0};
    ax[a] = 1;
    for (int i = 0; i < 3; i++)
        e1[i] = ax[i] - n[a] * n[i];
    norm(e1);
    cross(e2, n, e1);
}

/* 1: *want is the value at p; 0: p is on a knife edge (skip) */
static int sweep_expected(const sweep_case *sc, const double p[3], double *want)
{
    double C[3], T[3], tau, s;
    int end = 0;
    if (sc->type == VL_LINE) {
        const double *a = sc->data, *b = sc->data + 3;
        double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
        tau = mu_clamp(dot(ap, ab) / dot(ab, ab), 0, 1);
        end = tau == 0 || tau == 1;
        for (int i = 0; i < 3; i++)
            C[i] = a[i] + tau * ab[i], T[i] = ab[i];
        s = tau;
    } else if (sc->type == VL_CIRCLE) {
        double n[3], e1[3], e2[3], e[3];
        circle_basis(sc->data, n, e1, e2);
        for (int i = 0; i < 3; i++)
            e[i] = p[i] - sc->data[i];
        double x = dot(e, e1), y = dot(e, e2);
        if (hypot(x, y) < 1e-6)
            return 0;                                 /* on the axis: every point is nearest */
        double ang = atan2(y, x);
        tau = ang < 0 ? ang / (2 * PI) + 1 : ang / (2 * PI);
        for (int i = 0; i < 3; i++) {
            C[i] = sc->data[i] + sc->data[6] * (cos(ang) * e1[i] + sin(ang) * e2[i]);
            T[i] = -sin(ang) * e1[i] + cos(ang) * e2[i];
        }
        s = tau;
    } else {
        curve c = {sc->type, {0}, 0};
        int nval = sc->type == VL_BEZIER2 ? 9 : sc->type == VL_BEZIER3 ? 12 : 1 + 3 * (int)sc->data[0];
        memcpy(c.data, sc->data, (size_t)nval * sizeof(double));
        c.m = sc->type == VL_BSPLINE ? (int)sc->data[0] : 0;
        int amb;
        tau = nearest_tau(&c, p, &amb);
        if (amb)
            return 0;
        curve_eval(&c, tau, C, T);
        end = tau < 1e-9 || tau > 1 - 1e-9;
        s = tau;                                      /* only used by scale/up/volume, not set for curves */
    }
    norm(T);
    double d[3] = {p[0] - C[0], p[1] - C[1], p[2] - C[2]};
    if (end) {
        double along = fabs(dot(d, T));
        if (along < 1e-6)
            return 0;                                 /* on an end plane */
        if (along > 1e-9) {
            *want = 0;                                /* beyond an end */
            return 1;
        }
    }
    /* the frame: U from the up function (preset y), else y, else z */
    vlvector up = {0, 1, 0};
    if (sc->up)
        sc->up(up, s);
    double U[3] = {up[0], up[1], up[2]}, H[3];
    double t = dot(U, T);
    for (int i = 0; i < 3; i++)
        U[i] -= t * T[i];
    if (norm(U) < 1e-6) {
        double y[3] = {0, 1, 0};
        t = dot(y, T);
        for (int i = 0; i < 3; i++)
            U[i] = y[i] - t * T[i];
        norm(U);
    }
    cross(H, U, T);
    vlfloat S[2] = {1, 1};
    if (sc->scale)
        sc->scale(S, s);
    double u = 0.5 + dot(d, H) / S[0], v = 0.5 + dot(d, U) / S[1];
    if (fabs(u) < 1e-6 || fabs(u - 1) < 1e-6 || fabs(v) < 1e-6 || fabs(v - 1) < 1e-6)
        return 0;
    *want = template_at(sc->volume, u, v, s);
    return 1;
}

static void line_scale(vlfloat s[2], vlfloat t)
{
    s[0] = 0.3 + 0.4 * t;
    s[1] = 0.5;
}

static void line_up(vlvector u, vlfloat t)
{
    (void)t;
    u[0] = 1, u[1] = 0, u[2] = 0;
}

static void circle_scale(vlfloat s[2], vlfloat t)
{
    s[0] = 0.2;
    s[1] = 0.15 + 0.2 * t;
}

static double line_data[6] = {0.2, 0.3, 0.1, 0.8, 0.6, 0.9};
static double circle_data[7] = {0.5, 0.5, 0.5, 0.2, 1, 0.1, 0.3};
static double bez2_data[9] = {0.15, 0.3, 0.2, 0.5, 0.9, 0.6, 0.85, 0.35, 0.25};
static double bez3_data[12] = {0.1, 0.2, 0.5, 0.3, 0.8, 0.9, 0.7, 0.1, 0.1, 0.9, 0.7, 0.5};
static double bspl_data[19] = {6, 0.1, 0.1, 0.5, 0.2, 0.5, 0.2, 0.4, 0.8, 0.6,
                               0.6, 0.3, 0.8, 0.8, 0.6, 0.3, 0.9, 0.9, 0.6};

static void test_sweeps(void **state)
{
    (void)state;
    const sweep_case cases[5] = {
        {"line", VL_LINE, line_data, line_scale, line_up, 1},
        {"circle", VL_CIRCLE, circle_data, circle_scale, NULL, 0},
        {"bezier2", VL_BEZIER2, bez2_data, NULL, NULL, 0},
        {"bezier3", VL_BEZIER3, bez3_data, NULL, NULL, 0},
        {"bspline", VL_BSPLINE, bspl_data, NULL, NULL, 0},
    };
    unsigned char pix[TW * TH];
    double vol[TW * TH * 2];
    for (int row = 0; row < TH; row++)
        for (int col = 0; col < TW; col++)
            pix[row * TW + col] = (unsigned char)tmpl2d(col, TH - 1 - row);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < TH; j++)
            for (int i = 0; i < TW; i++)
                vol[(k * TH + j) * TW + i] = slice3d(k, i, j);
    int vdim[3] = {TW, TH, 2};
    const char *f2 = vlt_path("sweep.pgm"), *f3 = vlt_path("sweep3d.vlb"), *out = vlt_path("sweep.vlb");
    mu_write_pgm(f2, TW, TH, pix);
    mu_write_vlb(f3, vdim, 1, VL_DOUBLE, vol, NULL);
    double bad_line[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, bad_bspl[10] = {3, 0, 0, 0, 1, 1, 1, 0, 1, 0};

    mu_begin();
    vlLoad(1, (char *)f2);
    vlLoad(2, (char *)f3);
    assert_vlerror(ERR_OK);
    for (int c = 0; c < 5; c++) {
        vlTrajectory(c + 1, cases[c].type, cases[c].data, cases[c].scale, cases[c].up);
        assert_vlerror(ERR_OK);
    }
    vlTrajectory(1, VL_LINE, line_data, NULL, NULL);
    assert_vlerror(ERR_BADID);                        /* id taken */
    vlTrajectory(9, VL_LINE, bad_line, NULL, NULL);
    assert_vlerror(ERR_BADPARAMS);                    /* no length */
    vlTrajectory(9, VL_BSPLINE, bad_bspl, NULL, NULL);
    assert_vlerror(ERR_BADPARAMS);                    /* m < 4 */
    vlTrajectory(9, 42, line_data, NULL, NULL);
    assert_vlerror(ERR_BADPARAMS);                    /* unknown type */
    mu_vox_unit(VL_O | VL_R | VL_G | VL_B | VL_KA, N, out);
    vlObject();
    for (int c = 0; c < 5; c++) {
        vlSweep(1 << c, cases[c].volume ? 2 : 1, c + 1, VL_FALSE);
        assert_vlerror(ERR_OK);
    }
    vlSweep(VL_F, 1, 9, VL_FALSE);
    assert_vlerror(ERR_BADID);                        /* no such trajectory */
    vlSweep(VL_F, 5, 1, VL_FALSE);
    assert_vlerror(ERR_BADID);                        /* no such template */
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    assert_int_equal(r.k, 5);
    for (int c = 0; c < 5; c++) {
        int checked = 0, zeros = 0;
        for (int k = 0; k < N; k++)
            for (int j = 0; j < N; j++)
                for (int i = 0; i < N; i++) {
                    double p[3] = {grid(i), grid(j), grid(k)}, want;
                    if (!sweep_expected(&cases[c], p, &want))
                        continue;
                    checked++;
                    zeros += want == 0;
                    MU_NEAR(mu_at(&r, i, j, k, c), want, 1e-6, "%s, p (%g %g %g)", cases[c].name, p[0], p[1], p[2]);
                }
        if (checked < N * N * N / 3 || zeros == 0 || zeros == checked) {
            print_error("%s: %d points checked, %d of them 0\n", cases[c].name, checked, zeros);
            fail();
        }
    }
    mu_vlb_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_lathe, mu_reset),
        cmocka_unit_test_teardown(test_sweeps, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
