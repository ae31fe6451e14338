/* SPDX-License-Identifier: BSD-3-Clause */
/* The deepest way between two points of a chart (see chart.h, chart_find_passage).
 *
 * The depth areas (DEPARE, DRGARE) are rasterised at cell centres onto a grid over the
 * chart's boundary (even-odd over each area's rings, scanline by scanline; where areas
 * overlap the shallower wins, as in the no-go union). Cells no depth area covers
 * (land, unsurveyed, outside the coverage) are closed at every depth. Depths are few
 * and discrete on a chart (US4MD81M: nine DRVAL1 values), so the deepest way is found
 * by a binary search over those values: the largest depth D for which a flood fill
 * (8-connected) from the start through cells at least D deep reaches the goal. A
 * breadth-first path at D then shows where the way is only D deep; the longest such
 * stretch is reported. Tools only (malloc). */
#include "chart.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CLOSED (-INFINITY)
#define MAX_CELLS 2500000.0   /* grid size bound: 17 bytes a cell, about 45 MB of work */
#define MIN_CELL_M 20.0

typedef struct xing { int row; double x; } xing;

static int xing_cmp(const void *a, const void *b)
{
    const xing *p = a, *q = b;
    if (p->row != q->row) return p->row < q->row ? -1 : 1;
    return p->x < q->x ? -1 : p->x > q->x;
}

typedef struct grid {
    double n0, e0, h;   /* south-west corner, cell size (m) */
    int nx, ny;         /* columns (east), rows (north) */
    float *d;           /* depth of each cell, CLOSED where no depth area */
} grid;

/* Fills the cells of one area (rings [first, first + nrings) of the shade set). */
static int raster_area(grid *g, const chart_map *cm, const chart_area *a, xing **buf,
                       size_t *cap)
{
    size_t n = 0, k;
    int r, i;
    float v = isnan(a->drval1_m) ? (float)CLOSED : (float)a->drval1_m;
    for (r = 0; r < a->nrings; r++) {   /* crossings of every edge with the row centres */
        const skerry_ring *ring = &cm->shade_rings[a->first_ring + r];
        for (i = 0; i < ring->count; i++) {
            const skerry_point *p = &cm->shade_pts[ring->first + i];
            const skerry_point *q = &cm->shade_pts[ring->first + (i + 1) % ring->count];
            double lo = fmin(p->north_m, q->north_m), hi = fmax(p->north_m, q->north_m);
            int j0 = (int)ceil((lo - g->n0) / g->h - 0.5);
            int j1 = (int)ceil((hi - g->n0) / g->h - 0.5);
            int j;
            if (j0 < 0) j0 = 0;
            if (j1 > g->ny) j1 = g->ny;
            for (j = j0; j < j1; j++) {   /* centres in [lo, hi): each crossing once */
                double y = g->n0 + (j + 0.5) * g->h;
                if (n == *cap) {
                    size_t nc = *cap ? 2 * *cap : 4096;
                    xing *nb = realloc(*buf, nc * sizeof *nb);
                    if (!nb) return -1;
                    *buf = nb;
                    *cap = nc;
                }
                (*buf)[n].row = j;
                (*buf)[n].x = p->east_m + (q->east_m - p->east_m) * (y - p->north_m) /
                                              (q->north_m - p->north_m);
                n++;
            }
        }
    }
    qsort(*buf, n, sizeof **buf, xing_cmp);
    for (k = 0; k + 1 < n; k += 2) {   /* even-odd: inside between pairs of a row */
        const xing *s = &(*buf)[k], *t = &(*buf)[k + 1];
        int c0, c1, c;
        if (s->row != t->row) { k--; continue; }   /* unpaired (degenerate ring): skip one */
        c0 = (int)ceil((s->x - g->e0) / g->h - 0.5);
        c1 = (int)ceil((t->x - g->e0) / g->h - 0.5);
        if (c0 < 0) c0 = 0;
        if (c1 > g->nx) c1 = g->nx;
        for (c = c0; c < c1; c++) {   /* overlapping areas: the shallower wins */
            float *cell = &g->d[(size_t)s->row * (size_t)g->nx + (size_t)c];
            if (isnan(*cell) || v < *cell) *cell = v;
        }
    }
    return 0;
}

/* 8-connected search from s through cells >= level; 1 if t is reached, par[] then
   holds the way back (par[s] = s). layered 0: a plain flood fill. layered 1: a way that
   crosses the fewest cells only level deep (0-1 breadth-first search in layers: deeper
   cells cost nothing, cells at the level cost one), so that the stretch reported is
   where the deeper water is really cut, not wherever a shortest path happens to run;
   next is then a second work array of the grid's size. */
static int search(const grid *g, float level, int s, int t, int layered, int *queue,
                  int *next, int *par, unsigned char *seen)
{
    size_t ncell = (size_t)g->nx * (size_t)g->ny, nq = 0, nn = 0, head;
    memset(seen, 0, ncell);
    queue[nq++] = s;
    seen[s] = 1;
    par[s] = s;
    while (nq > 0) {
        for (head = 0; head < nq; head++) {   /* this layer, closed over deeper cells */
            int c = queue[head], cx = c % g->nx, cy = c / g->nx, dx, dy;
            if (c == t) return 1;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int x = cx + dx, y = cy + dy, q;
                    if ((!dx && !dy) || x < 0 || y < 0 || x >= g->nx || y >= g->ny) continue;
                    q = y * g->nx + x;
                    if (seen[q] || g->d[q] < level) continue;
                    seen[q] = 1;
                    par[q] = c;
                    if (!layered || g->d[q] > level) queue[nq++] = q;   /* same layer */
                    else next[nn++] = q;                 /* one more cell only level deep */
                }
        }
        memcpy(queue, next, nn * sizeof *queue);
        nq = nn;
        nn = 0;
    }
    return 0;
}

static int float_cmp(const void *a, const void *b)
{
    float p = *(const float *)a, q = *(const float *)b;
    return p < q ? -1 : p > q;
}

static int cell_of(const grid *g, skerry_point p)
{
    int x = (int)floor((p.east_m - g->e0) / g->h), y = (int)floor((p.north_m - g->n0) / g->h);
    if (x < 0 || y < 0 || x >= g->nx || y >= g->ny) return -1;
    return y * g->nx + x;
}

int chart_find_passage(const chart_map *cm, skerry_point a, skerry_point b,
                       chart_passage *out)
{
    double bb[4] = { 1e300, -1e300, 1e300, -1e300 };
    grid g;
    float *levels = NULL, cap_level;
    int *queue = NULL, *next = NULL, *par = NULL, nlev = 0, i, s, t, lo, hi, rc = -1;
    unsigned char *seen = NULL;
    xing *xb = NULL;
    size_t xcap = 0, ncell;
    memset(out, 0, sizeof *out);
    out->depth_m = NAN;
    if (!cm || cm->nareas < 1 || cm->nshade_pts < 3) return -1;
    for (i = 0; i < cm->nshade_pts; i++) {
        const skerry_point *p = &cm->shade_pts[i];
        bb[0] = fmin(bb[0], p->north_m); bb[1] = fmax(bb[1], p->north_m);
        bb[2] = fmin(bb[2], p->east_m); bb[3] = fmax(bb[3], p->east_m);
    }
    g.h = sqrt((bb[1] - bb[0]) * (bb[3] - bb[2]) / MAX_CELLS);
    if (!(g.h >= MIN_CELL_M)) g.h = MIN_CELL_M;
    g.n0 = bb[0] - g.h;
    g.e0 = bb[2] - g.h;
    g.ny = (int)ceil((bb[1] - bb[0]) / g.h) + 2;
    g.nx = (int)ceil((bb[3] - bb[2]) / g.h) + 2;
    ncell = (size_t)g.nx * (size_t)g.ny;
    out->cell_m = g.h;
    g.d = malloc(ncell * sizeof *g.d);
    queue = malloc(ncell * sizeof *queue);
    next = malloc(ncell * sizeof *next);
    par = malloc(ncell * sizeof *par);
    seen = malloc(ncell);
    levels = malloc((size_t)cm->nareas * sizeof *levels);
    if (!g.d || !queue || !next || !par || !seen || !levels) goto done;
    for (i = 0; i < (int)ncell; i++) g.d[i] = NAN;   /* not yet covered */
    for (i = 0; i < cm->nareas; i++) {
        if (raster_area(&g, cm, &cm->areas[i], &xb, &xcap) != 0) goto done;
        if (!isnan(cm->areas[i].drval1_m)) levels[nlev++] = (float)cm->areas[i].drval1_m;
    }
    for (i = 0; i < (int)ncell; i++)
        if (isnan(g.d[i])) g.d[i] = (float)CLOSED;   /* land, unsurveyed, uncharted */
    s = cell_of(&g, a);
    t = cell_of(&g, b);
    rc = 0;
    if (s < 0 || t < 0 || g.d[s] == (float)CLOSED || g.d[t] == (float)CLOSED) goto done;
    out->ends_charted = 1;
    /* distinct depths up to the shallower end's (no way is deeper than its ends) */
    cap_level = fminf(g.d[s], g.d[t]);
    qsort(levels, (size_t)nlev, sizeof *levels, float_cmp);
    {
        int m = 0;
        for (i = 0; i < nlev; i++)
            if (levels[i] <= cap_level && (m == 0 || levels[i] != levels[m - 1]))
                levels[m++] = levels[i];
        nlev = m;
    }
    if (nlev == 0 || !search(&g, levels[0], s, t, 0, queue, next, par, seen)) goto done;
    lo = 0;
    hi = nlev - 1;
    while (lo < hi) {   /* largest index whose level still joins s and t */
        int mid = (lo + hi + 1) / 2;
        if (search(&g, levels[mid], s, t, 0, queue, next, par, seen)) lo = mid;
        else hi = mid - 1;
    }
    out->found = 1;
    out->depth_m = levels[lo];
    for (i = 0; i < cm->nareas; i++)   /* the chart's own value, not its float */
        if ((float)cm->areas[i].drval1_m == levels[lo]) {
            out->depth_m = cm->areas[i].drval1_m;
            break;
        }
    /* the way at that depth with the fewest cells only that deep (t back to s), and
       on it the longest stretch of such cells: where the deeper water is cut */
    search(&g, levels[lo], s, t, 1, queue, next, par, seen);
    {
        int np = 0, c = t, k, best0 = 0, best1 = -1;
        double len = 0.0, best = -1.0;
        for (;;) {   /* the path into queue[], t first */
            queue[np++] = c;
            if (c == s) break;
            c = par[c];
        }
        for (k = 0; k < np; k++) {
            int k0 = k;
            if (g.d[queue[k]] > levels[lo]) continue;
            len = g.h;
            while (k + 1 < np && g.d[queue[k + 1]] <= levels[lo]) {
                int p0 = queue[k], p1 = queue[k + 1];
                int diag = p0 % g.nx != p1 % g.nx && p0 / g.nx != p1 / g.nx;
                len += diag ? g.h * 1.4142135623730951 : g.h;
                k++;
            }
            if (len > best) { best = len; best0 = k0; best1 = k; }
        }
        c = queue[(best0 + best1) / 2];
        out->stretch_m = best;
        out->at.north_m = g.n0 + (c / g.nx + 0.5) * g.h;
        out->at.east_m = g.e0 + (c % g.nx + 0.5) * g.h;
    }
done:
    free(g.d);
    free(queue);
    free(next);
    free(par);
    free(seen);
    free(levels);
    free(xb);
    return rc;
}

static int in_ring(const skerry_point *p, const skerry_ring *r, double n, double e)
{
    int i, j, c = 0;
    for (i = 0, j = r->count - 1; i < r->count; j = i++) {
        const skerry_point *a = &p[r->first + i], *b = &p[r->first + j];
        if ((a->north_m > n) != (b->north_m > n) &&
            e < (b->east_m - a->east_m) * (n - a->north_m) / (b->north_m - a->north_m) +
                a->east_m)
            c = !c;
    }
    return c;
}

int chart_depth_at(const chart_map *cm, skerry_point p, double *drval1_m, int *dredged)
{
    int i, j, found = 0;
    for (i = 0; cm && i < cm->nareas; i++) {
        const chart_area *a = &cm->areas[i];
        int in;
        if (a->nrings < 1) continue;
        in = in_ring(cm->shade_pts, &cm->shade_rings[a->first_ring], p.north_m, p.east_m);
        for (j = 1; in && j < a->nrings; j++)
            if (in_ring(cm->shade_pts, &cm->shade_rings[a->first_ring + j], p.north_m,
                        p.east_m))
                in = 0;
        /* overlapping areas: the shallower counts (as in the no-go union) */
        if (in && (!found || isnan(a->drval1_m) || a->drval1_m < *drval1_m)) {
            *drval1_m = a->drval1_m;
            *dredged = a->dredged;
            found = 1;
        }
    }
    return found;
}
