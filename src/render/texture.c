/*
 * texture.c - vlRenderTexture: an object seen from an intermediate surface
 * inward, written as a distance map that vlTexture can read back.
 *
 * Texel (i, j) of a w x h map (row 0 at the top) stands for
 * (u, v) = ((i + 1/2)/w, 1 - (j + 1/2)/h), the image convention of API.md
 * semantics 12 that vlTexture reads with.  vlp_texture_ray gives the
 * object-space ray along which the projection reads (u, v), from the
 * intermediate surface inward, over s in [0, L) (sweep.h); [sa, sb] is the
 * part of it inside the object's sampled region.  The ray is sampled at the
 * object's step (world units) from sa, at s = sa + (k + 1/2) ds, and hits
 *   - with a vlSurface: the first crossing of the object's first surface
 *     (field - tau changes sign between two samples), bisected;
 *   - without: the first point where the opacity is > 0, bisected between
 *     the last sample without opacity (or sa) and the first with.
 * The texel is (s_hit - sa) / (sb - sa) in [0, 1]: 0 where the object
 * starts at the intermediate surface, 1 where the ray finds nothing (or
 * misses the region), stored as round(255 v) (VL_8BIT) or round(65535 v)
 * (VL_16BIT) grey.  With vlSuperSample(s) a texel is the average of the
 * values of s x s rays, through the centres of an s x s grid of equal
 * cells of the texel, taken in a fixed order (as render.c does for a
 * pixel), before it is quantised.  Children's requests are honoured too:
 * the child's own program is rendered.
 *
 * A map's rows are shared among processes as the image's are (vlt_share):
 * every process walks the same maps in the same order and calls vlt_share
 * once for each, so the jobs stay in step; the parent writes the file.
 * Each map is made whatever became of the image and the maps before it
 * (the first failure is reported); a process without memory for a map
 * counts its job without taking part (vlt_skip), as render.c does for the
 * image.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "model/sweep.h"
#include "parallel/parallel.h"
#include "render/render.h"
#include "render/trace.h"

#define VLR_BISECT 24

typedef struct tex_job {
    const vlr_ctx *c;
    const vls_object *o;
    const vls_rtex *rt;
    int ss;                       /* rays a texel: ss x ss */
    unsigned char *px;            /* uint8_t or uint16_t, w x h; NULL: no memory */
} tex_job;

static double ray_length(vlenum type, const double org[3])
{
    static const double centre[3] = {0.5, 0.5, 0.5};
    double d[3];
    switch (type) {
    case VL_SPHERICAL: return sqrt(3.0) / 2;
    case VL_CYLINDRICAL: return sqrt(2.0) / 2;
    case VL_BOX: vl_v3_sub(d, centre, org); return vl_v3_len(d);
    default: return 1;
    }
}

/* What the hit test looks at, at parameter s of world ray r: the first
 * surface's field - tau, or the opacity. */
static double probe(const vls_object *o, const vlr_ray *r, double s)
{
    double x[3];
    vlp_sample smp;
    vl_v3_madd(x, r->o, r->d, s);
    if (o->n_surf) {
        int f = o->surf[0].field;
        return (vlp_eval_world(&smp, o, x, 1 << f) ? smp.f[f] : 0) - o->surf[0].tau;
    }
    return vlp_eval_world(&smp, o, x, VL_O) && smp.f[0] > 0 ? 1 : 0;
}

/* Whether probe values a (earlier) and b bracket a hit. */
static int hits(const vls_object *o, double a, double b)
{
    if (o->n_surf)
        return !isnan(a) && !isnan(b) && (a < 0) != (b < 0);
    return b > 0;
}

static double texel(const tex_job *j, double u, double v)
{
    const vls_object *o = j->o;
    double org[3], dir[3], sa, sb;
    vlp_texture_ray(j->rt->type, u, v, org, dir);
    vlr_ray r;
    vl_mat_point(r.o, &o->m, org);
    vl_mat_dir(r.d, &o->m, dir);   /* not unit: t stays the object-space s */
    r.tmax = ray_length(j->rt->type, org);
    double speed = vl_v3_len(r.d);
    if (!(speed > 0) || !vlr_clip(o, &r, &sa, &sb, NULL, NULL))
        return 1;
    double ds = vls_march_step(o) / speed, prev_s = sa, prev = 0;
    for (long k = 0;; k++) {
        double s = sa + ((double)k + 0.5) * ds;
        if (!(s < sb))
            return 1;
        double g = probe(o, &r, s);
        if (o->n_surf ? k > 0 && hits(o, prev, g) : g > 0) {
            double lo = prev_s, hi = s, glo = prev;
            for (int it = 0; it < VLR_BISECT; it++) {
                double mid = 0.5 * (lo + hi), gm = probe(o, &r, mid);
                if (hits(o, glo, gm)) {
                    hi = mid;
                } else {
                    lo = mid;
                    glo = gm;
                }
            }
            return vl_clamp((hi - sa) / (sb - sa), 0, 1);
        }
        prev_s = s;
        prev = g;
    }
}

static void tex_tile(void *arg, vlr_worker *w, int x0, int y0, int x1, int y1)
{
    const tex_job *j = arg;
    int wd = j->rt->w, ht = j->rt->h, deep = j->rt->bpp == VL_16BIT, ss = j->ss;
    (void)w;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            double v = 0;
            for (int sy = 0; sy < ss; sy++)
                for (int sx = 0; sx < ss; sx++)
                    v += texel(j, (x + (sx + 0.5) / ss) / wd, 1 - (y + (sy + 0.5) / ss) / ht);
            v /= ss * ss;
            size_t n = (size_t)y * (size_t)wd + (size_t)x;
            if (deep) {
                uint16_t q = (uint16_t)(v * 65535 + 0.5);
                memcpy(j->px + 2 * n, &q, sizeof q);
            } else {
                j->px[n] = (uint8_t)(v * 255 + 0.5);
            }
        }
}

/* Rows first .. first+count-1 of a map, on every core (vlt_work.run). */
static vlenum tex_rows(void *ctx, int first, int count, char why[VLI_WHY])
{
    const tex_job *j = ctx;
    vlr_job band = {j->c, 0, first, j->rt->w, first + count, tex_tile, ctx, "texture"};
    vlenum e = vlr_run(&band);
    if (e != ERR_OK)
        snprintf(why, VLI_WHY, "no memory for the render workers");
    return e;
}

/* One map of object o; *err is what the maps have come to so far. */
static void one_map(const vlr_ctx *c, const vls_object *o, const vls_rtex *rt, vlenum *err,
                    char why[VLI_WHY])
{
    int bits = rt->bpp == VL_16BIT ? 16 : 8;
    size_t n, row = (size_t)rt->w * (size_t)bits / 8;
    tex_job tj = {c, o, rt, c->s->ss > 0 ? c->s->ss : 1, NULL};
    char msg[VLI_WHY] = "";
    if (vl_mul_size(row, (size_t)rt->h, &n))
        tj.px = vl_malloc(n);
    vlenum e = ERR_INSUFFICIENTMEMORY;
    if (!tj.px) {
        vlt_skip(1);
        snprintf(msg, sizeof msg, "no memory for a %d x %d texture", rt->w, rt->h);
    } else {
        vlt_work wk = {rt->h, 0, row, tex_rows, tj.px, &tj};
        e = vlt_share(&wk, msg);
    }
    if ((e == ERR_OK || e == ERR_PVM) && vlt_is_parent()) {
        char wwhy[VLI_WHY] = "";
        vlenum we = vli_image_write(rt->filename, rt->w, rt->h, 1, bits, tj.px, wwhy);
        if (we != ERR_OK) {
            e = we;
            snprintf(msg, sizeof msg, "%s", wwhy);
        }
    }
    vl_free(tj.px);
    if (vlt_worse(e, *err)) {
        *err = e;
        snprintf(why, VLI_WHY, "%s", msg);
    }
}

static void object_textures(const vlr_ctx *c, const vls_object *o, vlenum *err, char why[VLI_WHY])
{
    for (int i = 0; i < o->n_rtex; i++)
        one_map(c, o, &o->rtex[i], err, why);
    for (int i = 0; i < o->n_children; i++)
        object_textures(c, o->children[i], err, why);
}

static int object_maps(const vls_object *o)
{
    int n = o->n_rtex;
    for (int i = 0; i < o->n_children; i++)
        n += object_maps(o->children[i]);
    return n;
}

int vlr_texture_count(const vls_scene *s)
{
    int n = 0;
    for (int i = 0; i < s->n_objects; i++)
        n += object_maps(s->objects[i]);
    return n;
}

vlenum vlr_textures(const vlr_ctx *c, char why[VLI_WHY])
{
    vlenum err = ERR_OK;
    for (int i = 0; i < c->s->n_objects; i++)
        object_textures(c, c->s->objects[i], &err, why);
    return err;
}
