/* SPDX-License-Identifier: BSD-3-Clause */
/* Vessel model evaluation (data model of skerry_stage.h) and its derivatives.
 *
 * Model (Fossen 3-DOF): M nu_dot + C(nu) nu + D(nu) nu = tau, tau = [X, 0, N].
 *   C(nu) nu = [-r p2, r p1, u p2 - v p1] with p = M nu (p1 = surge, p2 = sway
 *   momentum): the rigid-body/added-mass Coriolis term for a general symmetric M,
 *   which reduces to [-m22 v r, m11 u r, (m22 - m11) u v] for a diagonal M.
 *   D(nu) = D_lin + sum_k |nu_k|_s D_abs[k] + sum_k nu_k^2 D_sq[k], with the smooth
 *   absolute value |a|_s = sqrt(a^2 + eps^2), eps = params->eps_abs_mps (applied to all
 *   three components, so to r in rad/s as well).
 * Full state x = [north_m, east_m, psi_rad, u_mps, v_mps, r_radps], input [X_N, N_Nm]:
 *   north' = u cos psi - v sin psi, east' = u sin psi + v cos psi, psi' = r, nu' above.
 * All functions are pure (no state, no allocation). */
#ifndef SK_VESSEL_H
#define SK_VESSEL_H
#include "skerry_stage.h"

/* nu_dot = M^-1 (tau - C(nu) nu - D(nu) nu), tau = [X, 0, N]; |.| smoothed with
   params->eps_abs_mps. Uses p->Minv (call sk_vessel_prepare after editing M). */
void sk_vessel_nudot(const skerry_vessel_params *p, const double nu[3],
                     const double XN[2], double nudot[3]);
/* nu_dot and its Jacobian J (3x5 row-major) with respect to (u, v, r, X, N). */
void sk_vessel_nudot_jac(const skerry_vessel_params *p, const double nu[3],
                         const double XN[2], double nudot[3], double J[15]);
/* Hessian (3x3 row-major, symmetric) of lam . nu_dot with respect to (u, v, r); tau
   enters linearly, so all second derivatives involving X or N are zero. */
void sk_vessel_nudot_hess(const skerry_vessel_params *p, const double nu[3],
                          const double lam[3], double H[9]);

/* Full right-hand side xdot = f(x, u) (6 states, 2 inputs). */
void sk_vessel_rhs(const skerry_vessel_params *p, const double x[6], const double XN[2],
                   double xdot[6]);
/* xdot and its Jacobian J (6x8 row-major) with respect to (x, XN). */
void sk_vessel_rhs_jac(const skerry_vessel_params *p, const double x[6],
                       const double XN[2], double xdot[6], double J[48]);
/* Hessian (8x8 row-major, symmetric) of lam . f with respect to (x, XN). */
void sk_vessel_rhs_hess(const skerry_vessel_params *p, const double x[6],
                        const double XN[2], const double lam[6], double H[64]);

/* Classic RK4 of the full state over time h_s with `steps` equal substeps, inputs
   constant: x_out may alias x. */
void sk_vessel_rk4(const skerry_vessel_params *p, const double x[6], const double XN[2],
                   double h_s, int steps, double x_out[6]);

/* Steady-state inverse: given surge u and yaw rate r, find sway v and inputs X, N with
   nu_dot = 0. Returns 0 on success (Newton converged), -1 otherwise. */
int sk_vessel_steady_inputs(const skerry_vessel_params *p, double u, double r,
                            double *v, double XN[2]);

/* Recomputes p->Minv from p->M. Returns 0, or -1 if M is not symmetric positive
   definite (then Minv is left zero). The built-in profiles and the parser call it. */
int sk_vessel_prepare(skerry_vessel_params *p);

/* The largest surge acceleration at full thrust, max(X_max_N, -X_min_N) / m11, that a
   plan accepts (2 g; the Telemetron class has 3.3 m/s^2, the ferry 0.67). Above it
   the vessel is not a surface vessel, and the plan breaks down: the warm start's
   speed ramps (at half the full-thrust acceleration) last a small fraction of a
   shooting interval, and the ramp's thrust, sampled at a node and held over the
   whole interval, makes the NLP's RK4 run away. Measured on a straight 566 m route
   from rest (Telemetron, 5 s intervals): X_max 2e5 N (50 m/s^2) 8 Ipopt
   iterations; 3e5 N 278; 4e5 N the 300-iteration cap; 1e6 N and above NaN at
   iteration 0. */
#define SK_VESSEL_MAX_ACCEL_MPS2 20.0

/* 1 if the full-thrust surge acceleration of p is at most SK_VESSEL_MAX_ACCEL_MPS2
   (and m11 is positive). */
int sk_vessel_accel_sane(const skerry_vessel_params *p);
#endif
