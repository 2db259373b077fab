/*
 * common.c - what both drivers need: the scratch folder of the process
 * (removed at exit), writing files, one-time set-up, and vfz_fail.
 */
#include <dirent.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fuzz.h"
#include "io/io.h"

static char scratch[512];

static void remove_scratch(void)
{
    DIR *d = scratch[0] ? opendir(scratch) : NULL;
    if (!d)
        return;
    struct dirent *e;
    char path[1024];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", scratch, e->d_name);
        if (remove(path) != 0) {
            /* a folder made by the API driver (an unwritable target) */
            rmdir(path);
        }
    }
    closedir(d);
    rmdir(scratch);
}

/* The scratch folder, made on first use. */
static const char *vfz_dir(void)
{
    if (!scratch[0]) {
        const char *tmp = getenv("TMPDIR");
        snprintf(scratch, sizeof scratch, "%s/vlib-fuzz-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
        if (!mkdtemp(scratch)) {
            perror("vlib fuzz: cannot make a scratch folder");
            abort();
        }
        atexit(remove_scratch);
    }
    return scratch;
}

const char *vfz_path(const char *name)
{
    static char buf[8][640];
    static int slot;
    char *p = buf[slot++ % 8];
    snprintf(p, sizeof buf[0], "%s/%s", vfz_dir(), name);
    return p;
}

int vfz_write(const char *path, const void *bytes, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fwrite(bytes, 1, n, f) == n;
    return fclose(f) == 0 && ok;
}

void vfz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("vlib fuzz: broken promise: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

/* ---- set-up ------------------------------------------------------------- */

/* The small files the API driver loads (fuzz/api.c names them). */
static void write_inputs(void)
{
    static const char v222[] = "VLIB.1\n2 2 2\n1\nuint8\nlittle\n1 1 1\n0 255\n0 1\n"
                               "\x00\x20\x40\x60\x80\xa0\xc0\xff";
    static const char c2[] = "VLIB.1\n# two channels, big-endian\n2 2 1\n2\nuint16\nbig\n2 1 .5\n"
                             "\x00\x00\xff\xff\x10\x00\x00\x10\x80\x00\x00\x80\x12\x34\x43\x21";
    static const char pgm[] = "P5\n3 2\n255\n\x00\x40\x80\xc0\xff\x10";
    static const char ppm[] = "P3\n# plain, 16-bit\n2 2\n1000\n0 0 0 1000 0 0 0 1000 0 0 0 1000\n";
    static const unsigned char rgb[2 * 2 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    char hdr[128];
    int n = snprintf(hdr, sizeof hdr, "VLIB.1\n3 3 3\n1\nfloat\nlittle\n");
    float vals[27];
    for (int i = 0; i < 27; i++)
        vals[i] = (float)i / 26.0f;
    vals[3] = 1e30f;
    vals[13] = -1e30f;
    memset(&vals[20], 0xff, sizeof vals[20]);              /* a NaN */
    unsigned char f333[256];
    memcpy(f333, hdr, (size_t)n);
    memcpy(f333 + n, vals, sizeof vals);                      /* little-endian host */

    int ok = vfz_write(vfz_path("v222.vlb"), v222, sizeof v222 - 1)
             && vfz_write(vfz_path("f333.vlb"), f333, (size_t)n + sizeof vals)
             && vfz_write(vfz_path("c2.vlb"), c2, sizeof c2 - 1)
             && vfz_write(vfz_path("g.pgm"), pgm, sizeof pgm - 1)
             && vfz_write(vfz_path("c.ppm"), ppm, sizeof ppm - 1)
             && vfz_write(vfz_path("empty"), "", 0)
             && vfz_write(vfz_path("detached.raw"), "\x01\x02\x03\x04\x05\x06\x07\x08", 8)
             && vli_image_write(vfz_path("i.png"), 2, 2, 3, 8, rgb, NULL) == ERR_OK;
    mkdir(vfz_path("adir"), 0755);
    if (!ok) {
        fprintf(stderr, "vlib fuzz: cannot write the input files in %s\n", vfz_dir());
        abort();
    }
}

void vfz_init(void)
{
    static int done;
    if (done)
        return;
    done = 1;
    setenv("VL_THREADS", "1", 1);
    unsetenv("VL_DEBUG");
    vfz_dir();
    write_inputs();
}
