/*
 * camera.c - vluCamera: the chapter's quick perspective camera.
 */
#include <math.h>

#include "vlu.h"

VL_API void vluCamera(vlfloat ex, vlfloat ey, vlfloat ez, vlfloat lx, vlfloat ly, vlfloat lz)
{
    /* API.md semantics 8: up (0,1,0), 45 degree vertical field of view */
    const double h = 2 * tan(22.5 * 3.14159265358979323846 / 180.0);
    vlcamera c = {{ex, ey, ez}, {lx, ly, lz}, {0, 1, 0}, 1.0, {h, h}, VL_PERSPECTIVE};
    vlCamera(&c);
}
