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

typedef struct vlp_analysis {
    vlp_plan_bits first;              /* for VL_O */
    vlp_plan_bits rest;               /* for every field and the normal */
    int cont;                         /* rest may continue from first's state */
} vlp_analysis;

/* The plan for the bits `need` at the end of ops [0, end). */
void vlp_plan(const vls_object *o, int end, int need, vlp_plan_bits *plan);

static inline int vlp_plan_has(const vlp_plan_bits *p, int i)
{
    return p->all || (p->w[i >> 6] >> (i & 63) & 1);
}

#endif
