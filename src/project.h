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
    /* caps of the normal matrix J D J^T and its LDL factor, in entries per
       constraint row (0: none): beyond them the run is SKERRY_E_CAPACITY before it
       allocates them, so that sk_project_bytes() bounds its memory */
    int max_annz_per_row, max_lnz_per_row;
} sk_project_options;

/* The caps the planner sets (both): the built-in NLP's normal matrix has at most 18
   entries in a row (a defect row meets the rows of its own interval and the two next
   to it), the headline's AMD factor 6.5 on average (docs/benchmarks.md, "Memory"). */
#define SK_PROJECT_NNZ_PER_ROW 24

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
    o->max_annz_per_row = 0;
    o->max_lnz_per_row = 0;
}

/* Arena bytes a run takes at most for n variables, m rows, nnz Jacobian triplets
   and the caps of opt (both > 0), alignment included: the same arrays as
   src/host/project.c allocates. Inline for the memory sizing of bare-metal builds
   (which run no projection but size the same way). */
static inline size_t sk_project_bytes(size_t n, size_t m, size_t nnz, int annz_per_row,
                                      int lnz_per_row)
{
    size_t annz = (size_t)annz_per_row * m, lnz = (size_t)lnz_per_row * m;
    size_t nzoff = annz > m ? annz - m : 0, iwlen = nzoff + nzoff / 5 + 2 * m + 1;
    size_t b = 0, I = sizeof(int), D = sizeof(double);
    b += 6 * sk_arena_block(I * nnz) + sk_arena_block(D * nnz);     /* triplets, CSR, CSC */
    b += 3 * sk_arena_block(I * (m + 1)) + sk_arena_block(I * (n + 1)); /* rp, Lp, Ap; cp */
    b += 6 * sk_arena_block(I * m) + 7 * sk_arena_block(D * m);      /* P .. Pattern; Dl .. lam */
    b += 5 * sk_arena_block(D * n) + sk_arena_block(n);              /* D .. best; frozen */
    b += sk_arena_block(I * annz) + sk_arena_block(D * annz);       /* Ai, Ax */
    b += 7 * sk_arena_block(I * m) + sk_arena_block(I * iwlen);     /* AMD workspace */
    b += sk_arena_block(I * (lnz > 0 ? lnz : 1)) + sk_arena_block(D * (lnz > 0 ? lnz : 1));
    return b;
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
