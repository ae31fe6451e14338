/* The planner, part 3: skerry_plan wires the steps.

   step 1  roadmap (built-in Voronoi or grid, or the settings' plug-in) + A*
   step 2  refinement + warm start                              (planner_steps.c)
   step 3  corridors, NLP, projection, back end, verification    (planner_steps.c)

   Memory: the arena is reset to the end of the map region at the start of every
   call; the results stay in the pool until the next call. */
#include "planner_int.h"
#include "planner_steps.h"
#include "roadmap.h"
#include <math.h>
#include <string.h>

static int finite(double x) { return (x - x) == 0.0; }

static int pose_finite(const skerry_pose *q)
{
    return finite(q->north_m) && finite(q->east_m) && finite(q->psi_rad) &&
           finite(q->u_mps) && finite(q->v_mps) && finite(q->r_radps);
}

static int settings_valid(const skerry_settings *s)
{
    if (s->roadmap != SKERRY_ROADMAP_VORONOI && s->roadmap != SKERRY_ROADMAP_GRID) return 0;
    if (!finite(s->dd_m) || s->dd_m < 1.0 || s->dd_m > 1.0e5) return 0;
    if (!finite(s->clearance_m) || s->clearance_m < 0.0 || s->clearance_m > 1.0e4) return 0;
    if (s->steps < 1 || s->steps > 3) return 0;
    if (!finite(s->u_nom_mps) || s->u_nom_mps <= 0.0 || s->u_nom_mps > 100.0) return 0;
    if (!finite(s->t_max_s) || s->t_max_s > 1.0e7) return 0;
    if (s->intervals < 0) return 0;
    if (!finite(s->budget_s)) return 0;
    if (s->project_warmstart != 0 && s->project_warmstart != 1) return 0;
    if (s->lbfgs != 0 && s->lbfgs != 1) return 0;
    if (s->initial_guess != 0 && s->initial_guess != 1) return 0;
    if (!finite(s->K_e) || s->K_e < 0.0) return 0;
    if (!finite(s->K_t_W) || s->K_t_W < 0.0) return 0;
    if (!finite(s->sigma_r_rad) || s->sigma_r_rad <= 0.0) return 0;
    if (s->goal_heading_set != 0 && s->goal_heading_set != 1) return 0;
    if (s->ipopt_max_iter < 1 || s->ipopt_max_iter > 1000000) return 0;
    if (s->roadmap_builder && !s->roadmap_builder->build) return 0;
    if (s->backend && !s->backend->solve) return 0;
    if (s->vessel && !s->vessel->params) return 0;
    return 1;
}

void sk_plan_set_limit(skerry_info *info, const char *name)
{
    size_t k = 0;
    while (name[k] && k + 1 < sizeof info->capacity_limit) {
        info->capacity_limit[k] = name[k];
        k++;
    }
    info->capacity_limit[k] = '\0';
}

/* A plug-in's roadmap (node list + undirected edge list) into the CSR roadmap.
   Contract checked here: counts within capacity, indices in range, finite node
   coordinates, start_node at start and goal_node at goal (within 1e-6 m). */
static skerry_status plugin_roadmap(skerry_planner *p, const skerry_settings *s,
                                    sk_vec2 start, sk_vec2 goal, sk_roadmap *rm)
{
    sk_arena *a = &p->arena;
    skerry_roadmap_out out;
    int max_nodes = p->lim.max_nodes, max_edges = SK_MAX_EDGES_PER_NODE * p->lim.max_nodes;
    int i, *deg;
    skerry_status st;
    skerry_point sp, gp;
    memset(&out, 0, sizeof out);
    out.node = SK_NEW(a, skerry_point, max_nodes);
    out.edge = SK_NEW(a, int, 2 * (size_t)max_edges);
    if (!out.node || !out.edge) return SKERRY_E_NOMEM;
    out.start_node = out.goal_node = -1;
    sp.north_m = start.x; sp.east_m = start.y;
    gp.north_m = goal.x; gp.east_m = goal.y;
    st = s->roadmap_builder->build(s->roadmap_builder->ctx, p, sp, gp, s->clearance_m,
                                   &out, max_nodes, max_edges);
    if (st != SKERRY_OK) return st;
    if (out.nn < 2 || out.nn > max_nodes || out.ne < 0 || out.ne > max_edges)
        return SKERRY_E_ARG;
    if (out.start_node < 0 || out.start_node >= out.nn ||
        out.goal_node < 0 || out.goal_node >= out.nn)
        return SKERRY_E_ARG;
    for (i = 0; i < out.nn; i++)
        if (!finite(out.node[i].north_m) || !finite(out.node[i].east_m)) return SKERRY_E_ARG;
    if (sk_v2_dist(sk_v2(out.node[out.start_node].north_m, out.node[out.start_node].east_m), start) > 1e-6 ||
        sk_v2_dist(sk_v2(out.node[out.goal_node].north_m, out.node[out.goal_node].east_m), goal) > 1e-6)
        return SKERRY_E_ARG;
    for (i = 0; i < 2 * out.ne; i++)
        if (out.edge[i] < 0 || out.edge[i] >= out.nn) return SKERRY_E_ARG;
    /* CSR */
    memset(rm, 0, sizeof *rm);
    rm->nn = out.nn;
    rm->node = SK_NEW(a, sk_vec2, out.nn);
    rm->adj_start = SK_NEWZ(a, int, (size_t)out.nn + 1);
    deg = SK_NEWZ(a, int, out.nn);
    if (!rm->node || !rm->adj_start || !deg) return SKERRY_E_NOMEM;
    for (i = 0; i < out.nn; i++) rm->node[i] = sk_v2(out.node[i].north_m, out.node[i].east_m);
    for (i = 0; i < out.ne; i++) {
        int u = out.edge[2 * i], v = out.edge[2 * i + 1];
        if (u == v) continue;
        deg[u]++; deg[v]++;
    }
    for (i = 0; i < out.nn; i++) rm->adj_start[i + 1] = rm->adj_start[i] + deg[i];
    rm->nhalf = rm->adj_start[out.nn];
    rm->adj = SK_NEW(a, int, rm->nhalf > 0 ? rm->nhalf : 1);
    rm->w = SK_NEW(a, double, rm->nhalf > 0 ? rm->nhalf : 1);
    if (!rm->adj || !rm->w) return SKERRY_E_NOMEM;
    for (i = 0; i < out.nn; i++) deg[i] = rm->adj_start[i];
    for (i = 0; i < out.ne; i++) {
        int u = out.edge[2 * i], v = out.edge[2 * i + 1];
        double d;
        if (u == v) continue;
        d = sk_v2_dist(rm->node[u], rm->node[v]);
        rm->adj[deg[u]] = v; rm->w[deg[u]++] = d;
        rm->adj[deg[v]] = u; rm->w[deg[v]++] = d;
    }
    rm->start_node = out.start_node;
    rm->goal_node = out.goal_node;
    rm->generators = 0;
    return SKERRY_OK;
}

/* Public copy of the roadmap for skerry_get_roadmap: nodes and each undirected edge
   once (u < v; a plug-in's duplicate edges are kept as given). */
static skerry_status keep_roadmap(skerry_planner *p, const sk_roadmap *rm)
{
    int i, k, ne = 0;
    for (i = 0; i < rm->nn; i++)
        for (k = rm->adj_start[i]; k < rm->adj_start[i + 1]; k++)
            if (rm->adj[k] > i) ne++;
    p->rm_node = SK_NEW(&p->arena, skerry_point, rm->nn > 0 ? rm->nn : 1);
    p->rm_edge = SK_NEW(&p->arena, int, 2 * (size_t)(ne > 0 ? ne : 1));
    if (!p->rm_node || !p->rm_edge) return SKERRY_E_NOMEM;
    for (i = 0; i < rm->nn; i++) {
        p->rm_node[i].north_m = rm->node[i].x;
        p->rm_node[i].east_m = rm->node[i].y;
    }
    ne = 0;
    for (i = 0; i < rm->nn; i++)
        for (k = rm->adj_start[i]; k < rm->adj_start[i + 1]; k++)
            if (rm->adj[k] > i) { p->rm_edge[2 * ne] = i; p->rm_edge[2 * ne + 1] = rm->adj[k]; ne++; }
    p->rm_nn = rm->nn;
    p->rm_ne = ne;
    p->rm_valid = 1;
    return SKERRY_OK;
}

static double ms_since(const skerry_planner *p, double t0)
{
    double t = sk_planner_now(p);
    return (t - t0) * 1e3;
}

/* Step 1: roadmap + A*. Fills ctx->path (waypoints, start first, goal last). */
static skerry_status step1(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    sk_roadmap rm;
    sk_roadmap_params prm;
    skerry_status st;
    int *idx = NULL, n = 0, i;
    double len = 0.0, t0 = sk_planner_now(p);
    skerry_point *rp;

    memset(&rm, 0, sizeof rm);
    prm.dd_m = s->dd_m;
    prm.clearance_m = c->c_eff;
    prm.start = c->start;
    prm.goal = c->goal;
    prm.max_nodes = p->lim.max_nodes;
    prm.max_generators = p->lim.max_generators;
    if (s->roadmap_builder) {
        info->roadmap_kind = SK_ROADMAP_KIND_PLUGIN;
        st = plugin_roadmap(p, s, c->start, c->goal, &rm);
        if (st == SKERRY_E_CAPACITY) sk_plan_set_limit(info, "max_nodes");
    } else if (s->roadmap == SKERRY_ROADMAP_GRID) {
        /* the grid's memory grows with its cells, water or not: at most max_nodes */
        double nx = ceil((p->map.bmax.x - p->map.bmin.x) / s->dd_m);
        double ny = ceil((p->map.bmax.y - p->map.bmin.y) / s->dd_m);
        info->roadmap_kind = SKERRY_ROADMAP_GRID;
        if (nx * ny > (double)p->lim.max_nodes) {
            sk_plan_set_limit(info, "max_nodes");
            return SKERRY_E_CAPACITY;
        }
        st = sk_roadmap_grid(&rm, &p->ix, &prm, &p->arena);
    } else {
        info->roadmap_kind = SKERRY_ROADMAP_VORONOI;
        st = sk_roadmap_voronoi(&rm, &p->ix, &prm, &p->arena);
    }
    if (st == SKERRY_E_CAPACITY && !info->capacity_limit[0]) {
        sk_plan_set_limit(info, rm.capacity_limit ? rm.capacity_limit : "max_nodes");
    }
    if (st != SKERRY_OK) { info->roadmap_ms = ms_since(p, t0); return st; }
    info->roadmap_nodes = rm.nn;
    info->roadmap_edges = rm.nhalf / 2;
    info->generators = rm.generators;
    st = keep_roadmap(p, &rm);
    if (st != SKERRY_OK) return st;
    st = sk_astar(&rm, rm.start_node, rm.goal_node, &p->arena, &idx, &n, &len);
    info->roadmap_ms = ms_since(p, t0);
    if (st != SKERRY_OK) return st;
    if (n < 1 || !idx) return SKERRY_E_INTERNAL;
    if (n > p->lim.max_path) { sk_plan_set_limit(info, "max_path"); return SKERRY_E_CAPACITY; }
    rp = SK_NEW(&p->arena, skerry_point, n);
    c->path = SK_NEW(&p->arena, sk_vec2, n);
    if (!rp || !c->path) return SKERRY_E_NOMEM;
    for (i = 0; i < n; i++) {
        if (idx[i] < 0 || idx[i] >= rm.nn) return SKERRY_E_INTERNAL;
        c->path[i] = rm.node[idx[i]];
        rp[i].north_m = c->path[i].x;
        rp[i].east_m = c->path[i].y;
    }
    c->npath = n;
    info->roadmap_length_m = len;
    c->res->roadmap_path = rp;
    c->res->n_roadmap_path = n;
    return SKERRY_OK;
}

skerry_status skerry_plan(skerry_planner *p, const skerry_pose *start,
                          const skerry_pose *goal, const skerry_settings *s,
                          skerry_result *res, skerry_info *info)
{
    skerry_settings defs;
    skerry_result rlocal;
    skerry_info ilocal;
    sk_plan_ctx c;
    skerry_status st;
    double t0;

    if (!res) res = &rlocal;
    if (!info) info = &ilocal;
    memset(res, 0, sizeof *res);
    memset(info, 0, sizeof *info);
    info->solver_status = -1;
    info->solver_status_text = "";
    info->min_clearance_m = -1.0;
    info->goal_error_m = -1.0;
    if (!p || p->magic != SK_PLANNER_MAGIC) {
        st = SKERRY_E_ARG;
        goto out_noplanner;
    }
    t0 = sk_planner_now(p);
    if (!s) { skerry_settings_default(&defs); s = &defs; }

    memset(&c, 0, sizeof c);
    c.p = p; c.s = s; c.res = res; c.info = info; c.t0 = t0;
    c.start_pose = start; c.goal_pose = goal;

    /* the previous call's results die here */
    p->rm_valid = 0;
    if (p->has_map) sk_arena_reset(&p->arena, p->map_mark);
    p->arena.high = p->arena.used;
    p->arena.allocs = 0;
    p->arena.failed = 0;

    if (!start || !goal || !settings_valid(s) || !pose_finite(start) || !pose_finite(goal)) {
        st = SKERRY_E_ARG;
        goto out;
    }
    if (s->intervals > p->lim.max_intervals && (s->steps == 3 || p->lim.max_intervals > 0)) {
        sk_plan_set_limit(info, "max_intervals");
        st = SKERRY_E_CAPACITY;
        goto out;
    }
    if (s->steps >= 2 && p->lim.max_intervals == 0 && s->intervals > p->lim.max_path) {
        /* steps 1-2 limits: the warm-start grid is capped by max_path (sk_plan_ws_cap) */
        sk_plan_set_limit(info, "max_path");
        st = SKERRY_E_CAPACITY;
        goto out;
    }
    if (s->steps == 3 && p->lim.max_intervals < 1) {
        sk_plan_set_limit(info, "max_intervals");
        st = SKERRY_E_CAPACITY;
        goto out;
    }
    if (!p->has_map) { st = SKERRY_E_NOMAP; goto out; }
    st = sk_plan_vessel(&c, &c.vessel);
    if (st != SKERRY_OK) goto out;
    c.r_hull = sk_plan_hull_radius(c.vessel);
    c.c_eff = s->clearance_m + c.r_hull;
    c.start = sk_v2(start->north_m, start->east_m);
    c.goal = sk_v2(goal->north_m, goal->east_m);
    if (!sk_edge_index_point_free(&p->ix, c.start, c.c_eff)) { st = SKERRY_E_START; goto out; }
    if (!sk_edge_index_point_free(&p->ix, c.goal, c.c_eff)) { st = SKERRY_E_GOAL; goto out; }

    st = step1(&c);
    if (st != SKERRY_OK || s->steps == 1) goto out;
    st = sk_plan_step2(&c);
    if (st != SKERRY_OK || s->steps == 2) goto out;
    st = sk_plan_step3(&c);

out:
    /* an allocation failed somewhere and a module swallowed it: never present the
       result as complete */
    if (p->arena.failed && st != SKERRY_E_NOMEM &&
        (st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY))
        st = SKERRY_E_NOMEM;
    if (st == SKERRY_E_NOMEM && !info->capacity_limit[0]) sk_plan_set_limit(info, "pool (skerry_memsize)");
    info->total_ms = ms_since(p, t0);
    info->memory_bytes = sizeof(skerry_planner) + p->arena.high;
    if (st != SKERRY_OK && st != SKERRY_W_BUDGET && st != SKERRY_W_WARMSTART_ONLY) {
        /* no usable trajectory: do not hand out one */
        res->n_trajectory = 0;
        res->trajectory = NULL;
    }
out_noplanner:
    info->status = st;
    info->status_text = skerry_status_str(st);
    return st;
}
