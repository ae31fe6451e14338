/* Adaptive-exact geometric predicates (Shewchuk's method, written here). */
#ifndef SK_PREDICATES_H
#define SK_PREDICATES_H

/* > 0 if a, b, c are counter-clockwise (in the x-y plane), < 0 clockwise, 0 collinear.
   The sign is exact. */
double sk_orient2d(const double a[2], const double b[2], const double c[2]);
/* > 0 if d lies inside the circle through a, b, c (a, b, c counter-clockwise), < 0
   outside, 0 on it. The sign is exact. */
double sk_incircle(const double a[2], const double b[2], const double c[2], const double d[2]);

#endif
