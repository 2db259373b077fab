/*
 * eval.h - the evaluator (prefix vlp_): a program run at one sample.
 *
 * A vlp_sample is the state of one sample of one object: the point, the
 * ten fields, the normal, a cache of its children's results.  It lives on
 * the caller's stack; the evaluator allocates nothing.  User callbacks reach "their" sample
 * through vla_tls.sample, set around each call, or once for a line of
 * samples (vlp_eval_line) (API.md: the flag and the sample are per
 * thread).
 *
 * Points: `x` is the world point; `q` the object-space point before
 * deformation (q = M^-1 x); `p` the point the program sees (q through the
 * inverse free-form deformations and the spatial transfer functions).
 */
#ifndef VLP_EVAL_H
#define VLP_EVAL_H

#include "model/program.h"
#include "io/io.h"

/* Children whose results a sample caches (vlChildField ...); children past
 * these are evaluated again at each query. */
#define VLP_KIDCACHE 16

typedef struct vlp_child {
    int done;                       /* bits computed for this sample */
    int empty;
    double f[VLS_NFIELDS];
    double n[3];
} vlp_child;

typedef struct vlp_sample {
    const vls_object *obj;
    double x[3], q[3], p[3];
    double f[VLS_NFIELDS];
    double n[3];
    const vlp_op *fsrc;             /* the vlDataset op that last set F, or NULL */
    vlp_op fsrc_copy;               /* that op, when a field function's command
                                       (whose op does not outlive it) set F */
    const double *fnp;              /* the running field function's p (which it may
                                       change for the commands it calls), or NULL */
    int empty;                      /* deformed outside the boundary: all fields 0 */
    int secondary;                  /* a secondary point: never estimates normals */
    int raw;                        /* points are program points as they are: the
                                       deformation chain is not run (the fields an
                                       STF reads, and their re-evaluations) */
    int pc;                         /* index of the op running */
    int allowed;                    /* fields the running field function may set */
    vld_filter filter;              /* filter of commands a field function calls */
    unsigned kid_valid;             /* bit i: kids[i] belongs to this sample */
    vlp_child kids[VLP_KIDCACHE];
} vlp_sample;

/* Evaluate object o at world point x for the fields and normal in `need`
 * (bits of VL_O..VL_F and VLS_NORMAL).  Fields not needed are left 0 or
 * hold whatever the run computed.  Returns 0 for an empty sample (outside
 * the sampled region or deformed out of the boundary: every field 0). */
int vlp_eval_world(vlp_sample *s, const vls_object *o, const double x[3], int need);

/* A line of samples of one object: depths t = t0 + (k + 1/2) h, k >= 0,
 * t < t1, at the world points o + t d (the renderer's march). */
typedef struct vlp_line {
    double o[3], d[3];
    double t0, t1, h;
} vlp_line;

/* Evaluate object o for `need` (as vlp_eval_world) at the samples of line
 * ln from sample *i on, until one is not empty and its opacity is above 0
 * (the first a renderer composites): 1 then, with s that sample and *i its
 * index; 0 when none is left (*i is then past the last).  One loop for the
 * samples a ray passes over, most of them transparent. */
int vlp_eval_line(vlp_sample *s, const vls_object *o, const vlp_line *ln, int need, long *i);

/* Continue a sample evaluated for `had` so that it also holds `need`
 * (the renderer's lazy rule: opacity first, the rest where it is not 0). */
void vlp_eval_more(vlp_sample *s, int had, int need);

/* Run one op at once on the current sample (a command called from a field
 * function): the same code as a recorded op. */
void vlp_exec(vlp_sample *s, const vlp_op *op);
/* The fields of s in `fields` (bits of VL_O..VL_F) set to v: vlSet's op,
 * inline as field functions call it once a sample. */
static inline void vlp_set(vlp_sample *s, int fields, double v)
{
    for (unsigned b = (unsigned)fields & VLS_ALLFIELDS; b; b &= b - 1)
        s->f[__builtin_ctz(b)] = v;   /* the named fields only: one pass for one field */
    if (fields & VL_F)
        s->fsrc = NULL;   /* F is no dataset's: its gradient is not one */
}

/* Child i of the sample's object, evaluated (and cached) for `need`. */
const vlp_child *vlp_child_eval(vlp_sample *s, int i, int need);

/* vlProject: march from the sample along -N to a vlSurface level. */
int vlp_project(vlp_sample *s, double p[3]);

/* The fields of the whole program at an object-space point (vlField in a
 * spatial transfer function). */
double vlp_field_at(const vls_object *o, const double p[3], int idx);

/* Template lookups of the sweep ops (sweep.c): the template's value at the
 * program point p, normalised as the op says. */
double vlp_lathe_value(const vlp_op *op, const double p[3]);
double vlp_sweep_value(const vlp_op *op, const double p[3]);
double vlp_texture_value(const vlp_op *op, const double p[3]);

/* Records up to which vlp_map_value counts the records at or below x
 * rather than searching: the count's compares do not wait on each other. */
#define VLP_MAP_COUNT 16

/* Transfer function: component j of mapping m at x (mapping.c makes the
 * mappings, sorted, no x twice; inline, as each sample of a mapped field
 * reads one). */
static inline double vlp_map_value(const vls_mapping *m, int j, double x)
{
    int n = m->n, k = m->k;
    const double *xs = m->x, *v = m->v;
    if (x != x)
        return 0;   /* NaN lies in no range */
    if (x >= xs[n - 1])
        return v[(size_t)(n - 1) * (size_t)k + (size_t)j];
    if (x < xs[0])
        return m->type == VL_RAMP ? v[j] : 0;
    int lo = 0;   /* the last record at or below x: xs[lo] <= x < xs[lo + 1] */
    if (n <= VLP_MAP_COUNT) {
        for (int i = 1; i < n - 1; i++)
            lo += xs[i] <= x;
    } else {
        int hi = n - 1;
        while (hi - lo > 1) {
            int mid = lo + (hi - lo) / 2;
            if (xs[mid] <= x)
                lo = mid;
            else
                hi = mid;
        }
    }
    double a = v[(size_t)lo * (size_t)k + (size_t)j];
    if (m->type == VL_LOOKUP)
        return a;
    double b = v[(size_t)(lo + 1) * (size_t)k + (size_t)j];
    return a + (x - xs[lo]) / (xs[lo + 1] - xs[lo]) * (b - a);
}

/* Inverse of free-form deformation d: the u in [0,1]^3 with B(u) = q;
 * 0 when q is not in the deformed domain (ffd.c). */
int vlp_ffd_invert(const vls_ffd *d, const double q[3], double u[3]);
/* B(u) of free-form deformation d. */
void vlp_ffd_eval(const vls_ffd *d, const double u[3], double q[3]);
/* Build d's acceleration grid (when its object closes): 0 when memory runs
 * out; vlp_ffd_release frees it. */
int vlp_ffd_prepare(vls_ffd *d);
void vlp_ffd_release(vls_ffd *d);

/* Voxelise a prepared scene as vz says (voxelize.c). */
vlenum vlp_voxelize(const vls_scene *s, const vlvoxelize *vz, char why[VLI_WHY]);

#endif
