/*
 * fast_simd.c - the AVX2 scan of the fast path's MIP (fast.h): eight
 * consecutive samples of a ray placed, reconstructed trilinearly and
 * tested at once, in float.
 *
 * The voxels are gathered with 32-bit loads at each corner's offset: for
 * uint8 data one load holds a corner and its neighbour along x (the next
 * byte), so four loads serve the eight corners (the copy ends with
 * VLP_FAST_PAD spare bytes, so a load at the last voxel stays inside).
 * Compiled for AVX2 through function attributes; fast.c calls these only
 * when vlr_simd_ok() says the processor has it.
 */
#include <math.h>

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

/* The values (as stored, trilinear) at eight points p (voxel
 * coordinates), clamped to the voxels as the scalar reconstruction does. */
__attribute__((target("avx2,fma"))) static __m256 trilinear8(const vlr_scan *sc, const __m256 p[3])
{
    __m256i off = _mm256_setzero_si256();
    __m256 t[3];
    for (int a = 0; a < 3; a++) {
        __m256 x = _mm256_min_ps(p[a], _mm256_set1_ps(sc->hi[a]));
        x = _mm256_max_ps(x, _mm256_setzero_ps());
        __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(x), _mm256_set1_epi32(sc->cmax[a]));
        t[a] = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
        off = _mm256_add_epi32(off, _mm256_mullo_epi32(i, _mm256_set1_epi32(sc->st[a])));
    }
    __m256i dy = _mm256_set1_epi32(sc->dn[1]), dz = _mm256_set1_epi32(sc->dn[2]);
    __m256i o10 = _mm256_add_epi32(off, dy), o01 = _mm256_add_epi32(off, dz);
    __m256i o11 = _mm256_add_epi32(o10, dz);
    __m256 c000, c100, c010, c110, c001, c101, c011, c111;
    if (sc->u8) {
        const int *b = (const int *)(const void *)sc->u8;
        __m256i m = _mm256_set1_epi32(0xff);
        __m128i sh = _mm_cvtsi32_si128(8 * sc->dn[0]);
        __m256i g00 = _mm256_i32gather_epi32(b, off, 1), g10 = _mm256_i32gather_epi32(b, o10, 1);
        __m256i g01 = _mm256_i32gather_epi32(b, o01, 1), g11 = _mm256_i32gather_epi32(b, o11, 1);
        c000 = _mm256_cvtepi32_ps(_mm256_and_si256(g00, m));
        c100 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(g00, sh), m));
        c010 = _mm256_cvtepi32_ps(_mm256_and_si256(g10, m));
        c110 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(g10, sh), m));
        c001 = _mm256_cvtepi32_ps(_mm256_and_si256(g01, m));
        c101 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(g01, sh), m));
        c011 = _mm256_cvtepi32_ps(_mm256_and_si256(g11, m));
        c111 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(g11, sh), m));
    } else {
        const float *b = sc->f32;
        __m256i dx = _mm256_set1_epi32(sc->dn[0]);
        c000 = _mm256_i32gather_ps(b, off, 4);
        c100 = _mm256_i32gather_ps(b, _mm256_add_epi32(off, dx), 4);
        c010 = _mm256_i32gather_ps(b, o10, 4);
        c110 = _mm256_i32gather_ps(b, _mm256_add_epi32(o10, dx), 4);
        c001 = _mm256_i32gather_ps(b, o01, 4);
        c101 = _mm256_i32gather_ps(b, _mm256_add_epi32(o01, dx), 4);
        c011 = _mm256_i32gather_ps(b, o11, 4);
        c111 = _mm256_i32gather_ps(b, _mm256_add_epi32(o11, dx), 4);
    }
    __m256 c00 = _mm256_fmadd_ps(_mm256_sub_ps(c100, c000), t[0], c000);
    __m256 c10 = _mm256_fmadd_ps(_mm256_sub_ps(c110, c010), t[0], c010);
    __m256 c01 = _mm256_fmadd_ps(_mm256_sub_ps(c101, c001), t[0], c001);
    __m256 c11 = _mm256_fmadd_ps(_mm256_sub_ps(c111, c011), t[0], c011);
    __m256 c0 = _mm256_fmadd_ps(_mm256_sub_ps(c10, c00), t[1], c00);
    __m256 c1 = _mm256_fmadd_ps(_mm256_sub_ps(c11, c01), t[1], c01);
    return _mm256_fmadd_ps(_mm256_sub_ps(c1, c0), t[2], c0);
}

/* x moved up s lanes (lane i gets lane i - s), -inf in the first s. */
__attribute__((target("avx2,fma"))) static __m256 up(__m256 x, int s)
{
    __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), n = _mm256_set1_epi32(s);
    __m256 moved = _mm256_permutevar8x32_ps(
        x, _mm256_max_epi32(_mm256_sub_epi32(lane, n), _mm256_setzero_si256()));
    return _mm256_blendv_ps(moved, _mm256_set1_ps(-INFINITY),
                            _mm256_castsi256_ps(_mm256_cmpgt_epi32(n, lane)));
}

/* The values of samples k .. k + 7. */
__attribute__((target("avx2,fma"))) static __m256 values(const vlr_scan *sc, long k)
{
    __m256 kv = _mm256_add_ps(_mm256_set1_ps((float)k), _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7));
    __m256 p[3];
    for (int a = 0; a < 3; a++)
        p[a] = _mm256_fmadd_ps(kv, _mm256_set1_ps(sc->xd[a]), _mm256_set1_ps(sc->xs[a]));
    return _mm256_fmadd_ps(trilinear8(sc, p), _mm256_set1_ps(sc->vb), _mm256_set1_ps(sc->va));
}

__attribute__((target("avx2,fma"))) unsigned vlr_scan8_min(const vlr_scan *sc, long k, int valid,
                                                           float min, float delta)
{
    __m256 v = values(sc, k), ninf = _mm256_set1_ps(-INFINITY);
    /* a NaN value gives opacity 0, never picked: as -inf it is dropped;
     * lanes past the ray's end are no samples */
    v = _mm256_blendv_ps(v, ninf, _mm256_cmp_ps(v, v, _CMP_UNORD_Q));
    __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(valid), lane);
    v = _mm256_blendv_ps(ninf, v, _mm256_castsi256_ps(live));
    /* a lane below another by more than the two values' errors (2 delta)
     * has an opacity no greater; where the opacity rises, less, so it is
     * not the pick: m the greatest of the eight.  Where it may be flat, an
     * earlier lane of a lower value may have the same opacity and be the
     * pick (the first of equals): m the greatest of the lanes before each
     * (the eight moved up a lane, then running maxima over 1, 2, 4). */
    __m256 m;
    if (sc->rises) {
        m = _mm256_max_ps(v, _mm256_permute2f128_ps(v, v, 1));
        m = _mm256_max_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
        m = _mm256_max_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
    } else {
        m = up(v, 1);
        for (int s = 1; s <= 4; s *= 2)
            m = _mm256_max_ps(m, up(m, s));
    }
    __m256 thr = _mm256_max_ps(_mm256_sub_ps(m, _mm256_set1_ps(2 * delta)), _mm256_set1_ps(min));
    return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(v, thr, _CMP_GE_OQ));
}

#else

int vlr_simd_ok(void) { return 0; }
unsigned vlr_scan8_min(const vlr_scan *sc, long k, int valid, float min, float delta)
{
    (void)sc, (void)k, (void)valid, (void)min, (void)delta;
    return 0xff;
}

#endif
