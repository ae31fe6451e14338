/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_threads: planners in threads against the same plans one at a time.

   On the Stavanger map: NCASES random routes (1-3 km, seed 16) planned once each on
   one planner (the reference), then 2 and 4 planners in 2 and 4 threads, each
   planning PER_THREAD full plans (steps 1-3, Ipopt) at the same time as the others.
   Every threaded result must be the same bits as the reference (trajectory, warm
   start, info numbers). Prints plans, mismatches, failures and wall times; exits 1 on
   any mismatch. A crash ends the program (that is the test). Usage:
     bench_threads [PER_THREAD]      (default 50; run from the project root) */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "skerry.h"
#include "geojson.h"
#include "mtplan.h"
#include "bench_util.h"

#define NCASES 20

int main(int argc, char **argv)
{
    geojson_map g;
    skerry_error e;
    skerry_settings s;
    mt_case cases[NCASES];
    mt_result ref[NCASES], *out;
    char err[200];
    int per = argc > 1 ? atoi(argv[1]) : 50, n, i, k, bad_total = 0;
    const int threads[2] = { 2, 4 };
    double t0, serial_ms;
    if (per < 1) per = 1;
    skerry_error_clear(&e);
    if (geojson_load_file("maps/stavanger_north_osm_clean.geojson", NULL, &g, &e) != SKERRY_OK) {
        fprintf(stderr, "bench_threads: %s\n", e.msg);
        return 1;
    }
    skerry_settings_default(&s);
    n = mt_random_cases(&g.desc, s.clearance_m, 40.0, 1000.0, 3000.0, 16u, cases, NCASES);
    if (n != NCASES) {
        fprintf(stderr, "bench_threads: only %d routes found\n", n);
        return 1;
    }
    t0 = bench_now_ms();
    if (mt_serial(&g.desc, NULL, &s, cases, NCASES, ref, err, sizeof err) != 0) {
        fprintf(stderr, "bench_threads: %s\n", err);
        return 1;
    }
    serial_ms = bench_now_ms() - t0;
    {
        int ok = 0, traj = 0;
        for (i = 0; i < NCASES; i++) {
            ok += ref[i].status == SKERRY_OK;
            traj += ref[i].n_trajectory > 0;
        }
        printf("bench_threads: %d routes of 1-3 km on stavanger_north, one at a time: "
               "%d ok, %d with a trajectory, %.0f ms (%.1f ms a plan)\n", NCASES, ok, traj,
               serial_ms, serial_ms / NCASES);
    }
    printf("%-8s %-8s %-11s %-9s %-10s %-12s\n", "threads", "plans", "mismatches", "no-traj",
           "wall ms", "ms per plan");
    for (k = 0; k < 2; k++) {
        int nt = threads[k], tot = nt * per, bad = 0, notraj = 0;
        double ms;
        out = calloc((size_t)tot, sizeof *out);
        if (!out) return 1;
        t0 = bench_now_ms();
        if (mt_run(&g.desc, NULL, &s, cases, NCASES, nt, per, out, err, sizeof err) != 0) {
            fprintf(stderr, "bench_threads: %s\n", err);
            return 1;
        }
        ms = bench_now_ms() - t0;
        for (i = 0; i < tot; i++) {
            int c = i % NCASES;   /* thread t's j-th plan is case (t*per + j) % NCASES */
            if (!mt_same(&out[i], &ref[c])) {
                if (bad < 5)
                    fprintf(stderr, "mismatch: plan %d (case %d): status %d/%d energy "
                            "%.17g/%.17g\n", i, c, out[i].status, ref[c].status,
                            out[i].energy_J, ref[c].energy_J);
                bad++;
            }
            notraj += out[i].n_trajectory == 0;
            if (out[i].outside) {
                fprintf(stderr, "plan %d (case %d): trajectory outside the vessel's bounds or "
                        "not from the start\n", i, c);
                bad++;
            }
        }
        printf("%-8d %-8d %-11d %-9d %-10.0f %-12.1f\n", nt, tot, bad, notraj, ms, ms / tot);
        bad_total += bad;
        free(out);
    }
    printf("bench_threads: %s\n", bad_total ? "FAILED: results differ from the serial ones"
                                            : "every threaded plan bit-identical to serial, "
                                              "no crash");
    geojson_free(&g);
    return bad_total ? 1 : 0;
}
