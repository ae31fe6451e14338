/* SPDX-License-Identifier: BSD-3-Clause */
/* Request-side check of a returned trajectory (trajcheck.h). */
#include "trajcheck.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int within(double x, double lo, double hi)
{
    double tl = 1e-3 * (fabs(lo) > 1.0 ? fabs(lo) : 1.0);
    double th = 1e-3 * (fabs(hi) > 1.0 ? fabs(hi) : 1.0);
    return x >= lo - tl && x <= hi + th;
}

int trajcheck(const skerry_result *r, const skerry_pose *start,
              const skerry_vessel_params *vp, char *why, size_t cap)
{
    skerry_vessel_params v;
    int k;
    if (!r || r->n_trajectory == 0) return 0;
    if (vp) v = *vp;
    else skerry_vessel_telemetron(&v);
    if (start) {
        const skerry_sample *q = &r->trajectory[0];
        double d = q->psi_rad - start->psi_rad;
        d -= 6.283185307179586 * floor(d / 6.283185307179586 + 0.5);
        if (hypot(q->north_m - start->north_m, q->east_m - start->east_m) > 0.5 ||
            fabs(d) > 0.01 || fabs(q->u_mps - start->u_mps) > 0.05 ||
            fabs(q->v_mps - start->v_mps) > 0.05 || fabs(q->r_radps - start->r_radps) > 0.005) {
            if (why) snprintf(why, cap, "first sample (%.3f, %.3f, %.4f rad, u %.3f) is not the "
                              "requested start state", q->north_m, q->east_m, q->psi_rad, q->u_mps);
            return 1;
        }
    }
    for (k = 0; k < r->n_trajectory; k++) {
        const skerry_sample *q = &r->trajectory[k];
        const char *bad = NULL;
        if (!within(q->u_mps, v.u_min_mps, v.u_max_mps)) bad = "u";
        else if (!within(q->v_mps, -v.v_max_mps, v.v_max_mps)) bad = "v";
        else if (!within(q->r_radps, -v.r_max_radps, v.r_max_radps)) bad = "r";
        else if (!within(q->X_N, v.X_min_N, v.X_max_N)) bad = "X";
        else if (!within(q->N_Nm, v.N_min_Nm, v.N_max_Nm)) bad = "N";
        else if (k > 0 && !(q->t_s > r->trajectory[k - 1].t_s)) bad = "t (not increasing)";
        if (bad) {
            if (why) snprintf(why, cap, "sample %d of %d at t = %.2f s: %s outside the vessel's "
                              "bounds", k, r->n_trajectory, q->t_s, bad);
            return 1;
        }
    }
    return 0;
}

void trajcheck_or_exit(const char *who, const skerry_result *r, const skerry_pose *start,
                       const skerry_vessel_params *vp)
{
    char why[256];
    if (!trajcheck(r, start, vp, why, sizeof why)) return;
    fprintf(stderr, "%s: returned trajectory breaks the request: %s\n", who, why);
    exit(1);
}
