/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 3 of a plan call: the optimal control problem on the warm start's shooting
   grid, in phases:

     corridors   land halfspaces at every node and RK4 substep point of the warm start
     NLP         the multiple-shooting problem (warm start or straight-line guess)
     projection  Gauss-Newton projection of the guess onto the dynamics (none on bare metal)
     back end    the settings' NLP back end (default Ipopt on the host)
     accept      the solver's point if it passes verification
     fallback    else the warm start if its poses keep the clearance

   The corridors add SK_CORRIDOR_MARGIN_M to c_eff for what happens between
   constrained points and for the difference between the NLP's RK4 and the fine
   simulation of the verification. */
#include "planner_steps.h"
#include "common.h"
#include "vessel.h"
#include "corridor.h"
#include "nlp.h"
#include <math.h>
#include <string.h>

#define SK_CORRIDOR_MARGIN_M 1.0    /* extra corridor shrink, m */
/* Trust box half side around each warm-start point. Land edges within this plus the
   clearance of a point give its rows, so a smaller box means fewer rows that never
   bind; 150 m has half the corridor rows of 300 m over the bench scenarios with the
   same successes and energy within 2e-4 (docs/benchmarks.md, "Step 3 on Ipopt"). */
#define SK_CORRIDOR_TRUST_M 150.0
/* Substep points take the implied region of sk_corridor_build_reach (no rows for its
   sides) with reach = this factor x the top speed (node bounds on u, v) x the substep
   length: the factor covers RK4 stage speeds above the node bounds. */
#define SK_CORRIDOR_REACH_FACTOR 1.25
/* Ipopt options for a solve from the step-2 warm start (measured over the bench
   scenarios: docs/benchmarks.md, "Step 3 on Ipopt"): the warm start is close to the
   optimum, so the barrier starts at 1e-3 instead of 0.1 (fewer iterations, the same
   objective), and a linear solve is refined only when its
   residual asks for it (one MUMPS back solve less per iteration).
   settings.ipopt_options come after them and override them. Not used with
   settings.initial_guess = 1 (Ipopt's defaults from the naive guess). */
#define SK_IPOPT_WARM_OPTIONS "mu_init 1e-3\nmin_refinement_steps 0\n"
/* Ipopt options for every step-3 solve (before the ones above and the caller's):
   MUMPS orders the KKT matrix by AMD (mumps_pivot_order 0) instead of its automatic
   choice. The shooting NLP's KKT matrix is block-banded with small blocks, which AMD
   orders well; the automatic choice costs about a quarter more per factorisation
   (docs/benchmarks.md, "Step 3 on Ipopt"). */
#define SK_IPOPT_LINEAR_OPTIONS "mumps_pivot_order 0\n"
#define SK_VERIFY_DEFECT 1e-3       /* max NLP defect accepted (any component) */
#define SK_NLP_TOL 1e-6             /* back end tolerance */

/* Cost models of the phases, for the budget (budget.h): never start a phase that
   cannot finish in what is left, and keep the fallback's cost in reserve while the
   solver iterates. Per-unit costs measured on the development host (2 shared cores,
   tools/bench_budget.c and docs/benchmarks.md), times SK_COST_SAFETY. */
#define SK_COST_SAFETY 2.0
#define SK_COST_CORRIDOR_S 2.0e-6   /* per constrained point */
#define SK_COST_NLP_S 2.0e-6        /* NLP set-up, per interval */
#define SK_COST_PROJECT_S 1.0e-4    /* projection, per interval */
#define SK_COST_IPOPT_S 0.05        /* first solver iteration at 1e4 rows + columns ... */
#define SK_COST_IPOPT_EXP 1.5       /* ... growing as (rows + columns)^1.5 (MUMPS) */
#define SK_COST_VERIFY_S 2.0e-6     /* verification, per fine step of 0.05 s */
#define SK_COST_FALLBACK_S 1.5e-6   /* warm-start check, per metre of path and per sample */
/* A warm replan starts at (nearly) the optimum of its problem, with the previous
   solution's multipliers (warm_start_init_point, set by the Ipopt back end when
   prob.warm_start): a barrier parameter near the previous solution's final one and
   no push away from the bounds keep Ipopt there. Headline replan at 300 s from the
   exact state (plan_cli, this machine): 22 iterations with Ipopt's defaults and
   without multipliers or kept corridors, 11 with mu_init 1e-6 and no bound push, 3
   with the multipliers, the kept corridors and mu_init 1e-8 (5 with 1e-6 or 1e-9 on
   a grid aligned with the previous one). Lines for the back end's extra options
   (Ipopt names; the other back ends ignore what they do not know). */
#define SK_WARM_REPLAN_OPTIONS "mu_init 1e-8\nbound_push 1e-8\nbound_frac 1e-8\n" \
    "slack_bound_push 1e-8\nslack_bound_frac 1e-8\nwarm_start_bound_push 1e-9\n" \
    "warm_start_bound_frac 1e-9\nwarm_start_slack_bound_push 1e-9\n" \
    "warm_start_slack_bound_frac 1e-9\nwarm_start_mult_bound_push 1e-9\n"

/* The step's working state, shared by its phases. */
typedef struct sk_ocp {
    const skerry_vessel_params *v;
    const sk_warmstart *ws;    /* the warm start (NULL: a warm replan's tail) */
    const double *xg, *ug;     /* the guess: node states, interval inputs */
    double t_max;              /* duration of the problem, s */
    int N, S, npts;            /* intervals, RK4 substeps each, constrained points */
    double h;                  /* substep length, s */
    double t0;                 /* port clock at the start of the step */
    sk_corridor cor;
    sk_nlp_setup su;
    sk_nlp *nlp;
    skerry_nlp_problem prob;   /* prob.w0: the guess, then the solver's point */
    skerry_nlp_result nres;
    double *w_ws;              /* the warm start as an NLP point (for the fallback) */
} sk_ocp;

/* ---- predictions of the phases' costs (seconds) ---- */
static double predict_solve_start(const sk_plan_ctx *c, const sk_ocp *o)
{
    /* corridors, NLP, projection and one solver iteration; rows + columns of the KKT
       system: 8 variables and about 6 dynamics + corridor rows per interval, plus a
       corridor row per substep point */
    double kkt = 14.0 * (double)o->N + 2.0 * (double)o->npts;
    double t = SK_COST_CORRIDOR_S * o->npts + SK_COST_NLP_S * o->N +
               SK_COST_IPOPT_S * pow(kkt / 1e4, SK_COST_IPOPT_EXP);
    if (c->s->project_warmstart) t += SK_COST_PROJECT_S * o->N;
    return SK_COST_SAFETY * t;
}

static double predict_verify(const sk_ocp *o)
{
    return SK_COST_SAFETY * SK_COST_VERIFY_S * (o->t_max / 0.05 + (double)o->N);
}

static double predict_fallback(const sk_ocp *o)
{
    return SK_COST_SAFETY * SK_COST_FALLBACK_S * ((o->ws ? o->ws->L_m : 0.0) + (double)o->npts);
}

/* The grid: RK4 substeps per interval, constrained points, substep length. */
static skerry_status ocp_grid(sk_plan_ctx *c, sk_ocp *o)
{
    int N = o->N, S;
    S = o->S = sk_nlp_default_substeps(o->t_max, N);
    if ((long)N * S > (long)SK_SUBSTEPS_PER_INTERVAL_BUDGET * c->p->lim.max_intervals) {
        sk_plan_set_limit(c->info, SKERRY_LIMIT_INTERVALS);
        return SKERRY_E_CAPACITY;
    }
    o->npts = N * S + 1;
    o->h = o->t_max / ((double)N * (double)S);
    return SKERRY_OK;
}

/* Phase: corridors at every node and RK4 substep point of the warm start (or of a
   replan's tail, each interval simulated from its node with its input). */
static skerry_status ocp_corridors(sk_plan_ctx *c, sk_ocp *o)
{
    skerry_planner *p = c->p;
    const sk_warmstart *ws = o->ws;
    sk_vec2 *pts;
    int k, j, N = o->N, S = o->S;

    pts = SK_NEW(&p->arena, sk_vec2, o->npts);
    if (!pts) return SKERRY_E_NOMEM;
    if (!ws) sk_nlp_guess_points(o->v, o->xg, o->ug, N, S, o->t_max, pts);
    else
        for (k = 0; k < N; k++)
            for (j = 0; j < S; j++) {
                double x[SK_NLP_NX], XN[SK_NLP_NU];
                (void)sk_warmstart_sample(ws, ((double)k * S + j) * o->h, x, XN);
                pts[k * S + j] = sk_v2(x[0], x[1]);
            }
    pts[N * S] = c->goal;
    memset(&o->cor, 0, sizeof o->cor);
    /* the nodes (every S-th point) keep the trust box: the NLP makes its sides bounds;
       substep points take the implied box about their node where it saves rows */
    {
        const skerry_vessel_params *v = o->v;
        double umax = v->u_max_mps > -v->u_min_mps ? v->u_max_mps : -v->u_min_mps;
        double reach = SK_CORRIDOR_REACH_FACTOR * o->h
                     * sqrt(umax * umax + v->v_max_mps * v->v_max_mps);
        skerry_status st = sk_corridor_build_reach(&o->cor, &p->ix, pts, o->npts,
                                                   c->c_eff + SK_CORRIDOR_MARGIN_M,
                                                   SK_CORRIDOR_TRUST_M, SK_CORRIDOR_MAX_HS, S,
                                                   reach, &p->arena);
        int kept = 0;
        /* a warm replan keeps the previous plan's corridors where they still hold */
        if (st == SKERRY_OK && !ws) st = sk_plan_tail_corridor(c, &o->cor, pts, N, S, &kept);
        return st;
    }
}

/* The NLP's set-up: start pose, goal, grid, corridors, the warm start as guess,
   weights and the port clock. */
static void ocp_setup(const sk_plan_ctx *c, sk_ocp *o)
{
    const skerry_settings *s = c->s;
    const skerry_planner *p = c->p;
    sk_nlp_setup *su = &o->su;
    sk_nlp_setup_default(su);
    su->vessel = o->v;
    su->x_start[0] = c->start_pose->north_m; su->x_start[1] = c->start_pose->east_m;
    su->x_start[2] = c->start_pose->psi_rad;   /* x(0) is the requested state */
    su->x_start[3] = c->start_pose->u_mps; su->x_start[4] = c->start_pose->v_mps;
    su->x_start[5] = c->start_pose->r_radps;
    su->goal_north_m = c->goal.x; su->goal_east_m = c->goal.y;
    su->goal_heading_set = s->goal_heading_set;
    su->goal_psi_rad = c->goal_pose->psi_rad;   /* nlp.c takes the guess's branch */
    su->goal_u_mps = c->goal_pose->u_mps;
    su->t_max_s = o->t_max;
    su->N = o->N;
    su->substeps = o->S;
    su->substep_state_rows = !s->node_bounds_only;
    su->stage_cache = 1;             /* counted in skerry_memsize: taken in every pool */
    su->corridor = &o->cor;
    su->x_guess = o->xg;
    su->u_guess = o->ug;             /* rows 0..N-1 are the interval inputs */
    su->weights.K_e = s->K_e;
    su->weights.K_t_W = s->K_t_W;
    su->weights.sigma_r_rad = s->sigma_r_rad;
    if (p->has_port && p->port.now_s) { su->now_s = p->port.now_s; su->clock_ctx = p->port.ctx; }
}

/* The naive straight-line guess in place of the warm start (same NLP: the corridors
   stay those of the warm start; o->w_ws keeps the warm start for the fallback). */
static skerry_status ocp_straight_guess(sk_plan_ctx *c, sk_ocp *o)
{
    skerry_planner *p = c->p;
    skerry_nlp_problem *prob = &o->prob;
    size_t mk = sk_arena_mark(&p->arena);
    int k, N = o->N;
    double *xg = SK_NEW(&p->arena, double, SK_NLP_NX * ((size_t)N + 1));
    double *ug = SK_NEW(&p->arena, double, SK_NLP_NU * (size_t)N);
    if (!xg || !ug) return SKERRY_E_NOMEM;
    sk_nlp_straight_guess(&o->su, xg, ug);
    for (k = 0; k <= N; k++) {
        memcpy(prob->w0 + SK_NLP_XI(k), xg + SK_NLP_NX * k, SK_NLP_NX * sizeof *xg);
        if (k < N) { prob->w0[SK_NLP_UI(k)] = ug[2 * k]; prob->w0[SK_NLP_UI(k) + 1] = ug[2 * k + 1]; }
    }
    for (k = 0; k < prob->n; k++)   /* fixed variables keep their fixed values */
        if (prob->w_l[k] == prob->w_u[k]) prob->w0[k] = prob->w_l[k];
    sk_arena_reset(&p->arena, mk);
    return SKERRY_OK;
}

/* Phase: the NLP, its guess (prob.w0) and a copy of the warm start (w_ws). */
static skerry_status ocp_nlp(sk_plan_ctx *c, sk_ocp *o)
{
    skerry_planner *p = c->p;
    skerry_status st;
    ocp_setup(c, o);
    memset(&o->prob, 0, sizeof o->prob);
    st = sk_nlp_build(&o->su, &p->arena, &o->nlp, &o->prob);
    if (st != SKERRY_OK) return st;
    if (sk_nlp_substeps(o->nlp) != o->S) return SKERRY_E_INTERNAL;
    o->w_ws = SK_NEW(&p->arena, double, o->prob.n);
    if (!o->w_ws) return SKERRY_E_NOMEM;
    /* the solution's multipliers (kept for replanning; a warm replan starts from the
       previous ones) */
    o->prob.mult_g = SK_NEWZ(&p->arena, double, o->prob.m > 0 ? o->prob.m : 1);
    o->prob.mult_w_l = SK_NEWZ(&p->arena, double, o->prob.n);
    o->prob.mult_w_u = SK_NEWZ(&p->arena, double, o->prob.n);
    if (!o->prob.mult_g || !o->prob.mult_w_l || !o->prob.mult_w_u) return SKERRY_E_NOMEM;
    if (c->tail_x) sk_plan_tail_mult(c, &o->prob, o->nlp, o->N, o->S);
    memcpy(o->w_ws, o->prob.w0, (size_t)o->prob.n * sizeof *o->w_ws);
    if (c->s->initial_guess == 1 && o->ws) return ocp_straight_guess(c, o);
    return SKERRY_OK;
}

/* projection callbacks: the NLP's dynamics + boundary conditions */
typedef struct proj_ctx { sk_nlp *nlp; const int *irow, *jcol; int nnz; } proj_ctx;
static int proj_c(void *ctx, const double *w, double *cval)
{
    return sk_nlp_eval_dynamics(((proj_ctx *)ctx)->nlp, w, cval, NULL);
}
static int proj_jac(void *ctx, const double *w, int *rows, int *cols, double *vals)
{
    proj_ctx *pc = (proj_ctx *)ctx;
    memcpy(rows, pc->irow, (size_t)pc->nnz * sizeof *rows);
    memcpy(cols, pc->jcol, (size_t)pc->nnz * sizeof *cols);
    return sk_nlp_eval_dynamics(pc->nlp, w, NULL, vals);
}

/* Weights of the projection's min-norm step: 1 m of position ~ 0.1 rad ~ 0.5 m/s ~
   0.01 rad/s ~ 100 N ~ 50 N m. */
static void proj_weights(double *wt, int N)
{
    int k;
    for (k = 0; k <= N; k++) {
        double *x = wt + SK_NLP_XI(k);
        x[0] = 1.0; x[1] = 1.0; x[2] = 10.0; x[3] = 2.0; x[4] = 2.0; x[5] = 100.0;
        if (k < N) { wt[SK_NLP_UI(k)] = 0.01; wt[SK_NLP_UI(k) + 1] = 0.02; }
    }
}

/* Phase: Gauss-Newton projection of the guess onto the dynamics by the projection
   stage (none on bare metal); without progress the solver starts from the
   unprojected guess. */
static skerry_status ocp_project(sk_plan_ctx *c, sk_ocp *o, const sk_projector *pj)
{
    skerry_planner *p = c->p;
    skerry_nlp_problem *prob = &o->prob;
    sk_project_problem pb;
    sk_project_options po;
    sk_project_report pr;
    proj_ctx pc;
    double *wt, *wsave;
    int *irow, *jcol, nnz = sk_nlp_dyn_nnz(o->nlp);
    size_t mark;
    skerry_status st;
    if (!pj) return SKERRY_OK;
    irow = SK_NEW(&p->arena, int, nnz);
    jcol = SK_NEW(&p->arena, int, nnz);
    wt = SK_NEW(&p->arena, double, prob->n);
    wsave = SK_NEW(&p->arena, double, prob->n);
    if (!irow || !jcol || !wt || !wsave) return SKERRY_E_NOMEM;
    mark = sk_arena_mark(&p->arena);
    sk_nlp_dyn_structure(o->nlp, irow, jcol);
    pc.nlp = o->nlp; pc.irow = irow; pc.jcol = jcol; pc.nnz = nnz;
    proj_weights(wt, o->N);
    memset(&pb, 0, sizeof pb);
    pb.n = prob->n; pb.m = sk_nlp_dyn_m(o->nlp); pb.nnz_jac = nnz; pb.ctx = &pc;
    pb.c = proj_c; pb.jac = proj_jac; pb.w_l = prob->w_l; pb.w_u = prob->w_u;
    pb.weight = wt;
    sk_project_options_default(&po);
    /* the caps skerry_memsize counts for (beyond them: no projection) */
    po.max_annz_per_row = SK_PROJECT_NNZ_PER_ROW;
    po.max_lnz_per_row = SK_PROJECT_NNZ_PER_ROW;
    if (p->has_port && p->port.now_s) { po.now_s = p->port.now_s; po.now_ctx = p->port.ctx; }
    memcpy(wsave, prob->w0, (size_t)prob->n * sizeof *wsave);
    memset(&pr, 0, sizeof pr);
    st = pj->run(&pb, &po, prob->w0, &p->arena, &pr);
    sk_arena_reset(&p->arena, mark);
    c->info->project_iterations = pr.iterations;
    c->info->project_ms = pr.ms;
    if (st == SKERRY_E_NOMEM) return st;
    if (st != SKERRY_OK && !(pr.c_inf < pr.c_inf_initial)) {
        /* no progress: start the solver from the guess itself */
        memcpy(prob->w0, wsave, (size_t)prob->n * sizeof *wsave);
    }
    return SKERRY_OK;
}

/* Phase: the back end from prob.w0, within what is left of the call's budget.
   Out of memory (its heap) stops the call; a back end that rejected the problem or
   could not set up (SKERRY_E_ARG, or SKERRY_E_BACKEND before any iteration with
   SKERRY_NLP_RAW_NONE) is SKERRY_E_BACKEND; every other outcome (converged, budget or
   iteration cap, solver failure) is SKERRY_OK here and goes through the
   verification and the fallback rules. */
/* The problem as the back end sees it: the NLP's callbacks, and at every iteration
   the call's budget and cancel hook. The solve stops when what is left would not
   pay for one more iteration (as long as the last one took) plus the reserve (the
   verification of the point and the fallback). */
typedef struct sk_budget_nlp {
    skerry_nlp_problem *orig;
    sk_budget *b;
    double reserve_s, t_last_s;
} sk_budget_nlp;

static int bn_f(void *x, const double *w, double *f)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->f(o->ctx, w, f);
}
static int bn_grad_f(void *x, const double *w, double *g)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->grad_f(o->ctx, w, g);
}
static int bn_g(void *x, const double *w, double *gv)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->g(o->ctx, w, gv);
}
static int bn_jac_structure(void *x, int *irow, int *jcol)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->jac_structure(o->ctx, irow, jcol);
}
static int bn_jac_values(void *x, const double *w, double *vals)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->jac_values(o->ctx, w, vals);
}
static int bn_hess_structure(void *x, int *irow, int *jcol)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->hess_structure(o->ctx, irow, jcol);
}
static int bn_hess_values(void *x, const double *w, double obj_factor, const double *lambda,
                          double *vals)
{
    skerry_nlp_problem *o = ((sk_budget_nlp *)x)->orig;
    return o->hess_values(o->ctx, w, obj_factor, lambda, vals);
}
static int bn_iterate(void *x, int iter, double obj, double inf_pr, double inf_du,
                      const double *w)
{
    sk_budget_nlp *bn = (sk_budget_nlp *)x;
    skerry_nlp_problem *o = bn->orig;
    double now, step;
    if (o->on_iteration && o->on_iteration(o->ctx, iter, obj, inf_pr, inf_du, w) != 0) return 1;
    if (sk_budget_check(bn->b, "step 3: solver")) return 1;
    if (!(bn->b->limit_s > 0.0)) return 0;
    now = bn->b->now_s(bn->b->ctx);
    step = now - bn->t_last_s;
    bn->t_last_s = now;
    return !sk_budget_would_fit(bn->b, bn->reserve_s + step,
                                "step 3: another solver iteration");
}

static void budget_problem(sk_budget_nlp *bn, skerry_nlp_problem *q)
{
    skerry_nlp_problem *o = bn->orig;
    *q = *o;   /* same sizes and arrays (w0 in/out), our callbacks */
    q->ctx = bn;
    q->f = o->f ? bn_f : NULL;
    q->grad_f = o->grad_f ? bn_grad_f : NULL;
    q->g = o->g ? bn_g : NULL;
    q->jac_structure = o->jac_structure ? bn_jac_structure : NULL;
    q->jac_values = o->jac_values ? bn_jac_values : NULL;
    q->hess_structure = o->hess_structure ? bn_hess_structure : NULL;
    q->hess_values = o->hess_values ? bn_hess_values : NULL;
    q->on_iteration = bn_iterate;
}

/* skerry's default option lines fit the room skerry_memsize counts for them */
typedef char sk_option_defaults_fit[(sizeof SK_IPOPT_LINEAR_OPTIONS + sizeof SK_WARM_REPLAN_OPTIONS
                                     < SK_OPTION_LINES_DEFAULTS_MAX &&
                                     sizeof SK_IPOPT_LINEAR_OPTIONS + sizeof SK_IPOPT_WARM_OPTIONS
                                     < SK_OPTION_LINES_DEFAULTS_MAX) ? 1 : -1];

static skerry_status ocp_solve(sk_plan_ctx *c, sk_ocp *o,
                               const struct skerry_nlp_backend *be, double reserve_s)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    skerry_nlp_options opt;
    skerry_backend_options bo;
    skerry_nlp_problem q;
    sk_budget_nlp bn;
    skerry_status st;
    double budget_left;

    memset(&opt, 0, sizeof opt);
    sk_plan_backend_options(s, &bo);
    opt.max_iter = bo.max_iter;
    opt.tol = SK_NLP_TOL;
    if (c->budget.limit_s > 0.0) {
        /* the back end's own clock test too: what is left minus the reserve */
        budget_left = sk_budget_left(&c->budget) - reserve_s;
        opt.budget_s = budget_left > 1e-3 ? budget_left : 1e-3;
    }
    opt.print_level = bo.print_level;
    opt.lbfgs = bo.lbfgs;
    /* skerry's Ipopt defaults (those of a warm replan, of a solve from the step-2
       warm start, or none from the naive guess), then the caller's options: later
       lines override earlier ones. Allocated before the pool's free part goes to
       the back end below. */
    {
        const char *def = c->tail_x ? SK_WARM_REPLAN_OPTIONS
                        : s->initial_guess == 0 ? SK_IPOPT_WARM_OPTIONS : "";
        size_t lp = strlen(SK_IPOPT_LINEAR_OPTIONS), l0 = strlen(def);
        size_t l1 = bo.extra_options ? strlen(bo.extra_options) : 0;
        char *lines = SK_NEW(&p->arena, char, lp + l0 + l1 + 2);
        if (!lines) return SKERRY_E_NOMEM;
        memcpy(lines, SK_IPOPT_LINEAR_OPTIONS, lp);
        memcpy(lines + lp, def, l0);
        lines[lp + l0] = '\n';
        if (l1) memcpy(lines + lp + l0 + 1, bo.extra_options, l1);
        lines[lp + l0 + 1 + l1] = '\0';
        opt.extra_options = lines;
    }
    /* back ends that take caller memory (the native one) get the pool's free part;
       nothing else of the pool is allocated until they return */
    {
        sk_arena *ar = &p->arena;
        opt.work = ar->base + ar->used;
        opt.work_bytes = ar->cap - ar->used;
        if (p->has_port && p->port.now_s) { opt.now_s = p->port.now_s; opt.now_ctx = p->port.ctx; }
    }
    memset(&o->nres, 0, sizeof o->nres);
    sk_nlp_reset_timer(o->nlp);
    bn.orig = &o->prob;
    bn.b = &c->budget;
    bn.reserve_s = reserve_s;
    bn.t_last_s = sk_planner_now(p);
    budget_problem(&bn, &q);
    st = be->solve(be->ctx, &q, &opt, &o->nres);
    if (o->nres.status == SKERRY_W_BUDGET && o->nres.raw_status == SKERRY_NLP_RAW_STOPPED && !c->budget.note[0] &&
        opt.budget_s > 0.0)
        /* the back end's own clock test (or its wait for the solver lock) ended it */
        (void)sk_budget_would_fit(&c->budget, 1e300, "step 3: solver (the back end's clock)");
    info->nlp_backend = sk_plan_backend_name(be);
    info->nlp_work_bytes = o->nres.work_used_bytes;
    if (o->nres.work_used_bytes > 0 && o->nres.work_used_bytes <= p->arena.cap - p->arena.used
        && p->arena.used + o->nres.work_used_bytes > p->arena.high)
        p->arena.high = p->arena.used + o->nres.work_used_bytes;
    info->iterations = o->nres.iterations;
    info->solver_status = o->nres.raw_status;
    info->solver_status_text = o->nres.text ? o->nres.text : "";
    info->callback_ms = sk_nlp_callback_s(o->nlp) * 1e3;
    info->ocp_ms = sk_planner_ms_since(p, o->t0);
    if (st == SKERRY_E_NOMEM) return st;
    if (st == SKERRY_E_ARG ||
        (st == SKERRY_E_BACKEND && o->nres.iterations == 0 &&
         o->nres.raw_status == SKERRY_NLP_RAW_NONE))
        return SKERRY_E_BACKEND;
    return SKERRY_OK;
}

/* The returned trajectory: every RK4 substep point of the solution's intervals
   (N*S + 1 samples), simulated from each node with its interval's input. */
static skerry_status fill_trajectory(sk_plan_ctx *c, const sk_ocp *o, const double *w)
{
    skerry_sample *out;
    int N = o->N, S = o->S;
    double t_max = o->t_max, h = t_max / ((double)N * (double)S), x[SK_NLP_NX];
    double t0 = c->clock0_s;
    int k, j, n = 0;
    out = SK_NEW(&c->p->arena, skerry_sample, (size_t)N * (size_t)S + 1);
    if (!out) return SKERRY_E_NOMEM;
    for (k = 0; k < N; k++) {
        const double *XN = w + SK_NLP_UI(k);
        memcpy(x, w + SK_NLP_XI(k), sizeof x);
        for (j = 0; j < S; j++) {
            sk_plan_fill_sample(&out[n], t0 + ((double)k * S + j) * h, x, XN);
            n++;
            sk_vessel_rk4(o->v, x, XN, h, 1, x);
        }
    }
    sk_plan_fill_sample(&out[n], t0 + t_max, w + SK_NLP_XI(N), w + SK_NLP_UI(N - 1));
    n++;
    c->res->trajectory = out;
    c->res->n_trajectory = n;
    return SKERRY_OK;
}

/* Phase: verification of the solver's point; *done = 1 when it is accepted
   (converged or budget, verified, defects small) and the trajectory is filled. */
static skerry_status ocp_accept(sk_plan_ctx *c, sk_ocp *o, sk_verify_out *vo, int *done)
{
    skerry_info *info = c->info;
    sk_nlp_report rep;
    skerry_status st;
    double tv = sk_planner_now(c->p);
    *done = 0;
    memset(&rep, 0, sizeof rep);
    memset(vo, 0, sizeof *vo);
    vo->why = "";
    if (sk_nlp_evaluate(o->nlp, o->prob.w0, &rep) == 0 &&
        sk_budget_would_fit(&c->budget, predict_verify(o), "step 3: verification")) {
        st = sk_plan_verify_solution(c, o->v, o->prob.w0, o->N, o->t_max, vo);
        info->verify_ms += sk_planner_ms_since(c->p, tv);
        if (st == SKERRY_E_NOMEM) return st;
    } else {
        vo->ok = 0;
    }
    info->max_defect = rep.max_defect;
    if (rep.max_defect > SK_VERIFY_DEFECT || !(rep.energy_J - rep.energy_J == 0.0)) vo->ok = 0;
    if (!vo->ok || (o->nres.status != SKERRY_OK && o->nres.status != SKERRY_W_BUDGET))
        return SKERRY_OK;
    st = fill_trajectory(c, o, o->prob.w0);
    if (st != SKERRY_OK) return st;
    info->verified = 1;
    info->min_clearance_m = vo->min_clearance_m;
    info->goal_error_m = vo->goal_error_m;
    info->energy_J = rep.energy_J;
    info->objective = rep.cost;
    info->ocp_ms = sk_planner_ms_since(c->p, o->t0);
    sk_plan_keep(c, o->prob.w0, o->N, o->S, o->t_max, &o->prob, o->nlp, &o->cor);
    *done = 1;
    return o->nres.status == SKERRY_OK ? SKERRY_OK : SKERRY_W_BUDGET;
}

/* 1 if the first sample is the requested start state within the node-gap bounds of
   the verification (verify.h: 0.5 m, 0.01 rad modulo 2 pi, 0.05 m/s, 0.005 rad/s):
   the deviation an autopilot corrects once. */
#define SK_START_GAP_M 0.5
#define SK_START_GAP_RAD 0.01
#define SK_START_GAP_MPS 0.05
#define SK_START_GAP_RADPS 0.005
static int starts_at_start(const sk_plan_ctx *c, const skerry_sample *q)
{
    const skerry_pose *a = c->start_pose;
    double dpsi = q->psi_rad - a->psi_rad;
    dpsi -= SK_TWO_PI * floor(dpsi / SK_TWO_PI + 0.5);
    return hypot(q->north_m - a->north_m, q->east_m - a->east_m) <= SK_START_GAP_M &&
           fabs(dpsi) <= SK_START_GAP_RAD && fabs(q->u_mps - a->u_mps) <= SK_START_GAP_MPS &&
           fabs(q->v_mps - a->v_mps) <= SK_START_GAP_MPS &&
           fabs(q->r_radps - a->r_radps) <= SK_START_GAP_RADPS;
}

/* Energy of samples: integral of |X u| + |N r| by the trapezoid rule, J. */
static double samples_energy(const skerry_sample *q, int n)
{
    double E = 0.0;
    int k;
    for (k = 1; k < n; k++) {
        double p0 = fabs(q[k - 1].X_N * q[k - 1].u_mps) + fabs(q[k - 1].N_Nm * q[k - 1].r_radps);
        double p1 = fabs(q[k].X_N * q[k].u_mps) + fabs(q[k].N_Nm * q[k].r_radps);
        E += 0.5 * (q[k].t_s - q[k - 1].t_s) * (p0 + p1);
    }
    return E;
}

/* Phase: the fallback. The warm start (not dynamically optimised: the check is of its
   poses, states and inputs at every RK4 substep point) if it starts at the start
   state, keeps the vessel's state and input bounds and the clearance, and has a
   finite energy; else no trajectory: SKERRY_E_VERIFY (or the budget's status) with
   the reason in info->fallback_text. */
static skerry_status ocp_fallback(sk_plan_ctx *c, sk_ocp *o, const sk_verify_out *vo)
{
    skerry_info *info = c->info;
    skerry_sample *wsmp;
    sk_verify_out vws;
    skerry_status st;
    double E, tv;
    int k;
    info->verified = 0;
    info->min_clearance_m = vo->min_clearance_m;
    info->goal_error_m = vo->goal_error_m;
    info->ocp_ms = sk_planner_ms_since(c->p, o->t0);
    if (!o->ws) {
        /* a warm replan has no warm start to fall back on (the caller plans afresh) */
        info->fallback_text = "a warm replan has no warm start to fall back on";
        if (c->budget.state != SK_BUDGET_RUNNING) return sk_plan_budget_status(c);
        return SKERRY_E_VERIFY;
    }
    if (!sk_budget_affords(&c->budget, predict_fallback(o), "step 3: warm-start check")) {
        info->fallback_text = "the budget left no time to check the warm start";
        return sk_plan_budget_status(c);
    }
    tv = sk_planner_now(c->p);
    wsmp = SK_NEW(&c->p->arena, skerry_sample, o->npts);
    if (!wsmp) return SKERRY_E_NOMEM;
    for (k = 0; k < o->npts; k++) {
        double x[SK_NLP_NX], XN[SK_NLP_NU], t = (double)k * o->h;
        if (k == o->npts - 1) t = o->ws->t_max_s;
        (void)sk_warmstart_sample(o->ws, t, x, XN);
        if (k == 0) memcpy(x, o->ws->x, sizeof x);   /* node 0: the start state as given */
        sk_plan_fill_sample(&wsmp[k], c->clock0_s + t, x, XN);
    }
    if (!starts_at_start(c, &wsmp[0])) {
        info->fallback_text = "the warm start does not start at the start state";
        info->verify_ms += sk_planner_ms_since(c->p, tv);
        return SKERRY_E_VERIFY;
    }
    E = samples_energy(wsmp, o->npts);
    if (!(E - E == 0.0)) {
        info->fallback_text = "the warm start's energy is not finite";
        info->verify_ms += sk_planner_ms_since(c->p, tv);
        return SKERRY_E_VERIFY;
    }
    memset(&vws, 0, sizeof vws);
    st = sk_plan_verify_samples(c, o->v, wsmp, o->npts, &vws);
    info->verify_ms += sk_planner_ms_since(c->p, tv);
    info->ocp_ms = sk_planner_ms_since(c->p, o->t0);
    if (st == SKERRY_E_NOMEM) return st;
    if (c->budget.state != SK_BUDGET_RUNNING) {
        info->fallback_text = "the budget ended the warm-start check";
        return sk_plan_budget_status(c);
    }
    if (!vws.ok) {
        info->fallback_text = vws.why && vws.why[0] ? vws.why
                              : "the warm start failed its check";
        return SKERRY_E_VERIFY;
    }
    c->res->trajectory = wsmp;
    c->res->n_trajectory = o->npts;
    info->min_clearance_m = vws.min_clearance_m;
    info->goal_error_m = vws.goal_error_m;
    info->energy_J = E;
    if (o->nlp) {
        sk_nlp_report rep;
        memset(&rep, 0, sizeof rep);
        (void)sk_nlp_evaluate(o->nlp, o->w_ws, &rep);
        info->objective = rep.cost;
        info->max_defect = rep.max_defect;
    }
    return SKERRY_W_WARMSTART_ONLY;
}

skerry_status sk_plan_step3(sk_plan_ctx *c)
{
    const struct skerry_nlp_backend *be = sk_plan_backend(c->s);
    sk_ocp o;
    sk_verify_out vo;
    skerry_status st;
    int done;

    if (!be || !be->solve) return SKERRY_E_BACKEND;
    memset(&o, 0, sizeof o);
    o.t0 = sk_planner_now(c->p);
    o.v = c->vessel;
    if (c->tail_x) {
        o.ws = NULL;
        o.xg = c->tail_x; o.ug = c->tail_u;
        o.N = c->tail_N;
        o.t_max = c->tail_t_max_s;
    } else {
        o.ws = c->ws;
        o.xg = c->ws->x; o.ug = c->ws->XN;
        o.N = c->ws->N;
        o.t_max = c->ws->t_max_s;
    }
    if (o.N < 1) return SKERRY_E_INTERNAL;
    memset(&vo, 0, sizeof vo);
    vo.min_clearance_m = -1.0;
    vo.goal_error_m = -1.0;
    vo.why = "";
    st = ocp_grid(c, &o);
    if (st != SKERRY_OK) return st;

    /* the solver's way only if it can reach one iteration and its verification with
       the fallback's cost still in reserve; else straight to the fallback */
    if (sk_budget_would_fit(&c->budget, predict_solve_start(c, &o) + predict_verify(&o) +
                                            predict_fallback(&o),
                            "step 3: NLP and solver")) {
        st = ocp_corridors(c, &o);
        if (st != SKERRY_OK) return st;
        if (sk_budget_check(&c->budget, "step 3: corridors")) return sk_plan_budget_status(c);
        st = ocp_nlp(c, &o);
        if (st != SKERRY_OK) return st;
        if (sk_budget_check(&c->budget, "step 3: NLP set-up")) return sk_plan_budget_status(c);
        if (c->s->project_warmstart &&
            sk_budget_would_fit(&c->budget, SK_COST_SAFETY * SK_COST_PROJECT_S * o.N +
                                                predict_verify(&o) + predict_fallback(&o),
                                "step 3: projection")) {
            st = ocp_project(c, &o, sk_plan_projector());
            if (st != SKERRY_OK) return st;
        }
        if (sk_budget_check(&c->budget, "step 3: projection")) return sk_plan_budget_status(c);
        st = ocp_solve(c, &o, be, predict_verify(&o) + predict_fallback(&o));
        if (st != SKERRY_OK) return st;
        st = ocp_accept(c, &o, &vo, &done);
        if (done || st != SKERRY_OK) return st;
    }
    return ocp_fallback(c, &o, &vo);
}
