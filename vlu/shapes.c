/*
 * shapes.c - vluSphere, vluBox, vluTorus, vluCylinder: normalised distance
 * fields set on VL_F (the values are defined in vlu.h).  Pure functions of
 * the point and their parameters, so they run on any render worker.
 */
#include <math.h>

#include "vlu.h"

VL_API void vluSphere(vlvector p, void *misc)
{
    static const vlusphere def = {{.5, .5, .5}, .5};
    const vlusphere *s = misc ? misc : &def;
    if (!(s->radius > 0)) {
        vlSet(VL_F, -1.);
        return;
    }
    double dx = p[0] - s->centre[0], dy = p[1] - s->centre[1], dz = p[2] - s->centre[2];
    vlSet(VL_F, 1 - sqrt(dx * dx + dy * dy + dz * dz) / s->radius);
}

VL_API void vluBox(vlvector p, void *misc)
{
    static const vlubox def = {{.5, .5, .5}, {.5, .5, .5}};
    const vlubox *b = misc ? misc : &def;
    double m = 0;
    for (int a = 0; a < 3; a++) {
        if (!(b->half[a] > 0)) {
            vlSet(VL_F, -1.);
            return;
        }
        m = fmax(m, fabs(p[a] - b->centre[a]) / b->half[a]);
    }
    vlSet(VL_F, 1 - m);
}

VL_API void vluTorus(vlvector p, void *misc)
{
    static const vlutorus def = {{.5, .5, .5}, .35, .15};
    const vlutorus *t = misc ? misc : &def;
    if (!(t->major > 0 && t->minor > 0)) {
        vlSet(VL_F, -1.);
        return;
    }
    double dx = p[0] - t->centre[0], dy = p[1] - t->centre[1], dz = p[2] - t->centre[2];
    double ring = sqrt(dx * dx + dz * dz) - t->major;
    vlSet(VL_F, 1 - sqrt(ring * ring + dy * dy) / t->minor);
}

VL_API void vluCylinder(vlvector p, void *misc)
{
    static const vlucylinder def = {{.5, .5, .5}, .5, .5};
    const vlucylinder *c = misc ? misc : &def;
    if (!(c->radius > 0 && c->half > 0)) {
        vlSet(VL_F, -1.);
        return;
    }
    double dx = p[0] - c->centre[0], dz = p[2] - c->centre[2];
    double r = sqrt(dx * dx + dz * dz) / c->radius;
    vlSet(VL_F, 1 - fmax(r, fabs(p[1] - c->centre[1]) / c->half));
}
