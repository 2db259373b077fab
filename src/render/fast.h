/*
 * fast.h - what the two files of the fast path share (fast.c: the loops;
 * fast_simd.c: the AVX2 scan that finds, eight MIP samples at a time, the
 * samples worth evaluating exactly, the AVX2 shading of four DVR
 * samples at once, the float paths: DVR of eight samples at once, MIP
 * picks; and the ways of four primary rays at once).
 *
 * The scan works in float and is only a filter: it drops a sample only
 * when its float value lies below the greatest value so far, or below
 * another sample's of the eight, by more than the float error (`delta`,
 * a bound on the difference between a float and a double value:
 * fast.c), so every sample it keeps is then evaluated in double exactly
 * as before.  It runs on trilinear data of at most VLR_SIMD_DIM voxels
 * per axis (float positions are exact enough there for delta to hold).
 * The float paths (vlr_dvr8, vlr_scan_max, vlr_mip_cells) are not
 * filters: their results are used as they are, within 1/255 of the
 * double ones.
 */
#ifndef VLR_FAST_H
#define VLR_FAST_H

#include "model/fast.h"
#include "render/trace.h"

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define VLR_SIMD 1
#else
#define VLR_SIMD 0
#endif

/* The four-sample shading (vlr_shade4) matches the scalar doubles where
 * they are SSE2's: x86-64. */
#if VLR_SIMD && defined(__x86_64__)
#define VLR_SHADE4 1
#else
#define VLR_SHADE4 0
#endif

#define VLR_SIMD_DIM 1024

/* One ray's samples: x(k) = xs + k xd in voxel coordinates, k < n. */
typedef struct fray {
    double xs[3], xd[3];
    double inv[3];                /* 1 / xd */
    long n;
} fray;

/* A primary ray's way through a lone fast object (vlr_fast_solo), made
 * before its samples are taken: `live` when it has samples, from k on
 * its line fr, entering at t0. */
typedef struct vlr_sray {
    int live;
    double t0;
    fray fr;
    long k;
} vlr_sray;

/* Ray r's way through object ob: its clip, line and view map (fast.c). */
void vlr_solo_way(const vlr_obj *ob, const vlr_ray *r, vlr_sray *s);
/* The ways of four rays of ob's view (vlr_view_ray; ob->fast->way4 set)
 * at once, lane by lane with vlr_solo_way's operations in its order
 * (AVX2), so the same bits; a lane the common case does not cover (an
 * origin that is not finite, a count of samples its first guess does not
 * give) is left out: bit i of the result, for vlr_solo_way. */
unsigned vlr_solo_way4(const vlr_obj *ob, const vlr_ray r[4], vlr_sray s[4]);

/* The float form of a ray and its object for a scan. */
typedef struct vlr_scan {
    float xs[3], xd[3];
    float hi[3];                  /* n - 1 per axis */
    int cmax[3];                  /* last cell per axis */
    int st[3];                    /* strides (elements) */
    int dn[3];                    /* offset of the next voxel, 0 when n = 1 */
    const uint8_t *u8;            /* voxels: one of the two */
    const float *f32;
    float va, vb;                 /* v = va + vb * stored */
    int rises;                    /* model/fast.h: a lower value is never a tie */
    const uint8_t *cm;            /* the float MIP's cells' maxima (vlp_fast cellmax) and */
    const float *ub;              /* its bounds (vlr_fast ub); cm NULL: none */
    float ivb;                    /* 1 / vb */
    int tvis;                     /* cells of a maximum <= tvis hold no visible sample */
    int wide;                     /* vlr_mip_cells takes its AVX-512 copy (vlr_avx512_ok) */
} vlr_scan;

/* Where rays parallel to an orthographic view may find visible samples
 * (fast.c, vlr_fast_view).  A line along the view's sample step xd is
 * known by where it crosses the plane x[m] = 0 of voxel space (m: the
 * axis xd leans along most), u = x[a] - ra x[m], v = x[b] - rb x[m],
 * whatever point x of it is taken.  A grid over (u, v) keeps per cell
 * the range of x[m] within which the lines through the cell meet a unit
 * that is not empty (lo > hi: none; the units are fast.c's).  Samples
 * outside it lie in empty units and are skipped, as the walk and the
 * cell test would skip them. */
typedef struct vlr_vmap {
    int m, a, b;                  /* for the view's rays (vlr_view_ray) */
    double ra, rb;
    double u0, v0, h, inv_h;      /* the grid's first corner, its cells' side (voxels) */
    int gu, gv;
    float *lo, *hi;               /* gu x gv, u fastest */
    uint32_t *sat;                /* (gu + 1) x (gv + 1): at (u, v), how many cells below
                                     both are not empty (a summed-area table) */
    double pix[3][2];             /* (u, v) of the line through the window at pixel (0, 0),
                                     and its change a pixel along x and along y */
    double slack;                 /* how far (cells) a ray's (u, v) may lie from that
                                     map of the pixels' by rounding */
} vlr_vmap;

#define VLR_FAST_LIGHTS 8

/* What the shading of a ray keeps: the view and each directional light's
 * half vector, and the ambient term of constant fields. */
typedef struct fshade {
    double V[3];
    double H[VLR_FAST_LIGHTS][3];
    double amb[3];
} fshade;

/* ---- the float DVR of a lean object (vlr_dvr8) ---- */

#define VLR_F8_KNOTS 8

/* One value in each of eight lanes: an operand of the float DVR's lane
 * by lane arithmetic as it lies, not broadcast at each use (DVR 512^2 on
 * one thread 1.8% faster). */
typedef float vlr_lanes[8];

/* What the float DVR of an object keeps (fast.c makes it once, with its
 * fast path): the opacity as pieces, from knot i on ka[i] + (v - kx[i])
 * ks[i] (a ramp's: model/mapping.c), below the first knot `below`, at and
 * above the last `above`; and the constant shading terms. */
typedef struct vlr_f8 {
    float kx[VLR_F8_KNOTS], ka[VLR_F8_KNOTS], ks[VLR_F8_KNOTS];
    int nk;
    float below, above;
    float expo;                   /* alpha = 1 - (1 - o)^expo */
    vlr_lanes nm[3][3];           /* fast.c's gradient -> world normal */
    vlr_lanes c[3], kd, ksp;      /* colour, diffuse and specular coefficients */
    int ne, flip;                 /* whole exponent; VL_FLIPNORMALS */
    int lo[3], hi[3];             /* a cell is inner when lo <= its corner <= hi */
    int safe;                     /* the first voxel of the inner cell lo, where the
                                     lanes not shaded read */
    int n_lights;                 /* the (directional) lights: towards each, its colour */
    vlr_lanes L[VLR_FAST_LIGHTS][3], rgb[VLR_FAST_LIGHTS][3];
} vlr_f8;

/* A ray's shading terms in float: fshade's ambient term and half vectors. */
typedef struct vlr_f8ray {
    vlr_lanes amb[3];
    vlr_lanes H[VLR_FAST_LIGHTS][3];
} vlr_f8ray;

/* The map's cell at grid point (u, v), both >= 0 and within the grid. */
static inline size_t vlr_vmap_index(const vlr_vmap *vm, double u, double v)
{
    return (size_t)v * (size_t)vm->gu + (size_t)u;   /* the casts floor */
}

/* Leave out of ray fr, of the view, the samples its map cell c says lie
 * in empty units: the first left in *k (from 0), fr->n past the last; 0
 * when none is. */
static inline int vlr_vmap_narrow(const vlr_vmap *vm, size_t c, fray *fr, long *k)
{
    if (!(vm->lo[c] <= vm->hi[c]))
        return 0;   /* the line meets no unit that is not empty */
    double xm = fr->xs[vm->m], inv = fr->inv[vm->m];
    double ka = (vm->lo[c] - xm) * inv, kb = (vm->hi[c] - xm) * inv;
    /* a sample or two to spare for the rounding of xs + k xd */
    double first = (ka < kb ? ka : kb) - 1, end = (ka < kb ? kb : ka) + 2;
    if (!(end > 0 && first < (double)fr->n))
        return 0;
    *k = first > 0 ? (long)first : 0;
    fr->n = end < (double)fr->n ? (long)end : fr->n;
    return *k < fr->n;
}

/* An object's fast path: its program's fast form, and what the view adds
 * to it (vlr_fast_setup, vlr_fast_view). */
typedef struct vlr_fast {
    const vlp_fast *pf;
    double w2v[3][4];             /* world point -> voxel coordinates (voxel i at i) */
    double inv_step;              /* 1 / the object's step */
    double nm[3][3];              /* the gradient (fast.c) -> world normal N = -grad */
    int konst;                    /* every field shading reads is constant: in f */
    int lean;                     /* konst, lit, a normal, directional lights only */
    double f[VLS_NFIELDS];
    double hi[3];                 /* per axis: the largest voxel coordinate, n - 1 */
    int cmax[3];                  /* the last cell (n - 2; 0 when n = 1) */
    double cmaxd[3];              /* the same, for place() */
    int simd;                     /* VL_NOFAST=simd unset: place() places x and y as
                                     an SSE2 pair, and the scans and vlr_shade4 may run */
    int n[3];
    ptrdiff_t st[3];              /* element offset of the next voxel (0 when n = 1) */
    int scan_ok;                  /* the scans may run (scan and delta are made) */
    int simd_mip;                 /* the scan serves MIP (a non-decreasing opacity) */
    int simd_dvr;                 /* the scan serves DVR: vlr_scan8_out with slo, shi */
    float slo, shi;
    double delta;                 /* bound on a float value's error (v units) */
    double vstart;                /* MIP: below this value the opacity is <= 0 */
    double glo, ghi;              /* DVR: the opacity is <= 0 for glo <= v <= ghi (the
                                     first transparent gap; glo > ghi: none) */
    vlr_scan scan;                /* the scan's object part (the ray part per ray) */
    float ub[256];                /* scan.ub: >= the float value of any sample of a cell
                                     whose greatest voxel is i */
    int shade4;                   /* DVR samples are shaded four at once: vlr_shade4 */
    int dvr8;                     /* DVR in float, eight samples at once: vlr_dvr8 */
    int mip8;                     /* MIP picks in float: vlr_mip_cells (scan.cm set)
                                     or vlr_scan_max */
    vlr_f8 f8;
    vlr_f8ray view8;              /* the view's rays' shading terms in float */
    vlr_vmap *vmap;               /* NULL: no orthographic view, or no memory for it */
    int way4;                     /* the view's rays' ways four at a time (vlr_solo_way4):
                                     AVX2, VL_NOFAST not simd, the view's direction one
                                     clip_dir takes */
    fshade view;                  /* an orthographic view's rays (ob->view set): their */
    double view_xd[3], view_inv[3];   /* shading terms, sample step and its inverse,
                                         made once a frame */
} vlr_fast;

/* The scan of ray line fr through fa's object: the object part and the
 * line's, in float. */
static inline void vlr_scan_ray(const vlr_fast *fa, const fray *fr, vlr_scan *sc)
{
    *sc = fa->scan;
    for (int a = 0; a < 3; a++) {
        sc->xs[a] = (float)fr->xs[a];
        sc->xd[a] = (float)fr->xd[a];
    }
}

/* Of the `valid` MIP samples k .. k + valid - 1 (the rest of the eight
 * lie past the ray's end): bit j set when sample k + j may be the pick,
 * its value being >= min (min less delta: the greatest so far is exact)
 * and not below another of them by more than 2 delta; unless the opacity
 * rises (sc->rises), only an earlier one counts, as an earlier sample of
 * a lower value may have the same opacity and then be the pick. */
unsigned vlr_scan8_min(const vlr_scan *sc, long k, int valid, float min, float delta);

/* Samples a call of the float MIP takes: two scans of eight (one had
 * 7% fewer in the time of two; 24 and 32 ran as 16). */
#define VLR_MIP_RUN 16

/* Of the `valid` (at most VLR_MIP_RUN) MIP samples k .. k + valid - 1, in
 * float: the first of those of the greatest value, when that value is
 * above `above` (its offset from k; the value in *vmax), else -1. */
int vlr_scan_max(const vlr_scan *sc, long k, int valid, float above, float *vmax);

/* The float MIP's pick among samples k .. n - 1 by the cells' maxima
 * (sc->cm set): the first sample of the greatest float value (its index,
 * its value in *fv), or -1 when no sample is visible.  The group of
 * eight holding sample seed (-1: none; where a nearby ray found its
 * pick) is evaluated first, so that the groups whose cells cannot beat
 * it are never evaluated.  n <= INT32_MAX. */
long vlr_mip_cells(const vlr_scan *sc, long k, long n, long seed, float *fv);

/* Of the `valid` DVR samples k .. k + valid - 1: bit j clear when sample
 * k + j's float value lies in (lo, hi), so that its value lies in the
 * first transparent gap (lo and hi the gap's ends moved in by delta):
 * the sample is then transparent and is not evaluated. */
unsigned vlr_scan8_out(const vlr_scan *sc, long k, int valid, float lo, float hi);

/* Up to four samples of a ray waiting for their colours (fast.c). */
typedef struct vlr_batch {
    int n;
    int off[4];                   /* each cell's first voxel; the cell at least a
                                     voxel inside the volume on every side */
    double t[4][3];               /* the upper corners' weights */
    float kk[4];                  /* each sample's weight in the ray's colour */
} vlr_batch;

/* The colours of b's samples of object ob (its fast path's shade4 set: a
 * lean object on uint8 data, a whole exponent): fast.c's colour_lean with
 * the same operations in the same order lane by lane, so the same bits.
 * amb: the ray's ambient term; H: each light's half vector (3 doubles). */
void vlr_shade4(const vlr_ctx *c, const vlr_obj *ob, const double amb[3], const double *H,
                const vlr_batch *b, float col[4][3]);

/* Samples k .. k + valid - 1 of the ray of scan sc composited front to
 * back into rgb and *acc, in float: opacity, weight and (with ry, not
 * NULL) colour, the colour of a sample whose cell lies at the volume's
 * edge excepted: those samples' bits are set in *edge, with their
 * weights in kk, for the caller to shade.  1 when the ray is then
 * opaque (the samples past the one that made it so are left out). */
int vlr_dvr8(const vlr_f8 *o, const vlr_f8ray *ry, const vlr_scan *sc, long k, int valid,
             float rgb[3], float *acc, float kk[8], unsigned *edge);

/* The first of ray fr's samples k .. fr->n - 1 that lies in a cell not
 * clear (fr->n when none does), four samples placed at a time with
 * place()'s arithmetic (fast.c), so the same cells; for the float DVR
 * (at most VLR_SIMD_DIM voxels an axis, so that a cell's index fits in
 * 32 bits) of a program with clear bits. */
long vlr_walk_clear(const vlr_fast *fa, const fray *fr, long k);

/* Whether this processor runs the scan and the shading (AVX2 and FMA). */
int vlr_simd_ok(void);
/* Whether it also has AVX-512 (F and VL), for vlr_mip_cells' wide copy. */
int vlr_avx512_ok(void);

#endif
