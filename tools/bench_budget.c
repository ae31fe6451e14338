/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_budget: one budget over the whole plan call, measured.

   On the headline (stavanger_north, scenario paper):
     - budget 0.05 s, RUNS times: total_ms of each (target <= 100 ms), status and
       budget_note;
     - budget 10 s with 100000 intervals: total (target <= 11 s), status, note;
     - a host 5 times slower (port clock x5), spacing 2 m, budget 1 s: step 1 is
       predicted to fit but does not; the loops' polls must end the call within
       the budget, up to the stretches between two polls (generator placement and
       the Delaunay presort are not polled): target <= 1.2 s of that clock;
     - the default budget: the measured verification and fallback-check times
       against the cost models of src/planner_step3.c (SK_COST_VERIFY_S per fine
       step, SK_COST_FALLBACK_S per metre and sample; both times SK_COST_SAFETY = 2).
   Every returned trajectory is checked against the vessel's bounds and the start
   state. Exits 1 if a target is missed. Run from the project root. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"
#include "geojson.h"
#include "bench_util.h"

#define RUNS 10
#define SLOW 5.0      /* the slow host: its port clock runs SLOW times faster */

/* A host SLOW times slower than this one, as the budget sees it: the port clock
   advances SLOW seconds per real second, so the phase predictions (calibrated
   here) are SLOW times too optimistic and only the polls inside the loops keep
   the call within its budget. */
static double slow_now(void *ctx)
{
    (void)ctx;
    return SLOW * bench_now_ms() / 1e3;
}

static int in_bounds(const skerry_result *r, const skerry_pose *a)
{
    skerry_vessel_params v;
    int k;
    double d;
    if (r->n_trajectory == 0) return 1;
    skerry_vessel_telemetron(&v);
    d = r->trajectory[0].psi_rad - a->psi_rad;
    d -= 6.283185307179586 * floor(d / 6.283185307179586 + 0.5);
    if (hypot(r->trajectory[0].north_m - a->north_m, r->trajectory[0].east_m - a->east_m) > 0.5 ||
        fabs(d) > 0.01)
        return 0;
    for (k = 0; k < r->n_trajectory; k++) {
        const skerry_sample *q = &r->trajectory[k];
        if (q->u_mps < v.u_min_mps - 1e-2 || q->u_mps > v.u_max_mps * 1.001 ||
            fabs(q->v_mps) > v.v_max_mps * 1.001 || fabs(q->r_radps) > v.r_max_radps * 1.001 ||
            q->X_N < v.X_min_N * 1.001 || q->X_N > v.X_max_N * 1.001 ||
            q->N_Nm < v.N_min_Nm * 1.001 || q->N_Nm > v.N_max_Nm * 1.001)
            return 0;
    }
    return 1;
}

int main(void)
{
    geojson_map g;
    skerry_error e;
    skerry_limits lim;
    skerry_port port;
    skerry_planner *p = NULL;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a, b;
    skerry_status st;
    double worst = 0.0, t[RUNS];
    size_t sz;
    void *buf;
    int k, bad = 0;
    skerry_error_clear(&e);
    if (geojson_load_file("maps/stavanger_north_osm_clean.geojson", NULL, &g, &e) != SKERRY_OK) {
        fprintf(stderr, "bench_budget: %s\n", e.msg);
        return 1;
    }
    skerry_limits_default(&lim);
    lim.max_intervals = 100001;
    sz = skerry_memsize(&lim);
    buf = malloc(sz);
    skerry_port_posix(&port, SKERRY_LOG_ERROR);
    if (!buf || skerry_create(&lim, buf, sz, &port, &p) != SKERRY_OK ||
        skerry_set_map(p, &g.desc, &e) != SKERRY_OK) {
        fprintf(stderr, "bench_budget: cannot set up a %.0f MB planner\n", sz / 1048576.0);
        return 1;
    }
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    a.north_m = 3960.0; a.east_m = -4615.0; a.psi_rad = 129.0 * 3.14159265358979323846 / 180.0;
    b.north_m = 660.0; b.east_m = 1440.0;

    skerry_settings_default(&s);
    s.budget_s = 0.05;
    for (k = 0; k < RUNS; k++) {
        st = skerry_plan(p, &a, &b, &s, &r, &in);
        t[k] = in.total_ms;
        if (in.total_ms > worst) worst = in.total_ms;
        if (!in_bounds(&r, &a)) bad++;
        if (k == 0)
            printf("bench_budget: headline, budget 0.05 s: %s, %d samples; note \"%s\"%s%s\n",
                   skerry_status_str(st), r.n_trajectory, in.budget_note,
                   in.fallback_text && in.fallback_text[0] ? "; fallback: " : "",
                   in.fallback_text ? in.fallback_text : "");
    }
    printf("bench_budget: headline, budget 0.05 s, %d runs: total median %.1f ms, worst %.1f ms "
           "(target <= 100 ms)\n", RUNS, bench_median(t, RUNS), worst);
    if (worst > 100.0) bad++;

    s.budget_s = 10.0;
    s.intervals = 100000;
    {
        double t0 = bench_now_ms(), wall;
        st = skerry_plan(p, &a, &b, &s, &r, &in);
        wall = bench_now_ms() - t0;
        printf("bench_budget: headline, budget 10 s, 100000 intervals: %s in %.0f ms (wall %.0f "
               "ms, target <= 11000); note \"%s\"\n", skerry_status_str(st), in.total_ms, wall,
               in.budget_note);
        if (wall > 11000.0 || !in_bounds(&r, &a)) bad++;
    }

    s.intervals = 0;
    st = skerry_plan(p, &a, &b, &s, &r, &in);
    {
        double steps = in.t_max_s / 0.05 + in.intervals;
        printf("bench_budget: headline, budget 10 s: %s, %d iterations, total %.0f ms; "
               "verification %.1f ms = %.2f us per fine step (model 2.0 x 2)\n",
               skerry_status_str(st), in.iterations, in.total_ms, in.verify_ms,
               1e3 * in.verify_ms / steps);
        if (!in_bounds(&r, &a)) bad++;
    }
    /* the slow host, spacing 2 m: step 1 is predicted to fit in the budget, but takes
       SLOW times longer; the loops' polls stop it */
    {
        skerry_limits l2;
        skerry_port sp;
        skerry_planner *q = NULL;
        void *b2;
        size_t z2;
        double t0, used;
        skerry_limits_default(&l2);
        l2.max_generators = 400000;
        l2.max_nodes = 400000;
        l2.max_path = 20000;
        z2 = skerry_memsize(&l2);
        b2 = malloc(z2);
        skerry_port_posix(&sp, SKERRY_LOG_ERROR);
        sp.now_s = slow_now;
        sp.ctx = NULL;
        if (!b2 || skerry_create(&l2, b2, z2, &sp, &q) != SKERRY_OK ||
            skerry_set_map(q, &g.desc, &e) != SKERRY_OK) {
            fprintf(stderr, "bench_budget: cannot set up a %.0f MB planner\n", z2 / 1048576.0);
            return 1;
        }
        skerry_settings_default(&s);
        s.dd_m = 2.0;
        s.budget_s = 1.0;
        t0 = slow_now(NULL);
        st = skerry_plan(q, &a, &b, &s, &r, &in);
        used = slow_now(NULL) - t0;
        printf("bench_budget: slow host (port clock x%.0f), dd 2 m, budget 1 s: %s after %.0f ms "
               "of its clock (target <= 1200); note \"%s\"\n", SLOW, skerry_status_str(st),
               1e3 * used, in.budget_note);
        if (used > 1.2 || !in_bounds(&r, &a)) bad++;
        free(b2);
    }
    printf("bench_budget: %s\n", bad ? "FAILED" : "targets met, every trajectory within bounds");
    free(buf);
    geojson_free(&g);
    return bad ? 1 : 0;
}
