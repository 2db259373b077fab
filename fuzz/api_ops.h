/*
 * api_ops.h - the byte code of the API driver (fuzz/api.c), shared with
 * the seed generator (fuzz/seeds.c).
 *
 * A program is a sequence of commands: one byte (taken modulo VFZ_NOPS)
 * names the command, the bytes after it its arguments, each read by one
 * of the choosers below.  A program that ends in the middle of a command
 * reads zeros.  Choosers map a byte onto a small table that holds valid
 * values (small, so that a program renders in a millisecond) and the
 * invalid and hostile ones (0, -1, NaN, infinities, INT_MAX ...):
 *
 *   F  flt    one byte: < VFZ_NFLT vfz_flt[b] (0, +-1, NaN, +-inf,
 *             1e300, 1e-300, DBL_MAX, -0, .5 ...); VFZ_RAW then 8 raw bytes
 *             (any double); otherwise (b - VFZ_NFLT - 1) / 8 - 4
 *   M  mflt   a moderate float for transforms and steps (0.25 .. 16 and
 *             the invalid ones): b % 16 into vfz_mflt
 *   I  id     b % 8: 0..5, INT_MAX - 1, INT_MAX
 *   S  size   b % 10 into vfz_size: 0, -1, 1..5, 65537, INT_MAX, INT_MIN
 *   D  fields b % 16 into vfz_fields: one field (0..9), RGB+O, all, 0,
 *             0x400, -1, colours
 *   E  enum   b % 12 (0 and 10, 11 are invalid for every enum)
 *   B  bool   the byte itself (vlbool is a char: 2 and -1 are true)
 *   N  name   b % 13 into vfz_out: an output file name, NULL, "" ...
 *   L  file   b % 12 into vfz_in: an input file, NULL, missing, a folder ...
 *   P  script a callback script: a count byte (% 8), then per op a code
 *             byte (% VFZ_NCOPS) and its arguments (see VFZ_COPS)
 *
 * The argument letters of each command are given in its comment.
 *
 * The regression cases (tests/fault/test_fuzz_regress.c) are programs in
 * this code: add commands and script ops at the end of their lists only,
 * and write a case's command bytes as the command's number (< VFZ_NOPS,
 * not a larger byte that happens to reduce to it).
 */
#ifndef VFZ_API_OPS_H
#define VFZ_API_OPS_H

#define VFZ_NFLT 24
#define VFZ_RAW 255

/* The choosers' tables (api.c), where the seeds find the bytes of values. */
#define VFZ_NMFLT 16
#define VFZ_NSIZE 10
#define VFZ_NFIELDS 16
#define VFZ_NOUT 13
#define VFZ_NIN 12
extern const double vfz_flt[VFZ_NFLT];            /* F below VFZ_NFLT */
extern const double vfz_mflt[VFZ_NMFLT];          /* M */
extern const int vfz_size[VFZ_NSIZE];             /* S */
extern const int vfz_fields[VFZ_NFIELDS];         /* D */
extern const char *const vfz_out[VFZ_NOUT];       /* N: in the scratch folder */
extern const char *const vfz_in[VFZ_NIN];         /* L: in the scratch folder */

/* commands: name, argument letters */
#define VFZ_OPS(X)                                                                    \
    X(INIT, "")             /* vlInit */                                              \
    X(END, "")              /* vlEnd */                                               \
    X(SCENE, "")            /* vlScene (at most VFZ_MAXSCENES a program) */           \
    X(OBJECT, "")           /* vlObject (at most VFZ_MAXOBJECTS a program) */         \
    X(SET, "DF")            /* vlSet */                                               \
    X(LOAD, "IL")           /* vlLoad */                                              \
    X(DATASETDIM, "IB")     /* vlDatasetDim, B & 1: D NULL, & 2: V NULL */            \
    X(DATASET, "DIB")       /* vlDataset */                                           \
    X(INTERP, "EFF")        /* vlInterpolationType */                                 \
    X(MAPPING, "IEbb")      /* vlMapping id type k n, then n (k+1) F */               \
    X(MAP, "DDII")          /* vlMap fields field id j */                             \
    X(LATHE, "DIFB")        /* vlLathe */                                             \
    X(TRAJECTORY, "IEbb")   /* vlTrajectory id type scale up, then its data */        \
    X(SWEEP, "DIIB")        /* vlSweep */                                             \
    X(TEXTURE, "DEIB")      /* vlTexture */                                           \
    X(TILE, "DFFF")         /* vlTile */                                              \
    X(FUNCTION, "DP")       /* vlFunction with a script */                            \
    X(ESTIMATENORMAL, "")   /* vlEstimateNormal */                                    \
    X(NEIGHBORHOOD, "MMM")  /* vlNeighborhood */                                      \
    X(NORMAL, "P")          /* vlNormal with a script */                              \
    X(FLIPNORMAL, "")       /* vlFlipNormal */                                        \
    X(SCALE, "MMM")         /* vlScale */                                             \
    X(ROTATE, "FFF")        /* vlRotate */                                            \
    X(TRANSLATE, "MMM")     /* vlTranslate */                                         \
    X(FLIPAXIS, "BBB")      /* vlFlipAxis */                                          \
    X(FLIPPLANE, "BBB")     /* vlFlipPlane */                                         \
    X(STF, "P")             /* vlSTF with a script */                                 \
    X(BOUNDARY, "MMM")      /* vlBoundary */                                          \
    X(FREEFORM, "bbS")      /* vlFreeForm: b % 4 shape, b perturbation count (% 8,   \
                               each b index F value), cells; shape 3: NULL */         \
    X(RENDERTYPE, "E")      /* vlRenderType */                                        \
    X(SURFACE, "DF")        /* vlSurface */                                           \
    X(TOGGLE, "DB")         /* vlToggle (D read as toggle bits) */                    \
    X(STEPSIZE, "MM")       /* vlStepSize */                                          \
    X(RAYDEPTH, "b")        /* vlRayDepth: b % 6: -1, 0, 1, 2, 3, 4 */               \
    X(BACKGROUND, "FFF")    /* vlBackground */                                        \
    X(PARALLEL, "bS")       /* vlParallel, never valid (nothing is started): b % 4   \
                               0 NULL machine, 1 NULL program, 2 tasks < 1 (-S),     \
                               3 argv with a NULL; tasks */                          \
    X(AMBIENT, "FFFF")      /* vlAmbient */                                           \
    X(POINTLIGHT, "FFFFFFFFFF") /* vlPointLight */                                    \
    X(DIRLIGHT, "FFFFFFF")  /* vlDirectionalLight */                                  \
    X(CAMERA, "b")          /* vlCamera: b % 8 a preset (7: NULL), or b >= 128 raw:   \
                               then 11 F and E */                                     \
    X(VLUCAMERA, "FFFFFF")  /* vluCamera */                                           \
    X(IMAGE, "NFSS")        /* vlImage */                                             \
    X(SUPERSAMPLE, "b")     /* vlSuperSample: b % 6: -1, 0, 1, 2, 3, 65 */           \
    X(WINDOW, "SSSS")       /* vlWindow */                                            \
    X(RENDERTEXTURE, "ENESS") /* vlRenderTexture type name bpp w h */                 \
    X(VOXELIZE, "bDMMMMMMFFSSSEEN") /* vlVoxelize: b 1: NULL struct; fields v1 v2     \
                               min max dim type endian name */                        \
    X(ERROR, "b")           /* vlError, vlErrorString(b) */                           \
    X(ISPARENT, "")         /* vlIsParent */                                          \
    X(CALLBACKCMD, "b")     /* a callback-only command at modelling time (b % 9) */   \
    X(VLUFUNCTION, "bbF")   /* vlFunction of a vlu field function: b % 8 which, b & 1 \
                               NULL misc (else parameters from F), then octaves */    \
    X(VLUSTF, "bbF")        /* vlSTF of vluTaper, vluBend, vluTwist (b % 3) */        \
    X(FAILALLOC, "b")       /* vl_alloc_fail_at(b % 48 + 1): fault injection */       \
    X(PROBE, "")            /* check the block stack against the driver's model */  \
    X(IMAGEFORMAT, "bB")    /* vlImageFormat: bits b % 4: 8, 16, 0, 32; alpha */

enum {
#define VFZ_ENUM(name, args) VFZ_##name,
    VFZ_OPS(VFZ_ENUM)
#undef VFZ_ENUM
    VFZ_NOPS
};

/* callback script ops: name, argument letters (X: expression, see api.c) */
#define VFZ_COPS(X)                                                         \
    X(SET, "DX")            /* vlSet(fields, expression) */                  \
    X(FIELD, "D")           /* acc = vlField(field) */                       \
    X(CHILDCOUNT, "")       /* acc = vlChildCount() */                       \
    X(CHILDHIT, "b")        /* acc = vlChildHit(b % 4 - 1) */                \
    X(CHILDFIELD, "Db")     /* acc = vlChildField(field, b % 4 - 1) */       \
    X(CHILDNORMAL, "b")     /* vlChildNormal(N or NULL if b & 8, b % 4 - 1) */ \
    X(GETNORMAL, "b")       /* vlGetNormal(N or NULL if b & 1); acc = N[0] */ \
    X(FLIPNORMAL, "")       /* vlFlipNormal */                               \
    X(PROJECT, "b")         /* vlProject(q or NULL if b & 1) */              \
    X(MOVE, "bFF")          /* p[b % 3] = p * F + F (STF; a copy elsewhere) */ \
    X(SETN, "FFF")          /* N = (F, F, F) in a normal function */         \
    X(DATASET, "DIB")       /* vlDataset */                                  \
    X(MAP, "DDII")          /* vlMap */                                      \
    X(TILE, "DFFF")         /* vlTile */                                     \
    X(LATHE, "DIFB")        /* vlLathe */                                    \
    X(SWEEP, "DIIB")        /* vlSweep */                                    \
    X(TEXTURE, "DEIB")      /* vlTexture */                                  \
    X(INTERP, "EFF")        /* vlInterpolationType */                        \
    X(FUNCTION, "Db")       /* vlFunction(fields, script b % 32, later ones only) */ \
    X(OUTSIDE, "b")         /* a command not allowed in callbacks (b % 12) */ \
    X(VLU, "b")             /* a vlu field function (b % 4), misc NULL */    \
    X(ACC, "F")             /* acc = F */

enum {
#define VFZ_CENUM(name, args) VFZ_C_##name,
    VFZ_COPS(VFZ_CENUM)
#undef VFZ_CENUM
    VFZ_NCOPS
};

/* expression kinds of an X argument: a kind byte (% 6) then one F */
enum { VFZ_X_CONST, VFZ_X_COORD, VFZ_X_BALL, VFZ_X_ACC, VFZ_X_ACCSCALE, VFZ_X_STEP, VFZ_NX };

#define VFZ_MAXSCENES 12
#define VFZ_MAXOBJECTS 48
#define VFZ_MAXSCRIPTS 32
#define VFZ_MAXCOPS 8

#endif
