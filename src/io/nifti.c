/*
 * nifti.c - NIfTI-1 and NIfTI-2 volumes through nifticlib: single files
 * (.nii, and .nii.gz read through nifticlib's znzlib) and header/image
 * pairs (.hdr + .img, the image file found by nifticlib's naming rules).
 *
 * nifticlib interprets the header: it is byte-swapped when its
 * sizeof_hdr says so, checked (nifti_hdr1_looks_good /
 * nifti_hdr2_looks_good) and converted to a nifti_image, which fixes the
 * dimensions, voxel size, data offset and scaling.  The data itself is
 * loaded here, so that an uncompressed file in native byte order can be
 * mapped (vli_raw_load) rather than copied, which nifti_image_load
 * cannot do.
 *
 * What a volume becomes: dim[1..3] are X, Y, Z; every further dimension
 * (time, and dim[5], where NIfTI keeps vector components) multiplies the
 * channels, stored planar in the file (one whole volume per channel) and
 * interleaved in the store.  RGB24 and RGBA32 voxels are 3 or 4 uint8
 * channels.  pixdim[1..3] are the cell sizes, in the file's units; the
 * qform/sform orientation is not applied (voxel (i,j,k) is dataset voxel
 * (i,j,k)).  A scl_slope other than 0 or 1 (or an intercept) is applied,
 * giving float data (double for 32-bit integers and doubles); RGB is
 * never scaled, as the standard says.  Rejected: complex, 64-bit integer,
 * 128-bit float and 1-bit data, ANALYZE 7.5 headers (no NIfTI magic), and
 * headers nifticlib does not accept.
 *
 * nifticlib prints its complaints to stderr unless its debug level is 0;
 * it is set to 0 once, so a bad file is reported only through `why`.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "io/io.h"
#include "util/util.h"

#ifdef VLIB_HAVE_NIFTI
#include <nifti2_io.h>
#endif

int vli_nifti_sniff(const unsigned char *b, size_t n)
{
    if (n >= 348 && (vli_get32(b, VL_LITTLE) == 348 || vli_get32(b, VL_BIG) == 348)
        && (memcmp(b + 344, "n+1", 4) == 0 || memcmp(b + 344, "ni1", 4) == 0))
        return 1;
    if (n >= 540 && (vli_get32(b, VL_LITTLE) == 540 || vli_get32(b, VL_BIG) == 540)
        && (memcmp(b + 4, "n+2\0\r\n\032\n", 8) == 0 || memcmp(b + 4, "ni2\0\r\n\032\n", 8) == 0))
        return 2;
    return 0;
}

#ifdef VLIB_HAVE_NIFTI

#define NII_CHUNK ((size_t)1 << 26)    /* bytes read from a gzip stream at a time */

static pthread_once_t quiet_once = PTHREAD_ONCE_INIT;

static void quiet(void)
{
    nifti_set_debug_level(0);
}

/* vlib's type and components per voxel for a NIfTI datatype; 0 when it
 * has none. */
static vlenum type_of(int datatype, int *comps)
{
    *comps = 1;
    switch (datatype) {
    case DT_UINT8: return VL_UINT8;
    case DT_INT8: return VL_INT8;
    case DT_UINT16: return VL_UINT16;
    case DT_INT16: return VL_INT16;
    case DT_UINT32: return VL_UINT32;
    case DT_INT32: return VL_INT32;
    case DT_FLOAT32: return VL_FLOAT;
    case DT_FLOAT64: return VL_DOUBLE;
    case DT_RGB24: *comps = 3; return VL_UINT8;
    case DT_RGBA32: *comps = 4; return VL_UINT8;
    default: return 0;
    }
}

/* Whether vlib reads a NIfTI datatype; why set if not.  Checked before
 * nifticlib converts the header, which complains on stderr about a
 * datatype it does not know whatever its debug level. */
static int datatype_ok(int datatype, char why[VLI_WHY])
{
    int comps;
    if (type_of(datatype, &comps))
        return 1;
    vli_fail(why, ERR_FILEERROR, "NIfTI datatype %d (%s) is not read", datatype,
             nifti_datatype_string(datatype));
    return 0;
}

/* Whether the header's dim[0] is 1 .. 7; why set if not.  nifticlib
 * decides from dim[0] whether a header needs swapping: outside that range
 * it swaps a header vlib has already put in native order, then complains
 * on stderr about the dimensions it made ("bad dim[1]"). */
static int dims_ok(int ver, long long ndim, char why[VLI_WHY])
{
    if (ndim >= 1 && ndim <= 7)
        return 1;
    vli_fail(why, ERR_FILEERROR, "bad NIfTI-%d header (dim[0] %lld is not 1 .. 7)", ver, ndim);
    return 0;
}

/* nim, with why set when nifticlib could not make it. */
static nifti_image *converted(nifti_image *nim, char why[VLI_WHY])
{
    if (!nim)
        vli_fail(why, ERR_FILEERROR, "nifticlib cannot convert the NIfTI header");
    return nim;
}

/* The nifti_image of the header that the n bytes b (decompressed) of the
 * file path begin with (NIfTI version ver); *swapped tells whether the
 * file is in the other byte order.  NULL with why set when nifticlib does
 * not accept it. */
static nifti_image *read_header(const unsigned char *b, size_t n, const char *path, int *ver,
                                int *swapped, char why[VLI_WHY])
{
    *ver = vli_nifti_sniff(b, n);
    if (*ver == 1) {
        nifti_1_header h;
        memcpy(&h, b, sizeof h);
        *swapped = h.sizeof_hdr != 348;
        if (*swapped)
            swap_nifti_header(&h, 1);
        if (!datatype_ok(h.datatype, why) || !dims_ok(*ver, h.dim[0], why))
            return NULL;
        if (nifti_hdr1_looks_good(&h))
            return converted(nifti_convert_n1hdr2nim(h, path), why);
    } else if (*ver == 2) {
        nifti_2_header h;
        memcpy(&h, b, sizeof h);
        *swapped = h.sizeof_hdr != 540;
        if (*swapped)
            swap_nifti_header(&h, 2);
        if (!datatype_ok(h.datatype, why) || !dims_ok(*ver, h.dim[0], why))
            return NULL;
        if (nifti_hdr2_looks_good(&h))
            return converted(nifti_convert_n2hdr2nim(h, path), why);
    } else {
        vli_fail(why, ERR_FILEERROR, "not a NIfTI header (or the file is shorter than one)");
        return NULL;
    }
    vli_fail(why, ERR_FILEERROR, "bad NIfTI-%d header (dimensions or voxel offset)", *ver);
    return NULL;
}

/* Values v of *sp become slope * v + inter, in a new float store (double
 * for 32-bit integers and doubles, which float would round).  *sp is
 * replaced; on failure it is released and set to NULL. */
static vlenum scale_store(vld_store **sp, double slope, double inter)
{
    vld_store *s = *sp, *t;
    int wide = s->type == VL_INT32 || s->type == VL_UINT32 || s->type == VL_DOUBLE;
    vlenum e = vld_store_new(&t, s->dim, s->k, wide ? VL_DOUBLE : VL_FLOAT);
    if (e == ERR_OK) {
        size_t count = s->bytes / vld_type_size(s->type);
        for (size_t n = 0; n < count; n++) {
            double v = slope * vld_store_value(s, n) + inter;
            if (wide)
                ((double *)t->data)[n] = v;
            else
                ((float *)t->data)[n] = (float)v;
        }
    }
    vld_store_release(s);
    *sp = e == ERR_OK ? t : NULL;
    return e;
}

/* Read the payload of a gzip stream at `offset` into a new store. */
static vlenum read_stream(znzFile z, uintmax_t offset, const int dim[3], int k, vlenum type,
                          vld_store **out, char why[VLI_WHY])
{
    vld_store *s;
    vlenum e = vli_raw_new(dim, k, type, &s, why);
    if (e != ERR_OK)
        return e;
    size_t bytes = s->bytes;
    if (offset > (uintmax_t)INTMAX_MAX || znzseek(z, (znz_off_t)offset, SEEK_SET) < 0) {
        vld_store_release(s);
        return vli_fail(why, ERR_FILEERROR, "no data at byte %ju", offset);
    }
    for (size_t done = 0; done < bytes;) {
        size_t n = bytes - done < NII_CHUNK ? bytes - done : NII_CHUNK;
        if (znzread((char *)s->data + done, 1, n, z) != n) {
            vld_store_release(s);
            return vli_fail(why, ERR_FILEERROR, "data ends after %zu of %zu bytes", done, bytes);
        }
        done += n;
    }
    *out = s;
    return ERR_OK;
}

/* Load the data of nim from its own file (single-file NIfTI) or its image
 * file (a pair), in the byte order `order`. */
static vlenum load_data(vli_file *src, const nifti_image *nim, int pair, const int dim[3],
                        int k, vlenum type, int planes, vlenum order, int *gz,
                        vld_store **out, char why[VLI_WHY])
{
    char *img = pair ? nifti_findimgname(src->path, nim->nifti_type) : NULL;
    if (pair && !img)
        return vli_fail(why, ERR_FILEERROR, "no image file (.img) beside the NIfTI header");
    const char *name = img ? img : src->path;
    *gz = img ? nifti_is_gzfile(img) : src->gzip;
    uintmax_t offset = (uintmax_t)nim->iname_offset;
    vlenum e;
    if (*gz) {
        znzFile z = znzopen(name, "rb", 1);
        if (znz_isnull(z))
            e = vli_fail(why, ERR_FILEERROR, "cannot open %s", name);
        else {
            e = read_stream(z, offset, dim, k, type, out, why);
            znzclose(z);
            if (e == ERR_OK)
                e = vli_store_native(out, order, planes);
        }
    } else {
        FILE *f = img ? fopen(img, "rb") : src->f;
        if (!f)
            e = vli_fail(why, ERR_FILEERROR, "cannot open %s: %s", img, strerror(errno));
        else {
            vli_raw r = {f, offset, {dim[0], dim[1], dim[2]}, k, type, order, planes};
            e = vli_raw_load(&r, out, why);
            if (img)
                fclose(f);
        }
    }
    free(img);                          /* nifticlib's allocation */
    return e;
}

vlenum vli_nifti_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    pthread_once(&quiet_once, quiet);
    if (src->gzip && !nifti_compiled_with_zlib())
        return vli_fail(why, ERR_FILEERROR, "gzip-compressed NIfTI, but nifticlib has no zlib");
    int ver, swapped = 0;
    nifti_image *nim = read_header(src->head, src->n_head, src->path, &ver, &swapped, why);
    if (!nim)
        return ERR_FILEERROR;

    vlenum e = ERR_OK;
    int comps, dim[3], channels = 1;
    vlenum type = type_of(nim->datatype, &comps);
    const int64_t n3[3] = {nim->nx, nim->ny, nim->nz};
    for (int a = 0; a < 3 && e == ERR_OK; a++) {
        if (n3[a] < 1 || n3[a] > INT_MAX)
            e = vli_fail(why, ERR_FILEERROR, "bad NIfTI dimension %d: %lld", a + 1, (long long)n3[a]);
        else
            dim[a] = (int)n3[a];
    }
    /* dimensions 4..dim[0] are further channels (those past dim[0] may
     * be 0 or 1, and count as 1) */
    for (int a = 4; a <= 7 && a <= nim->dim[0] && e == ERR_OK; a++) {
        if (nim->dim[a] < 1 || nim->dim[a] > INT_MAX / channels)
            e = vli_fail(why, ERR_FILEERROR, "too many NIfTI volumes (dimension %d: %lld)", a,
                         (long long)nim->dim[a]);
        else
            channels *= (int)nim->dim[a];
    }
    if (e == ERR_OK && channels > INT_MAX / comps)
        e = vli_fail(why, ERR_FILEERROR, "too many channels");
    if (e != ERR_OK) {
        nifti_image_free(nim);
        return e;
    }

    int pair = nim->nifti_type == NIFTI_FTYPE_NIFTI1_2 || nim->nifti_type == NIFTI_FTYPE_NIFTI2_2;
    vlenum native = vli_native_order();
    vlenum order = swapped ? (native == VL_LITTLE ? VL_BIG : VL_LITTLE) : native;
    int gz = 0;
    vld_store *s;
    e = load_data(src, nim, pair, dim, channels * comps, type, channels, order, &gz, &s, why);
    double slope = nim->scl_slope, inter = nim->scl_inter;
    if (e == ERR_OK && comps == 1 && slope != 0 && isfinite(slope) && isfinite(inter)
        && (slope != 1 || inter != 0))
        e = scale_store(&s, slope, inter);
    double cell[3] = {fabs(nim->dx), fabs(nim->dy), fabs(nim->dz)};
    for (int a = 0; a < 3; a++)
        if (!(cell[a] > 0) || !isfinite(cell[a]))
            cell[a] = 1;
    nifti_image_free(nim);
    if (e != ERR_OK)
        return e;
    snprintf(src->format, sizeof src->format, "NIfTI-%d%s%s", ver, pair ? ", .hdr/.img pair" : "",
             gz ? ", gzip" : "");
    return vli_volume(s, cell, out, k);
}

#else

vlenum vli_nifti_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    (void)src;
    (void)out;
    (void)k;
    return vli_fail(why, ERR_FILEERROR,
                    "a NIfTI file (nifticlib, libnifti2-dev, was left out of this build)");
}

#endif
