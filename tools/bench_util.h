/* SPDX-License-Identifier: BSD-3-Clause */
/* Timing and statistics shared by the bench programs (tools/bench_*.c). Header-only
   (static inline) so that nothing of it is linked into plan_cli. Needs
   _POSIX_C_SOURCE >= 199309L before the first system header. */
#ifndef SKERRY_TOOLS_BENCH_UTIL_H
#define SKERRY_TOOLS_BENCH_UTIL_H
#include <stdlib.h>
#include <time.h>

/* wall-clock milliseconds (monotonic) */
static inline double bench_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

/* CPU time of this process: on a shared machine wall time also counts other jobs */
static inline double bench_cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

/* qsort comparator for doubles */
static inline int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* median of v[0..n-1], n >= 1 (sorts v in place) */
static inline double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), bench_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
#endif
