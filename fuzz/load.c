/*
 * load.c - the reader driver (see fuzz.h): the bytes are a file.
 *
 * 1. vli_load reads it (format by content).  On success every channel
 *    must be a well-formed dataset of the store it names; each is sampled
 *    and differentiated through each filter at points inside, on and
 *    outside the unit domain, and its range taken.  On failure the code
 *    must be ERR_FILEERROR or ERR_INSUFFICIENTMEMORY.
 * 2. vlLoad reads it again in a scene and must agree with vli_load; when
 *    it loads, three objects read it (vlDataset, vlLathe and vlTexture,
 *    vlSweep), rendered DVR, DSR and MIP into a 4 x 4 image, and the
 *    scene is voxelised 3 x 3 x 3; the file written must load back.
 */
#include <limits.h>
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "io/io.h"
#include "util/util.h"
#include "vlu.h"

static void check_channels(const vld_dataset *ds, int k)
{
    if (k < 1 || !ds)
        vfz_fail("vli_load succeeded with %d channels", k);
    const vld_store *s = ds[0].store;
    for (int c = 0; c < k; c++) {
        const vld_dataset *d = &ds[c];
        if (!d->store || d->store != s || d->channel != c || s->k != k)
            vfz_fail("channel %d of %d: store %p (first %p), channel %d, store k %d", c, k,
                     (const void *)d->store, (const void *)s, d->channel, s ? s->k : -1);
    }
    size_t bytes = vli_type_size(s->type) * (size_t)k;
    for (int a = 0; a < 3; a++) {
        if (s->dim[a] < 1)
            vfz_fail("dimension %d is %d", a, s->dim[a]);
        bytes *= (size_t)s->dim[a];
    }
    if (!s->data || s->bytes != bytes)
        vfz_fail("store of %zu bytes for %d x %d x %d x %d values of type %d", s->bytes, s->dim[0],
                 s->dim[1], s->dim[2], k, s->type);
}

/* Sample, differentiate and range every channel. */
static void probe_channels(const vld_dataset *ds, int k)
{
    static const vld_filter filters[] = {
        {VL_NN, 0, 0}, {VL_LINEAR, 0, 0}, {VL_CUBIC, 1. / 3, 1. / 3}, {VL_CUBIC, 0, .5}, {VL_CUBIC, 1, 0},
    };
    static const double pts[][3] = {
        {.5, .5, .5}, {0, 0, 0}, {1, 1, 1}, {1e-9, .5, 1 - 1e-9}, {.25, .75, .1},
        {-.1, .5, .5}, {.5, 1.1, .5}, {.999999, 0, .333},
    };
    volatile double sink = 0;
    for (int c = 0; c < k; c++) {
        double lo, hi;
        vld_store_range(ds[c].store, c, &lo, &hi);
        sink += lo + hi + vld_normalise(&ds[c], lo);
        for (size_t f = 0; f < sizeof filters / sizeof filters[0]; f++)
            for (size_t p = 0; p < sizeof pts / sizeof pts[0]; p++) {
                double g[3];
                sink += vld_sample(&ds[c], &filters[f], pts[p]);
                vld_gradient(&ds[c], &filters[f], pts[p], g);
                sink += g[0] + g[1] + g[2];
            }
    }
    (void)sink;
}

static void release(vld_dataset *ds, int k)
{
    for (int c = 0; c < k; c++)
        vld_store_release(ds[c].store);
    vl_free(ds);
}

static double line[] = {.5, .5, 0, .5, .5, 1};

/* The file through the public API (step 2 above); `expect` is what
 * vli_load said, k its channels. */
static void through_api(const char *path, vlenum expect, int k)
{
    vlInit();
    vlScene();
    vlLoad(1, (vlstring)path);
    vlenum e = vlError();
    if (e != expect && e != ERR_INSUFFICIENTMEMORY && expect != ERR_INSUFFICIENTMEMORY)
        vfz_fail("vlLoad says %s, vli_load said %s", vlErrorString(e), vlErrorString(expect));
    if (e == ERR_OK) {
        vlvector D, V;
        vlDatasetDim(1, D, V);
        if (vlError() != ERR_OK || !(D[0] >= 1 && D[1] >= 1 && D[2] >= 1))
            vfz_fail("vlDatasetDim of a loaded dataset: %s, %g %g %g", vlErrorString(vlError()),
                     D[0], D[1], D[2]);
        int last = k > 1 ? 2 : 1;
        vlTrajectory(1, VL_LINE, line, NULL, NULL);

        vlObject();
        vlScale(4, 4, 4);
        vlTranslate(-6, -2, -2);
        vlDataset(VL_O, 1, VL_TRUE);
        vlDataset(VL_R | VL_G | VL_B | VL_F, last, VL_FALSE);
        vlSet(VL_KA | VL_KD, .5);
        vlEstimateNormal();
        vlEnd();

        vlRenderType(VL_DSR);
        vlObject();
        vlScale(4, 4, 4);
        vlTranslate(-2, -2, -2);
        vlInterpolationType(VL_CUBIC, 1. / 3, 1. / 3);
        vlLathe(VL_F, 1, .1, VL_TRUE);
        vlTexture(VL_R | VL_G, VL_SPHERICAL, last, VL_TRUE);
        vlSet(VL_O | VL_B | VL_KA, 1);
        vlSurface(VL_F, .5);
        vlEnd();

        vlRenderType(VL_MIP);
        vlObject();
        vlScale(4, 4, 4);
        vlTranslate(2, -2, -2);
        vlInterpolationType(VL_NN, 0, 0);
        vlSweep(VL_O, 1, 1, VL_TRUE);
        vlTexture(VL_R, VL_BOX, 1, VL_FALSE);
        vlSet(VL_KA, 1);
        vlEnd();

        vluCamera(0, 0, -20, 0, 0, 0);
        vlImage((vlstring)vfz_path("load.ppm"), 1, 4, 4);
        vlAmbient(1, 1, 1, .5);
        vlPointLight(0, 10, -10, VL_NOATTENUATION, 1, 1, 1, 1);
        vlvoxelize vz = {VL_O | VL_F, {-6, -2, -2}, {6, 2, 2}, 0, 1, {3, 3, 3}, VL_FLOAT, VL_BIG,
                         (vlstring)vfz_path("load.vlb")};
        vlVoxelize(&vz);
    }
    vlEnd();                                  /* the scene: render, voxelise */
    e = vlError();
    if (e != ERR_OK && e != ERR_INSUFFICIENTMEMORY)
        vfz_fail("the scene's vlEnd: %s", vlErrorString(e));
    int rendered = e == ERR_OK && expect == ERR_OK;
    vlEnd();
    if (rendered) {
        vld_dataset *ds;
        char why[VLI_WHY];
        e = vli_load(vfz_path("load.vlb"), &ds, &k, why);
        if (e != ERR_OK)
            vfz_fail("the voxelised file does not load: %s", why);
        if (k != 2 || ds[0].store->dim[0] != 3)
            vfz_fail("the voxelised file has %d channels of %d voxels a side", k, ds[0].store->dim[0]);
        release(ds, k);
    }
}

int vfz_load(const uint8_t *data, size_t n)
{
    vfz_init();
    const char *path = vfz_path("input");
    if (!vfz_write(path, data, n))
        vfz_fail("cannot write %s", path);
    vld_dataset *ds = NULL;
    int k = 0;
    char why[VLI_WHY] = "";
    vlenum e = vli_load(path, &ds, &k, why);
    if (e == ERR_OK) {
        check_channels(ds, k);
        probe_channels(ds, k);
        release(ds, k);
    } else if (e != ERR_FILEERROR && e != ERR_INSUFFICIENTMEMORY) {
        vfz_fail("vli_load returned %s (%s)", vlErrorString(e), why);
    }
    through_api(path, e, k);
    return 0;
}
