/*
 * test_render_refract.c - refraction where the index changes inside an
 * object's box: a glass sphere, and an air bubble in a glass slab (total
 * internal reflection), against an analytic Snell trace.
 *
 * The scenes, orthographic along +z (one ray per pixel, through its centre):
 *   - a sphere of radius R = 20 at the origin, clear (opacity 0),
 *     VL_REFRACT on, its normal vlEstimateNormal of F = R - distance from
 *     the centre:
 *       glass sphere: index N inside (RFR N), 1 outside (RFR 0), in a cube
 *       of side 2.5 R, so every crossing of the sphere lies inside the box;
 *       air bubble: index 1 inside, N outside, the glass filling a slab
 *       |x|, |y| < 3 R, |z| < 1.25 R; rays meeting the bubble more than
 *       asin(1/N) off its normal are totally reflected;
 *   - a screen behind it, z in [ZP, ZP + 1], opaque, unlit, whose colour
 *     encodes where a ray lands: R = (X + L) / 2L, G = (Y + L) / 2L, B = 1.
 * The image is a float .pfm, so each pixel gives back the landing point.
 *
 * The expected landing point is computed here: the pixel's ray meets the
 * sphere, bends by Snell's law (or is mirrored) at the exact points about
 * the radial normals, for the slab also at its faces (the front one at
 * normal incidence), and goes straight on to the screen's first sample
 * (ZP + half its step along the ray, as trace.c places samples).
 *
 * Compared: every pixel whose expected ray leaves within 60 degrees of
 * the axis (cos >= 1/2; beyond, a landing point moves without bound for a
 * tiny change of direction) and lands over 2 units inside the screen's
 * edges (for the slab: that leaves by its back face, without total
 * reflection there).  Tolerance TOL = 0.01 world units on the landing
 * point (the screen is 240 units wide, 30 to 100 units behind the
 * sphere).  What it allows for:
 *   - where a crossing is put: trace.c bisects the index between the two
 *     samples (step 1) that saw it change, VLR_LOCATE = 20 halvings, so
 *     the bend point is within 1e-6 units of the sphere;
 *   - the normal there: a central difference of F with vlNeighborhood
 *     0.05, tilted by O(h^2 / R^2); this is most of the error (measured
 *     about 2e-4 units for the glass sphere of N = 1.5, 5e-4 for 1.3 and
 *     4e-4 for the bubble; with the default offsets of 1 it grows as h^2,
 *     to 0.08 and 0.2 for the spheres);
 *   - the screen's colour is read at its first sample, which the expected
 *     point includes exactly.
 * A bend put anywhere else between two samples (half-way, say) moves the
 * entry point by up to half a step and tilts the normal by up to 1/40
 * radian: landing errors of units, rings in the picture.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"
#include "util/util.h"

#define R 20.0                    /* the sphere's radius */
#define BOX (1.25 * R)            /* half the side of its box */
#define ZP (3 * R)                /* the screen's front face */
#define L (6 * R)                 /* half the screen's width and height */
#define SCREEN_STEP 0.05
#define PX 96                     /* image width and height, pixels */
#define WIN (2.4 * R)             /* view window, world units */
#define TOL 0.01
#define DISC (RT_PI * (R * PX / WIN) * (R * PX / WIN))   /* pixels the sphere covers */

/* A scene: the sphere's index, or the bubble's glass, and the box. */
typedef struct scene {
    double n;
    int bubble;
    double hx, hy, hz;            /* half the box's sides */
} scene;

static void glass(vlvector p, void *misc)
{
    const scene *sc = misc;
    double x = (p[0] - .5) * 2 * sc->hx, y = (p[1] - .5) * 2 * sc->hy, z = (p[2] - .5) * 2 * sc->hz,
           r = sqrt(x * x + y * y + z * z);
    vlSet(VL_RFR, (r < R) != sc->bubble ? sc->n : 0);
    vlSet(VL_F, R - r);
}

static void screen(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, 1);
    vlSet(VL_R, p[0]);
    vlSet(VL_G, p[1]);
    vlSet(VL_B, 1);
}

/* Render the scene into file (float RGB, rows bottom to top). */
static void render(const char *file, scene *sc)
{
    vlcamera cam = {{0, 0, -100}, {0, 0, 0}, {0, 1, 0}, 1, {WIN, WIN}, VL_ORTHOGRAPHIC};
    vlInit();
    vlScene();
    vlCamera(&cam);
    vlImage((vlstring)file, 1, PX, PX);
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);
    vlNeighborhood(0.05, 0.05, 0.05);
    vlToggle(VL_REFRACT, VL_TRUE);
    vlObject();
    vlScale(2 * sc->hx, 2 * sc->hy, 2 * sc->hz);
    vlTranslate(-sc->hx, -sc->hy, -sc->hz);
    vlFunction(VL_RFR | VL_F, glass, sc);
    vlEstimateNormal();
    vlEnd();
    vlToggle(VL_REFRACT, VL_FALSE);
    vlStepSize(SCREEN_STEP, 1);
    vlObject();
    vlScale(2 * L, 2 * L, 1);
    vlTranslate(-L, -L, ZP);
    vlFunction(VL_O | VL_R | VL_G | VL_B, screen, NULL);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
}

/* Direction d (unit) refracted from index n1 into n2 across a surface of
 * unit normal m (either side); 0 for total internal reflection. */
static int snell(double d[3], const double m[3], double n1, double n2)
{
    double c = -vl_v3_dot(m, d), s = 1, eta = n1 / n2;
    if (c < 0) {
        c = -c;
        s = -1;
    }
    double k = 1 - eta * eta * (1 - c * c);
    if (k < 0)
        return 0;
    for (int i = 0; i < 3; i++)
        d[i] = eta * d[i] + (eta * c - sqrt(k)) * s * m[i];
    return 1;
}

/* Where the ray through (x, y) along +z first samples the screen; 0 when
 * it is not compared.  *tir: it was totally reflected by the sphere. */
static int landing(const scene *sc, double x, double y, double q[2], int *tir)
{
    double o[3] = {x, y, -sc->hz}, d[3] = {0, 0, 1}, h2 = x * x + y * y, m[3];
    double n_in = sc->bubble ? 1 : sc->n, n_out = sc->bubble ? sc->n : 1;
    *tir = 0;
    if (h2 < R * R) {
        o[2] = -sqrt(R * R - h2);                   /* where it meets the sphere */
        for (int i = 0; i < 3; i++)
            m[i] = o[i] / R;
        double c = vl_v3_dot(d, m);
        if (!snell(d, m, n_out, n_in)) {
            for (int i = 0; i < 3; i++)
                d[i] -= 2 * c * m[i];               /* mirrored, stays outside */
            *tir = 1;
        } else {
            double s = -2 * vl_v3_dot(o, d);        /* the chord */
            for (int i = 0; i < 3; i++)
                o[i] += s * d[i];
            for (int i = 0; i < 3; i++)
                m[i] = o[i] / R;
            assert_true(snell(d, m, n_in, n_out));  /* leaving a sphere: no TIR */
        }
    }
    if (sc->bubble) {                               /* out of the slab by its back face */
        static const double back[3] = {0, 0, 1};
        if (d[2] <= 0)
            return 0;
        double s = (sc->hz - o[2]) / d[2];
        for (int i = 0; i < 3; i++)
            o[i] += s * d[i];
        if (fabs(o[0]) > sc->hx - 1 || fabs(o[1]) > sc->hy - 1 || !snell(d, back, sc->n, 1))
            return 0;
    }
    if (d[2] < 0.5)
        return 0;
    double s = (ZP - o[2]) / d[2] + SCREEN_STEP / 2;
    q[0] = o[0] + s * d[0];
    q[1] = o[1] + s * d[1];
    return fabs(q[0]) < L - 2 && fabs(q[1]) < L - 2;
}

/* What a scene's image came to. */
typedef struct outcome {
    double worst;                 /* largest landing error of the compared rays */
    int in_sphere;                /* compared rays that meet the sphere */
    int tir;                      /* compared rays it reflects totally */
    int left_out;                 /* rays not compared */
    int over;                     /* compared rays off by TOL or more */
} outcome;

static outcome compare(scene *sc, const char *name)
{
    const char *f = vlt_path(name);
    render(f, sc);
    size_t len;
    char *b = vlt_read_file(f, &len);
    assert_non_null(b);
    int w, h, off = 0;
    double scale;
    assert_int_equal(sscanf(b, "PF %d %d %lf%n", &w, &h, &scale, &off), 3);
    assert_int_equal(w, PX);
    assert_int_equal(h, PX);
    assert_true(scale < 0);                         /* little-endian, as this host */
    const unsigned char *d = (const unsigned char *)b + off + 1;
    assert_int_equal((size_t)(d - (const unsigned char *)b) + (size_t)PX * PX * 12, len);
    outcome r = {0, 0, 0, 0, 0};
    for (int j = 0; j < PX; j++)
        for (int i = 0; i < PX; i++) {
            double x = (i + 0.5 - PX / 2.0) * WIN / PX, y = (PX / 2.0 - j - 0.5) * WIN / PX, q[2];
            int tir;
            if (!landing(sc, x, y, q, &tir)) {
                r.left_out++;
                continue;
            }
            float v[3];
            memcpy(v, d + ((size_t)(PX - 1 - j) * PX + (size_t)i) * 12, sizeof v);   /* rows bottom up */
            double e = fmax(fabs((v[0] * 2 - 1) * L - q[0]), fabs((v[1] * 2 - 1) * L - q[1]));
            if (v[2] != 1)
                e = INFINITY;                       /* the ray never reached the screen */
            r.over += e >= TOL;
            if (e > r.worst)
                r.worst = e;
            r.in_sphere += x * x + y * y < R * R;
            r.tir += tir;
        }
    free(b);
    print_message("%s: largest landing error %.4g units over %d rays meeting the sphere (%d of "
                  "them totally reflected); %d rays left out, %d compared rays off by %g or more\n",
                  name, r.worst, r.in_sphere, r.tir, r.left_out, r.over, TOL);
    return r;
}

static void sphere(double n)
{
    char name[64];
    scene sc = {n, 0, BOX, BOX, BOX};
    snprintf(name, sizeof name, "sphere-%g.pfm", n);
    outcome r = compare(&sc, name);
    assert_true(r.in_sphere > 0.8 * DISC);         /* most of the sphere is compared */
    assert_true(r.worst < TOL);
}

static void test_sphere_n15(void **state)
{
    (void)state;
    sphere(1.5);
}

static void test_sphere_n13(void **state)
{
    (void)state;
    sphere(1.3);
}

static void test_bubble_tir(void **state)
{
    (void)state;
    scene sc = {1.5, 1, 3 * R, 3 * R, BOX};
    outcome r = compare(&sc, "bubble.pfm");
    assert_true(r.in_sphere > 0.25 * DISC);        /* the rest leave too steeply */
    assert_true(r.tir > 100);                       /* the rim: h > 0.93 R */
    assert_true(r.worst < TOL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_n15),
        cmocka_unit_test(test_sphere_n13),
        cmocka_unit_test(test_bubble_tir),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
