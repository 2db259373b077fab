/*
 * test_render_scenes.c - one program, several scenes: each scene renders
 * on its own vlEnd into its own image (API.md vlScene), and resources live
 * as semantics 14 says: a mapping of the top block serves every scene; one
 * defined in a scene is gone after it, so its id can be taken again.
 */
#include "rtest.h"

/* A scene whose whole image shows an opaque slab of colour mapping `id`
 * gives at 0.5 (RECEIVELIGHT off, so the colour is the field). */
static void slab_scene(const char *out, int id, double bg)
{
    vlScene();
    rt_ortho(0, 5, 5, 0, 0, 1, 4);
    vlImage((vlstring)out, 1., 4, 4);
    vlBackground(bg, bg, bg);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlObject();
    vlScale(20, 20, 10);
    vlTranslate(-10, -5, 0);
    vlSet(VL_O, 1.);
    vlSet(VL_F, .5);
    vlMap(VL_R | VL_G | VL_B, VL_F, id, 1);
    vlEnd();
    vlEnd();
}

static int grey(const char *path)
{
    rt_img im;
    RT_READ(path, &im);
    int v = rt_at(&im, 1, 1)[0];
    for (int y = 0; y < im.h; y++)
        for (int x = 0; x < im.w; x++)
            assert_int_equal(rt_at(&im, x, y)[0], v);
    rt_free(&im);
    return v;
}

static void test_scenes_and_lifetimes(void **state)
{
    (void)state;
    vlfloat top[] = {0., .2, 1., .2};      /* ramp: .2 everywhere */
    vlfloat mine[] = {0., .8, 1., .8};     /* .8 */
    vlfloat again[] = {0., .4, 1., .4};    /* .4 */
    const char *a = vlt_path("a.ppm"), *b = vlt_path("b.ppm"), *c = vlt_path("c.ppm");
    vlInit();
    vlMapping(1, VL_RAMP, 1, 2, top);
    slab_scene(a, 1, 0.);
    assert_vlerror(ERR_OK);
    vlScene();
    vlMapping(2, VL_RAMP, 1, 2, mine);
    assert_vlerror(ERR_OK);
    vlEnd();
    /* mapping 2 went with its scene: the id is free, mapping 1 stays */
    vlMapping(2, VL_RAMP, 1, 2, again);
    assert_vlerror(ERR_OK);
    slab_scene(b, 2, 0.);
    assert_vlerror(ERR_OK);
    slab_scene(c, 1, 0.);
    assert_vlerror(ERR_OK);
    vlMapping(1, VL_RAMP, 1, 2, mine);      /* the top block's id is still taken */
    assert_vlerror(ERR_BADID);
    vlEnd();
    assert_int_equal(grey(a), rt_q(.2));
    assert_int_equal(grey(b), rt_q(.4));
    assert_int_equal(grey(c), rt_q(.2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scenes_and_lifetimes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
