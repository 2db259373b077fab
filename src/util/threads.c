/*
 * threads.c - the work queue every parallel loop of vlib uses (render
 * tiles, voxelisation slabs): items handed out in order through one atomic
 * counter to a fixed set of workers, the calling thread among them.  Which
 * worker takes an item never changes what the item computes, so results do
 * not depend on the thread count.
 */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

#include "util/util.h"

int vl_thread_count(void)
{
    const char *e = getenv("VL_THREADS");
    if (e && *e) {
        int n = atoi(e);
        if (n >= 1)
            return n > 256 ? 256 : n;
    }
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

typedef struct queue {
    atomic_int next;
    int n;
    void (*fn)(void *ctx, int item, int worker);
    void *ctx;
} queue;

typedef struct worker_arg { queue *q; int id; } worker_arg;

static void *work(void *arg)
{
    worker_arg *w = arg;
    for (;;) {
        int item = atomic_fetch_add(&w->q->next, 1);
        if (item >= w->q->n)
            break;
        w->q->fn(w->q->ctx, item, w->id);
    }
    return NULL;
}

int vl_parallel_for(int n, int threads, void (*fn)(void *ctx, int item, int worker), void *ctx)
{
    queue q = {.n = n, .fn = fn, .ctx = ctx};
    atomic_init(&q.next, 0);
    if (threads > n)
        threads = n;
    if (threads < 1)
        threads = 1;
    pthread_t tid[256];
    worker_arg args[256];
    int started = 0;
    for (int i = 1; i < threads; i++) {
        args[i] = (worker_arg){&q, i};
        if (pthread_create(&tid[i], NULL, work, &args[i]) != 0)
            break;
        started = i;
    }
    args[0] = (worker_arg){&q, 0};
    work(&args[0]);
    for (int i = 1; i <= started; i++)
        pthread_join(tid[i], NULL);
    return threads == 1 || started > 0;
}
