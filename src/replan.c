/* SPDX-License-Identifier: BSD-3-Clause */
/* The previous plan for replanning: storage, states on it, its time-shifted tail and
   the tail's energy. See replan.h. */
#include "replan.h"
#include "nlp.h"
#include "vessel.h"
#include "common.h"
#include <math.h>
#include <string.h>

static size_t round_up(size_t b) { return (b + SK_ALIGN - 1) / SK_ALIGN * SK_ALIGN; }

size_t sk_prev_slot_bytes(int max_intervals)
{
    size_t n = max_intervals > 0 ? (size_t)max_intervals : 1;
    size_t q = SK_PREV_PTS_PER_INTERVAL * n + 1, d = sizeof(double);
    /* x, u; z_l, z_u, lam_dyn, lam_cor (doubles); n_cor (bytes); each rounded up to
       the alignment the arena gives */
    return round_up(d * SK_NLP_NX * (n + 1)) + round_up(d * 2 * n) + 2 * round_up(d * 8 * (n + 1)) +
           round_up(d * SK_NLP_NX * n) + round_up(d * SK_PREV_HS_MAX * q) + round_up(q) +
           round_up(q) + round_up(d * 2 * SK_PREV_HS_MAX * q) + round_up(d * SK_PREV_HS_MAX * q);
}

skerry_status sk_prev_init(sk_prev_plan *pp, int cap, sk_arena *a)
{
    size_t q;
    if (!pp || !a || cap < 1) return SKERRY_E_ARG;
    memset(pp, 0, sizeof *pp);
    q = SK_PREV_PTS_PER_INTERVAL * (size_t)cap + 1;
    pp->x = SK_NEW(a, double, SK_NLP_NX * ((size_t)cap + 1));
    pp->u = SK_NEW(a, double, 2 * (size_t)cap);
    pp->z_l = SK_NEW(a, double, 8 * ((size_t)cap + 1));
    pp->z_u = SK_NEW(a, double, 8 * ((size_t)cap + 1));
    pp->lam_dyn = SK_NEW(a, double, SK_NLP_NX * (size_t)cap);
    pp->lam_cor = SK_NEW(a, double, SK_PREV_HS_MAX * q);
    pp->n_cor = SK_NEW(a, unsigned char, q);
    pp->hs_n = SK_NEW(a, unsigned char, q);
    pp->hs_a = SK_NEW(a, double, 2 * SK_PREV_HS_MAX * q);
    pp->hs_b = SK_NEW(a, double, SK_PREV_HS_MAX * q);
    if (!pp->x || !pp->u || !pp->z_l || !pp->z_u || !pp->lam_dyn || !pp->lam_cor ||
        !pp->n_cor || !pp->hs_n || !pp->hs_a || !pp->hs_b) {
        memset(pp, 0, sizeof *pp);
        return SKERRY_E_NOMEM;
    }
    pp->cap = cap;
    return SKERRY_OK;
}

skerry_status sk_prev_store(sk_prev_plan *pp, const double *w, int N, int S, double t0_s,
                            double t_max_s)
{
    int k;
    if (!pp || !w || !pp->x) return SKERRY_E_ARG;
    pp->valid = 0;
    pp->has_mult = 0;
    pp->has_cor = 0;
    if (N < 1 || S < 1 || !(t_max_s > 0.0)) return SKERRY_E_ARG;
    if (N > pp->cap) return SKERRY_E_CAPACITY;
    for (k = 0; k <= N; k++) {
        memcpy(pp->x + SK_NLP_NX * k, w + 8 * k, SK_NLP_NX * sizeof(double));
        if (k < N) { pp->u[2 * k] = w[8 * k + 6]; pp->u[2 * k + 1] = w[8 * k + 7]; }
    }
    pp->N = N;
    pp->S = S;
    pp->t0_s = t0_s;
    pp->t_max_s = t_max_s;
    pp->valid = 1;
    return SKERRY_OK;
}

/* Simulates from node k with input u_k for tau seconds (0 <= tau <= dt) with RK4
   steps of at most the solution's substep h: whole substeps, then the remainder. */
static void from_node(const sk_prev_plan *pp, const skerry_vessel_params *v, int k,
                      double tau, double x[SK_NLP_NX])
{
    double dt = pp->t_max_s / pp->N, h = dt / pp->S;
    int whole = (int)floor(tau / h + 1e-12), j;
    double rest;
    if (whole > pp->S) whole = pp->S;
    rest = tau - whole * h;
    memcpy(x, pp->x + SK_NLP_NX * k, SK_NLP_NX * sizeof(double));
    for (j = 0; j < whole; j++) sk_vessel_rk4(v, x, pp->u + 2 * k, h, 1, x);
    if (rest > 1e-12 * dt) sk_vessel_rk4(v, x, pp->u + 2 * k, rest, 1, x);
}

/* interval containing clock time t and the time into it */
static int locate(const sk_prev_plan *pp, double t_s, double *tau)
{
    double dt = pp->t_max_s / pp->N, rel = t_s - pp->t0_s;
    int k;
    if (rel <= 0.0) { *tau = 0.0; return 0; }
    if (rel >= pp->t_max_s) { *tau = dt; return pp->N - 1; }
    k = (int)floor(rel / dt);
    if (k > pp->N - 1) k = pp->N - 1;
    if (k < 0) k = 0;
    *tau = rel - k * dt;
    if (*tau < 0.0) *tau = 0.0;
    if (*tau > dt) *tau = dt;
    return k;
}

void sk_prev_state(const sk_prev_plan *pp, const skerry_vessel_params *v, double t_s,
                   double x[SK_NLP_NX], double XN[2])
{
    double tau, dt = pp->t_max_s / pp->N;
    int k = locate(pp, t_s, &tau);
    if (t_s - pp->t0_s >= pp->t_max_s) {
        memcpy(x, pp->x + SK_NLP_NX * pp->N, SK_NLP_NX * sizeof(double));
    } else if (tau >= dt) {
        memcpy(x, pp->x + SK_NLP_NX * (k + 1), SK_NLP_NX * sizeof(double));
    } else {
        from_node(pp, v, k, tau, x);
    }
    if (XN) { XN[0] = pp->u[2 * k]; XN[1] = pp->u[2 * k + 1]; }
}

void sk_prev_tail(const sk_prev_plan *pp, const skerry_vessel_params *v, double t_s,
                  int N2, const double x_start[SK_NLP_NX], double *xg, double *ug)
{
    double t_end = pp->t0_s + pp->t_max_s, D = (t_end - t_s) / N2, dt = pp->t_max_s / pp->N;
    double off[SK_NLP_NX], T_m = SK_PREV_MERGE_S;
    int k, i;
    if (T_m > 0.5 * (t_end - t_s)) T_m = 0.5 * (t_end - t_s);
    sk_prev_state(pp, v, t_s, off, NULL);
    for (i = 0; i < SK_NLP_NX; i++) off[i] = x_start[i] - off[i];
    off[2] -= 2.0 * SK_PI * floor(off[2] / (2.0 * SK_PI) + 0.5);
    for (k = 0; k <= N2; k++) {
        double tk = k == N2 ? t_end : t_s + k * D;
        if (k == 0) memcpy(xg, x_start, SK_NLP_NX * sizeof(double));
        else {
            double s = (tk - t_s) / T_m;
            sk_prev_state(pp, v, tk, xg + SK_NLP_NX * k, NULL);
            for (i = 0; i < SK_NLP_NX && k < N2 && s < 1.0; i++)
                xg[6 * k + i] += (1.0 - s * s * (3.0 - 2.0 * s)) * off[i];
        }
        if (k < N2) {
            /* time average of the piecewise-constant previous input over
               [tk, tk + D] */
            double a = tk - pp->t0_s, b = (k + 1 == N2 ? t_end : tk + D) - pp->t0_s;
            double X = 0.0, Nm = 0.0, span = b - a;
            int j0 = (int)floor(a / dt), j1 = (int)floor(b / dt), j;
            if (j0 < 0) j0 = 0;
            if (j1 > pp->N - 1) j1 = pp->N - 1;
            for (j = j0; j <= j1; j++) {
                double lo = j * dt, hi = (j + 1) * dt, w;
                if (lo < a) lo = a;
                if (hi > b) hi = b;
                w = hi - lo;
                if (w <= 0.0) continue;
                X += w * pp->u[2 * j];
                Nm += w * pp->u[2 * j + 1];
            }
            if (span > 0.0) { X /= span; Nm /= span; }
            else { X = pp->u[2 * j0]; Nm = pp->u[2 * j0 + 1]; }
            ug[2 * k] = X;
            ug[2 * k + 1] = Nm;
        }
    }
}

static double power(const double x[SK_NLP_NX], const double XN[2])
{
    return fabs(XN[0] * x[3]) + fabs(XN[1] * x[5]);
}

/* RK4 step of (x, E) over h with E' = |X u| + |N r| (exact |.|) */
static void rk4e(const skerry_vessel_params *v, double x[SK_NLP_NX], const double XN[2], double h,
                 double *E)
{
    double k1[SK_NLP_NX], k2[SK_NLP_NX], k3[SK_NLP_NX], k4[SK_NLP_NX], y[SK_NLP_NX];
    double p1, p2, p3, p4;
    int i;
    sk_vessel_rhs(v, x, XN, k1); p1 = power(x, XN);
    for (i = 0; i < SK_NLP_NX; i++) y[i] = x[i] + 0.5 * h * k1[i];
    sk_vessel_rhs(v, y, XN, k2); p2 = power(y, XN);
    for (i = 0; i < SK_NLP_NX; i++) y[i] = x[i] + 0.5 * h * k2[i];
    sk_vessel_rhs(v, y, XN, k3); p3 = power(y, XN);
    for (i = 0; i < SK_NLP_NX; i++) y[i] = x[i] + h * k3[i];
    sk_vessel_rhs(v, y, XN, k4); p4 = power(y, XN);
    for (i = 0; i < SK_NLP_NX; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    *E += h / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
}

double sk_prev_tail_energy(const sk_prev_plan *pp, const skerry_vessel_params *v, double t_s)
{
    double dt = pp->t_max_s / pp->N, h = dt / pp->S, tau, E = 0.0, x[SK_NLP_NX];
    int k = locate(pp, t_s, &tau), j;
    if (t_s - pp->t0_s >= pp->t_max_s) return 0.0;
    /* the rest of interval k from t_s: first up to the next substep boundary, then
       whole substeps (the grid of the solution's own quadrature) */
    from_node(pp, v, k, tau, x);
    {
        double to_next = h * ceil(tau / h - 1e-12) - tau;
        int m;
        if (to_next > 1e-12 * dt) rk4e(v, x, pp->u + 2 * k, to_next, &E);
        m = (int)floor((dt - tau - to_next) / h + 0.5);
        for (j = 0; j < m; j++) rk4e(v, x, pp->u + 2 * k, h, &E);
    }
    for (k = k + 1; k < pp->N; k++) {
        memcpy(x, pp->x + SK_NLP_NX * k, sizeof x);
        for (j = 0; j < pp->S; j++) rk4e(v, x, pp->u + 2 * k, h, &E);
    }
    return E;
}

int sk_prev_same_vessel(const skerry_vessel_params *a, const skerry_vessel_params *b)
{
    int i, k;
    for (i = 0; i < 9; i++)
        if (a->M[i] != b->M[i] || a->D_lin[i] != b->D_lin[i]) return 0;
    for (k = 0; k < 3; k++)
        for (i = 0; i < 9; i++)
            if (a->D_abs[k][i] != b->D_abs[k][i] || a->D_sq[k][i] != b->D_sq[k][i]) return 0;
    return a->X_min_N == b->X_min_N && a->X_max_N == b->X_max_N &&
           a->N_min_Nm == b->N_min_Nm && a->N_max_Nm == b->N_max_Nm &&
           a->u_min_mps == b->u_min_mps && a->u_max_mps == b->u_max_mps &&
           a->v_max_mps == b->v_max_mps && a->r_max_radps == b->r_max_radps &&
           a->length_m == b->length_m && a->beam_m == b->beam_m &&
           a->eps_abs_mps == b->eps_abs_mps;
}
