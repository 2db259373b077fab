/*
 * clip.c - a ray against an object: the exact interval in object space,
 * where the region [dlo, dhi] is a box even when the object is rotated.
 * An affine map keeps the ray parameter, so t is the same world distance
 * in both spaces.  Every ray of a render passes here: one division per
 * axis.  A slab test on the world box first would reject no ray the
 * object-space test keeps, and costs more than taking the ray to object
 * space (2% of the canonical renders' time).
 */
#include <math.h>

#include "render/trace.h"

/* Narrow [*t0, *t1] to the part of o + t d inside [lo, hi]; record the
 * faces that set the ends (axis, + 3 for the upper face). */
static int slab(const double o[3], const double d[3], const double lo[3], const double hi[3],
                double *t0, double *t1, int *fin, int *fout)
{
    double a = *t0, b = *t1;
    int fa = -1, fb = -1;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k])
                return 0;
            continue;
        }
        double inv = 1 / d[k], ta = (lo[k] - o[k]) * inv, tb = (hi[k] - o[k]) * inv;
        int na = k, nb = k + 3;
        if (ta > tb) {
            double t = ta;
            ta = tb;
            tb = t;
            na = k + 3;
            nb = k;
        }
        if (ta > a) {
            a = ta;
            fa = na;
        }
        if (tb < b) {
            b = tb;
            fb = nb;
        }
    }
    if (!(a < b))
        return 0;
    *t0 = a;
    *t1 = b;
    if (fin)
        *fin = fa;
    if (fout)
        *fout = fb;
    return 1;
}

int vlr_clip(const vls_object *o, const vlr_ray *r, double *t0, double *t1, int *fin, int *fout)
{
    /* A ray without a finite direction (NaN from a bend through NaN
     * fields, a camera past the range of doubles) or origin is a miss:
     * the slab test would keep all of [0, tmax) for it, and a march along
     * it would never leave the object (fuzz bug 8). */
    if (!vl_v3_finite(r->d) || !vl_v3_finite(r->o) || (r->d[0] == 0 && r->d[1] == 0 && r->d[2] == 0))
        return 0;
    double a = 0, b = r->tmax, oo[3], od[3];
    vl_mat_point(oo, &o->inv, r->o);
    vl_mat_dir(od, &o->inv, r->d);
    if (!slab(oo, od, o->dlo, o->dhi, &a, &b, fin, fout) || !isfinite(b))
        return 0;                       /* no end: nothing a march could finish */
    *t0 = a;
    *t1 = b;
    return 1;
}

void vlr_face_normal(const vls_object *o, int f, double n[3])
{
    double no[3] = {0, 0, 0};
    no[f % 3] = f < 3 ? -1 : 1;
    vl_mat_dir_t(n, &o->inv, no);
}
