/*
 * util.h - what every module shares: allocation (one wrapper, with a test
 * hook that fails the N-th allocation), vectors and affine matrices.
 * Prefix vl_.  Thread-safe.
 */
#ifndef VL_UTIL_H
#define VL_UTIL_H

#include <math.h>
#include <stddef.h>
#include "vlib.h"

/* ---- allocation ----------------------------------------------------------
 * Every allocation of the library goes through these.  They return NULL on
 * failure (the caller reports ERR_INSUFFICIENTMEMORY); vl_alloc_fail_at(n)
 * makes the n-th allocation from now on fail (0: never), for fault tests. */
void *vl_malloc(size_t size);
void *vl_calloc(size_t count, size_t size);
#define VL_CACHE_LINE 64
/* vl_calloc in whole cache lines of its own (VL_CACHE_LINE bytes,
 * aligned): for what the render workers write while others read what
 * lies near (their scratch, the image), so that no line is both written
 * and shared (false sharing).  vl_free frees it. */
void *vl_calloc_lines(size_t count, size_t size);
/* The same, not zeroed: for what its writers fill whole (the image, whose
 * zeroing would be a serial pass of its size before the parallel one). */
void *vl_malloc_lines(size_t count, size_t size);
void *vl_realloc(void *ptr, size_t size);
void vl_free(void *ptr);
char *vl_strdup(const char *s);
void vl_alloc_fail_at(long n);
long vl_alloc_count(void);         /* allocations made so far (tests) */
/* count * size without overflow: 0 and *out untouched when it overflows */
int vl_mul_size(size_t a, size_t b, size_t *out);

/* Grow a dynamic array *items of *n elements (capacity *cap) by one slot;
 * returns the new slot (zeroed) or NULL when memory runs out. */
void *vl_array_push(void **items, int *n, int *cap, size_t size);
#define VL_PUSH(arr, n, cap) vl_array_push((void **)&(arr), &(n), &(cap), sizeof *(arr))

/* ---- vectors ------------------------------------------------------------ */
static inline void vl_v3_set(double r[3], double x, double y, double z) { r[0] = x; r[1] = y; r[2] = z; }
static inline void vl_v3_copy(double r[3], const double a[3]) { r[0] = a[0]; r[1] = a[1]; r[2] = a[2]; }
static inline double vl_v3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void vl_v3_sub(double r[3], const double a[3], const double b[3]) { r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2]; }
static inline void vl_v3_add(double r[3], const double a[3], const double b[3]) { r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2]; }
static inline void vl_v3_scale(double r[3], const double a[3], double s) { r[0] = a[0] * s; r[1] = a[1] * s; r[2] = a[2] * s; }
static inline void vl_v3_madd(double r[3], const double a[3], const double b[3], double s) { r[0] = a[0] + b[0] * s; r[1] = a[1] + b[1] * s; r[2] = a[2] + b[2] * s; }
void vl_v3_cross(double r[3], const double a[3], const double b[3]);
double vl_v3_len(const double a[3]);
/* Whether every component of a is finite. */
static inline int vl_v3_finite(const double a[3])
{
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}
/* normalise a in place; returns its former length (0: left as it was) */
double vl_v3_normalize(double a[3]);

/* ---- affine matrices (row-major 4x4, column vectors: p' = M p) ---------- */
typedef struct vl_mat4 { double m[4][4]; } vl_mat4;

void vl_mat_identity(vl_mat4 *r);
void vl_mat_mul(vl_mat4 *r, const vl_mat4 *a, const vl_mat4 *b); /* r = a b */
int vl_mat_invert(vl_mat4 *r, const vl_mat4 *a);                 /* 0: singular */
/* a p and a d (no translation); r may be p or d.  Inline: every sample
 * of the general evaluator and every ray's clip take them. */
static inline void vl_mat_point(double r[3], const vl_mat4 *a, const double p[3])
{
    double t[3];
    for (int i = 0; i < 3; i++)
        t[i] = a->m[i][0] * p[0] + a->m[i][1] * p[1] + a->m[i][2] * p[2] + a->m[i][3];
    vl_v3_copy(r, t);
}
static inline void vl_mat_dir(double r[3], const vl_mat4 *a, const double d[3])
{
    double t[3];
    for (int i = 0; i < 3; i++)
        t[i] = a->m[i][0] * d[0] + a->m[i][1] * d[1] + a->m[i][2] * d[2];
    vl_v3_copy(r, t);
}
/* r = transpose of the upper 3x3 of a, applied to d (normals through M^-1) */
void vl_mat_dir_t(double r[3], const vl_mat4 *a, const double d[3]);
void vl_mat_scale(vl_mat4 *r, double x, double y, double z);
void vl_mat_translate(vl_mat4 *r, double x, double y, double z);
void vl_mat_rotate(vl_mat4 *r, int axis, double degrees);  /* axis 0 x, 1 y, 2 z */
/* box [lo,hi] through a, bounded again: the world box of a transformed box */
void vl_mat_box(double lo_out[3], double hi_out[3], const vl_mat4 *a,
                const double lo[3], const double hi[3]);

/* ---- threads ------------------------------------------------------------ */
/* Worker threads to use: VL_THREADS if set (>= 1), else the online cores. */
int vl_thread_count(void);
/* Run fn(ctx, item) for item 0..n-1 on up to `threads` threads, the
 * calling thread among them (threads.c's pool gives the others); items are
 * handed out in order through an atomic counter.  Fewer threads, down to
 * the caller alone, when no more can be had: a loop inside an item, or
 * while another thread's loop runs, runs on its caller alone.  So an item
 * must never wait for another. */
void vl_parallel_for(int n, int threads, void (*fn)(void *ctx, int item), void *ctx);
/* Loops are coming: wake the pool's threads now (they stay awake a
 * while), so that the first loop does not wait for them to wake. */
void vl_pool_ready(void);
/* Close descriptor fd soon, on a helper thread (threads.c), so that the
 * caller does not wait for what the close frees; at once when no helper
 * can run. */
void vl_close_later(int fd);
/* Return once every descriptor handed to vl_close_later is closed: for a
 * caller that counts descriptors (the tests), as the closes may lag far
 * behind where freeing a file is slow. */
void vl_close_wait(void);

static inline double vl_clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

#endif
