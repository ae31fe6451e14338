/* SPDX-License-Identifier: BSD-3-Clause */
/* The plan context's helpers, shared by the steps: the prepared vessel, the name of
   the limit that ran out, public samples. */
#include "planner_steps.h"
#include "common.h"
#include "vessel.h"
#include "numparse.h"
#include <math.h>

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
    if (!sk_vessel_accel_sane(v)) {
        /* not a surface vessel, and beyond what the NLP handles (vessel.h) */
        sk_plan_set_detail(c->info, "vessel: the full-thrust surge acceleration "
                           "max(X_max_N, -X_min_N) / M[0] exceeds 20 m/s^2 (2 g), the "
                           "limit SK_VESSEL_MAX_ACCEL_MPS2");
        return SKERRY_E_ARG;
    }
    *out = v;
    return SKERRY_OK;
}

void sk_plan_set_limit(skerry_info *info, skerry_limit l)
{
    const char *name = skerry_limit_name(l);
    size_t k = 0;
    info->limit = l;
    while (name[k] && k + 1 < sizeof info->capacity_limit) {
        info->capacity_limit[k] = name[k];
        k++;
    }
    info->capacity_limit[k] = '\0';
}

void sk_plan_fill_sample(skerry_sample *o, double t, const double x[SK_NLP_NX], const double XN[SK_NLP_NU])
{
    o->t_s = t;
    o->north_m = x[0]; o->east_m = x[1]; o->psi_rad = x[2];
    o->u_mps = x[3]; o->v_mps = x[4]; o->r_radps = x[5];
    o->X_N = XN[0]; o->N_Nm = XN[1];
}

skerry_status sk_plan_budget_status(const sk_plan_ctx *c)
{
    return c->budget.state == SK_BUDGET_CANCELLED ? SKERRY_E_CANCELLED : SKERRY_E_BUDGET;
}

void sk_plan_set_detail(skerry_info *info, const char *text)
{
    info->detail[0] = '\0';
    sk_text_add(info->detail, sizeof info->detail, text);
}

void sk_plan_detail_tmax(skerry_info *info, double t_max_s, double t_min_s)
{
    char *b = info->detail;
    const size_t cap = sizeof info->detail;
    b[0] = '\0';
    sk_text_add(b, cap, "t_max ");
    sk_text_num(b, cap, t_max_s);
    sk_text_add(b, cap, " s is too short for the vessel: the shortest feasible t_max is ");
    sk_text_num(b, cap, t_min_s);
    sk_text_add(b, cap, " s (leave t_max unset to get a feasible one)");
}

#define SK_PLAN_PI SK_PI

skerry_status sk_plan_check_states(sk_plan_ctx *c)
{
    const skerry_vessel_params *v = c->vessel;
    const skerry_pose *a = c->start_pose, *g = c->goal_pose;
    char *b = c->info->detail;
    const size_t cap = sizeof c->info->detail;
    if (a->u_mps < v->u_min_mps || a->u_mps > v->u_max_mps || fabs(a->v_mps) > v->v_max_mps ||
        fabs(a->r_radps) > v->r_max_radps) {
        b[0] = '\0';
        sk_text_add(b, cap, "the start state is outside the vessel's limits: u ");
        sk_text_num(b, cap, a->u_mps); sk_text_add(b, cap, " m/s (");
        sk_text_num(b, cap, v->u_min_mps); sk_text_add(b, cap, "..");
        sk_text_num(b, cap, v->u_max_mps); sk_text_add(b, cap, "), v ");
        sk_text_num(b, cap, a->v_mps); sk_text_add(b, cap, " m/s (max ");
        sk_text_num(b, cap, v->v_max_mps); sk_text_add(b, cap, "), r ");
        sk_text_num(b, cap, a->r_radps * 180.0 / SK_PLAN_PI);
        sk_text_add(b, cap, " deg/s (max ");
        sk_text_num(b, cap, v->r_max_radps * 180.0 / SK_PLAN_PI); sk_text_add(b, cap, ")");
        return SKERRY_E_START;
    }
    if (g->v_mps != 0.0 || g->r_radps != 0.0) {
        b[0] = '\0';
        sk_text_add(b, cap, "a goal sway (");
        sk_text_num(b, cap, g->v_mps);
        sk_text_add(b, cap, " m/s) or yaw rate (");
        sk_text_num(b, cap, g->r_radps * 180.0 / SK_PLAN_PI);
        sk_text_add(b, cap, " deg/s) cannot be imposed: the goal takes an arrival surge speed "
                            "(goal.u_mps) along its heading, sway and yaw rate end at 0");
        return SKERRY_E_GOAL;
    }
    if (g->u_mps < 0.0 || g->u_mps > v->u_max_mps || (g->u_mps > 0.0 && g->u_mps < v->u_min_mps)) {
        b[0] = '\0';
        sk_text_add(b, cap, "the arrival speed ");
        sk_text_num(b, cap, g->u_mps);
        sk_text_add(b, cap, " m/s is outside the vessel's surge range (u_max ");
        sk_text_num(b, cap, v->u_max_mps);
        sk_text_add(b, cap, " m/s)");
        return SKERRY_E_GOAL;
    }
    return SKERRY_OK;
}

void sk_plan_backend_options(const skerry_settings *s, skerry_backend_options *o)
{
    const skerry_backend_options *b = &s->backend_options;
    o->max_iter = b->max_iter > 0 ? b->max_iter : s->ipopt_max_iter;
    o->print_level = b->print_level > 0 ? b->print_level : (s->verbose > 0 ? s->verbose : 0);
    o->lbfgs = b->lbfgs ? b->lbfgs : s->lbfgs;
    o->extra_options = b->extra_options ? b->extra_options : s->ipopt_options;
}
