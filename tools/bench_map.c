/* SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 199309L
/* bench_map: load times of the bundled maps, split into JSON parse, GeoJSON load
   (parse + walk + projection), sk_map_build (validation + copy),
   sk_edge_index_build and sk_edge_index_build_sides (the side raster; skerry_set_map
   does all four), plus edge-index query costs. Run from the project root
   (make bench). Each timing is the best of several repetitions. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>
#include "geojson.h"
#include "map.h"
#include "edge_index.h"
#include "bench_util.h"

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long n;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) { free(b); b = NULL; }
    fclose(f);
    if (b) { b[n] = '\0'; *len = (size_t)n; }
    return b;
}

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

#define REPS 5

static int bench_one(const char *path)
{
    size_t len = 0, cap = (size_t)64 << 20, mark;
    char *txt = slurp(path, &len);
    unsigned char *pool = malloc(cap);
    double t, best_parse = 1e30, best_load = 1e30, best_build = 1e30, best_ix = 1e30,
           best_sides = 1e30;
    geojson_map gj;
    skerry_error err;
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    int r, i, nq = 200000, water = 0, clear = 0;
    size_t map_bytes = 0, ix_bytes = 0, sides_bytes = 0;
    if (!txt || !pool) { fprintf(stderr, "bench_map: cannot read %s\n", path); return 1; }
    for (r = 0; r < REPS; r++) {
        cJSON *root;
        t = bench_now_ms();
        root = cJSON_ParseWithLength(txt, len);
        t = bench_now_ms() - t;
        if (!root) { fprintf(stderr, "bench_map: %s: JSON parse failed\n", path); return 1; }
        cJSON_Delete(root);
        if (t < best_parse) best_parse = t;
        t = bench_now_ms();
        if (geojson_load(txt, len, path, NULL, &gj, &err) != SKERRY_OK) {
            fprintf(stderr, "bench_map: %s\n", err.msg);
            return 1;
        }
        t = bench_now_ms() - t;
        if (t < best_load) best_load = t;
        sk_arena_init(&a, pool, cap);
        t = bench_now_ms();
        if (sk_map_build(&m, &a, &gj.desc, &err) != SKERRY_OK) {
            fprintf(stderr, "bench_map: %s\n", err.msg);
            return 1;
        }
        t = bench_now_ms() - t;
        if (t < best_build) best_build = t;
        map_bytes = a.high;
        mark = sk_arena_mark(&a);
        t = bench_now_ms();
        if (sk_edge_index_build(&ix, &m, &a) != SKERRY_OK) {
            fprintf(stderr, "bench_map: %s: edge index build failed\n", path);
            return 1;
        }
        t = bench_now_ms() - t;
        if (t < best_ix) best_ix = t;
        ix_bytes = sk_arena_mark(&a) - mark;
        mark = sk_arena_mark(&a);
        t = bench_now_ms();
        if (sk_edge_index_build_sides(&ix, &a) != SKERRY_OK) {
            fprintf(stderr, "bench_map: %s: side raster build failed\n", path);
            return 1;
        }
        t = bench_now_ms() - t;
        if (t < best_sides) best_sides = t;
        sides_bytes = sk_arena_mark(&a) - mark;
        if (r + 1 < REPS) geojson_free(&gj);
    }
    printf("%-44s %5d polygons %6d vertices %3d holes | json %6.2f ms  load %6.2f ms  "
           "map_build %6.2f ms  edge_index %5.2f ms  sides %5.2f ms  total %6.2f ms | pool: map %zu kB, "
           "index %zu kB (%dx%d cells), sides %zu kB\n",
           path, gj.npolygons, gj.nland_vertices, gj.nholes, best_parse, best_load, best_build,
           best_ix, best_sides, best_load + best_build + best_ix + best_sides, map_bytes / 1024,
           ix_bytes / 1024, ix.gx, ix.gy, sides_bytes / 1024);
    /* query costs on random points / 100 m segments inside the boundary */
    t = bench_now_ms();
    for (i = 0; i < nq; i++) {
        sk_vec2 p = sk_v2(m.bmin.x + urand() * (m.bmax.x - m.bmin.x),
                          m.bmin.y + urand() * (m.bmax.y - m.bmin.y));
        water += sk_edge_index_point_in_water(&ix, p);
    }
    t = bench_now_ms() - t;
    printf("    point_in_water: %.3f us/query (%d%% water)", 1e3 * t / nq, 100 * water / nq);
    t = bench_now_ms();
    for (i = 0; i < nq; i++) {
        sk_vec2 p = sk_v2(m.bmin.x + urand() * (m.bmax.x - m.bmin.x),
                          m.bmin.y + urand() * (m.bmax.y - m.bmin.y));
        double ang = urand() * 6.283185307179586;
        sk_vec2 q = sk_v2(p.x + 100.0 * cos(ang), p.y + 100.0 * sin(ang));
        clear += sk_edge_index_segment_clear(&ix, p, q, 20.0);
    }
    t = bench_now_ms() - t;
    printf("  segment_clear(100 m, 20 m): %.3f us/query (%d%% clear)", 1e3 * t / nq, 100 * clear / nq);
    t = bench_now_ms();
    {
        double sum = 0;
        for (i = 0; i < nq; i++) {
            sk_vec2 p = sk_v2(m.bmin.x + urand() * (m.bmax.x - m.bmin.x),
                              m.bmin.y + urand() * (m.bmax.y - m.bmin.y));
            sum += sk_edge_index_point_dist(&ix, p, 1000.0);
        }
        t = bench_now_ms() - t;
        printf("  point_dist(max 1 km): %.3f us/query (mean %.0f m)\n", 1e3 * t / nq, sum / nq);
    }
    geojson_free(&gj);
    free(pool);
    free(txt);
    return 0;
}

int main(void)
{
    static const char *maps[] = {
        "maps/stavanger_north_osm.geojson", "maps/stavanger_north_osm_clean.geojson",
        "maps/stockholm_vaxholm_osm.geojson", "maps/stockholm_vaxholm_osm_clean.geojson",
        "maps/froya_skerries_osm.geojson", "maps/froya_skerries_osm_clean.geojson"};
    size_t i;
    int rc = 0;
    printf("bench_map: best of %d runs per stage\n", REPS);
    for (i = 0; i < sizeof maps / sizeof maps[0]; i++) rc |= bench_one(maps[i]);
    return rc;
}
