/*
 * function_partial.c - a dataset used only in part of an object, the
 * chapter's Figure 8.9(e): a smooth ball whose geometry, in a belt round
 * its middle, comes from a volume dataset of rough rock instead.
 *
 * The field function chooses, sample by sample, where F comes from: the
 * ball's distance field (vluSphere) everywhere, then vlDataset over it
 * inside the belt.  Both are distance fields on the same scale (1 at the
 * centre, 0 on the surface), so the two meet without a seam.  The rock is
 * made here, 48^3 voxels of a ball roughened by turbulence, written as a
 * VLB file whose header maps its bytes 0..255 back onto -1..1
 * (vlDataset(..., VL_TRUE) normalises).  The normal follows the source:
 * the dataset's gradient in the belt (VL_DATASETNORMALS), central
 * differences elsewhere.
 *
 * usage: function_partial [OUTDIR]
 * writes OUTDIR/function_partial.vlb (the rock) and OUTDIR/function_partial.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

#define N 48

/* the rock: F = 1 - d / .5 roughened, as bytes 0..255 for -1..1 */
static int write_rock(const char *path)
{
    static unsigned char v[N][N][N];
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double x = (i + .5) / N - .5, y = (j + .5) / N - .5, z = (k + .5) / N - .5;
                double f = 1 - sqrt(x * x + y * y + z * z) / .5;
                f += .35 * (vluNoiseSum(8 * x, 8 * y, 8 * z, 3) - .4);
                f = f < -1 ? -1 : f > 1 ? 1 : f;
                v[k][j][i] = (unsigned char)lround(127.5 * (f + 1));
            }
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return 0;
    fprintf(fp, "VLIB.1\n%d %d %d\n1\nuint8\nlittle\n1 1 1\n0 255\n-1 1\n", N, N, N);
    int ok = fwrite(v, 1, sizeof v, fp) == sizeof v;
    return fclose(fp) == 0 && ok;
}

/* F from the ball, or from the rock inside the belt |y - .5| < .15 */
static void partial(vlvector p, void *misc)
{
    (void)misc;
    vluSphere(p, NULL);
    vlSet(VL_R, .3);
    vlSet(VL_G, .5);
    vlSet(VL_B, .9);
    if (fabs(p[1] - .5) < .15) {
        vlDataset(VL_F, 1, VL_TRUE);
        vlSet(VL_R, .6);
        vlSet(VL_G, .5);
        vlSet(VL_B, .4);
    }
}

static vlfloat solid[] = {0., 1.};            /* opacity 1 where F >= 0 */

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], rock[512];
    snprintf(image, sizeof image, "%s/function_partial.png", dir);
    snprintf(rock, sizeof rock, "%s/function_partial.vlb", dir);
    if (!write_rock(rock)) {
        fprintf(stderr, "function_partial: cannot write %s\n", rock);
        return 1;
    }

    vlInit();
    vlLoad(1, rock);
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    vlScene();
    vluCamera(50., 90., -110., 50., 50., 50.);
    vlImage(image, 1., 240, 240);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-80., 250., -150., VL_NOATTENUATION, WHITE, 1.);

    vlObject();
    vlScale(100., 100., 100.);
    vlFunction(VL_F | VL_R | VL_G | VL_B, partial, NULL);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_KA, .35);
    vlSet(VL_KD, .65);
    vlSet(VL_KS, .3);
    vlSet(VL_N, 20.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "function_partial: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
