/*
 * deform.c - vlSTF, vlBoundary, vlFreeForm and vlProject (the deformation
 * chain itself runs in model/eval.c).
 */
#include <math.h>

#include "api/api.h"
#include "model/eval.h"

VL_API void vlSTF(void (*stf)(vlvector p, void *misc), void *misc)
{
    VLA_ENTER(vlSTF);
    if (!stf)
        VLA_FAIL(vlSTF, ERR_BADPARAMS, "no function");
    vls_object *o = vla_g.object;
    vls_stf *slot = VL_PUSH(o->stf, o->n_stf, o->cap_stf);
    if (!slot)
        VLA_FAIL(vlSTF, ERR_INSUFFICIENTMEMORY, "no memory for the function");
    *slot = (vls_stf){stf, misc};
    vla_ok();
}

VL_API void vlBoundary(vlfloat bx, vlfloat by, vlfloat bz)
{
    VLA_ENTER(vlBoundary);
    /* API.md vlBoundary: non-positive -> ERR_BADPARAMS */
    if (!(bx > 0 && by > 0 && bz > 0) || !isfinite(bx) || !isfinite(by) || !isfinite(bz))
        VLA_FAIL(vlBoundary, ERR_BADPARAMS, "factors %g %g %g must be > 0", bx, by, bz);
    vl_v3_set(vla_g.object->boundary, bx, by, bz);
    vla_ok();
}

VL_API void vlFreeForm(vlvector controls[4][4][4], vlint cells)
{
    VLA_ENTER(vlFreeForm);
    /* API.md vlFreeForm: cells <= 0 or NULL -> ERR_BADPARAMS */
    if (!controls || cells <= 0)
        VLA_FAIL(vlFreeForm, ERR_BADPARAMS, "needs control points and cells > 0 (cells %d)", cells);
    for (int i = 0; i < 64; i++)
        for (int a = 0; a < 3; a++)
            if (!(fabs(controls[i / 16][(i / 4) % 4][i % 4][a]) <= VLA_MAX_COORD))
                VLA_FAIL(vlFreeForm, ERR_BADPARAMS, "control point %d is not finite or beyond +-%g", i,
                         VLA_MAX_COORD);
    vls_object *o = vla_g.object;
    vls_ffd *slot = VL_PUSH(o->ffd, o->n_ffd, o->cap_ffd);
    if (!slot)
        VLA_FAIL(vlFreeForm, ERR_INSUFFICIENTMEMORY, "no memory for the deformation");
    for (int i = 0; i < 64; i++)
        vl_v3_copy(slot->c[i / 16][(i / 4) % 4][i % 4], controls[i / 16][(i / 4) % 4][i % 4]);
    slot->cells = cells;
    vla_ok();
}

VL_API vlbool vlProject(vlvector p)
{
    VLA_ENTER_R(vlProject, VL_FALSE);
    if (!p)
        VLA_FAIL_R(vlProject, VL_FALSE, ERR_BADPARAMS, "NULL point");
    vlp_sample *s = vla_tls.sample;
    /* API.md vlProject: top-level objects only */
    if (s->obj->parent)
        VLA_FAIL_R(vlProject, VL_FALSE, ERR_OUTSIDESCOPE, "called for a child object");
    double r[3];
    vla_ok();
    if (!vlp_project(s, r))
        return VL_FALSE;
    vl_v3_copy(p, r);
    return VL_TRUE;
}
