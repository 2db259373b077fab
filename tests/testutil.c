/*
 * testutil.c - scratch folders and file helpers for the tests.
 */
#undef _POSIX_C_SOURCE
#define _XOPEN_SOURCE 700   /* nftw */
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

static char dir[512];

static int remove_one(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    return remove(path);
}

/* The scratch folder goes when the program ends (VLT_KEEP=1 keeps it). */
static void remove_dir(void)
{
    if (!getenv("VLT_KEEP"))
        nftw(dir, remove_one, 16, FTW_DEPTH | FTW_PHYS);
}

const char *vlt_dir(void)
{
    if (!dir[0]) {
        const char *tmp = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/vlib-test-%ld", tmp && *tmp ? tmp : "/tmp", (long)getpid());
        mkdir(dir, 0755);
        atexit(remove_dir);
    }
    return dir;
}

const char *vlt_path(const char *name)
{
    static char buf[8][640];
    static int slot;
    char *p = buf[slot++ % 8];
    snprintf(p, sizeof buf[0], "%s/%s", vlt_dir(), name);
    return p;
}

int vlt_write_file(const char *path, const void *bytes, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fwrite(bytes, 1, n, f) == n;
    return fclose(f) == 0 && ok;
}

char *vlt_read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)len + 1);
    if (b && fread(b, 1, (size_t)len, f) != (size_t)len) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) {
        b[len] = 0;
        if (n)
            *n = (size_t)len;
    }
    return b;
}
