/*
 * scene.h - the scene model (prefix vls_): what the modelling commands
 * record and the renderer reads.  A scene holds its settings, lights,
 * camera, image, voxelisations, resources and top-level objects; an object
 * holds its matrix, copied settings, children, and its field program.
 *
 * Built on the user's thread while modelling; read-only (shared by all
 * render workers) from the scene's vlEnd on.
 */
#ifndef VLS_SCENE_H
#define VLS_SCENE_H

#include "vlib.h"
#include "data/dataset.h"
#include "util/util.h"

#define VLS_NFIELDS 10
#define VLS_ALLFIELDS 0x3ff
/* How far past its region or boundary a point still lies in it (the
 * evaluator's tests): room for the rounding of the world -> object map. */
#define VLS_EPS 1e-9
#define VLS_NORMAL 0x400              /* the normal, as an eleventh "field" bit */
#define VLS_ALLTOGGLES 0x3ff

/* Index 0..9 of a single field bit; -1 when `field` is not exactly one field. */
int vls_field_index(vlint field);
/* Whether `fields` names at least one field and nothing else. */
static inline int vls_fields_valid(vlint fields)
{
    return fields > 0 && !(fields & ~VLS_ALLFIELDS);
}

/* ---- resources: datasets, mappings, trajectories (separate id spaces) ---- */

typedef struct vls_mapping {
    vlenum type;                      /* VL_LOOKUP or VL_RAMP */
    int k, n;
    double *x;                        /* n knots, ascending */
    double *v;                        /* n records of k outputs, in knot order */
} vls_mapping;

typedef struct vls_trajectory {
    vlenum type;                      /* VL_LINE ... VL_BSPLINE */
    int n;                            /* values in data */
    double *data;
    void (*scale)(vlfloat s[2], vlfloat t);
    void (*up)(vlvector u, vlfloat t);
    int n_tab;                        /* samples in tab (0: lines and circles) */
    double *tab;                      /* search table (sweep.c), inside data's block */
} vls_trajectory;

enum { VLS_DATASET, VLS_MAPPING, VLS_TRAJECTORY, VLS_NRES };

typedef struct vls_resource {
    int id;
    void *ptr;                        /* vld_dataset*, vls_mapping*, vls_trajectory* */
} vls_resource;

typedef struct vls_resources {
    struct { vls_resource *items; int n, cap; } kind[VLS_NRES];
} vls_resources;

void *vls_res_find(const vls_resources *r, int kind, int id);
int vls_res_add(vls_resources *r, int kind, int id, void *ptr);   /* 0: no memory */
void vls_res_free(vls_resources *r);
void vls_mapping_free(vls_mapping *m);
void vls_trajectory_free(vls_trajectory *t);
void vls_dataset_free(vld_dataset *d);

/* ---- objects ------------------------------------------------------------- */

struct vlp_op;

typedef struct vls_stf { void (*f)(vlvector p, void *misc); void *misc; } vls_stf;
typedef struct vls_ffd {
    vlvector c[4][4][4];              /* control points, object space */
    int cells;                        /* cells per axis the inversion uses */
    struct vlp_ffd_grid *grid;        /* made when the object closes (ffd.c) */
} vls_ffd;
typedef struct vls_surface { int field; double tau; } vls_surface;
typedef struct vls_rtex { vlenum type; char *filename; vlenum bpp; int w, h; } vls_rtex;

/* Settings a scene keeps and each object copies when it is opened. */
typedef struct vls_settings {
    int toggles;
    double step, step_ref;            /* vlStepSize s, d */
    double nbhd[3];                   /* vlNeighborhood */
    vlenum render_type;
    vld_filter filter;                /* vlInterpolationType */
} vls_settings;

typedef struct vls_object {
    struct vls_object *parent;
    struct vls_object **children;
    int n_children, cap_children;
    int index;                        /* among its parent's children (0-based) */
    vl_mat4 xform;                    /* own transforms, composed in call order */
    vl_mat4 m, inv;                   /* object -> world and back (vls_prepare) */
    int inv_diag;                     /* inv scales and moves only, and no move is -0:
                                         q = inv x needs only its diagonal (eval.c) */
    double lo[3], hi[3];              /* world box of the sampled region */
    double dlo[3], dhi[3];            /* object-space region sampled (boundary, FFD) */
    double elo[3], ehi[3];            /* the same with VLS_EPS to spare */
    vls_settings set;
    struct vlp_op *ops;               /* the field program, in call order */
    int n_ops, cap_ops;
    vls_stf *stf;
    int n_stf, cap_stf;
    double boundary[3];
    vls_ffd *ffd;
    int n_ffd, cap_ffd;
    vls_surface *surf;
    int n_surf, cap_surf;
    vls_rtex *rtex;
    int n_rtex, cap_rtex;
    struct vlp_analysis *an;          /* made when the object closes */
} vls_object;

/* ---- scenes ---------------------------------------------------------------- */

typedef struct vls_light {
    int directional;
    double v[3];                      /* position, or direction of travel */
    double att[3];                    /* c1, c2, c3 (point lights) */
    double rgb[3], i;
} vls_light;

typedef struct vls_scene {
    vls_settings set;                 /* current settings, copied by vlObject */
    int ray_depth;
    double bg[3];
    double ambient[4];                /* r, g, b, intensity */
    vls_light *lights;
    int n_lights, cap_lights;
    int has_camera;
    vlcamera camera;
    char *image;                      /* NULL: no vlImage */
    double aspect;
    int w, h;
    int image_bits;                   /* vlImageFormat: 8 or 16 a channel */
    int image_alpha;                  /* vlImageFormat: an alpha channel */
    int ss;                           /* super-sampling */
    int has_window;
    int window[4];                    /* x1 y1 x2 y2, ordered (x1 <= x2, y1 <= y2) */
    vlvoxelize *vox;                  /* filename owned */
    int n_vox, cap_vox;
    vls_object **objects;             /* top level, in declaration order */
    int n_objects, cap_objects;
    vls_resources res;                /* defined in this scene, freed with it */
} vls_scene;

vls_scene *vls_scene_new(void);
void vls_scene_free(vls_scene *s);
vls_object *vls_object_new(const vls_settings *set);
void vls_object_free(vls_object *o);

/* Compute every object's matrices, inverse and world box (API.md semantics
 * 1): each object's M = parent transforms x own transforms x (for a parent)
 * the map of [0,1]^3 onto the box bounding its children.  Returns 0 if a
 * matrix is singular. */
int vls_prepare(vls_scene *s);

/* The step every march through o takes (the renderer's samples, texture
 * maps, vlProject): its vlStepSize, widened where the diagonal of its world
 * box (vls_prepare) would hold more than VLS_MAX_SAMPLES of them -- a step
 * of 1e-300, an object scaled by 16^17 -- so that every march ends.
 * Infinite for an infinite box: no samples. */
#define VLS_MAX_SAMPLES (1 << 20)
double vls_march_step(const vls_object *o);
/* Whether m x, for finite x, is diag(m) x + t bit for bit (t: m's move):
 * the terms off the diagonal are then zeros, which change a sum only in a
 * zero's sign, and a move that is not -0 gives that sign as the full sum
 * does (vls_object.inv_diag). */
int vls_diag_only(const vl_mat4 *m);

/* o's elo, ehi from its region dlo .. dhi (vls_prepare makes both; a
 * region set by hand needs this too). */
void vls_region_margin(vls_object *o);
/* The length of the diagonal of o's world box (vls_prepare). */
double vls_diagonal(const vls_object *o);

#endif
