/* SPDX-License-Identifier: BSD-3-Clause */
/* Charts and other vector maps through GDAL/OGR (tools only; the core never sees GDAL).
 *
 * chart_load() reads any vector dataset OGR opens (S-57 ENC cells with their updates
 * applied, Shapefile, GeoPackage, GeoJSON, ...), reprojects every layer to WGS84 and
 * then to the local NED frame about the map's origin with the library's geo API
 * (skerry_geo_to_ned), and returns a skerry_map_desc for skerry_set_map().
 *
 * S-57 (nautical charts, driver "S57", UPDATES=APPLY so the .001, .002, ... update
 * files beside the base cell are applied in order). For a vessel of draft T and an
 * under-keel clearance K the no-go set is the union (GEOS through OGR) of
 *   LNDARE                                  land (areas; points and lines grown)
 *   DEPARE, DRGARE with DRVAL1 < T + K       shallow depth and dredged areas
 *                  (DRVAL1 missing counts as shallow: nothing is assumed deep)
 *   UNSARE                                  unsurveyed areas
 *   OBSTRN, WRECKS, UWTROC with VALSOU unknown or < T + K
 *   SLCONS                                  shoreline constructions (piers, walls)
 * where points and lines are grown to small polygons of radius point_radius_m.
 * The water boundary is the outer ring of the cell's coverage (M_COVR with
 * CATCOV = 1); holes of the coverage are no-go; the no-go set is clipped to the
 * coverage shrunk by CHART_EDGE_INSET_M, so no land vertex can land on or outside
 * the boundary by rounding (the strip left is far narrower than any clearance).
 * A chart without M_COVR is an error that says what to do.
 *
 * Other formats: every Polygon/MultiPolygon of every layer is land, the boundary
 * is the lon/lat box of all land grown by margin_m (a rectangle in NED, as the
 * GeoJSON reader makes it). Lines (a coastline not closed into polygons), points,
 * coordinates that are not lon/lat (projected metres without a CRS, lat/lon
 * swapped) are errors that name the layer and feature and say what to do.
 *
 * Origin: the caller's (opt->has_origin), else the centre of the lon/lat box of the
 * coverage (charts) or of all land (other formats).
 *
 * Memory: malloc (tools); chart_free() releases it. Errors: -1 and one sentence in
 * err naming the file, the layer and feature and the reason. */
#ifndef SKERRY_TOOLS_CHART_H
#define SKERRY_TOOLS_CHART_H
#include <stddef.h>
#include <stdio.h>
#include "skerry.h"

#define CHART_EDGE_INSET_M 0.5
#define CHART_MAX_LAYERS 12
#define CHART_MIN_HOLE_M2 1.0   /* merged holes smaller than this are filled */

typedef struct chart_options {
    double draft_m;          /* vessel draft T, m (charts: must be > 0) */
    double under_keel_m;     /* under-keel clearance K, m */
    double point_radius_m;   /* radius of the polygon a point or line hazard becomes */
    double margin_m;         /* other formats: the land box grown by this, m */
    int has_origin;          /* 1: lat0_deg/lon0_deg below are the origin */
    double lat0_deg, lon0_deg;
} chart_options;

void chart_options_default(chart_options *o);   /* T 0, K 0.5, radius 10, margin 0 */

typedef struct chart_layer_stat {
    char name[12];
    int features;            /* features read from the layer */
    int nogo;                /* of them, taken into the no-go set */
    int grown;               /* of those, points or lines grown to polygons */
    int unknown_depth;       /* of those, no depth given (VALSOU / DRVAL1 missing) */
    double min_depth_m;      /* shallowest depth of a no-go feature (NAN: none) */
} chart_layer_stat;

/* A depth area for pictures: ring(s) of one DEPARE/DRGARE polygon and its DRVAL1. */
typedef struct chart_area {
    int first_ring, nrings;  /* into shade_rings (first: outer, the rest holes) */
    double drval1_m;         /* NAN if not given */
    int dredged;             /* 1: DRGARE */
} chart_area;

typedef struct chart_map {
    skerry_map_desc desc;    /* has_origin 1; points into pts/rings/source */
    skerry_point *pts;
    skerry_ring *rings;
    char source[256];
    char driver[32];         /* OGR driver short name, e.g. "S57", "ESRI Shapefile" */
    int is_chart;            /* 1: an S-57 cell (the no-go rules above) */
    double safety_depth_m;   /* T + K (charts) */
    chart_layer_stat layers[CHART_MAX_LAYERS];
    int nlayers;
    int npolygons, nholes, nland_vertices;
    int boundary_vertices;
    long raw_nogo_vertices;  /* charts: vertices of the no-go features as read (points
                                count 1), before growing, merging and clipping */
    int slivers[2];          /* charts: holes < CHART_MIN_HOLE_M2 filled; land polygons
                                < CHART_MIN_HOLE_M2 (those < 1e-3 m^2 left out) */
    int coverage_parts_ignored; /* M_COVR parts apart from the largest (reported) */
    double bbox_lonlat[4];   /* lon_min, lat_min, lon_max, lat_max of the boundary */
    int origin_source;       /* 2: options, 0: centre of the box */
    /* depth areas (charts) for shading */
    chart_area *areas; int nareas;
    skerry_ring *shade_rings; int nshade_rings;
    skerry_point *shade_pts; int nshade_pts;
    double read_ms, build_ms; /* OGR reading + reprojection; union and clipping */
} chart_map;

/* 1 if plan_cli should read path through GDAL by default: S-57 cells (*.000),
   Shapefiles, GeoPackages, FlatGeobuf, GML, KML, or a directory. */
int chart_is_gdal_path(const char *path);

int chart_load(const char *path, const chart_options *opt, chart_map *out, char *err,
               size_t errcap);
void chart_free(chart_map *m);

/* Writes a map (any desc: boundary first, land rings each followed by their holes)
   as skerry map text (docs/map-format.md), %.17g so it reads back bit for bit. A
   comment block (may be NULL; each line prefixed with '#') goes first. */
int chart_write_map_text(FILE *f, const skerry_map_desc *d, const char *comment);

/* DRVAL1 of the depth or dredged area holding p (charts; the shallower where areas
   overlap; NAN if the area gives none) and whether it is dredged: 1 if one holds p. */
int chart_depth_at(const chart_map *cm, skerry_point p, double *drval1_m, int *dredged);

/* The deepest way from a to b through the chart's depth areas (tools/chart_passage.c):
   on a grid of cell_m (about 2.5 million cells over the chart, at least 20 m), the
   largest DRVAL1 D such that water at least D deep joins a and b (8-connected cells;
   cells no depth area covers are closed), and on that way the longest stretch only D
   deep: its length and middle. Clearance and point hazards are not considered, only
   depth areas. found 0: the ends are not joined through charted water at any depth
   (ends_charted 0: an end lies outside every depth area). */
typedef struct chart_passage {
    int ends_charted, found;
    double depth_m;          /* D, m */
    skerry_point at;         /* middle of the longest stretch of the way only D deep */
    double stretch_m;        /* its length, m (grid steps) */
    double cell_m;           /* grid cell size, m */
} chart_passage;
/* 0 (out filled), or -1: no depth areas or out of memory. */
int chart_find_passage(const chart_map *cm, skerry_point a, skerry_point b,
                       chart_passage *out);

#endif
