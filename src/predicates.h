/* SPDX-License-Identifier: BSD-3-Clause */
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

/* ---- inline filtered fast paths (additive) ----------------------------------------
   sk_orient2d_fast / sk_incircle_fast return exactly what sk_orient2d / sk_incircle
   return (same value, not only the same sign): they evaluate the first stage (plain
   floating point with Shewchuk's forward error bound) in the caller and call the
   out-of-line predicate, which redoes that stage and continues adaptively, only when
   the bound does not decide the sign. For hot loops (the Delaunay walk and flips).

   The error bounds assume every product and sum is rounded separately: a fused
   multiply-add would change the rounding the bound is about. Contraction is ruled out
   per compiler: clang honours "#pragma STDC FP_CONTRACT OFF" at the start of the
   function bodies below; GCC ignores (and warns about) that pragma but contracts only
   with -ffp-contract=fast, which is its default in the GNU dialects and off in the ISO
   modes (-std=c99, which the Makefile and the cross builds use; __STRICT_ANSI__).
   -ffast-math (__FAST_MATH__) breaks the predicates anyway. When the mode cannot be
   confirmed (GNU dialect, other compilers) the functions simply call the out-of-line
   predicates, which predicates.c compiles with contraction off. Never build the core
   with an explicit -ffp-contract=fast. */
#if defined(__clang__)
#define SK_PRED_INLINE 1
#define SK_PRED_NO_CONTRACT _Pragma("STDC FP_CONTRACT OFF")
#elif defined(__GNUC__) && defined(__STRICT_ANSI__) && !defined(__FAST_MATH__)
#define SK_PRED_INLINE 1
#define SK_PRED_NO_CONTRACT
#else
#define SK_PRED_INLINE 0
#define SK_PRED_NO_CONTRACT
#endif

/* first-stage bounds of predicates.c: (3 + 16 eps) eps and (10 + 96 eps) eps, eps = 2^-53 */
#define SK_PRED_CCW_A ((3.0 + 16.0 * 1.1102230246251565404e-16) * 1.1102230246251565404e-16)
#define SK_PRED_ICC_A ((10.0 + 96.0 * 1.1102230246251565404e-16) * 1.1102230246251565404e-16)
#include <math.h>   /* fabs: a sign-bit mask, exact */

/* ---- semi-static filters (additive) ------------------------------------------------
   For a point set whose coordinates differ by at most e (e = the larger side of its
   bounding box, computed in floating point as fl(max - min)), the bound that the
   first stage (stage A of predicates.c) compares against never exceeds sk_incircle_static_bound(e)
   (resp. sk_orient2d_static_bound(e)): every rounded difference is at most e
   (rounding is monotone and max - min bounds every difference exactly), so every
   rounded product of two is at most fl(e * e), and the permanent, built from such
   products by the same monotone operations, is at most fl(12 fl(e^2)^2) (fl(2 e^2)
   for orient2d). A determinant whose magnitude beats the static bound therefore also
   beats the dynamic one, and sk_incircle_fast_sb / sk_orient2d_fast_sb return exactly
   what sk_incircle_fast / sk_orient2d_fast return (the same value) while skipping the
   permanent in the common case; otherwise they continue as those do. The caller must
   pass points of the set and the bound of the set (any larger bound is also valid).
   In the exact-predicate domain a nonzero e lies in [2^-252, 2^201] (all values are
   multiples of 2^-252), so e^4 and 12 e^4 are normal numbers and the scalings by 2, 4
   and 8 in that argument are exact. */
static inline double sk_incircle_static_bound(double e)
{
    SK_PRED_NO_CONTRACT
    double e2 = e * e;
    return SK_PRED_ICC_A * (12.0 * (e2 * e2));
}

static inline double sk_orient2d_static_bound(double e)
{
    SK_PRED_NO_CONTRACT
    return SK_PRED_CCW_A * (2.0 * (e * e));
}

static inline double sk_orient2d_fast_sb(const double a[2], const double b[2],
                                         const double c[2], double sb)
{
    SK_PRED_NO_CONTRACT
#if SK_PRED_INLINE
    /* Shewchuk's stage A without the sign case split (branch-free): when dl and dr
       have opposite signs or one is 0, |det| >= |dl| + |dr| > bound (or det = 0 = the
       bound with both products exactly 0: no underflow in the domain), so the single
       dynamic test below accepts exactly when the bound decides the sign. */
    double dl = (a[0] - c[0]) * (b[1] - c[1]);
    double dr = (a[1] - c[1]) * (b[0] - c[0]);
    double det = dl - dr;
    if (fabs(det) >= sb) return det;   /* sb >= the bound below: the same acceptance */
    if (fabs(det) >= SK_PRED_CCW_A * (fabs(dl) + fabs(dr))) return det;
#else
    (void)sb;
#endif
    return sk_orient2d(a, b, c);
}

static inline double sk_incircle_fast_sb(const double a[2], const double b[2],
                                         const double c[2], const double d[2], double sb)
{
    SK_PRED_NO_CONTRACT
#if SK_PRED_INLINE
    double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
    double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
    double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    double cdxady = cdx * ady, adxcdy = adx * cdy;
    double adxbdy = adx * bdy, bdxady = bdx * ady;
    double alift = adx * adx + ady * ady;
    double blift = bdx * bdx + bdy * bdy;
    double clift = cdx * cdx + cdy * cdy;
    double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) +
                 clift * (adxbdy - bdxady);
    double permanent;
    if (fabs(det) > sb) return det;    /* sb >= the bound below: the same acceptance */
    permanent = (fabs(bdxcdy) + fabs(cdxbdy)) * alift + (fabs(cdxady) + fabs(adxcdy)) * blift +
                (fabs(adxbdy) + fabs(bdxady)) * clift;
    if (fabs(det) > SK_PRED_ICC_A * permanent) return det;
#else
    (void)sb;
#endif
    return sk_incircle(a, b, c, d);
}

/* The plain fast paths: the semi-static ones with no static bound (HUGE_VAL never
   decides, so the dynamic test alone does, as described above). */
static inline double sk_orient2d_fast(const double a[2], const double b[2], const double c[2])
{
    return sk_orient2d_fast_sb(a, b, c, HUGE_VAL);
}

static inline double sk_incircle_fast(const double a[2], const double b[2], const double c[2],
                                      const double d[2])
{
    return sk_incircle_fast_sb(a, b, c, d, HUGE_VAL);
}

#endif
