/*
 * target.c - a libFuzzer target around one driver (fuzz.h); the build
 * compiles it once per target with VFZ_DRIVER naming the driver.
 */
#include "fuzz.h"

#ifndef VFZ_DRIVER
#error "VFZ_DRIVER names the driver: vfz_load or vfz_api"
#endif

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    vfz_init();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return VFZ_DRIVER(data, size);
}
