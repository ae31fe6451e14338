/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 2a: line-of-sight waypoint reduction and iterative corner cutting
   (Bhattacharya & Gavrilova 2008). See refine.h. */
#include "refine.h"
#include "common.h"
#include "heap.h"
#include "predicates.h"
#include "budget.h"
#include <math.h>
#include <string.h>

#define SK_REFINE_DEFAULT_POINTS 4096
#define SK_REFINE_DUP_M 1e-9
#define SK_REFINE_ROUNDS 4           /* cut passes + line of sight, repeated */
#define SK_FLIP_MAX_VERTS 1024       /* ring vertices in one flip hull at most */
#define SK_FLIP_MAX_CELLS 65536      /* index cells in the box of one blocking query */
#define SK_RING_MEMO 4               /* edge distances a nearest-ring scan keeps */


void sk_refine_params_default(sk_refine_params *p, double clearance_m)
{
    p->clearance_m = clearance_m;
    p->tol_abs_m = 0.1;
    p->tol_rel = 1e-4;
    p->min_cut_gain_m = 0.01;
    p->max_passes = 64;
    p->bisect_iters = 20;
    p->max_points = SK_REFINE_DEFAULT_POINTS;
    p->max_flips = 8;
    p->max_flip_evals = 48;
    p->reference = 0;
}

double sk_path_length(const sk_vec2 *p, int n)
{
    double L = 0.0;
    int i;
    for (i = 0; i + 1 < n; i++) L += sk_v2_dist(p[i], p[i + 1]);
    return L;
}

/* ---- segment memo ------------------------------------------------------------------
   The same segment is often queried again: a corner-cutting pass repeats the tests of
   the corners the previous pass left alone, a flip candidate's local refinement
   repeats most of the current path's tests, and the flip searches of one round share
   most of their segments. The answer of sk_edge_index_segment_clear depends only on
   the two end points (in order) and the clearance, which is fixed for one sk_refine
   call, so a memo keyed by the exact bits of the four coordinates returns exactly
   what the index would (the output is bit-identical with and without it). Open
   addressing with linear probing; filled at most to 3/4 of its slots, then queries
   of new segments go to the index without being stored. A blocked segment also
   keeps the ring nearest to it within the clearance once a flip search asked. */
typedef struct segmemo {
    sk_vec2 *ab;                 /* 2 per slot: the segment's end points */
    unsigned char *st;           /* 0 empty, 1 clear, 2 blocked */
    int *ring;                   /* blocked: nearest ring within c (-1 none); not known
                                    yet: -3 - e with e the edge that blocked, or -2 */
    unsigned mask;               /* slots - 1 (slots a power of two); 0: no memo */
    int n, max;                  /* filled slots, fill cap */
    /* the same for sk_edge_index_point_free(p, c) of flip hull vertices (the two
       rounds of flips push out the same rings again): slots / 8 */
    sk_vec2 *pp;
    unsigned char *pst;          /* 0 empty, 1 free, 2 not */
    unsigned pmask;
    int pn, pmax;
} segmemo;

#define SK_HINTS 4                   /* blocking edges remembered */
#define SK_MEMO_MIN_SLOTS 64
#define SK_MEMO_MAX_SLOTS 4096

typedef struct rctx {
    sk_edge_index *ix;
    double c;
    long checks;                 /* queries made */
    long hits;                   /* of them answered by the memo */
    int hint[SK_HINTS], nhint, hnext;    /* the last blocking edges (clear_walk) */
    int fast;                    /* 0: reference mode, the plain scans (same output) */
    int blk;                     /* the edge that blocked the last query, -1 unknown */
    segmemo memo;
    sk_budget *bud;              /* the call's budget (the arena's), polled per corner */
} rctx;

static unsigned long long dbits(double v)
{
    unsigned long long u;
    memcpy(&u, &v, sizeof u);
    return u;
}

static int same_pt(sk_vec2 p, sk_vec2 q)
{
    return dbits(p.x) == dbits(q.x) && dbits(p.y) == dbits(q.y);
}

static unsigned seg_hash(sk_vec2 a, sk_vec2 b)
{
    /* four independent products (a short dependency chain); the high half keeps
       every input bit */
    unsigned long long h = dbits(a.x) * 0x9E3779B97F4A7C15ULL ^ dbits(a.y) * 0xC2B2AE3D27D4EB4FULL ^
                           dbits(b.x) * 0x165667B19E3779F9ULL ^ dbits(b.y) * 0x94D049BB133111EBULL;
    h ^= h >> 29;
    return (unsigned)(h >> 32);
}

/* Slot count for max_points cap: the largest power of two <= cap within
   [SK_MEMO_MIN_SLOTS, SK_MEMO_MAX_SLOTS] (37 bytes a slot and 17 per point slot,
   one for 8 slots: at most 40 bytes per point of cap, well inside the memory
   formula's allowance per waypoint). */
static unsigned memo_slots(int cap)
{
    unsigned s = SK_MEMO_MIN_SLOTS;
    while (s < SK_MEMO_MAX_SLOTS && (long)s * 2 <= (long)cap) s *= 2;
    return s;
}

/* Allocates the memo (slots a power of two). Returns 0, or -1 when the arena ran out. */
static int memo_init(segmemo *mm, sk_arena *a, unsigned slots)
{
    unsigned ps = slots / 8;
    mm->mask = 0; mm->n = 0; mm->max = 0;
    mm->pmask = 0; mm->pn = 0; mm->pmax = 0;
    mm->ab = SK_NEW(a, sk_vec2, 2 * (size_t)slots);
    mm->st = SK_NEW(a, unsigned char, slots);
    mm->ring = SK_NEW(a, int, slots);
    mm->pp = SK_NEW(a, sk_vec2, ps);
    mm->pst = SK_NEW(a, unsigned char, ps);
    if (!mm->ab || !mm->st || !mm->ring || !mm->pp || !mm->pst) return -1;
    memset(mm->st, 0, slots);
    memset(mm->pst, 0, ps);
    mm->mask = slots - 1;
    mm->max = (int)(slots / 4 * 3);
    mm->pmask = ps - 1;
    mm->pmax = (int)(ps / 4 * 3);
    return 0;
}

static int cell_of(const sk_edge_index *ix, double v, double o, int n)
{
    double f = (v - o) / ix->cell;
    if (!(f >= 0.0)) return 0;          /* also NaN */
    if (f >= (double)(n - 1)) return n - 1;
    return (int)f;
}

/* ---- the segment query with blocker hints ------------------------------------------
   clear_walk(r, a, b) answers what sk_edge_index_segment_clear(ix, a, b, c) answers and
   remembers the edge that blocked: sk_edge_index_segment_blocker tries the last
   SK_HINTS blocking edges first (the order in which edges are tried does not change
   the answer). A blocked query then usually costs one edge test: the obstacle that
   blocked the previous query (the bisection at one corner, the line-of-sight scan
   from one point) mostly blocks the next one too. */

/* geom.h's inline sk_seg_intersect, called with the coordinates one by one (see
   clear_at: vectors passed to a call that is not inlined are spilled and reloaded) */
static int seg_x8(double ax, double ay, double bx, double by, double cx, double cy,
                  double dx, double dy)
{
    return sk_seg_intersect(sk_v2(ax, ay), sk_v2(bx, by), sk_v2(cx, cy), sk_v2(dx, dy));
}

static int seg_x(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    return seg_x8(a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y);
}

static double seg_seg_d2(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)  /* sk_seg_seg_dist2 */
{
    if (seg_x(a, b, c, d)) return 0.0;
    return sk_seg_seg_dist2_apart(a, b, c, d);
}

static int clear_walk(rctx *r, sk_vec2 a, sk_vec2 b)
{
    int e = sk_edge_index_segment_blocker(r->ix, a, b, r->c, r->hint, r->nhint), k;
    if (e == -1) return 1;
    if (e >= 0) {
        r->blk = e;
        for (k = 0; k < r->nhint && r->hint[k] != e; k++) {}
        if (k == r->nhint) {            /* found by the walk: replaces the oldest hint */
            r->hint[r->hnext] = e;
            r->hnext = (r->hnext + 1) % SK_HINTS;
            if (r->nhint < SK_HINTS) r->nhint++;
        }
    }
    return 0;
}

static int clear_at4(rctx *r, double ax, double ay, double bx, double by, int *slot)
{
    segmemo *mm = &r->memo;
    unsigned h, probe;
    int v;
    sk_vec2 a = sk_v2(ax, ay), b = sk_v2(bx, by);
    r->checks++;
    *slot = -1;
    r->blk = -1;
    if (!r->fast) return sk_edge_index_segment_clear(r->ix, a, b, r->c);
    h = seg_hash(a, b) & mm->mask;
    /* at most max < slots slots are filled, so the probe meets an empty slot */
    for (probe = 0; probe <= mm->mask && mm->st[h] != 0; probe++) {
        if (same_pt(mm->ab[2 * h], a) && same_pt(mm->ab[2 * h + 1], b)) {
            r->hits++;
            *slot = (int)h;
            if (mm->ring[h] <= -3) r->blk = -3 - mm->ring[h];
            return mm->st[h] == 1;
        }
        h = (h + 1) & mm->mask;
    }
    v = clear_walk(r, a, b);
    if (mm->st[h] == 0 && mm->n < mm->max) {
        mm->ab[2 * h] = a;
        mm->ab[2 * h + 1] = b;
        mm->st[h] = v ? 1 : 2;
        mm->ring[h] = !v && r->blk >= 0 ? -3 - r->blk : -2;
        mm->n++;
        *slot = (int)h;
    }
    return v;
}

/* Clearance of [a, b] (with r->c); *slot gets the memo slot holding the answer, or
   -1 when it is not stored. (The coordinates go to clear_at4 one by one: a struct
   argument is spilled and reloaded whole there, a store-forwarding stall.) */
static int clear_at(rctx *r, sk_vec2 a, sk_vec2 b, int *slot)
{
    return clear_at4(r, a.x, a.y, b.x, b.y, slot);
}

/* sk_edge_index_point_free(ix, p, r->c), through the point memo (fast mode): the
   answer depends only on p and the clearance */
static int point_free(rctx *r, sk_vec2 p)
{
    segmemo *mm = &r->memo;
    unsigned h, probe;
    int v;
    r->checks++;
    if (!r->fast || mm->pmask == 0) return sk_edge_index_point_free(r->ix, p, r->c);
    h = seg_hash(p, p) & mm->pmask;
    /* at most pmax < slots slots are filled, so the probe meets an empty slot */
    for (probe = 0; probe <= mm->pmask && mm->pst[h] != 0; probe++) {
        if (same_pt(mm->pp[h], p)) { r->hits++; return mm->pst[h] == 1; }
        h = (h + 1) & mm->pmask;
    }
    v = sk_edge_index_point_free(r->ix, p, r->c);
    if (mm->pst[h] == 0 && mm->pn < mm->pmax) {
        mm->pp[h] = p;
        mm->pst[h] = v ? 1 : 2;
        mm->pn++;
    }
    return v;
}

static int clear(rctx *r, sk_vec2 a, sk_vec2 b)
{
    int slot;
    return clear_at(r, a, b, &slot);
}

/* Greedy line of sight: from the current point jump to the farthest later point
   that it sees with clearance. in[i] -> in[i+1] must be clear for every i (then the
   scan always ends). Writes at most n points to out, returns their count. */
static int los_reduce(rctx *r, const sk_vec2 *in, int n, sk_vec2 *out)
{
    int i = 0, m = 0;
    out[m++] = in[0];
    while (i < n - 1) {                 /* i strictly increases: at most n-1 rounds */
        int j = n - 1;
        while (j > i + 1 && !clear(r, in[i], in[j])) {
            j--;
            /* stopped: the caller drops the path (SKERRY_E_BUDGET) */
            if (sk_budget_poll(r->bud, "the refinement")) { out[m++] = in[n - 1]; return m; }
        }
        out[m++] = in[j];
        i = j;
    }
    return m;
}

/* One pass of corner cutting over in[0..n-1] into out (capacity cap). Returns the
   output count; *gain gets the length gained, *cuts the cuts made. */
static int cut_pass(rctx *r, const sk_refine_params *prm, const sk_vec2 *in, int n,
                    sk_vec2 *out, int cap, double *gain, int *cuts, int *saturated)
{
    int i, m = 0;
    double g_total = 0.0;
    out[m++] = in[0];
    for (i = 1; i < n - 1; i++) {
        sk_vec2 A = out[m - 1], B = in[i], C = in[i + 1];
        double lab = sk_v2_dist(A, B), lbc = sk_v2_dist(B, C);
        sk_vec2 uA, uC, P, Q;
        double g_unit, smax, s, lo, hi;
        int k, endP, endQ;
        if (sk_budget_poll(r->bud, "the refinement")) break;   /* the caller drops the path */
        if (lab <= SK_REFINE_DUP_M) continue;        /* B duplicates A: drop it */
        if (lbc <= SK_REFINE_DUP_M) { out[m++] = B; continue; }
        uA = sk_v2_scale(sk_v2_sub(A, B), 1.0 / lab);
        uC = sk_v2_scale(sk_v2_sub(C, B), 1.0 / lbc);
        /* symmetric cut by s: |PB| + |BQ| - |PQ| = s (2 - |uA - uC|) */
        g_unit = 2.0 - sk_v2_norm(sk_v2_sub(uA, uC));
        smax = lab < lbc ? lab : lbc;
        if (g_unit * smax < prm->min_cut_gain_m) { out[m++] = B; continue; }
        if (m + 2 + (n - 1 - i) > cap) { *saturated = 1; out[m++] = B; continue; }
        if (clear(r, sk_v2_add(B, sk_v2_scale(uA, smax)), sk_v2_add(B, sk_v2_scale(uC, smax)))) {
            s = smax;
        } else {
            lo = 0.0; hi = smax;
            for (k = 0; k < prm->bisect_iters; k++) {
                double mid = 0.5 * (lo + hi);
                if ((hi - lo) * g_unit < 0.25 * prm->min_cut_gain_m) break;
                if (clear(r, sk_v2_add(B, sk_v2_scale(uA, mid)), sk_v2_add(B, sk_v2_scale(uC, mid))))
                    lo = mid;
                else
                    hi = mid;
            }
            s = lo;
        }
        if (s * g_unit < prm->min_cut_gain_m) { out[m++] = B; continue; }
        endP = (s >= lab);
        endQ = (s >= lbc);
        P = endP ? A : sk_v2_add(B, sk_v2_scale(uA, s));
        Q = endQ ? C : sk_v2_add(B, sk_v2_scale(uC, s));
        g_total += lab + lbc - (endP ? 0.0 : lab - s) - (endQ ? 0.0 : lbc - s)
                   - sk_v2_dist(P, Q);
        (*cuts)++;
        if (!endP) out[m++] = P;
        if (!endQ) out[m++] = Q;
        /* endQ: Q is C, which the next corner (or the end) appends */
    }
    out[m++] = in[n - 1];
    *gain = g_total;
    return m;
}

/* Local refinement of b[0][0..m-1] in place (buffers swapped as needed): rounds of
   corner-cutting passes followed by a line-of-sight reduction, until a round's line
   of sight removes nothing (at most SK_REFINE_ROUNDS rounds). Returns the count.
   *passes and *cuts are incremented by the passes run and the cuts made, *conv says
   whether every round's cutting ended by the gain tolerance. */
static int local_refine(rctx *r, const sk_refine_params *prm, sk_vec2 **b, int m, int cap,
                        int *passes, int *cuts, int *sat, int *conv)
{
    int round, pass;
    sk_vec2 *t;
    *conv = 1;
    for (round = 0; round < SK_REFINE_ROUNDS; round++) {
        int m_cut, ok = 0;
        double L = sk_path_length(b[0], m);
        for (pass = 0; pass < prm->max_passes; pass++) {
            double gain = 0.0;
            int m2 = cut_pass(r, prm, b[0], m, b[1], cap, &gain, cuts, sat);
            t = b[0]; b[0] = b[1]; b[1] = t;
            m = m2;
            (*passes)++;
            L = sk_path_length(b[0], m);
            if (r->bud && r->bud->state != SK_BUDGET_RUNNING) return m;
            if (gain < prm->tol_abs_m || gain < prm->tol_rel * L) { ok = 1; break; }
        }
        if (!ok && prm->max_passes > 0) *conv = 0;
        if (m <= 2) break;
        m_cut = m;
        m = los_reduce(r, b[0], m, b[1]);
        t = b[0]; b[0] = b[1]; b[1] = t;
        if (m == m_cut || !ok) break;
    }
    return m;
}

/* ---- obstacle-side flips ----------------------------------------------------------
   Corner cutting and line of sight only shorten a path inside its homotopy class:
   a crude path that passes an island on the long side stays there. A flip takes an
   island the refined path touches (the ring nearest to a bend), the convex hull of
   its vertices pushed out by the clearance, and the two chains of the convex hull
   of that and two anchor points A, C of the path (the taut strings from A to C
   around the island on either side). A chain that meets another ring takes that
   ring into the hull too (up to SK_FLIP_RINGS rings). A clear chain replaces the
   path between A and C, the result is refined locally and kept if it is shorter. */

/* Ring of the map edge nearest to the segment [u, v] within dist_max, -1 if none (of
   edges equally near, the last one met in the scan). Scans the index cells of the
   segment's box. prune: skip the distance of edges that cannot be taken (same
   result, see below), with the threshold min(best so far, pcap); seed: an edge
   whose distance is pcap (-1: none) and squared distance seed_d2, *met = 1 if the
   scan met it. An edge registered in several cells is met once per cell; with
   prune its squared distance is computed once (seg_seg_d2 gives the same value for
   the same inputs): the seed's is known, and the last SK_RING_MEMO others are kept. */
static int ring_scan(const sk_edge_index *ix, double ux, double uy, double vx, double vy,
                     double dist_max, int prune, double pcap, int seed, double seed_d2,
                     int *met)
{
    sk_vec2 u = sk_v2(ux, uy), v = sk_v2(vx, vy);   /* one by one: see clear_at */
    int i0, i1, j0, j1, i, j, best = -1, ce[SK_RING_MEMO], nce = 0, k;
    double cd[SK_RING_MEMO];
    double bd = dist_max * dist_max, sbd = dist_max, reach, lx = v.x - u.x, ly = v.y - u.y;
    double ll = sqrt(lx * lx + ly * ly), ill = ll > 0.0 ? 1.0 / ll : 0.0, slack = 1e-6 + ix->eps;
    double sp = sbd < pcap ? sbd : pcap;        /* the prune threshold */
    double sx0 = u.x < v.x ? u.x : v.x, sx1 = u.x < v.x ? v.x : u.x;
    double sy0 = u.y < v.y ? u.y : v.y, sy1 = u.y < v.y ? v.y : u.y;
    i0 = cell_of(ix, (u.x < v.x ? u.x : v.x) - dist_max, ix->origin.x, ix->gx);
    i1 = cell_of(ix, (u.x > v.x ? u.x : v.x) + dist_max, ix->origin.x, ix->gx);
    j0 = cell_of(ix, (u.y < v.y ? u.y : v.y) - dist_max, ix->origin.y, ix->gy);
    j1 = cell_of(ix, (u.y > v.y ? u.y : v.y) + dist_max, ix->origin.y, ix->gy);
    if ((double)(i1 - i0 + 1) * (double)(j1 - j0 + 1) > SK_FLIP_MAX_CELLS) return -1;
    reach = dist_max + 0.7072 * ix->cell;      /* cell centre to its corners, and more */
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++) {
            int c = j * ix->gx + i, e;
            sk_vec2 cc = sk_v2(ix->origin.x + (i + 0.5) * ix->cell, ix->origin.y + (j + 0.5) * ix->cell);
            if (sk_seg_point_dist2(u, v, cc) > reach * reach) continue;  /* cell off the way */
            for (e = ix->cell_start[c]; e < ix->cell_start[c + 1]; e++) {
                int ed = ix->cell_edges[e], rg = ix->edge_ring[ed];
                double d2, gx, gy, lb;
                sk_vec2 p, q2;
                if (ed == seed) *met = 1;
                p = ix->map->v[ix->edge_a[ed]];
                q2 = ix->map->v[ix->edge_b[ed]];
                /* lower bounds of the edge's distance: the gap between the two boxes,
                   and the distance to the segment's line when both ends are on one
                   side. An edge certainly farther than the best so far would not be
                   taken (d2 <= bd fails) and is skipped (pcap: see nearest_ring):
                   slack (1e-6 m plus the index's registration slack) is far above the
                   rounding of d2 and of these bounds, so the result is the one
                   without the skip */
                gx = p.x < q2.x ? p.x : q2.x;
                gx = gx - sx1 > sx0 - (p.x < q2.x ? q2.x : p.x) ? gx - sx1 : sx0 - (p.x < q2.x ? q2.x : p.x);
                gy = p.y < q2.y ? p.y : q2.y;
                gy = gy - sy1 > sy0 - (p.y < q2.y ? q2.y : p.y) ? gy - sy1 : sy0 - (p.y < q2.y ? q2.y : p.y);
                lb = gx > gy ? gx : gy;
                /* the box gap alone already decides most skips (lb only grows) */
                if (prune && lb > sp + slack && ed != seed) continue;
                if (ll > 0.0) {
                    double dp = (lx * (p.y - u.y) - ly * (p.x - u.x)) * ill;
                    double dq = (lx * (q2.y - u.y) - ly * (q2.x - u.x)) * ill, dl;
                    if (dp > 0.0 && dq > 0.0) dl = dp < dq ? dp : dq;
                    else if (dp < 0.0 && dq < 0.0) dl = dp > dq ? -dp : -dq;
                    else dl = 0.0;
                    if (dl > lb) lb = dl;
                }
                if (prune && lb > sp + slack && ed != seed) continue;
                if (!prune) d2 = seg_seg_d2(u, v, p, q2);
                else if (ed == seed) d2 = seed_d2;
                else {
                    for (k = 0; k < nce && ce[k] != ed; k++) ;
                    if (k < nce) d2 = cd[k];
                    else {
                        d2 = seg_seg_d2(u, v, p, q2);
                        k = nce < SK_RING_MEMO ? nce++ : (int)(ed % SK_RING_MEMO);
                        ce[k] = ed; cd[k] = d2;
                    }
                }
                if (d2 <= bd) {
                    bd = d2; sbd = sqrt(bd); best = rg;
                    sp = sbd < pcap ? sbd : pcap;
                }
            }
        }
    return best;
}

/* ring_scan without a seed, or (prune, seed >= 0: the edge that blocked the segment)
   with the prune threshold capped at the seed's distance. The plain scan returns the
   ring of the last edge met that attains the smallest distance m over the edges met
   (m <= dist_max): bd never drops below m, so that edge is taken, and no later one
   is. If the scan meets the seed, m <= d(seed), so an edge farther than d(seed) plus
   the slack is not that edge and skipping it changes nothing (the seed itself is
   never skipped). If the scan did not meet the seed (not expected: an edge within
   dist_max of the segment lies in a cell the scan visits), it is redone without. */
static int nearest_ring(const sk_edge_index *ix, sk_vec2 u, sk_vec2 v, double dist_max,
                        int prune, int seed)
{
    int met = 0, b;
    if (prune && seed >= 0 && seed < ix->ne) {
        double d2 = seg_seg_d2(u, v, ix->map->v[ix->edge_a[seed]],
                                ix->map->v[ix->edge_b[seed]]);
        if (d2 <= dist_max * dist_max) {
            b = ring_scan(ix, u.x, u.y, v.x, v.y, dist_max, prune, sqrt(d2), seed, d2, &met);
            if (met) return b;
        }
    }
    return ring_scan(ix, u.x, u.y, v.x, v.y, dist_max, prune, dist_max, -1, 0.0, &met);
}

/* nearest_ring of the blocked segment [u, v] within the clearance, through the memo
   slot of its clearance answer (slot < 0: not stored) */
static int blocking_ring(rctx *r, sk_vec2 u, sk_vec2 v, int slot)
{
    int b;
    if (slot >= 0 && r->memo.ring[slot] >= -1) return r->memo.ring[slot];
    b = nearest_ring(r->ix, u, v, r->c, r->fast, r->fast ? r->blk : -1);
    if (slot >= 0) r->memo.ring[slot] = b;
    return b;
}

static double cross3(sk_vec2 o, sk_vec2 a, sk_vec2 b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

static int pt_less(const void *ctx, const void *pa, const void *pb)
{
    const sk_vec2 *a = (const sk_vec2 *)pa, *b = (const sk_vec2 *)pb;
    (void)ctx;
    return a->x < b->x || (a->x == b->x && a->y < b->y);
}

/* Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
   pt[0..n-1] is sorted and deduplicated in place (heapsort); out needs room for
   n + 1. Returns the vertex count (fewer than 3 when all points are collinear). */
static int convex_hull(sk_vec2 *pt, int n, sk_vec2 *out)
{
    int i, k = 0, lo, u;
    sk_heapsort(pt, n, sizeof *pt, pt_less, NULL);
    for (i = u = 0; i < n; i++)
        if (u == 0 || pt[i].x != pt[u - 1].x || pt[i].y != pt[u - 1].y) pt[u++] = pt[i];
    n = u;
    if (n < 3) { for (i = 0; i < n; i++) out[i] = pt[i]; return n; }
    for (i = 0; i < n; i++) {                       /* lower hull */
        while (k >= 2 && cross3(out[k - 2], out[k - 1], pt[i]) <= 0.0) k--;
        out[k++] = pt[i];
    }
    lo = k + 1;
    for (i = n - 2; i >= 0; i--) {                  /* upper hull */
        while (k >= lo && cross3(out[k - 2], out[k - 1], pt[i]) <= 0.0) k--;
        out[k++] = pt[i];
    }
    return k - 1;                                   /* the last point repeats the first */
}

/* Pushes the convex polygon h[0..n-1] (counter-clockwise) out by d: a mitre point
   per vertex, two where the polygon turns by more than 90 degrees, so every edge of
   the result lies at least d from the polygon. Writes at most 2n points. */
static int offset_hull(const sk_vec2 *h, int n, double d, sk_vec2 *out)
{
    int k, m = 0;
    for (k = 0; k < n; k++) {
        sk_vec2 a = h[(k + n - 1) % n], b = h[k], c = h[(k + 1) % n];
        sk_vec2 e1 = sk_v2_sub(b, a), e2 = sk_v2_sub(c, b), n1, n2, bis;
        double l1 = sk_v2_norm(e1), l2 = sk_v2_norm(e2), cs, lb;
        if (!(l1 > 0.0) || !(l2 > 0.0)) continue;
        n1 = sk_v2(e1.y / l1, -e1.x / l1);          /* outward normals (CCW polygon) */
        n2 = sk_v2(e2.y / l2, -e2.x / l2);
        cs = sk_v2_dot(n1, n2);
        if (cs >= 0.0) {
            out[m++] = sk_v2_add(b, sk_v2_scale(sk_v2_add(n1, n2), d / (1.0 + cs)));
            continue;
        }
        bis = sk_v2_add(n1, n2);
        lb = sk_v2_norm(bis);
        bis = lb > 1e-9 ? sk_v2_scale(bis, 1.0 / lb) : sk_v2_scale(e1, 1.0 / l1);
        out[m++] = sk_v2_add(b, sk_v2_scale(sk_v2_add(n1, bis), d / (1.0 + sk_v2_dot(n1, bis))));
        out[m++] = sk_v2_add(b, sk_v2_scale(sk_v2_add(bis, n2), d / (1.0 + sk_v2_dot(bis, n2))));
    }
    return m;
}

#define SK_FLIP_NODES 192            /* nodes of one flip search at most */
#define SK_FLIP_RINGS 12             /* rings in one flip search at most */
#define SK_FLIP_SEEDS 6              /* rings a start-to-goal search starts with */
#define SK_FLIP_ITERS (4 * SK_FLIP_NODES) /* open-set takes of one lazy A* run */

typedef struct flipctx {
    rctx *r;
    const sk_refine_params *prm;
    int cap;
    /* scratch */
    sk_vec2 *pts, *hull, *off;   /* ring hull work, 2*SK_FLIP_MAX_VERTS + 4 each */
    sk_vec2 *node;               /* search nodes: 0 = A, 1 = C, then hull vertices */
    sk_vec2 *nprev, *nnext;      /* a hull node's neighbours on its pushed-out hull */
    unsigned char *hullnode;     /* 1: node is a hull vertex (nprev/nnext valid) */
    sk_vec2 *hs;                 /* the rings' convex hulls (not pushed out), stored */
    int hs_n, hs_first[SK_FLIP_RINGS + 1], nhs;   /* hull k: hs[hs_first[k] ..] */
    int hs_kill[SK_FLIP_RINGS];  /* hull k: the edge that last put a segment out of it
                                    (through_hull, fast mode), 0 at the start */
    double *dist, *h;
    int *pred;
    double *key;                 /* open set: key[v] = dist + h of node v in it */
    int *heap, *hpos;            /* the open set's arrays (node indices, their places) */
    sk_iheap open;               /* the open set over them (src/heap.h) */
    int *closed, nclosed;        /* the nodes closed in this run, in closing order */
    int *cand_w;                 /* relaxation candidates (SK_FLIP_NODES) */
    unsigned char *done, *edge;  /* edge state: 0 unknown, 1 clear, 2 blocked, 3 not
                                    taut (enters a hull at a hull node: never on a
                                    shortest path), 4 taut, unchecked */
    sk_vec2 *cand[2];            /* candidate path buffers (cap each) */
    int evals;
} flipctx;

static int in_list(const int *v, int n, int x)
{
    int k;
    for (k = 0; k < n; k++) if (v[k] == x) return 1;
    return 0;
}

/* Adds the pushed-out convex hull of ring rg as nodes (those in water with the
   clearance). Returns 0, or -1 if the ring is too big or the nodes are full. */
static int add_ring_nodes(flipctx *f, int rg, int *nn)
{
    const sk_ring *R = &f->r->ix->map->ring[rg];
    double c = f->r->c, d = c + (c * 1e-4 > 1e-3 ? c * 1e-4 : 1e-3);
    int j, nh, no;
    if (R->kind != SKERRY_RING_LAND || R->n > SK_FLIP_MAX_VERTS) return -1;
    for (j = 0; j < R->n; j++) f->pts[j] = f->r->ix->map->v[R->first + j];
    nh = convex_hull(f->pts, R->n, f->hull);
    if (nh < 3) return -1;
    no = offset_hull(f->hull, nh, d, f->off);
    if (*nn + no > SK_FLIP_NODES) return -1;
    if (f->nhs < SK_FLIP_RINGS && f->hs_first[f->nhs] + nh <= 2 * SK_FLIP_MAX_VERTS) {
        for (j = 0; j < nh; j++) f->hs[f->hs_first[f->nhs] + j] = f->hull[j];
        f->hs_kill[f->nhs] = 0;
        f->nhs++;
        f->hs_first[f->nhs] = f->hs_first[f->nhs - 1] + nh;
    }
    for (j = 0; j < no; j++) {
        if (!point_free(f->r, f->off[j])) continue;
        f->node[*nn] = f->off[j];
        f->nprev[*nn] = f->off[(j + no - 1) % no];
        f->nnext[*nn] = f->off[(j + 1) % no];
        f->hullnode[*nn] = 1;
        (*nn)++;
    }
    return 0;
}

/* 1 if the segment [a, b] passes through the interior of one of the stored ring
   hulls (then it cannot keep the clearance: a cheap test before the index query).
   Hull k clips the segment's parameter interval [t0, t1] = [0, 1] by the inner side
   (num + t den > 0) of each of its edges and counts when more than 1e-9 is left.
   The result for a hull does not depend on the order of its edges: t0 only grows
   and t1 only shrinks, except that den = 0 with num <= 0 sets t1 = -1 < 0 <= t0;
   once t0 >= t1 (the early exit) the hull is out whatever comes. An edge with
   num <= 0 and (den <= 0 or -num >= den) alone puts the hull out: den > 0 gives
   the quotient -num / den >= 1 (exactly, so also rounded), t0 >= 1 >= t1; den < 0
   gives -num / den <= 0, t1 <= 0 <= t0. So the fast mode first tries, with the same
   arithmetic, the edge of each hull that last put a segment out this way: if it
   puts this one out too, the hull is out, as the full loop would find. */
static int through_hull(flipctx *f, sk_vec2 a, sk_vec2 b)
{
    int k, j;
    sk_vec2 d = sk_v2_sub(b, a);
    for (k = 0; k < f->nhs; k++) {
        const sk_vec2 *h = f->hs + f->hs_first[k];
        int n = f->hs_first[k + 1] - f->hs_first[k];
        double t0 = 0.0, t1 = 1.0;
        if (f->r->fast) {
            int jk = f->hs_kill[k];
            sk_vec2 e = sk_v2_sub(h[jk + 1 < n ? jk + 1 : 0], h[jk]);
            double num = sk_v2_cross(e, sk_v2_sub(a, h[jk])), den = sk_v2_cross(e, d);
            if (num <= 0.0 && (den <= 0.0 || -num >= den)) continue;
        }
        for (j = 0; j < n && t0 < t1; j++) {
            /* inside: cross(h[j+1] - h[j], p - h[j]) > 0 (counter-clockwise hull) */
            sk_vec2 e = sk_v2_sub(h[j + 1 < n ? j + 1 : 0], h[j]);
            double num = sk_v2_cross(e, sk_v2_sub(a, h[j])), den = sk_v2_cross(e, d);
            if (num <= 0.0 && (den <= 0.0 || -num >= den) && f->r->fast) {
                f->hs_kill[k] = j;          /* out (see above) */
                t1 = -1.0;
                break;
            }
            if (den == 0.0) { if (num <= 0.0) t1 = -1.0; continue; }
            if (den > 0.0) { double t = -num / den; if (t > t0) t0 = t; }
            else { double t = -num / den; if (t < t1) t1 = t; }
        }
        if (t1 - t0 > 1e-9) return 1;
    }
    return 0;
}

/* 1 unless the line from w through hull node u enters u's hull at u */
static int taut_at(const flipctx *f, int u, int w)
{
    double s1, s2;
    if (!f->hullnode[u]) return 1;
    s1 = cross3(f->node[w], f->node[u], f->nprev[u]);
    s2 = cross3(f->node[w], f->node[u], f->nnext[u]);
    return !((s1 < 0.0 && s2 > 0.0) || (s1 > 0.0 && s2 < 0.0));
}

/* Edge state of (u, w) with an unknown taut test (state 0) resolved to 3 or 4,
   stored symmetrically. The taut test depends only on the two nodes (their points
   and hull neighbours), so it gives the same state whenever it is made: the fast
   mode makes it only where the state decides something (a relaxation or a
   re-parent candidate that would win), the reference mode at the first relaxation
   of the pair. Every decision is the same. */
static unsigned char edge_taut(flipctx *f, int u, int w)
{
    unsigned char *e = &f->edge[u * SK_FLIP_NODES + w];
    if (*e == 0) {
        *e = (taut_at(f, u, w) && taut_at(f, w, u)) ? 4 : 3;
        f->edge[w * SK_FLIP_NODES + u] = *e;
    }
    return *e;
}

/* The open set of a flip search: a binary heap of the nodes whose key dist + h is
   below 1e300, ordered by (key, node index). That order is strict and total, so the
   top is exactly the node a linear scan for the smallest key (the lowest index among
   equal keys) would take. At most SK_FLIP_NODES entries, one per node. */
static int open_less(const void *ctx, int a, int b)
{
    const double *key = ((const flipctx *)ctx)->key;
    return key[a] < key[b] || (key[a] == key[b] && a < b);
}

/* v's dist changed: its key becomes dist + h (inserted, moved, or removed when it is
   not below 1e300: the linear scan never takes such a node) */
static void open_set(flipctx *f, int v)
{
    double k = f->dist[v] + f->h[v];
    if (!(k < 1e300)) { sk_iheap_remove(&f->open, v); return; }
    f->key[v] = k;
    sk_iheap_update(&f->open, v);
}

/* Shortest path from node 0 (A) to node 1 (C) over straight segments between the
   nodes that keep the clearance: lazy A* (heuristic: straight to C). Segments are
   assumed clear until a node is taken from the open set; then the segment to its
   parent is checked, and if it is blocked the node gets the best other closed parent
   and goes back to the open set. The ring nearest to a blocked segment joins the
   search (its hull nodes are added); the search then restarts, the segment checks
   kept. Segments that are not taut at a hull node are never used. Returns the node
   count of the path (written to out from A to C), 0 if none was found. */
static int flip_search(flipctx *f, int *rings, int nr, int nn, sk_vec2 *out, int outcap)
{
    int run, it, v, w, hn = 0;
    for (run = 0; run <= SK_FLIP_RINGS; run++) {
        int added = 0, found = 0;
        for (; hn < nn; hn++) f->h[hn] = sk_v2_dist(f->node[hn], f->node[1]);
        for (v = 0; v < nn; v++) {
            f->dist[v] = 1e300; f->pred[v] = -1; f->done[v] = 0;
        }
        sk_iheap_init(&f->open, f->heap, f->hpos, nn, open_less, f);
        f->nclosed = 0;
        f->dist[0] = 0.0;
        open_set(f, 0);
        for (it = 0; it < SK_FLIP_ITERS; it++) {
            double bd;
            int u, pu, nn_run = hn;
            /* the open node with the smallest dist + h (the lowest index among equal
               ones); the heap holds exactly the open nodes below 1e300 */
            if (f->r->fast) {
                if (f->open.n == 0) break;
                u = f->open.heap[0];
            } else {                    /* reference: the linear scan itself */
                double bk = 1e300;
                for (u = -1, v = 0; v < nn_run; v++)
                    if (!f->done[v] && f->dist[v] + f->h[v] < bk) { bk = f->dist[v] + f->h[v]; u = v; }
                if (u < 0) break;
            }
            pu = f->pred[u];
            if (pu >= 0 && f->edge[pu * SK_FLIP_NODES + u] != 1) {
                int inside = through_hull(f, f->node[pu], f->node[u]);
                int slot = -1;
                int ok = !inside && clear_at(f->r, f->node[pu], f->node[u], &slot);
                f->edge[pu * SK_FLIP_NODES + u] = f->edge[u * SK_FLIP_NODES + pu] = ok ? 1 : 2;
                if (!ok && !inside) {           /* inside: a ring of the search */
                    int b = blocking_ring(f->r, f->node[pu], f->node[u], slot);
                    if (b >= 0 && nr < SK_FLIP_RINGS && !in_list(rings, nr, b)) {
                        rings[nr++] = b;
                        if (add_ring_nodes(f, b, &nn) == 0) added = 1;
                    }
                }
                if (!ok) {
                    /* the best other closed parent (its segment checked when u is
                       taken again) */
                    double best = 1e300;
                    int bp = -1, q;
                    const unsigned char *erow = f->edge + u * SK_FLIP_NODES;
                    /* the smallest dist[v] + |vu| over the closed v, the lowest v among
                       equal ones (what a scan in index order keeping the first strict
                       minimum gives); the closed list is in closing order, hence the
                       explicit tie rule. dist[v] + a length >= dist[v] (rounding is
                       monotone): no need for the length when that cannot win. Nor
                       when |vu|^2 > g^2, g = (best - dist[v]) + 1e-12 best (rounded;
                       best < 1e300): then the rounded sqrt exceeds (best - dist[v]
                       + 1e-12 best)(1 - 5u), u = 2^-53, and the rounded sum exceeds
                       best by about 1e-12 best, so v would be neither better nor
                       equal (g^2 overflowing to inf never skips) */
                    const int ncl = f->r->fast ? f->nclosed : 0, *cl = f->closed;
                    const double *dist = f->dist;
                    const sk_vec2 *node = f->node, nu = f->node[u];
                    for (q = 0; q < ncl; q++) {
                        unsigned char e;
                        double nd, d2, dvv;
                        sk_vec2 dv;
                        v = cl[q];
                        e = erow[v];    /* = edge[v][u]: every write is symmetric */
                        if (e == 2 || e == 3) continue;
                        dvv = dist[v];
                        if (dvv > best || (dvv == best && v > bp)) continue;
                        dv = sk_v2_sub(node[v], nu);
                        d2 = dv.x * dv.x + dv.y * dv.y;     /* as in sk_v2_dist */
                        if (best < 1e300) {
                            double g = (best - dvv) + 1e-12 * best;
                            if (d2 > g * g) continue;
                        }
                        if (e == 0 && edge_taut(f, u, v) == 3) continue;
                        nd = dvv + sqrt(d2);
                        if (nd < best || (nd == best && v < bp)) { best = nd; bp = v; }
                    }
                    for (v = 0; v < nn_run && !f->r->fast; v++) {   /* reference */
                        unsigned char e;
                        double nd;
                        if (!f->done[v]) continue;
                        e = f->edge[v * SK_FLIP_NODES + u];
                        if (e == 2 || e == 3) continue;
                        nd = f->dist[v] + sk_v2_dist(f->node[v], f->node[u]);
                        if (nd < best) { best = nd; bp = v; }
                    }
                    f->dist[u] = best; f->pred[u] = bp;
                    open_set(f, u);
                    continue;
                }
            }
            f->done[u] = 1;
            f->closed[f->nclosed++] = u;    /* each node closes once a run */
            sk_iheap_remove(&f->open, u);
            if (u == 1) { found = 1; break; }
            bd = f->dist[u];
            {
                unsigned char *erow = f->edge + u * SK_FLIP_NODES;
                const unsigned char *done = f->done;
                double *dist = f->dist;
                const int fast = f->r->fast;
                int *cand = f->cand_w, nc = 0, k;
                if (fast) {
                    /* the nodes a relaxation from u could improve, gathered without
                       branches (open, edge neither blocked nor known slack, and
                       bd < dist[w]: as above, bd >= dist[w] cannot win); nothing
                       below changes done, dist or the edge state of another of them */
                    for (w = 0; w < nn_run; w++) {
                        unsigned char e = erow[w];
                        cand[nc] = w;
                        nc += (done[w] == 0) & (e != 2) & (e != 3) & (bd < dist[w]);
                    }
                } else {
                    for (w = 0; w < nn_run; w++) {          /* reference */
                        unsigned char e = erow[w];
                        if (done[w] || e == 2 || e == 3) continue;
                        cand[nc++] = w;
                    }
                }
                for (k = 0; k < nc; k++) {
                    double nd;
                    w = cand[k];
                    /* fast: the taut test only for a relaxation that wins */
                    if (erow[w] == 0 && edge_taut(f, u, w) == 3) continue;
                    nd = bd + sk_v2_dist(f->node[u], f->node[w]);
                    if (nd < dist[w]) { dist[w] = nd; f->pred[w] = u; open_set(f, w); }
                }
            }
        }
        if (found && !added) {
            int cnt = 0, k;
            for (v = 1; v >= 0 && cnt <= nn; v = f->pred[v]) cnt++;
            if (cnt > outcap || cnt > nn) return 0;
            for (v = 1, k = cnt - 1; v >= 0; v = f->pred[v]) out[k--] = f->node[v];
            return cnt;
        }
        if (!added) return 0;
    }
    return 0;
}

/* One flip search between the anchors P[ia] and P[ib] (ia < ib) over the path
   between them and the hulls of rings[0..nr-1] (and the rings found to block the
   way). If the path found is shorter than L - tol, it replaces P[ia..ib], the result
   is refined locally into f->cand[0] and its count returned when it is still shorter
   than L - tol. Returns 0 when nothing shorter was found, -1 when the search could
   not be set up (too many path points between the anchors). */
static int flip_between(flipctx *f, const sk_vec2 *P, int m, int ia, int ib, int *rings,
                        int nr, double L, double tol, int *passes, int *cuts, int *sat)
{
    int nn = 2, nc, cnt, k, conv, prev, nr2 = 0;
    sk_vec2 *q = f->cand[0];
    if (ib - ia + 1 > SK_FLIP_NODES / 2 || ia + (m - ib) + SK_FLIP_NODES > f->cap) return -1;
    for (k = 0; k < SK_FLIP_NODES * SK_FLIP_NODES; k++) f->edge[k] = 0;
    f->nhs = 0; f->hs_first[0] = 0;
    /* nodes: A, C, the path between them (its segments are clear), the rings */
    f->node[0] = P[ia];
    f->node[1] = P[ib];
    f->hullnode[0] = f->hullnode[1] = 0;
    prev = 0;
    for (k = ia + 1; k < ib; k++) {
        f->node[nn] = P[k];
        f->hullnode[nn] = 0;
        f->edge[prev * SK_FLIP_NODES + nn] = f->edge[nn * SK_FLIP_NODES + prev] = 1;
        prev = nn++;
    }
    f->edge[prev * SK_FLIP_NODES + 1] = f->edge[1 * SK_FLIP_NODES + prev] = 1;
    for (k = 0; k < nr; k++)
        if (add_ring_nodes(f, rings[k], &nn) == 0) rings[nr2++] = rings[k];
    if (nr2 == 0) return 0;
    nc = flip_search(f, rings, nr2, nn, q + ia, f->cap - ia - (m - ib));
    if (nc < 2) return 0;
    for (k = 0; k < ia; k++) q[k] = P[k];
    cnt = ia + nc;                               /* q[ia] = A ... q[cnt-1] = C */
    for (k = ib + 1; k < m; k++) q[cnt++] = P[k];
    /* the search graph holds the current path, so the result is never longer; a
       result that does not gain the tolerance keeps the path's homotopy class (or
       gains too little to matter) */
    if (!(sk_path_length(q, cnt) < L - tol) || f->evals <= 0) return 0;
    f->evals--;
    cnt = local_refine(f->r, f->prm, f->cand, cnt, f->cap, passes, cuts, sat, &conv);
    return sk_path_length(f->cand[0], cnt) < L - tol ? cnt : 0;
}

/* One round of flips on b[0][0..m-1]: a search from start to goal seeded with the
   land rings nearest to the bends; if the path is too long for one search, a search
   around each bend's ring between the bend's neighbours. The first candidate that
   is shorter by more than the tolerance replaces the path (in b[0]); returns the
   new count (*flipped = 1), else m. */
static int flip_round(flipctx *f, sk_vec2 **b, int m, int *flipped, int *passes, int *cuts,
                      int *sat)
{
    double L = sk_path_length(b[0], m), tol;
    int i, k, seeds[SK_FLIP_RINGS], ns = 0, rings[SK_FLIP_RINGS], cnt;
    tol = f->prm->tol_abs_m > f->prm->tol_rel * L ? f->prm->tol_abs_m : f->prm->tol_rel * L;
    *flipped = 0;
    for (i = 1; i + 1 < m && ns < SK_FLIP_SEEDS; i++) {
        int ring = nearest_ring(f->r->ix, b[0][i], b[0][i], 1.5 * f->r->c + 1.0, f->r->fast, -1);
        if (ring < 0 || f->r->ix->map->ring[ring].kind != SKERRY_RING_LAND) continue;
        if (!in_list(seeds, ns, ring)) seeds[ns++] = ring;
    }
    if (ns == 0) return m;
    for (k = 0; k < ns; k++) rings[k] = seeds[k];
    cnt = flip_between(f, b[0], m, 0, m - 1, rings, ns, L, tol, passes, cuts, sat);
    if (cnt < 0) {
        for (i = 1; i + 1 < m && f->evals > 0; i++) {
            rings[0] = nearest_ring(f->r->ix, b[0][i], b[0][i], 1.5 * f->r->c + 1.0, f->r->fast, -1);
            if (rings[0] < 0) continue;
            cnt = flip_between(f, b[0], m, i - 1, i + 1, rings, 1, L, tol, passes, cuts, sat);
            if (cnt > 0) break;
        }
    }
    if (cnt > 0) {
        sk_vec2 *t = b[0];
        b[0] = f->cand[0]; f->cand[0] = t;
        *flipped = 1;
        return cnt;
    }
    return m;
}

skerry_status sk_refine(const sk_vec2 *path, int n, sk_edge_index *ix,
                        const sk_refine_params *prm, sk_arena *a, sk_refine_result *out)
{
    rctx r;
    sk_vec2 *b[2], *t;
    size_t mark;
    int cap, i, m, conv;
    if (!out) return SKERRY_E_ARG;
    out->pt = NULL; out->n = 0;
    out->length_in_m = out->length_los_m = out->length_m = 0.0;
    out->n_los = 0; out->passes = 0; out->cuts = 0; out->checks = 0;
    out->converged = 0; out->saturated = 0; out->flips = 0;
    out->memo_hits = 0;
    if (!path || !ix || !prm || !a || n < 2) return SKERRY_E_ARG;
    if (!sk_finite(prm->clearance_m) || prm->clearance_m < 0.0 || !sk_finite(prm->tol_abs_m) ||
        prm->tol_abs_m < 0.0 || !sk_finite(prm->tol_rel) || prm->tol_rel < 0.0 ||
        !sk_finite(prm->min_cut_gain_m) || prm->min_cut_gain_m <= 0.0 ||
        prm->max_passes < 0 || prm->bisect_iters < 0 || prm->bisect_iters > 200 ||
        prm->max_flips < 0 || prm->max_flip_evals < 0)
        return SKERRY_E_ARG;
    cap = prm->max_points > 0 ? prm->max_points : SK_REFINE_DEFAULT_POINTS;
    if (cap < 2) return SKERRY_E_ARG;
    if (n > cap) return SKERRY_E_CAPACITY;
    for (i = 0; i < n; i++)
        if (!sk_finite(path[i].x) || !sk_finite(path[i].y)) return SKERRY_E_ARG;
    r.ix = ix; r.c = prm->clearance_m; r.checks = 0; r.hits = 0;
    r.memo.mask = 0; r.memo.pmask = 0;
    r.nhint = r.hnext = 0;
    r.blk = -1;
    r.fast = !prm->reference;
    r.bud = a->budget;

    b[0] = SK_NEW(a, sk_vec2, cap);
    b[1] = SK_NEW(a, sk_vec2, cap);
    if (!b[0] || !b[1]) return SKERRY_E_NOMEM;
    /* the memo and the flip scratch come after the kept buffers; they are released
       at the end (the kept path may sit in a candidate buffer: copied back to b[1]
       first) */
    mark = sk_arena_mark(a);
    if (!prm->reference && memo_init(&r.memo, a, memo_slots(cap)) != 0) return SKERRY_E_NOMEM;

    /* drop consecutive duplicates, check the input keeps the clearance */
    m = 0;
    b[0][m++] = path[0];
    for (i = 1; i < n; i++) {
        if (sk_v2_dist(path[i], b[0][m - 1]) <= SK_REFINE_DUP_M) continue;
        if (!clear(&r, b[0][m - 1], path[i])) { out->checks = r.checks; out->memo_hits = r.hits; return SKERRY_E_ARG; }
        b[0][m++] = path[i];
    }
    if (m < 2) {                       /* start == goal */
        b[0][m++] = path[n - 1];
    }
    out->length_in_m = sk_path_length(b[0], m);

    m = los_reduce(&r, b[0], m, b[1]);
    t = b[0]; b[0] = b[1]; b[1] = t;
    out->n_los = m;
    out->length_los_m = sk_path_length(b[0], m);

    m = local_refine(&r, prm, b, m, cap, &out->passes, &out->cuts, &out->saturated, &conv);
    out->converged = conv;
    if (r.bud && r.bud->state != SK_BUDGET_RUNNING) { sk_arena_reset(a, mark); return SKERRY_E_BUDGET; }

    if (prm->max_flips > 0 && m > 2) {
        flipctx f;
        int round, flipped = 0;
        f.r = &r; f.prm = prm; f.cap = cap; f.evals = prm->max_flip_evals;
        f.pts = SK_NEW(a, sk_vec2, 2 * SK_FLIP_MAX_VERTS + 4);
        f.hull = SK_NEW(a, sk_vec2, 2 * SK_FLIP_MAX_VERTS + 4);
        f.off = SK_NEW(a, sk_vec2, 2 * SK_FLIP_MAX_VERTS + 4);
        f.node = SK_NEW(a, sk_vec2, SK_FLIP_NODES);
        f.dist = SK_NEW(a, double, SK_FLIP_NODES);
        f.h = SK_NEW(a, double, SK_FLIP_NODES);
        f.nprev = SK_NEW(a, sk_vec2, SK_FLIP_NODES);
        f.nnext = SK_NEW(a, sk_vec2, SK_FLIP_NODES);
        f.hullnode = SK_NEW(a, unsigned char, SK_FLIP_NODES);
        f.hs = SK_NEW(a, sk_vec2, 2 * SK_FLIP_MAX_VERTS);
        f.pred = SK_NEW(a, int, SK_FLIP_NODES);
        f.key = SK_NEW(a, double, SK_FLIP_NODES);
        f.heap = SK_NEW(a, int, SK_FLIP_NODES);
        f.hpos = SK_NEW(a, int, SK_FLIP_NODES);
        f.closed = SK_NEW(a, int, SK_FLIP_NODES);
        f.cand_w = SK_NEW(a, int, SK_FLIP_NODES);
        f.done = SK_NEW(a, unsigned char, SK_FLIP_NODES);
        f.edge = SK_NEW(a, unsigned char, SK_FLIP_NODES * SK_FLIP_NODES);
        f.cand[0] = SK_NEW(a, sk_vec2, cap);
        f.cand[1] = b[1];
        if (!f.pts || !f.hull || !f.off || !f.node || !f.dist || !f.pred || !f.done ||
            !f.edge || !f.cand[0] || !f.h || !f.nprev || !f.nnext || !f.hullnode || !f.hs ||
            !f.key || !f.heap || !f.hpos || !f.closed || !f.cand_w)
            return SKERRY_E_NOMEM;
        {
            sk_vec2 *own0 = b[0], *own1 = b[1];
            for (round = 0; round < prm->max_flips; round++) {
                int c2 = 0, p2 = 0, s2 = 0;
                if (sk_budget_check(r.bud, "the refinement")) break;
                m = flip_round(&f, b, m, &flipped, &p2, &c2, &s2);
                if (!flipped) break;
                out->flips++;
                out->cuts += c2;
                if (m <= 2) break;
            }
            /* the result back into one of the two buffers allocated before mark */
            if (b[0] != own0 && b[0] != own1) {
                for (i = 0; i < m; i++) own1[i] = b[0][i];
                b[0] = own1;
            }
        }
    }
    if (r.bud && r.bud->state != SK_BUDGET_RUNNING) { sk_arena_reset(a, mark); return SKERRY_E_BUDGET; }
    sk_arena_reset(a, mark);
    out->pt = b[0];
    out->n = m;
    out->length_m = sk_path_length(b[0], m);
    out->checks = r.checks;
    out->memo_hits = r.hits;
    if (!out->converged && prm->max_passes > 0) return SKERRY_E_INTERNAL;
    if (prm->max_passes == 0) out->converged = 1;
    return SKERRY_OK;
}
