/* SPDX-License-Identifier: BSD-3-Clause */
/* Gauss-Newton projection of a guess onto equality constraints c(w) = 0 (step 3:
   the warm start made dynamically feasible before the NLP solver starts).

   Each iteration takes the weighted minimum-norm correction
       dw = -D J^T (J D J^T + rho I)^-1 c(w),     D = diag(1 / weight_i^2),
   i.e. the smallest step in the norm ||W dw|| that zeroes the linearised constraints.
   J D J^T is sparse (block-banded for a stage-ordered NLP); it is ordered once by AMD
   (amd_2 with caller workspace) and factored by LDL (ldl_symbolic once, ldl_numeric
   every iteration). All memory, including AMD's and LDL's workspace, comes from the
   arena: neither AMD's amd_2 nor LDL allocate.

   Bounds: a variable with w_l == w_u is fixed (D_i = 0, never moved). A step that
   would push a variable past a bound is recomputed with that variable frozen at the
   bound (at most SK_PROJECT_FREEZE_PASSES passes per iteration); whatever still
   leaves the box is clipped. A backtracking line search on ||c||_inf halves the step
   (at most 8 times) when the full step makes the residual worse.

   The Jacobian callback must report the same triplet structure at every call
   (duplicates are summed); a change of structure is an SKERRY_E_ARG error. */
#ifndef SK_PROJECT_H
#define SK_PROJECT_H
#include "skerry.h"
#include "arena.h"

#define SK_PROJECT_FREEZE_PASSES 10

typedef struct sk_project_problem {
    int n;            /* variables */
    int m;            /* equality constraints, m >= 1 */
    int nnz_jac;      /* number of Jacobian triplets */
    void *ctx;
    /* c(w): m values; return 0 on success, nonzero on failure (e.g. non-finite) */
    int (*c)(void *ctx, const double *w, double *cval);
    /* Jacobian of c at w in triplet form: nnz_jac rows/cols/vals, 0-based */
    int (*jac)(void *ctx, const double *w, int *rows, int *cols, double *vals);
    const double *w_l, *w_u;  /* n bounds each, or NULL for none */
    const double *weight;     /* n positive weights of ||W (w - w_prev)||, or NULL: 1 */
} sk_project_problem;

typedef struct sk_project_options {
    int max_iter;        /* Gauss-Newton iteration cap (default 20) */
    double tol;          /* stop when ||c||_inf <= tol (default 1e-9) */
    double reg_rel;      /* rho = reg_rel * max diag(J D J^T) (default 1e-12) */
    double (*now_s)(void *ctx);   /* optional monotonic clock for the report */
    void *now_ctx;
} sk_project_options;

typedef struct sk_project_report {
    int iterations;      /* Gauss-Newton steps taken */
    int converged;       /* 1 if ||c||_inf <= tol at the end */
    double c_inf_initial, c_inf;  /* ||c||_inf of the input guess and of the result */
    int clipped;         /* variables clipped into bounds in total (after freezing) */
    int nnz_L;           /* nonzeros of the LDL factor */
    double ms;           /* wall time (0 without a clock) */
} sk_project_report;

/* The defaults above. Inline: the orchestrator fills the options on every build, also
   on bare metal, where the host projection (src/host/project.c) is not linked. */
static inline void sk_project_options_default(sk_project_options *o)
{
    if (!o) return;
    o->max_iter = 20;
    o->tol = 1e-9;
    o->reg_rel = 1e-12;
    o->now_s = NULL;
    o->now_ctx = NULL;
}

/* Projects w (n values: the guess in, the projection out) onto c(w) = 0.
   Returns SKERRY_OK when converged (rep->converged = 1), SKERRY_E_INTERNAL when the
   iteration cap was hit, the line search stalled, the factorisation failed or a
   callback failed (w then holds the best iterate found, by ||c||_inf), SKERRY_E_ARG for
   bad sizes / a changing Jacobian structure / out-of-range triplets, SKERRY_E_NOMEM when
   the arena ran out. rep is filled in every case (opt may be NULL: defaults).
   Arena memory used is released before returning (mark/reset). */
skerry_status sk_project_run(const sk_project_problem *pb, const sk_project_options *opt,
                             double *w, sk_arena *a, sk_project_report *rep);

/* The projection stage, behind a struct as the other stages: sk_projector_ldl() is
   sk_project_run (host: SuiteSparse AMD + LDL, src/host/project.c). Bare-metal builds
   have none (the planner then starts the solver from the unprojected guess). */
typedef struct sk_projector {
    const char *name;
    skerry_status (*run)(const sk_project_problem *pb, const sk_project_options *opt,
                         double *w, sk_arena *a, sk_project_report *rep);
} sk_projector;

#ifndef SKERRY_NO_HOST
const sk_projector *sk_projector_ldl(void);
#endif
#endif
