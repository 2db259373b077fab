/*
 * api.h - the command layer (prefix vla_): the block stack, the scope
 * table, the per-thread error flag and the entry check every command
 * starts with.
 *
 * Block stack (state diagram; the function that makes each transition):
 *
 *     (none) --vlInit--> TOP --vlScene--> SCENE --vlObject--> OBJECT
 *       ^                 |  <--vlEnd----   |   <--vlEnd----  | vlObject
 *       +-----vlEnd-------+                                    v (child)
 *                                                 OBJECT <--vlEnd-- OBJECT
 *
 * Where a command is called from ("place") is the innermost open block on
 * the modelling thread, or, while the renderer runs a user callback, the
 * kind of that callback (set in the thread's context by whoever calls it).
 * Scopes are sets of places; the table of commands below gives each one's.
 */
#ifndef VLA_API_H
#define VLA_API_H

#include "vlib.h"
#include "model/scene.h"

/* places */
#define VLA_TOP      0x01
#define VLA_SCENE    0x02
#define VLA_OBJECT   0x04
#define VLA_FIELDFN  0x08
#define VLA_STF      0x10
#define VLA_NORMALFN 0x20
#define VLA_OTHERCB  0x40     /* trajectory scale and up functions */

/* the scopes of API.md as sets of places */
#define VLA_S1  VLA_TOP
#define VLA_S2  VLA_SCENE
#define VLA_S3  VLA_OBJECT
#define VLA_S4  (VLA_TOP | VLA_SCENE)
#define VLA_S5  VLA_FIELDFN
#define VLA_S6  (VLA_OBJECT | VLA_FIELDFN)
#define VLA_S7  0x7f
#define VLA_S8  VLA_NORMALFN
#define VLA_S9  (VLA_SCENE | VLA_OBJECT | VLA_FIELDFN)
#define VLA_S10 (VLA_FIELDFN | VLA_STF | VLA_NORMALFN)
#define VLA_S11 (VLA_OBJECT | VLA_FIELDFN | VLA_NORMALFN)
#define VLA_S12 (VLA_FIELDFN | VLA_STF)
#define VLA_SBLOCK (VLA_TOP | VLA_SCENE | VLA_OBJECT)    /* vlEnd */
#define VLA_SOBJ   (VLA_SCENE | VLA_OBJECT)              /* vlObject */

/* Largest magnitude of a free-form control point (vlFreeForm): beyond
 * it the deformation's acceleration grid and the object's bounds would
 * overflow to infinity and NaN.  Refused as ERR_BADPARAMS, as an infinite
 * value is (docs/reference/limits.md). */
#define VLA_MAX_COORD 1e150

/* The command table: name and scope, one entry per command of API.md. */
#define VLA_COMMANDS(X)                                                       \
    X(vlInit, 0) X(vlEnd, VLA_SBLOCK) X(vlScene, VLA_S1) X(vlObject, VLA_SOBJ) \
    X(vlError, VLA_S7) X(vlLoad, VLA_S4) X(vlDatasetDim, VLA_S7)               \
    X(vlSet, VLA_S6) X(vlDataset, VLA_S6) X(vlInterpolationType, VLA_S9)       \
    X(vlMapping, VLA_S4) X(vlMap, VLA_S6) X(vlLathe, VLA_S6)                   \
    X(vlTrajectory, VLA_S4) X(vlSweep, VLA_S6) X(vlTexture, VLA_S6)            \
    X(vlTile, VLA_S6) X(vlFunction, VLA_S6) X(vlField, VLA_S10)                \
    X(vlChildCount, VLA_S10) X(vlChildHit, VLA_S10) X(vlChildField, VLA_S10)   \
    X(vlChildNormal, VLA_S10) X(vlEstimateNormal, VLA_S3)                      \
    X(vlNeighborhood, VLA_S2) X(vlNormal, VLA_S3) X(vlGetNormal, VLA_S12)      \
    X(vlFlipNormal, VLA_S11) X(vlScale, VLA_S3) X(vlRotate, VLA_S3)            \
    X(vlTranslate, VLA_S3) X(vlFlipAxis, VLA_S3) X(vlFlipPlane, VLA_S3)        \
    X(vlSTF, VLA_S3) X(vlBoundary, VLA_S3) X(vlFreeForm, VLA_S3)               \
    X(vlProject, VLA_S5) X(vlRenderType, VLA_S2) X(vlSurface, VLA_S3)          \
    X(vlToggle, VLA_S2) X(vlStepSize, VLA_S2) X(vlRayDepth, VLA_S2)            \
    X(vlBackground, VLA_S2) X(vlParallel, VLA_S1) X(vlIsParent, VLA_S7)        \
    X(vlAmbient, VLA_S2) X(vlPointLight, VLA_S2) X(vlDirectionalLight, VLA_S2) \
    X(vlCamera, VLA_S2) X(vlImage, VLA_S2) X(vlImageFormat, VLA_S2) X(vlSuperSample, VLA_S2)            \
    X(vlWindow, VLA_S2) X(vlRenderTexture, VLA_S3) X(vlVoxelize, VLA_S2)

typedef enum vla_cmd {
#define VLA_ENUM(name, scope) VLA_##name,
    VLA_COMMANDS(VLA_ENUM)
#undef VLA_ENUM
    VLA_NCMDS
} vla_cmd;

extern const struct vla_cmdinfo { const char *name; int scope; } vla_cmds[VLA_NCMDS];

struct vlp_sample;

/* Per-thread context: the error flag, and where a render-time callback is. */
typedef struct vla_thread {
    vlenum error;
    int place;                        /* 0: the block stack decides */
    struct vlp_sample *sample;        /* the sample a callback runs for */
} vla_thread;

/* Every command reads it, field functions once a sample or more: the
 * initial-exec model makes that one load in libvlib.so too (the default
 * for a shared library is a call to __tls_get_addr); the block is small
 * enough for the static TLS glibc keeps for libraries, dlopen'ed too. */
#define VLA_TLS _Thread_local __attribute__((tls_model("initial-exec")))
extern VLA_TLS vla_thread vla_tls;

/* The modelling state (user's thread). */
typedef struct vla_state {
    int live;                         /* between vlInit and the final vlEnd */
    vls_resources top;                /* resources of the top block */
    vls_scene *scene;                 /* open scene, or NULL */
    vls_object *object;               /* innermost open object, or NULL */
    int debug;                        /* VL_DEBUG set */
} vla_state;

extern vla_state vla_g;

/* Where the calling thread is now (one VLA_* place bit). */
int vla_place(void);

/* Entry check of a command: live and in scope.  0 when the command must do
 * nothing (then the flag was set to ERR_OUTSIDESCOPE, or left alone before
 * vlInit). */
int vla_enter(vla_cmd cmd);

/* Record the outcome of a command: vla_ok sets ERR_OK; vla_fail sets code
 * and with VL_DEBUG prints "<code> in <command>: <reason>".  vla_fail
 * returns 0 so a check reads `return (void)vla_fail(...)`. */
static inline void vla_ok(void) { vla_tls.error = ERR_OK; }
int vla_fail(vla_cmd cmd, vlenum code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The first lines of every command: check, or return `ret`. */
#define VLA_ENTER(cmd) do { if (!vla_enter(VLA_##cmd)) return; } while (0)
#define VLA_ENTER_R(cmd, ret) do { if (!vla_enter(VLA_##cmd)) return (ret); } while (0)
/* fail and return (nothing / a value) */
#define VLA_FAIL(cmd, code, ...) do { vla_fail(VLA_##cmd, (code), __VA_ARGS__); return; } while (0)
#define VLA_FAIL_R(cmd, ret, code, ...) do { vla_fail(VLA_##cmd, (code), __VA_ARGS__); return (ret); } while (0)

/* Clip to [0,1] (NaN -> 0): the rule for colours and intensities. */
double vla_unit(double v);

/* Lookup of a resource id: the open scene's table first, then the top's. */
void *vla_find(int kind, int id);
/* The table new resources go to: the open scene's, else the top's. */
vls_resources *vla_res_here(void);

#endif
