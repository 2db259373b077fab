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

/* ---- Distance fields ----------------------------------------------------
 * Field functions: vlFunction(VL_F, vluSphere, &params), or misc NULL for
 * the defaults (each shape centred in the unit domain, touching its faces).
 * Each sets VL_F, and only VL_F, at the object-space point p to a
 * normalised distance: 1 at the shape's core, 0 on its surface, > 0 inside,
 * < 0 outside, linear in the (scaled) distance, so vlSurface(VL_F, 0.) is
 * the surface.  Sizes must be > 0; a size <= 0 makes the shape empty
 * (F = -1 everywhere).  Thread-safe. */

typedef struct vlusphere {
    vlvector centre;
    vlfloat radius;
} vlusphere;
/* F = 1 - |p - centre| / radius.  NULL: centre (.5,.5,.5), radius .5 */
VL_API void vluSphere(vlvector p, void *misc);

typedef struct vlubox {
    vlvector centre;
    vlvector half;                /* half the edge lengths */
} vlubox;
/* F = 1 - max over the axes a of |p_a - centre_a| / half_a.
 * NULL: centre (.5,.5,.5), half (.5,.5,.5) (the unit domain itself) */
VL_API void vluBox(vlvector p, void *misc);

typedef struct vlutorus {
    vlvector centre;
    vlfloat major;                /* radius of the core circle */
    vlfloat minor;                /* radius of the tube */
} vlutorus;
/* The core circle lies in the plane y = centre_y, about the axis parallel
 * to y through centre.  With (dx,dy,dz) = p - centre, the distance to it is
 * d = sqrt((sqrt(dx^2 + dz^2) - major)^2 + dy^2), and F = 1 - d / minor.
 * NULL: centre (.5,.5,.5), major .35, minor .15 */
VL_API void vluTorus(vlvector p, void *misc);

typedef struct vlucylinder {
    vlvector centre;
    vlfloat radius;
    vlfloat half;                 /* half the height */
} vlucylinder;
/* Axis parallel to y through centre, capped at centre_y -+ half:
 * F = 1 - max(r / radius, |p_y - centre_y| / half), r = distance of p
 * from the axis.  NULL: centre (.5,.5,.5), radius .5, half .5 */
VL_API void vluCylinder(vlvector p, void *misc);

/* ---- Noise and solid textures --------------------------------------------
 * Gradient noise after Perlin's "improved noise" (quintic fade, twelve
 * cube-edge gradients) hashed through one fixed permutation, so every
 * machine draws the same textures; period 256 along each axis.  The two
 * noise functions are plain functions, usable anywhere (before vlInit too).
 * The textures are field functions setting VL_R, VL_G and VL_B:
 * vlFunction(VL_R | VL_G | VL_B, vluWood, &params), misc NULL for the
 * defaults.  Thread-safe. */

/* noise at (x,y,z): smooth, in [-1, 1], 0 at every integer point and for a
 * coordinate that is not finite */
VL_API vlfloat vluNoise(vlfloat x, vlfloat y, vlfloat z);
/* turbulence: the sum over o = 0 .. octaves-1 of |vluNoise(2^o (x,y,z))| / 2^o,
 * in [0, 2); 0 when octaves < 1 */
VL_API vlfloat vluNoiseSum(vlfloat x, vlfloat y, vlfloat z, vlint octaves);

typedef struct vluwood {
    vlvector light, dark;         /* colours of the two sides of a ring */
    vlvector centre;              /* the tree's axis: parallel to z through it */
    vlfloat rings;                /* rings per unit of distance from the axis */
    vlfloat turbulence;           /* amplitude of the noise, in rings */
    vlfloat frequency;            /* of the noise, in features per unit */
    vlint octaves;
} vluwood;
/* s = rings r + turbulence vluNoiseSum(frequency p, octaves), r = distance
 * of p from the axis; t = (1 - cos 2 pi s) / 2; colour = light + t (dark -
 * light): light where s is whole, dark halfway between.  NULL: light
 * (.85,.62,.37), dark (.52,.32,.16), centre (.5,.5,.5), rings 10,
 * turbulence .5, frequency 4, octaves 3 */
VL_API void vluWood(vlvector p, void *misc);

typedef struct vlumarble {
    vlvector light, dark;
    vlfloat stripes;              /* stripes per unit along x */
    vlfloat turbulence;           /* amplitude of the noise, in stripes */
    vlfloat frequency;
    vlint octaves;
} vlumarble;
/* s = stripes p_x + turbulence vluNoiseSum(frequency p, octaves); t and the
 * colour as vluWood.  NULL: light (.93,.93,.9), dark (.3,.3,.35),
 * stripes 4, turbulence 2, frequency 4, octaves 5 */
VL_API void vluMarble(vlvector p, void *misc);

typedef struct vluchecker {
    vlvector a, b;                /* the two colours */
    vlfloat cells;                /* cells per unit along each axis */
} vluchecker;
/* colour a where floor(cells p_x) + floor(cells p_y) + floor(cells p_z) is
 * even, b where it is odd.  NULL: a white, b black, cells 8 */
VL_API void vluChecker(vlvector p, void *misc);

typedef struct vluturbulence {
    vlvector low, high;           /* colours at turbulence 0 and 1 */
    vlfloat frequency;
    vlint octaves;
} vluturbulence;
/* t = min(1, vluNoiseSum(frequency p, octaves)); colour = low + t (high -
 * low).  NULL: low black, high white, frequency 4, octaves 4 */
VL_API void vluTurbulence(vlvector p, void *misc);

/* ---- Spatial transfer functions ------------------------------------------
 * vlSTF(vluTwist, &params), misc NULL for the defaults.  A spatial transfer
 * function says where the point p shows its fields from; each one here is
 * described by the deformation D the object shows, and moves p to D^-1(p)
 * (object space).  Deformed parts may leave the unit domain, and so be
 * clipped: make room with vlBoundary.  Pure and thread-safe. */

typedef struct vlutaper {
    vlfloat bottom, top;          /* scale of the cross-section at y = 0 and 1 */
    vlfloat x, z;                 /* the axis: parallel to y through (x, ., z) */
} vlutaper;
/* D scales the cross-section at height y about the axis by
 * s(y) = bottom + (top - bottom) y; so p becomes axis + (p - axis) / s(p_y)
 * in x and z, y unchanged.  Where s <= 0 nothing shows (p is moved out of
 * every boundary).  NULL: bottom 1, top .5, axis (.5, .5) */
VL_API void vluTaper(vlvector p, void *misc);

typedef struct vlubend {
    vlfloat angle;                /* degrees turned from y = 0 to y = 1 */
    vlfloat x;                    /* the line bent: x = x, any y and z */
} vlubend;
/* D bends about an axis parallel to z: the line x = x from y = 0 to 1
 * becomes the circular arc of the same length that leaves (x, 0) upwards
 * and turns by angle degrees, towards +x for a positive angle; a point at
 * distance d = p_x - x from the line and height y goes to
 * (x + R - (R - d) cos phi, (R - d) sin phi), R = 1/k, phi = k y, k = angle
 * in radians; z unchanged.  Up to a full turn either way; points beyond
 * the centre of curvature are not reached.  An angle of 0 is the identity.
 * NULL: angle 45, x .5 */
VL_API void vluBend(vlvector p, void *misc);

typedef struct vlutwist {
    vlfloat angle;                /* degrees the cross-section at y = 1 turns */
    vlfloat x, z;                 /* the axis: parallel to y through (x, ., z) */
} vlutwist;
/* D turns the cross-section at height y by angle y degrees about the axis,
 * in vlRotate's sense about y (+z towards +x).  NULL: angle 90,
 * axis (.5, .5) */
VL_API void vluTwist(vlvector p, void *misc);

#ifdef __cplusplus
}
#endif

#endif /* VLU_H */
