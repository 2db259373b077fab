/*
 * stb.c - stb_image and stb_image_write compiled into the fuzz targets, so
 * that the image readers are instrumented (coverage and sanitizers) like
 * the rest of the library.  The library's calls to stbi_* bind to these
 * definitions rather than to Debian's libstb, which holds the same code
 * (same header, same version) uninstrumented.  The fuzz targets and the
 * fuzz regression test (so that its ASan build sees stb's bugs) only.
 */
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#endif
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
