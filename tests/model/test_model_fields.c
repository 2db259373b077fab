/*
 * test_model_fields.c - the core field commands through the API, voxelised and
 * read back, against values computed here from their definitions:
 *
 *   vlSet          constants, later calls overriding, undefined fields 0,
 *                  and Figure 8.8's field function (tolerance 0: exact)
 *   vlDataset      every filter: nearest voxel by distance to the centres,
 *                  trilinear reproducing a linear ramp (with the clamp to
 *                  the edge voxels), Catmull-Rom interpolating at the
 *                  voxel centres and matching the textbook Catmull-Rom
 *                  and cubic B-spline formulas between them, the default
 *                  filter, vlDataset called from a field function
 *                  (tolerance 1e-9)
 *   normalisation  raw values, the header's [min,max] -> [nmin,nmax], and
 *                  the data's own range onto [0,1] (tolerance 1e-12); the
 *                  filter set in the scene block, copied by the object;
 *                  0 outside the unit domain (vlBoundary reaches it)
 *   vlMapping/vlMap ramp and lookup tables below the first knot, on each
 *                  knot, between and above the last, k = 3 and k = 2 with
 *                  every j, knots given out of order, the data copied,
 *                  errors leaving the program unchanged (exact)
 *
 * Objects have no transforms, so the world points voxelised are the
 * object-space points p the definitions use.
 */
#include <math.h>
#include <stdint.h>

#include "model_util.h"

#define TOL 1e-9

/* ---- vlSet ----------------------------------------------------------------- */

/* Figure 8.8: blue on the left half, red growing with y */
static void fig88(vlvector p, void *misc)
{
    (void)misc;
    if (p[0] < 0.5)
        vlSet(VL_B, 1.);
    else
        vlSet(VL_B, 0.);
    vlSet(VL_R, p[1]);
}

static void test_set(void **state)
{
    (void)state;
    const char *a = vlt_path("set.vlb"), *b = vlt_path("fig88.vlb");
    mu_begin();
    vlSet(VL_O, 1.);
    assert_vlerror(ERR_OUTSIDESCOPE);                 /* scope 6, not a scene block */
    mu_vox_unit(VL_O | VL_R | VL_G | VL_F, 5, a);
    vlObject();
    vlSet(VL_O | VL_R, 0.25);
    assert_vlerror(ERR_OK);
    vlSet(VL_R, 0.75);                                /* a later call wins */
    vlSet(VL_F, -2.5);
    vlSet(0, 1.);
    assert_vlerror(ERR_BADPARAMS);                    /* no field */
    vlSet(VL_G | 0x400, 9.);
    assert_vlerror(ERR_BADPARAMS);                    /* an unknown bit: nothing set */
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(a, &r);
    assert_int_equal(r.k, 4);
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 5; j++)
            for (int i = 0; i < 5; i++) {
                assert_true(mu_at(&r, i, j, k, 0) == 0.25);
                assert_true(mu_at(&r, i, j, k, 1) == 0.75);
                assert_true(mu_at(&r, i, j, k, 2) == 0);     /* never defined */
                assert_true(mu_at(&r, i, j, k, 3) == -2.5);
            }
    mu_vlb_free(&r);

    /* at the current sample in a field function; 8 points a side (i/7)
     * never sit on x = 1/2 */
    mu_begin();
    mu_vox_unit(VL_R | VL_B, 8, b);
    vlObject();
    vlFunction(VL_R | VL_B, fig88, NULL);
    assert_vlerror(ERR_OK);
    vlEnd();
    mu_finish();
    mu_vlb_read(b, &r);
    for (int k = 0; k < 8; k++)
        for (int j = 0; j < 8; j++)
            for (int i = 0; i < 8; i++) {
                double x = mu_coord(0, 1, 8, i), y = mu_coord(0, 1, 8, j);
                assert_true(mu_at(&r, i, j, k, 0) == y);
                assert_true(mu_at(&r, i, j, k, 1) == (x < 0.5 ? 1 : 0));
            }
    mu_vlb_free(&r);
}

/* ---- datasets ----------------------------------------------------------------- */

typedef struct vol {
    int dim[3];
    double *v;
} vol;

static double vox(const vol *d, int i, int j, int k)
{
    i = i < 0 ? 0 : i >= d->dim[0] ? d->dim[0] - 1 : i;
    j = j < 0 ? 0 : j >= d->dim[1] ? d->dim[1] - 1 : j;
    k = k < 0 ? 0 : k >= d->dim[2] ? d->dim[2] - 1 : k;
    return d->v[((size_t)k * d->dim[1] + j) * d->dim[0] + i];
}

static vol make_random(int x, int y, int z, uint32_t seed, double scale)
{
    vol d = {{x, y, z}, malloc(sizeof(double) * x * y * z)};
    assert_non_null(d.v);
    for (int n = 0; n < x * y * z; n++)
        d.v[n] = scale * mu_rnd(&seed);
    return d;
}

static double ramp(double x, double y, double z) { return 1 + 2 * x - 3 * y + 0.5 * z; }

static vol make_ramp(int x, int y, int z)
{
    vol d = {{x, y, z}, malloc(sizeof(double) * x * y * z)};
    assert_non_null(d.v);
    for (int k = 0; k < z; k++)
        for (int j = 0; j < y; j++)
            for (int i = 0; i < x; i++)
                d.v[((size_t)k * y + j) * x + i] = ramp(i, j, k);
    return d;
}

static void save(const vol *d, const char *path) { mu_write_vlb(path, d->dim, 1, VL_DOUBLE, d->v, NULL); }

/* the voxel whose centre (i + 1/2)/n is nearest to u */
static int nearest(double u, int n)
{
    int best = 0;
    for (int i = 1; i < n; i++)
        if (fabs(u - (i + 0.5) / n) < fabs(u - (best + 0.5) / n))
            best = i;
    return best;
}

/* voxel coordinate of unit coordinate u, clamped to the outermost centres */
static double vcoord(double u, int n) { return mu_clamp(u * n - 0.5, 0, n - 1); }

/* textbook 1D Catmull-Rom and uniform cubic B-spline through p0..p3 at t */
static double catmull_rom(const double p[4], double t)
{
    return 0.5 * (2 * p[1] + (-p[0] + p[2]) * t + (2 * p[0] - 5 * p[1] + 4 * p[2] - p[3]) * t * t
                  + (-p[0] + 3 * p[1] - 3 * p[2] + p[3]) * t * t * t);
}

static double bspline(const double p[4], double t)
{
    double s = 1 - t;
    return (s * s * s * p[0] + (3 * t * t * t - 6 * t * t + 4) * p[1]
            + (-3 * t * t * t + 3 * t * t + 3 * t + 1) * p[2] + t * t * t * p[3]) / 6;
}

/* tensor product of a 1D cubic at unit point u (voxel coordinates within
 * [1, n-3] on every axis: no index is clamped) */
static double tricubic(const vol *d, const double u[3], double (*cubic)(const double[4], double))
{
    double x[3], t[3];
    int i0[3];
    for (int a = 0; a < 3; a++) {
        x[a] = u[a] * d->dim[a] - 0.5;
        i0[a] = (int)floor(x[a]);
        t[a] = x[a] - i0[a];
    }
    double plane[4];
    for (int c = 0; c < 4; c++) {
        double line[4];
        for (int b = 0; b < 4; b++) {
            double row[4];
            for (int a = 0; a < 4; a++)
                row[a] = vox(d, i0[0] - 1 + a, i0[1] - 1 + b, i0[2] - 1 + c);
            line[b] = cubic(row, t[0]);
        }
        plane[c] = cubic(line, t[1]);
    }
    return cubic(plane, t[2]);
}

typedef struct ds_arg { vlint id; } ds_arg;

static void dataset_from_function(vlvector p, void *misc)
{
    (void)p;
    vlDataset(VL_KS, ((ds_arg *)misc)->id, VL_FALSE);
}

static void test_dataset_filters(void **state)
{
    (void)state;
    vol d1 = make_random(4, 3, 2, 7u, 10);   /* rough data: a smooth filter cannot fake it */
    vol d2 = make_ramp(5, 4, 3);
    vol d3 = make_random(6, 6, 6, 99u, 10);
    const char *f1 = vlt_path("d1.vlb"), *f2 = vlt_path("d2.vlb"), *f3 = vlt_path("d3.vlb");
    const char *grid = vlt_path("filters_grid.vlb"), *knots = vlt_path("filters_knots.vlb");
    const char *inner = vlt_path("filters_inner.vlb");
    save(&d1, f1);
    save(&d2, f2);
    save(&d3, f3);
    ds_arg arg = {1};

    mu_begin();
    vlLoad(1, (char *)f1);
    assert_vlerror(ERR_OK);
    vlLoad(2, (char *)f2);
    vlLoad(3, (char *)f3);
    assert_vlerror(ERR_OK);
    /* 8 points a side (i/7): never on a boundary between two cells */
    mu_vox_unit(VL_O | VL_R | VL_KD | VL_KS, 8, grid);
    /* D1's voxel centres */
    double c1[3] = {0.5 / 4, 0.5 / 3, 0.5 / 2}, c2[3] = {3.5 / 4, 2.5 / 3, 1.5 / 2};
    mu_vox(VL_G, c1, c2, 4, 3, 2, VL_DOUBLE, VL_BIG, -1e6, 1e6, knots);
    /* D3 at voxel coordinates 1, 1.5, ..., 3: centres and half-way points */
    double i1[3] = {1.5 / 6, 1.5 / 6, 1.5 / 6}, i2[3] = {3.5 / 6, 3.5 / 6, 3.5 / 6};
    mu_vox(VL_B | VL_KA, i1, i2, 5, 5, 5, VL_DOUBLE, VL_LITTLE, -1e6, 1e6, inner);
    vlObject();
    vlDataset(VL_KD, 2, VL_FALSE);                    /* the default filter: linear */
    vlInterpolationType(VL_NN, 0, 0);
    assert_vlerror(ERR_OK);
    vlDataset(VL_O, 1, VL_FALSE);
    assert_vlerror(ERR_OK);
    vlFunction(VL_KS, dataset_from_function, &arg);   /* inherits NN */
    vlInterpolationType(VL_LINEAR, 0, 0);
    vlDataset(VL_R, 2, VL_FALSE);
    vlInterpolationType(VL_CUBIC, 0, 0.5);            /* Catmull-Rom */
    vlDataset(VL_G, 1, VL_FALSE);
    vlDataset(VL_B, 3, VL_FALSE);
    vlInterpolationType(VL_CUBIC, 1, 0);              /* cubic B-spline */
    vlDataset(VL_KA, 3, VL_FALSE);
    vlInterpolationType(42, 0, 0);
    assert_vlerror(ERR_BADPARAMS);
    vlDataset(VL_N, 77, VL_FALSE);
    assert_vlerror(ERR_BADID);
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(grid, &r);
    assert_int_equal(r.k, 4);                         /* O R KD KS */
    for (int k = 0; k < 8; k++)
        for (int j = 0; j < 8; j++)
            for (int i = 0; i < 8; i++) {
                double u[3] = {mu_coord(0, 1, 8, i), mu_coord(0, 1, 8, j), mu_coord(0, 1, 8, k)};
                double nn = vox(&d1, nearest(u[0], 4), nearest(u[1], 3), nearest(u[2], 2));
                double lin = ramp(vcoord(u[0], 5), vcoord(u[1], 4), vcoord(u[2], 3));
                MU_NEAR(mu_at(&r, i, j, k, 0), nn, 0, "NN (%g %g %g)", u[0], u[1], u[2]);
                MU_NEAR(mu_at(&r, i, j, k, 1), lin, TOL, "linear (%g %g %g)", u[0], u[1], u[2]);
                MU_NEAR(mu_at(&r, i, j, k, 2), lin, TOL, "default filter (%g %g %g)", u[0], u[1], u[2]);
                MU_NEAR(mu_at(&r, i, j, k, 3), nn, 0, "vlDataset in a function (%g %g %g)", u[0], u[1], u[2]);
            }
    mu_vlb_free(&r);

    mu_vlb_read(knots, &r);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 4; i++)
                MU_NEAR(mu_at(&r, i, j, k, 0), vox(&d1, i, j, k), TOL, "Catmull-Rom knot %d %d %d", i, j, k);
    mu_vlb_free(&r);

    mu_vlb_read(inner, &r);
    assert_int_equal(r.k, 2);                         /* B KA */
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 5; j++)
            for (int i = 0; i < 5; i++) {
                double u[3] = {mu_coord(i1[0], i2[0], 5, i), mu_coord(i1[1], i2[1], 5, j),
                               mu_coord(i1[2], i2[2], 5, k)};
                MU_NEAR(mu_at(&r, i, j, k, 0), tricubic(&d3, u, catmull_rom), TOL, "Catmull-Rom %d %d %d", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 1), tricubic(&d3, u, bspline), TOL, "B-spline %d %d %d", i, j, k);
            }
    mu_vlb_free(&r);
    free(d1.v);
    free(d2.v);
    free(d3.v);
}

/* A field function running a field function: the inner one's
 * vlInterpolationType is its own, and the outer one's filter is back
 * when it returns (eval.c gives it back only there). */
static void inner_nn(vlvector p, void *misc)
{
    (void)p, (void)misc;
    vlInterpolationType(VL_NN, 0, 0);
    vlDataset(VL_KD, 1, VL_FALSE);
}

static void outer_linear(vlvector p, void *misc)
{
    (void)p, (void)misc;
    vlInterpolationType(VL_LINEAR, 0, 0);
    vlFunction(VL_KD, inner_nn, NULL);
    vlDataset(VL_KS, 2, VL_FALSE);
}

static void test_nested_function_filters(void **state)
{
    (void)state;
    vol d1 = make_random(4, 3, 2, 3u, 10), d2 = make_ramp(5, 4, 3);
    const char *f1 = vlt_path("n1.vlb"), *f2 = vlt_path("n2.vlb"), *grid = vlt_path("nested.vlb");
    save(&d1, f1);
    save(&d2, f2);
    mu_begin();
    vlLoad(1, (char *)f1);
    vlLoad(2, (char *)f2);
    assert_vlerror(ERR_OK);
    mu_vox_unit(VL_KD | VL_KS | VL_KA, 8, grid);
    vlObject();
    vlInterpolationType(VL_NN, 0, 0);
    vlFunction(VL_KD | VL_KS, outer_linear, NULL);
    vlDataset(VL_KA, 2, VL_FALSE);   /* after the functions: the object's filter, NN */
    vlEnd();
    mu_finish();
    mu_vlb r;
    mu_vlb_read(grid, &r);
    for (int k = 0; k < 8; k++)
        for (int j = 0; j < 8; j++)
            for (int i = 0; i < 8; i++) {
                double u[3] = {mu_coord(0, 1, 8, i), mu_coord(0, 1, 8, j), mu_coord(0, 1, 8, k)};
                double nn1 = vox(&d1, nearest(u[0], 4), nearest(u[1], 3), nearest(u[2], 2));
                double nn2 = vox(&d2, nearest(u[0], 5), nearest(u[1], 4), nearest(u[2], 3));
                double lin = ramp(vcoord(u[0], 5), vcoord(u[1], 4), vcoord(u[2], 3));
                /* the channels in field order: KA KD KS */
                MU_NEAR(mu_at(&r, i, j, k, 0), nn2, 0, "object NN (%g %g %g)", u[0], u[1], u[2]);
                MU_NEAR(mu_at(&r, i, j, k, 1), nn1, 0, "inner NN (%g %g %g)", u[0], u[1], u[2]);
                MU_NEAR(mu_at(&r, i, j, k, 2), lin, TOL, "outer linear (%g %g %g)", u[0], u[1], u[2]);
            }
    mu_vlb_free(&r);
    free(d1.v);
    free(d2.v);
}

static void test_dataset_normalise(void **state)
{
    (void)state;
    /* uint8 with a header range [10, 60] -> [-1, 3]; doubles without one */
    int dim4[3] = {3, 2, 2};
    uint8_t raw[12];
    uint32_t seed = 5;
    for (int n = 0; n < 12; n++)
        raw[n] = (uint8_t)(10 + 50 * mu_rnd(&seed));
    const double range[4] = {10, 60, -1, 3};
    vol d1 = make_random(4, 3, 2, 11u, 10);
    double lo = INFINITY, hi = -INFINITY;
    for (int n = 0; n < 24; n++)
        lo = fmin(lo, d1.v[n]), hi = fmax(hi, d1.v[n]);
    const char *f4 = vlt_path("d4.vlb"), *f1 = vlt_path("d1n.vlb");
    const char *o4 = vlt_path("norm4.vlb"), *o1 = vlt_path("norm1.vlb");
    mu_write_vlb(f4, dim4, 1, VL_UINT8, raw, range);
    save(&d1, f1);

    mu_begin();
    vlLoad(4, (char *)f4);
    vlLoad(1, (char *)f1);
    assert_vlerror(ERR_OK);
    double a1[3] = {0.5 / 3, 0.5 / 2, 0.5 / 2}, a2[3] = {2.5 / 3, 1.5 / 2, 1.5 / 2};
    mu_vox(VL_O | VL_R, a1, a2, 3, 2, 2, VL_DOUBLE, VL_LITTLE, -1e6, 1e6, o4);
    double b1[3] = {0.5 / 4, 0.5 / 3, 0.5 / 2}, b2[3] = {3.5 / 4, 2.5 / 3, 1.5 / 2};
    mu_vox(VL_G | VL_B, b1, b2, 4, 3, 2, VL_DOUBLE, VL_LITTLE, -1e6, 1e6, o1);
    vlInterpolationType(VL_NN, 0, 0);                 /* in the scene: objects opened later copy it */
    assert_vlerror(ERR_OK);
    vlObject();
    vlDataset(VL_O, 4, VL_FALSE);
    vlDataset(VL_R, 4, VL_TRUE);
    vlDataset(VL_G, 1, VL_TRUE);
    vlDataset(VL_B, 1, VL_FALSE);
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(o4, &r);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < 3; i++) {
                double v = raw[(k * 2 + j) * 3 + i];
                MU_NEAR(mu_at(&r, i, j, k, 0), v, 0, "raw %d %d %d", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 1), -1 + (v - 10) * 4 / 50, 1e-12, "normalised %d %d %d", i, j, k);
            }
    mu_vlb_free(&r);
    mu_vlb_read(o1, &r);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 4; i++) {
                double v = vox(&d1, i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 0), (v - lo) / (hi - lo), 1e-12, "data range %d %d %d", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 1), v, 0, "raw %d %d %d", i, j, k);
            }
    mu_vlb_free(&r);
    free(d1.v);
}

/* A dataset reads 0 outside the unit domain (API.md semantics 12), which
 * the sampled region reaches with vlBoundary; a constant does not. */
static void test_outside_domain(void **state)
{
    (void)state;
    vol d = make_ramp(3, 3, 3);
    const char *f = vlt_path("d_out.vlb"), *out = vlt_path("outside.vlb");
    save(&d, f);
    mu_begin();
    vlLoad(1, (char *)f);
    double a[3] = {-0.75, -0.75, -0.75}, b[3] = {1.75, 1.75, 1.75};
    mu_vox(VL_O | VL_R, a, b, 11, 11, 11, VL_DOUBLE, VL_LITTLE, -1e6, 1e6, out);
    vlObject();
    vlBoundary(2, 2, 2);                              /* samples [-1/2, 3/2]^3 of object space */
    assert_vlerror(ERR_OK);
    vlDataset(VL_O, 1, VL_FALSE);
    vlSet(VL_R, 0.5);
    vlEnd();
    mu_finish();
    mu_vlb r;
    mu_vlb_read(out, &r);
    int zeros = 0;
    for (int k = 0; k < 11; k++)
        for (int j = 0; j < 11; j++)
            for (int i = 0; i < 11; i++) {
                double p[3] = {mu_coord(a[0], b[0], 11, i), mu_coord(a[1], b[1], 11, j), mu_coord(a[2], b[2], 11, k)};
                int region = 1, domain = 1;
                for (int c = 0; c < 3; c++) {
                    region &= p[c] >= -0.5 && p[c] <= 1.5;
                    domain &= p[c] >= 0 && p[c] <= 1;
                }
                double o = domain ? ramp(vcoord(p[0], 3), vcoord(p[1], 3), vcoord(p[2], 3)) : 0;
                zeros += region && !domain;
                MU_NEAR(mu_at(&r, i, j, k, 0), o, TOL, "dataset at (%g %g %g)", p[0], p[1], p[2]);
                MU_NEAR(mu_at(&r, i, j, k, 1), region ? 0.5 : 0, 0, "constant at (%g %g %g)", p[0], p[1], p[2]);
            }
    assert_true(zeros > 100);
    mu_vlb_free(&r);
    free(d.v);
}

/* ---- transfer functions ------------------------------------------------------- */

/* F: the half-integers -2, -1.5, ..., 8 along x (a step function of p, so
 * that knots are hit exactly) */
static double step_f(double x) { return floor(x * 20 + 0.5) * 0.5 - 2; }

static void define_f(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, step_f(p[0]));
}

/* records (x, v1 .. vk) in any order */
static double ramp_data[] = {5, 1, -2, 0.5, 0, 0.2, 4, -1, 2, 0.8, 1, 3};
static double lut_data[] = {4, 7, -7, -1, 1, 2, 1.5, 3, 4, 6, 9, 10};

/* component j (0-based) of a transfer function at x, straight from the
 * chapter's definitions (linear scans, no sorting assumed) */
static double ref_map(const double *data, int k, int n, int ramp_type, int j, double x)
{
    int lo = -1, hi = -1, first = 0, last = 0;   /* knot just below / above x; extremes */
    for (int i = 0; i < n; i++) {
        double xi = data[i * (k + 1)];
        if (xi < data[first * (k + 1)]) first = i;
        if (xi > data[last * (k + 1)]) last = i;
        if (xi <= x && (lo < 0 || xi > data[lo * (k + 1)])) lo = i;
        if (xi > x && (hi < 0 || xi < data[hi * (k + 1)])) hi = i;
    }
    const double *vlo = lo >= 0 ? data + lo * (k + 1) : NULL, *vhi = hi >= 0 ? data + hi * (k + 1) : NULL;
    if (!ramp_type)                               /* lookup: [x_i, x_i+1) -> v_i, below x_1 -> 0 */
        return vlo ? vlo[1 + j] : 0;
    if (!vlo)
        return data[first * (k + 1) + 1 + j];     /* x < x_1 */
    if (!vhi)
        return data[last * (k + 1) + 1 + j];      /* x >= x_n */
    double t = (x - vlo[0]) / (vhi[0] - vlo[0]);
    return vlo[1 + j] + t * (vhi[1 + j] - vlo[1 + j]);
}

static void test_mapping(void **state)
{
    (void)state;
    double rcopy[12], lcopy[12];
    memcpy(rcopy, ramp_data, sizeof rcopy);
    memcpy(lcopy, lut_data, sizeof lcopy);
    const char *out = vlt_path("map.vlb");
    double dup[] = {1, 0, 2, 5, 1, 9};

    mu_begin();
    vlMapping(1, VL_RAMP, 3, 3, rcopy);
    assert_vlerror(ERR_OK);
    vlMapping(2, VL_LOOKUP, 2, 4, lcopy);
    assert_vlerror(ERR_OK);
    vlMapping(1, VL_RAMP, 3, 3, rcopy);
    assert_vlerror(ERR_BADID);                        /* id taken */
    vlMapping(3, VL_RAMP, 1, 3, dup);
    assert_vlerror(ERR_BADPARAMS);                    /* duplicate x */
    vlMapping(3, 9, 1, 1, dup);
    assert_vlerror(ERR_BADPARAMS);                    /* unknown type */
    /* the records were copied: scribbling on them changes nothing */
    for (int i = 0; i < 12; i++)
        rcopy[i] = lcopy[i] = -1000;
    /* 21 points along x: F = -2, -1.5, ..., 8; y and z in the middle */
    mu_vox(VLS_ALLFIELDS & ~VL_F, MU_LO, MU_HI, 21, 1, 1, VL_DOUBLE, VL_LITTLE, -1e6, 1e6, out);
    vlObject();
    vlFunction(VL_F, define_f, NULL);
    vlMap(VL_O, VL_F, 1, 1);
    assert_vlerror(ERR_OK);
    vlMap(VL_R, VL_F, 1, 2);
    vlMap(VL_G, VL_F, 1, 3);
    vlMap(VL_B, VL_F, 2, 1);
    vlMap(VL_KA, VL_F, 2, 2);
    vlMap(VL_KD, VL_G, 2, 2);                         /* another field as the input */
    /* failures change nothing: N and RFR stay 0, KS is only set once */
    vlMap(VL_N, VL_F | VL_R, 1, 1);
    assert_vlerror(ERR_BADPARAMS);                    /* not one field */
    vlMap(VL_N, VL_F, 1, 0);
    assert_vlerror(ERR_BADPARAMS);                    /* j is 1-based */
    vlMap(VL_N, VL_F, 1, 4);
    assert_vlerror(ERR_BADPARAMS);                    /* j > k */
    vlMap(VL_RFR, VL_F, 9, 1);
    assert_vlerror(ERR_BADID);
    vlMap(VL_KS, VL_F, 2, 1);
    vlMap(VL_KS, 0, 2, 1);
    assert_vlerror(ERR_BADPARAMS);                    /* no field */
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    assert_int_equal(r.k, 9);                         /* O R G B KA KD KS N RFR */
    for (int i = 0; i < 21; i++) {
        double x = step_f(mu_coord(0, 1, 21, i));
        double g = ref_map(ramp_data, 3, 3, 1, 2, x);
        double want[9] = {
            ref_map(ramp_data, 3, 3, 1, 0, x), ref_map(ramp_data, 3, 3, 1, 1, x), g,
            ref_map(lut_data, 2, 4, 0, 0, x), ref_map(lut_data, 2, 4, 0, 1, x),
            ref_map(lut_data, 2, 4, 0, 1, g), ref_map(lut_data, 2, 4, 0, 0, x), 0, 0,
        };
        for (int c = 0; c < 9; c++)
            MU_NEAR(mu_at(&r, i, 0, 0, c), want[c], 1e-12, "F = %g, channel %d", x, c);
    }
    /* the test itself: the table covers below, on, between and above */
    assert_true(step_f(0) < -1 && step_f(1) > 6);
    mu_vlb_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_set, mu_reset),
        cmocka_unit_test_teardown(test_dataset_filters, mu_reset),
        cmocka_unit_test_teardown(test_nested_function_filters, mu_reset),
        cmocka_unit_test_teardown(test_dataset_normalise, mu_reset),
        cmocka_unit_test_teardown(test_outside_domain, mu_reset),
        cmocka_unit_test_teardown(test_mapping, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
