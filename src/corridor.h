/* Per-point halfspace corridors: for each constrained point k (shooting nodes and
   RK4 substep points, numbered by the NLP), halfspaces a . p <= b in the north-east
   plane, already shrunk by the clearance, valid inside a trust region around the
   warm-start point. */
#ifndef SK_CORRIDOR_H
#define SK_CORRIDOR_H
#include "edge_index.h"

typedef struct sk_corridor {
    int npts;            /* constrained points */
    int *hs_start;       /* npts+1: halfspaces of point k are hs_start[k] .. hs_start[k+1]-1 */
    double *a;           /* 2 per halfspace (north, east components, unit normal) */
    double *b;           /* 1 per halfspace */
    int nhs;
} sk_corridor;

/* Builds corridors around the guess points pts[0..npts-1] (the warm start at each
   constrained point) with at most max_hs_per_pt halfspaces each. */
skerry_status sk_corridor_build(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                int npts, double clearance_m, double trust_m,
                                int max_hs_per_pt, sk_arena *a);
#endif
