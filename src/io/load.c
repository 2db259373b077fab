/*
 * load.c - vli_load: which reader a file goes to, decided by its first
 * bytes (a VLB header, a PNM magic number, else whatever stb_image
 * recognises), and what the readers share (vli_channels, vli_fail).
 */
#include <errno.h>
#include <stdarg.h>
#include <string.h>
#include <sys/stat.h>

#include "io/io.h"
#include "util/util.h"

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

typedef vlenum (*reader)(FILE *f, vld_dataset **out, int *k, char why[VLI_WHY]);

/* The reader for a file that begins with the n bytes b. */
static reader reader_of(const unsigned char *b, size_t n)
{
    /* a VLB header may open with comment lines; no image format starts with '#' */
    if ((n >= 6 && memcmp(b, "VLIB.1", 6) == 0) || (n >= 1 && b[0] == '#'))
        return vli_vlb_read;
    if (n >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && b[2] && strchr(" \t\r\n#", b[2]))
        return vli_pnm_read;
    return vli_stb_read;
}

vlenum vli_load(const char *path, vld_dataset **out, int *k, char why[VLI_WHY])
{
    char reason[VLI_WHY] = "";
    FILE *f = fopen(path, "rb");
    if (!f)
        return vli_fail(why, ERR_FILEERROR, "cannot open %s: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return vli_fail(why, ERR_FILEERROR, "%s is not a regular file", path);
    }
    unsigned char head[8];
    size_t n = fread(head, 1, sizeof head, f);
    rewind(f);
    vlenum e = reader_of(head, n)(f, out, k, reason);
    fclose(f);
    if (e != ERR_OK)
        vli_fail(why, e, "%s: %s", path, reason[0] ? reason : "out of memory");
    return e;
}
