/*
 * test_model_texture.c - vlTexture through the API: each of the nine projections
 * of a small PGM image (written here), and the first z slice of a volume,
 * voxelised and read back against the projections documented at the top
 * of src/model/sweep.c:
 *
 *   planes       X1 (u = 1-z, v = y), X2 (z, y), Y1 (x, 1-z), Y2 (x, z),
 *                Z1 (x, y), Z2 (1-x, y)
 *   cylindrical  u = 1/2 + atan2(dx, -dz)/2pi, v = y
 *   spherical    the same u, v = 1/2 + asin(dy/|d|)/pi
 *   box          the face of the largest |d| component (ties: x, y, z),
 *                an atlas 3 cells across and 2 down (top: X1 Z1 X2,
 *                bottom: Z2 Y1 Y2), kept half a texel inside each cell
 *
 * with d = p - (1/2,1/2,1/2), row 0 of the image file at v = 1 (API.md
 * semantics 12), the nearest-neighbour filter and normalisation by the
 * PGM's maxval.  The image is random, so every texel is told apart from
 * its neighbours: a wrong axis, mirror or cell shows.  Points whose (u, v)
 * fall within 1e-7 texels of a texel edge are skipped (either texel would
 * do); at least 60 % of the points of each projection are checked.
 * Comparisons are exact (tolerance 1e-12 for the normalised values).
 */
#include "model_util.h"

#define PI 3.14159265358979323846
#define W 9
#define H 6
#define N 8                                           /* points a side: i/7 */

static unsigned char pix[W * H];                      /* row 0 the top */

static void plane_uv(vlenum face, const double q[3], double *u, double *v)
{
    switch (face) {
    case VL_PLANEX1: *u = 1 - q[2], *v = q[1]; break;
    case VL_PLANEX2: *u = q[2], *v = q[1]; break;
    case VL_PLANEY1: *u = q[0], *v = 1 - q[2]; break;
    case VL_PLANEY2: *u = q[0], *v = q[2]; break;
    case VL_PLANEZ1: *u = q[0], *v = q[1]; break;
    default: *u = 1 - q[0], *v = q[1]; break;
    }
}

/* (u, v) of projection `type` at p */
static void project(vlenum type, const double p[3], int w, int h, double *u, double *v)
{
    double d[3] = {p[0] - 0.5, p[1] - 0.5, p[2] - 0.5};
    double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    switch (type) {
    case VL_SPHERICAL:
        *u = 0.5 + atan2(d[0], -d[2]) / (2 * PI);
        *v = r > 0 ? 0.5 + asin(d[1] / r) / PI : 0.5;
        return;
    case VL_CYLINDRICAL:
        *u = 0.5 + atan2(d[0], -d[2]) / (2 * PI);
        *v = p[1];
        return;
    case VL_BOX: {
        int a = 0;
        if (fabs(d[1]) > fabs(d[a])) a = 1;
        if (fabs(d[2]) > fabs(d[a])) a = 2;
        vlenum face = (vlenum)(VL_PLANEX1 + 2 * a + (d[a] > 0));
        double q[3], uf, vf;
        for (int i = 0; i < 3; i++)
            q[i] = 0.5 + d[i] * 0.5 / fabs(d[a]);
        plane_uv(face, q, &uf, &vf);
        /* the atlas: top half X1 Z1 X2, bottom half Z2 Y1 Y2 */
        int col, row;
        switch (face) {
        case VL_PLANEX1: col = 0, row = 1; break;
        case VL_PLANEZ1: col = 1, row = 1; break;
        case VL_PLANEX2: col = 2, row = 1; break;
        case VL_PLANEZ2: col = 0, row = 0; break;
        case VL_PLANEY1: col = 1, row = 0; break;
        default: col = 2, row = 0; break;
        }
        *u = mu_clamp((col + uf) / 3, col / 3.0 + 0.5 / w, (col + 1) / 3.0 - 0.5 / w);
        *v = mu_clamp((row + vf) / 2, row / 2.0 + 0.5 / h, (row + 1) / 2.0 - 0.5 / h);
        return;
    }
    default:
        plane_uv(type, p, u, v);
        return;
    }
}

/* whether t (in texels) is within 1e-7 of an inner texel edge */
static int on_edge(double t, int n)
{
    double m = floor(t + 0.5);
    return m > 0 && m < n && fabs(t - m) < 1e-7;
}

/* the image's value at (u, v), nearest texel, normalised; 0 outside */
static double image_at(double u, double v)
{
    if (!(u >= 0 && u <= 1 && v >= 0 && v <= 1))
        return 0;
    int c = (int)(u * W), j = (int)(v * H);
    c = c > W - 1 ? W - 1 : c;
    j = j > H - 1 ? H - 1 : j;
    return pix[(H - 1 - j) * W + c] / 255.0;
}

static void test_projections(void **state)
{
    (void)state;
    uint32_t seed = 2024;
    for (int i = 0; i < W * H; i++)
        pix[i] = (unsigned char)(256 * mu_rnd(&seed));
    const char *img = vlt_path("tex.pgm"), *out = vlt_path("tex.vlb");
    mu_write_pgm(img, W, H, pix);
    /* one field per projection, in field-bit order */
    static const vlenum types[9] = {VL_SPHERICAL, VL_CYLINDRICAL, VL_BOX, VL_PLANEX1, VL_PLANEX2,
                                    VL_PLANEY1, VL_PLANEY2, VL_PLANEZ1, VL_PLANEZ2};
    static const char *names[9] = {"spherical", "cylindrical", "box", "planex1", "planex2",
                                   "planey1", "planey2", "planez1", "planez2"};

    mu_begin();
    vlLoad(1, (char *)img);
    assert_vlerror(ERR_OK);
    mu_vox_unit(VLS_ALLFIELDS & ~VL_F, N, out);
    vlObject();
    vlInterpolationType(VL_NN, 0, 0);
    for (int t = 0; t < 9; t++) {
        vlTexture(1 << t, types[t], 1, VL_TRUE);
        assert_vlerror(ERR_OK);
    }
    vlTexture(VL_F, 0, 1, VL_TRUE);
    assert_vlerror(ERR_BADPARAMS);
    vlTexture(VL_F, VL_PLANEZ2 + 1, 1, VL_TRUE);
    assert_vlerror(ERR_BADPARAMS);
    vlTexture(VL_F, VL_BOX, 2, VL_TRUE);
    assert_vlerror(ERR_BADID);
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    assert_int_equal(r.k, 9);
    for (int t = 0; t < 9; t++) {
        int checked = 0;
        for (int k = 0; k < N; k++)
            for (int j = 0; j < N; j++)
                for (int i = 0; i < N; i++) {
                    double p[3] = {mu_coord(0, 1, N, i), mu_coord(0, 1, N, j), mu_coord(0, 1, N, k)}, u, v;
                    project(types[t], p, W, H, &u, &v);
                    if (on_edge(u * W, W) || on_edge(v * H, H))
                        continue;
                    checked++;
                    MU_NEAR(mu_at(&r, i, j, k, t), image_at(u, v), 1e-12, "%s, p (%g %g %g), uv (%g %g)",
                            names[t], p[0], p[1], p[2], u, v);
                }
        if (checked < N * N * N * 6 / 10) {
            print_error("%s: only %d points checked\n", names[t], checked);
            fail();
        }
    }
    mu_vlb_free(&r);
}

static void test_volume_slice(void **state)
{
    (void)state;
    /* 5 x 4 x 3 doubles: 100 k plus noise, so a slice other than 0 shows */
    int dim[3] = {5, 4, 3};
    double v[60];
    uint32_t seed = 77;
    for (int n = 0; n < 60; n++)
        v[n] = 100 * (n / 20) + 10 * mu_rnd(&seed);
    const char *ds = vlt_path("texvol.vlb"), *out = vlt_path("texvol_out.vlb");
    mu_write_vlb(ds, dim, 1, VL_DOUBLE, v, NULL);
    mu_begin();
    vlLoad(1, (char *)ds);
    mu_vox_unit(VL_O | VL_F, N, out);
    vlObject();
    vlInterpolationType(VL_NN, 0, 0);
    vlTexture(VL_F, VL_PLANEZ1, 1, VL_FALSE);
    vlInterpolationType(VL_LINEAR, 0, 0);
    vlTexture(VL_O, VL_PLANEY2, 1, VL_FALSE);         /* the slice's linear interpolant */
    vlEnd();
    mu_finish();

    mu_vlb r;
    mu_vlb_read(out, &r);
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double p[3] = {mu_coord(0, 1, N, i), mu_coord(0, 1, N, j), mu_coord(0, 1, N, k)};
                /* Z1: (u, v) = (x, y); a volume's rows are not flipped */
                int c = (int)(p[0] * 5), rr = (int)(p[1] * 4);
                c = c > 4 ? 4 : c;
                rr = rr > 3 ? 3 : rr;
                MU_NEAR(mu_at(&r, i, j, k, 1), v[rr * 5 + c], 0, "planez1 NN, p (%g %g %g)", p[0], p[1], p[2]);
                /* Y2: (u, v) = (x, z), bilinear in slice 0 */
                double x = mu_clamp(p[0] * 5 - 0.5, 0, 4), y = mu_clamp(p[2] * 4 - 0.5, 0, 3);
                int x0 = x >= 4 ? 3 : (int)x, y0 = y >= 3 ? 2 : (int)y;
                double tx = x - x0, ty = y - y0;
                double want = (1 - ty) * ((1 - tx) * v[y0 * 5 + x0] + tx * v[y0 * 5 + x0 + 1])
                              + ty * ((1 - tx) * v[(y0 + 1) * 5 + x0] + tx * v[(y0 + 1) * 5 + x0 + 1]);
                MU_NEAR(mu_at(&r, i, j, k, 0), want, 1e-9, "planey2 linear, p (%g %g %g)", p[0], p[1], p[2]);
            }
    mu_vlb_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_projections, mu_reset),
        cmocka_unit_test_teardown(test_volume_slice, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
