/* SPDX-License-Identifier: BSD-3-Clause */
/* The native NLP back end (skerry_nlp_backend_native): a primal-dual interior-point
 * method in the style of Ipopt (Wachter & Biegler 2006: slacks for inequality rows,
 * log barrier on bounds and slacks, monotone Fiacco-McCormick barrier update, filter
 * line search with second-order corrections, inertia correction by regularisation)
 * whose Newton step is computed stage by stage:
 *
 * - the bound and slack multipliers are eliminated and the inequality rows condensed
 *   into the stage blocks (H_k += J_i^T Sigma_i J_i for every row i of stage k), which
 *   leaves an equality-constrained QP whose only constraints are the dynamics rows
 *   dx_{k+1} = A_k dx_k + B_k du_k + e_k;
 * - that QP is solved by a Riccati recursion (backward: P_k, K_k from a Cholesky
 *   factor of Q_uu; forward: the states, inputs and dynamics multipliers);
 * - fixed variables: those of x_0 are held at zero step in the forward pass; fixed
 *   states of later stages (x_N at the goal) are imposed through their multipliers nu:
 *   the step is affine in nu, so r extra back-solves after each factorisation give an
 *   r x r matrix M, and each KKT solve is two Riccati back-solves and one r x r solve;
 * - inertia: the regularisation delta_w is raised (Ipopt's rules) until every Q_uu and
 *   the free block of P_0 are positive definite, which makes the reduced Hessian
 *   positive definite on the null space of the dynamics.
 *
 * Barrier update: monotone (Fiacco-McCormick), mu_0 = 0.1 (the planner passes 1e-3
 * for a solve from its warm start, as it does to Ipopt), each decrease to
 * max(tol / 10, min(kappa_mu mu, mu^theta_mu)) with kappa_mu = 0.2 as Ipopt, but
 * theta_mu = 3 instead of Ipopt's 1.5: from mu = 1e-3 the barrier goes straight to
 * its last value (1e-7 at the planner's tol 1e-6) instead of through 3.2e-5 and
 * 1.8e-7. Chosen by measurement (bench_native sweep, the native back end alone on all
 * 61 scenarios, main at 5937076): 1182 -> 1138 iterations (-3.7 %), 61/61 converged
 * and verified either way, objectives within 4.8e-9 relative of the theta_mu = 1.5
 * ones (an earlier sweep: 1.5 / 2 / 3 took 1194 / 1172 / 1144 iterations). With 1.5
 * the native iterates were Ipopt's own (headline to 9 digits); with 3 they leave
 * Ipopt's path after the first decrease and still end at the same optimum. mu_0 = 0.01
 * instead of 0.1 saved 5 % of the iterations from Ipopt's defaults but moved the ferry
 * unit OCP's objective more than 1e-6 from Ipopt's; an adaptive (Mehrotra) rule was not
 * tried: with the warm start's mu_0 = 1e-3 only two or three barrier values are left
 * to save. The warm-start options of a replan (mu_init, bound_push, bound_frac,
 * slack_bound_push, slack_bound_frac in opt->extra_options) are honoured.
 *
 * Feasibility restoration: when the filter line search finds no acceptable step, a
 * phase of damped Gauss-Newton steps on 1/2 |c|^2 + barrier with the dynamics rows
 * soft (the same Riccati recursion, the defects penalised instead of zero) brings the
 * iterate back to a point the filter accepts, or ends at a stationary point of the
 * infeasibility (SK_NATIVE_INFEASIBLE); see restore() in nlp_native.c.
 *
 * Not done: nlp scaling (the built-in NLP needs none: Ipopt's
 * gradient-based scaling leaves it unscaled), Ipopt's bound_relax_factor.
 *
 * Nothing here allocates outside the work buffer of the options, keeps state between
 * calls or reads a clock except through opt->now_s.
 */
#ifndef SK_NLP_NATIVE_H
#define SK_NLP_NATIVE_H
#include "skerry_stage.h"

/* limits of the stage sizes (the built-in NLP has nx = 6, nu = 2) */
#define SK_NATIVE_NX_MAX 8
#define SK_NATIVE_NU_MAX 4

/* raw_status codes of the native back end (mapped to skerry_status in one place) */
enum {
    SK_NATIVE_CONVERGED = SKERRY_NLP_RAW_NONE,
    SK_NATIVE_ITER_CAP = -1,
    SK_NATIVE_RESTORATION_FAILED = -2,
    SK_NATIVE_STEP_FAILED = -3,
    SK_NATIVE_BUDGET = SKERRY_NLP_RAW_STOPPED,
    SK_NATIVE_USER_STOP = 6,
    SK_NATIVE_INFEASIBLE = 2,
    SK_NATIVE_BAD_PROBLEM = -11,
    SK_NATIVE_NAN = -13,
    SK_NATIVE_NOMEM = -102
};

/* Work bytes for the largest stage-wise NLP of N intervals with nx states, nu inputs,
   at most rows_per_interval rows and jac_per_interval Jacobian entries per interval
   (and a full lower triangle of each stage's Hessian): the same layout as a solve.
   0 if the sizes overflow. */
size_t sk_native_work_bound(int N, int nx, int nu, int rows_per_interval,
                            int jac_per_interval);

/* The solve itself (what the back end's solve calls). */
skerry_status sk_native_solve(skerry_nlp_problem *prob, const skerry_nlp_options *opt,
                              skerry_nlp_result *res);

/* For the tests: the first Newton step at prob->w0 (after the initial point and
 * multiplier set-up of a solve) with regularisation delta_w, and the pieces of the
 * condensed system it solved, so that a test can assemble the same KKT system densely:
 *   (W + diag(sig_w) + J_I^T diag(sig_r) J_I + delta_w I) dw + J_E^T dy_E = -h
 *   J_E dw = -c_E
 * over the non-fixed variables (fixed ones have dw = 0), W the Hessian of the
 * Lagrangian at (w, y), J_E the dynamics rows, J_I the other rows, h = r_w +
 * J_I^T (sig_r c_I + r_s). All arrays are written by the call (n or m entries; the
 * caller owns them). w and y get the point and multipliers the system was built at.
 * Returns 0, or -1 (set-up failed or the factorisation needs more regularisation). */
int sk_native_probe_step(skerry_nlp_problem *prob, const skerry_nlp_options *opt,
                         double delta_w, double *w, double *y, double *sig_w,
                         double *sig_r, double *h, double *c, double *dw, double *dy);

#endif
