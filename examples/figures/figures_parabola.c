/*
 * figures_parabola.c - the chapter's Figure 8.3: a parabolic object with a
 * stone-like texture, lit by a point light, on white.
 *
 * The geometry field F is 1 on the paraboloid y = 0.1 + 3.6 r^2 and grows
 * inwards; the lookup table maps F >= 1 to opacity 1 and specular 0.3, and
 * anything below to nothing (a lookup table's range [x1, x2) gives v1).
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static vlfloat myMap[] = {0., 0., 0., 1., 1., 0.3};

static void parabola(vlvector p, void *misc)
{
    double x = p[0] - .5, z = p[2] - .5;
    (void)misc;
    vlSet(VL_F, 1. + p[1] - 0.1 - 3.6 * (x * x + z * z));
}

/* a cheap, deterministic lattice noise: enough for a speckled stone */
static double lattice(int x, int y, int z)
{
    unsigned h = (unsigned)x * 73856093u ^ (unsigned)y * 19349663u ^ (unsigned)z * 83492791u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return (h & 0xffff) / 65535.0;
}

static double noise(double x, double y, double z)
{
    int ix = (int)floor(x), iy = (int)floor(y), iz = (int)floor(z);
    double fx = x - ix, fy = y - iy, fz = z - iz, v = 0;
    for (int c = 0; c < 8; c++) {
        double w = (c & 1 ? fx : 1 - fx) * (c & 2 ? fy : 1 - fy) * (c & 4 ? fz : 1 - fz);
        v += w * lattice(ix + (c & 1), iy + (c >> 1 & 1), iz + (c >> 2 & 1));
    }
    return v;
}

static void stone(vlvector p, void *misc)
{
    double g = 0.45 + 0.35 * noise(p[0] * 24, p[1] * 24, p[2] * 24) + 0.2 * noise(p[0] * 60, p[1] * 60, p[2] * 60);
    (void)misc;
    vlSet(VL_R, 0.85 * g);
    vlSet(VL_G, 0.75 * g);
    vlSet(VL_B, 0.65 * g);
}

int main(int argc, char **argv)
{
    char image[512];
    snprintf(image, sizeof image, "%s/figures_parabola.png", argc > 1 ? argv[1] : "out");

    vlInit();
    vlScene();
    vluCamera(175., 250., -350., 175., 140., 70.);
    vlImage(image, 1., 300, 300);
    vlBackground(WHITE);
    vlMapping(1, VL_LOOKUP, 2, 2, myMap);
    vlPointLight(-200., 380., -200., VL_NOATTENUATION, WHITE, 1.);
    vlAmbient(WHITE, 1.);
    vlObject();
    vlScale(350., 300., 300.);
    vlFunction(VL_F, &parabola, 0);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlMap(VL_KS, VL_F, 1, 2);
    vlFunction(VL_R | VL_G | VL_B, &stone, 0);
    vlSet(VL_KA, 0.3);
    vlSet(VL_KD, 0.6);
    vlSet(VL_N, 20.);
    vlEnd();
    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "figures_parabola: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
