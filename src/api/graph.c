/*
 * graph.c - scene-graph queries from a callback: children of the object
 * whose callback runs, indexed from 0 in declaration order (API.md
 * vlChildHit), evaluated at the current sample and cached per sample.
 */
#include "api/api.h"
#include "model/eval.h"

VL_API vlint vlChildCount(void)
{
    VLA_ENTER_R(vlChildCount, 0);
    vla_ok();
    return vla_tls.sample->obj->n_children;
}

/* Child index check shared by the child queries: 0 and ERR_BADPARAMS when
 * i is not a child of the sample's object. */
static int child_ok(vla_cmd cmd, vlint i)
{
    int n = vla_tls.sample->obj->n_children;
    if (i < 0 || i >= n)
        return vla_fail(cmd, ERR_BADPARAMS, "child %d outside 0..%d", i, n - 1);
    return 1;
}

VL_API vlbool vlChildHit(vlint i)
{
    VLA_ENTER_R(vlChildHit, VL_FALSE);
    if (!child_ok(VLA_vlChildHit, i))
        return VL_FALSE;
    const vls_object *c = vla_tls.sample->obj->children[i];
    double q[3];
    vl_mat_point(q, &c->inv, vla_tls.sample->x);
    vla_ok();
    for (int a = 0; a < 3; a++)
        if (q[a] < c->dlo[a] || q[a] > c->dhi[a])
            return VL_FALSE;
    return VL_TRUE;
}

VL_API vlfloat vlChildField(vlint field, vlint i)
{
    VLA_ENTER_R(vlChildField, 0);
    int idx = vls_field_index(field);
    if (idx < 0)
        VLA_FAIL_R(vlChildField, 0, ERR_BADPARAMS, "field 0x%x is not exactly one field", (unsigned)field);
    if (!child_ok(VLA_vlChildField, i))
        return 0;
    const vlp_child *k = vlp_child_eval(vla_tls.sample, i, field);
    vla_ok();
    return k->f[idx];
}

VL_API void vlChildNormal(vlvector N, vlint i)
{
    VLA_ENTER(vlChildNormal);
    if (!N)
        VLA_FAIL(vlChildNormal, ERR_BADPARAMS, "NULL vector");
    if (!child_ok(VLA_vlChildNormal, i))
        return;
    /* normals are world-space vectors (API.md semantics 4), so the child's
     * normal needs no change to be in its parent's frame */
    const vlp_child *k = vlp_child_eval(vla_tls.sample, i, VLS_ALLFIELDS | VLS_NORMAL);
    vl_v3_copy(N, k->n);
    vla_ok();
}
