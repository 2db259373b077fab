/*
 * seedgen.c - writes the seed corpora: fuzz_seeds DIR makes DIR/vlb,
 * DIR/image, DIR/nrrd, DIR/meta, DIR/nifti, DIR/den, DIR/df3 and DIR/api,
 * one file per seed (fuzz/seeds.c).  Run by the build (fuzz/CMakeLists.txt).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "fuzz.h"

int main(int argc, char **argv)
{
    static const char *const families[] = {"vlb", "image", "nrrd", "meta", "nifti", "den", "df3", "api"};
    static uint8_t bytes[VFZ_SEED_MAX];
    if (argc != 2) {
        fprintf(stderr, "usage: %s DIR\n", argv[0]);
        return 2;
    }
    vfz_init();
    mkdir(argv[1], 0755);
    for (size_t f = 0; f < sizeof families / sizeof families[0]; f++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", argv[1], families[f]);
        if (mkdir(path, 0755) != 0 && errno != EEXIST) {
            perror(path);
            return 1;
        }
        int written = 0;
        for (int i = 0; i < 64; i++) {
            size_t n = vfz_seed(families[f], i, bytes, sizeof bytes);
            if (!n)
                continue;
            snprintf(path, sizeof path, "%s/%s/seed-%02d", argv[1], families[f], i);
            if (!vfz_write(path, bytes, n)) {
                perror(path);
                return 1;
            }
            written++;
        }
        printf("fuzz_seeds: %d %s seeds in %s/%s\n", written, families[f], argv[1], families[f]);
    }
    return 0;
}
