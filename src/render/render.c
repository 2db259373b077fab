/*
 * render.c - vlr_render: the render context of a scene, the pixels of its
 * image (super-sampling, the window), the image file, then the objects'
 * render textures (texture.c).
 *
 * A pixel is the average of ss x ss rays through the centres of an ss x ss
 * grid of equal cells of the pixel (vlSuperSample), each ray's colour
 * composited over the background; pixels outside the vlWindow rectangle
 * are black.  Colours are quantised to 8 bits (round(255 c)); the file is
 * RGB, a .pgm gets the grey the io layer makes of it.  The image's rows,
 * then each texture map's, are the jobs shared among processes
 * (parallel.h); every process runs the same jobs in the same order.
 */
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>

#include "model/fast.h"
#include "render/render.h"
#include "render/trace.h"
#include "parallel/parallel.h"

/* Reflections nest at most this deep whatever vlRayDepth says: each level
 * costs every worker a set of streams. */
#define VLR_MAX_DEPTH 32

static void setup_object(vlr_ctx *c, vlr_obj *ob, const vls_object *o, int index)
{
    int t = o->set.toggles, refract = t & VL_REFRACT ? VL_RFR : 0, smask = 0;
    ob->o = o;
    ob->index = index;
    ob->toggles = t;
    ob->type = o->set.render_type;
    ob->step = vls_march_step(o);
    ob->expo = ob->step / o->set.step_ref;   /* semantics 5 for the step taken */
    /* surfaces matter to DSR only (vlProject reads them from the object) */
    ob->n_surf = ob->type == VL_DSR ? o->n_surf : 0;
    ob->surf = o->surf;
    ob->surf_off = c->sum_surf;
    c->sum_surf += ob->n_surf;
    if (ob->n_surf > c->max_surf)
        c->max_surf = ob->n_surf;
    for (int k = 0; k < ob->n_surf; k++)
        smask |= 1 << o->surf[k].field;
    switch (ob->type) {
    case VL_DSR:
        ob->need_scan = smask | refract;
        ob->need_shadow = smask;
        break;
    case VL_MIP:
        ob->need_scan = ob->need_shadow = VL_O;
        break;
    default:
        ob->need_scan = VL_O | refract;
        ob->need_shadow = VL_O;
        break;
    }
    /* everything when the normal is needed: with VL_O evaluated first this
     * is the evaluator's continuing plan; colour alone otherwise */
    ob->need_shade = t & (VL_RECEIVELIGHT | VL_REFLECTOBJECTS) ? VLS_ALLFIELDS | VLS_NORMAL
                                                               : VL_R | VL_G | VL_B;
    vlr_fast_setup(c, ob);
}

/* The one object a primary ray can see, when it takes the fast path (as
 * DVR or MIP: the only objects that have one) for vlr_trace_primary's
 * shortcut, else NULL. */
static const vlr_obj *solo_object(const vlr_ctx *c)
{
    const vlr_obj *only = NULL;
    if (vlp_nofast("solo"))
        return NULL;
    for (int i = 0; i < c->n_objs; i++) {
        if (!vlr_seen(&c->objs[i], VL_VISIBLE))
            continue;
        if (only)
            return NULL;
        only = &c->objs[i];
    }
    return only && only->fast ? only : NULL;
}

int vlr_ctx_init(vlr_ctx *c, const vls_scene *s)
{
    memset(c, 0, sizeof *c);
    c->s = s;
    c->n_objs = s->n_objects;
    c->n_lights = s->n_lights;
    c->objs = vl_calloc((size_t)(c->n_objs > 0 ? c->n_objs : 1), sizeof *c->objs);
    c->lights = vl_calloc((size_t)(c->n_lights > 0 ? c->n_lights : 1), sizeof *c->lights);
    if (!c->objs || !c->lights) {
        vlr_ctx_free(c);
        return 0;
    }
    for (int i = 0; i < c->n_lights; i++) {
        const vls_light *sl = &s->lights[i];
        vlr_light *l = &c->lights[i];
        l->directional = sl->directional;
        if (sl->directional) {
            vl_v3_scale(l->l, sl->v, -1);
            vl_v3_normalize(l->l);
        } else {
            vl_v3_copy(l->pos, sl->v);
        }
        vl_v3_copy(l->att, sl->att);
        for (int k = 0; k < 3; k++)
            l->rgb[k] = (float)(sl->rgb[k] * sl->i);
    }
    for (int k = 0; k < 3; k++) {
        c->ia[k] = (float)(s->ambient[k] * s->ambient[3]);
        c->bg[k] = (float)s->bg[k];
    }
    /* the objects after the lights and ambient: their fast paths keep terms of them */
    int reflect = 0;
    for (int i = 0; i < c->n_objs; i++) {
        setup_object(c, &c->objs[i], s->objects[i], i);
        reflect |= c->objs[i].toggles & VL_REFLECTOBJECTS;
    }
    c->solo = solo_object(c);
    c->ray_depth = !reflect ? 0 : s->ray_depth < VLR_MAX_DEPTH ? s->ray_depth : VLR_MAX_DEPTH;
    c->levels = c->ray_depth + 2;
    if (s->has_camera && s->w > 0 && s->h > 0) {
        vlr_camera_init(&c->cam, s, c->objs, c->n_objs);
        for (int i = 0; i < c->n_objs; i++) {
            vlr_camera_footprint(&c->cam, c->objs[i].o->lo, c->objs[i].o->hi, c->objs[i].prect);
            if (c->cam.ortho)
                vlr_clip_view(&c->objs[i], c->cam.d);
            vlr_fast_view(c, &c->objs[i]);
        }
    }
    return 1;
}

void vlr_ctx_free(vlr_ctx *c)
{
    for (int i = 0; c->objs && i < c->n_objs; i++)
        vlr_fast_free(&c->objs[i]);
    vl_free(c->objs);
    vl_free(c->lights);
    c->objs = NULL;
    c->lights = NULL;
}

/* ---- the image ----------------------------------------------------------------- */

typedef struct image_job {
    const vlr_ctx *c;
    unsigned char *px;
    int ss;
    int channels, bits, alpha, pfm;   /* the encoding (vlImageFormat, .pfm) */
    size_t bpp;                       /* bytes a pixel */
    vlr_job rect;                 /* the pixels to render (vlWindow) */
    unsigned char miss[16];       /* the bytes of a pixel whose rays all miss (bpp <= 16) */
    int miss_zero;                /* all of them 0 (image_tile zeroes its rows first) */
} image_job;

static double unit(double v) { return v > 0 ? (v < 1 ? v : 1) : 0; }

/* One pixel in the image's encoding: (r, g, b) the colour composited
 * over the background, or (with alpha) the colour itself and its coverage
 * a.  The colour comes by value: read from the caller's array as one
 * 16-byte load, it waited for the caller's two 8-byte stores to reach
 * the cache (no store forwarding), a third of this function's time. */
static void encode(const image_job *j, unsigned char *p, double r, double g, double b, double a)
{
    double v[4] = {r, g, b, a};
    if (j->alpha && a > 0)
        for (int k = 0; k < 3; k++)
            v[k] /= a;   /* straight (not premultiplied) colour, as PNG stores it */
    for (int k = 0; k < j->channels; k++) {
        if (j->pfm) {
            float f = (float)v[k];
            memcpy(p + 4 * k, &f, sizeof f);
        } else if (j->bits == 16) {
            uint16_t q = (uint16_t)(unit(v[k]) * 65535 + 0.5);
            memcpy(p + 2 * k, &q, sizeof q);
        } else {
            p[k] = (unsigned char)(unit(v[k]) * 255 + 0.5);
        }
    }
}

/* Where pixel (x, y) is stored. */
static unsigned char *at(const image_job *j, int x, int y)
{
    return j->px + j->bpp * ((size_t)y * (size_t)j->c->cam.w + (size_t)x);
}

/* The tile in blocks of VLR_BLOCK x VLR_BLOCK pixels, each asked first
 * whether all its rays miss (orthographic views): most of an image is
 * often empty space around the objects.  (Blocks of 2: DVR 256^2 3%
 * slower; of 4, since rays go sixteen at a time and tiles are 64 x 16:
 * DVR 256^2 on two threads 1.5% slower, 512^2 1%, on one as fast.
 * Asking each ray of a block that is not empty too, before its camera
 * ray: no faster, its test costing what the 7% of rays it turns away
 * save.) */
#define VLR_BLOCK 8

/* A pixel's sums over its rays so far: colour over the background, and
 * coverage. */
typedef struct psum {
    double acc[3], cover;
} psum;

static void add_ray(const image_job *j, psum *p, const float rgb[3], float a)
{
    for (int k = 0; k < 3; k++)
        p->acc[k] += rgb[k] + (j->alpha ? 0 : (1 - a) * j->c->bg[k]);
    p->cover += a;
}

/* The pixel of sums p, all its ss x ss rays added, into out: their mean. */
static void put(const image_job *j, psum *p, unsigned char *out)
{
    if (j->ss > 1) {   /* (a division the common ss = 1 can skip) */
        for (int k = 0; k < 3; k++)
            p->acc[k] /= j->ss * j->ss;
        p->cover /= j->ss * j->ss;
    }
    encode(j, out, p->acc[0], p->acc[1], p->acc[2], p->cover);
}

/* A pixel whose every ray meets nothing (no colour, no coverage), made
 * once: a block known to be empty takes it without tracing. */
static void miss_pixel(const image_job *j, unsigned char *out)
{
    static const float none[3] = {0, 0, 0};
    psum p = {{0, 0, 0}, 0};
    for (int i = 0; i < j->ss * j->ss; i++)
        add_ray(j, &p, none, 0);
    put(j, &p, out);
}

/* Rays traced at a time (a quarter of a block's at one a pixel; a
 * block's 64 at a time, as fast).  The fast path makes
 * their ways through its object ahead of their marches (vlr_fast_solo),
 * and the camera's rays of a batch, made first (four at once where the
 * view is orthographic), do not wait for one another. */
#define VLR_RAYS 16

/* Trace the rays through the batch's n image points (px, py) and add
 * each to the sums of its pixel, of[i]. */
static void trace_batch(const image_job *j, vlr_worker *w, const double *px, const double *py,
                        const int *of, int n, psum *sum)
{
    const vlr_cam *cam = &j->c->cam;
    vlr_ray r[VLR_RAYS];
    float rgb[VLR_RAYS][3], a[VLR_RAYS];
    for (int i = 0; i < n; i += 4) {
        int m = n - i < 4 ? n - i : 4;
        unsigned rest = m == 4 && cam->four ? vlr_camera_ray4(cam, &px[i], &py[i], &r[i]) : (1u << m) - 1;
        for (; rest; rest &= rest - 1) {
            int k = i + __builtin_ctz(rest);
            vlr_camera_ray(cam, px[k], py[k], &r[k]);
        }
    }
    vlr_trace_primary(w, r, n, rgb, a);
    for (int i = 0; i < n; i++)
        add_ray(j, &sum[of[i]], rgb[i], a[i]);
}

/* The pixels x0 .. x1 - 1 x y0 .. y1 - 1 of a block, each the mean of
 * its ss x ss rays, added in the same order (sy, then sx) as ever. */
static void block_pixels(const image_job *j, vlr_worker *w, int x0, int y0, int x1, int y1)
{
    int ss = j->ss, n = 0;
    psum sum[VLR_BLOCK * VLR_BLOCK];
    double px[VLR_RAYS], py[VLR_RAYS];
    int of[VLR_RAYS];
    memset(sum, 0, sizeof sum);
    for (int y = y0; y < y1; y++)
        for (int sy = 0; sy < ss; sy++)
            for (int x = x0; x < x1; x++)
                for (int sx = 0; sx < ss; sx++) {
                    /* (s + 0.5) / ss is 0.5 for ss = 1 (no division on the common path) */
                    px[n] = x + (ss == 1 ? 0.5 : (sx + 0.5) / ss);
                    py[n] = y + (ss == 1 ? 0.5 : (sy + 0.5) / ss);
                    of[n++] = (y - y0) * VLR_BLOCK + (x - x0);
                    if (n == VLR_RAYS) {
                        trace_batch(j, w, px, py, of, n, sum);
                        n = 0;
                    }
                }
    if (n)
        trace_batch(j, w, px, py, of, n, sum);
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            put(j, &sum[(y - y0) * VLR_BLOCK + (x - x0)], at(j, x, y));
}

/* Whether every ray of the view through the image rectangle x0 .. x1 x
 * y0 .. y1 (ss x ss rays a pixel) meets nothing: for each object the
 * view's rays see, the rectangle lies outside its box's footprint, or its
 * view map says so of the rectangle the rays pass through, half a ray's
 * spacing in from the block's edges. */
static int block_empty(const vlr_ctx *c, int ss, int x0, int y0, int x1, int y1)
{
    if (!c->cam.ortho)
        return 0;
    double in = 0.5 / ss;
    for (int i = 0; i < c->n_objs; i++) {
        const vlr_obj *ob = &c->objs[i];
        const double *r = ob->prect;
        if (!(ob->toggles & VL_VISIBLE) || x1 < r[0] || x0 > r[1] || y1 < r[2] || y0 > r[3])
            continue;
        if (!vlr_fast_block_misses(ob, x0 + in, y0 + in, x1 - in, y1 - in))
            return 0;
    }
    return 1;
}

static void image_tile(void *arg, vlr_worker *w, int x0, int y0, int x1, int y1)
{
    const image_job *j = arg;
    /* a zero background: the tile's rows zeroed at once (a memset a block
     * row was 64k calls a 512^2 frame), its empty blocks then left as they are */
    for (int y = y0; j->miss_zero && y < y1; y++)
        memset(at(j, x0, y), 0, (size_t)(x1 - x0) * j->bpp);
    for (int by = y0; by < y1; by += VLR_BLOCK)
        for (int bx = x0; bx < x1; bx += VLR_BLOCK) {
            int ex = bx + VLR_BLOCK < x1 ? bx + VLR_BLOCK : x1;
            int ey = by + VLR_BLOCK < y1 ? by + VLR_BLOCK : y1;
            if (!block_empty(j->c, j->ss, bx, by, ex, ey))
                block_pixels(j, w, bx, by, ex, ey);
            else if (!j->miss_zero)
                for (int y = by; y < ey; y++)
                    for (int x = bx; x < ex; x++)
                        memcpy(at(j, x, y), j->miss, j->bpp);
        }
}

/* Rows first .. first+count-1 of the rendered rectangle. */
static vlenum rows_run(void *ctx, int first, int count, char why[VLI_WHY])
{
    const image_job *j = ctx;
    vlr_job band = j->rect;
    band.y0 = j->rect.y0 + first;
    band.y1 = band.y0 + count;
    vlenum e = vlr_run(&band);
    if (e != ERR_OK)
        snprintf(why, VLI_WHY, "no memory for the render workers");
    return e;
}

static vlenum render_image(const vlr_ctx *c, char why[VLI_WHY])
{
    const vls_scene *s = c->s;
    size_t n, len = strlen(s->image);
    image_job ij = {.c = c, .ss = s->ss > 0 ? s->ss : 1, .channels = 3, .bits = s->image_bits,
                    .alpha = s->image_alpha,
                    .rect = {c, 0, 0, s->w, s->h, image_tile, NULL, "rendering"}};
    ij.rect.arg = &ij;
    /* the encoding: a .pfm suffix is float RGB; otherwise vlImageFormat */
    ij.pfm = len >= 4 && !strcasecmp(s->image + len - 4, ".pfm");
    if (ij.pfm)
        ij.alpha = 0;
    ij.channels = ij.alpha ? 4 : 3;
    ij.bpp = (size_t)ij.channels * (ij.pfm ? sizeof(float) : (size_t)ij.bits / 8);
    if (!vl_mul_size((size_t)s->w * (size_t)s->h, ij.bpp, &n)) {
        snprintf(why, VLI_WHY, "image %d x %d is too large", s->w, s->h);
        vlt_skip(1);
        return ERR_INSUFFICIENTMEMORY;
    }
    /* the workers write every pixel of the rectangle they render (tiles.c),
     * so only a window's image, whose rows go whole to and from slaves,
     * starts zeroed: zeroing the whole image first was a serial pass over
     * it (0.2 ms at 512^2, 2% of a two-thread frame) */
    unsigned char *px = s->has_window ? vl_calloc_lines(n, 1) : vl_malloc_lines(n, 1);
    if (!px) {
        snprintf(why, VLI_WHY, "no memory for a %d x %d image", s->w, s->h);
        vlt_skip(1);
        return ERR_INSUFFICIENTMEMORY;
    }
    ij.px = px;
    miss_pixel(&ij, ij.miss);
    ij.miss_zero = 1;
    for (size_t i = 0; i < ij.bpp; i++)
        ij.miss_zero &= !ij.miss[i];
    if (s->has_window) {
        /* API.md vlWindow: the ordered corners, clipped to the image */
        ij.rect.x0 = s->window[0] > 0 ? s->window[0] : 0;
        ij.rect.y0 = s->window[1] > 0 ? s->window[1] : 0;
        ij.rect.x1 = s->window[2] < s->w - 1 ? s->window[2] + 1 : s->w;
        ij.rect.y1 = s->window[3] < s->h - 1 ? s->window[3] + 1 : s->h;
    }
    /* the rows are the items shared among processes (full rows: one byte
     * range each); one process renders them all in one go */
    size_t row = ij.bpp * (size_t)s->w;
    vlt_work w = {ij.rect.x1 > ij.rect.x0 && ij.rect.y1 > ij.rect.y0 ? ij.rect.y1 - ij.rect.y0 : 0,
                  (size_t)ij.rect.y0 * row, row, rows_run, px, &ij};
    vlenum e = vlt_share(&w, why);
    /* only the parent writes (API.md vlIsParent); a lost slave (ERR_PVM)
     * left a complete image, which is written too.  (Tried: an 8-bit PPM
     * written as its rows were done, 64 KB at a time by the worker that
     * finished a tile, while the others rendered: DVR 256^2 on two
     * threads 3% slower, the rows' counts and the lock the workers shared
     * costing more than the write it took out of the serial end; and the
     * file begun before the render, a worker left without a tile at the
     * end writing the rows done, 176 to 240 of 256: no faster.) */
    if ((e == ERR_OK || e == ERR_PVM) && vlt_is_parent()) {
        vlenum we = ij.pfm ? vli_pfm_write(s->image, s->w, s->h, (const float *)px, why)
                           : vli_image_write(s->image, s->w, s->h, ij.channels, ij.bits, px, why);
        if (we != ERR_OK)
            e = we;
    }
    vl_free(px);
    return e;
}

vlenum vlr_render(const vls_scene *s, char why[VLI_WHY])
{
    vlr_ctx c;
    /* the view map's loop and the tiles' come soon (the scene's vlEnd is
     * no earlier: its preparation before this is short) */
    vl_pool_ready();
    if (!vlr_ctx_init(&c, s)) {
        snprintf(why, VLI_WHY, "no memory for the render context");
        vlt_skip((s->has_camera && s->image) + vlr_texture_count(s));
        return ERR_INSUFFICIENTMEMORY;
    }
    vlenum e = ERR_OK;
    if (s->has_camera && s->image)
        e = render_image(&c, why);
    /* the texture maps are shared jobs too: every process goes through
     * them, whatever became of the image, so that the jobs stay in step */
    char twhy[VLI_WHY] = "";
    vlenum te = vlr_textures(&c, twhy);
    if (vlt_worse(te, e)) {
        e = te;
        snprintf(why, VLI_WHY, "%s", twhy);
    }
    vlr_ctx_free(&c);
    return e;
}
