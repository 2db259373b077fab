/*
 * df3.c - POV-Ray density files (.df3): a 6-byte header of three
 * big-endian 16-bit dimensions X, Y, Z, then X*Y*Z unsigned big-endian
 * voxels, x fastest.  The voxel size is not written: it is the rest of
 * the file divided by the voxel count, 1, 2 or 4 bytes (uint8, uint16,
 * uint32).  So a file is .df3 only when its size says so; one that was
 * cut short is not recognised as .df3 at all.
 *
 * POV-Ray reads a voxel v as v / (2^bits - 1), so the value range is the
 * type's whole range (0 .. 255, 65535 or 4294967295), as for an image;
 * the file has no cell size, (1,1,1).  8-bit data (and on big-endian
 * machines all data) is mapped when large (vli_raw_load).
 */
#include <stdint.h>
#include <string.h>

#include "io/io.h"

#define DF3_HEADER 6

/* The voxel size in bytes of a df3 file of `size` bytes beginning with b
 * (dimensions into dim); 0 when it is not one. */
static int df3_depth(const unsigned char *b, size_t n, uintmax_t size, int dim[3])
{
    if (n < DF3_HEADER || size < DF3_HEADER)
        return 0;
    uintmax_t count = 1;
    for (int a = 0; a < 3; a++) {
        dim[a] = (int)vli_get16(b + 2 * a, VL_BIG);
        if (dim[a] == 0)
            return 0;
        count *= (uintmax_t)dim[a];
    }
    for (int depth = 1; depth <= 4; depth *= 2)
        if (size - DF3_HEADER == count * (uintmax_t)depth)
            return depth;
    return 0;
}

int vli_df3_sniff(const unsigned char *b, size_t n, uintmax_t size)
{
    int dim[3];
    return df3_depth(b, n, size, dim) != 0;
}

vlenum vli_df3_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    static const vlenum types[5] = {0, VL_UINT8, VL_UINT16, 0, VL_UINT32};
    int dim[3], depth;
    if (!(depth = df3_depth(src->head, src->n_head, src->size, dim)))
        return vli_fail(why, ERR_FILEERROR, "bad .df3 header");
    vld_store *s;
    vli_raw r = {src->f, DF3_HEADER, {dim[0], dim[1], dim[2]}, 1, types[depth], VL_BIG, 1};
    vlenum e = vli_raw_load(&r, &s, why);
    if (e != ERR_OK)
        return e;
    const double range[2] = {0, depth == 1 ? 255. : depth == 2 ? 65535. : 4294967295.};
    snprintf(src->format, sizeof src->format, "POV-Ray .df3 (%d-bit)", 8 * depth);
    return vli_channels(s, range, out, k);
}
