/*
 * meta.c - MetaImage volumes (ITK's MetaIO format): .mha with the data in
 * the same file, .mhd with a detached data file.
 *
 * The header is text, one "Key = value" per line; the keys below are
 * read, any other (TransformMatrix, Offset, AnatomicalOrientation, ...)
 * is skipped.  ElementDataFile is the last key: LOCAL puts the data
 * right after its line, any other value names the data file (relative to
 * the header's folder).  Keys are matched without regard to case.
 *
 *   ObjectType                 Image (when given)
 *   NDims                      1, 2 or 3
 *   DimSize                    NDims positive integers
 *   ElementSpacing             NDims positive reals: the cell sizes
 *                              (ElementSize when there is no spacing;
 *                              else 1)
 *   ElementType                MET_UCHAR MET_CHAR MET_USHORT MET_SHORT
 *                              MET_UINT MET_INT MET_FLOAT MET_DOUBLE
 *                              (also their _ARRAY forms)
 *   ElementNumberOfChannels    components per voxel, interleaved (1)
 *   BinaryDataByteOrderMSB,
 *   ElementByteOrderMSB        True: big-endian data (False)
 *   BinaryData                 True (False, ASCII data, is not read)
 *   CompressedData             True: zlib (or gzip) stream (False)
 *   CompressedDataSize         bytes of that stream (else: to the end)
 *   HeaderSize                 bytes to skip in a detached data file;
 *                              -1: the data are its last bytes
 *
 * Uncompressed data go through vli_raw_load, so a large native payload
 * is mapped.  Rejected: NDims above 3, 64-bit and MET_LONG types, ASCII
 * data, slice lists (ElementDataFile LIST or a %d pattern), a header
 * line longer than META_LINE, and data that do not hold exactly the
 * voxels the header describes (compressed streams included).
 */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

#include "io/io.h"
#include "util/util.h"

#define META_LINE 1024                  /* longest header line */
#define META_CHUNK ((size_t)1 << 16)    /* compressed bytes inflated at a time */

/* The keys read, in the order of their values in meta_header.val. */
enum {
    K_OBJECTTYPE, K_NDIMS, K_DIMSIZE, K_SPACING, K_SIZE, K_TYPE, K_CHANNELS, K_BINARY,
    K_MSB, K_ELEMENT_MSB, K_COMPRESSED, K_COMPRESSED_SIZE, K_HEADERSIZE, K_DATAFILE, K_COUNT
};
static const char *const keys[K_COUNT] = {
    "ObjectType", "NDims", "DimSize", "ElementSpacing", "ElementSize", "ElementType",
    "ElementNumberOfChannels", "BinaryData", "BinaryDataByteOrderMSB", "ElementByteOrderMSB",
    "CompressedData", "CompressedDataSize", "HeaderSize", "ElementDataFile",
};

/* Other MetaIO keys: a file may begin with any of them. */
static const char *const other_keys[] = {
    "Comment", "ObjectSubType", "TransformType", "Name", "ID", "ParentID", "Color",
    "Position", "Offset", "Origin", "Orientation", "Rotation", "TransformMatrix",
    "CenterOfRotation", "AnatomicalOrientation", "HeaderSizePerSlice", "Modality",
    "SequenceID", "ElementMin", "ElementMax",
};

static int key_of(const char *name, size_t len)
{
    for (int i = 0; i < K_COUNT; i++)
        if (strlen(keys[i]) == len && strncasecmp(name, keys[i], len) == 0)
            return i;
    return -1;
}

int vli_meta_sniff(const unsigned char *b, size_t n)
{
    size_t i = 0, start;
    while (i < n && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n'))
        i++;
    start = i;
    while (i < n && (isalnum(b[i]) || b[i] == '_'))
        i++;
    size_t len = i - start;
    while (i < n && (b[i] == ' ' || b[i] == '\t'))
        i++;
    if (len == 0 || i >= n || b[i] != '=')
        return 0;
    const char *name = (const char *)b + start;
    if (key_of(name, len) >= 0)
        return 1;
    for (size_t j = 0; j < sizeof other_keys / sizeof other_keys[0]; j++)
        if (strlen(other_keys[j]) == len && strncasecmp(name, other_keys[j], len) == 0)
            return 1;
    return 0;
}

/* The parsed header. */
typedef struct meta_header {
    char val[K_COUNT][META_LINE];       /* "" when a key is not given */
    uintmax_t data_at;                  /* end of the header in its file */
    int dim[3], k, local, compressed;
    vlenum type, order;
    double cell[3];
    long long header_size, compressed_size;
} meta_header;

/* Read "Key = value" lines up to and including ElementDataFile. */
static vlenum read_lines(FILE *f, meta_header *h, char why[VLI_WHY])
{
    char line[META_LINE + 2];
    uintmax_t pos = 0;
    for (int n = 1;; n++) {
        size_t len = 0;
        int c;
        while ((c = getc(f)) != EOF && c != '\n') {
            if (c == 0 || len >= META_LINE)
                return vli_fail(why, ERR_FILEERROR, "MetaImage header line %d too long or binary", n);
            line[len++] = (char)c;
        }
        pos += len + (c == '\n');
        if (c == EOF && len == 0)
            return vli_fail(why, ERR_FILEERROR, "MetaImage header without ElementDataFile");
        while (len > 0 && isspace((unsigned char)line[len - 1]))
            len--;
        line[len] = 0;
        char *p = line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            continue;
        char *eq = strchr(p, '=');
        if (!eq)
            return vli_fail(why, ERR_FILEERROR, "MetaImage header line %d is not 'Key = value'", n);
        char *end = eq;
        while (end > p && isspace((unsigned char)end[-1]))
            end--;
        char *v = eq + 1;
        while (isspace((unsigned char)*v))
            v++;
        int key = key_of(p, (size_t)(end - p));
        if (key >= 0)
            snprintf(h->val[key], META_LINE, "%s", v);
        if (key == K_DATAFILE) {
            h->data_at = pos;
            return ERR_OK;
        }
        if (c == EOF)
            return vli_fail(why, ERR_FILEERROR, "MetaImage header without ElementDataFile");
    }
}

/* Exactly n integers of s into v (each within lo..INT_MAX). */
static int parse_ints(const char *s, int *v, int n, long lo)
{
    for (int i = 0; i < n; i++) {
        char *end;
        errno = 0;
        long x = strtol(s, &end, 10);
        if (end == s || errno || x < lo || x > INT_MAX)
            return 0;
        v[i] = (int)x;
        s = end;
    }
    while (isspace((unsigned char)*s))
        s++;
    return *s == 0;
}

/* Exactly n positive finite reals of s into v. */
static int parse_cells(const char *s, double *v, int n)
{
    for (int i = 0; i < n; i++) {
        char *end;
        double x = strtod(s, &end);
        if (end == s || !isfinite(x) || !(x > 0))
            return 0;
        v[i] = x;
        s = end;
    }
    while (isspace((unsigned char)*s))
        s++;
    return *s == 0;
}

/* A True/False value into *b (def when the key is absent); 0 if it is
 * neither. */
static int parse_bool(const char *s, int def, int *b)
{
    if (!*s)
        *b = def;
    else if (strcasecmp(s, "true") == 0 || strcmp(s, "1") == 0)
        *b = 1;
    else if (strcasecmp(s, "false") == 0 || strcmp(s, "0") == 0)
        *b = 0;
    else
        return 0;
    return 1;
}

/* parse_header's arguments, for vli_c_numbers */
typedef struct meta_parse {
    meta_header *h;
    char *why;
} meta_parse;

static vlenum parse_header(void *misc)
{
    meta_header *h = ((meta_parse *)misc)->h;
    char *why = ((meta_parse *)misc)->why;
    static const struct { const char *name; vlenum type; } types[] = {
        {"MET_UCHAR", VL_UINT8}, {"MET_CHAR", VL_INT8}, {"MET_USHORT", VL_UINT16},
        {"MET_SHORT", VL_INT16}, {"MET_UINT", VL_UINT32}, {"MET_INT", VL_INT32},
        {"MET_FLOAT", VL_FLOAT}, {"MET_DOUBLE", VL_DOUBLE},
    };
    const char (*v)[META_LINE] = h->val;
    if (v[K_OBJECTTYPE][0] && strcasecmp(v[K_OBJECTTYPE], "Image") != 0)
        return vli_fail(why, ERR_FILEERROR, "MetaImage ObjectType %s (only Image is read)",
                        v[K_OBJECTTYPE]);
    int nd;
    if (!parse_ints(v[K_NDIMS], &nd, 1, 1))
        return vli_fail(why, ERR_FILEERROR, "MetaImage NDims missing or bad");
    if (nd > 3)
        return vli_fail(why, ERR_FILEERROR, "MetaImage NDims %d (1 to 3 are read)", nd);
    h->dim[0] = h->dim[1] = h->dim[2] = 1;
    h->cell[0] = h->cell[1] = h->cell[2] = 1;
    if (!parse_ints(v[K_DIMSIZE], h->dim, nd, 1))
        return vli_fail(why, ERR_FILEERROR, "MetaImage DimSize needs %d positive integers", nd);
    const char *cells = v[K_SPACING][0] ? v[K_SPACING] : v[K_SIZE];
    if (cells[0] && !parse_cells(cells, h->cell, nd))
        return vli_fail(why, ERR_FILEERROR, "MetaImage ElementSpacing needs %d positive numbers",
                        nd);
    char name[META_LINE];
    snprintf(name, sizeof name, "%s", v[K_TYPE]);
    size_t len = strlen(name);
    if (len > 6 && strcasecmp(name + len - 6, "_ARRAY") == 0)
        name[len - 6] = 0;
    h->type = 0;
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcasecmp(name, types[i].name) == 0)
            h->type = types[i].type;
    if (!h->type)
        return vli_fail(why, ERR_FILEERROR, "MetaImage ElementType '%s' is not read", v[K_TYPE]);
    h->k = 1;
    if (v[K_CHANNELS][0] && !parse_ints(v[K_CHANNELS], &h->k, 1, 1))
        return vli_fail(why, ERR_FILEERROR, "MetaImage ElementNumberOfChannels is bad");
    int binary, msb;
    if (!parse_bool(v[K_BINARY], 1, &binary))
        return vli_fail(why, ERR_FILEERROR, "MetaImage BinaryData is not True or False");
    if (!binary)
        return vli_fail(why, ERR_FILEERROR, "MetaImage ASCII data (BinaryData = False) is not read");
    if (!parse_bool(v[K_MSB][0] ? v[K_MSB] : v[K_ELEMENT_MSB], 0, &msb))
        return vli_fail(why, ERR_FILEERROR, "MetaImage byte order is not True or False");
    h->order = msb ? VL_BIG : VL_LITTLE;
    if (!parse_bool(v[K_COMPRESSED], 0, &h->compressed))
        return vli_fail(why, ERR_FILEERROR, "MetaImage CompressedData is not True or False");
    int n;
    h->compressed_size = -1;
    if (v[K_COMPRESSED_SIZE][0]) {
        char *end;
        errno = 0;
        h->compressed_size = strtoll(v[K_COMPRESSED_SIZE], &end, 10);
        if (end == v[K_COMPRESSED_SIZE] || *end || errno || h->compressed_size < 1)
            return vli_fail(why, ERR_FILEERROR, "MetaImage CompressedDataSize is bad");
    }
    h->header_size = 0;
    if (v[K_HEADERSIZE][0]) {
        if (!parse_ints(v[K_HEADERSIZE], &n, 1, -1))
            return vli_fail(why, ERR_FILEERROR, "MetaImage HeaderSize is bad");
        h->header_size = n;
    }
    const char *file = v[K_DATAFILE];
    h->local = strcasecmp(file, "LOCAL") == 0;
    if (!file[0] || strcasecmp(file, "LIST") == 0 || strchr(file, '%'))
        return vli_fail(why, ERR_FILEERROR, "MetaImage ElementDataFile '%s' (LOCAL or one file)",
                        file);
    if (h->compressed && h->header_size < 0)
        return vli_fail(why, ERR_FILEERROR, "MetaImage HeaderSize -1 with compressed data");
    return ERR_OK;
}

/* Inflate the stream at f's position (at most `limit` bytes of it, -1:
 * to the end) into the store s, which it must fill exactly. */
static vlenum inflate_into(FILE *f, long long limit, vld_store *s, char why[VLI_WHY])
{
#ifdef VLIB_HAVE_ZLIB
    unsigned char *in = vl_malloc(META_CHUNK);
    z_stream z;
    memset(&z, 0, sizeof z);
    if (!in || inflateInit2(&z, 15 + 32) != Z_OK) { /* +32: a zlib or a gzip header */
        vl_free(in);
        return ERR_INSUFFICIENTMEMORY;
    }
    size_t done = 0;
    int r = Z_OK, too_much = 0;
    while (r != Z_STREAM_END) {
        if (z.avail_in == 0) {
            size_t want = limit >= 0 && (unsigned long long)limit < META_CHUNK ? (size_t)limit
                                                                              : META_CHUNK;
            size_t got = want ? fread(in, 1, want, f) : 0;
            if (got == 0)
                break;
            if (limit >= 0)
                limit -= (long long)got;
            z.next_in = in;
            z.avail_in = (unsigned)got;
        }
        /* once the store is full, inflate into a scratch buffer: any
         * output there is more data than the header describes */
        unsigned char scratch[64];
        size_t room = s->bytes - done;
        z.next_out = room ? (unsigned char *)s->data + done : scratch;
        z.avail_out = room ? (room > UINT_MAX ? UINT_MAX : (unsigned)room) : sizeof scratch;
        unsigned before = z.avail_out;
        r = inflate(&z, Z_NO_FLUSH);
        if (!room && z.avail_out != before) {
            too_much = 1;
            break;
        }
        done += before - z.avail_out;
        if (r != Z_OK && r != Z_STREAM_END && r != Z_BUF_ERROR)
            break;
    }
    inflateEnd(&z);
    vl_free(in);
    if (r == Z_MEM_ERROR)
        return ERR_INSUFFICIENTMEMORY;
    if (too_much)
        return vli_fail(why, ERR_FILEERROR, "MetaImage compressed data hold more than %zu bytes",
                        s->bytes);
    if (r != Z_STREAM_END || done != s->bytes)
        return vli_fail(why, ERR_FILEERROR, "MetaImage compressed data %s after %zu of %zu bytes",
                        r == Z_DATA_ERROR ? "corrupt" : "end", done, s->bytes);
    return ERR_OK;
#else
    (void)f;
    (void)limit;
    (void)s;
    return vli_fail(why, ERR_FILEERROR, "compressed MetaImage (zlib was left out of this build)");
#endif
}

/* The data of h, in f from `offset` on, as a store. */
static vlenum load_data(const meta_header *h, FILE *f, uintmax_t offset, vld_store **out,
                        char why[VLI_WHY])
{
    if (!h->compressed) {
        vli_raw r = {f, offset, {h->dim[0], h->dim[1], h->dim[2]}, h->k, h->type, h->order, 1};
        return vli_raw_load(&r, out, why);
    }
    vlenum e = vli_raw_new(h->dim, h->k, h->type, out, why);
    if (e != ERR_OK)
        return e;
    if (offset > (uintmax_t)INTMAX_MAX || fseeko(f, (off_t)offset, SEEK_SET) != 0)
        e = vli_fail(why, ERR_FILEERROR, "no MetaImage data at byte %ju", offset);
    else
        e = inflate_into(f, h->compressed_size, *out, why);
    if (e == ERR_OK)
        e = vli_store_native(out, h->order, 1);
    else
        vld_store_release(*out);
    return e;
}

vlenum vli_meta_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    meta_header *h = vl_calloc(1, sizeof *h);
    if (!h)
        return ERR_INSUFFICIENTMEMORY;
    vlenum e = read_lines(src->f, h, why);
    meta_parse parse = {h, why};
    if (e == ERR_OK)
        e = vli_c_numbers(parse_header, &parse);
    vld_store *s = NULL;
    if (e == ERR_OK && h->local) {
        e = load_data(h, src->f, h->data_at, &s, why);
    } else if (e == ERR_OK) {
        char *name = vli_beside(src->path, h->val[K_DATAFILE]);
        FILE *f = name ? fopen(name, "rb") : NULL;
        if (!name)
            e = ERR_INSUFFICIENTMEMORY;
        else if (!f)
            e = vli_fail(why, ERR_FILEERROR, "cannot open the data file %s: %s", name,
                         strerror(errno));
        else {
            uintmax_t offset = (uintmax_t)h->header_size;
            if (h->header_size < 0) {
                /* the data are the last bytes of the file */
                size_t bytes;
                off_t end = fseeko(f, 0, SEEK_END) == 0 ? ftello(f) : -1;
                e = vli_raw_bytes(h->dim, h->k, h->type, &bytes, why);
                if (e == ERR_OK && (end < 0 || (uintmax_t)end < bytes))
                    e = vli_fail(why, ERR_FILEERROR, "data file %s shorter than its data", name);
                offset = e == ERR_OK ? (uintmax_t)end - bytes : 0;
            }
            if (e == ERR_OK)
                e = load_data(h, f, offset, &s, why);
            fclose(f);
        }
        vl_free(name);
    }
    int local = h->local, compressed = h->compressed;
    double cell[3] = {h->cell[0], h->cell[1], h->cell[2]};
    vl_free(h);
    if (e != ERR_OK)
        return e;
    snprintf(src->format, sizeof src->format, "MetaImage%s%s", local ? "" : ", detached data",
             compressed ? ", compressed" : "");
    return vli_volume(s, cell, out, k);
}
