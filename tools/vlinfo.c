/*
 * vlinfo - what vlLoad makes of volume and image files: for each FILE its
 * format, dimensions, channels, voxel type, cell size, whether the data
 * is memory-mapped, and each channel's value range (and the range
 * vlDataset normalises from).
 *
 * Exit status: 0 every file was read, 1 some file was not (each is
 * reported on stderr, naming the file and why), 2 usage.
 */
#include <stdio.h>
#include <string.h>

#include "io/io.h"
#include "util/util.h"

static void usage(FILE *to)
{
    fprintf(to, "usage: vlinfo FILE...\n"
                "Describe volume and image files as vlLoad reads them: format,\n"
                "dimensions, channels, voxel type, cell size and value ranges.\n"
                "Formats: VLB, NIfTI-1/2 (.nii, .nii.gz, .hdr/.img), NRRD (.nrrd,\n"
                ".nhdr), MetaImage (.mha, .mhd), VolPack .den, POV-Ray .df3,\n"
                "PNM, PNG, JPEG, BMP, TGA, GIF (decided by content, not by name).\n"
                "Exit status: 0 all read, 1 a file could not be read, 2 usage.\n");
}

/* Describe one file on stdout; 0 when it cannot be read (said on stderr). */
static int describe(const char *path)
{
    vld_dataset *d;
    int k;
    char format[VLI_FORMAT], why[VLI_WHY];
    vlenum e = vli_load_named(path, &d, &k, format, why);
    if (e != ERR_OK) {
        fprintf(stderr, "vlinfo: %s\n", e == ERR_INSUFFICIENTMEMORY ? "out of memory" : why);
        return 0;
    }
    const vld_store *s = d[0].store;
    printf("%s\n", path);
    printf("  format      %s\n", format);
    printf("  dimensions  %d x %d x %d\n", s->dim[0], s->dim[1], s->dim[2]);
    printf("  channels    %d\n", k);
    printf("  type        %s\n", vli_type_name(s->type));
    printf("  cell size   %g x %g x %g\n", d[0].cell[0], d[0].cell[1], d[0].cell[2]);
    printf("  storage     %s\n", s->mapped ? "memory-mapped" : "in memory");
    for (int c = 0; c < k; c++) {
        double lo, hi;
        vld_store_range(s, c, &lo, &hi);
        printf("  channel %-3d values %g .. %g; normalised from %g .. %g to %g .. %g\n", c, lo, hi,
               d[c].min, d[c].max, d[c].nmin, d[c].nmax);
    }
    for (int c = 0; c < k; c++)
        vld_store_release(d[c].store);
    vl_free(d);
    return 1;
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
        fprintf(stderr, "vlinfo: unknown option %s\n", argv[1]);
        usage(stderr);
        return 2;
    }
    if (first >= argc) {
        usage(stderr);
        return 2;
    }
    int ok = 1;
    for (int i = first; i < argc; i++)
        ok &= describe(argv[i]);
    return ok ? 0 : 1;
}
