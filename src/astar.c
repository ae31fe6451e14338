/* SPDX-License-Identifier: BSD-3-Clause */
/* A* on a roadmap (CSR graph) with an indexed binary heap in the pool.
 *
 * Heuristic: Euclidean distance to the goal node, scaled by
 * s = min(1, min over half-edges of w / |p_u - p_v|), so it is admissible and
 * consistent for any non-negative weights (s = 1 when every edge weight is at
 * least its straight length, which is how the built-in roadmaps build them).
 * With a consistent heuristic a closed node is never improved, so each node is
 * expanded at most once (closed set) and the search is bounded by nn pops.
 *
 * Tie-breaking is deterministic: smaller f first, then smaller h (nearer the
 * goal), then smaller node index.
 */
#include <math.h>
#include "heap.h"
#include "roadmap.h"
#include "budget.h"

typedef struct astar_ws {
    double *g, *f, *h;
    int *parent;
    sk_iheap q;      /* the open set: node ids (src/heap.h) */
    unsigned char *closed;
} astar_ws;

/* 1 if node a should come before node b */
static int before(const void *ctx, int a, int b)
{
    const astar_ws *w = (const astar_ws *)ctx;
    if (w->f[a] != w->f[b]) return w->f[a] < w->f[b];
    if (w->h[a] != w->h[b]) return w->h[a] < w->h[b];
    return a < b;
}

/* Straight-line distance with sqrt, not hypot: sqrt is correctly rounded on every
   IEEE target, hypot is not (glibc's differs between x86-64 and aarch64), and the
   heuristic breaks ties, so it decides the path. */
static double euclid(sk_vec2 a, sk_vec2 b)
{
    double dx = a.x - b.x, dy = a.y - b.y;
    return sqrt(dx * dx + dy * dy);
}

/* Checks the graph and the end nodes; *scale = the heuristic scale s (see the top). */
static skerry_status check_graph(const sk_roadmap *rm, int from, int to, double *scale)
{
    int nn, i;
    double s = 1.0;
    nn = rm->nn;
    if (nn <= 0 || from < 0 || from >= nn || to < 0 || to >= nn) return SKERRY_E_ARG;
    if (!rm->node || !rm->adj_start || (rm->nhalf > 0 && (!rm->adj || !rm->w)))
        return SKERRY_E_ARG;
    if (rm->adj_start[0] != 0 || rm->adj_start[nn] != rm->nhalf) return SKERRY_E_ARG;
    for (i = 0; i < nn; i++) {
        int e;
        if (rm->adj_start[i + 1] < rm->adj_start[i]) return SKERRY_E_ARG;
        for (e = rm->adj_start[i]; e < rm->adj_start[i + 1]; e++) {
            int j = rm->adj[e];
            double we = rm->w[e], dx, dy, d2;
            if (j < 0 || j >= nn || !(we >= 0.0) || !isfinite(we)) return SKERRY_E_ARG;
            dx = rm->node[i].x - rm->node[j].x;
            dy = rm->node[i].y - rm->node[j].y;
            d2 = dx * dx + dy * dy;
            if (!isfinite(d2)) return SKERRY_E_ARG;
            if (we * we < d2) {
                double r = we / sqrt(d2);
                if (r < s) s = r;
            }
        }
    }
    /* guard against rounding: an edge exactly as long as its chord must not make the
       heuristic overestimate by an ulp */
    *scale = s * (1.0 - 1e-12);
    return SKERRY_OK;
}

/* Workspace in the arena (released by the caller at its mark on failure), the start
   in the heap. */
static skerry_status ws_init(astar_ws *w, const sk_roadmap *rm, int from, int to, double s,
                             sk_arena *a)
{
    int nn = rm->nn, i, *heap, *pos;
    size_t mark = sk_arena_mark(a);
    w->parent = SK_NEW(a, int, nn);
    heap = SK_NEW(a, int, nn);
    pos = SK_NEW(a, int, nn);
    w->g = SK_NEW(a, double, nn);
    w->f = SK_NEW(a, double, nn);
    w->h = SK_NEW(a, double, nn);
    w->closed = SK_NEWZ(a, unsigned char, nn);
    if (!w->parent || !heap || !pos || !w->g || !w->f || !w->h || !w->closed) {
        sk_arena_reset(a, mark);
        return SKERRY_E_NOMEM;
    }
    sk_iheap_init(&w->q, heap, pos, nn, before, w);
    for (i = 0; i < nn; i++) {
        w->parent[i] = -1;
        w->g[i] = HUGE_VAL;
        w->h[i] = -1.0;        /* computed lazily */
    }
    w->g[from] = 0.0;
    w->h[from] = s * euclid(rm->node[from], rm->node[to]);
    w->f[from] = w->h[from];
    sk_iheap_update(&w->q, from);
    return SKERRY_OK;
}

/* The parent chain to -> from as the path from -> to, allocated at mark (the scratch
   above mark is released first). */
/* v gets cost gv through parent par (f = g + h, h = s * |v - goal| computed once) and
   enters or moves up in the open heap. */
static void relax(astar_ws *w, int v, int par, double gv, double s, sk_vec2 pv, sk_vec2 goal)
{
    if (w->h[v] < 0.0)
        w->h[v] = s * euclid(pv, goal);
    w->g[v] = gv;
    w->f[v] = gv + w->h[v];
    w->parent[v] = par;
    sk_iheap_update(&w->q, v);   /* inserted, or moved up: its key went down */
}

static skerry_status take_path(astar_ws *w, int to, sk_arena *a, size_t mark, int nn,
                               int **path, int *npath, double *length_m)
{
    int i, k = 0, *out;
    /* the chain goal -> start, written reversed into the (now unused) heap array */
    for (i = to; i >= 0; i = w->parent[i]) {
        if (k >= nn) { sk_arena_reset(a, mark); return SKERRY_E_INTERNAL; }
        w->q.heap[k++] = i;
    }
    *length_m = w->g[to];
    /* Release the scratch and allocate the path at the mark: the path (k ints) ends
       before the heap array starts (parent[nn] lies in between), so copying is safe. */
    sk_arena_reset(a, mark);
    out = SK_NEW(a, int, k);
    if (!out) { *length_m = 0.0; return SKERRY_E_NOMEM; }
    for (i = 0; i < k; i++) out[i] = w->q.heap[k - 1 - i];
    *path = out;
    *npath = k;
    return SKERRY_OK;
}

skerry_status sk_astar(const sk_roadmap *rm, int from, int to, sk_arena *a,
                       int **path, int *npath, double *length_m)
{
    astar_ws w;
    size_t mark;
    int nn, pops;
    double s;
    sk_vec2 goal;
    skerry_status st;

    if (!rm || !a || !path || !npath || !length_m) return SKERRY_E_ARG;
    *path = NULL; *npath = 0; *length_m = 0.0;
    st = check_graph(rm, from, to, &s);
    if (st != SKERRY_OK) return st;
    nn = rm->nn;
    mark = sk_arena_mark(a);
    st = ws_init(&w, rm, from, to, s, a);
    if (st != SKERRY_OK) return st;
    goal = rm->node[to];

    pops = 0;
    while (w.q.n > 0) {
        int u = sk_iheap_pop(&w.q), e;
        if (++pops > nn) { sk_arena_reset(a, mark); return SKERRY_E_INTERNAL; }
        if (sk_budget_poll(a->budget, "the A* search")) { sk_arena_reset(a, mark); return SKERRY_E_BUDGET; }
        w.closed[u] = 1;
        if (u == to) break;
        for (e = rm->adj_start[u]; e < rm->adj_start[u + 1]; e++) {
            int v = rm->adj[e];
            double gv = w.g[u] + rm->w[e];
            if (w.closed[v] || !(gv < w.g[v])) continue;
            relax(&w, v, u, gv, s, rm->node[v], goal);
        }
    }
    if (!w.closed[to]) { sk_arena_reset(a, mark); return SKERRY_E_NOPATH; }
    return take_path(&w, to, a, mark, nn, path, npath, length_m);
}

/* ---- any-angle search (Lazy Theta*) ----------------------------------------------- */
/* 1 if p is a roadmap neighbour of u (then the segment p-u is a roadmap edge, clear by
   the roadmap's construction) */
static int adjacent(const sk_roadmap *rm, int p, int u)
{
    int e;
    for (e = rm->adj_start[u]; e < rm->adj_start[u + 1]; e++)
        if (rm->adj[e] == p) return 1;
    return 0;
}

skerry_status sk_theta(const sk_roadmap *rm, int from, int to, sk_edge_index *ix,
                       double clearance_m, sk_arena *a, int **path, int *npath,
                       double *length_m)
{
    astar_ws w;
    size_t mark;
    int nn, pops;
    double s;
    sk_vec2 goal;
    skerry_status st;

    if (!rm || !ix || !a || !path || !npath || !length_m) return SKERRY_E_ARG;
    *path = NULL; *npath = 0; *length_m = 0.0;
    if (!(clearance_m >= 0.0) || !isfinite(clearance_m)) return SKERRY_E_ARG;
    st = check_graph(rm, from, to, &s);
    if (st != SKERRY_OK) return st;
    nn = rm->nn;
    mark = sk_arena_mark(a);
    st = ws_init(&w, rm, from, to, s, a);
    if (st != SKERRY_OK) return st;
    goal = rm->node[to];
    w.parent[from] = from;

    pops = 0;
    while (w.q.n > 0) {
        int u = sk_iheap_pop(&w.q), e, pu;
        if (++pops > nn) { sk_arena_reset(a, mark); return SKERRY_E_INTERNAL; }
        if (sk_budget_poll(a->budget, "the Theta* search")) { sk_arena_reset(a, mark); return SKERRY_E_BUDGET; }
        w.closed[u] = 1;
        pu = w.parent[u];
        /* The straight segment parent -> u was assumed clear when u was reached; it is
           checked now, once per expansion. When it is not clear, u takes the best
           closed roadmap neighbour as parent (Theta*'s path 1): there is one, the node
           whose expansion reached u. */
        if (pu != u && !adjacent(rm, pu, u) &&
            !sk_edge_index_segment_clear(ix, rm->node[pu], rm->node[u], clearance_m)) {
            int best = -1;
            double bg = HUGE_VAL;
            for (e = rm->adj_start[u]; e < rm->adj_start[u + 1]; e++) {
                int v = rm->adj[e];
                double gv;
                if (!w.closed[v] || v == u) continue;
                gv = w.g[v] + rm->w[e];
                if (gv < bg || (gv == bg && v < best)) { bg = gv; best = v; }
            }
            if (best < 0) { sk_arena_reset(a, mark); return SKERRY_E_INTERNAL; }
            w.parent[u] = best;
            w.g[u] = bg;
            pu = best;
        }
        if (u == to) break;
        for (e = rm->adj_start[u]; e < rm->adj_start[u + 1]; e++) {
            int v = rm->adj[e];
            double gv;
            if (w.closed[v]) continue;
            /* Theta*'s path 2: straight from u's parent (checked when v is expanded);
               from the start, the roadmap edge */
            gv = pu == u ? w.g[u] + rm->w[e] : w.g[pu] + euclid(rm->node[pu], rm->node[v]);
            if (!(gv < w.g[v])) continue;
            relax(&w, v, pu, gv, s, rm->node[v], goal);
        }
    }
    if (!w.closed[to]) { sk_arena_reset(a, mark); return SKERRY_E_NOPATH; }
    w.parent[from] = -1;
    return take_path(&w, to, a, mark, nn, path, npath, length_m);
}
