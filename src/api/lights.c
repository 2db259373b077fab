/*
 * lights.c - vlAmbient, vlPointLight, vlDirectionalLight.
 */
#include <math.h>

#include "api/api.h"

VL_API void vlAmbient(vlfloat r, vlfloat g, vlfloat b, vlfloat i)
{
    VLA_ENTER(vlAmbient);
    /* API.md vlAmbient: one per scene, last wins; values clipped */
    double *a = vla_g.scene->ambient;
    a[0] = vla_unit(r);
    a[1] = vla_unit(g);
    a[2] = vla_unit(b);
    a[3] = vla_unit(i);
    vla_ok();
}

static int finite3(double x, double y, double z) { return isfinite(x) && isfinite(y) && isfinite(z); }

static void add_light(vla_cmd cmd, const vls_light *l)
{
    vls_scene *s = vla_g.scene;
    vls_light *slot = VL_PUSH(s->lights, s->n_lights, s->cap_lights);
    if (!slot) {
        vla_fail(cmd, ERR_INSUFFICIENTMEMORY, "no memory for the light");
        return;
    }
    *slot = *l;
    vla_ok();
}

VL_API void vlPointLight(vlfloat x, vlfloat y, vlfloat z, vlfloat c1, vlfloat c2, vlfloat c3, vlfloat r,
                         vlfloat g, vlfloat b, vlfloat i)
{
    VLA_ENTER(vlPointLight);
    if (!finite3(x, y, z))
        VLA_FAIL(vlPointLight, ERR_BADPARAMS, "position must be finite");
    /* attenuation min(1, 1/(c1 + c2 d + c3 d^2)) needs a denominator that is
     * positive somewhere: constants >= 0, not all 0 */
    if (!(c1 >= 0 && c2 >= 0 && c3 >= 0) || !finite3(c1, c2, c3) || c1 + c2 + c3 == 0)
        VLA_FAIL(vlPointLight, ERR_BADPARAMS, "attenuation %g %g %g must be >= 0, not all 0", c1, c2, c3);
    if (!(i >= 0) || !isfinite(i))
        VLA_FAIL(vlPointLight, ERR_BADPARAMS, "intensity %g must be >= 0", i);
    vls_light l = {.directional = 0, .i = i};
    vl_v3_set(l.v, x, y, z);
    vl_v3_set(l.att, c1, c2, c3);
    vl_v3_set(l.rgb, vla_unit(r), vla_unit(g), vla_unit(b));
    add_light(VLA_vlPointLight, &l);
}

VL_API void vlDirectionalLight(vlfloat dx, vlfloat dy, vlfloat dz, vlfloat r, vlfloat g, vlfloat b, vlfloat i)
{
    VLA_ENTER(vlDirectionalLight);
    /* API.md vlDirectionalLight: zero vector -> ERR_BADPARAMS */
    if (!finite3(dx, dy, dz) || (dx == 0 && dy == 0 && dz == 0))
        VLA_FAIL(vlDirectionalLight, ERR_BADPARAMS, "direction (%g %g %g) must be non-zero", dx, dy, dz);
    if (!(i >= 0) || !isfinite(i))
        VLA_FAIL(vlDirectionalLight, ERR_BADPARAMS, "intensity %g must be >= 0", i);
    vls_light l = {.directional = 1, .i = i};
    vl_v3_set(l.v, dx, dy, dz);
    vl_v3_normalize(l.v);
    vl_v3_set(l.att, 1, 0, 0);
    vl_v3_set(l.rgb, vla_unit(r), vla_unit(g), vla_unit(b));
    add_light(VLA_vlDirectionalLight, &l);
}
