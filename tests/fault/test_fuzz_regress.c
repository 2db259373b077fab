/*
 * test_fuzz_regress.c - what the fuzzers found, kept: each crash, leak or
 * sanitizer report a fuzz target gave, minimised, as a small C array run
 * through the same driver (fuzz/load.c, fuzz/api.c); and every seed of
 * the corpora (fuzz/seeds.c), so that the ordinary builds -- gcc, and the
 * ASan + UBSan build of make check -- run the drivers too.
 *
 * A driver aborts on a broken promise (fuzz.h); a sanitizer stops the
 * program; so a case that fails here fails the whole test program, with
 * the sanitizer's report or the driver's message on stderr.  Each case
 * says what it found; fuzz/README.md has the list with the fixes.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fuzz.h"
#include "io/iotest.h"
#include "testutil.h"

typedef struct fz_case {
    const char *found;                    /* what it was, where */
    int api;                              /* 1: vfz_api, 0: vfz_load */
    const uint8_t *bytes;
    size_t n;
} fz_case;

/* 1. vlLoad(INT_MAX, a 3-channel PPM): signed overflow computing the ids
 *    id + 1 .. id + k - 1 (src/api/fields.c, vlLoad).  UBSan. */
static const uint8_t bug1[] = {0x00, 0x05, 0x07, 0x7c};

/* 2. 32 nested objects in a scene that renders: vls_prepare prepares every
 *    subtree twice per level, 2^32 times the work (src/model/scene.c,
 *    prepare_object).  A hang: the watchdog. */
static const uint8_t bug2[] = {
    0x00, 0x02, 0x27, 0x00, 0x29, 0x00, 0x01, 0x05, 0x05,     /* INIT SCENE CAMERA IMAGE 4x4 */
    3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3,           /* OBJECT x 32 */
    3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3,
};

/* 3. A 27-byte TGA (RLE, 32 bits) that claims 12305 x 12810 pixels: stb
 *    allocates 630 MB and decodes zeros past the end of the file for
 *    minutes under ASan (src/io/image.c, vli_stb_read).  The file cannot
 *    hold an image of that size: vlLoad must refuse it (ERR_FILEERROR),
 *    quickly. */
static const uint8_t bug3[] = {
    0x01, 0x00, 0x0a, 0x42, 0x00, 0x42, 0x42, 0x56, 0x0a, 0x00, 0x49, 0x00, 0x11, 0x30,
    0x0a, 0x32, 0x20, 0x32, 0x20, 0x32, 0x0a, 0x31, 0x0b, 0xd4, 0x75, 0x69, 0x31,
};

/* 4. A 9-byte JPEG whose Huffman table (DHT) counts add up to 286: stb
 *    writes h->size[257 ..] out of bounds (stb_image.h stbi__build_huffman;
 *    stb issues 1289/1291, fixed in 2.28, not in Debian 12's libstb);
 *    reached by vlLoad (src/io/image.c, vli_stb_read).  UBSan (bounds),
 *    here where stb is compiled in (fuzz/stb.c). */
static const uint8_t bug4[] = {0xff, 0xd8, 0xff, 0xc4, 0x30, 0x60, 0x00, 0x45, 0xd9};

/* 5. vlFreeForm with a control point at DBL_MAX (finite, so accepted):
 *    the acceleration grid's bounds overflow to inf and NaN, and bin_range
 *    casts NaN to int -- undefined, on x86 INT_MIN, an index far outside
 *    the bins (src/model/ffd.c, bin_range; the same cast in
 *    vlp_ffd_invert).  UBSan. */
static const uint8_t bug5[] = {0x00, 0x02, 0x03, 0x1c, 0x00, 0x31, 0x02, 0x09, 0x02};

/* 6. "P6", a vertical tab, then a number past INT_MAX: vlib's PNM sniff
 *    wanted a blank it knows after the magic, so the file went to stb,
 *    whose stbi__pnm_getinteger overflows an int (signed, UBSan).  Now
 *    every P1..P6 file goes to vlib's reader (src/io/load.c, reader_of),
 *    which refuses the header. */
static const uint8_t bug6[] = "P6\v99999999999999999999 1 255\n\xff\xff\xff";

/* 7. teem's nrrdRead (libteem2 1.12.0~20160122) leaks on bad headers:
 *    "NRRD0001PI" (a magic line that goes on: teem tries its other formats)
 *    and "kinds:" before "dimension:"; reached from vlLoad through
 *    src/io/nrrd.c, read_locked.  LeakSanitizer. */
static const uint8_t bug7[] = {'N', 'R', 'R', 'D', '0', '0', '0', '1', 'P', 'I', '\n', '\n'};
static const uint8_t bug7b[] = "NRRD0001\nkinds: \n\n";

/* 8. vlImage(..., aspect DBL_MAX, ...): finite, so accepted; the view
 *    window overflows, vlr_camera_ray normalises an infinite vector into a
 *    zero direction (src/render/camera.c), and the eye, inside a clear
 *    object, marches along it for ever (src/render/clip.c, trace.c: a ray
 *    without a direction is not a miss; the interval is unbounded).  A
 *    hang: the watchdog. */
static const uint8_t bug8[] = {0x00, 0x02, 0x27, 0x03, 0x29, 0x00, 0x09, 0x03, 0x03, 0x03, 0x15,
                               0x03, 0x03, 0x03, 0x17, 0x08, 0x08, 0x08, 0x04, 0x00, 0x00};

/* 9. A refracting object whose field function sets hostile values, lit,
 *    with shadows: a bent ray comes out with a NaN direction, vlr_clip
 *    kept all of [0, inf) for it, and the march never ended
 *    (src/render/clip.c: a ray without a finite direction is now a
 *    miss).  A hang: the watchdog.  (fuzz_api, as found, 171 bytes.) */
static const uint8_t bug9[] = {
    0x00, 0x02, 0x1f, 0x0b, 0x01, 0x21, 0x03, 0x2a, 0x03, 0x22, 0x0e, 0x03, 0x01, 0x26,
    0x01, 0x02, 0x01, 0x01, 0x01, 0x01, 0x01, 0x27, 0x00, 0x29, 0x00, 0x45, 0x06, 0x04,
    0x2b, 0x02, 0x02, 0x05, 0x03, 0x03, 0x15, 0x03, 0x03, 0x03, 0x17, 0x08, 0x08, 0x08,
    0x10, 0x0b, 0x03, 0x00, 0x00, 0x02, 0x03, 0x00, 0x01, 0x01, 0x01, 0x00, 0x09, 0x02,
    0x01, 0x04, 0x08, 0x09, 0x00, 0x00, 0x00, 0x01, 0x04, 0x07, 0x0c, 0x11, 0x01, 0x03,
    0x15, 0x03, 0x03, 0x03, 0x17, 0x00, 0x08, 0x08, 0x04, 0x02, 0x1f, 0x0b, 0x01, 0x21,
    0x03, 0x2a, 0x03, 0x22, 0x0e, 0x03, 0x01, 0x26, 0x01, 0x02, 0x01, 0x01, 0x01, 0x01,
    0x01, 0x27, 0x00, 0x29, 0x00, 0x45, 0x06, 0x04, 0x2b, 0x02, 0x02, 0x05, 0x03, 0x03,
    0x17, 0x03, 0x03, 0x03, 0x15, 0x08, 0x08, 0x08, 0x10, 0x89, 0x50, 0x4e, 0x47, 0x0d,
    0x0a, 0x1a, 0x0b, 0x03, 0x02, 0x05, 0x03, 0x03, 0x15, 0x03, 0x03, 0x03, 0x17, 0x08,
    0x08, 0x08, 0x10, 0x0b, 0x03, 0x00, 0x00, 0x02, 0x03, 0x00, 0x01, 0x01, 0x01, 0x00,
    0x09, 0x02, 0x01, 0x04, 0x08, 0x45, 0x06, 0x06, 0x01, 0x04, 0x07, 0x0c, 0x11, 0x01,
    0x03, 0x01, 0x01,
};

/* 10. vlLoad(INT_MAX - 1, a 3-channel file) twice: the second is
 *     ERR_BADID, and its message computed the last id, id + k - 1, in int
 *     (src/api/fields.c, vlLoad; signed overflow, UBSan). */
static const uint8_t bug10[] = {0x00, 0x05, 0xe7, 0xe7, 0x05, 0x3e, 0x3e};

/* 3b. A PNG whose IDAT chunk claims 1 GB in a 60-byte file: stb grows its
 *     buffer to the claimed length before reading it (src/io/image.c,
 *     png_chunks_ok refuses it). */
static const uint8_t bug3b[] = {
    0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',                   /* signature */
    0, 0, 0, 13, 'I', 'H', 'D', 'R', 0, 0, 0, 1, 0, 0, 0, 1, 8, 0, 0, 0, 0,
    0x3a, 0x7e, 0x9b, 0x55,                                       /* IHDR: 1 x 1 grey */
    0x3f, 0xff, 0xff, 0xff, 'I', 'D', 'A', 'T', 0x78, 0x9c, 0x63, 0x00, 0x00,
};

/* 4b. A JPEG whose DHT comes after a comment and a stray byte, its counts
 *     adding up to 272: the walk of src/io/image.c (jpeg_tables_ok) must
 *     find it where stb's parser would. */
static const uint8_t bug4b[] = {0xff, 0xd8, 0xff, 0xfe, 0x00, 0x04, 'h', 'i', 0x42, 0xff, 0xc4,
                                0x00, 0x13, 0x00, 0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x11,
                                0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0xff, 0xd9};

/* 11. 187 fill bytes, then a JPEG whose Huffman table adds up to 237 codes
 *     in the file: stb, reading through its FILE callbacks, rewinds after
 *     its format probes only within its first 128 bytes, so it parsed other
 *     bytes than the file's and built a table of more than 256 codes
 *     (UBSan: index 257 of size[257]).  stb now reads the file from memory
 *     (src/io/image.c), seeing what jpeg_tables_ok walks. */
static const uint8_t bug11[206] = {
    [0 ... 186] = 0xff,   /* a GNU range: the fill bytes before SOI */
    0xd8, 0xff, 0xc4, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x26, 0x00, 0x00,
    0x00, 0x42, 0x5d, 0x28,
};

/* 12. A program whose free-form deformation is flat on an axis at a
 *     coordinate near 1e150: the tolerance added to the grid's bounds is
 *     lost in rounding, the bin size was 0 and a bin index 0/0 (UBSan:
 *     NaN cast to int in bin_range, src/model/ffd.c). */
static const uint8_t bug12[] = {
    0x00, 0x02, 0x1f, 0x0b, 0x01, 0x2f, 0x21, 0x03, 0x2a, 0x83, 0x22, 0x0e, 0x03, 0x01,
    0x26, 0x01, 0x02, 0x01, 0x01, 0x01, 0x01, 0x01, 0x27, 0x00, 0x29, 0x00, 0x45, 0x06,
    0x04, 0x2b, 0x02, 0x02, 0x05, 0x03, 0x03, 0x2e, 0x5b, 0x70, 0x6d, 0x17, 0x52, 0x52,
    0x52, 0x52, 0x52, 0x52, 0x52, 0x52, 0x52, 0x52, 0x52, 0x52, 0xff, 0xff, 0xff, 0xff,
    0xff, 0xff, 0x52, 0x52, 0x3d, 0x08, 0x08, 0x10, 0x0b, 0x0b, 0x00, 0x00, 0x02, 0x03,
    0x00, 0x01, 0x01, 0x02, 0x01, 0x00, 0x01, 0x09, 0x04, 0x08, 0x45, 0x04, 0x06, 0x01,
    0x07, 0x04, 0x0c, 0x11, 0x01, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc,
    0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc, 0xfc,
    0xfc, 0xfc, 0xfc, 0x77, 0xfc, 0xfc, 0xfc, 0xfc, 0x03, 0x15, 0x03, 0x03, 0x03, 0x17,
    0x0a, 0x08, 0x08, 0xfe, 0x0b, 0x03, 0x01, 0x01,
};

/* 13. A lit object whose specular exponent N is infinite: vlr_power cast
 *     it to int before testing its range (UBSan: inf outside the range of
 *     int, src/render/trace.h). */
static const uint8_t bug13[] = {
    0x00, 0x02, 0x26, 0x01, 0x02, 0x01, 0x01, 0x01, 0x01, 0x01, 0x27, 0x00, 0x29,
    0x00, 0x13, 0x06, 0x03, 0x03, 0x15, 0x03, 0x03, 0x03, 0x10, 0x0b, 0x03, 0x00,
    0x00, 0x02, 0x03, 0x01, 0x01, 0x00, 0x09, 0x02, 0x01, 0x04, 0xff, 0x05, 0x11,
};

static const fz_case cases[] = {
    {"bug 1: vlLoad id + c overflows for the last ids", 1, bug1, sizeof bug1},
    {"bug 2: nested objects cost 2^depth in vls_prepare", 1, bug2, sizeof bug2},
    {"bug 4: stb's JPEG reader writes past a Huffman table", 0, bug4, sizeof bug4},
    {"bug 3: a 27-byte TGA of 12305 x 12810 pixels", 0, bug3, sizeof bug3},
    {"bug 4: a bad Huffman table after a comment and a stray byte", 0, bug4b, sizeof bug4b},
    {"bug 3: a PNG chunk that claims 1 GB", 0, bug3b, sizeof bug3b},
    {"bug 6: stb's PNM reader overflows an int", 0, bug6, sizeof bug6 - 1},
    {"bug 5: vlFreeForm with DBL_MAX control points: NaN cast to int", 1, bug5, sizeof bug5},
    {"bug 7: teem leaks on a NRRD magic line with more after it", 0, bug7, sizeof bug7},
    {"bug 7: teem leaks on \"kinds:\" before \"dimension:\"", 0, bug7b, sizeof bug7b - 1},
    {"bug 8: an aspect of DBL_MAX: a ray without a direction, for ever", 1, bug8, sizeof bug8},
    {"bug 9: a refracted ray with a NaN direction, marched for ever", 1, bug9, sizeof bug9},
    {"bug 10: vlLoad's message on the last ids overflows", 1, bug10, sizeof bug10},
    {"bug 11: stb parsed other bytes than the file's after its probes", 0, bug11, sizeof bug11},
    {"bug 12: a free-form grid flat at 1e150: bins of size 0", 1, bug12, sizeof bug12},
    {"bug 13: an infinite exponent cast to int", 1, bug13, sizeof bug13},
};

/* ---- each case in a child process, under a watchdog ----------------------
 * A case that crashes, trips a sanitizer or hangs fails alone and the
 * others still run; the child's report (sanitizer, driver) is on stderr. */

static void run_case(const void *arg)
{
    const fz_case *c = arg;
    alarm(5);
    if (c->api)
        vfz_api(c->bytes, c->n);
    else
        vfz_load(c->bytes, c->n);
    alarm(0);
}

/* Files vlLoad must refuse with ERR_FILEERROR, quickly (bugs 3, 4, 6). */
typedef struct fz_refused {
    const char *name;
    const uint8_t *bytes;
    size_t n;
} fz_refused;

static const fz_refused refused[] = {
    {"bug3.tga", bug3, sizeof bug3},
    {"bug3b.png", bug3b, sizeof bug3b},
    {"bug4.jpg", bug4, sizeof bug4},
    {"bug4b.jpg", bug4b, sizeof bug4b},
    {"bug6.ppm", bug6, sizeof bug6 - 1},
};

static void run_refused(const void *arg)
{
    const fz_refused *r = arg;
    const char *path = vfz_path(r->name);
    if (!vfz_write(path, r->bytes, r->n))
        _exit(4);
    alarm(5);
    vlInit();
    vlLoad(1, (vlstring)path);
    vlenum e = vlError();
    vlEnd();
    alarm(0);
    if (e != ERR_FILEERROR) {
        fprintf(stderr, "vlLoad of %s gave %s, not ERR_FILEERROR\n", r->name, vlErrorString(e));
        _exit(5);
    }
}

/* The leak checker of a sanitizer build (weak: absent elsewhere); the
 * child ends with _exit, which skips the check at exit, so it is asked. */
void __lsan_do_leak_check(void) __attribute__((weak));

/* Run fn(arg) in a child process; 1 when it ended well. */
static int in_child(const char *what, void (*fn)(const void *), const void *arg)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return 0;
    if (pid == 0) {
        fn(arg);
        if (__lsan_do_leak_check)
            __lsan_do_leak_check();          /* ends the child when it finds a leak */
        _exit(0);
    }
    int st;
    if (waitpid(pid, &st, 0) != pid)
        return 0;
    int ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    const char *how = ok ? "ok"
                      : WIFSIGNALED(st) && WTERMSIG(st) == SIGALRM ? "FAILED: no answer within 5 s"
                      : WIFSIGNALED(st) ? "FAILED: crashed, or a sanitizer stopped it"
                                        : "FAILED (a sanitizer's report, or a leak, is above)";
    print_message("  %-66s %s\n", what, how);
    return ok;
}

static void test_cases(void **state)
{
    (void)state;
    int failed = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        failed += !in_child(cases[i].found, run_case, &cases[i]);
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        char what[80];
        snprintf(what, sizeof what, "vlLoad refuses %s (ERR_FILEERROR)", refused[i].name);
        failed += !in_child(what, run_refused, &refused[i]);
    }
    if (failed)
        fail_msg("%d of the fuzzers' findings still fail (see fuzz/README.md)", failed);
}

/* Every seed through its driver; the seeds of the file families are valid
 * files and load (but those of formats left out of this build). */
static void test_seeds(void **state)
{
    (void)state;
    static const char *const families[] = {"vlb", "image", "volume", "api"};
    static uint8_t bytes[VFZ_SEED_MAX];
    for (size_t f = 0; f < sizeof families / sizeof families[0]; f++) {
        int count = 0, loaded = 0, api = strcmp(families[f], "api") == 0;
        for (int i = 0; i < 64; i++) {
            size_t n = vfz_seed(families[f], i, bytes, sizeof bytes);
            if (!n)
                continue;
            count++;
            if (api) {
                vfz_api(bytes, n);
                continue;
            }
            const char *path = vfz_path("seed");
            vld_dataset *ds;
            int k;
            char why[VLI_WHY] = "";
            assert_true(vfz_write(path, bytes, n));
            if (vli_load(path, &ds, &k, why) == ERR_OK) {
                iot_free(ds, k);
                loaded++;
            } else if (strcmp(families[f], "vlb") == 0 || bytes[0] == 'P') {
                fail_msg("%s seed %d does not load: %s", families[f], i, why);
            } else {
                print_message("    %s seed %d does not load here: %s\n", families[f], i, why);
            }
            vfz_load(bytes, n);
        }
        if (api)
            print_message("  %d %s seeds\n", count, families[f]);
        else
            print_message("  %d %s seeds, %d of them load in this build\n", count, families[f], loaded);
        assert_true(count > 0);
    }
}

/* test_fuzz_regress api|load FILE...: run files through a driver (triage
 * of a fuzzer's artifact in an ordinary build). */
static int replay(int argc, char **argv)
{
    for (int i = 2; i < argc; i++) {
        size_t n;
        char *b = vlt_read_file(argv[i], &n);
        if (!b) {
            perror(argv[i]);
            return 1;
        }
        fprintf(stderr, "%s: %zu bytes\n", argv[i], n);
        if (strcmp(argv[1], "api") == 0)
            vfz_api((const uint8_t *)b, n);
        else
            vfz_load((const uint8_t *)b, n);
        free(b);
    }
    return 0;
}

int main(int argc, char **argv)
{
    vfz_init();
    if (argc > 2)
        return replay(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seeds),
        cmocka_unit_test(test_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
