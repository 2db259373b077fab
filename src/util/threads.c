/*
 * threads.c - the work queue every parallel loop of vlib uses (render
 * tiles, voxelisation slabs, an object's preparation): items handed out in
 * order through one atomic counter to a set of workers, the calling thread
 * among them.  Which worker takes an item never changes what the item
 * computes, so results do not depend on the thread count.
 *
 * The workers besides the caller come from a pool: threads started when a
 * loop first asks for them and kept, each asleep until the next loop.  A
 * render runs two loops a frame (the view map, the tiles); an empty
 * two-thread loop cost 50 us when it started and joined its thread, and
 * costs 20 us from the pool (waking a waiting thread).  (Tried: threads
 * and callers spinning 100 us before they sleep, so that a loop soon
 * after another finds its helper awake: DVR 256^2 1.4% faster on two
 * threads, 512^2 no faster, as a frame's first loop comes long after the
 * last one and still waits 35 us for its helper; not worth the spinning.)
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
#include <unistd.h>

#include "util/util.h"

#define VL_MAX_THREADS 256

int vl_thread_count(void)
{
    const char *e = getenv("VL_THREADS");
    if (e && *e) {
        int n = atoi(e);
        if (n >= 1)
            return n > VL_MAX_THREADS ? VL_MAX_THREADS : n;
    }
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > VL_MAX_THREADS ? VL_MAX_THREADS : (int)n;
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
 * guards the rest.  Thread i (1 .. size) waits on its own slot, so a loop
 * wakes only the threads it asks for: it raises their slots' go. */
typedef struct slot {
    pthread_cond_t wake;
    unsigned go, seen;            /* loops offered to the thread, loops it took */
} slot;

static struct {
    pthread_mutex_t use, lock;
    pthread_cond_t idle;          /* busy fell to 0 */
    int size, busy;
    loop *l;
    slot s[VL_MAX_THREADS];
    pthread_once_t once;
} pool = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER,
          .once = PTHREAD_ONCE_INIT};

static void *pool_thread(void *arg)
{
    slot *s = arg;
    pthread_mutex_lock(&pool.lock);
    for (;;) {
        while (s->go == s->seen)
            pthread_cond_wait(&s->wake, &pool.lock);
        s->seen = s->go;
        loop *l = pool.l;
        pthread_mutex_unlock(&pool.lock);
        run(l);
        pthread_mutex_lock(&pool.lock);
        if (--pool.busy == 0)
            pthread_cond_signal(&pool.idle);
    }
    return NULL;
}

/* fork() copies only the calling thread: the child's pool is empty. */
static void pool_after_fork(void)
{
    pool.use = (pthread_mutex_t)PTHREAD_MUTEX_INITIALIZER;
    pool.lock = (pthread_mutex_t)PTHREAD_MUTEX_INITIALIZER;
    pool.idle = (pthread_cond_t)PTHREAD_COND_INITIALIZER;
    pool.size = pool.busy = 0;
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
        s->go = s->seen = 0;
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
    pool.busy = threads - 1 < pool.size ? threads - 1 : pool.size;
    int helpers = pool.busy;
    for (int i = 1; i <= helpers; i++)
        pool.s[i].go++;
    pthread_mutex_unlock(&pool.lock);
    for (int i = 1; i <= helpers; i++)   /* after the unlock: a woken thread need not wait for it */
        pthread_cond_signal(&pool.s[i].wake);
    run(&l);
    pthread_mutex_lock(&pool.lock);
    while (pool.busy > 0)
        pthread_cond_wait(&pool.idle, &pool.lock);
    pthread_mutex_unlock(&pool.lock);
    pthread_mutex_unlock(&pool.use);
}

/* ---- the closer ---------------------------------------------------------- */

#define CLOSER_MAX 64   /* waiting at most; past that the caller closes */

static struct {
    pthread_mutex_t lock;
    pthread_cond_t wake;
    int fd[CLOSER_MAX], n;
    int started;                  /* the thread runs in this process */
    pthread_once_t once;
} closer = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, .once = PTHREAD_ONCE_INIT};

static void *closer_thread(void *arg)
{
    (void)arg;
    pthread_mutex_lock(&closer.lock);
    for (;;) {
        while (!closer.n)
            pthread_cond_wait(&closer.wake, &closer.lock);
        int fd = closer.fd[--closer.n];
        pthread_mutex_unlock(&closer.lock);
        close(fd);
        pthread_mutex_lock(&closer.lock);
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
    closer.n = closer.started = 0;
    closer.lock = (pthread_mutex_t)PTHREAD_MUTEX_INITIALIZER;
    closer.wake = (pthread_cond_t)PTHREAD_COND_INITIALIZER;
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
