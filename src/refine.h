/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 2a: path refinement (Bhattacharya & Gavrilova 2008).
 *
 *   1. greedy line-of-sight waypoint reduction: from the current waypoint, jump to the
 *      farthest later waypoint whose connecting segment keeps the clearance;
 *   2. iterative corner cutting: at each interior vertex B between A and C, find the
 *      largest cut s (P = B + s*unit(A-B), Q = B + s*unit(C-B), s <= min(|BA|, |BC|),
 *      by a fixed number of bisection steps) whose segment P-Q keeps the clearance and
 *      replace B by P, Q when that shortens the path by at least min_cut_gain_m;
 *      passes over all corners repeat until a pass gains less than
 *      max(tol_abs_m, tol_rel * length);
 *   3. a line-of-sight reduction pass; 2 and 3 repeat (at most 4 rounds) while the
 *      reduction removes points;
 *   4. obstacle-side flips: 1-3 only shorten the path inside its homotopy class, so a
 *      crude path that passes an island on the long side would stay there. For the
 *      land ring nearest to each bend, the convex hull of its vertices pushed out by
 *      the clearance (plus up to two more rings that block the way) and two anchor
 *      points A, C of the path give two taut chains from A to C around the island,
 *      one on each side (the boundary chains of the hull of the pushed-out hull and
 *      A, C). A chain whose segments keep the clearance replaces the path between A
 *      and C (anchors: the neighbours of the bend, then start and goal); the result
 *      goes through 2-3 and is kept when it is shorter by the gain tolerance. At most
 *      max_flips flips are kept and max_flip_evals candidates refined; rings with
 *      more than 1024 vertices are not flipped around.
 * Every segment of the output keeps clearance_m from every map edge (checked with
 * sk_edge_index_segment_clear): new segments are checked, and kept ones are pieces of
 * checked segments. Everything lives in the arena; nothing is printed.
 *
 * Determinism: only +, -, *, / and sqrt (correctly rounded in IEEE 754) and the
 * exact/adaptive predicates behind the edge index decide anything here; no libm
 * transcendental is called. GCC in ISO C mode (-std=c99) does not contract a*b+c into
 * fused multiply-adds (checked: no fmadd/fmsub in the aarch64 objects), so the output
 * is bit-identical on IEEE-754 double targets for the same input path (x86-64 against
 * aarch64: docs/benchmarks.md, "Code notes").
 * Cost: a flip search costs O(nodes^2) per lazy A* run plus its segment checks
 * (timings: bench_step2, docs/benchmarks.md). */
#ifndef SK_REFINE_H
#define SK_REFINE_H
#include "edge_index.h"

typedef struct sk_refine_params {
    double clearance_m;     /* clearance kept from all map edges, m (>= 0) */
    double tol_abs_m;       /* a pass gaining less than max(tol_abs_m, tol_rel*L) ends */
    double tol_rel;         /*   the corner cutting (defaults 0.1 m, 1e-4) */
    double min_cut_gain_m;  /* a single corner cut gaining less is not made (0.01 m) */
    int max_passes;         /* corner-cutting pass cap (default 64) */
    int bisect_iters;       /* bisection steps per corner (default 14) */
    int max_points;         /* capacity of the working and output paths; <= 0: 4096 */
    /* obstacle-side flips (step 4 above) */
    int max_flips;          /* flips accepted at most (default 8); 0: no flips */
    int max_flip_evals;     /* flip candidates refined at most (default 48) */
    /* shortcuts that leave the output bit-identical (see refine.c) */
    int reference;          /* 1: reference mode (tests): no segment memo (every
                               segment query goes to the edge index), the nearest-
                               ring search measures every edge, the flip search
                               scans for its open node and parents (default 0) */
} sk_refine_params;

/* Defaults above, with the given clearance. */
void sk_refine_params_default(sk_refine_params *p, double clearance_m);

typedef struct sk_refine_result {
    sk_vec2 *pt; int n;         /* refined path (in the arena), pt[0] = start, pt[n-1] = goal */
    double length_in_m;         /* input path length */
    double length_los_m;        /* after the first line-of-sight reduction */
    double length_m;            /* output length */
    int n_los;                  /* waypoints after the first reduction */
    int passes;                 /* corner-cutting passes run (all rounds) */
    int cuts;                   /* corner cuts made */
    long checks;                /* segment clearance queries made */
    int converged;              /* 1: the gain tolerance ended the corner cutting */
    int saturated;              /* 1: cuts were skipped because max_points was reached */
    int flips;                  /* obstacle-side flips kept */
    long memo_hits;             /* of the checks, those answered by the memo */
} sk_refine_result;

/* Refines path[0..n-1] (n >= 2; consecutive duplicate points are allowed and
   dropped). Returns
     SKERRY_OK        the refined path is in out (converged == 1);
     SKERRY_E_ARG     NULL pointer, n < 2, non-finite point or parameter, or a segment
                      of the input path that does not keep the clearance (the input
                      must be clear: the roadmap guarantees it);
     SKERRY_E_NOMEM   the arena ran out;
     SKERRY_E_CAPACITY the input has more than max_points points;
     SKERRY_E_INTERNAL the pass cap was hit before the gain tolerance: out still holds a
                      valid, clear path (converged == 0), only not fully shortened.
   When the working path is full (max_points), further cuts are skipped (not an
   error: the path stays valid; converged reports the tolerance outcome). */
skerry_status sk_refine(const sk_vec2 *path, int n, sk_edge_index *ix,
                        const sk_refine_params *prm, sk_arena *a, sk_refine_result *out);

/* Polyline length, m. */
double sk_path_length(const sk_vec2 *p, int n);

#endif
