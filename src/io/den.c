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

/* The 16-bit field at byte i of b in the file's byte order (big: 1). */
static int16_t den16(const unsigned char *b, size_t i, int big)
{
    return (int16_t)(big ? b[i] << 8 | b[i + 1] : b[i + 1] << 8 | b[i]);
}

static int32_t den32(const unsigned char *b, size_t i, int big)
{
    uint32_t v = big ? (uint32_t)b[i] << 24 | (uint32_t)b[i + 1] << 16 | (uint32_t)b[i + 2] << 8 | b[i + 3]
                     : (uint32_t)b[i + 3] << 24 | (uint32_t)b[i + 2] << 16 | (uint32_t)b[i + 1] << 8 | b[i];
    return (int32_t)v;
}

/* The dimensions of the .den header b; 0 when it is not one. */
static int den_dims(const unsigned char *b, size_t n, int dim[3], vlenum *order)
{
    if (n < DEN_HEADER)
        return 0;
    int big;
    if (den16(b, 0, 0) == 1)
        big = 0;
    else if (den16(b, 0, 1) == 1)
        big = 1;
    else
        return 0;
    long long count = 1;
    for (int a = 0; a < 3; a++) {
        dim[a] = den16(b, 50 + 2 * (size_t)a, big);
        if (dim[a] < 1)
            return 0;
        count *= dim[a];
    }
    *order = big ? VL_BIG : VL_LITTLE;
    return den32(b, 58, big) == count;
}

int vli_den_sniff(const unsigned char *b, size_t n)
{
    int dim[3];
    vlenum order;
    return den_dims(b, n, dim, &order);
}

vlenum vli_den_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    unsigned char b[DEN_HEADER];
    int dim[3];
    vlenum order;
    if (fread(b, 1, sizeof b, src->f) != sizeof b || !den_dims(b, sizeof b, dim, &order))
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
