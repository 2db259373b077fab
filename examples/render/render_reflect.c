/*
 * render_reflect.c - reflection: a mirror standing behind three coloured
 * objects shows their backs.
 *
 * An object with VL_REFLECTOBJECTS on (off by default) spawns a reflected
 * ray at each sample that has a specular coefficient ks > 0 and a normal;
 * that ray sees every object with VL_REFLECTINOBJECTS on (the default)
 * except the mirror itself, and ks times what it sees is added to the
 * sample's colour.  So the mirror here is a thin dark box with ks = 0.9;
 * it stays dark where its rays meet nothing, for it would reflect the
 * background only with VL_REFLECTBACKGROUND on.  vlRayDepth bounds how
 * many mirrors deep a ray may go (default 2).
 *
 * usage: render_reflect [OUTDIR]   writes OUTDIR/render_reflect.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static vlfloat solid[] = {0., 1.};            /* opacity 1 where F >= 0 */

/* a solid, shaded shape of the distance field `shape` in one colour */
static void thing(void (*shape)(vlvector, void *), vlfloat r, vlfloat g, vlfloat b)
{
    vlFunction(VL_F, shape, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_R, r);
    vlSet(VL_G, g);
    vlSet(VL_B, b);
    vlSet(VL_KA, .3);
    vlSet(VL_KD, .7);
}

/* a two-coloured field function: the half of the object facing +z blue */
static void back_half(vlvector p, void *misc)
{
    (void)misc;
    if (p[2] > .5) {
        vlSet(VL_R, .15);
        vlSet(VL_G, .35);
        vlSet(VL_B, .95);
    }
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/render_reflect.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    vlScene();
    vluCamera(60., 110., -200., 110., 50., 90.);
    vlImage(image, 300. / 225., 300, 225);
    vlBackground(.85, .88, .92);
    vlAmbient(WHITE, .8);
    vlPointLight(60., 250., -150., VL_NOATTENUATION, WHITE, 1.);

    vlObject();                               /* a ball, red in front, blue behind */
    vlScale(50., 50., 50.);
    vlTranslate(30., 10., 60.);
    thing(vluSphere, .9, .15, .1);
    vlFunction(VL_R | VL_G | VL_B, back_half, NULL);
    vlEnd();

    vlObject();                               /* a green cylinder */
    vlScale(40., 80., 40.);
    vlTranslate(100., 0., 80.);
    thing(vluCylinder, .2, .75, .25);
    vlEnd();

    vlObject();                               /* a yellow box, turned */
    vlScale(45., 45., 45.);
    vlRotate(0., 30., 0.);
    vlTranslate(160., 0., 50.);
    thing(vluBox, .95, .8, .2);
    vlEnd();

    vlToggle(VL_REFLECTOBJECTS, VL_TRUE);     /* the mirror, opened next, reflects */
    vlObject();
    vlScale(240., 130., 6.);
    vlTranslate(-10., -10., 150.);
    vlFunction(VL_F, vluBox, NULL);
    vlEstimateNormal();                       /* the reflection needs a normal */
    vlSet(VL_O, 1.);
    vlSet(VL_R | VL_G | VL_B, .2);
    vlSet(VL_KA, .5);
    vlSet(VL_KD, .2);
    vlSet(VL_KS, .9);                         /* how much it reflects */
    vlSet(VL_N, 50.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "render_reflect: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
