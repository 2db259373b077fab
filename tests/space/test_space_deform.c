/*
 * test_space_deform.c - spatial transfer functions (vlSTF), vlBoundary, and
 * vlu's vluTaper, vluBend, vluTwist.
 *
 * Objects are the unit cube in the world (no transforms), so world and
 * object points coincide; field functions write the program point p into
 * R, G, B.  A user STF must come back exactly (tolerance 0 or 1e-12).  The
 * vlu STFs are checked against the forward deformation D that vlu.h
 * describes, computed here: probing at D(u) must show u (tolerance 1e-9),
 * plus hand-computed points.
 */
#include "space.h"

#include "vlu.h"

static void coords(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_R, p[0]);
    vlSet(VL_G, p[1]);
    vlSet(VL_B, p[2]);
    vlSet(VL_F, 1 + p[0]);
}

#define ALL (VL_R | VL_G | VL_B | VL_F)

/* Probe the open scene's only object at n points, close, read 4 channels. */
static void probe_all(const double (*pts)[3], int n, double (*out)[4])
{
    sp_probe(ALL, pts, n, "stf");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    for (int i = 0; i < n; i++)
        sp_probe_read("stf", i, 4, out[i]);
}

/* ---- user STFs ------------------------------------------------------------------ */

static void mirror_x(vlvector p, void *misc)
{
    (void)misc;
    p[0] = 1 - p[0];
}

static void halve_x(vlvector p, void *misc)
{
    (void)misc;
    p[0] *= .5;
}

static void shift_x(vlvector p, void *misc)
{
    p[0] += *(const double *)misc;
}

static void x_from_g(vlvector p, void *misc)
{
    (void)misc;
    /* vlField in an STF: the whole program at the point given */
    p[0] = vlField(VL_G);
}

static void test_user_stf_mirrors(void **state)
{
    (void)state;
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    const int dim[3] = {5, 5, 5};
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(mirror_x, NULL);
    assert_vlerror(ERR_OK);
    vlEnd();
    sp_voxelize(VL_R | VL_G, lo, hi, dim, "mirror.vlb");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    int d[3], k;
    double *v = sp_read("mirror.vlb", d, &k);
    assert_int_equal(k, 2);
    for (int z = 0; z < 5; z++)
        for (int y = 0; y < 5; y++)
            for (int x = 0; x < 5; x++) {
                const double *f = v + 2 * (x + 5 * (y + 5 * z));
                sp_near(f[0], 1 - x / 4.0, 1e-12);
                sp_near(f[1], y / 4.0, 1e-12);
            }
    free(v);
}

static void test_stf_order_and_field(void **state)
{
    (void)state;
    const double quarter = .25;
    const double pts[2][3] = {{.2, .7, .5}, {.8, .1, .5}};
    double f[2][4];
    /* halve, then shift: F shows .5 u + .25 (the other order: .5 (u + .25)) */
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(halve_x, NULL);
    vlSTF(shift_x, (void *)&quarter);
    vlEnd();
    probe_all(pts, 2, f);
    for (int i = 0; i < 2; i++)
        sp_near(f[i][0], .5 * pts[i][0] + .25, 1e-12);
    /* x taken from the G field (= y) at the point given */
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(x_from_g, NULL);
    vlEnd();
    probe_all(pts, 2, f);
    for (int i = 0; i < 2; i++) {
        sp_near(f[i][0], pts[i][1], 1e-12);
        sp_near(f[i][1], pts[i][1], 1e-12);
    }
}

static void test_stf_outside_boundary_is_empty(void **state)
{
    (void)state;
    const double half = .5;
    const double pts[2][3] = {{.25, .5, .5}, {.75, .5, .5}};
    double f[2][4];
    vlInit();
    vlScene();
    vlObject();
    vlSet(VL_R, 7.);
    vlFunction(VL_F, coords, NULL);
    vlSTF(shift_x, (void *)&half);
    vlEnd();
    probe_all(pts, 2, f);
    sp_near(f[0][0], 7, 0);
    sp_near(f[0][3], 1.75, 1e-12);
    /* .75 + .5 leaves the unit domain: every field 0, constants too */
    for (int c = 0; c < 4; c++)
        sp_near(f[1][c], 0, 0);
}

static void test_boundary_crop_and_grow(void **state)
{
    (void)state;
    const double crop[4][3] = {{.2, .5, .5}, {.3, .5, .5}, {.7, .5, .5}, {.8, .5, .5}};
    const double grow[4][3] = {{-.4, .5, .5}, {1.4, .5, .5}, {-.6, .5, .5}, {1.6, .5, .5}};
    double f[4][4];
    /* crop to x in [.25, .75] */
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlBoundary(.5, 1, 1);
    assert_vlerror(ERR_OK);
    vlEnd();
    probe_all(crop, 4, f);
    sp_near(f[0][3], 0, 0);
    sp_near(f[1][3], 1.3, 1e-12);
    sp_near(f[2][3], 1.7, 1e-12);
    sp_near(f[3][3], 0, 0);
    /* grow to x in [-.5, 1.5]: the field function sees the points outside
     * the unit domain */
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlBoundary(2, 1, 1);
    vlEnd();
    probe_all(grow, 4, f);
    sp_near(f[0][3], .6, 1e-12);
    sp_near(f[0][0], -.4, 1e-12);
    sp_near(f[1][3], 2.4, 1e-12);
    sp_near(f[2][3], 0, 0);
    sp_near(f[3][3], 0, 0);
    /* errors */
    vlInit();
    vlScene();
    vlObject();
    vlBoundary(0, 1, 1);
    assert_vlerror(ERR_BADPARAMS);
    vlBoundary(1, -2, 1);
    assert_vlerror(ERR_BADPARAMS);
    vlSTF(NULL, NULL);
    assert_vlerror(ERR_BADPARAMS);
    vlEnd();
    vlEnd();
    vlEnd();
}

/* ---- vlu's STFs against their forward deformations -------------------------------- */

typedef void (*sp_forward)(const void *prm, const double u[3], double w[3]);

static void taper_fwd(const void *prm, const double u[3], double w[3])
{
    const vlutaper *t = prm;
    double s = t->bottom + (t->top - t->bottom) * u[1];
    w[0] = t->x + s * (u[0] - t->x);
    w[1] = u[1];
    w[2] = t->z + s * (u[2] - t->z);
}

/* the arc: centre of curvature (x + R, 0), R = 1/k; the line's point at
 * height y is at angle phi = k y from the direction (-1, 0), and a point d
 * to the line's +x side sits d nearer the centre:
 *   w = (x + R, 0) + (R - d) (-cos phi, sin phi),
 * written with 1 - cos phi = 2 sin^2(phi/2) so a slight bend (R huge) is
 * computed without cancellation */
static void bend_fwd(const void *prm, const double u[3], double w[3])
{
    const vlubend *b = prm;
    double k = b->angle * SP_PI / 180, d = u[0] - b->x, phi = k * u[1];
    double s = sin(phi / 2);
    w[0] = b->x + d * cos(phi) + 2 * s * s / k;
    w[1] = sin(phi) / k - d * sin(phi);
    w[2] = u[2];
}

static void twist_fwd(const void *prm, const double u[3], double w[3])
{
    const vlutwist *t = prm;
    sp_aff r = sp_rot(1, t->angle * u[1]);
    double rel[3] = {u[0] - t->x, u[1], u[2] - t->z};
    sp_apply(&r, rel, w);
    w[0] += t->x;
    w[2] += t->z;
}

/* Probe the STF at D(u) for the 3^3 lattice of u with coordinates .5 and
 * .5 -+ spread; misc is what vlSTF gets (NULL for the defaults), prm the
 * parameters D uses. */
static void check_stf_in(void (*stf)(vlvector, void *), void *misc, const void *prm,
                         sp_forward fwd, double spread)
{
    double u[27][3], w[27][3], f[27][4];
    for (int i = 0; i < 27; i++) {
        const double t[3] = {.5 - spread, .5, .5 + spread};
        u[i][0] = t[i % 3];
        u[i][1] = t[(i / 3) % 3];
        u[i][2] = t[i / 9];
        fwd(prm, u[i], w[i]);
    }
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(stf, misc);
    vlBoundary(4, 4, 4);   /* room for whatever D moves out of the unit domain */
    vlEnd();
    probe_all((const double (*)[3])w, 27, f);
    for (int i = 0; i < 27; i++)
        for (int a = 0; a < 3; a++)
            sp_near(f[i][a], u[i][a], 1e-9);
}

static void check_stf(void (*stf)(vlvector, void *), void *misc, const void *prm, sp_forward fwd)
{
    check_stf_in(stf, misc, prm, fwd, .4);
}

static void test_vlu_taper(void **state)
{
    (void)state;
    static const vlutaper def = {1, .5, .5, .5}, mine = {.6, 1.4, .3, .7};
    check_stf(vluTaper, NULL, &def, taper_fwd);
    check_stf(vluTaper, (void *)&mine, &mine, taper_fwd);
    /* a cross-section scaled to nothing shows nothing */
    static const vlutaper pinch = {1, -1, .5, .5};
    const double pts[2][3] = {{.5, .25, .5}, {.5, .75, .5}};
    double f[2][4];
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(vluTaper, (void *)&pinch);
    vlEnd();
    probe_all(pts, 2, f);
    sp_near(f[0][3], 1.5, 1e-12);   /* s = .5: the axis point stays */
    sp_near(f[1][3], 0, 0);         /* s = -.5 */
}

static void test_vlu_bend(void **state)
{
    (void)state;
    static const vlubend def = {45, .5}, right = {90, .5}, left = {-60, .4};
    static const vlubend slight = {1e-9, .5}, most = {300, .5}, back = {-300, .5};
    check_stf(vluBend, NULL, &def, bend_fwd);
    check_stf(vluBend, (void *)&right, &right, bend_fwd);
    check_stf(vluBend, (void *)&left, &left, bend_fwd);
    check_stf(vluBend, (void *)&slight, &slight, bend_fwd);   /* R = 5.7e10: no loss */
    /* past a half turn either way (|phi| up to 3.4), at points nearer the
     * line than the centre of curvature (|R| = .19) */
    check_stf_in(vluBend, (void *)&most, &most, bend_fwd, .15);
    check_stf_in(vluBend, (void *)&back, &back, bend_fwd, .15);
    /* a quarter turn: the top of the line x = .5 lands at (.5 + 2/pi, 2/pi) */
    const double pts[1][3] = {{.5 + 2 / SP_PI, 2 / SP_PI, .5}};
    double f[1][4];
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(vluBend, (void *)&right);
    vlBoundary(4, 4, 4);
    vlEnd();
    probe_all(pts, 1, f);
    sp_near(f[0][0], .5, 1e-12);
    sp_near(f[0][1], 1, 1e-12);
    /* no angle: the identity */
    static const vlubend none = {0, .5};
    const double u[1][3] = {{.3, .6, .9}};
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(vluBend, (void *)&none);
    vlEnd();
    probe_all(u, 1, f);
    for (int a = 0; a < 3; a++)
        sp_near(f[0][a], u[0][a], 0);
}

static void test_vlu_twist(void **state)
{
    (void)state;
    static const vlutwist def = {90, .5, .5}, mine = {-135, .4, .6};
    check_stf(vluTwist, NULL, &def, twist_fwd);
    check_stf(vluTwist, (void *)&mine, &mine, twist_fwd);
    /* a quarter turn at the top takes +z towards +x: the point (.5, 1, .9)
     * of the undeformed object shows at (.9, 1, .5) */
    const double pts[1][3] = {{.9, 1, .5}};
    double f[1][4];
    vlInit();
    vlScene();
    vlObject();
    vlFunction(ALL, coords, NULL);
    vlSTF(vluTwist, NULL);
    vlEnd();
    probe_all(pts, 1, f);
    sp_near(f[0][0], .5, 1e-12);
    sp_near(f[0][1], 1, 1e-12);
    sp_near(f[0][2], .9, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_user_stf_mirrors),
        cmocka_unit_test(test_stf_order_and_field),
        cmocka_unit_test(test_stf_outside_boundary_is_empty),
        cmocka_unit_test(test_boundary_crop_and_grow),
        cmocka_unit_test(test_vlu_taper),
        cmocka_unit_test(test_vlu_bend),
        cmocka_unit_test(test_vlu_twist),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
