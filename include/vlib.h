/*
 * vlib.h - the vlib volume graphics API.
 *
 * A program models volume objects -- ten scalar fields on the unit cube
 * (opacity, red, green, blue, ambient, diffuse, specular, exponent, index of
 * refraction, geometry) -- and renders them by discrete volume ray tracing,
 * or voxelises them into datasets.  The image appears when a scene block
 * closes.  A ten-line program:
 *
 *     #include <vlib.h>
 *     #include <vlu.h>
 *     static void ball(vlvector p, void *misc)
 *     {   vlfloat x = p[0]-.5, y = p[1]-.5, z = p[2]-.5;
 *         vlSet(VL_O, x*x + y*y + z*z < .16 ? .05 : 0.); }
 *     int main(void)
 *     {   vlInit(); vlScene();
 *         vluCamera(0., 0., -300., 0., 0., 0.); vlImage("ball.png", 1., 256, 256);
 *         vlAmbient(1., 1., 1., 1.);
 *         vlObject(); vlScale(100., 100., 100.); vlTranslate(-50., -50., -50.);
 *         vlFunction(VL_O, ball, 0); vlSet(VL_R | VL_G | VL_B | VL_KA, 1.);
 *         vlEnd(); vlEnd(); vlEnd(); return vlError() != ERR_OK; }
 *
 * Blocks: vlInit ... vlEnd (top), vlScene ... vlEnd (scene), vlObject ...
 * vlEnd (object; nested objects are children).  Each command is legal in the
 * scope given in its comment (numbers as in API.md):
 *
 *   1 top block only          5 field function only         9 scene, object or field fn
 *   2 scene block only        6 object block or field fn   10 field, STF or normal fn
 *   3 object block only       7 anywhere after vlInit      11 object, field or normal fn
 *   4 top or scene block      8 normal function only       12 field fn or STF
 *
 * Errors: every command (but vlError) sets a per-thread flag to ERR_OK or
 * to its error; a failed command has no effect.  A command outside its
 * scope sets ERR_OUTSIDESCOPE.  Commands before vlInit do nothing.  With
 * the environment variable VL_DEBUG set, each error is printed on stderr
 * with the command's name and the reason.
 *
 * Coordinates: a left-handed world (x right, y up, z into the screen).
 * Each object's fields live on its unit domain [0,1]^3 (object space);
 * transforms map it into the world.  A dataset of X x Y x Z voxels covers
 * the unit domain as cells: voxel (i,j,k) is centred at ((i+.5)/X,
 * (j+.5)/Y, (k+.5)/Z); between the outermost centres and the faces the
 * filter clamps to the edge voxels, outside [0,1]^3 a dataset reads 0.
 * Images (templates, textures) follow the same rule in two dimensions, row
 * 0 of the file being the top (largest v).
 *
 * Limits (docs/reference/limits.md): images written are at most 65536 x
 * 65536 pixels; an image read (PNG, JPEG, ...) may hold at most 4096 times
 * its file's size in bytes of pixels (plus 1 MiB); a volume read has
 * dimensions up to INT_MAX whose product of X Y Z, channels and value size
 * fits in size_t, all of its data in the file; voxelisations are at most
 * 65536 points an axis; free-form control points at most 1e150 in
 * magnitude.  Past a limit: ERR_BADPARAMS (argument) or ERR_FILEERROR
 * (file); memory running out is ERR_INSUFFICIENTMEMORY, never a crash.
 */
#ifndef VLIB_H
#define VLIB_H

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(VLIB_BUILD_SHARED)
#define VL_API __declspec(dllexport)
#elif defined(__GNUC__)
#define VL_API __attribute__((visibility("default")))
#else
#define VL_API
#endif

/* ---- Types ------------------------------------------------------------- */

typedef char vlbool;              /* VL_FALSE or VL_TRUE */
typedef unsigned char vlenum;     /* constants below */
typedef double vlfloat;           /* the API's real type */
typedef int vlint;
typedef char *vlstring;
typedef vlfloat vlvector[3];      /* x, y, z */

typedef struct vlcamera {
    vlvector vrp;                 /* the eye */
    vlvector lookat;              /* the point looked at */
    vlvector vuv;                 /* view up vector */
    vlfloat distance;             /* eye to view window (perspective, > 0) */
    vlfloat viewport[2];          /* [1] = window height in world units */
    vlenum type;                  /* VL_PERSPECTIVE or VL_ORTHOGRAPHIC */
} vlcamera;

typedef struct vlvoxelize {
    vlint fields;                 /* fields to sample, OR of VL_O ... VL_F */
    vlvector v1, v2;              /* opposite corners of the world box */
    vlfloat min, max;             /* values are clamped to [min, max] */
    vlint dim[3];                 /* sample points per axis */
    vlenum type;                  /* VL_UINT8 ... VL_DOUBLE */
    vlenum endian;                /* VL_BIG or VL_LITTLE */
    vlstring filename;            /* VLB file written */
} vlvoxelize;

#define VL_FALSE 0
#define VL_TRUE  1

/* ---- Fields (distinct bits, OR-able; every field is 0 until defined) ---- */

#define VL_O   0x001              /* opacity */
#define VL_R   0x002              /* red */
#define VL_G   0x004              /* green */
#define VL_B   0x008              /* blue */
#define VL_KA  0x010              /* ambient coefficient */
#define VL_KD  0x020              /* diffuse coefficient */
#define VL_KS  0x040              /* specular coefficient */
#define VL_N   0x080              /* specular exponent */
#define VL_RFR 0x100              /* index of refraction */
#define VL_F   0x200              /* geometry */

/* ---- Constants -------------------------------------------------------- */

/* voxel types */
#define VL_UINT8  1
#define VL_INT8   2
#define VL_UINT16 3
#define VL_INT16  4
#define VL_UINT32 5
#define VL_INT32  6
#define VL_FLOAT  7
#define VL_DOUBLE 8

/* byte orders */
#define VL_BIG    1
#define VL_LITTLE 2

/* reconstruction filters (default VL_LINEAR); VL_CUBIC is the BC-spline
 * family: B = 1/3, C = 1/3 Mitchell-Netravali, B = 0, C = 0.5 Catmull-Rom */
#define VL_NN     1
#define VL_LINEAR 2
#define VL_CUBIC  3

/* transfer functions */
#define VL_LOOKUP 1
#define VL_RAMP   2

/* trajectories */
#define VL_LINE    1
#define VL_CIRCLE  2
#define VL_BEZIER2 3
#define VL_BEZIER3 4
#define VL_BSPLINE 5

/* texture projections (intermediate surfaces) */
#define VL_SPHERICAL   1
#define VL_CYLINDRICAL 2
#define VL_BOX         3
#define VL_PLANEX1     4
#define VL_PLANEX2     5
#define VL_PLANEY1     6
#define VL_PLANEY2     7
#define VL_PLANEZ1     8
#define VL_PLANEZ2     9

/* render types */
#define VL_DVR 1                  /* direct volume rendering (default) */
#define VL_DSR 2                  /* iso-surfaces of vlSurface */
#define VL_MIP 3                  /* maximum intensity projection */

/* camera projections */
#define VL_PERSPECTIVE  1
#define VL_ORTHOGRAPHIC 2

/* texture depth of vlRenderTexture */
#define VL_8BIT  1
#define VL_16BIT 2

/* toggles (OR-able; default in brackets) */
#define VL_CASTSHADOWS       0x001 /* [on]  casts shadows on others */
#define VL_DATASETNORMALS    0x002 /* [on]  normals from the dataset's gradient */
#define VL_FLIPNORMALS       0x004 /* [off] turn normals towards the light */
#define VL_RECEIVELIGHT      0x008 /* [on]  shaded; off: colour as it is */
#define VL_RECEIVESHADOWS    0x010 /* [off] shadow rays are cast from it */
#define VL_REFLECTBACKGROUND 0x020 /* [off] reflections see the background */
#define VL_REFLECTINOBJECTS  0x040 /* [on]  seen in others' reflections */
#define VL_REFLECTOBJECTS    0x080 /* [off] reflects others */
#define VL_REFRACT           0x100 /* [off] rays bend where RFR changes */
#define VL_VISIBLE           0x200 /* [on]  seen by primary rays */

/* errors */
#define ERR_OK                 0
#define ERR_BADID              1  /* id unknown, or taken */
#define ERR_BADPARAMS          2  /* an argument breaks the command's rule */
#define ERR_FILEERROR          3  /* unreadable, malformed or unwritable file */
#define ERR_INCOMPLETE         4  /* camera without image or image without camera */
#define ERR_INSUFFICIENTMEMORY 5
#define ERR_OUTSIDESCOPE       6  /* command called outside its scope */
#define ERR_PVM                7  /* the message-passing layer (MPI) failed */

/* the three attenuation constants of a light that does not fade */
#define VL_NOATTENUATION 1., 0., 0.

/* ---- System ----------------------------------------------------------- */

VL_API void vlInit(void);                 /* before all; opens the top block */
VL_API void vlEnd(void);                  /* any block; closing a scene renders and voxelises it: ERR_INCOMPLETE for a camera without image or an image without camera (and no vlVoxelize) */
VL_API void vlScene(void);                /* 1: opens a scene block */
VL_API void vlObject(void);               /* 2, 3: opens an object block; inside an object, a child */
VL_API vlenum vlError(void);              /* 7: the flag left by this thread's latest command */
VL_API const char *vlErrorString(vlenum code); /* any time: the name of an error code, e.g. "ERR_BADID" (addition) */

/* ---- Datasets --------------------------------------------------------- */

VL_API void vlLoad(vlint id, vlstring filename);             /* 4: ERR_BADID id (or id+1 .. id+k-1 of a k-channel file) taken; ERR_FILEERROR unreadable or malformed; format from the content (VLB, NIfTI-1/2 .nii/.nii.gz, NRRD .nrrd/.nhdr, MetaImage .mha/.mhd, VolPack .den, POV-Ray .df3, PGM/PPM, PNG, JPEG, BMP, ...); cell sizes from the file */
VL_API void vlDatasetDim(vlint id, vlvector D, vlvector V); /* 7: D = voxel counts, V = cell sizes; ERR_BADID; ERR_BADPARAMS NULL D or V */

/* ---- Field definition -------------------------------------------------
 *
 * An object block's field commands form a program run in call order at
 * every sample; in a field function the same commands act at once on the
 * current sample.  Where each one reads its sample, p being the point in
 * the object's unit domain:
 *
 * vlDataset   voxel (i,j,k) centred at ((i+.5)/X, (j+.5)/Y, (k+.5)/Z).
 * vlMap       mapping id at the value of `field`; VL_RAMP: v1 at and below
 *             the first knot, vn at and above the last, linear between;
 *             VL_LOOKUP: [x_i, x_i+1) gives v_i, [x_n, inf) gives v_n,
 *             below x_1 gives 0.
 * vlTile      the fields as defined so far, at (frac(x tx), frac(y ty),
 *             frac(z tz)), a whole positive product mapping to 1.
 * vlLathe     r = distance from the axis x = z = 1/2; the template's right
 *             edge at r = gap, its left edge at gap + 1/2: u = 1 - 2(r - gap),
 *             v = y.  A volume template: w = angle / 2 pi.
 * vlSweep     the nearest point C of the trajectory (object space); with
 *             d = p - C, u = 1/2 + d.H / s0, v = 1/2 + d.U / s1 (U the up
 *             vector, H = U x tangent, s the scale at C); beyond the curve's
 *             ends 0.  The template spans one unit at scale (1,1).  The t
 *             given to scale and up is the fraction of the curve's length;
 *             the default up is object y made orthogonal to the tangent
 *             (object z where the curve runs along y).
 * vlTrajectory LINE a b; CIRCLE c n r: c + r(cos 2 pi t e1 + sin 2 pi t e2),
 *             e1 the axis least aligned with n; BEZIER2, BEZIER3 control
 *             points; BSPLINE m P0..Pm-1, uniform cubic.
 * vlTexture   each image upright as seen from outside its face:
 *             PLANEX1 (x=0) u = 1-z, v = y;  PLANEX2 (x=1) u = z, v = y;
 *             PLANEY1 (y=0) u = x, v = 1-z;  PLANEY2 (y=1) u = x, v = z;
 *             PLANEZ1 (z=0) u = x, v = y;    PLANEZ2 (z=1) u = 1-x, v = y;
 *             CYLINDRICAL u = 1/2 + atan2(x-1/2, 1/2-z) / 2 pi, v = y;
 *             SPHERICAL the same u, v = 1/2 + asin(dy/|d|) / pi about the
 *             centre; BOX the face of the largest |d| component, from a
 *             3 x 2 atlas (top row left|front|right, bottom back|bottom|top).
 *             A volume projects its first z-slice; outside [0,1]^2 reads 0.
 */

VL_API void vlSet(vlint fields, vlfloat c);                           /* 6: fields = c (object block: everywhere; field fn: at the sample); ERR_BADPARAMS no field */
VL_API void vlDataset(vlint fields, vlint id, vlbool normalise);      /* 6: fields = dataset id reconstructed with the current filter at the sample; normalise maps [min,max] onto the file's normalise range; ERR_BADID */
VL_API void vlInterpolationType(vlenum filter, vlfloat B, vlfloat C); /* 9: filter of later vlDataset/vlLathe/vlSweep/vlTexture; ERR_BADPARAMS unknown filter */
VL_API void vlMapping(vlint id, vlenum type, vlint k, vlint n, vlfloat *data); /* 4: n records (x, v1..vk), any order, copied; ERR_BADID taken; ERR_BADPARAMS duplicate x, k or n < 1, NULL, unknown type */
VL_API void vlMap(vlint fields, vlint field, vlint id, vlint j);      /* 6: fields = component j (1..k) of mapping id at field's value; ERR_BADPARAMS field not one field or j outside 1..k; ERR_BADID */
VL_API void vlLathe(vlint fields, vlint id, vlfloat gap, vlbool normalise); /* 6: 2D template id turned about the vertical axis through the object's centre, its right-hand edge gap from the axis; ERR_BADID; ERR_BADPARAMS negative gap */
VL_API void vlTrajectory(vlint id, vlenum type, vlfloat *data, void (*scale)(vlfloat s[2], vlfloat t), void (*up)(vlvector u, vlfloat t)); /* 4: LINE 6 values, CIRCLE 7, BEZIER2 9, BEZIER3 12, BSPLINE m then 3m (m >= 4); NULL scale = (1,1); ERR_BADID taken; ERR_BADPARAMS */
VL_API void vlSweep(vlint fields, vlint id, vlint t_id, vlbool normalise); /* 6: template id swept along trajectory t_id; ERR_BADID */
VL_API void vlTexture(vlint fields, vlenum type, vlint id, vlbool normalize); /* 6: projective texture from an intermediate surface (VL_SPHERICAL .. VL_PLANEZ2); a volume projects its first z-slice; ERR_BADID; ERR_BADPARAMS unknown type */
VL_API void vlTile(vlint fields, vlfloat tx, vlfloat ty, vlfloat tz); /* 6: fields as defined so far become f(frac(x tx), frac(y ty), frac(z tz)); ERR_BADPARAMS non-positive */
VL_API void vlFunction(vlint fields, void (*f)(vlvector p, void *misc), void *misc); /* 6: f runs at each sample and may set the fields named; ERR_BADPARAMS NULL f */
VL_API vlfloat vlField(vlint field);                                  /* 10: one field at the current sample; ERR_BADPARAMS not one field (returns 0) */

/* ---- Scene graphs ----------------------------------------------------- */

VL_API vlint vlChildCount(void);                        /* 10: children of the object owning the callback */
VL_API vlbool vlChildHit(vlint i);                      /* 10: sample inside child i's box (0-based); ERR_BADPARAMS bad index (VL_FALSE) */
VL_API vlfloat vlChildField(vlint field, vlint i);      /* 10: child i's field at the sample; ERR_BADPARAMS (0) */
VL_API void vlChildNormal(vlvector N, vlint i);         /* 10: child i's last normal, parent's frame; ERR_BADPARAMS */

/* ---- Normals ---------------------------------------------------------- */

VL_API void vlEstimateNormal(void);                                   /* 3: N = -grad F as F stands here (world space, not normalised) */
VL_API void vlNeighborhood(vlfloat dx, vlfloat dy, vlfloat dz);        /* 2: central-difference offsets (world); ERR_BADPARAMS non-positive */
VL_API void vlNormal(void (*nf)(vlvector N, vlvector p, void *misc), void *misc); /* 3: appends a normal function; ERR_BADPARAMS NULL nf */
VL_API void vlGetNormal(vlvector N);                                  /* 12: current normal, zero if none; ERR_BADPARAMS NULL */
VL_API void vlFlipNormal(void);                                       /* 11: negates the current normal */

/* ---- Transformation (world space, in call order) ---------------------- */

VL_API void vlScale(vlfloat x, vlfloat y, vlfloat z);        /* 3: about the origin; ERR_BADPARAMS non-positive */
VL_API void vlRotate(vlfloat x, vlfloat y, vlfloat z);       /* 3: degrees about world x, then y, then z */
VL_API void vlTranslate(vlfloat x, vlfloat y, vlfloat z);    /* 3 */
VL_API void vlFlipAxis(vlbool x, vlbool y, vlbool z);        /* 3: half turn about each axis named */
VL_API void vlFlipPlane(vlbool x, vlbool y, vlbool z);       /* 3: negate world x, y, z */

/* ---- Deformation ------------------------------------------------------ */

VL_API void vlSTF(void (*stf)(vlvector p, void *misc), void *misc); /* 3: spatial transfer function, chained in order; ERR_BADPARAMS NULL */
VL_API void vlBoundary(vlfloat bx, vlfloat by, vlfloat bz);          /* 3: scale the sampled region about the domain centre; ERR_BADPARAMS non-positive */
VL_API void vlFreeForm(vlvector controls[4][4][4], vlint cells);    /* 3: tri-cubic Bezier deformation; ERR_BADPARAMS NULL, cells <= 0, a control point not finite or beyond +-1e150 */
VL_API vlbool vlProject(vlvector p);                                 /* 5: move p along -N onto a vlSurface level; VL_FALSE if none */

/* ---- Rendering parameters --------------------------------------------- */

VL_API void vlRenderType(vlenum type);              /* 2: VL_DVR, VL_DSR, VL_MIP for objects opened later; ERR_BADPARAMS */
VL_API void vlSurface(vlint fields, vlfloat tau);   /* 3: iso-surface field = tau (top-level objects); ERR_OUTSIDESCOPE in a child; ERR_BADPARAMS not one field */
VL_API void vlToggle(vlint params, vlbool active);  /* 2: toggles for objects opened later; ERR_BADPARAMS unknown bits */
VL_API void vlStepSize(vlfloat s, vlfloat d);       /* 2: sampling interval s, opacity reference interval d; ERR_BADPARAMS non-positive */
VL_API void vlRayDepth(vlint depth);                /* 2: secondary ray depth (default 2); ERR_BADPARAMS negative */
VL_API void vlBackground(vlfloat r, vlfloat g, vlfloat b); /* 2: clipped to [0,1]; default black */

/* ---- Parallel rendering ----------------------------------------------- */

VL_API void vlParallel(vlstring machine, vlstring filename, vlint argc, vlstring *argv, vlint nice, vlint tasks); /* 1: starts tasks slaves of filename on machine; ERR_BADPARAMS tasks < 1 or NULL strings; ERR_PVM */
VL_API vlbool vlIsParent(void);                     /* 7: true in the program the user started */

/* ---- Lighting --------------------------------------------------------- */

VL_API void vlAmbient(vlfloat r, vlfloat g, vlfloat b, vlfloat i); /* 2: one per scene, last wins; clipped */
VL_API void vlPointLight(vlfloat x, vlfloat y, vlfloat z, vlfloat c1, vlfloat c2, vlfloat c3, vlfloat r, vlfloat g, vlfloat b, vlfloat i); /* 2: att = min(1, 1/(c1 + c2 d + c3 d^2)); ERR_BADPARAMS negative constants or intensity */
VL_API void vlDirectionalLight(vlfloat dx, vlfloat dy, vlfloat dz, vlfloat r, vlfloat g, vlfloat b, vlfloat i); /* 2: light travels along (dx,dy,dz); ERR_BADPARAMS zero vector */

/* ---- Output ----------------------------------------------------------- */

VL_API void vlCamera(vlcamera *camera);            /* 2: last wins, copied; ERR_BADPARAMS NULL, degenerate vectors, bad distance, viewport or type */
VL_API void vlImage(vlstring filename, vlfloat aspect, vlint w, vlint h); /* 2: suffix picks the format (.ppm; .png .pgm .bmp .tga .jpg; .pfm float); ERR_BADPARAMS non-positive or NULL */
VL_API void vlImageFormat(vlint bits, vlbool alpha); /* 2 (addition): 8 or 16 bits a channel (16: .png .ppm .pgm), alpha where the background shows through (.png .tga .bmp); a .pfm image is float RGB whatever this says; ERR_BADPARAMS bits not 8 or 16 */
VL_API void vlSuperSample(vlint s);                /* 2: s x s rays per pixel; ERR_BADPARAMS s < 1 */
VL_API void vlWindow(vlint x1, vlint y1, vlint x2, vlint y2); /* 2: render only this pixel rectangle (inclusive, either order) */
VL_API void vlRenderTexture(vlenum type, vlstring filename, vlenum bpp, vlint w, vlint h); /* 3: distance map from an intermediate surface; ERR_BADPARAMS */
VL_API void vlVoxelize(vlvoxelize *voxelize);      /* 2: sample fields over a box into a VLB file when the scene closes; ERR_BADPARAMS */

#ifdef __cplusplus
}
#endif

#endif /* VLIB_H */
