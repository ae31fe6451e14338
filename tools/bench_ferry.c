/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_ferry: the open-loop unstable ferry profile (skerry_vessel_ferry) on the
   bundled maps: every scenario of maps/scenarios.json (the headline and rand00..rand19
   per map) planned with the default settings and the ferry, budget BUDGET_S
   (argument; default the settings' 10 s). Verification flies each interval from its
   planned node (src/host/verify.c, SK_VERIFY_PER_INTERVAL); an open-loop
   re-simulation of the whole plan drifts kilometres for this vessel. Prints per map:
   verified / planned, statuses, time; target >= 18 of 20 random scenarios per map
   and the headline verified. Every returned trajectory is checked against the
   ferry's state and input bounds and the requested start state (exit 1 if one
   fails). Usage: bench_ferry [BUDGET_S [MAP_KEY]] (project root). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"
#include "geojson.h"
#include "scenarios.h"
#include "bench_util.h"

#define MAX_SCEN 64

/* 1 if every sample of a returned trajectory keeps the vessel's state and input bounds
   (0.1 % slack for the verification's tolerance) and the first one is the requested
   start pose (0.5 m, 0.01 rad) at rest; no trajectory passes. */
static int in_bounds(const skerry_result *r, const skerry_pose *a, const skerry_vessel_params *v)
{
    double d;
    int k;
    if (r->n_trajectory == 0) return 1;
    d = r->trajectory[0].psi_rad - a->psi_rad;
    d -= 6.283185307179586 * floor(d / 6.283185307179586 + 0.5);
    if (hypot(r->trajectory[0].north_m - a->north_m, r->trajectory[0].east_m - a->east_m) > 0.5 ||
        fabs(d) > 0.01 || fabs(r->trajectory[0].u_mps) > 0.05 || fabs(r->trajectory[0].v_mps) > 0.05 ||
        fabs(r->trajectory[0].r_radps) > 0.005)
        return 0;
    for (k = 0; k < r->n_trajectory; k++) {
        const skerry_sample *q = &r->trajectory[k];
        if (q->u_mps < v->u_min_mps - 1e-2 || q->u_mps > v->u_max_mps * 1.001 ||
            fabs(q->v_mps) > v->v_max_mps * 1.001 || fabs(q->r_radps) > v->r_max_radps * 1.001 ||
            q->X_N < v->X_min_N * 1.001 || q->X_N > v->X_max_N * 1.001 ||
            q->N_Nm < v->N_min_Nm * 1.001 || q->N_Nm > v->N_max_Nm * 1.001)
            return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    static const char *const maps[3] = { "stavanger_north", "stockholm_vaxholm", "froya_skerries" };
    double budget = argc > 1 ? atof(argv[1]) : 10.0;
    const char *only = argc > 2 ? argv[2] : NULL;
    int m, bad = 0, outside = 0;
    for (m = 0; m < 3; m++) {
        char path[256], names[MAX_SCEN][64], err[256];
        geojson_map g;
        skerry_error e;
        skerry_limits lim;
        skerry_port port;
        skerry_planner *p = NULL;
        skerry_vessel_params vp;
        skerry_vessel vessel;
        skerry_settings s;
        size_t sz;
        void *buf;
        int count = 0, i, nrand = 0, vrand = 0, head = -1;
        double t0 = bench_now_ms();
        if (only && strcmp(only, maps[m]) != 0) continue;
        snprintf(path, sizeof path, "maps/%s_osm_clean.geojson", maps[m]);
        skerry_error_clear(&e);
        if (geojson_load_file(path, NULL, &g, &e) != SKERRY_OK) {
            fprintf(stderr, "bench_ferry: %s\n", e.msg);
            return 1;
        }
        if (scen_list("maps/scenarios.json", path, names, MAX_SCEN, &count, err, sizeof err) != 0) {
            fprintf(stderr, "bench_ferry: %s\n", err);
            return 1;
        }
        skerry_limits_default(&lim);
        sz = skerry_memsize(&lim);
        buf = malloc(sz);
        skerry_port_posix(&port, SKERRY_LOG_ERROR);
        if (!buf || skerry_create(&lim, buf, sz, &port, &p) != SKERRY_OK ||
            skerry_set_map(p, &g.desc, &e) != SKERRY_OK) {
            fprintf(stderr, "bench_ferry: cannot set up %s\n", maps[m]);
            return 1;
        }
        skerry_vessel_ferry(&vp);
        vessel.params = &vp;
        skerry_settings_default(&s);
        s.vessel = &vessel;
        s.budget_s = budget;
        for (i = 0; i < count && i < MAX_SCEN; i++) {
            scen_t sc;
            skerry_pose a, b;
            skerry_result r;
            skerry_info in;
            skerry_status st;
            int is_rand = strncmp(names[i], "rand", 4) == 0;
            if (scen_find("maps/scenarios.json", path, names[i], &sc, err, sizeof err) != 0) continue;
            memset(&a, 0, sizeof a);
            memset(&b, 0, sizeof b);
            a.north_m = sc.start_north_m; a.east_m = sc.start_east_m;
            a.psi_rad = sc.start_heading_deg * 3.14159265358979323846 / 180.0;
            b.north_m = sc.goal_north_m; b.east_m = sc.goal_east_m;
            if (sc.goal_heading_set) {
                b.psi_rad = sc.goal_heading_deg * 3.14159265358979323846 / 180.0;
                s.goal_heading_set = 1;
            } else {
                s.goal_heading_set = 0;
            }
            if (sc.clearance_m >= 0) s.clearance_m = sc.clearance_m;
            st = skerry_plan(p, &a, &b, &s, &r, &in);
            if (!in_bounds(&r, &a, &vp)) {
                printf("  %s %s: returned trajectory outside the ferry's bounds or not at the start\n",
                       maps[m], names[i]);
                outside++;
            }
            if (is_rand) { nrand++; vrand += in.verified; }
            else if (strcmp(names[i], "paper") == 0) head = in.verified;
            printf("  %-18s %-8s status %4d, verified %d, %3d it, %5.0f ms, t_max %5.0f s, N %4d%s%s\n",
                   maps[m], names[i], (int)st,
                   in.verified, in.iterations, in.total_ms, in.t_max_s, in.intervals,
                   in.budget_note[0] ? "; " : "", in.budget_note);
            fflush(stdout);
        }
        printf("bench_ferry: %s: random scenarios verified %d of %d%s%s, %.0f s\n", maps[m],
               vrand, nrand, head >= 0 ? (head ? ", headline verified" : ", headline NOT verified")
                                       : "", vrand * 10 >= nrand * 9 ? "" : " (target 18 of 20 missed)",
               (bench_now_ms() - t0) / 1e3);
        if (vrand * 10 < nrand * 9 || head == 0) bad = 1;
        free(buf);
        geojson_free(&g);
    }
    printf("bench_ferry: %d returned trajectories outside the vessel's bounds or not at the start\n",
           outside);
    return bad || outside;
}
