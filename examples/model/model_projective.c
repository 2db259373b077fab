/*
 * model_projective.c - several projective textures on one object, the
 * chapter's Figure 8.6: a head defined by a CT-like dataset, showing skin
 * on its lower half and skull on its upper half, the skin coloured by a
 * texture projected from a sphere round the object, the bone by a wood
 * texture projected from the object's front face.
 *
 * The head is made here, 96^3 voxels of CT numbers (air -1000, soft
 * tissue -100, bone 700: a skull with eye sockets, a nose on the skin)
 * and so are the two textures, as PPM images; vlLoad gives a 3-channel
 * image three ids, one a channel.  The geometry field F is the dataset,
 * raw; the field function `opacity` (the chapter's, unchanged) makes bone
 * opaque everywhere and soft tissue only below the middle, and `colours`
 * picks a texture sample by sample: vlTexture(fields, surface, id, ...)
 * projects image id onto the fields from an intermediate surface
 * (VL_SPHERICAL, VL_PLANEZ1 = the front face, ...).
 *
 * usage: model_projective [OUTDIR]
 * writes OUTDIR/model_projective_{head.vlb,skin.ppm,wood.ppm} and
 * OUTDIR/model_projective.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

#define N 96                                  /* the head's voxels per axis */
#define T 128                                 /* the textures' size */

/* smooth step from 0 (x <= a) to 1 (x >= b) */
static double step(double a, double b, double x)
{
    double t = (x - a) / (b - a);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return t * t * (3 - 2 * t);
}

/* CT number of the head at (x, y, z) in the unit domain, face towards -z */
static double head(double x, double y, double z)
{
    x -= .5, y -= .5, z -= .5;
    double r = sqrt(x * x / (.36 * .36) + y * y / (.44 * .44) + z * z / (.4 * .4));
    double nose = sqrt(x * x / .003 + (y + .06) * (y + .06) / .012 + (z + .37) * (z + .37) / .004);
    double eyes = fmin(hypot(hypot(x - .13, y - .07), z + .3), hypot(hypot(x + .13, y - .07), z + .3));
    double tissue = fmax(1 - step(.97, 1.02, r), 1 - step(.9, 1.1, nose));
    double bone = step(.8, .84, r) * (1 - step(.9, .94, r)) * step(.09, .11, eyes);
    return -1000 + 900 * tissue + 800 * bone;
}

/* the textures: freckled skin, and wood rings about a point below the
 * front face's centre */
static int write_images(const char *skin, const char *wood)
{
    FILE *s = fopen(skin, "wb"), *w = fopen(wood, "wb");
    int ok = s && w;
    if (ok) {
        fprintf(s, "P6\n%d %d\n255\n", T, T);
        fprintf(w, "P6\n%d %d\n255\n", T, T);
    }
    for (int j = 0; ok && j < T; j++)
        for (int i = 0; i < T; i++) {
            double u = (i + .5) / T, v = (j + .5) / T;
            double n = vluNoiseSum(16 * u, 16 * v, .5, 3);
            double f = n > .75 ? .7 : 1;      /* freckles */
            unsigned char sp[3] = {(unsigned char)(235 * f), (unsigned char)(180 * f),
                                   (unsigned char)(150 * f)};
            double rings = 12 * hypot(u - .5, v - .2) + .8 * vluNoiseSum(4 * u, 4 * v, 1.5, 3);
            double t = .5 - .5 * cos(2 * 3.14159265358979 * rings);
            unsigned char wp[3] = {(unsigned char)(225 - 95 * t), (unsigned char)(165 - 80 * t),
                                   (unsigned char)(95 - 55 * t)};
            ok = fwrite(sp, 1, 3, s) == 3 && fwrite(wp, 1, 3, w) == 3;
        }
    ok = (s ? fclose(s) == 0 : 0) && ok;
    ok = (w ? fclose(w) == 0 : 0) && ok;
    return ok;
}

static int write_head(const char *path)
{
    static short v[N][N][N];
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++)
                v[k][j][i] = (short)lround(head((i + .5) / N, (j + .5) / N, (k + .5) / N));
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    unsigned one = 1;
    fprintf(f, "VLIB.1\n%d %d %d\n1\nint16\n%s\n", N, N, N,
            *(unsigned char *)&one ? "little" : "big");
    int ok = fwrite(v, sizeof v[0][0][0], N * N * N, f) == (size_t)N * N * N;
    return fclose(f) == 0 && ok;
}

/* Figure 8.6: bone (F >= 300) everywhere, soft tissue in the lower half */
static void opacity(vlvector p, void *misc)
{
    vlfloat f = vlField(VL_F);
    (void)misc;
    if (f >= 300 || (f >= -300 && f <= 50 && p[1] < .5))
        vlSet(VL_O, 1.);
}

/* Figure 8.6: skin (F < 0) from the sphere, bone from the front face */
static void colours(vlvector p, void *misc)
{
    (void)p, (void)misc;
    if (vlField(VL_F) < 0) {
        vlTexture(VL_R, VL_SPHERICAL, 1, VL_TRUE);   /* ids 1, 2, 3: the skin's channels */
        vlTexture(VL_G, VL_SPHERICAL, 2, VL_TRUE);
        vlTexture(VL_B, VL_SPHERICAL, 3, VL_TRUE);
        return;
    }
    vlTexture(VL_R, VL_PLANEZ1, 4, VL_TRUE);  /* ids 4, 5, 6: the wood's */
    vlTexture(VL_G, VL_PLANEZ1, 5, VL_TRUE);
    vlTexture(VL_B, VL_PLANEZ1, 6, VL_TRUE);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], vol[512], skin[512], wood[512];
    snprintf(image, sizeof image, "%s/model_projective.png", dir);
    snprintf(vol, sizeof vol, "%s/model_projective_head.vlb", dir);
    snprintf(skin, sizeof skin, "%s/model_projective_skin.ppm", dir);
    snprintf(wood, sizeof wood, "%s/model_projective_wood.ppm", dir);
    if (!write_head(vol) || !write_images(skin, wood)) {
        fprintf(stderr, "model_projective: cannot write the data into %s\n", dir);
        return 1;
    }

    vlInit();
    vlLoad(10, vol);
    vlLoad(1, skin);                          /* R, G, B: ids 1, 2, 3 */
    vlLoad(4, wood);                          /* ids 4, 5, 6 */
    vlScene();
    vluCamera(170., 170., -230., 100., 95., 100.);
    vlImage(image, 1., 256, 256);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-200., 300., -300., VL_NOATTENUATION, WHITE, 1.);

    vlObject();
    vlScale(200., 200., 200.);
    vlDataset(VL_F, 10, VL_FALSE);            /* CT numbers as they are */
    vlEstimateNormal();
    vlFunction(VL_O, opacity, NULL);
    vlFunction(VL_R | VL_G | VL_B, colours, NULL);
    vlSet(VL_KA, .4);
    vlSet(VL_KD, .6);
    vlSet(VL_KS, .2);
    vlSet(VL_N, 20.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "model_projective: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
