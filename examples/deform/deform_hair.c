/*
 * deform_hair.c - a hair hypertexture, the chapter's Figure 8.14: a ball
 * grows hairs, decided by projecting each sample near the surface back
 * onto it (vlProject) and asking whether that surface point is a root.
 *
 * The ball is an implicit solid, F > 0 inside, with its surface declared
 * by vlSurface(VL_F, 0).  The field function makes the inside opaque;
 * outside, within the hairs' length, vlProject(p) moves p along the
 * reverse of the normal (estimated just before) to the surface and
 * returns VL_TRUE.  The roots are scattered over the surface, one in each
 * cell of a (latitude, longitude) grid, at a place jittered by a hash:
 * the sample is part of a hair when its projection lies close to its
 * cell's root, the closer the further out, so that the hairs taper.  The
 * fields are still set at the original sample: only the local copy of p
 * moved.
 *
 * usage: deform_hair [OUTDIR]   writes OUTDIR/deform_hair.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

#define PI 3.14159265358979
#define LENGTH .5                             /* hair length, in F (1 = the radius) */
#define CELLS 24                              /* root cells along a meridian */

/* a pseudo-random number in [0, 1) for the integers (i, j, k) */
static double hash(int i, int j, int k)
{
    unsigned h = (unsigned)i * 73856093u ^ (unsigned)j * 19349663u ^ (unsigned)k * 83492791u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return (h & 0xffffff) / 16777216.;
}

/* is the surface point q (object space) within w cells of its cell's root? */
static int is_hair(const vlvector q, double w)
{
    double x = q[0] - .5, y = q[1] - .5, z = q[2] - .5, r = sqrt(x * x + y * y + z * z);
    double lat = acos(y / r) / PI * CELLS;    /* 0 .. CELLS from pole to pole */
    int i = (int)lat;
    double ring = sin((i + .5) / CELLS * PI);    /* fewer cells near the poles */
    int n = (int)ceil(2 * CELLS * ring);
    double lon = (atan2(z, x) / (2 * PI) + .5) * n;
    int j = (int)lon % n;
    double du = lat - (i + .2 + .6 * hash(i, j, 1));   /* in cells */
    double dv = (lon - (j + .2 + .6 * hash(i, j, 2))) * ring * 2;
    if (dv > n * ring)
        dv -= 2 * n * ring;                   /* across longitude 0 */
    return du * du + dv * dv < w * w;
}

static void hair(vlvector p, void *misc)
{
    vlfloat f = vlField(VL_F);
    (void)misc;
    if (f > 0.) {                             /* the ball itself: skin */
        vlSet(VL_O, 1.);
        vlSet(VL_R, .55);
        vlSet(VL_G, .3);
        vlSet(VL_B, .2);
        return;
    }
    double t = -f / LENGTH;                   /* 0 at the root, 1 at the tip */
    if (t < 1 && vlProject(p) && is_hair(p, .4 * (1 - .8 * t))) {   /* p is now on the surface */
        vlSet(VL_O, .8);
        vlSet(VL_R, .45 + .5 * t);
        vlSet(VL_G, .25 + .45 * t);
        vlSet(VL_B, .1 + .15 * t);
    }
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/deform_hair.png", dir);

    vlInit();
    vlScene();
    vluCamera(50., 80., -120., 50., 50., 50.);
    vlImage(image, 1., 200, 200);
    vlBackground(.12, .15, .22);
    vlAmbient(WHITE, 1.);
    vlPointLight(-80., 250., -150., VL_NOATTENUATION, WHITE, 1.);
    vlStepSize(.8, 1.);                       /* thin hairs need fine steps */
    vlToggle(VL_FLIPNORMALS, VL_TRUE);        /* light the hairs from either side */

    vlObject();
    vlScale(100., 100., 100.);
    vlusphere ball = {{.5, .5, .5}, .3};      /* F = 1 - d / .3: the hairs reach d = .45 */
    vlFunction(VL_F, vluSphere, &ball);
    vlSurface(VL_F, 0.);                      /* where vlProject lands */
    vlEstimateNormal();                       /* vlProject goes against this normal */
    vlFunction(VL_O | VL_R | VL_G | VL_B, hair, NULL);
    vlSet(VL_KA, .5);
    vlSet(VL_KD, .6);
    vlSet(VL_KS, .3);
    vlSet(VL_N, 20.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "deform_hair: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
