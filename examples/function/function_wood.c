/*
 * function_wood.c - a solid texture, the chapter's Figure 8.9(a): a field
 * function computes a wood grain from the sampling point itself, so the
 * grain runs through the whole block, as the cut corner shows.
 *
 * The tree's axis runs along z through the block; the rings are the
 * distance from that axis, wobbled by turbulence (vluNoiseSum), and the
 * colour goes from light to dark wood and back once per ring.  The shape
 * is another field function: a distance field F of the block less a ball
 * at its front top corner, turned into opacity by a lookup table.  (vlu.h
 * has a wood ready-made: vluWood.)
 *
 * usage: function_wood [OUTDIR]   writes OUTDIR/function_wood.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* wood: 9 rings per unit from the axis (x, y) = (.3, .2), along z */
static void wood(vlvector p, void *misc)
{
    double x = p[0] - .3, y = p[1] - .2;
    double s = 9. * sqrt(x * x + y * y) + .9 * vluNoiseSum(3 * p[0], 3 * p[1], 3 * p[2], 3);
    double t = .5 - .5 * cos(2 * 3.14159265358979 * s);   /* 0 light .. 1 dark */
    (void)misc;
    vlSet(VL_R, .86 - .36 * t);
    vlSet(VL_G, .62 - .30 * t);
    vlSet(VL_B, .36 - .20 * t);
}

/* F > 0 inside the block (the unit domain) and outside a ball of radius
 * .45 about its front top right corner: the smaller of the two distances */
static void cut(vlvector p, void *misc)
{
    double x = p[0] - 1., y = p[1] - 1., z = p[2];
    double ball = sqrt(x * x + y * y + z * z) - .45;
    double box = fmin(fmin(fmin(p[0], 1 - p[0]), fmin(p[1], 1 - p[1])), fmin(p[2], 1 - p[2]));
    (void)misc;
    vlSet(VL_F, fmin(ball, box));
}

static vlfloat solid[] = {0., 1.};            /* opacity 1 where F >= 0 */

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/function_wood.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    vlScene();
    vluCamera(130., 130., -120., 50., 45., 50.);
    vlImage(image, 1., 240, 240);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-50., 300., -200., VL_NOATTENUATION, WHITE, 1.);

    vlObject();
    vlScale(100., 90., 100.);
    vlFunction(VL_F, cut, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlFunction(VL_R | VL_G | VL_B, wood, NULL);
    vlSet(VL_KA, .45);
    vlSet(VL_KD, .6);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "function_wood: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
