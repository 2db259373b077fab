/*
 * test_formats.c - VolPack .den (io/den.c) and POV-Ray .df3 (io/df3.c)
 * files written here (both .den byte orders; 8-, 16- and 32-bit .df3),
 * how vli_load tells formats apart by content (names that lie, gzip
 * streams that hold no NIfTI, files that are nothing), the format names
 * it reports, and the raw writer (io/raw.c).
 */
#include "iotest.h"

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

static unsigned char value(size_t n) { return (unsigned char)((n * 53 + 17) % 251); }

/* A .den file of x*y*z densities value(n), header in byte order big;
 * map_length is `length` (the right one when negative). */
static void write_den(const char *path, int x, int y, int z, int big, long length, size_t data)
{
    size_t count = (size_t)x * (size_t)y * (size_t)z;
    unsigned char *b = calloc(1, 62 + count);
    iot_put16(b, 1, big);
    const int len[3] = {x, y, z};
    for (int a = 0; a < 3; a++) {
        iot_put16(b + 2 + 2 * a, 0, big);            /* orig_min */
        iot_put16(b + 8 + 2 * a, len[a] - 1, big);   /* orig_max */
        iot_put16(b + 14 + 2 * a, len[a], big);      /* orig_len */
        iot_put16(b + 26 + 2 * a, len[a] - 1, big);  /* extr_max */
        iot_put16(b + 32 + 2 * a, len[a], big);      /* extr_len */
        iot_put16(b + 44 + 2 * a, len[a] - 1, big);  /* map_max */
        iot_put16(b + 50 + 2 * a, len[a], big);      /* map_len */
    }
    iot_put32(b + 58, (int32_t)(length < 0 ? (long)count : length), big);
    for (size_t n = 0; n < count; n++)
        b[62 + n] = value(n);
    assert_true(vlt_write_file(path, b, 62 + (data < count ? data : count)));
    free(b);
}

static void test_den(void **state)
{
    (void)state;
    const char *path = vlt_path("v.den");
    for (int big = 0; big <= 1; big++) {
        write_den(path, 5, 4, 3, big, -1, 60);
        int k;
        char format[VLI_FORMAT];
        vld_dataset *d = iot_load(path, &k, format);
        assert_string_equal(format, big ? "VolPack .den (big-endian header)"
                                        : "VolPack .den (little-endian header)");
        iot_shape(d, k, 5, 4, 3, 1, VL_UINT8, 1, 1, 1);
        for (int n = 0; n < 60; n++)
            assert_true(vld_voxel(d, n % 5, n / 5 % 4, n / 20) == value((size_t)n));
        iot_free(d, k);
    }
    /* 1 MiB of densities is mapped */
    write_den(path, 128, 128, 64, 0, -1, SIZE_MAX);
    int k;
    vld_dataset *d = iot_load(path, &k, NULL);
    assert_int_equal(d->store->mapped, 1);
    assert_true(vld_voxel(d, 127, 127, 63) == value(128 * 128 * 64 - 1));
    iot_free(d, k);
    /* cut short; a voxel count that does not match (not a .den file) */
    write_den(path, 5, 4, 3, 1, -1, 59);
    iot_file_error(path, "too short");
    write_den(path, 5, 4, 3, 0, 61, 60);
    iot_file_error(path, NULL);
}

/* A .df3 file of x*y*z big-endian voxels of `depth` bytes. */
static void write_df3(const char *path, int x, int y, int z, int depth, size_t cut)
{
    size_t count = (size_t)x * (size_t)y * (size_t)z;
    unsigned char *b = calloc(1, 6 + count * (size_t)depth);
    const int len[3] = {x, y, z};
    for (int a = 0; a < 3; a++) {
        b[2 * a] = (unsigned char)(len[a] >> 8);
        b[2 * a + 1] = (unsigned char)len[a];
    }
    for (size_t n = 0; n < count; n++)
        for (int i = 0; i < depth; i++)
            b[6 + n * (size_t)depth + (size_t)i] = (unsigned char)(value(n) + i * 40);
    assert_true(vlt_write_file(path, b, 6 + count * (size_t)depth - cut));
    free(b);
}

static void test_df3(void **state)
{
    (void)state;
    const char *path = vlt_path("v.df3");
    static const struct { int depth; vlenum type; double max; } kinds[] = {
        {1, VL_UINT8, 255}, {2, VL_UINT16, 65535}, {4, VL_UINT32, 4294967295.},
    };
    for (int t = 0; t < 3; t++) {
        int depth = kinds[t].depth;
        write_df3(path, 3, 4, 2, depth, 0);
        int k;
        char format[VLI_FORMAT], want[VLI_FORMAT];
        vld_dataset *d = iot_load(path, &k, format);
        snprintf(want, sizeof want, "POV-Ray .df3 (%d-bit)", 8 * depth);
        assert_string_equal(format, want);
        iot_shape(d, k, 3, 4, 2, 1, kinds[t].type, 1, 1, 1);
        assert_true(d->min == 0 && d->max == kinds[t].max);
        for (size_t n = 0; n < 24; n++) {
            double v = 0;
            for (int i = 0; i < depth; i++)   /* big-endian */
                v = v * 256 + (unsigned char)(value(n) + i * 40);
            assert_true(vld_voxel(d, (int)(n % 3), (int)(n / 3 % 4), (int)(n / 12)) == v);
        }
        iot_free(d, k);
    }
    /* a cut .df3 is not recognised as one */
    write_df3(path, 3, 4, 2, 2, 1);
    iot_file_error(path, NULL);
}

static void test_by_content(void **state)
{
    (void)state;
    /* names say nothing: a .df3 called .nii, a .den called .png */
    const char *path = vlt_path("df3.nii");
    write_df3(path, 2, 2, 2, 1, 0);
    int k;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(path, &k, format);
    assert_string_equal(format, "POV-Ray .df3 (8-bit)");
    iot_free(d, k);
    path = vlt_path("den.png");
    write_den(path, 2, 2, 2, 0, -1, 8);
    d = iot_load(path, &k, format);
    assert_string_equal(format, "VolPack .den (little-endian header)");
    iot_free(d, k);
    /* the other formats name themselves too */
    path = vlt_path("p.pgm");
    iot_write(path, "P5 2 1 255\n", "\x01\x02", 2);
    d = iot_load(path, &k, format);
    assert_string_equal(format, "PNM (P5)");
    iot_free(d, k);
    vli_vlb h = {{2, 1, 1}, 1, VL_UINT8, VL_BIG, {1, 1, 1}, 0, 0, 0, 1, 0, 0};
    path = vlt_path("v.dat");
    assert_int_equal(vli_vlb_write(path, &h, "\x05\x06", NULL), ERR_OK);
    d = iot_load(path, &k, format);
    assert_string_equal(format, "VLB");
    iot_free(d, k);
    /* nothing recognisable, empty */
    path = vlt_path("junk.nii");
    iot_write(path, "this is no volume at all\n", NULL, 0);
    iot_file_error(path, NULL);
    iot_write(path, "", NULL, 0);
    iot_file_error(path, NULL);
#ifdef VLIB_HAVE_ZLIB
    /* a gzip stream is looked into: a compressed VLB is not read */
    size_t n;
    char *vlb = vlt_read_file(vlt_path("v.dat"), &n);
    path = vlt_path("v.vlb.gz");
    gzFile z = gzopen(path, "wb");
    gzwrite(z, vlb, (unsigned)n);
    gzclose(z);
    free(vlb);
    iot_file_error(path, "not NIfTI");
    /* nor is a broken one */
    iot_write(path, "\x1f\x8b\x08\x00garbage", NULL, 0);
    iot_file_error(path, "not NIfTI");
#endif
}

static void test_out_of_memory(void **state)
{
    (void)state;
    const char *den = vlt_path("oom.den"), *df3 = vlt_path("oom.df3");
    write_den(den, 5, 4, 3, 1, -1, 60);
    write_df3(df3, 3, 4, 2, 2, 0);
    iot_out_of_memory(den);
    iot_out_of_memory(df3);
}

static void test_raw_write(void **state)
{
    (void)state;
    vld_store *s;
    const int dim[3] = {3, 2, 1};
    assert_int_equal(vld_store_new(&s, dim, 2, VL_UINT16), ERR_OK);
    for (int n = 0; n < 12; n++)
        ((uint16_t *)s->data)[n] = (uint16_t)(n * 4099);
    const char *path = vlt_path("out.raw");
    assert_int_equal(vli_raw_write(path, s, NULL), ERR_OK);
    size_t n;
    char *b = vlt_read_file(path, &n);
    assert_int_equal(n, 24);
    assert_memory_equal(b, s->data, 24);
    free(b);
    /* a folder that does not exist: ERR_FILEERROR and a reason */
    char why[VLI_WHY] = "";
    assert_int_equal(vli_raw_write(vlt_path("none/out.raw"), s, why), ERR_FILEERROR);
    assert_true(why[0] != 0);
    vld_store_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_den),
        cmocka_unit_test(test_df3),
        cmocka_unit_test(test_by_content),
        cmocka_unit_test(test_out_of_memory),
        cmocka_unit_test(test_raw_write),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
