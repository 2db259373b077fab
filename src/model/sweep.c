/*
 * sweep.c - image-swept volumes and projective textures: trajectories
 * (vlTrajectory), the rotational sweep (vlLathe), sweeps along a
 * trajectory (vlSweep), texture projections (vlTexture) and the inverse
 * rays vlRenderTexture casts.
 *
 * Every per-sample function here is pure arithmetic on read-only data: no
 * allocation, no locks, no mutable globals (the trajectory's search table
 * is built once by vlp_trajectory_make).
 *
 * Templates.  A template is read through the op's filter with vld_sample
 * at (u, v, w) in the unit domain (API.md semantics 12: v = 1 is the top
 * row of an image file).  Where (u, v, w) falls outside [0,1]^3 the op
 * reads 0 -- the template's absence, never normalised; elsewhere the value
 * is normalised when the op says so (vld_normalise).  A 2D template
 * (Z = 1) reads the same at every w.  For vlLathe and vlSweep a volume
 * template is the chapter's 3D extension of image-swept volumes (8.6.4):
 * its z axis runs round the lathe or along the trajectory.  vlTexture
 * projects a volume's first z slice (w = 1/(2Z), API.md vlTexture).
 *
 * ---- Trajectories ------------------------------------------------------
 * Points are in object space (the unit domain).  Data layouts and the curve
 * C(tau), tau in [0,1]:
 *   VL_LINE     a, b (6 values): C = a + tau (b - a); a != b.
 *   VL_CIRCLE   c, n, r (7): C = c + r (cos 2 pi tau e1 + sin 2 pi tau e2),
 *               n != 0, r > 0; e1 is the coordinate axis least aligned with
 *               n (x before y before z on ties) made orthogonal to n, and
 *               e2 = n x e1 (n, e1, e2 unit).
 *   VL_BEZIER2  P0, P1, P2 (9): the quadratic Bezier curve.
 *   VL_BEZIER3  P0 .. P3 (12): the cubic Bezier curve.
 *   VL_BSPLINE  m, then P0 .. P(m-1) (1 + 3m values), m an integer >= 4:
 *               the uniform cubic B-spline, m - 3 pieces of equal parameter
 *               length.  It runs from (P0 + 4 P1 + P2)/6 to
 *               (P(m-3) + 4 P(m-2) + P(m-1))/6 (repeat an end point three
 *               times to end there); evenly spaced collinear control points
 *               give the line from P1 to P(m-2) at uniform speed.
 * The t the scale and up functions receive is the fraction s in [0,1] of
 * the curve's length travelled (s = tau for lines and circles; Bezier and
 * B-spline lengths are measured along a table of 64 (BEZIER2), 128
 * (BEZIER3) or 16 per piece (BSPLINE) chords).
 *
 * Frame at s: T the unit tangent.  U: the up function's vector (the
 * function gets U preset to the default, so one that leaves it unset gives
 * the default), made orthogonal to T; where it is zero, not finite or
 * parallel to T, the default up: object y (0,1,0) made orthogonal to T, or
 * object z (0,0,1) where the curve runs along y.  H = U x T, the template's
 * horizontal axis: its right-hand side seen looking along the curve with U
 * up (T = +z, U = +y gives H = +x, so a template swept along z reads
 * upright, unmirrored from the default camera).  Scale S: preset (1,1),
 * then the scale function's; S[0] scales along H, S[1] along U; a scale
 * of 0 (or not finite) sweeps nothing there.
 *
 * vlSweep: a sample p takes the point C(tau) of the curve nearest to it, so
 * that p lies in the curve's normal plane there; points beyond the ends of
 * the curve (in no normal plane) read 0.  With d = p - C(tau):
 *   u = 1/2 + d.H / S[0],  v = 1/2 + d.U / S[1],  w = s:
 * the template is centred on the curve and spans one object unit along each
 * frame axis at scale (1,1) (swept along the line (1/2,1/2,0)-(1/2,1/2,1) it
 * fills every z slice of the domain exactly).  Nearest points: lines and
 * circles in closed form; Bezier curves and B-splines from a table of
 * chords (in groups of 8 skipped by a bounding sphere): the local minima of
 * the polyline's distance that come within the table's slack of the
 * nearest chord (at most 4, nearest first) are each refined by Newton's
 * method on (C - p).C' = 0 inside a bracket of a chord either side
 * (bisection when a step leaves it), and the nearest result wins, ties to
 * the smaller tau.
 *
 * vlLathe: the axis is the vertical line x = z = 1/2; r is p's distance
 * from it.  The template's right-hand edge (u = 1) lies at distance gap
 * from the axis (chapter 8.6.4) and its left-hand edge at gap + 1/2:
 *   u = 1 - 2 (r - gap),  v = y,  w = theta / 2 pi,
 * so the object's front view (looking along +z) shows the template
 * upright to the left of the axis, and it turns clockwise seen from above:
 * theta in [0, 2 pi) runs from -x (theta 0) towards +z.  The template's
 * size does not depend on gap: it covers radii [gap, gap + 1/2] and the
 * full height.
 *
 * vlTexture (c = (1/2,1/2,1/2) the centre, d = p - c).  Planes: a parallel
 * projection along one axis; the image reads upright and unmirrored seen
 * from outside that face (side faces with y up, the top and bottom faces
 * as the front camera tilted onto them):
 *   VL_PLANEX1 left face x = 0:    u = 1 - z, v = y
 *   VL_PLANEX2 right face x = 1:   u = z,     v = y
 *   VL_PLANEY1 bottom face y = 0:  u = x,     v = 1 - z
 *   VL_PLANEY2 top face y = 1:     u = x,     v = z
 *   VL_PLANEZ1 front face z = 0:   u = x,     v = y
 *   VL_PLANEZ2 back face z = 1:    u = 1 - x, v = y
 * VL_CYLINDRICAL: radially from the vertical axis through c,
 *   u = 1/2 + atan2(d.x, -d.z) / 2 pi, v = y
 * (the front, -z, at u = 1/2, +x at 3/4, the seam at the back).
 * VL_SPHERICAL: radially from c, longitude as the cylinder's and latitude
 *   v = 1/2 + asin(d.y / |d|) / pi (v = 0 at the bottom pole, 1 at the
 *   top); the centre itself reads (1/2, 1/2).
 * VL_BOX: radially from c onto the unit cube: the face is that of the
 *   largest |d| component (x before y before z on ties, negative side
 *   the 1 face), the face point c + d / (2 |d_max|) gets that plane's
 *   (uf, vf), and the image is an atlas of six cells, 3 across, 2 down:
 *     top half    X1 (left)  | Z1 (front)  | X2 (right)
 *     bottom half Z2 (back)  | Y1 (bottom) | Y2 (top)
 *   u = (column + uf) / 3, v = (row + vf) / 2 (row 1 the top half),
 *   kept half a texel inside the cell so that no filter but the cubic
 *   reads a neighbouring cell.  The upper row is one continuous panorama
 *   left - front - right.
 * Outside the domain (vlBoundary, spatial transfer functions) the same
 * formulas hold; (u, v) outside [0,1] reads 0.
 */
#include <limits.h>
#include <math.h>
#include <string.h>

#include "api/api.h"
#include "model/eval.h"
#include "model/sweep.h"

#define PI 3.14159265358979323846
#define CHUNK 8                       /* chords per bounding sphere of the table */

/* Run a trajectory's scale or up function in the API's "other callback"
 * place, keeping the caller's error flag (as eval.c does for field
 * functions). */
#define TRAJ_CALLBACK(call)                                                     \
    do {                                                                        \
        vla_thread saved_ = vla_tls;                                            \
        vla_tls.place = VLA_OTHERCB;                                            \
        call;                                                                   \
        vla_tls = saved_;                                                       \
    } while (0)

/* ---- curves ------------------------------------------------------------- */

/* The circle's unit normal and in-plane axes e1, e2 (see the top). */
static void circle_basis(const double *data, double n[3], double e1[3], double e2[3])
{
    vl_v3_copy(n, data + 3);
    vl_v3_normalize(n);
    int a = 0;
    for (int i = 1; i < 3; i++)
        if (fabs(n[i]) < fabs(n[a]))
            a = i;
    double axis[3] = {0, 0, 0};
    axis[a] = 1;
    vl_v3_madd(e1, axis, n, -n[a]);
    vl_v3_normalize(e1);
    vl_v3_cross(e2, n, e1);
}

/* C(tau) and its first two derivatives with respect to tau (d1, d2 may be
 * NULL). */
static void curve_eval(const vls_trajectory *t, double tau, double c[3], double d1[3], double d2[3])
{
    const double *P = t->data;
    double w[4], w1[4], w2[4];        /* weights of the control points */
    int np, first = 0;
    double k = 1;                     /* d(local parameter)/d(tau) */
    switch (t->type) {
    case VL_LINE:
        for (int i = 0; i < 3; i++) {
            c[i] = P[i] + tau * (P[3 + i] - P[i]);
            if (d1) d1[i] = P[3 + i] - P[i];
            if (d2) d2[i] = 0;
        }
        return;
    case VL_CIRCLE: {
        double n[3], e1[3], e2[3], r = P[6], a = 2 * PI * tau;
        double ca = cos(a), sa = sin(a);
        circle_basis(P, n, e1, e2);
        for (int i = 0; i < 3; i++) {
            c[i] = P[i] + r * (ca * e1[i] + sa * e2[i]);
            if (d1) d1[i] = 2 * PI * r * (ca * e2[i] - sa * e1[i]);
            if (d2) d2[i] = -4 * PI * PI * r * (ca * e1[i] + sa * e2[i]);
        }
        return;
    }
    case VL_BEZIER2: {
        double s = tau, r = 1 - s;
        np = 3;
        w[0] = r * r, w[1] = 2 * s * r, w[2] = s * s;
        w1[0] = -2 * r, w1[1] = 2 - 4 * s, w1[2] = 2 * s;
        w2[0] = 2, w2[1] = -4, w2[2] = 2;
        break;
    }
    case VL_BEZIER3: {
        double s = tau, r = 1 - s;
        np = 4;
        w[0] = r * r * r, w[1] = 3 * s * r * r, w[2] = 3 * s * s * r, w[3] = s * s * s;
        w1[0] = -3 * r * r, w1[1] = 3 * r * r - 6 * s * r, w1[2] = 6 * s * r - 3 * s * s, w1[3] = 3 * s * s;
        w2[0] = 6 * r, w2[1] = 18 * s - 12, w2[2] = 6 - 18 * s, w2[3] = 6 * s;
        break;
    }
    default: {                        /* VL_BSPLINE: P[0] is m */
        int pieces = (int)P[0] - 3;
        double x = tau * pieces;
        first = (int)floor(x);
        if (first < 0) first = 0;
        if (first > pieces - 1) first = pieces - 1;
        double s = x - first, r = 1 - s;
        P += 1;
        np = 4;
        k = pieces;
        w[0] = r * r * r / 6, w[1] = (3 * s * s * s - 6 * s * s + 4) / 6;
        w[2] = (-3 * s * s * s + 3 * s * s + 3 * s + 1) / 6, w[3] = s * s * s / 6;
        w1[0] = -r * r / 2, w1[1] = (3 * s * s - 4 * s) / 2;
        w1[2] = (-3 * s * s + 2 * s + 1) / 2, w1[3] = s * s / 2;
        w2[0] = r, w2[1] = 3 * s - 2, w2[2] = 1 - 3 * s, w2[3] = s;
        break;
    }
    }
    for (int i = 0; i < 3; i++) {
        double a = 0, b = 0, e = 0;
        for (int j = 0; j < np; j++) {
            double q = P[3 * (first + j) + i];
            a += w[j] * q, b += w1[j] * q, e += w2[j] * q;
        }
        c[i] = a;
        if (d1) d1[i] = k * b;
        if (d2) d2[i] = k * k * e;
    }
}

/* The unit tangent at tau: the derivative's direction, or where the curve
 * stands still (a Bezier curve with coincident control points) the
 * direction of a small chord across tau; zero if that is 0 too. */
static void curve_tangent(const vls_trajectory *t, double tau, double T[3])
{
    double c[3];
    curve_eval(t, tau, c, T, NULL);
    if (vl_v3_normalize(T) > 1e-12)
        return;
    double a[3], b[3], h = 1e-5;
    curve_eval(t, fmax(tau - h, 0), a, NULL, NULL);
    curve_eval(t, fmin(tau + h, 1), b, NULL, NULL);
    vl_v3_sub(T, b, a);
    if (!(vl_v3_normalize(T) > 1e-15))
        vl_v3_set(T, 0, 0, 0);
}

void vlp_curve_point(const vls_trajectory *t, double tau, double c[3], double tangent[3])
{
    curve_eval(t, tau, c, NULL, NULL);
    if (tangent)
        curve_tangent(t, tau, tangent);
}

/* ---- the search table of Bezier curves and B-splines ----------------------
 * tab holds n_tab samples C(i / (n_tab - 1)): first their points (3 n_tab
 * values), then the polyline length from the start to each sample (n_tab),
 * then per group of CHUNK chords a bounding sphere: centre and radius (4),
 * then twice the largest distance between a chord's midpoint and the
 * curve's point halfway along it (1): how much nearer the curve may be
 * than the polyline. */

static int has_table(vlenum type) { return type == VL_BEZIER2 || type == VL_BEZIER3 || type == VL_BSPLINE; }

static int table_chunks(int n_tab) { return (n_tab - 2) / CHUNK + 1; }

static size_t table_size(int n_tab) { return 4 * (size_t)n_tab + 4 * (size_t)table_chunks(n_tab) + 1; }

static void table_build(vls_trajectory *t)
{
    int n = t->n_tab, segs = n - 1;
    double *pt = t->tab, *len = pt + 3 * (size_t)n, *sph = len + n;
    double *slack = sph + 4 * (size_t)table_chunks(n);
    for (int i = 0; i < n; i++)
        curve_eval(t, (double)i / segs, pt + 3 * (size_t)i, NULL, NULL);
    len[0] = 0;
    *slack = 0;
    for (int i = 1; i < n; i++) {
        double d[3], mid[3];
        vl_v3_sub(d, pt + 3 * (size_t)i, pt + 3 * (size_t)(i - 1));
        len[i] = len[i - 1] + vl_v3_len(d);
        curve_eval(t, (i - 0.5) / segs, mid, NULL, NULL);
        vl_v3_madd(mid, mid, pt + 3 * (size_t)(i - 1), -1);
        vl_v3_madd(mid, mid, d, -0.5);
        *slack = fmax(*slack, 2 * vl_v3_len(mid));
    }
    for (int c = 0; c < table_chunks(n); c++) {
        int a = c * CHUNK, b = a + CHUNK < segs ? a + CHUNK : segs;
        double lo[3], hi[3];
        vl_v3_copy(lo, pt + 3 * (size_t)a);
        vl_v3_copy(hi, lo);
        for (int i = a + 1; i <= b; i++)
            for (int j = 0; j < 3; j++) {
                lo[j] = fmin(lo[j], pt[3 * (size_t)i + j]);
                hi[j] = fmax(hi[j], pt[3 * (size_t)i + j]);
            }
        double *s = sph + 4 * (size_t)c, r = 0;
        for (int j = 0; j < 3; j++)
            s[j] = (lo[j] + hi[j]) / 2;
        for (int i = a; i <= b; i++) {
            double d[3];
            vl_v3_sub(d, pt + 3 * (size_t)i, s);
            r = fmax(r, vl_v3_len(d));
        }
        s[3] = r;
    }
}

/* Distance from p to chord i of the table; *f the nearest point's place
 * along the chord (0 at sample i, 1 at sample i + 1). */
static double chord_dist(const double *pt, int i, const double p[3], double *f)
{
    const double *q0 = pt + 3 * (size_t)i, *q1 = q0 + 3;
    double e[3], pq[3];
    vl_v3_sub(e, q1, q0);
    vl_v3_sub(pq, p, q0);
    double ee = vl_v3_dot(e, e);
    *f = ee > 0 ? vl_clamp(vl_v3_dot(pq, e) / ee, 0, 1) : 0;
    vl_v3_madd(pq, pq, e, -*f);
    return vl_v3_len(pq);
}

/* Lower bound of the distance from p to the chords of chunk c. */
static double chunk_gap(const double *sph, int c, const double p[3])
{
    const double *s = sph + 4 * (size_t)c;
    double d[3];
    vl_v3_sub(d, p, s);
    return vl_v3_len(d) - s[3];
}

#define NCAND 4                       /* local minima of the polyline refined */

/* Starting points for the refinement: the parameters of up to NCAND local
 * minima of the polyline's distance to p that may hide the curve's nearest
 * point (no farther than the nearest chord plus the table's slack),
 * nearest first.  Returns how many (at least 1). */
static int table_candidates(const vls_trajectory *t, const double p[3], double tau[NCAND])
{
    int n = t->n_tab, segs = n - 1, nch = table_chunks(n);
    const double *pt = t->tab, *sph = pt + 4 * (size_t)n;
    double slack = sph[4 * (size_t)nch], best = INFINITY, best_tau = 0, f;
    /* pass 1: the nearest chord, skipping chunks that cannot beat it */
    for (int c = 0; c < nch; c++) {
        if (chunk_gap(sph, c, p) >= best)
            continue;
        int a = c * CHUNK, b = a + CHUNK < segs ? a + CHUNK : segs;
        for (int i = a; i < b; i++) {
            double dd = chord_dist(pt, i, p, &f);
            if (dd < best)
                best = dd, best_tau = (i + f) / segs;
        }
    }
    /* pass 2: the local minima within the slack; a minimum at a sample is
     * taken from the chord after it (f = 0 there, f = 1 on the one before) */
    double limit = best + slack + 1e-12, dist[NCAND];
    int k = 0;
    double prev_f = 1;
    for (int c = 0; c < nch; c++) {
        int a = c * CHUNK, b = a + CHUNK < segs ? a + CHUNK : segs;
        if (chunk_gap(sph, c, p) > limit) {
            prev_f = 0;
            continue;
        }
        for (int i = a; i < b; i++) {
            double dd = chord_dist(pt, i, p, &f);
            int minimum = (f > 0 && f < 1) || (f == 0 && prev_f == 1) || (f == 1 && i == segs - 1);
            prev_f = f;
            if (!minimum || dd > limit)
                continue;
            int j = k < NCAND ? k++ : NCAND;
            while (j > 0 && dist[j - 1] > dd) {
                if (j < NCAND)
                    dist[j] = dist[j - 1], tau[j] = tau[j - 1];
                j--;
            }
            if (j < NCAND)
                dist[j] = dd, tau[j] = (i + f) / segs;
        }
    }
    /* rounding can hide the nearest chord's minimum from the tests above */
    if (k == 0)
        tau[k++] = best_tau;
    return k;
}

static double dist2(const vls_trajectory *t, double tau, const double p[3])
{
    double c[3];
    curve_eval(t, tau, c, NULL, NULL);
    vl_v3_sub(c, c, p);
    return vl_v3_dot(c, c);
}

/* The local minimum of the distance from p to the curve near tau0 (within a
 * chord either side): Newton on g(tau) = (C - p).C' = 0, g' = |C'|^2 +
 * (C - p).C'', kept inside a bracket that g's sign narrows (g > 0: the
 * minimum lies at smaller tau), bisecting when a step leaves it. */
static double refine(const vls_trajectory *t, const double p[3], double tau0)
{
    double c[3], d1[3], d2[3], e[3], h0 = 1.0 / (t->n_tab - 1);
    double tau = tau0, lo = fmax(0, tau0 - h0), hi = fmin(1, tau0 + h0);
    for (int it = 0; it < 60 && hi - lo > 1e-14; it++) {
        curve_eval(t, tau, c, d1, d2);
        vl_v3_sub(e, c, p);
        double g = vl_v3_dot(e, d1), h = vl_v3_dot(d1, d1) + vl_v3_dot(e, d2);
        if (g == 0)
            break;
        if (g > 0)
            hi = tau;
        else
            lo = tau;
        double next = h > 0 ? tau - g / h : (lo + hi) / 2;
        if (!(next > lo && next < hi))
            next = (lo + hi) / 2;
        if (fabs(next - tau) < 1e-15)
            break;
        tau = next;
    }
    /* a bracket that closed on an end of the curve is that end */
    if (hi - lo <= 1e-14)
        tau = lo <= 0 ? 0 : hi >= 1 ? 1 : tau;
    return dist2(t, tau, p) <= dist2(t, tau0, p) ? tau : tau0;
}

/* The curve parameter of the point of the curve nearest to p. */
static double nearest_tau(const vls_trajectory *t, const double p[3])
{
    double d[3], e[3];
    switch (t->type) {
    case VL_LINE:
        vl_v3_sub(d, t->data + 3, t->data);
        vl_v3_sub(e, p, t->data);
        return vl_clamp(vl_v3_dot(e, d) / vl_v3_dot(d, d), 0, 1);
    case VL_CIRCLE: {
        double n[3], e1[3], e2[3];
        circle_basis(t->data, n, e1, e2);
        vl_v3_sub(e, p, t->data);
        double a = atan2(vl_v3_dot(e, e2), vl_v3_dot(e, e1));
        return a < 0 ? a / (2 * PI) + 1 : a / (2 * PI);
    }
    default: {
        double start[NCAND], best = INFINITY, tau = 0;
        int k = table_candidates(t, p, start);
        for (int i = 0; i < k; i++) {
            double x = refine(t, p, start[i]), dd = dist2(t, x, p);
            if (dd < best || (dd == best && x < tau))
                best = dd, tau = x;
        }
        return tau;
    }
    }
}

/* The fraction of the curve's length travelled at tau. */
static double arc_fraction(const vls_trajectory *t, double tau)
{
    if (!has_table(t->type))
        return tau;
    int n = t->n_tab, segs = n - 1;
    const double *len = t->tab + 3 * (size_t)n;
    double x = tau * segs;
    int i = (int)x;
    if (i > segs - 1)
        i = segs - 1;
    return (len[i] + (x - i) * (len[i + 1] - len[i])) / len[segs];
}

/* u made orthogonal to the unit vector T and unit; 0 when that is
 * degenerate (u zero, not finite or along T). */
static int orthonormal(double u[3], const double T[3])
{
    double l0 = vl_v3_len(u);
    if (!(l0 > 0) || !isfinite(l0))
        return 0;
    vl_v3_madd(u, u, T, -vl_v3_dot(u, T));
    return vl_v3_normalize(u) > 1e-6 * l0;
}

/* The frame at fraction s with unit tangent T: up U and horizontal H. */
static void sweep_frame(const vls_trajectory *t, double s, const double T[3], double H[3], double U[3])
{
    vlvector up = {0, 1, 0};
    if (t->up)
        TRAJ_CALLBACK(t->up(up, s));
    vl_v3_copy(U, up);
    if (!orthonormal(U, T)) {
        vl_v3_set(U, 0, 1, 0);
        if (!orthonormal(U, T)) {
            vl_v3_set(U, 0, 0, 1);
            orthonormal(U, T);
        }
    }
    vl_v3_cross(H, U, T);
}

/* ---- creating trajectories -------------------------------------------------- */

vlenum vlp_trajectory_make(vlenum type, const double *data, void (*scale)(vlfloat s[2], vlfloat t),
                           void (*up)(vlvector u, vlfloat t), vls_trajectory **out)
{
    int n, segs = 0;
    if (!data)
        return ERR_BADPARAMS;
    switch (type) {
    case VL_LINE: n = 6; break;
    case VL_CIRCLE: n = 7; break;
    case VL_BEZIER2: n = 9; segs = 64; break;
    case VL_BEZIER3: n = 12; segs = 128; break;
    case VL_BSPLINE: {
        /* m an integer >= 4, small enough that the table's size fits an int */
        double m = data[0];
        if (!(m >= 4 && m <= (INT_MAX - 1) / 16 + 3 && m == floor(m)))
            return ERR_BADPARAMS;
        n = 1 + 3 * (int)m;
        segs = 16 * ((int)m - 3);
        break;
    }
    default:
        return ERR_BADPARAMS;
    }
    for (int i = 0; i < n; i++)
        if (!isfinite(data[i]))
            return ERR_BADPARAMS;
    if (type == VL_LINE && data[0] == data[3] && data[1] == data[4] && data[2] == data[5])
        return ERR_BADPARAMS;
    if (type == VL_CIRCLE && (vl_v3_len(data + 3) == 0 || !(data[6] > 0)))
        return ERR_BADPARAMS;

    /* one block: the copied data, then the table, so that
     * vls_trajectory_free (which frees data) frees both */
    int n_tab = segs ? segs + 1 : 0;
    size_t count = (size_t)n, bytes;
    if (n_tab)
        count += table_size(n_tab);
    if (!vl_mul_size(count, sizeof(double), &bytes))
        return ERR_INSUFFICIENTMEMORY;
    vls_trajectory *t = vl_calloc(1, sizeof *t);
    double *block = vl_malloc(bytes);
    if (!t || !block) {
        vl_free(t);
        vl_free(block);
        return ERR_INSUFFICIENTMEMORY;
    }
    memcpy(block, data, (size_t)n * sizeof *block);
    t->type = type;
    t->n = n;
    t->data = block;
    t->scale = scale;
    t->up = up;
    t->n_tab = n_tab;
    t->tab = n_tab ? block + n : NULL;
    if (n_tab) {
        /* a curve of no length (but rounding) has no tangent to sweep along */
        double size = 0;
        for (int i = type == VL_BSPLINE; i < n; i++)
            size = fmax(size, fabs(data[i]));
        table_build(t);
        if (!(t->tab[4 * (size_t)n_tab - 1] > 1e-12 * (1 + size))) {
            vls_trajectory_free(t);
            return ERR_BADPARAMS;
        }
    }
    *out = t;
    return ERR_OK;
}

/* ---- template lookups ------------------------------------------------------ */

/* The op's template at (u, v, w): 0 outside [0,1]^3, else filtered and
 * normalised as the op says. */
static double template_at(const vlp_op *op, double u, double v, double w)
{
    if (!(u >= 0 && u <= 1 && v >= 0 && v <= 1 && w >= 0 && w <= 1))
        return 0;
    double q[3] = {u, v, w};
    double x = vld_sample(op->ds, &op->filter, q);
    return op->normalise ? vld_normalise(op->ds, x) : x;
}

double vlp_sweep_value(const vlp_op *op, const double p[3])
{
    const vls_trajectory *t = op->traj;
    double tau = nearest_tau(t, p), c[3], T[3], d[3], H[3], U[3];
    vlp_curve_point(t, tau, c, T);
    vl_v3_sub(d, p, c);
    /* beyond an end: p is in no normal plane of the curve */
    if (vl_v3_dot(T, T) == 0 || fabs(vl_v3_dot(d, T)) > 1e-9)
        return 0;
    double s = arc_fraction(t, tau);
    sweep_frame(t, s, T, H, U);
    vlfloat S[2] = {1, 1};
    if (t->scale)
        TRAJ_CALLBACK(t->scale(S, s));
    if (!(fabs(S[0]) > 1e-12 && fabs(S[1]) > 1e-12 && isfinite(S[0]) && isfinite(S[1])))
        return 0;
    return template_at(op, 0.5 + vl_v3_dot(d, H) / S[0], 0.5 + vl_v3_dot(d, U) / S[1], s);
}

double vlp_lathe_value(const vlp_op *op, const double p[3])
{
    double dx = p[0] - 0.5, dz = p[2] - 0.5;
    double theta = atan2(dz, 0.5 - p[0]);
    if (theta < 0)
        theta += 2 * PI;
    return template_at(op, 1 - 2 * (hypot(dx, dz) - op->gap), p[1], theta / (2 * PI));
}

/* ---- texture projections --------------------------------------------------- */

/* (u, v) of point q under the planar projection of face `face`
 * (VL_PLANEX1 .. VL_PLANEZ2). */
static void plane_uv(vlenum face, const double q[3], double *u, double *v)
{
    switch (face) {
    case VL_PLANEX1: *u = 1 - q[2], *v = q[1]; break;
    case VL_PLANEX2: *u = q[2], *v = q[1]; break;
    case VL_PLANEY1: *u = q[0], *v = 1 - q[2]; break;
    case VL_PLANEY2: *u = q[0], *v = q[2]; break;
    case VL_PLANEZ1: *u = q[0], *v = q[1]; break;
    default: *u = 1 - q[0], *v = q[1]; break;   /* VL_PLANEZ2 */
    }
}

/* The point of face `face` (on the unit cube) with planar coordinates
 * (u, v), and the inward axis direction. */
static void plane_point(vlenum face, double u, double v, double q[3], double dir[3])
{
    switch (face) {
    case VL_PLANEX1: vl_v3_set(q, 0, v, 1 - u), vl_v3_set(dir, 1, 0, 0); break;
    case VL_PLANEX2: vl_v3_set(q, 1, v, u), vl_v3_set(dir, -1, 0, 0); break;
    case VL_PLANEY1: vl_v3_set(q, u, 0, 1 - v), vl_v3_set(dir, 0, 1, 0); break;
    case VL_PLANEY2: vl_v3_set(q, u, 1, v), vl_v3_set(dir, 0, -1, 0); break;
    case VL_PLANEZ1: vl_v3_set(q, u, v, 0), vl_v3_set(dir, 0, 0, 1); break;
    default: vl_v3_set(q, 1 - u, v, 1), vl_v3_set(dir, 0, 0, -1); break;
    }
}

/* The atlas cell of a box face: column 0..2 and row (1 the top half). */
static void box_cell(vlenum face, int *col, int *row)
{
    static const int cols[6] = {0, 2, 1, 2, 1, 0};     /* X1 X2 Y1 Y2 Z1 Z2 */
    static const int rows[6] = {1, 1, 0, 0, 1, 0};
    *col = cols[face - VL_PLANEX1];
    *row = rows[face - VL_PLANEX1];
}

/* x clamped to [lo, hi] when that range is not empty. */
static double clamp_if(double x, double lo, double hi) { return lo <= hi ? vl_clamp(x, lo, hi) : x; }

double vlp_texture_value(const vlp_op *op, const double p[3])
{
    const int *dim = op->ds->store->dim;
    double w = 0.5 / dim[2], u, v;
    double dx = p[0] - 0.5, dy = p[1] - 0.5, dz = p[2] - 0.5;
    switch (op->tex) {
    case VL_SPHERICAL: {
        double r = sqrt(dx * dx + dy * dy + dz * dz);
        u = 0.5 + atan2(dx, 0.5 - p[2]) / (2 * PI);
        v = r > 0 ? 0.5 + asin(vl_clamp(dy / r, -1, 1)) / PI : 0.5;
        break;
    }
    case VL_CYLINDRICAL:
        u = 0.5 + atan2(dx, 0.5 - p[2]) / (2 * PI);
        v = p[1];
        break;
    case VL_BOX: {
        double d[3] = {dx, dy, dz}, q[3];
        int a = 0;
        for (int i = 1; i < 3; i++)
            if (fabs(d[i]) > fabs(d[a]))
                a = i;
        vlenum face = (vlenum)(VL_PLANEX1 + 2 * a + (d[a] > 0));
        double k = d[a] != 0 ? 0.5 / fabs(d[a]) : 0;
        for (int i = 0; i < 3; i++)
            q[i] = 0.5 + k * d[i];
        double uf, vf;
        int col, row;
        plane_uv(face, q, &uf, &vf);
        box_cell(face, &col, &row);
        double hu = 0.5 / dim[0], hv = 0.5 / dim[1];
        u = clamp_if((col + uf) / 3, col / 3.0 + hu, (col + 1) / 3.0 - hu);
        v = clamp_if((row + vf) / 2, row / 2.0 + hv, (row + 1) / 2.0 - hv);
        break;
    }
    case VL_PLANEX1: case VL_PLANEX2: case VL_PLANEY1:
    case VL_PLANEY2: case VL_PLANEZ1: case VL_PLANEZ2:
        plane_uv(op->tex, p, &u, &v);
        break;
    default:
        return 0;
    }
    return template_at(op, u, v, w);
}

void vlp_texture_ray(vlenum type, double u, double v, double origin[3], double dir[3])
{
    double phi = 2 * PI * (u - 0.5);
    switch (type) {
    case VL_SPHERICAL: {
        double lat = PI * (v - 0.5), R = sqrt(3.0) / 2;
        double n[3] = {cos(lat) * sin(phi), sin(lat), -cos(lat) * cos(phi)};
        for (int i = 0; i < 3; i++)
            origin[i] = 0.5 + R * n[i], dir[i] = -n[i];
        return;
    }
    case VL_CYLINDRICAL: {
        double R = sqrt(2.0) / 2;
        vl_v3_set(origin, 0.5 + R * sin(phi), v, 0.5 - R * cos(phi));
        vl_v3_set(dir, -sin(phi), 0, cos(phi));
        return;
    }
    case VL_BOX: {
        int col = (int)floor(3 * u), row = v >= 0.5;
        if (col < 0) col = 0;
        if (col > 2) col = 2;
        vlenum face = VL_PLANEX1;
        for (vlenum f = VL_PLANEX1; f <= VL_PLANEZ2; f++) {
            int c, r;
            box_cell(f, &c, &r);
            if (c == col && r == row)
                face = f;
        }
        double centre[3] = {0.5, 0.5, 0.5};
        plane_point(face, 3 * u - col, 2 * v - row, origin, dir);
        vl_v3_sub(dir, centre, origin);
        vl_v3_normalize(dir);
        return;
    }
    case VL_PLANEX1: case VL_PLANEX2: case VL_PLANEY1:
    case VL_PLANEY2: case VL_PLANEZ1: case VL_PLANEZ2:
        plane_point(type, u, v, origin, dir);
        return;
    default:
        vl_v3_set(origin, 0, 0, 0);
        vl_v3_set(dir, 0, 0, 0);
        return;
    }
}
