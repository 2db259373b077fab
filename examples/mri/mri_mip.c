/*
 * mri_mip.c - maximum intensity projection (VL_MIP) of VolPack's MRI head
 * brainsmall: each pixel shows the densest point along its ray, like an
 * X-ray picture, with no shading and no depth.
 *
 * vlRenderType(VL_MIP) before the object makes it a MIP object.  For each
 * ray the renderer picks the sample of greatest opacity and composites
 * its ambient colour (ka Ia C) with that opacity over the background.  So
 * the opacity must grow with the density (a ramp, 0 to 1 over the data's
 * range 0..202), and with a white colour and ka = 1 the pixel's grey is
 * that opacity: the greatest density on the ray.
 *
 * The dataset is a VolPack .den file, which vlLoad reads as it is; make
 * run fetches it (examples/mri/fetch.sh) into the output folder.
 *
 * usage: mri_mip [OUTDIR [brainsmall.den]]   writes OUTDIR/mri_mip.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* records (density, opacity): brainsmall's densities, 0..202, onto 0..1 */
static vlfloat ramp[] = {0., 0., 202., 1.};

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], data[512];
    snprintf(image, sizeof image, "%s/mri_mip.png", dir);
    snprintf(data, sizeof data, "%s/brainsmall.den", dir);

    vlInit();
    vlLoad(1, argc > 2 ? argv[2] : data);
    if (vlError() != ERR_OK) {
        fprintf(stderr, "mri_mip: cannot read %s (examples/mri/fetch.sh %s fetches it)\n",
                argc > 2 ? argv[2] : data, dir);
        vlEnd();
        return 1;
    }
    vlvector D, V;
    vlDatasetDim(1, D, V);
    vlMapping(1, VL_RAMP, 1, 2, ramp);

    /* the view of mri_shaded.c (bench/SCENE.md's, closer in) */
    double sx = D[0] * V[0], sy = D[1] * V[1], sz = D[2] * V[2];
    double w = sqrt(sx * sx + sy * sy + sz * sz), deg = 3.14159265358979 / 180.;
    double az = 30. * deg, el = 15. * deg;
    double e[3] = {-cos(el) * cos(az), -sin(el), cos(el) * sin(az)};
    vlcamera cam = {{0}, {0}, {0., -1., 0.}, 0., {.7 * w, .7 * w}, VL_ORTHOGRAPHIC};
    double centre[3] = {sx / 2, sy / 2 + 12., sz / 2};
    for (int a = 0; a < 3; a++) {
        cam.lookat[a] = centre[a] + w / 2 * e[a];
        cam.vrp[a] = cam.lookat[a] + w * e[a];
    }

    vlScene();
    vlCamera(&cam);
    vlImage(image, 1., 256, 256);
    vlAmbient(WHITE, 1.);                     /* MIP shows the ambient term only */
    vlRenderType(VL_MIP);                     /* for the objects opened from here on */

    vlObject();
    vlScale(sx, sy, sz);
    vlFlipPlane(VL_FALSE, VL_FALSE, VL_TRUE);
    vlTranslate(0., 0., sz);
    vlDataset(VL_F, 1, VL_FALSE);
    vlMap(VL_O, VL_F, 1, 1);                  /* opacity grows with the density */
    vlSet(VL_R | VL_G | VL_B | VL_KA, 1.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "mri_mip: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
