/*
 * test_mapping.c - transfer functions (model/mapping.c): linear ramps and
 * lookup tables below the first knot, on each knot, between knots and
 * above the last; records given out of order; duplicates, NaN and bad
 * arguments rejected; several output components; large tables.
 */
#include <math.h>

#include "testutil.h"
#include "model/eval.h"
#include "model/sweep.h"

/* (x, v1, v2) records, deliberately out of order */
static const double REC[] = {
    2.0, 20.0, -2.0,
    0.0, 0.0, 5.0,
    1.0, 10.0, 1.0,
    4.0, 40.0, 3.0,
};

static vls_mapping *make(vlenum type)
{
    vls_mapping *m = NULL;
    assert_int_equal(vlp_mapping_make(type, 2, 4, REC, &m), ERR_OK);
    assert_non_null(m);
    return m;
}

static void test_sorted(void **state)
{
    (void)state;
    vls_mapping *m = make(VL_RAMP);
    assert_int_equal(m->n, 4);
    assert_int_equal(m->k, 2);
    const double x[] = {0, 1, 2, 4}, v[] = {0, 5, 10, 1, 20, -2, 40, 3};
    for (int i = 0; i < 4; i++)
        assert_true(m->x[i] == x[i]);
    for (int i = 0; i < 8; i++)
        assert_true(m->v[i] == v[i]);
    vls_mapping_free(m);
}

static void test_ramp(void **state)
{
    (void)state;
    vls_mapping *m = make(VL_RAMP);
    /* below the first knot and above the last: the end values */
    assert_true(vlp_map_value(m, 0, -3) == 0);
    assert_true(vlp_map_value(m, 1, -3) == 5);
    assert_true(vlp_map_value(m, 0, 9) == 40);
    assert_true(vlp_map_value(m, 1, 9) == 3);
    /* on each knot: its own values */
    const double x[] = {0, 1, 2, 4}, v0[] = {0, 10, 20, 40}, v1[] = {5, 1, -2, 3};
    for (int i = 0; i < 4; i++) {
        assert_true(vlp_map_value(m, 0, x[i]) == v0[i]);
        assert_true(vlp_map_value(m, 1, x[i]) == v1[i]);
    }
    /* between knots: linear */
    assert_true(fabs(vlp_map_value(m, 0, 0.25) - 2.5) < 1e-12);
    assert_true(fabs(vlp_map_value(m, 1, 0.25) - 4.0) < 1e-12);
    assert_true(fabs(vlp_map_value(m, 1, 1.5) - (-0.5)) < 1e-12);
    assert_true(fabs(vlp_map_value(m, 0, 3.0) - 30.0) < 1e-12);
    assert_true(fabs(vlp_map_value(m, 1, 3.0) - 0.5) < 1e-12);
    /* NaN lies in no range */
    assert_true(vlp_map_value(m, 0, NAN) == 0);
    vls_mapping_free(m);
}

static void test_lookup(void **state)
{
    (void)state;
    vls_mapping *m = make(VL_LOOKUP);
    /* (-inf, x1): the implicit zero vector */
    assert_true(vlp_map_value(m, 0, -1e30) == 0);
    assert_true(vlp_map_value(m, 1, -0.001) == 0);
    /* [x_i, x_i+1) gives v_i, on the knot included */
    assert_true(vlp_map_value(m, 1, 0.0) == 5);
    assert_true(vlp_map_value(m, 1, 0.999) == 5);
    assert_true(vlp_map_value(m, 0, 1.0) == 10);
    assert_true(vlp_map_value(m, 1, 1.0) == 1);
    assert_true(vlp_map_value(m, 0, 1.7) == 10);
    assert_true(vlp_map_value(m, 0, 2.0) == 20);
    assert_true(vlp_map_value(m, 1, 3.99) == -2);
    /* [x_n, inf): v_n */
    assert_true(vlp_map_value(m, 0, 4.0) == 40);
    assert_true(vlp_map_value(m, 1, 1e30) == 3);
    assert_true(vlp_map_value(m, 0, NAN) == 0);
    vls_mapping_free(m);
}

static void test_single_knot(void **state)
{
    (void)state;
    const double rec[] = {0.5, 7};
    vls_mapping *m;
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 1, rec, &m), ERR_OK);
    assert_true(vlp_map_value(m, 0, -1) == 7 && vlp_map_value(m, 0, 0.5) == 7 && vlp_map_value(m, 0, 2) == 7);
    vls_mapping_free(m);
    assert_int_equal(vlp_mapping_make(VL_LOOKUP, 1, 1, rec, &m), ERR_OK);
    assert_true(vlp_map_value(m, 0, 0.4) == 0 && vlp_map_value(m, 0, 0.5) == 7 && vlp_map_value(m, 0, 9) == 7);
    vls_mapping_free(m);
}

/* a 256-entry table given in reverse: every knot and every midpoint */
static void test_large(void **state)
{
    (void)state;
    enum { N = 256 };
    double rec[2 * N];
    for (int i = 0; i < N; i++) {
        rec[2 * (N - 1 - i)] = i;
        rec[2 * (N - 1 - i) + 1] = i * i;
    }
    vls_mapping *ramp, *lut;
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, N, rec, &ramp), ERR_OK);
    assert_int_equal(vlp_mapping_make(VL_LOOKUP, 1, N, rec, &lut), ERR_OK);
    for (int i = 0; i < N; i++) {
        assert_true(vlp_map_value(ramp, 0, i) == (double)i * i);
        assert_true(vlp_map_value(lut, 0, i) == (double)i * i);
        if (i + 1 < N) {
            double mid = (i * i + (i + 1.0) * (i + 1)) / 2;
            assert_true(fabs(vlp_map_value(ramp, 0, i + 0.5) - mid) < 1e-9);
            assert_true(vlp_map_value(lut, 0, i + 0.5) == (double)i * i);
        }
    }
    vls_mapping_free(ramp);
    vls_mapping_free(lut);
}

static void test_rejected(void **state)
{
    (void)state;
    vls_mapping *m = NULL;
    const double dup[] = {1, 0, 2, 5, 1, 9};           /* x = 1 twice */
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 3, dup, &m), ERR_BADPARAMS);
    const double zeros[] = {0.0, 1, -0.0, 2};          /* 0 and -0 are the same input */
    assert_int_equal(vlp_mapping_make(VL_LOOKUP, 1, 2, zeros, &m), ERR_BADPARAMS);
    const double nan[] = {0, 1, NAN, 2};
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 2, nan, &m), ERR_BADPARAMS);
    const double inf[] = {0, 1, INFINITY, 2};
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 2, inf, &m), ERR_BADPARAMS);
    /* values may be anything; only x is checked */
    const double nanv[] = {0, NAN, 1, 2};
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 2, nanv, &m), ERR_OK);
    vls_mapping_free(m);
    m = NULL;
    assert_int_equal(vlp_mapping_make(VL_RAMP, 0, 2, REC, &m), ERR_BADPARAMS);
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 0, REC, &m), ERR_BADPARAMS);
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 2, NULL, &m), ERR_BADPARAMS);
    assert_int_equal(vlp_mapping_make(0, 1, 2, REC, &m), ERR_BADPARAMS);
    assert_int_equal(vlp_mapping_make(7, 1, 2, REC, &m), ERR_BADPARAMS);
    assert_null(m);
}

/* every allocation failure reports ERR_INSUFFICIENTMEMORY and leaks nothing */
static void test_no_memory(void **state)
{
    (void)state;
    for (long k = 1; k <= 4; k++) {
        vls_mapping *m = NULL;
        vl_alloc_fail_at(k);
        vlenum e = vlp_mapping_make(VL_RAMP, 2, 4, REC, &m);
        vl_alloc_fail_at(0);
        assert_int_equal(e, ERR_INSUFFICIENTMEMORY);
        assert_null(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sorted),
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_lookup),
        cmocka_unit_test(test_single_knot),
        cmocka_unit_test(test_large),
        cmocka_unit_test(test_rejected),
        cmocka_unit_test(test_no_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
