/* SPDX-License-Identifier: BSD-3-Clause */
/* Test support: real maps and brute-force oracles; see maps.h. */
#include "maps.h"
#include "predicates.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int finish(sup_map *sm, skerry_error *err)
{
    size_t m0;
    int st = sk_map_build(&sm->map, &sm->arena, &sm->gj.desc, err);
    if (st != SKERRY_OK) return st;
    sm->map_bytes = sk_arena_mark(&sm->arena);
    m0 = sm->map_bytes;
    st = sk_edge_index_build(&sm->ix, &sm->map, &sm->arena);
    if (st == SKERRY_OK) st = sk_edge_index_build_sides(&sm->ix, &sm->arena);  /* as skerry_set_map */
    if (st != SKERRY_OK) {
        sk_error_set(err, (skerry_status)st, sm->gj.desc.source, 0, -1, -1, -1,
                     "edge index or side raster build failed");
        return st;
    }
    sm->ix_bytes = sk_arena_mark(&sm->arena) - m0;
    return 0;
}

static int alloc_pool(sup_map *sm, const skerry_map_desc *d)
{
    size_t need = (size_t)(d->npts + 16) * 512 + (size_t)d->nrings * 256 + SUP_MAP_SPARE_BYTES;
    sm->pool = malloc(need);
    if (!sm->pool) return 0;
    sk_arena_init(&sm->arena, sm->pool, need);
    return 1;
}

int sup_map_load(sup_map *sm, const char *path, skerry_error *err)
{
    int st;
    memset(sm, 0, sizeof *sm);
    st = geojson_load_file(path, NULL, &sm->gj, err);
    if (st != SKERRY_OK) return st;
    if (!alloc_pool(sm, &sm->gj.desc)) { geojson_free(&sm->gj); return SKERRY_E_NOMEM; }
    st = finish(sm, err);
    if (st != 0) sup_map_free(sm);
    return st;
}

int sup_map_from_desc(sup_map *sm, const skerry_map_desc *desc, skerry_error *err)
{
    int st;
    memset(sm, 0, sizeof *sm);
    sm->gj.desc = *desc;
    if (!alloc_pool(sm, desc)) return SKERRY_E_NOMEM;
    st = finish(sm, err);
    if (st != 0) { free(sm->pool); memset(sm, 0, sizeof *sm); }
    return st;
}

void sup_map_free(sup_map *sm)
{
    if (!sm) return;
    if (sm->gj.pts || sm->gj.rings) geojson_free(&sm->gj);
    free(sm->pool);
    memset(sm, 0, sizeof *sm);
}

int sup_load_geojson(const char *path, sk_arena *a, sk_map *m, geojson_map *gj,
                     skerry_error *err)
{
    int st = geojson_load_file(path, NULL, gj, err);
    if (st != SKERRY_OK) return st;
    st = sk_map_build(m, a, &gj->desc, err);
    if (st != SKERRY_OK) geojson_free(gj);
    return st;
}

/* ---- oracles ----------------------------------------------------------------- */
#define EDGE(m, r, k, A, B) do { const sk_ring *R_ = &(m)->ring[r]; \
    A = (m)->v[R_->first + (k)]; B = (m)->v[R_->first + ((k) + 1 < R_->n ? (k) + 1 : 0)]; } while (0)

static int osign(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    double pa[2], pb[2], pc[2], o;
    pa[0] = a.x; pa[1] = a.y; pb[0] = b.x; pb[1] = b.y; pc[0] = c.x; pc[1] = c.y;
    o = sk_orient2d(pa, pb, pc);
    return (o > 0) - (o < 0);
}

int sup_brute_on_edge(const sk_map *m, sk_vec2 p)
{
    int r, k;
    for (r = 0; r < m->nring; r++)
        for (k = 0; k < m->ring[r].n; k++) {
            sk_vec2 a, b;
            EDGE(m, r, k, a, b);
            if (p.x < (a.x < b.x ? a.x : b.x) || p.x > (a.x > b.x ? a.x : b.x)) continue;
            if (p.y < (a.y < b.y ? a.y : b.y) || p.y > (a.y > b.y ? a.y : b.y)) continue;
            if (osign(a, b, p) == 0) return 1;
        }
    return 0;
}

double sup_brute_point_dist(const sk_map *m, sk_vec2 p)
{
    int r, k;
    double best = INFINITY;
    for (r = 0; r < m->nring; r++)
        for (k = 0; k < m->ring[r].n; k++) {
            sk_vec2 a, b;
            double d2;
            EDGE(m, r, k, a, b);
            d2 = sk_seg_point_dist2(a, b, p);
            if (d2 < best) best = d2;
        }
    return sqrt(best);
}

int sup_brute_segment_clear(const sk_map *m, sk_vec2 a, sk_vec2 b, double clearance_m)
{
    int r, k;
    double c2 = clearance_m > 0 ? clearance_m * clearance_m : 0.0;
    for (r = 0; r < m->nring; r++)
        for (k = 0; k < m->ring[r].n; k++) {
            sk_vec2 u, w;
            EDGE(m, r, k, u, w);
            if (sk_seg_intersect(a, b, u, w)) return 0;
            if (c2 > 0 && sk_seg_seg_dist2(a, b, u, w) < c2) return 0;
        }
    return 1;
}

/* parity of crossings of the ray from p towards -y (west) with ring r: written with
   a different ray direction than the core on purpose */
static int ring_contains(const sk_map *m, int r, sk_vec2 p)
{
    int k, in = 0;
    for (k = 0; k < m->ring[r].n; k++) {
        sk_vec2 a, b;
        EDGE(m, r, k, a, b);
        if ((a.x > p.x) != (b.x > p.x)) {
            /* crossing of the line x = p.x at y < p.y: p is left of an edge going +x */
            int s = osign(a, b, p);
            if (b.x > a.x ? s > 0 : s < 0) in = !in;
        }
    }
    return in;
}

int sup_brute_in_water(const sk_map *m, sk_vec2 p)
{
    int r, h;
    if (!ring_contains(m, 0, p)) return 0;
    for (r = 1; r < m->nring; r++) {
        int in_hole = 0;
        if (m->ring[r].kind != SKERRY_RING_LAND || !ring_contains(m, r, p)) continue;
        for (h = r + 1; h < m->nring && m->ring[h].kind == SKERRY_RING_HOLE; h++)
            if (ring_contains(m, h, p)) in_hole = 1;
        if (!in_hole) return 0;
    }
    return 1;
}

double sup_rand01(unsigned long long *s)
{
    unsigned long long x = *s ? *s : 0x9E3779B97F4A7C15ULL;
    x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
    *s = x;
    return (double)((x * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}
