/* SPDX-License-Identifier: BSD-3-Clause */
/* Roadmap bridges (sk_roadmap_bridge) and the step-1 searches on a bridged roadmap:
   every bridge keeps the clearance by brute force (tests/support/oracle.c), the old
   edges and nodes stay, and through a channel barely wider than twice the clearance,
   where the Voronoi roadmap breaks, the refined route of the bridged roadmap is within
   1 % of the exact clearance-aware shortest path (the oracle), for A* and Theta*. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "roadmap.h"
#include "refine.h"
#include "support/oracle.h"

static unsigned char pool[16 << 20];

/* Two islands 100 m apart along a 1 km east-west strait; a bump of each, BUMP_M long,
   narrows the strait to `width` at its middle (the bumps' faces are sawtooths, teeth
   BUMP_M / TEETH apart, 8 m deep, tips at width / 2 from the strait's centre line).
   Start and goal west and east of the islands: the short way is through the strait,
   the way round the islands about 1.5 times as long. */
#define TEETH 3
#define BUMP_M 60.0
#define NB (2 * TEETH + 1)
static int strait_map(sk_map *m, double width)
{
    sk_vec2 pts[4 + 2 * (6 + NB)];
    int cnt[3] = { 4, 6 + NB, 6 + NB }, k, n = 0, side;
    double y0 = 1500.0 - 0.5 * BUMP_M, tooth = BUMP_M / TEETH;
    pts[n++] = sk_v2(0, 0); pts[n++] = sk_v2(3000, 0);
    pts[n++] = sk_v2(3000, 3000); pts[n++] = sk_v2(0, 3000);
    for (side = -1; side <= 1; side += 2) {     /* -1: the southern island */
        double shore = 1500.0 + 50.0 * side, far = 1500.0 + 1200.0 * side;
        double tip = 1500.0 + 0.5 * width * side, valley = tip + 8.0 * side;
        pts[n++] = sk_v2(far, 1000);
        pts[n++] = sk_v2(shore, 1000);
        pts[n++] = sk_v2(shore, y0);
        for (k = 0; k < TEETH; k++) {
            pts[n++] = sk_v2(valley, y0 + k * tooth);
            pts[n++] = sk_v2(tip, y0 + (k + 0.5) * tooth);
        }
        pts[n++] = sk_v2(valley, y0 + BUMP_M);
        pts[n++] = sk_v2(shore, y0 + BUMP_M);
        pts[n++] = sk_v2(shore, 2000);
        pts[n++] = sk_v2(far, 2000);
    }
    return sk_oracle_make_map(m, pts, cnt, 3);
}

typedef struct fixture {
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_roadmap rm;
    double c;
    sk_vec2 s, g;
} fixture;

static void setup(fixture *f, double c, double width, double dd)
{
    sk_roadmap_params prm;
    memset(f, 0, sizeof *f);
    assert_int_equal(strait_map(&f->m, width), 0);
    sk_arena_init(&f->a, pool, sizeof pool);
    assert_int_equal(sk_edge_index_build(&f->ix, &f->m, &f->a), SKERRY_OK);
    f->c = c;
    f->s = sk_v2(1500, 300);
    f->g = sk_v2(1500, 2700);
    memset(&prm, 0, sizeof prm);
    prm.dd_m = dd; prm.clearance_m = c; prm.start = f->s; prm.goal = f->g;
    prm.max_nodes = 100000; prm.max_generators = 100000;
    assert_int_equal(sk_roadmap_voronoi(&f->rm, &f->ix, &prm, &f->a), SKERRY_OK);
}

/* A break as the Voronoi builder leaves one in a channel barely wider than twice the
   clearance (stockholm_vaxholm rand19): the roadmap's edges that cross the strait's
   narrow part (the line y = 1500 between x = 1400 and 1600) removed, in place. */
static int cut_strait(sk_roadmap *rm)
{
    int i, e, o = 0, cut = 0, b = 0;
    for (i = 0; i < rm->nn; i++) {
        int end = rm->adj_start[i + 1];
        rm->adj_start[i] = o;
        for (e = b; e < end; e++) {
            sk_vec2 p = rm->node[i], q = rm->node[rm->adj[e]];
            int crosses = 0;
            if ((p.y - 1500.0) * (q.y - 1500.0) < 0.0) {
                double x = p.x + (q.x - p.x) * (1500.0 - p.y) / (q.y - p.y);
                crosses = x > 1400.0 && x < 1600.0;
            }
            if (crosses) { cut++; continue; }
            rm->adj[o] = rm->adj[e];
            rm->w[o] = rm->w[e];
            o++;
        }
        b = end;
    }
    rm->adj_start[rm->nn] = o;
    rm->nhalf = o;
    return cut;
}

/* refined length of a search's path (kind 0 A*, 1 Theta*) on f->rm; *search = the
   search's own length */
static double refined_length(fixture *f, int kind, double *search)
{
    int *idx = NULL, n = 0, i;
    double len = 0.0;
    sk_vec2 *pts;
    sk_refine_params rp;
    sk_refine_result rr;
    if (kind == 0)
        assert_int_equal(sk_astar(&f->rm, f->rm.start_node, f->rm.goal_node, &f->a, &idx, &n,
                                  &len), SKERRY_OK);
    else
        assert_int_equal(sk_theta(&f->rm, f->rm.start_node, f->rm.goal_node, &f->ix, f->c,
                                  &f->a, &idx, &n, &len), SKERRY_OK);
    *search = len;
    pts = SK_NEW(&f->a, sk_vec2, n);
    assert_non_null(pts);
    for (i = 0; i < n; i++) pts[i] = f->rm.node[idx[i]];
    assert_true(sk_v2_dist(pts[0], f->s) < 1e-9 && sk_v2_dist(pts[n - 1], f->g) < 1e-9);
    /* the search's path itself keeps the clearance (brute force) */
    assert_true(sk_oracle_polyline_clearance(&f->m, pts, n) >= f->c * (1.0 - 1e-9));
    sk_refine_params_default(&rp, f->c);
    assert_int_equal(sk_refine(pts, n, &f->ix, &rp, &f->a, &rr), SKERRY_OK);
    assert_true(sk_oracle_polyline_clearance(&f->m, rr.pt, rr.n) >= f->c * (1.0 - 1e-9));
    return rr.length_m;
}

static double exact_length(fixture *f)
{
    sk_oracle *o = sk_oracle_new(&f->m, f->c);
    double L;
    assert_non_null(o);
    L = sk_oracle_shortest(o, f->s, f->g, NULL, NULL);
    sk_oracle_free(o);
    assert_true(L > 0.0);
    return L;
}

static void strait_route_within_one_percent_of_exact(void **state)
{
    static const double widths[] = { 12.0, 16.0, 20.0 };   /* margin over 2c, m */
    int wi, kind;
    (void)state;
    for (wi = 0; wi < 3; wi++) {
        fixture f;
        double L, plain, plain_search, r[2], q[2];
        setup(&f, 24.44, 2.0 * 24.44 + widths[wi], 100.0);
        L = exact_length(&f);
        assert_true(cut_strait(&f.rm) > 0);
        plain = refined_length(&f, 0, &plain_search);
        assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, f.c, 200.0, SK_BRIDGE_PER_NODE, &f.a,
                                           NULL), SKERRY_OK);
        for (kind = 0; kind < 2; kind++) {
            r[kind] = refined_length(&f, kind, &q[kind]) / L;
            q[kind] /= L;
            assert_true(r[kind] >= 1.0 - 1e-6);       /* the oracle is the shortest */
            assert_true(r[kind] <= 1.01);
        }
        print_message("strait +%.1f m: search / exact: plain A* %.4f, bridged A* %.4f, Theta* "
                      "%.4f; refined / exact %.5f, %.5f, %.5f\n", widths[wi], plain_search / L,
                      q[0], q[1], plain / L, r[0], r[1]);
        /* the cut roadmap has lost the strait: its A* path goes round the islands
           (this checks the test, not the code) */
        assert_true(plain_search / L > 1.4);
        /* the bridged one goes through it */
        assert_true(q[0] < 1.1 && q[1] < 1.1);
        sk_oracle_map_free(&f.m);
    }
}

static void bridges_keep_clearance_and_the_old_graph(void **state)
{
    static const double cls[] = { 15.0, 24.44, 40.0 };
    int ci;
    (void)state;
    for (ci = 0; ci < 3; ci++) {
        fixture f;
        sk_roadmap old;
        int added = -1, i, e, nbr = 0;
        setup(&f, cls[ci], 2.0 * 24.44 + 12.0, 100.0);
        cut_strait(&f.rm);
        old = f.rm;
        assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, f.c, 200.0, 3, &f.a, &added),
                         SKERRY_OK);
        assert_true(added >= 0);
        assert_int_equal(f.rm.nn, old.nn);
        assert_ptr_equal(f.rm.node, old.node);
        assert_int_equal(f.rm.start_node, old.start_node);
        assert_int_equal(f.rm.nhalf, old.nhalf + 2 * added);
        assert_int_equal(f.rm.adj_start[0], 0);
        assert_int_equal(f.rm.adj_start[f.rm.nn], f.rm.nhalf);
        for (i = 0; i < f.rm.nn; i++) {
            int nold = old.adj_start[i + 1] - old.adj_start[i];
            int nnew = f.rm.adj_start[i + 1] - f.rm.adj_start[i];
            assert_true(nnew >= nold);
            /* the old half-edges first, in their order, with their weights */
            for (e = 0; e < nold; e++) {
                assert_int_equal(f.rm.adj[f.rm.adj_start[i] + e], old.adj[old.adj_start[i] + e]);
                assert_true(f.rm.w[f.rm.adj_start[i] + e] == old.w[old.adj_start[i] + e]);
            }
            for (e = f.rm.adj_start[i] + nold; e < f.rm.adj_start[i + 1]; e++) {
                int j = f.rm.adj[e], k, back = 0;
                sk_vec2 seg[2];
                double d;
                assert_true(j >= 0 && j < f.rm.nn && j != i);
                seg[0] = f.rm.node[i];
                seg[1] = f.rm.node[j];
                d = sk_v2_dist(seg[0], seg[1]);
                assert_true(fabs(f.rm.w[e] - d) <= 1e-9 * (1.0 + d));
                assert_true(d <= 200.0 * (1.0 + 1e-12));
                assert_true(sk_oracle_polyline_clearance(&f.m, seg, 2) >= f.c * (1.0 - 1e-9));
                /* one of the two ends had degree <= 1, and the edge is symmetric */
                assert_true(old.adj_start[i + 1] - old.adj_start[i] <= 1 ||
                            old.adj_start[j + 1] - old.adj_start[j] <= 1);
                for (k = f.rm.adj_start[j]; k < f.rm.adj_start[j + 1]; k++)
                    if (f.rm.adj[k] == i) back = 1;
                assert_true(back);
                nbr++;
            }
        }
        assert_int_equal(nbr, 2 * added);
        sk_oracle_map_free(&f.m);
    }
}

static void bad_arguments_and_out_of_memory(void **state)
{
    fixture f;
    sk_roadmap keep;
    size_t mark;
    int k, ok = 0, added;
    (void)state;
    setup(&f, 24.44, 2.0 * 24.44 + 12.0, 100.0);
    assert_true(cut_strait(&f.rm) > 0);
    assert_int_equal(sk_roadmap_bridge(NULL, &f.ix, 1, 1, 1, &f.a, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_roadmap_bridge(&f.rm, NULL, 1, 1, 1, &f.a, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, -1, 1, 1, &f.a, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, NAN, 1, 1, &f.a, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, 1, 0, 1, &f.a, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, 1, INFINITY, 1, &f.a, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, 1, 1, -1, &f.a, NULL), SKERRY_E_ARG);
    /* max_per_node 0: nothing added, graph unchanged */
    keep = f.rm;
    assert_int_equal(sk_roadmap_bridge(&f.rm, &f.ix, f.c, 200, 0, &f.a, &added), SKERRY_OK);
    assert_int_equal(added, 0);
    assert_ptr_equal(f.rm.adj, keep.adj);
    /* an arena that ends k bytes after the mark, growing until the call completes:
       every failure is SKERRY_E_NOMEM with the roadmap and the arena unchanged */
    mark = sk_arena_mark(&f.a);
    for (k = 0; k < (8 << 20) && !ok; k += 256) {
        sk_arena b = f.a;
        skerry_status st;
        b.cap = mark + (size_t)k < b.cap ? mark + (size_t)k : b.cap;
        f.rm = keep;
        st = sk_roadmap_bridge(&f.rm, &f.ix, f.c, 200, 3, &b, &added);
        if (st == SKERRY_OK) { ok = 1; assert_true(added > 0); break; }
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_ptr_equal(f.rm.adj, keep.adj);
        assert_int_equal(f.rm.nhalf, keep.nhalf);
        assert_int_equal(sk_arena_mark(&b), mark);
    }
    assert_true(ok);
    sk_oracle_map_free(&f.m);
}

/* Theta* and A* on the (bridged) Voronoi roadmaps of random archipelagos: each path
   starts and ends at the requested points, every segment keeps the clearance by brute
   force, Theta*'s length is the length of its polyline, never below the exact
   shortest path and never above A*'s walk (a straight segment from a parent is only
   taken when it is shorter); both refine to within 1 % of the exact length. */
static void theta_and_astar_on_random_archipelagos(void **state)
{
    int seed, routes = 0;
    double worst[2] = { 0.0, 0.0 };
    (void)state;
    for (seed = 1; seed <= 12; seed++) {
        sk_map m;
        sk_arena a;
        sk_edge_index ix;
        sk_oracle *o;
        unsigned rs = 7u * (unsigned)seed + 1u;
        double c = 10.0 + 3.0 * (seed % 4);
        int pair;
        assert_int_equal(sk_oracle_synth_map(&m, (unsigned)seed, 2000.0, 14, 1.5 * c + 5.0), 0);
        o = sk_oracle_new(&m, c);
        assert_non_null(o);
        sk_arena_init(&a, pool, sizeof pool);
        assert_int_equal(sk_edge_index_build(&ix, &m, &a), SKERRY_OK);
        for (pair = 0; pair < 3; pair++) {
            sk_vec2 s, g;
            sk_roadmap rm;
            sk_roadmap_params prm;
            size_t mark = sk_arena_mark(&a);
            double L, lens[2];
            int kind, tries = 0;
            do {
                s = sk_v2(50 + 1900 * sk_oracle_rand(&rs), 50 + 1900 * sk_oracle_rand(&rs));
                g = sk_v2(50 + 1900 * sk_oracle_rand(&rs), 50 + 1900 * sk_oracle_rand(&rs));
                tries++;
            } while ((sk_oracle_point_clearance(&m, s) < c + 1.0 ||
                      sk_oracle_point_clearance(&m, g) < c + 1.0 || !sk_oracle_in_water(&m, s) ||
                      !sk_oracle_in_water(&m, g) || sk_v2_dist(s, g) < 800.0) && tries < 1000);
            assert_true(tries < 1000);
            L = sk_oracle_shortest(o, s, g, NULL, NULL);
            if (!(L > 0.0)) continue;
            memset(&prm, 0, sizeof prm);
            prm.dd_m = 50.0; prm.clearance_m = c; prm.start = s; prm.goal = g;
            prm.max_nodes = 100000; prm.max_generators = 100000;
            assert_int_equal(sk_roadmap_voronoi(&rm, &ix, &prm, &a), SKERRY_OK);
            assert_int_equal(sk_roadmap_bridge(&rm, &ix, c, 100.0, SK_BRIDGE_PER_NODE, &a, NULL),
                             SKERRY_OK);
            for (kind = 0; kind < 2; kind++) {
                int *idx = NULL, n = 0, i;
                double len = -1.0;
                sk_vec2 *pts;
                sk_refine_params rp;
                sk_refine_result rr;
                skerry_status st = kind == 0
                    ? sk_astar(&rm, rm.start_node, rm.goal_node, &a, &idx, &n, &len)
                    : sk_theta(&rm, rm.start_node, rm.goal_node, &ix, c, &a, &idx, &n, &len);
                if (st == SKERRY_E_NOPATH && kind == 0) break;   /* the roadmap lost it */
                assert_int_equal(st, SKERRY_OK);
                pts = SK_NEW(&a, sk_vec2, n);
                assert_non_null(pts);
                for (i = 0; i < n; i++) pts[i] = rm.node[idx[i]];
                assert_true(sk_v2_dist(pts[0], s) < 1e-9 && sk_v2_dist(pts[n - 1], g) < 1e-9);
                assert_true(sk_oracle_polyline_clearance(&m, pts, n) >= c * (1.0 - 1e-9));
                if (kind == 1)
                    assert_true(fabs(len - sk_path_length(pts, n)) <= 1e-9 * len);
                assert_true(len >= L * (1.0 - 1e-6));
                lens[kind] = len;
                sk_refine_params_default(&rp, c);
                assert_int_equal(sk_refine(pts, n, &ix, &rp, &a, &rr), SKERRY_OK);
                if (rr.length_m / L > worst[kind]) worst[kind] = rr.length_m / L;
                if (kind == 1) {
                    assert_true(lens[1] <= lens[0] * (1.0 + 1e-12));
                    routes++;
                }
            }
            sk_arena_reset(&a, mark);
        }
        sk_oracle_free(o);
        sk_oracle_map_free(&m);
    }
    print_message("%d routes: refined / exact at most %.5f (A*), %.5f (Theta*)\n", routes,
                  worst[0], worst[1]);
    assert_true(routes >= 24);
    assert_true(worst[0] <= 1.01 && worst[1] <= 1.01);
}

static void theta_bad_arguments(void **state)
{
    fixture f;
    int *idx, n;
    double len;
    (void)state;
    setup(&f, 24.44, 2.0 * 24.44 + 12.0, 100.0);
    assert_int_equal(sk_theta(&f.rm, f.rm.start_node, f.rm.goal_node, NULL, f.c, &f.a, &idx,
                              &n, &len), SKERRY_E_ARG);
    assert_int_equal(sk_theta(&f.rm, f.rm.start_node, f.rm.goal_node, &f.ix, -1.0, &f.a, &idx,
                              &n, &len), SKERRY_E_ARG);
    assert_int_equal(sk_theta(&f.rm, f.rm.start_node, f.rm.goal_node, &f.ix, NAN, &f.a, &idx,
                              &n, &len), SKERRY_E_ARG);
    assert_int_equal(sk_theta(&f.rm, -1, f.rm.goal_node, &f.ix, f.c, &f.a, &idx, &n, &len),
                     SKERRY_E_ARG);
    assert_int_equal(sk_theta(&f.rm, f.rm.start_node, f.rm.nn, &f.ix, f.c, &f.a, &idx, &n,
                              &len), SKERRY_E_ARG);
    /* start = goal: one node, length 0 */
    assert_int_equal(sk_theta(&f.rm, f.rm.start_node, f.rm.start_node, &f.ix, f.c, &f.a, &idx,
                              &n, &len), SKERRY_OK);
    assert_int_equal(n, 1);
    assert_int_equal(idx[0], f.rm.start_node);
    assert_true(len == 0.0);
    /* the strait cut and no bridges: Theta* must not jump the gap either (it only
       shortcuts along chains of roadmap edges), so its path goes round the islands */
    assert_true(cut_strait(&f.rm) > 0);
    assert_int_equal(sk_theta(&f.rm, f.rm.start_node, f.rm.goal_node, &f.ix, f.c, &f.a, &idx,
                              &n, &len), SKERRY_OK);
    assert_true(len > 1.4 * exact_length(&f));
    sk_oracle_map_free(&f.m);
}

/* sk_route_same_homotopy against the sides chosen by construction: routes round the
   square island of tests/support on its east and west sides differ, two on the same
   side (one with a detour that does not enclose the island) agree, in both orders. */
static void homotopy_of_routes_round_an_island(void **state)
{
    sk_map m;
    sk_vec2 east[3], east2[5], west[3];
    (void)state;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 200.0), 0);
    east[0] = sk_v2(-500, 0); east[1] = sk_v2(0, 400); east[2] = sk_v2(500, 0);
    west[0] = sk_v2(-500, 0); west[1] = sk_v2(0, -400); west[2] = sk_v2(500, 0);
    east2[0] = sk_v2(-500, 0); east2[1] = sk_v2(-300, 900); east2[2] = sk_v2(300, 700);
    east2[3] = sk_v2(0, 300); east2[4] = sk_v2(500, 0);
    assert_int_equal(sk_route_same_homotopy(&m, east, 3, west, 3), 0);
    assert_int_equal(sk_route_same_homotopy(&m, west, 3, east, 3), 0);
    assert_int_equal(sk_route_same_homotopy(&m, east, 3, east2, 5), 1);
    assert_int_equal(sk_route_same_homotopy(&m, east2, 5, east, 3), 1);
    assert_int_equal(sk_route_same_homotopy(&m, west, 3, west, 3), 1);
    assert_int_equal(sk_route_same_homotopy(&m, west, 3, east2, 5), 0);
    assert_int_equal(sk_route_same_homotopy(NULL, west, 3, east, 3), 0);
    assert_int_equal(sk_route_same_homotopy(&m, west, 0, east, 3), 0);
    sk_oracle_map_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(strait_route_within_one_percent_of_exact),
        cmocka_unit_test(bridges_keep_clearance_and_the_old_graph),
        cmocka_unit_test(bad_arguments_and_out_of_memory),
        cmocka_unit_test(theta_and_astar_on_random_archipelagos),
        cmocka_unit_test(theta_bad_arguments),
        cmocka_unit_test(homotopy_of_routes_round_an_island),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
