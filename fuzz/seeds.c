/*
 * seeds.c - the seed corpora, made by code (no binary file is checked in):
 * valid files of each reader family and programs of the API driver that
 * reach every part of a scene (datasets, transfer functions, sweeps,
 * textures, callbacks, scene graphs, deformations, the three render types,
 * secondary rays, render textures, voxelisation, fault injection).
 *
 * vfz_seed(family, i, ...) gives seed i; the generator (seedgen.c) writes
 * them as files, the regression test runs them in-process.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api_ops.h"
#include "fuzz.h"
#include "io/io.h"

/* ---- a byte buffer ------------------------------------------------------ */

typedef struct buf {
    uint8_t *p;
    size_t n, cap;
} buf;

static void put(buf *b, const void *bytes, size_t n)
{
    if (b->n + n > b->cap) {
        b->n = b->cap + 1;               /* marks an overflow: the seed is dropped */
        return;
    }
    memcpy(b->p + b->n, bytes, n);
    b->n += n;
}

static void puts_(buf *b, const char *s) { put(b, s, strlen(s)); }

static void putb(buf *b, unsigned v)
{
    uint8_t c = (uint8_t)v;
    put(b, &c, 1);
}

static size_t done(const buf *b) { return b->n <= b->cap ? b->n : 0; }

/* ---- VLB ------------------------------------------------------------------ */

static size_t vlb_seed(int i, buf *b)
{
    switch (i) {
    case 0:
        puts_(b, "VLIB.1\n2 2 2\n1\nuint8\nlittle\n");
        put(b, "\x00\x20\x40\x60\x80\xa0\xc0\xff", 8);
        break;
    case 1:
        puts_(b, "# a comment first\nVLIB.1\n3 2 1\n1\nint16\nbig\n.5 .5 2\n-100 100\n0 1\n");
        put(b, "\xff\x9c\x00\x00\x00\x64\x00\x10\xff\xf0\x00\x01", 12);
        break;
    case 2: {
        puts_(b, "VLIB.1\n\n# blank lines and comments anywhere\n2 1 1\n2\nfloat\nlittle\n1 1 1\n");
        float v[4] = {0, 1, .5f, -2};
        put(b, v, sizeof v);
        break;
    }
    case 3: {
        puts_(b, "VLIB.1\n1 2 2\n1\ndouble\nbig\n");
        double v[4] = {0, .25, .5, 1};
        for (int k = 0; k < 4; k++) {          /* big-endian bytes */
            uint8_t raw[8], sw[8];
            memcpy(raw, &v[k], 8);
            for (int j = 0; j < 8; j++)
                sw[j] = raw[7 - j];
            put(b, sw, 8);
        }
        break;
    }
    case 4:
        puts_(b, "VLIB.1\n2 2 1\n3\nuint32\nlittle\n0 4294967295\n");
        for (int k = 0; k < 12; k++) {
            uint32_t v = (uint32_t)k * 0x15555555u;
            put(b, &v, 4);
        }
        break;
    case 5:
        puts_(b, "VLIB.1\n4 1 1\n1\nint8\nbig\n1 2 3\n-128 127\n-1 1\n");
        put(b, "\x80\xff\x00\x7f", 4);
        break;
    case 6:
        puts_(b, "VLIB.1\n2 2 2\n1\nUINT16\nLITTLE\n");
        for (int k = 0; k < 8; k++) {
            uint16_t v = (uint16_t)(k * 9000);
            put(b, &v, 2);
        }
        break;
    case 7: {
        puts_(b, "VLIB.1\n3 3 3\n1\nfloat\nlittle\n");
        for (int k = 0; k < 27; k++) {
            float v = k == 13 ? 1 : k % 2 ? .25f : 0;
            put(b, &v, 4);
        }
        break;
    }
    case 8:
        puts_(b, "VLIB.1\n1 1 1\n1\nint32\nbig\n1 1 1\n0 0\n0 0\n");
        put(b, "\x00\x00\x00\x00", 4);
        break;
    default:
        return 0;
    }
    return done(b);
}

/* ---- images ------------------------------------------------------------------ */

/* An image written by the library's own writer, read back. */
static size_t written(buf *b, const char *name, int w, int h, int c, int bits)
{
    uint8_t px[4 * 4 * 4 * 2];
    for (size_t k = 0; k < sizeof px; k++)
        px[k] = (uint8_t)(k * 37 + 11);
    const char *path = vfz_path(name);
    if (vli_image_write(path, w, h, c, bits, px, NULL) != ERR_OK)
        return 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    b->n = fread(b->p, 1, b->cap, f);
    fclose(f);
    remove(path);
    return b->n < b->cap ? b->n : 0;
}

static size_t image_seed(int i, buf *b)
{
    switch (i) {
    case 0: puts_(b, "P5\n3 2\n255\n"); put(b, "\x00\x40\x80\xc0\xff\x10", 6); break;
    case 1: puts_(b, "P5 2 2 65535\n"); put(b, "\x00\x00\xff\xff\x12\x34\x80\x00", 8); break;
    case 2: puts_(b, "P2\n# plain grey\n3 1\n15\n0 7 15\n"); break;
    case 3: puts_(b, "P3\n2 1\n255\n255 0 0  0 0 255\n"); break;
    case 4: puts_(b, "P6\n1 2\n255\n"); put(b, "\x01\x02\x03\xfd\xfe\xff", 6); break;
    case 5: puts_(b, "P1\n4 2\n0 1 0 1\n1 1 0 0\n"); break;
    case 6: puts_(b, "P4\n9 2\n"); put(b, "\xa5\x80\x5a\x00", 4); break;
    case 7: puts_(b, "P6\n2 1\n1000\n"); put(b, "\x00\x00\x03\xe8\x01\x00\x00\x01\x02\x00\x03\xe7", 12); break;
    case 8: return written(b, "seed.png", 3, 2, 3, 8);
    case 9: return written(b, "seed.png", 2, 2, 1, 16);
    case 10: return written(b, "seed.png", 4, 3, 4, 8);
    case 11: return written(b, "seed.png", 2, 3, 2, 8);
    case 12: return written(b, "seed.bmp", 3, 2, 3, 8);
    case 13: return written(b, "seed.tga", 2, 2, 4, 8);
    case 14: return written(b, "seed.jpg", 4, 4, 3, 8);
    default: return 0;
    }
    return done(b);
}

/* ---- other volume formats ------------------------------------------------------- */

static void put16le(buf *b, unsigned v) { putb(b, v & 255); putb(b, v >> 8 & 255); }
static void put32le(buf *b, uint32_t v) { put16le(b, v & 0xffff); put16le(b, v >> 16); }
static void put16be(buf *b, unsigned v) { putb(b, v >> 8 & 255); putb(b, v & 255); }

static void putf32(buf *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put32le(b, u);
}

static void putf64(buf *b, double d)
{
    uint8_t raw[8];
    memcpy(raw, &d, 8);
    put(b, raw, 8);                   /* little-endian host, as the headers say */
}

static uint32_t crc32_of(const uint8_t *p, size_t n)
{
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++)
            c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xffffffffu;
}

/* one stored deflate block of data (n < 65536) */
static void deflate_stored(buf *b, const uint8_t *data, size_t n)
{
    putb(b, 1);
    put16le(b, (unsigned)n);
    put16le(b, (unsigned)~n & 0xffff);
    put(b, data, n);
}

/* a gzip stream of data, stored (not compressed) */
static void gzip_of(buf *b, const uint8_t *data, size_t n)
{
    static const uint8_t head[10] = {0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3};
    put(b, head, sizeof head);
    deflate_stored(b, data, n);
    put32le(b, crc32_of(data, n));
    put32le(b, (uint32_t)n);
}

/* a zlib stream of data, stored */
static void zlib_of(buf *b, const uint8_t *data, size_t n)
{
    uint32_t a = 1, c = 0;
    for (size_t i = 0; i < n; i++) {
        a = (a + data[i]) % 65521;
        c = (c + a) % 65521;
    }
    putb(b, 0x78);
    putb(b, 0x01);
    deflate_stored(b, data, n);
    putb(b, c >> 8);
    putb(b, c & 255);
    putb(b, a >> 8);
    putb(b, a & 255);
}

/* a NIfTI-1 single file (.nii): 2 x 2 x 2 of datatype dt, bitpix bits */
static void nifti1(buf *b, int dt, int bits, const void *data, size_t n)
{
    uint8_t h[352] = {0};
    buf hb = {h, 0, sizeof h};
    put32le(&hb, 348);
    memcpy(h + 344, "n+1", 4);
    hb.n = 40;
    put16le(&hb, 3);
    put16le(&hb, 2);
    put16le(&hb, 2);
    put16le(&hb, 2);
    put16le(&hb, 1);
    hb.n = 70;
    put16le(&hb, (unsigned)dt);
    put16le(&hb, (unsigned)bits);
    hb.n = 76;
    putf32(&hb, 1);
    putf32(&hb, 1);
    putf32(&hb, 1.5f);
    putf32(&hb, 2);
    hb.n = 108;
    putf32(&hb, 352);                 /* vox_offset */
    putf32(&hb, 1);                   /* scl_slope */
    put(b, h, sizeof h);
    put(b, data, n);
}

static size_t volume_seed(int i, buf *b)
{
    static const uint8_t v8[8] = {0, 32, 64, 96, 128, 160, 192, 255};
    uint8_t tmp[1024];
    buf t = {tmp, 0, sizeof tmp};
    switch (i) {
    case 0:
        puts_(b, "NRRD0004\n# a comment\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
                 "spacings: 1 1 2\nencoding: raw\n\n");
        put(b, v8, 8);
        break;
    case 1:
        puts_(b, "NRRD0005\ntype: float\ndimension: 2\nsizes: 2 2\nencoding: ascii\n\n0 .5 1 -1\n");
        break;
    case 2:
        puts_(b, "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 1\nendian: big\nencoding: gzip\n\n");
        gzip_of(b, (const uint8_t *)"\x00\x01\x7f\xff\x80\x00\x00\x10", 8);
        break;
    case 3:
        puts_(b, "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 1 1\nkinds: RGB-color space space space\n"
                 "encoding: raw\n\n");
        put(b, "\xff\x00\x00\x00\xff\x00", 6);
        break;
    case 4:
        puts_(b, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: detached.raw\n");
        break;
    case 5:
        puts_(b, "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 1 2\n"
                 "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n");
        put(b, v8, 8);
        break;
    case 6: {
        puts_(b, "NDims = 2\nDimSize = 2 2\nElementType = MET_SHORT\nBinaryDataByteOrderMSB = True\n"
                 "CompressedData = True\n");
        zlib_of(&t, (const uint8_t *)"\x00\x01\x7f\xff\x80\x00\x00\x10", 8);
        char line[64];
        snprintf(line, sizeof line, "CompressedDataSize = %zu\nElementDataFile = LOCAL\n", t.n);
        puts_(b, line);
        put(b, tmp, t.n);
        break;
    }
    case 7:
        puts_(b, "ObjectType = Image\nNDims = 3\nDimSize = 1 1 2\nElementNumberOfChannels = 2\n"
                 "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n");
        for (int k = 0; k < 4; k++)
            putf32(b, (float)k / 3);
        break;
    case 8: nifti1(b, 2, 8, v8, 8); break;                          /* uint8 */
    case 9: {
        int16_t v[8] = {-100, 0, 100, 200, 300, 400, 500, 32767};
        nifti1(b, 4, 16, v, sizeof v);                              /* int16 */
        break;
    }
    case 10: {
        float v[8] = {0, .1f, .2f, .3f, .4f, .5f, .6f, 1e30f};
        nifti1(b, 16, 32, v, sizeof v);                             /* float32 */
        break;
    }
    case 11:                                                        /* .nii.gz */
        nifti1(&t, 2, 8, v8, 8);
        gzip_of(b, tmp, t.n);
        break;
    case 12: {                                                      /* NIfTI-2 */
        uint8_t h[544] = {0};
        buf hb = {h, 0, sizeof h};
        put32le(&hb, 540);
        memcpy(h + 4, "n+2\0\r\n\032\n", 8);
        hb.n = 12;
        put16le(&hb, 2);
        put16le(&hb, 8);
        int64_t dim[8] = {3, 2, 2, 2, 1, 1, 1, 1};
        memcpy(h + 16, dim, sizeof dim);
        double pix[8] = {1, 1, 1, 1, 1, 1, 1, 1};
        memcpy(h + 104, pix, sizeof pix);
        int64_t off = 544;
        memcpy(h + 168, &off, 8);
        hb.n = 176;
        putf64(&hb, 1);
        put(b, h, sizeof h);
        put(b, v8, 8);
        break;
    }
    case 13: {                                                      /* VolPack .den */
        uint8_t h[62] = {0};
        buf hb = {h, 0, sizeof h};
        put16le(&hb, 1);
        for (int part = 0; part < 3; part++) {
            for (int a = 0; a < 3; a++)
                put16le(&hb, 0);
            for (int a = 0; a < 3; a++)
                put16le(&hb, 1);
            for (int a = 0; a < 3; a++)
                put16le(&hb, 2);
        }
        put16le(&hb, 0);
        put32le(&hb, 8);
        put(b, h, sizeof h);
        put(b, v8, 8);
        break;
    }
    case 14:                                                        /* POV-Ray .df3, 8 bits */
        put16be(b, 2);
        put16be(b, 2);
        put16be(b, 2);
        put(b, v8, 8);
        break;
    case 15:                                                        /* .df3, 16 bits */
        put16be(b, 2);
        put16be(b, 1);
        put16be(b, 1);
        put(b, "\x12\x34\xff\xff", 4);
        break;
    default:
        return 0;
    }
    return done(b);
}

/* ---- programs --------------------------------------------------------------------
 * Argument bytes: a value's index in its chooser's table (api_ops.h),
 * found by value, so that a seed says what it means. */

/* In a function of unsigned: return the first k < n for which match holds. */
#define FIND(n, match)                                                                  \
    for (unsigned k = 0; k < (n); k++)                                                  \
        if (match)                                                                      \
            return k

/* F: x's index in vfz_flt, else the nearest point of the grid
 * (b - VFZ_NFLT - 1) / 8 - 4, which runs from -4 to 24.625 */
static unsigned F(double x)
{
    FIND(VFZ_NFLT, vfz_flt[k] == x);
    long g = lround((x + 4) * 8) + VFZ_NFLT + 1;
    return (unsigned)(g < VFZ_NFLT + 1 ? VFZ_NFLT + 1 : g > 254 ? 254 : g);
}

/* M, S, D, N, L: the value must be in the table (a seed's bug if not) */
static unsigned M(double x)
{
    FIND(VFZ_NMFLT, vfz_mflt[k] == x);
    vfz_fail("seeds.c: M(%g) is not in vfz_mflt", x);
}

static unsigned S(int x)
{
    FIND(VFZ_NSIZE, vfz_size[k] == x);
    vfz_fail("seeds.c: S(%d) is not in vfz_size", x);
}

static unsigned D(int x)
{
    FIND(VFZ_NFIELDS, vfz_fields[k] == x);
    vfz_fail("seeds.c: D(0x%x) is not in vfz_fields", (unsigned)x);
}

static unsigned N(const char *name)
{
    FIND(VFZ_NOUT, vfz_out[k] && strcmp(vfz_out[k], name) == 0);
    vfz_fail("seeds.c: N(%s) is not in vfz_out", name);
}

static unsigned L(const char *name)
{
    FIND(VFZ_NIN, vfz_in[k] && strcmp(vfz_in[k], name) == 0);
    vfz_fail("seeds.c: L(%s) is not in vfz_in", name);
}

#define OP(b, name) putb(b, VFZ_##name)
#define C(b, name) putb(b, VFZ_C_##name)

static void op3(buf *b, unsigned op, unsigned x, unsigned y, unsigned z)
{
    putb(b, op);
    putb(b, x);
    putb(b, y);
    putb(b, z);
}

/* A scene's start: camera preset cam, a 4 x 4 image, ambient and a light. */
static void scene_start(buf *b, unsigned cam, unsigned name)
{
    OP(b, SCENE);
    OP(b, CAMERA); putb(b, cam);
    OP(b, IMAGE); putb(b, name); putb(b, F(1)); putb(b, S(4)); putb(b, S(4));
    OP(b, AMBIENT); putb(b, F(1)); putb(b, F(1)); putb(b, F(1)); putb(b, F(.5));
    OP(b, POINTLIGHT);
    putb(b, F(0)); putb(b, F(10)); putb(b, F(-10));        /* position */
    putb(b, F(1)); putb(b, F(0)); putb(b, F(0));           /* attenuation */
    putb(b, F(1)); putb(b, F(1)); putb(b, F(1)); putb(b, F(1));
}

/* An object's start: an 8-unit cube about the origin shifted by dx. */
static void object_start(buf *b, unsigned dx)
{
    OP(b, OBJECT);
    op3(b, VFZ_SCALE, M(8), M(8), M(8));
    op3(b, VFZ_TRANSLATE, dx, M(-4), M(-4));
}

/* vlFunction(fields, a ball of opacity o and colour by x) */
static void ball_function(buf *b, unsigned fields)
{
    OP(b, FUNCTION); putb(b, fields);
    putb(b, 3);                                          /* three ops */
    C(b, SET); putb(b, D(VL_O)); putb(b, VFZ_X_BALL); putb(b, F(.5));
    C(b, SET); putb(b, D(VL_R)); putb(b, VFZ_X_COORD); putb(b, F(1));
    C(b, SET); putb(b, D(VL_F)); putb(b, VFZ_X_BALL); putb(b, F(1));
}

/* vlVoxelize(fields over the cube -4 .. 4, values 0 .. 1, x y z points,
 * type, byte order endian) into out.vox.vlb */
static void voxelize(buf *b, int fields, int x, int y, int z, vlenum type, vlenum endian)
{
    OP(b, VOXELIZE); putb(b, 0); putb(b, D(fields));
    for (int k = 0; k < 6; k++)
        putb(b, M(4));                                   /* v1 (the chooser negates it), v2 */
    putb(b, F(0)); putb(b, F(1)); putb(b, S(x)); putb(b, S(y)); putb(b, S(z));
    putb(b, type); putb(b, endian); putb(b, N("out.vox.vlb"));
}

static size_t api_seed(int i, buf *b)
{
    OP(b, INIT);
    switch (i) {
    case 0:                                              /* DVR of a field function */
        scene_start(b, 0, N("out.ppm"));
        object_start(b, M(-4));
        ball_function(b, D(0x3ff));
        OP(b, SET); putb(b, D(VL_KA)); putb(b, F(1));
        OP(b, SET); putb(b, D(VL_KD)); putb(b, F(.5));
        OP(b, ESTIMATENORMAL);
        OP(b, END);
        OP(b, END);
        break;
    case 1:                                              /* datasets and their relatives */
        OP(b, LOAD); putb(b, 1); putb(b, L("v222.vlb"));
        OP(b, LOAD); putb(b, 2); putb(b, L("c.ppm"));    /* ids 2, 3, 4 */
        OP(b, MAPPING); putb(b, 1); putb(b, VL_RAMP); putb(b, 0); putb(b, 1);  /* k 1, n 2 */
        putb(b, F(0)); putb(b, F(0)); putb(b, F(1)); putb(b, F(1));
        OP(b, TRAJECTORY); putb(b, 1); putb(b, VL_LINE); putb(b, 1); putb(b, 1);
        putb(b, F(.5)); putb(b, F(.5)); putb(b, F(0)); putb(b, F(.5)); putb(b, F(.5)); putb(b, F(1));
        scene_start(b, 0, N("out.pgm"));
        OP(b, LOAD); putb(b, 5); putb(b, L("g.pgm"));
        object_start(b, M(-4));
        OP(b, DATASET); putb(b, D(VL_O)); putb(b, 1); putb(b, 1);
        OP(b, MAP); putb(b, D(VL_R)); putb(b, D(VL_O)); putb(b, 1); putb(b, 1);
        OP(b, LATHE); putb(b, D(VL_F)); putb(b, 5); putb(b, F(.125)); putb(b, 1);
        OP(b, SWEEP); putb(b, D(VL_G)); putb(b, 5); putb(b, 1); putb(b, 1);
        OP(b, TEXTURE); putb(b, D(VL_B)); putb(b, VL_CYLINDRICAL); putb(b, 2); putb(b, 1);
        OP(b, TILE); putb(b, D(VL_B)); putb(b, F(2)); putb(b, F(2)); putb(b, F(1));
        OP(b, INTERP); putb(b, VL_CUBIC); putb(b, F(.25)); putb(b, F(.5));
        OP(b, DATASET); putb(b, D(VL_KA)); putb(b, 3); putb(b, 0);
        OP(b, ESTIMATENORMAL);
        OP(b, NORMAL); putb(b, 2);
        C(b, FIELD); putb(b, D(VL_O));
        C(b, FLIPNORMAL);
        OP(b, END);
        voxelize(b, VL_O | VL_R | VL_G | VL_B, 3, 3, 3, VL_UINT16, VL_BIG);
        OP(b, END);
        scene_start(b, 1, N("out.ppm"));                 /* the voxelised file, rendered */
        OP(b, LOAD); putb(b, 5); putb(b, L("out.vox.vlb"));
        object_start(b, M(-4));
        OP(b, DATASET); putb(b, D(VL_O)); putb(b, 5); putb(b, 1);
        OP(b, END);
        OP(b, END);
        OP(b, END);
        break;
    case 2:                                              /* a scene graph, DSR and MIP */
        OP(b, RENDERTYPE); putb(b, VL_DSR);              /* top: out of scope */
        scene_start(b, 4, N("out.png"));
        OP(b, RENDERTYPE); putb(b, VL_DSR);
        OP(b, OBJECT);
        for (int k = 0; k < 2; k++) {
            object_start(b, k ? M(1) : M(-4));
            OP(b, VLUFUNCTION); putb(b, k ? 0 : 2); putb(b, 1); putb(b, F(0));
            OP(b, SET); putb(b, D(VL_O)); putb(b, F(1));
            OP(b, END);
        }
        OP(b, FUNCTION); putb(b, D(0x3ff)); putb(b, 5);
        C(b, CHILDFIELD); putb(b, D(VL_F)); putb(b, 1);
        C(b, SET); putb(b, D(VL_F)); putb(b, VFZ_X_ACC); putb(b, F(0));
        C(b, CHILDHIT); putb(b, 2);
        C(b, CHILDNORMAL); putb(b, 1);
        C(b, SET); putb(b, D(VL_O | VL_R | VL_G | VL_B)); putb(b, VFZ_X_ACCSCALE); putb(b, F(1));
        OP(b, SURFACE); putb(b, D(VL_F)); putb(b, F(0));
        OP(b, END);
        OP(b, RENDERTYPE); putb(b, VL_MIP);
        object_start(b, M(2));
        ball_function(b, D(VL_O | VL_R | VL_G | VL_B));
        OP(b, END);
        OP(b, END);
        break;
    case 3:                                              /* deformations */
        scene_start(b, 0, N("out.ppm"));
        object_start(b, M(-4));
        OP(b, STF); putb(b, 1);
        C(b, MOVE); putb(b, 0); putb(b, F(1)); putb(b, F(.125));
        OP(b, VLUSTF); putb(b, 2); putb(b, 0); putb(b, F(45));
        OP(b, FREEFORM); putb(b, 1); putb(b, 1); putb(b, 100); putb(b, F(.125)); putb(b, S(4));
        op3(b, VFZ_BOUNDARY, M(1), M(1), M(2));
        ball_function(b, D(0x3ff));
        OP(b, END);
        object_start(b, M(1));
        OP(b, VLUSTF); putb(b, 1); putb(b, 1); putb(b, F(0));
        OP(b, VLUFUNCTION); putb(b, 4); putb(b, 2); putb(b, F(10));
        OP(b, SET); putb(b, D(VL_O)); putb(b, F(.25));
        OP(b, END);
        OP(b, END);
        break;
    case 4:                                              /* reflection and refraction */
        OP(b, SCENE);
        OP(b, TOGGLE); putb(b, D(0x3ff)); putb(b, 1);    /* all toggles on */
        OP(b, RAYDEPTH); putb(b, 3);
        OP(b, SUPERSAMPLE); putb(b, 3);
        OP(b, BACKGROUND); putb(b, F(.25)); putb(b, F(.5)); putb(b, F(1));
        OP(b, DIRLIGHT); putb(b, F(1)); putb(b, F(-1)); putb(b, F(1)); putb(b, F(1)); putb(b, F(1));
        putb(b, F(1)); putb(b, F(1));
        OP(b, CAMERA); putb(b, 0);
        OP(b, IMAGE); putb(b, N("out.ppm")); putb(b, F(1.5)); putb(b, S(5)); putb(b, S(3));
        OP(b, WINDOW); putb(b, S(1)); putb(b, S(1)); putb(b, S(4)); putb(b, S(2));
        object_start(b, M(-4));
        ball_function(b, D(0x3ff));
        OP(b, SET); putb(b, D(VL_RFR)); putb(b, F(1.5));
        OP(b, SET); putb(b, D(VL_KS)); putb(b, F(1));
        OP(b, SET); putb(b, D(VL_N)); putb(b, F(10));
        OP(b, ESTIMATENORMAL);
        OP(b, END);
        object_start(b, M(1));
        OP(b, SET); putb(b, D(0x3ff)); putb(b, F(.5));
        OP(b, END);
        OP(b, END);
        break;
    case 5:                                              /* render textures, no camera */
        OP(b, SCENE);
        object_start(b, M(-4));
        ball_function(b, D(0x3ff));
        OP(b, SURFACE); putb(b, D(VL_F)); putb(b, F(.5));
        OP(b, RENDERTEXTURE); putb(b, VL_SPHERICAL); putb(b, N("out.pgm"));
        putb(b, VL_16BIT); putb(b, S(4)); putb(b, S(3));
        OP(b, RENDERTEXTURE); putb(b, VL_PLANEZ1); putb(b, N("out.png"));
        putb(b, VL_8BIT); putb(b, S(3)); putb(b, S(3));
        OP(b, END);
        OP(b, END);
        OP(b, SCENE);
        OP(b, LOAD); putb(b, 1); putb(b, L("out.pgm"));
        object_start(b, M(-4));
        OP(b, TEXTURE); putb(b, D(VL_O | VL_R | VL_G | VL_B));
        putb(b, VL_SPHERICAL); putb(b, 1); putb(b, 1);
        OP(b, END);
        voxelize(b, VL_O, 2, 3, 1, VL_DOUBLE, VL_LITTLE);
        OP(b, END);
        break;
    case 6:                                              /* fault injection in a full scene */
        OP(b, FAILALLOC); putb(b, 6);
        scene_start(b, 0, N("out.ppm"));
        OP(b, LOAD); putb(b, 1); putb(b, L("f333.vlb"));
        object_start(b, M(-4));
        OP(b, DATASET); putb(b, D(0x3ff)); putb(b, 1); putb(b, 1);
        OP(b, END);
        OP(b, FAILALLOC); putb(b, 2);
        OP(b, END);
        break;
    case 7:                                              /* commands out of scope */
        OP(b, SET); putb(b, D(VL_O)); putb(b, F(1));     /* top */
        OP(b, CALLBACKCMD); putb(b, 0);
        OP(b, PARALLEL); putb(b, 0); putb(b, S(2));
        OP(b, SCENE);
        OP(b, SCENE);
        OP(b, LOAD); putb(b, 7); putb(b, L("v222.vlb"));
        OP(b, CALLBACKCMD); putb(b, 6);
        OP(b, OBJECT);
        OP(b, CAMERA); putb(b, 0);
        OP(b, CALLBACKCMD); putb(b, 7);
        OP(b, CALLBACKCMD); putb(b, 5);
        OP(b, FUNCTION); putb(b, D(VL_O)); putb(b, 3);
        C(b, OUTSIDE); putb(b, 1);
        C(b, OUTSIDE); putb(b, 2);
        C(b, GETNORMAL); putb(b, 1);
        OP(b, PROBE);
        OP(b, END);
        OP(b, ERROR); putb(b, 200);
        OP(b, END);
        OP(b, END);
        OP(b, SCENE);                                    /* after the final vlEnd */
        OP(b, INIT);
        OP(b, DATASETDIM); putb(b, 1); putb(b, 3);
        break;
    case 8:                                              /* image formats */
        for (int k = 0; k < 4; k++) {
            static const char *const names[4] = {"out.png", "out.tga", "out.pfm", "out.pgm"};
            OP(b, SCENE);
            OP(b, CAMERA); putb(b, 0);
            OP(b, IMAGEFORMAT); putb(b, k % 2); putb(b, k < 2);         /* 8 or 16 bits, alpha */
            OP(b, IMAGE); putb(b, N(names[k])); putb(b, F(1)); putb(b, S(3)); putb(b, S(2));
            object_start(b, M(-4));
            ball_function(b, D(0x3ff));
            OP(b, END);
            OP(b, END);
        }
        break;
    default:
        b->n = 0;
        return 0;
    }
    return done(b);
}

/* The volume seeds of each reader: a range of volume_seed's numbers. */
static const struct { const char *family; int first, n; } volume_readers[] = {
    {"nrrd", 0, 5}, {"meta", 5, 3}, {"nifti", 8, 5}, {"den", 13, 1}, {"df3", 14, 2},
};

size_t vfz_seed(const char *family, int i, uint8_t *bytes, size_t cap)
{
    buf b = {bytes, 0, cap};
    for (size_t r = 0; r < sizeof volume_readers / sizeof volume_readers[0]; r++)
        if (strcmp(family, volume_readers[r].family) == 0)
            return i >= 0 && i < volume_readers[r].n ? volume_seed(volume_readers[r].first + i, &b) : 0;
    if (strcmp(family, "vlb") == 0)
        return vlb_seed(i, &b);
    if (strcmp(family, "image") == 0)
        return image_seed(i, &b);
    if (strcmp(family, "volume") == 0)
        return volume_seed(i, &b);
    if (strcmp(family, "api") == 0)
        return api_seed(i, &b);
    return 0;
}
