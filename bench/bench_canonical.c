/*
 * bench_canonical.c - the canonical benchmark scene (bench/SCENE.md, the
 * same as the peers render) through vlib's public API: the MRI
 * brainsmall, orthographic, ramp transfer function, headlight,
 * Blinn-Phong, one voxel per sample; DVR or MIP.
 *
 * usage: bench_canonical VLB SIZE dvr|mip FRAMES WARMUP OUT.ppm
 * Prints one line `SAMPLES key=vlib_<mode>_<size> ms=t1,t2,...` (the
 * timed region is the scene's vlEnd: render and image write), the same
 * region's processor time (all threads, user and system) as
 * `CPU key=vlib_<mode>_<size> ms=...` (less disturbed than wall time on a
 * shared machine), `PREP key=vlib_prep_<mode> ms=...` (the object's
 * vlEnd: preprocessing that does not depend on the view, outside the
 * timed region) and `MEM key=vlib_<mode>_<size> maxrss_kib=N` (the
 * process's peak resident memory).  VL_THREADS picks the thread count.
 * VL_BENCH_THREADS="2,1" (a list) instead takes turns frame by frame: each
 * count renders WARMUP + FRAMES frames, the first count's keys as above,
 * the others' ending in _t<count>.  Frames side by side see the same
 * machine, so a ratio of two counts' medians does not move with the load
 * of the minute the way two runs one after the other do.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include <vlib.h>

#define MAX_COUNTS 8

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* SCENE.md: eye direction E from 30 deg azimuth and 15 deg elevation,
 * mirrored in z for vlib's left-handed world (S E). */
static void scene_eye(double se[3])
{
    const double d2r = 3.14159265358979323846 / 180.0;
    double az = 30.0 * d2r, el = 15.0 * d2r;
    se[0] = -cos(el) * cos(az);
    se[1] = -sin(el);
    se[2] = cos(el) * sin(az);
}

/* Processor time of the process so far, user and system, all threads. */
static double cpu_ms(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
           (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
}

static double last_prep;   /* the latest object close, view-independent work */
static double last_cpu;    /* the latest scene close, processor time */

static double frame(int mip, const char *out, int size, const double d[3])
{
    double se[3], w = sqrt(128. * 128. + 128. * 128. + 84. * 84.);
    scene_eye(se);
    vlcamera cam = {{0}, {0}, {0, -1, 0}, 0., {w, w}, VL_ORTHOGRAPHIC};
    for (int a = 0; a < 3; a++) {
        double centre = a == 2 ? 42. : 64.;
        cam.lookat[a] = centre + 109.78 * se[a];
        cam.vrp[a] = cam.lookat[a] + w * se[a];
    }
    vlScene();
    vlCamera(&cam);
    vlImage((vlstring)out, 1.0, size, size);
    vlStepSize(1., 1.);
    vlAmbient(1., 1., 1., 1.);
    vlToggle(VL_CASTSHADOWS | VL_REFLECTOBJECTS | VL_REFRACT | VL_RECEIVESHADOWS, VL_FALSE);
    if (mip) {
        vlRenderType(VL_MIP);
    } else {
        vlToggle(VL_FLIPNORMALS, VL_TRUE);
        vlDirectionalLight(-se[0], -se[1], -se[2], 1., 1., 1., 1.);
    }
    vlObject();
    vlScale(d[0], d[1], d[2]);
    vlFlipPlane(VL_FALSE, VL_FALSE, VL_TRUE);
    vlTranslate(0., 0., d[2]);
    vlDataset(VL_F, 1, VL_FALSE);
    if (mip) {
        vlMap(VL_O | VL_R | VL_G | VL_B, VL_F, 2, 1);
        vlSet(VL_KA, 1.);
    } else {
        vlEstimateNormal();
        vlMap(VL_O, VL_F, 1, 1);
        vlSet(VL_R | VL_G | VL_B, 1.);
        vlSet(VL_KA, .2);
        vlSet(VL_KD, .7);
        vlSet(VL_KS, .3);
        vlSet(VL_N, 10.);
    }
    double t0 = now_ms();
    vlEnd();
    last_prep = now_ms() - t0;
    double c0 = cpu_ms();
    t0 = now_ms();
    vlEnd();
    double t = now_ms() - t0;
    last_cpu = cpu_ms() - c0;
    if (vlError() != ERR_OK) {
        fprintf(stderr, "bench_canonical: %s\n", vlErrorString(vlError()));
        exit(1);
    }
    return t;
}

int main(int argc, char **argv)
{
    if (argc != 7) {
        fprintf(stderr, "usage: bench_canonical VLB SIZE dvr|mip FRAMES WARMUP OUT.ppm\n");
        return 2;
    }
    int size = atoi(argv[2]), mip = !strcmp(argv[3], "mip");
    int frames = atoi(argv[4]), warm = atoi(argv[5]);
    static vlfloat ramp[] = {0., 0., 25., 0., 90., 1., 1000., 1.};
    static vlfloat mipmap[] = {0., 0., 255., 1., 1000., 1.};
    vlvector D, V;

    vlInit();
    const char *sl = getenv("VL_BENCH_SLAVES");
    int slaves = sl ? atoi(sl) : 0;
    char tag[32] = "";
    if (slaves > 0) {
        vlParallel("localhost", argv[0], argc - 1, argv + 1, 0, slaves);
        if (vlError() != ERR_OK) {
            fprintf(stderr, "bench_canonical: vlParallel: %s\n", vlErrorString(vlError()));
            return 1;
        }
        snprintf(tag, sizeof tag, "_mpi%d", slaves + 1);
    }
    int parent = vlIsParent();
    vlLoad(1, argv[1]);
    if (vlError() != ERR_OK) {
        fprintf(stderr, "bench_canonical: cannot load %s: %s\n", argv[1], vlErrorString(vlError()));
        return 1;
    }
    vlDatasetDim(1, D, V);
    double d[3] = {D[0] * V[0], D[1] * V[1], D[2] * V[2]};
    vlMapping(1, VL_RAMP, 1, 4, ramp);
    vlMapping(2, VL_RAMP, 1, 3, mipmap);
    /* the thread counts that take turns (none: VL_THREADS as it is) */
    char counts[MAX_COUNTS][8];
    int nc = 0;
    const char *list = getenv("VL_BENCH_THREADS");
    for (const char *c = list; c && *c && nc < MAX_COUNTS; c += strcspn(c, ","), c += *c == ',')
        snprintf(counts[nc++], sizeof counts[0], "%.*s", (int)strcspn(c, ","), c);
    int turns = nc > 0 ? nc : 1;
    if (parent)
        printf("# vlib %s %d%s: eye (S E) for vlib's left-handed world; %d warm-up + %d frames%s%s\n",
               argv[3], size, tag, warm, frames, nc ? ", taking turns on threads " : "",
               nc ? list : "");
    size_t n = (size_t)(frames > 0 ? frames : 1) * (size_t)turns;
    double *prep = malloc(sizeof *prep * n * 3), *cpu = prep + n, *ms = cpu + n;
    for (int i = 0; i < (warm + frames) * turns; i++) {
        if (nc)
            setenv("VL_THREADS", counts[i % nc], 1);
        double t = frame(mip, argv[6], size, d);
        if (i < warm * turns)
            continue;
        int j = i - warm * turns, k = (j % turns) * frames + j / turns;   /* count-major */
        ms[k] = t;
        prep[k] = last_prep;
        cpu[k] = last_cpu;
    }
    for (int c = 0; parent && c < turns; c++) {   /* slaves render the same frames and print nothing */
        char key[64];
        snprintf(key, sizeof key, "%s%s%s", tag, c ? "_t" : "", c ? counts[c] : "");
        const double *rows[3] = {ms + c * frames, cpu + c * frames, prep + c * frames};
        const char *what[3] = {"SAMPLES", "CPU", "PREP"};
        for (int r = 0; r < 3; r++) {
            if (r < 2)
                printf("%s key=vlib_%s_%d%s ms=", what[r], argv[3], size, key);
            else
                printf("%s key=vlib_prep_%s%s ms=", what[r], argv[3], key);
            for (int i = 0; i < frames; i++)
                printf("%s%.3f", i ? "," : "", rows[r][i]);
            printf("\n");
        }
    }
    if (parent) {
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        printf("MEM key=vlib_%s_%d%s maxrss_kib=%ld\n", argv[3], size, tag, ru.ru_maxrss);
    }
    free(prep);
    vlEnd();
    return 0;
}
