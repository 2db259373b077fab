/*
 * graph_blobby.c - a scene graph with a constructive operator, the
 * chapter's Figure 8.11: five balls declared as children of one object,
 * whose field function blends them into a single blobby shape.
 *
 * An object opened inside another is its child: it is not rendered by
 * itself, and its parent's callbacks read it through vlChildCount,
 * vlChildHit (is the sample inside child i's box?) and vlChildField
 * (child i's field there).  Here each child's F is a ball's distance
 * field, 1 at its centre and 0 at the edge of its box's sphere; the
 * operator sums a smooth bump of each, (1 - (1 - F)^2)^2, so nearby balls
 * melt together, and blends the children's colours by the same weights.
 * The parent's box is made to bound its children, so nothing is cut off.
 *
 * usage: graph_blobby [OUTDIR]   writes OUTDIR/graph_blobby.png
 */
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

static const int rgb[3] = {VL_R, VL_G, VL_B};

static void blobby(vlvector p, void *misc)
{
    vlfloat sum = 0., colour[3] = {0., 0., 0.};
    (void)p, (void)misc;
    for (vlint i = 0; i < vlChildCount(); i++) {
        if (!vlChildHit(i))
            continue;
        vlfloat f = vlChildField(VL_F, i);
        if (f <= 0.)
            continue;
        vlfloat q = 1. - f, g = (1. - q * q) * (1. - q * q);   /* 1 at the centre, 0 at the edge */
        sum += g;
        for (int c = 0; c < 3; c++)
            colour[c] += g * vlChildField(rgb[c], i);
    }
    vlSet(VL_F, sum);
    for (int c = 0; c < 3; c++)
        vlSet(rgb[c], sum > 0. ? colour[c] / sum : 0.);
}

/* a child: a ball of influence radius r at (x, y, z), one colour */
static void ball(vlfloat x, vlfloat y, vlfloat z, vlfloat r, vlfloat red, vlfloat green, vlfloat blue)
{
    vlObject();
    vlScale(2 * r, 2 * r, 2 * r);
    vlTranslate(x - r, y - r, z - r);
    vlFunction(VL_F, vluSphere, NULL);
    vlSet(VL_R, red);
    vlSet(VL_G, green);
    vlSet(VL_B, blue);
    vlEnd();
}

/* opacity 1 where the blend reaches .3: the blobby surface */
static vlfloat level[] = {.3, 1.};

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512];
    snprintf(image, sizeof image, "%s/graph_blobby.png", dir);

    vlInit();
    vlMapping(1, VL_LOOKUP, 1, 1, level);
    vlScene();
    vluCamera(0., 60., -230., 0., 5., 0.);
    vlImage(image, 1., 240, 240);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-100., 250., -200., VL_NOATTENUATION, WHITE, 1.);

    vlObject();                               /* the parent */
    ball(-55., -10., 0., 45., .9, .2, .15);   /* its children, 0 .. 4 */
    ball(-10., 20., 10., 40., .95, .8, .15);
    ball(30., -15., -5., 42., .2, .7, .3);
    ball(60., 30., 15., 35., .2, .4, .9);
    ball(5., -45., 0., 30., .7, .3, .8);
    vlFunction(VL_F | VL_R | VL_G | VL_B, blobby, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_KA, .35);
    vlSet(VL_KD, .65);
    vlSet(VL_KS, .4);
    vlSet(VL_N, 30.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "graph_blobby: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
