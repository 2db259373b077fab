/*
 * normals_text.c - where normals come from, the chapter's Figure 8.16: 3D
 * text made from a greyscale image of the word "vlib", with its normals
 * (a) from the dataset's gradient, VL_DATASETNORMALS on (the default), and
 * (b) from central differences in world space, the toggle off.
 *
 * The image is drawn here (strokes of a simple font, anti-aliased) and
 * turned into a volume: 12 slices deep, the image in the middle 8, empty
 * slices in front and behind so the letters have closed faces.  The
 * geometry field F is the dataset, normalised to 0..1, and a lookup table
 * makes F >= .5 opaque.  vlEstimateNormal then takes N = -grad F: with
 * VL_DATASETNORMALS on, by central differences between neighbouring
 * voxels, which keeps the faces flat and the edges sharp; off, by central
 * differences in the world, vlNeighborhood units either side (here 4
 * voxels), which rounds the edges off.  The object is the same in both.
 *
 * usage: normals_text [OUTDIR]
 * writes OUTDIR/normals_text.pgm (the image), OUTDIR/normals_text.vlb (the
 * volume) and OUTDIR/normals_text_a.png, OUTDIR/normals_text_b.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

#define W 96                                  /* image and volume size */
#define H 48
#define D 12

/* the strokes of "vlib": segments (x0, y0, x1, y1) in units of the
 * x-height, y up, and one ring (the bowl of the b) */
static const double seg[][4] = {
    {0.0, 1.0, .45, 0.0}, {.45, 0.0, 0.9, 1.0},   /* v */
    {1.4, 0.0, 1.4, 1.6},                         /* l */
    {1.9, 0.0, 1.9, 1.0}, {1.9, 1.32, 1.9, 1.34}, /* i and its dot */
    {2.4, 0.0, 2.4, 1.6},                         /* b */
};
static const double ring[3] = {2.85, .5, .45};    /* centre, radius */
#define HALF .14                              /* half a stroke's width */

static double segment_distance(const double s[4], double x, double y)
{
    double dx = s[2] - s[0], dy = s[3] - s[1], len2 = dx * dx + dy * dy;
    double t = ((x - s[0]) * dx + (y - s[1]) * dy) / len2;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(x - s[0] - t * dx, y - s[1] - t * dy);
}

/* the image: 1 inside a stroke, 0 outside, a pixel-wide soft edge */
static void draw(unsigned char img[H][W])
{
    double scale = 25.;                       /* pixels per x-height */
    for (int r = 0; r < H; r++)
        for (int c = 0; c < W; c++) {
            double x = (c + .5 - 6.) / scale, y = (H - 6. - (r + .5)) / scale;
            double d = fabs(hypot(x - ring[0], y - ring[1]) - ring[2]);
            for (size_t i = 0; i < sizeof seg / sizeof seg[0]; i++)
                d = fmin(d, segment_distance(seg[i], x, y));
            double v = .5 - (d - HALF) * scale;   /* coverage of the pixel */
            img[r][c] = (unsigned char)lround(255 * (v < 0 ? 0 : v > 1 ? 1 : v));
        }
}

/* the image as a PGM file, and as a VLB volume (row 0 of the image is the
 * top, the volume's y runs up) */
static int write_files(const char *pgm, const char *vlb)
{
    static unsigned char img[H][W], vol[D][H][W];
    draw(img);
    for (int k = 2; k < D - 2; k++)
        for (int j = 0; j < H; j++)
            for (int i = 0; i < W; i++)
                vol[k][j][i] = img[H - 1 - j][i];
    FILE *f = fopen(pgm, "wb"), *g = fopen(vlb, "wb");
    int ok = f && g;
    if (f) {
        fprintf(f, "P5\n%d %d\n255\n", W, H);
        ok = ok && fwrite(img, 1, sizeof img, f) == sizeof img;
        ok = fclose(f) == 0 && ok;
    }
    if (g) {
        fprintf(g, "VLIB.1\n%d %d %d\n1\nuint8\nlittle\n1 1 1\n0 255\n0 1\n", W, H, D);
        ok = ok && fwrite(vol, 1, sizeof vol, g) == sizeof vol;
        ok = fclose(g) == 0 && ok;
    }
    return ok;
}

static vlfloat solid[] = {.5, 1.};            /* opacity 1 where F >= .5 */

static void scene(const char *image, vlbool dataset_normals)
{
    vlScene();
    vluCamera(94., 150., -150., 94., 45., 12.);
    vlImage((vlstring)image, 280. / 160., 280, 160);
    vlBackground(WHITE);
    vlAmbient(WHITE, 1.);
    vlPointLight(-50., 250., -150., VL_NOATTENUATION, WHITE, 1.);
    vlToggle(VL_DATASETNORMALS, dataset_normals);
    vlNeighborhood(8., 8., 8.);               /* 4 voxels: used only when the toggle is off */

    vlObject();
    vlScale(2. * W, 2. * H, 2. * D);          /* 2 world units per voxel */
    vlDataset(VL_F, 1, VL_TRUE);
    vlEstimateNormal();
    vlMap(VL_O, VL_F, 1, 1);
    vlSet(VL_R, .25);
    vlSet(VL_G, .45);
    vlSet(VL_B, .9);
    vlSet(VL_KA, .3);
    vlSet(VL_KD, .7);
    vlSet(VL_KS, .5);
    vlSet(VL_N, 30.);
    vlEnd();
    vlEnd();
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char pgm[512], vlb[512], a[512], b[512];
    snprintf(pgm, sizeof pgm, "%s/normals_text.pgm", dir);
    snprintf(vlb, sizeof vlb, "%s/normals_text.vlb", dir);
    snprintf(a, sizeof a, "%s/normals_text_a.png", dir);
    snprintf(b, sizeof b, "%s/normals_text_b.png", dir);
    if (!write_files(pgm, vlb)) {
        fprintf(stderr, "normals_text: cannot write %s or %s\n", pgm, vlb);
        return 1;
    }

    vlInit();
    vlLoad(1, vlb);
    vlMapping(1, VL_LOOKUP, 1, 1, solid);
    scene(a, VL_TRUE);                        /* (a) normals from the dataset */
    vlenum err = vlError();
    scene(b, VL_FALSE);                       /* (b) normals from the world */
    if (err == ERR_OK)
        err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "normals_text: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
