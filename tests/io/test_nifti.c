/*
 * test_nifti.c - NIfTI-1 and NIfTI-2 volumes (io/nifti.c): headers
 * written here byte by byte (both byte orders, NIfTI-2, vector, RGB and
 * scaled data, a NaN), files written by nifticlib's own writer (.nii.gz,
 * .hdr/.img pair), large files that must be mapped, and corrupt files.
 * In a build without nifticlib a NIfTI file must fail and say why.
 */
#include "iotest.h"

#ifdef VLIB_HAVE_NIFTI
#include <nifti2_io.h>
#endif

/* What a hand-written header says. */
typedef struct nii {
    int ver;                            /* 1 or 2 */
    int big;                            /* byte order of header and data */
    int dim[8];                         /* dim[0] = number of dimensions */
    int datatype, bitpix;
    double pixdim[4];                   /* [1..3] used */
    double slope, inter;
} nii;

/* The header (with the 4-byte extension flag) into h; its length, which
 * is where the data start. */
static size_t nii_header(unsigned char *h, const nii *s)
{
    int big = s->big;
    if (s->ver == 1) {
        memset(h, 0, 352);
        iot_put32(h, 348, big);
        for (int i = 0; i < 8; i++)
            iot_put16(h + 40 + 2 * i, s->dim[i], big);
        iot_put16(h + 70, s->datatype, big);
        iot_put16(h + 72, s->bitpix, big);
        for (int i = 1; i < 4; i++)
            iot_putf(h + 76 + 4 * i, (float)s->pixdim[i], big);
        iot_putf(h + 76, 1, big);       /* qfac */
        iot_putf(h + 108, 352, big);    /* vox_offset */
        iot_putf(h + 112, (float)s->slope, big);
        iot_putf(h + 116, (float)s->inter, big);
        memcpy(h + 344, "n+1", 4);
        return 352;
    }
    memset(h, 0, 544);
    iot_put32(h, 540, big);
    memcpy(h + 4, "n+2\0\r\n\032\n", 8);
    iot_put16(h + 12, s->datatype, big);
    iot_put16(h + 14, s->bitpix, big);
    for (int i = 0; i < 8; i++) {
        int64_t v = s->dim[i];
        iot_put(h + 16 + 8 * i, &v, 8, big);
    }
    iot_putd(h + 104, 1, big);
    for (int i = 1; i < 4; i++)
        iot_putd(h + 104 + 8 * i, s->pixdim[i], big);
    int64_t off = 544;
    iot_put(h + 168, &off, 8, big);
    iot_putd(h + 176, s->slope, big);
    iot_putd(h + 184, s->inter, big);
    return 544;
}

/* count voxels of the datatype, value n = f(n), in file order */
/* bytes per value: RGB and RGBA voxels are written a component at a time */
static size_t nii_size(const nii *s)
{
    return s->datatype == 128 || s->datatype == 2304 ? 1 : (size_t)s->bitpix / 8;
}

static unsigned char *nii_data(const nii *s, size_t count, double (*f)(size_t))
{
    size_t size = nii_size(s);
    unsigned char *b = calloc(count, size);
    for (size_t n = 0; n < count; n++) {
        double v = f(n);
        unsigned char *p = b + n * size;
        switch (s->datatype) {
        case 2: case 128: case 2304: p[0] = (unsigned char)v; break;
        case 4: iot_put16(p, (int)v, s->big); break;
        case 16: iot_putf(p, (float)v, s->big); break;
        case 64: iot_putd(p, v, s->big); break;
        default: fail_msg("datatype %d", s->datatype);
        }
    }
    return b;
}

static const char *write_nii(const char *name, const nii *s, size_t count, double (*f)(size_t))
{
    unsigned char h[544];
    size_t n = nii_header(h, s);
    unsigned char *data = nii_data(s, count, f);
    const char *path = vlt_path(name);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(h, 1, n, fp), n);
    assert_int_equal(fwrite(data, nii_size(s), count, fp), count);
    assert_int_equal(fclose(fp), 0);
    free(data);
    return path;
}

static double ramp(size_t n) { return (double)n * 7 - 50; }
static double bytes(size_t n) { return (double)((n * 37 + 3) % 256); }
static double reals(size_t n) { return n == 5 ? NAN : (double)n * 0.25 - 1; }

#ifdef VLIB_HAVE_NIFTI

static void check_ramp(const vld_dataset *d, int x, int y, int z)
{
    for (int kk = 0; kk < z; kk++)
        for (int j = 0; j < y; j++)
            for (int i = 0; i < x; i++)
                assert_true(vld_voxel(d, i, j, kk) == ramp((size_t)((kk * y + j) * x + i)));
}

static void test_nifti1_both_orders(void **state)
{
    (void)state;
    for (int big = 0; big <= 1; big++) {
        nii s = {1, big, {3, 4, 3, 2, 1, 1, 1, 1}, 4, 16, {0, 0.5, 1.5, 2.5}, 0, 0};
        const char *path = write_nii(big ? "be.nii" : "le.nii", &s, 24, ramp);
        int k;
        char format[VLI_FORMAT];
        vld_dataset *d = iot_load(path, &k, format);
        assert_string_equal(format, "NIfTI-1");
        iot_shape(d, k, 4, 3, 2, 1, VL_INT16, 0.5, 1.5, 2.5);
        check_ramp(d, 4, 3, 2);
        assert_true(d->min == -50 && d->max == 23 * 7 - 50);
        assert_int_equal(d->store->mapped, 0);
        iot_free(d, k);
    }
}

static void test_nifti2(void **state)
{
    (void)state;
    for (int big = 0; big <= 1; big++) {
        nii s = {2, big, {3, 3, 2, 4, 1, 1, 1, 1}, 64, 64, {0, 2, 3, 4}, 0, 0};
        const char *path = write_nii("two.nii", &s, 24, ramp);
        int k;
        char format[VLI_FORMAT];
        vld_dataset *d = iot_load(path, &k, format);
        assert_string_equal(format, "NIfTI-2");
        iot_shape(d, k, 3, 2, 4, 1, VL_DOUBLE, 2, 3, 4);
        check_ramp(d, 3, 2, 4);
        iot_free(d, k);
    }
}

static void test_vector_and_rgb(void **state)
{
    (void)state;
    /* dim[5] = 3 vector components, stored as three whole volumes */
    nii s = {1, 0, {5, 3, 2, 2, 1, 3, 1, 1}, 4, 16, {0, 1, 1, 1}, 0, 0};
    const char *path = write_nii("vec.nii", &s, 36, ramp);
    int k;
    vld_dataset *d = iot_load(path, &k, NULL);
    iot_shape(d, k, 3, 2, 2, 3, VL_INT16, 1, 1, 1);
    for (int c = 0; c < 3; c++)
        for (int v = 0; v < 12; v++)
            assert_true(vld_voxel(&d[c], v % 3, v / 3 % 2, v / 6) == ramp((size_t)(c * 12 + v)));
    iot_free(d, k);
    /* RGB24: three interleaved bytes per voxel */
    nii rgb = {1, 1, {3, 2, 2, 1, 1, 1, 1, 1}, 128, 24, {0, 1, 1, 1}, 0, 0};
    path = write_nii("rgb.nii", &rgb, 12, bytes);
    d = iot_load(path, &k, NULL);
    iot_shape(d, k, 2, 2, 1, 3, VL_UINT8, 1, 1, 1);
    for (int v = 0; v < 4; v++)
        for (int c = 0; c < 3; c++)
            assert_true(vld_voxel(&d[c], v % 2, v / 2, 0) == bytes((size_t)(v * 3 + c)));
    iot_free(d, k);
}

static void test_scaling_and_nan(void **state)
{
    (void)state;
    nii s = {1, 0, {3, 3, 2, 1, 1, 1, 1, 1}, 4, 16, {0, 1, 1, 1}, 0.5, 10};
    const char *path = write_nii("scaled.nii", &s, 6, ramp);
    int k;
    vld_dataset *d = iot_load(path, &k, NULL);
    iot_shape(d, k, 3, 2, 1, 1, VL_FLOAT, 1, 1, 1);
    for (int v = 0; v < 6; v++)
        assert_true(vld_voxel(d, v % 3, v / 3, 0) == 0.5 * ramp((size_t)v) + 10);
    iot_free(d, k);
    /* slope 1, intercept 0: the data stay as they are */
    s.slope = 1;
    s.inter = 0;
    d = iot_load(write_nii("unscaled.nii", &s, 6, ramp), &k, NULL);
    assert_int_equal(d->store->type, VL_INT16);
    iot_free(d, k);
    /* a NaN reads as 0 */
    nii f = {1, 1, {3, 4, 2, 1, 1, 1, 1, 1}, 16, 32, {0, 1, 1, 1}, 0, 0};
    d = iot_load(write_nii("nan.nii", &f, 8, reals), &k, NULL);
    for (int v = 0; v < 8; v++)
        assert_true(vld_voxel(d, v % 4, v / 4, 0) == (v == 5 ? 0 : reals((size_t)v)));
    assert_true(d->min == -1 && d->max == 0.75);
    iot_free(d, k);
    /* scaled, a NaN is still 0 (not the intercept) */
    f.slope = 2;
    f.inter = 1;
    d = iot_load(write_nii("nanscaled.nii", &f, 8, reals), &k, NULL);
    for (int v = 0; v < 8; v++)
        assert_true(vld_voxel(d, v % 4, v / 4, 0) == (v == 5 ? 0 : 2 * reals((size_t)v) + 1));
    iot_free(d, k);
}

static void test_large_mapped(void **state)
{
    (void)state;
    /* 2 MiB of native int16 data in an uncompressed .nii is mapped; the
     * other byte order is read and swapped */
    for (int big = 0; big <= 1; big++) {
        nii s = {1, big, {3, 128, 128, 64, 1, 1, 1, 1}, 4, 16, {0, 1, 1, 1}, 0, 0};
        const char *path = write_nii("large.nii", &s, 128 * 128 * 64, bytes);
        int k;
        vld_dataset *d = iot_load(path, &k, NULL);
        assert_int_equal(d->store->mapped, big == !iot_little());
        assert_true(vld_voxel(d, 5, 7, 9) == bytes((9 * 128 + 7) * 128 + 5));
        assert_true(vld_voxel(d, 127, 127, 63) == bytes(128 * 128 * 64 - 1));
        iot_free(d, k);
    }
}

/* nifticlib's own writer: a .nii.gz and a .hdr/.img pair */
static void test_written_by_nifticlib(void **state)
{
    (void)state;
    const char *names[] = {"lib.nii.gz", "lib.hdr", "libgz.hdr.gz"};
    const char *formats[] = {"NIfTI-1, gzip", "NIfTI-1, .hdr/.img pair",
                             "NIfTI-1, .hdr/.img pair, gzip"};
    for (int t = 0; t < 3; t++) {
        int64_t dims[8] = {3, 5, 4, 3, 1, 1, 1, 1};
        nifti_image *nim = nifti_make_new_nim(dims, DT_FLOAT32, 1);
        assert_non_null(nim);
        nim->dx = nim->pixdim[1] = 0.8;
        nim->dy = nim->pixdim[2] = 0.9;
        nim->dz = nim->pixdim[3] = 1.7;
        for (int v = 0; v < 60; v++)
            ((float *)nim->data)[v] = (float)(v * 1.5 - 7);
        const char *path = vlt_path(names[t]);
        assert_int_equal(nifti_set_filenames(nim, path, 0, 1), 0);
        nifti_image_write(nim);
        nifti_image_free(nim);
        int k;
        char format[VLI_FORMAT];
        /* a .hdr.gz header is itself gzip: vli_load must look inside it */
        vld_dataset *d = iot_load(path, &k, format);
        assert_string_equal(format, formats[t]);
        iot_shape(d, k, 5, 4, 3, 1, VL_FLOAT, 0.8, 0.9, 1.7);
        for (int v = 0; v < 60; v++)
            assert_true(vld_voxel(d, v % 5, v / 5 % 4, v / 20) == (float)(v * 1.5 - 7));
        iot_free(d, k);
    }
}

static void test_out_of_memory(void **state)
{
    (void)state;
    /* planar channels, scaling, a gzip stream, a pair */
    nii s = {1, 1, {5, 3, 2, 2, 1, 3, 1, 1}, 4, 16, {0, 1, 1, 1}, 2, 1};
    iot_out_of_memory(write_nii("oom.nii", &s, 36, ramp));
    iot_out_of_memory(vlt_path("lib.nii.gz"));
    iot_out_of_memory(vlt_path("lib.hdr"));
}

static void test_content_not_name(void **state)
{
    (void)state;
    nii s = {1, 0, {3, 4, 3, 2, 1, 1, 1, 1}, 4, 16, {0, 1, 1, 1}, 0, 0};
    int k;
    vld_dataset *d = iot_load(write_nii("volume.png", &s, 24, ramp), &k, NULL);
    check_ramp(d, 4, 3, 2);
    iot_free(d, k);
}

static void test_corrupt(void **state)
{
    (void)state;
    unsigned char h[544];
    nii good = {1, 0, {3, 4, 3, 2, 1, 1, 1, 1}, 4, 16, {0, 1, 1, 1}, 0, 0};
    const char *path = vlt_path("bad.nii");
    /* header only, or data cut short */
    size_t n = nii_header(h, &good);
    assert_true(vlt_write_file(path, h, n));
    iot_file_error(path, "too short");
    unsigned char *data = nii_data(&good, 24, ramp);
    FILE *f = fopen(path, "ab");
    assert_int_equal(fwrite(data, 1, 47, f), 47);
    fclose(f);
    iot_file_error(path, "too short");
    free(data);
    /* bad header fields */
    nii s = good;
    s.dim[0] = 9;
    write_nii("bad.nii", &s, 24, ramp);
    iot_file_error(path, "bad NIfTI-1 header");
    s = good;
    s.dim[2] = 0;
    write_nii("bad.nii", &s, 24, ramp);
    iot_file_error(path, "bad NIfTI-1 header");
    /* datatypes nifticlib does not know, and complex data */
    const int types[] = {1234, 32};
    for (int t = 0; t < 2; t++) {
        write_nii("bad.nii", &good, 24, ramp);
        char *b = vlt_read_file(path, &n);
        iot_put16((unsigned char *)b + 70, types[t], 0);
        assert_true(vlt_write_file(path, b, n));
        free(b);
        iot_file_error(path, "is not read");
    }
    /* a truncated header is no NIfTI at all */
    n = nii_header(h, &good);
    assert_true(vlt_write_file(path, h, 300));
    iot_file_error(path, NULL);
    /* a gzip stream cut in the middle */
    const char *gz = vlt_path("cut.nii.gz");
    int64_t dims[8] = {3, 40, 40, 40, 1, 1, 1, 1};
    nifti_image *nim = nifti_make_new_nim(dims, DT_INT16, 1);
    for (int v = 0; v < 64000; v++)
        ((int16_t *)nim->data)[v] = (int16_t)(v * 31);
    nifti_set_filenames(nim, gz, 0, 1);
    nifti_image_write(nim);
    nifti_image_free(nim);
    size_t len;
    char *all = vlt_read_file(gz, &len);
    assert_true(vlt_write_file(gz, all, len / 2));
    free(all);
    iot_file_error(gz, "ends after");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nifti1_both_orders),
        cmocka_unit_test(test_nifti2),
        cmocka_unit_test(test_vector_and_rgb),
        cmocka_unit_test(test_scaling_and_nan),
        cmocka_unit_test(test_large_mapped),
        cmocka_unit_test(test_written_by_nifticlib),
        cmocka_unit_test(test_out_of_memory),
        cmocka_unit_test(test_content_not_name),
        cmocka_unit_test(test_corrupt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#else

static void test_left_out(void **state)
{
    (void)state;
    nii s = {1, 0, {3, 4, 3, 2, 1, 1, 1, 1}, 4, 16, {0, 1, 1, 1}, 0, 0};
    (void)reals;
    (void)bytes;
    iot_file_error(write_nii("le.nii", &s, 24, ramp), "left out");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_left_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#endif
