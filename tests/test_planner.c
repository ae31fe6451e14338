/* Planner: limits, memory sizing and creation in the caller's buffer, settings,
   status strings; map loading and queries; the plan call end to end. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"
#include "planner_int.h"

/* small limits for synthetic maps */
static void small_limits(skerry_limits *lim)
{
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
}

static void every_status_has_its_own_sentence(void **state)
{
    int i, j;
    (void)state;
    for (i = 0; i < SKERRY_STATUS_COUNT; i++) {
        const char *a = skerry_status_str((skerry_status)i);
        assert_non_null(a);
        assert_true(strlen(a) > 5);
        for (j = 0; j < i; j++) assert_string_not_equal(a, skerry_status_str((skerry_status)j));
    }
    assert_string_equal(skerry_status_str(SKERRY_STATUS_COUNT), "unknown status");
    assert_string_equal(skerry_status_str((skerry_status)-1), "unknown status");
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

typedef struct tplanner { unsigned char *buf; skerry_planner *p; skerry_port port; } tplanner;

static void tp_open(tplanner *t, const skerry_limits *lim, const char *map)
{
    size_t n = skerry_memsize(lim);
    skerry_error err;
    assert_true(n > 0);
    t->buf = malloc(n);
    assert_non_null(t->buf);
    skerry_port_posix(&t->port, SKERRY_LOG_ERROR);
    assert_int_equal(skerry_create(lim, t->buf, n, &t->port, &t->p), SKERRY_OK);
    if (map) {
        skerry_status st = skerry_load_map_text(t->p, map, strlen(map), "synthetic", &err);
        if (st != SKERRY_OK) print_error("map: %s\n", err.msg);
        assert_int_equal(st, SKERRY_OK);
    }
}

static void tp_close(tplanner *t) { free(t->buf); t->buf = NULL; t->p = NULL; }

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
    tp_open(&t, &lim, lake_map);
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
    tp_open(&t, &lim, island_map);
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
    tp_open(&t, &lim, NULL);
    assert_int_equal(skerry_load_map_text(t.p, lake_map, strlen(lake_map), "lake", &err),
                     SKERRY_E_CAPACITY);
    assert_non_null(strstr(err.msg, "max_map_vertices"));
    assert_int_equal(skerry_get_map_info(t.p, &mi), SKERRY_E_NOMAP);
    tp_close(&t);
    small_limits(&lim);
    lim.max_map_rings = 3;              /* lake_map has 4 */
    tp_open(&t, &lim, NULL);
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
    tp_open(&t, &lim, NULL);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(memsize_is_monotone_and_rejects_bad_limits),
        cmocka_unit_test(default_limits_fit_the_bundled_maps),
        cmocka_unit_test(create_rejects_small_buffers_and_accepts_any_alignment),
        cmocka_unit_test(settings_defaults_match_the_header),
        cmocka_unit_test(every_status_has_its_own_sentence),
        cmocka_unit_test(error_clear_resets_every_field),
        cmocka_unit_test(map_loads_and_reports_info),
        cmocka_unit_test(failed_load_leaves_no_map),
        cmocka_unit_test(too_big_map_names_the_limit),
        cmocka_unit_test(set_map_from_memory_and_point_queries_match_brute_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
