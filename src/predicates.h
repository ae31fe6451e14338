/* Adaptive-exact geometric predicates (Shewchuk's method, written here). */
#ifndef SK_PREDICATES_H
#define SK_PREDICATES_H

/* > 0 if a, b, c are counter-clockwise (in the x-y plane), < 0 clockwise, 0 collinear.
   The sign is exact. */
double sk_orient2d(const double a[2], const double b[2], const double c[2]);
/* > 0 if d lies inside the circle through a, b, c (a, b, c counter-clockwise), < 0
   outside, 0 on it. The sign is exact. */
double sk_incircle(const double a[2], const double b[2], const double c[2], const double d[2]);

/* Domain of exactness. The signs above are exact for IEEE-754 doubles when no
   intermediate product overflows or underflows; that is guaranteed when every
   coordinate is 0 or has a magnitude in [SK_PRED_MIN_ABS, SK_PRED_MAX_ABS] (then all
   values are multiples of 2^-252 and below 2^201, so every product of four of them is
   a normal number). Outside this range the answer may be wrong: callers check inputs
   with sk_pred_coord_ok() and reject what fails.
   Stack: the exact in-circle stage uses about 10 KiB (a 1160-component expansion);
   it only runs for nearly cocircular points whose differences are not exact. */
#define SK_PRED_MAX_ABS 1e60
#define SK_PRED_MIN_ABS 1e-60
/* 1 if x is finite and 0 or within the magnitude range above */
int sk_pred_coord_ok(double x);

#endif
