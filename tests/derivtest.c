/* SPDX-License-Identifier: BSD-3-Clause */
/* make derivative-test: Ipopt's derivative checker (second order: gradient, Jacobian
 * and Hessian of the Lagrangian against Ipopt's own finite differences) on the NLP of
 * a scenario planned through the public API.
 *
 * usage: derivtest MAP.geojson SCENARIOS.json SCENARIO LOGFILE [INTERVALS]
 *
 * INTERVALS (default 0: the planner's default, about 5 s each) sets the number of
 * shooting intervals: Ipopt 3.11's checker itself is super-linear in the NLP size.
 *
 * The planner runs steps 1-3 with a plug-in NLP back end that wraps the built-in Ipopt
 * back end and switches derivative_test second-order on, with Ipopt's output going to
 * LOGFILE (the terminal stays quiet). The checker runs at Ipopt's starting point (the
 * projected warm start) and the solve then continues normally. Exit status 0 iff the
 * log says "No errors detected by derivative checker". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "skerry.h"
#include "skerry_stage.h"
#include "skerry_port.h"
#include "geojson.h"
#include "scenarios.h"

/* Second-order checks run at Ipopt's random perturbation of the starting point (at most
   this far in each variable, inside the bounds): the warm start has v = 0 exactly on
   straight legs, inside the 0.01 m/s smoothing band of |v| in the sway damping, where
   third derivatives reach 1e6 and no forward difference is accurate (central
   differences in tests/test_nlp.c agree to 1e-5 there). */
#define SECOND_ORDER_RADIUS "0.5"

typedef struct dt_ctx {
    const char *log; int calls;
    skerry_nlp_problem inner;            /* the planner's problem, wrapped to count */
    long n_f, n_grad, n_g, n_jac, n_hess;
    int window, result, flagged;
} dt_ctx;


static int c_f(void *c, const double *w, double *f)
{ dt_ctx *d = c; d->n_f++; return d->inner.f(d->inner.ctx, w, f); }
static int c_grad(void *c, const double *w, double *g)
{ dt_ctx *d = c; d->n_grad++; return d->inner.grad_f(d->inner.ctx, w, g); }
static int c_g(void *c, const double *w, double *g)
{ dt_ctx *d = c; d->n_g++; return d->inner.g(d->inner.ctx, w, g); }
static int c_js(void *c, int *i, int *j)
{ dt_ctx *d = c; return d->inner.jac_structure(d->inner.ctx, i, j); }
static int c_jv(void *c, const double *w, double *v)
{ dt_ctx *d = c; d->n_jac++; return d->inner.jac_values(d->inner.ctx, w, v); }
static int c_hs(void *c, int *i, int *j)
{ dt_ctx *d = c; return d->inner.hess_structure(d->inner.ctx, i, j); }
static int c_hv(void *c, const double *w, double s, const double *l, double *v)
{ dt_ctx *d = c; d->n_hess++; return d->inner.hess_values(d->inner.ctx, w, s, l, v); }
static int c_it(void *c, int it, double o, double p, double du, const double *w)
{ dt_ctx *d = c; return d->inner.on_iteration ? d->inner.on_iteration(d->inner.ctx, it, o, p, du, w) : 0; }

/* ---- a window of the full NLP ------------------------------------------------------
 * Variables of stages k0..k1 (x_k, u_k) plus x_{k1+1} are free, all others stay at the
 * reference point; rows are the constraints whose Jacobian columns all lie in the
 * window. Every Hessian block of intervals k0..k1 lies inside the window, so the
 * windows together check every second derivative of the full NLP at its starting
 * point, while Ipopt 3.11's second-order checker (about n*m Jacobian evaluations)
 * stays fast. */
typedef struct win_ctx {
    dt_ctx *d;
    const skerry_nlp_problem *full;
    int n, m;                 /* window sizes */
    int *var;                 /* window var -> full var */
    int *row;                 /* window row -> full row */
    int *jmap, njac;          /* window Jacobian entry -> full entry */
    int *hmap, nhess;
    int *jr, *jc, *hr, *hc;   /* window structures */
    double *wfull, *gfull, *jfull, *hfull, *lfull, *gr;
    double *wl, *wu, *gl, *gu, *w0;
} win_ctx;

static void win_expand(win_ctx *c, const double *w)
{
    int i;
    for (i = 0; i < c->n; i++) c->wfull[c->var[i]] = w[i];
}
static int w_f(void *x, const double *w, double *f)
{ win_ctx *c = x; win_expand(c, w); return c->full->f(c->full->ctx, c->wfull, f); }
static int w_grad(void *x, const double *w, double *g)
{
    win_ctx *c = x; int i, r;
    win_expand(c, w);
    r = c->full->grad_f(c->full->ctx, c->wfull, c->gr);
    for (i = 0; i < c->n; i++) g[i] = c->gr[c->var[i]];
    return r;
}
static int w_g(void *x, const double *w, double *g)
{
    win_ctx *c = x; int i, r;
    win_expand(c, w);
    r = c->full->g(c->full->ctx, c->wfull, c->gfull);
    for (i = 0; i < c->m; i++) g[i] = c->gfull[c->row[i]];
    return r;
}
static int w_js(void *x, int *ir, int *jc)
{
    win_ctx *c = x;
    memcpy(ir, c->jr, sizeof(int) * c->njac); memcpy(jc, c->jc, sizeof(int) * c->njac);
    return 0;
}
static int w_jv(void *x, const double *w, double *v)
{
    win_ctx *c = x; int t, r;
    win_expand(c, w);
    r = c->full->jac_values(c->full->ctx, c->wfull, c->jfull);
    for (t = 0; t < c->njac; t++) v[t] = c->jfull[c->jmap[t]];
    return r;
}
static int w_hs(void *x, int *ir, int *jc)
{
    win_ctx *c = x;
    memcpy(ir, c->hr, sizeof(int) * c->nhess); memcpy(jc, c->hc, sizeof(int) * c->nhess);
    return 0;
}
static int w_hv(void *x, const double *w, double s, const double *l, double *v)
{
    win_ctx *c = x; int t, r, i;
    win_expand(c, w);
    for (i = 0; i < c->full->m; i++) c->lfull[i] = 0.0;
    for (i = 0; i < c->m; i++) c->lfull[c->row[i]] = l[i];
    r = c->full->hess_values(c->full->ctx, c->wfull, s, c->lfull, c->hfull);
    for (t = 0; t < c->nhess; t++) v[t] = c->hfull[c->hmap[t]];
    return r;
}

/* parses one Ipopt log: 1 = "No errors detected", 0 = errors (lines printed) */
static int log_ok(const char *path, int *flagged)
{
    FILE *f = fopen(path, "r");
    char line[1024];
    int ok = 0, errors = 0;
    if (!f) { fprintf(stderr, "derivtest: no Ipopt log %s\n", path); return 0; }
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "No errors detected by derivative checker")) ok = 1;
        if (strstr(line, "Derivative checker detected")) { errors = 1; fputs(line, stdout); }
        if (line[0] == '*') {   /* the checker marks each suspicious entry with '*' */
            if (*flagged < 20) fputs(line, stdout);
            (*flagged)++;
        }
    }
    fclose(f);
    return ok && !errors;
}

static int run_check(const skerry_nlp_problem *p, int order, const char *log, int *flagged)
{
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    skerry_nlp_options o;
    skerry_nlp_result r;
    char extra[512];
    double *w0 = malloc(sizeof(double) * p->n);
    skerry_nlp_problem q = *p;
    int ok;
    if (!w0) return 0;
    memcpy(w0, p->w0, sizeof(double) * p->n);   /* the check must not move the point */
    q.w0 = w0;
    q.on_iteration = NULL;
    /* Ipopt's checker uses forward differences with the step perturbation*max(1,|x|):
       first order at 1e-7 (function values reach 1e4 m: a smaller step drowns in
       rounding), second order at Ipopt's default 1e-8 (third derivatives in the yaw
       rate reach 1e5: a larger step shows truncation error) */
    snprintf(extra, sizeof extra,
             "output_file %s\nfile_print_level 5\nderivative_test_tol 1e-4\n"
             "derivative_test_perturbation %s\npoint_perturbation_radius %s\n", log,
             order == 1 ? "1e-7" : "1e-8", order == 1 ? "0.0" : SECOND_ORDER_RADIUS);
    memset(&o, 0, sizeof o);
    o.max_iter = 0;            /* check at the starting point only */
    o.derivative_test = order;
    o.extra_options = extra;
    remove(log);
    (void)ip->solve(ip->ctx, &q, &o, &r);
    free(w0);
    ok = log_ok(log, flagged);
    if (ok) remove(log);
    return ok;
}

/* Own central differences of the constraint Hessians of a (small) problem, for
   cross-checking what Ipopt's forward-difference checker flags (SK_DT_OWNFD=1). */
static void own_fd(const skerry_nlp_problem *q, int maxrows)
{
    int n = q->n, m = q->m < maxrows ? q->m : maxrows, r, i, j, t;
    double *w = malloc(sizeof(double) * n), *jp = malloc(sizeof(double) * q->nnz_jac);
    double *jm = malloc(sizeof(double) * q->nnz_jac), *l = calloc((size_t)q->m, sizeof(double));
    double *hv = malloc(sizeof(double) * q->nnz_hess), *F = calloc((size_t)m * n * n, sizeof(double));
    int *jr = malloc(sizeof(int) * q->nnz_jac), *jc = malloc(sizeof(int) * q->nnz_jac);
    int *hr = malloc(sizeof(int) * q->nnz_hess), *hc = malloc(sizeof(int) * q->nnz_hess);
    double worst = 0.0;
    if (!w || !jp || !jm || !l || !hv || !F || !jr || !jc || !hr || !hc) return;
    memcpy(w, q->w0, sizeof(double) * n);
    q->jac_structure(q->ctx, jr, jc);
    q->hess_structure(q->ctx, hr, hc);
    for (j = 0; j < n; j++) {
        double s = w[j], h = 1e-5 * (fabs(s) > 1 ? fabs(s) : 1);
        w[j] = s + h; q->jac_values(q->ctx, w, jp);
        w[j] = s - h; q->jac_values(q->ctx, w, jm);
        w[j] = s;
        for (t = 0; t < q->nnz_jac; t++)
            if (jr[t] < m) F[((size_t)jr[t] * n + jc[t]) * n + j] = (jp[t] - jm[t]) / (2 * h);
    }
    for (r = 0; r < m; r++) {
        double *A = calloc((size_t)n * n, sizeof(double));
        l[r] = 1.0;
        q->hess_values(q->ctx, w, 0.0, l, hv);
        l[r] = 0.0;
        for (t = 0; t < q->nnz_hess; t++) { A[hr[t] * n + hc[t]] += hv[t]; if (hr[t] != hc[t]) A[hc[t] * n + hr[t]] += hv[t]; }
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                double a = A[i * n + j], f = 0.5 * (F[((size_t)r * n + i) * n + j] + F[((size_t)r * n + j) * n + i]);
                double e = fabs(a - f) / (fabs(a) > 1 ? fabs(a) : 1);
                if (e > worst) {
                    worst = e;
                    printf("own FD: row %d H[%d,%d] analytic %.10g central FD %.10g rel %.2e\n", r, i, j, a, f, e);
                }
            }
        free(A);
    }
    printf("own FD: worst relative error %.2e over %d rows\n", worst, m);
    free(w); free(jp); free(jm); free(l); free(hv); free(F); free(jr); free(jc); free(hr); free(hc);
}

static int check_windows(dt_ctx *d, const skerry_nlp_problem *full, int W, int *nwin,
                         int *flagged)
{
    int N = (full->n - 6) / 8, k0, all_ok = 1, nj = full->nnz_jac, nh = full->nnz_hess;
    int *fjr = malloc(sizeof(int) * nj), *fjc = malloc(sizeof(int) * nj);
    int *fhr = malloc(sizeof(int) * nh), *fhc = malloc(sizeof(int) * nh);
    int *rowbad = malloc(sizeof(int) * full->m), *vwin = malloc(sizeof(int) * full->n);
    win_ctx c;
    memset(&c, 0, sizeof c);
    c.d = d; c.full = full;
    c.var = malloc(sizeof(int) * full->n); c.row = malloc(sizeof(int) * full->m);
    c.jmap = malloc(sizeof(int) * nj); c.hmap = malloc(sizeof(int) * nh);
    c.jr = malloc(sizeof(int) * nj); c.jc = malloc(sizeof(int) * nj);
    c.hr = malloc(sizeof(int) * nh); c.hc = malloc(sizeof(int) * nh);
    c.wfull = malloc(sizeof(double) * full->n); c.gr = malloc(sizeof(double) * full->n);
    c.gfull = malloc(sizeof(double) * full->m); c.lfull = malloc(sizeof(double) * full->m);
    c.jfull = malloc(sizeof(double) * nj); c.hfull = malloc(sizeof(double) * nh);
    c.wl = malloc(sizeof(double) * full->n); c.wu = malloc(sizeof(double) * full->n);
    c.w0 = malloc(sizeof(double) * full->n);
    c.gl = malloc(sizeof(double) * full->m); c.gu = malloc(sizeof(double) * full->m);
    if (!fjr || !fjc || !fhr || !fhc || !rowbad || !vwin || !c.var || !c.row || !c.jmap
        || !c.hmap || !c.jr || !c.jc || !c.hr || !c.hc || !c.wfull || !c.gr || !c.gfull
        || !c.lfull || !c.jfull || !c.hfull || !c.wl || !c.wu || !c.w0 || !c.gl || !c.gu)
        return 0;
    full->jac_structure(full->ctx, fjr, fjc);
    full->hess_structure(full->ctx, fhr, fhc);
    *nwin = 0;
    for (k0 = 0; k0 < N; k0 += W) {
        int k1 = k0 + W - 1 < N - 1 ? k0 + W - 1 : N - 1, i, t;
        int v_end = 8 * (k1 + 1) + 6;   /* through x_{k1+1} */
        skerry_nlp_problem q;
        char log[600];
        memcpy(c.wfull, full->w0, sizeof(double) * full->n);
        c.n = 0;
        for (i = 0; i < full->n; i++) {
            vwin[i] = -1;
            if (i >= 8 * k0 && i < v_end) { vwin[i] = c.n; c.var[c.n++] = i; }
        }
        for (i = 0; i < full->m; i++) rowbad[i] = 0;
        for (t = 0; t < nj; t++) if (vwin[fjc[t]] < 0) rowbad[fjr[t]] = 1;
        /* rowbad[] becomes the window row of each full row, or -1 */
        c.m = 0;
        for (i = 0; i < full->m; i++) {
            if (rowbad[i] == 0) { rowbad[i] = c.m; c.row[c.m++] = i; } else rowbad[i] = -1;
        }
        c.njac = 0;
        for (t = 0; t < nj; t++)
            if (rowbad[fjr[t]] >= 0) {
                c.jmap[c.njac] = t; c.jr[c.njac] = rowbad[fjr[t]]; c.jc[c.njac] = vwin[fjc[t]];
                c.njac++;
            }
        c.nhess = 0;
        for (t = 0; t < nh; t++)
            if (vwin[fhr[t]] >= 0 && vwin[fhc[t]] >= 0) {
                c.hmap[c.nhess] = t; c.hr[c.nhess] = vwin[fhr[t]]; c.hc[c.nhess] = vwin[fhc[t]];
                c.nhess++;
            }
        for (i = 0; i < c.n; i++) {
            c.wl[i] = full->w_l[c.var[i]]; c.wu[i] = full->w_u[c.var[i]];
            c.w0[i] = full->w0[c.var[i]];
        }
        for (i = 0; i < c.m; i++) { c.gl[i] = full->g_l[c.row[i]]; c.gu[i] = full->g_u[c.row[i]]; }
        memset(&q, 0, sizeof q);
        q.n = c.n; q.m = c.m; q.nnz_jac = c.njac; q.nnz_hess = c.nhess;
        q.w_l = c.wl; q.w_u = c.wu; q.g_l = c.gl; q.g_u = c.gu; q.w0 = c.w0; q.ctx = &c;
        q.f = w_f; q.grad_f = w_grad; q.g = w_g; q.jac_structure = w_js; q.jac_values = w_jv;
        q.hess_structure = w_hs; q.hess_values = w_hv;
        if (getenv("SK_DT_OWNFD")) { own_fd(&q, 40); break; }
        snprintf(log, sizeof log, "%s.window%d", d->log, k0);
        if (!run_check(&q, 3, log, flagged)) {
            printf("derivtest: window of intervals %d..%d: ERRORS (log %s)\n", k0, k1, log);
            all_ok = 0;
        }
        (*nwin)++;
    }
    free(fjr); free(fjc); free(fhr); free(fhc); free(rowbad); free(vwin);
    free(c.var); free(c.row); free(c.jmap); free(c.hmap); free(c.jr); free(c.jc);
    free(c.hr); free(c.hc); free(c.wfull); free(c.gr); free(c.gfull); free(c.lfull);
    free(c.jfull); free(c.hfull); free(c.wl); free(c.wu); free(c.w0); free(c.gl); free(c.gu);
    return all_ok;
}

static skerry_status dt_solve(void *ctx, skerry_nlp_problem *prob,
                              const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    dt_ctx *c = ctx;
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    skerry_nlp_problem wrapped = *prob;
    int flagged = 0, nwin = 0, ok1, ok2;
    char log1[600];
    skerry_status st;
    c->calls++;
    c->inner = *prob;
    wrapped.ctx = c;
    wrapped.f = c_f; wrapped.grad_f = c_grad; wrapped.g = c_g;
    wrapped.jac_structure = c_js; wrapped.jac_values = c_jv;
    wrapped.hess_structure = c_hs; wrapped.hess_values = c_hv;
    wrapped.on_iteration = c_it;
    printf("derivtest: NLP n = %d, m = %d, nnz_jac = %d, nnz_hess = %d\n", prob->n, prob->m,
           prob->nnz_jac, prob->nnz_hess);
    /* 1: the whole NLP, first order (gradient and every Jacobian entry) */
    snprintf(log1, sizeof log1, "%s.first-order", c->log);
    ok1 = run_check(&wrapped, 1, log1, &flagged);
    printf("derivtest: whole NLP, first order: %s\n", ok1 ? "no errors" : "ERRORS");
    /* 2: second order only, on windows covering the whole NLP */
    ok2 = check_windows(c, &wrapped, c->window, &nwin, &flagged);
    printf("derivtest: second order on %d windows of %d intervals covering all of it: %s\n",
           nwin, c->window, ok2 ? "no errors" : "ERRORS");
    c->result = ok1 && ok2;
    c->flagged = flagged;
    /* then the planner's solve, as usual */
    st = ip->solve(ip->ctx, &wrapped, opt, res);
    printf("derivtest: callback calls: f %ld, grad %ld, g %ld, jac %ld, hess %ld\n",
           c->n_f, c->n_grad, c->n_g, c->n_jac, c->n_hess);
    return st;
}

int main(int argc, char **argv)
{
    geojson_map g;
    skerry_error e;
    scen_t sc;
    char err[256];
    skerry_limits lim;
    skerry_settings st;
    skerry_port port;
    skerry_planner *pl;
    skerry_pose start, goal;
    skerry_result res;
    skerry_info info;
    struct skerry_nlp_backend be;
    dt_ctx c;
    void *pool;
    size_t sz;
    skerry_status s;

    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: %s MAP.geojson SCENARIOS.json SCENARIO LOGFILE [INTERVALS]\n",
                argv[0]);
        return 2;
    }
    if (geojson_load_file(argv[1], NULL, &g, &e) != SKERRY_OK) {
        fprintf(stderr, "derivtest: %s\n", e.msg);
        return 2;
    }
    if (scen_find(argv[2], argv[1], argv[3], &sc, err, sizeof err) != 0) {
        fprintf(stderr, "derivtest: %s\n", err);
        return 2;
    }
    skerry_limits_default(&lim);
    lim.max_map_vertices = g.desc.npts + 16;
    lim.max_map_rings = g.desc.nrings + 4;
    lim.max_generators = 40000;
    lim.max_nodes = 100000;
    lim.max_path = 4096;
    lim.max_intervals = 4000;
    sz = skerry_memsize(&lim);
    pool = sz ? malloc(sz) : NULL;
    if (!pool) { fprintf(stderr, "derivtest: no memory for the pool\n"); return 2; }
    skerry_port_posix(&port, SKERRY_LOG_WARN);
    s = skerry_create(&lim, pool, sz, &port, &pl);
    if (s == SKERRY_OK) s = skerry_set_map(pl, &g.desc, &e);
    if (s != SKERRY_OK) {
        fprintf(stderr, "derivtest: %s (%s)\n", skerry_status_str(s), e.msg);
        return 2;
    }
    memset(&start, 0, sizeof start);
    memset(&goal, 0, sizeof goal);
    start.north_m = sc.start_north_m;
    start.east_m = sc.start_east_m;
    start.psi_rad = sc.start_heading_deg * 3.14159265358979323846 / 180.0;
    goal.north_m = sc.goal_north_m;
    goal.east_m = sc.goal_east_m;
    skerry_settings_default(&st);
    if (sc.clearance_m > 0) st.clearance_m = sc.clearance_m;
    st.budget_s = 0.0;
    if (argc == 6) st.intervals = atoi(argv[5]);
    if (getenv("SKERRY_DERIVTEST_NODE_BOUNDS_ONLY")) st.node_bounds_only = 1;   /* A/B */
    memset(&c, 0, sizeof c);
    c.log = argv[4];
    c.window = 4;
    be.solve = dt_solve;
    be.ctx = &c;
    st.backend = &be;
    s = skerry_plan(pl, &start, &goal, &st, &res, &info);
    printf("derivtest: %s / %s: plan status '%s', %d intervals, %d Ipopt iterations (%s)\n",
           argv[1], argv[3], skerry_status_str(s), info.intervals, info.iterations,
           info.solver_status_text ? info.solver_status_text : "");
    if (c.calls != 1) {
        fprintf(stderr, "derivtest: the NLP back end was called %d times, expected once\n",
                c.calls);
        return 1;
    }
    geojson_free(&g);
    free(pool);
    printf("derivtest: Ipopt derivative checker on the %s NLP: %s (%d flagged entries)\n",
           argv[3], c.result ? "NO ERRORS" : "ERRORS", c.flagged);
    return c.result ? 0 : 1;
}
