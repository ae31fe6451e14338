/* SPDX-License-Identifier: BSD-3-Clause */
/* The previous plan, kept for replanning (skerry_replan).
 *
 * A verified step-3 solution is copied into one of two slots reserved right after the
 * map region (so a plan call, which resets the work area, cannot overwrite it): the
 * shooting nodes x_0..x_N and inputs u_0..u_{N-1}, the clock time of node 0 (t0_s, on
 * the clock of the first plan of the chain: a replan at t_s starts its own clock
 * there), the duration, and what the solution was planned for (goal, clearance, cost
 * weights, the vessel's parameters, the map's generation). A replan reads the current
 * slot and writes the other one; only a replan that returns a verified solution makes
 * the other slot current, so bad input or a failed replan leaves the previous plan as
 * it was.
 *
 * Between nodes the previous solution is the vessel model driven by the interval's
 * constant input from the node (RK4 substeps of t_max / (N S), as the NLP and the
 * returned trajectory do): sk_prev_state gives the state at any time on it, and
 * sk_prev_tail the time-shifted tail on a new uniform grid over [t_s, t_end] (the
 * replan's initial point: by Bellman's principle the tail of an optimum is optimal
 * for the tail problem, so only the change of grid is left to correct).
 *
 * Memory: sk_prev_slot_bytes(max_intervals) per slot, from the arena, allocated when
 * a map is loaded. Nothing else allocated. */
#ifndef SK_REPLAN_H
#define SK_REPLAN_H
#include "skerry_stage.h"
#include "arena.h"

typedef struct sk_prev_plan {
    int valid;              /* 1: holds a verified solution */
    int cap;                /* intervals the arrays hold */
    int N, S;               /* intervals and RK4 substeps per interval */
    double t0_s;            /* clock time of node 0 */
    double t_max_s;         /* duration: node k at t0_s + k t_max_s / N */
    double *x;              /* (cap + 1) * 6 node states */
    double *u;              /* cap * 2 interval inputs */
    /* what it was planned for */
    double goal_north_m, goal_east_m;
    int goal_heading_set;
    double goal_psi_rad;    /* as asked (any 2 pi branch) */
    double goal_u_mps;
    double clearance_m;
    double K_e, K_t_W, sigma_r_rad;
    unsigned map_gen;       /* generation of the map it was planned on */
    skerry_vessel_params vessel;   /* copy (compared field by field with the next) */
    double energy_J;        /* its energy, J */
    /* the solution's multipliers (for a warm replan's warm-started back end) */
    int has_mult;           /* 1: the arrays below hold the solution's */
    double *z_l, *z_u;      /* (cap + 1) * 8: bound multipliers of node k's x_k, u_k */
    double *lam_dyn;        /* cap * 6: dynamics rows of interval k */
    double *lam_cor;        /* (SK_PREV_PTS_PER_INTERVAL cap + 1) * SK_PREV_HS_MAX:
                               corridor rows of constrained point q (q = k S + j) */
    unsigned char *n_cor;   /* rows of point q (0..SK_PREV_HS_MAX) */
    int npts;               /* N S + 1 */
    /* its corridors (a warm replan keeps those its guess points still satisfy) */
    int has_cor;
    unsigned char *hs_n;    /* halfspaces of point q */
    double *hs_a, *hs_b;    /* 2 and 1 per halfspace, SK_PREV_HS_MAX per point */
} sk_prev_plan;

/* corridor points per interval and rows per point the slot keeps multipliers for
   (the planner's budgets: N S <= 4 max_intervals, at most 6 + 4 halfspaces a point) */
#define SK_PREV_PTS_PER_INTERVAL 4
#define SK_PREV_HS_MAX 10   /* 6 land halfspaces + 4 trust-box sides */

/* Bytes of one slot's arrays for max_intervals (alignment included): 64 B per
   interval of nodes and inputs, 496 B of multipliers, 960 B of corridors, 8 B of
   counts. */
size_t sk_prev_slot_bytes(int max_intervals);
/* Empty slot with arrays for cap intervals from the arena; SKERRY_E_NOMEM. */
skerry_status sk_prev_init(sk_prev_plan *pp, int cap, sk_arena *a);
/* Copies a solution w (stage-wise, nlp.h layout: x_k at 8k, u_k at 8k + 6) into the
   slot; SKERRY_E_CAPACITY if N > cap (the slot is then left invalid). The "planned
   for" fields are the caller's to fill. */
skerry_status sk_prev_store(sk_prev_plan *pp, const double *w, int N, int S, double t0_s,
                            double t_max_s);

/* State and input at clock time t_s on the previous solution (t_s clamped to its
   span). */
void sk_prev_state(const sk_prev_plan *pp, const skerry_vessel_params *v, double t_s,
                   double x[6], double XN[2]);
/* The tail on N2 uniform intervals over [t_s, t0 + t_max]: node states xg
   ((N2 + 1) * 6, node k at t_s + k (t_end - t_s) / N2; node 0 = x_start) and interval
   inputs ug (N2 * 2: the time average of the previous inputs over the interval, so
   the impulse is kept). When x_start is off the previous solution, the offset
   (position, heading, velocities) is carried into the following nodes and faded out
   by a smoothstep over SK_PREV_MERGE_S (at most half the tail): a guess that merges
   back, instead of a jump in interval 0 that the projection turns into a sharp
   S-bend. Headline at 300 s, offset -30 m north, +20 deg (plan_cli): 12 Ipopt
   iterations with the jump, 9 / 10 / 5 / 5 / 5 with 20 / 40 / 120 / 200 / 300 s. */
#define SK_PREV_MERGE_S 200.0
void sk_prev_tail(const sk_prev_plan *pp, const skerry_vessel_params *v, double t_s,
                  int N2, const double x_start[6], double *xg, double *ug);
/* Energy integral |X u| + |N r| dt of the previous solution from t_s to its end, by
   RK4 with the energy as a seventh state (as the NLP's report), J. */
double sk_prev_tail_energy(const sk_prev_plan *pp, const skerry_vessel_params *v,
                           double t_s);
/* 1 if the two vessels have the same parameters (a replan with another vessel
   does not reuse the previous plan). */
int sk_prev_same_vessel(const skerry_vessel_params *a, const skerry_vessel_params *b);

#endif
