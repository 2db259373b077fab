/*
 * threads.c - the work queue every parallel loop of vlib uses (render
 * tiles, voxelisation slabs, an object's preparation): items handed out in
 * order through one atomic counter to a set of workers, the calling thread
 * among them.  Which worker takes an item never changes what the item
 * computes, so results do not depend on the thread count.
 *
 * The workers besides the caller come from a pool: threads started when a
 * loop first asks for them and kept.  A render runs two loops a frame
 * (the view map, the tiles); an empty two-thread loop cost 50 us when it
 * started and joined its thread, and costs 20 us from the pool when its
 * helper sleeps (waking a waiting thread takes 35 us).  So a helper that
 * finds no work looks for the next loop for SPIN_NS before it sleeps, and
 * a caller waiting for its helpers' last items spins as long first; a
 * render calls vl_pool_ready as it starts, as a frame's first loop comes
 * long after the last one.  DVR 256^2 on two threads: 2.109 -> 2.077 ms
 * (the view map's loop 96-100 us -> 60-75 us), 512^2 7.30 -> 7.26 ms.
 *
 * One loop uses the pool at a time.  A loop that finds it in use (a loop
 * inside a worker, or another application thread's loop) runs on its
 * calling thread alone, which computes the same.  The pool's threads
 * block every signal (an application's signals go to its own threads)
 * and stay until the process exits: libvlib.so is never unloaded
 * (-z nodelete).  A child of fork() starts with an empty pool; forking
 * inside a field function or any callback of a render is not supported.
 *
 * Apart from the pool, one more thread, the closer, started at its first
 * use and kept in the same way, closes the descriptors vl_close_later
 * hands it: the last reference to a file whose name is gone frees its
 * blocks as it goes (an image of 0.2 to 0.8 MB replaced on ext4: 0.15 to
 * 0.2 ms, most of its write), which the writer need not wait for
 * (io/atomic.c).
 */
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "util/util.h"

#define VL_MAX_THREADS 256

int vl_thread_count(void)
{
    /* the online cores, asked once: glibc reads them from /sys each time
     * (three system calls; a frame asks four times) */
    static atomic_int cores;
    const char *e = getenv("VL_THREADS");
    if (e && *e) {
        int n = atoi(e);
        if (n >= 1)
            return n > VL_MAX_THREADS ? VL_MAX_THREADS : n;
    }
    int c = atomic_load_explicit(&cores, memory_order_relaxed);
    if (!c) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        c = n < 1 ? 1 : n > VL_MAX_THREADS ? VL_MAX_THREADS : (int)n;
        atomic_store_explicit(&cores, c, memory_order_relaxed);
    }
    return c;
}

typedef struct loop {
    atomic_int next;
    int n;
    void (*fn)(void *ctx, int item);
    void *ctx;
} loop;

static void run(loop *l)
{
    for (;;) {
        int item = atomic_fetch_add(&l->next, 1);
        if (item >= l->n)
            break;
        l->fn(l->ctx, item);
    }
}

/* The pool.  `use` is held by the caller whose loop the pool runs; `lock`
 * guards the rest (go and busy are written under it, and read without it
 * while spinning).  Thread i (1 .. size) waits on its own slot, so a loop
 * wakes only the threads it asks for: it raises their slots' go, and
 * signals those asleep. */
typedef struct slot {
    pthread_cond_t wake;
    atomic_uint go;               /* loops offered to the thread */
    unsigned seen;                /* loops it took */
    unsigned poked;               /* the pool's pokes it has seen */
    int asleep;                   /* waiting on wake */
} slot;

static struct {
    pthread_mutex_t use, lock;
    pthread_cond_t idle;          /* busy fell to 0 */
    int size;
    atomic_uint busy;             /* helpers still in the loop */
    unsigned pokes;               /* vl_pool_ready's calls */
    loop *l;
    slot s[VL_MAX_THREADS];
    pthread_once_t once;
} pool = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER,
          .once = PTHREAD_ONCE_INIT};

/* How long a thread that found no work keeps looking before it sleeps:
 * waking a sleeping thread takes some 35 us, and a DVR 256^2 frame of
 * 2 ms runs two loops, the second some 50 us after the first.  (3 ms,
 * awake from one frame of the benchmark to the next: DVR 256^2 0.7%
 * faster, for a core spun between frames.) */
#define SPIN_NS 100000

static double mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static inline void relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

/* Wait up to SPIN_NS, without the lock, for *x to be v (is 1) or to
 * differ from it (is 0): 1 when it comes to pass. */
static int spin_until(const atomic_uint *x, unsigned v, int is)
{
    double end = mono_ns() + SPIN_NS;
    for (int i = 0;; i++) {
        if ((atomic_load_explicit(x, memory_order_acquire) == v) == is)
            return 1;
        if ((i & 63) == 63 && mono_ns() > end)
            return 0;
        relax();
    }
}

/* Signal the threads 1 .. n whose asleep[i] is set (asleep when a loop or
 * a poke was posted, under the lock; signalled after it, so that a woken
 * thread need not wait for it). */
static void wake_asleep(int n, const int asleep[])
{
    for (int i = 1; i <= n; i++)
        if (asleep[i])
            pthread_cond_signal(&pool.s[i].wake);
}

static void *pool_thread(void *arg)
{
    slot *s = arg;
    pthread_mutex_lock(&pool.lock);
    for (;;) {
        /* asleep until a loop or a poke; after a poke (and after each
         * loop, below) awake for SPIN_NS, taking a loop that comes */
        while (atomic_load(&s->go) == s->seen && s->poked == pool.pokes) {
            s->asleep = 1;
            pthread_cond_wait(&s->wake, &pool.lock);
            s->asleep = 0;
        }
        s->poked = pool.pokes;
        for (;;) {   /* the loops that come while the thread looks */
            if (atomic_load(&s->go) == s->seen) {
                pthread_mutex_unlock(&pool.lock);
                spin_until(&s->go, s->seen, 0);
                pthread_mutex_lock(&pool.lock);
                if (atomic_load(&s->go) == s->seen)
                    break;
            }
            s->seen = atomic_load(&s->go);
            loop *l = pool.l;
            pthread_mutex_unlock(&pool.lock);
            run(l);
            pthread_mutex_lock(&pool.lock);
            if (atomic_fetch_sub(&pool.busy, 1) == 1)
                pthread_cond_signal(&pool.idle);
        }
    }
    return NULL;
}

/* fork() copies only the calling thread: the child's pool is empty. */
static void pool_after_fork(void)
{
    pool.use = (pthread_mutex_t)PTHREAD_MUTEX_INITIALIZER;
    pool.lock = (pthread_mutex_t)PTHREAD_MUTEX_INITIALIZER;
    pool.idle = (pthread_cond_t)PTHREAD_COND_INITIALIZER;
    pool.size = 0;
    atomic_store(&pool.busy, 0);
}

static void pool_register(void) { pthread_atfork(NULL, NULL, pool_after_fork); }

/* Start a detached thread running fn(arg), every signal blocked in it (a
 * thread starts with its creator's mask); 0 when it cannot be started. */
static int spawn(void *(*fn)(void *), void *arg)
{
    pthread_attr_t at;
    if (pthread_attr_init(&at) != 0)
        return 0;
    pthread_attr_setdetachstate(&at, PTHREAD_CREATE_DETACHED);
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    pthread_t t;
    int ok = pthread_create(&t, &at, fn, arg) == 0;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    pthread_attr_destroy(&at);
    return ok;
}

/* Grow the pool towards n threads (lock held); a thread that cannot be
 * started leaves the pool smaller, and its share to the others. */
static void pool_grow(int n)
{
    pthread_once(&pool.once, pool_register);
    while (pool.size < n) {
        slot *s = &pool.s[pool.size + 1];
        atomic_store(&s->go, 0);
        s->seen = 0;
        s->poked = pool.pokes;
        s->asleep = 0;
        if (pthread_cond_init(&s->wake, NULL) != 0)
            break;
        if (!spawn(pool_thread, s)) {
            pthread_cond_destroy(&s->wake);
            break;
        }
        pool.size++;
    }
}

void vl_parallel_for(int n, int threads, void (*fn)(void *ctx, int item), void *ctx)
{
    loop l = {.n = n, .fn = fn, .ctx = ctx};
    atomic_init(&l.next, 0);
    if (threads > n)
        threads = n;
    if (threads < 2 || pthread_mutex_trylock(&pool.use) != 0) {
        run(&l);
        return;
    }
    pthread_mutex_lock(&pool.lock);
    pool_grow(threads - 1 < VL_MAX_THREADS - 1 ? threads - 1 : VL_MAX_THREADS - 1);
    pool.l = &l;
    int helpers = threads - 1 < pool.size ? threads - 1 : pool.size, asleep[VL_MAX_THREADS];
    atomic_store(&pool.busy, (unsigned)helpers);
    for (int i = 1; i <= helpers; i++) {
        asleep[i] = pool.s[i].asleep;
        atomic_fetch_add_explicit(&pool.s[i].go, 1, memory_order_release);
    }
    pthread_mutex_unlock(&pool.lock);
    wake_asleep(helpers, asleep);
    run(&l);
    spin_until(&pool.busy, 0, 1);   /* the helpers' last items: a while before sleeping on idle */
    pthread_mutex_lock(&pool.lock);
    while (atomic_load(&pool.busy) > 0)
        pthread_cond_wait(&pool.idle, &pool.lock);
    pthread_mutex_unlock(&pool.lock);
    pthread_mutex_unlock(&pool.use);
}

void vl_pool_ready(void)
{
    if (vl_thread_count() < 2 || pthread_mutex_trylock(&pool.use) != 0)
        return;
    pthread_mutex_lock(&pool.lock);
    pool.pokes++;
    int n = pool.size, asleep[VL_MAX_THREADS];
    for (int i = 1; i <= n; i++)
        asleep[i] = pool.s[i].asleep;
    pthread_mutex_unlock(&pool.lock);
    wake_asleep(n, asleep);
    pthread_mutex_unlock(&pool.use);
}

/* ---- the closer ---------------------------------------------------------- */

#define CLOSER_MAX 64   /* waiting at most; past that the caller closes */

static struct {
    pthread_mutex_t lock;
    pthread_cond_t wake, idle;    /* a descriptor to close; none left */
    int fd[CLOSER_MAX], n;
    int closing;                  /* one taken off the list, not yet closed */
    int started;                  /* the thread runs in this process */
    pthread_once_t once;
} closer = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, PTHREAD_COND_INITIALIZER,
            .once = PTHREAD_ONCE_INIT};

static void *closer_thread(void *arg)
{
    (void)arg;
    pthread_mutex_lock(&closer.lock);
    for (;;) {
        while (!closer.n)
            pthread_cond_wait(&closer.wake, &closer.lock);
        int fd = closer.fd[--closer.n];
        closer.closing = 1;
        pthread_mutex_unlock(&closer.lock);
        close(fd);
        pthread_mutex_lock(&closer.lock);
        closer.closing = 0;
        if (!closer.n)
            pthread_cond_broadcast(&closer.idle);
    }
    return NULL;
}

/* fork() copies only the calling thread, with the lock held across it (so
 * the list is whole): the child closes its copies of the descriptors
 * waiting and starts its own closer when it needs one. */
static void closer_before_fork(void) { pthread_mutex_lock(&closer.lock); }
static void closer_parent_fork(void) { pthread_mutex_unlock(&closer.lock); }
static void closer_child_fork(void)
{
    for (int i = 0; i < closer.n; i++)
        close(closer.fd[i]);
    closer.n = closer.closing = closer.started = 0;
    closer.lock = (pthread_mutex_t)PTHREAD_MUTEX_INITIALIZER;
    closer.wake = closer.idle = (pthread_cond_t)PTHREAD_COND_INITIALIZER;
}

static void closer_register(void)
{
    pthread_atfork(closer_before_fork, closer_parent_fork, closer_child_fork);
}

void vl_close_later(int fd)
{
    pthread_once(&closer.once, closer_register);
    pthread_mutex_lock(&closer.lock);
    if (!closer.started)
        closer.started = spawn(closer_thread, NULL);
    if (closer.started && closer.n < CLOSER_MAX) {
        closer.fd[closer.n++] = fd;
        pthread_mutex_unlock(&closer.lock);
        pthread_cond_signal(&closer.wake);
        return;
    }
    pthread_mutex_unlock(&closer.lock);
    close(fd);
}

void vl_close_wait(void)
{
    pthread_mutex_lock(&closer.lock);
    while (closer.n || closer.closing)
        pthread_cond_wait(&closer.idle, &closer.lock);
    pthread_mutex_unlock(&closer.lock);
}
