/* SPDX-License-Identifier: BSD-3-Clause */
/* Ipopt back end: HS071 to its published optimum (exact Hessian and L-BFGS), options,
   the wall-clock budget and the iterate callback, and short OCPs of the shooting NLP
   (straight and turning, open water and with a corridor) that converge to
   dynamically consistent trajectories ending at rest at the goal. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "nlp.h"
#include "vessel.h"

/* ---- HS071: min x1 x4 (x1 + x2 + x3) + x3,  x1 x2 x3 x4 >= 25,  sum x^2 = 40,
   1 <= x <= 5, start (1, 5, 5, 1). Optimum f* = 17.0140173 at
   (1, 4.7429996, 3.8211499, 1.3794083) (Hock & Schittkowski 1981). */
static int hs_f(void *c, const double *x, double *f)
{
    (void)c;
    *f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return 0;
}
static int hs_grad(void *c, const double *x, double *g)
{
    (void)c;
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
    return 0;
}
static int hs_g(void *c, const double *x, double *g)
{
    (void)c;
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return 0;
}
static int hs_js(void *c, int *ir, int *jc)
{
    int t;
    (void)c;
    for (t = 0; t < 8; t++) { ir[t] = t / 4; jc[t] = t % 4; }
    return 0;
}
static int hs_jv(void *c, const double *x, double *v)
{
    (void)c;
    v[0] = x[1] * x[2] * x[3]; v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3]; v[3] = x[0] * x[1] * x[2];
    v[4] = 2 * x[0]; v[5] = 2 * x[1]; v[6] = 2 * x[2]; v[7] = 2 * x[3];
    return 0;
}
static int hs_hs(void *c, int *ir, int *jc)
{
    int i, j, t = 0;
    (void)c;
    for (i = 0; i < 4; i++) for (j = 0; j <= i; j++) { ir[t] = i; jc[t] = j; t++; }
    return 0;
}
static int hs_hv(void *c, const double *x, double s, const double *l, double *v)
{
    /* lower triangle, row-major: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) .. (3,3) */
    (void)c;
    v[0] = s * 2 * x[3] + l[1] * 2;
    v[1] = s * x[3] + l[0] * x[2] * x[3];
    v[2] = l[1] * 2;
    v[3] = s * x[3] + l[0] * x[1] * x[3];
    v[4] = l[0] * x[0] * x[3];
    v[5] = l[1] * 2;
    v[6] = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    v[7] = s * x[0] + l[0] * x[0] * x[2];
    v[8] = s * x[0] + l[0] * x[0] * x[1];
    v[9] = l[1] * 2;
    return 0;
}

static double xl[4] = { 1, 1, 1, 1 }, xu[4] = { 5, 5, 5, 5 };
static double gl[2] = { 25, 40 }, gu[2] = { 2e19, 40 };

static void hs071(skerry_nlp_problem *p, double *x)
{
    memset(p, 0, sizeof *p);
    x[0] = 1; x[1] = 5; x[2] = 5; x[3] = 1;
    p->n = 4; p->m = 2; p->nnz_jac = 8; p->nnz_hess = 10;
    p->w_l = xl; p->w_u = xu; p->g_l = gl; p->g_u = gu; p->w0 = x;
    p->f = hs_f; p->grad_f = hs_grad; p->g = hs_g; p->jac_structure = hs_js;
    p->jac_values = hs_jv; p->hess_structure = hs_hs; p->hess_values = hs_hv;
}

static void opts_default(skerry_nlp_options *o)
{
    memset(o, 0, sizeof *o);
    o->max_iter = 200;
    o->tol = 1e-9;
}

static void hs071_reaches_known_optimum(void **state)
{
    const struct skerry_nlp_backend *be = skerry_nlp_backend_ipopt();
    skerry_nlp_problem p;
    skerry_nlp_options o;
    skerry_nlp_result r;
    double x[4];
    int lb;
    (void)state;
    for (lb = 0; lb < 2; lb++) {
        hs071(&p, x);
        opts_default(&o);
        o.lbfgs = lb;
        assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_OK);
        assert_int_equal(r.raw_status, 0);
        assert_true(fabs(r.objective - 17.0140173) < 1e-6);
        assert_true(fabs(x[0] - 1.0) < 1e-6 && fabs(x[1] - 4.7429996) < 1e-6);
        assert_true(fabs(x[2] - 3.8211499) < 1e-6 && fabs(x[3] - 1.3794083) < 1e-6);
        assert_true(r.iterations > 0 && r.iterations < 100);
        assert_non_null(strstr(r.text, "optimal"));
    }
}

static int stop_at_3(void *ctx, int iter, double obj, double inf_pr, double inf_du,
                     const double *w)
{
    int *seen = ctx;  /* hs071's callbacks ignore ctx */
    (void)obj; (void)inf_pr; (void)inf_du;
    if (w) seen[1] = 1;
    seen[0] = iter;
    return iter >= 3;   /* nonzero: stop */
}

static void budget_and_iterate_callback_stop_the_solve(void **state)
{
    const struct skerry_nlp_backend *be = skerry_nlp_backend_ipopt();
    skerry_nlp_problem p;
    skerry_nlp_options o;
    skerry_nlp_result r;
    double x[4];
    int seen[2] = { -1, 0 };
    (void)state;
    /* wall-clock budget that is already spent after the first iteration */
    hs071(&p, x);
    opts_default(&o);
    o.budget_s = 1e-12;
    assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_W_BUDGET);
    assert_int_equal(r.raw_status, 5);
    assert_non_null(strstr(r.text, "budget"));
    assert_true(x[0] >= 1 && x[0] <= 5);   /* an iterate inside the bounds came back */
    /* the iterate callback stops at iteration 3 and saw an iterate */
    hs071(&p, x);
    p.ctx = seen;
    p.on_iteration = stop_at_3;
    opts_default(&o);
    assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_W_BUDGET);
    assert_int_equal(seen[0], 3);
    assert_int_equal(seen[1], 1);
    assert_int_equal(r.iterations, 3);
    /* iteration cap */
    hs071(&p, x);
    opts_default(&o);
    o.max_iter = 2;
    assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_W_BUDGET);
    assert_int_equal(r.raw_status, -1);
}

static void options_pass_through_and_bad_ones_fail(void **state)
{
    const struct skerry_nlp_backend *be = skerry_nlp_backend_ipopt();
    skerry_nlp_problem p;
    skerry_nlp_options o;
    skerry_nlp_result r;
    double x[4];
    (void)state;
    hs071(&p, x);
    opts_default(&o);
    o.extra_options = "# comment\nmu_strategy adaptive\nacceptable_tol 1e-7\nmax_soc 2\n";
    assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_OK);
    assert_true(fabs(r.objective - 17.0140173) < 1e-6);
    hs071(&p, x);
    o.extra_options = "no_such_option 3\n";
    assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_E_ARG);
    hs071(&p, x);
    o.extra_options = NULL;
    p.grad_f = NULL;
    assert_int_equal(be->solve(be->ctx, &p, &o, &r), SKERRY_E_ARG);
}

/* ---- OCPs of the shooting NLP ---- */
static unsigned char pool[8 << 20];

typedef struct ocp_case {
    double goal_n, goal_e, t_max, u0;
    int N, with_cor, lbfgs;
} ocp_case;

static void solve_ocp(const ocp_case *oc, sk_nlp_report *rep, skerry_nlp_result *res)
{
    skerry_vessel_params vp;
    sk_nlp_setup st;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    skerry_nlp_options o;
    static sk_corridor cor;
    static int hs_start[2000];
    static double a[4000], b[2000];
    const struct skerry_nlp_backend *be = skerry_nlp_backend_ipopt();
    int S, p;

    skerry_vessel_telemetron(&vp);
    sk_nlp_setup_default(&st);
    st.vessel = &vp;
    st.x_start[3] = oc->u0;
    st.goal_north_m = oc->goal_n;
    st.goal_east_m = oc->goal_e;
    st.t_max_s = oc->t_max;
    st.N = oc->N;
    S = sk_nlp_default_substeps(st.t_max_s, st.N);
    if (oc->with_cor) {
        /* a channel: |east| <= 15 m at every node and substep point */
        cor.npts = st.N * S + 1;
        for (p = 0; p < cor.npts; p++) {
            hs_start[p] = 2 * p;
            a[4 * p] = 0; a[4 * p + 1] = 1; b[2 * p] = 15;
            a[4 * p + 2] = 0; a[4 * p + 3] = -1; b[2 * p + 1] = 15;
        }
        hs_start[cor.npts] = 2 * cor.npts;
        cor.nhs = 2 * cor.npts;
        cor.hs_start = hs_start; cor.a = a; cor.b = b;
        st.corridor = &cor;
    }
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&st, &ar, &nlp, &pr), SKERRY_OK);
    opts_default(&o);
    o.tol = 1e-8;
    o.max_iter = 500;
    o.lbfgs = oc->lbfgs;
    (void)be->solve(be->ctx, &pr, &o, res);
    assert_int_equal(sk_nlp_evaluate(nlp, pr.w0, rep), 0);
    if (oc->with_cor) {
        /* the guaranteed property: the channel holds at every substep point */
        assert_true(rep->max_corridor_violation_m < 1e-6);
    }
}

static void straight_ocp_converges_and_ends_at_rest(void **state)
{
    ocp_case oc = { 500, 0, 100, 0, 20, 0, 0 };
    sk_nlp_report rep;
    skerry_nlp_result res;
    (void)state;
    solve_ocp(&oc, &rep, &res);
    print_message("straight 500 m / 100 s: %d iterations, %.1f ms, energy %.4g J, defect %.2g\n",
                  res.iterations, res.solver_ms, rep.energy_J, rep.max_defect);
    assert_int_equal(res.status, SKERRY_OK);
    assert_true(rep.max_defect < 1e-6);
    assert_true(rep.goal_error_m < 1e-6);
    assert_true(rep.final_speed_mps < 1e-6);
    assert_true(rep.max_bound_violation < 1e-6);
    /* energy bounds: at least the work against linear damping at the mean speed is
       needed (50 * 5^2 * 100 s = 1.25e5 J), and far less than full thrust throughout */
    assert_true(rep.energy_J > 1.25e5);
    assert_true(rep.energy_J < 13100.0 * 10.0 * 100.0);
}

static void turning_ocp_in_a_channel_converges(void **state)
{
    ocp_case oc = { 400, 10, 100, 4, 20, 1, 0 };
    ocp_case turn = { 300, 300, 120, 3, 24, 0, 0 };
    sk_nlp_report rep;
    skerry_nlp_result res;
    (void)state;
    solve_ocp(&oc, &rep, &res);
    assert_int_equal(res.status, SKERRY_OK);
    assert_true(rep.max_defect < 1e-6 && rep.goal_error_m < 1e-6 && rep.final_speed_mps < 1e-6);
    solve_ocp(&turn, &rep, &res);
    print_message("turn to (300, 300) in 120 s: %d iterations, %.1f ms, energy %.4g J\n",
                  res.iterations, res.solver_ms, rep.energy_J);
    assert_int_equal(res.status, SKERRY_OK);
    assert_true(rep.max_defect < 1e-6 && rep.goal_error_m < 1e-6 && rep.final_speed_mps < 1e-6);
}

static void lbfgs_ocp_converges(void **state)
{
    ocp_case oc = { 500, 0, 100, 0, 20, 0, 1 };
    sk_nlp_report rep;
    skerry_nlp_result res;
    (void)state;
    solve_ocp(&oc, &rep, &res);
    print_message("L-BFGS straight: %d iterations, status %d\n", res.iterations, res.raw_status);
    assert_true(res.status == SKERRY_OK);
    assert_true(rep.max_defect < 1e-6 && rep.goal_error_m < 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hs071_reaches_known_optimum),
        cmocka_unit_test(budget_and_iterate_callback_stop_the_solve),
        cmocka_unit_test(options_pass_through_and_bad_ones_fail),
        cmocka_unit_test(straight_ocp_converges_and_ends_at_rest),
        cmocka_unit_test(turning_ocp_in_a_channel_converges),
        cmocka_unit_test(lbfgs_ocp_converges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
