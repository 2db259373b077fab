/*
 * bench_fig83.c - the chapter's Figure 8.3 (examples/figures/figures_parabola.c)
 * at 512 x 512 with vlSuperSample(2), through vlib's public API: two field
 * functions, vlEstimateNormal by central differences, a lookup table, a
 * point light.  bench_fig83_plain.c computes the same image without vlib;
 * the two share the field functions (fig83_scene.h).
 *
 * usage: bench_fig83 FRAMES WARMUP OUT.ppm [SIZE]   (SIZE 512; smaller to profile)
 * Prints `SAMPLES key=vlib_fig83 ms=...` (the scene's vlEnd: render and
 * image write) and `CPU key=vlib_fig83 ms=...` (its processor time, all
 * threads).  VL_THREADS picks the thread count.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include <vlib.h>
#include <vlu.h>

#include "fig83_scene.h"

static int size;   /* image side: FIG83_SIZE, or smaller for a profile */

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static double cpu_ms(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
           (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
}

static void parabola(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, fig83_parabola(p));
}

static void stone(vlvector p, void *misc)
{
    double rgb[3];
    (void)misc;
    fig83_stone(p, rgb);
    vlSet(VL_R, rgb[0]);
    vlSet(VL_G, rgb[1]);
    vlSet(VL_B, rgb[2]);
}

static vlfloat lookup[] = {0., 0., 0., 1., 1., 0.3};

/* One frame: the scene, rendered at its vlEnd; wall and processor ms. */
static void frame(const char *out, double *wall, double *cpu)
{
    vlScene();
    vluCamera(fig83_eye[0], fig83_eye[1], fig83_eye[2], fig83_at[0], fig83_at[1], fig83_at[2]);
    vlImage((vlstring)out, 1., size, size);
    vlSuperSample(FIG83_SS);
    vlBackground(WHITE);
    vlMapping(1, VL_LOOKUP, 2, 2, lookup);
    vlPointLight(fig83_light[0], fig83_light[1], fig83_light[2], VL_NOATTENUATION, WHITE, 1.);
    vlAmbient(WHITE, 1.);
    vlObject();
    vlScale(fig83_box[0], fig83_box[1], fig83_box[2]);
    vlFunction(VL_F, &parabola, 0);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlMap(VL_KS, VL_F, 1, 2);
    vlFunction(VL_R | VL_G | VL_B, &stone, 0);
    vlSet(VL_KA, 0.3);
    vlSet(VL_KD, 0.6);
    vlSet(VL_N, 20.);
    vlEnd();
    double c0 = cpu_ms(), t0 = now_ms();
    vlEnd();
    *wall = now_ms() - t0;
    *cpu = cpu_ms() - c0;
    if (vlError() != ERR_OK) {
        fprintf(stderr, "bench_fig83: %s\n", vlErrorString(vlError()));
        exit(1);
    }
}

int main(int argc, char **argv)
{
    if (argc != 4 && argc != 5) {
        fprintf(stderr, "usage: bench_fig83 FRAMES WARMUP OUT.ppm [SIZE]\n");
        return 2;
    }
    int frames = atoi(argv[1]), warm = atoi(argv[2]);
    size = argc == 5 ? atoi(argv[4]) : FIG83_SIZE;
    double *ms = malloc(sizeof *ms * 2 * (size_t)(frames > 0 ? frames : 1)), w, c;
    vlInit();
    for (int i = 0; i < warm; i++)
        frame(argv[3], &w, &c);
    for (int i = 0; i < frames; i++)
        frame(argv[3], &ms[i], &ms[frames + i]);
    vlEnd();
    printf("# vlib Figure 8.3, %d x %d, %d x %d rays per pixel\nSAMPLES key=vlib_fig83 ms=", size,
           size, FIG83_SS, FIG83_SS);
    for (int i = 0; i < frames; i++)
        printf("%s%.3f", i ? "," : "", ms[i]);
    printf("\nCPU key=vlib_fig83 ms=");
    for (int i = 0; i < frames; i++)
        printf("%s%.3f", i ? "," : "", ms[frames + i]);
    printf("\n");
    free(ms);
    return 0;
}
