/*
 * test_locate.c - the evaluator's object-space point q = M^-1 x of a
 * sample (model/eval.c).  For an object that is only scaled and moved
 * the evaluator multiplies by the diagonal of M^-1 alone
 * (vls_object.inv_diag); q must be the full product's bits all the same,
 * at random points, at points with zero coordinates of either sign, and
 * for translations that put zeros in M^-1.  A rotated object, and an
 * inverse whose move is -0 (the one case where the diagonal's sum could
 * give a zero of the other sign), take the full product
 * (vls_diag_only).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "testutil.h"
#include "api/api.h"
#include "model/eval.h"

static uint32_t seed = 2024;
static double rnd(void)
{
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / 16777216.0;
}

static void constant(vlvector p, void *misc)
{
    (void)p, (void)misc;
    vlSet(VL_O, 0.5);
}

/* The scene's first object after vls_prepare, made by `place` (in its
 * object block). */
static vls_object *object(void (*place)(void))
{
    vlInit();
    vlScene();
    vlObject();
    place();
    vlFunction(VL_O, constant, NULL);
    vlEnd();
    assert_vlerror(ERR_OK);
    assert_true(vls_prepare(vla_g.scene));
    return vla_g.scene->objects[0];
}

static void close_all(void)
{
    vlEnd();
    vlEnd();
}

/* Close what a failed test left open, so that the next starts afresh. */
static int reset(void **state)
{
    (void)state;
    while (vla_g.live)
        vlEnd();
    return 0;
}

/* The sample's q at x against the full product, bit for bit. */
static void same_q(const vls_object *o, const double x[3])
{
    vlp_sample s;
    double q[3];
    vlp_eval_world(&s, o, x, VL_O);
    vl_mat_point(q, &o->inv, x);
    if (memcmp(q, s.q, sizeof q) != 0) {
        print_error("q at (%g %g %g): (%a %a %a), the product (%a %a %a)\n", x[0], x[1], x[2],
                    s.q[0], s.q[1], s.q[2], q[0], q[1], q[2]);
        fail();
    }
}

static void check_points(const vls_object *o)
{
    static const double zeros[] = {0.0, -0.0};
    for (int i = 0; i < 2000; i++) {
        double x[3];
        for (int a = 0; a < 3; a++)
            x[a] = (rnd() - 0.25) * 40;
        same_q(o, x);
        /* zero coordinates, and the points the inverse maps to zero */
        for (int a = 0; a < 3; a++) {
            double z[3] = {x[0], x[1], x[2]};
            z[a] = zeros[i & 1];
            same_q(o, z);
            z[a] = -o->inv.m[a][3] / o->inv.m[a][a];
            same_q(o, z);
        }
    }
}

static void scaled(void) { vlScale(350, 300, 300); }
static void scaled_moved(void)
{
    vlScale(2, 0.5, 3);
    vlTranslate(-1, 0, 2.5);
}
static void moved_first(void)
{
    vlTranslate(0.25, -3, 0);
    vlScale(4, 1, 0.125);
}
static void rotated(void)
{
    vlScale(2, 2, 2);
    vlRotate(0, 30, 0);
}

static void test_diagonal(void **state)
{
    (void)state;
    void (*places[])(void) = {scaled, scaled_moved, moved_first};
    for (int k = 0; k < 3; k++) {
        vls_object *o = object(places[k]);
        assert_true(o->inv_diag);   /* the shortcut this test is for */
        check_points(o);
        close_all();
    }
}

static void test_full_product(void **state)
{
    (void)state;
    vls_object *o = object(rotated);
    assert_false(o->inv_diag);
    check_points(o);
    close_all();
}

/* The rule itself: zeros off the diagonal, no move of -0. */
static void test_rule(void **state)
{
    (void)state;
    vl_mat4 m;
    vl_mat_identity(&m);
    m.m[0][0] = 2, m.m[1][1] = 0.5, m.m[2][2] = -3, m.m[0][3] = -1, m.m[2][3] = 4;
    assert_true(vls_diag_only(&m));
    m.m[1][0] = -0.0;   /* a zero of either sign off the diagonal */
    assert_true(vls_diag_only(&m));
    m.m[1][0] = 1e-300;
    assert_false(vls_diag_only(&m));
    m.m[1][0] = 0;
    m.m[1][3] = -0.0;
    assert_false(vls_diag_only(&m));
    /* why: with a move of -0 the diagonal's sum keeps the -0 of x = -0,
     * where the full sum has added +0 from another axis */
    double x[3] = {1.5, -0.0, 2.5}, q[3];
    vl_mat_point(q, &m, x);
    assert_false(signbit(q[1]));
    assert_true(signbit(m.m[1][1] * x[1] + m.m[1][3]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_diagonal, reset),
        cmocka_unit_test_teardown(test_full_product, reset),
        cmocka_unit_test(test_rule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
