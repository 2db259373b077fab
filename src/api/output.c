/*
 * output.c - what a scene produces: vlCamera, vlImage, vlSuperSample,
 * vlWindow, vlVoxelize, and the object's vlRenderTexture.
 */
#include <math.h>
#include <string.h>

#include "api/api.h"

VL_API void vlCamera(vlcamera *camera)
{
    VLA_ENTER(vlCamera);
    /* API.md vlCamera: NULL, zero vuv or view normal, collinear vuv,
     * negative distance (zero with VL_PERSPECTIVE), non-positive viewport,
     * unknown type -> ERR_BADPARAMS */
    if (!camera)
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "NULL camera");
    const vlcamera *c = camera;
    double d[3], x[3];
    if (!vl_v3_finite(c->vrp) || !vl_v3_finite(c->lookat) || !vl_v3_finite(c->vuv))
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "vectors must be finite");
    vl_v3_sub(d, c->lookat, c->vrp);
    if (vl_v3_len(d) == 0)
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "vrp and lookat coincide: no view direction");
    if (vl_v3_len(c->vuv) == 0)
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "zero up vector");
    vl_v3_cross(x, c->vuv, d);
    if (vl_v3_len(x) <= 1e-12 * vl_v3_len(c->vuv) * vl_v3_len(d))
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "up vector parallel to the view direction");
    if (c->type != VL_PERSPECTIVE && c->type != VL_ORTHOGRAPHIC)
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "unknown projection %d", c->type);
    if (!(c->distance >= 0) || !isfinite(c->distance) || (c->type == VL_PERSPECTIVE && c->distance == 0))
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "distance %g must be %s", c->distance,
                 c->type == VL_PERSPECTIVE ? "> 0 for a perspective camera" : ">= 0");
    if (!(c->viewport[0] > 0 && c->viewport[1] > 0) || !isfinite(c->viewport[0]) || !isfinite(c->viewport[1]))
        VLA_FAIL(vlCamera, ERR_BADPARAMS, "viewport %g x %g must be positive", c->viewport[0], c->viewport[1]);
    vla_g.scene->camera = *c;
    vla_g.scene->has_camera = 1;
    vla_ok();
}

/* Largest image side: keeps w*h*ss*ss*channels far from overflow, and an
 * absurd size an error rather than an allocation failure. */
#define VLA_MAX_SIDE 65536

VL_API void vlImage(vlstring filename, vlfloat aspect, vlint w, vlint h)
{
    VLA_ENTER(vlImage);
    /* API.md vlImage: non-positive -> ERR_BADPARAMS */
    if (!filename || !filename[0])
        VLA_FAIL(vlImage, ERR_BADPARAMS, "no file name");
    if (!(aspect > 0) || !isfinite(aspect))
        VLA_FAIL(vlImage, ERR_BADPARAMS, "aspect %g must be > 0", aspect);
    if (w <= 0 || h <= 0 || w > VLA_MAX_SIDE || h > VLA_MAX_SIDE)
        VLA_FAIL(vlImage, ERR_BADPARAMS, "size %d x %d must be 1..%d each way", w, h, VLA_MAX_SIDE);
    char *name = vl_strdup(filename);
    if (!name)
        VLA_FAIL(vlImage, ERR_INSUFFICIENTMEMORY, "no memory for the file name");
    vls_scene *s = vla_g.scene;
    vl_free(s->image);
    s->image = name;
    s->aspect = aspect;
    s->w = w;
    s->h = h;
    vla_ok();
}

VL_API void vlImageFormat(vlint bits, vlbool alpha)
{
    VLA_ENTER(vlImageFormat);
    if (bits != 8 && bits != 16)
        VLA_FAIL(vlImageFormat, ERR_BADPARAMS, "%d bits a channel: 8 or 16", bits);
    vla_g.scene->image_bits = bits;
    vla_g.scene->image_alpha = alpha != 0;
    vla_ok();
}

VL_API void vlSuperSample(vlint s)
{
    VLA_ENTER(vlSuperSample);
    /* API.md vlSuperSample: s < 1 -> ERR_BADPARAMS */
    if (s < 1 || s > 64)
        VLA_FAIL(vlSuperSample, ERR_BADPARAMS, "%d rays a side must be 1..64", s);
    vla_g.scene->ss = s;
    vla_ok();
}

VL_API void vlWindow(vlint x1, vlint y1, vlint x2, vlint y2)
{
    VLA_ENTER(vlWindow);
    /* API.md vlWindow: corners in either order; clipped to the image when
     * it renders */
    vls_scene *s = vla_g.scene;
    s->window[0] = x1 < x2 ? x1 : x2;
    s->window[1] = y1 < y2 ? y1 : y2;
    s->window[2] = x1 < x2 ? x2 : x1;
    s->window[3] = y1 < y2 ? y2 : y1;
    s->has_window = 1;
    vla_ok();
}

VL_API void vlRenderTexture(vlenum type, vlstring filename, vlenum bpp, vlint w, vlint h)
{
    VLA_ENTER(vlRenderTexture);
    if (type < VL_SPHERICAL || type > VL_PLANEZ2)
        VLA_FAIL(vlRenderTexture, ERR_BADPARAMS, "unknown surface type %d", type);
    if (!filename || !filename[0])
        VLA_FAIL(vlRenderTexture, ERR_BADPARAMS, "no file name");
    if (bpp != VL_8BIT && bpp != VL_16BIT)
        VLA_FAIL(vlRenderTexture, ERR_BADPARAMS, "depth %d is neither VL_8BIT nor VL_16BIT", bpp);
    if (w <= 0 || h <= 0 || w > VLA_MAX_SIDE || h > VLA_MAX_SIDE)
        VLA_FAIL(vlRenderTexture, ERR_BADPARAMS, "size %d x %d must be 1..%d each way", w, h, VLA_MAX_SIDE);
    vls_object *o = vla_g.object;
    char *name = vl_strdup(filename);
    vls_rtex *slot = name ? VL_PUSH(o->rtex, o->n_rtex, o->cap_rtex) : NULL;
    if (!slot) {
        vl_free(name);
        VLA_FAIL(vlRenderTexture, ERR_INSUFFICIENTMEMORY, "no memory for the request");
    }
    *slot = (vls_rtex){type, name, bpp, w, h};
    vla_ok();
}

VL_API void vlVoxelize(vlvoxelize *voxelize)
{
    VLA_ENTER(vlVoxelize);
    /* API.md semantics 9: dim < 1, no fields, a NULL struct or filename, an
     * unknown type or byte order -> ERR_BADPARAMS */
    if (!voxelize)
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "NULL description");
    const vlvoxelize *v = voxelize;
    if (!v->filename || !v->filename[0])
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "no file name");
    if (!vls_fields_valid(v->fields))
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "fields 0x%x name no field or unknown bits", (unsigned)v->fields);
    for (int a = 0; a < 3; a++)
        if (v->dim[a] < 1 || v->dim[a] > VLA_MAX_SIDE)
            VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "dim %d %d %d must be 1..%d", v->dim[0], v->dim[1],
                     v->dim[2], VLA_MAX_SIDE);
    if (v->type < VL_UINT8 || v->type > VL_DOUBLE)
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "unknown voxel type %d", v->type);
    if (v->endian != VL_BIG && v->endian != VL_LITTLE)
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "unknown byte order %d", v->endian);
    if (!vl_v3_finite(v->v1) || !vl_v3_finite(v->v2))
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "box corners must be finite");
    /* [min, max] is the clamp range and, for integer types, what the full
     * range of the type stands for: it must not be empty */
    if (!(v->min < v->max) || !isfinite(v->min) || !isfinite(v->max))
        VLA_FAIL(vlVoxelize, ERR_BADPARAMS, "range [%g, %g] must have min < max", v->min, v->max);
    vls_scene *s = vla_g.scene;
    char *name = vl_strdup(v->filename);
    vlvoxelize *slot = name ? VL_PUSH(s->vox, s->n_vox, s->cap_vox) : NULL;
    if (!slot) {
        vl_free(name);
        VLA_FAIL(vlVoxelize, ERR_INSUFFICIENTMEMORY, "no memory for the request");
    }
    *slot = *v;
    slot->filename = name;
    vla_ok();
}
