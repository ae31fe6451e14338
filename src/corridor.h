/* SPDX-License-Identifier: BSD-3-Clause */
/* Per-point halfspace corridors: for each constrained point k (shooting nodes and
   RK4 substep points, numbered by the NLP), halfspaces a . p <= b in the north-east
   plane, already shrunk by the clearance, valid inside a trust region around the
   warm-start point.

   Construction (src/corridor.c), per point p (the IRIS / "safe flight corridor"
   separating-line idea, done greedily):
     1. candidates: every map edge (land, holes, boundary) whose distance to the trust
        box B = {x : |x - p|_inf <= trust_m} is below clearance_m (edges farther away
        cannot come within the clearance of any point of B);
     2. repeat: q = the point of the remaining candidates nearest to p; add the
        halfspace a = (q - p)/|q - p|, b = a.q - clearance_m (the edge lies in
        a.x >= a.q because q is its nearest point to p, so every point with a.x <= b is
        at least clearance_m from it); drop every candidate lying entirely in
        a.x >= a.q; until none remains or max_hs_per_pt halfspaces were added;
     3. if candidates remain after max_hs_per_pt halfspaces, the trust box is shrunk
        to radius (d_min - clearance_m)/sqrt(2), d_min the distance from p to the
        nearest remaining candidate, so those are out of reach of the box;
     4. the region is part of the corridor: the trust box B, or at a substep point
        (not a node, see node_stride) the equilateral triangle inscribed in B (its
        vertices T from p, so it lies in B and holds the disc of radius T/2 about p)
        with one side normal to the first or second land halfspace, whichever of
        these shapes gives the polygon region n {land halfspaces} the fewest facets
        (the box on ties). Only facets become rows: a land halfspace or a region
        side with no vertex of that polygon on its line is left out (a bounded
        convex polygon is the intersection of its facet halfplanes, so the corridor
        is the same polygon). The triangle needs 3 rows in open water where the box
        needs 4, and 3 beside one straight shore (a side parallel to it is cut
        away); at a node the box is kept, because the NLP turns the axis-parallel
        rows of nodes into bounds of the node's position variables (src/nlp.c),
        which cost the solver far less than rows.
   So a point has at most max_hs_per_pt + 4 halfspaces, and every point of its corridor
   (a subset of the box's corridor of the original construction) keeps at least
   clearance_m from every map edge. Together with the point being in
   water (checked by the caller on the warm start) the corridor is in water.

   Warm-start points closer than clearance_m to an edge (or on land) cannot satisfy
   step 2's halfspace; b is then raised to a.p so that p stays feasible, and the point
   is flagged in `flag` (SK_CORRIDOR_SHIFTED, SK_CORRIDOR_LAND); such a corridor only
   guarantees a.x <= a.p, not the clearance. */
#ifndef SK_CORRIDOR_H
#define SK_CORRIDOR_H
#include "edge_index.h"

#define SK_CORRIDOR_SHIFTED 1   /* a halfspace was relaxed to contain the point */
#define SK_CORRIDOR_LAND 2      /* the point is not in water (sk_map_in_water) */
#define SK_CORRIDOR_SHRUNK 4    /* the trust box was shrunk (step 3) */

typedef struct sk_corridor {
    int npts;            /* constrained points */
    int *hs_start;       /* npts+1: halfspaces of point k are hs_start[k] .. hs_start[k+1]-1 */
    double *a;           /* 2 per halfspace (north, east components, unit normal) */
    double *b;           /* 1 per halfspace */
    unsigned char *implied;   /* 1 per halfspace: 1 if the NLP need not impose it (see
                                 sk_corridor_build_reach), or NULL: none */
    int nhs;
    /* diagnostics of the construction */
    unsigned char *flag; /* npts: SK_CORRIDOR_* bits per point */
    int n_shifted;       /* points with SK_CORRIDOR_SHIFTED or SK_CORRIDOR_LAND */
    int n_shrunk;        /* points with SK_CORRIDOR_SHRUNK */
    double *trust;       /* npts: trust-box half side actually used, m */
} sk_corridor;

/* Builds corridors around the guess points pts[0..npts-1] (the warm start at each
   constrained point) with at most max_hs_per_pt land halfspaces (plus at most 4 trust
   box sides) each. Returns SKERRY_E_ARG for NULL pointers, npts < 1, non-finite points,
   clearance_m < 0, trust_m <= 0 or max_hs_per_pt < 1; SKERRY_E_NOMEM when the arena
   runs out; SKERRY_OK otherwise (check n_shifted). Arrays live in the arena. */
skerry_status sk_corridor_build(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                int npts, double clearance_m, double trust_m,
                                int max_hs_per_pt, sk_arena *a);

/* The same with the nodes named: point k is a shooting node when node_stride > 0 and
   k % node_stride == 0 (the NLP's numbering with node_stride = S); nodes keep the
   trust box. node_stride 0: no point is a node (sk_corridor_build). node_stride < 0
   is SKERRY_E_ARG. */
skerry_status sk_corridor_build_ex(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                   int npts, double clearance_m, double trust_m,
                                   int max_hs_per_pt, int node_stride, sk_arena *a);

/* Arena bytes sk_corridor_build_ex takes at most for npts points, max_hs_per_pt and
   a map of map_edges edges (the same arrays, alignment included). */
size_t sk_corridor_bytes(size_t npts, int max_hs_per_pt, size_t map_edges);

/* The same, and with reach_m > 0 the substep points may take an implied region: the
   box about the warm-start point of their node kn (the last node before them) with
   half side trust[kn] + j reach_m, j = k - kn, its sides marked implied. The NLP
   keeps a node inside its box by bounds, and a substep point lies within j reach_m
   of its node when reach_m bounds the distance one RK4 substep moves (the speed
   bound times the substep length), so those sides hold at any solution and need no
   rows: the NLP leaves them out. The corridor is the same bounded polygon as ever
   (every point of it keeps the clearance). Taken where it applies (the point inside
   that box, no shrink, no relaxed halfspace) and needs no more rows than the usual
   region. reach_m 0: sk_corridor_build_ex. */
skerry_status sk_corridor_build_reach(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                      int npts, double clearance_m, double trust_m,
                                      int max_hs_per_pt, int node_stride, double reach_m,
                                      sk_arena *a);

/* Max over the halfspaces of point k of a.p - b (<= 0: p satisfies the corridor). */
double sk_corridor_violation(const sk_corridor *c, int k, sk_vec2 p);
#endif
