/*
 * bench_fig83_plain.c - the Figure 8.3 image of bench_fig83.c computed by
 * a plain C loop: no vlib, the same field functions (fig83_scene.h), and
 * the arithmetic vlib's renderer and evaluator do for this scene, step by
 * step, so that the image is the same (compare.py: identical but for
 * rounding) and the time ratio is the price of the API.
 *
 *   camera   API.md semantics 8 as render/camera.c: perspective, distance
 *            1, the window 2 tan 22.5 deg square, rays from the eye through
 *            (x + (i + 1/2)/2, y + (j + 1/2)/2), i, j < 2
 *   rays     clipped to the object's box as render/clip.c (slabs in world
 *            and in object space), samples at t0 + (k + 1/2), unit steps
 *   sample   F = parabola at the object-space point; O = lookup(F); where
 *            O > 0: the normal by central differences of F one world unit
 *            either side (0 outside the object), KS = lookup(F), the stone
 *            colour, KA 0.3, KD 0.6, N 20
 *   shading  ambient + the point light, Blinn-Phong (render/shade.c)
 *   pixel    front-to-back compositing stops at 1 - 1/512; the four rays
 *            over the white background averaged, rounded to 8 bits
 *
 * usage: bench_fig83_plain FRAMES WARMUP OUT.ppm [SIZE]
 * Prints `SAMPLES key=plain_fig83 ms=...` and `CPU key=plain_fig83 ms=...`
 * (one thread: compare with bench_fig83 at VL_THREADS=1).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "fig83_scene.h"

static int size;   /* image side: FIG83_SIZE, or smaller for a profile */

#define OPAQUE (1.0f - 1.0f / 512.0f)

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

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static double normalize(double a[3])
{
    double l = sqrt(dot(a, a));
    if (l > 0)
        for (int i = 0; i < 3; i++)
            a[i] *= 1.0 / l;
    return l;
}

static float clamp01(double v) { return v > 0 ? (v < 1 ? (float)v : 1.0f) : 0.0f; }

/* The camera: eye, window centre, right and up, window side. */
static double eye[3], centre[3], right[3], up[3], win;
static double inv[3];                /* the object's inverse matrix: a scale */

static void camera(void)
{
    double d[3], vuv[3] = {0, 1, 0};
    for (int i = 0; i < 3; i++)
        d[i] = fig83_at[i] - fig83_eye[i];
    normalize(d);
    double k = dot(vuv, d);
    for (int i = 0; i < 3; i++)
        up[i] = vuv[i] + d[i] * -k;
    normalize(up);
    right[0] = up[1] * d[2] - up[2] * d[1];
    right[1] = up[2] * d[0] - up[0] * d[2];
    right[2] = up[0] * d[1] - up[1] * d[0];
    for (int i = 0; i < 3; i++) {
        eye[i] = fig83_eye[i];
        centre[i] = fig83_eye[i] + d[i] * 1.0;
        inv[i] = 1.0 / fig83_box[i];
    }
    win = 2 * tan(22.5 * 3.14159265358979323846 / 180.0);
}

/* The part [t0, t1] of the ray o + t d inside [lo, hi]; 0 when it misses. */
static int slab(const double o[3], const double d[3], const double lo[3], const double hi[3],
                double *t0, double *t1)
{
    double a = *t0, b = *t1;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k])
                return 0;
            continue;
        }
        double r = 1 / d[k], ta = (lo[k] - o[k]) * r, tb = (hi[k] - o[k]) * r;
        if (ta > tb) {
            double t = ta;
            ta = tb;
            tb = t;
        }
        a = ta > a ? ta : a;
        b = tb < b ? tb : b;
    }
    if (!(a < b))
        return 0;
    *t0 = a;
    *t1 = b;
    return 1;
}

/* F at world point x: 0 outside the object (an empty sample). */
static double field_f(const double x[3], double p[3])
{
    const double eps = 1e-9;
    for (int i = 0; i < 3; i++) {
        p[i] = inv[i] * x[i];
        if (!(p[i] >= -eps && p[i] <= 1 + eps))
            return 0;
    }
    return fig83_parabola(p);
}

/* The premultiplied colour and opacity of one ray. */
static void trace(double px, double py, float rgb[3], float *alpha)
{
    const double zero[3] = {0, 0, 0}, one[3] = {1, 1, 1};
    double a = (px / size - 0.5) * win, b = (py / size - 0.5) * win, d[3], oo[3], od[3];
    for (int i = 0; i < 3; i++)
        d[i] = centre[i] + right[i] * a - up[i] * b - eye[i];
    normalize(d);
    double t0 = 0, t1 = INFINITY;
    rgb[0] = rgb[1] = rgb[2] = 0;
    *alpha = 0;
    if (!slab(eye, d, zero, fig83_box, &t0, &t1))
        return;
    for (int i = 0; i < 3; i++) {
        oo[i] = inv[i] * eye[i];
        od[i] = inv[i] * d[i];
    }
    t0 = 0, t1 = INFINITY;
    if (!slab(oo, od, zero, one, &t0, &t1))
        return;
    for (long k = 0;; k++) {
        double t = t0 + ((double)k + 0.5) * 1.0, x[3], p[3];
        if (!(t < t1))
            return;
        for (int i = 0; i < 3; i++)
            x[i] = eye[i] + d[i] * t;
        double f = field_f(x, p);
        if (!(f >= 1))
            continue;   /* the lookup table gives opacity 0 below 1 */
        /* the normal: central differences of F, one world unit apart */
        double n[3], c[3], q[3], L[3], H[3];
        for (int ax = 0; ax < 3; ax++) {
            double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
            xp[ax] += 1;
            xm[ax] -= 1;
            n[ax] = -(field_f(xp, q) - field_f(xm, q)) / 2;
        }
        fig83_stone(p, c);
        double ks = 0.3, len = normalize(n);
        double out[3] = {0.3 * c[0], 0.3 * c[1], 0.3 * c[2]};
        if (len > 0 && isfinite(len)) {
            for (int i = 0; i < 3; i++)
                L[i] = fig83_light[i] - x[i];
            if (normalize(L) > 0) {
                for (int i = 0; i < 3; i++)
                    H[i] = L[i] - d[i];
                normalize(H);
                double nl = dot(n, L), nh = dot(n, H);
                double diff = nl > 0 ? 0.6 * nl : 0, spec = ks * pow(nh > 0 ? nh : 0, 20);
                for (int i = 0; i < 3; i++)
                    out[i] += diff * c[i] + spec;
            }
        }
        /* opacity 1: this sample is the ray's colour */
        float k1 = 1.0f;
        for (int i = 0; i < 3; i++)
            rgb[i] += k1 * clamp01(out[i]);
        *alpha += k1;
        if (*alpha >= OPAQUE)
            return;
    }
}

static unsigned char quantise(double v)
{
    return (unsigned char)(v > 0 ? (v < 1 ? v * 255 + 0.5 : 255) : 0);
}

static void render(const char *out, unsigned char *px)
{
    for (int y = 0; y < size; y++)
        for (int x = 0; x < size; x++) {
            double acc[3] = {0, 0, 0};
            for (int sy = 0; sy < FIG83_SS; sy++)
                for (int sx = 0; sx < FIG83_SS; sx++) {
                    float rgb[3], a;
                    trace(x + (sx + 0.5) / FIG83_SS, y + (sy + 0.5) / FIG83_SS, rgb, &a);
                    for (int k = 0; k < 3; k++)
                        acc[k] += rgb[k] + (1 - a) * 1.0f;
                }
            unsigned char *p = px + 3 * ((size_t)y * size + (size_t)x);
            for (int k = 0; k < 3; k++)
                p[k] = quantise(acc[k] / (FIG83_SS * FIG83_SS));
        }
    FILE *f = fopen(out, "wb");
    if (!f || fprintf(f, "P6\n%d %d\n255\n", size, size) < 0 ||
        fwrite(px, 3, (size_t)size * size, f) != (size_t)size * size) {
        fprintf(stderr, "bench_fig83_plain: cannot write %s\n", out);
        exit(1);
    }
    fclose(f);
}

int main(int argc, char **argv)
{
    if (argc != 4 && argc != 5) {
        fprintf(stderr, "usage: bench_fig83_plain FRAMES WARMUP OUT.ppm [SIZE]\n");
        return 2;
    }
    int frames = atoi(argv[1]), warm = atoi(argv[2]);
    size = argc == 5 ? atoi(argv[4]) : FIG83_SIZE;
    double *ms = malloc(sizeof *ms * 2 * (size_t)(frames > 0 ? frames : 1));
    unsigned char *px = malloc(3 * (size_t)size * size);
    camera();
    for (int i = 0; i < warm; i++)
        render(argv[3], px);
    for (int i = 0; i < frames; i++) {
        double c0 = cpu_ms(), t0 = now_ms();
        render(argv[3], px);
        ms[i] = now_ms() - t0;
        ms[frames + i] = cpu_ms() - c0;
    }
    printf("# plain C Figure 8.3, %d x %d, %d x %d rays per pixel, one thread\nSAMPLES key=plain_fig83 ms=",
           size, size, FIG83_SS, FIG83_SS);
    for (int i = 0; i < frames; i++)
        printf("%s%.3f", i ? "," : "", ms[i]);
    printf("\nCPU key=plain_fig83 ms=");
    for (int i = 0; i < frames; i++)
        printf("%s%.3f", i ? "," : "", ms[frames + i]);
    printf("\n");
    free(ms);
    free(px);
    return 0;
}
