/*
 * vlb.c - the VLB volume format (API.md "VLB file format"): reader and
 * writer.
 *
 * Reading.  The data is the last X*Y*Z*k*size bytes of the file, so the
 * header is everything before them: once the mandatory entries up to the
 * type are read, the size of the data fixes where the header ends
 * (`limit`), and the byte order and optional entries are read up to
 * exactly there.  Every header line must end (with '\n') before the data;
 * a line that runs into it, a header that ends before the byte order, a
 * file shorter than its data or dimensions whose product overflows size_t
 * are ERR_FILEERROR.  Lines that are blank or start with '#' (after
 * blanks) are skipped anywhere, before the magic line too.  Keywords are
 * matched without regard to case.
 *
 * Optional entries are told apart by their number of values, so a header
 * may leave out the cell size and still give a range: a 3-value line
 * first is the cell size, the next 2-value line min max, the one after
 * it nmin nmax; anything else is malformed.  Absent entries: cells
 * (1,1,1); min max of each channel's own data; nmin nmax 0 1.  The writer
 * always emits cells when it emits a range, so its files are also
 * strictly positional.
 *
 * The data is loaded by vli_raw_load (raw.c): large files in native byte
 * order whose data is aligned for its type are mapped instead of copied;
 * others are read and, in the other byte order, swapped in place.
 *
 * Numbers in a header are read and written in the C locale (on this
 * thread only, vli_c_numbers), so a program that set LC_NUMERIC to a
 * decimal comma still writes "0.5" and reads what others wrote.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "io/io.h"
#include "util/util.h"

#define VLB_MAGIC "VLIB.1"
#define VLB_LINE 256                 /* longest entry line (comments: any) */
#define VLB_CHUNK ((size_t)1 << 16)   /* bytes swapped at a time when writing */

static const struct { const char *name; vlenum type; } type_names[] = {
    {"uint8", VL_UINT8}, {"int8", VL_INT8}, {"uint16", VL_UINT16}, {"int16", VL_INT16},
    {"uint32", VL_UINT32}, {"int32", VL_INT32}, {"float", VL_FLOAT}, {"double", VL_DOUBLE},
};

/* ---- reading ------------------------------------------------------------ */

typedef struct hdr_reader {
    FILE *f;
    uintmax_t pos;                   /* bytes consumed */
    uintmax_t limit;                 /* where the header must end */
    char line[VLB_LINE];             /* the entry just read, trimmed */
} hdr_reader;

/* The next entry line into r->line: 1 read, 0 the header ends at r->pos,
 * -1 malformed (a line too long or running past the limit). */
static int next_entry(hdr_reader *r)
{
    for (;;) {
        if (r->pos >= r->limit)
            return 0;
        size_t len = 0;
        int comment = 0, c;
        for (;;) {
            if (r->pos >= r->limit || (c = getc(r->f)) == EOF || c == 0)
                return -1;
            r->pos++;
            if (c == '\n')
                break;
            if (len == 0 && (c == ' ' || c == '\t' || c == '\r'))
                continue;
            if (len == 0 && c == '#')
                comment = 1;
            if (comment)
                continue;
            if (len + 1 >= sizeof r->line)
                return -1;
            r->line[len++] = (char)c;
        }
        while (len > 0 && strchr(" \t\r", r->line[len - 1]))
            len--;
        r->line[len] = 0;
        if (len > 0)
            return 1;
    }
}

/* Exactly n positive ints in s. */
static int parse_counts(const char *s, int *v, int n)
{
    for (int i = 0; i < n; i++) {
        char *end;
        errno = 0;
        long x = strtol(s, &end, 10);
        if (end == s || errno || x < 1 || x > INT_MAX || (*end && !strchr(" \t", *end)))
            return 0;
        v[i] = (int)x;
        s = end;
    }
    return *s == 0;                  /* lines are trimmed */
}

/* Up to 3 finite reals of s into v; their count, or -1 when s holds
 * anything else. */
static int parse_reals(const char *s, double v[3])
{
    int n = 0;
    for (;;) {
        s += strspn(s, " \t");
        if (!*s)
            return n;
        char *end;
        double x = strtod(s, &end);
        if (end == s || n == 3 || !isfinite(x) || (*end && !strchr(" \t", *end)))
            return -1;
        v[n++] = x;
        s = end;
    }
}

const char *vli_type_name(vlenum type)
{
    for (size_t i = 0; i < sizeof type_names / sizeof type_names[0]; i++)
        if (type_names[i].type == type)
            return type_names[i].name;
    return NULL;
}

static vlenum type_of(const char *name)
{
    for (size_t i = 0; i < sizeof type_names / sizeof type_names[0]; i++)
        if (strcasecmp(name, type_names[i].name) == 0)
            return type_names[i].type;
    return 0;
}

/* The parsed header. */
typedef struct vlb_header {
    int dim[3], k;
    vlenum type, order;
    size_t bytes;                    /* of the data */
    double cell[3], range[2], nrange[2];
    int has_range;
} vlb_header;

static vlenum read_header(hdr_reader *r, vlb_header *h, char why[VLI_WHY])
{
    int e;
    if (next_entry(r) != 1 || strcmp(r->line, VLB_MAGIC) != 0)
        return vli_fail(why, ERR_FILEERROR, "not a VLB file (no " VLB_MAGIC " line)");
    if (next_entry(r) != 1 || !parse_counts(r->line, h->dim, 3))
        return vli_fail(why, ERR_FILEERROR, "bad dimensions line (three positive integers)");
    if (next_entry(r) != 1 || !parse_counts(r->line, &h->k, 1))
        return vli_fail(why, ERR_FILEERROR, "bad elements-per-voxel line (a positive integer)");
    if (next_entry(r) != 1 || !(h->type = type_of(r->line)))
        return vli_fail(why, ERR_FILEERROR, "bad voxel type '%s'", r->line);
    size_t n;
    if ((e = vli_raw_bytes(h->dim, h->k, h->type, &n, why)) != ERR_OK)
        return e;
    if (n > r->limit || r->limit - n < r->pos)
        return vli_fail(why, ERR_FILEERROR, "file too short for its %zu bytes of data", n);
    h->bytes = n;
    r->limit -= n;
    if ((e = next_entry(r)) != 1)
        return vli_fail(why, ERR_FILEERROR, e ? "header runs into the data"
                                              : "no byte order before the data");
    if (strcasecmp(r->line, "big") == 0)
        h->order = VL_BIG;
    else if (strcasecmp(r->line, "little") == 0)
        h->order = VL_LITTLE;
    else
        return vli_fail(why, ERR_FILEERROR, "bad byte order '%s' (big or little)", r->line);

    h->cell[0] = h->cell[1] = h->cell[2] = 1;
    h->nrange[0] = 0;
    h->nrange[1] = 1;
    h->has_range = 0;
    int next = 0;                    /* 0 cells or range, 1 range, 2 nrange, 3 none */
    while ((e = next_entry(r)) == 1) {
        double v[3];
        int m = parse_reals(r->line, v);
        if (m == 3 && next == 0) {
            if (!(v[0] > 0 && v[1] > 0 && v[2] > 0))
                return vli_fail(why, ERR_FILEERROR, "cell sizes must be positive");
            memcpy(h->cell, v, sizeof h->cell);
            next = 1;
        } else if (m == 2 && next <= 1) {
            if (v[0] > v[1])
                return vli_fail(why, ERR_FILEERROR, "min %g > max %g", v[0], v[1]);
            h->range[0] = v[0];
            h->range[1] = v[1];
            h->has_range = 1;
            next = 2;
        } else if (m == 2 && next == 2) {
            h->nrange[0] = v[0];
            h->nrange[1] = v[1];
            next = 3;
        } else {
            return vli_fail(why, ERR_FILEERROR, "unexpected header line '%s'", r->line);
        }
    }
    if (e < 0)
        return vli_fail(why, ERR_FILEERROR, "header runs into the data");
    return ERR_OK;
}

/* read_header's arguments, for vli_c_numbers */
typedef struct vlb_parse {
    hdr_reader *r;
    vlb_header *h;
    char *why;
} vlb_parse;

static vlenum read_in_c(void *misc)
{
    vlb_parse *p = misc;
    return read_header(p->r, p->h, p->why);
}

vlenum vli_vlb_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    hdr_reader r = {src->f, 0, src->size, ""};
    vlb_header h;
    vlb_parse args = {&r, &h, why};
    vlenum e = vli_c_numbers(read_in_c, &args);
    if (e != ERR_OK)
        return e;

    vld_store *s;
    vli_raw raw = {src->f, r.limit, {h.dim[0], h.dim[1], h.dim[2]}, h.k, h.type, h.order, 1};
    if ((e = vli_raw_load(&raw, &s, why)) != ERR_OK)
        return e;
    vli_clear_nans(s);

    vld_dataset *d;
    int n;
    if ((e = vli_channels(s, h.has_range ? h.range : NULL, &d, &n)) != ERR_OK)
        return e;
    for (int c = 0; c < n; c++) {
        memcpy(d[c].cell, h.cell, sizeof d[c].cell);
        d[c].nmin = h.nrange[0];
        d[c].nmax = h.nrange[1];
    }
    snprintf(src->format, sizeof src->format, "VLB");
    *out = d;
    *k = n;
    return ERR_OK;
}

/* ---- writing ------------------------------------------------------------ */

typedef struct vlb_job {
    const vli_vlb *h;
    const void *data;
    size_t bytes;
} vlb_job;

/* put_header's arguments, for vli_c_numbers */
typedef struct vlb_print {
    FILE *f;
    const vli_vlb *h;
} vlb_print;

/* Print the header; ERR_OK (a failed write is found when vli_write_atomic
 * flushes the file). */
static vlenum put_header(void *misc)
{
    FILE *f = ((vlb_print *)misc)->f;
    const vli_vlb *h = ((vlb_print *)misc)->h;
    fprintf(f, VLB_MAGIC "\n%d %d %d\n%d\n%s\n%s\n", h->dim[0], h->dim[1], h->dim[2], h->k,
            vli_type_name(h->type), h->endian == VL_BIG ? "big" : "little");
    if (h->has_cell || h->has_range) {
        const double one[3] = {1, 1, 1};
        const double *c = h->has_cell ? h->cell : one;
        fprintf(f, "%.17g %.17g %.17g\n", c[0], c[1], c[2]);
    }
    if (h->has_range)
        fprintf(f, "%.17g %.17g\n%.17g %.17g\n", h->min, h->max, h->nmin, h->nmax);
    return ERR_OK;
}

static vlenum vlb_body(FILE *f, const void *misc, char why[VLI_WHY])
{
    const vlb_job *job = misc;
    const vli_vlb *h = job->h;
    vlb_print args = {f, h};
    vli_c_numbers(put_header, &args);   /* ERR_OK */

    size_t size = vld_type_size(h->type);
    if (h->endian == vli_native_order() || size == 1) {
        if (fwrite(job->data, 1, job->bytes, f) != job->bytes)
            return vli_fail(why, ERR_FILEERROR, "write failed: %s", strerror(errno));
        return ERR_OK;
    }
    unsigned char *buf = vl_malloc(VLB_CHUNK);
    if (!buf)
        return ERR_INSUFFICIENTMEMORY;
    const unsigned char *src = job->data;
    for (size_t done = 0; done < job->bytes;) {
        size_t n = job->bytes - done < VLB_CHUNK ? job->bytes - done : VLB_CHUNK;
        memcpy(buf, src + done, n);
        vli_swap(buf, n / size, size);
        if (fwrite(buf, 1, n, f) != n) {
            vl_free(buf);
            return vli_fail(why, ERR_FILEERROR, "write failed: %s", strerror(errno));
        }
        done += n;
    }
    vl_free(buf);
    return ERR_OK;
}

vlenum vli_vlb_write(const char *path, const vli_vlb *h, const void *data, char why[VLI_WHY])
{
    size_t n;
    if (!vld_type_size(h->type) || !data || (h->endian != VL_BIG && h->endian != VL_LITTLE))
        return vli_fail(why, ERR_FILEERROR, "bad VLB description (type, byte order or data)");
    vlenum e = vli_raw_bytes(h->dim, h->k, h->type, &n, why);
    if (e != ERR_OK)
        return e;
    if (h->has_cell && !(h->cell[0] > 0 && h->cell[1] > 0 && h->cell[2] > 0 && isfinite(h->cell[0])
                         && isfinite(h->cell[1]) && isfinite(h->cell[2])))
        return vli_fail(why, ERR_FILEERROR, "bad VLB cell sizes");
    if (h->has_range && !(isfinite(h->min) && isfinite(h->max) && h->min <= h->max
                          && isfinite(h->nmin) && isfinite(h->nmax)))
        return vli_fail(why, ERR_FILEERROR, "bad VLB range");
    vlb_job job = {h, data, n};
    return vli_write_atomic(path, vlb_body, &job, why);
}
