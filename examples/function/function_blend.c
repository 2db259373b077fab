/*
 * function_blend.c - a blend of two textures, the chapter's Figure 8.9(b):
 * inside one field function, a wood texture is applied to the colour
 * fields and read back with vlField, then a checker is applied and read
 * back, and the average of the two is written with vlSet.
 *
 * The commands a field function calls act at once on the current sample,
 * so vlField sees what the call before it set: here vluWood's colour,
 * then vluChecker's.  (Called from a field function, the vlu textures are
 * just functions of the point.)
 *
 * usage: function_blend [OUTDIR]   writes OUTDIR/function_blend.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static const int rgb[3] = {VL_R, VL_G, VL_B};

static void blend(vlvector p, void *misc)
{
    vlfloat wood[3], check[3];
    vluchecker tiles = {{1., 1., 1.}, {.1, .25, .2}, 4.};
    vluwood grain = {{.95, .7, .4}, {.45, .22, .08}, {.5, .5, .5}, 7., .5, 3., 3};
    (void)misc;
    vluWood(p, &grain);                       /* the first texture ... */
    for (int i = 0; i < 3; i++)
        wood[i] = vlField(rgb[i]);            /* ... read back */
    vluChecker(p, &tiles);                    /* the second ... */
    for (int i = 0; i < 3; i++)
        check[i] = vlField(rgb[i]);
    for (int i = 0; i < 3; i++)
        vlSet(rgb[i], .5 * (wood[i] + check[i]));   /* ... and their mean */
}

static vlfloat solid[] = {0., 1.};            /* opacity 1 where F >= 0 */

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/function_blend.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    vlScene();
    vluCamera(50., 90., -150., 50., 50., 50.);
    vlImage(image, 1., 240, 240);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-50., 300., -200., VL_NOATTENUATION, WHITE, 1.);

    vlObject();
    vlScale(100., 100., 100.);
    vlFunction(VL_F, vluSphere, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlFunction(VL_R | VL_G | VL_B, blend, NULL);
    vlSet(VL_KA, .4);
    vlSet(VL_KD, .6);
    vlSet(VL_KS, .3);
    vlSet(VL_N, 20.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "function_blend: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
