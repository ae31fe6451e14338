/* SPDX-License-Identifier: BSD-3-Clause */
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
#include "common.h"
#include <math.h>
#include <string.h>


/* the previous interval new interval 0 starts in (nearest node) */
static int tail_shift(const sk_prev_plan *pp, double t_s)
{
    int shift = (int)floor((t_s - pp->t0_s) / (pp->t_max_s / pp->N) + 0.5);
    return shift < 0 ? 0 : shift;
}


/* The NLP's rows (nlp.h): interval k has the corridor rows of its points k S + j
   (j >= 1 for k = 0: x_0 is fixed), its state rows (u, v, r at the substep points),
   then its 6 dynamics rows. */
static void keep_mult(sk_prev_plan *pp, const skerry_nlp_problem *prob, const sk_nlp *nlp,
                      int N, int S)
{
    int k, j, i, r = 0;
    pp->has_mult = 0;
    if (!prob || !prob->mult_g || !prob->mult_w_l || !prob->mult_w_u || !nlp ||
        N * S > SK_PREV_PTS_PER_INTERVAL * pp->cap)
        return;
    for (k = 0; k <= N; k++)
        for (i = 0; i < 8; i++) {
            int v = 8 * k + i, ok = k < N || i < 6;
            pp->z_l[v] = ok ? prob->mult_w_l[v] : 0.0;
            pp->z_u[v] = ok ? prob->mult_w_u[v] : 0.0;
        }
    memset(pp->n_cor, 0, (size_t)(N * S + 1));
    for (k = 0; k < N; k++) {
        for (j = (k == 0 ? 1 : 0); j < S; j++) {
            int q = k * S + j, nh = sk_nlp_point_rows(nlp, q), h;
            if (nh > SK_PREV_HS_MAX) return;
            pp->n_cor[q] = (unsigned char)nh;
            for (h = 0; h < nh; h++) pp->lam_cor[SK_PREV_HS_MAX * q + h] = prob->mult_g[r + h];
            r += nh;
        }
        r += sk_nlp_state_rows(nlp);   /* not kept: rarely active, zero on a replan */
        for (i = 0; i < SK_NLP_NX; i++) pp->lam_dyn[SK_NLP_NX * k + i] = prob->mult_g[r + i];
        r += 6;
    }
    if (r != prob->m) return;
    pp->npts = N * S + 1;
    pp->has_mult = 1;
}

void sk_plan_tail_mult(const sk_plan_ctx *c, skerry_nlp_problem *prob, const sk_nlp *nlp,
                       int N2, int S2)
{
    const skerry_planner *p = c->p;
    const sk_prev_plan *pp = &p->prev[p->prev_cur];
    double dt;
    int k, j, i, r = 0, shift, any = 0;
    prob->warm_start = 0;
    if (!pp->valid || !pp->has_mult || !prob->mult_g || !nlp) return;
    dt = pp->t_max_s / pp->N;
    (void)dt;
    shift = tail_shift(pp, c->clock0_s);
    for (k = 0; k <= N2 && k + shift <= pp->N; k++)
        for (i = 0; i < 8; i++) {
            int v = 8 * k + i, vo = 8 * (k + shift) + i;
            if (v >= prob->n || (k + shift == pp->N && i >= 6)) continue;
            prob->mult_w_l[v] = pp->z_l[vo];
            prob->mult_w_u[v] = pp->z_u[vo];
            any = 1;
        }
    for (k = 0; k < N2; k++) {
        int ko = k + shift;
        for (j = (k == 0 ? 1 : 0); j < S2; j++) {
            int q = k * S2 + j, nh = sk_nlp_point_rows(nlp, q), h;
            int qo = ko * pp->S + j;
            if (S2 == pp->S && ko < pp->N && pp->n_cor[qo] == nh)
                for (h = 0; h < nh; h++) prob->mult_g[r + h] = pp->lam_cor[SK_PREV_HS_MAX * qo + h];
            r += nh;
        }
        r += sk_nlp_state_rows(nlp);   /* their multipliers start at 0 */
        if (ko < pp->N)
            for (i = 0; i < SK_NLP_NX; i++) prob->mult_g[r + i] = pp->lam_dyn[SK_NLP_NX * ko + i];
        r += 6;
    }
    prob->warm_start = any && r == prob->m;
}

static void keep_corridor(sk_prev_plan *pp, const sk_corridor *cor)
{
    int q, h;
    pp->has_cor = 0;
    if (!cor || cor->npts > SK_PREV_PTS_PER_INTERVAL * pp->cap + 1) return;
    for (q = 0; q < cor->npts; q++) {
        int n = cor->hs_start[q + 1] - cor->hs_start[q];
        if (n > SK_PREV_HS_MAX) return;
        pp->hs_n[q] = (unsigned char)n;
        for (h = 0; h < n; h++) {
            int hh = cor->hs_start[q] + h, o = SK_PREV_HS_MAX * q + h;
            pp->hs_a[2 * o] = cor->a[2 * hh];
            pp->hs_a[2 * o + 1] = cor->a[2 * hh + 1];
            pp->hs_b[o] = cor->b[hh];
        }
    }
    pp->has_cor = 1;
}

skerry_status sk_plan_tail_corridor(const sk_plan_ctx *c, sk_corridor *cor, const sk_vec2 *pts,
                                    int N2, int S2, int *kept)
{
    const skerry_planner *p = c->p;
    const sk_prev_plan *pp = &p->prev[p->prev_cur];
    sk_arena *a = (sk_arena *)&c->p->arena;
    sk_corridor m;
    int q, h, shift, nhs = 0, npts = N2 * S2 + 1, *use;
    *kept = 0;
    if (!pp->valid || !pp->has_cor || S2 != pp->S) return SKERRY_OK;
    shift = tail_shift(pp, c->clock0_s);
    use = SK_NEW(a, int, npts);
    if (!use) return SKERRY_E_NOMEM;
    for (q = 0; q < npts; q++) {
        int qo = shift * pp->S + q, ok = qo < pp->npts && pp->hs_n[qo] > 0 && q > 0 && q < npts - 1;
        for (h = 0; ok && h < pp->hs_n[qo]; h++) {
            int o = SK_PREV_HS_MAX * qo + h;
            if (pp->hs_a[2 * o] * pts[q].x + pp->hs_a[2 * o + 1] * pts[q].y > pp->hs_b[o]) ok = 0;
        }
        use[q] = ok ? qo : -1;
        nhs += ok ? pp->hs_n[qo] : cor->hs_start[q + 1] - cor->hs_start[q];
        *kept += ok;
    }
    memset(&m, 0, sizeof m);
    m.npts = npts;
    m.nhs = nhs;
    m.hs_start = SK_NEW(a, int, (size_t)npts + 1);
    m.a = SK_NEW(a, double, 2 * (size_t)(nhs > 0 ? nhs : 1));
    m.b = SK_NEW(a, double, (size_t)(nhs > 0 ? nhs : 1));
    /* implied sides (sk_corridor_build_reach) stay implied; kept ones become rows */
    m.implied = cor->implied ? SK_NEWZ(a, unsigned char, (size_t)(nhs > 0 ? nhs : 1)) : NULL;
    if (!m.hs_start || !m.a || !m.b || (cor->implied && !m.implied)) return SKERRY_E_NOMEM;
    m.hs_start[0] = 0;
    for (q = 0; q < npts; q++) {
        int k = m.hs_start[q];
        if (use[q] >= 0) {
            for (h = 0; h < pp->hs_n[use[q]]; h++, k++) {
                int o = SK_PREV_HS_MAX * use[q] + h;
                m.a[2 * k] = pp->hs_a[2 * o]; m.a[2 * k + 1] = pp->hs_a[2 * o + 1];
                m.b[k] = pp->hs_b[o];
            }
        } else {
            for (h = cor->hs_start[q]; h < cor->hs_start[q + 1]; h++, k++) {
                m.a[2 * k] = cor->a[2 * h]; m.a[2 * k + 1] = cor->a[2 * h + 1];
                m.b[k] = cor->b[h];
                if (m.implied) m.implied[k] = cor->implied[h];
            }
        }
        m.hs_start[q + 1] = k;
    }
    m.flag = cor->flag; m.trust = cor->trust;
    m.n_shifted = cor->n_shifted; m.n_shrunk = cor->n_shrunk;
    *cor = m;
    return SKERRY_OK;
}

void sk_plan_keep(sk_plan_ctx *c, const double *w, int N, int S, double t_max,
                  const skerry_nlp_problem *prob, const sk_nlp *nlp, const sk_corridor *cor)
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
    keep_mult(pp, prob, nlp, N, S);
    keep_corridor(pp, cor);
    c->kept = 1;
}

void sk_plan_keep_commit(skerry_planner *p, const sk_plan_ctx *c, skerry_status st)
{
    if (c->kept && (st == SKERRY_OK || st == SKERRY_W_BUDGET)) p->prev_cur = 1 - p->prev_cur;
}

/* The faded offset (sk_prev_tail) must not carry guess nodes into the clearance band
   where the previous solution was clear of it: the corridors built around such a node
   are relaxed to contain it (corridor.h: SHIFTED) and let the solution come as close
   (closed loop with a current towards the shore: 5 of 22 warm replans converged inside
   the band and fell back). A node that the offset brings closer to land than both
   c_eff + 1 m and the previous solution's node has its offset halved until it is not
   (at most 8 times, then the previous solution's state). The start node keeps the
   requested state; a start inside the band (start_clear_m) keeps the whole fade, which
   is its way out. */
static void pull_out_of_band(sk_plan_ctx *c, const sk_prev_plan *pp, double t_s, int N2,
                             double *xg)
{
    double t_end = pp->t0_s + pp->t_max_s, D = (t_end - t_s) / N2, x[6];
    double need = c->c_eff + 1.0;   /* as the corridors: c_eff + their margin */
    int k, i, h;
    for (k = 1; k < N2; k++) {
        double dq = sk_edge_index_point_dist(&c->p->ix, sk_v2(xg[6 * k], xg[6 * k + 1]), need);
        double dp;
        if (dq >= need) continue;
        sk_prev_state(pp, &pp->vessel, t_s + k * D, x, NULL);
        dp = sk_edge_index_point_dist(&c->p->ix, sk_v2(x[0], x[1]), need);
        if (dq >= dp) continue;            /* no closer than the previous solution */
        for (h = 0; h < 8; h++) {
            for (i = 0; i < 6; i++) xg[6 * k + i] = x[i] + 0.5 * (xg[6 * k + i] - x[i]);
            dq = sk_edge_index_point_dist(&c->p->ix, sk_v2(xg[6 * k], xg[6 * k + 1]), need);
            if (dq >= need || dq >= dp) break;
        }
        if (h == 8) memcpy(xg + 6 * k, x, sizeof x);
    }
}

skerry_status sk_plan_tail(sk_plan_ctx *c)
{
    skerry_planner *p = c->p;
    const sk_prev_plan *pp = &p->prev[p->prev_cur];
    const skerry_pose *a = c->start_pose;
    double t_s = c->clock0_s, t_end = pp->t0_s + pp->t_max_s, dt = pp->t_max_s / pp->N;
    double x0[SK_NLP_NX], *xg, *ug;
    int N2;
    if (!pp->valid) return SKERRY_E_INTERNAL;
    N2 = (int)floor((t_end - t_s) / dt + 0.5);
    if (N2 < 1) N2 = 1;
    if (N2 > p->lim.max_intervals) { sk_plan_set_limit(c->info, SKERRY_LIMIT_INTERVALS); return SKERRY_E_CAPACITY; }
    xg = SK_NEW(&p->arena, double, SK_NLP_NX * ((size_t)N2 + 1));
    ug = SK_NEW(&p->arena, double, 2 * ((size_t)N2 + 1));
    if (!xg || !ug) return SKERRY_E_NOMEM;
    x0[0] = a->north_m; x0[1] = a->east_m; x0[2] = a->psi_rad;
    x0[3] = a->u_mps; x0[4] = a->v_mps; x0[5] = a->r_radps;
    sk_prev_tail(pp, &pp->vessel, t_s, N2, x0, xg, ug);
    if (!(c->start_clear_m > 0.0)) pull_out_of_band(c, pp, t_s, N2, xg);
    ug[2 * N2] = ug[2 * N2 - 2]; ug[2 * N2 + 1] = ug[2 * N2 - 1];
    c->tail_x = xg;
    c->tail_u = ug;
    c->tail_N = N2;
    c->tail_t_max_s = t_end - t_s;
    if (c->start_clear_m > 0.0) {
        /* the start inside the clearance band: relaxed over the guess's merge window */
        c->relax_until_s = SK_PREV_MERGE_S < 0.5 * c->tail_t_max_s ? SK_PREV_MERGE_S
                                                                   : 0.5 * c->tail_t_max_s;
        c->info->relaxed_until_s = t_s + c->relax_until_s;
    }
    c->info->intervals = N2;
    c->info->t_max_s = t_end - t_s;
    return SKERRY_OK;
}

skerry_status skerry_plan_state_at(const skerry_planner *p, double t_s, skerry_pose *out,
                                   double *X_N, double *N_Nm)
{
    const sk_prev_plan *pp;
    double x[SK_NLP_NX], XN[SK_NLP_NU];
    if (!sk_planner_valid(p) || !out || !sk_finite(t_s)) return SKERRY_E_ARG;
    pp = &p->prev[p->prev_cur];
    if (!pp->valid) return SKERRY_E_ARG;
    sk_prev_state(pp, &pp->vessel, t_s, x, XN);
    out->north_m = x[0]; out->east_m = x[1]; out->psi_rad = x[2];
    out->u_mps = x[3]; out->v_mps = x[4]; out->r_radps = x[5];
    if (X_N) *X_N = XN[0];
    if (N_Nm) *N_Nm = XN[1];
    return SKERRY_OK;
}
