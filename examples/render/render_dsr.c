/*
 * render_dsr.c - direct surface rendering against direct volume
 * rendering, the chapter's Figure 8.15: one object, a field made of three
 * overlapping blobs, drawn (left) by DSR as three nested iso-surfaces and
 * (right) by DVR as the volume itself.
 *
 * vlRenderType applies to the objects opened after it, so one scene can
 * hold both.  The two objects have the same program: F is the sum of
 * three Gaussian blobs, and a lookup table on F gives opacity and colour
 * (blue from F = .2, green from .4, red from .7).  With VL_DSR the
 * renderer finds where F crosses each vlSurface level (.25, .5, .8),
 * evaluates the object there and composites each surface with its
 * opacity: a see-through blue skin over a green one over a red core.  With
 * VL_DVR every sample counts, its opacity taken per unit of length; the
 * second argument of vlStepSize says over how long an opacity is meant
 * (here 20 units, so the volume stays translucent).
 *
 * usage: render_dsr [OUTDIR]   writes OUTDIR/render_dsr.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* three blobs: sum of exp(-d^2 / s^2) */
static void blobs(vlvector p, void *misc)
{
    static const double c[3][4] = {{.3, .38, .5, .17}, {.7, .4, .5, .16}, {.5, .7, .5, .15}};
    double f = 0;
    (void)misc;
    for (int i = 0; i < 3; i++) {
        double x = p[0] - c[i][0], y = p[1] - c[i][1], z = p[2] - c[i][2];
        f += exp(-(x * x + y * y + z * z) / (c[i][3] * c[i][3]));
    }
    vlSet(VL_F, f);
}

/* records (F, opacity, r, g, b): ranges [.2, .4) [.4, .7) [.7, inf) */
static vlfloat shells[] = {
    .2, .2, .3, .5, 1.,
    .4, .35, .3, .9, .3,
    .7, 1., .95, .2, .1,
};

/* one object of the scene, rendered as the current render type says */
static void object(vlfloat x0)
{
    vlObject();
    vlScale(110., 110., 110.);
    vlTranslate(x0, 0., 0.);
    vlFunction(VL_F, blobs, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlMap(VL_R, VL_F, 1, 2);
    vlMap(VL_G, VL_F, 1, 3);
    vlMap(VL_B, VL_F, 1, 4);
    vlSurface(VL_F, .25);                     /* the levels DSR draws */
    vlSurface(VL_F, .5);
    vlSurface(VL_F, .8);
    vlSet(VL_KA, .35);
    vlSet(VL_KD, .65);
    vlSet(VL_KS, .4);
    vlSet(VL_N, 30.);
    vlEnd();
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/render_dsr.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 4, 3, shells);
    vlScene();
    vluCamera(120., 75., -120., 120., 50., 55.);
    vlImage(image, 320. / 180., 320, 180);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 250., -200., VL_NOATTENUATION, WHITE, 1.);
    vlToggle(VL_FLIPNORMALS, VL_TRUE);        /* light the inner side of a skin too */

    vlRenderType(VL_DSR);
    object(0.);                               /* left: three iso-surfaces */
    vlRenderType(VL_DVR);
    vlStepSize(1., 20.);                      /* an opacity is meant over 20 units */
    object(130.);                             /* right: the volume */

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "render_dsr: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
