/*
 * mpi_test.c - distributed rendering (label mpi): mpi_scene rendered with
 * 1, 2 and 3 processes (vlParallel spawning 0, 1, 2 slaves, and mpirun -np
 * 3) gives byte-identical images, voxelisations and texture maps (how
 * many slaves computed texels is printed: the parent hands out rows as
 * they are asked for, so that depends on timing); a missing slave
 * program or host gives ERR_PVM and a correct image; a slave that dies
 * mid-render gives ERR_PVM from vlEnd and still a correct image; the
 * slaves' nice value is applied.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <dirent.h>

#include "testutil.h"

/* Open MPI as root, more processes than cores, loopback only (the test
 * hosts' other interfaces lead nowhere) */
#define MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " \
                "OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none " \
                "OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo VL_PARALLEL_TIMEOUT=20 VL_DEBUG=1 "

static const char *run(const char *name, const char *how, int tasks, const char *mode)
{
    const char *dir = vlt_path(name);
    char cmd[2048];
    mkdir(dir, 0755);
    snprintf(cmd, sizeof cmd, "%s %s %s %s %d %s > %s/log 2>&1", MPI_ENV, how, MPI_SCENE, dir, tasks, mode, dir);
    int rc = system(cmd);
    if (rc != 0) {
        snprintf(cmd, sizeof cmd, "cat %s/log >&2", dir);
        (void)system(cmd);
    }
    assert_int_equal(rc, 0);
    return dir;
}

static char *file_in(const char *dir, const char *name, size_t *n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *b = vlt_read_file(path, n);
    assert_non_null(b);
    return b;
}

static void same_files(const char *a, const char *b, const char *name)
{
    size_t na, nb;
    char *x = file_in(a, name, &na), *y = file_in(b, name, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(x, y, na);
    free(x);
    free(y);
}

/* Slaves that left a mark in dir (files named prefix-PID). */
static int marks(const char *dir, const char *prefix)
{
    DIR *dd = opendir(dir);
    struct dirent *e;
    int found = 0;
    assert_non_null(dd);
    while ((e = readdir(dd)))
        found += !strncmp(e->d_name, prefix, strlen(prefix));
    closedir(dd);
    return found;
}

static void result_is(const char *dir, const char *want)
{
    char *r = file_in(dir, "result.txt", NULL);
    if (!strstr(r, want))
        fprintf(stderr, "%s: result %s, want %s\n", dir, r, want);
    assert_non_null(strstr(r, want));
    free(r);
}

static const char *reference(void)
{
    static const char *ref;
    if (!ref) {
        ref = strdup(run("one", "", 0, "normal"));
        result_is(ref, "parallel=ERR_OK end=ERR_OK");
        /* the image is not blank: the ball and the floor are there */
        size_t n;
        unsigned char *px = (unsigned char *)file_in(ref, "image.ppm", &n);
        int lit = 0;
        for (size_t i = n - 64 * 48 * 3; i < n; i++)
            lit += px[i] > 20;
        free(px);
        assert_true(lit > 1000);
    }
    return ref;
}

/* Run MODE with `how` and `tasks` into folder name: it must report
 * `want`, each file of the NULL-terminated list must equal the
 * one-process reference's, and the parent must not have waited out the
 * time limit for a slave's goodbye (a slave that has left is noticed). */
static const char *expect(const char *name, const char *how, int tasks, const char *mode,
                          const char *want, const char *const *files)
{
    const char *ref = reference(), *d = run(name, how, tasks, mode);
    result_is(d, want);
    char *log = file_in(d, "log", NULL);
    if (strstr(log, "did not say goodbye"))
        fprintf(stderr, "%s/log:\n%s", d, log);
    assert_null(strstr(log, "did not say goodbye"));
    free(log);
    for (; *files; files++)
        same_files(ref, d, *files);
    return d;
}

static const char *const all[] = {"image.ppm", "vox.vlb", "tex.pgm", NULL};

static void test_spawned_slaves_identical(void **state)
{
    (void)state;
    for (int tasks = 1; tasks <= 2; tasks++) {
        const char *d = expect(tasks == 1 ? "two" : "three", "", tasks, "normal",
                               "parallel=ERR_OK end=ERR_OK", all);
        print_message("%d slave(s): %d computed texels\n", tasks, marks(d, "tex-"));
    }
}

static void test_mpirun_identical(void **state)
{
    (void)state;
    const char *d = expect("spmd", "mpirun -np 3", 0, "normal", "parallel=ERR_OK end=ERR_OK", all);
    print_message("mpirun -np 3: %d ranks computed texels\n", marks(d, "tex-"));
}

static const char *const pictures[] = {"image.ppm", "tex.pgm", NULL};

static void test_missing_program_and_host(void **state)
{
    (void)state;
    expect("missing", "", 2, "missing", "parallel=ERR_PVM end=ERR_OK", all);
    expect("nohost", "", 1, "nohost", "parallel=ERR_PVM end=ERR_OK", all);
}

static void test_dying_slave(void **state)
{
    (void)state;
    expect("die", "", 2, "die", "parallel=ERR_OK end=ERR_PVM", all);
}

/* A slave that ends holding no work (the parent must not wait on it,
 * nor be taken down with it), and a parent whose voxelisation cannot be
 * written (the image and map after it are made all the same, the slaves
 * still in step with it). */
static void test_idle_death_and_failed_write(void **state)
{
    (void)state;
    expect("idle", "", 2, "idle", "parallel=ERR_OK end=ERR_PVM", all);
    expect("badvox", "", 2, "badvox", "parallel=ERR_OK end=ERR_FILEERROR", pictures);
}

static void test_nice(void **state)
{
    (void)state;
    const char *d = run("nice", "", 2, "nice");
    result_is(d, "parallel=ERR_OK end=ERR_OK");
    DIR *dd = opendir(d);
    struct dirent *e;
    int found = 0;
    assert_non_null(dd);
    while ((e = readdir(dd)))
        if (!strncmp(e->d_name, "nice-", 5)) {
            char *v = file_in(d, e->d_name, NULL);
            assert_int_equal(atoi(v), 7);
            free(v);
            found++;
        }
    closedir(dd);
    assert_int_equal(found, 2);
}

static void test_no_mpi_build(void **state)
{
    (void)state;
    /* a build without MPI: vlParallel gives ERR_PVM, rendering is local */
    const char *d = run("nompi", "", 1, "normal");
    result_is(d, "parallel=ERR_PVM end=ERR_OK");
    same_files(reference(), d, "image.ppm");
}

int main(void)
{
    const struct CMUnitTest with_mpi[] = {
        cmocka_unit_test(test_spawned_slaves_identical),
        cmocka_unit_test(test_mpirun_identical),
        cmocka_unit_test(test_missing_program_and_host),
        cmocka_unit_test(test_dying_slave),
        cmocka_unit_test(test_idle_death_and_failed_write),
        cmocka_unit_test(test_nice),
    };
    const struct CMUnitTest without[] = {
        cmocka_unit_test(test_no_mpi_build),
    };
    if (VLIB_HAVE_MPI_TEST)
        return cmocka_run_group_tests(with_mpi, NULL, NULL);
    return cmocka_run_group_tests(without, NULL, NULL);
}
