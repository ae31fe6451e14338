/* SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 199309L
/* bench_step2: step 2 (refinement + warm start) on the real Stavanger map.
 *
 *   - time of step 2 (sk_refine + sk_warmstart_build, default settings, Telemetron,
 *     clearance from maps/scenarios.json) on the headline scenario "paper": median of
 *     41 runs (target <= 5 ms);
 *   - for "paper" and rand00..rand19: lengths of the Voronoi A* path (dd = 100 m),
 *     of the line-of-sight reduction and of the refined path over the exact shortest
 *     path with the same clearance (tests/support/oracle.c, compiled in here), the
 *     brute-force clearance of the refined path and of the sampled warm start, and
 *     the step-2 time (median of 11) (target: refined <= 1.03 x exact).
 * --fingerprint: also a line per scenario with the refined length, warm-start cost and
 *   a hash of the refined path and the warm-start grid (to check speed-ups change
 *   nothing).
 * Run from the project root (make bench). Exit status 1 only on errors, not on a
 * missed target (the table says "MISSED"). */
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
#include "refine.h"
#include "warmstart.h"
#include "vessel.h"
/* the exact-shortest-path oracle of the tests, compiled into this program */
#include "../tests/support/oracle.c"
#include "bench_util.h"

#define MAP_FILE "maps/stavanger_north_osm_clean.geojson"
#define SCEN_FILE "maps/scenarios.json"
#define HEAD_RUNS 41
#define SCEN_RUNS 11

typedef struct step2_out {
    sk_refine_result rr;
    sk_warmstart ws;
    skerry_status st_ref, st_ws;
} step2_out;

static void run_step2(const sk_vec2 *path, int n, sk_edge_index *ix, double c,
                      const skerry_vessel_params *vp, sk_arena *a, step2_out *o)
{
    sk_refine_params rp;
    sk_ws_params wp;
    sk_refine_params_default(&rp, c);
    o->st_ref = sk_refine(path, n, ix, &rp, a, &o->rr);
    o->st_ws = SKERRY_E_ARG;
    if (o->st_ref != SKERRY_OK) return;
    sk_ws_params_default(&wp, vp, c);
    o->st_ws = sk_warmstart_build(o->rr.pt, o->rr.n, ix, &wp, a, &o->ws);
}

/* FNV-1a over the bytes of n doubles: a fingerprint of results that must stay
   bit-identical across speed-ups (printed with --fingerprint) */
static unsigned long long fnv_doubles(unsigned long long h, const double *v, size_t n)
{
    const unsigned char *b = (const unsigned char *)v;
    size_t k;
    for (k = 0; k < n * sizeof(double); k++) { h ^= b[k]; h *= 1099511628211ULL; }
    return h;
}

/* min distance of the warm-start curve (samples every 1 m) to all edges, brute force */
static double ws_clearance(const sk_map *m, const sk_warmstart *ws)
{
    double best = 1e300;
    int k, nk = (int)ceil(ws->L_m);
    for (k = 0; k <= nk; k++) {
        sk_vec2 p;
        double d;
        sk_warmstart_at_s(ws, ws->L_m * k / (nk > 0 ? nk : 1), &p, NULL, NULL);
        d = sk_oracle_point_clearance(m, p);
        if (d < best) best = d;
    }
    return best;
}

int main(int argc, char **argv)
{
    char names[64][64], err[256];
    int count = 0, i, j, fails = 0, ratio_ok = 1, nscen;
    scen_t sc;
    geojson_options go;
    geojson_map gj;
    skerry_error e;
    size_t cap = (size_t)256 << 20, base;
    unsigned char *pool = malloc(cap);
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    sk_oracle *o;
    skerry_vessel_params vp;
    double c, t, worst = 0.0, head_ms = -1.0, sum_ratio = 0.0;
    int fp = argc > 1 && !strcmp(argv[1], "--fingerprint");
    if (!pool) return 1;
    if (scen_list(SCEN_FILE, MAP_FILE, names, 64, &count, err, sizeof err) != 0 ||
        scen_find(SCEN_FILE, MAP_FILE, names[0], &sc, err, sizeof err) != 0) {
        fprintf(stderr, "bench_step2: %s\n", err);
        return 1;
    }
    memset(&go, 0, sizeof go);
    go.has_origin = sc.has_origin; go.lat0_deg = sc.lat0_deg; go.lon0_deg = sc.lon0_deg;
    if (geojson_load_file(MAP_FILE, &go, &gj, &e) != SKERRY_OK) {
        fprintf(stderr, "bench_step2: %s\n", e.msg);
        return 1;
    }
    sk_arena_init(&a, pool, cap);
    if (sk_map_build(&m, &a, &gj.desc, &e) != SKERRY_OK ||
        sk_edge_index_build(&ix, &m, &a) != SKERRY_OK) {
        fprintf(stderr, "bench_step2: %s: map or index build failed: %s\n", MAP_FILE, e.msg);
        return 1;
    }
    base = sk_arena_mark(&a);
    c = sc.clearance_m > 0.0 ? sc.clearance_m : 20.0;
    skerry_vessel_telemetron(&vp);
    t = bench_now_ms();
    o = sk_oracle_new(&m, c);
    if (!o) { fprintf(stderr, "bench_step2: oracle: out of memory\n"); return 1; }
    printf("bench_step2: %s, %d vertices, %d rings, clearance %.1f m; oracle: %d circles, "
           "%d tangents, built in %.0f ms\n", MAP_FILE, m.nv, m.nring, c,
           sk_oracle_circles(o), sk_oracle_tangents(o), bench_now_ms() - t);
    printf("%-7s %6s %9s %7s %7s %8s %5s %5s %7s %7s %5s %8s\n", "scen", "A*pts", "exact_m",
           "A*/ex", "LOS/ex", "ref/ex", "refn", "pass", "cl_ref", "cl_ws", "arcs", "step2_ms");
    nscen = count < 64 ? count : 64;
    for (i = 0; i < nscen; i++) {
        sk_roadmap rm;
        sk_roadmap_params rpm;
        int *idx = NULL, np = 0, runs = (i == 0 || !strcmp(names[i], "paper")) ? HEAD_RUNS : SCEN_RUNS;
        double len = 0.0, Lo, times[HEAD_RUNS], med, ratio, clr, clw;
        sk_vec2 s, g, *path;
        step2_out so;
        size_t mark;
        if (scen_find(SCEN_FILE, MAP_FILE, names[i], &sc, err, sizeof err) != 0) {
            fprintf(stderr, "bench_step2: %s\n", err);
            return 1;
        }
        sk_arena_reset(&a, base);
        s = sk_v2(sc.start_north_m, sc.start_east_m);
        g = sk_v2(sc.goal_north_m, sc.goal_east_m);
        memset(&rpm, 0, sizeof rpm);
        rpm.dd_m = 100.0; rpm.clearance_m = c; rpm.start = s; rpm.goal = g;
        rpm.max_nodes = 200000; rpm.max_generators = 200000;
        if (sk_roadmap_voronoi(&rm, &ix, &rpm, &a) != SKERRY_OK ||
            sk_astar(&rm, rm.start_node, rm.goal_node, &a, &idx, &np, &len) != SKERRY_OK) {
            printf("%-7s step 1 failed\n", names[i]);
            fails++;
            continue;
        }
        path = SK_NEW(&a, sk_vec2, np);
        if (!path) return 1;
        for (j = 0; j < np; j++) path[j] = rm.node[idx[j]];
        mark = sk_arena_mark(&a);
        for (j = 0; j < runs; j++) {
            sk_arena_reset(&a, mark);
            t = bench_now_ms();
            run_step2(path, np, &ix, c, &vp, &a, &so);
            times[j] = bench_now_ms() - t;
        }
        med = bench_median(times, runs);
        if (so.st_ref != SKERRY_OK || so.st_ws != SKERRY_OK) {
            printf("%-7s step 2 failed: refine %d, warm start %d\n", names[i], so.st_ref, so.st_ws);
            fails++;
            continue;
        }
        Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
        ratio = so.rr.length_m / Lo;
        clr = sk_oracle_polyline_clearance(&m, so.rr.pt, so.rr.n);
        clw = ws_clearance(&m, &so.ws);
        if (ratio > 1.03) ratio_ok = 0;
        if (ratio > worst) worst = ratio;
        sum_ratio += ratio;
        if (!strcmp(names[i], "paper")) head_ms = med;
        printf("%-7s %6d %9.1f %7.4f %7.4f %8.5f %5d %5d %7.3f %7.3f %5d %8.3f\n", names[i], np,
               Lo, len / Lo, so.rr.length_los_m / Lo, ratio, so.rr.n, so.rr.passes, clr, clw,
               so.ws.n_arcs, med);
        if (fp) {
            unsigned long long h = 14695981039346656037ULL;
            h = fnv_doubles(h, (const double *)so.rr.pt, 2 * (size_t)so.rr.n);
            h = fnv_doubles(h, so.ws.x, 6 * ((size_t)so.ws.N + 1));
            h = fnv_doubles(h, so.ws.XN, 2 * ((size_t)so.ws.N + 1));
            printf("fp %-7s L %.17g cost %.17g U %.17g checks %ld profiles %d hash %016llx\n",
                   names[i], so.rr.length_m, so.ws.cost, so.ws.U_mps, so.rr.checks,
                   so.ws.u_profiles, h);
        }
        if (clr < c * (1.0 - 1e-9) || clw < c * (1.0 - 1e-6)) {
            printf("%-7s CLEARANCE VIOLATED\n", names[i]);
            fails++;
        }
    }
    printf("refined / exact: mean %.5f, worst %.5f over %d scenarios: target <= 1.03 %s\n",
           sum_ratio / (nscen - fails > 0 ? nscen - fails : 1), worst, nscen - fails,
           ratio_ok ? "met" : "MISSED");
    printf("step 2 on paper: median %.3f ms of %d runs: target <= 5 ms %s\n", head_ms,
           HEAD_RUNS, head_ms >= 0.0 && head_ms <= 5.0 ? "met" : "MISSED");
    sk_oracle_free(o);
    geojson_free(&gj);
    free(pool);
    return fails ? 1 : 0;
}
