/* SPDX-License-Identifier: BSD-3-Clause */
/* Verification of step 3's answers through the verification stage (verifier.h):
   the job is the plan's vessel, map, start state, goal and clearance. */
#include "planner_steps.h"
#include <string.h>

static void make_job(sk_plan_ctx *c, const skerry_vessel_params *v, sk_verify_job *j)
{
    memset(j, 0, sizeof *j);
    j->vessel = v;
    j->map = &c->p->map;
    j->ix = &c->p->ix;
    /* from the requested start state, heading included (x(0) is fixed to it) */
    j->x0[0] = c->start_pose->north_m; j->x0[1] = c->start_pose->east_m;
    j->x0[2] = c->start_pose->psi_rad; j->x0[3] = c->start_pose->u_mps;
    j->x0[4] = c->start_pose->v_mps; j->x0[5] = c->start_pose->r_radps;
    j->goal[0] = c->goal.x; j->goal[1] = c->goal.y;
    j->clearance_m = c->s->clearance_m;
    j->r_hull = c->r_hull;
    j->budget = &c->budget;
}

skerry_status sk_plan_verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                      const double *w, int N, double t_max,
                                      sk_verify_out *vo)
{
    sk_verify_job j;
    make_job(c, v, &j);
    return sk_plan_verifier()->solution(&j, w, N, t_max, &c->p->arena, vo);
}

skerry_status sk_plan_verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const skerry_sample *smp, int n, sk_verify_out *vo)
{
    sk_verify_job j;
    make_job(c, v, &j);
    return sk_plan_verifier()->samples(&j, smp, n, &c->p->arena, vo);
}
