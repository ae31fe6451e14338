/* SPDX-License-Identifier: BSD-3-Clause */
/* The small things every module needs, in one place: pi and degrees, the finite
   test, and the default weights of the energy cost (settings, warm start and NLP
   agree on them). */
#ifndef SK_COMMON_H
#define SK_COMMON_H

#define SK_PI 3.14159265358979323846
#define SK_TWO_PI 6.283185307179586
#define SK_DEG (SK_PI / 180.0)       /* radians per degree */

/* 1 for a finite x, 0 for inf and NaN (x - x is 0 exactly when x is finite) */
static inline int sk_finite(double x) { return (x - x) == 0.0; }

/* default weights of the cost J = integral of K_e F_e + K_t F_t */
#define SK_DEFAULT_K_E 1.0               /* energy weight */
#define SK_DEFAULT_K_T_W 5000.0          /* turn-rate weight, W */
#define SK_DEFAULT_SIGMA_R_RAD (1.5 * SK_PI / 180.0)   /* turn-rate scale, 1.5 deg/s */

#endif
