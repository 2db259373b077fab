/*
 * fast.h - the commonest object program in a form the renderer can run
 * without the evaluator (prefix vlp_fast_): one dataset, transfer
 * functions of it, constants, and the dataset's own gradient as the
 * normal.  Made when the object closes (vlp_analyse), read-only after.
 *
 * Every field of such a program is a function of one number, the
 * dataset's (normalised) value v at the sample: a constant, v itself, or a
 * transfer function of another such function.  These functions are the
 * nodes below; the normal, when there is one, is the dataset's gradient,
 * which the renderer takes from the voxels.  A grid of macro cells bounds
 * the opacity over each block of cells, so that the renderer can leap
 * over transparent space and, for MIP, over blocks that cannot beat the
 * running maximum; a bit per cell marks cells no visible sample lies in.
 */
#ifndef VLP_FAST_H
#define VLP_FAST_H

#include <stddef.h>
#include <stdint.h>
#include "model/program.h"

#define VLP_FAST_NODES 32           /* node functions a fast program may hold */
#define VLP_FAST_BLOCK_SHIFT 3      /* macro cells of 8 cells a side (4 ran MIP 11% slower) */
#define VLP_FAST_BLOCK (1 << VLP_FAST_BLOCK_SHIFT)   /* cells per side of a macro cell */
#define VLP_FAST_LEVELS 8           /* opacity levels of the MIP leap tables */
#define VLP_FAST_GAPS 4             /* transparent intervals of the opacity kept */
#define VLP_FAST_FINE 2             /* cells per side of the fine grid */
#define VLP_FAST_PAD 4              /* bytes after the voxel copy (4-byte reads) */

enum { VLP_FN_CONST, VLP_FN_VALUE, VLP_FN_MAP };

typedef struct vlp_fnode {
    int kind;                       /* VLP_FN_* */
    int src;                        /* MAP: node of the input (an earlier node) */
    double c;                       /* CONST */
    const vls_mapping *map;         /* MAP */
    int j;                          /* MAP: 0-based component */
} vlp_fnode;

typedef struct vlp_fast {
    const vld_dataset *ds;
    int dim[3];                     /* voxels per axis */
    int nn;                         /* nearest neighbour (else trilinear) */
    const uint8_t *u8;              /* uint8 data: the channel, x fastest, at least
                                       VLP_FAST_PAD bytes readable after it: the
                                       dataset's own values when they are one channel
                                       with that pad (model/fast.c), else u8_own */
    uint8_t *u8_own;                /* the copy of the channel, or NULL */
    float *f32;                     /* other data: a float copy less base */
    ptrdiff_t st[3];                /* strides of u8 or f32, in elements: 1, X, X Y */
    double va, vb;                  /* v = va + vb * (voxel as stored) */
    double base;                    /* subtracted from the voxels in the float copy */
    double smin, smax;              /* range of the stored voxels (finite ones) */
    double gscale;                  /* twice the central difference of the stored
                                       voxels -> d v / d voxel (vlFlipNormal's sign
                                       included); 0: no normal */
    int n_nodes;
    vlp_fnode nodes[VLP_FAST_NODES];
    int field[VLS_NFIELDS];         /* node of each field */
    int bdim[3];                    /* macro cells per axis */
    double *bmax;                   /* greatest opacity a sample in the block may have */
    size_t n_blocks;                /* blocks whose bmax is > 0 */
    /* MIP: level l's table is the chessboard distance to the nearest
     * block whose bmax exceeds lthr[l] (255 at most): while the maximum so
     * far is >= lthr[l], every block nearer is skipped; level 0 is leap */
    double lthr[VLP_FAST_LEVELS];
    uint8_t *lleap[VLP_FAST_LEVELS];
    uint8_t *leap;                  /* r > 0: every block within r - 1 of this one is
                                       transparent (r clamped to 255); 0: not transparent */
    int n_gap;                      /* -1: unknown; else closed intervals of v where the */
    double gap_lo[VLP_FAST_GAPS];   /* opacity is <= 0, ends included (the widest, when
                                       there are more) */
    double gap_hi[VLP_FAST_GAPS];
    int mono;                       /* the opacity never decreases as v grows */
    int rises;                      /* mono, and no two of the data's values with an
                                       opacity > 0 have the same one (model/fast.c) */
    int cdim[3];                    /* cells per axis (n - 1; 1 when n = 1) */
    uint8_t *cellmax;               /* MIP on uint8 data whose opacity rises (vb > 0): per
                                       cell (at its first voxel's index, x fastest) the
                                       greatest of its eight voxels, the last voxel of an
                                       axis its own upper neighbour; VLP_FAST_PAD bytes
                                       after; else NULL */
    uint8_t *clear;                 /* bit per cell (x fastest): no sample in the cell is
                                       visible, its voxels' values all lying in a gap;
                                       NULL when n_gap is -1 */
    int fdim[3];                    /* with clear: the fine grid's size */
    uint8_t *fine;                  /* with clear: per VLP_FAST_FINE^3 cells (x fastest),
                                       1 when one of them is not clear (the view map's
                                       finer bound: render/fast.c) */
    size_t n_fine;                  /* its units that are 1 */
    /* The units of the renderer's view map (the fine grid's with it, else
     * the blocks), udim per axis, as rows of bits, 1 where the unit is not
     * empty, one row after another: along x (urow[0], row y + Y z) and
     * along y (urow[1], row x + X z); unit i of row o is bit o udim[r] + i
     * (bit b: word b / 64's bit b % 64).  NULL when memory ran out (the
     * renderer makes no map then). */
    int udim[3];
    uint64_t *urow[2];
    uint32_t *uslab[3];             /* per axis a, how many of the units u with u[a]
                                       = s are not empty, s < udim[a] (one array,
                                       uslab[0]'s; NULL with urow) */
} vlp_fast;

/* VL_NOFAST (tests): "simd" leaves the fast path without its scans, SSE2
 * placing and shading in fours, "map" without its view map
 * (render/fast.c), "solo" sends a lone fast object's primary rays through
 * the streams (render/trace.c's shortcut off), any other value but "0"
 * turns it off.  Whether it says `what` ("simd", "map", "solo"), or with
 * NULL whether it turns the fast path off. */
int vlp_nofast(const char *what);

/* The fast form of top-level object o's program, or NULL when the program
 * is not of that shape, VL_NOFAST is set, or memory runs out (the general
 * evaluator serves then: the image is the same).  Called by vlp_analyse on
 * the user's thread. */
vlp_fast *vlp_fast_build(const vls_object *o);
void vlp_fast_free(vlp_fast *f);

/* Value of node k at dataset value v. */
double vlp_fast_node(const vlp_fast *f, int k, double v);

/* Whether cell c (its index, x fastest) of f's clear bits is clear. */
static inline int vlp_cell_clear(const vlp_fast *f, size_t c)
{
    return f->clear[c >> 3] >> (c & 7) & 1;
}

#endif
