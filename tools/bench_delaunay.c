/* Delaunay benchmark: 10k, 100k and 1M uniform random points in a 1 km square (own
   LCG, fixed seed), 3 runs each, arena sized with sk_delaunay_memsize(n). Prints best
   and median wall time, million points per second (best run) and the best process
   CPU time (clock(); on a loaded machine wall time exceeds it). */
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <time.h>
#include "skerry_port.h"
#include "delaunay.h"

#define REPS 3

static uint64_t rng = 88172645463325252ULL;
static double urand(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

int main(void)
{
    static const int sizes[3] = {10000, 100000, 1000000};
    skerry_port port;
    int s, r, i;
    skerry_port_posix(&port, SKERRY_LOG_WARN);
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
    return 0;
}
