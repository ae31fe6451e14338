/* SPDX-License-Identifier: BSD-3-Clause */
/* The planner's lifecycle: status strings, creation in the caller's buffer, the port
   clock and log, default settings (limits and memory sizing: planner_mem.c).

   The rest of the planner, by concern (each object links only what it uses, and
   no two need each other):
     planner_mem.c    limits, skerry_memsize
     planner_fit.c    skerry_memsize_for
     planner_map.c    loading a map, map queries, the last roadmap
     planner_plan.c   skerry_plan: request checks, the step sequence, final status
     planner_ctx.c    the plan context: vessel, limit names, samples
     planner_step1.c  step 1: roadmap (built-in or plug-in) + search
     planner_step2.c  step 2: refinement + warm start
     planner_step3.c  step 3: corridors, NLP, projection, back end, fallback
     planner_verify.c verification of step 3's answers (host or portable) */
#include "planner_int.h"
#include "common.h"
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
