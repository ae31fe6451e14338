/* SPDX-License-Identifier: BSD-3-Clause */
/* Spatial index over all map edges (land rings, holes and the boundary): a uniform
   bucket grid, so a query costs about the number of nearby edges.

   Layout: gx x gy square cells of side `cell` from `origin`; cell (i, j) covers
   x in [origin.x + i*cell, origin.x + (i+1)*cell), y likewise, index c = j*gx + i.
   Every edge is listed (CSR) in every cell it touches (conservatively: a hair more).
   Each cell also stores a reference point that lies on no edge and the winding
   numbers of that point (boundary, land), so point-in-water costs only the edges of
   the query point's cell: the winding changes from the reference point to the query
   point by the signed crossings of the segment between them (exact orient2d, with a
   half-open rule for vertices on the segment's line).

   All memory comes from the arena given to sk_edge_index_build; the index keeps a
   pointer to the map, which must outlive it. Queries write only the stamp scratch,
   so one index must not be queried from two threads at once. */
#ifndef SK_EDGE_INDEX_H
#define SK_EDGE_INDEX_H
#include "map.h"

typedef struct sk_edge_index {
    const sk_map *map;
    int ne;                    /* edges */
    int *edge_a, *edge_b;      /* vertex indices of each edge */
    int *edge_ring;            /* ring of each edge */
    int gx, gy;                /* cells */
    double cell;               /* cell size, m */
    sk_vec2 origin;            /* lower-left corner of the grid */
    int *cell_start;           /* CSR: edges of cell c are cell_edges[cell_start[c] .. cell_start[c+1]-1] */
    int *cell_edges;
    /* query scratch: stamp per edge to avoid testing an edge twice */
    unsigned *stamp; unsigned cur;
    /* per-cell reference points for point-in-water */
    sk_vec2 *cell_ref;         /* reference point of each cell (on no edge) */
    int *cell_wl;              /* land winding number at the reference point (number
                                  of land polygons containing it) */
    signed char *cell_wb;      /* boundary winding number at the reference point */
    unsigned char *cell_refok; /* 0: no reference point found in this cell (queries
                                  then walk to the previous cell of the row that has one) */
    double eps;                /* registration slack, m (about 1e-9 of the map size) */
    double inv_cell;           /* 1 / cell */
    unsigned char *sub_side;   /* side raster (sk_edge_index_build_sides; NULL before):
                                  SK_IX_SUB x SK_IX_SUB sub-cells per cell, 2 bits each
                                  (SK_IX_SUB_BYTES bytes a cell, sub-cell q = row *
                                  SK_IX_SUB + column in bits 2(q % 4) of byte q / 4): 0 on
                                  land or outside the boundary, 1 in water, 2 an edge comes
                                  within twice the registration slack, 3 unknown */
} sk_edge_index;

#define SK_IX_SUB 8            /* sub-cells per cell side in the side raster */
#define SK_IX_SUB_BYTES (SK_IX_SUB * SK_IX_SUB / 4)

/* Builds the index over every edge of m (the boundary included). Works on any map
   whose coordinates are finite (validity is not required: sk_map_build itself uses
   it to find self-intersections). Returns SKERRY_E_NOMEM when the arena runs out,
   SKERRY_E_ARG on NULL arguments or an empty map. */
skerry_status sk_edge_index_build(sk_edge_index *ix, const sk_map *m, sk_arena *a);
/* Arena bytes sk_edge_index_build will take for m (exact, including alignment). */
size_t sk_edge_index_bytes(const sk_map *m);
/* Adds the side raster to a built index (for sk_edge_index_quick_side): every sub-cell
   that no edge comes near gets its side, one exact point-in-water test per group of
   such sub-cells joined by sides unless the group touches a done neighbour cell's.
   Costs a clip of every listed edge against the sub-cells its box covers plus those
   tests (timings: docs/benchmarks.md, "Memory"), and sk_edge_index_sides_bytes of the
   arena. SKERRY_E_NOMEM when the arena runs out
   (sub_side stays NULL), SKERRY_E_ARG for a NULL or unbuilt index. */
skerry_status sk_edge_index_build_sides(sk_edge_index *ix, sk_arena *a);
size_t sk_edge_index_sides_bytes(const sk_edge_index *ix);
/* Distance from p to the nearest edge, searched out to max_r (returns max_r if none
   is nearer). */
double sk_edge_index_point_dist(sk_edge_index *ix, sk_vec2 p, double max_r);
/* 1 if the segment [a,b] touches no edge and keeps at least clearance_m from all
   edges (and, with clearance 0, merely does not touch). Does not check which side
   of the coast the segment is on: callers check one endpoint with sk_map_in_water. */
int sk_edge_index_segment_clear(sk_edge_index *ix, sk_vec2 a, sk_vec2 b, double clearance_m);
/* The same query, telling which edge blocks: -1 if [a,b] is clear, an edge that
   blocks it otherwise (the first of hints[0..nhints) that does, else one found by the
   walk), -2 for a non-finite segment or clearance (not clear, no edge). The hints
   change only the cost, not the answer. */
int sk_edge_index_segment_blocker(sk_edge_index *ix, sk_vec2 a, sk_vec2 b, double clearance_m,
                                  const int *hints, int nhints);
/* 1 if p is in water and at least clearance_m from every edge. */
int sk_edge_index_point_free(sk_edge_index *ix, sk_vec2 p, double clearance_m);

/* Fast sk_map_in_water: 1 if p is inside the boundary and outside all land (holes
   are water); 0 otherwise, and 0 for points exactly on an edge (or non-finite).
   Cost: the edges of p's cell. */
int sk_edge_index_point_in_water(sk_edge_index *ix, sk_vec2 p);
/* In water by the winding numbers of a point: inside the boundary, in no land polygon
   (the one definition the queries, the reference points and the raster share). */
static inline int sk_winding_water(int wb, int wl) { return wb != 0 && wl == 0; }

/* The 2-bit code (see sub_side) of sub-cell q of cell c in a side raster */
static inline int sk_edge_index_sub_code(const unsigned char *raster, int c, int q)
{
    return (raster[(size_t)SK_IX_SUB_BYTES * (size_t)c + (size_t)(q >> 2)] >> (2 * (q & 3))) & 3;
}

/* O(1) side test: 1 if p is in water, 0 if on land or outside the boundary, as
   sk_edge_index_point_in_water would say, when p's sub-cell of the side raster is one
   that no map edge comes near (then the whole sub-cell is on one side of every ring),
   or without the raster when p's cell lists no edge; -1 when that does not decide (an
   edge passes near, or p is outside the grid or not finite). Inline: the Voronoi
   builder asks it for every circumcentre. The cell and sub-cell come from a product
   with 1 / cell, so a point within rounding of a side may be taken for the
   neighbour's: still right, since edges are registered in every cell they come within
   the registration slack of, and a sub-cell that an edge comes within twice the slack
   of is not decided; the slack is far above that rounding. */
static inline int sk_edge_index_quick_side(const sk_edge_index *ix, sk_vec2 p)
{
    double fx = (p.x - ix->origin.x) * ix->inv_cell, fy = (p.y - ix->origin.y) * ix->inv_cell;
    int i, j, c;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < (double)ix->gx && fy < (double)ix->gy))
        return -1;                     /* outside the grid, or not finite */
    i = (int)fx;
    j = (int)fy;
    c = j * ix->gx + i;
    if (ix->sub_side) {
        /* the fractions are exact and below 1: sub-cell indices 0 .. SK_IX_SUB - 1 */
        int q = (int)((fy - (double)j) * SK_IX_SUB) * SK_IX_SUB +
                (int)((fx - (double)i) * SK_IX_SUB);
        int s = sk_edge_index_sub_code(ix->sub_side, c, q);
        return s < 2 ? s : -1;
    }
    if (!ix->cell_refok[c] || ix->cell_start[c] != ix->cell_start[c + 1]) return -1;
    /* no edge touches the cell: p is on the reference point's side of every ring */
    return sk_winding_water(ix->cell_wb[c], ix->cell_wl[c]);
}
/* Winding numbers of p: *wb about the boundary ring, *wl summed over land rings and
   holes (= number of land polygons containing p for a valid map). Returns 1, or 0
   if p lies exactly on an edge considered (boundary edges only when boundary_only)
   or is not finite (then *wb, *wl are 0). */
int sk_edge_index_winding(sk_edge_index *ix, sk_vec2 p, int boundary_only, int *wb, int *wl);
/* Calls fn(ctx, e1, e2) once for every pair of distinct edges e1 < e2 listed in a
   common cell (every pair of edges that touch is among them); stops at the first
   nonzero return of fn and returns it, else 0. Uses the stamp scratch. */
int sk_edge_index_pairs(sk_edge_index *ix, int (*fn)(void *ctx, int e1, int e2), void *ctx);

#endif
