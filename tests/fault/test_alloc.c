/*
 * test_alloc.c - every command that allocates, run with each of its
 * allocations failing in turn (vl_alloc_fail_at(n), n = 1, 2, ... until
 * the command completes without reaching the failure).
 *
 * A scenario brings vlib to where the command runs (setup, no failure),
 * runs the command with allocation n failing, then observes the state it
 * left (observe: finishes the scene if need be and returns what can be
 * seen -- the files written, the datasets' dimensions, where the block
 * stack is).  The command must leave ERR_OK or ERR_INSUFFICIENTMEMORY
 * (the latter only when an allocation did fail), and API.md's "a failed
 * command has no effect": the observation after ERR_INSUFFICIENTMEMORY
 * equals the one of a run without the command; after ERR_OK, the one of
 * a run with it.  Every run is then closed (vlEnd to the end) and must
 * give back all the heap it took (glibc's count; under ASan the leak
 * checker sees every run at exit).
 *
 * The block-closing vlEnd of an object and of a scene are different: a
 * vlEnd closes its block whatever it reports.  Their scenarios check that
 * the block is closed, that nothing crashes afterwards, and (scene) that
 * the files it writes are either complete or the earlier file, never a
 * part, with no temporary left behind.
 *
 * VL_THREADS=1, so the allocations come in the same order in every run.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fault.h"
#include "vlu.h"

/* ---- observations --------------------------------------------------------- */

typedef struct obs {
    char *b;
    size_t n;
} obs;

static void obs_add(obs *o, const void *bytes, size_t n)
{
    o->b = realloc(o->b, o->n + n + 1);
    memcpy(o->b + o->n, bytes, n);
    o->n += n;
    o->b[o->n] = 0;
}

static void obs_printf(obs *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void obs_printf(obs *o, const char *fmt, ...)
{
    char line[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    obs_add(o, line, (size_t)n);
}

/* The file's bytes (or "<missing>") into o, then the file removed. */
static void obs_file(obs *o, const char *path)
{
    size_t n;
    char *b = vlt_read_file(path, &n);
    obs_printf(o, "[%s:", strrchr(path, '/') ? strrchr(path, '/') + 1 : path);
    if (b)
        obs_add(o, b, n);
    else
        obs_printf(o, "<missing>");
    obs_printf(o, "]");
    free(b);
    remove(path);
}

static int same(const obs *a, const obs *b) { return a->n == b->n && memcmp(a->b, b->b, a->n) == 0; }

/* ---- scenarios ---------------------------------------------------------------- */

typedef struct scenario {
    const char *name;
    void (*setup)(void);          /* must end with ERR_OK */
    void (*cmd)(void);
    obs (*observe)(vlenum e);     /* e: what cmd left (ERR_OK when cmd was not run) */
    int closes;                   /* cmd is a block-closing vlEnd: observe checks it */
} scenario;

static char path_a[700], path_b[700], path_vox[700], path_tex[700];

static void paths(void)
{
    flt_files();
    snprintf(path_a, sizeof path_a, "%s", vlt_path("a.ppm"));
    snprintf(path_b, sizeof path_b, "%s", vlt_path("b.ppm"));
    snprintf(path_vox, sizeof path_vox, "%s", vlt_path("v.vlb"));
    snprintf(path_tex, sizeof path_tex, "%s", vlt_path("t.pgm"));
}

/* observe the place of the block stack */
static obs obs_place(vlenum e)
{
    (void)e;
    obs o = {0};
    obs_printf(&o, "place %d", vlt_place());
    return o;
}

/* -- blocks -- */
static void s_init(void) { vlInit(); }
static void s_scene(void) { vlInit(); vlScene(); }
static void s_object(void) { s_scene(); vlObject(); }
static void c_scene(void) { vlScene(); }
static void c_object(void) { vlObject(); }

/* -- datasets -- */
static const char *load_file;
static int load_k;
static void c_load(void) { vlLoad(3, (vlstring)load_file); }
static obs obs_load(vlenum e)
{
    (void)e;
    obs o = {0};
    for (int c = 0; c < load_k + 1; c++) {
        vlvector D = {0, 0, 0}, V = {0, 0, 0};
        vlDatasetDim(3 + c, D, V);
        obs_printf(&o, "%d: %s %g %g %g; ", 3 + c, vlErrorString(vlError()), D[0], D[1], D[2]);
    }
    /* the ids are free, or taken, as the outcome says */
    vlLoad(3, (vlstring)load_file);
    obs_printf(&o, "again: %s", vlErrorString(vlError()));
    return o;
}

static double map_data[] = {0, 0, 1, .5, .5, 0, 1, 1, 0};     /* 3 records of (x, v1, v2) */
static void c_mapping(void) { vlMapping(2, VL_LOOKUP, 2, 3, map_data); }
static obs obs_mapping(vlenum e)
{
    (void)e;
    obs o = {0};
    vlMapping(2, VL_RAMP, 1, 2, map_data);
    obs_printf(&o, "mapping 2 again: %s", vlErrorString(vlError()));
    return o;
}

static double line_data[] = {.5, .5, 0, .5, .5, 1};
static double spline_data[] = {5, .5, .5, 0, .6, .5, .25, .5, .6, .5, .4, .5, .75, .5, .5, 1};
static void c_traj_line(void) { vlTrajectory(2, VL_LINE, line_data, NULL, NULL); }
static void c_traj_spline(void) { vlTrajectory(2, VL_BSPLINE, spline_data, NULL, NULL); }
static obs obs_traj(vlenum e)
{
    (void)e;
    obs o = {0};
    vlTrajectory(2, VL_LINE, line_data, NULL, NULL);
    obs_printf(&o, "trajectory 2 again: %s", vlErrorString(vlError()));
    return o;
}

/* -- scene outputs -- */
static void ball(vlvector p, void *misc)
{
    (void)misc;
    double x = p[0] - .5, y = p[1] - .5, z = p[2] - .5;
    vlSet(VL_O, x * x + y * y + z * z < .2 ? .6 : 0);
    vlSet(VL_F, 1 - 2 * sqrt(x * x + y * y + z * z));
}

/* an object: a ball in an 8-unit cube about the origin */
static void ball_object(void)
{
    vlObject();
    vlScale(8, 8, 8);
    vlTranslate(-4, -4, -4);
    vlFunction(VL_O | VL_F, ball, NULL);
    vlSet(VL_R | VL_G | VL_B | VL_KA | VL_KD, .8);
    vlEstimateNormal();
    vlEnd();
}

static void s_image(void)
{
    remove(path_a);
    remove(path_b);
    vlInit();
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    vlImage((vlstring)path_a, 1, 2, 2);
}
static void c_image(void) { vlImage((vlstring)path_b, 1, 3, 3); }
static obs obs_files(vlenum e)
{
    (void)e;
    obs o = {0};
    vlEnd();
    obs_printf(&o, "scene: %s ", vlErrorString(vlError()));
    obs_file(&o, path_a);
    obs_file(&o, path_b);
    obs_file(&o, path_vox);
    obs_file(&o, path_tex);
    return o;
}

static vlvoxelize vox(vlint fields, double lo, double hi, int dim)
{
    vlvoxelize v = {fields, {lo, lo, lo}, {hi, hi, hi}, -1000, 1000, {dim, dim, dim},
                    VL_DOUBLE, VL_LITTLE, (vlstring)path_vox};
    return v;
}

static void s_voxelize(void)
{
    remove(path_vox);
    vlInit();
    vlScene();
    ball_object();
}
static void c_voxelize(void)
{
    vlvoxelize v = vox(VL_O | VL_F, -4, 4, 3);
    vlVoxelize(&v);
}

/* -- field commands in an object block, seen through a voxelisation -- */

static void ramp(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_F, p[0]);
}

/* after the command: the normal into R, G, B */
static void show_normal(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vlvector n;
    vlGetNormal(n);
    vlSet(VL_R, n[0]);
    vlSet(VL_G, n[1]);
    vlSet(VL_B, n[2]);
}

static void half(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, p[1] > .5 ? 1 : .5);
}

static void normal_fn(vlvector N, vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    vl_v3_set(N, 0, 7, 0);
}

static void stf_shift(vlvector p, void *misc)
{
    (void)misc;
    p[0] = p[0] * .5 + .25;
}

static vlvector ffd[4][4][4];

/* Ops recorded before the command: the object's program grows as an
 * array, so some counts make the command's op the one that needs more
 * room (each field command runs with 0 .. VL_MAXPAD of them). */
#define VL_MAXPAD 6
static int pad;

static void s_field(void)
{
    vlInit();
    vlLoad(1, flt_vlb);
    vlLoad(2, flt_pgm);
    static double m[] = {0, 0, 1, 1};
    vlMapping(1, VL_RAMP, 1, 2, m);
    vlTrajectory(1, VL_LINE, line_data, NULL, NULL);
    vlScene();
    vlObject();
    vlSet(0x3ff, .3);
    for (int i = 0; i < pad; i++)
        vlSet(VL_RFR, .1 * i);
    vlFunction(VL_F, ramp, NULL);
}
static void s_field_normal(void)
{
    s_field();
    vlEstimateNormal();
}

static void c_set(void) { vlSet(VL_O, .75); }
static void c_dataset(void) { vlDataset(VL_O, 1, VL_TRUE); }
static void c_map(void) { vlMap(VL_KD, VL_F, 1, 1); }
static void c_lathe(void) { vlLathe(VL_KS, 2, .1, VL_TRUE); }
static void c_sweep(void) { vlSweep(VL_N, 2, 1, VL_TRUE); }
static void c_texture(void) { vlTexture(VL_KA, VL_SPHERICAL, 2, VL_TRUE); }
static void c_tile(void) { vlTile(VL_F, 2, 2, 2); }
static void c_function(void) { vlFunction(VL_O, half, NULL); }
static void c_estimate(void) { vlEstimateNormal(); }
static void c_normal(void) { vlNormal(normal_fn, NULL); }
static void c_flip(void) { vlFlipNormal(); }
static void c_stf(void) { vlSTF(stf_shift, NULL); }
static void c_freeform(void) { vlFreeForm(ffd, 4); }

static obs obs_voxels(vlenum e)
{
    (void)e;
    obs o = {0};
    vlFunction(VL_R | VL_G | VL_B, show_normal, NULL);
    vlEnd();
    obs_printf(&o, "object: %s ", vlErrorString(vlError()));
    vlvoxelize v = vox(0x3ff, .1, .9, 3);
    vlVoxelize(&v);
    vlEnd();
    obs_printf(&o, "scene: %s ", vlErrorString(vlError()));
    obs_file(&o, path_vox);
    return o;
}

/* -- scene commands and object commands seen in a render -- */

static void s_render(void)
{
    remove(path_a);
    remove(path_tex);
    vlInit();
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    vlImage((vlstring)path_a, 1, 4, 4);
    vlAmbient(1, 1, 1, .2);
}
static void s_render_object(void)
{
    s_render();
    vlRenderType(VL_DSR);
    vlObject();
    vlScale(8, 8, 8);
    vlTranslate(-4, -4, -4);
    vlFunction(VL_O | VL_F, ball, NULL);
    vlSet(VL_R | VL_G | VL_B | VL_KA, .8);
}
static void s_render_lit(void)
{
    s_render();
    ball_object();
}
static void c_pointlight(void) { vlPointLight(0, 10, -10, VL_NOATTENUATION, 1, 1, 1, 1); }
static void c_dirlight(void) { vlDirectionalLight(1, -1, 1, 1, 1, 1, 1); }
static void c_surface(void) { vlSurface(VL_F, .2); }
static void c_rendertexture(void) { vlRenderTexture(VL_PLANEZ1, (vlstring)path_tex, VL_8BIT, 3, 3); }
static obs obs_render(vlenum e)
{
    (void)e;
    obs o = {0};
    if (vlt_place() == 2) {
        vlEnd();
        obs_printf(&o, "object: %s ", vlErrorString(vlError()));
    }
    vlEnd();
    obs_printf(&o, "scene: %s ", vlErrorString(vlError()));
    obs_file(&o, path_a);
    obs_file(&o, path_tex);
    return o;
}

/* -- the block-closing vlEnd -- */

static void s_end_object(void)
{
    vlInit();
    vlLoad(1, flt_vlb);
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    remove(path_a);
    vlImage((vlstring)path_a, 1, 3, 3);
    vlObject();
    vlScale(8, 8, 8);
    vlTranslate(-4, -4, -4);
    vlDataset(VL_O | VL_F, 1, VL_TRUE);
    vlFunction(VL_R, ramp, NULL);
    vlEstimateNormal();
    vlFreeForm(ffd, 4);
    vlSurface(VL_F, .5);
    vlSet(VL_KA, 1);
}
static void c_end(void) { vlEnd(); }
static obs obs_end_object(vlenum e)
{
    obs o = {0};
    int place = vlt_place();
    if (place != 1)
        fail_msg("a vlEnd of an object that left %s did not close it (place %d)", vlErrorString(e), place);
    vlEnd();                                          /* render what there is */
    vlenum r = vlError();
    if (r > ERR_PVM)
        fail_msg("the scene's vlEnd left code %d", r);
    obs_printf(&o, "scene after a failed object: %s", vlErrorString(r));
    remove(path_a);
    return o;
}

static const char old_a[] = "an earlier a.ppm", old_vox[] = "an earlier v.vlb";
static obs ref_a, ref_vox;                            /* the files of a complete run */

static void s_end_scene(void)
{
    vlt_write_file(path_a, old_a, sizeof old_a - 1);
    vlt_write_file(path_vox, old_vox, sizeof old_vox - 1);
    vlInit();
    vlLoad(1, flt_vlb);
    vlLoad(2, flt_ppm);
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    vlImage((vlstring)path_a, 1, 4, 4);
    vlSuperSample(2);
    vlAmbient(1, 1, 1, .3);
    vlPointLight(0, 10, -10, VL_NOATTENUATION, 1, 1, 1, 1);
    vlToggle(VL_RECEIVESHADOWS | VL_REFLECTOBJECTS, VL_TRUE);
    ball_object();
    vlRenderType(VL_MIP);
    vlObject();
    vlScale(4, 4, 4);
    vlTranslate(0, 0, -2);
    vlDataset(VL_O, 1, VL_TRUE);
    vlTexture(VL_R | VL_G, VL_BOX, 2, VL_TRUE);
    vlSet(VL_KA, 1);
    vlEnd();
    vlvoxelize v = vox(VL_O | VL_R, -4, 4, 3);
    vlVoxelize(&v);
}

/* Whether the file at path is the earlier file `old` or (the whole of)
 * the reference ref; it is removed. */
static int old_or_whole(const char *path, const char *old, size_t n_old, const obs *ref)
{
    obs now = {0};
    int is_old = flt_file_is(path, old, n_old);
    obs_file(&now, path);
    int ok = is_old || same(&now, ref);
    free(now.b);
    return ok;
}

static obs obs_end_scene(vlenum e)
{
    obs o = {0};
    int place = vlt_place();
    if (place != 0)
        fail_msg("a vlEnd of a scene that left %s did not close it (place %d)", vlErrorString(e), place);
    flt_no_temporaries(vlt_dir());
    if (e == ERR_OK || !ref_a.b) {
        obs a = {0}, v = {0};
        obs_file(&a, path_a);
        obs_file(&v, path_vox);
        if (ref_a.b && (!same(&a, &ref_a) || !same(&v, &ref_vox)))
            fail_msg("a scene that reported ERR_OK wrote other files than a run without failures");
        free(a.b);
        free(v.b);
        obs_printf(&o, "done");
    } else {
        /* each output: the earlier file, or the whole new one, never a part */
        if (!old_or_whole(path_a, old_a, sizeof old_a - 1, &ref_a))
            fail_msg("a failed scene left a partial or wrong image");
        if (!old_or_whole(path_vox, old_vox, sizeof old_vox - 1, &ref_vox))
            fail_msg("a failed scene left a partial or wrong voxelisation");
        obs_printf(&o, "failed");
    }
    return o;
}

/* ---- the runner ----------------------------------------------------------- */

/* Run scenario s with each allocation of its command failing in turn;
 * the number of allocations the command made. */
static long run(const scenario *s)
{
    obs with, without = {0};
    /* references (and a warm-up: the C library's first-use allocations) */
    s->setup();
    if (vlError() != ERR_OK)
        fail_msg("%s: the set-up failed: %s", s->name, vlErrorString(vlError()));
    s->cmd();
    if (vlError() != ERR_OK)
        fail_msg("%s: the command fails without fault injection: %s", s->name, vlErrorString(vlError()));
    with = s->observe(ERR_OK);
    assert_true(flt_close_all() >= 0);
    if (!s->closes) {
        s->setup();
        without = s->observe(ERR_OK);
        assert_true(flt_close_all() >= 0);
        if (same(&with, &without))
            print_message("  (%s: the command's effect cannot be seen)\n", s->name);
    }
    long n;
    for (n = 1;; n++) {
        size_t heap = flt_heap();
        s->setup();
        assert_int_equal(vlError(), ERR_OK);
        long c0 = vl_alloc_count();
        vl_alloc_fail_at(n);
        s->cmd();
        vlenum e = vlError();
        long made = vl_alloc_count() - c0;
        vl_alloc_fail_at(0);
        if (e != ERR_OK && e != ERR_INSUFFICIENTMEMORY)
            fail_msg("%s with allocation %ld failing: %s", s->name, n, vlErrorString(e));
        if (e == ERR_INSUFFICIENTMEMORY && made < n)
            fail_msg("%s: ERR_INSUFFICIENTMEMORY but no allocation failed", s->name);
        obs got = s->observe(e);
        if (getenv("VLT_VERBOSE"))
            print_message("    %s, allocation %ld failing: %s; %.120s\n", s->name, n, vlErrorString(e), got.b);
        if (!s->closes && !same(&got, e == ERR_OK ? &with : &without))
            fail_msg("%s with allocation %ld failing left %s, but the state is not %s:\n  got  %.200s\n"
                     "  want %.200s", s->name, n, vlErrorString(e),
                     e == ERR_OK ? "that of a success" : "unchanged", got.b,
                     (e == ERR_OK ? &with : &without)->b);
        free(got.b);
        if (flt_close_all() < 0)
            fail_msg("%s: vlEnd does not close the blocks", s->name);
        size_t now = flt_heap();
        if (now != heap)
            fail_msg("%s with allocation %ld failing: %lld bytes of heap not given back", s->name, n,
                     (long long)now - (long long)heap);
        if (made < n)
            break;
        if (n == 100000)
            fail_msg("%s: still allocating after 100000 allocations", s->name);
    }
    free(with.b);
    free(without.b);
    return n - 1;
}

static void run_all(const scenario *list, size_t count)
{
    for (size_t i = 0; i < count; i++) {
        long n = run(&list[i]);
        print_message("  %-40s %4ld allocations, each failed in turn\n", list[i].name, n);
    }
}

/* run_all with each number of ops before the command (pad) */
static void run_padded(const scenario *list, size_t count)
{
    for (size_t i = 0; i < count; i++) {
        long most = 0;
        for (pad = 0; pad <= VL_MAXPAD; pad++) {
            long n = run(&list[i]);
            most = n > most ? n : most;
        }
        pad = 0;
        print_message("  %-40s %4ld allocations at most (0..%d ops before it), each failed in turn\n",
                      list[i].name, most, VL_MAXPAD);
    }
}

#define N_OF(a) (sizeof (a) / sizeof (a)[0])

static void test_blocks(void **state)
{
    (void)state;
    static const scenario list[] = {
        {"vlScene", s_init, c_scene, obs_place, 0},
        {"vlObject", s_scene, c_object, obs_place, 0},
        {"vlObject (a child)", s_object, c_object, obs_place, 0},
    };
    run_all(list, N_OF(list));
}

static void test_load(void **state)
{
    (void)state;
    struct { const char *name, *file; int k; void (*setup)(void); } loads[] = {
        {"vlLoad of a VLB (top block)", flt_vlb, 1, s_init},
        {"vlLoad of a VLB (scene block)", flt_vlb, 1, s_scene},
        {"vlLoad of a PGM", flt_pgm, 1, s_scene},
        {"vlLoad of a PPM (3 channels)", flt_ppm, 3, s_init},
        {"vlLoad of a PNG (4 channels)", flt_png, 4, s_scene},
    };
    for (size_t i = 0; i < N_OF(loads); i++) {
        load_file = loads[i].file;
        load_k = loads[i].k;
        scenario s = {loads[i].name, loads[i].setup, c_load, obs_load, 0};
        run_all(&s, 1);
    }
}

static void test_resources(void **state)
{
    (void)state;
    static const scenario list[] = {
        {"vlMapping", s_init, c_mapping, obs_mapping, 0},
        {"vlMapping (scene block)", s_scene, c_mapping, obs_mapping, 0},
        {"vlTrajectory (line)", s_init, c_traj_line, obs_traj, 0},
        {"vlTrajectory (B-spline)", s_scene, c_traj_spline, obs_traj, 0},
    };
    run_all(list, N_OF(list));
}

static void test_outputs(void **state)
{
    (void)state;
    static const scenario list[] = {
        {"vlImage", s_image, c_image, obs_files, 0},
        {"vlVoxelize", s_voxelize, c_voxelize, obs_files, 0},
    };
    run_all(list, N_OF(list));
}

static void test_field_commands(void **state)
{
    (void)state;
    static const scenario list[] = {
        {"vlSet", s_field, c_set, obs_voxels, 0},
        {"vlDataset", s_field, c_dataset, obs_voxels, 0},
        {"vlMap", s_field, c_map, obs_voxels, 0},
        {"vlLathe", s_field, c_lathe, obs_voxels, 0},
        {"vlSweep", s_field, c_sweep, obs_voxels, 0},
        {"vlTexture", s_field, c_texture, obs_voxels, 0},
        {"vlTile", s_field, c_tile, obs_voxels, 0},
        {"vlFunction", s_field, c_function, obs_voxels, 0},
        {"vlEstimateNormal", s_field, c_estimate, obs_voxels, 0},
        {"vlNormal", s_field, c_normal, obs_voxels, 0},
        {"vlFlipNormal", s_field_normal, c_flip, obs_voxels, 0},
        {"vlSTF", s_field, c_stf, obs_voxels, 0},
        {"vlFreeForm", s_field, c_freeform, obs_voxels, 0},
    };
    run_padded(list, N_OF(list));
}

static void test_render_commands(void **state)
{
    (void)state;
    static const scenario list[] = {
        {"vlPointLight", s_render_lit, c_pointlight, obs_render, 0},
        {"vlDirectionalLight", s_render_lit, c_dirlight, obs_render, 0},
        {"vlSurface", s_render_object, c_surface, obs_render, 0},
        {"vlRenderTexture", s_render_object, c_rendertexture, obs_render, 0},
    };
    run_all(list, N_OF(list));
}

static void test_end_object(void **state)
{
    (void)state;
    static const scenario s = {"vlEnd of an object (analysis)", s_end_object, c_end, obs_end_object, 1};
    run_all(&s, 1);
}

static void test_end_scene(void **state)
{
    (void)state;
    static const scenario s = {"vlEnd of a scene (render, voxelise)", s_end_scene, c_end, obs_end_scene, 1};
    s_end_scene();
    vlEnd();
    assert_int_equal(vlError(), ERR_OK);
    obs_file(&ref_a, path_a);
    obs_file(&ref_vox, path_vox);
    assert_true(flt_close_all() >= 0);
    run_all(&s, 1);
    free(ref_a.b);
    free(ref_vox.b);
    ref_a = ref_vox = (obs){0};
}

int main(int argc, char **argv)
{
    (void)argc;
    /* glibc counts the chunks its per-thread cache holds as in use: without
     * the cache, the heap in use is exact (run again with it off) */
    const char *tun = getenv("GLIBC_TUNABLES");
    if (!tun || !strstr(tun, "glibc.malloc.tcache_count=0")) {
        setenv("GLIBC_TUNABLES", "glibc.malloc.tcache_count=0", 1);
        execv("/proc/self/exe", argv);
        perror("test_alloc: cannot run itself again");   /* the heap check may then misfire */
    }
    setenv("VL_THREADS", "1", 1);
    paths();
    flt_grid(ffd, .1);                        /* a bulge: not the identity */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_blocks),          cmocka_unit_test(test_load),
        cmocka_unit_test(test_resources),       cmocka_unit_test(test_outputs),
        cmocka_unit_test(test_field_commands),  cmocka_unit_test(test_render_commands),
        cmocka_unit_test(test_end_object),      cmocka_unit_test(test_end_scene),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
