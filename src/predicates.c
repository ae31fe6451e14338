/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Adaptive-exact orient2d and incircle, after J. R. Shewchuk, "Adaptive Precision
 * Floating-Point Arithmetic and Fast Robust Geometric Predicates" (1997). Written
 * for skerry from the paper's algorithms (error-free transformations, expansion
 * arithmetic, staged error bounds); no code taken from the reference implementation.
 *
 * Stages:
 *   A  plain floating point with a forward error bound (almost every call ends here);
 *   B  exact determinant of the rounded coordinate differences, as an expansion;
 *      exact when the differences were exact, otherwise checked against a bound;
 *   C  first-order correction with the roundoff tails of the differences;
 *   D  the exact determinant from the raw coordinates (expansion arithmetic).
 *
 * Preconditions for exactness (see predicates.h): IEEE-754 binary64 with round to
 * nearest, no extended-precision evaluation, no fused multiply-add contraction, and no
 * overflow or underflow in the intermediate products (coordinates 0 or of magnitude in
 * [SK_PRED_MIN_ABS, SK_PRED_MAX_ABS]).
 */
#include "predicates.h"
#include <float.h>
#include <math.h>

#if defined(FLT_EVAL_METHOD) && (FLT_EVAL_METHOD == 1 || FLT_EVAL_METHOD == 2)
#error "predicates.c needs double evaluation in double precision (FLT_EVAL_METHOD 0)"
#endif

/* Error-free transformations break if a*b - c is fused into one rounding. */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

/* epsilon = 2^-53 (half an ulp of 1), splitter = 2^27 + 1 (Dekker split for p = 53) */
#define EPS (1.1102230246251565404e-16)
#define SPLITTER (134217729.0)
#define ABS(x) fabs(x)   /* a sign-bit mask: no branch, no blend */
/* keep the big stack frames of the slow stages apart (and out of the fast path) */
#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#else
#define NOINLINE
#endif

/* error bound constants of the paper (section 4.3 and 4.4) */
#define RESULT_ERRBOUND ((3.0 + 8.0 * EPS) * EPS)
#define CCW_ERRBOUND_A ((3.0 + 16.0 * EPS) * EPS)
#define CCW_ERRBOUND_B ((2.0 + 12.0 * EPS) * EPS)
#define CCW_ERRBOUND_C ((9.0 + 64.0 * EPS) * EPS * EPS)
#define ICC_ERRBOUND_A ((10.0 + 96.0 * EPS) * EPS)
#define ICC_ERRBOUND_B ((4.0 + 48.0 * EPS) * EPS)
#define ICC_ERRBOUND_C ((44.0 + 576.0 * EPS) * EPS * EPS)

/* ---- error-free transformations ----------------------------------------------- */

/* a + b = *s + *e exactly, |e| <= ulp(s)/2 (Knuth's two-sum, no ordering needed) */
static void two_sum(double a, double b, double *s, double *e)
{
    double x = a + b;
    double bv = x - a;
    double av = x - bv;
    double br = b - bv;
    double ar = a - av;
    *s = x;
    *e = ar + br;
}

/* a - b = *s + *e exactly */
static void two_diff(double a, double b, double *s, double *e)
{
    double x = a - b;
    double bv = a - x;
    double av = x + bv;
    double br = bv - b;
    double ar = a - av;
    *s = x;
    *e = ar + br;
}

/* the roundoff of x = fl(a - b): a - b = x + tail */
static double diff_tail(double a, double b, double x)
{
    double bv = a - x;
    double av = x + bv;
    double br = bv - b;
    double ar = a - av;
    return ar + br;
}

/* Dekker: a = hi + lo with hi, lo of at most 26 significant bits each */
static void split(double a, double *hi, double *lo)
{
    double c = SPLITTER * a;
    double big = c - a;
    double h = c - big;
    *hi = h;
    *lo = a - h;
}

/* a * b = *p + *e exactly (Dekker / Veltkamp, no FMA) */
static void two_product(double a, double b, double *p, double *e)
{
    double x = a * b;
    double ah, al, bh, bl, t, e1, e2, e3;
    split(a, &ah, &al);
    split(b, &bh, &bl);
    t = ah * bh;
    e1 = x - t;
    t = al * bh;
    e2 = e1 - t;
    t = ah * bl;
    e3 = e2 - t;
    t = al * bl;
    *p = x;
    *e = t - e3;
}

/* same, b already split */
static void two_product_presplit(double a, double b, double bh, double bl, double *p,
                                 double *e)
{
    double x = a * b;
    double ah, al, t, e1, e2, e3;
    split(a, &ah, &al);
    t = ah * bh;
    e1 = x - t;
    t = al * bh;
    e2 = e1 - t;
    t = ah * bl;
    e3 = e2 - t;
    t = al * bl;
    *p = x;
    *e = t - e3;
}

/* (a1 + a0) - (b1 + b0) as a 4-component expansion x[0..3] (increasing magnitude) */
static void two_two_diff(double a1, double a0, double b1, double b0, double *x)
{
    double i, j, k, l, m, n;
    two_diff(a0, b0, &i, &x[0]);
    two_sum(a1, i, &j, &k);
    two_diff(k, b1, &l, &x[1]);
    two_sum(j, l, &m, &n);
    x[2] = n;
    x[3] = m;
}

/* ---- expansion arithmetic (components in increasing magnitude, nonoverlapping) ---- */

/* h = e + f (merge by magnitude, then two-sum along), zero components removed;
   returns the length of h (>= 1). elen, flen >= 1; h must not alias e or f. */
static int expansion_sum(int elen, const double *e, int flen, const double *f, double *h)
{
    double q, qn, hh, g;
    int ei = 0, fi = 0, hi = 0;
    if (ABS(e[0]) <= ABS(f[0])) q = e[ei++];
    else q = f[fi++];
    while (ei < elen || fi < flen) {
        if (fi >= flen || (ei < elen && ABS(e[ei]) <= ABS(f[fi]))) g = e[ei++];
        else g = f[fi++];
        two_sum(q, g, &qn, &hh);
        q = qn;
        if (hh != 0.0) h[hi++] = hh;
    }
    if (q != 0.0 || hi == 0) h[hi++] = q;
    return hi;
}

/* h = e * b, zero components removed; returns the length (<= 2 elen). No alias. */
static int scale_expansion(int elen, const double *e, double b, double *h)
{
    double bh, bl, q, sum, p1, p0;
    int i, hi = 0;
    split(b, &bh, &bl);
    two_product_presplit(e[0], b, bh, bl, &q, &p0);
    if (p0 != 0.0) h[hi++] = p0;
    for (i = 1; i < elen; i++) {
        two_product_presplit(e[i], b, bh, bl, &p1, &p0);
        two_sum(q, p0, &sum, &p0);
        if (p0 != 0.0) h[hi++] = p0;
        two_sum(p1, sum, &q, &p0);
        if (p0 != 0.0) h[hi++] = p0;
    }
    if (q != 0.0 || hi == 0) h[hi++] = q;
    return hi;
}

/* e += b in place (grow-expansion with zero elimination); returns the new length.
   e must have room for elen + 1 components. */
static int grow_expansion(int elen, double *e, double b)
{
    double q = b, qn, hh;
    int i, hi = 0;
    for (i = 0; i < elen; i++) {
        two_sum(q, e[i], &qn, &hh);
        q = qn;
        if (hh != 0.0) e[hi++] = hh;
    }
    if (q != 0.0 || hi == 0) e[hi++] = q;
    return hi;
}

/* Compress (paper, section 2.8) in place: same value, usually far fewer components. */
static int compress(int elen, double *e)
{
    double q, qn, small, big;
    int i, top, bottom = elen - 1;
    q = e[bottom];
    for (i = elen - 2; i >= 0; i--) {
        big = q + e[i];              /* fast-two-sum: |q| >= |e[i]| here */
        small = e[i] - (big - q);
        if (small != 0.0) { e[bottom--] = big; q = small; }
        else q = big;
    }
    top = 0;
    for (i = bottom + 1; i < elen; i++) {
        qn = e[i] + q;
        small = q - (qn - e[i]);
        q = qn;
        if (small != 0.0) e[top++] = small;
    }
    e[top++] = q;
    return top;
}

/* floating-point approximation of an expansion (sign is exact) */
static double estimate(int elen, const double *e)
{
    double s = e[0];
    int i;
    for (i = 1; i < elen; i++) s += e[i];
    return s;
}

/* ---- orient2d --------------------------------------------------------------- */

/* Exact: (ax-cx)(by-cy) - (ay-cy)(bx-cx) with the differences as 2-component
   expansions; 8 products of 2 doubles, at most 16 components. */
static double orient2d_exact(const double a[2], const double b[2], const double c[2])
{
    double d[4][2];   /* adx, ady, bdx, bdy as (hi, lo) */
    double acc[20];
    int i, j, n = 1;
    double p, e;
    two_diff(a[0], c[0], &d[0][0], &d[0][1]);
    two_diff(a[1], c[1], &d[1][0], &d[1][1]);
    two_diff(b[0], c[0], &d[2][0], &d[2][1]);
    two_diff(b[1], c[1], &d[3][0], &d[3][1]);
    acc[0] = 0.0;
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++) {
            /* + adx_i * bdy_j */
            two_product(d[0][i], d[3][j], &p, &e);
            n = grow_expansion(n, acc, e);
            n = grow_expansion(n, acc, p);
            /* - ady_i * bdx_j */
            two_product(d[1][i], d[2][j], &p, &e);
            n = grow_expansion(n, acc, -e);
            n = grow_expansion(n, acc, -p);
        }
        n = compress(n, acc);
    }
    return acc[n - 1];
}

static NOINLINE double orient2d_adapt(const double a[2], const double b[2], const double c[2],
                                      double detsum)
{
    double adx = a[0] - c[0], bdx = b[0] - c[0], ady = a[1] - c[1], bdy = b[1] - c[1];
    double dl, dlt, dr, drt, B[4], det, errbound;
    double adxt, bdxt, adyt, bdyt, t1, t2, t3, t4;
    two_product(adx, bdy, &dl, &dlt);
    two_product(ady, bdx, &dr, &drt);
    two_two_diff(dl, dlt, dr, drt, B);
    det = estimate(4, B);
    errbound = CCW_ERRBOUND_B * detsum;
    if (det >= errbound || -det >= errbound) return det;

    adxt = diff_tail(a[0], c[0], adx);
    bdxt = diff_tail(b[0], c[0], bdx);
    adyt = diff_tail(a[1], c[1], ady);
    bdyt = diff_tail(b[1], c[1], bdy);
    if (adxt == 0.0 && bdxt == 0.0 && adyt == 0.0 && bdyt == 0.0) return det;

    errbound = CCW_ERRBOUND_C * detsum + RESULT_ERRBOUND * ABS(det);
    t1 = adx * bdyt;
    t2 = bdy * adxt;
    t3 = ady * bdxt;
    t4 = bdx * adyt;
    det += (t1 - t3) + (t2 - t4);
    if (det >= errbound || -det >= errbound) return det;

    return orient2d_exact(a, b, c);
}

double sk_orient2d(const double a[2], const double b[2], const double c[2])
{
    /* Stage A without the paper's sign case split (branch-free, as in predicates.h):
       when dl and dr have opposite signs or one is 0 the single test always accepts
       (|det| >= detsum > bound, or det = detsum = 0 with both products exactly 0), so
       the adaptive stages see exactly the same-sign cases they saw before. */
    double dl = (a[0] - c[0]) * (b[1] - c[1]);
    double dr = (a[1] - c[1]) * (b[0] - c[0]);
    double det = dl - dr, detsum = fabs(dl) + fabs(dr);
    if (fabs(det) >= CCW_ERRBOUND_A * detsum) return det;
    return orient2d_adapt(a, b, c, detsum);
}

/* ---- incircle ----------------------------------------------------------------- */

/* Exact determinant
     | adx ady adx^2+ady^2 |
     | bdx bdy bdx^2+bdy^2 |   with pdx = p.x - d.x etc.
     | cdx cdy cdx^2+cdy^2 |
   from the raw coordinates: each difference is a 2-component expansion (hi, lo), and
   the determinant is a sum of 144 signed products of 4 doubles, each an exact
   expansion of <= 8 components, accumulated in place (grow-expansion) and compressed
   after every product. 1152 components bound the accumulator in the worst case. */
#define INCIRCLE_ACC 1160
static NOINLINE double incircle_exact(const double a[2], const double b[2], const double c[2],
                             const double d[2])
{
    double acc[INCIRCLE_ACC];
    double dx[3][2], dy[3][2];
    const double *p[3];
    double lf[6][2], bf[8][2], bs[8];
    double t2[2], t4[4], t8[8];
    int n = 1, r, i, j, k, nl, nb, n4, n8;
    p[0] = a; p[1] = b; p[2] = c;
    for (i = 0; i < 3; i++) {
        two_diff(p[i][0], d[0], &dx[i][0], &dx[i][1]);
        two_diff(p[i][1], d[1], &dy[i][0], &dy[i][1]);
    }
    acc[0] = 0.0;
    for (r = 0; r < 3; r++) {
        int s = (r + 1) % 3, t = (r + 2) % 3;
        /* lift of row r: x^2 + y^2 = xh*xh + 2 xh*xl + xl*xl + (same for y) */
        nl = 0;
        for (k = 0; k < 2; k++) {
            const double *v = k == 0 ? dx[r] : dy[r];
            lf[nl][0] = v[0]; lf[nl][1] = v[0]; nl++;
            lf[nl][0] = 2.0 * v[0]; lf[nl][1] = v[1]; nl++;
            lf[nl][0] = v[1]; lf[nl][1] = v[1]; nl++;
        }
        /* minor of rows s, t: sdx*tdy - tdx*sdy */
        nb = 0;
        for (i = 0; i < 2; i++)
            for (j = 0; j < 2; j++) {
                bf[nb][0] = dx[s][i]; bf[nb][1] = dy[t][j]; bs[nb] = 1.0; nb++;
                bf[nb][0] = dx[t][i]; bf[nb][1] = dy[s][j]; bs[nb] = -1.0; nb++;
            }
        for (i = 0; i < nl; i++) {
            if (lf[i][0] == 0.0 || lf[i][1] == 0.0) continue;
            two_product(lf[i][0], lf[i][1], &t2[1], &t2[0]);
            for (j = 0; j < nb; j++) {
                if (bf[j][0] == 0.0 || bf[j][1] == 0.0) continue;
                n4 = scale_expansion(2, t2, bf[j][0], t4);
                n8 = scale_expansion(n4, t4, bf[j][1] * bs[j], t8);
                for (k = 0; k < n8; k++) n = grow_expansion(n, acc, t8[k]);
                n = compress(n, acc);
            }
        }
    }
    return acc[n - 1];
}

/* one row's contribution in stage B: (sdx*tdy - tdx*sdy) * (pdx^2 + pdy^2), exact for
   the rounded differences; returns the length (<= 32) */
static int incircle_row_b(double pdx, double pdy, double sdx, double sdy, double tdx,
                          double tdy, double *out)
{
    double p1, p0, q1, q0, m[4], x8[8], xx16[16], y8[8], yy16[16];
    int n8, nx, ny;
    two_product(sdx, tdy, &p1, &p0);
    two_product(tdx, sdy, &q1, &q0);
    two_two_diff(p1, p0, q1, q0, m);
    n8 = scale_expansion(4, m, pdx, x8);
    nx = scale_expansion(n8, x8, pdx, xx16);
    n8 = scale_expansion(4, m, pdy, y8);
    ny = scale_expansion(n8, y8, pdy, yy16);
    return expansion_sum(nx, xx16, ny, yy16, out);
}

static NOINLINE double incircle_adapt(const double a[2], const double b[2], const double c[2],
                             const double d[2], double permanent, int *decided)
{
    double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
    double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
    double ra[32], rb[32], rc[32], ab[64], fin[96], det, errbound;
    double adxt, bdxt, cdxt, adyt, bdyt, cdyt, ta, tb, tc;
    int na, nb, nc, nab, nfin;
    na = incircle_row_b(adx, ady, bdx, bdy, cdx, cdy, ra);
    nb = incircle_row_b(bdx, bdy, cdx, cdy, adx, ady, rb);
    nc = incircle_row_b(cdx, cdy, adx, ady, bdx, bdy, rc);
    nab = expansion_sum(na, ra, nb, rb, ab);
    nfin = expansion_sum(nab, ab, nc, rc, fin);
    det = estimate(nfin, fin);
    errbound = ICC_ERRBOUND_B * permanent;
    if (det >= errbound || -det >= errbound) return det;

    adxt = diff_tail(a[0], d[0], adx);
    bdxt = diff_tail(b[0], d[0], bdx);
    cdxt = diff_tail(c[0], d[0], cdx);
    adyt = diff_tail(a[1], d[1], ady);
    bdyt = diff_tail(b[1], d[1], bdy);
    cdyt = diff_tail(c[1], d[1], cdy);
    if (adxt == 0.0 && bdxt == 0.0 && cdxt == 0.0 && adyt == 0.0 && bdyt == 0.0 &&
        cdyt == 0.0)
        return fin[nfin - 1];     /* exact: the largest component carries the sign */

    /* stage C: add the first-order terms in the tails, d(lift * minor) per row */
    errbound = ICC_ERRBOUND_C * permanent + RESULT_ERRBOUND * ABS(det);
    ta = (adx * adx + ady * ady) * ((bdx * cdyt + cdy * bdxt) - (bdy * cdxt + cdx * bdyt)) +
         2.0 * (adx * adxt + ady * adyt) * (bdx * cdy - bdy * cdx);
    tb = (bdx * bdx + bdy * bdy) * ((cdx * adyt + ady * cdxt) - (cdy * adxt + adx * cdyt)) +
         2.0 * (bdx * bdxt + bdy * bdyt) * (cdx * ady - cdy * adx);
    tc = (cdx * cdx + cdy * cdy) * ((adx * bdyt + bdy * adxt) - (ady * bdxt + bdx * adyt)) +
         2.0 * (cdx * cdxt + cdy * cdyt) * (adx * bdy - ady * bdx);
    det += ta + tb + tc;
    if (det >= errbound || -det >= errbound) return det;

    *decided = 0;            /* the exact stage runs in the caller, with this frame gone */
    return det;
}

double sk_incircle(const double a[2], const double b[2], const double c[2], const double d[2])
{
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
    double permanent = (ABS(bdxcdy) + ABS(cdxbdy)) * alift +
                       (ABS(cdxady) + ABS(adxcdy)) * blift +
                       (ABS(adxbdy) + ABS(bdxady)) * clift;
    double errbound = ICC_ERRBOUND_A * permanent;
    if (ABS(det) > errbound) return det;
    {
        int decided = 1;
        det = incircle_adapt(a, b, c, d, permanent, &decided);
        if (decided) return det;
    }
    return incircle_exact(a, b, c, d);
}

int sk_pred_coord_ok(double x)
{
    double m = ABS(x);
    if (x != x) return 0;
    return x == 0.0 || (m >= SK_PRED_MIN_ABS && m <= SK_PRED_MAX_ABS);
}
