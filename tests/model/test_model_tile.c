/*
 * test_model_tile.c - vlTile through the API, voxelised and read back, against
 * the definition (API.md vlTile): the referenced fields, as defined so
 * far, become f(frac(x tx), frac(y ty), frac(z tz)), frac closed at the
 * top (a positive whole number maps to 1), each call composing with the
 * earlier ones.
 *
 * Points are i/16 (17 a side) so that every product with the factors
 * used is exact in binary and the jumps of frac are hit exactly: the
 * comparisons are exact (tolerance 0, or 1e-12 for sums).
 *
 *   once          factors 2, 3, 1.5 on a field F = x + 10 y + 100 z
 *   repeated      tile(2) then tile(3) equals tile(6) for F = x, voxel by
 *                 voxel, and both equal the definition; three calls
 *   which fields  only the fields named are tiled; a dataset tiled; later
 *                 ops read the tiled value
 *   in a function vlTile called from a field function means the same
 *   errors        non-positive factors: ERR_BADPARAMS, no effect
 */
#include "model_util.h"

#define N 17

/* frac with the periods closed at the top */
static double fr(double t)
{
    double f = t - floor(t);
    return f == 0 && t > 0 ? 1 : f;
}

static void xyz(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, p[0] + 10 * p[1] + 100 * p[2]);
}

static void only_x(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, p[0]);
}

static double point(int i) { return mu_coord(0, 1, N, i); }

static void test_once(void **state)
{
    (void)state;
    const char *out = vlt_path("once.vlb");
    mu_begin();
    mu_vox_unit(VL_F, N, out);
    vlObject();
    vlFunction(VL_F, xyz, NULL);
    vlTile(VL_F, 2, 3, 1.5);
    assert_vlerror(ERR_OK);
    vlTile(VL_F, 0, 1, 1);
    assert_vlerror(ERR_BADPARAMS);
    vlTile(VL_F, 1, -2, 1);
    assert_vlerror(ERR_BADPARAMS);
    vlTile(VL_F, 1, 1, 0);
    assert_vlerror(ERR_BADPARAMS);
    vlTile(0, 2, 2, 2);
    assert_vlerror(ERR_BADPARAMS);
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double want = fr(2 * point(i)) + 10 * fr(3 * point(j)) + 100 * fr(1.5 * point(k));
                MU_NEAR(mu_at(&r, i, j, k, 0), want, 1e-12, "(%d %d %d)", i, j, k);
            }
    mu_vlb_free(&r);
}

/* F = x tiled by each factor of t[0..n-1] in turn along x, voxelised */
static void tiled_x(const char *out, const double *t, int n)
{
    mu_begin();
    mu_vox(VL_F, MU_LO, MU_HI, N, 2, 2, VL_DOUBLE, VL_LITTLE, -10, 10, out);
    vlObject();
    vlFunction(VL_F, only_x, NULL);
    for (int i = 0; i < n; i++)
        vlTile(VL_F, t[i], 1, 1);
    vlEnd();
    mu_finish();
}

static void test_repeated(void **state)
{
    (void)state;
    const char *a = vlt_path("t23.vlb"), *b = vlt_path("t6.vlb"), *c = vlt_path("t222.vlb");
    const double t23[2] = {2, 3}, t6[1] = {6}, t222[3] = {2, 2, 2};
    tiled_x(a, t23, 2);
    tiled_x(b, t6, 1);
    tiled_x(c, t222, 3);
    mu_vlb ra, rb, rc;
    mu_vlb_read(a, &ra);
    mu_vlb_read(b, &rb);
    mu_vlb_read(c, &rc);
    assert_int_equal(ra.n, rb.n);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < N; i++) {
                MU_NEAR(mu_at(&ra, i, j, k, 0), mu_at(&rb, i, j, k, 0), 0, "tile(2) tile(3) vs tile(6), x %g", point(i));
                MU_NEAR(mu_at(&rb, i, j, k, 0), fr(6 * point(i)), 0, "tile(6), x %g", point(i));
                MU_NEAR(mu_at(&rc, i, j, k, 0), fr(8 * point(i)), 0, "tile(2) three times, x %g", point(i));
            }
    /* the test can tell: tile(6) differs from one tile(2) somewhere */
    assert_true(fr(6 * point(1)) != fr(2 * point(1)));
    mu_vlb_free(&ra);
    mu_vlb_free(&rb);
    mu_vlb_free(&rc);
}

static void twice_f(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlSet(VL_G, 2 * vlField(VL_F));
}

static void copy_to_r(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_R, p[0] + 10 * p[1] + 100 * p[2]);
}

static void test_which_fields(void **state)
{
    (void)state;
    /* a dataset of 4 voxels along x, 0 1 2 3, read through the linear filter */
    int dim[3] = {4, 1, 1};
    double v[4] = {0, 1, 2, 3};
    const char *ds = vlt_path("tile_ds.vlb"), *out = vlt_path("fields.vlb");
    mu_write_vlb(ds, dim, 1, VL_DOUBLE, v, NULL);
    mu_begin();
    vlLoad(1, (char *)ds);
    mu_vox_unit(VL_O | VL_R | VL_G | VL_F, N, out);
    vlObject();
    vlFunction(VL_F, xyz, NULL);
    vlFunction(VL_R, copy_to_r, NULL);
    vlDataset(VL_O, 1, VL_FALSE);
    vlTile(VL_R | VL_O, 4, 4, 4);                     /* F keeps its definition */
    vlTile(VL_F, 2, 2, 2);
    vlFunction(VL_G, twice_f, NULL);                  /* reads the tiled F */
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double x = point(i), y = point(j), z = point(k);
                double o = mu_clamp(fr(4 * x) * 4 - 0.5, 0, 3);
                double rr = fr(4 * x) + 10 * fr(4 * y) + 100 * fr(4 * z);
                double f = fr(2 * x) + 10 * fr(2 * y) + 100 * fr(2 * z);
                MU_NEAR(mu_at(&r, i, j, k, 0), o, 1e-12, "tiled dataset (%d %d %d)", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 1), rr, 1e-12, "R tiled by 4 (%d %d %d)", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 2), 2 * f, 1e-12, "G = 2 F after the tile (%d %d %d)", i, j, k);
                MU_NEAR(mu_at(&r, i, j, k, 3), f, 1e-12, "F tiled by 2 only (%d %d %d)", i, j, k);
            }
    mu_vlb_free(&r);
}

static void tile_from_function(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlTile(VL_F, 2, 3, 1.5);
}

static void test_in_function(void **state)
{
    (void)state;
    const char *out = vlt_path("infn.vlb");
    mu_begin();
    mu_vox_unit(VL_F, N, out);
    vlObject();
    vlFunction(VL_F, xyz, NULL);
    vlFunction(VL_F, tile_from_function, NULL);
    vlEnd();
    mu_finish();
    mu_vlb r;
    mu_vlb_read(out, &r);
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double want = fr(2 * point(i)) + 10 * fr(3 * point(j)) + 100 * fr(1.5 * point(k));
                MU_NEAR(mu_at(&r, i, j, k, 0), want, 1e-12, "(%d %d %d)", i, j, k);
            }
    mu_vlb_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_once, mu_reset),
        cmocka_unit_test_teardown(test_repeated, mu_reset),
        cmocka_unit_test_teardown(test_which_fields, mu_reset),
        cmocka_unit_test_teardown(test_in_function, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
