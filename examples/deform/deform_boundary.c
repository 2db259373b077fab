/*
 * deform_boundary.c - spatial transfer functions and the object's
 * boundary, the chapter's Figure 8.13: a square bar twisted a quarter
 * turn by a spatial transfer function (vluTwist), (a) clipped where the
 * twist carries its edges out of the unit domain, (b) whole once
 * vlBoundary widens the sampled region, (c) cropped top and bottom by a
 * boundary smaller than the object.
 *
 * A spatial transfer function moves each sampling point p to the point
 * whose fields it shows: the fields are evaluated where it says and drawn
 * at p.  The renderer samples only the object's region, the unit domain,
 * so whatever the deformation pushes out of it is lost: the bar fills the
 * domain across, and half-way up, turned by 45 degrees, its edges stick
 * out.  vlBoundary(bx, by, bz) scales the region about the domain's
 * centre without scaling the object: > 1 makes room, < 1 crops.
 *
 * usage: deform_boundary [OUTDIR]   writes OUTDIR/deform_boundary.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static vlfloat solid[] = {0., 1.};            /* opacity 1 where F >= 0 */

/* the bar at x0, twisted, with the boundary (bx, by, bz) */
static void bar(vlfloat x0, vlfloat bx, vlfloat by, vlfloat bz)
{
    static vlubox shape = {{.5, .5, .5}, {.5, .5, .5}};   /* the whole domain */
    static vluchecker tiles = {{.95, .85, .3}, {.8, .2, .15}, 2.};
    static vlutwist twist = {90., .5, .5};    /* a quarter turn, bottom to top */
    vlObject();
    vlScale(60., 150., 60.);
    vlTranslate(x0, 0., 0.);
    vlFunction(VL_F, vluBox, &shape);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlFunction(VL_R | VL_G | VL_B, vluChecker, &tiles);
    vlTile(VL_R | VL_G | VL_B, 2., 5., 2.);  /* square cells: 4 x 10 x 4 */
    vlSet(VL_KA, .4);
    vlSet(VL_KD, .6);
    vlSTF(vluTwist, &twist);
    vlBoundary(bx, by, bz);
    vlEnd();
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/deform_boundary.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    vlScene();
    vluCamera(140., 230., -230., 140., 70., 30.);
    vlImage(image, 300. / 200., 300, 200);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 300., -300., VL_NOATTENUATION, WHITE, 1.);

    bar(0., 1., 1., 1.);                      /* (a) clipped by the unit domain */
    bar(110., 1.5, 1., 1.5);                  /* (b) room around it: all of it */
    bar(220., 1.5, .6, 1.5);                  /* (c) cropped to .6 of its height */

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "deform_boundary: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
