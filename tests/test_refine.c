/* SPDX-License-Identifier: BSD-3-Clause */
/* Refinement (line of sight + corner cutting): length against the exact-shortest-path
   oracle (tests/support/oracle.c), clearance by brute force over every map edge, the
   oracle itself against a closed form, bad input, the out-of-memory loop, and the
   real Stavanger map; the segment memo and the pruned nearest-ring scan against the
   reference mode. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <math.h>
#include <cmocka.h>
#include "refine.h"
#include "roadmap.h"
#include "scenarios.h"
#include "support/oracle.h"
#include "support/maps.h"

#define POOL (64u << 20)
static unsigned char *pool;

static void setup_index(sk_arena *a, sk_edge_index *ix, const sk_map *m)
{
    sk_arena_init(a, pool, POOL);
    assert_int_equal(sk_edge_index_build(ix, m, a), SKERRY_OK);
}

/* Checks every property of a refined path: ends kept, every vertex in water,
   clearance >= c (brute force), length <= ratio * oracle. Returns length/oracle. */
static double check_refined(const sk_map *m, const sk_refine_result *r, sk_vec2 s,
                            sk_vec2 g, double c, double oracle_len)
{
    int i;
    double cl, ratio;
    assert_true(r->n >= 2);
    assert_true(r->pt[0].x == s.x && r->pt[0].y == s.y);
    assert_true(r->pt[r->n - 1].x == g.x && r->pt[r->n - 1].y == g.y);
    for (i = 0; i < r->n; i++) assert_true(sk_oracle_in_water(m, r->pt[i]));
    cl = sk_oracle_polyline_clearance(m, r->pt, r->n);
    if (cl < c * (1.0 - 1e-9)) fprintf(stderr, "clearance %.9f < %.3f\n", cl, c);
    assert_true(cl >= c * (1.0 - 1e-9));
    assert_true(fabs(r->length_m - sk_path_length(r->pt, r->n)) < 1e-6);
    ratio = r->length_m / oracle_len;
    /* no clear path can beat the exact shortest one (oracle tolerance 1e-6) */
    assert_true(ratio >= 1.0 - 1e-5);
    return ratio;
}

/* The oracle against a closed form: a square island [-100,100]^2 in a big square,
   s = (-300, 0), g = (300, 0), clearance c: around the top two corners. */
static void oracle_matches_closed_form_square_island(void **st)
{
    sk_map m;
    sk_oracle *o;
    double c = 20.0, d, th, L, Lo;
    sk_vec2 s = sk_v2(-300, 0), g = sk_v2(300, 0), A = sk_v2(-100, 100);
    (void)st;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 100.0), 0);
    o = sk_oracle_new(&m, c);
    assert_non_null(o);
    d = sqrt((A.x - s.x) * (A.x - s.x) + (A.y - s.y) * (A.y - s.y));
    th = atan2(A.y - s.y, A.x - s.x) + asin(c / d);   /* tangent direction from s */
    L = 2.0 * (sqrt(d * d - c * c) + c * th) + 200.0;
    Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
    assert_true(fabs(Lo - L) < 1e-6 * L);
    /* a goal in plain sight: the straight segment */
    Lo = sk_oracle_shortest(o, s, sk_v2(-300, 700), NULL, NULL);
    assert_true(fabs(Lo - 700.0) < 1e-9);
    /* a goal inside the island: none */
    assert_true(sk_oracle_shortest(o, s, sk_v2(0, 0), NULL, NULL) < 0.0);
    sk_oracle_free(o);
    sk_oracle_map_free(&m);
}

static void refines_square_island_to_near_optimal(void **st)
{
    sk_vec2 path[5];
    sk_map m;
    sk_oracle *o;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params prm;
    sk_refine_result r;
    double c = 20.0, Lo, ratio;
    sk_vec2 s = sk_v2(-300, 0), g = sk_v2(300, 0);
    (void)st;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 100.0), 0);
    o = sk_oracle_new(&m, c);
    assert_non_null(o);
    Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
    setup_index(&a, &ix, &m);
    /* a wide detour over the top */
    path[0] = s; path[1] = sk_v2(-300, 400); path[2] = sk_v2(0, 500);
    path[3] = sk_v2(300, 400); path[4] = g;
    sk_refine_params_default(&prm, c);
    assert_int_equal(sk_refine(path, 5, &ix, &prm, &a, &r), SKERRY_OK);
    ratio = check_refined(&m, &r, s, g, c, Lo);
    assert_true(ratio <= 1.03);
    assert_true(r.converged);
    assert_true(r.length_m < r.length_los_m);
    sk_oracle_free(o);
    sk_oracle_map_free(&m);
}

/* A start and a goal on a random map of side 2000 m: in water, c + 5 m clear of land
   and at least 800 m apart (at most 100 draws). One draw per statement: the order in
   which a call's arguments are evaluated is unspecified (x86-64 and aarch64 GCC
   differ), and the routes must be the same on every target. */
static void draw_ends(const sk_map *m, unsigned *rs, double c, sk_vec2 *s, sk_vec2 *g)
{
    int tries = 0;
    do {
        double r1 = sk_oracle_rand(rs), r2 = sk_oracle_rand(rs);
        double r3 = sk_oracle_rand(rs), r4 = sk_oracle_rand(rs);
        *s = sk_v2(2000.0 * r2, 2000.0 * r1);
        *g = sk_v2(2000.0 * r4, 2000.0 * r3);
        tries++;
    } while (tries < 100 && (!sk_oracle_in_water(m, *s) || !sk_oracle_in_water(m, *g) ||
                             sk_oracle_point_clearance(m, *s) < c + 5.0 ||
                             sk_oracle_point_clearance(m, *g) < c + 5.0 ||
                             sk_v2_dist(*s, *g) < 800.0));
    assert_true(tries < 100);
}

/* Random maps: crude 8-connected grid paths (25 m cells) refined, against the oracle.
   The grid metric overestimates diagonal-ish lengths by up to 8 %, so the grid path
   often passes an island on the side that is longer in the plane: the flips must
   bring those back (without them, about 1 % of these routes end above 1.03). */
#define RANDOM_SEEDS 75
static void refines_random_maps_within_3_percent(void **st)
{
    int seed, q, tested = 0, flips = 0, flipped_routes = 0;
    double worst = 0.0, sum = 0.0;
    (void)st;
    for (seed = 1; seed <= RANDOM_SEEDS; seed++) {
        sk_map m;
        sk_oracle *o;
        sk_arena a;
        sk_edge_index ix;
        unsigned rs = (unsigned)seed * 7919u;
        double c = 10.0 + 10.0 * (seed % 3);
        assert_int_equal(sk_oracle_synth_map(&m, (unsigned)seed, 2000.0, 14, 1.5 * c + 5.0), 0);
        o = sk_oracle_new(&m, c);
        assert_non_null(o);
        setup_index(&a, &ix, &m);
        for (q = 0; q < 4; q++) {
            sk_vec2 s, g, *gp = NULL;
            int ng;
            double Lo;
            sk_refine_params prm;
            sk_refine_result r;
            size_t mark;
            draw_ends(&m, &rs, c, &s, &g);
            ng = sk_oracle_grid_path(&m, s, g, c, 25.0, &gp);
            Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
            if (ng == 0) { assert_true(Lo < 0.0); continue; }
            assert_true(Lo > 0.0);
            mark = sk_arena_mark(&a);
            sk_refine_params_default(&prm, c);
            assert_int_equal(sk_refine(gp, ng, &ix, &prm, &a, &r), SKERRY_OK);
            {
                double ratio = check_refined(&m, &r, s, g, c, Lo);
                double raw = sk_path_length(gp, ng) / Lo;
                if (ratio > worst) worst = ratio;
                sum += ratio;
                tested++;
                flips += r.flips;
                flipped_routes += r.flips > 0;
                if (ratio > 1.03)
                    fprintf(stderr, "seed %d q %d: raw %.4f refined %.4f (n %d, passes %d, flips %d)\n",
                            seed, q, raw, ratio, r.n, r.passes, r.flips);
                assert_true(ratio <= 1.03);
            }
            sk_arena_reset(&a, mark);
            free(gp);
        }
        sk_oracle_free(o);
        sk_oracle_map_free(&m);
    }
    fprintf(stderr, "random maps: %d routes, refined/oracle mean %.5f worst %.5f, "
            "%d flips on %d routes\n", tested, sum / tested, worst, flips, flipped_routes);
    assert_true(tested >= 250);
    /* the flips ran: some crude paths start on the long side of an island */
    assert_true(flipped_routes > 0);
    /* within its homotopy class the refinement lands within ~0.05 %; a mean above
       1.001 would mean routes are left in the wrong class */
    assert_true(sum / tested <= 1.001);
}

/* A crude path around the far side of an island (the long way): corner cutting and
   line of sight keep it there (about 1.5 x the shortest), the flip takes the near
   side. Second map: a small island next to the big one blocks the flipped route's
   straight legs, so the flip has to take that island into its search too and pass
   between the two. */
static void flip_takes_the_short_side_of_an_island(void **st)
{
    sk_vec2 pts[12], path[6];
    int cnt[3] = {4, 4, 4}, k;
    sk_map m;
    sk_oracle *o;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params prm;
    sk_refine_result r;
    double c = 20.0, Lo, ratio;
    sk_vec2 s = sk_v2(-600, 0), g = sk_v2(600, 0);
    (void)st;
    pts[0] = sk_v2(-1000, -1000); pts[1] = sk_v2(1000, -1000);
    pts[2] = sk_v2(1000, 1000); pts[3] = sk_v2(-1000, 1000);
    /* a wide island between start and goal; the crude path goes round its far end
       (y = 400 side, via y = 600..700) although its near end (y = -50) is far closer */
    pts[4] = sk_v2(-300, -50); pts[5] = sk_v2(300, -50);
    pts[6] = sk_v2(300, 400); pts[7] = sk_v2(-300, 400);
    /* map 2 only: a small island on the straight leg from the start to the big
       island's near corner */
    pts[8] = sk_v2(-480, -80); pts[9] = sk_v2(-420, -80);
    pts[10] = sk_v2(-420, -30); pts[11] = sk_v2(-480, -30);
    path[0] = s; path[1] = sk_v2(-600, 600); path[2] = sk_v2(0, 700);
    path[3] = sk_v2(600, 600); path[4] = g;
    for (k = 0; k < 2; k++) {
        assert_int_equal(sk_oracle_make_map(&m, pts, cnt, 2 + k), 0);
        o = sk_oracle_new(&m, c);
        assert_non_null(o);
        Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
        setup_index(&a, &ix, &m);
        /* without flips: stuck on the long side */
        sk_refine_params_default(&prm, c);
        prm.max_flips = 0;
        assert_int_equal(sk_refine(path, 5, &ix, &prm, &a, &r), SKERRY_OK);
        ratio = check_refined(&m, &r, s, g, c, Lo);
        assert_int_equal(r.flips, 0);
        assert_true(ratio > 1.3);
        /* with flips: the short side, within 0.1 % of the exact length */
        sk_refine_params_default(&prm, c);
        assert_int_equal(sk_refine(path, 5, &ix, &prm, &a, &r), SKERRY_OK);
        ratio = check_refined(&m, &r, s, g, c, Lo);
        fprintf(stderr, "flip map %d: refined %.5f x exact (%.1f m), %d flips, %d pts\n",
                k + 1, ratio, Lo, r.flips, r.n);
        assert_true(r.flips >= 1);
        assert_true(ratio <= 1.001);
        assert_true(r.converged);
        sk_oracle_free(o);
        sk_oracle_map_free(&m);
    }
}

static void straight_and_degenerate_paths(void **st)
{
    sk_vec2 pts[4], path[6];
    int cnt[1] = {4};
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params prm;
    sk_refine_result r;
    (void)st;
    pts[0] = sk_v2(0, 0); pts[1] = sk_v2(1000, 0); pts[2] = sk_v2(1000, 1000); pts[3] = sk_v2(0, 1000);
    assert_int_equal(sk_oracle_make_map(&m, pts, cnt, 1), 0);
    setup_index(&a, &ix, &m);
    sk_refine_params_default(&prm, 20.0);
    /* zig-zag in open water collapses to the straight segment */
    path[0] = sk_v2(100, 100); path[1] = sk_v2(300, 500); path[2] = sk_v2(300, 500);
    path[3] = sk_v2(500, 200); path[4] = sk_v2(800, 800); path[5] = sk_v2(900, 900);
    assert_int_equal(sk_refine(path, 6, &ix, &prm, &a, &r), SKERRY_OK);
    assert_int_equal(r.n, 2);
    assert_true(fabs(r.length_m - sqrt(2.0) * 800.0) < 1e-9);
    /* start == goal */
    path[1] = path[0];
    assert_int_equal(sk_refine(path, 2, &ix, &prm, &a, &r), SKERRY_OK);
    assert_int_equal(r.n, 2);
    assert_true(r.length_m == 0.0);
    sk_oracle_map_free(&m);
}

static void bad_input_is_rejected(void **st)
{
    sk_vec2 path[3];
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params prm;
    sk_refine_result r;
    (void)st;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 100.0), 0);
    setup_index(&a, &ix, &m);
    sk_refine_params_default(&prm, 20.0);
    path[0] = sk_v2(-300, 0); path[1] = sk_v2(300, 0); path[2] = sk_v2(300, 500);
    /* through the island */
    assert_int_equal(sk_refine(path, 2, &ix, &prm, &a, &r), SKERRY_E_ARG);
    /* within the clearance of the island (passes 10 m from it) */
    path[0] = sk_v2(-300, 110); path[1] = sk_v2(300, 110);
    assert_int_equal(sk_refine(path, 2, &ix, &prm, &a, &r), SKERRY_E_ARG);
    path[0] = sk_v2(-300, 130); path[1] = sk_v2(300, 130);
    assert_int_equal(sk_refine(path, 2, &ix, &prm, &a, &r), SKERRY_OK);
    assert_int_equal(sk_refine(path, 1, &ix, &prm, &a, &r), SKERRY_E_ARG);
    assert_int_equal(sk_refine(NULL, 2, &ix, &prm, &a, &r), SKERRY_E_ARG);
    path[1].x = NAN;
    assert_int_equal(sk_refine(path, 2, &ix, &prm, &a, &r), SKERRY_E_ARG);
    path[1].x = 300;
    prm.clearance_m = -1.0;
    assert_int_equal(sk_refine(path, 2, &ix, &prm, &a, &r), SKERRY_E_ARG);
    sk_refine_params_default(&prm, 20.0);
    prm.max_points = 2;
    assert_int_equal(sk_refine(path, 3, &ix, &prm, &a, &r), SKERRY_E_CAPACITY);
    sk_oracle_map_free(&m);
}

static void pass_cap_is_reported(void **st)
{
    sk_vec2 path[5];
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params prm;
    sk_refine_result r;
    (void)st;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 100.0), 0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(-300, 0); path[1] = sk_v2(-300, 400); path[2] = sk_v2(0, 500);
    path[3] = sk_v2(300, 400); path[4] = sk_v2(300, 0);
    sk_refine_params_default(&prm, 20.0);
    prm.max_passes = 1;
    assert_int_equal(sk_refine(path, 5, &ix, &prm, &a, &r), SKERRY_E_INTERNAL);
    assert_int_equal(r.converged, 0);
    assert_int_equal(r.passes, 1);
    /* the path is still valid and clear */
    assert_true(r.n >= 2);
    assert_true(sk_oracle_polyline_clearance(&m, r.pt, r.n) >= 20.0 * (1.0 - 1e-9));
    sk_oracle_map_free(&m);
}

static void out_of_memory_at_every_allocation(void **st)
{
    sk_vec2 path[5];
    int k, ok = 0;
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params prm;
    sk_refine_result r;
    (void)st;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 100.0), 0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(-300, 0); path[1] = sk_v2(-300, 400); path[2] = sk_v2(0, 500);
    path[3] = sk_v2(300, 400); path[4] = sk_v2(300, 0);
    sk_refine_params_default(&prm, 20.0);
    for (k = 1; k < 50 && !ok; k++) {
        size_t mark = sk_arena_mark(&a);
        skerry_status s;
        a.fail_at = a.allocs + k;
        a.failed = 0;
        s = sk_refine(path, 5, &ix, &prm, &a, &r);
        if (s == SKERRY_OK) ok = 1;
        else assert_int_equal(s, SKERRY_E_NOMEM);
        a.fail_at = 0;
        sk_arena_reset(&a, mark);
    }
    assert_true(ok);
    sk_oracle_map_free(&m);
}

/* ---- the real map ----------------------------------------------------------- */
#define STAV_MAP "../maps/stavanger_north_osm_clean.geojson"
#define STAV_SCEN "../maps/scenarios.json"

/* Voronoi roadmap (dd = 100 m) + A* path of a scenario; malloc'ed. */
static int stavanger_route(sup_map *sm, const char *name, double *c, sk_vec2 *s, sk_vec2 *g,
                           sk_vec2 **path)
{
    scen_t sc;
    char err[256];
    sk_roadmap rm;
    sk_roadmap_params rp;
    int *idx = NULL, np = 0, j;
    double len;
    size_t mark = sk_arena_mark(&sm->arena);
    assert_int_equal(scen_find(STAV_SCEN, STAV_MAP, name, &sc, err, sizeof err), 0);
    /* the scenario frame is the map's frame */
    assert_true(fabs(sc.lat0_deg - sm->gj.desc.lat0_deg) < 1e-12);
    assert_true(fabs(sc.lon0_deg - sm->gj.desc.lon0_deg) < 1e-12);
    *c = sc.clearance_m;
    *s = sk_v2(sc.start_north_m, sc.start_east_m);
    *g = sk_v2(sc.goal_north_m, sc.goal_east_m);
    memset(&rp, 0, sizeof rp);
    rp.dd_m = 100.0; rp.clearance_m = *c; rp.start = *s; rp.goal = *g;
    rp.max_nodes = 200000; rp.max_generators = 200000;
    assert_int_equal(sk_roadmap_voronoi(&rm, &sm->ix, &rp, &sm->arena), SKERRY_OK);
    assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &sm->arena, &idx, &np, &len),
                     SKERRY_OK);
    *path = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)np);
    assert_non_null(*path);
    for (j = 0; j < np; j++) (*path)[j] = rm.node[idx[j]];
    sk_arena_reset(&sm->arena, mark);
    return np;
}

static void stavanger_routes_within_3_percent_of_exact(void **st)
{
    static const char *names[] = {"paper", "rand00", "rand03", "rand04", "rand10", "rand19"};
    sup_map sm;
    skerry_error err;
    sk_oracle *o = NULL;
    double c = 20.0;
    int i;
    (void)st;
    assert_int_equal(sup_map_load(&sm, STAV_MAP, &err), 0);
    for (i = 0; i < (int)(sizeof names / sizeof names[0]); i++) {
        sk_vec2 s, g, *path;
        int np = stavanger_route(&sm, names[i], &c, &s, &g, &path);
        size_t mark = sk_arena_mark(&sm.arena);
        sk_refine_params prm;
        sk_refine_result r;
        double Lo, ratio;
        if (!o) { o = sk_oracle_new(&sm.map, c); assert_non_null(o); }
        Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
        assert_true(Lo > 0.0);
        sk_refine_params_default(&prm, c);
        assert_int_equal(sk_refine(path, np, &sm.ix, &prm, &sm.arena, &r), SKERRY_OK);
        ratio = check_refined(&sm.map, &r, s, g, c, Lo);
        fprintf(stderr, "stavanger %-6s: A* %.4f, LOS %.4f, refined %.5f x exact (%.1f m), %d pts\n",
                names[i], sk_path_length(path, np) / Lo, r.length_los_m / Lo, ratio, Lo, r.n);
        assert_true(ratio <= 1.03);
        if (i == 0) {
            /* the headline scenario: the exact route takes the narrow passage, the
               refinement keeps it (the detour is about 16 % longer) */
            assert_true(ratio <= 1.01);
        }
        sk_arena_reset(&sm.arena, mark);
        free(path);
    }
    sk_oracle_free(o);
    sup_map_free(&sm);
}

/* ---- shortcuts change nothing ------------------------------------------------------
   The segment memo, the private segment query with blocker hints, the nearest-ring
   pruning and the flip search's heap and closed list must give exactly the output
   of the reference mode (plain scans, every query from scratch): same points bit for
   bit, same counters, on 90 routes over random maps and 4 Stavanger routes (flips
   among them). A small max_points gives a 64-slot memo that fills up (queries of new
   segments then bypass it). */
static void same_result(const sk_refine_result *x, const sk_refine_result *y)
{
    assert_int_equal(x->n, y->n);
    assert_memory_equal(x->pt, y->pt, sizeof(sk_vec2) * (size_t)x->n);
    assert_memory_equal(&x->length_m, &y->length_m, sizeof(double));
    assert_memory_equal(&x->length_los_m, &y->length_los_m, sizeof(double));
    assert_int_equal(x->n_los, y->n_los);
    assert_int_equal(x->passes, y->passes);
    assert_int_equal(x->cuts, y->cuts);
    assert_int_equal(x->checks, y->checks);
    assert_int_equal(x->converged, y->converged);
    assert_int_equal(x->saturated, y->saturated);
    assert_int_equal(x->flips, y->flips);
}

/* refines path with and without the shortcuts, at the default max_points (a
   4096-slot memo) and at max_points 100 (64 slots), and compares; adds the memo hits
   of the two shortcut runs to hits[0], hits[1] */
static void refine_both_ways(const sk_vec2 *path, int np, sk_edge_index *ix, double c,
                             sk_arena *a, long hits[2], int *flips)
{
    sk_refine_params prm;
    sk_refine_result ref, fast;
    int k;
    for (k = 0; k < 2; k++) {
        size_t mark = sk_arena_mark(a);
        skerry_status s0, s1;
        sk_refine_params_default(&prm, c);
        if (k == 1) prm.max_points = np > 100 ? np : 100;
        prm.reference = 1;
        s0 = sk_refine(path, np, ix, &prm, a, &ref);
        assert_int_equal(ref.memo_hits, 0);
        prm.reference = 0;
        s1 = sk_refine(path, np, ix, &prm, a, &fast);
        assert_int_equal(s0, SKERRY_OK);
        assert_int_equal(s1, s0);
        same_result(&fast, &ref);
        hits[k] += fast.memo_hits;
        if (k == 0) *flips += ref.flips;
        sk_arena_reset(a, mark);
    }
}

static void shortcuts_change_nothing(void **st)
{
    static const char *names[] = {"paper", "rand03", "rand10", "rand11"};
    int seed, q, i, routes = 0, flips = 0;
    long hits[2] = {0, 0};
    sup_map sm;
    skerry_error err;
    (void)st;
    for (seed = 1; seed <= 30; seed++) {
        sk_map m;
        sk_arena a;
        sk_edge_index ix;
        unsigned rs = (unsigned)seed * 104729u;
        double c = 10.0 + 10.0 * (seed % 3);
        assert_int_equal(sk_oracle_synth_map(&m, (unsigned)seed, 2000.0, 14, 1.5 * c + 5.0), 0);
        setup_index(&a, &ix, &m);
        for (q = 0; q < 3; q++) {
            sk_vec2 s, g, *gp = NULL;
            int ng;
            draw_ends(&m, &rs, c, &s, &g);
            ng = sk_oracle_grid_path(&m, s, g, c, 25.0, &gp);
            if (ng >= 2) {
                refine_both_ways(gp, ng, &ix, c, &a, hits, &flips);
                routes++;
            }
            free(gp);
        }
        sk_oracle_map_free(&m);
    }
    assert_int_equal(sup_map_load(&sm, STAV_MAP, &err), 0);
    for (i = 0; i < (int)(sizeof names / sizeof names[0]); i++) {
        sk_vec2 s, g, *path;
        double c;
        int np = stavanger_route(&sm, names[i], &c, &s, &g, &path);
        refine_both_ways(path, np, &sm.ix, c, &sm.arena, hits, &flips);
        routes++;
        free(path);
    }
    sup_map_free(&sm);
    fprintf(stderr, "shortcuts: %d routes (%d flips) identical; memo hits %ld (full memo), "
            "%ld (64 slots)\n", routes, flips, hits[0], hits[1]);
    assert_true(routes >= 60);
    assert_true(flips > 0);             /* the flip searches (pruned scans) ran */
    assert_true(hits[0] > 0);
    assert_true(hits[1] > 0 && hits[1] < hits[0]);   /* the small memo filled up */
}

/* ---- the side filter at its margin -------------------------------------------------
   The fast segment query passes an edge whose both ends lie beyond cl + 1e-6 m (plus
   1e-9 of the coordinate differences) on one side of the segment's line. Segments
   beside a long straight shore at cl + delta, delta from -1e-5 to 1e-3 m, parallel or
   tilted, along the shore or past its corner, near the origin and 1e5 m away: the
   input check of sk_refine (the fast query) must give the status of the reference
   mode (the edge index), and the brute-force clearance decides it where it is not
   within 1e-7 m of cl. */
static void side_filter_agrees_at_its_margin(void **st)
{
    static const double deltas[] = {-1e-5, -2e-6, -1e-6, -1e-8, 0.0, 1e-8, 1e-7, 1e-6,
                                    2e-6, 5e-6, 8e-6, 1e-5, 1e-4, 1e-3};
    static const double tilts[] = {0.0, 1e-9, 1e-6, 1e-3, 0.05};
    static const double offs[] = {0.0, 1e5};
    static const double x0s[] = {-1000.0, 1500.0, 2010.0};  /* along, past the corner */
    const double c = 20.0;
    int io, id, it, ix0, runs = 0, decided = 0;
    (void)st;
    for (io = 0; io < 2; io++) {
        double o = offs[io];
        sk_vec2 pts[8];
        int cnt[2] = {4, 4};
        sk_map m;
        sk_arena a;
        sk_edge_index ix;
        pts[0] = sk_v2(o - 5000, o - 5000); pts[1] = sk_v2(o + 5000, o - 5000);
        pts[2] = sk_v2(o + 5000, o + 5000); pts[3] = sk_v2(o - 5000, o + 5000);
        /* the island: its top side y = o is the straight shore */
        pts[4] = sk_v2(o - 2000, o - 50); pts[5] = sk_v2(o + 2000, o - 50);
        pts[6] = sk_v2(o + 2000, o); pts[7] = sk_v2(o - 2000, o);
        assert_int_equal(sk_oracle_make_map(&m, pts, cnt, 2), 0);
        setup_index(&a, &ix, &m);
        for (id = 0; id < (int)(sizeof deltas / sizeof deltas[0]); id++)
            for (it = 0; it < (int)(sizeof tilts / sizeof tilts[0]); it++)
                for (ix0 = 0; ix0 < 3; ix0++) {
                    sk_vec2 path[2];
                    sk_refine_params prm;
                    sk_refine_result ref, fast;
                    skerry_status s0, s1;
                    double cl, y = o + c + deltas[id];
                    path[0] = sk_v2(o + x0s[ix0], y);
                    path[1] = sk_v2(o + x0s[ix0] + 2000.0, y + 2000.0 * tilts[it]);
                    sk_refine_params_default(&prm, c);
                    prm.max_flips = 0;
                    prm.reference = 1;
                    s0 = sk_refine(path, 2, &ix, &prm, &a, &ref);
                    prm.reference = 0;
                    s1 = sk_refine(path, 2, &ix, &prm, &a, &fast);
                    assert_int_equal(s1, s0);
                    if (s0 == SKERRY_OK) same_result(&fast, &ref);
                    cl = sk_oracle_polyline_clearance(&m, path, 2);
                    if (cl >= c + 1e-7) { assert_int_equal(s0, SKERRY_OK); decided++; }
                    if (cl <= c - 1e-7) { assert_int_equal(s0, SKERRY_E_ARG); decided++; }
                    runs++;
                }
        sk_oracle_map_free(&m);
    }
    assert_true(runs == 2 * 14 * 5 * 3);
    assert_true(decided > runs / 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(oracle_matches_closed_form_square_island),
        cmocka_unit_test(refines_square_island_to_near_optimal),
        cmocka_unit_test(refines_random_maps_within_3_percent),
        cmocka_unit_test(flip_takes_the_short_side_of_an_island),
        cmocka_unit_test(straight_and_degenerate_paths),
        cmocka_unit_test(bad_input_is_rejected),
        cmocka_unit_test(pass_cap_is_reported),
        cmocka_unit_test(out_of_memory_at_every_allocation),
        cmocka_unit_test(stavanger_routes_within_3_percent_of_exact),
        cmocka_unit_test(shortcuts_change_nothing),
        cmocka_unit_test(side_filter_agrees_at_its_margin),
    };
    int rc;
    pool = (unsigned char *)malloc(POOL);
    if (!pool) return 1;
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(pool);
    return rc;
}
