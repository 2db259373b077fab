/*
 * dataset.h - datasets in memory (prefix vld_): typed voxel storage shared
 * by the channels of one file, normalisation, and the reconstruction
 * filters (nearest, trilinear, BC-spline cubic) with their gradients.
 *
 * One vld_dataset is one channel: a k-channel file gives k datasets that
 * share one vld_store (reference counted).  Coordinates (API.md semantics
 * 12): the X x Y x Z voxels cover the unit domain as cells, voxel (i,j,k)
 * centred at ((i+.5)/X, (j+.5)/Y, (k+.5)/Z); between the outermost centres
 * and the faces the filter clamps to the edge voxels; outside [0,1]^3 a
 * dataset reads 0.  A 2D image is a dataset with Z = 1, row 0 of the file
 * at j = Y-1 (the top).
 *
 * All functions are thread-safe on a dataset that is not being freed.
 */
#ifndef VLD_DATASET_H
#define VLD_DATASET_H

#include <stddef.h>
#include "vlib.h"

typedef struct vld_store {
    int refs;
    int dim[3];              /* X, Y, Z */
    int k;                   /* channels, interleaved innermost */
    vlenum type;             /* VL_UINT8 ... VL_DOUBLE, native byte order */
    void *data;              /* X*Y*Z*k values */
    size_t bytes;
    size_t pad;              /* bytes that may be read after the values (what they hold
                                is no value): a reader of four bytes at a time may then
                                read the values where they are (model/fast.c) */
    int mapped;              /* data is an mmap of a file (not freed, unmapped; io/raw.c) */
} vld_store;

#define VLD_STORE_PAD 16     /* vld_store_new's pad */

typedef struct vld_dataset {
    vld_store *store;
    int channel;             /* 0 .. k-1 */
    double cell[3];          /* vx, vy, vz ((1,1,1) when the file has none) */
    double min, max;         /* of the file's header, else of this channel's data */
    double nmin, nmax;       /* normalise range (default 0, 1) */
} vld_dataset;

typedef struct vld_filter {
    vlenum type;             /* VL_NN, VL_LINEAR, VL_CUBIC */
    double b, c;             /* BC-spline parameters (VL_CUBIC) */
} vld_filter;

/* One voxel's value of the dataset's channel (no bounds check). */
double vld_voxel(const vld_dataset *d, int i, int j, int k);

/* Value n of a store, counted in values with the channels innermost (no
 * bounds check). */
double vld_store_value(const vld_store *s, size_t n);

/* Value at p in the unit domain through the filter; 0 outside [0,1]^3. */
double vld_sample(const vld_dataset *d, const vld_filter *f, const double p[3]);

/* Gradient of vld_sample at p with respect to the unit-domain coordinates
 * (d/du, d/dv, d/dw); zero outside [0,1]^3.  The filter's own derivative
 * (NN: central differences of voxels; linear: derivative of the trilinear
 * interpolant in each cell; cubic: of the spline). */
void vld_gradient(const vld_dataset *d, const vld_filter *f, const double p[3], double g[3]);

/* The value after normalisation: [min, max] mapped onto [nmin, nmax]
 * (identity when min == max). */
static inline double vld_normalise(const vld_dataset *d, double v)
{
    return d->max > d->min ? d->nmin + (v - d->min) * (d->nmax - d->nmin) / (d->max - d->min) : v;
}

/* Reference counting of stores; vld_store_release frees at zero. */
void vld_store_retain(vld_store *s);
void vld_store_release(vld_store *s);

/* Size in bytes of one value of a voxel type; 0 for an unknown type. */
size_t vld_type_size(vlenum type);

/* The bytes of X*Y*Z*k values of type into *n; 0 (*n undefined) when a
 * count is not positive, the type unknown or the product overflows. */
int vld_store_bytes(const int dim[3], int k, vlenum type, size_t *n);

/* A new store of X*Y*Z*k zeroed values with one reference, VLD_STORE_PAD
 * bytes of pad after them.  ERR_BADPARAMS
 * for a non-positive dimension or k, an unknown type or a size that
 * overflows size_t; ERR_INSUFFICIENTMEMORY (nothing allocated). */
vlenum vld_store_new(vld_store **out, const int dim[3], int k, vlenum type);

/* A new store with one reference holding `data`, X*Y*Z*k values of `type`
 * that were allocated with malloc (or vl_malloc), no pad: the store owns
 * them and frees them with it.  ERR_BADPARAMS as for vld_store_new and when bytes
 * is not the size of those values; ERR_INSUFFICIENTMEMORY.  On failure
 * data is left to the caller. */
vlenum vld_store_wrap(vld_store **out, const int dim[3], int k, vlenum type, void *data,
                      size_t bytes);

/* Smallest and largest value of one channel of s, NaNs skipped (0, 0 when
 * the channel holds no number). */
void vld_store_range(const vld_store *s, int channel, double *min, double *max);

/* d becomes channel `channel` of s (s's count is not changed): cells
 * (1,1,1), min and max of the channel's data, normalise range [0, 1]. */
void vld_dataset_init(vld_dataset *d, vld_store *s, int channel);

#endif
