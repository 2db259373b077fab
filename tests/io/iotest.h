/*
 * iotest.h - what the io tests share: loading through vli_load with the
 * checks every test makes, byte-order helpers for writing files by hand,
 * and running a program to capture its output.
 */
#ifndef VL_IOTEST_H
#define VL_IOTEST_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "testutil.h"
#include "io/io.h"
#include "util/util.h"

static inline void iot_free(vld_dataset *d, int k)
{
    for (int c = 0; c < k; c++)
        vld_store_release(d[c].store);
    vl_free(d);
}

/* Load path, which must succeed; its format name into format (if not
 * NULL). */
static inline vld_dataset *iot_load(const char *path, int *k, char format[VLI_FORMAT])
{
    vld_dataset *d = NULL;
    char why[VLI_WHY] = "";
    vlenum e = vli_load_named(path, &d, k, format, why);
    if (e != ERR_OK)
        fail_msg("vli_load(%s): %d %s", path, e, why);
    return d;
}

/* vli_load of path must fail with ERR_FILEERROR, give a reason that
 * contains `reason` (when not NULL) and leave its outputs alone. */
static inline void iot_file_error(const char *path, const char *reason)
{
    vld_dataset *d = NULL;
    int k = -7;
    char why[VLI_WHY] = "";
    vlenum e = vli_load(path, &d, &k, why);
    if (e != ERR_FILEERROR)
        fail_msg("vli_load(%s) gave %d, not ERR_FILEERROR (%s)", path, e, why);
    assert_null(d);
    assert_int_equal(k, -7);
    assert_true(why[0] != 0);
    if (reason && !strstr(why, reason))
        fail_msg("vli_load(%s): reason '%s' does not say '%s'", path, why, reason);
}

/* Every allocation of vli_load(path) fails in turn: each failure is
 * ERR_INSUFFICIENTMEMORY and leaves the outputs alone, until the load
 * succeeds, giving what an unhindered load gives. */
static inline void iot_out_of_memory(const char *path)
{
    int k0;
    vld_dataset *d0 = iot_load(path, &k0, NULL);
    int fails = 0;
    for (long n = 1;; n++) {
        vld_dataset *d = NULL;
        int k = -7;
        char why[VLI_WHY] = "";
        vl_alloc_fail_at(n);
        vlenum e = vli_load(path, &d, &k, why);
        vl_alloc_fail_at(0);
        if (e == ERR_OK) {
            assert_int_equal(k, k0);
            assert_int_equal(d->store->bytes, d0->store->bytes);
            assert_memory_equal(d->store->data, d0->store->data, d0->store->bytes);
            iot_free(d, k);
            break;
        }
        if (e != ERR_INSUFFICIENTMEMORY)
            fail_msg("%s, allocation %ld failing: %d (%s)", path, n, e, why);
        assert_null(d);
        assert_int_equal(k, -7);
        fails++;
    }
    assert_true(fails >= 2);
    iot_free(d0, k0);
}

/* Check dimensions, channels and cell sizes of a loaded volume. */
static inline void iot_shape(const vld_dataset *d, int k, int x, int y, int z, int kk, vlenum type,
                             double cx, double cy, double cz)
{
    assert_int_equal(k, kk);
    assert_int_equal(d->store->dim[0], x);
    assert_int_equal(d->store->dim[1], y);
    assert_int_equal(d->store->dim[2], z);
    assert_int_equal(d->store->k, kk);
    assert_int_equal(d->store->type, type);
    for (int c = 0; c < k; c++) {
        assert_int_equal(d[c].channel, c);
        if (fabs(d[c].cell[0] - cx) > 1e-6 || fabs(d[c].cell[1] - cy) > 1e-6
            || fabs(d[c].cell[2] - cz) > 1e-6)
            fail_msg("cells %g %g %g, expected %g %g %g", d[c].cell[0], d[c].cell[1],
                     d[c].cell[2], cx, cy, cz);
    }
}

static inline int iot_little(void)
{
    const uint16_t one = 1;
    return *(const unsigned char *)&one == 1;
}

/* Put the n-byte value at v into p in the byte order big (1) or little. */
static inline void iot_put(unsigned char *p, const void *v, size_t n, int big)
{
    const unsigned char *b = v;
    int swap = big == iot_little();
    for (size_t i = 0; i < n; i++)
        p[i] = b[swap ? n - 1 - i : i];
}

static inline void iot_put16(unsigned char *p, int v, int big)
{
    int16_t x = (int16_t)v;
    iot_put(p, &x, 2, big);
}

static inline void iot_put32(unsigned char *p, int32_t v, int big)
{
    iot_put(p, &v, 4, big);
}

static inline void iot_putf(unsigned char *p, float v, int big)
{
    iot_put(p, &v, 4, big);
}

static inline void iot_putd(unsigned char *p, double v, int big)
{
    iot_put(p, &v, 8, big);
}

/* Write a text header followed by n bytes of data. */
static inline void iot_write(const char *path, const char *header, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(header, 1, strlen(header), f), strlen(header));
    if (n)
        assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* Run a shell command; its standard output (malloc'd, NUL-terminated)
 * and exit status into *status (-1 when it did not exit). */
static inline char *iot_run(const char *cmd, int *status)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t cap = 1 << 16, n = 0;
    char *out = malloc(cap);
    size_t got;
    while ((got = fread(out + n, 1, cap - n - 1, p)) > 0) {
        n += got;
        if (cap - n - 1 == 0)
            out = realloc(out, cap *= 2);
    }
    out[n] = 0;
    int st = pclose(p);
    *status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return out;
}

#endif
