/*
 * test_tools.c - the programs vlinfo and vlconvert (tools/), run as a user
 * would: their output, messages and exit codes (0 done, 1 a file could
 * not be read or written, 2 usage), and conversions checked by loading
 * the result: brainsmall.den (fetched from libvolpack1-dev, as in
 * test_realfiles.c) to VLB gives vlLoad the same voxels, and VLB to .raw
 * gives the voxels alone.
 */
#include <sys/stat.h>
#include <unistd.h>

#include "iotest.h"

static char bin[600], den[900];
static int built;                       /* the tools exist (else every test skips) */

static int setup(void **state)
{
    (void)state;
    const char *b = getenv("VLIB_BINARY_DIR"), *src = getenv("VLIB_SOURCE_DIR");
    if (!b || !src) {
        fprintf(stderr, "VLIB_BINARY_DIR and VLIB_SOURCE_DIR must be set (ctest sets them)\n");
        return -1;
    }
    snprintf(bin, sizeof bin, "%s", b);
    char cmd[2000];
    /* a build with VLIB_TOOLS=OFF has no tools to test */
    snprintf(cmd, sizeof cmd, "%s/vlinfo", b);
    built = access(cmd, X_OK) == 0;
    if (!built)
        return 0;
    snprintf(cmd, sizeof cmd, "sh '%s/tests/io/fetch-debs.sh' '%s/debs' libvolpack1-dev", src, b);
    if (system(cmd) != 0) {
        fprintf(stderr, "fetch-debs.sh failed: brainsmall.den is not there\n");
        return -1;
    }
    snprintf(den, sizeof den,
             "%s/debs/libvolpack1-dev/usr/share/doc/libvolpack1-dev/examples/brainsmall.den", b);
    return 0;
}

/* Run tool with args; its exit status, stdout into *out and stderr into
 * *err (malloc'd). */
static int run(const char *tool, const char *args, char **out, char **err)
{
    char cmd[3000];
    const char *errs = vlt_path("stderr.txt");
    snprintf(cmd, sizeof cmd, "'%s/%s' %s 2>'%s'", bin, tool, args, errs);
    int st;
    *out = iot_run(cmd, &st);
    *err = vlt_read_file(errs, NULL);
    assert_non_null(*err);
    return st;
}

static void expect(const char *text, const char *part)
{
    if (!strstr(text, part))
        fail_msg("'%s' does not say '%s'", text, part);
}

static void test_usage(void **state)
{
    (void)state;
    if (!built)
        skip();
    const char *tools[] = {"vlinfo", "vlconvert"};
    for (int t = 0; t < 2; t++) {
        char *out, *err, want[64];
        snprintf(want, sizeof want, "usage: %s", tools[t]);
        assert_int_equal(run(tools[t], "--help", &out, &err), 0);
        expect(out, want);
        free(out);
        free(err);
        assert_int_equal(run(tools[t], "", &out, &err), 2);
        expect(err, want);
        assert_string_equal(out, "");
        free(out);
        free(err);
        assert_int_equal(run(tools[t], "--bogus x y", &out, &err), 2);
        expect(err, "unknown option --bogus");
        free(out);
        free(err);
    }
    char *out, *err;
    assert_int_equal(run("vlconvert", "a b c", &out, &err), 2);
    free(out);
    free(err);
}

static void test_vlinfo(void **state)
{
    (void)state;
    if (!built)
        skip();
    char *out, *err, args[2000];
    snprintf(args, sizeof args, "'%s'", den);
    assert_int_equal(run("vlinfo", args, &out, &err), 0);
    int k;
    vld_dataset *d = iot_load(den, &k, NULL);
    double lo, hi;
    vld_store_range(d->store, 0, &lo, &hi);
    iot_free(d, k);
    char range[128];
    snprintf(range, sizeof range, "channel 0   values %g .. %g; normalised from %g .. %g to 0 .. 1",
             lo, hi, lo, hi);
    expect(out, "format      VolPack .den (little-endian header)\n");
    expect(out, "dimensions  128 x 128 x 84\n");
    expect(out, "channels    1\n");
    expect(out, "type        uint8\n");
    expect(out, "cell size   1 x 1 x 1\n");
    expect(out, "storage     memory-mapped\n");
    expect(out, range);
    assert_string_equal(err, "");
    free(out);
    free(err);
    /* several files: a multi-channel one with cells, a missing and a
     * corrupt one: both named on stderr, the others described; status 1 */
    const char *mha = vlt_path("v.mha"), *bad = vlt_path("bad.mha");
    float v[12];
    for (int i = 0; i < 12; i++)
        v[i] = (float)i - 2;
    iot_write(mha, "NDims = 2\nDimSize = 3 2\nElementSpacing = 0.5 2\nElementNumberOfChannels = 2\n"
                   "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n", v, sizeof v);
    iot_write(bad, "NDims = 2\nDimSize = 3 2\nElementType = MET_FLOOT\nElementDataFile = LOCAL\n",
              v, sizeof v);
    snprintf(args, sizeof args, "'%s' '%s' '%s'", mha, vlt_path("missing.nii"), bad);
    assert_int_equal(run("vlinfo", args, &out, &err), 1);
    expect(out, "format      MetaImage\n");
    expect(out, "dimensions  3 x 2 x 1\n");
    expect(out, "channels    2\n");
    expect(out, "type        float\n");
    expect(out, "cell size   0.5 x 2 x 1\n");
    expect(out, "channel 0   values -2 .. 8");
    expect(out, "channel 1   values -1 .. 9");
    expect(err, "missing.nii: cannot open");
    expect(err, "bad.mha: MetaImage ElementType 'MET_FLOOT' is not read");
    free(out);
    free(err);
}

static void test_vlconvert(void **state)
{
    (void)state;
    if (!built)
        skip();
    /* brainsmall.den to VLB: vlLoad gives the same voxels and sizes */
    const char *vlb = vlt_path("brain.vlb"), *raw = vlt_path("brain.raw");
    char *out, *err, args[2000];
    snprintf(args, sizeof args, "'%s' '%s'", den, vlb);
    assert_int_equal(run("vlconvert", args, &out, &err), 0);
    expect(out, "128 x 128 x 84, 1 channel, uint8");
    assert_string_equal(err, "");
    free(out);
    free(err);
    vlInit();
    vlLoad(7, (vlstring)vlb);
    assert_vlerror(ERR_OK);
    vlvector D, V;
    vlDatasetDim(7, D, V);
    assert_vlerror(ERR_OK);
    assert_true(D[0] == 128 && D[1] == 128 && D[2] == 84);
    assert_true(V[0] == 1 && V[1] == 1 && V[2] == 1);
    vlEnd();
    int k, kv;
    vld_dataset *d = iot_load(den, &k, NULL), *c = iot_load(vlb, &kv, NULL);
    assert_int_equal(kv, 1);
    assert_int_equal(c->store->bytes, d->store->bytes);
    assert_memory_equal(c->store->data, d->store->data, d->store->bytes);
    assert_true(c->min == d->min && c->max == d->max);
    iot_free(c, kv);
    /* VLB to raw: the voxels alone */
    snprintf(args, sizeof args, "'%s' '%s'", vlb, raw);
    assert_int_equal(run("vlconvert", args, &out, &err), 0);
    expect(out, "raw voxels");
    free(out);
    free(err);
    size_t n;
    char *bytes = vlt_read_file(raw, &n);
    assert_int_equal(n, d->store->bytes);
    assert_memory_equal(bytes, d->store->data, n);
    free(bytes);
    iot_free(d, k);
    /* cells, channels and their ranges survive a conversion */
    const char *mha = vlt_path("c.mha"), *mvlb = vlt_path("c.vlb");
    short v[12];
    for (int i = 0; i < 12; i++)
        v[i] = (short)(i * 100 - 300);
    iot_write(mha, "NDims = 3\nDimSize = 2 1 3\nElementSpacing = 0.5 2 3\nElementNumberOfChannels = 2\n"
                   "ElementType = MET_SHORT\nElementDataFile = LOCAL\n", v, sizeof v);
    snprintf(args, sizeof args, "'%s' '%s'", mha, mvlb);
    assert_int_equal(run("vlconvert", args, &out, &err), 0);
    free(out);
    free(err);
    vld_dataset *a = iot_load(mha, &k, NULL), *b = iot_load(mvlb, &kv, NULL);
    iot_shape(b, kv, 2, 1, 3, 2, VL_INT16, 0.5, 2, 3);
    for (int ch = 0; ch < 2; ch++)
        assert_true(a[ch].min == b[ch].min && a[ch].max == b[ch].max);
    assert_memory_equal(a->store->data, b->store->data, sizeof v);
    iot_free(a, k);
    iot_free(b, kv);
    /* errors name the file and why, and write nothing */
    const char *none = vlt_path("none.vlb");
    snprintf(args, sizeof args, "'%s' '%s'", vlt_path("missing.den"), none);
    assert_int_equal(run("vlconvert", args, &out, &err), 1);
    expect(err, "missing.den: cannot open");
    struct stat st;
    assert_int_not_equal(stat(none, &st), 0);
    free(out);
    free(err);
    snprintf(args, sizeof args, "'%s' '%s'", mha, vlt_path("no/such/folder/x.vlb"));
    assert_int_equal(run("vlconvert", args, &out, &err), 1);
    expect(err, "cannot write");
    expect(err, "no/such/folder/x.vlb");
    free(out);
    free(err);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage),
        cmocka_unit_test(test_vlinfo),
        cmocka_unit_test(test_vlconvert),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
