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
 * one unit before the sphere bounding every object, so that nothing
 * between the window and the eye is lost.  Samples are placed from where
 * a ray enters each object (trace.c), so the start changes no picture.
 */
#include <math.h>

#include "render/trace.h"

void vlr_camera_init(vlr_cam *cam, const vls_scene *s, const vlr_obj *objs, int n_objs)
{
    const vlcamera *k = &s->camera;
    cam->ortho = k->type == VL_ORTHOGRAPHIC;
    vl_v3_copy(cam->eye, k->vrp);
    vl_v3_sub(cam->d, k->lookat, k->vrp);
    vl_v3_normalize(cam->d);
    vl_v3_madd(cam->u, k->vuv, cam->d, -vl_v3_dot(k->vuv, cam->d));
    vl_v3_normalize(cam->u);
    vl_v3_cross(cam->r, cam->u, cam->d);
    if (cam->ortho)
        vl_v3_copy(cam->centre, k->lookat);
    else
        vl_v3_madd(cam->centre, k->vrp, cam->d, k->distance);
    cam->wh = k->viewport[1];
    cam->ww = k->viewport[1] * s->aspect;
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
}

void vlr_camera_ray(const vlr_cam *cam, double px, double py, vlr_ray *r)
{
    double a = (px / cam->w - 0.5) * cam->ww, b = (py / cam->h - 0.5) * cam->wh, p[3], to[3];
    vl_v3_madd(p, cam->centre, cam->r, a);
    vl_v3_madd(p, p, cam->u, -b);
    r->tmax = INFINITY;
    if (cam->ortho) {
        vl_v3_copy(r->d, cam->d);
        vl_v3_sub(to, cam->sc, p);
        vl_v3_madd(r->o, p, cam->d, vl_v3_dot(to, cam->d) - cam->sr - 1);
    } else {
        vl_v3_copy(r->o, cam->eye);
        vl_v3_sub(r->d, p, cam->eye);
        vl_v3_normalize(r->d);
    }
}
