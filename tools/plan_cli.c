/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * plan_cli: plan a trajectory on a map file and write pictures, tables and a JSON
 * summary. See `plan_cli --help` and README "## plan_cli".
 */
#define _POSIX_C_SOURCE 200809L
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"
#include "output.h"
#include "svg.h"
#include "geojson.h"
#include "scenarios.h"
#include "cli_charts.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CLI_PI 3.14159265358979323846

/* Argument limits checked before any work (exit 2, nothing written). */
#define CLI_DD_MIN_M 1.0          /* the planner rejects dd_m < 1 m (settings check) */
#define CLI_DD_MAX_M 1.0e5        /* ... and dd_m > 1e5 m */
#define CLI_MIN_START_GOAL_M 0.1  /* start and goal closer than this: the same point */
#define CLI_MAX_POOL_MB 2048.0    /* the largest planner pool plan_cli allocates */
#define CLI_MAX_THRUST_N 1.0e7    /* |X_min_N|, X_max_N of a vessel file (the largest
                                     ships' propulsion is a few MN) */
#define CLI_MAX_MOMENT_NM 1.0e9   /* |N_min_Nm|, N_max_Nm of a vessel file */
#define CLI_MAX_ACCEL_MPS2 20.0   /* full-thrust surge acceleration max(X_max_N, -X_min_N)
                                     / M[0] (the planner's SK_VESSEL_MAX_ACCEL_MPS2) */

/* Exit codes (documented in --help and README). */
enum {
    EXIT_OK = 0,
    EXIT_PLAN = 1,      /* planning failed: no path, verification failed, internal */
    EXIT_USAGE = 2,     /* bad option, bad number, missing argument */
    EXIT_INPUT = 3,     /* map / scenarios / vessel file missing, unreadable, malformed */
    EXIT_ENDS = 4,      /* start or goal on land, outside the map or within clearance */
    EXIT_PARTIAL = 5,   /* usable verified trajectory, not the optimised one */
    EXIT_OUTPUT = 6     /* an output file could not be written */
};

static const char *const usage_text =
"usage: plan_cli --map FILE (--start N,E[,HDG] | --start-ll LAT,LON[,HDG] | --scenario NAME)\n"
"                (--goal N,E[,HDG] | --goal-ll LAT,LON[,HDG] | --scenario NAME) [options]\n"
"\n"
"Plans an energy-optimal trajectory for a surface vessel through a coastal map\n"
"(skerry: Voronoi roadmap + A*, path refinement and warm start, multiple-shooting\n"
"optimal control with Ipopt).\n"
"\n"
"input:\n"
"  --map FILE            map: GeoJSON land polygons in WGS84 (*.geojson, *.json) or a\n"
"                        skerry text map (any other name)\n"
"  --start N,E[,HDG]     start in the map's local NED frame, metres north and east of\n"
"                        the origin, heading HDG in degrees from north (clockwise;\n"
"                        default 0); the vessel starts at rest unless --start-velocity\n"
"  --start-velocity U,V,R  start surge and sway speed (m/s) and yaw rate (deg/s)\n"
"  --goal-speed U        arrival surge speed at the goal, m/s (along the goal heading\n"
"                        when one is given; default 0: at rest)\n"
"  --goal N,E[,HDG]      goal position; HDG imposes a final heading (default: free)\n"
"  --start-ll LAT,LON[,HDG]  start in WGS84 degrees (needs a map with an origin)\n"
"  --goal-ll LAT,LON[,HDG]   goal in WGS84 degrees\n"
"  --scenario NAME       start, goal and clearance from the scenarios file (an explicit\n"
"                        --start/--goal/--clearance overrides it)\n"
"  --scenarios FILE      scenarios file (default: scenarios.json next to the map)\n"
"  --vessel FILE         vessel parameter file (default: built-in Telemetron class)\n"
"\n"
"planning:\n"
"  --roadmap voronoi|grid  step-1 roadmap (default voronoi)\n"
"  --search astar|theta|best  step-1 search: A* along roadmap edges (the seed's),\n"
"                        any-angle Lazy Theta*, or best: both, also on the bridged\n"
"                        roadmap, the path with the shortest refined route (default)\n"
"  --bridges on|off      bridges over breaks of the Voronoi roadmap (default on)\n"
"  --straits on|off      strait nodes in the Voronoi roadmap where a narrow strait\n"
"                        drops its Voronoi vertices (default on; off: the seed's)\n"
"  --state-bounds substeps|nodes  step 3 holds u, |v|, |r| at every RK4 substep point\n"
"                        (default) or at the shooting nodes only (for comparison)\n"
"  --dd METRES           generator spacing / grid cell size (default 100)\n"
"  --clearance METRES    safety clearance from land (default 20, or the scenario's)\n"
"  --tmax S              fixed final time (default: refined length / --speed)\n"
"  --speed U             nominal speed for t_max = L / U, m/s (default: 5 or the\n"
"                        vessel's u_max if lower)\n"
"  --intervals N         shooting intervals (default: about 5 s each)\n"
"  --budget S            wall-clock budget of the plan, 0 = none (default 10)\n"
"  --backend ipopt|native  step-3 NLP back end (default ipopt; native: our stage-wise\n"
"                        interior-point method, no heap, memory from the planner pool)\n"
"  --steps 1|2|3         run steps 1..N (default 3)\n"
"  --ipopt-option NAME=VALUE  an Ipopt option for step 3 (repeatable); it overrides\n"
"                        skerry's own Ipopt defaults (e.g. mu_init=0.1); an option\n"
"                        Ipopt does not accept is a usage error\n"
"  --replan-at T         plan, then replan from the trajectory's state at T s (warm,\n"
"                        from the first plan's solution); --csv/--svg/--plot show the\n"
"                        replanned trajectory from T, the JSON gets \"replan\"\n"
"  --replan-offset DN,DE,DHDG  add a disturbance to that state: m, m, degrees\n"
"\n";
/* (two strings: C99 compilers need only support 4095 characters in one) */
static const char *const usage_text2 =
"outputs (each written to FILE.tmp and renamed when complete):\n"
"  --csv FILE            trajectory samples: t,north,east,heading,u,v,r,X,N in s, m, m,\n"
"                        rad (continuous), m/s, m/s, rad/s, N, N m (step 3; with\n"
"                        --steps 2 the warm start)\n"
"  --geojson FILE        trajectory, warm start, refined path, A* path (LineStrings) and\n"
"                        start/goal (Points) in lon/lat (needs a map with an origin)\n"
"  --svg FILE            picture of the map, roadmap, paths and trajectory\n"
"  --svg-view route|map  zoom the picture to the route (default) or show the whole map\n"
"  --plot FILE           time series of heading, u, v, r, X, N (warm start dashed)\n"
"  --json FILE|-         JSON summary (\"-\": stdout)\n"
"\n"
"other:\n"
"  --quiet               no progress on stderr (errors are still printed)\n"
"  --help                this text\n"
"  --version             version\n"
"\n"
"exit codes:\n"
"  0  ok: optimised, verified trajectory (or steps 1-2 done)\n"
"  1  planning failed (no route, no trajectory passed verification, internal error)\n"
"  2  usage: unknown option, bad or missing value\n"
"  3  input file error: map, scenarios or vessel file missing, unreadable or invalid\n"
"  4  start or goal on land, outside the map or within the clearance of land\n"
"  5  usable but not optimal: verified warm start only, or budget ran out in step 3\n"
"  6  an output file could not be written\n"
"With exit 1 or 4 after planning ran, only --json is written (it describes the\n"
"failure); with 2, 3 and 6 nothing is left behind.\n"
"\n"
"example:\n"
"  plan_cli --map maps/stavanger_north_osm_clean.geojson --scenario paper \\\n"
"           --svg out/stavanger.svg --plot out/plot.svg --json -\n"
"  plan_cli --map maps/stavanger_north_osm_clean.geojson --start 3960,-4615,129 \\\n"
"           --goal 660,1440 --roadmap grid --dd 50 --csv out/traj.csv\n";

/* ---- map files ------------------------------------------------------------------
 * A loaded map: its description in the local NED frame (arrays owned here), the
 * name for captions, whether the file credits OpenStreetMap. GeoJSON loading and
 * the projection are the map module's (tools/geojson.h); skerry text maps are
 * parsed by the core (skerry_load_map_text) in a small first planner and copied. */
typedef struct cli_map {
    skerry_map_desc desc;
    skerry_point *pts;
    skerry_ring *rings;
    char name[128];
    char source[256];
    int osm_credit;
    double load_ms;
    chart_map *chart;    /* the GDAL reader's map (cli_charts.h), freed with this one */
} cli_map;

static void cli_map_free(cli_map *m)
{
    if (m->chart) chart_free(m->chart);
    free(m->pts);
    free(m->rings);
    m->pts = NULL;
    m->rings = NULL;
}

static double cli_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int copy_desc(cli_map *m, const skerry_map_desc *d, char *err, size_t cap)
{
    m->pts = malloc(sizeof *m->pts * (size_t)(d->npts > 0 ? d->npts : 1));
    m->rings = malloc(sizeof *m->rings * (size_t)(d->nrings > 0 ? d->nrings : 1));
    if (!m->pts || !m->rings) {
        snprintf(err, cap, "%s: out of memory", m->source);
        cli_map_free(m);
        return -1;
    }
    memcpy(m->pts, d->pts, sizeof *m->pts * (size_t)d->npts);
    memcpy(m->rings, d->rings, sizeof *m->rings * (size_t)d->nrings);
    m->desc = *d;
    m->desc.pts = m->pts;
    m->desc.rings = m->rings;
    m->desc.source = m->source;
    return 0;
}

static char *read_all(const char *path, size_t *len, char *err, size_t errcap);

/* A skerry text map: parse it in a first planner sized by the line count. */
static int load_text_map(cli_map *m, const char *path, char *err, size_t cap)
{
    size_t len = 0, i, lines = 1;
    char *txt = read_all(path, &len, err, cap);
    skerry_limits lim;
    skerry_planner *p = NULL;
    skerry_error e;
    skerry_map_desc d;
    skerry_status s;
    void *buf;
    size_t sz;
    int rc = -1;
    if (!txt) return -1;
    for (i = 0; i < len; i++) lines += txt[i] == '\n';
    if (lines > 15000000) {
        snprintf(err, cap, "%s: too many lines for a map", path);
        free(txt);
        return -1;
    }
    memset(&lim, 0, sizeof lim);
    lim.max_map_vertices = (int)lines + 16;
    lim.max_map_rings = (int)lines + 4;
    lim.max_generators = 3;
    lim.max_nodes = 2;
    lim.max_path = 2;
    lim.max_intervals = 0;
    sz = skerry_memsize(&lim);
    buf = sz ? malloc(sz) : NULL;
    if (!buf) {
        snprintf(err, cap, "%s: cannot allocate memory to parse it", path);
        free(txt);
        return -1;
    }
    skerry_error_clear(&e);
    s = skerry_create(&lim, buf, sz, NULL, &p);
    if (s == SKERRY_OK) s = skerry_load_map_text(p, txt, len, m->source, &e);
    if (s == SKERRY_OK) s = skerry_get_map(p, &d);
    if (s == SKERRY_OK) {
        rc = copy_desc(m, &d, err, cap);
    } else {
        snprintf(err, cap, "%s", e.msg[0] ? e.msg : skerry_status_str(s));
        if (!e.msg[0] || !strstr(e.msg, path)) /* make sure the file is named */
            snprintf(err, cap, "%s: %s", path, e.msg[0] ? e.msg : skerry_status_str(s));
    }
    free(buf);
    free(txt);
    return rc;
}

/* A GeoJSON map through the map module (tools/geojson.h). */
static int load_geojson_map(cli_map *m, const char *path, char *err, size_t cap,
                            const cx_opts *cx)
{
    geojson_map g;
    geojson_options go;
    skerry_error e;
    skerry_status s;
    int rc;
    skerry_error_clear(&e);
    memset(&go, 0, sizeof go);
    go.has_origin = cx->has_origin;   /* --origin */
    go.lat0_deg = cx->origin[0];
    go.lon0_deg = cx->origin[1];
    s = geojson_load_file(path, &go, &g, &e);
    if (s != SKERRY_OK) {
        if (e.msg[0] && strstr(e.msg, path)) snprintf(err, cap, "%s", e.msg);
        else snprintf(err, cap, "%s: %s", path, e.msg[0] ? e.msg : skerry_status_str(s));
        return -1;
    }
    rc = copy_desc(m, &g.desc, err, cap);
    m->osm_credit = g.osm_credit;
    geojson_free(&g);
    return rc;
}

static void cli_map_forward(const cli_map *m, double lat, double lon, double *n, double *e)
{
    geojson_project(m->desc.lat0_deg, m->desc.lon0_deg, lat, lon, n, e);
}

static void cli_map_inverse(const cli_map *m, double n, double e, double *lat, double *lon)
{
    geojson_unproject(m->desc.lat0_deg, m->desc.lon0_deg, n, e, lat, lon);
}

typedef struct cli_scenario {
    double start[2], start_heading_deg;
    double goal[2], goal_heading_deg;
    int goal_heading_set;
    double clearance_m;   /* < 0: not given */
    int reprojected;      /* 1: the file's origin differed from the map's */
    double draft_m, under_keel_m;  /* a chart scenarios file's, or -1 */
} cli_scenario;

/* Scenario `name` for the map file, from `file` or scenarios.json next to the map
   (tools/scenarios.h). Coordinates are moved to the map's frame when the scenario
   file states another origin. */
static int cli_scenario_find(cli_scenario *sc, const cli_map *m, const char *map_path,
                             const char *file, const char *name, char *err, size_t cap)
{
    char path[1200];
    scen_t t;
    memset(sc, 0, sizeof *sc);
    if (file) {
        snprintf(path, sizeof path, "%s", file);
    } else {
        const char *slash = strrchr(map_path, '/');
        if (slash) snprintf(path, sizeof path, "%.*s/scenarios.json",
                            (int)(slash - map_path), map_path);
        else snprintf(path, sizeof path, "scenarios.json");
    }
    if (scen_find(path, map_path, name, &t, err, cap) != 0) {
        char names[8][64];
        int count = 0, i, n;
        size_t len = strlen(err);
        char tmp[64];
        if (scen_list(path, map_path, names, 8, &count, tmp, sizeof tmp) == 0 && count > 0 &&
            len + 24 < cap) {
            n = count < 8 ? count : 8;
            while (len > 0 && err[len - 1] == '.') err[--len] = '\0';
            snprintf(err + len, cap - len, " (it has:");
            for (i = 0; i < n; i++) {
                len = strlen(err);
                snprintf(err + len, cap - len, " %s", names[i]);
            }
            len = strlen(err);
            snprintf(err + len, cap - len, "%s)", count > n ? " ..." : "");
        }
        return -1;
    }
    if (t.ll) {   /* a chart scenarios file: lat/lon ends, projected about the map's origin */
        if (!m->desc.has_origin) {
            snprintf(err, cap, "%.300s: scenario %.60s is in lat/lon but the map has no WGS84 "
                     "origin (give --origin LAT,LON)", path, name);
            return -1;
        }
        geojson_project(m->desc.lat0_deg, m->desc.lon0_deg, t.start_lat_deg, t.start_lon_deg,
                        &t.start_north_m, &t.start_east_m);
        geojson_project(m->desc.lat0_deg, m->desc.lon0_deg, t.goal_lat_deg, t.goal_lon_deg,
                        &t.goal_north_m, &t.goal_east_m);
        t.has_origin = 0;
        sc->draft_m = t.draft_m;
        sc->under_keel_m = t.under_keel_m;
    } else {
        sc->draft_m = sc->under_keel_m = -1.0;
    }
    sc->start[0] = t.start_north_m;
    sc->start[1] = t.start_east_m;
    sc->start_heading_deg = t.start_heading_deg;
    sc->goal[0] = t.goal_north_m;
    sc->goal[1] = t.goal_east_m;
    sc->goal_heading_set = t.goal_heading_set;
    sc->goal_heading_deg = t.goal_heading_deg;
    sc->clearance_m = t.clearance_m;
    if (t.has_origin && m->desc.has_origin &&
        (fabs(t.lat0_deg - m->desc.lat0_deg) > 1e-9 ||
         fabs(t.lon0_deg - m->desc.lon0_deg) > 1e-9)) {
        double lat, lon;
        geojson_unproject(t.lat0_deg, t.lon0_deg, sc->start[0], sc->start[1], &lat, &lon);
        geojson_project(m->desc.lat0_deg, m->desc.lon0_deg, lat, lon, &sc->start[0],
                        &sc->start[1]);
        geojson_unproject(t.lat0_deg, t.lon0_deg, sc->goal[0], sc->goal[1], &lat, &lon);
        geojson_project(m->desc.lat0_deg, m->desc.lon0_deg, lat, lon, &sc->goal[0],
                        &sc->goal[1]);
        sc->reprojected = 1;
    }
    return 0;
}

/* Loads the map file; names it, looks for the OpenStreetMap credit. */
static int cli_map_load(cli_map *m, const char *path, int geojson, char *err, size_t cap,
                        const cx_opts *cx, const char *vessel, chart_map *chart)
{
    double t0 = cli_now_s();
    const char *b = strrchr(path, '/');
    char *dot;
    int rc;
    memset(m, 0, sizeof *m);
    snprintf(m->source, sizeof m->source, "%s", path);
    snprintf(m->name, sizeof m->name, "%s", b ? b + 1 : path);
    dot = strrchr(m->name, '.');
    if (dot && dot != m->name) *dot = '\0';
    if (cx_use_gdal(cx, path)) {   /* GDAL/OGR (tools/chart.c) */
        m->chart = chart;
        rc = cx_load(cx, path, vessel, chart, err, cap);
        if (rc == 0) rc = copy_desc(m, &chart->desc, err, cap);
        if (rc == 0) m->load_ms = 1e3 * (cli_now_s() - t0);
        return rc;
    }
    rc = geojson ? load_geojson_map(m, path, err, cap, cx) : load_text_map(m, path, err, cap);
    if (rc != 0) return rc;
    if (!geojson) {   /* credit OSM when the file says its data comes from it */
        FILE *f = fopen(path, "rb");
        if (f) {
            static char head[1 << 16];
            size_t n = fread(head, 1, sizeof head - 1, f);
            head[n] = '\0';
            m->osm_credit = strstr(head, "OpenStreetMap") != NULL;
            fclose(f);
        }
    }
    m->load_ms = 1e3 * (cli_now_s() - t0);
    return 0;
}

/* ---- options ------------------------------------------------------------------- */
typedef struct cli_opts {
    const char *map, *scenario, *scenarios, *vessel;
    const char *csv, *geojson, *svg, *plot, *json;
    int has_start, has_goal, start_ll, goal_ll;
    double start[3], goal[3];
    int start_nf, goal_nf;          /* fields given: 2 or 3 */
    int roadmap;                    /* -1 unset */
    int search, bridges, straits;   /* -1 unset */
    int node_bounds_only;           /* --state-bounds nodes */
    double dd, clearance, tmax, budget;
    int has_dd, has_clearance, has_tmax, has_budget;
    char ipopt_opts[4096];   /* --ipopt-option NAME=VALUE, as "NAME VALUE" lines */
    int intervals, steps;
    int backend;                    /* step-3 NLP back end: 0 Ipopt, 1 native */
    int quiet;
    int view_route;
    /* the start and goal states, the nominal speed, replanning */
    double start_vel[3];            /* u m/s, v m/s, r deg/s */
    int has_start_vel;
    double goal_speed, speed, replan_at, replan_off[3];
    int has_goal_speed, has_speed, has_replan, has_replan_off;
    cx_opts cx;                     /* chart, geo and autopilot options (cli_charts.h) */
} cli_opts;

/* Error lines quote input bytes (file contents, argument values): every byte that is
   not printable ASCII or part of a valid UTF-8 sequence is written as \xNN, and a
   quoted stretch ('...' or "...") longer than CLI_QUOTE_MAX characters is cut to that
   many with "..." (a binary file or a 2000-byte argument gives a short, safe line).
   The whole line is at most CLI_LINE_MAX bytes. */
#define CLI_QUOTE_MAX 40
#define CLI_LINE_MAX 600

/* bytes of the valid UTF-8 sequence at s (2..4), 0 if none */
static int utf8_len(const unsigned char *s)
{
    int n, k;
    if (s[0] >= 0xc2 && s[0] <= 0xdf) n = 2;
    else if (s[0] >= 0xe0 && s[0] <= 0xef) n = 3;
    else if (s[0] >= 0xf0 && s[0] <= 0xf4) n = 4;
    else return 0;
    for (k = 1; k < n; k++)
        if ((s[k] & 0xc0) != 0x80) return 0;
    if (s[0] == 0xe0 && s[1] < 0xa0) return 0;   /* overlong */
    if (s[0] == 0xed && s[1] > 0x9f) return 0;   /* surrogates */
    if (s[0] == 0xf0 && s[1] < 0x90) return 0;
    if (s[0] == 0xf4 && s[1] > 0x8f) return 0;
    return n;
}

static int is_alnum_byte(unsigned char c)
{
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static void cli_clean_line(const char *in, char *out, size_t cap)
{
    const unsigned char *s = (const unsigned char *)in;
    size_t o = 0;
    char quote = 0;
    int qlen = 0, cut = 0;
    if (cap == 0) return;
    while (*s && o + 8 < cap) {
        unsigned char c = *s;
        int n = 1, k;
        if (!quote && (c == '\'' || c == '"') &&
            !(s != (const unsigned char *)in && is_alnum_byte(s[-1]) && is_alnum_byte(s[1]))) {
            /* an opening quote (an apostrophe inside a word is not one); a quote that
               a module's own length cap left unclosed runs to the end */
            quote = (char)c; qlen = 0; cut = 0; out[o++] = (char)c; s++;
            continue;
        } else if (quote && c == (unsigned char)quote &&
                   !(is_alnum_byte(s[-1]) && is_alnum_byte(s[1]))) {
            if (cut) { memcpy(out + o, "...", 3); o += 3; }
            quote = 0;
            out[o++] = (char)c;
            s++;
            continue;
        }
        if (c >= 0x80) n = utf8_len(s);
        if (quote && ++qlen > CLI_QUOTE_MAX) {
            cut = 1;
            s += n > 0 ? n : 1;
            continue;
        }
        if (c >= 0x20 && c < 0x7f) {
            out[o++] = (char)c;
        } else if (c >= 0x80 && n > 0) {
            for (k = 0; k < n; k++) out[o++] = (char)s[k];
        } else {
            snprintf(out + o, cap - o, "\\x%02x", c);
            o += 4;
            n = 1;
        }
        s += n > 0 ? n : 1;
    }
    if ((*s || (quote && cut)) && o + 4 <= cap) { memcpy(out + o, "...", 3); o += 3; }
    out[o] = '\0';
}

static void fail_line(const char *fmt, ...)
{
    char raw[8192], clean[CLI_LINE_MAX + 1];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    cli_clean_line(raw, clean, sizeof clean);
    fprintf(stderr, "plan_cli: %s\n", clean);
}

static int quiet_flag;
static void progress(const char *fmt, ...)
{
    va_list ap;
    if (quiet_flag) return;
    fputs("plan_cli: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* Strict number: the whole string, finite. 0 ok, -1 (message printed) otherwise. */
static int parse_num(const char *opt, const char *s, double *out)
{
    char *end = NULL;
    double v;
    const char *p = s;
    while (*p == ' ') p++;
    errno = 0;
    v = strtod(p, &end);
    if (end == p || *p == '\0') {
        fail_line("%s: '%s' is not a number", opt, s);
        return -1;
    }
    while (*end == ' ') end++;
    if (*end != '\0') {
        fail_line("%s: '%s' is not a number", opt, s);
        return -1;
    }
    if (!isfinite(v) || errno == ERANGE) {
        fail_line("%s: '%s' is not a finite number", opt, s);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_range(const char *opt, const char *s, double lo, int lo_open, double hi,
                       double *out)
{
    double v;
    if (parse_num(opt, s, &v)) return -1;
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        fail_line("%s: %s is out of range (must be %s %g and <= %g)", opt, s,
                  lo_open ? ">" : ">=", lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_int(const char *opt, const char *s, long lo, long hi, int *out)
{
    char *end = NULL;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) {
        fail_line("%s: '%s' is not an integer", opt, s);
        return -1;
    }
    if (v < lo || v > hi) {
        fail_line("%s: %s is out of range (must be %ld..%ld)", opt, s, lo, hi);
        return -1;
    }
    *out = (int)v;
    return 0;
}

/* "A,B[,C]" into v; nf fields (2 or 3). */
static int parse_tuple(const char *opt, const char *s, const char *form, double *v, int *nf)
{
    char buf[256];
    char *parts[4];
    int n = 0, i;
    char *p;
    if (strlen(s) >= sizeof buf) {
        fail_line("%s: value too long", opt);
        return -1;
    }
    strcpy(buf, s);
    p = buf;
    parts[n++] = p;
    for (; *p; p++) {
        if (*p == ',') {
            *p = '\0';
            if (n == 4) break;
            parts[n++] = p + 1;
        }
    }
    if (n < 2 || n > 3) {
        fail_line("%s: '%s' must be %s", opt, s, form);
        return -1;
    }
    for (i = 0; i < n; i++)
        if (parse_num(opt, parts[i], &v[i])) return -1;
    *nf = n;
    return 0;
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), m = strlen(ext), i;
    if (n < m) return 0;
    for (i = 0; i < m; i++)
        if (tolower((unsigned char)path[n - m + i]) != tolower((unsigned char)ext[i]))
            return 0;
    return 1;
}

/* Returns 0 to go on, 1 to exit 0 (help/version), -1 on a usage error. */
static int parse_args(int argc, char **argv, cli_opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->roadmap = -1;
    o->search = -1;
    o->bridges = -1;
    o->straits = -1;
    o->steps = 3;
    o->view_route = 1;
    cx_init(&o->cx);
    for (i = 1; i < argc; i++) {
        char name[64];
        const char *a = argv[i], *val = NULL, *eq;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage_text, stdout);
            fputs(usage_text2, stdout);
            fputs(cx_usage_text, stdout);   /* chart, geo and autopilot options */
            return 1;
        }
        if (strcmp(a, "--version") == 0) {
            printf("plan_cli (skerry) %s\n", SKERRY_VERSION_STRING);
            return 1;
        }
        if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            o->quiet = 1;
            continue;
        }
        if (strncmp(a, "--", 2) != 0) {
            fail_line("unexpected argument '%s' (options start with --; see --help)", a);
            return -1;
        }
        eq = strchr(a, '=');
        if (eq) {
            size_t len = (size_t)(eq - a);
            if (len >= sizeof name) len = sizeof name - 1;
            memcpy(name, a, len);
            name[len] = '\0';
            val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", a);
        }
        if (cx_is_option(name)) {   /* tools/cli_charts.c */
            if (!val && (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0)) {
                fail_line("%s needs a value (see --help)", name);
                return -1;
            }
            if (!val) val = argv[++i];
            if (cx_parse_option(&o->cx, name, val)) return -1;
            continue;
        }
#define IS(s) (strcmp(name, s) == 0)
        if (!(IS("--map") || IS("--start") || IS("--goal") || IS("--start-ll") ||
              IS("--goal-ll") || IS("--scenario") || IS("--scenarios") || IS("--roadmap") ||
              IS("--dd") || IS("--clearance") || IS("--tmax") || IS("--intervals") ||
              IS("--vessel") || IS("--budget") || IS("--steps") || IS("--csv") ||
              IS("--geojson") || IS("--svg") || IS("--plot") || IS("--json") ||
              IS("--svg-view") || IS("--start-velocity") || IS("--goal-speed") ||
              IS("--speed") || IS("--replan-at") || IS("--replan-offset") ||
              IS("--backend") || IS("--ipopt-option") || IS("--search") ||
              IS("--bridges") || IS("--straits") || IS("--state-bounds"))) {
            fail_line("unknown option '%s' (see --help)", name);
            return -1;
        }
        if (!val) {
            if (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0) {
                fail_line("%s needs a value (see --help)", name);
                return -1;
            }
            val = argv[++i];
        }
        if (*val == '\0') {
            fail_line("%s: empty value", name);
            return -1;
        }
        if (IS("--map")) o->map = val;
        else if (IS("--scenario")) o->scenario = val;
        else if (IS("--scenarios")) o->scenarios = val;
        else if (IS("--vessel")) o->vessel = val;
        else if (IS("--csv")) o->csv = val;
        else if (IS("--geojson")) o->geojson = val;
        else if (IS("--svg")) o->svg = val;
        else if (IS("--plot")) o->plot = val;
        else if (IS("--json")) o->json = val;
        else if (IS("--start") || IS("--start-ll")) {
            int ll = IS("--start-ll");
            if (parse_tuple(name, val, ll ? "LAT,LON[,HEADING_DEG]" : "N,E[,HEADING_DEG]",
                            o->start, &o->start_nf)) return -1;
            if (o->has_start) {
                fail_line("%s: the start is given twice", name);
                return -1;
            }
            o->has_start = 1;
            o->start_ll = ll;
        } else if (IS("--goal") || IS("--goal-ll")) {
            int ll = IS("--goal-ll");
            if (parse_tuple(name, val, ll ? "LAT,LON[,HEADING_DEG]" : "N,E[,HEADING_DEG]",
                            o->goal, &o->goal_nf)) return -1;
            if (o->has_goal) {
                fail_line("%s: the goal is given twice", name);
                return -1;
            }
            o->has_goal = 1;
            o->goal_ll = ll;
        } else if (IS("--roadmap")) {
            if (strcmp(val, "voronoi") == 0) o->roadmap = SKERRY_ROADMAP_VORONOI;
            else if (strcmp(val, "grid") == 0) o->roadmap = SKERRY_ROADMAP_GRID;
            else {
                fail_line("--roadmap: '%s' is not voronoi or grid", val);
                return -1;
            }
        } else if (IS("--search")) {
            if (strcmp(val, "astar") == 0) o->search = SKERRY_SEARCH_ASTAR;
            else if (strcmp(val, "theta") == 0) o->search = SKERRY_SEARCH_THETA;
            else if (strcmp(val, "best") == 0) o->search = SKERRY_SEARCH_BEST;
            else {
                fail_line("--search: '%s' is not astar, theta or best", val);
                return -1;
            }
        } else if (IS("--state-bounds")) {
            if (strcmp(val, "substeps") == 0) o->node_bounds_only = 0;
            else if (strcmp(val, "nodes") == 0) o->node_bounds_only = 1;
            else {
                fail_line("--state-bounds: '%s' is not substeps or nodes", val);
                return -1;
            }
        } else if (IS("--bridges")) {
            if (strcmp(val, "on") == 0) o->bridges = 1;
            else if (strcmp(val, "off") == 0) o->bridges = 0;
            else {
                fail_line("--bridges: '%s' is not on or off", val);
                return -1;
            }
        } else if (IS("--straits")) {
            if (strcmp(val, "on") == 0) o->straits = 1;
            else if (strcmp(val, "off") == 0) o->straits = 0;
            else {
                fail_line("--straits: '%s' is not on or off", val);
                return -1;
            }
        } else if (IS("--backend")) {
            if (strcmp(val, "ipopt") == 0) o->backend = 0;
            else if (strcmp(val, "native") == 0) o->backend = 1;
            else {
                fail_line("--backend: '%s' is not ipopt or native", val);
                return -1;
            }
        } else if (IS("--svg-view")) {
            if (strcmp(val, "route") == 0) o->view_route = 1;
            else if (strcmp(val, "map") == 0) o->view_route = 0;
            else {
                fail_line("--svg-view: '%s' is not route or map", val);
                return -1;
            }
        } else if (IS("--start-velocity") || IS("--replan-offset")) {
            int nf = 0, sv = IS("--start-velocity");
            double *dst = sv ? o->start_vel : o->replan_off;
            const char *form = sv ? "U,V,R (m/s, m/s, deg/s)" : "DN,DE,DHDG (m, m, deg)";
            if (parse_tuple(name, val, form, dst, &nf)) return -1;
            if (nf != 3) {
                fail_line("%s: '%s' must be %s", name, val, form);
                return -1;
            }
            if (sv) o->has_start_vel = 1; else o->has_replan_off = 1;
        } else if (IS("--goal-speed")) {
            if (parse_range(name, val, 0.0, 0, 100.0, &o->goal_speed)) return -1;
            o->has_goal_speed = 1;
        } else if (IS("--speed")) {
            if (parse_range(name, val, 0.0, 1, 100.0, &o->speed)) return -1;
            o->has_speed = 1;
        } else if (IS("--replan-at")) {
            if (parse_range(name, val, 0.0, 0, 1e6, &o->replan_at)) return -1;
            o->has_replan = 1;
        } else if (IS("--dd")) {
            /* the planner's own limits (settings.dd_m in [1, 1e5] m) */
            if (parse_range(name, val, CLI_DD_MIN_M, 0, CLI_DD_MAX_M, &o->dd)) return -1;
            o->has_dd = 1;
        } else if (IS("--clearance")) {
            if (parse_range(name, val, 0.0, 0, 1e4, &o->clearance)) return -1;
            o->has_clearance = 1;
        } else if (IS("--tmax")) {
            if (parse_range(name, val, 0.0, 1, 1e6, &o->tmax)) return -1;
            o->has_tmax = 1;
        } else if (IS("--budget")) {
            if (parse_range(name, val, 0.0, 0, 1e6, &o->budget)) return -1;
            o->has_budget = 1;
        } else if (IS("--intervals")) {
            if (parse_int(name, val, 1, 1000000, &o->intervals)) return -1;
        } else if (IS("--steps")) {
            if (parse_int(name, val, 1, 3, &o->steps)) return -1;
        } else if (IS("--ipopt-option")) {
            const char *q = strchr(val, '='), *c;
            size_t used = strlen(o->ipopt_opts), need = strlen(val) + 2;
            for (c = val; *c; c++)
                if (isspace((unsigned char)*c) || *c == '#') break;
            if (!q || q == val || q[1] == '\0' || *c) {
                fail_line("--ipopt-option: '%s' is not NAME=VALUE (no spaces or '#')", val);
                return -1;
            }
            if (used + need > sizeof o->ipopt_opts) {
                fail_line("--ipopt-option: more than %u bytes of options",
                          (unsigned)sizeof o->ipopt_opts - 1);
                return -1;
            }
            memcpy(o->ipopt_opts + used, val, (size_t)(q - val));
            used += (size_t)(q - val);
            o->ipopt_opts[used++] = ' ';
            memcpy(o->ipopt_opts + used, q + 1, strlen(q + 1));
            used += strlen(q + 1);
            o->ipopt_opts[used++] = '\n';
            o->ipopt_opts[used] = '\0';
        }
#undef IS
    }
    if (!o->map) {
        fail_line("--map FILE is required (see --help)");
        return -1;
    }
    if (!o->scenario && !o->has_start && !o->has_goal && (o->svg || o->cx.export_map) &&
        !o->csv && !o->geojson && !o->plot && !o->cx.mission && !o->cx.gpx) {
        /* map only: --svg draws the map, --export-map writes it */
    } else if (!o->scenario && (!o->has_start || !o->has_goal)) {
        fail_line("%s is required (or --scenario NAME; see --help)",
                  o->has_start ? "--goal" : "--start");
        return -1;
    }
    if (o->start_nf == 3 && !o->start_ll && !isfinite(o->start[2])) return -1;
    if (o->has_replan_off && !o->has_replan) {
        fail_line("--replan-offset needs --replan-at T");
        return -1;
    }
    if (o->has_replan && o->steps != 3) {
        fail_line("--replan-at needs step 3 (--steps 3)");
        return -1;
    }
    if ((o->csv || o->plot) && o->steps < 2) {
        fail_line("%s needs --steps 2 or 3 (step 1 makes no trajectory)",
                  o->csv ? "--csv" : "--plot");
        return -1;
    }
    if (o->start_ll && (fabs(o->start[0]) > 90 || fabs(o->start[1]) > 180)) {
        fail_line("--start-ll: %g,%g is not a latitude,longitude", o->start[0], o->start[1]);
        return -1;
    }
    if (o->goal_ll && (fabs(o->goal[0]) > 90 || fabs(o->goal[1]) > 180)) {
        fail_line("--goal-ll: %g,%g is not a latitude,longitude", o->goal[0], o->goal[1]);
        return -1;
    }
    {   /* two outputs to the same file would clobber each other */
        const char *outs[5];
        int k, j;
        outs[0] = o->csv; outs[1] = o->geojson; outs[2] = o->svg; outs[3] = o->plot;
        outs[4] = o->json;
        for (k = 0; k < 5; k++)
            for (j = k + 1; j < 5; j++)
                if (outs[k] && outs[j] && strcmp(outs[k], outs[j]) == 0 &&
                    strcmp(outs[k], "-") != 0 && strcmp(outs[k], "/dev/null") != 0) {
                    fail_line("two outputs write to the same file '%s'", outs[k]);
                    return -1;
                }
        for (k = 0; k < 4; k++)
            if (outs[k] && strcmp(outs[k], "-") == 0) {
                fail_line("only --json can write to stdout ('-')");
                return -1;
            }
    }
    return 0;
}

/* ---- the port: clock from the POSIX port, log lines as progress ---------------- */

static void cli_port_log(void *ctx, skerry_log_level level, const char *line)
{
    (void)ctx;
    if (quiet_flag || level > SKERRY_LOG_INFO) return;
    fprintf(stderr, "plan_cli: %s%s\n",
            level == SKERRY_LOG_ERROR ? "error: " : level == SKERRY_LOG_WARN ? "warning: " : "  ",
            line);
}

/* ---- Ipopt progress: a pass-through NLP back end ------------------------------------
 * Wraps the built-in back end (a plug-in, see skerry_stage.h): every callback goes to
 * the planner's own, and the per-iteration callback also prints the iteration, the
 * objective and the infeasibilities, at most every 0.5 s (so short solves stay quiet). */
typedef struct cli_backend {
    const struct skerry_nlp_backend *inner;
    const char *name;               /* "Ipopt" or "native" (progress lines) */
    skerry_nlp_problem *orig;
    double t0, last;
    int printed;
} cli_backend;

static int wb_f(void *c, const double *w, double *f)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->f(o->ctx, w, f);
}
static int wb_grad_f(void *c, const double *w, double *g)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->grad_f(o->ctx, w, g);
}
static int wb_g(void *c, const double *w, double *gv)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->g(o->ctx, w, gv);
}
static int wb_jac_structure(void *c, int *irow, int *jcol)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->jac_structure(o->ctx, irow, jcol);
}
static int wb_jac_values(void *c, const double *w, double *vals)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->jac_values(o->ctx, w, vals);
}
static int wb_hess_structure(void *c, int *irow, int *jcol)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->hess_structure(o->ctx, irow, jcol);
}
static int wb_hess_values(void *c, const double *w, double obj_factor, const double *lambda,
                          double *vals)
{
    skerry_nlp_problem *o = ((cli_backend *)c)->orig;
    return o->hess_values(o->ctx, w, obj_factor, lambda, vals);
}
static int wb_iterate(void *c, int iter, double obj, double inf_pr, double inf_du,
                      const double *w)
{
    cli_backend *b = (cli_backend *)c;
    skerry_nlp_problem *o = b->orig;
    double now = cli_now_s();
    if (now - b->last >= 0.5) {
        progress("step 3: %s iteration %3d: NLP objective %.6e, infeasibility %.2e (primal) "
                 "%.2e (dual), %.1f s", b->name, iter, obj, inf_pr, inf_du, now - b->t0);
        b->last = now;
        b->printed++;
    }
    return o->on_iteration ? o->on_iteration(o->ctx, iter, obj, inf_pr, inf_du, w) : 0;
}

static skerry_status wb_solve(void *ctx, skerry_nlp_problem *prob,
                              const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    cli_backend *b = (cli_backend *)ctx;
    skerry_nlp_problem q = *prob;   /* same arrays (w0 in/out), our callbacks */
    b->orig = prob;
    b->t0 = b->last = cli_now_s();
    q.ctx = b;
    q.f = prob->f ? wb_f : NULL;
    q.grad_f = prob->grad_f ? wb_grad_f : NULL;
    q.g = prob->g ? wb_g : NULL;
    q.jac_structure = prob->jac_structure ? wb_jac_structure : NULL;
    q.jac_values = prob->jac_values ? wb_jac_values : NULL;
    q.hess_structure = prob->hess_structure ? wb_hess_structure : NULL;
    q.hess_values = prob->hess_values ? wb_hess_values : NULL;
    q.on_iteration = wb_iterate;
    return b->inner->solve(b->inner->ctx, &q, opt, res);
}

/* ---- limits sized from the map -------------------------------------------------- */
static double ring_perimeter(const skerry_map_desc *m, int ri)
{
    const skerry_ring *r = &m->rings[ri];
    double L = 0.0;
    int i;
    for (i = 0; i < r->count; i++) {
        const skerry_point *a = &m->pts[r->first + i];
        const skerry_point *b = &m->pts[r->first + (i + 1) % r->count];
        L += hypot(b->north_m - a->north_m, b->east_m - a->east_m);
    }
    return L;
}

static double map_diagonal(const skerry_map_desc *m)
{
    double b[4] = { 1e300, -1e300, 1e300, -1e300 };
    int i;
    for (i = 0; i < m->npts; i++) {
        if (m->pts[i].north_m < b[0]) b[0] = m->pts[i].north_m;
        if (m->pts[i].north_m > b[1]) b[1] = m->pts[i].north_m;
        if (m->pts[i].east_m < b[2]) b[2] = m->pts[i].east_m;
        if (m->pts[i].east_m > b[3]) b[3] = m->pts[i].east_m;
    }
    return m->npts > 0 ? hypot(b[1] - b[0], b[3] - b[2]) : 0.0;
}

static int clamp_limit(double v)
{
    if (!(v < 16000000.0)) return 16000000;
    if (v < 16.0) return 16;
    return (int)v;
}

static void size_limits(skerry_limits *lim, const skerry_map_desc *m,
                        const skerry_settings *st, double straight_m)
{
    double gen = 0.0, bmin_n = 1e300, bmax_n = -1e300, bmin_e = 1e300, bmax_e = -1e300;
    double nodes, intervals;
    int i;
    for (i = 0; i < m->nrings; i++)
        gen += ceil(ring_perimeter(m, i) / st->dd_m) + 1.0 + m->rings[i].count;
    for (i = 0; i < m->npts; i++) {
        if (m->pts[i].north_m < bmin_n) bmin_n = m->pts[i].north_m;
        if (m->pts[i].north_m > bmax_n) bmax_n = m->pts[i].north_m;
        if (m->pts[i].east_m < bmin_e) bmin_e = m->pts[i].east_m;
        if (m->pts[i].east_m > bmax_e) bmax_e = m->pts[i].east_m;
    }
    lim->max_map_vertices = clamp_limit(m->npts + 16.0);
    lim->max_map_rings = clamp_limit(m->nrings + 4.0);
    lim->max_generators = clamp_limit(1.25 * gen + 64.0);
    if (st->roadmap == SKERRY_ROADMAP_GRID)
        nodes = ((bmax_n - bmin_n) / st->dd_m + 2.0) * ((bmax_e - bmin_e) / st->dd_m + 2.0)
                + 64.0;
    else
        nodes = 2.5 * gen + 64.0;
    lim->max_nodes = clamp_limit(nodes);
    lim->max_path = clamp_limit(nodes < 4096 ? nodes : 4096);
    if (st->steps < 3) {
        intervals = 0.0;
    } else if (st->intervals > 0) {
        intervals = st->intervals + 1.0;
    } else {
        double T = st->t_max_s > 0 ? st->t_max_s : 1.6 * straight_m / st->u_nom_mps;
        intervals = T / 5.0 * 1.25 + 32.0;
    }
    lim->max_intervals = intervals > 0 ? clamp_limit(intervals) : 0;
}

/* ---- whole-file read -------------------------------------------------------------- */
static char *read_all(const char *path, size_t *len, char *err, size_t errcap)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t cap = 0, n = 0;
    if (!f) {
        snprintf(err, errcap, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got;
        if (n + 65536 + 1 > cap) {
            char *nb;
            size_t ncap = cap ? 2 * cap : 262144;
            if (ncap > ((size_t)1 << 31)) {
                snprintf(err, errcap, "%s: file larger than 2 GiB", path);
                free(buf);
                fclose(f);
                return NULL;
            }
            nb = realloc(buf, ncap);
            if (!nb) {
                snprintf(err, errcap, "%s: out of memory reading it", path);
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) break;
    }
    if (ferror(f)) {
        snprintf(err, errcap, "%s: read error: %s", path, strerror(errno));
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* ---- main ------------------------------------------------------------------------ */
typedef struct out_job {
    const char *opt;
    out_file f;
    int open, committed;
} out_job;

static int exit_for_status(skerry_status s)
{
    if (s == SKERRY_OK) return EXIT_OK;
    if (skerry_status_usable(s)) return EXIT_PARTIAL;   /* warm start only, budget */
    switch (s) {
    case SKERRY_E_START: case SKERRY_E_GOAL: return EXIT_ENDS;
    case SKERRY_E_PARSE: case SKERRY_E_MAP: return EXIT_INPUT;
    case SKERRY_E_ARG: return EXIT_USAGE;
    default: return EXIT_PLAN;
    }
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static void inv_proj(void *ctx, double n, double e, double *lat, double *lon)
{
    cli_map_inverse((const cli_map *)ctx, n, e, lat, lon);
}

/* Explain a start/goal that is not free (into buf, one line). */
static void explain_end(const skerry_planner *p, const char *what, const skerry_pose *q,
                        double clearance, char *buf, size_t cap)
{
    skerry_point pt;
    pt.north_m = q->north_m;
    pt.east_m = q->east_m;
    if (!skerry_point_is_free(p, pt, 0.0))
        snprintf(buf, cap, "%s (%.1f N, %.1f E) is on land or outside the map boundary",
                 what, q->north_m, q->east_m);
    else
        snprintf(buf, cap, "%s (%.1f N, %.1f E) is within the %g m clearance (plus the "
                 "hull's half-size) of land or of the map boundary", what, q->north_m,
                 q->east_m, clearance);
}

int main(int argc, char **argv)
{
    cli_opts o;
    cli_map map;
    cli_scenario scen;
    skerry_settings st;
    skerry_limits lim;
    skerry_port port;
    skerry_vessel_params vp;
    skerry_vessel vessel;
    skerry_pose start, goal;
    skerry_result res;
    skerry_info info;
    skerry_map_info mi;
    skerry_planner *pl = NULL;
    void *pool = NULL;
    size_t pool_size = 0;
    char err[512], ends_msg[256] = "";
    int rc, code, attempt, has_scen = 0, have_mi = 0;
    skerry_status s;
    double straight;
    const char *vessel_name = "telemetron (built-in)";
    char vessel_label[64];
    out_job jobs[5];
    int njobs = 0, k, have_replan = 0, first_counts[4];
    skerry_result rres;
    skerry_info rinfo;
    skerry_status rs = SKERRY_OK;
    skerry_pose rstart;
    out_replan orp;
    cli_backend progress_be;
    struct skerry_nlp_backend progress_backend;
    chart_map chart;                /* a map read through GDAL (empty otherwise) */
    cx_summary cxs;

    rc = parse_args(argc, argv, &o);
    if (rc > 0) return EXIT_OK;
    if (rc < 0) return EXIT_USAGE;
    quiet_flag = o.quiet;
    o.cx.quiet = o.quiet;
    if (o.ipopt_opts[0] && skerry_ipopt_check_options(o.ipopt_opts, err, sizeof err) != 0) {
        fail_line("--ipopt-option: %s", err);
        return EXIT_USAGE;
    }

    memset(&map, 0, sizeof map);
    memset(&res, 0, sizeof res);
    memset(&info, 0, sizeof info);
    memset(&start, 0, sizeof start);
    memset(&goal, 0, sizeof goal);
    skerry_settings_default(&st);

    /* map */
    memset(&chart, 0, sizeof chart);
    if (cli_map_load(&map, o.map, has_ext(o.map, ".geojson") || has_ext(o.map, ".json"),
                     err, sizeof err, &o.cx, o.vessel, &chart) != 0) {
        fail_line("%s", err);
        cli_map_free(&map);
        return EXIT_INPUT;
    }
    if (chart.desc.npts > 0 && !o.quiet) cx_print_layers(&chart);
    o.cx.map_credit = map.osm_credit ? "Map data (c) OpenStreetMap contributors, ODbL 1.0."
                                     : NULL;   /* into --export-map (cli_charts.c) */
    if (!o.scenario && !o.has_start && !o.has_goal) {   /* map only (cli_charts.c) */
        code = cx_map_only(&o.cx, &map.desc, &chart, map.name, o.svg,
                           map.osm_credit ? "\xc2\xa9 OpenStreetMap contributors" : NULL);
        cli_map_free(&map);
        return code;
    }
    progress("map %s: %d rings, %d vertices%s (%.0f ms)", base_name(o.map), map.desc.nrings,
             map.desc.npts, map.desc.has_origin ? "" : ", no WGS84 origin", map.load_ms);
    if ((o.cx.mission || o.cx.gpx) && !map.desc.has_origin) {
        fail_line("%s needs a map with a WGS84 origin; %s has none (give --origin LAT,LON)",
                  o.cx.mission ? "--mission" : "--gpx", o.map);
        cli_map_free(&map);
        return EXIT_USAGE;
    }
    if ((o.start_ll || o.goal_ll || o.geojson) && !map.desc.has_origin) {
        fail_line("%s needs a map with a WGS84 origin; %s has none",
                  o.geojson ? "--geojson" : o.start_ll ? "--start-ll" : "--goal-ll", o.map);
        cli_map_free(&map);
        return EXIT_USAGE;
    }

    /* scenario */
    if (o.scenario) {
        if (cli_scenario_find(&scen, &map, o.map, o.scenarios, o.scenario, err, sizeof err) != 0) {
            fail_line("%s", err);
            cli_map_free(&map);
            return EXIT_INPUT;
        }
        has_scen = 1;
        cx_note_scenario_draft(map.chart, scen.draft_m, scen.under_keel_m, o.quiet);
        start.north_m = scen.start[0];
        start.east_m = scen.start[1];
        start.psi_rad = scen.start_heading_deg * CLI_PI / 180.0;
        goal.north_m = scen.goal[0];
        goal.east_m = scen.goal[1];
        if (scen.goal_heading_set) {
            goal.psi_rad = scen.goal_heading_deg * CLI_PI / 180.0;
            st.goal_heading_set = 1;
        }
        if (scen.clearance_m >= 0) st.clearance_m = scen.clearance_m;
        progress("scenario %s: start %.1f N %.1f E heading %g deg, goal %.1f N %.1f E%s",
                 o.scenario, scen.start[0], scen.start[1], scen.start_heading_deg,
                 scen.goal[0], scen.goal[1],
                 scen.reprojected ? " (moved from the scenario file's origin)" : "");
    }
    if ((o.start_ll && cx_check_ll(&map.desc, "--start-ll", o.start)) ||
        (o.goal_ll && cx_check_ll(&map.desc, "--goal-ll", o.goal))) {   /* cli_charts.c */
        cli_map_free(&map);
        return EXIT_USAGE;
    }
    if (o.has_start) {
        double n = o.start[0], e = o.start[1];
        if (o.start_ll) cli_map_forward(&map, o.start[0], o.start[1], &n, &e);
        start.north_m = n;
        start.east_m = e;
        start.psi_rad = o.start_nf == 3 ? o.start[2] * CLI_PI / 180.0 : 0.0;
    }
    if (o.has_goal) {
        double n = o.goal[0], e = o.goal[1];
        if (o.goal_ll) cli_map_forward(&map, o.goal[0], o.goal[1], &n, &e);
        goal.north_m = n;
        goal.east_m = e;
        st.goal_heading_set = o.goal_nf == 3;
        goal.psi_rad = o.goal_nf == 3 ? o.goal[2] * CLI_PI / 180.0 : 0.0;
    }

    {   /* a plan from a point to itself is not a plan */
        double d = hypot(goal.north_m - start.north_m, goal.east_m - start.east_m);
        if (!(d >= CLI_MIN_START_GOAL_M)) {
            fail_line("start (%.3f N, %.3f E) and goal (%.3f N, %.3f E) are %.3g m apart; "
                      "they must be at least %g m apart", start.north_m, start.east_m,
                      goal.north_m, goal.east_m, d, CLI_MIN_START_GOAL_M);
            cli_map_free(&map);
            return EXIT_USAGE;
        }
    }

    /* settings */
    if (o.roadmap >= 0) st.roadmap = (skerry_roadmap_kind)o.roadmap;
    if (o.search >= 0) st.search = o.search;
    if (o.bridges >= 0) st.roadmap_bridges = o.bridges;
    if (o.straits >= 0) st.roadmap_straits = o.straits;
    st.node_bounds_only = o.node_bounds_only;
    if (o.has_dd) st.dd_m = o.dd;
    if (o.has_clearance) st.clearance_m = o.clearance;
    if (o.has_tmax) st.t_max_s = o.tmax;
    if (o.has_budget) st.budget_s = o.budget;
    if (o.intervals > 0) st.intervals = o.intervals;
    if (o.ipopt_opts[0]) st.ipopt_options = o.ipopt_opts;
    st.steps = o.steps;
    if (o.has_start_vel) {
        start.u_mps = o.start_vel[0];
        start.v_mps = o.start_vel[1];
        start.r_radps = o.start_vel[2] * CLI_PI / 180.0;
    }
    if (o.has_goal_speed) goal.u_mps = o.goal_speed;
    if (o.vessel) {
        size_t len = 0;
        skerry_error verr;
        char *txt = read_all(o.vessel, &len, err, sizeof err);
        if (!txt) {
            fail_line("--vessel: %s", err);
            cli_map_free(&map);
            return EXIT_INPUT;
        }
        skerry_error_clear(&verr);
        s = skerry_vessel_parse(&vp, txt, len, o.vessel, &verr);
        free(txt);
        if (s != SKERRY_OK) {
            fail_line("%s", verr.msg[0] ? verr.msg : skerry_status_str(s));
            cli_map_free(&map);
            return EXIT_INPUT;
        }
        if (fabs(vp.X_min_N) > CLI_MAX_THRUST_N || vp.X_max_N > CLI_MAX_THRUST_N ||
            fabs(vp.N_min_Nm) > CLI_MAX_MOMENT_NM || vp.N_max_Nm > CLI_MAX_MOMENT_NM) {
            fail_line("--vessel %s: thrust limits X %g..%g N, N %g..%g N m are beyond what "
                      "plan_cli accepts (|X| <= %g N, |N| <= %g N m)", o.vessel, vp.X_min_N,
                      vp.X_max_N, vp.N_min_Nm, vp.N_max_Nm, CLI_MAX_THRUST_N,
                      CLI_MAX_MOMENT_NM);
            cli_map_free(&map);
            return EXIT_USAGE;
        }
        {   /* the planner's surge-acceleration limit (src/vessel.h), before any work */
            double f = vp.X_max_N > -vp.X_min_N ? vp.X_max_N : -vp.X_min_N;
            if (!(f <= CLI_MAX_ACCEL_MPS2 * vp.M[0])) {
                fail_line("--vessel %s: full thrust %g N over the surge mass M[0] = %g kg is "
                          "%g m/s^2, beyond the %g m/s^2 (2 g) a surface vessel reaches "
                          "(the planner's limit)", o.vessel, f, vp.M[0], f / vp.M[0],
                          CLI_MAX_ACCEL_MPS2);
                cli_map_free(&map);
                return EXIT_USAGE;
            }
        }
        vessel.params = &vp;
        st.vessel = &vessel;
        snprintf(vessel_label, sizeof vessel_label, "%s (%s)", vp.name, base_name(o.vessel));
        vessel_name = vessel_label;
    }
    {   /* nominal speed for t_max = L / U: --speed, default min(5 m/s, u_max) */
        skerry_vessel_params tv;
        if (o.vessel) tv = vp; else skerry_vessel_telemetron(&tv);
        if (o.has_speed) st.u_nom_mps = o.speed;
        else st.u_nom_mps = tv.u_max_mps < 5.0 ? tv.u_max_mps : 5.0;
    }

    /* step 3's back end; its progress on stderr unless --quiet */
    if (o.backend == 1) st.backend = skerry_nlp_backend_native();
    if (!o.quiet && st.steps >= 3 && skerry_nlp_backend_ipopt()) {
        progress_be.inner = o.backend == 1 ? skerry_nlp_backend_native() : skerry_nlp_backend_ipopt();
        progress_be.name = o.backend == 1 ? "native" : "Ipopt";
        progress_backend.solve = wb_solve;
        progress_backend.ctx = &progress_be;
        st.backend = &progress_backend;
    }

    /* planner: limits from the map, pool from the heap (tools may malloc) */
    skerry_port_posix(&port, SKERRY_LOG_INFO);
    port.log = cli_port_log;
    straight = hypot(goal.north_m - start.north_m, goal.east_m - start.east_m);
    {   /* no route is longer than a few map diagonals: keep the first pool modest (the
           planner names a limit that is too small and plan_cli retries bigger) */
        double diag = map_diagonal(&map.desc);
        if (straight > diag) straight = diag;
    }
    size_limits(&lim, &map.desc, &st, straight);
    lim.native_nlp = o.backend == 1;   /* the pool holds the native back end's work */
    for (attempt = 0;; attempt++) {
        skerry_error merr;
        free(pool);
        pool = NULL;
        pool_size = skerry_memsize(&lim);
        if (pool_size == 0) {
            fail_line("internal: limits rejected by skerry_memsize");
            cli_map_free(&map);
            return EXIT_PLAN;
        }
        if (pool_size / 1048576.0 > CLI_MAX_POOL_MB) {
            fail_line("the planner pool for this map and these settings would be %.0f MB, "
                      "more than plan_cli's %.0f MB cap (limit %s); a larger --dd needs "
                      "less", pool_size / 1048576.0, CLI_MAX_POOL_MB,
                      attempt == 0 ? "from the map" : info.capacity_limit);
            free(pool);
            cli_map_free(&map);
            return attempt == 0 ? EXIT_USAGE : EXIT_PLAN;
        }
        pool = malloc(pool_size);
        if (!pool) {
            fail_line("cannot allocate a %.0f MB planner pool for this map (dd %g m); a larger --dd needs less", pool_size / 1048576.0, st.dd_m);
            cli_map_free(&map);
            return EXIT_PLAN;
        }
        s = skerry_create(&lim, pool, pool_size, &port, &pl);
        if (s != SKERRY_OK) {
            fail_line("skerry_create: %s", skerry_status_str(s));
            break;
        }
        skerry_error_clear(&merr);
        s = skerry_set_map(pl, &map.desc, &merr);
        if (s != SKERRY_OK) {
            fail_line("%s", merr.msg[0] ? merr.msg : skerry_status_str(s));
            free(pool);
            cli_map_free(&map);
            return EXIT_INPUT;
        }
        have_mi = skerry_get_map_info(pl, &mi) == SKERRY_OK;
        if (attempt == 0 && have_mi)
            progress("map checked: %d land polygons, %d holes, %d vertices, %d duplicate "
                     "vertices repaired", mi.land_polygons, mi.holes, mi.vertices,
                     mi.repaired_duplicates);
        if (attempt == 0 && !o.has_replan) {
            /* fit the limits and the pool to this map and request (public API): a
               planner in a pool of exactly skerry_memsize_for plans it the same way.
               A replan may need more than the first plan (another route): sized from
               the map's limits as before. */
            skerry_limits fl;
            size_t fbytes = 0;
            if (skerry_memsize_for(pl, &start, &goal, &st, &fl, &fbytes) == SKERRY_OK &&
                fbytes > 0 && fbytes < pool_size) {
                void *fpool = malloc(fbytes);
                skerry_planner *fp = NULL;
                if (fpool && skerry_create(&fl, fpool, fbytes, &port, &fp) == SKERRY_OK &&
                    skerry_set_map(fp, &map.desc, &merr) == SKERRY_OK) {
                    free(pool);
                    pool = fpool;
                    pool_size = fbytes;
                    pl = fp;
                    lim = fl;
                } else {
                    free(fpool);
                }
            }
        }
        if (attempt == 0) {
            progress("planning: %s roadmap, dd %g m, clearance %g m, steps 1-%d, pool %.1f MB",
                     st.roadmap == SKERRY_ROADMAP_GRID ? "grid" : "voronoi", st.dd_m,
                     st.clearance_m, st.steps, pool_size / 1048576.0);
        }
        memset(&res, 0, sizeof res);
        memset(&info, 0, sizeof info);
        s = skerry_plan(pl, &start, &goal, &st, &res, &info);
        /* behind the progress wrapper the planner sees a plug-in: name the real one */
        if (info.nlp_backend && st.backend == &progress_backend)
            info.nlp_backend = o.backend == 1 ? "native" : "ipopt";
        if (s == SKERRY_E_CAPACITY && attempt < 4) {
            int grown = 1;
            switch (info.limit) {
            case SKERRY_LIMIT_INTERVALS: lim.max_intervals = clamp_limit(lim.max_intervals * 2.0); break;
            case SKERRY_LIMIT_GENERATORS: lim.max_generators = clamp_limit(lim.max_generators * 2.0); break;
            case SKERRY_LIMIT_NODES: lim.max_nodes = clamp_limit(lim.max_nodes * 2.0); break;
            case SKERRY_LIMIT_PATH: lim.max_path = clamp_limit(lim.max_path * 4.0); break;
            default: grown = 0; break;
            }
            if (grown) {
                progress("limit %s too small, retrying with a larger pool",
                         skerry_limit_name(info.limit));
                continue;
            }
        }
        break;
    }
    if (!pl) {
        free(pool);
        cli_map_free(&map);
        return EXIT_PLAN;
    }

    /* progress summary per step (for the steps that ran) */
    if (info.roadmap_nodes > 0 && res.n_roadmap_path > 0)
        progress("step 1: %s roadmap, %d generators, %d nodes, %d edges; A* path %.0f m, "
                 "%d points; %.1f ms",
                 info.roadmap_kind == SKERRY_ROADMAP_GRID ? "grid" : "voronoi",
                 info.generators, info.roadmap_nodes, info.roadmap_edges,
                 info.roadmap_length_m, res.n_roadmap_path, info.roadmap_ms);
    if (info.roadmap_nodes > 0 && res.n_roadmap_path > 0)
        progress("step 1: path of %s%s (%d candidates refined), %d roadmap bridges, "
                 "%d strait nodes",
                 info.search_used == SKERRY_SEARCH_THETA ? "Theta*" : "A*",
                 info.search_bridged ? " on the bridged roadmap" : "",
                 info.search_candidates, info.roadmap_bridges, info.roadmap_strait_nodes);
    else if (info.roadmap_nodes > 0)
        progress("step 1: %s roadmap, %d generators, %d nodes, %d edges; no A* path; %.1f ms",
                 info.roadmap_kind == SKERRY_ROADMAP_GRID ? "grid" : "voronoi",
                 info.generators, info.roadmap_nodes, info.roadmap_edges, info.roadmap_ms);
    if (st.steps >= 2 && res.n_refined_path > 0)
        progress("step 2: refined path %.0f m, %d points; warm start %d samples, cost %.4g; "
                 "%.1f ms", info.refined_length_m, res.n_refined_path, res.n_warmstart,
                 info.warmstart_cost, info.refine_ms);
    if (st.steps >= 3 && res.n_warmstart > 0) {
        char objtxt[48] = "";
        if (s == SKERRY_OK || s == SKERRY_W_BUDGET)
            snprintf(objtxt, sizeof objtxt, ", objective %.6g", info.objective);
        progress("step 3: %d intervals, t_max %.1f s; %d %s iterations (%s)%s; %.1f ms "
                 "(callbacks %.1f ms, projection %.1f ms)", info.intervals, info.t_max_s,
                 info.iterations, o.backend == 1 ? "native" : "Ipopt", info.solver_status_text ? info.solver_status_text : "?",
                 objtxt, info.ocp_ms, info.callback_ms, info.project_ms);
    }
    if (res.n_trajectory > 0)
        progress("verification: %s, min clearance %.2f m, goal error %.3f m, energy %.4g J",
                 info.verified ? "passed"
                 : s == SKERRY_W_WARMSTART_ONLY ? "returning the warm start (keeps the "
                                                  "clearance, not dynamically feasible)"
                 : "FAILED", info.min_clearance_m, info.goal_error_m, info.energy_J);
    progress("total %.1f ms, pool high-water %.2f MB of %.2f MB", info.total_ms,
             info.memory_bytes / 1048576.0, pool_size / 1048576.0);

    code = exit_for_status(s);
    /* --replan-at: replan from the trajectory's state at T (plus the offset); the
       outputs then show the replanned trajectory */
    if (o.has_replan && code == EXIT_OK && st.steps == 3) {
        skerry_pose cur;
        if (skerry_plan_state_at(pl, o.replan_at, &cur, NULL, NULL) != SKERRY_OK) {
            fail_line("--replan-at: no verified plan to replan from");
            code = EXIT_PLAN;
        } else {
            cur.north_m += o.replan_off[0];
            cur.east_m += o.replan_off[1];
            cur.psi_rad += o.replan_off[2] * CLI_PI / 180.0;
            memset(&rres, 0, sizeof rres);
            rs = skerry_replan(pl, o.replan_at, &cur, &goal, &st, &rres, &rinfo);
            have_replan = 1;
            rstart = cur;
            progress("replan at %.1f s from %.1f N %.1f E heading %.1f deg, %.2f m/s: %s, %s%s%s; "
                     "%d Ipopt iterations, step 3 %.1f ms, total %.1f ms; energy %.4g J (the "
                     "previous plan's from there: %.4g J)", o.replan_at, cur.north_m, cur.east_m,
                     cur.psi_rad * 180.0 / CLI_PI, cur.u_mps, skerry_status_str(rs),
                     rinfo.replan == SKERRY_REPLAN_WARM ? "warm (from the previous plan)"
                                                        : "full plan",
                     rinfo.replan_reason[0] ? ": " : "", rinfo.replan_reason, rinfo.iterations,
                     rinfo.ocp_ms, rinfo.total_ms, rinfo.energy_J, rinfo.previous_tail_energy_J);
            if (rs != SKERRY_OK && rs != SKERRY_W_BUDGET && rs != SKERRY_W_WARMSTART_ONLY) {
                fail_line("replan failed: %s%s%s", skerry_status_str(rs),
                          rinfo.detail[0] ? ": " : "", rinfo.detail);
                if (rs == SKERRY_E_START) code = EXIT_ENDS;
                code = EXIT_PLAN;
            } else if (rs != SKERRY_OK) {
                code = EXIT_PARTIAL;
            }
        }
    }
    {   /* the first plan's counts for the summary; the results the outputs show (the
           first plan's are gone from the pool once the replan ran) */
        first_counts[0] = res.n_trajectory; first_counts[1] = res.n_warmstart;
        first_counts[2] = res.n_roadmap_path; first_counts[3] = res.n_refined_path;
        if (have_replan) res = rres;
    }
    if (s == SKERRY_E_START) explain_end(pl, "start", &start, st.clearance_m, ends_msg, sizeof ends_msg);
    if (s == SKERRY_E_GOAL) explain_end(pl, "goal", &goal, st.clearance_m, ends_msg, sizeof ends_msg);
    if (code == EXIT_ENDS) {
        fail_line("%s", info.detail[0] ? info.detail : ends_msg[0] ? ends_msg : skerry_status_str(s));
        cx_explain_chart(map.chart, s == SKERRY_E_START ? "start" : "goal", &start, &goal);
    } else if (code != EXIT_OK && code != EXIT_PARTIAL && !have_replan) {
        if (s == SKERRY_E_NOPATH) cx_explain_chart(map.chart, "route", &start, &goal);
        if (info.capacity_limit[0])
            fail_line("planning failed: %s (limit %s)", skerry_status_str(s),
                      info.capacity_limit);
        else if (s == SKERRY_E_NOPATH)
            fail_line("planning failed: no route from start (%.1f N, %.1f E) to goal (%.1f N, "
                      "%.1f E) in the %s roadmap (dd %g m, clearance %g m): the goal may lie "
                      "in enclosed water or behind passages narrower than the clearance allows",
                      start.north_m, start.east_m, goal.north_m, goal.east_m,
                      st.roadmap == SKERRY_ROADMAP_GRID ? "grid" : "voronoi", st.dd_m,
                      st.clearance_m);
        else if (s == SKERRY_E_VERIFY && info.solver_status_text && info.solver_status_text[0])
            fail_line("planning failed: %s (step 3 ended with \"%s\" after %d iterations; "
                      "t_max %.0f s, %d intervals)", skerry_status_str(s),
                      info.solver_status_text, info.iterations, info.t_max_s, info.intervals);
        else if (info.budget_note[0])
            fail_line("planning failed: %s (%s)", skerry_status_str(s), info.budget_note);
        else if (info.fallback_text && info.fallback_text[0])
            fail_line("planning failed: %s (the warm start is not returned: %s)",
                      skerry_status_str(s), info.fallback_text);
        else
            fail_line("planning failed: %s%s%s", skerry_status_str(s),
                      info.detail[0] ? ": " : "", info.detail);
    } else if (code == EXIT_PARTIAL && !have_replan) {
        progress("note: %s", skerry_status_str(s));
    }

    /* outputs: all written to .tmp, renamed only when every one is complete */
    {
        int ok_plan = code == EXIT_OK || code == EXIT_PARTIAL;
        int werr = 0;
        const skerry_point *rn = NULL;
        const int *re = NULL;
        int rnn = 0, rne = 0;
        skerry_map_desc md;
        char title[256], sub[320];
        const char *tok = out_status_token(s);
        const char *traj_label = s == SKERRY_W_WARMSTART_ONLY ? "trajectory (warm start only)"
                                 : s == SKERRY_W_BUDGET ? "trajectory (step 3, not converged)"
                                 : "trajectory (step 3)";
        memset(jobs, 0, sizeof jobs);
        if (skerry_get_roadmap(pl, &rn, &rnn, &re, &rne) != SKERRY_OK) {
            rn = NULL; re = NULL; rnn = rne = 0;
        }
        if (skerry_get_map(pl, &md) != SKERRY_OK) md = map.desc;
        snprintf(title, sizeof title, "skerry: %s%s%s: %s", map.name,
                 has_scen ? ", scenario " : "", has_scen ? o.scenario : "", tok);
        {   /* caption: what each step produced */
            size_t L;
            snprintf(sub, sizeof sub, "%s dd %g m: %d nodes; clearance %g m; A* %.0f m",
                     st.roadmap == SKERRY_ROADMAP_GRID ? "grid" : "Voronoi", st.dd_m,
                     info.roadmap_nodes, st.clearance_m, info.roadmap_length_m);
            L = strlen(sub);
            if (res.n_refined_path > 0 && L < sizeof sub)
                snprintf(sub + L, sizeof sub - L, ", refined %.0f m", info.refined_length_m);
            L = strlen(sub);
            if (info.t_max_s > 0 && L < sizeof sub)
                snprintf(sub + L, sizeof sub - L, "; t_max %.0f s", info.t_max_s);
            L = strlen(sub);
            if (first_counts[0] > 0 && L < sizeof sub)
                snprintf(sub + L, sizeof sub - L, "; energy %.3g J, %d iterations, "
                         "min clearance %.1f m", info.energy_J, info.iterations,
                         info.min_clearance_m);
            L = strlen(sub);
            if (have_replan && L < sizeof sub)
                snprintf(sub + L, sizeof sub - L, "; shown: the replan from %.0f s (%s, "
                         "%d iterations, energy %.3g J)", o.replan_at,
                         rinfo.replan == SKERRY_REPLAN_WARM ? "warm" : "full",
                         rinfo.iterations, rinfo.energy_J);
        }

        for (k = 0; k < 5 && !werr; k++) {
            const char *path = NULL, *opt = NULL;
            out_job *j = &jobs[njobs];
            int wr = 0;
            switch (k) {
            case 0: path = o.csv; opt = "--csv"; break;
            case 1: path = o.geojson; opt = "--geojson"; break;
            case 2: path = o.svg; opt = "--svg"; break;
            case 3: path = o.plot; opt = "--plot"; break;
            default: path = o.json; opt = "--json"; break;
            }
            if (!path) continue;
            if (k < 4 && !ok_plan) continue;
            if (code == EXIT_USAGE) continue;   /* exit 2 leaves nothing behind */
            j->opt = opt;
            if (out_open(&j->f, path, err, sizeof err) != 0) {
                fail_line("%s: %s", opt, err);
                werr = 1;
                break;
            }
            j->open = 1;
            njobs++;
            if (k == 0) {
                const skerry_sample *smp = res.n_trajectory > 0 ? res.trajectory : res.warmstart;
                int n = res.n_trajectory > 0 ? res.n_trajectory : res.n_warmstart;
                wr = out_write_csv_ll(j->f.f, smp, n, map.desc.has_origin ? inv_proj : NULL,
                                      &map);
            } else if (k == 1) {
                out_geo_input gi;
                gi.res = &res;
                gi.start = have_replan ? rstart : start;
                gi.goal = goal;
                gi.status = tok;
                gi.energy_J = res.n_trajectory > 0 ? (have_replan ? rinfo.energy_J : info.energy_J) : NAN;
                gi.t_max_s = info.t_max_s;
                gi.inv = inv_proj;
                gi.inv_ctx = &map;
                wr = out_write_geojson(j->f.f, &gi);
            } else if (k == 2) {
                svg_scene sc;
                svg_layer ul;   /* a chart's depth areas under the land (cli_charts.h) */
                memset(&sc, 0, sizeof sc);
                sc.map = &md;
                sc.rm_nodes = rn; sc.rm_n = rnn; sc.rm_edges = re; sc.rm_ne = rne;
                sc.res = &res;
                sc.start = have_replan ? rstart : start; sc.goal = goal;
                sc.has_start = sc.has_goal = 1;
                sc.goal_heading_set = st.goal_heading_set;
                sc.clearance_m = st.clearance_m;
                sc.view_route = o.view_route;
                sc.title = title;
                sc.subtitle = sub;
                sc.credit = map.osm_credit ? "\xc2\xa9 OpenStreetMap contributors" : NULL;
                sc.traj_label = traj_label;
                sc.graticule = o.cx.graticule;   /* --graticule yes */
                if (cx_svg_underlay(map.chart, &ul)) sc.underlay = &ul;
                wr = svg_write_map(j->f.f, &sc);
            } else if (k == 3) {
                wr = svg_write_plot(j->f.f, &res, title, sub, traj_label);
            } else {
                out_summary sm;
                memset(&sm, 0, sizeof sm);
                sm.info = &info;
                sm.settings = &st;
                sm.status = tok;
                sm.status_text = info.status_text ? info.status_text : skerry_status_str(s);
                sm.exit_code = code;
                sm.map_file = o.map;
                sm.map_name = map.name;
                sm.scenario = has_scen ? o.scenario : NULL;
                sm.map = have_mi ? &mi : NULL;
                sm.start = start;
                sm.goal = goal;
                sm.goal_heading_set = st.goal_heading_set;
                sm.vessel_name = vessel_name;
                sm.limits_pool_bytes = (double)pool_size;
                sm.limits = &lim;
                sm.n_trajectory = first_counts[0];
                sm.n_warmstart = first_counts[1];
                sm.n_roadmap_path = first_counts[2];
                sm.n_refined_path = first_counts[3];
                if (have_replan) {
                    orp.at_s = o.replan_at;
                    orp.offset[0] = o.replan_off[0];
                    orp.offset[1] = o.replan_off[1];
                    orp.offset[2] = o.replan_off[2];
                    orp.info = &rinfo;
                    orp.status = out_status_token(rs);
                    orp.n_trajectory = rres.n_trajectory;
                    sm.replan = &orp;
                }
                memset(&cxs, 0, sizeof cxs);   /* origin, start/goal lat/lon, chart */
                cxs.chart = chart.desc.npts > 0 ? &chart : NULL;
                cxs.has_origin = map.desc.has_origin;
                cxs.lat0_deg = map.desc.lat0_deg;
                cxs.lon0_deg = map.desc.lon0_deg;
                cxs.start = start;
                cxs.goal = goal;
                cxs.has_ends = 1;
                cxs.route_blocked = s == SKERRY_E_NOPATH;   /* chart.route_depth */
                sm.extra = cx_write_json;
                sm.extra_ctx = &cxs;
                wr = out_write_summary(j->f.f, &sm);
            }
            if (wr != 0) {
                fail_line("%s: could not write %s", opt, j->f.path);
                werr = 1;
            }
        }
        for (k = 0; k < njobs; k++) {
            if (!jobs[k].open) continue;
            if (werr) {
                out_abort(&jobs[k].f);
            } else if (out_commit(&jobs[k].f, err, sizeof err) != 0) {
                fail_line("%s: %s", jobs[k].opt, err);
                werr = 1;
            } else {
                jobs[k].committed = 1;
            }
            jobs[k].open = 0;
        }
        if (!werr && cx_write_outputs(&o.cx, &md, map.chart, map.name, &res, ok_plan,
                                      map.desc.lat0_deg, map.desc.lon0_deg) != 0)
            werr = 1;   /* --export-map, --mission, --gpx (cli_charts.c) */
        if (werr) {
            /* remove the outputs already renamed: all or nothing */
            for (k = 0; k < njobs; k++)
                if (jobs[k].committed && !jobs[k].f.is_stdout && !jobs[k].f.is_direct) remove(jobs[k].f.path);
            code = EXIT_OUTPUT;
        } else {
            for (k = 0; k < njobs; k++)
                if (!jobs[k].f.is_stdout) progress("wrote %s", jobs[k].f.path);
        }
    }
    free(pool);
    cli_map_free(&map);
    return code;
}
