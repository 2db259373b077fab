/*
 * params.c - rendering parameters of a scene (vlRenderType, vlToggle,
 * vlStepSize, vlRayDepth, vlBackground) and of an object (vlSurface).
 * Objects copy the scene's settings when they are opened.
 */
#include <math.h>

#include "api/api.h"

VL_API void vlRenderType(vlenum type)
{
    VLA_ENTER(vlRenderType);
    if (type != VL_DVR && type != VL_DSR && type != VL_MIP)
        VLA_FAIL(vlRenderType, ERR_BADPARAMS, "unknown render type %d", type);
    vla_g.scene->set.render_type = type;
    vla_ok();
}

VL_API void vlSurface(vlint fields, vlfloat tau)
{
    VLA_ENTER(vlSurface);
    vls_object *o = vla_g.object;
    /* API.md vlSurface: in a child object block -> ERR_OUTSIDESCOPE */
    if (o->parent)
        VLA_FAIL(vlSurface, ERR_OUTSIDESCOPE, "iso-surfaces belong to top-level objects");
    int idx = vls_field_index(fields);
    if (idx < 0)
        VLA_FAIL(vlSurface, ERR_BADPARAMS, "field 0x%x is not exactly one field", (unsigned)fields);
    if (!isfinite(tau))
        VLA_FAIL(vlSurface, ERR_BADPARAMS, "level must be finite");
    vls_surface *slot = VL_PUSH(o->surf, o->n_surf, o->cap_surf);
    if (!slot)
        VLA_FAIL(vlSurface, ERR_INSUFFICIENTMEMORY, "no memory for the surface");
    *slot = (vls_surface){idx, tau};
    vla_ok();
}

VL_API void vlToggle(vlint params, vlbool active)
{
    VLA_ENTER(vlToggle);
    if (params & ~VLS_ALLTOGGLES)
        VLA_FAIL(vlToggle, ERR_BADPARAMS, "unknown toggle bits 0x%x", (unsigned)params);
    if (active)
        vla_g.scene->set.toggles |= params;
    else
        vla_g.scene->set.toggles &= ~params;
    vla_ok();
}

VL_API void vlStepSize(vlfloat s, vlfloat d)
{
    VLA_ENTER(vlStepSize);
    /* API.md vlStepSize: non-positive -> ERR_BADPARAMS */
    if (!(s > 0 && d > 0) || !isfinite(s) || !isfinite(d))
        VLA_FAIL(vlStepSize, ERR_BADPARAMS, "intervals %g %g must be > 0", s, d);
    vla_g.scene->set.step = s;
    vla_g.scene->set.step_ref = d;
    vla_ok();
}

VL_API void vlRayDepth(vlint depth)
{
    VLA_ENTER(vlRayDepth);
    /* API.md vlRayDepth: negative -> ERR_BADPARAMS */
    if (depth < 0)
        VLA_FAIL(vlRayDepth, ERR_BADPARAMS, "depth %d < 0", depth);
    vla_g.scene->ray_depth = depth;
    vla_ok();
}

/* Clip to [0,1]; NaN -> 0. */
double vla_unit(double v) { return v > 0 ? (v < 1 ? v : 1) : 0; }

VL_API void vlBackground(vlfloat r, vlfloat g, vlfloat b)
{
    VLA_ENTER(vlBackground);
    /* API.md vlBackground: clipped to [0,1] */
    vl_v3_set(vla_g.scene->bg, vla_unit(r), vla_unit(g), vla_unit(b));
    vla_ok();
}
