/* SPDX-License-Identifier: BSD-3-Clause */
/* The plan call's context and its steps (private).

   skerry_plan (planner_plan.c) checks the request, prepares the context and runs
   the steps in order; each step reads what the earlier ones left in the context
   and fills its own part of the result and the info:

     step 1  sk_plan_step1  roadmap + search        planner_step1.c   path
     step 2  sk_plan_step2  refinement + warm start  planner_step2.c   refined, ws
     step 3  sk_plan_step3  the optimal control      planner_step3.c   trajectory

   Link order (no cycles): planner_replan -> planner_plan -> planner_step{1,2,3} ->
   planner_prev -> planner_verify -> planner_ctx -> planner (lifecycle). */
#ifndef SK_PLANNER_STEPS_H
#define SK_PLANNER_STEPS_H
#include "planner_int.h"
#include "warmstart.h"
#include "verifier.h"
#include "project.h"
#include "nlp.h"
#include "corridor.h"
#include "budget.h"

typedef struct sk_plan_ctx {
    skerry_planner *p;
    const skerry_settings *s;
    const skerry_pose *start_pose, *goal_pose;
    skerry_result *res;
    skerry_info *info;
    double t0;                 /* port clock at the start of the call, s */
    sk_vec2 start, goal;
    skerry_vessel_params *vessel;  /* prepared copy in the arena */
    double r_hull;             /* half the hull footprint diagonal, m */
    double c_eff;              /* clearance of the reference point: clearance_m + r_hull */
    /* step 1 */
    int npath; sk_vec2 *path;  /* search waypoints, start first, goal last */
    /* step 2 */
    int nrefined; sk_vec2 *refined;
    sk_warmstart *ws;          /* the warm start on the shooting grid (in the arena) */
    /* replanning (planner_replan.c) */
    double clock0_s;           /* clock time of the start: sample times are offset by
                                  it (0 for skerry_plan, t_s for skerry_replan) */
    const double *tail_x, *tail_u;  /* warm replan: the previous plan's tail as the
                                  step-3 guess on tail_N intervals over tail_t_max_s
                                  (steps 1-2 do not run; no warm-start fallback) */
    int tail_N;
    double tail_t_max_s;
    int kept;                  /* 1: step 3 stored its solution in the slot that is not
                                  current (made current if the call succeeds) */
    int warm;                  /* 1: a warm replan (step 3 alone on the tail) */
    double start_clear_m;      /* > 0: the start lies inside the clearance band; the
                                  verification asks this clearance (the start's own)
                                  until relax_until_s after the start, the full one
                                  after it (planner_plan.c, planner_verify.c) */
    double relax_until_s;      /* relative to the start of this call, s */
    /* the call's budget and cancel hook (budget.h): every step and phase checks it */
    sk_budget budget;
} sk_plan_ctx;

/* The status of a plan that the budget or the cancel hook stopped before a usable
   trajectory: SKERRY_E_CANCELLED or SKERRY_E_BUDGET. */
skerry_status sk_plan_budget_status(const sk_plan_ctx *c);

/* Step 1: roadmap + search. Fills c->path, res->roadmap_path, the planner's public
   roadmap and the step-1 fields of info. */
skerry_status sk_plan_step1(sk_plan_ctx *c);
/* Step 2: refinement + warm start. Fills c->refined, c->ws, res->refined_path,
   res->warmstart and the step-2 fields of info. */
skerry_status sk_plan_step2(sk_plan_ctx *c);
/* Step 3: corridors, NLP, projection, back end, verification, fallbacks. Fills
   res->trajectory and the step-3 and verification fields of info. */
skerry_status sk_plan_step3(sk_plan_ctx *c);

/* ---- replanning (planner_replan.c) ---- */
/* Keeps a verified step-3 solution w (N intervals of S substeps over t_max) as the
   previous plan: into the slot that is not current, which then becomes current. */
void sk_plan_keep(sk_plan_ctx *c, const double *w, int N, int S, double t_max,
                  const skerry_nlp_problem *prob, const struct sk_nlp *nlp,
                  const sk_corridor *cor);
/* Warm replan: the corridors of the previous plan where they still hold (the new
   guess point pts[q] satisfies every halfspace the previous plan had at the same
   time), the freshly built ones (*cor) elsewhere; *cor is replaced by the merge (in
   the arena). *kept = points that kept the previous corridor. */
skerry_status sk_plan_tail_corridor(const sk_plan_ctx *c, sk_corridor *cor, const sk_vec2 *pts,
                                    int N2, int S2, int *kept);
/* Warm replan: the previous solution's multipliers moved onto the tail problem
   (prob's mult arrays, zero where nothing maps; prob->warm_start = 1 when there
   were any). */
void sk_plan_tail_mult(const sk_plan_ctx *c, skerry_nlp_problem *prob,
                       const struct sk_nlp *nlp, int N2, int S2);
/* Makes the kept solution the previous plan when the call's status st is SKERRY_OK
   or SKERRY_W_BUDGET. */
void sk_plan_keep_commit(skerry_planner *p, const sk_plan_ctx *c, skerry_status st);
/* skerry_plan's body with the clock of the start at clock0_s; warm = 1: the warm
   replan (the previous plan's tail from clock0_s as step 3's guess, no steps 1-2);
   res and info are filled (not cleared), the status is returned. */
skerry_status sk_plan_run(skerry_planner *p, const skerry_pose *start,
                          const skerry_pose *goal, const skerry_settings *s,
                          skerry_result *res, skerry_info *info, double clock0_s, int warm);
/* Warm replan: the tail of the previous plan from c->clock0_s into c->tail_* (in the
   arena). */
skerry_status sk_plan_tail(sk_plan_ctx *c);
/* The start state within the vessel's limits, goal velocities that can be honoured:
   SKERRY_E_START / SKERRY_E_GOAL with info->detail otherwise. */
skerry_status sk_plan_check_states(sk_plan_ctx *c);

/* The pool's room for the back end's option lines: skerry's defaults (under 1024
   bytes, checked in planner_step3.c) and the caller's (at most SKERRY_OPTIONS_MAX). */
#define SK_OPTION_LINES_DEFAULTS_MAX 1024
#define SK_OPTION_LINES_MAX (SK_OPTION_LINES_DEFAULTS_MAX + SKERRY_OPTIONS_MAX + 2)

/* The seal skerry_memsize_for puts on fitted limits (planner_mem.c): a hash of
   every field but the seal, never 0. */
unsigned long sk_limits_seal(const skerry_limits *lim);

/* ---- context helpers (planner_ctx.c) ---- */
/* The vessel of the settings (or the built-in Telemetron), copied into the arena and
   prepared; SKERRY_E_ARG if its parameters are unusable. */
skerry_status sk_plan_vessel(sk_plan_ctx *c, skerry_vessel_params **out);
double sk_plan_hull_radius(const skerry_vessel_params *v);
/* The back-end options in force: settings.backend_options, each field left 0 (NULL)
   taken from its 0.1 field (ipopt_max_iter, verbose, lbfgs, ipopt_options). */
void sk_plan_backend_options(const skerry_settings *s, skerry_backend_options *o);
/* Names the limit that ran out: info->limit and info->capacity_limit. */
void sk_plan_set_limit(skerry_info *info, skerry_limit l);
/* info->detail = text (cut to fit). */
void sk_plan_set_detail(skerry_info *info, const char *text);
/* info->detail for a t_max set shorter than the shortest feasible one. */
void sk_plan_detail_tmax(skerry_info *info, double t_max_s, double t_min_s);
/* One public sample from a state x = (north, east, psi, u, v, r) and inputs (X, N). */
void sk_plan_fill_sample(skerry_sample *o, double t, const double x[SK_NLP_NX],
                         const double XN[SK_NLP_NU]);

/* ---- the built-in stages (planner_stages.c: host or bare metal) ---- */
/* The settings' back end, else the built-in (Ipopt on hosts, the native one on bare metal). */
const struct skerry_nlp_backend *sk_plan_backend(const skerry_settings *s);
/* info.nlp_backend: "ipopt", "native" or "plug-in". */
const char *sk_plan_backend_name(const struct skerry_nlp_backend *be);
/* The projection (NULL on bare metal) and the verification of step 3. */
const sk_projector *sk_plan_projector(void);
const sk_verifier *sk_plan_verifier(void);

/* ---- verification of step 3's answers (planner_verify.c) ---- */
/* The NLP point w (N intervals, final time t_max), each interval flown from its node
   (the first from the start pose), the node gaps bounded (verify.h). Polls the
   call's budget: when it ends the check, vo->ok = 0 and the budget says so. */
skerry_status sk_plan_verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                      const double *w, int N, double t_max,
                                      sk_verify_out *vo);
/* Poses only (the warm-start fallback): clearance, goal error and the vessel's state
   and input bounds at n samples; vo->why names the first failed check. */
skerry_status sk_plan_verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const skerry_sample *smp, int n, sk_verify_out *vo);

#endif
