/* Step 3 of a plan call: the optimal control problem on the warm start's shooting
   grid, in phases:

     corridors   land halfspaces at every node and RK4 substep point of the warm start
     NLP         the multiple-shooting problem (warm start or straight-line guess)
     projection  Gauss-Newton projection of the guess onto the dynamics (host only)
     back end    the settings' NLP back end (default Ipopt on the host)
     accept      the solver's point if it passes verification
     fallback    else the warm start if its poses keep the clearance

   The corridors add SK_CORRIDOR_MARGIN_M to c_eff for what happens between
   constrained points and for the difference between the NLP's RK4 and the fine
   simulation of the verification. */
#include "planner_steps.h"
#include "vessel.h"
#include "corridor.h"
#include "nlp.h"
#ifndef SKERRY_NO_HOST
#include "project.h"   /* host only: SuiteSparse AMD + LDL */
#endif
#include <string.h>

#define SK_CORRIDOR_MARGIN_M 1.0    /* extra corridor shrink, m */
#define SK_CORRIDOR_TRUST_M 300.0   /* trust box half side around each warm-start point */
#define SK_CORRIDOR_MAX_HS 6        /* land halfspaces per constrained point */
#define SK_VERIFY_DEFECT 1e-3       /* max NLP defect accepted (any component) */
#define SK_NLP_TOL 1e-6             /* back end tolerance */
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

/* Phase: corridors at every node and RK4 substep point of the warm start (or of a
   replan's tail, each interval simulated from its node with its input). */
static skerry_status ocp_corridors(sk_plan_ctx *c, sk_ocp *o)
{
    skerry_planner *p = c->p;
    const sk_warmstart *ws = o->ws;
    sk_vec2 *pts;
    int k, j, N = o->N, S;

    S = o->S = sk_nlp_default_substeps(o->t_max, N);
    if ((long)N * S > (long)SK_SUBSTEPS_PER_INTERVAL_BUDGET * p->lim.max_intervals) {
        sk_plan_set_limit(c->info, "max_intervals");
        return SKERRY_E_CAPACITY;
    }
    o->npts = N * S + 1;
    o->h = o->t_max / ((double)N * (double)S);
    pts = SK_NEW(&p->arena, sk_vec2, o->npts);
    if (!pts) return SKERRY_E_NOMEM;
    if (!ws) sk_nlp_guess_points(o->v, o->xg, o->ug, N, S, o->t_max, pts);
    else
        for (k = 0; k < N; k++)
            for (j = 0; j < S; j++) {
                double x[6], XN[2];
                (void)sk_warmstart_sample(ws, ((double)k * S + j) * o->h, x, XN);
                pts[k * S + j] = sk_v2(x[0], x[1]);
            }
    pts[N * S] = c->goal;
    memset(&o->cor, 0, sizeof o->cor);
    /* the nodes (every S-th point) keep the trust box: the NLP makes its sides bounds */
    {
        skerry_status st = sk_corridor_build_ex(&o->cor, &p->ix, pts, o->npts,
                                                c->c_eff + SK_CORRIDOR_MARGIN_M,
                                                SK_CORRIDOR_TRUST_M, SK_CORRIDOR_MAX_HS, S,
                                                &p->arena);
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
    double *xg = SK_NEW(&p->arena, double, 6 * ((size_t)N + 1));
    double *ug = SK_NEW(&p->arena, double, 2 * (size_t)N);
    if (!xg || !ug) return SKERRY_E_NOMEM;
    sk_nlp_straight_guess(&o->su, xg, ug);
    for (k = 0; k <= N; k++) {
        memcpy(prob->w0 + SK_NLP_XI(k), xg + 6 * k, 6 * sizeof *xg);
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

#ifndef SKERRY_NO_HOST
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
#endif

/* Phase: Gauss-Newton projection of the guess onto the dynamics (host only; without
   progress the solver starts from the unprojected guess). */
static skerry_status ocp_project(sk_plan_ctx *c, sk_ocp *o)
{
#ifndef SKERRY_NO_HOST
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
    if (p->has_port && p->port.now_s) { po.now_s = p->port.now_s; po.now_ctx = p->port.ctx; }
    memcpy(wsave, prob->w0, (size_t)prob->n * sizeof *wsave);
    memset(&pr, 0, sizeof pr);
    st = sk_project_run(&pb, &po, prob->w0, &p->arena, &pr);
    sk_arena_reset(&p->arena, mark);
    c->info->project_iterations = pr.iterations;
    c->info->project_ms = pr.ms;
    if (st == SKERRY_E_NOMEM) return st;
    if (st != SKERRY_OK && !(pr.c_inf < pr.c_inf_initial)) {
        /* no progress: start the solver from the guess itself */
        memcpy(prob->w0, wsave, (size_t)prob->n * sizeof *wsave);
    }
#else
    (void)c; (void)o;
#endif
    return SKERRY_OK;
}

/* Phase: the back end from prob.w0, within what is left of the call's budget.
   Out of memory (its heap) stops the call; a back end that rejected the problem or
   could not set up (SKERRY_E_ARG, or SKERRY_E_BACKEND before any iteration with
   raw_status 0) is SKERRY_E_BACKEND; every other outcome (converged, budget or
   iteration cap, solver failure) is SKERRY_OK here and goes through the
   verification and the fallback rules. */
static skerry_status ocp_solve(sk_plan_ctx *c, sk_ocp *o,
                               const struct skerry_nlp_backend *be)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    skerry_nlp_options opt;
    skerry_status st;
    double budget_left;

    memset(&opt, 0, sizeof opt);
    opt.max_iter = s->ipopt_max_iter;
    opt.tol = SK_NLP_TOL;
    if (s->budget_s > 0.0 && p->has_port && p->port.now_s) {
        budget_left = s->budget_s - (sk_planner_now(p) - c->t0);
        opt.budget_s = budget_left > 1e-3 ? budget_left : 1e-3;
    }
    opt.print_level = s->verbose > 0 ? s->verbose : 0;
    opt.lbfgs = s->lbfgs;
    if (c->tail_x) opt.extra_options = SK_WARM_REPLAN_OPTIONS;
    memset(&o->nres, 0, sizeof o->nres);
    sk_nlp_reset_timer(o->nlp);
    st = be->solve(be->ctx, &o->prob, &opt, &o->nres);
    info->iterations = o->nres.iterations;
    info->solver_status = o->nres.raw_status;
    info->solver_status_text = o->nres.text ? o->nres.text : "";
    info->callback_ms = sk_nlp_callback_s(o->nlp) * 1e3;
    info->ocp_ms = sk_planner_ms_since(p, o->t0);
    if (st == SKERRY_E_NOMEM) return st;
    if (st == SKERRY_E_ARG ||
        (st == SKERRY_E_BACKEND && o->nres.iterations == 0 && o->nres.raw_status == 0))
        return SKERRY_E_BACKEND;
    return SKERRY_OK;
}

/* The returned trajectory: every RK4 substep point of the solution's intervals
   (N*S + 1 samples), simulated from each node with its interval's input. */
static skerry_status fill_trajectory(sk_plan_ctx *c, const sk_ocp *o, const double *w)
{
    skerry_sample *out;
    int N = o->N, S = o->S;
    double t_max = o->t_max, h = t_max / ((double)N * (double)S), x[6], t0 = c->clock0_s;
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
    *done = 0;
    memset(&rep, 0, sizeof rep);
    memset(vo, 0, sizeof *vo);
    if (sk_nlp_evaluate(o->nlp, o->prob.w0, &rep) == 0) {
        st = sk_plan_verify_solution(c, o->v, o->prob.w0, o->N, o->t_max, vo);
        if (st == SKERRY_E_NOMEM) return st;
    } else {
        vo->ok = 0;
    }
    info->max_defect = rep.max_defect;
    if (rep.max_defect > SK_VERIFY_DEFECT) vo->ok = 0;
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

/* Phase: the fallback. The warm start, if it keeps the clearance (it is not
   dynamically feasible: the check is geometric, on the warm-start poses at every
   RK4 substep point); else SKERRY_E_VERIFY with the solver point's verification. */
static skerry_status ocp_fallback(sk_plan_ctx *c, sk_ocp *o, const sk_verify_out *vo)
{
    skerry_info *info = c->info;
    skerry_sample *wsmp;
    sk_verify_out vws;
    sk_nlp_report rep;
    skerry_status st;
    int k;
    if (!o->ws) {
        /* a warm replan has no warm start to fall back on (the caller plans afresh) */
        info->ocp_ms = sk_planner_ms_since(c->p, o->t0);
        info->verified = 0;
        info->min_clearance_m = vo->min_clearance_m;
        info->goal_error_m = vo->goal_error_m;
        return SKERRY_E_VERIFY;
    }
    wsmp = SK_NEW(&c->p->arena, skerry_sample, o->npts);
    if (!wsmp) return SKERRY_E_NOMEM;
    for (k = 0; k < o->npts; k++) {
        double x[6], XN[2], t = (double)k * o->h;
        if (k == o->npts - 1) t = o->ws->t_max_s;
        (void)sk_warmstart_sample(o->ws, t, x, XN);
        if (k == 0) memcpy(x, o->ws->x, sizeof x);   /* node 0: the start state as given */
        sk_plan_fill_sample(&wsmp[k], c->clock0_s + t, x, XN);
    }
    memset(&vws, 0, sizeof vws);
    st = sk_plan_verify_samples(c, o->v, wsmp, o->npts, &vws);
    if (st == SKERRY_E_NOMEM) return st;
    memset(&rep, 0, sizeof rep);
    (void)sk_nlp_evaluate(o->nlp, o->w_ws, &rep);
    info->ocp_ms = sk_planner_ms_since(c->p, o->t0);
    info->verified = 0;
    if (vws.ok) {
        c->res->trajectory = wsmp;
        c->res->n_trajectory = o->npts;
        info->min_clearance_m = vws.min_clearance_m;
        info->goal_error_m = vws.goal_error_m;
        info->energy_J = rep.energy_J;
        info->objective = rep.cost;
        info->max_defect = rep.max_defect;
        return SKERRY_W_WARMSTART_ONLY;
    }
    info->min_clearance_m = vo->min_clearance_m;
    info->goal_error_m = vo->goal_error_m;
    return SKERRY_E_VERIFY;
}

skerry_status sk_plan_step3(sk_plan_ctx *c)
{
    const struct skerry_nlp_backend *be = c->s->backend;
    sk_ocp o;
    sk_verify_out vo;
    skerry_status st;
    int done;

#ifndef SKERRY_NO_HOST
    if (!be) be = skerry_nlp_backend_ipopt();
#endif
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

    st = ocp_corridors(c, &o);
    if (st != SKERRY_OK) return st;
    st = ocp_nlp(c, &o);
    if (st != SKERRY_OK) return st;
    if (c->s->project_warmstart) {
        st = ocp_project(c, &o);
        if (st != SKERRY_OK) return st;
    }
    st = ocp_solve(c, &o, be);
    if (st != SKERRY_OK) return st;
    st = ocp_accept(c, &o, &vo, &done);
    if (done || st != SKERRY_OK) return st;
    return ocp_fallback(c, &o, &vo);
}
