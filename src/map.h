/* SPDX-License-Identifier: BSD-3-Clause */
/* The map model inside the pool: a water boundary and land polygons with holes. */
#ifndef SK_MAP_H
#define SK_MAP_H
#include "skerry.h"
#include "text.h"
#include "geom.h"
#include "arena.h"

typedef struct sk_ring {
    int first, n;          /* vertices v[first .. first+n-1], closing vertex implicit */
    int kind;              /* skerry_ring_kind */
    int poly;              /* land polygon index (-1 for the boundary) */
    sk_vec2 bmin, bmax;    /* bounding box */
} sk_ring;

typedef struct sk_map {
    int nv;  sk_vec2 *v;        /* all vertices */
    int nring; sk_ring *ring;   /* ring 0 is the boundary */
    int npoly;                  /* land polygons (LAND rings) */
    int nholes;
    int repaired_duplicates;
    sk_vec2 bmin, bmax;         /* bounding box of the boundary */
    int has_origin; double lat0_deg, lon0_deg;
} sk_map;

/* Validates desc and copies it into the arena (orientation normalised: boundary and
   land shells counter-clockwise in the x-y (north-east) plane, holes clockwise;
   boundary moved to ring 0). On error fills err (source, line/feature, ring, vertex,
   reason) and returns SKERRY_E_MAP, SKERRY_E_NOMEM or SKERRY_E_ARG. */
skerry_status sk_map_build(sk_map *m, sk_arena *a, const skerry_map_desc *desc,
                           skerry_error *err);

/* 1 if p lies inside the boundary and outside all land (holes count as water). */
int sk_map_in_water(const sk_map *m, sk_vec2 p);

/* Parses the skerry map text format into a desc allocated in the arena. */
skerry_status sk_map_parse_text(sk_arena *a, const char *text, size_t len,
                                const char *source, skerry_map_desc *desc,
                                skerry_error *err);

/* Formats an error message (own formatter: no printf in the core). */
void sk_error_set(skerry_error *e, skerry_status st, const char *source, int line,
                  int feature, int ring, int vertex, const char *reason);


/* Largest |coordinate| sk_map_build accepts, m. */
#define SK_MAP_COORD_MAX 1e7
/* Rings with |area| below this, m^2, are rejected as zero-area slivers. */
#define SK_MAP_MIN_AREA 1e-6

#endif
