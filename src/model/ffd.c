/*
 * ffd.c - free-form deformation (vlFreeForm): the tri-cubic Bezier map
 * B(u,v,w) = sum c[i][j][k] B_i(u) B_j(v) B_k(w) (Bernstein polynomials,
 * u, v, w along x, y, z) and its inverse, which the evaluator needs to take
 * an object-space point q back to the undeformed point u with B(u) = q.
 *
 * Inversion, and the acceleration grid it rests on (made once when the
 * object closes, read-only afterwards, so any number of render workers may
 * invert at once; inversion allocates nothing):
 *
 *   1. The unit domain is split into n^3 cells, cell (a,b,c) covering
 *      [a/n,(a+1)/n] x [b/n,(b+1)/n] x [c/n,(c+1)/n], numbered
 *      a + n (b + n c) ("cell order": x fastest, as the voxels of a VLB).
 *   2. Each cell's image is bounded by the box of the 64 control points of
 *      the Bezier sub-volume over the cell (blossoming restricts the cubic
 *      to the cell, one axis after the other).  By the convex hull property
 *      the box holds the whole image: the bound is conservative.  Boxes
 *      are grown by the residual tolerance, so a q within tolerance of the
 *      image is still a candidate.
 *   3. The box bounding all cell boxes is split into n^3 uniform bins; each
 *      bin lists, in cell order, the cells whose boxes overlap it.
 *   4. To invert q: take q's bin; for each listed cell whose box holds q,
 *      run Newton's method on B(u) - q from the cell's centre with the
 *      analytic Jacobian (a step is halved while it does not reduce the
 *      residual; iterates more than one cell width outside the cell give
 *      the cell up).  A solution is accepted when its residual is below
 *      1e-9 of the size of the deformed box and it lies in the cell (to
 *      1e-9 in u); the first accepted cell wins.  A folded deformation has
 *      several u for one q: the one in the first cell in cell order is
 *      returned.  No accepted cell: q is outside the deformed domain.
 *
 * The number of cells: vlFreeForm's `cells` asks for cells^3.  Here cells
 * only steer the search (the inverse is exact to the tolerance whatever
 * their number), so fewer than VLP_FFD_MINCELLS per axis are raised to it
 * (Newton from a cell's centre is sure to converge only where B is nearly
 * affine over the cell) and more than VLP_FFD_MAXCELLS lowered to it (they
 * would cost memory and preparation time and buy nothing).
 */
#include <math.h>
#include <string.h>

#include "model/eval.h"

#define VLP_FFD_MINCELLS 4
#define VLP_FFD_MAXCELLS 32
#define VLP_FFD_TOL 1e-9       /* residual, relative to the deformed box */
#define VLP_FFD_UTOL 1e-9      /* how far outside its cell a solution may lie */
#define VLP_FFD_ITERS 40

/* every cell in every bin, at most, still counts in an int */
_Static_assert((long long)VLP_FFD_MAXCELLS * VLP_FFD_MAXCELLS * VLP_FFD_MAXCELLS *
                       VLP_FFD_MAXCELLS * VLP_FFD_MAXCELLS * VLP_FFD_MAXCELLS < 2147483647LL,
               "bin lists must be indexable by int");

struct vlp_ffd_grid {
    int n;                     /* cells per axis */
    double (*box)[6];          /* n^3 cell image bounds: lo x y z, hi x y z */
    double lo[3], hi[3];       /* the box bounding all cell bounds */
    int nb[3];                 /* bins per axis (1 on an axis of no extent) */
    double bin[3];             /* bin size per axis */
    int *start;                /* bin b lists cells list[start[b] .. start[b+1]) */
    int *list;
    double tol;                /* residual accepted */
};

/* ---- the Bezier volume ------------------------------------------------------ */

static void bernstein(double t, double b[4], double db[4])
{
    double s = 1 - t;
    b[0] = s * s * s;
    b[1] = 3 * t * s * s;
    b[2] = 3 * t * t * s;
    b[3] = t * t * t;
    if (db) {
        db[0] = -3 * s * s;
        db[1] = 3 * s * s - 6 * t * s;
        db[2] = 6 * t * s - 3 * t * t;
        db[3] = 3 * t * t;
    }
}

/* B(u) and, when J is not NULL, the Jacobian J[r][c] = dB_r / du_c. */
static void ffd_eval_jac(const vls_ffd *d, const double u[3], double q[3], double J[3][3])
{
    double bu[4], bv[4], bw[4], du[4], dv[4], dw[4];
    bernstein(u[0], bu, du);
    bernstein(u[1], bv, dv);
    bernstein(u[2], bw, dw);
    double acc[4][3] = {{0}};   /* B, dB/du, dB/dv, dB/dw */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                const double *c = d->c[i][j][k];
                const double w[4] = {bu[i] * bv[j] * bw[k], du[i] * bv[j] * bw[k],
                                     bu[i] * dv[j] * bw[k], bu[i] * bv[j] * dw[k]};
                for (int m = 0; m < 4; m++)
                    for (int a = 0; a < 3; a++)
                        acc[m][a] += w[m] * c[a];
            }
    vl_v3_copy(q, acc[0]);
    if (J)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                J[r][c] = acc[c + 1][r];
}

void vlp_ffd_eval(const vls_ffd *d, const double u[3], double q[3])
{
    ffd_eval_jac(d, u, q, NULL);   /* u is read before q is written: q may be u */
}

/* ---- preparation --------------------------------------------------------------- */

typedef double vlp_net[4][4][4][3];   /* control points, [i][j][k] along u, v, w */

/* The control points of the cubic p (4 points) restricted to [t0, t1]:
 * blossom values f(t0,t0,t0), f(t0,t0,t1), f(t0,t1,t1), f(t1,t1,t1). */
static void restrict_cubic(const double *p[4], double t0, double t1, double *out[4])
{
    for (int m = 0; m < 4; m++) {
        const double t[3] = {m < 3 ? t0 : t1, m < 2 ? t0 : t1, m < 1 ? t0 : t1};
        double w[4][3];
        for (int i = 0; i < 4; i++)
            vl_v3_copy(w[i], p[i]);
        for (int lev = 0; lev < 3; lev++)
            for (int i = 0; i < 3 - lev; i++)
                for (int a = 0; a < 3; a++)
                    w[i][a] += t[lev] * (w[i + 1][a] - w[i][a]);
        vl_v3_copy(out[m], w[0]);
    }
}

/* dst = src restricted to [t0, t1] along axis (0 u, 1 v, 2 w). */
static void restrict_net(vlp_net dst, vlp_net src, int axis, double t0, double t1)
{
    for (int x = 0; x < 4; x++)
        for (int y = 0; y < 4; y++) {
            const double *in[4];
            double *out[4];
            for (int m = 0; m < 4; m++) {
                int idx[3];
                idx[axis] = m;
                idx[(axis + 1) % 3] = x;
                idx[(axis + 2) % 3] = y;
                in[m] = src[idx[0]][idx[1]][idx[2]];
                out[m] = dst[idx[0]][idx[1]][idx[2]];
            }
            restrict_cubic(in, t0, t1, out);
        }
}

/* Bounds of every cell's image (steps 1-2 of the notes), one axis after the
 * other so each restriction is shared by the cells that need it. */
static void cell_boxes(const vls_ffd *d, struct vlp_ffd_grid *g)
{
    const int n = g->n;
    vlp_net all, nu, nuv, nuvw;
    memcpy(all, d->c, sizeof all);
    for (int a = 0; a < n; a++) {
        restrict_net(nu, all, 0, (double)a / n, (double)(a + 1) / n);
        for (int b = 0; b < n; b++) {
            restrict_net(nuv, nu, 1, (double)b / n, (double)(b + 1) / n);
            for (int c = 0; c < n; c++) {
                restrict_net(nuvw, nuv, 2, (double)c / n, (double)(c + 1) / n);
                double *box = g->box[a + n * (b + n * c)];
                for (int e = 0; e < 3; e++) {
                    box[e] = HUGE_VAL;
                    box[e + 3] = -HUGE_VAL;
                }
                const double *pt = &nuvw[0][0][0][0];
                for (int m = 0; m < 64; m++, pt += 3)
                    for (int e = 0; e < 3; e++) {
                        box[e] = fmin(box[e], pt[e]);
                        box[e + 3] = fmax(box[e + 3], pt[e]);
                    }
            }
        }
    }
}

/* The bins a cell's box overlaps, per axis [b0, b1]. */
static void bin_range(const struct vlp_ffd_grid *g, const double *box, int b0[3], int b1[3])
{
    for (int e = 0; e < 3; e++) {
        double lo = (box[e] - g->lo[e]) / g->bin[e];
        double hi = (box[e + 3] - g->lo[e]) / g->bin[e];
        b0[e] = (int)vl_clamp(floor(lo), 0, g->nb[e] - 1);
        b1[e] = (int)vl_clamp(floor(hi), 0, g->nb[e] - 1);
    }
}

static size_t bin_index(const struct vlp_ffd_grid *g, int x, int y, int z)
{
    return (size_t)x + (size_t)g->nb[0] * ((size_t)y + (size_t)g->nb[1] * (size_t)z);
}

void vlp_ffd_release(vls_ffd *d)
{
    struct vlp_ffd_grid *g = d->grid;
    if (!g)
        return;
    vl_free(g->box);
    vl_free(g->start);
    vl_free(g->list);
    vl_free(g);
    d->grid = NULL;
}

int vlp_ffd_prepare(vls_ffd *d)
{
    vlp_ffd_release(d);
    struct vlp_ffd_grid *g = vl_calloc(1, sizeof *g);
    if (!g)
        return 0;
    d->grid = g;
    g->n = d->cells < VLP_FFD_MINCELLS ? VLP_FFD_MINCELLS
         : d->cells > VLP_FFD_MAXCELLS ? VLP_FFD_MAXCELLS : d->cells;
    const int n = g->n, ncells = n * n * n;
    if (!(g->box = vl_malloc(sizeof *g->box * (size_t)ncells)))
        goto fail;
    cell_boxes(d, g);

    /* the deformed box, and the tolerance relative to its size */
    double size = 0;
    for (int e = 0; e < 3; e++) {
        g->lo[e] = HUGE_VAL;
        g->hi[e] = -HUGE_VAL;
        for (int c = 0; c < ncells; c++) {
            g->lo[e] = fmin(g->lo[e], g->box[c][e]);
            g->hi[e] = fmax(g->hi[e], g->box[c][e + 3]);
        }
        size = fmax(size, g->hi[e] - g->lo[e]);
    }
    g->tol = VLP_FFD_TOL * (size > 0 ? size : 1);
    for (int c = 0; c < ncells; c++)
        for (int e = 0; e < 3; e++) {
            g->box[c][e] -= g->tol;
            g->box[c][e + 3] += g->tol;
        }
    for (int e = 0; e < 3; e++) {
        g->lo[e] -= g->tol;
        g->hi[e] += g->tol;
        double ext = g->hi[e] - g->lo[e];
        /* an axis the deformation flattens gets one bin */
        g->nb[e] = ext > 2 * g->tol ? n : 1;
        /* ext is 0 when the axis is flat at a coordinate so large that the
         * tolerance is lost in rounding (1e150 + tol == 1e150): a bin of 0
         * would make every bin index 0/0 (fuzz finding 12); with its one
         * bin any positive size serves */
        g->bin[e] = ext > 0 ? ext / g->nb[e] : 1;
    }

    /* bins: count the cells of each, then list them in cell order */
    size_t nbins = (size_t)g->nb[0] * g->nb[1] * g->nb[2], total = 0;
    if (!(g->start = vl_calloc(nbins + 1, sizeof *g->start)))
        goto fail;
    for (int c = 0; c < ncells; c++) {
        int b0[3], b1[3];
        bin_range(g, g->box[c], b0, b1);
        for (int z = b0[2]; z <= b1[2]; z++)
            for (int y = b0[1]; y <= b1[1]; y++)
                for (int x = b0[0]; x <= b1[0]; x++) {
                    g->start[bin_index(g, x, y, z) + 1]++;
                    total++;
                }
    }
    for (size_t b = 0; b < nbins; b++)
        g->start[b + 1] += g->start[b];
    if (!(g->list = vl_malloc(sizeof *g->list * (total ? total : 1))))
        goto fail;
    int *fill = vl_malloc(sizeof *fill * nbins);
    if (!fill)
        goto fail;
    memcpy(fill, g->start, sizeof *fill * nbins);
    for (int c = 0; c < ncells; c++) {
        int b0[3], b1[3];
        bin_range(g, g->box[c], b0, b1);
        for (int z = b0[2]; z <= b1[2]; z++)
            for (int y = b0[1]; y <= b1[1]; y++)
                for (int x = b0[0]; x <= b1[0]; x++)
                    g->list[fill[bin_index(g, x, y, z)]++] = c;
    }
    vl_free(fill);
    return 1;
fail:
    vlp_ffd_release(d);
    return 0;
}

/* ---- inversion ------------------------------------------------------------------ */

/* Solve J x = b (Cramer); 0 when J is singular to working precision. */
static int solve3(double J[3][3], const double b[3], double x[3])
{
    double c0[3] = {J[0][0], J[1][0], J[2][0]}, c1[3] = {J[0][1], J[1][1], J[2][1]},
           c2[3] = {J[0][2], J[1][2], J[2][2]}, t[3];
    vl_v3_cross(t, c1, c2);
    double det = vl_v3_dot(c0, t);
    double scale = vl_v3_len(c0) * vl_v3_len(c1) * vl_v3_len(c2);
    if (!(fabs(det) > 1e-14 * scale))
        return 0;
    x[0] = vl_v3_dot(b, t) / det;
    vl_v3_cross(t, c2, c0);
    x[1] = vl_v3_dot(b, t) / det;
    vl_v3_cross(t, c0, c1);
    x[2] = vl_v3_dot(b, t) / det;
    return 1;
}

static double residual(const vls_ffd *d, const double u[3], const double q[3], double r[3],
                       double J[3][3])
{
    double b[3];
    ffd_eval_jac(d, u, b, J);
    vl_v3_sub(r, b, q);
    return vl_v3_len(r);
}

/* Newton's method for B(u) = q in cell c (step 4 of the notes). */
static int newton_in_cell(const vls_ffd *d, const struct vlp_ffd_grid *g, int c,
                          const double q[3], double u[3])
{
    const int n = g->n;
    const int idx[3] = {c % n, (c / n) % n, c / (n * n)};
    double lo[3], hi[3], J[3][3], r[3], x[3];
    for (int e = 0; e < 3; e++) {
        lo[e] = (double)idx[e] / n;
        hi[e] = (double)(idx[e] + 1) / n;
        x[e] = 0.5 * (lo[e] + hi[e]);
    }
    const double w = 1.0 / n;
    double res = residual(d, x, q, r, J);
    for (int it = 0; it < VLP_FFD_ITERS && res > 1e-4 * g->tol; it++) {
        double step[3], neg[3], trial[3], tr[3], tJ[3][3];
        vl_v3_scale(neg, r, -1);
        if (!solve3(J, neg, step))
            break;
        double h = 1, tres = HUGE_VAL;
        for (int half = 0; half < 10; half++, h *= 0.5) {
            vl_v3_madd(trial, x, step, h);
            tres = residual(d, trial, q, tr, tJ);
            if (tres < res)
                break;
        }
        if (!(tres < res))
            break;   /* no step reduces the residual: as close as it gets */
        vl_v3_copy(x, trial);
        vl_v3_copy(r, tr);
        memcpy(J, tJ, sizeof J[0] * 3);
        res = tres;
        for (int e = 0; e < 3; e++)
            if (x[e] < lo[e] - w || x[e] > hi[e] + w)
                return 0;   /* the solution, if any, is another cell's */
    }
    if (!(res <= g->tol))
        return 0;
    for (int e = 0; e < 3; e++)
        if (x[e] < lo[e] - VLP_FFD_UTOL || x[e] > hi[e] + VLP_FFD_UTOL)
            return 0;
    for (int e = 0; e < 3; e++)
        u[e] = vl_clamp(x[e], 0, 1);
    return 1;
}

int vlp_ffd_invert(const vls_ffd *d, const double q[3], double u[3])
{
    const struct vlp_ffd_grid *g = d->grid;
    double p[3];
    /* no grid: its object's preparation ran out of memory (vlEnd said so);
     * nothing is inside rather than a crash at render time */
    if (!g)
        return 0;
    vl_v3_copy(p, q);   /* u may be q (the evaluator inverts in place) */
    int bin[3];
    for (int e = 0; e < 3; e++) {
        if (!(p[e] >= g->lo[e] && p[e] <= g->hi[e]))
            return 0;
        bin[e] = (int)vl_clamp(floor((p[e] - g->lo[e]) / g->bin[e]), 0, g->nb[e] - 1);
    }
    size_t b = bin_index(g, bin[0], bin[1], bin[2]);
    for (int i = g->start[b]; i < g->start[b + 1]; i++) {
        int c = g->list[i];
        const double *box = g->box[c];
        if (p[0] < box[0] || p[0] > box[3] || p[1] < box[1] || p[1] > box[4] ||
            p[2] < box[2] || p[2] > box[5])
            continue;
        if (newton_in_cell(d, g, c, p, u))
            return 1;
    }
    return 0;
}
