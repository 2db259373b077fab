/*
 * test_model_lazy.c - lazy evaluation (API.md semantics 3): a sample
 * computes only what is needed, and the result equals running the whole
 * program.
 *
 *   through the API   a program whose opacity depends on a chain
 *                     (dataset -> vlMap -> field function) followed by
 *                     an unrelated field function that counts its calls:
 *                     voxelising VL_O alone gives the same opacity, bit
 *                     for bit, as voxelising every field, and equals the
 *                     chain computed here (tolerance 1e-12); voxelising
 *                     VL_O or VL_G alone never calls the counting function,
 *                     voxelising VL_R calls it once per point
 *   the evaluator     the renderer's two passes (vlp_eval_world for VL_O,
 *                     then vlp_eval_more for the rest) against one full
 *                     evaluation, bit for bit (fields and normal), for a
 *                     program whose second pass continues from the first
 *                     and one where it must start again
 *   a line            vlp_eval_line (the renderer's march) against
 *                     vlp_eval_world at each of its samples, bit for bit
 *                     (fields, normal, points, the first sample with
 *                     opacity), in a scaled object, for programs of field
 *                     functions, maps and constants; of a dataset; of
 *                     a function after vlEstimateNormal (whose secondary
 *                     points call the user again); of a normal function
 *                     adding to N; of a function reading a child's field;
 *                     of a function setting F from a dataset at some
 *                     samples only, its normal the dataset's gradient
 *                     there and central differences elsewhere (nothing a
 *                     sample leaves reaches the next); every callback starts
 *                     with its caller's error flag although the last one
 *                     left another, and the caller's flag is kept
 */
#include <stdatomic.h>

#include "model_util.h"
#include "model/eval.h"
#include "model/plan.h"
#include "model/sweep.h"

#define N 9

static atomic_int n_counted;

/* O from the chain: 0.5 KA + 0.1 F */
static void opacity(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlSet(VL_O, 0.5 * vlField(VL_KA) + 0.1 * vlField(VL_F));
}

static void counted(vlvector p, void *misc)
{
    (void)misc;
    atomic_fetch_add(&n_counted, 1);
    vlSet(VL_R, p[1]);
}

/* the dataset: 4 x 3 x 2 doubles, i + 2 j + 3 k; the ramp: F 0 -> 0, 6 -> 1 */
static double ds_value(int i, int j, int k) { return i + 2.0 * j + 3.0 * k; }
static double ramp_rec[] = {0, 0, 6, 1};

/* the chain's opacity at p, computed from the definitions */
static double chain_o(const double p[3])
{
    double x = mu_clamp(p[0] * 4 - 0.5, 0, 3), y = mu_clamp(p[1] * 3 - 0.5, 0, 2), z = mu_clamp(p[2] * 2 - 0.5, 0, 1);
    double f = x + 2 * y + 3 * z;                     /* trilinear reproduces the linear data */
    double ka = mu_clamp(f / 6, 0, 1);
    return 0.5 * ka + 0.1 * f;
}

/* One scene of the chain program voxelising `fields` into out; returns
 * the counting function's calls. */
static int chain_scene(vlint fields, const char *ds, const char *out)
{
    atomic_store(&n_counted, 0);
    mu_begin();
    vlLoad(1, (char *)ds);
    vlMapping(1, VL_RAMP, 1, 2, ramp_rec);
    assert_vlerror(ERR_OK);
    mu_vox_unit(fields, N, out);
    vlObject();
    vlDataset(VL_F, 1, VL_FALSE);
    vlMap(VL_KA, VL_F, 1, 1);
    vlFunction(VL_O, opacity, NULL);
    vlFunction(VL_R, counted, NULL);
    vlSet(VL_G, 0.25);
    vlEnd();
    mu_finish();
    return atomic_load(&n_counted);
}

static void test_api(void **state)
{
    (void)state;
    int dim[3] = {4, 3, 2};
    double v[24];
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 4; i++)
                v[(k * 3 + j) * 4 + i] = ds_value(i, j, k);
    const char *ds = vlt_path("chain.vlb"), *fo = vlt_path("lazy_o.vlb"), *fg = vlt_path("lazy_g.vlb");
    const char *fr = vlt_path("lazy_r.vlb"), *fall = vlt_path("lazy_all.vlb");
    mu_write_vlb(ds, dim, 1, VL_DOUBLE, v, NULL);

    assert_int_equal(chain_scene(VL_O, ds, fo), 0);
    assert_int_equal(chain_scene(VL_G, ds, fg), 0);
    assert_int_equal(chain_scene(VL_R, ds, fr), N * N * N);
    int all = chain_scene(VLS_ALLFIELDS, ds, fall);
    assert_int_equal(all, N * N * N);

    mu_vlb ro, rg, ra;
    mu_vlb_read(fo, &ro);
    mu_vlb_read(fg, &rg);
    mu_vlb_read(fall, &ra);
    assert_int_equal(ra.k, 10);
    for (int k = 0; k < N; k++)
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                double p[3] = {mu_coord(0, 1, N, i), mu_coord(0, 1, N, j), mu_coord(0, 1, N, k)};
                double o = mu_at(&ro, i, j, k, 0);
                MU_NEAR(o, mu_at(&ra, i, j, k, 0), 0, "O alone vs all fields, p (%g %g %g)", p[0], p[1], p[2]);
                MU_NEAR(o, chain_o(p), 1e-12, "O of the chain, p (%g %g %g)", p[0], p[1], p[2]);
                MU_NEAR(mu_at(&rg, i, j, k, 0), 0.25, 0, "G alone, p (%g %g %g)", p[0], p[1], p[2]);
                MU_NEAR(mu_at(&ra, i, j, k, 1), p[1], 0, "R, p (%g %g %g)", p[0], p[1], p[2]);
            }
    mu_vlb_free(&ro);
    mu_vlb_free(&rg);
    mu_vlb_free(&ra);
}

/* ---- the evaluator's two passes --------------------------------------------------- */

typedef struct bench {
    vls_object *o;
    vld_store *store;
    vld_dataset ds;
    vls_mapping *ramp;
} bench;

static vlp_op *push(vls_object *o, vlp_kind kind, int fields)
{
    vlp_op *op = VL_PUSH(o->ops, o->n_ops, o->cap_ops);
    assert_non_null(op);
    op->kind = kind;
    op->fields = fields;
    op->filter = (vld_filter){VL_LINEAR, 0, 0};
    return op;
}

static void bench_init(bench *b)
{
    vls_settings set = {.toggles = VL_DATASETNORMALS, .step = 1, .step_ref = 1,
                        .nbhd = {0.01, 0.01, 0.01}, .render_type = VL_DVR,
                        .filter = {VL_LINEAR, 0, 0}};
    b->o = vls_object_new(&set);
    assert_non_null(b->o);
    vl_mat_identity(&b->o->m);
    vl_mat_identity(&b->o->inv);
    for (int a = 0; a < 3; a++) {
        b->o->dlo[a] = 0, b->o->dhi[a] = 1;
        b->o->lo[a] = 0, b->o->hi[a] = 1;
    }
    vls_region_margin(b->o);
    int dim[3] = {4, 3, 2};
    assert_int_equal(vld_store_new(&b->store, dim, 1, VL_DOUBLE), ERR_OK);
    double *v = b->store->data;
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 4; i++)
                v[(k * 3 + j) * 4 + i] = ds_value(i, j, k) * (1 + 0.1 * i * j);   /* curved: a real gradient */
    vld_dataset_init(&b->ds, b->store, 0);
    assert_int_equal(vlp_mapping_make(VL_RAMP, 1, 2, ramp_rec, &b->ramp), ERR_OK);
}

static void bench_free(bench *b)
{
    vls_object_free(b->o);
    vld_store_release(b->store);
    vls_mapping_free(b->ramp);
}

/* full evaluation vs opacity first and the rest after, at a grid of points */
static void compare_passes(const vls_object *o, int *calls_first)
{
    int all = VLS_ALLFIELDS | VLS_NORMAL;
    for (int k = 0; k < 6; k++)
        for (int j = 0; j < 6; j++)
            for (int i = 0; i < 6; i++) {
                double x[3] = {mu_coord(0.01, 0.99, 6, i), mu_coord(0.01, 0.99, 6, j), mu_coord(0.01, 0.99, 6, k)};
                vlp_sample full, lazy;
                assert_true(vlp_eval_world(&full, o, x, all));
                int before = atomic_load(&n_counted);
                assert_true(vlp_eval_world(&lazy, o, x, VL_O));
                *calls_first += atomic_load(&n_counted) - before;
                MU_NEAR(lazy.f[0], full.f[0], 0, "first pass O at (%g %g %g)", x[0], x[1], x[2]);
                vlp_eval_more(&lazy, VL_O, all);
                for (int f = 0; f < VLS_NFIELDS; f++)
                    MU_NEAR(lazy.f[f], full.f[f], 0, "field %d at (%g %g %g)", f, x[0], x[1], x[2]);
                for (int a = 0; a < 3; a++)
                    MU_NEAR(lazy.n[a], full.n[a], 0, "normal %d at (%g %g %g)", a, x[0], x[1], x[2]);
            }
}

static void test_two_passes(void **state)
{
    (void)state;
    vlInit();                                         /* callbacks need a live library */
    atomic_store(&n_counted, 0);

    /* continuing: dataset F, its normal, KA = ramp(F), O from both, then
     * R (counted) and G, which only the second pass needs */
    bench b;
    bench_init(&b);
    vlp_op *op = push(b.o, VLP_DATASET, VL_F);
    op->ds = &b.ds;
    push(b.o, VLP_ESTIMATE_NORMAL, 0);
    op = push(b.o, VLP_MAP, VL_KA);
    op->map = b.ramp, op->src = 9, op->j = 0;
    op = push(b.o, VLP_FUNCTION, VL_O);
    op->fn = opacity;
    op = push(b.o, VLP_FUNCTION, VL_R);
    op->fn = counted;
    op = push(b.o, VLP_SET, VL_G);
    op->c = 0.25;
    assert_true(vlp_analyse(b.o));
    assert_true(b.o->an->cont);                       /* the case this program is for */
    int first_calls = 0;
    compare_passes(b.o, &first_calls);
    assert_int_equal(first_calls, 0);                 /* the first pass never ran R's function */
    bench_free(&b);

    /* starting again: R = 0.2, G = ramp(R), R = 0.9, O = ramp(R); the second
     * pass needs the first R, which the first pass overwrote */
    bench_init(&b);
    op = push(b.o, VLP_SET, VL_R);
    op->c = 0.2 * 6;
    op = push(b.o, VLP_MAP, VL_G);
    op->map = b.ramp, op->src = 1, op->j = 0;
    op = push(b.o, VLP_SET, VL_R);
    op->c = 0.9 * 6;
    op = push(b.o, VLP_MAP, VL_O);
    op->map = b.ramp, op->src = 1, op->j = 0;
    assert_true(vlp_analyse(b.o));
    assert_false(b.o->an->cont);
    compare_passes(b.o, &first_calls);
    vlp_sample s;
    double x[3] = {0.5, 0.5, 0.5};
    assert_true(vlp_eval_world(&s, b.o, x, VL_O));
    vlp_eval_more(&s, VL_O, VLS_ALLFIELDS | VLS_NORMAL);
    MU_NEAR(s.f[2], 0.2, 1e-12, "G after both passes");
    MU_NEAR(s.f[0], 0.9, 1e-12, "O after both passes");
    bench_free(&b);
    vlEnd();
}

/* ---- a line of samples ------------------------------------------------------------- */

static atomic_int n_flag_seen;   /* calls that started with a flag not their caller's */
static vlenum caller_flag;

/* F from p; then a vlSet outside the mask, which leaves ERR_BADPARAMS */
static void line_f(vlvector p, void *misc)
{
    (void)misc;
    if (vlError() != caller_flag)
        atomic_fetch_add(&n_flag_seen, 1);
    vlSet(VL_F, 6 * (p[0] + 0.5 * p[1]) - 3);
    vlSet(VL_R, 1.);
}

/* O from F where F > 0, and G in stripes across the line (a field set at
 * some samples only), checking the flag as line_f does */
static void line_o(vlvector p, void *misc)
{
    (void)misc;
    if (vlError() != caller_flag)
        atomic_fetch_add(&n_flag_seen, 1);
    double f = vlField(VL_F);
    vlSet(VL_O, f > 0 ? f / 6 : 0);
    if (sin(40 * p[2]) > 0)
        vlSet(VL_G, 1);
    vlSet(VL_R, 1.);
}

/* A normal function that adds to N: what the sample before left would show */
static void line_n(vlvector n, vlvector p, void *misc)
{
    (void)misc;
    n[0] += 1;
    n[1] += p[0];
}

/* O where child 0's F is above 0, else 0: transparent samples before the
 * hits (a cached child result is its sample's only) */
static void line_kid(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    if (vlError() != caller_flag)
        atomic_fetch_add(&n_flag_seen, 1);
    double f = vlChildField(VL_F, 0);
    vlSet(VL_O, f > 0 ? 0.05 + f / 8 : 0);
}

/* O where line_ds set no F (the stripes between its), far enough along:
 * samples where it did are transparent before each hit */
static void line_gap(vlvector p, void *misc)
{
    (void)misc;
    if (vlError() != caller_flag)
        atomic_fetch_add(&n_flag_seen, 1);
    vlSet(VL_O, sin(40 * p[2]) <= 0 && p[0] > 0.1 ? 0.3 : 0);
}

/* F from dataset *misc in stripes across the line, else not set: where it
 * is not, F is no dataset's and its normal is not the dataset's gradient */
static void line_ds(vlvector p, void *misc)
{
    if (vlError() != caller_flag)
        atomic_fetch_add(&n_flag_seen, 1);
    if (sin(40 * p[2]) > 0)
        vlDataset(VL_F, *(vlint *)misc, VL_FALSE);
}

/* F from the dataset with the filter the call starts with (its op's:
 * linear), then nearest, which the next call must not inherit. */
static void line_filter(vlvector p, void *misc)
{
    (void)p;
    if (vlError() != caller_flag)
        atomic_fetch_add(&n_flag_seen, 1);
    vlDataset(VL_F, *(vlint *)misc, VL_FALSE);
    vlInterpolationType(VL_NN, 0, 0);
}

/* Samples next .. end - 1 of ln are empty or transparent to vlp_eval_world. */
static void transparent(const vls_object *o, const vlp_line *ln, long next, long end)
{
    vlp_sample w;
    for (; next < end; next++) {
        double x[3];
        vl_v3_madd(x, ln->o, ln->d, ln->t0 + ((double)next + 0.5) * ln->h);
        assert_true(!vlp_eval_world(&w, o, x, VL_O) || !(w.f[0] > 0));
    }
}

/* The samples of ln from vlp_eval_line, one hit after another, each equal
 * to vlp_eval_world's at its point, every sample between them and after
 * the last empty or transparent; the hits' count. */
static int compare_line(const vls_object *o, const vlp_line *ln)
{
    int hits = 0;
    long i = 0, next = 0;
    vlp_sample s, w;
    while (vlp_eval_line(&s, o, ln, VL_O, &i)) {
        transparent(o, ln, next, i);
        double x[3];
        vl_v3_madd(x, ln->o, ln->d, ln->t0 + ((double)i + 0.5) * ln->h);
        assert_true(vlp_eval_world(&w, o, x, VL_O));
        assert_false(s.empty);
        assert_memory_equal(s.f, w.f, sizeof s.f);
        assert_memory_equal(s.n, w.n, sizeof s.n);
        assert_memory_equal(s.x, w.x, sizeof s.x);
        assert_memory_equal(s.q, w.q, sizeof s.q);
        assert_memory_equal(s.p, w.p, sizeof s.p);
        assert_int_equal(s.pc, w.pc);
        hits++;
        next = ++i;
    }
    assert_true(ln->t0 + ((double)i + 0.5) * ln->h >= ln->t1);
    transparent(o, ln, next, i);
    return hits;
}

/* A bench whose object is scaled and moved (its inverse a diagonal): the
 * lean loop's. */
static void line_bench(bench *b)
{
    bench_init(b);
    vl_mat_scale(&b->o->m, 1.5, 1, 0.75);
    b->o->m.m[0][3] = -0.2;
    assert_true(vl_mat_invert(&b->o->inv, &b->o->m));
    b->o->inv_diag = vls_diag_only(&b->o->inv);
    assert_true(b->o->inv_diag);
}

/* b's program, its opacity's plan of `first` ops, along ln (compare_line). */
static void line_check(bench *b, const vlp_line *ln, int first)
{
    assert_true(vlp_analyse(b->o));
    assert_int_equal(b->o->an->first_ops.n, first);
    assert_true(compare_line(b->o, ln) > 10);
    bench_free(b);
}

static void test_line(void **state)
{
    (void)state;
    vlInit();
    vlSet(VL_O, 1);   /* outside any block: ERR_OUTSIDESCOPE, the flag of the caller */
    caller_flag = vlError();
    assert_int_equal(caller_flag, ERR_OUTSIDESCOPE);
    atomic_store(&n_flag_seen, 0);
    /* from outside the object, across it, leaving it: empty samples, then
     * transparent ones, then opaque ones */
    vlp_line ln = {{-0.3, 0.1, 0.2}, {0.8, 0.36, 0.48}, 0, 2.2, 0.0173};

    /* F = line_f, O = ramp(F), G = 0.25 */
    bench b;
    line_bench(&b);
    vlp_op *op = push(b.o, VLP_FUNCTION, VL_F);
    op->fn = line_f;
    op = push(b.o, VLP_MAP, VL_O);
    op->map = b.ramp, op->src = 9, op->j = 0;
    op = push(b.o, VLP_SET, VL_G);
    op->c = 0.25;
    line_check(&b, &ln, 2);

    /* F from the dataset, O = ramp(F) */
    line_bench(&b);
    op = push(b.o, VLP_DATASET, VL_F);
    op->ds = &b.ds;
    op = push(b.o, VLP_MAP, VL_O);
    op->map = b.ramp, op->src = 9, op->j = 0;
    line_check(&b, &ln, 2);

    /* F = line_f, its normal, O = line_o: the opacity's plan estimates
     * the normal (a function reads it), at six secondary points a sample */
    line_bench(&b);
    op = push(b.o, VLP_FUNCTION, VL_F);
    op->fn = line_f;
    push(b.o, VLP_ESTIMATE_NORMAL, 0);
    op = push(b.o, VLP_FUNCTION, VL_O | VL_G);
    op->fn = line_o;
    line_check(&b, &ln, 3);

    /* F = line_f, a normal function adding to N, O = line_o */
    line_bench(&b);
    op = push(b.o, VLP_FUNCTION, VL_F);
    op->fn = line_f;
    op = push(b.o, VLP_NORMAL, 0);
    op->nfn = line_n;
    op = push(b.o, VLP_FUNCTION, VL_O | VL_G);
    op->fn = line_o;
    line_check(&b, &ln, 3);

    /* O from a child's F, the child's F = line_f */
    bench kid;
    line_bench(&b);
    bench_init(&kid);
    op = push(kid.o, VLP_FUNCTION, VL_F);
    op->fn = line_f;
    assert_true(vlp_analyse(kid.o));
    assert_non_null(b.o->children = vl_malloc(sizeof *b.o->children));
    b.o->children[0] = kid.o;   /* the parent frees it */
    b.o->n_children = 1;
    kid.o = NULL;
    bench_free(&kid);
    op = push(b.o, VLP_FUNCTION, VL_O);
    op->fn = line_kid;
    line_check(&b, &ln, 1);

    /* F from a dataset at some samples (line_ds), its normal (the
     * dataset's gradient there: VL_DATASETNORMALS), O = line_gap: the hits
     * are samples without F, where the normal is central differences */
    int dim[3] = {4, 3, 2};
    double v[24];
    for (int n = 0; n < 24; n++)
        v[n] = ds_value(n % 4, n / 4 % 3, n / 12) * (1 + 0.05 * n);
    const char *path = vlt_path("line_ds.vlb");
    mu_write_vlb(path, dim, 1, VL_DOUBLE, v, NULL);
    vlint id = 5;
    vlLoad(id, (vlstring)path);
    assert_vlerror(ERR_OK);
    vlSet(VL_O, 1);
    assert_vlerror(caller_flag);
    line_bench(&b);
    op = push(b.o, VLP_FUNCTION, VL_F);
    op->fn = line_ds;
    op->misc = &id;
    push(b.o, VLP_ESTIMATE_NORMAL, 0);
    op = push(b.o, VLP_FUNCTION, VL_O);
    op->fn = line_gap;
    line_check(&b, &ln, 3);

    /* one field function and then maps (the lean loop's own shape):
     * F = line_filter, KA = ramp(F), O = ramp(KA), G = 0.25 */
    line_bench(&b);
    op = push(b.o, VLP_FUNCTION, VL_F);
    op->fn = line_filter;
    op->misc = &id;
    op = push(b.o, VLP_MAP, VL_KA);
    op->map = b.ramp, op->src = 9, op->j = 0;
    op = push(b.o, VLP_MAP, VL_O);
    op->map = b.ramp, op->src = 4, op->j = 0;
    op = push(b.o, VLP_SET, VL_G);
    op->c = 0.25;
    line_check(&b, &ln, 3);

    assert_int_equal(atomic_load(&n_flag_seen), 0);
    assert_int_equal(vlError(), caller_flag);
    vlEnd();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_api, mu_reset),
        cmocka_unit_test_teardown(test_two_passes, mu_reset),
        cmocka_unit_test_teardown(test_line, mu_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
