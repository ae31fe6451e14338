/* SPDX-License-Identifier: BSD-3-Clause */
/* The planner: loading a map into the map region of the pool, map queries,
   and the roadmap of the last plan call. */
#include "planner_int.h"
#include <string.h>

static void capacity_error(skerry_error *err, const char *source, const char *what,
                           long have, const char *limit, long max)
{
    char reason[160];
    sk_strbuf sb;
    sk_sb_init(&sb, reason, sizeof reason);
    sk_sb_str(&sb, "the map has ");
    sk_sb_int(&sb, have);
    sk_sb_str(&sb, " ");
    sk_sb_str(&sb, what);
    sk_sb_str(&sb, ", more than skerry_limits.");
    sk_sb_str(&sb, limit);
    sk_sb_str(&sb, " = ");
    sk_sb_int(&sb, max);
    sk_error_set(err, SKERRY_E_CAPACITY, source, 0, -1, -1, -1, reason);
}

static void copy_source(char *dst, size_t cap, const char *src)
{
    sk_strbuf sb;
    sk_sb_init(&sb, dst, cap);
    if (src) sk_sb_str(&sb, src);
}

/* Forget the map (and with it every plan result): the arena is empty again. */
static void unload(skerry_planner *p)
{
    p->has_map = 0;
    p->rm_valid = 0;
    p->map_mark = 0;
    p->map_bytes = 0;
    p->work_mark = 0;
    memset(p->prev, 0, sizeof p->prev);   /* no previous plan on another map */
    p->prev_cur = 0;
    p->map_pts = NULL;
    p->map_rings = NULL;
    p->map_source[0] = '\0';
    memset(&p->map, 0, sizeof p->map);
    memset(&p->ix, 0, sizeof p->ix);
    sk_arena_reset(&p->arena, 0);
    p->arena.failed = 0;
    p->arena.allocs = 0;
}

/* Builds the map from desc on top of whatever the arena holds now. On failure the
   planner is left without a map. */
static skerry_status build_from_desc(skerry_planner *p, const skerry_map_desc *d,
                                     skerry_error *err)
{
    skerry_status st;
    int i;
    if (!d || (d->npts > 0 && !d->pts) || (d->nrings > 0 && !d->rings) ||
        d->npts < 0 || d->nrings < 0) {
        sk_error_set(err, SKERRY_E_ARG, d ? d->source : NULL, 0, -1, -1, -1,
                     "the map description has NULL arrays or negative counts");
        unload(p);
        return SKERRY_E_ARG;
    }
    if (d->npts > p->lim.max_map_vertices) {
        capacity_error(err, d->source, "vertices", d->npts, "max_map_vertices",
                       p->lim.max_map_vertices);
        unload(p);
        return SKERRY_E_CAPACITY;
    }
    if (d->nrings > p->lim.max_map_rings) {
        capacity_error(err, d->source, "rings", d->nrings, "max_map_rings",
                       p->lim.max_map_rings);
        unload(p);
        return SKERRY_E_CAPACITY;
    }
    p->map_desc_npts = d->npts;
    p->map_desc_nrings = d->nrings;
    st = sk_map_build(&p->map, &p->arena, d, err);
    if (st != SKERRY_OK) { unload(p); return st; }
    st = sk_edge_index_build(&p->ix, &p->map, &p->arena);
    if (st == SKERRY_OK) st = sk_edge_index_build_sides(&p->ix, &p->arena);
    if (st != SKERRY_OK) {
        sk_error_set(err, st, d->source, 0, -1, -1, -1,
                     st == SKERRY_E_NOMEM ? "the pool ran out while building the edge index"
                                          : "the edge index could not be built");
        unload(p);
        return st;
    }
    p->map_pts = SK_NEW(&p->arena, skerry_point, p->map.nv > 0 ? p->map.nv : 1);
    p->map_rings = SK_NEW(&p->arena, skerry_ring, p->map.nring > 0 ? p->map.nring : 1);
    if (!p->map_pts || !p->map_rings) {
        sk_error_set(err, SKERRY_E_NOMEM, d->source, 0, -1, -1, -1,
                     "the pool ran out while storing the map");
        unload(p);
        return SKERRY_E_NOMEM;
    }
    for (i = 0; i < p->map.nv; i++) {
        p->map_pts[i].north_m = p->map.v[i].x;
        p->map_pts[i].east_m = p->map.v[i].y;
    }
    for (i = 0; i < p->map.nring; i++) {
        p->map_rings[i].kind = (skerry_ring_kind)p->map.ring[i].kind;
        p->map_rings[i].first = p->map.ring[i].first;
        p->map_rings[i].count = p->map.ring[i].n;
        p->map_rings[i].source_line = 0;
        p->map_rings[i].source_feature = -1;
    }
    copy_source(p->map_source, sizeof p->map_source, d->source);
    p->map_mark = sk_arena_mark(&p->arena);
    p->map_bytes = p->map_mark;
    /* the two slots of the previous plan (replanning), outside the plan work */
    if (p->lim.max_intervals > 0 &&
        (sk_prev_init(&p->prev[0], p->lim.max_intervals, &p->arena) != SKERRY_OK ||
         sk_prev_init(&p->prev[1], p->lim.max_intervals, &p->arena) != SKERRY_OK)) {
        sk_error_set(err, SKERRY_E_NOMEM, d->source, 0, -1, -1, -1,
                     "the pool ran out while reserving the previous plan's slots");
        unload(p);
        return SKERRY_E_NOMEM;
    }
    p->prev_cur = 0;
    p->map_gen++;
    p->work_mark = sk_arena_mark(&p->arena);
    p->has_map = 1;
    if (err) skerry_error_clear(err);
    return SKERRY_OK;
}

skerry_status skerry_set_map(skerry_planner *p, const skerry_map_desc *map,
                             skerry_error *err)
{
    skerry_error local;
    if (!err) err = &local;
    skerry_error_clear(err);
    if (!sk_planner_valid(p) || !map) {
        sk_error_set(err, SKERRY_E_ARG, map ? map->source : NULL, 0, -1, -1, -1,
                     "skerry_set_map: NULL or invalid planner or map");
        return SKERRY_E_ARG;
    }
    unload(p);
    return build_from_desc(p, map, err);
}

skerry_status skerry_load_map_text(skerry_planner *p, const char *text, size_t len,
                                   const char *source, skerry_error *err)
{
    skerry_error local;
    skerry_map_desc desc;
    skerry_status st;
    if (!err) err = &local;
    skerry_error_clear(err);
    if (!sk_planner_valid(p) || (!text && len > 0)) {
        sk_error_set(err, SKERRY_E_ARG, source, 0, -1, -1, -1,
                     "skerry_load_map_text: NULL or invalid planner or text");
        return SKERRY_E_ARG;
    }
    unload(p);
    /* The parsed description stays below the map in the region (the map is a
       validated copy of it); SK_MEM_PER_VERTEX/RING account for both. */
    memset(&desc, 0, sizeof desc);
    st = sk_map_parse_text(&p->arena, text ? text : "", len, source, &desc, err);
    if (st != SKERRY_OK) { unload(p); return st; }
    if (!desc.source) desc.source = source;
    return build_from_desc(p, &desc, err);
}

skerry_status skerry_get_map_info(const skerry_planner *p, skerry_map_info *mi)
{
    if (!sk_planner_valid(p) || !mi) return SKERRY_E_ARG;
    memset(mi, 0, sizeof *mi);
    if (!p->has_map) return SKERRY_E_NOMAP;
    mi->rings = p->map.nring;
    mi->land_polygons = p->map.npoly;
    mi->holes = p->map.nholes;
    mi->vertices = p->map.nv;
    mi->repaired_duplicates = p->map.repaired_duplicates;
    mi->bmin.north_m = p->map.bmin.x;
    mi->bmin.east_m = p->map.bmin.y;
    mi->bmax.north_m = p->map.bmax.x;
    mi->bmax.east_m = p->map.bmax.y;
    mi->has_origin = p->map.has_origin;
    mi->lat0_deg = p->map.lat0_deg;
    mi->lon0_deg = p->map.lon0_deg;
    return SKERRY_OK;
}

skerry_status skerry_get_map(const skerry_planner *p, skerry_map_desc *out)
{
    if (!sk_planner_valid(p) || !out) return SKERRY_E_ARG;
    memset(out, 0, sizeof *out);
    if (!p->has_map) return SKERRY_E_NOMAP;
    out->pts = p->map_pts;
    out->npts = p->map.nv;
    out->rings = p->map_rings;
    out->nrings = p->map.nring;
    out->has_origin = p->map.has_origin;
    out->lat0_deg = p->map.lat0_deg;
    out->lon0_deg = p->map.lon0_deg;
    out->source = p->map_source;
    return SKERRY_OK;
}

static int finite2(skerry_point q)
{
    /* x - x is 0 for finite x, NaN for inf and NaN */
    return (q.north_m - q.north_m) == 0.0 && (q.east_m - q.east_m) == 0.0;
}

/* The queries only touch the edge index's stamp scratch, which lives in the
   caller's (writable) buffer: casting const away is well defined here. One planner
   must not be queried from two threads at once. */
int skerry_point_is_free(const skerry_planner *p, skerry_point q, double clearance_m)
{
    skerry_planner *w = (skerry_planner *)p;
    if (!sk_planner_valid(p) || !p->has_map || !finite2(q)) return 0;
    if (!(clearance_m >= 0.0) || (clearance_m - clearance_m) != 0.0) return 0;
    return sk_edge_index_point_free(&w->ix, sk_v2(q.north_m, q.east_m), clearance_m);
}

int skerry_segment_is_free(const skerry_planner *p, skerry_point a, skerry_point b,
                           double clearance_m)
{
    skerry_planner *w = (skerry_planner *)p;
    sk_vec2 va, vb;
    if (!sk_planner_valid(p) || !p->has_map || !finite2(a) || !finite2(b)) return 0;
    if (!(clearance_m >= 0.0) || (clearance_m - clearance_m) != 0.0) return 0;
    va = sk_v2(a.north_m, a.east_m);
    vb = sk_v2(b.north_m, b.east_m);
    if (!sk_map_in_water(&p->map, va)) return 0;
    return sk_edge_index_segment_clear(&w->ix, va, vb, clearance_m);
}

skerry_status skerry_get_roadmap(const skerry_planner *p, const skerry_point **nodes,
                                 int *n_nodes, const int **edges, int *n_edges)
{
    if (!sk_planner_valid(p) || !nodes || !n_nodes || !edges || !n_edges) return SKERRY_E_ARG;
    *nodes = NULL; *n_nodes = 0; *edges = NULL; *n_edges = 0;
    if (!p->has_map) return SKERRY_E_NOMAP;
    if (!p->rm_valid) return SKERRY_OK;    /* no roadmap yet: empty */
    *nodes = p->rm_node;
    *n_nodes = p->rm_nn;
    *edges = p->rm_edge;
    *n_edges = p->rm_ne;
    return SKERRY_OK;
}
