/*
 * render_shadows.c - shadows: a ball and a ring standing on a chequered
 * floor, lit by a point light, cast shadows on the floor.
 *
 * Every object casts shadows (VL_CASTSHADOWS is on by default), but only
 * an object with VL_RECEIVESHADOWS on (off by default, since shadow rays
 * cost time) shows them: at each of its samples a shadow ray runs towards
 * each light, and the opacity it meets on the way dims that light.  Like
 * every toggle, VL_RECEIVESHADOWS is copied by the objects opened after
 * the vlToggle call, so here it is turned on just before the floor.
 *
 * usage: render_shadows [OUTDIR]   writes OUTDIR/render_shadows.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* opacity 1 inside a distance field (F >= 0), 0 outside */
static vlfloat solid[] = {0., 1.};

/* a solid shape of the distance field `shape`, one colour, a little shiny */
static void thing(void (*shape)(vlvector, void *), vlfloat r, vlfloat g, vlfloat b)
{
    vlFunction(VL_F, shape, NULL);
    vlEstimateNormal();                       /* N = -grad F: outwards */
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_R, r);
    vlSet(VL_G, g);
    vlSet(VL_B, b);
    vlSet(VL_KA, .25);
    vlSet(VL_KD, .75);
    vlSet(VL_KS, .4);
    vlSet(VL_N, 30.);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/render_shadows.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    vlScene();
    vluCamera(100., 140., -170., 100., 20., 100.);
    vlImage(image, 300. / 225., 300, 225);
    vlBackground(.15, .18, .25);
    vlAmbient(WHITE, .6);
    vlPointLight(280., 240., -20., VL_NOATTENUATION, WHITE, 1.);

    vlObject();                               /* a red ball, floating */
    vlScale(60., 60., 60.);
    vlTranslate(30., 50., 110.);
    thing(vluSphere, .9, .15, .1);
    vlEnd();

    vlObject();                               /* a gold ring, standing up */
    vlScale(80., 80., 80.);
    vlRotate(90., 0., 0.);                    /* its axis from y to z: y [-80, 0] */
    vlTranslate(105., 88., 20.);
    thing(vluTorus, .95, .7, .2);
    vlEnd();

    vlToggle(VL_RECEIVESHADOWS, VL_TRUE);     /* the floor, opened next, receives them */
    vlObject();
    vlScale(200., 8., 200.);
    vluchecker tiles = {{.9, .9, .85}, {.35, .4, .5}, 8.};
    vlFunction(VL_F, vluBox, NULL);           /* the box itself, for its normal */
    vlEstimateNormal();
    vlSet(VL_O, 1.);
    vlFunction(VL_R | VL_G | VL_B, vluChecker, &tiles);
    vlSet(VL_KA, .3);
    vlSet(VL_KD, .8);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "render_shadows: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
