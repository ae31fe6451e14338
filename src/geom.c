/* SPDX-License-Identifier: BSD-3-Clause */
/* Plane geometry in the NED frame (x north, y east, metres). Every topological
   decision (do two segments touch, which side of a line) goes through the exact
   orient2d predicate; distances are ordinary floating point. */
#include "geom.h"
#include "predicates.h"
#include <math.h>

double sk_v2_norm(sk_vec2 a) { return sqrt(a.x * a.x + a.y * a.y); }

double sk_v2_dist(sk_vec2 a, sk_vec2 b) { return sk_v2_norm(sk_v2_sub(a, b)); }


int sk_seg_cross_proper(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    int o1 = sk_orient_sign(a, b, c), o2 = sk_orient_sign(a, b, d);
    int o3, o4;
    if (o1 * o2 < 0) {
        o3 = sk_orient_sign(c, d, a);
        o4 = sk_orient_sign(c, d, b);
        return o3 * o4 < 0;
    }
    if (o1 != 0 || o2 != 0) return 0;
    /* collinear (or degenerate): overlap of positive length along the line */
    {
        double lo1, hi1, lo2, hi2, lo, hi;
        int usex = (a.x != b.x) || (c.x != d.x);
        if (usex) {
            lo1 = a.x < b.x ? a.x : b.x; hi1 = a.x < b.x ? b.x : a.x;
            lo2 = c.x < d.x ? c.x : d.x; hi2 = c.x < d.x ? d.x : c.x;
        } else {
            lo1 = a.y < b.y ? a.y : b.y; hi1 = a.y < b.y ? b.y : a.y;
            lo2 = c.y < d.y ? c.y : d.y; hi2 = c.y < d.y ? d.y : c.y;
        }
        lo = lo1 > lo2 ? lo1 : lo2;
        hi = hi1 < hi2 ? hi1 : hi2;
        return hi > lo;
    }
}

double sk_seg_seg_dist2(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    if (sk_seg_intersect(a, b, c, d)) return 0.0;
    return sk_seg_seg_dist2_apart(a, b, c, d);
}

int sk_point_in_ring(const sk_vec2 *v, int n, sk_vec2 p)
{
    int i, j, inside = 0, s;
    if (n < 3) return 0;
    for (i = 0, j = n - 1; i < n; j = i++) {
        sk_vec2 a = v[j], b = v[i];
        /* half-open rule on x: the edge straddles the line x = p.x */
        if ((a.x <= p.x) != (b.x <= p.x)) {
            /* crossing on the +y ray: p lies to the right of an edge pointing +x,
               to the left of an edge pointing -x */
            s = sk_orient_sign(a, b, p);
            if (b.x > a.x ? s < 0 : s > 0) inside = !inside;
        }
    }
    return inside;
}

double sk_ring_area(const sk_vec2 *v, int n)
{
    /* shoelace about the first vertex (smaller cancellation far from the origin) */
    double s = 0.0;
    int i;
    if (n < 3) return 0.0;
    for (i = 1; i + 1 < n; i++) {
        double ax = v[i].x - v[0].x, ay = v[i].y - v[0].y;
        double bx = v[i + 1].x - v[0].x, by = v[i + 1].y - v[0].y;
        s += ax * by - ay * bx;
    }
    return 0.5 * s;
}
