/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Stage interfaces: each pipeline stage sits behind a small struct of function
 * pointers plus a context pointer, so an integrator can plug in their own. The
 * planner wires the built-ins when a settings pointer is NULL.
 */
#ifndef SKERRY_STAGE_H
#define SKERRY_STAGE_H
#include "skerry.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- vessel model ------------------------------------------------------------
 * 3-DOF model M nu_dot + C(nu) nu + D(nu) nu = tau, tau = [X, 0, N].
 * The built-in model is data: a full 3x3 inertia (rigid body + added mass) and a
 * damping made of a linear matrix plus matrices scaled by |u|, |v|, |r| and by
 * u^2, v^2, r^2, which covers diagonal (Telemetron) and coupled (ferry) damping. */
typedef struct skerry_vessel_params {
    char name[32];
    double M[9];          /* inertia, row-major, kg / kg m / kg m^2 */
    double D_lin[9];      /* linear damping matrix */
    double D_abs[3][9];   /* D_abs[k] scaled by |nu_k| (k = u, v, r) */
    double D_sq[3][9];    /* D_sq[k] scaled by nu_k^2 */
    double X_min_N, X_max_N, N_min_Nm, N_max_Nm;
    double u_min_mps, u_max_mps, v_max_mps, r_max_radps;
    double length_m, beam_m;  /* hull footprint rectangle about the body origin */
    double eps_abs_mps;   /* smoothing of |.| inside damping: sqrt(a^2 + eps^2) */
    double Minv[9];       /* inverse of M, row-major (derived: filled by the built-in
                             profiles, the parser and sk_vessel_prepare()) */
    double draft_m;       /* draft (hull bottom below the waterline), m; 0: not stated
                             (the built-in profiles state none); used by the tools to
                             read charts (no-go depth = draft + under-keel clearance) */
} skerry_vessel_params;

/* Built-in profiles. */
void skerry_vessel_telemetron(skerry_vessel_params *p);
void skerry_vessel_ferry(skerry_vessel_params *p);  /* coupled, off-diagonal M */

/* Parse a vessel text file (docs/vessel-format.md) from memory. */
skerry_status skerry_vessel_parse(skerry_vessel_params *p, const char *text, size_t len,
                                  const char *source, skerry_error *err);

typedef struct skerry_vessel {
    const skerry_vessel_params *params;
} skerry_vessel;

/* ---- roadmap builder ----------------------------------------------------------
 * Builds a graph of water points with edge lengths; the planner runs A* on it. */
typedef struct skerry_roadmap_out {
    int nn; skerry_point *node;       /* written into arrays of capacity max_nodes */
    int ne; int *edge;                /* 2*ne node indices, capacity 2*max_edges */
    int start_node, goal_node;
} skerry_roadmap_out;

struct skerry_roadmap_builder {
    /* Build a roadmap around start and goal with clearance; return a status. The
       planner supplies point and segment queries against the loaded map. */
    skerry_status (*build)(void *ctx, const skerry_planner *p, skerry_point start,
                           skerry_point goal, double clearance_m,
                           skerry_roadmap_out *out, int max_nodes, int max_edges);
    void *ctx;
};

/* Segment query for plug-in builders: 1 if [a,b] keeps clearance_m from land. */
int skerry_segment_is_free(const skerry_planner *p, skerry_point a, skerry_point b,
                           double clearance_m);

/* ---- NLP back end ---------------------------------------------------------------
 * A generic sparse NLP: min f(w) s.t. g_l <= g(w) <= g_u, w_l <= w <= w_u, with the
 * Jacobian and the Hessian of the Lagrangian in triplet form. The built-in is Ipopt. */

/* Optional stage structure of an optimal-control NLP (filled by the built-in
 * transcription; NULL when unknown). Stage k = 0..N-1 owns the nx + nu consecutive
 * variables w[x_start[k] ..] = (x_k, u_k); stage N owns the nx variables of x_N at
 * x_start[N]. Interval k has nx dynamics rows dyn_row[k] .. dyn_row[k] + nx - 1,
 * row i of the form x_{k+1,i} - Phi_{k,i}(x_k, u_k) = 0 (g_l = g_u = 0). Every other
 * row and every Hessian entry must involve the variables of one stage only; back
 * ends that exploit the structure check that against the sparsity. */
typedef struct skerry_nlp_stages {
    int N, nx, nu;
    const int *x_start;   /* N + 1 variable indices */
    const int *dyn_row;   /* N row indices */
} skerry_nlp_stages;

typedef struct skerry_nlp_problem {
    int n, m, nnz_jac, nnz_hess;
    const double *w_l, *w_u, *g_l, *g_u;
    double *w0;                   /* initial guess in, solution out */
    void *ctx;
    /* evaluations: return 0 on success, nonzero on failure (e.g. a non-finite value) */
    int (*f)(void *ctx, const double *w, double *f);
    int (*grad_f)(void *ctx, const double *w, double *g);
    int (*g)(void *ctx, const double *w, double *gv);
    int (*jac_structure)(void *ctx, int *irow, int *jcol);
    int (*jac_values)(void *ctx, const double *w, double *vals);
    int (*hess_structure)(void *ctx, int *irow, int *jcol);   /* lower triangle */
    int (*hess_values)(void *ctx, const double *w, double obj_factor,
                       const double *lambda, double *vals);
    /* called every iteration; return 0 to go on, nonzero to stop (budget, cancel).
       Every callback of the stage interfaces has this polarity: 0 is "fine, go on". */
    int (*on_iteration)(void *ctx, int iter, double obj, double inf_pr, double inf_du,
                        const double *w_or_null);
    const skerry_nlp_stages *stages;   /* optional stage structure, or NULL */
    /* multipliers (optional, NULL: none): mult_g (m values), mult_w_l
       and mult_w_u (n each, >= 0) of the constraints and the lower and upper variable
       bounds: on return the solution's (back ends that have them fill them); on entry
       the initial ones when warm_start = 1 (a replan from a previous solution) */
    double *mult_g, *mult_w_l, *mult_w_u;
    int warm_start;
} skerry_nlp_problem;

typedef struct skerry_nlp_options {
    int max_iter; double tol; double budget_s; int print_level; int lbfgs;
    int derivative_test;          /* 0 none, 1 first-order, 2 second-order,
                                     3 only-second-order */
    const char *extra_options;    /* "name value" lines passed through to the back end */
    /* Work memory for back ends that take it from the caller (the native one: at least
       skerry_nlp_native_work_bytes(prob) bytes, 16-byte aligned not required), and the
       clock the wall-clock budget is measured with (NULL: budget not enforced by back
       ends without their own clock). Ipopt ignores work and uses its own clock. */
    void *work; size_t work_bytes;
    double (*now_s)(void *ctx); void *now_ctx;
} skerry_nlp_options;

/* skerry_nlp_result.raw_status values that mean the same in every built-in back end
   (Ipopt's ApplicationReturnStatus numbers; the native back end uses the same two),
   the only raw values the planner reads:
     SKERRY_NLP_RAW_NONE     0: converged, or no code at all (a back end that failed
                             to set up before its first iteration leaves it 0)
     SKERRY_NLP_RAW_STOPPED  5: stopped from outside the method: its clock ran out or
                             the iterate callback said stop */
enum { SKERRY_NLP_RAW_NONE = 0, SKERRY_NLP_RAW_STOPPED = 5 };

typedef struct skerry_nlp_result {
    int iterations; double objective; int raw_status;  /* back end's own code */
    skerry_status status;         /* SKERRY_OK converged, SKERRY_W_BUDGET, ... */
    const char *text;             /* the back end's words for raw_status */
    double solver_ms;
    size_t work_used_bytes;       /* native back end: high-water mark of opt->work */
    double kkt_ms;                /* native back end: time in the stage-wise KKT solves
                                     (0 without a clock) */
    int restoration_iterations;   /* native back end: iterations of them spent in its
                                     feasibility restoration phase */
} skerry_nlp_result;

struct skerry_nlp_backend {
    skerry_status (*solve)(void *ctx, skerry_nlp_problem *prob,
                           const skerry_nlp_options *opt, skerry_nlp_result *res);
    void *ctx;
};

/* The built-in Ipopt back end (host builds only). One solve at a time per process
   (see "Threads" in skerry.h); an exit() by Ipopt or MUMPS on the solving thread
   during a solve ends the process with SKERRY_IPOPT_EXIT_STATUS. */
const struct skerry_nlp_backend *skerry_nlp_backend_ipopt(void);
#define SKERRY_IPOPT_EXIT_STATUS 70   /* EX_SOFTWARE of sysexits.h */

/* The native back end (portable C99, libm only, no heap): a primal-dual interior-point
 * method whose Newton steps come from a Riccati recursion over prob->stages (required).
 * Memory: opt->work (skerry_nlp_native_work_bytes(prob) bytes); nothing else. Status as
 * the Ipopt back end: SKERRY_OK converged; SKERRY_W_BUDGET budget, iteration cap or the
 * iterate callback stopped it (prob->w0 holds the last iterate); SKERRY_E_BACKEND
 * infeasible / line search failed / NaN in a callback (raw_status and text tell which);
 * SKERRY_E_ARG a problem it cannot take (no stage structure, rows across stages);
 * SKERRY_E_NOMEM work memory too small. */
const struct skerry_nlp_backend *skerry_nlp_backend_native(void);
size_t skerry_nlp_native_work_bytes(const skerry_nlp_problem *prob);

/* The native back end with its own work buffer and clock, for callers whose options
 * carry neither (settings.backend = &nb.backend): nb.work / nb.now_s are used when
 * opt->work / opt->now_s are NULL. The caller owns nb and the buffer; one solve at a
 * time per nb. */
typedef struct skerry_nlp_native {
    struct skerry_nlp_backend backend;     /* filled by skerry_nlp_native_init */
    void *work; size_t work_bytes;
    double (*now_s)(void *ctx); void *now_ctx;
    size_t work_high_bytes;                /* largest work use of a solve so far */
} skerry_nlp_native;
void skerry_nlp_native_init(skerry_nlp_native *nb, void *work, size_t work_bytes,
                            double (*now_s)(void *ctx), void *now_ctx);

/* Checks Ipopt option lines ("name value", as skerry_nlp_options.extra_options and
   skerry_settings.ipopt_options) against Ipopt without solving anything: 0 if Ipopt
   accepts every one, else -1 with a sentence naming the first rejected line in err
   (errcap bytes; err may be NULL). lines NULL: 0. Host builds only. */
int skerry_ipopt_check_options(const char *lines, char *err, size_t errcap);

#ifdef __cplusplus
}
#endif
#endif
