/*
 * test_meta.c - MetaImage volumes (io/meta.c): .mha with the data in the
 * file and .mhd with a detached raw file, both byte orders, header skips,
 * several channels, zlib-compressed data (with a NaN), a header that
 * starts with any key, large files that must be mapped, and corrupt
 * headers and data.
 */
#include "iotest.h"

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

static double ramp(size_t n) { return (double)((long)(n * 29 % 3000) - 1500); }

/* count int16 values ramp(n) in byte order big */
static unsigned char *shorts(size_t count, int big)
{
    unsigned char *b = malloc(count * 2);
    for (size_t n = 0; n < count; n++)
        iot_put16(b + 2 * n, (int)ramp(n), big);
    return b;
}

static void check_shorts(const vld_dataset *d, int k)
{
    const vld_store *s = d->store;
    size_t count = (size_t)s->dim[0] * (size_t)s->dim[1] * (size_t)s->dim[2] * (size_t)k;
    for (size_t n = 0; n < count; n++)
        assert_true(vld_store_value(s, n) == ramp(n));
}

static void test_local(void **state)
{
    (void)state;
    for (int big = 0; big <= 1; big++) {
        char header[400];
        snprintf(header, sizeof header,
                 "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                 "BinaryDataByteOrderMSB = %s\nCompressedData = False\n"
                 "TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 0 0 0\n"
                 "ElementSpacing = 0.5 1.25 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
                 "ElementDataFile = LOCAL\n", big ? "True" : "False");
        unsigned char *data = shorts(24, big);
        const char *path = vlt_path("local.mha");
        iot_write(path, header, data, 48);
        free(data);
        int k;
        char format[VLI_FORMAT];
        vld_dataset *d = iot_load(path, &k, format);
        assert_string_equal(format, "MetaImage");
        iot_shape(d, k, 4, 3, 2, 1, VL_INT16, 0.5, 1.25, 3);
        check_shorts(d, 1);
        iot_free(d, k);
    }
}

static void test_detached(void **state)
{
    (void)state;
    /* ElementByteOrderMSB, a header skip in the data file, NDims 2, a
     * header that starts with NDims (as ITK's examples do) */
    unsigned char raw[10 + 40];
    memset(raw, '#', 10);
    unsigned char *v = shorts(20, 1);
    memcpy(raw + 10, v, 40);
    free(v);
    assert_true(vlt_write_file(vlt_path("det.raw"), raw, sizeof raw));
    const char *path = vlt_path("det.mhd");
    iot_write(path, "NDims = 2\nDimSize = 5 4\nElementSize = 2 4\nElementType = MET_SHORT\n"
                    "ElementByteOrderMSB = True\nHeaderSize = 10\nElementDataFile = det.raw\n",
              NULL, 0);
    int k;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(path, &k, format);
    assert_string_equal(format, "MetaImage, detached data");
    iot_shape(d, k, 5, 4, 1, 1, VL_INT16, 2, 4, 1);
    check_shorts(d, 1);
    iot_free(d, k);
    /* HeaderSize -1: the data are the file's last bytes */
    iot_write(path, "NDims = 2\nDimSize = 5 4\nElementType = MET_SHORT\n"
                    "ElementByteOrderMSB = True\nHeaderSize = -1\nElementDataFile = det.raw\n",
              NULL, 0);
    d = iot_load(path, &k, NULL);
    iot_shape(d, k, 5, 4, 1, 1, VL_INT16, 1, 1, 1);
    check_shorts(d, 1);
    iot_free(d, k);
}

static void test_channels_and_types(void **state)
{
    (void)state;
    unsigned char data[2 * 3 * 3];
    for (int i = 0; i < 18; i++)
        data[i] = (unsigned char)(i * 11);
    const char *path = vlt_path("rgb.mha");
    iot_write(path, "ObjectType = Image\nNDims = 2\nDimSize = 3 2\n"
                    "ElementNumberOfChannels = 3\nElementType = MET_UCHAR_ARRAY\n"
                    "ElementDataFile = LOCAL\n", data, sizeof data);
    int k;
    vld_dataset *d = iot_load(path, &k, NULL);
    iot_shape(d, k, 3, 2, 1, 3, VL_UINT8, 1, 1, 1);
    for (int v = 0; v < 6; v++)
        for (int c = 0; c < 3; c++)
            assert_true(vld_voxel(&d[c], v % 3, v / 3, 0) == (v * 3 + c) * 11);
    iot_free(d, k);
    /* every type */
    static const struct { const char *name; vlenum type; } types[] = {
        {"MET_CHAR", VL_INT8}, {"MET_UCHAR", VL_UINT8}, {"MET_SHORT", VL_INT16},
        {"MET_USHORT", VL_UINT16}, {"met_int", VL_INT32}, {"MET_UINT", VL_UINT32},
        {"MET_FLOAT", VL_FLOAT}, {"MET_DOUBLE", VL_DOUBLE},
    };
    unsigned char zeros[16] = {0};
    for (size_t t = 0; t < sizeof types / sizeof types[0]; t++) {
        char header[200];
        snprintf(header, sizeof header, "NDims = 1\nDimSize = 2\nElementType = %s\n"
                                        "ElementDataFile = LOCAL\n", types[t].name);
        iot_write(path, header, zeros, 2 * vli_type_size(types[t].type));
        d = iot_load(path, &k, NULL);
        iot_shape(d, k, 2, 1, 1, 1, types[t].type, 1, 1, 1);
        iot_free(d, k);
    }
}

#ifdef VLIB_HAVE_ZLIB
static void test_compressed(void **state)
{
    (void)state;
    float v[24];
    unsigned char data[96];
    for (int i = 0; i < 24; i++) {
        v[i] = i == 7 ? NAN : (float)(i * 0.5 - 3);
        iot_putf(data + 4 * i, v[i], 0);
    }
    unsigned char packed[256];
    uLongf n = sizeof packed;
    assert_int_equal(compress2(packed, &n, data, sizeof data, 9), Z_OK);
    char header[300];
    snprintf(header, sizeof header,
             "ObjectType = Image\nNDims = 3\nCompressedData = True\nCompressedDataSize = %lu\n"
             "DimSize = 2 3 4\nElementSpacing = 1 1 0.5\nElementType = MET_FLOAT\n"
             "ElementDataFile = LOCAL\n", (unsigned long)n);
    const char *path = vlt_path("z.mha");
    iot_write(path, header, packed, n);
    int k;
    char format[VLI_FORMAT];
    vld_dataset *d = iot_load(path, &k, format);
    assert_string_equal(format, "MetaImage, compressed");
    iot_shape(d, k, 2, 3, 4, 1, VL_FLOAT, 1, 1, 0.5);
    for (int i = 0; i < 24; i++)
        assert_true(vld_store_value(d->store, (size_t)i) == (i == 7 ? 0 : v[i]));
    iot_free(d, k);
    /* detached, no CompressedDataSize: the stream runs to the file's end */
    assert_true(vlt_write_file(vlt_path("z.zraw"), packed, n));
    path = vlt_path("z.mhd");
    iot_write(path, "NDims = 3\nCompressedData = True\nDimSize = 2 3 4\nElementType = MET_FLOAT\n"
                    "ElementDataFile = z.zraw\n", NULL, 0);
    d = iot_load(path, &k, format);
    assert_string_equal(format, "MetaImage, detached data, compressed");
    assert_true(vld_store_value(d->store, 23) == v[23]);
    iot_free(d, k);
    /* the stream holds fewer or more voxels than the header says, or is
     * cut short, or is not zlib at all */
    iot_write(path, "NDims = 3\nCompressedData = True\nDimSize = 2 3 5\nElementType = MET_FLOAT\n"
                    "ElementDataFile = z.zraw\n", NULL, 0);
    iot_file_error(path, "end after 96 of 120");
    iot_write(path, "NDims = 3\nCompressedData = True\nDimSize = 2 3 3\nElementType = MET_FLOAT\n"
                    "ElementDataFile = z.zraw\n", NULL, 0);
    iot_file_error(path, "hold more than 72");
    assert_true(vlt_write_file(vlt_path("z.zraw"), packed, n - 6));
    iot_write(path, "NDims = 3\nCompressedData = True\nDimSize = 2 3 4\nElementType = MET_FLOAT\n"
                    "ElementDataFile = z.zraw\n", NULL, 0);
    iot_file_error(path, "compressed data");
    assert_true(vlt_write_file(vlt_path("z.zraw"), data, sizeof data));
    iot_file_error(path, "corrupt");
}
#endif

static void test_large_mapped(void **state)
{
    (void)state;
    /* 2 MiB of native int16 data; the header's length decides whether
     * they are aligned, and so mapped: padded to an even length by a
     * comment, then to an odd one */
    size_t count = 128 * 128 * 64;
    unsigned char *data = shorts(count, !iot_little());
    for (int pad = 0; pad < 2; pad++) {
        char header[300];
        snprintf(header, sizeof header, "Comment = x\nNDims = 3\nDimSize = 128 128 64\n"
                                        "ElementType = MET_SHORT\nBinaryDataByteOrderMSB = %s\n"
                                        "ElementDataFile = LOCAL\n", iot_little() ? "False" : "True");
        if (strlen(header) % 2 != (size_t)pad)
            memmove(header + 11, header + 10, strlen(header + 10) + 1);  /* "x" -> "xx" */
        assert_int_equal(strlen(header) % 2, pad);
        const char *path = vlt_path("large.mha");
        iot_write(path, header, data, count * 2);
        int k;
        vld_dataset *d = iot_load(path, &k, NULL);
        assert_int_equal(d->store->mapped, !pad);
        check_shorts(d, 1);
        iot_free(d, k);
    }
    free(data);
}

static void test_out_of_memory(void **state)
{
    (void)state;
    iot_out_of_memory(vlt_path("rgb.mha"));
    iot_out_of_memory(vlt_path("det.mhd"));
#ifdef VLIB_HAVE_ZLIB
    iot_out_of_memory(vlt_path("z.mha"));
#endif
}

static void test_corrupt(void **state)
{
    (void)state;
    static const struct { const char *header; const char *reason; } bad[] = {
        {"ObjectType = Image\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
         "NDims"},
        {"NDims = 4\nDimSize = 1 1 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
         "NDims 4"},
        {"NDims = 3\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
         "DimSize"},
        {"NDims = 2\nDimSize = 2 -2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
         "DimSize"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_LONG_LONG\nElementDataFile = LOCAL\n",
         "ElementType"},
        {"NDims = 2\nDimSize = 2 2\nElementDataFile = LOCAL\n", "ElementType"},
        {"NDims = 2\nDimSize = 2 2\nElementSpacing = 1 0\nElementType = MET_UCHAR\n"
         "ElementDataFile = LOCAL\n", "ElementSpacing"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nBinaryData = False\n"
         "ElementDataFile = LOCAL\n", "ASCII"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nBinaryDataByteOrderMSB = maybe\n"
         "ElementDataFile = LOCAL\n", "byte order"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = LIST\n", "LIST"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = s%03d.raw 1 2 1\n",
         "%03d"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = nothere.raw\n",
         "nothere.raw"},
        {"NDims = 2\nDimSize = 20 20\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
         "too short"},
        {"ObjectType = Mesh\nNDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\n"
         "ElementDataFile = LOCAL\n", "Mesh"},
        {"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\n", "line 4 is not 'Key = value'"},
        {"NDims = 2\nDimSize 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
         "Key = value"},
    };
    const char *path = vlt_path("bad.mha");
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        iot_write(path, bad[i].header, "abcd", 4);
        iot_file_error(path, bad[i].reason);
    }
    iot_write(path, "NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\n", NULL, 0);
    iot_file_error(path, "without ElementDataFile");
    /* a line longer than any header line */
    char *longer = malloc(5000);
    memset(longer, 'x', 4999);
    memcpy(longer, "NDims = 2\nComment = ", 20);
    longer[4999] = 0;
    iot_write(path, longer, NULL, 0);
    free(longer);
    iot_file_error(path, "too long");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_local),
        cmocka_unit_test(test_detached),
        cmocka_unit_test(test_channels_and_types),
#ifdef VLIB_HAVE_ZLIB
        cmocka_unit_test(test_compressed),
#endif
        cmocka_unit_test(test_large_mapped),
        cmocka_unit_test(test_out_of_memory),
        cmocka_unit_test(test_corrupt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
