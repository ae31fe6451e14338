/* 2-D Delaunay triangulation of a point set, in the pool. */
#ifndef SK_DELAUNAY_H
#define SK_DELAUNAY_H
#include "arena.h"
#include "geom.h"
#include "skerry.h"

typedef struct sk_delaunay {
    int npts;             /* input points */
    const sk_vec2 *pts;
    int ntri;             /* finite triangles */
    int *tri;             /* 3*ntri vertex indices, counter-clockwise */
    int *adj;             /* 3*ntri: neighbour across the edge opposite vertex k, or -1 */
    int *dup_of;          /* npts: index of the point this one duplicates, or itself */
} sk_delaunay;

/* Triangulates pts[0..n-1]. Duplicate points are merged (dup_of), collinear input
   gives ntri = 0. Expected O(n log n). Scratch and output come from the arena. */
skerry_status sk_delaunay_build(sk_delaunay *dt, const sk_vec2 *pts, int n, sk_arena *a);
/* Circumcentre of triangle t. */
sk_vec2 sk_delaunay_circumcentre(const sk_delaunay *dt, int t);

#endif
