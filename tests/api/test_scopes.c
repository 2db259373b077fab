/*
 * test_scopes.c - every command of API.md called in every place, with
 * valid arguments, against the scope API.md gives it (table-driven).
 *
 * Places: the top block, a scene block, an object block, a child object
 * block, and the render-time callbacks: field function, spatial transfer
 * function, normal function, and a trajectory's scale function (where only
 * the commands of scope 7 are legal).  The modelling places get a fresh
 * vlInit per row (the row may open or close blocks: the number of vlEnd
 * calls needed afterwards is checked too); the callbacks run the whole
 * table once each while a tiny scene is voxelised (VL_THREADS=1, so they
 * run on this thread), recording vlError() after each command, compared
 * after vlEnd.
 *
 * Before each command the flag is set to ERR_BADPARAMS (vlDatasetDim with
 * NULL vectors, legal everywhere), so a command that "succeeds" without
 * setting ERR_OK, or is refused without setting ERR_OUTSIDESCOPE, shows.
 *
 * The rows rely on vlInit working again after a final vlEnd (API.md says
 * nothing against it; vlib allows it).
 *
 * The other tests: commands before vlInit and after the final vlEnd do
 * nothing and leave the flag alone; the flag is that of the most recent
 * command; a callback's errors do not reach its caller's flag (also with
 * several threads); ERR_INCOMPLETE of a scene's vlEnd, which still closes
 * the block.
 */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apitest.h"

/* ---- places and the scopes of API.md as sets of them -------------------- */

enum { P_TOP, P_SCENE, P_OBJECT, P_CHILD, P_FIELDFN, P_STF, P_NORMALFN, P_TRAJFN, N_PLACES };
static const char *const place_name[N_PLACES] = {
    "the top block", "a scene block", "an object block", "a child object block",
    "a field function", "a spatial transfer function", "a normal function",
    "a trajectory scale function"};
static const int place_depth[P_FIELDFN] = {1, 2, 3, 4};   /* blocks open */

#define TOP (1 << P_TOP)
#define SCN (1 << P_SCENE)
#define OBJ (1 << P_OBJECT)
#define CHD (1 << P_CHILD)
#define FFN (1 << P_FIELDFN)
#define STF (1 << P_STF)
#define NFN (1 << P_NORMALFN)
#define TRJ (1 << P_TRAJFN)              /* render-time too, but in no scope but 7 */

#define S1 TOP
#define S2 SCN
#define S3 (OBJ | CHD)
#define S4 (TOP | SCN)
#define S5 FFN
#define S6 (OBJ | CHD | FFN)
#define S7 (TOP | SCN | OBJ | CHD | FFN | STF | NFN | TRJ)
#define S9 (SCN | OBJ | CHD | FFN)
#define S10 (FFN | STF | NFN)
#define S11 (OBJ | CHD | FFN | NFN)
#define S12 (FFN | STF)
#define SBLOCK (TOP | SCN | OBJ | CHD)       /* vlEnd: any block */
#define SOBJECT (SCN | OBJ | CHD)            /* vlObject: scene or object */
#define SSURFACE OBJ                         /* vlSurface: not in a child */

/* ---- valid calls of every command ---------------------------------------- */

static char img_path[700], vox_path[700], rtex_path[700], run_vox_path[700];
static vlvector ffd_identity[4][4][4];

static void noop_field(vlvector p, void *misc) { (void)p; (void)misc; }
static void noop_normal(vlvector n, vlvector p, void *misc) { (void)n; (void)p; (void)misc; }
static void noop_stf(vlvector p, void *misc) { (void)p; (void)misc; }

#define CALL(tag, ...) static void c_##tag(void) { __VA_ARGS__; }
CALL(vlInit, vlInit())
CALL(vlEnd, vlEnd())
CALL(vlScene, vlScene())
CALL(vlObject, vlObject())
CALL(vlError, (void)vlError())
CALL(vlErrorString, (void)vlErrorString(ERR_BADID))
CALL(vlLoad, vlLoad(APT_FREE, apt_vol_path))
CALL(vlDatasetDim, vlvector d; vlvector v; vlDatasetDim(APT_VOL, d, v))
CALL(vlSet, vlSet(VL_R, .5))
CALL(vlDataset, vlDataset(VL_R, APT_VOL, VL_FALSE))
CALL(vlInterpolationType, vlInterpolationType(VL_NN, 0., 0.))
CALL(vlMapping, vlMapping(APT_FREE, VL_RAMP, 1, 2, apt_map_data))
CALL(vlMap, vlMap(VL_G, VL_O, APT_MAP, 1))
CALL(vlLathe, vlLathe(VL_R, APT_IMG, 0., VL_FALSE))
CALL(vlTrajectory, vlTrajectory(APT_FREE, VL_LINE, apt_line_data, NULL, NULL))
CALL(vlSweep, vlSweep(VL_R, APT_IMG, APT_TRAJ, VL_FALSE))
CALL(vlTexture, vlTexture(VL_R, VL_PLANEZ1, APT_IMG, VL_FALSE))
CALL(vlTile, vlTile(VL_R, 1., 1., 1.))
CALL(vlFunction, vlFunction(VL_R, noop_field, NULL))
CALL(vlField, (void)vlField(VL_O))
CALL(vlChildCount, (void)vlChildCount())
CALL(vlChildHit, (void)vlChildHit(0))
CALL(vlChildField, (void)vlChildField(VL_O, 0))
CALL(vlChildNormal, vlvector n; vlChildNormal(n, 0))
CALL(vlEstimateNormal, vlEstimateNormal())
CALL(vlNeighborhood, vlNeighborhood(1., 1., 1.))
CALL(vlNormal, vlNormal(noop_normal, NULL))
CALL(vlGetNormal, vlvector n; vlGetNormal(n))
CALL(vlFlipNormal, vlFlipNormal())
CALL(vlScale, vlScale(1., 1., 1.))
CALL(vlRotate, vlRotate(0., 0., 0.))
CALL(vlTranslate, vlTranslate(0., 0., 0.))
CALL(vlFlipAxis, vlFlipAxis(VL_FALSE, VL_FALSE, VL_FALSE))
CALL(vlFlipPlane, vlFlipPlane(VL_FALSE, VL_FALSE, VL_FALSE))
CALL(vlSTF, vlSTF(noop_stf, NULL))
CALL(vlBoundary, vlBoundary(1., 1., 1.))
CALL(vlFreeForm, vlFreeForm(ffd_identity, 1))
CALL(vlProject, vlvector p = {.5, .5, .5}; (void)vlProject(p))
CALL(vlRenderType, vlRenderType(VL_DVR))
CALL(vlSurface, vlSurface(VL_O, .5))
CALL(vlToggle, vlToggle(VL_VISIBLE, VL_TRUE))
CALL(vlStepSize, vlStepSize(1., 1.))
CALL(vlRayDepth, vlRayDepth(2))
CALL(vlBackground, vlBackground(0., 0., 0.))
CALL(vlParallel, vlParallel("localhost", apt_no_slave, 0, NULL, 0, 1))
CALL(vlIsParent, (void)vlIsParent())
CALL(vlAmbient, vlAmbient(1., 1., 1., .1))
CALL(vlPointLight, vlPointLight(0., 0., -10., VL_NOATTENUATION, 1., 1., 1., 1.))
CALL(vlDirectionalLight, vlDirectionalLight(0., 0., 1., 1., 1., 1., 1.))
CALL(vlCamera, vlcamera c = apt_camera(); vlCamera(&c))
CALL(vluCamera, vluCamera(0., 0., -10., 0., 0., 0.))
CALL(vlImage, vlImage(img_path, 1., 2, 2))
CALL(vlSuperSample, vlSuperSample(1))
CALL(vlWindow, vlWindow(0, 0, 1, 1))
CALL(vlRenderTexture, vlRenderTexture(VL_PLANEZ1, rtex_path, VL_8BIT, 2, 2))
CALL(vlVoxelize, vlvoxelize v = apt_voxelize(VL_O, 0., 1., 2, vox_path); vlVoxelize(&v))

/* ---- the table ------------------------------------------------------------- */

#define KEEP 0xff    /* the command leaves the flag as it was (vlError) */

typedef struct row {
    const char *name;
    void (*call)(void);
    int scope;        /* places where the command is legal */
    vlenum ok;        /* the flag where it is legal */
    int delta;        /* blocks it opens (+) or closes (-) where legal */
} row;

#define R(name, scope) {#name, c_##name, scope, ERR_OK, 0},
static const row rows[] = {
    {"vlInit", c_vlInit, 0, ERR_OK, 0},                /* before all: never in a block */
    {"vlEnd", c_vlEnd, SBLOCK, ERR_OK, -1},
    {"vlScene", c_vlScene, S1, ERR_OK, +1},
    {"vlObject", c_vlObject, SOBJECT, ERR_OK, +1},
    {"vlError", c_vlError, S7, KEEP, 0},
    {"vlErrorString", c_vlErrorString, S7, KEEP, 0}, /* addition: "any time", sets nothing */
    R(vlLoad, S4)
    R(vlDatasetDim, S7)
    R(vlSet, S6)
    R(vlDataset, S6)
    R(vlInterpolationType, S9)
    R(vlMapping, S4)
    R(vlMap, S6)
    R(vlLathe, S6)
    R(vlTrajectory, S4)
    R(vlSweep, S6)
    R(vlTexture, S6)
    R(vlTile, S6)
    R(vlFunction, S6)
    R(vlField, S10)
    R(vlChildCount, S10)
    R(vlChildHit, S10)
    R(vlChildField, S10)
    R(vlChildNormal, S10)
    R(vlEstimateNormal, S3)
    R(vlNeighborhood, S2)
    R(vlNormal, S3)
    R(vlGetNormal, S12)
    R(vlFlipNormal, S11)
    R(vlScale, S3)
    R(vlRotate, S3)
    R(vlTranslate, S3)
    R(vlFlipAxis, S3)
    R(vlFlipPlane, S3)
    R(vlSTF, S3)
    R(vlBoundary, S3)
    R(vlFreeForm, S3)
    R(vlProject, S5)
    R(vlRenderType, S2)
    R(vlSurface, SSURFACE)
    R(vlToggle, S2)
    R(vlStepSize, S2)
    R(vlRayDepth, S2)
    R(vlBackground, S2)
    {"vlParallel", c_vlParallel, S1, ERR_PVM, 0},   /* no such slave program */
    R(vlIsParent, S7)
    R(vlAmbient, S2)
    R(vlPointLight, S2)
    R(vlDirectionalLight, S2)
    R(vlCamera, S2)
    R(vluCamera, S2)
    R(vlImage, S2)
    R(vlSuperSample, S2)
    R(vlWindow, S2)
    R(vlRenderTexture, S3)
    R(vlVoxelize, S2)
};
#define N_ROWS ((int)(sizeof rows / sizeof rows[0]))

static vlenum expected(const row *r, int place)
{
    if (!(r->scope & (1 << place)))
        return r->ok == KEEP ? ERR_BADPARAMS : ERR_OUTSIDESCOPE;
    return r->ok == KEEP ? ERR_BADPARAMS : r->ok;
}

/* The flag made ERR_BADPARAMS: vlDatasetDim (scope 7) with NULL vectors. */
static vlenum poison(void)
{
    vlDatasetDim(APT_VOL, NULL, NULL);
    return vlError();
}

static void prepare_paths(void)
{
    apt_files();
    snprintf(img_path, sizeof img_path, "%s", vlt_path("scope.ppm"));
    snprintf(vox_path, sizeof vox_path, "%s", vlt_path("scope-vox.vlb"));
    snprintf(rtex_path, sizeof rtex_path, "%s", vlt_path("scope-rtex.pgm"));
    snprintf(run_vox_path, sizeof run_vox_path, "%s", vlt_path("scope-run.vlb"));
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                ffd_identity[i][j][k][0] = i / 3.;
                ffd_identity[i][j][k][1] = j / 3.;
                ffd_identity[i][j][k][2] = k / 3.;
            }
}

/* ---- modelling places ------------------------------------------------------ */

/* vlInit, the shared resources, then the blocks of place opened. */
static void open_place(int place)
{
    vlInit();
    assert_vlerror(ERR_OK);
    assert_true(apt_resources());
    for (int d = 1; d < place_depth[place]; d++) {
        if (d == 1)
            vlScene();
        else
            vlObject();
        assert_vlerror(ERR_OK);
    }
}

static void test_modelling_places(void **state)
{
    (void)state;
    int bad = 0;
    for (int i = 0; i < N_ROWS; i++)
        for (int place = P_TOP; place <= P_CHILD; place++) {
            const row *r = &rows[i];
            open_place(place);
            assert_int_equal(poison(), ERR_BADPARAMS);
            r->call();
            vlenum got = vlError();
            vlenum want = expected(r, place);
            int closes = apt_close_all();
            int legal = (r->scope >> place) & 1;
            int want_closes = place_depth[place] + (legal ? r->delta : 0);
            if (got != want) {
                fprintf(stderr, "%s in %s: %s, expected %s\n", r->name, place_name[place],
                        vlErrorString(got), vlErrorString(want));
                bad++;
            }
            if (closes != want_closes) {
                fprintf(stderr, "%s in %s: %d blocks open afterwards, expected %d\n", r->name,
                        place_name[place], closes, want_closes);
                bad++;
            }
            assert_int_not_equal(closes, -1);   /* the next row needs a fresh vlInit */
        }
    assert_int_equal(bad, 0);
}

/* ---- render-time places: the table run inside each kind of callback ------- */

static vlenum cb_got[N_PLACES][N_ROWS], cb_poison[N_PLACES][N_ROWS];
static int cb_done[N_PLACES];
static _Thread_local int cb_busy;            /* a table is running on this thread */
static pthread_mutex_t cb_lock = PTHREAD_MUTEX_INITIALIZER;

/* Run the table once for place (the first call of that kind), then leave
 * the callback's flag at ERR_OUTSIDESCOPE, which its caller must not see. */
static void record(int place)
{
    int mine = 0;
    if (!cb_busy) {
        pthread_mutex_lock(&cb_lock);
        mine = !cb_done[place];
        cb_done[place] = 1;
        pthread_mutex_unlock(&cb_lock);
    }
    if (mine) {
        cb_busy = 1;
        for (int i = 0; i < N_ROWS; i++) {
            cb_poison[place][i] = poison();
            rows[i].call();
            cb_got[place][i] = vlError();
        }
        cb_busy = 0;
    }
    vlScale(1., 1., 1.);
}

static void rec_field(vlvector p, void *misc) { (void)p; (void)misc; record(P_FIELDFN); }
static void rec_stf(vlvector p, void *misc) { (void)p; (void)misc; record(P_STF); }
static void rec_normal(vlvector n, vlvector p, void *misc) { (void)n; (void)p; (void)misc; record(P_NORMALFN); }
static void rec_scale(vlfloat sc[2], vlfloat t) { (void)sc; (void)t; record(P_TRAJFN); }

static void test_callback_places(void **state)
{
    (void)state;
    setenv("VL_THREADS", "1", 1);
    memset(cb_done, 0, sizeof cb_done);
    vlInit();
    assert_true(apt_resources());
    vlScene();
    static double line[] = {.5, .5, 0., .5, .5, 1.};
    vlTrajectory(APT_FREE, VL_LINE, line, rec_scale, NULL);
    assert_vlerror(ERR_OK);
    vlObject();                              /* the parent, owning the callbacks */
    vlSTF(rec_stf, NULL);
    assert_vlerror(ERR_OK);
    /* a sweep along it calls the trajectory's scale function at each sample */
    vlSweep(VL_B, APT_IMG, APT_FREE, VL_FALSE);
    assert_vlerror(ERR_OK);
    /* the normal function before the field function: voxelising VL_O needs
     * the field function, which reads everything, so the normal one runs */
    vlNormal(rec_normal, NULL);
    assert_vlerror(ERR_OK);
    vlFunction(VL_O | VL_R | VL_G | VL_B, rec_field, NULL);
    assert_vlerror(ERR_OK);
    vlObject();                              /* child 0, for the vlChild* commands */
    vlSet(VL_O, .5);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlvoxelize v = apt_voxelize(VL_O, .25, .75, 2, run_vox_path);
    vlVoxelize(&v);
    assert_vlerror(ERR_OK);
    vlEnd();                                 /* runs the callbacks */
    /* the callbacks left ERR_OUTSIDESCOPE behind: not this thread's flag */
    assert_vlerror(ERR_OK);
    vlEnd();
    assert_vlerror(ERR_OK);
    assert_false(apt_live());

    int bad = 0;
    for (int place = P_FIELDFN; place < N_PLACES; place++) {
        if (!cb_done[place]) {
            fprintf(stderr, "%s never ran\n", place_name[place]);
            bad++;
            continue;
        }
        for (int i = 0; i < N_ROWS; i++) {
            vlenum want = expected(&rows[i], place);
            if (cb_poison[place][i] != ERR_BADPARAMS) {
                fprintf(stderr, "vlDatasetDim(NULL) in %s: %s, expected ERR_BADPARAMS\n",
                        place_name[place], vlErrorString(cb_poison[place][i]));
                bad++;
            } else if (cb_got[place][i] != want) {
                fprintf(stderr, "%s in %s: %s, expected %s\n", rows[i].name, place_name[place],
                        vlErrorString(cb_got[place][i]), vlErrorString(want));
                bad++;
            }
        }
    }
    assert_int_equal(bad, 0);
    unsetenv("VL_THREADS");
}

/* ---- before vlInit and after the final vlEnd ---------------------------- */

/* Commands with arguments that would fail if the command ran. */
static void failing_calls(void)
{
    vlScale(-1., 1., 1.);
    vlRayDepth(-1);
    vlDatasetDim(APT_VOL, NULL, NULL);
    vlLoad(APT_FREE, NULL);
    vlMapping(APT_FREE, VL_RAMP, 0, 0, NULL);
    vlTrajectory(APT_FREE, 99, NULL, NULL, NULL);
    vlParallel(NULL, NULL, 0, NULL, 0, 0);
    (void)vlField(VL_O | VL_R);
    vlInterpolationType(99, 0., 0.);
    vlCamera(NULL);
    vlVoxelize(NULL);
}

/* Every command but vlInit does nothing and leaves the flag at ERR_OK
 * (which the flag is before the first vlInit, and after a successful
 * final vlEnd); the number that did not. */
static int dead_calls(const char *when)
{
    int bad = 0;
    for (int i = 0; i < N_ROWS; i++) {
        if (rows[i].call == c_vlInit)
            continue;
        rows[i].call();
        if (vlError() != ERR_OK) {
            fprintf(stderr, "%s %s: %s, expected the flag untouched\n", rows[i].name, when,
                    vlErrorString(vlError()));
            bad++;
        }
    }
    return bad;
}

static void test_before_init(void **state)
{
    (void)state;
    prepare_paths();
    /* API.md: before the first vlInit the flag is ERR_OK */
    assert_vlerror(ERR_OK);
    failing_calls();
    assert_vlerror(ERR_OK);
    assert_int_equal(dead_calls("before vlInit"), 0);
    assert_false(apt_live());
    /* nothing done before vlInit is there after it: a clean top block */
    vlInit();
    assert_vlerror(ERR_OK);
    vlParallel("localhost", apt_no_slave, 0, NULL, 0, 1);   /* scope 1: top block */
    assert_vlerror(ERR_PVM);
    vlEnd();
    assert_vlerror(ERR_OK);
    assert_false(apt_live());
}

static void test_after_final_end(void **state)
{
    (void)state;
    vlInit();
    vlScene();
    vlObject();
    vlEnd();
    vlEnd();
    vlEnd();                                 /* the final vlEnd */
    assert_vlerror(ERR_OK);
    failing_calls();
    assert_vlerror(ERR_OK);
    assert_int_equal(dead_calls("after the final vlEnd"), 0);
    assert_false(apt_live());
}

/* ---- the flag is that of the most recent command -------------------------- */

typedef struct step { const char *what; void (*call)(void); vlenum want; } step;

static void s_scene(void) { vlScene(); }
static void s_object(void) { vlObject(); }
static void s_end(void) { vlEnd(); }
static void s_badscale(void) { vlScale(-1., 1., 1.); }
static void s_translate(void) { vlTranslate(1., 0., 0.); }
static void s_error(void) { (void)vlError(); }
static void s_raydepth_obj(void) { vlRayDepth(2); }
static void s_badmap(void) { vlMap(VL_R, VL_O, APT_FREE, 1); }
static void s_set(void) { vlSet(VL_O, 1.); }
static void s_scene_in_object(void) { vlScene(); }

static const step steps[] = {
    {"vlScene", s_scene, ERR_OK},
    {"vlObject", s_object, ERR_OK},
    {"vlScale(-1,1,1)", s_badscale, ERR_BADPARAMS},
    {"vlError", s_error, ERR_BADPARAMS},          /* reading it does not clear it */
    {"vlError again", s_error, ERR_BADPARAMS},
    {"vlTranslate", s_translate, ERR_OK},         /* success clears it (unlike OpenGL) */
    {"vlRayDepth in an object", s_raydepth_obj, ERR_OUTSIDESCOPE},
    {"vlMap of an unknown mapping", s_badmap, ERR_BADID}, /* a later error replaces it */
    {"vlScene in an object", s_scene_in_object, ERR_OUTSIDESCOPE},
    {"vlSet", s_set, ERR_OK},
    {"vlEnd (object)", s_end, ERR_OK},
    {"vlEnd (scene)", s_end, ERR_OK},
};

static void test_most_recent(void **state)
{
    (void)state;
    vlInit();
    assert_true(apt_resources());
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++) {
        steps[i].call();
        if (vlError() != steps[i].want)
            fail_msg("step %zu, %s: %s, expected %s", i, steps[i].what, vlErrorString(vlError()),
                     vlErrorString(steps[i].want));
    }
    vlEnd();
    assert_false(apt_live());
}

/* ---- a callback's errors stay in the callback ------------------------------ */

static atomic_int mt_calls, mt_wrong;

/* Each sample: a success, an error, a success, an error, each checked. */
static void mt_field(vlvector p, void *misc)
{
    (void)misc;
    vlSet(VL_O, p[0]);
    if (vlError() != ERR_OK)
        atomic_fetch_add(&mt_wrong, 1);
    vlEnd();
    if (vlError() != ERR_OUTSIDESCOPE)
        atomic_fetch_add(&mt_wrong, 1);
    if (vlField(VL_O) != p[0] || vlError() != ERR_OK)
        atomic_fetch_add(&mt_wrong, 1);
    (void)vlField(VL_O | VL_R);
    if (vlError() != ERR_BADPARAMS)
        atomic_fetch_add(&mt_wrong, 1);
    atomic_fetch_add(&mt_calls, 1);
}

/* In a spatial transfer function vlField runs the program (mt_field), whose
 * last command failed: vlField itself succeeded, so the STF sees ERR_OK. */
static void mt_stf(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    (void)vlField(VL_O);
    if (vlError() != ERR_OK)
        atomic_fetch_add(&mt_wrong, 1);
    vlScene();                               /* refused, side effects and all */
    if (vlError() != ERR_OUTSIDESCOPE)
        atomic_fetch_add(&mt_wrong, 1);
}

static void run_mt_scene(const char *threads)
{
    setenv("VL_THREADS", threads, 1);
    atomic_store(&mt_calls, 0);
    atomic_store(&mt_wrong, 0);
    vlInit();
    vlScene();
    vlObject();
    vlSTF(mt_stf, NULL);
    vlFunction(VL_O, mt_field, NULL);
    vlEnd();
    vlvoxelize v = apt_voxelize(VL_O, .25, .75, 4, run_vox_path);
    vlVoxelize(&v);
    assert_vlerror(ERR_OK);
    (void)vlField(VL_O | VL_R);              /* this thread's flag: ERR_OUTSIDESCOPE */
    assert_vlerror(ERR_OUTSIDESCOPE);
    vlEnd();
    assert_vlerror(ERR_OK);                  /* vlEnd's own outcome */
    vlScale(-1., 1., 1.);
    assert_vlerror(ERR_OUTSIDESCOPE);        /* back in the top block, not a scene */
    vlEnd();
    assert_vlerror(ERR_OK);
    unsetenv("VL_THREADS");
    assert_true(atomic_load(&mt_calls) >= 64);
    assert_int_equal(atomic_load(&mt_wrong), 0);
}

static void test_callback_flag_one_thread(void **state) { (void)state; run_mt_scene("1"); }
static void test_callback_flag_threads(void **state) { (void)state; run_mt_scene("4"); }

/* ---- ERR_INCOMPLETE and vlEnd closing the scene anyway ------------------- */

typedef struct incomplete_case {
    const char *what;
    int camera, image, voxelize;
    vlenum want;
} incomplete_case;

static const incomplete_case incomplete_cases[] = {
    {"camera, no image", 1, 0, 0, ERR_INCOMPLETE},
    {"image, no camera", 0, 1, 0, ERR_INCOMPLETE},
    {"camera and vlVoxelize, no image", 1, 0, 1, ERR_OK},
    {"image and vlVoxelize, no camera", 0, 1, 1, ERR_OK},
    {"neither", 0, 0, 0, ERR_OK},
    {"only vlVoxelize", 0, 0, 1, ERR_OK},
    {"camera and image", 1, 1, 0, ERR_OK},
};

static void test_incomplete(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof incomplete_cases / sizeof incomplete_cases[0]; i++) {
        const incomplete_case *c = &incomplete_cases[i];
        vlInit();
        vlScene();
        vlObject();
        vlSet(VL_O, .1);
        vlEnd();
        if (c->camera) {
            vlcamera cam = apt_camera();
            vlCamera(&cam);
        }
        if (c->image)
            vlImage(img_path, 1., 2, 2);
        if (c->voxelize) {
            vlvoxelize v = apt_voxelize(VL_O, 0., 1., 2, vox_path);
            vlVoxelize(&v);
        }
        assert_vlerror(ERR_OK);
        vlEnd();
        if (vlError() != c->want)
            fail_msg("%s: vlEnd gave %s, expected %s", c->what, vlErrorString(vlError()),
                     vlErrorString(c->want));
        /* the scene is closed either way: back in the top block */
        vlRayDepth(2);
        if (vlError() != ERR_OUTSIDESCOPE)
            fail_msg("%s: after vlEnd vlRayDepth gave %s: the scene is still open", c->what,
                     vlErrorString(vlError()));
        vlScene();
        assert_vlerror(ERR_OK);
        vlEnd();
        assert_vlerror(ERR_OK);
        vlEnd();
        assert_vlerror(ERR_OK);
        assert_false(apt_live());
    }
}

/* Each test starts with vlib closed, whatever an earlier failure left. */
static int reset(void **state)
{
    (void)state;
    unsetenv("VL_THREADS");
    return apt_close_all() < 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_before_init, reset),   /* first: nothing has run vlInit yet */
        cmocka_unit_test_setup(test_modelling_places, reset),
        cmocka_unit_test_setup(test_callback_places, reset),
        cmocka_unit_test_setup(test_after_final_end, reset),
        cmocka_unit_test_setup(test_most_recent, reset),
        cmocka_unit_test_setup(test_callback_flag_one_thread, reset),
        cmocka_unit_test_setup(test_callback_flag_threads, reset),
        cmocka_unit_test_setup(test_incomplete, reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
