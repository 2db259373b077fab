/*
 * camera.c - the view (API.md semantics 8): the camera's frame, the view
 * window, and the primary ray through any point of the image.
 *
 * d = unit(lookat - vrp), u = unit(vuv made orthogonal to d), right
 * r = u x d (x right when looking along +z with y up: the world is
 * left-handed).  The window is viewport[1] tall and viewport[1] * aspect
 * wide, centred on the line of sight at `distance` from the eye
 * (perspective) or at lookat (orthographic); image point (px, py), in
 * pixels from the top left corner, is the window point
 * centre + (px/w - 1/2) ww r - (py/h - 1/2) wh u.  Perspective rays leave
 * the eye through it; orthographic rays run along d through it, starting
 * one unit (or, for a smaller sphere, its radius) before the sphere
 * bounding every object, so that nothing between the window and the eye
 * is lost.  Samples are placed from where a ray enters each object
 * (trace.c), so the start changes no picture.
 *
 * Hostile but valid cameras (API.md accepts any finite vectors, viewport
 * and aspect): the straightforward arithmetic overflows when the window or
 * the view vector exceeds about 1e154 (a squared length is infinite), and
 * an infinite or zero direction is a ray that never leaves its start --
 * the renderer would march it for ever.  So each vector is normalised
 * plainly when that is exact enough (every ordinary camera: the image is
 * bit for bit what the plain formulas give), else after scaling it by its
 * largest component; a window wider than DBL_MAX is clamped to DBL_MAX
 * (no double can tell the two apart in a direction); and a ray that still
 * has no finite unit direction and origin is made empty (tmax 0): it sees
 * the background.
 */
#include <float.h>
#include <math.h>

#include "model/fast.h"
#include "render/fast.h"

/* Normalise v, also when its squared length over- or underflows; 0 (v
 * unchanged) when it has no direction: zero, or not finite. */
static int unit3(double v[3])
{
    double l = vl_v3_len(v);
    if (isfinite(l) && l > 1e-150) {
        vl_v3_normalize(v);
        return 1;
    }
    double m = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
    if (!(m > 0) || !isfinite(m))
        return 0;
    double w[3];
    vl_v3_scale(w, v, 1 / m);
    vl_v3_normalize(w);
    vl_v3_copy(v, w);
    return 1;
}

/* Whether d is a finite unit vector. */
static int is_unit(const double d[3]) { return vl_v3_finite(d) && fabs(vl_v3_dot(d, d) - 1) < 1e-9; }

void vlr_camera_init(vlr_cam *cam, const vls_scene *s, const vlr_obj *objs, int n_objs)
{
    const vlcamera *k = &s->camera;
    cam->ortho = k->type == VL_ORTHOGRAPHIC;
    vl_v3_copy(cam->eye, k->vrp);
    vl_v3_sub(cam->d, k->lookat, k->vrp);
    if (!vl_v3_finite(cam->d))                       /* halves cannot overflow */
        for (int a = 0; a < 3; a++)
            cam->d[a] = 0.5 * k->lookat[a] - 0.5 * k->vrp[a];
    int ok = unit3(cam->d);
    vl_v3_madd(cam->u, k->vuv, cam->d, -vl_v3_dot(k->vuv, cam->d));
    if (!vl_v3_finite(cam->u)) {                      /* a huge up vector: scaled first */
        double up[3];
        vl_v3_copy(up, k->vuv);
        ok = ok && unit3(up);
        vl_v3_madd(cam->u, up, cam->d, -vl_v3_dot(up, cam->d));
    }
    ok = ok && unit3(cam->u);
    vl_v3_cross(cam->r, cam->u, cam->d);
    if (!ok)                                     /* no frame: every ray empty */
        vl_v3_set(cam->d, NAN, NAN, NAN);
    cam->unit = is_unit(cam->d);
    cam->four = cam->ortho && cam->unit && vlr_simd_ok() && !vlp_nofast("simd");
    if (cam->ortho)
        vl_v3_copy(cam->centre, k->lookat);
    else
        vl_v3_madd(cam->centre, k->vrp, cam->d, k->distance);
    cam->wh = k->viewport[1];
    cam->ww = k->viewport[1] * s->aspect;
    if (!isfinite(cam->ww))
        cam->ww = DBL_MAX;
    cam->w = s->w;
    cam->h = s->h;

    /* the sphere around the union of the objects' world boxes */
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int i = 0; i < n_objs; i++)
        for (int a = 0; a < 3; a++) {
            lo[a] = i ? fmin(lo[a], objs[i].o->lo[a]) : objs[i].o->lo[a];
            hi[a] = i ? fmax(hi[a], objs[i].o->hi[a]) : objs[i].o->hi[a];
        }
    double ext[3];
    for (int a = 0; a < 3; a++)
        cam->sc[a] = 0.5 * (lo[a] + hi[a]);
    vl_v3_sub(ext, hi, lo);
    cam->sr = 0.5 * vl_v3_len(ext);
    if (!isfinite(cam->sr)) {
        double m = fmax(ext[0], fmax(ext[1], ext[2]));
        vl_v3_scale(ext, ext, 1 / m);
        cam->sr = 0.5 * m * vl_v3_len(ext);     /* infinite only for infinite boxes */
    }
    /* a unit, or the radius of a smaller sphere: a unit before a scene a
     * few 1e-16 across, its rays' origins rounded to 1e-16, put them a
     * voxel or more off their pixels (the view map, made from the
     * window, then disagreed with the rays) */
    cam->lead = cam->sr > 0 && cam->sr < 1 ? cam->sr : 1;
}

/* Image point (px, py)'s offsets from the window's centre: a along r, b
 * along -u (rows run down). */
static void offsets(const vlr_cam *cam, double px, double py, double *a, double *b)
{
    *a = (px / cam->w - 0.5) * cam->ww;
    *b = (py / cam->h - 0.5) * cam->wh;
}

static void window(const vlr_cam *cam, double a, double b, double p[3])
{
    vl_v3_madd(p, cam->centre, cam->r, a);
    vl_v3_madd(p, p, cam->u, -b);
}

void vlr_camera_window(const vlr_cam *cam, double px, double py, double p[3])
{
    double a, b;
    offsets(cam, px, py, &a, &b);
    window(cam, a, b, p);
}

void vlr_camera_ray(const vlr_cam *cam, double px, double py, vlr_ray *r)
{
    double a, b, p[3], to[3];
    offsets(cam, px, py, &a, &b);
    window(cam, a, b, p);
    r->tmax = INFINITY;
    if (cam->ortho) {
        vl_v3_copy(r->d, cam->d);
        vl_v3_sub(to, cam->sc, p);
        vl_v3_madd(r->o, p, cam->d, vl_v3_dot(to, cam->d) - cam->sr - cam->lead);
    } else {
        vl_v3_copy(r->o, cam->eye);
        vl_v3_sub(r->d, p, cam->eye);
        vl_v3_normalize(r->d);
        if (!is_unit(r->d)) {
            /* p - eye = (centre - eye) + a r - b u, each term scaled by
             * the largest so that none overflows */
            double c[3];
            vl_v3_sub(c, cam->centre, cam->eye);
            if (!vl_v3_finite(c))
                for (int i = 0; i < 3; i++)
                    c[i] = 0.5 * cam->centre[i] - 0.5 * cam->eye[i];
            double m = fmax(fmax(fabs(c[0]), fmax(fabs(c[1]), fabs(c[2]))), fmax(fabs(a), fabs(b)));
            vl_v3_scale(r->d, c, 1 / m);
            vl_v3_madd(r->d, r->d, cam->r, a / m);
            vl_v3_madd(r->d, r->d, cam->u, -b / m);
            unit3(r->d);
        }
    }
    if (!(cam->ortho ? cam->unit : is_unit(r->d)) || !vl_v3_finite(r->o)) {
        vl_v3_set(r->d, 0, 0, 1);
        vl_v3_copy(r->o, cam->eye);
        r->tmax = 0;
    }
}

void vlr_camera_footprint(const vlr_cam *cam, const double lo[3], const double hi[3], double r[4])
{
    double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (int k = 0; k < 8; k++) {
        double P[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]}, q[3];
        vl_v3_sub(q, P, cam->centre);
        /* the inverse of offsets() for the ray through P */
        double px = (vl_v3_dot(q, cam->r) / cam->ww + 0.5) * cam->w;
        double py = (-vl_v3_dot(q, cam->u) / cam->wh + 0.5) * cam->h;
        box[0] = px < box[0] ? px : box[0];
        box[1] = px > box[1] ? px : box[1];
        box[2] = py < box[2] ? py : box[2];
        box[3] = py > box[3] ? py : box[3];
    }
    int ok = cam->ortho;
    for (int i = 0; i < 4; i++)
        ok = ok && isfinite(box[i]);
    for (int i = 0; i < 4; i++)
        r[i] = !ok ? (i & 1 ? INFINITY : -INFINITY) : box[i] + (i & 1 ? 1 : -1);
}
