/*
 * apitest.h - what the api tests share (header only, static functions):
 * small VLB files to load, the resources every setup defines, a black-box
 * probe of whether vlib is initialised, closing every open block, and a
 * reader for the float VLB files vlVoxelize writes.
 *
 * Everything here uses the public API only (API.md); nothing internal.
 */
#ifndef VL_APITEST_H
#define VL_APITEST_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vlu.h"

/* Resource ids every setup defines (apt_resources): dataset APT_VOL is a
 * 2x2x2 volume, APT_IMG a 2x2x1 image; mapping APT_MAP has k = 1;
 * trajectory APT_TRAJ is a line through the domain.  APT_FREE is never
 * defined. */
enum { APT_VOL = 1, APT_IMG = 2, APT_MAP = 1, APT_TRAJ = 1, APT_FREE = 9 };

static char apt_vol_path[700], apt_img_path[700], apt_missing_path[700];

/* Write the two VLB files once (in the test's scratch folder). */
static inline void apt_files(void)
{
    static const char vol[] = "VLIB.1\n2 2 2\n1\nuint8\nlittle\n\x00\x10\x20\x30\x40\x50\x60\xff";
    static const char img[] = "VLIB.1\n2 2 1\n1\nuint8\nlittle\n\x00\x40\x80\xff";
    if (apt_vol_path[0])
        return;
    snprintf(apt_vol_path, sizeof apt_vol_path, "%s", vlt_path("vol.vlb"));
    snprintf(apt_img_path, sizeof apt_img_path, "%s", vlt_path("img.vlb"));
    snprintf(apt_missing_path, sizeof apt_missing_path, "%s", vlt_path("no-such-file.vlb"));
    if (!vlt_write_file(apt_vol_path, vol, sizeof vol - 1) ||
        !vlt_write_file(apt_img_path, img, sizeof img - 1)) {
        fprintf(stderr, "cannot write the test volumes in %s\n", vlt_dir());
        abort();
    }
    remove(apt_missing_path);
}

/* A program vlParallel cannot start (none is there): with valid arguments
 * vlParallel gives ERR_PVM, the layer's failure, in a build with MPI and
 * without, and never starts MPI. */
static char apt_no_slave[] = "/nonexistent/vlib-test-slave";

static double apt_map_data[] = {0., 0., 1., 1.};                 /* (x, v1) x 2 */
static double apt_line_data[] = {.5, .5, 0., .5, .5, 1.};        /* VL_LINE */

/* Define the shared resources in the current (top or scene) block; 0 when
 * one of them fails. */
static inline int apt_resources(void)
{
    apt_files();
    vlLoad(APT_VOL, apt_vol_path);
    if (vlError() != ERR_OK)
        return 0;
    vlLoad(APT_IMG, apt_img_path);
    if (vlError() != ERR_OK)
        return 0;
    vlMapping(APT_MAP, VL_RAMP, 1, 2, apt_map_data);
    if (vlError() != ERR_OK)
        return 0;
    vlTrajectory(APT_TRAJ, VL_LINE, apt_line_data, NULL, NULL);
    return vlError() == ERR_OK;
}

/* Whether vlib is between vlInit and the final vlEnd, seen from outside:
 * vlRayDepth(-1) fails wherever vlib is live (ERR_BADPARAMS in a scene,
 * ERR_OUTSIDESCOPE elsewhere), vlIsParent succeeds wherever it is live,
 * and when it is not live neither touches the flag. */
static inline int apt_live(void)
{
    vlRayDepth(-1);
    vlenum a = vlError();
    (void)vlIsParent();
    vlenum b = vlError();
    return a != b;
}

/* vlEnd until vlib is no longer live; the number of vlEnd calls it took
 * (-1 when 16 were not enough). */
static inline int apt_close_all(void)
{
    int n = 0;
    while (apt_live()) {
        if (n == 16)
            return -1;
        vlEnd();
        n++;
    }
    return n;
}

/* A valid camera looking down +z at the origin. */
static inline vlcamera apt_camera(void)
{
    vlcamera c = {{.5, .5, -10.}, {.5, .5, .5}, {0., 1., 0.}, 1., {1., 1.}, VL_PERSPECTIVE};
    return c;
}

/* A valid voxelisation of `fields` into file over [lo, hi]^3 at dim^3 points (float). */
static inline vlvoxelize apt_voxelize(vlint fields, double lo, double hi, int dim, char *file)
{
    vlvoxelize v = {fields, {lo, lo, lo}, {hi, hi, hi}, 0., 1., {dim, dim, dim},
                    VL_FLOAT, VL_LITTLE, file};
    return v;
}

/* The n float values of a little-endian float VLB file (the last 4n
 * bytes); 0 when the file is missing or short. */
static inline int apt_read_floats(const char *path, float *out, size_t n)
{
    size_t len;
    unsigned char *b = (unsigned char *)vlt_read_file(path, &len);
    if (!b || len < 4 * n) {
        free(b);
        return 0;
    }
    const unsigned char *d = b + len - 4 * n;
    for (size_t i = 0; i < n; i++) {
        unsigned u = (unsigned)d[4 * i] | (unsigned)d[4 * i + 1] << 8 |
                     (unsigned)d[4 * i + 2] << 16 | (unsigned)d[4 * i + 3] << 24;
        memcpy(&out[i], &u, 4);
    }
    free(b);
    return 1;
}

#endif
