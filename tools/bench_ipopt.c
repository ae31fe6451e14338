/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_ipopt: step 3 on Ipopt over the bench scenarios, this build against another
 * build of the same program (e.g. the baseline commit), interleaved.
 *
 * usage:
 *   bench_ipopt [--base BIN] [--reps R] [--headline] [--timing]
 *               [--variant 'LABEL=name value;name value'] ... [--also LABEL=BIN] ...
 *   bench_ipopt --worker MAP SCENARIO [--timing] [--opt 'name value'] ...
 *
 * Configurations: "base" (BIN, another build of this program: see `make bench-ipopt`;
 * without any argument, as in make bench, the one `make bench-ipopt-base` builds, if
 * present, with --timing), "this" (this build, default options) and one per --variant (this build
 * with extra Ipopt options) and one per --also (another build). Ratios are against the first configuration. Every
 * configuration runs every scenario R times (default 1), as a separate worker
 * process; the configurations take turns scenario by scenario, in an order that
 * rotates (A B C, B C A, ...), so that load on the shared machine hits all alike.
 *
 * A worker plans one scenario through the public API with the default settings and
 * a port whose clock is the process CPU time, so the step-3 time (info.ocp_ms:
 * corridors, NLP build, projection, Ipopt, verification) is CPU time. The NLP back
 * end is the built-in Ipopt one wrapped: the wrapper appends the --opt lines to the
 * options, and with --timing it also turns on Ipopt's timing statistics (into a file
 * it parses) and counts the corridor rows of the NLP (rows with no lower bound) that
 * are within 1 m and 0.1 m of active at the solution. The wrapper uses only
 * skerry_stage.h, so the same source builds against older commits.
 *
 * Output: per configuration and map, successes (SKERRY_OK and verified), median
 * step-3 ms over the random scenarios ("rand*"), the median and worst of the
 * per-scenario time ratio to the first configuration, energy differences; the
 * headline scenario ("paper" of stavanger_north) on its own line; with --timing the
 * Ipopt timing table of the headline (per iteration: factorisation, back solves, the
 * rest of Ipopt, our callbacks). Run from the project root. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "trajcheck.h"
#include "skerry.h"
#include "skerry_stage.h"
#include "skerry_port.h"
#include "geojson.h"
#include "scenarios.h"
#include "bench_util.h"

#define SCEN_FILE "maps/scenarios.json"
#define MAX_SCEN 64
#define MAX_CONF 16
#define MAX_REPS 16
#define MAX_OPTS 32
#define DEFAULT_BASE "build/ipopt-base/c7ca609/build/bench_ipopt"

static const char *const MAPS[] = {
    "maps/stavanger_north_osm_clean.geojson",
    "maps/stockholm_vaxholm_osm_clean.geojson",
    "maps/froya_skerries_osm_clean.geojson",
};
#define NMAPS ((int)(sizeof MAPS / sizeof MAPS[0]))

/* ---- worker ------------------------------------------------------------------------ */

typedef struct wrap_ctx {
    const struct skerry_nlp_backend *inner;
    const char *extra;          /* option lines appended */
    int stats;                  /* count near-active corridor rows after the solve */
    int n, m, ncor, near1, near01;
} wrap_ctx;

static skerry_status wrap_solve(void *ctx, skerry_nlp_problem *prob,
                                const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    wrap_ctx *w = ctx;
    skerry_nlp_options o = *opt;
    skerry_status st;
    char *lines = NULL;
    size_t l0 = opt->extra_options ? strlen(opt->extra_options) : 0;
    size_t l1 = w->extra ? strlen(w->extra) : 0;
    int i;
    if (l0 + l1 > 0) {
        lines = malloc(l0 + l1 + 2);
        if (!lines) return SKERRY_E_NOMEM;
        lines[0] = '\0';
        if (l0) { strcat(lines, opt->extra_options); strcat(lines, "\n"); }
        if (l1) strcat(lines, w->extra);
        o.extra_options = lines;
    }
    if (w->stats && getenv("BENCH_IPOPT_W0") && prob->m > 0) {
        double *g = malloc(sizeof(double) * (size_t)prob->m), vd = 0, vc = 0, vb = 0;
        if (g && prob->g(prob->ctx, prob->w0, g) == 0) {
            for (i = 0; i < prob->m; i++) {
                double v = g[i] > prob->g_u[i] ? g[i] - prob->g_u[i] : (g[i] < prob->g_l[i] ? prob->g_l[i] - g[i] : 0);
                if (prob->g_l[i] == prob->g_u[i]) { if (v > vd) vd = v; } else if (v > vc) vc = v;
            }
            for (i = 0; i < prob->n; i++) {
                double v = prob->w0[i] > prob->w_u[i] ? prob->w0[i] - prob->w_u[i] : (prob->w0[i] < prob->w_l[i] ? prob->w_l[i] - prob->w0[i] : 0);
                if (v > vb) vb = v;
            }
            fprintf(stderr, "w0: defect %.3g corridor %.3g bounds %.3g\n", vd, vc, vb);
        }
        free(g);
    }
    st = w->inner->solve(w->inner->ctx, prob, &o, res);
    free(lines);
    w->n = prob->n;
    w->m = prob->m;
    if (w->stats && prob->m > 0) {
        double *g = malloc(sizeof(double) * (size_t)prob->m);
        if (g && prob->g(prob->ctx, prob->w0, g) == 0) {
            for (i = 0; i < prob->m; i++) {
                if (prob->g_l[i] > -1e19 || prob->g_u[i] > 1e19) continue;
                w->ncor++;
                if (prob->g_u[i] - g[i] <= 1.0) w->near1++;
                if (prob->g_u[i] - g[i] <= 0.1) w->near01++;
            }
        }
        free(g);
    }
    return st;
}

static double cpu_s(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Ipopt timing statistics lines "Name....: cpu (sys: s wall: w)": the cpu of the
   first line whose name starts with key, or -1. */
static double timing_of(const char *log, const char *key)
{
    const char *p = log;
    size_t kl = strlen(key);
    while (p && *p) {
        const char *q = p;
        while (*q == ' ') q++;
        if (strncmp(q, key, kl) == 0 && (q[kl] == '.' || q[kl] == ':')) {
            const char *c = strchr(q, ':');
            if (c) return atof(c + 1);
        }
        p = strchr(p, '\n');
        if (p) p++;
    }
    return -1.0;
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    char *b;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    if (b) { n = (long)fread(b, 1, (size_t)n, f); b[n] = '\0'; }
    fclose(f);
    return b;
}

static int worker(int argc, char **argv)
{
    const char *map, *scen;
    char extra[4096], emsg[256], logpath[128];
    int timing = 0, i;
    skerry_limits lim;
    skerry_port port;
    skerry_planner *p;
    skerry_error err;
    skerry_settings s;
    skerry_pose a, g;
    skerry_result r;
    skerry_info info;
    skerry_status st;
    struct skerry_nlp_backend be;
    wrap_ctx wc;
    geojson_map gm;
    geojson_options go;
    scen_t sc;
    size_t need;
    void *buf;
    if (argc < 4) return 2;
    map = argv[2];
    scen = argv[3];
    extra[0] = 0;
    for (i = 4; i < argc; i++) if (strcmp(argv[i], "--timing") == 0) timing = 1;
    snprintf(logpath, sizeof logpath, "/tmp/bench_ipopt_%ld.log", (long)getpid());
    if (timing)
        snprintf(extra, sizeof extra,
                 "print_timing_statistics yes\noutput_file %s\nfile_print_level 3\n", logpath);
    for (i = 4; i < argc; i++) {
        if (strcmp(argv[i], "--timing") == 0) timing = 1;
        else if (strcmp(argv[i], "--opt") == 0 && i + 1 < argc) {
            if (strlen(extra) + strlen(argv[i + 1]) + 2 >= sizeof extra) return 2;
            strcat(extra, argv[++i]);
            strcat(extra, "\n");
        } else return 2;
    }
    if (scen_find(SCEN_FILE, map, scen, &sc, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_ipopt: %s\n", emsg);
        return 3;
    }
    memset(&go, 0, sizeof go);
    go.has_origin = sc.has_origin; go.lat0_deg = sc.lat0_deg; go.lon0_deg = sc.lon0_deg;
    skerry_limits_default(&lim);
    need = skerry_memsize(&lim);
    buf = malloc(need);
    if (!buf) return 3;
    skerry_port_posix(&port, SKERRY_LOG_ERROR);
    port.now_s = cpu_s;
    if (skerry_create(&lim, buf, need, &port, &p) != SKERRY_OK) return 3;
    if (geojson_load_file(map, &go, &gm, &err) != SKERRY_OK ||
        skerry_set_map(p, &gm.desc, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_ipopt: %s\n", err.msg);
        return 3;
    }
    skerry_settings_default(&s);
    if (sc.clearance_m >= 0.0) s.clearance_m = sc.clearance_m;
    memset(&wc, 0, sizeof wc);
    wc.inner = skerry_nlp_backend_ipopt();
    wc.extra = extra;
    wc.stats = timing;
    be.solve = wrap_solve;
    be.ctx = &wc;
    s.backend = &be;
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = sc.start_north_m; a.east_m = sc.start_east_m;
    a.psi_rad = sc.start_heading_deg * 3.14159265358979323846 / 180.0;
    g.north_m = sc.goal_north_m; g.east_m = sc.goal_east_m;
    if (sc.goal_heading_set) {
        s.goal_heading_set = 1;
        g.psi_rad = sc.goal_heading_deg * 3.14159265358979323846 / 180.0;
    }
    st = skerry_plan(p, &a, &g, &s, &r, &info);
    trajcheck_or_exit("bench_ipopt", &r, &a, s.vessel ? s.vessel->params : NULL);
    printf("RESULT %d %d %.3f %.3f %.3f %.10g %.10g %d %d %d %d %d %d %d %.6f",
           (int)st, info.iterations, info.ocp_ms, info.callback_ms, info.project_ms,
           info.objective, info.energy_J, info.verified, info.intervals, wc.n, wc.m, wc.ncor,
           wc.near1, wc.near01, info.t_max_s);
    if (timing) {
        static const char *const keys[] = {
            "OverallAlgorithm", "LinearSystemSymbolicFactorization", "LinearSystemFactorization",
            "LinearSystemBackSolve", "Function Evaluations", "LinearSystemScaling",
            "LinearSystemStructureConverter", "PDSystemSolverTotal"
        };
        char *log = read_all(logpath);
        int k;
        for (k = 0; k < (int)(sizeof keys / sizeof keys[0]); k++)
            printf(" %.6f", log ? timing_of(log, keys[k]) : -1.0);
        free(log);
        if (!getenv("BENCH_IPOPT_KEEP_LOG")) remove(logpath);
    }
    printf("\n");
    geojson_free(&gm);
    free(buf);
    return 0;
}

/* ---- controller ---------------------------------------------------------------------- */

typedef struct res_t {
    int ok, st, it, verified, N, n, m, ncor, near1, near01;
    double ocp_ms, cb_ms, proj_ms, obj, energy, tmax;
    double tm[8];
    int have;
} res_t;

typedef struct conf_t {
    char label[48];
    char bin[512];
    char opts[2048];    /* shell-quoted --opt arguments */
} conf_t;

static int run_worker(const conf_t *c, const char *map, const char *scen, int timing,
                      res_t *out)
{
    char cmd[4096], line[1024];
    FILE *f;
    int got = 0;
    memset(out, 0, sizeof *out);
    snprintf(cmd, sizeof cmd, "%s --worker %s %s%s %s", c->bin, map, scen,
             timing ? " --timing" : "", c->opts);
    f = popen(cmd, "r");
    if (!f) return -1;
    while (fgets(line, sizeof line, f)) {
        res_t *o = out;
        int k;
        if (strncmp(line, "RESULT ", 7) != 0) continue;
        k = sscanf(line + 7, "%d %d %lf %lf %lf %lf %lf %d %d %d %d %d %d %d %lf %lf %lf %lf %lf %lf %lf %lf %lf",
                   &o->st, &o->it, &o->ocp_ms, &o->cb_ms, &o->proj_ms, &o->obj, &o->energy,
                   &o->verified, &o->N, &o->n, &o->m, &o->ncor, &o->near1, &o->near01, &o->tmax,
                   &o->tm[0], &o->tm[1], &o->tm[2], &o->tm[3], &o->tm[4], &o->tm[5], &o->tm[6],
                   &o->tm[7]);
        if (k >= 15) got = 1;
    }
    pclose(f);
    if (!got) return -1;
    out->have = 1;
    out->ok = out->st == SKERRY_OK && out->verified == 1;
    return 0;
}

static double med(double *v, int n) { return n > 0 ? bench_median(v, n) : NAN; }

/* median over reps of one field */
static double rep_med(res_t *r, int reps, int which)
{
    double v[MAX_REPS];
    int k, n = 0;
    for (k = 0; k < reps; k++) {
        if (!r[k].have) continue;
        v[n++] = which == 0 ? r[k].ocp_ms : which == 1 ? r[k].it : r[k].energy;
    }
    return med(v, n);
}

int main(int argc, char **argv)
{
    static conf_t conf[MAX_CONF];
    static char names[NMAPS][MAX_SCEN][64];
    static res_t R[NMAPS][MAX_SCEN][MAX_CONF][MAX_REPS];
    int nconf = 0, reps = 1, headline = 0, timing = 0, i, c, mi, si, rp;
    int nsc[NMAPS];
    char self[512], emsg[256];
    ssize_t sl;
    if (argc >= 2 && strcmp(argv[1], "--worker") == 0) return worker(argc, argv);
    sl = readlink("/proc/self/exe", self, sizeof self - 1);
    if (sl <= 0) snprintf(self, sizeof self, "%s", argv[0]); else self[sl] = '\0';
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--base") == 0 && i + 1 < argc) {
            conf_t *cf = &conf[nconf++];
            snprintf(cf->label, sizeof cf->label, "base");
            snprintf(cf->bin, sizeof cf->bin, "%s", argv[++i]);
        }
    }
    /* without arguments (make bench): the baseline of make bench-ipopt-base if built */
    if (argc == 1 && access(DEFAULT_BASE, X_OK) == 0) {
        snprintf(conf[0].label, sizeof conf[0].label, "base");
        snprintf(conf[0].bin, sizeof conf[0].bin, "%s", DEFAULT_BASE);
        nconf = 1;
        timing = 1;
    } else if (argc == 1) {
        printf("bench_ipopt: no baseline (%s; make bench-ipopt-base builds it): this build "
               "only\n", DEFAULT_BASE);
    }
    snprintf(conf[nconf].label, sizeof conf[nconf].label, "this");
    snprintf(conf[nconf].bin, sizeof conf[nconf].bin, "%s", self);
    nconf++;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--base") == 0) { i++; continue; }
        if (strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
            reps = atoi(argv[++i]);
            if (reps < 1 || reps > MAX_REPS) { fprintf(stderr, "bench_ipopt: --reps 1..%d\n", MAX_REPS); return 2; }
        } else if (strcmp(argv[i], "--also") == 0 && i + 1 < argc && nconf < MAX_CONF) {
            /* another build: --also LABEL=BIN */
            conf_t *cf = &conf[nconf++];
            const char *v = argv[++i], *eq = strchr(v, '=');
            if (!eq || eq - v >= (long)sizeof cf->label) {
                fprintf(stderr, "bench_ipopt: --also 'LABEL=BIN'\n");
                return 2;
            }
            memcpy(cf->label, v, (size_t)(eq - v));
            cf->label[eq - v] = '\0';
            snprintf(cf->bin, sizeof cf->bin, "%s", eq + 1);
            cf->opts[0] = '\0';
        } else if (strcmp(argv[i], "--headline") == 0) headline = 1;
        else if (strcmp(argv[i], "--timing") == 0) timing = 1;
        else if (strcmp(argv[i], "--variant") == 0 && i + 1 < argc && nconf < MAX_CONF) {
            conf_t *cf = &conf[nconf++];
            const char *v = argv[++i], *eq = strchr(v, '=');
            char tmp[1024], *tok, *save = NULL;
            if (!eq || eq - v >= (long)sizeof cf->label || strlen(eq + 1) >= sizeof tmp) {
                fprintf(stderr, "bench_ipopt: --variant 'LABEL=name value;...'\n");
                return 2;
            }
            memcpy(cf->label, v, (size_t)(eq - v));
            cf->label[eq - v] = '\0';
            snprintf(cf->bin, sizeof cf->bin, "%s", self);
            snprintf(tmp, sizeof tmp, "%s", eq + 1);
            cf->opts[0] = '\0';
            for (tok = strtok_r(tmp, ";", &save); tok; tok = strtok_r(NULL, ";", &save)) {
                size_t l = strlen(cf->opts);
                snprintf(cf->opts + l, sizeof cf->opts - l, " --opt '%s'", tok);
            }
        } else {
            fprintf(stderr, "bench_ipopt: unknown argument %s\n", argv[i]);
            return 2;
        }
    }
    for (mi = 0; mi < NMAPS; mi++) {
        if (scen_list(SCEN_FILE, MAPS[mi], names[mi], MAX_SCEN, &nsc[mi], emsg, sizeof emsg) != 0) {
            fprintf(stderr, "bench_ipopt: %s\n", emsg);
            return 1;
        }
        if (nsc[mi] > MAX_SCEN) nsc[mi] = MAX_SCEN;
        if (headline) {
            int keep = 0;
            for (si = 0; si < nsc[mi]; si++)
                if (strcmp(names[mi][si], "paper") == 0) memmove(names[mi][keep++], names[mi][si], 64);
            nsc[mi] = keep;
        }
    }
    printf("bench_ipopt: %d configuration(s), %d rep(s); step-3 times are CPU ms\n", nconf, reps);
    for (c = 0; c < nconf; c++)
        printf("  %-10s %s%s\n", conf[c].label, conf[c].bin, conf[c].opts);
    fflush(stdout);
    /* the runs, interleaved */
    for (rp = 0; rp < reps; rp++)
        for (mi = 0; mi < NMAPS; mi++)
            for (si = 0; si < nsc[mi]; si++)
                for (i = 0; i < nconf; i++) {
                    c = (i + rp + si) % nconf;
                    if (run_worker(&conf[c], MAPS[mi], names[mi][si], timing, &R[mi][si][c][rp]) != 0)
                        fprintf(stderr, "bench_ipopt: %s %s %s: worker failed\n", conf[c].label,
                                MAPS[mi], names[mi][si]);
                }
    /* headline */
    for (mi = 0; mi < NMAPS; mi++)
        for (si = 0; si < nsc[mi]; si++) {
            double t0;
            res_t *r0;
            if (strcmp(names[mi][si], "paper") != 0) continue;
            r0 = &R[mi][si][0][0];
            t0 = rep_med(R[mi][si][0], reps, 0);
            printf("\nheadline %s paper: n = %d, m = %d (corridor rows %d)\n", MAPS[mi], r0->n,
                   r0->m, r0->m - 6 * r0->N);
            printf("%-10s %3s %4s %9s %7s %14s %10s %14s\n", "config", "ok", "it", "ocp_ms",
                   "ratio", "objective_J", "d_obj", "energy_J");
            for (c = 0; c < nconf; c++) {
                res_t *r = &R[mi][si][c][0];
                double t = rep_med(R[mi][si][c], reps, 0);
                int okc = 0;
                for (rp = 0; rp < reps; rp++) okc += R[mi][si][c][rp].ok;
                printf("%-10s %d/%d %4.0f %9.1f %7.3f %14.6e %+10.2e %14.6e   (n %d, m %d)\n",
                       conf[c].label, okc, reps, rep_med(R[mi][si][c], reps, 1), t, t / t0,
                       r->obj, (r->obj - r0->obj) / r0->obj, r->energy, r->n, r->m);
            }
        }
    /* per map, random scenarios */
    for (mi = 0; mi < NMAPS && !headline; mi++) {
        printf("\n%s: %d scenarios (random ones: rand*)\n", MAPS[mi], nsc[mi]);
        printf("%-10s %7s %9s %9s %9s %9s %10s %10s %6s\n", "config", "ok", "med_ms",
               "med_ratio", "worst", "ratio_med", "dE_med", "dE_worst", "it_med");
        for (c = 0; c < nconf; c++) {
            double tm[MAX_SCEN], tb[MAX_SCEN], ra[MAX_SCEN], de[MAX_SCEN], it[MAX_SCEN];
            int nt = 0, nr = 0, nd = 0, ok = 0, tot = 0;
            double worst = 0.0, dworst = 0.0;
            for (si = 0; si < nsc[mi]; si++) {
                double t, t0, e, e0;
                int okc = 1, ok0 = 1;
                if (strncmp(names[mi][si], "rand", 4) != 0) continue;
                for (rp = 0; rp < reps; rp++) {
                    okc &= R[mi][si][c][rp].ok;
                    ok0 &= R[mi][si][0][rp].ok;
                }
                tot++;
                ok += okc;
                t = rep_med(R[mi][si][c], reps, 0);
                t0 = rep_med(R[mi][si][0], reps, 0);
                it[nt] = rep_med(R[mi][si][c], reps, 1);
                tm[nt] = t; tb[nt] = t0; nt++;
                if (t0 > 0.0) {
                    ra[nr] = t / t0;
                    if (ra[nr] > worst) worst = ra[nr];
                    nr++;
                }
                if (okc && ok0) {
                    e = rep_med(R[mi][si][c], reps, 2);
                    e0 = rep_med(R[mi][si][0], reps, 2);
                    de[nd] = (e - e0) / e0;
                    if (fabs(de[nd]) > fabs(dworst)) dworst = de[nd];
                    nd++;
                }
            }
            {
                double mt = med(tm, nt), mb = med(tb, nt);
                double mi_ = med(it, nt);
                double mr = med(ra, nr), md = med(de, nd);
                printf("%-10s %3d/%-3d %9.1f %9.3f %9.3f %9.3f %+10.2e %+10.2e %6.0f\n",
                       conf[c].label, ok, tot, mt, mr, worst, mt / mb, md, dworst, mi_);
            }
        }
    }
    /* timing table */
    if (timing) {
        printf("\nIpopt timing statistics of the headline, CPU ms per iteration (mean over reps):\n"
               "ipopt = Ipopt's whole solve; linsys = its linear systems (PDSystemSolverTotal:\n"
               "KKT assembly, MUMPS factorisation and solves, iterative refinement); of which\n"
               "solve = MUMPS back solves, symb = symbolic analysis, fact = the remainder\n"
               "(numeric factorisation and assembly); rest = ipopt - linsys - callbacks;\n"
               "cb = our callbacks (Ipopt's Function Evaluations). rows = corridor rows,\n"
               "near1 / near01: rows within 1 m / 0.1 m of active at the solution, pts =\n"
               "constrained points\n");
        printf("%-10s %-8s %4s %7s %7s %7s %7s %7s %7s %7s %6s %6s %6s %6s\n", "config", "scenario",
               "it", "ipopt", "linsys", "fact", "solve", "symb", "rest", "cb", "rows", "near1",
               "near01", "pts");
        for (mi = 0; mi < NMAPS; mi++)
            for (si = 0; si < nsc[mi]; si++)
                for (c = 0; c < nconf; c++) {
                    double acc[7] = { 0, 0, 0, 0, 0, 0, 0 };
                    int k, nrep = 0, S;
                    res_t *r = &R[mi][si][c][0];
                    if (strcmp(names[mi][si], "paper") != 0) continue;
                    for (rp = 0; rp < reps; rp++) {
                        res_t *q = &R[mi][si][c][rp];
                        double it = q->it > 0 ? q->it : 1;
                        if (!q->have || q->tm[0] < 0) continue;
                        acc[0] += 1e3 * q->tm[0] / it;
                        acc[1] += 1e3 * q->tm[7] / it;
                        acc[2] += 1e3 * (q->tm[7] - q->tm[3] - q->tm[1]) / it;
                        acc[3] += 1e3 * q->tm[3] / it;
                        acc[4] += 1e3 * q->tm[1] / it;
                        acc[5] += 1e3 * (q->tm[0] - q->tm[7] - q->tm[4]) / it;
                        acc[6] += 1e3 * q->tm[4] / it;
                        nrep++;
                    }
                    if (!nrep) continue;
                    for (k = 0; k < 7; k++) acc[k] /= nrep;
                    S = r->N > 0 ? (int)ceil(r->tmax / r->N / 1.5 - 1e-9) : 1;
                    printf("%-10s %-8s %4d %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %6d %6d %6d %6d\n",
                           conf[c].label, names[mi][si], r->it, acc[0], acc[1], acc[2], acc[3],
                           acc[4], acc[5], acc[6], r->ncor, r->near1, r->near01, r->N * S - 1);
                }
        /* near-active rows over every scenario */
        printf("\ncorridor rows over all scenarios (sums): config rows near1 near01 points\n");
        for (c = 0; c < nconf; c++) {
            long rows = 0, n1 = 0, n01 = 0, pts = 0;
            for (mi = 0; mi < NMAPS; mi++)
                for (si = 0; si < nsc[mi]; si++) {
                    res_t *r = &R[mi][si][c][0];
                    int S = r->N > 0 ? (int)ceil(r->tmax / r->N / 1.5 - 1e-9) : 1;
                    if (!r->have || !r->ok) continue;
                    rows += r->ncor; n1 += r->near1; n01 += r->near01; pts += r->N * S - 1;
                }
            printf("%-10s %8ld %6ld %6ld %8ld  (%.2f rows/point, %.2f %% within 1 m)\n",
                   conf[c].label, rows, n1, n01, pts, pts ? (double)rows / pts : 0.0,
                   rows ? 100.0 * n1 / rows : 0.0);
        }
    }
    return 0;
}
