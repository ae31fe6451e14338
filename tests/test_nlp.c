/* SPDX-License-Identifier: BSD-3-Clause */
/* Multiple-shooting NLP: every derivative block against central finite differences
   (dynamics Jacobian = RK4 interval sensitivities, corridor rows at RK4 substep points,
   cost gradient, full constraint Jacobian, Hessian of the Lagrangian with random
   multipliers), declared sparsity against the finite-difference pattern, layout,
   bounds, reports against closed forms, argument checks and the OOM loop. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "nlp.h"
#include "vessel.h"

static unsigned char pool[4 << 20];
static int state_rows;   /* substep_state_rows of the next fixtures */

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
} fixture;

/* A curved open-water OCP; with_cor: 0..3 halfspaces per point around the warm start */
static void make_fixture(fixture *fx, int ferry, int N, int S, int with_cor, int heading)
{
    int k, p, h = 0;
    unsigned seed = 7u;
    memset(fx, 0, sizeof *fx);
    if (ferry) skerry_vessel_ferry(&fx->vp); else skerry_vessel_telemetron(&fx->vp);
    sk_nlp_setup_default(&fx->st);
    fx->st.vessel = &fx->vp;
    fx->st.x_start[0] = 10; fx->st.x_start[1] = -20; fx->st.x_start[2] = 0.2;
    fx->st.x_start[3] = ferry ? 1.5 : 3.0;
    fx->st.goal_north_m = ferry ? 60 : 130; fx->st.goal_east_m = ferry ? 30 : 80;
    fx->st.goal_heading_set = heading; fx->st.goal_psi_rad = 0.9;
    fx->st.t_max_s = 5.0 * N;
    fx->st.N = N;
    fx->st.substeps = S;
    fx->st.substep_state_rows = state_rows;
    sk_nlp_straight_guess(&fx->st, fx->xg, fx->ug);
    /* perturb the guess so that every term is exercised (yaw, sway, turning moment) */
    for (k = 1; k < N; k++) {
        fx->xg[6 * k + 2] += 0.3 * (urand(&seed) - 0.5);
        fx->xg[6 * k + 3] *= 0.8 + 0.4 * urand(&seed);
        fx->xg[6 * k + 4] = 0.2 * (urand(&seed) - 0.5);
        fx->xg[6 * k + 5] = 0.05 * (urand(&seed) - 0.5);
    }
    for (k = 0; k < N; k++) {
        fx->ug[2 * k] *= 0.5 + urand(&seed);
        fx->ug[2 * k + 1] = (ferry ? 300 : 1500) * (urand(&seed) - 0.5);
    }
    fx->st.x_guess = fx->xg;
    fx->st.u_guess = fx->ug;
    if (with_cor) {
        sk_nlp_guess_points(&fx->vp, fx->xg, fx->ug, N, S, fx->st.t_max_s, fx->pts);
        fx->cor.npts = N * S + 1;
        for (p = 0; p < fx->cor.npts; p++) {
            int nh = (p * 7 + 3) % ((with_cor > 3 ? 3 : with_cor) + 1), j;
            fx->hs_start[p] = h;
            for (j = 0; j < nh; j++, h++) {
                double ang = 6.2831853 * urand(&seed);
                fx->a[2 * h] = cos(ang); fx->a[2 * h + 1] = sin(ang);
                fx->b[h] = fx->a[2 * h] * fx->pts[p].x + fx->a[2 * h + 1] * fx->pts[p].y
                         + 5 + 20 * urand(&seed);
            }
            /* with_cor 4: also a box of half side 40 + p m (axis normals) */
            for (j = 0; with_cor == 4 && j < 4; j++, h++) {
                fx->a[2 * h] = j < 2 ? (j == 0 ? 1.0 : -1.0) : 0.0;
                fx->a[2 * h + 1] = j < 2 ? 0.0 : (j == 2 ? 1.0 : -1.0);
                fx->b[h] = fx->a[2 * h] * fx->pts[p].x + fx->a[2 * h + 1] * fx->pts[p].y + 40 + p;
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

/* dense matrix from triplets */
static void dense(int m, int n, int nnz, const int *ir, const int *jc, const double *v,
                  double *D)
{
    int t;
    memset(D, 0, sizeof(double) * (size_t)m * (size_t)n);
    for (t = 0; t < nnz; t++) D[(size_t)ir[t] * n + jc[t]] += v[t];
}

static double step_of(int col)
{
    int c = col % 8;
    return c >= 6 ? 1e-2 : (c < 2 ? 1e-4 : 1e-6);
}

/* worst relative error between analytic A and finite-difference F (m x n), with a
   floor of 1e-6 of the row's largest entry (absolute differences under 1e-8, the
   finite-difference noise level here, are accepted); also checks that F vanishes where A's
   pattern is empty (pattern[] != 0 marks declared entries). */
static double compare(const double *A, const double *F, const unsigned char *pat, int m,
                      int n, double *out_of_pattern)
{
    double worst = 0.0, oop = 0.0;
    int i, j;
    for (i = 0; i < m; i++) {
        double mx = 0.0;
        for (j = 0; j < n; j++) if (fabs(A[(size_t)i * n + j]) > mx) mx = fabs(A[(size_t)i * n + j]);
        for (j = 0; j < n; j++) {
            double a = A[(size_t)i * n + j], f = F[(size_t)i * n + j];
            double den = fmax(fabs(a), fmax(1e-6 * mx, 1e-10));
            if (!pat[(size_t)i * n + j]) { if (fabs(f) > oop) oop = fabs(f); continue; }
            if (fabs(a - f) <= 1e-8) continue;   /* below the finite-difference noise */
            if (fabs(a - f) / den > worst) {
                worst = fabs(a - f) / den;
                if (getenv("SK_DEBUG")) print_message("worst so far (%d,%d) a=%.10g fd=%.10g\n", i, j, a, f);
            }
        }
    }
    *out_of_pattern = oop;
    return worst;
}

static void check_all_derivatives(int ferry, int N, int S, int with_cor, int heading,
                                  int cache)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    double *w, *J, *F, *gp, *gm, *lam, *H, *HF;
    unsigned char *pat;
    int *ir, *jc, n, m, i, j, t;
    double *vals, err, oop, f0;
    unsigned seed = 11u;

    make_fixture(&fx, ferry, N, S, with_cor, heading);
    fx.st.stage_cache = cache;
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(sk_nlp_has_stage_cache(nlp), cache >= 0);
    n = pr.n; m = pr.m;
    assert_int_equal(n, 8 * N + 6);
    w = malloc(sizeof(double) * n);
    memcpy(w, pr.w0, sizeof(double) * n);
    /* move the fixed ones too: derivatives must hold everywhere */
    for (i = 0; i < n; i++) w[i] += 1e-3 * (urand(&seed) - 0.5) * (i % 8 >= 6 ? 100 : 1);

    /* ---- objective gradient ---- */
    {
        double *g = malloc(sizeof(double) * n), *gf = malloc(sizeof(double) * n);
        unsigned char *pg = malloc((size_t)n);
        assert_int_equal(pr.grad_f(pr.ctx, w, g), 0);
        assert_int_equal(pr.f(pr.ctx, w, &f0), 0);
        for (j = 0; j < n; j++) {
            double hh = step_of(j), fp, fm, s = w[j];
            w[j] = s + hh; pr.f(pr.ctx, w, &fp);
            w[j] = s - hh; pr.f(pr.ctx, w, &fm);
            w[j] = s;
            gf[j] = (fp - fm) / (2 * hh);
            pg[j] = 1;
        }
        err = compare(g, gf, pg, 1, n, &oop);
        if (!(err < 1e-5)) fail_msg("cost gradient rel err %g", err);
        free(g); free(gf); free(pg);
    }

    /* ---- constraint Jacobian (defects + corridor rows at nodes and substeps) ---- */
    ir = malloc(sizeof(int) * pr.nnz_jac);
    jc = malloc(sizeof(int) * pr.nnz_jac);
    vals = malloc(sizeof(double) * pr.nnz_jac);
    J = malloc(sizeof(double) * (size_t)m * n);
    F = malloc(sizeof(double) * (size_t)m * n);
    pat = calloc((size_t)m * n, 1);
    gp = malloc(sizeof(double) * m);
    gm = malloc(sizeof(double) * m);
    assert_int_equal(pr.jac_structure(pr.ctx, ir, jc), 0);
    for (t = 0; t < pr.nnz_jac; t++) {
        assert_true(ir[t] >= 0 && ir[t] < m && jc[t] >= 0 && jc[t] < n);
        assert_int_equal(pat[(size_t)ir[t] * n + jc[t]], 0);   /* no duplicates */
        pat[(size_t)ir[t] * n + jc[t]] = 1;
    }
    assert_int_equal(pr.jac_values(pr.ctx, w, vals), 0);
    dense(m, n, pr.nnz_jac, ir, jc, vals, J);
    for (j = 0; j < n; j++) {
        double hh = step_of(j), s = w[j];
        w[j] = s + hh; assert_int_equal(pr.g(pr.ctx, w, gp), 0);
        w[j] = s - hh; assert_int_equal(pr.g(pr.ctx, w, gm), 0);
        w[j] = s;
        for (i = 0; i < m; i++) F[(size_t)i * n + j] = (gp[i] - gm[i]) / (2 * hh);
    }
    err = compare(J, F, pat, m, n, &oop);
    if (!(err < 1e-5)) fail_msg("constraint Jacobian rel err %g", err);
    if (!(oop < 1e-9)) fail_msg("Jacobian nonzero outside pattern: %g", oop);

    /* ---- Hessian of the Lagrangian with random multipliers ---- */
    lam = malloc(sizeof(double) * m);
    for (i = 0; i < m; i++) lam[i] = 2.0 * urand(&seed) - 1.0;
    {
        int nh = pr.nnz_hess;
        int *hr = malloc(sizeof(int) * nh), *hc = malloc(sizeof(int) * nh);
        double *hv = malloc(sizeof(double) * nh), sigma = 0.7;
        double *gl_p = malloc(sizeof(double) * n), *gl_m = malloc(sizeof(double) * n);
        unsigned char *hp = calloc((size_t)n * n, 1);
        H = malloc(sizeof(double) * (size_t)n * n);
        HF = malloc(sizeof(double) * (size_t)n * n);
        assert_int_equal(pr.hess_structure(pr.ctx, hr, hc), 0);
        for (t = 0; t < nh; t++) {
            assert_true(hr[t] >= hc[t]);          /* lower triangle */
            assert_int_equal(hp[(size_t)hr[t] * n + hc[t]], 0);
            hp[(size_t)hr[t] * n + hc[t]] = 1;
        }
        assert_int_equal(pr.hess_values(pr.ctx, w, sigma, lam, hv), 0);
        dense(n, n, nh, hr, hc, hv, H);
        /* FD of grad L = sigma grad f + J^T lam, lower triangle compared */
        for (j = 0; j < n; j++) {
            double hh = step_of(j), s = w[j];
            int pass;
            for (pass = 0; pass < 2; pass++) {
                double *gl = pass ? gl_m : gl_p;
                w[j] = s + (pass ? -hh : hh);
                pr.grad_f(pr.ctx, w, gl);
                for (i = 0; i < n; i++) gl[i] *= sigma;
                pr.jac_values(pr.ctx, w, vals);
                for (t = 0; t < pr.nnz_jac; t++) gl[jc[t]] += lam[ir[t]] * vals[t];
            }
            w[j] = s;
            for (i = 0; i < n; i++) HF[(size_t)i * n + j] = (gl_p[i] - gl_m[i]) / (2 * hh);
        }
        /* keep the lower triangle of HF (symmetrised) */
        for (i = 0; i < n; i++)
            for (j = 0; j < i; j++) {
                HF[(size_t)i * n + j] = 0.5 * (HF[(size_t)i * n + j] + HF[(size_t)j * n + i]);
                HF[(size_t)j * n + i] = 0.0;
            }
        err = compare(H, HF, hp, n, n, &oop);
        if (!(err < 1e-5)) fail_msg("Hessian rel err %g", err);
        if (!(oop < 1e-7)) fail_msg("Hessian nonzero outside pattern: %g", oop);
        free(hr); free(hc); free(hv); free(gl_p); free(gl_m); free(hp); free(H); free(HF);
    }

    /* ---- dynamics residual for the projection ---- */
    {
        int md = sk_nlp_dyn_m(nlp), nd = sk_nlp_dyn_nnz(nlp);
        int *dr = malloc(sizeof(int) * nd), *dc = malloc(sizeof(int) * nd);
        double *dv = malloc(sizeof(double) * nd), *c0 = malloc(sizeof(double) * md);
        double *cp = malloc(sizeof(double) * md), *cm = malloc(sizeof(double) * md);
        double *D = malloc(sizeof(double) * (size_t)md * n), *DF = malloc(sizeof(double) * (size_t)md * n);
        unsigned char *dp = calloc((size_t)md * n, 1);
        assert_int_equal(md, 6 * N + 11 + heading);
        sk_nlp_dyn_structure(nlp, dr, dc);
        for (t = 0; t < nd; t++) {
            assert_true(dr[t] >= 0 && dr[t] < md && dc[t] >= 0 && dc[t] < n);
            assert_int_equal(dp[(size_t)dr[t] * n + dc[t]], 0);
            dp[(size_t)dr[t] * n + dc[t]] = 1;
        }
        assert_int_equal(sk_nlp_eval_dynamics(nlp, w, c0, dv), 0);
        dense(md, n, nd, dr, dc, dv, D);
        for (j = 0; j < n; j++) {
            double hh = step_of(j), s = w[j];
            w[j] = s + hh; sk_nlp_eval_dynamics(nlp, w, cp, NULL);
            w[j] = s - hh; sk_nlp_eval_dynamics(nlp, w, cm, NULL);
            w[j] = s;
            for (i = 0; i < md; i++) DF[(size_t)i * n + j] = (cp[i] - cm[i]) / (2 * hh);
        }
        err = compare(D, DF, dp, md, n, &oop);
        if (!(err < 1e-5)) fail_msg("dynamics Jacobian rel err %g", err);
        assert_true(oop < 1e-9);
        /* defect rows agree with the g rows; boundary rows are what they say */
        assert_true(fabs(c0[0] - (w[0] - fx.st.x_start[0])) < 1e-15);
        assert_true(fabs(c0[6 * N + 6] - (w[8 * N] - fx.st.goal_north_m)) < 1e-12);
        assert_true(fabs(c0[6 * N + 10] - w[8 * N + 5]) < 1e-15);
        free(dr); free(dc); free(dv); free(c0); free(cp); free(cm); free(D); free(DF); free(dp);
    }
    free(w); free(ir); free(jc); free(vals); free(J); free(F); free(pat); free(gp); free(gm);
    free(lam);
}

static void derivatives_telemetron_open_water(void **state)
{
    (void)state;
    check_all_derivatives(0, 6, 4, 0, 0, 0);
}

/* the u, v, r rows at the substep points: Jacobian and Hessian blocks by finite
   differences, with and without corridor rows, and with the stage cache */
static void derivatives_with_substep_state_rows(void **state)
{
    (void)state;
    state_rows = 1;
    check_all_derivatives(0, 5, 3, 3, 1, 1);
    check_all_derivatives(0, 6, 4, 0, 0, -1);
    check_all_derivatives(1, 4, 4, 4, 0, 0);
    state_rows = 0;
}

/* Layout with the state rows: per interval the corridor rows, then u, v, r after each
   substep 1..S-1 with the vessel's bounds, then the defects; the values are the
   states of an independent RK4 simulation of the guess (sk_vessel_rk4), and the stage
   descriptor's dynamics rows still point at the defects. */
static void substep_state_rows_layout(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    double *g;
    int N = 4, S = 3, k, r, p, ncor = 0;
    (void)state;
    state_rows = 1;
    make_fixture(&fx, 0, N, S, 3, 0);
    state_rows = 0;
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(sk_nlp_state_rows(nlp), 3 * (S - 1));
    for (p = 1; p < N * S; p++) ncor += fx.hs_start[p + 1] - fx.hs_start[p];
    assert_int_equal(pr.m, ncor + 6 * N + 3 * (S - 1) * N);
    g = malloc(sizeof(double) * pr.m);
    assert_int_equal(pr.g(pr.ctx, pr.w0, g), 0);
    r = 0;
    for (k = 0; k < N; k++) {
        int j, i;
        double X[6];
        for (i = 0; i < 6; i++) X[i] = fx.xg[6 * k + i];
        for (j = (k == 0 ? 1 : 0); j < S; j++) r += fx.hs_start[k * S + j + 1] - fx.hs_start[k * S + j];
        for (j = 1; j < S; j++) {
            double h = fx.st.t_max_s / N / S;
            sk_vessel_rk4(&fx.vp, X, fx.ug + 2 * k, h, 1, X);
            for (i = 0; i < 3; i++, r++) assert_true(fabs(g[r] - X[3 + i]) < 1e-9);
            assert_true(pr.g_l[r - 3] == fx.vp.u_min_mps + SK_NLP_U_BACKOFF_MPS);
            assert_true(pr.g_u[r - 3] == fx.vp.u_max_mps);
            assert_true(pr.g_l[r - 2] == -fx.vp.v_max_mps && pr.g_u[r - 2] == fx.vp.v_max_mps);
            assert_true(pr.g_l[r - 1] == -fx.vp.r_max_radps && pr.g_u[r - 1] == fx.vp.r_max_radps);
        }
        assert_int_equal(pr.stages->dyn_row[k], r);
        if (k > 0) assert_true(pr.w_l[SK_NLP_XI(k) + 3] == fx.vp.u_min_mps + SK_NLP_U_BACKOFF_MPS);
        for (j = 0; j < 6; j++, r++) assert_true(pr.g_l[r] == 0 && pr.g_u[r] == 0);
    }
    assert_int_equal(r, pr.m);
    /* a guess that reverses between the nodes shows as a bound violation in the report */
    {
        sk_nlp_report rep;
        double *w = malloc(sizeof(double) * pr.n);
        memcpy(w, pr.w0, sizeof(double) * pr.n);
        w[SK_NLP_XI(1) + 3] = 0.05;                 /* u_1 small, full astern force */
        w[SK_NLP_UI(1)] = fx.vp.X_min_N;
        assert_int_equal(pr.g(pr.ctx, w, g), 0);
        r = pr.stages->dyn_row[1] - 3 * (S - 1);
        assert_true(g[r] < fx.vp.u_min_mps);        /* u after substep 1 is below 0 */
        assert_int_equal(sk_nlp_evaluate(nlp, w, &rep), 0);
        assert_true(rep.max_bound_violation >= fx.vp.u_min_mps - g[r] - 1e-12);
        free(w);
    }
    free(g);
}

static void derivatives_telemetron_corridor_at_substeps(void **state)
{
    (void)state;
    check_all_derivatives(0, 5, 3, 3, 1, 1);
}

static void derivatives_ferry_corridor(void **state)
{
    (void)state;
    check_all_derivatives(1, 5, 2, 2, 0, 0);
    check_all_derivatives(1, 5, 2, 2, 0, -1);   /* without the Hessian stage cache */
}

static void derivatives_single_substep(void **state)
{
    (void)state;
    check_all_derivatives(1, 4, 1, 2, 1, -1);
}

/* the Hessian stage cache changes nothing: same values with and without it, whether
   or not the Jacobian was evaluated at the same point before */
static void stage_cache_gives_identical_hessians(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp[2];
    skerry_nlp_problem pr[2];
    static unsigned char pool2[1 << 20];
    double *w, *lam, *hv[2], *jv;
    int c, i, t;
    (void)state;
    make_fixture(&fx, 1, 6, 3, 2, 0);
    for (c = 0; c < 2; c++) {
        fx.st.stage_cache = c ? 1 : -1;
        if (c) sk_arena_init(&ar, pool2, sizeof pool2); else sk_arena_init(&ar, pool, sizeof pool);
        assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp[c], &pr[c]), SKERRY_OK);
        assert_int_equal(sk_nlp_has_stage_cache(nlp[c]), c);
    }
    w = malloc(sizeof(double) * pr[0].n);
    lam = malloc(sizeof(double) * pr[0].m);
    jv = malloc(sizeof(double) * pr[0].nnz_jac);
    hv[0] = malloc(sizeof(double) * pr[0].nnz_hess);
    hv[1] = malloc(sizeof(double) * pr[0].nnz_hess);
    memcpy(w, pr[0].w0, sizeof(double) * pr[0].n);
    for (i = 0; i < pr[0].m; i++) lam[i] = 0.1 * (i % 7) - 0.3;
    for (t = 0; t < 3; t++) {
        /* t = 0: Hessian at a fresh point; t = 1: after the Jacobian there; t = 2:
           after the Jacobian at another point */
        if (t == 1) for (c = 0; c < 2; c++) pr[c].jac_values(pr[c].ctx, w, jv);
        if (t == 2) {
            w[8 * 2 + 6] += 50.0;
            for (c = 0; c < 2; c++) pr[c].jac_values(pr[c].ctx, w, jv);
            w[8 * 2 + 6] -= 50.0;
        }
        for (c = 0; c < 2; c++) assert_int_equal(pr[c].hess_values(pr[c].ctx, w, 0.8, lam, hv[c]), 0);
        assert_memory_equal(hv[0], hv[1], sizeof(double) * pr[0].nnz_hess);
        w[3 * 8 + 4] += 0.01;
    }
    free(w); free(lam); free(jv); free(hv[0]); free(hv[1]);
}

/* layout: sizes, bounds, row order, corridor rows at the substep points */
static void layout_bounds_and_rows(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    double *g;
    int N = 4, S = 3, k, r, expect_m = 0, p;
    (void)state;
    make_fixture(&fx, 0, N, S, 3, 0);
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(sk_nlp_substeps(nlp), S);
    for (p = 1; p < N * S; p++) expect_m += fx.hs_start[p + 1] - fx.hs_start[p];
    expect_m += 6 * N;
    assert_int_equal(pr.m, expect_m);
    assert_int_equal(pr.nnz_hess, 21 * N);
    /* x0 fixed to the start, x_N to goal at rest, psi_N free */
    for (k = 0; k < 6; k++) assert_true(pr.w_l[k] == fx.st.x_start[k] && pr.w_u[k] == fx.st.x_start[k]);
    assert_true(pr.w_l[8 * N] == fx.st.goal_north_m && pr.w_u[8 * N + 1] == fx.st.goal_east_m);
    assert_true(pr.w_l[8 * N + 2] <= -1e19 && pr.w_u[8 * N + 2] >= 1e19);
    for (k = 3; k < 6; k++) assert_true(pr.w_l[8 * N + k] == 0 && pr.w_u[8 * N + k] == 0);
    assert_true(pr.w_l[8 + 3] == 0.0 && pr.w_u[8 + 3] == 10.0);
    assert_true(pr.w_u[8 + 4] == 5.0 && fabs(pr.w_u[8 + 5] - 15 * 3.14159265358979 / 180) < 1e-12);
    assert_true(pr.w_l[6] == -6550 && pr.w_u[6] == 13100 && pr.w_u[7] == 2580);
    /* at the warm start the corridor rows hold the guess points: g = a.p_guess, and the
       substep positions are the RK4 ones, so b - g equals the margin put in */
    g = malloc(sizeof(double) * pr.m);
    assert_int_equal(pr.g(pr.ctx, pr.w0, g), 0);
    r = 0;
    for (k = 0; k < N; k++) {
        int j, hh;
        for (j = (k == 0 ? 1 : 0); j < S; j++)
            for (hh = fx.hs_start[k * S + j]; hh < fx.hs_start[k * S + j + 1]; hh++, r++) {
                double ref = fx.a[2 * hh] * fx.pts[k * S + j].x + fx.a[2 * hh + 1] * fx.pts[k * S + j].y;
                assert_true(fabs(g[r] - ref) < 1e-9);
                assert_true(pr.g_u[r] == fx.b[hh] && pr.g_l[r] <= -1e19);
            }
        for (j = 0; j < 6; j++, r++) assert_true(pr.g_l[r] == 0 && pr.g_u[r] == 0);
    }
    assert_int_equal(r, pr.m);
    free(g);
}

/* Axis-normal halfspaces of the nodes (trust-box sides) are bounds of the node's
   north/east variables, not rows; those of substep points stay rows; derivatives
   hold with the mixed layout. */
static void node_axis_halfspaces_are_bounds(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    double *g;
    int N = 4, S = 3, k, r, expect_m = 6 * N, p, nb = 0;
    (void)state;
    make_fixture(&fx, 0, N, S, 4, 0);
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    for (p = 1; p < N * S; p++) {
        int hh;
        for (hh = fx.hs_start[p]; hh < fx.hs_start[p + 1]; hh++) {
            int axis = fx.a[2 * hh] == 0.0 || fx.a[2 * hh + 1] == 0.0;
            if (p % S == 0 && axis) nb++; else expect_m++;
        }
    }
    assert_int_equal(nb, 4 * (N - 1));
    assert_int_equal(pr.m, expect_m);
    /* node k's box: north in [p.x - 40 - pt, p.x + 40 + pt], east likewise */
    for (k = 1; k < N; k++) {
        int pt = k * S;
        double d = 40.0 + pt;
        assert_true(fabs(pr.w_u[8 * k] - (fx.pts[pt].x + d)) < 1e-9);
        assert_true(fabs(pr.w_l[8 * k] - (fx.pts[pt].x - d)) < 1e-9);
        assert_true(fabs(pr.w_u[8 * k + 1] - (fx.pts[pt].y + d)) < 1e-9);
        assert_true(fabs(pr.w_l[8 * k + 1] - (fx.pts[pt].y - d)) < 1e-9);
    }
    /* the rows, in order: every halfspace but the nodes' axis ones */
    g = malloc(sizeof(double) * pr.m);
    assert_int_equal(pr.g(pr.ctx, pr.w0, g), 0);
    r = 0;
    for (k = 0; k < N; k++) {
        int j, hh;
        for (j = (k == 0 ? 1 : 0); j < S; j++)
            for (hh = fx.hs_start[k * S + j]; hh < fx.hs_start[k * S + j + 1]; hh++) {
                double ref;
                if (j == 0 && (fx.a[2 * hh] == 0.0 || fx.a[2 * hh + 1] == 0.0)) continue;
                ref = fx.a[2 * hh] * fx.pts[k * S + j].x + fx.a[2 * hh + 1] * fx.pts[k * S + j].y;
                assert_true(fabs(g[r] - ref) < 1e-9);
                assert_true(pr.g_u[r] == fx.b[hh] && pr.g_l[r] <= -1e19);
                r++;
            }
        for (j = 0; j < 6; j++, r++) assert_true(pr.g_l[r] == 0 && pr.g_u[r] == 0);
    }
    assert_int_equal(r, pr.m);
    free(g);
    check_all_derivatives(0, N, S, 4, 0, -1);
    /* an empty box at a node (north <= 0 and north >= 200) stays two rows */
    for (p = 0; p <= N * S; p++) fx.hs_start[p] = 0;
    fx.a[0] = 1; fx.a[1] = 0; fx.b[0] = 0;
    fx.a[2] = -1; fx.a[3] = 0; fx.b[1] = -200;
    for (p = S + 1; p <= N * S + 1; p++) fx.hs_start[p] = 2;   /* both at node 1 */
    fx.cor.nhs = 2;
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(pr.m, 6 * N + 2);
    assert_true(pr.w_l[8] <= -1e19 && pr.w_u[8] >= 1e19);
    assert_true(pr.g_u[6] == 0.0 && pr.g_u[7] == -200.0);   /* after interval 0 defects */
}

/* A steady straight run: zero defects, energy = X u t_max (exact |.|), and the cost
   equals K_e (sqrt((Xu)^2+e^2) + e) t_max (closed form for r = 0). */
static void report_matches_closed_form(void **state)
{
    skerry_vessel_params vp;
    sk_nlp_setup st;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    sk_nlp_report rep;
    double xg[6 * 11], ug[2 * 10], v, XN[2];
    int N = 10, k;
    (void)state;
    skerry_vessel_telemetron(&vp);
    sk_nlp_setup_default(&st);
    st.vessel = &vp;
    st.N = N; st.t_max_s = 100.0;
    st.x_start[3] = 5.0;
    st.goal_north_m = 500.0;
    assert_int_equal(sk_vessel_steady_inputs(&vp, 5.0, 0.0, &v, XN), 0);
    for (k = 0; k <= N; k++) {
        xg[6 * k] = 50.0 * k; xg[6 * k + 1] = 0; xg[6 * k + 2] = 0;
        xg[6 * k + 3] = 5.0; xg[6 * k + 4] = 0; xg[6 * k + 5] = 0;
        if (k < N) { ug[2 * k] = XN[0]; ug[2 * k + 1] = 0; }
    }
    st.x_guess = xg; st.u_guess = ug;
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(sk_nlp_substeps(nlp), 7);   /* 10 s / 1.5 s -> 7 */
    /* evaluate at the guess itself, not w0 (w0 pins x_N at rest) */
    {
        double w[8 * 10 + 6];
        memcpy(w, pr.w0, sizeof w);
        for (k = 0; k < 6; k++) w[8 * N + k] = xg[6 * N + k];
        assert_int_equal(sk_nlp_evaluate(nlp, w, &rep), 0);
    }
    assert_true(rep.max_defect < 1e-9);
    assert_true(fabs(rep.energy_J - XN[0] * 5.0 * 100.0) < 1e-6 * XN[0] * 500);
    assert_true(fabs(rep.cost - (sqrt(pow(XN[0] * 5, 2) + 100) + 10) * 100.0) < 1e-6 * rep.cost);
    assert_true(fabs(rep.objective - 1e-5 * rep.cost) < 1e-12 * rep.cost);
    assert_true(rep.goal_error_m < 1e-9);
    assert_true(fabs(rep.final_speed_mps - 5.0) < 1e-12);
    assert_true(rep.max_corridor_violation_m == 0.0);
}

static double fake_clock(void *ctx)
{
    double *t = ctx;
    *t += 0.25;
    return *t;
}

static void callback_timer_uses_injected_clock(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    double t = 0.0, f;
    (void)state;
    make_fixture(&fx, 0, 4, 2, 0, 0);
    fx.st.now_s = fake_clock;
    fx.st.clock_ctx = &t;
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(pr.f(pr.ctx, pr.w0, &f), 0);
    assert_int_equal(pr.f(pr.ctx, pr.w0, &f), 0);
    assert_true(fabs(sk_nlp_callback_s(nlp) - 0.5) < 1e-12);  /* 2 calls x 0.25 s */
    assert_int_equal(sk_nlp_callback_calls(nlp), 2);
    sk_nlp_reset_timer(nlp);
    assert_true(sk_nlp_callback_s(nlp) == 0.0);
}

static void bad_setups_are_rejected(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    (void)state;
    make_fixture(&fx, 0, 4, 2, 2, 0);
    sk_arena_init(&ar, pool, sizeof pool);
    fx.st.N = 0;
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_E_ARG);
    fx.st.N = 4; fx.st.t_max_s = -1;
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_E_ARG);
    fx.st.t_max_s = 20; fx.st.x_start[2] = NAN;
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_E_ARG);
    fx.st.x_start[2] = 0; fx.st.substeps = 3;   /* corridor was made for S = 2 */
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_E_ARG);
    fx.st.substeps = 2; fx.st.vessel = NULL;
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_E_ARG);
    fx.st.vessel = &fx.vp;
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
}

/* fail the k-th arena allocation for every k until the build succeeds */
static void oom_loop(void **state)
{
    static fixture fx;
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    long k;
    int done = 0;
    (void)state;
    make_fixture(&fx, 0, 4, 2, 2, 0);
    fx.st.x_guess = NULL; fx.st.u_guess = NULL;   /* straight guess path allocates too */
    for (k = 1; k < 100 && !done; k++) {
        skerry_status s;
        sk_arena_init(&ar, pool, sizeof pool);
        ar.fail_at = k;
        s = sk_nlp_build(&fx.st, &ar, &nlp, &pr);
        if (s == SKERRY_OK) done = 1;
        else { assert_int_equal(s, SKERRY_E_NOMEM); assert_null(nlp); }
    }
    assert_true(done);
    /* and a pool that is too small */
    sk_arena_init(&ar, pool, 2000);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_E_NOMEM);
}

static void straight_guess_is_consistent(void **state)
{
    skerry_vessel_params vp;
    sk_nlp_setup st;
    double xg[6 * 21], ug[40];
    int k;
    (void)state;
    skerry_vessel_telemetron(&vp);
    sk_nlp_setup_default(&st);
    st.vessel = &vp; st.N = 20; st.t_max_s = 200;
    st.x_start[2] = 2 * 3.14159265358979 + 0.1;   /* heading near 2 pi */
    st.goal_north_m = 600; st.goal_east_m = 800;
    sk_nlp_straight_guess(&st, xg, ug);
    assert_true(fabs(xg[6 * 10] - 300) < 1e-9 && fabs(xg[6 * 10 + 1] - 400) < 1e-9);
    assert_true(fabs(xg[6 * 10 + 3] - 5.0) < 1e-12);
    /* heading atan2(800, 600) shifted by 2 pi to stay continuous with the start */
    assert_true(fabs(xg[6 * 10 + 2] - (atan2(800, 600) + 2 * 3.14159265358979)) < 1e-9);
    for (k = 0; k < 6; k++) assert_true(xg[k] == st.x_start[k]);
    assert_true(xg[6 * 20 + 3] == 0 && xg[6 * 20 + 4] == 0);
    assert_true(ug[0] > 0);
}


/* Implied halfspaces (sk_corridor_build_reach) are neither rows nor bounds: with the
   substep points' box sides and every third other halfspace marked implied, the rows
   are the rest in order, node bounds stay those of the unmarked axis sides, and the
   Jacobian's structure matches the row count. */
static void implied_halfspaces_are_no_rows(void **state)
{
    static fixture fx;
    static unsigned char implied[1024];
    sk_arena ar;
    sk_nlp *nlp;
    skerry_nlp_problem pr;
    double *g;
    int *ir, *jc;
    int N = 4, S = 3, k, r, expect_m = 6 * N, p, hh;
    (void)state;
    make_fixture(&fx, 0, N, S, 4, 0);
    memset(implied, 0, sizeof implied);
    for (p = 1; p < N * S; p++)
        for (hh = fx.hs_start[p]; hh < fx.hs_start[p + 1]; hh++) {
            int axis = fx.a[2 * hh] == 0.0 || fx.a[2 * hh + 1] == 0.0;
            if (p % S == 0) {
                if (!axis) expect_m++;
                continue;
            }
            implied[hh] = (unsigned char)(axis || hh % 3 == 0);
            expect_m += !implied[hh];
        }
    fx.cor.implied = implied;
    sk_arena_init(&ar, pool, sizeof pool);
    assert_int_equal(sk_nlp_build(&fx.st, &ar, &nlp, &pr), SKERRY_OK);
    assert_int_equal(pr.m, expect_m);
    for (k = 1; k < N; k++) {
        double d = 40.0 + k * S;
        assert_true(fabs(pr.w_u[8 * k] - (fx.pts[k * S].x + d)) < 1e-9);
        assert_true(fabs(pr.w_l[8 * k + 1] - (fx.pts[k * S].y - d)) < 1e-9);
    }
    g = malloc(sizeof(double) * pr.m);
    ir = malloc(sizeof(int) * pr.nnz_jac);
    jc = malloc(sizeof(int) * pr.nnz_jac);
    assert_non_null(g); assert_non_null(ir); assert_non_null(jc);
    assert_int_equal(pr.g(pr.ctx, pr.w0, g), 0);
    r = 0;
    for (k = 0; k < N; k++) {
        int j;
        for (j = (k == 0 ? 1 : 0); j < S; j++)
            for (hh = fx.hs_start[k * S + j]; hh < fx.hs_start[k * S + j + 1]; hh++) {
                if (j == 0 && (fx.a[2 * hh] == 0.0 || fx.a[2 * hh + 1] == 0.0)) continue;
                if (implied[hh]) continue;
                assert_true(fabs(g[r] - (fx.a[2 * hh] * fx.pts[k * S + j].x
                                         + fx.a[2 * hh + 1] * fx.pts[k * S + j].y)) < 1e-9);
                assert_true(pr.g_u[r] == fx.b[hh]);
                r++;
            }
        r += 6;
    }
    assert_int_equal(r, pr.m);
    assert_int_equal(pr.jac_structure(pr.ctx, ir, jc), 0);
    for (k = 0; k < pr.nnz_jac; k++) assert_true(ir[k] >= 0 && ir[k] < pr.m);
    free(g); free(ir); free(jc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(derivatives_telemetron_open_water),
        cmocka_unit_test(derivatives_telemetron_corridor_at_substeps),
        cmocka_unit_test(derivatives_ferry_corridor),
        cmocka_unit_test(node_axis_halfspaces_are_bounds),
        cmocka_unit_test(implied_halfspaces_are_no_rows),
        cmocka_unit_test(derivatives_single_substep),
        cmocka_unit_test(derivatives_with_substep_state_rows),
        cmocka_unit_test(substep_state_rows_layout),
        cmocka_unit_test(stage_cache_gives_identical_hessians),
        cmocka_unit_test(layout_bounds_and_rows),
        cmocka_unit_test(report_matches_closed_form),
        cmocka_unit_test(callback_timer_uses_injected_clock),
        cmocka_unit_test(bad_setups_are_rejected),
        cmocka_unit_test(oom_loop),
        cmocka_unit_test(straight_guess_is_consistent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
