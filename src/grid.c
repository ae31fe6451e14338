/* SPDX-License-Identifier: BSD-3-Clause */
/* Grid roadmap (the seed's original method) and the parts both roadmaps share:
 * parameter checks, start/goal connection, CSR assembly, union-find.
 *
 * Grid: dd x dd cells over the boundary's bounding box; a node at each cell centre
 * that is in water and at least clearance_m from every map edge; 8-connected edges
 * whose segment keeps the clearance.
 *
 * Speed: one distance query per cell (edge index, searched out to clearance + dd).
 * An edge between two centres is accepted without a segment query when the lower
 * bound (da + db - L) / 2 on its distance to the map edges exceeds the clearance;
 * only near the coast is sk_edge_index_segment_clear called. Water/land is decided
 * once per connected component of candidate centres: centres joined by a clear
 * segment lie on the same side of every edge, so one point-in-water query (edge index:
 * sk_edge_index_point_in_water) per component classifies them all.
 */
#include <math.h>
#include <string.h>
#include "roadmap.h"
#include "budget.h"

/* ---- shared helpers --------------------------------------------------------- */

int sk_uf_find(int *parent, int x)
{
    /* path halving: each step at least halves the remaining path; bounded by the
       tree height, which union by index keeps below the number of elements */
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

void sk_uf_union(int *parent, int x, int y)
{
    int rx = sk_uf_find(parent, x), ry = sk_uf_find(parent, y);
    /* the smaller index becomes the root: deterministic and representative-stable */
    if (rx < ry) parent[ry] = rx;
    else if (ry < rx) parent[rx] = ry;
}

static double dist2d(sk_vec2 a, sk_vec2 b)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    return sqrt(dx * dx + dy * dy);   /* map coordinates are far from overflow */
}

double sk_segment_dist_lb(sk_vec2 a, sk_vec2 b, double da, double db)
{
    return 0.5 * (da + db - dist2d(a, b));
}

static int finite2(sk_vec2 p) { return isfinite(p.x) && isfinite(p.y); }

skerry_status sk_roadmap_check(sk_edge_index *ix, const sk_roadmap_params *prm)
{
    if (!ix || !prm || !ix->map) return SKERRY_E_ARG;
    if (!isfinite(prm->dd_m) || !(prm->dd_m > 0.0)) return SKERRY_E_ARG;
    if (!isfinite(prm->clearance_m) || !(prm->clearance_m >= 0.0)) return SKERRY_E_ARG;
    if (!finite2(prm->start) || !finite2(prm->goal)) return SKERRY_E_ARG;
    if (prm->max_nodes < 2 || prm->max_generators < 0) return SKERRY_E_ARG;
    if (!sk_edge_index_point_free(ix, prm->start, prm->clearance_m)) return SKERRY_E_START;
    if (!sk_edge_index_point_free(ix, prm->goal, prm->clearance_m)) return SKERRY_E_GOAL;
    return SKERRY_OK;
}

/* ---- start/goal connection -------------------------------------------------------- */

typedef struct node_grid {
    int gx, gy;
    double cs;
    sk_vec2 o;
    int *start;   /* gx*gy+1 */
    int *item;    /* node ids, bucketed */
} node_grid;


static int ng_cell(const node_grid *g, double v, double o, int n)
{
    double c = floor((v - o) / g->cs);
    if (!(c >= 0.0)) return 0;            /* also NaN */
    if (c > (double)(n - 1)) return n - 1;
    return (int)c;
}

static skerry_status ng_build(node_grid *g, const sk_vec2 *node, int nn, sk_vec2 bmin,
                              sk_vec2 bmax, sk_arena *a)
{
    int i, ncell;
    double w = bmax.x - bmin.x, h = bmax.y - bmin.y, area;
    int *fill;
    if (!(w > 0.0)) w = 1.0;
    if (!(h > 0.0)) h = 1.0;
    area = w * h;
    /* about two nodes per cell */
    g->cs = sqrt(2.0 * area / (double)(nn > 0 ? nn : 1));
    if (!(g->cs > 0.0)) g->cs = 1.0;
    g->gx = (int)ceil(w / g->cs);
    g->gy = (int)ceil(h / g->cs);
    /* keep the cell count near nn even on long thin boxes */
    while ((double)g->gx * (double)g->gy > 4.0 * (double)nn + 16.0) {
        g->cs *= 1.5;
        g->gx = (int)ceil(w / g->cs);
        g->gy = (int)ceil(h / g->cs);
    }
    if (g->gx < 1) g->gx = 1;
    if (g->gy < 1) g->gy = 1;
    g->o = bmin;
    ncell = g->gx * g->gy;
    g->start = SK_NEWZ(a, int, (size_t)ncell + 1);
    g->item = SK_NEW(a, int, nn > 0 ? nn : 1);
    fill = SK_NEW(a, int, ncell);
    if (!g->start || !g->item || !fill) return SKERRY_E_NOMEM;
    for (i = 0; i < nn; i++) {
        int c = ng_cell(g, node[i].y, g->o.y, g->gy) * g->gx + ng_cell(g, node[i].x, g->o.x, g->gx);
        g->start[c + 1]++;
    }
    for (i = 0; i < ncell; i++) { g->start[i + 1] += g->start[i]; fill[i] = g->start[i]; }
    for (i = 0; i < nn; i++) {
        int c = ng_cell(g, node[i].y, g->o.y, g->gy) * g->gx + ng_cell(g, node[i].x, g->o.x, g->gx);
        g->item[fill[c]++] = i;
    }
    return SKERRY_OK;
}

/* min-heap of (distance^2, node) candidates */
typedef struct cand { double d2; int id; } cand;

static int cand_less(cand a, cand b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.id < b.id); }

static void cand_push(cand *h, int *n, cand c)
{
    int i = (*n)++;
    while (i > 0) {
        int p = (i - 1) / 2;
        if (!cand_less(c, h[p])) break;
        h[i] = h[p];
        i = p;
    }
    h[i] = c;
}

static cand cand_pop(cand *h, int *n)
{
    cand top = h[0], last;
    int i = 0;
    (*n)--;
    if (*n == 0) return top;
    last = h[*n];
    for (;;) {
        int c = 2 * i + 1;
        if (c >= *n) break;
        if (c + 1 < *n && cand_less(h[c + 1], h[c])) c++;
        if (!cand_less(h[c], last)) break;
        h[i] = h[c];
        i = c;
    }
    h[i] = last;
    return top;
}

/* Connects p (node index self) to up to K nearest visible nodes of the node grid.
   Cells are visited in Chebyshev rings around p's cell; after ring r every node
   within r * cs of p has been seen, so candidates are tested in exact distance
   order. Stops at K connections; continues through all rings while none is found.
   Once one is found, the search reaches out to max(reach_min, 2 x its distance).
   Writes edges (self, node) to eu/ev from *ne. */
static void connect_point(const node_grid *g, const sk_vec2 *node, sk_edge_index *ix,
                          sk_vec2 p, int self, double clearance, double reach_min,
                          cand *heap, int *eu, int *ev, int *ne)
{
    int ci = ng_cell(g, p.x, g->o.x, g->gx), cj = ng_cell(g, p.y, g->o.y, g->gy);
    int maxr = (g->gx > g->gy ? g->gx : g->gy), r, nh = 0, found = 0;
    double reach = HUGE_VAL;
    for (r = 0; r <= maxr && found < SK_ROADMAP_CONNECT_K; r++) {
        int di, dj;
        double limit = (r == maxr) ? HUGE_VAL : (double)r * g->cs;
        for (di = -r; di <= r; di++) {
            int i = ci + di, step;
            if (i < 0 || i >= g->gx) continue;
            step = (di == -r || di == r) ? 1 : 2 * r;
            for (dj = -r; dj <= r; dj += (step > 0 ? step : 1)) {
                int j = cj + dj, c, k;
                if (j < 0 || j >= g->gy) continue;
                c = j * g->gx + i;
                for (k = g->start[c]; k < g->start[c + 1]; k++) {
                    cand cd;
                    int id = g->item[k];
                    double dx = node[id].x - p.x, dy = node[id].y - p.y;
                    cd.d2 = dx * dx + dy * dy;
                    cd.id = id;
                    cand_push(heap, &nh, cd);
                }
                if (r == 0) break;
            }
        }
        while (nh > 0 && heap[0].d2 <= limit * limit && found < SK_ROADMAP_CONNECT_K) {
            cand cd = cand_pop(heap, &nh);
            if (found > 0 && cd.d2 > reach * reach) break;
            if (sk_edge_index_segment_clear(ix, p, node[cd.id], clearance)) {
                eu[*ne] = self; ev[*ne] = cd.id; (*ne)++;
                if (found++ == 0) {
                    reach = 2.0 * sqrt(cd.d2);
                    if (reach < reach_min) reach = reach_min;
                }
            }
        }
        /* widen while nothing was found, or while the rings are still within reach */
        if (found > 0 && limit >= reach) break;
    }
}

skerry_status sk_roadmap_assemble(sk_roadmap *rm, sk_edge_index *ix,
                                  const sk_roadmap_params *prm, sk_arena *a, size_t mark,
                                  const sk_vec2 *nodes, int nn, const int *eu,
                                  const int *ev, int ne)
{
    node_grid g;
    cand *heap;
    int *xu, *xv, nx = 0, i, k, tot, nh, *deg, *adj, *adj_start;
    double *w;
    sk_vec2 *node;
    skerry_status st;
    int N = nn + 2;

    if (nn > prm->max_nodes - 2) { rm->capacity_limit = SKERRY_LIMIT_NODES; return SKERRY_E_CAPACITY; }
    /* connection edges: K per end point plus the direct one */
    xu = SK_NEW(a, int, 2 * SK_ROADMAP_CONNECT_K + 1);
    xv = SK_NEW(a, int, 2 * SK_ROADMAP_CONNECT_K + 1);
    heap = SK_NEW(a, cand, nn > 0 ? nn : 1);
    if (!xu || !xv || !heap) return SKERRY_E_NOMEM;
    st = ng_build(&g, nodes, nn, ix->map->bmin, ix->map->bmax, a);
    if (st != SKERRY_OK) return st;
    connect_point(&g, nodes, ix, prm->start, nn, prm->clearance_m, 3.0 * prm->dd_m, heap,
                  xu, xv, &nx);
    connect_point(&g, nodes, ix, prm->goal, nn + 1, prm->clearance_m, 3.0 * prm->dd_m, heap,
                  xu, xv, &nx);
    if (sk_edge_index_segment_clear(ix, prm->start, prm->goal, prm->clearance_m)) {
        xu[nx] = nn; xv[nx] = nn + 1; nx++;
    }

    /* CSR (final arrays above the scratch, moved down at the end) */
    tot = ne + nx;
    node = SK_NEW(a, sk_vec2, N);
    adj_start = SK_NEWZ(a, int, (size_t)N + 1);
    deg = SK_NEWZ(a, int, N);
    adj = SK_NEW(a, int, 2 * (size_t)tot + 1);
    w = SK_NEW(a, double, 2 * (size_t)tot + 1);
    if (!node || !adj_start || !deg || !adj || !w) return SKERRY_E_NOMEM;
    memcpy(node, nodes, (size_t)nn * sizeof *node);
    node[nn] = prm->start;
    node[nn + 1] = prm->goal;
    for (k = 0; k < tot; k++) {
        int u = k < ne ? eu[k] : xu[k - ne], v = k < ne ? ev[k] : xv[k - ne];
        if (u < 0 || u >= N || v < 0 || v >= N) return SKERRY_E_INTERNAL;
        if (u == v) continue;
        adj_start[u + 1]++;
        adj_start[v + 1]++;
    }
    for (i = 0; i < N; i++) adj_start[i + 1] += adj_start[i];
    for (k = 0; k < tot; k++) {
        int u = k < ne ? eu[k] : xu[k - ne], v = k < ne ? ev[k] : xv[k - ne];
        if (u == v) continue;
        adj[adj_start[u] + deg[u]++] = v;
        adj[adj_start[v] + deg[v]++] = u;
    }
    /* remove duplicate neighbours in place (degrees are small), compute weights */
    nh = 0;
    for (i = 0; i < N; i++) {
        int b = adj_start[i], e = adj_start[i + 1], first = nh, q;
        adj_start[i] = nh;
        for (k = b; k < e; k++) {
            int v = adj[k], dup = 0;
            for (q = first; q < nh; q++)
                if (adj[q] == v) { dup = 1; break; }
            if (dup) continue;
            adj[nh] = v;
            w[nh] = dist2d(node[i], node[v]);
            nh++;
        }
    }
    adj_start[N] = nh;

    /* release the scratch: move the four arrays down to mark, in address order
       (each destination lies below its source, so memmove is safe) */
    {
        size_t s_node = (size_t)N * sizeof *node, s_as = ((size_t)N + 1) * sizeof(int);
        size_t s_adj = (size_t)(nh > 0 ? nh : 1) * sizeof(int);
        size_t s_w = (size_t)(nh > 0 ? nh : 1) * sizeof(double);
        void *p;
        sk_arena_reset(a, mark);
        if (!(p = sk_arena_alloc(a, s_node))) return SKERRY_E_NOMEM;
        rm->node = memmove(p, node, s_node);
        if (!(p = sk_arena_alloc(a, s_as))) return SKERRY_E_NOMEM;
        rm->adj_start = memmove(p, adj_start, s_as);
        if (!(p = sk_arena_alloc(a, s_adj))) return SKERRY_E_NOMEM;
        rm->adj = memmove(p, adj, s_adj);
        if (!(p = sk_arena_alloc(a, s_w))) return SKERRY_E_NOMEM;
        rm->w = memmove(p, w, s_w);
    }
    rm->nn = N;
    rm->nhalf = nh;
    rm->start_node = nn;
    rm->goal_node = nn + 1;
    return SKERRY_OK;
}

/* ---- the grid roadmap ------------------------------------------------------------ */

skerry_status sk_roadmap_grid(sk_roadmap *rm, sk_edge_index *ix,
                              const sk_roadmap_params *prm, sk_arena *a)
{
    size_t mark;
    skerry_status st;
    const sk_map *m;
    double dd, cl, W, H, maxr, eps;
    int nx, ny, ncell, i, j, c, nn, ne, ncand;
    double *dist;
    int *uf, *cellnode, *eu, *ev;
    unsigned char *comp;      /* per root: 0 unknown, 1 water, 2 land */
    sk_vec2 *nodes;
    static const int nb[4][2] = { { 1, 0 }, { 0, 1 }, { 1, 1 }, { 1, -1 } };

    if (!rm || !a) return SKERRY_E_ARG;
    memset(rm, 0, sizeof *rm);
    rm->start_node = rm->goal_node = -1;
    st = sk_roadmap_check(ix, prm);
    if (st != SKERRY_OK) return st;
    m = ix->map;
    dd = prm->dd_m;
    cl = prm->clearance_m;
    W = m->bmax.x - m->bmin.x;
    H = m->bmax.y - m->bmin.y;
    if (!(W > 0.0) || !(H > 0.0)) return SKERRY_E_ARG;
    if (W / dd > 1e6 || H / dd > 1e6 || (W / dd) * (H / dd) > 2e8) {
        rm->capacity_limit = SKERRY_LIMIT_NODES;
        return SKERRY_E_CAPACITY;
    }
    nx = (int)ceil(W / dd);
    ny = (int)ceil(H / dd);
    if (nx < 1) nx = 1;
    if (ny < 1) ny = 1;
    ncell = nx * ny;
    rm->candidates = ncell;
    eps = 1e-9 * (W + H);
    maxr = cl + dd;

    mark = sk_arena_mark(a);
    dist = SK_NEW(a, double, ncell);
    uf = SK_NEW(a, int, ncell);
    if (!dist || !uf) { st = SKERRY_E_NOMEM; goto fail; }

    /* distance of each centre to the map edges; candidates keep the clearance */
    ncand = 0;
    for (j = 0; j < ny; j++) {
        if (sk_budget_check(a->budget, "the grid roadmap")) { st = SKERRY_E_BUDGET; goto fail; }
        for (i = 0; i < nx; i++) {
            sk_vec2 p = sk_v2(m->bmin.x + (i + 0.5) * dd, m->bmin.y + (j + 0.5) * dd);
            double d = -1.0;
            c = j * nx + i;
            if (p.x <= m->bmax.x && p.y <= m->bmax.y) {
                d = sk_edge_index_point_dist(ix, p, maxr);
                if (!(d >= cl) || (cl == 0.0 && !(d > 0.0))) d = -1.0;
            }
            dist[c] = d;
            uf[c] = c;
            if (d >= 0.0) ncand++;
        }
    }
    /* clear edges among candidates (at most 4 forward per cell) */
    eu = SK_NEW(a, int, 4 * (size_t)ncand + 1);
    ev = SK_NEW(a, int, 4 * (size_t)ncand + 1);
    if (!eu || !ev) { st = SKERRY_E_NOMEM; goto fail; }
    ne = 0;
    for (j = 0; j < ny; j++) {
        if (sk_budget_check(a->budget, "the grid roadmap")) { st = SKERRY_E_BUDGET; goto fail; }
        for (i = 0; i < nx; i++) {
            int q;
            sk_vec2 p;
            c = j * nx + i;
            if (dist[c] < 0.0) continue;
            p = sk_v2(m->bmin.x + (i + 0.5) * dd, m->bmin.y + (j + 0.5) * dd);
            for (q = 0; q < 4; q++) {
                int i2 = i + nb[q][0], j2 = j + nb[q][1], c2;
                sk_vec2 p2;
                if (i2 >= nx || j2 < 0 || j2 >= ny) continue;
                c2 = j2 * nx + i2;
                if (dist[c2] < 0.0) continue;
                p2 = sk_v2(m->bmin.x + (i2 + 0.5) * dd, m->bmin.y + (j2 + 0.5) * dd);
                if (sk_segment_dist_lb(p, p2, dist[c], dist[c2]) > cl + eps ||
                    sk_edge_index_segment_clear(ix, p, p2, cl)) {
                    eu[ne] = c; ev[ne] = c2; ne++;
                    sk_uf_union(uf, c, c2);
                }
            }
        }
    }
    /* classify each component once */
    comp = SK_NEWZ(a, unsigned char, ncell);
    cellnode = SK_NEW(a, int, ncell);
    if (!comp || !cellnode) { st = SKERRY_E_NOMEM; goto fail; }
    nn = 0;
    for (c = 0; c < ncell; c++) {
        int r;
        cellnode[c] = -1;
        if (dist[c] < 0.0) continue;
        r = sk_uf_find(uf, c);
        if (comp[r] == 0) {
            sk_vec2 p = sk_v2(m->bmin.x + ((c % nx) + 0.5) * dd,
                              m->bmin.y + ((c / nx) + 0.5) * dd);
            comp[r] = sk_edge_index_point_in_water(ix, p) ? 1 : 2;
        }
        if (comp[r] == 1) cellnode[c] = nn++;
    }
    if (nn > prm->max_nodes - 2) { rm->capacity_limit = SKERRY_LIMIT_NODES; st = SKERRY_E_CAPACITY; goto fail; }
    nodes = SK_NEW(a, sk_vec2, nn > 0 ? nn : 1);
    if (!nodes) { st = SKERRY_E_NOMEM; goto fail; }
    for (c = 0; c < ncell; c++)
        if (cellnode[c] >= 0)
            nodes[cellnode[c]] = sk_v2(m->bmin.x + ((c % nx) + 0.5) * dd,
                                       m->bmin.y + ((c / nx) + 0.5) * dd);
    /* keep water edges, renumbered (both ends share a component) */
    {
        int k, kept = 0;
        for (k = 0; k < ne; k++) {
            if (cellnode[eu[k]] < 0) continue;
            eu[kept] = cellnode[eu[k]];
            ev[kept] = cellnode[ev[k]];
            kept++;
        }
        ne = kept;
    }
    st = sk_roadmap_assemble(rm, ix, prm, a, mark, nodes, nn, eu, ev, ne);
    if (st != SKERRY_OK) goto fail;
    rm->generators = 0;
    return SKERRY_OK;
fail:
    sk_arena_reset(a, mark);
    {
        skerry_limit cap = rm->capacity_limit;
        int cand = rm->candidates;
        memset(rm, 0, sizeof *rm);
        rm->capacity_limit = cap;
        rm->candidates = cand;
        rm->start_node = rm->goal_node = -1;
    }
    return st;
}
