/*
 * rtest.h - what the render tests share: reading the PPM/PGM files the
 * renderer writes, writing small VLB volumes by hand, and cameras.  Every
 * expected value in these tests is computed from the scene's definition,
 * never from an image the renderer made.
 */
#ifndef VL_RTEST_H
#define VL_RTEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vlu.h"

#define RT_PI 3.14159265358979323846

typedef struct rt_img {
    int w, h, c;                 /* c: 1 (P5) or 3 (P6) */
    unsigned char *px;
} rt_img;

/* Read an 8-bit binary PGM or PPM; 0 on failure. */
static inline int rt_read(const char *path, rt_img *im)
{
    size_t n;
    char *b = vlt_read_file(path, &n);
    int w, h, max, off = 0;
    char kind;
    *im = (rt_img){0, 0, 0, NULL};
    if (!b)
        return 0;
    if (sscanf(b, "P%c %d %d %d%n", &kind, &w, &h, &max, &off) != 4 || max != 255 ||
        (kind != '5' && kind != '6')) {
        free(b);
        return 0;
    }
    off++;   /* the single whitespace after maxval */
    im->w = w;
    im->h = h;
    im->c = kind == '5' ? 1 : 3;
    size_t size = (size_t)w * (size_t)h * (size_t)im->c;
    if ((size_t)off + size != n) {
        free(b);
        return 0;
    }
    im->px = malloc(size);
    memcpy(im->px, b + off, size);
    free(b);
    return 1;
}

static inline const unsigned char *rt_at(const rt_img *im, int x, int y)
{
    return im->px + ((size_t)y * (size_t)im->w + (size_t)x) * (size_t)im->c;
}

static inline void rt_free(rt_img *im)
{
    free(im->px);
    im->px = NULL;
}

/* Read path into im, failing the test when it cannot. */
#define RT_READ(path, im) assert_true(rt_read((path), (im)))

/* 8-bit value of a colour in [0, 1], as the renderer quantises. */
static inline int rt_q(double v) { return (int)floor(fmin(fmax(v, 0), 1) * 255 + 0.5); }

/* Write an X x Y x Z uint8 VLB volume (unit cells, range 0..255 -> 0..1). */
static inline int rt_write_vlb(const char *path, int X, int Y, int Z, const unsigned char *v)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fprintf(f, "VLIB.1\n%d %d %d\n1\nuint8\nlittle\n1 1 1\n0 255\n0 1\n", X, Y, Z);
    size_t n = (size_t)X * (size_t)Y * (size_t)Z;
    int ok = fwrite(v, 1, n, f) == n;
    return fclose(f) == 0 && ok;
}

/* An orthographic camera looking along unit (dx,dy,dz) at (lx,ly,lz), up
 * (0,1,0), the window `height` world units tall. */
static inline void rt_ortho(double lx, double ly, double lz, double dx, double dy, double dz,
                            double height)
{
    vlcamera c = {{lx - 50 * dx, ly - 50 * dy, lz - 50 * dz}, {lx, ly, lz}, {0, 1, 0}, 1,
                  {height, height}, VL_ORTHOGRAPHIC};
    vlCamera(&c);
}

/* A deterministic byte sequence (LCG). */
static inline unsigned char rt_rand(unsigned *state)
{
    *state = *state * 1103515245u + 12345u;
    return (unsigned char)(*state >> 16);
}

#endif
