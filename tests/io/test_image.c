/*
 * test_image.c - images as datasets (io/image.c through vli_load) and
 * vli_image_write: hand-written PNM files of every kind (values, channels,
 * the row flip), write-and-read round trips of PPM, PGM, PNG (8 and 16
 * bits), BMP, TGA and JPEG (dimensions only), and malformed files.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "io/io.h"
#include "util/util.h"

static void free_all(vld_dataset *d, int k)
{
    for (int c = 0; c < k; c++)
        vld_store_release(d[c].store);
    vl_free(d);
}

static vld_dataset *load_ok(const char *path, int *k)
{
    vld_dataset *d = NULL;
    char why[VLI_WHY] = "";
    vlenum e = vli_load(path, &d, k, why);
    if (e != ERR_OK)
        fail_msg("vli_load(%s): %d %s", path, e, why);
    return d;
}

static void expect_file_error(const char *path)
{
    vld_dataset *d = NULL;
    int k = -7;
    char why[VLI_WHY] = "";
    assert_int_equal(vli_load(path, &d, &k, why), ERR_FILEERROR);
    assert_null(d);
    assert_int_equal(k, -7);
    assert_true(why[0] != 0);
}

/* load bytes as a file; check w x h x 1, k channels, type, range */
static vld_dataset *load_bytes(const char *name, const void *b, size_t n, int w, int h, int k,
                               vlenum type, double max)
{
    const char *path = vlt_path(name);
    assert_true(vlt_write_file(path, b, n));
    int kk;
    vld_dataset *d = load_ok(path, &kk);
    assert_int_equal(kk, k);
    assert_int_equal(d->store->dim[0], w);
    assert_int_equal(d->store->dim[1], h);
    assert_int_equal(d->store->dim[2], 1);
    assert_int_equal(d->store->type, type);
    for (int c = 0; c < k; c++) {
        assert_int_equal(d[c].channel, c);
        assert_true(d[c].min == 0 && d[c].max == max);
        assert_true(d[c].nmin == 0 && d[c].nmax == 1);
        assert_true(d[c].cell[0] == 1 && d[c].cell[1] == 1 && d[c].cell[2] == 1);
    }
    return d;
}

#define LOAD(name, text, ...) load_bytes(name, text, sizeof text - 1, __VA_ARGS__)

/* ---- reading PNM ---------------------------------------------------------- */

static void test_pgm_plain(void **state)
{
    (void)state;
    vld_dataset *d = LOAD("a.pgm", "P2\n# a comment\n3 2\n255\n0 1 2\n3 4 255\n", 3, 2, 1,
                          VL_UINT8, 255);
    /* row 0 of the file is the top: j = h-1 */
    for (int i = 0; i < 3; i++) {
        assert_true(vld_voxel(d, i, 1, 0) == i);
        assert_true(vld_voxel(d, i, 0, 0) == (i == 2 ? 255 : 3 + i));
    }
    free_all(d, 1);
    /* comments between any tokens, maxval other than 255 */
    d = LOAD("b.pgm", "P2 #c\n2#c\n 2 #c\n1000\n1000 #c\n7 8 9\n", 2, 2, 1, VL_UINT16, 1000);
    assert_true(vld_voxel(d, 0, 1, 0) == 1000 && vld_voxel(d, 1, 1, 0) == 7);
    assert_true(vld_voxel(d, 0, 0, 0) == 8 && vld_voxel(d, 1, 0, 0) == 9);
    free_all(d, 1);
}

static void test_ppm_plain(void **state)
{
    (void)state;
    vld_dataset *d = LOAD("a.ppm", "P3\n2 2\n255\n255 0 0  0 255 0\n0 0 255  10 20 30\n", 2, 2,
                          3, VL_UINT8, 255);
    assert_ptr_equal(d[0].store, d[2].store);
    assert_int_equal(d->store->refs, 3);
    /* top row: red, green; bottom row: blue, (10,20,30) */
    assert_true(vld_voxel(&d[0], 0, 1, 0) == 255 && vld_voxel(&d[1], 0, 1, 0) == 0);
    assert_true(vld_voxel(&d[1], 1, 1, 0) == 255 && vld_voxel(&d[2], 1, 1, 0) == 0);
    assert_true(vld_voxel(&d[2], 0, 0, 0) == 255 && vld_voxel(&d[0], 0, 0, 0) == 0);
    assert_true(vld_voxel(&d[0], 1, 0, 0) == 10 && vld_voxel(&d[1], 1, 0, 0) == 20
                && vld_voxel(&d[2], 1, 0, 0) == 30);
    free_all(d, 3);
}

static void test_pnm_binary(void **state)
{
    (void)state;
    vld_dataset *d = LOAD("a5.pgm", "P5\n3 2\n255\n\x00\x10\x20\x30\x40\xff", 3, 2, 1,
                          VL_UINT8, 255);
    assert_true(vld_voxel(d, 1, 1, 0) == 0x10 && vld_voxel(d, 0, 0, 0) == 0x30
                && vld_voxel(d, 2, 0, 0) == 0xff);
    free_all(d, 1);
    /* 16-bit samples are big-endian */
    d = LOAD("b5.pgm", "P5 2 1 65535\n\x01\x02\xff\xfe", 2, 1, 1, VL_UINT16, 65535);
    assert_true(vld_voxel(d, 0, 0, 0) == 0x0102 && vld_voxel(d, 1, 0, 0) == 0xfffe);
    free_all(d, 1);
    /* the single blank after maxval may itself look like data */
    d = LOAD("a6.ppm", "P6\n1 2\n255\n\n\x01\x02\x03\x04\x05", 1, 2, 3, VL_UINT8, 255);
    assert_true(vld_voxel(&d[0], 0, 1, 0) == '\n' && vld_voxel(&d[1], 0, 1, 0) == 1
                && vld_voxel(&d[2], 0, 1, 0) == 2);
    assert_true(vld_voxel(&d[0], 0, 0, 0) == 3 && vld_voxel(&d[2], 0, 0, 0) == 5);
    free_all(d, 3);
    d = LOAD("b6.ppm", "P6\n1 1\n300\n\x01\x2c\x00\x00\x00\x07", 1, 1, 3, VL_UINT16, 300);
    assert_true(vld_voxel(&d[0], 0, 0, 0) == 300 && vld_voxel(&d[2], 0, 0, 0) == 7);
    free_all(d, 3);
}

static void test_pbm(void **state)
{
    (void)state;
    /* bitmaps: 1 is black (0), 0 white (255) */
    vld_dataset *d = LOAD("a.pbm", "P1\n3 2\n1 0 1\n001\n", 3, 2, 1, VL_UINT8, 255);
    assert_true(vld_voxel(d, 0, 1, 0) == 0 && vld_voxel(d, 1, 1, 0) == 255);
    assert_true(vld_voxel(d, 0, 0, 0) == 255 && vld_voxel(d, 2, 0, 0) == 0);
    free_all(d, 1);
    /* packed rows, each padded to a byte */
    d = LOAD("b.pbm", "P4\n10 2\n\xa0\x40\x00\xc0", 10, 2, 1, VL_UINT8, 255);
    assert_true(vld_voxel(d, 0, 1, 0) == 0 && vld_voxel(d, 1, 1, 0) == 255
                && vld_voxel(d, 2, 1, 0) == 0 && vld_voxel(d, 9, 1, 0) == 0);
    assert_true(vld_voxel(d, 0, 0, 0) == 255 && vld_voxel(d, 8, 0, 0) == 0
                && vld_voxel(d, 9, 0, 0) == 0 && vld_voxel(d, 7, 0, 0) == 255);
    free_all(d, 1);
}

static void test_pnm_malformed(void **state)
{
    (void)state;
    static const struct { const char *b; size_t n; } bad[] = {
#define B(s) {s, sizeof s - 1}
        B("P5\n3 2\n"),                          /* no maxval, no data */
        B("P5\n3 2\n255\n\x01\x02"),            /* truncated */
        B("P5\n3 2\n0\n\x01\x02\x03\x04\x05\x06"), /* maxval 0 */
        B("P5\n1 1\n70000\n\x01\x02"),          /* maxval too large */
        B("P5\n0 2\n255\n\x01\x02"),            /* zero width */
        B("P5\n-1 2\n255\n\x01\x02"),
        B("P5\n1 1\n255"),                       /* no blank before the data */
        B("P5\n1 1\n200\n\xff"),                /* sample > maxval */
        B("P2\n2 2\n255\n1 2 3\n"),             /* too few samples */
        B("P2\n2 1\n255\n1 x\n"),               /* not a number */
        B("P2\n2 1\n15\n1 16\n"),               /* sample > maxval */
        B("P3\n1 1\n255\n1 2\n"),
        B("P1\n2 1\n1 2\n"),                     /* bitmap digit not 0/1 */
        B("P4\n9 1\n\xff"),                      /* row short of its 2 bytes */
        B("P6\n99999999999 1\n255\n\x01"),      /* width too large */
        B("P6\n65536 65536\n255\n\x01"),        /* far more data than the file */
#undef B
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_true(vlt_write_file(vlt_path("bad.pnm"), bad[i].b, bad[i].n));
        expect_file_error(vlt_path("bad.pnm"));
    }
    expect_file_error(vlt_path("missing.ppm"));
    /* neither PNM nor anything stb knows */
    assert_true(vlt_write_file(vlt_path("bad.png"), "\x89PNG\r\n\x1a\nrubbish", 15));
    expect_file_error(vlt_path("bad.png"));
}

/* ---- writing ------------------------------------------------------------------ */

/* w x h pixels of c channels, 8 or 16 bits, in a pattern (malloc'd) */
static void *pattern(int w, int h, int c, int bits)
{
    size_t n = (size_t)w * h * c;
    void *p = malloc(n * (bits / 8));
    for (size_t i = 0; i < n; i++) {
        unsigned v = (unsigned)(i * 53 + 17);
        if (bits == 16)
            ((uint16_t *)p)[i] = (uint16_t)(v * 251);
        else
            ((uint8_t *)p)[i] = (uint8_t)v;
    }
    return p;
}

static unsigned px(const void *p, int bits, size_t i)
{
    return bits == 16 ? ((const uint16_t *)p)[i] : ((const uint8_t *)p)[i];
}

/* write, read back, compare every value: file row y is j = h-1-y */
static void round_trip(const char *name, int c, int bits, int kread)
{
    const int w = 5, h = 3;
    void *p = pattern(w, h, c, bits);
    char why[VLI_WHY] = "";
    const char *path = vlt_path(name);
    if (vli_image_write(path, w, h, c, bits, p, why) != ERR_OK)
        fail_msg("vli_image_write(%s): %s", name, why);
    int k;
    vld_dataset *d = load_ok(path, &k);
    assert_int_equal(k, kread);
    assert_int_equal(d->store->dim[0], w);
    assert_int_equal(d->store->dim[1], h);
    assert_int_equal(d->store->type, bits == 16 ? VL_UINT16 : VL_UINT8);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int ch = 0; ch < kread; ch++) {
                size_t i = ((size_t)y * w + x) * c;
                unsigned want = px(p, bits, i + (c >= 3 ? (size_t)ch : 0));
                if (kread == c)
                    want = px(p, bits, i + (size_t)ch);
                assert_int_equal((unsigned)vld_voxel(&d[ch], x, h - 1 - y, 0), want);
            }
    free_all(d, k);
    free(p);
}

/* whether this build writes through stb (BMP needs it) */
static int have_stb(void)
{
    const unsigned char one[3] = {1, 2, 3};
    return vli_image_write(vlt_path("probe.bmp"), 1, 1, 3, 8, one, NULL) == ERR_OK;
}

static void test_write_pnm(void **state)
{
    (void)state;
    round_trip("rt.ppm", 3, 8, 3);
    round_trip("rt.pgm", 1, 8, 1);
    round_trip("rt16.ppm", 3, 16, 3);
    round_trip("rt16.pgm", 1, 16, 1);
    round_trip("rt.unknown", 3, 8, 3);     /* anything unknown is PPM */
    round_trip("grey.ppm", 1, 8, 3);       /* grey replicated */
    round_trip("rgba.ppm", 4, 8, 3);       /* alpha dropped */
    size_t n;
    char *b = vlt_read_file(vlt_path("rt.unknown"), &n);
    assert_memory_equal(b, "P6\n5 3\n255\n", 11);
    free(b);
    b = vlt_read_file(vlt_path("rt16.pgm"), &n);
    assert_memory_equal(b, "P5\n5 3\n65535\n", 13);
    assert_int_equal(n, 13 + 5 * 3 * 2);
    free(b);

    /* colour to PGM is the Rec. 601 luma */
    const unsigned char rgb[6] = {255, 0, 0, 10, 200, 30};
    assert_int_equal(vli_image_write(vlt_path("luma.pgm"), 2, 1, 3, 8, rgb, NULL), ERR_OK);
    int k;
    vld_dataset *d = load_ok(vlt_path("luma.pgm"), &k);
    assert_true(vld_voxel(d, 0, 0, 0) == 76);                            /* .299 * 255 */
    assert_true(vld_voxel(d, 1, 0, 0) == (299 * 10 + 587 * 200 + 114 * 30 + 500) / 1000);
    free_all(d, k);
}

static void test_write_png(void **state)
{
    (void)state;
    for (int c = 1; c <= 4; c++) {
        round_trip("rt.png", c, 8, c);
        round_trip("rt16.png", c, 16, c);
    }
    round_trip("RT.PNG", 3, 8, 3);         /* suffixes in any case */
    /* a PNG larger than one stored deflate block */
    const int w = 300, h = 200;
    void *p = pattern(w, h, 3, 16);
    assert_int_equal(vli_image_write(vlt_path("big16.png"), w, h, 3, 16, p, NULL), ERR_OK);
    int k;
    vld_dataset *d = load_ok(vlt_path("big16.png"), &k);
    assert_int_equal(k, 3);
    assert_int_equal(d->store->type, VL_UINT16);
    for (int y = 0; y < h; y += 7)
        for (int x = 0; x < w; x += 11)
            for (int ch = 0; ch < 3; ch++)
                assert_int_equal((unsigned)vld_voxel(&d[ch], x, h - 1 - y, 0),
                                 px(p, 16, ((size_t)y * w + x) * 3 + ch));
    free_all(d, k);
    free(p);
}

static void test_write_stb_formats(void **state)
{
    (void)state;
    if (!have_stb())
        skip();
    round_trip("rt.bmp", 3, 8, 3);
    round_trip("rt4.bmp", 4, 8, 4);
    round_trip("rt.tga", 3, 8, 3);
    round_trip("rt1.tga", 1, 8, 1);
    round_trip("rt4.tga", 4, 8, 4);
    /* JPEG is lossy: only what it says about the image */
    void *p = pattern(9, 4, 3, 8);
    assert_int_equal(vli_image_write(vlt_path("a.jpg"), 9, 4, 3, 8, p, NULL), ERR_OK);
    assert_int_equal(vli_image_write(vlt_path("a.jpeg"), 9, 4, 3, 8, p, NULL), ERR_OK);
    int k;
    vld_dataset *d = load_ok(vlt_path("a.jpg"), &k);
    assert_int_equal(k, 3);
    assert_int_equal(d->store->dim[0], 9);
    assert_int_equal(d->store->dim[1], 4);
    assert_int_equal(d->store->type, VL_UINT8);
    free_all(d, k);
    free(p);
}

static void test_write_errors(void **state)
{
    (void)state;
    const uint16_t p[12] = {0};     /* 2 x 2 RGB, 16 bits */
    char why[VLI_WHY] = "";
    assert_int_equal(vli_image_write(vlt_path("x.bmp"), 2, 2, 3, 16, p, why), ERR_FILEERROR);
    assert_true(why[0] != 0);
    assert_int_equal(vli_image_write(vlt_path("x.jpg"), 2, 2, 3, 16, p, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("x.ppm"), 0, 2, 3, 8, p, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("x.ppm"), 2, -1, 3, 8, p, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("x.ppm"), 2, 2, 5, 8, p, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("x.ppm"), 2, 2, 3, 12, p, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("x.ppm"), 2, 2, 3, 8, NULL, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("no-dir/x.ppm"), 2, 2, 3, 8, p, NULL), ERR_FILEERROR);
    assert_int_equal(vli_image_write(vlt_path("no-dir/x.png"), 2, 2, 3, 8, p, NULL), ERR_FILEERROR);
    /* an earlier file survives a failed write */
    assert_true(vlt_write_file(vlt_path("keep.png"), "old", 3));
    for (long n = 1;; n++) {
        vl_alloc_fail_at(n);
        vlenum e = vli_image_write(vlt_path("keep.png"), 2, 2, 3, 16, p, NULL);
        vl_alloc_fail_at(0);
        if (e == ERR_OK)
            break;
        assert_int_equal(e, ERR_INSUFFICIENTMEMORY);
        size_t len;
        char *b = vlt_read_file(vlt_path("keep.png"), &len);
        assert_true(len == 3 && memcmp(b, "old", 3) == 0);
        free(b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pgm_plain),
        cmocka_unit_test(test_ppm_plain),
        cmocka_unit_test(test_pnm_binary),
        cmocka_unit_test(test_pbm),
        cmocka_unit_test(test_pnm_malformed),
        cmocka_unit_test(test_write_pnm),
        cmocka_unit_test(test_write_png),
        cmocka_unit_test(test_write_stb_formats),
        cmocka_unit_test(test_write_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
