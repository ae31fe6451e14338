/* Verification of step 3's answers: the solver's inputs simulated from the start
   pose, or (for the warm-start fallback) the poses alone.

   Host builds use src/host/verify.c (fine RK4 + analytic footprint distance + swept
   libccd tests). Bare-metal builds (SKERRY_NO_HOST) use the portable conservative
   check below: RK4 steps of at most SK_VERIFY_DT_S and the clearance of the hull
   bounded from below by the disc of radius r_hull: clearance >= d(p) - r_hull - ds/2
   along each step of length ds (every point of a step lies within ds/2 of one of its
   ends, arc sagitta included for the tiny steps used). Points must be in water.
   Like the host's per-interval mode, each interval is simulated from its node x_k of
   the solution, and the gap between where the previous simulation ended (the
   requested start for k = 0) and x_k must be within the host's default bounds: one
   open-loop simulation over the whole horizon drifts by metres on a long plan. */
#include "planner_steps.h"
#include "nlp.h"
#ifndef SKERRY_NO_HOST
#include "verify.h"    /* host only: libccd */
#include <math.h>
#define SK_TWO_PI 6.283185307179586
#else
#include "vessel.h"
#include <math.h>
#endif
#include <string.h>

#ifdef SKERRY_NO_HOST
#define SK_VERIFY_DT_S 0.05         /* fine simulation step of the verification */
#define SK_VERIFY_TOL_M 0.05        /* clearance tolerance of the verification */
#define SK_VERIFY_GOAL_M 1.0        /* goal position error accepted */
#define SK_VERIFY_GAP_POS_M 0.5     /* node gaps (the host verifier's defaults) */
#define SK_VERIFY_GAP_PSI_RAD 0.01
#define SK_VERIFY_GAP_VEL_MPS 0.05
#define SK_VERIFY_GAP_R_RADPS 0.005

/* 1 if the hull rectangle (length x beam about the body origin) at pose x keeps
   clearance_m from every map edge: its four sides as segment queries. Used where the
   disc bound (radius r_hull) is too coarse: every point of a step's footprint lies
   within ds/2 + r_hull |dpsi|/2 of one end's footprint, which the caller adds. */
static int footprint_clear(skerry_planner *p, const skerry_vessel_params *v, const double x[6],
                           double clearance_m)
{
    double c = cos(x[2]), s = sin(x[2]), a = 0.5 * v->length_m, b = 0.5 * v->beam_m;
    sk_vec2 q[4];
    int i;
    q[0] = sk_v2(x[0] + a * c - b * s, x[1] + a * s + b * c);
    q[1] = sk_v2(x[0] + a * c + b * s, x[1] + a * s - b * c);
    q[2] = sk_v2(x[0] - a * c + b * s, x[1] - a * s - b * c);
    q[3] = sk_v2(x[0] - a * c - b * s, x[1] - a * s + b * c);
    for (i = 0; i < 4; i++)
        if (!sk_edge_index_segment_clear(&p->ix, q[i], q[(i + 1) % 4], clearance_m)) return 0;
    return 1;
}

/* 0 if the simulated end x of an interval (or the start) is too far from node */
static int node_gap_ok(const double x[6], const double node[6])
{
    double dp = hypot(x[0] - node[0], x[1] - node[1]);
    return dp <= SK_VERIFY_GAP_POS_M && fabs(x[2] - node[2]) <= SK_VERIFY_GAP_PSI_RAD &&
           fabs(x[3] - node[3]) <= SK_VERIFY_GAP_VEL_MPS &&
           fabs(x[4] - node[4]) <= SK_VERIFY_GAP_VEL_MPS &&
           fabs(x[5] - node[5]) <= SK_VERIFY_GAP_R_RADPS;
}

static void verify_inputs(sk_plan_ctx *c, const skerry_vessel_params *v, double r_hull,
                          const double *w, int N, double t_max, sk_verify_out *vo)
{
    skerry_planner *p = c->p;
    double dt = t_max / (double)N, x[6], xp[6], dmin = 1e300, E = 0.0, h, clr, need;
    int k, j, m;
    sk_vec2 q, qp;
    x[0] = c->start_pose->north_m; x[1] = c->start_pose->east_m; x[2] = c->start_pose->psi_rad;
    x[3] = c->start_pose->u_mps; x[4] = c->start_pose->v_mps; x[5] = c->start_pose->r_radps;
    need = c->s->clearance_m - SK_VERIFY_TOL_M;
    m = (int)ceil(dt / SK_VERIFY_DT_S);
    if (m < 1) m = 1;
    h = dt / (double)m;
    vo->ok = 1;
    q = sk_v2(x[0], x[1]);
    if (!sk_map_in_water(&p->map, q)) vo->ok = 0;
    for (k = 0; k < N; k++) {
        const double *XN = w + SK_NLP_UI(k);
        if (!node_gap_ok(x, w + SK_NLP_XI(k))) vo->ok = 0;
        memcpy(x, w + SK_NLP_XI(k), sizeof x);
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
            if (clr < need && footprint_clear(p, v, x, need + 0.5 * ds + 0.5 * r_hull * fabs(x[2] - xp[2])))
                clr = need;   /* the hull rectangle itself keeps the clearance */
            if (clr < dmin) dmin = clr;
        }
    }
    vo->min_clearance_m = dmin;
    vo->goal_error_m = sk_v2_dist(sk_v2(x[0], x[1]), c->goal);
    vo->energy_J = E;
    if (dmin < c->s->clearance_m - SK_VERIFY_TOL_M) vo->ok = 0;
    if (vo->goal_error_m > SK_VERIFY_GOAL_M) vo->ok = 0;
}

/* a value within [lo, hi] up to a relative 1e-3 (as verify.c's bound_tol) */
static int within(double x, double lo, double hi)
{
    double tl = 1e-3 * (fabs(lo) > 1.0 ? fabs(lo) : 1.0), th = 1e-3 * (fabs(hi) > 1.0 ? fabs(hi) : 1.0);
    return x >= lo - tl && x <= hi + th;
}

/* Portable geometric check of poses (warm-start fallback): disc bound at each sample;
   in between, the warm start's arcs keep c_eff by construction. States and inputs
   within the vessel's bounds at every sample. */
static void check_samples_disc(sk_plan_ctx *c, const skerry_vessel_params *v, double r_hull,
                               const skerry_sample *smp, int n, sk_verify_out *vo)
{
    int k;
    vo->ok = 1;
    vo->why = "";
    vo->min_clearance_m = 1e300;
    for (k = 0; k < n; k++) {
        const skerry_sample *q = &smp[k];
        if (!within(q->u_mps, v->u_min_mps, v->u_max_mps) ||
            !within(q->v_mps, -v->v_max_mps, v->v_max_mps) ||
            !within(q->r_radps, -v->r_max_radps, v->r_max_radps) ||
            !within(q->X_N, v->X_min_N, v->X_max_N) || !within(q->N_Nm, v->N_min_Nm, v->N_max_Nm)) {
            vo->ok = 0;
            vo->why = "a state or input breaks the vessel's bounds";
        }
    }
    for (k = 0; k < n; k++) {
        sk_vec2 q = sk_v2(smp[k].north_m, smp[k].east_m);
        double d = sk_edge_index_point_dist(&c->p->ix, q, c->s->clearance_m + r_hull + 10.0);
        if (!sk_map_in_water(&c->p->map, q)) vo->ok = 0;
        if (d - r_hull < vo->min_clearance_m) vo->min_clearance_m = d - r_hull;
    }
    vo->goal_error_m = n > 0 ? sk_v2_dist(sk_v2(smp[n - 1].north_m, smp[n - 1].east_m), c->goal) : -1.0;
    if (vo->min_clearance_m < c->s->clearance_m - SK_VERIFY_TOL_M) {
        vo->ok = 0;
        vo->why = "it comes within the clearance of land";
    }
}

skerry_status sk_plan_verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                      const double *w, int N, double t_max,
                                      sk_verify_out *vo)
{
    vo->why = "";
    verify_inputs(c, v, c->r_hull, w, N, t_max, vo);
    if (!vo->ok) vo->why = "clearance or goal not met";
    return SKERRY_OK;
}

skerry_status sk_plan_verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const skerry_sample *smp, int n, sk_verify_out *vo)
{
    check_samples_disc(c, v, c->r_hull, smp, n, vo);
    return SKERRY_OK;
}

#else /* host */

skerry_status sk_plan_verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                      const double *w, int N, double t_max,
                                      sk_verify_out *vo)
{
    skerry_planner *p = c->p;
    size_t mark = sk_arena_mark(&p->arena);
    double *u = SK_NEW(&p->arena, double, 2 * (size_t)N);
    double *xn = SK_NEW(&p->arena, double, 6 * ((size_t)N + 1));
    double x0[6], goal[2];
    sk_verify_report vr;
    sk_verify_options vopt;
    skerry_status st;
    int k;
    if (!u || !xn) { sk_arena_reset(&p->arena, mark); return SKERRY_E_NOMEM; }
    for (k = 0; k < N; k++) { u[2 * k] = w[SK_NLP_UI(k)]; u[2 * k + 1] = w[SK_NLP_UI(k) + 1]; }
    for (k = 0; k <= N; k++) memcpy(xn + 6 * k, w + SK_NLP_XI(k), 6 * sizeof *xn);
    /* from the requested start state, heading included (x(0) is fixed to it) */
    x0[0] = c->start_pose->north_m; x0[1] = c->start_pose->east_m; x0[2] = c->start_pose->psi_rad;
    x0[3] = c->start_pose->u_mps; x0[4] = c->start_pose->v_mps; x0[5] = c->start_pose->r_radps;
    goal[0] = c->goal.x; goal[1] = c->goal.y;
    memset(&vr, 0, sizeof vr);
    sk_verify_options_default(&vopt);
    vopt.budget = &c->budget;
    st = sk_verify_run(v, &p->ix, x0, u, N, t_max, xn, goal, c->s->clearance_m, &vopt,
                       &p->arena, &vr, NULL);
    sk_arena_reset(&p->arena, mark);
    vo->ok = st == SKERRY_OK && vr.verified;
    vo->min_clearance_m = vr.min_clearance_m;
    vo->goal_error_m = vr.goal_error_m;
    vo->why = st == SKERRY_E_BUDGET ? "the budget ended the verification"
            : st != SKERRY_OK ? "the simulation failed"
            : !vr.gaps_ok ? "an interval ends off its next node (or the plan off the start)"
            : !vr.bounds_ok ? "a state or input breaks the vessel's bounds"
            : !vr.verified ? "clearance or goal not met" : "";
    return st == SKERRY_E_NOMEM ? st : SKERRY_OK;
}

skerry_status sk_plan_verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const skerry_sample *smp, int n, sk_verify_out *vo)
{
    skerry_planner *p = c->p;
    sk_verify_report vr;
    sk_verify_options vopt;
    skerry_status st;
    double goal[2];
    goal[0] = c->goal.x; goal[1] = c->goal.y;
    memset(&vr, 0, sizeof vr);
    sk_verify_options_default(&vopt);
    vopt.budget = &c->budget;
    st = sk_verify_samples(v, &p->ix, smp, n, goal, c->s->clearance_m, &vopt, &p->arena, &vr);
    vo->ok = st == SKERRY_OK && vr.clearance_ok && vr.swept_hits == 0 && vr.in_water &&
             vr.bounds_ok;
    vo->min_clearance_m = vr.min_clearance_m;
    vo->goal_error_m = vr.goal_error_m;
    vo->why = st == SKERRY_E_BUDGET ? "the budget ended the check"
            : st != SKERRY_OK ? "the samples could not be checked"
            : !vr.bounds_ok ? "a state or input breaks the vessel's bounds"
            : !(vr.clearance_ok && vr.swept_hits == 0 && vr.in_water)
              ? "it comes within the clearance of land" : "";
    return st == SKERRY_E_NOMEM ? st : SKERRY_OK;
}

#endif
