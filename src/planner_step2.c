/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 2 of a plan call: the refinement of the step-1 path and the warm start on the
   shooting grid of step 3.

   Clearance: settings.clearance_m is the clearance between the HULL FOOTPRINT and
   land. The reference point (body origin) is kept c_eff = clearance_m + r_hull away,
   r_hull = half the footprint diagonal (the disc of that radius holds the footprint),
   in every geometric step (start/goal check, roadmap, refinement, warm-start arcs). */
#include "planner_steps.h"
#include "refine.h"
#include <math.h>
#include <string.h>

#define SK_DT_NOM_S 5.0             /* default shooting interval, s */

/* Interval cap of the warm-start grid (and so of step 3): max_intervals when it is
   > 0; with max_intervals = 0 (steps 1-2 only) max_path. skerry_memsize counts the
   grid for that many intervals (planner_mem.c). *name gets the limit to report. */
static int ws_cap(const skerry_limits *lim, skerry_limit *name)
{
    if (lim->max_intervals > 0) { *name = SKERRY_LIMIT_INTERVALS; return lim->max_intervals; }
    *name = SKERRY_LIMIT_PATH;
    return lim->max_path;
}

/* Phase 2a: the refined path into c->refined and res->refined_path. */
static skerry_status refine_path(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    sk_refine_params rp;
    sk_refine_result rr;
    skerry_status st;
    skerry_point *outp;
    int i;

    sk_refine_params_default(&rp, c->c_eff);
    rp.max_points = p->lim.max_path;
    memset(&rr, 0, sizeof rr);
    st = sk_refine(c->path, c->npath, &p->ix, &rp, &p->arena, &rr);
    if (st == SKERRY_E_INTERNAL && rr.pt && rr.n >= 2) {
        /* pass cap hit: the path is valid and clear, only not fully shortened */
        sk_planner_log(p, SKERRY_LOG_WARN, "refinement hit its pass cap; path kept as is");
        st = SKERRY_OK;
    }
    if (st == SKERRY_E_CAPACITY) { sk_plan_set_limit(c->info, SKERRY_LIMIT_PATH); return st; }
    if (st != SKERRY_OK) return st;
    c->refined = rr.pt;
    c->nrefined = rr.n;
    c->info->refined_length_m = rr.length_m;
    outp = SK_NEW(&p->arena, skerry_point, rr.n);
    if (!outp) return SKERRY_E_NOMEM;
    for (i = 0; i < rr.n; i++) { outp[i].north_m = rr.pt[i].x; outp[i].east_m = rr.pt[i].y; }
    c->res->refined_path = outp;
    c->res->n_refined_path = rr.n;
    return SKERRY_OK;
}

/* the default nominal speed is at most this fraction of the vessel's u_max_mps */
#define SK_UNOM_OF_UMAX 0.8

/* The warm start's parameters from the settings and the start pose; the number of
   intervals (or the nominal interval) within the cap. */
static skerry_status warmstart_params(const sk_plan_ctx *c, sk_ws_params *wp,
                                      int *cap, skerry_limit *lim_name)
{
    const skerry_settings *s = c->s;
    double t_est, u_nom = s->u_nom_mps;
    /* the default t_max = L / u_nom must be reachable: a vessel slower than the
       nominal speed (the ferry, 3 m/s) plans at SK_UNOM_OF_UMAX of its top speed */
    if (u_nom > SK_UNOM_OF_UMAX * c->vessel->u_max_mps) u_nom = SK_UNOM_OF_UMAX * c->vessel->u_max_mps;
    sk_ws_params_default(wp, c->vessel, c->c_eff);
    wp->t_max_s = s->t_max_s > 0.0 ? s->t_max_s : 0.0;
    wp->u_nom_mps = u_nom;
    wp->dt_nom_s = SK_DT_NOM_S;
    wp->K_e = s->K_e;
    wp->K_t_W = s->K_t_W;
    wp->sigma_r_rad = s->sigma_r_rad;
    /* the start state in full: the warm start opens with a manoeuvre from it */
    wp->u0_mps = c->start_pose->u_mps;
    wp->v0_mps = c->start_pose->v_mps;
    wp->r0_radps = c->start_pose->r_radps;
    wp->psi0_set = 2;
    wp->psi0_rad = c->start_pose->psi_rad;
    /* the goal state: heading (any 2 pi branch) and arrival speed */
    wp->goal_psi_set = s->goal_heading_set;
    wp->goal_psi_rad = c->goal_pose->psi_rad;
    wp->u_end_mps = c->goal_pose->u_mps;
    *cap = ws_cap(&c->p->lim, lim_name);
    if (s->intervals > 0) {
        if (s->intervals > *cap) return SKERRY_E_CAPACITY;
        wp->N = s->intervals;
    } else {
        /* default about 5 s per interval, capped: the arcs only shorten the path, so
           t_max <= t_est and round(t_max / dt) <= cap */
        t_est = s->t_max_s > 0.0 ? s->t_max_s : c->info->refined_length_m / u_nom;
        wp->N = 0;
        if (t_est / SK_DT_NOM_S > (double)*cap) wp->dt_nom_s = t_est / (double)*cap;
        else if (ceil(t_est / SK_DT_NOM_S) > (double)c->p->need.intervals)
            /* the smallest cap that leaves this grid as it is (skerry_memsize_for) */
            c->p->need.intervals = (int)ceil(t_est / SK_DT_NOM_S);
    }
    return SKERRY_OK;
}

/* Phase 2b: the warm start into c->ws and res->warmstart. */
static skerry_status build_warmstart(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    skerry_info *info = c->info;
    sk_ws_params wp;
    skerry_status st;
    skerry_sample *smp;
    skerry_limit lim_name = SKERRY_LIMIT_INTERVALS;
    sk_warmstart *ws = c->ws;
    int i, cap;
    size_t mark;

    st = warmstart_params(c, &wp, &cap, &lim_name);
    if (st == SKERRY_E_CAPACITY) { sk_plan_set_limit(info, lim_name); return st; }
    mark = sk_arena_mark(&p->arena);
    st = sk_warmstart_build(c->refined, c->nrefined, &p->ix, &wp, &p->arena, ws);
    if (st == SKERRY_OK && ws->N > cap && c->s->intervals <= 0) {
        /* The default grid's estimate (L / u_nom) fell short of the warm start's
           t_max (a slow vessel's profile, a raised t_max): the documented default
           is about 5 s per interval but at most the cap, so the grid is rebuilt
           with exactly cap intervals (longer ones; info.intervals and t_max say so).
           The profile does not depend on the grid, only the sampling does.
           Measured: ferry, stockholm_vaxholm rand05, t_max 12558 s: 2512 > 2048
           intervals was SKERRY_E_CAPACITY; on 2048 intervals it verifies. */
        sk_arena_reset(&p->arena, mark);
        wp.N = cap;
        st = sk_warmstart_build(c->refined, c->nrefined, &p->ix, &wp, &p->arena, ws);
    }
    if (st == SKERRY_E_START || st == SKERRY_E_GOAL) sk_plan_set_detail(info, ws->reason);
    if (st != SKERRY_OK) return st;
    info->start_manoeuvre = ws->lead_kind;
    info->t_min_s = ws->t_min_s;
    info->t_max_raised = ws->t_max_raised;
    if (c->s->t_max_s > 0.0 && wp.ramps && ws->t_min_s > c->s->t_max_s) {
        /* a t_max set too short for the vessel: no trajectory that breaks its limits */
        sk_plan_detail_tmax(info, c->s->t_max_s, ws->t_min_s);
        return SKERRY_E_ARG;
    }
    if (ws->N > cap) { sk_plan_set_limit(info, lim_name); return SKERRY_E_CAPACITY; }
    if (ws->N > p->need.intervals) p->need.intervals = ws->N;
    info->warmstart_cost = ws->cost;
    info->t_max_s = ws->t_max_s;
    info->intervals = ws->N;
    smp = SK_NEW(&p->arena, skerry_sample, (size_t)ws->N + 1);
    if (!smp) return SKERRY_E_NOMEM;
    for (i = 0; i <= ws->N; i++)
        sk_plan_fill_sample(&smp[i], c->clock0_s + ws->t[i], ws->x + SK_NLP_NX * i,
                            ws->XN + SK_NLP_NU * i);
    c->res->warmstart = smp;
    c->res->n_warmstart = ws->N + 1;
    return SKERRY_OK;
}

skerry_status sk_plan_step2(sk_plan_ctx *c)
{
    skerry_status st;
    double t0 = sk_planner_now(c->p);
    /* the warm start lives in the arena with the rest of the call's results */
    c->ws = SK_NEWZ(&c->p->arena, sk_warmstart, 1);
    if (!c->ws) return SKERRY_E_NOMEM;
    st = refine_path(c);
    if (st != SKERRY_OK) return st;
    st = build_warmstart(c);
    if (st != SKERRY_OK) return st;
    c->info->refine_ms = sk_planner_ms_since(c->p, t0);
    return SKERRY_OK;
}
