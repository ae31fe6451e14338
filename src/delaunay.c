/*
 * 2-D Delaunay triangulation: incremental insertion with Lawson flips.
 *
 * - Insertion order: BRIO-like rounds (a point goes to round r with probability
 *   2^-(r+1), from a hash of its index), each round in Hilbert-curve order (14 bits per
 *   axis), sorted with an LSD radix sort. Points are copied in that order so the walk
 *   touches nearby memory.
 * - The triangulation of the convex hull is closed by ghost triangles that share a
 *   vertex at infinity (INF); a point outside the hull lands in the ghost triangle of
 *   a hull edge it sees, and hull repairs are ordinary flips between ghost triangles.
 *   Every decision uses the exact predicates, so collinear, cocircular and duplicate
 *   points need no special tolerance.
 * - Point location: visibility walk from the last triangle made, first edge chosen
 *   pseudo-randomly (deterministic LCG), capped.
 * - Triangles: vertex array V (3 per triangle) and corner adjacency N: N[3t+k] is the
 *   corner 3u+j of the neighbour u across the edge opposite vertex k of t, where j is
 *   the vertex of u opposite that edge.
 *
 * All memory comes from the arena; output first, then scratch that is given back.
 */
#include "delaunay.h"
#include "predicates.h"
#include <stdint.h>
#include <string.h>

#define INF (-1)            /* the vertex at infinity */
#define HILBERT_BITS 14     /* per axis */
#define MAX_ROUNDS 12       /* BRIO rounds beyond the last one */
#define MAX_POINTS (1 << 28)

typedef struct dt_work {
    int n;            /* points (ranks 0..n-1 in insertion order) */
    const double *xy; /* 2n coordinates by rank */
    int *V, *N;       /* 3 per triangle */
    int ntri, cap;    /* triangle slots used, available */
    int *stack, stack_cap;
    int last;         /* a finite triangle near the last insertion */
    uint32_t rng;
} dt_work;

static const int NEXT[3] = {1, 2, 0};
static const int PREV[3] = {2, 0, 1};

#define XY(w, v) ((w)->xy + 2 * (size_t)(v))

static void link_corners(int *N, int c1, int c2)
{
    N[c1] = c2;
    N[c2] = c1;
}

static int is_ghost(const dt_work *w, int t)
{
    const int *v = w->V + 3 * (size_t)t;
    return v[0] < 0 || v[1] < 0 || v[2] < 0;
}

/* ---- insertion order ------------------------------------------------------------ */

static uint32_t hilbert_index(uint32_t x, uint32_t y)
{
    uint32_t d = 0, s, rx, ry, t;
    for (s = 1u << (HILBERT_BITS - 1); s > 0; s >>= 1) {
        rx = (x & s) ? 1u : 0u;
        ry = (y & s) ? 1u : 0u;
        d += s * s * ((3u * rx) ^ ry);
        if (ry == 0) {               /* rotate the quadrant */
            if (rx == 1) { x = ~x; y = ~y; }
            t = x; x = y; y = t;
        }
    }
    return d;
}

static uint32_t hash32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* LSD radix sort of keys[] on bits [31, 64), 11 bits a pass (stable); tmp has n
   entries, count 2048. */
static void radix_sort(uint64_t *keys, uint64_t *tmp, int n, unsigned *count)
{
    int pass, i;
    for (pass = 0; pass < 3; pass++) {
        int shift = 31 + 11 * pass;
        unsigned sum = 0;
        memset(count, 0, 2048 * sizeof *count);
        for (i = 0; i < n; i++) count[(keys[i] >> shift) & 2047u]++;
        if (count[(keys[0] >> shift) & 2047u] == (unsigned)n) continue;   /* one bucket */
        for (i = 0; i < 2048; i++) { unsigned c = count[i]; count[i] = sum; sum += c; }
        for (i = 0; i < n; i++) tmp[count[(keys[i] >> shift) & 2047u]++] = keys[i];
        memcpy(keys, tmp, (size_t)n * sizeof *keys);
    }
}

/* Crowded cells: a group of more than CROWD points with the same round and Hilbert
   cell (a cluster much smaller than the bounding box) is re-keyed by the Hilbert
   index within the group's own bounding box and re-sorted, up to REFINE_LEVELS
   times; brk[i] = 1 where a group starts. Only the order changes, so this is about
   speed (walk lengths), never about correctness. */
#define CROWD 32
#define REFINE_LEVELS 6
#define KEY_CELL(k) (((k) >> 31) & 0x0fffffffu)

static void sort_small(uint64_t *keys, int n)    /* stable insertion sort, n small */
{
    int i, j;
    for (i = 1; i < n; i++) {
        uint64_t k = keys[i];
        for (j = i; j > 0 && (keys[j - 1] >> 31) > (k >> 31); j--) keys[j] = keys[j - 1];
        keys[j] = k;
    }
}

static void refine_group(uint64_t *keys, uint64_t *tmp, unsigned *count, unsigned char *brk,
                         const sk_vec2 *pts, int s, int e)
{
    double xmin, xmax, ymin, ymax, ext, scale;
    int i;
    const sk_vec2 *p = &pts[keys[s] & 0x7fffffffu];
    xmin = xmax = p->x;
    ymin = ymax = p->y;
    for (i = s + 1; i < e; i++) {
        p = &pts[keys[i] & 0x7fffffffu];
        if (p->x < xmin) xmin = p->x;
        if (p->x > xmax) xmax = p->x;
        if (p->y < ymin) ymin = p->y;
        if (p->y > ymax) ymax = p->y;
    }
    ext = xmax - xmin > ymax - ymin ? xmax - xmin : ymax - ymin;
    if (!(ext > 0.0)) return;                        /* all equal: nothing to refine */
    scale = ((double)(1u << HILBERT_BITS) - 1.0) / ext;
    for (i = s; i < e; i++) {
        uint64_t k = keys[i];
        p = &pts[k & 0x7fffffffu];
        k &= ~((uint64_t)0x0fffffffu << 31);
        keys[i] = k | ((uint64_t)hilbert_index((uint32_t)((p->x - xmin) * scale),
                                               (uint32_t)((p->y - ymin) * scale)) << 31);
    }
    if (e - s <= 64) sort_small(keys + s, e - s);
    else radix_sort(keys + s, tmp, e - s, count);
    for (i = s + 1; i < e; i++) brk[i] = KEY_CELL(keys[i]) != KEY_CELL(keys[i - 1]);
}

static void refine_order(uint64_t *keys, uint64_t *tmp, unsigned *count, unsigned char *brk,
                         const sk_vec2 *pts, int n)
{
    int level, i, j, any;
    brk[0] = 1;
    for (i = 1; i < n; i++) brk[i] = (keys[i] >> 31) != (keys[i - 1] >> 31);
    for (level = 0; level < REFINE_LEVELS; level++) {
        any = 0;
        for (i = 0; i < n; i = j) {
            for (j = i + 1; j < n && !brk[j]; j++) {}
            if (j - i > CROWD) { refine_group(keys, tmp, count, brk, pts, i, j); any = 1; }
        }
        if (!any) break;
    }
}

/* ---- point location --------------------------------------------------------------- */

enum { LOC_INSIDE = 0, LOC_EDGE = 1, LOC_VERTEX = 2 };

/* Finds the triangle containing p. *where: inside (a finite triangle, or the ghost of
   a hull edge p is strictly outside of), on edge *k (open edge of finite triangle), or
   on vertex *k. Returns the triangle, or -1 when the step cap is hit. */
static int locate(dt_work *w, const double *p, int start, int *where, int *k)
{
    int t = start, from = -1, steps, cap = w->ntri + 8;
    for (steps = 0; steps < cap; steps++) {
        const int *v = w->V + 3 * (size_t)t;
        int j, e, k0, zeros = 0, z0 = -1, z1 = -1, moved = 0;
        w->rng = w->rng * 1664525u + 1013904223u;
        k0 = (int)((w->rng >> 24) % 3u);
        for (j = 0; j < 3; j++) {
            double o;
            e = k0 + j;
            if (e >= 3) e -= 3;
            if (e == from) continue;
            o = sk_orient2d(XY(w, v[NEXT[e]]), XY(w, v[PREV[e]]), p);
            if (o < 0.0) {
                int c = w->N[3 * t + e];
                t = c / 3;
                from = c - 3 * t;
                moved = 1;
                break;
            }
            if (o == 0.0) { if (zeros++ == 0) z0 = e; else z1 = e; }
        }
        if (!moved) {
            if (zeros == 0) *where = LOC_INSIDE;
            else if (zeros == 1) { *where = LOC_EDGE; *k = z0; }
            else { *where = LOC_VERTEX; *k = 3 - z0 - z1; }
            return t;
        }
        if (is_ghost(w, t)) { *where = LOC_INSIDE; return t; }
    }
    return -1;
}

/* ---- topology changes ------------------------------------------------------------- */

static int push(dt_work *w, int *top, int t)
{
    if (*top >= w->stack_cap) return 0;
    w->stack[(*top)++] = t;
    return 1;
}

/* p into triangle t (finite, or ghost with p strictly beyond its hull edge) */
static int split_triangle(dt_work *w, int t, int p, int *top)
{
    int *V = w->V, *N = w->N;
    int A = t, B = w->ntri, C = w->ntri + 1;
    int v0 = V[3 * t], v1 = V[3 * t + 1], v2 = V[3 * t + 2];
    int n0 = N[3 * t], n1 = N[3 * t + 1], n2 = N[3 * t + 2];
    if (w->ntri + 2 > w->cap) return 0;
    w->ntri += 2;
    V[3 * A] = p; V[3 * A + 1] = v1; V[3 * A + 2] = v2;
    V[3 * B] = p; V[3 * B + 1] = v2; V[3 * B + 2] = v0;
    V[3 * C] = p; V[3 * C + 1] = v0; V[3 * C + 2] = v1;
    link_corners(N, 3 * A, n0);
    link_corners(N, 3 * B, n1);
    link_corners(N, 3 * C, n2);
    link_corners(N, 3 * A + 1, 3 * B + 2);
    link_corners(N, 3 * A + 2, 3 * C + 1);
    link_corners(N, 3 * B + 1, 3 * C + 2);
    w->last = v0 < 0 ? A : (v1 < 0 ? B : (v2 < 0 ? C : A));
    return push(w, top, A) && push(w, top, B) && push(w, top, C);
}

/* p on the open edge opposite corner k1 of finite triangle t1 */
static int split_edge(dt_work *w, int t1, int k1, int p, int *top)
{
    int *V = w->V, *N = w->N;
    int c = V[3 * t1 + k1], a = V[3 * t1 + NEXT[k1]], b = V[3 * t1 + PREV[k1]];
    int cc = N[3 * t1 + k1], t2 = cc / 3, k2 = cc - 3 * t2, d = V[cc];
    int e_a1 = N[3 * t1 + NEXT[k1]], e_b1 = N[3 * t1 + PREV[k1]];
    int e_b2 = N[3 * t2 + NEXT[k2]], e_a2 = N[3 * t2 + PREV[k2]];
    int X = t1, Y = w->ntri, Z = t2, W = w->ntri + 1;
    if (w->ntri + 2 > w->cap) return 0;
    w->ntri += 2;
    V[3 * X] = p; V[3 * X + 1] = c; V[3 * X + 2] = a;
    V[3 * Y] = p; V[3 * Y + 1] = b; V[3 * Y + 2] = c;
    V[3 * Z] = p; V[3 * Z + 1] = a; V[3 * Z + 2] = d;
    V[3 * W] = p; V[3 * W + 1] = d; V[3 * W + 2] = b;
    link_corners(N, 3 * X, e_b1);
    link_corners(N, 3 * Y, e_a1);
    link_corners(N, 3 * Z, e_b2);
    link_corners(N, 3 * W, e_a2);
    link_corners(N, 3 * X + 1, 3 * Z + 2);
    link_corners(N, 3 * X + 2, 3 * Y + 1);
    link_corners(N, 3 * Y + 2, 3 * W + 1);
    link_corners(N, 3 * Z + 1, 3 * W + 2);
    w->last = X;
    return push(w, top, X) && push(w, top, Y) && push(w, top, Z) && push(w, top, W);
}

/* Is the edge opposite p (corner 0 of t) illegal? */
static int needs_flip(const dt_work *w, int t)
{
    const int *v = w->V + 3 * (size_t)t;
    int q = w->V[w->N[3 * t]];
    if (q < 0) return 0;                       /* infinity is never inside a circle */
    if (v[1] < 0) return sk_orient2d(XY(w, v[2]), XY(w, v[0]), XY(w, q)) > 0.0;
    if (v[2] < 0) return sk_orient2d(XY(w, v[0]), XY(w, v[1]), XY(w, q)) > 0.0;
    return sk_incircle(XY(w, v[0]), XY(w, v[1]), XY(w, v[2]), XY(w, q)) > 0.0;
}

/* t = (p, a, b), u = (q, b, a) across ab  ->  t = (p, a, q), u = (p, q, b) */
static int flip(dt_work *w, int t, int *top)
{
    int *V = w->V, *N = w->N;
    int cc = N[3 * t], u = cc / 3, k2 = cc - 3 * u;
    int p = V[3 * t], a = V[3 * t + 1], b = V[3 * t + 2], q = V[cc];
    int f_b = N[3 * u + NEXT[k2]], f_a = N[3 * u + PREV[k2]];
    int g_a = N[3 * t + 1], g_b = N[3 * t + 2];
    V[3 * t] = p; V[3 * t + 1] = a; V[3 * t + 2] = q;
    V[3 * u] = p; V[3 * u + 1] = q; V[3 * u + 2] = b;
    link_corners(N, 3 * t, f_b);
    link_corners(N, 3 * t + 2, g_b);
    link_corners(N, 3 * u, f_a);
    link_corners(N, 3 * u + 1, g_a);
    link_corners(N, 3 * t + 1, 3 * u + 2);
    return push(w, top, t) && push(w, top, u);
}

static skerry_status legalize(dt_work *w, int top)
{
    long it, cap = 2L * w->n + 16;
    for (it = 0; top > 0; it++) {
        int t;
        if (it >= cap) return SKERRY_E_INTERNAL;
        t = w->stack[--top];
        if (needs_flip(w, t) && !flip(w, t, &top)) return SKERRY_E_INTERNAL;
    }
    return SKERRY_OK;
}

/* first triangle (r0, r1, r2) counter-clockwise and its three ghosts */
static void make_first(dt_work *w, int r0, int r1, int r2)
{
    int *V = w->V, *N = w->N;
    V[0] = r0; V[1] = r1; V[2] = r2;
    V[3] = r2; V[4] = r1; V[5] = INF;     /* ghost of edge r1 r2 */
    V[6] = r0; V[7] = r2; V[8] = INF;     /* ghost of edge r2 r0 */
    V[9] = r1; V[10] = r0; V[11] = INF;   /* ghost of edge r0 r1 */
    link_corners(N, 0, 5);
    link_corners(N, 1, 8);
    link_corners(N, 2, 11);
    link_corners(N, 3, 10);
    link_corners(N, 4, 6);
    link_corners(N, 7, 9);
    w->ntri = 4;
    w->last = 0;
}

/* ---- the all-collinear / all-equal case: duplicates by lexicographic heap sort ---- */

static int lex_less(const sk_vec2 *pts, int i, int j)
{
    if (pts[i].x != pts[j].x) return pts[i].x < pts[j].x;
    if (pts[i].y != pts[j].y) return pts[i].y < pts[j].y;
    return i < j;
}

static void heap_sift(const sk_vec2 *pts, int *h, int root, int n)
{
    int it;
    for (it = 0; it < 64 && 2 * root + 1 < n; it++) {   /* depth <= log2(n) < 64 */
        int c = 2 * root + 1, tmp;
        if (c + 1 < n && lex_less(pts, h[c], h[c + 1])) c++;
        if (!lex_less(pts, h[root], h[c])) return;
        tmp = h[root]; h[root] = h[c]; h[c] = tmp;
        root = c;
    }
}

static void collinear_duplicates(const sk_vec2 *pts, int n, int *idx, int *dup_of)
{
    int i, first = 0;
    for (i = 0; i < n; i++) idx[i] = i;
    for (i = n / 2 - 1; i >= 0; i--) heap_sift(pts, idx, i, n);
    for (i = n - 1; i > 0; i--) {
        int tmp = idx[0]; idx[0] = idx[i]; idx[i] = tmp;
        heap_sift(pts, idx, 0, i);
    }
    for (i = 0; i < n; i++) {
        if (i > 0 && (pts[idx[i]].x != pts[idx[first]].x || pts[idx[i]].y != pts[idx[first]].y))
            first = i;
        dup_of[idx[i]] = idx[first];    /* ties sort by index: the first is the smallest */
    }
}

/* ---- memory plan --------------------------------------------------------------------- */

typedef struct dt_sizes {
    size_t out_tri;   /* ints, 3 per output triangle (same for adj) */
    size_t slots;     /* internal triangle slots */
} dt_sizes;

static dt_sizes plan(int n)
{
    dt_sizes s;
    s.out_tri = n >= 3 ? 3 * (size_t)(2 * n - 4) : 1;
    s.slots = 2 * (size_t)n + 8;
    return s;
}

static size_t rounded(size_t bytes) { return (bytes + 2 * SK_ALIGN - 1) & ~(size_t)(SK_ALIGN - 1); }

size_t sk_delaunay_memsize(int n)
{
    dt_sizes s;
    size_t out, scratch, sort;
    if (n < 0 || n > MAX_POINTS) return 0;
    s = plan(n);
    out = rounded((size_t)n * sizeof(int)) + 2 * rounded(s.out_tri * sizeof(int));
    scratch = rounded(2 * (size_t)n * sizeof(double)) + 2 * rounded((size_t)n * sizeof(int)) +
              2 * rounded(3 * s.slots * sizeof(int)) + rounded(((size_t)n + 16) * sizeof(int));
    /* sort keys + temp + counts, later reused by the slot renumbering */
    sort = 2 * rounded((size_t)n * sizeof(uint64_t)) + rounded(2048 * sizeof(unsigned)) +
           rounded((size_t)n);
    if (sort < rounded(s.slots * sizeof(int))) sort = rounded(s.slots * sizeof(int));
    return out + scratch + sort + 4 * SK_ALIGN;
}

/* ---- build ----------------------------------------------------------------------- */

static void clear(sk_delaunay *dt)
{
    dt->npts = 0;
    dt->pts = NULL;
    dt->ntri = 0;
    dt->tri = dt->adj = dt->dup_of = NULL;
}

static skerry_status fail(sk_delaunay *dt, sk_arena *a, size_t mark, skerry_status st)
{
    sk_arena_reset(a, mark);
    clear(dt);
    return st;
}

skerry_status sk_delaunay_build(sk_delaunay *dt, const sk_vec2 *pts, int n, sk_arena *a)
{
    size_t mark0, mark_scratch, mark_sort;
    dt_sizes sz;
    dt_work w;
    int *tri, *adj, *dup_of, *orig, *dupr, *label, *newid;
    double *xy;
    uint64_t *keys, *tmp;
    unsigned *count;
    unsigned char *brk;
    double xmin, xmax, ymin, ymax, scale, ext;
    int i, r1, r2, rounds, m, t;
    skerry_status st;

    if (!dt || !a) return SKERRY_E_ARG;
    clear(dt);
    if (n < 0 || n > MAX_POINTS || (n > 0 && !pts)) return SKERRY_E_ARG;
    for (i = 0; i < n; i++)
        if (!sk_pred_coord_ok(pts[i].x) || !sk_pred_coord_ok(pts[i].y)) return SKERRY_E_ARG;

    mark0 = sk_arena_mark(a);
    sz = plan(n);
    dup_of = SK_NEW(a, int, n);
    tri = SK_NEW(a, int, sz.out_tri);
    adj = SK_NEW(a, int, sz.out_tri);
    if (!dup_of || !tri || !adj) return fail(dt, a, mark0, SKERRY_E_NOMEM);
    dt->npts = n;
    dt->pts = pts;
    dt->tri = tri;
    dt->adj = adj;
    dt->dup_of = dup_of;
    if (n == 0) return SKERRY_OK;

    /* scratch: coordinates by rank, rank -> index, duplicates, triangles, stack */
    mark_scratch = sk_arena_mark(a);
    xy = SK_NEW(a, double, 2 * (size_t)n);
    orig = SK_NEW(a, int, n);
    dupr = SK_NEW(a, int, n);
    w.V = SK_NEW(a, int, 3 * sz.slots);
    w.N = SK_NEW(a, int, 3 * sz.slots);
    w.stack = SK_NEW(a, int, (size_t)n + 16);
    if (!xy || !orig || !dupr || !w.V || !w.N || !w.stack)
        return fail(dt, a, mark0, SKERRY_E_NOMEM);

    /* insertion order */
    mark_sort = sk_arena_mark(a);
    keys = SK_NEW(a, uint64_t, n);
    tmp = SK_NEW(a, uint64_t, n);
    count = SK_NEW(a, unsigned, 2048);
    brk = SK_NEW(a, unsigned char, n);
    if (!keys || !tmp || !count || !brk) return fail(dt, a, mark0, SKERRY_E_NOMEM);
    xmin = xmax = pts[0].x;
    ymin = ymax = pts[0].y;
    for (i = 1; i < n; i++) {
        if (pts[i].x < xmin) xmin = pts[i].x;
        if (pts[i].x > xmax) xmax = pts[i].x;
        if (pts[i].y < ymin) ymin = pts[i].y;
        if (pts[i].y > ymax) ymax = pts[i].y;
    }
    ext = xmax - xmin > ymax - ymin ? xmax - xmin : ymax - ymin;
    scale = ext > 0.0 ? ((double)(1u << HILBERT_BITS) - 1.0) / ext : 0.0;
    for (rounds = 0; rounds < MAX_ROUNDS && (n >> (rounds + 1)) >= 128; rounds++) {}
    for (i = 0; i < n; i++) {
        double fx = (pts[i].x - xmin) * scale, fy = (pts[i].y - ymin) * scale;
        uint32_t qx = (uint32_t)fx, qy = (uint32_t)fy, h = hash32((uint32_t)i), r = 0;
        while (r < (uint32_t)rounds && (h & 1u) == 0) { h >>= 1; r++; }
        keys[i] = ((uint64_t)((uint32_t)rounds - r) << 59) |
                  ((uint64_t)hilbert_index(qx, qy) << 31) | (uint64_t)i;
    }
    radix_sort(keys, tmp, n, count);
    refine_order(keys, tmp, count, brk, pts, n);
    for (i = 0; i < n; i++) {
        int k = (int)(keys[i] & 0x7fffffffu);
        orig[i] = k;
        xy[2 * i] = pts[k].x;
        xy[2 * i + 1] = pts[k].y;
        dupr[i] = -1;
    }
    sk_arena_reset(a, mark_sort);   /* the keys are no longer needed */

    w.n = n;
    w.xy = xy;
    w.cap = (int)sz.slots;
    w.stack_cap = n + 16;
    w.rng = 2463534242u;

    /* first triangle: rank 0, the first point different from it, the first point off
       their line; the ranks skipped in between are inserted afterwards */
    r1 = 1;
    while (r1 < n && xy[2 * r1] == xy[0] && xy[2 * r1 + 1] == xy[1]) { dupr[r1] = 0; r1++; }
    r2 = r1 + 1;
    while (r2 < n && sk_orient2d(xy, xy + 2 * r1, xy + 2 * r2) == 0.0) r2++;
    if (r2 >= n) {
        /* all points equal or collinear: no triangle; duplicates by sorting */
        collinear_duplicates(pts, n, orig, dup_of);
        dt->ntri = 0;
        /* give the scratch back: everything after the output */
        sk_arena_reset(a, mark_scratch);
        return SKERRY_OK;
    }
    if (sk_orient2d(xy, xy + 2 * r1, xy + 2 * r2) > 0.0) make_first(&w, 0, r1, r2);
    else make_first(&w, 0, r2, r1);

    for (i = 1; i < n; i++) {
        int where = 0, k = 0, top = 0;
        if (i == r1 || i == r2 || dupr[i] >= 0) continue;
        t = locate(&w, xy + 2 * i, w.last, &where, &k);
        if (t < 0) return fail(dt, a, mark0, SKERRY_E_INTERNAL);
        if (where == LOC_VERTEX) { dupr[i] = w.V[3 * t + k]; continue; }
        if (where == LOC_EDGE) { if (!split_edge(&w, t, k, i, &top)) return fail(dt, a, mark0, SKERRY_E_INTERNAL); }
        else if (!split_triangle(&w, t, i, &top)) return fail(dt, a, mark0, SKERRY_E_INTERNAL);
        st = legalize(&w, top);
        if (st != SKERRY_OK) return fail(dt, a, mark0, st);
    }

    /* duplicates: every group is labelled with its smallest input index */
    label = SK_NEW(a, int, n);
    newid = SK_NEW(a, int, sz.slots);
    if (!label || !newid) return fail(dt, a, mark0, SKERRY_E_NOMEM);
    for (i = 0; i < n; i++) label[i] = orig[i];
    for (i = 0; i < n; i++)
        if (dupr[i] >= 0 && orig[i] < label[dupr[i]]) label[dupr[i]] = orig[i];
    for (i = 0; i < n; i++) dup_of[orig[i]] = label[dupr[i] >= 0 ? dupr[i] : i];

    /* finite triangles, renumbered; adjacency across ghosts is -1 */
    m = 0;
    for (t = 0; t < w.ntri; t++) newid[t] = is_ghost(&w, t) ? -1 : m++;
    if ((size_t)m * 3 > sz.out_tri) return fail(dt, a, mark0, SKERRY_E_INTERNAL);
    for (t = 0; t < w.ntri; t++) {
        int j, o = newid[t];
        if (o < 0) continue;
        for (j = 0; j < 3; j++) {
            tri[3 * o + j] = label[w.V[3 * t + j]];
            adj[3 * o + j] = newid[w.N[3 * t + j] / 3];
        }
    }
    dt->ntri = m;
    sk_arena_reset(a, mark_scratch);   /* give the scratch back */
    return SKERRY_OK;
}

sk_vec2 sk_delaunay_circumcentre(const sk_delaunay *dt, int t)
{
    sk_vec2 a = dt->pts[dt->tri[3 * t]], b = dt->pts[dt->tri[3 * t + 1]],
            c = dt->pts[dt->tri[3 * t + 2]];
    double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double d = 2.0 * (bx * cy - by * cx);
    return sk_v2(a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d);
}
