/* SPDX-License-Identifier: BSD-3-Clause */
/* Geometry: segment predicates against an exact integer oracle, distances against
   closed forms and dense sampling, point-in-ring against winding by angle sums,
   ring areas. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "geom.h"
#include "support/maps.h"

/* exact integer orientation */
static int isign(long long ax, long long ay, long long bx, long long by, long long cx, long long cy)
{
    long long v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    return (v > 0) - (v < 0);
}

static int ion(long long ax, long long ay, long long bx, long long by, long long px, long long py)
{
    return isign(ax, ay, bx, by, px, py) == 0 &&
           px >= (ax < bx ? ax : bx) && px <= (ax > bx ? ax : bx) &&
           py >= (ay < by ? ay : by) && py <= (ay > by ? ay : by);
}

/* oracle: closed segments share a point */
static int i_intersect(const long long *s)
{
    int o1 = isign(s[0], s[1], s[2], s[3], s[4], s[5]), o2 = isign(s[0], s[1], s[2], s[3], s[6], s[7]);
    int o3 = isign(s[4], s[5], s[6], s[7], s[0], s[1]), o4 = isign(s[4], s[5], s[6], s[7], s[2], s[3]);
    if (o1 * o2 < 0 && o3 * o4 < 0) return 1;
    return ion(s[0], s[1], s[2], s[3], s[4], s[5]) || ion(s[0], s[1], s[2], s[3], s[6], s[7]) ||
           ion(s[4], s[5], s[6], s[7], s[0], s[1]) || ion(s[4], s[5], s[6], s[7], s[2], s[3]);
}

/* oracle: proper crossing or collinear overlap of positive length (by counting
   lattice-free overlap: project on the dominant axis) */
static int i_cross_proper(const long long *s)
{
    int o1 = isign(s[0], s[1], s[2], s[3], s[4], s[5]), o2 = isign(s[0], s[1], s[2], s[3], s[6], s[7]);
    int o3 = isign(s[4], s[5], s[6], s[7], s[0], s[1]), o4 = isign(s[4], s[5], s[6], s[7], s[2], s[3]);
    if (o1 * o2 < 0 && o3 * o4 < 0) return 1;
    if (o1 == 0 && o2 == 0 && !(s[0] == s[2] && s[1] == s[3])) {
        int ax = (s[0] != s[2]) ? 0 : 1;
        long long a0 = s[ax], a1 = s[2 + ax], b0 = s[4 + ax], b1 = s[6 + ax], lo, hi;
        if (a0 > a1) { long long t = a0; a0 = a1; a1 = t; }
        if (b0 > b1) { long long t = b0; b0 = b1; b1 = t; }
        lo = a0 > b0 ? a0 : b0;
        hi = a1 < b1 ? a1 : b1;
        return hi > lo;
    }
    return 0;
}

static void segment_predicates_match_integer_oracle(void **state)
{
    unsigned long long st = 3;
    int i, k, hits = 0, proper = 0;
    (void)state;
    for (i = 0; i < 200000; i++) {
        long long s[8];
        sk_vec2 a, b, c, d;
        int range = (i % 3 == 0) ? 3 : 10;     /* tiny ranges: many degenerate cases */
        for (k = 0; k < 8; k++) s[k] = (long long)(sup_rand01(&st) * (2 * range + 1)) - range;
        if (s[0] == s[2] && s[1] == s[3]) continue;
        if (s[4] == s[6] && s[5] == s[7]) continue;
        /* scaled and offset: exactness must survive large coordinates */
        a = sk_v2(1e6 + 0.125 * s[0], -3e6 + 0.125 * s[1]);
        b = sk_v2(1e6 + 0.125 * s[2], -3e6 + 0.125 * s[3]);
        c = sk_v2(1e6 + 0.125 * s[4], -3e6 + 0.125 * s[5]);
        d = sk_v2(1e6 + 0.125 * s[6], -3e6 + 0.125 * s[7]);
        assert_int_equal(sk_seg_intersect(a, b, c, d), i_intersect(s));
        assert_int_equal(sk_seg_cross_proper(a, b, c, d), i_cross_proper(s));
        if (i_intersect(s)) {
            hits++;
            assert_true(sk_seg_seg_dist2(a, b, c, d) == 0.0);
        } else {
            assert_true(sk_seg_seg_dist2(a, b, c, d) > 0.0);
        }
        proper += i_cross_proper(s);
    }
    assert_true(hits > 10000 && proper > 5000);
}

static void distances_match_closed_forms_and_sampling(void **state)
{
    unsigned long long st = 11;
    int i, j;
    (void)state;
    /* closed forms */
    assert_true(sk_seg_point_dist2(sk_v2(0, 0), sk_v2(10, 0), sk_v2(5, 3)) == 9.0);
    assert_true(sk_seg_point_dist2(sk_v2(0, 0), sk_v2(10, 0), sk_v2(-3, 4)) == 25.0);
    assert_true(sk_seg_point_dist2(sk_v2(0, 0), sk_v2(10, 0), sk_v2(13, -4)) == 25.0);
    assert_true(sk_seg_point_dist2(sk_v2(2, 2), sk_v2(2, 2), sk_v2(5, 6)) == 25.0);
    assert_true(sk_seg_seg_dist2(sk_v2(0, 0), sk_v2(10, 0), sk_v2(0, 2), sk_v2(10, 2)) == 4.0);
    assert_true(fabs(sk_v2_dist(sk_v2(1, 1), sk_v2(4, 5)) - 5.0) < 1e-15);
    /* sampling: the true minimum lies below every sample and above the fine sampled
       minimum minus the sampling error */
    for (i = 0; i < 3000; i++) {
        sk_vec2 a = sk_v2(sup_rand01(&st) * 100, sup_rand01(&st) * 100);
        sk_vec2 b = sk_v2(sup_rand01(&st) * 100, sup_rand01(&st) * 100);
        sk_vec2 c = sk_v2(sup_rand01(&st) * 100, sup_rand01(&st) * 100);
        sk_vec2 d = sk_v2(sup_rand01(&st) * 100, sup_rand01(&st) * 100);
        double dd = sqrt(sk_seg_seg_dist2(a, b, c, d)), best = 1e30, best_p = 1e30;
        double step = 1.0 / 400, lab = sk_v2_dist(a, b), lcd = sk_v2_dist(c, d);
        for (j = 0; j <= 400; j++) {
            sk_vec2 p = sk_v2(a.x + j * step * (b.x - a.x), a.y + j * step * (b.y - a.y));
            double dp = sqrt(sk_seg_point_dist2(c, d, p));
            assert_true(dp >= dd - 1e-9);
            if (dp < best) best = dp;
            {
                double q = sk_v2_dist(p, c);
                if (q < best_p) best_p = q;
            }
        }
        assert_true(best <= dd + 0.5 * step * lab + 1e-9);
        assert_true(sqrt(sk_seg_point_dist2(a, b, c)) <= best_p + 0.5 * step * lab + 1e-9);
        (void)lcd;
    }
}

/* winding number by summing angles: 0 outside, +-1 inside a simple ring */
static int angle_winding(const sk_vec2 *v, int n, sk_vec2 p)
{
    double s = 0;
    int i;
    for (i = 0; i < n; i++) {
        sk_vec2 a = sk_v2_sub(v[i], p), b = sk_v2_sub(v[(i + 1) % n], p);
        s += atan2(sk_v2_cross(a, b), sk_v2_dot(a, b));
    }
    return (int)floor(fabs(s) / 6.283185307179586 + 0.5);
}

static void point_in_ring_matches_angle_winding(void **state)
{
    unsigned long long st = 5;
    int t, i;
    (void)state;
    for (t = 0; t < 200; t++) {
        /* a random star-shaped (hence simple) ring about the origin */
        sk_vec2 v[40];
        int n = 3 + t % 37;
        double area = 0, ex = 0;
        for (i = 0; i < n; i++) {
            double ang = 6.283185307179586 * (i + 0.8 * sup_rand01(&st)) / n;
            double r = 10 + 90 * sup_rand01(&st);
            v[i] = sk_v2(r * cos(ang), r * sin(ang));
        }
        for (i = 0; i < n; i++) {
            sk_vec2 a = v[i], b = v[(i + 1) % n];
            ex += 0.5 * (a.x * b.y - b.x * a.y);
        }
        area = sk_ring_area(v, n);
        assert_true(fabs(area - ex) < 1e-9 * fabs(ex));
        assert_true(area > 0);     /* increasing angle: counter-clockwise */
        for (i = 0; i < 500; i++) {
            sk_vec2 p = sk_v2(-120 + 240 * sup_rand01(&st), -120 + 240 * sup_rand01(&st));
            assert_int_equal(sk_point_in_ring(v, n, p), angle_winding(v, n, p));
        }
    }
    /* known areas, large offsets */
    {
        sk_vec2 sq[4];
        sq[0] = sk_v2(1e7, 1e7); sq[1] = sk_v2(1e7 + 1, 1e7);
        sq[2] = sk_v2(1e7 + 1, 1e7 + 1); sq[3] = sk_v2(1e7, 1e7 + 1);
        assert_true(sk_ring_area(sq, 4) == 1.0);
        assert_int_equal(sk_point_in_ring(sq, 4, sk_v2(1e7 + 0.5, 1e7 + 0.5)), 1);
        assert_int_equal(sk_point_in_ring(sq, 4, sk_v2(1e7 + 1.5, 1e7 + 0.5)), 0);
        assert_true(sk_ring_area(sq, 2) == 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(segment_predicates_match_integer_oracle),
        cmocka_unit_test(distances_match_closed_forms_and_sampling),
        cmocka_unit_test(point_in_ring_matches_angle_winding),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
