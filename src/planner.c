/* SPDX-License-Identifier: BSD-3-Clause */
/* The planner's lifecycle: status strings, limits and memory sizing, creation in the
   caller's buffer, the port clock and log, default settings.

   The rest of the planner, by concern (each object links only what it uses, and
   no two need each other):
     planner_map.c    loading a map, map queries, the last roadmap
     planner_plan.c   skerry_plan: request checks, the step sequence, final status
     planner_ctx.c    the plan context: vessel, limit names, samples
     planner_step1.c  step 1: roadmap (built-in or plug-in) + search
     planner_step2.c  step 2: refinement + warm start
     planner_step3.c  step 3: corridors, NLP, projection, back end, fallback
     planner_verify.c verification of step 3's answers (host or portable) */
#include "planner_int.h"
#include "common.h"
#include "nlp.h"
#include "nlp_native.h"
#include <stdint.h>
#include <string.h>

const char *skerry_status_str(skerry_status s)
{
    switch (s) {
    case SKERRY_OK: return "success";
    case SKERRY_W_BUDGET:
        return "budget exhausted in step 3: the trajectory is the best verified iterate, not converged";
    case SKERRY_W_WARMSTART_ONLY:
        return "warm start only: step 3 failed or ran out of budget, the trajectory is not dynamically optimised";
    case SKERRY_E_ARG: return "invalid argument (NULL pointer, bad setting or non-finite number)";
    case SKERRY_E_NOMEM: return "the memory pool given to skerry_create() ran out";
    case SKERRY_E_CAPACITY: return "a capacity limit in skerry_limits was exceeded";
    case SKERRY_E_PARSE: return "the map text could not be parsed";
    case SKERRY_E_MAP: return "the map is invalid";
    case SKERRY_E_NOMAP: return "no map has been loaded";
    case SKERRY_E_BACKEND: return "the NLP back end is missing or failed to set up";
    case SKERRY_E_INTERNAL: return "an internal iteration cap or invariant failed";
    case SKERRY_E_START:
        return "the start is on land, outside the boundary or within the clearance of land";
    case SKERRY_E_GOAL:
        return "the goal is on land, outside the boundary or within the clearance of land";
    case SKERRY_E_NOPATH: return "no route from start to goal in the roadmap";
    case SKERRY_E_VERIFY: return "no trajectory passed verification";
    case SKERRY_E_BUDGET:
        return "the budget ran out before a usable trajectory was found (no trajectory)";
    case SKERRY_E_CANCELLED:
        return "the plan was cancelled through the port's cancel hook (no trajectory)";
    }
    return "unknown status";
}

int skerry_status_usable(skerry_status s)
{
    return s == SKERRY_OK || s == SKERRY_W_BUDGET || s == SKERRY_W_WARMSTART_ONLY;
}

int skerry_status_plan_failure(skerry_status s)
{
    return s == SKERRY_E_START || s == SKERRY_E_GOAL || s == SKERRY_E_NOPATH ||
           s == SKERRY_E_VERIFY || s == SKERRY_E_BUDGET || s == SKERRY_E_CANCELLED;
}

const char *skerry_limit_name(skerry_limit l)
{
    switch (l) {
    case SKERRY_LIMIT_NONE: return "";
    case SKERRY_LIMIT_MAP_VERTICES: return "max_map_vertices";
    case SKERRY_LIMIT_MAP_RINGS: return "max_map_rings";
    case SKERRY_LIMIT_GENERATORS: return "max_generators";
    case SKERRY_LIMIT_NODES: return "max_nodes";
    case SKERRY_LIMIT_PATH: return "max_path";
    case SKERRY_LIMIT_INTERVALS: return "max_intervals";
    case SKERRY_LIMIT_POOL: return "pool (skerry_memsize)";
    }
    return "";
}

void skerry_error_clear(skerry_error *e)
{
    if (!e) return;
    memset(e, 0, sizeof *e);
    e->status = SKERRY_OK;
    e->line = 0;
    e->feature = -1;
    e->ring = -1;
    e->vertex = -1;
}

/* ---- limits and memory ---------------------------------------------------------

   Memory formula (all sizes in bytes; each constant is a per-item allowance of one
   limit that covers every module's arrays plus their scratch):

     memsize = sizeof(planner) + SK_ALIGN                    (struct + alignment slack)
             + SK_MEM_FIXED                                  (small fixed allocations)
             + V * SK_MEM_PER_VERTEX + R * SK_MEM_PER_RING   (map region)
             + G * SK_MEM_PER_GENERATOR + N * SK_MEM_PER_NODE
             + P * SK_MEM_PER_WAYPOINT + I * SK_MEM_PER_INTERVAL   (plan work)

   with V = max_map_vertices, R = max_map_rings, G = max_generators, N = max_nodes,
   P = max_path, I = max_intervals. Each allowance covers the measured high-water
   per item with a margin (the measurements: docs/benchmarks.md, "Memory").
   The planner enforces what the formula assumes: a grid has at most max_nodes
   cells, and step 3 at most 4 * max_intervals constrained substep points
   (SK_SUBSTEPS_PER_INTERVAL_BUDGET): beyond them SKERRY_E_CAPACITY names the limit. */
#define SK_MEM_FIXED          ((size_t)256 * 1024)
#define SK_MEM_PER_VERTEX     ((size_t)160)
#define SK_MEM_PER_RING       ((size_t)160)
#define SK_MEM_PER_GENERATOR  ((size_t)224)
#define SK_MEM_PER_NODE       ((size_t)288)
#define SK_MEM_PER_WAYPOINT   ((size_t)320)
#define SK_MEM_PER_INTERVAL   ((size_t)12 * 1024)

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

/* a += n * per, 0 on overflow */
static int add_mul(size_t *a, size_t n, size_t per)
{
    if (per != 0 && n > ((size_t)-1 - *a) / per) return 0;
    *a += n * per;
    return 1;
}

size_t skerry_memsize(const skerry_limits *lim)
{
    size_t s = sizeof(skerry_planner) + SK_ALIGN + SK_MEM_FIXED;
    if (!limits_valid(lim)) return 0;
    if (!add_mul(&s, (size_t)lim->max_map_vertices, SK_MEM_PER_VERTEX)) return 0;
    if (!add_mul(&s, (size_t)lim->max_map_rings, SK_MEM_PER_RING)) return 0;
    if (!add_mul(&s, (size_t)lim->max_generators, SK_MEM_PER_GENERATOR)) return 0;
    if (!add_mul(&s, (size_t)lim->max_nodes, SK_MEM_PER_NODE)) return 0;
    if (!add_mul(&s, (size_t)lim->max_path, SK_MEM_PER_WAYPOINT)) return 0;
    if (!add_mul(&s, (size_t)lim->max_intervals, SK_MEM_PER_INTERVAL)) return 0;
    if (lim->native_nlp && lim->max_intervals > 0) {
        /* the native back end's work memory for the largest NLP step 3 builds:
           derived from its own layout (sk_native_work_bound) */
        const int rows = SK_SUBSTEPS_PER_INTERVAL_BUDGET * (SK_CORRIDOR_MAX_HS + 4);
        size_t w = sk_native_work_bound(lim->max_intervals, SK_NLP_NX, SK_NLP_NU,
                                        rows + SK_NLP_NX, rows * (SK_NLP_NX + SK_NLP_NU)
                                        + SK_NLP_NX * (SK_NLP_NX + SK_NLP_NU + 1));
        if (w == 0 || w > (size_t)-1 - s) return 0;
        s += w;
    }
    /* the previous plan's two slots (replanning; src/replan.h), exact */
    if (lim->max_intervals > 0 &&
        !add_mul(&s, 2, sk_prev_slot_bytes(lim->max_intervals) + 2 * SK_ALIGN)) return 0;
    return s;
}

skerry_status skerry_create(const skerry_limits *lim, void *buf, size_t size,
                            const struct skerry_port *port, skerry_planner **out)
{
    size_t need, skip;
    uintptr_t a, b;
    skerry_planner *p;
    if (out) *out = NULL;
    if (!out || !buf) return SKERRY_E_ARG;
    need = skerry_memsize(lim);
    if (need == 0) return SKERRY_E_ARG;
    if (size < need) return SKERRY_E_NOMEM;
    a = (uintptr_t)buf;
    b = (a + (SK_ALIGN - 1)) & ~(uintptr_t)(SK_ALIGN - 1);
    skip = (size_t)(b - a);                 /* < SK_ALIGN, covered by memsize */
    p = (skerry_planner *)(void *)((unsigned char *)buf + skip);
    memset(p, 0, sizeof *p);
    p->magic = SK_PLANNER_MAGIC;
    p->lim = *lim;
    if (port) { p->port = *port; p->has_port = 1; }
    sk_arena_init(&p->arena, (unsigned char *)p + sizeof *p, size - skip - sizeof *p);
    p->has_map = 0;
    p->map_mark = 0;
    p->rm_valid = 0;
    *out = p;
    return SKERRY_OK;
}

double sk_planner_now(const skerry_planner *p)
{
    if (!p || !p->has_port || !p->port.now_s) return 0.0;
    return p->port.now_s(p->port.ctx);
}

double sk_planner_ms_since(const skerry_planner *p, double t0)
{
    return (sk_planner_now(p) - t0) * 1e3;
}

int sk_planner_valid(const skerry_planner *p)
{
    return p && p->magic == SK_PLANNER_MAGIC;
}

void sk_planner_log(const skerry_planner *p, skerry_log_level level, const char *line)
{
    if (!p || !p->has_port || !p->port.log) return;
    p->port.log(p->port.ctx, level, line);
}

/* ---- settings ----------------------------------------------------------------- */
void skerry_settings_default(skerry_settings *s)
{
    if (!s) return;
    memset(s, 0, sizeof *s);
    s->roadmap = SKERRY_ROADMAP_VORONOI;
    s->dd_m = 100.0;
    s->clearance_m = 20.0;
    s->steps = 3;
    s->u_nom_mps = 5.0;
    s->t_max_s = 0.0;
    s->intervals = 0;
    s->budget_s = 10.0;
    s->project_warmstart = 1;
    s->lbfgs = 0;
    s->K_e = SK_DEFAULT_K_E;
    s->K_t_W = SK_DEFAULT_K_T_W;
    s->sigma_r_rad = SK_DEFAULT_SIGMA_R_RAD;
    s->goal_heading_set = 0;
    s->verbose = 0;
    s->ipopt_max_iter = 300;
    s->vessel = NULL;
    s->roadmap_builder = NULL;
    s->backend = NULL;
    s->search = SKERRY_SEARCH_BEST;
    s->roadmap_bridges = 1;
    s->roadmap_straits = 1;
}
