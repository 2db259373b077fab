/*
 * trace.h - inside the renderer: the render context built once per scene
 * (read-only, shared by every worker), a worker's scratch memory, rays and
 * the functions the render files share.
 *
 * Files: render.c (vlr_render: context, pixels, image file), camera.c
 * (primary rays), clip.c (ray against an object's box and region),
 * trace.c (the sampling loop: DVR, DSR, MIP, refraction, shadow
 * transmittance), shade.c (lighting, shadows, reflection), tiles.c (the
 * tile queue and the workers), texture.c (vlRenderTexture).
 */
#ifndef VLR_TRACE_H
#define VLR_TRACE_H

#include <math.h>

#include "model/scene.h"
#include "model/eval.h"

/* Accumulated opacity at which a ray stops (API.md semantics 5). */
#define VLR_OPAQUE (1.0f - 1.0f / 512.0f)

/* ---- the context ----------------------------------------------------------- */

struct vlr_fast;

/* A ray direction d as vlr_clip takes it: 1 / d per axis, od = M^-1 d in
 * an object's space and 1 / od (`set` 0: not made). */
typedef struct vlr_dir {
    int set;
    double d[3], dinv[3], od[3], inv[3];
} vlr_dir;

/* A top-level object as the renderer sees it. */
typedef struct vlr_obj {
    const vls_object *o;
    int index;                 /* among the scene's top-level objects */
    int toggles;
    int type;                  /* VL_DVR, VL_DSR, VL_MIP */
    double step;               /* sampling interval, world units */
    double expo;               /* step / step_ref: alpha = 1 - (1 - o)^expo */
    int need_scan;             /* bits of the first evaluation of a sample */
    int need_shade;            /* bits shading needs on top of that */
    int need_shadow;           /* bits a shadow ray's first evaluation needs */
    int n_surf;
    const vls_surface *surf;
    int surf_off;              /* this object's slots in a level's surface values */
    struct vlr_fast *fast;     /* the fast path (fast.h), NULL: the general loop */
    double prect[4];           /* orthographic views: the image rectangle (pixel units,
                                  x0 x1 y0 y1) outside which no ray meets the world box */
    vlr_dir view;              /* orthographic views: the view's direction (clip.c) */
} vlr_obj;

typedef struct vlr_light {
    int directional;
    double l[3];               /* directional: unit vector towards the light */
    double pos[3];             /* point light */
    double att[3];             /* c1, c2, c3 */
    float rgb[3];              /* colour times intensity */
} vlr_light;

typedef struct vlr_cam {
    int ortho;
    double eye[3];
    double d[3], u[3], r[3];   /* unit view direction, up, right = u x d */
    double centre[3];          /* centre of the view window */
    double ww, wh;             /* window width and height, world units */
    int w, h;                  /* image size */
    double sc[3], sr;          /* sphere bounding every object (orthographic start) */
    double lead;               /* how far before it orthographic rays start */
    int unit;                  /* d is a unit vector: an orthographic view's rays take it */
    int four;                  /* orthographic, unit and AVX2: vlr_camera_ray4 runs */
} vlr_cam;

typedef struct vlr_ctx {
    const vls_scene *s;
    vlr_obj *objs;
    int n_objs;
    vlr_light *lights;
    int n_lights;
    float ia[3];               /* ambient light: rgb times intensity */
    float bg[3];
    int ray_depth;
    int levels;                /* ray_depth + 1 colour levels, then one for shadows */
    int sum_surf, max_surf;    /* surfaces over all objects, most of one object */
    const vlr_obj *solo;       /* the only object primary rays can see, when it is
                                  a fast DVR or MIP object: vlr_trace_primary's
                                  shortcut (vlr_fast_solo); or NULL */
    vlr_cam cam;
} vlr_ctx;

/* Build the context of a prepared scene (camera too when it has one);
 * 0 when memory runs out.  vlr_ctx_free releases what it holds. */
int vlr_ctx_init(vlr_ctx *c, const vls_scene *s);
void vlr_ctx_free(vlr_ctx *c);

/* ---- rays and workers ------------------------------------------------------ */

typedef struct vlr_ray {
    double o[3], d[3];         /* origin, unit direction */
    double tmax;               /* INFINITY, or the distance to a point light */
} vlr_ray;

/* Whether a ray that sees objects with toggle `mask` sees ob (API.md
 * semantics 7: DSR without surfaces draws nothing). */
static inline int vlr_seen(const vlr_obj *ob, int mask)
{
    return (ob->toggles & mask) && !(ob->type == VL_DSR && ob->n_surf == 0);
}

/* Whether r is a ray of ob's orthographic view, whose terms (ob->view,
 * and the fast path's) are made once a frame (a zero's sign aside: it
 * changes none of them that a ray uses). */
static inline int vlr_view_ray(const vlr_obj *ob, const vlr_ray *r)
{
    const double *d = ob->view.d;
    return ob->view.set && r->d[0] == d[0] && r->d[1] == d[1] && r->d[2] == d[2];
}

struct vlr_stream;

/* One worker's scratch: a set of per-object streams for each ray level
 * (primary 0, reflections 1..ray_depth, shadow rays last), so that the
 * sampling loop never allocates. */
typedef struct vlr_worker {
    const vlr_ctx *c;
    struct vlr_stream *streams;    /* levels x n_objs */
    double *gprev;                 /* levels x sum_surf: DSR values at the previous sample */
    double *cross;                 /* levels x max_surf: DSR crossings of one interval */
    double *pick;                  /* n_objs: the depth of each fast MIP object's pick on
                                      the last ray that had one (NaN: none yet) */
} vlr_worker;

/* 0 when memory runs out (nothing held then). */
int vlr_worker_init(vlr_worker *w, const vlr_ctx *c);
void vlr_worker_free(vlr_worker *w);

/* ---- camera (camera.c) ------------------------------------------------------ */

/* The camera of scene s (API.md semantics 8) over the objects of c. */
void vlr_camera_init(vlr_cam *cam, const vls_scene *s, const vlr_obj *objs, int n_objs);
/* The primary ray through image point (px, py), pixel units from the top
 * left corner of the image (pixel (i,j)'s centre is (i + .5, j + .5)). */
void vlr_camera_ray(const vlr_cam *cam, double px, double py, vlr_ray *r);
/* The rays of a camera with `four` set through four image points at
 * once, lane by lane with vlr_camera_ray's operations in its order (AVX2:
 * fast_simd.c), so the same bits; the lanes left to vlr_camera_ray (an
 * origin that is not finite) are the result's bits. */
unsigned vlr_camera_ray4(const vlr_cam *cam, const double px[4], const double py[4], vlr_ray r[4]);
/* The window point p of image point (px, py): where the ray through it
 * crosses the view window (an orthographic view's rays are p + t d). */
void vlr_camera_window(const vlr_cam *cam, double px, double py, double p[3]);
/* An orthographic view's image rectangle r (pixel units: x0, x1, y0,
 * y1) outside which no ray meets the box lo .. hi: the corners'
 * projections, a pixel to spare; the whole plane when it cannot tell. */
void vlr_camera_footprint(const vlr_cam *cam, const double lo[3], const double hi[3], double r[4]);

/* ---- clipping (clip.c) -------------------------------------------------------- */

/* The part [*t0, *t1] of ray r (t in [0, r->tmax]) inside object o's
 * sampled region: a slab test against the world box, then exactly
 * against the object-space region [dlo, dhi] through the inverse matrix.
 * *fin and *fout name the faces the ray enters and leaves by (axis + 3
 * for the upper face), -1 when the interval starts at the origin or ends
 * at tmax.  Returns 0 when the ray misses. */
int vlr_clip(const vls_object *o, const vlr_ray *r, double *t0, double *t1, int *fin, int *fout);
/* The same for a render's object: with the view's direction taken once a
 * frame for the view's rays (vlr_clip_view: an orthographic view's). */
int vlr_clip_obj(const vlr_obj *ob, const vlr_ray *r, double *t0, double *t1, int *fin, int *fout);
void vlr_clip_view(vlr_obj *ob, const double d[3]);
/* World-space normal (not unit) of face f of o's region, pointing out. */
void vlr_face_normal(const vls_object *o, int f, double n[3]);

/* ---- tracing (trace.c) -------------------------------------------------------- */

/* Composite ray r at `depth` (0 primary; reflections 1..ray_depth) front
 * to back: *rgb premultiplied colour, *a accumulated opacity.  Primary
 * rays see VL_VISIBLE objects, reflected rays VL_REFLECTINOBJECTS objects
 * but the one they leave (`skip`, -1 for none). */
void vlr_trace(vlr_worker *w, const vlr_ray *r, int depth, int skip, float rgb[3], float *a);
/* vlr_trace of primary rays r[0 .. n-1], in turn. */
void vlr_trace_primary(vlr_worker *w, const vlr_ray *r, int n, float rgb[][3], float *a);

/* Transmittance along a shadow ray through the VL_CASTSHADOWS objects. */
float vlr_transmit(vlr_worker *w, const vlr_ray *r);

/* ---- the fast path (fast.c) ---------------------------------------------------- */

/* Make ob->fast when object ob (set up but for it) can take the fast path
 * in context c, whose lights are counted but not yet converted; left NULL
 * otherwise, and when memory runs out (the general loop gives the same
 * image).  vlr_fast_free releases it. */
void vlr_fast_setup(const vlr_ctx *c, vlr_obj *ob);
/* What c's camera adds to ob->fast (its camera made; nothing when it has
 * none, or memory runs out: the image is the same). */
void vlr_fast_view(const vlr_ctx *c, vlr_obj *ob);
/* Whether ob's view map says that the view's rays through the image
 * rectangle x0 .. x1 x y0 .. y1 (pixel units) meet nothing visible of
 * it; 0 when it cannot tell (no map). */
int vlr_fast_block_misses(const vlr_obj *ob, double x0, double y0, double x1, double y1);
void vlr_fast_free(vlr_obj *ob);
/* DVR: composite the samples of ray r in [t0, t1] through fast object ob
 * onto rgb, *a (shadow: absorb into *a only), as trace.c's loop would. */
void vlr_fast_dvr(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r, double t0, double t1,
                  int shadow, float rgb[3], float *a);
/* MIP: the sample of greatest opacity in [t0, t1] (the first of equals):
 * 1 and its raw opacity, depth and ambient colour when one is > 0.  *pick
 * is the depth of a pick of a nearby ray (NaN: none), where this ray's
 * sample, taken first, bounds its maximum from below so that the scan
 * skips more (the pick is the same whatever it is); the pick's depth
 * replaces it. */
int vlr_fast_mip(const vlr_ctx *c, const vlr_obj *ob, const vlr_ray *r, double t0, double t1,
                 double *pick, double *best, double *tbest, float col[3]);
/* Primary rays r[0 .. n-1] of a scene whose one visible object is a fast
 * DVR or MIP object (c->solo), as vlr_trace would composite them. */
void vlr_fast_solo(vlr_worker *w, const vlr_ray *r, int n, float rgb[][3], float *a);

/* Composite colour c of opacity alpha under a ray's rgb and *a so far
 * (front to back). */
static inline void vlr_over(float rgb[3], float *a, const float c[3], float alpha)
{
    float k = (1 - *a) * alpha;
    for (int i = 0; i < 3; i++)
        rgb[i] += k * c[i];
    *a += k;
}

/* ---- shading (shade.c) -------------------------------------------------------- */

/* The terms of API.md semantics 6 that shade.c and the fast path share. */

static inline float vlr_clamp01(double v) { return v > 0 ? (v < 1 ? (float)v : 1.0f) : 0.0f; }

/* A sample's opacity clamped to [0, 1], NaN -> 0. */
static inline double vlr_opacity(double o) { return o > 0 ? (o < 1 ? o : 1) : 0; }

/* The ambient term ka Ia C of fields f, component i. */
static inline double vlr_ambient(const vlr_ctx *c, const double f[VLS_NFIELDS], int i)
{
    return f[4] * c->ia[i] * f[1 + i];
}

/* x^e: repeated squaring for a small whole e (the common exponents), else
 * pow.  The range is tested before the cast: an e outside int's (an
 * infinite N) may not be cast (fuzz bug 13). */
static inline double vlr_power(double x, double e)
{
    if (e >= 0 && e <= 64 && e == (int)e) {
        double r = 1, b = x;
        for (int n = (int)e; n; n >>= 1, b *= b)
            if (n & 1)
                r *= b;
        return r;
    }
    return pow(x, e);
}

/* Unit L from x towards light l, its attenuation and distance (INFINITY
 * for a directional light); 0 when x lies on a point light, which then
 * lights nothing. */
static inline int vlr_light_dir(const vlr_light *l, const double x[3], double L[3], double *att,
                                double *dist)
{
    *att = 1;
    *dist = INFINITY;
    if (l->directional) {
        vl_v3_copy(L, l->l);
        return 1;
    }
    vl_v3_sub(L, l->pos, x);
    *dist = vl_v3_normalize(L);
    if (*dist == 0)
        return 0;
    double den = l->att[0] + l->att[1] * *dist + l->att[2] * *dist * *dist;
    *att = den > 1 ? 1 / den : 1;
    return 1;
}

/* One light's diffuse kd max(N.L, 0) and specular ks max(N.H, 0)^ne for
 * unit N, L and half vector H; N turned round first when `flipping`
 * (VL_FLIPNORMALS) and it faces away from the light.  0 when both are 0. */
static inline int vlr_phong(const double N[3], const double L[3], const double H[3], int flipping,
                            double kd, double ks, double ne, double *diff, double *spec)
{
    double nl = vl_v3_dot(N, L), flip = flipping && nl < 0 ? -1 : 1;
    nl *= flip;
    double nh = flip * vl_v3_dot(N, H);
    *diff = nl > 0 ? kd * nl : 0;
    *spec = ks != 0 ? ks * vlr_power(nh > 0 ? nh : 0, ne) : 0;
    return *diff != 0 || *spec != 0;
}

/* Colour c of sample s of object ob at world point x seen along unit ray
 * direction d by a ray at `depth` (API.md semantics 6, shadows,
 * reflection). */
void vlr_shade(vlr_worker *w, const vlr_obj *ob, const vlp_sample *s, const double x[3],
               const double d[3], int depth, float c[3]);
/* The MIP colour of a sample of fields f: its ambient term (C with
 * VL_RECEIVELIGHT off). */
void vlr_shade_ambient(const vlr_ctx *c, const vlr_obj *ob, const double f[VLS_NFIELDS],
                       float out[3]);

/* ---- render textures (texture.c) ------------------------------------------------ */

/* The distance map of every vlRenderTexture request of every object
 * (children too), super-sampled as the image, each map's rows shared
 * among the processes (vlt_share, one job a map, in the same order in
 * every process); the parent writes them.  Every process calls it for
 * every scene that renders; each map is made even after a failure.
 * ERR_OK, ERR_PVM (a slave was lost; the maps are complete),
 * ERR_FILEERROR (no partial file) or ERR_INSUFFICIENTMEMORY (the first
 * failure), with a reason in why. */
vlenum vlr_textures(const vlr_ctx *c, char why[VLI_WHY]);

/* ---- tiles (tiles.c) ----------------------------------------------------------- */

/* Work over the pixel rectangle [x0,x1) x [y0,y1), handed out in tiles:
 * tile(arg, worker, tx0, ty0, tx1, ty1) for each.  `what` names the job on
 * the progress bar. */
typedef struct vlr_job {
    const vlr_ctx *c;
    int x0, y0, x1, y1;
    void (*tile)(void *arg, vlr_worker *w, int x0, int y0, int x1, int y1);
    void *arg;
    const char *what;
} vlr_job;

/* Run a job on every core (VL_THREADS overrides).  ERR_OK, or
 * ERR_INSUFFICIENTMEMORY when no worker could get its scratch memory or
 * tiles were left undone. */
vlenum vlr_run(const vlr_job *job);

#endif
