/*
 * test_perf_fast.c - the renderer's fast path (model/fast.c, render/fast.c)
 * gives the image the general evaluator gives.  Each scene is rendered
 * four times: as it is (fast path with its AVX2 scans where the
 * processor has them), with VL_NOFAST=simd (the fast path's scalar
 * loops) and with VL_NOFAST=1 (the general evaluator), and the images
 * must agree within 1/255 in every channel of every pixel; the scalar
 * loops' image, and the image without the view map (VL_NOFAST=map), must
 * be the fast one's bytes (so must the image of a lone object's primary
 * rays sent through the streams, VL_NOFAST=solo: test_solo), but for the
 * float paths (DVR eight samples at
 * once, MIP picks), which must be seen to run where they serve and whose
 * images must be within 1/255 of the scalar loops' (a float image within
 * 1e-5).  The scenes cover DVR with and without
 * normals, lit and unlit, point and directional lights, vlFlipNormal,
 * constant colours under directional lights (shaded four samples at once
 * with AVX2, which must be seen to happen where the processor has it, as
 * must the AVX2 scan of trilinear DVR samples for transparent values),
 * MIP with non-decreasing and other
 * transfer functions, ramps and lookup tables, nearest and trilinear
 * filters, uint8 and float data, normalisation, a step size other than
 * the opacity's, a second channel, a vlBoundary crop, rotated, scaled,
 * mirrored and perspective views, super-sampling, a ray meeting two
 * objects, and a whole scene 1e20 times larger or smaller (normals far
 * from a float's range: the float DVR scales its normal matrix).  The
 * fast path must also be the one taken (checked in the object's
 * analysis) and give the same bytes for any number of threads.
 * Apart, the cells' bits and the fine grid the fast path skips by are
 * checked against their definition, and the float DVR's walk to a ray's
 * first cell that is not clear against the bits (test_clear_cells); so
 * is each scene's view map, ray by ray (map_check), and the ways of a
 * lone object's primary rays made four at once against one at a time
 * (way_check); the float MIP by the cells' maxima against every sample
 * (mip_check); and the float DVR's exact form of a unit normal, where the
 * reciprocal square root's estimate cannot serve, against the estimate
 * (far_check).
 */
#include "api/api.h"
#include "model/eval.h"
#include "model/fast.h"
#include "model/plan.h"
#include "render/fast.h"
#include "render/rtest.h"

#define W 40
#define H 34
#define X 30
#define Y 26
#define Z 22

enum { XF_PLAIN, XF_ROTATED, XF_MIRRORED, XF_FLIPAXIS };

/* A scene; zero means the common case: DVR, trilinear, estimated
 * normals, lit, a ramp, unit steps, uint8 data, orthographic. */
typedef struct scene {
    const char *name;
    int mip;
    int nearest;
    int no_normals, flip, unlit, point;
    int xform, persp;
    int fdata;                   /* the float dataset */
    int chan2;                   /* channel 2 of a two-channel uint8 file */
    int boundary;                /* vlBoundary crops the object */
    int normalise;
    int map;                     /* 0 ramp, 1 lookup, 2 tent (MIP: not monotone),
                                    3 MIP: a ramp flat at 1 above the middle (many
                                    samples of the greatest opacity: the first wins),
                                    4 DVR: a ramp of nine knots, 5 a steep ramp (too
                                    steep for the float paths) */
    double step;                 /* 0: 1 */
    int second;                  /* a second object, general, beside the first */
    int ss;                      /* vlSuperSample (0: none) */
    int lean;                    /* constant colours: R G B set, not mapped */
    int lights;                  /* more directional lights, coloured */
    int noflip;                  /* VL_FLIPNORMALS off */
    int ks0;                     /* KS 0 */
    double ne;                   /* N (0: 12, or 7.5 with the point light); < 0: 0 */
    int pfm;                     /* the image as float RGB (fast.pfm), not read back */
    int plateau;                 /* the data with a flat box (zero gradients) */
    int zoom;                    /* the window that many times smaller (0: 1): the
                                    view map's cells finer than 2 voxels */
    double world;                /* the whole scene that many times larger (0: 1) */
} scene;

/* A blob of a few spheres over an empty background, with a bright slab
 * on one face of the volume (edges matter to the gradient) and
 * deterministic noise; values 0..255.  With `plateau`, a box inside is
 * 80 throughout: its gradient is 0. */
static double density(int i, int j, int k, int plateau)
{
    static const double c[3][4] = {{9, 10, 8, 7}, {20, 14, 12, 6}, {15, 18, 14, 5}};
    double v = 0;
    for (int s = 0; s < 3; s++) {
        double dx = i - c[s][0], dy = j - c[s][1], dz = k - c[s][2];
        double r = sqrt(dx * dx + dy * dy + dz * dz) / c[s][3];
        if (r < 1)
            v += (1 - r * r) * (150 + 40 * s);
    }
    if (i == X - 1 && j > 4 && j < 18)
        v += 120;
    if (plateau && i >= 10 && i < 20 && j >= 8 && j < 18 && k >= 6 && k < 16)
        return 80;
    unsigned h = (unsigned)(i * 73856093u ^ j * 19349663u ^ k * 83492791u);
    v += (h >> 7) % 23;
    return v > 255 ? 255 : v;
}

static void write_data(void)
{
    unsigned char *u = malloc(X * Y * Z), *two = malloc(2 * X * Y * Z), *flat = malloc(X * Y * Z);
    float *f = malloc(sizeof *f * X * Y * Z);
    for (int k = 0; k < Z; k++)
        for (int j = 0; j < Y; j++)
            for (int i = 0; i < X; i++) {
                double v = density(i, j, k, 0);
                flat[(k * Y + j) * X + i] = (unsigned char)density(i, j, k, 1);
                u[(k * Y + j) * X + i] = (unsigned char)v;
                two[2 * ((k * Y + j) * X + i)] = (unsigned char)(255 - v);
                two[2 * ((k * Y + j) * X + i) + 1] = (unsigned char)v;
                f[(k * Y + j) * X + i] = (float)(v * 0.01 - 0.5);   /* -0.5 .. 2.05 */
            }
    assert_true(rt_write_vlb(vlt_path("fast_u8.vlb"), X, Y, Z, u));
    assert_true(rt_write_vlb(vlt_path("fast_flat.vlb"), X, Y, Z, flat));
    FILE *fp = fopen(vlt_path("fast_f32.vlb"), "wb");
    assert_non_null(fp);
    fprintf(fp, "VLIB.1\n%d %d %d\n1\nfloat\nlittle\n1 1 1\n-0.5 2.05\n0 1\n", X, Y, Z);
    assert_int_equal(fwrite(f, sizeof *f, X * Y * Z, fp), X * Y * Z);
    assert_int_equal(fclose(fp), 0);
    fp = fopen(vlt_path("fast_2ch.vlb"), "wb");
    assert_non_null(fp);
    fprintf(fp, "VLIB.1\n%d %d %d\n2\nuint8\nlittle\n1 1 1\n0 255\n0 1\n", X, Y, Z);
    assert_int_equal(fwrite(two, 2, X * Y * Z, fp), X * Y * Z);
    assert_int_equal(fclose(fp), 0);
    free(flat);
    free(two);
    free(u);
    free(f);
}

/* The transfer functions, in the data's units (raw uint8, or the float
 * data, or [0, 1] normalised). */
static void mappings(const scene *sc)
{
    double lo = 25, hi = 120, top = 255, a = 0;
    if (sc->normalise) {
        lo = 0.1, hi = 0.47, top = 1;
    } else if (sc->fdata) {
        lo = -0.25, hi = 0.7, top = 2.05, a = -0.5;
    }
    double ramp[] = {a - 1, 0, lo, 0, hi, 0.8, top + 1, 0.8};
    /* nine knots, more than the float DVR takes: up to 0.8 and down to 0.5 by turns */
    double steep[] = {a - 1, 0, lo, 0, lo + (hi - lo) / 20, 0.8, top + 1, 0.8};
    double zigzag[18] = {a - 1, 0, lo, 0};
    for (int i = 2; i < 9; i++) {
        zigzag[2 * i] = lo + (top + 1 - lo) * (i - 1) / 7;
        zigzag[2 * i + 1] = i % 2 ? 0.5 : 0.8;
    }
    double lookup[] = {lo, 0.05, (lo + hi) / 2, 0.3, hi, 0.9};
    double mip[] = {a - 1, 0, lo, 0, top + 1, 1};
    double tent[] = {a - 1, 0, lo, 0, (lo + top) / 2, 1, top + 1, 0.2};
    double flat[] = {a - 1, 0, lo, 0, (lo + top) / 2, 1, top + 1, 1};
    double colour[] = {a - 1, 0.2, top + 1, 1};
    if (sc->map == 5)
        vlMapping(1, VL_RAMP, 1, 4, steep);
    else if (sc->mip && sc->map == 2)
        vlMapping(1, VL_RAMP, 1, 4, tent);
    else if (sc->mip && sc->map == 3)
        vlMapping(1, VL_RAMP, 1, 4, flat);
    else if (sc->mip)
        vlMapping(1, VL_RAMP, 1, 3, mip);
    else if (sc->map == 1)
        vlMapping(1, VL_LOOKUP, 1, 3, lookup);
    else if (sc->map == 4)
        vlMapping(1, VL_RAMP, 1, 9, zigzag);
    else
        vlMapping(1, VL_RAMP, 1, 4, ramp);
    assert_vlerror(ERR_OK);
    vlMapping(2, VL_RAMP, 1, 2, colour);
    assert_vlerror(ERR_OK);
}

static void camera(const scene *sc)
{
    if (sc->persp) {
        vluCamera(-60, 35, -70, 15, 13, 11);
        return;
    }
    double d[3] = {0.55, -0.35, 0.76}, n = sqrt(0.55 * 0.55 + 0.35 * 0.35 + 0.76 * 0.76);
    double w = sc->world > 0 ? sc->world : 1, side = w * 46.0 / (sc->zoom ? sc->zoom : 1);
    vlcamera c = {{w * (15 - 80 * d[0] / n), w * (13 - 80 * d[1] / n), w * (11 - 80 * d[2] / n)},
                  {15 * w, 13 * w, 11 * w},
                  {0, 1, 0},
                  w,
                  {side, side},
                  VL_ORTHOGRAPHIC};
    vlCamera(&c);
}

static void transform(const scene *sc)
{
    switch (sc->xform) {
    case XF_ROTATED:
        vlScale(X, Y * 1.3, Z * 0.8);
        vlTranslate(-X / 2., -Y * 0.65, -Z * 0.4);
        vlRotate(20, -35, 10);
        vlTranslate(15, 13, 11);
        break;
    case XF_MIRRORED:
        vlScale(X, Y, Z);
        vlFlipPlane(VL_TRUE, VL_FALSE, VL_TRUE);
        vlTranslate(X, 0, Z);
        break;
    case XF_FLIPAXIS:
        vlScale(X * 0.9, Y * 1.1, Z);
        vlTranslate(-X * 0.45, -Y * 0.55, -Z / 2.);
        vlFlipAxis(VL_FALSE, VL_TRUE, VL_FALSE);
        vlTranslate(15, 13, 11);
        break;
    default:
        vlScale(X, Y, Z);
        break;
    }
    if (sc->world > 0)
        vlScale(sc->world, sc->world, sc->world);
}

/* The exponent N of sc's DVR object. */
static double exponent(const scene *sc)
{
    return sc->ne < 0 ? 0 : sc->ne > 0 ? sc->ne : sc->point ? 7.5 : 12;
}

/* What render() saw of the object's fast path: its samples shaded four at
 * once (vlr_shade4), its DVR samples scanned eight at once (vlr_scan8_out),
 * its opacity with a transparent gap, its DVR in float eight samples at
 * once (vlr_dvr8), its MIP picks made in float (vlr_scan_max), a view
 * map of cells finer than 2 voxels. */
enum { P_FOUR = 1, P_SCAN = 2, P_GAP = 4, P_F8 = 8, P_M8 = 16, P_FINE = 32, P_SOLO = 64,
       P_CELLS = 128 };

/* Whether unit u of the view map (model/fast.h's urow) is not empty. */
static int unit_full(const vlp_fast *f, const int u[3])
{
    size_t bit = ((size_t)u[2] * (size_t)f->udim[1] + (size_t)u[1]) * (size_t)f->udim[0] + (size_t)u[0];
    return f->urow[0][bit >> 6] >> (bit & 63) & 1;
}

/* The view map against its definition (render/fast.h's vlr_vmap), found
 * here for rays four a pixel each way, where the view's rays pass and
 * between: every sample of a ray that lies in a unit that is not empty
 * (by its cell: the clamped coordinate's floor, at most the last cell)
 * lies within the range of x[m] the map keeps for the cell of the ray's
 * line, and the map of the pixels never says that a ray whose cell is
 * not empty misses (a rectangle of its one point), whatever its
 * rounding. */
static void map_check(const vlr_ctx *c, const vlr_obj *ob)
{
    const vlr_fast *fa = ob->fast;
    const vlr_vmap *vm = fa->vmap;
    const vlp_fast *f = fa->pf;
    const int us = f->fine ? VLP_FAST_FINE : VLP_FAST_BLOCK;
    int seen = 0;
    for (int j = 0; j < 4 * H; j++)
        for (int i = 0; i < 4 * W; i++) {
            double px = (i + 0.5) / 4, py = (j + 0.5) / 4, t0, t1, p[3], x[3], xd[3], s = ob->step;
            vlr_ray r;
            vlr_camera_ray(&c->cam, px, py, &r);
            if (!vlr_clip_obj(ob, &r, &t0, &t1, NULL, NULL))
                continue;
            vl_v3_madd(p, r.o, r.d, t0 + 0.5 * s);
            for (int a = 0; a < 3; a++) {
                const double *w = fa->w2v[a];
                x[a] = w[0] * p[0] + w[1] * p[1] + w[2] * p[2] + w[3];
                xd[a] = s * (w[0] * r.d[0] + w[1] * r.d[1] + w[2] * r.d[2]);
            }
            double u = (x[vm->a] - vm->ra * x[vm->m] - vm->u0) * vm->inv_h;
            double v = (x[vm->b] - vm->rb * x[vm->m] - vm->v0) * vm->inv_h;
            int on = u >= 0 && u < vm->gu && v >= 0 && v < vm->gv;
            size_t cell = on ? (size_t)v * (size_t)vm->gu + (size_t)u : 0;
            float lo = on ? vm->lo[cell] : INFINITY, hi = on ? vm->hi[cell] : -INFINITY;
            for (long k = 0; t0 + ((double)k + 0.5) * s < t1; k++) {
                double y[3];
                int un[3];
                for (int a = 0; a < 3; a++) {
                    y[a] = x[a] + (double)k * xd[a];
                    double cl = y[a] > 0 ? (y[a] < fa->hi[a] ? y[a] : fa->hi[a]) : 0;
                    un[a] = ((int)cl < fa->cmax[a] ? (int)cl : fa->cmax[a]) / us;
                }
                if (unit_full(f, un) && !(lo <= y[vm->m] && y[vm->m] <= hi))
                    fail_msg("the ray at (%g, %g): sample %ld (%g %g %g) lies in unit (%d %d %d), "
                             "not empty, outside its map cell's range %g .. %g", px, py, k, y[0], y[1],
                             y[2], un[0], un[1], un[2], lo, hi);
            }
            if (!(lo <= hi))
                continue;
            seen++;
            if (vlr_fast_block_misses(ob, px, py, px, py))
                fail_msg("the ray at (%g, %g) meets map cell %zu, but the map says it misses", px, py,
                         cell);
        }
    assert_true(seen > 0);
}

/* Four rays' ways through the object at once (vlr_solo_way4) against
 * one at a time (vlr_solo_way), bit for bit: rays four a pixel each way
 * over the image and half as far again around it, in fours along a row,
 * and fours with an origin that is not finite among them (left to the
 * one at a time, as are under 1% of the others).  The camera's rays
 * made four at once (vlr_camera_ray4) are checked the same way. */
static void way_check(const vlr_ctx *c, const vlr_obj *ob)
{
    int live = 0, lanes = 0, left = 0;   /* lanes of finite origins, of them left out */
    for (int j = -2 * H; j < 6 * H; j++)
        for (int i = -2 * W; i < 6 * W; i += 4) {
            vlr_ray r[4], r4[4];
            vlr_sray one[4], four[4];
            double px[4], py[4];
            for (int l = 0; l < 4; l++) {
                px[l] = (i + l + 0.5) / 4;
                py[l] = (j + 0.5) / 4;
                vlr_camera_ray(&c->cam, px[l], py[l], &r[l]);
            }
            assert_true(c->cam.four);
            unsigned cam_rest = vlr_camera_ray4(&c->cam, px, py, r4);
            for (int l = 0; l < 4; l++)
                if (!(cam_rest >> l & 1) && memcmp(&r[l], &r4[l], sizeof r[l]))
                    fail_msg("the camera's ray (%g, %g): origin %.17g %.17g, four at once %.17g %.17g",
                             px[l], py[l], r[l].o[0], r[l].o[1], r4[l].o[0], r4[l].o[1]);
            assert_int_equal(cam_rest, 0);
            int q = (i + 2 * W) / 4;   /* >= 0 */
            if (j == 0 && q % 2 == 0)
                r[q / 2 % 4].o[q / 2 % 3] = q % 4 ? NAN : -INFINITY;
            unsigned rest = vlr_solo_way4(ob, r, four);
            for (int l = 0; l < 4; l++) {
                vlr_solo_way(ob, &r[l], &one[l]);
                if (!vl_v3_finite(r[l].o))
                    assert_true(rest >> l & 1);
                else
                    lanes++, left += rest >> l & 1;
                if (rest >> l & 1)
                    continue;
                if (one[l].live != four[l].live)
                    fail_msg("ray (%d, %d)/4: live %d one at a time, %d four at once", i + l, j,
                             one[l].live, four[l].live);
                if (!one[l].live)
                    continue;
                live++;
                const vlr_sray *a = &one[l], *b = &four[l];
                if (memcmp(&a->t0, &b->t0, sizeof a->t0) || a->k != b->k || a->fr.n != b->fr.n ||
                    memcmp(a->fr.xs, b->fr.xs, sizeof a->fr.xs) ||
                    memcmp(a->fr.xd, b->fr.xd, sizeof a->fr.xd) ||
                    memcmp(a->fr.inv, b->fr.inv, sizeof a->fr.inv))
                    fail_msg("ray (%d, %d)/4: t0 %.17g %.17g, k %ld %ld, n %ld %ld, xs %.17g %.17g",
                             i + l, j, a->t0, b->t0, a->k, b->k, a->fr.n, b->fr.n, a->fr.xs[0],
                             b->fr.xs[0]);
            }
        }
    assert_true(live > 0);
    assert_true(left * 100 < lanes);   /* the common case is the four at once */
}

/* The float MIP's first sample of the greatest value among samples k ..
 * n - 1 of scan sc, by every sample in runs of vlr_scan_max (-1: none). */
static long mip_every(const vlr_scan *sc, long k, long n, float *fv)
{
    long pick = -1;
    *fv = -INFINITY;
    for (long s = k; s < n; s += VLR_MIP_RUN) {
        int j = vlr_scan_max(sc, s, n - s < VLR_MIP_RUN ? (int)(n - s) : VLR_MIP_RUN, *fv, fv);
        pick = j >= 0 ? s + j : pick;
    }
    return pick;
}

/* The float MIP by the cells' maxima (vlr_mip_cells) against every
 * sample (mip_every), with no seed and with seeds at, before and after
 * the pick and elsewhere: the same pick and value whenever the pick is
 * visible (else none, or one not visible), on lines of every direction
 * and step through and around the volume, and along the axes through
 * the voxels' centres, where samples of one value are common (the first
 * of them is the pick), by its AVX2 copy and its AVX-512 one where the
 * processor has it.  The cells' maxima against their definition, and
 * the maxima it skips as holding no visible sample against the opacity. */
static void mip_check(const vlr_obj *ob)
{
    const vlr_fast *fa = ob->fast;
    const vlp_fast *pf = fa->pf;
    const int *d = pf->dim;
    for (int k = 0; k < d[2]; k++)
        for (int j = 0; j < d[1]; j++)
            for (int i = 0; i < d[0]; i++) {
                int m = 0, c[3] = {i, j, k};
                for (int corner = 0; corner < 8; corner++) {
                    ptrdiff_t at = 0;
                    for (int a = 0; a < 3; a++) {
                        int up = c[a] + (corner >> a & 1);   /* the last voxel its own */
                        at += (up < d[a] ? up : c[a]) * pf->st[a];
                    }
                    m = pf->u8[at] > m ? pf->u8[at] : m;
                }
                assert_int_equal(pf->cellmax[i + pf->st[1] * j + pf->st[2] * k], m);
            }
    for (int i = 0; i <= fa->scan.tvis; i++)   /* cells no visible sample can lie in */
        assert_false(vlp_fast_node(pf, pf->field[0], fa->scan.ub[i]) > 0);
    unsigned seed = 7;
    int visible = 0, ties = 0;
    for (int line = 0; line < 6000; line++) {
        vlr_scan sc = fa->scan;
        long n = 3 * (d[0] + d[1] + d[2]);
        if (line < 3 * 400) {   /* along axis a through voxel centres, both ways */
            int a = line % 3, b = (a + 1) % 3, e = (a + 2) % 3, back = line / 3 % 2;
            sc.xd[a] = back ? -1.0f : 1.0f;
            sc.xd[b] = sc.xd[e] = 0;
            sc.xs[a] = back ? (float)d[a] : -1.0f;
            sc.xs[b] = (float)(line / 6 % d[b]);
            sc.xs[e] = (float)(line / 6 / d[b] % d[e]);
        } else {
            float u[3], len = 0, step = line % 3 == 0 ? 1.0f : line % 3 == 1 ? 0.7f : 0.25f;
            for (int a = 0; a < 3; a++) {
                seed = seed * 1103515245u + 12345u;
                sc.xs[a] = (float)(seed >> 8 & 0xffff) / 65536.0f * (d[a] + 4) - 2;
                seed = seed * 1103515245u + 12345u;
                u[a] = (float)(seed >> 8 & 0xffff) / 32768.0f - 1;
                len += u[a] * u[a];
            }
            for (int a = 0; a < 3; a++) {
                sc.xd[a] = u[a] / sqrtf(len) * step;
                sc.xs[a] -= sc.xd[a] * n / 2;   /* the line passes the point half way */
            }
        }
        float fv, fc;
        long k = line % 5, pick = mip_every(&sc, k, n, &fv);
        int vis = pick >= 0 && vlp_fast_node(pf, pf->field[0], fv) > 0;
        visible += vis;
        long seeds[] = {-1, pick, pick - 3, pick + 5, k + line % (n - k), n - 1};
        for (int q = 0; q < 6; q++)
            if (seeds[q] < k || seeds[q] >= n)
                seeds[q] = -1;
        /* both copies (AVX2, AVX-512), where the processor has both */
        for (sc.wide = 0; sc.wide <= vlr_avx512_ok(); sc.wide++)
            for (int q = 0; q < 6; q++) {
                fc = -INFINITY;
                long got = vlr_mip_cells(&sc, k, n, seeds[q], &fc);
                if (vis && (got != pick || memcmp(&fc, &fv, sizeof fv)))
                    fail_msg("line %d, seed %ld, wide %d: pick %ld (%.9g) by the cells, %ld (%.9g) by all",
                             line, seeds[q], sc.wide, got, fc, pick, fv);
                if (!vis && got >= 0)
                    assert_false(vlp_fast_node(pf, pf->field[0], fc) > 0);
            }
        if (vis) {   /* another sample of the pick's value after it */
            float v;
            for (long s = pick + 1; s < n; s++)
                if (vlr_scan_max(&sc, s, 1, -INFINITY, &v) == 0 && v == fv) {
                    ties++;
                    break;
                }
        }
    }
    assert_true(visible > 1000);
    assert_true(ties > 100);
}

/* Ray r's colour and opacity by the float DVR (vlr_dvr8) with shading
 * terms o, its samples' cells all inner (else 0). */
static int dvr8_ray(const vlr_obj *ob, const vlr_f8 *o, const vlr_ray *r, float rgb[3], float *acc)
{
    const vlr_fast *fa = ob->fast;
    vlr_sray w;
    vlr_solo_way(ob, r, &w);
    rgb[0] = rgb[1] = rgb[2] = *acc = 0;
    if (!w.live)
        return 0;
    vlr_scan sc;
    vlr_scan_ray(fa, &w.fr, &sc);
    for (long k = w.k; k < w.fr.n; k += 8) {
        float kk[8];
        unsigned edge;
        int opaque = vlr_dvr8(o, &fa->view8, &sc, k, w.fr.n - k < 8 ? (int)(w.fr.n - k) : 8, rgb,
                              acc, kk, &edge);
        if (edge)
            return 0;
        if (opaque)
            break;
    }
    return *acc > 0;
}

/* The float DVR's normals made unit where their squared length is far
 * outside a float's (1e-30 .. 1e30: the reciprocal square root's
 * estimate would be infinite or zero), its exact form: the shading terms
 * with nm scaled by 2^-64 and 2^50 against as they are, ray by ray,
 * within 1e-5 (a ray's opacity the same bits: it has no normal). */
static void far_check(const vlr_ctx *c, const vlr_obj *ob)
{
    const vlr_fast *fa = ob->fast;
    vlr_f8 small = fa->f8, large = fa->f8;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int l = 0; l < 8; l++) {
                small.nm[a][b][l] = ldexpf(fa->f8.nm[a][b][l], -64);
                large.nm[a][b][l] = ldexpf(fa->f8.nm[a][b][l], 50);
            }
    int seen = 0;
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            vlr_ray r;
            float rgb[3], acc, f[2][3], fa2[2];
            vlr_camera_ray(&c->cam, i + 0.5, j + 0.5, &r);
            if (!dvr8_ray(ob, &fa->f8, &r, rgb, &acc))
                continue;
            dvr8_ray(ob, &small, &r, f[0], &fa2[0]);
            dvr8_ray(ob, &large, &r, f[1], &fa2[1]);
            seen++;
            for (int v = 0; v < 2; v++) {
                assert_true(fa2[v] == acc);
                for (int ch = 0; ch < 3; ch++)
                    if (!(fabsf(f[v][ch] - rgb[ch]) <= 1e-5f))
                        fail_msg("pixel (%d, %d): channel %d %g with nm scaled by 2^%d, %g as it is",
                                 i, j, ch, f[v][ch], v ? 50 : -64, rgb[ch]);
            }
        }
    assert_true(seen > 100);
}

/* Render sc with VL_NOFAST = nofast (NULL: unset) on `threads` threads;
 * the pixels (malloc'd).  fast: whether the object took the fast path;
 * paths: the P_ bits. */
static unsigned char *render(const scene *sc, const char *nofast, const char *threads, int *fast,
                             int *paths)
{
    const char *out = vlt_path(sc->pfm ? "fast.pfm" : "fast.ppm");
    if (nofast)
        setenv("VL_NOFAST", nofast, 1);
    else
        unsetenv("VL_NOFAST");
    setenv("VL_THREADS", threads, 1);
    vlInit();
    vlScene();
    mappings(sc);
    const char *file = sc->fdata     ? "fast_f32.vlb"
                       : sc->chan2   ? "fast_2ch.vlb"
                       : sc->plateau ? "fast_flat.vlb"
                                     : "fast_u8.vlb";
    vlLoad(1, (vlstring)vlt_path(file));
    assert_vlerror(ERR_OK);
    camera(sc);
    vlImage((vlstring)out, (double)W / H, W, H);
    if (sc->ss)
        vlSuperSample(sc->ss);
    vlBackground(0.1, 0.05, 0.15);
    vlAmbient(1, 0.9, 0.8, 0.6);
    vlDirectionalLight(0.3, -0.5, 1, 1, 1, 1, 0.9);
    for (int l = 0; l < sc->lights; l++)
        vlDirectionalLight(-0.6 + 0.5 * l, 0.8, 0.2 - 0.7 * l, 1 - 0.3 * l, 0.5, 0.2 + 0.3 * l, 0.6);
    if (sc->point)
        vlPointLight(-20, 40, -30, 1, 0.002, 0, 0.9, 0.8, 1, 0.8);
    vlToggle(VL_CASTSHADOWS | VL_RECEIVESHADOWS | VL_REFLECTOBJECTS, VL_FALSE);
    vlToggle(VL_FLIPNORMALS, sc->noflip ? VL_FALSE : VL_TRUE);
    if (sc->unlit)
        vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlRenderType(sc->mip ? VL_MIP : VL_DVR);
    double w = sc->world > 0 ? sc->world : 1;
    vlStepSize(w * (sc->step > 0 ? sc->step : 1), w);
    vlInterpolationType(sc->nearest ? VL_NN : VL_LINEAR, 0, 0);
    vlObject();
    transform(sc);
    if (sc->boundary)
        vlBoundary(0.8, 0.7, 0.9);
    vlDataset(VL_F, sc->chan2 ? 2 : 1, (vlbool)sc->normalise);
    if (!sc->no_normals && !sc->mip)
        vlEstimateNormal();
    if (sc->flip)
        vlFlipNormal();
    vlMap(VL_O, VL_F, 1, 1);
    if (sc->mip) {
        vlMap(VL_R, VL_F, 1, 1);
        vlSet(VL_G, 0.7);
        vlMap(VL_B, VL_F, 2, 1);
        vlSet(VL_KA, 1);
    } else {
        if (sc->lean)
            vlSet(VL_R, 0.9);
        else
            vlMap(VL_R, VL_F, 2, 1);
        vlSet(VL_G, 0.8);
        vlSet(VL_B, 0.6);
        vlSet(VL_KA, 0.3);
        vlSet(VL_KD, 0.6);
        vlSet(VL_KS, sc->ks0 ? 0 : 0.4);
        vlSet(VL_N, exponent(sc));
    }
    vlEnd();
    assert_vlerror(ERR_OK);
    const vls_object *o = vla_g.scene->objects[0];
    *fast = o->an && o->an->fast;
    const vlp_fast *pf = *fast ? o->an->fast : NULL;
    if (pf && pf->u8) {   /* one channel with the pad is read where it is, else copied */
        const vld_store *st = pf->ds->store;
        int shared = st->k == 1 && st->pad >= VLP_FAST_PAD;
        assert_int_equal(shared, !sc->chan2);
        assert_true(shared ? pf->u8 == st->data && !pf->u8_own : pf->u8 == pf->u8_own);
    }
    vlr_ctx c;   /* the render's view of the object, made as the scene's vlEnd makes it */
    assert_true(vls_prepare(vla_g.scene));
    assert_true(vlr_ctx_init(&c, vla_g.scene));
    const vlr_fast *fa = c.objs[0].fast;
    if (fa && fa->vmap)
        map_check(&c, &c.objs[0]);
    if (fa && fa->way4 && c.solo == &c.objs[0] && c.cam.ortho)
        way_check(&c, &c.objs[0]);
    if (fa && fa->scan.cm)
        mip_check(&c.objs[0]);
    if (fa && fa->dvr8 && c.cam.ortho && !sc->world)
        far_check(&c, &c.objs[0]);
    *paths = !fa ? 0
                 : (fa->shade4 ? P_FOUR : 0) | (fa->simd_dvr ? P_SCAN : 0) |
                       (fa->pf->n_gap > 0 ? P_GAP : 0) | (fa->dvr8 ? P_F8 : 0) |
                       (fa->mip8 ? P_M8 : 0) | (fa->vmap && fa->vmap->h < 2 ? P_FINE : 0) |
                       (c.solo == &c.objs[0] ? P_SOLO : 0) | (fa->scan.cm ? P_CELLS : 0);
    vlr_ctx_free(&c);
    if (sc->second) {
        vlObject();                              /* general: a field function */
        vlScale(12, 30, 30);
        vlTranslate(24, -2, -4);
        vlSet(VL_O, 0.03);
        vlSet(VL_R | VL_G | VL_B | VL_KA, 0.9);
        vlEnd();
    }
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    unsetenv("VL_NOFAST");
    unsetenv("VL_THREADS");
    if (sc->pfm)
        return NULL;
    rt_img im;
    RT_READ(out, &im);
    assert_int_equal(im.w, W);
    assert_int_equal(im.h, H);
    return im.px;
}

/* Largest channel difference between two images. */
static int max_diff(const unsigned char *a, const unsigned char *b)
{
    int m = 0;
    for (int i = 0; i < W * H * 3; i++) {
        int d = abs(a[i] - b[i]);
        m = d > m ? d : m;
    }
    return m;
}

/* The bytes of sc's float image (malloc'd; n of them) with VL_NOFAST =
 * nofast on `threads` threads; paths: render()'s. */
static char *float_image(const scene *sc, const char *nofast, const char *threads, size_t *n,
                         int *paths)
{
    scene s = *sc;
    int unused;
    s.pfm = 1;
    render(&s, nofast, threads, &unused, paths);
    char *b = vlt_read_file(vlt_path("fast.pfm"), n);
    assert_non_null(b);
    return b;
}

/* Largest difference between the floats of two float images of n bytes
 * (the same header: three lines). */
static double float_diff(const char *a, const char *b, size_t n)
{
    size_t h = 0;
    for (int lines = 0; h < n && lines < 3; h++)
        lines += a[h] == '\n';
    assert_memory_equal(a, b, h);
    double m = 0;
    for (size_t i = h; i + sizeof(float) <= n; i += sizeof(float)) {
        float x, y;
        memcpy(&x, a + i, sizeof x);
        memcpy(&y, b + i, sizeof y);
        m = fabs((double)x - y) > m ? fabs((double)x - y) : m;
    }
    return m;
}

static void check(const scene *sc)
{
    int f_fast, f_scalar, f_general, f_nomap, paths, paths_scalar, unused;
    unsigned char *fast = render(sc, NULL, "2", &f_fast, &paths);
    unsigned char *scalar = render(sc, "simd", "2", &f_scalar, &paths_scalar);
    unsigned char *general = render(sc, "1", "2", &f_general, &unused);
    unsigned char *nomap = render(sc, "map", "2", &f_nomap, &unused);
    int d1 = max_diff(fast, general), d2 = max_diff(scalar, general);
    int seen[256] = {0}, distinct = 0;
    for (int i = 0; i < W * H * 3; i++)
        distinct += !seen[general[i]]++;
    if (getenv("VLT_VERBOSE") || d1 > 1 || d2 > 1 || !f_fast || !f_scalar || f_general ||
        distinct < 12)
        print_error("%s: fast %d/%d/%d, differences %d (scans) %d (scalar), %d values\n", sc->name,
                    f_fast, f_scalar, f_general, d1, d2, distinct);
    assert_true(f_fast && f_scalar && !f_general);
    assert_true(d1 <= 1);
    assert_true(d2 <= 1);
    assert_true(distinct >= 12);   /* a picture, not a blank */
    /* the view map skips only samples the walk would skip, the scans only
     * samples that cannot be the pick (MIP) or are transparent (DVR): the
     * same bytes; the float DVR and MIP are within 1/255 of the scalar
     * loops, as of the general evaluator */
    assert_true(f_nomap);
    if (paths & (P_F8 | P_M8)) {
        /* float: rounded as the runs of samples fall, which the map moves */
        assert_true(max_diff(fast, nomap) <= 1);
        assert_true(max_diff(fast, scalar) <= 1);
    } else {
        assert_memory_equal(fast, nomap, W * H * 3);
        assert_memory_equal(fast, scalar, W * H * 3);
    }
    /* four at once: lean DVR of a whole exponent on uint8 trilinear data,
     * where the processor has AVX2, and never without the simd paths */
    double ne = exponent(sc);
    int lean = sc->lean && !sc->mip && !sc->unlit && !sc->no_normals && !sc->point &&
               !sc->fdata && !sc->nearest && ne == floor(ne);
    assert_int_equal(!!(paths & P_FOUR), lean && vlr_simd_ok());
    /* eight DVR samples scanned at once: trilinear data whose opacity has
     * a transparent gap, where the processor has AVX2 */
    assert_int_equal(!!(paths & P_SCAN), !sc->mip && !sc->nearest && (paths & P_GAP) && vlr_simd_ok());
    /* the float DVR: lean DVR shaded in fours whose opacity is a ramp of
     * at most eight knots, not too steep for float values */
    assert_int_equal(!!(paths & P_F8), lean && (sc->map == 0 || sc->map == 2) && vlr_simd_ok());
    /* MIP picks in float: trilinear data whose opacity rises (no flat
     * pieces where it is above 0, as the tent and the flat top have),
     * not too steep */
    assert_int_equal(!!(paths & P_M8), sc->mip && !sc->nearest && sc->map != 2 && sc->map != 3 &&
                                           sc->map != 5 && vlr_simd_ok());
    /* by the cells' maxima: the float MIP on uint8 data */
    assert_int_equal(!!(paths & P_CELLS), (paths & P_M8) && !sc->fdata);
    assert_false(paths_scalar & (P_FOUR | P_SCAN | P_F8 | P_M8 | P_CELLS));
    /* the view map's cells: finer than 2 voxels where a pixel is a quarter
     * voxel or less (a zoomed orthographic view), 2 here otherwise */
    assert_int_equal(!!(paths & P_FINE), sc->zoom > 1 && !sc->persp);
    if (sc->lean || sc->mip) {   /* the colours' bits too, not only their bytes */
        size_t n1, n2;
        char *a = float_image(sc, NULL, "2", &n1, &unused);
        char *b = float_image(sc, "simd", "2", &n2, &unused);
        assert_int_equal(n1, n2);
        double d = float_diff(a, b, n1);
        if (getenv("VLT_VERBOSE"))
            print_error("%s: floats differ by %g\n", sc->name, d);
        /* float arithmetic: within 1e-5 of the doubles here (a byte is
         * 4e-3; render/fast.c's float_ok bounds a float value's effect on
         * a field by 1/512 for any volume) */
        if (paths & (P_F8 | P_M8))
            assert_true(d <= 1e-5);
        else
            assert_memory_equal(a, b, n1);
        free(a);
        free(b);
    }
    free(nomap);
    free(fast);
    free(scalar);
    free(general);
}

#define SCENE(...) (&(scene){__VA_ARGS__})

static void test_dvr_lit(void **state)
{
    (void)state;
    check(SCENE(.name = "dvr lit"));
    check(SCENE(.name = "dvr lit, rotated, zoomed 8x: finer map cells", .zoom = 8,
                .xform = XF_ROTATED));
    check(SCENE(.name = "dvr lit, rotated, point light", .xform = XF_ROTATED, .point = 1));
    check(SCENE(.name = "dvr lit, mirrored, flipped normal", .xform = XF_MIRRORED, .flip = 1));
    check(SCENE(.name = "dvr lit, flipped axis, perspective", .xform = XF_FLIPAXIS, .persp = 1));
    check(SCENE(.name = "dvr lit, nearest", .nearest = 1, .xform = XF_ROTATED));
    check(SCENE(.name = "dvr lit, step 0.7", .step = 0.7, .xform = XF_MIRRORED));
    /* far from unit sizes: the float DVR's normal matrix scaled (its
     * squared normals would leave a float's range), and orthographic
     * rays that start near a tiny scene */
    check(SCENE(.name = "dvr lit, the world 1e20 times larger", .world = 1e20, .lean = 1));
    check(SCENE(.name = "dvr lit, the world 1e-20 times as large", .world = 1e-20, .lean = 1));
}

static void test_dvr_data(void **state)
{
    (void)state;
    check(SCENE(.name = "dvr float data", .fdata = 1, .xform = XF_ROTATED));
    check(SCENE(.name = "dvr float data, nearest", .fdata = 1, .nearest = 1));
    check(SCENE(.name = "dvr normalised", .normalise = 1, .xform = XF_FLIPAXIS));
    check(SCENE(.name = "dvr float normalised, perspective", .fdata = 1, .normalise = 1,
                .persp = 1));
    check(SCENE(.name = "dvr lookup table", .map = 1, .xform = XF_ROTATED));
    check(SCENE(.name = "dvr second channel", .chan2 = 1, .xform = XF_FLIPAXIS));
    check(SCENE(.name = "dvr cropped by vlBoundary", .boundary = 1, .xform = XF_ROTATED));
    check(SCENE(.name = "mip cropped, second channel", .mip = 1, .boundary = 1, .chan2 = 1));
}

static void test_dvr_unlit(void **state)
{
    (void)state;
    check(SCENE(.name = "dvr unlit", .unlit = 1, .xform = XF_ROTATED));
    check(SCENE(.name = "dvr no normal", .no_normals = 1, .persp = 1));
    check(SCENE(.name = "dvr beside a general object", .second = 1));
    check(SCENE(.name = "dvr super-sampled", .ss = 3, .xform = XF_MIRRORED));
}

static void test_dvr_lean(void **state)
{
    (void)state;
    check(SCENE(.name = "dvr lean", .lean = 1));
    check(SCENE(.name = "dvr lean, zoomed 4x: finer map cells", .lean = 1, .zoom = 4));
    check(SCENE(.name = "dvr lean, three lights, no flip, rotated", .lean = 1, .lights = 2,
                .noflip = 1, .xform = XF_ROTATED));
    check(SCENE(.name = "dvr lean, perspective, super-sampled", .lean = 1, .persp = 1, .ss = 2,
                .xform = XF_FLIPAXIS));
    check(SCENE(.name = "dvr lean, mirrored, KS 0, N 0", .lean = 1, .ks0 = 1, .ne = -1,
                .xform = XF_MIRRORED));
    check(SCENE(.name = "dvr lean, step 0.3, N 1", .lean = 1, .step = 0.3, .ne = 1));
    check(SCENE(.name = "dvr lean, N 7.5: one at a time", .lean = 1, .ne = 7.5));
    check(SCENE(.name = "dvr lean, nearest: one at a time", .lean = 1, .nearest = 1));
    check(SCENE(.name = "dvr lean, float data: one at a time", .lean = 1, .fdata = 1));
    check(SCENE(.name = "dvr lean, lookup table, rotated", .lean = 1, .map = 1,
                .xform = XF_ROTATED));
    check(SCENE(.name = "dvr lean, nine knots: not in float", .lean = 1, .map = 4));
    check(SCENE(.name = "dvr lean, steep ramp: not in float", .lean = 1, .map = 5));
    check(SCENE(.name = "dvr lean, N 0, KS 0.4, zero gradients", .lean = 1, .ne = -1,
                .plateau = 1));
}

/* A scene whose one visible object is a fast DVR or MIP object takes
 * vlr_trace's shortcut, and its image is the same bytes as the streams
 * give it (VL_NOFAST=solo), for the same rays. */
static void test_solo(void **state)
{
    (void)state;
    const scene sc[] = {{.name = "solo"},
                        {.name = "solo lean, super-sampled", .lean = 1, .ss = 2},
                        {.name = "solo perspective", .persp = 1, .xform = XF_ROTATED},
                        {.name = "solo zoomed, point light", .zoom = 4, .point = 1},
                        {.name = "solo mip", .mip = 1},
                        {.name = "solo mip, flat top", .mip = 1, .map = 3, .xform = XF_MIRRORED},
                        {.name = "solo mip, float data", .mip = 1, .fdata = 1, .persp = 1}};
    for (size_t i = 0; i < sizeof sc / sizeof *sc; i++) {
        int fast, paths, streams_paths;
        unsigned char *a = render(&sc[i], NULL, "2", &fast, &paths);
        unsigned char *b = render(&sc[i], "solo", "2", &fast, &streams_paths);
        assert_true(paths & P_SOLO);
        assert_false(streams_paths & P_SOLO);
        assert_memory_equal(a, b, (size_t)W * H * 3);
        free(a);
        free(b);
    }
}

static void test_mip(void **state)
{
    (void)state;
    check(SCENE(.name = "mip", .mip = 1));
    check(SCENE(.name = "mip zoomed 4x", .mip = 1, .zoom = 4));
    check(SCENE(.name = "mip step 0.3", .mip = 1, .step = 0.3, .xform = XF_ROTATED));
    check(SCENE(.name = "mip step 2.5", .mip = 1, .step = 2.5, .xform = XF_MIRRORED));
    check(SCENE(.name = "mip normalised, flipped axis", .mip = 1, .normalise = 1, .xform = XF_FLIPAXIS));
    check(SCENE(.name = "mip super-sampled", .mip = 1, .ss = 2));
    check(SCENE(.name = "mip flat at the top", .mip = 1, .map = 3));
    check(SCENE(.name = "mip flat at the top, rotated", .mip = 1, .map = 3,
                .xform = XF_ROTATED));
    check(SCENE(.name = "mip rotated, perspective", .mip = 1, .xform = XF_ROTATED,
                .persp = 1));
    check(SCENE(.name = "mip not monotone", .mip = 1, .map = 2, .xform = XF_MIRRORED));
    check(SCENE(.name = "mip nearest, float", .mip = 1, .nearest = 1, .fdata = 1));
    check(SCENE(.name = "mip float, flipped axis", .mip = 1, .fdata = 1,
                .xform = XF_FLIPAXIS));
    check(SCENE(.name = "mip beside a general object", .mip = 1, .second = 1,
                .unlit = 1));
    check(SCENE(.name = "mip steep: not in float", .mip = 1, .map = 5));
}

static void test_threads(void **state)
{
    (void)state;
    const scene *sc = SCENE(.name = "threads", .xform = XF_ROTATED, .point = 1);
    int f1, f3, paths;
    unsigned char *a = render(sc, NULL, "1", &f1, &paths), *b = render(sc, NULL, "3", &f3, &paths);
    assert_true(f1 && f3);
    assert_memory_equal(a, b, W * H * 3);
    free(a);
    free(b);
    /* the float paths too, to the bit: a MIP ray's seed comes from the ray
     * its thread traced before, and must not change its pick */
    const scene *fl[] = {SCENE(.name = "threads, float DVR", .lean = 1, .xform = XF_ROTATED),
                         SCENE(.name = "threads, float MIP", .mip = 1, .xform = XF_ROTATED)};
    for (int i = 0; i < 2; i++) {
        size_t n1, n3;
        char *x = float_image(fl[i], NULL, "1", &n1, &paths);
        assert_true(paths & (P_F8 | P_M8) || !vlr_simd_ok());
        char *y = float_image(fl[i], NULL, "3", &n3, &paths);
        assert_int_equal(n1, n3);
        assert_memory_equal(x, y, n1);
        free(x);
        free(y);
    }
}

/* Voxel (i, j, k) of a volume of n voxels a side, x fastest. */
static size_t voxel(const int n[3], int i, int j, int k)
{
    return ((size_t)k * (size_t)n[1] + (size_t)j) * (size_t)n[0] + (size_t)i;
}

/* The cell of point x of a volume of n voxels an axis: per axis the
 * coordinate clamped to the voxels (NaN -> 0) and its cell, the last
 * cell's for the last voxel. */
static size_t cell_of(const int n[3], const double x[3])
{
    size_t cell = 0;
    for (int a = 2; a >= 0; a--) {
        double c = x[a] > 0 ? (x[a] < n[a] - 1 ? x[a] : n[a] - 1) : 0;
        int last = n[a] > 1 ? n[a] - 2 : 0, i = (int)c < last ? (int)c : last;
        cell = cell * (size_t)(n[a] > 1 ? n[a] - 1 : 1) + (size_t)i;
    }
    return cell;
}

/* vlr_walk_clear (the float DVR's way to a ray's first cell that is not
 * clear) against the cells' bits sample by sample, for rays of every
 * direction starting inside, outside and at the volume's faces, along an
 * axis too, of up to 300 samples from any first one. */
static void walk_check(const vlp_fast *f, const int n[3])
{
    if (!vlr_simd_ok())
        return;
    vlr_fast fa = {.pf = f};
    for (int a = 0; a < 3; a++) {
        fa.hi[a] = n[a] - 1;
        fa.cmaxd[a] = n[a] > 1 ? n[a] - 2 : 0;
    }
    unsigned seed = 7;
    for (int r = 0; r < 3000; r++) {
        fray fr;
        for (int a = 0; a < 3; a++) {
            fr.xs[a] = (rt_rand(&seed) / 255.0) * (n[a] + 6) - 3;
            fr.xd[a] = r % 7 == a ? 0 : (rt_rand(&seed) / 255.0 - 0.5) * 3;
        }
        fr.n = 1 + rt_rand(&seed) % 300;
        long k0 = rt_rand(&seed) % 40, want = k0;
        for (; want < fr.n; want++) {
            double x[3];
            for (int a = 0; a < 3; a++)
                x[a] = fr.xs[a] + (double)want * fr.xd[a];
            size_t cell = cell_of(n, x);
            if (!vlp_cell_clear(f, cell))
                break;
        }
        want = want < fr.n ? want : fr.n;   /* fr.n when k0 is past the end */
        long got = vlr_walk_clear(&fa, &fr, k0);
        if (got != want)
            fail_msg("%d x %d x %d: ray %d from sample %ld: the walk stops at %ld, the cells at %ld",
                     n[0], n[1], n[2], r, k0, got, want);
    }
}

/* The cells' bits and the blocks' bounds (model/fast.c) against their
 * definitions, for volumes wide enough to be taken in two runs, one voxel
 * thin along each axis, and the usual one: with the opacity 0 up to 25
 * and rising after, a cell is clear when the greatest of its eight
 * voxels is <= 25; a fine unit is marked when one of its cells is not
 * clear; a block's bound is the opacity at the greatest voxel within a
 * voxel of it. */
static void test_clear_cells(void **state)
{
    (void)state;
    /* the last, the usual volume, holds the scenes' density; the others a
     * pattern around the threshold with bright columns */
    static const int dims[][3] = {{600, 3, 2}, {1, 5, 4}, {17, 1, 3}, {9, 6, 1}, {X, Y, Z}};
    const size_t nd = sizeof dims / sizeof dims[0];
    for (size_t d = 0; d < nd; d++) {
        int n[3] = {dims[d][0], dims[d][1], dims[d][2]}, cd[3];
        unsigned char *u = malloc((size_t)n[0] * n[1] * n[2]);
        assert_non_null(u);
        for (int k = 0; k < n[2]; k++)
            for (int j = 0; j < n[1]; j++)
                for (int i = 0; i < n[0]; i++) {
                    double v = d == nd - 1 ? density(i, j, k, 0)
                                           : (i * 7 + j * 13 + k * 29) % 37 + (i % 50 == 3) * 200;
                    u[voxel(n, i, j, k)] = (unsigned char)v;
                }
        assert_true(rt_write_vlb(vlt_path("cells.vlb"), n[0], n[1], n[2], u));
        vlInit();
        vlScene();
        double ramp[] = {-1, 0, 25, 0, 120, 0.8, 256, 0.8};
        vlMapping(1, VL_RAMP, 1, 4, ramp);
        vlLoad(1, (vlstring)vlt_path("cells.vlb"));
        vlObject();
        vlDataset(VL_F, 1, VL_FALSE);
        vlMap(VL_O, VL_F, 1, 1);
        vlEnd();
        assert_vlerror(ERR_OK);
        const vlp_fast *f = vla_g.scene->objects[0]->an->fast;
        assert_non_null(f);
        assert_non_null(f->clear);
        for (int a = 0; a < 3; a++)
            cd[a] = n[a] > 1 ? n[a] - 1 : 1;
        size_t units = (size_t)f->fdim[0] * f->fdim[1] * f->fdim[2], marked = 0;
        unsigned char *fine = calloc(units, 1);
        assert_non_null(fine);
        for (int k = 0; k < cd[2]; k++)
            for (int j = 0; j < cd[1]; j++)
                for (int i = 0; i < cd[0]; i++) {
                    int top = 0;
                    for (int m = 0; m < 8; m++) {
                        int c[3] = {i + (m & 1), j + (m >> 1 & 1), k + (m >> 2)};
                        for (int a = 0; a < 3; a++)
                            c[a] = c[a] < n[a] ? c[a] : n[a] - 1;
                        int v = u[voxel(n, c[0], c[1], c[2])];
                        top = v > top ? v : top;
                    }
                    size_t cell = ((size_t)k * cd[1] + j) * cd[0] + i;
                    size_t unit = ((size_t)(k / 2) * f->fdim[1] + j / 2) * f->fdim[0] + i / 2;
                    int clear = f->clear[cell >> 3] >> (cell & 7) & 1;
                    if (clear != (top <= 25))
                        fail_msg("%d x %d x %d: cell (%d %d %d) bit %d, greatest voxel %d", n[0], n[1],
                                 n[2], i, j, k, clear, top);
                    fine[unit] |= !clear;
                }
        for (size_t m = 0; m < units; m++) {
            if (f->fine[m] != fine[m])
                fail_msg("%d x %d x %d: fine unit %zu is %d, its cells say %d", n[0], n[1], n[2], m,
                         f->fine[m], fine[m]);
            marked += fine[m];
        }
        assert_int_equal(f->n_fine, marked);
        walk_check(f, n);
        /* the view map's rows of bits: the fine units along x and along y */
        const int *ud = f->udim;
        assert_memory_equal(ud, f->fdim, sizeof f->fdim);
        for (int r = 0; r < 2; r++) {
            assert_non_null(f->urow[r]);
            for (int k = 0; k < ud[2]; k++)
                for (int o = 0; o < ud[1 - r]; o++)
                    for (int i = 0; i < ud[r]; i++) {
                        size_t b = ((size_t)k * ud[1 - r] + o) * ud[r] + i;
                        int bit = f->urow[r][b >> 6] >> (b & 63) & 1;
                        int x = r ? o : i, y = r ? i : o;
                        int want = fine[((size_t)k * ud[1] + y) * ud[0] + x];
                        if (bit != want)
                            fail_msg("%d x %d x %d: row %d (%d %d) bit %d is %d, the fine unit %d", n[0],
                                     n[1], n[2], r, o, k, i, bit, want);
                    }
        }
        free(fine);
        /* each block's bound: the ramp (non-decreasing) at the greatest
         * voxel within a voxel of the block */
        const vls_mapping *ramp_map = f->nodes[f->field[0]].map;
        for (int bz = 0; bz < f->bdim[2]; bz++)
            for (int by = 0; by < f->bdim[1]; by++)
                for (int bx = 0; bx < f->bdim[0]; bx++) {
                    int b[3] = {bx, by, bz}, lo[3], hi[3], top = 0;
                    for (int a = 0; a < 3; a++) {
                        lo[a] = b[a] * VLP_FAST_BLOCK - 1 > 0 ? b[a] * VLP_FAST_BLOCK - 1 : 0;
                        hi[a] = b[a] * VLP_FAST_BLOCK + VLP_FAST_BLOCK + 1 < n[a] - 1
                                    ? b[a] * VLP_FAST_BLOCK + VLP_FAST_BLOCK + 1
                                    : n[a] - 1;
                    }
                    for (int k = lo[2]; k <= hi[2]; k++)
                        for (int j = lo[1]; j <= hi[1]; j++)
                            for (int i = lo[0]; i <= hi[0]; i++) {
                                int v = u[voxel(n, i, j, k)];
                                top = v > top ? v : top;
                            }
                    size_t bi = ((size_t)bz * f->bdim[1] + by) * f->bdim[0] + bx;
                    if (f->bmax[bi] != vlp_map_value(ramp_map, 0, top))
                        fail_msg("%d x %d x %d: block (%d %d %d) bound %g, its voxels say %g", n[0],
                                 n[1], n[2], bx, by, bz, f->bmax[bi], vlp_map_value(ramp_map, 0, top));
                }
        vlEnd();
        vlEnd();
        free(u);
    }
}

/* One channel of uint8 data in a file large enough to be mapped (1 MiB
 * and more) is read where the mapping holds it, its pad the rest of the
 * mapping's last page (the values are whole pages here, so the pad is a
 * page less the header): the fast path's image is the general
 * evaluator's within 1/255. */
static void test_mapped(void **state)
{
    (void)state;
    enum { MX = 128, MY = 128, MZ = 72 };
    unsigned char *u = malloc((size_t)MX * MY * MZ);
    assert_non_null(u);
    for (int k = 0; k < MZ; k++)
        for (int j = 0; j < MY; j++)
            for (int i = 0; i < MX; i++) {
                double r = sqrt((i - 60.) * (i - 60.) + (j - 70.) * (j - 70.) + (k - 40.) * (k - 40.));
                u[((size_t)k * MY + j) * MX + i] = (unsigned char)(r < 50 ? 250 - 4 * r : 0);
            }
    const char *path = vlt_path("mapped.vlb"), *out = vlt_path("mapped.ppm");
    assert_true(rt_write_vlb(path, MX, MY, MZ, u));
    free(u);
    unsigned char *img[2];
    for (int g = 0; g < 2; g++) {
        if (g)
            setenv("VL_NOFAST", "1", 1);   /* the general evaluator */
        vlInit();
        vlScene();
        double ramp[] = {-1, 0, 25, 0, 120, 0.8, 256, 0.8};
        vlMapping(1, VL_RAMP, 1, 4, ramp);
        vlLoad(1, (vlstring)path);
        assert_vlerror(ERR_OK);
        vlcamera c = {{64 - 200 * 0.55, 64 + 200 * 0.35, 36 - 200 * 0.76}, {64, 64, 36},
                      {0, 1, 0}, 1, {190, 190}, VL_ORTHOGRAPHIC};
        vlCamera(&c);
        vlImage((vlstring)out, (double)W / H, W, H);
        vlDirectionalLight(0.3, -0.5, 1, 1, 1, 1, 0.9);
        vlObject();
        vlScale(MX, MY, MZ);
        vlDataset(VL_F, 1, VL_FALSE);
        vlEstimateNormal();
        vlMap(VL_O, VL_F, 1, 1);
        vlSet(VL_R | VL_G | VL_B, 0.9);
        vlSet(VL_KA, 0.3);
        vlSet(VL_KD, 0.6);
        vlEnd();
        assert_vlerror(ERR_OK);
        const vls_object *o = vla_g.scene->objects[0];
        const vlp_fast *f = o->an ? o->an->fast : NULL;
        assert_int_equal(f != NULL, !g);
        if (f) {
            assert_true(f->ds->store->mapped);
            assert_true(f->ds->store->pad >= VLP_FAST_PAD);
            assert_true(f->u8 == f->ds->store->data && !f->u8_own);
        }
        vlEnd();
        assert_vlerror(ERR_OK);
        vlEnd();
        rt_img im;
        RT_READ(out, &im);
        img[g] = im.px;
    }
    unsetenv("VL_NOFAST");
    int seen[256] = {0}, distinct = 0;
    for (int i = 0; i < W * H * 3; i++)
        distinct += !seen[img[0][i]]++;
    assert_true(distinct >= 12);   /* a picture, not a blank */
    assert_true(max_diff(img[0], img[1]) <= 1);
    free(img[0]);
    free(img[1]);
}

static int setup(void **state)
{
    (void)state;
    write_data();
    return 0;
}

/* The opacity's transparent gaps (model/fast.c): every value between a
 * gap's ends is transparent, near the ends too.  A ramp whose crossing of
 * 0 rounds to a value of opacity 1e-16, and the values an ulp or two below
 * it likewise, must have its end moved to the first transparent one. */
static void test_gap_ends(void **state)
{
    (void)state;
    static const double ramps[][4] = {
        {-0.6428877108847864, -0.6506209119397343, 0.744957655170436, 0.5417823409727544},
        {0.1, 0.3, 0.7, -0.2},                     /* falling: the gap is above */
        {-1, -0.1, 1, 0.3}, {25, 0, 120, 0.8},
    };
    unsigned char u[8] = {0, 50, 100, 150, 200, 250, 30, 90};
    assert_true(rt_write_vlb(vlt_path("gaps.vlb"), 2, 2, 2, u));
    for (size_t r = 0; r < sizeof ramps / sizeof ramps[0]; r++) {
        vlInit();
        vlScene();
        vlMapping(1, VL_RAMP, 1, 2, (vlfloat *)ramps[r]);
        vlLoad(1, (vlstring)vlt_path("gaps.vlb"));
        vlObject();
        vlDataset(VL_F, 1, VL_TRUE);
        vlMap(VL_O, VL_F, 1, 1);
        vlEnd();
        assert_vlerror(ERR_OK);
        const vlp_fast *f = vla_g.scene->objects[0]->an->fast;
        assert_non_null(f);
        assert_true(f->n_gap >= 1);
        for (int g = 0; g < f->n_gap; g++) {
            double lo = f->gap_lo[g], hi = f->gap_hi[g];
            assert_true(lo <= hi);
            for (int e = 0; e < 2; e++) {
                double x = e ? hi : lo, in = e ? -INFINITY : INFINITY;
                if (!isfinite(x))
                    continue;
                assert_false(vlp_fast_node(f, f->field[0], x) > 0);   /* the end is transparent */
                for (int s = 0; s < 16 && x >= lo && x <= hi; s++, x = nextafter(x, in))
                    if (vlp_fast_node(f, f->field[0], x) > 0)
                        fail_msg("ramp %zu, gap %d: opacity %g at %.17g", r, g,
                                 vlp_fast_node(f, f->field[0], x), x);
            }
            for (int s = 1; s < 100 && isfinite(lo) && isfinite(hi); s++)
                assert_false(vlp_fast_node(f, f->field[0], lo + (hi - lo) * s / 100) > 0);
        }
        vlEnd();
        vlEnd();
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dvr_lit),   cmocka_unit_test(test_dvr_data),
        cmocka_unit_test(test_dvr_unlit), cmocka_unit_test(test_dvr_lean),
        cmocka_unit_test(test_mip),       cmocka_unit_test(test_solo),
        cmocka_unit_test(test_threads),   cmocka_unit_test(test_clear_cells),
        cmocka_unit_test(test_gap_ends),  cmocka_unit_test(test_mapped),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
