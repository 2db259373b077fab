/*
 * eval.c - running an object's program at a sample (API.md semantics 2-4,
 * and the deformation chain of vlFreeForm, vlBoundary and vlSTF).
 *
 * A sample starts with every field 0 and no normal.  The ops of the plan
 * run in program order on it; a field function runs at its place with the
 * sample as the thread's current sample, so the commands it calls act on
 * it at once (vlp_exec, the same code as the recorded ops).  Re-evaluation
 * (vlTile, central-difference normals, children, vlProject) uses a fresh
 * sample on the C stack running a prefix of the program: nothing is
 * allocated.
 */
#include <math.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "api/api.h"
#include "model/eval.h"
#include "model/plan.h"

/* Whether p lies in the box elo .. ehi (bounds with VLS_EPS to spare). */
static inline int within(const double p[3], const double elo[3], const double ehi[3])
{
    return p[0] >= elo[0] && p[0] <= ehi[0] && p[1] >= elo[1] && p[1] <= ehi[1] &&
           p[2] >= elo[2] && p[2] <= ehi[2];
}

/* within() of the point (q0, q1, q2), x and y compared as an SSE2 pair:
 * one branch where the six compares took six (a NaN is outside either way). */
static inline int within_q(double q0, double q1, double q2, const double elo[3],
                           const double ehi[3])
{
#ifdef __SSE2__
    __m128d q = _mm_set_pd(q1, q0);
    __m128d in = _mm_and_pd(_mm_cmpge_pd(q, _mm_loadu_pd(elo)), _mm_cmple_pd(q, _mm_loadu_pd(ehi)));
    return (_mm_movemask_pd(in) == 3) & (q2 >= elo[2]) & (q2 <= ehi[2]);
#else
    const double q[3] = {q0, q1, q2};
    return within(q, elo, ehi);
#endif
}

static inline int inside(const double p[3], const double lo[3], const double hi[3])
{
    double elo[3] = {lo[0] - VLS_EPS, lo[1] - VLS_EPS, lo[2] - VLS_EPS};
    double ehi[3] = {hi[0] + VLS_EPS, hi[1] + VLS_EPS, hi[2] + VLS_EPS};
    return within(p, elo, ehi);
}

/* Run a user callback as `place` for sample s: the thread's current sample
 * and place are set around it, and the thread's error flag is kept, so a
 * callback's commands never change the flag its caller sees.  The context
 * is saved and restored whole, as one 16-byte move each way: field by
 * field, its one-byte flag made a load wait on stores (4% of Figure 8.3's
 * time). */
#define VLP_CALLBACK(place_, s_, call)                                          \
    do {                                                                        \
        vla_thread saved_;                                                      \
        memcpy(&saved_, &vla_tls, sizeof saved_);                               \
        vla_tls.place = (place_);                                               \
        vla_tls.sample = (s_);                                                  \
        call;                                                                   \
        memcpy(&vla_tls, &saved_, sizeof saved_);                               \
    } while (0)

static void boundary_box(const vls_object *o, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++) {
        lo[a] = 0.5 - 0.5 * o->boundary[a];
        hi[a] = 0.5 + 0.5 * o->boundary[a];
    }
}

/* q (object space) -> p (program point): the free-form deformations
 * undone, last first, then the spatial transfer functions in order.
 * 0 when the point leaves the boundary (an empty sample). */
static int deform(const vls_object *o, const double q[3], double p[3], vlp_sample *s)
{
    double lo[3], hi[3];
    vl_v3_copy(p, q);
    for (int i = o->n_ffd - 1; i >= 0; i--)
        if (!vlp_ffd_invert(&o->ffd[i], p, p))
            return 0;
    boundary_box(o, lo, hi);
    if (!inside(p, lo, hi))
        return 0;
    for (int i = 0; i < o->n_stf; i++) {
        vlvector pt = {p[0], p[1], p[2]};
        VLP_CALLBACK(VLA_STF, s, o->stf[i].f(pt, o->stf[i].misc));
        vl_v3_copy(p, pt);
    }
    /* API.md vlSTF: a point outside the boundary -> empty sample */
    return inside(p, lo, hi);
}

static void sample_init(vlp_sample *s, const vls_object *o)
{
    s->obj = o;
    memset(s->f, 0, sizeof s->f);
    vl_v3_set(s->n, 0, 0, 0);
    s->fsrc = NULL;
    s->fnp = NULL;
    s->empty = 0;
    s->secondary = 0;
    s->raw = 0;
    s->pc = 0;
    s->allowed = 0;
    s->kid_valid = 0;
}

/* d = (a, b, c), the first two as one 16-byte store where there is SSE2.
 * Points are then read as vectors (exec_function's copy of p is one
 * 16-byte load and one 8-byte load): a load that spans two smaller
 * stores waits for them to reach the cache instead of taking their data
 * (no store forwarding), and in Figure 8.3 that wait was 16% of the
 * render's time (perf). */
static inline void store3(double d[3], double a, double b, double c)
{
#ifdef __SSE2__
    _mm_storeu_pd(d, _mm_set_pd(b, a));
#else
    d[0] = a, d[1] = b;
#endif
    d[2] = c;
}

/* q = M^-1 x for an object only scaled and moved (inv_diag). */
static inline void diag_point(const vls_object *o, const double x[3], double q[3])
{
    const double(*m)[4] = o->inv.m;
    q[0] = m[0][0] * x[0] + m[0][3];
    q[1] = m[1][1] * x[1] + m[1][3];
    q[2] = m[2][2] * x[2] + m[2][3];
}

/* The object-space point q = M^-1 x.  vl_mat_point written out: the
 * hottest lines (through vl_mat_point and copies, Figure 8.3 at 128^2
 * took 2442M instructions against 2225M); for an object that is only
 * scaled and moved, its diagonal: the same bits for a finite x, and for
 * another the sample is empty either way (a coordinate that is not finite
 * fails the region test, which a raw sample, a point an STF gave, does
 * not take: it takes the full product).  5% of Figure 8.3's time. */
static inline __attribute__((always_inline)) void object_point(const vls_object *o,
                                                               const double x[3], int raw,
                                                               double q[3])
{
    const double(*m)[4] = o->inv.m;
    const double x0 = x[0], x1 = x[1], x2 = x[2];
    if (o->inv_diag && !raw) {
        diag_point(o, x, q);
    } else {
        q[0] = m[0][0] * x0 + m[0][1] * x1 + m[0][2] * x2 + m[0][3];
        q[1] = m[1][0] * x0 + m[1][1] * x1 + m[1][2] * x2 + m[1][3];
        q[2] = m[2][0] * x0 + m[2][1] * x1 + m[2][2] * x2 + m[2][3];
    }
}

/* s's points x, q and p = q. */
static inline void place(vlp_sample *s, const double x[3], const double q[3])
{
    store3(s->x, x[0], x[1], x[2]);
    store3(s->q, q[0], q[1], q[2]);
    store3(s->p, q[0], q[1], q[2]);
}

/* Place s at world point x: q and p (p = q for a raw sample); 0 for an
 * empty sample.  Without free-form deformations and spatial transfer
 * functions the chain is p = q and its boundary test is the region test
 * (the region is then the boundary box), so it is not run. */
static inline __attribute__((always_inline)) int locate(vlp_sample *s, const vls_object *o,
                                                        const double x[3], int raw)
{
    double q[3];
    sample_init(s, o);
    s->raw = raw;
    object_point(o, x, raw, q);
    place(s, x, q);
    if (raw || (within_q(q[0], q[1], q[2], o->elo, o->ehi) &&
                ((!o->n_ffd && !o->n_stf) || deform(o, s->q, s->p, s))))
        return 1;
    s->empty = 1;
    return 0;
}

static inline void exec_op(vlp_sample *s, const vlp_op *op);

static void run_plan(vlp_sample *s, int end, const vlp_plan_bits *plan)
{
    const vls_object *o = s->obj;
    for (int i = 0; i < end; i++)
        if (vlp_plan_has(plan, i)) {
            s->pc = i;
            exec_op(s, &o->ops[i]);
        }
}

static inline __attribute__((always_inline)) void run_list(vlp_sample *s, const vlp_oplist *l)
{
    const vlp_op *ops = s->obj->ops;
    for (int k = 0; k < l->n; k++) {
        s->pc = l->op[k];
        exec_op(s, &ops[s->pc]);
    }
}

static void run(vlp_sample *s, int end, int need)
{
    vlp_plan_bits plan;
    vlp_plan(s->obj, end, need, &plan);
    run_plan(s, end, &plan);
}

static inline void restart(vlp_sample *s)
{
    memset(s->f, 0, sizeof s->f);
    vl_v3_set(s->n, 0, 0, 0);
    s->fsrc = NULL;
}

static inline __attribute__((always_inline)) int eval_world(vlp_sample *s, const vls_object *o,
                                                             const double x[3], int need)
{
    if (!locate(s, o, x, 0))
        return 0;
    if (need == VL_O && o->an)
        run_list(s, &o->an->first_ops);
    else
        run(s, o->n_ops, need);
    return 1;
}

int vlp_eval_world(vlp_sample *s, const vls_object *o, const double x[3], int need)
{
    return eval_world(s, o, x, need);
}

static inline __attribute__((always_inline)) void call_function(vlp_sample *s, const vlp_op *op);

/* vlp_eval_line for an object only scaled and moved and not deformed:
 * the loop of eval_world less what does not change along the line.  The
 * callback context (place and sample) is set once for the line instead of
 * around each call, and the error flag is given back after each field
 * function (the only callers of commands here: other ops' callbacks,
 * through VLP_CALLBACK or sweep.c's TRAJ_CALLBACK, keep the flag), so
 * every callback starts with its caller's flag; a sample resets only what
 * its ops may change, and a field function's p and mask are forgotten
 * when it returns, as exec_function gives back its caller's.
 * Figure 8.3, one thread: 1448 -> 1244 ms a frame.  With fn_maps (the ops
 * one field function and then transfer functions: the analysis's),
 * the function's mask, p and op index are set once for the line, as no
 * other op reads them, and the ops are not dispatched at each sample
 * (its filter is set at each call: the function may change it):
 * 1244 -> 1193 ms. */
static inline __attribute__((always_inline)) int line_lean(vlp_sample *s, const vls_object *o,
                                                          const vlp_line *ln, long *i, int fn_maps)
{
    const vlp_analysis *an = o->an;
    const vlp_op *ops = o->ops;
    const int *list = an->first_ops.op, n = an->first_ops.n;
    int hit = 0;
    long k;
    vla_thread saved;
    vlvector p;
    /* fn_maps: the function's terms, and a lone transfer function's, as
     * locals, which the function cannot change: read from the ops again
     * after each call, as they must be, they held up the sample's opacity
     * (Figure 8.3 1198 -> 1002 ms a frame) */
    void (*fn)(vlvector p, void *misc) = NULL;
    void *misc = NULL;
    vld_filter filter = {0};
    const vls_mapping *map = NULL;
    int map_fields = 0, map_j = 0, map_src = 0;
    sample_init(s, o);
    memcpy(&saved, &vla_tls, sizeof saved);
    vla_tls.place = VLA_FIELDFN;
    vla_tls.sample = s;
    if (fn_maps) {
        const vlp_op *f = &ops[list[0]];
        fn = f->fn, misc = f->misc, filter = f->filter;
        if (n == 2) {
            const vlp_op *m = &ops[list[1]];
            map = m->map, map_fields = m->fields, map_j = m->j, map_src = m->src;
        }
        s->pc = list[0];
        s->allowed = f->fields;
        s->fnp = p;
    }
    for (k = *i;; k++) {
        double t = ln->t0 + ((double)k + 0.5) * ln->h, x[3], q[3];
        if (!(t < ln->t1))
            break;
        vl_v3_madd(x, ln->o, ln->d, t);
        diag_point(o, x, q);
        if (!within_q(q[0], q[1], q[2], o->elo, o->ehi))
            continue;
        place(s, x, q);
        restart(s);
        s->kid_valid = 0;
        if (fn_maps) {
            vl_v3_copy(p, s->p);
            s->filter = filter;
            fn(p, misc);
            vla_tls.error = saved.error;
            if (map) {
                vlp_set(s, map_fields, vlp_map_value(map, map_j, s->f[map_src]));
            } else {
                for (int j = 1; j < n; j++) {
                    const vlp_op *op = &ops[list[j]];
                    vlp_set(s, op->fields, vlp_map_value(op->map, op->j, s->f[op->src]));
                }
            }
        } else {
            for (int j = 0; j < n; j++) {
                const vlp_op *op = &ops[s->pc = list[j]];
                if (op->kind == VLP_FUNCTION) {
                    call_function(s, op);
                    vla_tls.error = saved.error;
                    s->allowed = 0;
                    s->fnp = NULL;
                } else {
                    exec_op(s, op);
                }
            }
        }
        if (s->f[0] > 0) {
            hit = 1;
            break;
        }
    }
    if (fn_maps)
        s->pc = list[n - 1];   /* the last op run, as eval_world leaves it */
    s->allowed = 0;
    s->fnp = NULL;
    memcpy(&vla_tls, &saved, sizeof saved);
    *i = k;
    return hit;
}

static int eval_line_lean(vlp_sample *s, const vls_object *o, const vlp_line *ln, long *i)
{
    if (o->an->fn_maps)
        return line_lean(s, o, ln, i, 1);
    return line_lean(s, o, ln, i, 0);
}

int vlp_eval_line(vlp_sample *s, const vls_object *o, const vlp_line *ln, int need, long *i)
{
    if (need == VL_O && o->an && o->inv_diag && !o->n_ffd && !o->n_stf)
        return eval_line_lean(s, o, ln, i);
    for (long k = *i;; k++) {
        double t = ln->t0 + ((double)k + 0.5) * ln->h, x[3];
        if (!(t < ln->t1)) {
            *i = k;
            return 0;
        }
        vl_v3_madd(x, ln->o, ln->d, t);
        if (eval_world(s, o, x, need) && s->f[0] > 0) {
            *i = k;
            return 1;
        }
    }
}

void vlp_eval_more(vlp_sample *s, int had, int need)
{
    const vls_object *o = s->obj;
    if (s->empty)
        return;
    if (had == VL_O && need == (VLS_ALLFIELDS | VLS_NORMAL) && o->an && o->an->cont) {
        run_list(s, &o->an->more_ops);
        return;
    }
    restart(s);
    run(s, o->n_ops, need | had);
}

/* A program prefix [0, end) evaluated for `need` at world point x, as a
 * secondary sample of s's object. */
static void prefix_at(vlp_sample *t, const vlp_sample *s, const double x[3], int end, int need)
{
    const vlp_analysis *an = s->obj->an;
    if (!locate(t, s->obj, x, s->raw))
        return;
    t->secondary = 1;
    for (int k = 0; an && need == VL_F && k < an->n_prefix; k++)
        if (an->prefix[k].end == end) {
            run_list(t, &an->prefix[k].ops);   /* vlEstimateNormal's, planned once */
            return;
        }
    run(t, end, need);
}

/* ---- the ops ------------------------------------------------------------- */

/* vlp_set, with src the op that set F (a dataset's, whose gradient
 * vlEstimateNormal may use) or NULL. */
static void set_fields(vlp_sample *s, int fields, double v, const vlp_op *src)
{
    vlp_set(s, fields, v);
    if (!(fields & VL_F) || !src)
        return;
    const vls_object *o = s->obj;
    if (!(src >= o->ops && src < o->ops + o->n_ops)) {
        s->fsrc_copy = *src;   /* a field function's op lives on its caller's stack */
        src = &s->fsrc_copy;
    }
    s->fsrc = src;
}

/* frac for vlTile, with the periods closed at the top: a positive whole
 * x maps to 1, so tiling by 1 leaves the domain [0,1] as it is. */
static double tile_frac(double x)
{
    double f = x - floor(x);
    return f == 0 && x > 0 ? 1 : f;
}

static void exec_tile(vlp_sample *s, const vlp_op *op)
{
    vlp_sample t;
    double pt[3], x[3];
    for (int a = 0; a < 3; a++)
        pt[a] = tile_frac(s->p[a] * op->t[a]);
    vl_mat_point(x, &s->obj->m, pt);
    /* the fields as defined so far, at the tiled point: the prefix before
     * this op (in a field function, before the function) */
    sample_init(&t, s->obj);
    vl_v3_copy(t.x, x);
    vl_v3_copy(t.q, pt);
    vl_v3_copy(t.p, pt);
    t.secondary = s->secondary;
    t.raw = s->raw;
    run(&t, s->pc, op->fields);
    for (int i = 0; i < VLS_NFIELDS; i++)
        if (op->fields & (1 << i))
            s->f[i] = t.f[i];
    if (op->fields & VL_F)
        s->fsrc = NULL;   /* a tiled dataset's gradient is not the dataset's */
}

static void exec_estimate(vlp_sample *s)
{
    const vls_object *o = s->obj;
    if (s->secondary) {
        vl_v3_set(s->n, 0, 0, 0);   /* API.md vlEstimateNormal: a secondary sample never estimates */
        return;
    }
    if ((o->set.toggles & VL_DATASETNORMALS) && s->fsrc && !o->n_stf && !o->n_ffd) {
        /* the dataset's own gradient through its filter, in the unit domain,
         * taken to world space by the inverse transpose: N = -M^-T grad */
        const vlp_op *d = s->fsrc;
        double g[3];
        vld_gradient(d->ds, &d->filter, s->p, g);
        if (d->normalise && d->ds->max > d->ds->min)
            vl_v3_scale(g, g, (d->ds->nmax - d->ds->nmin) / (d->ds->max - d->ds->min));
        vl_mat_dir_t(s->n, &o->inv, g);
        vl_v3_scale(s->n, s->n, -1);
        return;
    }
    /* central differences in world space with the neighbourhood offsets,
     * re-running the program up to this op (vlDataset's gradient is not
     * used with deformations: the chain rule through a user STF is unknown) */
    for (int a = 0; a < 3; a++) {
        vlp_sample t;
        double xp[3], xm[3], fp, fm;
        vl_v3_copy(xp, s->x);
        vl_v3_copy(xm, s->x);
        xp[a] += o->set.nbhd[a];
        xm[a] -= o->set.nbhd[a];
        prefix_at(&t, s, xp, s->pc, VL_F);
        fp = t.empty ? 0 : t.f[9];
        prefix_at(&t, s, xm, s->pc, VL_F);
        fm = t.empty ? 0 : t.f[9];
        s->n[a] = -(fp - fm) / (2 * o->set.nbhd[a]);
    }
}

/* Field function op's call for s, the thread's callback context already
 * s's: a copy of p (API.md vlFunction); the commands the function calls
 * read it, so moving p moves them (chapter 8.6.7) and nothing else. */
static inline __attribute__((always_inline)) void call_function(vlp_sample *s, const vlp_op *op)
{
    vlvector p = {s->p[0], s->p[1], s->p[2]};
    s->allowed = op->fields;
    s->filter = op->filter;
    s->fnp = p;
    op->fn(p, op->misc);
}

/* The ops that call the user: a field function inline (most programs run
 * one at every sample), a normal function out of line. */
static inline void exec_function(vlp_sample *s, const vlp_op *op)
{
    int allowed = s->allowed;
    const double *fnp = s->fnp;
    /* The filter is read only inside a field function (fields.c's
     * current_filter), and each sets its own, so sample_init leaves it
     * alone and only a function a function runs (fnp set) must give its
     * caller's back.  Not saving it at the top also spares a load that
     * waited on stores of it (no store forwarding: 6% of Figure 8.3's
     * time, perf). */
    vld_filter filter;
    if (fnp)
        filter = s->filter;
    VLP_CALLBACK(VLA_FIELDFN, s, call_function(s, op));
    s->allowed = allowed;
    if (fnp)
        s->filter = filter;
    s->fnp = fnp;
}

static __attribute__((noinline)) void exec_normal(vlp_sample *s, const vlp_op *op)
{
    vlvector p = {s->p[0], s->p[1], s->p[2]};   /* changes to p are discarded */
    VLP_CALLBACK(VLA_NORMALFN, s, op->nfn(s->n, p, op->misc));
}

/* One op on sample s: vlp_exec, inline in the program's loops. */
static inline __attribute__((always_inline)) void exec_op(vlp_sample *s, const vlp_op *op)
{
    /* the two kinds most programs run at every sample as plain branches:
     * the switch's indirect jump cost 5% of Figure 8.3's time */
    if (op->kind == VLP_FUNCTION) {
        exec_function(s, op);
        return;
    }
    if (op->kind == VLP_MAP) {
        vlp_set(s, op->fields, vlp_map_value(op->map, op->j, s->f[op->src]));
        return;
    }
    switch (op->kind) {
    case VLP_FUNCTION:
    case VLP_MAP:
        break;   /* above */
    case VLP_SET:
        vlp_set(s, op->fields, op->c);
        break;
    case VLP_DATASET: {
        double v = vld_sample(op->ds, &op->filter, s->p);
        set_fields(s, op->fields, op->normalise ? vld_normalise(op->ds, v) : v, op);
        break;
    }
    case VLP_LATHE:
        vlp_set(s, op->fields, vlp_lathe_value(op, s->p));
        break;
    case VLP_SWEEP:
        vlp_set(s, op->fields, vlp_sweep_value(op, s->p));
        break;
    case VLP_TEXTURE:
        vlp_set(s, op->fields, vlp_texture_value(op, s->p));
        break;
    case VLP_TILE:
        exec_tile(s, op);
        break;
    case VLP_ESTIMATE_NORMAL:
        exec_estimate(s);
        break;
    case VLP_NORMAL:
        exec_normal(s, op);
        break;
    case VLP_FLIP_NORMAL:
        vl_v3_scale(s->n, s->n, -1);
        break;
    }
}

void vlp_exec(vlp_sample *s, const vlp_op *op) { exec_op(s, op); }

/* ---- children, projection, fields at a point ---------------------------- */

const vlp_child *vlp_child_eval(vlp_sample *s, int i, int need)
{
    static _Thread_local vlp_child spare;   /* children past the cache */
    vlp_child *k = i < VLP_KIDCACHE ? &s->kids[i] : &spare;
    if (i < VLP_KIDCACHE && !(s->kid_valid & (1u << i))) {
        k->done = 0;
        s->kid_valid |= 1u << i;
    } else if (i >= VLP_KIDCACHE) {
        k->done = 0;
    }
    if ((k->done & need) == need)
        return k;
    vlp_sample c;
    need |= k->done;
    k->empty = !vlp_eval_world(&c, s->obj->children[i], s->x, need);
    memcpy(k->f, c.f, sizeof k->f);
    vl_v3_copy(k->n, c.n);
    k->done = need;
    return k;
}

int vlp_project(vlp_sample *s, double p[3])
{
    const vls_object *o = s->obj;
    double dir[3];
    int need = 0;
    vl_v3_scale(dir, s->n, -1);
    if (vl_v3_normalize(dir) == 0 || o->n_surf == 0)
        return 0;
    for (int i = 0; i < o->n_surf; i++)
        need |= 1 << o->surf[i].field;
    double t1 = vls_diagonal(o), h = vls_march_step(o);   /* across the world box */
    if (!isfinite(t1) || !isfinite(h))
        return 0;   /* an unbounded box: no march across it ends */
    double prev[VLS_NFIELDS], x[3];
    vlp_sample t;
    prefix_at(&t, s, s->x, s->pc, need);
    memcpy(prev, t.f, sizeof prev);
    for (double d = h; d <= t1 + h; d += h) {
        vl_v3_madd(x, s->x, dir, d);
        prefix_at(&t, s, x, s->pc, need);
        if (t.empty)
            continue;
        for (int i = 0; i < o->n_surf; i++) {
            int f = o->surf[i].field;
            double tau = o->surf[i].tau;
            if ((prev[f] - tau) * (t.f[f] - tau) > 0 && t.f[f] != tau)
                continue;
            /* bracketed in [d - h, d]: bisect */
            double lo = d - h, hi = d, glo = prev[f] - tau;
            for (int it = 0; it < 40; it++) {
                double mid = 0.5 * (lo + hi);
                vl_v3_madd(x, s->x, dir, mid);
                prefix_at(&t, s, x, s->pc, need);
                double g = (t.empty ? 0 : t.f[f]) - tau;
                if ((g > 0) == (glo > 0) && g != 0) {
                    lo = mid;
                    glo = g;
                } else {
                    hi = mid;
                }
            }
            vl_v3_madd(x, s->x, dir, hi);
            prefix_at(&t, s, x, s->pc, need);
            vl_v3_copy(p, t.p);
            return 1;
        }
        memcpy(prev, t.f, sizeof prev);
    }
    return 0;
}

double vlp_field_at(const vls_object *o, const double p[3], int idx)
{
    vlp_sample t;
    sample_init(&t, o);
    t.raw = 1;
    vl_v3_copy(t.p, p);
    vl_v3_copy(t.q, p);
    vl_mat_point(t.x, &o->m, p);
    run(&t, o->n_ops, 1 << idx);
    return t.f[idx];
}
