/* SPDX-License-Identifier: BSD-3-Clause */
/* Brute-force oracles for the roadmap tests (test_grid.c, test_voronoi.c): plain
   floating-point geometry over every edge of a skerry_map_desc, independent of
   geom.c, map.c and the edge index. Header-only (static functions). */
#ifndef ROADMAP_ORACLE_H
#define ROADMAP_ORACLE_H
#include <math.h>
#include <string.h>
#include "skerry.h"
#include "roadmap.h"
#include "geojson.h"

static double or_pseg_d2(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, t = 0.0, qx, qy;
    if (l2 > 0.0) {
        t = ((px - ax) * dx + (py - ay) * dy) / l2;
        if (t < 0.0) t = 0.0;
        if (t > 1.0) t = 1.0;
    }
    qx = ax + t * dx - px;
    qy = ay + t * dy - py;
    return qx * qx + qy * qy;
}

static double or_orient(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* 1 if closed segments ab and cd intersect (float orientation signs; proper and
   touching cases) */
static int or_seg_hit(double ax, double ay, double bx, double by, double cx, double cy,
                      double dx, double dy)
{
    double o1 = or_orient(ax, ay, bx, by, cx, cy), o2 = or_orient(ax, ay, bx, by, dx, dy);
    double o3 = or_orient(cx, cy, dx, dy, ax, ay), o4 = or_orient(cx, cy, dx, dy, bx, by);
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
        return 1;
    return 0;   /* touching cases have distance 0 below anyway */
}

static double or_segseg_d(double ax, double ay, double bx, double by, double cx, double cy,
                          double dx, double dy)
{
    double m;
    if (or_seg_hit(ax, ay, bx, by, cx, cy, dx, dy)) return 0.0;
    m = or_pseg_d2(ax, ay, cx, cy, dx, dy);
    if (or_pseg_d2(bx, by, cx, cy, dx, dy) < m) m = or_pseg_d2(bx, by, cx, cy, dx, dy);
    if (or_pseg_d2(cx, cy, ax, ay, bx, by) < m) m = or_pseg_d2(cx, cy, ax, ay, bx, by);
    if (or_pseg_d2(dx, dy, ax, ay, bx, by) < m) m = or_pseg_d2(dx, dy, ax, ay, bx, by);
    return sqrt(m);
}

static int or_in_ring(const skerry_map_desc *d, int r, double x, double y)
{
    const skerry_point *v = d->pts + d->rings[r].first;
    int n = d->rings[r].count, i, j, in = 0;
    for (i = 0, j = n - 1; i < n; j = i++) {
        double xi = v[i].north_m, yi = v[i].east_m, xj = v[j].north_m, yj = v[j].east_m;
        if ((yi > y) != (yj > y) && x < xj + (xi - xj) * (y - yj) / (yi - yj)) in = !in;
    }
    return in;
}

/* inside the boundary and inside an even number of land/hole rings */
static int or_in_water(const skerry_map_desc *d, double x, double y)
{
    int r, par = 0, inb = 0;
    for (r = 0; r < d->nrings; r++) {
        int in = or_in_ring(d, r, x, y);
        if (d->rings[r].kind == SKERRY_RING_BOUNDARY) inb = in;
        else par ^= in;
    }
    return inb && !par;
}

/* distance from p to the nearest map edge */
static double or_point_dist(const skerry_map_desc *d, double x, double y)
{
    double m = HUGE_VAL;
    int r, i;
    for (r = 0; r < d->nrings; r++) {
        const skerry_point *v = d->pts + d->rings[r].first;
        int n = d->rings[r].count;
        for (i = 0; i < n; i++) {
            const skerry_point *p = &v[i], *q = &v[(i + 1) % n];
            double d2 = or_pseg_d2(x, y, p->north_m, p->east_m, q->north_m, q->east_m);
            if (d2 < m) m = d2;
        }
    }
    return sqrt(m);
}

/* distance from segment ab to the nearest map edge (0 if it crosses one) */
static double or_seg_dist(const skerry_map_desc *d, sk_vec2 a, sk_vec2 b)
{
    double m = HUGE_VAL;
    double lox = a.x < b.x ? a.x : b.x, hix = a.x < b.x ? b.x : a.x;
    double loy = a.y < b.y ? a.y : b.y, hiy = a.y < b.y ? b.y : a.y;
    int r, i;
    for (r = 0; r < d->nrings; r++) {
        const skerry_point *v = d->pts + d->rings[r].first;
        int n = d->rings[r].count;
        for (i = 0; i < n; i++) {
            const skerry_point *p = &v[i], *q = &v[(i + 1) % n];
            double e;
            /* cheap bound: box distance (m is a running minimum, so skipping an edge
               whose box is farther than m changes nothing) */
            double ex0 = p->north_m < q->north_m ? p->north_m : q->north_m;
            double ex1 = p->north_m < q->north_m ? q->north_m : p->north_m;
            double ey0 = p->east_m < q->east_m ? p->east_m : q->east_m;
            double ey1 = p->east_m < q->east_m ? q->east_m : p->east_m;
            double gx = ex0 > hix ? ex0 - hix : (lox > ex1 ? lox - ex1 : 0.0);
            double gy = ey0 > hiy ? ey0 - hiy : (loy > ey1 ? loy - ey1 : 0.0);
            if (gx * gx + gy * gy >= m * m) continue;
            e = or_segseg_d(a.x, a.y, b.x, b.y, p->north_m, p->east_m, q->north_m, q->east_m);
            if (e < m) m = e;
        }
    }
    return m;
}

/* a roadmap edge or path leg is fine when it keeps the clearance from every edge
   (tolerance tol) and starts in water: then it never enters land */
static int or_leg_ok(const skerry_map_desc *d, sk_vec2 a, sk_vec2 b, double cl, double tol)
{
    double e = or_seg_dist(d, a, b);
    return or_in_water(d, a.x, a.y) && or_in_water(d, b.x, b.y) && e >= cl - tol && e > 0.0;
}

/* a path leg sampled every step_m: every sample in water (a second, cruder test that
   the path never enters land) */
static int or_leg_samples_in_water(const skerry_map_desc *d, sk_vec2 a, sk_vec2 b,
                                   double step_m)
{
    double L = hypot(b.x - a.x, b.y - a.y);
    int n = (int)ceil(L / step_m), i;
    if (n < 1) n = 1;
    for (i = 0; i <= n; i++) {
        double f = (double)i / n;
        if (!or_in_water(d, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y))) return 0;
    }
    return 1;
}

/* ---- a small synthetic map -------------------------------------------------------
   Boundary 3000 x 3000 m; a square island, a triangle, a concave L, a square island
   with a square hole (enclosed water, unreachable from outside), and a narrow
   channel of 60 m between two islands. */
static const skerry_point or_synth_pts[] = {
    /* boundary (ccw in x-y) */
    { 0, 0 }, { 3000, 0 }, { 3000, 3000 }, { 0, 3000 },
    /* A: square */
    { 500, 500 }, { 900, 500 }, { 900, 900 }, { 500, 900 },
    /* E: square right of A, 60 m channel */
    { 960, 500 }, { 1300, 500 }, { 1300, 900 }, { 960, 900 },
    /* B: triangle */
    { 1500, 1300 }, { 2200, 1500 }, { 1700, 2000 },
    /* C: concave L */
    { 300, 1800 }, { 1100, 1800 }, { 1100, 2000 }, { 500, 2000 }, { 500, 2600 }, { 300, 2600 },
    /* D: square with a hole */
    { 1900, 2200 }, { 2800, 2200 }, { 2800, 2900 }, { 1900, 2900 },
    /* D's hole (cw) */
    { 2100, 2400 }, { 2100, 2700 }, { 2600, 2700 }, { 2600, 2400 },
};
static const skerry_ring or_synth_rings[] = {
    { SKERRY_RING_BOUNDARY, 0, 4, 0, -1 },
    { SKERRY_RING_LAND, 4, 4, 0, -1 },
    { SKERRY_RING_LAND, 8, 4, 0, -1 },
    { SKERRY_RING_LAND, 12, 3, 0, -1 },
    { SKERRY_RING_LAND, 15, 6, 0, -1 },
    { SKERRY_RING_LAND, 21, 4, 0, -1 },
    { SKERRY_RING_HOLE, 25, 4, 0, -1 },
};

static void or_synth_map(skerry_map_desc *d)
{
    d->pts = or_synth_pts;
    d->npts = (int)(sizeof or_synth_pts / sizeof or_synth_pts[0]);
    d->rings = or_synth_rings;
    d->nrings = (int)(sizeof or_synth_rings / sizeof or_synth_rings[0]);
    d->has_origin = 0;
    d->lat0_deg = d->lon0_deg = 0.0;
    d->source = "synthetic";
}

/* checks shared by both roadmaps: every node in water with clearance, every edge
   keeps it, CSR consistent and symmetric, weights = lengths */
static void or_check_roadmap(const skerry_map_desc *d, const sk_roadmap *rm, double cl)
{
    int i, k;
    assert_int_equal(rm->adj_start[0], 0);
    assert_int_equal(rm->adj_start[rm->nn], rm->nhalf);
    assert_int_equal(rm->start_node, rm->nn - 2);
    assert_int_equal(rm->goal_node, rm->nn - 1);
    for (i = 0; i < rm->nn; i++) {
        sk_vec2 p = rm->node[i];
        if (!or_in_water(d, p.x, p.y) || or_point_dist(d, p.x, p.y) < cl - 1e-6)
            fail_msg("node %d (%.3f, %.3f) not free: water %d dist %.6f", i, p.x, p.y,
                     or_in_water(d, p.x, p.y), or_point_dist(d, p.x, p.y));
        for (k = rm->adj_start[i]; k < rm->adj_start[i + 1]; k++) {
            int j = rm->adj[k], q, back = 0;
            assert_true(j >= 0 && j < rm->nn && j != i);
            assert_true(fabs(rm->w[k] - hypot(rm->node[j].x - p.x, rm->node[j].y - p.y)) < 1e-9);
            for (q = rm->adj_start[j]; q < rm->adj_start[j + 1]; q++) back += rm->adj[q] == i;
            assert_int_equal(back, 1);    /* symmetric, no duplicates */
            if (j > i && or_seg_dist(d, p, rm->node[j]) < cl - 1e-6)
                fail_msg("edge %d-%d keeps only %.6f m", i, j, or_seg_dist(d, p, rm->node[j]));
        }
    }
}

/* A* path from start to goal: every leg keeps the clearance and stays in water */
static double or_check_path(const skerry_map_desc *d, const sk_roadmap *rm, sk_arena *a,
                            double cl)
{
    int *path = NULL, np = 0, i;
    double len = 0.0, sum = 0.0;
    assert_int_equal(sk_astar(rm, rm->start_node, rm->goal_node, a, &path, &np, &len),
                     SKERRY_OK);
    assert_true(np >= 2);
    assert_int_equal(path[0], rm->start_node);
    assert_int_equal(path[np - 1], rm->goal_node);
    for (i = 0; i + 1 < np; i++) {
        sk_vec2 p = rm->node[path[i]], q = rm->node[path[i + 1]];
        assert_true(or_leg_ok(d, p, q, cl, 1e-6));
        assert_true(or_leg_samples_in_water(d, p, q, 2.0));
        sum += hypot(q.x - p.x, q.y - p.y);
    }
    assert_true(fabs(sum - len) < 1e-6 * (1.0 + len));
    return len;
}

/* The map under test in an arena over the caller's pool: map, edge index, desc. */
typedef struct or_fixture {
    sk_arena a;
    skerry_map_desc d;
    sk_map m;
    sk_edge_index ix;
} or_fixture;

static inline void or_fixture_setup(or_fixture *f, unsigned char *pool, size_t size,
                                    const skerry_map_desc *d)
{
    skerry_error err;
    sk_arena_init(&f->a, pool, size);
    f->d = *d;
    assert_int_equal(sk_map_build(&f->m, &f->a, d, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&f->ix, &f->m, &f->a), SKERRY_OK);
}

/* Roadmap parameters with capacities no test reaches unless it means to. */
static inline sk_roadmap_params or_params(double dd, double cl, double sx, double sy,
                                          double gx, double gy)
{
    sk_roadmap_params p;
    p.dd_m = dd;
    p.clearance_m = cl;
    p.start = sk_v2(sx, sy);
    p.goal = sk_v2(gx, gy);
    p.max_nodes = 1 << 20;
    p.max_generators = 1 << 20;
    return p;
}

/* Loads the clean Stavanger map into *gj (freeing what it held before) and sets the
   fixture up on it over the caller's pool: 1, or 0 with the reason printed. */
static inline int or_load_stavanger(or_fixture *f, unsigned char *pool, size_t size,
                                    geojson_map *gj)
{
    skerry_error err;
    geojson_free(gj);
    memset(gj, 0, sizeof *gj);
    if (geojson_load_file("../maps/stavanger_north_osm_clean.geojson", NULL, gj, &err) !=
        SKERRY_OK) {
        print_message("%s\n", err.msg);
        return 0;
    }
    or_fixture_setup(f, pool, size, &gj->desc);
    return 1;
}

/* Fault injection: builds the roadmap (parameters p) with its k-th allocation failing,
   for k = 1, 2, ... until a build succeeds, at most cap tries. Every failure must be
   SKERRY_E_NOMEM and leave the arena as it was; the build that succeeds must equal ref
   (made beforehand with the same parameters). Returns that k (cap when none did). */
typedef skerry_status (*or_builder)(sk_roadmap *rm, sk_edge_index *ix,
                                    const sk_roadmap_params *prm, sk_arena *a);

static inline long or_fail_each_allocation(or_fixture *f, or_builder build,
                                           const sk_roadmap_params *p, const sk_roadmap *ref,
                                           sk_roadmap *rm, long cap)
{
    size_t used = f->a.used;
    long k;
    for (k = 1; k < cap; k++) {
        skerry_status st;
        f->a.fail_at = f->a.allocs + k;
        st = build(rm, &f->ix, p, &f->a);
        f->a.fail_at = 0;
        if (st == SKERRY_OK) break;
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_int_equal(f->a.used, used);     /* nothing left behind */
    }
    if (k < cap) {
        assert_int_equal(rm->nn, ref->nn);
        assert_int_equal(rm->nhalf, ref->nhalf);
        assert_memory_equal(rm->node, ref->node, (size_t)rm->nn * sizeof *rm->node);
        assert_memory_equal(rm->adj, ref->adj, (size_t)rm->nhalf * sizeof *rm->adj);
    }
    return k;
}

#endif
