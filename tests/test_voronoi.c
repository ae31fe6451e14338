/* SPDX-License-Identifier: BSD-3-Clause */
/* Voronoi roadmap: generators against an independent placement oracle (arc length,
   and the vertex rule) and their properties (on the ring, <= dd apart by arc length,
   >= 3 per ring, corners kept, the bounds the pruning relies on), every node in water
   with clearance and every edge clear (brute force over all map edges), every free
   circumcentre of the Delaunay triangulation is a node and every clear dual edge an
   edge, start/goal joined to their nearest visible nodes, A* path never enters land;
   errors, capacities, out-of-memory loop; the real maps: Stavanger's paper route
   through the narrow passage, and every random scenario of every map routed. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "roadmap.h"
#include "refine.h"
#include "delaunay.h"
#include "roadmap_oracle.h"
#include "support/oracle.h"
#include "geojson.h"
#include "support/maps.h"
#include "scenarios.h"

static unsigned char pool[96 << 20];

static or_fixture F;

#define SK_TEST_PI 3.14159265358979323846

static void setup_desc(const skerry_map_desc *d) { or_fixture_setup(&F, pool, sizeof pool, d); }

static void setup_synth(void)
{
    skerry_map_desc d;
    or_synth_map(&d);
    setup_desc(&d);
}

static sk_voronoi_opts opts(int placement, double convex_deg, double reflex_deg)
{
    sk_voronoi_opts o;
    sk_voronoi_opts_default(&o);
    o.placement = placement;
    o.convex_deg = convex_deg;
    o.reflex_deg = reflex_deg;
    return o;
}

static int has_edge(const sk_roadmap *rm, int u, int v)
{
    int k;
    for (k = rm->adj_start[u]; k < rm->adj_start[u + 1]; k++)
        if (rm->adj[k] == v) return 1;
    return 0;
}

/* generators by the vertex rule (independent of voronoi.c): each ring edge in
   ceil(len/dd) equal pieces, piece starts are generators */
static int make_generators(const skerry_map_desc *d, double dd, sk_vec2 *out, int cap)
{
    int r, i, n = 0;
    for (r = 0; r < d->nrings; r++) {
        const skerry_point *v = d->pts + d->rings[r].first;
        int c = d->rings[r].count;
        for (i = 0; i < c; i++) {
            const skerry_point *p = &v[i], *q = &v[(i + 1) % c];
            double len = hypot(q->north_m - p->north_m, q->east_m - p->east_m);
            int k, m = (int)ceil(len / dd);
            if (m < 1) m = 1;
            for (k = 0; k < m; k++) {
                double f = (double)k / m;
                if (out && n < cap)
                    out[n] = sk_v2(p->north_m + f * (q->north_m - p->north_m),
                                   p->east_m + f * (q->east_m - p->east_m));
                n++;
            }
        }
    }
    return n;
}

/* ---- generator placement oracles ------------------------------------------------- */

/* turn of ring r at vertex i, radians in [0, pi] (the definition of the rule) */
static double ring_turn(const sk_map *m, int r, int i)
{
    const sk_ring *R = &m->ring[r];
    sk_vec2 p = m->v[R->first + (i + R->n - 1) % R->n], c = m->v[R->first + i];
    sk_vec2 q = m->v[R->first + (i + 1) % R->n];
    double ax = c.x - p.x, ay = c.y - p.y, bx = q.x - c.x, by = q.y - c.y;
    return atan2(fabs(ax * by - ay * bx), ax * bx + ay * by);
}

/* minus the cosine of the turn at vertex i: the rule's measure of sharpness */
static double ring_sharpness(const sk_map *m, int r, int i)
{
    const sk_ring *R = &m->ring[r];
    sk_vec2 p = m->v[R->first + (i + R->n - 1) % R->n], c = m->v[R->first + i];
    sk_vec2 q = m->v[R->first + (i + 1) % R->n];
    double ax = c.x - p.x, ay = c.y - p.y, bx = q.x - c.x, by = q.y - c.y;
    double l = sqrt((ax * ax + ay * ay) * (bx * bx + by * by));
    return l > 0.0 ? -(ax * bx + ay * by) / l : -1.0;
}

/* default arc-length rule, written independently of voronoi.c: per ring (map order),
   start at the sharpest vertex (first one on ties), perimeter P, g = max(3,
   ceil(P/dd)) generators at arc lengths k P / g, located by bisection on the
   cumulative arc lengths. */
static int arc_generators(const sk_map *m, double dd, sk_vec2 *out, int cap)
{
    static double cum[200001];
    int r, n = 0;
    for (r = 0; r < m->nring; r++) {
        const sk_ring *R = &m->ring[r];
        int i, s = 0, g, k;
        double best = -2.0, P;
        assert_true(R->n <= 200000);
        for (i = 0; i < R->n; i++)
            if (ring_sharpness(m, r, i) > best) { best = ring_sharpness(m, r, i); s = i; }
        cum[0] = 0.0;
        for (i = 0; i < R->n; i++) {
            sk_vec2 a = m->v[R->first + (s + i) % R->n], b = m->v[R->first + (s + i + 1) % R->n];
            cum[i + 1] = cum[i] + hypot(b.x - a.x, b.y - a.y);
        }
        P = cum[R->n];
        g = (int)ceil(P / dd);
        if (g < 3) g = 3;
        for (k = 0; k < g; k++) {
            double t = P * k / g, f;
            int lo = 0, hi = R->n;          /* cum[lo] <= t < cum[hi] */
            sk_vec2 a, b;
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (cum[mid] <= t) lo = mid; else hi = mid;
            }
            a = m->v[R->first + (s + lo) % R->n];
            b = m->v[R->first + (s + lo + 1) % R->n];
            f = cum[lo + 1] > cum[lo] ? (t - cum[lo]) / (cum[lo + 1] - cum[lo]) : 0.0;
            if (out && n < cap) out[n] = sk_v2(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
            n++;
        }
    }
    return n;
}

/* arc-length parameter of point g on ring r (from vertex 0), or -1 if g is farther
   than tol from the ring */
static double ring_param(const sk_map *m, int r, sk_vec2 g, double tol)
{
    const sk_ring *R = &m->ring[r];
    double acc = 0.0, bestd = HUGE_VAL, bestt = -1.0;
    int i;
    for (i = 0; i < R->n; i++) {
        sk_vec2 a = m->v[R->first + i], b = m->v[R->first + (i + 1) % R->n];
        double L = hypot(b.x - a.x, b.y - a.y), t = 0.0, d;
        if (L > 0.0) t = ((g.x - a.x) * (b.x - a.x) + (g.y - a.y) * (b.y - a.y)) / (L * L);
        if (t < 0.0) t = 0.0;
        if (t > 1.0) t = 1.0;
        d = hypot(a.x + t * (b.x - a.x) - g.x, a.y + t * (b.y - a.y) - g.y);
        if (d < bestd) { bestd = d; bestt = acc + t * L; }
        acc += L;
    }
    return bestd <= tol ? bestt : -1.0;
}

/* Properties of sk_voronoi_generators on map m, ring by ring (each ring alone as a
   one-ring map; their concatenation must be the whole map's output):
   - every generator lies on its ring, in increasing arc order from the first one;
   - consecutive generators (and the last to the first) are <= dd apart by arc
     length, and at least 3 per ring;
   - with corners, every corner vertex is a generator;
   - the reported bounds hold for every piece: arc <= smax, chord <= cmax, the ring
     vertices inside a piece within hmax of its chord (brute force).
   Returns the total count. */
static long check_placement(const sk_map *m, double dd, const sk_voronoi_opts *o)
{
    static sk_vec2 all[300000], one[300000];
    static double par[300000];
    sk_gen_stats gs;
    long n = sk_voronoi_generators(m, dd, o, NULL, 300000, &gs), k = 0;
    int r;
    assert_true(n > 0);
    assert_int_equal(sk_voronoi_generators(m, dd, o, all, n, &gs), n);
    for (r = 0; r < m->nring; r++) {
        sk_map m1 = *m;
        const sk_ring *R = &m->ring[r];
        double P = 0.0, tol = 1e-6 * (1.0 + fabs(m->bmax.x) + fabs(m->bmax.y));
        long c, j;
        int i;
        m1.ring = (sk_ring *)&m->ring[r];
        m1.nring = 1;
        c = sk_voronoi_generators(&m1, dd, o, one, 300000, NULL);
        assert_true(c >= 3 && k + c <= n);
        for (i = 0; i < R->n; i++) {
            sk_vec2 a = m->v[R->first + i], b = m->v[R->first + (i + 1) % R->n];
            P += hypot(b.x - a.x, b.y - a.y);
        }
        for (j = 0; j < c; j++) {
            assert_memory_equal(&one[j], &all[k + j], sizeof one[j]);
            par[j] = ring_param(m, r, one[j], tol);
            if (par[j] < 0.0) fail_msg("ring %d generator %ld is off the ring", r, j);
        }
        /* arc position relative to the first generator: increasing */
        for (j = c - 1; j >= 0; j--) {
            par[j] -= par[0];
            if (par[j] < 0.0) par[j] += P;
        }
        for (j = 1; j < c; j++)
            if (!(par[j] > par[j - 1]))
                fail_msg("ring %d: generator %ld not after generator %ld by arc", r, j, j - 1);
        for (j = 0; j < c; j++) {      /* arc gap to the next generator, cyclically */
            double t0 = par[j], gap = (j + 1 < c ? par[j + 1] : P) - t0, chord;
            sk_vec2 g0 = one[j], g1 = one[(j + 1) % c];
            double acc = 0.0, base = ring_param(m, r, one[0], tol);
            if (!(gap > 0.0 && gap <= dd * (1.0 + 1e-9) + tol))
                fail_msg("ring %d (%d vertices, perimeter %.3f m, %ld generators): generators "
                         "%ld, %ld are %.6f m apart by arc (dd %.1f)", r, R->n, P, c, j,
                         (j + 1) % c, gap, dd);
            assert_true(gap <= gs.smax_m * (1.0 + 1e-9) + tol);
            chord = hypot(g1.x - g0.x, g1.y - g0.y);
            assert_true(chord <= gs.cmax_m * (1.0 + 1e-9) + tol);
            for (i = 0; i < R->n; i++) {       /* ring vertices inside the piece */
                sk_vec2 v = m->v[R->first + i];
                double rel = acc - base - t0;
                while (rel < 0.0) rel += P;
                if (rel > tol && rel < gap - tol) {
                    double d2 = or_pseg_d2(v.x, v.y, g0.x, g0.y, g1.x, g1.y);
                    if (sqrt(d2) > gs.hmax_m + tol)
                        fail_msg("ring %d vertex %d is %.3f m from its piece's chord (hmax %.3f)",
                                 r, i, sqrt(d2), gs.hmax_m);
                }
                acc += hypot(m->v[R->first + (i + 1) % R->n].x - v.x,
                             m->v[R->first + (i + 1) % R->n].y - v.y);
            }
        }
        if (o && o->placement == SK_GEN_ARC)     /* corners are generators */
            for (i = 0; i < R->n; i++) {
                double t = ring_turn(m, r, i), lim;
                sk_vec2 a = m->v[R->first + (i + R->n - 1) % R->n], b = m->v[R->first + i];
                sk_vec2 q = m->v[R->first + (i + 1) % R->n];
                int left = (b.x - a.x) * (q.y - b.y) - (b.y - a.y) * (q.x - b.x) > 0.0;
                int convex = R->kind == SKERRY_RING_BOUNDARY ? !left : left, found = 0;
                lim = (convex ? o->convex_deg : o->reflex_deg);
                if (lim >= 180.0) continue;         /* that kind of corner is off */
                lim *= SK_TEST_PI / 180.0;
                if (!(t >= lim && t > 0.0)) continue;
                for (j = 0; j < c && !found; j++)
                    found = one[j].x == b.x && one[j].y == b.y;
                if (!found) fail_msg("ring %d corner %d (turn %.1f deg) is no generator", r, i,
                                     t * 180.0 / SK_TEST_PI);
            }
        k += c;
    }
    assert_int_equal(k, n);
    return n;
}

/* same generators (index by index, within tol) */
static void same_generators(const sk_vec2 *a, const sk_vec2 *b, int n, double tol)
{
    int i;
    for (i = 0; i < n; i++)
        if (hypot(a[i].x - b[i].x, a[i].y - b[i].y) > tol)
            fail_msg("generator %d: (%.9f, %.9f) vs oracle (%.9f, %.9f)", i, a[i].x, a[i].y,
                     b[i].x, b[i].y);
}

/* the library's generators for the built map F.m, checked against the arc oracle
   (default placement) or the vertex rule; returned in a static buffer */
static sk_vec2 GEN[300000], GEN_OR[300000];
static int checked_generators(double dd, const sk_voronoi_opts *o)
{
    long n = check_placement(&F.m, dd, o);
    int no;
    assert_true(n <= 300000);
    assert_int_equal(sk_voronoi_generators(&F.m, dd, o, GEN, n, NULL), n);
    if (!o || o->placement == SK_GEN_ARC) {
        if (!o || (o->convex_deg >= 180.0 && o->reflex_deg >= 180.0)) {
            no = arc_generators(&F.m, dd, GEN_OR, 300000);
            assert_int_equal(n, no);
            same_generators(GEN, GEN_OR, no, 1e-6);
        }
    } else {
        /* the vertex rule counted on the input description (independent ring order) */
        assert_int_equal(n, make_generators(&F.d, dd, NULL, 0));
    }
    return (int)n;
}

static sk_vec2 circumcentre(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    double d = 2.0 * (bx * cy - by * cx);
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    return sk_v2(a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d);
}

static int nearest_node(const sk_roadmap *rm, sk_vec2 p, double tol)
{
    int i, best = -1;
    double bd = tol;
    for (i = 0; i < rm->nn - 2; i++) {
        double dd = hypot(rm->node[i].x - p.x, rm->node[i].y - p.y);
        if (dd <= bd) { bd = dd; best = i; }
    }
    return best;
}

/* Every circumcentre that is clearly free (in water, >= cl + 1e-6 from every map
   edge, by brute force) is a node; every dual edge between two such centres whose
   segment clearly keeps the clearance is an edge. */
static void complete_against_delaunay(const sk_roadmap *rm, const sk_vec2 *gen, int n,
                                      double cl)
{
    static sk_vec2 cc[400000];
    static int node_of[400000];
    sk_delaunay dt;
    size_t mark = sk_arena_mark(&F.a);
    int t, j, nfree = 0, nedge = 0;
    assert_int_equal(rm->generators, n);
    assert_int_equal(sk_delaunay_build(&dt, gen, n, &F.a), SKERRY_OK);
    assert_true(dt.ntri <= 400000);
    assert_int_equal(rm->candidates, dt.ntri);
    for (t = 0; t < dt.ntri; t++) {
        sk_vec2 c = circumcentre(gen[dt.tri[3 * t]], gen[dt.tri[3 * t + 1]], gen[dt.tri[3 * t + 2]]);
        cc[t] = c;
        node_of[t] = -1;
        if (or_in_water(&F.d, c.x, c.y) && or_point_dist(&F.d, c.x, c.y) >= cl + 1e-6) {
            node_of[t] = nearest_node(rm, c, 1e-5);
            if (node_of[t] < 0) fail_msg("free circumcentre (%.3f, %.3f) of triangle %d is not a node", c.x, c.y, t);
            nfree++;
        }
    }
    for (t = 0; t < dt.ntri; t++)
        for (j = 0; j < 3; j++) {
            int u = dt.adj[3 * t + j];
            if (u <= t || node_of[t] < 0 || node_of[u] < 0 || node_of[t] == node_of[u]) continue;
            if (or_seg_dist(&F.d, cc[t], cc[u]) >= cl + 1e-6) {
                if (!has_edge(rm, node_of[t], node_of[u]))
                    fail_msg("clear dual edge %d-%d missing", t, u);
                nedge++;
            }
        }
    assert_true(nfree > 0 && nedge > 0);
    sk_arena_reset(&F.a, mark);
}

/* start/goal joined to nearest visible nodes: no unconnected node nearer than the
   farthest connected one is visible (brute force) */
static void ends_connect_to_nearest_visible(const sk_roadmap *rm, int end, double cl)
{
    int k, i, deg = rm->adj_start[end + 1] - rm->adj_start[end];
    double far = 0.0;
    sk_vec2 p = rm->node[end];
    assert_true(deg >= 1 && deg <= SK_ROADMAP_CONNECT_K + 1);
    for (k = rm->adj_start[end]; k < rm->adj_start[end + 1]; k++)
        if (rm->adj[k] < rm->nn - 2 && rm->w[k] > far) far = rm->w[k];
    for (i = 0; i < rm->nn - 2; i++) {
        double d = hypot(rm->node[i].x - p.x, rm->node[i].y - p.y);
        if (d < far - 1e-9 && !has_edge(rm, end, i)) {
            double sd = or_seg_dist(&F.d, p, rm->node[i]);
            if (sd >= cl + 1e-6) fail_msg("node %d at %.1f m is visible but not joined", i, d);
        }
    }
}

static void synthetic_roadmap_is_free_complete_and_routes(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(100.0, 17.3, 700.0, 200.0, 700.0, 1200.0);
    double len, straight = 1000.0;
    int n;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    n = checked_generators(100.0, NULL);
    assert_int_equal(rm.generators, n);
    or_check_roadmap(&F.d, &rm, 17.3);
    complete_against_delaunay(&rm, GEN, n, 17.3);
    ends_connect_to_nearest_visible(&rm, rm.start_node, 17.3);
    ends_connect_to_nearest_visible(&rm, rm.goal_node, 17.3);
    len = or_check_path(&F.d, &rm, &F.a, 17.3);
    /* a Voronoi path follows the medial axis: never shorter than the exact shortest
       path with the same clearance, and within a sane factor of it */
    {
        sk_oracle *o = sk_oracle_new(&F.m, 17.3);
        double opt;
        assert_non_null(o);
        opt = sk_oracle_shortest(o, p.start, p.goal, NULL, NULL);
        sk_oracle_free(o);
        print_message("synthetic voronoi: %d generators, %d nodes, path %.1f m, "
                      "shortest %.1f m\n", rm.generators, rm.nn - 2, len, opt);
        assert_true(opt > 0.0);
        assert_true(len >= opt * (1.0 - 1e-6) && len >= straight);
        assert_true(len < 2.0 * opt);
    }
}

static void other_spacings_and_clearances(void **state)
{
    static const double dds[] = { 37.0, 250.0, 1000.0 }, cls[] = { 5.0, 30.0, 1.0 };
    int i;
    (void)state;
    for (i = 0; i < 3; i++) {
        sk_roadmap rm;
        sk_roadmap_params p = or_params(dds[i], cls[i], 100.0, 100.0, 2900.0, 1500.0);
        setup_synth();
        assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
        or_check_roadmap(&F.d, &rm, cls[i]);
        complete_against_delaunay(&rm, GEN, checked_generators(dds[i], NULL), cls[i]);
        or_check_path(&F.d, &rm, &F.a, cls[i]);
    }
}

static void enclosed_water_has_nodes_but_no_route(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(50.0, 17.3, 2350.0, 2550.0, 2900.0, 1500.0);
    int i, inside = 0, *path, np;
    double len;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &rm, 17.3);
    for (i = 0; i < rm.nn - 2; i++)
        if (rm.node[i].x > 2100 && rm.node[i].x < 2600 && rm.node[i].y > 2400 && rm.node[i].y < 2700)
            inside++;
    assert_true(inside > 0);
    assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &F.a, &path, &np, &len),
                     SKERRY_E_NOPATH);
}

static void direct_edge_and_determinism(void **state)
{
    sk_roadmap r1, r2;
    sk_roadmap_params p = or_params(100.0, 17.3, 100.0, 100.0, 100.0, 2900.0);
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&r1, &F.ix, &p, &F.a), SKERRY_OK);
    assert_int_equal(sk_roadmap_voronoi(&r2, &F.ix, &p, &F.a), SKERRY_OK);
    assert_true(has_edge(&r1, r1.start_node, r1.goal_node));
    assert_true(fabs(or_check_path(&F.d, &r1, &F.a, 17.3) - 2800.0) < 1e-6);
    assert_int_equal(r1.nn, r2.nn);
    assert_int_equal(r1.nhalf, r2.nhalf);
    assert_memory_equal(r1.node, r2.node, (size_t)r1.nn * sizeof *r1.node);
    assert_memory_equal(r1.adj_start, r2.adj_start, (size_t)(r1.nn + 1) * sizeof(int));
    assert_memory_equal(r1.adj, r2.adj, (size_t)r1.nhalf * sizeof(int));
}

static void errors_and_capacities(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p;
    size_t used;
    int ngen;
    (void)state;
    setup_synth();
    used = F.a.used;
    p = or_params(100.0, 17.3, 700.0, 700.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_START);
    p = or_params(100.0, 17.3, 100.0, 100.0, 1800.0, 1600.0);    /* goal on triangle B */
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_GOAL);
    p = or_params(-1.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_ARG);
    p = or_params(100.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    ngen = arc_generators(&F.m, 100.0, NULL, 0);
    p.max_generators = ngen - 1;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_CAPACITY);
    assert_int_equal(rm.capacity_limit, SKERRY_LIMIT_GENERATORS);
    p.max_generators = ngen;
    p.max_nodes = 10;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_CAPACITY);
    assert_int_equal(rm.capacity_limit, SKERRY_LIMIT_NODES);
    assert_int_equal(F.a.used, used);
    p.max_nodes = 1 << 20;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
}

static void out_of_memory_at_every_allocation(void **state)
{
    sk_roadmap rm, ref;
    sk_roadmap_params p = or_params(100.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&ref, &F.ix, &p, &F.a), SKERRY_OK);
    assert_true(or_fail_each_allocation(&F, sk_roadmap_voronoi, &p, &ref, &rm, 400) < 400);
}

/* ---- the real map ------------------------------------------------------------------ */

static geojson_map GJ;

static int load_stavanger(void) { return or_load_stavanger(&F, pool, sizeof pool, &GJ); }

static int load_stavanger_raw(void)
{
    skerry_error err;
    geojson_free(&GJ);
    memset(&GJ, 0, sizeof GJ);
    if (geojson_load_file("../maps/stavanger_north_osm.geojson", NULL, &GJ, &err) != SKERRY_OK) {
        print_message("%s\n", err.msg);
        return 0;
    }
    setup_desc(&GJ.desc);
    return 1;
}

/* The paper scenario's narrow passage: the narrowest cross-section of the exact
   shortest route (clearance 20 m) is 151 m between the shore points (2161.7, -1811.1)
   and (2312.2, -1825.7) (found by measuring, along the oracle's route, the nearest
   land on either side). The gate is the segment between them, all water but for its
   ends on the two shores; a route crossing it goes through the passage. */
static const sk_vec2 GATE1 = { 2161.7, -1811.1 }, GATE2 = { 2312.2, -1825.7 };

static int seg_cross(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    double o1 = or_orient(a.x, a.y, b.x, b.y, c.x, c.y), o2 = or_orient(a.x, a.y, b.x, b.y, d.x, d.y);
    double o3 = or_orient(c.x, c.y, d.x, d.y, a.x, a.y), o4 = or_orient(c.x, c.y, d.x, d.y, b.x, b.y);
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

static int gate_crossings(const sk_vec2 *p, int n)
{
    int i, hit = 0;
    for (i = 0; i + 1 < n; i++) hit += seg_cross(p[i], p[i + 1], GATE1, GATE2);
    return hit;
}

/* the A* path of rm as points (arena) */
static sk_vec2 *astar_points(const sk_roadmap *rm, int *np)
{
    int *path, k;
    double len;
    sk_vec2 *pts;
    assert_int_equal(sk_astar(rm, rm->start_node, rm->goal_node, &F.a, &path, np, &len), SKERRY_OK);
    pts = SK_NEW(&F.a, sk_vec2, *np);
    assert_non_null(pts);
    for (k = 0; k < *np; k++) pts[k] = rm->node[path[k]];
    return pts;
}

/* ---- strait nodes -------------------------------------------------------------------
   A wall of land across the map with a 45 m strait through it, 800 m long; its two
   sides get generators 100 m and 95 m apart (the lower block is shorter), so the
   Delaunay triangles zig-zag across the strait and their circumcentres fall outside
   it; 200 m gaps at the map edge leave a long way round. At clearance 20 m (the
   strait's half width is 22.5 m) the exact shortest path goes through the strait. */
static const skerry_point strait_pts[] = {
    { 0, 0 }, { 3000, 0 }, { 3000, 3000 }, { 0, 3000 },
    { 1000, 200 }, { 1800, 200 }, { 1800, 1480 }, { 1000, 1480 },
    { 1030, 1525 }, { 1790, 1525 }, { 1790, 2800 }, { 1030, 2800 },
};
static const skerry_ring strait_rings[] = {
    { SKERRY_RING_BOUNDARY, 0, 4, 0, -1 },
    { SKERRY_RING_LAND, 4, 4, 0, -1 },
    { SKERRY_RING_LAND, 8, 4, 0, -1 },
};

static void setup_strait(void)
{
    skerry_map_desc d;
    memset(&d, 0, sizeof d);
    d.pts = strait_pts;
    d.npts = (int)(sizeof strait_pts / sizeof strait_pts[0]);
    d.rings = strait_rings;
    d.nrings = (int)(sizeof strait_rings / sizeof strait_rings[0]);
    d.source = "strait";
    setup_desc(&d);
}

static skerry_status voronoi_straits(sk_roadmap *rm, sk_edge_index *ix,
                                     const sk_roadmap_params *prm, sk_arena *a)
{
    sk_voronoi_opts o;
    sk_voronoi_opts_default(&o);
    o.straits = 1;
    return sk_roadmap_voronoi_ex(rm, ix, prm, &o, a);
}

/* nodes of rm strictly inside the strait (between the blocks' ends) */
static int nodes_in_strait(const sk_roadmap *rm)
{
    int i, n = 0;
    for (i = 0; i < rm->nn - 2; i++)
        n += rm->node[i].x > 1030.0 && rm->node[i].x < 1790.0 && rm->node[i].y > 1480.0 &&
             rm->node[i].y < 1525.0;
    return n;
}

static void strait_nodes_keep_a_narrow_strait(void **state)
{
    sk_roadmap plain, rm, ref;
    sk_roadmap_params p = or_params(100.0, 20.0, 500.0, 1100.0, 2500.0, 1900.0);
    sk_oracle *o;
    double opt, len_plain, len;
    size_t mark;
    (void)state;
    setup_strait();
    o = sk_oracle_new(&F.m, 20.0);
    assert_non_null(o);
    opt = sk_oracle_shortest(o, p.start, p.goal, NULL, NULL);
    sk_oracle_free(o);
    assert_true(opt > 0.0 && opt < 2300.0);          /* through the strait */
    /* the seed's roadmap has no node in the strait and goes round */
    assert_int_equal(sk_roadmap_voronoi(&plain, &F.ix, &p, &F.a), SKERRY_OK);
    assert_int_equal(plain.strait_nodes, 0);
    assert_int_equal(nodes_in_strait(&plain), 0);
    len_plain = or_check_path(&F.d, &plain, &F.a, 20.0);
    assert_true(len_plain > 1.5 * opt);
    /* with strait nodes: a chain along the strait, every node and edge free (brute
       force), and the path through it */
    mark = sk_arena_mark(&F.a);
    assert_int_equal(voronoi_straits(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &rm, 20.0);
    assert_true(rm.strait_nodes >= 8);                /* one per crossing, 95-100 m apart */
    assert_true(nodes_in_strait(&rm) >= 8);
    len = or_check_path(&F.d, &rm, &F.a, 20.0);
    assert_true(len >= opt * (1.0 - 1e-9) && len < 1.3 * opt);
    /* the refinement of that A* path is the exact route, within 1 % */
    {
        int *path = NULL, np = 0, i;
        double l2;
        sk_vec2 *pts;
        sk_refine_params rp;
        sk_refine_result rr;
        assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &F.a, &path, &np, &l2),
                         SKERRY_OK);
        pts = SK_NEW(&F.a, sk_vec2, np);
        assert_non_null(pts);
        for (i = 0; i < np; i++) pts[i] = rm.node[path[i]];
        sk_refine_params_default(&rp, 20.0);
        assert_int_equal(sk_refine(pts, np, &F.ix, &rp, &F.a, &rr), SKERRY_OK);
        print_message("strait: exact %.1f m, seed roadmap %.1f m, with %d strait nodes "
                      "%.1f m, refined %.1f m\n", opt, len_plain, rm.strait_nodes, len,
                      rr.length_m);
        assert_true(rr.length_m >= opt * (1.0 - 1e-9) && rr.length_m < 1.01 * opt);
        assert_true(sk_oracle_polyline_clearance(&F.m, rr.pt, rr.n) >= 20.0 * (1.0 - 1e-9));
    }
    /* the nodes sit on the medial axis: within 1 m of the strait's middle line */
    {
        int i;
        for (i = 0; i < rm.nn - 2; i++)
            if (rm.node[i].x > 1100.0 && rm.node[i].x < 1700.0 && rm.node[i].y > 1480.0 &&
                rm.node[i].y < 1525.0)
                assert_true(fabs(rm.node[i].y - 1502.5) < 1.0);
    }
    /* the roadmap without its strait nodes: exactly the edges not touching one */
    {
        sk_roadmap wo;
        int i, k, lo = rm.strait_first, hi = rm.strait_first + rm.strait_nodes, n = 0;
        assert_true(lo > 0 && hi == rm.nn - 2);          /* before start and goal */
        assert_int_equal(sk_roadmap_without_straits(&rm, &wo, &F.a), SKERRY_OK);
        assert_int_equal(wo.nn, rm.nn);
        assert_int_equal(wo.strait_nodes, 0);
        for (i = 0; i < rm.nn; i++)
            for (k = rm.adj_start[i]; k < rm.adj_start[i + 1]; k++) {
                int v = rm.adj[k], q, found = 0;
                int strait = (i >= lo && i < hi) || (v >= lo && v < hi);
                for (q = wo.adj_start[i]; q < wo.adj_start[i + 1]; q++)
                    if (wo.adj[q] == v) { found = 1; assert_true(wo.w[q] == rm.w[k]); }
                assert_int_equal(found, !strait);
                n += !strait;
            }
        assert_int_equal(wo.nhalf, n);
        assert_int_equal(wo.adj_start[wo.nn], n);
    }
    /* deterministic, and every failed allocation is SKERRY_E_NOMEM with the arena as
       it was */
    ref = rm;
    {
        sk_roadmap again;
        assert_int_equal(voronoi_straits(&again, &F.ix, &p, &F.a), SKERRY_OK);
        assert_int_equal(again.nn, ref.nn);
        assert_int_equal(again.nhalf, ref.nhalf);
        assert_memory_equal(again.node, ref.node, (size_t)ref.nn * sizeof *ref.node);
        assert_memory_equal(again.adj, ref.adj, (size_t)ref.nhalf * sizeof *ref.adj);
        assert_true(or_fail_each_allocation(&F, voronoi_straits, &p, &ref, &again, 200) < 200);
    }
    sk_arena_reset(&F.a, mark);
}

/* On a map without such straits (the synthetic one: its 60 m channel keeps Voronoi
   vertices at clearance 17.3 m) the strait nodes change nothing at 17.3 m; at 25 m
   the channel is too narrow (half width 30 m, but the generators' 100 m spacing still
   leaves centres in it), and whatever strait nodes appear keep the clearance. */
static void strait_nodes_change_nothing_without_straits(void **state)
{
    sk_roadmap a0, a1;
    sk_roadmap_params p = or_params(100.0, 17.3, 700.0, 200.0, 700.0, 1200.0);
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&a0, &F.ix, &p, &F.a), SKERRY_OK);
    assert_int_equal(voronoi_straits(&a1, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &a1, 17.3);
    print_message("synthetic: %d strait nodes at 17.3 m\n", a1.strait_nodes);
    if (a1.strait_nodes == 0) {
        assert_int_equal(a1.nn, a0.nn);
        assert_int_equal(a1.nhalf, a0.nhalf);
        assert_memory_equal(a1.node, a0.node, (size_t)a0.nn * sizeof *a0.node);
    }
    p.clearance_m = 25.0;
    assert_int_equal(voronoi_straits(&a1, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &a1, 25.0);
    or_check_path(&F.d, &a1, &F.a, 25.0);
}

static void stavanger_paper_voronoi(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(100.0, 20.0, 3960.0, -4615.0, 660.0, 1440.0);
    double len, straight = hypot(3960.0 - 660.0, -4615.0 - 1440.0);
    (void)state;
    assert_true(load_stavanger());
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &rm, 20.0);
    complete_against_delaunay(&rm, GEN, checked_generators(100.0, NULL), 20.0);
    ends_connect_to_nearest_visible(&rm, rm.start_node, 20.0);
    ends_connect_to_nearest_visible(&rm, rm.goal_node, 20.0);
    len = or_check_path(&F.d, &rm, &F.a, 20.0);
    {
        sk_oracle *o = sk_oracle_new(&F.m, 20.0);
        double opt;
        assert_non_null(o);
        sk_vec2 *ep = NULL, *vp;
        int nep = 0, nvp;
        sk_voronoi_opts vx = opts(SK_GEN_VERTEX, 0.0, 0.0);
        opt = sk_oracle_shortest(o, p.start, p.goal, &ep, &nep);
        sk_oracle_free(o);
        /* the passage: the gate is water between two shores, the exact route and the
           A* paths of the default and the vertex placement go through it */
        assert_true(or_point_dist(&F.d, GATE1.x, GATE1.y) < 0.5);
        assert_true(or_point_dist(&F.d, GATE2.x, GATE2.y) < 0.5);
        assert_true(or_leg_samples_in_water(
            &F.d, sk_v2(GATE1.x + 0.01 * (GATE2.x - GATE1.x), GATE1.y + 0.01 * (GATE2.y - GATE1.y)),
            sk_v2(GATE2.x - 0.01 * (GATE2.x - GATE1.x), GATE2.y - 0.01 * (GATE2.y - GATE1.y)), 1.0));
        assert_true(hypot(GATE2.x - GATE1.x, GATE2.y - GATE1.y) < 155.0);
        assert_int_equal(gate_crossings(ep, nep), 1);
        free(ep);
        vp = astar_points(&rm, &nvp);
        assert_int_equal(gate_crossings(vp, nvp), 1);
        assert_int_equal(sk_roadmap_voronoi_ex(&rm, &F.ix, &p, &vx, &F.a), SKERRY_OK);
        vp = astar_points(&rm, &nvp);
        assert_int_equal(gate_crossings(vp, nvp), 1);
        assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
        print_message("stavanger voronoi dd=100 cl=20: %d generators, %d nodes (+start, goal), "
                      "%d edges, path %.1f m through the passage (straight %.1f m, "
                      "shortest %.1f m)\n",
                      rm.generators, rm.nn - 2, rm.nhalf / 2, len, straight, opt);
        assert_true(opt > 0.0);
        assert_true(len >= opt * (1.0 - 1e-6) && len >= straight);
        assert_true(len < 2.0 * opt);
    }
}


/* ---- placements ------------------------------------------------------------------- */


/* On the raw real maps (tiny rocks, centimetre edges) and the clean Frøya map (holes):
   the default placement matches the arc oracle and has the stated properties, its
   count is max(3, ceil(perimeter / dd)) per ring; with corners every corner is a
   generator and the count lies between the pure arc and the vertex rule; the vertex
   rule matches its own oracle. */
static void placement_properties_on_real_maps(void **state)
{
    static const char *files[] = { "../maps/stavanger_north_osm.geojson",
                                   "../maps/froya_skerries_osm.geojson",
                                   "../maps/froya_skerries_osm_clean.geojson" };
    static const double dds[] = { 100.0, 37.0, 250.0 };
    int f;
    (void)state;
    for (f = 0; f < 3; f++) {
        sup_map sm;
        skerry_error err;
        int i;
        assert_int_equal(sup_map_load(&sm, files[f], &err), 0);
        for (i = 0; i < (f == 0 ? 3 : 1); i++) {
            sk_voronoi_opts cv = opts(SK_GEN_ARC, 60.0, 60.0), vx = opts(SK_GEN_VERTEX, 0, 0);
            sk_voronoi_opts hl = opts(SK_GEN_ARC, 30.0, 180.0);
            long na = check_placement(&sm.map, dds[i], NULL);
            long nc = check_placement(&sm.map, dds[i], &cv);
            long nh = check_placement(&sm.map, dds[i], &hl);
            long nv = check_placement(&sm.map, dds[i], &vx);
            int no = arc_generators(&sm.map, dds[i], GEN_OR, 300000);
            assert_int_equal(na, no);
            assert_int_equal(sk_voronoi_generators(&sm.map, dds[i], NULL, GEN, na, NULL), na);
            same_generators(GEN, GEN_OR, no, 1e-6);
            assert_int_equal(nv, make_generators(&sm.gj.desc, dds[i], NULL, 0));
            assert_true(na <= nh && nh <= nv && na <= nc && nc <= nv);
            print_message("%s dd %.0f: generators arc %ld, arc+corners(60/60) %ld, "
                          "arc+headlands(30) %ld, vertex %ld\n", files[f] + 8, dds[i], na, nc,
                          nh, nv);
            /* the capacity is checked exactly */
            assert_int_equal(sk_voronoi_generators(&sm.map, dds[i], NULL, NULL, na - 1, NULL), -1);
            assert_int_equal(sk_voronoi_generators(&sm.map, dds[i], NULL, NULL, na, NULL), na);
        }
        sup_map_free(&sm);
    }
}

/* The bounds the pruning relies on, checked directly: for every Delaunay triangle of
   the generators, the brute-force distance from its circumcentre to the map is at
   least max(R - smax/2, sqrt(R^2 - cmax^2/4) - hmax) and at most R. */
static void pruning_bounds_hold(void **state)
{
    static const sk_voronoi_opts *po[3];
    sk_voronoi_opts cv = opts(SK_GEN_ARC, 60.0, 60.0), vx = opts(SK_GEN_VERTEX, 0, 0);
    int q;
    (void)state;
    po[0] = NULL; po[1] = &cv; po[2] = &vx;
    assert_true(load_stavanger_raw());
    for (q = 0; q < 3; q++) {
        sk_gen_stats gs;
        sk_delaunay dt;
        size_t mark = sk_arena_mark(&F.a);
        int n = checked_generators(100.0, po[q]), t, tight = 0;
        assert_int_equal(sk_voronoi_generators(&F.m, 100.0, po[q], GEN, n, &gs), n);
        assert_int_equal(sk_delaunay_build(&dt, GEN, n, &F.a), SKERRY_OK);
        for (t = 0; t < dt.ntri; t++) {
            sk_vec2 a = GEN[dt.tri[3 * t]], c = circumcentre(a, GEN[dt.tri[3 * t + 1]],
                                                             GEN[dt.tri[3 * t + 2]]);
            double R = hypot(c.x - a.x, c.y - a.y), d, lb, q2;
            if (!(R < 1e5)) continue;
            d = or_point_dist(&F.d, c.x, c.y);
            lb = R - 0.5 * gs.smax_m;
            q2 = R * R - 0.25 * gs.cmax_m * gs.cmax_m;
            if (q2 > 0.0 && sqrt(q2) - gs.hmax_m > lb) lb = sqrt(q2) - gs.hmax_m;
            if (d < lb - 1e-6 || d > R + 1e-6)
                fail_msg("triangle %d: distance %.6f outside [%.6f, %.6f]", t, d, lb, R);
            tight += d < lb + 1.0;
        }
        print_message("placement %d: %d triangles, smax %.1f cmax %.1f hmax %.1f, %d within 1 m "
                      "of the lower bound\n", q, dt.ntri, gs.smax_m, gs.cmax_m, gs.hmax_m, tight);
        sk_arena_reset(&F.a, mark);
    }
}

/* Vertex and corner placements through the roadmap: free, complete, routed (the
   synthetic map with all three, Stavanger with the vertex rule). */
static void other_placements_are_free_complete_and_route(void **state)
{
    sk_voronoi_opts o[3];
    int q, map;
    (void)state;
    o[0] = opts(SK_GEN_VERTEX, 0.0, 0.0);
    o[1] = opts(SK_GEN_ARC, 60.0, 60.0);
    o[2] = opts(SK_GEN_ARC, 30.0, 180.0);
    for (map = 0; map < 2; map++)
        for (q = 0; q < (map == 0 ? 3 : 1); q++) {   /* Stavanger: the vertex rule */
            sk_roadmap rm;
            sk_roadmap_params p = map == 0 ? or_params(100.0, 17.3, 700.0, 200.0, 700.0, 1200.0)
                                           : or_params(100.0, 20.0, 3960.0, -4615.0, 660.0, 1440.0);
            int n;
            if (map == 0) setup_synth();
            else assert_true(load_stavanger());
            assert_int_equal(sk_roadmap_voronoi_ex(&rm, &F.ix, &p, &o[q], &F.a), SKERRY_OK);
            n = checked_generators(100.0, &o[q]);
            or_check_roadmap(&F.d, &rm, p.clearance_m);
            complete_against_delaunay(&rm, GEN, n, p.clearance_m);
            print_message("%s placement %d: %d generators, %d nodes, path %.1f m\n",
                          map == 0 ? "synthetic" : "stavanger", q, n, rm.nn - 2,
                          or_check_path(&F.d, &rm, &F.a, p.clearance_m));
        }
}

static void bad_placement_options(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(100.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    sk_voronoi_opts o = opts(7, 180.0, 180.0);
    size_t used;
    (void)state;
    setup_synth();
    used = F.a.used;
    assert_int_equal(sk_roadmap_voronoi_ex(&rm, &F.ix, &p, &o, &F.a), SKERRY_E_ARG);
    o = opts(SK_GEN_ARC, NAN, 180.0);
    assert_int_equal(sk_roadmap_voronoi_ex(&rm, &F.ix, &p, &o, &F.a), SKERRY_E_ARG);
    o = opts(SK_GEN_ARC, 180.0, -1.0);
    assert_int_equal(sk_roadmap_voronoi_ex(&rm, &F.ix, &p, &o, &F.a), SKERRY_E_ARG);
    assert_int_equal(sk_voronoi_generators(&F.m, 100.0, &o, NULL, 1000, NULL), -1);
    assert_int_equal(sk_voronoi_generators(&F.m, 0.0, NULL, NULL, 1000, NULL), -1);
    assert_int_equal(sk_voronoi_generators(NULL, 100.0, NULL, NULL, 1000, NULL), -1);
    /* a spacing that would need ~1e13 generators fails at once on the capacity */
    p.dd_m = 1e-9;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_CAPACITY);
    assert_int_equal(rm.capacity_limit, SKERRY_LIMIT_GENERATORS);
    assert_int_equal(F.a.used, used);
}

/* ---- real maps: the narrow passage and every scenario ----------------------------- */


/* Every scenario of the bundled maps (clean files; 20 random pairs each, mutually
   reachable by construction) gets a route with the default placement, and the route
   keeps the clearance (brute force over all map edges) and starts and ends in water.
   Frøya: every 4th scenario here (sanitizer run time); bench_step1 routes all 20 of
   every map with both placements. */
static void every_scenario_is_routed(void **state)
{
    static const char *maps[] = { "stavanger_north", "stockholm_vaxholm", "froya_skerries" };
    static char names[64][64];
    int mi;
    (void)state;
    for (mi = 0; mi < 3; mi++) {
        sup_map sm;
        skerry_error err;
        char file[128], e[256];
        int cnt = 0, i, routed = 0;
        size_t base;
        snprintf(file, sizeof file, "../maps/%s_osm_clean.geojson", maps[mi]);
        assert_int_equal(sup_map_load(&sm, file, &err), 0);
        assert_int_equal(scen_list("../maps/scenarios.json", maps[mi], names, 64, &cnt, e,
                                   sizeof e), 0);
        assert_true(cnt >= 20 && cnt <= 64);
        base = sk_arena_mark(&sm.arena);
        for (i = 0; i < cnt; i += mi == 2 ? 4 : 1) {
            scen_t sc;
            sk_roadmap rm;
            sk_roadmap_params p;
            sk_vec2 *pts;
            int *path, np, k;
            double len, clr;
            assert_int_equal(scen_find("../maps/scenarios.json", maps[mi], names[i], &sc, e,
                                       sizeof e), 0);
            p = or_params(100.0, sc.clearance_m, sc.start_north_m, sc.start_east_m,
                       sc.goal_north_m, sc.goal_east_m);
            sk_arena_reset(&sm.arena, base);
            assert_int_equal(sk_roadmap_voronoi(&rm, &sm.ix, &p, &sm.arena), SKERRY_OK);
            if (sk_astar(&rm, rm.start_node, rm.goal_node, &sm.arena, &path, &np, &len) != SKERRY_OK)
                fail_msg("%s %s: no route", maps[mi], names[i]);
            pts = SK_NEW(&sm.arena, sk_vec2, np);
            assert_non_null(pts);
            for (k = 0; k < np; k++) pts[k] = rm.node[path[k]];
            clr = sk_oracle_polyline_clearance(&sm.map, pts, np);
            if (clr < p.clearance_m - 1e-6)
                fail_msg("%s %s: route keeps only %.6f m", maps[mi], names[i], clr);
            assert_true(sk_oracle_in_water(&sm.map, pts[0]) && sk_oracle_in_water(&sm.map, pts[np - 1]));
            routed++;
        }
        print_message("%s: %d scenarios routed of %d tried (%d in the file)\n", maps[mi], routed,
                      mi == 2 ? (cnt + 3) / 4 : cnt, cnt);
        sup_map_free(&sm);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(synthetic_roadmap_is_free_complete_and_routes),
        cmocka_unit_test(other_spacings_and_clearances),
        cmocka_unit_test(enclosed_water_has_nodes_but_no_route),
        cmocka_unit_test(direct_edge_and_determinism),
        cmocka_unit_test(errors_and_capacities),
        cmocka_unit_test(out_of_memory_at_every_allocation),
        cmocka_unit_test(strait_nodes_keep_a_narrow_strait),
        cmocka_unit_test(strait_nodes_change_nothing_without_straits),
        cmocka_unit_test(stavanger_paper_voronoi),
        cmocka_unit_test(placement_properties_on_real_maps),
        cmocka_unit_test(pruning_bounds_hold),
        cmocka_unit_test(other_placements_are_free_complete_and_route),
        cmocka_unit_test(bad_placement_options),
        cmocka_unit_test(every_scenario_is_routed),
    };
    int rc;
    if (getenv("TF")) cmocka_set_test_filter(getenv("TF"));   /* TF=name: run one test */
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    geojson_free(&GJ);
    return rc;
}
