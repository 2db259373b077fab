/*
 * parallel.c - vlParallel and vlIsParent (the layer is in mpi.c, or
 * local.c in a build without MPI).
 */
#include "api/api.h"
#include "parallel/parallel.h"

void vlt_skip(int jobs)
{
    vlt_work none = {0};
    char why[VLI_WHY];
    for (int i = 0; i < jobs; i++)
        vlt_share(&none, why);
}

VL_API void vlParallel(vlstring machine, vlstring filename, vlint argc, vlstring *argv, vlint nice, vlint tasks)
{
    VLA_ENTER(vlParallel);
    /* API.md vlParallel: tasks < 1 or a NULL string -> ERR_BADPARAMS */
    if (!machine || !filename)
        VLA_FAIL(vlParallel, ERR_BADPARAMS, "NULL %s", machine ? "program" : "machine");
    if (tasks < 1)
        VLA_FAIL(vlParallel, ERR_BADPARAMS, "tasks %d < 1", tasks);
    if (argc < 0 || (argc > 0 && !argv))
        VLA_FAIL(vlParallel, ERR_BADPARAMS, "argc %d without argv", argc);
    for (int i = 0; i < argc; i++)
        if (!argv[i])
            VLA_FAIL(vlParallel, ERR_BADPARAMS, "argv[%d] is NULL", i);
    /* API.md vlParallel: in a slave it does nothing, so parent and slaves
     * run the same program */
    if (!vlt_is_parent()) {
        vla_ok();
        return;
    }
    char why[VLI_WHY] = "";
    vlenum e = vlt_spawn(machine, filename, argc, argv, nice, tasks, why);
    if (e != ERR_OK)
        VLA_FAIL(vlParallel, e, "%s on %s: %s", filename, machine, why);
    vla_ok();
}

VL_API vlbool vlIsParent(void)
{
    VLA_ENTER_R(vlIsParent, VL_TRUE);
    vla_ok();
    return vlt_is_parent() ? VL_TRUE : VL_FALSE;
}
