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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(memsize_is_monotone_and_rejects_bad_limits),
        cmocka_unit_test(default_limits_fit_the_bundled_maps),
        cmocka_unit_test(create_rejects_small_buffers_and_accepts_any_alignment),
        cmocka_unit_test(settings_defaults_match_the_header),
        cmocka_unit_test(every_status_has_its_own_sentence),
        cmocka_unit_test(error_clear_resets_every_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
