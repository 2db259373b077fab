/*
 * voxelize.c - vlVoxelize (API.md semantics 9): the fields sampled at
 * dim[0] x dim[1] x dim[2] world points into a VLB file.
 *
 * Point (i,j,k) is v1 + (i,j,k) (v2 - v1) / (dim - 1), the middle of the
 * box on an axis with dim 1.  A point takes its fields from the first
 * top-level object (in declaration order) whose sample there is not empty,
 * 0 where there is none.  Values are clamped to [min, max]; float types
 * store them as they are, integer types map [min, max] linearly onto the
 * type's full range (rounded).  Several fields are channels in field-bit
 * order.  Slabs of constant k are shared out among the worker threads.
 */
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>

#include "model/eval.h"
#include "parallel/parallel.h"

typedef struct vox_job {
    const vls_scene *s;
    const vlvoxelize *vz;
    int chan[VLS_NFIELDS], k;        /* field index of each channel */
    size_t size;                     /* bytes per value */
    double lo, hi;                   /* integer types: the type's range */
    unsigned char *out;
} vox_job;

static void type_range(vlenum t, double *lo, double *hi)
{
    switch (t) {
    case VL_UINT8: *lo = 0; *hi = UINT8_MAX; break;
    case VL_INT8: *lo = INT8_MIN; *hi = INT8_MAX; break;
    case VL_UINT16: *lo = 0; *hi = UINT16_MAX; break;
    case VL_INT16: *lo = INT16_MIN; *hi = INT16_MAX; break;
    case VL_UINT32: *lo = 0; *hi = UINT32_MAX; break;
    case VL_INT32: *lo = INT32_MIN; *hi = INT32_MAX; break;
    default: *lo = 0; *hi = 1; break;
    }
}

static void store(const vox_job *j, unsigned char *dst, double v)
{
    const vlvoxelize *vz = j->vz;
    v = isnan(v) ? vz->min : vl_clamp(v, vz->min, vz->max);
    if (vz->type == VL_FLOAT) {
        float f = (float)v;
        memcpy(dst, &f, sizeof f);
        return;
    }
    if (vz->type == VL_DOUBLE) {
        memcpy(dst, &v, sizeof v);
        return;
    }
    double r = floor(j->lo + (v - vz->min) / (vz->max - vz->min) * (j->hi - j->lo) + 0.5);
    r = vl_clamp(r, j->lo, j->hi);
    switch (vz->type) {
    case VL_UINT8: { uint8_t x = (uint8_t)r; memcpy(dst, &x, 1); break; }
    case VL_INT8: { int8_t x = (int8_t)r; memcpy(dst, &x, 1); break; }
    case VL_UINT16: { uint16_t x = (uint16_t)r; memcpy(dst, &x, 2); break; }
    case VL_INT16: { int16_t x = (int16_t)r; memcpy(dst, &x, 2); break; }
    case VL_UINT32: { uint32_t x = (uint32_t)r; memcpy(dst, &x, 4); break; }
    default: { int32_t x = (int32_t)r; memcpy(dst, &x, 4); break; }
    }
}

static double coord(const vlvoxelize *vz, int a, int i)
{
    if (vz->dim[a] == 1)
        return 0.5 * (vz->v1[a] + vz->v2[a]);
    return vz->v1[a] + i * (vz->v2[a] - vz->v1[a]) / (vz->dim[a] - 1);
}

static void slab(void *ctx, int k)
{
    const vox_job *j = ctx;
    const vlvoxelize *vz = j->vz;
    const vls_scene *s = j->s;
    size_t rec = j->size * (size_t)j->k;
    unsigned char *dst = j->out + (size_t)k * vz->dim[0] * vz->dim[1] * rec;
    for (int y = 0; y < vz->dim[1]; y++)
        for (int x = 0; x < vz->dim[0]; x++, dst += rec) {
            double w[3] = {coord(vz, 0, x), coord(vz, 1, y), coord(vz, 2, k)};
            vlp_sample smp;
            const double *f = NULL;
            for (int o = 0; o < s->n_objects && !f; o++)
                if (vlp_eval_world(&smp, s->objects[o], w, vz->fields))
                    f = smp.f;
            for (int c = 0; c < j->k; c++)
                store(j, dst + c * j->size, f ? f[j->chan[c]] : 0);
        }
}

typedef struct slabs_ctx { vox_job *j; int k0; } slabs_ctx;

static void one_slab(void *ctx, int k)
{
    const slabs_ctx *c = ctx;
    slab(c->j, c->k0 + k);
}

/* Slabs first .. first+count-1, on every core. */
static vlenum slabs_run(void *ctx, int first, int count, char why[VLI_WHY])
{
    slabs_ctx c = {ctx, first};
    (void)why;
    vl_parallel_for(count, vl_thread_count(), one_slab, &c);
    return ERR_OK;
}

vlenum vlp_voxelize(const vls_scene *s, const vlvoxelize *vz, char why[VLI_WHY])
{
    vox_job j = {.s = s, .vz = vz, .size = vli_type_size(vz->type)};
    for (int i = 0; i < VLS_NFIELDS; i++)
        if (vz->fields & (1 << i))
            j.chan[j.k++] = i;
    type_range(vz->type, &j.lo, &j.hi);
    size_t n, bytes;
    if (!vl_mul_size((size_t)vz->dim[0] * vz->dim[1], (size_t)vz->dim[2], &n) ||
        !vl_mul_size(n, j.size * j.k, &bytes) || !(j.out = vl_malloc(bytes))) {
        snprintf(why, VLI_WHY, "no memory for %d x %d x %d voxels", vz->dim[0], vz->dim[1], vz->dim[2]);
        vlt_skip(1);
        return ERR_INSUFFICIENTMEMORY;
    }
    /* the slabs are the items shared among processes */
    vlt_work w = {vz->dim[2], 0, (size_t)vz->dim[0] * vz->dim[1] * j.size * j.k, slabs_run, j.out, &j};
    vlenum e = vlt_share(&w, why);
    if (!vlt_is_parent() || (e != ERR_OK && e != ERR_PVM)) {
        vl_free(j.out);
        return e;   /* only the parent writes (API.md vlIsParent) */
    }

    vli_vlb h = {.k = j.k, .type = vz->type, .endian = vz->endian, .has_cell = 1, .has_range = 1};
    for (int a = 0; a < 3; a++) {
        h.dim[a] = vz->dim[a];
        double ext = fabs(vz->v2[a] - vz->v1[a]);
        h.cell[a] = vz->dim[a] > 1 && ext > 0 ? ext / (vz->dim[a] - 1) : 1;
    }
    /* both cases: vlDataset(..., VL_TRUE) gives the values back */
    int is_float = vz->type == VL_FLOAT || vz->type == VL_DOUBLE;
    h.min = is_float ? vz->min : j.lo;
    h.max = is_float ? vz->max : j.hi;
    h.nmin = vz->min;
    h.nmax = vz->max;
    vlenum we = vli_vlb_write(vz->filename, &h, j.out, why);
    vl_free(j.out);
    return we != ERR_OK ? we : e;
}
