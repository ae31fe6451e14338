/* SPDX-License-Identifier: BSD-3-Clause */
/* Verification of a step-3 result (host build only: uses libccd).
 *
 * sk_verify_run simulates the optimal inputs (piecewise constant on N equal intervals of
 * t_max/N) with a fine classic RK4 of sk_vessel_rhs (each interval split into
 * M = ceil((t_max/N)/dt_fine) equal steps, so the shooting nodes fall on the fine grid)
 * in one of two modes:
 *   - SK_VERIFY_PER_INTERVAL (the default, and what the planner's `verified` means):
 *     interval k is flown from its planned node state x_k (interval 0 from the
 *     requested start state) with its planned input, and where it ends must lie
 *     within the gap bounds of node x_{k+1} (position gap_pos_m, heading gap_psi_rad,
 *     u and v gap_vel_mps, r gap_r_radps; the requested start against node 0 too).
 *     This is what an autopilot flies that follows the planned inputs and corrects a
 *     deviation of at most those bounds once per interval (about 5 s) with feedback on
 *     the planned states; it holds for open-loop unstable vessels (the ferry: sway-yaw
 *     eigenvalue near +0.85 1/s at 2.5 m/s), where one open-loop simulation of the
 *     whole plan drifts kilometres away on round-off alone. The step from an
 *     interval's end to the next node is part of the swept clearance check.
 *   - SK_VERIFY_OPEN_LOOP (and whenever node_states is NULL): one simulation of all
 *     inputs from the start state, no correction (stable vessels pass it too).
 * Checks along the simulated trajectory:
 *   - clearance of the hull footprint (length_m x beam_m rectangle about the body
 *     origin, rotated by psi) to the true map edges (land, holes, boundary):
 *       * analytic rectangle-segment distance at every fine sample (reported as
 *         min_clearance_m; 0 when the footprint touches an edge; minus the centre's
 *         distance to the coast when the centre is on land or outside the boundary;
 *         edges farther than clearance_m + SK_VERIFY_SEARCH_M are not searched, so
 *         the reported value is capped there);
 *       * between consecutive samples, libccd GJK intersection tests of the swept
 *         footprint (convex hull of the two rectangles, 8 points) against each nearby
 *         edge inflated by r = clearance_m - clear_tol_m into a capsule, approximated
 *         by the segment swept by the 32-gon inscribed in the radius-r disc: a hit
 *         proves the swept hull comes closer than r to the edge, no hit proves it
 *         keeps at least r cos(pi/32) = 0.995 r between the samples. Shapes are
 *         extruded to thin prisms in z so the 3D GJK never sees a zero-volume
 *         Minkowski difference. EPA / MPR are not used (EPA mis-measures zero-width shapes; MPR needs centre callbacks);
 *   - the goal position error at t_max and the final speed |nu(t_max)|;
 *   - state bounds (u, |v|, |r| with a relative tolerance bound_tol) along the samples
 *     and input bounds of the given inputs;
 *   - the max defect between the simulated states at the nodes and the NLP's node
 *     states (any component; open loop: reported only; per interval: the node gaps,
 *     part of the verdict through the gap bounds).
 * verified = 1 iff min_clearance_m >= clearance_m - clear_tol_m and no swept GJK test
 * hit and goal_error_m <= goal_tol_m and bounds are ok and the start is in water and
 * (per interval) every node gap is within its bound.
 *
 * The |.| inside the damping is the model's smooth one (eps_abs_mps): the difference
 * to the exact model is far below the tolerances. */
#ifndef SK_VERIFY_H
#define SK_VERIFY_H
#include "skerry_stage.h"
#include "edge_index.h"
#include "budget.h"

#define SK_VERIFY_SEARCH_M 50.0   /* extra search radius beyond the clearance, m */
#define SK_VERIFY_MAX_STEPS 10000000L  /* cap on fine steps of one simulation */

enum { SK_VERIFY_OPEN_LOOP = 0, SK_VERIFY_PER_INTERVAL = 1 };

typedef struct sk_verify_options {
    double dt_fine_s;      /* fine RK4 step, s (default 0.05) */
    double clear_tol_m;    /* clearance tolerance, m (default 0.5) */
    double goal_tol_m;     /* goal position tolerance, m (default 5) */
    double bound_tol;      /* relative state/input bound tolerance (default 1e-3) */
    double max_path_step_m;/* sk_verify_samples: interpolation spacing, m (default 1) */
    int mode;              /* SK_VERIFY_PER_INTERVAL (default) or SK_VERIFY_OPEN_LOOP */
    double gap_pos_m;      /* per interval: position gap bound at a node (default 0.5) */
    double gap_psi_rad;    /* heading gap bound (default 0.01) */
    double gap_vel_mps;    /* u and v gap bound (default 0.05) */
    double gap_r_radps;    /* yaw-rate gap bound (default 0.005) */
    sk_budget *budget;     /* polled every fine step (NULL: none, the default); when it
                              stops, the call returns SKERRY_E_BUDGET (no verdict) */
} sk_verify_options;

void sk_verify_options_default(sk_verify_options *o);

typedef struct sk_verify_report {
    int verified;             /* 1: every check below passed */
    double min_clearance_m;   /* min footprint-to-edge distance over the samples */
    double t_min_clearance_s; /* time of it */
    int clearance_ok;         /* min_clearance_m >= clearance_m - clear_tol_m */
    int swept_hits;           /* swept GJK tests that found an intersection */
    long gjk_calls;           /* GJK tests run */
    int in_water;             /* 1 if the footprint centre stayed in water throughout */
    double goal_error_m;      /* |position(t_max) - goal| (sk_verify_run) */
    double final_speed_mps;   /* sqrt(u^2 + v^2) at t_max (at the last sample) */
    double max_defect;        /* max |x_sim(t_k) - node_states[k]| (0 without nodes) */
    int bounds_ok;
    double max_bound_violation; /* max over states and inputs of the excess, own units */
    int n_samples;            /* fine samples checked */
    int mode;                 /* the mode that ran (SK_VERIFY_...) */
    int gaps_ok;              /* per interval: every node gap within bounds (else 1) */
    double gap_pos_m, gap_psi_rad, gap_vel_mps, gap_r_radps; /* largest node gaps */
} sk_verify_report;

/* Number of fine samples sk_verify_run produces (N*M + 1), or -1 for bad arguments. */
long sk_verify_sample_count(int N, double t_max_s, double dt_fine_s);

/* Simulates and verifies (see above). inputs: 2N values [X_0, N_0, X_1, ...];
   node_states: 6(N+1) values or NULL; goal[2] = north, east. out_samples: NULL, or
   room for sk_verify_sample_count() samples (t, states, and the interval's inputs).
   opt may be NULL (defaults). Returns SKERRY_OK when the checks ran (the verdict is in
   rep->verified), SKERRY_E_BUDGET when opt->budget stopped it (verified = 0),
   SKERRY_E_ARG for bad arguments or a non-finite simulation,
   SKERRY_E_CAPACITY when more than SK_VERIFY_MAX_STEPS steps would be needed,
   SKERRY_E_NOMEM. Arena scratch is released before returning. */
skerry_status sk_verify_run(const skerry_vessel_params *p, sk_edge_index *ix,
                            const double x0[6], const double *inputs, int N,
                            double t_max_s, const double *node_states,
                            const double goal[2], double clearance_m,
                            const sk_verify_options *opt, sk_arena *a,
                            sk_verify_report *rep, skerry_sample *out_samples);

/* Verifies a trajectory given as samples (e.g. the step-2 warm start): poses are
   interpolated linearly (heading too) at spacing <= max_path_step_m between samples and
   the footprint clearance (analytic + swept GJK) and centre-in-water are checked as
   above; bounds of the sampled states are checked; goal_error_m and final_speed_mps
   come from the last sample (goal may be NULL: then 0 and not checked). */
skerry_status sk_verify_samples(const skerry_vessel_params *p, sk_edge_index *ix,
                                const skerry_sample *s, int n, const double goal[2],
                                double clearance_m, const sk_verify_options *opt,
                                sk_arena *a, sk_verify_report *rep);

/* Analytic distance between the footprint at pose (north, east, psi) and segment
   [e0, e1] (0 if they intersect). Exposed for tests. */
double sk_verify_footprint_seg_dist(const skerry_vessel_params *p, double north_m,
                                    double east_m, double psi_rad, sk_vec2 e0, sk_vec2 e1);
#endif
