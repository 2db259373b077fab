/*
 * parallel.c - vlParallel and vlIsParent.  This build has no message-
 * passing layer: vlParallel validates its arguments and reports ERR_PVM
 * (API.md: the layer is not there), rendering stays local, and every
 * program is the parent.
 */
#include "api/api.h"

VL_API void vlParallel(vlstring machine, vlstring filename, vlint argc, vlstring *argv, vlint nice, vlint tasks)
{
    VLA_ENTER(vlParallel);
    (void)nice;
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
    VLA_FAIL(vlParallel, ERR_PVM, "this vlib was built without MPI: rendering stays local");
}

VL_API vlbool vlIsParent(void)
{
    VLA_ENTER_R(vlIsParent, VL_TRUE);
    vla_ok();
    return VL_TRUE;
}
