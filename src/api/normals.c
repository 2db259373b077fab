/*
 * normals.c - vlEstimateNormal, vlNeighborhood, vlNormal, vlGetNormal,
 * vlFlipNormal (API.md semantics 4: normals are world-space vectors).
 */
#include <math.h>

#include "api/api.h"
#include "model/eval.h"

static void append(vla_cmd cmd, const vlp_op *op)
{
    vls_object *o = vla_g.object;
    vlp_op *slot = VL_PUSH(o->ops, o->n_ops, o->cap_ops);
    if (!slot) {
        vla_fail(cmd, ERR_INSUFFICIENTMEMORY, "no memory for the object's program");
        return;
    }
    *slot = *op;
    vla_ok();
}

VL_API void vlEstimateNormal(void)
{
    VLA_ENTER(vlEstimateNormal);
    vlp_op op = {.kind = VLP_ESTIMATE_NORMAL, .filter = vla_g.object->set.filter};
    append(VLA_vlEstimateNormal, &op);
}

VL_API void vlNeighborhood(vlfloat dx, vlfloat dy, vlfloat dz)
{
    VLA_ENTER(vlNeighborhood);
    /* API.md vlNeighborhood: non-positive -> ERR_BADPARAMS */
    if (!(dx > 0 && dy > 0 && dz > 0) || !isfinite(dx) || !isfinite(dy) || !isfinite(dz))
        VLA_FAIL(vlNeighborhood, ERR_BADPARAMS, "offsets %g %g %g must be > 0", dx, dy, dz);
    vl_v3_set(vla_g.scene->set.nbhd, dx, dy, dz);
    vla_ok();
}

VL_API void vlNormal(void (*nf)(vlvector N, vlvector p, void *misc), void *misc)
{
    VLA_ENTER(vlNormal);
    if (!nf)
        VLA_FAIL(vlNormal, ERR_BADPARAMS, "no function");
    vlp_op op = {.kind = VLP_NORMAL, .nfn = nf, .misc = misc};
    append(VLA_vlNormal, &op);
}

VL_API void vlGetNormal(vlvector N)
{
    VLA_ENTER(vlGetNormal);
    if (!N)
        VLA_FAIL(vlGetNormal, ERR_BADPARAMS, "NULL vector");
    vl_v3_copy(N, vla_tls.sample->n);
    vla_ok();
}

VL_API void vlFlipNormal(void)
{
    VLA_ENTER(vlFlipNormal);
    if (vla_place() == VLA_OBJECT) {
        vlp_op op = {.kind = VLP_FLIP_NORMAL};
        append(VLA_vlFlipNormal, &op);
        return;
    }
    vl_v3_scale(vla_tls.sample->n, vla_tls.sample->n, -1);
    vla_ok();
}
