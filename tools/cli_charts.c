/* SPDX-License-Identifier: BSD-3-Clause */
/* plan_cli's chart and geo options (see cli_charts.h). */
#define _POSIX_C_SOURCE 200809L
#include "cli_charts.h"
#include "skerry_stage.h"
#include "mission.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void cx_fail(const char *fmt, ...)
{
    va_list ap;
    fputs("plan_cli: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

const char *const cx_usage_text =
"\n"
"more outputs:\n"
"  --mission FILE        QGC WPL 110 waypoint file for an autopilot (ArduPilot, QGC):\n"
"                        waypoints within --mission-tolerance M (default 2) of the\n"
"                        trajectory, a speed change where the planned speed changes\n"
"  --gpx FILE            the trajectory as a GPX 1.1 track with times\n"
"  --export-map FILE     the map as built (charts: after the depth rules) as skerry\n"
"                        map text, for ports/baremetal/map2c\n"
"\n"
"charts and geo (docs/charts.md):\n"
"  --map CHART.000       S-57 ENC cells (updates applied), Shapefile, GeoPackage, ...\n"
"                        are read through GDAL; --map-reader gdal|builtin|auto\n"
"  --draft M             vessel draft (default: draft_m of --vessel; charts need one)\n"
"  --under-keel M        under-keel clearance (default 0.5): no-go below draft + this\n"
"  --hazard-radius M     point and line hazards become polygons of this radius (10)\n"
"  --origin LAT,LON      origin of the local frame (default: the map's, or its centre)\n"
"  --margin M            grow the land box by M for maps without a stated boundary\n"
"  --map FILE --svg F    without a start and goal: draw the map (depth shaded for\n"
"                        charts, lat/lon graticule) and print its extent\n"
"  --overlay CSV[=LABEL] with a map-only --svg: draw a plan_cli CSV track (its lat,lon\n"
"                        columns) over the map and zoom to the tracks (up to 4)\n"
"  --graticule yes|no    lat/lon graticule on the plan --svg (default no; map-only\n"
"                        pictures always have one)\n"
"  --departure TIME      GPX start time, UTC, YYYY-MM-DDTHH:MM:SSZ (default: now)\n";

void cx_init(cx_opts *c)
{
    memset(c, 0, sizeof *c);
    c->under_keel_m = 0.5;
    c->radius_m = 10.0;
    c->mission_tol_m = 2.0;
}

static const char *const cx_names[] = { "--draft", "--under-keel", "--hazard-radius",
    "--origin", "--margin", "--map-reader", "--export-map", "--mission",
    "--mission-tolerance", "--gpx", "--departure", "--overlay", "--graticule" };

int cx_is_option(const char *name)
{
    size_t i;
    for (i = 0; i < sizeof cx_names / sizeof cx_names[0]; i++)
        if (strcmp(name, cx_names[i]) == 0) return 1;
    return 0;
}

static int cx_num(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v) || errno == ERANGE) {
        cx_fail("%s: '%s' is not a finite number", opt, s);
        return -1;
    }
    if (!(v >= lo && v <= hi)) {
        cx_fail("%s: %s is out of range (must be %g..%g)", opt, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cx_parse_option(cx_opts *c, const char *name, const char *val)
{
    if (strcmp(name, "--draft") == 0) {
        if (cx_num(name, val, 0.01, 100.0, &c->draft_m)) return -1;
        c->has_draft = 1;
    } else if (strcmp(name, "--under-keel") == 0) {
        if (cx_num(name, val, 0.0, 100.0, &c->under_keel_m)) return -1;
        c->has_under_keel = 1;
    } else if (strcmp(name, "--hazard-radius") == 0) {
        if (cx_num(name, val, 0.1, 1000.0, &c->radius_m)) return -1;
        c->has_radius = 1;
    } else if (strcmp(name, "--margin") == 0) {
        if (cx_num(name, val, 0.0, 1e6, &c->margin_m)) return -1;
        c->has_margin = 1;
    } else if (strcmp(name, "--mission-tolerance") == 0) {
        if (cx_num(name, val, 0.01, 1000.0, &c->mission_tol_m)) return -1;
    } else if (strcmp(name, "--origin") == 0) {
        char buf[128], *comma;
        if (strlen(val) >= sizeof buf) {
            cx_fail("--origin: value too long");
            return -1;
        }
        strcpy(buf, val);
        comma = strchr(buf, ',');
        if (!comma) {
            cx_fail("--origin: '%s' must be LAT,LON (degrees)", val);
            return -1;
        }
        *comma = '\0';
        if (cx_num(name, buf, -1e9, 1e9, &c->origin[0]) ||
            cx_num(name, comma + 1, -1e9, 1e9, &c->origin[1]))
            return -1;
        if (fabs(c->origin[0]) > 90.0 && fabs(c->origin[0]) <= 180.0 &&
            fabs(c->origin[1]) <= 90.0) {
            cx_fail("--origin: %s has a latitude beyond 90 degrees: latitude and longitude "
                    "look swapped (the order is LAT,LON)", val);
            return -1;
        }
        if (!(fabs(c->origin[0]) < 89.9) || !(fabs(c->origin[1]) <= 180.0)) {
            cx_fail("--origin: %s is not a latitude,longitude (|lat| < 89.9, |lon| <= 180)",
                    val);
            return -1;
        }
        c->has_origin = 1;
    } else if (strcmp(name, "--map-reader") == 0) {
        if (strcmp(val, "auto") == 0) c->reader = 0;
        else if (strcmp(val, "gdal") == 0) c->reader = 1;
        else if (strcmp(val, "builtin") == 0) c->reader = 2;
        else {
            cx_fail("--map-reader: '%s' is not auto, gdal or builtin", val);
            return -1;
        }
    } else if (strcmp(name, "--export-map") == 0) {
        c->export_map = val;
    } else if (strcmp(name, "--mission") == 0) {
        c->mission = val;
    } else if (strcmp(name, "--gpx") == 0) {
        c->gpx = val;
    } else if (strcmp(name, "--graticule") == 0) {
        if (strcmp(val, "yes") == 0) c->graticule = 1;
        else if (strcmp(val, "no") == 0) c->graticule = 0;
        else {
            cx_fail("--graticule: '%s' is not yes or no", val);
            return -1;
        }
    } else if (strcmp(name, "--overlay") == 0) {
        if (c->n_overlay >= 4) {
            cx_fail("--overlay: at most 4 tracks");
            return -1;
        }
        c->overlay[c->n_overlay++] = val;
    } else if (strcmp(name, "--departure") == 0) {
        if (mission_parse_utc(val, &c->departure_unix_s) != 0) {
            cx_fail("--departure: '%s' is not a UTC time YYYY-MM-DDTHH:MM:SS[.sss]Z", val);
            return -1;
        }
        c->has_departure = 1;
    } else {
        cx_fail("internal: option %s not handled", name);
        return -1;
    }
    return 0;
}

int cx_use_gdal(const cx_opts *c, const char *path)
{
    if (c->reader == 1) return 1;
    if (c->reader == 2) return 0;
    if (c->has_margin) return 1;   /* --margin: a map without a stated box, through GDAL */
    return chart_is_gdal_path(path);
}

static char *cx_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t cap = 0, n = 0;
    if (!f) return NULL;
    for (;;) {
        size_t got;
        if (n + 4096 > cap) {
            char *nb;
            cap = cap ? 2 * cap : 65536;
            nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
        }
        got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0) break;
    }
    fclose(f);
    *len = n;
    return buf;
}

int cx_load(const cx_opts *c, const char *path, const char *vessel_path, chart_map *cm,
            char *err, size_t cap)
{
    chart_options co;
    chart_options_default(&co);
    co.under_keel_m = c->under_keel_m;
    co.point_radius_m = c->radius_m;
    co.margin_m = c->margin_m;
    if (c->has_origin) {
        co.has_origin = 1;
        co.lat0_deg = c->origin[0];
        co.lon0_deg = c->origin[1];
    }
    if (c->has_draft) {
        co.draft_m = c->draft_m;
    } else if (vessel_path) {   /* draft_m of the vessel file (it is parsed again later) */
        size_t len = 0;
        char *txt = cx_read_file(vessel_path, &len);
        skerry_vessel_params vp;
        skerry_error e;
        skerry_error_clear(&e);
        if (txt && skerry_vessel_parse(&vp, txt, len, vessel_path, &e) == SKERRY_OK)
            co.draft_m = vp.draft_m;
        free(txt);   /* a bad vessel file is reported where it is read */
    }
    return chart_load(path, &co, cm, err, cap);
}

void cx_print_layers(const chart_map *cm)
{
    int i;
    if (cm->is_chart)
        fprintf(stderr, "plan_cli: chart %s (S-57, updates applied): no-go depth %.2f m; "
                "boundary from M_COVR (%d vertices%s)\n", cm->source, cm->safety_depth_m,
                cm->boundary_vertices, cm->coverage_parts_ignored ? ", smaller coverage "
                "parts left out" : "");
    for (i = 0; i < cm->nlayers; i++) {
        const chart_layer_stat *s = &cm->layers[i];
        char depth[64] = "";
        if (!s->features) continue;
        if (!isnan(s->min_depth_m))
            snprintf(depth, sizeof depth, ", shallowest %.1f m", s->min_depth_m);
        fprintf(stderr, "plan_cli:   layer %-8s %5d features, %5d no-go (%d grown from "
                "points/lines, %d without depth%s)\n", s->name, s->features, s->nogo,
                s->grown, s->unknown_depth, depth);
    }
    fprintf(stderr, "plan_cli:   merged: %d land polygons, %d holes, %d vertices; read %.0f "
            "ms, build %.0f ms\n", cm->npolygons, cm->nholes, cm->nland_vertices,
            cm->read_ms, cm->build_ms);
}

static void cx_ll(json_w *w, const char *key, double lat0, double lon0, double n, double e)
{
    skerry_point q;
    double lat, lon;
    q.north_m = n;
    q.east_m = e;
    if (skerry_geo_from_ned(lat0, lon0, q, &lat, &lon) != SKERRY_OK) {
        jw_null(w, key);
        return;
    }
    jw_arr(w, key);
    jw_num(w, NULL, lat);
    jw_num(w, NULL, lon);
    jw_end(w);
}

/* "route_depth" of the chart summary (cli_charts.h): null unless the plan found no
   route; then the deepest way through the depth areas (chart_find_passage). */
static void route_depth_json(json_w *w, const chart_map *c, const cx_summary *s)
{
    skerry_point a, b;
    chart_passage pg;
    double lat, lon;
    a.north_m = s->start.north_m; a.east_m = s->start.east_m;
    b.north_m = s->goal.north_m; b.east_m = s->goal.east_m;
    if (!s->route_blocked || !s->has_ends || chart_find_passage(c, a, b, &pg) != 0 ||
        !pg.found) {
        jw_null(w, "route_depth");
        return;
    }
    skerry_geo_from_ned(c->desc.lat0_deg, c->desc.lon0_deg, pg.at, &lat, &lon);
    jw_obj(w, "route_depth");
    jw_num(w, "deepest_way_m", pg.depth_m);
    jw_bool(w, "blocks", pg.depth_m < c->safety_depth_m);
    jw_num(w, "lat_deg", lat);
    jw_num(w, "lon_deg", lon);
    jw_num(w, "north_m", pg.at.north_m);
    jw_num(w, "east_m", pg.at.east_m);
    jw_num(w, "stretch_m", pg.stretch_m);
    jw_num(w, "grid_m", pg.cell_m);
    jw_end(w);
}

void cx_write_json(json_w *w, const void *ctx)
{
    const cx_summary *s = (const cx_summary *)ctx;
    int i;
    if (!s) return;
    if (s->has_origin) {
        jw_obj(w, "origin");
        jw_num(w, "lat_deg", s->lat0_deg);
        jw_num(w, "lon_deg", s->lon0_deg);
        jw_end(w);
        if (s->has_ends) {
            cx_ll(w, "start_ll", s->lat0_deg, s->lon0_deg, s->start.north_m, s->start.east_m);
            cx_ll(w, "goal_ll", s->lat0_deg, s->lon0_deg, s->goal.north_m, s->goal.east_m);
        }
    } else {
        jw_null(w, "origin");
    }
    if (s->chart) {
        const chart_map *c = s->chart;
        jw_obj(w, "chart");
        jw_str(w, "driver", c->driver);
        jw_bool(w, "s57", c->is_chart);
        if (c->is_chart) jw_num(w, "no_go_depth_m", c->safety_depth_m);
        else jw_null(w, "no_go_depth_m");
        jw_int(w, "land_polygons", c->npolygons);
        jw_int(w, "holes", c->nholes);
        jw_int(w, "land_vertices", c->nland_vertices);
        jw_int(w, "boundary_vertices", c->boundary_vertices);
        jw_int(w, "coverage_parts_ignored", c->coverage_parts_ignored);
        jw_num(w, "read_ms", c->read_ms);
        jw_num(w, "build_ms", c->build_ms);
        jw_arr(w, "bbox_lonlat");
        for (i = 0; i < 4; i++) jw_num(w, NULL, c->bbox_lonlat[i]);
        jw_end(w);
        jw_arr(w, "layers");
        for (i = 0; i < c->nlayers; i++) {
            const chart_layer_stat *l = &c->layers[i];
            jw_obj(w, NULL);
            jw_str(w, "name", l->name);
            jw_int(w, "features", l->features);
            jw_int(w, "no_go", l->nogo);
            jw_int(w, "grown", l->grown);
            jw_int(w, "unknown_depth", l->unknown_depth);
            jw_num(w, "shallowest_m", l->min_depth_m);
            jw_end(w);
        }
        jw_end(w);
        if (c->is_chart) route_depth_json(w, c, s);
        jw_end(w);
    }
}

int cx_write_outputs(const cx_opts *c, const skerry_map_desc *md, const chart_map *cm,
                     const char *name, const skerry_result *res, int ok_plan,
                     double lat0_deg, double lon0_deg)
{
    const skerry_sample *smp = res->n_trajectory > 0 ? res->trajectory : res->warmstart;
    int n = res->n_trajectory > 0 ? res->n_trajectory : res->n_warmstart, k;
    char err[512];
    const char *written[2] = { NULL, NULL };
    if (c->export_map && cx_export_map(c, md, cm, name) != 0) return -1;
    if (!ok_plan || n < 2) return 0;
    for (k = 0; k < 2; k++) {
        const char *path = k == 0 ? c->mission : c->gpx;
        out_file of;
        int wr;
        if (!path) continue;
        if (out_open(&of, path, err, sizeof err) != 0) {
            cx_fail("%s: %s", k == 0 ? "--mission" : "--gpx", err);
            goto fail;
        }
        if (k == 0) {
            int nsp = 0;
            wr = mission_write_qgc(of.f, smp, n, lat0_deg, lon0_deg, c->mission_tol_m,
                                   MISSION_DV_MPS, &nsp);
            if (wr >= 0 && !c->quiet)
                fprintf(stderr, "plan_cli: mission: %d waypoints within %g m of the "
                        "trajectory's %d samples, %d speed changes (steps of %g m/s)\n", wr,
                        c->mission_tol_m, n, nsp, MISSION_DV_MPS);
            wr = wr < 0 ? -1 : 0;
        } else {
            double t0 = c->has_departure ? c->departure_unix_s : (double)time(NULL);
            wr = mission_write_gpx(of.f, smp, n, lat0_deg, lon0_deg, t0, name);
        }
        if (wr != 0) {
            out_abort(&of);
            cx_fail("%s: could not write %s", k == 0 ? "--mission" : "--gpx", path);
            goto fail;
        }
        if (out_commit(&of, err, sizeof err) != 0) {
            cx_fail("%s: %s", k == 0 ? "--mission" : "--gpx", err);
            goto fail;
        }
        written[k] = path;
        if (!c->quiet) fprintf(stderr, "plan_cli: wrote %s\n", path);
    }
    return 0;
fail:
    for (k = 0; k < 2; k++)
        if (written[k]) remove(written[k]);
    if (c->export_map) remove(c->export_map);
    return -1;
}

/* ---- why a chart blocks a plan -------------------------------------------------------- */
void cx_explain_chart(const chart_map *cm, const char *what, const skerry_pose *start,
                      const skerry_pose *goal)
{
    skerry_point a, b;
    chart_passage pg;
    double d, lat, lon;
    int dr;
    if (!cm || !cm->is_chart) return;
    a.north_m = start->north_m; a.east_m = start->east_m;
    b.north_m = goal->north_m; b.east_m = goal->east_m;
    if (strcmp(what, "route") != 0) {
        if (chart_depth_at(cm, strcmp(what, "start") == 0 ? a : b, &d, &dr) &&
            d < cm->safety_depth_m)
            cx_fail("on the chart the %s lies in a %s area of %.1f m (DRVAL1), shallower "
                    "than the no-go depth %.2f m (draft + under-keel clearance)", what,
                    dr ? "dredged" : "depth", d, cm->safety_depth_m);
        return;
    }
    /* the deepest way through the depth areas: does depth block, and where */
    if (chart_find_passage(cm, a, b, &pg) != 0) return;
    if (!pg.ends_charted) return;   /* the ends' own checks speak for them */
    if (!pg.found) {
        cx_fail("on the chart no charted water joins start and goal at any depth: land, "
                "unsurveyed areas or the edge of the coverage separate them");
        return;
    }
    if (pg.depth_m >= cm->safety_depth_m) {
        cx_fail("on the chart water at least %.1f m deep (DRVAL1) joins start and goal, "
                "not shallower than the no-go depth %.2f m: depth does not block the "
                "route; a hazard (wreck, obstruction, rock), a shoreline construction or a "
                "passage narrower than the clearance does: try a smaller --clearance, "
                "--hazard-radius or --dd", pg.depth_m, cm->safety_depth_m);
        return;
    }
    if (!chart_depth_at(cm, pg.at, &d, &dr)) dr = 0;
    skerry_geo_from_ned(cm->desc.lat0_deg, cm->desc.lon0_deg, pg.at, &lat, &lon);
    cx_fail("on the chart the deepest way from start to goal crosses a %s area of only "
            "%.1f m (DRVAL1), for %.1f km about %.5f,%.5f (%.0f N, %.0f E), shallower "
            "than the no-go depth %.2f m (draft + under-keel clearance): depth blocks the "
            "route; it opens for a draft + under-keel clearance of at most %.1f m",
            dr ? "dredged" : "depth", pg.depth_m, pg.stretch_m / 1000.0, lat, lon,
            pg.at.north_m, pg.at.east_m, cm->safety_depth_m, pg.depth_m);
}

static int in_box(const skerry_map_desc *d, double lat, double lon)
{
    double b[4] = { 1e300, -1e300, 1e300, -1e300 };
    skerry_point q;
    int i;
    for (i = 0; i < d->npts; i++) {
        if (d->pts[i].north_m < b[0]) b[0] = d->pts[i].north_m;
        if (d->pts[i].north_m > b[1]) b[1] = d->pts[i].north_m;
        if (d->pts[i].east_m < b[2]) b[2] = d->pts[i].east_m;
        if (d->pts[i].east_m > b[3]) b[3] = d->pts[i].east_m;
    }
    if (skerry_geo_to_ned(d->lat0_deg, d->lon0_deg, lat, lon, &q) != SKERRY_OK) return 0;
    return q.north_m >= b[0] && q.north_m <= b[1] && q.east_m >= b[2] && q.east_m <= b[3];
}

int cx_check_ll(const skerry_map_desc *d, const char *opt, const double *ll)
{
    if (!d->has_origin || in_box(d, ll[0], ll[1])) return 0;
    if (fabs(ll[1]) <= 90.0 && in_box(d, ll[1], ll[0])) {
        cx_fail("%s: %.7g,%.7g lies outside the map, but %.7g,%.7g lies inside it: latitude "
                "and longitude look swapped (the order is LAT,LON)", opt, ll[0], ll[1], ll[1],
                ll[0]);
        return -1;
    }
    return 0;   /* outside: the planner reports it with the map's own words */
}

void cx_note_scenario_draft(const chart_map *cm, double draft_m, double under_keel_m, int quiet)
{
    double want;
    if (quiet || !cm || !cm->is_chart || draft_m < 0) return;
    want = draft_m + (under_keel_m >= 0 ? under_keel_m : 0.0);
    if (fabs(want - cm->safety_depth_m) > 1e-9)
        cx_fail("note: the scenarios file states draft %.2f m + under-keel %.2f m (no-go "
                "below %.2f m); the chart was read for %.2f m (--draft, --under-keel)",
                draft_m, under_keel_m >= 0 ? under_keel_m : 0.0, want, cm->safety_depth_m);
}
