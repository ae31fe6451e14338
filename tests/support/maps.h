/* SPDX-License-Identifier: BSD-3-Clause */
/* Test support: load the real maps of maps/ (GeoJSON) into an sk_map and its edge
 * index, and brute-force oracles over all map edges (independent of the edge grid).
 *
 * Typical use in a test (cwd is tests/, so paths are "../maps/..."):
 *
 *     sup_map sm;
 *     skerry_error err;
 *     assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm.geojson", &err), 0);
 *     ... sm.map (sk_map), sm.ix (sk_edge_index), sm.arena (has room left: use it for
 *         your own allocations; sup_map_load leaves SUP_MAP_SPARE_BYTES free) ...
 *     sup_map_free(&sm);
 *
 * Memory: heap (tests only). Everything is freed by sup_map_free. */
#ifndef SK_TEST_SUPPORT_MAPS_H
#define SK_TEST_SUPPORT_MAPS_H
#include <stddef.h>
#include "map.h"
#include "edge_index.h"
#include "geojson.h"

/* free arena bytes sup_map_load leaves after the map and the index */
#define SUP_MAP_SPARE_BYTES ((size_t)64 << 20)

typedef struct sup_map {
    geojson_map gj;            /* the GeoJSON import (desc in NED, counts, origin) */
    unsigned char *pool;       /* malloc'ed arena buffer */
    sk_arena arena;            /* map + index live at its start; the rest is free */
    sk_map map;                /* built by sk_map_build */
    sk_edge_index ix;          /* built by sk_edge_index_build */
    size_t map_bytes;          /* arena bytes taken by the map */
    size_t ix_bytes;           /* arena bytes taken by the edge index */
} sup_map;

/* Loads a GeoJSON map, validates it (sk_map_build) and indexes it. Returns 0, or
   the skerry_status of the failing stage (err filled; nothing to free). */
int sup_map_load(sup_map *sm, const char *path, skerry_error *err);
/* The same from an in-memory skerry_map_desc (e.g. a parsed text map). */
int sup_map_from_desc(sup_map *sm, const skerry_map_desc *desc, skerry_error *err);
void sup_map_free(sup_map *sm);

/* Lower level: GeoJSON file -> sk_map in the caller's arena. gj receives the import
   (free it with geojson_free; the sk_map does not point into it). Returns 0 or the
   failing status. */
int sup_load_geojson(const char *path, sk_arena *a, sk_map *m, geojson_map *gj,
                     skerry_error *err);

/* ---- brute-force oracles over every edge of m (boundary included) ---------------- */
/* exact: p lies on some edge */
int sup_brute_on_edge(const sk_map *m, sk_vec2 p);
/* min distance from p to all edges */
double sup_brute_point_dist(const sk_map *m, sk_vec2 p);
/* 1 iff [a,b] touches no edge (sk_seg_intersect) and every edge is >= clearance away
   (sk_seg_seg_dist2): the definition sk_edge_index_segment_clear must match */
int sup_brute_segment_clear(const sk_map *m, sk_vec2 a, sk_vec2 b, double clearance_m);
/* in water by crossing parity per ring, written independently of sk_map_in_water:
   inside the boundary and, for every land polygon, outside its shell or inside one
   of its holes. Meaningless for p on an edge (check sup_brute_on_edge first). */
int sup_brute_in_water(const sk_map *m, sk_vec2 p);

/* a small deterministic RNG (xorshift64*) for tests: uniform in [0, 1) */
double sup_rand01(unsigned long long *state);

#endif
