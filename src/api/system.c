/*
 * system.c - vlInit, vlScene, vlObject, vlEnd: the block stack (see the
 * diagram in api.h).  Closing an object freezes its program; closing a
 * scene renders and voxelises it, then frees it with its resources;
 * closing the top block frees the top's resources.
 */
#include <stdio.h>
#include <stdlib.h>

#include "api/api.h"
#include "model/program.h"
#include "model/eval.h"
#include "render/render.h"
#include "parallel/parallel.h"

VL_API void vlInit(void)
{
    if (vla_g.live) {
        vla_fail(VLA_vlInit, ERR_OUTSIDESCOPE, "vlib is already initialised");
        return;
    }
    vla_g = (vla_state){.live = 1, .debug = getenv("VL_DEBUG") != NULL};
    vlt_init();   /* a process MPI started meets its parent or slaves */
    vla_ok();
}

VL_API void vlScene(void)
{
    VLA_ENTER(vlScene);
    vls_scene *s = vls_scene_new();
    if (!s)
        VLA_FAIL(vlScene, ERR_INSUFFICIENTMEMORY, "no memory for a scene");
    vla_g.scene = s;
    vla_ok();
}

VL_API void vlObject(void)
{
    VLA_ENTER(vlObject);
    vls_object *parent = vla_g.object;
    /* every object, a child too, copies the scene's settings as they are now */
    vls_object *o = vls_object_new(&vla_g.scene->set);
    if (!o)
        VLA_FAIL(vlObject, ERR_INSUFFICIENTMEMORY, "no memory for an object");
    vls_object **slot;
    if (parent) {
        slot = VL_PUSH(parent->children, parent->n_children, parent->cap_children);
        o->index = parent->n_children - 1;
    } else {
        slot = VL_PUSH(vla_g.scene->objects, vla_g.scene->n_objects, vla_g.scene->cap_objects);
        o->index = vla_g.scene->n_objects - 1;
    }
    if (!slot) {
        vls_object_free(o);
        VLA_FAIL(vlObject, ERR_INSUFFICIENTMEMORY, "no memory for an object");
    }
    *slot = o;
    o->parent = parent;
    vla_g.object = o;
    vla_ok();
}

/* Close a scene: render its image and texture maps and run its
 * voxelisations, as asked. */
static void end_scene(void)
{
    vls_scene *s = vla_g.scene;
    int image = s->has_camera && s->image, render = image || vlr_texture_count(s) > 0;
    vlenum err = ERR_OK;
    char why[VLI_WHY] = "";

    /* API.md vlEnd: a camera without an image or an image without a camera,
     * and no vlVoxelize either -> ERR_INCOMPLETE */
    if (!image && (s->has_camera || s->image) && s->n_vox == 0) {
        vla_fail(VLA_vlEnd, ERR_INCOMPLETE, "the scene has %s but no %s",
                 s->has_camera ? "a camera" : "an image", s->has_camera ? "image" : "camera");
    } else if ((render || s->n_vox) && !vls_prepare(s)) {
        vla_fail(VLA_vlEnd, ERR_BADPARAMS, "an object's transforms are singular");
    } else {
        /* Every job runs, whatever became of the ones before: one output
         * that cannot be written loses none of the others, and every
         * process of a vlParallel run goes through the same jobs (their
         * work is shared job by job).  The first failure is reported; a
         * lost slave (ERR_PVM) loses nothing, so it is reported only when
         * nothing failed (vlt_worse). */
        for (int i = 0; i <= s->n_vox; i++) {
            char one[VLI_WHY] = "";
            vlenum e = ERR_OK;
            if (i < s->n_vox)
                e = vlp_voxelize(s, &s->vox[i], one);
            else if (render)
                e = vlr_render(s, one);
            if (vlt_worse(e, err)) {
                err = e;
                snprintf(why, sizeof why, "%s", one);
            }
        }
        if (err == ERR_OK)
            vla_ok();
        else
            vla_fail(VLA_vlEnd, err, "%s", why);
    }
    vla_g.scene = NULL;
    vls_scene_free(s);
}

VL_API void vlEnd(void)
{
    VLA_ENTER(vlEnd);
    if (vla_g.object) {
        vls_object *o = vla_g.object;
        vla_g.object = o->parent;
        if (!vlp_analyse(o))
            VLA_FAIL(vlEnd, ERR_INSUFFICIENTMEMORY, "no memory to freeze the object's program");
        vla_ok();
    } else if (vla_g.scene) {
        end_scene();
    } else {
        vls_res_free(&vla_g.top);
        vlt_finish();
        vla_g.live = 0;
        vla_ok();
    }
}
