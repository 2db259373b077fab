/*
 * test_render_surface.c - DSR of an analytic sphere (a vlFunction setting
 * F = 1/2 - |p - c| in object units, vlSurface(VL_F, tau) is the sphere of
 * radius 1/2 - tau) against its silhouette: area and centre in an
 * orthographic view, area in a perspective view; semi-transparent
 * surfaces accumulating; and the Blinn-Phong colour of every lit pixel
 * against the formula evaluated at the exact sphere point.
 */
#include "rtest.h"

static void ball(vlvector p, void *misc)
{
    (void)misc;
    double x = p[0] - 0.5, y = p[1] - 0.5, z = p[2] - 0.5;
    vlSet(VL_F, 0.5 - sqrt(x * x + y * y + z * z));
}

/* the exact outward normal of the ball field (object and world directions
 * agree under a uniform scale) */
static void radial(vlvector N, vlvector p, void *misc)
{
    (void)misc;
    for (int a = 0; a < 3; a++)
        N[a] = p[a] - 0.5;
}

/* An object of side 40 whose ball of radius r = 40 (1/2 - tau) is centred
 * at (cx, cy, cz): opaque white, unlit. */
static void sphere(double cx, double cy, double cz, double tau, double o)
{
    vlObject();
    vlScale(40, 40, 40);
    vlTranslate(cx - 20, cy - 20, cz - 20);
    vlFunction(VL_F, ball, NULL);
    vlSet(VL_O, o);
    vlSet(VL_R | VL_G | VL_B, 1);
    vlSurface(VL_F, tau);
    vlEnd();
}

typedef struct blob { double n, cx, cy; } blob;

/* Pixels brighter than half, and their centroid (pixel indices). */
static blob lit(const rt_img *im)
{
    blob b = {0, 0, 0};
    for (int y = 0; y < im->h; y++)
        for (int x = 0; x < im->w; x++)
            if (rt_at(im, x, y)[0] > 127) {
                b.n++;
                b.cx += x;
                b.cy += y;
            }
    if (b.n > 0) {
        b.cx /= b.n;
        b.cy /= b.n;
    }
    return b;
}

static void test_sphere_silhouette_orthographic(void **state)
{
    (void)state;
    const char *out = vlt_path("ortho.pgm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 40);            /* 200 px over 40 units: 5 px a unit */
    vlImage((vlstring)out, 1, 200, 200);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlRenderType(VL_DSR);
    vlStepSize(0.5, 1);
    sphere(5, -3, 0, 0.2, 1);                  /* radius 12: 60 px */
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    blob b = lit(&im);
    rt_free(&im);
    /* area pi r^2 within 1%; centre at x = 5 -> column (5 + 20) 5 - 1/2,
     * y = -3 -> row (20 + 3) 5 - 1/2 (row 0 at the top) within 1/4 px */
    double area = RT_PI * 60 * 60;
    print_message("area %g (pi r^2 %g), centre %g %g\n", b.n, area, b.cx, b.cy);
    assert_true(fabs(b.n - area) < 0.01 * area);
    assert_true(fabs(b.cx - 124.5) < 0.25);
    assert_true(fabs(b.cy - 114.5) < 0.25);
}

static void test_sphere_silhouette_perspective(void **state)
{
    (void)state;
    const char *out = vlt_path("persp.pgm");
    vlInit();
    vlScene();
    vluCamera(0, 0, -100, 0, 0, 0);
    vlImage((vlstring)out, 1, 200, 200);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlRenderType(VL_DSR);
    vlStepSize(0.5, 1);
    sphere(0, 0, 0, 0.2, 1);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    blob b = lit(&im);
    rt_free(&im);
    /* the cone from the eye touching a sphere of radius 12 at distance 100
     * meets the window (distance 1, 2 tan 22.5 deg tall over 200 px) in a
     * circle of radius 12 / sqrt(100^2 - 12^2) */
    double px = 2 * tan(22.5 * RT_PI / 180) / 200, r = 12 / sqrt(100.0 * 100 - 144) / px;
    double area = RT_PI * r * r;
    print_message("area %g (pi r^2 %g), centre %g %g\n", b.n, area, b.cx, b.cy);
    assert_true(fabs(b.n - area) < 0.01 * area);
    assert_true(fabs(b.cx - 99.5) < 0.25 && fabs(b.cy - 99.5) < 0.25);
}

static void test_transparent_surfaces_accumulate(void **state)
{
    (void)state;
    const char *out = vlt_path("nested.pgm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 40);
    vlImage((vlstring)out, 1, 40, 40);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlRenderType(VL_DSR);
    vlStepSize(0.25, 1);
    vlObject();                                /* radii 12 and 6, opacity 1/2 */
    vlScale(40, 40, 40);
    vlTranslate(-20, -20, -20);
    vlFunction(VL_F, ball, NULL);
    vlSet(VL_O, 0.5);
    vlSet(VL_R | VL_G | VL_B, 1);
    vlSurface(VL_F, 0.2);
    vlSurface(VL_F, 0.35);
    vlEnd();
    vlObject();                                /* DSR without surfaces: nothing */
    vlScale(10, 10, 10);
    vlTranslate(10, 10, -5);
    vlSet(VL_O | VL_R | VL_G | VL_B | VL_F, 1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    /* a ray through both spheres crosses four surfaces, through the outer
     * one only two, each taking half of what is left */
    assert_true(abs(rt_at(&im, 20, 20)[0] - rt_q(1 - pow(0.5, 4))) <= 1);
    assert_true(abs(rt_at(&im, 29, 20)[0] - rt_q(1 - pow(0.5, 2))) <= 1);   /* x = 9.5 */
    assert_int_equal(rt_at(&im, 38, 20)[0], 0);                            /* x = 18.5 */
    assert_int_equal(rt_at(&im, 35, 5)[0], 0);                             /* the box */
    rt_free(&im);
}

/* ---- Blinn-Phong -------------------------------------------------------------- */

static const double KA = 0.3, KD = 0.6, KS = 0.4, NE = 8, C[3] = {0.9, 0.7, 0.5};
static const double AMB[4] = {0.5, 0.5, 0.5, 0.4};
static const double DIR[3] = {1, -1, 2}, DCOL[3] = {1, 0.8, 0.6}, DI = 0.9;
static const double PPOS[3] = {30, 30, -30}, PATT[3] = {0.5, 0.01, 0.0001}, PCOL[3] = {0.6, 0.6, 1}, PI_ = 0.7;

static void norm3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; a++)
        v[a] /= l;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* API.md semantics 6 at surface point p with unit normal N, viewer along -z */
static void phong(const double p[3], const double N[3], double c[3])
{
    double V[3] = {0, 0, -1}, L[2][3], att[2] = {1, 1};
    const double *col[2] = {DCOL, PCOL}, in[2] = {DI, PI_};
    for (int a = 0; a < 3; a++) {
        L[0][a] = -DIR[a];
        L[1][a] = PPOS[a] - p[a];
    }
    norm3(L[0]);
    double d = sqrt(dot3(L[1], L[1]));
    att[1] = fmin(1, 1 / (PATT[0] + PATT[1] * d + PATT[2] * d * d));
    norm3(L[1]);
    for (int k = 0; k < 3; k++)
        c[k] = KA * AMB[k] * AMB[3] * C[k];
    for (int l = 0; l < 2; l++) {
        double H[3] = {L[l][0] + V[0], L[l][1] + V[1], L[l][2] + V[2]};
        norm3(H);
        double nl = fmax(dot3(N, L[l]), 0), nh = fmax(dot3(N, H), 0);
        for (int k = 0; k < 3; k++)
            c[k] += att[l] * col[l][k] * in[l] * (KD * C[k] * nl + KS * pow(nh, NE));
    }
}

static void test_blinn_phong(void **state)
{
    (void)state;
    const char *out = vlt_path("phong.ppm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 40);
    vlImage((vlstring)out, 1, 80, 80);
    vlRenderType(VL_DSR);
    vlStepSize(0.5, 1);
    vlAmbient(AMB[0], AMB[1], AMB[2], AMB[3]);
    vlDirectionalLight(DIR[0], DIR[1], DIR[2], DCOL[0], DCOL[1], DCOL[2], DI);
    vlPointLight(PPOS[0], PPOS[1], PPOS[2], PATT[0], PATT[1], PATT[2], PCOL[0], PCOL[1], PCOL[2], PI_);
    vlObject();
    vlScale(40, 40, 40);
    vlTranslate(-20, -20, -20);
    vlFunction(VL_F, ball, NULL);
    vlNormal(radial, NULL);
    vlSet(VL_O, 1);
    vlSet(VL_R, C[0]);
    vlSet(VL_G, C[1]);
    vlSet(VL_B, C[2]);
    vlSet(VL_KA, KA);
    vlSet(VL_KD, KD);
    vlSet(VL_KS, KS);
    vlSet(VL_N, NE);
    vlSurface(VL_F, 0.2);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    int checked = 0;
    for (int y = 0; y < im.h; y++)
        for (int x = 0; x < im.w; x++) {
            /* pixel centre in the world (2 px a unit), off the rim */
            double wx = -20 + (x + 0.5) / 2, wy = 20 - (y + 0.5) / 2, q = 144 - wx * wx - wy * wy;
            if (q < 4)
                continue;
            double p[3] = {wx, wy, -sqrt(q)}, N[3] = {p[0] / 12, p[1] / 12, p[2] / 12}, c[3];
            phong(p, N, c);
            for (int k = 0; k < 3; k++)
                assert_true(abs(rt_at(&im, x, y)[k] - rt_q(c[k])) <= 1);
            checked++;
        }
    assert_true(checked > 1500);
    rt_free(&im);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_silhouette_orthographic),
        cmocka_unit_test(test_sphere_silhouette_perspective),
        cmocka_unit_test(test_transparent_surfaces_accumulate),
        cmocka_unit_test(test_blinn_phong),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
