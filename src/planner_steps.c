/* The planner, part 4: steps 2 and 3 of a plan call.

   Clearance: settings.clearance_m is the clearance between the HULL FOOTPRINT and
   land. The reference point (body origin) is kept c_eff = clearance_m + r_hull away,
   r_hull = half the footprint diagonal (the disc of that radius holds the footprint),
   in every geometric step (start/goal check, roadmap, refinement, warm-start arcs);
   the step-3 corridors add SK_CORRIDOR_MARGIN_M on top for what happens between
   constrained points and for the difference between the NLP's RK4 and the fine
   simulation of the verification. */
#include "planner_steps.h"
#include "refine.h"
#include "warmstart.h"
#include "vessel.h"
#include "corridor.h"
#include "nlp.h"
#ifndef SKERRY_NO_HOST
#include "project.h"   /* host only: SuiteSparse AMD + LDL */
#include "verify.h"    /* host only: libccd */
#endif
#include <math.h>
#include <string.h>

#define SK_CORRIDOR_MARGIN_M 1.0    /* extra corridor shrink, m */
#define SK_CORRIDOR_TRUST_M 300.0   /* trust box half side around each warm-start point */
#define SK_CORRIDOR_MAX_HS 6        /* land halfspaces per constrained point */
#define SK_DT_NOM_S 5.0             /* default shooting interval */
#define SK_VERIFY_DT_S 0.05         /* fine simulation step of the verification */
#define SK_VERIFY_TOL_M 0.05        /* clearance tolerance of the verification */
#define SK_VERIFY_GOAL_M 1.0        /* goal position error accepted */
#define SK_VERIFY_DEFECT 1e-3       /* max NLP defect accepted (any component) */
#define SK_NLP_TOL 1e-6             /* back end tolerance */

static double ms_since(const skerry_planner *p, double t0)
{
    return (sk_planner_now(p) - t0) * 1e3;
}

/* step-2 state handed to step 3 */
typedef struct sk_step2 {
    skerry_vessel_params *vessel;  /* = ctx vessel */
    double c_eff, r_hull;          /* = ctx c_eff, r_hull */
    sk_warmstart ws;
} sk_step2;

double sk_plan_hull_radius(const skerry_vessel_params *v)
{
    return 0.5 * sqrt(v->length_m * v->length_m + v->beam_m * v->beam_m);
}

skerry_status sk_plan_vessel(sk_plan_ctx *c, skerry_vessel_params **out)
{
    skerry_vessel_params *v = SK_NEW(&c->p->arena, skerry_vessel_params, 1);
    if (!v) return SKERRY_E_NOMEM;
    if (c->s->vessel) *v = *c->s->vessel->params;
    else skerry_vessel_telemetron(v);
    if (sk_vessel_prepare(v) != 0) return SKERRY_E_ARG;
    if (!(v->length_m >= 0.0) || !(v->beam_m >= 0.0) || !(v->u_max_mps > 0.0) ||
        !(v->r_max_radps > 0.0) || !(v->X_max_N > 0.0))
        return SKERRY_E_ARG;
    *out = v;
    return SKERRY_OK;
}

static void fill_sample(skerry_sample *o, double t, const double x[6], const double XN[2])
{
    o->t_s = t;
    o->north_m = x[0]; o->east_m = x[1]; o->psi_rad = x[2];
    o->u_mps = x[3]; o->v_mps = x[4]; o->r_radps = x[5];
    o->X_N = XN[0]; o->N_Nm = XN[1];
}

/* Interval cap of the step-2 warm-start grid (and so of step 3): max_intervals when it
   is > 0; with max_intervals = 0 (steps 1-2 only) max_path. The memory formula gives
   each waypoint SK_MEM_PER_WAYPOINT = 320 B, and the refinement needs far less per
   point than that; a warm-start interval costs about 80 B of grid (t, x, XN, J) plus
   72 B of public sample, so max_path intervals fit the waypoint allowance (measured
   in tests/test_planner.c: a route of exactly max_path intervals plans in a pool of
   skerry_memsize()). *name gets the limit to report. */
int sk_plan_ws_cap(const skerry_limits *lim, const char **name)
{
    if (lim->max_intervals > 0) { *name = "max_intervals"; return lim->max_intervals; }
    *name = "max_path";
    return lim->max_path;
}

/* ---- step 2 ------------------------------------------------------------------- */
skerry_status sk_plan_step2(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    sk_step2 *st2;
    sk_refine_params rp;
    sk_refine_result rr;
    sk_ws_params wp;
    skerry_status st;
    skerry_point *outp;
    skerry_sample *smp;
    double t0 = sk_planner_now(p), t_est;
    const char *lim_name = "max_intervals";
    int i, cap;

    st2 = SK_NEWZ(&p->arena, sk_step2, 1);
    if (!st2) return SKERRY_E_NOMEM;
    c->step2 = st2;
    st2->vessel = c->vessel;
    st2->r_hull = c->r_hull;
    st2->c_eff = c->c_eff;

    /* 2a refinement */
    sk_refine_params_default(&rp, st2->c_eff);
    rp.max_points = p->lim.max_path;
    memset(&rr, 0, sizeof rr);
    st = sk_refine(c->path, c->npath, &p->ix, &rp, &p->arena, &rr);
    if (st == SKERRY_E_INTERNAL && rr.pt && rr.n >= 2) {
        /* pass cap hit: the path is valid and clear, only not fully shortened */
        sk_planner_log(p, SKERRY_LOG_WARN, "refinement hit its pass cap; path kept as is");
        st = SKERRY_OK;
    }
    if (st == SKERRY_E_CAPACITY) { sk_plan_set_limit(info, "max_path"); return st; }
    if (st != SKERRY_OK) return st;
    c->refined = rr.pt;
    c->nrefined = rr.n;
    info->refined_length_m = rr.length_m;
    outp = SK_NEW(&p->arena, skerry_point, rr.n);
    if (!outp) return SKERRY_E_NOMEM;
    for (i = 0; i < rr.n; i++) { outp[i].north_m = rr.pt[i].x; outp[i].east_m = rr.pt[i].y; }
    c->res->refined_path = outp;
    c->res->n_refined_path = rr.n;

    /* 2b warm start on the shooting grid */
    sk_ws_params_default(&wp, st2->vessel, st2->c_eff);
    wp.t_max_s = s->t_max_s > 0.0 ? s->t_max_s : 0.0;
    wp.u_nom_mps = s->u_nom_mps;
    wp.dt_nom_s = SK_DT_NOM_S;
    wp.K_e = s->K_e;
    wp.K_t_W = s->K_t_W;
    wp.sigma_r_rad = s->sigma_r_rad;
    wp.u0_mps = c->start_pose->u_mps;
    wp.psi0_set = 1;
    wp.psi0_rad = c->start_pose->psi_rad;
    /* interval cap of the warm-start grid: max_intervals, or with max_intervals = 0
       (steps 1-2 only) max_path, whose per-waypoint allowance of the memory formula
       also pays for the step-2 grid (sk_plan_ws_cap) */
    cap = sk_plan_ws_cap(&p->lim, &lim_name);
    if (s->intervals > 0) {
        if (s->intervals > cap) { sk_plan_set_limit(info, lim_name); return SKERRY_E_CAPACITY; }
        wp.N = s->intervals;
    } else {
        /* default about 5 s per interval, capped: the arcs only shorten the path, so
           t_max <= t_est and round(t_max / dt) <= cap */
        t_est = s->t_max_s > 0.0 ? s->t_max_s : rr.length_m / s->u_nom_mps;
        wp.N = 0;
        if (t_est / SK_DT_NOM_S > (double)cap) wp.dt_nom_s = t_est / (double)cap;
    }
    st = sk_warmstart_build(rr.pt, rr.n, &p->ix, &wp, &p->arena, &st2->ws);
    if (st != SKERRY_OK) return st;
    if (st2->ws.N > cap) { sk_plan_set_limit(info, lim_name); return SKERRY_E_CAPACITY; }
    info->warmstart_cost = st2->ws.cost;
    info->t_max_s = st2->ws.t_max_s;
    info->intervals = st2->ws.N;
    smp = SK_NEW(&p->arena, skerry_sample, (size_t)st2->ws.N + 1);
    if (!smp) return SKERRY_E_NOMEM;
    for (i = 0; i <= st2->ws.N; i++)
        fill_sample(&smp[i], st2->ws.t[i], st2->ws.x + 6 * i, st2->ws.XN + 2 * i);
    c->res->warmstart = smp;
    c->res->n_warmstart = st2->ws.N + 1;
    info->refine_ms = ms_since(p, t0);
    return SKERRY_OK;
}

/* ---- verification (portable, conservative) --------------------------------------
   Simulates the inputs u_k from the start state with RK4 steps of at most
   SK_VERIFY_DT_S and bounds the clearance of the hull from below by the disc of
   radius r_hull: clearance >= d(p) - r_hull - ds/2 along each step of length ds
   (every point of a step lies within ds/2 of one of its ends, arc sagitta included
   for the tiny steps used). Points must be in water. */
typedef struct sk_verify_out {
    int ok;
    double min_clearance_m, goal_error_m, energy_J;
} sk_verify_out;

#ifdef SKERRY_NO_HOST
static void verify_inputs(sk_plan_ctx *c, const skerry_vessel_params *v, double r_hull,
                          const double *w, int N, double t_max, sk_verify_out *vo)
{
    skerry_planner *p = c->p;
    double dt = t_max / (double)N, x[6], xp[6], dmin = 1e300, E = 0.0, h, clr;
    int k, j, m;
    sk_vec2 q, qp;
    x[0] = c->start_pose->north_m; x[1] = c->start_pose->east_m; x[2] = c->start_pose->psi_rad;
    x[3] = c->start_pose->u_mps; x[4] = c->start_pose->v_mps; x[5] = c->start_pose->r_radps;
    m = (int)ceil(dt / SK_VERIFY_DT_S);
    if (m < 1) m = 1;
    h = dt / (double)m;
    vo->ok = 1;
    q = sk_v2(x[0], x[1]);
    if (!sk_map_in_water(&p->map, q)) vo->ok = 0;
    for (k = 0; k < N; k++) {
        const double *XN = w + SK_NLP_UI(k);
        for (j = 0; j < m; j++) {
            double P0 = fabs(XN[0] * x[3]) + fabs(XN[1] * x[5]), P1, d, ds;
            memcpy(xp, x, sizeof x);
            sk_vessel_rk4(v, x, XN, h, 1, x);
            if (!(x[0] == x[0]) || !(x[1] == x[1])) { vo->ok = 0; vo->min_clearance_m = -1.0; return; }
            P1 = fabs(XN[0] * x[3]) + fabs(XN[1] * x[5]);
            E += 0.5 * h * (P0 + P1);
            qp = sk_v2(xp[0], xp[1]);
            q = sk_v2(x[0], x[1]);
            ds = sk_v2_dist(q, qp);
            if (!sk_map_in_water(&p->map, q)) vo->ok = 0;
            d = sk_edge_index_point_dist(&p->ix, q, c->s->clearance_m + r_hull + 10.0);
            clr = d - r_hull - 0.5 * ds;
            if (clr < dmin) dmin = clr;
        }
    }
    vo->min_clearance_m = dmin;
    vo->goal_error_m = sk_v2_dist(sk_v2(x[0], x[1]), c->goal);
    vo->energy_J = E;
    if (dmin < c->s->clearance_m - SK_VERIFY_TOL_M) vo->ok = 0;
    if (vo->goal_error_m > SK_VERIFY_GOAL_M) vo->ok = 0;
}
#endif

#ifdef SKERRY_NO_HOST
/* Portable geometric check of poses (warm-start fallback): disc bound at each sample;
   in between, the warm start's arcs keep c_eff by construction. */
static void check_samples_disc(sk_plan_ctx *c, double r_hull, const skerry_sample *smp,
                               int n, sk_verify_out *vo)
{
    int k;
    vo->ok = 1;
    vo->min_clearance_m = 1e300;
    for (k = 0; k < n; k++) {
        sk_vec2 q = sk_v2(smp[k].north_m, smp[k].east_m);
        double d = sk_edge_index_point_dist(&c->p->ix, q, c->s->clearance_m + r_hull + 10.0);
        if (!sk_map_in_water(&c->p->map, q)) vo->ok = 0;
        if (d - r_hull < vo->min_clearance_m) vo->min_clearance_m = d - r_hull;
    }
    vo->goal_error_m = n > 0 ? sk_v2_dist(sk_v2(smp[n - 1].north_m, smp[n - 1].east_m), c->goal) : -1.0;
    if (vo->min_clearance_m < c->s->clearance_m - SK_VERIFY_TOL_M) vo->ok = 0;
}
#endif

/* Verification of the solver's inputs: host builds use src/verify.c (fine RK4 +
   analytic footprint distance + swept libccd tests); bare-metal builds the portable
   conservative disc check above. */
static skerry_status verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     double r_hull, const double *w, int N, double t_max,
                                     sk_verify_out *vo)
{
#ifndef SKERRY_NO_HOST
    skerry_planner *p = c->p;
    size_t mark = sk_arena_mark(&p->arena);
    double *u = SK_NEW(&p->arena, double, 2 * (size_t)N);
    double *xn = SK_NEW(&p->arena, double, 6 * ((size_t)N + 1));
    double x0[6], goal[2];
    sk_verify_report vr;
    skerry_status st;
    int k;
    (void)r_hull;
    if (!u || !xn) { sk_arena_reset(&p->arena, mark); return SKERRY_E_NOMEM; }
    for (k = 0; k < N; k++) { u[2 * k] = w[SK_NLP_UI(k)]; u[2 * k + 1] = w[SK_NLP_UI(k) + 1]; }
    for (k = 0; k <= N; k++) memcpy(xn + 6 * k, w + SK_NLP_XI(k), 6 * sizeof *xn);
    x0[0] = c->start_pose->north_m; x0[1] = c->start_pose->east_m; x0[2] = w[SK_NLP_XI(0) + 2];
    x0[3] = c->start_pose->u_mps; x0[4] = c->start_pose->v_mps; x0[5] = c->start_pose->r_radps;
    goal[0] = c->goal.x; goal[1] = c->goal.y;
    memset(&vr, 0, sizeof vr);
    st = sk_verify_run(v, &p->ix, x0, u, N, t_max, xn, goal, c->s->clearance_m, NULL,
                       &p->arena, &vr, NULL);
    sk_arena_reset(&p->arena, mark);
    vo->ok = st == SKERRY_OK && vr.verified;
    vo->min_clearance_m = vr.min_clearance_m;
    vo->goal_error_m = vr.goal_error_m;
    return st == SKERRY_E_NOMEM ? st : SKERRY_OK;
#else
    verify_inputs(c, v, r_hull, w, N, t_max, vo);
    return SKERRY_OK;
#endif
}

static skerry_status verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                    double r_hull, const skerry_sample *smp, int n,
                                    sk_verify_out *vo)
{
#ifndef SKERRY_NO_HOST
    skerry_planner *p = c->p;
    sk_verify_report vr;
    skerry_status st;
    double goal[2];
    (void)r_hull;
    goal[0] = c->goal.x; goal[1] = c->goal.y;
    memset(&vr, 0, sizeof vr);
    st = sk_verify_samples(v, &p->ix, smp, n, goal, c->s->clearance_m, NULL, &p->arena, &vr);
    vo->ok = st == SKERRY_OK && vr.clearance_ok && vr.swept_hits == 0 && vr.in_water;
    vo->min_clearance_m = vr.min_clearance_m;
    vo->goal_error_m = vr.goal_error_m;
    return st == SKERRY_E_NOMEM ? st : SKERRY_OK;
#else
    (void)v;
    check_samples_disc(c, r_hull, smp, n, vo);
    return SKERRY_OK;
#endif
}

/* ---- step 3 ----------------------------------------------------------------------- */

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

#endif

/* The returned trajectory: every RK4 substep point of the solution's intervals
   (N*S + 1 samples), simulated from each node with its interval's input. */
static skerry_status fill_trajectory(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const double *w, int N, int S, double t_max)
{
    skerry_sample *o;
    double h = t_max / ((double)N * (double)S), x[6];
    int k, j, n = 0;
    o = SK_NEW(&c->p->arena, skerry_sample, (size_t)N * (size_t)S + 1);
    if (!o) return SKERRY_E_NOMEM;
    for (k = 0; k < N; k++) {
        const double *XN = w + SK_NLP_UI(k);
        memcpy(x, w + SK_NLP_XI(k), sizeof x);
        for (j = 0; j < S; j++) {
            fill_sample(&o[n], ((double)k * S + j) * h, x, XN);
            n++;
            sk_vessel_rk4(v, x, XN, h, 1, x);
        }
    }
    fill_sample(&o[n], t_max, w + SK_NLP_XI(N), w + SK_NLP_UI(N - 1));
    n++;
    c->res->trajectory = o;
    c->res->n_trajectory = n;
    return SKERRY_OK;
}


skerry_status sk_plan_step3(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    const skerry_settings *s = c->s;
    skerry_info *info = c->info;
    sk_step2 *st2 = (sk_step2 *)c->step2;
    sk_warmstart *ws = &st2->ws;
    const skerry_vessel_params *v = st2->vessel;
    const struct skerry_nlp_backend *be = s->backend;
    sk_nlp_setup su;
    sk_corridor cor;
    sk_nlp *nlp = NULL;
    skerry_nlp_problem prob;
    skerry_nlp_options opt;
    skerry_nlp_result nres;
    sk_nlp_report rep;
    sk_verify_out vo, vws;
    skerry_status st;
    sk_vec2 *pts;
    skerry_sample *wsmp;
    double *w_ws, t0 = sk_planner_now(p), h, budget_left = 0.0;
    int N = ws->N, S, npts, k, j;

#ifndef SKERRY_NO_HOST
    if (!be) be = skerry_nlp_backend_ipopt();
#endif
    if (!be || !be->solve) return SKERRY_E_BACKEND;
    if (N < 1) return SKERRY_E_INTERNAL;

    /* corridors at every node and RK4 substep point of the warm start */
    S = sk_nlp_default_substeps(ws->t_max_s, N);
    if ((long)N * S > (long)SK_SUBSTEPS_PER_INTERVAL_BUDGET * p->lim.max_intervals) {
        sk_plan_set_limit(info, "max_intervals");
        return SKERRY_E_CAPACITY;
    }
    npts = N * S + 1;
    h = ws->t_max_s / ((double)N * (double)S);
    pts = SK_NEW(&p->arena, sk_vec2, npts);
    if (!pts) return SKERRY_E_NOMEM;
    for (k = 0; k < N; k++)
        for (j = 0; j < S; j++) {
            double x[6], XN[2];
            (void)sk_warmstart_sample(ws, ((double)k * S + j) * h, x, XN);
            pts[k * S + j] = sk_v2(x[0], x[1]);
        }
    pts[N * S] = c->goal;
    memset(&cor, 0, sizeof cor);
    st = sk_corridor_build(&cor, &p->ix, pts, npts, st2->c_eff + SK_CORRIDOR_MARGIN_M,
                           SK_CORRIDOR_TRUST_M, SK_CORRIDOR_MAX_HS, &p->arena);
    if (st != SKERRY_OK) return st;

    /* the NLP */
    sk_nlp_setup_default(&su);
    su.vessel = v;
    su.x_start[0] = c->start_pose->north_m; su.x_start[1] = c->start_pose->east_m;
    su.x_start[2] = ws->x[2];   /* the warm start's unwrapped start heading */
    su.x_start[3] = c->start_pose->u_mps; su.x_start[4] = c->start_pose->v_mps;
    su.x_start[5] = c->start_pose->r_radps;
    su.goal_north_m = c->goal.x; su.goal_east_m = c->goal.y;
    su.goal_heading_set = s->goal_heading_set;
    su.goal_psi_rad = c->goal_pose->psi_rad;
    su.t_max_s = ws->t_max_s;
    su.N = N;
    su.substeps = S;
    su.corridor = &cor;
    su.x_guess = ws->x;
    su.u_guess = ws->XN;         /* rows 0..N-1 are the interval inputs */
    su.weights.K_e = s->K_e;
    su.weights.K_t_W = s->K_t_W;
    su.weights.sigma_r_rad = s->sigma_r_rad;
    if (p->has_port && p->port.now_s) { su.now_s = p->port.now_s; su.clock_ctx = p->port.ctx; }
    memset(&prob, 0, sizeof prob);
    st = sk_nlp_build(&su, &p->arena, &nlp, &prob);
    if (st != SKERRY_OK) return st;
    if (sk_nlp_substeps(nlp) != S) return SKERRY_E_INTERNAL;
    w_ws = SK_NEW(&p->arena, double, prob.n);
    if (!w_ws) return SKERRY_E_NOMEM;
    memcpy(w_ws, prob.w0, (size_t)prob.n * sizeof *w_ws);
    if (s->initial_guess == 1) {
        /* the naive straight-line guess in place of the warm start (same NLP: the
           corridors above stay those of the warm start); w_ws keeps the warm start
           for the fallback */
        size_t mk = sk_arena_mark(&p->arena);
        double *xg = SK_NEW(&p->arena, double, 6 * ((size_t)N + 1));
        double *ug = SK_NEW(&p->arena, double, 2 * (size_t)N);
        if (!xg || !ug) return SKERRY_E_NOMEM;
        sk_nlp_straight_guess(&su, xg, ug);
        for (k = 0; k <= N; k++) {
            memcpy(prob.w0 + SK_NLP_XI(k), xg + 6 * k, 6 * sizeof *xg);
            if (k < N) { prob.w0[SK_NLP_UI(k)] = ug[2 * k]; prob.w0[SK_NLP_UI(k) + 1] = ug[2 * k + 1]; }
        }
        for (k = 0; k < prob.n; k++)   /* fixed variables keep their fixed values */
            if (prob.w_l[k] == prob.w_u[k]) prob.w0[k] = prob.w_l[k];
        sk_arena_reset(&p->arena, mk);
    }

#ifndef SKERRY_NO_HOST
    /* Gauss-Newton projection of the warm start onto the dynamics */
    if (s->project_warmstart) {
        sk_project_problem pb;
        sk_project_options po;
        sk_project_report pr;
        proj_ctx pc;
        double *wt, *wsave;
        int *irow, *jcol, nnz = sk_nlp_dyn_nnz(nlp);
        size_t mark;
        irow = SK_NEW(&p->arena, int, nnz);
        jcol = SK_NEW(&p->arena, int, nnz);
        wt = SK_NEW(&p->arena, double, prob.n);
        wsave = SK_NEW(&p->arena, double, prob.n);
        if (!irow || !jcol || !wt || !wsave) return SKERRY_E_NOMEM;
        mark = sk_arena_mark(&p->arena);
        sk_nlp_dyn_structure(nlp, irow, jcol);
        pc.nlp = nlp; pc.irow = irow; pc.jcol = jcol; pc.nnz = nnz;
        /* weights of the min-norm step: 1 m of position ~ 0.1 rad ~ 0.5 m/s ~
           0.01 rad/s ~ 100 N ~ 50 N m */
        for (k = 0; k <= N; k++) {
            double *x = wt + SK_NLP_XI(k);
            x[0] = 1.0; x[1] = 1.0; x[2] = 10.0; x[3] = 2.0; x[4] = 2.0; x[5] = 100.0;
            if (k < N) { wt[SK_NLP_UI(k)] = 0.01; wt[SK_NLP_UI(k) + 1] = 0.02; }
        }
        memset(&pb, 0, sizeof pb);
        pb.n = prob.n; pb.m = sk_nlp_dyn_m(nlp); pb.nnz_jac = nnz; pb.ctx = &pc;
        pb.c = proj_c; pb.jac = proj_jac; pb.w_l = prob.w_l; pb.w_u = prob.w_u;
        pb.weight = wt;
        sk_project_options_default(&po);
        if (p->has_port && p->port.now_s) { po.now_s = p->port.now_s; po.now_ctx = p->port.ctx; }
        memcpy(wsave, prob.w0, (size_t)prob.n * sizeof *wsave);
        memset(&pr, 0, sizeof pr);
        st = sk_project_run(&pb, &po, prob.w0, &p->arena, &pr);
        sk_arena_reset(&p->arena, mark);
        info->project_iterations = pr.iterations;
        info->project_ms = pr.ms;
        if (st == SKERRY_E_NOMEM) return st;
        if (st != SKERRY_OK && !(pr.c_inf < pr.c_inf_initial)) {
            /* no progress: start the solver from the warm start itself */
            memcpy(prob.w0, wsave, (size_t)prob.n * sizeof *wsave);
        }
    }

#endif

    /* the back end */
    memset(&opt, 0, sizeof opt);
    opt.max_iter = s->ipopt_max_iter;
    opt.tol = SK_NLP_TOL;
    if (s->budget_s > 0.0 && p->has_port && p->port.now_s) {
        budget_left = s->budget_s - (sk_planner_now(p) - c->t0);
        opt.budget_s = budget_left > 1e-3 ? budget_left : 1e-3;
    }
    opt.print_level = s->verbose > 0 ? s->verbose : 0;
    opt.lbfgs = s->lbfgs;
    memset(&nres, 0, sizeof nres);
    sk_nlp_reset_timer(nlp);
    st = be->solve(be->ctx, &prob, &opt, &nres);
    info->iterations = nres.iterations;
    info->solver_status = nres.raw_status;
    info->solver_status_text = nres.text ? nres.text : "";
    info->callback_ms = sk_nlp_callback_s(nlp) * 1e3;
    info->ocp_ms = ms_since(p, t0);
    /* Outcomes of the back end: out of memory (its heap) stops the call; a back end
       that rejected the problem or could not set up (SKERRY_E_ARG, or
       SKERRY_E_BACKEND before any iteration with raw_status 0) is SKERRY_E_BACKEND;
       every other outcome (converged, budget or iteration cap, solver failure) goes
       through the verification and the fallback rules below. */
    if (st == SKERRY_E_NOMEM) return st;
    if (st == SKERRY_E_ARG ||
        (st == SKERRY_E_BACKEND && nres.iterations == 0 && nres.raw_status == 0))
        return SKERRY_E_BACKEND;

    /* verification of the solver's point */
    memset(&rep, 0, sizeof rep);
    memset(&vo, 0, sizeof vo);
    if (sk_nlp_evaluate(nlp, prob.w0, &rep) == 0) {
        st = verify_solution(c, v, st2->r_hull, prob.w0, N, ws->t_max_s, &vo);
        if (st == SKERRY_E_NOMEM) return st;
    } else {
        vo.ok = 0;
    }
    info->max_defect = rep.max_defect;
    if (rep.max_defect > SK_VERIFY_DEFECT) vo.ok = 0;
    if (vo.ok && (nres.status == SKERRY_OK || nres.status == SKERRY_W_BUDGET)) {
        st = fill_trajectory(c, v, prob.w0, N, S, ws->t_max_s);
        if (st != SKERRY_OK) return st;
        info->verified = 1;
        info->min_clearance_m = vo.min_clearance_m;
        info->goal_error_m = vo.goal_error_m;
        info->energy_J = rep.energy_J;
        info->objective = rep.cost;
        info->ocp_ms = ms_since(p, t0);
        return nres.status == SKERRY_OK ? SKERRY_OK : SKERRY_W_BUDGET;
    }

    /* fallback: the warm start, if it keeps the clearance (it is not dynamically
       feasible: the check is geometric, on the warm-start poses at every RK4 substep
       point) */
    wsmp = SK_NEW(&p->arena, skerry_sample, npts);
    if (!wsmp) return SKERRY_E_NOMEM;
    for (k = 0; k < npts; k++) {
        double x[6], XN[2], t = (double)k * h;
        if (k == npts - 1) t = ws->t_max_s;
        (void)sk_warmstart_sample(ws, t, x, XN);
        fill_sample(&wsmp[k], t, x, XN);
    }
    memset(&vws, 0, sizeof vws);
    st = verify_samples(c, v, st2->r_hull, wsmp, npts, &vws);
    if (st == SKERRY_E_NOMEM) return st;
    memset(&rep, 0, sizeof rep);
    (void)sk_nlp_evaluate(nlp, w_ws, &rep);
    info->ocp_ms = ms_since(p, t0);
    if (vws.ok) {
        c->res->trajectory = wsmp;
        c->res->n_trajectory = npts;
        info->verified = 0;
        info->min_clearance_m = vws.min_clearance_m;
        info->goal_error_m = vws.goal_error_m;
        info->energy_J = rep.energy_J;
        info->objective = rep.cost;
        info->max_defect = rep.max_defect;
        return SKERRY_W_WARMSTART_ONLY;
    }
    info->verified = 0;
    info->min_clearance_m = vo.min_clearance_m;
    info->goal_error_m = vo.goal_error_m;
    return SKERRY_E_VERIFY;
}
