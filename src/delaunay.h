/* SPDX-License-Identifier: BSD-3-Clause */
/* 2-D Delaunay triangulation of a point set, in the pool. */
#ifndef SK_DELAUNAY_H
#define SK_DELAUNAY_H
#include <stddef.h>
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

/* ---- details of the contract above (additive) ----------------------------------
   - Every group of equal points is represented by its smallest index: dup_of[i] is
     that index for every member (itself for the representative), and tri[] only
     uses representatives. pts must stay valid while dt is used (dt->pts = pts).
   - Triangles are strictly counter-clockwise (exact orient2d > 0), every circumcircle
     is empty of input points (exact incircle <= 0); with cocircular points the choice
     among Delaunay triangulations is deterministic. adj is symmetric; -1 marks a
     convex hull edge. Collinear points on the hull are vertices (ntri = 2m - 2 - h for
     m distinct points, h of them on the hull boundary).
   - Status: SKERRY_E_ARG for NULL dt/a, n < 0, n > 2^26, pts NULL with n > 0, or a
     coordinate that is not finite or outside the exact-predicate domain
     (sk_pred_coord_ok: 0 or magnitude in [1e-60, 1e60]); SKERRY_E_NOMEM when the
     arena runs out; SKERRY_E_INTERNAL when a walk or flip cap is hit (should not
     happen). On any error the arena is reset to where it was and dt is zeroed.
   - Memory: the output (dup_of, tri and adj sized for 2n - 4 triangles) stays in the
     arena; the scratch (about 90 bytes a point) is given back before returning.
     sk_delaunay_memsize(n) bytes of free arena always suffice (about 150 n). */
size_t sk_delaunay_memsize(int n);

#endif
