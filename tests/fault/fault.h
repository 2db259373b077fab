/*
 * fault.h - what the fault tests share (header only, static functions):
 * small input files, a camera and a free-form grid, closing every open
 * block (where the block stack is: vlt_place, place.h), the heap in use,
 * comparing files, and finding temporaries left behind.
 */
#ifndef VL_FAULT_H
#define VL_FAULT_H

#include <dirent.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "place.h"
#include "testutil.h"
#include "io/io.h"
#include "util/util.h"

/* Input files, written once into the test's scratch folder:
 * a 2x2x2 uint8 VLB, a 2x2 PGM, a 2x2 PPM (3 channels), a 2x2 RGBA PNG. */
static char flt_vlb[700], flt_pgm[700], flt_ppm[700], flt_png[700];

static inline void flt_files(void)
{
    static const char vlb[] = "VLIB.1\n2 2 2\n1\nuint8\nlittle\n1 1 1\n0 255\n0 1\n"
                              "\x00\x20\x40\x60\x80\xa0\xc0\xff";
    static const char pgm[] = "P5\n2 2\n255\n\x00\x55\xaa\xff";
    static const char ppm[] = "P6\n2 2\n255\n\xff\x00\x00\x00\xff\x00\x00\x00\xff\x80\x80\x80";
    static const unsigned char rgba[16] = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 9, 9, 9, 9};
    if (flt_vlb[0])
        return;
    snprintf(flt_vlb, sizeof flt_vlb, "%s", vlt_path("in.vlb"));
    snprintf(flt_pgm, sizeof flt_pgm, "%s", vlt_path("in.pgm"));
    snprintf(flt_ppm, sizeof flt_ppm, "%s", vlt_path("in.ppm"));
    snprintf(flt_png, sizeof flt_png, "%s", vlt_path("in.png"));
    if (!vlt_write_file(flt_vlb, vlb, sizeof vlb - 1) || !vlt_write_file(flt_pgm, pgm, sizeof pgm - 1)
        || !vlt_write_file(flt_ppm, ppm, sizeof ppm - 1)
        || vli_image_write(flt_png, 2, 2, 4, 8, rgba, NULL) != ERR_OK) {
        fprintf(stderr, "cannot write the test inputs in %s\n", vlt_dir());
        abort();
    }
}

/* A perspective camera 20 units in front of the origin, looking at it. */
static inline vlcamera flt_camera(void)
{
    vlcamera c = {{0, 0, -20}, {0, 0, 0}, {0, 1, 0}, 1, {.8, .8}, VL_PERSPECTIVE};
    return c;
}

/* The identity free-form grid of vlFreeForm, its second layer along x
 * moved by bulge (0: the identity). */
static inline void flt_grid(vlvector c[4][4][4], double bulge)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++)
                vl_v3_set(c[i][j][k], i / 3. + (i == 1 ? bulge : 0), j / 3., k / 3.);
}

/* vlEnd until vlib is no longer initialised; the number of vlEnd calls (-1
 * when 16 were not enough). */
static inline int flt_close_all(void)
{
    int n = 0;
    while (vlt_place() >= 0) {
        if (n == 16)
            return -1;
        vlEnd();
        n++;
    }
    return n;
}

/* Bytes of the C heap in use (glibc's count, all arenas).  Under a sanitizer the
 * allocations bypass glibc (the figure does not move): the leak checker
 * does that job there. */
static inline size_t flt_heap(void)
{
    struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd;
}

/* Whether the file at path holds exactly the n bytes b (b NULL: that the
 * file does not exist). */
static inline int flt_file_is(const char *path, const char *b, size_t n)
{
    size_t len;
    char *got = vlt_read_file(path, &len);
    int same = b ? got && len == n && memcmp(got, b, n) == 0 : got == NULL;
    free(got);
    return same;
}

/* No temporary file (src/io writes one beside its target) in folder dir. */
static inline void flt_no_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, ".tmp"))
            fail_msg("a temporary file was left in %s: %s", dir, e->d_name);
    closedir(d);
}

#endif
