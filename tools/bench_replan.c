/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_replan: plans from the vessel's real state, and replans from the last plan.

   1. Headline (stavanger_north, scenario "paper") from start headings 0, 45, ..., 315
      deg at rest and at 4 m/s: every plan ok and verified, and the first trajectory
      sample equal to the REQUESTED start state (heading modulo 2 pi to 1e-9 rad,
      velocities to 1e-9).
   2. The random scenarios of maps/scenarios.json on each clean map with their own
      start headings: at least 19 of 20 verified per map; energy against the same
      scenarios with the heading ignored (the start heading set to the refined path's
      first leg, which is what the planner did before it honoured the heading).
   3. Replan on the headline at T = 300 s from the exact state of the previous
      trajectory: at most 5 Ipopt iterations, step 3 at most 25 % of the cold plan's
      step 3 (interleaved in the same run, medians of 3), tail energy within 0.5 % of
      the previous solution's from T on.
   4. The same with a disturbance of 30 m north, 20 deg: verified, step 3 at most 50 %
      of the cold plan's.
   5. A closed loop along the headline: the vessel flies the plan's inputs in a
      simulation with a steady 0.3 m/s current (east) that the model does not know,
      and replans every 60 s from the simulated state, cold (skerry_plan with the same
      end time) against warm (skerry_replan): iterations, step-3 time, verified,
      energy flown, goal miss.

   Prints whether each target of 1-4 is met; exits 1 only when a map or scenario cannot
   be loaded. Run from the project root.

   Usage: bench_replan [--native] [--node-bounds-only] [--loop-detail] [headline] [replan]
          [loop] [random]
   (no section: all of them; --native: step 3 on the native back end;
   --node-bounds-only: settings.node_bounds_only = 1, for comparison; --loop-detail: a
   line per closed-loop replan). The headline rows give the CPU time of each call (the
   machine is shared) beside the wall time; ocp_ms / step 3 are the planner's own
   (port clock, wall) times, compared within one interleaved round. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trajcheck.h"
#include "skerry.h"
#include "skerry_stage.h"
#include "skerry_port.h"
#include "vessel.h"
#include "geojson.h"
#include "scenarios.h"
#include "bench_util.h"

#define PI 3.14159265358979323846
#define SCEN "maps/scenarios.json"
#define HEADLINE "maps/stavanger_north_osm_clean.geojson"

static const struct skerry_nlp_backend *backend;   /* NULL: the default (Ipopt) */
static int node_bounds_only;                        /* --node-bounds-only */
static int loop_detail;                             /* --loop-detail: one line a replan */

typedef struct planner_box {
    void *buf;
    skerry_planner *p;
    geojson_map gm;
    skerry_port port;
} planner_box;

static int box_open(planner_box *b, const char *file)
{
    skerry_limits lim;
    skerry_error err;
    geojson_options go;
    scen_t sc;
    char emsg[256];
    size_t need;
    memset(b, 0, sizeof *b);
    skerry_limits_default(&lim);
    need = skerry_memsize(&lim);
    b->buf = malloc(need);
    if (!b->buf) return -1;
    skerry_port_posix(&b->port, SKERRY_LOG_ERROR);
    if (skerry_create(&lim, b->buf, need, &b->port, &b->p) != SKERRY_OK) return -1;
    if (scen_find(SCEN, file, "rand00", &sc, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_replan: %s\n", emsg);
        return -1;
    }
    memset(&go, 0, sizeof go);
    go.has_origin = sc.has_origin; go.lat0_deg = sc.lat0_deg; go.lon0_deg = sc.lon0_deg;
    if (geojson_load_file(file, &go, &b->gm, &err) != SKERRY_OK ||
        skerry_set_map(b->p, &b->gm.desc, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_replan: %s\n", err.msg);
        return -1;
    }
    return 0;
}

static void box_close(planner_box *b)
{
    geojson_free(&b->gm);
    free(b->buf);
}

static void pose_of(const scen_t *sc, skerry_pose *a, skerry_pose *g, skerry_settings *s)
{
    memset(a, 0, sizeof *a);
    memset(g, 0, sizeof *g);
    a->north_m = sc->start_north_m; a->east_m = sc->start_east_m;
    a->psi_rad = sc->start_heading_deg * PI / 180.0;
    g->north_m = sc->goal_north_m; g->east_m = sc->goal_east_m;
    skerry_settings_default(s);
    s->budget_s = 30.0;
    s->backend = backend;
    s->node_bounds_only = node_bounds_only;
    if (sc->clearance_m >= 0.0) s->clearance_m = sc->clearance_m;
    if (sc->goal_heading_set) {
        s->goal_heading_set = 1;
        g->psi_rad = sc->goal_heading_deg * PI / 180.0;
    }
}

static double wrap(double a) { return a - 2.0 * PI * floor(a / (2.0 * PI) + 0.5); }

/* the first sample against the requested start: max of the errors (heading mod 2 pi) */
static double start_error(const skerry_result *r, const skerry_pose *a)
{
    const skerry_sample *s = r->trajectory;
    double e = 0.0, d[6];
    int i;
    if (r->n_trajectory < 1) return 1e300;
    d[0] = s->north_m - a->north_m; d[1] = s->east_m - a->east_m;
    d[2] = wrap(s->psi_rad - a->psi_rad);
    d[3] = s->u_mps - a->u_mps; d[4] = s->v_mps - a->v_mps; d[5] = s->r_radps - a->r_radps;
    for (i = 0; i < 6; i++) if (fabs(d[i]) > e) e = fabs(d[i]);
    return e;
}

static const char *man_name(int k)
{
    return k == 1 ? "turn" : k == 2 ? "arc" : k == 3 ? "brake" : "none";
}

/* ---- 1. headline from every heading ------------------------------------------- */
static int headline_headings(planner_box *b)
{
    scen_t sc;
    char emsg[256];
    int h, k, pass = 0, n = 0;
    printf("\n1. headline (stavanger_north paper) from start headings 0..315 deg, u0 0 and 4 m/s\n");
    printf("%5s %4s %-8s %3s %6s %-6s %4s %10s %8s %8s %8s %8s\n", "hdg", "u0", "status", "ver",
           "err0", "manoe", "it", "energy_J", "t_max", "ocp_ms", "cpu_ms", "wall_ms");
    if (scen_find(SCEN, HEADLINE, "paper", &sc, emsg, sizeof emsg) != 0) return 1;
    for (k = 0; k < 2; k++)
        for (h = 0; h < 360; h += 45) {
            skerry_pose a, g;
            skerry_settings s;
            skerry_result r;
            skerry_info in;
            skerry_status st;
            double e0, c0, w0;
            int ok;
            pose_of(&sc, &a, &g, &s);
            a.psi_rad = h * PI / 180.0;
            a.u_mps = k ? 4.0 : 0.0;
            c0 = bench_cpu_ms(); w0 = bench_now_ms();
            st = skerry_plan(b->p, &a, &g, &s, &r, &in);
            trajcheck_or_exit("bench_replan", &r, &a, s.vessel ? s.vessel->params : NULL);
            c0 = bench_cpu_ms() - c0; w0 = bench_now_ms() - w0;
            e0 = start_error(&r, &a);
            ok = st == SKERRY_OK && in.verified && e0 <= 1e-9;
            pass += ok; n++;
            printf("%5d %4.1f %-8s %3d %6.0e %-6s %4d %10.4g %8.1f %8.1f %8.1f %8.1f%s\n", h,
                   a.u_mps, st == SKERRY_OK ? "ok" : skerry_status_str(st), in.verified, e0,
                   man_name(in.start_manoeuvre), in.iterations, in.energy_J, in.t_max_s,
                   in.ocp_ms, c0, w0, ok ? "" : "  <-- MISSED");
        }
    printf("headline: %d of %d ok, verified and starting at the requested state (target: all)\n",
           pass, n);
    return pass == n ? 0 : 1;
}

/* ---- 2. random scenarios with their own headings -------------------------------- */
static int random_scenarios(void)
{
    static const char *const maps[] = {
        "maps/stavanger_north_osm_clean.geojson",
        "maps/stockholm_vaxholm_osm_clean.geojson",
        "maps/froya_skerries_osm_clean.geojson",
    };
    int mi, bad = 0;
    printf("\n2. random scenarios with their own start headings (at rest) vs heading ignored\n");
    for (mi = 0; mi < 3; mi++) {
        planner_box b;
        char names[64][64], emsg[256];
        int count = 0, i, nrand = 0, ver = 0, both = 0, start_ok = 0;
        double e_own = 0.0, e_ign = 0.0;
        if (box_open(&b, maps[mi]) != 0) return 1;
        if (scen_list(SCEN, maps[mi], names, 64, &count, emsg, sizeof emsg) != 0) return 1;
        for (i = 0; i < count && i < 64; i++) {
            scen_t sc;
            skerry_pose a, g;
            skerry_settings s;
            skerry_result r;
            skerry_info in, in2;
            skerry_status st, st2;
            double lead;
            if (strncmp(names[i], "rand", 4) != 0) continue;
            if (scen_find(SCEN, maps[mi], names[i], &sc, emsg, sizeof emsg) != 0) continue;
            pose_of(&sc, &a, &g, &s);
            st = skerry_plan(b.p, &a, &g, &s, &r, &in);
            trajcheck_or_exit("bench_replan", &r, &a, s.vessel ? s.vessel->params : NULL);
            nrand++;
            if (st == SKERRY_OK && in.verified) ver++;
            if (r.n_trajectory > 0 && start_error(&r, &a) <= 1e-9) start_ok++;
            if (r.n_refined_path < 2 || st != SKERRY_OK) {
                printf("  %-8s %-7s own heading %6.1f deg: %s\n", names[i], "", sc.start_heading_deg,
                       skerry_status_str(st));
                continue;
            }
            lead = atan2(r.refined_path[1].east_m - r.refined_path[0].east_m,
                         r.refined_path[1].north_m - r.refined_path[0].north_m);
            a.psi_rad = lead;
            st2 = skerry_plan(b.p, &a, &g, &s, &r, &in2);
            trajcheck_or_exit("bench_replan", &r, &a, s.vessel ? s.vessel->params : NULL);
            if (st2 == SKERRY_OK && in2.verified) {
                both++;
                e_own += in.energy_J;
                e_ign += in2.energy_J;
            }
        }
        printf("%s: %d of %d verified with their own headings (target >= 19 of 20), first sample "
               "= start in %d; energy on the %d verified both ways: %.4g J own heading vs %.4g J "
               "heading ignored (%+.2f %%)\n", maps[mi], ver, nrand, start_ok, both, e_own, e_ign,
               e_ign > 0 ? 100.0 * (e_own / e_ign - 1.0) : 0.0);
        if (ver * 20 < 19 * nrand || start_ok < ver) bad = 1;
        box_close(&b);
    }
    return bad;
}

/* ---- 3, 4. replans at T = 300 s ---------------------------------------------------- */
static int replans(planner_box *b)
{
    scen_t sc;
    char emsg[256];
    double ratio_x[3], ratio_o[3], ratio_m[3];
    int round, bad = 0, it_max = 0, ver_o = 1, ver_m = 1, warm_all = 1;
    skerry_status st_o = SKERRY_OK;
    double tail_worst = 0.0;
    if (scen_find(SCEN, HEADLINE, "paper", &sc, emsg, sizeof emsg) != 0) return 1;
    printf("\n3./4. replan at T = 300 s on the headline (cold plan, replan; interleaved x3)\n");
    printf("%-6s %-5s %-8s %3s %4s %8s %8s %11s %11s %8s\n", "round", "kind", "status", "ver",
           "it", "ocp_ms", "cold_ms", "energy_J", "prev_tail_J", "d_tail%");
    for (round = 0; round < 3; round++) {
        int kind;
        for (kind = 0; kind < 3; kind++) {
            skerry_pose a, g, cur;
            skerry_settings s;
            skerry_result r;
            skerry_info in, ri;
            skerry_status st;
            double dtail;
            pose_of(&sc, &a, &g, &s);
            st = skerry_plan(b->p, &a, &g, &s, &r, &in);
            trajcheck_or_exit("bench_replan", &r, &a, s.vessel ? s.vessel->params : NULL);
            if (st != SKERRY_OK) { printf("cold plan: %s\n", skerry_status_str(st)); return 1; }
            if (skerry_plan_state_at(b->p, 300.0, &cur, NULL, NULL) != SKERRY_OK) return 1;
            if (kind >= 1) {
                /* the disturbance of the issue (30 m north), and its mirror image */
                cur.north_m += kind == 1 ? 30.0 : -30.0;
                cur.psi_rad += 20.0 * PI / 180.0;
            }
            st = skerry_replan(b->p, 300.0, &cur, &g, &s, &r, &ri);
            trajcheck_or_exit("bench_replan", &r, &cur, s.vessel ? s.vessel->params : NULL);
            dtail = ri.previous_tail_energy_J > 0
                        ? 100.0 * (ri.energy_J / ri.previous_tail_energy_J - 1.0) : NAN;
            printf("%-6d %-5s %-8s %3d %4d %8.1f %8.1f %11.5g %11.5g %8.3f %s\n", round,
                   kind == 1 ? "30,0,20" : kind == 2 ? "-30,0,20" : "exact", st == SKERRY_OK ? "ok" : skerry_status_str(st),
                   ri.verified, ri.iterations, ri.ocp_ms, in.ocp_ms, ri.energy_J,
                   ri.previous_tail_energy_J, dtail,
                   ri.replan == SKERRY_REPLAN_WARM ? "warm" : ri.replan_reason);
            if (ri.replan != SKERRY_REPLAN_WARM) warm_all = 0;
            if (kind == 0) {
                ratio_x[round] = ri.ocp_ms / in.ocp_ms;
                if (ri.iterations > it_max) it_max = ri.iterations;
                if (!(st == SKERRY_OK && ri.verified)) it_max = 1000;
                if (!(fabs(dtail) <= tail_worst)) tail_worst = fabs(dtail);
            } else if (kind == 1) {
                ratio_o[round] = ri.ocp_ms / in.ocp_ms;
                if (!(st == SKERRY_OK && ri.verified)) { ver_o = 0; st_o = st; }
            } else {
                ratio_m[round] = ri.ocp_ms / in.ocp_ms;
                if (!(st == SKERRY_OK && ri.verified)) ver_m = 0;
            }
        }
    }
    {
        double mx = bench_median(ratio_x, 3), mo = bench_median(ratio_o, 3);
        double mm = bench_median(ratio_m, 3);
        printf("exact state: at most %d Ipopt iterations (target <= 5), step 3 median %.1f %% of "
               "the cold plan's (target <= 25 %%), tail energy within %.3f %% (target <= 0.5 %%)\n",
               it_max, 100.0 * mx, tail_worst);
        printf("offset 30,0,20: %s, step 3 median %.1f %% of the cold plan's (target <= 50 %%)\n",
               ver_o ? "verified" : skerry_status_str(st_o), ver_o ? 100.0 * mo : NAN);
        printf("offset -30,0,20 (the mirror image): %s, step 3 median %.1f %% of the cold "
               "plan's%s\n", ver_m ? "verified" : "NOT verified", 100.0 * mm,
               warm_all ? "" : "; some replans fell back to a full plan");
        if (it_max > 5 || mx > 0.25 || !(tail_worst <= 0.5) || !ver_o || mo > 0.5) bad = 1;
    }
    return bad;
}

/* ---- 5. closed loop with an unknown current ---------------------------------------- */
#define CURRENT_N_MPS 0.0
#define CURRENT_E_MPS 0.3
#define SIM_DT 0.05

/* the truth: the model plus a current in the earth frame */
static void truth_step(const skerry_vessel_params *v, double x[6], const double XN[2], double h,
                       double *E)
{
    double k[4][6], y[6], pw[4];
    int s, i;
    for (s = 0; s < 4; s++) {
        const double c = s == 0 ? 0.0 : s == 3 ? 1.0 : 0.5;
        for (i = 0; i < 6; i++) y[i] = x[i] + (s ? c * h * k[s - 1][i] : 0.0);
        sk_vessel_rhs(v, y, XN, k[s]);
        k[s][0] += CURRENT_N_MPS;
        k[s][1] += CURRENT_E_MPS;
        pw[s] = fabs(XN[0] * y[3]) + fabs(XN[1] * y[5]);
    }
    for (i = 0; i < 6; i++) x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    *E += h / 6.0 * (pw[0] + 2.0 * pw[1] + 2.0 * pw[2] + pw[3]);
}

static void closed_loop(planner_box *b, int warm)
{
    scen_t sc;
    char emsg[256];
    skerry_pose a, g, cur;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_status st;
    skerry_vessel_params v;
    double x[6], t = 0.0, T_end, base = 0.0, E = 0.0, ocp = 0.0, tot = 0.0;
    int nrep = 0, nver = 0, it = 0, nwarm = 0;
    if (scen_find(SCEN, HEADLINE, "paper", &sc, emsg, sizeof emsg) != 0) return;
    skerry_vessel_telemetron(&v);
    pose_of(&sc, &a, &g, &s);
    st = skerry_plan(b->p, &a, &g, &s, &r, &in);
    trajcheck_or_exit("bench_replan", &r, &a, s.vessel ? s.vessel->params : NULL);
    if (st != SKERRY_OK) { printf("closed loop: first plan %s\n", skerry_status_str(st)); return; }
    T_end = in.t_max_s;
    x[0] = a.north_m; x[1] = a.east_m; x[2] = a.psi_rad; x[3] = x[4] = x[5] = 0.0;
    while (t < T_end - 1e-9) {
        double t_next = t + 60.0, XN[2];
        if (t_next > T_end - 60.0) t_next = T_end;    /* the last stretch in one go */
        while (t < t_next - 1e-9) {
            double h = SIM_DT;
            if (t + h > t_next) h = t_next - t;
            skerry_plan_state_at(b->p, t - base + 0.5 * h, &cur, &XN[0], &XN[1]);
            truth_step(&v, x, XN, h, &E);
            t += h;
        }
        if (t >= T_end - 1e-9) break;
        cur.north_m = x[0]; cur.east_m = x[1]; cur.psi_rad = x[2];
        cur.u_mps = x[3] < 0.0 ? 0.0 : x[3]; cur.v_mps = x[4]; cur.r_radps = x[5];
        if (warm) {
            st = skerry_replan(b->p, t, &cur, &g, &s, &r, &in);
            trajcheck_or_exit("bench_replan", &r, &cur, s.vessel ? s.vessel->params : NULL);
            if (in.replan == SKERRY_REPLAN_WARM) nwarm++;
        } else {
            skerry_settings sc2 = s;
            sc2.t_max_s = T_end - t;
            st = skerry_plan(b->p, &cur, &g, &sc2, &r, &in);
            trajcheck_or_exit("bench_replan", &r, &cur, sc2.vessel ? sc2.vessel->params : NULL);
            if (st == SKERRY_OK || st == SKERRY_W_BUDGET) base = t;
        }
        nrep++;
        if (loop_detail)
            printf("  t %6.0f %-5s %-10s %s it %3d ver %d start_clear %.1f %s %s\n", t,
                   warm ? "warm" : "cold", st == SKERRY_OK ? "ok" : skerry_status_str(st),
                   in.replan == SKERRY_REPLAN_WARM ? "warm" : in.replan ? "full" : "-",
                   in.iterations, in.verified, in.start_clearance_m, in.replan_reason, in.detail);
        if ((st == SKERRY_OK || st == SKERRY_W_BUDGET) && in.verified) nver++;
        it += in.iterations;
        ocp += in.ocp_ms;
        tot += in.total_ms;
    }
    printf("%-5s %d replans (%d warm), %d verified; Ipopt iterations %d (%.1f per replan); step 3 "
           "%.0f ms, whole calls %.0f ms; energy flown %.4g J; goal miss %.1f m, end speed %.2f m/s\n",
           warm ? "warm" : "cold", nrep, nwarm, nver, it, nrep ? (double)it / nrep : 0.0, ocp, tot,
           E, hypot(x[0] - g.north_m, x[1] - g.east_m), x[3]);
}

static int want(int argc, char **argv, const char *name)
{
    int i, any = 0;
    for (i = 1; i < argc; i++) {
        if (argv[i][0] == '-') continue;
        any = 1;
        if (strcmp(argv[i], name) == 0) return 1;
    }
    return !any;
}

int main(int argc, char **argv)
{
    planner_box b;
    int bad = 0, i;
    double load[3] = { -1, -1, -1 };
    FILE *la;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--native") == 0) backend = skerry_nlp_backend_native();
        else if (strcmp(argv[i], "--node-bounds-only") == 0) node_bounds_only = 1;
        else if (strcmp(argv[i], "--loop-detail") == 0) loop_detail = 1;
        else if (strcmp(argv[i], "headline") && strcmp(argv[i], "replan") &&
                 strcmp(argv[i], "loop") && strcmp(argv[i], "random")) {
            fprintf(stderr, "usage: bench_replan [--native] [--node-bounds-only] [--loop-detail] "
                    "[headline] [replan] [loop] [random]\n");
            return 2;
        }
    }
    if (box_open(&b, HEADLINE) != 0) return 1;
    la = fopen("/proc/loadavg", "r");
    if (la) {
        if (fscanf(la, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
        fclose(la);
    }
    printf("bench_replan: plans from the vessel's state and replans (skerry %s, back end %s, "
           "load average %.2f %.2f %.2f%s)\n", SKERRY_VERSION_STRING,
           backend ? "native" : "default", load[0], load[1], load[2],
           node_bounds_only ? ", state bounds at the nodes only" : "");
    if (want(argc, argv, "headline")) bad |= headline_headings(&b);
    if (want(argc, argv, "replan")) bad |= replans(&b);
    if (want(argc, argv, "loop")) {
        printf("\n5. closed loop along the headline, 0.3 m/s current (east) unknown to the "
               "model, replanning every 60 s\n");
        closed_loop(&b, 0);
        closed_loop(&b, 1);
    }
    box_close(&b);
    if (want(argc, argv, "random")) bad |= random_scenarios();
    /* a missed target is a result to report, not a failure of the program: make bench
       runs the other benches after this one */
    printf("\nbench_replan: %s\n", bad ? "a target was MISSED (see above)" : "all targets met");
    return 0;
}
