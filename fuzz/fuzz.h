/*
 * fuzz.h - what the fuzz targets, the seed generator and the regression
 * test (tests/fault/test_fuzz_regress.c) share (prefix vfz_).
 *
 * Two drivers, each a plain function of a byte string, so that a libFuzzer
 * target, a regression case (a C array) and a seed all run the same code:
 *
 *   vfz_load  the bytes are a file: written to the scratch folder, read by
 *             vli_load (the format decided by content, as vlLoad does),
 *             each channel sampled through every filter, then the same
 *             file loaded through vlLoad into a one-object scene that is
 *             rendered (4 x 4) and voxelised (3 x 3 x 3).
 *   vfz_api   the bytes are a program: a sequence of vl* commands with
 *             arguments (fuzz/api_ops.h), callbacks included, run through
 *             the public API; every block still open is closed at the end.
 *
 * Both return 0.  A broken promise of the API (an error code outside
 * ERR_OK..ERR_PVM, a vlEnd that does not close its block, vli_load
 * succeeding with no channel) aborts, so libFuzzer reports it as a crash.
 */
#ifndef VFZ_FUZZ_H
#define VFZ_FUZZ_H

#include <stddef.h>
#include <stdint.h>

/* A file in the scratch folder of this process (made on first use, under
 * $TMPDIR or /tmp, removed at exit); static buffer, 8 slots. */
const char *vfz_path(const char *name);

/* Write n bytes to path; 0 on failure. */
int vfz_write(const char *path, const void *bytes, size_t n);

/* Once per process: scratch folder, one render thread (VL_THREADS=1, so
 * runs are deterministic), the small files the API driver loads. */
void vfz_init(void);

int vfz_load(const uint8_t *data, size_t n);
int vfz_api(const uint8_t *data, size_t n);

/* Abort with a message (a broken promise): libFuzzer reports a crash. */
void vfz_fail(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2), noreturn))
#endif
    ;

/* ---- seeds (fuzz/seeds.c) ------------------------------------------------
 * Seed i of a family into buf (at most cap bytes); its length, or 0 when
 * there is no seed i (the callers try i = 0 .. 63).  Families: "vlb",
 * "image" (PGM, PPM, PBM, PNG, BMP, TGA, JPEG), "volume" (all of: "nrrd",
 * "meta" MetaImage, "nifti" NIfTI-1 and -2 and .nii.gz, "den" VolPack,
 * "df3" POV-Ray, each a family too) and "api" (programs). */
size_t vfz_seed(const char *family, int i, uint8_t *buf, size_t cap);
#define VFZ_SEED_MAX 16384

#endif
