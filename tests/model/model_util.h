/*
 * model_util.h - what the field-modelling tests share: a VLB reader of
 * their own (independent of src/io, so the writer's header lines and raw
 * bytes are checked against API.md rather than against the library's own
 * reader), writers for small test inputs (VLB through vli_vlb_write, PGM
 * by hand), the voxelisation grid of API.md semantics 9 and a vlVoxelize
 * shorthand.
 *
 * Header-only (static inline), so that every test_*.c may include it
 * without a library of its own.
 */
#ifndef MODEL_UTIL_H
#define MODEL_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "api/api.h"
#include "io/io.h"

/* Close every block a failed test left open (cmocka teardown), so that
 * the next test starts with vlInit. */
static inline int mu_reset(void **state)
{
    (void)state;
    while (vla_g.live)
        vlEnd();
    return 0;
}

/* vlInit and vlScene, checked. */
static inline void mu_begin(void)
{
    vlInit();
    assert_vlerror(ERR_OK);
    vlScene();
    assert_vlerror(ERR_OK);
}

/* Close the scene (voxelising it) and the top block, checked. */
static inline void mu_finish(void)
{
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    assert_vlerror(ERR_OK);
}

/* ---- numbers ------------------------------------------------------------ */

/* deterministic numbers in [0, 1) */
static inline double mu_rnd(uint32_t *seed)
{
    *seed = *seed * 1664525u + 1013904223u;
    return (*seed >> 8) / 16777216.0;
}

static inline double mu_clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

/* Point i of n along [a, b] (API.md semantics 9): a + i (b - a) / (n - 1),
 * the middle for n = 1.  The same expression as the definition, so that
 * points on exact binary fractions are the same bits. */
static inline double mu_coord(double a, double b, int n, int i)
{
    return n == 1 ? 0.5 * (a + b) : a + i * (b - a) / (n - 1);
}

/* assert |got - want| <= tol, with the point in the message */
#define MU_NEAR(got, want, tol, ...)                                                   \
    do {                                                                               \
        double g_ = (got), w_ = (want);                                                \
        if (!(fabs(g_ - w_) <= (tol))) {                                               \
            print_error("%s:%d: got %.17g, want %.17g (tol %g) at ", __FILE__, __LINE__, \
                        g_, w_, (double)(tol));                                        \
            print_error(__VA_ARGS__);                                                  \
            print_error("\n");                                                         \
            fail();                                                                    \
        }                                                                              \
    } while (0)

/* ---- reading VLB files (our own parser) ---------------------------------- */

#define MU_LINES 16

typedef struct mu_vlb {
    char *file;                      /* the whole file */
    size_t size;
    int n_lines;                     /* header entry lines, trimmed, comments skipped */
    char lines[MU_LINES][128];
    int dim[3], k;
    vlenum type;
    int big;                         /* byte order of the data */
    size_t tsize;                    /* bytes per value */
    const unsigned char *raw;        /* the data: the last X*Y*Z*k*tsize bytes */
    size_t n;                        /* values */
    double *v;                       /* the values decoded */
} mu_vlb;

static inline vlenum mu_type_of(const char *s)
{
    static const char *names[] = {"uint8", "int8", "uint16", "int16", "uint32", "int32", "float", "double"};
    for (int i = 0; i < 8; i++)
        if (strcmp(s, names[i]) == 0)
            return (vlenum)(VL_UINT8 + i);
    return 0;
}

static inline const char *mu_type_name(vlenum t)
{
    static const char *names[] = {"uint8", "int8", "uint16", "int16", "uint32", "int32", "float", "double"};
    return t >= VL_UINT8 && t <= VL_DOUBLE ? names[t - VL_UINT8] : "?";
}

static inline size_t mu_type_size(vlenum t)
{
    static const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    return t >= VL_UINT8 && t <= VL_DOUBLE ? sizes[t - VL_UINT8] : 0;
}

/* One value of type t from `size` bytes in the given byte order. */
static inline double mu_decode(const unsigned char *b, vlenum t, int big)
{
    size_t n = mu_type_size(t);
    uint64_t u = 0;
    for (size_t i = 0; i < n; i++)
        u = u << 8 | b[big ? i : n - 1 - i];
    switch (t) {
    case VL_UINT8: return (double)(uint8_t)u;
    case VL_INT8: return (double)(int8_t)(uint8_t)u;
    case VL_UINT16: return (double)(uint16_t)u;
    case VL_INT16: return (double)(int16_t)(uint16_t)u;
    case VL_UINT32: return (double)(uint32_t)u;
    case VL_INT32: return (double)(int32_t)(uint32_t)u;
    case VL_FLOAT: {
        uint32_t w = (uint32_t)u;
        float f;
        memcpy(&f, &w, sizeof f);
        return f;
    }
    default: {
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    }
}

/* Parse the file at path: the header's entry lines and the data (the
 * last X*Y*Z*k*size bytes).  Fails the test when it is not a VLB file. */
static inline void mu_vlb_read(const char *path, mu_vlb *r)
{
    memset(r, 0, sizeof *r);
    r->file = vlt_read_file(path, &r->size);
    if (!r->file) {
        print_error("cannot read %s\n", path);
        fail();
    }
    /* the first four entries fix the data size */
    const char *p = r->file, *end = r->file + r->size;
    int entries = 0;
    size_t header_end = r->size;
    while (p < end && (size_t)(p - r->file) < header_end && r->n_lines < MU_LINES) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        if (!nl)
            break;
        const char *a = p, *b = nl;
        while (a < b && (*a == ' ' || *a == '\t'))
            a++;
        while (b > a && (b[-1] == ' ' || b[-1] == '\t' || b[-1] == '\r'))
            b--;
        p = nl + 1;
        if (a == b || *a == '#')
            continue;
        size_t len = (size_t)(b - a) < 127 ? (size_t)(b - a) : 127;
        memcpy(r->lines[r->n_lines], a, len);
        r->lines[r->n_lines][len] = 0;
        r->n_lines++;
        entries++;
        if (entries == 4) {
            assert_string_equal(r->lines[0], "VLIB.1");
            assert_int_equal(sscanf(r->lines[1], "%d %d %d", &r->dim[0], &r->dim[1], &r->dim[2]), 3);
            assert_int_equal(sscanf(r->lines[2], "%d", &r->k), 1);
            r->type = mu_type_of(r->lines[3]);
            assert_true(r->type != 0);
            r->tsize = mu_type_size(r->type);
            r->n = (size_t)r->dim[0] * r->dim[1] * r->dim[2] * r->k;
            assert_true(r->n * r->tsize <= r->size);
            header_end = r->size - r->n * r->tsize;
        }
    }
    assert_true(entries >= 5);
    assert_true(strcmp(r->lines[4], "big") == 0 || strcmp(r->lines[4], "little") == 0);
    r->big = strcmp(r->lines[4], "big") == 0;
    r->raw = (const unsigned char *)r->file + header_end;
    r->v = malloc((r->n ? r->n : 1) * sizeof *r->v);
    assert_non_null(r->v);
    for (size_t i = 0; i < r->n; i++)
        r->v[i] = mu_decode(r->raw + i * r->tsize, r->type, r->big);
}

static inline void mu_vlb_free(mu_vlb *r)
{
    free(r->file);
    free(r->v);
    memset(r, 0, sizeof *r);
}

/* Value of channel c of voxel (i, j, k). */
static inline double mu_at(const mu_vlb *r, int i, int j, int k, int c)
{
    return r->v[(((size_t)k * r->dim[1] + j) * r->dim[0] + i) * r->k + c];
}

/* ---- writing inputs -------------------------------------------------------- */

/* A VLB file of doubles (native order, through the library's writer);
 * range NULL: no range lines. */
static inline void mu_write_vlb(const char *path, const int dim[3], int k, vlenum type, const void *data,
                                const double range[4])
{
    vli_vlb h = {.k = k, .type = type, .endian = VL_LITTLE};
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    h.endian = first ? VL_LITTLE : VL_BIG;   /* data is given in native order */
    for (int a = 0; a < 3; a++) {
        h.dim[a] = dim[a];
        h.cell[a] = 1;
    }
    if (range) {
        h.has_cell = h.has_range = 1;
        h.min = range[0], h.max = range[1], h.nmin = range[2], h.nmax = range[3];
    }
    char why[VLI_WHY] = "";
    vlenum e = vli_vlb_write(path, &h, data, why);
    if (e != ERR_OK) {
        print_error("vli_vlb_write %s: %s\n", path, why);
        fail();
    }
}

/* An 8-bit PGM (P5) of w x h pixels, row 0 (the top) first. */
static inline void mu_write_pgm(const char *path, int w, int h, const unsigned char *pix)
{
    char head[64];
    int n = snprintf(head, sizeof head, "P5\n%d %d\n255\n", w, h);
    size_t total = (size_t)n + (size_t)w * h;
    unsigned char *buf = malloc(total);
    assert_non_null(buf);
    memcpy(buf, head, (size_t)n);
    memcpy(buf + n, pix, (size_t)w * h);
    assert_true(vlt_write_file(path, buf, total));
    free(buf);
}

/* ---- voxelising ------------------------------------------------------------ */

/* vlVoxelize of `fields` over the box v1..v2 at nx x ny x nz points into
 * path (in a scene block); asserts that the call was accepted. */
static inline void mu_vox(vlint fields, const double v1[3], const double v2[3], int nx, int ny, int nz,
                          vlenum type, vlenum endian, double min, double max, const char *path)
{
    static char names[16][640];
    static int slot;
    char *name = names[slot++ % 16];
    snprintf(name, sizeof names[0], "%s", path);
    vlvoxelize v = {.fields = fields, .min = min, .max = max, .dim = {nx, ny, nz},
                    .type = type, .endian = endian, .filename = name};
    for (int a = 0; a < 3; a++) {
        v.v1[a] = v1[a];
        v.v2[a] = v2[a];
    }
    vlVoxelize(&v);
    assert_vlerror(ERR_OK);
}

/* The unit cube, the box most tests voxelise (an object with no
 * transforms covers it, so world points are object-space points). */
static const double MU_LO[3] = {0, 0, 0};
static const double MU_HI[3] = {1, 1, 1};

/* vlVoxelize of fields over the unit cube at n^3 points, doubles in
 * [-1e6, 1e6] (wide enough that nothing is clamped). */
static inline void mu_vox_unit(vlint fields, int n, const char *path)
{
    mu_vox(fields, MU_LO, MU_HI, n, n, n, VL_DOUBLE, VL_LITTLE, -1e6, 1e6, path);
}

#endif
