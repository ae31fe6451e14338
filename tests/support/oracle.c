/* SPDX-License-Identifier: BSD-3-Clause */
/* Exact shortest path with clearance: tangent visibility graph + Dijkstra. See
   oracle.h. Own primitives on purpose: it must not share code with what it checks. */
#include "oracle.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define OR_PI 3.14159265358979323846
#define OR_TOL 1e-6                 /* clearance tolerance, m */
#define OR_ANG_TOL 1e-9
#define OR_ARC_STEP (0.25 * OR_PI / 180.0)

typedef struct or_circ {
    sk_vec2 v;          /* vertex */
    sk_vec2 n1, n2;     /* water normals at the wedge start and end */
    double wedge;       /* wedge angle, rad, in (0, pi) */
    int sgn;            /* +1: wedge runs counter-clockwise from n1 in the x-y plane */
    int nsamp;          /* samples 0..nsamp at angle j*wedge/nsamp */
    int *pref;          /* pref[j] = blocked samples among 0..j-1 (nsamp+2 entries) */
} or_circ;

typedef struct or_node { sk_vec2 p; int circ; double ang; } or_node;
typedef struct or_edge { int a, b; double w; int arc; } or_edge;

struct sk_oracle {
    const sk_map *m;
    double c;
    /* edges */
    int ne; sk_vec2 *ea, *eb;
    /* grid */
    double cs; sk_vec2 org; int gx, gy;
    int *cstart, *cedge;
    unsigned *cstamp, *estamp, cur;
    /* circles */
    int nc; or_circ *circ;
    /* static graph */
    int nn, capn; or_node *node;
    int nedge, cape; or_edge *edge;
    int ntan;
};

/* ---- primitives ----------------------------------------------------------- */
static double dot2(sk_vec2 a, sk_vec2 b) { return a.x * b.x + a.y * b.y; }
static double cross2(sk_vec2 a, sk_vec2 b) { return a.x * b.y - a.y * b.x; }
static sk_vec2 sub2(sk_vec2 a, sk_vec2 b) { sk_vec2 r; r.x = a.x - b.x; r.y = a.y - b.y; return r; }
static sk_vec2 add2(sk_vec2 a, sk_vec2 b) { sk_vec2 r; r.x = a.x + b.x; r.y = a.y + b.y; return r; }
static sk_vec2 mul2(sk_vec2 a, double s) { sk_vec2 r; r.x = a.x * s; r.y = a.y * s; return r; }
static double len2(sk_vec2 a) { return sqrt(a.x * a.x + a.y * a.y); }
static sk_vec2 rot2(sk_vec2 a, double ang)
{
    double c = cos(ang), s = sin(ang);
    sk_vec2 r; r.x = a.x * c - a.y * s; r.y = a.x * s + a.y * c; return r;
}

static double pseg2(sk_vec2 a, sk_vec2 b, sk_vec2 p)
{
    sk_vec2 ab = sub2(b, a), ap = sub2(p, a);
    double L = dot2(ab, ab), t;
    if (L <= 0.0) return dot2(ap, ap);
    t = dot2(ap, ab) / L;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    ap = sub2(p, add2(a, mul2(ab, t)));
    return dot2(ap, ap);
}

static double segseg2(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    double o1 = cross2(sub2(b, a), sub2(c, a)), o2 = cross2(sub2(b, a), sub2(d, a));
    double o3 = cross2(sub2(d, c), sub2(a, c)), o4 = cross2(sub2(d, c), sub2(b, c));
    double r, t;
    if (((o1 < 0 && o2 > 0) || (o1 > 0 && o2 < 0)) && ((o3 < 0 && o4 > 0) || (o3 > 0 && o4 < 0)))
        return 0.0;
    r = pseg2(a, b, c);
    t = pseg2(a, b, d); if (t < r) r = t;
    t = pseg2(c, d, a); if (t < r) r = t;
    t = pseg2(c, d, b); if (t < r) r = t;
    return r;
}

/* ---- brute force helpers ---------------------------------------------------- */
double sk_oracle_point_clearance(const sk_map *m, sk_vec2 q)
{
    double best = 1e300;
    int k, j;
    for (k = 0; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        /* skip a ring whose bounding box is farther than the best so far */
        double bx = q.x < r->bmin.x ? r->bmin.x - q.x : (q.x > r->bmax.x ? q.x - r->bmax.x : 0.0);
        double by = q.y < r->bmin.y ? r->bmin.y - q.y : (q.y > r->bmax.y ? q.y - r->bmax.y : 0.0);
        if (bx * bx + by * by > best) continue;
        for (j = 0; j < r->n; j++) {
            double d = pseg2(m->v[r->first + j], m->v[r->first + (j + 1) % r->n], q);
            if (d < best) best = d;
        }
    }
    return sqrt(best);
}

double sk_oracle_polyline_clearance(const sk_map *m, const sk_vec2 *p, int n)
{
    double best = 1e300;
    int i, k, j;
    if (n == 1) return sk_oracle_point_clearance(m, p[0]);
    for (i = 0; i + 1 < n; i++)
        for (k = 0; k < m->nring; k++) {
            const sk_ring *r = &m->ring[k];
            for (j = 0; j < r->n; j++) {
                double d = segseg2(p[i], p[i + 1], m->v[r->first + j],
                                   m->v[r->first + (j + 1) % r->n]);
                if (d < best) best = d;
            }
        }
    return sqrt(best);
}

int sk_oracle_in_water(const sk_map *m, sk_vec2 q)
{
    int k, j, cnt = 0;
    for (k = 0; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        /* a ray at height q.y crosses no edge of a ring entirely above or below it */
        if (q.y < r->bmin.y || q.y >= r->bmax.y) continue;
        for (j = 0; j < r->n; j++) {
            sk_vec2 a = m->v[r->first + j], b = m->v[r->first + (j + 1) % r->n];
            if ((a.y > q.y) != (b.y > q.y)) {
                double x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if (x > q.x) cnt++;
            }
        }
    }
    return cnt & 1;   /* boundary 1, + land 1 each, + holes 1 each */
}

/* ---- grid ----------------------------------------------------------------- */
static int cell_xy(const sk_oracle *o, sk_vec2 p, int *ix, int *iy)
{
    double fx = (p.x - o->org.x) / o->cs, fy = (p.y - o->org.y) / o->cs;
    if (!(fx >= 0.0) || !(fy >= 0.0) || fx >= o->gx || fy >= o->gy) return 0;
    *ix = (int)fx; *iy = (int)fy;
    return 1;
}

static unsigned bump(sk_oracle *o)
{
    o->cur++;
    if (o->cur == 0) {
        memset(o->cstamp, 0, sizeof(unsigned) * (size_t)o->gx * (size_t)o->gy);
        memset(o->estamp, 0, sizeof(unsigned) * (size_t)o->ne);
        o->cur = 1;
    }
    return o->cur;
}

/* 1 if [a,b] keeps thr from every edge. */
static int seg_free(sk_oracle *o, sk_vec2 a, sk_vec2 b, double thr)
{
    double L = len2(sub2(b, a)), thr2 = thr * thr;
    int steps = (int)ceil(L / (0.25 * o->cs)), k, dx, dy;
    unsigned st = bump(o);
    if (steps < 1) steps = 1;
    for (k = 0; k <= steps; k++) {
        sk_vec2 p = add2(a, mul2(sub2(b, a), (double)k / steps));
        int cx, cy;
        double fx = (p.x - o->org.x) / o->cs, fy = (p.y - o->org.y) / o->cs;
        cx = (int)floor(fx); cy = (int)floor(fy);
        for (dy = -1; dy <= 1; dy++)
            for (dx = -1; dx <= 1; dx++) {
                int X = cx + dx, Y = cy + dy, c, q;
                if (X < 0 || Y < 0 || X >= o->gx || Y >= o->gy) continue;
                c = Y * o->gx + X;
                if (o->cstamp[c] == st) continue;
                o->cstamp[c] = st;
                for (q = o->cstart[c]; q < o->cstart[c + 1]; q++) {
                    int e = o->cedge[q];
                    if (o->estamp[e] == st) continue;
                    o->estamp[e] = st;
                    if (segseg2(a, b, o->ea[e], o->eb[e]) < thr2) return 0;
                }
            }
    }
    return 1;
}

static int pt_free(sk_oracle *o, sk_vec2 p, double thr)
{
    int cx, cy, dx, dy, q;
    double thr2 = thr * thr;
    if (!cell_xy(o, p, &cx, &cy)) return 1;   /* outside the grid: far from every edge */
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            int X = cx + dx, Y = cy + dy, c;
            if (X < 0 || Y < 0 || X >= o->gx || Y >= o->gy) continue;
            c = Y * o->gx + X;
            for (q = o->cstart[c]; q < o->cstart[c + 1]; q++) {
                int e = o->cedge[q];
                if (pseg2(o->ea[e], o->eb[e], p) < thr2) return 0;
            }
        }
    return 1;
}

/* ---- graph building --------------------------------------------------------- */
static int add_node(sk_oracle *o, sk_vec2 p, int circ, double ang)
{
    if (o->nn == o->capn) {
        int nc = o->capn ? 2 * o->capn : 1024;
        or_node *nn = (or_node *)realloc(o->node, sizeof(or_node) * (size_t)nc);
        if (!nn) return -1;
        o->node = nn; o->capn = nc;
    }
    o->node[o->nn].p = p; o->node[o->nn].circ = circ; o->node[o->nn].ang = ang;
    return o->nn++;
}

static int add_edge(sk_oracle *o, int a, int b, double w, int arc)
{
    if (o->nedge == o->cape) {
        int nc = o->cape ? 2 * o->cape : 1024;
        or_edge *ne = (or_edge *)realloc(o->edge, sizeof(or_edge) * (size_t)nc);
        if (!ne) return -1;
        o->edge = ne; o->cape = nc;
    }
    o->edge[o->nedge].a = a; o->edge[o->nedge].b = b;
    o->edge[o->nedge].w = w; o->edge[o->nedge].arc = arc;
    o->nedge++;
    return 0;
}

/* Angle of the point T on circle ci inside its wedge, or -1 if outside. */
static double wedge_angle(const or_circ *ci, sk_vec2 T)
{
    sk_vec2 u = sub2(T, ci->v);
    double ang, tol = OR_ANG_TOL * len2(u);
    /* cheap rejection first: the wedge is < pi, so two half-plane tests decide */
    if (ci->sgn * cross2(ci->n1, u) < -tol || ci->sgn * cross2(u, ci->n2) < -tol) return -1.0;
    ang = atan2(ci->sgn * cross2(ci->n1, u), dot2(ci->n1, u));
    if (ang < -OR_ANG_TOL || ang > ci->wedge + OR_ANG_TOL) return -1.0;
    if (ang < 0.0) ang = 0.0;
    if (ang > ci->wedge) ang = ci->wedge;
    return ang;
}

/* Tries the tangent segment Ta (on circle i, or a free point if i < 0) - Tb. */
static int try_tangent(sk_oracle *o, int i, sk_vec2 Ta, int j, sk_vec2 Tb, int *added)
{
    double aa = 0.0, ab = 0.0, thr = o->c - OR_TOL;
    int na, nb;
    *added = 0;
    if (i >= 0 && (aa = wedge_angle(&o->circ[i], Ta)) < 0.0) return 0;
    if (j >= 0 && (ab = wedge_angle(&o->circ[j], Tb)) < 0.0) return 0;
    if (i >= 0 && !pt_free(o, Ta, thr)) return 0;
    if (j >= 0 && !pt_free(o, Tb, thr)) return 0;
    if (!seg_free(o, Ta, Tb, thr)) return 0;
    na = add_node(o, Ta, i, aa);
    nb = add_node(o, Tb, j, ab);
    if (na < 0 || nb < 0) return -1;
    if (add_edge(o, na, nb, len2(sub2(Tb, Ta)), 0) != 0) return -1;
    *added = 1;
    return 0;
}

static int circle_pair(sk_oracle *o, int i, int j)
{
    sk_vec2 A = o->circ[i].v, B = o->circ[j].v, w, nr;
    double d = len2(sub2(B, A)), c = o->c;
    int s, added;
    if (d < 1e-9) return 0;
    w = mul2(sub2(B, A), 1.0 / d);
    nr.x = -w.y; nr.y = w.x;
    for (s = -1; s <= 1; s += 2) {
        sk_vec2 off = mul2(nr, s * c);
        if (try_tangent(o, i, add2(A, off), j, add2(B, off), &added) < 0) return -1;
        o->ntan += added;
    }
    if (d > 2.0 * c) {
        double cp = 2.0 * c / d, sp = sqrt(1.0 - cp * cp);
        for (s = -1; s <= 1; s += 2) {
            sk_vec2 u;
            u.x = w.x * cp - s * w.y * sp;
            u.y = s * w.x * sp + w.y * cp;
            if (try_tangent(o, i, add2(A, mul2(u, c)), j, sub2(B, mul2(u, c)), &added) < 0)
                return -1;
            o->ntan += added;
        }
    }
    return 0;
}

static int build_grid(sk_oracle *o)
{
    const sk_map *m = o->m;
    sk_vec2 lo, hi;
    int k, j, e, *cnt;
    double ext;
    o->ne = 0;
    for (k = 0; k < m->nring; k++) o->ne += m->ring[k].n;
    o->ea = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)(o->ne + 1));
    o->eb = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)(o->ne + 1));
    o->estamp = (unsigned *)calloc((size_t)o->ne + 1, sizeof(unsigned));
    if (!o->ea || !o->eb || !o->estamp) return -1;
    lo = hi = m->v[m->ring[0].first];
    for (k = 0, e = 0; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        for (j = 0; j < r->n; j++, e++) {
            sk_vec2 a = m->v[r->first + j];
            o->ea[e] = a;
            o->eb[e] = m->v[r->first + (j + 1) % r->n];
            if (a.x < lo.x) lo.x = a.x;
            if (a.y < lo.y) lo.y = a.y;
            if (a.x > hi.x) hi.x = a.x;
            if (a.y > hi.y) hi.y = a.y;
        }
    }
    ext = hi.x - lo.x > hi.y - lo.y ? hi.x - lo.x : hi.y - lo.y;
    o->cs = 2.0 * o->c;
    if (o->cs < ext / 1024.0) o->cs = ext / 1024.0;
    if (o->cs <= 0.0) o->cs = 1.0;
    o->org.x = lo.x - o->cs; o->org.y = lo.y - o->cs;
    o->gx = (int)((hi.x - lo.x) / o->cs) + 3;
    o->gy = (int)((hi.y - lo.y) / o->cs) + 3;
    o->cstart = (int *)calloc((size_t)o->gx * o->gy + 1, sizeof(int));
    o->cstamp = (unsigned *)calloc((size_t)o->gx * o->gy + 1, sizeof(unsigned));
    cnt = (int *)calloc((size_t)o->gx * o->gy + 1, sizeof(int));
    if (!o->cstart || !o->cstamp || !cnt) { free(cnt); return -1; }
    /* two passes: count, then fill (each edge in every cell of its bounding box) */
    for (k = 0; k < 2; k++) {
        if (k == 1) {
            int c, tot = 0;
            for (c = 0; c < o->gx * o->gy; c++) { o->cstart[c] = tot; tot += cnt[c]; cnt[c] = 0; }
            o->cstart[o->gx * o->gy] = tot;
            o->cedge = (int *)malloc(sizeof(int) * (size_t)(tot + 1));
            if (!o->cedge) { free(cnt); return -1; }
        }
        for (e = 0; e < o->ne; e++) {
            int x0, y0, x1, y1, X, Y;
            sk_vec2 a = o->ea[e], b = o->eb[e];
            x0 = (int)floor(((a.x < b.x ? a.x : b.x) - o->org.x) / o->cs);
            x1 = (int)floor(((a.x > b.x ? a.x : b.x) - o->org.x) / o->cs);
            y0 = (int)floor(((a.y < b.y ? a.y : b.y) - o->org.y) / o->cs);
            y1 = (int)floor(((a.y > b.y ? a.y : b.y) - o->org.y) / o->cs);
            for (Y = y0; Y <= y1; Y++)
                for (X = x0; X <= x1; X++) {
                    int c = Y * o->gx + X;
                    if (k == 0) cnt[c]++;
                    else o->cedge[o->cstart[c] + cnt[c]++] = e;
                }
        }
    }
    free(cnt);
    return 0;
}

static int build_circles(sk_oracle *o)
{
    const sk_map *m = o->m;
    int k, j, tot = 0;
    o->circ = (or_circ *)calloc((size_t)m->nv + 1, sizeof(or_circ));
    if (!o->circ) return -1;
    o->nc = 0;
    for (k = 0; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        double area = 0.0;
        int land_left, s;
        for (j = 0; j < r->n; j++) {
            sk_vec2 a = m->v[r->first + j], b = m->v[r->first + (j + 1) % r->n];
            area += a.x * b.y - a.y * b.x;
        }
        /* interior is land for LAND rings, water for the boundary and holes */
        land_left = (area > 0.0) == (r->kind == SKERRY_RING_LAND);
        s = land_left ? 1 : -1;
        for (j = 0; j < r->n; j++) {
            sk_vec2 P = m->v[r->first + (j + r->n - 1) % r->n], V = m->v[r->first + j];
            sk_vec2 Nx = m->v[r->first + (j + 1) % r->n];
            sk_vec2 e1 = sub2(V, P), e2 = sub2(Nx, V), n1, n2;
            double l1 = len2(e1), l2 = len2(e2), cr;
            or_circ *ci;
            int q;
            if (l1 <= 0.0 || l2 <= 0.0) continue;
            cr = cross2(e1, e2);
            if (s * cr <= 0.0) continue;            /* not convex on the land side */
            n1.x = s * e1.y / l1; n1.y = -s * e1.x / l1;
            n2.x = s * e2.y / l2; n2.y = -s * e2.x / l2;
            ci = &o->circ[o->nc];
            ci->v = V; ci->n1 = n1; ci->n2 = n2; ci->sgn = s;
            ci->wedge = atan2(s * cross2(n1, n2), dot2(n1, n2));
            if (!(ci->wedge > 0.0)) continue;
            ci->nsamp = (int)ceil(ci->wedge / OR_ARC_STEP);
            if (ci->nsamp < 2) ci->nsamp = 2;
            ci->pref = (int *)malloc(sizeof(int) * (size_t)(ci->nsamp + 2));
            if (!ci->pref) return -1;
            ci->pref[0] = 0;
            for (q = 0; q <= ci->nsamp; q++) {
                double ang = ci->wedge * q / ci->nsamp;
                sk_vec2 p = add2(V, mul2(rot2(n1, s * ang), o->c));
                ci->pref[q + 1] = ci->pref[q] + !pt_free(o, p, o->c - OR_TOL);
            }
            tot++;
            o->nc++;
        }
    }
    (void)tot;
    return 0;
}

sk_oracle *sk_oracle_new(const sk_map *m, double clearance_m)
{
    sk_oracle *o;
    int i, j;
    if (!m || m->nring < 1 || !(clearance_m > 0.0)) return NULL;
    o = (sk_oracle *)calloc(1, sizeof *o);
    if (!o) return NULL;
    o->m = m; o->c = clearance_m;
    if (build_grid(o) != 0 || build_circles(o) != 0) { sk_oracle_free(o); return NULL; }
    for (i = 0; i < o->nc; i++)
        for (j = i + 1; j < o->nc; j++)
            if (circle_pair(o, i, j) != 0) { sk_oracle_free(o); return NULL; }
    return o;
}

void sk_oracle_free(sk_oracle *o)
{
    int i;
    if (!o) return;
    if (o->circ) for (i = 0; i < o->nc; i++) free(o->circ[i].pref);
    free(o->circ); free(o->node); free(o->edge);
    free(o->ea); free(o->eb); free(o->estamp); free(o->cstart); free(o->cedge);
    free(o->cstamp);
    free(o);
}

int sk_oracle_circles(const sk_oracle *o) { return o->nc; }
int sk_oracle_tangents(const sk_oracle *o) { return o->ntan; }

/* ---- query -------------------------------------------------------------------- */
typedef struct or_key { int circ; double ang; int idx; } or_key;
static int cmp_key(const void *a, const void *b)
{
    const or_key *p = (const or_key *)a, *q = (const or_key *)b;
    if (p->circ != q->circ) return p->circ < q->circ ? -1 : 1;
    if (p->ang != q->ang) return p->ang < q->ang ? -1 : 1;
    return p->idx < q->idx ? -1 : (p->idx > q->idx);
}

static int arc_free(const or_circ *ci, double a0, double a1)
{
    double step = ci->wedge / ci->nsamp;
    int j0 = (int)ceil(a0 / step - 1e-12), j1 = (int)floor(a1 / step + 1e-12);
    /* interior samples strictly between the two node angles */
    if (j0 * step <= a0) j0++;
    if (j1 * step >= a1) j1--;
    if (j0 < 0) j0 = 0;
    if (j1 > ci->nsamp) j1 = ci->nsamp;
    if (j1 < j0) return 1;
    return ci->pref[j1 + 1] - ci->pref[j0] == 0;
}

typedef struct heap_it { double d; int v; } heap_it;

static void hpush(heap_it *h, int *n, double d, int v)
{
    int i = (*n)++;
    while (i > 0) {
        int p = (i - 1) / 2;
        if (h[p].d <= d) break;
        h[i] = h[p]; i = p;
    }
    h[i].d = d; h[i].v = v;
}

static heap_it hpop(heap_it *h, int *n)
{
    heap_it top = h[0], last = h[--(*n)];
    int i = 0;
    for (;;) {
        int l = 2 * i + 1, r = l + 1, m = i;
        double dm = last.d;
        if (l < *n && h[l].d < dm) { m = l; dm = h[l].d; }
        if (r < *n && h[r].d < dm) { m = r; }
        if (m == i) break;
        h[i] = h[m]; i = m;
    }
    if (*n > 0) h[i] = last;
    return top;
}

double sk_oracle_shortest(sk_oracle *o, sk_vec2 s, sk_vec2 g, sk_vec2 **path, int *npath)
{
    int nn0 = o->nn, ne0 = o->nedge, ntan0 = o->ntan, i, k, sn, gn, *adjs = NULL;
    or_key *ord = NULL;
    int *adj = NULL, *pred = NULL, *pede = NULL, nh = 0, added;
    double thr = o->c - OR_TOL, *dist = NULL, result = -1.0;
    heap_it *heap = NULL;
    char *done = NULL;
    if (path) *path = NULL;
    if (npath) *npath = 0;
    if (!sk_oracle_in_water(o->m, s) || !sk_oracle_in_water(o->m, g) ||
        sk_oracle_point_clearance(o->m, s) < thr || sk_oracle_point_clearance(o->m, g) < thr)
        return -1.0;
    sn = add_node(o, s, -1, 0.0);
    gn = add_node(o, g, -1, 0.0);
    if (sn < 0 || gn < 0) goto out;
    if (seg_free(o, s, g, thr) && add_edge(o, sn, gn, len2(sub2(g, s)), 0) != 0) goto out;
    for (k = 0; k < 2; k++) {
        sk_vec2 P = k == 0 ? s : g;
        int pn = k == 0 ? sn : gn;
        for (i = 0; i < o->nc; i++) {
            sk_vec2 A = o->circ[i].v, w;
            double d = len2(sub2(P, A)), cp, sp;
            int sg;
            if (d <= o->c) continue;
            w = mul2(sub2(P, A), 1.0 / d);
            cp = o->c / d; sp = sqrt(1.0 - cp * cp);
            for (sg = -1; sg <= 1; sg += 2) {
                sk_vec2 u, T;
                u.x = w.x * cp - sg * w.y * sp;
                u.y = sg * w.x * sp + w.y * cp;
                T = add2(A, mul2(u, o->c));
                if (try_tangent(o, i, T, -1, P, &added) < 0) goto out;
                if (added) {   /* try_tangent made a second node for P: reuse pn */
                    o->nn--;
                    o->edge[o->nedge - 1].b = pn;
                }
            }
        }
    }
    /* arcs between consecutive nodes on each circle */
    ord = (or_key *)malloc(sizeof(or_key) * (size_t)o->nn);
    if (!ord) goto out;
    {
        int m = 0;
        for (i = 0; i < o->nn; i++)
            if (o->node[i].circ >= 0) {
                ord[m].circ = o->node[i].circ; ord[m].ang = o->node[i].ang; ord[m].idx = i; m++;
            }
        qsort(ord, (size_t)m, sizeof(or_key), cmp_key);
        for (i = 0; i + 1 < m; i++) {
            const or_key *p = &ord[i], *q = &ord[i + 1];
            if (p->circ != q->circ) continue;
            if (!arc_free(&o->circ[p->circ], p->ang, q->ang)) continue;
            if (add_edge(o, p->idx, q->idx, o->c * (q->ang - p->ang), 1) != 0) goto out;
        }
    }
    /* CSR + Dijkstra */
    adjs = (int *)calloc((size_t)o->nn + 1, sizeof(int));
    adj = (int *)malloc(sizeof(int) * 2 * (size_t)o->nedge + 1);
    dist = (double *)malloc(sizeof(double) * (size_t)o->nn);
    pred = (int *)malloc(sizeof(int) * (size_t)o->nn);
    pede = (int *)malloc(sizeof(int) * (size_t)o->nn);
    done = (char *)calloc((size_t)o->nn, 1);
    heap = (heap_it *)malloc(sizeof(heap_it) * (2 * (size_t)o->nedge + 2));
    if (!adjs || !adj || !dist || !pred || !pede || !done || !heap) goto out;
    for (k = 0; k < o->nedge; k++) { adjs[o->edge[k].a + 1]++; adjs[o->edge[k].b + 1]++; }
    for (i = 0; i < o->nn; i++) adjs[i + 1] += adjs[i];
    {
        int *fill = (int *)malloc(sizeof(int) * (size_t)o->nn + 1);
        if (!fill) goto out;
        memcpy(fill, adjs, sizeof(int) * (size_t)o->nn);
        for (k = 0; k < o->nedge; k++) {
            adj[fill[o->edge[k].a]++] = k;
            adj[fill[o->edge[k].b]++] = k;
        }
        free(fill);
    }
    for (i = 0; i < o->nn; i++) { dist[i] = 1e300; pred[i] = -1; pede[i] = -1; }
    dist[sn] = 0.0;
    hpush(heap, &nh, 0.0, sn);
    while (nh > 0) {
        heap_it t = hpop(heap, &nh);
        int v = t.v;
        if (done[v]) continue;
        done[v] = 1;
        if (v == gn) break;
        for (k = adjs[v]; k < adjs[v + 1]; k++) {
            const or_edge *e = &o->edge[adj[k]];
            int w = e->a == v ? e->b : e->a;
            double nd = dist[v] + e->w;
            if (nd < dist[w]) { dist[w] = nd; pred[w] = v; pede[w] = adj[k]; hpush(heap, &nh, nd, w); }
        }
    }
    if (done[gn]) {
        result = dist[gn];
        if (path && npath) {
            int cnt = 0, v, cap = 16, np = 0;
            sk_vec2 *pp;
            for (v = gn; v >= 0; v = pred[v]) {
                cnt++;
                if (pede[v] >= 0 && o->edge[pede[v]].arc) {
                    const or_edge *e = &o->edge[pede[v]];
                    cap += (int)(fabs(o->node[e->a].ang - o->node[e->b].ang) / (5.0 * OR_PI / 180.0)) + 2;
                }
            }
            cap += cnt;
            pp = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)cap);
            if (pp) {
                for (v = gn; v >= 0; v = pred[v]) {
                    if (pede[v] >= 0 && o->edge[pede[v]].arc) {
                        int u = pred[v], q, ns;
                        const or_circ *ci = &o->circ[o->node[v].circ];
                        double a1 = o->node[v].ang, a0 = o->node[u].ang;
                        ns = (int)(fabs(a1 - a0) / (5.0 * OR_PI / 180.0)) + 1;
                        for (q = 0; q < ns; q++) {
                            double an = a1 + (a0 - a1) * q / ns;
                            pp[np++] = add2(ci->v, mul2(rot2(ci->n1, ci->sgn * an), o->c));
                        }
                    } else {
                        pp[np++] = o->node[v].p;
                    }
                }
                for (i = 0; i < np / 2; i++) { sk_vec2 t2 = pp[i]; pp[i] = pp[np - 1 - i]; pp[np - 1 - i] = t2; }
                *path = pp; *npath = np;
            }
        }
    }
out:
    free(ord); free(adjs); free(adj); free(dist); free(pred); free(pede); free(done); free(heap);
    o->nn = nn0; o->nedge = ne0; o->ntan = ntan0;
    return result;
}

/* ---- synthetic maps ---------------------------------------------------------- */
double sk_oracle_rand(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (double)(*state >> 8) / 16777216.0;
}

void sk_oracle_map_free(sk_map *m)
{
    if (!m) return;
    free(m->v); free(m->ring);
    m->v = NULL; m->ring = NULL; m->nv = m->nring = 0;
}

int sk_oracle_make_map(sk_map *m, const sk_vec2 *pts, const int *counts, int nrings)
{
    int k, j, first = 0, tot = 0;
    memset(m, 0, sizeof *m);
    for (k = 0; k < nrings; k++) tot += counts[k];
    m->v = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)tot);
    m->ring = (sk_ring *)calloc((size_t)nrings, sizeof(sk_ring));
    if (!m->v || !m->ring) { sk_oracle_map_free(m); return -1; }
    m->nv = tot; m->nring = nrings; m->npoly = nrings - 1;
    for (k = 0; k < nrings; k++) {
        sk_ring *r = &m->ring[k];
        double area = 0.0;
        int n = counts[k];
        for (j = 0; j < n; j++) {
            sk_vec2 a = pts[first + j], b = pts[first + (j + 1) % n];
            area += a.x * b.y - a.y * b.x;
        }
        for (j = 0; j < n; j++)   /* counter-clockwise for the boundary and land */
            m->v[first + j] = area > 0.0 ? pts[first + j] : pts[first + n - 1 - j];
        r->first = first; r->n = n;
        r->kind = k == 0 ? SKERRY_RING_BOUNDARY : SKERRY_RING_LAND;
        r->poly = k == 0 ? -1 : k - 1;
        r->bmin = r->bmax = m->v[first];
        for (j = 1; j < n; j++) {
            sk_vec2 p = m->v[first + j];
            if (p.x < r->bmin.x) r->bmin.x = p.x;
            if (p.y < r->bmin.y) r->bmin.y = p.y;
            if (p.x > r->bmax.x) r->bmax.x = p.x;
            if (p.y > r->bmax.y) r->bmax.y = p.y;
        }
        first += n;
    }
    m->bmin = m->ring[0].bmin; m->bmax = m->ring[0].bmax;
    return 0;
}

int sk_oracle_square_island(sk_map *m, double half, double side)
{
    sk_vec2 pts[8];
    int cnt[2] = {4, 4};
    pts[0] = sk_v2(-half, -half); pts[1] = sk_v2(half, -half);
    pts[2] = sk_v2(half, half); pts[3] = sk_v2(-half, half);
    pts[4] = sk_v2(-side, -side); pts[5] = sk_v2(side, -side);
    pts[6] = sk_v2(side, side); pts[7] = sk_v2(-side, side);
    return sk_oracle_make_map(m, pts, cnt, 2);
}

int sk_oracle_synth_map(sk_map *m, unsigned seed, double W, int npoly, double gap)
{
    sk_vec2 *pts, *cen;
    double *rad;
    int *cnt, k, j, np = 1, nv = 4, tries;
    unsigned st = seed * 2654435761u + 12345u;
    pts = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)(4 + 12 * npoly));
    cen = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)(npoly + 1));
    rad = (double *)malloc(sizeof(double) * (size_t)(npoly + 1));
    cnt = (int *)malloc(sizeof(int) * (size_t)(npoly + 1));
    if (!pts || !cen || !rad || !cnt) { free(pts); free(cen); free(rad); free(cnt); return -1; }
    pts[0].x = 0; pts[0].y = 0; pts[1].x = W; pts[1].y = 0;
    pts[2].x = W; pts[2].y = W; pts[3].x = 0; pts[3].y = W;
    cnt[0] = 4;
    for (tries = 0; tries < 200 * npoly && np <= npoly; tries++) {
        double R = 30.0 + 120.0 * sk_oracle_rand(&st);
        sk_vec2 c;
        int ok = 1, nvp = 5 + (int)(8.0 * sk_oracle_rand(&st));
        if (nvp > 12) nvp = 12;
        c.x = R + gap + (W - 2 * (R + gap)) * sk_oracle_rand(&st);
        c.y = R + gap + (W - 2 * (R + gap)) * sk_oracle_rand(&st);
        for (k = 1; k < np && ok; k++)
            if (len2(sub2(c, cen[k])) < R + rad[k] + 2.0 * gap) ok = 0;
        if (!ok) continue;
        cen[np] = c; rad[np] = R; cnt[np] = nvp;
        for (j = 0; j < nvp; j++) {
            double ang = 2.0 * OR_PI * (j + 0.8 * sk_oracle_rand(&st)) / nvp;
            double rr = R * (0.35 + 0.65 * sk_oracle_rand(&st));
            pts[nv + j].x = c.x + rr * cos(ang);
            pts[nv + j].y = c.y + rr * sin(ang);
        }
        nv += nvp;
        np++;
    }
    k = sk_oracle_make_map(m, pts, cnt, np);
    free(pts); free(cen); free(rad); free(cnt);
    return k;
}

/* ---- crude grid path ---------------------------------------------------------- */
int sk_oracle_grid_path(const sk_map *m, sk_vec2 s, sk_vec2 g, double c, double cell,
                        sk_vec2 **path)
{
    int gx, gy, n, i, k, nh = 0, res = 0, sn, gn;
    double *dist = NULL, x0 = m->bmin.x, y0 = m->bmin.y;
    int *pred = NULL;
    double *ncl = NULL;
    char *ok = NULL, *done = NULL;
    heap_it *heap = NULL;
    sk_vec2 *pos = NULL;
    *path = NULL;
    gx = (int)((m->bmax.x - x0) / cell) + 1;
    gy = (int)((m->bmax.y - y0) / cell) + 1;
    n = gx * gy + 2;
    sn = n - 2; gn = n - 1;
    dist = (double *)malloc(sizeof(double) * (size_t)n);
    pred = (int *)malloc(sizeof(int) * (size_t)n);
    ok = (char *)calloc((size_t)n, 1);
    done = (char *)calloc((size_t)n, 1);
    pos = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)n);
    heap = (heap_it *)malloc(sizeof(heap_it) * (size_t)n * 20);
    ncl = (double *)malloc(sizeof(double) * (size_t)n);
    if (!dist || !pred || !ok || !done || !pos || !heap || !ncl) goto out;
    for (i = 0; i < gx * gy; i++) {
        pos[i].x = x0 + cell * (i % gx); pos[i].y = y0 + cell * (i / gx);
        ncl[i] = sk_oracle_point_clearance(m, pos[i]);
        ok[i] = sk_oracle_in_water(m, pos[i]) && ncl[i] > c;
    }
    pos[sn] = s; pos[gn] = g; ok[sn] = ok[gn] = 1;
    ncl[sn] = sk_oracle_point_clearance(m, s);
    ncl[gn] = sk_oracle_point_clearance(m, g);
    for (i = 0; i < n; i++) { dist[i] = 1e300; pred[i] = -1; }
    dist[sn] = 0.0;
    hpush(heap, &nh, 0.0, sn);
    while (nh > 0) {
        heap_it t = hpop(heap, &nh);
        int v = t.v, nb[16], nnb = 0;
        if (done[v]) continue;
        done[v] = 1;
        if (v == gn) break;
        if (v == sn || v == gn) {
            /* the 3x3 grid nodes around the point, and g itself */
            int cx = (int)floor((pos[v].x - x0) / cell), cy = (int)floor((pos[v].y - y0) / cell), dx, dy;
            for (dy = -1; dy <= 2; dy++)
                for (dx = -1; dx <= 2; dx++) {
                    int X = cx + dx, Y = cy + dy;
                    if (X >= 0 && Y >= 0 && X < gx && Y < gy) nb[nnb++] = Y * gx + X;
                }
        } else {
            int X = v % gx, Y = v / gx, dx, dy;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    if ((dx || dy) && X + dx >= 0 && Y + dy >= 0 && X + dx < gx && Y + dy < gy)
                        nb[nnb++] = (Y + dy) * gx + X + dx;
                }
            /* link to g from the grid cells around it */
            if (len2(sub2(pos[v], g)) < 2.0 * cell) nb[nnb++] = gn;
        }
        for (k = 0; k < nnb; k++) {
            int w = nb[k];
            double nd;
            sk_vec2 seg[2];
            if (!ok[w] || done[w]) continue;
            nd = dist[v] + len2(sub2(pos[w], pos[v]));
            if (nd >= dist[w]) continue;
            /* every point of the move is within half its length of an end, so ends
               that clear c by more than that need no brute-force check */
            if ((ncl[v] < ncl[w] ? ncl[v] : ncl[w]) - 0.5 * len2(sub2(pos[w], pos[v])) <= c) {
                seg[0] = pos[v]; seg[1] = pos[w];
                if (sk_oracle_polyline_clearance(m, seg, 2) <= c) continue;
            }
            dist[w] = nd; pred[w] = v;
            hpush(heap, &nh, nd, w);
        }
    }
    if (done[gn]) {
        int cnt = 0, v;
        for (v = gn; v >= 0; v = pred[v]) cnt++;
        *path = (sk_vec2 *)malloc(sizeof(sk_vec2) * (size_t)cnt);
        if (*path) {
            i = cnt;
            for (v = gn; v >= 0; v = pred[v]) (*path)[--i] = pos[v];
            res = cnt;
        }
    }
out:
    free(dist); free(pred); free(ok); free(done); free(pos); free(heap); free(ncl);
    return res;
}
