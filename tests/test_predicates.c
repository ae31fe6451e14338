/* SPDX-License-Identifier: BSD-3-Clause */
/* Predicates: orient2d and incircle signs against an exact big-integer oracle on
   near-degenerate inputs (points on lines and circles perturbed by single ulps, the
   "classroom" grid near a line, mixed magnitudes that make the coordinate differences
   inexact, huge offsets), plus closed-form cases. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "predicates.h"

/* ---- exact oracle: sign-magnitude big integers ---------------------------------- */
#define NL 96 /* 32-bit limbs: 3072 bits */
typedef struct big { int neg; uint32_t d[NL]; } big;

static int big_is_zero(const big *a)
{
    int i;
    for (i = 0; i < NL; i++) if (a->d[i]) return 0;
    return 1;
}

static int mag_cmp(const big *a, const big *b)
{
    int i;
    for (i = NL - 1; i >= 0; i--)
        if (a->d[i] != b->d[i]) return a->d[i] > b->d[i] ? 1 : -1;
    return 0;
}

static void mag_add(const big *a, const big *b, big *r)
{
    uint64_t c = 0;
    int i;
    for (i = 0; i < NL; i++) {
        c += (uint64_t)a->d[i] + b->d[i];
        r->d[i] = (uint32_t)c;
        c >>= 32;
    }
    assert_true(c == 0);
}

static void mag_sub(const big *a, const big *b, big *r) /* |a| >= |b| */
{
    int64_t c = 0;
    int i;
    for (i = 0; i < NL; i++) {
        c += (int64_t)a->d[i] - (int64_t)b->d[i];
        r->d[i] = (uint32_t)(c & 0xffffffff);
        c = c < 0 ? -1 : 0;
    }
}

static big big_add(big a, big b)
{
    big r;
    memset(&r, 0, sizeof r);
    if (a.neg == b.neg) { mag_add(&a, &b, &r); r.neg = a.neg; }
    else if (mag_cmp(&a, &b) >= 0) { mag_sub(&a, &b, &r); r.neg = a.neg; }
    else { mag_sub(&b, &a, &r); r.neg = b.neg; }
    if (big_is_zero(&r)) r.neg = 0;
    return r;
}

static big big_neg(big a) { if (!big_is_zero(&a)) a.neg = !a.neg; return a; }
static big big_sub(big a, big b) { return big_add(a, big_neg(b)); }

static big big_mul(big a, big b)
{
    big r;
    int i, j;
    memset(&r, 0, sizeof r);
    for (i = 0; i < NL; i++) {
        uint64_t c = 0;
        if (!a.d[i]) continue;
        for (j = 0; i + j < NL; j++) {
            c += (uint64_t)a.d[i] * b.d[j] + r.d[i + j];
            r.d[i + j] = (uint32_t)c;
            c >>= 32;
        }
        assert_true(c == 0);
    }
    r.neg = big_is_zero(&r) ? 0 : (a.neg != b.neg);
    return r;
}

static int big_sign(const big *a) { return big_is_zero(a) ? 0 : (a->neg ? -1 : 1); }

/* x = m * 2^e with m an integer of <= 53 bits */
static int dbl_exp(double x)
{
    int k;
    if (x == 0.0) return 100000;
    (void)frexp(x, &k);
    return k - 53;
}

/* x as an integer multiple of 2^base (base <= the exponent of x) */
static big big_from(double x, int base)
{
    big r;
    uint64_t m;
    int k, sh, i;
    memset(&r, 0, sizeof r);
    if (x == 0.0) return r;
    m = (uint64_t)ldexp(frexp(fabs(x), &k), 53);
    sh = (k - 53) - base;
    assert_true(sh >= 0 && sh + 53 < NL * 32 / 4 - 16); /* products of 4 must fit */
    for (i = 0; i < 53; i++)
        if ((m >> i) & 1u) r.d[(sh + i) / 32] |= (uint32_t)1 << ((sh + i) % 32);
    r.neg = x < 0.0;
    return r;
}

static int min_base(const double *v, int n)
{
    int i, b = 100000;
    for (i = 0; i < n; i++) { int e = dbl_exp(v[i]); if (e < b) b = e; }
    return b == 100000 ? 0 : b;
}

static int oracle_orient(const double a[2], const double b[2], const double c[2])
{
    double v[6];
    int base;
    big ax, ay, bx, by, cx, cy, det;
    v[0] = a[0]; v[1] = a[1]; v[2] = b[0]; v[3] = b[1]; v[4] = c[0]; v[5] = c[1];
    base = min_base(v, 6);
    ax = big_from(a[0], base); ay = big_from(a[1], base);
    bx = big_from(b[0], base); by = big_from(b[1], base);
    cx = big_from(c[0], base); cy = big_from(c[1], base);
    det = big_sub(big_mul(big_sub(ax, cx), big_sub(by, cy)),
                  big_mul(big_sub(ay, cy), big_sub(bx, cx)));
    return big_sign(&det);
}

static int oracle_incircle(const double a[2], const double b[2], const double c[2],
                           const double d[2])
{
    double v[8];
    int base;
    big adx, ady, bdx, bdy, cdx, cdy, al, bl, cl, det, dx, dy;
    v[0] = a[0]; v[1] = a[1]; v[2] = b[0]; v[3] = b[1];
    v[4] = c[0]; v[5] = c[1]; v[6] = d[0]; v[7] = d[1];
    base = min_base(v, 8);
    dx = big_from(d[0], base); dy = big_from(d[1], base);
    adx = big_sub(big_from(a[0], base), dx); ady = big_sub(big_from(a[1], base), dy);
    bdx = big_sub(big_from(b[0], base), dx); bdy = big_sub(big_from(b[1], base), dy);
    cdx = big_sub(big_from(c[0], base), dx); cdy = big_sub(big_from(c[1], base), dy);
    al = big_add(big_mul(adx, adx), big_mul(ady, ady));
    bl = big_add(big_mul(bdx, bdx), big_mul(bdy, bdy));
    cl = big_add(big_mul(cdx, cdx), big_mul(cdy, cdy));
    det = big_add(big_add(big_mul(al, big_sub(big_mul(bdx, cdy), big_mul(cdx, bdy))),
                          big_mul(bl, big_sub(big_mul(cdx, ady), big_mul(adx, cdy)))),
                  big_mul(cl, big_sub(big_mul(adx, bdy), big_mul(bdx, ady))));
    return big_sign(&det);
}

static int sgn(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

/* the inline fast paths (predicates.h) must return the very same double as the
   out-of-line predicates, bit for bit (they share the first stage and fall back) */
static int same_bits(double x, double y) { return memcmp(&x, &y, sizeof x) == 0; }
/* the larger side of the bounding box of the k points p[0..k-1], as the Delaunay computes
   it: the tightest e the semi-static filters accept (any larger one is valid too) */
static double box_side(const double *const *p, int k)
{
    double x0 = p[0][0], x1 = p[0][0], y0 = p[0][1], y1 = p[0][1];
    int i;
    for (i = 1; i < k; i++) {
        if (p[i][0] < x0) x0 = p[i][0];
        if (p[i][0] > x1) x1 = p[i][0];
        if (p[i][1] < y0) y0 = p[i][1];
        if (p[i][1] > y1) y1 = p[i][1];
    }
    return x1 - x0 > y1 - y0 ? x1 - x0 : y1 - y0;
}
/* ... and so must the semi-static variants, with the tight bound of the points and
   with a bound far too large to ever decide (always the dynamic path) */
static double orient_both(const double a[2], const double b[2], const double c[2])
{
    const double *p[3];
    double v = sk_orient2d(a, b, c), e;
    p[0] = a; p[1] = b; p[2] = c;
    e = box_side(p, 3);
    assert_true(same_bits(sk_orient2d_fast(a, b, c), v));
    assert_true(same_bits(sk_orient2d_fast_sb(a, b, c, sk_orient2d_static_bound(e)), v));
    assert_true(same_bits(sk_orient2d_fast_sb(a, b, c, HUGE_VAL), v));
    return v;
}
static double incircle_both(const double a[2], const double b[2], const double c[2],
                            const double d[2])
{
    const double *p[4];
    double v = sk_incircle(a, b, c, d), e;
    p[0] = a; p[1] = b; p[2] = c; p[3] = d;
    e = box_side(p, 4);
    assert_true(same_bits(sk_incircle_fast(a, b, c, d), v));
    assert_true(same_bits(sk_incircle_fast_sb(a, b, c, d, sk_incircle_static_bound(e)), v));
    assert_true(same_bits(sk_incircle_fast_sb(a, b, c, d, HUGE_VAL), v));
    return v;
}

/* own LCG (deterministic) */
static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}
static int irand(int n) { return (int)(urand() * n); }

static double ulps(double x, int k)
{
    int i;
    for (i = 0; i < k; i++) x = nextafter(x, HUGE_VAL);
    for (i = 0; i > k; i--) x = nextafter(x, -HUGE_VAL);
    return x;
}

/* checks one orient2d triple in all 6 orders against the oracle; returns its sign */
static int check_orient(const double a[2], const double b[2], const double c[2])
{
    int s = oracle_orient(a, b, c);
    assert_int_equal(sgn(orient_both(a, b, c)), s);
    assert_int_equal(sgn(orient_both(b, c, a)), s);
    assert_int_equal(sgn(orient_both(c, a, b)), s);
    assert_int_equal(sgn(orient_both(b, a, c)), -s);
    assert_int_equal(sgn(orient_both(a, c, b)), -s);
    assert_int_equal(sgn(orient_both(c, b, a)), -s);
    return s;
}

static int check_incircle(const double a[2], const double b[2], const double c[2],
                          const double d[2])
{
    int s = oracle_incircle(a, b, c, d);
    assert_int_equal(sgn(incircle_both(a, b, c, d)), s);
    assert_int_equal(sgn(incircle_both(b, c, a, d)), s);
    assert_int_equal(sgn(incircle_both(b, a, c, d)), -s);
    return s;
}

/* ---- tests ------------------------------------------------------------------------ */

static void orient_closed_form_cases(void **state)
{
    double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1}, d[2] = {2, 0}, e[2] = {-3, 0};
    double big1[2] = {1e60, 1e60}, big2[2] = {-1e60, -1e60}, mid[2] = {0, 0};
    (void)state;
    assert_true(sk_orient2d(a, b, c) > 0);
    assert_true(sk_orient2d(a, c, b) < 0);
    assert_true(sk_orient2d(a, b, d) == 0);
    assert_true(sk_orient2d(e, a, d) == 0);
    assert_true(sk_orient2d(a, a, c) == 0);
    assert_true(sk_orient2d(big1, big2, mid) == 0);
    /* the value in the fast path is the determinant itself */
    assert_true(sk_orient2d(a, b, c) == 1.0);
}

/* Kettner et al.'s classroom example: p = (0.5 + i u, 0.5 + j u), q = (12, 12),
   r = (24, 24) with u = 2^-53; naive evaluation gets many of these wrong. */
static void orient_classroom_grid_matches_oracle(void **state)
{
    double q[2] = {12, 12}, r[2] = {24, 24}, p[2];
    int i, j, pos = 0, neg = 0, zero = 0;
    (void)state;
    for (i = 0; i < 64; i++)
        for (j = 0; j < 64; j++) {
            int s;
            p[0] = 0.5 + i * ldexp(1.0, -53);
            p[1] = 0.5 + j * ldexp(1.0, -53);
            s = check_orient(p, q, r);
            pos += s > 0; neg += s < 0; zero += s == 0;
        }
    /* the grid straddles the line: all three outcomes occur */
    assert_true(pos > 0 && neg > 0 && zero > 0);
}

/* points on y = x (exactly collinear), then perturbed by a few ulps; random
   magnitudes from 1e-40 to 1e40 so the differences are often inexact */
static void orient_perturbed_diagonal_matches_oracle(void **state)
{
    int it, zero = 0, nonzero = 0;
    (void)state;
    rng_state = 12345;
    for (it = 0; it < 4000; it++) {
        double a[2], b[2], c[2], s1, s2, s3;
        s1 = ldexp(urand() + 0.5, irand(120) - 60) * (irand(2) ? 1 : -1);
        s2 = ldexp(urand() + 0.5, irand(120) - 60) * (irand(2) ? 1 : -1);
        s3 = ldexp(urand() + 0.5, irand(120) - 60) * (irand(2) ? 1 : -1);
        a[0] = a[1] = s1; b[0] = b[1] = s2; c[0] = c[1] = s3;
        if (it % 4 == 0) { /* exactly collinear */ }
        else if (it % 4 == 1) c[0] = ulps(c[0], irand(5) - 2);
        else if (it % 4 == 2) { c[1] = ulps(c[1], irand(3) - 1); a[0] = ulps(a[0], irand(3) - 1); }
        else { b[1] = ulps(b[1], 1); b[0] = ulps(b[0], -1); }
        if (check_orient(a, b, c) == 0) zero++; else nonzero++;
    }
    assert_true(zero > 100 && nonzero > 1000);
}

/* a line through two random points, c near the line at a huge offset (1e7) and
   tiny perturbations; also integer-grid collinear points with known answers */
static void orient_offset_lines_match_oracle(void **state)
{
    int it;
    (void)state;
    rng_state = 777;
    for (it = 0; it < 3000; it++) {
        double a[2], b[2], c[2], t = urand();
        double off = it % 2 ? 1e7 : -3.3e9;
        a[0] = off + urand(); a[1] = off + urand();
        b[0] = off + urand() * 100; b[1] = off + urand() * 100;
        c[0] = a[0] + t * (b[0] - a[0]);
        c[1] = a[1] + t * (b[1] - a[1]);     /* rounded: nearly on the line */
        c[0] = ulps(c[0], irand(3) - 1);
        (void)check_orient(a, b, c);
    }
    for (it = 0; it < 2000; it++) {
        /* integer points a + k (dx, dy): exactly collinear; +1 on one coordinate:
           sign = sign of the 2x2 integer determinant (closed form) */
        long long ax = irand(1 << 20) - (1 << 19), ay = irand(1 << 20) - (1 << 19);
        long long dx = irand(2001) - 1000, dy = irand(2001) - 1000;
        long long k1 = irand(1000) + 1, k2 = -(irand(1000) + 1), e = irand(3) - 1;
        double a[2], b[2], c[2];
        long long bx = ax + k1 * dx, by = ay + k1 * dy, cx = ax + k2 * dx, cy = ay + k2 * dy + e;
        long long det = (ax - cx) * (by - cy) - (ay - cy) * (bx - cx);
        a[0] = (double)ax + 1e7; a[1] = (double)ay - 1e7;
        b[0] = (double)bx + 1e7; b[1] = (double)by - 1e7;
        c[0] = (double)cx + 1e7; c[1] = (double)cy - 1e7;
        assert_int_equal(sgn(sk_orient2d(a, b, c)), det > 0 ? 1 : (det < 0 ? -1 : 0));
        assert_int_equal(check_orient(a, b, c), det > 0 ? 1 : (det < 0 ? -1 : 0));
    }
}

/* differences that are not representable (1 - 2^-80) force the exact stages;
   closed form: orient = 2 (cx - cy) */
static void orient_inexact_differences_match_oracle(void **state)
{
    double a[2] = {1, 1}, b[2] = {-1, -1}, c[2];
    int i, j;
    (void)state;
    for (i = -3; i <= 3; i++)
        for (j = -3; j <= 3; j++) {
            c[0] = ldexp(1.0, -80) + i * ldexp(1.0, -120);
            c[1] = ldexp(1.0, -80) + j * ldexp(1.0, -120);
            assert_int_equal(check_orient(a, b, c), i == j ? 0 : (i > j ? 1 : -1));
        }
}

static void incircle_closed_form_cases(void **state)
{
    double a[2] = {1, 0}, b[2] = {0, 1}, c[2] = {-1, 0};
    double on[2] = {0, -1}, in[2] = {0, 0}, out[2] = {2, 2};
    double p[2] = {0.6, 0.8};
    (void)state;
    assert_true(sk_incircle(a, b, c, in) > 0);
    assert_true(sk_incircle(a, b, c, out) < 0);
    assert_true(sk_incircle(a, b, c, on) == 0);
    assert_true(sk_incircle(c, b, a, in) < 0);       /* clockwise: sign flips */
    /* 0.6 and 0.8 are not exact doubles: the point is off the circle by rounding;
       the oracle decides */
    assert_int_equal(sgn(sk_incircle(a, b, c, p)), oracle_incircle(a, b, c, p));
}

/* integer points on x^2 + y^2 = (5k)^2 shifted by a large offset: exactly cocircular;
   a one-ulp nudge of the fourth point decides inside/outside */
static void incircle_cocircular_lattice_points_match_oracle(void **state)
{
    static const int pyth[12][2] = {{3, 4}, {4, 3}, {5, 0}, {0, 5}, {-3, 4}, {-4, 3},
                                    {-5, 0}, {0, -5}, {3, -4}, {-4, -3}, {4, -3}, {-3, -4}};
    int it, zero = 0, nonzero = 0;
    (void)state;
    rng_state = 99;
    for (it = 0; it < 3000; it++) {
        double k = (double)(irand(1000) + 1);
        double ox = it % 3 == 0 ? 1e7 : (it % 3 == 1 ? -2.5e8 : 0.0);
        double oy = it % 3 == 0 ? -1e7 : (it % 3 == 1 ? 3.0e6 : 0.0);
        double p[4][2];
        int i, s;
        for (i = 0; i < 4; i++) {
            int m = irand(12);
            p[i][0] = ox + k * pyth[m][0];
            p[i][1] = oy + k * pyth[m][1];
        }
        if (sk_orient2d(p[0], p[1], p[2]) == 0) continue;
        if (it % 2) { int q = irand(2); if (p[3][q] != 0.0) p[3][q] = ulps(p[3][q], irand(2) ? 1 : -1); }
        s = check_incircle(p[0], p[1], p[2], p[3]);
        if (s == 0) zero++; else nonzero++;
    }
    assert_true(zero > 200 && nonzero > 200);
}

/* points of a circle in floating point (cos, sin) with random centre and radius and
   mixed magnitudes: rounded, so nearly cocircular and with inexact differences */
static void incircle_near_cocircular_random_match_oracle(void **state)
{
    int it;
    (void)state;
    rng_state = 4242;
    for (it = 0; it < 3000; it++) {
        double cx = (urand() - 0.5) * (it % 2 ? 1e-3 : 1e7), cy = (urand() - 0.5) * 10;
        double r = ldexp(urand() + 0.5, irand(40) - 20);
        double p[4][2];
        int i;
        for (i = 0; i < 4; i++) {
            double th = urand() * 6.283185307179586;
            p[i][0] = cx + r * cos(th);
            p[i][1] = cy + r * sin(th);
        }
        if (it % 5 == 0) p[3][0] = ulps(p[3][0], irand(5) - 2);
        if (sk_orient2d(p[0], p[1], p[2]) < 0) {
            double t0 = p[0][0], t1 = p[0][1];
            p[0][0] = p[1][0]; p[0][1] = p[1][1]; p[1][0] = t0; p[1][1] = t1;
        }
        (void)check_incircle(p[0], p[1], p[2], p[3]);
    }
}

/* (1,0), (0,1), (-1,0) and d = (2^-80 * i, -1 + 2^-60 * j): differences like
   1 - 2^-80 are inexact, |det| is tiny: the exact stage decides */
static void incircle_inexact_differences_match_oracle(void **state)
{
    double a[2] = {1, 0}, b[2] = {0, 1}, c[2] = {-1, 0}, d[2];
    int i, j, zero = 0, pos = 0, neg = 0;
    (void)state;
    for (i = -4; i <= 4; i++)
        for (j = -4; j <= 4; j++) {
            int s;
            d[0] = i * ldexp(1.0, -80);
            d[1] = -1.0 + j * ldexp(1.0, -53);
            s = check_incircle(a, b, c, d);
            zero += s == 0; pos += s > 0; neg += s < 0;
        }
    assert_true(zero >= 1 && pos > 0 && neg > 0);
    /* every point of the row j = 0 except i = 0 is just outside */
    d[1] = -1.0;
    d[0] = ldexp(1.0, -80);
    assert_true(sk_incircle(a, b, c, d) < 0);
    d[0] = 0.0;
    assert_true(sk_incircle(a, b, c, d) == 0);
}

/* the corners of any axis-parallel rectangle are cocircular; with corners of very
   different magnitudes (1 - 2^-70 is not a double) the differences are inexact, and
   the first-order stage cannot decide: the exact stage must */
static void incircle_rectangles_with_inexact_differences(void **state)
{
    int it, zero = 0, pos = 0, neg = 0;
    (void)state;
    rng_state = 2024;
    for (it = 0; it < 3000; it++) {
        double x1 = ldexp(urand() + 0.5, -(irand(40) + 40)), y1 = ldexp(urand() + 0.5, -(irand(40) + 40));
        double x2 = urand() + 1.0, y2 = urand() + 2.0;
        double a[2], b[2], c[2], d[2];
        int s;
        a[0] = x1; a[1] = y1; b[0] = x2; b[1] = y1; c[0] = x2; c[1] = y2; d[0] = x1; d[1] = y2;
        if (it % 3 == 1) d[0] = ulps(d[0], irand(2) ? 1 : -1);
        if (it % 3 == 2) d[1] = ulps(d[1], irand(2) ? 1 : -1);
        s = check_incircle(a, b, c, d);
        if (it % 3 == 0) assert_int_equal(s, 0);
        zero += s == 0; pos += s > 0; neg += s < 0;
    }
    assert_true(zero >= 1000 && pos > 100 && neg > 100);
}

/* The inline fast paths against the oracle and bit for bit against the out-of-line
   predicates on a mix the Delaunay sees: well-separated points (the filter decides)
   and points on a line / circle at a 1e7 offset rounded to doubles (it cannot), in
   all argument orders (check_orient / check_incircle). */
static void fast_paths_match_out_of_line_and_oracle(void **state)
{
    int it, decided = 0, undecided = 0;
    (void)state;
    rng_state = 4242;
    for (it = 0; it < 3000; it++) {
        double off = it % 3 == 0 ? 0.0 : (it % 3 == 1 ? 1e7 : -6.4e5), r = 1.0 + 99.0 * urand();
        double a[2], b[2], c[2], d[2], t[4], naive;
        int k;
        for (k = 0; k < 4; k++) t[k] = 6.283185307179586 * urand();
        if (it % 2 == 0) {            /* generic */
            a[0] = off + r * urand(); a[1] = off + r * urand();
            b[0] = off + r * urand(); b[1] = off + r * urand();
            c[0] = off + r * urand(); c[1] = off + r * urand();
            d[0] = off + r * urand(); d[1] = off + r * urand();
        } else {                      /* on a circle (and c on the line a b), rounded */
            a[0] = off + r * cos(t[0]); a[1] = off + r * sin(t[0]);
            b[0] = off + r * cos(t[1]); b[1] = off + r * sin(t[1]);
            c[0] = off + r * cos(t[2]); c[1] = off + r * sin(t[2]);
            d[0] = off + r * cos(t[3]); d[1] = off + r * sin(t[3]);
        }
        if (oracle_orient(a, b, c) < 0) {  /* a, b, c counter-clockwise */
            double x = b[0], y = b[1];
            b[0] = c[0]; b[1] = c[1]; c[0] = x; c[1] = y;
        }
        (void)check_incircle(a, b, c, d);
        naive = sk_incircle_fast(a, b, c, d);
        /* the first stage decided when the plain determinant came back */
        {
            double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
            double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
            double det = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
                         (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                         (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
            if (same_bits(det, naive)) decided++; else undecided++;
        }
        if (it % 2 == 1) {            /* c on the line a b */
            double u = urand();
            c[0] = a[0] + u * (b[0] - a[0]);
            c[1] = a[1] + u * (b[1] - a[1]);
        }
        (void)check_orient(a, b, c);
        (void)check_orient(a, b, d);
    }
    assert_true(decided > 1000 && undecided > 100);
}

static void coordinate_domain_check(void **state)
{
    (void)state;
    assert_true(sk_pred_coord_ok(0.0));
    assert_true(sk_pred_coord_ok(-1e60));
    assert_true(sk_pred_coord_ok(1e-60));
    assert_true(sk_pred_coord_ok(123.5));
    assert_false(sk_pred_coord_ok(1e61));
    assert_false(sk_pred_coord_ok(1e-61));
    assert_false(sk_pred_coord_ok(HUGE_VAL));
    assert_false(sk_pred_coord_ok(nan("")));
}

/* the extremes of the domain: collinear/cocircular up to 1e60 and down to 1e-60 */
static void predicates_exact_at_domain_extremes(void **state)
{
    int it;
    (void)state;
    rng_state = 31337;
    for (it = 0; it < 1000; it++) {
        double sc = it % 2 ? 1e59 : 1e-59, p[4][2];
        int i;
        for (i = 0; i < 4; i++) {
            p[i][0] = sc * (irand(20) - 10);
            p[i][1] = sc * (irand(20) - 10);
        }
        if (it % 3 == 0 && p[3][0] != 0.0) p[3][0] = ulps(p[3][0], 1);
        (void)check_orient(p[0], p[1], p[2]);
        if (sk_orient2d(p[0], p[1], p[2]) > 0) (void)check_incircle(p[0], p[1], p[2], p[3]);
    }
}

/* The semi-static filters as the Delaunay uses them: one bound from the bounding box of
   a whole point set, applied to triples / quadruples of that set. Same bits as the
   out-of-line predicates (and the oracle's sign) whether the static bound decides or
   not; sets on two circles at a 1e7 offset (rounded: the exact stages), clustered (local triangles far smaller than the box) and
   at the two ends of the domain; the static path must actually decide most generic
   cases, and nearly cocircular ones must fall through. */
static void semi_static_filters_match_with_a_set_bound(void **state)
{
    enum { NP = 64 };
    int set, it, decided = 0, undecided = 0;
    (void)state;
    rng_state = 777;
    for (set = 0; set < 40; set++) {
        double pts[NP][2], x0, x1, y0, y1, e, sb_o, sb_i;
        double off = set % 4 == 1 ? 1e7 : 0.0, sc = set % 4 == 2 ? 1e58 : (set % 4 == 3 ? 1e-58 : 1.0);
        int i;
        for (i = 0; i < NP; i++) {
            /* half the set in a tight cluster (the box is 1000 times larger) */
            double r = i < NP / 2 ? 1.0 : 1000.0, t = 6.283185307179586 * urand();
            if (set % 4 == 1) {      /* on two circles, rounded: nearly cocircular */
                pts[i][0] = off + r * cos(t);
                pts[i][1] = off + r * sin(t);
            } else {
                pts[i][0] = off + sc * r * urand();
                pts[i][1] = off + sc * r * urand();
            }
        }
        x0 = x1 = pts[0][0]; y0 = y1 = pts[0][1];
        for (i = 1; i < NP; i++) {
            if (pts[i][0] < x0) x0 = pts[i][0];
            if (pts[i][0] > x1) x1 = pts[i][0];
            if (pts[i][1] < y0) y0 = pts[i][1];
            if (pts[i][1] > y1) y1 = pts[i][1];
        }
        e = x1 - x0 > y1 - y0 ? x1 - x0 : y1 - y0;
        sb_o = sk_orient2d_static_bound(e);
        sb_i = sk_incircle_static_bound(e);
        for (it = 0; it < 400; it++) {
            const double *a = pts[irand(NP)], *b = pts[irand(NP)], *c = pts[irand(NP)];
            const double *d = pts[irand(NP)];
            double vo = sk_orient2d(a, b, c), vi;
            assert_true(same_bits(sk_orient2d_fast_sb(a, b, c, sb_o), vo));
            assert_int_equal(sgn(vo), oracle_orient(a, b, c));
            if (vo <= 0.0) continue;
            vi = sk_incircle(a, b, c, d);
            assert_true(same_bits(sk_incircle_fast_sb(a, b, c, d, sb_i), vi));
            assert_int_equal(sgn(vi), oracle_incircle(a, b, c, d));
            if (fabs(vi) > sb_i) decided++; else undecided++;
        }
    }
    assert_true(decided > 1000);     /* the static path is taken ... */
    assert_true(undecided > 100);    /* ... and skipped (cluster quadruples, repeats) */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(orient_closed_form_cases),
        cmocka_unit_test(orient_classroom_grid_matches_oracle),
        cmocka_unit_test(orient_perturbed_diagonal_matches_oracle),
        cmocka_unit_test(orient_offset_lines_match_oracle),
        cmocka_unit_test(orient_inexact_differences_match_oracle),
        cmocka_unit_test(incircle_closed_form_cases),
        cmocka_unit_test(incircle_cocircular_lattice_points_match_oracle),
        cmocka_unit_test(incircle_near_cocircular_random_match_oracle),
        cmocka_unit_test(incircle_inexact_differences_match_oracle),
        cmocka_unit_test(incircle_rectangles_with_inexact_differences),
        cmocka_unit_test(fast_paths_match_out_of_line_and_oracle),
        cmocka_unit_test(coordinate_domain_check),
        cmocka_unit_test(predicates_exact_at_domain_extremes),
        cmocka_unit_test(semi_static_filters_match_with_a_set_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
