/*
 * clip.c - a ray against an object: the slab test on the world box (a
 * quick rejection), then the exact interval in object space, where the
 * region [dlo, dhi] is a box even when the object is rotated (its world
 * box is then loose).  An affine map keeps the ray parameter, so t is the
 * same world distance in both spaces.  Every ray of a render passes here:
 * one division per axis and space, made once a frame for an orthographic
 * view's rays (vlr_clip_view).  The world test is not redundant: its box
 * is rounded, so for a ray within an ulp of a face the two tests can
 * disagree, and the world test's answer is the one the images have.
 */
#include <math.h>

#include "render/trace.h"

/* Direction d as the slabs take it: its inverses, and in object space. */
static void dir_make(const vls_object *o, const double d[3], vlr_dir *v)
{
    vl_v3_copy(v->d, d);
    vl_mat_dir(v->od, &o->inv, d);
    for (int k = 0; k < 3; k++) {
        v->dinv[k] = 1 / d[k];
        v->inv[k] = 1 / v->od[k];
    }
    v->set = 1;
}

/* Narrow [*t0, *t1] to the part of o + t d inside [lo, hi] (inv: 1 / d
 * per axis); record the faces that set the ends (axis, + 3 for the upper
 * face). */
static int slab(const double o[3], const double d[3], const double inv[3], const double lo[3],
                const double hi[3], double *t0, double *t1, int *fin, int *fout)
{
    double a = *t0, b = *t1;
    int fa = -1, fb = -1;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k])
                return 0;
            continue;
        }
        double ta = (lo[k] - o[k]) * inv[k], tb = (hi[k] - o[k]) * inv[k];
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

/* vlr_clip with ray r's direction in object space, v. */
static int clip_dir(const vls_object *o, const vlr_ray *r, const vlr_dir *v, double *t0,
                    double *t1, int *fin, int *fout)
{
    /* A ray without a finite direction (NaN from a bend through NaN
     * fields, a camera past the range of doubles) or origin is a miss:
     * the slab test would keep all of [0, tmax) for it, and a march along
     * it would never leave the object (fuzz bug 8). */
    if (!vl_v3_finite(r->d) || !vl_v3_finite(r->o) || (r->d[0] == 0 && r->d[1] == 0 && r->d[2] == 0))
        return 0;
    double a = 0, b = r->tmax, oo[3];
    if (!slab(r->o, r->d, v->dinv, o->lo, o->hi, &a, &b, NULL, NULL))
        return 0;
    vl_mat_point(oo, &o->inv, r->o);
    a = 0;
    b = r->tmax;
    if (!slab(oo, v->od, v->inv, o->dlo, o->dhi, &a, &b, fin, fout) || !isfinite(b))
        return 0;                       /* no end: nothing a march could finish */
    *t0 = a;
    *t1 = b;
    return 1;
}

int vlr_clip(const vls_object *o, const vlr_ray *r, double *t0, double *t1, int *fin, int *fout)
{
    vlr_dir v;
    dir_make(o, r->d, &v);
    return clip_dir(o, r, &v, t0, t1, fin, fout);
}

int vlr_clip_obj(const vlr_obj *ob, const vlr_ray *r, double *t0, double *t1, int *fin, int *fout)
{
    if (vlr_view_ray(ob, r))
        return clip_dir(ob->o, r, &ob->view, t0, t1, fin, fout);
    return vlr_clip(ob->o, r, t0, t1, fin, fout);
}

void vlr_clip_view(vlr_obj *ob, const double d[3]) { dir_make(ob->o, d, &ob->view); }

void vlr_face_normal(const vls_object *o, int f, double n[3])
{
    double no[3] = {0, 0, 0};
    no[f % 3] = f < 3 ? -1 : 1;
    vl_mat_dir_t(n, &o->inv, no);
}
