/*
 * load.c - vli_load: which reader a file goes to, decided by its content
 * alone (never by its name), and what the readers share (vli_channels,
 * vli_fail, vli_gz_open).
 *
 * The first VLI_HEAD bytes are tested in this order, strongest evidence
 * first: a VLB header ("VLIB.1", or a '#' comment line, which no other
 * format here starts with); a PNM magic number; "NRRD000n"; a NIfTI-1
 * (sizeof_hdr 348 and magic "n+1"/"ni1" at byte 344) or NIfTI-2 header
 * (540, "n+2"/"ni2" at byte 4), either byte order; a MetaImage
 * "Key = value" line with a MetaImage key; a VolPack .den header
 * (version 1 and a voxel count that matches its dimensions); a POV-Ray
 * .df3 header (three big-endian dimensions whose product times 1, 2 or
 * 4 bytes is the rest of the file); else stb_image, which knows the
 * remaining image formats by their own magic numbers.  A gzip stream
 * (1f 8b) is looked into: the same tests run on its first decompressed
 * bytes, and only NIfTI (.nii.gz) is read compressed, by nifticlib.
 * The reader is handed the bytes it was chosen by (vli_file.head), so a
 * header that fits in them is not read again.
 */
#include <errno.h>
#include <locale.h>
#include <stdarg.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef VLIB_HAVE_ZLIB
#include <zlib.h>
#endif

#include "io/io.h"
#include "util/util.h"

#define VLI_HEAD 1024                   /* bytes a format is recognised by */

vlenum vli_fail(char why[VLI_WHY], vlenum code, const char *fmt, ...)
{
    if (why) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(why, VLI_WHY, fmt, ap);
        va_end(ap);
    }
    return code;
}

vlenum vli_c_numbers(vlenum (*fn)(void *misc), void *misc)
{
    locale_t c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0), old = (locale_t)0;
    if (c)
        old = uselocale(c);
    vlenum e = fn(misc);
    if (c) {
        uselocale(old);
        freelocale(c);
    }
    return e;
}

size_t vli_type_size(vlenum type)
{
    return vld_type_size(type);
}

vlenum vli_channels(vld_store *s, const double range[2], vld_dataset **out, int *k)
{
    vld_dataset *d = vl_calloc((size_t)s->k, sizeof *d);
    if (!d) {
        vld_store_release(s);
        return ERR_INSUFFICIENTMEMORY;
    }
    for (int c = 0; c < s->k; c++) {
        if (range) {
            d[c].store = s;
            d[c].channel = c;
            d[c].cell[0] = d[c].cell[1] = d[c].cell[2] = 1;
            d[c].min = range[0];
            d[c].max = range[1];
            d[c].nmin = 0;
            d[c].nmax = 1;
        } else {
            vld_dataset_init(&d[c], s, c);
        }
    }
    s->refs = s->k;
    *out = d;
    *k = s->k;
    return ERR_OK;
}

typedef vlenum (*reader)(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY]);

/* The reader for a gzip stream that does not hold NIfTI. */
static vlenum gzip_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    (void)src;
    (void)out;
    (void)k;
#ifdef VLIB_HAVE_ZLIB
    return vli_fail(why, ERR_FILEERROR, "gzip-compressed, but not NIfTI (only .nii.gz is read "
                                        "compressed; decompress the file first)");
#else
    return vli_fail(why, ERR_FILEERROR, "gzip-compressed (zlib was left out of this build)");
#endif
}

#ifdef VLIB_HAVE_ZLIB
vlenum vli_gz_open(FILE *f, off_t at, gzFile *z)
{
    /* the duplicate shares f's offset: from `at`, whatever f buffered */
    int fd = at < 0 ? -1 : dup(fileno(f));
    if (fd < 0 || lseek(fd, at, SEEK_SET) != at) {
        if (fd >= 0)
            close(fd);
        return ERR_FILEERROR;
    }
    if (!(*z = gzdopen(fd, "rb"))) {
        close(fd);
        return ERR_INSUFFICIENTMEMORY;
    }
    return ERR_OK;
}
#endif

/* The first decompressed bytes of the gzip stream f into b (at most n);
 * their count, 0 when nothing could be decompressed.  f is left at its
 * start. */
static size_t gzip_head(FILE *f, unsigned char *b, size_t n)
{
    size_t got = 0;
#ifdef VLIB_HAVE_ZLIB
    gzFile z;
    if (vli_gz_open(f, 0, &z) == ERR_OK) {
        int r = gzread(z, b, (unsigned)n);
        got = r > 0 ? (size_t)r : 0;
        gzclose(z);
    }
#else
    (void)b;
    (void)n;
#endif
    rewind(f);
    return got;
}

/* The reader for src, by the bytes it begins with. */
static reader reader_of(const vli_file *src)
{
    const unsigned char *b = src->head;
    size_t n = src->n_head;
    if (src->gzip)
        return vli_nifti_sniff(b, n) ? vli_nifti_read : gzip_read;
    /* a VLB header may open with comment lines; no other format starts with '#' */
    if ((n >= 6 && memcmp(b, "VLIB.1", 6) == 0) || (n >= 1 && b[0] == '#'))
        return vli_vlb_read;
    /* every "P1".."P6" file goes to vlib's PNM reader, which refuses a bad
     * header: stb's (2.27) overflows an int on a long number */
    if (n >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6')
        return vli_pnm_read;
    if (n >= 8 && memcmp(b, "NRRD000", 7) == 0 && b[7] >= '1' && b[7] <= '9')
        return vli_nrrd_read;
    if (vli_nifti_sniff(b, n))
        return vli_nifti_read;
    if (vli_meta_sniff(b, n))
        return vli_meta_read;
    if (vli_den_sniff(b, n))
        return vli_den_read;
    if (vli_df3_sniff(b, n, src->size))
        return vli_df3_read;
    return vli_stb_read;
}

vlenum vli_load_named(const char *path, vld_dataset **out, int *k, char format[VLI_FORMAT],
                      char why[VLI_WHY])
{
    char reason[VLI_WHY] = "";
    if (format)
        format[0] = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return vli_fail(why, ERR_FILEERROR, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return vli_fail(why, ERR_FILEERROR, "%s: not a regular file", path);
    }
    unsigned char head[VLI_HEAD];
    size_t n = fread(head, 1, sizeof head, f);
    rewind(f);
    int gzip = n >= 2 && head[0] == 0x1f && head[1] == 0x8b;
    if (gzip)
        n = gzip_head(f, head, sizeof head);
    vli_file src = {f, path, (uintmax_t)st.st_size, gzip, head, n, ""};
    vlenum e = reader_of(&src)(&src, out, k, reason);
    fclose(f);
    if (e != ERR_OK)
        return vli_fail(why, e, "%s: %s", path, reason[0] ? reason : "out of memory");
    if (format)
        snprintf(format, VLI_FORMAT, "%s", src.format);
    return e;
}

vlenum vli_load(const char *path, vld_dataset **out, int *k, char why[VLI_WHY])
{
    return vli_load_named(path, out, k, NULL, why);
}
