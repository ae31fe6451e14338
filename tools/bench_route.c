#define _POSIX_C_SOURCE 199309L
/* bench_route: how close step 1 + the refinement come to the exact shortest route.
 *
 * For every scenario of every map in maps/scenarios.json (the clean maps), at two
 * hull clearances, 15.56 m (the reference point keeps 20 m: r_hull of the Telemetron
 * footprint is 4.44 m) and the default 20 m (24.44 m), as the planner does it: Voronoi
 * roadmap dd = 100 m at the reference-point clearance c_eff = clearance + r_hull, then
 * each step-1 search (plain A*, and the any-angle search), then the refinement
 * (sk_refine, defaults); lengths over the exact clearance-aware shortest path for
 * c_eff (tests/support/oracle.c, compiled in here). Per route: A* / exact, the
 * search's path / exact and refined / exact for each search; per search the max and
 * median of refined / exact (targets: <= 1.01 on every route, <= 1.003 median).
 *
 * Times (medians, interleaved A, B, A, B ...): step 1 (roadmap + search) and step 2
 * (refinement + warm start) on the headline (stavanger_north "paper", default
 * clearance), step 1 on Frøya rand00 (default clearance). Targets: headline step 1 <=
 * 5 ms, step 2 <= 2 ms, Frøya step 1 <= 50 ms (for the default search).
 *
 *   bench_route [--quick]     --quick: the first clearance only, no timing
 *
 * Run from the project root. Exit status 1 on errors (a step failing, a clearance
 * violated); a missed target is printed as MISSED. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "geojson.h"
#include "scenarios.h"
#include "map.h"
#include "edge_index.h"
#include "roadmap.h"
#include "refine.h"
#include "warmstart.h"
#include "vessel.h"
#include "../tests/support/oracle.c"
#include "bench_util.h"

#define SCEN_FILE "maps/scenarios.json"
#define POOL_BYTES ((size_t)512 << 20)
#define MAXSCEN 64
#define MAXROUTES 256
#define NSEARCH 2
#define TIME_RUNS 15

static const char *map_files[] = {
    "maps/stavanger_north_osm_clean.geojson",
    "maps/stockholm_vaxholm_osm_clean.geojson",
    "maps/froya_skerries_osm_clean.geojson",
};
static const char *search_name[NSEARCH] = { "astar", "theta" };

typedef struct loaded {
    geojson_map gj;
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    size_t mark;
} loaded;

static int load(loaded *L, const char *path, unsigned char *pool)
{
    skerry_error e;
    scen_t sc;
    char names[1][64], err[256];
    int count = 0;
    geojson_options go;
    memset(L, 0, sizeof *L);
    memset(&go, 0, sizeof go);
    if (scen_list(SCEN_FILE, path, names, 1, &count, err, sizeof err) != 0 || count < 1 ||
        scen_find(SCEN_FILE, path, names[0], &sc, err, sizeof err) != 0) {
        fprintf(stderr, "bench_route: %s\n", err);
        return 0;
    }
    go.has_origin = sc.has_origin; go.lat0_deg = sc.lat0_deg; go.lon0_deg = sc.lon0_deg;
    if (geojson_load_file(path, &go, &L->gj, &e) != SKERRY_OK) {
        fprintf(stderr, "bench_route: %s\n", e.msg);
        return 0;
    }
    sk_arena_init(&L->a, pool, POOL_BYTES);
    if (sk_map_build(&L->m, &L->a, &L->gj.desc, &e) != SKERRY_OK ||
        sk_edge_index_build(&L->ix, &L->m, &L->a) != SKERRY_OK ||
        sk_edge_index_build_sides(&L->ix, &L->a) != SKERRY_OK) {
        fprintf(stderr, "bench_route: %s: map or index build failed: %s\n", path, e.msg);
        return 0;
    }
    L->mark = sk_arena_mark(&L->a);
    return 1;
}

/* step 1 with search k: roadmap + search; path points in the arena */
static skerry_status step1(loaded *L, sk_vec2 s, sk_vec2 g, double c, int k, sk_vec2 **pts,
                           int *np, double *len)
{
    sk_roadmap rm;
    sk_roadmap_params prm;
    int *idx = NULL, n = 0, j;
    skerry_status st;
    memset(&prm, 0, sizeof prm);
    prm.dd_m = 100.0; prm.clearance_m = c; prm.start = s; prm.goal = g;
    prm.max_nodes = 400000; prm.max_generators = 400000;
    st = sk_roadmap_voronoi(&rm, &L->ix, &prm, &L->a);
    if (st != SKERRY_OK) return st;
    if (k == 0) st = sk_astar(&rm, rm.start_node, rm.goal_node, &L->a, &idx, &n, len);
    else st = sk_theta(&rm, rm.start_node, rm.goal_node, &L->ix, c, &L->a, &idx, &n, len);
    if (st != SKERRY_OK) return st;
    *pts = SK_NEW(&L->a, sk_vec2, n);
    if (!*pts) return SKERRY_E_NOMEM;
    for (j = 0; j < n; j++) (*pts)[j] = rm.node[idx[j]];
    *np = n;
    return SKERRY_OK;
}

static skerry_status step2(loaded *L, const sk_vec2 *pts, int n, double c,
                           const skerry_vessel_params *vp, sk_refine_result *rr)
{
    sk_refine_params rp;
    sk_ws_params wp;
    sk_warmstart ws;
    skerry_status st;
    sk_refine_params_default(&rp, c);
    st = sk_refine(pts, n, &L->ix, &rp, &L->a, rr);
    if (st != SKERRY_OK) return st;
    if (!vp) return SKERRY_OK;
    sk_ws_params_default(&wp, vp, c);
    return sk_warmstart_build(rr->pt, rr->n, &L->ix, &wp, &L->a, &ws);
}

/* median step-1 and step-2 times of each search on one route, interleaved */
static int time_route(loaded *L, sk_vec2 s, sk_vec2 g, double c,
                      const skerry_vessel_params *vp, double *t1, double *t2)
{
    double tt1[NSEARCH][TIME_RUNS], tt2[NSEARCH][TIME_RUNS];
    int r, k;
    for (r = 0; r < TIME_RUNS; r++) {
        for (k = 0; k < NSEARCH; k++) {
            sk_vec2 *pts;
            int np;
            double len, t;
            sk_refine_result rr;
            sk_arena_reset(&L->a, L->mark);
            t = bench_now_ms();
            if (step1(L, s, g, c, k, &pts, &np, &len) != SKERRY_OK) return 0;
            tt1[k][r] = bench_now_ms() - t;
            t = bench_now_ms();
            if (step2(L, pts, np, c, vp, &rr) != SKERRY_OK) return 0;
            tt2[k][r] = bench_now_ms() - t;
        }
    }
    for (k = 0; k < NSEARCH; k++) {
        t1[k] = bench_median(tt1[k], TIME_RUNS);
        t2[k] = bench_median(tt2[k], TIME_RUNS);
    }
    return 1;
}

int main(int argc, char **argv)
{
    static const double hull_cl[2] = { 15.56, 20.0 };
    static double ratio[2][NSEARCH][MAXROUTES];
    static char names[MAXSCEN][64];
    unsigned char *pool = malloc(POOL_BYTES);
    skerry_vessel_params vp;
    double r_hull;
    int quick = argc > 1 && !strcmp(argv[1], "--quick");
    int ncl = quick ? 1 : 2, ci, mi, fails = 0, nroute[2] = { 0, 0 };
    double head_t1[NSEARCH] = { -1, -1 }, head_t2[NSEARCH] = { -1, -1 };
    double froya_t1[NSEARCH] = { -1, -1 }, froya_t2[NSEARCH];

    if (!pool) return 1;
    skerry_vessel_telemetron(&vp);
    r_hull = 0.5 * sqrt(vp.length_m * vp.length_m + vp.beam_m * vp.beam_m);
    printf("bench_route: r_hull %.3f m; Voronoi dd 100 m; searches:", r_hull);
    for (mi = 0; mi < NSEARCH; mi++) printf(" %s", search_name[mi]);
    printf("\n");
    for (mi = 0; mi < (int)(sizeof map_files / sizeof *map_files); mi++) {
        loaded L;
        int count = 0, i;
        char err[256];
        if (!load(&L, map_files[mi], pool)) return 1;
        if (scen_list(SCEN_FILE, map_files[mi], names, MAXSCEN, &count, err, sizeof err) != 0) {
            fprintf(stderr, "bench_route: %s\n", err);
            return 1;
        }
        if (count > MAXSCEN) count = MAXSCEN;
        for (ci = 0; ci < ncl; ci++) {
            double c = hull_cl[ci] + r_hull, t = bench_now_ms();
            sk_oracle *o = sk_oracle_new(&L.m, c);
            if (!o) { fprintf(stderr, "bench_route: oracle: out of memory\n"); return 1; }
            printf("\n%s, clearance %.2f m (reference point %.2f m): %d vertices; oracle %d "
                   "circles, %d tangents, %.0f ms\n", map_files[mi], hull_cl[ci], c, L.m.nv,
                   sk_oracle_circles(o), sk_oracle_tangents(o), bench_now_ms() - t);
            printf("%-8s %9s", "scen", "exact_m");
            for (i = 0; i < NSEARCH; i++) printf("  %5s/ex ref/ex  ", search_name[i]);
            printf("\n");
            for (i = 0; i < count; i++) {
                scen_t sc;
                sk_vec2 s, g;
                double Lo;
                int k;
                if (scen_find(SCEN_FILE, map_files[mi], names[i], &sc, err, sizeof err) != 0) {
                    fprintf(stderr, "bench_route: %s\n", err);
                    return 1;
                }
                s = sk_v2(sc.start_north_m, sc.start_east_m);
                g = sk_v2(sc.goal_north_m, sc.goal_east_m);
                Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
                printf("%-8s %9.1f", names[i], Lo);
                for (k = 0; k < NSEARCH; k++) {
                    sk_vec2 *pts;
                    int np;
                    double len, clr;
                    sk_refine_result rr;
                    skerry_status st;
                    sk_arena_reset(&L.a, L.mark);
                    st = step1(&L, s, g, c, k, &pts, &np, &len);
                    if (st == SKERRY_OK) st = step2(&L, pts, np, c, NULL, &rr);
                    if (st != SKERRY_OK || !(Lo > 0.0)) {
                        printf("  %s failed (status %d, exact %.1f)", search_name[k], st, Lo);
                        fails++;
                        continue;
                    }
                    clr = sk_oracle_polyline_clearance(&L.m, rr.pt, rr.n);
                    if (clr < c * (1.0 - 1e-9)) {
                        printf("  CLEARANCE VIOLATED %.3f", clr);
                        fails++;
                    }
                    ratio[ci][k][nroute[ci]] = rr.length_m / Lo;
                    printf("  %8.4f %8.5f%s", len / Lo, rr.length_m / Lo,
                           rr.length_m / Lo > 1.01 ? "*" : " ");
                }
                printf("\n");
                if (nroute[ci] < MAXROUTES - 1) nroute[ci]++;
            }
            sk_oracle_free(o);
            if (!quick && ci == 1 && mi == 0) {
                scen_t sc;
                if (scen_find(SCEN_FILE, map_files[mi], "paper", &sc, err, sizeof err) == 0 &&
                    !time_route(&L, sk_v2(sc.start_north_m, sc.start_east_m),
                                sk_v2(sc.goal_north_m, sc.goal_east_m), c, &vp, head_t1, head_t2))
                    fails++;
            }
            if (!quick && ci == 1 && mi == 2) {
                scen_t sc;
                if (scen_find(SCEN_FILE, map_files[mi], "rand00", &sc, err, sizeof err) == 0 &&
                    !time_route(&L, sk_v2(sc.start_north_m, sc.start_east_m),
                                sk_v2(sc.goal_north_m, sc.goal_east_m), c, &vp, froya_t1, froya_t2))
                    fails++;
            }
        }
        geojson_free(&L.gj);
    }
    printf("\nrefined / exact over every route (target: max <= 1.01, median <= 1.003):\n");
    for (ci = 0; ci < ncl; ci++) {
        int k;
        for (k = 0; k < NSEARCH; k++) {
            double v[MAXROUTES], mx = 0.0, med;
            int j, over = 0;
            for (j = 0; j < nroute[ci]; j++) {
                v[j] = ratio[ci][k][j];
                if (v[j] > mx) mx = v[j];
                if (v[j] > 1.01) over++;
            }
            med = nroute[ci] ? bench_median(v, nroute[ci]) : -1.0;
            printf("  clearance %5.2f m, %-5s: %d routes, max %.5f, median %.5f, %d above 1.01: %s\n",
                   hull_cl[ci], search_name[k], nroute[ci], mx, med, over,
                   mx <= 1.01 && med <= 1.003 ? "met" : "MISSED");
        }
    }
    if (!quick) {
        int k;
        printf("\ntimes (medians of %d, interleaved), default clearance:\n", TIME_RUNS);
        for (k = 0; k < NSEARCH; k++)
            printf("  %-5s: headline step 1 %.3f ms (<= 5 %s), step 2 %.3f ms (<= 2 %s); "
                   "Frøya rand00 step 1 %.3f ms (<= 50 %s)\n", search_name[k],
                   head_t1[k], head_t1[k] >= 0 && head_t1[k] <= 5.0 ? "met" : "MISSED",
                   head_t2[k], head_t2[k] >= 0 && head_t2[k] <= 2.0 ? "met" : "MISSED",
                   froya_t1[k], froya_t1[k] >= 0 && froya_t1[k] <= 50.0 ? "met" : "MISSED");
    }
    free(pool);
    return fails ? 1 : 0;
}
