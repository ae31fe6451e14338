/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 3 transcription: the direct multiple-shooting NLP (solver-independent).
 *
 * Variables, stage by stage (block-banded KKT):
 *   w = [x_0, u_0, x_1, u_1, ..., x_{N-1}, u_{N-1}, x_N],   n = 8 N + 6,
 *   x_k = [north_m, east_m, psi_rad, u_mps, v_mps, r_radps] at w[8k .. 8k+5],
 *   u_k = [X_N, N_Nm] at w[8k+6 .. 8k+7] (piecewise constant on interval k).
 * Interval k lasts dt = t_max/N and is integrated by RK4 with S equal substeps of
 * h = dt/S (S chosen so that h <= 1.5 s unless given). Phi(x_k, u_k) is that map.
 *
 * Boundary conditions are VARIABLE BOUNDS (Ipopt treats fixed variables as
 * parameters): x_0 = start (all six states, as given); position(x_N) = goal;
 * nu(x_N) = (goal_u_mps, 0, 0); psi_N = goal heading if given (on the 2 pi branch
 * nearest the guess's final heading: a heading is an angle), else free. State bounds at nodes 1..N-1: u in [u_min, u_max], |v| <= v_max,
 * |r| <= r_max; north, east, psi free (but see the corridor bounds below). Input
 * bounds from the vessel.
 *
 * Constraints g(w), stage by stage; for k = 0 .. N-1:
 *   [corridor rows of point k*S      (node k; skipped for k = 0: x_0 is fixed)]
 *   [corridor rows of points k*S + j, j = 1..S-1 (positions at the RK4 substep
 *    boundaries inside interval k: nonlinear in x_k, u_k)]
 *   [only with substep_state_rows: for j = 1..S-1, 3 rows (u, v, r) after j substeps,
 *    u_min <= u <= u_max, |v| <= v_max, |r| <= r_max (two-sided rows, nonlinear in
 *    x_k, u_k; the node bounds alone let u dip below 0 between nodes in a hard turn;
 *    u's lower bound there and at nodes 1..N-1 is u_min + SK_NLP_U_BACKOFF_MPS)]
 *   [6 defects x_{k+1} - Phi(x_k, u_k) = 0]
 * Corridor point N*S (node N) is not constrained: its position is fixed to the goal.
 * A corridor row is a . p <= b (g_l = -1e20, g_u = b). A halfspace of a node whose
 * normal is an axis (a = +-e_north or +-e_east: the trust-box sides of corridor.c) is
 * no row but a bound of that node's north or east variable (same set, cheaper for the
 * solver), unless those halfspaces of the node leave an empty box (then they stay rows:
 * a contradictory corridor is an infeasible NLP, not inverted bounds); node positions
 * are otherwise free.
 *
 * Corridor point numbering (sk_corridor.npts must be N*S + 1): point k*S + j is the
 * position after j substeps of interval k (j = 0: node k); point N*S is node N.
 * sk_nlp_guess_points() gives the warm-start positions of exactly these points.
 *
 * Objective: obj_scale * integral over [0, t_max] of
 *   K_e (|X u|_p + |N r|_p) + K_t (1 - exp(-r^2 / (2 sigma_r^2))),
 * |a|_p = sqrt(a^2 + eps_p^2), integrated by the same RK4 (the cost is an extra
 * state appended to the ODE), so every derivative is exact for the discretised cost.
 * The energy integral of |X u| + |N r| with the exact |.| is reported separately
 * (sk_nlp_report) on the same quadrature.
 *
 * Derivatives: Jacobian by forward RK4 sensitivities through the substeps; Hessian of
 * the Lagrangian by forward tangents + a backward adjoint through the substeps,
 * summing adjoint-weighted second derivatives of f at every RK4 stage. Hessian
 * structure: per interval the lower triangle of the 6x6 block of (psi, u, v, r, X, N)
 * of stage k (north/east enter linearly): 21 entries per interval.
 *
 * Memory: everything from the arena given to sk_nlp_build(); nothing allocated later.
 * Time: an optional clock (now_s, clock_ctx) accumulates the time spent inside the
 * NLP callbacks (sk_nlp_callback_s); nlp.c itself calls nothing of the OS.
 */
#ifndef SK_NLP_H
#define SK_NLP_H
#include "skerry_stage.h"
#include "arena.h"
#include "corridor.h"

#define SK_NLP_NX 6
#define SK_NLP_NU 2
#define SK_NLP_INF 1e20
#define SK_NLP_MAX_SUBSTEPS 16
#define SK_NLP_MAX_SUBSTEP_S 1.5
/* With substep_state_rows, u >= u_min + this at the interior nodes and the substep
   points: the rows hold at points h apart, and between two of them a vessel that sits
   at u_min while it turns on the spot dips by about |u''| h^2 / 8 (0.0047 m/s measured
   on the headline from 315 deg at 4 m/s, h = 1.25 s), more than the verification's
   1e-3 m/s tolerance. */
#define SK_NLP_U_BACKOFF_MPS 0.02

/* Index of x_k (k = 0..N) and u_k (k = 0..N-1) in w. */
#define SK_NLP_XI(k) (8 * (k))
#define SK_NLP_UI(k) (8 * (k) + 6)

typedef struct sk_nlp_weights {
    double K_e;           /* energy weight (1) */
    double K_t_W;         /* turn-rate weight, W (5000) */
    double sigma_r_rad;   /* turn-rate scale, rad/s (1.5 deg/s) */
    double eps_power_W;   /* smoothing of |X u| and |N r| in the objective (10 W) */
    double obj_scale;     /* the NLP objective is obj_scale * J (1e-5: J in 1e5 J) */
} sk_nlp_weights;
void sk_nlp_weights_default(sk_nlp_weights *w);

typedef struct sk_nlp_setup {
    const skerry_vessel_params *vessel;   /* must outlive the sk_nlp */
    double x_start[6];                    /* start state (fixed) */
    double goal_north_m, goal_east_m;
    int goal_heading_set; double goal_psi_rad;
    double t_max_s;                       /* fixed final time, > 0 */
    int N;                                /* shooting intervals, >= 1 */
    int substeps;                         /* RK4 substeps per interval; <= 0: smallest
                                             S with dt/S <= 1.5 s (capped at 16) */
    const sk_corridor *corridor;          /* NULL: open water; else npts == N*S + 1;
                                             must outlive the sk_nlp */
    const double *x_guess;                /* (N+1)*6 warm-start states, or NULL */
    const double *u_guess;                /* N*2 warm-start inputs, or NULL */
    sk_nlp_weights weights;
    double (*now_s)(void *ctx);           /* callback timing clock, or NULL */
    void *clock_ctx;
    int stage_cache;                      /* Hessian stage cache, sk_nlp_stage_cache_bytes()
                                             (about 7.8 KB per interval at S = 4): the
                                             Hessian then reuses the RK4 stages of the
                                             Jacobian's pass at the same w (about 40 %
                                             cheaper). 0 (default): allocated if the pool
                                             keeps at least as much free after it;
                                             1: required; -1: never. Results are identical. */
    double goal_u_mps;                    /* arrival surge speed u(x_N) (default 0: at
                                             rest; v and r end at 0); within the vessel's
                                             u bounds */
    int substep_state_rows;               /* 1: the state bounds of u, v, r also at the
                                             RK4 substep points inside each interval (3
                                             rows per point, see the layout above), so
                                             that no state leaves its bounds between the
                                             nodes; 0 (default): at the nodes only */
} sk_nlp_setup;

/* Defaults: Telemetron-free fields zeroed, weights default, substeps 0. */
void sk_nlp_setup_default(sk_nlp_setup *s);

/* Smallest S with dt/S <= 1.5 s (at least 1, at most SK_NLP_MAX_SUBSTEPS). */
int sk_nlp_default_substeps(double t_max_s, int N);

typedef struct sk_nlp sk_nlp;   /* opaque, lives in the arena */

/* Builds the NLP in the arena and fills prob (ctx = the sk_nlp; w_l, w_u, g_l, g_u,
   w0 point into the arena). The initial guess w0 is the warm start when x_guess and
   u_guess are given, else the naive straight-line guess (sk_nlp_straight_guess).
   Returns SKERRY_E_ARG (bad setup: N < 1, t_max <= 0, non-finite numbers, corridor
   npts mismatch), SKERRY_E_NOMEM, or SKERRY_OK. prob->on_iteration is left NULL. */
skerry_status sk_nlp_build(const sk_nlp_setup *setup, sk_arena *a, sk_nlp **out,
                           skerry_nlp_problem *prob);

/* Sizes: substeps S actually used, rows of g, and the number of corridor rows. */
int sk_nlp_substeps(const sk_nlp *nlp);
int sk_nlp_has_stage_cache(const sk_nlp *nlp);
size_t sk_nlp_stage_cache_bytes(int N, int S);
/* Arena bytes sk_nlp_build takes at most (stage cache and the guess scratch included)
   for at most N intervals, N*S <= NS substep points, S <= S_max substeps and m rows:
   the same arrays, alignment included. */
size_t sk_nlp_bytes(size_t N, size_t NS, size_t S_max, size_t m);
int sk_nlp_N(const sk_nlp *nlp);
/* State rows per interval: 3 (S - 1) with substep_state_rows, else 0. */
int sk_nlp_state_rows(const sk_nlp *nlp);
/* Rows of g for corridor point pt = k S + j (those of its halfspaces that are not
   turned into variable bounds); 0 for the unconstrained points 0 and N S. */
int sk_nlp_point_rows(const sk_nlp *nlp, int pt);

/* Naive guess: straight line from start to goal at constant speed L/t_max, heading
   along the line, v = r = 0, steady-state surge force; the last node at rest at the
   goal. x_guess (N+1)*6, u_guess N*2. */
void sk_nlp_straight_guess(const sk_nlp_setup *setup, double *x_guess, double *u_guess);

/* Warm-start positions of the corridor points (N*S + 1 of them, numbering above):
   each interval simulated by RK4 from x_guess[k] with u_guess[k]; point N*S is
   x_guess[N]. pts has N*S + 1 entries. */
void sk_nlp_guess_points(const skerry_vessel_params *p, const double *x_guess,
                         const double *u_guess, int N, int S, double t_max_s,
                         sk_vec2 *pts);

/* ---- for the Gauss-Newton projection (src/host/project.c) --------------------------
 * The equality constraints c(w) = 0 of the dynamics and the boundary conditions,
 * stage by stage:
 *   rows 0..5                : x_0 - x_start
 *   rows 6+6k .. 6+6k+5      : x_{k+1} - Phi(x_k, u_k),   k = 0..N-1
 *   rows 6+6N .. 6+6N+1      : position(x_N) - goal
 *   rows 6+6N+2 .. 6+6N+4    : nu(x_N) - (goal_u_mps, 0, 0)
 *   row  6+6N+5              : psi_N - goal_psi          (only if goal heading set)
 * m_dyn = 6N + 11 (+1). Jacobian in triplets (0-based row, column of w), the
 * structure fixed by sk_nlp_dyn_structure, values in the same order. */
int sk_nlp_dyn_m(const sk_nlp *nlp);
int sk_nlp_dyn_nnz(const sk_nlp *nlp);
void sk_nlp_dyn_structure(const sk_nlp *nlp, int *irow, int *jcol);
/* c (m_dyn) and/or jac_vals (nnz_dyn); either may be NULL. Returns 0, or -1 if a
   value is not finite. Not timed as an NLP callback. */
int sk_nlp_eval_dynamics(sk_nlp *nlp, const double *w, double *c, double *jac_vals);

/* ---- reporting ------------------------------------------------------------------ */
typedef struct sk_nlp_report {
    double objective;          /* NLP objective (scaled) */
    double cost;               /* unscaled J = integral K_e F_e + K_t F_t (smoothed) */
    double energy_J;           /* integral |X u| + |N r| dt, exact |.|, same quadrature */
    double max_defect;         /* max |x_{k+1} - Phi(x_k, u_k)| (any component) */
    double max_corridor_violation_m;  /* max(0, a.p - b) over all corridor rows */
    double max_bound_violation;       /* over variable bounds and the state rows */
    double goal_error_m;       /* |position(x_N) - goal| */
    double final_speed_mps;    /* |nu(x_N)| (2-norm) */
} sk_nlp_report;
int sk_nlp_evaluate(sk_nlp *nlp, const double *w, sk_nlp_report *rep);

/* Seconds spent inside the NLP callbacks (f, grad, g, jac, hess) since build or the
   last reset, and the number of callback calls. 0 without a clock. */
double sk_nlp_callback_s(const sk_nlp *nlp);
long sk_nlp_callback_calls(const sk_nlp *nlp);
void sk_nlp_reset_timer(sk_nlp *nlp);

#endif
