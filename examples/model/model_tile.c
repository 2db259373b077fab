/*
 * model_tile.c - tiling, the chapter's Figure 8.7: a sphere whose colour
 * varies continuously over the object, with (left) its geometry tiled four
 * times along each axis, giving 64 spheres each with a colour of its own,
 * and (right) its colours tiled instead, the geometry left as it was.
 *
 * vlTile(fields, tx, ty, tz) replaces the fields named, as they are
 * defined so far, by their values at (frac(x tx), frac(y ty), frac(z tz)):
 * whatever came before the call repeats tx x ty x tz times.  Fields not
 * named keep their definition, and commands after the call are not tiled.
 *
 * Writes out/model_tile.png and the opacity voxelised into
 * out/model_tile.vlb (argv[1] names another folder).
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* colour from the position: red along x, green along y, blue along z */
static void rainbow(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_R, p[0]);
    vlSet(VL_G, p[1]);
    vlSet(VL_B, 1. - p[2]);
}

static vlfloat solid[] = {0., 1.};

static void sphere(vlfloat x0, vlint tiled)
{
    vlObject();
    vlScale(100., 100., 100.);
    vlTranslate(x0, 0., 0.);
    vlFunction(VL_F, vluSphere, NULL);
    vlFunction(VL_R | VL_G | VL_B, rainbow, NULL);
    vlTile(tiled, 4., 4., 4.);                /* (a) VL_F, (b) VL_R | VL_G | VL_B */
    vlEstimateNormal();                       /* from F as it stands here: tiled or not */
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_KA, 0.4);
    vlSet(VL_KD, 0.6);
    vlEnd();
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], volume[512];
    snprintf(image, sizeof image, "%s/model_tile.png", dir);
    snprintf(volume, sizeof volume, "%s/model_tile.vlb", dir);

    vlInit();
    vlScene();
    vluCamera(110., 100., -160., 110., 50., 50.);
    vlImage(image, 2., 400, 200);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 300., -300., VL_NOATTENUATION, WHITE, 1.);
    vlMapping(1, VL_LOOKUP, 1, 1, solid);

    /* the opacity of both objects: 64 small balls on the left, one on the right */
    vlvoxelize vox = {VL_O, {0., 0., 0.}, {220., 100., 100.}, 0., 1.,
                      {110, 50, 50}, VL_UINT8, VL_LITTLE, volume};
    vlVoxelize(&vox);

    sphere(0., VL_F);                         /* (a) the geometry tiled */
    sphere(120., VL_R | VL_G | VL_B);         /* (b) the colours tiled */

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "model_tile: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
