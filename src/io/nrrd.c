/*
 * nrrd.c - NRRD volumes through teem: .nrrd with the data attached and
 * .nhdr with detached data files, in any encoding teem reads (raw, gzip,
 * bzip2, ascii, hex).
 *
 * teem reads the header twice at most.  The first pass parses it only
 * (skipData) and keeps the single data file open at the payload, its
 * line skips (and, for raw data, byte skips) done: a raw payload is then
 * loaded here (vli_raw_load), so that a large native one is mapped, not
 * copied, and a gzip one is inflated here with zlib, because teem 1.12
 * leaks its gzip stream when the data are cut short.  Any other encoding
 * (bzip2, ascii, hex), or data split over several files, is decoded by a
 * second, full nrrdRead, whose buffer the store adopts.
 *
 * Axes.  axis 0 is the fastest.  One axis may hold the components of a
 * voxel: the one whose kind is not a domain kind (vector, RGB-color,
 * list, complex, ...); with four axes and no such kind, axis 3 when every
 * kind says domain, space or time (a series of volumes), else axis 0 (an
 * RGB or vector volume written without kinds).  Components on the
 * fastest axis are interleaved as in the store; on the slowest they are
 * planar and get interleaved.  The other axes (at most three) are X, Y,
 * Z; their cell sizes are teem's spacing (the length of the space
 * direction, or the spacing field; its absolute value), 1 when the file
 * has none.  Orientation and origin are not applied.  Rejected: more
 * than four axes, components on a middle axis, 64-bit integer and block
 * types, data from standard input.
 *
 * teem keeps its error reports (biff) and some state in globals, so every
 * call into it holds one lock.
 */
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "io/io.h"
#include "util/util.h"

#ifdef VLIB_HAVE_TEEM
#include <teem/nrrd.h>

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

#define NRRD_CHUNK ((size_t)1 << 26)    /* bytes inflated at a time */

static pthread_mutex_t teem_lock = PTHREAD_MUTEX_INITIALIZER;

/* How a NRRD's array becomes a store. */
typedef struct nrrd_layout {
    int dim[3], k, planes;
    vlenum type;
    double cell[3];
} nrrd_layout;

/* Report teem's error after `what`: the last line of its report, which
 * is the innermost call and names what was wrong, without the
 * "[nrrd] function: " that starts it. */
static vlenum teem_fail(char why[VLI_WHY], const char *what)
{
    char *err = biffGetDone(NRRD);
    const char *line = "";
    size_t len = 0;
    for (const char *p = err ? err : ""; *p; p += strcspn(p, "\n"), p += *p == '\n') {
        size_t n = strcspn(p, "\n");
        if (n) {
            line = p;
            len = n;
        }
    }
    const char *colon = memchr(line, ':', len);
    if (colon && colon + 2 <= line + len) {
        len -= (size_t)(colon + 2 - line);
        line = colon + 2;
    }
    vlenum e = vli_fail(why, ERR_FILEERROR, "%s: %.*s", what, (int)len, line);
    free(err);
    return e;
}

static vlenum layout_of(const Nrrd *nrrd, nrrd_layout *l, char why[VLI_WHY])
{
    unsigned n = nrrd->dim;
    switch (nrrd->type) {
    case nrrdTypeChar: l->type = VL_INT8; break;
    case nrrdTypeUChar: l->type = VL_UINT8; break;
    case nrrdTypeShort: l->type = VL_INT16; break;
    case nrrdTypeUShort: l->type = VL_UINT16; break;
    case nrrdTypeInt: l->type = VL_INT32; break;
    case nrrdTypeUInt: l->type = VL_UINT32; break;
    case nrrdTypeFloat: l->type = VL_FLOAT; break;
    case nrrdTypeDouble: l->type = VL_DOUBLE; break;
    default:
        return vli_fail(why, ERR_FILEERROR, "NRRD type %s is not read",
                        airEnumStr(nrrdType, nrrd->type));
    }
    if (n < 1 || n > 4)
        return vli_fail(why, ERR_FILEERROR, "NRRD of %u axes (1 to 4 are read)", n);
    int ch = -1, known = 0;
    for (unsigned a = 0; a < n; a++) {
        int kind = nrrd->axis[a].kind;
        if (kind == nrrdKindUnknown)
            continue;
        known++;
        if (!nrrdKindIsDomain(kind)) {
            if (ch >= 0)
                return vli_fail(why, ERR_FILEERROR, "NRRD axes %d and %u are both components", ch,
                                a);
            ch = (int)a;
        }
    }
    if (ch < 0 && n == 4)
        ch = known == 4 ? 3 : 0;
    if (ch > 0 && ch != (int)n - 1)
        return vli_fail(why, ERR_FILEERROR,
                        "NRRD components on axis %d (only the fastest or slowest axis)", ch);
    int d = 0;
    for (unsigned a = 0; a < n; a++) {
        if (nrrd->axis[a].size > INT_MAX)
            return vli_fail(why, ERR_FILEERROR, "NRRD axis %u too long", a);
        if ((int)a == ch)
            continue;
        double sp, vec[NRRD_SPACE_DIM_MAX];
        int status = nrrdSpacingCalculate(nrrd, a, &sp, vec);
        int known_sp = status == nrrdSpacingStatusScalarNoSpace
                       || status == nrrdSpacingStatusScalarWithSpace
                       || status == nrrdSpacingStatusDirection;
        l->dim[d] = (int)nrrd->axis[a].size;
        l->cell[d] = known_sp && isfinite(sp) && sp != 0 ? fabs(sp) : 1;
        d++;
    }
    for (; d < 3; d++) {
        l->dim[d] = 1;
        l->cell[d] = 1;
    }
    l->k = ch >= 0 ? (int)nrrd->axis[ch].size : 1;
    l->planes = ch > 0 ? l->k : 1;
    return ERR_OK;
}

/* The folder of path, as teem wants it for header-relative data files
 * (malloc'd through teem, which frees it with the NrrdIoState). */
static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir = airStrdup(slash ? path : ".");
    if (dir && slash)
        dir[slash - path > 0 ? slash - path : 1] = 0;
    return dir;
}

#ifdef VLIB_HAVE_ZLIB
/* Inflate the gzip payload that starts at data's position into a new
 * store laid out as l says, after `skip` bytes of the inflated stream
 * (NRRD's byte skip, which for compressed data counts inflated bytes). */
static vlenum read_gzip(FILE *data, long skip, const nrrd_layout *l, vlenum order,
                        vld_store **out, char why[VLI_WHY])
{
    vld_store *s;
    gzFile z;
    vlenum e = vli_raw_new(l->dim, l->k, l->type, &s, why);
    if (e != ERR_OK)
        return e;
    if (skip < 0)
        e = vli_fail(why, ERR_FILEERROR, "NRRD byte skip %ld with gzip data", skip);
    else if ((e = vli_gz_open(data, ftello(data), &z)) == ERR_FILEERROR)
        vli_fail(why, e, "cannot find the NRRD data");
    if (e != ERR_OK) {
        vld_store_release(s);
        return e;
    }
    size_t bytes = s->bytes, done = 0;
    int bad = skip > 0 && gzseek(z, skip, SEEK_CUR) < 0;
    while (!bad && done < bytes) {
        size_t n = bytes - done < NRRD_CHUNK ? bytes - done : NRRD_CHUNK;
        int got = gzread(z, (char *)s->data + done, (unsigned)n);
        bad = got < 0;
        if (got <= 0)
            break;
        done += (size_t)got;
    }
    /* zlib passes data that are not gzip through as they are: refuse them */
    bad = bad || gzdirect(z);
    gzclose(z);
    if (bad || done != bytes) {
        vld_store_release(s);
        return vli_fail(why, ERR_FILEERROR, "NRRD gzip data %s after %zu of %zu bytes",
                        bad ? "corrupt" : "end", done, bytes);
    }
    if ((e = vli_store_native(&s, order, l->planes)) != ERR_OK)
        return e;
    *out = s;
    return ERR_OK;
}
#endif

/* A new Nrrd and NrrdIoState for reading the header at path (its folder
 * set for header-relative data files); 0 when memory runs out. */
static int teem_begin(Nrrd **nrrd, NrrdIoState **nio, const char *path)
{
    *nrrd = nrrdNew();
    *nio = nrrdIoStateNew();
    if (*nrrd && *nio && ((*nio)->path = folder_of(path)))
        return 1;
    if (*nio)
        nrrdIoStateNix(*nio);
    if (*nrrd)
        nrrdNuke(*nrrd);
    return 0;
}

/* Decode the whole of src with teem (any encoding, several data files)
 * into a store laid out as l says. */
static vlenum read_all(vli_file *src, const nrrd_layout *l, vld_store **out, char why[VLI_WHY])
{
    size_t bytes;
    vlenum e = vli_raw_bytes(l->dim, l->k, l->type, &bytes, why);
    Nrrd *nrrd;
    NrrdIoState *nio;
    if (e != ERR_OK)
        return e;
    if (!teem_begin(&nrrd, &nio, src->path))
        return ERR_INSUFFICIENTMEMORY;
    rewind(src->f);
    if (nrrdRead(nrrd, src->f, nio))
        e = teem_fail(why, "bad NRRD data");
    else if (nrrdElementNumber(nrrd) * nrrdElementSize(nrrd) != bytes)
        e = vli_fail(why, ERR_FILEERROR, "NRRD header changed while it was read");
    else if ((e = vld_store_wrap(out, l->dim, l->k, l->type, nrrd->data, bytes)) == ERR_OK) {
        nrrd->data = NULL;              /* the store owns it now */
        e = vli_store_native(out, vli_native_order(), l->planes);
    }
    nrrdIoStateNix(nio);
    nrrdNuke(nrrd);
    return e;
}

static vlenum read_locked(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    Nrrd *nrrd;
    NrrdIoState *nio;
    if (!teem_begin(&nrrd, &nio, src->path))
        return ERR_INSUFFICIENTMEMORY;
    nio->skipData = AIR_TRUE;
    nio->keepNrrdDataFileOpen = AIR_TRUE;
    nrrd_layout l;
    vlenum e;
    rewind(src->f);
    if (nrrdRead(nrrd, src->f, nio))
        e = teem_fail(why, "bad NRRD header");
    else if (nio->format != nrrdFormatNRRD)
        e = vli_fail(why, ERR_FILEERROR, "not a NRRD header");
    else
        e = layout_of(nrrd, &l, why);

    FILE *data = nio->dataFile;         /* the single data file, at its first value */
    nio->dataFile = NULL;
    int detached = nio->dataFNFormat || nio->dataFNArr->len > 0;
    int raw = nio->encoding == nrrdEncodingRaw;
    vlenum order = nio->endian == airEndianBig      ? VL_BIG
                   : nio->endian == airEndianLittle ? VL_LITTLE
                                                    : vli_native_order();
    char encoding[AIR_STRLEN_SMALL];
    snprintf(encoding, sizeof encoding, "%s", nio->encoding->name);
    vld_store *s = NULL;
    if (e == ERR_OK && data == stdin) {
        e = vli_fail(why, ERR_FILEERROR, "NRRD data from standard input");
    } else if (e == ERR_OK && raw && data) {
        off_t at = ftello(data);
        vli_raw r = {data, (uintmax_t)(at < 0 ? 0 : at), {l.dim[0], l.dim[1], l.dim[2]}, l.k,
                     l.type, order, l.planes};
        e = at < 0 ? vli_fail(why, ERR_FILEERROR, "cannot find the NRRD data")
                   : vli_raw_load(&r, &s, why);
#ifdef VLIB_HAVE_ZLIB
    } else if (e == ERR_OK && data && nio->encoding == nrrdEncodingGzip) {
        e = read_gzip(data, nio->dataFSkip ? nio->dataFSkip[0] : nio->byteSkip, &l, order, &s, why);
#endif
    } else if (e == ERR_OK) {
        e = read_all(src, &l, &s, why);
    }
    if (data && data != src->f && data != stdin)
        airFclose(data);
    nrrdIoStateNix(nio);
    nrrdNuke(nrrd);
    if (e != ERR_OK)
        return e;
    snprintf(src->format, sizeof src->format, "NRRD, %.16s%s", encoding,
             detached ? ", detached data" : "");
    return vli_volume(s, l.cell, out, k);
}

/* read_locked's arguments, for vli_c_numbers */
typedef struct nrrd_read {
    vli_file *src;
    vld_dataset **out;
    int *k;
    char *why;
} nrrd_read;

static vlenum read_in_c(void *misc)
{
    nrrd_read *r = misc;
    return read_locked(r->src, r->out, r->k, r->why);
}

/* Headers teem would refuse only after leaking memory (libteem2
 * 1.12.0~20160122, nrrdRead, 8 KB each time; LeakSanitizer): a magic line
 * with more after "NRRD000n" (teem then tries its other formats on the
 * file), and a per-axis field before "dimension:".  Both are malformed
 * (the NRRD format wants the dimension first), so they are refused here,
 * before teem sees them.  Reads the header lines of f, which is left at
 * its start; ERR_OK when teem may have it. */
static vlenum header_precheck(FILE *f, char why[VLI_WHY])
{
    static const char *const per_axis[] = {
        "sizes", "spacings", "thicknesses", "axis mins", "axismins", "axis maxs", "axismaxs",
        "centers", "centerings", "labels", "units", "kinds", "space directions",
    };
    char line[512];
    vlenum e = ERR_OK;
    rewind(f);
    if (!fgets(line, sizeof line, f) || strlen(line) < 9 || memcmp(line, "NRRD000", 7) != 0
        || line[7] < '1' || line[7] > '9' || strcmp(line + 8, line[8] == '\r' ? "\r\n" : "\n") != 0)
        e = vli_fail(why, ERR_FILEERROR, "bad NRRD magic line");
    int rest = 0;                                    /* the line goes on from the last fgets */
    while (e == ERR_OK && fgets(line, sizeof line, f)) {
        size_t n = strcspn(line, "\r\n");
        int cont = rest;
        size_t len = strlen(line);                   /* 0 when the line holds a NUL first */
        rest = len > 0 && line[len - 1] != '\n';
        if (n == 0 && !cont)
            break;                                   /* end of the header */
        if (cont || line[0] == '#' || strstr(line, ":=") || !strchr(line, ':'))
            continue;
        size_t name = (size_t)(strchr(line, ':') - line);
        if (name == 9 && strncasecmp(line, "dimension", 9) == 0)
            break;
        for (size_t i = 0; i < sizeof per_axis / sizeof per_axis[0]; i++)
            if (strlen(per_axis[i]) == name && strncasecmp(line, per_axis[i], name) == 0)
                e = vli_fail(why, ERR_FILEERROR, "NRRD field \"%s\" before \"dimension\"", per_axis[i]);
    }
    rewind(f);
    return e;
}

vlenum vli_nrrd_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    vlenum pre = header_precheck(src->f, why);
    if (pre != ERR_OK)
        return pre;
    /* teem reads spacings with the C library: in the C locale, whatever
     * the program set */
    nrrd_read r = {src, out, k, why};
    pthread_mutex_lock(&teem_lock);
    vlenum e = vli_c_numbers(read_in_c, &r);
    pthread_mutex_unlock(&teem_lock);
    return e;
}

#else

vlenum vli_nrrd_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    (void)src;
    (void)out;
    (void)k;
    return vli_fail(why, ERR_FILEERROR, "a NRRD file (teem, libteem-dev, was left out of this build)");
}

#endif
