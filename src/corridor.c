/* SPDX-License-Identifier: BSD-3-Clause */
/* Per-point halfspace corridors (construction and guarantees in corridor.h). */
#include <math.h>
#include <string.h>
#include "corridor.h"
#include "budget.h"

/* Edges count as "fully beyond" a separating line when their nearest vertex is at
   most this far on the near side of the line through q (round-off of a.q). */
#define SK_CORRIDOR_EPS_M 1e-9
/* A trust-box side is active when a vertex of the clipped polygon is this close. */
#define SK_CORRIDOR_ACTIVE_M 1e-7
/* Sutherland-Hodgman polygon capacity: 4 box corners + 1 per land halfspace. */
#define SK_CORRIDOR_MAX_HS 64

typedef struct cor_poly { int n; sk_vec2 v[SK_CORRIDOR_MAX_HS + 8]; } cor_poly;

/* Clip polygon in by a.x <= b into out. */
static void clip_poly(const cor_poly *in, sk_vec2 a, double b, cor_poly *out)
{
    int i;
    out->n = 0;
    for (i = 0; i < in->n; i++) {
        sk_vec2 P = in->v[i], Q = in->v[(i + 1) % in->n];
        double sp = sk_v2_dot(a, P) - b, sq = sk_v2_dot(a, Q) - b;
        if (sp <= 0.0) out->v[out->n++] = P;
        if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0)) {
            double t = sp / (sp - sq);
            out->v[out->n++] = sk_v2_add(P, sk_v2_scale(sk_v2_sub(Q, P), t));
        }
    }
}

/* Squared distance from point q to the axis-aligned box [lo, hi]. */
static double point_box_dist2(sk_vec2 q, sk_vec2 lo, sk_vec2 hi)
{
    double dx = q.x < lo.x ? lo.x - q.x : (q.x > hi.x ? q.x - hi.x : 0.0);
    double dy = q.y < lo.y ? lo.y - q.y : (q.y > hi.y ? q.y - hi.y : 0.0);
    return dx * dx + dy * dy;
}

/* 1 if segment [e0,e1] meets the box (Liang-Barsky). */
static int seg_meets_box(sk_vec2 e0, sk_vec2 e1, sk_vec2 lo, sk_vec2 hi)
{
    double t0 = 0.0, t1 = 1.0;
    double d[2], o[2], l[2], h[2];
    int k;
    d[0] = e1.x - e0.x; d[1] = e1.y - e0.y;
    o[0] = e0.x; o[1] = e0.y; l[0] = lo.x; l[1] = lo.y; h[0] = hi.x; h[1] = hi.y;
    for (k = 0; k < 2; k++) {
        if (d[k] == 0.0) {
            if (o[k] < l[k] || o[k] > h[k]) return 0;
        } else {
            double ta = (l[k] - o[k]) / d[k], tb = (h[k] - o[k]) / d[k];
            if (ta > tb) { double t = ta; ta = tb; tb = t; }
            if (ta > t0) t0 = ta;
            if (tb < t1) t1 = tb;
            if (t0 > t1) return 0;
        }
    }
    return 1;
}

/* Squared distance between segment [e0,e1] and the box [lo, hi]. */
static double seg_box_dist2(sk_vec2 e0, sk_vec2 e1, sk_vec2 lo, sk_vec2 hi)
{
    double d, m;
    if (seg_meets_box(e0, e1, lo, hi)) return 0.0;
    /* disjoint convex sets: the minimum is at a vertex of one of them */
    m = point_box_dist2(e0, lo, hi);
    d = point_box_dist2(e1, lo, hi); if (d < m) m = d;
    d = sk_seg_point_dist2(e0, e1, lo); if (d < m) m = d;
    d = sk_seg_point_dist2(e0, e1, hi); if (d < m) m = d;
    d = sk_seg_point_dist2(e0, e1, sk_v2(lo.x, hi.y)); if (d < m) m = d;
    d = sk_seg_point_dist2(e0, e1, sk_v2(hi.x, lo.y)); if (d < m) m = d;
    return m;
}

/* Nearest point of segment [e0,e1] to p. */
static sk_vec2 seg_nearest(sk_vec2 e0, sk_vec2 e1, sk_vec2 p)
{
    sk_vec2 d = sk_v2_sub(e1, e0);
    double L2 = sk_v2_dot(d, d), t;
    if (L2 <= 0.0) return e0;
    t = sk_v2_dot(sk_v2_sub(p, e0), d) / L2;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    return sk_v2_add(e0, sk_v2_scale(d, t));
}

static int clamp_cell(double v, double origin, double cell, int n)
{
    double f = floor((v - origin) / cell);
    if (!(f >= 0.0)) return 0;            /* also catches NaN */
    if (f > (double)(n - 1)) return n - 1;
    return (int)f;
}

/* The region of one point: up to 4 sides (a trust box or a triangle inscribed in it)
   and, after region_clip, the polygon region n land halfspaces, which of the land
   halfspaces and sides are facets of it (a vertex on the line), and the row count. */
typedef struct region {
    int nside;
    sk_vec2 sa[4]; double sb[4];   /* side i: sa[i] . x <= sb[i] */
    cor_poly P;
    unsigned char side_on[4], land_on[SK_CORRIDOR_MAX_HS];
    int rows;
} region;

/* the trust box |x - p|_inf <= T */
static void region_box(region *r, sk_vec2 p, double T)
{
    static const double sx[4] = { 1.0, -1.0, 0.0, 0.0 };
    static const double sy[4] = { 0.0, 0.0, 1.0, -1.0 };
    int s;
    r->nside = 4;
    for (s = 0; s < 4; s++) {
        r->sa[s] = sk_v2(sx[s], sy[s]);
        r->sb[s] = sk_v2_dot(r->sa[s], p) + T;
    }
    r->P.n = 4;
    r->P.v[0] = sk_v2(p.x - T, p.y - T); r->P.v[1] = sk_v2(p.x + T, p.y - T);
    r->P.v[2] = sk_v2(p.x + T, p.y + T); r->P.v[3] = sk_v2(p.x - T, p.y + T);
}

/* The equilateral triangle with vertices p - T n_i, n_i = n0 rotated by 0, 120, 240
   degrees (n0 a unit vector): its sides n_i . x <= n_i . p + T/2, its vertices T
   from p, so it lies in the trust box, and it holds the disc of radius T/2 about p. */
static void region_triangle(region *r, sk_vec2 p, double T, sk_vec2 n0)
{
    const double c120 = -0.5, s120 = 0.86602540378443864676;
    int s;
    r->nside = 3;
    r->sa[0] = n0;
    r->sa[1] = sk_v2(c120 * n0.x - s120 * n0.y, s120 * n0.x + c120 * n0.y);
    r->sa[2] = sk_v2(c120 * n0.x + s120 * n0.y, -s120 * n0.x + c120 * n0.y);
    r->P.n = 3;
    for (s = 0; s < 3; s++) {
        r->sb[s] = sk_v2_dot(r->sa[s], p) + 0.5 * T;
        r->P.v[s] = sk_v2_sub(p, sk_v2_scale(r->sa[s], T));
    }
}

static int on_line(const cor_poly *P, sk_vec2 a, double b)
{
    int i;
    for (i = 0; i < P->n; i++)
        if (sk_v2_dot(a, P->v[i]) >= b - SK_CORRIDOR_ACTIVE_M) return 1;
    return 0;
}

/* Clips the region by the land halfspaces h0 .. c->nhs-1 and marks the facets. A
   polygon that round-off left empty keeps every line (as if all were facets). */
static void region_clip(region *r, const sk_corridor *c, int h0, cor_poly *t0, cor_poly *t1)
{
    int i, nl = c->nhs - h0;
    cor_poly *cur = t0, *nxt = t1, *t;
    *cur = r->P;
    for (i = h0; i < c->nhs; i++) {
        clip_poly(cur, sk_v2(c->a[2 * i], c->a[2 * i + 1]), c->b[i], nxt);
        t = cur; cur = nxt; nxt = t;
    }
    r->P = *cur;
    r->rows = 0;
    for (i = 0; i < nl; i++) {
        r->land_on[i] = (unsigned char)(r->P.n == 0 ||
                                        on_line(&r->P, sk_v2(c->a[2 * (h0 + i)], c->a[2 * (h0 + i) + 1]),
                                                c->b[h0 + i]));
        r->rows += r->land_on[i];
    }
    for (i = 0; i < r->nside; i++) {
        r->side_on[i] = (unsigned char)(r->P.n == 0 || on_line(&r->P, r->sa[i], r->sb[i]));
        r->rows += r->side_on[i];
    }
}

/* Keeps the land halfspaces that are facets (in their order) and appends the facet
   sides. A bounded convex polygon is the intersection of its facet halfplanes, so the
   corridor stays the same polygon. */
static void region_emit(const region *r, sk_corridor *c, int h0, int sides_implied)
{
    int i, keep = h0, nl = c->nhs - h0;
    for (i = 0; i < nl; i++) {
        if (!r->land_on[i]) continue;
        c->a[2 * keep] = c->a[2 * (h0 + i)];
        c->a[2 * keep + 1] = c->a[2 * (h0 + i) + 1];
        c->b[keep] = c->b[h0 + i];
        c->implied[keep] = 0;
        keep++;
    }
    c->nhs = keep;
    for (i = 0; i < r->nside; i++) {
        if (!r->side_on[i]) continue;
        c->a[2 * c->nhs] = r->sa[i].x;
        c->a[2 * c->nhs + 1] = r->sa[i].y;
        c->b[c->nhs] = r->sb[i];
        c->implied[c->nhs] = (unsigned char)sides_implied;
        c->nhs++;
    }
}

double sk_corridor_violation(const sk_corridor *c, int k, sk_vec2 p)
{
    double worst = -1e300;
    int h;
    for (h = c->hs_start[k]; h < c->hs_start[k + 1]; h++) {
        double v = c->a[2 * h] * p.x + c->a[2 * h + 1] * p.y - c->b[h];
        if (v > worst) worst = v;
    }
    return worst;
}

skerry_status sk_corridor_build(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                int npts, double clearance_m, double trust_m,
                                int max_hs_per_pt, sk_arena *a)
{
    return sk_corridor_build_ex(c, ix, pts, npts, clearance_m, trust_m, max_hs_per_pt, 0, a);
}

skerry_status sk_corridor_build_ex(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                   int npts, double clearance_m, double trust_m,
                                   int max_hs_per_pt, int node_stride, sk_arena *a)
{
    return sk_corridor_build_reach(c, ix, pts, npts, clearance_m, trust_m, max_hs_per_pt,
                                   node_stride, 0.0, a);
}

/* What one build shares between its points: the map, the candidate list and the
   marks that keep an edge from being listed twice (stamped per pass). */
typedef struct cor_work {
    const sk_map *m;
    const sk_edge_index *ix;
    int *mark, *cand, stamp;
    double clearance_m;
    int max_hs;
} cor_work;

/* One point's halfspaces, appended to c from c->nhs: the land halfspaces of the edges
   near the box |x - ctr|_inf <= T, nearest to p first (steps 1-3 of corridor.h), then
   the region (step 4). shape 0: the box (ctr = p); 1: the box or a triangle about p,
   whichever needs fewer rows (ctr = p); 2: the box about ctr, its sides implied (see
   sk_corridor_build_reach), never shrunk. Returns the rows (halfspaces that are not
   implied), or -1 when shape 2 does not apply: the box would have to shrink, a
   halfspace had to be relaxed to contain p, or the polygon came out empty. *fl gets
   the point's SK_CORRIDOR_SHIFTED / SK_CORRIDOR_SHRUNK bits, *Tout the half side. */
static int point_build(sk_corridor *c, cor_work *w, sk_vec2 p, sk_vec2 ctr, double T,
                       int shape, unsigned char *fl, double *Tout)
{
    const sk_map *m = w->m;
    const sk_edge_index *ix = w->ix;
    const double clearance_m = w->clearance_m;
    const int stamp = w->stamp++;
    int *mark = w->mark, *cand = w->cand;
    double reach = T + clearance_m;
    int ncand = 0, nland = 0, i, cx0, cx1, cy0, cy1, cx, cy, h0 = c->nhs;
    sk_vec2 lo = sk_v2(ctr.x - T, ctr.y - T), hi = sk_v2(ctr.x + T, ctr.y + T), slo, shi;
    cor_poly P0, P1;

    *fl = 0;
    /* 1. candidates from the bucket grid cells overlapping the reach box */
    if (ix->ne > 0 && ix->gx > 0 && ix->gy > 0 && ix->cell > 0.0) {
        slo = sk_v2(ctr.x - reach, ctr.y - reach);
        shi = sk_v2(ctr.x + reach, ctr.y + reach);
        cx0 = clamp_cell(slo.x, ix->origin.x, ix->cell, ix->gx);
        cx1 = clamp_cell(shi.x, ix->origin.x, ix->cell, ix->gx);
        cy0 = clamp_cell(slo.y, ix->origin.y, ix->cell, ix->gy);
        cy1 = clamp_cell(shi.y, ix->origin.y, ix->cell, ix->gy);
        for (cy = cy0; cy <= cy1; cy++) {
            for (cx = cx0; cx <= cx1; cx++) {
                int cell = cy * ix->gx + cx, s;
                for (s = ix->cell_start[cell]; s < ix->cell_start[cell + 1]; s++) {
                    int e = ix->cell_edges[s];
                    sk_vec2 e0, e1;
                    double d2;
                    if (mark[e] == stamp) continue;
                    mark[e] = stamp;
                    e0 = m->v[ix->edge_a[e]];
                    e1 = m->v[ix->edge_b[e]];
                    d2 = seg_box_dist2(e0, e1, lo, hi);
                    if (d2 < clearance_m * clearance_m || d2 == 0.0) cand[ncand++] = e;
                }
            }
        }
    }
    /* 2. greedy separating lines, nearest candidate first */
    while (ncand > 0 && nland < w->max_hs) {
        int best = 0, keep = 0;
        double bd2 = 1e300, d, aq, b;
        sk_vec2 q = p, av;
        for (i = 0; i < ncand; i++) {
            sk_vec2 e0 = m->v[ix->edge_a[cand[i]]], e1 = m->v[ix->edge_b[cand[i]]];
            sk_vec2 qi = seg_nearest(e0, e1, p);
            double d2 = sk_v2_dot(sk_v2_sub(qi, p), sk_v2_sub(qi, p));
            if (d2 < bd2) { bd2 = d2; best = i; q = qi; }
        }
        d = sqrt(bd2);
        if (d > 0.0) {
            av = sk_v2_scale(sk_v2_sub(q, p), 1.0 / d);
        } else {
            /* p on the edge: take the edge normal (either side; p is flagged) */
            sk_vec2 e0 = m->v[ix->edge_a[cand[best]]], e1 = m->v[ix->edge_b[cand[best]]];
            sk_vec2 t = sk_v2_sub(e1, e0);
            double L = sk_v2_norm(t);
            av = L > 0.0 ? sk_v2(-t.y / L, t.x / L) : sk_v2(1.0, 0.0);
        }
        aq = sk_v2_dot(av, q);
        b = aq - clearance_m;
        if (b < sk_v2_dot(av, p)) { b = sk_v2_dot(av, p); *fl |= SK_CORRIDOR_SHIFTED; }
        c->a[2 * c->nhs] = av.x;
        c->a[2 * c->nhs + 1] = av.y;
        c->b[c->nhs] = b;
        c->nhs++;
        nland++;
        /* drop candidates lying entirely beyond the line through q */
        for (i = 0; i < ncand; i++) {
            sk_vec2 e0 = m->v[ix->edge_a[cand[i]]], e1 = m->v[ix->edge_b[cand[i]]];
            double s0 = sk_v2_dot(av, e0), s1 = sk_v2_dot(av, e1);
            double smin = s0 < s1 ? s0 : s1;
            if (i == best || smin >= aq - SK_CORRIDOR_EPS_M) continue;
            cand[keep++] = cand[i];
        }
        ncand = keep;
    }
    if (shape == 2 && (ncand > 0 || (*fl & SK_CORRIDOR_SHIFTED))) return -1;
    /* 3. leftovers: shrink the trust box out of their reach */
    if (ncand > 0) {
        double dmin = 1e300, Tn;
        for (i = 0; i < ncand; i++) {
            sk_vec2 e0 = m->v[ix->edge_a[cand[i]]], e1 = m->v[ix->edge_b[cand[i]]];
            double d2 = sk_seg_point_dist2(e0, e1, p);
            if (d2 < dmin) dmin = d2;
        }
        Tn = (sqrt(dmin) - clearance_m) / sqrt(2.0);
        /* a little inside, against round-off of the box corners */
        Tn -= SK_CORRIDOR_EPS_M * 10.0;
        if (Tn < 0.0) { Tn = 0.0; *fl |= SK_CORRIDOR_SHIFTED; }
        if (Tn < T) T = Tn;
        *fl |= SK_CORRIDOR_SHRUNK;
    }
    *Tout = T;
    /* 4. the region clipped by the land halfspaces; only facets are kept */
    {
        region best, alt;
        int o, no = nland < 2 ? nland : 2;
        region_box(&best, ctr, T);
        region_clip(&best, c, h0, &P0, &P1);
        if (shape == 2) {
            int s;
            if (best.P.n == 0) return -1;
            region_emit(&best, c, h0, 1);
            for (s = 0; s < best.nside; s++) best.rows -= best.side_on[s];
            return best.rows;
        }
        if (shape == 1) {
            for (o = 0; o < (no > 0 ? no : 1); o++) {
                sk_vec2 n0 = no > 0 ? sk_v2(c->a[2 * (h0 + o)], c->a[2 * (h0 + o) + 1])
                                    : sk_v2(1.0, 0.0);
                region_triangle(&alt, p, T, n0);
                region_clip(&alt, c, h0, &P0, &P1);
                if (alt.rows < best.rows) best = alt;
            }
        }
        region_emit(&best, c, h0, 0);
        return best.rows;
    }
}

skerry_status sk_corridor_build_reach(sk_corridor *c, sk_edge_index *ix, const sk_vec2 *pts,
                                      int npts, double clearance_m, double trust_m,
                                      int max_hs_per_pt, int node_stride, double reach_m,
                                      sk_arena *a)
{
    cor_work w;
    int k, cap_per;
    long cap;
    if (!c || !ix || !pts || !a || !ix->map) return SKERRY_E_ARG;
    memset(c, 0, sizeof *c);
    if (npts < 1 || !(clearance_m >= 0.0) || !isfinite(clearance_m) || !(trust_m > 0.0) ||
        !isfinite(trust_m) || max_hs_per_pt < 1 || max_hs_per_pt > SK_CORRIDOR_MAX_HS
        || node_stride < 0 || !(reach_m >= 0.0) || !isfinite(reach_m))
        return SKERRY_E_ARG;
    for (k = 0; k < npts; k++)
        if (!isfinite(pts[k].x) || !isfinite(pts[k].y)) return SKERRY_E_ARG;
    cap_per = max_hs_per_pt + 4;
    cap = ((long)npts + 1) * cap_per;   /* + one point: two tries at the last point */
    /* (sk_corridor_bytes below mirrors these allocations: change both together) */
    c->npts = npts;
    c->hs_start = SK_NEW(a, int, npts + 1);
    c->a = SK_NEW(a, double, 2 * cap);
    c->b = SK_NEW(a, double, cap);
    c->implied = SK_NEWZ(a, unsigned char, cap);
    c->flag = SK_NEWZ(a, unsigned char, npts);
    c->trust = SK_NEW(a, double, npts);
    w.m = ix->map;
    w.ix = ix;
    w.mark = SK_NEW(a, int, ix->ne > 0 ? ix->ne : 1);
    w.cand = SK_NEW(a, int, ix->ne > 0 ? ix->ne : 1);
    w.stamp = 0;
    w.clearance_m = clearance_m;
    w.max_hs = max_hs_per_pt;
    if (!c->hs_start || !c->a || !c->b || !c->implied || !c->flag || !c->trust || !w.mark
        || !w.cand)
        return SKERRY_E_NOMEM;
    for (k = 0; k < ix->ne; k++) w.mark[k] = -1;

    c->nhs = 0;
    for (k = 0; k < npts; k++) {
        sk_vec2 p = pts[k];
        int h0 = c->nhs, done = 0, node = node_stride > 0 && k % node_stride == 0;
        unsigned char fl = 0;
        double T = trust_m;

        if (sk_budget_poll(a->budget, "the corridors")) return SKERRY_E_BUDGET;
        c->hs_start[k] = h0;
        if (!sk_edge_index_point_in_water(ix, p)) c->flag[k] |= SK_CORRIDOR_LAND;
        if (!node && node_stride > 0 && reach_m > 0.0) {
            /* the implied box about the node's point, when it holds p; kept if it
               needs no more rows than the usual region (built after it, then moved) */
            int kn = k - k % node_stride;
            double Tb = c->trust[kn] + (double)(k % node_stride) * reach_m, TI, TS;
            sk_vec2 ctr = pts[kn];
            if (fabs(p.x - ctr.x) <= Tb && fabs(p.y - ctr.y) <= Tb) {
                unsigned char fI, fS;
                int rI = point_build(c, &w, p, ctr, Tb, 2, &fI, &TI), hI = c->nhs;
                if (rI >= 0) {
                    int rS = point_build(c, &w, p, p, trust_m, 1, &fS, &TS), hS = c->nhs;
                    if (rI <= rS) {
                        c->nhs = hI; fl = fI; T = TI;
                    } else {
                        memmove(c->a + 2 * h0, c->a + 2 * hI, 2 * sizeof(double) * (size_t)(hS - hI));
                        memmove(c->b + h0, c->b + hI, sizeof(double) * (size_t)(hS - hI));
                        memmove(c->implied + h0, c->implied + hI, (size_t)(hS - hI));
                        c->nhs = h0 + (hS - hI); fl = fS; T = TS;
                    }
                    done = 1;
                } else {
                    c->nhs = h0;
                }
            }
        }
        if (!done) (void)point_build(c, &w, p, p, trust_m, node ? 0 : 1, &fl, &T);
        c->flag[k] |= fl;
        if (fl & SK_CORRIDOR_SHRUNK) c->n_shrunk++;
        c->trust[k] = T;
        if (c->flag[k] & (SK_CORRIDOR_SHIFTED | SK_CORRIDOR_LAND)) c->n_shifted++;
    }
    c->hs_start[npts] = c->nhs;
    return SKERRY_OK;
}

size_t sk_corridor_bytes(size_t npts, int max_hs_per_pt, size_t map_edges)
{
    /* the same capacity as sk_corridor_build_reach (keep the two together) */
    size_t cap = (npts + 1) * (size_t)(max_hs_per_pt + 4), e = map_edges > 0 ? map_edges : 1;
    return sk_arena_block(sizeof(int) * (npts + 1)) + sk_arena_block(sizeof(double) * 2 * cap) +
           sk_arena_block(sizeof(double) * cap) + sk_arena_block(cap) + sk_arena_block(npts) +
           sk_arena_block(sizeof(double) * npts) + 2 * sk_arena_block(sizeof(int) * e);
}
