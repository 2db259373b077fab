/*
 * sweep.h - making the resources the sweep and transfer-function ops read
 * (transfer functions, trajectories) and the geometry of trajectories and
 * texture projections.  The per-sample lookups themselves are declared in
 * eval.h (vlp_map_value, vlp_lathe_value, vlp_sweep_value,
 * vlp_texture_value); mapping.c and sweep.c hold the semantics.
 *
 * Everything here but the two constructors is thread-safe and allocates
 * nothing.
 */
#ifndef VLP_SWEEP_H
#define VLP_SWEEP_H

#include "model/scene.h"

/* A transfer function from user data: n records (x, v1..vk), n*(k+1)
 * values in any order, copied and sorted by x.  ERR_BADPARAMS for an
 * unknown type, k or n < 1, NULL data, two records with the same x or a
 * non-finite x; ERR_INSUFFICIENTMEMORY (nothing allocated). */
vlenum vlp_mapping_make(vlenum type, int k, int n, const double *data, vls_mapping **out);

/* A trajectory from user data (object space; layouts at the top of
 * sweep.c), copied, with its search tables built.  ERR_BADPARAMS for an
 * unknown type, NULL data, a non-finite value or a degenerate curve (a
 * line of length 0, a circle with a zero normal or a radius <= 0, a
 * B-spline count that is not an integer >= 4, a curve of length 0);
 * ERR_INSUFFICIENTMEMORY (nothing allocated). */
vlenum vlp_trajectory_make(vlenum type, const double *data, void (*scale)(vlfloat s[2], vlfloat t),
                           void (*up)(vlvector u, vlfloat t), vls_trajectory **out);

/* The point c of trajectory t at curve parameter tau in [0,1] and, when
 * tangent is not NULL, the unit tangent there (zero where the curve
 * stands still). */
void vlp_curve_point(const vls_trajectory *t, double tau, double c[3], double tangent[3]);

/* The ray along which vlp_texture_value of projection `type` reads texel
 * (u,v), (u,v) in [0,1]^2 (vlRenderTexture): origin on the intermediate
 * surface, dir a unit vector pointing inward.  Every point origin + s dir
 * reads (u,v) for s in [0, L), L being: VL_SPHERICAL sqrt(3)/2 (to the
 * centre), VL_CYLINDRICAL sqrt(2)/2 (to the axis), VL_BOX the distance
 * from origin to the centre, the planes 1 (to the opposite face).  An
 * unknown type gives origin and dir 0. */
void vlp_texture_ray(vlenum type, double u, double v, double origin[3], double dir[3]);

#endif
