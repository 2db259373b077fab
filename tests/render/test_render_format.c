/*
 * test_render_format.c - image encodings beyond 8-bit RGB (vlImageFormat
 * and .pfm): a constant-density slab seen face on, half of the picture
 * background.  Inside, ten samples of opacity o composite to alpha =
 * 1 - (1 - o)^10 over colour c (Beer-Lambert, API.md semantics 5):
 *   PFM (float):          alpha c + (1 - alpha) bg, and bg outside  (1e-6)
 *   16-bit PNG with alpha: colour c, coverage alpha; outside alpha 0  (1/65535)
 *   16-bit PPM:            as PFM, quantised to 16 bits               (1/65535)
 * The files are read back here, independently of vlib's readers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define O 0.2
#define C 0.6
#define BG 0.25
#define W 8
#define H 4

static double alpha(void) { return 1 - pow(1 - O, 10); }

/* Render the slab into file, with the given vlImageFormat (bits 0: none). */
static void render(const char *file, int bits, vlbool a)
{
    /* orthographic, looking along +z; the window's left half sees the slab */
    vlcamera cam = {{0, 5, -50}, {0, 5, 0}, {0, 1, 0}, 0, {10, 10}, VL_ORTHOGRAPHIC};
    vlInit();
    vlScene();
    vlCamera(&cam);
    vlImage((vlstring)file, 2., W, H);
    if (bits)
        vlImageFormat(bits, a);
    assert_vlerror(ERR_OK);
    vlBackground(BG, BG, BG);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);   /* c = C: no lights needed */
    vlObject();
    vlScale(10, 10, 10);
    vlTranslate(-10, 0, 0);
    vlSet(VL_O, O);
    vlSet(VL_R | VL_G | VL_B, C);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
}

/* The header's end: after `fields` whitespace-separated tokens. */
static const unsigned char *skip_header(const char *b, int fields)
{
    const char *p = b;
    for (int i = 0; i < fields; i++) {
        while (*p == ' ' || *p == '\n')
            p++;
        while (*p != ' ' && *p != '\n')
            p++;
    }
    return (const unsigned char *)p + 1;
}

static void test_pfm(void **state)
{
    (void)state;
    const char *f = vlt_path("slab.pfm");
    render(f, 0, VL_FALSE);
    size_t n;
    char *b = vlt_read_file(f, &n);
    assert_non_null(b);
    assert_int_equal(strncmp(b, "PF\n8 4\n", 7), 0);
    const unsigned char *d = skip_header(b, 4);
    assert_int_equal((size_t)(d - (const unsigned char *)b) + W * H * 12, n);
    double inside = alpha() * C + (1 - alpha()) * BG;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            for (int k = 0; k < 3; k++) {
                float v;
                memcpy(&v, d + ((size_t)y * W + x) * 12 + 4 * k, 4);
                assert_float_equal(v, x < W / 2 ? inside : BG, 1e-6);
            }
    free(b);
}

/* The value of one 16-bit big-endian sample at byte p. */
static double be16(const unsigned char *p) { return (p[0] << 8 | p[1]) / 65535.0; }

static void test_ppm16(void **state)
{
    (void)state;
    const char *f = vlt_path("slab16.ppm");
    render(f, 16, VL_FALSE);
    size_t n;
    char *b = vlt_read_file(f, &n);
    assert_non_null(b);
    assert_int_equal(strncmp(b, "P6\n8 4\n65535\n", 13), 0);
    const unsigned char *d = (const unsigned char *)b + 13;
    assert_int_equal((size_t)13 + W * H * 6, n);
    double inside = alpha() * C + (1 - alpha()) * BG;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            for (int k = 0; k < 3; k++)
                assert_float_equal(be16(d + ((size_t)y * W + x) * 6 + 2 * k), x < W / 2 ? inside : BG,
                                   1.0 / 65535);
    free(b);
}

static void test_png16_alpha(void **state)
{
    (void)state;
    /* an uncompressed reading is not at hand: the PNG goes through vlLoad
     * (stb or vlib's own reader) and is checked as 4 channels, 16 bits */
    const char *f = vlt_path("slab.png");
    render(f, 16, VL_TRUE);
    vlInit();
    vlLoad(1, (vlstring)f);
    assert_vlerror(ERR_OK);
    vlvector D, V;
    vlDatasetDim(4, D, V);   /* four channels: ids 1..4 */
    assert_vlerror(ERR_OK);
    assert_int_equal((int)D[0], W);
    assert_int_equal((int)D[1], H);
    vlEnd();
    /* the values: read the channels back through a voxelisation of a
     * dataset object, column x at voxel x (NN) */
    for (int ch = 0; ch < 4; ch++) {
        const char *vox = vlt_path("ch.vlb");
        vlInit();
        vlLoad(1, (vlstring)f);
        vlScene();
        vlvoxelize vz = {VL_F, {0.5, 0.5, 0.5}, {W - 0.5, H - 0.5, 0.5}, 0, 1, {W, H, 1}, VL_DOUBLE, VL_LITTLE, (vlstring)vox};
        vlVoxelize(&vz);
        vlInterpolationType(VL_NN, 0, 0);
        vlObject();
        vlScale(W, H, 1);
        vlDataset(VL_F, 1 + ch, VL_TRUE);
        vlEnd();
        vlEnd();
        assert_vlerror(ERR_OK);
        vlEnd();
        size_t n;
        char *b = vlt_read_file(vox, &n);
        assert_non_null(b);
        const unsigned char *d = (const unsigned char *)b + n - (size_t)W * H * 8;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                double v;
                memcpy(&v, d + ((size_t)y * W + x) * 8, 8);
                double want = ch < 3 ? (x < W / 2 ? C : 0) : (x < W / 2 ? alpha() : 0);
                assert_float_equal(v, want, 1.0 / 65535 + 1e-12);
            }
        free(b);
    }
}

static void test_bad_bits(void **state)
{
    (void)state;
    vlInit();
    vlScene();
    vlImageFormat(12, VL_FALSE);
    assert_vlerror(ERR_BADPARAMS);
    vlImageFormat(16, VL_TRUE);
    assert_vlerror(ERR_OK);
    vlEnd();
    vlImageFormat(8, VL_FALSE);
    assert_vlerror(ERR_OUTSIDESCOPE);
    vlEnd();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pfm),
        cmocka_unit_test(test_ppm16),
        cmocka_unit_test(test_png16_alpha),
        cmocka_unit_test(test_bad_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
