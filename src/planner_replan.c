/* SPDX-License-Identifier: BSD-3-Clause */
/* skerry_replan: whether the previous plan applies, the warm replan from its tail,
   the full plan when it does not (see skerry.h; the previous plan's keeping is in
   planner_prev.c). Above planner_plan.c in the link order. */
#include "planner_steps.h"
#include "common.h"
#include "vessel.h"
#include "nlp.h"
#include "numparse.h"
#include <math.h>
#include <string.h>

#define SK_RP_PI SK_PI
#define SK_RP_MAX_OFF_M 100.0             /* state this far from the previous plan:
                                             a full plan */
#define SK_RP_MAX_OFF_RAD (60.0 * SK_RP_PI / 180.0)
#define SK_RP_MAX_OFF_MPS 2.0
#define SK_RP_MIN_LEFT 2                  /* intervals of the previous plan left */


static int pose_finite(const skerry_pose *q)
{
    return sk_finite(q->north_m) && sk_finite(q->east_m) && sk_finite(q->psi_rad) &&
           sk_finite(q->u_mps) && sk_finite(q->v_mps) && sk_finite(q->r_radps);
}

static double wrap_pi(double a)
{
    return a - 2.0 * SK_RP_PI * floor(a / (2.0 * SK_RP_PI) + 0.5);
}

/* Why the previous plan does not apply to this replan (NULL: it does). */
static const char *not_applicable(const skerry_planner *p, double t_s, const skerry_pose *cur,
                                  const skerry_pose *goal, const skerry_settings *s,
                                  char *buf, size_t cap)
{
    const sk_prev_plan *pp = &p->prev[p->prev_cur];
    skerry_vessel_params v;
    double x[SK_NLP_NX], dt, t_end, d;
    if (!pp->valid) return "no previous plan";
    if (pp->map_gen != p->map_gen || !p->has_map) return "the map changed";
    if (goal->north_m != pp->goal_north_m || goal->east_m != pp->goal_east_m ||
        s->goal_heading_set != pp->goal_heading_set || goal->u_mps != pp->goal_u_mps ||
        (s->goal_heading_set && fabs(wrap_pi(goal->psi_rad - pp->goal_psi_rad)) > 1e-12))
        return "a new goal";
    if (s->clearance_m != pp->clearance_m || s->K_e != pp->K_e || s->K_t_W != pp->K_t_W ||
        s->sigma_r_rad != pp->sigma_r_rad)
        return "other settings (clearance or cost weights)";
    if (s->vessel && s->vessel->params) v = *s->vessel->params;
    else skerry_vessel_telemetron(&v);
    if (!sk_prev_same_vessel(&v, &pp->vessel)) return "another vessel";
    if (s->steps != 3) return "steps 1-2 only asked";
    dt = pp->t_max_s / pp->N;
    t_end = pp->t0_s + pp->t_max_s;
    if (t_s < pp->t0_s || t_s > t_end - SK_RP_MIN_LEFT * dt)
        return "t_s outside the previous plan (or less than two of its intervals left)";
    if (s->t_max_s > 0.0 && fabs(t_s + s->t_max_s - t_end) > 1e-6)
        return "a new end time asked (settings.t_max_s)";
    sk_prev_state(pp, &pp->vessel, t_s, x, NULL);
    d = hypot(cur->north_m - x[0], cur->east_m - x[1]);
    if (d > SK_RP_MAX_OFF_M || fabs(wrap_pi(cur->psi_rad - x[2])) > SK_RP_MAX_OFF_RAD ||
        fabs(cur->u_mps - x[3]) > SK_RP_MAX_OFF_MPS) {
        buf[0] = '\0';
        sk_text_add(buf, cap, "the state is far off the previous plan (");
        sk_text_num(buf, cap, d);
        sk_text_add(buf, cap, " m, ");
        sk_text_num(buf, cap, fabs(wrap_pi(cur->psi_rad - x[2])) * 180.0 / SK_RP_PI);
        sk_text_add(buf, cap, " deg, ");
        sk_text_num(buf, cap, fabs(cur->u_mps - x[3]));
        sk_text_add(buf, cap, " m/s)");
        return buf;
    }
    return NULL;
}

static void set_reason(skerry_info *info, const char *r)
{
    info->replan_reason[0] = '\0';
    sk_text_add(info->replan_reason, sizeof info->replan_reason, r);
}

static void clear_out(skerry_result *res, skerry_info *info)
{
    memset(res, 0, sizeof *res);
    memset(info, 0, sizeof *info);
    info->solver_status = -1;
    info->solver_status_text = "";
    info->min_clearance_m = -1.0;
    info->goal_error_m = -1.0;
    info->previous_tail_energy_J = -1.0;
    info->start_clearance_m = -1.0;
}

skerry_status skerry_replan(skerry_planner *p, double t_s, const skerry_pose *current,
                            const skerry_pose *goal, const skerry_settings *s,
                            skerry_result *res, skerry_info *info)
{
    skerry_settings defs;
    skerry_result rlocal;
    skerry_info ilocal;
    skerry_status st;
    char buf[96];
    const char *why;
    double t0, tail_E = -1.0;
    int full = 0;

    if (!res) res = &rlocal;
    if (!info) info = &ilocal;
    clear_out(res, info);
    if (!s) { skerry_settings_default(&defs); s = &defs; }
    /* bad input changes nothing (not even the previous call's results) */
    if (!sk_planner_valid(p) || !current || !goal || !sk_finite(t_s) || !pose_finite(current) ||
        !pose_finite(goal)) {
        st = SKERRY_E_ARG;
        goto out;
    }
    t0 = sk_planner_now(p);
    if (p->prev[p->prev_cur].valid) {
        const sk_prev_plan *pp = &p->prev[p->prev_cur];
        if (t_s >= pp->t0_s && t_s <= pp->t0_s + pp->t_max_s)
            tail_E = sk_prev_tail_energy(pp, &pp->vessel, t_s);
    }
    why = not_applicable(p, t_s, current, goal, s, buf, sizeof buf);
    if (!why) {
        st = sk_plan_run(p, current, goal, s, res, info, t_s, 1);
        info->replan = SKERRY_REPLAN_WARM;
        if (st != SKERRY_OK && st != SKERRY_W_BUDGET && st != SKERRY_E_NOMEM &&
            st != SKERRY_E_ARG && st != SKERRY_E_START && st != SKERRY_E_GOAL &&
            st != SKERRY_E_BACKEND) {
            why = "the warm replan did not verify";
            full = 1;
        }
    } else {
        full = 1;
    }
    if (full) {
        clear_out(res, info);
        st = sk_plan_run(p, current, goal, s, res, info, t_s, 0);
        info->replan = SKERRY_REPLAN_FULL;
        set_reason(info, why);
    }
    info->previous_tail_energy_J = tail_E;
    info->total_ms = sk_planner_ms_since(p, t0);
out:
    info->status = st;
    info->status_text = skerry_status_str(st);
    return st;
}
