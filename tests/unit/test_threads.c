/*
 * test_threads.c - vl_parallel_for (util/threads.c) and its pool of kept
 * threads: every item runs once for any thread count, a loop's helper is
 * the same thread from loop to loop, loops follow one another without a
 * lost wake-up, with and without vl_pool_ready before them and whether
 * the helper is awake or asleep, a loop inside an item runs (on its
 * caller) instead of waiting for the pool it is in, and a child of fork()
 * gets threads of its own.  vl_close_later closes every descriptor it is
 * given, more than it keeps waiting too, and in a child of fork().  Also
 * built with ThreadSanitizer (make check-tsan), which leaves the forks
 * out.
 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"
#include "util/util.h"

#define ITEMS 1000

typedef struct counts {
    atomic_int ran[ITEMS];
} counts;

static void count_item(void *ctx, int item)
{
    counts *c = ctx;
    atomic_fetch_add(&c->ran[item], 1);
}

/* Each of n items run exactly once by a loop on `threads` threads. */
static int once_each(int n, int threads)
{
    static counts c;
    for (int i = 0; i < ITEMS; i++)
        atomic_store(&c.ran[i], 0);
    vl_parallel_for(n, threads, count_item, &c);
    for (int i = 0; i < ITEMS; i++)
        if (atomic_load(&c.ran[i]) != (i < n))
            return 0;
    return 1;
}

static void test_every_item_once(void **state)
{
    (void)state;
    for (int threads = 1; threads <= 5; threads++) {
        assert_true(once_each(ITEMS, threads));
        assert_true(once_each(3, threads));   /* fewer items than threads */
        assert_true(once_each(0, threads));
    }
    assert_true(once_each(ITEMS, 300));   /* past the pool's limit */
}

#define SLOW 40

/* A number for the calling thread, given at its first call: a thread
 * started anew gets a new one, even where the system reuses its handle. */
static int thread_number(void)
{
    static atomic_int last;
    static _Thread_local int mine;
    if (!mine)
        mine = atomic_fetch_add(&last, 1) + 1;
    return mine;
}

/* The thread that ran each of SLOW items, each taking 5 ms: long enough
 * for a woken thread to take some. */
static void who_item(void *ctx, int item)
{
    ((int *)ctx)[item] = thread_number();
    nanosleep(&(struct timespec){0, 5000000}, NULL);
}

/* Threads of two loops: the items of each ran on the caller and on one
 * other thread, the same other thread both times (the pool keeps it). */
static void test_threads_are_kept(void **state)
{
    (void)state;
    int me = thread_number(), other[2] = {me, me};
    for (int loop = 0; loop < 2; loop++) {
        int who[SLOW];
        vl_parallel_for(SLOW, 2, who_item, who);
        for (int i = 0; i < SLOW; i++) {
            if (who[i] == me)
                continue;
            if (other[loop] == me)
                other[loop] = who[i];
            assert_int_equal(who[i], other[loop]);   /* two threads, no more */
        }
        assert_int_not_equal(other[loop], me);
    }
    assert_int_equal(other[0], other[1]);
}

static void test_loops_back_to_back(void **state)
{
    (void)state;
    for (int k = 0; k < 2000; k++)
        assert_true(once_each(1 + k % 7, 2 + k % 3));
}

/* Loops after vl_pool_ready at once (the helper woken, spinning), long
 * after it (asleep again: woken by the loop), back to back with pokes
 * between them, and pokes with no loop after; and the helper still takes
 * items of a slow loop after a poke. */
static void test_pool_ready(void **state)
{
    (void)state;
    for (int k = 0; k < 200; k++) {
        vl_pool_ready();
        if (k % 3)
            vl_pool_ready();
        if (k % 50 == 7)
            nanosleep(&(struct timespec){0, 2000000}, NULL);   /* past the spin: asleep */
        if (k % 5)
            assert_true(once_each(1 + k % 11, 2 + k % 2));
    }
    vl_pool_ready();
    nanosleep(&(struct timespec){0, 2000000}, NULL);
    int me = thread_number(), who[SLOW], others = 0;
    vl_parallel_for(SLOW, 2, who_item, who);
    for (int i = 0; i < SLOW; i++)
        others += who[i] != me;
    assert_true(others > 0);
}

typedef struct nest {
    atomic_int inner[8];
} nest;

static void inner_item(void *ctx, int item)
{
    atomic_fetch_add(&((atomic_int *)ctx)[item], 1);
}

static void outer_item(void *ctx, int item)
{
    nest *n = ctx;
    atomic_int local[4] = {0};
    vl_parallel_for(4, 4, inner_item, local);   /* the pool is busy: on this thread */
    int ok = 1;
    for (int i = 0; i < 4; i++)
        ok &= atomic_load(&local[i]) == 1;
    atomic_store(&n->inner[item], ok);
}

static void test_loop_inside_a_loop(void **state)
{
    (void)state;
    static nest n;
    vl_parallel_for(8, 3, outer_item, &n);
    for (int i = 0; i < 8; i++)
        assert_int_equal(atomic_load(&n.inner[i]), 1);
}

static void test_fork_child_has_threads(void **state)
{
    (void)state;
#if defined(__SANITIZE_THREAD__)
    skip();   /* ThreadSanitizer ends a child of a threaded fork that starts threads */
#endif
    assert_true(once_each(ITEMS, 2));   /* the pool has a thread now */
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        alarm(20);   /* a child waiting on its parent's threads would hang: fail instead */
        _exit(once_each(ITEMS, 2) && once_each(ITEMS, 4) ? 0 : 1);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
}

/* Hand n descriptors of /dev/null to vl_close_later; 1 when all of them
 * are closed once vl_close_wait returns (within twenty seconds, or the
 * alarm ends the test). */
static int closes_all(int n)
{
    int fd[200];
    for (int i = 0; i < n; i++)
        if ((fd[i] = open("/dev/null", O_RDONLY | O_CLOEXEC)) < 0)
            return 0;
    for (int i = 0; i < n; i++)
        vl_close_later(fd[i]);
    alarm(20);
    vl_close_wait();
    alarm(0);
    int open_ = 0;   /* nothing else opens descriptors meanwhile: the numbers stay theirs */
    for (int i = 0; i < n; i++)
        open_ += fcntl(fd[i], F_GETFD) != -1 || errno != EBADF;
    return !open_;
}

static void test_close_later(void **state)
{
    (void)state;
    assert_true(closes_all(1));
    assert_true(closes_all(200));   /* more than wait at once: the rest closed at once */
}

static void test_fork_child_closes(void **state)
{
    (void)state;
#if defined(__SANITIZE_THREAD__)
    skip();
#endif
    assert_true(closes_all(3));   /* the closer runs in the parent */
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0)
        _exit(closes_all(3) ? 0 : 1);   /* its own closer: waiting on the parent's would hang */
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_item_once),
        cmocka_unit_test(test_threads_are_kept),
        cmocka_unit_test(test_loops_back_to_back),
        cmocka_unit_test(test_pool_ready),
        cmocka_unit_test(test_loop_inside_a_loop),
        cmocka_unit_test(test_fork_child_has_threads),
        cmocka_unit_test(test_close_later),
        cmocka_unit_test(test_fork_child_closes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
