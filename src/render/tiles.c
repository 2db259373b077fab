/*
 * tiles.c - the tile queue that spreads a render over every core, and the
 * progress bar.
 *
 * Design:
 *  1. A job's pixel rectangle is cut into VLR_TILE_W x VLR_TILE_H tiles,
 *     numbered row by row (the last row and column may be smaller).
 *  2. One atomic counter hands out tile numbers: a worker takes the next
 *     number, renders that tile, and comes back until the numbers run out.
 *     Workers write disjoint pixels, so nothing is locked per pixel or per
 *     sample; the only lock guards the progress bar and is only tried.
 *  3. Workers: vl_thread_count() of them (VL_THREADS, else the online
 *     cores), never more than there are tiles, run as the items of one
 *     vl_parallel_for (util/threads.c: the calling thread and the pool's).
 *     A worker that gets no thread of its own runs after another one
 *     ends, and finds the tiles taken.
 *  4. Determinism: a pixel's value depends on nothing but the pixel (each
 *     ray is traced alone, sub-samples are averaged in a fixed order), so
 *     the image is the same for every thread count and schedule.
 *  5. Memory: each worker allocates its scratch (vlr_worker_init) once,
 *     before its first tile; a worker that cannot takes no tiles.  Tiles
 *     left undone at the end make the job fail (ERR_INSUFFICIENTMEMORY).
 *  6. User callbacks run on the workers; the evaluator keeps its state in
 *     the sample (eval.h), so a worker has nothing of it to release.
 *  7. Progress: when stderr is a terminal and the job has run for over a
 *     second, the worker that finishes a tile redraws the bar (at most
 *     every 0.2 s, if nobody else is drawing it): done fraction, elapsed
 *     time and the estimate of the time left (elapsed x left / done).
 */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

#include "render/trace.h"

/* 64 x 16 pixels: a tile's row is whole cache lines (three of 8-bit RGB,
 * four of RGBA, ...) where the image's rows are (render.c aligns the
 * image; its rows start on lines when a row is whole lines, as at 512
 * pixels), so two workers write no line both; else only the lines at
 * a tile row's ends are shared.  A tile's rays still lie close together.
 * (64 x 4, as was: on two threads DVR 256^2 2.3% and 512^2 1.8% slower,
 * on one as fast; 64 x 32: 256^2 slower again, its 32 tiles too few to
 * share evenly.) */
#define VLR_TILE_W 64
#define VLR_TILE_H 16
#define VLR_BAR 30

typedef struct queue {
    const vlr_job *job;
    int tx, n;                    /* tiles per row, tiles */
    atomic_int next, done;
    int tty;
    double start, drawn;          /* monotonic seconds: job start, last redraw */
    int shown;                    /* the bar was drawn */
    pthread_mutex_t bar;
} queue;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Redraw the bar if it is due (any worker; the lock is only tried). */
static void progress(queue *q, int done)
{
    if (!q->tty || pthread_mutex_trylock(&q->bar) != 0)
        return;
    double t = now(), el = t - q->start;
    if (el > 1 && (t - q->drawn >= 0.2 || done == q->n)) {
        int fill = (int)((double)VLR_BAR * done / q->n);
        char bar[VLR_BAR + 1];
        for (int i = 0; i < VLR_BAR; i++)
            bar[i] = i < fill ? '#' : '.';
        bar[VLR_BAR] = 0;
        fprintf(stderr, "\rvlib: %s [%s] %3d%%  %.1f s, %.1f s left ", q->job->what, bar,
                100 * done / q->n, el, el * (q->n - done) / (done > 0 ? done : 1));
        fflush(stderr);
        q->drawn = t;
        q->shown = 1;
    }
    pthread_mutex_unlock(&q->bar);
}

/* One worker (any item: each takes tiles until none are left). */
static void work(void *arg, int item)
{
    queue *q = arg;
    (void)item;
    const vlr_job *j = q->job;
    vlr_worker w;
    if (vlr_worker_init(&w, j->c)) {
        for (;;) {
            int k = atomic_fetch_add(&q->next, 1);
            if (k >= q->n)
                break;
            int x0 = j->x0 + (k % q->tx) * VLR_TILE_W, y0 = j->y0 + (k / q->tx) * VLR_TILE_H;
            int x1 = x0 + VLR_TILE_W < j->x1 ? x0 + VLR_TILE_W : j->x1;
            int y1 = y0 + VLR_TILE_H < j->y1 ? y0 + VLR_TILE_H : j->y1;
            j->tile(j->arg, &w, x0, y0, x1, y1);
            progress(q, atomic_fetch_add(&q->done, 1) + 1);
        }
        vlr_worker_free(&w);
    }
}

vlenum vlr_run(const vlr_job *job)
{
    if (job->x1 <= job->x0 || job->y1 <= job->y0)
        return ERR_OK;
    queue q = {.job = job};
    q.tx = (job->x1 - job->x0 + VLR_TILE_W - 1) / VLR_TILE_W;
    q.n = q.tx * ((job->y1 - job->y0 + VLR_TILE_H - 1) / VLR_TILE_H);
    atomic_init(&q.next, 0);
    atomic_init(&q.done, 0);
    q.tty = isatty(STDERR_FILENO);
    q.start = q.drawn = now();
    pthread_mutex_init(&q.bar, NULL);

    int threads = vl_thread_count();
    vl_parallel_for(threads < q.n ? threads : q.n, threads, work, &q);
    if (q.shown)
        fputc('\n', stderr);
    pthread_mutex_destroy(&q.bar);
    return atomic_load(&q.done) == q.n ? ERR_OK : ERR_INSUFFICIENTMEMORY;
}
