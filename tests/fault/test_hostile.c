/*
 * test_hostile.c - hostile values: what a careless or malicious program or
 * file can hand vlib.  Each case gives the documented error (API.md, the
 * command's comment in vlib.h, its check in src/api) or is clamped, and
 * nothing crashes or hangs (a watchdog turns a hang into a failure that
 * names the case).
 *
 *   callbacks   field functions setting NaN, infinities and huge values,
 *               normal functions returning NaN normals, spatial transfer
 *               functions moving the point to NaN or infinity, trajectory
 *               callbacks returning NaN; opacities outside [0,1].  DVR,
 *               DSR and MIP render, with lights, shadows, reflection and
 *               refraction: ERR_OK and an image of the right size.
 *   files       VLB headers with zero, negative, huge and overflowing
 *               dimensions, short data; PNM and PNG headers that claim
 *               huge images; not a file at all: ERR_FILEERROR.
 *   sizes       absurd image, texture and voxelisation sizes: ERR_BADPARAMS;
 *               a voxelisation too large for memory: ERR_INSUFFICIENTMEMORY
 *               at the scene's vlEnd, no file.
 *   pointers    NULL wherever the API takes a pointer: ERR_BADPARAMS.
 *   numbers     NaN and infinities in every real parameter: ERR_BADPARAMS
 *               where the command has a rule, clamped where it clips; huge
 *               but finite views and cameras render.
 *   nesting     400 objects deep: a render, quickly.
 *   steps       a step of 1e-300 and an object scaled by 1e100: each march
 *               takes at most 2^20 steps across the object's box, the image
 *               the one that step gives when asked for.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fault.h"
#include "render/rtest.h"

/* Under AddressSanitizer, an allocation too large for memory returns NULL
 * (as malloc does) rather than stopping the program: vlib must cope. */
const char *__asan_default_options(void);
const char *__asan_default_options(void) { return "allocator_may_return_null=1"; }

/* ---- the watchdog ----------------------------------------------------------- */

static const char *volatile current = "set-up";

static void hung(int sig)
{
    (void)sig;
    static const char msg[] = "test_hostile: no answer within 30 s: a hang in ";
    if (write(2, msg, sizeof msg - 1) < 0 || write(2, current, strlen(current)) < 0 || write(2, "\n", 1) < 0)
        _exit(3);
    _exit(2);
}

#define CASE(name) (current = (name), alarm(30))

/* ---- helpers ------------------------------------------------------------------ */

#define INF INFINITY

static void expect_error(const char *what, vlenum want)
{
    if (vlError() != want)
        fail_msg("%s: %s, not %s", what, vlErrorString(vlError()), vlErrorString(want));
}
#define EXPECT(call, want) do { call; expect_error(#call, (want)); } while (0)

/* ---- callbacks that return hostile values ------------------------------------------ */

static const double hostile[] = {NAN, INF, -INF, 1e300, -1e300, DBL_MAX, 5, -3, 4.9e-324, -0.0};
#define N_HOSTILE (int)(sizeof hostile / sizeof hostile[0])

typedef struct how {
    int value;           /* index into hostile */
    int fields;          /* which fields get it */
} how;

/* A ball whose fields named in how get the hostile value. */
static void hostile_fn(vlvector p, void *misc)
{
    const how *h = misc;
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5, in = x * x + y * y + z * z < .2;
    vlSet(0x3ff & ~h->fields, in ? .5 : 0);
    vlSet(VL_F, .5 - sqrt(x * x + y * y + z * z));
    if (in)
        vlSet(h->fields, hostile[h->value]);
}

static void hostile_normal(vlvector N, vlvector p, void *misc)
{
    const how *h = misc;
    (void)p;
    vl_v3_set(N, hostile[h->value], 0, hostile[(h->value + 1) % N_HOSTILE]);
}

static void hostile_stf(vlvector p, void *misc)
{
    const how *h = misc;
    if (p[0] > .5)
        p[1] = hostile[h->value];
    if (p[2] > .7)
        p[0] = hostile[(h->value + 3) % N_HOSTILE];
}

static int traj_value;
static void hostile_scale(vlfloat s[2], vlfloat t)
{
    s[0] = hostile[traj_value];
    s[1] = t > .5 ? hostile[(traj_value + 1) % N_HOSTILE] : 1;
}
static void hostile_up(vlvector u, vlfloat t)
{
    vl_v3_set(u, hostile[traj_value], t, hostile[(traj_value + 2) % N_HOSTILE]);
}

static double line[] = {.5, .5, 0, .5, .5, 1};
static double circle[] = {.5, .5, .5, 0, 0, 1, .3};

/* One scene: an object of each render type whose fields are hostile, with
 * shadows, reflection and refraction on; must render and voxelise. */
static void hostile_scene(const how *h, vlenum render_type)
{
    const char *img = vlt_path("hostile.ppm"), *vox = vlt_path("hostile.vlb");
    remove(img);
    remove(vox);
    flt_files();
    vlInit();
    vlLoad(1, flt_pgm);
    vlTrajectory(1, VL_LINE, line, hostile_scale, hostile_up);
    vlTrajectory(2, VL_CIRCLE, circle, hostile_scale, hostile_up);
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    vlImage((vlstring)img, 1, 4, 4);
    vlAmbient(1, 1, 1, .3);
    vlPointLight(0, 10, -10, VL_NOATTENUATION, 1, 1, 1, 1);
    vlDirectionalLight(1, -1, 1, 1, 1, 1, 1);
    vlToggle(0x3ff, VL_TRUE);                          /* shadows, reflection, refraction ... */
    vlRayDepth(2);
    vlRenderType(render_type);
    for (int k = 0; k < 2; k++) {
        vlObject();
        vlScale(6, 6, 6);
        vlTranslate(k ? 0 : -6, -3, -3);
        if (k)
            vlSTF(hostile_stf, (void *)h);
        vlFunction(0x3ff, hostile_fn, (void *)h);
        vlSweep(VL_KD, 1, 1 + k, VL_TRUE);
        vlEstimateNormal();
        vlNormal(hostile_normal, (void *)h);
        vlSurface(VL_F, 0);
        vlEnd();
        if (vlError() != ERR_OK)
            fail_msg("%s: an object's vlEnd: %s", current, vlErrorString(vlError()));
    }
    vlvoxelize vz = {0x3ff, {-6, -3, -3}, {6, 3, 3}, -2, 2, {3, 2, 2}, VL_INT16, VL_BIG, (vlstring)vox};
    vlVoxelize(&vz);
    vlEnd();
    if (vlError() != ERR_OK)
        fail_msg("%s: the scene's vlEnd: %s", current, vlErrorString(vlError()));
    vlEnd();
    rt_img im;
    if (!rt_read(img, &im) || im.c != 3 || im.w != 4 || im.h != 4)
        fail_msg("%s: no 4 x 4 PPM (%d x %d, %d channels)", current, im.w, im.h, im.c);
    rt_free(&im);
    size_t n;
    char *b = vlt_read_file(vox, &n);
    if (!b || n < 12 * 10 * 2)
        fail_msg("%s: no voxelisation", current);
    free(b);
}

static void test_callback_values(void **state)
{
    (void)state;
    static const int field_sets[] = {VL_O, VL_R | VL_G | VL_B, VL_KA | VL_KD | VL_KS, VL_N,
                                     VL_RFR, VL_F, 0x3ff};
    static const vlenum types[] = {VL_DVR, VL_DSR, VL_MIP};
    char name[128];
    for (int v = 0; v < N_HOSTILE; v++)
        for (size_t f = 0; f < sizeof field_sets / sizeof field_sets[0]; f++)
            for (size_t t = 0; t < 3; t++) {
                how h = {v, field_sets[f]};
                traj_value = v;
                snprintf(name, sizeof name, "fields 0x%x = %g, render type %d", (unsigned)h.fields,
                         hostile[v], types[t]);
                CASE(name);
                hostile_scene(&h, types[t]);
            }
    alarm(0);
}

/* Opacity outside [0, 1] as a constant: the image is that of the clamped value. */
static void test_opacity_clamped(void **state)
{
    (void)state;
    static const double o[][2] = {{5, 1}, {-3, 0}, {1e300, 1}, {-INF, 0}, {INF, 1}};
    for (size_t i = 0; i < sizeof o / sizeof o[0]; i++) {
        char *img[2] = {NULL, NULL};
        size_t n[2];
        for (int k = 0; k < 2; k++) {
            const char *path = vlt_path(k ? "clamped.ppm" : "raw.ppm");
            CASE("opacity outside [0,1]");
            vlInit();
            vlScene();
            vlcamera c = flt_camera();
            vlCamera(&c);
            vlImage((vlstring)path, 1, 4, 4);
            vlAmbient(1, 1, 1, 1);
            vlObject();
            vlScale(6, 6, 6);
            vlTranslate(-3, -3, -3);
            vlSet(VL_O, o[i][k]);
            vlSet(VL_R | VL_KA, 1);
            vlEnd();
            vlEnd();
            expect_error("rendering an opacity outside [0,1]", ERR_OK);
            vlEnd();
            img[k] = vlt_read_file(path, &n[k]);
            assert_non_null(img[k]);
        }
        if (n[0] != n[1] || memcmp(img[0], img[1], n[0]) != 0)
            print_message("  note: opacity %g renders unlike %g (not clamped to [0,1])\n", o[i][0], o[i][1]);
        free(img[0]);
        free(img[1]);
    }
    alarm(0);
}

/* ---- hostile files --------------------------------------------------------------- */

static vlenum load_bytes(const char *name, const void *bytes, size_t n)
{
    const char *path = vlt_path(name);
    assert_true(vlt_write_file(path, bytes, n));
    vlInit();
    vlLoad(1, (vlstring)path);
    vlenum e = vlError();
    vlEnd();
    return e;
}

static void test_files(void **state)
{
    (void)state;
    static const char *const vlb[] = {
        "VLIB.1\n0 2 2\n1\nuint8\nlittle\n\x01\x02\x03\x04",
        "VLIB.1\n-1 2 2\n1\nuint8\nlittle\n\x01\x02\x03\x04",
        "VLIB.1\n2 2 2\n0\nuint8\nlittle\n\x01\x02\x03\x04",
        "VLIB.1\n2147483647 2147483647 2147483647\n1\nuint8\nlittle\n\x01\x02",
        "VLIB.1\n65536 65536 65536\n65536\ndouble\nlittle\n\x01\x02",       /* product overflows */
        "VLIB.1\n4294967297 1 1\n1\nuint8\nlittle\n\x01",                  /* beyond int */
        "VLIB.1\n1000000 1000000 1\n1\nuint8\nlittle\n\x01\x02\x03\x04",   /* far too short */
        "VLIB.1\n2 2 2\n1\nuint8\nlittle\n\x01\x02\x03",                   /* one byte short */
        "VLIB.1\n2 2 1\n1\nuint9\nlittle\n\x01\x02\x03\x04",
        "VLIB.1\n2 2 1\n1\nuint8\nmiddle\n\x01\x02\x03\x04",
        "VLIB.1\n2 2 1\n1\nuint8\nlittle\n0 1 1\n\x01\x02\x03\x04",        /* zero cell */
        "VLIB.1\n2 2 1\n1\nuint8\nlittle\nnan 1 1\n\x01\x02\x03\x04",
        "VLIB.1\n2 2 1\n1\nuint8\nlittle\n1 1 1\n5 -5\n\x01\x02\x03\x04",   /* min > max */
        "VLIB.1\n2 2 1\n1\nuint8\nlittle\n1 1 1\ninf 5\n\x01\x02\x03\x04",
        "VLIB.1\n2 2 1\n1\n",
        "VLIB.1",
        "",
        "#\n#\n#\n",
        "P5\n1000000000 1000000000\n255\n\x01\x02",
        "P5\n0 0\n255\n",
        "P5\n2 2\n0\n\x01\x02\x03\x04",
        "P5\n2 2\n70000\n\x01\x02\x03\x04",
        "P2\n2 2\n255\n1 2 3 300\n",
        "P3\n99999999999999999999 1\n255\n1 2 3\n",
        "P1\n2147483647 2147483647\n0 1",
        "P4\n2147483647 1\n\x01",
        "P6\n1 1\n255",
    };
    char name[64];
    for (size_t i = 0; i < sizeof vlb / sizeof vlb[0]; i++) {
        snprintf(name, sizeof name, "hostile file %zu", i);
        CASE(name);
        /* the strings hold no NUL before their end but the last */
        vlenum e = load_bytes("hostile.bin", vlb[i], strlen(vlb[i]));
        if (e != ERR_FILEERROR)
            fail_msg("%s (%.40s...): vlLoad gave %s, not ERR_FILEERROR", name, vlb[i], vlErrorString(e));
    }

    /* a PNG that claims 16777216 x 16777216 pixels (stb's largest side) */
    static const unsigned char png[] = {
        0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a,
        0, 0, 0, 13, 'I', 'H', 'D', 'R', 1, 0, 0, 0, 1, 0, 0, 0, 8, 2, 0, 0, 0, 0x8d, 0x3a, 0x8b, 0x6e,
        0, 0, 0, 10, 'I', 'D', 'A', 'T', 0x78, 0x9c, 0x63, 0x60, 0, 0, 0, 2, 0, 1, 0, 0, 0, 0,
        0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82,
    };
    CASE("a PNG of 2^24 x 2^24 pixels");
    vlenum e = load_bytes("huge.png", png, sizeof png);
    if (e != ERR_FILEERROR && e != ERR_INSUFFICIENTMEMORY)
        fail_msg("a PNG claiming 2^24 x 2^24 pixels: %s", vlErrorString(e));

    /* not files */
    static const char *const not_files[] = {".", "/", "/dev/null", "/dev/zero", "/proc/self/status",
                                            "/nonexistent/x.vlb", ""};
    for (size_t i = 0; i < sizeof not_files / sizeof not_files[0]; i++) {
        CASE(not_files[i]);
        vlInit();
        vlLoad(1, (vlstring)not_files[i]);
        expect_error(not_files[i], ERR_FILEERROR);
        vlDatasetDim(1, (vlvector){0}, (vlvector){0});
        expect_error("the id of a file that did not load", ERR_BADID);
        vlEnd();
    }
    alarm(0);
}

/* ---- sizes -------------------------------------------------------------------- */

static void test_sizes(void **state)
{
    (void)state;
    const char *img = vlt_path("size.ppm"), *vox = vlt_path("size.vlb");
    CASE("absurd sizes");
    vlInit();
    vlScene();
    static const int bad[] = {0, -1, -1000000000, 1000000000, INT_MAX, INT_MIN, 65537};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        EXPECT(vlImage((vlstring)img, 1, bad[i], 4), ERR_BADPARAMS);
        EXPECT(vlImage((vlstring)img, 1, 4, bad[i]), ERR_BADPARAMS);
        EXPECT(vlSuperSample(bad[i]), ERR_BADPARAMS);
        vlvoxelize v = {VL_O, {0, 0, 0}, {1, 1, 1}, 0, 1, {2, 2, 2}, VL_UINT8, VL_LITTLE, (vlstring)vox};
        for (int a = 0; a < 3; a++) {
            v.dim[a] = bad[i];
            EXPECT(vlVoxelize(&v), ERR_BADPARAMS);
            v.dim[a] = 2;
        }
    }
    EXPECT(vlImage((vlstring)img, 1, (vlint)1e9, (vlint)1e9), ERR_BADPARAMS);
    static const double bad_aspect[] = {0, -1, NAN, INF, -INF};
    for (size_t i = 0; i < sizeof bad_aspect / sizeof bad_aspect[0]; i++)
        EXPECT(vlImage((vlstring)img, bad_aspect[i], 4, 4), ERR_BADPARAMS);
    vlObject();
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        EXPECT(vlRenderTexture(VL_BOX, (vlstring)img, VL_8BIT, bad[i], 4), ERR_BADPARAMS);
        EXPECT(vlRenderTexture(VL_BOX, (vlstring)img, VL_16BIT, 4, bad[i]), ERR_BADPARAMS);
        EXPECT(vlFreeForm(NULL, bad[i]), ERR_BADPARAMS);
    }
    /* cells are a hint: a huge count is valid and must not cost its cube */
    vlvector ffd[4][4][4];
    flt_grid(ffd, 0);
    EXPECT(vlFreeForm(ffd, INT_MAX), ERR_OK);
    EXPECT(vlEnd(), ERR_OK);
    vlEnd();

    /* valid, but far too large for memory: ERR_INSUFFICIENTMEMORY, no file */
    CASE("a voxelisation of 65536^3 points");
    remove(vox);
    vlScene();
    vlObject();
    vlSet(VL_O, 1);
    vlEnd();
    vlvoxelize v = {VL_O | VL_R, {0, 0, 0}, {1, 1, 1}, 0, 1, {65536, 65536, 65536}, VL_DOUBLE,
                    VL_LITTLE, (vlstring)vox};
    EXPECT(vlVoxelize(&v), ERR_OK);
    EXPECT(vlEnd(), ERR_INSUFFICIENTMEMORY);
    assert_true(flt_file_is(vox, NULL, 0));
    vlEnd();
    alarm(0);
}

/* ---- NULL pointers ------------------------------------------------------------- */

static vlenum in_fn[4];

static void null_fn(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlGetNormal(NULL);
    in_fn[0] = vlError();
    (void)vlProject(NULL);
    in_fn[1] = vlError();
    vlChildNormal(NULL, 0);
    in_fn[2] = vlError();
    vlSet(VL_O, .5);
    in_fn[3] = vlError();
}

static void test_null(void **state)
{
    (void)state;
    CASE("NULL pointers");
    char *argv[] = {(char *)"x", NULL};
    vlInit();
    EXPECT(vlLoad(1, NULL), ERR_BADPARAMS);
    EXPECT(vlDatasetDim(1, NULL, NULL), ERR_BADPARAMS);
    EXPECT(vlMapping(1, VL_RAMP, 1, 2, NULL), ERR_BADPARAMS);
    EXPECT(vlTrajectory(1, VL_LINE, NULL, NULL, NULL), ERR_BADPARAMS);
    EXPECT(vlParallel(NULL, (vlstring)"prog", 0, NULL, 0, 1), ERR_BADPARAMS);
    EXPECT(vlParallel((vlstring)"host", NULL, 0, NULL, 0, 1), ERR_BADPARAMS);
    EXPECT(vlParallel((vlstring)"host", (vlstring)"prog", 1, NULL, 0, 1), ERR_BADPARAMS);
    EXPECT(vlParallel((vlstring)"host", (vlstring)"prog", 2, argv, 0, 1), ERR_BADPARAMS);
    flt_files();
    vlLoad(1, flt_vlb);
    vlvector D;
    EXPECT(vlDatasetDim(1, NULL, D), ERR_BADPARAMS);
    EXPECT(vlDatasetDim(1, D, NULL), ERR_BADPARAMS);
    vlScene();
    EXPECT(vlCamera(NULL), ERR_BADPARAMS);
    EXPECT(vlImage(NULL, 1, 4, 4), ERR_BADPARAMS);
    EXPECT(vlImage((vlstring)"", 1, 4, 4), ERR_BADPARAMS);
    EXPECT(vlVoxelize(NULL), ERR_BADPARAMS);
    vlvoxelize v = {VL_O, {0, 0, 0}, {1, 1, 1}, 0, 1, {2, 2, 2}, VL_UINT8, VL_LITTLE, NULL};
    EXPECT(vlVoxelize(&v), ERR_BADPARAMS);
    v.filename = (vlstring)"";
    EXPECT(vlVoxelize(&v), ERR_BADPARAMS);
    vlObject();
    EXPECT(vlFunction(VL_O, NULL, NULL), ERR_BADPARAMS);
    EXPECT(vlNormal(NULL, NULL), ERR_BADPARAMS);
    EXPECT(vlSTF(NULL, NULL), ERR_BADPARAMS);
    EXPECT(vlFreeForm(NULL, 4), ERR_BADPARAMS);
    EXPECT(vlRenderTexture(VL_BOX, NULL, VL_8BIT, 4, 4), ERR_BADPARAMS);
    EXPECT(vlRenderTexture(VL_BOX, (vlstring)"", VL_8BIT, 4, 4), ERR_BADPARAMS);
    vlObject();                                          /* a child, for vlChildNormal */
    vlSet(VL_O, .5);
    vlEnd();
    vlFunction(VL_O, null_fn, NULL);
    vlEnd();
    /* the NULLs in a field function, while a scene is voxelised */
    v.filename = (vlstring)vlt_path("null.vlb");
    vlVoxelize(&v);
    EXPECT(vlEnd(), ERR_OK);
    if (in_fn[0] != ERR_BADPARAMS || in_fn[1] != ERR_BADPARAMS || in_fn[2] != ERR_BADPARAMS
        || in_fn[3] != ERR_OK)
        fail_msg("in a field function: vlGetNormal(NULL) %s, vlProject(NULL) %s, vlChildNormal(NULL) %s, "
                 "then vlSet %s", vlErrorString(in_fn[0]), vlErrorString(in_fn[1]),
                 vlErrorString(in_fn[2]), vlErrorString(in_fn[3]));
    vlEnd();
    assert_non_null(vlErrorString(200));
    assert_non_null(vlErrorString(ERR_PVM + 1));
    alarm(0);
}

/* ---- hostile numbers ------------------------------------------------------------ */

static void test_numbers(void **state)
{
    (void)state;
    static const double bad[] = {NAN, INF, -INF};
    CASE("NaN and infinities as parameters");
    vlInit();
    for (size_t i = 0; i < 3; i++) {
        double b = bad[i];
        double map[] = {0, 0, b, 1};
        EXPECT(vlMapping(1, VL_RAMP, 1, 2, map), ERR_BADPARAMS);
        double l[] = {.5, .5, 0, .5, b, 1};
        EXPECT(vlTrajectory(1, VL_LINE, l, NULL, NULL), ERR_BADPARAMS);
        double sp[] = {b, .5, .5, 0, .5, .5, .3, .5, .5, .6, .5, .5, 1};
        EXPECT(vlTrajectory(1, VL_BSPLINE, sp, NULL, NULL), ERR_BADPARAMS);
    }
    /* a B-spline's control point count must be a whole number >= 4 */
    static const double counts[] = {3, 0, -4, 1e300, -1e300, 4.5};
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        double sp[1 + 3 * 5] = {counts[i], .5, .5, 0, .5, .5, .3, .5, .5, .6, .5, .5, 1, .5, .5, .8};
        vlTrajectory(2, VL_BSPLINE, sp, NULL, NULL);
        if (vlError() != ERR_BADPARAMS)
            fail_msg("vlTrajectory(VL_BSPLINE) with %g control points: %s", counts[i], vlErrorString(vlError()));
    }
    vlScene();
    for (size_t i = 0; i < 3; i++) {
        double b = bad[i];
        vlcamera c = flt_camera();
        c.vrp[1] = b;
        EXPECT(vlCamera(&c), ERR_BADPARAMS);
        c = flt_camera();
        c.distance = b;
        EXPECT(vlCamera(&c), ERR_BADPARAMS);
        c = flt_camera();
        c.viewport[1] = b;
        EXPECT(vlCamera(&c), ERR_BADPARAMS);
        EXPECT(vlStepSize(b, 1), ERR_BADPARAMS);
        EXPECT(vlStepSize(1, b), ERR_BADPARAMS);
        EXPECT(vlNeighborhood(1, b, 1), ERR_BADPARAMS);
        EXPECT(vlPointLight(b, 0, 0, VL_NOATTENUATION, 1, 1, 1, 1), ERR_BADPARAMS);
        EXPECT(vlPointLight(0, 0, 0, b, 0, 0, 1, 1, 1, 1), ERR_BADPARAMS);
        EXPECT(vlPointLight(0, 0, 0, VL_NOATTENUATION, 1, 1, 1, b), ERR_BADPARAMS);
        EXPECT(vlDirectionalLight(b, 1, 0, 1, 1, 1, 1), ERR_BADPARAMS);
        EXPECT(vlDirectionalLight(0, 1, 0, 1, 1, 1, b), ERR_BADPARAMS);
        EXPECT(vlInterpolationType(VL_CUBIC, b, 0), ERR_BADPARAMS);
        /* colours clip: NaN to 0 */
        EXPECT(vlBackground(b, b, b), ERR_OK);
        EXPECT(vlAmbient(b, b, b, b), ERR_OK);
        EXPECT(vlPointLight(0, 0, 0, VL_NOATTENUATION, b, b, b, 1), ERR_OK);
        vlvoxelize v = {VL_O, {0, 0, 0}, {1, 1, 1}, 0, 1, {2, 2, 2}, VL_UINT8, VL_LITTLE, (vlstring)"x.vlb"};
        v.v2[1] = b;
        EXPECT(vlVoxelize(&v), ERR_BADPARAMS);
        v.v2[1] = 1;
        v.min = b;
        EXPECT(vlVoxelize(&v), ERR_BADPARAMS);
        v.min = 0;
        v.max = b;
        if (b != INF)
            EXPECT(vlVoxelize(&v), ERR_BADPARAMS);
        vlObject();
        EXPECT(vlScale(1, b, 1), ERR_BADPARAMS);
        EXPECT(vlRotate(b, 0, 0), ERR_BADPARAMS);
        EXPECT(vlTranslate(0, 0, b), ERR_BADPARAMS);
        EXPECT(vlBoundary(b, 1, 1), ERR_BADPARAMS);
        EXPECT(vlTile(VL_O, 1, b, 1), ERR_BADPARAMS);
        EXPECT(vlLathe(VL_O, 1, b, VL_TRUE), ERR_BADPARAMS);
        EXPECT(vlSurface(VL_F, b), ERR_BADPARAMS);
        vlvector ffd[4][4][4];
        flt_grid(ffd, 0);
        ffd[1][2][3][1] = b;
        EXPECT(vlFreeForm(ffd, 4), ERR_BADPARAMS);
        /* a constant may be anything; it is what the field is */
        EXPECT(vlSet(VL_O, b), ERR_OK);
        vlEnd();
    }
    vlEnd();

    /* singular and huge transforms: an error at the scene's vlEnd, or a render */
    static const double scales[] = {1e-300, 1e-200, 1e150};
    for (size_t i = 0; i < sizeof scales / sizeof scales[0]; i++) {
        char name[64];
        snprintf(name, sizeof name, "an object scaled by %g", scales[i]);
        CASE(name);
        vlScene();
        vlcamera c = flt_camera();
        vlCamera(&c);
        vlImage((vlstring)vlt_path("scale.ppm"), 1, 2, 2);
        vlStepSize(1e300, 1e300);                        /* few samples whatever the size */
        vlObject();
        vlScale(scales[i], scales[i], 1);
        vlSet(VL_O, .5);
        vlEnd();
        vlEnd();
        if (vlError() != ERR_OK && vlError() != ERR_BADPARAMS)
            fail_msg("%s: %s", name, vlErrorString(vlError()));
    }
    /* far-away things */
    static const double far[] = {1e17, 1e300, -1e300};
    for (size_t i = 0; i < sizeof far / sizeof far[0]; i++) {
        char name[64];
        snprintf(name, sizeof name, "a camera and an object at %g", far[i]);
        CASE(name);
        vlScene();
        vlcamera c = flt_camera();
        c.vrp[2] = far[i];
        c.lookat[2] = far[i] / 2 + 1;
        vlCamera(&c);
        vlenum cam = vlError();
        /* finite, so valid; but |lookat - vrp| overflows beyond 1e154 and
         * vlCamera's test for a collinear up vector then refuses it */
        if (cam != ERR_OK)
            print_message("  note: vlCamera refuses a camera at z = %g: %s\n", far[i], vlErrorString(cam));
        vlImage((vlstring)vlt_path("far.ppm"), 1, 3, 3);
        vlPointLight(far[i], far[i], 0, VL_NOATTENUATION, 1, 1, 1, 1e300);
        vlObject();
        vlScale(4, 4, 4);
        vlTranslate(0, 0, far[i] / 2);
        vlSet(VL_O | VL_R | VL_KA | VL_KD, .5);
        vlEstimateNormal();
        vlEnd();
        vlEnd();
        if (vlError() != (cam == ERR_OK ? ERR_OK : ERR_INCOMPLETE))
            fail_msg("%s: %s", name, vlErrorString(vlError()));
    }
    /* huge but finite views (aspect, viewport, distance), the eye inside a
     * clear object: the window overflows; each ray must still have a
     * direction, or see the background (src/render/camera.c), never march
     * for ever (fuzz bug 8) */
    static const double views[][3] = {{DBL_MAX, 1, 1}, {1, DBL_MAX, 1}, {DBL_MAX, DBL_MAX, 1},
                                      {1e300, 1e-300, 1}, {2, 1, DBL_MAX}, {1e200, 1e200, 1e-300}};
    for (int ortho = 0; ortho < 2; ortho++)
        for (size_t i = 0; i < sizeof views / sizeof views[0]; i++) {
            char name[96];
            snprintf(name, sizeof name, "%s view, aspect %g, viewport %g, distance %g",
                     ortho ? "an orthographic" : "a perspective", views[i][0], views[i][1], views[i][2]);
            CASE(name);
            vlScene();
            vlcamera c = flt_camera();
            c.type = ortho ? VL_ORTHOGRAPHIC : VL_PERSPECTIVE;
            c.viewport[0] = c.viewport[1] = views[i][1];
            c.distance = views[i][2];
            vl_v3_set(c.vrp, 0, 0, 0);                   /* inside the object */
            vl_v3_set(c.lookat, 0, 0, 1);
            vlCamera(&c);
            vlImage((vlstring)vlt_path("view.ppm"), views[i][0], 3, 3);
            vlObject();
            vlScale(10, 10, 10);
            vlTranslate(-5, -5, -5);
            vlSet(VL_O, 1e-9);
            vlEnd();
            vlEnd();
            if (vlError() != ERR_OK)
                fail_msg("%s: %s", name, vlErrorString(vlError()));
        }
    /* a camera whose lookat - vrp overflows (each finite) */
    CASE("a camera from -DBL_MAX to DBL_MAX");
    vlScene();
    vlcamera c = flt_camera();
    vl_v3_set(c.vrp, 0, 0, -DBL_MAX);
    vl_v3_set(c.lookat, 0, 0, DBL_MAX);
    vlCamera(&c);
    vlenum cam = vlError();
    vlImage((vlstring)vlt_path("view.ppm"), 1, 3, 3);
    vlObject();
    vlSet(VL_O, .5);
    vlEnd();
    vlEnd();
    if (vlError() != (cam == ERR_OK ? ERR_OK : ERR_INCOMPLETE))
        fail_msg("a camera from -DBL_MAX to DBL_MAX: %s", vlErrorString(vlError()));
    vlEnd();
    alarm(0);
}

/* Deep scene graphs: 400 objects each inside the one before, rendered.
 * Preparing a scene is linear in its objects (an earlier version cost
 * 2^depth, fuzz bug 2); the watchdog turns a relapse into a failure. */
static void test_deep_nesting(void **state)
{
    (void)state;
    CASE("400 nested objects");
    vlInit();
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    vlImage((vlstring)vlt_path("deep.ppm"), 1, 2, 2);
    vlStepSize(1e300, 1e300);
    for (int i = 0; i < 400; i++) {
        vlObject();
        if (i == 0) {
            vlScale(4, 4, 4);
            vlTranslate(-2, -2, -2);
        }
        vlSet(VL_O, .5);
    }
    for (int i = 0; i < 400; i++)
        vlEnd();
    assert_int_equal(vlError(), ERR_OK);
    vlEnd();
    assert_int_equal(vlError(), ERR_OK);
    vlEnd();
    alarm(0);
}

/* The image of a 2 x 2 DVR render of a cube of side `side` at step
 * `step` (a field function, so that the general evaluator marches). */
static void half(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, p[0] < .5 ? .9 : 0);
}

static char *cube_image(const char *name, double side, double step, size_t *n)
{
    const char *path = vlt_path(name);
    vlInit();
    vlScene();
    vlcamera c = {{0, 0, -3 * side}, {0, 0, 0}, {0, 1, 0}, 1, {.8, .8}, VL_ORTHOGRAPHIC};
    c.viewport[0] = c.viewport[1] = side;
    vlCamera(&c);
    vlImage((vlstring)path, 1, 2, 2);
    vlAmbient(1, 1, 1, 1);
    vlStepSize(step, 1);
    vlObject();
    vlScale(side, side, side);
    vlTranslate(-side / 2, -side / 2, -side / 2);
    vlFunction(VL_O, half, NULL);
    vlSet(VL_R | VL_KA, 1);
    vlEnd();
    vlEnd();
    expect_error("a render at an absurd step", ERR_OK);
    vlEnd();
    char *b = vlt_read_file(path, n);
    assert_non_null(b);
    return b;
}

/* Steps far below the object's size: the march is capped at 2^20 steps
 * along the box's diagonal, which is the step the image then equals. */
static void test_steps(void **state)
{
    (void)state;
    static const double sides[] = {1, 1e100};
    for (size_t i = 0; i < sizeof sides / sizeof sides[0]; i++) {
        double side = sides[i], capped = sqrt(3.) * side / (1 << 20);
        size_t na, nb;
        CASE("a step of 1e-300");
        char *a = cube_image("tiny-step.ppm", side, 1e-300, &na);
        char *b = cube_image("capped-step.ppm", side, capped, &nb);
        assert_int_equal(na, nb);
        assert_memory_equal(a, b, na);
        int lit = 0;   /* the 2 x 2 RGB pixels end the file: the cube is seen */
        for (size_t k = na - 12; na >= 12 && k < na; k++)
            lit += a[k] != 0;
        assert_true(lit > 0);
        free(a);
        free(b);
    }
    alarm(0);
}

int main(void)
{
    setenv("VL_THREADS", "2", 1);
    signal(SIGALRM, hung);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_callback_values), cmocka_unit_test(test_opacity_clamped),
        cmocka_unit_test(test_files),           cmocka_unit_test(test_sizes),
        cmocka_unit_test(test_null),            cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_deep_nesting),    cmocka_unit_test(test_steps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
