/*
 * test_space_transform.c - vlScale, vlRotate, vlTranslate, vlFlipAxis and
 * vlFlipPlane, alone and composed (API.md semantics 1: each in world space,
 * in call order).
 *
 * An object whose field function writes its object-space point into R, G,
 * B (and 1 into F) is voxelised over a box around it; at every grid point
 * the test maps the world point back through the inverse of the matrix it
 * composed itself from API.md's definitions and expects that point (inside
 * the unit cube) or an empty sample (outside).  Tolerance 1e-9 absolute
 * (double voxels, world coordinates below 20); grid points within 1e-6 of a
 * face are skipped.  Spot checks with hand-computed points tie the rotation
 * senses to API.md's words rather than to the test's matrices.
 */
#include "space.h"

static void coords(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_R, p[0]);
    vlSet(VL_G, p[1]);
    vlSet(VL_B, p[2]);
    vlSet(VL_F, 1.);
}

typedef struct step {
    char kind;          /* s scale, t translate, r rotate, a flip axis, p flip plane */
    double x, y, z;
} step;

/* Issue the steps in the open object and compose the expected matrix. */
static sp_aff apply_steps(const step *st, int n)
{
    sp_aff m = sp_identity();
    for (int i = 0; i < n; i++) {
        sp_aff t = sp_identity();
        const step *s = &st[i];
        switch (s->kind) {
        case 's':
            vlScale(s->x, s->y, s->z);
            t = sp_diag(s->x, s->y, s->z);
            break;
        case 't':
            vlTranslate(s->x, s->y, s->z);
            t = sp_shift(s->x, s->y, s->z);
            break;
        case 'r': {
            vlRotate(s->x, s->y, s->z);
            /* about x, then y, then z */
            sp_aff rx = sp_rot(0, s->x), ry = sp_rot(1, s->y), rz = sp_rot(2, s->z);
            sp_aff yx = sp_mul(&ry, &rx);
            t = sp_mul(&rz, &yx);
            break;
        }
        case 'a':
            vlFlipAxis(s->x != 0, s->y != 0, s->z != 0);
            /* a half turn about an axis negates the two other coordinates */
            t = sp_diag((s->y != 0) != (s->z != 0) ? -1 : 1, (s->x != 0) != (s->z != 0) ? -1 : 1,
                        (s->x != 0) != (s->y != 0) ? -1 : 1);
            break;
        default:
            vlFlipPlane(s->x != 0, s->y != 0, s->z != 0);
            t = sp_diag(s->x != 0 ? -1 : 1, s->y != 0 ? -1 : 1, s->z != 0 ? -1 : 1);
            break;
        }
        assert_vlerror(ERR_OK);
        m = sp_mul(&t, &m);   /* world space: the new transform acts last */
    }
    return m;
}

/* Voxelise the object made by the steps and compare with the test's matrix. */
static void check_steps(const step *st, int n)
{
    const int dim[3] = {13, 12, 11};
    double lo[3], hi[3];
    vlInit();
    vlScene();
    vlObject();
    sp_aff m = apply_steps(st, n);
    vlFunction(VL_R | VL_G | VL_B | VL_F, coords, NULL);
    vlEnd();
    sp_cube_box(&m, lo, hi);
    for (int a = 0; a < 3; a++) {
        double g = 0.15 * (hi[a] - lo[a]);
        lo[a] -= g;
        hi[a] += g;
    }
    sp_voxelize(VL_R | VL_G | VL_B | VL_F, lo, hi, dim, "xf.vlb");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    int d[3], k, inside = 0, outside = 0;
    double *v = sp_read("xf.vlb", d, &k);
    assert_int_equal(k, 4);
    sp_aff inv = sp_inverse(&m);
    for (int z = 0; z < dim[2]; z++)
        for (int y = 0; y < dim[1]; y++)
            for (int x = 0; x < dim[0]; x++) {
                double w[3], u[3];
                const double *f = v + 4 * (x + dim[0] * (y + dim[1] * z));
                sp_grid_point(lo, hi, dim, x, y, z, w);
                sp_apply(&inv, w, u);
                int where = sp_where(u, 1e-6);
                if (where > 0) {
                    inside++;
                    for (int a = 0; a < 3; a++)
                        sp_near(f[a], u[a], 1e-9);
                    sp_near(f[3], 1, 0);
                } else if (where < 0) {
                    outside++;
                    for (int c = 0; c < 4; c++)
                        sp_near(f[c], 0, 0);
                }
            }
    /* the box around the object holds both kinds of point */
    assert_true(inside > 50);
    assert_true(outside > 50);
    free(v);
}

#define CHECK(...)                                                    \
    do {                                                              \
        const step st_[] = {__VA_ARGS__};                             \
        check_steps(st_, (int)(sizeof st_ / sizeof st_[0]));          \
    } while (0)

static void test_scale_then_translate(void **state)
{
    (void)state;
    CHECK({'s', 2, 3, 4}, {'t', 1, -2, 5});
}

static void test_translate_then_scale(void **state)
{
    (void)state;
    CHECK({'t', 1, -2, 5}, {'s', 2, 3, 4});
}

static void test_rotations(void **state)
{
    (void)state;
    CHECK({'r', 30, 0, 0});
    CHECK({'r', 0, 40, 0});
    CHECK({'r', 0, 0, 50});
    CHECK({'r', -25, 0, 0}, {'s', 3, 1, 2});
    /* one call: x, then y, then z */
    CHECK({'s', 2, 3, 4}, {'r', 20, 30, 40});
    /* two calls compose in call order (and differ from the single call) */
    CHECK({'s', 2, 3, 4}, {'r', 0, 0, 40}, {'r', 20, 0, 0});
}

static void test_flips(void **state)
{
    (void)state;
    CHECK({'s', 2, 3, 4}, {'a', 1, 0, 0});
    CHECK({'s', 2, 3, 4}, {'a', 0, 1, 0});
    CHECK({'s', 2, 3, 4}, {'a', 0, 0, 1});
    CHECK({'s', 2, 3, 4}, {'a', 1, 1, 0});
    CHECK({'s', 2, 3, 4}, {'p', 1, 0, 0});
    CHECK({'s', 2, 3, 4}, {'p', 0, 1, 0});
    CHECK({'s', 2, 3, 4}, {'p', 0, 0, 1});
    CHECK({'s', 2, 3, 4}, {'p', 1, 0, 1});
    CHECK({'t', 1, 2, 3}, {'a', 0, 1, 0}, {'t', 5, 0, 0});
}

static void test_compositions(void **state)
{
    (void)state;
    CHECK({'s', 3, 1, 2}, {'r', 0, 0, 30}, {'t', 4, 5, 6}, {'p', 0, 1, 0});
    CHECK({'t', -0.5, -0.5, -0.5}, {'r', 10, 20, 30}, {'s', 5, 6, 7}, {'a', 0, 0, 1},
          {'t', 1, 1, 1});
}

/* Hand-computed points: u's world image w, from API.md's words alone. */
typedef struct spot {
    step st[2];
    int n;
    double u[3], w[3];
} spot;

static void test_spot_points(void **state)
{
    (void)state;
    static const spot spots[] = {
        /* a positive turn about z takes +x towards +y: (x,y,z) -> (-y,x,z) */
        {{{'r', 0, 0, 90}}, 1, {.75, .25, .5}, {-.25, .75, .5}},
        /* about x takes +y towards +z: (x,y,z) -> (x,-z,y) */
        {{{'r', 90, 0, 0}}, 1, {.5, .25, .75}, {.5, -.75, .25}},
        /* about y takes +z towards +x: (x,y,z) -> (z,y,-x) */
        {{{'r', 0, 90, 0}}, 1, {.25, .5, .75}, {.75, .5, -.25}},
        /* scale then translate moves the scaled object ... */
        {{{'s', 2, 2, 2}, {'t', 1, 0, 0}}, 2, {.5, .5, .5}, {2, 1, 1}},
        /* ... translate then scale scales the offset too */
        {{{'t', 1, 0, 0}, {'s', 2, 2, 2}}, 2, {.5, .5, .5}, {3, 1, 1}},
        /* half turn about y: (x,y,z) -> (-x,y,-z) */
        {{{'a', 0, 1, 0}}, 1, {.25, .5, .75}, {-.25, .5, -.75}},
        /* mirror in the xy-plane: z negated */
        {{{'p', 0, 0, 1}}, 1, {.25, .5, .75}, {.25, .5, -.75}},
    };
    const int n = (int)(sizeof spots / sizeof spots[0]);
    for (int i = 0; i < n; i++) {
        vlInit();
        vlScene();
        vlObject();
        apply_steps(spots[i].st, spots[i].n);
        vlFunction(VL_R | VL_G | VL_B | VL_F, coords, NULL);
        vlEnd();
        sp_probe(VL_R | VL_G | VL_B | VL_F, &spots[i].w, 1, "spot");
        vlEnd();
        assert_vlerror(ERR_OK);
        vlEnd();
        double f[4];
        sp_probe_read("spot", 0, 4, f);
        for (int a = 0; a < 3; a++)
            sp_near(f[a], spots[i].u[a], 1e-12);
        sp_near(f[3], 1, 0);
    }
}

static void test_bad_scale(void **state)
{
    (void)state;
    vlInit();
    vlScene();
    vlObject();
    vlScale(1, 0, 1);
    assert_vlerror(ERR_BADPARAMS);
    vlScale(-1, 1, 1);
    assert_vlerror(ERR_BADPARAMS);
    vlEnd();
    vlEnd();
    vlEnd();
    vlInit();
    vlScene();
    vlScale(1, 1, 1);   /* scope 3 only */
    assert_vlerror(ERR_OUTSIDESCOPE);
    vlEnd();
    vlEnd();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scale_then_translate), cmocka_unit_test(test_translate_then_scale),
        cmocka_unit_test(test_rotations),            cmocka_unit_test(test_flips),
        cmocka_unit_test(test_compositions),         cmocka_unit_test(test_spot_points),
        cmocka_unit_test(test_bad_scale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
