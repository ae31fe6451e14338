/* SPDX-License-Identifier: BSD-3-Clause */
/* The verification stage: is a step-3 answer safe to hand out?

   Two implementations behind one struct, as the roadmap builder and the NLP back end:
     sk_verifier_footprint()  host (src/host/verify_footprint.c): src/host/verify.c's
                              fine RK4 per interval, analytic hull-footprint distance
                              and swept libccd tests
     sk_verifier_disc()       portable (src/verify_disc.c): one fine RK4 simulation
                              and a conservative disc bound of the hull
   The planner takes the host one on hosts and the portable one with SKERRY_NO_HOST
   (planner_stages.c); tests run both on the host. */
#ifndef SK_VERIFIER_H
#define SK_VERIFIER_H
#include "skerry_stage.h"
#include "arena.h"
#include "map.h"
#include "edge_index.h"
#include "budget.h"

/* What is verified against. */
typedef struct sk_verify_job {
    const skerry_vessel_params *vessel;
    const sk_map *map;
    sk_edge_index *ix;         /* its queries write stamp scratch */
    double x0[6];              /* the requested start state */
    double goal[2];            /* north, east */
    double clearance_m;        /* required clearance of the hull footprint */
    double r_hull;             /* half the hull footprint diagonal */
    sk_budget *budget;         /* polled during the check (NULL: none); when it stops
                                  the check, ok = 0 and the budget says why */
} sk_verify_job;

/* The verdict: ok, the clearance found and the goal error (-1: not measured). */
typedef struct sk_verify_out {
    int ok;
    double min_clearance_m, goal_error_m, energy_J;
    const char *why;           /* the first failed check, or "" */
} sk_verify_out;

typedef struct sk_verifier {
    const char *name;
    /* The NLP point w (SK_NLP_XI/UI layout, N intervals of t_max / N) flown from
       x0 with its inputs. SKERRY_E_NOMEM stops the plan; any other status is a
       verdict in vo (ok = 0 when the check could not run). */
    skerry_status (*solution)(const sk_verify_job *job, const double *w, int N,
                              double t_max_s, sk_arena *a, sk_verify_out *vo);
    /* Poses only (the warm-start fallback): the n samples' clearance and goal error. */
    skerry_status (*samples)(const sk_verify_job *job, const skerry_sample *smp, int n,
                             sk_arena *a, sk_verify_out *vo);
} sk_verifier;

const sk_verifier *sk_verifier_disc(void);
#ifndef SKERRY_NO_HOST
const sk_verifier *sk_verifier_footprint(void);
#endif

#endif
