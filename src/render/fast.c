/*
 * fast.c - the sampling loops of objects whose program has a fast form
 * (model/fast.h: a dataset, transfer functions of it, constants, the
 * dataset's gradient as the normal).  They give what trace.c's general
 * loop gives for the same ray, sample for sample, without the evaluator.
 *
 * A ray's samples t = t0 + (k + 1/2) s are points of one line in voxel
 * coordinates, x(k) = xs + k xd (voxel i at i), so a sample costs a few
 * multiply-adds to place, a trilinear (or nearest) read of the voxels
 * where they are stored, and the node function of the opacity.  Where it
 * is visible and shaded it also takes the gradient (vld_gradient's
 * per-voxel central differences, one-sided at the edges, reconstructed
 * with the filter's weights) from the same voxels, and the other fields;
 * shading is API.md semantics 6 as shade.c computes it, for the cases the
 * fast path takes (no shadows, no reflection).  Arithmetic is in double,
 * as in the general path, so the two agree to rounding, but for the two
 * float paths of fast_simd.c (their images held to the general path's
 * bound of 1/255): a lean object's DVR with an opacity of at most
 * VLR_F8_KNOTS knots, eight samples at once (vlr_dvr8), and the MIP pick
 * of an opacity that rises (vlr_scan_max).  They march without the
 * block walk (1. below): at each run of samples (DVR eight, MIP sixteen)
 * they look up the block of the first and leave it, and the cube of
 * blocks around it its leap table gives, when it is transparent (MIP:
 * cannot beat the maximum).
 * Against the double scans, exact samples and walk, one thread: DVR
 * 512^2 34% faster, MIP 512^2 20%.  A lean object's
 * samples (constant fields, directional lights; uint8 trilinear data)
 * wait in fours for their colours, which fast_simd.c's vlr_shade4 makes
 * at once with the same operations (the ray's colour adds them up in
 * the samples' order, so nothing changes but the speed; DVR 512^2: 15%
 * fewer instructions, 14-18% faster).
 *
 * Skipping, coarse to fine; each skip is exact (a skipped sample has
 * opacity 0, or for MIP cannot be the pick):
 *   0. The view (orthographic views): a map of where the rays meet blocks
 *      that are not transparent (vlr_fast_view) starts each ray at the
 *      first it can meet and ends it past the last; image blocks whose
 *      rays meet none are background without a ray traced (render.c).
 *   1. Blocks.  The samples are walked block by block of the macro-cell
 *      grid (a 3D DDA in sample units, fwalk).  In a transparent block the
 *      ray jumps past the cube of blocks the leap table says is
 *      transparent.  MIP skips a block whose bound cannot beat the
 *      maximum so far (a sample equal to it would not be picked: the first
 *      of equals wins), jumping past the cube of blocks whose bounds are
 *      below the highest level the maximum has reached (the level leap
 *      tables), and leaves a block once its bound is reached.  A block's bounds hold
 *      for any point within a voxel of it (model/fast.c), so a walk that
 *      is a rounding error off loses nothing.
 *   2. Cells (DVR).  In a block that is not transparent, a sample whose
 *      cell has all its voxels' values in a transparent gap (model/fast.c's
 *      bits) is not evaluated: its value lies between them.  The float DVR
 *      tests the cells so only up to a ray's first cell that is not clear.
 *   3. Scans (fast_simd.c, AVX2).  Eight samples are reconstructed at
 *      once in float.  MIP, with an opacity that never decreases as the
 *      value grows: only those that may be the pick (not below the
 *      greatest value so far, nor below another of the eight, by more
 *      than the float error; an earlier one, where the opacity has flat
 *      pieces) are evaluated in double.  DVR: only those whose value may
 *      lie outside the opacity's first transparent gap (by the same
 *      error) are (5% fewer instructions, 2% faster: nearly only the
 *      visible samples are then read exactly).
 *   4. The seed (MIP).  A ray first takes its sample at the depth where
 *      the thread's previous ray found its pick: a lower bound of its
 *      maximum from the start, so level 1 skips more (MIP 512^2 11%
 *      faster).
 * VL_NOFAST=simd leaves out the scans, the float paths, the SSE2 placing
 * and the shading in fours, VL_NOFAST=map the view map (tests compare
 * them).
 * (Tried and dropped, as they did not pay here: the gradient from six float
 * interpolations at once; macro cells of 4 (a longer walk); a byte per
 * cell giving how far all cells around are clear, to leap over clear
 * runs within a block (3% fewer instructions, slower: the table is 8
 * times the bits' size); for MIP, starting each ray from a guess of its
 * maximum's value taken from the ray before, scanning again when it finds
 * nothing above it (no fewer instructions at 90% of the last pick, more
 * above: the seed, a sample of the ray itself, needs no second scan);
 * for MIP, seeds of 3, 5 or 9 samples around the last pick's depth (4 to
 * 18% slower than one);
 * for MIP, listing a ray's blocks and scanning them from the highest
 * bound down (the scans halve, the walk without the level leaps costs
 * more than they save); the gradient of inner cells by six AVX2 gathers
 * of the corners' differences (a sixth fewer instructions, no faster:
 * gathers are slow); placing samples without the clamps in blocks with
 * blocks on every side (2% fewer instructions); one call scanning MIP
 * batches until one has a candidate (nearly every batch has one); an
 * AVX2 scan of the DVR cells' bits, four samples a call (the calls cost
 * more than the ~15 instructions a sample the scalar test saves); a
 * table of each voxel's central differences made at close, six bytes a
 * voxel (5% fewer instructions, no faster: its reads miss the cache the
 * voxels' hit); the gradient's x and y components as an SSE2 pair (10%
 * more instructions in it: making the pairs costs what they save); for
 * the MIP scan, a bound per cell (the greatest voxel within a voxel of
 * it) gathered first to drop batches none of whose samples can reach the
 * maximum (3% more instructions, 10% slower: the bound is too loose to
 * drop many, and its gather is paid by every batch); a second copy of
 * the voxels, each beside its neighbour along y, for the float paths to
 * read a cell's corners and the inner gradient with half the gathers
 * (5-7% faster on one thread; on two, with the object made again each
 * frame as the benchmark does, DVR 256^2 7% and MIP 256^2 11% slower);
 * the colours of the view's rays' inner samples queued across rays, to be
 * made eight at once (half the shading calls, no faster: a gather's cost
 * is its distinct lanes'); the block of a sample placed as an SSE2 pair;
 * in vlr_dvr8, the eight samples' cells' bits gathered first, to return
 * when all are clear (a third of the calls at 512^2 return so, 2% faster
 * on one thread, up to 2% slower on two); a ray's view test (vlr_view_ray)
 * made once for fray_narrow and fshade_init (no faster); the colours of
 * a ray's inner samples made eight at a time across its calls of eight,
 * the lanes packed in registers (no faster; 20% slower where the shading
 * was not inlined); the gradient's row offsets kept with the object
 * instead of made each call (no faster); a lone object's batches of rays
 * run across a row of blocks, four blocks' rays at a time instead of
 * one's (no faster); the view map's cells of 2 at 512^2 (as fast on two
 * threads, 1% faster on one).  The MIP bound per cell above would drop
 * 30% of the sixteen-sample runs the march scans at 512^2, 38% of the
 * scans of eight.)
 *
 * Which objects: DVR objects without refraction, without reflection (no
 * VL_REFLECTOBJECTS, or a specular coefficient that is never > 0) and
 * without received shadows (or no lights), lit by at most VLR_FAST_LIGHTS
 * lights; MIP objects.  Each colour and shadow ray that meets a fast DVR
 * object alone runs vlr_fast_dvr; trace.c's MIP scan of a fast object
 * runs vlr_fast_mip whatever else the ray meets.
 */
#include <math.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "model/plan.h"
#include "render/fast.h"

/* Whether field index i of f is a constant; its value in *c. */
static int is_const(const vlp_fast *f, int i, double *c)
{
    const vlp_fnode *n = &f->nodes[f->field[i]];
    *c = n->c;
    return n->kind == VLP_FN_CONST;
}

/* Whether f's volume is small enough for the AVX2 code: float positions
 * exact enough for the scan's delta, voxel offsets in int. */
static int simd_dims(const vlp_fast *f)
{
    return f->dim[0] <= VLR_SIMD_DIM && f->dim[1] <= VLR_SIMD_DIM && f->dim[2] <= VLR_SIMD_DIM;
}

/* The scan's object part, and whether it serves the object's MIP. */
static void scan_setup(vlr_fast *fa)
{
    const vlp_fast *pf = fa->pf;
    vlr_scan *sc = &fa->scan;
    fa->simd_mip = fa->scan_ok = 0;
    if (!fa->simd || !vlr_simd_ok() || pf->nn || !simd_dims(pf))
        return;
    for (int a = 0; a < 3; a++) {
        sc->hi[a] = (float)fa->hi[a];
        sc->cmax[a] = fa->cmax[a];
        sc->st[a] = (int)pf->st[a];
        sc->dn[a] = (int)fa->st[a];
    }
    sc->u8 = pf->u8;
    sc->rises = pf->rises;
    sc->f32 = pf->f32;
    sc->va = (float)pf->va;
    sc->vb = (float)pf->vb;
    /* How far a scan's float value may be from the double one.  A float
     * position xs + k xd errs by a few units in the last place of the
     * largest coordinate, < 2.4e-7 n voxel for n voxels a side: take
     * 1e-6 n.  The value then errs by at most 3 x that x the largest step
     * between voxels (< the data's range), plus the rounding of seven
     * interpolations and of va + vb x (1e-6 of the largest magnitude is
     * far above either). */
    double range = pf->smax - pf->smin, big = fmax(fabs(pf->smin), fabs(pf->smax));
    if (!(range >= 0) || !isfinite(range))
        return;
    double n = fmax(fmax(pf->dim[0], pf->dim[1]), pf->dim[2]);
    fa->delta = fabs(pf->vb) * (3 * range * 1e-6 * n + 1e-6 * big) +
                1e-6 * (fabs(pf->va) + fabs(pf->vb) * big);
    fa->scan_ok = 1;
    fa->simd_mip = pf->mono;
    fa->vstart =
        pf->mono && pf->n_gap > 0 && pf->gap_lo[0] == -INFINITY ? pf->gap_hi[0] : -INFINITY;
}

/* The first transparent gap as the bounds of one closed interval: a
 * sample whose value lies in it is transparent without its opacity being
 * computed (most of the samples the march reads are); and for a DVR
 * object (dvr), the bounds the AVX2 scan drops samples by. */
static void dvr_gap(vlr_fast *fa, int dvr)
{
    const vlp_fast *pf = fa->pf;
    int gap = pf->n_gap > 0;   /* its ends are transparent or infinite (model/fast.c) */
    fa->glo = gap ? pf->gap_lo[0] : INFINITY;   /* none: an empty interval */
    fa->ghi = gap ? pf->gap_hi[0] : -INFINITY;
    /* the scan's bounds: a float value beyond lo and below hi is within
     * delta of a value strictly inside the gap (floats rounded inwards) */
    double lo = fa->glo + fa->delta, hi = fa->ghi - fa->delta;
    float flo = (float)lo, fhi = (float)hi;
    if ((double)flo < lo)
        flo = nextafterf(flo, INFINITY);
    if ((double)fhi > hi)
        fhi = nextafterf(fhi, -INFINITY);
    fa->slo = flo;
    fa->shi = fhi;
    fa->simd_dvr = dvr && fa->scan_ok && flo < fhi;
}

/* Whether a lean object's DVR samples may be shaded four at once
 * (vlr_shade4: uint8 trilinear data, a whole exponent). */
static int shade4_ok(const vlr_fast *fa)
{
    const vlp_fast *pf = fa->pf;
    double ne = fa->f[7] > 0 ? fa->f[7] : 0;   /* as colour_lean takes it */
    return VLR_SHADE4 && fa->lean && fa->simd && vlr_simd_ok() && pf->u8 && !pf->nn &&
           ne <= 64 && ne == (int)ne && simd_dims(pf);
}

/* The steepest piece of ramp m's component j (its greatest |dv / dx|). */
static double ramp_slope(const vls_mapping *m, int j)
{
    double top = 0;
    for (int i = 0; i + 1 < m->n; i++) {
        double dv = m->v[(size_t)(i + 1) * (size_t)m->k + (size_t)j] -
                    m->v[(size_t)i * (size_t)m->k + (size_t)j];
        top = fmax(top, fabs(dv / (m->x[i + 1] - m->x[i])));
    }
    return top;
}

/* Whether field i's values are near enough to their doubles when taken
 * from a float value (the float paths): a constant, or a ramp of the
 * value whose steepest piece moves less than 1/512 (half an 8-bit level)
 * over delta, the bound on a float value's error.  A lookup table is a
 * step where the float and the double may fall on either side: not in
 * float.  (The error of the float position grows with the volume's size,
 * and delta with it: a long volume under a steep ramp stays in double.) */
static int float_ok(const vlr_fast *fa, int i)
{
    const vlp_fast *pf = fa->pf;
    const vlp_fnode *n = &pf->nodes[pf->field[i]];
    if (n->kind == VLP_FN_CONST)
        return 1;
    return fa->scan_ok && n->kind == VLP_FN_MAP && pf->nodes[n->src].kind == VLP_FN_VALUE &&
           n->map->type == VL_RAMP && fa->delta * ramp_slope(n->map, n->j) <= 1.0 / 512;
}

/* x, in float, in all eight of l. */
static void lanes(vlr_lanes l, double x)
{
    for (int i = 0; i < 8; i++)
        l[i] = (float)x;
}

/* The float DVR's terms (vlr_dvr8), for a lean object shaded in fours
 * whose opacity is a transfer function of the value of at most
 * VLR_F8_KNOTS knots; 0 when it cannot serve the object. */
static int dvr8_setup(const vlr_ctx *c, const vlr_obj *ob, vlr_fast *fa)
{
    const vlp_fast *pf = fa->pf;
    const vlp_fnode *on = &pf->nodes[pf->field[0]];
    if (ob->type != VL_DVR || !fa->shade4 || !float_ok(fa, 0) || on->kind != VLP_FN_MAP ||
        on->map->n > VLR_F8_KNOTS)
        return 0;
    const vls_mapping *m = on->map;
    const double *x = m->x;
    int n = m->n, k = m->k, j = on->j;
    vlr_f8 *o = &fa->f8;
    /* vlp_map_value's pieces of the ramp (float_ok) */
    o->nk = n;
    for (int i = 0; i < n; i++) {
        double a = m->v[(size_t)i * (size_t)k + (size_t)j];
        o->kx[i] = (float)x[i];
        o->ka[i] = (float)a;
        o->ks[i] = i + 1 < n
                       ? (float)((m->v[(size_t)(i + 1) * (size_t)k + (size_t)j] - a) / (x[i + 1] - x[i]))
                       : 0;
    }
    o->below = o->ka[0];
    o->above = o->ka[n - 1];
    o->expo = (float)ob->expo;
    /* the normal is made unit, so nm may be scaled: by a power of two
     * (exact) where its largest entry is far from 1, as in a scene some
     * 1e-20 across, whose normals' squares would overflow a float (or
     * 1e20, whose would be subnormal) */
    double big = 0;
    for (int a = 0; a < 9; a++)
        big = fmax(big, fabs(fa->nm[a / 3][a % 3]));
    int e = 0;
    if (big > 0x1p20 || (big > 0 && big < 0x1p-20))
        frexp(big, &e);
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++)
            lanes(o->nm[a][b], ldexp(fa->nm[a][b], -e));
        lanes(o->c[a], fa->f[1 + a]);
        o->lo[a] = 1;   /* inner(): the cell and a voxel around it inside */
        o->hi[a] = fa->n[a] - 3;
    }
    o->safe = (int)(pf->st[0] + pf->st[1] + pf->st[2]);   /* cell lo = (1, 1, 1) */
    lanes(o->kd, fa->f[5]);
    lanes(o->ksp, fa->f[6]);
    o->ne = fa->f[7] > 0 ? (int)fa->f[7] : 0;   /* whole, <= 64: shade4_ok */
    o->flip = (ob->toggles & VL_FLIPNORMALS) != 0;
    o->n_lights = c->n_lights;
    for (int l = 0; l < c->n_lights; l++)
        for (int i = 0; i < 3; i++) {
            lanes(o->L[l][i], c->lights[l].l[i]);
            lanes(o->rgb[l][i], c->lights[l].rgb[i]);
        }
    return 1;
}

/* The float MIP's bounds by the cells' maxima, when the object has them:
 * ub[i] bounds from above the float value of a sample in a cell whose
 * greatest voxel is i (the exact value is at most va + vb i, as vb > 0
 * and trilinear weights lie in [0, 1]; the float one errs by delta), and
 * tvis the greatest maximum below which no sample is visible (the opacity
 * is <= 0 up to vstart). */
static void mip_cells_setup(vlr_fast *fa)
{
    const vlp_fast *pf = fa->pf;
    vlr_scan *sc = &fa->scan;
    sc->cm = NULL;
    if (!fa->mip8 || !pf->cellmax)
        return;
    sc->cm = pf->cellmax;
    sc->ub = fa->ub;
    sc->ivb = (float)(1 / pf->vb);
    sc->wide = vlr_avx512_ok();
    sc->tvis = -1;
    for (int i = 0; i < 256; i++) {
        double b = pf->va + pf->vb * i + fa->delta;
        float fb = (float)b;
        fa->ub[i] = fb < b ? nextafterf(fb, INFINITY) : fb;
        if (fa->ub[i] <= fa->vstart)
            sc->tvis = i;
    }
}

void vlr_fast_setup(const vlr_ctx *c, vlr_obj *ob)
{
    const vls_object *o = ob->o;
    const vlp_fast *pf = o->an ? o->an->fast : NULL;
    int t = ob->toggles;
    double ks;
    ob->fast = NULL;
    if (!pf || (ob->type != VL_DVR && ob->type != VL_MIP))
        return;
    if (ob->type == VL_DVR &&
        ((t & VL_REFRACT) || ((t & VL_RECEIVESHADOWS) && c->n_lights) ||
         c->n_lights > VLR_FAST_LIGHTS ||
         ((t & VL_REFLECTOBJECTS) && !(is_const(pf, 6, &ks) && !(ks > 0)))))
        return;
    vlr_fast *fa = vl_calloc(1, sizeof *fa);
    if (!fa)
        return;
    fa->pf = pf;
    fa->inv_step = 1 / ob->step;
    for (int a = 0; a < 3; a++) {
        int n = pf->dim[a];
        for (int j = 0; j < 4; j++)
            fa->w2v[a][j] = n * o->inv.m[a][j];
        fa->w2v[a][3] -= 0.5;
        for (int j = 0; j < 3; j++)
            fa->nm[a][j] = -o->inv.m[j][a] * pf->dim[j] * pf->gscale;
        fa->n[a] = n;
        fa->hi[a] = n - 1;
        fa->cmax[a] = n > 1 ? n - 2 : 0;
        fa->cmaxd[a] = fa->cmax[a];
        fa->st[a] = n > 1 ? pf->st[a] : 0;
    }
    fa->simd = !vlp_nofast("simd");
    fa->konst = 1;
    for (int i = 0; i < VLS_NFIELDS; i++)
        if (!is_const(pf, i, &fa->f[i]) && i >= 1 && i <= 7)
            fa->konst = 0;
    fa->lean = fa->konst && (t & VL_RECEIVELIGHT) && pf->gscale != 0;
    for (int l = 0; l < c->n_lights; l++)
        fa->lean &= c->s->lights[l].directional;
    scan_setup(fa);
    dvr_gap(fa, ob->type == VL_DVR);
    fa->shade4 = shade4_ok(fa);
    fa->dvr8 = dvr8_setup(c, ob, fa);
    /* in float, a MIP pick needs values of different opacities (rises);
     * its opacity and colour (vlr_fast_mip: fields 0 to 4) come from its
     * float value */
    fa->mip8 = ob->type == VL_MIP && fa->simd_mip && pf->rises;
    for (int i = 0; i <= 4; i++)
        fa->mip8 &= float_ok(fa, i);
    mip_cells_setup(fa);
    ob->fast = fa;
}

/* The step xd between samples, in voxel coordinates, of a ray along d. */
static void ray_step(const vlr_obj *ob, const double d[3], double xd[3])
{
    for (int a = 0; a < 3; a++) {
        const double *w = ob->fast->w2v[a];
        xd[a] = ob->step * (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]);
    }
}

/* World point p in voxel coordinates x. */
static void to_voxels(const vlr_fast *fa, const double p[3], double x[3])
{
    for (int a = 0; a < 3; a++) {
        const double *w = fa->w2v[a];
        x[a] = w[0] * p[0] + w[1] * p[1] + w[2] * p[2] + w[3];
    }
}

/* Where the view's line through voxel point x crosses the map's plane
 * (u, v: voxel units, before the grid is placed). */
static void line_uv(const vlr_vmap *vm, const double x[3], double uv[2])
{
    uv[0] = x[vm->a] - vm->ra * x[vm->m];
    uv[1] = x[vm->b] - vm->rb * x[vm->m];
}

/* The same in cells of the map's grid (vlr_vmap). */
static void vmap_uv(const vlr_vmap *vm, const double x[3], double uv[2])
{
    line_uv(vm, x, uv);
    uv[0] = (uv[0] - vm->u0) * vm->inv_h;
    uv[1] = (uv[1] - vm->v0) * vm->inv_h;
}

/* The box unit u's samples lie in, with a 64th of a voxel to spare for
 * the rounding of their coordinates (at most an ulp of a few hundred, or
 * thousand); the edge units take what the clamping brings (up to half a
 * voxel out), with a voxel to spare.
 * The units a view map is made of (model/fast.h's udim, urow) are the
 * fine grid's (DVR, with the cells' bits: a unit holds a visible sample
 * only where a cell is not clear) or the blocks (one holds one only where
 * its bound is > 0); a unit of s cells a side holds the samples of [s u,
 * s u + s) per axis (the cell read is the floor of the clamped
 * coordinate, at most the last cell). */
static void unit_box(const vlp_fast *f, const int u[3], double lo[3], double hi[3])
{
    const int *dim = f->udim;
    double s = f->fine ? VLP_FAST_FINE : VLP_FAST_BLOCK;
    for (int a = 0; a < 3; a++) {
        lo[a] = u[a] > 0 ? u[a] * s - 1.0 / 64 : -2;
        hi[a] = u[a] + 1 < dim[a] ? (u[a] + 1) * s + 1.0 / 64 : f->dim[a] + 1.0;
    }
}

/* The (u, v) rectangle the box lo .. hi projects to: r = u0, u1, v0, v1. */
static void footprint(const vlr_vmap *vm, const double lo[3], const double hi[3], double r[4])
{
    double sa0 = vm->ra * lo[vm->m], sa1 = vm->ra * hi[vm->m];
    double sb0 = vm->rb * lo[vm->m], sb1 = vm->rb * hi[vm->m];
    r[0] = lo[vm->a] - (sa0 > sa1 ? sa0 : sa1);
    r[1] = hi[vm->a] - (sa0 > sa1 ? sa1 : sa0);
    r[2] = lo[vm->b] - (sb0 > sb1 ? sb0 : sb1);
    r[3] = hi[vm->b] - (sb0 > sb1 ? sb1 : sb0);
}

/* Mark the cells of (u, v) rectangle r as reaching x[m] in lo .. hi, in
 * the arrays ml, mh (a band's: vmap_band). */
static void fill(const vlr_vmap *vm, float *ml, float *mh, const double r[4], double lo, double hi)
{
    /* the rectangle lies within the grid's (r - u0 >= 0: the casts floor) */
    int u0 = (int)((r[0] - vm->u0) * vm->inv_h), u1 = (int)((r[1] - vm->u0) * vm->inv_h);
    int v0 = (int)((r[2] - vm->v0) * vm->inv_h), v1 = (int)((r[3] - vm->v0) * vm->inv_h);
    u1 = u1 < vm->gu - 1 ? u1 : vm->gu - 1;
    v1 = v1 < vm->gv - 1 ? v1 : vm->gv - 1;
    float l = (float)lo, h = (float)hi;
    for (int v = v0; v <= v1; v++) {
        float *cl = ml + (size_t)v * (size_t)vm->gu, *ch = mh + (size_t)v * (size_t)vm->gu;
        int u = u0;
#ifdef __SSE2__
        /* four cells at once: minps(l, c) is l < c ? l : c, maxps(h, c) h > c ? h : c */
        __m128 l4 = _mm_set1_ps(l), h4 = _mm_set1_ps(h);
        for (; u + 3 <= u1; u += 4) {
            _mm_storeu_ps(cl + u, _mm_min_ps(l4, _mm_loadu_ps(cl + u)));
            _mm_storeu_ps(ch + u, _mm_max_ps(h4, _mm_loadu_ps(ch + u)));
        }
#endif
        for (; u <= u1; u++) {
            cl[u] = l < cl[u] ? l : cl[u];
            ch[u] = h > ch[u] ? h : ch[u];
        }
    }
}

static void vmap_free(vlr_vmap *vm)
{
    if (vm) {
        vl_free(vm->lo);
        vl_free(vm->hi);
        vl_free(vm->sat);
        vl_free(vm);
    }
}

/* The summed-area table of the cells that are not empty. */
static void vmap_sat(vlr_vmap *vm)
{
    size_t w = (size_t)vm->gu + 1;
    for (int u = 0; u <= vm->gu; u++)
        vm->sat[u] = 0;
    for (int v = 0; v < vm->gv; v++) {
        uint32_t *row = vm->sat + (size_t)(v + 1) * w, *below = row - w;
        const float *lo = vm->lo + (size_t)v * (size_t)vm->gu, *hi = vm->hi + (size_t)v * (size_t)vm->gu;
        row[0] = 0;
        for (int u = 0; u < vm->gu; u++)
            row[u + 1] = (lo[u] <= hi[u]) + row[u] + below[u + 1] - below[u];
    }
}

/* How many cells of u0 .. u1 x v0 .. v1 (inclusive, on the grid) are not empty. */
static uint32_t vmap_count(const vlr_vmap *vm, int u0, int u1, int v0, int v1)
{
    size_t w = (size_t)vm->gu + 1;
    const uint32_t *top = vm->sat + (size_t)(v1 + 1) * w, *bot = vm->sat + (size_t)v0 * w;
    return top[u1 + 1] - top[u0] - bot[u1 + 1] + bot[u0];
}

/* The map's making, split among threads by slabs of units across m,
 * each holding as many units that are not empty as the others (slabs of
 * as many slices left the second of two bands at 256^2 running 61 us
 * where the first ran 43, 1% of a frame; now about 50 each).  (Tried, no
 * faster: by the map's rows, each thread projecting every unit and
 * filling its rows, interleaved 2.5% slower at 256^2; one slab; two
 * slabs a thread.) */
typedef struct vmap_job {
    const vlp_fast *f;
    const vlr_vmap *vm;
    int bands;
    size_t cells;
} vmap_job;

/* The first run of set bits of the row of n bits from bit `row` of bits,
 * at or after its bit *i: its first bit in *a, its last in *b, *i past
 * it; 0 when none is.  The rows lie end to end, so a word may hold the
 * ends of two. */
static int next_run(const uint64_t *bits, size_t row, int n, int *i, int *a, int *b)
{
    size_t p = row + (size_t)*i, end = row + (size_t)n, w = p >> 6;
    if (p >= end)
        return 0;
    uint64_t x = bits[w] & (~(uint64_t)0 << (p & 63));
    while (!x) {
        if (++w << 6 >= end)
            return 0;
        x = bits[w];
    }
    size_t s = (w << 6) + (size_t)__builtin_ctzll(x);
    if (s >= end)
        return 0;   /* the next row's */
    x = ~bits[w] & (~(uint64_t)0 << (s & 63));   /* the first clear bit after it */
    while (!x && ++w << 6 < end)
        x = ~bits[w];
    size_t e = x ? (w << 6) + (size_t)__builtin_ctzll(x) : end;
    *a = (int)(s - row);
    *b = (int)((e < end ? e : end) - row) - 1;
    *i = *b + 1;
    return 1;
}

/* The first slice of band b of `bands` along an axis whose n slices
 * hold w[s] units each, `all` in all: where the units before it reach b /
 * bands of them (n: the end of the last band). */
static int slab_cut(const uint32_t *w, int n, long long all, int b, int bands)
{
    if (b >= bands)
        return n;
    long long before = 0;
    int s = 0;
    for (; s < n && before * bands < all * b; s++)
        before += w[s];
    return s;
}

/* Band b (any thread): its slab's units into its own arrays (vm->lo and
 * vm->hi hold one set a band).  Each run of full units along axis r (x,
 * or y when m is x: the axes the rows of bits run along) is one box: r is
 * not m, so the run's footprint is the union of its units'. */
static void vmap_band(void *ctx, int band)
{
    const vmap_job *j = ctx;
    const vlp_fast *f = j->f;
    const vlr_vmap *vm = j->vm;
    const int *dim = f->udim;
    int u[3], m = vm->m, R = m != 0 ? 0 : 1, O = 3 - m - R, a0, a1;
    const uint64_t *rows = f->urow[R];
    float *ml = vm->lo + (size_t)band * j->cells, *mh = vm->hi + (size_t)band * j->cells;
    double lo[3], hi[3], end[3], r[4];
    for (size_t i = 0; i < j->cells; i++) {
        ml[i] = INFINITY;
        mh[i] = -INFINITY;
    }
    long long all = (long long)(f->fine ? f->n_fine : f->n_blocks);   /* the units not empty */
    int from = slab_cut(f->uslab[m], dim[m], all, band, j->bands);
    int to = slab_cut(f->uslab[m], dim[m], all, band + 1, j->bands);
    for (u[m] = from; u[m] < to; u[m]++)
        for (u[O] = 0; u[O] < dim[O]; u[O]++) {
            /* the row through (u[1 - R], u[2]) */
            size_t row = ((size_t)u[2] * (size_t)dim[1 - R] + (size_t)u[1 - R]) * (size_t)dim[R];
            for (int i = 0; next_run(rows, row, dim[R], &i, &a0, &a1);) {
                u[R] = a0;
                unit_box(f, u, lo, hi);
                u[R] = a1;
                unit_box(f, u, end, hi);
                footprint(vm, lo, hi, r);
                fill(vm, ml, mh, r, lo[m], hi[m]);
            }
        }
}

/* The shading terms of rays along d. */
static void fshade_make(const vlr_ctx *c, const vlr_obj *ob, const double d[3], fshade *sh)
{
    const double *fv = ob->fast->f;
    for (int i = 0; i < 3; i++)
        sh->amb[i] = vlr_ambient(c, fv, i);
    vl_v3_scale(sh->V, d, -1);
    for (int l = 0; l < c->n_lights; l++)
        if (c->lights[l].directional) {
            vl_v3_add(sh->H[l], c->lights[l].l, sh->V);
            vl_v3_normalize(sh->H[l]);
        }
}

/* Shading terms sh in float, for vlr_dvr8. */
static void f8ray_make(const vlr_ctx *c, const fshade *sh, vlr_f8ray *r)
{
    for (int i = 0; i < 3; i++) {
        lanes(r->amb[i], sh->amb[i]);
        for (int l = 0; l < c->n_lights; l++)
            lanes(r->H[l][i], sh->H[l][i]);
    }
}

/* An orthographic view's rays are parallel: which units a ray meets
 * depends on where it crosses a plane only.  The map is made once per
 * render by projecting each unit that is not empty onto that plane (4M
 * instructions for a 128^2 x 84 volume, whatever the image size); a ray
 * then starts at the first unit it can meet instead of walking every
 * block from the object's face, and a ray that meets none stops at once.
 * The box coordinates are whole numbers and 64ths (units, with a little
 * to spare: unit_box), so the floats of the map hold them exactly.  (A
 * voxel to spare on every side, as was, took four times the footprint of
 * a unit of two cells: DVR 256^2 and 512^2 on two threads 3.5% and 3.9%
 * slower, the same bytes.)  What the view's rays
 * share, their shading terms and sample step, is made here too. */
void vlr_fast_view(const vlr_ctx *c, vlr_obj *ob)
{
    vlr_fast *fa = ob->fast;
    if (!fa || !ob->view.set)
        return;
    fshade_make(c, ob, ob->view.d, &fa->view);
    if (fa->dvr8)
        f8ray_make(c, &fa->view, &fa->view8);
    ray_step(ob, ob->view.d, fa->view_xd);
    for (int a = 0; a < 3; a++)
        fa->view_inv[a] = 1 / fa->view_xd[a];
    const double *vd = ob->view.d;   /* a direction clip_dir takes (finite, not 0) */
    fa->way4 = fa->simd && vlr_simd_ok() && vl_v3_finite(vd) && (vd[0] != 0 || vd[1] != 0 || vd[2] != 0);
    if (vlp_nofast("map"))
        return;
    const vlp_fast *f = fa->pf;
    const int *dim = f->udim;
    size_t nu = (size_t)dim[0] * (size_t)dim[1] * (size_t)dim[2];
    if (!f->urow[0] || !f->urow[1] || nu - (f->fine ? f->n_fine : f->n_blocks) < nu / 4)
        return;   /* no memory for the rows, or too little to skip to pay for the map
                     (MIP of a noisy scan) */
    vlr_vmap *vm = vl_calloc(1, sizeof *vm);
    if (!vm)
        return;
    const double *xd = fa->view_xd;
    int m = 0;
    for (int a = 1; a < 3; a++)
        m = fabs(xd[a]) > fabs(xd[m]) ? a : m;
    vm->m = m;
    vm->a = (m + 1) % 3;
    vm->b = (m + 2) % 3;
    vm->ra = xd[vm->a] / xd[m];
    vm->rb = xd[vm->b] / xd[m];
    double lo[3], hi[3], r[4];
    for (int a = 0; a < 3; a++)
        lo[a] = -2, hi[a] = f->dim[a] + 1.0;
    footprint(vm, lo, hi, r);
    vm->u0 = r[0];
    vm->v0 = r[2];
    /* a window point is affine in the pixel (camera.c), and so are its
     * voxel coordinates and (u, v): the lines through the image's corners
     * (0, 0), (w, 0) and (0, h), and the change of (u, v) a pixel along x
     * and y (taken across the whole image: one pixel apart, the two
     * points of a far zoomed-out view would agree in most of their
     * digits) */
    const double ext[3][2] = {{0, 0}, {c->cam.w, 0}, {0, c->cam.h}};
    double uv[3][2], step[2][2], mag = 0;   /* the largest voxel coordinate taken: */
    for (int a = 0; a < 3; a++)             /* the volume's, the corners' */
        mag = fmax(mag, f->dim[a] + 2.0);
    for (int k = 0; k < 3; k++) {
        double p[3], x[3];
        vlr_camera_window(&c->cam, ext[k][0], ext[k][1], p);
        to_voxels(fa, p, x);
        line_uv(vm, x, uv[k]);
        for (int a = 0; a < 3; a++)
            mag = fmax(mag, fabs(x[a]));
    }
    for (int i = 0; i < 2; i++) {
        step[0][i] = (uv[1][i] - uv[0][i]) / c->cam.w;
        step[1][i] = (uv[2][i] - uv[0][i]) / c->cam.h;
    }
    /* cells about 2.5 pixels wide (the nearest power of two voxels from
     * 1/2 to 2), or larger for a volume so wide the map would pass 4M: a
     * ray starts nearer its first visible sample in a finer map, and a
     * block of the image is more often found empty, but a finer map
     * takes longer to make.  DVR 512^2 (0.39 voxel a pixel) runs 6%
     * faster with cells of 1 than of 2; 256^2 and 128^2 as fast with 2
     * as with 1, 1024^2 3% faster with 1/2. */
    double spacing = fmax(hypot(step[0][0], step[0][1]), hypot(step[1][0], step[1][1]));
    vm->h = 0.5;
    while (vm->h < 2 && vm->h * 1.4142 < 2.5 * spacing)
        vm->h *= 2;
    /* and cells finer than 2 no more than one for two of the image's
     * pixels (or 16k): the map covers the whole volume, of which a zoomed
     * view shows a part (16x into 256^3 at 512^2: 23.5 ms a frame with
     * cells of 1/2 against 2.5 ms with 2, the rays no faster) */
    double fine = fmin(fmax(0.5 * c->cam.w * c->cam.h, 1 << 14), 1 << 22);
    while ((r[1] - r[0]) / vm->h * ((r[3] - r[2]) / vm->h) > (vm->h < 2 ? fine : 1 << 22))
        vm->h *= 2;
    vm->inv_h = 1 / vm->h;
    /* a ray's (u, v) and the map of the pixels' differ by the rounding of
     * a few dozen operations on coordinates up to mag (the window's
     * corners', the volume's; a ray's first sample lies in the volume):
     * well within 1e-12 mag, and a 64th of a cell besides.  (A cell on
     * each side, as was, traced 14656 rays of DVR 256^2 where 13280 are
     * left; the rays' own rectangle, half a pixel in from the block's,
     * leaves 13056.) */
    vm->slack = 1.0 / 64 + 1e-12 * mag * vm->inv_h;
    vm->gu = (int)((r[1] - r[0]) / vm->h) + 1;
    vm->gv = (int)((r[3] - r[2]) / vm->h) + 1;
    size_t cells = (size_t)vm->gu * (size_t)vm->gv;
    /* a slab of units a thread, each with arrays of the map's size: at
     * most 8M cells in all (64 MB), fewer slabs for a huge map */
    size_t bands = (size_t)(vl_thread_count() < dim[m] ? vl_thread_count() : dim[m]);
    if (bands * cells > ((size_t)1 << 23))
        bands = cells < ((size_t)1 << 22) ? ((size_t)1 << 23) / cells : 1;
    if (!isfinite(vm->ra) || !isfinite(vm->rb) || !(xd[m] != 0) ||
        !(vm->lo = vl_malloc(bands * cells * sizeof *vm->lo)) ||
        !(vm->hi = vl_malloc(bands * cells * sizeof *vm->hi)) ||
        !(vm->sat = vl_malloc(((size_t)vm->gu + 1) * ((size_t)vm->gv + 1) * sizeof *vm->sat))) {
        vmap_free(vm);
        return;
    }
    vmap_job job = {f, vm, (int)bands, cells};
    vl_parallel_for((int)bands, (int)bands, vmap_band, &job);
    for (size_t b = 1; b < bands; b++)   /* the bands' arrays merged into the first */
        for (size_t i = 0; i < cells; i++) {
            float l = vm->lo[b * cells + i], h = vm->hi[b * cells + i];
            vm->lo[i] = l < vm->lo[i] ? l : vm->lo[i];
            vm->hi[i] = h > vm->hi[i] ? h : vm->hi[i];
        }
    vmap_sat(vm);
    /* the map of the pixels, in cells */
    const double org[2] = {vm->u0, vm->v0};
    for (int i = 0; i < 2; i++) {
        vm->pix[0][i] = (uv[0][i] - org[i]) * vm->inv_h;
        vm->pix[1][i] = step[0][i] * vm->inv_h;
        vm->pix[2][i] = step[1][i] * vm->inv_h;
    }
    fa->vmap = vm;
}

void vlr_fast_free(vlr_obj *ob)
{
    if (ob->fast)
        vmap_free(ob->fast->vmap);
    vl_free(ob->fast);
    ob->fast = NULL;
}

/* ---- one ray ---------------------------------------------------------------- */

/* The line of ray r's samples in [t0, t1]; 0 when there are none. */
static int fray_init(fray *fr, const vlr_obj *ob, const vlr_ray *r, double t0, double t1)
{
    double s = ob->step, p[3];
    /* as many samples as trace.c's streams take: t0 + (k + 1/2) s < t1
     * (m a first guess, which the loops make exact: by the inverse step, a
     * multiplication instead of a division on every ray's way in) */
    const vlr_fast *fa = ob->fast;
    double m = ceil((t1 - t0) * fa->inv_step - 0.5);
    long n = m > 0 ? (m < 1e15 ? (long)m : (long)1e15) : 0;
    while (n > 0 && !(t0 + ((double)(n - 1) + 0.5) * s < t1))
        n--;
    while (t0 + ((double)n + 0.5) * s < t1)
        n++;
    fr->n = n;
    if (!n)
        return 0;
    vl_v3_madd(p, r->o, r->d, t0 + 0.5 * s);
    to_voxels(fa, p, fr->xs);
    if (vlr_view_ray(ob, r)) {   /* the view's: made once a frame */
        vl_v3_copy(fr->xd, fa->view_xd);
        vl_v3_copy(fr->inv, fa->view_inv);
        return 1;
    }
    ray_step(ob, r->d, fr->xd);
    for (int a = 0; a < 3; a++)
        fr->inv[a] = 1 / fr->xd[a];
    return 1;
}

/* The map cell of the view's line through voxel point x: its index, -1
 * when the line misses the grid (it meets no unit), -2 when x is not
 * finite (no answer). */
static ptrdiff_t vmap_cell(const vlr_vmap *vm, const double x[3])
{
    double uv[2];
    vmap_uv(vm, x, uv);
    if (!(uv[0] == uv[0] && uv[1] == uv[1]))
        return -2;
    if (!(uv[0] >= 0 && uv[0] < vm->gu && uv[1] >= 0 && uv[1] < vm->gv))
        return -1;   /* off the grid: past every unit */
    return (ptrdiff_t)vlr_vmap_index(vm, uv[0], uv[1]);
}

/* The view's rays through the image rectangle x0 .. x1 x y0 .. y1 (pixel
 * units, where the rays pass) are an affine function of the pixel
 * position (camera.c's window point; the origin's shift along the view
 * changes neither u nor v), so their (u, v) lie within the corners'
 * bounding box, which the map of the pixels gives, widened by its
 * rounding (vm->slack). */
int vlr_fast_block_misses(const vlr_obj *ob, double x0, double y0, double x1, double y1)
{
    const vlr_vmap *vm = ob->fast ? ob->fast->vmap : NULL;
    if (!vm)
        return 0;
    double lo[2], hi[2];
    for (int i = 0; i < 2; i++) {
        double a = vm->pix[0][i] + x0 * vm->pix[1][i] + y0 * vm->pix[2][i];
        double ex = (x1 - x0) * vm->pix[1][i], ey = (y1 - y0) * vm->pix[2][i];
        lo[i] = a + (ex < 0 ? ex : 0) + (ey < 0 ? ey : 0);
        hi[i] = a + (ex > 0 ? ex : 0) + (ey > 0 ? ey : 0);
        if (!isfinite(lo[i]) || !isfinite(hi[i]))
            return 0;
    }
    double u0 = floor(lo[0] - vm->slack), u1 = floor(hi[0] + vm->slack);
    double v0 = floor(lo[1] - vm->slack), v1 = floor(hi[1] + vm->slack);
    if (u1 < 0 || v1 < 0 || u0 >= vm->gu || v0 >= vm->gv)
        return 1;   /* off the grid: past every unit */
    return !vmap_count(vm, u0 > 0 ? (int)u0 : 0, u1 < vm->gu - 1 ? (int)u1 : vm->gu - 1,
                       v0 > 0 ? (int)v0 : 0, v1 < vm->gv - 1 ? (int)v1 : vm->gv - 1);
}

/* Leave out of ray fr (ray r's) the samples the view map says lie in
 * empty units: the first left in *k, fr->n past the last; 0 when none is. */
static int fray_narrow(const vlr_obj *ob, const vlr_ray *r, fray *fr, long *k)
{
    const vlr_vmap *vm = ob->fast->vmap;
    *k = 0;
    if (!vm || !vlr_view_ray(ob, r))
        return 1;   /* not a ray of the view */
    ptrdiff_t c = vmap_cell(vm, fr->xs);
    if (c < 0)
        return c == -2;
    return vlr_vmap_narrow(vm, (size_t)c, fr, k);
}

/* Ray r's line through the object in [t0, t1] (fray_init), narrowed by
 * the view map (fray_narrow): 0 when it has no samples. */
static int fray_make(fray *fr, long *k, const vlr_obj *ob, const vlr_ray *r, double t0, double t1)
{
    return fray_init(fr, ob, r, t0, t1) && fray_narrow(ob, r, fr, k);
}

/* Coordinate x clamped to the voxels of axis a. */
static inline double clampc(const vlr_fast *fa, int a, double x)
{
    return x > 0 ? (x < fa->hi[a] ? x : fa->hi[a]) : 0;
}

/* The block holding sample k: its coordinates b. */
static inline void block_at(const vlr_fast *fa, const fray *fr, long k, int b[3])
{
    for (int a = 0; a < 3; a++) {
        int i = (int)clampc(fa, a, fr->xs[a] + (double)k * fr->xd[a]);
        b[a] = (i < fa->cmax[a] ? i : fa->cmax[a]) >> VLP_FAST_BLOCK_SHIFT;
    }
}

static inline size_t block_index(const vlp_fast *f, const int b[3])
{
    return ((size_t)b[2] * (size_t)f->bdim[1] + (size_t)b[1]) * (size_t)f->bdim[0] + (size_t)b[0];
}

/* The first sample past k at which the ray has left the box of blocks
 * lo .. hi (inclusive; fr->n when it never does). */
static inline long leave(const vlr_fast *fa, const fray *fr, long k, const int lo[3],
                         const int hi[3])
{
    double e = (double)fr->n;
    for (int a = 0; a < 3; a++) {
        int edge;
        if (fr->xd[a] > 0) {
            edge = hi[a] + 1;
            if (edge >= fa->pf->bdim[a])
                continue;
        } else if (fr->xd[a] < 0) {
            edge = lo[a];
            if (edge <= 0)
                continue;
        } else {
            continue;
        }
        double ka = ((double)(edge << VLP_FAST_BLOCK_SHIFT) - fr->xs[a]) * fr->inv[a];
        e = ka < e ? ka : e;
    }
    if (!(e < (double)fr->n))
        return fr->n;
    long next = (long)e + 1;   /* e >= k >= 0 here: the cast floors */
    return next > k ? next : k + 1;
}

/* Leave the cube of blocks within r - 1 of block b. */
static inline long leave_cube(const vlr_fast *fa, const fray *fr, long k, const int b[3], int r)
{
    int lo[3] = {b[0] - r + 1, b[1] - r + 1, b[2] - r + 1};
    int hi[3] = {b[0] + r - 1, b[1] + r - 1, b[2] + r - 1};
    return leave(fa, fr, k, lo, hi);
}

/* The walk through the blocks the ray's samples pass, in order: a 3D DDA
 * in units of samples.  next[a] is where the ray crosses into the next
 * block along axis a (INFINITY: it never does, the clamped coordinate
 * stays in the edge block). */
typedef struct fwalk {
    int b[3];
    size_t bi;                    /* b's index in the block tables */
    double next[3], step[3];
    int dir[3];
    ptrdiff_t bstep[3];           /* bi's change for a step along each axis */
} fwalk;

/* Start the walk at sample k. */
static inline void walk_init(fwalk *w, const vlr_fast *fa, const fray *fr, long k)
{
    const vlp_fast *f = fa->pf;
    const ptrdiff_t bst[3] = {1, f->bdim[0], (ptrdiff_t)f->bdim[0] * f->bdim[1]};
    block_at(fa, fr, k, w->b);
    w->bi = block_index(f, w->b);
    for (int a = 0; a < 3; a++) {
        double xd = fr->xd[a];
        w->dir[a] = xd > 0 ? 1 : xd < 0 ? -1 : 0;
        w->bstep[a] = w->dir[a] * bst[a];
        w->step[a] = (double)VLP_FAST_BLOCK * fabs(fr->inv[a]);
        int edge = w->b[a] + (w->dir[a] > 0);
        if (!w->dir[a] || (w->dir[a] > 0 ? edge >= f->bdim[a] : edge <= 0))
            w->next[a] = INFINITY;
        else
            w->next[a] = ((double)(edge << VLP_FAST_BLOCK_SHIFT) - fr->xs[a]) * fr->inv[a];
    }
}

/* The first sample past the walk's block (at least k). */
static inline long walk_end(const fwalk *w, const fray *fr, long k)
{
    double m = w->next[0] < w->next[1] ? w->next[0] : w->next[1];
    m = m < w->next[2] ? m : w->next[2];
    if (!(m < (double)fr->n))
        return fr->n;
    long e = m >= 0 ? (long)m + 1 : 0;
    return e > k ? e : k;
}

/* With leap r (a leap table's) for the walk's block: when r > 1, leave
 * the cube of blocks within r - 1 of it, on from sample *k, and start the
 * walk again there; 1 then, 0 (nothing done) otherwise. */
static inline int walk_leap(fwalk *w, const vlr_fast *fa, const fray *fr, long *k, int r)
{
    if (r <= 1)
        return 0;
    if ((*k = leave_cube(fa, fr, *k, w->b, r)) < fr->n)
        walk_init(w, fa, fr, *k);
    return 1;
}

/* On to the next block. */
static inline void walk_step(fwalk *w, const vlp_fast *f)
{
    int a = w->next[0] <= w->next[1] ? (w->next[0] <= w->next[2] ? 0 : 2)
                                     : (w->next[1] <= w->next[2] ? 1 : 2);
    w->b[a] += w->dir[a];
    w->bi += (size_t)w->bstep[a];
    if (w->dir[a] > 0 ? w->b[a] + 1 >= f->bdim[a] : w->b[a] <= 0)
        w->next[a] = INFINITY;
    else
        w->next[a] += w->step[a];
}

/* ---- reconstruction ---------------------------------------------------------- */

/* Where a sample reads: the cell's first corner (NN: the voxel), as
 * coordinates and as an element offset, and the trilinear weights; and
 * the cell it lies in, as an index of the cells' bits. */
typedef struct fsample {
    int idx[3];
    ptrdiff_t off;
    double t[3];
    size_t cell;
} fsample;

/* Place sample k: per axis the clamped coordinate x, the cell (NN: the
 * voxel) and the weight of the upper corner.  Each sample is placed once,
 * for the cell test and the reads alike; the reads' offset waits for
 * read_at (most DVR samples placed lie in clear cells and are not read). */
static inline __attribute__((always_inline)) void place(const vlr_fast *fa, const fray *fr,
                                                        long k, int nn, fsample *fs)
{
    const vlp_fast *f = fa->pf;
#ifdef __SSE2__
    if (!nn && fa->simd) {
        /* the same arithmetic, x and y as a pair: x = xs + k xd (a multiply,
         * then an add), min(max(x, 0), n - 1) (clampc: max gives its second
         * operand for a NaN, so NaN -> 0 as there), the cell
         * floor(min(x, cmax)) (cmax whole: the floor's minimum) */
        __m128d kk = _mm_set1_pd((double)k);
        __m128d xy = _mm_add_pd(_mm_loadu_pd(fr->xs), _mm_mul_pd(kk, _mm_loadu_pd(fr->xd)));
        __m128d z = _mm_add_sd(_mm_load_sd(fr->xs + 2), _mm_mul_sd(kk, _mm_load_sd(fr->xd + 2)));
        xy = _mm_min_pd(_mm_max_pd(xy, _mm_setzero_pd()), _mm_loadu_pd(fa->hi));
        z = _mm_min_sd(_mm_max_sd(z, _mm_setzero_pd()), _mm_load_sd(fa->hi + 2));
        __m128i cxy = _mm_cvttpd_epi32(_mm_min_pd(xy, _mm_loadu_pd(fa->cmaxd)));
        __m128i cz = _mm_cvttpd_epi32(_mm_min_sd(z, _mm_load_sd(fa->cmaxd + 2)));
        _mm_storeu_pd(fs->t, _mm_sub_pd(xy, _mm_cvtepi32_pd(cxy)));
        _mm_store_sd(fs->t + 2, _mm_sub_sd(z, _mm_cvtepi32_pd(cz)));
        int c0 = _mm_cvtsi128_si32(cxy), c1 = _mm_cvtsi128_si32(_mm_srli_si128(cxy, 4));
        int c2 = _mm_cvtsi128_si32(cz);
        fs->idx[0] = c0, fs->idx[1] = c1, fs->idx[2] = c2;
        fs->cell = ((size_t)c2 * (size_t)f->cdim[1] + (size_t)c1) * (size_t)f->cdim[0] + (size_t)c0;
        return;
    }
#endif
    size_t cell = 0;
    for (int a = 2; a >= 0; a--) {
        double x = clampc(fa, a, fr->xs[a] + (double)k * fr->xd[a]);
        int c = (int)x, i;
        c = c < fa->cmax[a] ? c : fa->cmax[a];
        if (nn) {
            i = (int)(x + 0.5);
            i = i < fa->n[a] ? i : fa->n[a] - 1;
        } else {
            i = c;
        }
        fs->idx[a] = i;
        fs->t[a] = x - i;
        cell = cell * (size_t)f->cdim[a] + (size_t)c;
    }
    fs->cell = cell;
}

/* The element offset of the placed sample's reads. */
static inline void read_at(const vlr_fast *fa, fsample *fs)
{
    const ptrdiff_t *st = fa->pf->st;
    fs->off = fs->idx[0] * st[0] + fs->idx[1] * st[1] + fs->idx[2] * st[2];
}

/* Value of the sample placed at fs as stored (before va + vb), for voxels
 * of type T: filter.c's sample_linear or sample_nn at the same point. */
#define RECONSTRUCT(name, T)                                                            \
    static inline __attribute__((always_inline)) double name(                           \
        const vlr_fast *fa, const T *d, const fsample *fs, int nn)                      \
    {                                                                                   \
        const T *v = d + fs->off;                                                       \
        if (nn)                                                                         \
            return v[0];                                                                \
        double tx = fs->t[0], ty = fs->t[1], tz = fs->t[2];                             \
        ptrdiff_t dx = fa->st[0], dy = fa->st[1], dz = fa->st[2];                       \
        double c00 = v[0] + ((double)v[dx] - v[0]) * tx;                                \
        double c10 = v[dy] + ((double)v[dx + dy] - v[dy]) * tx;                         \
        double c01 = v[dz] + ((double)v[dx + dz] - v[dz]) * tx;                         \
        double c11 = v[dy + dz] + ((double)v[dx + dy + dz] - v[dy + dz]) * tx;          \
        double c0 = c00 + (c10 - c00) * ty, c1 = c01 + (c11 - c01) * ty;                \
        return c0 + (c1 - c0) * tz;                                                     \
    }

RECONSTRUCT(recon_u8, uint8_t)
RECONSTRUCT(recon_f32, float)
#undef RECONSTRUCT

/* The gradient at a sample, twice the central difference in stored value
 * per voxel (model/fast.h's gscale).  Inside the volume the differences
 * of the cell's corners need no edge rule: each axis's are those of four
 * rows of four voxels; a cell at an edge takes the general form. */
/* Differences of two voxels: in int for uint8 (exact, one conversion) */
#define DIFF_U8(a, b) ((double)((int)(a) - (int)(b)))
#define DIFF_F32(a, b) ((double)(a) - (double)(b))
#define ROW(D, p, s, u, t) ((u) * D((p)[s], (p)[-(s)]) + (t) * D((p)[2 * (s)], (p)[0]))
/* Whether the sample's cell is at least one voxel inside the volume on
 * every side, so that its gradient needs no edge rule. */
static inline int inner(const vlr_fast *fa, const fsample *fs)
{
    int in = !fa->pf->nn;
    for (int a = 0; a < 3; a++)
        in &= fs->idx[a] >= 1 && fs->idx[a] + 2 <= fa->n[a] - 1;
    return in;
}

#define GRADIENT(name, T, DIFF)                                                         \
    static void name(const vlr_fast *fa, const T *d, const fsample *fs, int nn, double g[3]) \
    {                                                                                   \
        const T *v = d + fs->off;                                                       \
        const ptrdiff_t *st = fa->pf->st;                                               \
        if (inner(fa, fs)) {                                                            \
            const ptrdiff_t x = 1, y = st[1], z = st[2];   /* st[0] is 1 */             \
            double ux = 1 - fs->t[0], tx = fs->t[0], uy = 1 - fs->t[1], ty = fs->t[1];  \
            double uz = 1 - fs->t[2], tz = fs->t[2];                                    \
            /* row of four along an axis through p: the corners' differences */        \
            const T *p = v;                                                             \
            double r0, r1, r2, r3;                                                      \
            r0 = ROW(DIFF, p, x, ux, tx), r1 = ROW(DIFF, p + y, x, ux, tx);                         \
            r2 = ROW(DIFF, p + z, x, ux, tx), r3 = ROW(DIFF, p + y + z, x, ux, tx);                 \
            g[0] = uz * (uy * r0 + ty * r1) + tz * (uy * r2 + ty * r3);                 \
            r0 = ROW(DIFF, p, y, uy, ty), r1 = ROW(DIFF, p + x, y, uy, ty);                         \
            r2 = ROW(DIFF, p + z, y, uy, ty), r3 = ROW(DIFF, p + x + z, y, uy, ty);                 \
            g[1] = uz * (ux * r0 + tx * r1) + tz * (ux * r2 + tx * r3);                 \
            r0 = ROW(DIFF, p, z, uz, tz), r1 = ROW(DIFF, p + x, z, uz, tz);                         \
            r2 = ROW(DIFF, p + y, z, uz, tz), r3 = ROW(DIFF, p + x + y, z, uz, tz);                 \
            g[2] = uy * (ux * r0 + tx * r1) + ty * (ux * r2 + tx * r3);                 \
            return;                                                                     \
        }                                                                               \
        /* per axis and corner side: the two voxels differenced, the factor */          \
        ptrdiff_t lo[3][2], hi[3][2], cs[3];                                            \
        double sc[3][2], w[3][2];                                                       \
        for (int a = 0; a < 3; a++) {                                                   \
            cs[a] = fa->st[a];                                                          \
            w[a][0] = nn ? 1 : 1 - fs->t[a];                                            \
            w[a][1] = nn ? 0 : fs->t[a];                                                \
            for (int u = 0; u < 2; u++) {                                               \
                int c = fs->idx[a] + (u && cs[a] ? 1 : 0), l = c > 0, h = c < fa->n[a] - 1; \
                lo[a][u] = l ? -st[a] : 0;                                              \
                hi[a][u] = h ? st[a] : 0;                                               \
                sc[a][u] = l && h ? 1 : l || h ? 2 : 0;                                 \
            }                                                                           \
        }                                                                               \
        g[0] = g[1] = g[2] = 0;                                                         \
        for (int m = 0; m < 8; m++) {                                                   \
            int u[3] = {m & 1, m >> 1 & 1, m >> 2};                                     \
            double wt = w[0][u[0]] * w[1][u[1]] * w[2][u[2]];                           \
            if (wt == 0)                                                                \
                continue;                                                               \
            const T *c = v + (u[0] ? cs[0] : 0) + (u[1] ? cs[1] : 0) + (u[2] ? cs[2] : 0); \
            for (int a = 0; a < 3; a++)                                                 \
                g[a] += wt * sc[a][u[a]] * DIFF(c[hi[a][u[a]]], c[lo[a][u[a]]]);        \
        }                                                                               \
    }

GRADIENT(grad_u8, uint8_t, DIFF_U8)
GRADIENT(grad_f32, float, DIFF_F32)
#undef GRADIENT
#undef ROW
#undef DIFF_U8
#undef DIFF_F32

/* ---- fields and shading --------------------------------------------------------- */

/* The raw opacity node at value v: a transfer function of v inline. */
static inline double opacity_at(const vlp_fast *f, double v)
{
    const vlp_fnode *on = &f->nodes[f->field[0]];
    if (on->kind == VLP_FN_MAP && f->nodes[on->src].kind == VLP_FN_VALUE)
        return vlp_map_value(on->map, on->j, v);
    return vlp_fast_node(f, f->field[0], v);
}

/* Ray r's shading terms: the view's, made once a frame, for a ray of an
 * orthographic view (vlr_fast_view), else own, made in it. */
static const fshade *fshade_init(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r,
                                 fshade *own)
{
    const vlr_fast *fa = ob->fast;
    if (vlr_view_ray(ob, r))
        return &fa->view;
    fshade_make(c, ob, r->d, own);
    return own;
}

/* The world normal N = -grad (not unit) of the sample read at fs. */
static inline void normal_at(const vlr_fast *fa, const fsample *fs, double N[3])
{
    const vlp_fast *f = fa->pf;
    double g[3];
    if (f->u8) {
        grad_u8(fa, f->u8, fs, f->nn, g);
    } else {
        grad_f32(fa, f->f32, fs, f->nn, g);
    }
    for (int i = 0; i < 3; i++)
        N[i] = fa->nm[i][0] * g[0] + fa->nm[i][1] * g[1] + fa->nm[i][2] * g[2];
}

/* colour() for a lean object (constant fields, lit by directional lights
 * only): the same arithmetic without the cases it cannot meet. */
static void colour_lean(const vlr_ctx *c, const vlr_obj *ob, const fshade *sh, const fsample *fs,
                        float out[3])
{
    const vlr_fast *fa = ob->fast;
    const double *fv = fa->f;
    double o[3] = {sh->amb[0], sh->amb[1], sh->amb[2]}, N[3];
    normal_at(fa, fs, N);
    double len = sqrt(vl_v3_dot(N, N));
    if (len > 0 && isfinite(len)) {
        double s = 1 / len, kd = fv[5], ks = fv[6], ne = fv[7] > 0 ? fv[7] : 0;
        int flipping = ob->toggles & VL_FLIPNORMALS;
        vl_v3_scale(N, N, s);
        for (int l = 0; l < c->n_lights; l++) {
            const vlr_light *lt = &c->lights[l];
            double diff, spec;
            if (!vlr_phong(N, lt->l, sh->H[l], flipping, kd, ks, ne, &diff, &spec))
                continue;
            for (int i = 0; i < 3; i++)
                o[i] += lt->rgb[i] * (diff * fv[1 + i] + spec);
        }
    }
    for (int i = 0; i < 3; i++)
        out[i] = vlr_clamp01(o[i]);
}

/* Colour of sample k (value v, read at fs) of ray r: its fields, its
 * normal, and shade.c's vlr_shade without shadows and reflection. */
static void colour(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r, const fshade *sh,
                   const fsample *fs, double v, double t, float out[3])
{
    const vlr_fast *fa = ob->fast;
    const vlp_fast *f = fa->pf;
    double own[VLS_NFIELDS], o[3];
    const double *fv = fa->f;
    if (!fa->konst) {
        for (int i = 1; i <= 7; i++)
            own[i] = vlp_fast_node(f, f->field[i], v);
        fv = own;
    }
    if (!(ob->toggles & VL_RECEIVELIGHT)) {
        for (int i = 0; i < 3; i++)
            out[i] = vlr_clamp01(fv[1 + i]);
        return;
    }
    for (int i = 0; i < 3; i++)
        o[i] = vlr_ambient(c, fv, i);
    double N[3], len = 0;
    if (f->gscale != 0) {
        normal_at(fa, fs, N);
        len = sqrt(vl_v3_dot(N, N));
        if (len > 0)
            vl_v3_scale(N, N, 1 / len);
    }
    if (len > 0 && isfinite(len)) {
        double kd = fv[5], ks = fv[6], ne = fv[7] > 0 ? fv[7] : 0, x[3] = {0, 0, 0};
        int have_x = 0;
        for (int l = 0; l < c->n_lights; l++) {
            const vlr_light *lt = &c->lights[l];
            double L[3], H[3], att, dist, diff, spec;
            const double *Hp = sh->H[l];   /* a directional light's, made once a ray */
            if (!lt->directional && !have_x) {
                vl_v3_madd(x, r->o, r->d, t);
                have_x = 1;
            }
            if (!vlr_light_dir(lt, x, L, &att, &dist))
                continue;
            if (!lt->directional) {
                vl_v3_add(H, L, sh->V);
                vl_v3_normalize(H);
                Hp = H;
            }
            if (!vlr_phong(N, L, Hp, ob->toggles & VL_FLIPNORMALS, kd, ks, ne, &diff, &spec))
                continue;
            for (int i = 0; i < 3; i++)
                o[i] += att * lt->rgb[i] * (diff * fv[1 + i] + spec);
        }
    }
    for (int i = 0; i < 3; i++)
        out[i] = vlr_clamp01(o[i]);
}

/* ---- DVR ---------------------------------------------------------------------- */

/* A ray's compositing state. */
typedef struct fdvr {
    const vlr_ctx *c;
    const vlr_obj *ob;
    const vlr_ray *r;
    const fray *fr;
    double t0;
    int shadow;
    const fshade *sh;             /* made at the first sample shaded (NULL before) */
    float *rgb, acc;
    vlr_batch b;                  /* shade4: the samples not yet shaded */
    const vlr_f8ray *s8;          /* dvr8: sh in float */
    /* sh and s8 when they are not the view's, and the ray's scan (dvr8's,
     * the DVR scan's) */
    fshade own;
    vlr_f8ray own8;
    vlr_scan scan;
} fdvr;

/* Add a sample's colour col of weight kk to the ray's. */
static inline void add_colour(fdvr *p, float kk, const float col[3])
{
    for (int i = 0; i < 3; i++)
        p->rgb[i] += kk * col[i];
}

/* Shade the batch's samples and add their colours, in their order. */
static void flush(fdvr *p)
{
#if VLR_SHADE4
    float col[4][3];
    if (!p->b.n)
        return;
    vlr_shade4(p->c, p->ob, p->sh->amb, &p->sh->H[0][0], &p->b, col);
    for (int j = 0; j < p->b.n; j++)
        add_colour(p, p->b.kk[j], col[j]);
    p->b.n = 0;
#else
    (void)p;
#endif
}

/* Colour the visible sample at fs of weight kk: at once, or (shade4) with
 * the next three; a sample at the volume's edge waits for none. */
static inline void shade(fdvr *p, const fsample *fs, double v, long k, float kk)
{
    const vlr_fast *fa = p->ob->fast;
    float col[3];
    if (fa->shade4 && inner(fa, fs)) {
        vlr_batch *b = &p->b;
        b->off[b->n] = (int)fs->off;
        memcpy(b->t[b->n], fs->t, sizeof fs->t);
        b->kk[b->n] = kk;
        if (++b->n == 4)
            flush(p);
        return;
    }
    flush(p);
    if (fa->lean)
        colour_lean(p->c, p->ob, p->sh, fs, col);
    else
        colour(p->c, p->ob, p->r, p->sh, fs, v, p->t0 + ((double)k + 0.5) * p->ob->step, col);
    add_colour(p, kk, col);
}

/* A ray of the float DVR: its shading terms (a shadow ray has none). */
static void dvr8_ray(fdvr *p)
{
    const vlr_fast *fa = p->ob->fast;
    if (p->shadow)
        return;
    p->sh = fshade_init(p->c, p->ob, p->r, &p->own);
    p->s8 = &fa->view8;
    if (p->sh != &fa->view) {
        f8ray_make(p->c, p->sh, &p->own8);
        p->s8 = &p->own8;
    }
}

/* Samples s .. s + valid - 1 of the ray by vlr_dvr8, the colours of those
 * whose cell lies at the volume's edge from colour_lean; 1 when the ray
 * is then opaque. */
static int dvr8_run(fdvr *p, long s, int valid)
{
    const vlr_fast *fa = p->ob->fast;
    float kk[8];
    unsigned edge;
    int opaque = vlr_dvr8(&fa->f8, p->s8, &p->scan, s, valid, p->rgb, &p->acc, kk, &edge);
    for (; edge; edge &= edge - 1) {
        int j = __builtin_ctz(edge);
        fsample fs;
        float col[3];
        place(fa, p->fr, s + j, 0, &fs);
        read_at(fa, &fs);
        colour_lean(p->c, p->ob, p->sh, &fs, col);
        add_colour(p, kk[j], col);
    }
    return opaque;
}

/* The float DVR's march from sample k: eight samples a call, each eight
 * (but those after eight that found something visible) starting past the
 * transparent blocks (the leap table) its first sample lies in.  No block
 * walk: the view map has started the ray near its first visible sample,
 * and a lean object's ray is soon opaque (DVR 512^2: 20M fewer
 * instructions than walking every block).  The map
 * starts it at the first unit any line near it meets, though: the
 * samples up to the ray's first cell that is not clear are passed over
 * first, where a call of eight found nothing visible about once a ray
 * (DVR 512^2 5%, 256^2 4% faster, the same bytes), four at a time
 * (vlr_walk_clear; against one at a time, 512^2 one thread 16.2 -> 15.3
 * ms, 256^2 two threads 2.49 -> 2.39 ms). */
static void dvr8_march(fdvr *p, long k)
{
    const vlr_fast *fa = p->ob->fast;
    const vlp_fast *f = fa->pf;
    const fray *fr = p->fr;
    vlr_scan_ray(fa, fr, &p->scan);
    dvr8_ray(p);
    /* a cell that is not clear lies in a block that is not transparent
     * (its bound takes the cell's voxels): no leap from the walk's end */
    int no_leap = f->clear != NULL;
    if (no_leap)
        k = vlr_walk_clear(fa, fr, k);
    for (; k < fr->n;) {
        int b[3], r = 0;
        if (!no_leap) {
            block_at(fa, fr, k, b);
            r = f->leap[block_index(f, b)];
        }
        if (r) {
            k = leave_cube(fa, fr, k, b, r);
            no_leap = 0;
            continue;
        }
        int valid = fr->n - k < 8 ? (int)(fr->n - k) : 8;
        float acc = p->acc;
        if (dvr8_run(p, k, valid))
            return;
        /* eight that found something visible: the next eight are not
         * looked up either, as they seldom lie in a transparent block
         * (DVR 512^2 1% faster, the same bytes) */
        no_leap = p->acc > acc;
        k += valid;
    }
}

/* Sample k of the ray for voxels of type T, evaluated exactly and
 * composited; 1 when the ray is then opaque.  The march: block by block,
 * sample by sample through each block that is not transparent, skipping
 * the samples whose cell is clear. */
#define DVR_MARCH(name, T, recon, nn)                                                   \
    static inline int name##_one(fdvr *p, const T *d, long k, fsample *fs)              \
    {                                                                                   \
        const vlr_fast *fa = p->ob->fast;                                               \
        const vlp_fast *f = fa->pf;                                                     \
        read_at(fa, fs);                                                                \
        double v = f->va + f->vb * recon(fa, d, fs, nn);                                \
        if (v >= fa->glo && v <= fa->ghi)                                               \
            return 0;                                                                   \
        double o = vlr_opacity(opacity_at(f, v));                                       \
        if (o == 0)                                                                     \
            return 0;                                                                   \
        double e = p->ob->expo;                                                         \
        float alpha = (float)(e == 1 ? o : 1 - pow(1 - o, e)), kk = (1 - p->acc) * alpha; \
        if (!p->shadow) {                                                               \
            if (!p->sh)                                                                 \
                p->sh = fshade_init(p->c, p->ob, p->r, &p->own);                        \
            shade(p, fs, v, k, kk);                                                     \
        }                                                                               \
        p->acc += kk;                                                                   \
        return p->acc >= VLR_OPAQUE;                                                    \
    }                                                                                   \
    static inline int name##_at(fdvr *p, const T *d, long k)                            \
    {                                                                                   \
        const vlr_fast *fa = p->ob->fast;                                               \
        const vlp_fast *f = fa->pf;                                                     \
        fsample fs;                                                                     \
        place(fa, p->fr, k, nn, &fs);                                                   \
        return !(f->clear && vlp_cell_clear(f, fs.cell)) && name##_one(p, d, k, &fs);   \
    }                                                                                   \
    static void name(fdvr *p, const T *d, long k)                                       \
    {                                                                                   \
        const vlr_fast *fa = p->ob->fast;                                               \
        const vlp_fast *f = fa->pf;                                                     \
        const fray *fr = p->fr;                                                         \
        int simd = !nn && fa->simd_dvr;                                                 \
        if (simd)                                                                       \
            vlr_scan_ray(fa, fr, &p->scan);                                             \
        long done = k;   /* the scan has taken the samples before it */                 \
        fwalk w;                                                                        \
        walk_init(&w, fa, fr, k);                                                       \
        while (k < fr->n) {                                                             \
            int leap = f->leap[w.bi];                                                   \
            if (walk_leap(&w, fa, fr, &k, leap))                                        \
                continue;                                                               \
            long end = walk_end(&w, fr, k);                                             \
            /* eight samples a scan, in order, across the block's end too \
             * (as MIP's): a sample it drops is transparent */                  \
            for (long s = k > done ? k : done; simd && !leap && s < end; s = done) {    \
                int valid = fr->n - s < 8 ? (int)(fr->n - s) : 8;                       \
                for (unsigned u = vlr_scan8_out(&p->scan, s, valid, fa->slo, fa->shi); u; u &= u - 1) \
                    if (name##_at(p, d, s + __builtin_ctz(u)))                          \
                        return;                                                         \
                done = s + valid;                                                       \
            }                                                                           \
            for (; !simd && !leap && k < end; k++)                                      \
                if (name##_at(p, d, k))                                                 \
                    return;                                                             \
            k = end;                                                                    \
            walk_step(&w, f);                                                           \
        }                                                                               \
    }

DVR_MARCH(dvr_u8, uint8_t, recon_u8, 0)
DVR_MARCH(dvr_u8_nn, uint8_t, recon_u8, 1)
DVR_MARCH(dvr_f32, float, recon_f32, 0)
DVR_MARCH(dvr_f32_nn, float, recon_f32, 1)
#undef DVR_MARCH

/* vlr_fast_dvr from ray r's line fr through the object (t0: its entry),
 * sample k on. */
static void dvr_march(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r, const fray *fr,
                      long k, double t0, int shadow, float rgb[3], float *a)
{
    const vlp_fast *f = ob->fast->pf;
    /* the members not set here are written before they are read: zeroing
     * the state (a 168-byte string store) took a tenth of this function */
    fdvr p;
    p.c = c, p.ob = ob, p.r = r, p.fr = fr, p.t0 = t0, p.shadow = shadow, p.rgb = rgb;
    p.acc = *a;
    p.sh = NULL;
    p.s8 = NULL;
    p.b.n = 0;
    if (ob->fast->dvr8)   /* uint8 trilinear data (shade4_ok) */
        dvr8_march(&p, k);
    else if (f->u8)
        (f->nn ? dvr_u8_nn : dvr_u8)(&p, f->u8, k);
    else
        (f->nn ? dvr_f32_nn : dvr_f32)(&p, f->f32, k);
    flush(&p);
    *a = p.acc;
}

void vlr_fast_dvr(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r, double t0, double t1,
                  int shadow, float rgb[3], float *a)
{
    fray fr;
    long k;
    if (fray_make(&fr, &k, ob, r, t0, t1))
        dvr_march(c, ob, r, &fr, k, t0, shadow, rgb, a);
}

/* ---- MIP ---------------------------------------------------------------------- */

/* The greatest opacity so far: its value, first sample, the sample's
 * value v; seen, the greatest v so far when the opacity never decreases
 * (a sample below it cannot be picked). */
typedef struct fmip {
    double top, vtop, seen;
    long ktop;
    float fv;                     /* mip8: the pick's float value */
} fmip;

/* The float MIP's bound for skipping with the greatest float value fv so
 * far: the opacity at fv less the float error.  A block of a bound no
 * greater holds no sample whose float value is above fv (its value,
 * within delta of that, would be above fv - delta, and the opacity
 * rises), so what is skipped could not be the pick: the pick, the first
 * sample of the greatest float value, is the same whatever the seed. */
static double mip8_bound(const vlr_fast *fa, float fv)
{
    return opacity_at(fa->pf, (double)fv - fa->delta);
}

/* MIP picks in float from sample k, the seed's (at ts steps from t0, as
 * for the scan below) first.  With the cells' maxima, by vlr_mip_cells;
 * else VLR_MIP_RUN samples a call, each run starting past the blocks its
 * first sample lies in whose bound cannot beat the maximum (the level
 * leap tables), as the walk would skip them; no block walk.  The pick's
 * value is its float value. */
static void mip8_march(const vlr_fast *fa, const fray *fr, long k, double ts, fmip *m)
{
    const vlp_fast *f = fa->pf;
    vlr_scan sc;
    int level = 0;   /* as the walk's */
    vlr_scan_ray(fa, fr, &sc);
    double ks = floor(ts);
    int seeded = ks >= (double)k && ks < (double)fr->n;
    float v;
    if (sc.cm && fr->n <= INT32_MAX) {   /* its lanes hold 32-bit sample indices */
        m->ktop = vlr_mip_cells(&sc, k, fr->n, seeded ? (long)ks : -1, &m->fv);
        k = fr->n;
    } else if (seeded && vlr_scan_max(&sc, (long)ks, 1, -INFINITY, &v) == 0 &&
               opacity_at(f, v) > 0) {
        /* the pick so far; the scan gives the seed's sample this float
         * value again, so from just below it the seed, or an earlier
         * sample as high, is found as the pick */
        m->ktop = (long)ks;
        m->fv = nextafterf(v, -INFINITY);
        m->top = mip8_bound(fa, m->fv);
    }
    while (k < fr->n) {
        int b[3];
        block_at(fa, fr, k, b);
        size_t bi = block_index(f, b);
        if (f->bmax[bi] <= m->top) {
            while (level + 1 < VLP_FAST_LEVELS && f->lthr[level + 1] <= m->top)
                level++;
            int r = f->lleap[level][bi];
            k = leave_cube(fa, fr, k, b, r > 1 ? r : 1);
            continue;
        }
        int valid = fr->n - k < VLR_MIP_RUN ? (int)(fr->n - k) : VLR_MIP_RUN, j;
        if ((j = vlr_scan_max(&sc, k, valid, m->fv, &m->fv)) >= 0) {
            m->ktop = k + j;
            m->top = mip8_bound(fa, m->fv);
        }
        k += valid;
    }
    m->vtop = m->fv;
    m->top = opacity_at(f, m->vtop);
    if (!(m->top > 0))
        m->ktop = -1;   /* only transparent samples */
}

/* The scan for voxels of type T: first the seed's sample (at ts steps from
 * t0, unless ts is NaN), then sample by sample, or for a non-decreasing
 * opacity through the scan, dropping samples below the greatest value so
 * far; each block whose bound cannot beat the maximum is skipped. */
#define MIP_SCAN(name, T, recon, nn)                                                    \
    static inline double name##_value(const vlr_fast *fa, const fray *fr, const T *d, long k) \
    {                                                                                   \
        const vlp_fast *f = fa->pf;                                                     \
        fsample fs;                                                                     \
        place(fa, fr, k, nn, &fs);                                                      \
        read_at(fa, &fs);                                                               \
        return f->va + f->vb * recon(fa, d, &fs, nn);                                   \
    }                                                                                   \
    /* The sample nearest depth t (in steps from the ray's t0: sample i is \
     * at i + 1/2), a pick's depth on a nearby ray, as a lower bound of the \
     * ray's maximum: the greatest double below its opacity (so that it, \
     * or an earlier sample of the same opacity, is still the pick), and \
     * for an opacity that rises, its value (no sample of a lower value \
     * can tie then: model/fast.c's rises). */                             \
    static void name##_seed(const vlr_fast *fa, const fray *fr, const T *d, long k, double t, \
                            fmip *m)                                                    \
    {                                                                                   \
        double ks = floor(t);                                                           \
        if (!(ks >= (double)k && ks < (double)fr->n))                                   \
            return;   /* outside the samples the view map leaves: all transparent */   \
        double v = name##_value(fa, fr, d, (long)ks), o = opacity_at(fa->pf, v);        \
        if (!(o > 0))                                                                   \
            return;                                                                     \
        m->top = nextafter(o, 0);                                                       \
        if (fa->pf->rises && v > m->seen)                                               \
            m->seen = v;                                                                \
    }                                                                                   \
    static inline void name##_one(const vlr_fast *fa, const fray *fr, const T *d, long k, \
                                  int mono, fmip *m)                                    \
    {                                                                                   \
        double v = name##_value(fa, fr, d, k);                                          \
        if (mono) {                                                                     \
            if (!(v >= m->seen))                                                        \
                return;                                                                 \
            m->seen = v;                                                                \
        }                                                                               \
        double o = opacity_at(fa->pf, v);                                               \
        if (o > m->top) {                                                               \
            m->top = o;                                                                 \
            m->vtop = v;                                                                \
            m->ktop = k;                                                                \
        }                                                                               \
    }                                                                                   \
    static void name(const vlr_fast *fa, const fray *fr, const T *d, long k, double ts,  \
                     fmip *m)                                                           \
    {                                                                                   \
        const vlp_fast *f = fa->pf;                                                     \
        if (ts == ts)                                                                   \
            name##_seed(fa, fr, d, k, ts, m);                                           \
        vlr_scan sc;                                                                    \
        int simd = !nn && fa->simd_mip;                                                 \
        if (simd)                                                                       \
            vlr_scan_ray(fa, fr, &sc);                                                  \
        fwalk w;                                                                        \
        int level = 0;   /* the highest level the maximum has reached: lthr rises \
                            with l and the maximum only rises, so it only rises */   \
        long done = k;   /* the scan has taken the samples before it */                 \
        walk_init(&w, fa, fr, k);                                                       \
        while (k < fr->n) {                                                             \
            size_t bi = w.bi;                                                           \
            int leap = f->leap[bi];                                                     \
            double bmax = f->bmax[bi];                                                  \
            if (bmax <= m->top) {                                                       \
                while (level + 1 < VLP_FAST_LEVELS && f->lthr[level + 1] <= m->top)     \
                    level++;                                                            \
                leap = f->lleap[level][bi];   /* that level's distance */               \
            }                                                                           \
            if (walk_leap(&w, fa, fr, &k, leap))                                        \
                continue;                                                               \
            long end = walk_end(&w, fr, k);                                             \
            /* eight samples a scan, from the first not yet taken, across the \
             * block's end too: a sample of a block the walk would skip \
             * cannot be the pick, so evaluating it changes nothing, and one \
             * the next block scans is not scanned twice */                   \
            for (long s = k > done ? k : done; simd && s < end && m->top < bmax; s = done) { \
                int valid = fr->n - s < 8 ? (int)(fr->n - s) : 8;                       \
                unsigned u = vlr_scan8_min(&sc, s, valid, (float)(m->seen - fa->delta),  \
                                           (float)fa->delta);                           \
                for (; u; u &= u - 1)                                                   \
                    name##_one(fa, fr, d, s + __builtin_ctz(u), 1, m);                  \
                done = s + valid;                                                       \
            }                                                                           \
            for (; !simd && k < end && m->top < bmax; k++)                              \
                name##_one(fa, fr, d, k, 0, m);                                         \
            k = end;                                                                    \
            walk_step(&w, f);                                                           \
        }                                                                               \
    }

MIP_SCAN(mip_u8, uint8_t, recon_u8, 0)
MIP_SCAN(mip_u8_nn, uint8_t, recon_u8, 1)
MIP_SCAN(mip_f32, float, recon_f32, 0)
MIP_SCAN(mip_f32_nn, float, recon_f32, 1)
#undef MIP_SCAN

/* vlr_fast_mip from ray r's line fr through the object (t0: its entry),
 * sample k on. */
static int mip_march(const vlr_ctx *c, const vlr_obj *ob, const fray *fr, long k, double t0,
                     double *pick, double *best, double *tbest, float col[3])
{
    const vlr_fast *fa = ob->fast;
    const vlp_fast *f = fa->pf;
    fmip m = {0, 0, fa->vstart, -1, -INFINITY};
    double fv[VLS_NFIELDS];
    /* the seed's depth in steps from t0 (sample i at i + 1/2; NaN: none) */
    double ts = (*pick - t0) / ob->step;
    if (fa->mip8)   /* trilinear data (the scan's) */
        mip8_march(fa, fr, k, ts, &m);
    else if (f->u8)
        (f->nn ? mip_u8_nn : mip_u8)(fa, fr, f->u8, k, ts, &m);
    else
        (f->nn ? mip_f32_nn : mip_f32)(fa, fr, f->f32, k, ts, &m);
    if (m.ktop < 0)
        return 0;
    /* fields of one node one call (R, G and B, often; R the opacity's node,
     * whose value at the pick is m.top: MIP 512^2 1% faster) */
    fv[0] = m.top;
    for (int i = 1; i <= 4; i++)
        fv[i] = f->field[i] == f->field[i - 1] ? fv[i - 1] : vlp_fast_node(f, f->field[i], m.vtop);
    vlr_shade_ambient(c, ob, fv, col);
    *best = m.top;
    *tbest = t0 + ((double)m.ktop + 0.5) * ob->step;
    *pick = *tbest;
    return 1;
}

int vlr_fast_mip(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r, double t0, double t1,
                 double *pick, double *best, double *tbest, float col[3])
{
    fray fr;
    long k;
    return fray_make(&fr, &k, ob, r, t0, t1) && mip_march(c, ob, &fr, k, t0, pick, best, tbest, col);
}

/* ---- primary rays of a lone object ------------------------------------------ */

void vlr_solo_way(const vlr_obj *ob, const vlr_ray *r, vlr_sray *s)
{
    double t1;
    s->live = vlr_clip_obj(ob, r, &s->t0, &t1, NULL, NULL) && fray_make(&s->fr, &s->k, ob, r, s->t0, t1);
}

/* The ways of rays r[0 .. n-1] (n <= 4) into s: four of the view at once
 * where they can be. */
static void solo_ways(const vlr_obj *ob, const vlr_ray *r, int n, vlr_sray *s)
{
    unsigned rest = (1u << n) - 1;
    if (n == 4 && ob->fast->way4 && vlr_view_ray(ob, &r[0]) && vlr_view_ray(ob, &r[1]) &&
        vlr_view_ray(ob, &r[2]) && vlr_view_ray(ob, &r[3]))
        rest = vlr_solo_way4(ob, r, s);
    for (; rest; rest &= rest - 1)
        vlr_solo_way(ob, &r[__builtin_ctz(rest)], &s[__builtin_ctz(rest)]);
}

/* Each ray's way is a chain of dependent operations (clip, line, view
 * map) some hundred cycles long, which its samples wait for: made ahead,
 * the next four rays' run while the four before are marched (one ray
 * ahead, each made alone: DVR 256^2 2% faster, one thread or two, than
 * at the ray's own turn; two ahead no faster).  Four of the view made at
 * once (vlr_solo_way4) take 190 instructions a ray where one alone took
 * 680 (callgrind, DVR 256^2): DVR 256^2 two threads 1.99 -> 1.80 ms, one
 * 3.55 -> 3.15; DVR 512^2 6.93 -> 6.18; MIP 512^2 23.9 -> 22.4.  The
 * float DVR's walk to the first cell that is not clear stays in the
 * march: made ahead too, DVR 256^2 took 3% longer (its mispredicted
 * branches, before the march in program order, threw away the march's
 * work begun). */
void vlr_fast_solo(vlr_worker *w, const vlr_ray *r, int n, float rgb[][3], float *a)
{
    const vlr_ctx *c = w->c;
    const vlr_obj *ob = c->solo;
    vlr_sray s[2][4];
    double best, tbest;
    float col[3];
    solo_ways(ob, r, n < 4 ? n : 4, s[0]);
    for (int i0 = 0; i0 < n; i0 += 4) {
        const vlr_sray *q = s[(i0 >> 2) & 1];
        if (i0 + 4 < n)
            solo_ways(ob, &r[i0 + 4], n - i0 - 4 < 4 ? n - i0 - 4 : 4, s[((i0 >> 2) + 1) & 1]);
        for (int i = i0; i < i0 + 4 && i < n; i++, q++) {
            rgb[i][0] = rgb[i][1] = rgb[i][2] = a[i] = 0;
            if (!q->live)
                continue;
            if (ob->type == VL_DVR) {
                dvr_march(c, ob, &r[i], &q->fr, q->k, q->t0, 0, rgb[i], &a[i]);
            } else if (mip_march(c, ob, &q->fr, q->k, q->t0, &w->pick[ob->index], &best, &tbest,
                                 col)) {
                vlr_over(rgb[i], &a[i], col, (float)vlr_opacity(best));
            }
        }
    }
}
