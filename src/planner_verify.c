/* SPDX-License-Identifier: BSD-3-Clause */
/* Verification of step 3's answers through the verification stage (verifier.h):
   the job is the plan's vessel, map, start state, goal and clearance. */
#include "planner_steps.h"
#include <math.h>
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

/* A start inside the clearance band (c->start_clear_m > 0, a warm replan): the whole
   trajectory is verified with the start's own clearance (never closer to land than
   the start), and the part from the first node at or after relax_until_s once more,
   flown from that node, with the full clearance. Both verdicts must pass. */
skerry_status sk_plan_verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                      const double *w, int N, double t_max,
                                      sk_verify_out *vo)
{
    sk_verify_job j;
    sk_verify_out v2;
    skerry_status st;
    int k, i;
    make_job(c, v, &j);
    if (!(c->start_clear_m > 0.0))
        return sk_plan_verifier()->solution(&j, w, N, t_max, &c->p->arena, vo);
    if (c->start_clear_m < j.clearance_m) j.clearance_m = c->start_clear_m;
    st = sk_plan_verifier()->solution(&j, w, N, t_max, &c->p->arena, vo);
    if (st == SKERRY_E_NOMEM || !vo->ok) return st;
    k = (int)ceil(c->relax_until_s / (t_max / N) - 1e-9);
    if (k < 1) k = 1;
    if (k >= N) {   /* never back to the full clearance: not a way out of the band */
        vo->ok = 0;
        vo->why = "the relaxed start clearance would last the whole plan";
        return SKERRY_OK;
    }
    j.clearance_m = c->s->clearance_m;
    for (i = 0; i < 6; i++) j.x0[i] = w[SK_NLP_XI(k) + i];
    memset(&v2, 0, sizeof v2);
    v2.why = "";
    st = sk_plan_verifier()->solution(&j, w + SK_NLP_XI(k), N - k, t_max * (N - k) / N,
                                      &c->p->arena, &v2);
    if (st == SKERRY_E_NOMEM) return st;
    if (!v2.ok) {
        vo->ok = 0;
        vo->why = v2.why && v2.why[0] ? v2.why : "the full clearance after the start";
    }
    return SKERRY_OK;
}

skerry_status sk_plan_verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const skerry_sample *smp, int n, sk_verify_out *vo)
{
    sk_verify_job j;
    make_job(c, v, &j);
    return sk_plan_verifier()->samples(&j, smp, n, &c->p->arena, vo);
}
