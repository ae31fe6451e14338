/* SPDX-License-Identifier: BSD-3-Clause */
/* skerry_plan: the request checks, the step sequence and the final status rules.

   step 1  roadmap (built-in Voronoi or grid, or the settings' plug-in) + search
   step 2  refinement + warm start
   step 3  corridors, NLP, projection, back end, verification, fallback

   Memory: the arena is reset to the end of the map region at the start of every
   call; the results stay in the pool until the next call. */
#include "planner_steps.h"
#include "common.h"
#include "numparse.h"
#include <string.h>


static int pose_finite(const skerry_pose *q)
{
    return sk_finite(q->north_m) && sk_finite(q->east_m) && sk_finite(q->psi_rad) &&
           sk_finite(q->u_mps) && sk_finite(q->v_mps) && sk_finite(q->r_radps);
}

/* 1 if text is NULL or at most max bytes long */
static int text_fits(const char *text, size_t max)
{
    size_t k;
    if (!text) return 1;
    for (k = 0; k <= max; k++)
        if (text[k] == '\0') return 1;
    return 0;
}

static int settings_valid(const skerry_settings *s)
{
    if (s->roadmap != SKERRY_ROADMAP_VORONOI && s->roadmap != SKERRY_ROADMAP_GRID &&
        !(s->roadmap == SKERRY_ROADMAP_PLUGIN && s->roadmap_builder)) return 0;
    if (!sk_finite(s->dd_m) || s->dd_m < 1.0 || s->dd_m > 1.0e5) return 0;
    if (!sk_finite(s->clearance_m) || s->clearance_m < 0.0 || s->clearance_m > 1.0e4) return 0;
    if (s->steps < 1 || s->steps > 3) return 0;
    if (!sk_finite(s->u_nom_mps) || s->u_nom_mps <= 0.0 || s->u_nom_mps > 100.0) return 0;
    if (!sk_finite(s->t_max_s) || s->t_max_s > 1.0e7) return 0;
    if (s->intervals < 0) return 0;
    if (!sk_finite(s->budget_s)) return 0;
    if (s->project_warmstart != 0 && s->project_warmstart != 1) return 0;
    if (s->lbfgs != 0 && s->lbfgs != 1) return 0;
    if (s->initial_guess != 0 && s->initial_guess != 1) return 0;
    if (s->node_bounds_only != 0 && s->node_bounds_only != 1) return 0;
    if (s->search != SKERRY_SEARCH_ASTAR && s->search != SKERRY_SEARCH_THETA &&
        s->search != SKERRY_SEARCH_BEST)
        return 0;
    if (s->roadmap_bridges != 0 && s->roadmap_bridges != 1) return 0;
    if (s->roadmap_straits != 0 && s->roadmap_straits != 1) return 0;
    if (!sk_finite(s->K_e) || s->K_e < 0.0) return 0;
    if (!sk_finite(s->K_t_W) || s->K_t_W < 0.0) return 0;
    if (!sk_finite(s->sigma_r_rad) || s->sigma_r_rad <= 0.0) return 0;
    if (s->goal_heading_set != 0 && s->goal_heading_set != 1) return 0;
    if (s->ipopt_max_iter < 1 || s->ipopt_max_iter > 1000000) return 0;
    if (s->backend_options.max_iter < 0 || s->backend_options.max_iter > 1000000) return 0;
    if (s->backend_options.print_level < 0 || s->backend_options.print_level > 12) return 0;
    if (s->backend_options.lbfgs != 0 && s->backend_options.lbfgs != 1) return 0;
    if (!text_fits(s->ipopt_options, SKERRY_OPTIONS_MAX) ||
        !text_fits(s->backend_options.extra_options, SKERRY_OPTIONS_MAX))
        return 0;
    if (s->roadmap_builder && !s->roadmap_builder->build) return 0;
    if (s->backend && !s->backend->solve) return 0;
    if (s->vessel && !s->vessel->params) return 0;
    return 1;
}

/* The previous call's results die here: the arena back to the end of the map and
   the previous plan's slots (which survive: replanning). */
static void reset_work(skerry_planner *p)
{
    p->rm_valid = 0;
    if (p->has_map) sk_arena_reset(&p->arena, p->work_mark);
    p->arena.high = p->arena.used;
    memset(&p->need, 0, sizeof p->need);
    p->arena.allocs = 0;
    p->arena.failed = 0;
}

/* The request against the settings' rules and the limits (before any work). */
static skerry_status check_request(sk_plan_ctx *c)
{
    const skerry_settings *s = c->s;
    const skerry_limits *lim = &c->p->lim;
    if (!c->start_pose || !c->goal_pose || !settings_valid(s) ||
        !pose_finite(c->start_pose) || !pose_finite(c->goal_pose))
        return SKERRY_E_ARG;
    if (s->intervals > lim->max_intervals && (s->steps == 3 || lim->max_intervals > 0)) {
        sk_plan_set_limit(c->info, SKERRY_LIMIT_INTERVALS);
        return SKERRY_E_CAPACITY;
    }
    if (s->steps >= 2 && lim->max_intervals == 0 && s->intervals > lim->max_path) {
        /* steps 1-2 limits: the warm-start grid is capped by max_path */
        sk_plan_set_limit(c->info, SKERRY_LIMIT_PATH);
        return SKERRY_E_CAPACITY;
    }
    if (s->steps == 3 && lim->max_intervals < 1) {
        sk_plan_set_limit(c->info, SKERRY_LIMIT_INTERVALS);
        return SKERRY_E_CAPACITY;
    }
    if (!c->p->has_map) return SKERRY_E_NOMAP;
    return SKERRY_OK;
}

/* A start inside the clearance band. A warm replan plans from it with the clearance
   relaxed near the start (sk_plan_ctx.start_clear_m) when it is in water and its
   reference point keeps at least r_hull + SK_START_MIN_CLEAR_M from land: a vessel
   that a disturbance pushed into the band needs a plan out of it. Else (and for a
   full plan, whose roadmap and warm start need the full clearance at the start)
   SKERRY_E_START, with the distances in info.detail. */
#define SK_START_MIN_CLEAR_M 1.0
static skerry_status start_in_band(sk_plan_ctx *c)
{
    char *b = c->info->detail;
    const size_t cap = sizeof c->info->detail;
    int wet = sk_edge_index_point_in_water(&c->p->ix, c->start);
    double d = sk_edge_index_point_dist(&c->p->ix, c->start, c->c_eff);
    b[0] = '\0';
    if (wet && c->warm && d - c->r_hull >= SK_START_MIN_CLEAR_M) {
        c->start_clear_m = d - c->r_hull;
        c->info->start_clearance_m = c->start_clear_m;
        return SKERRY_OK;
    }
    if (!wet) return SKERRY_E_START;   /* on land or outside: the status says it all */
    sk_text_add(b, cap, "the start is ");
    sk_text_num(b, cap, d - c->r_hull);
    sk_text_add(b, cap, " m from land (reference point ");
    sk_text_num(b, cap, d);
    sk_text_add(b, cap, " m, hull radius ");
    sk_text_num(b, cap, c->r_hull);
    sk_text_add(b, cap, " m), inside the clearance of ");
    sk_text_num(b, cap, c->s->clearance_m);
    sk_text_add(b, cap, c->warm ? " m and too close to plan out of it"
                                : " m (only a warm replan plans out of the band)");
    return SKERRY_E_START;
}

/* The vessel, its clearance radius, and start and goal clear of land by it. */
static skerry_status prepare(sk_plan_ctx *c)
{
    skerry_status st = sk_plan_vessel(c, &c->vessel);
    if (st != SKERRY_OK) return st;
    c->r_hull = sk_plan_hull_radius(c->vessel);
    c->c_eff = c->s->clearance_m + c->r_hull;
    c->start = sk_v2(c->start_pose->north_m, c->start_pose->east_m);
    c->goal = sk_v2(c->goal_pose->north_m, c->goal_pose->east_m);
    if (!sk_edge_index_point_free(&c->p->ix, c->start, c->c_eff)) {
        st = start_in_band(c);
        if (st != SKERRY_OK) return st;
    }
    if (!sk_edge_index_point_free(&c->p->ix, c->goal, c->c_eff)) return SKERRY_E_GOAL;
    return sk_plan_check_states(c);
}

/* Cost model of step 1 for the budget (never start what cannot finish): the
   built-in roadmaps cost about SK_COST_STEP1_S per Voronoi generator (one per dd of
   ring perimeter, plus the ring vertices) or per grid cell, times 2; measured on
   stavanger_north, dd 1 to 100 (docs/benchmarks.md): 0.5 us per unit on the idle
   host, 2.5-4 us at load 13. Plug-in builders are not predicted. */
#define SK_COST_STEP1_S 1.5e-6

static double predict_step1(const sk_plan_ctx *c)
{
    const sk_map *m = &c->p->map;
    const skerry_settings *s = c->s;
    double units = 0.0;
    int r, k;
    if (s->roadmap_builder) return 0.0;
    if (s->roadmap == SKERRY_ROADMAP_GRID) {
        units = ((m->bmax.x - m->bmin.x) / s->dd_m + 1.0) * ((m->bmax.y - m->bmin.y) / s->dd_m + 1.0);
    } else {
        for (r = 0; r < m->nring; r++) {
            const sk_ring *g = &m->ring[r];
            for (k = 0; k < g->n; k++)
                units += sk_v2_dist(m->v[g->first + k], m->v[g->first + (k + 1) % g->n]);
        }
        units = units / s->dd_m + (double)m->nv;
    }
    return 2.0 * SK_COST_STEP1_S * units;
}

/* A step's status when the budget or the cancel hook stopped one of its loops
   (they return SKERRY_E_BUDGET, or a search that lost its candidates reports no
   path, or a step 1 that kept a candidate found before the stop): the call's
   budget status, so the caller is told why. An out-of-memory stays SKERRY_E_NOMEM;
   the warnings (W_BUDGET, W_WARMSTART_ONLY) are step 3's own fallback statuses. */
static skerry_status step_status(const sk_plan_ctx *c, skerry_status st)
{
    if (c->budget.state == SK_BUDGET_RUNNING || st == SKERRY_E_NOMEM ||
        (st != SKERRY_OK && skerry_status_usable(st)))
        return st;
    return sk_plan_budget_status(c);
}

/* Steps 1..settings.steps, stopping at the first that does not succeed; a warm
   replan runs step 3 alone on the previous plan's tail. The arena carries the
   call's budget for the modules' loops (cleared in finish). */
static skerry_status run_steps(sk_plan_ctx *c, int warm)
{
    const skerry_planner *p = c->p;
    skerry_status st = check_request(c);
    if (st != SKERRY_OK) return st;
    sk_budget_init(&c->budget, p->has_port ? &p->port : NULL, c->t0, c->s->budget_s);
    c->p->arena.budget = &c->budget;
    c->warm = warm;
    st = prepare(c);
    if (st != SKERRY_OK) return st;
    if (sk_budget_check(&c->budget, "the request checks")) return sk_plan_budget_status(c);
    if (warm) {
        st = sk_plan_tail(c);
        if (st != SKERRY_OK) return st;
        return step_status(c, sk_plan_step3(c));
    }
    if (c->budget.limit_s > 0.0 &&
        !sk_budget_affords(&c->budget, predict_step1(c), "step 1 (roadmap and search)"))
        return sk_plan_budget_status(c);
    st = step_status(c, sk_plan_step1(c));
    if (st != SKERRY_OK || c->s->steps == 1) return st;
    if (sk_budget_check(&c->budget, "step 1 (roadmap and search)"))
        return sk_plan_budget_status(c);
    st = step_status(c, sk_plan_step2(c));
    if (st != SKERRY_OK || c->s->steps == 2) return st;
    if (sk_budget_check(&c->budget, "step 2 (refinement and warm start)"))
        return sk_plan_budget_status(c);
    return step_status(c, sk_plan_step3(c));
}

/* The final status rules: a swallowed allocation failure is SKERRY_E_NOMEM, never
   a complete result; without a usable status no trajectory is handed out. */
static skerry_status finish(sk_plan_ctx *c, skerry_status st)
{
    skerry_planner *p = c->p;
    skerry_info *info = c->info;
    p->arena.budget = NULL;           /* c->budget ends with this call */
    if (p->arena.failed && skerry_status_usable(st)) st = SKERRY_E_NOMEM;
    if (st == SKERRY_E_NOMEM && info->limit == SKERRY_LIMIT_NONE) sk_plan_set_limit(info, SKERRY_LIMIT_POOL);
    if (c->budget.note[0]) {
        size_t k;
        for (k = 0; c->budget.note[k] && k + 1 < sizeof info->budget_note; k++)
            info->budget_note[k] = c->budget.note[k];
        info->budget_note[k] = '\0';
    }
    info->total_ms = sk_planner_ms_since(p, c->t0);
    info->memory_bytes = sizeof(skerry_planner) + p->arena.high;
    if (!skerry_status_usable(st)) {
        c->res->n_trajectory = 0;
        c->res->trajectory = NULL;
    }
    return st;
}

skerry_status sk_plan_run(skerry_planner *p, const skerry_pose *start,
                          const skerry_pose *goal, const skerry_settings *s,
                          skerry_result *res, skerry_info *info, double clock0_s, int warm)
{
    sk_plan_ctx c;
    memset(&c, 0, sizeof c);
    c.p = p; c.s = s; c.res = res; c.info = info; c.t0 = sk_planner_now(p);
    c.start_pose = start; c.goal_pose = goal;
    c.clock0_s = clock0_s;
    info->replan_t_s = clock0_s;
    skerry_status st;
    reset_work(p);
    st = finish(&c, run_steps(&c, warm));
    sk_plan_keep_commit(p, &c, st);
    return st;
}

skerry_status skerry_plan(skerry_planner *p, const skerry_pose *start,
                          const skerry_pose *goal, const skerry_settings *s,
                          skerry_result *res, skerry_info *info)
{
    skerry_settings defs;
    skerry_result rlocal;
    skerry_info ilocal;
    skerry_status st;

    if (!res) res = &rlocal;
    if (!info) info = &ilocal;
    memset(res, 0, sizeof *res);
    memset(info, 0, sizeof *info);
    info->solver_status = -1;
    info->solver_status_text = "";
    info->fallback_text = "";
    info->min_clearance_m = -1.0;
    info->goal_error_m = -1.0;
    info->start_clearance_m = -1.0;
    if (!sk_planner_valid(p)) {
        st = SKERRY_E_ARG;
    } else {
        if (!s) { skerry_settings_default(&defs); s = &defs; }
        st = sk_plan_run(p, start, goal, s, res, info, 0.0, 0);
    }
    info->status = st;
    info->status_text = skerry_status_str(st);
    return st;
}
