/*
 * place.h - where the block stack is, seen from outside through the API
 * alone (vlib.h, no cmocka), so that the fault tests (fault/fault.h) and
 * the fuzz API driver (fuzz/api.c) share one probe.
 */
#ifndef VL_PLACE_H
#define VL_PLACE_H

#include <stddef.h>

#include "vlib.h"

/* 0 top, 1 scene, 2 object, 3 child object, -1 not initialised.  Each
 * probe fails in exactly one place with ERR_BADPARAMS (elsewhere
 * ERR_OUTSIDESCOPE); before vlInit and after the final vlEnd none touches
 * the flag.  Changes the flag. */
static inline int vlt_place(void)
{
    vlScale(0, 1, 1);                          /* scope 3 */
    vlenum a = vlError();
    vlRayDepth(-1);                            /* scope 2 */
    vlenum b = vlError();
    vlParallel(NULL, NULL, 0, NULL, 0, 1);     /* scope 1 */
    vlenum c = vlError();
    if (a == b && b == c)
        return -1;
    if (a == ERR_BADPARAMS) {
        vlSurface(0, 0);                       /* in a child: ERR_OUTSIDESCOPE first */
        return vlError() == ERR_OUTSIDESCOPE ? 3 : 2;
    }
    return b == ERR_BADPARAMS ? 1 : c == ERR_BADPARAMS ? 0 : -2;
}

#endif
