/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_pipeline: the seed paper's comparison (Bitar et al. 2019, Table 2) on our
   Stavanger map, the warm-start projection on/off, and the success rate over the
   random scenarios of every bundled clean map. Whole pipeline through the public
   API (skerry_memsize / skerry_create / skerry_set_map / skerry_plan, skerry_info).

   Sections (plain markdown tables on stdout):
   A  stavanger_north / paper: R1 Voronoi dd = 100 m, R2 grid 50 m, R3 grid 270 m
      and R1 without the Gauss-Newton projection, NRUN runs each, interleaved (so a
      change of machine load hits every configuration alike). t_max is fixed for all
      of them to R1's L/U_nom (refined length of R1 / 5 m/s, from a steps-1-2 probe),
      as the paper compares routes at equal t_max. Times: median [min-max]. The
      step 1+2 ratios come from separate steps-1-2 runs made alike for every
      configuration: "cold" right after a sweep through SWEEP_MB of memory (the caches
      hold none of the planner's data, as after a step 3 or other work), "warm" right
      after an identical run (the caches hold it); wall clock (skerry_info) and
      process CPU time of the plan call (robust against a loaded machine). The full
      runs' own step 1+2 times are not compared: each follows a different kind of
      run (R1 follows a step 3, R2 a steps-1-2 run), so their caches differ.
   B  every clean map: rand00..rand19 with the defaults (Voronoi 100 m, t_max automatic,
      budget 10 s), each run once with the projection and once without, interleaved.
      Success = SKERRY_OK and verified. rand00 of the other maps is their headline.
   E  stavanger_north: paper and rand00..rand19 from the warm start vs from a naive
      straight-line guess (settings.initial_guess), Ipopt iterations, status, step-3 time.
   A wall-clock guard stops the projection-off runs of B when the bench has run
   longer than GUARD_S (make bench must finish in 5 minutes with the other benches);
   the output says which runs it skipped.

   Run from the project root (make bench). Exit 1 only if a map or the scenarios
   cannot be loaded; missed targets are printed, not fatal. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "trajcheck.h"
#include "skerry.h"
#include "skerry_port.h"
#include "geojson.h"
#include "scenarios.h"
#include "bench_util.h"

#define SCEN_FILE "maps/scenarios.json"
#define NRUN 9            /* runs of each headline configuration (on the 2-core VM, the R1/R2
                             ratio of medians of 5 ranged 13.9-18.8 % over six runs, of 9
                             14.3-14.9 % over three) */
#define NCONF 4           /* R1, R2, R3, R1 without projection */
#define NRAND 20          /* rand00..rand19 */
#define GUARD_S 120.0     /* skip the projection-off random runs after this (s) */
#define SWEEP_MB 32       /* memory swept before a cold run: 16 x the L2 of a core here */
#define PI 3.14159265358979323846

typedef struct run_t {
    skerry_status st;
    skerry_info info;
    double cpu12_ms;      /* process CPU time of a steps-1-2 run (section A) */
    int done;
} run_t;

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *st_name(skerry_status s)
{
    static const char *const n[] = {
        "ok", "nomem", "capacity", "bad_argument", "map_parse", "map_invalid",
        "start_invalid", "goal_invalid", "no_path", "no_map", "backend", "internal",
        "warmstart_only", "budget", "verify_failed"
    };
    if ((int)s >= 0 && (int)s < (int)(sizeof n / sizeof n[0])) return n[s];
    return "?";
}

static int success(const run_t *r) { return r->done && r->st == SKERRY_OK && r->info.verified; }

/* ---- small statistics ---------------------------------------------------------- */
typedef struct stat3 { double med, lo, hi; int n; } stat3;

static stat3 stats(const double *v, int n)
{
    double t[64];
    stat3 s;
    int i;
    memset(&s, 0, sizeof s);
    if (n <= 0) return s;
    if (n > 64) n = 64;
    for (i = 0; i < n; i++) t[i] = v[i];
    qsort(t, (size_t)n, sizeof t[0], bench_cmp_double);
    s.n = n;
    s.lo = t[0];
    s.hi = t[n - 1];
    s.med = (n % 2) ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    return s;
}

static void fmt_stat(char *b, size_t cap, stat3 s, int prec)
{
    snprintf(b, cap, "%.*f [%.*f-%.*f]", prec, s.med, prec, s.lo, prec, s.hi);
}

/* ---- machine ---------------------------------------------------------------------- */
static void read_line_of(const char *path, const char *key, char *out, size_t cap)
{
    char line[512];
    FILE *f = fopen(path, "r");
    out[0] = 0;
    if (!f) return;
    while (fgets(line, sizeof line, f)) {
        if (!key || strncmp(line, key, strlen(key)) == 0) {
            char *v = key ? strchr(line, ':') : line;
            size_t n;
            if (!v) continue;
            if (key) v++;
            while (*v == ' ' || *v == '\t') v++;
            n = strlen(v);
            while (n > 0 && (v[n - 1] == '\n' || v[n - 1] == '\r')) v[--n] = 0;
            snprintf(out, cap, "%s", v);
            break;
        }
    }
    fclose(f);
}

static void git_head(char *out, size_t cap)
{
    char head[256], path[300];
    read_line_of(".git/HEAD", NULL, head, sizeof head);
    if (strncmp(head, "ref: ", 5) == 0) {
        snprintf(path, sizeof path, ".git/%s", head + 5);
        read_line_of(path, NULL, out, cap);
        if (out[0]) { out[cap > 12 ? 12 : cap - 1] = 0; return; }
        snprintf(out, cap, "unknown (%.40s)", head + 5);
        return;
    }
    if (head[0]) { snprintf(out, cap, "%.12s", head); return; }
    snprintf(out, cap, "unknown");
}

static void print_machine(const char *when)
{
    char model[256], load[128], date[64], rev[64];
    time_t now = time(NULL);
    struct tm tmv;
    long np = sysconf(_SC_NPROCESSORS_ONLN);
    read_line_of("/proc/cpuinfo", "model name", model, sizeof model);
    read_line_of("/proc/loadavg", NULL, load, sizeof load);
    gmtime_r(&now, &tmv);
    strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", &tmv);
    git_head(rev, sizeof rev);
    printf("%s: %s; nproc %ld; cpu %s; load average (1/5/15 min, runnable/total, last pid) %s; "
           "git %s\n", when, date, np, model[0] ? model : "unknown",
           load[0] ? load : "unknown", rev);
}

/* ---- planning ---------------------------------------------------------------------- */
typedef struct bench_t {
    void *buf;
    size_t size;
    skerry_limits lim;
    skerry_port port;
    skerry_planner *p;
    geojson_map gm;
    int loaded;
} bench_t;

static int load_map(bench_t *b, const char *file, const scen_t *sc)
{
    skerry_error err;
    geojson_options go;
    if (b->loaded) { geojson_free(&b->gm); b->loaded = 0; }
    if (skerry_create(&b->lim, b->buf, b->size, &b->port, &b->p) != SKERRY_OK) {
        fprintf(stderr, "bench_pipeline: skerry_create failed\n");
        return -1;
    }
    memset(&go, 0, sizeof go);
    go.has_origin = sc->has_origin; go.lat0_deg = sc->lat0_deg; go.lon0_deg = sc->lon0_deg;
    if (geojson_load_file(file, &go, &b->gm, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_pipeline: %s\n", err.msg);
        return -1;
    }
    b->loaded = 1;
    if (skerry_set_map(b->p, &b->gm.desc, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_pipeline: %s\n", err.msg);
        return -1;
    }
    return 0;
}

static void scen_settings(const scen_t *sc, skerry_settings *s)
{
    skerry_settings_default(s);
    s->clearance_m = sc->clearance_m > 0.0 ? sc->clearance_m : 20.0;
    s->goal_heading_set = sc->goal_heading_set;
}

static run_t plan_one(bench_t *b, const scen_t *sc, const skerry_settings *s)
{
    skerry_pose a, g;
    skerry_result r;
    run_t o;
    double c0;
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    memset(&o, 0, sizeof o);
    a.north_m = sc->start_north_m; a.east_m = sc->start_east_m;
    a.psi_rad = sc->start_heading_deg * PI / 180.0;
    g.north_m = sc->goal_north_m; g.east_m = sc->goal_east_m;
    g.psi_rad = sc->goal_heading_set ? sc->goal_heading_deg * PI / 180.0 : 0.0;
    c0 = cpu_s();
    o.st = skerry_plan(b->p, &a, &g, s, &r, &o.info);
    trajcheck_or_exit("bench_pipeline", &r, &a, s->vessel ? s->vessel->params : NULL);
    o.cpu12_ms = (cpu_s() - c0) * 1e3;
    o.done = 1;
    return o;
}

/* Writes and reads SWEEP_MB of memory (volatile: every access is made), so that the
   caches hold none of the planner's data. */
static void sweep_caches(void)
{
    static volatile unsigned char *buf;
    static unsigned pass;
    size_t i, n = (size_t)SWEEP_MB << 20;
    unsigned sum = 0;
    if (!buf) buf = malloc(n);
    if (!buf) return;
    pass++;
    for (i = 0; i < n; i += 64) buf[i] = (unsigned char)((i >> 6) ^ pass);
    for (i = 0; i < n; i += 64) sum += buf[i];
    buf[0] = (unsigned char)sum;
}

/* ---- section A: the seed's table ---------------------------------------------------- */
static const char *const conf_name[NCONF] = {
    "R1 Voronoi dd=100", "R2 grid 50", "R3 grid 270", "R1, no projection"
};

static void conf_settings(int k, const scen_t *sc, double t_max, skerry_settings *s)
{
    scen_settings(sc, s);
    s->t_max_s = t_max;
    if (k == 1 || k == 2) {
        s->roadmap = SKERRY_ROADMAP_GRID;
        s->dd_m = k == 1 ? 50.0 : 270.0;
    } else {
        s->roadmap = SKERRY_ROADMAP_VORONOI;
        s->dd_m = 100.0;
    }
    s->project_warmstart = k == 3 ? 0 : 1;
    /* the seed's step 1: plain A* on the roadmap as built, without strait nodes (the
       default search refines several candidates; bench_route measures it against
       the exact route) */
    s->search = SKERRY_SEARCH_ASTAR;
    s->roadmap_bridges = 0;
    s->roadmap_straits = 0;
}

#define COL(field) do { for (i = 0; i < NRUN; i++) v[i] = R[k][i].info.field; } while (0)

static int section_a(bench_t *b, const char *file)
{
    static run_t R[NCONF][NRUN], C[3][NRUN], W[3][NRUN];   /* full, cold, warm */
    skerry_settings s;
    scen_t sc;
    char emsg[256], b1[64], b2[64], b3[64], b4[64];
    double v[NRUN], t_max, e[NCONF], len[NCONF], alen[NCONF];
    double cold_w[3], cold_c[3], warm_w[3], warm_c[3];
    int i, k, iters_med[NCONF], ok[NCONF];
    run_t probe;

    if (scen_find(SCEN_FILE, file, "paper", &sc, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_pipeline: %s\n", emsg);
        return -1;
    }
    if (load_map(b, file, &sc) != 0) return -1;
    printf("\n## A. %s, scenario paper: the seed's R1 / R2 / R3 (Table 2)\n\n", file);
    printf("start %.0f N %.0f E heading %.0f deg, goal %.0f N %.0f E; map %d vertices, %d rings\n",
           sc.start_north_m, sc.start_east_m, sc.start_heading_deg, sc.goal_north_m,
           sc.goal_east_m, b->gm.desc.npts, b->gm.desc.nrings);
    conf_settings(0, &sc, 0.0, &s);
    s.steps = 2;
    probe = plan_one(b, &sc, &s);
    if (probe.st != SKERRY_OK || !(probe.info.t_max_s > 0.0)) {
        printf("R1 steps-1-2 probe failed: %s; section A skipped\n", st_name(probe.st));
        return 0;
    }
    t_max = probe.info.t_max_s;
    printf("t_max fixed for R1, R2, R3 to R1's L/U_nom = %.1f m / %.1f m/s = %.1f s "
           "(the paper compares routes at equal t_max); clearance %.0f m; budget %.0f s; "
           "%d runs of each configuration, interleaved\n\n",
           probe.info.refined_length_m, s.u_nom_mps, t_max, s.clearance_m, s.budget_s, NRUN);

    for (i = 0; i < NRUN; i++)
        for (k = 0; k < NCONF; k++) {
            conf_settings(k, &sc, t_max, &s);
            R[k][i] = plan_one(b, &sc, &s);
            if (k < 3) {
                s.steps = 2;
                sweep_caches();
                C[k][i] = plan_one(b, &sc, &s);
                W[k][i] = plan_one(b, &sc, &s);
            }
        }

    printf("Times in ms, median [min-max] of %d full runs (wall clock of the plan call, "
           "from skerry_info; each row's runs follow a different kind of run, so the step "
           "1+2 comparison further down uses separate steps-1-2 runs made alike).\n\n", NRUN);
    printf("| configuration | gens | nodes | edges | step 1 ms | step 2 ms | step 3 ms | "
           "total ms |\n|---|---:|---:|---:|---|---|---|---|\n");
    for (k = 0; k < NCONF; k++) {
        const skerry_info *f = &R[k][0].info;
        COL(roadmap_ms); fmt_stat(b1, sizeof b1, stats(v, NRUN), 1);
        COL(refine_ms); fmt_stat(b2, sizeof b2, stats(v, NRUN), 2);
        COL(ocp_ms); fmt_stat(b3, sizeof b3, stats(v, NRUN), 0);
        COL(total_ms); fmt_stat(b4, sizeof b4, stats(v, NRUN), 0);
        printf("| %s | %d | %d | %d | %s | %s | %s | %s |\n", conf_name[k], f->generators,
               f->roadmap_nodes, f->roadmap_edges, b1, b2, b3, b4);
    }

    printf("\nResults (status and verified: runs out of %d; the other columns from the "
           "first run, with the spread over the runs where it varies).\n\n", NRUN);
    printf("| configuration | status | verified | Ipopt it | proj it | N | t_max s | "
           "energy J | objective J | A* path m | refined m | min clear m | high-water MB |\n"
           "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (k = 0; k < NCONF; k++) {
        const skerry_info *f = &R[k][0].info;
        stat3 it, en;
        int nok = 0, nver = 0, same = 1;
        char stbuf[64], itb[32], enb[48];
        for (i = 0; i < NRUN; i++) {
            if (R[k][i].st == SKERRY_OK) nok++;
            if (R[k][i].info.verified) nver++;
            if (R[k][i].st != R[k][0].st) same = 0;
        }
        COL(iterations); it = stats(v, NRUN);
        COL(energy_J); en = stats(v, NRUN);
        if (same) snprintf(stbuf, sizeof stbuf, "%s %d/%d", st_name(R[k][0].st), NRUN, NRUN);
        else snprintf(stbuf, sizeof stbuf, "ok %d/%d (mixed)", nok, NRUN);
        if (it.lo == it.hi) snprintf(itb, sizeof itb, "%.0f", it.med);
        else snprintf(itb, sizeof itb, "%.0f [%.0f-%.0f]", it.med, it.lo, it.hi);
        if (en.hi - en.lo <= 1e-9 * en.hi) snprintf(enb, sizeof enb, "%.4e", en.med);
        else snprintf(enb, sizeof enb, "%.4e [%.4e-%.4e]", en.med, en.lo, en.hi);
        printf("| %s | %s | %d/%d | %s | %d | %d | %.1f | %s | %.4e | %.0f | %.0f | %.2f | %.2f |\n",
               conf_name[k], stbuf, nver, NRUN, itb, f->project_iterations, f->intervals,
               f->t_max_s, enb, f->objective, f->roadmap_length_m, f->refined_length_m,
               f->min_clearance_m, (double)f->memory_bytes / 1048576.0);
        iters_med[k] = (int)(it.med + 0.5);
        ok[k] = nok == NRUN && nver == NRUN;
        e[k] = en.med;
        len[k] = f->refined_length_m;
        alen[k] = f->roadmap_length_m;
    }

    for (k = 0; k < 3; k++) {
        double w[NRUN], c[NRUN], w2[NRUN], c2[NRUN];
        for (i = 0; i < NRUN; i++) {
            w[i] = C[k][i].info.roadmap_ms + C[k][i].info.refine_ms;
            c[i] = C[k][i].cpu12_ms;
            w2[i] = W[k][i].info.roadmap_ms + W[k][i].info.refine_ms;
            c2[i] = W[k][i].cpu12_ms;
        }
        cold_w[k] = stats(w, NRUN).med; cold_c[k] = stats(c, NRUN).med;
        warm_w[k] = stats(w2, NRUN).med; warm_c[k] = stats(c2, NRUN).med;
    }
    printf("\nStep 1+2 of separate steps-1-2 runs, median of %d: cold (after a %d MB sweep) "
           "R1 %.2f / R2 %.2f / R3 %.2f ms wall, %.2f / %.2f / %.2f ms CPU; warm (after an "
           "identical run) R1 %.2f / R2 %.2f / R3 %.2f ms wall, %.2f / %.2f / %.2f ms CPU\n\n",
           NRUN, SWEEP_MB,
           cold_w[0], cold_w[1], cold_w[2], cold_c[0], cold_c[1], cold_c[2],
           warm_w[0], warm_w[1], warm_w[2], warm_c[0], warm_c[1], warm_c[2]);
    printf("| comparison (same run) | measured | target | verdict |\n|---|---|---|---|\n");
    {
        static const char *const lab[4] = { "cold, wall", "cold, CPU", "warm, wall", "warm, CPU" };
        const double *num[4] = { cold_w, cold_c, warm_w, warm_c };
        for (i = 0; i < 4; i++)
            printf("| R1 step 1+2 time / R2's (%s) | %.1f %% | <= 15 %% | %s |\n", lab[i],
                   100.0 * num[i][0] / num[i][1], num[i][0] <= 0.15 * num[i][1] ? "met" : "MISSED");
    }
    {
        double s1[2];
        for (k = 0; k < 2; k++) {
            for (i = 0; i < NRUN; i++) v[i] = C[k][i].info.roadmap_ms;
            s1[k] = stats(v, NRUN).med;
        }
        printf("| R1 step 1 time alone / R2's (cold, wall) | %.1f %% (%.2f vs %.2f ms) | | |\n",
               100.0 * s1[0] / s1[1], s1[0], s1[1]);
    }
    printf("| R1 energy vs R2 | %+.3f %% (%.4e vs %.4e J) | within 2 %% | %s |\n",
           100.0 * (e[0] - e[1]) / e[1], e[0], e[1],
           (ok[0] && ok[1] && e[0] <= 1.02 * e[1] && e[0] >= 0.98 * e[1]) ? "met" : "MISSED");
    printf("| R3 A* path vs R2's (both grids) | %+.1f %% (%.0f vs %.0f m) | | %s |\n",
           100.0 * (alen[2] - alen[1]) / alen[1], alen[2], alen[1],
           alen[2] > 1.01 * alen[1] ? "R3's roadmap route is longer" : "same roadmap route");
    printf("| R3 refined route vs R1 | %+.1f %% (%.0f vs %.0f m) | longer | %s |\n",
           100.0 * (len[2] - len[0]) / len[0], len[2], len[0],
           len[2] > 1.01 * len[0] ? "longer" : "NOT longer");
    printf("| R3 energy vs R1 | %+.1f %% (%.4e vs %.4e J) | higher | %s |\n",
           100.0 * (e[2] - e[0]) / e[0], e[2], e[0],
           (ok[2] && e[2] > 1.01 * e[0]) ? "higher" : "NOT higher");
    printf("| Ipopt iterations R1 / R2 / R3 | %d / %d / %d | (seed 72 / 58 / 43) | |\n",
           iters_med[0], iters_med[1], iters_med[2]);
    if (len[2] > 1.01 * len[0])
        printf("\nR3: the refined route of the 270 m grid is longer than R1's (%.0f vs %.0f m): it "
               "keeps the longer channel its A* path took; at the same t_max that means a higher "
               "speed and %+.1f %% energy. The seed's R3 result reproduces.\n",
               len[2], len[0], 100.0 * (e[2] - e[0]) / e[0]);
    else if (alen[2] > 1.01 * alen[1])
        printf("\nR3: the 270 m grid's A* path is %.0f %% longer than the 50 m grid's (%.0f vs %.0f m: "
               "the coarse roadmap takes a longer channel), but step 2 brings the refined route "
               "back to R1's (%.0f vs %.0f m), so R3's energy equals R1's: the seed's R3 result "
               "(longer route, higher energy) does NOT reproduce here, because of step 2's "
               "refinement, not step 1.\n", 100.0 * (alen[2] - alen[1]) / alen[1], alen[2],
               alen[1], len[2], len[0]);
    else
        printf("\nR3: on this map the 270 m grid's A* path is as short as the 50 m grid's (%.0f vs "
               "%.0f m) and the refined route equals R1's (%.0f vs %.0f m): the coarse grid still "
               "finds the passage, and the seed's R3 result does NOT reproduce here.\n",
               alen[2], alen[1], len[2], len[0]);
    {
        double m_on, m_off;
        k = 0; COL(ocp_ms); m_on = stats(v, NRUN).med;
        k = 3; COL(ocp_ms); m_off = stats(v, NRUN).med;
        printf("\nProjection on vs off, headline R1 (same runs as above): Ipopt iterations %d vs %d; "
               "step 3 median %.0f vs %.0f ms.\n", iters_med[0], iters_med[3], m_on, m_off);
    }
    return 0;
}

/* ---- section B: random scenarios ---------------------------------------------------- */
typedef struct map_sum {
    const char *file;
    int nscen, ok, okn, pairs, skipped;
    double med_total_ms;
    long it_on, it_off;
    double ocp_on, ocp_off;
    run_t head;
    char headname[64];
    run_t on[NRAND];      /* the projection-on (default) runs, for section E */
    char rn[NRAND][64];
} map_sum;

static int section_b(bench_t *b, const char *file, double t_start, map_sum *ms)
{
    static run_t on[NRAND], off[NRAND];
    static char names[64][64], rn[NRAND][64];
    skerry_settings s;
    scen_t sc;
    char emsg[256];
    double tot[NRAND];
    int count = 0, i, nr = 0, ntot = 0;

    memset(ms, 0, sizeof *ms);
    ms->file = file;
    skerry_settings_default(&s);
    if (scen_list(SCEN_FILE, file, names, 64, &count, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_pipeline: %s\n", emsg);
        return -1;
    }
    for (i = 0; i < count && i < 64; i++) {
        if (strncmp(names[i], "rand", 4) != 0) continue;
        if (nr >= NRAND) break;
        if (scen_find(SCEN_FILE, file, names[i], &sc, emsg, sizeof emsg) != 0) {
            fprintf(stderr, "bench_pipeline: %s\n", emsg);
            return -1;
        }
        if (nr == 0 && load_map(b, file, &sc) != 0) return -1;
        scen_settings(&sc, &s);
        on[nr] = plan_one(b, &sc, &s);
        memset(&off[nr], 0, sizeof off[nr]);
        if (mono_s() - t_start < GUARD_S) {
            s.project_warmstart = 0;
            off[nr] = plan_one(b, &sc, &s);
        } else {
            ms->skipped++;
        }
        if (nr == 0) { ms->head = on[0]; snprintf(ms->headname, sizeof ms->headname, "%.63s", names[i]); }
        snprintf(rn[nr], sizeof rn[nr], "%.63s", names[i]);
        nr++;
    }
    ms->nscen = nr;
    for (i = 0; i < nr; i++) { ms->on[i] = on[i]; memcpy(ms->rn[i], rn[i], sizeof rn[i]); }
    printf("\n### %s: %d random scenarios, defaults (Voronoi 100 m, t_max = L/5 m/s, "
           "budget %.0f s)\n\n", file, nr, s.budget_s);
    printf("| scenario | status | verified | Ipopt it | step 3 ms | total ms | energy J | "
           "no proj: status | it | step 3 ms |\n|---|---|---:|---:|---:|---:|---:|---|---:|---:|\n");
    for (i = 0; i < nr; i++) {
        const skerry_info *f = &on[i].info;
        printf("| %s | %s | %d | %d | %.0f | %.0f | %.4e |", rn[i], st_name(on[i].st),
               f->verified, f->iterations, f->ocp_ms, f->total_ms, f->energy_J);
        if (off[i].done)
            printf(" %s | %d | %.0f |\n", st_name(off[i].st), off[i].info.iterations,
                   off[i].info.ocp_ms);
        else
            printf(" skipped (time guard) | | |\n");
        if (success(&on[i])) ms->ok++;
        if (success(&off[i])) ms->okn++;
        tot[ntot++] = f->total_ms;
        if (off[i].done) {
            ms->pairs++;
            ms->it_on += f->iterations;
            ms->it_off += off[i].info.iterations;
            ms->ocp_on += f->ocp_ms;
            ms->ocp_off += off[i].info.ocp_ms;
        }
    }
    ms->med_total_ms = stats(tot, ntot).med;
    printf("\n%s: converged and verified %d/%d (target >= 18/20: %s); median total %.0f ms\n",
           file, ms->ok, nr, ms->ok >= 18 ? "met" : "MISSED", ms->med_total_ms);
    for (i = 0; i < nr; i++) {
        if (success(&on[i])) continue;
        printf("- failure %s: status %s (%s); Ipopt %d iterations, solver: %s; verified %d, "
               "max defect %.2e, min clearance %.2f m, goal error %.3f m, N %d, t_max %.1f s, "
               "step 3 %.0f ms\n", rn[i], st_name(on[i].st), skerry_status_str(on[i].st),
               on[i].info.iterations,
               on[i].info.solver_status_text ? on[i].info.solver_status_text : "",
               on[i].info.verified, on[i].info.max_defect, on[i].info.min_clearance_m,
               on[i].info.goal_error_m, on[i].info.intervals, on[i].info.t_max_s,
               on[i].info.ocp_ms);
    }
    return 0;
}

/* ---- section E: warm start vs a naive straight-line guess ---------------------------
   stavanger_north: paper (defaults) and rand00..rand19, each planned with the step-2
   warm start (initial_guess 0) and with the straight line start -> goal at constant
   speed (initial_guess 1) on the same NLP (same corridors, t_max, N; projection on as
   by default). The warm-start runs of the random scenarios are those of section B
   (the same settings); paper runs both here. A straight-guess run that hits the 10 s
   budget counts as not converged. Guard: the straight-guess runs stop after E_GUARD_S
   of their own wall time (the rest reported as skipped). */
#define E_GUARD_S 55.0

static int section_e(bench_t *b, const char *file, const map_sum *ms)
{
    static run_t W[NRAND + 1], G[NRAND + 1];
    static char nm[NRAND + 1][64];
    skerry_settings s;
    scen_t sc;
    char emsg[256];
    double tg = 0.0, t1;
    long itw = 0, itg = 0, pit_w = 0, pit_g = 0;
    double ocw = 0.0, ocg = 0.0;
    int i, n = 0, okw = 0, okg = 0, pairs = 0, skipped = 0, fewer = 0, both = 0;

    if (scen_find(SCEN_FILE, file, "paper", &sc, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_pipeline: %s\n", emsg);
        return -1;
    }
    if (load_map(b, file, &sc) != 0) return -1;
    scen_settings(&sc, &s);
    snprintf(nm[0], sizeof nm[0], "paper");
    W[0] = plan_one(b, &sc, &s);
    s.initial_guess = 1;
    t1 = mono_s();
    G[0] = plan_one(b, &sc, &s);
    tg += mono_s() - t1;
    n = 1;
    for (i = 0; i < ms->nscen && i < NRAND; i++) {
        if (scen_find(SCEN_FILE, file, ms->rn[i], &sc, emsg, sizeof emsg) != 0) {
            fprintf(stderr, "bench_pipeline: %s\n", emsg);
            return -1;
        }
        snprintf(nm[n], sizeof nm[n], "%.63s", ms->rn[i]);
        W[n] = ms->on[i];
        memset(&G[n], 0, sizeof G[n]);
        if (tg < E_GUARD_S) {
            scen_settings(&sc, &s);
            s.initial_guess = 1;
            t1 = mono_s();
            G[n] = plan_one(b, &sc, &s);
            tg += mono_s() - t1;
        } else {
            skipped++;
        }
        n++;
    }
    printf("\n## E. %s: Ipopt from the warm start vs from a naive straight-line guess\n\n", file);
    printf("Same NLP (corridors, t_max, N of the warm start), projection on, budget 10 s; "
           "straight = settings.initial_guess 1 (start -> goal at constant speed L/t_max). "
           "Warm-start runs of rand* are section B's.\n\n");
    printf("| scenario | N | warm: status | verified | Ipopt it | step 3 ms | "
           "straight: status | verified | Ipopt it | step 3 ms |\n"
           "|---|---:|---|---:|---:|---:|---|---:|---:|---:|\n");
    for (i = 0; i < n; i++) {
        const skerry_info *w = &W[i].info, *g = &G[i].info;
        printf("| %s | %d | %s | %d | %d | %.0f |", nm[i], w->intervals, st_name(W[i].st),
               w->verified, w->iterations, w->ocp_ms);
        if (G[i].done)
            printf(" %s | %d | %d | %.0f |\n", st_name(G[i].st), g->verified, g->iterations,
                   g->ocp_ms);
        else
            printf(" skipped (time guard) | | | |\n");
        if (success(&W[i])) okw++;
        if (!G[i].done) continue;
        pairs++;
        if (success(&G[i])) okg++;
        itw += w->iterations; itg += g->iterations;
        ocw += w->ocp_ms; ocg += g->ocp_ms;
        if (success(&W[i]) && success(&G[i])) {
            both++;
            pit_w += w->iterations; pit_g += g->iterations;
            if (w->iterations < g->iterations) fewer++;
        }
    }
    printf("\nconverged + verified: warm start %d/%d, straight guess %d/%d (of %d pairs)\n",
           okw, n, okg, pairs, pairs);
    printf("totals over the %d pairs (all statuses): Ipopt iterations warm %ld / straight %ld; "
           "step 3 %.1f s / %.1f s\n", pairs, itw, itg, ocw / 1e3, ocg / 1e3);
    printf("over the %d pairs where both converged and verified: iterations warm %ld / "
           "straight %ld; warm start fewer in %d/%d (target: fewer: %s)\n", both, pit_w, pit_g,
           fewer, both, (both > 0 && pit_w < pit_g && okw >= okg) ? "met" : "MISSED");
    if (skipped) printf("%d straight-guess runs skipped by the %.0f s time guard.\n", skipped, E_GUARD_S);
    else printf("No run skipped by the time guard (straight-guess runs: %.1f s).\n", tg);
    return 0;
}

int main(void)
{
    static const char *const maps[] = {
        "maps/stavanger_north_osm_clean.geojson",
        "maps/stockholm_vaxholm_osm_clean.geojson",
        "maps/froya_skerries_osm_clean.geojson",
    };
    enum { NMAP = (int)(sizeof maps / sizeof maps[0]) };
    static map_sum ms[NMAP];
    bench_t b;
    double t0 = mono_s();
    int i, bad = 0, okall = 0, nall = 0, pairs = 0, skipped = 0;
    long it_on = 0, it_off = 0;
    double ocp_on = 0.0, ocp_off = 0.0;

    memset(&b, 0, sizeof b);
    skerry_limits_default(&b.lim);
    b.size = skerry_memsize(&b.lim);
    b.buf = malloc(b.size);
    if (!b.size || !b.buf) { fprintf(stderr, "bench_pipeline: out of memory\n"); return 1; }
    skerry_port_posix(&b.port, SKERRY_LOG_ERROR);

    printf("# bench_pipeline: whole pipeline through the public API (skerry %s)\n\n",
           SKERRY_VERSION_STRING);
    print_machine("start");
    printf("pool: skerry_memsize(default limits) = %.1f MB, one buffer for every map\n",
           (double)b.size / 1048576.0);

    if (section_a(&b, maps[0]) != 0) bad = 1;

    printf("\n## B. Random scenarios rand00-rand19 of each clean map, projection on and off\n");
    for (i = 0; i < NMAP; i++) if (section_b(&b, maps[i], t0, &ms[i]) != 0) bad = 1;

    printf("\n## C. Headline scenario of each map (one run, defaults; for the other maps "
           "their first scenario, the rand00 run of B)\n\n");
    printf("| map | scenario | status | verified | gens | nodes | step 1 ms | step 2 ms | "
           "step 3 ms | Ipopt it | energy J | objective J | A* path m | refined m | "
           "high-water MB |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (i = 1; i < NMAP; i++) {
        const skerry_info *f = &ms[i].head.info;
        if (!ms[i].nscen) continue;
        printf("| %s | %s | %s | %d | %d | %d | %.1f | %.2f | %.0f | %d | %.4e | %.4e | %.0f | "
               "%.0f | %.2f |\n", ms[i].file, ms[i].headname, st_name(ms[i].head.st),
               f->verified, f->generators, f->roadmap_nodes, f->roadmap_ms, f->refine_ms,
               f->ocp_ms, f->iterations, f->energy_J, f->objective, f->roadmap_length_m,
               f->refined_length_m, (double)f->memory_bytes / 1048576.0);
    }

    printf("\n## D. Summary over the random scenarios\n\n");
    printf("| map | converged + verified | median total ms | no projection: converged + verified | "
           "Ipopt it, proj on / off | step 3 s, proj on / off | pairs |\n"
           "|---|---|---:|---|---|---|---:|\n");
    for (i = 0; i < NMAP; i++) {
        printf("| %s | %d/%d | %.0f | %d/%d | %ld / %ld | %.1f / %.1f | %d |\n", ms[i].file,
               ms[i].ok, ms[i].nscen, ms[i].med_total_ms, ms[i].okn, ms[i].pairs,
               ms[i].it_on, ms[i].it_off, ms[i].ocp_on / 1e3, ms[i].ocp_off / 1e3, ms[i].pairs);
        okall += ms[i].ok; nall += ms[i].nscen; pairs += ms[i].pairs;
        skipped += ms[i].skipped;
        it_on += ms[i].it_on; it_off += ms[i].it_off;
        ocp_on += ms[i].ocp_on; ocp_off += ms[i].ocp_off;
    }
    printf("| all | %d/%d | | | %ld / %ld | %.1f / %.1f | %d |\n", okall, nall, it_on, it_off,
           ocp_on / 1e3, ocp_off / 1e3, pairs);
    printf("\nProjection sums are over the pairs that ran both ways (all statuses). ");
    if (skipped) printf("%d projection-off runs skipped by the %.0f s time guard.\n", skipped, GUARD_S);
    else printf("No run skipped by the time guard.\n");
    printf("\n");
    if (ms[0].nscen && section_e(&b, maps[0], &ms[0]) != 0) bad = 1;
    printf("\n");
    print_machine("end");
    printf("bench_pipeline: %.1f s\n", mono_s() - t0);
    if (b.loaded) geojson_free(&b.gm);
    free(b.buf);
    return bad;
}
