/* Vessel model evaluation (data model of skerry_stage.h) and its derivatives. */
#ifndef SK_VESSEL_H
#define SK_VESSEL_H
#include "skerry_stage.h"

/* nu_dot = M^-1 (tau - C(nu) nu - D(nu) nu), tau = [X, 0, N]; |.| smoothed with
   params->eps_abs_mps. */
void sk_vessel_nudot(const skerry_vessel_params *p, const double nu[3],
                     const double XN[2], double nudot[3]);
/* Steady-state inverse: given surge u and yaw rate r, find sway v and inputs X, N with
   nu_dot = 0. Returns 0 on success (Newton converged), -1 otherwise. */
int sk_vessel_steady_inputs(const skerry_vessel_params *p, double u, double r,
                            double *v, double XN[2]);
#endif
