/*
 * test_render_memory.c - running out of memory while a scene renders:
 * each allocation the render makes fails in turn (vl_alloc_fail_at), and
 * every outcome is either ERR_INSUFFICIENTMEMORY with no image file, or
 * ERR_OK with the image a healthy render gives (a worker that cannot get
 * its scratch leaves its tiles to the others).  One thread, so that the
 * n-th allocation is the same one each time.
 */
#include <unistd.h>

#include "rtest.h"
#include "util/util.h"

static void ball(vlvector p, void *misc)
{
    (void)misc;
    double x = p[0] - 0.5, y = p[1] - 0.5, z = p[2] - 0.5;
    vlSet(VL_F, 0.5 - sqrt(x * x + y * y + z * z));
}

/* Build the scene and close it with the n-th allocation from there
 * failing (0: none); returns the scene's error. */
static vlenum render(const char *out, long n, long *allocs)
{
    vlInit();
    vlScene();
    rt_ortho(0, 0, 0, 0, 0, 1, 40);
    vlImage((vlstring)out, 1, 24, 24);
    vlAmbient(1, 1, 1, 0.2);
    vlDirectionalLight(1, -1, 1, 1, 1, 1, 1);
    vlToggle(VL_RECEIVESHADOWS | VL_REFLECTOBJECTS, VL_TRUE);
    vlRenderType(VL_DSR);
    vlObject();
    vlScale(40, 40, 40);
    vlTranslate(-20, -20, -20);
    vlFunction(VL_F, ball, NULL);
    vlEstimateNormal();
    vlSet(VL_O | VL_R | VL_G | VL_KA | VL_KD | VL_KS, 0.8);
    vlSurface(VL_F, 0.2);
    vlEnd();
    long before = vl_alloc_count();
    vl_alloc_fail_at(n);
    vlEnd();
    vlenum e = vlError();
    vl_alloc_fail_at(0);
    *allocs = vl_alloc_count() - before;
    vlEnd();
    return e;
}

static void test_every_allocation_may_fail(void **state)
{
    (void)state;
    const char *ref = vlt_path("mem-ref.ppm"), *out = vlt_path("mem.ppm");
    long total, used;
    size_t nref, nout;
    setenv("VL_THREADS", "1", 1);
    assert_int_equal(render(ref, 0, &total), ERR_OK);
    char *want = vlt_read_file(ref, &nref);
    assert_non_null(want);
    assert_true(total >= 4);
    int failed = 0;
    for (long n = 1; n <= total; n++) {
        unlink(out);
        vlenum e = render(out, n, &used);
        if (e == ERR_OK) {
            char *got = vlt_read_file(out, &nout);
            assert_non_null(got);
            assert_int_equal(nout, nref);
            assert_memory_equal(got, want, nref);
            free(got);
        } else {
            assert_int_equal(e, ERR_INSUFFICIENTMEMORY);
            assert_int_equal(access(out, F_OK), -1);
            failed++;
        }
    }
    print_message("%ld allocations, %d failures reported\n", total, failed);
    assert_true(failed >= 3);
    free(want);
    unsetenv("VL_THREADS");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_allocation_may_fail),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
