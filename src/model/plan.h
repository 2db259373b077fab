/*
 * plan.h - evaluation plans: which ops of a program a sample runs (see the
 * notes at the top of program.c).
 */
#ifndef VLP_PLAN_H
#define VLP_PLAN_H

#include <stdint.h>
#include "model/program.h"

/* Programs longer than this run every op (no laziness): plans are bit
 * sets on the stack. */
#define VLP_PLAN_MAX 512
#define VLP_PLAN_WORDS (VLP_PLAN_MAX / 64)

typedef struct vlp_plan_bits {
    uint64_t w[VLP_PLAN_WORDS];
    int all;                          /* run every op */
} vlp_plan_bits;

/* A plan as the list of its ops, in program order. */
typedef struct vlp_oplist {
    int n;
    const int *op;
} vlp_oplist;

/* The plan of a prefix [0, end) for VL_F: what vlEstimateNormal at op end
 * re-runs at its secondary points. */
typedef struct vlp_prefix {
    int end;
    vlp_oplist ops;
} vlp_prefix;

typedef struct vlp_analysis {
    /* the plans the renderer asks for at every sample, as op lists, so a
     * sample neither plans nor scans the whole program: `first` for VL_O,
     * `rest` for every field and the normal */
    int cont;                         /* rest may continue from first's state */
    vlp_oplist first_ops;             /* first */
    vlp_oplist more_ops;              /* rest less first (with cont) */
    int fn_maps;                      /* first is one field function and then transfer
                                         functions only (the usual implicit surface: F by
                                         a function, O a table of F), which eval.c's line
                                         runs with the function's context set once */
    int n_prefix;
    vlp_prefix *prefix;               /* one per vlEstimateNormal op, by end */
    int *store;                       /* the lists' memory */
    struct vlp_fast *fast;            /* the program's fast form (fast.h), or NULL */
} vlp_analysis;

/* The plan for the bits `need` at the end of ops [0, end). */
void vlp_plan(const vls_object *o, int end, int need, vlp_plan_bits *plan);

static inline int vlp_plan_has(const vlp_plan_bits *p, int i)
{
    return p->all || (p->w[i >> 6] >> (i & 63) & 1);
}

#endif
