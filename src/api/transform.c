/*
 * transform.c - vlScale, vlRotate, vlTranslate, vlFlipAxis, vlFlipPlane.
 * Each composes in world space in call order (API.md semantics 1): the
 * object's matrix becomes T x M.
 */
#include <math.h>

#include "api/api.h"

static void compose(const vl_mat4 *t)
{
    vls_object *o = vla_g.object;
    vl_mat_mul(&o->xform, t, &o->xform);
    vla_ok();
}

VL_API void vlScale(vlfloat x, vlfloat y, vlfloat z)
{
    VLA_ENTER(vlScale);
    /* API.md vlScale: non-positive -> ERR_BADPARAMS */
    if (!(x > 0 && y > 0 && z > 0) || !isfinite(x) || !isfinite(y) || !isfinite(z))
        VLA_FAIL(vlScale, ERR_BADPARAMS, "factors %g %g %g must be > 0", x, y, z);
    vl_mat4 t;
    vl_mat_scale(&t, x, y, z);
    compose(&t);
}

VL_API void vlRotate(vlfloat x, vlfloat y, vlfloat z)
{
    VLA_ENTER(vlRotate);
    if (!isfinite(x) || !isfinite(y) || !isfinite(z))
        VLA_FAIL(vlRotate, ERR_BADPARAMS, "angles must be finite");
    /* API.md vlRotate: about world x, then y, then z */
    vl_mat4 rx, ry, rz, t;
    vl_mat_rotate(&rx, 0, x);
    vl_mat_rotate(&ry, 1, y);
    vl_mat_rotate(&rz, 2, z);
    vl_mat_mul(&t, &ry, &rx);
    vl_mat_mul(&t, &rz, &t);
    compose(&t);
}

VL_API void vlTranslate(vlfloat x, vlfloat y, vlfloat z)
{
    VLA_ENTER(vlTranslate);
    if (!isfinite(x) || !isfinite(y) || !isfinite(z))
        VLA_FAIL(vlTranslate, ERR_BADPARAMS, "offsets must be finite");
    vl_mat4 t;
    vl_mat_translate(&t, x, y, z);
    compose(&t);
}

VL_API void vlFlipAxis(vlbool x, vlbool y, vlbool z)
{
    VLA_ENTER(vlFlipAxis);
    /* a half turn about an axis negates the other two coordinates; the
     * three half turns commute, so their order does not matter */
    double s[3] = {1, 1, 1};
    const vlbool on[3] = {x, y, z};
    for (int a = 0; a < 3; a++)
        if (on[a]) {
            s[(a + 1) % 3] = -s[(a + 1) % 3];
            s[(a + 2) % 3] = -s[(a + 2) % 3];
        }
    vl_mat4 t;
    vl_mat_scale(&t, s[0], s[1], s[2]);
    compose(&t);
}

VL_API void vlFlipPlane(vlbool x, vlbool y, vlbool z)
{
    VLA_ENTER(vlFlipPlane);
    /* API.md vlFlipPlane: negate world x, y, z */
    vl_mat4 t;
    vl_mat_scale(&t, x ? -1 : 1, y ? -1 : 1, z ? -1 : 1);
    compose(&t);
}
