/* SPDX-License-Identifier: BSD-3-Clause */
/* Halfspace corridors: every point of each corridor polygon keeps the clearance from
   every map edge (exact convex-polygon-to-segment distance by brute force over all
   edges, plus dense sampling), the guess point is inside, the corridor stays in the
   trust box, lean counts, flags for points near land, the shrink fallback, argument
   errors and the arena fault loop. Synthetic archipelagos and the real Stavanger map. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <stdio.h>
#include <cmocka.h>
#include "corridor.h"

#define POOL_BYTES (64u << 20)
static unsigned char *pool;

/* ---- deterministic random numbers ----------------------------------------------- */
static unsigned lcg(unsigned *s) { *s = *s * 1664525u + 1013904223u; return *s >> 8; }
static double urand(unsigned *s) { return (double)lcg(s) / 16777216.0; }

/* ---- synthetic archipelago: square boundary, star-shaped islands in a grid ------- */
#define SYN_W 3000.0
#define SYN_G 6
#define SYN_MAXV 4 + SYN_G * SYN_G * 12
typedef struct syn_map {
    skerry_point pts[SYN_MAXV];
    skerry_ring rings[1 + SYN_G * SYN_G];
    skerry_map_desc desc;
} syn_map;

static void syn_make(syn_map *s, unsigned seed)
{
    int np = 0, nr = 0, gi, gj, k;
    unsigned r = seed;
    double cell = SYN_W / SYN_G;
    s->pts[np].north_m = 0; s->pts[np].east_m = 0; np++;
    s->pts[np].north_m = SYN_W; s->pts[np].east_m = 0; np++;
    s->pts[np].north_m = SYN_W; s->pts[np].east_m = SYN_W; np++;
    s->pts[np].north_m = 0; s->pts[np].east_m = SYN_W; np++;
    memset(s->rings, 0, sizeof s->rings);
    s->rings[nr].kind = SKERRY_RING_BOUNDARY; s->rings[nr].first = 0; s->rings[nr].count = 4;
    s->rings[nr].source_feature = -1; nr++;
    for (gi = 0; gi < SYN_G; gi++)
        for (gj = 0; gj < SYN_G; gj++) {
            int nv = 5 + (int)(lcg(&r) % 8);
            double cx = (gi + 0.5) * cell + (urand(&r) - 0.5) * 0.1 * cell;
            double cy = (gj + 0.5) * cell + (urand(&r) - 0.5) * 0.1 * cell;
            if (urand(&r) < 0.2) continue;   /* open water here */
            s->rings[nr].kind = SKERRY_RING_LAND; s->rings[nr].first = np;
            s->rings[nr].count = nv; s->rings[nr].source_feature = nr; nr++;
            for (k = 0; k < nv; k++) {
                double ang = 2.0 * 3.14159265358979 * (k + 0.3 * urand(&r)) / nv;
                double rad = cell * (0.12 + 0.28 * urand(&r));
                s->pts[np].north_m = cx + rad * cos(ang);
                s->pts[np].east_m = cy + rad * sin(ang);
                np++;
            }
        }
    memset(&s->desc, 0, sizeof s->desc);
    s->desc.pts = s->pts; s->desc.npts = np; s->desc.rings = s->rings; s->desc.nrings = nr;
    s->desc.source = "synthetic";
}

/* ---- brute-force geometry (independent of src/) ------------------------------------ */
static double bf_seg_pt2(sk_vec2 a, sk_vec2 b, sk_vec2 p)
{
    double dx = b.x - a.x, dy = b.y - a.y, L2 = dx * dx + dy * dy, t = 0.0, ex, ey;
    if (L2 > 0.0) t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    ex = a.x + t * dx - p.x; ey = a.y + t * dy - p.y;
    return ex * ex + ey * ey;
}

static double cross3(sk_vec2 o, sk_vec2 a, sk_vec2 b)
{ return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

static int bf_seg_cross(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    double d1 = cross3(a, b, c), d2 = cross3(a, b, d), d3 = cross3(c, d, a), d4 = cross3(c, d, b);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0;
}

typedef struct poly { int n; sk_vec2 v[128]; } poly;

static int poly_contains(const poly *P, sk_vec2 q)
{
    int i, pos = 0, neg = 0;
    for (i = 0; i < P->n; i++) {
        double c = cross3(P->v[i], P->v[(i + 1) % P->n], q);
        if (c > 0) pos++;
        if (c < 0) neg++;
    }
    return !(pos && neg);
}

/* exact distance between convex polygon P and segment [a,b] */
static double bf_poly_seg_dist(const poly *P, sk_vec2 a, sk_vec2 b)
{
    double m = 1e300;
    int i;
    if (P->n == 0) return 1e300;
    if (poly_contains(P, a) || poly_contains(P, b)) return 0.0;
    for (i = 0; i < P->n; i++) {
        sk_vec2 u = P->v[i], w = P->v[(i + 1) % P->n];
        double d;
        if (bf_seg_cross(u, w, a, b)) return 0.0;
        d = bf_seg_pt2(a, b, u); if (d < m) m = d;
        d = bf_seg_pt2(u, w, a); if (d < m) m = d;
        d = bf_seg_pt2(u, w, b); if (d < m) m = d;
    }
    return sqrt(m);
}

static double bf_point_clearance(const sk_map *m, sk_vec2 q)
{
    double best = 1e300;
    int r, i;
    for (r = 0; r < m->nring; r++)
        for (i = 0; i < m->ring[r].n; i++) {
            sk_vec2 a = m->v[m->ring[r].first + i];
            sk_vec2 b = m->v[m->ring[r].first + (i + 1) % m->ring[r].n];
            double d = bf_seg_pt2(a, b, q);
            if (d < best) best = d;
        }
    return sqrt(best);
}

static int bf_in_water(const sk_map *m, sk_vec2 q)
{
    int r, i, inside_b = 0, land = 0;
    for (r = 0; r < m->nring; r++) {
        int c = 0;
        for (i = 0; i < m->ring[r].n; i++) {
            sk_vec2 a = m->v[m->ring[r].first + i];
            sk_vec2 b = m->v[m->ring[r].first + (i + 1) % m->ring[r].n];
            if ((a.y > q.y) != (b.y > q.y) &&
                q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) c = !c;
        }
        if (r == 0) inside_b = c; else if (c) land = !land;
    }
    return inside_b && !land;
}

/* the corridor polygon of point k: a 1e5 m square clipped by every halfspace */
static void corridor_poly(const sk_corridor *c, int k, sk_vec2 p, poly *out)
{
    poly A, B, *cur = &A, *nxt = &B;
    int h, i;
    double R = 1e5;
    cur->n = 4;
    cur->v[0] = sk_v2(p.x - R, p.y - R); cur->v[1] = sk_v2(p.x + R, p.y - R);
    cur->v[2] = sk_v2(p.x + R, p.y + R); cur->v[3] = sk_v2(p.x - R, p.y + R);
    for (h = c->hs_start[k]; h < c->hs_start[k + 1]; h++) {
        double ax = c->a[2 * h], ay = c->a[2 * h + 1], b = c->b[h];
        poly *t;
        nxt->n = 0;
        for (i = 0; i < cur->n; i++) {
            sk_vec2 P = cur->v[i], Q = cur->v[(i + 1) % cur->n];
            double sp = ax * P.x + ay * P.y - b, sq = ax * Q.x + ay * Q.y - b;
            if (sp <= 0) nxt->v[nxt->n++] = P;
            if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) {
                double t0 = sp / (sp - sq);
                nxt->v[nxt->n++] = sk_v2(P.x + t0 * (Q.x - P.x), P.y + t0 * (Q.y - P.y));
            }
        }
        t = cur; cur = nxt; nxt = t;
    }
    *out = *cur;
}

typedef struct check_stats { int points, checked, flagged, shrunk; long hs; double min_margin; } check_stats;

/* All checks of one built corridor set against map m. samples: dense sampling of the
   polygon for the first `sampled` points. */
static void check_corridors(const sk_map *m, const sk_corridor *c, const sk_vec2 *pts,
                            int npts, double clear, double trust, int maxhs, int sampled,
                            check_stats *st)
{
    int k, r, i;
    for (k = 0; k < npts; k++) {
        poly P;
        double vmax = 0.0;
        int nh = c->hs_start[k + 1] - c->hs_start[k];
        st->points++;
        st->hs += nh;
        assert_true(nh >= 1 && nh <= maxhs + 4);
        /* p inside */
        assert_true(sk_corridor_violation(c, k, pts[k]) <= 1e-9);
        for (i = c->hs_start[k]; i < c->hs_start[k + 1]; i++)
            assert_true(fabs(c->a[2 * i] * c->a[2 * i] + c->a[2 * i + 1] * c->a[2 * i + 1] - 1.0) < 1e-12);
        if (c->flag[k] & SK_CORRIDOR_SHRUNK) st->shrunk++;
        if (c->flag[k] & (SK_CORRIDOR_SHIFTED | SK_CORRIDOR_LAND)) { st->flagged++; continue; }
        corridor_poly(c, k, pts[k], &P);
        assert_true(P.n >= 3);
        /* inside the trust box, and in water */
        for (i = 0; i < P.n; i++) {
            double dx = fabs(P.v[i].x - pts[k].x), dy = fabs(P.v[i].y - pts[k].y);
            if (dx > vmax) vmax = dx;
            if (dy > vmax) vmax = dy;
            /* (a vertex may touch an edge when the clearance is 0) */
            if (bf_point_clearance(m, P.v[i]) > 1e-6) assert_true(bf_in_water(m, P.v[i]));
        }
        assert_true(vmax <= trust + 1e-6);
        /* exact: every map edge at least the clearance from the polygon */
        for (r = 0; r < m->nring; r++)
            for (i = 0; i < m->ring[r].n; i++) {
                sk_vec2 a = m->v[m->ring[r].first + i];
                sk_vec2 b = m->v[m->ring[r].first + (i + 1) % m->ring[r].n];
                double d = bf_poly_seg_dist(&P, a, b);
                if (d - clear < st->min_margin) st->min_margin = d - clear;
                assert_true(d >= clear - 1e-6);
            }
        /* dense sampling of the polygon (a 25 x 25 grid over its bounding box) */
        if (k < sampled) {
            double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
            int gi, gj;
            for (i = 0; i < P.n; i++) {
                if (P.v[i].x < x0) x0 = P.v[i].x;
                if (P.v[i].x > x1) x1 = P.v[i].x;
                if (P.v[i].y < y0) y0 = P.v[i].y;
                if (P.v[i].y > y1) y1 = P.v[i].y;
            }
            for (gi = 0; gi <= 24; gi++)
                for (gj = 0; gj <= 24; gj++) {
                    sk_vec2 q = sk_v2(x0 + (x1 - x0) * gi / 24.0, y0 + (y1 - y0) * gj / 24.0);
                    if (sk_corridor_violation(c, k, q) > 0.0) continue;
                    assert_true(bf_point_clearance(m, q) >= clear - 1e-6);
                    assert_true(bf_in_water(m, q));
                }
        }
        st->checked++;
    }
}

/* random water points minclear .. maxclear from land (brute force; with an index, the
   rejection sampling uses it to go faster, the checks stay brute force) */
static int random_water_points_band(const sk_map *m, unsigned *s, sk_vec2 lo, sk_vec2 hi,
                                    double minclear, double maxclear, sk_vec2 *pts, int n,
                                    sk_edge_index *ix)
{
    int k = 0, tries = 0;
    while (k < n && tries < 200000) {
        double d;
        sk_vec2 q = sk_v2(lo.x + (hi.x - lo.x) * urand(s), lo.y + (hi.y - lo.y) * urand(s));
        tries++;
        if (ix) {
            d = sk_edge_index_point_dist(ix, q, maxclear < 1e5 ? maxclear + 1.0 : 1e5);
            if (d < minclear || d > maxclear || !sk_edge_index_point_in_water(ix, q)) continue;
        }
        if (!bf_in_water(m, q)) continue;
        d = bf_point_clearance(m, q);
        if (d < minclear || d > maxclear) continue;
        pts[k++] = q;
    }
    return k;
}

static int random_water_points(const sk_map *m, unsigned *s, sk_vec2 lo, sk_vec2 hi,
                               double minclear, sk_vec2 *pts, int n)
{
    return random_water_points_band(m, s, lo, hi, minclear, 1e300, pts, n, NULL);
}

static void synthetic_corridors_keep_clearance(void **state)
{
    static const double clears[3] = { 20.0, 5.0, 0.0 };
    static const double trusts[3] = { 300.0, 150.0, 40.0 };
    static const int maxhs[3] = { 6, 4, 8 };
    static syn_map sm;
    sk_vec2 pts[200];
    check_stats st;
    int seed, cfg;
    (void)state;
    memset(&st, 0, sizeof st);
    st.min_margin = 1e300;
    for (seed = 1; seed <= 4; seed++) {
        for (cfg = 0; cfg < 3; cfg++) {
            sk_arena a;
            sk_map m;
            sk_edge_index ix;
            sk_corridor c;
            skerry_error err;
            unsigned s = (unsigned)seed * 101u + (unsigned)cfg;
            int n;
            syn_make(&sm, (unsigned)seed * 7u);
            sk_arena_init(&a, pool, POOL_BYTES);
            assert_int_equal(sk_map_build(&m, &a, &sm.desc, &err), SKERRY_OK);
            assert_int_equal(sk_edge_index_build(&ix, &m, &a), SKERRY_OK);
            n = random_water_points(&m, &s, sk_v2(0, 0), sk_v2(SYN_W, SYN_W),
                                    clears[cfg] + 0.01, pts, 200);
            assert_int_equal(n, 200);
            assert_int_equal(sk_corridor_build(&c, &ix, pts, n, clears[cfg], trusts[cfg],
                                               maxhs[cfg], &a), SKERRY_OK);
            assert_int_equal(c.npts, n);
            assert_int_equal(c.hs_start[n], c.nhs);
            check_corridors(&m, &c, pts, n, clears[cfg], trusts[cfg], maxhs[cfg], 10, &st);
        }
    }
    print_message("synthetic: %d points, %d checked exactly, %d flagged, %d shrunk, "
                  "%.2f halfspaces/point, min margin %.3g m\n", st.points, st.checked,
                  st.flagged, st.shrunk, (double)st.hs / st.points, st.min_margin);
    assert_int_equal(st.flagged, 0);
    assert_true(st.checked == st.points);
}

static void points_near_land_are_flagged_and_stay_feasible(void **state)
{
    static syn_map sm;
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    sk_corridor c;
    skerry_error err;
    sk_vec2 pts[3];
    int k;
    (void)state;
    syn_make(&sm, 7u);
    sk_arena_init(&a, pool, POOL_BYTES);
    assert_int_equal(sk_map_build(&m, &a, &sm.desc, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&ix, &m, &a), SKERRY_OK);
    /* first island vertex: 5 m off it (towards the island centre's opposite),
       exactly on it, and 3 m inside the boundary */
    {
        sk_vec2 v = m.v[m.ring[1].first], w = m.v[m.ring[1].first + 1];
        sk_vec2 mid = sk_v2(0.5 * (v.x + w.x), 0.5 * (v.y + w.y));
        pts[0] = mid;                                  /* on an edge */
        pts[1] = sk_v2(3.0, 1500.0);                   /* 3 m from the boundary */
        pts[2] = sk_v2(1500.0, 1500.0);
    }
    assert_int_equal(sk_corridor_build(&c, &ix, pts, 3, 20.0, 200.0, 6, &a), SKERRY_OK);
    for (k = 0; k < 3; k++) assert_true(sk_corridor_violation(&c, k, pts[k]) <= 1e-9);
    assert_true(c.flag[0] & SK_CORRIDOR_SHIFTED);
    assert_true(c.flag[1] & SK_CORRIDOR_SHIFTED);
    assert_true(c.n_shifted >= 2);
    /* a point on land is flagged as such */
    {
        sk_vec2 v = m.v[m.ring[1].first];
        sk_vec2 q;
        double cx = 0, cy = 0;
        int i;
        for (i = 0; i < m.ring[1].n; i++) { cx += m.v[m.ring[1].first + i].x; cy += m.v[m.ring[1].first + i].y; }
        cx /= m.ring[1].n; cy /= m.ring[1].n;
        q = sk_v2(0.5 * (cx + v.x), 0.5 * (cy + v.y));
        if (!bf_in_water(&m, q)) {
            assert_int_equal(sk_corridor_build(&c, &ix, &q, 1, 20.0, 200.0, 6, &a), SKERRY_OK);
            assert_true(c.flag[0] & SK_CORRIDOR_LAND);
            assert_true(sk_corridor_violation(&c, 0, q) <= 1e-9);
        }
    }
}

static void halfspace_cap_shrinks_the_trust_box_safely(void **state)
{
    static syn_map sm;
    sk_vec2 pts[100];
    check_stats st;
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    sk_corridor c;
    skerry_error err;
    unsigned s = 5;
    int n;
    (void)state;
    memset(&st, 0, sizeof st);
    st.min_margin = 1e300;
    syn_make(&sm, 3u);
    sk_arena_init(&a, pool, POOL_BYTES);
    assert_int_equal(sk_map_build(&m, &a, &sm.desc, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&ix, &m, &a), SKERRY_OK);
    n = random_water_points(&m, &s, sk_v2(0, 0), sk_v2(SYN_W, SYN_W), 20.5, pts, 100);
    /* one land halfspace only, big trust box: most points need the fallback */
    assert_int_equal(sk_corridor_build(&c, &ix, pts, n, 20.0, 600.0, 1, &a), SKERRY_OK);
    check_corridors(&m, &c, pts, n, 20.0, 600.0, 1, 5, &st);
    assert_true(st.shrunk > 10);
    assert_true(c.n_shrunk == st.shrunk);
    assert_int_equal(st.flagged, 0);
}

static void bad_arguments_and_every_allocation_failure(void **state)
{
    static syn_map sm;
    sk_vec2 pts[20];
    sk_arena a;
    sk_map m;
    sk_edge_index ix;
    sk_corridor c;
    skerry_error err;
    unsigned s = 9;
    size_t base;
    long fail;
    int n, done = 0;
    (void)state;
    syn_make(&sm, 11u);
    sk_arena_init(&a, pool, POOL_BYTES);
    assert_int_equal(sk_map_build(&m, &a, &sm.desc, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&ix, &m, &a), SKERRY_OK);
    n = random_water_points(&m, &s, sk_v2(0, 0), sk_v2(SYN_W, SYN_W), 21.0, pts, 20);
    assert_int_equal(sk_corridor_build(&c, &ix, pts, 0, 20, 300, 6, &a), SKERRY_E_ARG);
    assert_int_equal(sk_corridor_build(&c, &ix, pts, n, -1, 300, 6, &a), SKERRY_E_ARG);
    assert_int_equal(sk_corridor_build(&c, &ix, pts, n, 20, 0, 6, &a), SKERRY_E_ARG);
    assert_int_equal(sk_corridor_build(&c, &ix, pts, n, 20, 300, 0, &a), SKERRY_E_ARG);
    assert_int_equal(sk_corridor_build(NULL, &ix, pts, n, 20, 300, 6, &a), SKERRY_E_ARG);
    pts[3].x = NAN;
    assert_int_equal(sk_corridor_build(&c, &ix, pts, n, 20, 300, 6, &a), SKERRY_E_ARG);
    pts[3].x = 1500.0; pts[3].y = 1500.0;
    base = sk_arena_mark(&a);
    for (fail = 1; fail < 100 && !done; fail++) {
        skerry_status st;
        sk_arena_reset(&a, base);
        a.fail_at = a.allocs + fail;
        a.failed = 0;
        st = sk_corridor_build(&c, &ix, pts, n, 20, 300, 6, &a);
        if (st == SKERRY_OK) done = 1; else assert_int_equal(st, SKERRY_E_NOMEM);
    }
    assert_true(done);
}

/* ---- the real map -------------------------------------------------------------- */
#include "support/maps.h"

static void stavanger_corridors_keep_clearance(void **state)
{
    static const char *const files[2] = { "../maps/stavanger_north_osm_clean.geojson",
                                          "../maps/stavanger_north_osm.geojson" };
    static sup_map sm;
    skerry_error err;
    sk_map *m;
    sk_corridor c;
    check_stats st;
    sk_vec2 pts[300];
    unsigned s = 2024;
    int n, f, band;
    (void)state;
    for (f = 0; f < 2; f++) {
        assert_int_equal(sup_map_load(&sm, files[f], &err), 0);
        m = &sm.map;
        for (band = 0; band < 2; band++) {
            memset(&st, 0, sizeof st);
            st.min_margin = 1e300;
            /* band 0: anywhere in water; band 1: near the coast (20.5 .. 80 m off) */
            n = random_water_points_band(m, &s, m->bmin, m->bmax, 20.5, band ? 80.0 : 1e300,
                                         pts, 150, &sm.ix);
            assert_int_equal(n, 150);
            assert_int_equal(sk_corridor_build(&c, &sm.ix, pts, n, 20.0, 300.0, 6, &sm.arena),
                             SKERRY_OK);
            check_corridors(m, &c, pts, n, 20.0, 300.0, 6, 8, &st);
            print_message("%s %s: %d points, %.2f halfspaces/point, %d shrunk, min margin %.3g m\n",
                          files[f] + 8, band ? "near coast" : "anywhere", st.points,
                          (double)st.hs / st.points, st.shrunk, st.min_margin);
            assert_int_equal(st.flagged, 0);
            assert_true(st.min_margin < 1.0);   /* the corridors do reach the clearance */
        }
        sup_map_free(&sm);
    }
}


/* Rows are facets, the triangle regions save rows and stay inside the box corridors,
   and nodes (node_stride) keep the box: on Stavanger points anywhere in water and near
   the coast, corridors built with no node (triangles allowed everywhere), with every
   point a node (the box everywhere) and with every third point a node. */
static void regions_are_facets_and_nodes_keep_the_box(void **state)
{
    static sup_map sm;
    static sk_vec2 pts[300];
    skerry_error err;
    sk_corridor c0, c1, c3;
    check_stats st;
    unsigned s = 77;
    long rows0 = 0, rows1 = 0;
    int n, band, k, open3 = 0;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    for (band = 0; band < 2; band++) {
        memset(&st, 0, sizeof st);
        st.min_margin = 1e300;
        n = random_water_points_band(&sm.map, &s, sm.map.bmin, sm.map.bmax, 20.5,
                                     band ? 80.0 : 1e300, pts, 150, &sm.ix);
        assert_int_equal(n, 150);
        assert_int_equal(sk_corridor_build_ex(&c0, &sm.ix, pts, n, 20.0, 300.0, 6, 0, &sm.arena), SKERRY_OK);
        assert_int_equal(sk_corridor_build_ex(&c1, &sm.ix, pts, n, 20.0, 300.0, 6, 1, &sm.arena), SKERRY_OK);
        assert_int_equal(sk_corridor_build_ex(&c3, &sm.ix, pts, n, 20.0, 300.0, 6, 3, &sm.arena), SKERRY_OK);
        check_corridors(&sm.map, &c0, pts, n, 20.0, 300.0, 6, 4, &st);
        check_corridors(&sm.map, &c1, pts, n, 20.0, 300.0, 6, 4, &st);
        check_corridors(&sm.map, &c3, pts, n, 20.0, 300.0, 6, 0, &st);
        assert_int_equal(st.flagged, 0);
        for (k = 0; k < n; k++) {
            int n0 = c0.hs_start[k + 1] - c0.hs_start[k], n1 = c1.hs_start[k + 1] - c1.hs_start[k];
            int h, i, axis = 0;
            poly P0, P1;
            const sk_corridor *same = k % 3 == 0 ? &c1 : &c0;
            rows0 += n0;
            rows1 += n1;
            assert_true(n0 <= n1);
            assert_true(n0 >= 3 && n1 >= 3);
            /* every row is a facet: a vertex of the polygon lies on its line */
            corridor_poly(&c0, k, pts[k], &P0);
            corridor_poly(&c1, k, pts[k], &P1);
            for (h = c0.hs_start[k]; h < c0.hs_start[k + 1]; h++) {
                int on = 0;
                for (i = 0; i < P0.n; i++)
                    on |= c0.a[2 * h] * P0.v[i].x + c0.a[2 * h + 1] * P0.v[i].y >= c0.b[h] - 1e-6;
                assert_true(on);
            }
            for (h = c1.hs_start[k]; h < c1.hs_start[k + 1]; h++) {
                int on = 0;
                for (i = 0; i < P1.n; i++)
                    on |= c1.a[2 * h] * P1.v[i].x + c1.a[2 * h + 1] * P1.v[i].y >= c1.b[h] - 1e-6;
                assert_true(on);
                /* a side of the box (the map boundary gives axis normals too) */
                axis += (c1.a[2 * h] == 0.0 || c1.a[2 * h + 1] == 0.0)
                        && fabs(c1.b[h] - (c1.a[2 * h] * pts[k].x + c1.a[2 * h + 1] * pts[k].y
                                           + c1.trust[k])) < 1e-9;
            }
            /* the triangle's corridor lies inside the box's */
            for (i = 0; i < P0.n; i++) assert_true(sk_corridor_violation(&c1, k, P0.v[i]) <= 1e-6);
            /* open water (only box sides): 3 rows against the box's 4 */
            if (axis == n1 && n1 == 4 && c1.trust[k] == 300.0) {
                assert_int_equal(n0, 3);
                open3++;
            }
            /* node_stride 3: nodes as with the box everywhere, the rest as with none */
            assert_int_equal(c3.hs_start[k + 1] - c3.hs_start[k],
                             same->hs_start[k + 1] - same->hs_start[k]);
            for (h = 0; h < c3.hs_start[k + 1] - c3.hs_start[k]; h++) {
                assert_true(c3.a[2 * (c3.hs_start[k] + h)] == same->a[2 * (same->hs_start[k] + h)]);
                assert_true(c3.b[c3.hs_start[k] + h] == same->b[same->hs_start[k] + h]);
            }
        }
    }
    print_message("rows per point: %.2f with triangles, %.2f with boxes; %d open-water points "
                  "at 3 rows\n", (double)rows0 / 300, (double)rows1 / 300, open3);
    assert_true(rows0 < rows1);
    assert_true(open3 > 0);
    assert_int_equal(sk_corridor_build_ex(&c0, &sm.ix, pts, 1, 20.0, 300.0, 6, -1, &sm.arena),
                     SKERRY_E_ARG);
    sup_map_free(&sm);
}


/* Consecutive guess points 7.5 m apart (one 1.5 s substep at 5 m/s) on a chord that
   keeps 20.5 m from land: the next point should nearly always lie in the previous
   point's corridor (so the trajectory can move along). Not a guarantee at convex land
   corners, hence a rate. */
static void consecutive_corridors_overlap(void **state)
{
    static sup_map sm;
    skerry_error err;
    sk_corridor c;
    static sk_vec2 pts[2 * 400];
    unsigned s = 99;
    int n = 0, k, inside = 0, tries = 0;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    while (n < 400 && tries < 200000) {
        sk_vec2 p, q;
        double ang = 6.283185307179586 * urand(&s), d;
        tries++;
        p = sk_v2(sm.map.bmin.x + (sm.map.bmax.x - sm.map.bmin.x) * urand(&s),
                  sm.map.bmin.y + (sm.map.bmax.y - sm.map.bmin.y) * urand(&s));
        d = sk_edge_index_point_dist(&sm.ix, p, 100.0);
        if (d > 60.0 || !sk_edge_index_point_in_water(&sm.ix, p)) continue;   /* near the coast */
        q = sk_v2(p.x + 7.5 * cos(ang), p.y + 7.5 * sin(ang));
        if (!sk_edge_index_segment_clear(&sm.ix, p, q, 20.5)) continue;
        pts[2 * n] = p; pts[2 * n + 1] = q;
        n++;
    }
    assert_int_equal(n, 400);
    assert_int_equal(sk_corridor_build(&c, &sm.ix, pts, 2 * n, 20.0, 300.0, 6, &sm.arena), SKERRY_OK);
    for (k = 0; k < n; k++) inside += sk_corridor_violation(&c, 2 * k, pts[2 * k + 1]) <= 0.0;
    print_message("next point inside the previous corridor: %d of %d near-coast pairs\n", inside, n);
    assert_true(inside >= (97 * n) / 100);
    sup_map_free(&sm);
}


/* Implied regions (sk_corridor_build_reach): on Stavanger, nodes near the coast and
   three substep points after each within j * reach of it (S = 4). Every corridor keeps
   the clearance as ever; a point's implied halfspaces are the sides of the box about
   its node's point with half side trust[node] + j * reach, so every position within
   j * reach of a point of the node's box satisfies them (what lets the NLP leave them
   out); only substep points have implied halfspaces, and fewer rows remain than with
   reach 0. */
static void implied_substep_regions_keep_clearance_and_save_rows(void **state)
{
    static sup_map sm;
    static sk_vec2 pts[4 * 120 + 1];
    skerry_error err;
    sk_corridor c0, c1;
    check_stats st;
    const int S = 4;
    const double reach = 17.5;
    unsigned s = 4242;
    long rows0 = 0, rows1 = 0;
    int n = 0, k, tries = 0, implied_pts = 0;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    while (n < 120 && tries < 200000) {
        sk_vec2 p = sk_v2(sm.map.bmin.x + (sm.map.bmax.x - sm.map.bmin.x) * urand(&s),
                          sm.map.bmin.y + (sm.map.bmax.y - sm.map.bmin.y) * urand(&s));
        double d = sk_edge_index_point_dist(&sm.ix, p, 400.0), ang = 6.283185307179586 * urand(&s);
        int j;
        tries++;
        if (d < 21.0 || d > 300.0 || !sk_edge_index_point_in_water(&sm.ix, p)) continue;
        pts[S * n] = p;
        for (j = 1; j < S; j++) {
            sk_vec2 q = sk_v2(p.x + 0.9 * j * reach * cos(ang), p.y + 0.9 * j * reach * sin(ang));
            if (!sk_edge_index_segment_clear(&sm.ix, p, q, 20.5)) break;
            pts[S * n + j] = q;
        }
        if (j < S) continue;
        n++;
    }
    assert_int_equal(n, 120);
    pts[S * n] = pts[S * (n - 1)];   /* a last node */
    n = S * n + 1;
    assert_int_equal(sk_corridor_build_reach(&c0, &sm.ix, pts, n, 20.0, 300.0, 6, S, 0.0, &sm.arena), SKERRY_OK);
    assert_int_equal(sk_corridor_build_reach(&c1, &sm.ix, pts, n, 20.0, 300.0, 6, S, reach, &sm.arena), SKERRY_OK);
    memset(&st, 0, sizeof st);
    st.min_margin = 1e300;
    check_corridors(&sm.map, &c0, pts, n, 20.0, 300.0, 6, 0, &st);
    /* an implied region lies within trust + j reach of the node's point, so within
       trust + 2 j reach of the point itself */
    check_corridors(&sm.map, &c1, pts, n, 20.0, 300.0 + 2.0 * (S - 1) * reach, 6, 4, &st);
    assert_int_equal(st.flagged, 0);
    for (k = 0; k < n; k++) {
        int h, any = 0, kn = k - k % S, j = k % S, t;
        for (h = c0.hs_start[k]; h < c0.hs_start[k + 1]; h++) assert_int_equal(c0.implied[h], 0);
        for (h = c1.hs_start[k]; h < c1.hs_start[k + 1]; h++) {
            any |= c1.implied[h];
            rows1 += !c1.implied[h];
        }
        rows0 += c0.hs_start[k + 1] - c0.hs_start[k];
        if (!any) continue;
        implied_pts++;
        assert_true(j > 0);
        assert_true(fabs(c1.trust[k] - (c1.trust[kn] + j * reach)) < 1e-9);
        /* positions within j reach (inf norm) of the node's box satisfy the implied sides */
        for (t = 0; t < 200; t++) {
            double T = c1.trust[kn] + j * reach;
            sk_vec2 q = sk_v2(pts[kn].x + T * (2.0 * urand(&s) - 1.0),
                              pts[kn].y + T * (2.0 * urand(&s) - 1.0));
            for (h = c1.hs_start[k]; h < c1.hs_start[k + 1]; h++)
                if (c1.implied[h])
                    assert_true(c1.a[2 * h] * q.x + c1.a[2 * h + 1] * q.y <= c1.b[h] + 1e-9);
        }
    }
    print_message("rows per point: %.2f without implied regions, %.2f with (%d of %d points)\n",
                  (double)rows0 / n, (double)rows1 / n, implied_pts, n);
    assert_true(implied_pts > n / 2);
    assert_true(rows1 < rows0);
    assert_int_equal(sk_corridor_build_reach(&c1, &sm.ix, pts, n, 20.0, 300.0, 6, S, -1.0, &sm.arena),
                     SKERRY_E_ARG);
    sup_map_free(&sm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(synthetic_corridors_keep_clearance),
        cmocka_unit_test(points_near_land_are_flagged_and_stay_feasible),
        cmocka_unit_test(halfspace_cap_shrinks_the_trust_box_safely),
        cmocka_unit_test(bad_arguments_and_every_allocation_failure),
        cmocka_unit_test(stavanger_corridors_keep_clearance),
        cmocka_unit_test(consecutive_corridors_overlap),
        cmocka_unit_test(regions_are_facets_and_nodes_keep_the_box),
        cmocka_unit_test(implied_substep_regions_keep_clearance_and_save_rows),
    };
    int rc;
    pool = malloc(POOL_BYTES);
    if (!pool) return 1;
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(pool);
    return rc;
}
