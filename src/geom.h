/* SPDX-License-Identifier: BSD-3-Clause */
/* Plane geometry in the NED frame: x north, y east, metres. */
#ifndef SK_GEOM_H
#define SK_GEOM_H
#include "predicates.h"

typedef struct sk_vec2 { double x, y; } sk_vec2;

static inline sk_vec2 sk_v2(double x, double y) { sk_vec2 r; r.x = x; r.y = y; return r; }
static inline sk_vec2 sk_v2_sub(sk_vec2 a, sk_vec2 b) { return sk_v2(a.x - b.x, a.y - b.y); }
static inline sk_vec2 sk_v2_add(sk_vec2 a, sk_vec2 b) { return sk_v2(a.x + b.x, a.y + b.y); }
static inline sk_vec2 sk_v2_scale(sk_vec2 a, double s) { return sk_v2(a.x * s, a.y * s); }
static inline double sk_v2_dot(sk_vec2 a, sk_vec2 b) { return a.x * b.x + a.y * b.y; }
static inline double sk_v2_cross(sk_vec2 a, sk_vec2 b) { return a.x * b.y - a.y * b.x; }
double sk_v2_norm(sk_vec2 a);
double sk_v2_dist(sk_vec2 a, sk_vec2 b);

/* Sign of the exact orientation of (a, b, c): +1 counter-clockwise, -1 clockwise,
   0 collinear (sk_orient2d, through its inline filtered fast path). */
static inline int sk_orient_sign(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    double pa[2], pb[2], pc[2], o;
    pa[0] = a.x; pa[1] = a.y;
    pb[0] = b.x; pb[1] = b.y;
    pc[0] = c.x; pc[1] = c.y;
    o = sk_orient2d_fast(pa, pb, pc);
    return (o > 0) - (o < 0);
}
/* Squared distance from p to segment [a,b]. Inline, on scalars: the hot loops of the
   edge index, the Voronoi builder and the refinement call it (a call with the
   vectors as arguments cost a spill and a store-forwarding stall per call). */
static inline double sk_seg_point_dist2(sk_vec2 a, sk_vec2 b, sk_vec2 p)
{
    double dx = b.x - a.x, dy = b.y - a.y, wx = p.x - a.x, wy = p.y - a.y;
    double l2 = dx * dx + dy * dy, t, ex, ey;
    if (!(l2 > 0.0)) return wx * wx + wy * wy;
    t = (wx * dx + wy * dy) / l2;
    if (t <= 0.0) return wx * wx + wy * wy;
    if (t >= 1.0) { wx = p.x - b.x; wy = p.y - b.y; return wx * wx + wy * wy; }
    ex = wx - t * dx;
    ey = wy - t * dy;
    return ex * ex + ey * ey;
}
/* Squared distance between segments [a,b] and [c,d] that do not intersect (the
   caller knows): the least distance of an end point to the other segment. */
static inline double sk_seg_seg_dist2_apart(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    double m = sk_seg_point_dist2(a, b, c), t;
    t = sk_seg_point_dist2(a, b, d); if (t < m) m = t;
    t = sk_seg_point_dist2(c, d, a); if (t < m) m = t;
    t = sk_seg_point_dist2(c, d, b); if (t < m) m = t;
    return m;
}
/* Squared distance between segments [a,b] and [c,d] (0 if they intersect). */
double sk_seg_seg_dist2(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d);
/* c collinear with [a,b]: 1 if c lies within the closed bounding box of [a,b] */
static inline int sk_on_collinear_seg(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    return (c.x >= (a.x < b.x ? a.x : b.x)) && (c.x <= (a.x > b.x ? a.x : b.x)) &&
           (c.y >= (a.y < b.y ? a.y : b.y)) && (c.y <= (a.y > b.y ? a.y : b.y));
}

/* 1 if the bounding boxes of [a,b] and [c,d] are disjoint (exact comparisons) */
static inline int sk_seg_boxes_apart(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    return (a.x < b.x ? a.x : b.x) > (c.x > d.x ? c.x : d.x) ||
           (c.x < d.x ? c.x : d.x) > (a.x > b.x ? a.x : b.x) ||
           (a.y < b.y ? a.y : b.y) > (c.y > d.y ? c.y : d.y) ||
           (c.y < d.y ? c.y : d.y) > (a.y > b.y ? a.y : b.y);
}

/* 1 if closed segments [a,b] and [c,d] share a point (exact, via orient2d). Inline:
   the edge index and the refinement test it in their hot loops. */
static inline int sk_seg_intersect(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    int o1, o2, o3, o4;
    if (sk_seg_boxes_apart(a, b, c, d)) return 0;    /* quick reject */
    o1 = sk_orient_sign(a, b, c);
    o2 = sk_orient_sign(a, b, d);
    if (o1 != 0 && o1 == o2) return 0;
    o3 = sk_orient_sign(c, d, a);
    o4 = sk_orient_sign(c, d, b);
    if (o3 != 0 && o3 == o4) return 0;
    if (o1 != 0 || o2 != 0 || o3 != 0 || o4 != 0) return 1;
    /* all four collinear: the boxes overlap (checked above) so do the segments,
       unless a segment is a single point off the other: handled by the box test
       along the common line */
    return sk_on_collinear_seg(a, b, c) || sk_on_collinear_seg(a, b, d) ||
           sk_on_collinear_seg(c, d, a) || sk_on_collinear_seg(c, d, b);
}

/* 1 if the open segments cross properly or overlap collinearly (exact). */
int sk_seg_cross_proper(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d);
/* Crossing-number point-in-ring test: 1 inside, 0 outside (points on the boundary
   may go either way). */
int sk_point_in_ring(const sk_vec2 *v, int n, sk_vec2 p);
/* Signed area (positive for counter-clockwise in the x-y plane). */
double sk_ring_area(const sk_vec2 *v, int n);

#endif
