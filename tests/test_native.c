/* SPDX-License-Identifier: BSD-3-Clause */
/* Native NLP back end: the Riccati step against a dense solve of the same KKT system,
   solutions against Ipopt's on small OCPs (objective, solution, feasibility, the
   final KKT residuals), every failure mode (iteration cap, budget, iterate callback,
   NaN in each callback, infeasible corridors, unusable problems), work-memory
   exhaustion at every size below the need, and bit-for-bit determinism. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "nlp.h"
#include "nlp_native.h"
#include "vessel.h"

static unsigned char pool[4 << 20];
static unsigned char work[8 << 20];

static double urand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65535.0;
}

typedef struct fixture {
    skerry_vessel_params vp;
    sk_nlp_setup st;
    sk_corridor cor;
    int hs_start[512];
    double a[2048], b[1024];
    double xg[6 * 64], ug[2 * 64];
    sk_vec2 pts[512];
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem prob;
} fixture;

/* A curved OCP with 0..with_cor halfspaces per corridor point, 5..25 m from the
   perturbed guess (the guess itself is feasible for them). */
static void make_fixture(fixture *fx, int ferry, int N, int S, int with_cor, int heading)
{
    int k, p, h = 0;
    unsigned seed = 11u;
    memset(fx, 0, sizeof *fx);
    if (ferry) skerry_vessel_ferry(&fx->vp); else skerry_vessel_telemetron(&fx->vp);
    sk_nlp_setup_default(&fx->st);
    fx->st.vessel = &fx->vp;
    fx->st.x_start[0] = 10; fx->st.x_start[1] = -20; fx->st.x_start[2] = 0.2;
    fx->st.x_start[3] = ferry ? 1.0 : 2.0;
    fx->st.goal_north_m = ferry ? 60 : 160; fx->st.goal_east_m = ferry ? 30 : 70;
    fx->st.goal_heading_set = heading; fx->st.goal_psi_rad = 0.5;
    fx->st.t_max_s = 5.0 * N;
    fx->st.N = N;
    fx->st.substeps = S;
    sk_nlp_straight_guess(&fx->st, fx->xg, fx->ug);
    for (k = 1; k < N; k++) {
        fx->xg[6 * k + 2] += 0.2 * (urand(&seed) - 0.5);
        fx->xg[6 * k + 4] = 0.1 * (urand(&seed) - 0.5);
        fx->xg[6 * k + 5] = 0.02 * (urand(&seed) - 0.5);
    }
    fx->st.x_guess = fx->xg;
    fx->st.u_guess = fx->ug;
    if (with_cor) {
        sk_nlp_guess_points(&fx->vp, fx->xg, fx->ug, N, S, fx->st.t_max_s, fx->pts);
        fx->cor.npts = N * S + 1;
        for (p = 0; p < fx->cor.npts; p++) {
            int nh = (p * 7 + 3) % (with_cor + 1), j;
            fx->hs_start[p] = h;
            for (j = 0; j < nh; j++, h++) {
                double ang = 6.2831853 * urand(&seed);
                fx->a[2 * h] = cos(ang); fx->a[2 * h + 1] = sin(ang);
                fx->b[h] = fx->a[2 * h] * fx->pts[p].x + fx->a[2 * h + 1] * fx->pts[p].y
                         + 5 + 20 * urand(&seed);
            }
        }
        fx->hs_start[fx->cor.npts] = h;
        fx->cor.nhs = h;
        fx->cor.hs_start = fx->hs_start;
        fx->cor.a = fx->a;
        fx->cor.b = fx->b;
        fx->st.corridor = &fx->cor;
    }
}

static void build(fixture *fx)
{
    sk_arena_init(&fx->ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx->st, &fx->ar, &fx->nlp, &fx->prob), SKERRY_OK);
    assert_non_null(fx->prob.stages);
}

static void opts(skerry_nlp_options *o)
{
    memset(o, 0, sizeof *o);
    o->max_iter = 200;
    o->tol = 1e-8;
    o->work = work;
    o->work_bytes = sizeof work;
}

/* ---- the Riccati step against a dense solve ------------------------------------- */

/* Gaussian elimination with partial pivoting: A (n x n) x = b, in place */
static int dense_solve(double *A, double *b, int n)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++) if (fabs(A[(size_t)i * n + k]) > fabs(A[(size_t)p * n + k])) p = i;
        if (fabs(A[(size_t)p * n + k]) < 1e-300) return -1;
        if (p != k) {
            for (j = 0; j < n; j++) {
                double t = A[(size_t)k * n + j]; A[(size_t)k * n + j] = A[(size_t)p * n + j]; A[(size_t)p * n + j] = t;
            }
            { double t = b[k]; b[k] = b[p]; b[p] = t; }
        }
        for (i = k + 1; i < n; i++) {
            double l = A[(size_t)i * n + k] / A[(size_t)k * n + k];
            if (l == 0.0) continue;
            for (j = k; j < n; j++) A[(size_t)i * n + j] -= l * A[(size_t)k * n + j];
            b[i] -= l * b[k];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (j = i + 1; j < n; j++) s -= A[(size_t)i * n + j] * b[j];
        b[i] = s / A[(size_t)i * n + i];
    }
    return 0;
}

static void riccati_vs_dense(int ferry, int heading, double delta_w)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_problem *p;
    int n, m, nnzj, nnzh, t, i, j, nf = 0, ne = 0, dim;
    int *jr, *jc, *hr, *hc, *vmap, *rmap;
    double *w, *y, *sw, *sr, *h, *c, *dw, *dy, *jv, *hv, *K, *rhs, errw = 0, erry = 0, scw = 0, scy = 0;
    assert_non_null(fx);
    make_fixture(fx, ferry, 5, 2, 2, heading);
    build(fx);
    p = &fx->prob;
    n = p->n; m = p->m; nnzj = p->nnz_jac; nnzh = p->nnz_hess;
    w = malloc(sizeof(double) * n); y = malloc(sizeof(double) * m);
    sw = malloc(sizeof(double) * n); sr = malloc(sizeof(double) * m);
    h = malloc(sizeof(double) * n); c = malloc(sizeof(double) * m);
    dw = malloc(sizeof(double) * n); dy = malloc(sizeof(double) * m);
    jr = malloc(sizeof(int) * nnzj); jc = malloc(sizeof(int) * nnzj); jv = malloc(sizeof(double) * nnzj);
    hr = malloc(sizeof(int) * nnzh); hc = malloc(sizeof(int) * nnzh); hv = malloc(sizeof(double) * nnzh);
    vmap = malloc(sizeof(int) * n); rmap = malloc(sizeof(int) * m);
    assert_true(w && y && sw && sr && h && c && dw && dy && jr && jc && jv && hr && hc && hv && vmap && rmap);
    opts(&o);
    assert_int_equal(sk_native_probe_step(p, &o, delta_w, w, y, sw, sr, h, c, dw, dy), 0);
    /* the same system, assembled from the triplets of the NLP */
    assert_int_equal(p->jac_structure(p->ctx, jr, jc), 0);
    assert_int_equal(p->jac_values(p->ctx, w, jv), 0);
    assert_int_equal(p->hess_structure(p->ctx, hr, hc), 0);
    assert_int_equal(p->hess_values(p->ctx, w, 1.0, y, hv), 0);
    for (i = 0; i < n; i++) vmap[i] = p->w_l[i] == p->w_u[i] ? -1 : nf++;
    for (i = 0; i < m; i++) rmap[i] = p->g_l[i] == p->g_u[i] ? ne++ : -1;
    dim = nf + ne;
    K = calloc((size_t)dim * dim, sizeof(double));
    rhs = calloc((size_t)dim, sizeof(double));
    assert_true(K && rhs);
    for (t = 0; t < nnzh; t++) {
        int a = vmap[hr[t]], b = vmap[hc[t]];
        if (a < 0 || b < 0) continue;
        K[(size_t)a * dim + b] += hv[t];
        if (a != b) K[(size_t)b * dim + a] += hv[t];
    }
    for (i = 0; i < n; i++) if (vmap[i] >= 0) {
        K[(size_t)vmap[i] * dim + vmap[i]] += sw[i] + delta_w;
        rhs[vmap[i]] = -h[i];
    }
    for (t = 0; t < nnzj; t++) {
        int r = jr[t], a = vmap[jc[t]];
        if (a < 0) continue;
        if (rmap[r] >= 0) {
            K[(size_t)(nf + rmap[r]) * dim + a] += jv[t];
            K[(size_t)a * dim + nf + rmap[r]] += jv[t];
        } else {
            int u;
            for (u = 0; u < nnzj; u++)
                if (jr[u] == r && vmap[jc[u]] >= 0)
                    K[(size_t)a * dim + vmap[jc[u]]] += sr[r] * jv[t] * jv[u];
        }
    }
    for (i = 0; i < m; i++) if (rmap[i] >= 0) rhs[nf + rmap[i]] = -c[i];
    assert_int_equal(dense_solve(K, rhs, dim), 0);
    for (i = 0; i < n; i++) {
        double ref = vmap[i] >= 0 ? rhs[vmap[i]] : 0.0;
        if (fabs(dw[i] - ref) > errw) errw = fabs(dw[i] - ref);
        if (fabs(ref) > scw) scw = fabs(ref);
    }
    for (i = 0; i < m; i++) if (rmap[i] >= 0) {
        double ref = rhs[nf + rmap[i]];
        if (fabs(dy[i] - ref) > erry) erry = fabs(dy[i] - ref);
        if (fabs(ref) > scy) scy = fabs(ref);
    }
    /* a step that is not a solution would differ at the scale of the step itself */
    assert_true(scw > 1e-3);
    assert_true(errw <= 1e-8 * scw);
    assert_true(erry <= 1e-8 * (scy > 1.0 ? scy : 1.0));
    for (j = 0; j < n; j++) if (vmap[j] < 0) assert_true(dw[j] == 0.0);
    free(w); free(y); free(sw); free(sr); free(h); free(c); free(dw); free(dy);
    free(jr); free(jc); free(jv); free(hr); free(hc); free(hv); free(vmap); free(rmap);
    free(K); free(rhs); free(fx);
}

static void test_riccati_step_equals_dense_kkt_solve(void **state)
{
    (void)state;
    riccati_vs_dense(0, 0, 0.0);
    riccati_vs_dense(0, 1, 1e-3);
    riccati_vs_dense(1, 0, 0.5);
}

/* ---- against Ipopt ---------------------------------------------------------------- */

static void against_ipopt(int ferry, int N, int S, int cor, int heading)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result ri, rn;
    sk_nlp_report rep;
    double *wi, *ws, dmax = 0.0;
    int i, n;
    assert_non_null(fx);
    make_fixture(fx, ferry, N, S, cor, heading);
    build(fx);
    n = fx->prob.n;
    wi = malloc(sizeof(double) * n); ws = malloc(sizeof(double) * n);
    assert_true(wi && ws);
    memcpy(ws, fx->prob.w0, sizeof(double) * n);
    opts(&o);
    assert_int_equal(skerry_nlp_backend_ipopt()->solve(NULL, &fx->prob, &o, &ri), SKERRY_OK);
    memcpy(wi, fx->prob.w0, sizeof(double) * n);
    memcpy(fx->prob.w0, ws, sizeof(double) * n);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &rn), SKERRY_OK);
    assert_int_equal(rn.status, SKERRY_OK);
    assert_int_equal(rn.raw_status, SK_NATIVE_CONVERGED);
    assert_true(rn.iterations > 0 && rn.iterations < 200);
    /* same objective and the same local solution as Ipopt's */
    assert_true(fabs(rn.objective - ri.objective) <= 1e-6 * fabs(ri.objective));
    for (i = 0; i < n; i++) {
        double d = fabs(fx->prob.w0[i] - wi[i]) / (1.0 + fabs(wi[i]));
        if (d > dmax) dmax = d;
    }
    assert_true(dmax < 1e-4);
    /* feasible: defects, corridors, bounds, the requested boundary conditions */
    assert_int_equal(sk_nlp_evaluate(fx->nlp, fx->prob.w0, &rep), 0);
    assert_true(rep.max_defect < 1e-6);
    assert_true(rep.max_corridor_violation_m < 1e-6);
    assert_true(rep.max_bound_violation <= 0.0);
    for (i = 0; i < 6; i++) assert_true(fx->prob.w0[i] == fx->st.x_start[i]);
    assert_true(rep.goal_error_m < 1e-9 && rep.final_speed_mps < 1e-9);
    assert_true(fabs(rep.objective - rn.objective) <= 1e-12 * fabs(rn.objective));
    assert_true(rn.work_used_bytes > 0 && rn.work_used_bytes <= skerry_nlp_native_work_bytes(&fx->prob));
    free(wi); free(ws); free(fx);
}

static void test_same_optimum_as_ipopt_open_water(void **state)
{
    (void)state;
    against_ipopt(0, 12, 2, 0, 0);
}

static void test_same_optimum_as_ipopt_corridors(void **state)
{
    (void)state;
    against_ipopt(0, 16, 3, 2, 0);
    against_ipopt(0, 10, 2, 3, 1);
}

static void test_same_optimum_as_ipopt_ferry(void **state)
{
    (void)state;
    against_ipopt(1, 10, 2, 2, 1);
}

/* The final KKT residuals: the iterate callback's primal and dual infeasibility at
   the last iterate are below the tolerance, and an independent evaluation of g at the
   returned point keeps every row within its bounds. */
typedef struct kkt_rec { double pr, du, obj; int last; } kkt_rec;
typedef struct kkt_ctx { skerry_nlp_problem inner; kkt_rec r; } kkt_ctx;
static int kkt_f(void *c, const double *w, double *f) { kkt_ctx *k = c; return k->inner.f(k->inner.ctx, w, f); }
static int kkt_grad(void *c, const double *w, double *g) { kkt_ctx *k = c; return k->inner.grad_f(k->inner.ctx, w, g); }
static int kkt_g(void *c, const double *w, double *g) { kkt_ctx *k = c; return k->inner.g(k->inner.ctx, w, g); }
static int kkt_js(void *c, int *i, int *j) { kkt_ctx *k = c; return k->inner.jac_structure(k->inner.ctx, i, j); }
static int kkt_jv(void *c, const double *w, double *v) { kkt_ctx *k = c; return k->inner.jac_values(k->inner.ctx, w, v); }
static int kkt_hs(void *c, int *i, int *j) { kkt_ctx *k = c; return k->inner.hess_structure(k->inner.ctx, i, j); }
static int kkt_hv(void *c, const double *w, double s, const double *l, double *v)
{ kkt_ctx *k = c; return k->inner.hess_values(k->inner.ctx, w, s, l, v); }
static int kkt_it(void *c, int it, double obj, double pr, double du, const double *w)
{
    kkt_ctx *k = c;
    (void)w;
    k->r.pr = pr; k->r.du = du; k->r.obj = obj; k->r.last = it;
    return 0;
}

static void wrap(kkt_ctx *k, skerry_nlp_problem *q, const skerry_nlp_problem *p)
{
    k->inner = *p;
    *q = *p;
    q->ctx = k;
    q->f = kkt_f; q->grad_f = kkt_grad; q->g = kkt_g; q->jac_structure = kkt_js;
    q->jac_values = kkt_jv; q->hess_structure = kkt_hs; q->hess_values = kkt_hv;
    q->on_iteration = kkt_it;
}

static void test_final_kkt_residuals_below_tolerance(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result rn;
    skerry_nlp_problem q;
    kkt_ctx k;
    double *g;
    int i;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 12, 2, 2, 0);
    build(fx);
    memset(&k, 0, sizeof k);
    wrap(&k, &q, &fx->prob);
    opts(&o);
    o.tol = 1e-9;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &rn), SKERRY_OK);
    assert_int_equal(k.r.last, rn.iterations);
    assert_true(k.r.du <= 1e-9 * 100.0);   /* scaled by at most s_d = 100 */
    assert_true(k.r.pr <= 1e-9);
    g = malloc(sizeof(double) * fx->prob.m);
    assert_non_null(g);
    assert_int_equal(fx->prob.g(fx->prob.ctx, q.w0, g), 0);
    for (i = 0; i < fx->prob.m; i++) {
        assert_true(g[i] >= fx->prob.g_l[i] - 1e-9);
        assert_true(g[i] <= fx->prob.g_u[i] + 1e-9);
    }
    free(g); free(fx);
}

/* ---- failure modes ------------------------------------------------------------------- */

typedef struct fail_ctx {
    skerry_nlp_problem inner;
    int nan_in;        /* 1 f, 2 grad, 3 g, 4 jac, 5 hess */
    long calls, nan_after;
    int stop_at;       /* iterate callback asks to stop at this iteration (>0) */
    double clock;
} fail_ctx;

static int bad(fail_ctx *c, int which) { return c->nan_in == which && ++c->calls > c->nan_after; }
static int fl_f(void *x, const double *w, double *f)
{ fail_ctx *c = x; int r = c->inner.f(c->inner.ctx, w, f); if (bad(c, 1)) *f = NAN; return r; }
static int fl_grad(void *x, const double *w, double *g)
{ fail_ctx *c = x; int r = c->inner.grad_f(c->inner.ctx, w, g); if (bad(c, 2)) g[3] = NAN; return r; }
static int fl_g(void *x, const double *w, double *g)
{ fail_ctx *c = x; int r = c->inner.g(c->inner.ctx, w, g); if (bad(c, 3)) g[0] = NAN; return r; }
static int fl_js(void *x, int *i, int *j) { fail_ctx *c = x; return c->inner.jac_structure(c->inner.ctx, i, j); }
static int fl_jv(void *x, const double *w, double *v)
{ fail_ctx *c = x; int r = c->inner.jac_values(c->inner.ctx, w, v); if (bad(c, 4)) v[5] = INFINITY; return r; }
static int fl_hs(void *x, int *i, int *j) { fail_ctx *c = x; return c->inner.hess_structure(c->inner.ctx, i, j); }
static int fl_hv(void *x, const double *w, double s, const double *l, double *v)
{ fail_ctx *c = x; int r = c->inner.hess_values(c->inner.ctx, w, s, l, v); if (bad(c, 5)) v[2] = NAN; return r; }
static int fl_it(void *x, int it, double obj, double pr, double du, const double *w)
{ fail_ctx *c = x; (void)obj; (void)pr; (void)du; (void)w; return c->stop_at > 0 && it >= c->stop_at; }
static double fl_clock(void *x) { fail_ctx *c = x; c->clock += 1.0; return c->clock; }

static void fail_wrap(fail_ctx *c, skerry_nlp_problem *q, const skerry_nlp_problem *p)
{
    memset(c, 0, sizeof *c);
    c->inner = *p;
    *q = *p;
    q->ctx = c;
    q->f = fl_f; q->grad_f = fl_grad; q->g = fl_g; q->jac_structure = fl_js;
    q->jac_values = fl_jv; q->hess_structure = fl_hs; q->hess_values = fl_hv; q->on_iteration = fl_it;
}

static void test_iteration_cap_is_budget_status(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 10, 2, 2, 0);
    build(fx);
    opts(&o);
    o.max_iter = 2;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r), SKERRY_W_BUDGET);
    assert_int_equal(r.raw_status, SK_NATIVE_ITER_CAP);
    assert_int_equal(r.iterations, 2);
    assert_true(isfinite(r.objective));
    free(fx);
}

static void test_budget_and_iterate_callback_stop(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r;
    skerry_nlp_problem q;
    fail_ctx c;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 10, 2, 2, 0);
    build(fx);
    /* the clock advances 1 s per reading: a 3.5 s budget stops after a few iterations */
    fail_wrap(&c, &q, &fx->prob);
    opts(&o);
    o.budget_s = 3.5;
    o.now_s = fl_clock; o.now_ctx = &c;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_W_BUDGET);
    assert_int_equal(r.raw_status, SK_NATIVE_BUDGET);
    assert_true(r.iterations >= 1 && r.iterations < 10);
    /* the iterate callback stops it at iteration 3; w0 holds that iterate */
    make_fixture(fx, 0, 10, 2, 2, 0);
    build(fx);
    fail_wrap(&c, &q, &fx->prob);
    c.stop_at = 3;
    opts(&o);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_W_BUDGET);
    assert_int_equal(r.raw_status, SK_NATIVE_USER_STOP);
    assert_int_equal(r.iterations, 3);
    free(fx);
}

static void test_nan_in_each_callback(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r;
    skerry_nlp_problem q;
    fail_ctx c;
    int which;
    (void)state;
    assert_non_null(fx);
    for (which = 1; which <= 5; which++) {
        make_fixture(fx, 0, 8, 2, 2, 0);
        build(fx);
        fail_wrap(&c, &q, &fx->prob);
        c.nan_in = which;
        c.nan_after = 0;   /* at the initial point */
        opts(&o);
        assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_E_BACKEND);
        assert_int_equal(r.raw_status, SK_NATIVE_NAN);
        assert_non_null(strstr(r.text, "NaN"));
    }
    /* NaN in a gradient after two good evaluations: the run stops with the NaN status */
    make_fixture(fx, 0, 8, 2, 2, 0);
    build(fx);
    fail_wrap(&c, &q, &fx->prob);
    c.nan_in = 2;
    c.nan_after = 2;
    opts(&o);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_E_BACKEND);
    assert_int_equal(r.raw_status, SK_NATIVE_NAN);
    assert_int_equal(r.iterations, 2);
    free(fx);
}

static void test_contradictory_corridor_fails_cleanly(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r;
    skerry_status st;
    int p, h = 0;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 8, 2, 0, 0);
    /* at node 4: north <= 0 and north >= 200 */
    fx->cor.npts = 8 * 2 + 1;
    for (p = 0; p < fx->cor.npts; p++) {
        fx->hs_start[p] = h;
        if (p == 8) {
            fx->a[2 * h] = 1; fx->a[2 * h + 1] = 0; fx->b[h] = 0; h++;
            fx->a[2 * h] = -1; fx->a[2 * h + 1] = 0; fx->b[h] = -200; h++;
        }
    }
    fx->hs_start[fx->cor.npts] = h;
    fx->cor.nhs = h;
    fx->cor.hs_start = fx->hs_start; fx->cor.a = fx->a; fx->cor.b = fx->b;
    fx->st.corridor = &fx->cor;
    build(fx);
    opts(&o);
    st = skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r);
    assert_int_equal(st, SKERRY_E_BACKEND);
    /* the restoration phase ends at the least-squares infeasible point */
    assert_int_equal(r.raw_status, SK_NATIVE_INFEASIBLE);
    assert_true(r.restoration_iterations > 0);
    free(fx);
}

/* ---- feasibility restoration ---------------------------------------------------------
 * The Waechter-Biegler example (Math. Prog. 88, 2000) as a one-stage OCP:
 *   min x1  s.t.  x1^2 - x2 - 1 = 0,  x1 - x3 - 0.5 = 0,  x2, x3 >= 0,  from (-2, 3, 1).
 * Line-search interior-point methods that keep the linearised equalities stall there
 * (the step sizes go to zero away from any stationary point) unless they restore
 * feasibility; the solution is (1, 0, 0.5). Stages: x_0 = (0, 0) fixed, u_0 = x1,
 * x_1 = (x2, x3) = Phi(u_0) = (u^2 + c0, u - 0.5) through the dynamics rows
 * x_1 - Phi = 0 (c0 = -1 in the example). With c0 = +1 and x2 <= 0.5 it has no
 * feasible point. */
typedef struct wb {
    double wl[5], wu[5], gl[2], gu[2], w0[5];
    int xs[2], dr[1];
    double c0;
    skerry_nlp_stages sg;
    skerry_nlp_problem p;
} wb;
static int wb_f(void *c, const double *w, double *f) { (void)c; *f = w[2]; return 0; }
static int wb_grad(void *c, const double *w, double *g)
{ (void)c; (void)w; memset(g, 0, 5 * sizeof *g); g[2] = 1.0; return 0; }
static int wb_g(void *c, const double *w, double *g)
{ wb *b = c; g[0] = w[3] - (w[2] * w[2] + b->c0); g[1] = w[4] - (w[2] - 0.5); return 0; }
static int wb_js(void *c, int *i, int *j)
{ (void)c; i[0] = 0; j[0] = 2; i[1] = 0; j[1] = 3; i[2] = 1; j[2] = 2; i[3] = 1; j[3] = 4; return 0; }
static int wb_jv(void *c, const double *w, double *v)
{ (void)c; v[0] = -2.0 * w[2]; v[1] = 1.0; v[2] = -1.0; v[3] = 1.0; return 0; }
static int wb_hs(void *c, int *i, int *j) { (void)c; i[0] = 2; j[0] = 2; return 0; }
static int wb_hv(void *c, const double *w, double s, const double *l, double *v)
{ (void)c; (void)w; (void)s; v[0] = -2.0 * l[0]; return 0; }
static void wb_make(wb *b, double c0, double x2_max)
{
    int i;
    memset(b, 0, sizeof *b);
    for (i = 0; i < 5; i++) { b->wl[i] = -1e20; b->wu[i] = 1e20; }
    b->wl[0] = b->wu[0] = 0.0; b->wl[1] = b->wu[1] = 0.0;
    b->wl[3] = 0.0; b->wl[4] = 0.0; b->wu[3] = x2_max;
    b->w0[2] = -2.0; b->w0[3] = 3.0; b->w0[4] = 1.0;
    b->xs[0] = 0; b->xs[1] = 3; b->dr[0] = 0;
    b->c0 = c0;
    b->sg.N = 1; b->sg.nx = 2; b->sg.nu = 1; b->sg.x_start = b->xs; b->sg.dyn_row = b->dr;
    b->p.n = 5; b->p.m = 2; b->p.nnz_jac = 4; b->p.nnz_hess = 1;
    b->p.w_l = b->wl; b->p.w_u = b->wu; b->p.g_l = b->gl; b->p.g_u = b->gu; b->p.w0 = b->w0;
    b->p.ctx = b; b->p.f = wb_f; b->p.grad_f = wb_grad; b->p.g = wb_g;
    b->p.jac_structure = wb_js; b->p.jac_values = wb_jv;
    b->p.hess_structure = wb_hs; b->p.hess_values = wb_hv; b->p.stages = &b->sg;
}

static void test_restoration_rescues_the_waechter_biegler_example(void **state)
{
    wb b;
    skerry_nlp_options o;
    skerry_nlp_result r;
    (void)state;
    wb_make(&b, -1.0, 1e20);
    opts(&o);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &b.p, &o, &r), SKERRY_OK);
    assert_int_equal(r.raw_status, SK_NATIVE_CONVERGED);
    assert_true(r.restoration_iterations > 0 && r.restoration_iterations < r.iterations);
    /* the known solution, and the fixed start the caller gave */
    assert_true(fabs(b.w0[2] - 1.0) < 1e-6 && fabs(b.w0[3]) < 1e-6 && fabs(b.w0[4] - 0.5) < 1e-6);
    assert_true(fabs(r.objective - 1.0) < 1e-6);
    assert_true(b.w0[0] == 0.0 && b.w0[1] == 0.0);
    assert_true(b.w0[3] >= 0.0 && b.w0[4] >= 0.0);
}

static void test_infeasible_problem_reports_infeasible(void **state)
{
    wb b;
    skerry_nlp_options o;
    skerry_nlp_result r;
    (void)state;
    /* x2 = x1^2 + 1 >= 1 but x2 <= 0.5 */
    wb_make(&b, 1.0, 0.5);
    opts(&o);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &b.p, &o, &r), SKERRY_E_BACKEND);
    assert_int_equal(r.raw_status, SK_NATIVE_INFEASIBLE);
    assert_true(r.restoration_iterations > 0);
    assert_non_null(strstr(r.text, "infeasib"));
    /* the last iterate keeps the bounds and is as infeasible as the problem is:
       |x2 - x1^2 - 1| >= 0.5 wherever x2 <= 0.5 */
    assert_true(b.w0[3] >= 0.0 && b.w0[3] <= 0.5);
    assert_true(fabs(b.w0[3] - b.w0[2] * b.w0[2] - 1.0) >= 0.5);
}

static void test_unusable_problems_rejected(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r;
    skerry_nlp_problem q;
    skerry_nlp_stages sg;
    int dr[8];
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 8, 2, 2, 0);
    build(fx);
    opts(&o);
    q = fx->prob;
    q.stages = NULL;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_E_ARG);
    assert_int_equal(r.raw_status, SK_NATIVE_BAD_PROBLEM);
    assert_non_null(strstr(r.text, "stage"));
    /* dynamics rows that are not where the descriptor says */
    sg = *fx->prob.stages;
    memcpy(dr, sg.dyn_row, sizeof dr);
    dr[3] -= 1;
    sg.dyn_row = dr;
    q = fx->prob;
    q.stages = &sg;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_E_ARG);
    /* L-BFGS is not offered */
    q = fx->prob;
    o.lbfgs = 1;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &q, &o, &r), SKERRY_E_ARG);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, NULL, &o, &r), SKERRY_E_ARG);
    free(fx);
}

/* every work size below the need fails with SKERRY_E_NOMEM (never a crash, w0 kept);
   skerry_nlp_native_work_bytes is enough */
static void test_work_memory_exhaustion(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r;
    double *w0;
    size_t need, used, sz;
    int n;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 6, 2, 2, 0);
    build(fx);
    n = fx->prob.n;
    w0 = malloc(sizeof(double) * n);
    assert_non_null(w0);
    memcpy(w0, fx->prob.w0, sizeof(double) * n);
    need = skerry_nlp_native_work_bytes(&fx->prob);
    opts(&o);
    o.work_bytes = need;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r), SKERRY_OK);
    used = r.work_used_bytes;
    assert_true(used <= need && need - used <= 16);   /* exact up to the buffer's alignment */
    for (sz = 0; sz < used; sz += (sz < 4096 ? 16 : 997)) {
        memcpy(fx->prob.w0, w0, sizeof(double) * n);
        o.work_bytes = sz;
        assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r), SKERRY_E_NOMEM);
        assert_int_equal(r.raw_status, SK_NATIVE_NOMEM);
        assert_true(memcmp(fx->prob.w0, w0, sizeof(double) * n) == 0);
    }
    o.work = NULL;
    o.work_bytes = 0;
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r), SKERRY_E_NOMEM);
    free(w0); free(fx);
}

static void test_deterministic_bits(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_options o;
    skerry_nlp_result r1, r2;
    double *w1;
    int n;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 12, 2, 2, 0);
    build(fx);
    n = fx->prob.n;
    w1 = malloc(sizeof(double) * n);
    assert_non_null(w1);
    opts(&o);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r1), SKERRY_OK);
    memcpy(w1, fx->prob.w0, sizeof(double) * n);
    /* a fresh NLP (same input), a dirty work buffer */
    memset(work, 0xA5, sizeof work);
    make_fixture(fx, 0, 12, 2, 2, 0);
    build(fx);
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r2), SKERRY_OK);
    assert_int_equal(r1.iterations, r2.iterations);
    assert_true(memcmp(w1, fx->prob.w0, sizeof(double) * n) == 0);
    assert_true(memcmp(&r1.objective, &r2.objective, sizeof r1.objective) == 0);
    free(w1); free(fx);
}

/* the backend with its own buffer and clock (skerry_nlp_native_init) */
static double tick(void *x) { double *t = x; *t += 1e-3; return *t; }
static void test_native_ctx_uses_its_buffer_and_clock(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    skerry_nlp_native nb;
    skerry_nlp_options o;
    skerry_nlp_result r;
    double t = 0.0;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 8, 2, 1, 0);
    build(fx);
    skerry_nlp_native_init(&nb, work, sizeof work, tick, &t);
    memset(&o, 0, sizeof o);
    o.tol = 1e-8;
    assert_int_equal(nb.backend.solve(nb.backend.ctx, &fx->prob, &o, &r), SKERRY_OK);
    assert_true(nb.work_high_bytes == r.work_used_bytes && r.work_used_bytes > 0);
    assert_true(t > 0.0 && r.solver_ms > 0.0);
    free(fx);
}

/* the Ipopt option names the native back end takes: a smaller mu_init changes the
   path (a different iteration count) but not the optimum; bad values are rejected;
   Ipopt-only names are ignored */
static void test_extra_options(void **state)
{
    fixture *fx = malloc(sizeof *fx);
    double *w1;
    skerry_nlp_options o;
    skerry_nlp_result r1, r2;
    (void)state;
    assert_non_null(fx);
    make_fixture(fx, 0, 12, 2, 2, 0);
    build(fx);
    opts(&o);
    o.extra_options = "print_level 5\nlinear_solver ma27\n";
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r1), SKERRY_OK);
    w1 = malloc(sizeof(double) * (size_t)fx->prob.n);
    assert_non_null(w1);
    memcpy(w1, fx->prob.w0, sizeof(double) * (size_t)fx->prob.n);
    make_fixture(fx, 0, 12, 2, 2, 0);
    build(fx);
    o.extra_options = "mu_init 1e-3\nbound_push 1e-4 # comment\nbound_frac 1e-4\n";
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r2), SKERRY_OK);
    /* the options were taken: another path (other bits), the same optimum */
    assert_true(memcmp(w1, fx->prob.w0, sizeof(double) * (size_t)fx->prob.n) != 0);
    assert_true(fabs(r1.objective - r2.objective) <= 1e-6 * fabs(r1.objective));
    o.extra_options = "mu_init -1\n";
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r2), SKERRY_E_ARG);
    o.extra_options = "bound_frac 0.9\n";
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r2), SKERRY_E_ARG);
    o.extra_options = "mu_init abc\n";
    assert_int_equal(skerry_nlp_backend_native()->solve(NULL, &fx->prob, &o, &r2), SKERRY_E_ARG);
    free(w1);
    free(fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_riccati_step_equals_dense_kkt_solve),
        cmocka_unit_test(test_same_optimum_as_ipopt_open_water),
        cmocka_unit_test(test_same_optimum_as_ipopt_corridors),
        cmocka_unit_test(test_same_optimum_as_ipopt_ferry),
        cmocka_unit_test(test_final_kkt_residuals_below_tolerance),
        cmocka_unit_test(test_iteration_cap_is_budget_status),
        cmocka_unit_test(test_budget_and_iterate_callback_stop),
        cmocka_unit_test(test_nan_in_each_callback),
        cmocka_unit_test(test_contradictory_corridor_fails_cleanly),
        cmocka_unit_test(test_restoration_rescues_the_waechter_biegler_example),
        cmocka_unit_test(test_infeasible_problem_reports_infeasible),
        cmocka_unit_test(test_unusable_problems_rejected),
        cmocka_unit_test(test_work_memory_exhaustion),
        cmocka_unit_test(test_deterministic_bits),
        cmocka_unit_test(test_native_ctx_uses_its_buffer_and_clock),
        cmocka_unit_test(test_extra_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
