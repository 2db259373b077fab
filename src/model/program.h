/*
 * program.h - object programs (prefix vlp_): the field commands of an
 * object block recorded as ops, analysed when the object closes, and
 * evaluated at each sample in a per-thread sample context (API.md
 * semantics 2-4).
 *
 * One op list serves both uses of a field command: in an object block the
 * command appends its op; in a field function it runs the same op at once
 * on the current sample (vlp_exec).
 */
#ifndef VLP_PROGRAM_H
#define VLP_PROGRAM_H

#include "model/scene.h"

typedef enum vlp_kind {
    VLP_SET, VLP_DATASET, VLP_MAP, VLP_LATHE, VLP_SWEEP, VLP_TEXTURE,
    VLP_TILE, VLP_FUNCTION, VLP_ESTIMATE_NORMAL, VLP_NORMAL, VLP_FLIP_NORMAL
} vlp_kind;

typedef struct vlp_op {
    vlp_kind kind;
    int fields;                       /* fields written (VLP_FUNCTION: allowed) */
    double c;                         /* VLP_SET */
    const vld_dataset *ds;            /* DATASET, LATHE, SWEEP, TEXTURE */
    int normalise;
    vld_filter filter;                /* as it was when the command was called */
    const vls_mapping *map;           /* MAP */
    int src;                          /* MAP: index of the input field */
    int j;                            /* MAP: 0-based output component */
    double gap;                       /* LATHE */
    const vls_trajectory *traj;       /* SWEEP */
    vlenum tex;                       /* TEXTURE: projection */
    double t[3];                      /* TILE */
    void (*fn)(vlvector p, void *misc);                 /* FUNCTION */
    void (*nfn)(vlvector n, vlvector p, void *misc);    /* NORMAL */
    void *misc;
} vlp_op;

/* Bits an op reads and writes (fields and VLS_NORMAL), for the analysis. */
int vlp_op_reads(const vlp_op *op);
int vlp_op_writes(const vlp_op *op);

/* Freeze an object's program (called by its vlEnd): 0 when memory runs out. */
int vlp_analyse(vls_object *o);
typedef struct vlp_analysis vlp_analysis;
void vlp_analysis_free(vlp_analysis *an);

#endif
