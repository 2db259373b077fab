/*
 * render_refract.c - refraction: a block and a ball of glass in front of
 * a chequered wall bend the rays that pass through them, so the squares
 * seen through each face of the block are shifted, and the ball, a lens,
 * shows them upside down.
 *
 * With VL_REFRACT on (off by default) the renderer reads the index of
 * refraction field VL_RFR of the object's samples; where a ray meets a
 * change of index it bends by Snell's law (0 counts as 1, empty space).
 * The block has RFR = 1.5, glass, over the whole object, a turned cube:
 * rays bend where they enter it and again where they leave.  The ball's
 * field function sets RFR = 1.5 inside a sphere only, so its rays bend
 * inside its box, where the index changes, about the ball's normal (from
 * its geometry field F by vlEstimateNormal).  The glass is almost clear:
 * a small opacity lets most of the light through.  Through the side faces
 * of the block the background shows: rays entering there leave steeply
 * and pass the wall by.
 *
 * usage: render_refract [OUTDIR]   writes OUTDIR/render_refract.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* glass inside the sphere of radius 1/2 about the centre of the box */
static void ball(vlvector p, void *misc)
{
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5, r = sqrt(x * x + y * y + z * z);
    (void)misc;
    vlSet(VL_F, .5 - r);
    vlSet(VL_RFR, r < .5 ? 1.5 : 0.);
    vlSet(VL_O, r < .5 ? .003 : 0.);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/render_refract.png", dir);

    vlInit();
    vlScene();
    vluCamera(100., 110., -190., 100., 80., 100.);
    vlImage(image, 300. / 225., 300, 225);
    vlBackground(.55, .65, .8);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 300., -200., VL_NOATTENUATION, WHITE, 1.);

    vlObject();                               /* the wall: a chequered slab */
    vlScale(300., 240., 10.);
    vlTranslate(-50., -40., 220.);
    vluchecker tiles = {{.95, .95, .9}, {.8, .15, .1}, 2.};
    vlSet(VL_O, 1.);
    vlFunction(VL_R | VL_G | VL_B, vluChecker, &tiles);   /* 2 x 2 x 2 cells */
    vlTile(VL_R | VL_G | VL_B, 8., 6.4, 1.);  /* repeated: 16 x 12.8 squares */
    vlSet(VL_KA, 1.);
    vlEnd();

    vlToggle(VL_REFRACT, VL_TRUE);            /* the block, opened next, refracts */
    vlObject();
    vlScale(90., 90., 90.);
    vlTranslate(-45., -45., -45.);            /* centred on the origin, */
    vlRotate(25., 35., 0.);                   /* turned, */
    vlTranslate(30., 80., 100.);              /* and put in front of the wall */
    vlSet(VL_O, .003);                        /* per unit of length: faint */
    vlSet(VL_RFR, 1.5);                       /* glass */
    vlSet(VL_R | VL_G | VL_B, 1.);
    vlSet(VL_KA, .5);
    vlEnd();

    vlObject();                               /* the ball, beside it */
    vlScale(100., 100., 100.);
    vlTranslate(130., 30., 50.);
    vlFunction(VL_F | VL_RFR | VL_O, ball, NULL);
    vlEstimateNormal();                       /* the normal rays bend about */
    vlSet(VL_R | VL_G | VL_B, 1.);
    vlSet(VL_KA, .5);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "render_refract: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
