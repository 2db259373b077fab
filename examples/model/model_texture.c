/*
 * model_texture.c - a procedural texture, the chapter's Figure 8.8: a field
 * function computes the colour from the sampling point itself.
 *
 * The function receives p, the point in object space (the unit cube), and
 * sets fields there with vlSet: blue on the left half, none on the right,
 * and red growing from bottom to top.  Green is never set, so it stays 0.
 * The object is a ball (a distance field turned into opacity by a lookup
 * table), so the texture shows on a sphere.
 *
 * Writes out/model_texture.png and the colours voxelised into
 * out/model_texture.vlb (argv[1] names another folder).
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* Figure 8.8 */
static void f(vlvector p, void *misc)
{
    (void)misc;
    if (p[0] < 0.5)
        vlSet(VL_B, 1.);
    else
        vlSet(VL_B, 0.);

    vlSet(VL_R, p[1]);
}

/* opacity 1 where the distance field is >= 0 (inside the ball) */
static vlfloat solid[] = {0., 1.};

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], volume[512];
    snprintf(image, sizeof image, "%s/model_texture.png", dir);
    snprintf(volume, sizeof volume, "%s/model_texture.vlb", dir);

    vlInit();
    vlScene();
    vluCamera(50., 50., -200., 50., 50., 50.);
    vlImage(image, 1., 256, 256);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 200., -200., VL_NOATTENUATION, WHITE, 1.);
    vlMapping(1, VL_LOOKUP, 1, 1, solid);

    /* R, G and B as three channels of one 48^3 float dataset */
    vlvoxelize vox = {VL_R | VL_G | VL_B, {0., 0., 0.}, {100., 100., 100.}, 0., 1.,
                      {48, 48, 48}, VL_FLOAT, VL_LITTLE, volume};
    vlVoxelize(&vox);

    vlObject();
    vlScale(100., 100., 100.);
    vlFunction(VL_F, vluSphere, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlFunction(VL_R | VL_B, f, NULL);         /* f may set R and B, nothing else */
    vlSet(VL_KA, 0.4);
    vlSet(VL_KD, 0.6);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "model_texture: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
