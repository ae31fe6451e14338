/* SPDX-License-Identifier: BSD-3-Clause */
/* The planner object (private). Lives at the start of the caller's buffer; the rest
   of the buffer is one arena:

     [ struct skerry_planner | arena: map region | plan work ... ]
                                      0 .. map_mark   map_mark .. cap

   Loading a map resets the arena to 0 and builds the map, its edge index and the
   public copies (skerry_get_map) in the map region; map_mark is the end of it. A
   plan call resets the arena to map_mark at its start (the results of the previous
   call die then) and leaves its results in place until the next call. A failed map
   load leaves has_map = 0 and the arena empty: no half map. */
#ifndef SK_PLANNER_INT_H
#define SK_PLANNER_INT_H
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"
#include "arena.h"
#include "map.h"
#include "edge_index.h"
#include "replan.h"

#define SK_PLANNER_MAGIC 0x736b6572u   /* "sker" */
/* edge capacity offered to a plug-in builder: this many undirected edges per node */
#define SK_MAX_EDGES_PER_NODE 4
/* step 3 may use at most this many RK4 substep points per allowed interval
   (N * S <= 4 * max_intervals): the memory formula budgets for it */
#define SK_SUBSTEPS_PER_INTERVAL_BUDGET 4
#define SK_CORRIDOR_MAX_HS 6        /* land halfspaces per constrained point (step 3; a
                                       point has at most 4 trust-box sides more) */

struct skerry_planner {
    unsigned magic;
    skerry_limits lim;
    skerry_port port;       /* copy of the port given to skerry_create */
    int has_port;
    sk_arena arena;         /* everything after this struct in the caller's buffer */
    size_t map_mark;        /* end of the map region; plan work starts here */
    size_t map_bytes;       /* map region size (= map_mark when has_map) */
    /* the loaded map */
    int has_map;
    sk_map map;
    sk_edge_index ix;
    skerry_point *map_pts;  /* public copies for skerry_get_map */
    skerry_ring *map_rings;
    char map_source[96];
    /* the roadmap of the last plan call (skerry_get_roadmap) */
    int rm_valid;
    int rm_nn, rm_ne;
    skerry_point *rm_node;
    int *rm_edge;
    /* --- the previous plan for skerry_replan (src/replan.h): two slots reserved
       after the map region when a map is loaded; plan work starts at work_mark --- */
    sk_prev_plan prev[2];
    int prev_cur;           /* the slot holding the previous plan (if its valid) */
    unsigned map_gen;       /* counts map loads: a plan on another map does not apply */
    size_t work_mark;       /* end of the map region and the slots */
    /* the loaded map's description (skerry_memsize_for fits the limits to it) */
    int map_desc_npts, map_desc_nrings;
    /* what the last plan call needed of the limits (skerry_memsize_for): generators,
       roadmap nodes (built-in roadmaps), and the warm-start grid's interval cap that
       leaves the grid as it is */
    struct { int generators, nodes, intervals; } need;
};

/* Time from the port clock, 0 without a clock. */
double sk_planner_now(const skerry_planner *p);
/* Milliseconds since t0 (a value of sk_planner_now). */
double sk_planner_ms_since(const skerry_planner *p, double t0);
/* 1 if p is a planner made by skerry_create. */
int sk_planner_valid(const skerry_planner *p);
/* Log one line through the port (no-op without a log sink). */
void sk_planner_log(const skerry_planner *p, skerry_log_level level, const char *line);

#endif
