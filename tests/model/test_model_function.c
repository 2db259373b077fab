/*
 * test_model_function.c - field functions (vlFunction, vlField) through the API,
 * voxelised and read back (exact comparisons unless said otherwise):
 *
 *   reading and writing   vlField sees the fields the program defined
 *                         before the function (0 for undefined ones), a
 *                         vlSet from the function acts at once (vlField
 *                         reads it back), later ops see what it set
 *   the mask              a vlSet naming a field outside the function's
 *                         mask: ERR_BADPARAMS inside the callback, nothing
 *                         set (not even the allowed fields of the same
 *                         call); vlField of != 1 field: ERR_BADPARAMS and 0;
 *                         the caller's flag is not touched by callbacks
 *   p                     the function gets a copy: a change does not
 *                         reach later ops; the chapter (8.6.7): "any
 *                         changes made will affect only those scalar
 *                         field modelling commands called from the field
 *                         function" - a vlDataset after the change reads
 *                         the changed point (tolerance 1e-9)
 *   scopes                vlField outside a callback: ERR_OUTSIDESCOPE
 *
 * Callbacks run on the voxeliser's worker threads: they never assert,
 * they count into atomics that the test checks afterwards.
 */
#include <stdatomic.h>

#include "model_util.h"

/* ---- reading earlier fields, writing allowed ones ---------------------------- */

static void define_f(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, p[0] + 2 * p[1] - p[2]);
}

static atomic_int n_wrong;     /* callbacks that saw something they should not */

static void combine(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    double r = vlField(VL_R), f = vlField(VL_F), b = vlField(VL_B), o = vlField(VL_O);
    if (vlError() != ERR_OK || b != 0 || o != 0)
        atomic_fetch_add(&n_wrong, 1);
    vlSet(VL_O, r * f);
    /* the set acts at once on the sample: reading it back gives it */
    double o2 = vlField(VL_O);
    vlSet(VL_G, f - r + 1000 * (o2 - r * f));
}

static void after(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlSet(VL_KD, vlField(VL_G) + vlField(VL_KA));
}

static void test_read_write(void **state)
{
    (void)state;
    const char *out = vlt_path("rw.vlb");
    atomic_store(&n_wrong, 0);
    mu_begin();
    mu_vox_unit(VL_O | VL_R | VL_G | VL_B | VL_KA | VL_KD | VL_F, 6, out);
    vlObject();
    vlField(VL_O);
    assert_vlerror(ERR_OUTSIDESCOPE);                 /* scope 10: callbacks only */
    vlSet(VL_R, 0.3);
    vlFunction(VL_F, define_f, NULL);
    assert_vlerror(ERR_OK);
    vlFunction(VL_O | VL_G, combine, NULL);
    vlSet(VL_KA, 0.7);
    vlFunction(VL_KD, after, NULL);
    vlFunction(VL_KD, NULL, NULL);
    assert_vlerror(ERR_BADPARAMS);                    /* no function */
    vlEnd();
    mu_finish();

    assert_int_equal(atomic_load(&n_wrong), 0);
    mu_vlb r;
    mu_vlb_read(out, &r);
    assert_int_equal(r.k, 7);
    for (int k = 0; k < 6; k++)
        for (int j = 0; j < 6; j++)
            for (int i = 0; i < 6; i++) {
                double p[3] = {mu_coord(0, 1, 6, i), mu_coord(0, 1, 6, j), mu_coord(0, 1, 6, k)};
                double f = p[0] + 2 * p[1] - p[2];
                double want[7] = {0.3 * f, 0.3, f - 0.3, 0, 0.7, f - 0.3 + 0.7, f};
                for (int c = 0; c < 7; c++)
                    MU_NEAR(mu_at(&r, i, j, k, c), want[c], 1e-12, "(%g %g %g) channel %d", p[0], p[1], p[2], c);
            }
    mu_vlb_free(&r);
}

/* ---- the mask ------------------------------------------------------------------ */

static atomic_int n_calls, n_bad_set, n_bad_both, n_ok_set, n_bad_field, n_bad_ds;

static void outside_mask(vlvector p, void *misc)
{
    (void)p;
    vlint id = *(vlint *)misc;
    atomic_fetch_add(&n_calls, 1);
    vlSet(VL_R, 1.);                                  /* R is not in the mask */
    if (vlError() == ERR_BADPARAMS)
        atomic_fetch_add(&n_bad_set, 1);
    vlSet(VL_O, 0.5);
    if (vlError() == ERR_OK)
        atomic_fetch_add(&n_ok_set, 1);
    vlSet(VL_O | VL_R, 0.9);                          /* partly outside: sets nothing */
    if (vlError() == ERR_BADPARAMS)
        atomic_fetch_add(&n_bad_both, 1);
    vlDataset(VL_G, id, VL_FALSE);                    /* any field command obeys the mask */
    if (vlError() == ERR_BADPARAMS)
        atomic_fetch_add(&n_bad_ds, 1);
    double a = vlField(VL_O | VL_R);
    int e1 = vlError();
    double b = vlField(0);
    int e2 = vlError();
    if (a == 0 && b == 0 && e1 == ERR_BADPARAMS && e2 == ERR_BADPARAMS)
        atomic_fetch_add(&n_bad_field, 1);
    vlSet(VL_O, 0.5);                                 /* leaves the callback's flag at ERR_OK */
}

static void test_mask(void **state)
{
    (void)state;
    const char *out = vlt_path("mask.vlb"), *ds = vlt_path("mask_ds.vlb");
    int dim[3] = {2, 2, 2};
    double v[8] = {5, 5, 5, 5, 5, 5, 5, 5};
    mu_write_vlb(ds, dim, 1, VL_DOUBLE, v, NULL);
    vlint id = 3;
    atomic_store(&n_calls, 0);
    atomic_store(&n_bad_set, 0);
    atomic_store(&n_bad_both, 0);
    atomic_store(&n_ok_set, 0);
    atomic_store(&n_bad_field, 0);
    atomic_store(&n_bad_ds, 0);

    mu_begin();
    vlLoad(id, (char *)ds);
    assert_vlerror(ERR_OK);
    mu_vox_unit(VL_O | VL_R | VL_G, 5, out);
    vlObject();
    vlSet(VL_R, 0.3);
    vlSet(VL_G, 0.2);
    vlFunction(VL_O, outside_mask, &id);
    vlEnd();
    vlEnd();
    /* the callbacks' errors stay in the callbacks */
    assert_vlerror(ERR_OK);
    vlEnd();

    int calls = atomic_load(&n_calls);
    assert_true(calls >= 125);                        /* every point is inside the object */
    assert_int_equal(atomic_load(&n_bad_set), calls);
    assert_int_equal(atomic_load(&n_ok_set), calls);
    assert_int_equal(atomic_load(&n_bad_both), calls);
    assert_int_equal(atomic_load(&n_bad_ds), calls);
    assert_int_equal(atomic_load(&n_bad_field), calls);
    mu_vlb r;
    mu_vlb_read(out, &r);
    for (size_t n = 0; n < r.n; n += 3) {
        assert_true(r.v[n] == 0.5);                   /* O: the allowed set, not the 0.9 */
        assert_true(r.v[n + 1] == 0.3);               /* R: unchanged */
        assert_true(r.v[n + 2] == 0.2);               /* G: unchanged */
    }
    mu_vlb_free(&r);
}

/* ---- p ---------------------------------------------------------------------------- */

static void mirror_then_dataset(vlvector p, void *misc)
{
    p[0] = 1 - p[0];
    vlDataset(VL_R, *(vlint *)misc, VL_FALSE);
}

static void spoil_p(vlvector p, void *misc)
{
    (void)misc;
    p[0] = p[1] = p[2] = 42;
}

static void read_p(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_G, p[0] + 10 * p[1] + 100 * p[2]);
}

/* A dataset linear in x (4 voxels 0, 1, 2, 3), loaded as id 1, and a
 * voxelisation of R and G at 7 points a side: f1 (mask m1), f2 if any, then read_p. */
static void run_point_scene(const char *out, void (*f1)(vlvector, void *), vlint m1,
                            void (*f2)(vlvector, void *), vlint m2)
{
    int dim[3] = {4, 1, 1};
    double v[4] = {0, 1, 2, 3};
    const char *ds = vlt_path("p_ds.vlb");
    static vlint id = 1;
    mu_write_vlb(ds, dim, 1, VL_DOUBLE, v, NULL);
    mu_begin();
    vlLoad(id, (char *)ds);
    assert_vlerror(ERR_OK);
    mu_vox_unit(VL_R | VL_G, 7, out);
    vlObject();
    vlFunction(m1, f1, &id);
    if (f2)
        vlFunction(m2, f2, &id);
    vlFunction(VL_G, read_p, NULL);
    vlEnd();
    mu_finish();
}

static void test_point_copy(void **state)
{
    (void)state;
    const char *out = vlt_path("p_copy.vlb");
    run_point_scene(out, mirror_then_dataset, VL_R, spoil_p, VL_G);
    mu_vlb r;
    mu_vlb_read(out, &r);
    for (int k = 0; k < 7; k++)
        for (int j = 0; j < 7; j++)
            for (int i = 0; i < 7; i++) {
                double p[3] = {mu_coord(0, 1, 7, i), mu_coord(0, 1, 7, j), mu_coord(0, 1, 7, k)};
                MU_NEAR(mu_at(&r, i, j, k, 1), p[0] + 10 * p[1] + 100 * p[2], 1e-12,
                        "a later function's p (%g %g %g)", p[0], p[1], p[2]);
            }
    mu_vlb_free(&r);
}

static void test_point_commands(void **state)
{
    (void)state;
    const char *out = vlt_path("p_cmd.vlb");
    run_point_scene(out, mirror_then_dataset, VL_R, NULL, 0);
    mu_vlb r;
    mu_vlb_read(out, &r);
    for (int k = 0; k < 7; k++)
        for (int j = 0; j < 7; j++)
            for (int i = 0; i < 7; i++) {
                double p[3] = {mu_coord(0, 1, 7, i), mu_coord(0, 1, 7, j), mu_coord(0, 1, 7, k)};
                /* linear filter along x at the mirrored point, clamped to the edge centres */
                double want = mu_clamp((1 - p[0]) * 4 - 0.5, 0, 3);
                MU_NEAR(mu_at(&r, i, j, k, 0), want, 1e-9, "vlDataset after p[0] = 1 - p[0], p (%g %g %g)",
                        p[0], p[1], p[2]);
            }
    mu_vlb_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_read_write, mu_reset),
        cmocka_unit_test_teardown(test_mask, mu_reset),
        cmocka_unit_test_teardown(test_point_copy, mu_reset),
        cmocka_unit_test_teardown(test_point_commands, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
