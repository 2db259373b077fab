/*
 * test_space_project.c - vlProject: from the sample along -N to the first
 * point where a vlSurface level is reached.
 *
 * The object is vluSphere's default sphere (centre c = (.5,.5,.5), radius
 * .5 in object space) scaled by 10; its surface is vlSurface(VL_F, 0).
 * A field function projects p and stores the result in R, G, B.  From
 * outside the sphere the march goes inwards and lands on the near side;
 * from inside it crosses the centre and lands on the far side.  Tolerances:
 * | |q - c| - .5 | <= 1e-6 (the march is refined by 40 bisections of a step
 * of .1); the direction of q - c within 1e-4 of the expected one (normals
 * by central differences with offsets .01).
 */
#include "space.h"

#include "vlu.h"

/* KA: 1 projected; 0 not projected with p unchanged and no error; -1 p
 * changed although the projection failed; -2 an error was set */
static void project(vlvector p, void *misc)
{
    (void)misc;
    vlvector q = {p[0], p[1], p[2]};
    vlbool ok = vlProject(q);
    if (vlError() != ERR_OK) {
        vlSet(VL_KA, -2.);
        return;
    }
    if (!ok) {
        vlSet(VL_KA, q[0] == p[0] && q[1] == p[1] && q[2] == p[2] ? 0. : -1.);
        return;
    }
    vlSet(VL_R, q[0]);
    vlSet(VL_G, q[1]);
    vlSet(VL_B, q[2]);
    vlSet(VL_KA, 1.);
}

#define OUT (VL_R | VL_G | VL_B | VL_KA)

static void test_project_onto_sphere(void **state)
{
    (void)state;
    /* object-space points: three outside the sphere, three inside */
    const double u[6][3] = {{.1, .1, .1}, {.95, .9, .2}, {.05, .5, .9},
                            {.5, .6, .5}, {.3, .4, .7}, {.8, .5, .5}};
    double w[6][3];
    for (int i = 0; i < 6; i++)
        for (int a = 0; a < 3; a++)
            w[i][a] = 10 * u[i][a];
    vlInit();
    vlScene();
    vlNeighborhood(.01, .01, .01);
    vlStepSize(1, 1);
    vlObject();
    vlScale(10, 10, 10);
    vlFunction(VL_F, vluSphere, NULL);
    vlSurface(VL_F, 0);
    assert_vlerror(ERR_OK);
    vlEstimateNormal();
    vlFunction(OUT, project, NULL);
    vlEnd();
    sp_probe(OUT, (const double (*)[3])w, 6, "proj");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    for (int i = 0; i < 6; i++) {
        double f[4], d[3], e[3], r = 0, re = 0, dot = 0;
        sp_probe_read("proj", i, 4, f);
        sp_near(f[3], 1, 0);
        for (int a = 0; a < 3; a++) {
            d[a] = f[a] - .5;
            e[a] = u[i][a] - .5;
            r += d[a] * d[a];
            re += e[a] * e[a];
        }
        r = sqrt(r);
        re = sqrt(re);
        sp_near(r, .5, 1e-6);
        for (int a = 0; a < 3; a++)
            dot += d[a] / r * e[a] / re;
        /* near side from outside (re > .5), far side from inside */
        sp_near(dot, re > .5 ? 1 : -1, 1e-4);
    }
}

static void test_project_without_normal(void **state)
{
    (void)state;
    const double w[1][3] = {{1, 1, 1}};
    double f[4];
    vlInit();
    vlScene();
    vlObject();
    vlScale(10, 10, 10);
    vlFunction(VL_F, vluSphere, NULL);
    vlSurface(VL_F, 0);
    vlFunction(OUT, project, NULL);   /* no vlEstimateNormal: N is zero */
    vlEnd();
    sp_probe(OUT, w, 1, "nonorm");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    sp_probe_read("nonorm", 0, 4, f);
    sp_near(f[3], 0, 0);
}

static void project_in_child(vlvector p, void *misc)
{
    (void)misc;
    vlvector q = {p[0], p[1], p[2]};
    vlbool ok = vlProject(q);
    vlSet(VL_KA, !ok && vlError() == ERR_OUTSIDESCOPE ? 1. : 0.);
}

static void read_child(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlSet(VL_R, vlChildHit(0) ? vlChildField(VL_KA, 0) : -1);
}

static void test_project_only_top_level(void **state)
{
    (void)state;
    const double w[1][3] = {{.5, .5, .5}};
    double f[1];
    vlInit();
    vlScene();
    vlObject();
    vlObject();
    vlFunction(VL_F, vluSphere, NULL);
    vlEstimateNormal();
    vlFunction(VL_KA, project_in_child, NULL);
    vlSurface(VL_F, 0);   /* no surfaces in a child */
    assert_vlerror(ERR_OUTSIDESCOPE);
    vlEnd();
    vlFunction(VL_R, read_child, NULL);
    vlEnd();
    sp_probe(VL_R, w, 1, "child");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    sp_probe_read("child", 0, 1, f);
    sp_near(f[0], 1, 0);
    /* and not in an object block */
    vlInit();
    vlScene();
    vlObject();
    vlvector q = {0, 0, 0};
    assert_int_equal(vlProject(q), VL_FALSE);
    assert_vlerror(ERR_OUTSIDESCOPE);
    vlEnd();
    vlEnd();
    vlEnd();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_project_onto_sphere),
        cmocka_unit_test(test_project_without_normal),
        cmocka_unit_test(test_project_only_top_level),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
