/*
 * io.h - readers and writers (prefix vli_): VLB volumes, images, and the
 * other volume formats; every writer is atomic (a temporary file in the
 * target's folder, then rename), so a failure leaves no partial file and
 * any earlier file of that name intact.
 *
 * Errors are returned as vlenum codes (ERR_OK, ERR_FILEERROR,
 * ERR_INSUFFICIENTMEMORY); `why` (may be NULL) receives a short reason for
 * VL_DEBUG messages.  Thread-safe.
 */
#ifndef VLI_IO_H
#define VLI_IO_H

#include <stddef.h>
#include <stdio.h>
#include "vlib.h"
#include "data/dataset.h"

#define VLI_WHY 160                     /* size of a reason buffer */

/* Read any supported file, the format decided by its content.  On success
 * *out is a vl_malloc'd array of *k single-channel datasets (channel 0..k-1)
 * sharing one store; release each one's store and vl_free the array. */
vlenum vli_load(const char *path, vld_dataset **out, int *k, char why[VLI_WHY]);

/* Description of a VLB file to write. */
typedef struct vli_vlb {
    int dim[3];
    int k;                              /* channels, interleaved innermost */
    vlenum type;                        /* VL_UINT8 ... VL_DOUBLE */
    vlenum endian;                      /* VL_BIG or VL_LITTLE: byte order written */
    double cell[3];                     /* written when has_cell */
    double min, max, nmin, nmax;        /* written when has_range (both lines) */
    int has_cell, has_range;
} vli_vlb;

/* Write a VLB file: header from h, then X*Y*Z*k values of h->type given in
 * native byte order in data (converted to h->endian on the way out). */
vlenum vli_vlb_write(const char *path, const vli_vlb *h, const void *data, char why[VLI_WHY]);

/* Write an 8-bit image of w x h pixels with `channels` (1 grey, 3 RGB, 4
 * RGBA) interleaved, row 0 at the top; the suffix of path picks the format:
 * .ppm (and anything unknown) and .pgm natively, .png .bmp .tga .jpg/.jpeg
 * through stb.  16-bit output (bits 16) is written for .png and .pgm/.ppm. */
vlenum vli_image_write(const char *path, int w, int h, int channels, int bits,
                       const void *pixels, char why[VLI_WHY]);

/* Write a w x h float RGB image (row 0 at the top) as PFM, atomically. */
vlenum vli_pfm_write(const char *path, int w, int h, const float *rgb, char why[VLI_WHY]);

/* Size in bytes of one value of a voxel type; 0 for an unknown type. */
size_t vli_type_size(vlenum type);

/* ---- inside the io layer ------------------------------------------------ */

/* Writes `why` (when not NULL) from a printf format; returns code. */
vlenum vli_fail(char why[VLI_WHY], vlenum code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The body of a file, written to f by vli_write_atomic. */
typedef vlenum (*vli_body)(FILE *f, const void *misc, char why[VLI_WHY]);

/* Replace path atomically: body writes a new file beside it, which is
 * renamed onto path only when every write and the close succeeded;
 * otherwise it is removed and path is untouched.  body's error is
 * returned as it is; a file that cannot be written is ERR_FILEERROR. */
vlenum vli_write_atomic(const char *path, vli_body body, const void *misc, char why[VLI_WHY]);

/* The k datasets (channels) of s as a vl_malloc'd array; s's one
 * reference becomes k.  range NULL: each channel gets the min and max of
 * its own data, else range[0], range[1]; cells (1,1,1), normalise [0,1].
 * On failure (ERR_INSUFFICIENTMEMORY) s is released. */
vlenum vli_channels(vld_store *s, const double range[2], vld_dataset **out, int *k);

/* Readers used by vli_load, each given the file at its start; results as
 * for vli_load.  vli_stb_read fails with ERR_FILEERROR in a build without
 * stb. */
vlenum vli_vlb_read(FILE *f, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_pnm_read(FILE *f, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_stb_read(FILE *f, vld_dataset **out, int *k, char why[VLI_WHY]);

#endif
