/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_native: the native NLP back end against Ipopt, side by side in one run.
 *
 * Every plan goes through the public API with settings.backend set to a recording
 * wrapper around either back end, so both solve the same NLP (same corridors, same
 * projected warm start) built by the planner; runs alternate Ipopt, native, Ipopt,
 * native, ... so that the machine's load affects both alike.
 *
 *   1. headline (stavanger_north / paper): HEAD_RUNS pairs; objective, verification,
 *      iterations, solver time and time per iteration of each, and the step-3 ratio
 *      native / Ipopt (median over the pairs; step 3 = the back end's solve);
 *   2. every scenario of maps/scenarios.json, one pair each: converged + verified per
 *      back end, objective difference, and the median step-3 ratio per map.
 *
 * usage: bench_native [quick | sweep [naive] | naive | MAP SCENARIO [v|n]]   (run from the repository root)
 *   quick: the headline only, 3 pairs. sweep: the native back end alone on every scenario
 *   (status, iterations, objective, CPU ms, restoration iterations; for comparing
 *   solver settings); "sweep naive": the same from the naive straight-line guess
 *   (settings.initial_guess = 1) instead of the step-2 warm start; naive: every
 *   scenario with both back ends from that guess.
 *   MAP SCENARIO: one scenario, v: per-iteration log, n: the native back end only, its
 *   solve repeated 20 times (for profiling).
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "trajcheck.h"
#include "skerry.h"
#include "skerry_stage.h"
#include "skerry_port.h"
#include "geojson.h"
#include "scenarios.h"
#include "nlp.h"

#define SCEN_FILE "maps/scenarios.json"
#define HEAD_RUNS 5
#define PI 3.14159265358979323846

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double mono_s(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmpd(const void *x, const void *y)
{
    double a = *(const double *)x, c = *(const double *)y;
    return a < c ? -1 : a > c;
}

static double median(double *v, int n)
{
    if (n <= 0) return NAN;
    qsort(v, (size_t)n, sizeof *v, cmpd);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct rec_be {
    struct skerry_nlp_backend be;
    const struct skerry_nlp_backend *inner;
    skerry_nlp_result last;
    double cpu_ms;           /* process CPU time of the last solve */
    int calls, verbose, repeat;   /* repeat > 1: solve that many times (profiling) */
    int naive;                    /* settings.initial_guess = 1 (the naive guess) */
    skerry_nlp_problem *prob;
    int (*user_iter)(void *, int, double, double, double, const double *);
} rec_be;

static int log_iter(void *ctx, int it, double obj, double pr, double du, const double *w)
{
    (void)ctx; (void)w;
    printf("   it %3d  obj %.10e  inf_pr %.3e  inf_du %.3e\n", it, obj, pr, du);
    return 0;
}

static skerry_status rec_solve(void *ctx, skerry_nlp_problem *prob,
                               const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    rec_be *r = ctx;
    skerry_status st;
    double c0;
    if (r->verbose) prob->on_iteration = log_iter;
    if (r->repeat > 1) {
        printf("NLP: n %d, m %d, nnz_jac %d, nnz_hess %d\n", prob->n, prob->m, prob->nnz_jac,
               prob->nnz_hess);
        double *w0 = malloc(sizeof(double) * (size_t)prob->n);
        int k;
        if (!w0) return SKERRY_E_NOMEM;
        memcpy(w0, prob->w0, sizeof(double) * (size_t)prob->n);
        double tk[64], t1;
        for (k = 1; k < r->repeat; k++) {
            t1 = cpu_s();
            (void)r->inner->solve(r->inner->ctx, prob, opt, res);
            memcpy(prob->w0, w0, sizeof(double) * (size_t)prob->n);
            if (k - 1 < 64) tk[k - 1] = 1e3 * (cpu_s() - t1);
        }
        free(w0);
        printf("%d repeated solves: median %.2f ms CPU\n", r->repeat - 1,
               median(tk, r->repeat - 1 < 64 ? r->repeat - 1 : 64));
    }
    c0 = cpu_s();
    st = r->inner->solve(r->inner->ctx, prob, opt, res);
    r->cpu_ms = 1e3 * (cpu_s() - c0);
    r->last = *res;
    r->calls++;
    return st;
}

typedef struct run_t {
    skerry_status st;
    skerry_info info;
    skerry_nlp_result nr;
    double cpu_ms;       /* the back end's solve, process CPU time */
    int ok;              /* SKERRY_OK and verified */
} run_t;

typedef struct bench_t {
    skerry_limits lim;
    void *buf; size_t size;
    skerry_port port;
    skerry_planner *p;
    geojson_map gm; int loaded;
    skerry_nlp_native nat;
    void *work; size_t work_size;
    rec_be ri, rn;
} bench_t;

static int load_map(bench_t *b, const char *file, const scen_t *sc)
{
    skerry_error err;
    geojson_options go;
    if (b->loaded) { geojson_free(&b->gm); b->loaded = 0; }
    if (skerry_create(&b->lim, b->buf, b->size, &b->port, &b->p) != SKERRY_OK) return -1;
    memset(&go, 0, sizeof go);
    go.has_origin = sc->has_origin; go.lat0_deg = sc->lat0_deg; go.lon0_deg = sc->lon0_deg;
    if (geojson_load_file(file, &go, &b->gm, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_native: %s\n", err.msg);
        return -1;
    }
    b->loaded = 1;
    if (skerry_set_map(b->p, &b->gm.desc, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_native: %s\n", err.msg);
        return -1;
    }
    return 0;
}

static run_t plan_with(bench_t *b, const scen_t *sc, rec_be *r)
{
    skerry_settings s;
    skerry_pose a, g;
    skerry_result res;
    run_t o;
    memset(&o, 0, sizeof o);
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    skerry_settings_default(&s);
    s.clearance_m = sc->clearance_m > 0.0 ? sc->clearance_m : 20.0;
    s.goal_heading_set = sc->goal_heading_set;
    s.budget_s = 0.0;          /* measure the solvers, not the budget */
    s.backend = &r->be;
    s.initial_guess = r->naive;
    a.north_m = sc->start_north_m; a.east_m = sc->start_east_m;
    a.psi_rad = sc->start_heading_deg * PI / 180.0;
    g.north_m = sc->goal_north_m; g.east_m = sc->goal_east_m;
    g.psi_rad = sc->goal_heading_set ? sc->goal_heading_deg * PI / 180.0 : 0.0;
    r->calls = 0;
    memset(&r->last, 0, sizeof r->last);
    o.st = skerry_plan(b->p, &a, &g, &s, &res, &o.info);
    trajcheck_or_exit("bench_native", &res, &a, s.vessel ? s.vessel->params : NULL);
    o.nr = r->last;
    o.cpu_ms = r->cpu_ms;
    o.ok = o.st == SKERRY_OK && o.info.verified && r->calls == 1;
    return o;
}


static void print_pair(const char *name, const run_t *ri, const run_t *rn)
{
    double rel = ri->info.objective != 0.0
               ? (rn->info.objective - ri->info.objective) / fabs(ri->info.objective) : NAN;
    printf("| %s | %s %d | %d | %.1f | %.2f | %.1f | %s %d | %d | %.1f | %.2f | %.1f | %+.2e | %.3f | %.3f |\n",
           name, skerry_status_str(ri->st), ri->info.verified, ri->nr.iterations, ri->cpu_ms,
           ri->nr.iterations > 0 ? ri->cpu_ms / ri->nr.iterations : 0.0, ri->nr.solver_ms,
           skerry_status_str(rn->st), rn->info.verified, rn->nr.iterations, rn->cpu_ms,
           rn->nr.iterations > 0 ? rn->cpu_ms / rn->nr.iterations : 0.0, rn->nr.solver_ms, rel,
           ri->cpu_ms > 0 ? rn->cpu_ms / ri->cpu_ms : NAN,
           ri->nr.solver_ms > 0 ? rn->nr.solver_ms / ri->nr.solver_ms : NAN);
}

static const char *HDR =
    "| scenario | Ipopt status, verified | it | CPU ms | CPU ms/it | wall ms | native status, "
    "verified | it | CPU ms | CPU ms/it | wall ms | objective rel. diff | step-3 ratio CPU | wall |\n"
    "|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";

static int one(bench_t *b, const char *map, const char *name, int runs, int verbose)
{
    scen_t sc;
    char err[256];
    double rat[32], ratw[32];
    int i, nr = 0;
    run_t ri, rn;
    if (scen_find(SCEN_FILE, map, name, &sc, err, sizeof err) != 0) {
        fprintf(stderr, "bench_native: %s\n", err);
        return -1;
    }
    if (load_map(b, map, &sc) != 0) return -1;
    printf("%s", HDR);
    for (i = 0; i < runs && i < 32; i++) {
        b->ri.verbose = b->rn.verbose = verbose;
        if (verbose) printf("Ipopt:\n");
        if (verbose == 2) { memset(&ri, 0, sizeof ri); b->rn.repeat = 20; b->rn.verbose = 0; }
        else ri = plan_with(b, &sc, &b->ri);
        if (verbose) printf("native:\n");
        rn = plan_with(b, &sc, &b->rn);
        print_pair(name, &ri, &rn);
        if (rn.nr.status != SKERRY_OK || ri.nr.status != SKERRY_OK)
            printf("  (Ipopt: %s; native: %s)\n", ri.nr.text ? ri.nr.text : "",
                   rn.nr.text ? rn.nr.text : "");
        if (ri.cpu_ms > 0 && ri.nr.solver_ms > 0) {
            rat[nr] = rn.cpu_ms / ri.cpu_ms;
            ratw[nr++] = rn.nr.solver_ms / ri.nr.solver_ms;
        }
    }
    printf("\n%s / %s: median step-3 ratio native / Ipopt over %d pairs: CPU %.3f, wall %.3f "
           "(target <= 0.15); native: KKT steps %.1f ms, callbacks %.1f ms of %.1f ms wall; work %zu bytes\n",
           map, name, nr, median(rat, nr), median(ratw, nr), rn.nr.kkt_ms, rn.info.callback_ms, rn.nr.solver_ms,
           rn.nr.work_used_bytes);
    return 0;
}

static int all_scenarios(bench_t *b, int native_only)
{
    static const char *const maps[] = {
        "maps/stavanger_north_osm_clean.geojson",
        "maps/stockholm_vaxholm_osm_clean.geojson",
        "maps/froya_skerries_osm_clean.geojson",
    };
    static char names[64][64];
    unsigned mi;
    int tot_i = 0, tot_n = 0, tot_both = 0, tot_only_i = 0, tot_s = 0;
    long tot_it = 0;
    double tot_ms = 0.0;
    printf("\n## Every scenario of %s (one pair each)\n\n", SCEN_FILE);
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++) {
        double rat[64];
        int count = 0, i, nr = 0, oki = 0, okn = 0;
        char err[256];
        if (scen_list(SCEN_FILE, maps[mi], names, 64, &count, err, sizeof err) != 0) {
            fprintf(stderr, "bench_native: %s\n", err);
            return -1;
        }
        printf("\n### %s\n\n%s", maps[mi], HDR);
        for (i = 0; i < count && i < 64; i++) {
            scen_t sc;
            run_t ri, rn;
            if (scen_find(SCEN_FILE, maps[mi], names[i], &sc, err, sizeof err) != 0) return -1;
            if (i == 0 && load_map(b, maps[mi], &sc) != 0) return -1;
            b->ri.verbose = b->rn.verbose = 0;
            if (native_only) {
                rn = plan_with(b, &sc, &b->rn);
                printf("%s %s %d %d %.12e %.1f %d %s\n", maps[mi], names[i], rn.ok,
                       rn.nr.iterations, rn.info.objective, rn.cpu_ms,
                       rn.nr.restoration_iterations, rn.nr.text ? rn.nr.text : "");
                if (rn.ok) okn++;
                tot_s++; tot_it += rn.nr.iterations; tot_ms += rn.cpu_ms;
                continue;
            }
            ri = plan_with(b, &sc, &b->ri);
            rn = plan_with(b, &sc, &b->rn);
            print_pair(names[i], &ri, &rn);
            if (ri.ok) oki++;
            if (rn.ok) okn++;
            if (ri.ok && rn.ok) tot_both++;
            if (ri.ok && !rn.ok) {
                tot_only_i++;
                printf("  native failed where Ipopt did not: %s\n", rn.nr.text ? rn.nr.text : "");
            }
            if (ri.ok && rn.ok && ri.cpu_ms > 0) rat[nr++] = rn.cpu_ms / ri.cpu_ms;
            tot_s++;
        }
        printf("\n%s: converged+verified Ipopt %d/%d, native %d/%d; median step-3 CPU ratio "
               "native/Ipopt %.3f over %d scenarios both solved\n", maps[mi], oki, count, okn,
               count, median(rat, nr), nr);
        tot_i += oki; tot_n += okn;
    }
    if (native_only) {
        printf("native only: %d scenarios, %d converged+verified, %ld iterations, %.1f ms CPU\n",
               tot_s, tot_n, tot_it, tot_ms);
        return 0;
    }
    printf("\nall maps: %d scenarios; converged+verified Ipopt %d, native %d, both %d, "
           "Ipopt only %d\n", tot_s, tot_i, tot_n, tot_both, tot_only_i);
    return 0;
}

/* the 1, 5 and 15 minute load averages (Linux /proc/loadavg), to print beside the
   times; "unknown" elsewhere */
static void print_load(const char *when)
{
    char buf[128] = "unknown";
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (!fgets(buf, sizeof buf, f)) strcpy(buf, "unknown");
        fclose(f);
    }
    buf[strcspn(buf, "\n")] = '\0';
    printf("load average %s: %s\n", when, buf);
}

int main(int argc, char **argv)
{
    bench_t b;
    int rc = 0;
    memset(&b, 0, sizeof b);
    skerry_limits_default(&b.lim);
    b.size = skerry_memsize(&b.lim);
    b.buf = malloc(b.size);
    b.work_size = (size_t)64 << 20;
    b.work = malloc(b.work_size);
    if (!b.buf || !b.work) { fprintf(stderr, "bench_native: out of memory\n"); return 1; }
    skerry_port_posix(&b.port, SKERRY_LOG_ERROR);
    skerry_nlp_native_init(&b.nat, b.work, b.work_size, mono_s, NULL);
    b.ri.be.solve = rec_solve; b.ri.be.ctx = &b.ri; b.ri.inner = skerry_nlp_backend_ipopt();
    b.rn.be.solve = rec_solve; b.rn.be.ctx = &b.rn; b.rn.inner = &b.nat.backend;
    printf("# bench_native: native interior-point back end vs Ipopt, interleaved\n\n");
    print_load("at the start");
    if ((argc == 2 || argc == 3) && strcmp(argv[1], "sweep") == 0) {
        b.rn.naive = argc == 3 && strcmp(argv[2], "naive") == 0;
        rc = all_scenarios(&b, 1);
    } else if (argc == 2 && strcmp(argv[1], "naive") == 0) {
        b.ri.naive = b.rn.naive = 1;
        rc = all_scenarios(&b, 0);
    } else if (argc >= 3) {
        rc = one(&b, argv[1], argv[2], 1, argc >= 4 ? (strcmp(argv[3], "n") == 0 ? 2 : 1) : 0);
    } else {
        int quick = argc == 2 && strcmp(argv[1], "quick") == 0;
        printf("## Headline (stavanger_north / paper), %d pairs\n\n", quick ? 3 : HEAD_RUNS);
        rc = one(&b, "maps/stavanger_north_osm_clean.geojson", "paper", quick ? 3 : HEAD_RUNS, 0);
        if (!quick && rc == 0) rc = all_scenarios(&b, 0);
    }
    print_load("at the end");
    if (b.loaded) geojson_free(&b.gm);
    free(b.buf);
    free(b.work);
    return rc ? 1 : 0;
}
