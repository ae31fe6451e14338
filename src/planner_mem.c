/* SPDX-License-Identifier: BSD-3-Clause */
/* Limits and memory: skerry_limits_default and skerry_memsize (the pool a set of
   limits needs; skerry_memsize_for, the limits fitted to one request, is in
   planner_fit.c).

   The pool (include/skerry.h, src/planner_int.h):

     [ align | struct skerry_planner | map region | 2 previous-plan slots | plan work ]

   skerry_memsize = sizeof(planner) + SK_ALIGN              (struct, buffer alignment)
                  + map region                               (the map, its edge index,
                                                              the public copies)
                  + 2 slots                                  (sk_prev_slot_bytes, exact)
                  + steps 1-2                                (roadmap, search, refinement)
                  + the warm-start grid and step 3           (derived, see step3_bytes)
                  + the native back end's work               (limits.native_nlp, exact)

   Derived from the modules' own layouts (alignment of every block included, the
   largest case the limits allow): the slots, step 3 (corridors, NLP, projection,
   verification, trajectory, fallback), a warm replan's tail, the warm-start grid
   and the native back end's work. Steps 1-2: measured for one request by
   skerry_memsize_for (limits.steps12_bytes), else per-item allowances of the
   limits. Still per-item allowances (bytes per limit, measured on the bundled maps
   with a margin, docs/benchmarks.md "Memory"): the map region (the edge index's
   cells follow the map's geometry, not its counts), steps 1-2 without a
   measurement, and SK_MEM_FIXED for the small fixed allocations. */
#include "planner_steps.h"
#include "corridor.h"
#include "nlp.h"
#include "nlp_native.h"
#include "project.h"
#include <string.h>

/* per-item allowances of the parts not derived yet (see above) */
#define SK_MEM_FIXED          ((size_t)256 * 1024)   /* small fixed allocations */
#define SK_MEM_PER_VERTEX     ((size_t)160)
#define SK_MEM_PER_RING       ((size_t)160)
#define SK_MEM_PER_GENERATOR  ((size_t)224)
#define SK_MEM_PER_NODE       ((size_t)288)
#define SK_MEM_PER_WAYPOINT   ((size_t)320)

/* Upper bound of any single limit: keeps every count*size product far from int and
   size_t overflow inside the modules. */
#define SK_LIMIT_MAX (1 << 24)

void skerry_limits_default(skerry_limits *lim)
{
    if (!lim) return;
    /* Fits the biggest bundled map (froya_skerries raw: 21.4k vertices, 3.8k
       polygons) and a 50 m grid over Stavanger north (17.2 x 16.7 km: 115k cells). */
    lim->max_map_vertices = 65536;
    lim->max_map_rings = 8192;
    lim->max_generators = 65536;
    lim->max_nodes = 131072;
    lim->max_path = 4096;
    lim->max_intervals = 2048;
    lim->map_bytes = 0;
    lim->steps12_bytes = 0;
    lim->steps12_seal = 0;
#ifdef SKERRY_NO_HOST
    lim->native_nlp = 1;
#else
    lim->native_nlp = 0;
#endif
}

static int limits_valid(const skerry_limits *lim)
{
    if (!lim) return 0;
    if (lim->max_map_vertices < 4 || lim->max_map_vertices > SK_LIMIT_MAX) return 0;
    if (lim->max_map_rings < 1 || lim->max_map_rings > SK_LIMIT_MAX) return 0;
    if (lim->max_generators < 3 || lim->max_generators > SK_LIMIT_MAX) return 0;
    if (lim->max_nodes < 2 || lim->max_nodes > SK_LIMIT_MAX) return 0;
    if (lim->max_path < 2 || lim->max_path > SK_LIMIT_MAX) return 0;
    if (lim->max_intervals < 0 || lim->max_intervals > SK_LIMIT_MAX) return 0;
    return 1;
}

/* a += b, 0 on overflow */
static int add(size_t *a, size_t b)
{
    if (b > (size_t)-1 - *a) return 0;
    *a += b;
    return 1;
}

/* a += n * per, 0 on overflow */
static int add_mul(size_t *a, size_t n, size_t per)
{
    if (per != 0 && n > ((size_t)-1 - *a) / per) return 0;
    *a += n * per;
    return 1;
}

#define BLK(bytes) sk_arena_block(bytes)

/* The warm-start grid of step 2 for N intervals: t, x, XN, J and the public samples
   (src/warmstart.c, planner_step2.c). */
static size_t ws_grid_bytes(size_t N)
{
    return 2 * BLK(sizeof(double) * (N + 1)) + BLK(sizeof(double) * SK_NLP_NX * (N + 1)) +
           BLK(sizeof(double) * SK_NLP_NU * (N + 1)) + BLK(sizeof(skerry_sample) * (N + 1));
}

/* Step 3 at most, for at most I intervals and a map of E edges: every allocation of
   src/planner_step3.c and of the stages it calls, summed (a bound: the projection's
   and the verification's scratch are released before later phases). The grid has
   N <= I intervals of S <= SK_NLP_MAX_SUBSTEPS substeps with N S <= 4 I (enforced);
   a point has at most SK_CORRIDOR_MAX_HS + 4 halfspaces (corridor.h), so the NLP has
   m <= (N S + 2)(SK_CORRIDOR_MAX_HS + 4) + 6 N rows (the corridor's capacity); the projection's normal matrix
   and factor are capped at SK_PROJECT_NNZ_PER_ROW entries per row (beyond that
   the projection is skipped, never the plan). */
static size_t step3_bytes(size_t I, size_t E)
{
    const size_t D = sizeof(double), In = sizeof(int);
    size_t N = I, NS = (size_t)SK_SUBSTEPS_PER_INTERVAL_BUDGET * I, npts = NS + 1;
    size_t hs = (size_t)SK_CORRIDOR_MAX_HS + 4;
    size_t n = 8 * N + 6, m = (npts + 1) * hs + 6 * N, md = 6 * N + 12, nnzd = 41 * N + 12;
    size_t e = E > 0 ? E : 1, b = 0;
    b += BLK(sizeof(sk_vec2) * npts);                              /* the points */
    b += BLK(D * SK_NLP_NX * (N + 1)) + BLK(D * SK_NLP_NU * N);    /* straight guess */
    b += sk_corridor_bytes(npts, SK_CORRIDOR_MAX_HS, E);
    b += sk_nlp_bytes(N, NS, SK_NLP_MAX_SUBSTEPS, m);
    b += 3 * BLK(D * n) + BLK(D * m);                              /* w_ws, multipliers */
    /* projection: its triplets, weights and saved guess, then its own run */
    b += 2 * BLK(In * nnzd) + 2 * BLK(D * n);
    b += sk_project_bytes(n, md, nnzd, SK_PROJECT_NNZ_PER_ROW, SK_PROJECT_NNZ_PER_ROW);
    b += BLK(SK_OPTION_LINES_MAX);                                 /* back-end option lines */
    /* verification of the solution and of the warm start (footprint nodes, edge marks) */
    b += 2 * (BLK(D * SK_NLP_NU * N) + BLK(D * SK_NLP_NX * (N + 1)) + 2 * BLK(In * e));
    b += 2 * BLK(sizeof(skerry_sample) * npts);                    /* trajectory, fallback */
    return b;
}

/* A warm replan's tail and its corridors from the previous plan (instead of steps
   1-2, which a warm replan does not run). */
static size_t tail_bytes(size_t I)
{
    const size_t D = sizeof(double), In = sizeof(int);
    size_t N = I, npts = (size_t)SK_SUBSTEPS_PER_INTERVAL_BUDGET * I + 1;
    return BLK(D * SK_NLP_NX * (N + 1)) + BLK(D * SK_NLP_NU * (N + 1)) + BLK(In * npts) + BLK(In * (npts + 1)) +
           BLK(D * 2 * SK_PREV_HS_MAX * npts) + BLK(D * SK_PREV_HS_MAX * npts);
}

unsigned long sk_limits_seal(const skerry_limits *lim)
{
    /* FNV-1a over the fields, as numbers (no padding bytes) */
    unsigned long h = 2166136261UL;
    long v[9];
    int i, k;
    v[0] = lim->max_map_vertices; v[1] = lim->max_map_rings; v[2] = lim->max_generators;
    v[3] = lim->max_nodes; v[4] = lim->max_path; v[5] = lim->max_intervals;
    v[6] = lim->native_nlp; v[7] = (long)lim->map_bytes; v[8] = (long)lim->steps12_bytes;
    for (i = 0; i < 9; i++)
        for (k = 0; k < 8; k++) {
            h ^= (unsigned long)((unsigned long long)v[i] >> (8 * k)) & 0xffUL;
            h = (h * 16777619UL) & 0xffffffffUL;
        }
    return h | 1UL;   /* never 0, the value of unset limits */
}

size_t skerry_memsize(const skerry_limits *lim)
{
    size_t s = sizeof(skerry_planner) + SK_ALIGN + SK_MEM_FIXED, I, grid, s12 = 0;
    int sealed;
    if (!limits_valid(lim)) return 0;
    sealed = lim->steps12_bytes > 0 && lim->map_bytes > 0 &&
             lim->steps12_seal == sk_limits_seal(lim);
    I = (size_t)lim->max_intervals;
    /* the derived parts below stay far from overflow on 64-bit size_t; on 32-bit
       targets this refuses limits whose pool could not be addressed anyway */
    if ((double)I * 65536.0 + (double)lim->max_path * 4096.0 > (double)((size_t)-1)) return 0;
    if (sealed) {   /* the map region of one map, measured */
        if (!add(&s, lim->map_bytes)) return 0;
    } else {
        if (!add_mul(&s, (size_t)lim->max_map_vertices, SK_MEM_PER_VERTEX)) return 0;
        if (!add_mul(&s, (size_t)lim->max_map_rings, SK_MEM_PER_RING)) return 0;
    }
    /* steps 1-2: measured for one request, else the per-item allowances; a warm
       replan's tail takes their place */
    if (sealed) {
        s12 = lim->steps12_bytes;
    } else {
        if (!add_mul(&s12, (size_t)lim->max_generators, SK_MEM_PER_GENERATOR)) return 0;
        if (!add_mul(&s12, (size_t)lim->max_nodes, SK_MEM_PER_NODE)) return 0;
        if (!add_mul(&s12, (size_t)lim->max_path, SK_MEM_PER_WAYPOINT)) return 0;
    }
    if (I > 0 && tail_bytes(I) > s12) s12 = tail_bytes(I);
    if (!add(&s, s12)) return 0;
    /* the warm-start grid: at most max_intervals intervals, max_path without step 3 */
    grid = ws_grid_bytes(I > 0 ? I : (size_t)lim->max_path);
    if (!add(&s, grid)) return 0;
    if (I > 0) {
        if (!add(&s, step3_bytes(I, (size_t)lim->max_map_vertices))) return 0;
        /* the previous plan's two slots (replanning; src/replan.h), exact */
        if (!add_mul(&s, 2, sk_prev_slot_bytes(lim->max_intervals) + 2 * SK_ALIGN)) return 0;
    }
    if (lim->native_nlp && I > 0) {
        /* the native back end's work memory for the largest NLP step 3 builds:
           derived from its own layout (sk_native_work_bound) */
        const int rows = SK_SUBSTEPS_PER_INTERVAL_BUDGET * (SK_CORRIDOR_MAX_HS + 4);
        size_t w = sk_native_work_bound(lim->max_intervals, SK_NLP_NX, SK_NLP_NU,
                                        rows + SK_NLP_NX, rows * (SK_NLP_NX + SK_NLP_NU)
                                        + SK_NLP_NX * (SK_NLP_NX + SK_NLP_NU + 1));
        if (w == 0 || !add(&s, w)) return 0;
    }
    return s;
}
