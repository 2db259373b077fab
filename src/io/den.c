/*
 * den.c - VolPack density files (.den; format of VolPack's
 * examples/denfile.c): a 62-byte header of 16-bit fields in the byte
 * order of the machine that wrote it, then 8-bit densities, x fastest.
 *
 *   0  map_version     1 (0x0100 when written in the other byte order)
 *   2  orig_min[3] orig_max[3] orig_len[3]     the original volume
 *  20  extr_min[3] extr_max[3] extr_len[3]     the part extracted
 *  38  map_min[3]  map_max[3]  map_len[3]      this map: X, Y, Z = map_len
 *  56  map_warps
 *  58  map_length      32-bit: map_len[0] * map_len[1] * map_len[2]
 *  62  the densities
 *
 * The file has no cell size, (1,1,1); the value range is the data's.  A
 * header whose map_length does not match its map_len, or a non-positive
 * length, is not a .den file; a file shorter than its densities is
 * ERR_FILEERROR.  The densities are mapped when large (vli_raw_load).
 */
#include <stdint.h>
#include <string.h>

#include "io/io.h"

#define DEN_HEADER 62

/* The dimensions and byte order of the .den header b; 0 when it is not
 * one.  Its fields are signed (C shorts and an int). */
static int den_dims(const unsigned char *b, size_t n, int dim[3], vlenum *order)
{
    if (n < DEN_HEADER)
        return 0;
    if ((int16_t)vli_get16(b, VL_LITTLE) == 1)
        *order = VL_LITTLE;
    else if ((int16_t)vli_get16(b, VL_BIG) == 1)
        *order = VL_BIG;
    else
        return 0;
    long long count = 1;
    for (int a = 0; a < 3; a++) {
        dim[a] = (int16_t)vli_get16(b + 50 + 2 * a, *order);
        if (dim[a] < 1)
            return 0;
        count *= dim[a];
    }
    return (int32_t)vli_get32(b + 58, *order) == count;
}

int vli_den_sniff(const unsigned char *b, size_t n)
{
    int dim[3];
    vlenum order;
    return den_dims(b, n, dim, &order);
}

vlenum vli_den_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    int dim[3];
    vlenum order;
    if (!den_dims(src->head, src->n_head, dim, &order))
        return vli_fail(why, ERR_FILEERROR, "bad .den header");
    vld_store *s;
    vli_raw r = {src->f, DEN_HEADER, {dim[0], dim[1], dim[2]}, 1, VL_UINT8, order, 1};
    vlenum e = vli_raw_load(&r, &s, why);
    if (e != ERR_OK)
        return e;
    snprintf(src->format, sizeof src->format, "VolPack .den (%s-endian header)",
             order == VL_BIG ? "big" : "little");
    return vli_volume(s, NULL, out, k);
}
