/* Spatial index over all map edges (land rings, holes and the boundary): a uniform
   bucket grid, so a query costs about the number of nearby edges. */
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
} sk_edge_index;

skerry_status sk_edge_index_build(sk_edge_index *ix, const sk_map *m, sk_arena *a);
/* Distance from p to the nearest edge, searched out to max_r (returns max_r if none
   is nearer). */
double sk_edge_index_point_dist(sk_edge_index *ix, sk_vec2 p, double max_r);
/* 1 if the segment [a,b] touches no edge and keeps at least clearance_m from all
   edges (and, with clearance 0, merely does not touch). Does not check which side
   of the coast the segment is on: callers check one endpoint with sk_map_in_water. */
int sk_edge_index_segment_clear(sk_edge_index *ix, sk_vec2 a, sk_vec2 b, double clearance_m);
/* 1 if p is in water and at least clearance_m from every edge. */
int sk_edge_index_point_free(sk_edge_index *ix, sk_vec2 p, double clearance_m);

#endif
