/*
 * parallel.h - distribution over processes (prefix vlt_): vlParallel's
 * slaves, and sharing a job's units among the parent and its slaves.
 *
 * Every process runs the same user program: the parent (the program the
 * user started, or rank 0 under mpirun) and its slaves (spawned by
 * vlParallel, or ranks 1..N-1).  Each builds the same scenes; when a scene
 * closes, every process calls vlt_share for each job (each voxelisation,
 * the image, each vlRenderTexture map) in the same order, or vlt_skip for
 * a job it cannot run (no memory for it).  In the parent, vlt_share hands the
 * job's units out dynamically to itself and the slaves and gathers the
 * slaves' bytes into the output; in a slave it computes the units the
 * parent hands it and sends their bytes back; the parent alone writes
 * files.  Without slaves (or in a build without MPI) it simply runs every
 * unit locally.
 */
#ifndef VLT_PARALLEL_H
#define VLT_PARALLEL_H

#include <stddef.h>
#include "vlib.h"
#include "io/io.h"

/* A job: n items (image rows, voxel slabs), item i being the bytes
 * [base + i size, base + (i+1) size) of out; run(ctx, first, count, why)
 * computes items first .. first+count-1 with every local core (ERR_OK or
 * its error).  How items are grouped into the units handed out is the
 * parent's choice, so the processes need not agree on it. */
typedef struct vlt_work {
    int n;
    size_t base, size;
    vlenum (*run)(void *ctx, int first, int count, char why[VLI_WHY]);
    unsigned char *out;
    void *ctx;
} vlt_work;

/* At vlInit: a process started by MPI (a slave, or any rank under mpirun)
 * connects to its parent or slaves here. */
void vlt_init(void);
/* At the final vlEnd: release the slaves and the message layer. */
void vlt_finish(void);

int vlt_is_parent(void);
/* Processes that share jobs (1 without slaves). */
int vlt_processes(void);

/* vlParallel in the parent: start `tasks` slaves of `file` on `machine`.
 * ERR_OK, or ERR_PVM with a reason. */
vlenum vlt_spawn(const char *machine, const char *file, int argc, char **argv, int nice,
                 int tasks, char why[VLI_WHY]);

/* Run a job, shared as the top of the file says.  ERR_OK; the job's own
 * error; or, in the parent, ERR_PVM when a slave failed (its units were
 * computed again locally, so out is still complete). */
vlenum vlt_share(const vlt_work *w, char why[VLI_WHY]);
/* Whether outcome e of a job becomes the outcome of the jobs so far,
 * `so_far` (a scene's outputs, each made whatever became of the ones
 * before): the first failure is kept, and ERR_PVM (a slave lost, the
 * output complete) only while nothing has failed. */
static inline int vlt_worse(vlenum e, vlenum so_far)
{
    return e != ERR_OK && (so_far == ERR_OK || (so_far == ERR_PVM && e != ERR_PVM));
}

/* The next `jobs` jobs, which this process cannot run: shared with no
 * items, so that every process still counts the same jobs. */
void vlt_skip(int jobs);

#endif
