/*
 * mpi_scene.c - the program the mpi tests run as parent and slaves: a lit
 * scene with shadows rendered (super-sampled) into DIR/image.ppm, a
 * voxelisation into DIR/vox.vlb and a vlRenderTexture map of an unseen
 * object into DIR/tex.pgm, shared with TASKS slaves started by vlParallel
 * (0: none; under mpirun the ranks are the slaves).  The parent writes the
 * error codes into DIR/result.txt; a slave that computes texels of the map
 * leaves DIR/tex-PID.
 *
 * usage: mpi_scene DIR TASKS MODE
 *   MODE normal   the scene
 *        missing  vlParallel of a program that does not exist
 *        nohost   vlParallel on a host that does not exist
 *        die      a slave dies in its first field function
 *        idle     a slave dies before the scene, holding no work
 *        badvox   the voxelisation goes to a folder that does not exist
 *        nice     vlParallel with nice 7; each slave writes DIR/nice-PID
 */
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include <vlib.h>
#include <vlu.h>

static const char *mode, *dir;
static atomic_int texels;             /* this slave computed texels */

static void ball(vlvector p, void *misc)
{
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5;
    (void)misc;
    if (!strcmp(mode, "die") && !vlIsParent())
        _exit(3);
    vlSet(VL_O, x * x + y * y + z * z < .2 ? .4 : 0.);
    vlSet(VL_F, .45 - sqrt(x * x + y * y + z * z));
    vlSet(VL_R, p[0]);
}

/* the object seen only by its texture map: a ball, less its top */
static void lens(vlvector p, void *misc)
{
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5;
    (void)misc;
    if (!vlIsParent() && !atomic_exchange(&texels, 1)) {
        char path[512];
        snprintf(path, sizeof path, "%s/tex-%d", dir, (int)getpid());
        FILE *f = fopen(path, "w");
        if (f)
            fclose(f);
    }
    vlSet(VL_O, x * x + y * y + z * z < .16 && p[1] < .8 ? 1 : 0);
}

static void up(vlvector n, vlvector p, void *misc)
{
    (void)p, (void)misc;
    n[0] = 0, n[1] = 1, n[2] = 0;
}

int main(int argc, char **argv)
{
    char path[512], tex[512];
    dir = argv[1];
    int tasks = atoi(argv[2]);
    mode = argv[3];
    (void)argc;

    vlInit();
    vlenum par = ERR_OK;
    if (tasks > 0) {
        const char *prog = !strcmp(mode, "missing") ? "/nonexistent/mpi_scene" : argv[0];
        const char *host = !strcmp(mode, "nohost") ? "no-such-host.invalid" : "localhost";
        vlParallel((vlstring)host, (vlstring)prog, 3, argv + 1, !strcmp(mode, "nice") ? 7 : 0, tasks);
        par = vlError();
    }
    if (!vlIsParent() && !strcmp(mode, "idle"))
        _exit(3);
    if (!vlIsParent() && !strcmp(mode, "nice")) {
        snprintf(path, sizeof path, "%s/nice-%d", dir, (int)getpid());
        FILE *f = fopen(path, "w");
        if (f) {
            fprintf(f, "%d\n", getpriority(PRIO_PROCESS, 0));
            fclose(f);
        }
    }
    vlScene();
    snprintf(path, sizeof path, "%s/image.ppm", dir);
    vluCamera(50., 80., -150., 50., 30., 50.);
    vlImage(path, 1., 64, 48);
    vlSuperSample(2);
    vlPointLight(-50., 200., -50., VL_NOATTENUATION, 1., 1., 1., 1.);
    vlAmbient(1., 1., 1., .3);
    vlToggle(VL_RECEIVESHADOWS, VL_TRUE);
    vlvoxelize vz = {VL_O | VL_F, {0, 0, 0}, {100, 100, 100}, -1, 1, {12, 10, 9}, VL_FLOAT, VL_LITTLE, NULL};
    snprintf(path, sizeof path, "%s/%svox.vlb", dir, !strcmp(mode, "badvox") ? "missing/" : "");
    vz.filename = path;
    vlVoxelize(&vz);
    vlObject();                                  /* the ball */
    vlScale(60., 60., 60.);
    vlTranslate(20., 30., 20.);
    vlFunction(VL_O | VL_F | VL_R, ball, NULL);
    vlEstimateNormal();
    vlSet(VL_G | VL_B | VL_KA | VL_KD, .8);
    vlEnd();
    vlObject();                                  /* the floor it shadows */
    vlScale(100., 4., 100.);
    vlSet(VL_O, 1.);
    vlSet(VL_R | VL_G | VL_B | VL_KA | VL_KD, .9);
    vlNormal(up, NULL);
    vlEnd();
    vlToggle(VL_VISIBLE | VL_CASTSHADOWS, VL_FALSE);
    vlObject();                                  /* away from the rest, unseen */
    vlScale(50., 50., 50.);
    vlTranslate(200., 0., 0.);
    vlFunction(VL_O, lens, NULL);
    snprintf(tex, sizeof tex, "%s/tex.pgm", dir);
    vlRenderTexture(VL_SPHERICAL, tex, VL_16BIT, 48, 36);
    vlEnd();
    vlEnd();
    vlenum end = vlError();
    vlbool parent = vlIsParent();
    vlEnd();
    if (parent) {
        snprintf(path, sizeof path, "%s/result.txt", dir);
        FILE *f = fopen(path, "w");
        if (f) {
            fprintf(f, "parallel=%s end=%s\n", vlErrorString(par), vlErrorString(end));
            fclose(f);
        }
    }
    return 0;
}
