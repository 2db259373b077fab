/*
 * mri_shaded.c - direct volume rendering of a medical dataset: VolPack's
 * MRI head brainsmall (128 x 128 x 84 voxels of 8-bit density), shaded by
 * a headlight, seen as in the benchmark scene (bench/SCENE.md).
 *
 * The density goes into the geometry field F as it is (0..255); a ramp
 * transfer function turns it into opacity (nothing below 25, opaque from
 * 90) and a second ramp into a colour (skin tones for the soft tissue,
 * lighter for the densest voxels).  The normal is the gradient of the
 * dataset (VL_DATASETNORMALS, on by default).
 *
 * The dataset is a VolPack .den file, which vlLoad reads as it is; make
 * run fetches it (examples/mri/fetch.sh) into the output folder.
 *
 * usage: mri_shaded [OUTDIR [brainsmall.den]]   writes OUTDIR/mri_shaded.png
 */
#include <math.h>
#include <stdio.h>

#include <vlib.h>
#include <vlu.h>

/* records (density, opacity): SCENE.md's ramp; the last knot lies past
 * 255 so that no density is beyond the ramp */
static vlfloat opacity[] = {0., 0., 25., 0., 90., 1., 1000., 1.};

/* records (density, r, g, b) */
static vlfloat colour[] = {
    0., .80, .55, .45,
    60., .95, .70, .60,
    120., 1., .90, .80,
    1000., 1., .97, .92,
};

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out";
    char image[512], data[512];
    snprintf(image, sizeof image, "%s/mri_shaded.png", dir);
    snprintf(data, sizeof data, "%s/brainsmall.den", dir);

    vlInit();
    vlLoad(1, argc > 2 ? argv[2] : data);
    if (vlError() != ERR_OK) {
        fprintf(stderr, "mri_shaded: cannot read %s (examples/mri/fetch.sh %s fetches it)\n",
                argc > 2 ? argv[2] : data, dir);
        vlEnd();
        return 1;
    }
    vlvector D, V;                            /* voxel counts and cell sizes */
    vlDatasetDim(1, D, V);
    vlMapping(1, VL_RAMP, 1, 4, opacity);
    vlMapping(2, VL_RAMP, 3, 4, colour);

    /* The view of bench/SCENE.md: orthographic, from in front of the face
     * turned 30 degrees about the head's axis and 15 degrees up; the data's
     * -y is the top of the head, so the up vector is -y.  The window is
     * 0.7 of the box's diagonal: the head fills the picture. */
    double sx = D[0] * V[0], sy = D[1] * V[1], sz = D[2] * V[2];
    double w = sqrt(sx * sx + sy * sy + sz * sz), deg = 3.14159265358979 / 180.;
    double az = 30. * deg, el = 15. * deg;
    double e[3] = {-cos(el) * cos(az), -sin(el), cos(el) * sin(az)};   /* towards the eye */
    vlcamera cam = {{0}, {0}, {0., -1., 0.}, 0., {.7 * w, .7 * w}, VL_ORTHOGRAPHIC};
    double centre[3] = {sx / 2, sy / 2 + 12., sz / 2};  /* the head sits low in the box */
    for (int a = 0; a < 3; a++) {
        cam.lookat[a] = centre[a] + w / 2 * e[a];
        cam.vrp[a] = cam.lookat[a] + w * e[a];
    }

    vlScene();
    vlCamera(&cam);
    vlImage(image, 1., 256, 256);
    vlAmbient(WHITE, 1.);
    vlDirectionalLight(-e[0], -e[1], -e[2], WHITE, 1.);   /* a headlight */
    vlToggle(VL_FLIPNORMALS, VL_TRUE);        /* light both sides of each surface */

    vlObject();
    vlScale(sx, sy, sz);                      /* one world unit per voxel */
    vlFlipPlane(VL_FALSE, VL_FALSE, VL_TRUE); /* the data is right-handed, */
    vlTranslate(0., 0., sz);                  /* vlib's world left-handed */
    vlDataset(VL_F, 1, VL_FALSE);             /* raw density 0..255 */
    vlEstimateNormal();                       /* from the dataset's gradient */
    vlMap(VL_O, VL_F, 1, 1);
    vlMap(VL_R, VL_F, 2, 1);
    vlMap(VL_G, VL_F, 2, 2);
    vlMap(VL_B, VL_F, 2, 3);
    vlSet(VL_KA, .2);
    vlSet(VL_KD, .7);
    vlSet(VL_KS, .3);
    vlSet(VL_N, 10.);
    vlEnd();

    vlEnd();
    vlenum err = vlError();
    vlEnd();
    if (err != ERR_OK)
        fprintf(stderr, "mri_shaded: %s\n", vlErrorString(err));
    return err != ERR_OK;
}
