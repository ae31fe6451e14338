/* SPDX-License-Identifier: BSD-3-Clause */
/* Spatial index over all map edges: a uniform bucket grid with CSR cell lists and a
   reference point per cell for fast, exact point-in-water queries. See edge_index.h
   for the layout. */
#include "edge_index.h"
#include "predicates.h"
#include <math.h>
#include <string.h>

/* cells per edge aimed at when sizing the grid, and the hard cap on cells */
#define IX_CELLS_PER_EDGE 1.0
#define IX_MAX_CELLS_PER_EDGE 2
#define IX_MAX_SIDE 4096
#define IX_REF_TRIES 8


static int finite2(sk_vec2 p) { return isfinite(p.x) && isfinite(p.y); }

/* exact: p lies on the closed segment [a,b] */
static int on_segment(sk_vec2 a, sk_vec2 b, sk_vec2 p)
{
    if (p.x < (a.x < b.x ? a.x : b.x) || p.x > (a.x > b.x ? a.x : b.x)) return 0;
    if (p.y < (a.y < b.y ? a.y : b.y) || p.y > (a.y > b.y ? a.y : b.y)) return 0;
    return sk_orient_sign(a, b, p) == 0;
}

/* ---- cell iteration over an inflated segment --------------------------------
   Visits every cell that contains a point within (Chebyshev) distance r of [a,b],
   column by column: in column i the segment is clipped to the slab
   [x_i - r, x_{i+1} + r] and the rows of its y-range +- r are visited. Each cell is
   visited at most once per iteration. */
typedef struct cell_it {
    const sk_edge_index *ix;
    sk_vec2 a, b;
    double r;
    int i, i1, j, j1;
} cell_it;

/* index of coordinate t (already relative to the grid origin) in [0, g-1] */
static int cell_of(double t, double cell, int g)
{
    double f = t / cell;
    if (!(f >= 0.0)) return 0;          /* also NaN */
    if (f >= (double)g) return g - 1;
    return (int)f;
}

static void ci_column(cell_it *it)
{
    const sk_edge_index *ix = it->ix;
    double xl = ix->origin.x + (double)it->i * ix->cell - it->r;
    double xh = ix->origin.x + (double)(it->i + 1) * ix->cell + it->r;
    double ylo, yhi, dx = it->b.x - it->a.x, dy = it->b.y - it->a.y;
    double gyh = (double)ix->gy * ix->cell;
    if (dx != 0.0) {
        double t0 = (xl - it->a.x) / dx, t1 = (xh - it->a.x) / dx, y0, y1;
        if (t0 > t1) { double s = t0; t0 = t1; t1 = s; }
        if (t0 < 0.0) t0 = 0.0;
        if (t1 > 1.0) t1 = 1.0;
        if (t0 > t1) t0 = t1;
        y0 = it->a.y + t0 * dy;
        y1 = it->a.y + t1 * dy;
        ylo = (y0 < y1 ? y0 : y1) - it->r;
        yhi = (y0 < y1 ? y1 : y0) + it->r;
    } else {
        ylo = (it->a.y < it->b.y ? it->a.y : it->b.y) - it->r;
        yhi = (it->a.y < it->b.y ? it->b.y : it->a.y) + it->r;
    }
    ylo -= ix->origin.y;
    yhi -= ix->origin.y;
    if (yhi < 0.0 || ylo > gyh) { it->j = 1; it->j1 = 0; return; }
    it->j = cell_of(ylo, ix->cell, ix->gy);
    it->j1 = cell_of(yhi, ix->cell, ix->gy);
}

static int ci_begin(cell_it *it, const sk_edge_index *ix, sk_vec2 a, sk_vec2 b, double r)
{
    double lo, hi, gxw = (double)ix->gx * ix->cell, gyh = (double)ix->gy * ix->cell;
    it->ix = ix;
    it->a = a;
    it->b = b;
    it->r = r;
    it->i = 1; it->i1 = 0; it->j = 1; it->j1 = 0;
    if (!finite2(a) || !finite2(b) || !isfinite(r) || ix->gx <= 0) return 0;
    lo = (a.x < b.x ? a.x : b.x) - r - ix->origin.x;
    hi = (a.x < b.x ? b.x : a.x) + r - ix->origin.x;
    if (hi < 0.0 || lo > gxw) return 0;
    lo = (a.y < b.y ? a.y : b.y) - r - ix->origin.y;
    hi = (a.y < b.y ? b.y : a.y) + r - ix->origin.y;
    if (hi < 0.0 || lo > gyh) return 0;
    it->i = cell_of((a.x < b.x ? a.x : b.x) - r - ix->origin.x, ix->cell, ix->gx);
    it->i1 = cell_of((a.x < b.x ? b.x : a.x) + r - ix->origin.x, ix->cell, ix->gx);
    ci_column(it);
    return 1;
}

static int ci_next(cell_it *it, int *cell)
{
    while (it->i <= it->i1) {
        if (it->j <= it->j1) {
            *cell = it->j * it->ix->gx + it->i;
            it->j++;
            return 1;
        }
        it->i++;
        if (it->i > it->i1) break;
        ci_column(it);
    }
    return 0;
}

/* new stamp generation (resets the stamps when the counter wraps) */
static unsigned next_stamp(sk_edge_index *ix)
{
    ix->cur++;
    if (ix->cur == 0) {
        memset(ix->stamp, 0, sizeof(unsigned) * (size_t)(ix->ne > 0 ? ix->ne : 1));
        ix->cur = 1;
    }
    return ix->cur;
}

/* ---- grid sizing -------------------------------------------------------------- */
typedef struct ix_geom {
    int ne, gx, gy;
    double cell, eps;
    sk_vec2 origin;
} ix_geom;

static int plan_grid(const sk_map *m, ix_geom *g)
{
    int i, k, ne = 0;
    double minx = 0, miny = 0, maxx = 0, maxy = 0, w, h, s, amax = 0.0, target, cell;
    if (!m || m->nv <= 0 || !m->v || m->nring <= 0 || !m->ring) return 0;
    for (k = 0; k < m->nring; k++) {
        if (m->ring[k].n < 0 || m->ring[k].first < 0 || m->ring[k].first > m->nv ||
            m->ring[k].n > m->nv - m->ring[k].first) return 0;
        ne += m->ring[k].n;
    }
    for (i = 0; i < m->nv; i++) {
        sk_vec2 p = m->v[i];
        if (!finite2(p)) return 0;
        if (i == 0 || p.x < minx) minx = p.x;
        if (i == 0 || p.x > maxx) maxx = p.x;
        if (i == 0 || p.y < miny) miny = p.y;
        if (i == 0 || p.y > maxy) maxy = p.y;
        if (fabs(p.x) > amax) amax = fabs(p.x);
        if (fabs(p.y) > amax) amax = fabs(p.y);
    }
    w = maxx - minx;
    h = maxy - miny;
    s = w > h ? w : h;
    if (!(s > 0.0)) s = 1.0;
    g->eps = 1e-9 * s + 1e-13 * amax;
    /* pad so every vertex lies strictly inside the grid */
    minx -= 1e-6 * s + 4.0 * g->eps;
    miny -= 1e-6 * s + 4.0 * g->eps;
    w += 2.0 * (1e-6 * s + 4.0 * g->eps);
    h += 2.0 * (1e-6 * s + 4.0 * g->eps);
    target = IX_CELLS_PER_EDGE * (double)(ne > 0 ? ne : 1);
    cell = sqrt(w * h / target);
    if (!(cell > 0.0) || cell < (w > h ? w : h) / IX_MAX_SIDE)
        cell = (w > h ? w : h) / IX_MAX_SIDE;
    g->gx = g->gy = 1;
    for (i = 0; i < 200; i++) {          /* grows the cell until the cap holds */
        double fx = ceil(w / cell), fy = ceil(h / cell);
        if (fx < 1) fx = 1;
        if (fy < 1) fy = 1;
        if (fx <= IX_MAX_SIDE && fy <= IX_MAX_SIDE &&
            fx * fy <= (double)IX_MAX_CELLS_PER_EDGE * ne + 16.0) {
            g->gx = (int)fx;
            g->gy = (int)fy;
            break;
        }
        cell *= 1.1;
    }
    if (i == 200) return 0;
    g->cell = cell;
    g->ne = ne;
    g->origin = sk_v2(minx, miny);
    return 1;
}

static size_t al(size_t n) { return (n + (SK_ALIGN - 1)) & ~(size_t)(SK_ALIGN - 1); }

/* counts the cell entries of all edges (needs ix->gx.. set, ix->map, edge arrays
   may be absent: uses the rings directly) */
static long count_entries(const sk_edge_index *ix, int *count)
{
    const sk_map *m = ix->map;
    long total = 0;
    int k, e;
    for (k = 0; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        for (e = 0; e < r->n; e++) {
            sk_vec2 a = m->v[r->first + e], b = m->v[r->first + (e + 1 < r->n ? e + 1 : 0)];
            cell_it it;
            int c;
            if (!ci_begin(&it, ix, a, b, ix->eps)) continue;
            while (ci_next(&it, &c)) {
                if (count) count[c]++;
                total++;
            }
        }
    }
    return total;
}

size_t sk_edge_index_bytes(const sk_map *m)
{
    ix_geom g;
    sk_edge_index tmp;
    size_t cells, b = 0;
    long entries;
    if (!plan_grid(m, &g)) return 0;
    memset(&tmp, 0, sizeof tmp);
    tmp.map = m; tmp.gx = g.gx; tmp.gy = g.gy; tmp.cell = g.cell; tmp.origin = g.origin;
    tmp.eps = g.eps; tmp.ne = g.ne;
    entries = count_entries(&tmp, NULL);
    cells = (size_t)g.gx * (size_t)g.gy;
    b += 4 * al(sizeof(int) * (size_t)(g.ne > 0 ? g.ne : 1));      /* a, b, ring, stamp */
    b += al(sizeof(int) * (cells + 1));                               /* cell_start */
    b += al(sizeof(int) * (size_t)(entries > 0 ? entries : 1));       /* cell_edges */
    b += al(sizeof(int) * cells);                                     /* fill cursor (scratch, kept) */
    b += al(sizeof(sk_vec2) * cells) + al(sizeof(int) * cells) + 2 * al(cells);
    return b;
}

/* signed crossings of the segment r->p with the edges listed in cells i0..i1 of row
   j (each edge once). r must lie on no edge. Returns 0 if p lies on one of the
   considered edges, else 1 with the winding changes in *db (boundary) and *dl. */
static int cross_count(sk_edge_index *ix, sk_vec2 r, sk_vec2 p, int j, int i0, int i1,
                       int boundary_only, int *db, int *dl)
{
    const sk_map *m = ix->map;
    unsigned st = next_stamp(ix);
    double sminx = r.x < p.x ? r.x : p.x, smaxx = r.x < p.x ? p.x : r.x;
    double sminy = r.y < p.y ? r.y : p.y, smaxy = r.y < p.y ? p.y : r.y;
    int i, k;
    *db = 0;
    *dl = 0;
    for (i = i0; i <= i1; i++) {
        int c = j * ix->gx + i;
        for (k = ix->cell_start[c]; k < ix->cell_start[c + 1]; k++) {
            int e = ix->cell_edges[k], su, sw, orr, op, isb;
            sk_vec2 u, w;
            if (ix->stamp[e] == st) continue;
            ix->stamp[e] = st;
            isb = m->ring[ix->edge_ring[e]].kind == SKERRY_RING_BOUNDARY;
            if (boundary_only && !isb) continue;
            u = m->v[ix->edge_a[e]];
            w = m->v[ix->edge_b[e]];
            if ((u.x < w.x ? w.x : u.x) < sminx || (u.x < w.x ? u.x : w.x) > smaxx ||
                (u.y < w.y ? w.y : u.y) < sminy || (u.y < w.y ? u.y : w.y) > smaxy)
                continue;
            op = sk_orient_sign(u, w, p);
            if (op == 0 && on_segment(u, w, p)) return 0;
            su = sk_orient_sign(r, p, u) > 0;
            sw = sk_orient_sign(r, p, w) > 0;
            if (su == sw) continue;
            orr = sk_orient_sign(u, w, r);
            if (orr * op >= 0) continue;
            if (isb) *db += su ? 1 : -1;
            else *dl += su ? 1 : -1;
        }
    }
    return 1;
}

/* a point of cell (i, j) on none of its edges, or 0 */
static int find_ref(const sk_edge_index *ix, int i, int j, sk_vec2 *out)
{
    static const double fr[IX_REF_TRIES][2] = {
        {0.5, 0.5}, {0.3183098861, 0.6180339887}, {0.7071067812, 0.2718281828},
        {0.1414213562, 0.8660254038}, {0.8414709848, 0.4142135624},
        {0.2236067977, 0.1732050808}, {0.5772156649, 0.7853981634},
        {0.6931471806, 0.1234567891}};
    const sk_map *m = ix->map;
    int t, k, c = j * ix->gx + i;
    for (t = 0; t < IX_REF_TRIES; t++) {
        sk_vec2 q = sk_v2(ix->origin.x + ((double)i + fr[t][0]) * ix->cell,
                          ix->origin.y + ((double)j + fr[t][1]) * ix->cell);
        int bad = 0;
        for (k = ix->cell_start[c]; k < ix->cell_start[c + 1] && !bad; k++) {
            int e = ix->cell_edges[k];
            if (on_segment(m->v[ix->edge_a[e]], m->v[ix->edge_b[e]], q)) bad = 1;
        }
        if (!bad) { *out = q; return 1; }
    }
    return 0;
}

/* the start point of row j: left of the grid, where every winding number is 0 */
static sk_vec2 row_start(const sk_edge_index *ix, int j)
{
    return sk_v2(ix->origin.x - ix->cell, ix->origin.y + ((double)j + 0.5) * ix->cell);
}

/* ---- side raster ---------------------------------------------------------------
   Every cell is split into SK_IX_SUB x SK_IX_SUB sub-cells. A sub-cell that no edge
   comes near lies wholly on one side of every ring (no edge crosses it), so one exact
   point-in-water test decides all of it, and all of the sub-cells joined to it by
   sides that no edge comes near either. Near means within mg = twice the registration
   slack, in the Chebyshev sense: the edges listed in the cell are clipped against the
   sub-cell's box grown by mg (clipping rounds by about 1e-16 of the coordinates, far
   below mg); edges not listed there are farther than the slack from the whole cell. */

/* 1 if the segment [u, w] meets the box [x0, x1] x [y0, y1] (Liang-Barsky) */
static int seg_meets_box(sk_vec2 u, sk_vec2 w, double x0, double y0, double x1, double y1)
{
    double t0 = 0.0, t1 = 1.0, p[4], q[4];
    int k;
    p[0] = u.x - w.x; q[0] = u.x - x0;
    p[1] = w.x - u.x; q[1] = x1 - u.x;
    p[2] = u.y - w.y; q[2] = u.y - y0;
    p[3] = w.y - u.y; q[3] = y1 - u.y;
    for (k = 0; k < 4; k++) {
        if (p[k] == 0.0) {
            if (q[k] < 0.0) return 0;       /* parallel to this side, outside it */
        } else {
            double r = q[k] / p[k];
            if (p[k] < 0.0) { if (r > t1) return 0; if (r > t0) t0 = r; }
            else { if (r < t0) return 0; if (r < t1) t1 = r; }
        }
    }
    return 1;
}

/* The side raster of cell (i, j) into raster (cells in row-major order: those left of
   and below (i, j) are done). A group of sub-cells that no edge comes near, joined by
   sides, takes the side of a done neighbour sub-cell across the cell's left or lower
   side that no edge comes near either (the two together are clear of every edge), and
   otherwise that of one exact point-in-water test at a sub-cell centre. */
static void side_raster_cell(sk_edge_index *ix, int i, int j, unsigned char *raster)
{
    enum { NS = SK_IX_SUB * SK_IX_SUB, UNSET = 255, GROUP = 254 };
    const sk_map *m = ix->map;
    unsigned char code[NS], *out;
    int stack[NS], member[NS], c = j * ix->gx + i, k, q;
    double sub = ix->cell / SK_IX_SUB, mg = 2.0 * ix->eps, rg = mg + 1e-6 * sub;
    double cx0 = ix->origin.x + (double)i * ix->cell, cy0 = ix->origin.y + (double)j * ix->cell;
    if (ix->cell_start[c] == ix->cell_start[c + 1]) {
        /* no edge near: the reference point's side, if the cell has one */
        unsigned char v = !ix->cell_refok[c] ? 3
                          : (unsigned char)sk_winding_water(ix->cell_wb[c], ix->cell_wl[c]);
        memset(code, v, sizeof code);
    } else {
        memset(code, UNSET, sizeof code);
        for (k = ix->cell_start[c]; k < ix->cell_start[c + 1]; k++) {
            int e = ix->cell_edges[k], si, sj, si0, si1, sj0, sj1;
            sk_vec2 u = m->v[ix->edge_a[e]], w = m->v[ix->edge_b[e]];
            /* the sub-cells the edge's box grown by mg overlaps (grown by 1e-6 of a
               sub-cell more, far above the rounding of the quotients), then the clip */
            si0 = (int)floor(((u.x < w.x ? u.x : w.x) - rg - cx0) / sub);
            si1 = (int)floor(((u.x < w.x ? w.x : u.x) + rg - cx0) / sub);
            sj0 = (int)floor(((u.y < w.y ? u.y : w.y) - rg - cy0) / sub);
            sj1 = (int)floor(((u.y < w.y ? w.y : u.y) + rg - cy0) / sub);
            si0 = si0 < 0 ? 0 : si0;
            sj0 = sj0 < 0 ? 0 : sj0;
            si1 = si1 > SK_IX_SUB - 1 ? SK_IX_SUB - 1 : si1;
            sj1 = sj1 > SK_IX_SUB - 1 ? SK_IX_SUB - 1 : sj1;
            for (sj = sj0; sj <= sj1; sj++)
                for (si = si0; si <= si1; si++) {
                    double x0 = cx0 + (double)si * sub, y0 = cy0 + (double)sj * sub;
                    if (code[sj * SK_IX_SUB + si] != 2 &&
                        seg_meets_box(u, w, x0 - mg, y0 - mg, x0 + sub + mg, y0 + sub + mg))
                        code[sj * SK_IX_SUB + si] = 2;
                }
        }
        /* the groups of sub-cells no edge comes near */
        for (q = 0; q < NS; q++) {
            int top = 0, nm = 0, v = -1, l;
            if (code[q] != UNSET) continue;
            code[q] = GROUP;
            stack[top++] = q;
            while (top > 0) {
                int z = stack[--top], zi = z % SK_IX_SUB, zj = z / SK_IX_SUB, nb[4];
                member[nm++] = z;
                if (v < 0 && zi == 0 && i > 0) {
                    int s = sk_edge_index_sub_code(raster, c - 1, zj * SK_IX_SUB + SK_IX_SUB - 1);
                    if (s < 2) v = s;
                }
                if (v < 0 && zj == 0 && j > 0) {
                    int s = sk_edge_index_sub_code(raster, c - ix->gx, (SK_IX_SUB - 1) * SK_IX_SUB + zi);
                    if (s < 2) v = s;
                }
                nb[0] = zi > 0 ? z - 1 : -1;
                nb[1] = zi < SK_IX_SUB - 1 ? z + 1 : -1;
                nb[2] = zj > 0 ? z - SK_IX_SUB : -1;
                nb[3] = zj < SK_IX_SUB - 1 ? z + SK_IX_SUB : -1;
                for (l = 0; l < 4; l++)
                    if (nb[l] >= 0 && code[nb[l]] == UNSET) { code[nb[l]] = GROUP; stack[top++] = nb[l]; }
            }
            if (v < 0)
                v = sk_edge_index_point_in_water(
                    ix, sk_v2(cx0 + ((double)(q % SK_IX_SUB) + 0.5) * sub,
                              cy0 + ((double)(q / SK_IX_SUB) + 0.5) * sub));
            for (l = 0; l < nm; l++) code[member[l]] = (unsigned char)v;
        }
    }
    out = raster + (size_t)SK_IX_SUB_BYTES * (size_t)c;
    memset(out, 0, SK_IX_SUB_BYTES);
    for (q = 0; q < NS; q++) out[q >> 2] |= (unsigned char)(code[q] << (2 * (q & 3)));
}

skerry_status sk_edge_index_build(sk_edge_index *ix, const sk_map *m, sk_arena *a)
{
    ix_geom g;
    size_t cells;
    int *fill, k, e, i, j, c;
    long entries;
    if (!ix || !m || !a) return SKERRY_E_ARG;
    memset(ix, 0, sizeof *ix);
    if (!plan_grid(m, &g)) return SKERRY_E_ARG;
    ix->map = m;
    ix->ne = g.ne;
    ix->gx = g.gx;
    ix->gy = g.gy;
    ix->cell = g.cell;
    ix->origin = g.origin;
    ix->eps = g.eps;
    ix->inv_cell = 1.0 / g.cell;
    cells = (size_t)g.gx * (size_t)g.gy;
    ix->edge_a = SK_NEW(a, int, g.ne > 0 ? g.ne : 1);
    ix->edge_b = SK_NEW(a, int, g.ne > 0 ? g.ne : 1);
    ix->edge_ring = SK_NEW(a, int, g.ne > 0 ? g.ne : 1);
    ix->stamp = SK_NEWZ(a, unsigned, g.ne > 0 ? g.ne : 1);
    ix->cell_start = SK_NEWZ(a, int, cells + 1);
    if (!ix->edge_a || !ix->edge_b || !ix->edge_ring || !ix->stamp || !ix->cell_start)
        return SKERRY_E_NOMEM;
    for (k = 0, e = 0; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        for (i = 0; i < r->n; i++, e++) {
            ix->edge_a[e] = r->first + i;
            ix->edge_b[e] = r->first + (i + 1 < r->n ? i + 1 : 0);
            ix->edge_ring[e] = k;
        }
    }
    /* CSR: count, prefix sums, fill */
    entries = count_entries(ix, ix->cell_start + 1);
    if (entries > 0x7fffffffL - 1) return SKERRY_E_NOMEM;
    for (c = 0; c < (int)cells; c++) ix->cell_start[c + 1] += ix->cell_start[c];
    ix->cell_edges = SK_NEW(a, int, entries > 0 ? entries : 1);
    fill = SK_NEW(a, int, cells);
    if (!ix->cell_edges || !fill) return SKERRY_E_NOMEM;
    memcpy(fill, ix->cell_start, sizeof(int) * cells);
    for (e = 0; e < ix->ne; e++) {
        cell_it it;
        if (!ci_begin(&it, ix, m->v[ix->edge_a[e]], m->v[ix->edge_b[e]], ix->eps)) continue;
        while (ci_next(&it, &c)) ix->cell_edges[fill[c]++] = e;
    }
    /* reference points, propagated along each row from the left of the grid */
    ix->cell_ref = SK_NEW(a, sk_vec2, cells);
    ix->cell_wl = SK_NEW(a, int, cells);
    ix->cell_wb = SK_NEW(a, signed char, cells);
    ix->cell_refok = SK_NEWZ(a, unsigned char, cells);
    if (!ix->cell_ref || !ix->cell_wl || !ix->cell_wb || !ix->cell_refok)
        return SKERRY_E_NOMEM;
    for (j = 0; j < ix->gy; j++) {
        sk_vec2 prev = row_start(ix, j);
        int prev_i = 0, wb = 0, wl = 0;
        for (i = 0; i < ix->gx; i++) {
            sk_vec2 q;
            int db, dl;
            c = j * ix->gx + i;
            ix->cell_wb[c] = 0;
            ix->cell_wl[c] = 0;
            ix->cell_ref[c] = sk_v2(0, 0);
            if (!find_ref(ix, i, j, &q)) continue;
            if (!cross_count(ix, prev, q, j, prev_i, i, 0, &db, &dl)) continue; /* cannot happen */
            wb += db;
            wl += dl;
            ix->cell_ref[c] = q;
            ix->cell_wb[c] = (signed char)(wb > 100 ? 100 : wb < -100 ? -100 : wb);
            ix->cell_wl[c] = wl;
            ix->cell_refok[c] = 1;
            prev = q;
            prev_i = i;
        }
    }
    return SKERRY_OK;
}

size_t sk_edge_index_sides_bytes(const sk_edge_index *ix)
{
    if (!ix || !ix->map) return 0;
    return al((size_t)SK_IX_SUB_BYTES * (size_t)ix->gx * (size_t)ix->gy);
}

skerry_status sk_edge_index_build_sides(sk_edge_index *ix, sk_arena *a)
{
    unsigned char *raster;
    int i, j;
    if (!ix || !ix->map || !ix->cell_start || !a) return SKERRY_E_ARG;
    ix->sub_side = NULL;
    raster = SK_NEW(a, unsigned char, (size_t)SK_IX_SUB_BYTES * (size_t)ix->gx * (size_t)ix->gy);
    if (!raster) return SKERRY_E_NOMEM;
    for (j = 0; j < ix->gy; j++)
        for (i = 0; i < ix->gx; i++) side_raster_cell(ix, i, j, raster);
    ix->sub_side = raster;    /* set last: side_raster_cell's own queries do not use it */
    return SKERRY_OK;
}

int sk_edge_index_winding(sk_edge_index *ix, sk_vec2 p, int boundary_only, int *wb, int *wl)
{
    int i, j, c, i0, db, dl, b0 = 0, l0 = 0;
    sk_vec2 r;
    double gxw, gyh;
    *wb = 0;
    *wl = 0;
    if (!ix || !ix->map || !finite2(p)) return 0;
    gxw = (double)ix->gx * ix->cell;
    gyh = (double)ix->gy * ix->cell;
    if (p.x - ix->origin.x < 0.0 || p.x - ix->origin.x > gxw ||
        p.y - ix->origin.y < 0.0 || p.y - ix->origin.y > gyh)
        return 1;                      /* outside the grid: outside every ring */
    i = cell_of(p.x - ix->origin.x, ix->cell, ix->gx);
    j = cell_of(p.y - ix->origin.y, ix->cell, ix->gy);
    /* nearest cell of the row at or left of i with a reference point */
    for (i0 = i; i0 >= 0; i0--) if (ix->cell_refok[j * ix->gx + i0]) break;
    if (i0 >= 0) {
        c = j * ix->gx + i0;
        r = ix->cell_ref[c];
        b0 = ix->cell_wb[c];
        l0 = ix->cell_wl[c];
    } else {
        r = row_start(ix, j);
        i0 = 0;
    }
    if (!cross_count(ix, r, p, j, i0, i, boundary_only, &db, &dl)) return 0;
    *wb = b0 + db;
    *wl = boundary_only ? 0 : l0 + dl;
    return 1;
}

int sk_edge_index_point_in_water(sk_edge_index *ix, sk_vec2 p)
{
    int wb, wl;
    if (!sk_edge_index_winding(ix, p, 0, &wb, &wl)) return 0;
    return sk_winding_water(wb, wl);
}

/* ---- the segment query ---------------------------------------------------------- */
typedef struct segq {
    sk_vec2 a, b;
    double cl, cl2, x0, x1, y0, y1;  /* the segment's box inflated by cl */
    double lx, ly, l2, far;      /* b - a, |b - a|^2 (0: a = b), the side margin */
} segq;

/* 1 if edge e blocks the segment query q: its box comes within cl of the segment's
   box (exact comparisons), and then the two touch (sk_seg_intersect) or one of the
   four end-to-segment squared distances is below cl^2.
   Side filter: when both ends u, w of the edge lie on one side of the segment's
   line, farther than m = cl + 1e-6 m plus 1e-9 of the coordinate differences
   involved (|b - a|, |u - a|, |w - a| in the 1-norm) as computed (the distances
   are cp / |b - a| and cq / |b - a|, compared by sign and through squares,
   cp^2 > m^2 |b - a|^2: no root, no division; all that rounds by about 1e-15 of
   those differences; segments shorter than 1e-6 m skip the filter), they are that
   far exactly: the exact orientations of u and w are equal and nonzero
   (sk_seg_intersect is 0) and all four end-to-segment distances exceed cl + 1e-6 m
   plus 1e-9 of the differences, far above the rounding of the squared distances
   (about 1e-15 of the squared differences), so each computed one is >= cl^2. The
   edge then passes the test, as the full test would find. */
static int edge_blocks(const sk_edge_index *ix, int e, const segq *q)
{
    sk_vec2 u = ix->map->v[ix->edge_a[e]], w = ix->map->v[ix->edge_b[e]];
    if ((u.x < w.x ? w.x : u.x) < q->x0 || (u.x < w.x ? u.x : w.x) > q->x1 ||
        (u.y < w.y ? w.y : u.y) < q->y0 || (u.y < w.y ? u.y : w.y) > q->y1)
        return 0;
    if (q->l2 >= 1e-12) {
        double ux = u.x - q->a.x, uy = u.y - q->a.y, wx = w.x - q->a.x, wy = w.y - q->a.y;
        double cp = q->lx * uy - q->ly * ux, cq = q->lx * wy - q->ly * wx;
        double m = q->far + 1e-9 * (fabs(ux) + fabs(uy) + fabs(wx) + fabs(wy));
        double t = m * m * q->l2;
        if (((cp > 0.0 && cq > 0.0) || (cp < 0.0 && cq < 0.0)) && cp * cp > t && cq * cq > t)
            return 0;
    }
    if (sk_seg_intersect(q->a, q->b, u, w)) return 1;
    /* sk_seg_seg_dist2_apart < cl^2, i.e. one of its four distances is (stops at the
       first) */
    return q->cl > 0.0 &&
           (sk_seg_point_dist2(q->a, q->b, u) < q->cl2 ||
            sk_seg_point_dist2(q->a, q->b, w) < q->cl2 ||
            sk_seg_point_dist2(u, w, q->a) < q->cl2 || sk_seg_point_dist2(u, w, q->b) < q->cl2);
}


int sk_edge_index_segment_blocker(sk_edge_index *ix, sk_vec2 a, sk_vec2 b, double clearance_m,
                                  const int *hints, int nhints)
{
    cell_it it;
    segq q;
    unsigned st;
    int c, k;
    double cl = clearance_m > 0.0 ? clearance_m : 0.0, dx = b.x - a.x, dy = b.y - a.y;
    if (!ix || !ix->map || !finite2(a) || !finite2(b) || !isfinite(cl)) return -2;
    q.a = a; q.b = b;
    q.cl = cl; q.cl2 = cl * cl;
    q.x0 = (a.x < b.x ? a.x : b.x) - cl; q.x1 = (a.x < b.x ? b.x : a.x) + cl;
    q.y0 = (a.y < b.y ? a.y : b.y) - cl; q.y1 = (a.y < b.y ? b.y : a.y) + cl;
    q.lx = dx; q.ly = dy;
    q.l2 = dx * dx + dy * dy;
    q.far = cl + 1e-6 + 1e-9 * (fabs(dx) + fabs(dy));
    for (k = 0; k < nhints; k++)        /* any edge that blocks is an answer */
        if (hints[k] >= 0 && hints[k] < ix->ne && edge_blocks(ix, hints[k], &q)) return hints[k];
    if (!ci_begin(&it, ix, a, b, cl + ix->eps)) return -1;
    st = next_stamp(ix);
    while (ci_next(&it, &c)) {
        for (k = ix->cell_start[c]; k < ix->cell_start[c + 1]; k++) {
            int ed = ix->cell_edges[k];
            if (ix->stamp[ed] == st) continue;
            ix->stamp[ed] = st;
            if (edge_blocks(ix, ed, &q)) return ed;
        }
    }
    return -1;
}

int sk_edge_index_segment_clear(sk_edge_index *ix, sk_vec2 a, sk_vec2 b, double clearance_m)
{
    return sk_edge_index_segment_blocker(ix, a, b, clearance_m, NULL, 0) == -1;
}

int sk_edge_index_point_free(sk_edge_index *ix, sk_vec2 p, double clearance_m)
{
    const sk_map *m;
    cell_it it;
    unsigned st;
    int c, k;
    double cl = clearance_m > 0.0 ? clearance_m : 0.0, cl2 = cl * cl;
    if (!ix || !ix->map || !isfinite(cl)) return 0;
    if (!sk_edge_index_point_in_water(ix, p)) return 0;
    if (cl == 0.0) return 1;
    m = ix->map;
    if (!ci_begin(&it, ix, p, p, cl + ix->eps)) return 1;
    st = next_stamp(ix);
    while (ci_next(&it, &c)) {
        for (k = ix->cell_start[c]; k < ix->cell_start[c + 1]; k++) {
            int e = ix->cell_edges[k];
            if (ix->stamp[e] == st) continue;
            ix->stamp[e] = st;
            if (sk_seg_point_dist2(m->v[ix->edge_a[e]], m->v[ix->edge_b[e]], p) < cl2)
                return 0;
        }
    }
    return 1;
}

/* Rings of cells around p's cell, nearest first. Ring k's cells are at least
   (k - 1) * cell + (distance from p to the nearest side of its own cell) away, so the
   search stops once that exceeds the best distance; inside a ring, a cell whose box
   is farther than the best distance is skipped, and so is an edge whose bounding box
   is. */
double sk_edge_index_point_dist(sk_edge_index *ix, sk_vec2 p, double max_r)
{
    const sk_map *m;
    double best2, fi, fj, rx, ry, edge0, cs;
    int ci, cj, k, kmax, i, j, kk;
    unsigned st;
    if (!ix || !ix->map || !finite2(p)) return 0.0;
    if (!(max_r > 0.0)) return max_r > 0.0 ? max_r : 0.0;
    m = ix->map;
    cs = ix->cell;
    best2 = max_r * max_r;
    rx = p.x - ix->origin.x;
    ry = p.y - ix->origin.y;
    fi = floor(rx / cs);
    fj = floor(ry / cs);
    ci = fi < -1.0 ? -1 : fi > (double)ix->gx ? ix->gx : (int)fi;
    cj = fj < -1.0 ? -1 : fj > (double)ix->gy ? ix->gy : (int)fj;
    /* distance from p to the nearest side of cell (ci, cj); 0 when p lies outside
       the clamped cell (far outside the grid), which only weakens the bound */
    {
        double ox = rx - (double)ci * cs, oy = ry - (double)cj * cs;
        edge0 = ox < cs - ox ? ox : cs - ox;
        if (oy < edge0) edge0 = oy;
        if (cs - oy < edge0) edge0 = cs - oy;
        if (!(edge0 > 0.0)) edge0 = 0.0;
    }
    kmax = ix->gx + ix->gy + 2;
    st = next_stamp(ix);
    for (k = 0; k <= kmax; k++) {
        if (k >= 1) {
            double lb = (double)(k - 1) * cs + edge0;
            if (lb * lb >= best2) break;
        }
        for (j = cj - k; j <= cj + k; j++) {
            int step;
            double gy;
            if (j < 0 || j >= ix->gy) continue;
            gy = ry < (double)j * cs ? (double)j * cs - ry
               : ry > (double)(j + 1) * cs ? ry - (double)(j + 1) * cs : 0.0;
            if (gy * gy >= best2) continue;
            step = (j == cj - k || j == cj + k || k == 0) ? 1 : 2 * k;
            for (i = ci - k; i <= ci + k; i += step) {
                int c;
                double gx;
                if (i < 0 || i >= ix->gx) continue;
                gx = rx < (double)i * cs ? (double)i * cs - rx
                   : rx > (double)(i + 1) * cs ? rx - (double)(i + 1) * cs : 0.0;
                if (gx * gx + gy * gy >= best2) continue;     /* cell box too far */
                c = j * ix->gx + i;
                for (kk = ix->cell_start[c]; kk < ix->cell_start[c + 1]; kk++) {
                    int e = ix->cell_edges[kk];
                    sk_vec2 u, w;
                    double d2, bx, by;
                    if (ix->stamp[e] == st) continue;
                    ix->stamp[e] = st;
                    u = m->v[ix->edge_a[e]];
                    w = m->v[ix->edge_b[e]];
                    bx = p.x < (u.x < w.x ? u.x : w.x) ? (u.x < w.x ? u.x : w.x) - p.x
                       : p.x > (u.x < w.x ? w.x : u.x) ? p.x - (u.x < w.x ? w.x : u.x) : 0.0;
                    by = p.y < (u.y < w.y ? u.y : w.y) ? (u.y < w.y ? u.y : w.y) - p.y
                       : p.y > (u.y < w.y ? w.y : u.y) ? p.y - (u.y < w.y ? w.y : u.y) : 0.0;
                    if (bx * bx + by * by >= best2) continue;  /* edge box too far */
                    d2 = sk_seg_point_dist2(u, w, p);
                    if (d2 < best2) best2 = d2;
                }
            }
        }
        if (ci - k <= 0 && ci + k >= ix->gx - 1 && cj - k <= 0 && cj + k >= ix->gy - 1)
            break;                      /* every cell visited */
    }
    return best2 < max_r * max_r ? sqrt(best2) : max_r;
}

int sk_edge_index_pairs(sk_edge_index *ix, int (*fn)(void *ctx, int e1, int e2), void *ctx)
{
    const sk_map *m;
    int e1, c, k, rc;
    if (!ix || !ix->map || !fn) return 0;
    m = ix->map;
    for (e1 = 0; e1 < ix->ne; e1++) {
        cell_it it;
        unsigned st;
        if (!ci_begin(&it, ix, m->v[ix->edge_a[e1]], m->v[ix->edge_b[e1]], ix->eps)) continue;
        st = next_stamp(ix);
        while (ci_next(&it, &c)) {
            for (k = ix->cell_start[c]; k < ix->cell_start[c + 1]; k++) {
                int e2 = ix->cell_edges[k];
                if (e2 <= e1 || ix->stamp[e2] == st) continue;
                ix->stamp[e2] = st;
                rc = fn(ctx, e1, e2);
                if (rc) return rc;
            }
        }
    }
    return 0;
}
