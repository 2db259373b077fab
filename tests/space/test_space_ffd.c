/*
 * test_space_ffd.c - vlFreeForm: the tri-cubic Bezier deformation and its
 * inverse (model/ffd.c), through the API and directly.
 *
 * The test evaluates B(u) itself (Bernstein polynomials written out here),
 * probes the field at the world point S B(u) and expects the undeformed
 * point u, which the field function stores in R, G, B.  Tolerances: 1e-9
 * for the identity (Newton converges in one step on an affine map), 1e-8
 * in u elsewhere (the inverse is accepted at a residual of 1e-9 of the
 * deformed box, and |dB/du| >= .4 on these nets); for a folded net, where u
 * is not unique, B(returned u) must be the probed point to 1e-8 and the
 * solution must be the first in cell order (the smallest x here).
 */
#include "space.h"

#include "model/eval.h"
#include "util/util.h"

typedef double sp_net[4][4][4][3];

static double bern(int i, double t)
{
    static const double binom[4] = {1, 3, 3, 1};
    return binom[i] * pow(t, i) * pow(1 - t, 3 - i);
}

static void bezier(sp_net c, const double u[3], double q[3])
{
    q[0] = q[1] = q[2] = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                double w = bern(i, u[0]) * bern(j, u[1]) * bern(k, u[2]);
                for (int a = 0; a < 3; a++)
                    q[a] += w * c[i][j][k][a];
            }
}

static void net_identity(sp_net c)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                c[i][j][k][0] = i / 3.0;
                c[i][j][k][1] = j / 3.0;
                c[i][j][k][2] = k / 3.0;
            }
}

/* a smooth one-to-one bend: x leans with y^2 (out of the unit domain, up to
 * 1.3), y sags in the middle of x, z shears with x y */
static void net_bend(sp_net c)
{
    net_identity(c);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                double x = i / 3.0, y = j / 3.0;
                c[i][j][k][0] += .3 * y * y;
                c[i][j][k][1] -= .4 * x * (1 - x);
                c[i][j][k][2] += .1 * x * y;
            }
}

/* folded along x: the control x of i = 0..3 is 0, 1.2, -.2, 1, so B_x(u)
 * rises, falls back and rises again (dB_x/du = -.3 at u = .5) */
static void net_fold(sp_net c)
{
    static const double xs[4] = {0, 1.2, -.2, 1};
    net_identity(c);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++)
                c[i][j][k][0] = xs[i];
}

static void coords(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_R, p[0]);
    vlSet(VL_G, p[1]);
    vlSet(VL_B, p[2]);
    vlSet(VL_F, 1.);
}

#define ALL (VL_R | VL_G | VL_B | VL_F)

/* An object scaled by S, deformed by the nets in call order, probed at the
 * given world points; out receives R, G, B, F. */
static void probe_ffd(sp_net *nets, int n_nets, int cells, const double S[3],
                      const double (*w)[3], int n, double (*out)[4])
{
    vlInit();
    vlScene();
    vlObject();
    vlScale(S[0], S[1], S[2]);
    vlFunction(ALL, coords, NULL);
    for (int i = 0; i < n_nets; i++) {
        vlFreeForm((vlvector(*)[4][4])nets[i], cells);
        assert_vlerror(ERR_OK);
    }
    vlEnd();
    assert_vlerror(ERR_OK);
    sp_probe(ALL, w, n, "ffd");
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    for (int i = 0; i < n; i++)
        sp_probe_read("ffd", i, 4, out[i]);
}

/* the lattice of u probed: 4^3 interior points and the 8 corners */
#define NU 72
static void lattice(double u[NU][3])
{
    const double t[4] = {.07, .38, .61, .93};
    for (int i = 0; i < 64; i++) {
        u[i][0] = t[i % 4];
        u[i][1] = t[(i / 4) % 4];
        u[i][2] = t[i / 16];
    }
    for (int i = 0; i < 8; i++) {
        u[64 + i][0] = i & 1;
        u[64 + i][1] = (i >> 1) & 1;
        u[64 + i][2] = (i >> 2) & 1;
    }
}

static void check_inverse(sp_net *nets, int n_nets, int cells, const double S[3], double tol)
{
    double u[NU][3], w[NU][3], f[NU][4];
    lattice(u);
    for (int i = 0; i < NU; i++) {
        double q[3], r[3];
        memcpy(q, u[i], sizeof q);
        for (int m = 0; m < n_nets; m++) {   /* the first call deforms first */
            bezier(nets[m], q, r);
            memcpy(q, r, sizeof q);
        }
        for (int a = 0; a < 3; a++)
            w[i][a] = S[a] * q[a];
    }
    probe_ffd(nets, n_nets, cells, S, (const double (*)[3])w, NU, f);
    for (int i = 0; i < NU; i++) {
        sp_near(f[i][3], 1, 0);
        for (int a = 0; a < 3; a++)
            sp_near(f[i][a], u[i][a], tol);
    }
}

static void test_identity(void **state)
{
    (void)state;
    static sp_net id;
    const double S[3] = {2, 3, 4};
    net_identity(id);
    check_inverse(&id, 1, 4, S, 1e-9);
    check_inverse(&id, 1, 1, S, 1e-9);
}

static void test_bend_moves_known_points(void **state)
{
    (void)state;
    static sp_net bend;
    const double S[3] = {10, 10, 10};
    net_bend(bend);
    check_inverse(&bend, 1, 8, S, 1e-8);
    check_inverse(&bend, 1, 1, S, 1e-8);     /* few cells: still exact */
    check_inverse(&bend, 1, 500, S, 1e-8);   /* many: no harm */
    /* a known point, by hand: B(1, 1, u_z) = (1.3, 1, u_z + .1) */
    const double w[1][3] = {{13, 10, 6}};
    double f[1][4];
    probe_ffd(&bend, 1, 8, S, w, 1, f);
    sp_near(f[0][0], 1, 1e-8);
    sp_near(f[0][1], 1, 1e-8);
    sp_near(f[0][2], .5, 1e-8);
}

static void test_outside_deformed_domain(void **state)
{
    (void)state;
    static sp_net bend;
    const double S[3] = {1, 1, 1};
    net_bend(bend);
    /* B extended past the domain: points just outside the deformed volume */
    const double u[4][3] = {{1.05, .5, .5}, {-.05, .5, .5}, {.5, 1.05, .5}, {.5, .5, -.05}};
    double w[4][3], f[4][4];
    for (int i = 0; i < 4; i++)
        bezier(bend, u[i], w[i]);
    probe_ffd(&bend, 1, 8, S, (const double (*)[3])w, 4, f);
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 4; c++)
            sp_near(f[i][c], 0, 0);
}

static void test_two_deformations_compose_in_order(void **state)
{
    (void)state;
    static sp_net nets[2];
    const double S[3] = {4, 4, 4};
    /* first squeeze x into [.2, .8] (affine, as a Bezier net), then bend */
    net_identity(nets[0]);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++)
                nets[0][i][j][k][0] = .2 + .6 * i / 3.0;
    net_bend(nets[1]);
    check_inverse(nets, 2, 6, S, 1e-8);
}

static void test_folded_takes_first_cell(void **state)
{
    (void)state;
    static sp_net fold;
    const double S[3] = {1, 1, 1};
    net_fold(fold);
    double u[6][3] = {{.2, .3, .4}, {.5, .5, .5}, {.8, .6, .2}, {.35, .9, .9}, {.65, .1, .1},
                      {.95, .5, .5}};
    double w[6][3], f[6][4];
    for (int i = 0; i < 6; i++)
        bezier(fold, u[i], w[i]);
    probe_ffd(&fold, 1, 8, S, (const double (*)[3])w, 6, f);
    for (int i = 0; i < 6; i++) {
        double back[3], got[3] = {f[i][0], f[i][1], f[i][2]};
        sp_near(f[i][3], 1, 0);
        bezier(fold, got, back);
        for (int a = 0; a < 3; a++)
            sp_near(back[a], w[i][a], 1e-8);
        /* y and z are not folded; x is the smallest root of B_x(x) = w_x */
        sp_near(got[1], u[i][1], 1e-8);
        sp_near(got[2], u[i][2], 1e-8);
        double probe[3] = {0, 0, 0}, smallest = -1, prev = 0;
        for (int s = 0; s <= 100000 && smallest < 0; s++) {
            probe[0] = s / 100000.0;
            double v[3];
            bezier(fold, probe, v);
            double g = v[0] - w[i][0];
            if (s > 0 && (g == 0 || (g > 0) != (prev > 0)))
                smallest = probe[0];
            prev = g;
        }
        assert_true(smallest >= 0);
        sp_near(got[0], smallest, 2e-5);
    }
}

static void test_errors(void **state)
{
    (void)state;
    static sp_net id;
    net_identity(id);
    vlInit();
    vlScene();
    vlObject();
    vlFreeForm((vlvector(*)[4][4])id, 0);
    assert_vlerror(ERR_BADPARAMS);
    vlFreeForm((vlvector(*)[4][4])id, -3);
    assert_vlerror(ERR_BADPARAMS);
    vlFreeForm(NULL, 4);
    assert_vlerror(ERR_BADPARAMS);
    vlEnd();
    vlFreeForm((vlvector(*)[4][4])id, 4);   /* scope 3 */
    assert_vlerror(ERR_OUTSIDESCOPE);
    vlEnd();
    vlEnd();
}

/* ---- ffd.c directly ------------------------------------------------------------- */

static double lcg(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (*s >> 8) / 16777216.0;
}

/* identity nets moved at random by up to `amp` per coordinate */
static void net_random(vls_ffd *d, unsigned seed, double amp, int cells)
{
    memset(d, 0, sizeof *d);
    for (int i = 0; i < 64; i++) {
        const int ijk[3] = {i / 16, (i / 4) % 4, i % 4};
        for (int a = 0; a < 3; a++)
            d->c[ijk[0]][ijk[1]][ijk[2]][a] = ijk[a] / 3.0 + amp * (2 * lcg(&seed) - 1);
    }
    d->cells = cells;
}

static void test_direct_round_trip(void **state)
{
    (void)state;
    for (unsigned seed = 1; seed <= 20; seed++) {
        vls_ffd d;
        net_random(&d, seed, .08, 1 + (int)(seed % 9));
        assert_true(vlp_ffd_prepare(&d));
        assert_non_null(d.grid);
        unsigned s = seed * 77;
        for (int t = 0; t < 200; t++) {
            double u[3] = {lcg(&s), lcg(&s), lcg(&s)}, q[3], back[3], mine[3];
            vlp_ffd_eval(&d, u, q);
            bezier(d.c, u, mine);
            for (int a = 0; a < 3; a++)
                sp_near(q[a], mine[a], 1e-12);
            long before = vl_alloc_count();
            assert_true(vlp_ffd_invert(&d, q, back));
            assert_int_equal(vl_alloc_count(), before);   /* no allocation */
            for (int a = 0; a < 3; a++)
                sp_near(back[a], u[a], 1e-8);
            /* in place, as the evaluator calls it */
            assert_true(vlp_ffd_invert(&d, q, q));
            for (int a = 0; a < 3; a++)
                sp_near(q[a], u[a], 1e-8);
        }
        const double far[3] = {2, .5, .5};
        double u[3];
        assert_false(vlp_ffd_invert(&d, far, u));
        vlp_ffd_release(&d);
        assert_null(d.grid);
        vlp_ffd_release(&d);   /* twice: harmless */
    }
}

static void test_direct_flat(void **state)
{
    (void)state;
    vls_ffd d;
    net_random(&d, 5, 0, 4);
    for (int i = 0; i < 64; i++)
        d.c[i / 16][(i / 4) % 4][i % 4][2] = .5;   /* no depth at all */
    assert_true(vlp_ffd_prepare(&d));
    const double q[3] = {.5, .5, .5}, off[3] = {.5, .5, .6};
    double u[3];
    /* a volume of no thickness holds no sample, without dividing by zero */
    assert_false(vlp_ffd_invert(&d, q, u));
    assert_false(vlp_ffd_invert(&d, off, u));
    vlp_ffd_release(&d);
}

typedef struct par_job {
    const vls_ffd *d;
    double u[64][3], got[64][3];
    int ok[64];
} par_job;

static void par_item(void *ctx, int item)
{
    par_job *j = ctx;
    double q[3];
    vlp_ffd_eval(j->d, j->u[item], q);
    j->ok[item] = vlp_ffd_invert(j->d, q, j->got[item]);
}

static void test_direct_threads(void **state)
{
    (void)state;
    static par_job j;
    vls_ffd d;
    net_random(&d, 99, .1, 6);
    assert_true(vlp_ffd_prepare(&d));
    unsigned s = 3;
    for (int i = 0; i < 64; i++)
        for (int a = 0; a < 3; a++)
            j.u[i][a] = lcg(&s);
    j.d = &d;
    vl_parallel_for(64, 4, par_item, &j);
    for (int i = 0; i < 64; i++) {
        assert_true(j.ok[i]);
        for (int a = 0; a < 3; a++)
            sp_near(j.got[i][a], j.u[i][a], 1e-8);
    }
    vlp_ffd_release(&d);
}

static void test_direct_out_of_memory(void **state)
{
    (void)state;
    vls_ffd d;
    net_random(&d, 7, .05, 4);
    for (long n = 1; n <= 6; n++) {
        vl_alloc_fail_at(n);
        int ok = vlp_ffd_prepare(&d);
        vl_alloc_fail_at(0);
        if (ok) {
            assert_non_null(d.grid);
            vlp_ffd_release(&d);
            break;
        }
        assert_null(d.grid);   /* a failure leaves nothing behind */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identity),
        cmocka_unit_test(test_bend_moves_known_points),
        cmocka_unit_test(test_outside_deformed_domain),
        cmocka_unit_test(test_two_deformations_compose_in_order),
        cmocka_unit_test(test_folded_takes_first_cell),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_direct_round_trip),
        cmocka_unit_test(test_direct_flat),
        cmocka_unit_test(test_direct_threads),
        cmocka_unit_test(test_direct_out_of_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
