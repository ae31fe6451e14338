/* SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 199309L
/* bench_route: how close step 1 + the refinement come to the exact shortest route.
 *
 * For every scenario of every map in maps/scenarios.json (the clean maps), at two
 * hull clearances, 15.56 m (the reference point keeps 20 m: r_hull of the Telemetron
 * footprint is 4.44 m) and the default 20 m (24.44 m), as the planner does it: Voronoi
 * roadmap dd = 100 m at the reference-point clearance c_eff = clearance + r_hull, then
 * each step-1 configuration, then the refinement (sk_refine, defaults); lengths over
 * the exact clearance-aware shortest path for c_eff (tests/support/oracle.c, compiled
 * in here). Configurations:
 *   astar         plain A* on the roadmap (the seed's step 1)
 *   theta         Lazy Theta* (sk_theta) on the roadmap
 *   astar+br      A* on the roadmap with bridges over its breaks (sk_roadmap_bridge)
 *   theta+br      Lazy Theta* on the bridged roadmap
 *   planner       skerry_plan steps 1-2 with the default settings (SKERRY_SEARCH_BEST
 *                 with bridges: the four candidates above, one refined per
 *                 homotopy class, on the roadmap with strait nodes), its refined
 *                 route (info refined_length_m)
 * The four configurations run on the seed's roadmap (no strait nodes), with --straits
 * on the roadmap with strait nodes (sk_voronoi_opts.straits) as the planner's.
 * Per route: search length / exact and refined / exact for each; per configuration
 * the max and median of refined / exact (targets: <= 1.01 on every route, <= 1.003
 * median). Every refined route's clearance is measured by brute force.
 *
 * Times: skerry_plan steps 1-2 through the public API (info roadmap_ms = step 1,
 * refine_ms = step 2), the seed's step 1 (plain A*, no bridges, no strait nodes), the
 * default settings and the default settings without strait nodes interleaved, medians of TIME_RUNS, on the headline (stavanger_north
 * "paper") and Frøya rand00, at the default clearance (or the one given). Targets:
 * headline step 1 <= 5 ms, step 2 <= 2 ms, Frøya step 1 <= 50 ms.
 *
 *   bench_route [--quick] [--map SUBSTRING] [--clearance M] [--bridge RADIUS_M]
 *               [--exact-cache FILE] [--straits]
 *     --quick      no timing
 *     --map        only the maps whose file name contains SUBSTRING
 *     --clearance  only this hull clearance (m) instead of 15.56 and 20
 *     --bridge     bridge radius (default SK_BRIDGE_RADIUS_DD * dd)
 *     --straits    the four configurations on the roadmap with strait nodes
 *     --exact-cache  exact lengths read from FILE (lines "map clearance scenario
 *                  length", %.17g) and the missing ones appended: the oracle is
 *                  built only for a map and clearance with a route not in FILE
 *                  (for repeated runs while the map and the oracle stay the same)
 *
 * Run from the project root. Exit status 1 on errors (a step failing, a clearance
 * violated); a missed target is printed as MISSED. The oracle is quadratic in the
 * convex vertices: Frøya's takes about a minute per clearance. */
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
#include "vessel.h"
#include "skerry_port.h"
#include "../tests/support/oracle.c"
#include "bench_util.h"

#define SCEN_FILE "maps/scenarios.json"
#define POOL_BYTES ((size_t)512 << 20)
#define MAXSCEN 64
#define MAXROUTES 256
#define NCONF 4
#define TIME_RUNS 15
#define DD_M 100.0

static const char *map_files[] = {
    "maps/stavanger_north_osm_clean.geojson",
    "maps/stockholm_vaxholm_osm_clean.geojson",
    "maps/froya_skerries_osm_clean.geojson",
};
static const char *conf_name[NCONF + 1] = { "astar", "theta", "astar+br", "theta+br", "planner" };
static const int conf_theta[NCONF] = { 0, 1, 0, 1 };
static const int conf_bridge[NCONF] = { 0, 0, 1, 1 };
static double bridge_radius = SK_BRIDGE_RADIUS_DD * DD_M;

/* ---- exact lengths cached in a file (--exact-cache) ---------------------------- */
#define MAXCACHE 1024
typedef struct cached { char map[128], scen[64]; double c, len; } cached;
static cached cache[MAXCACHE];
static int ncache;
static const char *cache_file;
static int conf_straits;

static void cache_load(void)
{
    FILE *f = fopen(cache_file, "r");
    if (!f) return;
    while (ncache < MAXCACHE &&
           fscanf(f, "%127s %lf %63s %lf", cache[ncache].map, &cache[ncache].c,
                  cache[ncache].scen, &cache[ncache].len) == 4)
        ncache++;
    fclose(f);
}

/* the cached length, or -1 */
static double cache_get(const char *map, double c, const char *scen)
{
    int i;
    for (i = 0; i < ncache; i++)
        if (!strcmp(cache[i].map, map) && !strcmp(cache[i].scen, scen) && cache[i].c == c)
            return cache[i].len;
    return -1.0;
}

static void cache_put(const char *map, double c, const char *scen, double len)
{
    FILE *f;
    if (!cache_file || ncache >= MAXCACHE) return;
    f = fopen(cache_file, "a");
    if (!f) return;
    fprintf(f, "%s %.17g %s %.17g\n", map, c, scen, len);
    fclose(f);
    snprintf(cache[ncache].map, sizeof cache[ncache].map, "%s", map);
    snprintf(cache[ncache].scen, sizeof cache[ncache].scen, "%s", scen);
    cache[ncache].c = c;
    cache[ncache].len = len;
    ncache++;
}

typedef struct loaded {
    geojson_map gj;
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    size_t mark;
} loaded;

/* The reader options of a map: the origin of its first scenario in SCEN_FILE (the
   frame the scenarios are given in). 0 and a reason in err if it has none. */
static int map_options(const char *path, geojson_options *go, char *err, size_t cap)
{
    scen_t sc;
    char names[1][64];
    int count = 0;
    memset(go, 0, sizeof *go);
    if (scen_list(SCEN_FILE, path, names, 1, &count, err, cap) != 0 || count < 1 ||
        scen_find(SCEN_FILE, path, names[0], &sc, err, cap) != 0)
        return 0;
    go->has_origin = sc.has_origin; go->lat0_deg = sc.lat0_deg; go->lon0_deg = sc.lon0_deg;
    return 1;
}

static int load(loaded *L, const char *path, unsigned char *pool)
{
    skerry_error e;
    char err[256];
    geojson_options go;
    memset(L, 0, sizeof *L);
    if (!map_options(path, &go, err, sizeof err)) {
        fprintf(stderr, "bench_route: %s\n", err);
        return 0;
    }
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

/* step 1 in configuration k: roadmap (+ bridges) + search; path points in the arena */
static skerry_status step1(loaded *L, sk_vec2 s, sk_vec2 g, double c, int k, sk_vec2 **pts,
                           int *np, double *len)
{
    sk_roadmap rm;
    sk_roadmap_params prm;
    int *idx = NULL, n = 0, j;
    skerry_status st;
    memset(&prm, 0, sizeof prm);
    prm.dd_m = DD_M; prm.clearance_m = c; prm.start = s; prm.goal = g;
    prm.max_nodes = 400000; prm.max_generators = 400000;
    {
        sk_voronoi_opts vo;
        sk_voronoi_opts_default(&vo);
        vo.straits = conf_straits;
        st = sk_roadmap_voronoi_ex(&rm, &L->ix, &prm, &vo, &L->a);
    }
    if (st != SKERRY_OK) return st;
    if (conf_bridge[k]) {
        st = sk_roadmap_bridge(&rm, &L->ix, c, bridge_radius, SK_BRIDGE_PER_NODE, &L->a, NULL);
        if (st != SKERRY_OK) return st;
    }
    if (!conf_theta[k]) st = sk_astar(&rm, rm.start_node, rm.goal_node, &L->a, &idx, &n, len);
    else st = sk_theta(&rm, rm.start_node, rm.goal_node, &L->ix, c, &L->a, &idx, &n, len);
    if (st != SKERRY_OK) return st;
    *pts = SK_NEW(&L->a, sk_vec2, n);
    if (!*pts) return SKERRY_E_NOMEM;
    for (j = 0; j < n; j++) (*pts)[j] = rm.node[idx[j]];
    *np = n;
    return SKERRY_OK;
}

/* step 2a as the planner does it: the refinement with default parameters */
static skerry_status refine(loaded *L, const sk_vec2 *pts, int n, double c,
                            sk_refine_result *rr)
{
    sk_refine_params rp;
    sk_refine_params_default(&rp, c);
    return sk_refine(pts, n, &L->ix, &rp, &L->a, rr);
}

/* ---- timing through the public API ------------------------------------------------
   Steps 1-2 of skerry_plan (info->roadmap_ms, info->refine_ms) with the seed's step 1
   (plain A*, no bridges) and with the default settings (SKERRY_SEARCH_BEST, bridges),
   interleaved seed, default, seed, ... TIME_RUNS times; medians. */
#define NTIME 3
static const char *time_name[NTIME] = { "seed (astar, no bridges)", "default (best, bridges)",
                                        "default without straits" };

static int time_api(const char *file, const char *scen, double hull_cl, double *t1,
                    double *t2, double *t3, int *cand)
{
    skerry_limits lim;
    skerry_port port;
    skerry_planner *p;
    skerry_error err;
    geojson_map gm;
    geojson_options go;
    scen_t sc;
    char emsg[256];
    void *buf;
    size_t size;
    double v1[NTIME][TIME_RUNS], v2[NTIME][TIME_RUNS], v3[NTIME][TIME_RUNS];
    int r, k, ok = 1;
    if (scen_find(SCEN_FILE, file, scen, &sc, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_route: %s\n", emsg);
        return 0;
    }
    skerry_limits_default(&lim);
    size = skerry_memsize(&lim);
    buf = malloc(size);
    if (!buf) return 0;
    skerry_port_posix(&port, SKERRY_LOG_ERROR);
    memset(&go, 0, sizeof go);
    go.has_origin = sc.has_origin; go.lat0_deg = sc.lat0_deg; go.lon0_deg = sc.lon0_deg;
    if (skerry_create(&lim, buf, size, &port, &p) != SKERRY_OK ||
        geojson_load_file(file, &go, &gm, &err) != SKERRY_OK) {
        free(buf);
        return 0;
    }
    if (skerry_set_map(p, &gm.desc, &err) != SKERRY_OK) ok = 0;
    for (r = 0; r < TIME_RUNS && ok; r++) {
        for (k = 0; k < NTIME && ok; k++) {
            skerry_settings s;
            skerry_pose a, g;
            skerry_result res;
            skerry_info info;
            skerry_settings_default(&s);
            s.clearance_m = hull_cl;
            s.steps = 2;
            if (k == 0) {
                s.search = SKERRY_SEARCH_ASTAR;
                s.roadmap_bridges = 0;
                s.roadmap_straits = 0;
            }
            if (k == 2) s.roadmap_straits = 0;
            memset(&a, 0, sizeof a);
            memset(&g, 0, sizeof g);
            a.north_m = sc.start_north_m; a.east_m = sc.start_east_m;
            a.psi_rad = sc.start_heading_deg * 3.14159265358979323846 / 180.0;
            g.north_m = sc.goal_north_m; g.east_m = sc.goal_east_m;
            v3[k][r] = bench_cpu_ms();
            if (skerry_plan(p, &a, &g, &s, &res, &info) != SKERRY_OK) {
                fprintf(stderr, "bench_route: %s %s: plan failed: %s\n", file, scen,
                        info.status_text);
                ok = 0;
                break;
            }
            v3[k][r] = bench_cpu_ms() - v3[k][r];
            v1[k][r] = info.roadmap_ms;
            v2[k][r] = info.refine_ms;
            cand[k] = info.search_candidates;
        }
    }
    for (k = 0; k < NTIME && ok; k++) {
        t1[k] = bench_median(v1[k], TIME_RUNS);
        t2[k] = bench_median(v2[k], TIME_RUNS);
        t3[k] = bench_median(v3[k], TIME_RUNS);
    }
    geojson_free(&gm);
    free(buf);
    return ok;
}

/* a planner with the default limits on one map, for the "planner" column */
typedef struct api_t {
    skerry_planner *p;
    skerry_port port;
    geojson_map gm;
    void *buf;
} api_t;

static int api_open(api_t *A, const char *file)
{
    skerry_limits lim;
    skerry_error err;
    geojson_options go;
    char emsg[256];
    size_t size;
    memset(A, 0, sizeof *A);
    if (!map_options(file, &go, emsg, sizeof emsg)) return 0;
    skerry_limits_default(&lim);
    size = skerry_memsize(&lim);
    A->buf = malloc(size);
    if (!A->buf) return 0;
    skerry_port_posix(&A->port, SKERRY_LOG_ERROR);
    if (skerry_create(&lim, A->buf, size, &A->port, &A->p) != SKERRY_OK ||
        geojson_load_file(file, &go, &A->gm, &err) != SKERRY_OK)
        return 0;
    return skerry_set_map(A->p, &A->gm.desc, &err) == SKERRY_OK;
}

/* steps 1-2 with the default settings; refined length, -1 on failure; *clr = the
   refined route's brute-force clearance */
static double api_refined(api_t *A, const sk_map *m, sk_vec2 s, sk_vec2 g, double hull_cl,
                          double *clr, int *cand)
{
    skerry_settings st;
    skerry_pose a, b;
    skerry_result res;
    skerry_info info;
    sk_vec2 *pt;
    int i;
    skerry_settings_default(&st);
    st.clearance_m = hull_cl;
    st.steps = 2;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    a.north_m = s.x; a.east_m = s.y;
    b.north_m = g.x; b.east_m = g.y;
    /* the start heading along the first leg is not known here: heading 0, as the
       refined route does not depend on it */
    if (skerry_plan(A->p, &a, &b, &st, &res, &info) != SKERRY_OK || res.n_refined_path < 2)
        return -1.0;
    pt = malloc(sizeof *pt * (size_t)res.n_refined_path);
    if (!pt) return -1.0;
    for (i = 0; i < res.n_refined_path; i++)
        pt[i] = sk_v2(res.refined_path[i].north_m, res.refined_path[i].east_m);
    *clr = sk_oracle_polyline_clearance(m, pt, res.n_refined_path);
    free(pt);
    *cand = info.search_candidates;
    return info.refined_length_m;
}

int main(int argc, char **argv)
{
    static double ratio[2][NCONF + 1][MAXROUTES];
    static char names[MAXSCEN][64];
    double hull_cl[2] = { 15.56, 20.0 };
    unsigned char *pool;
    skerry_vessel_params vp;
    const char *only_map = NULL;
    double r_hull;
    int quick = 0, ncl = 2, ci, mi, k, fails = 0, nroute[2] = { 0, 0 }, ai;
    double head_t1[NTIME], head_t2[NTIME], froya_t1[NTIME], froya_t2[NTIME];
    double head_t3[NTIME], froya_t3[NTIME];
    int head_c[NTIME] = { 0, 0, 0 }, froya_c[NTIME] = { 0, 0, 0 };

    for (k = 0; k < NTIME; k++)
        head_t1[k] = head_t2[k] = head_t3[k] = froya_t1[k] = froya_t2[k] = froya_t3[k] = -1.0;
    for (ai = 1; ai < argc; ai++) {
        if (!strcmp(argv[ai], "--quick")) quick = 1;
        else if (!strcmp(argv[ai], "--map") && ai + 1 < argc) only_map = argv[++ai];
        else if (!strcmp(argv[ai], "--clearance") && ai + 1 < argc) {
            hull_cl[0] = atof(argv[++ai]);
            ncl = 1;
            if (!(hull_cl[0] >= 0.0)) { fprintf(stderr, "bench_route: bad --clearance\n"); return 2; }
        } else if (!strcmp(argv[ai], "--straits")) {
            conf_straits = 1;
        } else if (!strcmp(argv[ai], "--exact-cache") && ai + 1 < argc) {
            cache_file = argv[++ai];
        } else if (!strcmp(argv[ai], "--bridge") && ai + 1 < argc) {
            bridge_radius = atof(argv[++ai]);
            if (!(bridge_radius > 0.0)) { fprintf(stderr, "bench_route: bad --bridge\n"); return 2; }
        } else {
            fprintf(stderr, "usage: bench_route [--quick] [--map SUBSTRING] [--clearance M] "
                    "[--bridge RADIUS_M] [--exact-cache FILE] [--straits]\n");
            return 2;
        }
    }
    pool = malloc(POOL_BYTES);
    if (!pool) return 1;
    if (cache_file) cache_load();
    skerry_vessel_telemetron(&vp);
    r_hull = 0.5 * sqrt(vp.length_m * vp.length_m + vp.beam_m * vp.beam_m);
    printf("bench_route: r_hull %.3f m; Voronoi dd %.0f m%s; bridge radius %.0f m, %d a chain "
           "end; configurations:", r_hull, DD_M, conf_straits ? " with strait nodes" : "",
           bridge_radius, SK_BRIDGE_PER_NODE);
    for (k = 0; k < NCONF; k++) printf(" %s", conf_name[k]);
    printf("\n");
    for (mi = 0; mi < (int)(sizeof map_files / sizeof *map_files); mi++) {
        loaded L;
        api_t A;
        int count = 0, i;
        char err[256];
        if (only_map && !strstr(map_files[mi], only_map)) continue;
        if (!load(&L, map_files[mi], pool)) return 1;
        if (!api_open(&A, map_files[mi])) {
            fprintf(stderr, "bench_route: %s: planner set-up failed\n", map_files[mi]);
            return 1;
        }
        if (scen_list(SCEN_FILE, map_files[mi], names, MAXSCEN, &count, err, sizeof err) != 0) {
            fprintf(stderr, "bench_route: %s\n", err);
            return 1;
        }
        if (count > MAXSCEN) count = MAXSCEN;
        for (ci = 0; ci < ncl; ci++) {
            double c = hull_cl[ci] + r_hull, t = bench_now_ms();
            sk_oracle *o = NULL;
            int need = !cache_file;
            for (i = 0; i < count && !need; i++)
                need = cache_get(map_files[mi], c, names[i]) < 0.0;
            if (need) {
                o = sk_oracle_new(&L.m, c);
                if (!o) { fprintf(stderr, "bench_route: oracle: out of memory\n"); return 1; }
                printf("\n%s, clearance %.2f m (reference point %.2f m): %d vertices; oracle %d "
                       "circles, %d tangents, %.0f ms\n", map_files[mi], hull_cl[ci], c, L.m.nv,
                       sk_oracle_circles(o), sk_oracle_tangents(o), bench_now_ms() - t);
            } else {
                printf("\n%s, clearance %.2f m (reference point %.2f m): %d vertices; exact "
                       "lengths from %s\n", map_files[mi], hull_cl[ci], c, L.m.nv, cache_file);
            }
            printf("%-8s %9s", "scen", "exact_m");
            for (k = 0; k < NCONF; k++) printf(" %9s/ex ref/ex ", conf_name[k]);
            printf("  plan/ex refined\n");
            for (i = 0; i < count; i++) {
                scen_t sc;
                sk_vec2 s, g;
                double Lo;
                if (scen_find(SCEN_FILE, map_files[mi], names[i], &sc, err, sizeof err) != 0) {
                    fprintf(stderr, "bench_route: %s\n", err);
                    return 1;
                }
                s = sk_v2(sc.start_north_m, sc.start_east_m);
                g = sk_v2(sc.goal_north_m, sc.goal_east_m);
                Lo = cache_file ? cache_get(map_files[mi], c, names[i]) : -1.0;
                if (Lo < 0.0) {
                    Lo = sk_oracle_shortest(o, s, g, NULL, NULL);
                    cache_put(map_files[mi], c, names[i], Lo);
                }
                printf("%-8s %9.1f", names[i], Lo);
                for (k = 0; k < NCONF; k++) {
                    sk_vec2 *pts;
                    int np;
                    double len, clr;
                    sk_refine_result rr;
                    skerry_status st;
                    sk_arena_reset(&L.a, L.mark);
                    st = step1(&L, s, g, c, k, &pts, &np, &len);
                    if (st == SKERRY_OK) st = refine(&L, pts, np, c, &rr);
                    if (st != SKERRY_OK || !(Lo > 0.0)) {
                        printf("  %s failed (status %d, exact %.1f)", conf_name[k], st, Lo);
                        fails++;
                        continue;
                    }
                    clr = sk_oracle_polyline_clearance(&L.m, rr.pt, rr.n);
                    if (clr < c * (1.0 - 1e-9)) {
                        printf("  CLEARANCE VIOLATED %.3f", clr);
                        fails++;
                    }
                    ratio[ci][k][nroute[ci]] = rr.length_m / Lo;
                    printf("   %9.4f %8.5f%s", len / Lo, rr.length_m / Lo,
                           rr.length_m / Lo > 1.01 ? "*" : " ");
                }
                {
                    double clr = 0.0, Lp;
                    int cand = 0;
                    Lp = api_refined(&A, &L.m, s, g, hull_cl[ci], &clr, &cand);
                    if (!(Lp > 0.0)) {
                        printf("  planner failed\n");
                        fails++;
                        continue;
                    }
                    if (clr < c * (1.0 - 1e-9)) {
                        printf("  CLEARANCE VIOLATED %.3f", clr);
                        fails++;
                    }
                    ratio[ci][NCONF][nroute[ci]] = Lp / Lo;
                    printf("  %8.5f%s %d\n", Lp / Lo, Lp / Lo > 1.01 ? "*" : " ", cand);
                }
                if (nroute[ci] < MAXROUTES - 1) nroute[ci]++;
            }
            if (o) sk_oracle_free(o);
            /* the default clearance (or the only one given) times the headline and Frøya */
            if (!quick && ci == ncl - 1 && mi == 0 &&
                !time_api(map_files[mi], "paper", hull_cl[ci], head_t1, head_t2, head_t3, head_c))
                fails++;
            if (!quick && ci == ncl - 1 && mi == 2 &&
                !time_api(map_files[mi], "rand00", hull_cl[ci], froya_t1, froya_t2, froya_t3, froya_c))
                fails++;
        }
        geojson_free(&L.gj);
        geojson_free(&A.gm);
        free(A.buf);
    }
    printf("\nrefined / exact over every route (target: max <= 1.01, median <= 1.003):\n");
    for (ci = 0; ci < ncl; ci++) {
        for (k = 0; k <= NCONF; k++) {
            double v[MAXROUTES], mx = 0.0, med;
            int j, over = 0;
            for (j = 0; j < nroute[ci]; j++) {
                v[j] = ratio[ci][k][j];
                if (v[j] > mx) mx = v[j];
                if (v[j] > 1.01) over++;
            }
            med = nroute[ci] ? bench_median(v, nroute[ci]) : -1.0;
            printf("  clearance %5.2f m, %-8s: %d routes, max %.5f, median %.5f, %d above 1.01: "
                   "%s\n", hull_cl[ci], conf_name[k], nroute[ci], mx, med, over,
                   mx <= 1.01 && med <= 1.003 ? "met" : "MISSED");
        }
    }
    if (!quick) {
        printf("\nskerry_plan steps 1-2, info roadmap_ms / refine_ms (medians of %d, "
               "interleaved), clearance %.2f m; -1: not run:\n", TIME_RUNS, hull_cl[ncl - 1]);
        for (k = 0; k < NTIME; k++)
            printf("  %-24s: headline step 1 %.3f ms (<= 5 %s), step 2 %.3f ms (<= 2 %s); "
                   "Frøya rand00 step 1 %.3f ms (<= 50 %s); candidates refined in step 1: "
                   "%d / %d\n", time_name[k],
                   head_t1[k], head_t1[k] >= 0 && head_t1[k] <= 5.0 ? "met" : "MISSED",
                   head_t2[k], head_t2[k] >= 0 && head_t2[k] <= 2.0 ? "met" : "MISSED",
                   froya_t1[k], froya_t1[k] >= 0 && froya_t1[k] <= 50.0 ? "met" : "MISSED",
                   head_c[k], froya_c[k]);
        printf("  CPU of the whole steps-1-2 call (medians): headline seed %.3f / default %.3f / "
               "without straits %.3f ms, Frøya seed %.3f / default %.3f / without straits "
               "%.3f ms\n", head_t3[0], head_t3[1], head_t3[2], froya_t3[0], froya_t3[1],
               froya_t3[2]);
    }
    free(pool);
    return fails ? 1 : 0;
}
