/* SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 199309L
/* Delaunay benchmark.
 *
 * 1. 10k, 100k and 1M uniform random points in a 1 km square (own LCG, fixed seed),
 *    3 runs each, arena sized with sk_delaunay_memsize(n). Prints best and median wall
 *    time, million points per second (best run) and the best process CPU time (on a
 *    loaded machine wall time exceeds it).
 * 2. The real generator set of the headline plan: maps/stavanger_north_osm_clean.geojson,
 *    sk_voronoi_generators with dd = 100 m and the default placement (points every
 *    <= 100 m along the coastline rings: ordered, clustered along curves, often nearly
 *    collinear). Median and best of GEN_RUNS builds.
 * Run from the project root (make bench); the argument "gen" runs section 2 only. */
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <time.h>
#include "skerry_port.h"
#include "delaunay.h"
#include "geojson.h"
#include "map.h"
#include "roadmap.h"
#include "bench_util.h"

#define REPS 3
#define GEN_RUNS 301
#define GEN_MAP "maps/stavanger_north_osm_clean.geojson"
#define GEN_POOL ((size_t)64 << 20)

static uint64_t rng = 88172645463325252ULL;
static double urand(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

/* section 2; returns 0 on success */
static int bench_generators(void)
{
    geojson_map gj;
    skerry_error err;
    sk_arena a;
    sk_map m;
    sk_delaunay dt;
    sk_vec2 *gen;
    unsigned char *pool = malloc(GEN_POOL);
    double t[GEN_RUNS], c[GEN_RUNS], med, best;
    long n;
    int r, ntri = 0;
    size_t need, mark;
    skerry_status st;
    if (!pool) { fprintf(stderr, "bench_delaunay: out of memory\n"); return 1; }
    st = geojson_load_file(GEN_MAP, NULL, &gj, &err);
    if (st != SKERRY_OK) { fprintf(stderr, "bench_delaunay: %s: %s\n", GEN_MAP, err.msg); return 1; }
    sk_arena_init(&a, pool, GEN_POOL);
    st = sk_map_build(&m, &a, &gj.desc, &err);
    if (st != SKERRY_OK) { fprintf(stderr, "bench_delaunay: map: %s\n", err.msg); return 1; }
    n = sk_voronoi_generators(&m, 100.0, NULL, NULL, 1L << 22, NULL);
    if (n < 3) { fprintf(stderr, "bench_delaunay: generators failed\n"); return 1; }
    gen = malloc(sizeof *gen * (size_t)n);
    if (!gen || sk_voronoi_generators(&m, 100.0, NULL, gen, n, NULL) != n) {
        fprintf(stderr, "bench_delaunay: generators failed\n");
        return 1;
    }
    need = sk_delaunay_memsize((int)n);
    mark = sk_arena_mark(&a);
    for (r = 0; r < GEN_RUNS; r++) {
        double t0, c0;
        sk_arena_reset(&a, mark);
        c0 = bench_cpu_ms();
        t0 = bench_now_ms();
        st = sk_delaunay_build(&dt, gen, (int)n, &a);
        t[r] = bench_now_ms() - t0;
        c[r] = bench_cpu_ms() - c0;
        if (st != SKERRY_OK) {
            fprintf(stderr, "bench_delaunay: generators: %s\n", skerry_status_str(st));
            return 1;
        }
        ntri = dt.ntri;
    }
    med = bench_median(t, GEN_RUNS);
    best = t[0];
    printf("\nDelaunay of the headline generators (%s, dd = 100 m), %d runs\n", GEN_MAP, GEN_RUNS);
    printf("%10s %10s %10s %12s %10s %12s %10s\n", "n", "best_ms", "median_ms", "Mpts/s(med)",
           "cpu_ms(med)", "triangles", "memsize_kB");
    printf("%10ld %10.4f %10.4f %12.3f %10.4f %12d %10.1f\n", n, best, med, n / med / 1e3,
           bench_median(c, GEN_RUNS), ntri, need / 1024.0);
    free(gen);
    geojson_free(&gj);
    free(pool);
    return 0;
}

int main(int argc, char **argv)
{
    static const int sizes[3] = {10000, 100000, 1000000};
    skerry_port port;
    int s, r, i;
    skerry_port_posix(&port, SKERRY_LOG_WARN);
    if (argc > 1 && argv[1][0] == 'g') return bench_generators();   /* "gen": section 2 only */
    printf("Delaunay, uniform random points in [0, 1000 m]^2, %d runs each\n", REPS);
    printf("%10s %10s %10s %12s %10s %12s %10s\n", "n", "best_s", "median_s", "Mpts/s(best)", "cpu_s",
           "triangles", "pool_MB");
    for (s = 0; s < 3; s++) {
        int n = sizes[s];
        size_t need = sk_delaunay_memsize(n);
        sk_vec2 *pts = malloc(sizeof(sk_vec2) * (size_t)n);
        void *buf = malloc(need);
        double t[REPS], tmp, cpu_best = 1e30;
        int ntri = 0;
        if (!pts || !buf) { fprintf(stderr, "bench_delaunay: out of memory\n"); return 1; }
        for (i = 0; i < n; i++) pts[i] = sk_v2(urand() * 1000.0, urand() * 1000.0);
        for (r = 0; r < REPS; r++) {
            sk_arena a;
            sk_delaunay dt;
            double t0;
            clock_t c0;
            skerry_status st;
            sk_arena_init(&a, buf, need);
            c0 = clock();
            t0 = port.now_s(port.ctx);
            st = sk_delaunay_build(&dt, pts, n, &a);
            t[r] = port.now_s(port.ctx) - t0;
            if ((double)(clock() - c0) / CLOCKS_PER_SEC < cpu_best) cpu_best = (double)(clock() - c0) / CLOCKS_PER_SEC;
            if (st != SKERRY_OK) {
                fprintf(stderr, "bench_delaunay: n = %d: %s\n", n, skerry_status_str(st));
                return 1;
            }
            ntri = dt.ntri;
        }
        for (r = 1; r < REPS; r++)      /* sort the three times */
            for (i = r; i > 0 && t[i] < t[i - 1]; i--) { tmp = t[i]; t[i] = t[i - 1]; t[i - 1] = tmp; }
        printf("%10d %10.4f %10.4f %12.3f %10.4f %12d %10.1f\n", n, t[0], t[REPS / 2],
               n / t[0] / 1e6, cpu_best, ntri, need / 1048576.0);
        free(buf);
        free(pts);
    }
    return bench_generators();
}
