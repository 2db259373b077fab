/*
 * fast_simd.c - the AVX2 scans of the fast path (fast.h): eight
 * consecutive samples of a ray placed, reconstructed trilinearly and
 * tested at once, in float (MIP: against the maximum; DVR: against the
 * first transparent gap).
 *
 * The voxels are read with 32-bit loads at each corner's offset: for
 * uint8 data one load holds a corner and its neighbour along x (the next
 * byte), so four loads serve the eight corners (the voxels, the dataset's
 * own or a copy, have VLP_FAST_PAD readable bytes after them, so a load
 * at the last voxel stays inside: model/fast.h).  A vector's lanes are
 * loaded one by one (words8, words4), not by the AVX2 gathers: on AMD
 * Zen those are microcoded, 14 cycles for eight against 6, and Intel's
 * microcode against Gather Data Sampling slowed them too (MIP 512^2 one
 * thread 28.3 -> 25.7 ms, DVR 10.46 -> 10.06 ms: docs/decisions.md).
 * Compiled for AVX2 through function attributes; fast.c calls these only
 * when vlr_simd_ok() says the processor has it (and vlr_mip_cells' copy
 * for AVX-512's registers where vlr_avx512_ok() says it has that).
 *
 * vlr_shade4 is fast.c's colour_lean for four samples, in double, each
 * lane doing the scalar code's operations in its order.  Both files are
 * compiled with -ffp-contract=off (CMakeLists.txt), so that no multiply
 * and add are fused on either side, and on x86-64, whose doubles are SSE2
 * (not x87's wider registers): the lanes' results are then the scalar
 * results bit for bit (tests/perf compares the images, bytes and floats,
 * with VL_NOFAST=simd).  Its twelve rows of loads read, for each sample,
 * the 32 voxels of the gradient as rows of four bytes starting a voxel
 * before the cell along x.
 *
 * vlr_dvr8 is the same lean DVR in float for eight consecutive samples:
 * their values and opacities (the transfer function's pieces), their
 * weights front to back (a prefix product of the transparencies), and
 * the colours of those in inner cells from the same twelve rows eight
 * lanes wide, four of them its values' own (fused multiply-adds allowed:
 * its results are held to 1/255, not to the doubles' bits).
 * vlr_scan_max gives a MIP ray's first sample of the greatest float
 * value among a run of samples, vlr_mip_cells along a whole ray, each
 * group of eight first bounded by its cells' greatest voxels (a byte a
 * sample of a table of them) and evaluated only where it may
 * beat the greatest so far.  vlr_walk_clear and vlr_solo_way4 place
 * samples and make rays' ways in doubles, four lanes with the scalar
 * operations each, so the same bits (tests/perf checks both lane by
 * lane).
 */
#include <math.h>
#include <string.h>

#include "render/fast.h"

#if VLR_SIMD
#include <immintrin.h>

int vlr_simd_ok(void)
{
    static int ok = -1;
    if (ok < 0)
        ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return ok;
}

int vlr_avx512_ok(void)
{
    static int ok = -1;
    if (ok < 0)
        ok = vlr_simd_ok() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
    return ok;
}

/* Where eight points p (voxel coordinates) read, clamped to the voxels
 * as the scalar reconstruction does: per axis the cell i and the upper
 * corner's weight t, and the cells' first voxels' offsets. */
typedef struct place8 {
    __m256i i[3], off;
    __m256 t[3];
    __m256i row[4];               /* uint8: trilinear8's rows, (y, z) = (0, 0), (1, 0),
                                     (0, 1), (1, 1), from x - 1 where x > 0 */
} place8;

/* For each of the n displacements d[r], the eight 32-bit words at
 * elements off + d[r] of `size` bytes from b, into g[r]. */
__attribute__((target("avx2"))) static inline __attribute__((always_inline)) void
words8(const void *b, int size, __m256i off, const int *d, int n, __m256i *g)
{
    int o[8];
    _mm256_storeu_si256((__m256i *)(void *)o, off);
    for (int r = 0; r < n; r++) {
        const unsigned char *p = (const unsigned char *)b + (ptrdiff_t)d[r] * size;
        int w[8];
        for (int i = 0; i < 8; i++)
            memcpy(&w[i], p + (ptrdiff_t)o[i] * size, sizeof w[i]);
        g[r] = _mm256_setr_epi32(w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]);
    }
}

/* words8 for four lanes of bytes. */
__attribute__((target("avx2"))) static inline __attribute__((always_inline)) void
words4(const void *b, __m128i off, const int *d, int n, __m128i *g)
{
    int o[4];
    _mm_storeu_si128((__m128i *)(void *)o, off);
    for (int r = 0; r < n; r++) {
        const unsigned char *p = (const unsigned char *)b + d[r];
        int w[4];
        for (int i = 0; i < 4; i++)
            memcpy(&w[i], p + o[i], sizeof w[i]);
        g[r] = _mm_setr_epi32(w[0], w[1], w[2], w[3]);
    }
}

__attribute__((target("avx2,fma"))) static void place8_at(const vlr_scan *sc, const __m256 p[3],
                                                          place8 *pl)
{
    pl->off = _mm256_setzero_si256();
    for (int a = 0; a < 3; a++) {
        __m256 x = _mm256_min_ps(p[a], _mm256_set1_ps(sc->hi[a]));
        x = _mm256_max_ps(x, _mm256_setzero_ps());
        pl->i[a] = _mm256_min_epi32(_mm256_cvttps_epi32(x), _mm256_set1_epi32(sc->cmax[a]));
        pl->t[a] = _mm256_sub_ps(x, _mm256_cvtepi32_ps(pl->i[a]));
        pl->off = _mm256_add_epi32(pl->off, _mm256_mullo_epi32(pl->i[a], _mm256_set1_epi32(sc->st[a])));
    }
}

/* The values (as stored, trilinear) at the eight points placed at pl. */
__attribute__((target("avx2,fma"))) static inline __attribute__((always_inline)) __m256
trilinear8(const vlr_scan *sc, place8 *pl, int back)
{
    __m256i off = pl->off;
    const __m256 *t = pl->t;
    int dx = sc->dn[0], dy = sc->dn[1], dz = sc->dn[2];
    __m256 c000, c100, c010, c110, c001, c101, c011, c111;
    if (sc->u8) {
        /* back: each row read from the voxel before the cell's where
         * there is one (x > 0), as gradient8 reads its rows: it takes
         * these four (the volume's 1-voxel shift is a lane's 8-bit one) */
        const int d[4] = {0, dy, dz, dy + dz};
        __m256i m = _mm256_set1_epi32(0xff), s0 = _mm256_setzero_si256();
        __m256i s1 = _mm256_set1_epi32(8 * dx), *g = pl->row;
        if (back) {
            __m256i x = _mm256_cmpgt_epi32(pl->i[0], _mm256_setzero_si256());
            off = _mm256_add_epi32(off, x);
            s0 = _mm256_and_si256(x, _mm256_set1_epi32(8));
            s1 = _mm256_add_epi32(s1, s0);
        }
        words8(sc->u8, 1, off, d, 4, g);
        c000 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[0], s0), m));
        c100 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[0], s1), m));
        c010 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[1], s0), m));
        c110 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[1], s1), m));
        c001 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[2], s0), m));
        c101 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[2], s1), m));
        c011 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[3], s0), m));
        c111 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srlv_epi32(g[3], s1), m));
    } else {
        const int d[8] = {0, dx, dy, dy + dx, dz, dz + dx, dy + dz, dy + dz + dx};
        __m256i c[8];
        words8(sc->f32, (int)sizeof(float), off, d, 8, c);
        c000 = _mm256_castsi256_ps(c[0]), c100 = _mm256_castsi256_ps(c[1]);
        c010 = _mm256_castsi256_ps(c[2]), c110 = _mm256_castsi256_ps(c[3]);
        c001 = _mm256_castsi256_ps(c[4]), c101 = _mm256_castsi256_ps(c[5]);
        c011 = _mm256_castsi256_ps(c[6]), c111 = _mm256_castsi256_ps(c[7]);
    }
    __m256 c00 = _mm256_fmadd_ps(_mm256_sub_ps(c100, c000), t[0], c000);
    __m256 c10 = _mm256_fmadd_ps(_mm256_sub_ps(c110, c010), t[0], c010);
    __m256 c01 = _mm256_fmadd_ps(_mm256_sub_ps(c101, c001), t[0], c001);
    __m256 c11 = _mm256_fmadd_ps(_mm256_sub_ps(c111, c011), t[0], c011);
    __m256 c0 = _mm256_fmadd_ps(_mm256_sub_ps(c10, c00), t[1], c00);
    __m256 c1 = _mm256_fmadd_ps(_mm256_sub_ps(c11, c01), t[1], c01);
    return _mm256_fmadd_ps(_mm256_sub_ps(c1, c0), t[2], c0);
}

/* x moved up s lanes (lane i gets lane i - s), `fill` in the first s. */
__attribute__((target("avx2,fma"))) static __m256 up(__m256 x, int s, float fill)
{
    __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), n = _mm256_set1_epi32(s);
    __m256 moved = _mm256_permutevar8x32_ps(
        x, _mm256_max_epi32(_mm256_sub_epi32(lane, n), _mm256_setzero_si256()));
    return _mm256_blendv_ps(moved, _mm256_set1_ps(fill),
                            _mm256_castsi256_ps(_mm256_cmpgt_epi32(n, lane)));
}

/* Samples k .. k + 7 placed at pl (sample k at xs + k xd). */
__attribute__((target("avx2,fma"))) static inline __attribute__((always_inline)) void
place_samples(const vlr_scan *sc, long k, place8 *pl)
{
    __m256 kv = _mm256_add_ps(_mm256_set1_ps((float)k), _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7));
    __m256 p[3];
    for (int a = 0; a < 3; a++)
        p[a] = _mm256_fmadd_ps(kv, _mm256_set1_ps(sc->xd[a]), _mm256_set1_ps(sc->xs[a]));
    place8_at(sc, p, pl);
}

/* The values of the eight samples placed at pl (back: trilinear8's). */
__attribute__((target("avx2,fma"))) static inline __attribute__((always_inline)) __m256
placed_values(const vlr_scan *sc, place8 *pl, int back)
{
    return _mm256_fmadd_ps(trilinear8(sc, pl, back), _mm256_set1_ps(sc->vb), _mm256_set1_ps(sc->va));
}

/* The values of samples k .. k + 7, placed at pl (back: trilinear8's). */
__attribute__((target("avx2,fma"))) static inline __attribute__((always_inline)) __m256
values_placed(const vlr_scan *sc, long k, place8 *pl, int back)
{
    place_samples(sc, k, pl);
    return placed_values(sc, pl, back);
}

__attribute__((target("avx2,fma"))) static __m256 values(const vlr_scan *sc, long k)
{
    place8 pl;
    return values_placed(sc, k, &pl, 0);
}

/* Lanes 0 .. valid - 1 set: those of a ray's samples (the rest lie past
 * its end). */
__attribute__((target("avx2,fma"))) static __m256 live8(int valid)
{
    __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    return _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(valid), lane));
}

/* Values v of eight samples of which `valid` are the ray's: a NaN value
 * gives opacity 0, never picked, and is -inf, as are lanes past the
 * ray's end. */
__attribute__((target("avx2,fma"))) static __m256 live_only(__m256 v, int valid)
{
    __m256 ninf = _mm256_set1_ps(-INFINITY);
    v = _mm256_blendv_ps(v, ninf, _mm256_cmp_ps(v, v, _CMP_UNORD_Q));
    return _mm256_blendv_ps(ninf, v, live8(valid));
}

/* Samples k .. k + 7 of which `valid` are the ray's, as live_only. */
__attribute__((target("avx2,fma"))) static __m256 values_live(const vlr_scan *sc, long k, int valid)
{
    return live_only(values(sc, k), valid);
}

/* The greatest of the eight, in every lane. */
__attribute__((target("avx2,fma"))) static __m256 hmax8(__m256 v)
{
    __m256 m = _mm256_max_ps(v, _mm256_permute2f128_ps(v, v, 1));
    m = _mm256_max_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm256_max_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
}

__attribute__((target("avx2,fma"))) unsigned vlr_scan8_min(const vlr_scan *sc, long k, int valid,
                                                           float min, float delta)
{
    __m256 v = values_live(sc, k, valid);
    /* a lane below another by more than the two values' errors (2 delta)
     * has an opacity no greater; where the opacity rises, less, so it is
     * not the pick: m the greatest of the eight.  Where it may be flat, an
     * earlier lane of a lower value may have the same opacity and be the
     * pick (the first of equals): m the greatest of the lanes before each
     * (the eight moved up a lane, then running maxima over 1, 2, 4). */
    __m256 m;
    if (sc->rises) {
        m = hmax8(v);
    } else {
        m = up(v, 1, -INFINITY);
        for (int s = 1; s <= 4; s *= 2)
            m = _mm256_max_ps(m, up(m, s, -INFINITY));
    }
    __m256 thr = _mm256_max_ps(_mm256_sub_ps(m, _mm256_set1_ps(2 * delta)), _mm256_set1_ps(min));
    return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(v, thr, _CMP_GE_OQ));
}

__attribute__((target("avx2,fma"))) int vlr_scan_max(const vlr_scan *sc, long k, int valid,
                                                      float above, float *vmax)
{
    __m256 v[VLR_MIP_RUN / 8], all = _mm256_set1_ps(-INFINITY);
    int n = (valid + 7) / 8;
    for (int c = 0; c < n; c++) {
        v[c] = values_live(sc, k + 8 * c, valid - 8 * c);
        all = _mm256_max_ps(all, v[c]);
    }
    __m256 m = hmax8(all);
    float top = _mm256_cvtss_f32(m);
    if (!(top > above))
        return -1;
    *vmax = top;
    for (int c = 0;; c++) {
        unsigned eq = (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(v[c], m, _CMP_EQ_OQ));
        if (eq)
            return 8 * c + __builtin_ctz(eq);
    }
}

/* ---- the float MIP by the cells' maxima ------------------------------------ */

/* Groups of eight a call bounds before it evaluates any: their places
 * are kept from the bound to the evaluation (made again, 5% slower). */
#define MIP_CHUNK 32

/* The greatest cell maximum whose samples cannot beat fv (their float
 * values being <= ub[i] <= fv), at least tvis: from ub's steps of about
 * vb, then down while that overshoots (a maximum one too low only skips
 * less). */
static int cells_below(const vlr_scan *sc, float fv)
{
    float x = (fv - sc->ub[0]) * sc->ivb;
    int i = x >= 255 ? 255 : x >= 0 ? (int)x : -1;
    while (i >= 0 && sc->ub[i] > fv)
        i--;
    return i > sc->tvis ? i : sc->tvis;
}

/* The greatest float below x (x itself when not finite): nextafterf(x,
 * -INFINITY) without the library's call (MIP 512^2 1% faster). */
static float float_below(float x)
{
    uint32_t b;
    if (!(x > -INFINITY && x < INFINITY))
        return x;
    memcpy(&b, &x, sizeof b);
    b = x > 0 ? b - 1 : x < 0 ? b + 1 : 0x80000001u;   /* below 0: -FLT_TRUE_MIN */
    memcpy(&x, &b, sizeof x);
    return x;
}

/* The ray's samples among the eight from s (of samples up to n - 1). */
static int lanes_left(long s, long n)
{
    return n - s < 8 ? (int)(n - s) : 8;
}

/* The least of eight, in every lane. */
__attribute__((target("avx2,fma"))) static __m256i least8(__m256i x)
{
    x = _mm256_min_epi32(x, _mm256_permute2x128_si256(x, x, 1));
    x = _mm256_min_epi32(x, _mm256_shuffle_epi32(x, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm256_min_epi32(x, _mm256_shuffle_epi32(x, _MM_SHUFFLE(2, 3, 0, 1)));
}

/* The greatest so far, lane by lane, and each one's sample: a lane's
 * first of its greatest, so that the first of the lanes' greatest is the
 * first of the greatest. */
typedef struct mip_best {
    __m256 v;
    __m256i at;
} mip_best;

/* The group of eight from sample s (of samples up to n - 1), placed at
 * off and t, into b.  Its values are finite (uint8 data, the cells'
 * path's), so only lanes past the ray's end are made -inf (live_only's
 * test of every lane: MIP 512^2 2% slower). */
__attribute__((target("avx2,fma"))) static inline __attribute__((always_inline)) void
mip_group(const vlr_scan *sc, __m256i off, const __m256 t[3], long s, long n, mip_best *b)
{
    place8 pl;
    pl.off = off;
    memcpy(pl.t, t, sizeof pl.t);
    __m256 v = placed_values(sc, &pl, 0);
    if (n - s < 8)
        v = _mm256_blendv_ps(_mm256_set1_ps(-INFINITY), v, live8((int)(n - s)));
    __m256 above = _mm256_cmp_ps(v, b->v, _CMP_GT_OQ);
    __m256i at = _mm256_add_epi32(_mm256_set1_epi32((int)s),
                                  _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    b->v = _mm256_blendv_ps(b->v, v, above);
    b->at = _mm256_blendv_epi8(b->at, at, _mm256_castps_si256(above));
}

/* The greatest of the cells' greatest voxels at offsets off, of the
 * first `valid` lanes: the bytes set in a vector, whose greatest is
 * 0xffff less the least of their complements (phminposuw). */
__attribute__((target("avx2,fma"))) static inline __attribute__((always_inline)) int
cells_max8(const vlr_scan *sc, __m256i off, int valid)
{
    int o[8];
    _mm256_storeu_si256((__m256i *)(void *)o, off);
    const uint8_t *c = sc->cm;
    __m128i b = _mm_cvtsi32_si128(c[o[0]]);
    b = _mm_insert_epi8(b, c[o[1]], 1);
    b = _mm_insert_epi8(b, c[o[2]], 2);
    b = _mm_insert_epi8(b, c[o[3]], 3);
    b = _mm_insert_epi8(b, c[o[4]], 4);
    b = _mm_insert_epi8(b, c[o[5]], 5);
    b = _mm_insert_epi8(b, c[o[6]], 6);
    b = _mm_insert_epi8(b, c[o[7]], 7);
    if (valid < 8)
        b = _mm_and_si128(b, _mm_cvtsi64_si128((long long)((1ull << 8 * valid) - 1)));
    __m128i w = _mm_xor_si128(_mm_cvtepu8_epi16(b), _mm_set1_epi16(-1));
    return 0xffff - _mm_extract_epi16(_mm_minpos_epu16(w), 0);
}

/* b's greatest (-inf: none) and its first sample. */
__attribute__((target("avx2,fma"))) static float mip_first(const mip_best *b, long *at)
{
    __m256 m = hmax8(b->v);
    __m256i first = _mm256_blendv_epi8(_mm256_set1_epi32(INT32_MAX), b->at,
                                       _mm256_castps_si256(_mm256_cmp_ps(b->v, m, _CMP_EQ_OQ)));
    *at = _mm256_cvtsi256_si32(least8(first));
    return _mm256_cvtss_f32(m);
}

/* The seed's group, of the first chunk, is evaluated first, from the
 * places its bound was made with (the seed's own eight, evaluated apart
 * before the bounds, took 2.5% longer: the group holding their greatest
 * was evaluated again); the others are evaluated in order
 * into a best of their own, so that which comes first among equals is
 * settled by the samples' order at the end.  The bound T a chunk skips by
 * is the seed's or the chunks' before: made anew after each group
 * evaluated, the branches on it waited for the evaluation (MIP 512^2 9%
 * slower, for fewer groups evaluated); evaluating the chunk's group of
 * the greatest bound first, 20% slower; the groups to evaluate listed
 * first, without a branch, 1-4% slower (more: docs/decisions.md). */
static inline __attribute__((always_inline, target("avx2,fma"))) long
mip_cells(const vlr_scan *sc, long k, long n, long seed, float *fv)
{
    mip_best in_order = {_mm256_set1_ps(-INFINITY), _mm256_set1_epi32(-1)}, first = in_order;
    int T = sc->tvis, gs = seed >= k && seed < k + 8 * MIP_CHUNK ? (int)((seed - k) / 8) : -1;
    float seed_top = -INFINITY;   /* the seed's group's greatest */
    for (long s0 = k; s0 < n; s0 += 8 * MIP_CHUNK) {
        int gmax[MIP_CHUNK], ng = n - s0 < 8 * MIP_CHUNK ? (int)((n - s0 + 7) / 8) : MIP_CHUNK;
        __m256i off[MIP_CHUNK];
        __m256 t[MIP_CHUNK][3];
        for (int g = 0; g < ng; g++) {   /* the groups' greatest cell maxima */
            place8 pl;
            long s = s0 + 8 * g;
            place_samples(sc, s, &pl);
            gmax[g] = cells_max8(sc, pl.off, lanes_left(s, n));
            off[g] = pl.off;
            memcpy(t[g], pl.t, sizeof t[g]);
        }
        if (s0 == k && gs >= 0 && gmax[gs] > T) {
            /* no other sample below its greatest can be the pick, nor one
             * as high after it (one before it is found in order) */
            long at;
            mip_group(sc, off[gs], t[gs], k + 8 * gs, n, &first);
            seed_top = mip_first(&first, &at);
            T = cells_below(sc, float_below(seed_top));
        }
        for (int g = 0; g < ng; g++)
            if (gmax[g] > T && !(s0 == k && g == gs))
                mip_group(sc, off[g], t[g], s0 + 8 * g, n, &in_order);
        /* for the chunks after: both bests lie before them, so a sample
         * of theirs as high cannot be the pick either */
        T = cells_below(sc, fmaxf(_mm256_cvtss_f32(hmax8(in_order.v)), seed_top));
    }
    long at, at1;
    float top = mip_first(&in_order, &at), top1 = mip_first(&first, &at1);
    if (top1 > top || (top1 == top && at1 < at)) {
        top = top1;
        at = at1;
    }
    if (top == -INFINITY)
        return -1;
    *fv = top;
    return at;
}

/* vlr_mip_cells made twice: for AVX2, and where there is AVX-512 for its
 * 32 vector registers, which hold what AVX2's sixteen spill (a third
 * fewer stack accesses; the intrinsics are AVX2's, so the arithmetic is
 * the same): MIP 512^2 one thread 26.1 -> 25.0 ms, two threads 13.7 ->
 * 13.2 ms.  (The same for vlr_dvr8: no faster.) */
__attribute__((target("avx2,fma"))) static long mip_cells_avx2(const vlr_scan *sc, long k, long n,
                                                               long seed, float *fv)
{
    return mip_cells(sc, k, n, seed, fv);
}

__attribute__((target("avx2,fma,avx512f,avx512vl"))) static long
mip_cells_avx512(const vlr_scan *sc, long k, long n, long seed, float *fv)
{
    return mip_cells(sc, k, n, seed, fv);
}

long vlr_mip_cells(const vlr_scan *sc, long k, long n, long seed, float *fv)
{
    return sc->wide ? mip_cells_avx512(sc, k, n, seed, fv) : mip_cells_avx2(sc, k, n, seed, fv);
}

__attribute__((target("avx2,fma"))) unsigned vlr_scan8_out(const vlr_scan *sc, long k, int valid,
                                                           float lo, float hi)
{
    __m256 v = values(sc, k);
    /* a NaN compares false: kept */
    __m256 in = _mm256_and_ps(_mm256_cmp_ps(v, _mm256_set1_ps(lo), _CMP_GT_OQ),
                              _mm256_cmp_ps(v, _mm256_set1_ps(hi), _CMP_LT_OQ));
    return ~(unsigned)_mm256_movemask_ps(in) & ((1u << valid) - 1);
}

/* ---- the inner gradient's voxels ------------------------------------------- */

/* The gradient of a sample in an inner cell (fast.c's GRADIENT: per axis,
 * four rows of the cell's corners, each u (p[s] - p[-s]) + t (p[2s] -
 * p[0]), blended across the other two axes) reads twelve rows of four
 * voxels, x - 1 .. x + 2 of the cell's first voxel: one 32-bit load a
 * lane each, the voxels its bytes 0 .. 3.  Rows 0 .. 7 are y = (r & 3) - 1 at
 * z = r >> 2; rows 8, 9 z = -1 and 10, 11 z = 2, at y = 0, 1: the (y, z)
 * offsets below.  Both widths (vlr_shade4's doubles, vlr_dvr8's floats)
 * take these tables. */
static const signed char grad_row[12][2] = {{-1, 0}, {0, 0}, {1, 0}, {2, 0}, {-1, 1}, {0, 1},
                                            {1, 1},  {2, 1}, {0, -1}, {1, -1}, {0, 2}, {1, 2}};

/* Row ra's byte ba less row rb's byte bb. */
typedef struct gdiff {
    unsigned char ra, ba, rb, bb;
} gdiff;

/* Per axis and row of corners, its two differences (the first weighted
 * by u, the second by t): along x the rows (y, z) = (0, 0), (1, 0),
 * (0, 1), (1, 1) of the cell; along y and z the corners (x, z), (x, y)
 * taken the same way. */
static const gdiff grad_diff[3][4][2] = {
    {{{1, 2, 1, 0}, {1, 3, 1, 1}}, {{2, 2, 2, 0}, {2, 3, 2, 1}},
     {{5, 2, 5, 0}, {5, 3, 5, 1}}, {{6, 2, 6, 0}, {6, 3, 6, 1}}},
    {{{2, 1, 0, 1}, {3, 1, 1, 1}}, {{2, 2, 0, 2}, {3, 2, 1, 2}},
     {{6, 1, 4, 1}, {7, 1, 5, 1}}, {{6, 2, 4, 2}, {7, 2, 5, 2}}},
    {{{5, 1, 8, 1}, {10, 1, 1, 1}}, {{5, 2, 8, 2}, {10, 2, 1, 2}},
     {{6, 1, 9, 1}, {11, 1, 2, 1}}, {{6, 2, 9, 2}, {11, 2, 2, 2}}},
};

/* Per axis, the two axes its rows are blended across: outer, inner. */
static const unsigned char grad_blend[3][2] = {{2, 1}, {2, 0}, {1, 0}};

/* grad[a] from the loaded rows g and the weights u = 1 - t and t, of
 * vector type V, with the width's DIFF (two bytes' difference), ROW and
 * BLEND: the one loop over the tables, unrolled, for both widths. */
#define GRADIENT_OF_ROWS(V, g, u, t, grad, DIFF, ROW, BLEND)                                 \
    do {                                                                                      \
        _Pragma("GCC unroll 3") for (int a_ = 0; a_ < 3; a_++) {                              \
            V r_[4];                                                                          \
            _Pragma("GCC unroll 4") for (int i_ = 0; i_ < 4; i_++) {                          \
                const gdiff *d_ = grad_diff[a_][i_];                                          \
                r_[i_] = ROW(u[a_], DIFF(g[d_[0].ra], d_[0].ba, g[d_[0].rb], d_[0].bb), t[a_], \
                             DIFF(g[d_[1].ra], d_[1].ba, g[d_[1].rb], d_[1].bb));             \
            }                                                                                 \
            int o_ = grad_blend[a_][0], n_ = grad_blend[a_][1];                               \
            grad[a_] = BLEND(u[o_], t[o_], u[n_], t[n_], r_);                                 \
        }                                                                                     \
    } while (0)

/* ---- the float DVR of eight samples --------------------------------------- */

#define DVR8 __attribute__((target("avx2,fma")))

/* The opacity of values v: o's pieces, clamped to [0, 1] (NaN -> 0). */
DVR8 static __m256 opacity8(const vlr_f8 *o, __m256 v)
{
    __m256 kx = _mm256_loadu_ps(o->kx);
    __m256i lo = _mm256_setzero_si256();   /* the last knot at or below v (its piece) */
    for (int i = 1; i < o->nk - 1; i++)
        lo = _mm256_sub_epi32(lo, _mm256_castps_si256(
                                      _mm256_cmp_ps(v, _mm256_set1_ps(o->kx[i]), _CMP_GE_OQ)));
    __m256 x0 = _mm256_permutevar8x32_ps(kx, lo);
    __m256 a = _mm256_permutevar8x32_ps(_mm256_loadu_ps(o->ka), lo);
    __m256 sl = _mm256_permutevar8x32_ps(_mm256_loadu_ps(o->ks), lo);
    __m256 r = _mm256_fmadd_ps(_mm256_sub_ps(v, x0), sl, a);
    r = _mm256_blendv_ps(r, _mm256_set1_ps(o->below),
                         _mm256_cmp_ps(v, _mm256_set1_ps(o->kx[0]), _CMP_LT_OQ));
    r = _mm256_blendv_ps(r, _mm256_set1_ps(o->above),
                         _mm256_cmp_ps(v, _mm256_set1_ps(o->kx[o->nk - 1]), _CMP_GE_OQ));
    /* max and min give their second operand for a NaN: 0 */
    return _mm256_min_ps(_mm256_max_ps(r, _mm256_setzero_ps()), _mm256_set1_ps(1));
}

/* Byte a of each lane of ga less byte c of gc, as floats. */
DVR8 static inline __m256 diff_ps(__m256i ga, int a, __m256i gc, int c)
{
    __m256i m = _mm256_set1_epi32(0xff);
    __m256i x = _mm256_and_si256(_mm256_srli_epi32(ga, 8 * a), m);
    __m256i y = _mm256_and_si256(_mm256_srli_epi32(gc, 8 * c), m);
    return _mm256_cvtepi32_ps(_mm256_sub_epi32(x, y));
}

/* u d1 + t d2 (a row's differences) */
DVR8 static inline __m256 row_ps(__m256 u, __m256 d1, __m256 t, __m256 d2)
{
    return _mm256_fmadd_ps(u, d1, _mm256_mul_ps(t, d2));
}

/* a (b r0 + c r1) + d (b r2 + c r3) */
DVR8 static inline __m256 blend_ps(__m256 a, __m256 d, __m256 b, __m256 c, const __m256 r[4])
{
    __m256 lo = _mm256_fmadd_ps(b, r[0], _mm256_mul_ps(c, r[1]));
    __m256 hi = _mm256_fmadd_ps(b, r[2], _mm256_mul_ps(c, r[3]));
    return _mm256_fmadd_ps(a, lo, _mm256_mul_ps(d, hi));
}

/* The gradient of eight inner samples placed at pl (first voxels off):
 * the rows and differences of grad_row and grad_diff, eight lanes wide,
 * in float.  The cell's own rows are pl's (its values'): a lane whose off
 * is not its own (shade8's lanes of weight 0) mixes the two, finite and
 * left out. */
DVR8 static void gradient8(const vlr_scan *sc, const place8 *pl, __m256i off, __m256 grad[3])
{
    static const int other[8] = {0, 3, 4, 7, 8, 9, 10, 11};   /* not the cell's own: trilinear8's */
    __m256i g[12], h[8];
    int d[8];
    for (int r = 0; r < 8; r++)
        d[r] = grad_row[other[r]][0] * sc->st[1] + grad_row[other[r]][1] * sc->st[2];
    words8(sc->u8 - 1, 1, off, d, 8, h);
    for (int r = 0; r < 8; r++)
        g[other[r]] = h[r];
    g[1] = pl->row[0], g[2] = pl->row[1], g[5] = pl->row[2], g[6] = pl->row[3];
    /* the weights t read where they lie: a copy of them, which the
     * compiler made by halves and read whole (stores not forwarded),
     * took 4% of DVR 512^2 on one thread */
    const __m256 *t = pl->t;
    __m256 u[3];
    for (int a = 0; a < 3; a++)
        u[a] = _mm256_sub_ps(_mm256_set1_ps(1), t[a]);
    GRADIENT_OF_ROWS(__m256, g, u, t, grad, diff_ps, row_ps, blend_ps);
}

/* a . b for one b in every lane (fused) */
DVR8 static inline __m256 dot_ps(const __m256 a[3], const vlr_lanes b[3])
{
    return _mm256_fmadd_ps(a[0], _mm256_loadu_ps(b[0]),
                           _mm256_fmadd_ps(a[1], _mm256_loadu_ps(b[1]),
                                           _mm256_mul_ps(a[2], _mm256_loadu_ps(b[2]))));
}

/* x^e for a whole e >= 0 */
DVR8 static inline __m256 power_ps(__m256 x, int e)
{
    __m256 r = _mm256_set1_ps(1), b = x;
    for (int n = e; n; n >>= 1, b = _mm256_mul_ps(b, b))
        if (n & 1)
            r = _mm256_mul_ps(r, b);
    return r;
}

/* The colours of eight inner samples placed at pl (colour_lean in float),
 * weighted by w (0 in the lanes not wanted) and summed into rgb. */
DVR8 static void shade8(const vlr_f8 *o, const vlr_f8ray *ry, const vlr_scan *sc, const place8 *pl,
                        __m256i off, __m256 w, float rgb[3])
{
    __m256 g[3], N[3], col[3], zero = _mm256_setzero_ps();
    gradient8(sc, pl, off, g);
    for (int i = 0; i < 3; i++) {
        N[i] = dot_ps(g, o->nm[i]);
        col[i] = _mm256_loadu_ps(ry->amb[i]);
    }
    __m256 len2 = _mm256_fmadd_ps(N[0], N[0], _mm256_fmadd_ps(N[1], N[1], _mm256_mul_ps(N[2], N[2])));
    __m256 lit = _mm256_cmp_ps(len2, zero, _CMP_GT_OQ);   /* a zero normal: ambient only */
    if (_mm256_movemask_ps(lit)) {
        /* 1 / sqrt: the estimate and one Newton step, y (3 - x y^2) / 2,
         * good to a few float ulps (a square root and a division: 1% of
         * DVR 512^2 longer; the canonical images the same bytes); the
         * square root and the division where the estimate cannot serve
         * (a length far from 1: a subnormal or infinite estimate) */
        __m256 y = _mm256_rsqrt_ps(len2);
        __m256 s = _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), y),
                                 _mm256_fnmadd_ps(_mm256_mul_ps(len2, y), y, _mm256_set1_ps(3)));
        __m256 far = _mm256_andnot_ps(
            _mm256_and_ps(_mm256_cmp_ps(len2, _mm256_set1_ps(1e-30f), _CMP_GE_OQ),
                          _mm256_cmp_ps(len2, _mm256_set1_ps(1e30f), _CMP_LE_OQ)),
            lit);
        if (_mm256_movemask_ps(far))
            s = _mm256_blendv_ps(s, _mm256_div_ps(_mm256_set1_ps(1), _mm256_sqrt_ps(len2)), far);
        for (int i = 0; i < 3; i++)
            N[i] = _mm256_and_ps(_mm256_mul_ps(N[i], s), lit);
        for (int l = 0; l < o->n_lights; l++) {
            __m256 nl = dot_ps(N, o->L[l]), nh = dot_ps(N, ry->H[l]);
            if (o->flip) {   /* N turned round where it faces away from the light */
                __m256 sign = _mm256_and_ps(_mm256_cmp_ps(nl, zero, _CMP_LT_OQ), _mm256_set1_ps(-0.0f));
                nl = _mm256_xor_ps(nl, sign);
                nh = _mm256_xor_ps(nh, sign);
            }
            __m256 diff = _mm256_mul_ps(_mm256_loadu_ps(o->kd), _mm256_max_ps(nl, zero));
            /* a zero normal's lane (N 0 there) gets no specular term:
             * 0^0 would give one */
            __m256 spec = _mm256_and_ps(
                _mm256_mul_ps(_mm256_loadu_ps(o->ksp), power_ps(_mm256_max_ps(nh, zero), o->ne)),
                lit);
            for (int i = 0; i < 3; i++) {
                __m256 lit_col = _mm256_fmadd_ps(diff, _mm256_loadu_ps(o->c[i]), spec);
                col[i] = _mm256_fmadd_ps(_mm256_loadu_ps(o->rgb[l][i]), lit_col, col[i]);
            }
        }
    }
    for (int i = 0; i < 3; i++) {
        __m256 c = _mm256_min_ps(_mm256_max_ps(col[i], zero), _mm256_set1_ps(1));
        __m256 x = _mm256_mul_ps(c, w);
        __m128 h = _mm_add_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
        h = _mm_add_ps(h, _mm_movehl_ps(h, h));
        h = _mm_add_ss(h, _mm_movehdup_ps(h));
        rgb[i] += _mm_cvtss_f32(h);
    }
}

DVR8 int vlr_dvr8(const vlr_f8 *o, const vlr_f8ray *ry, const vlr_scan *sc, long k, int valid,
                  float rgb[3], float *acc, float kk[8], unsigned *edge)
{
    place8 pl;
    /* (the values made out of line, as was faster when gathers read
     * them: DVR 512^2 on two threads 1-2% slower) */
    __m256 v = values_placed(sc, k, &pl, 1), op = opacity8(o, v);
    __m256 live = live8(valid);
    unsigned vis = (unsigned)_mm256_movemask_ps(
        _mm256_and_ps(_mm256_cmp_ps(op, _mm256_setzero_ps(), _CMP_GT_OQ), live));
    *edge = 0;
    if (!vis)
        return 0;
    __m256 one = _mm256_set1_ps(1), alpha = _mm256_and_ps(op, live);   /* 0 where not visible */
    if (o->expo != 1) {   /* 1 - (1 - o)^expo, lane by lane where o > 0 */
        float al[8];
        _mm256_storeu_ps(al, alpha);
        for (unsigned u = vis; u; u &= u - 1)
            al[__builtin_ctz(u)] = 1 - powf(1 - al[__builtin_ctz(u)], o->expo);
        alpha = _mm256_loadu_ps(al);
    }
    /* front to back: the transmittance before lane j is T0 times the
     * product of (1 - alpha) over the lanes before it (a prefix product
     * in three steps), and lane j's weight is that times its alpha */
    __m256 q = _mm256_sub_ps(one, alpha);
    for (int sh = 1; sh <= 4; sh *= 2)
        q = _mm256_mul_ps(q, up(q, sh, 1));
    __m256 t0 = _mm256_set1_ps(1 - *acc);
    __m256 after = _mm256_mul_ps(t0, q), before = _mm256_mul_ps(t0, up(q, 1, 1));
    /* the first lane after which the ray is opaque ends it */
    unsigned full = (unsigned)_mm256_movemask_ps(
        _mm256_cmp_ps(after, _mm256_set1_ps(1 - VLR_OPAQUE), _CMP_LE_OQ));
    int opaque = full != 0, last = opaque ? __builtin_ctz(full) : 7;
    vis &= (2u << last) - 1;
    __m256 w = _mm256_mul_ps(before, alpha);
    float tl[8];
    _mm256_storeu_ps(tl, after);
    *acc = 1 - tl[last];
    if (!ry)
        return opaque;
    /* inner cells: lo <= i <= hi on every axis */
    __m256i in = _mm256_set1_epi32(-1);
    for (int ax = 0; ax < 3; ax++) {
        in = _mm256_andnot_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(o->lo[ax]), pl.i[ax]), in);
        in = _mm256_andnot_si256(_mm256_cmpgt_epi32(pl.i[ax], _mm256_set1_epi32(o->hi[ax])), in);
    }
    unsigned inner = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(in)) & vis;
    *edge = vis & ~inner;
    if (*edge)
        _mm256_storeu_ps(kk, w);
    if (inner) {
        /* lanes not shaded read at an inner cell's place (the volume has
         * one: a lane is inner), their weight 0 */
        __m256i on = _mm256_and_si256(in, _mm256_castps_si256(live8(last + 1)));
        __m256i off = _mm256_blendv_epi8(_mm256_set1_epi32(o->safe), pl.off, on);
        shade8(o, ry, sc, &pl, off, _mm256_and_ps(w, _mm256_castsi256_ps(on)), rgb);
    }
    return opaque;
}

/* ---- the walk to a ray's first cell that is not clear ---------------------- */

/* (Tried: the four cells' bits made into one mask, one branch a step: no
 * faster.) */
__attribute__((target("avx2,fma"))) long vlr_walk_clear(const vlr_fast *fa, const fray *fr, long k)
{
    const vlp_fast *f = fa->pf;
    __m256d xs[3], xd[3], cm[3], zero = _mm256_setzero_pd();
    for (int a = 0; a < 3; a++) {
        xs[a] = _mm256_set1_pd(fr->xs[a]);
        xd[a] = _mm256_set1_pd(fr->xd[a]);
        cm[a] = _mm256_set1_pd(fa->cmaxd[a]);
    }
    __m128i dx = _mm_set1_epi32(f->cdim[0]), dy = _mm_set1_epi32(f->cdim[1]);
    for (; k < fr->n; k += 4) {
        /* (double)k + j is k + j exactly (k < 2^53) */
        __m256d kk = _mm256_add_pd(_mm256_set1_pd((double)k), _mm256_setr_pd(0, 1, 2, 3));
        __m128i c[3];
        for (int a = 0; a < 3; a++) {
            /* place(): xs + k xd (a multiply, then an add: this file is
             * not contracted), at least 0 (NaN -> 0), its cell at most
             * the last (which lies below n - 1, place()'s upper clamp) */
            __m256d x = _mm256_add_pd(xs[a], _mm256_mul_pd(kk, xd[a]));
            c[a] = _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(x, zero), cm[a]));
        }
        __m128i cell = _mm_add_epi32(
            _mm_mullo_epi32(_mm_add_epi32(_mm_mullo_epi32(c[2], dy), c[1]), dx), c[0]);
        int cl[4];
        _mm_storeu_si128((__m128i *)(void *)cl, cell);
        for (int j = 0; j < 4; j++)
            if (!vlp_cell_clear(f, (size_t)cl[j]))
                return k + j < fr->n ? k + j : fr->n;
    }
    return fr->n;
}

/* ---- four rays' ways through a lone object ------------------------------------ */

#define WAY4 __attribute__((target("avx2,fma")))

/* clip.c's slab on one axis for four origins o: [*a, *b] narrowed to
 * where o + t d lies in [lo, hi] (inv = 1 / d), *live cleared where the
 * ray misses (d = 0, o outside: o is finite) */
WAY4 static void slab4(__m256d o, double d, double inv, double lo, double hi, __m256d *a,
                       __m256d *b, __m256d *live)
{
    if (d == 0) {
        *live = _mm256_and_pd(*live, _mm256_and_pd(_mm256_cmp_pd(o, _mm256_set1_pd(lo), _CMP_GE_OQ),
                                                   _mm256_cmp_pd(o, _mm256_set1_pd(hi), _CMP_LE_OQ)));
        return;
    }
    __m256d vi = _mm256_set1_pd(inv);
    __m256d ta = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(lo), o), vi);
    __m256d tb = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(hi), o), vi);
    __m256d sw = _mm256_cmp_pd(ta, tb, _CMP_GT_OQ);
    __m256d t0 = _mm256_blendv_pd(ta, tb, sw), t1 = _mm256_blendv_pd(tb, ta, sw);
    *a = _mm256_blendv_pd(*a, t0, _mm256_cmp_pd(t0, *a, _CMP_GT_OQ));
    *b = _mm256_blendv_pd(*b, t1, _mm256_cmp_pd(t1, *b, _CMP_LT_OQ));
}

/* ((m0 p0 + m1 p1) + m2 p2) + m3: vl_mat_point's and to_voxels' order */
WAY4 static __m256d affine4(const double m[4], const __m256d p[3])
{
    __m256d x = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(m[0]), p[0]),
                              _mm256_mul_pd(_mm256_set1_pd(m[1]), p[1]));
    x = _mm256_add_pd(x, _mm256_mul_pd(_mm256_set1_pd(m[2]), p[2]));
    return _mm256_add_pd(x, _mm256_set1_pd(m[3]));
}

WAY4 unsigned vlr_camera_ray4(const vlr_cam *cam, const double px[4], const double py[4],
                              vlr_ray r[4])
{
    __m256d half = _mm256_set1_pd(0.5), sign = _mm256_set1_pd(-0.0);
    __m256d A = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_div_pd(_mm256_loadu_pd(px), _mm256_set1_pd(cam->w)), half),
        _mm256_set1_pd(cam->ww));
    __m256d B = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_div_pd(_mm256_loadu_pd(py), _mm256_set1_pd(cam->h)), half),
        _mm256_set1_pd(cam->wh));
    __m256d nB = _mm256_xor_pd(B, sign), P[3], dot, ok = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    /* the window point centre + a r - b u, and the start before the
     * objects' sphere along d */
    for (int i = 0; i < 3; i++) {
        P[i] = _mm256_add_pd(_mm256_set1_pd(cam->centre[i]), _mm256_mul_pd(_mm256_set1_pd(cam->r[i]), A));
        P[i] = _mm256_add_pd(P[i], _mm256_mul_pd(_mm256_set1_pd(cam->u[i]), nB));
    }
    dot = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(cam->sc[0]), P[0]), _mm256_set1_pd(cam->d[0]));
    for (int i = 1; i < 3; i++)
        dot = _mm256_add_pd(dot, _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(cam->sc[i]), P[i]),
                                               _mm256_set1_pd(cam->d[i])));
    __m256d t = _mm256_sub_pd(_mm256_sub_pd(dot, _mm256_set1_pd(cam->sr)),
                              _mm256_set1_pd(cam->lead));
    double o[3][4];
    for (int i = 0; i < 3; i++) {
        __m256d x = _mm256_add_pd(P[i], _mm256_mul_pd(_mm256_set1_pd(cam->d[i]), t));
        ok = _mm256_and_pd(ok, _mm256_cmp_pd(_mm256_andnot_pd(sign, x), _mm256_set1_pd(INFINITY), _CMP_LT_OQ));
        _mm256_storeu_pd(o[i], x);
    }
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 3; i++) {
            r[j].o[i] = o[i][j];
            r[j].d[i] = cam->d[i];
        }
        r[j].tmax = INFINITY;
    }
    return ~(unsigned)_mm256_movemask_pd(ok) & 15;
}

/* fast.c's vmap_uv for one grid axis: (x - r xm - origin) / h, in its
 * order (the view's rays' first samples x, xm their x[m]) */
WAY4 static __m256d grid4(__m256d x, double r, __m256d xm, double origin, double inv_h)
{
    __m256d u = _mm256_sub_pd(x, _mm256_mul_pd(_mm256_set1_pd(r), xm));
    return _mm256_mul_pd(_mm256_sub_pd(u, _mm256_set1_pd(origin)), _mm256_set1_pd(inv_h));
}

/* clip.c's clip_dir, fast.c's fray_init and fray_narrow, four lanes at a
 * time (the direction, the view's, is every lane's) */
WAY4 unsigned vlr_solo_way4(const vlr_obj *ob, const vlr_ray r[4], vlr_sray s[4])
{
    const vls_object *o = ob->o;
    const vlr_dir *v = &ob->view;
    const vlr_fast *fa = ob->fast;
    const vlr_vmap *vm = fa->vmap;
    __m256d zero = _mm256_setzero_pd(), inf = _mm256_set1_pd(INFINITY), sign = _mm256_set1_pd(-0.0);
    __m256d O[3], OO[3], P[3], X[3], all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), live = all;
    for (int i = 0; i < 3; i++) {
        O[i] = _mm256_setr_pd(r[0].o[i], r[1].o[i], r[2].o[i], r[3].o[i]);
        live = _mm256_and_pd(live, _mm256_cmp_pd(_mm256_andnot_pd(sign, O[i]), inf, _CMP_LT_OQ));
    }
    __m256d rest = _mm256_xor_pd(live, all);
    /* the world box, then the region in object space */
    __m256d tmax = _mm256_setr_pd(r[0].tmax, r[1].tmax, r[2].tmax, r[3].tmax), a = zero, b = tmax;
    for (int k = 0; k < 3; k++)
        slab4(O[k], v->d[k], v->dinv[k], o->lo[k], o->hi[k], &a, &b, &live);
    live = _mm256_and_pd(live, _mm256_cmp_pd(a, b, _CMP_LT_OQ));
    for (int i = 0; i < 3; i++)
        OO[i] = affine4(o->inv.m[i], O);
    a = zero;
    b = tmax;
    for (int k = 0; k < 3; k++)
        slab4(OO[k], v->od[k], v->inv[k], o->dlo[k], o->dhi[k], &a, &b, &live);
    live = _mm256_and_pd(live, _mm256_and_pd(_mm256_cmp_pd(a, b, _CMP_LT_OQ),
                                             _mm256_cmp_pd(_mm256_andnot_pd(sign, b), inf, _CMP_LT_OQ)));
    /* the count of samples: the guess m (ceil, clamped to [0, 1e15]) is
     * it when t0 + (m - 1/2) s < t1 (or m = 0) and not t0 + (m + 1/2) s <
     * t1; else the lane is left to fray_init's loops */
    __m256d st = _mm256_set1_pd(ob->step), half = _mm256_set1_pd(0.5);
    __m256d m = _mm256_round_pd(
        _mm256_sub_pd(_mm256_mul_pd(_mm256_sub_pd(b, a), _mm256_set1_pd(fa->inv_step)), half),
        _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
    __m256d some = _mm256_cmp_pd(m, zero, _CMP_GT_OQ);
    m = _mm256_and_pd(_mm256_min_pd(m, _mm256_set1_pd(1e15)), some);
    __m256d lo_ok = _mm256_or_pd(
        _mm256_cmp_pd(m, zero, _CMP_EQ_OQ),
        _mm256_cmp_pd(_mm256_add_pd(a, _mm256_mul_pd(_mm256_sub_pd(m, half), st)), b, _CMP_LT_OQ));
    __m256d hi_ok =
        _mm256_cmp_pd(_mm256_add_pd(a, _mm256_mul_pd(_mm256_add_pd(m, half), st)), b, _CMP_NLT_UQ);
    rest = _mm256_or_pd(rest, _mm256_andnot_pd(_mm256_and_pd(lo_ok, hi_ok), live));
    live = _mm256_and_pd(live, some);
    /* the first sample's place in voxels */
    __m256d ts = _mm256_add_pd(a, _mm256_set1_pd(0.5 * ob->step));
    for (int i = 0; i < 3; i++)
        P[i] = _mm256_add_pd(O[i], _mm256_mul_pd(_mm256_set1_pd(v->d[i]), ts));
    for (int i = 0; i < 3; i++)
        X[i] = affine4(fa->w2v[i], P);
    /* the map's (u, v): a lane that is not a number keeps all its samples */
    __m256d U = zero, V = zero, placed = zero;
    if (vm) {
        U = grid4(X[vm->a], vm->ra, X[vm->m], vm->u0, vm->inv_h);
        V = grid4(X[vm->b], vm->rb, X[vm->m], vm->v0, vm->inv_h);
        placed = _mm256_cmp_pd(U, V, _CMP_ORD_Q);
        __m256d on = _mm256_and_pd(
            _mm256_and_pd(_mm256_cmp_pd(U, zero, _CMP_GE_OQ), _mm256_cmp_pd(U, _mm256_set1_pd(vm->gu), _CMP_LT_OQ)),
            _mm256_and_pd(_mm256_cmp_pd(V, zero, _CMP_GE_OQ), _mm256_cmp_pd(V, _mm256_set1_pd(vm->gv), _CMP_LT_OQ)));
        live = _mm256_andnot_pd(_mm256_andnot_pd(on, placed), live);   /* placed off the grid: no unit */
    }
    double t0[4], n[4], x[3][4], u[4], w[4];
    _mm256_storeu_pd(t0, a);
    _mm256_storeu_pd(n, m);
    _mm256_storeu_pd(u, U);
    _mm256_storeu_pd(w, V);
    for (int i = 0; i < 3; i++)
        _mm256_storeu_pd(x[i], X[i]);
    unsigned out = (unsigned)_mm256_movemask_pd(rest), in = (unsigned)_mm256_movemask_pd(live);
    unsigned map = (unsigned)_mm256_movemask_pd(placed);
    for (int j = 0; j < 4; j++) {
        vlr_sray *q = &s[j];
        fray *fr = &q->fr;
        q->live = 0;
        if (out >> j & 1 || !(in >> j & 1))
            continue;
        q->t0 = t0[j];
        for (int i = 0; i < 3; i++) {
            fr->xs[i] = x[i][j];
            fr->xd[i] = fa->view_xd[i];
            fr->inv[i] = fa->view_inv[i];
        }
        fr->n = (long)n[j];
        q->k = 0;
        q->live = !(map >> j & 1) || vlr_vmap_narrow(vm, vlr_vmap_index(vm, u[j], w[j]), fr, &q->k);
    }
    return out & 15;
}

/* ---- the lean shading of four samples ---------------------------------------- */

#if VLR_SHADE4

#define SHADE4 __attribute__((target("avx2")))

/* (double)(byte a - byte c) of each lane: fast.c's DIFF_U8. */
SHADE4 static inline __m256d diff_pd(__m128i ga, int a, __m128i gc, int c)
{
    __m128i m = _mm_set1_epi32(0xff);
    __m128i x = _mm_and_si128(_mm_srli_epi32(ga, 8 * a), m);
    __m128i y = _mm_and_si128(_mm_srli_epi32(gc, 8 * c), m);
    return _mm256_cvtepi32_pd(_mm_sub_epi32(x, y));
}

/* u d1 + t d2: fast.c's ROW. */
SHADE4 static inline __m256d row_pd(__m256d u, __m256d d1, __m256d t, __m256d d2)
{
    return _mm256_add_pd(_mm256_mul_pd(u, d1), _mm256_mul_pd(t, d2));
}

/* a (b r0 + c r1) + d (b r2 + c r3): how fast.c's GRADIENT combines rows. */
SHADE4 static inline __m256d blend_rows(__m256d a, __m256d d, __m256d b, __m256d c,
                                        const __m256d r[4])
{
    __m256d lo = _mm256_add_pd(_mm256_mul_pd(b, r[0]), _mm256_mul_pd(c, r[1]));
    __m256d hi = _mm256_add_pd(_mm256_mul_pd(b, r[2]), _mm256_mul_pd(c, r[3]));
    return _mm256_add_pd(_mm256_mul_pd(a, lo), _mm256_mul_pd(d, hi));
}

/* a0 b0 + a1 b1 + a2 b2 in vl_v3_dot's order, lane by lane */
SHADE4 static inline __m256d dot_vv(const __m256d a[3], const __m256d b[3])
{
    __m256d s = _mm256_add_pd(_mm256_mul_pd(a[0], b[0]), _mm256_mul_pd(a[1], b[1]));
    return _mm256_add_pd(s, _mm256_mul_pd(a[2], b[2]));
}

/* The same with one vector b for every lane. */
SHADE4 static inline __m256d dot_pd(const __m256d a[3], const double b[3])
{
    const __m256d bb[3] = {_mm256_set1_pd(b[0]), _mm256_set1_pd(b[1]), _mm256_set1_pd(b[2])};
    return dot_vv(a, bb);
}

/* The gradient of four inner samples: fast.c's GRADIENT, from the rows
 * and differences of grad_row and grad_diff, in its operations' order. */
SHADE4 static void gradient4(const vlp_fast *f, __m128i off, const __m256d t[3], __m256d grad[3])
{
    int sy = (int)f->st[1], sz = (int)f->st[2], d[12];   /* along x: 1 */
    __m128i g[12];
    for (int r = 0; r < 12; r++)
        d[r] = grad_row[r][0] * sy + grad_row[r][1] * sz;
    words4(f->u8 - 1, off, d, 12, g);
    __m256d u[3];
    for (int a = 0; a < 3; a++)
        u[a] = _mm256_sub_pd(_mm256_set1_pd(1), t[a]);
    GRADIENT_OF_ROWS(__m256d, g, u, t, grad, diff_pd, row_pd, blend_rows);
}

/* x^e for a whole e: vlr_power's repeated squaring. */
SHADE4 static inline __m256d power_pd(__m256d x, int e)
{
    __m256d r = _mm256_set1_pd(1), b = x;
    for (int n = e; n; n >>= 1, b = _mm256_mul_pd(b, b))
        if (n & 1)
            r = _mm256_mul_pd(r, b);
    return r;
}

/* vlr_clamp01 of each lane, as floats: v > 0 ? (v < 1 ? v : 1) : 0. */
SHADE4 static inline __m128 clamp01_ps(__m256d v)
{
    __m256d one = _mm256_set1_pd(1);
    __m256d c = _mm256_blendv_pd(one, v, _mm256_cmp_pd(v, one, _CMP_LT_OQ));
    return _mm256_cvtpd_ps(_mm256_and_pd(c, _mm256_cmp_pd(v, _mm256_setzero_pd(), _CMP_GT_OQ)));
}

SHADE4 void vlr_shade4(const vlr_ctx *c, const vlr_obj *ob, const double amb[3], const double *H,
                       const vlr_batch *b, float col[4][3])
{
    const vlr_fast *fa = ob->fast;
    const double *fv = fa->f;
    double kd = fv[5], ks = fv[6];
    int ne = fv[7] > 0 ? (int)fv[7] : 0, flip = (ob->toggles & VL_FLIPNORMALS) != 0;
    int k[4];
    for (int j = 0; j < 4; j++)
        k[j] = j < b->n ? j : 0;   /* lanes past n repeat the first sample */
    __m256d tv[3], g[3], N[3], o[3];
    for (int a = 0; a < 3; a++)
        tv[a] = _mm256_setr_pd(b->t[k[0]][a], b->t[k[1]][a], b->t[k[2]][a], b->t[k[3]][a]);
    /* the offsets set as lanes, not stored and loaded as one vector: that
     * load would wait for the four stores (no store forwarding) */
    gradient4(fa->pf, _mm_setr_epi32(b->off[k[0]], b->off[k[1]], b->off[k[2]], b->off[k[3]]), tv, g);
    for (int i = 0; i < 3; i++) {
        N[i] = dot_pd(g, fa->nm[i]);   /* normal_at's nm g (a product's order changes no bit) */
        o[i] = _mm256_set1_pd(amb[i]);
    }
    __m256d len = _mm256_sqrt_pd(dot_vv(N, N));
    /* len > 0 and finite (len is >= 0 or NaN) */
    __m256d lit = _mm256_and_pd(_mm256_cmp_pd(len, _mm256_setzero_pd(), _CMP_GT_OQ),
                                _mm256_cmp_pd(len, _mm256_set1_pd(INFINITY), _CMP_LT_OQ));
    if (_mm256_movemask_pd(lit)) {
        __m256d s = _mm256_div_pd(_mm256_set1_pd(1), len), zero = _mm256_setzero_pd();
        for (int i = 0; i < 3; i++)
            N[i] = _mm256_mul_pd(N[i], s);
        for (int l = 0; l < c->n_lights; l++) {
            const vlr_light *lt = &c->lights[l];
            __m256d nl = dot_pd(N, lt->l), nh = dot_pd(N, H + 3 * l);
            if (flip) {
                __m256d f = _mm256_blendv_pd(_mm256_set1_pd(1), _mm256_set1_pd(-1),
                                             _mm256_cmp_pd(nl, zero, _CMP_LT_OQ));
                nl = _mm256_mul_pd(nl, f);
                nh = _mm256_mul_pd(f, nh);
            }
            __m256d diff = _mm256_and_pd(_mm256_mul_pd(_mm256_set1_pd(kd), nl),
                                         _mm256_cmp_pd(nl, zero, _CMP_GT_OQ));
            __m256d spec = zero;
            if (ks != 0)
                spec = _mm256_mul_pd(_mm256_set1_pd(ks),
                                     power_pd(_mm256_and_pd(nh, _mm256_cmp_pd(nh, zero, _CMP_GT_OQ)), ne));
            /* vlr_phong's 0: neither term; then o is left as it is */
            __m256d on = _mm256_and_pd(lit, _mm256_or_pd(_mm256_cmp_pd(diff, zero, _CMP_NEQ_UQ),
                                                         _mm256_cmp_pd(spec, zero, _CMP_NEQ_UQ)));
            for (int i = 0; i < 3; i++) {
                __m256d add = _mm256_mul_pd(_mm256_set1_pd((double)lt->rgb[i]),
                                            _mm256_add_pd(_mm256_mul_pd(diff, _mm256_set1_pd(fv[1 + i])), spec));
                o[i] = _mm256_blendv_pd(o[i], _mm256_add_pd(o[i], add), on);
            }
        }
    }
    float out[3][4];
    for (int i = 0; i < 3; i++)
        _mm_storeu_ps(out[i], clamp01_ps(o[i]));
    for (int j = 0; j < b->n; j++)
        for (int i = 0; i < 3; i++)
            col[j][i] = out[i][j];
}

#endif

#else

int vlr_simd_ok(void) { return 0; }
int vlr_avx512_ok(void) { return 0; }
unsigned vlr_scan8_min(const vlr_scan *sc, long k, int valid, float min, float delta)
{
    (void)sc, (void)k, (void)valid, (void)min, (void)delta;
    return 0xff;
}
unsigned vlr_scan8_out(const vlr_scan *sc, long k, int valid, float lo, float hi)
{
    (void)sc, (void)k, (void)lo, (void)hi;
    return (1u << valid) - 1;
}
int vlr_scan_max(const vlr_scan *sc, long k, int valid, float above, float *vmax)
{
    (void)sc, (void)k, (void)valid, (void)above, (void)vmax;
    return -1;   /* not called: vlr_simd_ok() is 0 */
}
long vlr_mip_cells(const vlr_scan *sc, long k, long n, long seed, float *fv)
{
    (void)sc, (void)k, (void)n, (void)seed, (void)fv;
    return -1;   /* not called: vlr_simd_ok() is 0 */
}
long vlr_walk_clear(const vlr_fast *fa, const fray *fr, long k)
{
    (void)fa, (void)fr, (void)k;
    return 0;   /* not called: vlr_simd_ok() is 0 */
}
unsigned vlr_solo_way4(const vlr_obj *ob, const vlr_ray r[4], vlr_sray s[4])
{
    (void)ob, (void)r, (void)s;
    return 15;   /* every lane left to vlr_solo_way */
}
unsigned vlr_camera_ray4(const vlr_cam *cam, const double px[4], const double py[4], vlr_ray r[4])
{
    (void)cam, (void)px, (void)py, (void)r;
    return 15;   /* every lane left to vlr_camera_ray */
}
int vlr_dvr8(const vlr_f8 *o, const vlr_f8ray *ry, const vlr_scan *sc, long k, int valid,
             float rgb[3], float *acc, float kk[8], unsigned *edge)
{
    (void)o, (void)ry, (void)sc, (void)k, (void)valid, (void)rgb, (void)acc, (void)kk, (void)edge;
    return 0;   /* not called: vlr_simd_ok() is 0 */
}

#endif
