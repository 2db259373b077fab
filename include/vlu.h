/*
 * vlu.h - the vlib utility library: a quick camera, colour macros, and
 * ready-made field, normal and spatial transfer functions.
 */
#ifndef VLU_H
#define VLU_H

#include "vlib.h"

#ifdef __cplusplus
extern "C" {
#endif

/* three comma-separated components, for vlBackground(WHITE) and the like */
#define WHITE 1., 1., 1.
#define BLACK 0., 0., 0.
#define RED   1., 0., 0.
#define GREEN 0., 1., 0.
#define BLUE  0., 0., 1.

/* ---- Camera ----------------------------------------------------------- */

/* 2: a perspective camera at (ex,ey,ez) looking at (lx,ly,lz), up (0,1,0),
 * 45 degrees vertical field of view (distance 1, viewport 2 tan 22.5 deg);
 * errors as vlCamera (ERR_BADPARAMS when the eye is the point looked at or
 * looks straight up or down). */
VL_API void vluCamera(vlfloat ex, vlfloat ey, vlfloat ez, vlfloat lx, vlfloat ly, vlfloat lz);

#ifdef __cplusplus
}
#endif

#endif /* VLU_H */
