/*
 * program.c - what each op reads and writes, and the analysis made when an
 * object closes.
 *
 * Lazy evaluation (API.md semantics 3) rests on a plan: for the bits a
 * caller needs at the end of the program (or of a prefix of it), a
 * backward pass marks the ops that can affect them.  An op runs when it
 * may write a needed bit; before it, the bits it overwrites entirely stop
 * being needed and the bits it reads become needed.  Field functions and
 * normal functions may write what they are allowed to (or not), and read
 * everything, so they never end a need.  Running only the planned ops in
 * order gives the needed bits exactly as the whole program would.
 *
 * The renderer asks for opacity first and the rest only where opacity is
 * not zero; those two plans, and the prefix each vlEstimateNormal re-runs
 * at its six secondary points, are made here once, as lists of ops.  The second plan may continue from the state the first left
 * when no op of the first plan, placed after an op that only the second
 * plan runs, writes what that op reads or writes ("cont"); otherwise the
 * second pass starts again from nothing.
 */
#include "model/program.h"
#include "model/plan.h"
#include "model/eval.h"
#include "model/fast.h"

int vlp_op_reads(const vlp_op *op)
{
    switch (op->kind) {
    case VLP_MAP: return 1 << op->src;
    case VLP_FUNCTION:
    case VLP_NORMAL: return VLS_ALLFIELDS | VLS_NORMAL;
    case VLP_ESTIMATE_NORMAL: return VL_F;   /* which op set F picks the method */
    case VLP_FLIP_NORMAL: return VLS_NORMAL;
    default: return 0;
    }
}

int vlp_op_writes(const vlp_op *op)
{
    switch (op->kind) {
    case VLP_FUNCTION: return op->fields | VLS_NORMAL;  /* vlFlipNormal may run in it */
    case VLP_ESTIMATE_NORMAL:
    case VLP_NORMAL:
    case VLP_FLIP_NORMAL: return VLS_NORMAL;
    default: return op->fields;
    }
}

/* Bits an op sets whatever happens (a plan stops needing them before it). */
static int op_kills(const vlp_op *op)
{
    switch (op->kind) {
    case VLP_FUNCTION:
    case VLP_NORMAL:
    case VLP_FLIP_NORMAL: return 0;
    default: return vlp_op_writes(op);
    }
}

void vlp_plan(const vls_object *o, int end, int need, vlp_plan_bits *plan)
{
    for (int w = 0; w < VLP_PLAN_WORDS; w++)
        plan->w[w] = 0;
    plan->all = end > VLP_PLAN_MAX;
    if (plan->all)
        return;
    for (int i = end - 1; i >= 0 && need; i--) {
        const vlp_op *op = &o->ops[i];
        if (vlp_op_writes(op) & need) {
            plan->w[i >> 6] |= (uint64_t)1 << (i & 63);
            need = (need & ~op_kills(op)) | vlp_op_reads(op);
        }
    }
}

/* The ops of plan p over [0, end) into list; their count. */
static int plan_list(const vlp_plan_bits *p, int end, int *list)
{
    int n = 0;
    for (int i = 0; i < end; i++)
        if (vlp_plan_has(p, i))
            list[n++] = i;
    return n;
}

/* The op lists of plans first and rest (memory in an->store); 0 when
 * memory runs out. */
static int make_lists(const vls_object *o, const vlp_plan_bits *first,
                      const vlp_plan_bits *rest, vlp_analysis *an)
{
    size_t room = 2 * (size_t)o->n_ops;
    for (int i = 0; i < o->n_ops; i++)
        if (o->ops[i].kind == VLP_ESTIMATE_NORMAL) {
            an->n_prefix++;
            room += (size_t)i;
        }
    an->store = vl_malloc((room > 0 ? room : 1) * sizeof *an->store);
    an->prefix = vl_calloc(an->n_prefix > 0 ? (size_t)an->n_prefix : 1, sizeof *an->prefix);
    if (!an->store || !an->prefix)
        return 0;
    int *at = an->store;
    an->first_ops = (vlp_oplist){plan_list(first, o->n_ops, at), at};
    at += an->first_ops.n;
    int n = 0;
    for (int i = 0; i < o->n_ops; i++)
        if (vlp_plan_has(rest, i) && !vlp_plan_has(first, i))
            at[n++] = i;
    an->more_ops = (vlp_oplist){n, at};
    at += n;
    for (int i = 0, k = 0; i < o->n_ops; i++)
        if (o->ops[i].kind == VLP_ESTIMATE_NORMAL) {
            vlp_plan_bits p;
            vlp_plan(o, i, VL_F, &p);
            an->prefix[k] = (vlp_prefix){i, {plan_list(&p, i, at), at}};
            at += an->prefix[k++].ops.n;
        }
    return 1;
}

int vlp_analyse(vls_object *o)
{
    for (int i = 0; i < o->n_ffd; i++)
        if (!vlp_ffd_prepare(&o->ffd[i]))
            return 0;
    vlp_analysis *an = vl_calloc(1, sizeof *an);
    if (!an)
        return 0;
    vlp_plan_bits first, rest;
    vlp_plan(o, o->n_ops, VL_O, &first);
    vlp_plan(o, o->n_ops, VLS_ALLFIELDS | VLS_NORMAL, &rest);
    an->cont = !first.all && !rest.all;
    for (int j = 0; j < o->n_ops && an->cont; j++) {
        if (!vlp_plan_has(&rest, j) || vlp_plan_has(&first, j))
            continue;
        int touched = vlp_op_reads(&o->ops[j]) | vlp_op_writes(&o->ops[j]);
        for (int i = j + 1; i < o->n_ops; i++)
            if (vlp_plan_has(&first, i) && (vlp_op_writes(&o->ops[i]) & touched))
                an->cont = 0;
    }
    if (!make_lists(o, &first, &rest, an)) {
        vlp_analysis_free(an);
        return 0;
    }
    const vlp_oplist *l = &an->first_ops;
    an->fn_maps = l->n >= 1 && o->ops[l->op[0]].kind == VLP_FUNCTION;
    for (int j = 1; j < l->n; j++)
        an->fn_maps &= o->ops[l->op[j]].kind == VLP_MAP;
    an->fast = vlp_fast_build(o);
    o->an = an;
    return 1;
}

void vlp_analysis_free(vlp_analysis *an)
{
    if (!an)
        return;
    vlp_fast_free(an->fast);
    vl_free(an->store);
    vl_free(an->prefix);
    vl_free(an);
}
