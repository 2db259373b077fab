/*
 * test_render_texture.c - vlRenderTexture distance maps against the depth
 * of analytic shapes: a wedge seen from its z = 0 face (opacity, 16-bit)
 * and a slanted surface seen from its x = 1 face (a vlSurface wins over
 * the opacity, 8-bit).  The planes' rays cross the whole unit domain, so
 * a texel is the depth of the first hit in object units, 1 for none.
 */
#include "rtest.h"

/* opaque where z > 1/4 + u/2, for x < 0.8 only */
static void wedge(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, p[0] < 0.8 && p[2] > 0.25 + 0.5 * p[0] ? 1 : 0);
}

/* F = x - 0.3 - 0.4 y: zero on a slanted plane */
static void slant(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, p[0] - 0.3 - 0.4 * p[1]);
}

/* Read a 16-bit binary PGM into v (w x h values). */
static int read_pgm16(const char *path, int w, int h, unsigned *v)
{
    size_t n;
    char *b = vlt_read_file(path, &n);
    int fw, fh, max, off = 0;
    if (!b)
        return 0;
    int ok = sscanf(b, "P5 %d %d %d%n", &fw, &fh, &max, &off) == 3 && fw == w && fh == h &&
             max == 65535 && (size_t)off + 1 + 2 * (size_t)w * (size_t)h == n;
    for (int i = 0; ok && i < w * h; i++)
        v[i] = (unsigned)(unsigned char)b[off + 1 + 2 * i] << 8 | (unsigned char)b[off + 2 + 2 * i];
    free(b);
    return ok;
}

/* A scene (with a tiny image, so that it renders) around one object whose
 * program `fn` sets fields; the object asks for a distance map. */
static void texture_scene(void (*fn)(vlvector, void *), int fields, int surface, vlenum type,
                          const char *map, vlenum bpp, int w, int h)
{
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 1);
    vlImage((vlstring)vlt_path("texture-scene.ppm"), 1, 2, 2);
    vlStepSize(0.5, 1);
    vlObject();
    vlScale(10, 10, 10);
    vlFunction(fields, fn, NULL);
    if (surface)
        vlSurface(VL_F, 0);
    vlRenderTexture(type, (vlstring)map, bpp, w, h);
    assert_vlerror(ERR_OK);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
}

static void test_opacity_depth_16bit(void **state)
{
    (void)state;
    enum { W = 20, H = 8 };
    const char *map = vlt_path("wedge.pgm");
    unsigned v[W * H];
    texture_scene(wedge, VL_O, 0, VL_PLANEZ1, map, VL_16BIT, W, H);
    assert_true(read_pgm16(map, W, H, v));
    /* VL_PLANEZ1: texel (u, v) looks from (u, v, 0) along +z */
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double u = (i + 0.5) / W, want = u < 0.8 ? 0.25 + 0.5 * u : 1;
            assert_true(fabs(v[j * W + i] - want * 65535) <= 2);
        }
}

static void test_surface_depth_8bit(void **state)
{
    (void)state;
    enum { W = 6, H = 10 };
    const char *map = vlt_path("slant.pgm");
    texture_scene(slant, VL_F | VL_O, 1, VL_PLANEX2, map, VL_8BIT, W, H);
    rt_img im;
    RT_READ(map, &im);
    assert_int_equal(im.c, 1);
    /* VL_PLANEX2: texel (u, v) looks from (1, v, u) along -x and meets
     * x = 0.3 + 0.4 v at depth 0.7 - 0.4 v; row 0 is the top, v near 1 */
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double vv = 1 - (j + 0.5) / H;
            assert_true(abs(rt_at(&im, i, j)[0] - rt_q(0.7 - 0.4 * vv)) <= 1);
        }
    rt_free(&im);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_opacity_depth_16bit),
        cmocka_unit_test(test_surface_depth_8bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
