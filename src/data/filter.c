/*
 * filter.c - reconstruction of a dataset between its voxels: nearest
 * neighbour, trilinear and the BC-spline cubic family, and the gradient of
 * each (vld_sample, vld_gradient).
 *
 * Coordinates (API.md semantics 12).  Along an axis of n voxels, unit
 * coordinate u is voxel coordinate x = u n - 1/2, so voxel i sits at
 * x = i.  x is clamped to [0, n-1]: between the outermost centres and
 * the faces the value is that of the edge.  Outside [0,1]^3 every value
 * and gradient is 0.  The gradient (vld_gradient, at the end) is central
 * differences through the filter.
 *
 * Speed.  The renderer calls these per sample, VL_LINEAR on uint8 data
 * most often: nothing is allocated, each axis is set up once, and the
 * voxels a lookup needs are fetched through one switch on the type
 * (lin_corners writes its eight loads out per type, fetch serves the
 * other filters), so the arithmetic after it is type-free.
 *
 * Cubic kernel (Mitchell and Netravali 1988), t = |x - i|:
 *   6k(t) = (12-9B-6C)t^3 + (-18+12B+6C)t^2 + (6-2B)            t < 1
 *         = (-B-6C)t^3 + (6B+30C)t^2 + (-12B-48C)t + (8B+24C)    1 <= t < 2
 * with indices beyond the edges clamped to the edge voxels.  It
 * reproduces constants for every B, C and linear data when B + 2C = 1
 * (Mitchell-Netravali, Catmull-Rom); it interpolates when B = 0.
 */
#include <stdint.h>

#include "data/dataset.h"

/* Whether p lies outside [0,1]^3 (NaN included). */
static int outside(const double p[3])
{
    return !(p[0] >= 0 && p[0] <= 1 && p[1] >= 0 && p[1] <= 1 && p[2] >= 0 && p[2] <= 1);
}

/* The values at offsets off[0..n-1] (in values, channel included). */
static void fetch(const vld_store *s, const size_t *off, int n, double *v)
{
#define FETCH(T)                                                               \
    do {                                                                       \
        const T *src = (const T *)s->data;                                     \
        for (int m = 0; m < n; m++)                                            \
            v[m] = (double)src[off[m]];                                        \
    } while (0)
    switch (s->type) {
    case VL_UINT8: FETCH(uint8_t); break;
    case VL_INT8: FETCH(int8_t); break;
    case VL_UINT16: FETCH(uint16_t); break;
    case VL_INT16: FETCH(int16_t); break;
    case VL_UINT32: FETCH(uint32_t); break;
    case VL_INT32: FETCH(int32_t); break;
    case VL_FLOAT: FETCH(float); break;
    case VL_DOUBLE: FETCH(double); break;
    default:
        for (int m = 0; m < n; m++)
            v[m] = 0;
        break;
    }
#undef FETCH
}

/* Distance in values between neighbours along each axis. */
static void strides(const vld_store *s, size_t st[3])
{
    st[0] = (size_t)s->k;
    st[1] = st[0] * (size_t)s->dim[0];
    st[2] = st[1] * (size_t)s->dim[1];
}

/* Voxel coordinate of u on an axis of n voxels, clamped to [0, n-1]. */
static double voxel_coord(double u, int n)
{
    double x = u * n - 0.5;
    if (n < 2 || x < 0 || x > n - 1)
        x = x < 0 || n < 2 ? 0 : n - 1;
    return x;
}

/* ---- nearest neighbour ------------------------------------------------ */

/* The voxel whose cell holds u. */
static int nearest(double u, int n)
{
    int i = (int)(u * n);
    return i < n ? i : n - 1;
}

static double sample_nn(const vld_dataset *d, const double p[3])
{
    const vld_store *s = d->store;
    size_t st[3], off = (size_t)d->channel;
    double v;
    strides(s, st);
    for (int a = 0; a < 3; a++)
        off += (size_t)nearest(p[a], s->dim[a]) * st[a];
    fetch(s, &off, 1, &v);
    return v;
}

/* ---- trilinear ---------------------------------------------------------- */

/* One axis of a trilinear lookup: offsets of the two voxels, the weight
 * t of the second. */
typedef struct lin_axis {
    size_t o0, o1;
    double t;
} lin_axis;

static void lin_setup(lin_axis *a, double u, int n, size_t stride)
{
    double x = voxel_coord(u, n);
    int i = (int)x;
    if (i > n - 2)              /* x = n-1 belongs to the last cell */
        i = n > 1 ? n - 2 : 0;
    a->t = x - i;
    a->o0 = (size_t)i * stride;
    a->o1 = n > 1 ? a->o0 + stride : a->o0;
}

/* The eight corners c[x + 2y + 4z] of the cell around p: the hottest
 * path of a render, so the loads are written out per type. */
static void lin_corners(const vld_dataset *d, const double p[3], lin_axis ax[3], double c[8])
{
    const vld_store *s = d->store;
    size_t st[3];
    strides(s, st);
    for (int a = 0; a < 3; a++)
        lin_setup(&ax[a], p[a], s->dim[a], st[a]);
    size_t b = (size_t)d->channel + ax[0].o0 + ax[1].o0 + ax[2].o0;
    size_t dx = ax[0].o1 - ax[0].o0, dy = ax[1].o1 - ax[1].o0, dz = ax[2].o1 - ax[2].o0;
#define CORNERS(T)                                                             \
    do {                                                                       \
        const T *v = (const T *)s->data + b, *w = v + dz;                      \
        c[0] = v[0], c[1] = v[dx], c[2] = v[dy], c[3] = v[dx + dy];            \
        c[4] = w[0], c[5] = w[dx], c[6] = w[dy], c[7] = w[dx + dy];            \
    } while (0)
    switch (s->type) {
    case VL_UINT8: CORNERS(uint8_t); break;
    case VL_INT8: CORNERS(int8_t); break;
    case VL_UINT16: CORNERS(uint16_t); break;
    case VL_INT16: CORNERS(int16_t); break;
    case VL_UINT32: CORNERS(uint32_t); break;
    case VL_INT32: CORNERS(int32_t); break;
    case VL_FLOAT: CORNERS(float); break;
    case VL_DOUBLE: CORNERS(double); break;
    default:
        for (int m = 0; m < 8; m++)
            c[m] = 0;
        break;
    }
#undef CORNERS
}

static double sample_linear(const vld_dataset *d, const double p[3])
{
    lin_axis ax[3];
    double c[8];
    lin_corners(d, p, ax, c);
    double tx = ax[0].t, ty = ax[1].t, tz = ax[2].t;
    double c00 = c[0] + (c[1] - c[0]) * tx, c10 = c[2] + (c[3] - c[2]) * tx;
    double c01 = c[4] + (c[5] - c[4]) * tx, c11 = c[6] + (c[7] - c[6]) * tx;
    double c0 = c00 + (c10 - c00) * ty, c1 = c01 + (c11 - c01) * ty;
    return c0 + (c1 - c0) * tz;
}

/* ---- BC-spline cubic -------------------------------------------------- */

/* Polynomial coefficients of the kernel: near (t < 1) n3 t^3 + n2 t^2 +
 * n0, far (1 <= t < 2) f3 t^3 + f2 t^2 + f1 t + f0. */
typedef struct cub_kernel {
    double n3, n2, n0, f3, f2, f1, f0;
} cub_kernel;

static void cub_kernel_of(cub_kernel *k, double b, double c)
{
    k->n3 = (12 - 9 * b - 6 * c) / 6;
    k->n2 = (-18 + 12 * b + 6 * c) / 6;
    k->n0 = (6 - 2 * b) / 6;
    k->f3 = (-b - 6 * c) / 6;
    k->f2 = (6 * b + 30 * c) / 6;
    k->f1 = (-12 * b - 48 * c) / 6;
    k->f0 = (8 * b + 24 * c) / 6;
}

static double k_near(const cub_kernel *k, double t) { return (k->n3 * t + k->n2) * t * t + k->n0; }
static double k_far(const cub_kernel *k, double t) { return ((k->f3 * t + k->f2) * t + k->f1) * t + k->f0; }

/* One axis of a cubic lookup: the four voxels i-1 .. i+2 around x (as
 * offsets, clamped to the edges) and their weights. */
typedef struct cub_axis {
    size_t o[4];
    double w[4];
} cub_axis;

static void cub_setup(cub_axis *a, const cub_kernel *k, double u, int n, size_t stride)
{
    double x = voxel_coord(u, n);
    int i = (int)x;
    double f = x - i;
    for (int m = 0; m < 4; m++) {
        int j = i - 1 + m;
        j = j < 0 ? 0 : j > n - 1 ? n - 1 : j;
        a->o[m] = (size_t)j * stride;
    }
    /* distances from x to voxels i-1, i, i+1, i+2: 1+f, f, 1-f, 2-f */
    a->w[0] = k_far(k, 1 + f);
    a->w[1] = k_near(k, f);
    a->w[2] = k_near(k, 1 - f);
    a->w[3] = k_far(k, 2 - f);
}

/* The 4x4x4 voxels v[x + 4y + 16z] around p and each axis's weights. */
static void cub_voxels(const vld_dataset *d, const vld_filter *f, const double p[3],
                       cub_axis ax[3], double v[64])
{
    const vld_store *s = d->store;
    cub_kernel k;
    size_t st[3], off[64];
    cub_kernel_of(&k, f->b, f->c);
    strides(s, st);
    for (int a = 0; a < 3; a++)
        cub_setup(&ax[a], &k, p[a], s->dim[a], st[a]);
    for (int m = 0; m < 64; m++)
        off[m] = (size_t)d->channel + ax[0].o[m & 3] + ax[1].o[(m >> 2) & 3] + ax[2].o[m >> 4];
    fetch(s, off, 64, v);
}

static double sample_cubic(const vld_dataset *d, const vld_filter *f, const double p[3])
{
    cub_axis ax[3];
    double v[64], r = 0;
    cub_voxels(d, f, p, ax, v);
    for (int z = 0; z < 4; z++) {
        double rz = 0;
        for (int y = 0; y < 4; y++) {
            const double *row = v + 4 * y + 16 * z;
            double ry = 0;
            for (int x = 0; x < 4; x++)
                ry += ax[0].w[x] * row[x];
            rz += ax[1].w[y] * ry;
        }
        r += ax[2].w[z] * rz;
    }
    return r;
}

/* ---- entry points ------------------------------------------------------ */

double vld_sample(const vld_dataset *d, const vld_filter *f, const double p[3])
{
    if (outside(p))
        return 0;
    switch (f->type) {
    case VL_NN: return sample_nn(d, p);
    case VL_CUBIC: return sample_cubic(d, f, p);
    default: return sample_linear(d, p);
    }
}

/* The voxels (indices, clamped to the edges) and weights with which
 * filter f reconstructs at u on an axis of n voxels; returns their count. */
static int stencil(const vld_filter *f, double u, int n, int idx[4], double w[4])
{
    if (f->type == VL_NN) {
        idx[0] = nearest(u, n);
        w[0] = 1;
        return 1;
    }
    double x = voxel_coord(u, n);
    int i = (int)x;
    double t = x - i;
    if (f->type != VL_CUBIC) {
        idx[0] = i;
        idx[1] = i + 1 < n ? i + 1 : i;
        w[0] = 1 - t;
        w[1] = t;
        return 2;
    }
    cub_kernel k;
    cub_kernel_of(&k, f->b, f->c);
    for (int m = 0; m < 4; m++) {
        int j = i - 1 + m;
        idx[m] = j < 0 ? 0 : j > n - 1 ? n - 1 : j;
    }
    w[0] = k_far(&k, 1 + t);
    w[1] = k_near(&k, t);
    w[2] = k_near(&k, 1 - t);
    w[3] = k_far(&k, 2 - t);
    return 4;
}

/* Central difference along axis a at voxel v (one-sided at the edges), in
 * value per voxel. */
static double voxel_cd(const vld_dataset *d, const int v[3], int a)
{
    int n = d->store->dim[a], lo[3] = {v[0], v[1], v[2]}, hi[3] = {v[0], v[1], v[2]};
    lo[a] = v[a] > 0 ? v[a] - 1 : 0;
    hi[a] = v[a] < n - 1 ? v[a] + 1 : n - 1;
    if (hi[a] == lo[a])
        return 0;
    return (vld_voxel(d, hi[0], hi[1], hi[2]) - vld_voxel(d, lo[0], lo[1], lo[2])) / (hi[a] - lo[a]);
}

/* API.md semantics 4: the dataset's gradient is central differences in
 * voxel space through the current filter: the per-voxel central
 * differences reconstructed at p with the filter's own weights, times
 * voxels per unit.  Smooth across cells, unlike the derivative of the
 * trilinear interpolant, and the gradient shading expects. */
void vld_gradient(const vld_dataset *d, const vld_filter *f, const double p[3], double g[3])
{
    g[0] = g[1] = g[2] = 0;
    if (outside(p))
        return;
    int idx[3][4], n[3];
    double w[3][4];
    for (int a = 0; a < 3; a++)
        n[a] = stencil(f, p[a], d->store->dim[a], idx[a], w[a]);
    for (int z = 0; z < n[2]; z++)
        for (int y = 0; y < n[1]; y++)
            for (int x = 0; x < n[0]; x++) {
                double wt = w[0][x] * w[1][y] * w[2][z];
                int v[3] = {idx[0][x], idx[1][y], idx[2][z]};
                if (wt != 0)
                    for (int a = 0; a < 3; a++)
                        g[a] += wt * voxel_cd(d, v, a);
            }
    for (int a = 0; a < 3; a++)
        g[a] *= d->store->dim[a];
}
