/*
 * test_space_stf_field.c - vlField in a spatial transfer function when the
 * field it reads depends on an estimated normal.
 *
 * vlField in an STF reads the whole program at the point the STF was given
 * (API.md vlSTF): a program point, so the deformation chain is not run
 * again there, nor at the secondary points of a normal estimated for that
 * reading -- were it run, those points would pass through the STF, which
 * calls vlField, which estimates again, without end.  Here the program is
 * vluSphere's sphere scaled by 10 (world normal N = (w - c) / (5 |w - c|),
 * c = (5,5,5)), O = N_x + p_x, the STF moves p_y to vlField(VL_O), and
 * G = p_y: at the world point w = 10 u the voxelised G is u_x + N_x(w).
 * Tolerance 1e-6 (central differences with offsets .01 at |w - c| >= 2).
 * Its own executable: the endless recursion overflows the stack.
 */
#include "space.h"

#include "vlu.h"

static void o_from_normal(vlvector p, void *misc)
{
    (void)misc;
    vlvector n;
    vlGetNormal(n);
    vlSet(VL_O, n[0] + p[0]);
    vlSet(VL_G, p[1]);
}

static void y_from_o(vlvector p, void *misc)
{
    (void)misc;
    p[1] = vlField(VL_O);
}

static void test_stf_reads_field_needing_normal(void **state)
{
    (void)state;
    vlInit();
    vlScene();
    vlNeighborhood(.01, .01, .01);
    vlObject();
    vlScale(10, 10, 10);
    vlFunction(VL_F, vluSphere, NULL);
    vlEstimateNormal();
    vlFunction(VL_O | VL_G, o_from_normal, NULL);
    vlSTF(y_from_o, NULL);
    vlEnd();
    const double pts[2][3] = {{3, 5, 5}, {6, 2, 7}};
    sp_probe(VL_G, pts, 2, "stff");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    for (int i = 0; i < 2; i++) {
        double g;
        sp_probe_read("stff", i, 1, &g);
        double d[3], r = 0;
        for (int a = 0; a < 3; a++) {
            d[a] = pts[i][a] - 5;
            r += d[a] * d[a];
        }
        sp_near(g, pts[i][0] / 10 + d[0] / (5 * sqrt(r)), 1e-6);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stf_reads_field_needing_normal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
