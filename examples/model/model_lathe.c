/*
 * model_lathe.c - a rotational sweep (vlLathe): a vase turned from a 2D
 * template, as on a potter's wheel.
 *
 * The template is an image made here: white where the vase's wall is, in
 * a half cross-section.  vlLathe spins it about the vertical axis through
 * the object's centre: the image's right-hand edge lies `gap` from the
 * axis (0 here, so it touches it), its left-hand edge half the object's
 * width further out, and its rows run up the object's height (row 0 of
 * the file at the top).  The image is written as a PGM file and loaded
 * with vlLoad like any dataset.
 *
 * Writes out/model_lathe_template.pgm, out/model_lathe.png and the
 * opacity voxelised into out/model_lathe.vlb (argv[1] names another
 * folder).
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

#define W 64                                  /* across: outer edge (left) to the axis (right) */
#define H 128                                 /* up the height */

/* the vase's outer radius at height h (both in object units, the object
 * being the unit cube): a foot, a round belly, a narrow neck, a lip */
static double profile(double h)
{
    return 0.13 + 0.27 * exp(-pow((h - 0.35) / 0.22, 2)) + 0.08 * exp(-pow((h - 1.0) / 0.08, 2));
}

/* White where a wall 0.035 thick lies just inside the profile, and across
 * the whole base; black elsewhere.  Column c sits at u = (c + 1/2)/W,
 * which vlLathe places at radius gap + (1 - u)/2. */
static int write_template(const char *path)
{
    static unsigned char pix[H][W];
    for (int row = 0; row < H; row++) {
        double h = 1 - (row + 0.5) / H;       /* row 0 is the top */
        for (int c = 0; c < W; c++) {
            double r = (1 - (c + 0.5) / W) / 2, R = profile(h);
            int wall = r <= R && (r >= R - 0.035 || h < 0.04);
            pix[row][c] = wall ? 255 : 0;
        }
    }
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fprintf(f, "P5\n%d %d\n255\n", W, H);
    int ok = fwrite(pix, 1, sizeof pix, f) == sizeof pix;
    return fclose(f) == 0 && ok;
}

/* opacity from the template's (normalised, filtered) value: a soft edge
 * between 0.4 and 0.6 */
static vlfloat edge[] = {0.4, 0., 0.6, 1.};

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char tmpl[512], image[512], volume[512];
    snprintf(tmpl, sizeof tmpl, "%s/model_lathe_template.pgm", dir);
    snprintf(image, sizeof image, "%s/model_lathe.png", dir);
    snprintf(volume, sizeof volume, "%s/model_lathe.vlb", dir);
    if (!write_template(tmpl)) {
        fprintf(stderr, "model_lathe: cannot write %s\n", tmpl);
        return 1;
    }

    vlInit();
    vlLoad(1, tmpl);                          /* the template is dataset 1 */
    vlMapping(1, VL_RAMP, 1, 2, edge);
    vlScene();
    vluCamera(75., 260., -260., 75., 70., 75.);
    vlImage(image, 1., 300, 300);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-150., 300., -250., VL_NOATTENUATION, WHITE, 1.);

    vlvoxelize vox = {VL_O, {0., 0., 0.}, {150., 150., 150.}, 0., 1.,
                      {64, 64, 64}, VL_UINT8, VL_LITTLE, volume};
    vlVoxelize(&vox);

    vlObject();
    vlScale(150., 150., 150.);
    vlLathe(VL_F, 1, 0., VL_TRUE);            /* gap 0; normalised: white = 1 */
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_R, 0.75);                        /* terracotta */
    vlSet(VL_G, 0.40);
    vlSet(VL_B, 0.25);
    vlSet(VL_KA, 0.4);
    vlSet(VL_KD, 0.6);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "model_lathe: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
