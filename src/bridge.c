/* SPDX-License-Identifier: BSD-3-Clause */
/* Roadmap bridges (roadmap.h, sk_roadmap_bridge).
 *
 * Why: the Voronoi roadmap keeps a circumcentre only when it keeps the clearance and
 * an edge only when its segment does. In a channel barely wider than twice the
 * clearance, the medial axis of the sampled generators zigzags around the true one
 * and some of its vertices or edges come closer than the clearance to the shore; the
 * chain along the channel breaks and the channel is lost to every search on the
 * roadmap, however the search measures length (stockholm_vaxholm rand19 at 15.56 m:
 * the route goes round a 3 km island, 12 % longer than the exact shortest one).
 *
 * What: a break leaves chain ends, nodes of degree <= 1 (a Voronoi vertex has degree
 * 3; pruning removes edges). From every such node u, the nodes v within radius_m that
 * are not within SK_BRIDGE_HOPS edges of u are tried in order of distance (at most
 * SK_BRIDGE_TRIES of them); the first max_per_node whose straight segment keeps the
 * clearance (sk_edge_index_segment_clear) become new edges of weight |uv|. A pair is
 * added once. So every new edge is clear by the same test as the roadmap's own edges,
 * and weights stay >= the chord (A*'s heuristic scale is unchanged).
 *
 * Memory: in the arena, O(nn + nhalf): a bucket grid of the nodes, hop marks, the new
 * CSR arrays (the old ones are left in the arena below them). Deterministic: nodes,
 * cells and candidates in index order, ties by index. */
#include <math.h>
#include <string.h>
#include "roadmap.h"

#define SK_BRIDGE_HOPS 3        /* candidates this close in the graph are skipped */
#define SK_BRIDGE_TRIES 4       /* segment queries per chain end at most */
#define SK_BRIDGE_MAX_CAND 8   /* nearest candidates kept per chain end */

typedef struct bgrid {
    double x0, y0, inv;         /* origin, 1 / cell size */
    int nx, ny;
    int *start, *item;          /* counting-sort buckets: start[ncell+1], item[nn] */
} bgrid;

static int cell_of(const bgrid *g, double v0, double org, int n)
{
    double c = (v0 - org) * g->inv;
    int k = c < 0.0 ? 0 : (int)c;
    return k >= n ? n - 1 : k;
}

static skerry_status grid_build(bgrid *g, const sk_roadmap *rm, double cell, sk_arena *a)
{
    sk_vec2 lo = rm->node[0], hi = rm->node[0];
    double ex, ey, ncell;
    int i, n;
    for (i = 1; i < rm->nn; i++) {
        sk_vec2 p = rm->node[i];
        if (p.x < lo.x) lo.x = p.x;
        if (p.y < lo.y) lo.y = p.y;
        if (p.x > hi.x) hi.x = p.x;
        if (p.y > hi.y) hi.y = p.y;
    }
    ex = hi.x - lo.x;
    ey = hi.y - lo.y;
    /* at most about 4 cells a node: coarser cells on a sparse map */
    ncell = (floor(ex / cell) + 1.0) * (floor(ey / cell) + 1.0);
    if (ncell > 4.0 * rm->nn + 16.0) cell *= sqrt(ncell / (4.0 * rm->nn + 16.0)) * 1.01;
    g->x0 = lo.x;
    g->y0 = lo.y;
    g->inv = 1.0 / cell;
    g->nx = (int)floor(ex / cell) + 1;
    g->ny = (int)floor(ey / cell) + 1;
    n = g->nx * g->ny;
    g->start = SK_NEWZ(a, int, (size_t)n + 1);
    g->item = SK_NEW(a, int, rm->nn);
    if (!g->start || !g->item) return SKERRY_E_NOMEM;
    for (i = 0; i < rm->nn; i++) {
        int c = cell_of(g, rm->node[i].x, g->x0, g->nx) * g->ny +
                cell_of(g, rm->node[i].y, g->y0, g->ny);
        g->start[c + 1]++;
    }
    for (i = 0; i < n; i++) g->start[i + 1] += g->start[i];
    for (i = 0; i < rm->nn; i++) {
        int c = cell_of(g, rm->node[i].x, g->x0, g->nx) * g->ny +
                cell_of(g, rm->node[i].y, g->y0, g->ny);
        g->item[g->start[c]++] = i;
    }
    for (i = n; i > 0; i--) g->start[i] = g->start[i - 1];
    g->start[0] = 0;
    return SKERRY_OK;
}

/* marks (stamp) every node within SK_BRIDGE_HOPS edges of u; queue holds nn ints */
static void mark_near(const sk_roadmap *rm, int u, int stamp, int *mark, int *queue)
{
    int head = 0, tail = 0, hop, end;
    mark[u] = stamp;
    queue[tail++] = u;
    for (hop = 0; hop < SK_BRIDGE_HOPS; hop++) {
        end = tail;
        while (head < end) {
            int x = queue[head++], e;
            for (e = rm->adj_start[x]; e < rm->adj_start[x + 1]; e++) {
                int y = rm->adj[e];
                if (mark[y] != stamp) { mark[y] = stamp; queue[tail++] = y; }
            }
        }
    }
}

skerry_status sk_roadmap_bridge(sk_roadmap *rm, sk_edge_index *ix, double clearance_m,
                                double radius_m, int max_per_node, sk_arena *a, int *added)
{
    bgrid g;
    int nn, i, k, ne = 0, cap, *eu, *ev, *mark, *queue, *cid, *nadj, *nstart;
    double *cd, *nw, r2;
    size_t mark0;
    skerry_status st;

    if (added) *added = 0;
    if (!rm || !ix || !a || !rm->node || !rm->adj_start) return SKERRY_E_ARG;
    if (!(clearance_m >= 0.0) || !isfinite(clearance_m) || !(radius_m > 0.0) ||
        !isfinite(radius_m) || max_per_node < 0)
        return SKERRY_E_ARG;
    nn = rm->nn;
    if (nn < 2 || max_per_node == 0) return SKERRY_OK;
    mark0 = sk_arena_mark(a);
    cap = 0;
    for (i = 0; i < nn; i++)
        if (rm->adj_start[i + 1] - rm->adj_start[i] <= 1) cap += max_per_node;
    if (cap == 0) return SKERRY_OK;
    st = grid_build(&g, rm, radius_m, a);
    if (st != SKERRY_OK) goto fail;
    eu = SK_NEW(a, int, cap);
    ev = SK_NEW(a, int, cap);
    mark = SK_NEW(a, int, nn);
    queue = SK_NEW(a, int, nn);
    cid = SK_NEW(a, int, SK_BRIDGE_MAX_CAND);
    cd = SK_NEW(a, double, SK_BRIDGE_MAX_CAND);
    if (!eu || !ev || !mark || !queue || !cid || !cd) { st = SKERRY_E_NOMEM; goto fail; }
    for (i = 0; i < nn; i++) mark[i] = -1;
    r2 = radius_m * radius_m;

    for (i = 0; i < nn; i++) {
        int cx0, cx1, cy0, cy1, cx, cy, nc = 0, tries, got = 0, deg;
        sk_vec2 p = rm->node[i], back = sk_v2(0.0, 0.0);
        deg = rm->adj_start[i + 1] - rm->adj_start[i];
        if (deg > 1) continue;
        /* a chain end looks on along its chain: candidates ahead of it (away from its
           one neighbour) only */
        if (deg == 1) {
            sk_vec2 q = rm->node[rm->adj[rm->adj_start[i]]];
            back = sk_v2(q.x - p.x, q.y - p.y);
        }
        mark_near(rm, i, i, mark, queue);
        cx0 = cell_of(&g, p.x - radius_m, g.x0, g.nx);
        cx1 = cell_of(&g, p.x + radius_m, g.x0, g.nx);
        cy0 = cell_of(&g, p.y - radius_m, g.y0, g.ny);
        cy1 = cell_of(&g, p.y + radius_m, g.y0, g.ny);
        /* the SK_BRIDGE_MAX_CAND nearest unmarked nodes within the radius, sorted by
           (distance, index) by insertion */
        for (cx = cx0; cx <= cx1; cx++) {
            for (cy = cy0; cy <= cy1; cy++) {
                int c = cx * g.ny + cy, q;
                for (q = g.start[c]; q < g.start[c + 1]; q++) {
                    int v = g.item[q], j;
                    double dx, dy, d2;
                    if (mark[v] == i) continue;
                    dx = rm->node[v].x - p.x;
                    dy = rm->node[v].y - p.y;
                    d2 = dx * dx + dy * dy;
                    if (!(d2 <= r2)) continue;
                    if (dx * back.x + dy * back.y >= 0.0) continue;
                    if (nc == SK_BRIDGE_MAX_CAND &&
                        (d2 > cd[nc - 1] || (d2 == cd[nc - 1] && v > cid[nc - 1])))
                        continue;
                    j = nc < SK_BRIDGE_MAX_CAND ? nc++ : nc - 1;
                    while (j > 0 && (cd[j - 1] > d2 || (cd[j - 1] == d2 && cid[j - 1] > v))) {
                        cd[j] = cd[j - 1];
                        cid[j] = cid[j - 1];
                        j--;
                    }
                    cd[j] = d2;
                    cid[j] = v;
                }
            }
        }
        for (tries = 0, k = 0; k < nc && tries < SK_BRIDGE_TRIES && got < max_per_node; k++) {
            int v = cid[k], dup = 0, q;
            /* a pair found from its other end already */
            for (q = 0; q < ne; q++)
                if (eu[q] == v && ev[q] == i) { dup = 1; break; }
            if (dup) { got++; continue; }
            tries++;
            if (!sk_edge_index_segment_clear(ix, p, rm->node[v], clearance_m)) continue;
            if (ne >= cap) { st = SKERRY_E_INTERNAL; goto fail; }
            eu[ne] = i;
            ev[ne] = v;
            ne++;
            got++;
        }
    }
    if (ne == 0) { sk_arena_reset(a, mark0); return SKERRY_OK; }

    /* the new CSR: old half-edges in their order, then the bridges */
    nstart = SK_NEWZ(a, int, (size_t)nn + 1);
    nadj = SK_NEW(a, int, (size_t)rm->nhalf + 2 * (size_t)ne);
    nw = SK_NEW(a, double, (size_t)rm->nhalf + 2 * (size_t)ne);
    if (!nstart || !nadj || !nw) { st = SKERRY_E_NOMEM; goto fail; }
    for (i = 0; i < nn; i++) nstart[i + 1] = rm->adj_start[i + 1] - rm->adj_start[i];
    for (k = 0; k < ne; k++) { nstart[eu[k] + 1]++; nstart[ev[k] + 1]++; }
    for (i = 0; i < nn; i++) nstart[i + 1] += nstart[i];
    for (i = 0; i < nn; i++) {
        int e, o = nstart[i];
        for (e = rm->adj_start[i]; e < rm->adj_start[i + 1]; e++, o++) {
            nadj[o] = rm->adj[e];
            nw[o] = rm->w[e];
        }
        queue[i] = o;                  /* next free slot of node i */
    }
    for (k = 0; k < ne; k++) {
        int u = eu[k], v = ev[k];
        double dx = rm->node[u].x - rm->node[v].x, dy = rm->node[u].y - rm->node[v].y;
        double d = sqrt(dx * dx + dy * dy);
        nadj[queue[u]] = v; nw[queue[u]++] = d;
        nadj[queue[v]] = u; nw[queue[v]++] = d;
    }
    rm->adj_start = nstart;
    rm->adj = nadj;
    rm->w = nw;
    rm->nhalf += 2 * ne;
    if (added) *added = ne;
    return SKERRY_OK;
fail:
    sk_arena_reset(a, mark0);
    return st;
}

/* ---- homotopy of two routes ------------------------------------------------------ */
/* Winding number around q of the closed loop a[0..na-1], then b[nb-1..0] (both run
   from the start to the goal, so the loop closes): signed crossings of the ray from q
   towards +y by the loop's edges (half-open in x). */
static int loop_winding(const sk_vec2 *a, int na, const sk_vec2 *b, int nb, sk_vec2 q)
{
    int i, w = 0, n = na + nb;
    for (i = 0; i < n; i++) {
        sk_vec2 p0 = i < na ? a[i] : b[nb - 1 - (i - na)];
        int j = i + 1 == n ? 0 : i + 1;
        sk_vec2 p1 = j < na ? a[j] : b[nb - 1 - (j - na)];
        double cr;
        if (p0.x <= q.x) {
            if (p1.x > q.x) {
                cr = (p1.y - p0.y) * (q.x - p0.x) - (p1.x - p0.x) * (q.y - p0.y);
                if (cr < 0.0) w++;
            }
        } else if (p1.x <= q.x) {
            cr = (p1.y - p0.y) * (q.x - p0.x) - (p1.x - p0.x) * (q.y - p0.y);
            if (cr > 0.0) w--;
        }
    }
    return w;
}

int sk_route_same_homotopy(const sk_map *m, const sk_vec2 *a, int na, const sk_vec2 *b,
                           int nb)
{
    sk_vec2 lo, hi;
    int r, i;
    if (!m || !a || !b || na < 1 || nb < 1) return 0;
    lo = hi = a[0];
    for (i = 0; i < na + nb; i++) {
        sk_vec2 p = i < na ? a[i] : b[i - na];
        if (p.x < lo.x) lo.x = p.x;
        if (p.y < lo.y) lo.y = p.y;
        if (p.x > hi.x) hi.x = p.x;
        if (p.y > hi.y) hi.y = p.y;
    }
    for (r = 0; r < m->nring; r++) {
        const sk_ring *rg = &m->ring[r];
        sk_vec2 q;
        if (rg->kind != SKERRY_RING_LAND || rg->n < 1) continue;
        /* an island outside the loop's box is not enclosed */
        if (rg->bmax.x < lo.x || rg->bmin.x > hi.x || rg->bmax.y < lo.y || rg->bmin.y > hi.y)
            continue;
        q = m->v[rg->first];
        if (q.x < lo.x || q.x > hi.x || q.y < lo.y || q.y > hi.y) continue;
        if (loop_winding(a, na, b, nb, q) != 0) return 0;
    }
    return 1;
}
