/*
 * texture.c - gradient noise (vluNoise, vluNoiseSum) and the solid
 * textures vluWood, vluMarble, vluChecker, vluTurbulence, which set VL_R,
 * VL_G and VL_B (the values are defined in vlu.h).
 *
 * The noise is Perlin's improved noise: a gradient from twelve cube-edge
 * directions at each integer lattice point, picked by hashing the point
 * through one permutation of 0..255, blended with the quintic fade
 * 6t^5 - 15t^4 + 10t^3.  The permutation is a fixed shuffle written out
 * below (any permutation would do; a fixed one makes every machine draw
 * the same textures).  Nothing is initialised at run time, so every
 * function is pure and safe on any number of threads.
 */
#include <math.h>

#include "vlu.h"

static const unsigned char perm[256] = {
    67,  156, 232, 0,   82,  52,  112, 14,  22,  66,  51,  23,  42,  119, 122, 126,
    19,  207, 37,  173, 148, 26,  33,  64,  74,  57,  191, 105, 199, 146, 71,  85,
    222, 240, 154, 39,  165, 129, 223, 217, 143, 136, 96,  29,  81,  172, 250, 170,
    53,  251, 123, 7,   54,  80,  56,  161, 77,  231, 83,  48,  186, 139, 4,   73,
    200, 195, 106, 242, 141, 175, 150, 214, 16,  167, 61,  157, 118, 98,  243, 138,
    174, 204, 130, 235, 44,  219, 50,  254, 36,  100, 2,   230, 32,  158, 25,  187,
    185, 116, 102, 38,  18,  114, 8,   201, 93,  30,  221, 88,  103, 234, 192, 60,
    59,  125, 62,  135, 107, 70,  133, 248, 121, 109, 24,  184, 31,  13,  68,  152,
    168, 72,  46,  211, 58,  1,   176, 212, 202, 162, 17,  237, 76,  166, 205, 117,
    206, 111, 110, 224, 213, 194, 220, 47,  233, 94,  63,  227, 21,  249, 179, 34,
    89,  203, 92,  159, 241, 178, 182, 149, 177, 28,  91,  55,  12,  147, 104, 27,
    188, 197, 11,  145, 245, 255, 253, 151, 215, 228, 244, 90,  15,  35,  181, 229,
    193, 49,  120, 247, 10,  137, 160, 69,  218, 155, 163, 225, 101, 97,  252, 113,
    45,  43,  209, 124, 127, 190, 198, 140, 171, 236, 210, 169, 142, 41,  131, 183,
    208, 132, 134, 128, 99,  20,  6,   3,   216, 144, 86,  9,   238, 196, 189, 239,
    78,  226, 87,  65,  79,  84,  5,   40,  153, 95,  108, 180, 75,  164, 115, 246,
};

static int hash(int i) { return perm[i & 255]; }

static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

static double lerp(double t, double a, double b) { return a + t * (b - a); }

/* The dot product of corner gradient h (one of twelve edge directions, four
 * repeated to make sixteen) with the offset (x, y, z) from that corner. */
static double grad(int h, double x, double y, double z)
{
    h &= 15;
    double u = h < 8 ? x : y;
    double v = h < 4 ? y : h == 12 || h == 14 ? x : z;
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

/* The lattice cell of a coordinate, modulo 256 (the noise repeats every 256
 * units; taking the remainder first keeps huge coordinates well defined). */
static int cell(double f)
{
    double m = fmod(f, 256.0);
    if (m < 0)
        m += 256;
    return (int)m & 255;
}

VL_API vlfloat vluNoise(vlfloat x, vlfloat y, vlfloat z)
{
    if (!isfinite(x) || !isfinite(y) || !isfinite(z))
        return 0;
    double fx = floor(x), fy = floor(y), fz = floor(z);
    int X = cell(fx), Y = cell(fy), Z = cell(fz);
    x -= fx;
    y -= fy;
    z -= fz;
    double u = fade(x), v = fade(y), w = fade(z);
    int A = hash(X) + Y, AA = hash(A) + Z, AB = hash(A + 1) + Z;
    int B = hash(X + 1) + Y, BA = hash(B) + Z, BB = hash(B + 1) + Z;
    double n = lerp(w,
                    lerp(v, lerp(u, grad(hash(AA), x, y, z), grad(hash(BA), x - 1, y, z)),
                         lerp(u, grad(hash(AB), x, y - 1, z), grad(hash(BB), x - 1, y - 1, z))),
                    lerp(v,
                         lerp(u, grad(hash(AA + 1), x, y, z - 1),
                              grad(hash(BA + 1), x - 1, y, z - 1)),
                         lerp(u, grad(hash(AB + 1), x, y - 1, z - 1),
                              grad(hash(BB + 1), x - 1, y - 1, z - 1))));
    /* the sum stays near [-1, 1] (|n| < .9966 over 2e7 random points) but
     * no tight bound is known to hold: the clamp keeps vlu.h's promise */
    return n < -1 ? -1 : n > 1 ? 1 : n;
}

VL_API vlfloat vluNoiseSum(vlfloat x, vlfloat y, vlfloat z, vlint octaves)
{
    double sum = 0, f = 1;
    for (int o = 0; o < octaves; o++, f *= 2)
        sum += fabs(vluNoise(f * x, f * y, f * z)) / f;
    return sum;
}

/* colour = a + t (b - a) on VL_R, VL_G, VL_B */
static void set_colour(const vlfloat a[3], const vlfloat b[3], double t)
{
    vlSet(VL_R, a[0] + t * (b[0] - a[0]));
    vlSet(VL_G, a[1] + t * (b[1] - a[1]));
    vlSet(VL_B, a[2] + t * (b[2] - a[2]));
}

/* the smooth ring profile of wood and marble: 0 at whole s, 1 halfway */
static double bands(double s) { return 0.5 * (1 - cos(2 * 3.14159265358979323846 * s)); }

VL_API void vluWood(vlvector p, void *misc)
{
    static const vluwood def = {{.85, .62, .37}, {.52, .32, .16}, {.5, .5, .5}, 10, .5, 4, 3};
    const vluwood *w = misc ? misc : &def;
    double dx = p[0] - w->centre[0], dy = p[1] - w->centre[1];
    double s = w->rings * sqrt(dx * dx + dy * dy) +
               w->turbulence * vluNoiseSum(w->frequency * p[0], w->frequency * p[1],
                                           w->frequency * p[2], w->octaves);
    set_colour(w->light, w->dark, bands(s));
}

VL_API void vluMarble(vlvector p, void *misc)
{
    static const vlumarble def = {{.93, .93, .9}, {.3, .3, .35}, 4, 2, 4, 5};
    const vlumarble *m = misc ? misc : &def;
    double s = m->stripes * p[0] +
               m->turbulence * vluNoiseSum(m->frequency * p[0], m->frequency * p[1],
                                           m->frequency * p[2], m->octaves);
    set_colour(m->light, m->dark, bands(s));
}

VL_API void vluChecker(vlvector p, void *misc)
{
    static const vluchecker def = {{1, 1, 1}, {0, 0, 0}, 8};
    const vluchecker *c = misc ? misc : &def;
    double n = floor(c->cells * p[0]) + floor(c->cells * p[1]) + floor(c->cells * p[2]);
    const vlfloat *col = fmod(fabs(n), 2.0) == 1 ? c->b : c->a;
    vlSet(VL_R, col[0]);
    vlSet(VL_G, col[1]);
    vlSet(VL_B, col[2]);
}

VL_API void vluTurbulence(vlvector p, void *misc)
{
    static const vluturbulence def = {{0, 0, 0}, {1, 1, 1}, 4, 4};
    const vluturbulence *t = misc ? misc : &def;
    double v = vluNoiseSum(t->frequency * p[0], t->frequency * p[1], t->frequency * p[2],
                           t->octaves);
    set_colour(t->low, t->high, v < 1 ? v : 1);
}
