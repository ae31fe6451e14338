/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 1 of a plan call: the roadmap (built-in Voronoi or grid, or the settings'
   plug-in builder) and the search on it. */
#include "planner_steps.h"
#include "common.h"
#include "roadmap.h"
#include "refine.h"
#include <math.h>
#include <string.h>


/* The plug-in's output against its contract: counts within capacity, indices in
   range, finite node coordinates, start_node at start and goal_node at goal (within
   1e-6 m). */
static skerry_status plugin_check(const skerry_roadmap_out *out, int max_nodes,
                                  int max_edges, sk_vec2 start, sk_vec2 goal)
{
    int i;
    if (out->nn < 2 || out->nn > max_nodes || out->ne < 0 || out->ne > max_edges)
        return SKERRY_E_ARG;
    if (out->start_node < 0 || out->start_node >= out->nn ||
        out->goal_node < 0 || out->goal_node >= out->nn)
        return SKERRY_E_ARG;
    for (i = 0; i < out->nn; i++)
        if (!sk_finite(out->node[i].north_m) || !sk_finite(out->node[i].east_m)) return SKERRY_E_ARG;
    if (sk_v2_dist(sk_v2(out->node[out->start_node].north_m, out->node[out->start_node].east_m), start) > 1e-6 ||
        sk_v2_dist(sk_v2(out->node[out->goal_node].north_m, out->node[out->goal_node].east_m), goal) > 1e-6)
        return SKERRY_E_ARG;
    for (i = 0; i < 2 * out->ne; i++)
        if (out->edge[i] < 0 || out->edge[i] >= out->nn) return SKERRY_E_ARG;
    return SKERRY_OK;
}

/* A checked plug-in roadmap (node list + undirected edge list) into the CSR roadmap;
   self-loops dropped, edge weights the Euclidean lengths. */
static skerry_status plugin_to_csr(const skerry_roadmap_out *out, sk_arena *a,
                                   sk_roadmap *rm)
{
    int i, *deg;
    memset(rm, 0, sizeof *rm);
    rm->nn = out->nn;
    rm->node = SK_NEW(a, sk_vec2, out->nn);
    rm->adj_start = SK_NEWZ(a, int, (size_t)out->nn + 1);
    deg = SK_NEWZ(a, int, out->nn);
    if (!rm->node || !rm->adj_start || !deg) return SKERRY_E_NOMEM;
    for (i = 0; i < out->nn; i++) rm->node[i] = sk_v2(out->node[i].north_m, out->node[i].east_m);
    for (i = 0; i < out->ne; i++) {
        int u = out->edge[2 * i], v = out->edge[2 * i + 1];
        if (u == v) continue;
        deg[u]++; deg[v]++;
    }
    for (i = 0; i < out->nn; i++) rm->adj_start[i + 1] = rm->adj_start[i] + deg[i];
    rm->nhalf = rm->adj_start[out->nn];
    rm->adj = SK_NEW(a, int, rm->nhalf > 0 ? rm->nhalf : 1);
    rm->w = SK_NEW(a, double, rm->nhalf > 0 ? rm->nhalf : 1);
    if (!rm->adj || !rm->w) return SKERRY_E_NOMEM;
    for (i = 0; i < out->nn; i++) deg[i] = rm->adj_start[i];
    for (i = 0; i < out->ne; i++) {
        int u = out->edge[2 * i], v = out->edge[2 * i + 1];
        double d;
        if (u == v) continue;
        d = sk_v2_dist(rm->node[u], rm->node[v]);
        rm->adj[deg[u]] = v; rm->w[deg[u]++] = d;
        rm->adj[deg[v]] = u; rm->w[deg[v]++] = d;
    }
    rm->start_node = out->start_node;
    rm->goal_node = out->goal_node;
    rm->generators = 0;
    return SKERRY_OK;
}

/* The settings' plug-in builder, given room for max_nodes nodes and
   SK_MAX_EDGES_PER_NODE edges per node. */
static skerry_status plugin_roadmap(skerry_planner *p, const skerry_settings *s,
                                    sk_vec2 start, sk_vec2 goal, sk_roadmap *rm)
{
    sk_arena *a = &p->arena;
    skerry_roadmap_out out;
    int max_nodes = p->lim.max_nodes, max_edges = SK_MAX_EDGES_PER_NODE * p->lim.max_nodes;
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
    st = plugin_check(&out, max_nodes, max_edges, start, goal);
    if (st != SKERRY_OK) return st;
    return plugin_to_csr(&out, a, rm);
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

/* Phase 1a: the roadmap of the settings' kind; names the limit on SKERRY_E_CAPACITY. */
static skerry_status build_roadmap(sk_plan_ctx *c, sk_roadmap *rm)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    sk_roadmap_params prm;
    skerry_status st;

    prm.dd_m = s->dd_m;
    prm.clearance_m = c->c_eff;
    prm.start = c->start;
    prm.goal = c->goal;
    prm.max_nodes = p->lim.max_nodes;
    prm.max_generators = p->lim.max_generators;
    if (s->roadmap_builder) {
        info->roadmap_kind = SKERRY_ROADMAP_PLUGIN;
        st = plugin_roadmap(p, s, c->start, c->goal, rm);
        if (st == SKERRY_E_CAPACITY) sk_plan_set_limit(info, SKERRY_LIMIT_NODES);
    } else if (s->roadmap == SKERRY_ROADMAP_GRID) {
        /* the grid's memory grows with its cells, water or not: at most max_nodes */
        double nx = ceil((p->map.bmax.x - p->map.bmin.x) / s->dd_m);
        double ny = ceil((p->map.bmax.y - p->map.bmin.y) / s->dd_m);
        info->roadmap_kind = SKERRY_ROADMAP_GRID;
        if (nx * ny > (double)p->lim.max_nodes) {
            sk_plan_set_limit(info, SKERRY_LIMIT_NODES);
            return SKERRY_E_CAPACITY;
        }
        st = sk_roadmap_grid(rm, &p->ix, &prm, &p->arena);
    } else {
        sk_voronoi_opts vo;
        sk_voronoi_opts_default(&vo);
        vo.straits = s->roadmap_straits;
        info->roadmap_kind = SKERRY_ROADMAP_VORONOI;
        st = sk_roadmap_voronoi_ex(rm, &p->ix, &prm, &vo, &p->arena);
        info->roadmap_strait_nodes = rm->strait_nodes;
    }
    if (st == SKERRY_E_CAPACITY && info->limit == SKERRY_LIMIT_NONE) {
        sk_plan_set_limit(info, rm->capacity_limit != SKERRY_LIMIT_NONE ? rm->capacity_limit : SKERRY_LIMIT_NODES);
    }
    if (st == SKERRY_OK && !s->roadmap_builder) {
        /* what this roadmap needed of the limits (skerry_memsize_for) */
        int nodes = rm->nn + 2;
        if (s->roadmap == SKERRY_ROADMAP_GRID) {
            double cells = ceil((p->map.bmax.x - p->map.bmin.x) / s->dd_m) *
                           ceil((p->map.bmax.y - p->map.bmin.y) / s->dd_m);
            if (cells > (double)nodes) nodes = (int)cells;
        } else if (rm->generators > p->need.generators) {
            p->need.generators = rm->generators;
        }
        if (nodes > p->need.nodes) p->need.nodes = nodes;
    }
    return st;
}

/* One search (kind SKERRY_SEARCH_ASTAR or _THETA) on rm; path in the arena. */
static skerry_status search_one(sk_plan_ctx *c, const sk_roadmap *rm, int kind, int **idx,
                                int *n, double *len)
{
    skerry_planner *p = c->p;
    if (kind == SKERRY_SEARCH_THETA)
        return sk_theta(rm, rm->start_node, rm->goal_node, &p->ix, c->c_eff, &p->arena, idx,
                        n, len);
    return sk_astar(rm, rm->start_node, rm->goal_node, &p->arena, idx, n, len);
}

/* Length of the route step 2 would make of the path idx[0..n-1] (the same
   refinement parameters); the refinement's scratch is released. HUGE_VAL when the
   refinement fails on it (the candidate is then not taken). */
static double refined_length(sk_plan_ctx *c, const sk_roadmap *rm, const int *idx, int n)
{
    skerry_planner *p = c->p;
    size_t mark = sk_arena_mark(&p->arena);
    sk_refine_params rp;
    sk_refine_result rr;
    sk_vec2 *pts;
    double L = HUGE_VAL;
    int i;
    if (n > p->lim.max_path) return HUGE_VAL;
    pts = SK_NEW(&p->arena, sk_vec2, n);
    if (pts) {
        for (i = 0; i < n; i++) pts[i] = rm->node[idx[i]];
        sk_refine_params_default(&rp, c->c_eff);
        rp.max_points = p->lim.max_path;
        if (sk_refine(pts, n, &p->ix, &rp, &p->arena, &rr) == SKERRY_OK) L = rr.length_m;
    }
    sk_arena_reset(&p->arena, mark);
    return L;
}

/* Phase 1b: the search of the settings on the roadmap (plain) and, when bridged is
   not NULL, on the bridged roadmap; *best_rm = the graph of the kept path. BEST: the
   candidates A* on the plain roadmap without its strait nodes (seed, when not NULL:
   the seed's path), A* and Theta* on the plain, then on the bridged roadmap; a strait
   can make the shortest Voronoi walk, and every search with it, take another side
   of an island than the exact route (stockholm_vaxholm rand02 at 15.56 m: 0.8 %
   longer after refinement), so the seed's own path stays a candidate; candidates that
   pass every island on the same side as an earlier one (sk_route_same_homotopy) are
   dropped, since the refinement takes paths of one homotopy class to about the same
   route; when one class is left, its first candidate is kept without refinement,
   else the first candidate of each class is refined as step 2 does and the shortest
   refined route wins (ties: the earlier candidate). */
#define SK_BEST_MAX 5
static skerry_status search_best(sk_plan_ctx *c, const sk_roadmap *plain,
                                 const sk_roadmap *seed, const sk_roadmap *bridged, int **idx,
                                 int *n, double *len, const sk_roadmap **best_rm)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    const sk_roadmap *g[SK_BEST_MAX];
    int kind[SK_BEST_MAX], nc = 0, k, *ci[SK_BEST_MAX], cn[SK_BEST_MAX], best = -1;
    int keep[SK_BEST_MAX], nkeep = 0;
    double cl[SK_BEST_MAX], best_L = HUGE_VAL;
    sk_vec2 *cp[SK_BEST_MAX];
    skerry_status st, first_err = SKERRY_OK;

    if (s->search != SKERRY_SEARCH_BEST) {
        const sk_roadmap *rm = bridged ? bridged : plain;
        st = search_one(c, rm, s->search, idx, n, len);
        info->search_used = s->search;
        info->search_bridged = bridged != NULL;
        *best_rm = rm;
        return st;
    }
    if (seed) { g[nc] = seed; kind[nc++] = SKERRY_SEARCH_ASTAR; }
    g[nc] = plain; kind[nc++] = SKERRY_SEARCH_ASTAR;
    g[nc] = plain; kind[nc++] = SKERRY_SEARCH_THETA;
    if (bridged) {
        g[nc] = bridged; kind[nc++] = SKERRY_SEARCH_ASTAR;
        g[nc] = bridged; kind[nc++] = SKERRY_SEARCH_THETA;
    }
    for (k = 0; k < nc; k++) {
        int j, dup = 0, i;
        ci[k] = NULL; cn[k] = 0; cl[k] = HUGE_VAL; cp[k] = NULL;
        st = search_one(c, g[k], kind[k], &ci[k], &cn[k], &cl[k]);
        if (st != SKERRY_OK) {
            if (first_err == SKERRY_OK) first_err = st;
            cn[k] = 0;
            continue;
        }
        cp[k] = SK_NEW(&p->arena, sk_vec2, cn[k]);
        if (!cp[k]) return SKERRY_E_NOMEM;
        for (i = 0; i < cn[k]; i++) cp[k][i] = g[k]->node[ci[k][i]];
        for (j = 0; j < nkeep && !dup; j++)
            dup = sk_route_same_homotopy(&p->map, cp[keep[j]], cn[keep[j]], cp[k], cn[k]);
        if (!dup) keep[nkeep++] = k;
    }
    if (nkeep == 0) return first_err != SKERRY_OK ? first_err : SKERRY_E_INTERNAL;
    if (nkeep == 1) {
        best = keep[0];
    } else {
        for (k = 0; k < nkeep; k++) {
            double L = refined_length(c, g[keep[k]], ci[keep[k]], cn[keep[k]]);
            info->search_candidates++;
            if (best < 0 || L < best_L) { best = keep[k]; best_L = L; }
        }
    }
    *idx = ci[best];
    *n = cn[best];
    *len = cl[best];
    *best_rm = g[best];
    info->search_used = kind[best];
    info->search_bridged = g[best] == bridged;
    return SKERRY_OK;
}
#undef SK_BEST_MAX

/* Phase 1c: the kept path into c->path and res->roadmap_path. */
static skerry_status search_path(sk_plan_ctx *c, const sk_roadmap *plain,
                                 const sk_roadmap *seed, const sk_roadmap *bridged, double t0)
{
    skerry_planner *p = c->p;
    skerry_info *info = c->info;
    skerry_status st;
    int *idx = NULL, n = 0, i;
    double len = 0.0;
    skerry_point *rp;
    const sk_roadmap *rm = plain;

    st = search_best(c, plain, seed, bridged, &idx, &n, &len, &rm);
    info->roadmap_ms = sk_planner_ms_since(p, t0);
    if (st != SKERRY_OK) return st;
    if (n < 1 || !idx) return SKERRY_E_INTERNAL;
    if (n > p->lim.max_path) { sk_plan_set_limit(info, SKERRY_LIMIT_PATH); return SKERRY_E_CAPACITY; }
    rp = SK_NEW(&p->arena, skerry_point, n);
    c->path = SK_NEW(&p->arena, sk_vec2, n);
    if (!rp || !c->path) return SKERRY_E_NOMEM;
    for (i = 0; i < n; i++) {
        if (idx[i] < 0 || idx[i] >= rm->nn) return SKERRY_E_INTERNAL;
        c->path[i] = rm->node[idx[i]];
        rp[i].north_m = c->path[i].x;
        rp[i].east_m = c->path[i].y;
    }
    c->npath = n;
    info->roadmap_length_m = len;
    c->res->roadmap_path = rp;
    c->res->n_roadmap_path = n;
    return SKERRY_OK;
}

skerry_status sk_plan_step1(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    skerry_info *info = c->info;
    sk_roadmap rm, bridged, seed;
    skerry_status st;
    int with_seed;
    double t0 = sk_planner_now(p);

    memset(&rm, 0, sizeof rm);
    st = build_roadmap(c, &rm);
    if (st != SKERRY_OK) { info->roadmap_ms = sk_planner_ms_since(p, t0); return st; }
    info->roadmap_nodes = rm.nn;
    info->roadmap_edges = rm.nhalf / 2;
    info->generators = rm.generators;
    /* bridges over the Voronoi roadmap's breaks: the bridged graph gets new CSR
       arrays and the plain one stays valid beside it (roadmap.h) */
    bridged = rm;
    if (c->s->roadmap_bridges && info->roadmap_kind == SKERRY_ROADMAP_VORONOI) {
        st = sk_roadmap_bridge(&bridged, &p->ix, c->c_eff, SK_BRIDGE_RADIUS_DD * c->s->dd_m,
                               SK_BRIDGE_PER_NODE, &p->arena, &info->roadmap_bridges);
        if (st != SKERRY_OK) { info->roadmap_ms = sk_planner_ms_since(p, t0); return st; }
    }
    st = keep_roadmap(p, &bridged);
    if (st != SKERRY_OK) return st;
    /* BEST: the seed's roadmap (without the strait nodes) for its own A* candidate */
    with_seed = rm.strait_nodes > 0 && c->s->search == SKERRY_SEARCH_BEST;
    if (with_seed) {
        st = sk_roadmap_without_straits(&rm, &seed, &p->arena);
        if (st != SKERRY_OK) { info->roadmap_ms = sk_planner_ms_since(p, t0); return st; }
    }
    return search_path(c, &rm, with_seed ? &seed : NULL,
                       info->roadmap_bridges > 0 ? &bridged : NULL, t0);
}
