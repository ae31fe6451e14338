/* The previous plan (replanning): keeping a verified solution, the tail of the one
   kept as a warm replan's guess, states on it. Below the steps in the link order
   (step 3 keeps, skerry_replan in planner_replan.c reads).

   Where the previous plan lives: two slots (src/replan.h) reserved right after the
   map region when a map is loaded, outside the plan work that every call resets.
   A call that produces a verified step-3 solution writes it into the slot that is
   NOT current (sk_plan_keep, from step 3's acceptance) and the slot becomes current
   only when the call's final status is SKERRY_OK or SKERRY_W_BUDGET
   (sk_plan_keep_commit, at the end of sk_plan_run): a failing or rejected call
   leaves the previous plan as it was. A warm replan reads the current slot (its tail
   becomes step 3's guess) while it writes the other. */
#include "planner_steps.h"
#include <math.h>
#include <string.h>

static int finite(double x) { return (x - x) == 0.0; }

void sk_plan_keep(sk_plan_ctx *c, const double *w, int N, int S, double t_max)
{
    skerry_planner *p = c->p;
    sk_prev_plan *pp = &p->prev[1 - p->prev_cur];
    const skerry_settings *s = c->s;
    c->kept = 0;
    if (!pp->x || sk_prev_store(pp, w, N, S, c->clock0_s, t_max) != SKERRY_OK) return;
    pp->goal_north_m = c->goal_pose->north_m;
    pp->goal_east_m = c->goal_pose->east_m;
    pp->goal_heading_set = s->goal_heading_set;
    pp->goal_psi_rad = c->goal_pose->psi_rad;
    pp->goal_u_mps = c->goal_pose->u_mps;
    pp->clearance_m = s->clearance_m;
    pp->K_e = s->K_e; pp->K_t_W = s->K_t_W; pp->sigma_r_rad = s->sigma_r_rad;
    pp->map_gen = p->map_gen;
    pp->vessel = *c->vessel;
    pp->energy_J = c->info->energy_J;
    c->kept = 1;
}

void sk_plan_keep_commit(skerry_planner *p, const sk_plan_ctx *c, skerry_status st)
{
    if (c->kept && (st == SKERRY_OK || st == SKERRY_W_BUDGET)) p->prev_cur = 1 - p->prev_cur;
}

skerry_status sk_plan_tail(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    const sk_prev_plan *pp = &p->prev[p->prev_cur];
    const skerry_pose *a = c->start_pose;
    double t_s = c->clock0_s, t_end = pp->t0_s + pp->t_max_s, dt = pp->t_max_s / pp->N;
    double x0[6], *xg, *ug;
    int N2;
    if (!pp->valid) return SKERRY_E_INTERNAL;
    N2 = (int)floor((t_end - t_s) / dt + 0.5);
    if (N2 < 1) N2 = 1;
    if (N2 > p->lim.max_intervals) { sk_plan_set_limit(c->info, SKERRY_LIMIT_INTERVALS); return SKERRY_E_CAPACITY; }
    xg = SK_NEW(&p->arena, double, 6 * ((size_t)N2 + 1));
    ug = SK_NEW(&p->arena, double, 2 * ((size_t)N2 + 1));
    if (!xg || !ug) return SKERRY_E_NOMEM;
    x0[0] = a->north_m; x0[1] = a->east_m; x0[2] = a->psi_rad;
    x0[3] = a->u_mps; x0[4] = a->v_mps; x0[5] = a->r_radps;
    sk_prev_tail(pp, &pp->vessel, t_s, N2, x0, xg, ug);
    ug[2 * N2] = ug[2 * N2 - 2]; ug[2 * N2 + 1] = ug[2 * N2 - 1];
    c->tail_x = xg;
    c->tail_u = ug;
    c->tail_N = N2;
    c->tail_t_max_s = t_end - t_s;
    c->info->intervals = N2;
    c->info->t_max_s = t_end - t_s;
    return SKERRY_OK;
}

skerry_status skerry_plan_state_at(const skerry_planner *p, double t_s, skerry_pose *out,
                                   double *X_N, double *N_Nm)
{
    const sk_prev_plan *pp;
    double x[6], XN[2];
    if (!sk_planner_valid(p) || !out || !finite(t_s)) return SKERRY_E_ARG;
    pp = &p->prev[p->prev_cur];
    if (!pp->valid) return SKERRY_E_ARG;
    sk_prev_state(pp, &pp->vessel, t_s, x, XN);
    out->north_m = x[0]; out->east_m = x[1]; out->psi_rad = x[2];
    out->u_mps = x[3]; out->v_mps = x[4]; out->r_radps = x[5];
    if (X_N) *X_N = XN[0];
    if (N_Nm) *N_Nm = XN[1];
    return SKERRY_OK;
}
