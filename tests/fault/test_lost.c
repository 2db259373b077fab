/*
 * test_lost.c - nothing lost: a scene whose output cannot be written gives
 * ERR_FILEERROR from its vlEnd, leaves an earlier file of that name
 * byte-identical, and leaves no temporary file behind (src/io writes a
 * temporary beside the target, then renames it).
 *
 * The tests run as root, for whom file modes stop nothing, so writes are
 * made to fail in ways that stop root too:
 *   - RLIMIT_FSIZE: the process may not write files larger than 64 bytes
 *     (SIGXFSZ ignored, so write fails with EFBIG) -- the
 *     temporary cannot be written, the target exists and is intact;
 *   - the target is a folder: the rename fails (EISDIR), the folder and
 *     what is in it stay;
 *   - the target's folder is a regular file (ENOTDIR), or is in /proc;
 *   - a full disk: a 64 KB tmpfs filled up (ENOSPC), when the test may
 *     mount one (root on most machines; skipped otherwise);
 *   - a read-only folder: that tmpfs remounted read-only (EROFS), or, for
 *     a user who is not root, a folder of mode 0555 (EACCES).
 * Each for the image (PPM, PGM, PNG, BMP), the voxelisation (VLB) and the
 * render texture.  Then the success case: the earlier file is replaced by
 * the complete new one, with the mode of a new file (0666 less umask).
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fault.h"
#include "vlu.h"

static const char earlier[] = "an earlier file with this name, which must survive\n";

enum { OUT_IMAGE, OUT_VOXELS, OUT_TEXTURE };

/* A scene writing path as the kind of output named; the scene's vlEnd
 * error. */
static vlenum scene_writing(int what, const char *path)
{
    vlInit();
    vlScene();
    vlcamera c = flt_camera();
    vlCamera(&c);
    /* when the image is not the output tested it is small enough to be
     * written under the file size limit */
    if (what == OUT_IMAGE)
        vlImage((vlstring)path, 1, 32, 32);
    else
        vlImage((vlstring)vlt_path("side.ppm"), 1, 2, 2);
    vlAmbient(1, 1, 1, 1);
    vlObject();
    vlScale(8, 8, 8);
    vlTranslate(-4, -4, -4);
    vlSet(VL_O | VL_R | VL_KA | VL_F, .5);
    vlSurface(VL_F, .25);
    if (what == OUT_TEXTURE)
        vlRenderTexture(VL_PLANEZ1, (vlstring)path, VL_16BIT, 32, 32);
    vlEnd();
    if (what == OUT_VOXELS) {
        vlvoxelize v = {VL_O | VL_R, {-4, -4, -4}, {4, 4, 4}, 0, 1, {16, 16, 16}, VL_DOUBLE, VL_BIG,
                        (vlstring)path};
        vlVoxelize(&v);
    }
    vlEnd();
    vlenum e = vlError();
    vlEnd();
    return e;
}

static const struct { const char *name; int what; } outputs[] = {
    {"lost.ppm", OUT_IMAGE}, {"lost.pgm", OUT_IMAGE}, {"lost.png", OUT_IMAGE},
    {"lost.bmp", OUT_IMAGE}, {"lost.vlb", OUT_VOXELS}, {"lost-tex.pgm", OUT_TEXTURE},
};
#define N_OUTPUTS (sizeof outputs / sizeof outputs[0])

static void test_file_size_limit(void **state)
{
    (void)state;
    struct rlimit old, small = {64, 0};
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    small.rlim_max = old.rlim_max;
    signal(SIGXFSZ, SIG_IGN);
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        const char *path = vlt_path(outputs[i].name);
        assert_true(vlt_write_file(path, earlier, sizeof earlier - 1));
        assert_int_equal(setrlimit(RLIMIT_FSIZE, &small), 0);
        vlenum e = scene_writing(outputs[i].what, path);
        assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
        if (e != ERR_FILEERROR)
            fail_msg("%s larger than the file size limit: the scene's vlEnd gave %s", outputs[i].name,
                     vlErrorString(e));
        if (!flt_file_is(path, earlier, sizeof earlier - 1))
            fail_msg("%s: the earlier file was changed by a write that failed", outputs[i].name);
        flt_no_temporaries(vlt_dir());
    }
    signal(SIGXFSZ, SIG_DFL);
}

static void test_target_is_a_folder(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        const char *path = vlt_path(outputs[i].name);
        char inside[800];
        remove(path);
        assert_int_equal(mkdir(path, 0755), 0);
        snprintf(inside, sizeof inside, "%s/keep", path);
        assert_true(vlt_write_file(inside, earlier, sizeof earlier - 1));
        vlenum e = scene_writing(outputs[i].what, path);
        if (e != ERR_FILEERROR)
            fail_msg("%s is a folder: the scene's vlEnd gave %s", outputs[i].name, vlErrorString(e));
        struct stat st;
        assert_int_equal(stat(path, &st), 0);
        assert_true(S_ISDIR(st.st_mode));
        assert_true(flt_file_is(inside, earlier, sizeof earlier - 1));
        flt_no_temporaries(vlt_dir());
        remove(inside);
        rmdir(path);
    }
}

static void test_no_folder(void **state)
{
    (void)state;
    const char *plain = vlt_path("plain-file");
    assert_true(vlt_write_file(plain, earlier, sizeof earlier - 1));
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        char path[800];
        snprintf(path, sizeof path, "%s/%s", plain, outputs[i].name);
        vlenum e = scene_writing(outputs[i].what, path);
        if (e != ERR_FILEERROR)
            fail_msg("%s in a regular file: the scene's vlEnd gave %s", outputs[i].name, vlErrorString(e));
        snprintf(path, sizeof path, "/proc/self/%s", outputs[i].name);
        e = scene_writing(outputs[i].what, path);
        if (e != ERR_FILEERROR)
            fail_msg("%s in /proc: the scene's vlEnd gave %s", path, vlErrorString(e));
    }
    assert_true(flt_file_is(plain, earlier, sizeof earlier - 1));
}

/* A small tmpfs at the folder dir (made); 0 when this process may not
 * mount one. */
static int small_tmpfs(const char *dir)
{
    mkdir(dir, 0755);
    return mount("tmpfs", dir, "tmpfs", 0, "size=64k") == 0;
}

/* Each output written into dir, where an earlier file of its name is:
 * ERR_FILEERROR, the earlier file intact, no temporary left.  why says
 * what was done to dir. */
static void outputs_fail_in(const char *dir, const char *why)
{
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        char path[800];
        snprintf(path, sizeof path, "%s/%s", dir, outputs[i].name);
        vlenum e = scene_writing(outputs[i].what, path);
        if (e != ERR_FILEERROR)
            fail_msg("%s in %s: the scene's vlEnd gave %s", outputs[i].name, why, vlErrorString(e));
        if (!flt_file_is(path, earlier, sizeof earlier - 1))
            fail_msg("%s in %s: the earlier file was changed by a write that failed", outputs[i].name, why);
        flt_no_temporaries(dir);
    }
}

static void earlier_files_in(const char *dir)
{
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        char path[800];
        snprintf(path, sizeof path, "%s/%s", dir, outputs[i].name);
        assert_true(vlt_write_file(path, earlier, sizeof earlier - 1));
    }
}

static void test_full_disk(void **state)
{
    (void)state;
    const char *dir = vlt_path("full");
    if (!small_tmpfs(dir)) {
        print_message("  cannot mount a tmpfs here (%s): skipped\n", strerror(errno));
        skip();
    }
    earlier_files_in(dir);
    char filler[800];
    snprintf(filler, sizeof filler, "%s/filler", dir);
    FILE *f = fopen(filler, "wb");
    assert_non_null(f);
    static const char block[512];
    while (fwrite(block, 1, sizeof block, f) == sizeof block && fflush(f) == 0)
        continue;                                     /* until the disk is full */
    fclose(f);
    outputs_fail_in(dir, "a full disk");
    remove(filler);
    assert_int_equal(umount(dir), 0);
    rmdir(dir);
}

static void test_read_only_folder(void **state)
{
    (void)state;
    const char *dir = vlt_path("read-only");
    if (geteuid() != 0) {
        mkdir(dir, 0755);
        earlier_files_in(dir);
        assert_int_equal(chmod(dir, 0555), 0);
        outputs_fail_in(dir, "a folder of mode 0555");
        chmod(dir, 0755);
        return;
    }
    if (!small_tmpfs(dir)) {
        print_message("  root, and cannot mount a tmpfs here (%s): skipped\n", strerror(errno));
        skip();
    }
    earlier_files_in(dir);
    assert_int_equal(mount("tmpfs", dir, "tmpfs", MS_REMOUNT | MS_RDONLY, "size=64k"), 0);
    outputs_fail_in(dir, "a read-only file system");
    assert_int_equal(umount(dir), 0);
    rmdir(dir);
}

/* A voxelisation that cannot be written loses nothing else: the scene's
 * vlEnd reports ERR_FILEERROR, and the image of the same scene is the
 * earlier file or the complete new one (an 8 x 8 PPM), never a part; no
 * temporary is left. */
static void test_failed_voxelisation_keeps_the_image(void **state)
{
    (void)state;
    const char *img = vlt_path("keep.ppm"), *vox = vlt_path("plain-file2");
    char bad[800];
    assert_true(vlt_write_file(img, earlier, sizeof earlier - 1));
    assert_true(vlt_write_file(vox, earlier, sizeof earlier - 1));
    snprintf(bad, sizeof bad, "%s/v.vlb", vox);
    vlInit();
    vlScene();
    vluCamera(0, 0, -20, 0, 0, 0);
    vlImage((vlstring)img, 1, 8, 8);
    vlObject();
    vlSet(VL_O, 1);
    vlEnd();
    vlvoxelize v = {VL_O, {0, 0, 0}, {1, 1, 1}, 0, 1, {2, 2, 2}, VL_UINT8, VL_LITTLE, bad};
    vlVoxelize(&v);
    vlEnd();
    assert_int_equal(vlError(), ERR_FILEERROR);
    vlEnd();
    size_t n;
    char *b = vlt_read_file(img, &n);
    assert_non_null(b);
    static const char head[] = "P6\n8 8\n255\n";
    int whole_new = n == sizeof head - 1 + 8 * 8 * 3 && memcmp(b, head, sizeof head - 1) == 0;
    int earlier_kept = n == sizeof earlier - 1 && memcmp(b, earlier, n) == 0;
    free(b);
    if (!whole_new && !earlier_kept)
        fail_msg("the image beside a failed voxelisation is neither the earlier file nor a whole new one "
                 "(%zu bytes)", n);
    assert_true(flt_file_is(vox, earlier, sizeof earlier - 1));
    flt_no_temporaries(vlt_dir());
}

/* When the write succeeds, the earlier file is replaced whole, and the new
 * file has the mode of any new file. */
static void test_success_replaces(void **state)
{
    (void)state;
    mode_t mask = umask(022);
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        const char *path = vlt_path(outputs[i].name);
        assert_true(vlt_write_file(path, earlier, sizeof earlier - 1));
        assert_int_equal(chmod(path, 0600), 0);
        vlenum e = scene_writing(outputs[i].what, path);
        if (e != ERR_OK)
            fail_msg("%s: %s", outputs[i].name, vlErrorString(e));
        size_t n;
        char *b = vlt_read_file(path, &n);
        assert_non_null(b);
        if (n == sizeof earlier - 1 && memcmp(b, earlier, n) == 0)
            fail_msg("%s: not replaced", outputs[i].name);
        free(b);
        struct stat st;
        assert_int_equal(stat(path, &st), 0);
        if ((st.st_mode & 0777) != 0644)
            fail_msg("%s: mode %o, not 0644 (0666 less the umask 022)", outputs[i].name,
                     (unsigned)(st.st_mode & 0777));
        flt_no_temporaries(vlt_dir());
    }
    umask(mask);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_file_size_limit),
        cmocka_unit_test(test_target_is_a_folder),
        cmocka_unit_test(test_no_folder),
        cmocka_unit_test(test_full_disk),
        cmocka_unit_test(test_read_only_folder),
        cmocka_unit_test(test_failed_voxelisation_keeps_the_image),
        cmocka_unit_test(test_success_replaces),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
