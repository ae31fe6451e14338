/* SPDX-License-Identifier: BSD-3-Clause */
/* Fault injection for the whole planner through the public API (docs/design.md §9,
   tests; SQLite's OOM loop): the k-th pool allocation of a map load or of a
   steps=2 plan fails (sk_arena.fail_at, reached through the private planner struct)
   for every k until the call succeeds, on the real Stavanger map with both roadmaps.
   Each failing call must return SKERRY_E_NOMEM (or SKERRY_E_CAPACITY), hand out no
   trajectory, leave no half map, and the planner must work normally afterwards: the
   next call gives exactly the result of a planner that never saw a failure (the
   oracle is a fresh planner). The same with real exhaustion: the pool's capacity cut
   to every 1/16 of what the call needs, and to exactly its high-water mark, which
   must be enough (the memory report is exact).

   tests/test_planner.c has OOM loops on a small synthetic map (Voronoi steps 2 and
   3); this file covers the real map, the grid roadmap, map loading and exhaustion. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "skerry.h"
#include "planner_int.h"
#include "geojson.h"

#define STAVANGER "../maps/stavanger_north_osm_clean.geojson"

typedef struct tp { unsigned char *buf; skerry_planner *p; } tp;

static void tp_open(tp *t)
{
    skerry_limits lim;
    size_t n;
    skerry_limits_default(&lim);
    lim.max_intervals = 0;               /* steps 1-2 */
    n = skerry_memsize(&lim);
    assert_true(n > 0);
    t->buf = malloc(n);
    assert_non_null(t->buf);
    assert_int_equal(skerry_create(&lim, t->buf, n, NULL, &t->p), SKERRY_OK);
}
static void tp_close(tp *t) { free(t->buf); t->buf = NULL; t->p = NULL; }

static geojson_map stavanger;
static int setup(void **state)
{
    skerry_error e;
    (void)state;
    return geojson_load_file(STAVANGER, NULL, &stavanger, &e) == SKERRY_OK ? 0 : -1;
}
static int teardown(void **state)
{
    (void)state;
    geojson_free(&stavanger);
    return 0;
}

/* ---- plan results, copied out of the pool for comparison ------------------------ */
typedef struct plan_copy {
    skerry_status st;
    int nr, nf, nw;
    skerry_point *roadmap, *refined;
    skerry_sample *warm;
    int nodes, edges;
} plan_copy;

static void *dup_bytes(const void *p, size_t n)
{
    void *q = malloc(n ? n : 1);
    assert_non_null(q);
    if (n) memcpy(q, p, n);
    return q;
}

static plan_copy copy_plan(skerry_status st, const skerry_result *r, const skerry_info *in)
{
    plan_copy c;
    c.st = st;
    c.nr = r->n_roadmap_path; c.nf = r->n_refined_path; c.nw = r->n_warmstart;
    c.roadmap = dup_bytes(r->roadmap_path, sizeof *c.roadmap * (size_t)c.nr);
    c.refined = dup_bytes(r->refined_path, sizeof *c.refined * (size_t)c.nf);
    c.warm = dup_bytes(r->warmstart, sizeof *c.warm * (size_t)c.nw);
    c.nodes = in->roadmap_nodes; c.edges = in->roadmap_edges;
    return c;
}

static void free_plan(plan_copy *c) { free(c->roadmap); free(c->refined); free(c->warm); }

static int same_plan(const plan_copy *a, const plan_copy *b)
{
    return a->st == b->st && a->nr == b->nr && a->nf == b->nf && a->nw == b->nw
        && a->nodes == b->nodes && a->edges == b->edges
        && !memcmp(a->roadmap, b->roadmap, sizeof *a->roadmap * (size_t)a->nr)
        && !memcmp(a->refined, b->refined, sizeof *a->refined * (size_t)a->nf)
        && !memcmp(a->warm, b->warm, sizeof *a->warm * (size_t)a->nw);
}

static skerry_pose pose(double n, double e, double psi_deg)
{
    skerry_pose q;
    memset(&q, 0, sizeof q);
    q.north_m = n; q.east_m = e; q.psi_rad = psi_deg * 3.14159265358979323846 / 180.0;
    return q;
}

/* the headline scenario (maps/scenarios.json "paper") */
static const double PAPER[4] = { 3960.0, -4615.0, 660.0, 1440.0 };

static void settings_for(skerry_settings *s, skerry_roadmap_kind kind)
{
    skerry_settings_default(s);
    s->steps = 2;
    s->roadmap = kind;
    s->dd_m = kind == SKERRY_ROADMAP_GRID ? 200.0 : 100.0;
}

/* A failed plan call: the status, no trajectory, the limit named, the map intact. */
static void check_failed_plan(const tp *t, skerry_status st, const skerry_result *r,
                              const skerry_info *in, long k)
{
    skerry_map_info mi;
    const skerry_point *nodes; const int *edges; int nn, ne;
    if (st != SKERRY_E_NOMEM && st != SKERRY_E_CAPACITY)
        print_error("allocation %ld: status %d (%s)\n", k, (int)st, skerry_status_str(st));
    assert_true(st == SKERRY_E_NOMEM || st == SKERRY_E_CAPACITY);
    assert_int_equal(in->status, st);
    assert_true(in->capacity_limit[0] != '\0');
    assert_string_equal(in->capacity_limit, skerry_limit_name(in->limit));
    assert_int_equal(r->n_trajectory, 0);
    assert_int_equal(skerry_get_map_info(t->p, &mi), SKERRY_OK);
    assert_int_equal(mi.vertices, t->p->map.nv);
    assert_int_equal(skerry_get_roadmap(t->p, &nodes, &nn, &edges, &ne), SKERRY_OK);
}

/* fail allocation k = 1, 2, ... of the plan until it succeeds */
static void plan_oom_loop(skerry_roadmap_kind kind)
{
    tp ref, t;
    skerry_error e;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(PAPER[0], PAPER[1], 129), g = pose(PAPER[2], PAPER[3], 0);
    plan_copy want, got;
    skerry_status st = SKERRY_E_NOMEM;
    long k, total, nfail = 0;
    settings_for(&s, kind);
    /* oracle: a planner that never saw a failure */
    tp_open(&ref);
    assert_int_equal(skerry_set_map(ref.p, &stavanger.desc, &e), SKERRY_OK);
    st = skerry_plan(ref.p, &a, &g, &s, &r, &in);
    assert_int_equal(st, SKERRY_OK);
    total = ref.p->arena.allocs;
    want = copy_plan(st, &r, &in);
    tp_close(&ref);
    assert_true(total > 10 && want.nf >= 2);

    tp_open(&t);
    assert_int_equal(skerry_set_map(t.p, &stavanger.desc, &e), SKERRY_OK);
    for (k = 1; k <= total + 1; k++) {
        t.p->arena.fail_at = k;
        memset(&r, 0, sizeof r);
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        if (st == SKERRY_OK) break;
        check_failed_plan(&t, st, &r, &in, k);
        nfail++;
    }
    /* every allocation of the plan was failed once, and then the plan went through */
    assert_int_equal(st, SKERRY_OK);
    assert_int_equal(k, total + 1);
    assert_int_equal(nfail, total);
    got = copy_plan(st, &r, &in);
    assert_true(same_plan(&got, &want));
    free_plan(&got);
    /* and the planner is unharmed: the next plain call is the oracle's */
    t.p->arena.fail_at = 0;
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    got = copy_plan(st, &r, &in);
    assert_true(same_plan(&got, &want));
    free_plan(&got);
    free_plan(&want);
    tp_close(&t);
    print_message("%s: %ld allocations, each failed once\n",
                  kind == SKERRY_ROADMAP_GRID ? "grid 200 m" : "voronoi 100 m", total);
}

static void steps2_voronoi_plan_survives_every_allocation_failure(void **state)
{
    (void)state;
    plan_oom_loop(SKERRY_ROADMAP_VORONOI);
}

static void steps2_grid_plan_survives_every_allocation_failure(void **state)
{
    (void)state;
    plan_oom_loop(SKERRY_ROADMAP_GRID);
}

/* Real exhaustion: the pool cut to a fraction of what the plan needs. Unlike
   fail_at, every allocation beyond the cut fails, and smaller ones after a failed
   big one may still succeed. At exactly the reported high-water mark it must work. */
static void steps2_plan_in_a_pool_cut_short_fails_cleanly(void **state)
{
    tp t;
    skerry_error e;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(PAPER[0], PAPER[1], 129), g = pose(PAPER[2], PAPER[3], 0);
    plan_copy want, got;
    size_t cap0, need, mark;
    int kind, i;
    (void)state;
    for (kind = 0; kind < 2; kind++) {
        settings_for(&s, (skerry_roadmap_kind)kind);
        tp_open(&t);
        assert_int_equal(skerry_set_map(t.p, &stavanger.desc, &e), SKERRY_OK);
        assert_int_equal(skerry_plan(t.p, &a, &g, &s, &r, &in), SKERRY_OK);
        want = copy_plan(SKERRY_OK, &r, &in);
        cap0 = t.p->arena.cap;
        mark = t.p->map_mark;
        need = in.memory_bytes - sizeof(skerry_planner);   /* arena high-water */
        assert_true(need > mark && need <= cap0);
        for (i = 0; i < 16; i++) {
            t.p->arena.cap = mark + (need - mark) * (size_t)i / 16;
            memset(&r, 0, sizeof r);
            check_failed_plan(&t, skerry_plan(t.p, &a, &g, &s, &r, &in), &r, &in, -i);
        }
        t.p->arena.cap = need - 1;
        check_failed_plan(&t, skerry_plan(t.p, &a, &g, &s, &r, &in), &r, &in, -16);
        t.p->arena.cap = need;
        assert_int_equal(skerry_plan(t.p, &a, &g, &s, &r, &in), SKERRY_OK);
        got = copy_plan(SKERRY_OK, &r, &in);
        assert_true(same_plan(&got, &want));
        free_plan(&got);
        t.p->arena.cap = cap0;
        free_plan(&want);
        tp_close(&t);
    }
}

/* ---- map loading ---------------------------------------------------------------- */
static void check_failed_load(const tp *t, skerry_status st, const skerry_error *e,
                              const char *src, long k)
{
    skerry_map_info mi;
    skerry_result r;
    skerry_info in;
    skerry_settings s;
    skerry_pose a = pose(0, 0, 0);
    if (st != SKERRY_E_NOMEM && st != SKERRY_E_CAPACITY)
        print_error("allocation %ld: status %d: %s\n", k, (int)st, e->msg);
    settings_for(&s, SKERRY_ROADMAP_VORONOI);
    assert_true(st == SKERRY_E_NOMEM || st == SKERRY_E_CAPACITY);
    assert_int_equal(e->status, st);
    assert_non_null(strstr(e->msg, src));
    assert_int_equal(skerry_get_map_info(t->p, &mi), SKERRY_E_NOMAP);   /* no half map */
    assert_int_equal(skerry_plan(t->p, &a, &a, &s, &r, &in), SKERRY_E_NOMAP);
}

static void same_map(const skerry_planner *p, const skerry_planner *q)
{
    skerry_map_desc a, b;
    int i;
    assert_int_equal(skerry_get_map(p, &a), SKERRY_OK);
    assert_int_equal(skerry_get_map(q, &b), SKERRY_OK);
    assert_int_equal(a.npts, b.npts);
    assert_int_equal(a.nrings, b.nrings);
    assert_memory_equal(a.pts, b.pts, sizeof *a.pts * (size_t)a.npts);
    for (i = 0; i < a.nrings; i++) {
        assert_int_equal(a.rings[i].kind, b.rings[i].kind);
        assert_int_equal(a.rings[i].first, b.rings[i].first);
        assert_int_equal(a.rings[i].count, b.rings[i].count);
    }
    assert_int_equal(p->map_mark, q->map_mark);
}

static void real_map_load_survives_every_allocation_failure(void **state)
{
    tp ref, t;
    skerry_error e;
    skerry_status st = SKERRY_E_NOMEM;
    long k, total;
    (void)state;
    tp_open(&ref);
    assert_int_equal(skerry_set_map(ref.p, &stavanger.desc, &e), SKERRY_OK);
    total = ref.p->arena.allocs;
    assert_true(total > 5);
    tp_open(&t);
    for (k = 1; k <= total + 1; k++) {
        t.p->arena.fail_at = k;
        st = skerry_set_map(t.p, &stavanger.desc, &e);
        if (st == SKERRY_OK) break;
        check_failed_load(&t, st, &e, STAVANGER, k);
    }
    assert_int_equal(st, SKERRY_OK);
    assert_int_equal(k, total + 1);
    same_map(t.p, ref.p);
    /* exhaustion: the pool cut short of the map region */
    {
        size_t cap0 = t.p->arena.cap, need = t.p->arena.high;
        int i;
        t.p->arena.fail_at = 0;
        for (i = 0; i < 8; i++) {
            t.p->arena.cap = need * (size_t)i / 8;
            check_failed_load(&t, skerry_set_map(t.p, &stavanger.desc, &e), &e, STAVANGER, -i);
        }
        t.p->arena.cap = need;
        assert_int_equal(skerry_set_map(t.p, &stavanger.desc, &e), SKERRY_OK);
        same_map(t.p, ref.p);
        t.p->arena.cap = cap0;
    }
    tp_close(&t);
    tp_close(&ref);
    print_message("stavanger map load: %ld allocations, each failed once\n", total);
}

static const char text_map[] =
    "skerry-map 1\n"
    "origin 59.0 5.0\n"
    "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
    "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n"
    "land 4\n1300 1300\n1900 1300\n1900 1900\n1300 1900\n"
    "hole 4\n1450 1450\n1750 1450\n1750 1750\n1450 1750\n"
    "land 3\n100 1700\n300 1700\n300 1900\n";

static void text_map_load_and_plan_survive_every_allocation_failure(void **state)
{
    tp ref, t;
    skerry_error e;
    skerry_status st = SKERRY_E_NOMEM;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 30), g = pose(1800, 1100, 0);
    long k, total;
    int kind;
    (void)state;
    tp_open(&ref);
    assert_int_equal(skerry_load_map_text(ref.p, text_map, sizeof text_map - 1, "t.map", &e),
                     SKERRY_OK);
    total = ref.p->arena.allocs;
    tp_open(&t);
    for (k = 1; k <= total + 1; k++) {
        t.p->arena.fail_at = k;
        st = skerry_load_map_text(t.p, text_map, sizeof text_map - 1, "t.map", &e);
        if (st == SKERRY_OK) break;
        check_failed_load(&t, st, &e, "t.map", k);
    }
    assert_int_equal(st, SKERRY_OK);
    assert_int_equal(k, total + 1);
    same_map(t.p, ref.p);
    /* both roadmaps, steps 1 and 2, on the small map: every k */
    for (kind = 0; kind < 2; kind++) {
        int steps;
        for (steps = 1; steps <= 2; steps++) {
            plan_copy want, got;
            settings_for(&s, (skerry_roadmap_kind)kind);
            s.dd_m = 50.0;
            s.steps = steps;
            ref.p->arena.fail_at = 0;
            assert_int_equal(skerry_plan(ref.p, &a, &g, &s, &r, &in), SKERRY_OK);
            total = ref.p->arena.allocs;
            want = copy_plan(SKERRY_OK, &r, &in);
            for (k = 1; k <= total + 1; k++) {
                t.p->arena.fail_at = k;
                memset(&r, 0, sizeof r);
                st = skerry_plan(t.p, &a, &g, &s, &r, &in);
                if (st == SKERRY_OK) break;
                check_failed_plan(&t, st, &r, &in, k);
            }
            assert_int_equal(st, SKERRY_OK);
            assert_int_equal(k, total + 1);
            got = copy_plan(st, &r, &in);
            assert_true(same_plan(&got, &want));
            free_plan(&got);
            free_plan(&want);
        }
    }
    tp_close(&t);
    tp_close(&ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(real_map_load_survives_every_allocation_failure),
        cmocka_unit_test(text_map_load_and_plan_survive_every_allocation_failure),
        cmocka_unit_test(steps2_voronoi_plan_survives_every_allocation_failure),
        cmocka_unit_test(steps2_grid_plan_survives_every_allocation_failure),
        cmocka_unit_test(steps2_plan_in_a_pool_cut_short_fails_cleanly),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
