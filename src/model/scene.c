/*
 * scene.c - life of scenes, objects and resources, and vls_prepare, which
 * turns the recorded transforms into each object's matrices and boxes.
 */
#include <math.h>
#include <string.h>

#include "model/scene.h"
#include "model/eval.h"

int vls_field_index(vlint field)
{
    for (int i = 0; i < VLS_NFIELDS; i++)
        if (field == (1 << i))
            return i;
    return -1;
}

/* ---- resources ---------------------------------------------------------- */

void *vls_res_find(const vls_resources *r, int kind, int id)
{
    for (int i = 0; i < r->kind[kind].n; i++)
        if (r->kind[kind].items[i].id == id)
            return r->kind[kind].items[i].ptr;
    return NULL;
}

int vls_res_add(vls_resources *r, int kind, int id, void *ptr)
{
    vls_resource *slot = VL_PUSH(r->kind[kind].items, r->kind[kind].n, r->kind[kind].cap);
    if (!slot)
        return 0;
    slot->id = id;
    slot->ptr = ptr;
    return 1;
}

void vls_mapping_free(vls_mapping *m)
{
    if (!m)
        return;
    vl_free(m->x);
    vl_free(m->v);
    vl_free(m);
}

void vls_trajectory_free(vls_trajectory *t)
{
    if (!t)
        return;
    vl_free(t->data);
    vl_free(t);
}

void vls_dataset_free(vld_dataset *d)
{
    if (!d)
        return;
    vld_store_release(d->store);
    vl_free(d);
}

void vls_res_free(vls_resources *r)
{
    for (int k = 0; k < VLS_NRES; k++) {
        for (int i = 0; i < r->kind[k].n; i++) {
            void *p = r->kind[k].items[i].ptr;
            if (k == VLS_DATASET) vls_dataset_free(p);
            else if (k == VLS_MAPPING) vls_mapping_free(p);
            else vls_trajectory_free(p);
        }
        vl_free(r->kind[k].items);
    }
    memset(r, 0, sizeof *r);
}

/* ---- scenes and objects ----------------------------------------------------- */

vls_scene *vls_scene_new(void)
{
    vls_scene *s = vl_calloc(1, sizeof *s);
    if (!s)
        return NULL;
    /* API.md defaults: toggles, step sizes 1 1, neighbourhood 1 1 1, DVR,
     * linear filter, ray depth 2, black background, super-sampling 1 */
    s->set.toggles = VL_CASTSHADOWS | VL_DATASETNORMALS | VL_RECEIVELIGHT |
                     VL_REFLECTINOBJECTS | VL_VISIBLE;
    s->set.step = s->set.step_ref = 1;
    vl_v3_set(s->set.nbhd, 1, 1, 1);
    s->set.render_type = VL_DVR;
    s->set.filter = (vld_filter){VL_LINEAR, 0, 0};
    s->ray_depth = 2;
    s->ss = 1;
    s->image_bits = 8;
    /* no vlAmbient: no ambient light (the chapter's programs all set one) */
    return s;
}

void vls_object_free(vls_object *o)
{
    if (!o)
        return;
    for (int i = 0; i < o->n_children; i++)
        vls_object_free(o->children[i]);
    vl_free(o->children);
    vl_free(o->ops);
    vl_free(o->stf);
    for (int i = 0; i < o->n_ffd; i++)
        vlp_ffd_release(&o->ffd[i]);
    vl_free(o->ffd);
    vl_free(o->surf);
    for (int i = 0; i < o->n_rtex; i++)
        vl_free(o->rtex[i].filename);
    vl_free(o->rtex);
    vlp_analysis_free(o->an);
    vl_free(o);
}

void vls_scene_free(vls_scene *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->n_objects; i++)
        vls_object_free(s->objects[i]);
    vl_free(s->objects);
    vl_free(s->lights);
    vl_free(s->image);
    for (int i = 0; i < s->n_vox; i++)
        vl_free(s->vox[i].filename);
    vl_free(s->vox);
    vls_res_free(&s->res);
    vl_free(s);
}

vls_object *vls_object_new(const vls_settings *set)
{
    vls_object *o = vl_calloc(1, sizeof *o);
    if (!o)
        return NULL;
    o->set = *set;
    vl_mat_identity(&o->xform);
    vl_v3_set(o->boundary, 1, 1, 1);
    return o;
}

/* ---- prepare ---------------------------------------------------------------- */

/* The object-space region an object samples: the unit domain scaled about
 * its centre by the boundary, grown to bound the free-form control points. */
static void object_region(vls_object *o)
{
    for (int a = 0; a < 3; a++) {
        o->dlo[a] = 0.5 - 0.5 * o->boundary[a];
        o->dhi[a] = 0.5 + 0.5 * o->boundary[a];
    }
    for (int f = 0; f < o->n_ffd; f++) {
        const vls_ffd *d = &o->ffd[f];
        for (int i = 0; i < 64; i++) {
            const double *c = d->c[i / 16][(i / 4) % 4][i % 4];
            for (int a = 0; a < 3; a++) {
                o->dlo[a] = fmin(o->dlo[a], c[a]);
                o->dhi[a] = fmax(o->dhi[a], c[a]);
            }
        }
    }
    vls_region_margin(o);
}

void vls_region_margin(vls_object *o)
{
    for (int a = 0; a < 3; a++) {
        o->elo[a] = o->dlo[a] - VLS_EPS;
        o->ehi[a] = o->dhi[a] + VLS_EPS;
    }
}

/* The map of [0,1]^3 onto the box bounding o's children, from the
 * children's boxes in o's frame (as local_object leaves them). */
static void child_box(const vls_object *o, vl_mat4 *box)
{
    double lo[3] = {0}, hi[3] = {0}, ext[3];
    for (int i = 0; i < o->n_children; i++) {
        const vls_object *c = o->children[i];
        for (int a = 0; a < 3; a++) {
            lo[a] = i == 0 ? c->lo[a] : fmin(lo[a], c->lo[a]);
            hi[a] = i == 0 ? c->hi[a] : fmax(hi[a], c->hi[a]);
        }
    }
    vl_mat4 s, tr;
    for (int a = 0; a < 3; a++)
        ext[a] = hi[a] - lo[a] > 0 ? hi[a] - lo[a] : 1;
    vl_mat_scale(&s, ext[0], ext[1], ext[2]);
    vl_mat_translate(&tr, lo[0], lo[1], lo[2]);
    vl_mat_mul(box, &tr, &s);
}

/* The matrix of o when its ancestors' transforms are `outer` (API.md
 * semantics 1: a parent's M is its transforms times the map of [0,1]^3
 * onto the box bounding its children in its own frame); the children's
 * boxes must be those in o's frame. */
static void object_matrix(vls_object *o, const vl_mat4 *outer)
{
    vl_mat4 t, box;
    vl_mat_mul(&t, outer, &o->xform);
    if (o->n_children) {
        child_box(o, &box);
        vl_mat_mul(&o->m, &t, &box);
    } else {
        o->m = t;
    }
}

/* Bottom-up pass: each object's matrix and box in its parent's frame
 * (o->m, o->lo, o->hi), children first; a parent's box needs only its
 * children's.  With place_object each object is visited twice, whatever
 * the nesting: preparing each subtree once for its box and again for its
 * placement, as an earlier version did, cost 2^depth (a chain of 32
 * nested objects never finished). */
static void local_object(vls_object *o)
{
    vl_mat4 id;
    vl_mat_identity(&id);
    object_region(o);
    for (int i = 0; i < o->n_children; i++)
        local_object(o->children[i]);
    object_matrix(o, &id);
    vl_mat_box(o->lo, o->hi, &o->m, o->dlo, o->dhi);
}

int vls_diag_only(const vl_mat4 *m)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            if (j != i && m->m[i][j] != 0)
                return 0;
        if (m->m[i][3] == 0 && signbit(m->m[i][3]))
            return 0;
    }
    return 1;
}

/* Top-down pass, after local_object: `outer` is the product of the
 * ancestors' transforms; o gets its world matrix, inverse and world box,
 * then its children theirs (their boxes are still the local ones when o's
 * matrix is made).  0 when a matrix is singular. */
static int place_object(vls_object *o, const vl_mat4 *outer)
{
    object_matrix(o, outer);
    if (!vl_mat_invert(&o->inv, &o->m))
        return 0;
    o->inv_diag = vls_diag_only(&o->inv);
    vl_mat_box(o->lo, o->hi, &o->m, o->dlo, o->dhi);
    if (o->n_children) {
        /* the children, placed in the world through the parent's transforms */
        vl_mat4 to_world;
        vl_mat_mul(&to_world, outer, &o->xform);
        for (int i = 0; i < o->n_children; i++)
            if (!place_object(o->children[i], &to_world))
                return 0;
    }
    return 1;
}

double vls_diagonal(const vls_object *o)
{
    double d2 = 0;
    for (int a = 0; a < 3; a++)
        d2 += (o->hi[a] - o->lo[a]) * (o->hi[a] - o->lo[a]);
    return sqrt(d2);
}

double vls_march_step(const vls_object *o)
{
    double longest = vls_diagonal(o) / VLS_MAX_SAMPLES, step = o->set.step;
    return longest > step ? longest : step;
}

int vls_prepare(vls_scene *s)
{
    vl_mat4 id;
    vl_mat_identity(&id);
    for (int i = 0; i < s->n_objects; i++) {
        local_object(s->objects[i]);
        if (!place_object(s->objects[i], &id))
            return 0;
    }
    return 1;
}
