/*
 * parallel_render.c - one scene rendered by several processes: the parent
 * (this program as the user started it) and TASKS slaves that vlParallel
 * starts on HOST.  Every process runs this same program; the slaves render
 * the rows the parent hands them and write nothing, the parent writes the
 * image.  If the slaves cannot be started (ERR_PVM) the parent renders it
 * all: the picture is the same either way.
 *
 * usage: parallel_render [OUTDIR [TASKS [HOST]]]     (defaults: out 1 localhost)
 * also:  mpirun -np 3 parallel_render OUTDIR 0        (ranks 1, 2 are the slaves)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <vlib.h>
#include <vlu.h>

/* a soft ball: opacity and a reddish colour from the distance to the centre */
static void ball(vlvector p, void *misc)
{
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5, r = sqrt(x * x + y * y + z * z);
    (void)misc;
    vlSet(VL_F, .45 - r);
    vlSet(VL_O, r < .45 ? .6 : 0.);
    vlSet(VL_R, .9);
    vlSet(VL_G, .3 + p[1] * .5);
    vlSet(VL_B, .2);
}

static void up(vlvector n, vlvector p, void *misc)
{
    (void)p, (void)misc;
    n[0] = 0., n[1] = 1., n[2] = 0.;
}

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "out";
    int tasks = argc > 2 ? atoi(argv[2]) : 1;
    char *host = argc > 3 ? argv[3] : "localhost";
    char image[512];
    snprintf(image, sizeof image, "%s/parallel_render.png", out);

    vlInit();
    if (tasks > 0) {
        vlParallel(host, argv[0], argc - 1, argv + 1, 5, tasks);   /* nothing in a slave */
        vlenum e = vlError();   /* the flag is the latest command's: keep it */
        if (e != ERR_OK && vlIsParent())
            fprintf(stderr, "parallel_render: %s: rendering here alone\n", vlErrorString(e));
    }
    vlScene();
    vluCamera(50., 90., -160., 50., 35., 50.);
    vlImage(image, 320. / 240., 320, 240);   /* aspect w/h: square pixels */
    vlBackground(.1, .1, .15);
    vlAmbient(1., 1., 1., .25);
    vlPointLight(-60., 220., -40., VL_NOATTENUATION, 1., 1., 1., 1.);
    vlObject();                                   /* the ball, casting a shadow */
    vlScale(60., 60., 60.);
    vlTranslate(20., 25., 20.);
    vlFunction(VL_F | VL_O | VL_R | VL_G | VL_B, ball, NULL);
    vlEstimateNormal();
    vlSet(VL_KA, .4);
    vlSet(VL_KD, .8);
    vlSet(VL_KS, .4);
    vlSet(VL_N, 30.);
    vlEnd();
    vlToggle(VL_RECEIVESHADOWS, VL_TRUE);         /* objects opened from here on */
    vlObject();                                   /* the floor receiving it */
    vlScale(100., 4., 100.);
    vlSet(VL_O, 1.);
    vlSet(VL_R | VL_G | VL_B, .85);
    vlSet(VL_KA | VL_KD, .9);
    vlNormal(up, NULL);
    vlEnd();
    vlEnd();
    vlenum err = vlError();
    vlbool parent = vlIsParent();
    vlEnd();
    if (parent && err != ERR_OK)
        fprintf(stderr, "parallel_render: %s\n", vlErrorString(err));
    return parent && err != ERR_OK && err != ERR_PVM;
}
