/*
 * consumer.c - a program written from API.md alone, built out of tree
 * against an installed vlib (pkg-config, and CMake's find_package).  It
 * calls commands in the wrong scopes and with bad arguments and checks the
 * errors API.md promises, then voxelises a tiny scene whose field function
 * does the same from inside the renderer.  Exits 0 when every check holds,
 * 1 otherwise (naming each one that failed).
 */
#include <stdio.h>
#include <string.h>

#include <vlib.h>
#include <vlu.h>

static int failures;

static void expect(const char *what, vlenum want)
{
    vlenum got = vlError();
    if (got != want) {
        fprintf(stderr, "consumer: %s: got %s, expected %s\n", what, vlErrorString(got),
                vlErrorString(want));
        failures++;
    }
}

static int calls, wrong;

static void field(vlvector p, void *misc)
{
    (void)misc;
    calls++;
    vlSet(VL_O, p[0]);
    wrong += vlError() != ERR_OK;
    vlScale(2., 2., 2.);                        /* scope 3: not in a field function */
    wrong += vlError() != ERR_OUTSIDESCOPE;
    (void)vlField(VL_O | VL_R);                 /* not one field */
    wrong += vlError() != ERR_BADPARAMS;
    wrong += vlField(VL_O) != p[0] || vlError() != ERR_OK;
    wrong += vlChildHit(3) != VL_FALSE || vlError() != ERR_BADPARAMS;
    vlEnd();                                    /* no block ends in a callback */
    wrong += vlError() != ERR_OUTSIDESCOPE;
}

int main(void)
{
    static char volume[] = "consumer-out.vlb";
    static char missing[] = "consumer-no-such-file.vlb";

    expect("vlError before vlInit", ERR_OK);
    vlScale(-1., 1., 1.);
    expect("vlScale before vlInit (does nothing)", ERR_OK);

    vlInit();
    expect("vlInit", ERR_OK);
    vlObject();
    expect("vlObject in the top block", ERR_OUTSIDESCOPE);
    vlLoad(1, missing);
    expect("vlLoad of a missing file", ERR_FILEERROR);
    vlParallel(NULL, NULL, 0, NULL, 0, 0);
    expect("vlParallel with NULL strings", ERR_BADPARAMS);

    vlScene();
    expect("vlScene", ERR_OK);
    vlScene();
    expect("vlScene in a scene", ERR_OUTSIDESCOPE);
    vlScale(1., 1., 1.);
    expect("vlScale in a scene", ERR_OUTSIDESCOPE);
    vlRayDepth(-1);
    expect("vlRayDepth(-1)", ERR_BADPARAMS);
    vlRayDepth(2);
    expect("vlRayDepth(2)", ERR_OK);
    vlCamera(NULL);
    expect("vlCamera(NULL)", ERR_BADPARAMS);
    vlSuperSample(0);
    expect("vlSuperSample(0)", ERR_BADPARAMS);
    vlDirectionalLight(0., 0., 0., WHITE, 1.);
    expect("vlDirectionalLight of a zero vector", ERR_BADPARAMS);
    vlBackground(2., -1., .5);
    expect("vlBackground out of [0,1] (clipped)", ERR_OK);
    vluCamera(0., 0., -300., 0., 0., 0.);
    expect("vluCamera", ERR_OK);

    vlObject();
    expect("vlObject", ERR_OK);
    vlRayDepth(2);
    expect("vlRayDepth in an object", ERR_OUTSIDESCOPE);
    vlScale(0., 1., 1.);
    expect("vlScale(0,1,1)", ERR_BADPARAMS);
    vlMap(VL_O, VL_R, 42, 1);
    expect("vlMap of an unknown mapping", ERR_BADID);
    vlFunction(VL_O, NULL, NULL);
    expect("vlFunction(NULL)", ERR_BADPARAMS);
    vlFunction(VL_O, field, NULL);
    expect("vlFunction", ERR_OK);
    vlObject();
    expect("vlObject in an object (a child)", ERR_OK);
    vlSurface(VL_F, .5);
    expect("vlSurface in a child object", ERR_OUTSIDESCOPE);
    vlSet(VL_O, .5);
    expect("vlSet in the child", ERR_OK);
    vlEnd();
    expect("vlEnd of the child", ERR_OK);
    vlEnd();
    expect("vlEnd of the object", ERR_OK);
    vlEnd();
    expect("vlEnd of a scene with a camera but no image", ERR_INCOMPLETE);
    vlRayDepth(2);
    expect("vlRayDepth after the scene closed", ERR_OUTSIDESCOPE);

    /* the renderer runs the field function, which checks its own errors */
    remove(volume);
    vlScene();
    vlObject();
    vlFunction(VL_O, field, NULL);
    vlEnd();
    vlvoxelize v = {VL_O, {0., 0., 0.}, {1., 1., 1.}, 0., 1., {2, 2, 2}, VL_FLOAT, VL_LITTLE, volume};
    vlVoxelize(&v);
    expect("vlVoxelize", ERR_OK);
    vlEnd();
    expect("vlEnd of a scene that voxelises", ERR_OK);
    if (calls == 0 || wrong != 0) {
        fprintf(stderr, "consumer: field function ran %d times, %d checks failed in it\n", calls,
                wrong);
        failures++;
    }
    vlLoad(1, volume);
    expect("vlLoad of the voxelised volume", ERR_OK);
    vlvector d, c;
    vlDatasetDim(1, d, c);
    expect("vlDatasetDim", ERR_OK);
    if (d[0] != 2. || d[1] != 2. || d[2] != 2.) {
        fprintf(stderr, "consumer: the voxelised volume is %g x %g x %g, expected 2 x 2 x 2\n",
                d[0], d[1], d[2]);
        failures++;
    }
    vlLoad(1, volume);
    expect("vlLoad of a taken id", ERR_BADID);

    vlEnd();
    expect("the final vlEnd", ERR_OK);
    vlScene();
    expect("vlScene after the final vlEnd (does nothing)", ERR_OK);
    if (strcmp(vlErrorString(ERR_BADID), "ERR_BADID") != 0) {
        fprintf(stderr, "consumer: vlErrorString(ERR_BADID) is \"%s\"\n", vlErrorString(ERR_BADID));
        failures++;
    }
    remove(volume);
    if (failures)
        fprintf(stderr, "consumer: %d checks failed\n", failures);
    else
        printf("consumer: all checks passed\n");
    return failures != 0;
}
