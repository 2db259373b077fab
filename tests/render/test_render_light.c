/*
 * test_render_light.c - secondary rays against geometry worked out by
 * hand: a plane darker exactly where a caster's shadow falls, a mirror
 * showing the object it faces and not the one behind it, and a line seen
 * through a glass slab shifted by Snell's offset.
 *
 * Every scene looks along +z with an orthographic camera; a wall is a thin
 * opaque DVR box whose normal function gives it the normal (0, 0, -1).
 */
#include "rtest.h"

static void towards_viewer(vlvector N, vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    N[0] = 0;
    N[1] = 0;
    N[2] = -1;
}

/* A box [x0,x1] x [y0,y1] x [z0,z1] of opacity 1 and colour (r,g,b). */
static void box(double x0, double x1, double y0, double y1, double z0, double z1, double r, double g,
                double b)
{
    vlObject();
    vlScale(x1 - x0, y1 - y0, z1 - z0);
    vlTranslate(x0, y0, z0);
    vlSet(VL_O, 1);
    vlSet(VL_R, r);
    vlSet(VL_G, g);
    vlSet(VL_B, b);
}

/* ---- shadows --------------------------------------------------------------------- */

static void test_shadow_falls_where_the_caster_blocks(void **state)
{
    (void)state;
    const char *out = vlt_path("shadow.pgm");
    vlInit();
    vlScene();
    rt_ortho(10, 10, 0, 0, 0, 1, 20);          /* 1 px a unit over [0,20]^2 */
    vlImage((vlstring)out, 1, 20, 20);
    /* light travelling along (1,0,1): L = -(1,0,1)/sqrt 2, N.L = 1/sqrt 2 */
    vlDirectionalLight(1, 0, 1, 1, 1, 1, 1);
    vlToggle(VL_CASTSHADOWS, VL_FALSE);
    vlToggle(VL_RECEIVESHADOWS, VL_TRUE);
    box(0, 20, 0, 20, 10, 11, 1, 1, 1);        /* the plane; lit samples at z = 10.5 */
    vlNormal(towards_viewer, NULL);
    vlSet(VL_KD, 1);
    vlEnd();
    vlToggle(VL_CASTSHADOWS, VL_TRUE);
    vlToggle(VL_RECEIVESHADOWS | VL_VISIBLE, VL_FALSE);
    vlStepSize(0.1, 1);
    box(5, 10, 5, 10, 2, 4, 1, 1, 1);          /* the caster, unseen by the camera */
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    /* the shadow ray from (x, y, 10.5) meets z in [2, 4] at x - [6.5, 8.5]:
     * shadowed for x in [11.5, 18.5], y in [5, 10]; a margin of one unit
     * leaves the penumbra of the caster's sampling out */
    rt_img im;
    RT_READ(out, &im);
    int lit = rt_q(1 / sqrt(2.0)), dark = 0, bright = 0;
    for (int y = 0; y < 20; y++)
        for (int x = 0; x < 20; x++) {
            double wx = x + 0.5, wy = 20 - (y + 0.5);
            int v = rt_at(&im, x, y)[0];
            int in = wx > 12.5 && wx < 17.5 && wy > 6 && wy < 9;
            int out_ = wx < 10.5 || wx > 19.5 || wy < 4 || wy > 11;
            if (in) {
                assert_int_equal(v, 0);
                dark++;
            } else if (out_) {
                assert_true(abs(v - lit) <= 1);
                bright++;
            }
        }
    assert_true(dark >= 10 && bright >= 200);
    rt_free(&im);
}

/* ---- reflection -------------------------------------------------------------------- */

static void test_mirror_shows_what_it_faces(void **state)
{
    (void)state;
    const char *out = vlt_path("mirror.ppm");
    vlInit();
    vlScene();
    rt_ortho(10, 10, 0, 0, 0, 1, 20);
    vlImage((vlstring)out, 1, 20, 20);
    vlBackground(0, 0, 1);
    vlToggle(VL_REFLECTOBJECTS, VL_TRUE);
    box(0, 20, 0, 20, 10, 11, 0, 0, 0);        /* a black mirror facing the camera */
    vlNormal(towards_viewer, NULL);
    vlSet(VL_KS, 1);
    vlEnd();
    vlToggle(VL_REFLECTOBJECTS | VL_VISIBLE | VL_RECEIVELIGHT, VL_FALSE);
    box(2, 8, 2, 8, 2, 4, 1, 0, 0);            /* red, in front of the mirror */
    vlEnd();
    box(12, 18, 12, 18, 15, 17, 0, 1, 0);      /* green, behind it */
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    /* reflected rays leave the mirror along -z: they meet the red box over
     * its footprint and nothing elsewhere (the mirror does not reflect the
     * background); the green box is never seen */
    rt_img im;
    RT_READ(out, &im);
    for (int y = 0; y < 20; y++)
        for (int x = 0; x < 20; x++) {
            double wx = x + 0.5, wy = 20 - (y + 0.5);
            const unsigned char *p = rt_at(&im, x, y);
            int red = wx > 2 && wx < 8 && wy > 2 && wy < 8;
            assert_int_equal(p[0], red ? 255 : 0);
            assert_int_equal(p[1], 0);
            assert_int_equal(p[2], 0);
        }
    rt_free(&im);
}

/* ---- refraction -------------------------------------------------------------------------- */

#define THETA (30 * RT_PI / 180)

/* Centroid (pixels) of a bright vertical line at x in [-0.5, 0.5], z = 20,
 * seen at THETA from +z through a slab z in [5, 15] of index n (refracting
 * or not), on a 200 x 20 image 10 x 1 units wide (0.05 units a pixel). */
static double line_centre(int refract, double n)
{
    const char *out = vlt_path("refract.pgm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 20, sin(THETA), 0, cos(THETA), 1);
    vlImage((vlstring)out, 10, 200, 20);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlToggle(VL_REFRACT, refract ? VL_TRUE : VL_FALSE);
    vlObject();
    vlScale(120, 10, 10);
    vlTranslate(-60, -5, 5);
    vlSet(VL_RFR, n);                          /* clear glass: opacity 0 */
    vlEnd();
    vlToggle(VL_REFRACT, VL_FALSE);
    vlStepSize(0.02, 1);
    box(-0.5, 0.5, -5, 5, 20, 20.2, 1, 1, 1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    double sum = 0, sx = 0;
    for (int x = 0; x < im.w; x++) {
        double v = rt_at(&im, x, 10)[0];
        sum += v;
        sx += v * x;
    }
    rt_free(&im);
    assert_true(sum > 255 * 10);
    return sx / sum;
}

static void test_refraction_shifts_by_snell(void **state)
{
    (void)state;
    double straight = line_centre(0, 1.5), bent = line_centre(1, 1.5);
    /* a slab of thickness T displaces a ray sideways by
     * T sin(theta - theta_r) / cos(theta_r), sin(theta_r) = sin(theta) / n;
     * the line moves that far to the right (+x is image right here) */
    double tr = asin(sin(THETA) / 1.5), shift = 10 * sin(THETA - tr) / cos(tr) / 0.05;
    print_message("line at %g straight, %g through the glass: shift %g px, Snell %g px\n", straight,
                  bent, bent - straight, shift);
    assert_true(fabs(bent - straight - shift) < 1);
    /* an index of 1 bends nothing */
    assert_true(fabs(line_centre(1, 1) - straight) < 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shadow_falls_where_the_caster_blocks),
        cmocka_unit_test(test_mirror_shows_what_it_faces),
        cmocka_unit_test(test_refraction_shifts_by_snell),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
