/*
 * test_args.c - the argument rules of API.md and of vlib.h, one table row
 * each (with rows of valid arguments beside them, so a command that always
 * fails fails here too), and that a failed call changes nothing.
 *
 * Each modelling row gets a fresh vlInit with the shared resources, the
 * block it runs in opened, and the flag set to ERR_OUTSIDESCOPE first (so
 * a call that sets nothing shows).  The rows for render-time commands run
 * in a field function while a tiny scene is voxelised (VL_THREADS=1), and
 * also check the values the commands return.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apitest.h"

enum { P_TOP, P_SCENE, P_OBJECT, P_FIELDFN };
static const char *const place_name[] = {"the top block", "a scene block", "an object block",
                                         "a field function"};

/* A second mapping, k = 3, defined with the shared resources. */
enum { MAP3 = 2 };
static double map3_data[] = {0., 0., 0., 0., 1., .2, .4, .6};

static char img_path[700], vox_path[700], rtex_path[700], bad_path[700], empty_path[700];
static char nodir_path[700];
static vlvector ffd_identity[4][4][4];

static void noop_field(vlvector p, void *misc) { (void)p; (void)misc; }

static int exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f)
        fclose(f);
    return f != NULL;
}

/* ---- rows ------------------------------------------------------------------- */

typedef struct row {
    const char *what;
    int place;
    double (*call)(void);      /* returns what the command returns (0 for void) */
    vlenum want;
    int check_ret;
    double ret;
} row;

/* one function per row: A(tag, statements; return value) */
#define A(tag, ...) static double a_##tag(void) { __VA_ARGS__; }
#define V(tag, ...) static double a_##tag(void) { __VA_ARGS__; return 0; }

static vlcamera cam(void) { return apt_camera(); }
static vlvoxelize vox(void) { return apt_voxelize(VL_O, 0., 1., 2, vox_path); }

/* scene block */
V(nbhd_x0, vlNeighborhood(0., 1., 1.))
V(nbhd_y0, vlNeighborhood(1., 0., 1.))
V(nbhd_zneg, vlNeighborhood(1., 1., -1.))
V(nbhd_ok, vlNeighborhood(1., 2., 3.))
V(step_s0, vlStepSize(0., 1.))
V(step_d0, vlStepSize(1., 0.))
V(step_sneg, vlStepSize(-1., 1.))
V(step_ok, vlStepSize(.5, 2.))
V(depth_neg, vlRayDepth(-1))
V(depth_0, vlRayDepth(0))
V(ss_0, vlSuperSample(0))
V(ss_neg, vlSuperSample(-3))
V(ss_1, vlSuperSample(1))
V(ss_3, vlSuperSample(3))
V(img_null, vlImage(NULL, 1., 2, 2))
V(img_aspect0, vlImage(img_path, 0., 2, 2))
V(img_aspectneg, vlImage(img_path, -1., 2, 2))
V(img_w0, vlImage(img_path, 1., 0, 2))
V(img_h0, vlImage(img_path, 1., 2, 0))
V(img_wneg, vlImage(img_path, 1., -2, 2))
V(img_ok, vlImage(img_path, 1.5, 3, 2))
V(cam_null, vlCamera(NULL))
V(cam_zero_vuv, vlcamera c = cam(); c.vuv[0] = c.vuv[1] = c.vuv[2] = 0.; vlCamera(&c))
V(cam_zero_dir, vlcamera c = cam(); memcpy(c.lookat, c.vrp, sizeof c.vrp); vlCamera(&c))
V(cam_collinear, vlcamera c = cam(); c.vuv[0] = 0.; c.vuv[1] = 0.; c.vuv[2] = 2.; vlCamera(&c))
V(cam_anticollinear, vlcamera c = cam(); c.vuv[1] = 0.; c.vuv[2] = -1.; vlCamera(&c))
V(cam_dist_neg, vlcamera c = cam(); c.distance = -1.; vlCamera(&c))
V(cam_dist_neg_ortho, vlcamera c = cam(); c.type = VL_ORTHOGRAPHIC; c.distance = -1.; vlCamera(&c))
V(cam_dist0_persp, vlcamera c = cam(); c.distance = 0.; vlCamera(&c))
V(cam_dist0_ortho, vlcamera c = cam(); c.type = VL_ORTHOGRAPHIC; c.distance = 0.; vlCamera(&c))
V(cam_vp0_0, vlcamera c = cam(); c.viewport[0] = 0.; vlCamera(&c))
V(cam_vp1_0, vlcamera c = cam(); c.viewport[1] = 0.; vlCamera(&c))
V(cam_vp1_neg, vlcamera c = cam(); c.viewport[1] = -2.; vlCamera(&c))
V(cam_type0, vlcamera c = cam(); c.type = 0; vlCamera(&c))
V(cam_type99, vlcamera c = cam(); c.type = 99; vlCamera(&c))
V(cam_ok, vlcamera c = cam(); vlCamera(&c))
V(cam_ok_ortho, vlcamera c = cam(); c.type = VL_ORTHOGRAPHIC; vlCamera(&c))
V(cam_ok_tilted_up, vlcamera c = cam(); c.vuv[1] = 1.; c.vuv[2] = 5.; vlCamera(&c))
V(vlucam_same, vluCamera(1., 2., 3., 1., 2., 3.))
V(vlucam_down, vluCamera(0., 10., 0., 0., 0., 0.))
V(vlucam_ok, vluCamera(0., 0., -10., 0., 0., 0.))
V(dlight_zero, vlDirectionalLight(0., 0., 0., 1., 1., 1., 1.))
V(dlight_ok, vlDirectionalLight(0., -1., 0., 1., 1., 1., 1.))
V(plight_negatt, vlPointLight(0., 0., 0., -1., 0., 0., 1., 1., 1., 1.))
V(plight_negint, vlPointLight(0., 0., 0., VL_NOATTENUATION, 1., 1., 1., -1.))
V(plight_ok, vlPointLight(0., 0., 0., VL_NOATTENUATION, 1., 1., 1., 1.))
V(bg_clamped, vlBackground(2., -1., .5))
V(ambient_clamped, vlAmbient(2., -1., 5., -3.))
V(rtype_0, vlRenderType(0))
V(rtype_99, vlRenderType(99))
V(rtype_mip, vlRenderType(VL_MIP))
V(toggle_unknown, vlToggle(0x400, VL_TRUE))
V(toggle_ok, vlToggle(VL_REFRACT | VL_CASTSHADOWS, VL_TRUE))
V(vox_null, vlVoxelize(NULL))
V(vox_noname, vlvoxelize v = vox(); v.filename = NULL; vlVoxelize(&v))
V(vox_dimx0, vlvoxelize v = vox(); v.dim[0] = 0; vlVoxelize(&v))
V(vox_dimy0, vlvoxelize v = vox(); v.dim[1] = 0; vlVoxelize(&v))
V(vox_dimzneg, vlvoxelize v = vox(); v.dim[2] = -1; vlVoxelize(&v))
V(vox_nofields, vlvoxelize v = vox(); v.fields = 0; vlVoxelize(&v))
V(vox_type0, vlvoxelize v = vox(); v.type = 0; vlVoxelize(&v))
V(vox_type99, vlvoxelize v = vox(); v.type = 99; vlVoxelize(&v))
V(vox_endian0, vlvoxelize v = vox(); v.endian = 0; vlVoxelize(&v))
V(vox_endian3, vlvoxelize v = vox(); v.endian = 3; vlVoxelize(&v))
V(vox_ok, vlvoxelize v = vox(); vlVoxelize(&v))
V(vox_ok_dim1, vlvoxelize v = vox(); v.dim[0] = v.dim[1] = v.dim[2] = 1; v.type = VL_UINT8; v.endian = VL_BIG; vlVoxelize(&v))
V(interp_0, vlInterpolationType(0, 0., 0.))
V(interp_99, vlInterpolationType(99, 0., 0.))
V(interp_cubic, vlInterpolationType(VL_CUBIC, 1. / 3., 1. / 3.))
V(interp_nn, vlInterpolationType(VL_NN, 5., 5.))
static double dup_x[] = {0., 0., .5, .5, 0., 1.};
static double unsorted[] = {1., 1., 0., 0., .5, .25};
V(mapping_dup, vlMapping(APT_FREE, VL_RAMP, 1, 3, dup_x))
V(mapping_taken, vlMapping(APT_MAP, VL_RAMP, 1, 3, unsorted))
V(mapping_k0, vlMapping(APT_FREE, VL_RAMP, 0, 3, unsorted))
V(mapping_n0, vlMapping(APT_FREE, VL_RAMP, 1, 0, unsorted))
V(mapping_null, vlMapping(APT_FREE, VL_RAMP, 1, 3, NULL))
V(mapping_type, vlMapping(APT_FREE, 99, 1, 3, unsorted))
V(mapping_ok, vlMapping(APT_FREE, VL_LOOKUP, 1, 3, unsorted))
V(mapping_ok_k2, vlMapping(APT_FREE, VL_RAMP, 2, 2, unsorted))
static double line[] = {0., 0., 0., 1., 1., 1.};
static double circle[] = {.5, .5, .5, 0., 0., 1., .25};
static double bez2[] = {0., 0., 0., .5, 1., 0., 1., 0., 0.};
static double bez3[] = {0., 0., 0., 0., 1., 0., 1., 1., 0., 1., 0., 0.};
static double bspl3[] = {3., 0., 0., 0., .5, 0., 0., 1., 0., 0.};
static double bspl0[] = {0.};
static double bsplneg[] = {-4.};
static double bspl4[] = {4., 0., 0., 0., 0., 0., 1., 0., 0., 2., 0., 0., 3.};
V(traj_null, vlTrajectory(APT_FREE, VL_LINE, NULL, NULL, NULL))
V(traj_type0, vlTrajectory(APT_FREE, 0, line, NULL, NULL))
V(traj_type99, vlTrajectory(APT_FREE, 99, line, NULL, NULL))
V(traj_bspline3, vlTrajectory(APT_FREE, VL_BSPLINE, bspl3, NULL, NULL))
V(traj_bspline0, vlTrajectory(APT_FREE, VL_BSPLINE, bspl0, NULL, NULL))
V(traj_bsplineneg, vlTrajectory(APT_FREE, VL_BSPLINE, bsplneg, NULL, NULL))
V(traj_taken, vlTrajectory(APT_TRAJ, VL_LINE, line, NULL, NULL))
V(traj_line, vlTrajectory(APT_FREE, VL_LINE, line, NULL, NULL))
V(traj_circle, vlTrajectory(APT_FREE, VL_CIRCLE, circle, NULL, NULL))
V(traj_bez2, vlTrajectory(APT_FREE, VL_BEZIER2, bez2, NULL, NULL))
V(traj_bez3, vlTrajectory(APT_FREE, VL_BEZIER3, bez3, NULL, NULL))
V(traj_bspline4, vlTrajectory(APT_FREE, VL_BSPLINE, bspl4, NULL, NULL))
V(load_missing, vlLoad(APT_FREE, apt_missing_path))
V(load_malformed, vlLoad(APT_FREE, bad_path))
V(load_empty, vlLoad(APT_FREE, empty_path))
V(load_directory, vlLoad(APT_FREE, (char *)vlt_dir()))
V(load_noname, vlLoad(APT_FREE, (char *)""))
V(load_taken, vlLoad(APT_VOL, apt_img_path))
V(load_taken_other, vlLoad(APT_IMG, apt_img_path))
V(load_ok, vlLoad(APT_FREE, apt_img_path))
V(dim_unknown, vlvector d; vlvector v; vlDatasetDim(APT_FREE, d, v))
V(dim_null, vlvector v; vlDatasetDim(APT_VOL, NULL, v))
V(dim_ok, vlvector d; vlvector v; vlDatasetDim(APT_VOL, d, v))

/* top block */
static char *argv1[] = {"x", NULL};
V(par_tasks0, vlParallel("localhost", apt_no_slave, 0, NULL, 0, 0))
V(par_tasksneg, vlParallel("localhost", apt_no_slave, 0, NULL, 0, -2))
V(par_nomachine, vlParallel(NULL, apt_no_slave, 0, NULL, 0, 1))
V(par_nofile, vlParallel("localhost", NULL, 0, NULL, 0, 1))
V(par_nullarg, vlParallel("localhost", apt_no_slave, 2, argv1, 0, 1))
V(par_ok, vlParallel("localhost", apt_no_slave, 1, argv1, 0, 2))

/* object block */
V(scale_x0, vlScale(0., 1., 1.))
V(scale_yneg, vlScale(1., -1., 1.))
V(scale_z0, vlScale(1., 1., 0.))
V(scale_ok, vlScale(2., 3., 4.))
V(bound_x0, vlBoundary(0., 1., 1.))
V(bound_yneg, vlBoundary(1., -1., 1.))
V(bound_z0, vlBoundary(1., 1., 0.))
V(bound_ok, vlBoundary(.5, 2., 1.))
V(tile_x0, vlTile(VL_O, 0., 1., 1.))
V(tile_yneg, vlTile(VL_O, 1., -2., 1.))
V(tile_z0, vlTile(VL_O, 1., 1., 0.))
V(tile_ok, vlTile(VL_O, 2., .5, 3.))
V(map_twofields, vlMap(VL_R, VL_O | VL_G, APT_MAP, 1))
V(map_nofield, vlMap(VL_R, 0, APT_MAP, 1))
V(map_j0, vlMap(VL_R, VL_O, APT_MAP, 0))
V(map_jk1, vlMap(VL_R, VL_O, APT_MAP, 2))
V(map3_jk1, vlMap(VL_R, VL_O, MAP3, 4))
V(map3_jneg, vlMap(VL_R, VL_O, MAP3, -1))
V(map_unknown, vlMap(VL_R, VL_O, APT_FREE, 1))
V(map_ok, vlMap(VL_R, VL_O, APT_MAP, 1))
V(map3_ok, vlMap(VL_R, VL_O, MAP3, 3))
V(dataset_unknown, vlDataset(VL_O, APT_FREE, VL_TRUE))
V(dataset_nofield, vlDataset(0, APT_VOL, VL_TRUE))
V(dataset_ok, vlDataset(VL_O, APT_VOL, VL_TRUE))
V(lathe_unknown, vlLathe(VL_O, APT_FREE, 0., VL_FALSE))
V(lathe_gapneg, vlLathe(VL_O, APT_IMG, -.1, VL_FALSE))
V(lathe_ok, vlLathe(VL_O, APT_IMG, .1, VL_FALSE))
V(sweep_unknown, vlSweep(VL_O, APT_FREE, APT_TRAJ, VL_FALSE))
V(sweep_unknown_traj, vlSweep(VL_O, APT_IMG, APT_FREE, VL_FALSE))
V(sweep_ok, vlSweep(VL_O, APT_IMG, APT_TRAJ, VL_TRUE))
V(texture_unknown, vlTexture(VL_O, VL_SPHERICAL, APT_FREE, VL_FALSE))
V(texture_type0, vlTexture(VL_O, 0, APT_IMG, VL_FALSE))
V(texture_type10, vlTexture(VL_O, VL_PLANEZ2 + 1, APT_IMG, VL_FALSE))
V(texture_ok, vlTexture(VL_O, VL_CYLINDRICAL, APT_IMG, VL_FALSE))
V(texture_ok_volume, vlTexture(VL_O, VL_BOX, APT_VOL, VL_FALSE))
V(function_null, vlFunction(VL_O, NULL, NULL))
V(function_nofield, vlFunction(0, noop_field, NULL))
V(function_ok, vlFunction(VL_O, noop_field, NULL))
V(set_nofield, vlSet(0, 1.))
V(set_ok, vlSet(VL_O | VL_RFR | VL_F, 1.))
V(normal_null, vlNormal(NULL, NULL))
V(stf_null, vlSTF(NULL, NULL))
V(ffd_null, vlFreeForm(NULL, 4))
V(ffd_cells0, vlFreeForm(ffd_identity, 0))
V(ffd_cellsneg, vlFreeForm(ffd_identity, -1))
V(ffd_ok, vlFreeForm(ffd_identity, 4))
V(surface_twofields, vlSurface(VL_O | VL_F, .5))
V(surface_nofield, vlSurface(0, .5))
V(surface_ok, vlSurface(VL_F, .5))
V(rtex_type0, vlRenderTexture(0, rtex_path, VL_8BIT, 2, 2))
V(rtex_type10, vlRenderTexture(VL_PLANEZ2 + 1, rtex_path, VL_8BIT, 2, 2))
V(rtex_bpp0, vlRenderTexture(VL_SPHERICAL, rtex_path, 0, 2, 2))
V(rtex_bpp3, vlRenderTexture(VL_SPHERICAL, rtex_path, 3, 2, 2))
V(rtex_w0, vlRenderTexture(VL_SPHERICAL, rtex_path, VL_8BIT, 0, 2))
V(rtex_h0, vlRenderTexture(VL_SPHERICAL, rtex_path, VL_8BIT, 2, 0))
V(rtex_wneg, vlRenderTexture(VL_SPHERICAL, rtex_path, VL_8BIT, -2, 2))
V(rtex_noname, vlRenderTexture(VL_SPHERICAL, NULL, VL_8BIT, 2, 2))
V(rtex_ok, vlRenderTexture(VL_SPHERICAL, rtex_path, VL_16BIT, 2, 2))

/* field function (the object's program set O = .5; its child sets O = .75;
 * the function may set O and G only) */
A(field_two, return vlField(VL_O | VL_R))
A(field_none, return vlField(0))
A(field_ok, return vlField(VL_O))
A(count_ok, return vlChildCount())
A(hit_neg, return vlChildHit(-1))
A(hit_count, return vlChildHit(1))
A(hit_ok, return vlChildHit(0))
A(cfield_neg, return vlChildField(VL_O, -1))
A(cfield_count, return vlChildField(VL_O, 1))
A(cfield_two, return vlChildField(VL_O | VL_R, 0))
A(cfield_ok, return vlChildField(VL_O, 0))
V(cnormal_count, vlvector n; vlChildNormal(n, 1))
V(cnormal_null, vlChildNormal(NULL, 0))
V(cnormal_ok, vlvector n; vlChildNormal(n, 0))
V(getnormal_null, vlGetNormal(NULL))
V(getnormal_ok, vlvector n; vlGetNormal(n))
V(fset_outside, vlSet(VL_R, 1.))
V(fset_partly_outside, vlSet(VL_O | VL_R, .9))
V(fset_g, vlSet(VL_G, .25))
A(field_g, return vlField(VL_G))
V(fmap_j0, vlMap(VL_G, VL_O, APT_MAP, 0))
V(fmap_unknown, vlMap(VL_G, VL_O, APT_FREE, 1))
V(ftile_x0, vlTile(VL_G, 0., 1., 1.))
V(fdataset_unknown, vlDataset(VL_G, APT_FREE, VL_FALSE))
V(ffunction_null, vlFunction(VL_G, NULL, NULL))
V(finterp_99, vlInterpolationType(99, 0., 0.))

#define ROW(place, tag, want) {#tag, place, a_##tag, want, 0, 0.},
#define RET(tag, want, ret) {#tag, P_FIELDFN, a_##tag, want, 1, ret},
#define BP ERR_BADPARAMS
#define OK ERR_OK
static const row rows[] = {
    ROW(P_SCENE, nbhd_x0, BP) ROW(P_SCENE, nbhd_y0, BP) ROW(P_SCENE, nbhd_zneg, BP)
    ROW(P_SCENE, nbhd_ok, OK)
    ROW(P_SCENE, step_s0, BP) ROW(P_SCENE, step_d0, BP) ROW(P_SCENE, step_sneg, BP)
    ROW(P_SCENE, step_ok, OK)
    ROW(P_SCENE, depth_neg, BP) ROW(P_SCENE, depth_0, OK)
    ROW(P_SCENE, ss_0, BP) ROW(P_SCENE, ss_neg, BP) ROW(P_SCENE, ss_1, OK) ROW(P_SCENE, ss_3, OK)
    ROW(P_SCENE, img_null, BP) ROW(P_SCENE, img_aspect0, BP) ROW(P_SCENE, img_aspectneg, BP)
    ROW(P_SCENE, img_w0, BP) ROW(P_SCENE, img_h0, BP) ROW(P_SCENE, img_wneg, BP)
    ROW(P_SCENE, img_ok, OK)
    ROW(P_SCENE, cam_null, BP) ROW(P_SCENE, cam_zero_vuv, BP) ROW(P_SCENE, cam_zero_dir, BP)
    ROW(P_SCENE, cam_collinear, BP) ROW(P_SCENE, cam_anticollinear, BP)
    ROW(P_SCENE, cam_dist_neg, BP) ROW(P_SCENE, cam_dist_neg_ortho, BP)
    ROW(P_SCENE, cam_dist0_persp, BP) ROW(P_SCENE, cam_dist0_ortho, OK)
    ROW(P_SCENE, cam_vp0_0, BP) ROW(P_SCENE, cam_vp1_0, BP) ROW(P_SCENE, cam_vp1_neg, BP)
    ROW(P_SCENE, cam_type0, BP) ROW(P_SCENE, cam_type99, BP)
    ROW(P_SCENE, cam_ok, OK) ROW(P_SCENE, cam_ok_ortho, OK) ROW(P_SCENE, cam_ok_tilted_up, OK)
    ROW(P_SCENE, vlucam_same, BP) ROW(P_SCENE, vlucam_down, BP) ROW(P_SCENE, vlucam_ok, OK)
    ROW(P_SCENE, dlight_zero, BP) ROW(P_SCENE, dlight_ok, OK)
    ROW(P_SCENE, plight_negatt, BP) ROW(P_SCENE, plight_negint, BP) ROW(P_SCENE, plight_ok, OK)
    ROW(P_SCENE, bg_clamped, OK) ROW(P_SCENE, ambient_clamped, OK)
    ROW(P_SCENE, rtype_0, BP) ROW(P_SCENE, rtype_99, BP) ROW(P_SCENE, rtype_mip, OK)
    ROW(P_SCENE, toggle_unknown, BP) ROW(P_SCENE, toggle_ok, OK)
    ROW(P_SCENE, vox_null, BP) ROW(P_SCENE, vox_noname, BP) ROW(P_SCENE, vox_dimx0, BP)
    ROW(P_SCENE, vox_dimy0, BP) ROW(P_SCENE, vox_dimzneg, BP) ROW(P_SCENE, vox_nofields, BP)
    ROW(P_SCENE, vox_type0, BP) ROW(P_SCENE, vox_type99, BP) ROW(P_SCENE, vox_endian0, BP)
    ROW(P_SCENE, vox_endian3, BP) ROW(P_SCENE, vox_ok, OK) ROW(P_SCENE, vox_ok_dim1, OK)
    ROW(P_SCENE, interp_0, BP) ROW(P_SCENE, interp_99, BP) ROW(P_SCENE, interp_cubic, OK)
    ROW(P_SCENE, interp_nn, OK)
    ROW(P_SCENE, mapping_dup, BP) ROW(P_SCENE, mapping_taken, ERR_BADID)
    ROW(P_TOP, mapping_dup, BP) ROW(P_TOP, mapping_taken, ERR_BADID)
    ROW(P_SCENE, mapping_k0, BP) ROW(P_SCENE, mapping_n0, BP) ROW(P_SCENE, mapping_null, BP)
    ROW(P_SCENE, mapping_type, BP) ROW(P_SCENE, mapping_ok, OK) ROW(P_SCENE, mapping_ok_k2, OK)
    ROW(P_SCENE, traj_null, BP) ROW(P_SCENE, traj_type0, BP) ROW(P_SCENE, traj_type99, BP)
    ROW(P_SCENE, traj_bspline3, BP) ROW(P_SCENE, traj_bspline0, BP)
    ROW(P_SCENE, traj_bsplineneg, BP) ROW(P_SCENE, traj_taken, ERR_BADID)
    ROW(P_TOP, traj_taken, ERR_BADID)
    ROW(P_SCENE, traj_line, OK) ROW(P_SCENE, traj_circle, OK) ROW(P_SCENE, traj_bez2, OK)
    ROW(P_SCENE, traj_bez3, OK) ROW(P_SCENE, traj_bspline4, OK)
    ROW(P_SCENE, load_missing, ERR_FILEERROR) ROW(P_TOP, load_missing, ERR_FILEERROR)
    ROW(P_SCENE, load_malformed, ERR_FILEERROR) ROW(P_SCENE, load_empty, ERR_FILEERROR)
    ROW(P_SCENE, load_directory, ERR_FILEERROR) ROW(P_SCENE, load_noname, ERR_FILEERROR)
    ROW(P_SCENE, load_taken, ERR_BADID) ROW(P_TOP, load_taken_other, ERR_BADID)
    ROW(P_SCENE, load_ok, OK) ROW(P_TOP, load_ok, OK)
    ROW(P_SCENE, dim_unknown, ERR_BADID) ROW(P_OBJECT, dim_unknown, ERR_BADID)
    ROW(P_SCENE, dim_null, BP) ROW(P_OBJECT, dim_ok, OK)
    ROW(P_TOP, par_tasks0, BP) ROW(P_TOP, par_tasksneg, BP) ROW(P_TOP, par_nomachine, BP)
    ROW(P_TOP, par_nofile, BP) ROW(P_TOP, par_nullarg, BP) ROW(P_TOP, par_ok, ERR_PVM)
    ROW(P_OBJECT, scale_x0, BP) ROW(P_OBJECT, scale_yneg, BP) ROW(P_OBJECT, scale_z0, BP)
    ROW(P_OBJECT, scale_ok, OK)
    ROW(P_OBJECT, bound_x0, BP) ROW(P_OBJECT, bound_yneg, BP) ROW(P_OBJECT, bound_z0, BP)
    ROW(P_OBJECT, bound_ok, OK)
    ROW(P_OBJECT, tile_x0, BP) ROW(P_OBJECT, tile_yneg, BP) ROW(P_OBJECT, tile_z0, BP)
    ROW(P_OBJECT, tile_ok, OK)
    ROW(P_OBJECT, map_twofields, BP) ROW(P_OBJECT, map_nofield, BP) ROW(P_OBJECT, map_j0, BP)
    ROW(P_OBJECT, map_jk1, BP) ROW(P_OBJECT, map3_jk1, BP) ROW(P_OBJECT, map3_jneg, BP)
    ROW(P_OBJECT, map_unknown, ERR_BADID) ROW(P_OBJECT, map_ok, OK) ROW(P_OBJECT, map3_ok, OK)
    ROW(P_OBJECT, dataset_unknown, ERR_BADID) ROW(P_OBJECT, dataset_nofield, BP)
    ROW(P_OBJECT, dataset_ok, OK)
    ROW(P_OBJECT, lathe_unknown, ERR_BADID) ROW(P_OBJECT, lathe_gapneg, BP)
    ROW(P_OBJECT, lathe_ok, OK)
    ROW(P_OBJECT, sweep_unknown, ERR_BADID) ROW(P_OBJECT, sweep_unknown_traj, ERR_BADID)
    ROW(P_OBJECT, sweep_ok, OK)
    ROW(P_OBJECT, texture_unknown, ERR_BADID) ROW(P_OBJECT, texture_type0, BP)
    ROW(P_OBJECT, texture_type10, BP) ROW(P_OBJECT, texture_ok, OK)
    ROW(P_OBJECT, texture_ok_volume, OK)
    ROW(P_OBJECT, function_null, BP) ROW(P_OBJECT, function_nofield, BP)
    ROW(P_OBJECT, function_ok, OK)
    ROW(P_OBJECT, set_nofield, BP) ROW(P_OBJECT, set_ok, OK)
    ROW(P_OBJECT, normal_null, BP) ROW(P_OBJECT, stf_null, BP)
    ROW(P_OBJECT, ffd_null, BP) ROW(P_OBJECT, ffd_cells0, BP) ROW(P_OBJECT, ffd_cellsneg, BP)
    ROW(P_OBJECT, ffd_ok, OK)
    ROW(P_OBJECT, surface_twofields, BP) ROW(P_OBJECT, surface_nofield, BP)
    ROW(P_OBJECT, surface_ok, OK)
    ROW(P_OBJECT, rtex_type0, BP) ROW(P_OBJECT, rtex_type10, BP) ROW(P_OBJECT, rtex_bpp0, BP)
    ROW(P_OBJECT, rtex_bpp3, BP) ROW(P_OBJECT, rtex_w0, BP) ROW(P_OBJECT, rtex_h0, BP)
    ROW(P_OBJECT, rtex_wneg, BP) ROW(P_OBJECT, rtex_noname, BP) ROW(P_OBJECT, rtex_ok, OK)
    /* in a field function, in this order */
    RET(field_two, BP, 0.) RET(field_none, BP, 0.) RET(field_ok, OK, .5)
    RET(count_ok, OK, 1.)
    RET(hit_neg, BP, VL_FALSE) RET(hit_count, BP, VL_FALSE) RET(hit_ok, OK, VL_TRUE)
    RET(cfield_neg, BP, 0.) RET(cfield_count, BP, 0.) RET(cfield_two, BP, 0.)
    RET(cfield_ok, OK, .75)
    ROW(P_FIELDFN, cnormal_count, BP) ROW(P_FIELDFN, cnormal_null, BP)
    ROW(P_FIELDFN, cnormal_ok, OK)
    ROW(P_FIELDFN, getnormal_null, BP) ROW(P_FIELDFN, getnormal_ok, OK)
    ROW(P_FIELDFN, fset_outside, BP) ROW(P_FIELDFN, fset_partly_outside, BP)
    RET(field_ok, OK, .5)                    /* the failed vlSet changed nothing */
    ROW(P_FIELDFN, fset_g, OK) RET(field_g, OK, .25)
    ROW(P_FIELDFN, fmap_j0, BP) ROW(P_FIELDFN, fmap_unknown, ERR_BADID)
    ROW(P_FIELDFN, ftile_x0, BP) ROW(P_FIELDFN, fdataset_unknown, ERR_BADID)
    ROW(P_FIELDFN, ffunction_null, BP) ROW(P_FIELDFN, finterp_99, BP)
    RET(field_g, OK, .25)                    /* none of those set G */
};
#define N_ROWS ((int)(sizeof rows / sizeof rows[0]))

/* ---- setup ------------------------------------------------------------------- */

static void prepare(void)
{
    apt_files();
    snprintf(img_path, sizeof img_path, "%s", vlt_path("args.ppm"));
    snprintf(vox_path, sizeof vox_path, "%s", vlt_path("args-vox.vlb"));
    snprintf(rtex_path, sizeof rtex_path, "%s", vlt_path("args-rtex.pgm"));
    snprintf(bad_path, sizeof bad_path, "%s", vlt_path("malformed.vlb"));
    static const char bad[] = "VLIB.1\n2 2 two\n1\nuint8\nlittle\n\x01\x02\x03\x04";
    assert_true(vlt_write_file(bad_path, bad, sizeof bad - 1));
    snprintf(empty_path, sizeof empty_path, "%s", vlt_path("empty.vlb"));
    assert_true(vlt_write_file(empty_path, "", 0));
    snprintf(nodir_path, sizeof nodir_path, "%s", vlt_path("no-such-dir/out.ppm"));
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                ffd_identity[i][j][k][0] = i / 3.;
                ffd_identity[i][j][k][1] = j / 3.;
                ffd_identity[i][j][k][2] = k / 3.;
            }
}

static void open_place(int place)
{
    vlInit();
    assert_vlerror(ERR_OK);
    assert_true(apt_resources());
    vlMapping(MAP3, VL_RAMP, 3, 2, map3_data);
    assert_vlerror(ERR_OK);
    if (place >= P_SCENE)
        vlScene();
    if (place >= P_OBJECT)
        vlObject();
    assert_vlerror(ERR_OK);
}

static int check(const row *r, vlenum got, double ret)
{
    int bad = 0;
    if (got != r->want) {
        fprintf(stderr, "%s in %s: %s, expected %s\n", r->what, place_name[r->place],
                vlErrorString(got), vlErrorString(r->want));
        bad++;
    }
    if (r->check_ret && fabs(ret - r->ret) > 1e-9) {
        fprintf(stderr, "%s in %s: returned %g, expected %g\n", r->what, place_name[r->place], ret,
                r->ret);
        bad++;
    }
    return bad;
}

static void test_modelling_rows(void **state)
{
    (void)state;
    int bad = 0;
    for (int i = 0; i < N_ROWS; i++) {
        if (rows[i].place == P_FIELDFN)
            continue;
        open_place(rows[i].place);
        (void)vlField(VL_O);                 /* scope 10: the flag is now ERR_OUTSIDESCOPE */
        assert_vlerror(ERR_OUTSIDESCOPE);
        double ret = rows[i].call();
        bad += check(&rows[i], vlError(), ret);
        assert_int_not_equal(apt_close_all(), -1);
    }
    assert_int_equal(bad, 0);
}

/* ---- rows run in a field function ---------------------------------------------- */

static vlenum fn_got[N_ROWS];
static double fn_ret[N_ROWS];
static int fn_runs;

static void rec_field(vlvector p, void *misc)
{
    (void)p;
    (void)misc;
    if (fn_runs++ == 0)
        for (int i = 0; i < N_ROWS; i++) {
            if (rows[i].place != P_FIELDFN)
                continue;
            vlScale(1., 1., 1.);             /* scope 3: ERR_OUTSIDESCOPE here */
            fn_ret[i] = rows[i].call();
            fn_got[i] = vlError();
        }
    vlSet(VL_O | VL_R, .9);                  /* at every sample: refused, sets nothing */
}

static void test_callback_rows(void **state)
{
    (void)state;
    char *path = (char *)vlt_path("args-fn.vlb");
    setenv("VL_THREADS", "1", 1);
    fn_runs = 0;
    open_place(P_SCENE);
    vlObject();
    vlSet(VL_O, .5);
    vlFunction(VL_O | VL_G, rec_field, NULL);
    vlObject();
    vlSet(VL_O, .75);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlvoxelize v = apt_voxelize(VL_O | VL_R, .25, .75, 2, path);
    vlVoxelize(&v);
    assert_vlerror(ERR_OK);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    unsetenv("VL_THREADS");
    assert_true(fn_runs >= 8);
    int bad = 0;
    for (int i = 0; i < N_ROWS; i++)
        if (rows[i].place == P_FIELDFN)
            bad += check(&rows[i], fn_got[i], fn_ret[i]);
    /* O = .5 and R = 0 at every point: the refused vlSet set nothing */
    float f[16];
    assert_true(apt_read_floats(path, f, 16));
    for (int i = 0; i < 8; i++)
        if (f[2 * i] != .5f || f[2 * i + 1] != 0.f) {
            fprintf(stderr, "voxel %d: O %g R %g, expected O .5 R 0\n", i, f[2 * i], f[2 * i + 1]);
            bad++;
        }
    assert_int_equal(bad, 0);
}

/* ---- a failed call changes nothing: the object's field ------------------------ */

typedef struct field_case {
    const char *what;
    void (*call)(void);
    vlenum want;
    float o[4];                              /* O at x = -.75, 1/12, 11/12, 1.75 */
} field_case;

static void f_none(void) { vlTranslate(0., 0., 0.); }
static void f_scale_neg(void) { vlScale(2., -1., 2.); }
static void f_scale_zero(void) { vlScale(0., 1., 1.); }
static void f_scale_ok(void) { vlScale(2., 1., 1.); }
static void f_translate_ok(void) { vlTranslate(1., 0., 0.); }
static void f_bound_zero(void) { vlBoundary(0., 1., 1.); }
static void f_bound_ok(void) { vlBoundary(.5, 1., 1.); }
static void f_map_bad(void) { vlMap(VL_O, VL_O, MAP3, 4); }
static void f_map_ok(void) { vlMap(VL_O, VL_O, MAP3, 3); }
static void f_map_twofields(void) { vlMap(VL_O, VL_O | VL_R, MAP3, 3); }
static void f_tile_bad(void) { vlTile(VL_O, -1., 1., 1.); }
static void f_function_null(void) { vlFunction(VL_O, NULL, NULL); }
static void f_dataset_unknown(void) { vlDataset(VL_O, APT_FREE, VL_TRUE); }
static void f_set_bad(void) { vlSet(0, 0.); }
static void f_ffd_bad(void) { vlFreeForm(ffd_identity, 0); }

static const field_case field_cases[] = {
    {"nothing", f_none, ERR_OK, {0, 1, 1, 0}},
    {"vlScale(2,-1,2)", f_scale_neg, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlScale(0,1,1)", f_scale_zero, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlScale(2,1,1)", f_scale_ok, ERR_OK, {0, 1, 1, 1}},
    {"vlTranslate(1,0,0)", f_translate_ok, ERR_OK, {0, 0, 0, 1}},
    {"vlBoundary(0,1,1)", f_bound_zero, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlBoundary(.5,1,1)", f_bound_ok, ERR_OK, {0, 0, 0, 0}},
    {"vlMap j = k+1", f_map_bad, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlMap of two fields", f_map_twofields, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlMap j = k", f_map_ok, ERR_OK, {0, .6f, .6f, 0}},
    {"vlTile(-1,1,1)", f_tile_bad, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlFunction(NULL)", f_function_null, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlDataset of an unknown id", f_dataset_unknown, ERR_BADID, {0, 1, 1, 0}},
    {"vlSet of no field", f_set_bad, ERR_BADPARAMS, {0, 1, 1, 0}},
    {"vlFreeForm with 0 cells", f_ffd_bad, ERR_BADPARAMS, {0, 1, 1, 0}},
};

static void test_failed_calls_leave_fields(void **state)
{
    (void)state;
    char *path = (char *)vlt_path("args-field.vlb");
    setenv("VL_THREADS", "1", 1);
    for (size_t i = 0; i < sizeof field_cases / sizeof field_cases[0]; i++) {
        const field_case *c = &field_cases[i];
        open_place(P_OBJECT);
        vlSet(VL_O, 1.);
        c->call();
        if (vlError() != c->want)
            fail_msg("%s: %s, expected %s", c->what, vlErrorString(vlError()), vlErrorString(c->want));
        vlEnd();
        assert_vlerror(ERR_OK);
        /* four points along x through the middle of the unit domain */
        vlvoxelize v = {VL_O, {-.75, .5, .5}, {1.75, .5, .5}, 0., 1., {4, 1, 1},
                        VL_FLOAT, VL_LITTLE, path};
        remove(path);
        vlVoxelize(&v);
        vlEnd();
        if (vlError() != ERR_OK)
            fail_msg("%s: the scene's vlEnd gave %s", c->what, vlErrorString(vlError()));
        vlEnd();
        float o[4] = {0};
        assert_true(apt_read_floats(path, o, 4));
        for (int k = 0; k < 4; k++)
            if (fabsf(o[k] - c->o[k]) > 1e-6f)
                fail_msg("%s: O at point %d is %g, expected %g", c->what, k, o[k], c->o[k]);
    }
    unsetenv("VL_THREADS");
}

/* ---- a failed call changes nothing: camera, image, voxelisation ---------------- */

typedef struct scene_case {
    const char *what;
    void (*build)(void);
    vlenum want;                             /* of the scene's vlEnd */
} scene_case;

static void good_camera(void) { vlcamera c = cam(); vlCamera(&c); }
static void bad_camera(void)
{
    vlcamera c = cam();
    c.vrp[2] = -1.;                          /* would be a different picture */
    c.type = 99;
    vlCamera(&c);
    assert_vlerror(ERR_BADPARAMS);
}
static void sc_good_then_bad_camera(void) { good_camera(); bad_camera(); }
static void sc_bad_camera_image(void) { bad_camera(); vlImage(img_path, 1., 2, 2); }
static void sc_bad_camera(void) { bad_camera(); }
static void sc_good_then_bad_image(void)
{
    vlImage(img_path, 1., 2, 2);
    vlImage(img_path, 1., 0, 2);
    assert_vlerror(ERR_BADPARAMS);
}
static void sc_bad_image_camera(void)
{
    vlImage(NULL, 1., 2, 2);
    assert_vlerror(ERR_BADPARAMS);
    good_camera();
}
static void sc_bad_voxelize_camera(void)
{
    vlvoxelize v = vox();
    v.type = 0;
    vlVoxelize(&v);
    assert_vlerror(ERR_BADPARAMS);
    good_camera();
}

static void sc_unwritable_image(void)
{
    good_camera();
    vlImage(nodir_path, 1., 2, 2);
    assert_vlerror(ERR_OK);
}
static void sc_unwritable_voxels(void)
{
    vlvoxelize v = vox();
    v.filename = nodir_path;
    vlVoxelize(&v);
    assert_vlerror(ERR_OK);
}

static const scene_case scene_cases[] = {
    {"image in a folder that does not exist", sc_unwritable_image, ERR_FILEERROR},
    {"voxels in a folder that does not exist", sc_unwritable_voxels, ERR_FILEERROR},
    {"good camera, failed camera, no image", sc_good_then_bad_camera, ERR_INCOMPLETE},
    {"failed camera, image", sc_bad_camera_image, ERR_INCOMPLETE},
    {"failed camera only", sc_bad_camera, ERR_OK},
    {"image, failed image, no camera", sc_good_then_bad_image, ERR_INCOMPLETE},
    {"failed image, camera", sc_bad_image_camera, ERR_INCOMPLETE},
    {"failed vlVoxelize, camera", sc_bad_voxelize_camera, ERR_INCOMPLETE},
};

static void test_failed_calls_leave_scene(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof scene_cases / sizeof scene_cases[0]; i++) {
        open_place(P_SCENE);
        remove(vox_path);
        scene_cases[i].build();
        vlEnd();
        if (vlError() != scene_cases[i].want)
            fail_msg("%s: vlEnd gave %s, expected %s", scene_cases[i].what,
                     vlErrorString(vlError()), vlErrorString(scene_cases[i].want));
        vlRayDepth(2);                       /* the scene closed all the same */
        if (vlError() != ERR_OUTSIDESCOPE)
            fail_msg("%s: the scene is still open after its vlEnd", scene_cases[i].what);
        vlEnd();
        assert_false(apt_live());
        assert_false(exists(vox_path));      /* no voxelisation was recorded */
    }
}

/* The picture a failed vlCamera leaves is the one of the camera before it;
 * a different valid camera gives a different picture (so the comparison
 * can tell).  The unit cube seen from z = -3 fills about a third of it. */
static void far_camera(void) { vlcamera c = cam(); c.vrp[2] = -3.; vlCamera(&c); }
static void near_camera(void) { vlcamera c = cam(); c.vrp[2] = -1.2; vlCamera(&c); }
static void far_then_bad_near_camera(void)
{
    far_camera();
    vlcamera c = cam();
    c.vrp[2] = -1.2;
    c.type = 99;
    vlCamera(&c);
    assert_vlerror(ERR_BADPARAMS);
    c.type = VL_ORTHOGRAPHIC;
    c.viewport[1] = 0.;
    vlCamera(&c);
    assert_vlerror(ERR_BADPARAMS);
}

static char *render(const char *name, void (*cameras)(void), size_t *n)
{
    char *path = (char *)vlt_path(name);
    remove(path);
    vlInit();
    vlScene();
    vlToggle(VL_RECEIVELIGHT, VL_FALSE);     /* colour as it is: c = C */
    cameras();
    vlImage(path, 1., 8, 8);
    vlObject();
    vlSet(VL_O, .5);
    vlSet(VL_R | VL_G | VL_B | VL_KA, 1.);
    vlEnd();
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    char *b = vlt_read_file(path, n);
    assert_non_null(b);
    return b;
}

static void test_failed_camera_keeps_picture(void **state)
{
    (void)state;
    size_t na, nb, nc;
    char *a = render("cam-a.ppm", far_camera, &na);
    char *b = render("cam-b.ppm", far_then_bad_near_camera, &nb);
    char *c = render("cam-c.ppm", near_camera, &nc);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    assert_true(na != nc || memcmp(a, c, na) != 0);
    int lit = 0;                             /* the object is in the picture */
    for (size_t i = na - 8 * 8 * 3; i < na; i++)
        lit += a[i] != 0;
    assert_true(lit > 0);
    free(a);
    free(b);
    free(c);
}

/* ---- a failed call leaves ids free; the data is copied ------------------------- */

static void test_failed_calls_leave_ids(void **state)
{
    (void)state;
    vlvector d, v;
    open_place(P_SCENE);
    vlLoad(5, apt_missing_path);
    assert_vlerror(ERR_FILEERROR);
    vlDatasetDim(5, d, v);
    assert_vlerror(ERR_BADID);
    vlLoad(5, bad_path);
    assert_vlerror(ERR_FILEERROR);
    vlDatasetDim(5, d, v);
    assert_vlerror(ERR_BADID);
    vlLoad(5, apt_vol_path);                 /* the id was still free */
    assert_vlerror(ERR_OK);
    vlDatasetDim(5, d, v);
    assert_vlerror(ERR_OK);
    assert_true(d[0] == 2 && d[1] == 2 && d[2] == 2);
    assert_true(v[0] == 1 && v[1] == 1 && v[2] == 1);
    vlLoad(5, apt_img_path);                 /* taken: dataset 5 stays as it was */
    assert_vlerror(ERR_BADID);
    vlDatasetDim(5, d, v);
    assert_true(d[0] == 2 && d[1] == 2 && d[2] == 2);
    vlDatasetDim(APT_IMG, d, v);
    assert_true(d[0] == 2 && d[1] == 2 && d[2] == 1);

    /* a k-channel file takes ids id .. id+k-1: all of them must be free */
    static const char two[] = "VLIB.1\n2 1 1\n2\nuint8\nlittle\n\x01\x02\x03\x04";
    const char *two_path = vlt_path("two-channels.vlb");
    assert_true(vlt_write_file(two_path, two, sizeof two - 1));
    vlLoad(11, apt_vol_path);
    assert_vlerror(ERR_OK);
    vlLoad(10, (char *)two_path);            /* 11 is taken */
    assert_vlerror(ERR_BADID);
    vlDatasetDim(10, d, v);                  /* and 10 is still free */
    assert_vlerror(ERR_BADID);
    vlDatasetDim(11, d, v);
    assert_true(d[0] == 2 && d[1] == 2 && d[2] == 2);
    vlLoad(12, (char *)two_path);
    assert_vlerror(ERR_OK);
    vlDatasetDim(13, d, v);                  /* the second channel */
    assert_vlerror(ERR_OK);
    assert_true(d[0] == 2 && d[1] == 1 && d[2] == 1);
    vlDatasetDim(14, d, v);
    assert_vlerror(ERR_BADID);

    vlMapping(5, VL_RAMP, 1, 3, dup_x);
    assert_vlerror(ERR_BADPARAMS);
    vlObject();
    vlMap(VL_O, VL_O, 5, 1);                 /* no mapping 5 */
    assert_vlerror(ERR_BADID);
    vlEnd();
    vlMapping(5, VL_RAMP, 1, 3, unsorted);
    assert_vlerror(ERR_OK);

    vlTrajectory(5, VL_BSPLINE, bspl3, NULL, NULL);
    assert_vlerror(ERR_BADPARAMS);
    vlObject();
    vlSweep(VL_O, APT_IMG, 5, VL_FALSE);     /* no trajectory 5 */
    assert_vlerror(ERR_BADID);
    vlEnd();
    vlTrajectory(5, VL_LINE, line, NULL, NULL);
    assert_vlerror(ERR_OK);
    vlEnd();
    vlEnd();
    assert_false(apt_live());
}

static void test_data_is_copied(void **state)
{
    (void)state;
    char *path = (char *)vlt_path("args-copy.vlb");
    char *other = (char *)vlt_path("args-copy-other.vlb");
    double data[] = {0., 0., 1., 1.};
    remove(path);
    remove(other);
    open_place(P_SCENE);
    vlMapping(7, VL_RAMP, 1, 2, data);
    data[3] = .25;                           /* vlMapping copied the data */
    vlObject();
    vlSet(VL_R, 1.);
    vlMap(VL_O, VL_R, 7, 1);
    vlEnd();
    vlvoxelize v = apt_voxelize(VL_O, .25, .75, 2, path);
    vlVoxelize(&v);
    v.filename = other;                      /* vlVoxelize copied the struct */
    v.dim[0] = 1;
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    float o[8];
    assert_true(apt_read_floats(path, o, 8));
    for (int i = 0; i < 8; i++)
        assert_true(o[i] == 1.f);
    assert_false(exists(other));
}

/* ---- clamping --------------------------------------------------------------------- */

static void test_background_clipped(void **state)
{
    (void)state;
    char *path = (char *)vlt_path("args-bg.ppm");
    vlInit();
    vlScene();
    good_camera();
    vlBackground(2., -1., .5);
    assert_vlerror(ERR_OK);
    vlImage(path, 1., 2, 2);
    vlEnd();
    assert_vlerror(ERR_OK);
    vlEnd();
    size_t n;
    unsigned char *b = (unsigned char *)vlt_read_file(path, &n);
    assert_non_null(b);
    /* "P6 2 2 255" then 12 bytes */
    assert_true(n >= 12 && b[0] == 'P' && b[1] == '6');
    const unsigned char *px = b + n - 12;
    for (int i = 0; i < 4; i++) {
        assert_int_equal(px[3 * i], 255);
        assert_int_equal(px[3 * i + 1], 0);
        assert_true(px[3 * i + 2] == 127 || px[3 * i + 2] == 128);
    }
    free(b);
}

static int reset(void **state)
{
    (void)state;
    unsetenv("VL_THREADS");
    return apt_close_all() < 0;
}

int main(void)
{
    prepare();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_modelling_rows, reset),
        cmocka_unit_test_setup(test_callback_rows, reset),
        cmocka_unit_test_setup(test_failed_calls_leave_fields, reset),
        cmocka_unit_test_setup(test_failed_calls_leave_scene, reset),
        cmocka_unit_test_setup(test_failed_camera_keeps_picture, reset),
        cmocka_unit_test_setup(test_failed_calls_leave_ids, reset),
        cmocka_unit_test_setup(test_data_is_copied, reset),
        cmocka_unit_test_setup(test_background_clipped, reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
