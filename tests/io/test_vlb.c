/*
 * test_vlb.c - the VLB reader and writer (io/vlb.c) and vli_load: round
 * trips of every type, byte order and channel count checked against the
 * bytes on disk; hand-written headers (comments, optional entries left
 * out, data that looks like text); corrupt, truncated and overflowing
 * headers; failed writes that must leave an earlier file intact; writes
 * that replace a file, a FIFO or a symbolic link whole and keep nothing
 * of it open.
 */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fault/fault.h"
#include "testutil.h"
#include "io/io.h"
#include "util/util.h"

static const vlenum types[] = {VL_UINT8, VL_INT8, VL_UINT16, VL_INT16,
                               VL_UINT32, VL_INT32, VL_FLOAT, VL_DOUBLE};

static int little_endian(void)
{
    const uint16_t one = 1;
    return *(const unsigned char *)&one == 1;
}

/* A value for index n of type t that uses every byte of the type. */
static double pattern(vlenum t, size_t n)
{
    switch (t) {
    case VL_UINT8: return (double)((n * 37 + 11) % 256);
    case VL_INT8: return (double)((long)((n * 37 + 11) % 256) - 128);
    case VL_UINT16: return (double)((n * 40503u + 7) % 65536);
    case VL_INT16: return (double)((long)((n * 40503u + 7) % 65536) - 32768);
    case VL_UINT32: return (double)(uint32_t)(n * 2654435761u + 12345);
    case VL_INT32: return (double)((int64_t)(uint32_t)(n * 2654435761u + 12345) - 2147483648LL);
    case VL_FLOAT: return (float)(n * 0.37 - 5.5);
    default: return n * 0.1234567890123 - 3.25;
    }
}

/* count values of pattern(t) in native byte order (malloc'd) */
static void *make_data(vlenum t, size_t count)
{
    size_t size = vli_type_size(t);
    unsigned char *b = malloc(count * size);
    for (size_t n = 0; n < count; n++) {
        double v = pattern(t, n);
        switch (t) {
        case VL_UINT8: ((uint8_t *)b)[n] = (uint8_t)v; break;
        case VL_INT8: ((int8_t *)b)[n] = (int8_t)v; break;
        case VL_UINT16: ((uint16_t *)b)[n] = (uint16_t)v; break;
        case VL_INT16: ((int16_t *)b)[n] = (int16_t)v; break;
        case VL_UINT32: ((uint32_t *)b)[n] = (uint32_t)v; break;
        case VL_INT32: ((int32_t *)b)[n] = (int32_t)v; break;
        case VL_FLOAT: ((float *)b)[n] = (float)v; break;
        default: ((double *)b)[n] = v; break;
        }
    }
    return b;
}

static void free_all(vld_dataset *d, int k)
{
    for (int c = 0; c < k; c++)
        vld_store_release(d[c].store);
    vl_free(d);
}

/* vli_load must fail with ERR_FILEERROR and leave its outputs alone */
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

static vld_dataset *load_ok(const char *path, int *k)
{
    vld_dataset *d = NULL;
    char why[VLI_WHY] = "";
    vlenum e = vli_load(path, &d, k, why);
    if (e != ERR_OK)
        fail_msg("vli_load(%s): %d %s", path, e, why);
    return d;
}

/* a file made of a header string and n data bytes */
static void write_with_data(const char *path, const char *header, const void *data, size_t n)
{
    size_t hl = strlen(header);
    unsigned char *b = malloc(hl + n);
    memcpy(b, header, hl);
    memcpy(b + hl, data, n);
    assert_true(vlt_write_file(path, b, hl + n));
    free(b);
}

/* ---- round trips ---------------------------------------------------------- */

static void round_trip(vlenum type, vlenum endian, int k, int optional)
{
    vli_vlb h = {{5, 4, 3}, k, type, endian, {0.1, 1.0 / 3, 3.25}, -1.0 / 7, 7, 0.25, 4,
                 optional, optional};
    size_t count = 5 * 4 * 3 * (size_t)k, size = vli_type_size(type);
    void *data = make_data(type, count);
    char why[VLI_WHY] = "";
    const char *path = vlt_path("rt.vlb");
    assert_int_equal(vli_vlb_write(path, &h, data, why), ERR_OK);

    /* the bytes on disk are the values in the byte order asked for */
    size_t n;
    unsigned char *file = (unsigned char *)vlt_read_file(path, &n);
    assert_non_null(file);
    assert_true(n > count * size);
    assert_memory_equal(file, "VLIB.1\n", 7);
    const unsigned char *raw = file + n - count * size, *nat = data;
    int swap = (endian == VL_LITTLE) != little_endian();
    for (size_t v = 0; v < count; v++)
        for (size_t b = 0; b < size; b++)
            assert_int_equal(raw[v * size + b], nat[v * size + (swap ? size - 1 - b : b)]);
    free(file);

    int kk = 0;
    vld_dataset *d = load_ok(path, &kk);
    assert_int_equal(kk, k);
    for (int c = 0; c < k; c++) {
        const vld_store *s = d[c].store;
        assert_ptr_equal(s, d[0].store);
        assert_int_equal(s->refs, k);
        assert_int_equal(d[c].channel, c);
        assert_int_equal(s->type, type);
        assert_int_equal(s->k, k);
        assert_int_equal(s->dim[0], 5);
        assert_int_equal(s->dim[1], 4);
        assert_int_equal(s->dim[2], 3);
        double lo = INFINITY, hi = -INFINITY;
        for (int z = 0; z < 3; z++)
            for (int y = 0; y < 4; y++)
                for (int x = 0; x < 5; x++) {
                    double want = pattern(type, (size_t)(((z * 4 + y) * 5 + x) * k + c));
                    assert_true(vld_voxel(&d[c], x, y, z) == want);
                    lo = fmin(lo, want);
                    hi = fmax(hi, want);
                }
        if (optional) {
            /* written exactly (%.17g) */
            assert_true(d[c].cell[0] == 0.1 && d[c].cell[1] == 1.0 / 3 && d[c].cell[2] == 3.25);
            assert_true(d[c].min == -1.0 / 7 && d[c].max == 7);
            assert_true(d[c].nmin == 0.25 && d[c].nmax == 4);
        } else {
            /* absent: cells 1, range of this channel's data, normalise [0,1] */
            assert_true(d[c].cell[0] == 1 && d[c].cell[1] == 1 && d[c].cell[2] == 1);
            assert_true(d[c].min == lo && d[c].max == hi);
            assert_true(d[c].nmin == 0 && d[c].nmax == 1);
        }
    }
    free_all(d, kk);
    free(data);
}

static void test_round_trips(void **state)
{
    (void)state;
    const vlenum orders[2] = {VL_BIG, VL_LITTLE};
    for (int t = 0; t < 8; t++)
        for (int o = 0; o < 2; o++)
            for (int k = 1; k <= 3; k += 2)
                for (int opt = 0; opt < 2; opt++)
                    round_trip(types[t], orders[o], k, opt);
}

static void test_header_written(void **state)
{
    (void)state;
    /* a range without cells still writes cells, so entries stay in place */
    vli_vlb h = {{2, 1, 1}, 1, VL_INT16, VL_BIG, {0, 0, 0}, -2, 3, 0, 1, 0, 1};
    int16_t data[2] = {-2, 3};
    const char *path = vlt_path("hdr.vlb");
    assert_int_equal(vli_vlb_write(path, &h, data, NULL), ERR_OK);
    size_t n;
    char *file = vlt_read_file(path, &n);
    const char want[] = "VLIB.1\n2 1 1\n1\nint16\nbig\n1 1 1\n-2 3\n0 1\n\xff\xfe\x00\x03";
    assert_int_equal(n, sizeof want - 1);
    assert_memory_equal(file, want, n);
    free(file);
}

static void test_hand_written_big_endian(void **state)
{
    (void)state;
    /* independent of the writer: int16 and float in big-endian bytes */
    const unsigned char i16[] = {0x01, 0x02, 0xff, 0xfe, 0x80, 0x00, 0x7f, 0xff};
    write_with_data(vlt_path("be16.vlb"), "VLIB.1\n2 2 1\n1\nint16\nbig\n", i16, sizeof i16);
    int k;
    vld_dataset *d = load_ok(vlt_path("be16.vlb"), &k);
    assert_true(vld_voxel(d, 0, 0, 0) == 258 && vld_voxel(d, 1, 0, 0) == -2);
    assert_true(vld_voxel(d, 0, 1, 0) == -32768 && vld_voxel(d, 1, 1, 0) == 32767);
    assert_true(d->min == -32768 && d->max == 32767);
    free_all(d, k);

    const unsigned char f32[] = {0x3f, 0xc0, 0x00, 0x00, 0xc1, 0x20, 0x00, 0x00}; /* 1.5, -10 */
    write_with_data(vlt_path("bef.vlb"), "VLIB.1\n1 1 1\n2\nfloat\nbig\n", f32, sizeof f32);
    d = load_ok(vlt_path("bef.vlb"), &k);
    assert_int_equal(k, 2);
    assert_true(vld_voxel(&d[0], 0, 0, 0) == 1.5 && vld_voxel(&d[1], 0, 0, 0) == -10);
    assert_true(d[0].min == 1.5 && d[0].max == 1.5 && d[1].min == -10 && d[1].max == -10);
    free_all(d, k);

    const unsigned char u32le[] = {0x04, 0x03, 0x02, 0x01};
    write_with_data(vlt_path("le32.vlb"), "VLIB.1\n1 1 1\n1\nuint32\nlittle\n", u32le, 4);
    d = load_ok(vlt_path("le32.vlb"), &k);
    assert_true(vld_voxel(d, 0, 0, 0) == 0x01020304);
    free_all(d, k);
}

/* ---- header text ---------------------------------------------------------- */

static const unsigned char four[4] = {10, 20, 30, 40};

/* load a 2x2x1 uint8 file with this header and check what it says */
static void check_header(const char *header, const double cell[3], const double range[2],
                         const double nrange[2])
{
    const char *path = vlt_path("h.vlb");
    write_with_data(path, header, four, 4);
    int k;
    vld_dataset *d = load_ok(path, &k);
    assert_int_equal(k, 1);
    assert_true(vld_voxel(d, 0, 0, 0) == 10 && vld_voxel(d, 1, 1, 0) == 40);
    for (int a = 0; a < 3; a++)
        assert_true(d->cell[a] == cell[a]);
    assert_true(d->min == range[0] && d->max == range[1]);
    assert_true(d->nmin == nrange[0] && d->nmax == nrange[1]);
    free_all(d, k);
}

static void test_comments(void **state)
{
    (void)state;
    const double cell[3] = {1, 2, 3}, r[2] = {0, 255}, nr[2] = {-1, 1};
    check_header("# made by hand\n#\nVLIB.1\n# dims next\n2 2 1\n  # indented\n\n1\n"
                 "#type\nuint8\n# a very long comment line ......................................"
                 "......................................................................."
                 ".......................................................................\n"
                 "little\n#cells\n1 2 3\n\t\n0 255\n# normalise\n-1 1\n# last words\n#\n",
                 cell, r, nr);
    /* CRLF line ends and blanks around the values */
    check_header("VLIB.1\r\n  2 2\t1 \r\n1\r\nUINT8\r\nLittle\r\n1 2 3\r\n0 255\r\n-1 1\r\n",
                 cell, r, nr);
}

static void test_optional_entries(void **state)
{
    (void)state;
    const double one[3] = {1, 1, 1}, cell[3] = {0.5, 0.25, 4};
    const double data_range[2] = {10, 40}, r[2] = {-5, 100}, unit_range[2] = {0, 1};
    const double nr[2] = {2, 3};
    check_header("VLIB.1\n2 2 1\n1\nuint8\nbig\n.5 .25 4\n-5 100\n2 3\n", cell, r, nr);
    check_header("VLIB.1\n2 2 1\n1\nuint8\nbig\n.5 .25 4\n-5 100\n", cell, r, unit_range);
    check_header("VLIB.1\n2 2 1\n1\nuint8\nbig\n.5 .25 4\n", cell, data_range, unit_range);
    check_header("VLIB.1\n2 2 1\n1\nuint8\nbig\n", one, data_range, unit_range);
    /* cells left out, range given: told apart by the number of values */
    check_header("VLIB.1\n2 2 1\n1\nuint8\nbig\n-5 100\n2 3\n", one, r, nr);
    check_header("VLIB.1\n2 2 1\n1\nuint8\nbig\n-5 100\n", one, r, unit_range);
}

static void test_data_is_the_tail(void **state)
{
    (void)state;
    /* data bytes that read like an optional entry stay data */
    const char *path = vlt_path("tail.vlb");
    write_with_data(path, "VLIB.1\n4 1 1\n1\nuint8\nlittle\n", "2 3\n", 4);
    int k;
    vld_dataset *d = load_ok(path, &k);
    assert_true(vld_voxel(d, 0, 0, 0) == '2' && vld_voxel(d, 3, 0, 0) == '\n');
    assert_true(d->nmin == 0 && d->nmax == 1 && d->cell[0] == 1);
    free_all(d, k);
    /* comment lines between the header and the data */
    write_with_data(path, "VLIB.1\n4 1 1\n1\nuint8\nlittle\n# one\n# two\n\n", "\n\n#x", 4);
    d = load_ok(path, &k);
    assert_true(vld_voxel(d, 0, 0, 0) == '\n' && vld_voxel(d, 2, 0, 0) == '#');
    assert_true(d->min == '\n' && d->max == 'x');
    free_all(d, k);
}

static void test_large_file_mapped(void **state)
{
    (void)state;
    /* 1 MiB of native-order data: the store maps the file */
    vli_vlb h = {{128, 128, 64}, 1, VL_UINT8, VL_LITTLE, {1, 1, 1}, 0, 0, 0, 1, 0, 0};
    size_t count = 128 * 128 * 64;
    void *data = make_data(VL_UINT8, count);
    const char *path = vlt_path("big.vlb");
    assert_int_equal(vli_vlb_write(path, &h, data, NULL), ERR_OK);
    int k;
    vld_dataset *d = load_ok(path, &k);
    assert_int_equal(d->store->mapped, 1);
    assert_int_equal(d->store->bytes, count);
    assert_memory_equal(d->store->data, data, count);
    assert_true(d->min == 0 && d->max == 255);
    /* its pad: the rest of the mapping's last page (the values end with the
     * file), which may be read */
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    size_t page = (size_t)sysconf(_SC_PAGESIZE);
    assert_int_equal(d->store->pad, (page - (size_t)st.st_size % page) % page);
    for (size_t i = 0; i < d->store->pad; i++)
        assert_int_equal(((const unsigned char *)d->store->data)[count + i], 0);   /* past the file */
    free_all(d, k);
    /* the other byte order is read and swapped, not mapped */
    h.type = VL_UINT16;
    h.dim[2] = 32;
    h.endian = little_endian() ? VL_BIG : VL_LITTLE;
    free(data);
    data = make_data(VL_UINT16, count / 2);
    assert_int_equal(vli_vlb_write(path, &h, data, NULL), ERR_OK);
    d = load_ok(path, &k);
    assert_int_equal(d->store->mapped, 0);
    assert_int_equal(d->store->pad, VLD_STORE_PAD);   /* vld_store_new's */
    assert_memory_equal(d->store->data, data, count);
    free_all(d, k);
    free(data);
}

/* ---- bad files -------------------------------------------------------------- */

static void test_corrupt_headers(void **state)
{
    (void)state;
    /* each header is followed by the 4 bytes a 2x2x1 uint8 file would hold */
    const char *bad[] = {
        "VLIB.2\n2 2 1\n1\nuint8\nbig\n",
        "vlib.1\n2 2 1\n1\nuint8\nbig\n",
        "VLIB.1 x\n2 2 1\n1\nuint8\nbig\n",
        "VLIB.1\n1\nuint8\nbig\n",               /* missing dims */
        "VLIB.1\n4\n1\nuint8\nbig\n",
        "VLIB.1\n2 2\n1\nuint8\nbig\n",
        "VLIB.1\n2 2 1 1\n1\nuint8\nbig\n",
        "VLIB.1\n2 0 2\n1\nuint8\nbig\n",        /* zero */
        "VLIB.1\n-2 -2 1\n1\nuint8\nbig\n",      /* negative */
        "VLIB.1\n2 x 1\n1\nuint8\nbig\n",
        "VLIB.1\n2 2.0 1\n1\nuint8\nbig\n",
        "VLIB.1\n2 2 1\n0\nuint8\nbig\n",        /* k = 0 */
        "VLIB.1\n2 2 1\n-1\nuint8\nbig\n",
        "VLIB.1\n2 2 1\n1\nuint64\nbig\n",       /* unknown type */
        "VLIB.1\n2 2 1\n1\nchar\nbig\n",
        "VLIB.1\n2 2 1\n1\nuint8\nmiddle\n",     /* unknown byte order */
        "VLIB.1\n2 2 1\n1\nuint8\n",             /* no byte order */
        "VLIB.1\n2 2 1\n1\nuint8\nbig\nhello\n",
        "VLIB.1\n2 2 1\n1\nuint8\nbig\n1 1\n2 2\n3 3\n",
        "VLIB.1\n2 2 1\n1\nuint8\nbig\n1 1 1 1\n",
        "VLIB.1\n2 2 1\n1\nuint8\nbig\n0 1 1\n",        /* cell not positive */
        "VLIB.1\n2 2 1\n1\nuint8\nbig\n1 1 1\n5 1\n",   /* min > max */
        "VLIB.1\n2 2 1\n1\nuint8\nbig\n1 1 1\nnan 1\n",
        "VLIB.1\n2 2 1\n1\nuint8\nbig\n1 1 1\n0 1\n0 1\n1 2 3\n",
        "VLIB.1\n2 2 1\n1\nuint8\nbig",                 /* last line runs into the data */
        "",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_with_data(vlt_path("bad.vlb"), bad[i], four, 4);
        expect_file_error(vlt_path("bad.vlb"));
    }
    /* no data at all would fit a zero count */
    const char *empty[] = {
        "VLIB.1\n2 0 2\n1\nuint8\nbig\n",
        "VLIB.1\n2 2 2\n0\nuint8\nbig\n",
    };
    for (size_t i = 0; i < sizeof empty / sizeof empty[0]; i++) {
        write_with_data(vlt_path("bad.vlb"), empty[i], four, 0);
        expect_file_error(vlt_path("bad.vlb"));
    }
}

static void test_truncated(void **state)
{
    (void)state;
    vli_vlb h = {{8, 8, 8}, 1, VL_FLOAT, VL_LITTLE, {1, 1, 1}, 0, 0, 0, 1, 0, 0};
    void *data = make_data(VL_FLOAT, 512);
    const char *path = vlt_path("trunc.vlb");
    assert_int_equal(vli_vlb_write(path, &h, data, NULL), ERR_OK);
    size_t n;
    char *file = vlt_read_file(path, &n);
    const size_t cuts[] = {1, 3, 1024, 2048 - 1, 2048, n - 10, n - 1, n};
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        assert_true(vlt_write_file(path, file, n - cuts[i]));
        expect_file_error(path);
    }
    /* a byte too many puts the data's first byte into the header */
    char *more = malloc(n + 1);
    memcpy(more, file, n);
    more[n] = 'z';
    assert_true(vlt_write_file(path, more, n + 1));
    expect_file_error(path);
    free(more);
    free(file);
    free(data);
}

static void test_overflow_and_missing(void **state)
{
    (void)state;
    write_with_data(vlt_path("ovf.vlb"), "VLIB.1\n2147483647 2147483647 2147483647\n8\ndouble\nbig\n",
                    four, 4);
    expect_file_error(vlt_path("ovf.vlb"));
    write_with_data(vlt_path("ovf.vlb"), "VLIB.1\n65536 65536 65536\n65536\nuint8\nbig\n", four, 4);
    expect_file_error(vlt_path("ovf.vlb"));
    /* no overflow, but far more data than the file holds */
    write_with_data(vlt_path("ovf.vlb"), "VLIB.1\n1000 1000 1000\n1\nuint8\nbig\n", four, 4);
    expect_file_error(vlt_path("ovf.vlb"));
    write_with_data(vlt_path("ovf.vlb"), "VLIB.1\n99999999999 1 1\n1\nuint8\nbig\n", four, 4);
    expect_file_error(vlt_path("ovf.vlb"));
    expect_file_error(vlt_path("no-such-file.vlb"));
    expect_file_error(vlt_dir());   /* a folder */
    /* unknown content */
    assert_true(vlt_write_file(vlt_path("junk.bin"), "\x01\x02\x03garbage", 10));
    expect_file_error(vlt_path("junk.bin"));
    assert_true(vlt_write_file(vlt_path("empty.bin"), "", 0));
    expect_file_error(vlt_path("empty.bin"));
}

/* ---- memory and failed writes ---------------------------------------------- */

/* no temporary file left in the scratch folder */
static void test_out_of_memory(void **state)
{
    (void)state;
    vli_vlb h = {{4, 4, 4}, 3, VL_DOUBLE, little_endian() ? VL_BIG : VL_LITTLE,
                 {1, 1, 1}, 0, 0, 0, 1, 0, 0};
    void *data = make_data(VL_DOUBLE, 4 * 4 * 4 * 3);
    const char *path = vlt_path("oom.vlb");
    assert_true(vlt_write_file(path, "old", 3));
    /* every allocation of a write fails in turn; the old file survives */
    long n = 1;
    for (;; n++) {
        vl_alloc_fail_at(n);
        vlenum e = vli_vlb_write(path, &h, data, NULL);
        vl_alloc_fail_at(0);
        if (e == ERR_OK)
            break;
        assert_int_equal(e, ERR_INSUFFICIENTMEMORY);
        size_t len;
        char *old = vlt_read_file(path, &len);
        assert_true(len == 3 && memcmp(old, "old", 3) == 0);
        free(old);
        flt_no_temporaries(vlt_dir());
    }
    assert_true(n > 1);
    /* and of a read */
    int k = -1, reads = 0;
    vld_dataset *d = NULL;
    for (n = 1;; n++) {
        vl_alloc_fail_at(n);
        vlenum e = vli_load(path, &d, &k, NULL);
        vl_alloc_fail_at(0);
        if (e == ERR_OK)
            break;
        assert_int_equal(e, ERR_INSUFFICIENTMEMORY);
        assert_null(d);
        reads++;
    }
    assert_true(reads >= 2);
    assert_int_equal(k, 3);
    assert_true(vld_voxel(&d[2], 3, 3, 3) == pattern(VL_DOUBLE, 4 * 4 * 4 * 3 - 1));
    free_all(d, k);
    free(data);
}

/* Descriptors the process has open (Linux: /proc/self/fd; -1 without). */
static int open_fds(void)
{
    DIR *d = opendir("/proc/self/fd");
    if (!d)
        return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += e->d_name[0] != '.';
    closedir(d);
    return n;
}

/* Each write replaces what is at its path whole: the file written before
 * (three times over), a FIFO (not waited for: nothing reads it) and a
 * symbolic link (the link itself, what it names left as it was).  What
 * each replaced is held open only until a helper thread closes it
 * (io/atomic.c): once it has closed all it was given, here and in the
 * tests before (vl_close_wait), the process has as many descriptors open
 * as before. */
static void test_replace(void **state)
{
    (void)state;
    vli_vlb h = {{2, 2, 1}, 1, VL_UINT8, VL_BIG, {1, 1, 1}, 0, 0, 0, 1, 0, 0};
    vl_close_wait();
    int before = open_fds();
    const char *path = vlt_path("again.vlb");
    for (int i = 0; i < 3; i++) {
        const unsigned char data[4] = {(unsigned char)i, 1, 2, 3};
        assert_int_equal(vli_vlb_write(path, &h, data, NULL), ERR_OK);
        vld_dataset *d = NULL;
        int k = -1;
        assert_int_equal(vli_load(path, &d, &k, NULL), ERR_OK);
        assert_true(vld_voxel(&d[0], 0, 0, 0) == i);
        free_all(d, k);
    }
    struct stat st;
    const char *fifo = vlt_path("fifo.vlb");
    assert_int_equal(mkfifo(fifo, 0644), 0);
    alarm(20);   /* a write that waited for a reader would hang: fail instead */
    assert_int_equal(vli_vlb_write(fifo, &h, four, NULL), ERR_OK);
    alarm(0);
    assert_int_equal(lstat(fifo, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    const char *link = vlt_path("link.vlb"), *named = vlt_path("named");
    assert_true(vlt_write_file(named, "kept", 4));
    assert_int_equal(symlink(named, link), 0);
    assert_int_equal(vli_vlb_write(link, &h, four, NULL), ERR_OK);
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    size_t len;
    char *kept = vlt_read_file(named, &len);
    assert_true(len == 4 && memcmp(kept, "kept", 4) == 0);
    free(kept);
    flt_no_temporaries(vlt_dir());
    alarm(20);
    vl_close_wait();
    alarm(0);
    assert_int_equal(open_fds(), before);
}

static void test_failed_writes(void **state)
{
    (void)state;
    vli_vlb h = {{2, 2, 1}, 1, VL_UINT8, VL_BIG, {1, 1, 1}, 0, 0, 0, 1, 0, 0};
    char why[VLI_WHY] = "";
    assert_int_equal(vli_vlb_write(vlt_path("no-such-dir/x.vlb"), &h, four, why), ERR_FILEERROR);
    assert_true(why[0] != 0);
    assert_true(vlt_write_file(vlt_path("plain"), "x", 1));
    assert_int_equal(vli_vlb_write(vlt_path("plain/x.vlb"), &h, four, NULL), ERR_FILEERROR);
    /* a folder in the way of the rename: nothing is left behind */
    mkdir(vlt_path("a-folder.vlb"), 0755);
    assert_int_equal(vli_vlb_write(vlt_path("a-folder.vlb"), &h, four, NULL), ERR_FILEERROR);
    flt_no_temporaries(vlt_dir());

    /* bad descriptions */
    vli_vlb b = h;
    b.k = 0;
    assert_int_equal(vli_vlb_write(vlt_path("d.vlb"), &b, four, NULL), ERR_FILEERROR);
    b = h;
    b.type = 42;
    assert_int_equal(vli_vlb_write(vlt_path("d.vlb"), &b, four, NULL), ERR_FILEERROR);
    b = h;
    b.endian = 0;
    assert_int_equal(vli_vlb_write(vlt_path("d.vlb"), &b, four, NULL), ERR_FILEERROR);
    b = h;
    b.dim[1] = 1 << 30;
    b.dim[0] = b.dim[2] = 1 << 30;
    b.k = 1 << 30;
    assert_int_equal(vli_vlb_write(vlt_path("d.vlb"), &b, four, NULL), ERR_FILEERROR);
    b = h;
    b.has_cell = 1;
    b.cell[1] = -1;
    assert_int_equal(vli_vlb_write(vlt_path("d.vlb"), &b, four, NULL), ERR_FILEERROR);
    assert_int_equal(vli_vlb_write(vlt_path("d.vlb"), &h, NULL, NULL), ERR_FILEERROR);
    assert_true(access(vlt_path("d.vlb"), F_OK) != 0);

    /* a read-only folder (root may write anyway: then only the above) */
    const char *ro = vlt_path("ro");
    mkdir(ro, 0755);
    char file[700];
    snprintf(file, sizeof file, "%s/v.vlb", ro);
    assert_int_equal(vli_vlb_write(file, &h, four, NULL), ERR_OK);
    chmod(ro, 0555);
    if (geteuid() != 0) {
        const unsigned char other[4] = {1, 2, 3, 4};
        assert_int_equal(vli_vlb_write(file, &h, other, NULL), ERR_FILEERROR);
        int k;
        vld_dataset *d = load_ok(file, &k);
        assert_true(vld_voxel(d, 0, 0, 0) == 10 && vld_voxel(d, 1, 1, 0) == 40);
        free_all(d, k);
    }
    chmod(ro, 0755);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trips),
        cmocka_unit_test(test_header_written),
        cmocka_unit_test(test_hand_written_big_endian),
        cmocka_unit_test(test_comments),
        cmocka_unit_test(test_optional_entries),
        cmocka_unit_test(test_data_is_the_tail),
        cmocka_unit_test(test_large_file_mapped),
        cmocka_unit_test(test_corrupt_headers),
        cmocka_unit_test(test_truncated),
        cmocka_unit_test(test_overflow_and_missing),
        cmocka_unit_test(test_out_of_memory),
        cmocka_unit_test(test_failed_writes),
        cmocka_unit_test(test_replace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
