/*
 * vlconvert - convert a volume or image to VLB, or its voxels to raw:
 * IN is anything vlLoad reads (the format decided by content); OUT ending
 * in .raw receives the voxels alone (native byte order, channels
 * interleaved, x fastest), any other OUT a VLB file (native byte order)
 * with IN's cell sizes and, when all channels share it, its value and
 * normalise ranges, so that vlLoad of OUT gives what vlLoad of IN gave.
 * OUT is replaced atomically: on failure an earlier OUT is untouched.
 *
 * Exit status: 0 converted, 1 error (on stderr, naming the file and why),
 * 2 usage.
 */
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "io/io.h"
#include "util/util.h"

static void usage(FILE *to)
{
    fprintf(to, "usage: vlconvert IN OUT\n"
                "Convert a volume or image IN (any format vlLoad reads: VLB, NIfTI,\n"
                "NRRD, MetaImage, VolPack .den, POV-Ray .df3, PNM, PNG, ...) into the\n"
                "VLB file OUT, or, when OUT ends in .raw, write its voxels alone:\n"
                "native byte order, channels interleaved, x fastest (see vlinfo IN).\n"
                "Exit status: 0 converted, 1 error, 2 usage.\n");
}

/* Whether every channel has the range and normalise range of channel 0. */
static int one_range(const vld_dataset *d, int k)
{
    for (int c = 1; c < k; c++)
        if (d[c].min != d[0].min || d[c].max != d[0].max || d[c].nmin != d[0].nmin
            || d[c].nmax != d[0].nmax)
            return 0;
    return 1;
}

static int convert(const char *in, const char *out)
{
    vld_dataset *d;
    int k;
    char why[VLI_WHY];
    vlenum e = vli_load(in, &d, &k, why);
    if (e != ERR_OK) {
        fprintf(stderr, "vlconvert: %s\n", e == ERR_INSUFFICIENTMEMORY ? "out of memory" : why);
        return 1;
    }
    const vld_store *s = d[0].store;
    size_t len = strlen(out);
    int raw = len >= 4 && strcasecmp(out + len - 4, ".raw") == 0;
    if (raw) {
        e = vli_raw_write(out, s, why);
    } else {
        vli_vlb h = {{s->dim[0], s->dim[1], s->dim[2]}, k, s->type, vli_native_order(),
                     {d[0].cell[0], d[0].cell[1], d[0].cell[2]}, d[0].min, d[0].max,
                     d[0].nmin, d[0].nmax, 1, one_range(d, k)};
        e = vli_vlb_write(out, &h, s->data, why);
    }
    if (e == ERR_OK)
        printf("%s: %d x %d x %d, %d channel%s, %s, %s-endian%s\n", out, s->dim[0], s->dim[1],
               s->dim[2], k, k == 1 ? "" : "s", vli_type_name(s->type),
               vli_native_order() == VL_BIG ? "big" : "little", raw ? " raw voxels" : " VLB");
    else
        fprintf(stderr, "vlconvert: cannot write %s: %s\n", out,
                e == ERR_INSUFFICIENTMEMORY ? "out of memory" : why);
    for (int c = 0; c < k; c++)
        vld_store_release(d[c].store);
    vl_free(d);
    return e == ERR_OK ? 0 : 1;
}

int main(int argc, char **argv)
{
    int first = 1;
    if (argc > 1 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        usage(stdout);
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "--") == 0)
        first = 2;
    else if (argc > 1 && argv[1][0] == '-' && argv[1][1]) {
        fprintf(stderr, "vlconvert: unknown option %s\n", argv[1]);
        usage(stderr);
        return 2;
    }
    if (argc - first != 2) {
        usage(stderr);
        return 2;
    }
    return convert(argv[first], argv[first + 1]);
}
