/*
 * model_transfer.c - transfer functions, as in the chapter's Figure 8.5:
 * a sphere made from a spherical distance field, a corner cut away to
 * show what is inside, coloured (left) by a lookup table and (right) by a
 * linear ramp through the same four colours.
 *
 * The distance field F is 1 at the centre and 0 on the surface.  A lookup
 * table (VL_LOOKUP) cuts F into ranges [x_i, x_i+1), each one colour: the
 * shells come out in flat bands.  A ramp (VL_RAMP) interpolates between
 * the same knots: the colour changes smoothly from the surface inwards.
 *
 * Writes out/model_transfer.png and the colours voxelised into
 * out/model_transfer.vlb (argv[1] names another folder).
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* records (F, r, g, b): red at the surface, then yellow, green, blue */
static vlfloat colours[] = {
    0.00, 1., 0., 0.,
    0.25, 1., 1., 0.,
    0.50, 0., 1., 0.,
    0.75, 0., 0., 1.,
};

/* opacity: solid inside the sphere (F >= 0), nothing outside */
static vlfloat solid[] = {0., 1.};

/* remove the octant facing the camera: front, top, and the side misc
 * points to (1 right, 0 left) */
static void cut_away(vlvector p, void *misc)
{
    int right = *(const int *)misc;
    if ((right ? p[0] > .5 : p[0] < .5) && p[1] > .5 && p[2] < .5)
        vlSet(VL_O, 0.);
}

/* one sphere of diameter 100 at x = x0, coloured through mapping `map` */
static void sphere(vlfloat x0, vlint map, int *side)
{
    vlObject();
    vlScale(100., 100., 100.);
    vlTranslate(x0, 0., 0.);
    vlFunction(VL_F, vluSphere, NULL);        /* F = 1 - distance / radius */
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 3, 1);                  /* opacity from F */
    vlFunction(VL_O, cut_away, side);
    vlMap(VL_R, VL_F, map, 1);                /* component j = 1, 2, 3 of the mapping */
    vlMap(VL_G, VL_F, map, 2);
    vlMap(VL_B, VL_F, map, 3);
    vlSet(VL_KA, 0.4);
    vlSet(VL_KD, 0.6);
    vlEnd();
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], volume[512];
    snprintf(image, sizeof image, "%s/model_transfer.png", dir);
    snprintf(volume, sizeof volume, "%s/model_transfer.vlb", dir);

    vlInit();
    vlScene();
    vluCamera(110., 100., -160., 110., 50., 50.);
    vlImage(image, 2., 400, 200);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 300., -300., VL_NOATTENUATION, WHITE, 1.);
    vlMapping(1, VL_LOOKUP, 3, 4, colours);   /* n = 4 records of k = 3 values */
    vlMapping(2, VL_RAMP, 3, 4, colours);
    vlMapping(3, VL_LOOKUP, 1, 1, solid);

    /* the colours of both spheres on a 88 x 40 x 40 grid, 0..1 as 0..255 */
    vlvoxelize vox = {VL_R | VL_G | VL_B, {0., 0., 0.}, {220., 100., 100.}, 0., 1.,
                      {88, 40, 40}, VL_UINT8, VL_LITTLE, volume};
    vlVoxelize(&vox);

    static int right = 1, left = 0;           /* cut the side facing the camera */
    sphere(0., 1, &right);                    /* left: lookup table */
    sphere(120., 2, &left);                   /* right: linear ramp */

    vlEnd();                                  /* the scene: render and voxelise */
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "model_transfer: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
