/*
 * test_render_texture.c - vlRenderTexture distance maps against the depth
 * of analytic shapes: a wedge seen from its z = 0 face (opacity, 16-bit)
 * and a slanted surface seen from its x = 1 face (a vlSurface wins over
 * the opacity, 8-bit).  The planes' rays cross the whole unit domain, so
 * a texel is the depth of the first hit in object units, 1 for none.
 * With vlSuperSample(s) a texel is the average of s x s rays through the
 * centres of an s x s grid of its cells: a sphere's map against that
 * average of its analytic depth.  And a map does not depend on the number
 * of render threads.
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

/* opaque inside a sphere of radius BALL_R about the centre */
#define BALL_R 0.4
static void ball(vlvector p, void *misc)
{
    (void)misc;
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5;
    vlSet(VL_O, x * x + y * y + z * z < BALL_R * BALL_R ? 1 : 0);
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
static void texture_scene_ss(void (*fn)(vlvector, void *), int fields, int surface, vlenum type,
                             const char *map, vlenum bpp, int w, int h, int ss, double step)
{
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 1);
    vlImage((vlstring)vlt_path("texture-scene.ppm"), 1, 2, 2);
    vlSuperSample(ss);
    vlStepSize(step, 1);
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

static void texture_scene(void (*fn)(vlvector, void *), int fields, int surface, vlenum type,
                          const char *map, vlenum bpp, int w, int h)
{
    texture_scene_ss(fn, fields, surface, type, map, bpp, w, h, 1, 0.5);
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

/* VL_PLANEZ1 depth of the ball at (u, v): its near side, 1 off it.  A ray
 * whose chord is shorter than the step (0.005 here) may be missed by the
 * samples: *near says it passes that close to the rim. */
static double ball_depth(double u, double v, int *near)
{
    double r2 = (u - .5) * (u - .5) + (v - .5) * (v - .5), c2 = BALL_R * BALL_R - r2;
    *near |= fabs(c2) < 1e-4;
    return c2 > 0 ? 0.5 - sqrt(c2) : 1;
}

static void test_supersampled_sphere(void **state)
{
    (void)state;
    enum { W = 20, H = 16, SS = 3 };
    const char *map = vlt_path("ball.pgm");
    unsigned v[W * H];
    int near = 0, differ = 0;
    texture_scene_ss(ball, VL_O, 0, VL_PLANEZ1, map, VL_16BIT, W, H, SS, 0.05);
    assert_true(read_pgm16(map, W, H, v));
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double want = 0, centre = ball_depth((i + .5) / W, 1 - (j + .5) / H, &near);
            for (int sy = 0; sy < SS; sy++)
                for (int sx = 0; sx < SS; sx++)
                    want += ball_depth((i + (sx + .5) / SS) / W, 1 - (j + (sy + .5) / SS) / H, &near);
            want /= SS * SS;
            /* one level: the hit is bisected to 1e-9, then rounded */
            assert_true(fabs(v[j * W + i] - want * 65535) <= 1);
            differ += fabs(centre - want) * 65535 > 10;   /* one ray a texel would not do */
        }
    assert_false(near);          /* no ray of this grid grazes the ball */
    assert_true(differ > W * H / 4);
}

/* The same map from 1, 2 and 3 render threads, byte for byte. */
static void test_map_threads(void **state)
{
    (void)state;
    const char *map = vlt_path("threads.pgm");
    char *first = NULL;
    size_t n0 = 0;
    for (int t = 1; t <= 3; t++) {
        char env[4];
        size_t n;
        snprintf(env, sizeof env, "%d", t);
        setenv("VL_THREADS", env, 1);
        texture_scene_ss(ball, VL_O, 0, VL_SPHERICAL, map, VL_16BIT, 50, 40, 2, 0.3);
        char *b = vlt_read_file(map, &n);
        assert_non_null(b);
        if (!first) {
            first = b;
            n0 = n;
            continue;
        }
        assert_int_equal(n, n0);
        assert_memory_equal(b, first, n);
        free(b);
    }
    free(first);
    unsetenv("VL_THREADS");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_opacity_depth_16bit),
        cmocka_unit_test(test_surface_depth_8bit),
        cmocka_unit_test(test_supersampled_sphere),
        cmocka_unit_test(test_map_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
