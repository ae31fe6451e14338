/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * 2-D Delaunay triangulation: incremental insertion with Lawson flips.
 *
 * - Insertion order: BRIO-like rounds (a point goes to round r with probability
 *   2^-(r+1), from a hash of its index; rounds of >= 128 points), each in Hilbert-curve
 *   order (14 bits per axis, a 4-state automaton read two levels at a time), one LSD
 *   radix sort on (round, cell); crowded cells are re-keyed within their own bounding
 *   box. The rounds cost longer walks but save more in flips (docs/benchmarks.md,
 *   "Code notes"). Points are copied in insertion order so the walk touches nearby
 *   memory.
 * - The triangulation of the convex hull is closed by ghost triangles that share a
 *   vertex at infinity (INF); a point outside the hull lands in the ghost triangle of
 *   a hull edge it sees, and hull repairs are ordinary flips between ghost triangles.
 *   Every decision uses the exact predicates (their inline filtered fast paths, which
 *   return the same values; first a semi-static bound from the bounding box of the
 *   input, then the dynamic one), so collinear, cocircular and duplicate points need
 *   no special tolerance.
 * - Point location: visibility walk from the triangle made by the previous insertion,
 *   never re-testing the edge it came through, capped. The triangulation is Delaunay
 *   whenever a walk starts, and in a Delaunay triangulation the visibility walk cannot
 *   cycle whatever edge order it uses (Edelsbrunner's acyclicity of the in-front
 *   relation), so the order is fixed; the cap only guards against a broken invariant.
 * - Triangles: one record of 8 ints per triangle slot t, at R[8t]: R[8t + j] (j < 3)
 *   is vertex j (counter-clockwise), R[8t + 4 + j] the corner of the neighbour across
 *   the edge opposite vertex j, written as 8u + i where i is the vertex of u opposite
 *   that edge; R[8t + 3] and R[8t + 7] are unused. A corner c thus names its triangle
 *   (c & ~7) and vertex (c & 7) without a division, and a triangle's vertices and
 *   neighbours share one 32-byte block.
 *
 * All memory comes from the arena; output first, then scratch that is given back.
 */
#include "delaunay.h"
#include "heap.h"
#include "predicates.h"
#include "budget.h"
#include <stdint.h>
#include <string.h>

#define INF (-1)            /* the vertex at infinity */
#define HILBERT_BITS 14     /* per axis: 28-bit cells, 4 bits above for the round */
#define MAX_ROUNDS 12       /* BRIO rounds beyond the last one */
/* Corners are ints 8t + j over 2n + 8 slots: 16n + 64 < 2^31 needs n < 2^27 - 4. */
#define MAX_POINTS (1 << 26)
#define REC 8               /* ints per triangle record */

typedef struct dt_work {
    const double *xy; /* 2n coordinates by rank */
    int *R;           /* REC ints per triangle slot (see the top of the file) */
    int ntri, cap;    /* triangle slots used, available */
    int *stack, stack_cap;
    int last;         /* record offset (8t) of a finite triangle at the last insertion */
    const double *sb; /* semi-static filter bounds of the point set (predicates.h):
                         sb[0] orient2d, sb[1] incircle; in the arena (a small frame) */
} dt_work;

#define XY(w, v) ((w)->xy + 2 * (size_t)(v))
#define NB(R, c) ((R)[(c) + 4])     /* the neighbour corner across from corner c */

/* the next / previous corner of the same triangle (counter-clockwise), without a
   branch (which corner of a neighbour is hit is unpredictable): 2-bit fields of a
   constant hold j + 1 mod 3 (0x9 = 0b00'10'01) and j + 2 mod 3 (0x12 = 0b01'00'10) */
static int cnext(int c) { return (c & ~7) | ((0x9 >> (2 * (c & 7))) & 3); }
static int cprev(int c) { return (c & ~7) | ((0x12 >> (2 * (c & 7))) & 3); }

static void link_corners(int *R, int c1, int c2)
{
    NB(R, c1) = c2;
    NB(R, c2) = c1;
}

/* a ghost has INF (-1) among its vertices: the OR of the three is negative */
static int is_ghost(const int *R, int t) { return (R[t] | R[t + 1] | R[t + 2]) < 0; }

/* ---- insertion order ------------------------------------------------------------ */

/* Hilbert index of (x, y) < 2^HILBERT_BITS each (HILBERT_BITS even). The curve is
   the automaton of the classic quadrant recursion: the state is the transformation
   (swap x and y, complement both) the remaining levels see;
   HILBERT2[state << 4 | x1 x0 y1 y0] = new state << 4 | the two base-4 digits of two
   levels. Generated from, and checked against, the bitwise rotate-and-flip
   formulation (a large random sample of 16-bit x, y pairs). */
static const unsigned char HILBERT2[64] = {
    0x00, 0x13, 0x24, 0x05, 0x21, 0x22, 0x37, 0x06, 0x3e, 0x3d, 0x28, 0x09, 0x0f, 0x1c, 0x3b, 0x0a,
    0x1a, 0x2b, 0x0c, 0x1f, 0x19, 0x38, 0x2d, 0x2e, 0x16, 0x27, 0x32, 0x31, 0x15, 0x34, 0x03, 0x10,
    0x20, 0x01, 0x1e, 0x2f, 0x33, 0x02, 0x1d, 0x3c, 0x04, 0x17, 0x08, 0x1b, 0x25, 0x26, 0x29, 0x2a,
    0x3a, 0x39, 0x36, 0x35, 0x0b, 0x18, 0x07, 0x14, 0x2c, 0x0d, 0x12, 0x23, 0x3f, 0x0e, 0x11, 0x30,
};

static uint32_t hilbert_index(uint32_t x, uint32_t y)
{
    uint32_t d = 0, s = 0;
    int lv;
    for (lv = HILBERT_BITS / 2 - 1; lv >= 0; lv--) {
        uint32_t e = HILBERT2[(s << 4) | (((x >> (2 * lv)) & 3u) << 2) | ((y >> (2 * lv)) & 3u)];
        d = (d << 4) | (e & 15u);
        s = e >> 4;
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

/* BRIO round of input point i: the number of trailing zero bits of its hash, capped at
   rounds (probability 2^-(r+1) for r < rounds); ctz by a de Bruijn multiply */
static const unsigned char CTZ32[32] = {
    0, 1, 28, 2, 29, 14, 24, 3, 30, 22, 20, 15, 25, 17, 4, 8,
    31, 27, 13, 23, 21, 19, 16, 7, 26, 12, 18, 6, 11, 5, 10, 9,
};

static uint32_t brio_round(int i, int rounds)
{
    uint32_t h = hash32((uint32_t)i) | (1u << rounds);     /* nonzero, rounds <= 12 */
    return CTZ32[((h & (0u - h)) * 0x077CB531u) >> 27];
}

/* keys: bits 60..63 the round (rounds - r: the sparsest round sorts first), bits
   32..59 the Hilbert cell, bits 0..31 the input index. One sort orders by round, then
   along the curve. */
#define KEY_CELL(k) ((uint32_t)((k) >> 32))
#define KEY_ROUND_MASK ((uint64_t)0xfu << 60)
#define KEY_INDEX(k) ((int)((k) & 0xffffffffu))

/* LSD radix sort of keys[0..n-1] on bits 32..63, 8 bits a pass (stable); tmp has n
   entries, count 4 * 256. Passes whose digit is the same for every key are skipped. */
static void radix_sort(uint64_t *keys, uint64_t *tmp, int n, unsigned *count)
{
    uint64_t *src = keys, *dst = tmp, *sw;
    int pass, i;
    memset(count, 0, 4 * 256 * sizeof *count);
    for (i = 0; i < n; i++) {
        uint32_t c = KEY_CELL(keys[i]);
        count[c & 255u]++;
        count[256 + ((c >> 8) & 255u)]++;
        count[512 + ((c >> 16) & 255u)]++;
        count[768 + (c >> 24)]++;
    }
    for (pass = 0; pass < 4; pass++) {
        unsigned *cnt = count + 256 * pass, sum = 0;
        int shift = 32 + 8 * pass;
        if (cnt[(src[0] >> shift) & 255u] == (unsigned)n) continue;   /* one bucket */
        for (i = 0; i < 256; i++) { unsigned c = cnt[i]; cnt[i] = sum; sum += c; }
        for (i = 0; i < n; i++) dst[cnt[(src[i] >> shift) & 255u]++] = src[i];
        sw = src; src = dst; dst = sw;
    }
    if (src != keys) memcpy(keys, src, (size_t)n * sizeof *keys);
}

/* Crowded cells: a group of more than CROWD points with the same Hilbert cell (a
   cluster much smaller than the bounding box) is re-keyed by the Hilbert index within
   the group's own bounding box and re-sorted, up to REFINE_LEVELS times; brk[i] = 1
   where a group starts. Only the order changes, so this is about speed (walk
   lengths), never about correctness. */
#define CROWD 32
#define REFINE_LEVELS 6

static void sort_small(uint64_t *keys, int n)    /* stable insertion sort, n small */
{
    int i, j;
    for (i = 1; i < n; i++) {
        uint64_t k = keys[i];
        for (j = i; j > 0 && KEY_CELL(keys[j - 1]) > KEY_CELL(k); j--) keys[j] = keys[j - 1];
        keys[j] = k;
    }
}

/* the key of pts[idx] (Hilbert cell in the square at (xmin, ymin), cells of 1 / scale)
   with the round bits of round */
static uint64_t cell_key(const sk_vec2 *p, double xmin, double ymin, double scale, int idx,
                         uint64_t round)
{
    uint32_t qx = (uint32_t)((p->x - xmin) * scale), qy = (uint32_t)((p->y - ymin) * scale);
    return round | ((uint64_t)hilbert_index(qx, qy) << 32) | (uint32_t)idx;
}

static void refine_group(uint64_t *keys, uint64_t *tmp, unsigned *count, unsigned char *brk,
                         const sk_vec2 *pts, int s, int e)
{
    double xmin, xmax, ymin, ymax, ext, scale;
    int i;
    const sk_vec2 *p = &pts[KEY_INDEX(keys[s])];
    xmin = xmax = p->x;
    ymin = ymax = p->y;
    for (i = s + 1; i < e; i++) {
        p = &pts[KEY_INDEX(keys[i])];
        if (p->x < xmin) xmin = p->x;
        if (p->x > xmax) xmax = p->x;
        if (p->y < ymin) ymin = p->y;
        if (p->y > ymax) ymax = p->y;
    }
    ext = xmax - xmin > ymax - ymin ? xmax - xmin : ymax - ymin;
    if (!(ext > 0.0)) return;                        /* all equal: nothing to refine */
    scale = ((double)(1u << HILBERT_BITS) - 1.0) / ext;
    for (i = s; i < e; i++) {
        int k = KEY_INDEX(keys[i]);
        keys[i] = cell_key(&pts[k], xmin, ymin, scale, k, keys[i] & KEY_ROUND_MASK);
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
    for (i = 1; i < n; i++) brk[i] = KEY_CELL(keys[i]) != KEY_CELL(keys[i - 1]);
    for (level = 0; level < REFINE_LEVELS; level++) {
        any = 0;
        for (i = 0; i < n; i = j) {
            for (j = i + 1; j < n && !brk[j]; j++) {}
            if (j - i > CROWD) { refine_group(keys, tmp, count, brk, pts, i, j); any = 1; }
        }
        if (!any) break;
    }
}

/* keys[0..n-1] in insertion order (the input index in the low 32 bits); ext the larger
   side of the bounding box (check_coords). Not inlined
   into sk_delaunay_build so that its locals stay out of the frame that is live during
   the insertions (the deepest stack chain runs through the exact in-circle stage). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static void insertion_order(const sk_vec2 *pts, int n, double ext, uint64_t *keys,
                            uint64_t *tmp, unsigned *count, unsigned char *brk)
{
    double xmin = pts[0].x, ymin = pts[0].y, scale;
    int i, rounds;
    for (i = 1; i < n; i++) {
        xmin = pts[i].x < xmin ? pts[i].x : xmin;
        ymin = pts[i].y < ymin ? pts[i].y : ymin;
    }
    /* 0 <= (p - min) * scale <= ext * scale < 2^HILBERT_BITS: the cell coordinates fit */
    scale = ext > 0.0 ? ((double)(1u << HILBERT_BITS) - 1.0) / ext : 0.0;
    for (rounds = 0; rounds < MAX_ROUNDS && (n >> (rounds + 1)) >= 128; rounds++) {}
    for (i = 0; i < n; i++)
        keys[i] = cell_key(&pts[i], xmin, ymin, scale, i,
                           (uint64_t)((uint32_t)rounds - brio_round(i, rounds)) << 60);
    radix_sort(keys, tmp, n, count);
    refine_order(keys, tmp, count, brk, pts, n);
}

/* Every coordinate of pts[0..n-1] (n >= 1) in the exact-predicate domain
   (sk_pred_coord_ok, written out without branches)?
   Returns the larger side of the bounding box, fl(max - min), or -1 if not. Not inlined
   (its locals stay out of the insertion frame, as for insertion_order). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static double check_coords(const sk_vec2 *pts, int n)
{
    double xmin = pts[0].x, xmax = pts[0].x, ymin = pts[0].y, ymax = pts[0].y;
    int i, ok = 1;
    for (i = 0; i < n; i++) {
        double x = pts[i].x, y = pts[i].y, ax = fabs(x), ay = fabs(y);
        /* a NaN fails ax <= max (every ordered comparison), and so does infinity */
        ok &= (ax <= SK_PRED_MAX_ABS) & ((ax >= SK_PRED_MIN_ABS) | (ax == 0.0));
        ok &= (ay <= SK_PRED_MAX_ABS) & ((ay >= SK_PRED_MIN_ABS) | (ay == 0.0));
        xmin = x < xmin ? x : xmin;
        xmax = x > xmax ? x : xmax;
        ymin = y < ymin ? y : ymin;
        ymax = y > ymax ? y : ymax;
    }
    if (!ok) return -1.0;
    return xmax - xmin > ymax - ymin ? xmax - xmin : ymax - ymin;
}

/* ---- point location --------------------------------------------------------------- */

enum { LOC_INSIDE = 0, LOC_EDGE = 1, LOC_VERTEX = 2 };

/* Finds the triangle (record offset) containing p, starting at w->last. *where:
   inside (a finite triangle, or the ghost of a hull edge p is strictly outside of), on
   edge *k (open edge of a finite triangle), or on vertex *k. Returns -1 when the step
   cap is hit. */
static int locate(const dt_work *w, const double *p, int *where, int *k)
{
    const int *R = w->R;
    int t = w->last, from = -1, steps, cap = w->ntri + 8;
    for (steps = 0; steps < cap; steps++) {
        const double *a = XY(w, R[t]), *b = XY(w, R[t + 1]), *c = XY(w, R[t + 2]);
        double o0 = 1.0, o1 = 1.0, o2 = 1.0;   /* the edge we came through is > 0 */
        int e;
        if (from != 0) { o0 = sk_orient2d_fast_sb(b, c, p, w->sb[0]); if (o0 < 0.0) { e = 0; goto cross; } }
        if (from != 1) { o1 = sk_orient2d_fast_sb(c, a, p, w->sb[0]); if (o1 < 0.0) { e = 1; goto cross; } }
        if (from != 2) { o2 = sk_orient2d_fast_sb(a, b, p, w->sb[0]); if (o2 < 0.0) { e = 2; goto cross; } }
        /* no edge separates p from t: inside, or on one edge, or on a vertex (two) */
        if (o0 != 0.0 && o1 != 0.0 && o2 != 0.0) *where = LOC_INSIDE;
        else if (o0 == 0.0 && o1 != 0.0 && o2 != 0.0) { *where = LOC_EDGE; *k = 0; }
        else if (o1 == 0.0 && o0 != 0.0 && o2 != 0.0) { *where = LOC_EDGE; *k = 1; }
        else if (o2 == 0.0 && o0 != 0.0 && o1 != 0.0) { *where = LOC_EDGE; *k = 2; }
        else { *where = LOC_VERTEX; *k = o0 != 0.0 ? 0 : (o1 != 0.0 ? 1 : 2); }
        return t;
    cross:
        e = NB(R, t + e);
        t = e & ~7;
        from = e & 7;
        if (is_ghost(R, t)) { *where = LOC_INSIDE; return t; }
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

/* a new triangle slot (record offset), or -1 */
static int new_slot(dt_work *w)
{
    if (w->ntri >= w->cap) return -1;
    return REC * w->ntri++;
}

static void set_tri(int *R, int t, int v0, int v1, int v2)
{
    R[t] = v0;
    R[t + 1] = v1;
    R[t + 2] = v2;
}

/* p into triangle t (finite, or ghost with p strictly beyond its hull edge) */
static int split_triangle(dt_work *w, int t, int p, int *top)
{
    int *R = w->R;
    int A = t, B = new_slot(w), C = new_slot(w);
    int v0 = R[t], v1 = R[t + 1], v2 = R[t + 2];
    int n0 = NB(R, t), n1 = NB(R, t + 1), n2 = NB(R, t + 2);
    if (B < 0 || C < 0) return 0;
    set_tri(R, A, p, v1, v2);
    set_tri(R, B, p, v2, v0);
    set_tri(R, C, p, v0, v1);
    link_corners(R, A, n0);
    link_corners(R, B, n1);
    link_corners(R, C, n2);
    link_corners(R, A + 1, B + 2);
    link_corners(R, A + 2, C + 1);
    link_corners(R, B + 1, C + 2);
    w->last = v0 < 0 ? A : (v1 < 0 ? B : (v2 < 0 ? C : A));   /* a finite one */
    return push(w, top, A) && push(w, top, B) && push(w, top, C);
}

/* p on the open edge opposite corner t1 + k1 of finite triangle t1 */
static int split_edge(dt_work *w, int t1, int k1, int p, int *top)
{
    int *R = w->R;
    int c1 = t1 + k1, c = R[c1], a = R[cnext(c1)], b = R[cprev(c1)];
    int cc = NB(R, c1), t2 = cc & ~7, d = R[cc];
    int e_a1 = NB(R, cnext(c1)), e_b1 = NB(R, cprev(c1));
    int e_b2 = NB(R, cnext(cc)), e_a2 = NB(R, cprev(cc));
    int X = t1, Y = new_slot(w), Z = t2, W = new_slot(w);
    if (Y < 0 || W < 0) return 0;
    set_tri(R, X, p, c, a);
    set_tri(R, Y, p, b, c);
    set_tri(R, Z, p, a, d);
    set_tri(R, W, p, d, b);
    link_corners(R, X, e_b1);
    link_corners(R, Y, e_a1);
    link_corners(R, Z, e_b2);
    link_corners(R, W, e_a2);
    link_corners(R, X + 1, Z + 2);
    link_corners(R, X + 2, Y + 1);
    link_corners(R, Y + 2, W + 1);
    link_corners(R, Z + 1, W + 2);
    w->last = X;
    return push(w, top, X) && push(w, top, Y) && push(w, top, Z) && push(w, top, W);
}

/* t = (p, a, b) with a or b at infinity: the hull edge p b (or a p) is illegal when q
   lies strictly beyond it, i.e. the hull is not convex there. Kept out of line so the
   finite case below stays a straight path (the compiler would otherwise evaluate this
   orientation speculatively on every test). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int ghost_needs_flip(const dt_work *w, int p, int a, int b, int q)
{
    if (a < 0) return sk_orient2d(XY(w, b), XY(w, p), XY(w, q)) > 0.0;
    return sk_orient2d(XY(w, p), XY(w, a), XY(w, q)) > 0.0;
}

/* Is the edge opposite p (corner 0 of t) illegal? */
static int needs_flip(const dt_work *w, int t)
{
    const int *R = w->R;
    int q = R[NB(R, t)], a = R[t + 1], b = R[t + 2];
    if ((q | a | b) < 0)    /* one test for both rare cases on the hot path */
        return q < 0 ? 0 : ghost_needs_flip(w, R[t], a, b, q);  /* infinity is never
                                                                   inside a circle */
    return sk_incircle_fast_sb(XY(w, R[t]), XY(w, a), XY(w, b), XY(w, q), w->sb[1]) > 0.0;
}

/* t = (p, a, b), u = (q, b, a) across ab  ->  t = (p, a, q), u = (p, q, b) */
static int flip(dt_work *w, int t, int *top)
{
    int *R = w->R;
    int cc = NB(R, t), u = cc & ~7;
    int p = R[t], a = R[t + 1], b = R[t + 2], q = R[cc];
    int f_b = NB(R, cnext(cc)), f_a = NB(R, cprev(cc));
    int g_a = NB(R, t + 1), g_b = NB(R, t + 2);
    set_tri(R, t, p, a, q);
    set_tri(R, u, p, q, b);
    link_corners(R, t, f_b);
    link_corners(R, t + 2, g_b);
    link_corners(R, u, f_a);
    link_corners(R, u + 1, g_a);
    link_corners(R, t + 1, u + 2);
    return push(w, top, t) && push(w, top, u);
}

static skerry_status legalize(dt_work *w, int top)
{
    long it, cap = 2L * w->stack_cap - 16;    /* 2n + 16 */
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
    int *R = w->R;
    set_tri(R, 0, r0, r1, r2);
    set_tri(R, 8, r2, r1, INF);      /* ghost of edge r1 r2 */
    set_tri(R, 16, r0, r2, INF);     /* ghost of edge r2 r0 */
    set_tri(R, 24, r1, r0, INF);     /* ghost of edge r0 r1 */
    link_corners(R, 0, 10);
    link_corners(R, 1, 18);
    link_corners(R, 2, 26);
    link_corners(R, 8, 25);
    link_corners(R, 9, 16);
    link_corners(R, 17, 24);
    w->ntri = 4;
    w->last = 0;
}

/* ---- the all-collinear / all-equal case: duplicates by lexicographic heap sort ---- */

/* index order by the points' lexicographic order, ties by index */
static int lex_less(const void *ctx, const void *pa, const void *pb)
{
    const sk_vec2 *pts = (const sk_vec2 *)ctx;
    int i = *(const int *)pa, j = *(const int *)pb;
    if (pts[i].x != pts[j].x) return pts[i].x < pts[j].x;
    if (pts[i].y != pts[j].y) return pts[i].y < pts[j].y;
    return i < j;
}

static void collinear_duplicates(const sk_vec2 *pts, int n, int *idx, int *dup_of)
{
    int i, first = 0;
    for (i = 0; i < n; i++) idx[i] = i;
    sk_heapsort(idx, n, sizeof *idx, lex_less, pts);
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

/* With the vertex at infinity the triangulation of m >= 3 distinct points is one of
   the sphere with m + 1 vertices: 2(m + 1) - 4 = 2m - 2 triangles, ghosts included, so
   2n + 8 slots always leave room for the two a split adds. */
static dt_sizes plan(int n)
{
    dt_sizes s;
    s.out_tri = n >= 3 ? 3 * (size_t)(2 * n - 4) : 1;
    s.slots = 2 * (size_t)n + 8;
    return s;
}

/* what sk_arena_alloc takes for a block of that many bytes at most (alignment) */
static size_t rounded(size_t bytes) { return (bytes + 2 * SK_ALIGN - 1) & ~(size_t)(SK_ALIGN - 1); }

size_t sk_delaunay_memsize(int n)
{
    dt_sizes s;
    size_t out, scratch, sort, late;
    if (n < 0 || n > MAX_POINTS) return 0;
    s = plan(n);
    /* dup_of, tri, adj */
    out = rounded((size_t)n * sizeof(int)) + 2 * rounded(s.out_tri * sizeof(int));
    /* xy, orig, dupr, triangle records, stack, the two filter bounds */
    scratch = rounded(2 * (size_t)n * sizeof(double)) + 2 * rounded((size_t)n * sizeof(int)) +
              rounded(REC * s.slots * sizeof(int)) + rounded(((size_t)n + 16) * sizeof(int)) +
              rounded(2 * sizeof(double));
    /* sort keys + temp + counts + group breaks; given back, then the same place holds
       the labels and the slot renumbering */
    sort = 2 * rounded((size_t)n * sizeof(uint64_t)) + rounded(4 * 256 * sizeof(unsigned)) +
           rounded((size_t)n);
    late = rounded((size_t)n * sizeof(int)) + rounded(s.slots * sizeof(int));
    if (sort < late) sort = late;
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
    double *xy, *sb, ext;
    uint64_t *keys, *tmp;
    unsigned *count;
    unsigned char *brk;
    int i, r1, r2, m, t;
    skerry_status st;

    if (!dt || !a) return SKERRY_E_ARG;
    clear(dt);
    if (n < 0 || n > MAX_POINTS || (n > 0 && !pts)) return SKERRY_E_ARG;
    ext = n > 0 ? check_coords(pts, n) : 0.0;
    if (ext < 0.0) return SKERRY_E_ARG;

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
    w.R = SK_NEW(a, int, REC * sz.slots);
    w.stack = SK_NEW(a, int, (size_t)n + 16);
    sb = SK_NEW(a, double, 2);
    if (!xy || !orig || !dupr || !w.R || !w.stack || !sb) return fail(dt, a, mark0, SKERRY_E_NOMEM);

    /* insertion order */
    mark_sort = sk_arena_mark(a);
    keys = SK_NEW(a, uint64_t, n);
    tmp = SK_NEW(a, uint64_t, n);
    count = SK_NEW(a, unsigned, 4 * 256);
    brk = SK_NEW(a, unsigned char, n);
    if (!keys || !tmp || !count || !brk) return fail(dt, a, mark0, SKERRY_E_NOMEM);
    insertion_order(pts, n, ext, keys, tmp, count, brk);
    for (i = 0; i < n; i++) {
        int k = KEY_INDEX(keys[i]);
        orig[i] = k;
        xy[2 * i] = pts[k].x;
        xy[2 * i + 1] = pts[k].y;
        dupr[i] = -1;
    }
    sk_arena_reset(a, mark_sort);   /* the keys are no longer needed */

    w.xy = xy;
    w.cap = (int)sz.slots;
    w.stack_cap = n + 16;
    /* every coordinate difference is at most ext (see predicates.h) */
    sb[0] = sk_orient2d_static_bound(ext);
    sb[1] = sk_incircle_static_bound(ext);
    w.sb = sb;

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
        if (sk_budget_poll(a->budget, "the Delaunay triangulation"))
            return fail(dt, a, mark0, SKERRY_E_BUDGET);
        if (i == r1 || i == r2 || dupr[i] >= 0) continue;
        t = locate(&w, xy + 2 * i, &where, &k);
        if (t < 0) return fail(dt, a, mark0, SKERRY_E_INTERNAL);
        if (where == LOC_VERTEX) { dupr[i] = w.R[t + k]; continue; }
        if (!(where == LOC_EDGE ? split_edge(&w, t, k, i, &top) : split_triangle(&w, t, i, &top)))
            return fail(dt, a, mark0, SKERRY_E_INTERNAL);
        st = legalize(&w, top);
        if (st != SKERRY_OK) return fail(dt, a, mark0, st);
    }

    /* duplicates: every group is labelled with its smallest input index (without
       duplicates the label of rank i is orig[i]) */
    label = SK_NEW(a, int, n);
    newid = SK_NEW(a, int, sz.slots);
    if (!label || !newid) return fail(dt, a, mark0, SKERRY_E_NOMEM);
    m = 0;                               /* any duplicate? */
    for (i = 0; i < n; i++) m |= dupr[i] >= 0;
    if (!m) {
        label = orig;
        for (i = 0; i < n; i++) dup_of[orig[i]] = orig[i];
    } else {
        for (i = 0; i < n; i++) label[i] = orig[i];
        for (i = 0; i < n; i++)
            if (dupr[i] >= 0 && orig[i] < label[dupr[i]]) label[dupr[i]] = orig[i];
        for (i = 0; i < n; i++) dup_of[orig[i]] = label[dupr[i] >= 0 ? dupr[i] : i];
    }

    /* finite triangles, renumbered; adjacency across ghosts is -1 */
    m = 0;
    for (t = 0; t < w.ntri; t++) newid[t] = is_ghost(w.R, REC * t) ? -1 : m++;
    if ((size_t)m * 3 > sz.out_tri) return fail(dt, a, mark0, SKERRY_E_INTERNAL);
    for (t = 0; t < w.ntri; t++) {
        const int *r = w.R + REC * (size_t)t;
        int j, o = newid[t];
        if (o < 0) continue;
        for (j = 0; j < 3; j++) {
            tri[3 * o + j] = label[r[j]];
            adj[3 * o + j] = newid[r[4 + j] >> 3];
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
