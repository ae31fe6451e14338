/* The plan call's working state, shared by the step functions of the planner
   (planner_plan.c: validation and step 1; planner_steps.c: steps 2 and 3). */
#ifndef SK_PLANNER_STEPS_H
#define SK_PLANNER_STEPS_H
#include "planner_int.h"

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
    int npath; sk_vec2 *path;  /* A* waypoints, start first, goal last */
    /* step 2 (filled by sk_plan_step2) */
    int nrefined; sk_vec2 *refined;
    void *step2;               /* step-2 state for step 3 (warm start) */
} sk_plan_ctx;

/* Step 2: refinement + warm start. Fills res->refined_path, res->warmstart and the
   step-2 fields of info. */
skerry_status sk_plan_step2(sk_plan_ctx *c);
/* Step 3: corridors, NLP, projection, back end, verification, fallbacks. Fills
   res->trajectory and the step-3 and verification fields of info. */
skerry_status sk_plan_step3(sk_plan_ctx *c);

/* The vessel of the settings (or the built-in Telemetron), copied into the arena and
   prepared; SKERRY_E_ARG if its parameters are unusable. */
skerry_status sk_plan_vessel(sk_plan_ctx *c, skerry_vessel_params **out);
double sk_plan_hull_radius(const skerry_vessel_params *v);
/* Interval cap of the warm-start grid: max_intervals, or max_path when max_intervals
   is 0 (steps 1-2 only); *name = the limit to name in info->capacity_limit. */
int sk_plan_ws_cap(const skerry_limits *lim, const char **name);
/* Names the limit in info->capacity_limit. */
void sk_plan_set_limit(skerry_info *info, const char *name);

#endif
