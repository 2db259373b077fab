/*
 * render_visible.c - the chapter's Figure 8.17: a mirror ball resting on a
 * polished floor, amid coloured columns just out of the camera's view.
 * (a) everything visible: ball and floor both reflect the columns (and
 * each other); (b) VL_VISIBLE off for the floor and the columns: only the
 * ball is seen, but the floor and the columns still show in it.
 *
 * VL_REFLECTOBJECTS makes an object reflect the others (samples with
 * ks > 0 and a normal spawn reflected rays); VL_REFLECTINOBJECTS (on by
 * default) lets an object be seen in those reflections, and VL_VISIBLE
 * (on by default) lets primary rays, the camera's, see it.  Toggles are
 * copied by each object as it is opened, so turning VL_VISIBLE off after
 * the ball hides whatever comes next from the camera alone.
 *
 * usage: render_visible [OUTDIR]
 * writes OUTDIR/render_visible_a.png and OUTDIR/render_visible_b.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static vlfloat solid[] = {0., 1.};            /* opacity 1 where F >= 0 */

/* a shape of distance field `shape`: colour (r, g, b), ks for shine */
static void thing(void (*shape)(vlvector, void *), void *misc, vlfloat r, vlfloat g, vlfloat b,
                  vlfloat ks)
{
    vlFunction(VL_F, shape, misc);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_R, r);
    vlSet(VL_G, g);
    vlSet(VL_B, b);
    vlSet(VL_KA, .3);
    vlSet(VL_KD, .6);
    vlSet(VL_KS, ks);
    vlSet(VL_N, 40.);
}

/* a column of colour c standing on the floor at (x, z) */
static void column(vlfloat x, vlfloat z, vlfloat r, vlfloat g, vlfloat b)
{
    vlObject();
    vlScale(60., 160., 60.);
    vlTranslate(x - 30., 0., z - 30.);
    thing(vluCylinder, NULL, r, g, b, .1);
    vlEnd();
}

static void scene(const char *image, vlbool visible)
{
    vlScene();
    vluCamera(0., 60., -150., 0., 30., 0.);
    vlImage((vlstring)image, 1., 240, 240);
    vlBackground(.05, .05, .08);
    vlAmbient(WHITE, .8);
    vlPointLight(-100., 300., -200., VL_NOATTENUATION, WHITE, 1.);
    vlRayDepth(2);                            /* a reflection of a reflection, at most */
    vlToggle(VL_REFLECTOBJECTS, VL_TRUE);     /* every object from here on reflects */

    vlObject();                               /* the ball, resting on the floor */
    vlScale(60., 60., 60.);
    vlTranslate(-30., 0., -30.);
    thing(vluSphere, NULL, .25, .25, .3, .8);
    vlEnd();

    vlToggle(VL_VISIBLE, visible);            /* (b): the rest only in reflections */

    vlObject();                               /* the floor, a thin polished slab */
    vlScale(400., 4., 400.);
    vlTranslate(-200., -4., -200.);
    vluchecker tiles = {{.85, .85, .85}, {.25, .25, .3}, 2.};   /* 2 x 2 squares */
    thing(vluBox, NULL, 1., 1., 1., .4);
    vlFunction(VL_R | VL_G | VL_B, vluChecker, &tiles);
    vlTile(VL_R | VL_G | VL_B, 8., 1., 8.);   /* repeated: 16 x 16 */
    vlEnd();

    column(-110., 20., .9, .2, .15);          /* beside and behind the camera */
    column(110., 20., .2, .7, .2);
    column(-90., -180., .2, .35, .9);
    column(90., -180., .95, .8, .2);
    column(0., -220., .8, .3, .8);
    vlEnd();
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char a[512], b[512];
    snprintf(a, sizeof a, "%s/render_visible_a.png", dir);
    snprintf(b, sizeof b, "%s/render_visible_b.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    scene(a, VL_TRUE);
    vlenum err = vlError();
    scene(b, VL_FALSE);
    if (err == ERR_OK)
        err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "render_visible: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
