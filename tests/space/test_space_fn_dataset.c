/*
 * test_space_fn_dataset.c - vlDataset called from a field function, then
 * vlEstimateNormal in the object block: with VL_DATASETNORMALS on the
 * normal is the dataset's gradient (API.md semantics 2: the same command in
 * a block and in a field function means the same thing; semantics 4).
 *
 * The ramp v(i,j,k) = i + 2j + 3k of 8^3 voxels in an object scaled by
 * (16, 8, 4) has N = -(.5, 2, 6) everywhere inside (tolerance 1e-9).  The
 * field function goes on using its stack after vlDataset returns, as any
 * user code may.  Its own executable: the failure this guards against
 * (the evaluator keeping a pointer to the command's op, which lives on the
 * returned command's stack) can crash.
 */
#include "space.h"

static const char *ramp_file(void)
{
    static char path[640];
    const int n = 8;
    snprintf(path, sizeof path, "%s", vlt_path("fnramp.vlb"));
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    const uint16_t probe = 1;
    fprintf(f, "VLIB.1\n8 8 8\n1\ndouble\n%s\n", *(const unsigned char *)&probe ? "little" : "big");
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double v = i + 2 * j + 3 * k;
                assert_int_equal(fwrite(&v, sizeof v, 1, f), 1);
            }
    assert_int_equal(fclose(f), 0);
    return path;
}

/* work of the user's own after the command: a deep frame over the stack
 * the command used */
static double busy(int depth)
{
    volatile double junk[512];
    for (int i = 0; i < 512; i++)
        junk[i] = (double)(i * depth) * 1e300;
    return depth > 0 ? busy(depth - 1) + junk[depth] : junk[0];
}

static void dataset_in_fn(vlvector p, void *misc)
{
    (void)p;
    vlDataset(VL_F, 1, VL_FALSE);
    *(volatile double *)misc = busy(4);
}

static void store_normal(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlvector n;
    vlGetNormal(n);
    vlSet(VL_R, n[0]);
    vlSet(VL_G, n[1]);
    vlSet(VL_B, n[2]);
}

static void test_dataset_from_function_gives_dataset_normal(void **state)
{
    (void)state;
    static volatile double sink;
    char path[640];
    snprintf(path, sizeof path, "%s", ramp_file());
    vlInit();
    vlScene();
    vlLoad(1, path);
    assert_vlerror(ERR_OK);
    vlNeighborhood(.001, .001, .001);
    vlInterpolationType(VL_NN, 0, 0);   /* world differences would see 0 */
    vlObject();
    vlScale(16, 8, 4);
    vlFunction(VL_F, dataset_in_fn, (void *)&sink);
    vlEstimateNormal();
    vlFunction(VL_R | VL_G | VL_B, store_normal, NULL);
    vlEnd();
    const double pts[2][3] = {{5, 2.5, 1.25}, {11, 5.5, 2.75}};   /* voxel centres */
    sp_probe(VL_R | VL_G | VL_B, pts, 2, "fnds");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    const double want[3] = {-.5, -2, -6};
    for (int i = 0; i < 2; i++) {
        double f[3];
        sp_probe_read("fnds", i, 3, f);
        for (int a = 0; a < 3; a++)
            sp_near(f[a], want[a], 1e-9);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dataset_from_function_gives_dataset_normal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
