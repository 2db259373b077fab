/*
 * test_space_graph.c - scene graphs: a parent's box bounds its children
 * (API.md semantics 1), children are indexed from 0 (vlChildHit,
 * vlChildField, vlChildCount), and constructive operators written as field
 * functions (union, intersection, difference, the chapter's blobby
 * operator of figure 8.11).
 *
 * Expected values come from the test's own matrices: a child's object
 * point is its world point through the inverse of the transforms the test
 * composed, and a sphere's field is computed from vlu.h's definition.
 * Tolerance 1e-9 absolute (double voxels); grid points within 1e-6 of a
 * face of any box involved are skipped.
 */
#include "space.h"

#include "vlu.h"

/* ---- a parent's box bounds its children ---------------------------------- */

static void parent_marks(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    int hits = 0, mask = 0;
    for (int i = 0; i < vlChildCount(); i++)
        if (vlChildHit(i)) {
            hits++;
            mask |= 1 << i;
        }
    vlSet(VL_F, 1.);
    vlSet(VL_R, hits);
    vlSet(VL_G, vlChildCount());
    vlSet(VL_B, mask);
}

/* Parent P with children A and B, then the parent's own transform `pm`
 * (called after the children: it still moves them). */
static void check_bounds(const sp_aff *pm, double rot_z)
{
    const sp_aff ma = sp_diag(2, 1, 1);
    sp_aff sb = sp_diag(1, 1.5, 1), tb = sp_shift(3, 2, 1);
    const sp_aff mb = sp_mul(&tb, &sb);
    vlInit();
    vlScene();
    vlObject();
    vlObject();
    vlScale(2, 1, 1);
    vlSet(VL_F, 1.);
    vlEnd();
    vlObject();
    vlScale(1, 1.5, 1);
    vlTranslate(3, 2, 1);
    vlSet(VL_F, 1.);
    vlEnd();
    vlFunction(VL_F | VL_R | VL_G | VL_B, parent_marks, NULL);
    vlRotate(0, 0, rot_z);
    vlTranslate(pm->t[0], pm->t[1], pm->t[2]);
    vlEnd();

    /* in the parent's frame the children's box is [0,4] x [0,3.5] x [0,2] */
    sp_aff rz = sp_rot(2, rot_z), t = sp_shift(pm->t[0], pm->t[1], pm->t[2]);
    sp_aff outer = sp_mul(&t, &rz);
    sp_aff box = sp_diag(4, 3.5, 2);
    sp_aff mp = sp_mul(&outer, &box);
    sp_aff wa = sp_mul(&outer, &ma), wb = sp_mul(&outer, &mb);
    sp_aff ip = sp_inverse(&mp), ia = sp_inverse(&wa), ib = sp_inverse(&wb);
    double lo[3], hi[3];
    sp_cube_box(&mp, lo, hi);
    for (int a = 0; a < 3; a++) {
        lo[a] -= 1;
        hi[a] += 1;
    }
    const int dim[3] = {17, 15, 9};
    sp_voxelize(VL_F | VL_R | VL_G | VL_B, lo, hi, dim, "bounds.vlb");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    int d[3], k, in = 0, out = 0, both = 0, neither = 0;
    double *v = sp_read("bounds.vlb", d, &k);
    assert_int_equal(k, 4);   /* channels R G B F */
    for (int z = 0; z < dim[2]; z++)
        for (int y = 0; y < dim[1]; y++)
            for (int x = 0; x < dim[0]; x++) {
                double w[3], u[3], ua[3], ub[3];
                const double *f = v + 4 * (x + dim[0] * (y + dim[1] * z));
                sp_grid_point(lo, hi, dim, x, y, z, w);
                sp_apply(&ip, w, u);
                sp_apply(&ia, w, ua);
                sp_apply(&ib, w, ub);
                int wp = sp_where(u, 1e-6), wa_ = sp_where(ua, 1e-6), wb_ = sp_where(ub, 1e-6);
                if (wp == 0 || wa_ == 0 || wb_ == 0)
                    continue;
                if (wp < 0) {
                    /* outside the parent: nothing, and no child is there */
                    out++;
                    assert_true(wa_ < 0 && wb_ < 0);
                    for (int c = 0; c < 4; c++)
                        sp_near(f[c], 0, 0);
                    continue;
                }
                in++;
                int mask = (wa_ > 0) | (wb_ > 0) << 1;
                both += mask == 3;
                neither += mask == 0;
                sp_near(f[3], 1, 0);
                sp_near(f[0], (wa_ > 0) + (wb_ > 0), 0);
                sp_near(f[1], 2, 0);
                sp_near(f[2], mask, 0);
            }
    assert_true(in > 100 && out > 100 && neither > 10);
    assert_int_equal(both, 0);   /* A and B do not overlap */
    free(v);
}

static void test_parent_bounds_children(void **state)
{
    (void)state;
    sp_aff none = sp_identity(), moved = sp_shift(10, -3, 2);
    check_bounds(&none, 0);
    check_bounds(&moved, 0);
    check_bounds(&moved, 35);   /* the parent's turn turns its children too */
}

/* ---- indices from 0, and the error cases ------------------------------------ */

static void child_own(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlSet(VL_G, vlChildCount());   /* a leaf has no children */
}

static void parent_reads(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    int flags = 0;
    if (vlChildHit(2) == VL_FALSE && vlError() == ERR_BADPARAMS)
        flags |= 1;
    if (vlChildHit(-1) == VL_FALSE && vlError() == ERR_BADPARAMS)
        flags |= 2;
    if (vlChildField(VL_F, 2) == 0 && vlError() == ERR_BADPARAMS)
        flags |= 4;
    if (vlChildField(VL_F | VL_O, 0) == 0 && vlError() == ERR_BADPARAMS)
        flags |= 8;
    if (vlChildCount() == 2 && vlError() == ERR_OK)
        flags |= 16;
    vlSet(VL_KA, flags);
    vlSet(VL_R, vlChildHit(0) ? vlChildField(VL_F, 0) : -1);
    vlSet(VL_G, vlChildHit(1) ? vlChildField(VL_F, 1) : -1);
    vlSet(VL_B, vlChildHit(0) ? vlChildField(VL_G, 0) : -1);
}

static void test_children_from_zero(void **state)
{
    (void)state;
    vlInit();
    vlScene();
    vlObject();
    vlObject();                    /* child 0: [0,2] x [0,1] x [0,1] */
    vlScale(2, 1, 1);
    vlSet(VL_F, 10.);
    vlFunction(VL_G, child_own, NULL);
    vlEnd();
    vlObject();                    /* child 1: [1,3] x [0,1] x [0,1] */
    vlScale(2, 1, 1);
    vlTranslate(1, 0, 0);
    vlSet(VL_F, 20.);
    vlEnd();
    vlFunction(VL_R | VL_G | VL_B | VL_KA, parent_reads, NULL);
    vlEnd();
    const double pts[3][3] = {{.5, .5, .5}, {1.5, .5, .5}, {2.5, .5, .5}};
    sp_probe(VL_R | VL_G | VL_B | VL_KA, pts, 3, "kid");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    const double want[3][4] = {{10, -1, 0, 31}, {10, 20, 0, 31}, {-1, 20, -1, 31}};
    for (int i = 0; i < 3; i++) {
        double f[4];
        sp_probe_read("kid", i, 4, f);
        for (int c = 0; c < 4; c++)
            sp_near(f[c], want[i][c], 0);
    }
}

/* ---- constructive operators ----------------------------------------------------- */

static double blend(double f) { return f <= 0 ? 0 : f >= 1 ? 1 : f * f * (3 - 2 * f); }

/* R union (max), G intersection of children 0 and 1 (min), B difference
 * 0 - 1 (min(f0, -f1)), KA blobby over every child (figure 8.11);
 * -1 where the children an operator needs are not there. */
static void csg(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    double uni = -1, sum = 0;
    int any = 0;
    for (int i = 0; i < vlChildCount(); i++)
        if (vlChildHit(i)) {
            double f = vlChildField(VL_F, i);
            uni = any ? fmax(uni, f) : f;
            any = 1;
            sum += blend(f);
        }
    int h0 = vlChildHit(0), h1 = vlChildHit(1);
    double f0 = h0 ? vlChildField(VL_F, 0) : 0, f1 = h1 ? vlChildField(VL_F, 1) : 0;
    vlSet(VL_R, uni);
    vlSet(VL_G, h0 && h1 ? fmin(f0, f1) : -1);
    vlSet(VL_B, h0 ? (h1 ? fmin(f0, -f1) : f0) : -1);
    vlSet(VL_KA, sum);
}

static void test_csg_operators(void **state)
{
    (void)state;
    /* three spheres (vluSphere, radius .5 of a unit domain scaled by 2) */
    const double off[3][3] = {{0, 0, 0}, {1, 0, 0}, {.5, 1, .3}};
    vlInit();
    vlScene();
    vlObject();
    for (int i = 0; i < 3; i++) {
        vlObject();
        vlScale(2, 2, 2);
        vlTranslate(off[i][0], off[i][1], off[i][2]);
        vlFunction(VL_F, vluSphere, NULL);
        vlEnd();
    }
    vlFunction(VL_R | VL_G | VL_B | VL_KA, csg, NULL);
    vlEnd();
    const double lo[3] = {0, 0, 0}, hi[3] = {3, 3, 2.3};
    const int dim[3] = {16, 16, 12};
    sp_voxelize(VL_R | VL_G | VL_B | VL_KA, lo, hi, dim, "csg.vlb");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();

    int d[3], k, checked = 0, overlap = 0;
    double *v = sp_read("csg.vlb", d, &k);
    assert_int_equal(k, 4);
    for (int z = 0; z < dim[2]; z++)
        for (int y = 0; y < dim[1]; y++)
            for (int x = 0; x < dim[0]; x++) {
                double w[3], f[3];
                int where[3], skip = 0;
                sp_grid_point(lo, hi, dim, x, y, z, w);
                for (int i = 0; i < 3; i++) {
                    double u[3], r2 = 0;
                    for (int a = 0; a < 3; a++) {
                        u[a] = (w[a] - off[i][a]) / 2;
                        r2 += (u[a] - .5) * (u[a] - .5);
                    }
                    where[i] = sp_where(u, 1e-6);
                    skip |= where[i] == 0;
                    f[i] = 1 - sqrt(r2) / .5;   /* vlu.h: 1 - |p - centre| / radius */
                }
                if (skip || (where[0] < 0 && where[1] < 0 && where[2] < 0))
                    continue;
                const double *got = v + 4 * (x + dim[0] * (y + dim[1] * z));
                double uni = -1, sum = 0;
                int any = 0;
                for (int i = 0; i < 3; i++)
                    if (where[i] > 0) {
                        uni = any ? fmax(uni, f[i]) : f[i];
                        any = 1;
                        sum += blend(f[i]);
                    }
                int h0 = where[0] > 0, h1 = where[1] > 0;
                overlap += h0 && h1 && f[0] > 0 && f[1] > 0;
                sp_near(got[0], uni, 1e-9);
                sp_near(got[1], h0 && h1 ? fmin(f[0], f[1]) : -1, 1e-9);
                sp_near(got[2], h0 ? (h1 ? fmin(f[0], -f[1]) : f[0]) : -1, 1e-9);
                sp_near(got[3], sum, 1e-9);
                checked++;
            }
    assert_true(checked > 1000);
    assert_true(overlap > 20);   /* the spheres 0 and 1 do meet */
    free(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parent_bounds_children),
        cmocka_unit_test(test_children_from_zero),
        cmocka_unit_test(test_csg_operators),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
