/*
 * fig83_scene.h - the Figure 8.3 scene (examples/figures/figures_parabola.c)
 * as both of its benchmarks compute it: bench_fig83.c through vlib's API,
 * bench_fig83_plain.c as a plain C loop.  The field functions are here
 * once, as pure functions of the object-space point, so the two run the
 * very same code per sample.
 *
 * The scene: vluCamera(175, 250, -350, 175, 140, 70) (perspective, up
 * (0,1,0), 45 degree vertical field of view), a 512 x 512 image with 2 x 2
 * rays per pixel, white background, a white point light at (-200, 380,
 * -200) without attenuation, white ambient light of intensity 1; one
 * object scaled to 350 x 300 x 300 whose program is: F = parabola,
 * vlEstimateNormal, O and KS = lookup table {F < 0: 0, 0; [0,1): 0, 0;
 * F >= 1: 1, 0.3} of F, R G B = stone, KA 0.3, KD 0.6, N 20; unit steps.
 */
#ifndef FIG83_SCENE_H
#define FIG83_SCENE_H

#include <math.h>

#define FIG83_SIZE 512
#define FIG83_SS 2

static const double fig83_eye[3] = {175., 250., -350.}, fig83_at[3] = {175., 140., 70.};
static const double fig83_box[3] = {350., 300., 300.};
static const double fig83_light[3] = {-200., 380., -200.};

/* The geometry field: 1 on the paraboloid y = 0.1 + 3.6 r^2, growing inwards. */
static inline double fig83_parabola(const double p[3])
{
    double x = p[0] - .5, z = p[2] - .5;
    return 1. + p[1] - 0.1 - 3.6 * (x * x + z * z);
}

/* A cheap, deterministic lattice noise: enough for a speckled stone. */
static inline double fig83_lattice(int x, int y, int z)
{
    unsigned h = (unsigned)x * 73856093u ^ (unsigned)y * 19349663u ^ (unsigned)z * 83492791u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return (h & 0xffff) / 65535.0;
}

static inline double fig83_noise(double x, double y, double z)
{
    int ix = (int)floor(x), iy = (int)floor(y), iz = (int)floor(z);
    double fx = x - ix, fy = y - iy, fz = z - iz, v = 0;
    for (int c = 0; c < 8; c++) {
        double w = (c & 1 ? fx : 1 - fx) * (c & 2 ? fy : 1 - fy) * (c & 4 ? fz : 1 - fz);
        v += w * fig83_lattice(ix + (c & 1), iy + (c >> 1 & 1), iz + (c >> 2 & 1));
    }
    return v;
}

/* The colour field. */
static inline void fig83_stone(const double p[3], double rgb[3])
{
    double g = 0.45 + 0.35 * fig83_noise(p[0] * 24, p[1] * 24, p[2] * 24) +
               0.2 * fig83_noise(p[0] * 60, p[1] * 60, p[2] * 60);
    rgb[0] = 0.85 * g;
    rgb[1] = 0.75 * g;
    rgb[2] = 0.65 * g;
}

#endif
