/*
 * local.c - the distribution layer of a build without MPI: one process,
 * every job run here, and vlParallel has no layer to start slaves with.
 */
#ifndef VLIB_HAVE_MPI
#include <stdio.h>

#include "parallel/parallel.h"

void vlt_init(void) {}
void vlt_finish(void) {}
int vlt_is_parent(void) { return 1; }
int vlt_processes(void) { return 1; }

vlenum vlt_spawn(const char *machine, const char *file, int argc, char **argv, int nice,
                 int tasks, char why[VLI_WHY])
{
    (void)machine, (void)file, (void)argc, (void)argv, (void)nice, (void)tasks;
    snprintf(why, VLI_WHY, "this vlib was built without MPI: rendering stays local");
    return ERR_PVM;
}

vlenum vlt_share(const vlt_work *w, char why[VLI_WHY])
{
    return w->n > 0 ? w->run(w->ctx, 0, w->n, why) : ERR_OK;
}
#endif
