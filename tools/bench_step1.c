/* SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 199309L
/* bench_step1: step 1 (roadmap + A*) on the real maps.
 *
 *   stavanger_north (clean), scenario "paper", clearance from maps/scenarios.json:
 *     R1 Voronoi dd = 100 m (default arc-length generators, and the vertex rule),
 *     R2 grid 50 m, R3 grid 270 m; whether the A* path goes through the paper
 *     scenario's narrow passage (crosses the 151 m gate between its shores, see
 *     tests/test_voronoi.c)
 *   froya_skerries (clean, and raw when it loads), scenario rand00: Voronoi dd = 100 m
 *   every scenario of every clean map, both placements: how many get a route, the
 *   summed path length, mean step-1 CPU time
 *
 * For each: generators, nodes, edges, roadmap build ms (generators + Delaunay +
 * pruning + start/goal connection, or the grid), A* ms, total, path length; times are
 * medians of RUNS runs. Map loading, validation and the edge index are not step 1
 * (they happen once per map) and are reported separately.
 * Targets: stavanger Voronoi dd = 100 step 1 <= 10 ms; froya (21k vertices) <= 150 ms.
 * Run from the project root (make bench). Exit status 1 only on errors; a missed
 * target is printed as MISSED. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>
#include "geojson.h"
#include "scenarios.h"
#include "map.h"
#include "edge_index.h"
#include "roadmap.h"
#include "bench_util.h"

#define SCEN_FILE "maps/scenarios.json"
#define RUNS 5           /* the brief asks for the median of 5 */
#define POOL_BYTES ((size_t)512 << 20)

typedef struct loaded {
    geojson_map gj;
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    size_t mark;
    double load_ms, build_ms, index_ms;
} loaded;

static unsigned char *pool;

static int load(loaded *L, const char *path)
{
    skerry_error err;
    double t0 = bench_now_ms(), t1, t2;
    skerry_status st;
    memset(L, 0, sizeof *L);
    st = geojson_load_file(path, NULL, &L->gj, &err);
    if (st != SKERRY_OK) { printf("  %s: does not load: %s\n", path, err.msg); return 0; }
    t1 = bench_now_ms();
    sk_arena_init(&L->a, pool, POOL_BYTES);
    st = sk_map_build(&L->m, &L->a, &L->gj.desc, &err);
    if (st != SKERRY_OK) {
        printf("  %s: map rejected: %s\n", path, err.msg);
        geojson_free(&L->gj);
        return 0;
    }
    t2 = bench_now_ms();
    st = sk_edge_index_build(&L->ix, &L->m, &L->a);
    if (st == SKERRY_OK) st = sk_edge_index_build_sides(&L->ix, &L->a);  /* as skerry_set_map */
    if (st != SKERRY_OK) {
        printf("  %s: edge index failed: %s\n", path, skerry_status_str(st));
        geojson_free(&L->gj);
        return 0;
    }
    L->load_ms = t1 - t0;
    L->build_ms = t2 - t1;
    L->index_ms = bench_now_ms() - t2;
    L->mark = sk_arena_mark(&L->a);
    printf("  %s: %d vertices, %d rings; GeoJSON %.1f ms, map build %.1f ms, edge index %.1f ms\n",
           path, L->m.nv, L->m.nring, L->load_ms, L->build_ms, L->index_ms);
    return 1;
}

/* the paper scenario's narrow passage: shore points 151 m apart (tests/test_voronoi.c) */
static const sk_vec2 GATE1 = { 2161.7, -1811.1 }, GATE2 = { 2312.2, -1825.7 };

static double orient(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

static int crosses_gate(sk_vec2 a, sk_vec2 b)
{
    double o1 = orient(a, b, GATE1), o2 = orient(a, b, GATE2);
    double o3 = orient(GATE1, GATE2, a), o4 = orient(GATE1, GATE2, b);
    return ((o1 > 0) != (o2 > 0)) && o1 != 0 && o2 != 0 && ((o3 > 0) != (o4 > 0)) && o3 != 0 &&
           o4 != 0;
}

/* returns the total step-1 median in ms, or -1 on error; *passage (if given) = number
   of times the A* path crosses the passage gate. placement: NULL = default. */
static double run(loaded *L, const char *label, int grid, double dd, const scen_t *sc,
                  double *cpu, const sk_voronoi_opts *placement, int *passage)
{
    double tb[RUNS], ta[RUNS], tt[RUNS], tc[RUNS], len = 0.0;
    sk_roadmap rm;
    sk_roadmap_params p;
    int r, np = 0;
    size_t high = 0;
    memset(&rm, 0, sizeof rm);
    p.dd_m = dd;
    p.clearance_m = sc->clearance_m > 0.0 ? sc->clearance_m : 20.0;
    p.start = sk_v2(sc->start_north_m, sc->start_east_m);
    p.goal = sk_v2(sc->goal_north_m, sc->goal_east_m);
    p.max_nodes = 1 << 22;
    p.max_generators = 1 << 22;
    for (r = 0; r < RUNS; r++) {
        int *path;
        double t0, t1, t2, c0;
        skerry_status st;
        sk_arena_reset(&L->a, L->mark);
        L->a.high = L->a.used;
        c0 = bench_cpu_ms();
        t0 = bench_now_ms();
        st = grid ? sk_roadmap_grid(&rm, &L->ix, &p, &L->a)
                  : sk_roadmap_voronoi_ex(&rm, &L->ix, &p, placement, &L->a);
        t1 = bench_now_ms();
        if (st != SKERRY_OK) {
            printf("  %-28s roadmap failed: %s%s%s\n", label, skerry_status_str(st),
                   rm.capacity_limit ? " " : "", skerry_limit_name(rm.capacity_limit));
            return -1.0;
        }
        st = sk_astar(&rm, rm.start_node, rm.goal_node, &L->a, &path, &np, &len);
        t2 = bench_now_ms();
        if (st != SKERRY_OK) {
            printf("  %-28s A* failed: %s\n", label, skerry_status_str(st));
            return -1.0;
        }
        tb[r] = t1 - t0;
        ta[r] = t2 - t1;
        tt[r] = t2 - t0;
        tc[r] = bench_cpu_ms() - c0;
        high = L->a.high - L->mark;
        if (passage) {
            int k;
            *passage = 0;
            for (k = 0; k + 1 < np; k++)
                *passage += crosses_gate(rm.node[path[k]], rm.node[path[k + 1]]);
        }
    }
    printf("  %-28s %7d %7d %7d %9.2f %8.3f %9.2f %8.2f %9.1f %8.1f%s\n", label, rm.generators,
           rm.nn - 2, rm.nhalf / 2, bench_median(tb, RUNS), bench_median(ta, RUNS), bench_median(tt, RUNS),
           bench_median(tc, RUNS), len, (double)high / 1048576.0,
           passage ? (*passage == 1 ? "  through the passage" : "  NOT through the passage") : "");
    *cpu = bench_median(tc, RUNS);
    return bench_median(tt, RUNS);
}

/* every scenario of the map: routed count, summed length, mean CPU ms; 1 on error */
static int sweep(loaded *L, const char *mapkey, const char *label, const sk_voronoi_opts *o)
{
    static char names[64][64];
    char err[256];
    int cnt = 0, i, ok = 0;
    double sum = 0.0, cpu = 0.0;
    if (scen_list(SCEN_FILE, mapkey, names, 64, &cnt, err, sizeof err) != 0) {
        printf("  scenarios: %s\n", err);
        return 1;
    }
    if (cnt > 64) cnt = 64;
    for (i = 0; i < cnt; i++) {
        scen_t sc;
        sk_roadmap rm;
        sk_roadmap_params p;
        int *path, np;
        double len, c0;
        skerry_status st;
        if (scen_find(SCEN_FILE, mapkey, names[i], &sc, err, sizeof err) != 0) {
            printf("  scenarios: %s\n", err);
            return 1;
        }
        memset(&p, 0, sizeof p);
        p.dd_m = 100.0;
        p.clearance_m = sc.clearance_m > 0.0 ? sc.clearance_m : 20.0;
        p.start = sk_v2(sc.start_north_m, sc.start_east_m);
        p.goal = sk_v2(sc.goal_north_m, sc.goal_east_m);
        p.max_nodes = 1 << 22;
        p.max_generators = 1 << 22;
        sk_arena_reset(&L->a, L->mark);
        c0 = bench_cpu_ms();
        st = sk_roadmap_voronoi_ex(&rm, &L->ix, &p, o, &L->a);
        if (st == SKERRY_OK) st = sk_astar(&rm, rm.start_node, rm.goal_node, &L->a, &path, &np, &len);
        cpu += bench_cpu_ms() - c0;
        if (st == SKERRY_OK) { ok++; sum += len; }
        else printf("  %s %s %s: %s\n", mapkey, label, names[i], skerry_status_str(st));
    }
    printf("  %-18s %-22s routed %2d/%2d, summed path %9.0f m, mean step-1 cpu %6.2f ms\n", mapkey,
           label, ok, cnt, sum, cnt ? cpu / cnt : 0.0);
    return ok == cnt ? 0 : 1;
}

static void header(void)
{
    printf("  %-28s %7s %7s %7s %9s %8s %9s %8s %9s %8s\n", "roadmap", "gens", "nodes", "edges",
           "build ms", "A* ms", "step1 ms", "cpu ms", "path m", "pool MB");
}

static int target(const char *what, double ms, double cpu, double limit)
{
    if (ms < 0.0) return 1;
    printf("  target %-36s wall %7.2f ms, cpu %7.2f ms <= %6.1f ms  %s\n", what, ms, cpu,
           limit, ms <= limit ? "met" : (cpu <= limit ? "MISSED on wall time (machine busy?), met on cpu" : "MISSED"));
    return 0;
}

int main(void)
{
    loaded L;
    scen_t sc;
    char err[256];
    int bad = 0;
    double t, c, c2;
    sk_voronoi_opts vertex;
    vertex.placement = SK_GEN_VERTEX;
    vertex.convex_deg = vertex.reflex_deg = 0.0;
    pool = malloc(POOL_BYTES);
    if (!pool) { fprintf(stderr, "bench_step1: out of memory\n"); return 1; }
    printf("bench_step1: step 1 (roadmap + A*), median of %d runs\n", RUNS);

    if (scen_find(SCEN_FILE, "stavanger_north", "paper", &sc, err, sizeof err) != 0) {
        printf("  scenarios: %s\n", err);
        free(pool);
        return 1;
    }
    printf("stavanger_north, scenario paper (start %.0f,%.0f goal %.0f,%.0f, clearance %.0f m)\n",
           sc.start_north_m, sc.start_east_m, sc.goal_north_m, sc.goal_east_m, sc.clearance_m);
    if (load(&L, "maps/stavanger_north_osm_clean.geojson")) {
        header();
        int pass = 0, pass_v = 0;
        t = run(&L, "R1 Voronoi dd=100", 0, 100.0, &sc, &c, NULL, &pass);
        bad |= t < 0.0;
        bad |= run(&L, "R1 Voronoi dd=100 vertex", 0, 100.0, &sc, &c2, &vertex, &pass_v) < 0.0;
        bad |= run(&L, "R2 grid 50", 1, 50.0, &sc, &c2, NULL, NULL) < 0.0;
        bad |= run(&L, "R3 grid 270", 1, 270.0, &sc, &c2, NULL, NULL) < 0.0;
        bad |= pass != 1;
        bad |= target("stavanger Voronoi dd=100 step 1", t, c, 10.0);
        geojson_free(&L.gj);
    } else bad = 1;

    if (scen_find(SCEN_FILE, "froya_skerries", "rand00", &sc, err, sizeof err) != 0) {
        printf("  scenarios: %s\n", err);
        free(pool);
        return 1;
    }
    printf("froya_skerries, scenario rand00 (start %.0f,%.0f goal %.0f,%.0f, clearance %.0f m)\n",
           sc.start_north_m, sc.start_east_m, sc.goal_north_m, sc.goal_east_m, sc.clearance_m);
    if (load(&L, "maps/froya_skerries_osm_clean.geojson")) {
        header();
        t = run(&L, "froya clean Voronoi dd=100", 0, 100.0, &sc, &c, NULL, NULL);
        bad |= t < 0.0;
        bad |= target("froya clean Voronoi dd=100 step 1", t, c, 150.0);
        geojson_free(&L.gj);
    } else bad = 1;
    if (load(&L, "maps/froya_skerries_osm.geojson")) {
        header();
        t = run(&L, "froya raw Voronoi dd=100", 0, 100.0, &sc, &c, NULL, NULL);
        if (t >= 0.0) target("froya raw Voronoi dd=100 step 1", t, c, 150.0);
        geojson_free(&L.gj);
    }
    {
        static const char *keys[] = { "stavanger_north", "stockholm_vaxholm", "froya_skerries" };
        int k;
        printf("every scenario of every clean map, Voronoi dd=100, default (arc) and vertex placement\n");
        for (k = 0; k < 3; k++) {
            char file[128];
            snprintf(file, sizeof file, "maps/%s_osm_clean.geojson", keys[k]);
            if (!load(&L, file)) { bad = 1; continue; }
            bad |= sweep(&L, keys[k], "arc (default)", NULL);
            bad |= sweep(&L, keys[k], "vertex", &vertex);
            geojson_free(&L.gj);
        }
    }
    free(pool);
    return bad ? 1 : 0;
}
