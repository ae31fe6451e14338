/* SPDX-License-Identifier: BSD-3-Clause */
/* GeoJSON (RFC 7946) map import and the equirectangular projection of maps/README.md.
 *
 * Reads a FeatureCollection of Polygon / MultiPolygon features in WGS84 lon/lat (also
 * a bare Feature or a bare Polygon / MultiPolygon geometry) into a skerry_map_desc in
 * the local NED frame, in metres:
 *
 *   north = R (lat - lat0) pi/180,   east = R cos(lat0) (lon - lon0) pi/180,
 *   R = 6371008.8 m.
 *
 * Origin (lat0, lon0): the caller's override (geojson_options), else the file's
 * foreign member metadata.origin {lon, lat}, else the centre of the bounding box.
 * Boundary (ring 0 of the desc): the lon/lat box metadata.bbox_lonlat, else the
 * top-level "bbox", else the bounding box of all feature coordinates, projected
 * (a rectangle in NED). When land reaches beyond a stated box (the bundled clean
 * maps have vertices 1e-7 deg, about 6 mm, outside theirs) the box is grown to hold
 * all land and bbox_grown is set: land is never cut or moved. Each Polygon (and each part of a MultiPolygon) becomes one
 * LAND ring followed by its HOLE rings; the closing position of each ring is dropped.
 * source_feature of each ring is the 0-based index in "features" (0 for a bare
 * Feature or geometry), source_line is 0.
 *
 * Nothing is dropped or clamped: a feature that is not a (Multi)Polygon, a null
 * geometry, a ring that is not closed or has fewer than 4 positions, a position that
 * is not an array of 2 or 3 numbers, a latitude outside [-90, 90] or a longitude
 * outside [-180, 180] is an error (SKERRY_E_PARSE) whose message names the file,
 * the feature and the reason. Geometric validity (self-intersections, ...) is left
 * to sk_map_build / skerry_set_map.
 *
 * Memory: malloc (tools only); geojson_free() releases it. */
#ifndef SKERRY_TOOLS_GEOJSON_H
#define SKERRY_TOOLS_GEOJSON_H
#include <stddef.h>
#include "skerry.h"

#define GEOJSON_EARTH_RADIUS_M 6371008.8

typedef struct geojson_options {
    int has_origin;               /* 1: use lat0_deg/lon0_deg below as the origin */
    double lat0_deg, lon0_deg;
} geojson_options;

typedef struct geojson_map {
    skerry_map_desc desc;         /* points into pts/rings/source below; has_origin = 1 */
    skerry_point *pts;            /* desc.npts vertices (malloc) */
    skerry_ring *rings;           /* desc.nrings rings, rings[0] = boundary (malloc) */
    int nfeatures;                /* features read */
    int npolygons;                /* land polygons (LAND rings) */
    int nholes;                   /* HOLE rings */
    int nland_vertices;           /* vertices of LAND and HOLE rings (closing ones dropped) */
    double bbox_lonlat[4];        /* boundary box: lon_min, lat_min, lon_max, lat_max */
    int bbox_source;              /* 2: metadata.bbox_lonlat, 1: top-level bbox, 0: features */
    int bbox_grown;               /* 1: land reached beyond the stated box, which was
                                     grown to hold it (see bbox_lonlat) */
    int origin_source;            /* 2: options, 1: metadata.origin, 0: bbox centre */
    int osm_credit;               /* 1 if the metadata mentions OpenStreetMap */
    char source[256];             /* name used in messages (desc.source points here) */
} geojson_map;

/* Parses len bytes of GeoJSON text (no NUL terminator needed). opt may be NULL.
   On failure out is empty (nothing to free) and err says why. */
skerry_status geojson_load(const char *text, size_t len, const char *source,
                           const geojson_options *opt, geojson_map *out, skerry_error *err);
/* Reads the file at path and calls geojson_load with source = path. */
skerry_status geojson_load_file(const char *path, const geojson_options *opt,
                                geojson_map *out, skerry_error *err);
void geojson_free(geojson_map *m);

/* WGS84 degrees -> local NED metres about (lat0, lon0), and back. */
void geojson_project(double lat0_deg, double lon0_deg, double lat_deg, double lon_deg,
                     double *north_m, double *east_m);
void geojson_unproject(double lat0_deg, double lon0_deg, double north_m, double east_m,
                       double *lat_deg, double *lon_deg);

#endif
