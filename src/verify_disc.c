/* The portable verifier (sk_verifier_disc): no host library, used by bare-metal
   builds and tested on the host beside the footprint verifier.

   The solver's inputs are simulated from the start state with RK4 steps of at most
   SK_VERIFY_DT_S, and the clearance of the hull is bounded from below by the disc of
   radius r_hull: clearance >= d(p) - r_hull - ds/2 along each step of length ds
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

static skerry_status disc_solution(const sk_verify_job *j, const double *w, int N,
                                   double t_max, sk_arena *a, sk_verify_out *vo)
{
    double dt = t_max / (double)N, x[6], xp[6], dmin = 1e300, E = 0.0, h, clr;
    int k, i, m;
    sk_vec2 q, qp;
    (void)a;
    vo->why = "";
    memcpy(x, j->x0, sizeof x);
    m = (int)ceil(dt / SK_VERIFY_DT_S);
    if (m < 1) m = 1;
    h = dt / (double)m;
    vo->ok = 1;
    q = sk_v2(x[0], x[1]);
    if (!sk_map_in_water(j->map, q)) vo->ok = 0;
    for (k = 0; k < N; k++) {
        const double *XN = w + SK_NLP_UI(k);
        for (i = 0; i < m; i++) {
            double P0 = fabs(XN[0] * x[3]) + fabs(XN[1] * x[5]), P1, d, ds;
            memcpy(xp, x, sizeof x);
            sk_vessel_rk4(j->vessel, x, XN, h, 1, x);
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
            if (clr < dmin) dmin = clr;
        }
    }
    vo->min_clearance_m = dmin;
    vo->goal_error_m = sk_v2_dist(sk_v2(x[0], x[1]), sk_v2(j->goal[0], j->goal[1]));
    vo->energy_J = E;
    if (dmin < j->clearance_m - SK_VERIFY_TOL_M) vo->ok = 0;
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
