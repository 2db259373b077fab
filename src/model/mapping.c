/*
 * mapping.c - transfer functions (vlMapping, vlMap): building a sorted
 * table from the user's records and evaluating one output component.
 *
 * A mapping holds n knots x_1 < ... < x_n, each with a k-vector v_i.
 * Component j of the output at input x:
 *
 *   VL_RAMP (linear ramp):  v_1 for x <= x_1, v_n for x >= x_n, and between
 *     two knots the linear interpolation x_i <= x < x_{i+1}:
 *     v_i + (x - x_i) / (x_{i+1} - x_i) (v_{i+1} - v_i).
 *   VL_LOOKUP (lookup table): the knots cut the line into n + 1 ranges
 *     (-inf, x_1), [x_1, x_2), ..., [x_{n-1}, x_n), [x_n, inf); range
 *     [x_i, x_{i+1}) gives v_i, [x_n, inf) gives v_n and (-inf, x_1) the
 *     implicit zero vector (the chapter's "neatness" rule).
 *
 * The user's records come in any order and are sorted here; each x must
 * be finite and differ from every other (0 and -0 are the same input).
 * A NaN input lies in no range and gives 0 for both types.  Knots are
 * found by counting the records at or below x in a short mapping (up to
 * VLP_MAP_COUNT), else by binary search (256-entry tables are common);
 * nothing is allocated per call.  The evaluation itself is vlp_map_value (eval.h),
 * inline so that the renderer's fast path runs the same arithmetic.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/eval.h"
#include "model/sweep.h"

/* A record's key for sorting: its x and where it sits in the user's data. */
typedef struct knot { double x; int rec; } knot;

static int knot_cmp(const void *a, const void *b)
{
    const knot *p = a, *q = b;
    return (p->x > q->x) - (p->x < q->x);
}

vlenum vlp_mapping_make(vlenum type, int k, int n, const double *data, vls_mapping **out)
{
    if ((type != VL_LOOKUP && type != VL_RAMP) || k < 1 || n < 1 || !data)
        return ERR_BADPARAMS;
    size_t nv, stride = (size_t)k + 1;
    if (!vl_mul_size((size_t)n, (size_t)k, &nv) || !vl_mul_size(nv, sizeof(double), &nv))
        return ERR_INSUFFICIENTMEMORY;
    for (int i = 0; i < n; i++)
        if (!isfinite(data[(size_t)i * stride]))
            return ERR_BADPARAMS;

    vlenum err = ERR_INSUFFICIENTMEMORY;
    knot *order = vl_malloc((size_t)n * sizeof *order);
    vls_mapping *m = vl_calloc(1, sizeof *m);
    double *xs = vl_malloc((size_t)n * sizeof *xs);
    double *v = vl_malloc(nv);
    if (!order || !m || !xs || !v)
        goto done;
    for (int i = 0; i < n; i++)
        order[i] = (knot){data[(size_t)i * stride], i};
    qsort(order, (size_t)n, sizeof *order, knot_cmp);
    err = ERR_BADPARAMS;
    for (int i = 1; i < n; i++)
        if (order[i].x == order[i - 1].x)
            goto done;
    for (int i = 0; i < n; i++) {
        xs[i] = order[i].x;
        memcpy(v + (size_t)i * k, data + (size_t)order[i].rec * stride + 1, (size_t)k * sizeof *v);
    }
    *m = (vls_mapping){type, k, n, xs, v};
    *out = m;
    m = NULL, xs = v = NULL;
    err = ERR_OK;
done:
    vl_free(order);
    vl_free(m);
    vl_free(xs);
    vl_free(v);
    return err;
}
