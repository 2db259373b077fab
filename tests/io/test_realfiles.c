/*
 * test_realfiles.c - volumes made by other programs, fetched from Debian
 * packages at test time (fetch-debs.sh, cached in the build folder, never
 * committed), each checked against a reader that is not vlib's:
 *
 *   mricron-data              ch2.nii.gz (NIfTI-1, gzip)        nifti_tool
 *   insighttoolkit5-examples  KmeansTest_T1UCharRaw.nii.gz      nifti_tool
 *                             MetaImage .mha/.mhd (inline,      refread.py (numpy,
 *                             detached, zlib, 2 and 4 channels)  zlib)
 *                             NRRD .nhdr (detached raw)         teem-unu; refread.py
 *                                                               on the .mhd that
 *                                                               shares its data
 *   libvolpack1-dev           brainsmall.den                    refread.py
 *
 * and NRRD files teem-unu writes from the .nhdr (attached raw and gzip).
 * Without the network the download fails, and so do these tests.
 */
#include <unistd.h>

#include "iotest.h"

#define ITK "insighttoolkit5-examples/usr/share/doc/insighttoolkit5-examples/examples/Data/"
#define MRICRON "mricron-data/usr/share/mricron/templates/"
#define VOLPACK "libvolpack1-dev/usr/share/doc/libvolpack1-dev/examples/"

static char debs[600], source[600];

/* The fetched file `name` (below the cache folder); static buffer, 16
 * rotating slots. */
static const char *fetched(const char *name)
{
    static char buf[16][900];
    static int slot;
    char *p = buf[slot++ % 16];
    snprintf(p, sizeof buf[0], "%s/%s", debs, name);
    return p;
}

static int fetch(void **state)
{
    (void)state;
    const char *bin = getenv("VLIB_BINARY_DIR"), *src = getenv("VLIB_SOURCE_DIR");
    if (!bin || !src) {
        fprintf(stderr, "VLIB_BINARY_DIR and VLIB_SOURCE_DIR must be set (ctest sets them)\n");
        return -1;
    }
    snprintf(debs, sizeof debs, "%s/debs", bin);
    snprintf(source, sizeof source, "%s", src);
    char cmd[2000];
    snprintf(cmd, sizeof cmd, "sh '%s/tests/io/fetch-debs.sh' '%s' mricron-data libvolpack1-dev "
                              "insighttoolkit5-examples", source, debs);
    int st = system(cmd);
    if (st != 0) {
        fprintf(stderr, "fetch-debs.sh failed (status %d): the real files are not there\n", st);
        return -1;
    }
    return 0;
}

/* ---- NIfTI against nifti_tool --------------------------------------------- */

#ifdef VLIB_HAVE_NIFTI

/* nifti_tool's dim[0..7] and pixdim[0..7] of path */
static void nifti_tool_header(const char *path, long dim[8], double pixdim[8])
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "nifti_tool -disp_hdr -field dim -field pixdim -quiet -infiles '%s'",
             path);
    int st;
    char *out = iot_run(cmd, &st);
    assert_int_equal(st, 0);
    char *p = out, *end;
    for (int i = 0; i < 8; i++, p = end)
        dim[i] = strtol(p, &end, 10);
    for (int i = 0; i < 8; i++, p = end)
        pixdim[i] = strtod(p, &end);
    assert_true(p != out && dim[0] >= 3);
    free(out);
}

/* nifti_tool's values of the voxels (i, j, k), -1 meaning a whole axis,
 * compared with d's */
static void nifti_tool_voxels(const char *path, const vld_dataset *d, int i, int j, int k)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "nifti_tool -disp_ci %d %d %d 0 0 0 0 -quiet -infiles '%s'", i, j, k,
             path);
    int st;
    char *out = iot_run(cmd, &st);
    assert_int_equal(st, 0);
    const int *dim = d->store->dim;
    int n = 0;
    char *p = out, *end;
    for (int kk = k < 0 ? 0 : k; kk <= (k < 0 ? dim[2] - 1 : k); kk++)
        for (int jj = j < 0 ? 0 : j; jj <= (j < 0 ? dim[1] - 1 : j); jj++)
            for (int ii = i < 0 ? 0 : i; ii <= (i < 0 ? dim[0] - 1 : i); ii++, n++, p = end) {
                double v = strtod(p, &end);
                assert_true(end != p);
                if (vld_voxel(d, ii, jj, kk) != v)
                    fail_msg("%s voxel (%d,%d,%d): vlib %g, nifti_tool %g", path, ii, jj, kk,
                             vld_voxel(d, ii, jj, kk), v);
            }
    strtod(p, &end);
    assert_true(end == p);               /* nifti_tool gave no more values */
    assert_true(n > 0);
    free(out);
}

static void check_nifti(const char *path, vlenum type)
{
    int k;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(path, &k, format);
    assert_string_equal(format, "NIfTI-1, gzip");
    long dim[8];
    double pixdim[8];
    nifti_tool_header(path, dim, pixdim);
    iot_shape(d, k, (int)dim[1], (int)dim[2], (int)dim[3], 1, type, pixdim[1], pixdim[2],
              pixdim[3]);
    const int *n = d->store->dim;
    nifti_tool_voxels(path, d, -1, -1, n[2] / 2);        /* the middle slice */
    nifti_tool_voxels(path, d, -1, n[1] / 3, n[2] / 4);  /* a row */
    nifti_tool_voxels(path, d, n[0] / 2, -1, n[2] - 1);  /* a column */
    iot_free(d, k);
}

#endif

static void test_nifti(void **state)
{
    (void)state;
#ifdef VLIB_HAVE_NIFTI
    check_nifti(fetched(MRICRON "ch2.nii.gz"), VL_UINT8);
    check_nifti(fetched(ITK "KmeansTest_T1UCharRaw.nii.gz"), VL_INT16);
#else
    iot_file_error(fetched(MRICRON "ch2.nii.gz"), "left out of this build");
#endif
}

/* ---- .den and MetaImage against refread.py -------------------------------- */

/* Read each of the n files with refread.py and with vli_load; the
 * dimensions, channels, cells and every value must agree, and vlib must
 * name file i's format formats[i]. */
static void check_against_python(const char *const *files, const char *const *formats, int n)
{
    char cmd[8000];
    const char *out = vlt_path("ref");
    int len = snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s/tests/io/refread.py' '%s'", source,
                       out);
    for (int i = 0; i < n; i++)
        len += snprintf(cmd + len, sizeof cmd - (size_t)len, " '%s'", files[i]);
    int st;
    char *lines = iot_run(cmd, &st);
    assert_int_equal(st, 0);
    char *p = lines;
    for (int i = 0; i < n; i++) {
        int x, y, z, kk, used;
        double cx, cy, cz;
        assert_int_equal(sscanf(p, "%d %d %d %d %lf %lf %lf%n", &x, &y, &z, &kk, &cx, &cy, &cz, &used),
                         7);
        p += used;
        int k;
        char format[VLI_FORMAT];
        vld_dataset *d = iot_load(files[i], &k, format);
        assert_string_equal(format, formats[i]);
        iot_shape(d, k, x, y, z, kk, d->store->type, cx, cy, cz);
        char ref[700];
        snprintf(ref, sizeof ref, "%s.%d", out, i);
        size_t bytes;
        double *v = (double *)vlt_read_file(ref, &bytes);
        assert_non_null(v);
        size_t count = d->store->bytes / vli_type_size(d->store->type);
        assert_int_equal(bytes, count * sizeof *v);
        for (size_t m = 0; m < count; m++) {
            double w = v[m];
            if (!iot_little())
                iot_put((unsigned char *)&w, &v[m], 8, 0);
            if (isnan(w))
                w = 0;                  /* vlib reads NaN as 0 */
            if (vld_store_value(d->store, m) != w)
                fail_msg("%s value %zu: vlib %g, refread.py %g", files[i], m,
                         vld_store_value(d->store, m), w);
        }
        free(v);
        iot_free(d, k);
    }
    free(lines);
}

static void test_den_and_metaimage(void **state)
{
    (void)state;
    const char *files[] = {
        fetched(VOLPACK "brainsmall.den"),
        fetched(ITK "BrainProtonDensity3Slices.mha"),
        fetched(ITK "BayesianClassifierInitializerMemberships.mhd"),
        fetched(ITK "itkBrainSliceComplex.mha"),
        fetched(ITK "ResampleImageFilterInput2x3b.mha"),
        fetched(ITK "BrainProtonDensitySliceBorder20.mhd"),
        fetched(ITK "CorpusCallosumMeanShape.mha"),
    };
    const char *formats[] = {
        "VolPack .den (little-endian header)", "MetaImage, detached data",
        "MetaImage, detached data", "MetaImage", "MetaImage, detached data",
        "MetaImage, detached data", "MetaImage, compressed",
    };
#ifdef VLIB_HAVE_ZLIB
    check_against_python(files, formats, 7);
#else
    check_against_python(files, formats, 6);
    iot_file_error(files[6], "zlib was left out");
#endif
    /* brainsmall.den holds more than 1 MiB of densities: mapped */
    int k;
    vld_dataset *d = iot_load(files[0], &k, NULL);
    assert_int_equal(d->store->mapped, 1);
    iot_free(d, k);
}

/* ---- NRRD against teem-unu ------------------------------------------------- */

#ifdef VLIB_HAVE_TEEM

/* teem-unu's values of path (ASCII encoding), compared with d's */
static void check_unu_values(const char *path, const vld_dataset *d)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "teem-unu save -f nrrd -e ascii -i '%s' -o -", path);
    int st;
    char *out = iot_run(cmd, &st);
    assert_int_equal(st, 0);
    char *p = strstr(out, "\n\n");     /* the data follow the blank line */
    assert_non_null(p);
    size_t count = d->store->bytes / vli_type_size(d->store->type);
    char *end;
    for (size_t m = 0; m < count; m++, p = end) {
        double v = strtod(p, &end);
        assert_true(end != p);
        if (vld_store_value(d->store, m) != v)
            fail_msg("%s value %zu: vlib %g, unu %g", path, m, vld_store_value(d->store, m), v);
    }
    strtod(p, &end);
    assert_true(end == p);
    free(out);
}

#endif

static void test_nrrd(void **state)
{
    (void)state;
#ifdef VLIB_HAVE_TEEM
    const char *nhdr = fetched(ITK "BrainProtonDensitySliceBorder20.nhdr");
    const char *rotated = fetched(ITK "BrainProtonDensitySliceBorder20DirectionPlus30.nhdr");
    int k, km;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(nhdr, &k, format);
    assert_string_equal(format, "NRRD, raw, detached data");
    iot_shape(d, k, 221, 257, 1, 1, VL_UINT8, 1, 1, 1);
    check_unu_values(nhdr, d);
    /* the .mhd of the same data file (checked against refread.py) agrees */
    vld_dataset *m = iot_load(fetched(ITK "BrainProtonDensitySliceBorder20.mhd"), &km, NULL);
    assert_memory_equal(m->store->data, d->store->data, d->store->bytes);
    iot_free(m, km);
    iot_free(d, k);
    /* rotated space directions of unit length: cells of 1 */
    d = iot_load(rotated, &k, NULL);
    iot_shape(d, k, 221, 257, 1, 1, VL_UINT8, 1, 1, 1);
    check_unu_values(rotated, d);
    iot_free(d, k);
    /* files teem writes: attached raw and gzip data */
    const char *encodings[] = {"raw", "gzip"};
    for (int e = 0; e < 2; e++) {
        const char *out = vlt_path(e ? "unu-gzip.nrrd" : "unu-raw.nrrd");
        char cmd[2000], want[VLI_FORMAT];
        snprintf(cmd, sizeof cmd, "teem-unu save -f nrrd -e %s -i '%s' -o '%s'", encodings[e], nhdr,
                 out);
        assert_int_equal(system(cmd), 0);
        d = iot_load(out, &k, format);
        snprintf(want, sizeof want, "NRRD, %s", encodings[e]);
        assert_string_equal(format, want);
        check_unu_values(nhdr, d);
        iot_free(d, k);
    }
#else
    iot_file_error(fetched(ITK "BrainProtonDensitySliceBorder20.nhdr"), "left out of this build");
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nifti),
        cmocka_unit_test(test_den_and_metaimage),
        cmocka_unit_test(test_nrrd),
    };
    return cmocka_run_group_tests(tests, fetch, NULL);
}
