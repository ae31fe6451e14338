/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_nlp: cost of one NLP callback round (f, grad, g, Jacobian, Hessian) per
 * shooting interval for N = 100..300, and the callback share of an Ipopt solve of a
 * representative OCP (a 7 km S-curve route, corridor rows at every node and RK4
 * substep point, Telemetron, 5 s intervals).
 *
 * A round changes w (so no cache is reused across rounds), then calls f, g, grad_f,
 * jac_values, hess_values as Ipopt does at a new accepted iterate.
 *
 * usage: bench_nlp [quick | IPOPT_OPTIONS]: with an argument only the exact-Hessian
 * solve runs ("name value" option lines for experiments); without, L-BFGS runs too. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include <string.h>
#include "skerry_port.h"
#include "nlp.h"
#include "vessel.h"

/* Process CPU time: the build machine is shared, and CPU time is what the callbacks
   and Ipopt actually consume; wall time is printed next to it for the solve. */
static double cpu_now(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct bench_case {
    skerry_vessel_params vp;
    sk_nlp_setup st;
    sk_corridor cor;
    double *xg, *ug, *a, *b;
    int *hs;
    sk_vec2 *pts;
} bench_case;

/* S-curve: heading swings sinusoidally, constant 5 m/s; states from the kinematics,
   inputs from the steady-state inverse; a 60 m wide band around the guess points. */
static int make_case(bench_case *bc, int N, skerry_port *port)
{
    double dt = 5.0, U = 5.0, n = 0, e = 0;
    int k, S, p;
    memset(bc, 0, sizeof *bc);
    skerry_vessel_telemetron(&bc->vp);
    sk_nlp_setup_default(&bc->st);
    bc->st.vessel = &bc->vp;
    bc->st.N = N;
    bc->st.t_max_s = dt * N;
    S = sk_nlp_default_substeps(bc->st.t_max_s, N);
    bc->xg = malloc(sizeof(double) * 6 * (N + 1));
    bc->ug = malloc(sizeof(double) * 2 * N);
    bc->pts = malloc(sizeof(sk_vec2) * (N * S + 1));
    bc->hs = malloc(sizeof(int) * (N * S + 2));
    bc->a = malloc(sizeof(double) * 4 * (N * S + 1));
    bc->b = malloc(sizeof(double) * 2 * (N * S + 1));
    if (!bc->xg || !bc->ug || !bc->pts || !bc->hs || !bc->a || !bc->b) return -1;
    for (k = 0; k <= N; k++) {
        double s = (double)k / N, psi = 0.6 * sin(2 * 3.14159265358979 * 2 * s);
        double r = 0.6 * 2 * 3.14159265358979 * 2 * cos(2 * 3.14159265358979 * 2 * s) / (dt * N);
        double v, XN[2];
        double *x = bc->xg + 6 * k;
        x[0] = n; x[1] = e; x[2] = psi; x[3] = U; x[4] = 0; x[5] = r;
        if (sk_vessel_steady_inputs(&bc->vp, U, r, &v, XN) == 0) {
            x[4] = v;
            if (k < N) { bc->ug[2 * k] = XN[0]; bc->ug[2 * k + 1] = XN[1]; }
        }
        n += dt * U * cos(psi);
        e += dt * U * sin(psi);
    }
    memcpy(bc->st.x_start, bc->xg, sizeof bc->st.x_start);
    bc->st.x_start[3] = 0.0;   /* starts at rest */
    bc->st.goal_north_m = bc->xg[6 * N];
    bc->st.goal_east_m = bc->xg[6 * N + 1];
    bc->xg[6 * N + 3] = bc->xg[6 * N + 4] = bc->xg[6 * N + 5] = 0.0;
    sk_nlp_guess_points(&bc->vp, bc->xg, bc->ug, N, S, bc->st.t_max_s, bc->pts);
    for (p = 0; p <= N * S; p++) {
        /* two halfspaces across the local direction of travel */
        int q = p < N * S ? p + 1 : p - 1;
        double tn = bc->pts[q].x - bc->pts[p].x, te = bc->pts[q].y - bc->pts[p].y;
        double L = sqrt(tn * tn + te * te), nn, ne;
        if (!(L > 0)) { tn = 1; te = 0; L = 1; }
        nn = -te / L; ne = tn / L;
        bc->hs[p] = 2 * p;
        bc->a[4 * p] = nn; bc->a[4 * p + 1] = ne;
        bc->b[2 * p] = nn * bc->pts[p].x + ne * bc->pts[p].y + 30.0;
        bc->a[4 * p + 2] = -nn; bc->a[4 * p + 3] = -ne;
        bc->b[2 * p + 1] = -(nn * bc->pts[p].x + ne * bc->pts[p].y) + 30.0;
    }
    bc->hs[N * S + 1] = 2 * (N * S + 1);
    bc->cor.npts = N * S + 1;
    bc->cor.nhs = 2 * (N * S + 1);
    bc->cor.hs_start = bc->hs;
    bc->cor.a = bc->a;
    bc->cor.b = bc->b;
    bc->st.corridor = &bc->cor;
    bc->st.x_guess = bc->xg;
    bc->st.u_guess = bc->ug;
    (void)port;
    bc->st.now_s = cpu_now;
    bc->st.clock_ctx = NULL;
    return 0;
}

static void free_case(bench_case *bc)
{
    free(bc->xg); free(bc->ug); free(bc->pts); free(bc->hs); free(bc->a); free(bc->b);
}

int main(int argc, char **argv)
{
    static const int Ns[] = { 100, 150, 200, 250, 284, 300 };
    skerry_port port;
    size_t pool_sz = (size_t)64 << 20;
    unsigned char *pool = malloc(pool_sz);
    unsigned i;
    if (!pool) return 1;
    skerry_port_posix(&port, SKERRY_LOG_WARN);
    printf("bench_nlp: one callback round (f, g, grad_f, jac, hess) per shooting interval,\n"
           "S-curve OCP, Telemetron, 5 s intervals, RK4 substeps <= 1.5 s (S = 4),\n"
           "2 corridor halfspaces at every node and substep point\n");
    printf("%6s %8s %8s %9s | %9s %9s %9s %9s %9s | %9s %11s\n", "N", "n", "m", "nnz_jac",
           "f+g us", "grad us", "jac us", "hess us", "round us", "us/intvl", "hess us/iv");
    for (i = 0; i < sizeof Ns / sizeof Ns[0]; i++) {
        bench_case bc;
        sk_arena ar;
        sk_nlp *nlp;
        skerry_nlp_problem pr;
        double *w, *gv, *gr, *jv, *hv, *lam, f, t[6] = { 0 }, t0;
        int rounds = 20, r, j, N = Ns[i];
        if (make_case(&bc, N, &port) != 0) return 1;
        sk_arena_init(&ar, pool, pool_sz);
        if (sk_nlp_build(&bc.st, &ar, &nlp, &pr) != SKERRY_OK) { printf("build failed\n"); return 1; }
        w = malloc(sizeof(double) * pr.n);
        gv = malloc(sizeof(double) * pr.m);
        gr = malloc(sizeof(double) * pr.n);
        jv = malloc(sizeof(double) * pr.nnz_jac);
        hv = malloc(sizeof(double) * pr.nnz_hess);
        lam = malloc(sizeof(double) * pr.m);
        if (!w || !gv || !gr || !jv || !hv || !lam) return 1;
        memcpy(w, pr.w0, sizeof(double) * pr.n);
        for (j = 0; j < pr.m; j++) lam[j] = 0.01 * ((j * 37) % 17 - 8);
        for (r = 0; r < rounds; r++) {
            for (j = 0; j < N; j++) w[SK_NLP_UI(j)] += 1e-6;   /* a new iterate in every
                                                                interval: no cache reuse */
            t0 = cpu_now(NULL);
            pr.f(pr.ctx, w, &f);
            pr.g(pr.ctx, w, gv);
            t[0] += cpu_now(NULL) - t0; t0 = cpu_now(NULL);
            pr.grad_f(pr.ctx, w, gr);
            t[1] += cpu_now(NULL) - t0; t0 = cpu_now(NULL);
            pr.jac_values(pr.ctx, w, jv);
            t[2] += cpu_now(NULL) - t0; t0 = cpu_now(NULL);
            pr.hess_values(pr.ctx, w, 1.0, lam, hv);
            t[3] += cpu_now(NULL) - t0;
        }
        for (j = 0; j < 4; j++) t[j] *= 1e6 / rounds;
        t[4] = t[0] + t[1] + t[2] + t[3];
        printf("%6d %8d %8d %9d | %9.0f %9.0f %9.0f %9.0f %9.0f | %9.2f %11.2f\n", N, pr.n,
               pr.m, pr.nnz_jac, t[0], t[1], t[2], t[3], t[4], t[4] / N, t[3] / N);
        free(w); free(gv); free(gr); free(jv); free(hv); free(lam);
        free_case(&bc);
    }
    /* an Ipopt solve of the N = 284 case: callback share */
    {
        const int N = 284;
        bench_case bc;
        sk_arena ar;
        sk_nlp *nlp;
        skerry_nlp_problem pr;
        skerry_nlp_options o;
        skerry_nlp_result res;
        sk_nlp_report rep;
        const struct skerry_nlp_backend *be = skerry_nlp_backend_ipopt();
        int lb;
        double c0, c1, cb, tot;
        const char *extra = argc > 1 && strcmp(argv[1], "quick") != 0 ? argv[1] : NULL;
        for (lb = 0; lb < (argc > 1 ? 1 : 2); lb++) {
            if (make_case(&bc, N, &port) != 0) return 1;
            sk_arena_init(&ar, pool, pool_sz);
            if (sk_nlp_build(&bc.st, &ar, &nlp, &pr) != SKERRY_OK) return 1;
            memset(&o, 0, sizeof o);
            o.max_iter = 300;
            o.tol = 1e-6;
            o.lbfgs = lb;
            o.extra_options = extra;
            sk_nlp_reset_timer(nlp);
            c0 = cpu_now(NULL);
            be->solve(be->ctx, &pr, &o, &res);
            c1 = cpu_now(NULL);
            sk_nlp_evaluate(nlp, pr.w0, &rep);
            cb = 1e3 * sk_nlp_callback_s(nlp);
            tot = 1e3 * (c1 - c0);
            printf("Ipopt solve, N = %d, %s: %s, %d iterations; CPU %.1f ms (wall %.1f ms), "
                   "callbacks %.1f ms CPU = %.1f %% (%ld calls), Ipopt-internal %.1f ms CPU "
                   "(%.1f ms/iteration); max defect %.1e, energy %.4g J\n",
                   N, lb ? "L-BFGS" : "exact Hessian", res.text, res.iterations, tot,
                   res.solver_ms, cb, tot > 0 ? 100.0 * cb / tot : 0.0,
                   sk_nlp_callback_calls(nlp), tot - cb,
                   res.iterations > 0 ? (tot - cb) / res.iterations : 0.0,
                   rep.max_defect, rep.energy_J);
            free_case(&bc);
        }
    }
    free(pool);
    return 0;
}
