/*
 * test_soak.c - load: hundreds of scenes rendered in one process, with
 * datasets, mappings and trajectories created in each scene and freed when
 * it ends, objects of every render type with children, callbacks,
 * deformations, voxelisations and render textures, and vlInit ... vlEnd
 * run again every so often (every 100 scenes).  Memory must stay flat:
 * the heap in use (glibc's count, all arenas) and the resident set are
 * measured at the same point of a life (50 scenes after a vlInit) after
 * N = 950 and 2N = 1950 scenes; over those 1000 scenes the heap may grow by
 * HEAP_SLACK at most -- 16 bytes a scene -- and the resident set by
 * RSS_SLACK.  (The first few lives warm up: glibc's arenas and caches
 * take a few kB more in each until about scene 600, then nothing.)  A
 * leak of one small block a scene fails it: test_soak_detects_a_leak runs
 * the same soak keeping 48 bytes a scene and must see it.  Every scene's
 * vlEnd must succeed.
 *
 * Under AddressSanitizer the resident set is the sanitizer's (its
 * quarantine keeps freed memory for a while) and glibc sees nothing: the
 * bounds are not checked there; the leak checker looks at the end instead.
 * The render threads are the default count, so worker threads' memory
 * counts too.  glibc's per-thread caches are off (main).
 */
#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fault/fault.h"
#include "render/rtest.h"

#if defined(__SANITIZE_ADDRESS__)
#define SOAK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SOAK_ASAN 1
#endif
#endif
#ifndef SOAK_ASAN
#define SOAK_ASAN 0
#endif

#define SCENES 2000
#define MARK(s) ((s) == 950 ? 0 : (s) == 1950 ? 1 : -1)
#define HEAP_SLACK (16 * 1024)           /* bytes the heap may drift over 1000 scenes */
#define RSS_SLACK (1024 * 1024)

static long rss_bytes(void)
{
    long pages = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (f) {
        if (fscanf(f, "%ld %ld", &pages, &resident) != 2)
            resident = 0;
        fclose(f);
    }
    return resident * sysconf(_SC_PAGESIZE);
}

static char vol[700], img[700];

static void inputs(void)
{
    snprintf(vol, sizeof vol, "%s", vlt_path("soak.vlb"));
    snprintf(img, sizeof img, "%s", vlt_path("soak.ppm"));
    unsigned char ball[8 * 8 * 8];
    for (int k = 0; k < 8; k++)
        for (int j = 0; j < 8; j++)
            for (int i = 0; i < 8; i++) {
                double x = (i - 3.5) / 4, y = (j - 3.5) / 4, z = (k - 3.5) / 4;
                ball[(k * 8 + j) * 8 + i] = (unsigned char)fmax(0, 255 * (1 - sqrt(x * x + y * y + z * z)));
            }
    assert_true(rt_write_vlb(vol, 8, 8, 8, ball));
    FILE *f = fopen(img, "wb");
    assert_non_null(f);
    fprintf(f, "P6\n4 4\n255\n");
    for (int i = 0; i < 48; i++)
        fputc(i * 5, f);
    assert_int_equal(fclose(f), 0);
}

static void blob(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    double f = 0;
    for (int i = 0; i < vlChildCount(); i++)
        f += vlChildField(VL_F, i);
    vlSet(VL_F, f);
    vlSet(VL_O, f > .3 ? .4 : 0);
}

static void wave(vlvector p, void *misc)
{
    (void)misc;
    p[0] += .05 * sin(6 * p[1]);
}

static double map[] = {0, 0, 0, 0, .5, .2, 1, .5, 1, .8, 0, 1};
static double curve[] = {.5, .5, 0, .8, .5, .3, .2, .5, .7, .5, .5, 1};

/* One scene; variant s picks what is in it. */
static void scene(int s)
{
    char out[700], vox[700], tex[700];
    snprintf(out, sizeof out, "%s", vlt_path(s % 2 ? "soak-a.png" : "soak-b.ppm"));
    snprintf(vox, sizeof vox, "%s", vlt_path("soak-v.vlb"));
    snprintf(tex, sizeof tex, "%s", vlt_path("soak-t.pgm"));
    vlScene();
    vlLoad(10, vol);
    vlLoad(11, img);                                  /* ids 11, 12, 13 */
    vlMapping(5, VL_RAMP, 2, 4, map);
    vlTrajectory(5, VL_BEZIER3, curve, NULL, NULL);
    vluCamera(0, 0, -40, 0, 0, 0);
    vlImage(out, 1, 16, 16);
    vlAmbient(1, 1, 1, .2);
    vlPointLight(10, 10, -10, VL_NOATTENUATION, 1, 1, 1, 1);
    if (s % 4 == 0)
        vlToggle(VL_RECEIVESHADOWS | VL_REFLECTOBJECTS, VL_TRUE);
    vlRenderType(s % 3 == 0 ? VL_DSR : s % 3 == 1 ? VL_MIP : VL_DVR);

    vlObject();                                       /* a dataset through a transfer function */
    vlScale(8, 8, 8);
    vlTranslate(-12, -4, -4);
    vlDataset(VL_F, 10, VL_TRUE);
    vlMap(VL_O, VL_F, 5, 1);
    vlMap(VL_R | VL_G, VL_F, 5, 2);
    vlSet(VL_KA | VL_KD | VL_B, .6);
    vlEstimateNormal();
    vlSurface(VL_F, .5);
    if (s % 7 == 0)
        vlRenderTexture(VL_SPHERICAL, tex, VL_8BIT, 6, 6);
    vlEnd();

    vlObject();                                       /* a parent of two balls */
    for (int c = 0; c < 2; c++) {
        vlObject();
        vlScale(5, 5, 5);
        vlTranslate(-4 + 3 * c, -2, -2);
        vlFunction(VL_F, vluSphere, NULL);
        vlEnd();
    }
    vlFunction(VL_O | VL_F, blob, NULL);
    vlSet(VL_R | VL_KA, .8);
    vlSurface(VL_F, .3);
    vlEnd();

    vlObject();                                       /* swept, textured, deformed */
    vlScale(8, 8, 8);
    vlTranslate(5, -4, -4);
    vlSweep(VL_F, 11, 5, VL_TRUE);
    vlTexture(VL_R | VL_G | VL_B, VL_CYLINDRICAL, 11 + s % 3, VL_TRUE);
    vlSet(VL_O | VL_KA, .5);
    vlSTF(wave, NULL);
    if (s % 5 == 0) {
        vlvector c[4][4][4];
        for (int i = 0; i < 64; i++) {
            double *q = c[i / 16][i / 4 % 4][i % 4];
            q[0] = i / 16 / 3. + (i % 4 == 1 ? .05 : 0);
            q[1] = i / 4 % 4 / 3.;
            q[2] = i % 4 / 3.;
        }
        vlFreeForm(c, 4);
    }
    vlSurface(VL_F, .5);
    vlEnd();

    if (s % 5 == 0) {
        vlvoxelize v = {VL_O | VL_F, {-12, -4, -4}, {13, 4, 4}, 0, 1, {6, 3, 3}, VL_UINT16, VL_BIG, vox};
        vlVoxelize(&v);
    }
    vlEnd();
    if (vlError() != ERR_OK)
        fail_msg("scene %d: vlEnd gave %s", s, vlErrorString(vlError()));
}

static void *kept[SCENES];

/* The soak; leak > 0 keeps `leak` bytes a scene (the check of the check). */
static int soak(size_t leak)
{
    inputs();
    long heap[2] = {0}, rss[2] = {0};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    vlInit();
    for (int s = 0; s < SCENES; s++) {
        if (s % 100 == 99) {                           /* the whole life again */
            vlEnd();
            vlInit();
        }
        scene(s);
        if (leak)
            kept[s] = malloc(leak);
        int m = MARK(s);
        if (m >= 0) {
            malloc_trim(0);                     /* free memory back to the system, then measure */
            heap[m] = (long)flt_heap();
            rss[m] = rss_bytes();
        }
    }
    vlEnd();
    clock_gettime(CLOCK_MONOTONIC, &t1);
    for (int s = 0; s < SCENES; s++) {
        free(kept[s]);
        kept[s] = NULL;
    }
    print_message("  %d scenes in %.1f s%s; heap after 950 and 1950 scenes: %ld, %ld B; "
                  "resident %ld, %ld kB\n", SCENES,
                  (double)(t1.tv_sec - t0.tv_sec) + (t1.tv_nsec - t0.tv_nsec) / 1e9,
                  leak ? " (a block kept each scene)" : "", heap[0], heap[1], rss[0] / 1024, rss[1] / 1024);
    if (SOAK_ASAN)
        return 1;
    int flat = 1;
    if (heap[1] > heap[0] + HEAP_SLACK) {
        print_message("  the heap grew by %ld bytes from scene 950 to 1950\n", heap[1] - heap[0]);
        flat = 0;
    }
    if (rss[1] > rss[0] + RSS_SLACK) {
        print_message("  the resident set grew by %ld kB from scene 950 to 1950\n", (rss[1] - rss[0]) / 1024);
        flat = 0;
    }
    return flat;
}

static void test_soak(void **state)
{
    (void)state;
    if (!soak(0))
        fail_msg("memory is not flat over %d scenes", SCENES);
}

/* The measurement can fail: the same soak keeping 48 bytes a scene (the
 * smallest leak a scene could have: one small vlib object) is caught. */
static void test_soak_detects_a_leak(void **state)
{
    (void)state;
    if (SOAK_ASAN)
        skip();
    if (soak(48))
        fail_msg("a leak of 48 bytes a scene went unseen");
}

/* glibc counts the blocks its per-thread caches (tcache) keep as in use,
 * and which render thread frees what, so which cache keeps it, changes
 * with the scheduling: beside a busy core the heap so counted drifted by
 * up to 19 kB over 1000 scenes in one run of five, with nothing leaked.
 * The soak runs with those caches off (the process starts again so), and
 * counts what the program holds. */
#define NO_TCACHE "glibc.malloc.tcache_count=0"

int main(int argc, char **argv)
{
    (void)argc;
    const char *t = getenv("GLIBC_TUNABLES");
    if (!SOAK_ASAN && (!t || !strstr(t, NO_TCACHE))) {
        char all[1024];   /* the tunables already set, and this one */
        snprintf(all, sizeof all, "%s%s" NO_TCACHE, t ? t : "", t && *t ? ":" : "");
        setenv("GLIBC_TUNABLES", all, 1);
        execv("/proc/self/exe", argv);
        /* no /proc: run as we are, the bounds then hold on a quiet machine */
        print_message("test_soak: cannot start again without the thread caches (%s)\n",
                      strerror(errno));
    }
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_soak), cmocka_unit_test(test_soak_detects_a_leak)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
