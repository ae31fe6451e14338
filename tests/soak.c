/* SPDX-License-Identifier: BSD-3-Clause */
/* soak: many full plans in one process on one planner (make soak).

   NCASES short random routes on the Stavanger map (0.4-0.8 km, seed 7) are planned in
   turn, PLANS plans in all (argument; default 10000). After a warm-up of two rounds
   the program checks, after every plan:
     - the same bits as that route's first plan (trajectory, warm start, info numbers);
     - the pool high-water (info.memory_bytes) equal to that route's first;
     - heap in use (mallinfo2: uordblks + hblkhd) at most HEAP_SLACK bytes above its
       value after the warm-up (Ipopt's heap is freed after every solve);
   and reports process RSS (/proc/self/statm) every 10 % and at the end, before and
   after malloc_trim(0) (glibc keeps freed pages mapped; trimming returns them).
   Every returned trajectory is also checked against the vessel's bounds and the
   requested start state (trajcheck.h). Exit 1 on any failed check. Run from the
   project root. */
#define _GNU_SOURCE
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "skerry.h"
#include "skerry_port.h"
#include "geojson.h"
#include "mtplan.h"
#include "trajcheck.h"

#define NCASES 4
#define HEAP_SLACK 65536.0

static double heap_in_use(void)
{
    struct mallinfo2 mi = mallinfo2();
    return (double)mi.uordblks + (double)mi.hblkhd;
}

static double rss_bytes(void)
{
    long pages = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f) return -1.0;
    if (fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
    fclose(f);
    return resident < 0 ? -1.0 : (double)resident * (double)sysconf(_SC_PAGESIZE);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    long plans = argc > 1 ? atol(argv[1]) : 10000, k, bad_bits = 0, bad_pool = 0,
         bad_heap = 0, bad_bounds = 0, ok = 0;
    geojson_map g;
    skerry_error e;
    skerry_settings s;
    skerry_limits lim;
    skerry_port port;
    skerry_planner *p = NULL;
    mt_case cases[NCASES];
    mt_result first[NCASES];
    size_t pool_first[NCASES], sz;
    void *buf;
    double heap0 = 0.0, heap_max = 0.0, t0, rss0 = 0.0;
    int n;
    if (plans < 2 * NCASES + 1) plans = 2 * NCASES + 1;
    skerry_error_clear(&e);
    if (geojson_load_file("maps/stavanger_north_osm_clean.geojson", NULL, &g, &e) != SKERRY_OK) {
        fprintf(stderr, "soak: %s\n", e.msg);
        return 1;
    }
    skerry_settings_default(&s);
    n = mt_random_cases(&g.desc, s.clearance_m, 40.0, 400.0, 800.0, 7u, cases, NCASES);
    if (n != NCASES) { fprintf(stderr, "soak: only %d routes\n", n); return 1; }
    skerry_limits_default(&lim);
    sz = skerry_memsize(&lim);
    buf = malloc(sz);
    skerry_port_posix(&port, SKERRY_LOG_ERROR);
    if (!buf || skerry_create(&lim, buf, sz, &port, &p) != SKERRY_OK ||
        skerry_set_map(p, &g.desc, &e) != SKERRY_OK) {
        fprintf(stderr, "soak: cannot set up the planner\n");
        return 1;
    }
    printf("soak: %ld plans on one planner (%d routes of 0.4-0.8 km in turn, pool %.1f MB)\n",
           plans, NCASES, sz / 1048576.0);
    t0 = now_s();
    for (k = 0; k < plans; k++) {
        int c = (int)(k % NCASES);
        skerry_result r;
        skerry_info in;
        mt_result fp;
        skerry_status st = skerry_plan(p, &cases[c].start, &cases[c].goal, &s, &r, &in);
        mt_fingerprint(st, &r, &in, &fp);
        if (trajcheck(&r, &cases[c].start, NULL, NULL, 0)) {
            if (bad_bounds < 5)
                fprintf(stderr, "soak: plan %ld (route %d): trajectory outside the vessel's "
                        "bounds or not from the start\n", k, c);
            bad_bounds++;
        }
        ok += st == SKERRY_OK;
        if (k < NCASES) {
            first[c] = fp;
            pool_first[c] = in.memory_bytes;
            continue;
        }
        if (!mt_same(&fp, &first[c])) {
            if (bad_bits < 5) fprintf(stderr, "soak: plan %ld (route %d) differs from its first\n", k, c);
            bad_bits++;
        }
        if (in.memory_bytes != pool_first[c]) bad_pool++;
        if (k == 2 * NCASES - 1) {
            heap0 = heap_max = heap_in_use();
            rss0 = rss_bytes();
        } else if (k >= 2 * NCASES) {
            double h = heap_in_use();
            if (h > heap_max) heap_max = h;
            if (h > heap0 + HEAP_SLACK) bad_heap++;
        }
        if (plans >= 10 && (k + 1) % (plans / 10) == 0)
            printf("soak: %6ld plans, %.1f s, heap in use %.0f B (after warm-up %.0f B), "
                   "RSS %.1f MB\n", k + 1, now_s() - t0, heap_in_use(), heap0,
                   rss_bytes() / 1048576.0);
    }
    {
        double rss_end = rss_bytes(), rss_trim;
        malloc_trim(0);
        rss_trim = rss_bytes();
        printf("soak: %ld plans in %.1f s (%.1f ms a plan), %ld ok; differing results %ld, "
               "pool high-water changes %ld, heap above warm-up + %.0f B: %ld (max %+.0f B)\n",
               plans, now_s() - t0, 1e3 * (now_s() - t0) / plans, ok, bad_bits, bad_pool,
               HEAP_SLACK, bad_heap, heap_max - heap0);
        printf("soak: trajectories outside the vessel's bounds or not from the start: %ld\n",
               bad_bounds);
        printf("soak: RSS %.1f MB after warm-up, %.1f MB at the end, %.1f MB after "
               "malloc_trim(0)\n", rss0 / 1048576.0, rss_end / 1048576.0, rss_trim / 1048576.0);
    }
    free(buf);
    geojson_free(&g);
    if (bad_bits || bad_pool || bad_heap || bad_bounds || ok < plans / 2) {
        printf("soak: FAILED\n");
        return 1;
    }
    printf("soak: passed (same bits, flat pool, flat heap, every trajectory within bounds)\n");
    return 0;
}
