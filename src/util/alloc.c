/*
 * alloc.c - the one allocation wrapper.  A fault test sets a countdown with
 * vl_alloc_fail_at(n): the n-th allocation after it fails, once.  The
 * counters are atomics so render workers may allocate (they do so only
 * outside the sample loop).
 */
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "util/util.h"

static atomic_long fail_countdown;   /* 0: off */
static atomic_long n_allocs;

void vl_alloc_fail_at(long n) { atomic_store(&fail_countdown, n); }
long vl_alloc_count(void) { return atomic_load(&n_allocs); }

static int should_fail(void)
{
    atomic_fetch_add(&n_allocs, 1);
    long c = atomic_load(&fail_countdown);
    while (c > 0) {
        if (atomic_compare_exchange_weak(&fail_countdown, &c, c - 1))
            return c == 1;
    }
    return 0;
}

void *vl_malloc(size_t size)
{
    if (should_fail())
        return NULL;
    return malloc(size ? size : 1);
}

void *vl_calloc(size_t count, size_t size)
{
    if (should_fail())
        return NULL;
    return calloc(count ? count : 1, size ? size : 1);
}

/* count x size bytes rounded up to whole lines, on a line, zeroed or not;
 * NULL on overflow. */
static void *alloc_lines(size_t count, size_t size, int zero)
{
    size_t n;
    if (should_fail() || !vl_mul_size(count ? count : 1, size ? size : 1, &n) ||
        n > SIZE_MAX - VL_CACHE_LINE)
        return NULL;
    n = (n + VL_CACHE_LINE - 1) / VL_CACHE_LINE * VL_CACHE_LINE;
    void *p = aligned_alloc(VL_CACHE_LINE, n);
    if (p && zero)
        memset(p, 0, n);
    return p;
}

void *vl_malloc_lines(size_t count, size_t size) { return alloc_lines(count, size, 0); }

void *vl_calloc_lines(size_t count, size_t size) { return alloc_lines(count, size, 1); }

void *vl_realloc(void *ptr, size_t size)
{
    if (should_fail())
        return NULL;
    return realloc(ptr, size ? size : 1);
}

void vl_free(void *ptr) { free(ptr); }

char *vl_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *r = vl_malloc(n);
    if (r)
        memcpy(r, s, n);
    return r;
}

int vl_mul_size(size_t a, size_t b, size_t *out)
{
    if (a && b > SIZE_MAX / a)
        return 0;
    *out = a * b;
    return 1;
}

void *vl_array_push(void **items, int *n, int *cap, size_t size)
{
    if (*n == *cap) {
        int ncap = *cap ? *cap * 2 : 4;
        void *grown = vl_realloc(*items, (size_t)ncap * size);
        if (!grown)
            return NULL;
        *items = grown;
        *cap = ncap;
    }
    char *slot = (char *)*items + (size_t)(*n)++ * size;
    memset(slot, 0, size);
    return slot;
}
