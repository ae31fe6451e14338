/* SPDX-License-Identifier: BSD-3-Clause */
/* plan_cli's chart and geo options, kept out of plan_cli.c (which calls these hooks):
 *
 *   --draft M, --under-keel M      the vessel's draft (else draft_m of --vessel) and the
 *                                  under-keel clearance (default 0.5 m): the no-go depth
 *   --hazard-radius M              radius of point/line hazards grown to polygons (10 m)
 *   --origin LAT,LON               origin of the local frame (maps read through GDAL,
 *                                  GeoJSON without metadata)
 *   --margin M                     the land box grown by M for maps without a stated box
 *   --map-reader auto|gdal|builtin  how --map is read (auto: GDAL for charts, Shapefile,
 *                                  GeoPackage, ...; the built-in reader for GeoJSON and
 *                                  skerry text)
 *   --export-map FILE              the map as built (after the chart rules) as skerry text
 *   --mission FILE, --mission-tolerance M   QGC WPL 110 waypoints (tools/mission.h)
 *   --gpx FILE                     the trajectory as a GPX track with times
 */
#ifndef SKERRY_TOOLS_CLI_CHARTS_H
#define SKERRY_TOOLS_CLI_CHARTS_H
#include <stddef.h>
#include "skerry.h"
#include "chart.h"
#include "output.h"
#include "svg.h"

typedef struct cx_opts {
    int has_draft, has_under_keel, has_radius, has_margin, has_origin;
    double draft_m, under_keel_m, radius_m, margin_m, origin[2];
    int reader;                 /* 0 auto, 1 gdal, 2 built-in */
    const char *export_map, *mission, *gpx;
    double mission_tol_m;       /* default 2 m */
    int has_departure; double departure_unix_s;   /* --departure (GPX times) */
    int quiet;                  /* --quiet: no progress lines */
    const char *overlay[4];     /* --overlay CSV[=LABEL]: tracks drawn on a map-only SVG */
    int n_overlay;
    int graticule;              /* --graticule yes: on the plan SVG too */
    const char *map_credit;     /* set by plan_cli, not an option: the map's attribution
                                   (OSM maps), written into --export-map */
} cx_opts;

extern const char *const cx_usage_text;   /* appended to plan_cli --help */
void cx_init(cx_opts *c);
/* 1 if name (e.g. "--draft") is one of the options above. */
int cx_is_option(const char *name);
/* Parses one option's value; 0, or -1 after printing "plan_cli: ..." on stderr. */
int cx_parse_option(cx_opts *c, const char *name, const char *val);

/* 1 if --map is to be read through GDAL (chart_load). */
int cx_use_gdal(const cx_opts *c, const char *path);
/* Reads the map through GDAL with the options; the draft from --draft or else
   draft_m of the vessel file (vessel_path may be NULL). 0 or -1 with err. */
int cx_load(const cx_opts *c, const char *path, const char *vessel_path, chart_map *cm,
            char *err, size_t cap);
/* One progress line per contributing layer (to stderr unless quiet). */
void cx_print_layers(const chart_map *cm);

/* The extra members of the JSON summary: "origin", "start_ll", "goal_ll" and, for
   maps read through GDAL, "chart" (driver, safety depth, per-layer counts; for an S-57
   chart "route_depth": null, or when route_blocked the deepest way between the ends,
   chart_find_passage: deepest_way_m, blocks (below the no-go depth), where it is only
   that deep: lat_deg, lon_deg, north_m, east_m, stretch_m, and grid_m). */
typedef struct cx_summary {
    const chart_map *chart;      /* NULL: not read through GDAL */
    int has_origin; double lat0_deg, lon0_deg;
    skerry_pose start, goal;
    int has_ends;
    int route_blocked;           /* 1: the plan found no route: chart.route_depth is filled */
} cx_summary;
void cx_write_json(json_w *w, const void *cx_summary_ptr);

/* plan_cli --map M without a start and goal (tools/chart_svg.c): prints the extent
   (metres and lat/lon), writes --svg (the map, depth areas shaded for charts, a lat/lon
   graticule) and --export-map. Returns a plan_cli exit code (0, 3 or 6). */
int cx_map_only(const cx_opts *c, const skerry_map_desc *d, const chart_map *cm,
                const char *name, const char *svg_path, const char *credit);
/* The layer a plan SVG of a chart draws under the land (tools/chart_svg.c): the depth
   areas shaded by DRVAL1 as on the map-only picture, their legend and the NOAA note;
   the no-go set over them at 0.8 opacity. 1 if cm is a chart with depth areas, else 0
   (ul cleared). ul points into cm. */
int cx_svg_underlay(const chart_map *cm, svg_layer *ul);
/* After planning: --export-map (md: the map as the planner checked it) and, for a
   usable plan, --mission and --gpx of the trajectory (or the warm start with steps
   2). All or nothing: on an error the files already written are removed. 0 or -1. */
int cx_write_outputs(const cx_opts *c, const skerry_map_desc *md, const chart_map *cm,
                     const char *name, const skerry_result *res, int ok_plan,
                     double lat0_deg, double lon0_deg);
/* After a failed plan on a chart: one line naming the depth that blocks it. what is
   "start" or "goal" (the end lies in water shallower than the no-go depth) or "route"
   (the deepest way through the depth areas, chart_find_passage: the depth that blocks
   it and where, or that depth does not). Nothing for other maps. */
void cx_explain_chart(const chart_map *cm, const char *what, const skerry_pose *start,
                      const skerry_pose *goal);
/* --start-ll / --goal-ll outside the map whose swap lies inside: -1 after saying so. */
int cx_check_ll(const skerry_map_desc *d, const char *opt, const double *ll);
/* A chart scenarios file's draft and under-keel clearance (-1: not stated) against
   the depth the chart was read for: a note on stderr when they differ. */
void cx_note_scenario_draft(const chart_map *cm, double draft_m, double under_keel_m,
                            int quiet);
/* Writes --export-map (the map d as skerry text, a note on its source first). */
int cx_export_map(const cx_opts *c, const skerry_map_desc *d, const chart_map *cm,
                  const char *name);

#endif
