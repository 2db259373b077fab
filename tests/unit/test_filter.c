/*
 * test_filter.c - the reconstruction filters of data/filter.c against
 * independent computations: nearest voxel by cell, polynomial data that a
 * filter must reproduce exactly, knots of interpolating splines, clamping
 * at the faces, zero outside the domain, and gradients against analytic
 * slopes and finite differences of vld_sample.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "testutil.h"
#include "data/dataset.h"
#include "util/util.h"

static const vld_filter NN = {VL_NN, 0, 0};
static const vld_filter LINEAR = {VL_LINEAR, 0, 0};
static const vld_filter CATMULL_ROM = {VL_CUBIC, 0, 0.5};
static const vld_filter MITCHELL = {VL_CUBIC, 1.0 / 3, 1.0 / 3};
static const vld_filter BSPLINE = {VL_CUBIC, 1, 0};

/* deterministic numbers in [0, 1) */
static uint32_t seed = 12345;
static double rnd(void)
{
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / 16777216.0;
}

typedef double (*voxel_fn)(int i, int j, int k, int c);

/* A dataset of `type` with dim and kc channels, channel `channel` used,
 * voxel values fn(i, j, k, c). */
static vld_dataset make(const int dim[3], int kc, vlenum type, voxel_fn fn, int channel)
{
    vld_store *s;
    assert_int_equal(vld_store_new(&s, dim, kc, type), ERR_OK);
    size_t n = 0;
    for (int k = 0; k < dim[2]; k++)
        for (int j = 0; j < dim[1]; j++)
            for (int i = 0; i < dim[0]; i++)
                for (int c = 0; c < kc; c++, n++) {
                    double v = fn(i, j, k, c); /* integers go through int64_t: wrap, not UB */
                    switch (type) {
                    case VL_UINT8: ((uint8_t *)s->data)[n] = (uint8_t)(int64_t)v; break;
                    case VL_INT8: ((int8_t *)s->data)[n] = (int8_t)(int64_t)v; break;
                    case VL_UINT16: ((uint16_t *)s->data)[n] = (uint16_t)(int64_t)v; break;
                    case VL_INT16: ((int16_t *)s->data)[n] = (int16_t)(int64_t)v; break;
                    case VL_UINT32: ((uint32_t *)s->data)[n] = (uint32_t)(int64_t)v; break;
                    case VL_INT32: ((int32_t *)s->data)[n] = (int32_t)(int64_t)v; break;
                    case VL_FLOAT: ((float *)s->data)[n] = (float)v; break;
                    default: ((double *)s->data)[n] = v; break;
                    }
                }
    vld_dataset d;
    vld_dataset_init(&d, s, channel);
    return d;
}

/* unit coordinate of voxel coordinate x on an axis of n voxels */
static double unit(double x, int n) { return (x + 0.5) / n; }

/* a random point whose voxel coordinates lie in [lo, n-1-lo] on each axis */
static void random_inner(const int dim[3], double lo, double p[3], double x[3])
{
    for (int a = 0; a < 3; a++) {
        x[a] = lo + rnd() * (dim[a] - 1 - 2 * lo);
        p[a] = unit(x[a], dim[a]);
    }
}

/* ---- data ---------------------------------------------------------------- */

static double f_noise(int i, int j, int k, int c)
{
    uint32_t h = (uint32_t)(i * 73856093) ^ (uint32_t)(j * 19349663) ^ (uint32_t)(k * 83492791)
                 ^ (uint32_t)(c * 2654435761u);
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return h % 256;
}
/* linear: 3 + 2i - j + 0.5k, channel 1 another ramp */
static double ramp(double x, double y, double z) { return 3 + 2 * x - y + 0.5 * z; }
static double f_ramp(int i, int j, int k, int c) { return c ? 100 - 3 * i + 4 * j : ramp(i, j, k); }
/* multilinear (in the span of 1, x, y, z, xy, yz, xz, xyz) */
static double tri(double x, double y, double z) { return (1 + x) * (2 - y) * (3 + z) + x; }
static double f_tri(int i, int j, int k, int c) { (void)c; return tri(i, j, k); }
static double f_const(int i, int j, int k, int c) { (void)i; (void)j; (void)k; (void)c; return 7; }
static double f_quad(int i, int j, int k, int c) { (void)c; return i * i - 2.0 * j * j + 0.25 * k * k + i * j; }

/* ---- nearest neighbour ---------------------------------------------------- */

static void test_nn_nearest(void **state)
{
    (void)state;
    int dim[3] = {4, 3, 5};
    vld_dataset d = make(dim, 1, VL_UINT8, f_noise, 0);
    for (int t = 0; t < 2000; t++) {
        double p[3];
        int idx[3];
        for (int a = 0; a < 3; a++) {
            p[a] = rnd();
            idx[a] = (int)floor(p[a] * dim[a]);    /* cell [i/n, (i+1)/n) holds p */
        }
        assert_true(vld_sample(&d, &NN, p) == f_noise(idx[0], idx[1], idx[2], 0));
    }
    /* the far faces belong to the last voxel */
    double p[3] = {1, 1, 1};
    assert_true(vld_sample(&d, &NN, p) == f_noise(3, 2, 4, 0));
    vld_store_release(d.store);
}

static void test_nn_gradient(void **state)
{
    (void)state;
    int dim[3] = {5, 4, 3};
    vld_dataset d = make(dim, 1, VL_DOUBLE, f_ramp, 0);
    /* central (one-sided at the edges) differences of a ramp are its slope
     * in voxels, times voxels per unit */
    for (int t = 0; t < 200; t++) {
        double p[3] = {rnd(), rnd(), rnd()}, g[3];
        vld_gradient(&d, &NN, p, g);
        assert_float_equal(g[0], 2.0 * dim[0], 1e-12);
        assert_float_equal(g[1], -1.0 * dim[1], 1e-12);
        assert_float_equal(g[2], 0.5 * dim[2], 1e-12);
    }
    vld_store_release(d.store);
}

/* ---- trilinear ------------------------------------------------------------ */

static void test_linear_exact_at_centres(void **state)
{
    (void)state;
    int dim[3] = {5, 4, 3};
    vld_dataset d = make(dim, 1, VL_UINT8, f_noise, 0);
    for (int k = 0; k < dim[2]; k++)
        for (int j = 0; j < dim[1]; j++)
            for (int i = 0; i < dim[0]; i++) {
                double p[3] = {unit(i, dim[0]), unit(j, dim[1]), unit(k, dim[2])};
                assert_float_equal(vld_sample(&d, &LINEAR, p), f_noise(i, j, k, 0), 1e-12);
                assert_float_equal(vld_voxel(&d, i, j, k), f_noise(i, j, k, 0), 0);
            }
    vld_store_release(d.store);
}

static void test_linear_reproduces_multilinear(void **state)
{
    (void)state;
    int dim[3] = {6, 5, 4};
    vld_dataset r = make(dim, 1, VL_DOUBLE, f_ramp, 0);
    vld_dataset m = make(dim, 1, VL_DOUBLE, f_tri, 0);
    for (int t = 0; t < 2000; t++) {
        double p[3], x[3];
        random_inner(dim, 0, p, x);
        assert_float_equal(vld_sample(&r, &LINEAR, p), ramp(x[0], x[1], x[2]), 1e-11);
        assert_float_equal(vld_sample(&m, &LINEAR, p), tri(x[0], x[1], x[2]), 1e-11);
    }
    vld_store_release(r.store);
    vld_store_release(m.store);
}

static void test_linear_channels_and_2d(void **state)
{
    (void)state;
    /* channel 1 of an interleaved two-channel store, an image (Z = 1) */
    int dim[3] = {7, 3, 1};
    vld_dataset d = make(dim, 2, VL_INT16, f_ramp, 1);
    for (int t = 0; t < 500; t++) {
        double p[3], x[3], g[3];
        random_inner(dim, 0, p, x);
        p[2] = rnd();
        assert_float_equal(vld_sample(&d, &LINEAR, p), 100 - 3 * x[0] + 4 * x[1], 1e-11);
        vld_gradient(&d, &LINEAR, p, g);
        assert_float_equal(g[0], -3.0 * dim[0], 1e-9);
        assert_float_equal(g[1], 4.0 * dim[1], 1e-9);
        assert_float_equal(g[2], 0, 0);
    }
    vld_store_release(d.store);
}

static void test_linear_gradient(void **state)
{
    (void)state;
    int dim[3] = {6, 5, 4};
    vld_dataset r = make(dim, 1, VL_FLOAT, f_ramp, 0);
    vld_dataset n = make(dim, 1, VL_UINT8, f_noise, 0);
    int checked = 0;
    for (int t = 0; t < 2000; t++) {
        double p[3], x[3], g[3];
        random_inner(dim, 0, p, x);
        /* the analytic slope of the ramp: d/du = (dv/dx) (dx/du) = slope X */
        vld_gradient(&r, &LINEAR, p, g);
        assert_float_equal(g[0], 2.0 * dim[0], 1e-9);
        assert_float_equal(g[1], -1.0 * dim[1], 1e-9);
        assert_float_equal(g[2], 0.5 * dim[2], 1e-9);
        /* central differences at the eight corner voxels (one-sided at the
         * edges), interpolated trilinearly: computed here from the voxels */
        int i0[3];
        double t3[3];
        for (int a = 0; a < 3; a++) {
            double xa = x[a] < 0 ? 0 : x[a] > dim[a] - 1 ? dim[a] - 1 : x[a];
            i0[a] = (int)xa < dim[a] - 1 ? (int)xa : dim[a] - 2;
            t3[a] = xa - i0[a];
        }
        double want[3] = {0, 0, 0};
        for (int c = 0; c < 8; c++) {
            int v[3] = {i0[0] + (c & 1), i0[1] + (c >> 1 & 1), i0[2] + (c >> 2 & 1)};
            double w = 1;
            for (int a = 0; a < 3; a++)
                w *= (c >> a & 1) ? t3[a] : 1 - t3[a];
            for (int a = 0; a < 3; a++) {
                int lo[3] = {v[0], v[1], v[2]}, hi[3] = {v[0], v[1], v[2]};
                lo[a] = v[a] > 0 ? v[a] - 1 : 0;
                hi[a] = v[a] < dim[a] - 1 ? v[a] + 1 : dim[a] - 1;
                double cd = (f_noise(hi[0], hi[1], hi[2], 0) - f_noise(lo[0], lo[1], lo[2], 0)) / (hi[a] - lo[a]);
                want[a] += w * cd * dim[a];
            }
        }
        vld_gradient(&n, &LINEAR, p, g);
        for (int a = 0; a < 3; a++)
            assert_float_equal(g[a], want[a], 1e-6 * (1 + fabs(want[a])));
        checked++;
    }
    assert_true(checked == 2000);
    vld_store_release(r.store);
    vld_store_release(n.store);
}

/* ---- cubic ------------------------------------------------------------------ */

static void test_catmull_rom_interpolates(void **state)
{
    (void)state;
    int dim[3] = {5, 6, 4};
    vld_dataset d = make(dim, 1, VL_UINT8, f_noise, 0);
    for (int k = 0; k < dim[2]; k++)
        for (int j = 0; j < dim[1]; j++)
            for (int i = 0; i < dim[0]; i++) {
                double p[3] = {unit(i, dim[0]), unit(j, dim[1]), unit(k, dim[2])};
                assert_float_equal(vld_sample(&d, &CATMULL_ROM, p), f_noise(i, j, k, 0), 1e-9);
            }
    vld_store_release(d.store);
}

static void test_cubic_reproduces_linear(void **state)
{
    (void)state;
    /* B + 2C = 1 splines reproduce linear data where their 4x4x4 stencil
     * lies inside the volume (beyond it indices clamp to the edges) */
    int dim[3] = {7, 6, 8};
    vld_dataset d = make(dim, 1, VL_DOUBLE, f_ramp, 0);
    const vld_filter *fs[2] = {&CATMULL_ROM, &MITCHELL};
    for (int t = 0; t < 1000; t++) {
        double p[3], x[3], g[3];
        random_inner(dim, 1, p, x);
        for (int m = 0; m < 2; m++) {
            assert_float_equal(vld_sample(&d, fs[m], p), ramp(x[0], x[1], x[2]), 1e-10);
            vld_gradient(&d, fs[m], p, g);
            assert_float_equal(g[0], 2.0 * dim[0], 1e-9);
            assert_float_equal(g[1], -1.0 * dim[1], 1e-9);
            assert_float_equal(g[2], 0.5 * dim[2], 1e-9);
        }
    }
    vld_store_release(d.store);
}

static void test_catmull_rom_reproduces_quadratics(void **state)
{
    (void)state;
    int dim[3] = {7, 6, 8};
    vld_dataset d = make(dim, 1, VL_DOUBLE, f_quad, 0);
    for (int t = 0; t < 1000; t++) {
        double p[3], x[3];
        random_inner(dim, 1, p, x);
        double want = x[0] * x[0] - 2 * x[1] * x[1] + 0.25 * x[2] * x[2] + x[0] * x[1];
        assert_float_equal(vld_sample(&d, &CATMULL_ROM, p), want, 1e-9);
    }
    vld_store_release(d.store);
}

static void test_mitchell_smooths_but_keeps_constants(void **state)
{
    (void)state;
    int dim[3] = {5, 5, 5};
    vld_dataset n = make(dim, 1, VL_UINT8, f_noise, 0);
    vld_dataset c = make(dim, 1, VL_INT8, f_const, 0);
    double worst = 0;
    for (int k = 0; k < dim[2]; k++)
        for (int j = 0; j < dim[1]; j++)
            for (int i = 0; i < dim[0]; i++) {
                double p[3] = {unit(i, dim[0]), unit(j, dim[1]), unit(k, dim[2])};
                worst = fmax(worst, fabs(vld_sample(&n, &MITCHELL, p) - f_noise(i, j, k, 0)));
            }
    assert_true(worst > 1);          /* B > 0: not interpolating */
    const vld_filter *fs[3] = {&CATMULL_ROM, &MITCHELL, &BSPLINE};
    for (int t = 0; t < 500; t++) {
        double p[3] = {rnd(), rnd(), rnd()};   /* margins included */
        for (int m = 0; m < 3; m++)
            assert_float_equal(vld_sample(&c, fs[m], p), 7, 1e-12);
    }
    vld_store_release(n.store);
    vld_store_release(c.store);
}

static void test_cubic_gradient(void **state)
{
    (void)state;
    /* central differences of a quadratic are its exact derivative at the
     * voxels, and that derivative is linear, which every B + 2C = 1 spline
     * (and the linear filter) reproduces: where the stencil and its
     * neighbours lie inside, the gradient is the analytic derivative */
    int dim[3] = {9, 8, 10};
    vld_dataset d = make(dim, 1, VL_DOUBLE, f_quad, 0);
    const vld_filter *fs[4] = {&CATMULL_ROM, &MITCHELL, &BSPLINE, &LINEAR};
    for (int t = 0; t < 300; t++) {
        double p[3], x[3], g[3];
        random_inner(dim, 2, p, x);
        for (int m = 0; m < 4; m++) {
            vld_gradient(&d, fs[m], p, g);
            assert_float_equal(g[0], (2 * x[0] + x[1]) * dim[0], 1e-8);
            assert_float_equal(g[1], (-4 * x[1] + x[0]) * dim[1], 1e-8);
            assert_float_equal(g[2], 0.5 * x[2] * dim[2], 1e-8);
        }
    }
    vld_store_release(d.store);
}

/* ---- faces and outside ------------------------------------------------ */

static void test_clamp_near_faces(void **state)
{
    (void)state;
    int dim[3] = {4, 5, 6};
    vld_dataset d = make(dim, 1, VL_UINT8, f_noise, 0);
    const vld_filter *fs[4] = {&NN, &LINEAR, &CATMULL_ROM, &MITCHELL};
    for (int t = 0; t < 300; t++) {
        double x[3], p[3];
        random_inner(dim, 0, p, x);
        for (int a = 0; a < 3; a++) {
            double edge[2] = {unit(0, dim[a]), unit(dim[a] - 1, dim[a])};
            double margin[2] = {rnd() * edge[0], edge[1] + rnd() * (1 - edge[1])};
            for (int side = 0; side < 2; side++) {
                double pe[3], pm[3], g[3];
                memcpy(pe, p, sizeof pe);
                memcpy(pm, p, sizeof pm);
                pe[a] = edge[side];
                pm[a] = side ? (t % 7 ? margin[1] : 1) : (t % 7 ? margin[0] : 0);
                for (int m = 0; m < 4; m++) {
                    assert_float_equal(vld_sample(&d, fs[m], pm), vld_sample(&d, fs[m], pe), 1e-9);
                    /* the reconstruction is clamped: so is its gradient */
                    double ge[3];
                    vld_gradient(&d, fs[m], pm, g);
                    vld_gradient(&d, fs[m], pe, ge);
                    for (int b = 0; b < 3; b++)
                        assert_float_equal(g[b], ge[b], 1e-9);
                }
            }
        }
    }
    vld_store_release(d.store);
}

static void test_zero_outside(void **state)
{
    (void)state;
    int dim[3] = {3, 3, 3};
    vld_dataset d = make(dim, 1, VL_FLOAT, f_const, 0);
    const vld_filter *fs[4] = {&NN, &LINEAR, &CATMULL_ROM, &MITCHELL};
    const double bad[] = {-1e-12, 1 + 1e-12, -5, 7, NAN};
    for (int m = 0; m < 4; m++) {
        double in[3] = {0, 1, 0.5}, g[3];
        assert_float_equal(vld_sample(&d, fs[m], in), 7, 1e-12);
        for (int a = 0; a < 3; a++)
            for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
                double p[3] = {0.5, 0.5, 0.5};
                p[a] = bad[b];
                assert_true(vld_sample(&d, fs[m], p) == 0);
                g[0] = g[1] = g[2] = 1;
                vld_gradient(&d, fs[m], p, g);
                assert_true(g[0] == 0 && g[1] == 0 && g[2] == 0);
            }
    }
    vld_store_release(d.store);
}

/* ---- types and stores --------------------------------------------------- */

static double f_extremes(int i, int j, int k, int c)
{
    (void)j; (void)k; (void)c;
    return i == 0 ? -100 : i == 1 ? 200 : 30000;
}

static void test_types(void **state)
{
    (void)state;
    int dim[3] = {3, 1, 1};
    const vlenum types[] = {VL_UINT8, VL_INT8, VL_UINT16, VL_INT16, VL_UINT32, VL_INT32, VL_FLOAT, VL_DOUBLE};
    const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    const double want[8][3] = {
        {(uint8_t)-100, 200, (uint8_t)30000}, {-100, (int8_t)200, (int8_t)30000},
        {(uint16_t)-100, 200, 30000}, {-100, 200, 30000}, {(uint32_t)-100, 200, 30000},
        {-100, 200, 30000}, {-100, 200, 30000}, {-100, 200, 30000},
    };
    for (int t = 0; t < 8; t++) {
        assert_int_equal(vld_type_size(types[t]), sizes[t]);
        vld_dataset d = make(dim, 1, types[t], f_extremes, 0);
        for (int i = 0; i < 3; i++) {
            double p[3] = {unit(i, 3), 0.5, 0.5};
            assert_float_equal(vld_voxel(&d, i, 0, 0), want[t][i], 0);
            assert_float_equal(vld_sample(&d, &LINEAR, p), want[t][i], 1e-9);
            assert_float_equal(vld_sample(&d, &NN, p), want[t][i], 0);
        }
        assert_float_equal(d.min, fmin(want[t][0], fmin(want[t][1], want[t][2])), 0);
        assert_float_equal(d.max, fmax(want[t][0], fmax(want[t][1], want[t][2])), 0);
        vld_store_release(d.store);
    }
    assert_int_equal(vld_type_size(0), 0);
    assert_int_equal(vld_type_size(99), 0);
}

static void test_store_new_and_refs(void **state)
{
    (void)state;
    vld_store *s = NULL;
    int bad[3] = {2, 0, 2}, big[3] = {1 << 30, 1 << 30, 1 << 30}, ok[3] = {2, 2, 2};
    assert_int_equal(vld_store_new(&s, bad, 1, VL_UINT8), ERR_BADPARAMS);
    assert_int_equal(vld_store_new(&s, ok, 0, VL_UINT8), ERR_BADPARAMS);
    assert_int_equal(vld_store_new(&s, ok, 1, 42), ERR_BADPARAMS);
    assert_int_equal(vld_store_new(&s, big, 1 << 30, VL_DOUBLE), ERR_BADPARAMS);
    assert_null(s);
    for (long n = 1; n <= 2; n++) {
        vl_alloc_fail_at(n);
        assert_int_equal(vld_store_new(&s, ok, 3, VL_FLOAT), ERR_INSUFFICIENTMEMORY);
        assert_null(s);
    }
    vl_alloc_fail_at(0);
    assert_int_equal(vld_store_new(&s, ok, 3, VL_FLOAT), ERR_OK);
    assert_int_equal(s->bytes, 2 * 2 * 2 * 3 * 4);
    assert_int_equal(s->refs, 1);
    vld_store_retain(s);
    assert_int_equal(s->refs, 2);
    vld_store_release(s);
    assert_int_equal(s->refs, 1);
    vld_store_release(s);
    vld_store_release(NULL);

    /* the range of a channel skips NaNs */
    int d1[3] = {4, 1, 1};
    assert_int_equal(vld_store_new(&s, d1, 2, VL_FLOAT), ERR_OK);
    float v[8] = {NAN, 1, -3, 2, 5, NAN, 4, 0};
    memcpy(s->data, v, sizeof v);
    double lo, hi;
    vld_store_range(s, 0, &lo, &hi);
    assert_true(lo == -3 && hi == 5);
    vld_store_range(s, 1, &lo, &hi);
    assert_true(lo == 0 && hi == 2);
    vld_store_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nn_nearest),
        cmocka_unit_test(test_nn_gradient),
        cmocka_unit_test(test_linear_exact_at_centres),
        cmocka_unit_test(test_linear_reproduces_multilinear),
        cmocka_unit_test(test_linear_channels_and_2d),
        cmocka_unit_test(test_linear_gradient),
        cmocka_unit_test(test_catmull_rom_interpolates),
        cmocka_unit_test(test_cubic_reproduces_linear),
        cmocka_unit_test(test_catmull_rom_reproduces_quadratics),
        cmocka_unit_test(test_mitchell_smooths_but_keeps_constants),
        cmocka_unit_test(test_cubic_gradient),
        cmocka_unit_test(test_clamp_near_faces),
        cmocka_unit_test(test_zero_outside),
        cmocka_unit_test(test_types),
        cmocka_unit_test(test_store_new_and_refs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
