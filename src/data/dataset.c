/*
 * dataset.c - typed voxel stores and their channels: creating a store,
 * reading one voxel, the value range of a channel, reference counting.
 * The reconstruction filters are in filter.c.
 *
 * A store is shared by the k datasets (channels) of one file and freed
 * when the last one releases it.  The count is changed with atomic
 * builtins so that datasets may be retained and released from any thread.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "data/dataset.h"
#include "util/util.h"

size_t vld_type_size(vlenum type)
{
    switch (type) {
    case VL_UINT8: case VL_INT8: return 1;
    case VL_UINT16: case VL_INT16: return 2;
    case VL_UINT32: case VL_INT32: case VL_FLOAT: return 4;
    case VL_DOUBLE: return 8;
    default: return 0;
    }
}

int vld_store_bytes(const int dim[3], int k, vlenum type, size_t *n)
{
    *n = vld_type_size(type);
    if (!*n || k < 1 || !vl_mul_size(*n, (size_t)k, n))
        return 0;
    for (int a = 0; a < 3; a++)
        if (dim[a] < 1 || !vl_mul_size(*n, (size_t)dim[a], n))
            return 0;
    return 1;
}

vlenum vld_store_wrap(vld_store **out, const int dim[3], int k, vlenum type, void *data,
                      size_t bytes)
{
    size_t n;
    if (!vld_store_bytes(dim, k, type, &n) || n != bytes)
        return ERR_BADPARAMS;
    vld_store *s = vl_calloc(1, sizeof *s);
    if (!s)
        return ERR_INSUFFICIENTMEMORY;
    s->refs = 1;
    memcpy(s->dim, dim, sizeof s->dim);
    s->k = k;
    s->type = type;
    s->data = data;
    s->bytes = n;
    *out = s;
    return ERR_OK;
}

vlenum vld_store_new(vld_store **out, const int dim[3], int k, vlenum type)
{
    size_t n;
    if (!vld_store_bytes(dim, k, type, &n))
        return ERR_BADPARAMS;
    void *data = n <= SIZE_MAX - VLD_STORE_PAD ? vl_calloc(1, n + VLD_STORE_PAD) : NULL;
    if (!data)
        return ERR_INSUFFICIENTMEMORY;
    vlenum e = vld_store_wrap(out, dim, k, type, data, n);
    if (e != ERR_OK)
        vl_free(data);
    else
        (*out)->pad = VLD_STORE_PAD;
    return e;
}

void vld_store_retain(vld_store *s)
{
    __atomic_fetch_add(&s->refs, 1, __ATOMIC_RELAXED);
}

void vld_store_release(vld_store *s)
{
    if (!s || __atomic_sub_fetch(&s->refs, 1, __ATOMIC_ACQ_REL) != 0)
        return;
    if (s->mapped) {
        /* the mapping began at the page holding the first value (io/raw.c) */
        size_t page = (size_t)sysconf(_SC_PAGESIZE);
        size_t lead = (size_t)((uintptr_t)s->data % page);
        munmap((char *)s->data - lead, s->bytes + lead);
    } else {
        vl_free(s->data);
    }
    vl_free(s);
}

double vld_store_value(const vld_store *s, size_t n)
{
    switch (s->type) {
    case VL_UINT8: return ((const uint8_t *)s->data)[n];
    case VL_INT8: return ((const int8_t *)s->data)[n];
    case VL_UINT16: return ((const uint16_t *)s->data)[n];
    case VL_INT16: return ((const int16_t *)s->data)[n];
    case VL_UINT32: return ((const uint32_t *)s->data)[n];
    case VL_INT32: return ((const int32_t *)s->data)[n];
    case VL_FLOAT: return ((const float *)s->data)[n];
    case VL_DOUBLE: return ((const double *)s->data)[n];
    default: return 0;
    }
}

double vld_voxel(const vld_dataset *d, int i, int j, int k)
{
    const vld_store *s = d->store;
    size_t n = (((size_t)k * (size_t)s->dim[1] + (size_t)j) * (size_t)s->dim[0] + (size_t)i)
               * (size_t)s->k + (size_t)d->channel;
    return vld_store_value(s, n);
}

/* One loop per type: the whole store is read when a file has no range. */
#define RANGE_LOOP(T)                                                          \
    do {                                                                       \
        const T *v = (const T *)s->data;                                       \
        for (size_t n = (size_t)channel; n < count; n += (size_t)s->k) {       \
            double x = (double)v[n];                                           \
            if (x < lo)                                                        \
                lo = x;                                                        \
            if (x > hi)                                                        \
                hi = x;                                                        \
        }                                                                      \
    } while (0)

void vld_store_range(const vld_store *s, int channel, double *min, double *max)
{
    size_t count = s->bytes / vld_type_size(s->type);
    double lo = INFINITY, hi = -INFINITY;
    switch (s->type) {
    case VL_UINT8: RANGE_LOOP(uint8_t); break;
    case VL_INT8: RANGE_LOOP(int8_t); break;
    case VL_UINT16: RANGE_LOOP(uint16_t); break;
    case VL_INT16: RANGE_LOOP(int16_t); break;
    case VL_UINT32: RANGE_LOOP(uint32_t); break;
    case VL_INT32: RANGE_LOOP(int32_t); break;
    case VL_FLOAT: RANGE_LOOP(float); break;
    case VL_DOUBLE: RANGE_LOOP(double); break;
    default: break;
    }
    /* NaNs fail both comparisons, so lo > hi only when nothing was a number */
    if (lo > hi)
        lo = hi = 0;
    *min = lo;
    *max = hi;
}

void vld_dataset_init(vld_dataset *d, vld_store *s, int channel)
{
    d->store = s;
    d->channel = channel;
    d->cell[0] = d->cell[1] = d->cell[2] = 1;
    vld_store_range(s, channel, &d->min, &d->max);
    d->nmin = 0;
    d->nmax = 1;
}
