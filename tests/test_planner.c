/* SPDX-License-Identifier: BSD-3-Clause */
/* Planner: limits, memory sizing and creation in the caller's buffer, settings,
   status strings; map loading and queries; the plan call end to end. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <stdio.h>
#include <cmocka.h>
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"
#include "planner_int.h"
#include "map.h"
#include "support/oracle.h"
#include "support/tplanner.h"
#include "geojson.h"
#include "scenarios.h"

/* small limits for synthetic maps (the fields not named: skerry_limits_default's) */
static void small_limits(skerry_limits *lim)
{
    skerry_limits_default(lim);
    lim->max_map_vertices = 256;
    lim->max_map_rings = 16;
    lim->max_generators = 2048;
    lim->max_nodes = 8192;
    lim->max_path = 512;
    lim->max_intervals = 128;
}

/* ---- memsize / create ------------------------------------------------------- */
static void memsize_is_monotone_and_rejects_bad_limits(void **state)
{
    skerry_limits lim, big;
    size_t s0, s1;
    (void)state;
    small_limits(&lim);
    s0 = skerry_memsize(&lim);
    assert_true(s0 > sizeof(skerry_planner));
    /* every limit adds memory */
    big = lim; big.max_map_vertices *= 2; s1 = skerry_memsize(&big); assert_true(s1 > s0);
    big = lim; big.max_map_rings *= 2;    s1 = skerry_memsize(&big); assert_true(s1 > s0);
    big = lim; big.max_generators *= 2;   s1 = skerry_memsize(&big); assert_true(s1 > s0);
    big = lim; big.max_nodes *= 2;        s1 = skerry_memsize(&big); assert_true(s1 > s0);
    big = lim; big.max_path *= 2;         s1 = skerry_memsize(&big); assert_true(s1 > s0);
    big = lim; big.max_intervals *= 2;    s1 = skerry_memsize(&big); assert_true(s1 > s0);
    /* invalid limits: 0 */
    assert_int_equal(skerry_memsize(NULL), 0);
    big = lim; big.max_map_vertices = 0;  assert_int_equal(skerry_memsize(&big), 0);
    big = lim; big.max_nodes = -5;        assert_int_equal(skerry_memsize(&big), 0);
    big = lim; big.max_intervals = -1;    assert_int_equal(skerry_memsize(&big), 0);
    big = lim; big.max_path = 1 << 30;    assert_int_equal(skerry_memsize(&big), 0);
    /* steps 1-2 only is valid */
    big = lim; big.max_intervals = 0;     assert_true(skerry_memsize(&big) > 0);
    assert_true(skerry_memsize(&big) < s0);
}

static void default_limits_fit_the_bundled_maps(void **state)
{
    skerry_limits lim;
    (void)state;
    skerry_limits_default(&lim);
    /* froya_skerries raw: 21393 vertices, 3816 polygons (maps/README.md) plus the
       boundary; a 50 m grid over Stavanger north: 17.2 km x 16.7 km / 50^2 */
    assert_true(lim.max_map_vertices >= 21393 + 4);
    assert_true(lim.max_map_rings >= 3816 + 1);
    assert_true(lim.max_nodes >= (17200 / 50 + 1) * (16700 / 50 + 1));
    assert_true(skerry_memsize(&lim) > 0);
}

static void create_rejects_small_buffers_and_accepts_any_alignment(void **state)
{
    skerry_limits lim;
    skerry_planner *p = (skerry_planner *)(uintptr_t)1;
    size_t need;
    unsigned char *buf;
    int off;
    (void)state;
    small_limits(&lim);
    need = skerry_memsize(&lim);
    buf = malloc(need + 64);
    assert_non_null(buf);
    assert_int_equal(skerry_create(&lim, buf, need - 1, NULL, &p), SKERRY_E_NOMEM);
    assert_null(p);
    assert_int_equal(skerry_create(&lim, buf, 0, NULL, &p), SKERRY_E_NOMEM);
    assert_int_equal(skerry_create(&lim, NULL, need, NULL, &p), SKERRY_E_ARG);
    assert_int_equal(skerry_create(&lim, buf, need, NULL, NULL), SKERRY_E_ARG);
    assert_int_equal(skerry_create(NULL, buf, need, NULL, &p), SKERRY_E_ARG);
    for (off = 0; off < 16; off++) {
        memset(buf, 0xA5, need + 64);
        assert_int_equal(skerry_create(&lim, buf + off, need, NULL, &p), SKERRY_OK);
        assert_non_null(p);
        /* the planner and its whole pool lie inside [buf+off, buf+off+need) */
        assert_true((unsigned char *)p >= buf + off);
        assert_true((unsigned char *)p->arena.base + p->arena.cap <= buf + off + need);
        assert_int_equal((uintptr_t)p % SK_ALIGN, 0);
        /* the bytes after the buffer are untouched */
        assert_int_equal(buf[off + need], 0xA5);
    }
    free(buf);
}

static void settings_defaults_match_the_header(void **state)
{
    skerry_settings s;
    (void)state;
    memset(&s, 0x5A, sizeof s);
    skerry_settings_default(&s);
    assert_int_equal(s.roadmap, SKERRY_ROADMAP_VORONOI);
    assert_true(s.dd_m == 100.0);
    assert_true(s.clearance_m == 20.0);
    assert_int_equal(s.steps, 3);
    assert_true(s.u_nom_mps == 5.0);
    assert_true(s.t_max_s == 0.0);
    assert_int_equal(s.intervals, 0);
    assert_true(s.budget_s == 10.0);
    assert_int_equal(s.project_warmstart, 1);
    assert_int_equal(s.lbfgs, 0);
    assert_true(s.K_e == 1.0);
    assert_true(s.K_t_W == 5000.0);
    assert_true(fabs(s.sigma_r_rad - 1.5 * 3.14159265358979323846 / 180.0) < 1e-15);
    assert_int_equal(s.goal_heading_set, 0);
    assert_int_equal(s.verbose, 0);
    assert_int_equal(s.ipopt_max_iter, 300);
    assert_null(s.vessel);
    assert_null(s.roadmap_builder);
    assert_null(s.backend);
    assert_int_equal(s.initial_guess, 0);
    assert_null(s.ipopt_options);
    assert_int_equal(s.backend_options.max_iter, 0);     /* 0: the 0.1 fields apply */
    assert_int_equal(s.backend_options.print_level, 0);
    assert_int_equal(s.backend_options.lbfgs, 0);
    assert_null(s.backend_options.extra_options);
}

static const skerry_status all_status[] = {
    SKERRY_OK, SKERRY_W_BUDGET, SKERRY_W_WARMSTART_ONLY,
    SKERRY_E_ARG, SKERRY_E_NOMEM, SKERRY_E_CAPACITY, SKERRY_E_PARSE, SKERRY_E_MAP,
    SKERRY_E_NOMAP, SKERRY_E_BACKEND, SKERRY_E_INTERNAL,
    SKERRY_E_START, SKERRY_E_GOAL, SKERRY_E_NOPATH, SKERRY_E_VERIFY,
    SKERRY_E_BUDGET, SKERRY_E_CANCELLED
};
#define N_STATUS ((int)(sizeof all_status / sizeof all_status[0]))

static void every_status_has_its_own_sentence(void **state)
{
    int i, j;
    (void)state;
    for (i = 0; i < N_STATUS; i++) {
        const char *a = skerry_status_str(all_status[i]);
        assert_non_null(a);
        assert_true(strlen(a) > 5);
        assert_string_not_equal(a, "unknown status");
        for (j = 0; j < i; j++) {
            assert_true(all_status[i] != all_status[j]);
            assert_string_not_equal(a, skerry_status_str(all_status[j]));
        }
    }
    assert_string_equal(skerry_status_str((skerry_status)3), "unknown status");
    assert_string_equal(skerry_status_str((skerry_status)-9), "unknown status");
    assert_string_equal(skerry_status_str((skerry_status)-99), "unknown status");
    assert_string_equal(skerry_status_str((skerry_status)-106), "unknown status");
}

/* The result model: 0 success, > 0 usable, -1..-99 API errors, <= -100 plan outcomes
   without a trajectory; the two helpers agree with the signs. */
static void status_signs_and_helpers_tell_the_kinds_apart(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < N_STATUS; i++) {
        skerry_status st = all_status[i];
        int usable = st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY;
        int failure = st == SKERRY_E_START || st == SKERRY_E_GOAL || st == SKERRY_E_NOPATH ||
                      st == SKERRY_E_VERIFY || st == SKERRY_E_BUDGET || st == SKERRY_E_CANCELLED;
        assert_int_equal(skerry_status_usable(st), usable);
        assert_int_equal(skerry_status_plan_failure(st), failure);
        assert_int_equal(usable, (int)st >= 0);
        assert_int_equal(failure, (int)st <= -100);
        assert_int_equal(!usable && !failure, (int)st < 0 && (int)st > -100);
    }
    assert_int_equal(skerry_status_usable((skerry_status)3), 0);
    assert_int_equal(skerry_status_plan_failure((skerry_status)-106), 0);
}

static void limit_names_match_the_limits_fields(void **state)
{
    (void)state;
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_NONE), "");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_MAP_VERTICES), "max_map_vertices");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_MAP_RINGS), "max_map_rings");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_GENERATORS), "max_generators");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_NODES), "max_nodes");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_PATH), "max_path");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_INTERVALS), "max_intervals");
    assert_string_equal(skerry_limit_name(SKERRY_LIMIT_POOL), "pool (skerry_memsize)");
    assert_string_equal(skerry_limit_name((skerry_limit)99), "");
}

static void error_clear_resets_every_field(void **state)
{
    skerry_error e;
    (void)state;
    memset(&e, 0x33, sizeof e);
    skerry_error_clear(&e);
    assert_int_equal(e.status, SKERRY_OK);
    assert_int_equal(e.line, 0);
    assert_int_equal(e.feature, -1);
    assert_int_equal(e.ring, -1);
    assert_int_equal(e.vertex, -1);
    assert_int_equal(e.source[0], 0);
    assert_int_equal(e.msg[0], 0);
    skerry_error_clear(NULL);
}


/* ---- synthetic maps ------------------------------------------------------------- */
/* A 2 km square of water with a 400 m square island in the middle. */
static const char island_map[] =
    "skerry-map 1\n"
    "# 2 km square, one island\n"
    "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
    "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n";
/* The same with a ring-shaped island (annulus) around an enclosed lake. */
static const char lake_map[] =
    "skerry-map 1\n"
    "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
    "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n"
    "land 4\n1300 1300\n1900 1300\n1900 1900\n1300 1900\n"
    "hole 4\n1450 1450\n1750 1450\n1750 1750\n1450 1750\n";


#if defined(__GNUC__)
__attribute__((unused))
#endif
static skerry_pose pose(double n, double e, double psi_deg);
static skerry_pose pose(double n, double e, double psi_deg)
{
    skerry_pose q;
    memset(&q, 0, sizeof q);
    q.north_m = n; q.east_m = e; q.psi_rad = psi_deg * 3.14159265358979323846 / 180.0;
    return q;
}


/* ---- maps -------------------------------------------------------------------------- */
static void map_loads_and_reports_info(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_map_info mi;
    skerry_map_desc d;
    int i;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, lake_map);
    assert_int_equal(skerry_get_map_info(t.p, &mi), SKERRY_OK);
    assert_int_equal(mi.rings, 4);
    assert_int_equal(mi.land_polygons, 2);
    assert_int_equal(mi.holes, 1);
    assert_int_equal(mi.vertices, 16);
    assert_true(mi.bmin.north_m == 0.0 && mi.bmin.east_m == 0.0);
    assert_true(mi.bmax.north_m == 2000.0 && mi.bmax.east_m == 2000.0);
    assert_int_equal(skerry_get_map(t.p, &d), SKERRY_OK);
    assert_int_equal(d.npts, 16);
    assert_int_equal(d.nrings, 4);
    assert_int_equal(d.rings[0].kind, SKERRY_RING_BOUNDARY);
    for (i = 0; i < d.nrings; i++) assert_int_equal(d.rings[i].count, 4);
    assert_string_equal(d.source, "synthetic");
    tp_close(&t);
}

static void failed_load_leaves_no_map(void **state)
{
    static const char bad[] =
        "skerry-map 1\nboundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
        "land 4\n800 800\n1200 1200\n1200 800\n800 1200\n";  /* bow tie */
    skerry_limits lim;
    tplanner t;
    skerry_error err;
    skerry_map_info mi;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    assert_int_equal(skerry_load_map_text(t.p, bad, strlen(bad), "bad.map", &err), SKERRY_E_MAP);
    assert_int_equal(err.status, SKERRY_E_MAP);
    assert_non_null(strstr(err.msg, "bad.map"));
    assert_int_equal(skerry_get_map_info(t.p, &mi), SKERRY_E_NOMAP);
    assert_int_equal(skerry_point_is_free(t.p, (skerry_point){ 100, 100 }, 0.0), 0);
    /* a parse error, too */
    assert_int_equal(skerry_load_map_text(t.p, "skerry-map 1\nboundary 3\n0 0\n", 26, "cut.map", &err),
                     SKERRY_E_PARSE);
    assert_true(err.line > 0);
    assert_int_equal(skerry_get_map_info(t.p, &mi), SKERRY_E_NOMAP);
    /* and it loads again */
    assert_int_equal(skerry_load_map_text(t.p, island_map, strlen(island_map), "ok", &err), SKERRY_OK);
    assert_int_equal(skerry_get_map_info(t.p, &mi), SKERRY_OK);
    tp_close(&t);
}

static void too_big_map_names_the_limit(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_error err;
    skerry_map_info mi;
    (void)state;
    small_limits(&lim);
    lim.max_map_vertices = 12;          /* lake_map has 16 */
    tp_open_map(&t, &lim, NULL);
    assert_int_equal(skerry_load_map_text(t.p, lake_map, strlen(lake_map), "lake", &err),
                     SKERRY_E_CAPACITY);
    assert_non_null(strstr(err.msg, "max_map_vertices"));
    assert_int_equal(skerry_get_map_info(t.p, &mi), SKERRY_E_NOMAP);
    tp_close(&t);
    small_limits(&lim);
    lim.max_map_rings = 3;              /* lake_map has 4 */
    tp_open_map(&t, &lim, NULL);
    assert_int_equal(skerry_load_map_text(t.p, lake_map, strlen(lake_map), "lake", &err),
                     SKERRY_E_CAPACITY);
    assert_non_null(strstr(err.msg, "max_map_rings"));
    tp_close(&t);
}

static void set_map_from_memory_and_point_queries_match_brute_force(void **state)
{
    static const skerry_point pts[] = {
        { 0, 0 }, { 2000, 0 }, { 2000, 2000 }, { 0, 2000 },
        { 800, 800 }, { 1200, 800 }, { 1200, 1200 }, { 800, 1200 },
    };
    static const skerry_ring rings[] = {
        { SKERRY_RING_BOUNDARY, 0, 4, 0, -1 }, { SKERRY_RING_LAND, 4, 4, 0, -1 },
    };
    skerry_map_desc d;
    skerry_limits lim;
    tplanner t;
    skerry_error err;
    unsigned seed = 12345u;
    int i, agree = 0;
    (void)state;
    memset(&d, 0, sizeof d);
    d.pts = pts; d.npts = 8; d.rings = rings; d.nrings = 2; d.source = "mem";
    small_limits(&lim);
    tp_open_map(&t, &lim, NULL);
    assert_int_equal(skerry_set_map(t.p, &d, &err), SKERRY_OK);
    for (i = 0; i < 2000; i++) {
        skerry_point q;
        double c = 25.0, dn, de, dist, dx, dy;
        int in_water, expect;
        seed = seed * 1103515245u + 12345u; q.north_m = -100.0 + (double)(seed >> 8) / 16777216.0 * 2200.0;
        seed = seed * 1103515245u + 12345u; q.east_m = -100.0 + (double)(seed >> 8) / 16777216.0 * 2200.0;
        /* oracle: distance to the boundary square and to the island square */
        in_water = q.north_m > 0 && q.north_m < 2000 && q.east_m > 0 && q.east_m < 2000 &&
                   !(q.north_m > 800 && q.north_m < 1200 && q.east_m > 800 && q.east_m < 1200);
        dn = q.north_m < 1000 ? q.north_m : 2000 - q.north_m;
        de = q.east_m < 1000 ? q.east_m : 2000 - q.east_m;
        dist = dn < de ? dn : de;
        dx = q.north_m < 800 ? 800 - q.north_m : (q.north_m > 1200 ? q.north_m - 1200 : 0);
        dy = q.east_m < 800 ? 800 - q.east_m : (q.east_m > 1200 ? q.east_m - 1200 : 0);
        if (dx == 0 && dy == 0) {   /* inside the island: distance to its edges */
            double m = q.north_m - 800;
            if (1200 - q.north_m < m) m = 1200 - q.north_m;
            if (q.east_m - 800 < m) m = q.east_m - 800;
            if (1200 - q.east_m < m) m = 1200 - q.east_m;
            if (m < dist) dist = m;
        } else if (sqrt(dx * dx + dy * dy) < dist) dist = sqrt(dx * dx + dy * dy);
        if (fabs(dist - c) < 1e-6) continue;
        expect = in_water && dist >= c;
        assert_int_equal(skerry_point_is_free(t.p, q, c), expect);
        agree++;
    }
    assert_true(agree > 1900);
    /* segments: across the island no, along the west side yes */
    assert_int_equal(skerry_segment_is_free(t.p, (skerry_point){ 500, 1000 }, (skerry_point){ 1500, 1000 }, 10.0), 0);
    assert_int_equal(skerry_segment_is_free(t.p, (skerry_point){ 500, 700 }, (skerry_point){ 1500, 700 }, 99.0), 1);
    assert_int_equal(skerry_segment_is_free(t.p, (skerry_point){ 500, 700 }, (skerry_point){ 1500, 700 }, 101.0), 0);
    tp_close(&t);
}

/* ---- plan: input errors ------------------------------------------------------------ */
static double hull_r(void) { return 0.5 * sqrt(8.45 * 8.45 + 2.71 * 2.71); }

/* Strait nodes through the public API: a 55 m strait through a wall of land (the
   generators on its two sides about 99 m apart, so no Voronoi vertex survives in it
   at the default clearance: 20 m for the hull, 24.4 m for the reference point). With
   the defaults the refined route goes through it, within 1 % of the exact shortest
   route with that clearance. The seed's step 1 (A*, no bridges) walks through the
   strait on the roadmap with strait nodes and round the wall without them (there the
   refinement's side flips still find the strait on this simple map); values other
   than 0 and 1 are refused. */
static const char strait_map[] =
    "skerry-map 1\n"
    "boundary 4\n0 0\n3000 0\n3000 3000\n0 3000\n"
    "land 4\n1000 200\n1800 200\n1800 1480\n1000 1480\n"
    "land 4\n1030 1535\n1790 1535\n1790 2800\n1030 2800\n";

static void strait_nodes_through_the_planner(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_vessel_params vp;
    skerry_pose a = pose(500, 1100, 0), g = pose(2500, 1900, 0);
    sk_oracle *o;
    double exact, r_hull;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, strait_map);
    skerry_vessel_telemetron(&vp);
    r_hull = 0.5 * sqrt(vp.length_m * vp.length_m + vp.beam_m * vp.beam_m);
    skerry_settings_default(&s);
    assert_int_equal(s.roadmap_straits, 1);
    s.steps = 2;
    o = sk_oracle_new(&t.p->map, s.clearance_m + r_hull);
    assert_non_null(o);
    exact = sk_oracle_shortest(o, sk_v2(a.north_m, a.east_m), sk_v2(g.north_m, g.east_m),
                               NULL, NULL);
    sk_oracle_free(o);
    assert_true(exact > 0.0 && exact < 2400.0);      /* through the strait */
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_true(info.roadmap_strait_nodes > 0);
    print_message("strait: exact %.1f m, refined %.1f m with %d strait nodes\n", exact,
                  info.refined_length_m, info.roadmap_strait_nodes);
    assert_true(info.refined_length_m >= exact * (1.0 - 1e-9) &&
                info.refined_length_m < 1.01 * exact);
    s.search = SKERRY_SEARCH_ASTAR;
    s.roadmap_bridges = 0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    print_message("strait: A* walk %.1f m with strait nodes\n", info.roadmap_length_m);
    assert_true(info.roadmap_strait_nodes > 0 && info.roadmap_length_m < 1.3 * exact);
    s.roadmap_straits = 0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    print_message("strait: A* walk %.1f m without\n", info.roadmap_length_m);
    assert_true(info.roadmap_strait_nodes == 0 && info.roadmap_length_m > 1.5 * exact);
    s.roadmap_straits = 2;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    tp_close(&t);
}

static void plan_rejects_bad_input_with_the_right_status(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0), q;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    s.steps = 2;
    q = a; q.north_m = NAN;
    assert_int_equal(skerry_plan(t.p, &q, &g, &s, &res, &info), SKERRY_E_ARG);
    assert_int_equal(info.status, SKERRY_E_ARG);
    assert_string_equal(info.status_text, skerry_status_str(SKERRY_E_ARG));
    q = g; q.east_m = INFINITY;
    assert_int_equal(skerry_plan(t.p, &a, &q, &s, &res, &info), SKERRY_E_ARG);
    q = a; q.u_mps = NAN;
    assert_int_equal(skerry_plan(t.p, &q, &g, &s, &res, &info), SKERRY_E_ARG);
    assert_int_equal(skerry_plan(NULL, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    assert_int_equal(info.status, SKERRY_E_ARG);
    assert_int_equal(skerry_plan(t.p, NULL, &g, &s, &res, &info), SKERRY_E_ARG);
    /* start on the island, goal outside the boundary, goal within the clearance */
    q = pose(1000, 1000, 0);
    assert_int_equal(skerry_plan(t.p, &q, &g, &s, &res, &info), SKERRY_E_START);
    assert_int_equal(res.n_roadmap_path, 0);
    q = pose(2500, 1000, 0);
    assert_int_equal(skerry_plan(t.p, &a, &q, &s, &res, &info), SKERRY_E_GOAL);
    q = pose(1210, 1000, 0);         /* 10 m north of the island */
    assert_int_equal(skerry_plan(t.p, &a, &q, &s, &res, &info), SKERRY_E_GOAL);
    q = pose(1200 + s.clearance_m + 0.5 * hull_r(), 1000, 0);  /* hull would be within */
    assert_int_equal(skerry_plan(t.p, &a, &q, &s, &res, &info), SKERRY_E_GOAL);
    q = pose(1200 + s.clearance_m + hull_r() + 0.5, 1000, 0);  /* just clear */
    assert_int_equal(skerry_plan(t.p, &a, &q, &s, &res, &info), SKERRY_OK);
    q = pose(10, 1000, 0);           /* too close to the boundary */
    assert_int_equal(skerry_plan(t.p, &q, &g, &s, &res, &info), SKERRY_E_START);
    /* settings out of range */
    s.dd_m = -1;            assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.dd_m = NAN;           assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.dd_m = 100;  s.steps = 4;  assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.steps = 0;            assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.steps = 2; s.clearance_m = -1;  assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.clearance_m = 20; s.u_nom_mps = 0;  assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.u_nom_mps = 5; s.sigma_r_rad = 0;   assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.sigma_r_rad = 0.02; s.roadmap = (skerry_roadmap_kind)7;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.roadmap = SKERRY_ROADMAP_VORONOI;
    /* more intervals than the limit: a capacity error naming it */
    s.intervals = lim.max_intervals + 1;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_CAPACITY);
    assert_string_equal(info.capacity_limit, "max_intervals");
    assert_int_equal(info.limit, SKERRY_LIMIT_INTERVALS);
    s.intervals = 0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.capacity_limit[0], 0);
    assert_int_equal(info.limit, SKERRY_LIMIT_NONE);
    tp_close(&t);
}

static void unreachable_goal_gives_nopath(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 0), g = pose(1600, 1600, 0);  /* in the enclosed lake */
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, lake_map);
    skerry_settings_default(&s);
    s.steps = 2;
    assert_int_equal(skerry_point_is_free(t.p, (skerry_point){ 1600, 1600 }, 100.0), 1);
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_NOPATH);
    assert_int_equal(info.status, SKERRY_E_NOPATH);
    assert_true(info.roadmap_nodes > 0);
    s.roadmap = SKERRY_ROADMAP_GRID;
    s.dd_m = 50;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_NOPATH);
    tp_close(&t);
}

/* ---- plan: steps 1 and 2 against the exact shortest path ------------------------------ */
static void check_clear_path(tplanner *t, const skerry_point *pp, int n, double c,
                             skerry_point a, skerry_point g)
{
    sk_vec2 *v = malloc(sizeof *v * (size_t)n);
    int i;
    assert_non_null(v);
    assert_true(n >= 2);
    assert_true(pp[0].north_m == a.north_m && pp[0].east_m == a.east_m);
    assert_true(pp[n - 1].north_m == g.north_m && pp[n - 1].east_m == g.east_m);
    for (i = 0; i < n; i++) {
        v[i].x = pp[i].north_m; v[i].y = pp[i].east_m;
        assert_int_equal(sk_oracle_in_water(&t->p->map, v[i]), 1);
    }
    assert_true(sk_oracle_polyline_clearance(&t->p->map, v, n) >= c - 1e-6);
    free(v);
}

static double plen(const skerry_point *pp, int n)
{
    double L = 0;
    int i;
    for (i = 1; i < n; i++) L += hypot(pp[i].north_m - pp[i - 1].north_m, pp[i].east_m - pp[i - 1].east_m);
    return L;
}

static void steps_1_and_2_find_the_shortest_route(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 0), g = pose(1800, 1800, 0);
    skerry_point pa = { 200, 200 }, pg = { 1800, 1800 };
    sk_oracle *o;
    double c, opt;
    const skerry_point *nodes;
    const int *edges;
    int nn, ne, i, kind;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    c = s.clearance_m + hull_r();
    o = sk_oracle_new(&t.p->map, c);
    assert_non_null(o);
    opt = sk_oracle_shortest(o, sk_v2(200, 200), sk_v2(1800, 1800), NULL, NULL);
    assert_true(opt > 2262.7);   /* more than the straight line */
    for (kind = 0; kind < 2; kind++) {
        s.roadmap = kind ? SKERRY_ROADMAP_GRID : SKERRY_ROADMAP_VORONOI;
        s.dd_m = kind ? 25 : 100;
        s.steps = 1;
        assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
        assert_int_equal(info.roadmap_kind, s.roadmap);
        check_clear_path(&t, res.roadmap_path, res.n_roadmap_path, c, pa, pg);
        assert_true(fabs(plen(res.roadmap_path, res.n_roadmap_path) - info.roadmap_length_m) < 1e-6);
        assert_true(info.roadmap_length_m >= opt - 1e-6);
        assert_int_equal(res.n_refined_path, 0);
        assert_int_equal(res.n_trajectory, 0);
        assert_int_equal(skerry_get_roadmap(t.p, &nodes, &nn, &edges, &ne), SKERRY_OK);
        assert_int_equal(nn, info.roadmap_nodes);
        assert_int_equal(ne, info.roadmap_edges);
        for (i = 0; i < 2 * ne; i++) assert_true(edges[i] >= 0 && edges[i] < nn);
        s.steps = 2;
        assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
        check_clear_path(&t, res.refined_path, res.n_refined_path, c, pa, pg);
        assert_true(fabs(plen(res.refined_path, res.n_refined_path) - info.refined_length_m) < 1e-6);
        assert_true(info.refined_length_m >= opt - 1e-6);
        assert_true(info.refined_length_m <= opt * 1.005);
        assert_true(info.refined_length_m <= info.roadmap_length_m + 1e-9);
        /* warm start: t_max = L/u_nom with L the arc path (<= the polyline), about
           5 s per interval, from the start to the goal */
        assert_true(info.t_max_s * s.u_nom_mps <= info.refined_length_m + 1e-6);
        assert_true(info.t_max_s * s.u_nom_mps >= 0.97 * info.refined_length_m);
        assert_true(abs(info.intervals - (int)floor(info.t_max_s / 5.0 + 0.5)) <= 1);
        assert_int_equal(res.n_warmstart, info.intervals + 1);
        assert_true(res.warmstart[0].t_s == 0.0);
        assert_true(fabs(res.warmstart[res.n_warmstart - 1].t_s - info.t_max_s) < 1e-9);
        assert_true(hypot(res.warmstart[0].north_m - 200, res.warmstart[0].east_m - 200) < 1e-6);
        assert_true(hypot(res.warmstart[res.n_warmstart - 1].north_m - 1800,
                          res.warmstart[res.n_warmstart - 1].east_m - 1800) < 1e-6);
        for (i = 1; i < res.n_warmstart; i++) assert_true(res.warmstart[i].t_s > res.warmstart[i - 1].t_s);
        assert_true(info.warmstart_cost > 0.0);
        assert_true(info.memory_bytes > sizeof(skerry_planner));
        assert_true(info.memory_bytes <= skerry_memsize(&lim));
    }
    sk_oracle_free(o);
    tp_close(&t);
}

/* ---- plug-in roadmap builder ------------------------------------------------------------ */
typedef struct lattice_ctx { double step; int corrupt; } lattice_ctx;

/* A lattice of free points every `step` metres, 8-connected where the segment is
   free; start and goal joined to every free lattice point they see within 2 steps. */
static skerry_status lattice_build(void *ctx, const skerry_planner *p, skerry_point start,
                                   skerry_point goal, double clearance_m,
                                   skerry_roadmap_out *out, int max_nodes, int max_edges)
{
    lattice_ctx *lc = (lattice_ctx *)ctx;
    skerry_map_info mi;
    int nx, ny, i, j, di, dj, *id;
    skerry_get_map_info(p, &mi);
    nx = (int)((mi.bmax.north_m - mi.bmin.north_m) / lc->step) + 1;
    ny = (int)((mi.bmax.east_m - mi.bmin.east_m) / lc->step) + 1;
    id = malloc(sizeof *id * (size_t)nx * (size_t)ny);
    if (!id) return SKERRY_E_NOMEM;
    out->nn = 0; out->ne = 0;
    for (i = 0; i < nx; i++)
        for (j = 0; j < ny; j++) {
            skerry_point q = { mi.bmin.north_m + i * lc->step, mi.bmin.east_m + j * lc->step };
            id[i * ny + j] = -1;
            if (skerry_point_is_free(p, q, clearance_m)) {
                if (out->nn >= max_nodes) { free(id); return SKERRY_E_CAPACITY; }
                id[i * ny + j] = out->nn;
                out->node[out->nn++] = q;
            }
        }
    for (i = 0; i < nx; i++)
        for (j = 0; j < ny; j++) {
            int u = id[i * ny + j];
            if (u < 0) continue;
            for (di = 0; di <= 1; di++)
                for (dj = -1; dj <= 1; dj++) {
                    int v;
                    if ((di == 0 && dj <= 0) || i + di >= nx || j + dj < 0 || j + dj >= ny) continue;
                    v = id[(i + di) * ny + j + dj];
                    if (v < 0 || !skerry_segment_is_free(p, out->node[u], out->node[v], clearance_m)) continue;
                    if (out->ne >= max_edges) { free(id); return SKERRY_E_CAPACITY; }
                    out->edge[2 * out->ne] = u; out->edge[2 * out->ne + 1] = v; out->ne++;
                }
        }
    free(id);
    if (out->nn + 2 > max_nodes) return SKERRY_E_CAPACITY;
    out->start_node = out->nn; out->node[out->nn++] = start;
    out->goal_node = out->nn; out->node[out->nn++] = goal;
    for (j = 0; j < 2; j++) {
        int e = j ? out->goal_node : out->start_node;
        for (i = 0; i < out->nn - 2; i++) {
            if (hypot(out->node[i].north_m - out->node[e].north_m,
                      out->node[i].east_m - out->node[e].east_m) > 2.0 * lc->step) continue;
            if (!skerry_segment_is_free(p, out->node[e], out->node[i], clearance_m)) continue;
            if (out->ne >= max_edges) return SKERRY_E_CAPACITY;
            out->edge[2 * out->ne] = e; out->edge[2 * out->ne + 1] = i; out->ne++;
        }
    }
    if (lc->corrupt) out->edge[0] = out->nn + 5;
    return SKERRY_OK;
}

static void plugin_roadmap_builder_is_used(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 0), g = pose(1800, 1800, 0);
    skerry_point pa = { 200, 200 }, pg = { 1800, 1800 };
    lattice_ctx lc = { 50.0, 0 };
    struct skerry_roadmap_builder b;
    sk_oracle *o;
    double c, opt;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    b.build = lattice_build; b.ctx = &lc;
    s.roadmap_builder = &b;
    s.steps = 2;
    c = s.clearance_m + hull_r();
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.roadmap_kind, 2);
    assert_int_equal(info.roadmap_kind, SKERRY_ROADMAP_PLUGIN);
    /* lattice: 41 x 41 points minus the ones near land */
    assert_true(info.roadmap_nodes > 1000 && info.roadmap_nodes < 41 * 41 + 2);
    check_clear_path(&t, res.roadmap_path, res.n_roadmap_path, c, pa, pg);
    check_clear_path(&t, res.refined_path, res.n_refined_path, c, pa, pg);
    o = sk_oracle_new(&t.p->map, c);
    assert_non_null(o);
    opt = sk_oracle_shortest(o, sk_v2(200, 200), sk_v2(1800, 1800), NULL, NULL);
    assert_true(info.refined_length_m >= opt - 1e-6 && info.refined_length_m <= 1.005 * opt);
    sk_oracle_free(o);
    /* a builder that writes an edge to a node that does not exist */
    lc.corrupt = 1;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    /* a builder that needs more nodes than the limit */
    lc.corrupt = 0; lc.step = 10.0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_CAPACITY);
    assert_string_equal(info.capacity_limit, "max_nodes");
    assert_int_equal(info.limit, SKERRY_LIMIT_NODES);
    tp_close(&t);
}

/* ---- independence and faults ----------------------------------------------------------- */
static int same_result(const skerry_result *x, const skerry_result *y)
{
    if (x->n_roadmap_path != y->n_roadmap_path || x->n_refined_path != y->n_refined_path ||
        x->n_warmstart != y->n_warmstart || x->n_trajectory != y->n_trajectory) return 0;
    if (memcmp(x->roadmap_path, y->roadmap_path, sizeof *x->roadmap_path * (size_t)x->n_roadmap_path)) return 0;
    if (memcmp(x->refined_path, y->refined_path, sizeof *x->refined_path * (size_t)x->n_refined_path)) return 0;
    if (memcmp(x->warmstart, y->warmstart, sizeof *x->warmstart * (size_t)x->n_warmstart)) return 0;
    if (x->n_trajectory && memcmp(x->trajectory, y->trajectory, sizeof *x->trajectory * (size_t)x->n_trajectory)) return 0;
    return 1;
}

static skerry_result copy_result(const skerry_result *r)
{
    skerry_result c = *r;
    skerry_point *a = malloc(sizeof *a * (size_t)(r->n_roadmap_path + 1));
    skerry_point *b = malloc(sizeof *b * (size_t)(r->n_refined_path + 1));
    skerry_sample *w = malloc(sizeof *w * (size_t)(r->n_warmstart + 1));
    skerry_sample *t = malloc(sizeof *t * (size_t)(r->n_trajectory + 1));
    assert_true(a && b && w && t);
    memcpy(a, r->roadmap_path, sizeof *a * (size_t)r->n_roadmap_path);
    memcpy(b, r->refined_path, sizeof *b * (size_t)r->n_refined_path);
    memcpy(w, r->warmstart, sizeof *w * (size_t)r->n_warmstart);
    if (r->n_trajectory) memcpy(t, r->trajectory, sizeof *t * (size_t)r->n_trajectory);
    c.roadmap_path = a; c.refined_path = b; c.warmstart = w; c.trajectory = t;
    return c;
}

static void free_result(skerry_result *r)
{
    free((void *)r->roadmap_path); free((void *)r->refined_path);
    free((void *)r->warmstart); free((void *)r->trajectory);
}

static void two_planners_do_not_interfere(int steps)
{
    skerry_limits lim;
    tplanner t1, t2;
    skerry_settings s;
    skerry_result r1, r2, alone1, alone2;
    skerry_info i1, i2;
    skerry_pose a1 = pose(200, 200, 30), g1 = pose(1800, 1800, 0);
    skerry_pose a2 = pose(1800, 200, 300), g2 = pose(200, 1800, 0);
    int round;
    small_limits(&lim);
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    s.steps = steps;
    /* alone */
    tp_open_map(&t1, &lim, island_map);
    assert_true(skerry_plan(t1.p, &a1, &g1, &s, &r1, &i1) == SKERRY_OK);
    alone1 = copy_result(&r1);
    tp_close(&t1);
    tp_open_map(&t2, &lim, lake_map);
    assert_true(skerry_plan(t2.p, &a2, &g2, &s, &r2, &i2) == SKERRY_OK);
    alone2 = copy_result(&r2);
    tp_close(&t2);
    /* interleaved, twice */
    tp_open_map(&t1, &lim, island_map);
    tp_open_map(&t2, &lim, lake_map);
    for (round = 0; round < 2; round++) {
        assert_true(skerry_plan(t1.p, &a1, &g1, &s, &r1, &i1) == SKERRY_OK);
        assert_true(skerry_plan(t2.p, &a2, &g2, &s, &r2, &i2) == SKERRY_OK);
        assert_true(same_result(&r1, &alone1));
        assert_true(same_result(&r2, &alone2));
    }
    assert_false(same_result(&r1, &r2));
    tp_close(&t1);
    tp_close(&t2);
    free_result(&alone1);
    free_result(&alone2);
}

static void two_planners_do_not_interfere_steps2(void **state)
{
    (void)state;
    two_planners_do_not_interfere(2);
}

/* Fails the k-th pool allocation of the plan call for k = 1, 2, ... until the call
   succeeds: every failure must be SKERRY_E_NOMEM, never a crash or another status. */
static void oom_loop(int steps, const char *map, int stride)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 30), g = pose(1800, 1800, 0);
    skerry_status st;
    long k, nomem = 0;
    small_limits(&lim);
    tp_open_map(&t, &lim, map);
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    s.steps = steps;
    for (k = 1; k < 1000000; k += stride) {
        t.p->arena.fail_at = k;
        st = skerry_plan(t.p, &a, &g, &s, &res, &info);
        if (st == SKERRY_OK) break;
        if (st != SKERRY_E_NOMEM) print_error("allocation %ld: status %d\n", k, (int)st);
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_int_equal(info.status, SKERRY_E_NOMEM);
        assert_int_equal(res.n_trajectory, 0);
        nomem++;
    }
    assert_int_equal(st, SKERRY_OK);
    assert_true(nomem > 5);
    t.p->arena.fail_at = 0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    tp_close(&t);
}

static void oom_loop_steps2(void **state)
{
    (void)state;
    oom_loop(2, island_map, 1);
}

/* ---- step 3 ------------------------------------------------------------------------------ */

/* Checks a step-3 trajectory against the independent model and brute-force clearance:
   simulating its inputs from the start reaches the goal, every sample keeps the
   clearance (disc bound of the hull), the energy matches the trapezoid of |Xu|+|Nr|. */
static void check_trajectory(tplanner *t, const skerry_result *res, const skerry_info *info,
                             const skerry_pose *a, const skerry_pose *g, double clearance)
{
    const skerry_sample *tr = res->trajectory;
    int n = res->n_trajectory, i, j;
    double x[6], E = 0, worst = 1e300;
    assert_true(n > 10);
    assert_true(tr[0].t_s == 0.0);
    assert_true(fabs(tr[n - 1].t_s - info->t_max_s) < 1e-9);
    assert_true(fabs(tr[0].north_m - a->north_m) < 1e-9 && fabs(tr[0].east_m - a->east_m) < 1e-9);
    assert_true(hypot(tr[n - 1].north_m - g->north_m, tr[n - 1].east_m - g->east_m) < 0.1);
    x[0] = a->north_m; x[1] = a->east_m; x[2] = a->psi_rad;   /* the requested start */
    x[3] = a->u_mps; x[4] = a->v_mps; x[5] = a->r_radps;
    for (i = 0; i + 1 < n; i++) {
        double h = tr[i + 1].t_s - tr[i].t_s, XN[2];
        double p0 = fabs(tr[i].X_N * tr[i].u_mps) + fabs(tr[i].N_Nm * tr[i].r_radps);
        double p1 = fabs(tr[i].X_N * tr[i + 1].u_mps) + fabs(tr[i].N_Nm * tr[i + 1].r_radps);
        sk_vec2 q = sk_v2(tr[i].north_m, tr[i].east_m);
        double d = sk_oracle_point_clearance(&t->p->map, q) - hull_r();
        assert_true(h > 0.0);
        assert_int_equal(sk_oracle_in_water(&t->p->map, q), 1);
        if (d < worst) worst = d;
        E += 0.5 * h * (p0 + p1);
        XN[0] = tr[i].X_N; XN[1] = tr[i].N_Nm;
        assert_true(XN[0] >= -6550 - 1e-6 && XN[0] <= 13100 + 1e-6);
        assert_true(fabs(XN[1]) <= 2580 + 1e-6);
        for (j = 0; j < 20; j++) sk_test_tele_rk4(x, XN, h / 20);
    }
    /* the independent simulation ends at the goal, at rest */
    assert_true(hypot(x[0] - g->north_m, x[1] - g->east_m) < 2.0);
    assert_true(fabs(x[3]) < 0.05 && fabs(x[4]) < 0.05);
    assert_true(worst >= clearance - 0.5);
    assert_true(info->min_clearance_m >= clearance - 0.5);
    /* energy: trapezoid on the substep samples vs the planner's number */
    assert_true(fabs(E - info->energy_J) <= 0.02 * info->energy_J);
}

static void full_plan_on_a_synthetic_map_is_verified(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    assert_true(info.iterations > 0);
    assert_int_equal(info.solver_status, 0);
    assert_true(info.energy_J > 1e6 && info.energy_J < 1e8);
    assert_true(info.max_defect < 1e-6);
    assert_true(info.goal_error_m < 1.0);
    assert_true(info.ocp_ms >= 0 && info.total_ms >= info.ocp_ms);
    check_trajectory(&t, &res, &info, &a, &g, s.clearance_m);
    /* the optimised trajectory costs no more than the warm start it came from */
    assert_true(info.objective <= info.warmstart_cost * 1.02);
    /* a fixed final time and interval count are obeyed */
    s.t_max_s = 600; s.intervals = 100;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_true(info.t_max_s == 600 && info.intervals == 100);
    check_trajectory(&t, &res, &info, &a, &g, s.clearance_m);
    tp_close(&t);
}

/* settings.ipopt_options reach Ipopt after skerry's own options, and Ipopt's answer
   counts: an iteration cap of 2 is obeyed, an unknown option fails the back end. */
typedef struct opt_capture { char lines[512]; } opt_capture;
static skerry_status capture_solve(void *ctx, skerry_nlp_problem *prob,
                                   const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    opt_capture *oc = (opt_capture *)ctx;
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    snprintf(oc->lines, sizeof oc->lines, "%s", opt->extra_options ? opt->extra_options : "(null)");
    return ip->solve(ip->ctx, prob, opt, res);
}

/* settings.backend_options reach the back end; each field left 0 takes its 0.1
   field (ipopt_max_iter, verbose, lbfgs, ipopt_options), a non-zero one wins. */
typedef struct bo_capture { skerry_nlp_options opt; int calls; } bo_capture;
static skerry_status bo_capture_solve(void *ctx, skerry_nlp_problem *prob,
                                      const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    bo_capture *bc = (bo_capture *)ctx;
    (void)prob; (void)res;
    bc->opt = *opt;
    bc->calls++;
    return SKERRY_E_BACKEND;   /* no solve: only the options matter here */
}

static void backend_options_struct_and_old_fields(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    struct skerry_nlp_backend be;
    bo_capture bc;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    memset(&bc, 0, sizeof bc);
    be.solve = bo_capture_solve;
    be.ctx = &bc;
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    s.backend = &be;
    s.ipopt_max_iter = 17; s.verbose = 3; s.lbfgs = 1; s.ipopt_options = "tol 1e-7\n";
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_BACKEND);
    assert_int_equal(bc.calls, 1);
    assert_int_equal(bc.opt.max_iter, 17);
    assert_int_equal(bc.opt.print_level, 3);
    assert_int_equal(bc.opt.lbfgs, 1);
    assert_non_null(strstr(bc.opt.extra_options, "tol 1e-7"));
    s.ipopt_max_iter = 300; s.verbose = 0; s.lbfgs = 0; s.ipopt_options = "tol 1e-7\n";
    s.backend_options.max_iter = 9;
    s.backend_options.print_level = 5;
    s.backend_options.lbfgs = 1;
    s.backend_options.extra_options = "mu_init 0.2\n";
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_BACKEND);
    assert_int_equal(bc.calls, 2);
    assert_int_equal(bc.opt.max_iter, 9);
    assert_int_equal(bc.opt.print_level, 5);
    assert_int_equal(bc.opt.lbfgs, 1);
    assert_non_null(strstr(bc.opt.extra_options, "mu_init 0.2"));
    assert_null(strstr(bc.opt.extra_options, "tol 1e-7"));
    /* out of range: rejected before any work */
    s.backend_options.max_iter = -1;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    s.backend_options.max_iter = 0;
    s.backend_options.lbfgs = 2;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    assert_int_equal(bc.calls, 2);
    tp_close(&t);
}

static void ipopt_options_setting_reaches_ipopt(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    opt_capture oc;
    struct skerry_nlp_backend be;
    char err[300];
    size_t n;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    s.ipopt_options = "max_iter 2\n";
    (void)skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_int_equal(info.iterations, 2);
    assert_int_equal(info.solver_status, -1);   /* Ipopt: maximum number of iterations */
    s.ipopt_options = "no_such_option 1\n";
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_BACKEND);
    /* the caller's lines come last (Ipopt: a later value replaces an earlier one) */
    memset(&oc, 0, sizeof oc);
    be.solve = capture_solve;
    be.ctx = &oc;
    s.backend = &be;
    s.ipopt_options = "mu_init 0.1\n";
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    n = strlen(oc.lines);
    assert_true(n >= 12 && strcmp(oc.lines + n - 12, "mu_init 0.1\n") == 0);
    s.ipopt_options = NULL;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_null(strstr(oc.lines, "mu_init 0.1"));
    tp_close(&t);
    /* the check without a solve */
    assert_int_equal(skerry_ipopt_check_options("# comment\nmu_init 1e-3\nmumps_mem_percent 100\n"
                                                "mu_strategy monotone\n", err, sizeof err), 0);
    assert_int_equal(skerry_ipopt_check_options(NULL, err, sizeof err), 0);
    assert_int_equal(skerry_ipopt_check_options("mu_init 1e-3\nmu_init -1\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "'mu_init -1'"));
    assert_int_equal(skerry_ipopt_check_options("mu_init\n", err, sizeof err), -1);
    assert_int_equal(skerry_ipopt_check_options("no_such_option 2\n", NULL, 0), -1);
}

/* fake back ends for the fallback rules */
typedef struct fake_be { int mode; } fake_be;
enum { FAKE_SETUP_FAIL, FAKE_SOLVER_FAIL, FAKE_OK_UNTOUCHED, FAKE_BUDGET_GOOD, FAKE_BUDGET_BAD };

static skerry_status fake_solve(void *ctx, skerry_nlp_problem *prob, const skerry_nlp_options *opt,
                                skerry_nlp_result *res)
{
    fake_be *f = (fake_be *)ctx;
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    skerry_status st;
    int k;
    memset(res, 0, sizeof *res);
    res->text = "fake";
    switch (f->mode) {
    case FAKE_SETUP_FAIL:
        res->status = SKERRY_E_BACKEND;
        return SKERRY_E_BACKEND;
    case FAKE_SOLVER_FAIL:
        res->status = SKERRY_E_BACKEND; res->raw_status = -2; res->iterations = 7;
        return SKERRY_E_BACKEND;
    case FAKE_OK_UNTOUCHED:     /* claims success without solving: w0 is the guess */
        res->status = SKERRY_OK; res->iterations = 1;
        return SKERRY_OK;
    default:
        st = ip->solve(ip->ctx, prob, opt, res);
        if (st != SKERRY_OK) return st;
        if (f->mode == FAKE_BUDGET_BAD)     /* move the middle nodes onto the island */
            for (k = prob->n / 16; k < prob->n / 8; k++)
                if (k % 8 == 0) { prob->w0[k] = 1000.0; prob->w0[k + 1] = 1000.0; }
        res->status = SKERRY_W_BUDGET; res->raw_status = -1;
        return SKERRY_W_BUDGET;
    }
}

/* 1 if the warm start's first sample is the requested start state (within the
   verification's node-gap bounds: 0.5 m, 0.01 rad modulo 2 pi, 0.05 m/s, 0.005 rad/s) */
static int warmstart_starts_at(const skerry_result *r, const skerry_pose *a)
{
    const skerry_sample *q = r->warmstart;
    double d = q->psi_rad - a->psi_rad;
    d -= 6.283185307179586 * floor(d / 6.283185307179586 + 0.5);
    return hypot(q->north_m - a->north_m, q->east_m - a->east_m) <= 0.5 && fabs(d) <= 0.01 &&
           fabs(q->u_mps - a->u_mps) <= 0.05 && fabs(q->v_mps - a->v_mps) <= 0.05 &&
           fabs(q->r_radps - a->r_radps) <= 0.005;
}

/* The warm-start fallback keeps its word: it is returned (W_WARMSTART_ONLY) only when
   it starts at the requested start state; otherwise no trajectory, E_VERIFY, and the
   reason. */
static void expect_warmstart_fallback(skerry_status st, const skerry_result *r,
                                      const skerry_info *in, const skerry_pose *a)
{
    if (warmstart_starts_at(r, a)) {
        assert_int_equal(st, SKERRY_W_WARMSTART_ONLY);
        assert_true(r->n_trajectory > 0);
    } else {
        assert_int_equal(st, SKERRY_E_VERIFY);
        assert_int_equal(r->n_trajectory, 0);
        assert_non_null(strstr(in->fallback_text, "start state"));
    }
}

static void fallback_rules_follow_the_verification(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    fake_be fb;
    struct skerry_nlp_backend be;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    be.solve = fake_solve; be.ctx = &fb;
    s.backend = &be;
    fb.mode = FAKE_SETUP_FAIL;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_BACKEND);
    assert_int_equal(res.n_trajectory, 0);
    assert_true(res.n_warmstart > 0);   /* steps 1-2 results stay for inspection */
    /* solver failure: the warm start, which keeps the clearance, flagged as such */
    fb.mode = FAKE_SOLVER_FAIL;
    expect_warmstart_fallback(skerry_plan(t.p, &a, &g, &s, &res, &info), &res, &info, &a);
    assert_int_equal(info.verified, 0);
    assert_true(res.n_trajectory == 0 || res.n_trajectory > res.n_warmstart);
    if (res.n_trajectory > 0) assert_true(info.min_clearance_m >= s.clearance_m - 0.5);
    assert_int_equal(info.iterations, 7);
    /* success claimed on an undynamic point: never reported OK */
    fb.mode = FAKE_OK_UNTOUCHED;
    s.project_warmstart = 0;
    expect_warmstart_fallback(skerry_plan(t.p, &a, &g, &s, &res, &info), &res, &info, &a);
    s.project_warmstart = 1;
    /* budget stop with a good iterate: that iterate, verified */
    fb.mode = FAKE_BUDGET_GOOD;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_W_BUDGET);
    assert_int_equal(info.verified, 1);
    check_trajectory(&t, &res, &info, &a, &g, s.clearance_m);
    /* budget stop with an iterate that crosses land: the warm start */
    fb.mode = FAKE_BUDGET_BAD;
    expect_warmstart_fallback(skerry_plan(t.p, &a, &g, &s, &res, &info), &res, &info, &a);
    assert_int_equal(info.verified, 0);
    /* the real back end with a budget too small for anything: the budget's status or
       a usable result, never a trajectory without a usable status */
    s.backend = NULL;
    s.budget_s = 1e-6;
    {
        skerry_status st = skerry_plan(t.p, &a, &g, &s, &res, &info);
        assert_true(st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY ||
                    st == SKERRY_E_BUDGET);
        if (st == SKERRY_W_BUDGET) assert_int_equal(info.verified, 1);
        if (st == SKERRY_E_BUDGET) {
            assert_int_equal(res.n_trajectory, 0);
            assert_non_null(strstr(info.budget_note, "budget"));
        } else {
            assert_true(res.n_trajectory > 0);
        }
    }
    tp_close(&t);
}

static void two_planners_do_not_interfere_steps3(void **state)
{
    (void)state;
    two_planners_do_not_interfere(3);
}

static void oom_loop_steps3(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(700, 900, 90), g = pose(900, 1300, 0);   /* round one corner */
    skerry_status st;
    long k, nomem = 0;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    for (k = 1; k < 100000; k++) {
        t.p->arena.fail_at = k;
        st = skerry_plan(t.p, &a, &g, &s, &res, &info);
        if (st == SKERRY_OK) break;
        if (st != SKERRY_E_NOMEM) print_error("allocation %ld: status %d\n", k, (int)st);
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_int_equal(res.n_trajectory, 0);
        nomem++;
    }
    assert_int_equal(st, SKERRY_OK);
    assert_true(nomem > 50);
    assert_int_equal(info.verified, 1);
    tp_close(&t);
}

/* ---- the headline scenario (maps/scenarios.json "paper") ------------------------------ */
static void stavanger_headline_scenario_is_optimised_and_verified(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_error err;
    geojson_map gm;
    skerry_pose a = pose(3960, -4615, 129), g = pose(660, 1440, 0);
    (void)state;
    skerry_limits_default(&lim);
    tp_open_map(&t, &lim, NULL);
    assert_int_equal(geojson_load_file("../maps/stavanger_north_osm_clean.geojson", NULL, &gm, &err), SKERRY_OK);
    assert_int_equal(skerry_set_map(t.p, &gm.desc, &err), SKERRY_OK);
    skerry_settings_default(&s);
    s.budget_s = 0.0;    /* no wall clock: sanitizer builds and loaded machines are slow;
                            the speed target lives in make bench */
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    assert_true(info.energy_J >= 1e7 && info.energy_J <= 1e8);
    check_trajectory(&t, &res, &info, &a, &g, 20.0);
    assert_true(info.memory_bytes <= skerry_memsize(&lim));
    {
        /* the memory formula suffices: limits cut down to what this plan needs
           (paths with 8x room for the refinement's working path: the default search
           may keep a Theta* path of a few points, which grows by a point per corner
           cut before the line-of-sight passes thin it; 2x was enough for A*'s long
           paths, 4x is not for the 8-point Theta* path here) give a buffer in which
           the same plan succeeds with the same result */
        skerry_limits tight;
        skerry_result r2;
        skerry_info i2;
        tplanner t2;
        int np = res.n_roadmap_path > res.n_refined_path ? res.n_roadmap_path : res.n_refined_path;
        tight.max_map_vertices = gm.desc.npts;
        tight.max_map_rings = gm.desc.nrings;
        tight.max_generators = info.generators;
        tight.max_nodes = info.roadmap_nodes;
        tight.max_path = 8 * np;
        tight.max_intervals = info.intervals;
        tp_open_map(&t2, &tight, NULL);
        assert_int_equal(skerry_set_map(t2.p, &gm.desc, &err), SKERRY_OK);
        assert_int_equal(skerry_plan(t2.p, &a, &g, &s, &r2, &i2), SKERRY_OK);
        assert_true(i2.energy_J == info.energy_J);
        assert_true(same_result(&res, &r2));
        assert_true(i2.memory_bytes <= skerry_memsize(&tight));
        tp_close(&t2);
    }
    geojson_free(&gm);
    tp_close(&t);
}

/* ---- a formerly failing scenario ------------------------------------------------------
   stockholm_vaxholm rand15: its route has an arc shrunk to 4.9 m for clearance; the
   constant-speed warm start drove it at 5 m/s (r = 1.03 rad/s = 3.9 r_max, X and N
   beyond their limits, |v| 3.2 m/s), Ipopt's restoration phase failed after one
   iteration and the plan fell back to the warm start. Now the warm start slows down
   there: every node keeps the vessel's bounds, and step 3 converges and verifies. */
static void tight_arc_scenario_converges_and_verifies(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_error err;
    geojson_map gm;
    scen_t sc;
    char msg[256];
    skerry_pose a, g;
    skerry_vessel_params vp;
    int k;
    (void)state;
    skerry_vessel_telemetron(&vp);
    assert_int_equal(scen_find("../maps/scenarios.json", "stockholm_vaxholm", "rand15", &sc, msg,
                               sizeof msg), 0);
    a = pose(sc.start_north_m, sc.start_east_m, sc.start_heading_deg);
    g = pose(sc.goal_north_m, sc.goal_east_m, 0);
    skerry_limits_default(&lim);
    tp_open_map(&t, &lim, NULL);
    assert_int_equal(geojson_load_file("../maps/stockholm_vaxholm_osm_clean.geojson", NULL, &gm,
                                       &err), SKERRY_OK);
    assert_int_equal(skerry_set_map(t.p, &gm.desc, &err), SKERRY_OK);
    skerry_settings_default(&s);
    s.clearance_m = sc.clearance_m;
    s.budget_s = 0.0;    /* no wall clock: sanitizer builds and loaded machines are slow */
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    assert_true(info.iterations > 1 && info.iterations < 100);
    assert_true(info.max_defect < 1e-3);
    check_trajectory(&t, &res, &info, &a, &g, sc.clearance_m);
    /* the warm start on the shooting grid keeps every bound */
    for (k = 0; k < res.n_warmstart; k++) {
        const skerry_sample *w = &res.warmstart[k];
        assert_true(fabs(w->r_radps) <= vp.r_max_radps && fabs(w->v_mps) <= vp.v_max_mps);
        assert_true(w->u_mps >= vp.u_min_mps && w->u_mps <= vp.u_max_mps);
        assert_true(w->X_N >= vp.X_min_N && w->X_N <= vp.X_max_N);
        assert_true(w->N_Nm >= vp.N_min_Nm && w->N_Nm <= vp.N_max_Nm);
    }
    geojson_free(&gm);
    tp_close(&t);
}


/* ---- step-3 initial guess (settings.initial_guess) ------------------------------ */
/* a back end that records the node positions of the initial point, then solves */
typedef struct rec_be { int n_nodes; double pos[2 * 1024]; } rec_be;
static skerry_status rec_solve(void *ctx, skerry_nlp_problem *prob, const skerry_nlp_options *opt,
                               skerry_nlp_result *res)
{
    rec_be *r = (rec_be *)ctx;
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    int k, nn = (prob->n + 2) / 8;   /* 8 variables per stage, the last node has 6 */
    r->n_nodes = nn;
    for (k = 0; k < nn && k < 1024; k++) {
        r->pos[2 * k] = prob->w0[8 * k];
        r->pos[2 * k + 1] = prob->w0[8 * k + 1];
    }
    return ip->solve(ip->ctx, prob, opt, res);
}

static void initial_guess_setting_is_honoured(void **state)
{
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    rec_be rb;
    struct skerry_nlp_backend be;
    skerry_status st;
    int k, N, N0;
    double T0, dmax = 0.0, dws = 0.0;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, island_map);
    skerry_settings_default(&s);
    assert_int_equal(s.initial_guess, 0);
    s.budget_s = 0.0;          /* no wall clock: the answer must not depend on the load */
    be.solve = rec_solve; be.ctx = &rb;
    s.backend = &be;
    s.project_warmstart = 0;   /* the back end sees the guess itself */
    /* default: the initial point is the warm start (the result's shooting grid) */
    memset(&rb, 0, sizeof rb);
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_int_equal(st, SKERRY_OK);
    N0 = info.intervals; T0 = info.t_max_s;
    assert_int_equal(rb.n_nodes, N0 + 1);
    assert_int_equal(res.n_warmstart, N0 + 1);
    for (k = 0; k <= N0; k++) {
        double d = hypot(rb.pos[2 * k] - res.warmstart[k].north_m,
                         rb.pos[2 * k + 1] - res.warmstart[k].east_m);
        if (d > dws) dws = d;
    }
    assert_true(dws < 1e-9);
    /* 1: the straight line from start to goal at constant speed (closed form), on the
       same grid; the line crosses the island, so it is not the warm start */
    s.initial_guess = 1;
    memset(&rb, 0, sizeof rb);
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_true(st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY ||
                st == SKERRY_E_VERIFY);
    N = info.intervals;
    assert_int_equal(N, N0);
    assert_true(info.t_max_s == T0);
    assert_int_equal(rb.n_nodes, N + 1);
    assert_true(info.iterations > 0);
    assert_true(info.solver_status_text != NULL);
    for (k = 0; k <= N; k++) {
        double f = (double)k / N;
        double d = hypot(rb.pos[2 * k] - (a.north_m + f * (g.north_m - a.north_m)),
                         rb.pos[2 * k + 1] - (a.east_m + f * (g.east_m - a.east_m)));
        if (d > dmax) dmax = d;
    }
    assert_true(dmax < 1e-9);
    /* the midpoint of the line lies on the island (800..1200): not the warm start */
    assert_true(fabs(rb.pos[2 * (N / 2)] - 1000.0) < 0.1 * 1600.0);
    /* the real back end from the straight guess: a status and a filled info */
    s.backend = NULL;
    s.project_warmstart = 1;
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_true(st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY ||
                st == SKERRY_E_VERIFY);
    assert_int_equal(info.intervals, N0);
    assert_true(info.iterations > 0);
    if (st == SKERRY_OK) assert_int_equal(info.verified, 1);
    /* out of range */
    s.initial_guess = 2;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    tp_close(&t);
}

/* The default grid takes at most max_intervals intervals even when the warm start's
   t_max comes out longer than the estimate L / u_nom the grid was sized from (the
   ferry: ramps and a raised t_max): longer intervals, never SKERRY_E_CAPACITY; the
   grid still spans [0, t_max] and ends at the goal. */
static void default_grid_longer_than_estimate_takes_the_cap(void **state)
{
    static const char open_water[] =
        "skerry-map 1\n"
        "boundary 4\n0 0\n20000 0\n20000 20000\n0 20000\n"
        "land 4\n15000 15000\n16000 15000\n16000 16000\n15000 16000\n";
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_vessel_params vp;
    skerry_vessel vessel;
    skerry_pose a = pose(2000, 2000, 0), g = pose(2600, 2000, 0);
    int free_N;
    (void)state;
    small_limits(&lim);
    tp_open_map(&t, &lim, open_water);
    skerry_vessel_ferry(&vp);
    vessel.params = &vp;
    skerry_settings_default(&s);
    s.steps = 2;
    s.vessel = &vessel;
    /* the grid this route gets without a cap: more than L / u_nom / 5 s */
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    free_N = info.intervals;
    assert_true(info.t_max_s > 1.05 * info.refined_length_m / (0.8 * vp.u_max_mps));
    assert_true(free_N > (int)(info.refined_length_m / (0.8 * vp.u_max_mps) / 5.0) + 1);
    tp_close(&t);
    /* a cap between the estimate and that grid */
    lim.max_intervals = free_N - 1;
    assert_true(lim.max_intervals >= info.refined_length_m / (0.8 * vp.u_max_mps) / 5.0);
    tp_open_map(&t, &lim, open_water);
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.intervals, lim.max_intervals);
    assert_int_equal(res.n_warmstart, lim.max_intervals + 1);
    assert_true(fabs(res.warmstart[lim.max_intervals].t_s - info.t_max_s) < 1e-9 * info.t_max_s);
    assert_true(hypot(res.warmstart[lim.max_intervals].north_m - g.north_m,
                      res.warmstart[lim.max_intervals].east_m - g.east_m) < 1.0);
    assert_true(info.t_max_s / info.intervals > 5.0);
    tp_close(&t);
}

/* ---- the step-2 grid under steps 1-2 limits (fuzz finding 3) -------------------- */
/* With max_intervals = 0 the warm-start grid is capped at max_path intervals: a long
   route gets longer intervals (never SKERRY_E_NOMEM), an explicit interval count
   above the cap is SKERRY_E_CAPACITY naming max_path, and a grid of exactly max_path
   intervals fits the pool of skerry_memsize(). */
static void steps2_grid_is_capped_by_max_path(void **state)
{
    static const char big_square[] =
        "skerry-map 1\n"
        "boundary 4\n0 0\n1000000 0\n1000000 1000000\n0 1000000\n"
        "land 4\n400000 400000\n600000 400000\n600000 600000\n400000 600000\n";
    skerry_limits lim;
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a = pose(50000, 50000, 0), g = pose(950000, 950000, 0);
    skerry_status st;
    int P;
    (void)state;
    small_limits(&lim);
    lim.max_intervals = 0;
    lim.max_path = P = 512;
    tp_open_map(&t, &lim, big_square);
    skerry_settings_default(&s);
    s.steps = 2;
    s.dd_m = 20000;
    s.clearance_m = 100;
    /* the route (> 1270 km, straight line) would need > 50000 intervals of 5 s */
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_int_equal(st, SKERRY_OK);
    assert_true(info.refined_length_m > 1.27e6);
    assert_true(info.intervals >= 1 && info.intervals <= P);
    assert_int_equal(res.n_warmstart, info.intervals + 1);
    assert_true(info.memory_bytes <= skerry_memsize(&lim));
    /* the end of the warm start is the goal, its last time t_max */
    assert_true(hypot(res.warmstart[info.intervals].north_m - g.north_m,
                      res.warmstart[info.intervals].east_m - g.east_m) < 1.0);
    assert_true(fabs(res.warmstart[info.intervals].t_s - info.t_max_s) < 1e-6 * info.t_max_s);
    /* explicit: the cap itself fits, one more is a capacity error naming max_path */
    s.intervals = P;
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_int_equal(st, SKERRY_OK);
    assert_int_equal(info.intervals, P);
    assert_true(info.memory_bytes <= skerry_memsize(&lim));
    s.intervals = P + 1;
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_int_equal(st, SKERRY_E_CAPACITY);
    assert_string_equal(info.capacity_limit, "max_path");
    assert_int_equal(info.limit, SKERRY_LIMIT_PATH);
    assert_int_equal(res.n_trajectory, 0);
    tp_close(&t);
    /* a bigger max_path: the per-waypoint allowance still pays for a full grid */
    lim.max_path = P = 8192;
    tp_open_map(&t, &lim, big_square);
    s.intervals = P;
    st = skerry_plan(t.p, &a, &g, &s, &res, &info);
    assert_int_equal(st, SKERRY_OK);
    assert_int_equal(info.intervals, P);
    assert_true(info.memory_bytes <= skerry_memsize(&lim));
    tp_close(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(memsize_is_monotone_and_rejects_bad_limits),
        cmocka_unit_test(default_limits_fit_the_bundled_maps),
        cmocka_unit_test(create_rejects_small_buffers_and_accepts_any_alignment),
        cmocka_unit_test(settings_defaults_match_the_header),
        cmocka_unit_test(every_status_has_its_own_sentence),
        cmocka_unit_test(status_signs_and_helpers_tell_the_kinds_apart),
        cmocka_unit_test(limit_names_match_the_limits_fields),
        cmocka_unit_test(error_clear_resets_every_field),
        cmocka_unit_test(map_loads_and_reports_info),
        cmocka_unit_test(failed_load_leaves_no_map),
        cmocka_unit_test(too_big_map_names_the_limit),
        cmocka_unit_test(set_map_from_memory_and_point_queries_match_brute_force),
        cmocka_unit_test(plan_rejects_bad_input_with_the_right_status),
        cmocka_unit_test(strait_nodes_through_the_planner),
        cmocka_unit_test(unreachable_goal_gives_nopath),
        cmocka_unit_test(steps_1_and_2_find_the_shortest_route),
        cmocka_unit_test(plugin_roadmap_builder_is_used),
        cmocka_unit_test(two_planners_do_not_interfere_steps2),
        cmocka_unit_test(oom_loop_steps2),
        cmocka_unit_test(full_plan_on_a_synthetic_map_is_verified),
        cmocka_unit_test(fallback_rules_follow_the_verification),
        cmocka_unit_test(ipopt_options_setting_reaches_ipopt),
        cmocka_unit_test(backend_options_struct_and_old_fields),
        cmocka_unit_test(two_planners_do_not_interfere_steps3),
        cmocka_unit_test(oom_loop_steps3),
        cmocka_unit_test(stavanger_headline_scenario_is_optimised_and_verified),
        cmocka_unit_test(tight_arc_scenario_converges_and_verifies),
        cmocka_unit_test(initial_guess_setting_is_honoured),
        cmocka_unit_test(default_grid_longer_than_estimate_takes_the_cap),
        cmocka_unit_test(steps2_grid_is_capped_by_max_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
