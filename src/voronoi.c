/* SPDX-License-Identifier: BSD-3-Clause */
/* Voronoi roadmap (the seed paper's step 1).
 *
 * Generators (sk_voronoi_generators, roadmap.h): by default every ring (boundary,
 * land shells, holes) is walked by arc length and a generator placed every <= dd
 * (equal pieces between corners; at least 3 per ring); SK_GEN_VERTEX instead makes
 * every ring vertex a generator and cuts every edge into ceil(len / dd) pieces.
 * Delaunay triangulation of the generators; Voronoi vertices are the triangles'
 * circumcentres, Voronoi edges join the circumcentres of adjacent triangles (dual
 * edges).
 *
 * Pruning. A vertex is kept when it is in water and at least clearance_m from every
 * map edge. The circumcircle (radius R) holds no generator inside and every ring
 * point lies on a short piece between consecutive generators, so gen_lb(R) <=
 * dist(centre, map edges) <= R (the upper bound because the generators lie on map
 * edges). A vertex whose lower bound already exceeds the clearance is kept without
 * a query, one whose R is below the clearance is dropped, and only those in between
 * query the edge index.
 * An edge is kept when its segment keeps the clearance: accepted at once when a
 * lower bound allows it (every point of a Voronoi edge has an empty disc through its
 * two generators, so the same argument applies along the edge; see edge_far),
 * otherwise by sk_edge_index_segment_clear.
 *
 * Water or land is decided once per connected component: vertices joined by a clear
 * segment lie on the same side of every map edge, so one point-in-water query per
 * component (sk_edge_index_point_in_water) classifies all of its vertices (a
 * per-vertex water test before the distance query costs more than it saves:
 * docs/benchmarks.md, "Code notes"). Only the O(1) side test of the edge index is made per
 * vertex: a centre in a sub-cell of its side raster that no map edge comes near has
 * that sub-cell's side; one on land is dropped at once (it could only join a land
 * component: on the headline map that drops the island interiors, a third of the
 * kept centres, before their edges and component tests), one in water marks its
 * component as water.
 *
 * Coincident circumcentres (cocircular generators) of adjacent triangles are merged
 * into one node when they lie within 1e-9 of the map size of each other and both
 * are farther than that from the map edges (so on the same side of every edge).
 */
#include <math.h>
#include <string.h>
#include "roadmap.h"
#include "common.h"
#include "predicates.h"
#include "delaunay.h"
#include "budget.h"

static double dist2d(sk_vec2 a, sk_vec2 b)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    return sqrt(dx * dx + dy * dy);   /* map coordinates are far from overflow */
}

/* ---- generator placement ------------------------------------------------------ */

void sk_voronoi_opts_default(sk_voronoi_opts *o)
{
    if (!o) return;
    o->placement = SK_GEN_ARC;
    o->convex_deg = SK_GEN_CONVEX_DEG;
    o->reflex_deg = SK_GEN_REFLEX_DEG;
    o->straits = 0;
}

/* k mod n for 0 <= k < 2n: ring indices one lap ahead at most (an integer division
   per ring vertex cost a fifth of the placement) */
static int wrap(int k, int n) { return k >= n ? k - n : k; }

/* turn of the ring direction at vertex i, radians in [0, pi]; *left = 1 for a left
   (counter-clockwise) turn */
static double turn_at(const sk_map *m, const sk_ring *rg, int i, int *left)
{
    int n = rg->n;
    sk_vec2 p = m->v[rg->first + wrap(i + n - 1, n)], c = m->v[rg->first + i];
    sk_vec2 q = m->v[rg->first + wrap(i + 1, n)];
    double ax = c.x - p.x, ay = c.y - p.y, bx = q.x - c.x, by = q.y - c.y;
    double cr = ax * by - ay * bx, dt = ax * bx + ay * by;
    *left = cr > 0.0;
    return atan2(fabs(cr), dt);
}

/* 1 if vertex i of ring rg is a corner under the placement (use_cvx / use_rfx: that
   kind of corner is enabled, i.e. its threshold is below 180 degrees). Land lies
   left of land shells and holes (shells counter-clockwise, holes clockwise) and right
   of the boundary (counter-clockwise), so a left turn is a headland (land-convex)
   corner on land rings and a bay corner on the boundary. */
static int is_corner(const sk_map *m, const sk_ring *rg, int i, int vertex_mode,
                     int use_cvx, int use_rfx, double cvx_rad, double rfx_rad)
{
    int left, convex;
    double t;
    if (vertex_mode) return 1;
    if (!use_cvx && !use_rfx) return 0;
    t = turn_at(m, rg, i, &left);
    convex = rg->kind == SKERRY_RING_BOUNDARY ? !left : left;
    if (convex ? !use_cvx : !use_rfx) return 0;
    return t >= (convex ? cvx_rad : rfx_rad) && t > 0.0;
}

/* minus the cosine of the turn at vertex i (larger: sharper; no trigonometry) */
static double sharpness(const sk_map *m, const sk_ring *rg, int i)
{
    int n = rg->n;
    sk_vec2 p = m->v[rg->first + wrap(i + n - 1, n)], c = m->v[rg->first + i];
    sk_vec2 q = m->v[rg->first + wrap(i + 1, n)];
    double ax = c.x - p.x, ay = c.y - p.y, bx = q.x - c.x, by = q.y - c.y;
    double l = sqrt((ax * ax + ay * ay) * (bx * bx + by * by));
    return l > 0.0 ? -(ax * bx + ay * by) / l : -1.0;
}

/* walker along a run of ring vertices: position at arc length t from the run start,
   moving forward only */
typedef struct walker {
    const sk_map *m;
    const sk_ring *rg;
    const double *elen;  /* ring edge lengths by first vertex, or NULL */
    int i0, nedge;    /* run: edges i0 .. i0+nedge-1 (mod n) */
    int j;            /* current edge of the run */
    double acc, len;  /* arc length at the start of edge j, length of edge j */
} walker;

static sk_vec2 w_vert(const walker *w, int j)
{
    return w->m->v[w->rg->first + wrap(w->i0 + j, w->rg->n)];
}

/* length of edge j of the run */
static double w_len(const walker *w, int j)
{
    if (w->elen) return w->elen[w->rg->first + wrap(w->i0 + j, w->rg->n)];
    return dist2d(w_vert(w, j), w_vert(w, j + 1));
}

static void w_init(walker *w, const sk_map *m, const sk_ring *rg, const double *elen,
                   int i0, int nedge)
{
    w->m = m; w->rg = rg; w->elen = elen; w->i0 = i0; w->nedge = nedge;
    w->j = 0; w->acc = 0.0;
    w->len = w_len(w, 0);
}

/* position at arc length t (t >= the previous t); the vertices passed lie strictly
   inside the previous piece: they are w_vert(j_before + 1 .. j_after) */
static sk_vec2 w_at(walker *w, double t)
{
    sk_vec2 a, b;
    double f;
    while (w->j < w->nedge - 1 && w->acc + w->len <= t) {
        w->acc += w->len;
        w->j++;
        w->len = w_len(w, w->j);
    }
    a = w_vert(w, w->j);
    b = w_vert(w, w->j + 1);
    f = w->len > 0.0 ? (t - w->acc) / w->len : 0.0;
    if (!(f > 0.0)) f = 0.0;
    if (f > 1.0) f = 1.0;
    return sk_v2(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
}

/* An interpolated generator between map vertices can land below the exact
   predicates' domain (0 < |x| < SK_PRED_MIN_ABS, e.g. on an edge from x = 0 to
   x = 3e-59) although every map vertex is inside it; such a coordinate is moved to 0,
   a shift below 1e-60 m. */
static sk_vec2 flush_tiny(sk_vec2 p)
{
    if (fabs(p.x) < SK_PRED_MIN_ABS) p.x = 0.0;
    if (fabs(p.y) < SK_PRED_MIN_ABS) p.y = 0.0;
    return p;
}

/* one run of ring rg from vertex i0 over nedge edges, arc length L, cut into pieces
   equal pieces: writes the pieces generators (the run start first) at out[*k..] and
   updates the bounds (gs->cmax_m and gs->hmax_m as squares). */
static void place_run(const sk_map *m, const sk_ring *rg, const double *elen, int i0,
                      int nedge, double L, long pieces, sk_vec2 *out, int *gedge, long *k,
                      sk_gen_stats *gs)
{
    walker w;
    sk_vec2 g = m->v[rg->first + i0];
    int ge = i0;      /* ring edge (local index) that g lies on */
    long s;
    double ds = L / (double)pieces;
    w_init(&w, m, rg, elen, i0, nedge);
    if (ds > gs->smax_m) gs->smax_m = ds;
    for (s = 0; s < pieces; s++) {
        int j0 = w.j, j;
        sk_vec2 h;
        double c, hmax = 0.0;
        if (out) out[*k] = g;
        if (gedge) gedge[*k] = rg->first + ge;
        (*k)++;
        h = s + 1 < pieces ? flush_tiny(w_at(&w, ds * (double)(s + 1)))
                           : m->v[rg->first + wrap(i0 + nedge, rg->n)];
        if (s + 1 == pieces) {      /* the rest of the run */
            while (w.j < w.nedge - 1) { w.j++; }
        }
        /* squared here, the root once at the end (place_generators): the root is
           monotone, so the root of the largest square is the largest root */
        c = (h.x - g.x) * (h.x - g.x) + (h.y - g.y) * (h.y - g.y);
        if (c > gs->cmax_m) gs->cmax_m = c;
        for (j = j0 + 1; j <= w.j; j++) {   /* vertices inside the piece */
            double d2 = sk_seg_point_dist2(g, h, w_vert(&w, j));
            if (d2 > hmax) hmax = d2;
        }
        if (hmax > gs->hmax_m) gs->hmax_m = hmax;
        g = h;
        ge = wrap(i0 + w.j, rg->n);
    }
}

/* What a counting pass learns for the placing pass that follows (same map and
   options): every ring edge's length, and each ring's first run start and corner
   count. */
typedef struct gen_cache {
    double *elen;              /* by the index in m->v of the edge's first vertex */
    int *ring_i0, *ring_nc;    /* per ring */
    int filled;                /* 1 once a pass has completed */
} gen_cache;

/* sk_voronoi_generators; with gedge not NULL also the map edge of each generator
   (gedge[k]: the index in m->v of the first vertex of the ring edge it lies on);
   with gc not NULL, filled by the first pass and used by the next */
static long place_generators(const sk_map *m, double dd, const sk_voronoi_opts *o,
                             sk_vec2 *out, int *gedge, gen_cache *gc, long cap,
                             sk_gen_stats *gsout)
{
    sk_voronoi_opts def;
    sk_gen_stats gs;
    long k = 0;
    int r, vmode, ucv, urf, walk = out != NULL || gedge != NULL || gsout != NULL;
    double cvx, rfx;
    if (!m || !isfinite(dd) || !(dd > 0.0) || cap < 0) return -1;
    if (!o) { sk_voronoi_opts_default(&def); o = &def; }
    if (o->placement != SK_GEN_ARC && o->placement != SK_GEN_VERTEX) return -1;
    if (!(o->convex_deg >= 0.0) || !(o->reflex_deg >= 0.0)) return -1;   /* also NaN */
    vmode = o->placement == SK_GEN_VERTEX;
    ucv = o->convex_deg < 180.0;
    urf = o->reflex_deg < 180.0;
    cvx = o->convex_deg * SK_DEG;
    rfx = o->reflex_deg * SK_DEG;
    memset(&gs, 0, sizeof gs);
    for (r = 0; r < m->nring; r++) {
        const sk_ring *rg = &m->ring[r];
        int n = rg->n, i, i0 = -1, ncorner = 0, minp, cached = gc && gc->filled;
        double *elen = gc ? gc->elen : NULL;
        if (n < 3) return -1;        /* sk_map_build guarantees rings of >= 3 vertices */
        if (cached) {
            i0 = gc->ring_i0[r];
            ncorner = gc->ring_nc[r];
        } else {
            for (i = 0; i < n; i++)
                if (is_corner(m, rg, i, vmode, ucv, urf, cvx, rfx)) { if (i0 < 0) i0 = i; ncorner++; }
            if (ncorner == 0) {          /* one closed run from the sharpest vertex */
                double best = -2.0;
                for (i = 0; i < n; i++) {
                    double t = sharpness(m, rg, i);
                    if (t > best) { best = t; i0 = i; }
                }
            }
            if (gc) { gc->ring_i0[r] = i0; gc->ring_nc[r] = ncorner; }
        }
        gs.corners += ncorner;
        /* at least 3 generators per ring: 3 pieces for a single run, 2 each for two */
        minp = ncorner <= 1 ? 3 : ncorner == 2 ? 2 : 1;
        /* runs from corner to corner (a single run around the ring if <= 1 corner) */
        {
            int a = i0, guard;
            for (guard = 0; guard < n; guard++) {
                int b = a, ne = 0;
                double L = 0.0, pieces;
                do {                   /* to the next corner, or back to the start */
                    int nb = wrap(b + 1, n);
                    if (!elen) L += dist2d(m->v[rg->first + b], m->v[rg->first + nb]);
                    else if (cached) L += elen[rg->first + b];
                    else L += elen[rg->first + b] = dist2d(m->v[rg->first + b], m->v[rg->first + nb]);
                    b = nb;
                    ne++;
                } while (b != i0 &&
                         (ncorner <= 1 || !is_corner(m, rg, b, vmode, ucv, urf, cvx, rfx)));
                pieces = ceil(L / dd);
                if (!(pieces >= (double)minp)) pieces = (double)minp;
                if (pieces > (double)(cap - k)) return -1;
                if (walk)
                    place_run(m, rg, cached ? elen : NULL, a, ne, L, (long)pieces, out, gedge,
                              &k, &gs);
                else k += (long)pieces;
                a = b;
                if (a == i0) break;
            }
        }
    }
    if (gc) gc->filled = 1;
    gs.cmax_m = sqrt(gs.cmax_m);    /* place_run kept the squares */
    gs.hmax_m = sqrt(gs.hmax_m);
    if (gsout) *gsout = gs;
    return k;
}

long sk_voronoi_generators(const sk_map *m, double dd, const sk_voronoi_opts *o,
                           sk_vec2 *out, long cap, sk_gen_stats *gsout)
{
    return place_generators(m, dd, o, out, NULL, NULL, cap, gsout);
}

/* Lower bound on the distance to the map edges of a point whose disc of radius rho
   holds no generator inside (a circumcentre: rho = R; a point of a Voronoi edge:
   rho = its distance to the edge's generators). Every point p of the rings lies on
   a piece between consecutive generators g1, g2 (sk_gen_stats): within arc length
   smax/2, hence distance smax/2, of g1 or g2, so |p - c| >= rho - smax/2; and within
   hmax of the chord [g1, g2], whose points are at least sqrt(rho^2 - cmax^2/4) from
   the centre (both chord ends are outside the open disc), so
   |p - c| >= sqrt(rho^2 - cmax^2/4) - hmax. The larger bound, less eps. */
static double gen_lb(const sk_gen_stats *gs, double rho, double eps)
{
    double lb = rho - 0.5 * gs->smax_m, q = rho * rho - 0.25 * gs->cmax_m * gs->cmax_m;
    if (q > 0.0) {
        double l2 = sqrt(q) - gs->hmax_m;
        if (l2 > lb) lb = l2;
    }
    return lb - eps;
}

/* 1 if the dual edge of triangle t's edge j (the Voronoi edge between its
   circumcentre and its neighbour's, length L) is provably farther than need from
   the map edges. Every point p of a Voronoi edge between generators ga, gb has an
   empty disc of radius |p - ga| around it, so gen_lb applies with rho = min over the
   edge of |p - ga|; the endpoint bound (da + db - L)/2 also holds. The cheap bounds
   are tried first. */
static int edge_far(const sk_delaunay *dt, int t, int j, const sk_vec2 *cc,
                    const double *dlb, const sk_gen_stats *gs, double L2, double need,
                    double eps)
{
    static const int NEXT[3] = {1, 2, 0};
    int u = dt->adj[3 * t + j];
    sk_vec2 ga = dt->pts[dt->tri[3 * t + NEXT[j]]];
    double rho2, rho, q, s = dlb[t] + dlb[u] - 2.0 * need;
    if (s > 0.0 && L2 < s * s) return 1;           /* (da + db - L) / 2 > need */
    rho2 = sk_seg_point_dist2(cc[t], cc[u], ga);
    rho = sqrt(rho2);
    if (rho - 0.5 * gs->smax_m - eps > need) return 1;
    q = rho2 - 0.25 * gs->cmax_m * gs->cmax_m;
    return q > 0.0 && sqrt(q) - gs->hmax_m - eps > need;
}


/* ---- quick refusals from the coast next to the generators ----------------------------
   A Voronoi vertex or edge near the coast is usually refused because of the coast
   pieces between its own generators and their ring neighbours (a Voronoi edge dual to
   two consecutive generators crosses the coast between them when its ends lie on
   either side). Before the edge index query, those few map edges are tested with the
   same arithmetic as the query; a violation found there (by a margin of 1e-9 relative,
   so rounding cannot matter) is a violation the query would find too, so the result is
   the same, only cheaper. Nothing is ever accepted here. */
#define PIECE_EDGES 8          /* map edges tested per coast piece */

typedef struct gen_coast {
    const sk_map *m;
    const int *gedge;          /* map edge (index of its first vertex) of each generator */
    const int *gring;          /* ring of each generator */
    const int *gnext;          /* the next generator along its ring */
    const int *pcnt;           /* map edges of the piece from it to the next (capped) */
} gen_coast;

/* If generators ga and gb are neighbours on their ring, the ring edges of the coast
   piece between them (at most PIECE_EDGES, by local index from *i0) in *cnt, and 1;
   else 0. */
static int coast_piece(const gen_coast *gc, int ga, int gb, int *i0, int *cnt)
{
    int from;
    if (gc->gnext[ga] == gb) from = ga;
    else if (gc->gnext[gb] == ga) from = gb;
    else return 0;
    *i0 = gc->gedge[from] - gc->m->ring[gc->gring[from]].first;
    *cnt = gc->pcnt[from];
    return 1;
}

/* 1 if an edge of the coast piece between neighbours ga, gb comes closer than cl to
   the point p (q NULL), or touches the segment [p, *q] or comes closer than cl to it */
static int coast_near(const gen_coast *gc, int ga, int gb, sk_vec2 p, const sk_vec2 *q,
                      double cl2)
{
    const sk_ring *rg;
    const sk_vec2 *v;
    int i, j, cnt;
    if (!coast_piece(gc, ga, gb, &i, &cnt)) return 0;
    rg = &gc->m->ring[gc->gring[ga]];
    v = gc->m->v + rg->first;
    for (j = 0; j < cnt; j++) {
        int i1 = i + 1 == rg->n ? 0 : i + 1;
        sk_vec2 u = v[i], w = v[i1];
        if (!q) {
            if (sk_seg_point_dist2(u, w, p) < cl2) return 1;
        } else {
            if (sk_seg_intersect(p, *q, u, w)) return 1;
            if (cl2 > 0.0 &&
                (sk_seg_point_dist2(p, *q, u) < cl2 || sk_seg_point_dist2(p, *q, w) < cl2 ||
                 sk_seg_point_dist2(u, w, p) < cl2 || sk_seg_point_dist2(u, w, *q) < cl2))
                return 1;
        }
        i = i1;
    }
    return 0;
}

/* ---- strait nodes ---------------------------------------------------------------
   Where a strait is narrower than the generator spacing, the Delaunay triangles span
   it and their circumcentres lie off its medial axis, on or near land: every vertex
   there is dropped and the roadmap has no way through, although the strait keeps
   the clearance (tests/test_voronoi.c: a 45 m strait with generators 95-100 m apart
   keeps no vertex at 20 m; Stockholm rand19 at 20 m: about 750 m of a strait
   without a node). The same gap appears where a Voronoi edge between two kept
   vertices is rejected because it cuts a corner (Froya rand13 at 20 m).
   Gates: a Delaunay edge whose generators lie on the coast but are not neighbours on
   their ring spans water between two coasts, and every route through that water
   crosses it. Its point farthest from the map edges (golden section on the distance,
   which is 1-Lipschitz and 0 at both ends) is where a route crosses with the most
   room; when it keeps the clearance and is in water it becomes a node ("strait
   node"). Gates tried: those whose dual Voronoi edge is not a roadmap edge, at least
   twice the clearance long, midpoint not certainly on land, and, when just one of
   the dual edge's vertices is kept, whose dropped triangle has another gate (one
   with two coast pieces is a bay's end). Links (each when its segment keeps the
   clearance, sk_edge_index_segment_clear): a strait node to the kept vertices of its
   dual edge, and around every dropped vertex (triangle) its strait nodes to each
   other and to its kept neighbours. So a strait whose true medial axis keeps the
   clearance gets a chain of nodes along it, one a gate, at about the generator
   spacing. The search stops at a bracket of STRAIT_TOL_M or at a distance of
   STRAIT_CAP x the clearance (room enough), and gives up as soon as the Lipschitz
   bound between its known points stays below the clearance. */
#define STRAIT_ITERS 12
#define STRAIT_CAP 2.0
#define STRAIT_TOL_M 2.0
#define GOLD 0.3819660112501051    /* 1 - 1 / golden ratio */

typedef struct strait_ctx {
    sk_edge_index *ix;
    const sk_map *m;
    const sk_delaunay *dt;
    const sk_vec2 *cc;
    const int *nodeof;
    const unsigned char *keep;    /* see mark_dual */
    const gen_coast *gco;
    double cl, eps;
} strait_ctx;

/* distance from p to the map edges, searched out to r (r is >= the true distance
   when r = |p - g| for a generator g) */
static double strait_f(const strait_ctx *s, sk_vec2 p, double r)
{
    return sk_edge_index_point_dist(s->ix, p, r + s->eps);
}

/* search radius at parameter q of a gate of length h: the distance to its nearer end
   (which lies on the coast), at most cap */
static double gate_r(double h, double q, double cap)
{
    double r = h * (q < 0.5 ? q : 1.0 - q);
    return r < cap ? r : cap;
}

/* The strait node of the Delaunay edge opposite vertex j of triangle t (its "gate"),
   in *out; 1 if there is one. */
static int strait_point(const strait_ctx *s, int t, int j, sk_vec2 *out)
{
    static const int NEXT[3] = {1, 2, 0};
    const sk_delaunay *dt = s->dt;
    int ia = dt->tri[3 * t + NEXT[j]], ib = dt->tri[3 * t + NEXT[NEXT[j]]], i, c0, c1;
    sk_vec2 ga = dt->pts[ia], gb = dt->pts[ib], d;
    double h, lo = 0.0, hi = 1.0, x1, x2, f1, f2, flo = 0.0, fhi = 0.0, cap;
    d = sk_v2_sub(gb, ga);
    h = sqrt(d.x * d.x + d.y * d.y);
    /* every point of the gate is within h / 2 of one of its ends, which lie on the
       coast */
    if (!(0.5 * h >= s->cl)) return 0;
    if (coast_piece(s->gco, ia, ib, &c0, &c1)) return 0;
    if (sk_edge_index_quick_side(s->ix, sk_v2(ga.x + 0.5 * d.x, ga.y + 0.5 * d.y)) == 0)
        return 0;
    /* distances are searched out to STRAIT_CAP x the clearance at most: a point that
       far from land is a good enough node (ties then keep the bracket's left part) */
    cap = STRAIT_CAP * s->cl;
#define GATE_AT(q) sk_v2(ga.x + (q) * d.x, ga.y + (q) * d.y)
#define GATE_R(q) gate_r(h, q, cap)
    x1 = lo + GOLD * (hi - lo);
    x2 = hi - GOLD * (hi - lo);
    f1 = strait_f(s, GATE_AT(x1), GATE_R(x1));
    f2 = strait_f(s, GATE_AT(x2), GATE_R(x2));
    for (i = 0; i < STRAIT_ITERS; i++) {
        /* f is 1-Lipschitz along the gate (slope <= h per unit of the parameter),
           and known at lo, x1, x2, hi (f = 0 at the gate's ends): between two known
           points a, b it is at most (f(a) + f(b) + h (b - a)) / 2 */
        double u1 = 0.5 * (flo + f1 + h * (x1 - lo)), u2 = 0.5 * (f1 + f2 + h * (x2 - x1));
        double u3 = 0.5 * (f2 + fhi + h * (hi - x2));
        if (u1 < s->cl && u2 < s->cl && u3 < s->cl) return 0;
        if (f1 >= cap || f2 >= cap || h * (hi - lo) < STRAIT_TOL_M) break;
        if (f1 < f2) {
            lo = x1; flo = f1; x1 = x2; f1 = f2;
            x2 = hi - GOLD * (hi - lo);
            f2 = strait_f(s, GATE_AT(x2), GATE_R(x2));
        } else {
            hi = x2; fhi = f2; x2 = x1; f2 = f1;
            x1 = lo + GOLD * (hi - lo);
            f1 = strait_f(s, GATE_AT(x1), GATE_R(x1));
        }
    }
    if (f1 < f2) { f1 = f2; x1 = x2; }
    *out = GATE_AT(x1);
#undef GATE_AT
#undef GATE_R
    if (!(f1 >= s->cl)) return 0;
    return sk_edge_index_point_in_water(s->ix, *out);
}

/* 1 if the Delaunay edge opposite vertex j of triangle t can be a gate: an inner
   edge, its generators not neighbours on a ring, at least twice the clearance long */
static int is_gate(const strait_ctx *s, int t, int j)
{
    static const int NEXT[3] = {1, 2, 0};
    const sk_delaunay *dt = s->dt;
    int ia = dt->tri[3 * t + NEXT[j]], ib = dt->tri[3 * t + NEXT[NEXT[j]]], c0, c1;
    sk_vec2 d = sk_v2_sub(dt->pts[ib], dt->pts[ia]);
    if (dt->adj[3 * t + j] < 0) return 0;
    if (!(d.x * d.x + d.y * d.y >= 4.0 * s->cl * s->cl)) return 0;
    return !coast_piece(s->gco, ia, ib, &c0, &c1);
}

static int gates_of(const strait_ctx *s, int t)
{
    return is_gate(s, t, 0) + is_gate(s, t, 1) + is_gate(s, t, 2);
}

/* Room for one more item in an arena array arr of *cap items of size sz (n in use):
   arr itself, or when full a copy of twice the size (the old one stays until the
   roadmap's scratch is released); NULL when the arena runs out. */
static void *grow(sk_arena *a, void *arr, int n, int *cap, size_t sz)
{
    void *q;
    if (n < *cap) return arr;
    q = sk_arena_alloc(a, sk_arena_bytes(sz, 2 * (size_t)*cap + 1));
    if (!q) return NULL;
    memcpy(q, arr, (size_t)n * sz);
    *cap = 2 * *cap + 1;
    return q;
}

/* appends the link u-v to eu, ev (*ne in use, capacity *ecap) when its segment keeps
   the clearance */
static skerry_status strait_link(const strait_ctx *s, sk_arena *a, const sk_vec2 *nodes,
                                 int u, int v, int **eu, int **ev, int *ne, int *ecap)
{
    int c2 = *ecap;
    if (u == v || !sk_edge_index_segment_clear(s->ix, nodes[u], nodes[v], s->cl))
        return SKERRY_OK;
    if (!(*eu = grow(a, *eu, *ne, &c2, sizeof **eu)) ||
        !(*ev = grow(a, *ev, *ne, ecap, sizeof **ev)))
        return SKERRY_E_NOMEM;
    (*eu)[*ne] = u;
    (*ev)[*ne] = v;
    (*ne)++;
    return SKERRY_OK;
}

/* Adds the strait nodes (nodes from index *nn, capacity *cap) and their links (eu, ev
   from *ne, capacity *ecap) as node indices, growing the arrays when full; *added =
   strait nodes. */
static skerry_status add_straits(const strait_ctx *s, sk_arena *a, sk_vec2 **nodes, int *nn,
                                 int *cap, int **eu, int **ev, int *ne, int *ecap, int *added)
{
    const sk_delaunay *dt = s->dt;
    const int *nodeof = s->nodeof;
    int ntri = dt->ntri, t, j, *sp;
    skerry_status st;
    *added = 0;
    sp = SK_NEW(a, int, 3 * (size_t)(ntri > 0 ? ntri : 1));
    if (!sp) return SKERRY_E_NOMEM;
    for (t = 0; t < 3 * ntri; t++) sp[t] = -1;
    /* the strait nodes, each on both of its edge's sides, linked to the edge's kept
       vertex (the rest of the Voronoi edge) */
    for (t = 0; t < ntri; t++) {
        for (j = 0; j < 3; j++) {
            int u = dt->adj[3 * t + j], k, q = *nn;
            sk_vec2 p;
            if (u <= t || (s->keep[t] & (2 << j))) continue;   /* a roadmap edge */
            if (nodeof[t] >= 0 && nodeof[t] == nodeof[u]) continue;
            /* a gate next to a kept vertex only leads somewhere through a dropped
               triangle with another gate (one with two coast pieces is a bay's end) */
            if ((nodeof[t] >= 0 && nodeof[u] < 0 && gates_of(s, u) < 2) ||
                (nodeof[u] >= 0 && nodeof[t] < 0 && gates_of(s, t) < 2))
                continue;
            if (!strait_point(s, t, j, &p)) continue;
            if (!(*nodes = grow(a, *nodes, *nn, cap, sizeof **nodes))) return SKERRY_E_NOMEM;
            (*nodes)[q] = p;
            sp[3 * t + j] = q;
            for (k = 0; k < 3; k++)
                if (dt->adj[3 * u + k] == t) sp[3 * u + k] = q;
            (*nn)++;
            (*added)++;
            if (nodeof[t] >= 0 &&
                (st = strait_link(s, a, *nodes, q, nodeof[t], eu, ev, ne, ecap)) != SKERRY_OK)
                return st;
            if (nodeof[u] >= 0 &&
                (st = strait_link(s, a, *nodes, q, nodeof[u], eu, ev, ne, ecap)) != SKERRY_OK)
                return st;
        }
    }
    if (*added == 0) return SKERRY_OK;
    /* links around every dropped vertex: its strait nodes to each other and to its
       kept neighbours */
    for (t = 0; t < ntri; t++) {
        int port[3], np = 0, isp[3], x, y;
        if (nodeof[t] >= 0) continue;
        for (j = 0; j < 3; j++) {
            int u = dt->adj[3 * t + j];
            if (sp[3 * t + j] >= 0) { port[np] = sp[3 * t + j]; isp[np++] = 1; }
            else if (u >= 0 && nodeof[u] >= 0) { port[np] = nodeof[u]; isp[np++] = 0; }
        }
        for (x = 0; x < np; x++)
            for (y = x + 1; y < np; y++) {
                if (!isp[x] && !isp[y]) continue;
                st = strait_link(s, a, *nodes, port[x], port[y], eu, ev, ne, ecap);
                if (st != SKERRY_OK) return st;
            }
    }
    return SKERRY_OK;
}

/* keep[t] (nonzero: t's centre is kept) also marks t's dual edges that became
   roadmap edges or merged: bit 2 << j for the edge opposite vertex j, on both sides */
static void mark_dual(const sk_delaunay *dt, unsigned char *keep, int t, int j)
{
    int u = dt->adj[3 * t + j], k;
    keep[t] |= (unsigned char)(2 << j);
    for (k = 0; k < 3; k++)
        if (dt->adj[3 * u + k] == t) keep[u] |= (unsigned char)(2 << k);
}

skerry_status sk_roadmap_without_straits(const sk_roadmap *rm, sk_roadmap *out, sk_arena *a)
{
    int i, k, n = 0, lo, hi;
    if (!rm || !out || !a) return SKERRY_E_ARG;
    *out = *rm;
    out->strait_nodes = 0;
    out->strait_first = 0;
    if (rm->strait_nodes <= 0) return SKERRY_OK;
    lo = rm->strait_first;
    hi = lo + rm->strait_nodes;
    out->adj_start = SK_NEW(a, int, (size_t)rm->nn + 1);
    out->adj = SK_NEW(a, int, rm->nhalf > 0 ? rm->nhalf : 1);
    out->w = SK_NEW(a, double, rm->nhalf > 0 ? rm->nhalf : 1);
    if (!out->adj_start || !out->adj || !out->w) return SKERRY_E_NOMEM;
    for (i = 0; i < rm->nn; i++) {
        out->adj_start[i] = n;
        if (i >= lo && i < hi) continue;
        for (k = rm->adj_start[i]; k < rm->adj_start[i + 1]; k++) {
            int v = rm->adj[k];
            if (v >= lo && v < hi) continue;
            out->adj[n] = v;
            out->w[n++] = rm->w[k];
        }
    }
    out->adj_start[rm->nn] = n;
    out->nhalf = n;
    return SKERRY_OK;
}

skerry_status sk_roadmap_voronoi(sk_roadmap *rm, sk_edge_index *ix,
                                 const sk_roadmap_params *prm, sk_arena *a)
{
    return sk_roadmap_voronoi_ex(rm, ix, prm, NULL, a);
}

skerry_status sk_roadmap_voronoi_ex(sk_roadmap *rm, sk_edge_index *ix,
                                    const sk_roadmap_params *prm,
                                    const sk_voronoi_opts *o, sk_arena *a)
{
    size_t mark;
    skerry_status st;
    const sk_map *m;
    sk_delaunay dt;
    double dd, cl, tol, eps;
    long ngen_l = 0;
    int ngen, t, ntri, nn, ne, k, side, nstrait = 0;
    sk_gen_stats gs;
    sk_vec2 *gen, *cc, *nodes;
    double *dlb, cl2q;
    int *ufm, *ufc, *eu, *ev, *nodeof, *gedge, *gring, *g0, *gnext, *pcnt;
    gen_coast gco;
    gen_cache gcache;
    unsigned char *keep, *comp, *wet;

    if (!rm || !a) return SKERRY_E_ARG;
    memset(rm, 0, sizeof *rm);
    rm->start_node = rm->goal_node = -1;
    if (o && ((o->placement != SK_GEN_ARC && o->placement != SK_GEN_VERTEX) ||
              !(o->convex_deg >= 0.0) || !(o->reflex_deg >= 0.0)))   /* also NaN */
        return SKERRY_E_ARG;
    st = sk_roadmap_check(ix, prm);
    if (st != SKERRY_OK) return st;
    m = ix->map;
    dd = prm->dd_m;
    cl = prm->clearance_m;
    tol = 1e-9 * ((m->bmax.x - m->bmin.x) + (m->bmax.y - m->bmin.y) + dd);
    eps = tol;

    /* count the generators first: the capacity check comes before any work */
    mark = sk_arena_mark(a);
    gcache.filled = 0;
    gcache.elen = SK_NEW(a, double, m->nv > 0 ? m->nv : 1);
    gcache.ring_i0 = SK_NEW(a, int, m->nring > 0 ? m->nring : 1);
    gcache.ring_nc = SK_NEW(a, int, m->nring > 0 ? m->nring : 1);
    if (!gcache.elen || !gcache.ring_i0 || !gcache.ring_nc) { st = SKERRY_E_NOMEM; goto fail; }
    ngen_l = place_generators(m, dd, o, NULL, NULL, &gcache, (long)prm->max_generators, NULL);
    if (ngen_l < 0) {               /* the options were checked: over capacity */
        rm->capacity_limit = SKERRY_LIMIT_GENERATORS;
        st = SKERRY_E_CAPACITY;
        goto fail;
    }
    ngen = (int)ngen_l;
    rm->generators = ngen;

    gen = SK_NEW(a, sk_vec2, ngen > 0 ? ngen : 1);
    gedge = SK_NEW(a, int, ngen > 0 ? ngen : 1);
    gring = SK_NEW(a, int, ngen > 0 ? ngen : 1);
    g0 = SK_NEW(a, int, (size_t)m->nring + 1);
    gnext = SK_NEW(a, int, ngen > 0 ? ngen : 1);
    pcnt = SK_NEW(a, int, ngen > 0 ? ngen : 1);
    if (!gen || !gedge || !gring || !g0 || !gnext || !pcnt) { st = SKERRY_E_NOMEM; goto fail; }
    if (place_generators(m, dd, o, gen, gedge, &gcache, ngen_l, &gs) != ngen_l) {
        st = SKERRY_E_INTERNAL;
        goto fail;
    }
    /* ring of each generator: generators come ring by ring, and every ring has >= 3 */
    {
        int r = 0, g;
        g0[0] = 0;
        for (g = 0; g < ngen; g++) {
            while (r < m->nring && gedge[g] >= m->ring[r].first + m->ring[r].n) g0[++r] = g;
            if (r >= m->nring || gedge[g] < m->ring[r].first) { st = SKERRY_E_INTERNAL; goto fail; }
            gring[g] = r;
        }
        while (r < m->nring) g0[++r] = ngen;
        /* coast pieces: generator g to the next one of its ring, over the ring edges
           from g's to the next one's (inclusive), at most PIECE_EDGES of them */
        for (g = 0; g < ngen; g++) {
            int nx = g + 1 < g0[gring[g] + 1] ? g + 1 : g0[gring[g]], n = m->ring[gring[g]].n;
            int c = gedge[nx] - gedge[g];
            if (c < 0) c += n;
            c += 1;
            gnext[g] = nx;
            pcnt[g] = c < PIECE_EDGES ? (c < n ? c : n) : (PIECE_EDGES < n ? PIECE_EDGES : n);
        }
    }
    gco.m = m; gco.gedge = gedge; gco.gring = gring; gco.gnext = gnext; gco.pcnt = pcnt;
    cl2q = cl > 0.0 ? cl * cl * (1.0 - 1e-9) : 0.0;

    memset(&dt, 0, sizeof dt);
    if (ngen >= 3) {
        st = sk_delaunay_build(&dt, gen, ngen, a);
        if (st != SKERRY_OK) goto fail;
    }
    ntri = dt.ntri;
    rm->candidates = ntri;

    cc = SK_NEW(a, sk_vec2, ntri > 0 ? ntri : 1);
    dlb = SK_NEW(a, double, ntri > 0 ? ntri : 1);
    keep = SK_NEW(a, unsigned char, ntri > 0 ? ntri : 1);
    wet = SK_NEWZ(a, unsigned char, ntri > 0 ? ntri : 1);
    ufm = SK_NEW(a, int, ntri > 0 ? ntri : 1);
    ufc = SK_NEW(a, int, ntri > 0 ? ntri : 1);
    if (!cc || !dlb || !keep || !wet || !ufm || !ufc) { st = SKERRY_E_NOMEM; goto fail; }

    /* circumcentres (as sk_delaunay_circumcentre computes them) and their squared
       radii, in a loop of their own: no branch waits for the divisions */
    for (t = 0; t < ntri; t++) {
        sk_vec2 g0 = dt.pts[dt.tri[3 * t]], g1 = dt.pts[dt.tri[3 * t + 1]],
                g2 = dt.pts[dt.tri[3 * t + 2]];
        double bx = g1.x - g0.x, by = g1.y - g0.y, qx = g2.x - g0.x, qy = g2.y - g0.y;
        double b2 = bx * bx + by * by, q2 = qx * qx + qy * qy, den = 2.0 * (bx * qy - by * qx);
        double cx = g0.x + (qy * b2 - by * q2) / den, cy = g0.y + (bx * q2 - qx * b2) / den;
        double dx = g0.x - cx, dy = g0.y - cy;
        cc[t].x = cx;
        cc[t].y = cy;
        dlb[t] = dx * dx + dy * dy;         /* R^2 for now */
    }
    /* vertices: circumcentres with clearance */
    for (t = 0; t < ntri; t++) {
        sk_vec2 c = cc[t];
        double R = sqrt(dlb[t]), lb = 0.0;
        if (sk_budget_poll(a->budget, "the Voronoi roadmap")) { st = SKERRY_E_BUDGET; goto fail; }
        ufm[t] = ufc[t] = t;
        keep[t] = 0;
        dlb[t] = 0.0;
        if (!isfinite(c.x) || !isfinite(c.y)) continue;
        if (c.x < m->bmin.x || c.x > m->bmax.x || c.y < m->bmin.y || c.y > m->bmax.y) continue;
        if (R < cl - eps) continue;                    /* upper bound below clearance */
        side = sk_edge_index_quick_side(ix, c);
        if (side == 0) continue;      /* on land: it would only join a land component */
        wet[t] = side == 1;
        lb = gen_lb(&gs, R, eps);
        if (lb > cl && (cl > 0.0 || lb > 0.0)) {
            keep[t] = 1;
            dlb[t] = lb;
        } else {
            /* the exact distance is at most R (g0 lies on a map edge), so searching
               out to R finds it; land vertices that pass go with their land
               component below */
            double d;
            const int *gv = dt.tri + 3 * t;
            if (cl2q > 0.0 && (coast_near(&gco, gv[0], gv[1], c, NULL, cl2q) ||
                               coast_near(&gco, gv[1], gv[2], c, NULL, cl2q) ||
                               coast_near(&gco, gv[2], gv[0], c, NULL, cl2q)))
                continue;                              /* refused, as the query would */
            d = sk_edge_index_point_dist(ix, c, R + eps);
            if (d >= cl && (cl > 0.0 || d > 0.0)) { keep[t] = 1; dlb[t] = d; }
        }
    }

    /* dual edges: merge coincident centres, keep clear segments */
    eu = SK_NEW(a, int, (3 * (size_t)ntri) / 2 + 1);
    ev = SK_NEW(a, int, (3 * (size_t)ntri) / 2 + 1);
    if (!eu || !ev) { st = SKERRY_E_NOMEM; goto fail; }
    /* candidates first, without branches (the keep flags are unpredictable): every
       dual edge between two kept centres once, as (t, j) with u = adj[3t + j] > t */
    {
        int nc = 0, cap = (3 * ntri) / 2 + 1;
        for (t = 0; t < ntri; t++) {
            int j;
            for (j = 0; j < 3; j++) {
                int u = dt.adj[3 * t + j], uu = u > t ? u : t;
                if (nc >= cap) { st = SKERRY_E_INTERNAL; goto fail; }
                eu[nc] = t;
                ev[nc] = j;
                nc += (u > t) & (keep[t] != 0) & (keep[uu] != 0);
            }
        }
        ne = 0;
        for (k = 0; k < nc; k++) {       /* writes slot ne <= k after reading slot k */
            int j = ev[k], u;
            double dx, dy, L2;
            if (sk_budget_poll(a->budget, "the Voronoi roadmap")) { st = SKERRY_E_BUDGET; goto fail; }
            t = eu[k];
            u = dt.adj[3 * t + j];
            dx = cc[u].x - cc[t].x;
            dy = cc[u].y - cc[t].y;
            L2 = dx * dx + dy * dy;
            /* merge only centres that are provably on the same side: both farther
               from every map edge than they are apart */
            if (L2 <= tol * tol && dlb[t] > tol && dlb[u] > tol) {
                sk_uf_union(ufm, t, u);
                sk_uf_union(ufc, t, u);
                mark_dual(&dt, keep, t, j);
            } else if (edge_far(&dt, t, j, cc, dlb, &gs, L2, cl + eps, eps) ||
                       (!coast_near(&gco, dt.tri[3 * t + (j + 1) % 3],
                                    dt.tri[3 * t + (j + 2) % 3], cc[t], &cc[u], cl2q) &&
                        sk_edge_index_segment_clear(ix, cc[t], cc[u], cl))) {
                eu[ne] = t; ev[ne] = u; ne++;
                sk_uf_union(ufc, t, u);
                mark_dual(&dt, keep, t, j);
            }
        }
    }

    /* every element straight to its root, in one pass: a union makes the smaller
       index the root and path halving keeps parents smaller than children, so the
       parent of t already points at its root when t is reached */
    for (t = 0; t < ntri; t++) {
        ufc[t] = ufc[ufc[t]];
        ufm[t] = ufm[ufm[t]];
    }

    /* water components and node numbering in one pass: one node per merged group,
       numbered in the order of the group roots (the smallest index, so a root comes
       before the rest of its group) */
    comp = SK_NEWZ(a, unsigned char, ntri > 0 ? ntri : 1);
    nodeof = SK_NEW(a, int, ntri > 0 ? ntri : 1);
    nodes = SK_NEW(a, sk_vec2, ntri > 0 ? ntri : 1);
    if (!comp || !nodeof || !nodes) { st = SKERRY_E_NOMEM; goto fail; }
    nn = 0;
    for (t = 0; t < ntri; t++) {
        int rc;
        nodeof[t] = -1;
        if (!keep[t]) continue;
        rc = ufc[t];
        if (comp[rc] == 0)
            comp[rc] = wet[t] || sk_edge_index_point_in_water(ix, cc[rc]) ? 1 : 2;
        if (comp[rc] != 1) continue;
        if (ufm[t] == t) { nodes[nn] = cc[t]; nodeof[t] = nn++; }
        else nodeof[t] = nodeof[ufm[t]];
    }
    {
        int kept = 0;
        for (k = 0; k < ne; k++) {
            int u = nodeof[eu[k]], v = nodeof[ev[k]];
            if (u < 0 || v < 0 || u == v) continue;
            eu[kept] = u; ev[kept] = v; kept++;
        }
        ne = kept;
    }
    if (o && o->straits && cl > 0.0 && ntri > 0) {
        strait_ctx sc;
        int ncap = ntri, ecap = (3 * ntri) / 2 + 1;
        sc.ix = ix; sc.m = m; sc.dt = &dt; sc.cc = cc; sc.nodeof = nodeof; sc.gco = &gco;
        sc.keep = keep;
        sc.cl = cl; sc.eps = eps;
        st = add_straits(&sc, a, &nodes, &nn, &ncap, &eu, &ev, &ne, &ecap, &nstrait);
        if (st != SKERRY_OK) goto fail;
    }
    if (nn > prm->max_nodes - 2) { rm->capacity_limit = SKERRY_LIMIT_NODES; st = SKERRY_E_CAPACITY; goto fail; }
    st = sk_roadmap_assemble(rm, ix, prm, a, mark, nodes, nn, eu, ev, ne);
    if (st != SKERRY_OK) goto fail;
    rm->generators = ngen;
    rm->candidates = ntri;
    rm->strait_nodes = nstrait;
    rm->strait_first = nstrait > 0 ? nn - nstrait : 0;
    return SKERRY_OK;
fail:
    sk_arena_reset(a, mark);
    {
        skerry_limit cap = rm->capacity_limit;
        int g = rm->generators, cand = rm->candidates;
        memset(rm, 0, sizeof *rm);
        rm->capacity_limit = cap;
        rm->generators = g;
        rm->candidates = cand;
        rm->start_node = rm->goal_node = -1;
    }
    return st;
}
