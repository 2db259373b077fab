/*
 * io.h - readers and writers (prefix vli_): VLB volumes, images, and the
 * other volume formats; every writer is atomic (a temporary file in the
 * target's folder, then rename), so a failure leaves no partial file and
 * any earlier file of that name intact.
 *
 * Errors are returned as vlenum codes (ERR_OK, ERR_FILEERROR,
 * ERR_INSUFFICIENTMEMORY); `why` (may be NULL) receives a short reason for
 * VL_DEBUG messages.  Thread-safe.
 *
 * Volumes read (each reader in its own file; load.c says which format a
 * file is, from its content alone): VLB (vlb.c), NIfTI-1 and NIfTI-2
 * through nifticlib (nifti.c), NRRD through teem (nrrd.c), MetaImage
 * (meta.c), VolPack .den (den.c), POV-Ray .df3 (df3.c); images (image.c).
 * raw.c holds what they share: mapping or reading a payload of raw
 * voxels, making it native, and header fields in either byte order.
 */
#ifndef VLI_IO_H
#define VLI_IO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>
#include "vlib.h"
#include "data/dataset.h"

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

#define VLI_WHY 512                     /* size of a reason buffer (a path and why) */
#define VLI_FORMAT 48                   /* size of a format-name buffer */

/* Read any supported file, the format decided by its content.  On success
 * *out is a vl_malloc'd array of *k single-channel datasets (channel 0..k-1)
 * sharing one store; release each one's store and vl_free the array.
 * Several components per voxel (vector, colour or time-series volumes,
 * image channels) are the k channels; cell sizes are the file's, (1,1,1)
 * when it has none; NaN voxels read as 0. */
vlenum vli_load(const char *path, vld_dataset **out, int *k, char why[VLI_WHY]);

/* vli_load that also names the format read into `format` (when not NULL;
 * "" if no reader took the file), e.g. "NIfTI-1, gzip" or "NRRD, raw,
 * detached data". */
vlenum vli_load_named(const char *path, vld_dataset **out, int *k, char format[VLI_FORMAT],
                      char why[VLI_WHY]);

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

/* Write the values of s as they are in memory (native byte order,
 * channels interleaved, x fastest) and nothing else. */
vlenum vli_raw_write(const char *path, const vld_store *s, char why[VLI_WHY]);

/* Write a w x h float RGB image (row 0 at the top) as PFM, atomically. */
vlenum vli_pfm_write(const char *path, int w, int h, const float *rgb, char why[VLI_WHY]);

/* Size in bytes of one value of a voxel type; 0 for an unknown type. */
size_t vli_type_size(vlenum type);

/* The VLB name of a voxel type ("uint8" ... "double"); NULL if unknown. */
const char *vli_type_name(vlenum type);

/* ---- inside the io layer ------------------------------------------------ */

/* Writes `why` (when not NULL) from a printf format; returns code. */
vlenum vli_fail(char why[VLI_WHY], vlenum code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* fn(misc), with numbers read and written in the C locale on this thread
 * (so that a program's decimal comma does not change what a header
 * means); if that locale cannot be made, in the current one. */
vlenum vli_c_numbers(vlenum (*fn)(void *misc), void *misc);

#ifdef VLIB_HAVE_ZLIB
/* *z reads f as a gzip stream from byte `at` on, through a duplicate of
 * f's descriptor: gzclose leaves f open, but the two share one offset, so
 * f is to be repositioned (rewind, fseeko) before it is read again.
 * ERR_FILEERROR for a negative `at` or no descriptor to spare;
 * ERR_INSUFFICIENTMEMORY. */
vlenum vli_gz_open(FILE *f, off_t at, gzFile *z);
#endif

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

/* A file as vli_load gives it to a reader. */
typedef struct vli_file {
    FILE *f;                            /* open, at its start */
    const char *path;                   /* its name: detached data lie beside it */
    uintmax_t size;                     /* in bytes */
    int gzip;                           /* f is a gzip stream (NIfTI inside) */
    const unsigned char *head;          /* its first n_head bytes (decompressed when */
    size_t n_head;                      /* gzip), which chose the reader */
    char format[VLI_FORMAT];            /* the reader names what it read */
} vli_file;

/* Readers used by vli_load; results as for vli_load.  A reader whose
 * library was left out of the build (stb, nifticlib, teem, zlib) fails
 * with ERR_FILEERROR and says so. */
vlenum vli_vlb_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_pnm_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_stb_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_nifti_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_nrrd_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_meta_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_den_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);
vlenum vli_df3_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);

/* Recognisers used by vli_load: whether the first n bytes b of a file
 * (of `size` bytes) begin a file of that format.  vli_nifti_sniff gives
 * the NIfTI version (1 or 2), 0 for anything else. */
int vli_nifti_sniff(const unsigned char *b, size_t n);
int vli_meta_sniff(const unsigned char *b, size_t n);
int vli_den_sniff(const unsigned char *b, size_t n);
int vli_df3_sniff(const unsigned char *b, size_t n, uintmax_t size);

/* ---- raw payloads (raw.c) ------------------------------------------------- */

/* Where a file holds its voxels and how they are laid out: x fastest,
 * then y, then z; k values per voxel, either interleaved (planes 1) or in
 * `planes` planes one after another, each with k/planes values of every
 * voxel (a NIfTI vector volume: planes = k). */
typedef struct vli_raw {
    FILE *f;
    uintmax_t offset;                   /* where the first value is */
    int dim[3], k;
    vlenum type;
    vlenum order;                       /* VL_BIG or VL_LITTLE, as stored */
    int planes;
} vli_raw;

/* The payload of r as a store with one reference: mapped when it is
 * large, native, interleaved and aligned, else read; then made native
 * (vli_store_native; NaNs are still there).  ERR_FILEERROR for a file
 * shorter than its payload or dimensions that overflow;
 * ERR_INSUFFICIENTMEMORY. */
vlenum vli_raw_load(const vli_raw *r, vld_store **out, char why[VLI_WHY]);

/* Make the values of *s, stored in `order` with their channels in
 * `planes` planes, what a store holds: native byte order, channels
 * interleaved.  Interleaving replaces *s (on failure,
 * ERR_INSUFFICIENTMEMORY, *s is released and set to NULL). */
vlenum vli_store_native(vld_store **s, vlenum order, int planes);

/* NaN values of a float or double store become 0 (only the pages that
 * hold one are written, which matters for a mapped store). */
void vli_clear_nans(vld_store *s);

/* The bytes X*Y*Z*k values of type take; ERR_FILEERROR (with why) when a
 * count is not positive or the product overflows. */
vlenum vli_raw_bytes(const int dim[3], int k, vlenum type, size_t *bytes, char why[VLI_WHY]);

/* A new zeroed store of X*Y*Z*k values of type, as a header gave them:
 * ERR_FILEERROR as for vli_raw_bytes, else ERR_INSUFFICIENTMEMORY. */
vlenum vli_raw_new(const int dim[3], int k, vlenum type, vld_store **out, char why[VLI_WHY]);

/* vli_channels with each channel's own data range, and cells `cell` (NULL:
 * (1,1,1)), after vli_clear_nans. */
vlenum vli_volume(vld_store *s, const double cell[3], vld_dataset **out, int *k);

/* The byte order of this machine (VL_BIG or VL_LITTLE). */
vlenum vli_native_order(void);

/* Reverse the bytes of each of count values of `size` bytes at p. */
void vli_swap(void *p, size_t count, size_t size);

/* The unsigned 16- or 32-bit field at b of a file, stored in `order`
 * (VL_BIG or VL_LITTLE). */
unsigned vli_get16(const unsigned char *b, vlenum order);
uint32_t vli_get32(const unsigned char *b, vlenum order);

/* The file `name` given in the header file `header`: relative names are
 * found in the header's folder.  vl_malloc'd; NULL when memory runs out. */
char *vli_beside(const char *header, const char *name);

#endif
