/* SPDX-License-Identifier: BSD-3-Clause */
/* Gauss-Newton projection: closed forms (circle, linear systems solved densely by the
   test), bounds, weights, structure checks, and the arena fault loop. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "project.h"

static unsigned char pool[1 << 22];

/* ---- circle: c(w) = x^2 + y^2 - R^2 ----------------------------------------- */
typedef struct circle_ctx { double R; int calls; } circle_ctx;

static int circle_c(void *ctx, const double *w, double *c)
{
    circle_ctx *k = ctx;
    k->calls++;
    c[0] = w[0] * w[0] + w[1] * w[1] - k->R * k->R;
    return 0;
}

static int circle_j(void *ctx, const double *w, int *r, int *c, double *v)
{
    (void)ctx;
    r[0] = 0; c[0] = 0; v[0] = 2.0 * w[0];
    r[1] = 0; c[1] = 1; v[1] = 2.0 * w[1];
    return 0;
}

static void circle_projection_is_radial(void **state)
{
    /* the gradient of the circle constraint is radial, so every minimum-norm step stays
       on the ray through w0: the limit is R w0/|w0| */
    static const double starts[4][2] = { {3.0, 4.0}, {0.1, -0.05}, {-20.0, 7.0}, {0.0, 2.0} };
    int s;
    sk_arena a;
    (void)state;
    for (s = 0; s < 4; s++) {
        circle_ctx k = { 2.0, 0 };
        sk_project_problem pb;
        sk_project_report rep;
        double w[2], nrm;
        memset(&pb, 0, sizeof pb);
        pb.n = 2; pb.m = 1; pb.nnz_jac = 2; pb.ctx = &k; pb.c = circle_c; pb.jac = circle_j;
        w[0] = starts[s][0]; w[1] = starts[s][1];
        nrm = sqrt(w[0] * w[0] + w[1] * w[1]);
        sk_arena_init(&a, pool, sizeof pool);
        assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_OK);
        assert_true(rep.converged);
        assert_true(rep.c_inf <= 1e-9);
        assert_true(rep.iterations <= 12);
        assert_true(rep.iterations >= (s == 3 ? 0 : 1));
        assert_true(fabs(w[0] - 2.0 * starts[s][0] / nrm) < 1e-9);
        assert_true(fabs(w[1] - 2.0 * starts[s][1] / nrm) < 1e-9);
        assert_int_equal(a.used, 0);   /* arena released */
    }
}

/* ---- banded linear system A w = b --------------------------------------------- */
#define LN 40
#define LM 24
typedef struct lin_ctx {
    int nnz; int r[LM * 6]; int c[LM * 6]; double v[LM * 6]; double b[LM];
} lin_ctx;

static unsigned lcg(unsigned *s) { *s = *s * 1664525u + 1013904223u; return *s >> 8; }
static double urand(unsigned *s) { return (double)lcg(s) / 16777216.0; }

static void lin_make(lin_ctx *k, unsigned seed)
{
    int i, d;
    unsigned s = seed;
    k->nnz = 0;
    for (i = 0; i < LM; i++) {
        /* row i touches a band of 5 columns plus one far column (couples the ends) */
        for (d = 0; d < 5; d++) {
            k->r[k->nnz] = i; k->c[k->nnz] = (i + d) % LN;
            k->v[k->nnz] = urand(&s) * 2.0 - 1.0 + (d == 0 ? 3.0 : 0.0);
            k->nnz++;
        }
        k->r[k->nnz] = i; k->c[k->nnz] = LN - 1 - (i * 7) % LN;
        k->v[k->nnz] = 0.5 * urand(&s);
        k->nnz++;
        k->b[i] = urand(&s) * 10.0 - 5.0;
    }
}

static int lin_c(void *ctx, const double *w, double *c)
{
    lin_ctx *k = ctx;
    int i, t;
    for (i = 0; i < LM; i++) c[i] = -k->b[i];
    for (t = 0; t < k->nnz; t++) c[k->r[t]] += k->v[t] * w[k->c[t]];
    return 0;
}

static int lin_j(void *ctx, const double *w, int *r, int *c, double *v)
{
    lin_ctx *k = ctx;
    (void)w;
    memcpy(r, k->r, sizeof(int) * (size_t)k->nnz);
    memcpy(c, k->c, sizeof(int) * (size_t)k->nnz);
    memcpy(v, k->v, sizeof(double) * (size_t)k->nnz);
    return 0;
}

/* dense oracle: x = w0 - D A^T (A D A^T)^-1 (A w0 - b), Gaussian elimination */
static void lin_oracle(const lin_ctx *k, const double *w0, const double *Dg, double *x)
{
    static double A[LM][LN], G[LM][LM + 1];
    int i, j, t, p;
    memset(A, 0, sizeof A);
    for (t = 0; t < k->nnz; t++) A[k->r[t]][k->c[t]] += k->v[t];
    for (i = 0; i < LM; i++) {
        double ri = -k->b[i];
        for (j = 0; j < LN; j++) ri += A[i][j] * w0[j];
        G[i][LM] = ri;
        for (p = 0; p < LM; p++) {
            double s = 0.0;
            for (j = 0; j < LN; j++) s += A[i][j] * Dg[j] * A[p][j];
            G[i][p] = s;
        }
    }
    for (i = 0; i < LM; i++) {
        int piv = i;
        for (p = i + 1; p < LM; p++) if (fabs(G[p][i]) > fabs(G[piv][i])) piv = p;
        for (j = 0; j <= LM; j++) { double tmp = G[i][j]; G[i][j] = G[piv][j]; G[piv][j] = tmp; }
        for (p = 0; p < LM; p++) {
            double f;
            if (p == i) continue;
            f = G[p][i] / G[i][i];
            for (j = i; j <= LM; j++) G[p][j] -= f * G[i][j];
        }
    }
    for (j = 0; j < LN; j++) {
        double s = 0.0;
        for (i = 0; i < LM; i++) s += A[i][j] * G[i][LM] / G[i][i];
        x[j] = w0[j] - Dg[j] * s;
    }
}

static void linear_projection_matches_dense_min_norm(void **state)
{
    lin_ctx k;
    sk_project_problem pb;
    sk_project_report rep;
    double w0[LN], w[LN], x[LN], wt[LN], Dg[LN];
    unsigned s = 99;
    int j, seed, weighted;
    sk_arena a;
    (void)state;
    for (seed = 1; seed <= 4; seed++) {
        for (weighted = 0; weighted < 2; weighted++) {
            lin_make(&k, (unsigned)seed * 7919u);
            for (j = 0; j < LN; j++) {
                w0[j] = urand(&s) * 4.0 - 2.0;
                wt[j] = weighted ? 0.5 + 2.0 * urand(&s) : 1.0;
                Dg[j] = 1.0 / (wt[j] * wt[j]);
                w[j] = w0[j];
            }
            memset(&pb, 0, sizeof pb);
            pb.n = LN; pb.m = LM; pb.nnz_jac = k.nnz; pb.ctx = &k;
            pb.c = lin_c; pb.jac = lin_j; pb.weight = weighted ? wt : NULL;
            sk_arena_init(&a, pool, sizeof pool);
            assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_OK);
            assert_true(rep.iterations <= 2);   /* linear: one step (maybe a polish) */
            assert_true(rep.c_inf <= 1e-9);
            assert_true(rep.c_inf_initial > 1e-3);
            assert_true(rep.nnz_L > 0);
            lin_oracle(&k, w0, Dg, x);
            for (j = 0; j < LN; j++) assert_true(fabs(w[j] - x[j]) < 1e-8);
        }
    }
}

static void fixed_and_bounded_variables_are_respected(void **state)
{
    lin_ctx k;
    sk_project_problem pb;
    sk_project_report rep;
    double ws[LN], w0[LN], w[LN], lo[LN], hi[LN], c[LM];
    unsigned s = 5;
    int i, j, t, trial;
    sk_arena a;
    (void)state;
    for (trial = 0; trial < 5; trial++) {
        lin_make(&k, 31337u + (unsigned)trial);
        /* a known feasible point ws makes the boxed problem feasible by construction */
        for (j = 0; j < LN; j++) {
            ws[j] = urand(&s) * 2.0 - 1.0;
            w0[j] = ws[j] + 0.6 * (urand(&s) - 0.5);
            lo[j] = -1e20; hi[j] = 1e20;
        }
        for (i = 0; i < LM; i++) k.b[i] = 0.0;
        for (t = 0; t < k.nnz; t++) k.b[k.r[t]] += k.v[t] * ws[k.c[t]];
        /* fixed variables (at the guess: never moved) and tight boxes about ws (the
           guess may start outside them: it is clipped first) */
        for (j = 0; j < LN; j += 5) { lo[j] = hi[j] = w0[j] = ws[j]; }
        for (j = 2; j < LN; j += 5) { lo[j] = ws[j] - 0.05; hi[j] = ws[j] + 0.05; }
        memcpy(w, w0, sizeof w);
        memset(&pb, 0, sizeof pb);
        pb.n = LN; pb.m = LM; pb.nnz_jac = k.nnz; pb.ctx = &k;
        pb.c = lin_c; pb.jac = lin_j; pb.w_l = lo; pb.w_u = hi;
        sk_arena_init(&a, pool, sizeof pool);
        assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_OK);
        lin_c(&k, w, c);
        for (j = 0; j < LM; j++) assert_true(fabs(c[j]) <= 1e-9);
        for (j = 0; j < LN; j++) {
            assert_true(w[j] >= lo[j] && w[j] <= hi[j]);
            if (j % 5 == 0) assert_true(w[j] == w0[j]);
        }
    }
}

/* ---- infeasible: x^2 + 1 = 0 never converges -> capped, best iterate kept ------ */
static int inf_c(void *ctx, const double *w, double *c) { (void)ctx; c[0] = w[0] * w[0] + 1.0; return 0; }
static int inf_j(void *ctx, const double *w, int *r, int *c, double *v)
{ (void)ctx; r[0] = 0; c[0] = 0; v[0] = 2.0 * w[0]; return 0; }

static void infeasible_system_reports_failure(void **state)
{
    sk_project_problem pb;
    sk_project_report rep;
    double w[1] = { 0.7 };
    sk_arena a;
    (void)state;
    memset(&pb, 0, sizeof pb);
    pb.n = 1; pb.m = 1; pb.nnz_jac = 1; pb.c = inf_c; pb.jac = inf_j;
    sk_arena_init(&a, pool, sizeof pool);
    assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_E_INTERNAL);
    assert_false(rep.converged);
    assert_true(rep.c_inf >= 1.0);
    assert_true(rep.c_inf <= rep.c_inf_initial);
    assert_true(fabs(w[0] * w[0] + 1.0 - rep.c_inf) < 1e-12);
}

/* ---- changing structure / bad indices are argument errors ------------------------ */
static int bad_j(void *ctx, const double *w, int *r, int *c, double *v)
{ (void)ctx; (void)w; r[0] = 0; c[0] = 5; v[0] = 1.0; r[1] = 0; c[1] = 1; v[1] = 1.0; return 0; }
static int shifting_j(void *ctx, const double *w, int *r, int *c, double *v)
{
    circle_ctx *k = ctx;
    int flip = k->calls > 1;
    r[0] = 0; c[0] = flip; v[0] = 2.0 * w[flip];
    r[1] = 0; c[1] = 1 - flip; v[1] = 2.0 * w[1 - flip];
    return 0;
}

static void bad_jacobians_are_rejected(void **state)
{
    circle_ctx k = { 1.0, 0 };
    sk_project_problem pb;
    sk_project_report rep;
    double w[2] = { 3.0, 1.0 };
    sk_arena a;
    (void)state;
    memset(&pb, 0, sizeof pb);
    pb.n = 2; pb.m = 1; pb.nnz_jac = 2; pb.ctx = &k; pb.c = circle_c; pb.jac = bad_j;
    sk_arena_init(&a, pool, sizeof pool);
    assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_E_ARG);
    pb.jac = shifting_j;
    assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_E_ARG);
    pb.jac = circle_j; pb.n = 0;
    assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_E_ARG);
}

/* ---- nonlinear chain (a discretised pendulum-like ODE), shooting-style ------------
   x_{k+1} = x_k + h (sin x_k + u_k), x_0 = 0.3 fixed via a constraint, x_K = -0.2 */
#define CK 30
static int chain_c(void *ctx, const double *w, double *c)
{
    int k;
    const double h = 0.2;
    (void)ctx;
    /* w = [x0, u0, x1, u1, ..., x_K] */
    c[0] = w[0] - 0.3;
    for (k = 0; k < CK; k++)
        c[k + 1] = w[2 * k + 2] - (w[2 * k] + h * (sin(w[2 * k]) + w[2 * k + 1]));
    c[CK + 1] = w[2 * CK] + 0.2;
    return 0;
}
static int chain_j(void *ctx, const double *w, int *r, int *c, double *v)
{
    int k, t = 0;
    const double h = 0.2;
    (void)ctx;
    r[t] = 0; c[t] = 0; v[t++] = 1.0;
    for (k = 0; k < CK; k++) {
        r[t] = k + 1; c[t] = 2 * k + 2; v[t++] = 1.0;
        r[t] = k + 1; c[t] = 2 * k; v[t++] = -(1.0 + h * cos(w[2 * k]));
        r[t] = k + 1; c[t] = 2 * k + 1; v[t++] = -h;
    }
    r[t] = CK + 1; c[t] = 2 * CK; v[t++] = 1.0;
    return 0;
}

static void nonlinear_chain_converges_quadratically(void **state)
{
    sk_project_problem pb;
    sk_project_report rep;
    double w[2 * CK + 1], c[CK + 2];
    unsigned s = 3;
    int j;
    sk_arena a;
    (void)state;
    for (j = 0; j < 2 * CK + 1; j++) w[j] = urand(&s) * 2.0 - 1.0;
    memset(&pb, 0, sizeof pb);
    pb.n = 2 * CK + 1; pb.m = CK + 2; pb.nnz_jac = 3 * CK + 2;
    pb.c = chain_c; pb.jac = chain_j;
    sk_arena_init(&a, pool, sizeof pool);
    assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_OK);
    assert_true(rep.iterations <= 8);
    chain_c(NULL, w, c);
    for (j = 0; j < CK + 2; j++) assert_true(fabs(c[j]) <= 1e-9);
}

/* ---- arena fault loop ---------------------------------------------------------- */
static void every_allocation_failure_is_reported(void **state)
{
    lin_ctx k;
    sk_project_problem pb;
    sk_project_report rep;
    double w[LN];
    long fail;
    int j, done = 0;
    sk_arena a;
    (void)state;
    lin_make(&k, 4242u);
    memset(&pb, 0, sizeof pb);
    pb.n = LN; pb.m = LM; pb.nnz_jac = k.nnz; pb.ctx = &k; pb.c = lin_c; pb.jac = lin_j;
    for (fail = 1; fail < 200 && !done; fail++) {
        skerry_status st;
        for (j = 0; j < LN; j++) w[j] = 0.1 * j;
        sk_arena_init(&a, pool, sizeof pool);
        a.fail_at = fail;
        st = sk_project_run(&pb, NULL, w, &a, &rep);
        if (st == SKERRY_OK) done = 1;
        else assert_int_equal(st, SKERRY_E_NOMEM);
    }
    assert_true(done);
    /* and a pool too small for the workspace */
    sk_arena_init(&a, pool, 2048);
    assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_E_NOMEM);
}


/* ---- the vessel dynamics of the multiple-shooting NLP (src/nlp.h) ----------------- */
#include "nlp.h"
#include "vessel.h"

typedef struct dyn_ctx { sk_nlp *nlp; int nnz; int *ir, *jc; } dyn_ctx;
static int dyn_c(void *ctx, const double *w, double *c)
{
    dyn_ctx *d = ctx;
    return sk_nlp_eval_dynamics(d->nlp, w, c, NULL);
}
static int dyn_j(void *ctx, const double *w, int *r, int *c, double *v)
{
    dyn_ctx *d = ctx;
    memcpy(r, d->ir, sizeof(int) * (size_t)d->nnz);
    memcpy(c, d->jc, sizeof(int) * (size_t)d->nnz);
    return sk_nlp_eval_dynamics(d->nlp, w, NULL, v);
}

/* own RK4 of sk_vessel_rhs: the defect of interval k, independent of nlp.c */
static double own_defect(const skerry_vessel_params *p, const double *w, int N, int S,
                         double t_max)
{
    double worst = 0.0, h = t_max / N / S;
    int k, s, i;
    for (k = 0; k < N; k++) {
        double x[6], k1[6], k2[6], k3[6], k4[6], t[6];
        const double *XN = w + SK_NLP_UI(k);
        memcpy(x, w + SK_NLP_XI(k), sizeof x);
        for (s = 0; s < S; s++) {
            sk_vessel_rhs(p, x, XN, k1);
            for (i = 0; i < 6; i++) t[i] = x[i] + 0.5 * h * k1[i];
            sk_vessel_rhs(p, t, XN, k2);
            for (i = 0; i < 6; i++) t[i] = x[i] + 0.5 * h * k2[i];
            sk_vessel_rhs(p, t, XN, k3);
            for (i = 0; i < 6; i++) t[i] = x[i] + h * k3[i];
            sk_vessel_rhs(p, t, XN, k4);
            for (i = 0; i < 6; i++) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        }
        for (i = 0; i < 6; i++) {
            double d = fabs(x[i] - w[SK_NLP_XI(k + 1) + i]);
            if (d > worst) worst = d;
        }
    }
    return worst;
}

static void vessel_dynamics_projection_reaches_feasibility(void **state)
{
    static skerry_vessel_params vp;
    static double w[8 * 60 + 6];
    sk_nlp_setup st;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    sk_project_problem pb;
    sk_project_report rep;
    sk_arena a;
    dyn_ctx d;
    double *wt;
    unsigned s = 17;
    int j, weighted;
    (void)state;
    skerry_vessel_telemetron(&vp);
    for (weighted = 0; weighted < 2; weighted++) {
        sk_arena_init(&a, pool, sizeof pool);
        sk_nlp_setup_default(&st);
        st.vessel = &vp;
        st.goal_north_m = 500.0; st.goal_east_m = 120.0;
        st.t_max_s = 150.0; st.N = 60;
        assert_int_equal(sk_nlp_build(&st, &a, &nlp, &pr), SKERRY_OK);
        assert_int_equal(pr.n, 8 * 60 + 6);
        memcpy(w, pr.w0, sizeof(double) * (size_t)pr.n);   /* straight-line guess */
        for (j = 0; j < pr.n; j++) {                        /* perturbed */
            int c = j % 8;
            double amp = c < 2 ? 3.0 : c == 2 ? 0.05 : c < 6 ? 0.1 : 200.0;
            if (pr.w_l[j] == pr.w_u[j]) continue;
            w[j] += amp * (2.0 * urand(&s) - 1.0);
        }
        d.nlp = nlp;
        d.nnz = sk_nlp_dyn_nnz(nlp);
        d.ir = SK_NEW(&a, int, d.nnz);
        d.jc = SK_NEW(&a, int, d.nnz);
        wt = SK_NEW(&a, double, pr.n);
        assert_non_null(d.ir); assert_non_null(d.jc); assert_non_null(wt);
        sk_nlp_dyn_structure(nlp, d.ir, d.jc);
        /* weighted: inputs are cheap to change (1e-3 per N), states cost 1 per unit */
        for (j = 0; j < pr.n; j++) wt[j] = (weighted && j % 8 >= 6) ? 1e-3 : 1.0;
        memset(&pb, 0, sizeof pb);
        pb.n = pr.n; pb.m = sk_nlp_dyn_m(nlp); pb.nnz_jac = d.nnz; pb.ctx = &d;
        pb.c = dyn_c; pb.jac = dyn_j; pb.w_l = pr.w_l; pb.w_u = pr.w_u;
        pb.weight = weighted ? wt : NULL;
        assert_true(own_defect(&vp, w, 60, sk_nlp_substeps(nlp), 150.0) > 0.1);
        assert_int_equal(sk_project_run(&pb, NULL, w, &a, &rep), SKERRY_OK);
        print_message("vessel (%s): %d iterations, ||c|| %.3g -> %.3g, nnz(L) %d\n",
                      weighted ? "weighted" : "unweighted", rep.iterations,
                      rep.c_inf_initial, rep.c_inf, rep.nnz_L);
        assert_true(rep.iterations <= (weighted ? 6 : 15));
        assert_true(rep.c_inf < 1e-8);
        assert_true(own_defect(&vp, w, 60, sk_nlp_substeps(nlp), 150.0) < 1e-8);
        for (j = 0; j < pr.n; j++) assert_true(w[j] >= pr.w_l[j] && w[j] <= pr.w_u[j]);
        /* boundary conditions hold exactly (fixed variables never move) */
        assert_true(w[SK_NLP_XI(60)] == 500.0 && w[SK_NLP_XI(60) + 1] == 120.0);
        assert_true(w[0] == 0.0 && w[3] == 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(circle_projection_is_radial),
        cmocka_unit_test(linear_projection_matches_dense_min_norm),
        cmocka_unit_test(fixed_and_bounded_variables_are_respected),
        cmocka_unit_test(infeasible_system_reports_failure),
        cmocka_unit_test(bad_jacobians_are_rejected),
        cmocka_unit_test(nonlinear_chain_converges_quadratically),
        cmocka_unit_test(every_allocation_failure_is_reported),
        cmocka_unit_test(vessel_dynamics_projection_reaches_feasibility),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
