/*
 * test_nrrd.c - NRRD volumes (io/nrrd.c, through teem): text headers
 * written here with raw, gzip and ASCII data, attached (.nrrd) and
 * detached (.nhdr with a relative data file, byte skips), both byte
 * orders, spacings and space directions, vector volumes with the
 * components on the fastest or the slowest axis, large files that must
 * be mapped, and corrupt files.  In a build without teem a NRRD file must
 * fail and say why.
 */
#include <sys/stat.h>

#include "iotest.h"

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

static double ramp(size_t n) { return (double)((long)(n * 13 % 2000) - 1000); }

/* count int16 values ramp(n) in byte order big */
static unsigned char *shorts(size_t count, int big)
{
    unsigned char *b = malloc(count * 2);
    for (size_t n = 0; n < count; n++)
        iot_put16(b + 2 * n, (int)ramp(n), big);
    return b;
}

#ifdef VLIB_HAVE_TEEM

static void check_shorts(const vld_dataset *d, int k)
{
    const vld_store *s = d->store;
    size_t count = (size_t)s->dim[0] * (size_t)s->dim[1] * (size_t)s->dim[2];
    for (size_t v = 0; v < count; v++)
        for (int c = 0; c < k; c++)
            assert_true(vld_store_value(s, v * (size_t)k + (size_t)c) == ramp(v * (size_t)k + (size_t)c));
}

static void test_attached_raw(void **state)
{
    (void)state;
    for (int big = 0; big <= 1; big++) {
        char header[256];
        snprintf(header, sizeof header,
                 "NRRD0004\n# a comment\ntype: short\ndimension: 3\nsizes: 4 3 2\n"
                 "spacings: 0.5 1.5 -2.5\nendian: %s\nencoding: raw\n\n",
                 big ? "big" : "little");
        unsigned char *data = shorts(24, big);
        const char *path = vlt_path("raw.nrrd");
        iot_write(path, header, data, 48);
        free(data);
        int k;
        char format[VLI_FORMAT];
        vld_dataset *d = iot_load(path, &k, format);
        assert_string_equal(format, "NRRD, raw");
        iot_shape(d, k, 4, 3, 2, 1, VL_INT16, 0.5, 1.5, 2.5);
        check_shorts(d, 1);
        iot_free(d, k);
    }
}

static void test_space_directions_and_2d(void **state)
{
    (void)state;
    const char *header = "NRRD0005\ntype: float\ndimension: 3\nsizes: 2 2 2\n"
                         "space: right-anterior-superior\n"
                         "space directions: (0,2,0) (3,0,0) (0,0,-4)\n"
                         "endian: little\nencoding: raw\n\n";
    unsigned char data[32];
    for (int v = 0; v < 8; v++)
        iot_putf(data + 4 * v, v == 3 ? NAN : (float)v / 4, 0);
    const char *path = vlt_path("dirs.nrrd");
    iot_write(path, header, data, sizeof data);
    int k;
    vld_dataset *d = iot_load(path, &k, NULL);
    iot_shape(d, k, 2, 2, 2, 1, VL_FLOAT, 2, 3, 4);
    for (int v = 0; v < 8; v++)
        assert_true(vld_voxel(d, v % 2, v / 2 % 2, v / 4) == (v == 3 ? 0 : v / 4.));
    iot_free(d, k);
    /* a 2D image is one slice */
    iot_write(path, "NRRD0001\ntype: uchar\ndimension: 2\nsizes: 4 2\nencoding: raw\n\n", data, 8);
    d = iot_load(path, &k, NULL);
    iot_shape(d, k, 4, 2, 1, 1, VL_UINT8, 1, 1, 1);
    assert_true(vld_voxel(d, 1, 1, 0) == data[5]);
    iot_free(d, k);
}

#ifdef VLIB_HAVE_ZLIB
/* Append n bytes to path as one gzip stream. */
static void append_gzip(const char *path, const void *data, size_t n)
{
    gzFile z = gzopen(path, "ab");
    assert_non_null(z);
    assert_int_equal(gzwrite(z, data, (unsigned)n), (int)n);
    assert_int_equal(gzclose(z), Z_OK);
}

static void test_gzip(void **state)
{
    (void)state;
    unsigned char *data = shorts(60, 1);
    const char *path = vlt_path("gz.nrrd");
    iot_write(path, "NRRD0004\ntype: int16\ndimension: 3\nsizes: 5 4 3\nendian: big\n"
                    "encoding: gzip\n\n", NULL, 0);
    append_gzip(path, data, 120);
    int k;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(path, &k, format);
    assert_string_equal(format, "NRRD, gzip");
    iot_shape(d, k, 5, 4, 3, 1, VL_INT16, 1, 1, 1);
    check_shorts(d, 1);
    iot_free(d, k);
    /* detached, in a sub-folder named relative to the header */
    mkdir(vlt_path("sub"), 0755);
    const char *data_path = vlt_path("sub/gz.raw.gz");
    remove(data_path);
    append_gzip(data_path, data, 120);
    path = vlt_path("gz.nhdr");
    iot_write(path, "NRRD0004\ntype: int16\ndimension: 3\nsizes: 5 4 3\nendian: big\n"
                    "encoding: gzip\ndata file: sub/gz.raw.gz\n", NULL, 0);
    d = iot_load(path, &k, format);
    assert_string_equal(format, "NRRD, gzip, detached data");
    check_shorts(d, 1);
    iot_free(d, k);
    /* a stream cut short */
    size_t len;
    char *all = vlt_read_file(data_path, &len);
    assert_true(vlt_write_file(data_path, all, len - 20));
    free(all);
    iot_file_error(path, "gzip data end after");
    /* data that are not gzip, or a damaged stream */
    assert_true(vlt_write_file(data_path, data, 120));
    iot_file_error(path, "gzip data corrupt");
    all = vlt_read_file(vlt_path("gz.nrrd"), &len);
    all[len - 30] ^= 0x55;
    all[len - 29] ^= 0x55;
    assert_true(vlt_write_file(vlt_path("gz.nrrd"), all, len));
    free(all);
    iot_file_error(vlt_path("gz.nrrd"), "gzip data");
    free(data);
}
#endif

static void test_detached_raw(void **state)
{
    (void)state;
    /* the data file begins with 16 bytes to skip */
    unsigned char data[16 + 48];
    memset(data, 'x', 16);
    unsigned char *v = shorts(24, 0);
    memcpy(data + 16, v, 48);
    free(v);
    assert_true(vlt_write_file(vlt_path("det.raw"), data, sizeof data));
    const char *path = vlt_path("det.nhdr");
    iot_write(path, "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 3 4\nspacings: 1 2 3\n"
                    "endian: little\nencoding: raw\nbyte skip: 16\ndata file: det.raw\n", NULL, 0);
    int k;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(path, &k, format);
    assert_string_equal(format, "NRRD, raw, detached data");
    iot_shape(d, k, 2, 3, 4, 1, VL_INT16, 1, 2, 3);
    check_shorts(d, 1);
    iot_free(d, k);
    /* byte skip -1: the data are the last bytes of the file */
    iot_write(path, "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 3 4\nendian: little\n"
                    "encoding: raw\nbyte skip: -1\ndata file: det.raw\n", NULL, 0);
    d = iot_load(path, &k, NULL);
    check_shorts(d, 1);
    iot_free(d, k);
    /* ASCII data */
    iot_write(path, "NRRD0004\ntype: double\ndimension: 1\nsizes: 3\nencoding: ascii\n\n"
                    "0.25 -7 1e3\n", NULL, 0);
    d = iot_load(path, &k, format);
    assert_string_equal(format, "NRRD, ASCII");
    iot_shape(d, k, 3, 1, 1, 1, VL_DOUBLE, 1, 1, 1);
    assert_true(vld_voxel(d, 0, 0, 0) == 0.25 && vld_voxel(d, 1, 0, 0) == -7
                && vld_voxel(d, 2, 0, 0) == 1000);
    iot_free(d, k);
    /* teem decodes ASCII: its complaint about missing values is passed on */
    iot_write(path, "NRRD0004\ntype: double\ndimension: 1\nsizes: 3\nencoding: ascii\n\n"
                    "0.25 -7\n", NULL, 0);
    iot_file_error(path, "bad NRRD data");
}

static void test_components(void **state)
{
    (void)state;
    unsigned char *data = shorts(72, 0);
    const char *path = vlt_path("vec.nrrd");
    /* components on axis 0: interleaved, as named by the kind or by
     * default when no kind is given */
    const char *fastest[] = {"kinds: vector domain domain domain\n", "kinds: RGB-color space space space\n", ""};
    for (int t = 0; t < 3; t++) {
        char header[256];
        snprintf(header, sizeof header,
                 "NRRD0004\ntype: short\ndimension: 4\nsizes: 3 4 3 2\n%s"
                 "spacings: nan 0.5 0.25 2\nendian: little\nencoding: raw\n\n", fastest[t]);
        iot_write(path, header, data, 144);
        int k;
        vld_dataset *d = iot_load(path, &k, NULL);
        iot_shape(d, k, 4, 3, 2, 3, VL_INT16, 0.5, 0.25, 2);
        check_shorts(d, 3);
        iot_free(d, k);
    }
    /* components on axis 3 (a list, or a series of domain volumes):
     * planar in the file, interleaved in the store */
    const char *slowest[] = {"kinds: domain domain domain list\n", "kinds: space space space time\n"};
    for (int t = 0; t < 2; t++) {
        char header[256];
        snprintf(header, sizeof header,
                 "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 3\n%s"
                 "endian: little\nencoding: raw\n\n", slowest[t]);
        iot_write(path, header, data, 144);
        int k;
        vld_dataset *d = iot_load(path, &k, NULL);
        iot_shape(d, k, 4, 3, 2, 3, VL_INT16, 1, 1, 1);
        for (int c = 0; c < 3; c++)
            for (int v = 0; v < 24; v++)
                assert_true(vld_voxel(&d[c], v % 4, v / 4 % 3, v / 12) == ramp((size_t)(c * 24 + v)));
        iot_free(d, k);
    }
    free(data);
}

static void test_large_mapped(void **state)
{
    (void)state;
    /* 2 MiB of native data, attached and detached, are mapped */
    size_t count = 128 * 128 * 64;
    unsigned char *data = shorts(count, !iot_little());
    const char *end = iot_little() ? "little" : "big";
    char header[256];
    snprintf(header, sizeof header, "NRRD0004\ntype: short\ndimension: 3\nsizes: 128 128 64\n"
                                    "endian: %s\nencoding: raw\n\n", end);
    const char *path = vlt_path("large.nrrd");
    iot_write(path, header, data, count * 2);
    int k;
    vld_dataset *d = iot_load(path, &k, NULL);
    assert_int_equal(d->store->mapped, 1);
    check_shorts(d, 1);
    iot_free(d, k);
    assert_true(vlt_write_file(vlt_path("large.raw"), data, count * 2));
    snprintf(header, sizeof header, "NRRD0004\ntype: short\ndimension: 3\nsizes: 128 128 64\n"
                                    "endian: %s\nencoding: raw\ndata file: large.raw\n", end);
    path = vlt_path("large.nhdr");
    iot_write(path, header, NULL, 0);
    d = iot_load(path, &k, NULL);
    assert_int_equal(d->store->mapped, 1);
    check_shorts(d, 1);
    iot_free(d, k);
    free(data);
}

static void test_out_of_memory(void **state)
{
    (void)state;
    /* raw with planar components, gzip, ASCII (teem's own allocations
     * cannot be made to fail; vlib's are) */
    unsigned char *data = shorts(72, 0);
    const char *path = vlt_path("oom.nrrd");
    iot_write(path, "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 3\n"
                    "kinds: domain domain domain list\nendian: little\nencoding: raw\n\n", data,
              144);
    iot_out_of_memory(path);
#ifdef VLIB_HAVE_ZLIB
    iot_write(path, "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 3\n"
                    "kinds: domain domain domain list\nendian: little\nencoding: gzip\n\n", NULL, 0);
    append_gzip(path, data, 144);
    iot_out_of_memory(path);
#endif
    free(data);
    iot_write(path, "NRRD0004\ntype: double\ndimension: 1\nsizes: 3\nencoding: ascii\n\n1 2 3\n",
              NULL, 0);
    iot_out_of_memory(path);
}

static void test_corrupt(void **state)
{
    (void)state;
    static const struct { const char *header; const char *reason; } bad[] = {
        {"NRRD0004\ntype: floot\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n\n", "parse type"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n", "dimension is 3"},
        {"NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n\n", "endian"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\n\n", "encoding"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 9\nencoding: raw\n\n", "too short"},
        {"NRRD0004\ntype: uchar\ndimension: 5\nsizes: 1 1 2 2 1\nencoding: raw\n\n", "5 axes"},
        {"NRRD0004\ntype: long long\ndimension: 1\nsizes: 1\nencoding: raw\nendian: little\n\n",
         "is not read"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nkinds: domain vector domain\n"
         "encoding: raw\n\n", "axis 1"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nkinds: vector vector domain\n"
         "encoding: raw\n\n", "both components"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n"
         "data file: missing.raw\n", "missing.raw"},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nencoding: raw\ndata file: -\n", NULL},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 0 1\nencoding: raw\n\n", NULL},
        {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n", "data file"},
    };
    const char *path = vlt_path("bad.nrrd");
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        iot_write(path, bad[i].header, "abcdefgh", 8);
        iot_file_error(path, bad[i].reason);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_attached_raw),
        cmocka_unit_test(test_space_directions_and_2d),
#ifdef VLIB_HAVE_ZLIB
        cmocka_unit_test(test_gzip),
#endif
        cmocka_unit_test(test_detached_raw),
        cmocka_unit_test(test_components),
        cmocka_unit_test(test_large_mapped),
        cmocka_unit_test(test_out_of_memory),
        cmocka_unit_test(test_corrupt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#else

static void test_left_out(void **state)
{
    (void)state;
    unsigned char *data = shorts(4, 0);
    const char *path = vlt_path("raw.nrrd");
    iot_write(path, "NRRD0004\ntype: short\ndimension: 1\nsizes: 4\nendian: little\n"
                    "encoding: raw\n\n", data, 8);
    free(data);
    iot_file_error(path, "left out");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_left_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#endif
