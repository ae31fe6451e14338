/* The plan call's context and its steps (private).

   skerry_plan (planner_plan.c) checks the request, prepares the context and runs
   the steps in order; each step reads what the earlier ones left in the context
   and fills its own part of the result and the info:

     step 1  sk_plan_step1  roadmap + search        planner_step1.c   path
     step 2  sk_plan_step2  refinement + warm start  planner_step2.c   refined, ws
     step 3  sk_plan_step3  the optimal control      planner_step3.c   trajectory

   Link order (no cycles): planner_plan -> planner_step{1,2,3} -> planner_verify ->
   planner_ctx -> planner (lifecycle). */
#ifndef SK_PLANNER_STEPS_H
#define SK_PLANNER_STEPS_H
#include "planner_int.h"
#include "warmstart.h"

/* info.roadmap_kind of a plug-in roadmap builder (the built-ins use skerry_roadmap_kind) */
#define SK_ROADMAP_KIND_PLUGIN 2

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
} sk_plan_ctx;

/* Step 1: roadmap + search. Fills c->path, res->roadmap_path, the planner's public
   roadmap and the step-1 fields of info. */
skerry_status sk_plan_step1(sk_plan_ctx *c);
/* Step 2: refinement + warm start. Fills c->refined, c->ws, res->refined_path,
   res->warmstart and the step-2 fields of info. */
skerry_status sk_plan_step2(sk_plan_ctx *c);
/* Step 3: corridors, NLP, projection, back end, verification, fallbacks. Fills
   res->trajectory and the step-3 and verification fields of info. */
skerry_status sk_plan_step3(sk_plan_ctx *c);

/* ---- context helpers (planner_ctx.c) ---- */
/* The vessel of the settings (or the built-in Telemetron), copied into the arena and
   prepared; SKERRY_E_ARG if its parameters are unusable. */
skerry_status sk_plan_vessel(sk_plan_ctx *c, skerry_vessel_params **out);
double sk_plan_hull_radius(const skerry_vessel_params *v);
/* Names the limit in info->capacity_limit. */
void sk_plan_set_limit(skerry_info *info, const char *name);
/* One public sample from a state x = (north, east, psi, u, v, r) and inputs (X, N). */
void sk_plan_fill_sample(skerry_sample *o, double t, const double x[6], const double XN[2]);

/* ---- verification of step 3's answers (planner_verify.c) ----
   Host builds use src/host/verify.c (fine RK4 + analytic footprint distance + swept
   libccd tests); bare-metal builds a portable conservative disc check. */
typedef struct sk_verify_out {
    int ok;
    double min_clearance_m, goal_error_m, energy_J;
} sk_verify_out;

/* The NLP point w (N intervals, final time t_max) simulated from the start pose. */
skerry_status sk_plan_verify_solution(sk_plan_ctx *c, const skerry_vessel_params *v,
                                      const double *w, int N, double t_max,
                                      sk_verify_out *vo);
/* Poses only (the warm-start fallback): clearance and goal error of n samples. */
skerry_status sk_plan_verify_samples(sk_plan_ctx *c, const skerry_vessel_params *v,
                                     const skerry_sample *smp, int n, sk_verify_out *vo);

#endif
