/*
 * fast.c - recognising the commonest object program when its object
 * closes, and the view-independent tables the renderer's fast path reads
 * (fast.h; the sampling loops are in render/fast.c).
 *
 * The shape.  Walking the op list with each field's node function
 * (initially the constant 0):
 *   VLP_SET              the fields become a constant node;
 *   VLP_DATASET          the fields become the value node v; every such op
 *                        must read the same dataset, normalised alike,
 *                        through VL_NN or VL_LINEAR;
 *   VLP_MAP              the fields become a map node of the input field's
 *                        node (a map of a constant is a constant);
 *   VLP_ESTIMATE_NORMAL  only with VL_DATASETNORMALS and F last set by the
 *                        dataset: the normal is the dataset's gradient
 *                        (API.md semantics 4), exactly as vld_gradient
 *                        gives it;
 *   VLP_FLIP_NORMAL      negates it;
 * any other op, a spatial transfer function, a free-form deformation, a
 * boundary beyond the unit domain or a child object refuses the shape.
 * So every field at every sample is a function of the one value v, and
 * running these functions gives what the program gives.
 *
 * The tables.  The voxels of the channel are copied once: uint8 as they
 * are, x fastest, with VLP_FAST_PAD spare bytes (the renderer's 4-byte
 * gathers), anything else as float less the data's minimum.  The gradient
 * is not stored: the renderer takes it from these voxels.  Macro cells
 * are blocks of 8^3 cells; each holds the range of the voxels its
 * samples may read, widened by one voxel on every side so that a sample
 * a rounding error outside its block is still covered, and from it the
 * greatest opacity a sample there may take, exact for ramps and lookup
 * tables (their extremes lie at the range's ends and the knots inside).
 * A transparent block (bound <= 0) holds no visible sample; the leap table
 * is the chessboard distance to the nearest block that is not
 * transparent, so a ray can cross a whole cube of transparent blocks at
 * once.  For MIP the same distance is kept to the nearest block whose
 * bound exceeds each of a few levels, so a ray whose maximum has reached
 * a level crosses the blocks below it at once.  The gaps are the
 * intervals of v where the opacity is <= 0; for DVR each cell has a bit,
 * set when its eight voxels' values all lie in one gap, so that no sample
 * in it is visible (a trilinear value lies between its corners', in
 * floating point too, rounding being monotone); the fine grid marks each
 * 2^3 cells with one that is not, which the renderer's view map projects.
 * For MIP, whether the opacity rises over the data's values (rises())
 * tells the renderer's scan whether a lower value may tie.
 *
 * Memory: the copy (at most VLP_FAST_MAX_BYTES), the cell bits (one per
 * cell), the fine grid (a byte per 8 cells) and the block tables; a
 * larger dataset, like a failed allocation, leaves the object to the
 * general evaluator, whose image is the same within 1/255.  One channel
 * of uint8 data whose store has the pad the four-byte reads need (a
 * loaded file's has) is read where it is, not copied: the copy was as
 * large as the dataset, and it was written again each time an object
 * closed (two threads, the canonical scene made each frame: DVR and MIP
 * 256^2 3-4% faster, DVR 512^2 2%).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "model/eval.h"
#include "model/fast.h"

#define VLP_FAST_MAX_BYTES ((size_t)1 << 30)   /* the copy of the voxels */

/* ---- node functions ----------------------------------------------------- */

double vlp_fast_node(const vlp_fast *f, int k, double v)
{
    const vlp_fnode *n = &f->nodes[k];
    switch (n->kind) {
    case VLP_FN_CONST: return n->c;
    case VLP_FN_VALUE: return v;
    default: return vlp_map_value(n->map, n->j, vlp_fast_node(f, n->src, v));
    }
}

/* The values a node may take for inputs in a set: numbers in [lo, hi]
 * (when num) and NaN (when nan). */
typedef struct vrange {
    double lo, hi;
    int num, nan;
} vrange;

static void include(vrange *r, double x)
{
    if (isnan(x)) {
        r->nan = 1;
        return;
    }
    if (!r->num || x < r->lo)
        r->lo = x;
    if (!r->num || x > r->hi)
        r->hi = x;
    r->num = 1;
}

/* Component j of mapping m over [lo, hi]: the ends, and the knots inside
 * (a ramp's value at a knot; a lookup table's value from a knot on). */
static void map_range(const vls_mapping *m, int j, double lo, double hi, vrange *r)
{
    include(r, vlp_map_value(m, j, lo));
    include(r, vlp_map_value(m, j, hi));
    for (int i = 0; i < m->n; i++)
        if (m->x[i] > lo && (m->type == VL_LOOKUP ? m->x[i] <= hi : m->x[i] < hi))
            include(r, m->v[(size_t)i * (size_t)m->k + (size_t)j]);
}

static vrange node_range(const vlp_fast *f, int k, const vrange *in)
{
    const vlp_fnode *n = &f->nodes[k];
    vrange r = {0, 0, 0, 0};
    switch (n->kind) {
    case VLP_FN_CONST:
        include(&r, n->c);
        return r;
    case VLP_FN_VALUE:
        return *in;
    default: {
        vrange s = node_range(f, n->src, in);
        if (s.num)
            map_range(n->map, n->j, s.lo, s.hi, &r);
        if (s.nan)
            include(&r, vlp_map_value(n->map, n->j, NAN));
        return r;
    }
    }
}

/* ---- transparent values ---------------------------------------------------- */

/* Add [lo, hi] to f's gaps, joining it to the last one when they touch;
 * beyond VLP_FAST_GAPS the narrowest is dropped (fewer gaps only mean
 * more samples tested exactly). */
static void add_gap(vlp_fast *f, double lo, double hi)
{
    int n = f->n_gap;
    if (n > 0 && lo <= f->gap_hi[n - 1]) {
        f->gap_hi[n - 1] = hi > f->gap_hi[n - 1] ? hi : f->gap_hi[n - 1];
        return;
    }
    if (n == VLP_FAST_GAPS) {
        int w = 0;
        for (int i = 1; i < n; i++)
            if (f->gap_hi[i] - f->gap_lo[i] < f->gap_hi[w] - f->gap_lo[w])
                w = i;
        if (hi - lo <= f->gap_hi[w] - f->gap_lo[w])
            return;
        for (int i = w; i + 1 < n; i++) {
            f->gap_lo[i] = f->gap_lo[i + 1];
            f->gap_hi[i] = f->gap_hi[i + 1];
        }
        n--;
    }
    f->gap_lo[n] = lo;
    f->gap_hi[n] = hi;
    f->n_gap = n + 1;
}

/* Each gap's ends made transparent, so that a gap holds its ends.  An end
 * where a ramp crosses 0 is that crossing rounded, and the values beside
 * it may still have an opacity of 1e-16 (the ramp's own rounding): such
 * an end is moved inwards, an ulp at a time, to the first transparent
 * value, which makes every value between the ends transparent, a ramp
 * being monotone in floating point too.  A gap whose end finds no
 * transparent value within VLP_FAST_SNAP ulps is dropped (fewer gaps only
 * mean more samples tested exactly). */
#define VLP_FAST_SNAP 64
static void gap_ends(vlp_fast *f)
{
    int kept = 0;
    for (int g = 0; g < f->n_gap; g++) {
        double end[2] = {f->gap_lo[g], f->gap_hi[g]};
        int ok = 1;
        for (int e = 0; e < 2; e++) {
            double x = end[e], in = e ? -INFINITY : INFINITY;
            for (int s = 0; s < VLP_FAST_SNAP && isfinite(x) && vlp_fast_node(f, f->field[0], x) > 0; s++)
                x = nextafter(x, in);
            ok &= !(isfinite(x) && vlp_fast_node(f, f->field[0], x) > 0);
            end[e] = x;
        }
        if (!ok || !(end[0] <= end[1]))
            continue;
        f->gap_lo[kept] = end[0];
        f->gap_hi[kept] = end[1];
        kept++;
    }
    f->n_gap = kept;
}

/* The values v at which the opacity node is <= 0, as closed intervals in
 * ascending order, and whether it is non-decreasing in v; n_gap -1 when
 * the node is not a constant, v, or one transfer function of v. */
static void opacity_gaps(vlp_fast *f)
{
    const vlp_fnode *o = &f->nodes[f->field[0]];
    f->n_gap = 0;
    f->mono = 0;
    if (o->kind == VLP_FN_CONST) {
        if (o->c <= 0)
            add_gap(f, -INFINITY, INFINITY);
        f->mono = 1;
        return;
    }
    if (o->kind == VLP_FN_VALUE) {
        add_gap(f, -INFINITY, 0);
        f->mono = 1;
        return;
    }
    if (f->nodes[o->src].kind != VLP_FN_VALUE) {
        f->n_gap = -1;
        return;
    }
    const vls_mapping *m = o->map;
    int n = m->n;
    size_t k = (size_t)m->k, j = (size_t)o->j;
    const double *x = m->x;
    double below = m->type == VL_RAMP ? m->v[j] : 0, last = below;
    f->mono = 1;
    if (below <= 0)
        add_gap(f, -INFINITY, x[0]);
    for (int i = 0; i < n; i++) {
        double a = m->v[(size_t)i * k + j];
        double b = i + 1 < n ? m->v[(size_t)(i + 1) * k + j] : a;
        double hi = i + 1 < n ? x[i + 1] : INFINITY;
        if (!(a >= last))
            f->mono = 0;
        last = a;
        if (m->type == VL_LOOKUP || i + 1 == n) {
            if (a <= 0)
                add_gap(f, x[i], hi);
        } else if (a <= 0 && b <= 0) {
            add_gap(f, x[i], hi);
        } else if (a <= 0) {
            add_gap(f, x[i], x[i] + (hi - x[i]) * (-a / (b - a)));
        } else if (b <= 0) {
            add_gap(f, x[i] + (hi - x[i]) * (a / (a - b)), hi);
        }
    }
}

/* Whether a monotone opacity rises wherever it is > 0 over the data's
 * values va + vb [smin, smax]: then two samples of different values never
 * have the same opacity > 0 (the MIP scan may drop the lower of two at
 * once; where the opacity is flat an earlier lower one may tie, and the
 * first of equals is the pick).  Flat pieces over a single value count
 * as rising. */
static int rises(const vlp_fast *f)
{
    const vlp_fnode *o = &f->nodes[f->field[0]];
    if (o->kind == VLP_FN_CONST)
        return !(o->c > 0);
    if (o->kind == VLP_FN_VALUE)
        return 1;
    double a = f->va + f->vb * f->smin, b = f->va + f->vb * f->smax;
    double lo = a < b ? a : b, hi = a < b ? b : a;
    const vls_mapping *m = o->map;
    size_t k = (size_t)m->k, j = (size_t)o->j;
    int n = m->n;
    /* the pieces: below x[0] (RAMP: v[0], LOOKUP: 0), [x[i], x[i+1]), past x[n-1] */
    for (int i = -1; i < n; i++) {
        double x0 = i < 0 ? -INFINITY : m->x[i], x1 = i + 1 < n ? m->x[i + 1] : INFINITY;
        double v0 = i < 0 ? (m->type == VL_RAMP ? m->v[j] : 0) : m->v[(size_t)i * k + j];
        double v1 = i < 0 || i + 1 == n || m->type == VL_LOOKUP ? v0 : m->v[(size_t)(i + 1) * k + j];
        int wide = (x1 < hi ? x1 : hi) > (x0 > lo ? x0 : lo);   /* more than a value of the data */
        if (wide && (v0 > 0 || v1 > 0) && !(v1 > v0))
            return 0;
    }
    return 1;
}

/* Whether every value in [lo, hi] is transparent: the range in a gap
 * (its ends included: gap_ends). */
static int in_gap(const vlp_fast *f, double lo, double hi)
{
    for (int g = 0; g < f->n_gap; g++)
        if (lo >= f->gap_lo[g] && hi <= f->gap_hi[g])
            return 1;
    return 0;
}

/* Whether the stored values [lo, hi] are all transparent, as the
 * renderer computes a value from them (rounding is monotone, so every
 * value it interpolates between them lies between their images). */
static int clear_range(const vlp_fast *f, double lo, double hi)
{
    double a = f->va + f->vb * lo, b = f->va + f->vb * hi;
    if (!f->u8) {
        /* a difference of two floats may round in the interpolation */
        double w = 1e-9 * (fabs(a) + fabs(b));
        a -= w, b += w;
    }
    return in_gap(f, a < b ? a : b, a < b ? b : a);
}

/* Cell n (the bits' index, in fine unit u) is clear: its bit; else its
 * fine unit is not empty. */
static inline void mark_cell(vlp_fast *f, size_t n, size_t u, int clear)
{
    if (clear)
        f->clear[n >> 3] |= (uint8_t)(1u << (n & 7));
    else
        f->fine[u] = 1;
}

/* The bits' index of cell (0, j, k) and the fine grid's of its unit. */
static void row_start(const vlp_fast *f, int j, int k, size_t *n, size_t *u)
{
    *n = ((size_t)k * (size_t)f->cdim[1] + (size_t)j) * (size_t)f->cdim[0];
    *u = ((size_t)(k / VLP_FAST_FINE) * (size_t)f->fdim[1] + (size_t)(j / VLP_FAST_FINE)) *
         (size_t)f->fdim[0];
}

#define CLEAR_RUN 512   /* columns of a row of cells taken at once */

/* Row j of slab k for uint8 data: the least and greatest voxel of each
 * column of four (rows j, j + 1 of slices k, k + 1; sixteen columns at a
 * time with SSE2), then of each two columns side by side: a cell's eight.
 * top[lo] is the largest hi with [lo, hi] transparent (-1: none), so a
 * cell is then a table lookup. */
static void clear_row_u8(vlp_fast *f, int j, int k, const int *top)
{
    const ptrdiff_t *st = f->st;
    ptrdiff_t dy = f->dim[1] > 1 ? st[1] : 0, dz = f->dim[2] > 1 ? st[2] : 0;
    int dx = f->dim[0] > 1;
    const uint8_t *r0 = f->u8 + j * st[1] + k * st[2], *r1 = r0 + dy, *r2 = r0 + dz, *r3 = r1 + dz;
    uint8_t lo[CLEAR_RUN + 1], hi[CLEAR_RUN + 1];
    size_t n, u;
    row_start(f, j, k, &n, &u);
    for (int i0 = 0; i0 < f->cdim[0]; i0 += CLEAR_RUN) {
        int cells = f->cdim[0] - i0 < CLEAR_RUN ? f->cdim[0] - i0 : CLEAR_RUN;
        int cols = cells + dx, i = 0;   /* the columns of cells i0 .. i0 + cells - 1 */
#ifdef __SSE2__
        for (; i + 16 <= cols; i += 16) {
            int c = i0 + i;
            __m128i a = _mm_loadu_si128((const __m128i *)(const void *)(r0 + c));
            __m128i b = _mm_loadu_si128((const __m128i *)(const void *)(r1 + c));
            __m128i p = _mm_loadu_si128((const __m128i *)(const void *)(r2 + c));
            __m128i q = _mm_loadu_si128((const __m128i *)(const void *)(r3 + c));
            _mm_storeu_si128((__m128i *)(void *)(lo + i),
                             _mm_min_epu8(_mm_min_epu8(a, b), _mm_min_epu8(p, q)));
            _mm_storeu_si128((__m128i *)(void *)(hi + i),
                             _mm_max_epu8(_mm_max_epu8(a, b), _mm_max_epu8(p, q)));
        }
#endif
        for (; i < cols; i++) {
            int c = i0 + i;
            uint8_t a = r0[c] < r1[c] ? r0[c] : r1[c], b = r2[c] < r3[c] ? r2[c] : r3[c];
            uint8_t p = r0[c] > r1[c] ? r0[c] : r1[c], q = r2[c] > r3[c] ? r2[c] : r3[c];
            lo[i] = a < b ? a : b;
            hi[i] = p > q ? p : q;
        }
        for (i = 0; i < cells; i++) {
            int l = lo[i] < lo[i + dx] ? lo[i] : lo[i + dx];
            int h = hi[i] > hi[i + dx] ? hi[i] : hi[i + dx];
            mark_cell(f, n + (size_t)(i0 + i), u + (size_t)(i0 + i) / VLP_FAST_FINE, h <= top[l]);
        }
    }
}

/* Slab k of the cells' transparency bits and of the fine grid. */
static void clear_cells(vlp_fast *f, int k, const int *top)
{
    if (f->u8) {
        for (int j = 0; j < f->cdim[1]; j++)
            clear_row_u8(f, j, k, top);
        return;
    }
    const ptrdiff_t *st = f->st;
    ptrdiff_t dx = f->dim[0] > 1 ? st[0] : 0, dy = f->dim[1] > 1 ? st[1] : 0;
    ptrdiff_t dz = f->dim[2] > 1 ? st[2] : 0;
    for (int j = 0; j < f->cdim[1]; j++) {
        size_t n, u;
        row_start(f, j, k, &n, &u);
        for (int i = 0; i < f->cdim[0]; i++) {
            ptrdiff_t o = i * st[0] + j * st[1] + k * st[2];
            ptrdiff_t c[8] = {o, o + dx, o + dy, o + dx + dy, o + dz, o + dx + dz, o + dy + dz,
                              o + dx + dy + dz};
            double lo = INFINITY, hi = -INFINITY;
            int nan = 0;
            for (int m = 0; m < 8; m++) {
                double x = f->f32[c[m]];
                nan |= !isfinite(x);
                lo = x < lo ? x : lo;
                hi = x > hi ? x : hi;
            }
            /* never clear with an inf or NaN: an interpolation may be NaN */
            mark_cell(f, n + (size_t)i, u + (size_t)i / VLP_FAST_FINE,
                      !nan && clear_range(f, lo, hi));
        }
    }
}

typedef struct clear_job {
    vlp_fast *f;
    int top[256];
} clear_job;

/* Slabs 8 g .. 8 g + 7 (any thread): their bits start on a byte, and
 * their fine units are their own (8 is a multiple of VLP_FAST_FINE), so
 * no two items write the same byte. */
static void clear_slabs(void *ctx, int g)
{
    clear_job *job = ctx;
    for (int k = 8 * g; k < 8 * g + 8 && k < job->f->cdim[2]; k++)
        clear_cells(job->f, k, job->top);
}

/* ---- the shape -------------------------------------------------------------- */

static int add_node(vlp_fast *f, vlp_fnode n)
{
    if (f->n_nodes == VLP_FAST_NODES)
        return -1;
    f->nodes[f->n_nodes] = n;
    return f->n_nodes++;
}

static void assign(vlp_fast *f, int fields, int node)
{
    for (int i = 0; i < VLS_NFIELDS; i++)
        if (fields & (1 << i))
            f->field[i] = node;
}

/* Walk o's program (see the top of the file); 0 when it has another shape.
 * *dop is the dataset op, *normal whether the program estimates a normal. */
static int shape(const vls_object *o, vlp_fast *f, const vlp_op **dop, int *normal)
{
    int value = -1, f_from_ds = 0, sign = 0;
    *dop = NULL;
    f->n_nodes = 0;
    add_node(f, (vlp_fnode){.kind = VLP_FN_CONST});
    assign(f, VLS_ALLFIELDS, 0);
    for (int i = 0; i < o->n_ops; i++) {
        const vlp_op *op = &o->ops[i];
        int node;
        switch (op->kind) {
        case VLP_SET:
            node = add_node(f, (vlp_fnode){.kind = VLP_FN_CONST, .c = op->c});
            break;
        case VLP_DATASET:
            if (op->filter.type != VL_NN && op->filter.type != VL_LINEAR)
                return 0;
            if (*dop && ((*dop)->ds != op->ds || (*dop)->normalise != op->normalise ||
                         (*dop)->filter.type != op->filter.type))
                return 0;
            *dop = op;
            if (value < 0)
                value = add_node(f, (vlp_fnode){.kind = VLP_FN_VALUE});
            node = value;
            break;
        case VLP_MAP: {
            int src = f->field[op->src];
            if (f->nodes[src].kind == VLP_FN_CONST)
                node = add_node(f, (vlp_fnode){.kind = VLP_FN_CONST,
                                               .c = vlp_map_value(op->map, op->j,
                                                                  f->nodes[src].c)});
            else
                node = add_node(f, (vlp_fnode){.kind = VLP_FN_MAP, .src = src, .map = op->map,
                                               .j = op->j});
            break;
        }
        case VLP_ESTIMATE_NORMAL:
            if (!(o->set.toggles & VL_DATASETNORMALS) || !f_from_ds)
                return 0;
            sign = 1;
            continue;
        case VLP_FLIP_NORMAL:
            sign = -sign;
            continue;
        default:
            return 0;
        }
        if (node < 0)
            return 0;
        assign(f, op->fields, node);
        if (op->fields & VL_F)
            f_from_ds = op->kind == VLP_DATASET;
    }
    *normal = sign;
    return *dop != NULL;
}

/* ---- tables ------------------------------------------------------------------- */

/* Slab k of the copy of the voxels (any thread). */
static void copy_slab(void *ctx, int k)
{
    vlp_fast *f = ctx;
    const vld_dataset *d = f->ds;
    const vld_store *s = d->store;
    size_t X = (size_t)f->dim[0], n = (size_t)k * (size_t)f->dim[1] * X;
    if (f->u8_own) {
        const uint8_t *src = (const uint8_t *)s->data + (size_t)d->channel + n * (size_t)s->k;
        if (s->k == 1)
            memcpy(f->u8_own + n, src, (size_t)f->dim[1] * X);   /* one channel: as it is */
        else
            for (size_t m = 0; m < (size_t)f->dim[1] * X; m++)
                f->u8_own[n + m] = src[m * (size_t)s->k];
        return;
    }
    for (int j = 0; j < f->dim[1]; j++)
        for (int i = 0; i < f->dim[0]; i++)
            f->f32[n + (size_t)j * X + (size_t)i] = (float)(vld_voxel(d, i, j, k) - f->base);
}

/* Slab k of the cells' maxima (any thread): per row, the greatest of the
 * four rows (j or j + 1, k or k + 1) at each voxel, then of it and the
 * next voxel's. */
static void cellmax_slab(void *ctx, int k)
{
    vlp_fast *f = ctx;
    size_t X = (size_t)f->dim[0], Y = (size_t)f->dim[1];
    size_t dz = k + 1 < f->dim[2] ? X * Y : 0;
    for (size_t j = 0; j < Y; j++) {
        size_t n = X * (j + Y * (size_t)k), dy = j + 1 < Y ? X : 0;
        const uint8_t *r0 = f->u8 + n, *r1 = r0 + dy, *r2 = r0 + dz, *r3 = r2 + dy;
        uint8_t *m = f->cellmax + n;
        for (size_t i = 0; i < X; i++) {
            uint8_t a = r0[i] > r1[i] ? r0[i] : r1[i], b = r2[i] > r3[i] ? r2[i] : r3[i];
            m[i] = a > b ? a : b;
        }
        for (size_t i = 0; i + 1 < X; i++)   /* m[i + 1] still the rows' own */
            m[i] = m[i] > m[i + 1] ? m[i] : m[i + 1];
    }
}

/* Raw voxel n of the channel as the renderer reads it. */
static double stored(const vlp_fast *f, int i, int j, int k)
{
    ptrdiff_t n = i * f->st[0] + j * f->st[1] + k * f->st[2];
    return f->u8 ? f->u8[n] : f->f32[n];
}

/* Block (bx, by, bz): the opacity bound from its voxels' range. */
static void block_bound(vlp_fast *f, int bx, int by, int bz)
{
    int b[3] = {bx, by, bz}, lo[3], hi[3];
    for (int a = 0; a < 3; a++) {
        lo[a] = b[a] * VLP_FAST_BLOCK - 1;
        hi[a] = b[a] * VLP_FAST_BLOCK + VLP_FAST_BLOCK + 1;
        lo[a] = lo[a] < 0 ? 0 : lo[a];
        hi[a] = hi[a] > f->dim[a] - 1 ? f->dim[a] - 1 : hi[a];
    }
    vrange raw = {0, 0, 0, 0};
    if (f->u8) {
        int mn = 255, mx = 0, w = hi[0] - lo[0] + 1;
#ifdef __SSE2__
        /* a row's w (<= 16) voxels in one load, the lanes past them kept
         * out of the least (255) and the greatest (0); a load that would
         * pass the copy's end is left to the scalar loop */
        const uint8_t *end = f->u8 + (size_t)f->dim[0] * f->dim[1] * f->dim[2] + VLP_FAST_PAD;
        __m128i keep = _mm_cmpgt_epi8(_mm_set1_epi8((char)w),
                                      _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
        __m128i ones = _mm_set1_epi8((char)255), pad = _mm_andnot_si128(keep, ones);
        __m128i vmn = ones, vmx = _mm_setzero_si128();
#endif
        for (int k = lo[2]; k <= hi[2]; k++)
            for (int j = lo[1]; j <= hi[1]; j++) {
                const uint8_t *row = f->u8 + j * f->st[1] + k * f->st[2] + lo[0];
#ifdef __SSE2__
                if (w <= 16 && row + 16 <= end) {
                    __m128i v = _mm_loadu_si128((const __m128i *)(const void *)row);
                    vmn = _mm_min_epu8(vmn, _mm_or_si128(v, pad));
                    vmx = _mm_max_epu8(vmx, _mm_and_si128(v, keep));
                    continue;
                }
#endif
                for (int i = 0; i < w; i++) {
                    mn = row[i] < mn ? row[i] : mn;
                    mx = row[i] > mx ? row[i] : mx;
                }
            }
#ifdef __SSE2__
        /* the sixteen lanes' least and greatest, halving */
#define FOLD(sh) (vmn = _mm_min_epu8(vmn, _mm_srli_si128(vmn, sh)), \
                  vmx = _mm_max_epu8(vmx, _mm_srli_si128(vmx, sh)))
        FOLD(8);
        FOLD(4);
        FOLD(2);
        FOLD(1);
#undef FOLD
        int lmn = _mm_cvtsi128_si32(vmn) & 255, lmx = _mm_cvtsi128_si32(vmx) & 255;
        mn = lmn < mn ? lmn : mn;
        mx = lmx > mx ? lmx : mx;
#endif
        raw = (vrange){mn, mx, 1, 0};
    } else {
        for (int k = lo[2]; k <= hi[2]; k++)
            for (int j = lo[1]; j <= hi[1]; j++)
                for (int i = lo[0]; i <= hi[0]; i++) {
                    double x = stored(f, i, j, k);
                    include(&raw, x);
                    if (isinf(x))
                        raw.nan = 1;   /* inf - inf in an interpolation */
                }
    }
    vrange in = {0, 0, 0, raw.nan};
    if (raw.num) {
        double a = f->va + f->vb * raw.lo, c = f->va + f->vb * raw.hi;
        in.lo = a < c ? a : c;
        in.hi = a < c ? c : a;
        in.num = 1;
    }
    if (raw.num) {
        f->smin = raw.lo < f->smin ? raw.lo : f->smin;
        f->smax = raw.hi > f->smax ? raw.hi : f->smax;
    }
    vrange o = node_range(f, f->field[0], &in);
    size_t n = ((size_t)bz * (size_t)f->bdim[1] + (size_t)by) * (size_t)f->bdim[0] + (size_t)bx;
    f->bmax[n] = o.num && o.hi > 0 ? o.hi : 0;
}

/* Distance table d: the chessboard distance from each block to the
 * nearest block whose bound exceeds thr (255 at most), by two raster
 * passes over the 26-neighbourhood. */
static void distance_table(const vlp_fast *f, double thr, uint8_t *d)
{
    int X = f->bdim[0], Y = f->bdim[1], Z = f->bdim[2];
    for (int pass = 0; pass < 2; pass++)
        for (int s = 0; s < X * Y * Z; s++) {
            int n = pass ? X * Y * Z - 1 - s : s, i = n % X, j = n / X % Y, k = n / (X * Y);
            if (pass == 0)
                d[n] = f->bmax[n] > thr ? 0 : 255;
            int best = d[n];
            for (int dz = -1; dz <= 1; dz++)
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int a = i + dx, b = j + dy, c = k + dz, m = (c * Y + b) * X + a;
                        /* the neighbours a raster pass has already seen */
                        if (a < 0 || b < 0 || c < 0 || a >= X || b >= Y || c >= Z ||
                            (pass == 0 ? m >= n : m <= n))
                            continue;
                        if (d[m] + 1 < best)
                            best = d[m] + 1;
                    }
            d[n] = (uint8_t)best;
        }
}

/* MIP's leap tables: level l at l / VLP_FAST_LEVELS of the greatest
 * bound (level 0, at 0, is the leap table); 0 when memory runs out. */
static int level_tables(vlp_fast *f, size_t nb)
{
    double top = 0;
    for (size_t n = 0; n < nb; n++)
        top = f->bmax[n] > top ? f->bmax[n] : top;
    f->lleap[0] = f->leap;
    for (int l = 1; l < VLP_FAST_LEVELS; l++) {
        f->lthr[l] = top * l / VLP_FAST_LEVELS;
        if (!(f->lleap[l] = vl_malloc(nb)))
            return 0;
        distance_table(f, f->lthr[l], f->lleap[l]);
    }
    return 1;
}

int vlp_nofast(const char *what)
{
    const char *off = getenv("VL_NOFAST");
    if (!off || !*off || !strcmp(off, "0"))
        return 0;
    if (what)
        return !strcmp(off, what);
    return strcmp(off, "simd") != 0 && strcmp(off, "map") != 0 && strcmp(off, "solo") != 0;
}

/* The view map's units as rows of bits (vlp_fast urow): the renderer
 * finds a row's runs of units that are not empty a word at a time, where
 * reading them one by one was two thirds of making the map (DVR 256^2:
 * 0.2 ms a frame); and how many of them each slab holds (uslab), by
 * which it shares the map's making among threads. */
static void unit_rows(vlp_fast *f)
{
    memcpy(f->udim, f->fine ? f->fdim : f->bdim, sizeof f->udim);
    const int *d = f->udim;
    size_t units = (size_t)d[0] * (size_t)d[1] * (size_t)d[2], words = units / 64 + 1;
    f->urow[0] = vl_calloc(words, sizeof *f->urow[0]);
    f->urow[1] = vl_calloc(words, sizeof *f->urow[1]);
    f->uslab[0] = vl_calloc((size_t)d[0] + (size_t)d[1] + (size_t)d[2], sizeof *f->uslab[0]);
    if (!f->urow[0] || !f->urow[1] || !f->uslab[0]) {
        vl_free(f->urow[0]);
        vl_free(f->urow[1]);
        vl_free(f->uslab[0]);
        f->urow[0] = f->urow[1] = NULL;
        f->uslab[0] = NULL;
        return;
    }
    f->uslab[1] = f->uslab[0] + d[0];
    f->uslab[2] = f->uslab[1] + d[1];
    size_t n = 0;
    for (int k = 0; k < d[2]; k++)
        for (int j = 0; j < d[1]; j++)
            for (int i = 0; i < d[0]; i++, n++) {
                if (!(f->fine ? f->fine[n] : f->bmax[n] > 0))
                    continue;
                /* along x the rows are the units' order; along y row x + X z */
                size_t by = ((size_t)k * (size_t)d[0] + (size_t)i) * (size_t)d[1] + (size_t)j;
                f->urow[0][n >> 6] |= (uint64_t)1 << (n & 63);
                f->urow[1][by >> 6] |= (uint64_t)1 << (by & 63);
                f->uslab[0][i]++;
                f->uslab[1][j]++;
                f->uslab[2][k]++;
            }
}

vlp_fast *vlp_fast_build(const vls_object *o)
{
    if (vlp_nofast(NULL) || o->parent || o->n_stf || o->n_ffd)
        return NULL;
    for (int a = 0; a < 3; a++)
        if (!(o->boundary[a] <= 1))
            return NULL;   /* outside the unit domain a dataset reads 0 */
    vlp_fast *f = vl_calloc(1, sizeof *f);
    const vlp_op *dop;
    int sign;
    if (!f || !shape(o, f, &dop, &sign)) {
        vl_free(f);
        return NULL;
    }
    const vld_dataset *d = dop->ds;
    const vld_store *s = d->store;
    f->ds = d;
    memcpy(f->dim, s->dim, sizeof f->dim);
    f->nn = dop->filter.type == VL_NN;
    double nf = dop->normalise && d->max > d->min ? (d->nmax - d->nmin) / (d->max - d->min) : 1;
    size_t voxels = (size_t)s->dim[0] * (size_t)s->dim[1] * (size_t)s->dim[2], nb = 1;
    double vbase = s->type == VL_UINT8 || !isfinite(d->min) ? 0 : d->min;
    if (voxels > VLP_FAST_MAX_BYTES / sizeof(float)) {
        vl_free(f);
        return NULL;
    }
    if (s->type == VL_UINT8 && s->k == 1 && s->pad >= VLP_FAST_PAD)
        f->u8 = s->data;   /* read where they are */
    else if (s->type == VL_UINT8)
        f->u8 = f->u8_own = vl_calloc(voxels + VLP_FAST_PAD, 1);
    else
        f->f32 = vl_malloc(voxels * sizeof *f->f32);
    f->st[0] = 1;
    f->st[1] = s->dim[0];
    f->st[2] = (ptrdiff_t)s->dim[0] * s->dim[1];
    f->base = vbase;
    f->va = dop->normalise && d->max > d->min ? d->nmin + (vbase - d->min) * nf : vbase;
    f->vb = nf;
    /* the gradient as the renderer computes it is twice the central
     * difference; the normal is needed where it is shaded or reflects */
    int normal = sign && o->set.render_type == VL_DVR &&
                 (o->set.toggles & (VL_RECEIVELIGHT | VL_REFLECTOBJECTS));
    f->gscale = normal ? 0.5 * sign * nf : 0;
    for (int a = 0; a < 3; a++) {
        int cells = f->cdim[a] = s->dim[a] > 1 ? s->dim[a] - 1 : 1;
        f->bdim[a] = (cells + VLP_FAST_BLOCK - 1) / VLP_FAST_BLOCK;
        nb *= (size_t)f->bdim[a];
    }
    f->bmax = vl_malloc(nb * sizeof *f->bmax);
    f->leap = vl_malloc(nb);
    if ((!f->u8 && !f->f32) || !f->bmax || !f->leap) {
        vlp_fast_free(f);
        return NULL;
    }
    if (f->u8_own || f->f32)
        vl_parallel_for(s->dim[2], vl_thread_count(), copy_slab, f);
    f->smin = INFINITY;
    f->smax = -INFINITY;
    for (int k = 0; k < f->bdim[2]; k++)
        for (int j = 0; j < f->bdim[1]; j++)
            for (int i = 0; i < f->bdim[0]; i++)
                block_bound(f, i, j, k);
    distance_table(f, 0, f->leap);
    for (size_t n = 0; n < nb; n++)
        f->n_blocks += f->bmax[n] > 0;
    if (o->set.render_type == VL_MIP && !level_tables(f, nb)) {
        vlp_fast_free(f);
        return NULL;
    }
    opacity_gaps(f);
    f->rises = f->mono && rises(f);
    if (o->set.render_type == VL_MIP && f->u8 && !f->nn && f->rises && f->vb > 0) {
        /* the float MIP's bound per sample (render/fast.c mip_cells_setup) */
        if (!(f->cellmax = vl_malloc(voxels + VLP_FAST_PAD))) {
            vlp_fast_free(f);
            return NULL;
        }
        memset(f->cellmax + voxels, 0, VLP_FAST_PAD);
        vl_parallel_for(s->dim[2], vl_thread_count(), cellmax_slab, f);
    }
    gap_ends(f);
    if (f->n_gap >= 0 && o->set.render_type == VL_DVR) {   /* the DVR loop reads them */
        size_t cells = (size_t)f->cdim[0] * (size_t)f->cdim[1] * (size_t)f->cdim[2], units = 1;
        for (int a = 0; a < 3; a++) {
            f->fdim[a] = (f->cdim[a] + VLP_FAST_FINE - 1) / VLP_FAST_FINE;
            units *= (size_t)f->fdim[a];
        }
        if (!(f->clear = vl_calloc(cells / 8 + 1, 1)) || !(f->fine = vl_calloc(units, 1))) {
            vlp_fast_free(f);
            return NULL;
        }
        clear_job job = {.f = f};
        for (int lo = 0; f->u8 && lo < 256; lo++) {
            job.top[lo] = lo - 1;   /* [lo, hi] transparent grows with hi until it is not */
            while (job.top[lo] < 255 && clear_range(f, lo, job.top[lo] + 1))
                job.top[lo]++;
        }
        vl_parallel_for((f->cdim[2] + 7) / 8, vl_thread_count(), clear_slabs, &job);
        for (size_t n = 0; n < units; n++)
            f->n_fine += f->fine[n];
    }
    unit_rows(f);
    return f;
}

void vlp_fast_free(vlp_fast *f)
{
    if (!f)
        return;
    vl_free(f->u8_own);
    vl_free(f->cellmax);
    vl_free(f->f32);
    vl_free(f->clear);
    vl_free(f->fine);
    vl_free(f->urow[0]);
    vl_free(f->urow[1]);
    vl_free(f->uslab[0]);
    vl_free(f->bmax);
    for (int l = 1; l < VLP_FAST_LEVELS; l++)
        vl_free(f->lleap[l]);
    vl_free(f->leap);
    vl_free(f);
}
