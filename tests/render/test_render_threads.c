/*
 * test_render_threads.c - the image does not depend on the number of
 * render threads: a scene using every path of the renderer (lit DVR with
 * estimated normals and shadows, a reflecting DSR sphere, MIP, a
 * refracting slab, super-sampling, user callbacks on the workers) is
 * rendered with VL_THREADS = 1, 2 and 3 and compared byte for byte.
 */
#include "rtest.h"

static void blob(vlvector p, void *misc)
{
    (void)misc;
    double x = p[0] - 0.5, y = p[1] - 0.5, z = p[2] - 0.5, r2 = x * x + y * y + z * z;
    vlSet(VL_F, exp(-8 * r2) * (1 + 0.3 * sin(20 * p[0])));
    vlSet(VL_O, vlField(VL_F) > 0.5 ? 0.15 : 0);
}

static void ball(vlvector p, void *misc)
{
    (void)misc;
    double x = p[0] - 0.5, y = p[1] - 0.5, z = p[2] - 0.5;
    vlSet(VL_F, 0.5 - sqrt(x * x + y * y + z * z));
}

static char *render(const char *threads, size_t *n)
{
    const char *out = vlt_path("threads.ppm");
    setenv("VL_THREADS", threads, 1);
    vlInit();
    vlScene();
    vluCamera(0, 10, -120, 0, 0, 0);
    /* tiles of 64 x 16 (tiles.c): whole and cut ones along both axes */
    vlImage((vlstring)out, 150.0 / 45, 150, 45);
    vlSuperSample(2);
    vlBackground(0.1, 0.1, 0.2);
    vlAmbient(1, 1, 1, 0.3);
    vlDirectionalLight(1, -1, 1, 1, 1, 1, 1);
    vlPointLight(-40, 40, -40, VL_NOATTENUATION, 1, 0.8, 0.6, 0.5);
    vlToggle(VL_RECEIVESHADOWS, VL_TRUE);
    vlObject();                                /* lit, self-shadowing DVR */
    vlScale(40, 40, 40);
    vlTranslate(-45, -20, -20);
    vlFunction(VL_F | VL_O, blob, NULL);
    vlEstimateNormal();
    vlSet(VL_R | VL_KA | VL_KD, 0.8);
    vlSet(VL_G, 0.5);
    vlEnd();
    vlToggle(VL_REFLECTOBJECTS | VL_REFLECTBACKGROUND, VL_TRUE);
    vlRenderType(VL_DSR);
    vlObject();                                /* a reflecting sphere */
    vlScale(30, 30, 30);
    vlTranslate(10, -15, -15);
    vlFunction(VL_F, ball, NULL);
    vlEstimateNormal();
    vlSet(VL_O | VL_B | VL_KA | VL_KD, 0.9);
    vlSet(VL_KS, 0.5);
    vlSet(VL_N, 20);
    vlSurface(VL_F, 0.1);
    vlEnd();
    vlToggle(VL_REFLECTOBJECTS | VL_REFLECTBACKGROUND | VL_RECEIVESHADOWS, VL_FALSE);
    vlToggle(VL_REFRACT, VL_TRUE);
    vlRenderType(VL_DVR);
    vlObject();                                /* glass in front of both */
    vlScale(100, 10, 5);
    vlTranslate(-50, -5, -40);
    vlSet(VL_RFR, 1.4);
    vlSet(VL_O, 0.02);
    vlSet(VL_R | VL_G | VL_B | VL_KA, 1);
    vlEnd();
    vlToggle(VL_REFRACT, VL_FALSE);
    vlRenderType(VL_MIP);
    vlObject();                                /* MIP behind */
    vlScale(40, 40, 10);
    vlTranslate(10, 10, 30);
    vlFunction(VL_F | VL_O, blob, NULL);
    vlSet(VL_G | VL_KA, 1);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    unsetenv("VL_THREADS");
    return vlt_read_file(out, n);
}

static void test_thread_count_changes_nothing(void **state)
{
    (void)state;
    size_t n1, n2, n3;
    char *a = render("1", &n1), *b = render("2", &n2), *c = render("3", &n3);
    assert_non_null(a);
    assert_non_null(b);
    assert_non_null(c);
    assert_int_equal(n1, n2);
    assert_int_equal(n1, n3);
    assert_memory_equal(a, b, n1);
    assert_memory_equal(a, c, n1);
    /* a picture, not a blank: many different values */
    int seen[256] = {0}, distinct = 0;
    for (size_t i = n1 - 64 * 48 * 3; i < n1; i++)
        if (!seen[(unsigned char)a[i]]++)
            distinct++;
    assert_true(distinct > 40);
    free(a);
    free(b);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thread_count_changes_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
