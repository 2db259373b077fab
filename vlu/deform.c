/*
 * deform.c - the spatial transfer functions vluTaper, vluBend, vluTwist.
 * vlu.h describes each by the deformation D the object shows; each
 * function moves the sampling point p to D^-1(p), the point whose fields
 * appear at p.  Pure: they run on the render workers.
 */
#include <math.h>

#include "vlu.h"

#define VLU_PI 3.14159265358979323846

VL_API void vluTaper(vlvector p, void *misc)
{
    static const vlutaper def = {1, .5, .5, .5};
    const vlutaper *t = misc ? misc : &def;
    double s = t->bottom + (t->top - t->bottom) * p[1];
    if (!(s > 0)) {
        /* a cross-section scaled to nothing or turned inside out shows
         * nothing: no boundary holds an infinite coordinate */
        p[0] = HUGE_VAL;
        return;
    }
    p[0] = t->x + (p[0] - t->x) / s;
    p[2] = t->z + (p[2] - t->z) / s;
}

VL_API void vluBend(vlvector p, void *misc)
{
    static const vlubend def = {45, .5};
    const vlubend *b = misc ? misc : &def;
    double k = b->angle * VLU_PI / 180, dx = p[0] - b->x, c = p[1];
    /* With R = 1/k and C = (x + R, 0) the centre of curvature, D took the
     * point at distance d from the line and height y to C + (R - d)
     * (-cos phi, sin phi), phi = k y.  So (A, B) = (1 - k dx, k p_y) =
     * k (R - d) (cos phi, sin phi), where k (R - d) = 1 - k d > 0 for points
     * nearer the line than C: phi = atan2(B, A), and d = (1 - h) / k for
     * h = |(A, B)|, rationalised to (2 dx - k (dx^2 + p_y^2)) / (1 + h) so
     * that a slight bend (R huge) loses no precision and k = 0 is the
     * identity. */
    double A = 1 - k * dx, B = k * c, h = sqrt(A * A + B * B);
    double phi = atan2(B, A);
    /* the arc runs one way from the base: up to a full turn either way */
    if (k > 0 && phi < 0)
        phi += 2 * VLU_PI;
    else if (k < 0 && phi > 0)
        phi -= 2 * VLU_PI;
    p[0] = b->x + (2 * dx - k * (dx * dx + c * c)) / (1 + h);
    p[1] = k != 0 ? phi / k : c;
}

VL_API void vluTwist(vlvector p, void *misc)
{
    static const vlutwist def = {90, .5, .5};
    const vlutwist *t = misc ? misc : &def;
    /* undo D's turn by angle y about y: a turn by -angle y */
    double th = -t->angle * p[1] * VLU_PI / 180, c = cos(th), s = sin(th);
    double dx = p[0] - t->x, dz = p[2] - t->z;
    p[0] = t->x + dx * c + dz * s;
    p[2] = t->z - dx * s + dz * c;
}
