/* SPDX-License-Identifier: BSD-3-Clause */
/* skerry_memsize and skerry_memsize_for (src/planner_mem.c, src/planner_fit.c): a plan
   in a pool of exactly the size they give never runs out (SKERRY_E_NOMEM), and a
   planner made with the fitted limits plans the request as the big one does, bit for
   bit. Over every scenario of the three bundled clean maps (steps 1-2), and the full
   plan for one scenario per map (the headline included). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "skerry.h"
#include "geojson.h"
#include "scenarios.h"

static const char *map_names[3] = { "stavanger_north", "stockholm_vaxholm", "froya_skerries" };

typedef struct mplan {
    void *buf;
    size_t size;
    skerry_planner *p;
} mplan;

static void mp_open(mplan *m, const skerry_limits *lim, size_t size, const geojson_map *gm)
{
    skerry_error err;
    m->size = size;
    m->buf = malloc(size);
    assert_non_null(m->buf);
    assert_int_equal(skerry_create(lim, m->buf, size, NULL, &m->p), SKERRY_OK);
    skerry_error_clear(&err);
    assert_int_equal(skerry_set_map(m->p, &gm->desc, &err), SKERRY_OK);
}

static void mp_close(mplan *m) { free(m->buf); memset(m, 0, sizeof *m); }

static void request(const scen_t *sc, skerry_settings *s, skerry_pose *a, skerry_pose *g,
                    int steps)
{
    skerry_settings_default(s);
    s->steps = steps;
    s->budget_s = 0.0;           /* no wall clock: the same work in every pool */
    if (sc->clearance_m >= 0.0) s->clearance_m = sc->clearance_m;
    memset(a, 0, sizeof *a);
    memset(g, 0, sizeof *g);
    a->north_m = sc->start_north_m; a->east_m = sc->start_east_m;
    a->psi_rad = sc->start_heading_deg * 3.14159265358979323846 / 180.0;
    g->north_m = sc->goal_north_m; g->east_m = sc->goal_east_m;
    if (sc->goal_heading_set) {
        s->goal_heading_set = 1;
        g->psi_rad = sc->goal_heading_deg * 3.14159265358979323846 / 180.0;
    }
}

/* the same answer, bit for bit */
static void same_plan(const skerry_result *r0, const skerry_info *i0, const skerry_result *r1,
                      const skerry_info *i1)
{
    assert_int_equal(i0->status, i1->status);
    assert_int_equal(r0->n_refined_path, r1->n_refined_path);
    assert_int_equal(r0->n_warmstart, r1->n_warmstart);
    assert_int_equal(r0->n_trajectory, r1->n_trajectory);
    assert_true(i0->refined_length_m == i1->refined_length_m);
    assert_true(i0->warmstart_cost == i1->warmstart_cost);
    assert_true(i0->energy_J == i1->energy_J);
    assert_int_equal(i0->iterations, i1->iterations);
    if (r0->n_trajectory > 0)
        assert_memory_equal(r0->trajectory, r1->trajectory,
                            sizeof *r0->trajectory * (size_t)r0->n_trajectory);
}

/* One request: planned in a pool of the default limits, sized by skerry_memsize_for
   from it, then planned again by a planner of the fitted limits in a pool of exactly
   that size. Returns the fitted pool's high-water through *high and its size. */
static size_t fitted_plan(const geojson_map *gm, const scen_t *sc, int steps, size_t *high)
{
    skerry_limits lim, fl;
    skerry_settings s;
    skerry_pose a, g;
    skerry_result r0, r1;
    skerry_info i0, i1;
    mplan big, fit;
    size_t bytes = 0;
    skerry_status st;
    skerry_limits_default(&lim);
    request(sc, &s, &a, &g, steps);
    mp_open(&big, &lim, skerry_memsize(&lim), gm);
    st = skerry_memsize_for(big.p, &a, &g, &s, &fl, &bytes);
    assert_int_equal(st, SKERRY_OK);
    assert_int_equal((long)bytes, (long)skerry_memsize(&fl));
    assert_true(bytes <= big.size);
    /* the fitted limits never exceed the caller's */
    assert_true(fl.max_generators <= lim.max_generators && fl.max_nodes <= lim.max_nodes &&
                fl.max_intervals <= lim.max_intervals && fl.max_path == lim.max_path);
    st = skerry_plan(big.p, &a, &g, &s, &r0, &i0);
    mp_open(&fit, &fl, bytes, gm);
    st = skerry_plan(fit.p, &a, &g, &s, &r1, &i1);
    if (st == SKERRY_E_NOMEM)
        fprintf(stderr, "%s %s: SKERRY_E_NOMEM in a pool of skerry_memsize_for = %zu bytes\n",
                sc->map, sc->name, bytes);
    assert_int_not_equal(st, SKERRY_E_NOMEM);
    assert_true(i1.memory_bytes <= bytes);
    same_plan(&r0, &i0, &r1, &i1);
    *high = i1.memory_bytes;
    mp_close(&fit);
    mp_close(&big);
    return bytes;
}

static void load(const char *name, geojson_map *gm, char *file, size_t cap)
{
    skerry_error err;
    snprintf(file, cap, "../maps/%s_osm_clean.geojson", name);
    skerry_error_clear(&err);
    assert_int_equal(geojson_load_file(file, NULL, gm, &err), SKERRY_OK);
}

/* Steps 1-2 of all 61 routes: no SKERRY_E_NOMEM in the fitted pool, same answer. */
static void every_route_steps12_fits_its_pool(void **state)
{
    int mi, i, routes = 0;
    double worst = 0.0;
    (void)state;
    for (mi = 0; mi < 3; mi++) {
        char file[128], msg[256], names[64][64];
        geojson_map gm;
        int count = 0;
        load(map_names[mi], &gm, file, sizeof file);
        assert_int_equal(scen_list("../maps/scenarios.json", file, names, 64, &count, msg,
                                   sizeof msg), 0);
        for (i = 0; i < count && i < 64; i++) {
            scen_t sc;
            size_t high, bytes;
            assert_int_equal(scen_find("../maps/scenarios.json", file, names[i], &sc, msg,
                                       sizeof msg), 0);
            bytes = fitted_plan(&gm, &sc, 2, &high);
            if ((double)bytes / (double)high > worst) worst = (double)bytes / (double)high;
            routes++;
        }
        geojson_free(&gm);
    }
    fprintf(stderr, "steps 1-2: %d routes, fitted pool at most %.2f x the high-water\n",
            routes, worst);
    assert_true(routes >= 61);
}

/* The full plan, the headline (stavanger_north paper) and the first route of the
   other maps: the fitted pool is at most 1.5 x the plan's high-water (issue 14), and
   the same plan also fits a pool of exactly skerry_memsize(fitted limits without the
   measurement of steps 1-2), the per-item allowances. */
static void full_plans_fit_their_pools(void **state)
{
    static const char *scen[3] = { "paper", "rand00", "rand00" };
    int mi;
    (void)state;
    for (mi = 0; mi < 3; mi++) {
        char file[128], msg[256];
        geojson_map gm;
        scen_t sc;
        size_t high = 0, bytes;
        load(map_names[mi], &gm, file, sizeof file);
        assert_int_equal(scen_find("../maps/scenarios.json", file, scen[mi], &sc, msg,
                                   sizeof msg), 0);
        bytes = fitted_plan(&gm, &sc, 3, &high);
        fprintf(stderr, "%s %s: pool %zu bytes (skerry_memsize_for), high-water %zu, "
                "ratio %.3f\n", map_names[mi], scen[mi], bytes, high,
                (double)bytes / (double)high);
        if (mi == 0) assert_true((double)bytes <= 1.5 * (double)high);
        geojson_free(&gm);
    }
}

/* The headline request (stavanger_north paper, steps 1-3) and a planner of the
   default limits in a pool of skerry_memsize with its map. */
static void open_headline(geojson_map *gm, skerry_settings *s, skerry_pose *a, skerry_pose *g,
                          mplan *big)
{
    char file[128], msg[256];
    scen_t sc;
    skerry_limits lim;
    load("stavanger_north", gm, file, sizeof file);
    assert_int_equal(scen_find("../maps/scenarios.json", file, "paper", &sc, msg, sizeof msg), 0);
    request(&sc, s, a, g, 3);
    skerry_limits_default(&lim);
    mp_open(big, &lim, skerry_memsize(&lim), gm);
}

/* A plan in a pool of exactly skerry_memsize(lim), lim fitted to the map and route
   but with the per-item allowances for steps 1-2 (steps12_bytes = 0). */
static void allowances_pool_fits_the_headline(void **state)
{
    geojson_map gm;
    skerry_limits fl;
    skerry_settings s;
    skerry_pose a, g;
    skerry_result r;
    skerry_info info;
    mplan big, fit;
    size_t bytes;
    (void)state;
    open_headline(&gm, &s, &a, &g, &big);
    assert_int_equal(skerry_memsize_for(big.p, &a, &g, &s, &fl, &bytes), SKERRY_OK);
    mp_close(&big);
    fl.steps12_bytes = 0;
    mp_open(&fit, &fl, skerry_memsize(&fl), &gm);
    assert_int_equal(skerry_plan(fit.p, &a, &g, &s, &r, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    mp_close(&fit);
    geojson_free(&gm);
}

/* Bad arguments; a request whose steps 1-2 fail gives their status and no size. */
static void memsize_for_arguments(void **state)
{
    geojson_map gm;
    skerry_limits fl;
    skerry_settings s;
    skerry_pose a, g;
    mplan big;
    size_t bytes = 1;
    (void)state;
    open_headline(&gm, &s, &a, &g, &big);
    assert_int_equal(skerry_memsize_for(NULL, &a, &g, &s, &fl, &bytes), SKERRY_E_ARG);
    assert_true(bytes == 0);
    assert_int_equal(skerry_memsize_for(big.p, &a, &g, &s, NULL, &bytes), SKERRY_E_ARG);
    assert_int_equal(skerry_memsize_for(big.p, &a, &g, &s, &fl, NULL), SKERRY_E_ARG);
    a.north_m = 1e9;   /* outside the map */
    bytes = 1;
    assert_int_equal(skerry_memsize_for(big.p, &a, &g, &s, &fl, &bytes), SKERRY_E_START);
    assert_true(bytes == 0);
    mp_close(&big);
    geojson_free(&gm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(memsize_for_arguments),
        cmocka_unit_test(every_route_steps12_fits_its_pool),
        cmocka_unit_test(full_plans_fit_their_pools),
        cmocka_unit_test(allowances_pool_fits_the_headline),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
