/*
 * test_space_vlu.c - vlu's distance fields (vluSphere, vluBox, vluTorus,
 * vluCylinder), its noise (vluNoise, vluNoiseSum) and solid textures
 * (vluWood, vluMarble, vluChecker, vluTurbulence): the values vlu.h
 * documents, at chosen points, worked out by hand here.
 *
 * Each callback runs as the field function of a unit-cube object (world =
 * object space) and is probed through vlVoxelize (double voxels).
 * Tolerance 1e-12 unless said otherwise.
 */
#include "space.h"

#include "vlu.h"

/* Probe f(misc) as a field function for `fields` at n points. */
static void probe_fn(void (*f)(vlvector, void *), void *misc, vlint fields, int k,
                     const double (*pts)[3], int n, double (*out)[3])
{
    vlInit();
    vlScene();
    vlObject();
    vlFunction(fields, f, misc);
    vlEnd();
    sp_probe(fields, pts, n, "vlu");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    for (int i = 0; i < n; i++)
        sp_probe_read("vlu", i, k, out[i]);
}

static void check_f(void (*f)(vlvector, void *), void *misc, const double (*pts)[3],
                    const double *want, int n)
{
    double out[8][3];
    assert_true(n <= 8);
    probe_fn(f, misc, VL_F, 1, pts, n, out);
    for (int i = 0; i < n; i++)
        sp_near(out[i][0], want[i], 1e-12);
}

static void test_sphere(void **state)
{
    (void)state;
    /* defaults: centre (.5,.5,.5), radius .5 */
    const double pts[4][3] = {{.5, .5, .5}, {.5, .5, .75}, {.5, 1, .5}, {1, 1, .5}};
    const double want[4] = {1, .5, 0, 1 - sqrt(.5) / .5};
    check_f(vluSphere, NULL, pts, want, 4);
    vlusphere s = {{.2, .3, .4}, .25};
    const double p2[2][3] = {{.2, .3, .4}, {.2, .4, .4}};
    const double w2[2] = {1, .6};
    check_f(vluSphere, &s, p2, w2, 2);
    vlusphere none = {{.5, .5, .5}, 0};
    const double w3[2] = {-1, -1};
    check_f(vluSphere, &none, p2, w3, 2);
}

static void test_box(void **state)
{
    (void)state;
    const double pts[3][3] = {{.5, .5, .5}, {.75, .6, .5}, {.5, .5, 0}};
    const double want[3] = {1, .5, 0};
    check_f(vluBox, NULL, pts, want, 3);
    vlubox b = {{.5, .5, .5}, {.1, .2, .4}};
    /* |dx|/.1 = .5, |dy|/.2 = .75, |dz|/.4 = .25: the largest wins */
    const double p2[1][3] = {{.55, .35, .6}};
    const double w2[1] = {.25};
    check_f(vluBox, &b, p2, w2, 1);
}

static void test_torus(void **state)
{
    (void)state;
    /* defaults: major .35, minor .15 about the y axis through the centre */
    const double pts[4][3] = {{.85, .5, .5}, {.5, .5, .15}, {.85, .575, .5}, {.5, .5, .5}};
    const double want[4] = {1, 1, .5, 1 - .35 / .15};
    check_f(vluTorus, NULL, pts, want, 4);
    /* at (.5 + .35 + .15, .5, .5) the tube's surface */
    const double p2[1][3] = {{1, .5, .5}};
    const double w2[1] = {0};
    check_f(vluTorus, NULL, p2, w2, 1);
}

static void test_cylinder(void **state)
{
    (void)state;
    const double pts[4][3] = {{.5, .1, .5}, {.75, .5, .5}, {.5, .9, .5}, {.8, .5, .9}};
    /* r/.5 and |dy|/.5: (0, .8) (.5, 0) (0, .8) (1, 0) */
    const double want[4] = {.2, .5, .2, 0};
    check_f(vluCylinder, NULL, pts, want, 4);
    vlucylinder c = {{.5, .5, .5}, .2, .1};
    const double p2[1][3] = {{.6, .55, .5}};
    const double w2[1] = {.5};   /* max(.1/.2, .05/.1) = .5 */
    check_f(vluCylinder, &c, p2, w2, 1);
}

static void test_noise(void **state)
{
    (void)state;
    double lo = 0, hi = 0, prev = vluNoise(.1, .2, .3);
    int changes = 0;
    /* 0 at lattice points */
    for (int i = -3; i < 4; i++)
        sp_near(vluNoise(i, 2 * i, 300 - i), 0, 1e-15);
    /* bounded, not constant, the same call after call, continuous */
    for (int i = 0; i < 20000; i++) {
        double x = i * .0137, y = i * .0071 - 40, z = 3 - i * .0029;
        double n = vluNoise(x, y, z);
        assert_true(n >= -1 && n <= 1);
        sp_near(vluNoise(x, y, z), n, 0);
        sp_near(vluNoise(x + 1e-7, y, z), n, 1e-5);
        lo = fmin(lo, n);
        hi = fmax(hi, n);
        changes += fabs(n - prev) > 1e-3;
        prev = n;
    }
    assert_true(lo < -.3 && hi > .3);
    assert_true(changes > 10000);
    /* periodic in 256 (one permutation) */
    sp_near(vluNoise(1.3 + 256, 2.7, -5.1), vluNoise(1.3, 2.7, -5.1), 1e-9);
    /* the sum: octaves weighted by 1/2^o */
    double x = .37, y = 1.41, z = -2.2;
    double sum = fabs(vluNoise(x, y, z)) + fabs(vluNoise(2 * x, 2 * y, 2 * z)) / 2 +
                 fabs(vluNoise(4 * x, 4 * y, 4 * z)) / 4;
    sp_near(vluNoiseSum(x, y, z, 3), sum, 1e-15);
    sp_near(vluNoiseSum(x, y, z, 0), 0, 0);
    assert_true(vluNoiseSum(x, y, z, 12) < 2);
    assert_true(vluNoise(NAN, 0, 0) == 0);
}

#define RGB (VL_R | VL_G | VL_B)

static void check_rgb(void (*f)(vlvector, void *), void *misc, const double (*pts)[3],
                      const double (*want)[3], int n, double tol)
{
    double out[8][3];
    assert_true(n <= 8);
    probe_fn(f, misc, RGB, 3, pts, n, out);
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
            sp_near(out[i][c], want[i][c], tol);
}

static void test_checker(void **state)
{
    (void)state;
    /* defaults: 8 cells per unit, white on even, black on odd */
    const double pts[4][3] = {{.01, .01, .01}, {.13, .01, .01}, {.13, .13, .01}, {.99, .01, .01}};
    const double want[4][3] = {{1, 1, 1}, {0, 0, 0}, {1, 1, 1}, {0, 0, 0}};
    check_rgb(vluChecker, NULL, pts, want, 4, 0);
    vluchecker c = {{.2, .4, .6}, {.9, .8, .7}, 2};
    const double p2[3][3] = {{.25, .25, .25}, {.75, .25, .25}, {.75, .75, .75}};
    const double w2[3][3] = {{.2, .4, .6}, {.9, .8, .7}, {.9, .8, .7}};
    check_rgb(vluChecker, &c, p2, w2, 3, 0);
}

static void test_wood_and_marble(void **state)
{
    (void)state;
    /* no turbulence: s = rings r; t = (1 - cos 2 pi s) / 2 */
    vluwood w = {{1, .8, .6}, {.4, .2, 0}, {.5, .5, .5}, 10, 0, 4, 3};
    const double pts[3][3] = {{.5, .5, .3}, {.55, .5, .9}, {.5, .525, .1}};
    /* r = 0 (s 0, light), .05 (s .5, dark), .025 (s .25, halfway) */
    const double want[3][3] = {{1, .8, .6}, {.4, .2, 0}, {.7, .5, .3}};
    check_rgb(vluWood, &w, pts, want, 3, 1e-12);
    vlumarble m = {{1, 1, 1}, {0, .5, 0}, 4, 0, 4, 5};
    const double mp[3][3] = {{.25, .3, .7}, {.125, .9, .1}, {.0625, .5, .5}};
    /* s = 4 x: 1 (light), .5 (dark), .25 (halfway) */
    const double mw[3][3] = {{1, 1, 1}, {0, .5, 0}, {.5, .75, .5}};
    check_rgb(vluMarble, &m, mp, mw, 3, 1e-12);
    /* with turbulence: s moves by turbulence * vluNoiseSum(frequency p) */
    vluwood wt = w;
    wt.turbulence = .5;
    const double tp[1][3] = {{.6, .45, .3}};
    double r = sqrt(.1 * .1 + .05 * .05);
    double s = 10 * r + .5 * vluNoiseSum(4 * .6, 4 * .45, 4 * .3, 3);
    double t = .5 * (1 - cos(2 * SP_PI * s));
    const double tw[1][3] = {{1 - .6 * t, .8 - .6 * t, .6 - .6 * t}};
    check_rgb(vluWood, &wt, tp, tw, 1, 1e-12);
}

static void test_turbulence_texture(void **state)
{
    (void)state;
    /* at a lattice point of every octave the noise, and so t, is 0 */
    vluturbulence t = {{.1, .2, .3}, {.9, .8, .7}, 4, 4};
    const double pts[2][3] = {{.25, .5, .75}, {.3, .6, .1}};
    double v = vluNoiseSum(4 * .3, 4 * .6, 4 * .1, 4);
    v = v < 1 ? v : 1;
    const double want[2][3] = {{.1, .2, .3}, {.1 + .8 * v, .2 + .6 * v, .3 + .4 * v}};
    assert_true(v > 0);
    check_rgb(vluTurbulence, &t, pts, want, 2, 1e-12);
    /* defaults: black to white */
    const double p2[1][3] = {{.3, .6, .1}};
    const double w2[1][3] = {{v, v, v}};
    check_rgb(vluTurbulence, NULL, p2, w2, 1, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere),   cmocka_unit_test(test_box),
        cmocka_unit_test(test_torus),    cmocka_unit_test(test_cylinder),
        cmocka_unit_test(test_noise),    cmocka_unit_test(test_checker),
        cmocka_unit_test(test_wood_and_marble), cmocka_unit_test(test_turbulence_texture),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
