/*
 * shade.c - the colour of a sample (API.md semantics 6), with shadows and
 * reflection.
 *
 *   c = ka Ia C + sum over lights of att S Il (kd C max(N.L, 0) + ks max(N.H, 0)^n)
 *       + ks R                                     (reflection, below)
 *
 * per component, clamped to [0, 1]; C = (R, G, B), N the sample's normal
 * normalised, L towards the light (a directional light travels along its
 * vector, so L is its reverse), V = -(ray direction) towards the eye,
 * H = unit(L + V), Ia the ambient colour times its intensity, Il a light's
 * colour times its intensity, att = min(1, 1/(c1 + c2 d + c3 d^2)) for a
 * point light at distance d (1 for a directional light).  A negative
 * exponent counts as 0.  VL_FLIPNORMALS turns N round for a light it faces
 * away from.  A zero normal gets the ambient term only; VL_RECEIVELIGHT
 * off gives c = C (reflection still added).
 *
 * Shadows: with VL_RECEIVESHADOWS, S is the transmittance of a shadow ray
 * from the sample towards the light (to the light's position for a point
 * light) through the VL_CASTSHADOWS objects, the sample's own object
 * included (a volume shadows itself); S = 1 otherwise.  Shadows are not
 * tinted.  A light that would add nothing casts no shadow ray.
 *
 * Reflection: with VL_REFLECTOBJECTS, ks > 0, a non-zero normal and fewer
 * than vlRayDepth levels above, a ray is reflected about N from the sample
 * and composited like a primary ray, seeing the VL_REFLECTINOBJECTS objects
 * but the reflecting one itself (a sample would otherwise see the volume it
 * sits in); R is its premultiplied colour, plus (1 - its opacity) times the
 * background when the reflecting object has VL_REFLECTBACKGROUND.
 */
#include <math.h>

#include "render/trace.h"

void vlr_shade_ambient(const vlr_ctx *c, const vlr_obj *ob, const double f[VLS_NFIELDS],
                       float out[3])
{
    int lit = ob->toggles & VL_RECEIVELIGHT;
    for (int i = 0; i < 3; i++)
        out[i] = vlr_clamp01(lit ? vlr_ambient(c, f, i) : f[1 + i]);
}

/* The light terms of one light at x for unit normal N (sum into out). */
static void light(vlr_worker *w, const vlr_obj *ob, const vlr_light *l, const vlp_sample *s,
                  const double x[3], const double N[3], const double V[3], double out[3])
{
    double L[3], H[3], dist, att, diff, spec;
    double kd = s->f[5], ks = s->f[6], ne = s->f[7] > 0 ? s->f[7] : 0;
    if (!vlr_light_dir(l, x, L, &att, &dist))
        return;
    vl_v3_add(H, L, V);
    vl_v3_normalize(H);
    if (!vlr_phong(N, L, H, ob->toggles & VL_FLIPNORMALS, kd, ks, ne, &diff, &spec))
        return;
    double sh = 1;
    if (ob->toggles & VL_RECEIVESHADOWS) {
        vlr_ray r = {{x[0], x[1], x[2]}, {L[0], L[1], L[2]}, dist};
        sh = vlr_transmit(w, &r);
        if (!(sh > 0))
            return;
    }
    for (int i = 0; i < 3; i++)
        out[i] += att * sh * l->rgb[i] * (diff * s->f[1 + i] + spec);
}

void vlr_shade(vlr_worker *w, const vlr_obj *ob, const vlp_sample *s, const double x[3],
               const double d[3], int depth, float c[3])
{
    const vlr_ctx *cx = w->c;
    double out[3], N[3];
    vl_v3_copy(N, s->n);
    double len = vl_v3_normalize(N);
    int has_n = len > 0 && isfinite(len);
    if (!(ob->toggles & VL_RECEIVELIGHT)) {
        for (int i = 0; i < 3; i++)
            out[i] = s->f[1 + i];
    } else {
        for (int i = 0; i < 3; i++)
            out[i] = vlr_ambient(cx, s->f, i);
        if (has_n) {
            double V[3] = {-d[0], -d[1], -d[2]};
            for (int l = 0; l < cx->n_lights; l++)
                light(w, ob, &cx->lights[l], s, x, N, V, out);
        }
    }
    if ((ob->toggles & VL_REFLECTOBJECTS) && depth < cx->ray_depth && s->f[6] > 0 && has_n) {
        vlr_ray r = {{x[0], x[1], x[2]}, {0, 0, 0}, INFINITY};
        float rgb[3], a;
        vl_v3_madd(r.d, d, N, -2 * vl_v3_dot(d, N));
        vl_v3_normalize(r.d);
        vlr_trace(w, &r, depth + 1, ob->index, rgb, &a);
        int bg = ob->toggles & VL_REFLECTBACKGROUND;
        for (int i = 0; i < 3; i++)
            out[i] += s->f[6] * (rgb[i] + (bg ? (1 - a) * cx->bg[i] : 0));
    }
    for (int i = 0; i < 3; i++)
        c[i] = vlr_clamp01(out[i]);
}
