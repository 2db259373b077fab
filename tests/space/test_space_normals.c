/*
 * test_space_normals.c - normals (API.md semantics 4): vlEstimateNormal on
 * a field (central differences in world space) and on a dataset (with
 * VL_DATASETNORMALS on and off), chains of vlNormal functions, vlFlipNormal,
 * vlChildNormal.
 *
 * Normals are observed through a later field function that calls
 * vlGetNormal and stores the components into R, G, B, voxelised over a
 * grid as VL_FLOAT (tolerances above float precision, ~1e-7 relative) or
 * at single points as VL_DOUBLE.
 * Expected normals are computed in the test: for a sphere F = 1 - |w|/5 in
 * world space, N = -grad F = w / (5 |w|); for a linear ramp of voxels, the
 * ramp's slope through the object's scale.
 */
#include "space.h"

#include "vlu.h"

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

/* the sphere of vluSphere's defaults, scaled by 10 and centred on the
 * world origin: F = 1 - |w| / 5 */
static void sphere_object(void)
{
    vlScale(10, 10, 10);
    vlTranslate(-5, -5, -5);
    vlFunction(VL_F, vluSphere, NULL);
}

/* Voxelise R, G, B over [-4,4]^3 at 9^3 points and compare with
 * want(w) * sign wherever |w| >= 1. */
static void check_sphere_normals(const char *name, double sign, double tol)
{
    const double lo[3] = {-4, -4, -4}, hi[3] = {4, 4, 4};
    const int dim[3] = {9, 9, 9};
    int d[3], k, n = 0;
    double *v = sp_read(name, d, &k);
    assert_int_equal(k, 3);
    for (int z = 0; z < 9; z++)
        for (int y = 0; y < 9; y++)
            for (int x = 0; x < 9; x++) {
                double w[3];
                sp_grid_point(lo, hi, dim, x, y, z, w);
                double r = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
                if (r < 1)
                    continue;
                const double *f = v + 3 * (x + 9 * (y + 9 * z));
                for (int a = 0; a < 3; a++)
                    sp_near(f[a], sign * w[a] / (5 * r), tol);
                n++;
            }
    assert_true(n > 500);
    free(v);
}

static void test_sphere_normal_is_radial(void **state)
{
    (void)state;
    const double lo[3] = {-4, -4, -4}, hi[3] = {4, 4, 4};
    const int dim[3] = {9, 9, 9};
    vlInit();
    vlScene();
    vlNeighborhood(.01, .01, .01);
    vlObject();
    sphere_object();
    vlEstimateNormal();
    vlFunction(VL_R | VL_G | VL_B, store_normal, NULL);
    vlEnd();
    sp_voxelize_type(VL_R | VL_G | VL_B, lo, hi, dim, "sphere.vlb", VL_FLOAT);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    /* central differences of |w| with h = .01 err by under h^2 / (6 |w|^2)
     * relative: 2e-5 of the magnitude .2 at |w| = 1 */
    check_sphere_normals("sphere.vlb", 1, 1e-5);
}

/* ---- a dataset's gradient ------------------------------------------------------ */

/* An 8^3 ramp of doubles, v(i,j,k) = i + 2j + 3k, as a VLB file. */
static const char *ramp_file(void)
{
    static char path[640];
    const int n = 8;
    const char *head = "VLIB.1\n# a linear ramp\n8 8 8\n1\ndouble\n";
    const uint16_t probe = 1;
    const char *order = *(const unsigned char *)&probe ? "little\n" : "big\n";
    size_t hl = strlen(head), ol = strlen(order), bytes = sizeof(double) * n * n * n;
    char *buf = malloc(hl + ol + bytes);
    assert_non_null(buf);
    memcpy(buf, head, hl);
    memcpy(buf + hl, order, ol);
    double *v = malloc(bytes);
    assert_non_null(v);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                v[i + n * (j + n * k)] = i + 2 * j + 3 * k;
    memcpy(buf + hl + ol, v, bytes);
    snprintf(path, sizeof path, "%s", vlt_path("ramp.vlb"));
    assert_true(vlt_write_file(path, buf, hl + ol + bytes));
    free(v);
    free(buf);
    return path;
}

/* The ramp in an object scaled by (16, 8, 4): F(w) = (8 w_x/16 - .5) +
 * 2 (8 w_y/8 - .5) + 3 (8 w_z/4 - .5) between the outermost voxel centres,
 * so N = -(.5, 2, 6).  Probed well inside, at the centres of voxels 2 and
 * 5 on each axis, so NN lookups sit in the middle of a voxel. */
static void ramp_normals(vlenum filter, vlbool dataset_normals, double nbhd, double out[8][3])
{
    char path[640];
    snprintf(path, sizeof path, "%s", ramp_file());
    vlInit();
    vlScene();
    vlLoad(1, path);
    assert_vlerror(ERR_OK);
    vlToggle(VL_DATASETNORMALS, dataset_normals);
    vlNeighborhood(nbhd, nbhd, nbhd);
    vlInterpolationType(filter, 0, 0);
    vlObject();
    vlScale(16, 8, 4);
    vlDataset(VL_F, 1, VL_FALSE);
    assert_vlerror(ERR_OK);
    vlEstimateNormal();
    vlFunction(VL_R | VL_G | VL_B, store_normal, NULL);
    vlEnd();
    double pts[8][3];
    for (int c = 0; c < 8; c++) {
        /* voxel centres (i + .5)/8 for i = 2 or 5 */
        const double u[3] = {(c & 1 ? 5.5 : 2.5) / 8, (c & 2 ? 5.5 : 2.5) / 8,
                             (c & 4 ? 5.5 : 2.5) / 8};
        pts[c][0] = 16 * u[0];
        pts[c][1] = 8 * u[1];
        pts[c][2] = 4 * u[2];
    }
    sp_probe(VL_R | VL_G | VL_B, (const double (*)[3])pts, 8, "ramp");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    for (int c = 0; c < 8; c++)
        sp_probe_read("ramp", c, 3, out[c]);
}

static void test_dataset_normals(void **state)
{
    (void)state;
    const double want[3] = {-.5, -2, -6};
    double n[8][3];
    /* the dataset's own gradient through the linear filter */
    ramp_normals(VL_LINEAR, VL_TRUE, 1, n);
    for (int c = 0; c < 8; c++)
        for (int a = 0; a < 3; a++)
            sp_near(n[c][a], want[a], 1e-9);
    /* central differences in world space: exact on a linear field */
    ramp_normals(VL_LINEAR, VL_FALSE, .25, n);
    for (int c = 0; c < 8; c++)
        for (int a = 0; a < 3; a++)
            sp_near(n[c][a], want[a], 1e-6);
}

static void test_dataset_normal_paths_differ(void **state)
{
    (void)state;
    const double want[3] = {-.5, -2, -6};
    double n[8][3];
    /* nearest neighbour: the dataset path differences the voxels ... */
    ramp_normals(VL_NN, VL_TRUE, .001, n);
    for (int c = 0; c < 8; c++)
        for (int a = 0; a < 3; a++)
            sp_near(n[c][a], want[a], 1e-9);
    /* ... while world central differences inside one voxel see a constant */
    ramp_normals(VL_NN, VL_FALSE, .001, n);
    for (int c = 0; c < 8; c++)
        for (int a = 0; a < 3; a++)
            sp_near(n[c][a], 0, 0);
}

/* ---- normal functions, flips, children --------------------------------------- */

static void nf_add_x(vlvector N, vlvector p, void *misc)
{
    (void)misc;
    N[0] += 1;
    p[0] = 99;   /* discarded when the function returns */
}

static void nf_triple(vlvector N, vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    for (int a = 0; a < 3; a++)
        N[a] *= 3;
    N[1] += 1;
}

static void store_normal_and_x(vlvector p, void *misc)
{
    store_normal(p, misc);
    vlSet(VL_F, p[0]);
}

/* normal functions in the given order, then the normal and p_x stored */
static void chain(void (*const *nf)(vlvector, vlvector, void *), int n, vlbool estimate,
                  double out[4])
{
    const double pt[1][3] = {{.25, .5, .5}};
    vlInit();
    vlScene();
    vlNeighborhood(.01, .01, .01);
    vlObject();
    if (estimate) {
        /* F = 1 - |p - c| / .5 in a unit-sized object: N = (p - c)/(.5 |p - c|) = (-2, 0, 0) */
        vlFunction(VL_F, vluSphere, NULL);
        vlEstimateNormal();
    }
    for (int i = 0; i < n; i++)
        vlNormal(nf[i], NULL);
    vlFunction(VL_R | VL_G | VL_B | VL_F, store_normal_and_x, NULL);
    vlEnd();
    sp_probe(VL_R | VL_G | VL_B | VL_F, pt, 1, "chain");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    sp_probe_read("chain", 0, 4, out);
}

static void test_normal_chain_order(void **state)
{
    (void)state;
    void (*const ab[2])(vlvector, vlvector, void *) = {nf_add_x, nf_triple};
    void (*const ba[2])(vlvector, vlvector, void *) = {nf_triple, nf_add_x};
    double f[4];
    /* no normal yet: the first function gets zero; (0,0,0) -> (1,0,0) -> (3,1,0) */
    chain(ab, 2, VL_FALSE, f);
    sp_near(f[0], 3, 0);
    sp_near(f[1], 1, 0);
    sp_near(f[2], 0, 0);
    sp_near(f[3], .25, 0);   /* p changed in a normal function does not stay */
    /* the other order: (0,0,0) -> (0,1,0) -> (1,1,0) */
    chain(ba, 2, VL_FALSE, f);
    sp_near(f[0], 1, 0);
    sp_near(f[1], 1, 0);
    sp_near(f[2], 0, 0);
    /* after an estimate the chain starts from it: (-2,0,0) -> (-1,0,0) -> (-3,1,0)
     * (central differences are exact here: F is linear along each offset) */
    chain(NULL, 0, VL_TRUE, f);
    sp_near(f[0], -2, 1e-9);
    sp_near(f[1], 0, 1e-9);
    sp_near(f[2], 0, 1e-9);
    chain(ab, 2, VL_TRUE, f);
    sp_near(f[0], -3, 1e-9);
    sp_near(f[1], 1, 1e-9);
    sp_near(f[2], 0, 1e-9);
}

static void flip_in_function(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlFlipNormal();
}

static void test_flip_normal(void **state)
{
    (void)state;
    const double lo[3] = {-4, -4, -4}, hi[3] = {4, 4, 4};
    const int dim[3] = {9, 9, 9};
    vlInit();
    vlScene();
    vlNeighborhood(.01, .01, .01);
    /* flipped in the object block */
    vlObject();
    sphere_object();
    vlEstimateNormal();
    vlFlipNormal();
    assert_vlerror(ERR_OK);
    vlFunction(VL_R | VL_G | VL_B, store_normal, NULL);
    vlEnd();
    sp_voxelize_type(VL_R | VL_G | VL_B, lo, hi, dim, "flip1.vlb", VL_FLOAT);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlScene();
    vlNeighborhood(.01, .01, .01);
    /* flipped in a field function, then again in the block: back as it was */
    vlObject();
    sphere_object();
    vlEstimateNormal();
    vlFunction(VL_R, flip_in_function, NULL);
    vlFlipNormal();
    vlFunction(VL_R | VL_G | VL_B, store_normal, NULL);
    vlEnd();
    sp_voxelize_type(VL_R | VL_G | VL_B, lo, hi, dim, "flip2.vlb", VL_FLOAT);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    check_sphere_normals("flip1.vlb", -1, 1e-5);
    check_sphere_normals("flip2.vlb", 1, 1e-5);
}

static void store_child_normal(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlvector n = {0, 0, 0};
    if (vlChildHit(0))
        vlChildNormal(n, 0);
    vlSet(VL_R, n[0]);
    vlSet(VL_G, n[1]);
    vlSet(VL_B, n[2]);
}

static void test_child_normal(void **state)
{
    (void)state;
    const double lo[3] = {-4, -4, -4}, hi[3] = {4, 4, 4};
    const int dim[3] = {9, 9, 9};
    vlInit();
    vlScene();
    vlNeighborhood(.01, .01, .01);
    vlObject();
    vlObject();
    sphere_object();
    vlEstimateNormal();
    vlEnd();
    vlFunction(VL_R | VL_G | VL_B, store_child_normal, NULL);
    vlEnd();
    sp_voxelize_type(VL_R | VL_G | VL_B, lo, hi, dim, "child.vlb", VL_FLOAT);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    check_sphere_normals("child.vlb", 1, 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_normal_is_radial),
        cmocka_unit_test(test_dataset_normals),
        cmocka_unit_test(test_dataset_normal_paths_differ),
        cmocka_unit_test(test_normal_chain_order),
        cmocka_unit_test(test_flip_normal),
        cmocka_unit_test(test_child_normal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
