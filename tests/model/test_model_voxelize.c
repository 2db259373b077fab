/*
 * test_model_voxelize.c - vlVoxelize (API.md semantics 9 and the VLB
 * format), the files read back with the parser of model_util.h:
 *
 *   types and orders  every voxel type in both byte orders: the header
 *                     lines (magic, dims, k, type, order, cells, min max =
 *                     the type's range for integers or [min, max] for
 *                     floats, nmin nmax = [min, max]), and every raw byte
 *                     (built here from the expected value and the order);
 *                     integers map [min, max] onto the type's range,
 *                     rounded (|stored - exact| <= 1/2, ends exact),
 *                     values outside [min, max] clamped; float stores the
 *                     clamped value rounded to float, double exactly
 *   channels          several fields are channels in field-bit order
 *   the box           world points v1 + i (v2 - v1)/(dim - 1), dim = 1
 *                     the middle, corners in either order, 0 where no
 *                     object is, a transformed object sampled in world
 *                     space (exact)
 *   round trip        vlVoxelize -> vlLoad -> vlDataset(..., VL_TRUE) ->
 *                     vlVoxelize gives the values back (1e-12 to the
 *                     decoded values; uint8 within half a step of the
 *                     original field, float within float rounding)
 *   threads           a field function reading and writing fields gives
 *                     the same bytes with VL_THREADS=1 and VL_THREADS=2
 *   errors            bad descriptions, scope, the struct copied
 */
#include <stdatomic.h>

#include "model_util.h"

/* O = 2x - 1/2: [-1/2, 3/2] along x, so [min, max] = [-1/4, 5/4] clamps
 * both ends and keeps the inside */
static void ramp_x(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, 2 * p[0] - 0.5);
}

static void type_range(vlenum t, double *lo, double *hi)
{
    switch (t) {
    case VL_UINT8: *lo = 0, *hi = 255; break;
    case VL_INT8: *lo = -128, *hi = 127; break;
    case VL_UINT16: *lo = 0, *hi = 65535; break;
    case VL_INT16: *lo = -32768, *hi = 32767; break;
    case VL_UINT32: *lo = 0, *hi = 4294967295.0; break;
    case VL_INT32: *lo = -2147483648.0, *hi = 2147483647.0; break;
    default: *lo = 0, *hi = 0; break;
    }
}

/* the bytes of integer value q (two's complement) of n bytes in an order */
static void int_bytes(double q, size_t n, int big, unsigned char *b)
{
    uint64_t u = (uint64_t)(int64_t)q;
    for (size_t i = 0; i < n; i++)
        b[big ? n - 1 - i : i] = (unsigned char)(u >> (8 * i));
}

static void float_bytes(const void *x, size_t n, int big, unsigned char *b)
{
    uint64_t u = 0;
    if (n == 4) {
        uint32_t w;
        memcpy(&w, x, 4);
        u = w;
    } else {
        memcpy(&u, x, 8);
    }
    for (size_t i = 0; i < n; i++)
        b[big ? n - 1 - i : i] = (unsigned char)(u >> (8 * i));
}

#define TX 8                                          /* points along x: i/7 */

static void test_types_and_orders(void **state)
{
    (void)state;
    const double lo_v = -0.25, hi_v = 1.25;
    char names[16][64];
    mu_begin();
    for (int t = VL_UINT8; t <= VL_DOUBLE; t++)
        for (int e = 0; e < 2; e++) {
            char *n = names[(t - VL_UINT8) * 2 + e];
            snprintf(n, 64, "type_%s_%s.vlb", mu_type_name((vlenum)t), e ? "big" : "little");
            mu_vox(VL_O, MU_LO, MU_HI, TX, 2, 3, (vlenum)t, e ? VL_BIG : VL_LITTLE, lo_v, hi_v, vlt_path(n));
        }
    vlObject();
    vlFunction(VL_O, ramp_x, NULL);
    vlEnd();
    mu_finish();

    for (int t = VL_UINT8; t <= VL_DOUBLE; t++)
        for (int e = 0; e < 2; e++) {
            const char *name = names[(t - VL_UINT8) * 2 + e];
            mu_vlb r;
            mu_vlb_read(vlt_path(name), &r);
            int is_float = t == VL_FLOAT || t == VL_DOUBLE;
            double lo, hi;
            type_range((vlenum)t, &lo, &hi);
            /* the header, line by line */
            assert_int_equal(r.n_lines, 8);
            assert_string_equal(r.lines[0], "VLIB.1");
            assert_string_equal(r.lines[1], "8 2 3");
            assert_string_equal(r.lines[2], "1");
            assert_string_equal(r.lines[3], mu_type_name((vlenum)t));
            assert_string_equal(r.lines[4], e ? "big" : "little");
            double c[3], mm[2], nm[2];
            char extra;
            assert_int_equal(sscanf(r.lines[5], "%lf %lf %lf %c", &c[0], &c[1], &c[2], &extra), 3);
            assert_true(c[0] > 0 && c[1] > 0 && c[2] > 0);
            assert_int_equal(sscanf(r.lines[6], "%lf %lf %c", &mm[0], &mm[1], &extra), 2);
            assert_int_equal(sscanf(r.lines[7], "%lf %lf %c", &nm[0], &nm[1], &extra), 2);
            assert_true(mm[0] == (is_float ? lo_v : lo) && mm[1] == (is_float ? hi_v : hi));
            assert_true(nm[0] == lo_v && nm[1] == hi_v);
            /* every value and its bytes */
            for (int k = 0; k < 3; k++)
                for (int j = 0; j < 2; j++)
                    for (int i = 0; i < TX; i++) {
                        double v = mu_clamp(2 * mu_coord(0, 1, TX, i) - 0.5, lo_v, hi_v);
                        double got = mu_at(&r, i, j, k, 0);
                        unsigned char want[8];
                        const unsigned char *raw = r.raw + ((size_t)(k * 2 + j) * TX + i) * r.tsize;
                        if (t == VL_DOUBLE) {
                            MU_NEAR(got, v, 0, "%s x %d", name, i);
                            float_bytes(&v, 8, e, want);
                        } else if (t == VL_FLOAT) {
                            float f = (float)v;
                            MU_NEAR(got, f, 0, "%s x %d", name, i);
                            float_bytes(&f, 4, e, want);
                        } else {
                            double exact = lo + (v - lo_v) / (hi_v - lo_v) * (hi - lo);
                            if (v == lo_v || v == hi_v)
                                MU_NEAR(got, exact, 0, "%s x %d (clamped end)", name, i);
                            else
                                MU_NEAR(got, exact, 0.5 + 1e-6, "%s x %d (rounded)", name, i);
                            assert_true(got == floor(got));
                            int_bytes(got, r.tsize, e, want);
                        }
                        if (memcmp(raw, want, r.tsize) != 0) {
                            print_error("%s x %d: raw bytes differ\n", name, i);
                            fail();
                        }
                    }
            mu_vlb_free(&r);
        }
}

/* ---- channels --------------------------------------------------------------------- */

static void test_channels(void **state)
{
    (void)state;
    const char *some = vlt_path("ch_some.vlb"), *all = vlt_path("ch_all.vlb");
    mu_begin();
    mu_vox(VL_F | VL_KA | VL_O | VL_B, MU_LO, MU_HI, 2, 2, 2, VL_DOUBLE, VL_BIG, -100, 100, some);
    mu_vox(VLS_ALLFIELDS, MU_LO, MU_HI, 2, 2, 2, VL_FLOAT, VL_LITTLE, -100, 100, all);
    vlObject();
    for (int f = 0; f < 10; f++)
        vlSet(1 << f, 0.5 + f);                       /* field f holds f + 1/2 */
    vlEnd();
    mu_finish();
    mu_vlb r;
    mu_vlb_read(some, &r);
    assert_int_equal(r.k, 4);
    const double order[4] = {0.5, 3.5, 4.5, 9.5};     /* O, B, KA, F */
    for (int n = 0; n < 8; n++)
        for (int c = 0; c < 4; c++)
            assert_true(r.v[n * 4 + c] == order[c]);
    mu_vlb_free(&r);
    mu_vlb_read(all, &r);
    assert_int_equal(r.k, 10);
    for (int n = 0; n < 8; n++)
        for (int c = 0; c < 10; c++)
            assert_true(r.v[n * 10 + c] == 0.5 + c);
    mu_vlb_free(&r);
}

/* ---- the box ----------------------------------------------------------------------- */

static void xyz(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, p[0] + 10 * p[1] + 100 * p[2]);
}

static void test_box(void **state)
{
    (void)state;
    const char *mid = vlt_path("box_mid.vlb"), *centre = vlt_path("box_centre.vlb");
    const char *wide = vlt_path("box_wide.vlb"), *moved = vlt_path("box_moved.vlb");
    const char *reversed = vlt_path("box_reversed.vlb");
    double m1[3] = {0.2, 0, 0.4}, m2[3] = {0.6, 1, 0.8};
    double w1[3] = {-1, -1, -1}, w2[3] = {2, 2, 2};
    mu_begin();
    mu_vox(VL_O, m1, m2, 1, 3, 1, VL_DOUBLE, VL_LITTLE, -1e3, 1e3, mid);
    mu_vox(VL_O, m1, m2, 1, 1, 1, VL_DOUBLE, VL_LITTLE, -1e3, 1e3, centre);
    mu_vox(VL_O | VL_F, w1, w2, 6, 6, 6, VL_DOUBLE, VL_LITTLE, -1e3, 1e3, wide);
    mu_vox(VL_O, MU_HI, MU_LO, 5, 5, 5, VL_DOUBLE, VL_LITTLE, -1e3, 1e3, reversed);
    vlObject();
    vlFunction(VL_O, xyz, NULL);
    vlSet(VL_F, 1);
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(mid, &r);
    assert_int_equal(r.n, 3);
    for (int j = 0; j < 3; j++)
        MU_NEAR(r.v[j], 0.4 + 10 * (0.5 * j) + 100 * 0.6, 1e-12, "dim 1 in x and z, y %d", j);
    mu_vlb_free(&r);
    mu_vlb_read(centre, &r);
    MU_NEAR(r.v[0], 0.4 + 10 * 0.5 + 100 * 0.6, 1e-12, "dim 1 1 1");
    mu_vlb_free(&r);
    /* -1, -0.4, 0.2, 0.8, 1.4, 2: only 0.2 and 0.8 are inside the object */
    mu_vlb_read(wide, &r);
    int inside = 0;
    for (int k = 0; k < 6; k++)
        for (int j = 0; j < 6; j++)
            for (int i = 0; i < 6; i++) {
                double p[3] = {mu_coord(-1, 2, 6, i), mu_coord(-1, 2, 6, j), mu_coord(-1, 2, 6, k)};
                int in = i >= 2 && i <= 3 && j >= 2 && j <= 3 && k >= 2 && k <= 3;
                inside += in;
                MU_NEAR(mu_at(&r, i, j, k, 0), in ? p[0] + 10 * p[1] + 100 * p[2] : 0, 1e-12, "O at %d %d %d", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 1), in ? 1 : 0, 0, "F at %d %d %d", i, j, k);
            }
    assert_int_equal(inside, 8);
    mu_vlb_free(&r);

    /* corners the other way round: point 0 is v1 = (1,1,1) */
    mu_vlb_read(reversed, &r);
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 5; j++)
            for (int i = 0; i < 5; i++) {
                double p[3] = {mu_coord(1, 0, 5, i), mu_coord(1, 0, 5, j), mu_coord(1, 0, 5, k)};
                MU_NEAR(mu_at(&r, i, j, k, 0), p[0] + 10 * p[1] + 100 * p[2], 1e-12, "reversed box %d %d %d", i, j, k);
            }
    mu_vlb_free(&r);

    /* an object scaled by (2, 4, 1) and moved by (1, 0, -1): world
     * [1,3] x [0,4] x [-1,0]; p = ((x-1)/2, y/4, z+1) */
    double b1[3] = {0, -1, -1.5}, b2[3] = {4, 5, 0.5};
    mu_begin();
    mu_vox(VL_O, b1, b2, 9, 7, 5, VL_DOUBLE, VL_LITTLE, -1e3, 1e3, moved);
    vlObject();
    vlScale(2, 4, 1);
    vlTranslate(1, 0, -1);
    vlFunction(VL_O, xyz, NULL);
    vlEnd();
    mu_finish();
    mu_vlb_read(moved, &r);
    inside = 0;
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 7; j++)
            for (int i = 0; i < 9; i++) {
                double x = mu_coord(0, 4, 9, i), y = mu_coord(-1, 5, 7, j), z = mu_coord(-1.5, 0.5, 5, k);
                double p[3] = {(x - 1) / 2, y / 4, z + 1};
                int in = p[0] >= 0 && p[0] <= 1 && p[1] >= 0 && p[1] <= 1 && p[2] >= 0 && p[2] <= 1;
                inside += in;
                MU_NEAR(mu_at(&r, i, j, k, 0), in ? p[0] + 10 * p[1] + 100 * p[2] : 0, 1e-9,
                        "world (%g %g %g)", x, y, z);
            }
    assert_true(inside > 20);
    mu_vlb_free(&r);
}

/* ---- round trip ---------------------------------------------------------------------- */

static double smooth_o(const double p[3]) { return -1 + 4 * (0.5 + 0.5 * sin(3 * p[0] + 2 * p[1] - p[2])); }
static double smooth_r(const double p[3]) { return p[0] * p[1] + p[2]; }

static void smooth(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, smooth_o(p));
    vlSet(VL_R, smooth_r(p));
}

#define RT 9

static void test_round_trip(void **state)
{
    (void)state;
    const char *q = vlt_path("rt_u8.vlb"), *fl = vlt_path("rt_float.vlb"), *back = vlt_path("rt_back.vlb");
    mu_begin();
    mu_vox(VL_O | VL_R, MU_LO, MU_HI, RT, RT, RT, VL_UINT8, VL_BIG, -1, 3, q);
    mu_vox(VL_O | VL_R, MU_LO, MU_HI, RT, RT, RT, VL_FLOAT, VL_BIG, -1, 3, fl);
    vlObject();
    vlFunction(VL_O | VL_R, smooth, NULL);
    vlEnd();
    mu_finish();

    /* the loaded volumes' voxel centres (i + 1/2)/9 placed on the points
     * i/8 they were sampled at: scale 9/8, move by -1/16 */
    const double a = RT / (RT - 1.0), b = -0.5 / (RT - 1);
    mu_begin();
    vlLoad(1, (char *)q);                             /* two channels: ids 1 and 2 */
    assert_vlerror(ERR_OK);
    vlLoad(3, (char *)fl);                            /* ids 3 and 4 */
    assert_vlerror(ERR_OK);
    vlvector D, V;
    vlDatasetDim(2, D, V);
    assert_vlerror(ERR_OK);
    assert_true(D[0] == RT && D[1] == RT && D[2] == RT);
    mu_vox(VL_O | VL_R | VL_G | VL_B, MU_LO, MU_HI, RT, RT, RT, VL_DOUBLE, VL_LITTLE, -10, 10, back);
    vlObject();
    vlScale(a, a, a);
    vlTranslate(b, b, b);
    vlInterpolationType(VL_NN, 0, 0);
    vlDataset(VL_O, 1, VL_TRUE);
    vlDataset(VL_R, 2, VL_TRUE);
    vlDataset(VL_G, 3, VL_TRUE);
    vlDataset(VL_B, 4, VL_TRUE);
    vlEnd();
    mu_finish();

    mu_vlb rq, rf, rb;
    mu_vlb_read(q, &rq);
    mu_vlb_read(fl, &rf);
    mu_vlb_read(back, &rb);
    for (int k = 0; k < RT; k++)
        for (int j = 0; j < RT; j++)
            for (int i = 0; i < RT; i++) {
                double p[3] = {mu_coord(0, 1, RT, i), mu_coord(0, 1, RT, j), mu_coord(0, 1, RT, k)};
                double want[2] = {mu_clamp(smooth_o(p), -1, 3), mu_clamp(smooth_r(p), -1, 3)};
                for (int c = 0; c < 2; c++) {
                    double decoded = -1 + mu_at(&rq, i, j, k, c) / 255 * 4;
                    MU_NEAR(mu_at(&rb, i, j, k, c), decoded, 1e-12, "uint8 channel %d at %d %d %d", c, i, j, k);
                    MU_NEAR(mu_at(&rb, i, j, k, c), want[c], 2.0 / 255 + 1e-9, "uint8 vs field %d at %d %d %d", c, i, j, k);
                    MU_NEAR(mu_at(&rb, i, j, k, 2 + c), mu_at(&rf, i, j, k, c), 1e-12, "float channel %d at %d %d %d", c, i, j, k);
                    MU_NEAR(mu_at(&rb, i, j, k, 2 + c), want[c], 4e-7, "float vs field %d at %d %d %d", c, i, j, k);
                }
            }
    mu_vlb_free(&rq);
    mu_vlb_free(&rf);
    mu_vlb_free(&rb);
}

/* ---- threads ------------------------------------------------------------------------- */

static atomic_int n_bad;

static void geometry(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, sin(5 * p[0]) * cos(3 * p[1]) + p[2] * p[2]);
}

/* reads R, F and its own O, writes O and G; a bad call's error must stay
 * in this thread's flag */
static void shade(vlvector p, void *misc)
{
    (void)misc;
    double r = vlField(VL_R), f = vlField(VL_F);
    vlSet(VL_O, r * f);
    vlField(VL_O | VL_G);
    if (vlError() != ERR_BADPARAMS)
        atomic_fetch_add(&n_bad, 1);
    vlSet(VL_G, vlField(VL_O) + p[0]);
    if (vlError() != ERR_OK)
        atomic_fetch_add(&n_bad, 1);
}

static void threads_scene(const char *threads, const char *out)
{
    mu_begin();
    mu_vox(VL_O | VL_G | VL_F, MU_LO, MU_HI, 24, 24, 24, VL_FLOAT, VL_LITTLE, -10, 10, out);
    vlObject();
    vlSet(VL_R, 0.3);
    vlFunction(VL_F, geometry, NULL);
    vlFunction(VL_O | VL_G, shade, NULL);
    vlEnd();
    setenv("VL_THREADS", threads, 1);                 /* read when the scene voxelises */
    mu_finish();
}

static void test_threads(void **state)
{
    (void)state;
    const char *one = vlt_path("thr1.vlb"), *two = vlt_path("thr2.vlb");
    char *saved = getenv("VL_THREADS") ? strdup(getenv("VL_THREADS")) : NULL;
    atomic_store(&n_bad, 0);
    threads_scene("1", one);
    threads_scene("2", two);
    if (saved) {
        setenv("VL_THREADS", saved, 1);
        free(saved);
    } else {
        unsetenv("VL_THREADS");
    }
    assert_int_equal(atomic_load(&n_bad), 0);
    size_t n1, n2;
    char *a = vlt_read_file(one, &n1), *b = vlt_read_file(two, &n2);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(n1, n2);
    assert_true(memcmp(a, b, n1) == 0);
    free(a);
    free(b);
    mu_vlb r;
    mu_vlb_read(two, &r);
    for (int k = 0; k < 24; k++)
        for (int j = 0; j < 24; j++)
            for (int i = 0; i < 24; i++) {
                double p[3] = {mu_coord(0, 1, 24, i), mu_coord(0, 1, 24, j), mu_coord(0, 1, 24, k)};
                double f = sin(5 * p[0]) * cos(3 * p[1]) + p[2] * p[2], o = 0.3 * f;
                MU_NEAR(mu_at(&r, i, j, k, 0), o, 1e-6, "O at %d %d %d", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 1), o + p[0], 1e-6, "G at %d %d %d", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 2), f, 1e-6, "F at %d %d %d", i, j, k);
            }
    mu_vlb_free(&r);
}

/* ---- errors ---------------------------------------------------------------------------- */

static void test_errors(void **state)
{
    (void)state;
    char name[640];
    snprintf(name, sizeof name, "%s", vlt_path("copied.vlb"));
    const char *other = vlt_path("not_written.vlb");
    vlvoxelize good = {.fields = VL_O, .v1 = {0, 0, 0}, .v2 = {1, 1, 1}, .min = 0, .max = 1,
                       .dim = {3, 4, 5}, .type = VL_UINT8, .endian = VL_LITTLE, .filename = name};
    vlvoxelize v;
    vlInit();
    vlVoxelize(&good);
    assert_vlerror(ERR_OUTSIDESCOPE);                 /* scope 2: not the top block */
    vlScene();
    vlVoxelize(NULL);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.dim[1] = 0;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.fields = 0;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.filename = NULL;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.type = 0;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.type = VL_DOUBLE + 1;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.endian = 0;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    v = good, v.endian = 3;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    /* the struct and its file name are copied */
    v = good;
    vlVoxelize(&v);
    assert_vlerror(ERR_OK);
    v.dim[0] = 7;
    snprintf(name, sizeof name, "%s", other);
    vlObject();
    vlVoxelize(&good);
    assert_vlerror(ERR_OUTSIDESCOPE);                 /* not in an object block */
    vlSet(VL_O, 0.25);
    vlEnd();
    mu_finish();
    snprintf(name, sizeof name, "%s", vlt_path("copied.vlb"));
    mu_vlb r;
    mu_vlb_read(name, &r);
    assert_true(r.dim[0] == 3 && r.dim[1] == 4 && r.dim[2] == 5);
    for (size_t n = 0; n < r.n; n++)
        assert_true(r.v[n] == 64);                    /* 0.25 of [0, 1] on 0..255: 63.75 rounded */
    mu_vlb_free(&r);
    assert_null(vlt_read_file(other, NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_types_and_orders, mu_reset),
        cmocka_unit_test_teardown(test_channels, mu_reset),
        cmocka_unit_test_teardown(test_box, mu_reset),
        cmocka_unit_test_teardown(test_round_trip, mu_reset),
        cmocka_unit_test_teardown(test_threads, mu_reset),
        cmocka_unit_test_teardown(test_errors, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
