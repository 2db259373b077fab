/*
 * mat.c - vectors and affine 4x4 matrices (row-major, column vectors).
 */
#include <math.h>
#include <string.h>

#include "util/util.h"

void vl_v3_cross(double r[3], const double a[3], const double b[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    vl_v3_set(r, x, y, z);
}

double vl_v3_len(const double a[3]) { return sqrt(vl_v3_dot(a, a)); }

double vl_v3_normalize(double a[3])
{
    double l = vl_v3_len(a);
    if (l > 0)
        vl_v3_scale(a, a, 1.0 / l);
    return l;
}

void vl_mat_identity(vl_mat4 *r)
{
    memset(r, 0, sizeof *r);
    for (int i = 0; i < 4; i++)
        r->m[i][i] = 1;
}

void vl_mat_mul(vl_mat4 *r, const vl_mat4 *a, const vl_mat4 *b)
{
    vl_mat4 t;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a->m[i][k] * b->m[k][j];
            t.m[i][j] = s;
        }
    *r = t;
}

/* Gauss-Jordan with partial pivoting: exact enough for the scales and
 * rotations of a scene, and general. */
int vl_mat_invert(vl_mat4 *r, const vl_mat4 *a)
{
    double w[4][8];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            w[i][j] = a->m[i][j];
            w[i][j + 4] = i == j;
        }
    for (int c = 0; c < 4; c++) {
        int p = c;
        for (int i = c + 1; i < 4; i++)
            if (fabs(w[i][c]) > fabs(w[p][c]))
                p = i;
        if (w[p][c] == 0)
            return 0;
        if (p != c)
            for (int j = 0; j < 8; j++) {
                double t = w[c][j];
                w[c][j] = w[p][j];
                w[p][j] = t;
            }
        double inv = 1.0 / w[c][c];
        for (int j = 0; j < 8; j++)
            w[c][j] *= inv;
        for (int i = 0; i < 4; i++)
            if (i != c && w[i][c] != 0) {
                double f = w[i][c];
                for (int j = 0; j < 8; j++)
                    w[i][j] -= f * w[c][j];
            }
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r->m[i][j] = w[i][j + 4];
    return 1;
}

void vl_mat_dir_t(double r[3], const vl_mat4 *a, const double d[3])
{
    double t[3];
    for (int i = 0; i < 3; i++)
        t[i] = a->m[0][i] * d[0] + a->m[1][i] * d[1] + a->m[2][i] * d[2];
    vl_v3_copy(r, t);
}

void vl_mat_scale(vl_mat4 *r, double x, double y, double z)
{
    vl_mat_identity(r);
    r->m[0][0] = x;
    r->m[1][1] = y;
    r->m[2][2] = z;
}

void vl_mat_translate(vl_mat4 *r, double x, double y, double z)
{
    vl_mat_identity(r);
    r->m[0][3] = x;
    r->m[1][3] = y;
    r->m[2][3] = z;
}

/* API.md vlRotate: the usual matrices; a positive turn about z takes +x
 * towards +y, about x takes +y towards +z, about y takes +z towards +x.
 * Quarter turns are made exact so that axis-aligned scenes stay exact. */
void vl_mat_rotate(vl_mat4 *r, int axis, double degrees)
{
    double q = fmod(degrees, 360.0);
    double c, s;
    if (q < 0)
        q += 360.0;
    if (q == 0) { c = 1; s = 0; }
    else if (q == 90) { c = 0; s = 1; }
    else if (q == 180) { c = -1; s = 0; }
    else if (q == 270) { c = 0; s = -1; }
    else {
        double a = q * (3.14159265358979323846 / 180.0);
        c = cos(a);
        s = sin(a);
    }
    int i = (axis + 1) % 3, j = (axis + 2) % 3;   /* the plane turned: i towards j */
    vl_mat_identity(r);
    r->m[i][i] = c;
    r->m[i][j] = -s;
    r->m[j][i] = s;
    r->m[j][j] = c;
}

void vl_mat_box(double lo_out[3], double hi_out[3], const vl_mat4 *a,
                const double lo[3], const double hi[3])
{
    double l[3], h[3];
    vl_mat_point(l, a, lo);   /* corner 0, then the seven others */
    vl_v3_copy(h, l);
    for (int c = 1; c < 8; c++) {
        double p[3] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
        double q[3];
        vl_mat_point(q, a, p);
        for (int i = 0; i < 3; i++) {
            if (q[i] < l[i]) l[i] = q[i];
            if (q[i] > h[i]) h[i] = q[i];
        }
    }
    vl_v3_copy(lo_out, l);
    vl_v3_copy(hi_out, h);
}
