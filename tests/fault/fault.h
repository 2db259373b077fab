/*
 * fault.h - what the fault tests share (header only, static functions):
 * small input files, closing every open block, where the block stack is
 * (seen from outside, through the API), the heap in use, and comparing
 * files.
 */
#ifndef VL_FAULT_H
#define VL_FAULT_H

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* Where the block stack is, seen through the API: 0 top, 1 scene, 2 object,
 * 3 child object, -1 not initialised.  Each probe fails in exactly one
 * place with ERR_BADPARAMS (elsewhere ERR_OUTSIDESCOPE); before vlInit none
 * touches the flag.  Changes the flag. */
static inline int flt_place(void)
{
    vlScale(0, 1, 1);                          /* scope 3 */
    vlenum a = vlError();
    vlRayDepth(-1);                            /* scope 2 */
    vlenum b = vlError();
    vlParallel(NULL, NULL, 0, NULL, 0, 1);     /* scope 1 */
    vlenum c = vlError();
    if (a == b && b == c)
        return -1;
    if (a == ERR_BADPARAMS) {
        vlSurface(0, 0);                       /* in a child: ERR_OUTSIDESCOPE first */
        return vlError() == ERR_OUTSIDESCOPE ? 3 : 2;
    }
    return b == ERR_BADPARAMS ? 1 : c == ERR_BADPARAMS ? 0 : -2;
}

/* vlEnd until vlib is no longer initialised; the number of vlEnd calls (-1
 * when 16 were not enough). */
static inline int flt_close_all(void)
{
    int n = 0;
    while (flt_place() >= 0) {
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

#endif
