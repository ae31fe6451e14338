/* Voronoi roadmap (DESIGN.md §5, the seed paper's step 1).
 *
 * Generators: every ring edge (boundary, land shells, holes) is cut into
 * ceil(len / dd) equal pieces; the piece ends (ring vertices included) are the
 * generators. Delaunay triangulation of the generators; Voronoi vertices are the
 * triangles' circumcentres, Voronoi edges join the circumcentres of adjacent
 * triangles (dual edges).
 *
 * Pruning. A vertex is kept when it is in water and at least clearance_m from every
 * map edge. Since every map edge is covered by chords of length <= dmax between
 * consecutive generators, and the circumcircle (radius R) holds no generator inside,
 * a chord can enter the circle by at most R - sqrt(R^2 - dmax^2/4). Hence
 *     sqrt(R^2 - dmax^2/4) <= dist(centre, map edges) <= R
 * (the upper bound because the generators lie on map edges). A vertex whose lower
 * bound already exceeds the clearance is kept without a query, one whose R is below
 * the clearance is dropped, and only those in between query the edge index.
 * An edge is kept when its segment keeps the clearance: accepted at once when a
 * lower bound allows it (every point of a Voronoi edge has an empty disc through its
 * two generators, so the same chord argument applies along the edge; see edge_lb),
 * otherwise by sk_edge_index_segment_clear.
 *
 * Water or land is decided once per connected component: vertices joined by a clear
 * segment lie on the same side of every map edge, so one point-in-water query per
 * component (sk_edge_index_point_in_water) classifies all of its vertices; vertices
 * that need a distance query are first tested for water (cheap) so land vertices skip
 * the distance query.
 *
 * Coincident circumcentres (cocircular generators) of adjacent triangles are merged
 * into one node when they lie within 1e-9 of the map size of each other.
 */
#include <math.h>
#include <string.h>
#include "roadmap.h"
#include "delaunay.h"

static double dist2d(sk_vec2 a, sk_vec2 b)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    return sqrt(dx * dx + dy * dy);   /* map coordinates are far from overflow */
}

/* Lower bound on the distance from the dual edge of triangle t's edge j (the
   Voronoi edge between its circumcentre and its neighbour's) to the map edges.
   Every point p of a Voronoi edge between generators ga, gb has an empty disc of
   radius |p - ga| around it, so (as for the vertices) its distance to the map is at
   least sqrt(rho^2 - dmax^2/4), rho = min over the edge of |p - ga|; the endpoint
   bound (da + db - L)/2 also holds. The larger of the two is returned. */
static double edge_lb(const sk_delaunay *dt, int t, int j, const sk_vec2 *cc,
                      const double *dlb, double dmax, double eps)
{
    int u = dt->adj[3 * t + j];
    sk_vec2 ga = dt->pts[dt->tri[3 * t + (j + 1) % 3]];
    double lb = sk_segment_dist_lb(cc[t], cc[u], dlb[t], dlb[u]);
    double rho2 = sk_seg_point_dist2(cc[t], cc[u], ga), q = rho2 - 0.25 * dmax * dmax;
    if (q > 0.0) {
        double lv = sqrt(q) - eps;
        if (lv > lb) lb = lv;
    }
    return lb;
}

skerry_status sk_roadmap_voronoi(sk_roadmap *rm, sk_edge_index *ix,
                                 const sk_roadmap_params *prm, sk_arena *a)
{
    size_t mark;
    skerry_status st;
    const sk_map *m;
    sk_delaunay dt;
    double dd, cl, dmax = 0.0, tol, eps;
    long ngen_l = 0;
    int ngen, r, t, ntri, nn, ne, k;
    sk_vec2 *gen, *cc, *nodes;
    double *dlb;
    int *ufm, *ufc, *eu, *ev, *nodeof;
    unsigned char *keep, *comp;

    if (!rm || !a) return SKERRY_E_ARG;
    memset(rm, 0, sizeof *rm);
    rm->start_node = rm->goal_node = -1;
    st = sk_roadmap_check(ix, prm);
    if (st != SKERRY_OK) return st;
    m = ix->map;
    dd = prm->dd_m;
    cl = prm->clearance_m;
    tol = 1e-9 * ((m->bmax.x - m->bmin.x) + (m->bmax.y - m->bmin.y) + dd);
    eps = tol;

    /* count the generators first: the capacity check comes before any work */
    for (r = 0; r < m->nring; r++) {
        const sk_ring *rg = &m->ring[r];
        int i;
        for (i = 0; i < rg->n; i++) {
            sk_vec2 p = m->v[rg->first + i], q = m->v[rg->first + (i + 1) % rg->n];
            double len = dist2d(p, q), pieces = ceil(len / dd);
            if (!(pieces >= 1.0)) pieces = 1.0;
            if (pieces > (double)prm->max_generators) pieces = (double)prm->max_generators + 1.0;
            ngen_l += (long)pieces;
            if (ngen_l > (long)prm->max_generators) {
                rm->capacity_limit = "max_generators";
                return SKERRY_E_CAPACITY;
            }
        }
    }
    ngen = (int)ngen_l;
    rm->generators = ngen;

    mark = sk_arena_mark(a);
    gen = SK_NEW(a, sk_vec2, ngen > 0 ? ngen : 1);
    if (!gen) { st = SKERRY_E_NOMEM; goto fail; }
    k = 0;
    for (r = 0; r < m->nring; r++) {
        const sk_ring *rg = &m->ring[r];
        int i;
        for (i = 0; i < rg->n; i++) {
            sk_vec2 p = m->v[rg->first + i], q = m->v[rg->first + (i + 1) % rg->n];
            double len = dist2d(p, q);
            int pieces = (int)ceil(len / dd), s;
            if (pieces < 1) pieces = 1;
            if (len / pieces > dmax) dmax = len / pieces;
            for (s = 0; s < pieces && k < ngen; s++) {
                double f = (double)s / (double)pieces;
                gen[k++] = sk_v2(p.x + f * (q.x - p.x), p.y + f * (q.y - p.y));
            }
        }
    }
    if (k != ngen) { st = SKERRY_E_INTERNAL; goto fail; }

    memset(&dt, 0, sizeof dt);
    if (ngen >= 3) {
        st = sk_delaunay_build(&dt, gen, ngen, a);
        if (st != SKERRY_OK) goto fail;
    }
    ntri = dt.ntri;
    rm->candidates = ntri;

    cc = SK_NEW(a, sk_vec2, ntri > 0 ? ntri : 1);
    dlb = SK_NEW(a, double, ntri > 0 ? ntri : 1);
    keep = SK_NEW(a, unsigned char, ntri > 0 ? ntri : 1);
    ufm = SK_NEW(a, int, ntri > 0 ? ntri : 1);
    ufc = SK_NEW(a, int, ntri > 0 ? ntri : 1);
    if (!cc || !dlb || !keep || !ufm || !ufc) { st = SKERRY_E_NOMEM; goto fail; }

    /* vertices: circumcentres with clearance */
    for (t = 0; t < ntri; t++) {
        sk_vec2 c = sk_delaunay_circumcentre(&dt, t), g0 = dt.pts[dt.tri[3 * t]];
        double R = dist2d(c, g0), lb = 0.0;
        cc[t] = c;
        ufm[t] = ufc[t] = t;
        keep[t] = 0;
        dlb[t] = 0.0;
        if (!isfinite(c.x) || !isfinite(c.y)) continue;
        if (c.x < m->bmin.x || c.x > m->bmax.x || c.y < m->bmin.y || c.y > m->bmax.y) continue;
        if (R < cl - eps) continue;                    /* upper bound below clearance */
        if (2.0 * R > dmax) lb = sqrt(R * R - 0.25 * dmax * dmax) - eps;
        if (lb > cl && (cl > 0.0 || lb > 0.0)) {
            keep[t] = 1;
            dlb[t] = lb;
        } else if (sk_edge_index_point_in_water(ix, c)) {   /* cheap: one cell */
            /* the exact distance is at most R (g0 lies on a map edge), so searching
               out to R finds it */
            double d = sk_edge_index_point_dist(ix, c, R + eps);
            if (d >= cl && (cl > 0.0 || d > 0.0)) { keep[t] = 1; dlb[t] = d; }
        }
    }

    /* dual edges: merge coincident centres, keep clear segments */
    eu = SK_NEW(a, int, (3 * (size_t)ntri) / 2 + 1);
    ev = SK_NEW(a, int, (3 * (size_t)ntri) / 2 + 1);
    if (!eu || !ev) { st = SKERRY_E_NOMEM; goto fail; }
    ne = 0;
    for (t = 0; t < ntri; t++) {
        int j;
        if (!keep[t]) continue;
        for (j = 0; j < 3; j++) {
            int u = dt.adj[3 * t + j];
            double L;
            if (u <= t || !keep[u]) continue;
            L = dist2d(cc[t], cc[u]);
            if (L <= tol) {
                sk_uf_union(ufm, t, u);
                sk_uf_union(ufc, t, u);
            } else if (edge_lb(&dt, t, j, cc, dlb, dmax, eps) > cl + eps ||
                       sk_edge_index_segment_clear(ix, cc[t], cc[u], cl)) {
                if (ne >= (3 * ntri) / 2 + 1) { st = SKERRY_E_INTERNAL; goto fail; }
                eu[ne] = t; ev[ne] = u; ne++;
                sk_uf_union(ufc, t, u);
            }
        }
    }

    /* water components, node numbering (one node per merged group) */
    comp = SK_NEWZ(a, unsigned char, ntri > 0 ? ntri : 1);
    nodeof = SK_NEW(a, int, ntri > 0 ? ntri : 1);
    if (!comp || !nodeof) { st = SKERRY_E_NOMEM; goto fail; }
    nn = 0;
    for (t = 0; t < ntri; t++) {
        int rc;
        nodeof[t] = -1;
        if (!keep[t]) continue;
        rc = sk_uf_find(ufc, t);
        if (comp[rc] == 0) comp[rc] = sk_edge_index_point_in_water(ix, cc[rc]) ? 1 : 2;
        if (comp[rc] != 1) continue;
        if (sk_uf_find(ufm, t) == t) nodeof[t] = nn++;   /* roots come first (smallest index) */
    }
    for (t = 0; t < ntri; t++)
        if (keep[t] && comp[sk_uf_find(ufc, t)] == 1 && nodeof[t] < 0)
            nodeof[t] = nodeof[sk_uf_find(ufm, t)];
    if (nn > prm->max_nodes - 2) { rm->capacity_limit = "max_nodes"; st = SKERRY_E_CAPACITY; goto fail; }
    nodes = SK_NEW(a, sk_vec2, nn > 0 ? nn : 1);
    if (!nodes) { st = SKERRY_E_NOMEM; goto fail; }
    for (t = 0; t < ntri; t++)
        if (nodeof[t] >= 0 && sk_uf_find(ufm, t) == t) nodes[nodeof[t]] = cc[t];
    {
        int kept = 0;
        for (k = 0; k < ne; k++) {
            int u = nodeof[eu[k]], v = nodeof[ev[k]];
            if (u < 0 || v < 0 || u == v) continue;
            eu[kept] = u; ev[kept] = v; kept++;
        }
        ne = kept;
    }
    st = sk_roadmap_assemble(rm, ix, prm, a, mark, nodes, nn, eu, ev, ne);
    if (st != SKERRY_OK) goto fail;
    rm->generators = ngen;
    rm->candidates = ntri;
    return SKERRY_OK;
fail:
    sk_arena_reset(a, mark);
    {
        const char *cap = rm->capacity_limit;
        int g = rm->generators, cand = rm->candidates;
        memset(rm, 0, sizeof *rm);
        rm->capacity_limit = cap;
        rm->generators = g;
        rm->candidates = cand;
        rm->start_node = rm->goal_node = -1;
    }
    return st;
}
