/* SPDX-License-Identifier: BSD-3-Clause */
/* Delaunay: every output is checked against independent oracles — brute-force empty
   circumcircles (exact incircle against every point), Euler's formula with a hull from
   an independent monotone chain, adjacency symmetry and edge matching, exact CCW, all
   distinct points used, duplicates by brute force, area of the hull covered — on
   random, lattice, cocircular, collinear, duplicated, offset and tiny inputs; plus the
   arena fault loop and argument errors. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "delaunay.h"
#include "predicates.h"

/* ---- helpers ------------------------------------------------------------------------ */

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double o2(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    double pa[2], pb[2], pc[2];
    pa[0] = a.x; pa[1] = a.y; pb[0] = b.x; pb[1] = b.y; pc[0] = c.x; pc[1] = c.y;
    return sk_orient2d(pa, pb, pc);
}

static double ic(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    double pa[2], pb[2], pc[2], pd[2];
    pa[0] = a.x; pa[1] = a.y; pb[0] = b.x; pb[1] = b.y;
    pc[0] = c.x; pc[1] = c.y; pd[0] = d.x; pd[1] = d.y;
    return sk_incircle(pa, pb, pc, pd);
}

typedef struct pool { unsigned char *buf; size_t size; sk_arena a; } pool;

static void pool_open(pool *p, size_t size)
{
    p->buf = malloc(size);
    assert_non_null(p->buf);
    p->size = size;
    sk_arena_init(&p->a, p->buf, size);
}
static void pool_close(pool *p) { free(p->buf); p->buf = NULL; }

static const sk_vec2 *sort_pts;
static int cmp_lex(const void *x, const void *y)
{
    const sk_vec2 *a = &sort_pts[*(const int *)x], *b = &sort_pts[*(const int *)y];
    if (a->x != b->x) return a->x < b->x ? -1 : 1;
    if (a->y != b->y) return a->y < b->y ? -1 : 1;
    return 0;
}

/* distinct points (smallest index of each group) sorted lexicographically; returns m */
static int distinct_sorted(const sk_vec2 *pts, int n, int *out, int *dup_oracle)
{
    int i, m = 0, *idx = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    assert_non_null(idx);
    for (i = 0; i < n; i++) idx[i] = i;
    sort_pts = pts;
    qsort(idx, (size_t)n, sizeof(int), cmp_lex);
    for (i = 0; i < n;) {
        int j = i, lo = idx[i];
        while (j < n && cmp_lex(&idx[i], &idx[j]) == 0) { if (idx[j] < lo) lo = idx[j]; j++; }
        out[m++] = lo;
        for (; i < j; i++) dup_oracle[idx[i]] = lo;
    }
    free(idx);
    return m;
}

/* number of distinct points on the boundary of the convex hull (monotone chain with
   exact orient2d, then every point tested against the strict hull edges); 0 if the
   points are all collinear */
static int hull_boundary_points(const sk_vec2 *pts, const int *s, int m, double *area)
{
    int *h = malloc(sizeof(int) * (size_t)(2 * m + 2)), k = 0, i, t, cnt = 0;
    assert_non_null(h);
    *area = 0.0;
    if (m < 3) { free(h); return 0; }
    for (i = 0; i < m; i++) {
        while (k >= 2 && o2(pts[h[k - 2]], pts[h[k - 1]], pts[s[i]]) <= 0) k--;
        h[k++] = s[i];
    }
    for (i = m - 2, t = k + 1; i >= 0; i--) {
        while (k >= t && o2(pts[h[k - 2]], pts[h[k - 1]], pts[s[i]]) <= 0) k--;
        h[k++] = s[i];
    }
    k--;  /* last equals first */
    if (k < 3) { free(h); return 0; }
    for (i = 0; i < m; i++) {
        const sk_vec2 *p = &pts[s[i]];
        int e;
        for (e = 0; e < k; e++) {
            const sk_vec2 *a = &pts[h[e]], *b = &pts[h[(e + 1) % k]];
            if (o2(*a, *b, *p) == 0 &&
                p->x >= fmin(a->x, b->x) && p->x <= fmax(a->x, b->x) &&
                p->y >= fmin(a->y, b->y) && p->y <= fmax(a->y, b->y)) { cnt++; break; }
        }
    }
    for (i = 1; i + 1 < k; i++) {
        const sk_vec2 *o = &pts[h[0]], *b = &pts[h[i]], *c = &pts[h[i + 1]];
        *area += 0.5 * ((b->x - o->x) * (c->y - o->y) - (b->y - o->y) * (c->x - o->x));
    }
    free(h);
    return cnt;
}

/* the full check; brute: also the O(ntri * n) empty-circle test (else the local
   Delaunay test of every edge, which implies it for a valid triangulation) */
static void check_triangulation(const sk_delaunay *dt, const sk_vec2 *pts, int n, int brute)
{
    int *s = malloc(sizeof(int) * (size_t)(n + 1)), *dup = malloc(sizeof(int) * (size_t)(n + 1));
    int *used = calloc((size_t)n + 1, sizeof(int));
    int m, h, t, k, i;
    double hull_area, tri_area = 0.0;
    assert_true(s && dup && used);
    assert_int_equal(dt->npts, n);
    m = distinct_sorted(pts, n, s, dup);
    for (i = 0; i < n; i++) assert_int_equal(dt->dup_of[i], dup[i]);
    h = hull_boundary_points(pts, s, m, &hull_area);
    if (h == 0) {
        assert_int_equal(dt->ntri, 0);       /* collinear or fewer than 3 points */
        goto done;
    }
    /* Euler for a triangulated convex polygon with m vertices, h on the boundary */
    assert_int_equal(dt->ntri, 2 * m - 2 - h);
    for (t = 0; t < dt->ntri; t++) {
        const int *v = dt->tri + 3 * t;
        for (k = 0; k < 3; k++) {
            assert_true(v[k] >= 0 && v[k] < n);
            assert_int_equal(dup[v[k]], v[k]);        /* representatives only */
            used[v[k]] = 1;
        }
        assert_true(o2(pts[v[0]], pts[v[1]], pts[v[2]]) > 0);
        tri_area += 0.5 * ((pts[v[1]].x - pts[v[0]].x) * (pts[v[2]].y - pts[v[0]].y) -
                           (pts[v[1]].y - pts[v[0]].y) * (pts[v[2]].x - pts[v[0]].x));
        for (k = 0; k < 3; k++) {
            int u = dt->adj[3 * t + k], a = v[(k + 1) % 3], b = v[(k + 2) % 3], j, back = -1;
            if (u < 0) {
                /* a hull edge: both ends on the hull, everything on its left */
                continue;
            }
            assert_true(u < dt->ntri && u != t);
            for (j = 0; j < 3; j++) if (dt->adj[3 * u + j] == t) back = j;
            assert_true(back >= 0);
            /* the shared edge is b->a in u */
            assert_int_equal(dt->tri[3 * u + (back + 1) % 3], b);
            assert_int_equal(dt->tri[3 * u + (back + 2) % 3], a);
            /* locally Delaunay: the opposite vertex is not inside */
            assert_true(ic(pts[v[0]], pts[v[1]], pts[v[2]], pts[dt->tri[3 * u + back]]) <= 0);
        }
    }
    for (i = 0; i < m; i++) assert_true(used[s[i]]);
    /* hull edges: exactly h of them (the hull boundary has h vertices) */
    {
        int he = 0;
        for (t = 0; t < 3 * dt->ntri; t++) he += dt->adj[t] < 0;
        assert_int_equal(he, h);
    }
    /* the triangles cover the hull (areas relative to the data's scale) */
    assert_true(fabs(tri_area - hull_area) <= 1e-9 * fabs(hull_area) + 1e-300);
    if (brute) {
        for (t = 0; t < dt->ntri; t++) {
            const int *v = dt->tri + 3 * t;
            for (i = 0; i < m; i++)
                assert_true(ic(pts[v[0]], pts[v[1]], pts[v[2]], pts[s[i]]) <= 0);
        }
    }
done:
    free(s);
    free(dup);
    free(used);
}

static void build_and_check(const sk_vec2 *pts, int n, int brute)
{
    pool p;
    sk_delaunay dt;
    size_t need = sk_delaunay_memsize(n), before;
    assert_true(need > 0);
    pool_open(&p, need);
    before = p.a.used;
    assert_int_equal(sk_delaunay_build(&dt, pts, n, &p.a), SKERRY_OK);
    /* only the output stays in the arena */
    assert_true(p.a.used - before <= (size_t)n * 4 + 2 * (size_t)(n >= 3 ? 2 * n : 1) * 12 + 256);
    check_triangulation(&dt, pts, n, brute);
    pool_close(&p);
}

static void shuffle(sk_vec2 *v, int n)
{
    int i;
    for (i = n - 1; i > 0; i--) {
        int j = (int)(urand() * (i + 1));
        sk_vec2 t = v[i]; v[i] = v[j]; v[j] = t;
    }
}

/* ---- tests ----------------------------------------------------------------------------- */

static void random_points_are_delaunay(void **state)
{
    static sk_vec2 v[2000];
    int i, rep;
    (void)state;
    rng_state = 1;
    for (rep = 0; rep < 3; rep++) {
        int n = rep == 0 ? 2000 : (rep == 1 ? 700 : 97);
        for (i = 0; i < n; i++) v[i] = sk_v2(urand() * 1000.0, urand() * 1000.0);
        build_and_check(v, n, 1);
    }
}

static void offset_1e7_points_are_delaunay(void **state)
{
    static sk_vec2 v[1500];
    int i;
    (void)state;
    rng_state = 2;
    for (i = 0; i < 1500; i++) v[i] = sk_v2(1e7 + urand() * 50.0, -1e7 + urand() * 50.0);
    build_and_check(v, 1500, 1);
    /* a lattice with unit spacing at 1e7: massively cocircular and exact */
    for (i = 0; i < 900; i++) v[i] = sk_v2(1e7 + (i % 30), 1e7 + (i / 30));
    shuffle(v, 900);
    build_and_check(v, 900, 1);
    /* a tiny cluster at a huge offset (differences near the ulp of 1e9) */
    for (i = 0; i < 500; i++) v[i] = sk_v2(1e9 + urand() * 1e-4, 1e9 + urand() * 1e-4);
    build_and_check(v, 500, 1);
}

static void square_lattice_is_delaunay(void **state)
{
    static sk_vec2 v[1600];
    int i;
    (void)state;
    rng_state = 3;
    for (i = 0; i < 1600; i++) v[i] = sk_v2((double)(i % 40), (double)(i / 40));
    build_and_check(v, 1600, 1);         /* in row order */
    shuffle(v, 1600);
    build_and_check(v, 1600, 1);         /* shuffled */
    for (i = 0; i < 1600; i++) v[i] = sk_v2(0.1 * (i % 40), 0.1 * (i / 40)); /* inexact grid */
    build_and_check(v, 1600, 1);
}

static void cocircular_points_are_delaunay(void **state)
{
    static sk_vec2 v[1200];
    int i, n = 0, x, y;
    (void)state;
    /* integer points exactly on x^2 + y^2 = 5525^2 (many), plus the centre */
    for (x = -5525; x <= 5525; x++) {
        long long r2 = 5525LL * 5525LL - (long long)x * x;
        long long yy = (long long)sqrt((double)r2);
        while (yy * yy > r2) yy--;
        while ((yy + 1) * (yy + 1) <= r2) yy++;
        if (yy * yy == r2) {
            for (y = -1; y <= 1; y += 2) {
                if (yy == 0 && y > 0) continue;
                v[n++] = sk_v2((double)x, (double)(y * yy));
            }
        }
    }
    assert_true(n >= 40);
    build_and_check(v, n, 1);
    v[n++] = sk_v2(0, 0);
    build_and_check(v, n, 1);
    /* rounded points of a circle (nearly cocircular), with a 1e7 offset */
    rng_state = 4;
    for (i = 0; i < 1000; i++) {
        double th = 6.283185307179586 * i / 1000.0;
        v[i] = sk_v2(1e7 + 100.0 * cos(th), 3e6 + 100.0 * sin(th));
    }
    shuffle(v, 1000);
    build_and_check(v, 1000, 1);
}

static void collinear_inputs_give_no_triangles(void **state)
{
    static sk_vec2 v[300];
    int i;
    (void)state;
    rng_state = 5;
    for (i = 0; i < 300; i++) {
        double t = (double)(int)(urand() * 100);     /* repeats: duplicates on the line */
        v[i] = sk_v2(1e7 + 3.0 * t, -2.0 * t);
    }
    build_and_check(v, 300, 1);
    for (i = 0; i < 300; i++) v[i] = sk_v2(5.0, 5.0);   /* all equal */
    build_and_check(v, 300, 1);
    for (i = 0; i < 300; i++) v[i] = sk_v2(0.1 * i, 0.1 * i); /* inexact, y = x exactly */
    build_and_check(v, 300, 1);
}

static void collinear_runs_with_apex_and_hull(void **state)
{
    static sk_vec2 v[400];
    int i, n = 0;
    (void)state;
    rng_state = 6;
    /* a long collinear run first (the first triangle must skip it), then one apex */
    for (i = 0; i < 200; i++) v[n++] = sk_v2((double)i, 0.0);
    v[n++] = sk_v2(50.0, 1.0);
    build_and_check(v, n, 1);
    /* points on the four sides of a square (collinear hull runs) plus inside */
    n = 0;
    for (i = 0; i < 50; i++) {
        v[n++] = sk_v2((double)i, 0.0);
        v[n++] = sk_v2(50.0, (double)i);
        v[n++] = sk_v2(50.0 - i, 50.0);
        v[n++] = sk_v2(0.0, 50.0 - i);
    }
    for (i = 0; i < 100; i++) v[n++] = sk_v2(1.0 + 48.0 * urand(), 1.0 + 48.0 * urand());
    shuffle(v, n);
    build_and_check(v, n, 1);
    /* points outside the hull on the lines of hull edges */
    n = 0;
    v[n++] = sk_v2(0, 0); v[n++] = sk_v2(1, 0); v[n++] = sk_v2(0, 1);
    for (i = 2; i < 30; i++) { v[n++] = sk_v2((double)i, 0); v[n++] = sk_v2(0, (double)i); }
    for (i = 1; i < 30; i++) v[n++] = sk_v2((double)i, (double)(30 - i));
    build_and_check(v, n, 1);
    /* generators along random segments at a big offset (p + f (q - p), rounded: nearly
       collinear runs with inexact differences, as the Voronoi roadmap makes them) */
    n = 0;
    for (i = 0; i < 8; i++) {
        sk_vec2 p = sk_v2(6.5e6 + 1e3 * urand(), 3.1e5 + 1e3 * urand());
        sk_vec2 q = sk_v2(6.5e6 + 1e3 * urand(), 3.1e5 + 1e3 * urand());
        int s;
        for (s = 0; s < 40; s++) {
            double fr = (double)s / 40.0;
            v[n++] = sk_v2(p.x + fr * (q.x - p.x), p.y + fr * (q.y - p.y));
        }
    }
    build_and_check(v, n, 1);
}

static void duplicates_are_merged(void **state)
{
    static sk_vec2 v[1500];
    int i;
    (void)state;
    rng_state = 7;
    for (i = 0; i < 500; i++) v[i] = sk_v2(urand(), urand());
    for (i = 500; i < 1500; i++) v[i] = v[(int)(urand() * 500)];
    shuffle(v, 1500);
    build_and_check(v, 1500, 1);
    /* lattice with every point three times */
    for (i = 0; i < 1200; i++) v[i] = sk_v2((double)((i / 3) % 20), (double)((i / 3) / 20));
    shuffle(v, 1200);
    build_and_check(v, 1200, 1);
}

static void tiny_inputs(void **state)
{
    sk_vec2 v[5];
    pool p;
    sk_delaunay dt;
    (void)state;
    memset(v, 0, sizeof v);
    build_and_check(v, 0, 1);
    v[0] = sk_v2(1, 2);
    build_and_check(v, 1, 1);
    v[1] = sk_v2(3, 4);
    build_and_check(v, 2, 1);
    v[1] = sk_v2(1, 2);
    build_and_check(v, 2, 1);                 /* two equal points */
    v[0] = sk_v2(0, 0); v[1] = sk_v2(0, 1); v[2] = sk_v2(1, 0);   /* clockwise input */
    build_and_check(v, 3, 1);
    pool_open(&p, sk_delaunay_memsize(3));
    assert_int_equal(sk_delaunay_build(&dt, v, 3, &p.a), SKERRY_OK);
    assert_int_equal(dt.ntri, 1);
    assert_int_equal(dt.adj[0], -1);
    assert_int_equal(dt.adj[1], -1);
    assert_int_equal(dt.adj[2], -1);
    pool_close(&p);
    v[2] = sk_v2(0, 2);
    build_and_check(v, 3, 1);                 /* three collinear */
    v[2] = sk_v2(1, 1); v[3] = sk_v2(0, 1);
    build_and_check(v, 4, 1);                 /* triangle plus a duplicate */
    v[3] = sk_v2(1, 0); v[4] = sk_v2(0.5, 0.5);
    build_and_check(v, 5, 1);                 /* square with the centre */
}

static void clustered_and_large_inputs(void **state)
{
    int n = 60000, i;
    sk_vec2 *v = malloc(sizeof(sk_vec2) * (size_t)n);
    (void)state;
    assert_non_null(v);
    rng_state = 8;
    /* clusters of very different sizes: the spatial sort's cells are uneven */
    for (i = 0; i < n; i++) {
        double s = i % 3 == 0 ? 1e-3 : (i % 3 == 1 ? 1.0 : 1e3);
        v[i] = sk_v2((i % 7) * 10.0 + s * urand(), (i % 5) * 10.0 + s * urand());
    }
    build_and_check(v, n, 0);
    for (i = 0; i < n; i++) v[i] = sk_v2(urand(), urand());
    build_and_check(v, n, 0);
    /* a tight cluster and a few far outliers: the spatial sort refines crowded cells */
    for (i = 0; i < n; i++)
        v[i] = i % 5000 == 0 ? sk_v2(1e6 * urand(), 1e6 * urand()) : sk_v2(1e-3 * urand(), 1e-3 * urand());
    build_and_check(v, n, 0);
    free(v);
}

/* The headline generator pattern: points every <= dd along closed wiggly rings, in
   ring order (ordered, clustered along curves, long nearly collinear runs), at a large
   offset; some runs exactly collinear on an axis-parallel shore, some points repeated
   where rings touch. The insertion order comes from the sort, so the input order must
   not matter: the same set shuffled gives the same number of triangles. */
static int coastline(sk_vec2 *v, int cap, double off, int rings)
{
    int n = 0, r, k;
    for (r = 0; r < rings && n < cap; r++) {
        double cx = off + 3000.0 * urand(), cy = -off + 3000.0 * urand();
        double rad = 50.0 + 800.0 * urand(), ph = 6.283185307179586 * urand();
        int m = 20 + (int)(rad / 8.0);
        for (k = 0; k < m && n < cap; k++) {
            double t = 6.283185307179586 * k / m;
            double rr = rad * (1.0 + 0.25 * sin(5.0 * t + ph) + 0.05 * sin(23.0 * t));
            if (r % 4 == 1 && k < m / 3)              /* a straight shore: exactly y = cy */
                v[n++] = sk_v2(cx + rad * (2.0 * k / m), cy);
            else
                v[n++] = sk_v2(cx + rr * cos(t), cy + rr * sin(t));
        }
        if (r % 5 == 2 && n > 10 && n < cap) { v[n] = v[n - 7]; n++; }   /* rings touch */
    }
    return n;
}

static void coastline_rings_are_delaunay(void **state)
{
    static sk_vec2 v[30000];
    int n, rep;
    (void)state;
    rng_state = 31;
    for (rep = 0; rep < 3; rep++) {
        n = coastline(v, 1800, rep == 0 ? 0.0 : (rep == 1 ? 1e7 : 6.5e6), 12);
        build_and_check(v, n, 1);
    }
    n = coastline(v, 30000, 6.5e6, 400);
    build_and_check(v, n, 0);
    {
        pool p;
        sk_delaunay dt;
        int ntri;
        pool_open(&p, sk_delaunay_memsize(n));
        assert_int_equal(sk_delaunay_build(&dt, v, n, &p.a), SKERRY_OK);
        ntri = dt.ntri;
        shuffle(v, n);
        sk_arena_init(&p.a, p.buf, p.size);
        assert_int_equal(sk_delaunay_build(&dt, v, n, &p.a), SKERRY_OK);
        assert_int_equal(dt.ntri, ntri);
        pool_close(&p);
    }
}

/* sk_delaunay_memsize(n) bytes suffice for every n across the sort's size classes
   (no BRIO rounds below 256 points, one more round at every doubling), with
   duplicates and collinear runs in the mix */
static void memsize_suffices_for_every_small_n(void **state)
{
    static sk_vec2 v[1100];
    int n, i;
    (void)state;
    rng_state = 32;
    for (n = 1; n <= 1100; n += n < 300 ? 1 : 37) {
        for (i = 0; i < n; i++) {
            if (i % 9 == 4) v[i] = v[i / 2];                      /* duplicate */
            else if (i % 9 == 7) v[i] = sk_v2(5.0 * i, 0.0);      /* on one line */
            else v[i] = sk_v2(urand() * 100.0, urand() * 100.0);
        }
        build_and_check(v, n, n <= 300);
    }
    for (n = 250; n <= 260; n++) build_and_check(v, n, 1);
    for (n = 508; n <= 516; n++) build_and_check(v, n, 0);
}

static void circumcentre_is_equidistant(void **state)
{
    static sk_vec2 v[300];
    pool p;
    sk_delaunay dt;
    int i, t;
    (void)state;
    rng_state = 9;
    for (i = 0; i < 300; i++) v[i] = sk_v2(1e5 + urand() * 10, urand() * 10);
    pool_open(&p, sk_delaunay_memsize(300));
    assert_int_equal(sk_delaunay_build(&dt, v, 300, &p.a), SKERRY_OK);
    for (t = 0; t < dt.ntri; t++) {
        sk_vec2 c = sk_delaunay_circumcentre(&dt, t);
        double r0 = sk_v2_norm(sk_v2_sub(v[dt.tri[3 * t]], c));
        double r1 = sk_v2_norm(sk_v2_sub(v[dt.tri[3 * t + 1]], c));
        double r2 = sk_v2_norm(sk_v2_sub(v[dt.tri[3 * t + 2]], c));
        assert_true(fabs(r0 - r1) <= 1e-6 * r0 && fabs(r0 - r2) <= 1e-6 * r0);
    }
    pool_close(&p);
}

/* fail the k-th allocation for every k until the build succeeds; each failure must
   report NOMEM, leave the arena where it was and zero dt */
static void arena_fault_loop(void **state)
{
    static sk_vec2 v[400];
    pool p;
    sk_delaunay dt;
    int i, k, ok = 0, failures = 0, which;
    (void)state;
    rng_state = 10;
    for (which = 0; which < 2; which++) {
        int n = which == 0 ? 400 : 50;
        for (i = 0; i < n; i++)
            v[i] = which == 0 ? sk_v2(urand(), urand()) : sk_v2((double)i, 2.0 * i); /* collinear */
        ok = 0;
        pool_open(&p, sk_delaunay_memsize(n) + 64);
        for (k = 1; k < 100 && !ok; k++) {
            skerry_status st;
            size_t before;
            sk_arena_init(&p.a, p.buf, p.size);
            (void)sk_arena_alloc(&p.a, 16);          /* something already in the pool */
            before = p.a.used;
            p.a.fail_at = p.a.allocs + k;
            st = sk_delaunay_build(&dt, v, n, &p.a);
            if (st == SKERRY_OK) { ok = 1; p.a.fail_at = 0; check_triangulation(&dt, v, n, 1); break; }
            assert_int_equal(st, SKERRY_E_NOMEM);
            assert_int_equal(p.a.used, before);
            assert_null(dt.tri);
            assert_int_equal(dt.ntri, 0);
            failures++;
        }
        assert_true(ok);
        pool_close(&p);
    }
    assert_true(failures >= 5);
    /* a pool that is simply too small */
    pool_open(&p, 4096);
    assert_int_equal(sk_delaunay_build(&dt, v, 400, &p.a), SKERRY_E_NOMEM);
    assert_int_equal(p.a.used, 0);
    pool_close(&p);
}

static void bad_arguments_are_rejected(void **state)
{
    sk_vec2 v[4];
    pool p;
    sk_delaunay dt;
    (void)state;
    v[0] = sk_v2(0, 0); v[1] = sk_v2(1, 0); v[2] = sk_v2(0, 1); v[3] = sk_v2(1, 1);
    pool_open(&p, 1 << 16);
    assert_int_equal(sk_delaunay_build(NULL, v, 4, &p.a), SKERRY_E_ARG);
    assert_int_equal(sk_delaunay_build(&dt, v, 4, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_delaunay_build(&dt, NULL, 4, &p.a), SKERRY_E_ARG);
    assert_int_equal(sk_delaunay_build(&dt, v, -1, &p.a), SKERRY_E_ARG);
    v[2].y = nan("");
    assert_int_equal(sk_delaunay_build(&dt, v, 4, &p.a), SKERRY_E_ARG);
    v[2].y = HUGE_VAL;
    assert_int_equal(sk_delaunay_build(&dt, v, 4, &p.a), SKERRY_E_ARG);
    v[2].y = 1e61;
    assert_int_equal(sk_delaunay_build(&dt, v, 4, &p.a), SKERRY_E_ARG);
    v[2].y = 1e-70;
    assert_int_equal(sk_delaunay_build(&dt, v, 4, &p.a), SKERRY_E_ARG);
    assert_int_equal(p.a.used, 0);
    v[2].y = 1.0;
    assert_int_equal(sk_delaunay_build(&dt, v, 4, &p.a), SKERRY_OK);
    assert_int_equal(dt.ntri, 2);
    assert_int_equal(sk_delaunay_memsize(-1), 0);
    /* the size limit (delaunay.h): 2^26 points; checked before pts is read */
    assert_int_equal(sk_delaunay_memsize((1 << 26) + 1), 0);
    assert_true(sk_delaunay_memsize(1 << 26) > 0);
    assert_int_equal(sk_delaunay_build(&dt, v, (1 << 26) + 1, &p.a), SKERRY_E_ARG);
    pool_close(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_points_are_delaunay),
        cmocka_unit_test(offset_1e7_points_are_delaunay),
        cmocka_unit_test(square_lattice_is_delaunay),
        cmocka_unit_test(cocircular_points_are_delaunay),
        cmocka_unit_test(collinear_inputs_give_no_triangles),
        cmocka_unit_test(collinear_runs_with_apex_and_hull),
        cmocka_unit_test(duplicates_are_merged),
        cmocka_unit_test(tiny_inputs),
        cmocka_unit_test(clustered_and_large_inputs),
        cmocka_unit_test(coastline_rings_are_delaunay),
        cmocka_unit_test(memsize_suffices_for_every_small_n),
        cmocka_unit_test(circumcentre_is_equidistant),
        cmocka_unit_test(arena_fault_loop),
        cmocka_unit_test(bad_arguments_are_rejected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
