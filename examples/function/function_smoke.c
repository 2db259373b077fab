/*
 * function_smoke.c - a hypertexture, the chapter's Figure 8.9(c): a column
 * of smoke whose opacity is a cylindrical distance field with turbulence
 * added to it.
 *
 * The field function reads the cylinder's distance field F (vluCylinder,
 * set just before it), adds turbulence (vluNoiseSum) that grows with the
 * height, so the column frays as it rises, and turns the sum into a soft
 * opacity.  Being an amorphous volume, it is drawn by direct volume
 * rendering with little opacity per unit length and lit without normals:
 * the ambient term alone (a zero normal gets only that).
 *
 * usage: function_smoke [OUTDIR]   writes OUTDIR/function_smoke.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static void smoke(vlvector p, void *misc)
{
    double f = vlField(VL_F);                 /* 1 on the axis, 0 on the surface */
    double t = vluNoiseSum(5 * p[0], 4 * p[1], 5 * p[2], 5);
    double d = f + (.4 + 2.2 * p[1]) * (t - .35);   /* more turbulence higher up */
    (void)misc;
    vlSet(VL_O, d > 0 ? .03 * (d < 1 ? d : 1) : 0.);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/function_smoke.png", dir);

    vlInit();
    vlScene();
    vluCamera(50., 60., -175., 50., 58., 50.);
    vlImage(image, 1., 240, 240);
    vlBackground(.08, .1, .18);
    vlAmbient(WHITE, 1.);

    vlObject();
    vlScale(120., 160., 120.);
    vlTranslate(-10., -20., -10.);
    vlucylinder column = {{.5, .5, .5}, .12, .5};  /* thinner than the domain */
    vlFunction(VL_F, vluCylinder, &column);
    vlFunction(VL_O, smoke, NULL);
    vlSet(VL_R | VL_G | VL_B, .9);
    vlSet(VL_KA, 1.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "function_smoke: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
