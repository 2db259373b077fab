/*
 * trace.c - the sampling loop every ray runs: primary and reflected rays
 * (colour) and shadow rays (transmittance) share it.
 *
 * A ray meets each object it may see in one interval [t0, t1] (clip.c).
 * Each object is a *stream* of samples at its own interval s, placed from
 * where the ray enters it: t = t0 + (i + 1/2) s, so a slab of thickness
 * L = n s holds exactly n samples.  The streams are merged by depth: the
 * stream with the nearest next event goes next (ties: the object declared
 * first), so overlapping objects are composited in a fixed order (API.md
 * semantics 10).  An event is
 *
 *   SAMPLE    DVR: evaluate VL_O; where it is > 0, the rest and the normal
 *             (vlp_eval_more), shade, and composite front to back with
 *             alpha = 1 - (1 - o)^(s/d) (semantics 5).  DSR: evaluate the
 *             surface fields; each sign change of field - tau since the
 *             previous sample is refined (Illinois false position), the
 *             whole sample is evaluated there, shaded and composited with
 *             its opacity; crossings of one interval go in depth order.
 *   MIP_SCAN  at t0 of a MIP object: march its whole interval at once for
 *             the sample of greatest opacity (the first of equals), which
 *             becomes a MIP_PICK event at its own depth.
 *   MIP_PICK  composite the pick with its ambient colour and its opacity as
 *             it is (semantics 7).
 *   EXIT      at t1 of a refracting object the ray is inside of: leave its
 *             medium (below).
 *
 * A ray stops once its accumulated opacity reaches 1 - 1/512.  Every
 * advance of a stream goes through `next_sample`.  Two shortcuts take the
 * same samples: a ray that meets one DVR object and does not bend runs
 * its samples in one loop (march_one), through vlr_fast_dvr when the
 * object's program has a fast form (fast.c, which also leaps over empty
 * space); the MIP scan of such an object is vlr_fast_mip.
 *
 * Refraction (VL_REFRACT, colour rays): the ray carries the index n of the
 * medium it is in (1 at the start: vacuum).  A refracting object's samples
 * also evaluate VL_RFR (0 means 1); when a sample's index differs from the
 * ray's, the ray bends by Snell's law where the index changed: bisecting
 * the index between the previous sample (or where the stream starts, for
 * its first sample) and this one locates the change to 1/2^VLR_LOCATE of
 * the interval.  A change at the very start of a stream that entered by a
 * face is at that face (the face's normal); any other lies inside the
 * object (the object's normal there; if it has none, the gradient of the
 * index by central differences with the object's vlNeighborhood offsets).
 * Leaving the region of the object whose medium the ray is in bends it
 * back to n = 1 at the exit face.  A refracted ray starts afresh just past
 * the change, on the new side; total internal reflection mirrors it just
 * before, and it keeps its medium.  Restarting clips every stream again
 * (the sample that saw the change is not composited), so the index at a
 * restarted stream's start is the ray's own; at most VLR_MAX_BENDS bends a
 * ray, then it goes straight on.  Shadow rays and MIP objects do not bend.
 *
 * Shadow rays see the VL_CASTSHADOWS objects as the render type draws
 * them: a DVR object absorbs alpha at each sample, a DSR surface its
 * opacity at each crossing, a MIP object its pick's opacity.
 */
#include <math.h>
#include <string.h>

#include "render/trace.h"

#define VLR_MAX_BENDS 64
#define VLR_REFINE 6              /* false-position steps per surface crossing */
#define VLR_LOCATE 20             /* halvings locating a change of the index */
#define VLR_RFR 8                 /* index of VL_RFR among the fields */

enum { ST_SAMPLE, ST_MIP_SCAN, ST_MIP_PICK, ST_EXIT, ST_DONE };

typedef struct vlr_stream {
    const vlr_obj *ob;
    double t0, t1;
    int fin, fout;                /* faces the interval starts and ends on */
    int state;
    long i;                       /* next sample */
    double t;                     /* depth of the next event */
    double tprev;                 /* the previous sample's depth */
    int have_prev;
    double *g;                    /* DSR: field - tau of each surface at tprev */
    float pick;                   /* MIP: the pick's opacity */
    int fast_pick;                /* MIP: the fast path found the pick, colour col */
    float col[3];
} vlr_stream;

/* A ray being marched. */
typedef struct path {
    vlr_worker *w;
    vlr_ray r;
    int shadow;                   /* transmittance only */
    int depth;                    /* reflection level (colour rays) */
    int level;                    /* the worker's stream set in use */
    int mask;                     /* toggle an object needs to be seen */
    int skip;                     /* object not seen (-1 none) */
    float rgb[3], a;              /* premultiplied colour; opacity (shadow: 1 - T) */
    double n_cur;                 /* index of refraction the ray is in */
    int medium;                   /* object giving it, -1 vacuum */
    int bends;
} path;

/* ---- workers' scratch ------------------------------------------------------ */

int vlr_worker_init(vlr_worker *w, const vlr_ctx *c)
{
    size_t lv = (size_t)c->levels;
    w->c = c;
    w->streams = vl_calloc_lines(lv * (size_t)(c->n_objs > 0 ? c->n_objs : 1), sizeof *w->streams);
    w->gprev = vl_calloc_lines(lv * (size_t)(c->sum_surf > 0 ? c->sum_surf : 1), sizeof *w->gprev);
    w->cross = vl_calloc_lines(lv * (size_t)(c->max_surf > 0 ? c->max_surf : 1), sizeof *w->cross);
    w->pick = vl_calloc_lines(c->n_objs > 0 ? (size_t)c->n_objs : 1, sizeof *w->pick);
    if (!w->streams || !w->gprev || !w->cross || !w->pick) {
        vlr_worker_free(w);
        return 0;
    }
    for (int i = 0; i < c->n_objs; i++)
        w->pick[i] = NAN;
    return 1;
}

void vlr_worker_free(vlr_worker *w)
{
    vl_free(w->streams);
    vl_free(w->gprev);
    vl_free(w->cross);
    vl_free(w->pick);
    w->streams = NULL;
    w->gprev = NULL;
    w->cross = NULL;
    w->pick = NULL;
}

/* ---- compositing ------------------------------------------------------------ */

static void composite(path *p, const float c[3], float alpha) { vlr_over(p->rgb, &p->a, c, alpha); }

static void absorb(path *p, float alpha) { p->a += (1 - p->a) * alpha; }

/* ---- streams ---------------------------------------------------------------- */

/* Put stream s on its sample s->i: s->t, 0 when that lies past the end.
 * Every advance of every stream comes through here. */
static int next_sample(vlr_stream *s)
{
    s->t = s->t0 + ((double)s->i + 0.5) * s->ob->step;
    return s->t < s->t1;
}

/* Place stream s on sample s->i, or on its end. */
static void seek(const path *p, vlr_stream *s)
{
    if (next_sample(s))
        return;
    s->t = s->t1;
    s->state = !p->shadow && (s->ob->toggles & VL_REFRACT) ? ST_EXIT : ST_DONE;
}

/* The streams of the objects ray p may see; returns how many. */
static int open_streams(path *p, vlr_stream *st)
{
    const vlr_ctx *c = p->w->c;
    double *g = p->w->gprev + (size_t)p->level * (size_t)c->sum_surf;
    int n = 0;
    for (int j = 0; j < c->n_objs; j++) {
        const vlr_obj *ob = &c->objs[j];
        vlr_stream *s = &st[n];
        if (!vlr_seen(ob, p->mask) || j == p->skip)
            continue;
        if (!vlr_clip_obj(ob, &p->r, &s->t0, &s->t1, &s->fin, &s->fout))
            continue;
        s->ob = ob;
        s->i = 0;
        s->have_prev = 0;
        s->g = g + ob->surf_off;
        if (ob->type == VL_MIP) {
            s->state = ST_MIP_SCAN;
            s->t = s->t0;
        } else {
            s->state = ST_SAMPLE;
            seek(p, s);
        }
        n++;
    }
    return n;
}

/* ---- refraction --------------------------------------------------------------- */

static double index_of(double rfr) { return rfr > 0 ? rfr : 1; }   /* RFR 0: vacuum */

/* Gradient of the index of refraction at x (world, central differences). */
static void rfr_gradient(const vls_object *o, const double x[3], double g[3])
{
    for (int a = 0; a < 3; a++) {
        double h = o->set.nbhd[a], xp[3], xm[3], np, nm;
        vlp_sample s;
        vl_v3_copy(xp, x);
        vl_v3_copy(xm, x);
        xp[a] += h;
        xm[a] -= h;
        np = index_of(vlp_eval_world(&s, o, xp, VL_RFR) ? s.f[VLR_RFR] : 0);
        nm = index_of(vlp_eval_world(&s, o, xm, VL_RFR) ? s.f[VLR_RFR] : 0);
        g[a] = (np - nm) / (2 * h);
    }
}

/* Index of refraction of ob at depth t of ray p. */
static double index_at(const path *p, const vlr_obj *ob, double t)
{
    double x[3];
    vlp_sample s;
    vl_v3_madd(x, p->r.o, p->r.d, t);
    return index_of(vlp_eval_world(&s, ob->o, x, VL_RFR) ? s.f[VLR_RFR] : 0);
}

/* Ray p is in the medium of index n2 (object obj's; 1: vacuum). */
static void enter(path *p, double n2, int obj)
{
    p->n_cur = n2;
    p->medium = n2 != 1 ? obj : -1;
}

/* Bend ray p into index n2 across a surface of normal nrm (any
 * orientation, any length) crossed between depths ta (the old side) and
 * tb (the new side): refracted, it starts again at tb; mirrored by total
 * internal reflection, at ta, keeping its medium.  Without a usable normal
 * the ray just enters the new medium.  Returns 1 when the ray was bent
 * (it restarts). */
static int bend(path *p, const double nrm[3], double ta, double tb, double n2, int obj)
{
    double N[3], nd[3], o[3];
    vl_v3_copy(N, nrm);
    double len = vl_v3_normalize(N);
    if (!(len > 0) || !isfinite(len)) {
        enter(p, n2, obj);
        return 0;
    }
    double c = -vl_v3_dot(N, p->r.d);
    if (c < 0) {
        vl_v3_scale(N, N, -1);
        c = -c;
    }
    double eta = p->n_cur / n2, k = 1 - eta * eta * (1 - c * c);
    int mirrored = k < 0;
    if (mirrored) {
        vl_v3_madd(nd, p->r.d, N, 2 * c);   /* total internal reflection */
        tb = ta;
    } else {
        vl_v3_scale(nd, p->r.d, eta);
        vl_v3_madd(nd, nd, N, eta * c - sqrt(k));
    }
    double nlen = vl_v3_normalize(nd);
    if (!(nlen > 0) || !isfinite(nlen) || !vl_v3_finite(nd)) {
        /* an index that is not finite gives no direction: as without a
         * normal, the ray enters the medium unbent */
        enter(p, n2, obj);
        return 0;
    }
    if (!mirrored)
        enter(p, n2, obj);
    vl_v3_madd(o, p->r.o, p->r.d, tb);
    vl_v3_copy(p->r.o, o);
    vl_v3_copy(p->r.d, nd);
    p->bends++;
    return 1;
}

/* The sample of stream s at depth t has index n, not the ray's: find
 * where the index changed and bend there.  The bracket is [tprev, t], or
 * [t0, t] for the stream's first sample, t0 having the ray's index (it
 * arrives with it, or starts there after a bend); VLR_LOCATE halvings
 * keep the ray's index at lo and another, n2, at hi.  If lo never moved
 * from t0 the change is where the ray entered: at the face (its normal).
 * Otherwise it lies inside, and the normal is the object's at hi (the
 * sample evaluated there), else the gradient of the index. */
static int refract(path *p, vlr_stream *s, double t, double n)
{
    const vlr_obj *ob = s->ob;
    double lo = s->have_prev ? s->tprev : s->t0, hi = t, n2 = n, nrm[3] = {0, 0, 0}, x[3];
    int inside = s->have_prev;
    for (int it = 0; it < VLR_LOCATE; it++) {
        double mid = 0.5 * (lo + hi), nm = index_at(p, ob, mid);
        if (nm == p->n_cur) {
            lo = mid;
            inside = 1;
        } else {
            hi = mid;
            n2 = nm;
        }
    }
    if (!inside) {
        lo = hi = s->t0;
        if (s->fin >= 0)
            vlr_face_normal(ob->o, s->fin, nrm);
    }
    vl_v3_madd(x, p->r.o, p->r.d, hi);
    if (nrm[0] == 0 && nrm[1] == 0 && nrm[2] == 0) {
        vlp_sample smp;
        if (vlp_eval_world(&smp, ob->o, x, VL_RFR | VLS_NORMAL))
            vl_v3_copy(nrm, smp.n);
    }
    if (nrm[0] == 0 && nrm[1] == 0 && nrm[2] == 0)
        rfr_gradient(ob->o, x, nrm);
    return bend(p, nrm, lo, hi, n2, ob->index);
}

/* End of the interval of a refracting object: out of its medium. */
static int exit_medium(path *p, const vlr_stream *s)
{
    double nrm[3] = {0, 0, 0};
    if (p->medium != s->ob->index || p->n_cur == 1 || p->bends >= VLR_MAX_BENDS)
        return 0;
    if (s->fout >= 0)
        vlr_face_normal(s->ob->o, s->fout, nrm);
    return bend(p, nrm, s->t1, s->t1, 1, -1);
}

/* ---- DVR ------------------------------------------------------------------------ */

static inline void dvr(path *p, const vlr_obj *ob, vlp_sample *smp, int had, const double x[3])
{
    double o = vlr_opacity(smp->f[0]);
    if (o == 0)
        return;
    float alpha = (float)(ob->expo == 1 ? o : 1 - pow(1 - o, ob->expo));
    if (p->shadow) {
        absorb(p, alpha);
        return;
    }
    float c[3];
    vlp_eval_more(smp, had, ob->need_shade);
    vlr_shade(p->w, ob, smp, x, p->r.d, p->depth, c);
    composite(p, c, alpha);
}

/* ---- DSR ------------------------------------------------------------------------ */

/* Field f of ob at depth t of the ray. */
static double field_at(const path *p, const vlr_obj *ob, int f, double t)
{
    double x[3];
    vlp_sample s;
    vl_v3_madd(x, p->r.o, p->r.d, t);
    return vlp_eval_world(&s, ob->o, x, 1 << f) ? s.f[f] : 0;
}

/* Where field f - tau, ga at ta and gb at tb (opposite signs), is zero:
 * Illinois false position keeps the bracket and converges superlinearly. */
static double refine(const path *p, const vlr_obj *ob, int f, double tau, double ta, double ga,
                     double tb, double gb)
{
    double fa = ga, fb = gb;
    int kept = 0;   /* -1: b kept last step, +1: a kept */
    for (int it = 0; it < VLR_REFINE; it++) {
        double tc = ta + (tb - ta) * fa / (fa - fb);
        if (!(tc > ta && tc < tb))
            tc = 0.5 * (ta + tb);
        double gc = field_at(p, ob, f, tc) - tau;
        if (gc == 0)
            return tc;
        if (isnan(gc))
            break;
        if ((gc < 0) == (ga < 0)) {
            ta = tc;
            ga = fa = gc;
            if (kept < 0)
                fb *= 0.5;
            kept = -1;
        } else {
            tb = tc;
            gb = fb = gc;
            if (kept > 0)
                fa *= 0.5;
            kept = 1;
        }
    }
    return ta + (tb - ta) * ga / (ga - gb);
}

/* A surface point of ob at depth t: evaluate, shade, composite. */
static void surface(path *p, const vlr_obj *ob, double t)
{
    double x[3];
    vlp_sample s;
    vl_v3_madd(x, p->r.o, p->r.d, t);
    if (!vlp_eval_world(&s, ob->o, x, VL_O))
        return;
    double o = vlr_opacity(s.f[0]);
    if (o == 0)
        return;
    if (p->shadow) {
        absorb(p, (float)o);
        return;
    }
    float c[3];
    vlp_eval_more(&s, VL_O, ob->need_shade);
    vlr_shade(p->w, ob, &s, x, p->r.d, p->depth, c);
    composite(p, c, (float)o);
}

static void dsr(path *p, vlr_stream *s, const vlp_sample *smp, int hit, double t)
{
    const vlr_obj *ob = s->ob;
    double *cr = p->w->cross + (size_t)p->level * (size_t)p->w->c->max_surf;
    int nc = 0;
    for (int k = 0; k < ob->n_surf; k++) {
        int f = ob->surf[k].field;
        double tau = ob->surf[k].tau, g = (hit ? smp->f[f] : 0) - tau, gp = s->g[k];
        if (s->have_prev && !isnan(g) && !isnan(gp) && (g < 0) != (gp < 0)) {
            double tc = refine(p, ob, f, tau, s->tprev, gp, t, g);
            int j = nc++;
            while (j > 0 && cr[j - 1] > tc) {
                cr[j] = cr[j - 1];
                j--;
            }
            cr[j] = tc;
        }
        s->g[k] = g;
    }
    for (int j = 0; j < nc && p->a < VLR_OPAQUE; j++)
        surface(p, ob, cr[j]);
}

/* ---- MIP ------------------------------------------------------------------------ */

static void mip_scan(path *p, vlr_stream *s)
{
    const vlr_obj *ob = s->ob;
    double best = 0, tbest = 0;
    s->fast_pick = 0;
    if (ob->fast) {
        double *pick = &p->w->pick[ob->index];
        s->fast_pick = vlr_fast_mip(p->w->c, ob, &p->r, s->t0, s->t1, pick, &best, &tbest, s->col);
        s->state = s->fast_pick ? ST_MIP_PICK : ST_DONE;
        s->t = tbest;
        s->pick = (float)vlr_opacity(best);
        return;
    }
    for (s->i = 0; next_sample(s); s->i++) {
        double x[3];
        vlp_sample smp;
        vl_v3_madd(x, p->r.o, p->r.d, s->t);
        if (vlp_eval_world(&smp, ob->o, x, VL_O) && smp.f[0] > best) {
            best = smp.f[0];
            tbest = s->t;
        }
    }
    if (best > 0) {
        s->state = ST_MIP_PICK;
        s->t = tbest;
        s->pick = (float)vlr_opacity(best);
    } else {
        s->state = ST_DONE;
    }
}

static void mip_pick(path *p, const vlr_stream *s)
{
    double x[3];
    vlp_sample smp;
    float c[3];
    if (p->shadow) {
        absorb(p, s->pick);
        return;
    }
    if (s->fast_pick) {
        composite(p, s->col, s->pick);
        return;
    }
    vl_v3_madd(x, p->r.o, p->r.d, s->t);
    vlp_eval_world(&smp, s->ob->o, x, VL_R | VL_G | VL_B | VL_KA);
    vlr_shade_ambient(p->w->c, s->ob, smp.f, c);
    composite(p, c, s->pick);
}

/* ---- the loop ----------------------------------------------------------------------- */

/* One sample of stream s; 1 when the ray bent (restart). */
static int sample(path *p, vlr_stream *s)
{
    const vlr_obj *ob = s->ob;
    double t = s->t, x[3];
    vlp_sample smp;
    int need = p->shadow ? ob->need_shadow : ob->need_scan;
    vl_v3_madd(x, p->r.o, p->r.d, t);
    int hit = vlp_eval_world(&smp, ob->o, x, need);
    if (!p->shadow && (ob->toggles & VL_REFRACT) && p->bends < VLR_MAX_BENDS) {
        double n = index_of(hit ? smp.f[VLR_RFR] : 0);
        if (n != p->n_cur && refract(p, s, t, n))
            return 1;
    }
    if (ob->type == VL_DVR) {
        if (hit)
            dvr(p, ob, &smp, need, x);
    } else {
        dsr(p, s, &smp, hit, t);
    }
    s->tprev = t;
    s->have_prev = 1;
    s->i++;
    seek(p, s);
    return 0;
}

static int event(path *p, vlr_stream *s)
{
    switch (s->state) {
    case ST_MIP_SCAN:
        mip_scan(p, s);
        return 0;
    case ST_MIP_PICK:
        s->state = ST_DONE;
        mip_pick(p, s);
        return 0;
    case ST_EXIT:
        s->state = ST_DONE;
        return exit_medium(p, s);
    default:
        return sample(p, s);
    }
}

/* A ray that meets one DVR object and does not bend: its samples in
 * order, as the event loop below takes them from a single stream, without
 * choosing among streams at each one. */
static void march_one(path *p, vlr_stream *s)
{
    const vlr_obj *ob = s->ob;
    int need = p->shadow ? ob->need_shadow : ob->need_scan;
    const vlp_line ln = {{p->r.o[0], p->r.o[1], p->r.o[2]}, {p->r.d[0], p->r.d[1], p->r.d[2]},
                         s->t0, s->t1, ob->step};
    while (s->state == ST_SAMPLE) {
        vlp_sample smp;
        if (vlp_eval_line(&smp, ob->o, &ln, need, &s->i)) {
            seek(p, s);   /* s->t: the sample's depth */
            dvr(p, ob, &smp, need, smp.x);
            if (p->a >= VLR_OPAQUE)
                return;
            s->i++;
        }
        seek(p, s);
    }
}

static void march(path *p)
{
    const vlr_ctx *c = p->w->c;
    vlr_stream *st = p->w->streams + (size_t)p->level * (size_t)c->n_objs;
    for (;;) {
        int n = open_streams(p, st), bent = 0;
        if (n == 1 && st[0].ob->type == VL_DVR && st[0].ob->fast) {
            /* one fast DVR object on the ray: its whole interval at once */
            vlr_fast_dvr(c, st[0].ob, &p->r, st[0].t0, st[0].t1, p->shadow, p->rgb, &p->a);
            return;
        }
        if (n == 1 && st[0].ob->type == VL_DVR && (p->shadow || !(st[0].ob->toggles & VL_REFRACT))) {
            march_one(p, &st[0]);
            return;
        }
        while (!bent) {
            int k = -1;
            double tb = INFINITY;
            for (int j = 0; j < n; j++)
                if (st[j].state != ST_DONE && st[j].t < tb) {
                    tb = st[j].t;
                    k = j;
                }
            if (k < 0)
                return;
            bent = event(p, &st[k]);
            if (p->a >= VLR_OPAQUE)
                return;
        }
    }
}

void vlr_trace(vlr_worker *w, const vlr_ray *r, int depth, int skip, float rgb[3], float *a)
{
    path p = {.w = w, .r = *r, .depth = depth, .level = depth,
              .mask = depth ? VL_REFLECTINOBJECTS : VL_VISIBLE, .skip = skip, .n_cur = 1, .medium = -1};
    march(&p);
    for (int i = 0; i < 3; i++)
        rgb[i] = p.rgb[i];
    *a = p.a;
}

float vlr_transmit(vlr_worker *w, const vlr_ray *r)
{
    path p = {.w = w, .r = *r, .shadow = 1, .level = w->c->levels - 1, .mask = VL_CASTSHADOWS,
              .skip = -1, .n_cur = 1, .medium = -1};
    march(&p);
    return 1 - p.a;
}

void vlr_trace_primary(vlr_worker *w, const vlr_ray *r, int n, float rgb[][3], float *a)
{
    /* a scene whose one visible object is a fast DVR or MIP object: the
     * one stream march would open for each ray, its fast DVR or MIP scan
     * and pick, without the streams (DVR 256^2, one thread: 4.87 -> 4.66
     * ms) */
    if (w->c->solo) {
        vlr_fast_solo(w, r, n, rgb, a);
        return;
    }
    for (int i = 0; i < n; i++)
        vlr_trace(w, &r[i], 0, -1, rgb[i], &a[i]);
}
