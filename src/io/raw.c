/*
 * raw.c - payloads of raw voxels, shared by every volume reader: where a
 * file's voxels lie, whether they are mapped or read, and how they are
 * made what a store holds (native byte order, channels interleaved, no
 * NaNs); header fields in either byte order; the raw writer; file names
 * relative to a header.
 *
 * Mapping.  A payload of at least VLI_MAP_MIN bytes that is already in
 * native order, interleaved and aligned for its type in the file is
 * mapped (MAP_PRIVATE, so the few pages a NaN fix writes become private
 * copies and the file is never changed) instead of copied: a volume
 * larger than memory is then paged in from the file as it is sampled.
 * The mapping starts at the page holding the first value; the store
 * remembers only where the values start (vld_store_release finds the
 * page again).  A file shorter than its payload is refused before
 * mapping, since touching a mapped page past the end of a file is
 * SIGBUS, not an error code.
 *
 * NaN.  A NaN voxel reads as 0 (float and double data): the filters,
 * gradients and transfer functions have no meaning for it, and one NaN
 * would otherwise spread through every sample that touches it.  It is
 * cleared last, when a store becomes datasets (vli_volume), so that a
 * reader's own conversions (NIfTI scaling) see the NaN, not a 0.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "io/io.h"
#include "util/util.h"

#define VLI_MAP_MIN ((size_t)1 << 20)  /* smallest payload worth mapping */

vlenum vli_native_order(void)
{
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first ? VL_LITTLE : VL_BIG;
}

void vli_swap(void *p, size_t count, size_t size)
{
    unsigned char *b = p;
    for (size_t n = 0; n < count; n++, b += size)
        for (size_t i = 0; i < size / 2; i++) {
            unsigned char t = b[i];
            b[i] = b[size - 1 - i];
            b[size - 1 - i] = t;
        }
}

unsigned vli_get16(const unsigned char *b, vlenum order)
{
    return order == VL_BIG ? (unsigned)b[0] << 8 | b[1] : (unsigned)b[1] << 8 | b[0];
}

uint32_t vli_get32(const unsigned char *b, vlenum order)
{
    return order == VL_BIG ? (uint32_t)vli_get16(b, order) << 16 | vli_get16(b + 2, order)
                           : (uint32_t)vli_get16(b + 2, order) << 16 | vli_get16(b, order);
}

void vli_clear_nans(vld_store *s)
{
    size_t count = s->bytes / vld_type_size(s->type);
    if (s->type == VL_FLOAT) {
        float *v = s->data;
        for (size_t n = 0; n < count; n++)
            if (isnan(v[n]))
                v[n] = 0;
    } else if (s->type == VL_DOUBLE) {
        double *v = s->data;
        for (size_t n = 0; n < count; n++)
            if (isnan(v[n]))
                v[n] = 0;
    }
}

vlenum vli_store_native(vld_store **sp, vlenum order, int planes)
{
    vld_store *s = *sp;
    size_t size = vld_type_size(s->type);
    if (order != vli_native_order() && size > 1)
        vli_swap(s->data, s->bytes / size, size);
    if (planes > 1) {
        /* plane p holds values p*m .. p*m+m-1 of every voxel, m = k/planes */
        size_t m = (size_t)(s->k / planes), voxels = s->bytes / size / (size_t)s->k;
        size_t run = m * size, plane = voxels * run;
        vld_store *t;
        vlenum e = vld_store_new(&t, s->dim, s->k, s->type);
        if (e != ERR_OK) {
            vld_store_release(s);
            *sp = NULL;
            return e;
        }
        const unsigned char *src = s->data;
        unsigned char *dst = t->data;
        for (size_t p = 0; p < (size_t)planes; p++)
            for (size_t v = 0; v < voxels; v++)
                memcpy(dst + (v * (size_t)planes + p) * run, src + p * plane + v * run, run);
        vld_store_release(s);
        *sp = t;
    }
    return ERR_OK;
}

/* A store mapping the payload of r (bytes long) at r->offset; NULL when
 * it cannot be mapped (the caller reads instead) or memory runs out (*e
 * set). */
static vld_store *map_store(const vli_raw *r, size_t bytes, vlenum *e)
{
    size_t page = (size_t)sysconf(_SC_PAGESIZE);
    size_t lead = (size_t)(r->offset % page);
    if (bytes > SIZE_MAX - lead || r->offset - lead > (uintmax_t)INTMAX_MAX)
        return NULL;
    void *base = mmap(NULL, bytes + lead, PROT_READ | PROT_WRITE, MAP_PRIVATE, fileno(r->f),
                      (off_t)(r->offset - lead));
    if (base == MAP_FAILED)
        return NULL;
    vld_store *s;
    *e = vld_store_wrap(&s, r->dim, r->k, r->type, (char *)base + lead, bytes);
    if (*e != ERR_OK) {
        munmap(base, bytes + lead);
        return NULL;
    }
    s->mapped = 1;
    /* the mapping's last page is readable to its end (past the file's end: zeros) */
    s->pad = (page - (bytes + lead) % page) % page;
    return s;
}

vlenum vli_raw_bytes(const int dim[3], int k, vlenum type, size_t *bytes, char why[VLI_WHY])
{
    if (!vld_store_bytes(dim, k, type, bytes))
        return vli_fail(why, ERR_FILEERROR, "dimensions %d x %d x %d x %d are not a volume", dim[0],
                        dim[1], dim[2], k);
    return ERR_OK;
}

vlenum vli_raw_new(const int dim[3], int k, vlenum type, vld_store **out, char why[VLI_WHY])
{
    size_t bytes;
    vlenum e = vli_raw_bytes(dim, k, type, &bytes, why);
    /* vld_store_new accepts what vli_raw_bytes does: it can only run out of memory */
    return e == ERR_OK ? vld_store_new(out, dim, k, type) : e;
}

vlenum vli_raw_load(const vli_raw *r, vld_store **out, char why[VLI_WHY])
{
    size_t bytes, size = vld_type_size(r->type);
    vlenum e = vli_raw_bytes(r->dim, r->k, r->type, &bytes, why);
    if (e != ERR_OK)
        return e;
    struct stat st;
    if (fstat(fileno(r->f), &st) != 0 || st.st_size < 0)
        return vli_fail(why, ERR_FILEERROR, "cannot read the data: %s", strerror(errno));
    if (r->offset > (uintmax_t)st.st_size || (uintmax_t)st.st_size - r->offset < bytes)
        return vli_fail(why, ERR_FILEERROR,
                        "data file too short: %zu bytes of data expected at byte %ju of %ju",
                        bytes, r->offset, (uintmax_t)st.st_size);

    vld_store *s = NULL;
    int native = r->order == vli_native_order() || size == 1;
    if (native && r->planes <= 1 && r->offset % size == 0 && bytes >= VLI_MAP_MIN
        && S_ISREG(st.st_mode)) {
        s = map_store(r, bytes, &e);
        if (e != ERR_OK)
            return e;
    }
    if (!s) {
        if ((e = vld_store_new(&s, r->dim, r->k, r->type)) != ERR_OK)
            return e;                   /* memory: vli_raw_bytes took the dimensions */
        if (r->offset > (uintmax_t)INTMAX_MAX || fseeko(r->f, (off_t)r->offset, SEEK_SET) != 0
            || fread(s->data, 1, bytes, r->f) != bytes) {
            vld_store_release(s);
            return vli_fail(why, ERR_FILEERROR, "cannot read the data: %s",
                            ferror(r->f) ? strerror(errno) : "file ended");
        }
    }
    if ((e = vli_store_native(&s, r->order, r->planes)) != ERR_OK)
        return e;
    *out = s;
    return ERR_OK;
}

vlenum vli_volume(vld_store *s, const double cell[3], vld_dataset **out, int *k)
{
    vli_clear_nans(s);
    vlenum e = vli_channels(s, NULL, out, k);
    if (e == ERR_OK && cell)
        for (int c = 0; c < *k; c++)
            memcpy((*out)[c].cell, cell, sizeof (*out)[c].cell);
    return e;
}

char *vli_beside(const char *header, const char *name)
{
    const char *slash = strrchr(header, '/');
    if (name[0] == '/' || !slash)
        return vl_strdup(name);
    size_t dir = (size_t)(slash - header) + 1, len = strlen(name);
    char *p = vl_malloc(dir + len + 1);
    if (p) {
        memcpy(p, header, dir);
        memcpy(p + dir, name, len + 1);
    }
    return p;
}

/* ---- writing ------------------------------------------------------------ */

static vlenum raw_body(FILE *f, const void *misc, char why[VLI_WHY])
{
    const vld_store *s = misc;
    if (fwrite(s->data, 1, s->bytes, f) != s->bytes)
        return vli_fail(why, ERR_FILEERROR, "write failed: %s", strerror(errno));
    return ERR_OK;
}

vlenum vli_raw_write(const char *path, const vld_store *s, char why[VLI_WHY])
{
    return vli_write_atomic(path, raw_body, s, why);
}
