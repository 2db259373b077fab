/*
 * pfm.c - Portable Float Map output: high-dynamic-range RGB images as
 * 32-bit floats ("PF", width height, scale -1 for little-endian data),
 * rows stored bottom to top as the format says.
 */
#include <stdio.h>
#include <string.h>

#include "io/io.h"

typedef struct pfm_job { int w, h; const float *rgb; } pfm_job;

static vlenum pfm_body(FILE *f, const void *misc, char why[VLI_WHY])
{
    const pfm_job *j = misc;
    const unsigned one = 1;
    /* the scale's sign gives the byte order: native floats, said so */
    if (fprintf(f, "PF\n%d %d\n%s\n", j->w, j->h, *(const unsigned char *)&one ? "-1.0" : "1.0") < 0)
        return vli_fail(why, ERR_FILEERROR, "write failed");
    for (int y = j->h - 1; y >= 0; y--)
        if (fwrite(j->rgb + (size_t)y * (size_t)j->w * 3, sizeof(float) * 3, (size_t)j->w, f) != (size_t)j->w)
            return vli_fail(why, ERR_FILEERROR, "write failed");
    return ERR_OK;
}

vlenum vli_pfm_write(const char *path, int w, int h, const float *rgb, char why[VLI_WHY])
{
    if (w < 1 || h < 1 || !rgb)
        return vli_fail(why, ERR_FILEERROR, "bad image (%d x %d)", w, h);
    pfm_job j = {w, h, rgb};
    return vli_write_atomic(path, pfm_body, &j, why);
}
