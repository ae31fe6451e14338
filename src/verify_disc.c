/* SPDX-License-Identifier: BSD-3-Clause */
/* The portable verifier (sk_verifier_disc): no host library, used by bare-metal
   builds and tested on the host beside the footprint verifier.

   Each interval of the solver's point is simulated from its node with RK4 steps of at
   most SK_VERIFY_DT_S (node gaps bounded, see disc_solution), and the clearance of
   the hull is bounded from below by the disc of radius r_hull: clearance >= d(p) - r_hull - ds/2 along each step of length ds
   (every point of a step lies within ds/2 of one of its ends, arc sagitta included
   for the tiny steps used). Points must be in water; the end within
   SK_VERIFY_GOAL_M of the goal. For poses alone (the warm-start fallback) the disc
   bound holds at each sample; in between, the warm start's arcs keep c_eff by
   construction; states and inputs must keep the vessel's bounds at every sample. */
#include "verifier.h"
#include "nlp.h"
#include "vessel.h"
#include <math.h>
#include <string.h>

#define SK_VERIFY_DT_S 0.05         /* fine simulation step of the verification */
#define SK_VERIFY_TOL_M 0.05        /* clearance tolerance of the verification */
#define SK_VERIFY_GOAL_M 1.0        /* goal position error accepted */
#define SK_VERIFY_GAP_POS_M 0.5     /* node gaps (the host verifier's defaults) */
#define SK_VERIFY_GAP_PSI_RAD 0.01
#define SK_VERIFY_GAP_VEL_MPS 0.05
#define SK_VERIFY_GAP_R_RADPS 0.005

/* 1 if the hull rectangle (length x beam about the body origin) at pose x keeps
   clearance_m from every map edge: its four sides as segment queries. Used where the
   disc bound (radius r_hull) is too coarse: every point of a step's footprint lies
   within ds/2 + r_hull |dpsi|/2 of one end's footprint, which the caller adds. */
static int footprint_clear(sk_edge_index *ix, const skerry_vessel_params *v,
                           const double x[SK_NLP_NX], double clearance_m)
{
    double c = cos(x[2]), s = sin(x[2]), a = 0.5 * v->length_m, b = 0.5 * v->beam_m;
    sk_vec2 q[4];
    int i;
    q[0] = sk_v2(x[0] + a * c - b * s, x[1] + a * s + b * c);
    q[1] = sk_v2(x[0] + a * c + b * s, x[1] + a * s - b * c);
    q[2] = sk_v2(x[0] - a * c + b * s, x[1] - a * s - b * c);
    q[3] = sk_v2(x[0] - a * c - b * s, x[1] - a * s + b * c);
    for (i = 0; i < 4; i++)
        if (!sk_edge_index_segment_clear(ix, q[i], q[(i + 1) % 4], clearance_m)) return 0;
    return 1;
}

/* 0 if the simulated end x of an interval (or the start) is too far from node */
static int node_gap_ok(const double x[SK_NLP_NX], const double node[SK_NLP_NX])
{
    double dp = hypot(x[0] - node[0], x[1] - node[1]);
    return dp <= SK_VERIFY_GAP_POS_M && fabs(x[2] - node[2]) <= SK_VERIFY_GAP_PSI_RAD &&
           fabs(x[3] - node[3]) <= SK_VERIFY_GAP_VEL_MPS &&
           fabs(x[4] - node[4]) <= SK_VERIFY_GAP_VEL_MPS &&
           fabs(x[5] - node[5]) <= SK_VERIFY_GAP_R_RADPS;
}

/* Like the host's per-interval mode, each interval is simulated from its node x_k of
   the solution, and the gap between where the previous simulation ended (the
   requested start for k = 0) and x_k must be within the host's default bounds: one
   open-loop simulation over the whole horizon drifts by metres on a long plan. */
static skerry_status disc_solution(const sk_verify_job *j, const double *w, int N,
                                   double t_max, sk_arena *a, sk_verify_out *vo)
{
    const skerry_vessel_params *v = j->vessel;
    double dt = t_max / (double)N, x[SK_NLP_NX], xp[SK_NLP_NX], dmin = 1e300, E = 0.0;
    double h, clr, need;
    int k, i, m;
    sk_vec2 q, qp;
    (void)a;
    vo->why = "";
    memcpy(x, j->x0, sizeof x);
    need = j->clearance_m - SK_VERIFY_TOL_M;
    m = (int)ceil(dt / SK_VERIFY_DT_S);
    if (m < 1) m = 1;
    h = dt / (double)m;
    vo->ok = 1;
    q = sk_v2(x[0], x[1]);
    if (!sk_map_in_water(j->map, q)) vo->ok = 0;
    for (k = 0; k < N; k++) {
        const double *XN = w + SK_NLP_UI(k);
        if (!node_gap_ok(x, w + SK_NLP_XI(k))) vo->ok = 0;
        memcpy(x, w + SK_NLP_XI(k), sizeof x);
        for (i = 0; i < m; i++) {
            double P0 = fabs(XN[0] * x[3]) + fabs(XN[1] * x[5]), P1, d, ds;
            memcpy(xp, x, sizeof x);
            sk_vessel_rk4(v, x, XN, h, 1, x);
            if (!(x[0] == x[0]) || !(x[1] == x[1])) {
                vo->ok = 0; vo->min_clearance_m = -1.0; vo->goal_error_m = -1.0;
                vo->why = "the simulation failed";
                return SKERRY_OK;
            }
            P1 = fabs(XN[0] * x[3]) + fabs(XN[1] * x[5]);
            E += 0.5 * h * (P0 + P1);
            qp = sk_v2(xp[0], xp[1]);
            q = sk_v2(x[0], x[1]);
            ds = sk_v2_dist(q, qp);
            if (!sk_map_in_water(j->map, q)) vo->ok = 0;
            d = sk_edge_index_point_dist(j->ix, q, j->clearance_m + j->r_hull + 10.0);
            clr = d - j->r_hull - 0.5 * ds;
            if (clr < need &&
                footprint_clear(j->ix, v, x, need + 0.5 * ds + 0.5 * j->r_hull * fabs(x[2] - xp[2])))
                clr = need;   /* the hull rectangle itself keeps the clearance */
            if (clr < dmin) dmin = clr;
        }
    }
    vo->min_clearance_m = dmin;
    vo->goal_error_m = sk_v2_dist(sk_v2(x[0], x[1]), sk_v2(j->goal[0], j->goal[1]));
    vo->energy_J = E;
    if (dmin < need) vo->ok = 0;
    if (vo->goal_error_m > SK_VERIFY_GOAL_M) vo->ok = 0;
    if (!vo->ok) vo->why = "clearance or goal not met";
    return SKERRY_OK;
}

/* a value within [lo, hi] up to a relative 1e-3 (as verify.c's bound_tol) */
static int within(double x, double lo, double hi)
{
    double tl = 1e-3 * (fabs(lo) > 1.0 ? fabs(lo) : 1.0), th = 1e-3 * (fabs(hi) > 1.0 ? fabs(hi) : 1.0);
    return x >= lo - tl && x <= hi + th;
}

static skerry_status disc_samples(const sk_verify_job *j, const skerry_sample *smp, int n,
                                  sk_arena *a, sk_verify_out *vo)
{
    const skerry_vessel_params *v = j->vessel;
    int k;
    (void)a;
    vo->ok = 1;
    vo->why = "";
    vo->min_clearance_m = 1e300;
    for (k = 0; k < n; k++) {
        const skerry_sample *q = &smp[k];
        if (!within(q->u_mps, v->u_min_mps, v->u_max_mps) ||
            !within(q->v_mps, -v->v_max_mps, v->v_max_mps) ||
            !within(q->r_radps, -v->r_max_radps, v->r_max_radps) ||
            !within(q->X_N, v->X_min_N, v->X_max_N) || !within(q->N_Nm, v->N_min_Nm, v->N_max_Nm)) {
            vo->ok = 0;
            vo->why = "a state or input breaks the vessel's bounds";
        }
    }
    for (k = 0; k < n; k++) {
        sk_vec2 q = sk_v2(smp[k].north_m, smp[k].east_m);
        double d = sk_edge_index_point_dist(j->ix, q, j->clearance_m + j->r_hull + 10.0);
        if (!sk_map_in_water(j->map, q)) vo->ok = 0;
        if (d - j->r_hull < vo->min_clearance_m) vo->min_clearance_m = d - j->r_hull;
    }
    vo->goal_error_m = n > 0 ? sk_v2_dist(sk_v2(smp[n - 1].north_m, smp[n - 1].east_m),
                                          sk_v2(j->goal[0], j->goal[1]))
                             : -1.0;
    if (n < 1 || vo->min_clearance_m < j->clearance_m - SK_VERIFY_TOL_M) {
        vo->ok = 0;
        vo->why = "it comes within the clearance of land";
    }
    return SKERRY_OK;
}

const sk_verifier *sk_verifier_disc(void)
{
    static const sk_verifier v = { "disc", disc_solution, disc_samples };
    return &v;
}
