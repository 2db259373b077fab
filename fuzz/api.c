/*
 * api.c - the API driver (see fuzz.h and the byte code in api_ops.h): a
 * byte string is run as a program of vl* commands.
 *
 * Besides "nothing crashes, leaks or trips a sanitizer", the driver keeps
 * a model of the block stack and holds the library to the promises of
 * API.md that it can judge without re-implementing it:
 *
 *   - every command leaves an error code ERR_OK .. ERR_PVM;
 *   - before vlInit and after the final vlEnd a command leaves the flag
 *     alone; outside its scope (API.md Scopes) it sets ERR_OUTSIDESCOPE;
 *   - vlScene and vlObject open a block when they succeed and nothing
 *     when they fail; vlEnd closes one block whatever it reports; the
 *     model is compared with what probes of the library show;
 *   - in callbacks: a command outside the callback's scope gives
 *     ERR_OUTSIDESCOPE, vlSet in a field function succeeds exactly for the
 *     fields the function may set, vlField succeeds for one field,
 *     vlChildHit for an index below vlChildCount;
 *   - vlError does not change the flag.
 *
 * Callbacks run scripts (VFZ_COPS) decoded from the program when the
 * command that registers them is read, so that a render worker reads
 * nothing but constant data.  A program may also arm fault injection
 * (vl_alloc_fail_at); from then on ERR_INSUFFICIENTMEMORY is accepted
 * from any command.  At the end every block still open is closed.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api_ops.h"
#include "fuzz.h"
#include "place.h"
#include "util/util.h"
#include "vlu.h"

/* ---- reading the program ------------------------------------------------ */

typedef struct reader {
    const uint8_t *p;
    size_t n, at;
} reader;

static unsigned u8(reader *r) { return r->at < r->n ? r->p[r->at++] : 0; }

/* The choosers' tables (api_ops.h): the byte code, so the order stays. */
const double vfz_flt[VFZ_NFLT] = {
    0, 1, -1, .5, NAN, INFINITY, -INFINITY, 1e300, 1e-300, DBL_MAX, -0.0, 2,
    10, 100, .25, .75, -100, 1e17, 4.9e-324, 1.5, -.5, 3, .1, 1e9,
};
const double vfz_mflt[VFZ_NMFLT] = {1, 2, 4, 8, .5, .25, 16, 3, -4, .1, 0, -1, NAN, INFINITY, 1e-300, 1.5};
const int vfz_size[VFZ_NSIZE] = {0, -1, 1, 2, 3, 4, 5, 65537, INT_MAX, INT_MIN};
const int vfz_fields[VFZ_NFIELDS] = {VL_O, VL_R, VL_G, VL_B, VL_KA, VL_KD, VL_KS, VL_N, VL_RFR, VL_F,
                                     VL_O | VL_R | VL_G | VL_B, 0x3ff, 0, 0x400, -1,
                                     VL_R | VL_G | VL_B | VL_KA | VL_KD | VL_KS | VL_N};
const char *const vfz_out[VFZ_NOUT] = {"out.ppm", "out.pgm", "out.png", "out.bmp", "out.tga", "out.jpg",
                                       NULL, "", "nosuch/out.ppm", "adir", "out", "out.vox.vlb",
                                       "out.pfm"};
const char *const vfz_in[VFZ_NIN] = {"v222.vlb", "f333.vlb", "c2.vlb", "g.pgm", "c.ppm", "i.png",
                                     NULL, "missing.vlb", "adir", "empty", "out.vox.vlb", "out.pgm"};

static double flt(reader *r)
{
    unsigned b = u8(r);
    if (b < VFZ_NFLT)
        return vfz_flt[b];
    if (b == VFZ_RAW) {
        unsigned char raw[8];
        for (int i = 0; i < 8; i++)
            raw[i] = (unsigned char)u8(r);
        double d;
        memcpy(&d, raw, sizeof d);
        return d;
    }
    return (double)(b - VFZ_NFLT - 1) / 8 - 4;
}

static double mflt(reader *r) { return vfz_mflt[u8(r) % VFZ_NMFLT]; }

static int id(reader *r)
{
    unsigned b = u8(r) % 8;
    return b < 6 ? (int)b : b == 6 ? INT_MAX - 1 : INT_MAX;
}

static int size(reader *r) { return vfz_size[u8(r) % VFZ_NSIZE]; }

static int fields(reader *r) { return vfz_fields[u8(r) % VFZ_NFIELDS]; }

static vlenum enm(reader *r)
{
    unsigned b = u8(r) % 12;
    return (vlenum)(b == 11 ? 255 : b);
}

static vlbool bln(reader *r) { return (vlbool)u8(r); }

/* A name of vfz_out or vfz_in: in the scratch folder; NULL and "" as they are. */
static const char *scratch_name(const char *name) { return name && name[0] ? vfz_path(name) : name; }

static const char *out_name(reader *r) { return scratch_name(vfz_out[u8(r) % VFZ_NOUT]); }

static const char *in_name(reader *r) { return scratch_name(vfz_in[u8(r) % VFZ_NIN]); }

/* ---- costs ---------------------------------------------------------------
 * Valid programs that are merely slow would stall a fuzzing run: a step
 * of 1e-300 (a ray of 1e300 samples), objects scaled up by 16^17 or
 * deformed by control points 1e17 away (as many samples across), and a
 * free-form grid of 32^3 cells under the fuzzer's instrumentation.  A
 * ray's samples are its length over the step, without a cap.  The fuzz targets are built with
 * VFZ_CHEAP and keep those arguments small; the regression test builds
 * the drivers without it.  (Bugs are never steered around: every one the
 * fuzzers found is fixed and replayed by tests/fault/test_fuzz_regress.) */
static double grown;                          /* product of the scale factors > 1 so far */
#ifdef VFZ_CHEAP
static const int cheap = 1;
#else
static const int cheap = 0;
#endif

/* ---- checking ------------------------------------------------------------- */

#define BIT(code) (1u << (code))

static int armed;                      /* fault injection armed in this program */

static void expect(const char *what, unsigned allowed)
{
    vlenum e = vlError();
    if (e > ERR_PVM)
        vfz_fail("%s left error code %d", what, e);
    if (armed)
        allowed |= BIT(ERR_INSUFFICIENTMEMORY);
    if (!(allowed & BIT(e)))
        vfz_fail("%s left %s (allowed mask 0x%x)", what, vlErrorString(e), allowed);
}

/* ---- callbacks ------------------------------------------------------------ */

typedef struct cop {
    unsigned char code, b, kind, axis;
    int d1, d2, i1, i2;
    vlenum e;
    double f[3];
} cop;

typedef struct script {
    int n, self;
    cop ops[VFZ_MAXCOPS];
} script;

/* A script bound to a vlFunction call: the fields it may set. */
typedef struct binding {
    const script *s;
    int mask;
} binding;

static script scripts[VFZ_MAXSCRIPTS];
static int n_scripts;
static binding bindings[2 * VFZ_MAXSCRIPTS];
static int n_bindings;

enum { W_FIELD, W_STF, W_NORMAL };

static int valid_fields(int f) { return f > 0 && !(f & ~0x3ff); }
static int one_field(int f) { return f > 0 && f <= 0x200 && !(f & (f - 1)); }

static double eval_x(const cop *c, const double p[3], double acc)
{
    double v = c->f[0];
    switch (c->kind % VFZ_NX) {
    case VFZ_X_CONST: return v;
    case VFZ_X_COORD: return p[c->axis] * v;
    case VFZ_X_BALL: {
        double d[3] = {p[0] - .5, p[1] - .5, p[2] - .5};
        return v * (1 - 2 * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    }
    case VFZ_X_ACC: return acc;
    case VFZ_X_ACCSCALE: return acc * v;
    default: return p[c->axis] > v;
    }
}

static void cb_field(vlvector p, void *misc);

/* Commands that no callback may call: each must give ERR_OUTSIDESCOPE. */
static void outside(int which)
{
    static double map[] = {0, 0, 1, 1};
    static const char *names[12] = {"vlScene", "vlObject", "vlEnd", "vlInit", "vlScale", "vlEstimateNormal",
                                    "vlLoad", "vlCamera", "vlImage", "vlSurface", "vlMapping", "vlVoxelize"};
    switch (which) {
    case 0: vlScene(); break;
    case 1: vlObject(); break;
    case 2: vlEnd(); break;
    case 3: vlInit(); break;
    case 4: vlScale(2, 2, 2); break;
    case 5: vlEstimateNormal(); break;
    case 6: vlLoad(5, (vlstring)vfz_path("v222.vlb")); break;
    case 7: vlCamera(NULL); break;
    case 8: vlImage((vlstring)vfz_path("cb.ppm"), 1, 2, 2); break;
    case 9: vlSurface(VL_F, .5); break;
    case 10: vlMapping(5, VL_RAMP, 1, 2, map); break;
    default: vlVoxelize(NULL); break;
    }
    char what[64];
    snprintf(what, sizeof what, "%s in a callback", names[which]);
    expect(what, BIT(ERR_OUTSIDESCOPE));
}

static void run_script(const script *s, int mask, double *p, double *N, int where)
{
    double acc = 0, q[3], n[3];
    int in_fn = where == W_FIELD, called = 0;
    for (int i = 0; i < s->n; i++) {
        const cop *c = &s->ops[i];
        switch (c->code) {
        case VFZ_C_SET:
            vlSet(c->d1, eval_x(c, p, acc));
            expect("vlSet in a callback",
                   !in_fn ? BIT(ERR_OUTSIDESCOPE)
                   : valid_fields(c->d1) && !(c->d1 & ~mask) ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            break;
        case VFZ_C_FIELD:
            acc = vlField(c->d1);
            expect("vlField in a callback", one_field(c->d1) ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            break;
        case VFZ_C_CHILDCOUNT:
            acc = vlChildCount();
            expect("vlChildCount in a callback", BIT(ERR_OK));
            break;
        case VFZ_C_CHILDHIT: {
            int k = vlChildCount(), ci = c->b % 4 - 1;
            acc = vlChildHit(ci);
            expect("vlChildHit in a callback", ci >= 0 && ci < k ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            break;
        }
        case VFZ_C_CHILDFIELD: {
            int k = vlChildCount(), ci = c->b % 4 - 1;
            acc = vlChildField(c->d1, ci);
            expect("vlChildField in a callback",
                   ci >= 0 && ci < k && one_field(c->d1) ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            break;
        }
        case VFZ_C_CHILDNORMAL: {
            int k = vlChildCount(), ci = c->b % 4 - 1;
            vlChildNormal(c->b & 8 ? NULL : n, ci);
            expect("vlChildNormal in a callback",
                   ci >= 0 && ci < k && !(c->b & 8) ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            break;
        }
        case VFZ_C_GETNORMAL:
            n[0] = 0;
            vlGetNormal(c->b & 1 ? NULL : n);
            expect("vlGetNormal in a callback", where == W_NORMAL ? BIT(ERR_OUTSIDESCOPE)
                                               : c->b & 1 ? BIT(ERR_BADPARAMS) : BIT(ERR_OK));
            acc = n[0];
            break;
        case VFZ_C_FLIPNORMAL:
            vlFlipNormal();
            expect("vlFlipNormal in a callback", where == W_STF ? BIT(ERR_OUTSIDESCOPE) : BIT(ERR_OK));
            break;
        case VFZ_C_PROJECT:
            vl_v3_copy(q, p);
            if (vlProject(c->b & 1 ? NULL : q))
                acc = q[0];
            expect("vlProject in a callback",
                   !in_fn ? BIT(ERR_OUTSIDESCOPE)
                   : c->b & 1 ? BIT(ERR_BADPARAMS) : BIT(ERR_OK) | BIT(ERR_OUTSIDESCOPE));
            break;
        case VFZ_C_MOVE:
            p[c->axis] = p[c->axis] * c->f[0] + c->f[1];
            break;
        case VFZ_C_SETN:
            if (N)
                vl_v3_set(N, c->f[0], c->f[1], c->f[2]);
            break;
        case VFZ_C_DATASET:
            vlDataset(c->d1, c->i1, (vlbool)c->b);
            expect("vlDataset in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE)
                                              : BIT(ERR_OK) | BIT(ERR_BADPARAMS) | BIT(ERR_BADID));
            break;
        case VFZ_C_MAP:
            vlMap(c->d1, c->d2, c->i1, c->i2);
            expect("vlMap in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE)
                                          : BIT(ERR_OK) | BIT(ERR_BADPARAMS) | BIT(ERR_BADID));
            break;
        case VFZ_C_TILE:
            vlTile(c->d1, c->f[0], c->f[1], c->f[2]);
            expect("vlTile in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE) : BIT(ERR_OK) | BIT(ERR_BADPARAMS));
            break;
        case VFZ_C_LATHE:
            vlLathe(c->d1, c->i1, c->f[0], (vlbool)c->b);
            expect("vlLathe in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE)
                                            : BIT(ERR_OK) | BIT(ERR_BADPARAMS) | BIT(ERR_BADID));
            break;
        case VFZ_C_SWEEP:
            vlSweep(c->d1, c->i1, c->i2, (vlbool)c->b);
            expect("vlSweep in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE)
                                            : BIT(ERR_OK) | BIT(ERR_BADPARAMS) | BIT(ERR_BADID));
            break;
        case VFZ_C_TEXTURE:
            vlTexture(c->d1, c->e, c->i1, (vlbool)c->b);
            expect("vlTexture in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE)
                                              : BIT(ERR_OK) | BIT(ERR_BADPARAMS) | BIT(ERR_BADID));
            break;
        case VFZ_C_INTERP:
            vlInterpolationType(c->e, c->f[0], c->f[1]);
            expect("vlInterpolationType in a callback",
                   !in_fn ? BIT(ERR_OUTSIDESCOPE) : BIT(ERR_OK) | BIT(ERR_BADPARAMS));
            break;
        case VFZ_C_FUNCTION: {
            /* only a later script, once per script: no recursion, no blow-up */
            int j = c->b % VFZ_MAXSCRIPTS;
            if (called || j <= s->self || j >= n_scripts)
                break;
            called = 1;
            binding b = {&scripts[j], c->d1};
            /* the binding lives on this stack: the function runs at once */
            vlFunction(c->d1, cb_field, &b);
            expect("vlFunction in a callback", !in_fn ? BIT(ERR_OUTSIDESCOPE)
                                               : valid_fields(c->d1) && !(c->d1 & ~mask)
                                                     ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            /* the outer function's context is back */
            if (in_fn) {
                vlField(VL_O);
                expect("vlField after a nested vlFunction", BIT(ERR_OK));
            }
            break;
        }
        case VFZ_C_OUTSIDE:
            outside(c->b % 12);
            break;
        case VFZ_C_VLU: {
            static void (*const fn[4])(vlvector, void *) = {vluSphere, vluBox, vluTorus, vluCylinder};
            vlvector pc;
            vl_v3_copy(pc, p);
            fn[c->b % 4](pc, NULL);
            expect("a vlu field function in a callback",
                   !in_fn ? BIT(ERR_OUTSIDESCOPE) : (mask & VL_F) ? BIT(ERR_OK) : BIT(ERR_BADPARAMS));
            break;
        }
        default:
            acc = c->f[0];
            break;
        }
    }
}

static void cb_field(vlvector p, void *misc)
{
    const binding *b = misc;
    run_script(b->s, b->mask, p, NULL, W_FIELD);
}

static void cb_stf(vlvector p, void *misc) { run_script(misc, 0, p, NULL, W_STF); }

static void cb_normal(vlvector N, vlvector p, void *misc) { run_script(misc, 0, p, N, W_NORMAL); }

/* Trajectory callbacks (they have no misc): four of each. */
static void scale_one(vlfloat s[2], vlfloat t) { s[0] = s[1] = 1 + 0 * t; }
static void scale_bad(vlfloat s[2], vlfloat t)
{
    s[0] = NAN;
    s[1] = t > .5 ? INFINITY : -1;
}
static void scale_zero(vlfloat s[2], vlfloat t)
{
    (void)t;
    s[0] = s[1] = 0;
    /* not a field function: vlField is out of scope */
    (void)vlField(VL_O);
    expect("vlField in a trajectory callback", BIT(ERR_OUTSIDESCOPE));
}
static void up_y(vlvector u, vlfloat t) { vl_v3_set(u, 0, 1, t); }
static void up_zero(vlvector u, vlfloat t)
{
    (void)t;
    vl_v3_set(u, 0, 0, 0);
}
static void up_nan(vlvector u, vlfloat t) { vl_v3_set(u, NAN, t, INFINITY); }

static void (*const scales[4])(vlfloat[2], vlfloat) = {NULL, scale_one, scale_bad, scale_zero};
static void (*const ups[4])(vlvector, vlfloat) = {NULL, up_y, up_zero, up_nan};

/* Decode a script (the P argument). */
static const script *read_script(reader *r)
{
    int n = (int)(u8(r) % VFZ_MAXCOPS);
    script tmp = {.n = n, .self = n_scripts};
    for (int i = 0; i < n; i++) {
        cop *c = &tmp.ops[i];
        c->code = (unsigned char)(u8(r) % VFZ_NCOPS);
        switch (c->code) {
        case VFZ_C_SET:
            c->d1 = fields(r);
            c->kind = (unsigned char)u8(r);
            c->axis = (unsigned char)(c->kind / VFZ_NX % 3);
            c->f[0] = flt(r);
            break;
        case VFZ_C_FIELD: c->d1 = fields(r); break;
        case VFZ_C_CHILDFIELD: c->d1 = fields(r); c->b = (unsigned char)u8(r); break;
        case VFZ_C_CHILDHIT: case VFZ_C_CHILDNORMAL: case VFZ_C_GETNORMAL: case VFZ_C_PROJECT:
        case VFZ_C_OUTSIDE: case VFZ_C_VLU:
            c->b = (unsigned char)u8(r);
            break;
        case VFZ_C_MOVE:
            c->axis = (unsigned char)(u8(r) % 3);
            c->f[0] = flt(r);
            c->f[1] = flt(r);
            break;
        case VFZ_C_SETN: case VFZ_C_TILE:
            if (c->code == VFZ_C_TILE)
                c->d1 = fields(r);
            c->f[0] = flt(r);
            c->f[1] = flt(r);
            c->f[2] = flt(r);
            break;
        case VFZ_C_DATASET: c->d1 = fields(r); c->i1 = id(r); c->b = (unsigned char)u8(r); break;
        case VFZ_C_MAP: c->d1 = fields(r); c->d2 = fields(r); c->i1 = id(r); c->i2 = id(r); break;
        case VFZ_C_LATHE: c->d1 = fields(r); c->i1 = id(r); c->f[0] = flt(r); c->b = (unsigned char)u8(r); break;
        case VFZ_C_SWEEP: c->d1 = fields(r); c->i1 = id(r); c->i2 = id(r); c->b = (unsigned char)u8(r); break;
        case VFZ_C_TEXTURE: c->d1 = fields(r); c->e = enm(r); c->i1 = id(r); c->b = (unsigned char)u8(r); break;
        case VFZ_C_INTERP: c->e = enm(r); c->f[0] = flt(r); c->f[1] = flt(r); break;
        case VFZ_C_FUNCTION: c->d1 = fields(r); c->b = (unsigned char)u8(r); break;
        case VFZ_C_ACC: c->f[0] = flt(r); break;
        default: break;
        }
    }
    if (n_scripts == VFZ_MAXSCRIPTS)
        return &scripts[VFZ_MAXSCRIPTS - 1];      /* reuse the last one */
    scripts[n_scripts] = tmp;
    return &scripts[n_scripts++];
}

static const binding *bind(const script *s, int mask)
{
    if (n_bindings == (int)(sizeof bindings / sizeof bindings[0]))
        n_bindings--;
    bindings[n_bindings] = (binding){s, mask};
    return &bindings[n_bindings++];
}

/* ---- the block stack ---------------------------------------------------- */

/* places of the model: -1 not live, 0 top, 1 scene, 2 object, 3 child */
static int depth;
#define P_TOP 1
#define P_SCENE 2
#define P_OBJECT 4

static int place_bit(void) { return depth < 0 ? 0 : depth == 0 ? P_TOP : depth == 1 ? P_SCENE : P_OBJECT; }

static vlenum cmd_err;                  /* the command's flag, before a probe */
static int probed;

static void probe(const char *after)
{
    cmd_err = vlError();
    probed = 1;
    int seen = vlt_place(), want = depth > 3 ? 3 : depth;
    if (seen != want)
        vfz_fail("after %s the block stack is at %d, the model says %d (depth %d)", after, seen, want,
                 depth);
}

/* ---- the commands ----------------------------------------------------------- */

static const int op_scope[VFZ_NOPS] = {
#define S_ALL (P_TOP | P_SCENE | P_OBJECT)
    [VFZ_END] = S_ALL, [VFZ_SCENE] = P_TOP, [VFZ_OBJECT] = P_SCENE | P_OBJECT,
    [VFZ_SET] = P_OBJECT, [VFZ_LOAD] = P_TOP | P_SCENE, [VFZ_DATASETDIM] = S_ALL,
    [VFZ_DATASET] = P_OBJECT, [VFZ_INTERP] = P_SCENE | P_OBJECT, [VFZ_MAPPING] = P_TOP | P_SCENE,
    [VFZ_MAP] = P_OBJECT, [VFZ_LATHE] = P_OBJECT, [VFZ_TRAJECTORY] = P_TOP | P_SCENE,
    [VFZ_SWEEP] = P_OBJECT, [VFZ_TEXTURE] = P_OBJECT, [VFZ_TILE] = P_OBJECT,
    [VFZ_FUNCTION] = P_OBJECT, [VFZ_ESTIMATENORMAL] = P_OBJECT, [VFZ_NEIGHBORHOOD] = P_SCENE,
    [VFZ_NORMAL] = P_OBJECT, [VFZ_FLIPNORMAL] = P_OBJECT, [VFZ_SCALE] = P_OBJECT,
    [VFZ_ROTATE] = P_OBJECT, [VFZ_TRANSLATE] = P_OBJECT, [VFZ_FLIPAXIS] = P_OBJECT,
    [VFZ_FLIPPLANE] = P_OBJECT, [VFZ_STF] = P_OBJECT, [VFZ_BOUNDARY] = P_OBJECT,
    [VFZ_FREEFORM] = P_OBJECT, [VFZ_RENDERTYPE] = P_SCENE, [VFZ_SURFACE] = P_OBJECT,
    [VFZ_TOGGLE] = P_SCENE, [VFZ_STEPSIZE] = P_SCENE, [VFZ_RAYDEPTH] = P_SCENE,
    [VFZ_BACKGROUND] = P_SCENE, [VFZ_PARALLEL] = P_TOP, [VFZ_AMBIENT] = P_SCENE,
    [VFZ_POINTLIGHT] = P_SCENE, [VFZ_DIRLIGHT] = P_SCENE, [VFZ_CAMERA] = P_SCENE,
    [VFZ_VLUCAMERA] = P_SCENE, [VFZ_IMAGE] = P_SCENE, [VFZ_SUPERSAMPLE] = P_SCENE,
    [VFZ_WINDOW] = P_SCENE, [VFZ_RENDERTEXTURE] = P_OBJECT, [VFZ_VOXELIZE] = P_SCENE,
    [VFZ_ISPARENT] = S_ALL, [VFZ_VLUFUNCTION] = P_OBJECT, [VFZ_VLUSTF] = P_OBJECT,
    [VFZ_IMAGEFORMAT] = P_SCENE,
#undef S_ALL
};

/* parameters of vlu functions: they must outlive the program's renders */
static union {
    vlusphere sphere;
    vlubox box;
    vlutorus torus;
    vlucylinder cyl;
    vluwood wood;
    vlumarble marble;
    vluchecker checker;
    vluturbulence turb;
    vlutaper taper;
    vlubend bend;
    vlutwist twist;
} vlu_params[VFZ_MAXSCRIPTS];
static int n_vlu;

static void vlu_function(reader *r)
{
    static void (*const fn[8])(vlvector, void *) = {vluSphere, vluBox, vluTorus, vluCylinder,
                                                    vluWood, vluMarble, vluChecker, vluTurbulence};
    static const int octaves[6] = {-1, 0, 1, 3, 64, 1100};
    unsigned which = u8(r) % 8, how = u8(r);
    double v = flt(r);
    void *misc = NULL;
    if (!(how & 1)) {
        int i = n_vlu < VFZ_MAXSCRIPTS ? n_vlu++ : VFZ_MAXSCRIPTS - 1;
        memset(&vlu_params[i], 0, sizeof vlu_params[i]);
        switch (which) {
        case 0: vlu_params[i].sphere = (vlusphere){{.5, .5, .5}, v}; break;
        case 1: vlu_params[i].box = (vlubox){{.5, v, .5}, {v, .4, .4}}; break;
        case 2: vlu_params[i].torus = (vlutorus){{.5, .5, .5}, .3, v}; break;
        case 3: vlu_params[i].cyl = (vlucylinder){{.5, .5, .5}, v, .5}; break;
        case 4: vlu_params[i].wood = (vluwood){{1, 1, 1}, {0, 0, 0}, {.5, .5, .5}, v, v, 4, octaves[how / 2 % 6]}; break;
        case 5: vlu_params[i].marble = (vlumarble){{1, 1, 1}, {0, 0, 0}, v, 1, v, octaves[how / 2 % 6]}; break;
        case 6: vlu_params[i].checker = (vluchecker){{1, 1, 1}, {0, 0, 0}, v}; break;
        default: vlu_params[i].turb = (vluturbulence){{0, 0, 0}, {1, 1, 1}, v, octaves[how / 2 % 6]}; break;
        }
        misc = &vlu_params[i];
    }
    int f = which < 4 ? VL_F : VL_R | VL_G | VL_B;
    if (how & 2)
        f |= VL_O;
    vlFunction(f, fn[which], misc);
}

static void vlu_stf(reader *r)
{
    static void (*const fn[3])(vlvector, void *) = {vluTaper, vluBend, vluTwist};
    unsigned which = u8(r) % 3, how = u8(r);
    double v = flt(r);
    void *misc = NULL;
    if (!(how & 1)) {
        int i = n_vlu < VFZ_MAXSCRIPTS ? n_vlu++ : VFZ_MAXSCRIPTS - 1;
        switch (which) {
        case 0: vlu_params[i].taper = (vlutaper){1, v, .5, .5}; break;
        case 1: vlu_params[i].bend = (vlubend){v, .5}; break;
        default: vlu_params[i].twist = (vlutwist){v, .5, .5}; break;
        }
        misc = &vlu_params[i];
    }
    vlSTF(fn[which], misc);
}

static void mapping(reader *r)
{
    static const int ks[6] = {1, 2, 3, 4, 0, -1}, ns[8] = {1, 2, 3, 4, 6, 8, 0, -1};
    int i = id(r);
    vlenum type = enm(r);
    unsigned kb = u8(r);
    int k = ks[kb % 6], n = ns[u8(r) % 8];
    double data[8 * 5];
    for (int j = 0; k > 0 && n > 0 && j < n * (k + 1); j++)
        data[j] = flt(r);
    vlMapping(i, type, k, n, kb & 0x80 ? NULL : data);
}

static void trajectory(reader *r)
{
    static const double ms[12] = {4, 5, 6, 7, 21, 3, 0, -5, NAN, INFINITY, 1e300, 4.5};
    int i = id(r);
    vlenum type = enm(r);
    unsigned sb = u8(r), ub = u8(r);
    double data[64] = {0};
    int count = type == VL_LINE ? 6 : type == VL_CIRCLE ? 7 : type == VL_BEZIER2 ? 9
              : type == VL_BEZIER3 ? 12 : 0;
    int at = 0;
    if (type == VL_BSPLINE) {
        data[at++] = ms[u8(r) % 12];
        if (data[0] >= 4 && data[0] <= 21)
            count = 1 + 3 * (int)data[0];
    }
    for (; at < count; at++)
        data[at] = flt(r);
    vlTrajectory(i, type, sb & 0x80 ? NULL : data, scales[sb % 4], ups[ub % 4]);
}

static void freeform(reader *r)
{
    static vlvector c[4][4][4];
    unsigned shape = u8(r) % 4, np = u8(r) % 8;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                double u = i / 3., v = j / 3., w = k / 3.;
                if (shape == 1) {                    /* a shear and a bulge */
                    u += .2 * v * w;
                    w += .1 * (i == 1 || i == 2);
                } else if (shape == 2) {              /* everything on one point */
                    u = v = w = .5;
                }
                vl_v3_set(c[i][j][k], u, v, w);
            }
    for (unsigned n = 0; n < np; n++) {
        unsigned b = u8(r) % 192;
        double v = flt(r);
        if (cheap && fabs(v) > 100 && fabs(v) <= 1e150)
            continue;                         /* a region 1e17 across: a cost */
        c[b / 48][b / 12 % 4][b / 3 % 4][b % 3] += v;
    }
    int cells = size(r);
    /* speed, not a bug: the grid of 32^3 cells that a large count gets
     * costs a tenth of a second under the fuzzer's instrumentation */
    if (cheap && cells > 8)
        cells = 8;
    vlFreeForm(shape == 3 ? NULL : c, cells);
}

static void camera(reader *r)
{
    unsigned b = u8(r);
    vlcamera cam = {{0, 0, -20}, {0, 0, 0}, {0, 1, 0}, 1, {.8, .8}, VL_PERSPECTIVE};
    if (b >= 128) {
        double *v[12] = {&cam.vrp[0], &cam.vrp[1], &cam.vrp[2], &cam.lookat[0], &cam.lookat[1],
                         &cam.lookat[2], &cam.vuv[0], &cam.vuv[1], &cam.vuv[2], &cam.distance,
                         &cam.viewport[0], &cam.viewport[1]};
        for (int i = 0; i < 12; i++)
            *v[i] = flt(r);
        cam.type = enm(r);
        vlCamera(&cam);
        return;
    }
    switch (b % 8) {
    case 1: cam.type = VL_ORTHOGRAPHIC; cam.viewport[0] = cam.viewport[1] = 16; break;
    case 2: cam.vrp[2] = -1e17; break;                              /* far away */
    case 3: vl_v3_set(cam.vrp, .5, .5, .5); vl_v3_set(cam.lookat, .5, .5, 10); break;
    case 4: vl_v3_set(cam.vrp, 20, 20, -20); break;
    case 5: cam.type = VL_ORTHOGRAPHIC; cam.distance = 0; cam.viewport[0] = cam.viewport[1] = 8; break;
    case 6: vl_v3_set(cam.vuv, 0, 0, 1); break;                    /* collinear: invalid */
    default: break;
    }
    vlCamera(b % 8 == 7 ? NULL : &cam);
}

static void voxelize(reader *r)
{
    unsigned b = u8(r);
    vlvoxelize v;
    v.fields = fields(r);
    for (int a = 0; a < 3; a++)
        v.v1[a] = -mflt(r);
    for (int a = 0; a < 3; a++)
        v.v2[a] = mflt(r);
    v.min = flt(r);
    v.max = flt(r);
    for (int a = 0; a < 3; a++)
        v.dim[a] = size(r);
    v.type = enm(r);
    v.endian = enm(r);
    v.filename = (vlstring)out_name(r);
    vlVoxelize(b & 1 ? NULL : &v);
}

/* A command that only callbacks may call, at modelling time (or vlFlipNormal
 * and vlEstimateNormal, which an object block may call). */
static void callback_cmd(unsigned which)
{
    vlvector v = {.5, .5, .5};
    switch (which % 9) {
    case 0: (void)vlField(VL_O); break;
    case 1: (void)vlChildCount(); break;
    case 2: (void)vlChildHit(0); break;
    case 3: (void)vlChildField(VL_O, 0); break;
    case 4: vlChildNormal(v, 0); break;
    case 5: vlGetNormal(v); break;
    case 6: (void)vlProject(v); break;
    case 7: vlFlipNormal(); break;
    default: vlEstimateNormal(); break;
    }
    if (depth < 0)
        return;
    expect("a callback command at modelling time",
           which % 9 >= 7 && depth >= 2 ? BIT(ERR_OK) : BIT(ERR_OUTSIDESCOPE));
}

static int n_scenes_made, n_objects_made;

/* What a command in its scope may leave (fault injection adds
 * ERR_INSUFFICIENTMEMORY): no ERR_OUTSIDESCOPE, and ERR_FILEERROR,
 * ERR_INCOMPLETE, ERR_PVM only where API.md has them. */
#define OK_PLAIN (BIT(ERR_OK) | BIT(ERR_BADID) | BIT(ERR_BADPARAMS))

static const char *const op_names[VFZ_NOPS] = {
#define VFZ_NAME(name, args) #name,
    VFZ_OPS(VFZ_NAME)
#undef VFZ_NAME
};

static int trace;                      /* VFZ_TRACE set: each command on stderr */

static void step_traced(reader *r);

/* Run one command. */
static void step(reader *r)
{
    size_t at = r->at;
    probed = 0;
    step_traced(r);
    if (trace)
        fprintf(stderr, "vfz: %4zu %-14s depth %2d  %s\n", at, op_names[r->p[at] % VFZ_NOPS], depth,
                vlErrorString(probed ? cmd_err : vlError()));
}

static void step_traced(reader *r)
{
    unsigned op = u8(r) % VFZ_NOPS;
    vlenum before = vlError();
    int was = depth, scoped = op_scope[op] != 0, in_scope = (op_scope[op] & place_bit()) != 0;
    unsigned ok = OK_PLAIN;                       /* what the command may leave */
    const char *name = "a command";
    switch (op) {
    case VFZ_INIT:
        vlInit();
        if (depth < 0) {
            expect("vlInit", BIT(ERR_OK));
            depth = 0;
        } else {
            expect("vlInit while initialised", BIT(ERR_OUTSIDESCOPE));
        }
        probe("vlInit");
        return;
    case VFZ_END:
        vlEnd();
        if (depth >= 0) {
            /* closing a scene renders and voxelises it */
            expect("vlEnd", depth == 1 ? OK_PLAIN | BIT(ERR_FILEERROR) | BIT(ERR_INCOMPLETE) : BIT(ERR_OK));
            depth--;
        }
        probe("vlEnd");
        return;
    case VFZ_SCENE:
        if (n_scenes_made >= VFZ_MAXSCENES)
            return;
        n_scenes_made++;
        vlScene();
        if (depth == 0 && vlError() == ERR_OK)
            depth = 1;
        ok = BIT(ERR_OK);
        name = "vlScene";
        break;
    case VFZ_OBJECT:
        if (n_objects_made >= VFZ_MAXOBJECTS)
            return;
        n_objects_made++;
        vlObject();
        if (depth >= 1 && vlError() == ERR_OK)
            depth++;
        ok = BIT(ERR_OK);
        name = "vlObject";
        break;
    case VFZ_SET: { int f = fields(r); vlSet(f, flt(r)); name = "vlSet"; break; }
    case VFZ_LOAD: {
        int i = id(r);
        const char *file = in_name(r);
        vlLoad(i, (vlstring)file);
        ok = OK_PLAIN | BIT(ERR_FILEERROR);
        name = "vlLoad";
        break;
    }
    case VFZ_DATASETDIM: {
        int i = id(r);
        unsigned b = u8(r);
        vlvector D, V;
        vlDatasetDim(i, b & 1 ? NULL : D, b & 2 ? NULL : V);
        name = "vlDatasetDim";
        break;
    }
    case VFZ_DATASET: { int f = fields(r), i = id(r); vlDataset(f, i, bln(r)); name = "vlDataset"; break; }
    case VFZ_INTERP: { vlenum e = enm(r); double b = flt(r); vlInterpolationType(e, b, flt(r)); break; }
    case VFZ_MAPPING: mapping(r); name = "vlMapping"; break;
    case VFZ_MAP: { int f = fields(r), g = fields(r), i = id(r); vlMap(f, g, i, id(r)); break; }
    case VFZ_LATHE: { int f = fields(r), i = id(r); double g = flt(r); vlLathe(f, i, g, bln(r)); break; }
    case VFZ_TRAJECTORY: trajectory(r); name = "vlTrajectory"; break;
    case VFZ_SWEEP: { int f = fields(r), i = id(r), t = id(r); vlSweep(f, i, t, bln(r)); break; }
    case VFZ_TEXTURE: { int f = fields(r); vlenum e = enm(r); int i = id(r); vlTexture(f, e, i, bln(r)); break; }
    case VFZ_TILE: { int f = fields(r); double x = flt(r), y = flt(r); vlTile(f, x, y, flt(r)); break; }
    case VFZ_FUNCTION: {
        int f = fields(r);
        const script *s = read_script(r);
        vlFunction(f, cb_field, (void *)bind(s, f));
        name = "vlFunction";
        break;
    }
    case VFZ_ESTIMATENORMAL: vlEstimateNormal(); break;
    case VFZ_NEIGHBORHOOD: { double x = mflt(r), y = mflt(r); vlNeighborhood(x, y, mflt(r)); break; }
    case VFZ_NORMAL: vlNormal(cb_normal, (void *)read_script(r)); name = "vlNormal"; break;
    case VFZ_FLIPNORMAL: vlFlipNormal(); break;
    case VFZ_SCALE: {
        double x = mflt(r), y = mflt(r), z = mflt(r), m = fmax(x, fmax(y, z));
        if (cheap && x > 0 && y > 0 && z > 0 && isfinite(m) && m > 1 && (grown *= m) > 100)
            return;                           /* objects many steps across: a cost */
        vlScale(x, y, z);
        break;
    }
    case VFZ_ROTATE: { double x = flt(r), y = flt(r); vlRotate(x, y, flt(r)); break; }
    case VFZ_TRANSLATE: { double x = mflt(r), y = mflt(r); vlTranslate(x, y, mflt(r)); break; }
    case VFZ_FLIPAXIS: { vlbool x = bln(r), y = bln(r); vlFlipAxis(x, y, bln(r)); break; }
    case VFZ_FLIPPLANE: { vlbool x = bln(r), y = bln(r); vlFlipPlane(x, y, bln(r)); break; }
    case VFZ_STF: vlSTF(cb_stf, (void *)read_script(r)); name = "vlSTF"; break;
    case VFZ_BOUNDARY: { double x = mflt(r), y = mflt(r); vlBoundary(x, y, mflt(r)); break; }
    case VFZ_FREEFORM: freeform(r); name = "vlFreeForm"; break;
    case VFZ_RENDERTYPE: vlRenderType(enm(r)); break;
    case VFZ_SURFACE: {
        int f = fields(r);
        vlSurface(f, flt(r));
        if (depth >= 3 && in_scope)
            ok = BIT(ERR_OUTSIDESCOPE);         /* API.md vlSurface: in a child */
        name = "vlSurface";
        break;
    }
    case VFZ_TOGGLE: { int f = fields(r); vlToggle(f, bln(r)); break; }
    case VFZ_STEPSIZE: {
        double s = mflt(r), d = mflt(r);
        /* not a bug but a cost: a step of 1e-300 is valid and never ends
         * (fuzz/README.md, "also found") */
        if (cheap && s > 0 && s < .01)
            s = .5;
        vlStepSize(s, d);
        break;
    }
    case VFZ_RAYDEPTH: vlRayDepth((int)(u8(r) % 6) - 1); break;
    case VFZ_BACKGROUND: { double x = flt(r), y = flt(r); vlBackground(x, y, flt(r)); break; }
    case VFZ_PARALLEL: {
        /* always one argument wrong: a fuzzer must not start processes */
        unsigned b = u8(r);
        int tasks = size(r);
        char *argv[2] = {(char *)"a", NULL};
        char *machine = b % 4 == 0 ? NULL : (char *)"localhost";
        char *program = b % 4 == 1 ? NULL : (char *)"/bin/true";
        if (b % 4 == 2 && tasks > 0)
            tasks = -tasks;
        vlParallel(machine, program, 2, b % 4 == 3 ? argv : NULL, 0, tasks);
        ok = BIT(ERR_BADPARAMS);
        name = "vlParallel";
        break;
    }
    case VFZ_AMBIENT: { double a = flt(r), b = flt(r), c = flt(r); vlAmbient(a, b, c, flt(r)); break; }
    case VFZ_POINTLIGHT: {
        double v[10];
        for (int i = 0; i < 10; i++)
            v[i] = flt(r);
        vlPointLight(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]);
        name = "vlPointLight";
        break;
    }
    case VFZ_DIRLIGHT: {
        double v[7];
        for (int i = 0; i < 7; i++)
            v[i] = flt(r);
        vlDirectionalLight(v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
        break;
    }
    case VFZ_CAMERA: camera(r); name = "vlCamera"; break;
    case VFZ_VLUCAMERA: {
        double v[6];
        for (int i = 0; i < 6; i++)
            v[i] = flt(r);
        vluCamera(v[0], v[1], v[2], v[3], v[4], v[5]);
        break;
    }
    case VFZ_IMAGE: {
        const char *n = out_name(r);
        double a = flt(r);
        int w = size(r);
        vlImage((vlstring)n, a, w, size(r));
        name = "vlImage";
        break;
    }
    case VFZ_SUPERSAMPLE: {
        static const int t[6] = {-1, 0, 1, 2, 3, 65};
        vlSuperSample(t[u8(r) % 6]);
        break;
    }
    case VFZ_WINDOW: { int a = size(r), b = size(r), c = size(r); vlWindow(a, b, c, size(r)); break; }
    case VFZ_RENDERTEXTURE: {
        vlenum t = enm(r);
        const char *n = out_name(r);
        vlenum bpp = enm(r);
        int w = size(r);
        vlRenderTexture(t, (vlstring)n, bpp, w, size(r));
        name = "vlRenderTexture";
        break;
    }
    case VFZ_VOXELIZE: voxelize(r); name = "vlVoxelize"; break;
    case VFZ_ERROR: {
        vlenum a = vlError(), b = vlError();
        (void)vlErrorString((vlenum)u8(r));
        if (a != before || b != before)
            vfz_fail("vlError changed the flag: %d, then %d, then %d", before, a, b);
        return;
    }
    case VFZ_ISPARENT:
        if (!vlIsParent() && depth >= 0)
            vfz_fail("vlIsParent is false in the program the user started");
        break;
    case VFZ_CALLBACKCMD: callback_cmd(u8(r)); return;
    case VFZ_VLUFUNCTION: vlu_function(r); name = "vlFunction (vlu)"; break;
    case VFZ_VLUSTF: vlu_stf(r); name = "vlSTF (vlu)"; break;
    case VFZ_IMAGEFORMAT: {
        static const int bits[4] = {8, 16, 0, 32};
        int b = bits[u8(r) % 4];
        vlImageFormat(b, bln(r));
        name = "vlImageFormat";
        break;
    }
    case VFZ_FAILALLOC:
        vl_alloc_fail_at((long)(u8(r) % 48 + 1));
        armed = 1;
        return;
    default:
        probe("a probe");
        return;
    }
    if (!scoped)
        return;
    if (was < 0) {
        if (vlError() != before)
            vfz_fail("%s (op %u) before vlInit changed the flag from %d to %d", name, op, before, vlError());
        return;
    }
    expect(name, in_scope ? ok : BIT(ERR_OUTSIDESCOPE));
    if (op == VFZ_SCENE || op == VFZ_OBJECT)
        probe(name);
}

int vfz_api(const uint8_t *data, size_t n)
{
    vfz_init();
    /* no output of the last program (two are inputs: vfz_in); "adir",
     * the folder an output must not replace, stays */
    for (int i = 0; i < VFZ_NOUT; i++)
        if (vfz_out[i] && vfz_out[i][0] && strcmp(vfz_out[i], "adir") != 0)
            remove(vfz_path(vfz_out[i]));
    remove(vfz_path("cb.ppm"));
    reader r = {data, n, 0};
    trace = getenv("VFZ_TRACE") != NULL;
    depth = -1;
    armed = 0;
    n_scripts = n_bindings = n_vlu = 0;
    n_scenes_made = n_objects_made = 0;
    grown = 1;
    probe("the start");
    while (r.at < r.n)
        step(&r);
    vl_alloc_fail_at(0);
    armed = 0;
    for (int i = 0; i < 64 && depth >= 0; i++) {
        vlEnd();
        depth--;
    }
    probe("closing every block");
    return 0;
}
