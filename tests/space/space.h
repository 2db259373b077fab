/*
 * space.h - what the tests of "objects in space" share: asking a scene for
 * voxelisations, reading them back, and small affine matrices.
 *
 * Fields are observed through vlVoxelize only (no rendering).  The VLB
 * files are parsed here from the format of API.md, not with the library's
 * reader, so a test does not lean on the code it checks.  Voxelisations are
 * VL_DOUBLE with a clamp range wide enough to keep every value unchanged,
 * unless a test asks for VL_FLOAT.  Static inline so that each test program
 * takes what it uses.
 */
#ifndef SPACE_H
#define SPACE_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define SP_RANGE 1e9          /* voxelisations clamp to [-SP_RANGE, SP_RANGE] */
#define SP_PI 3.14159265358979323846

/* assert |a - b| <= tol, printing both (this cmocka compares only floats) */
#define sp_near(a, b, tol) sp_near_((a), (b), (tol), #a, __FILE__, __LINE__)
static inline void sp_near_(double a, double b, double tol, const char *what, const char *file,
                            int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s = %.17g, expected %.17g (tolerance %g)\n", what, a, b, tol);
        _fail(file, line);
    }
}

/* ---- voxelisation ---------------------------------------------------------- */

/* Ask the open scene (scope 2) to sample `fields` at n[0] x n[1] x n[2]
 * points spanning the world box [v1, v2] into the scratch file `name`. */
static inline void sp_voxelize_type(vlint fields, const double v1[3], const double v2[3],
                                    const int n[3], const char *name, vlenum type)
{
    vlvoxelize vz;
    memset(&vz, 0, sizeof vz);
    vz.fields = fields;
    for (int a = 0; a < 3; a++) {
        vz.v1[a] = v1[a];
        vz.v2[a] = v2[a];
        vz.dim[a] = n[a];
    }
    vz.min = -SP_RANGE;
    vz.max = SP_RANGE;
    vz.type = type;
    vz.endian = VL_LITTLE;
    vz.filename = (vlstring)vlt_path(name);
    vlVoxelize(&vz);
    assert_vlerror(ERR_OK);
}

static inline void sp_voxelize(vlint fields, const double v1[3], const double v2[3],
                               const int n[3], const char *name)
{
    sp_voxelize_type(fields, v1, v2, n, name, VL_DOUBLE);
}

/* The values of a voxelisation written by the library: X*Y*Z*k doubles (x
 * fastest, channels innermost), malloc'd; dim and k receive the header's. */
static inline double *sp_read(const char *name, int dim[3], int *k)
{
    size_t len;
    char *file = vlt_read_file(vlt_path(name), &len);
    assert_non_null(file);
    /* header lines: magic, dims, k, type, byte order (comments skipped) */
    char lines[5][64];
    int got = 0;
    const char *s = file;
    while (got < 5 && *s) {
        const char *e = strchr(s, '\n');
        assert_non_null(e);
        if (*s != '#') {
            size_t n = (size_t)(e - s) < 63 ? (size_t)(e - s) : 63;
            memcpy(lines[got], s, n);
            lines[got++][n] = 0;
        }
        s = e + 1;
    }
    assert_int_equal(got, 5);
    assert_int_equal(strncmp(lines[0], "VLIB.1", 6), 0);
    assert_int_equal(sscanf(lines[1], "%d %d %d", &dim[0], &dim[1], &dim[2]), 3);
    assert_int_equal(sscanf(lines[2], "%d", k), 1);
    int is_double = strncmp(lines[3], "double", 6) == 0;
    assert_true(is_double || strncmp(lines[3], "float", 5) == 0);
    assert_int_equal(strncmp(lines[4], "little", 6), 0);
    size_t count = (size_t)dim[0] * dim[1] * dim[2] * *k, size = is_double ? 8 : 4;
    assert_true(len >= count * size);
    const unsigned char *data = (const unsigned char *)file + len - count * size;
    double *out = malloc(sizeof *out * (count ? count : 1));
    assert_non_null(out);
    for (size_t i = 0; i < count; i++) {
        uint64_t bits = 0;
        for (size_t b = 0; b < size; b++)
            bits |= (uint64_t)data[i * size + b] << (8 * b);
        if (is_double) {
            memcpy(&out[i], &bits, 8);
        } else {
            uint32_t b32 = (uint32_t)bits;
            float f;
            memcpy(&f, &b32, 4);
            out[i] = f;
        }
    }
    free(file);
    return out;
}

/* The world point (i,j,k) of a voxelisation, as API.md semantics 9 says. */
static inline void sp_grid_point(const double v1[3], const double v2[3], const int n[3],
                                 int i, int j, int k, double w[3])
{
    const int ijk[3] = {i, j, k};
    for (int a = 0; a < 3; a++)
        w[a] = n[a] == 1 ? 0.5 * (v1[a] + v2[a]) : v1[a] + ijk[a] * (v2[a] - v1[a]) / (n[a] - 1);
}

/* Probes: one voxelisation of a single point per probe ("<tag><i>.vlb"). */
static inline void sp_probe(vlint fields, const double (*pts)[3], int n, const char *tag)
{
    static const int one[3] = {1, 1, 1};
    for (int i = 0; i < n; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s%d.vlb", tag, i);
        sp_voxelize(fields, pts[i], pts[i], one, name);
    }
}

/* The k channels of probe i of `tag`, into out[0 .. k-1]. */
static inline void sp_probe_read(const char *tag, int i, int k, double *out)
{
    char name[64];
    int dim[3], kk;
    snprintf(name, sizeof name, "%s%d.vlb", tag, i);
    double *v = sp_read(name, dim, &kk);
    assert_int_equal(kk, k);
    assert_int_equal(dim[0] * dim[1] * dim[2], 1);
    memcpy(out, v, sizeof *out * k);
    free(v);
}

/* ---- affine maps: p' = A p + t ----------------------------------------------- */

typedef struct sp_aff { double a[3][3], t[3]; } sp_aff;

static inline sp_aff sp_identity(void)
{
    sp_aff m = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
    return m;
}

static inline sp_aff sp_diag(double x, double y, double z)
{
    sp_aff m = {{{x, 0, 0}, {0, y, 0}, {0, 0, z}}, {0, 0, 0}};
    return m;
}

static inline sp_aff sp_shift(double x, double y, double z)
{
    sp_aff m = sp_identity();
    m.t[0] = x;
    m.t[1] = y;
    m.t[2] = z;
    return m;
}

/* API.md vlRotate: about x takes +y towards +z, about y +z towards +x,
 * about z +x towards +y. */
static inline sp_aff sp_rot(int axis, double deg)
{
    double c = cos(deg * SP_PI / 180), s = sin(deg * SP_PI / 180);
    sp_aff m = sp_identity();
    int i = (axis + 1) % 3, j = (axis + 2) % 3;   /* the turn takes +i towards +j */
    m.a[i][i] = c;
    m.a[i][j] = -s;
    m.a[j][i] = s;
    m.a[j][j] = c;
    return m;
}

/* r = a b (b first) */
static inline sp_aff sp_mul(const sp_aff *a, const sp_aff *b)
{
    sp_aff r;
    for (int i = 0; i < 3; i++) {
        r.t[i] = a->t[i];
        for (int j = 0; j < 3; j++) {
            r.a[i][j] = 0;
            for (int k = 0; k < 3; k++)
                r.a[i][j] += a->a[i][k] * b->a[k][j];
            r.t[i] += a->a[i][j] * b->t[j];
        }
    }
    return r;
}

static inline void sp_apply(const sp_aff *m, const double p[3], double r[3])
{
    double o[3];
    for (int i = 0; i < 3; i++)
        o[i] = m->a[i][0] * p[0] + m->a[i][1] * p[1] + m->a[i][2] * p[2] + m->t[i];
    memcpy(r, o, sizeof o);
}

/* inverse by the adjugate */
static inline sp_aff sp_inverse(const sp_aff *m)
{
    const double (*a)[3] = m->a;
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    assert_true(fabs(det) > 1e-12);
    sp_aff r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            r.a[i][j] = (a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]) / det;
        }
    for (int i = 0; i < 3; i++)
        r.t[i] = -(r.a[i][0] * m->t[0] + r.a[i][1] * m->t[1] + r.a[i][2] * m->t[2]);
    return r;
}

/* The world box of the unit cube through m. */
static inline void sp_cube_box(const sp_aff *m, double lo[3], double hi[3])
{
    for (int c = 0; c < 8; c++) {
        double p[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1}, w[3];
        sp_apply(m, p, w);
        for (int a = 0; a < 3; a++) {
            lo[a] = c ? fmin(lo[a], w[a]) : w[a];
            hi[a] = c ? fmax(hi[a], w[a]) : w[a];
        }
    }
}

/* How u lies against the unit cube: 1 inside by more than eps, -1 outside
 * by more than eps, 0 too near a face to say. */
static inline int sp_where(const double u[3], double eps)
{
    int in = 1;
    for (int a = 0; a < 3; a++) {
        if (u[a] < -eps || u[a] > 1 + eps)
            return -1;
        if (u[a] < eps || u[a] > 1 - eps)
            in = 0;
    }
    return in;
}

#endif
