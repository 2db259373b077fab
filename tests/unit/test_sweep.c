/*
 * test_sweep.c - trajectories, lathes, sweeps and texture projections
 * (model/sweep.c) against hand computations: trajectory validation per
 * type; curve points (line midpoint, circle radius and orientation, Bezier
 * curves by de Casteljau, a B-spline of collinear evenly spaced control
 * points as a line); a lathe of a template linear in (u, v) at points all
 * round the axis; sweeps along lines, circles, a Bezier curve and a
 * B-spline, with scale and up functions; each texture projection at chosen
 * points, and vlp_texture_ray read back through vlp_texture_value.
 *
 * The templates are linear in the voxel indices, so the linear filter
 * reproduces them exactly between the outermost voxel centres: the value
 * expected at (u, v) is known in closed form.
 */
#include <math.h>

#include "testutil.h"
#include "model/eval.h"
#include "model/sweep.h"

#define PI 3.14159265358979323846
#define EPS 1e-9

static const vld_filter LINEAR = {VL_LINEAR, 0, 0};
static const vld_filter NN = {VL_NN, 0, 0};

/* A W x H x Z double dataset with voxel (i,j,k) = i + 10 j + 100 k. */
static vld_dataset *make_template(int w, int h, int z)
{
    vld_store *s;
    int dim[3] = {w, h, z};
    assert_int_equal(vld_store_new(&s, dim, 1, VL_DOUBLE), ERR_OK);
    double *v = s->data;
    for (int k = 0; k < z; k++)
        for (int j = 0; j < h; j++)
            for (int i = 0; i < w; i++)
                v[((size_t)k * h + j) * w + i] = i + 10.0 * j + 100.0 * k;
    vld_dataset *d = vl_calloc(1, sizeof *d);
    assert_non_null(d);
    vld_dataset_init(d, s, 0);
    return d;
}

/* The template's value at (u, v) of slice 0 through the linear filter, for
 * (u, v) between the outermost voxel centres. */
static double lin(const vld_dataset *d, double u, double v)
{
    return (u * d->store->dim[0] - 0.5) + 10 * (v * d->store->dim[1] - 0.5);
}

static vlp_op make_op(vlp_kind kind, const vld_dataset *d)
{
    vlp_op op = {0};
    op.kind = kind;
    op.ds = d;
    op.filter = LINEAR;
    return op;
}

static void near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("got %.12g, want %.12g", got, want);
}

static void near3(const double a[3], double x, double y, double z, double tol)
{
    near(a[0], x, tol);
    near(a[1], y, tol);
    near(a[2], z, tol);
}

static vls_trajectory *traj(vlenum type, const double *data)
{
    vls_trajectory *t = NULL;
    assert_int_equal(vlp_trajectory_make(type, data, NULL, NULL, &t), ERR_OK);
    assert_non_null(t);
    return t;
}

/* ---- validation ----------------------------------------------------------- */

static void test_validation(void **state)
{
    (void)state;
    vls_trajectory *t = NULL;
    const double line[] = {0, 0, 0, 1, 1, 1};
    const double point[] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
    const double nanline[] = {0, 0, NAN, 1, 1, 1};
    const double circ_n0[] = {0.5, 0.5, 0.5, 0, 0, 0, 0.3};
    const double circ_r0[] = {0.5, 0.5, 0.5, 0, 1, 0, 0};
    const double circ_rneg[] = {0.5, 0.5, 0.5, 0, 1, 0, -0.2};
    const double circ_inf[] = {0.5, 0.5, 0.5, 0, 1, 0, INFINITY};
    const double bez2_same[] = {0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3};
    const double bez3_nan[] = {0, 0, 0, 1, 1, 1, 0, 1, NAN, 1, 0, 0};
    const double bs_m3[] = {3, 0, 0, 0, 1, 0, 0, 2, 0, 0};
    const double bs_frac[] = {4.5, 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0};
    const double bs_nan[] = {NAN, 0, 0, 0};
    const double bs_same[] = {4, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

    assert_int_equal(vlp_trajectory_make(VL_LINE, NULL, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BSPLINE, NULL, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(0, line, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(6, line, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_LINE, point, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_LINE, nanline, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_CIRCLE, circ_n0, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_CIRCLE, circ_r0, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_CIRCLE, circ_rneg, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_CIRCLE, circ_inf, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BEZIER2, bez2_same, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BEZIER3, bez3_nan, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BSPLINE, bs_m3, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BSPLINE, bs_frac, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BSPLINE, bs_nan, NULL, NULL, &t), ERR_BADPARAMS);
    assert_int_equal(vlp_trajectory_make(VL_BSPLINE, bs_same, NULL, NULL, &t), ERR_BADPARAMS);
    assert_null(t);

    /* the data is copied */
    double data[] = {0.1, 0.2, 0.3, 0.9, 0.8, 0.7};
    t = traj(VL_LINE, data);
    data[0] = 5;
    assert_int_equal(t->n, 6);
    assert_true(t->data[0] == 0.1);
    vls_trajectory_free(t);

    /* every allocation failure: ERR_INSUFFICIENTMEMORY, nothing made */
    const double bez[] = {0, 0, 0, 1, 0, 0, 1, 1, 0};
    for (long k = 1; k <= 2; k++) {
        t = NULL;
        vl_alloc_fail_at(k);
        vlenum e = vlp_trajectory_make(VL_BEZIER2, bez, NULL, NULL, &t);
        vl_alloc_fail_at(0);
        assert_int_equal(e, ERR_INSUFFICIENTMEMORY);
        assert_null(t);
    }
}

/* ---- curve points ------------------------------------------------------------ */

static void lerp3(double r[3], const double *a, const double *b, double t)
{
    for (int i = 0; i < 3; i++)
        r[i] = a[i] + t * (b[i] - a[i]);
}

static void test_curves(void **state)
{
    (void)state;
    double c[3], T[3];

    const double line[] = {0.1, 0.2, 0.3, 0.5, 0.8, 0.3};
    vls_trajectory *t = traj(VL_LINE, line);
    vlp_curve_point(t, 0.5, c, T);
    near3(c, 0.3, 0.5, 0.3, EPS);
    near3(T, 0.4 / sqrt(0.52), 0.6 / sqrt(0.52), 0, EPS);
    vlp_curve_point(t, 1, c, NULL);
    near3(c, 0.5, 0.8, 0.3, EPS);
    vls_trajectory_free(t);

    /* a horizontal circle: every point at the radius in the plane; e1 = x,
     * e2 = n x e1 = y x x = -z */
    const double circ[] = {0.5, 0.4, 0.5, 0, 2, 0, 0.3};
    t = traj(VL_CIRCLE, circ);
    for (int i = 0; i <= 16; i++) {
        vlp_curve_point(t, i / 16.0, c, T);
        double d[3] = {c[0] - 0.5, c[1] - 0.4, c[2] - 0.5};
        near(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 0.3, EPS);
        near(d[1], 0, EPS);
        near(d[0] * T[0] + d[1] * T[1] + d[2] * T[2], 0, EPS);   /* tangent along the circle */
    }
    vlp_curve_point(t, 0, c, T);
    near3(c, 0.8, 0.4, 0.5, EPS);
    near3(T, 0, 0, -1, EPS);
    vlp_curve_point(t, 0.25, c, NULL);
    near3(c, 0.5, 0.4, 0.2, EPS);
    vlp_curve_point(t, 0.5, c, NULL);
    near3(c, 0.2, 0.4, 0.5, EPS);
    vls_trajectory_free(t);

    /* Bezier curves at t = 1/2 by de Casteljau */
    const double b2[] = {0, 0, 0, 0.5, 1, 0, 1, 0, 0.4};
    double a[3], b[3], m[3];
    t = traj(VL_BEZIER2, b2);
    lerp3(a, b2, b2 + 3, 0.5);
    lerp3(b, b2 + 3, b2 + 6, 0.5);
    lerp3(m, a, b, 0.5);
    vlp_curve_point(t, 0.5, c, T);
    near3(c, m[0], m[1], m[2], EPS);
    double chord[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};   /* the tangent at 1/2 */
    double l = sqrt(chord[0] * chord[0] + chord[1] * chord[1] + chord[2] * chord[2]);
    near3(T, chord[0] / l, chord[1] / l, chord[2] / l, EPS);
    vlp_curve_point(t, 0, c, NULL);
    near3(c, 0, 0, 0, EPS);
    vlp_curve_point(t, 1, c, NULL);
    near3(c, 1, 0, 0.4, EPS);
    vls_trajectory_free(t);

    const double b3[] = {0.1, 0.1, 0.1, 0.9, 0.2, 0.3, 0.1, 0.8, 0.6, 0.7, 0.9, 0.9};
    t = traj(VL_BEZIER3, b3);
    double q[3][3], r[2][3];
    for (int i = 0; i < 3; i++)
        lerp3(q[i], b3 + 3 * i, b3 + 3 * i + 3, 0.5);
    lerp3(r[0], q[0], q[1], 0.5);
    lerp3(r[1], q[1], q[2], 0.5);
    lerp3(m, r[0], r[1], 0.5);
    vlp_curve_point(t, 0.5, c, NULL);
    near3(c, m[0], m[1], m[2], EPS);
    vlp_curve_point(t, 1, c, NULL);
    near3(c, 0.7, 0.9, 0.9, EPS);
    vls_trajectory_free(t);

    /* a Bezier curve that starts standing still still has a tangent there */
    const double b3s[] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0};
    t = traj(VL_BEZIER3, b3s);
    vlp_curve_point(t, 0, c, T);
    near3(T, 1, 0, 0, 1e-4);
    vls_trajectory_free(t);

    /* a uniform cubic B-spline of evenly spaced collinear control points
     * P_i = (0.1 + 0.15 i, 0.5, 0.5), m = 6: the line from P1 to P4 at
     * uniform speed, C(tau) = P0 + (1 + 3 tau) d */
    double bs[1 + 3 * 6] = {6};
    for (int i = 0; i < 6; i++) {
        bs[1 + 3 * i] = 0.1 + 0.15 * i;
        bs[2 + 3 * i] = 0.5;
        bs[3 + 3 * i] = 0.5;
    }
    t = traj(VL_BSPLINE, bs);
    assert_int_equal(t->n, 19);
    for (int i = 0; i <= 12; i++) {
        double tau = i / 12.0;
        vlp_curve_point(t, tau, c, T);
        near3(c, 0.1 + 0.15 * (1 + 3 * tau), 0.5, 0.5, EPS);
        near3(T, 1, 0, 0, EPS);
    }
    vls_trajectory_free(t);
}

/* ---- lathe --------------------------------------------------------------------- */

static void test_lathe(void **state)
{
    (void)state;
    vld_dataset *d = make_template(16, 16, 1);
    vlp_op op = make_op(VLP_LATHE, d);
    op.gap = 0.1;
    const double radii[] = {0.12, 0.25, 0.4, 0.58};
    const double heights[] = {0.05, 0.5, 0.93};
    for (int ri = 0; ri < 4; ri++)
        for (int hi = 0; hi < 3; hi++) {
            double r = radii[ri], y = heights[hi];
            double want = lin(d, 1 - 2 * (r - op.gap), y);
            for (int a = 0; a < 12; a++) {          /* the same all round the axis */
                double th = 2 * PI * a / 12 + 0.1;
                double p[3] = {0.5 + r * cos(th), y, 0.5 + r * sin(th)};
                near(vlp_lathe_value(&op, p), want, 1e-9);
            }
        }
    /* the front view: left of the axis the template reads upright, its
     * right-hand edge (u = 1) gap from the axis */
    double p[3] = {0.5 - 0.1 - 0.5 * (1 - 0.75), 0.6, 0.5};
    near(vlp_lathe_value(&op, p), lin(d, 0.75, 0.6), 1e-9);
    /* inside the gap and beyond the template: nothing */
    double in_gap[3] = {0.55, 0.5, 0.5}, beyond[3] = {0.5, 0.5, 0.5 + 0.61};
    near(vlp_lathe_value(&op, in_gap), 0, 0);
    near(vlp_lathe_value(&op, beyond), 0, 0);
    double below[3] = {0.3, -0.01, 0.5};
    near(vlp_lathe_value(&op, below), 0, 0);

    /* normalisation: [min, max] = [0, 165] onto [nmin, nmax] = [0, 1] */
    op.normalise = 1;
    p[0] = 0.5 - 0.3;
    near(vlp_lathe_value(&op, p), lin(d, 1 - 2 * (0.3 - 0.1), 0.6) / 165.0, 1e-9);
    near(vlp_lathe_value(&op, in_gap), 0, 0);
    vls_dataset_free(d);

    /* a volume template turns with the angle: theta from -x (0) clockwise
     * seen from above, through +z (1/4), +x (1/2), -z (3/4) */
    d = make_template(4, 4, 4);
    op = make_op(VLP_LATHE, d);
    op.gap = 0;
    double r = 0.25, y = 0.5;
    double dirs[4][2] = {{-1, 0}, {0, 1}, {1, 0}, {0, -1}};   /* (dx, dz) */
    for (int i = 0; i < 4; i++) {
        double q[3] = {0.5 + r * dirs[i][0], y, 0.5 + r * dirs[i][1]};
        /* u = 1 - 2 r = 0.5: voxel x 1.5; v 0.5: voxel y 1.5; w = i / 4 */
        double want = 1.5 + 15 + 100 * fmax(0, i * 4 / 4.0 - 0.5);
        near(vlp_lathe_value(&op, q), want, 1e-9);
    }
    vls_dataset_free(d);
}

/* ---- sweeps -------------------------------------------------------------------- */

static double last_t;
static int calls;
static void scale_2_half(vlfloat s[2], vlfloat t) { s[0] = 2, s[1] = 0.5, last_t = t, calls++; }
static void scale_unset(vlfloat s[2], vlfloat t) { (void)s, last_t = t, calls++; }
static void scale_zero(vlfloat s[2], vlfloat t) { s[0] = 0, (void)t; }
static void up_x(vlvector u, vlfloat t) { u[0] = 1, u[1] = 0, u[2] = 0, (void)t; }
static void up_along(vlvector u, vlfloat t) { u[0] = 0, u[1] = 0, u[2] = 3, (void)t; }

static void test_sweep_line(void **state)
{
    (void)state;
    vld_dataset *d = make_template(8, 8, 1);
    vlp_op op = make_op(VLP_SWEEP, d);
    const double zline[] = {0.5, 0.5, 0, 0.5, 0.5, 1};
    vls_trajectory *t = traj(VL_LINE, zline);
    op.traj = t;
    /* along the domain's centre line parallel to z the template fills
     * every z slice: the value at (x, y, z) is the template's at (x, y) */
    const double xs[] = {0.07, 0.3, 0.5, 0.77, 0.93}, zs[] = {0, 0.25, 0.6, 1};
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++)
            for (int k = 0; k < 4; k++) {
                double p[3] = {xs[i], xs[j], zs[k]};
                near(vlp_sweep_value(&op, p), lin(d, xs[i], xs[j]), 1e-9);
            }
    /* beyond the ends: in no normal plane */
    double past[3] = {0.5, 0.5, 1.01}, before[3] = {0.4, 0.6, -0.01};
    near(vlp_sweep_value(&op, past), 0, 0);
    near(vlp_sweep_value(&op, before), 0, 0);
    /* outside the template's extent */
    double wide[3] = {1.01, 0.5, 0.5};
    near(vlp_sweep_value(&op, wide), 0, 0);
    vls_trajectory_free(t);

    /* scale (2, 1/2) at fraction t = tau = z */
    assert_int_equal(vlp_trajectory_make(VL_LINE, zline, scale_2_half, NULL, &t), ERR_OK);
    op.traj = t;
    calls = 0;
    double p[3] = {0.8, 0.6, 0.3};
    near(vlp_sweep_value(&op, p), lin(d, 0.5 + 0.3 / 2, 0.5 + 0.1 / 0.5), 1e-9);
    assert_true(calls == 1);
    near(last_t, 0.3, 1e-12);
    vls_trajectory_free(t);

    /* a scale function that sets nothing leaves (1, 1); a zero scale sweeps nothing */
    assert_int_equal(vlp_trajectory_make(VL_LINE, zline, scale_unset, NULL, &t), ERR_OK);
    op.traj = t;
    near(vlp_sweep_value(&op, p), lin(d, 0.8, 0.6), 1e-9);
    vls_trajectory_free(t);
    assert_int_equal(vlp_trajectory_make(VL_LINE, zline, scale_zero, NULL, &t), ERR_OK);
    op.traj = t;
    near(vlp_sweep_value(&op, p), 0, 0);
    vls_trajectory_free(t);

    /* up = +x: H = U x T = x x z = -y, so u = 1/2 - (y - 1/2), v = x */
    assert_int_equal(vlp_trajectory_make(VL_LINE, zline, NULL, up_x, &t), ERR_OK);
    op.traj = t;
    near(vlp_sweep_value(&op, p), lin(d, 0.5 - 0.1, 0.8), 1e-9);
    vls_trajectory_free(t);
    /* an up along the curve falls back to the default */
    assert_int_equal(vlp_trajectory_make(VL_LINE, zline, NULL, up_along, &t), ERR_OK);
    op.traj = t;
    near(vlp_sweep_value(&op, p), lin(d, 0.8, 0.6), 1e-9);
    vls_trajectory_free(t);

    /* a vertical line: the default up is z, H = z x y = -x */
    const double yline[] = {0.5, 0, 0.5, 0.5, 1, 0.5};
    t = traj(VL_LINE, yline);
    op.traj = t;
    double q[3] = {0.7, 0.4, 0.35};
    near(vlp_sweep_value(&op, q), lin(d, 0.5 - 0.2, 0.5 - 0.15), 1e-9);
    vls_trajectory_free(t);

    /* normalised */
    op.normalise = 1;
    t = traj(VL_LINE, zline);
    op.traj = t;
    near(vlp_sweep_value(&op, p), lin(d, 0.8, 0.6) / 77.0, 1e-9);
    near(vlp_sweep_value(&op, past), 0, 0);
    vls_trajectory_free(t);
    vls_dataset_free(d);
}

/* The default frame at a point of t: (H, U) as sweep.c defines them. */
static void default_frame(const double T[3], double H[3], double U[3])
{
    double dot = T[1];
    U[0] = -dot * T[0], U[1] = 1 - dot * T[1], U[2] = -dot * T[2];
    double l = sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2]);
    for (int i = 0; i < 3; i++)
        U[i] /= l;
    H[0] = U[1] * T[2] - U[2] * T[1];
    H[1] = U[2] * T[0] - U[0] * T[2];
    H[2] = U[0] * T[1] - U[1] * T[0];
}

/* Points C(tau) + a H + b U read the template at (1/2 + a, 1/2 + b). */
static void check_offsets(const vlp_op *op, const double *taus, int n, double tol)
{
    const double offs[][2] = {{0, 0}, {0.05, -0.03}, {-0.04, 0.06}, {0.02, 0.02}};
    for (int i = 0; i < n; i++) {
        double c[3], T[3], H[3], U[3];
        vlp_curve_point(op->traj, taus[i], c, T);
        default_frame(T, H, U);
        for (int k = 0; k < 4; k++) {
            double a = offs[k][0], b = offs[k][1], p[3];
            for (int j = 0; j < 3; j++)
                p[j] = c[j] + a * H[j] + b * U[j];
            near(vlp_sweep_value(op, p), lin(op->ds, 0.5 + a, 0.5 + b), tol);
        }
    }
}

static void test_sweep_curves(void **state)
{
    (void)state;
    vld_dataset *d = make_template(8, 8, 1);
    vlp_op op = make_op(VLP_SWEEP, d);
    const double taus[] = {0.02, 0.2, 0.37, 0.5, 0.81, 0.98};

    /* a horizontal circle: at tau = 0 the curve runs along -z, so
     * H = y x -z = -x: the outward radial direction reads u < 1/2 */
    const double circ[] = {0.5, 0.5, 0.5, 0, 1, 0, 0.3};
    vls_trajectory *t = traj(VL_CIRCLE, circ);
    op.traj = t;
    double p[3] = {0.5 + 0.3 + 0.1, 0.5 + 0.05, 0.5};
    near(vlp_sweep_value(&op, p), lin(d, 0.4, 0.55), 1e-9);
    for (int i = 0; i < 8; i++) {                 /* rotationally symmetric */
        double a = 2 * PI * i / 8 + 0.2;
        double q[3] = {0.5 + 0.38 * cos(a), 0.45, 0.5 - 0.38 * sin(a)};
        near(vlp_sweep_value(&op, q), lin(d, 0.5 - 0.08, 0.45), 1e-9);
    }
    check_offsets(&op, taus, 6, 1e-9);
    vls_trajectory_free(t);

    const double b3[] = {0.1, 0.2, 0.15, 0.9, 0.3, 0.3, 0.1, 0.7, 0.6, 0.8, 0.6, 0.9};
    t = traj(VL_BEZIER3, b3);
    op.traj = t;
    check_offsets(&op, taus, 6, 1e-7);
    vls_trajectory_free(t);

    const double b2[] = {0.1, 0.5, 0.1, 0.6, 0.5, 0.5, 0.2, 0.5, 0.9};
    t = traj(VL_BEZIER2, b2);
    op.traj = t;
    check_offsets(&op, taus, 6, 1e-7);
    vls_trajectory_free(t);

    /* a B-spline wandering in 3D */
    const double bs[] = {7, 0.2, 0.2, 0.2, 0.3, 0.5, 0.2, 0.5, 0.4, 0.4, 0.7, 0.6, 0.5,
                         0.6, 0.4, 0.7, 0.4, 0.6, 0.8, 0.3, 0.8, 0.8};
    t = traj(VL_BSPLINE, bs);
    op.traj = t;
    check_offsets(&op, taus, 6, 1e-7);
    vls_trajectory_free(t);

    /* the fraction of the length travelled reaches the callbacks: 0 and 1 at
     * the ends, increasing between */
    assert_int_equal(vlp_trajectory_make(VL_BEZIER3, b3, scale_unset, NULL, &t), ERR_OK);
    op.traj = t;
    double c[3], prev = -1;
    for (int i = 0; i <= 10; i++) {
        vlp_curve_point(t, i / 10.0, c, NULL);
        vlp_sweep_value(&op, c);
        assert_true(last_t > prev);
        prev = last_t;
        if (i == 0) near(last_t, 0, 1e-12);
        if (i == 10) near(last_t, 1, 1e-12);
    }
    vls_trajectory_free(t);
    vls_dataset_free(d);
}

/* a volume template along a trajectory: its z axis runs along the curve */
static void test_sweep_volume(void **state)
{
    (void)state;
    vld_dataset *d = make_template(4, 4, 4);
    vlp_op op = make_op(VLP_SWEEP, d);
    op.filter = NN;
    const double xline[] = {0, 0.5, 0.5, 1, 0.5, 0.5};
    vls_trajectory *t = traj(VL_LINE, xline);
    op.traj = t;
    /* T = +x, U = y, H = y x x = -z; w = x */
    for (int k = 0; k < 4; k++) {
        double p[3] = {(k + 0.5) / 4, 0.6, 0.3};
        near(vlp_sweep_value(&op, p), 2 + 10 * 2 + 100 * k, 0);
    }
    vls_trajectory_free(t);
    vls_dataset_free(d);
}

/* ---- textures ------------------------------------------------------------------ */

static double tex(vlp_op *op, vlenum type, double x, double y, double z)
{
    double p[3] = {x, y, z};
    op->tex = type;
    return vlp_texture_value(op, p);
}

static void test_texture_planes(void **state)
{
    (void)state;
    vld_dataset *d = make_template(8, 8, 1);
    vlp_op op = make_op(VLP_TEXTURE, d);
    double x = 0.3, y = 0.7, z = 0.2;
    near(tex(&op, VL_PLANEX1, x, y, z), lin(d, 1 - z, y), 1e-9);
    near(tex(&op, VL_PLANEX2, x, y, z), lin(d, z, y), 1e-9);
    near(tex(&op, VL_PLANEY1, x, y, z), lin(d, x, 1 - z), 1e-9);
    near(tex(&op, VL_PLANEY2, x, y, z), lin(d, x, z), 1e-9);
    near(tex(&op, VL_PLANEZ1, x, y, z), lin(d, x, y), 1e-9);
    near(tex(&op, VL_PLANEZ2, x, y, z), lin(d, 1 - x, y), 1e-9);
    /* a planar projection does not depend on depth */
    near(tex(&op, VL_PLANEZ1, x, y, 0.9), lin(d, x, y), 1e-9);
    /* outside the face's extent: nothing */
    near(tex(&op, VL_PLANEZ1, 1.2, y, z), 0, 0);

    /* normalised: [0, 77] onto [0, 1] */
    op.normalise = 1;
    near(tex(&op, VL_PLANEZ1, x, y, z), lin(d, x, y) / 77.0, 1e-9);
    vls_dataset_free(d);

    /* a volume projects its first z slice */
    d = make_template(8, 8, 3);
    op = make_op(VLP_TEXTURE, d);
    near(tex(&op, VL_PLANEZ1, x, y, z), lin(d, x, y), 1e-9);
    near(tex(&op, VL_PLANEX2, x, y, 0.9), lin(d, 0.9, y), 1e-9);
    vls_dataset_free(d);
}

static void test_texture_round(void **state)
{
    (void)state;
    vld_dataset *d = make_template(16, 8, 1);
    vlp_op op = make_op(VLP_TEXTURE, d);

    /* cylindrical: the front (-z) at u = 1/2, +x at 3/4, -x at 1/4, v = y */
    near(tex(&op, VL_CYLINDRICAL, 0.5, 0.3, 0.1), lin(d, 0.5, 0.3), 1e-9);
    near(tex(&op, VL_CYLINDRICAL, 0.9, 0.3, 0.5), lin(d, 0.75, 0.3), 1e-9);
    near(tex(&op, VL_CYLINDRICAL, 0.45, 0.8, 0.5), lin(d, 0.25, 0.8), 1e-9);
    double phi = 0.7, r = 0.2;
    near(tex(&op, VL_CYLINDRICAL, 0.5 + r * sin(phi), 0.6, 0.5 - r * cos(phi)),
         lin(d, 0.5 + phi / (2 * PI), 0.6), 1e-9);

    /* spherical: longitude as the cylinder's, latitude from the bottom pole */
    near(tex(&op, VL_SPHERICAL, 0.5, 0.5, 0.2), lin(d, 0.5, 0.5), 1e-9);
    near(tex(&op, VL_SPHERICAL, 0.8, 0.5, 0.5), lin(d, 0.75, 0.5), 1e-9);
    double lat = 0.4;
    near(tex(&op, VL_SPHERICAL, 0.5 + r * cos(lat) * sin(phi), 0.5 + r * sin(lat),
             0.5 - r * cos(lat) * cos(phi)),
         lin(d, 0.5 + phi / (2 * PI), 0.5 + lat / PI), 1e-9);
    near(tex(&op, VL_SPHERICAL, 0.5, 0.5, 0.5), lin(d, 0.5, 0.5), 1e-9);   /* the centre */
    vls_dataset_free(d);

    /* box: the front-face pyramid, d = (0.1, -0.05, -0.4): face point
     * (0.625, 0.4375, 0) in the front cell (column 1, top row) */
    d = make_template(12, 8, 1);
    op = make_op(VLP_TEXTURE, d);
    near(tex(&op, VL_BOX, 0.6, 0.45, 0.1), lin(d, (1 + 0.625) / 3, (1 + 0.4375) / 2), 1e-9);
    /* the top face (Y2, column 2, bottom row): d = (-0.1, 0.3, 0.2) ->
     * face point (0.5 - 1/6, 1, 0.5 + 1/3), uf = x, vf = z */
    near(tex(&op, VL_BOX, 0.4, 0.8, 0.7), lin(d, (2 + 1.0 / 3) / 3, (0.5 + 1.0 / 3) / 2), 1e-9);
    /* the left face (X1, column 0, top row): d = (-0.3, 0.1, 0.05) ->
     * face point (0, 0.5 + 1/6, 0.5 + 1/12), uf = 1 - z */
    near(tex(&op, VL_BOX, 0.2, 0.6, 0.55), lin(d, (0.5 - 1.0 / 12) / 3, (1 + 0.5 + 1.0 / 6) / 2), 1e-9);
    vls_dataset_free(d);
}

/* every point of each texture ray reads the ray's texel */
static void test_texture_rays(void **state)
{
    (void)state;
    vld_dataset *d = make_template(12, 8, 1);
    vlp_op op = make_op(VLP_TEXTURE, d);
    const double us[] = {0.1, 0.27, 0.45, 0.6, 0.72, 0.9}, vs[] = {0.12, 0.3, 0.62, 0.85};
    for (vlenum type = VL_SPHERICAL; type <= VL_PLANEZ2; type++) {
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 4; j++) {
                double o[3], dir[3], c[3] = {0.5, 0.5, 0.5};
                vlp_texture_ray(type, us[i], vs[j], o, dir);
                near(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2], 1, 1e-12);
                double len;
                if (type == VL_SPHERICAL) {
                    len = sqrt(3.0) / 2;
                    double e[3] = {o[0] - 0.5, o[1] - 0.5, o[2] - 0.5};
                    near(sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), len, 1e-12);
                } else if (type == VL_CYLINDRICAL) {
                    len = sqrt(2.0) / 2;
                    c[1] = o[1];
                    near(hypot(o[0] - 0.5, o[2] - 0.5), len, 1e-12);
                } else if (type == VL_BOX) {
                    len = sqrt((o[0] - 0.5) * (o[0] - 0.5) + (o[1] - 0.5) * (o[1] - 0.5) +
                               (o[2] - 0.5) * (o[2] - 0.5));
                    double m = fmax(fabs(o[0] - 0.5), fmax(fabs(o[1] - 0.5), fabs(o[2] - 0.5)));
                    near(m, 0.5, 1e-12);                   /* on the cube */
                } else {
                    len = 1;
                    for (int a = 0; a < 3; a++)
                        c[a] = o[a] + dir[a];
                }
                /* the segment ends at the centre, the axis, or the far face */
                near3(c, o[0] + len * dir[0], o[1] + len * dir[1], o[2] + len * dir[2], 1e-12);
                const double ss[] = {0, 0.3, 0.6, 0.95};
                for (int k = 0; k < 4; k++) {
                    double s = ss[k] * len;
                    near(tex(&op, type, o[0] + s * dir[0], o[1] + s * dir[1], o[2] + s * dir[2]),
                         lin(d, us[i], vs[j]), 1e-9);
                }
            }
    }
    double o[3], dir[3];
    vlp_texture_ray(0, 0.5, 0.5, o, dir);
    near3(dir, 0, 0, 0, 0);
    vls_dataset_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_curves),
        cmocka_unit_test(test_lathe),
        cmocka_unit_test(test_sweep_line),
        cmocka_unit_test(test_sweep_curves),
        cmocka_unit_test(test_sweep_volume),
        cmocka_unit_test(test_texture_planes),
        cmocka_unit_test(test_texture_round),
        cmocka_unit_test(test_texture_rays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
