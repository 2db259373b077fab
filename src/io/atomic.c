/*
 * atomic.c - atomic file replacement, used by every writer: the new file
 * is written beside the target (same folder, so rename cannot cross file
 * systems) and renamed onto it only when complete.  A failure at any step
 * removes the temporary and leaves an earlier file of that name intact.
 *
 * The temporary is made with open(O_CREAT | O_EXCL) and mode 0666 rather
 * than mkstemp, whose mode 0600 would survive the rename and make images
 * unreadable to others; the process umask applies as for any new file.
 * Its name is unique per process (pid) and call (an atomic counter), and
 * O_EXCL makes a clash with a stale file from a crashed run a retry.  No
 * fsync: the rename gives atomicity, not durability across a power cut.
 *
 * On Linux the written length is allocated (fallocate) before the rename:
 * ext4 starts writing back a file renamed over another while its blocks
 * are still unallocated (its auto_da_alloc), which took 0.22 ms of a
 * 786 KB image's rename; with the blocks allocated the rename takes
 * 0.09 ms (a loop of writes and renames here: 0.30 -> 0.17 ms in all).
 * A file system without fallocate simply keeps the old cost.
 *
 * The file the rename replaces is freed when its last reference goes:
 * in the rename itself, which took 0.15 - 0.2 ms of a 0.2 - 0.8 MB
 * image's write on ext4 (0.007 ms with the old file held).  On Linux an
 * O_PATH descriptor of it, taken just before, holds it, and a helper
 * thread closes that descriptor (vl_close_later): the writer returns once
 * the new file is in place, and no name is left behind.  O_PATH opens
 * nothing (a FIFO or a device in the way is neither waited for nor
 * touched); O_NOFOLLOW, as the rename replaces a symbolic link itself.
 */
#ifdef __linux__
#define _GNU_SOURCE   /* fallocate */
#endif
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/io.h"
#include "util/util.h"

#define TMP_TRIES 100

static atomic_uint tmp_counter;

vlenum vli_write_atomic(const char *path, vli_body body, const void *misc, char why[VLI_WHY])
{
    size_t n = strlen(path) + 48;
    char *tmp = vl_malloc(n);
    if (!tmp)
        return ERR_INSUFFICIENTMEMORY;
    int fd = -1;
    for (int t = 0; fd < 0 && t < TMP_TRIES; t++) {
        snprintf(tmp, n, "%s.%ld-%u.tmp", path, (long)getpid(), atomic_fetch_add(&tmp_counter, 1));
        fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        vli_fail(why, ERR_FILEERROR, "cannot create a file beside %s: %s", path, strerror(errno));
        vl_free(tmp);
        return ERR_FILEERROR;
    }
    FILE *f = fdopen(fd, "wb");
    if (!f) {
        close(fd);
        unlink(tmp);
        vl_free(tmp);
        return vli_fail(why, ERR_FILEERROR, "cannot write %s: %s", path, strerror(errno));
    }
    vlenum e = body(f, misc, why);
    if (e == ERR_OK && (fflush(f) != 0 || ferror(f)))
        e = vli_fail(why, ERR_FILEERROR, "cannot write %s: %s", path, strerror(errno));
#ifdef __linux__
    struct stat st;
    if (e == ERR_OK && fstat(fd, &st) == 0 && st.st_size > 0)
        (void)fallocate(fd, 0, 0, st.st_size);   /* only a hint: the data is written */
#endif
    if (fclose(f) != 0 && e == ERR_OK)
        e = vli_fail(why, ERR_FILEERROR, "cannot write %s: %s", path, strerror(errno));
#ifdef O_PATH
    int old = e == ERR_OK ? open(path, O_PATH | O_NOFOLLOW | O_CLOEXEC) : -1;
#endif
    if (e == ERR_OK && rename(tmp, path) != 0)
        e = vli_fail(why, ERR_FILEERROR, "cannot replace %s: %s", path, strerror(errno));
#ifdef O_PATH
    if (old >= 0)
        vl_close_later(old);
#endif
    if (e != ERR_OK)
        unlink(tmp);
    vl_free(tmp);
    return e;
}
