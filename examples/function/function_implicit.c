/*
 * function_implicit.c - an implicit surface, the chapter's Figure 8.9(d):
 * a field function gives F = r(theta, phi) - |p - c|, a radius that
 * depends on the direction (in spherical coordinates about the centre c),
 * and the surface F = 0 is rendered by direct surface rendering.
 *
 * vlRenderType(VL_DSR) makes the renderer look for the crossings of each
 * vlSurface level along the rays (refined between samples) instead of
 * compositing the volume; the surface point is then evaluated, shaded
 * and composited with its opacity, here 1.  The colour follows the
 * radius: the bumps are yellow, the hollows red.
 *
 * usage: function_implicit [OUTDIR]   writes OUTDIR/function_implicit.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* r(theta, phi) = .3 + .1 sin(6 theta) cos(5 phi): theta from the y axis */
static void bumpy(vlvector p, void *misc)
{
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5, d = sqrt(x * x + y * y + z * z);
    double theta = d > 0 ? acos(y / d) : 0, phi = atan2(z, x);
    double bump = sin(6 * theta) * cos(5 * phi);   /* -1 .. 1 */
    (void)misc;
    vlSet(VL_F, .3 + .1 * bump - d);
    vlSet(VL_R, 1.);
    vlSet(VL_G, .45 + .4 * bump);
    vlSet(VL_B, .15);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/function_implicit.png", dir);

    vlInit();
    vlScene();
    vluCamera(50., 95., -65., 50., 50., 50.);
    vlImage(image, 1., 240, 240);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-80., 250., -150., VL_NOATTENUATION, WHITE, 1.);
    vlRenderType(VL_DSR);                     /* objects opened from here on */

    vlObject();
    vlScale(100., 100., 100.);
    vlFunction(VL_F | VL_R | VL_G | VL_B, bumpy, NULL);
    vlSurface(VL_F, 0.);                      /* the surface F = 0 */
    vlEstimateNormal();
    vlSet(VL_O, 1.);
    vlSet(VL_KA, .3);
    vlSet(VL_KD, .7);
    vlSet(VL_KS, .5);
    vlSet(VL_N, 30.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "function_implicit: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
