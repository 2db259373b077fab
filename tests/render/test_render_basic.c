/*
 * test_render_basic.c - the renderer against direct computations: the
 * background, orthographic MIP and DVR of a volume against the same
 * projection computed from its voxels, Beer-Lambert through a constant
 * slab, vlWindow, super-sampling, a failed image write, and a ray that
 * passes an object's face by a rounding.
 *
 * The axis-aligned views put pixel (i, j) of an X x Y image on voxel
 * column (i, Y-1-j) (row 0 at the top, API.md semantics 8): the window is
 * Y units tall, X wide, centred on the volume, and rays run along +z, so
 * with unit step the samples fall on the voxel centres z = k + 1/2.
 */
#include <unistd.h>

#include "rtest.h"

/* ---- an empty scene is the background ------------------------------------- */

static void test_empty_background(void **state)
{
    (void)state;
    const char *out = vlt_path("empty.ppm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 2);
    vlImage((vlstring)out, 1.5, 9, 6);
    vlBackground(0.2, 0.4, 0.6);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    assert_int_equal(im.w, 9);
    assert_int_equal(im.h, 6);
    for (int y = 0; y < im.h; y++)
        for (int x = 0; x < im.w; x++) {
            const unsigned char *p = rt_at(&im, x, y);
            assert_int_equal(p[0], rt_q(0.2));
            assert_int_equal(p[1], rt_q(0.4));
            assert_int_equal(p[2], rt_q(0.6));
        }
    rt_free(&im);
}

/* ---- a ray past an object's face by a rounding misses it --------------------- */

/* The box x = -2.45 + [0, 2] ends at -0.45000000000000018 in doubles, and
 * the rays of column 0 run at x = -0.45, past it: the world box test
 * (render/clip.c) says so, where the object-space region, with its
 * margin, would let them in.  Column 1 and the rest miss by far. */
static void test_past_face_misses(void **state)
{
    (void)state;
    const char *out = vlt_path("face.ppm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 1);
    vlImage((vlstring)out, 1., 10, 10);
    vlAmbient(1, 1, 1, 1);
    vlObject();
    vlSet(VL_O, .5);
    vlSet(VL_R | VL_G | VL_B | VL_KA, 1);
    vlScale(2, 2, 2);
    vlTranslate(-2.45, -1, -1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    assert_true(-2.45 + 2 < -0.45);   /* the premise: the face lies below -0.45 */
    rt_img im;
    RT_READ(out, &im);
    for (int y = 0; y < im.h; y++)
        for (int x = 0; x < im.w; x++)
            assert_int_equal(rt_at(&im, x, y)[0], 0);
    rt_free(&im);
}

/* ---- MIP and DVR against the voxels ----------------------------------------- */

enum { VX = 6, VY = 5, VZ = 4 };

static void volume(unsigned char *v, unsigned seed)
{
    for (int i = 0; i < VX * VY * VZ; i++)
        v[i] = rt_rand(&seed);
}

static double voxel(const unsigned char *v, int i, int j, int k) { return v[i + VX * (j + VY * k)] / 255.0; }

/* Open a scene looking along +z at the VX x VY x VZ volume of dataset 1. */
static void volume_scene(const char *out)
{
    vlScene();
    rt_ortho(VX / 2.0, VY / 2.0, 0, 0, 0, 1, VY);
    vlImage((vlstring)out, (double)VX / VY, VX, VY);
}

static void test_mip_equals_column_maximum(void **state)
{
    (void)state;
    unsigned char v[VX * VY * VZ];
    const char *vol = vlt_path("mip.vlb"), *out = vlt_path("mip.ppm");
    volume(v, 7);
    assert_true(rt_write_vlb(vol, VX, VY, VZ, v));
    vlInit();
    vlLoad(1, (vlstring)vol);
    assert_vlerror(ERR_OK);
    volume_scene(out);
    vlAmbient(1, 1, 1, 1);
    vlRenderType(VL_MIP);
    vlObject();
    vlScale(VX, VY, VZ);
    vlInterpolationType(VL_NN, 0, 0);
    vlDataset(VL_O | VL_R | VL_G | VL_B, 1, VL_TRUE);
    vlSet(VL_KA, 1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    /* API.md semantics 7: the sample of greatest opacity m, coloured by its
     * ambient term ka Ia C = m, composited with its opacity m over black */
    rt_img im;
    RT_READ(out, &im);
    for (int y = 0; y < VY; y++)
        for (int x = 0; x < VX; x++) {
            double m = 0;
            for (int k = 0; k < VZ; k++)
                m = fmax(m, voxel(v, x, VY - 1 - y, k));
            for (int c = 0; c < 3; c++)
                assert_true(abs(rt_at(&im, x, y)[c] - rt_q(m * m)) <= 1);
        }
    rt_free(&im);
}

static void test_dvr_equals_compositing(void **state)
{
    (void)state;
    unsigned char v[VX * VY * VZ];
    const char *vol = vlt_path("dvr.vlb"), *out = vlt_path("dvr.ppm");
    const double bg[3] = {0.1, 0.2, 0.3};
    volume(v, 11);
    assert_true(rt_write_vlb(vol, VX, VY, VZ, v));
    vlInit();
    vlLoad(1, (vlstring)vol);
    volume_scene(out);
    vlBackground(bg[0], bg[1], bg[2]);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlObject();
    vlScale(VX, VY, VZ);
    vlInterpolationType(VL_NN, 0, 0);
    vlDataset(VL_O | VL_R | VL_B, 1, VL_TRUE);
    vlSet(VL_G, 0.5);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    /* API.md semantics 5 with s = d = 1: alpha = o, front to back, c = C */
    rt_img im;
    RT_READ(out, &im);
    for (int y = 0; y < VY; y++)
        for (int x = 0; x < VX; x++) {
            double acc[3] = {0, 0, 0}, a = 0;
            for (int k = 0; k < VZ; k++) {
                double o = voxel(v, x, VY - 1 - y, k), col[3] = {o, 0.5, o};
                for (int c = 0; c < 3; c++)
                    acc[c] += (1 - a) * o * col[c];
                a += (1 - a) * o;
            }
            for (int c = 0; c < 3; c++)
                assert_true(abs(rt_at(&im, x, y)[c] - rt_q(acc[c] + (1 - a) * bg[c])) <= 1);
        }
    rt_free(&im);
}

/* ---- Beer-Lambert --------------------------------------------------------------- */

/* The grey of a 4 x 4 x L slab of opacity o seen face on with vlStepSize(s, d). */
static int slab_grey(double o, double L, double s, double d)
{
    const char *out = vlt_path("slab.pgm");
    vlInit();
    vlScene();
    rt_ortho(2, 2, 0, 0, 0, 1, 4);
    vlImage((vlstring)out, 1, 4, 4);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlStepSize(s, d);
    vlObject();
    vlScale(4, 4, L);
    vlSet(VL_O, o);
    vlSet(VL_R | VL_G | VL_B, 1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    assert_int_equal(im.c, 1);
    int g = rt_at(&im, 1, 2)[0];
    for (int i = 0; i < 16; i++)
        assert_int_equal(im.px[i], g);   /* a uniform slab: every pixel alike */
    rt_free(&im);
    return g;
}

static void test_beer_lambert(void **state)
{
    (void)state;
    /* opacity o per distance d: a thickness L lets (1 - o)^(L/d) through,
     * whatever the sampling interval */
    int want = rt_q(1 - pow(0.9, 10));
    assert_true(abs(slab_grey(0.1, 10, 1, 1) - want) <= 1);
    assert_true(abs(slab_grey(0.1, 10, 0.5, 1) - want) <= 1);
    want = rt_q(1 - pow(0.9, 10 / 2.0));
    assert_true(abs(slab_grey(0.1, 10, 0.5, 2) - want) <= 1);
    assert_true(abs(slab_grey(0.1, 10, 2.5, 2) - want) <= 1);
}

/* ---- vlWindow ------------------------------------------------------------------------ */

static void window_check(int x1, int y1, int x2, int y2, int lox, int loy, int hix, int hiy)
{
    const char *out = vlt_path("window.ppm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 2);
    vlImage((vlstring)out, 8.0 / 6, 8, 6);
    vlBackground(1, 1, 1);
    vlWindow(x1, y1, x2, y2);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    for (int y = 0; y < im.h; y++)
        for (int x = 0; x < im.w; x++) {
            int in = x >= lox && x <= hix && y >= loy && y <= hiy;
            for (int c = 0; c < 3; c++)
                assert_int_equal(rt_at(&im, x, y)[c], in ? 255 : 0);
        }
    rt_free(&im);
}

static void test_window(void **state)
{
    (void)state;
    window_check(5, 3, 2, 1, 2, 1, 5, 3);        /* corners in either order */
    window_check(-3, 4, 2, 100, 0, 4, 2, 5);     /* clipped to the image */
}

/* ---- super-sampling ---------------------------------------------------------------------- */

/* Row of a 4 x 1 image over x in [0, 4] of an opaque white box x in [0, 1.4]. */
static void supersample_row(int ss, int row[4])
{
    const char *out = vlt_path("ss.ppm");
    vlInit();
    vlScene();
    rt_ortho(2, 0.5, 0, 0, 0, 1, 1);
    vlImage((vlstring)out, 4, 4, 1);
    vlSuperSample(ss);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlObject();
    vlScale(1.4, 1, 1);
    vlSet(VL_O | VL_R | VL_G | VL_B, 1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    rt_img im;
    RT_READ(out, &im);
    for (int x = 0; x < 4; x++)
        row[x] = rt_at(&im, x, 0)[0];
    rt_free(&im);
}

static void test_supersample_half_pixel(void **state)
{
    (void)state;
    int row[4];
    /* one ray at the centre x = 1.5 misses the box */
    supersample_row(1, row);
    assert_int_equal(row[0], 255);
    assert_int_equal(row[1], 0);
    assert_int_equal(row[2], 0);
    /* 2 x 2 rays at x = 1.25, 1.75; 4 x 4 at 1.125 ... 1.875: half inside */
    supersample_row(2, row);
    assert_int_equal(row[0], 255);
    assert_int_equal(row[1], rt_q(0.5));
    assert_int_equal(row[2], 0);
    supersample_row(4, row);
    assert_int_equal(row[1], rt_q(0.5));
    assert_int_equal(row[3], 0);
}

/* ---- a failed write -------------------------------------------------------------------------- */

static void test_write_failure(void **state)
{
    (void)state;
    const char *out = vlt_path("no-such-folder/x.ppm");
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 2);
    vlImage((vlstring)out, 1, 4, 4);
    vlEnd();
    assert_vlerror(ERR_FILEERROR);
    vlEnd();
    assert_int_equal(access(out, F_OK), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty_background),
        cmocka_unit_test(test_past_face_misses),
        cmocka_unit_test(test_mip_equals_column_maximum),
        cmocka_unit_test(test_dvr_equals_compositing),
        cmocka_unit_test(test_beer_lambert),
        cmocka_unit_test(test_window),
        cmocka_unit_test(test_supersample_half_pixel),
        cmocka_unit_test(test_write_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
