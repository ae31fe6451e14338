/* SPDX-License-Identifier: BSD-3-Clause */
/* Edge index: every query against brute force over all edges, on the real Stavanger
   and Frøya maps and on degenerate synthetic maps; OOM loop on the build. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "map.h"
#include "edge_index.h"
#include "support/maps.h"

static sk_vec2 rand_in_box(const sk_map *m, unsigned long long *s, double pad)
{
    return sk_v2(m->bmin.x - pad + sup_rand01(s) * (m->bmax.x - m->bmin.x + 2 * pad),
                 m->bmin.y - pad + sup_rand01(s) * (m->bmax.y - m->bmin.y + 2 * pad));
}

/* a point near a random map edge (within 0..spread m), or a vertex itself */
static sk_vec2 rand_near_coast(const sk_map *m, unsigned long long *s, double spread)
{
    int r = 1 + (int)(sup_rand01(s) * (m->nring - 1));
    const sk_ring *R;
    int k;
    double t;
    sk_vec2 a, b;
    if (r >= m->nring) r = m->nring - 1;
    R = &m->ring[r];
    k = (int)(sup_rand01(s) * R->n);
    if (k >= R->n) k = R->n - 1;
    a = m->v[R->first + k];
    b = m->v[R->first + (k + 1 < R->n ? k + 1 : 0)];
    if (sup_rand01(s) < 0.1) return a;
    t = sup_rand01(s);
    return sk_v2(a.x + t * (b.x - a.x) + (sup_rand01(s) - 0.5) * 2 * spread,
                 a.y + t * (b.y - a.y) + (sup_rand01(s) - 0.5) * 2 * spread);
}

static void check_points(sup_map *sm, int n, unsigned long long seed, int check_dist)
{
    int i, water = 0, land = 0, onedge = 0, quick = 0;
    for (i = 0; i < n; i++) {
        sk_vec2 p = (i & 1) ? rand_in_box(&sm->map, &seed, 50.0)
                            : rand_near_coast(&sm->map, &seed, (i & 2) ? 0.5 : 30.0);
        int w_ix = sk_edge_index_point_in_water(&sm->ix, p);
        if (sup_brute_on_edge(&sm->map, p)) {
            assert_int_equal(w_ix, 0);    /* points on an edge are never water */
            onedge++;
            continue;
        }
        {
            int w_br = sup_brute_in_water(&sm->map, p), q = sk_edge_index_quick_side(&sm->ix, p);
            if (q != -1) {                /* the O(1) answer, when it gives one, is right */
                assert_int_equal(q, w_br);
                quick++;
            }
            if (w_ix != w_br) print_error("point %.17g %.17g: index %d brute %d\n", p.x, p.y, w_ix, w_br);
            assert_int_equal(w_ix, w_br);
            assert_int_equal(sk_map_in_water(&sm->map, p), w_br);
            water += w_br;
            land += !w_br;
        }
        if (check_dist) {
            double d_br = sup_brute_point_dist(&sm->map, p);
            double r = (i % 3 == 0) ? 50.0 : 5000.0;
            double d_ix = sk_edge_index_point_dist(&sm->ix, p, r);
            double cl = (i % 4) * 10.0;
            assert_true(d_ix == (d_br < r ? d_br : r));
            assert_int_equal(sk_edge_index_point_free(&sm->ix, p, cl),
                             sup_brute_in_water(&sm->map, p) && d_br >= cl);
        }
    }
    assert_true(water > n / 10);
    assert_true(land > n / 10);
    assert_true(quick > n / 20);      /* half the points are anywhere in the box */
    (void)onedge;
}

static void check_segments(sup_map *sm, int n, unsigned long long seed)
{
    static const double cls[4] = {0.0, 5.0, 20.0, 100.0};
    int i, clear = 0, blocked = 0;
    for (i = 0; i < n; i++) {
        sk_vec2 a = (i & 1) ? rand_in_box(&sm->map, &seed, 10.0)
                            : rand_near_coast(&sm->map, &seed, 40.0);
        double len = exp(log(1.0) + sup_rand01(&seed) * (log(3000.0) - log(1.0)));
        double ang = sup_rand01(&seed) * 6.283185307179586;
        sk_vec2 b = (i % 7 == 0) ? rand_near_coast(&sm->map, &seed, 0.0)
                                 : sk_v2(a.x + len * cos(ang), a.y + len * sin(ang));
        double cl = cls[i & 3];
        int c_ix = sk_edge_index_segment_clear(&sm->ix, a, b, cl);
        int c_br = sup_brute_segment_clear(&sm->map, a, b, cl);
        if (c_ix != c_br)
            print_error("segment %.17g %.17g - %.17g %.17g cl %g: index %d brute %d\n",
                        a.x, a.y, b.x, b.y, cl, c_ix, c_br);
        assert_int_equal(c_ix, c_br);
        clear += c_br;
        blocked += !c_br;
    }
    assert_true(clear > n / 10);
    assert_true(blocked > n / 10);
}

static void stavanger_raw_queries_match_brute_force(void **state)
{
    sup_map sm;
    skerry_error err;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm.geojson", &err), 0);
    check_points(&sm, 4000, 12345, 1);
    check_segments(&sm, 4000, 777);
    sup_map_free(&sm);
}

/* sk_edge_index_point_dist against brute force for every kind of search radius
   (a metre, below a cell, a few cells, beyond the map) and query point (near the
   coast, anywhere in the box, far outside the grid on every side): the cell and
   edge pruning must never skip the nearest edge. */
static void point_dist_all_radii_and_far_points_match_brute_force(void **state)
{
    sup_map sm;
    skerry_error err;
    unsigned long long seed = 2024;
    int i;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    for (i = 0; i < 3000; i++) {
        const sk_map *m = &sm.map;
        double W = m->bmax.x - m->bmin.x, H = m->bmax.y - m->bmin.y;
        double radii[5], d_br;
        sk_vec2 p;
        int k;
        radii[0] = 1.0;
        radii[1] = 0.3 * sm.ix.cell;
        radii[2] = 2.5 * sm.ix.cell;
        radii[3] = 0.5 * (W + H);
        radii[4] = 1e7;
        switch (i % 3) {
        case 0: p = rand_near_coast(m, &seed, 200.0); break;
        case 1: p = rand_in_box(m, &seed, 0.0); break;
        default:   /* far outside: up to three map sizes away in any direction */
            p = sk_v2(m->bmin.x + (sup_rand01(&seed) * 7.0 - 3.0) * W,
                      m->bmin.y + (sup_rand01(&seed) * 7.0 - 3.0) * H);
        }
        d_br = sup_brute_point_dist(m, p);
        for (k = 0; k < 5; k++) {
            double d_ix = sk_edge_index_point_dist(&sm.ix, p, radii[k]);
            if (d_ix != (d_br < radii[k] ? d_br : radii[k]))
                fail_msg("point (%.3f, %.3f) radius %.3f: index %.9f brute %.9f", p.x, p.y,
                         radii[k], d_ix, d_br);
        }
    }
    sup_map_free(&sm);
}

static void froya_clean_with_holes_matches_brute_force(void **state)
{
    sup_map sm;
    skerry_error err;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/froya_skerries_osm_clean.geojson", &err), 0);
    assert_true(sm.map.nholes > 0);
    check_points(&sm, 1500, 999, 0);
    check_segments(&sm, 800, 4242);
    sup_map_free(&sm);
}

/* A map whose vertices sit on the grid's cell centres and on common lines: many
   query points exactly on edges, on vertices and on the lines through them. */
static void lattice_map(skerry_map_desc *d, skerry_point *pts, skerry_ring *rings)
{
    static const double sq[][4] = { /* n0 e0 n1 e1 */
        {100, 100, 300, 300}, {300, 300, 500, 500}, {100, 500, 300, 700},
        {200, 200, 400, 400}, /* overlaps the first two */
        {600, 100, 900, 900}, /* big, with a hole */
    };
    int k, np = 0, nr = 0;
    memset(d, 0, sizeof *d);
    pts[np].north_m = 0; pts[np++].east_m = 0;
    pts[np].north_m = 1000; pts[np++].east_m = 0;
    pts[np].north_m = 1000; pts[np++].east_m = 1000;
    pts[np].north_m = 0; pts[np++].east_m = 1000;
    rings[nr].kind = SKERRY_RING_BOUNDARY; rings[nr].first = 0; rings[nr].count = 4;
    rings[nr].source_line = 0; rings[nr].source_feature = -1; nr++;
    for (k = 0; k < 5; k++) {
        rings[nr].kind = SKERRY_RING_LAND; rings[nr].first = np; rings[nr].count = 4;
        rings[nr].source_line = 0; rings[nr].source_feature = k; nr++;
        pts[np].north_m = sq[k][0]; pts[np++].east_m = sq[k][1];
        pts[np].north_m = sq[k][2]; pts[np++].east_m = sq[k][1];
        pts[np].north_m = sq[k][2]; pts[np++].east_m = sq[k][3];
        pts[np].north_m = sq[k][0]; pts[np++].east_m = sq[k][3];
    }
    /* a hole in the big one, touching its shell at one vertex, and a triangle */
    rings[nr].kind = SKERRY_RING_HOLE; rings[nr].first = np; rings[nr].count = 4;
    rings[nr].source_line = 0; rings[nr].source_feature = 4; nr++;
    pts[np].north_m = 700; pts[np++].east_m = 300;
    pts[np].north_m = 800; pts[np++].east_m = 300;
    pts[np].north_m = 800; pts[np++].east_m = 700;
    pts[np].north_m = 600; pts[np++].east_m = 700;   /* on the shell edge n = 600 */
    rings[nr].kind = SKERRY_RING_LAND; rings[nr].first = np; rings[nr].count = 3;
    rings[nr].source_line = 0; rings[nr].source_feature = 5; nr++;
    pts[np].north_m = 0; pts[np++].east_m = 800;      /* on the boundary */
    pts[np].north_m = 300; pts[np++].east_m = 1000;   /* on the boundary */
    pts[np].north_m = 0; pts[np++].east_m = 1000;     /* the boundary corner */
    d->pts = pts; d->npts = np; d->rings = rings; d->nrings = nr; d->source = "lattice";
}

static void degenerate_lattice_points_match_brute_force(void **state)
{
    skerry_point pts[64];
    skerry_ring rings[16];
    skerry_map_desc d;
    sup_map sm;
    skerry_error err;
    int i, j, n_on = 0, n_w = 0;
    (void)state;
    lattice_map(&d, pts, rings);
    assert_int_equal(sup_map_from_desc(&sm, &d, &err), 0);
    for (i = -2; i <= 202; i++)
        for (j = -2; j <= 202; j++) {
            sk_vec2 p = sk_v2(i * 5.0, j * 5.0);
            int w = sk_edge_index_point_in_water(&sm.ix, p);
            if (sup_brute_on_edge(&sm.map, p)) { assert_int_equal(w, 0); n_on++; continue; }
            assert_int_equal(w, sup_brute_in_water(&sm.map, p));
            assert_int_equal(sk_map_in_water(&sm.map, p), w);
            n_w += w;
            assert_true(sk_edge_index_point_dist(&sm.ix, p, 1e9) == sup_brute_point_dist(&sm.map, p));
        }
    assert_true(n_on > 500);
    assert_true(n_w > 1000);
    /* segments along edges, through vertices, between lattice points */
    {
        unsigned long long s = 5;
        for (i = 0; i < 20000; i++) {
            sk_vec2 a = sk_v2(50.0 * (int)(sup_rand01(&s) * 21), 50.0 * (int)(sup_rand01(&s) * 21));
            sk_vec2 b = sk_v2(50.0 * (int)(sup_rand01(&s) * 21), 50.0 * (int)(sup_rand01(&s) * 21));
            double cl = (i & 1) ? 0.0 : 25.0;
            assert_int_equal(sk_edge_index_segment_clear(&sm.ix, a, b, cl),
                             sup_brute_segment_clear(&sm.map, a, b, cl));
        }
    }
    /* known values: the overlap of squares 0 and 3 is land; the hole is water; the
       point inside the hole but on land of nothing else is water */
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(250, 250)), 0);
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(750, 500)), 1);
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(650, 200)), 0);
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(-1, 500)), 0);
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(550, 550)), 1);
    assert_true(fabs(sk_edge_index_point_dist(&sm.ix, sk_v2(550, 550), 1e9) - 50.0) < 1e-12);
    assert_true(sk_edge_index_point_dist(&sm.ix, sk_v2(550, 550), 10.0) == 10.0);
    assert_int_equal(sk_edge_index_point_free(&sm.ix, sk_v2(550, 550), 49.0), 1);
    assert_int_equal(sk_edge_index_point_free(&sm.ix, sk_v2(550, 550), 51.0), 0);
    /* far outside, non-finite */
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(1e9, -1e9)), 0);
    assert_int_equal(sk_edge_index_point_in_water(&sm.ix, sk_v2(NAN, 0)), 0);
    assert_int_equal(sk_edge_index_segment_clear(&sm.ix, sk_v2(NAN, 0), sk_v2(1, 1), 0), 0);
    assert_true(fabs(sk_edge_index_point_dist(&sm.ix, sk_v2(-3000, 500), 1e9) - 3000.0) < 1e-9);
    sup_map_free(&sm);
}

/* The side raster behind sk_edge_index_quick_side: its answer, when it gives one, is
   the brute-force side, for points at every distance from the coast down to 1e-9 m
   and on the lattice map's exact lines; and it gives one for every point of the grid
   farther than a sub-cell diagonal from all edges (the whole sub-cell is then clear
   of them), so the raster does decide what it can. */
static void check_side_raster(sup_map *sm, int n, unsigned long long seed)
{
    static const double spread[6] = {1e-9, 1e-4, 0.5, 5.0, 30.0, 120.0};
    const sk_edge_index *ix = &sm->ix;
    double sub = ix->cell / SK_IX_SUB, gxw = ix->gx * ix->cell, gyh = ix->gy * ix->cell;
    int i, decided = 0, far = 0, wrong = 0;
    for (i = 0; i < n; i++) {
        sk_vec2 p = (i % 7 == 0) ? rand_in_box(&sm->map, &seed, 10.0)
                                 : rand_near_coast(&sm->map, &seed, spread[i % 6]);
        int q = sk_edge_index_quick_side(ix, p), inside;
        double d;
        if (sup_brute_on_edge(&sm->map, p)) { assert_int_equal(q, -1); continue; }
        if (q != -1) {
            decided++;
            if (q != sup_brute_in_water(&sm->map, p)) {
                print_error("point %.17g %.17g: quick %d brute %d\n", p.x, p.y, q,
                            sup_brute_in_water(&sm->map, p));
                wrong++;
            }
        }
        inside = p.x - ix->origin.x >= 0.0 && p.x - ix->origin.x < gxw &&
                 p.y - ix->origin.y >= 0.0 && p.y - ix->origin.y < gyh;
        d = sup_brute_point_dist(&sm->map, p);
        if (inside && d > sub * 1.4143 + 1e-6) {
            far++;
            if (q == -1) fail_msg("point %.17g %.17g, %.3f m from every edge: undecided", p.x, p.y, d);
        }
    }
    assert_int_equal(wrong, 0);
    assert_true(far > n / 20);
    assert_true(decided > far);
}

static void side_raster_matches_brute_force(void **state)
{
    skerry_point pts[64];
    skerry_ring rings[16];
    skerry_map_desc d;
    sup_map sm;
    skerry_error err;
    int i, j;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    check_side_raster(&sm, 20000, 31337);
    sup_map_free(&sm);
    assert_int_equal(sup_map_load(&sm, "../maps/froya_skerries_osm_clean.geojson", &err), 0);
    check_side_raster(&sm, 6000, 4711);
    sup_map_free(&sm);
    /* the lattice map: edges along sub-cell lines, points on and next to them */
    lattice_map(&d, pts, rings);
    assert_int_equal(sup_map_from_desc(&sm, &d, &err), 0);
    check_side_raster(&sm, 6000, 99);
    for (i = -4; i <= 404; i++)
        for (j = -4; j <= 404; j++) {
            sk_vec2 p = sk_v2(i * 2.5, j * 2.5);
            int q = sk_edge_index_quick_side(&sm.ix, p);
            if (sup_brute_on_edge(&sm.map, p)) assert_int_equal(q, -1);
            else if (q != -1) assert_int_equal(q, sup_brute_in_water(&sm.map, p));
        }
    sup_map_free(&sm);
    /* the same map 9e6 m from the origin (the limit is 1e7): the margins scale with
       the coordinates */
    lattice_map(&d, pts, rings);
    for (i = 0; i < d.npts; i++) { pts[i].north_m += 9e6; pts[i].east_m -= 3e6; }
    if (sup_map_from_desc(&sm, &d, &err) != 0) fail_msg("%s", err.msg);
    check_side_raster(&sm, 4000, 7);
    sup_map_free(&sm);
}

static void build_survives_every_allocation_failure(void **state)
{
    skerry_point pts[64];
    skerry_ring rings[16];
    skerry_map_desc d;
    sup_map sm;
    skerry_error err;
    sk_edge_index ix;
    long k;
    size_t mark;
    (void)state;
    lattice_map(&d, pts, rings);
    assert_int_equal(sup_map_from_desc(&sm, &d, &err), 0);
    mark = sk_arena_mark(&sm.arena);
    for (k = 1; k < 100; k++) {
        skerry_status st;
        sk_arena_reset(&sm.arena, mark);
        sm.arena.allocs = 0;
        sm.arena.fail_at = k;
        sm.arena.failed = 0;
        st = sk_edge_index_build(&ix, &sm.map, &sm.arena);
        if (st == SKERRY_OK) {
            st = sk_edge_index_build_sides(&ix, &sm.arena);
            if (st != SKERRY_OK) assert_null(ix.sub_side);   /* the index still works */
        }
        if (st == SKERRY_OK) break;
        assert_int_equal(st, SKERRY_E_NOMEM);
    }
    assert_true(k > 3 && k < 100);
    sm.arena.fail_at = 0;
    /* the index built in the last round works */
    assert_int_equal(sk_edge_index_point_in_water(&ix, sk_v2(750, 500)), 1);
    assert_int_equal(sk_edge_index_quick_side(&ix, sk_v2(750, 500)), 1);
    /* and sk_edge_index_bytes and sk_edge_index_sides_bytes are exact */
    sk_arena_reset(&sm.arena, mark);
    assert_int_equal(sk_edge_index_build(&ix, &sm.map, &sm.arena), SKERRY_OK);
    assert_true(sk_arena_mark(&sm.arena) - mark == sk_edge_index_bytes(&sm.map));
    mark = sk_arena_mark(&sm.arena);
    assert_null(ix.sub_side);
    assert_int_equal(sk_edge_index_build_sides(&ix, &sm.arena), SKERRY_OK);
    assert_true(sk_arena_mark(&sm.arena) - mark == sk_edge_index_sides_bytes(&ix));
    assert_int_equal(sk_edge_index_build_sides(NULL, &sm.arena), SKERRY_E_ARG);
    sup_map_free(&sm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(degenerate_lattice_points_match_brute_force),
        cmocka_unit_test(build_survives_every_allocation_failure),
        cmocka_unit_test(stavanger_raw_queries_match_brute_force),
        cmocka_unit_test(froya_clean_with_holes_matches_brute_force),
        cmocka_unit_test(point_dist_all_radii_and_far_points_match_brute_force),
        cmocka_unit_test(side_raster_matches_brute_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
