/*
 * fields.c - the commands that define fields (API.md "Field definition")
 * and the datasets they read (vlLoad, vlDatasetDim).
 *
 * A field command builds its op and hands it to emit(): in an object block
 * the op is appended to the object's program; in a field function it runs
 * at once on the current sample, if the function may set those fields.
 */
#include <limits.h>
#include <math.h>

#include "api/api.h"
#include "model/eval.h"
#include "model/sweep.h"

/* In a field function: whether it may set `fields`. */
static int fn_may_set(vla_cmd cmd, int fields)
{
    const vlp_sample *s = vla_tls.sample;
    /* API.md vlFunction: a command naming a field the function may not
     * set -> ERR_BADPARAMS, nothing set */
    if (fields & ~s->allowed)
        return vla_fail(cmd, ERR_BADPARAMS, "fields 0x%x are not in the function's mask 0x%x",
                        fields, s->allowed);
    return 1;
}

/* Record or run op for cmd (see the top of the file). */
static void emit(vla_cmd cmd, const vlp_op *op)
{
    if (vla_place() == VLA_FIELDFN) {
        vlp_sample *s = vla_tls.sample;
        if (!fn_may_set(cmd, op->fields))
            return;
        /* at the function's p, which it may have moved */
        double p[3];
        vl_v3_copy(p, s->p);
        if (s->fnp)
            vl_v3_copy(s->p, s->fnp);
        vlp_exec(s, op);
        vl_v3_copy(s->p, p);
        vla_ok();
        return;
    }
    vls_object *o = vla_g.object;
    vlp_op *slot = VL_PUSH(o->ops, o->n_ops, o->cap_ops);
    if (!slot) {
        vla_fail(cmd, ERR_INSUFFICIENTMEMORY, "no memory for the object's program");
        return;
    }
    *slot = *op;
    vla_ok();
}

/* The filter later commands use here: the sample's in a field function,
 * else the object's, else the scene's. */
static vld_filter *current_filter(void)
{
    if (vla_place() == VLA_FIELDFN)
        return &vla_tls.sample->filter;
    return vla_g.object ? &vla_g.object->set.filter : &vla_g.scene->set.filter;
}

static vlp_op make_op(vlp_kind kind, vlint fields)
{
    return (vlp_op){.kind = kind, .fields = fields, .filter = *current_filter()};
}

#define CHECK_FIELDS(cmd, fields)                                                   \
    do {                                                                            \
        if (!vls_fields_valid(fields))                                              \
            VLA_FAIL(cmd, ERR_BADPARAMS, "fields 0x%x name no field or unknown bits", \
                     (unsigned)(fields));                                           \
    } while (0)

/* vlSet outside a field function, and every failing call: out of line,
 * so the call field functions make once a sample needs no stack frame. */
static __attribute__((noinline)) void set_slow(vlint fields, vlfloat c)
{
    if (vla_tls.place == VLA_FIELDFN) {
        CHECK_FIELDS(vlSet, fields);
        fn_may_set(VLA_vlSet, fields);   /* fails: the fast path let it through */
        return;
    }
    VLA_ENTER(vlSet);
    CHECK_FIELDS(vlSet, fields);
    vlp_op op = make_op(VLP_SET, fields);
    op.c = c;
    emit(VLA_vlSet, &op);
}

VL_API void vlSet(vlint fields, vlfloat c)
{
    /* in a field function, the command they call most, once a sample:
     * straight into the sample, without an op (a constant does not read
     * p).  vla_enter has nothing to check here: a field function runs
     * only while the library is live, and vlSet's scope holds it. */
    vlp_sample *s = vla_tls.sample;
    if (vla_tls.place != VLA_FIELDFN || !vls_fields_valid(fields) || (fields & ~s->allowed)) {
        set_slow(fields, c);
        return;
    }
    vlp_set(s, fields, c);
    vla_ok();
}

/* A dataset id used by a field command: ERR_BADID when unknown. */
static const vld_dataset *find_dataset(vla_cmd cmd, vlint id)
{
    const vld_dataset *d = vla_find(VLS_DATASET, id);
    if (!d)
        vla_fail(cmd, ERR_BADID, "no dataset %d", id);
    return d;
}

VL_API void vlDataset(vlint fields, vlint id, vlbool normalise)
{
    VLA_ENTER(vlDataset);
    CHECK_FIELDS(vlDataset, fields);
    vlp_op op = make_op(VLP_DATASET, fields);
    if (!(op.ds = find_dataset(VLA_vlDataset, id)))
        return;
    op.normalise = normalise != 0;
    emit(VLA_vlDataset, &op);
}

VL_API void vlInterpolationType(vlenum filter, vlfloat B, vlfloat C)
{
    VLA_ENTER(vlInterpolationType);
    /* API.md vlInterpolationType: an unknown filter -> ERR_BADPARAMS */
    if (filter != VL_NN && filter != VL_LINEAR && filter != VL_CUBIC)
        VLA_FAIL(vlInterpolationType, ERR_BADPARAMS, "unknown filter %d", filter);
    if (filter == VL_CUBIC && (!isfinite(B) || !isfinite(C)))
        VLA_FAIL(vlInterpolationType, ERR_BADPARAMS, "B and C must be finite");
    *current_filter() = (vld_filter){filter, filter == VL_CUBIC ? B : 0, filter == VL_CUBIC ? C : 0};
    vla_ok();
}

VL_API void vlMapping(vlint id, vlenum type, vlint k, vlint n, vlfloat *data)
{
    VLA_ENTER(vlMapping);
    if (vla_find(VLS_MAPPING, id))
        VLA_FAIL(vlMapping, ERR_BADID, "mapping %d exists", id);
    if (type != VL_LOOKUP && type != VL_RAMP)
        VLA_FAIL(vlMapping, ERR_BADPARAMS, "unknown transfer function type %d", type);
    if (k < 1 || n < 1 || !data)
        VLA_FAIL(vlMapping, ERR_BADPARAMS, "needs k >= 1, n >= 1 and data (k %d, n %d)", k, n);
    vls_mapping *m;
    vlenum err = vlp_mapping_make(type, k, n, data, &m);
    if (err == ERR_BADPARAMS)
        VLA_FAIL(vlMapping, err, "two records share an input value, or one is not finite");
    if (err != ERR_OK)
        VLA_FAIL(vlMapping, err, "no memory for the mapping");
    if (!vls_res_add(vla_res_here(), VLS_MAPPING, id, m)) {
        vls_mapping_free(m);
        VLA_FAIL(vlMapping, ERR_INSUFFICIENTMEMORY, "no memory for the mapping");
    }
    vla_ok();
}

VL_API void vlMap(vlint fields, vlint field, vlint id, vlint j)
{
    VLA_ENTER(vlMap);
    CHECK_FIELDS(vlMap, fields);
    int src = vls_field_index(field);
    /* API.md vlMap: field naming != 1 field -> ERR_BADPARAMS */
    if (src < 0)
        VLA_FAIL(vlMap, ERR_BADPARAMS, "field 0x%x is not exactly one field", (unsigned)field);
    const vls_mapping *m = vla_find(VLS_MAPPING, id);
    if (!m)
        VLA_FAIL(vlMap, ERR_BADID, "no mapping %d", id);
    /* API.md vlMap: j is 1-based, outside 1..k -> ERR_BADPARAMS */
    if (j < 1 || j > m->k)
        VLA_FAIL(vlMap, ERR_BADPARAMS, "component %d outside 1..%d", j, m->k);
    vlp_op op = make_op(VLP_MAP, fields);
    op.map = m;
    op.src = src;
    op.j = j - 1;
    emit(VLA_vlMap, &op);
}

VL_API void vlLathe(vlint fields, vlint id, vlfloat gap, vlbool normalise)
{
    VLA_ENTER(vlLathe);
    CHECK_FIELDS(vlLathe, fields);
    if (!(gap >= 0) || !isfinite(gap))
        VLA_FAIL(vlLathe, ERR_BADPARAMS, "gap %g must be >= 0", gap);
    vlp_op op = make_op(VLP_LATHE, fields);
    if (!(op.ds = find_dataset(VLA_vlLathe, id)))
        return;
    op.gap = gap;
    op.normalise = normalise != 0;
    emit(VLA_vlLathe, &op);
}

VL_API void vlTrajectory(vlint id, vlenum type, vlfloat *data, void (*scale)(vlfloat s[2], vlfloat t),
                         void (*up)(vlvector u, vlfloat t))
{
    VLA_ENTER(vlTrajectory);
    if (vla_find(VLS_TRAJECTORY, id))
        VLA_FAIL(vlTrajectory, ERR_BADID, "trajectory %d exists", id);
    vls_trajectory *t;
    vlenum err = vlp_trajectory_make(type, data, scale, up, &t);
    if (err == ERR_BADPARAMS)
        VLA_FAIL(vlTrajectory, err, "bad type %d or data for it", type);
    if (err != ERR_OK)
        VLA_FAIL(vlTrajectory, err, "no memory for the trajectory");
    if (!vls_res_add(vla_res_here(), VLS_TRAJECTORY, id, t)) {
        vls_trajectory_free(t);
        VLA_FAIL(vlTrajectory, ERR_INSUFFICIENTMEMORY, "no memory for the trajectory");
    }
    vla_ok();
}

VL_API void vlSweep(vlint fields, vlint id, vlint t_id, vlbool normalise)
{
    VLA_ENTER(vlSweep);
    CHECK_FIELDS(vlSweep, fields);
    vlp_op op = make_op(VLP_SWEEP, fields);
    if (!(op.ds = find_dataset(VLA_vlSweep, id)))
        return;
    if (!(op.traj = vla_find(VLS_TRAJECTORY, t_id)))
        VLA_FAIL(vlSweep, ERR_BADID, "no trajectory %d", t_id);
    op.normalise = normalise != 0;
    emit(VLA_vlSweep, &op);
}

VL_API void vlTexture(vlint fields, vlenum type, vlint id, vlbool normalize)
{
    VLA_ENTER(vlTexture);
    CHECK_FIELDS(vlTexture, fields);
    if (type < VL_SPHERICAL || type > VL_PLANEZ2)
        VLA_FAIL(vlTexture, ERR_BADPARAMS, "unknown projection %d", type);
    vlp_op op = make_op(VLP_TEXTURE, fields);
    if (!(op.ds = find_dataset(VLA_vlTexture, id)))
        return;
    op.tex = type;
    op.normalise = normalize != 0;
    emit(VLA_vlTexture, &op);
}

VL_API void vlTile(vlint fields, vlfloat tx, vlfloat ty, vlfloat tz)
{
    VLA_ENTER(vlTile);
    CHECK_FIELDS(vlTile, fields);
    /* API.md vlTile: non-positive -> ERR_BADPARAMS */
    if (!(tx > 0 && ty > 0 && tz > 0) || !isfinite(tx) || !isfinite(ty) || !isfinite(tz))
        VLA_FAIL(vlTile, ERR_BADPARAMS, "factors %g %g %g must be > 0", tx, ty, tz);
    vlp_op op = make_op(VLP_TILE, fields);
    vl_v3_set(op.t, tx, ty, tz);
    emit(VLA_vlTile, &op);
}

VL_API void vlFunction(vlint fields, void (*f)(vlvector p, void *misc), void *misc)
{
    VLA_ENTER(vlFunction);
    CHECK_FIELDS(vlFunction, fields);
    if (!f)
        VLA_FAIL(vlFunction, ERR_BADPARAMS, "no function");
    vlp_op op = make_op(VLP_FUNCTION, fields);
    op.fn = f;
    op.misc = misc;
    emit(VLA_vlFunction, &op);
}

VL_API vlfloat vlField(vlint field)
{
    VLA_ENTER_R(vlField, 0);
    int idx = vls_field_index(field);
    if (idx < 0)
        VLA_FAIL_R(vlField, 0, ERR_BADPARAMS, "field 0x%x is not exactly one field", (unsigned)field);
    vlp_sample *s = vla_tls.sample;
    vla_ok();
    /* API.md vlSTF: in a spatial transfer function vlField reads the whole
     * program at the point the function was given */
    if (vla_place() == VLA_STF)
        return vlp_field_at(s->obj, s->p, idx);
    return s->f[idx];
}

/* ---- datasets ------------------------------------------------------------ */

VL_API void vlLoad(vlint id, vlstring filename)
{
    VLA_ENTER(vlLoad);
    if (!filename)
        VLA_FAIL(vlLoad, ERR_BADPARAMS, "no file name");
    if (vla_find(VLS_DATASET, id))
        VLA_FAIL(vlLoad, ERR_BADID, "dataset %d exists", id);
    vld_dataset *ds;
    int k;
    char why[VLI_WHY] = "";
    vlenum err = vli_load(filename, &ds, &k, why);
    if (err != ERR_OK)
        VLA_FAIL(vlLoad, err, "%s: %s", filename, why);
    /* a k-channel file takes ids id .. id + k - 1: past INT_MAX none can
     * be free (and id + c would overflow) */
    vlenum fail = k > 1 && id > INT_MAX - (k - 1) ? ERR_BADID : ERR_OK;
    for (int c = 1; c < k && !fail; c++)
        if (vla_find(VLS_DATASET, id + c))
            fail = ERR_BADID;
    vls_resources *r = vla_res_here();
    int added = 0;
    for (; added < k && !fail; added++) {
        vld_dataset *one = vl_malloc(sizeof *one);
        if (!one || !vls_res_add(r, VLS_DATASET, id + added, one)) {
            vl_free(one);
            fail = ERR_INSUFFICIENTMEMORY;
            break;
        }
        *one = ds[added];
        ds[added].store = NULL;
    }
    if (fail) {
        /* loses nothing, keeps nothing: take back what this call added */
        r->kind[VLS_DATASET].n -= added;
        for (int c = 0; c < added; c++)
            vls_dataset_free(r->kind[VLS_DATASET].items[r->kind[VLS_DATASET].n + c].ptr);
        for (int c = added; c < k; c++)
            vld_store_release(ds[c].store);
        vl_free(ds);
        if (fail == ERR_BADID)
            VLA_FAIL(vlLoad, ERR_BADID, "%s has %d channels; dataset ids %d..%lld are not all free",
                     filename, k, id, (long long)id + k - 1);   /* past INT_MAX too */
        VLA_FAIL(vlLoad, fail, "no memory for %s", filename);
    }
    vl_free(ds);
    vla_ok();
}

VL_API void vlDatasetDim(vlint id, vlvector D, vlvector V)
{
    VLA_ENTER(vlDatasetDim);
    if (!D || !V)
        VLA_FAIL(vlDatasetDim, ERR_BADPARAMS, "NULL vector");
    const vld_dataset *d = vla_find(VLS_DATASET, id);
    if (!d)
        VLA_FAIL(vlDatasetDim, ERR_BADID, "no dataset %d", id);
    for (int a = 0; a < 3; a++) {
        D[a] = d->store->dim[a];
        V[a] = d->cell[a];
    }
    vla_ok();
}
