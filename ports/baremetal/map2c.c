/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * map2c (host build tool of the Cortex-M example): converts a GeoJSON map and one of
 * its scenarios into C arrays for ports/baremetal/firmware_example.c, and sizes the
 * planner's limits and pool for that scenario by planning it once on the host
 * (steps 1-3 as the firmware does: native NLP back end, no projection) and keeping
 * 25 % headroom over the counts it used. The pool size written
 * is skerry_memsize() of those limits on the host; on a 32-bit target the same limits
 * need no more (pointers and size_t are smaller), so it is an upper bound there.
 *
 * usage: map2c MAP.geojson SCENARIOS.json SCENARIO OUTBASE  (writes OUTBASE.c, OUTBASE.h)
 *
 * MAP may also be skerry map text (any name not ending in .geojson/.json), e.g. a chart
 * written by plan_cli --export-map; SCENARIOS may then be a chart scenarios file with
 * lat/lon ends ("start_ll", "goal_ll"), projected about the map's origin.
 */
#include "geojson.h"
#include "scenarios.h"
#include "skerry.h"
#include "skerry_stage.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static int ends_with(const char *s, const char *e)
{
    size_t n = strlen(s), m = strlen(e);
    return n >= m && strcmp(s + n - m, e) == 0;
}

/* A skerry text map into gm (pts/rings malloc'd, freed by geojson_free). */
static int load_text(const char *path, geojson_map *gm, char *msg, size_t cap)
{
    FILE *f = fopen(path, "rb");
    char *txt = NULL;
    long n;
    size_t sz, lines = 1, i;
    skerry_limits lim;
    skerry_planner *p;
    skerry_error e;
    skerry_map_desc d;
    void *buf = NULL;
    int rc = -1;
    memset(gm, 0, sizeof *gm);
    if (!f) { snprintf(msg, cap, "%.200s: cannot open", path); return -1; }
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    txt = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (!txt || fread(txt, 1, (size_t)n, f) != (size_t)n) {
        snprintf(msg, cap, "%.200s: cannot read", path);
        fclose(f);
        free(txt);
        return -1;
    }
    fclose(f);
    for (i = 0; i < (size_t)n; i++) lines += txt[i] == '\n';
    memset(&lim, 0, sizeof lim);
    lim.max_map_vertices = (int)lines + 16;
    lim.max_map_rings = (int)lines + 4;
    lim.max_generators = 3;
    lim.max_nodes = 2;
    lim.max_path = 2;
    sz = skerry_memsize(&lim);
    buf = sz ? malloc(sz) : NULL;
    skerry_error_clear(&e);
    if (buf && skerry_create(&lim, buf, sz, NULL, &p) == SKERRY_OK &&
        skerry_load_map_text(p, txt, (size_t)n, path, &e) == SKERRY_OK &&
        skerry_get_map(p, &d) == SKERRY_OK) {
        gm->pts = malloc(sizeof *gm->pts * (size_t)d.npts);
        gm->rings = malloc(sizeof *gm->rings * (size_t)d.nrings);
        if (gm->pts && gm->rings) {
            memcpy(gm->pts, d.pts, sizeof *gm->pts * (size_t)d.npts);
            memcpy(gm->rings, d.rings, sizeof *gm->rings * (size_t)d.nrings);
            gm->desc = d;
            gm->desc.pts = gm->pts;
            gm->desc.rings = gm->rings;
            snprintf(gm->source, sizeof gm->source, "%s", path);
            gm->desc.source = gm->source;
            rc = 0;
        } else {
            snprintf(msg, cap, "out of memory");
        }
    } else {
        snprintf(msg, cap, "%s", e.msg[0] ? e.msg : "cannot parse the map text");
    }
    free(buf);
    free(txt);
    return rc;
}

/* The leading '#' comment lines of a skerry text map (its source and terms, e.g. the
   NOAA note of a chart exported by plan_cli) as one line for the generated files'
   comment ("*" dropped, so no comment can end early); "" if there are none. */
static void text_note(const char *path, char *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    char line[512];
    size_t n = 0;
    buf[0] = '\0';
    if (!f) return;
    while (fgets(line, sizeof line, f) && line[0] == '#') {
        const char *s = line + 1;
        while (*s == ' ') s++;
        if (n > 0 && n + 1 < cap) buf[n++] = ' ';
        for (; *s && *s != '\n' && *s != '\r' && n + 1 < cap; s++)
            if (*s != '*') buf[n++] = *s;
    }
    buf[n] = '\0';
    fclose(f);
}

static int headroom(int used, int floor_)
{
    long v = (long)used + (long)used / 4 + 16;
    return v < floor_ ? floor_ : (int)v;
}

/* The host settings of the firmware's plan (see plan_on_host). */
static void fw_settings(const scen_t *sc, skerry_settings *set, skerry_pose *start,
                        skerry_pose *goal)
{
    memset(start, 0, sizeof *start);
    memset(goal, 0, sizeof *goal);
    skerry_settings_default(set);
    set->backend = skerry_nlp_backend_native();
    set->project_warmstart = 0;
    set->budget_s = 0.0;
    set->clearance_m = sc->clearance_m > 0 ? sc->clearance_m : 20.0;
    start->north_m = sc->start_north_m; start->east_m = sc->start_east_m;
    start->psi_rad = sc->start_heading_deg * PI / 180.0;
    goal->north_m = sc->goal_north_m; goal->east_m = sc->goal_east_m;
}

/* A host planner for lim in a fresh malloc'd pool (*buf) with gm's map set, or NULL
   (nothing left allocated). */
static skerry_planner *host_planner(const geojson_map *gm, const skerry_limits *lim, void **buf)
{
    size_t need = skerry_memsize(lim);
    skerry_planner *pl;
    skerry_error err;
    *buf = need ? malloc(need) : NULL;
    if (!*buf) return NULL;
    if (skerry_create(lim, *buf, need, NULL, &pl) == SKERRY_OK &&
        skerry_set_map(pl, &gm->desc, &err) == SKERRY_OK)
        return pl;
    free(*buf);
    *buf = NULL;
    return NULL;
}

/* The limits and pool fitted to the firmware's plan (skerry_memsize_for: the map
   region and steps 1-2 measured on the host, which on a 32-bit target take no more,
   step 3 and the native work derived). 0 on success. */
static int fit_on_host(const geojson_map *gm, const scen_t *sc, const skerry_limits *lim,
                       skerry_limits *fitted, size_t *bytes)
{
    void *buf;
    skerry_planner *pl = host_planner(gm, lim, &buf);
    skerry_settings set;
    skerry_pose start, goal;
    int st;
    if (!pl) return -1;
    fw_settings(sc, &set, &start, &goal);
    st = skerry_memsize_for(pl, &start, &goal, &set, fitted, bytes) == SKERRY_OK ? 0 : -1;
    free(buf);
    return st;
}

static int plan_on_host(const geojson_map *gm, const scen_t *sc, const skerry_limits *lim,
                        skerry_info *info)
{
    void *buf;
    skerry_planner *pl = host_planner(gm, lim, &buf);
    skerry_settings set;
    skerry_pose start, goal;
    skerry_result res;
    int st;
    if (!pl) return -1;
    fw_settings(sc, &set, &start, &goal);
    st = (int)skerry_plan(pl, &start, &goal, &set, &res, info);
    free(buf);
    return st == SKERRY_OK ? 0 : -1;
}

int main(int argc, char **argv)
{
    geojson_map gm;
    skerry_error err;
    scen_t sc;
    char msg[256], path[1024], name[64], note[1024];
    const char *credit = "Map data (c) OpenStreetMap contributors, ODbL 1.0.";
    skerry_limits lim, tight, fitted;
    size_t fit_bytes = 0;
    skerry_info info;
    FILE *fc, *fh;
    int i;

    if (argc != 5) {
        fprintf(stderr, "usage: map2c MAP.geojson SCENARIOS.json SCENARIO OUTBASE\n");
        return 2;
    }
    if (ends_with(argv[1], ".geojson") || ends_with(argv[1], ".json")) {
        if (geojson_load_file(argv[1], NULL, &gm, &err) != SKERRY_OK) {
            fprintf(stderr, "map2c: %s\n", err.msg);
            return 3;
        }
    } else if (load_text(argv[1], &gm, msg, sizeof msg) != 0) {
        fprintf(stderr, "map2c: %s\n", msg);
        return 3;
    }
    if (scen_find(argv[2], argv[1], argv[3], &sc, msg, sizeof msg) != 0) {
        fprintf(stderr, "map2c: %s\n", msg);
        geojson_free(&gm);
        return 3;
    }
    if (!gm.osm_credit && !(ends_with(argv[1], ".geojson") || ends_with(argv[1], ".json"))) {
        text_note(argv[1], note, sizeof note);   /* e.g. a chart's NOAA note */
        credit = note[0] ? note : "Map data: as stated in the map file it was made from.";
    }
    if (sc.ll) {   /* lat/lon ends about the map's origin */
        skerry_point q;
        if (!gm.desc.has_origin ||
            skerry_geo_to_ned(gm.desc.lat0_deg, gm.desc.lon0_deg, sc.start_lat_deg,
                              sc.start_lon_deg, &q) != SKERRY_OK) {
            fprintf(stderr, "map2c: scenario %s is in lat/lon; the map needs an origin\n",
                    argv[3]);
            geojson_free(&gm);
            return 3;
        }
        sc.start_north_m = q.north_m;
        sc.start_east_m = q.east_m;
        skerry_geo_to_ned(gm.desc.lat0_deg, gm.desc.lon0_deg, sc.goal_lat_deg,
                          sc.goal_lon_deg, &q);
        sc.goal_north_m = q.north_m;
        sc.goal_east_m = q.east_m;
    }
    skerry_limits_default(&lim);
    lim.native_nlp = 1;
    if (plan_on_host(&gm, &sc, &lim, &info) != 0) {
        fprintf(stderr, "map2c: planning %s on the host failed: %s\n", argv[3],
                info.status_text ? info.status_text : "?");
        return 1;
    }
    tight = lim;
    tight.max_map_vertices = headroom(gm.desc.npts, 4);
    tight.max_map_rings = headroom(gm.desc.nrings, 1);
    tight.max_generators = headroom(info.generators, 3);
    tight.max_nodes = headroom(info.roadmap_nodes, 2);
    tight.max_path = 512;
    /* intervals: the host's count + 16 (not + 25 %: the pool must fit the board's
       16 MB PSRAM, and step 3 is the part of it that grows per interval) */
    tight.max_intervals = info.intervals + 16;
    tight.native_nlp = 1;
    if (plan_on_host(&gm, &sc, &tight, &info) != 0) {
        fprintf(stderr, "map2c: the sized limits do not fit the scenario: %s\n",
                info.status_text ? info.status_text : "?");
        return 1;
    }
    /* the pool: fitted to this plan by skerry_memsize_for, then planned in it */
    if (fit_on_host(&gm, &sc, &tight, &fitted, &fit_bytes) != 0 ||
        plan_on_host(&gm, &sc, &fitted, &info) != 0) {
        fprintf(stderr, "map2c: the fitted limits do not fit the scenario\n");
        return 1;
    }
    tight = fitted;

    {   /* the map's name in the firmware: its file name, C-string safe */
        const char *b = strrchr(argv[1], '/') ? strrchr(argv[1], '/') + 1 : argv[1];
        size_t k = 0;
        for (; *b && *b != '.' && k + 1 < sizeof name; b++)
            if ((*b >= '0' && *b <= '9') || (*b >= 'A' && *b <= 'Z') ||
                (*b >= 'a' && *b <= 'z') || *b == '_' || *b == '-')
                name[k++] = *b;
        name[k] = '\0';
    }
    snprintf(path, sizeof path, "%s.h", argv[4]);
    fh = fopen(path, "w");
    snprintf(path, sizeof path, "%s.c", argv[4]);
    fc = fopen(path, "w");
    if (!fh || !fc) { fprintf(stderr, "map2c: cannot write %s\n", argv[4]); return 1; }
    fprintf(fh, "/* generated by ports/baremetal/map2c from %s, scenario %s. %s */\n", argv[1],
            argv[3], credit);
    fprintf(fh, "#ifndef FIRMWARE_MAP_H\n#define FIRMWARE_MAP_H\n#include \"skerry.h\"\n");
    fprintf(fh, "#define FW_POOL_BYTES %luu\n", (unsigned long)skerry_memsize(&tight));
    fprintf(fh, "/* FW_NOTE pool: skerry_memsize() = %lu bytes for limits V=%d R=%d G=%d "
                "N=%d P=%d I=%d, native NLP work included (host high-water of the plan: "
                "%lu bytes; %d generators, %d nodes, %d intervals) */\n",
            (unsigned long)skerry_memsize(&tight), tight.max_map_vertices,
            tight.max_map_rings, tight.max_generators, tight.max_nodes, tight.max_path,
            tight.max_intervals, (unsigned long)info.memory_bytes, info.generators,
            info.roadmap_nodes, info.intervals);
    fprintf(fh, "#define FW_START_N %.17g\n#define FW_START_E %.17g\n#define FW_START_PSI %.17g\n",
            sc.start_north_m, sc.start_east_m, sc.start_heading_deg * PI / 180.0);
    fprintf(fh, "#define FW_GOAL_N %.17g\n#define FW_GOAL_E %.17g\n",
            sc.goal_north_m, sc.goal_east_m);
    fprintf(fh, "void fw_map_limits(skerry_limits *lim);\nvoid fw_map_desc(skerry_map_desc *d);\n#endif\n");

    fprintf(fc, "/* generated by ports/baremetal/map2c from %s. %s */\n"
                "#include \"firmware_map.h\"\n", argv[1], credit);
    fprintf(fc, "static const skerry_point pts[%d] = {\n", gm.desc.npts);
    for (i = 0; i < gm.desc.npts; i++)
        fprintf(fc, "{%.17g,%.17g},\n", gm.desc.pts[i].north_m, gm.desc.pts[i].east_m);
    fprintf(fc, "};\nstatic const skerry_ring rings[%d] = {\n", gm.desc.nrings);
    for (i = 0; i < gm.desc.nrings; i++)
        fprintf(fc, "{(skerry_ring_kind)%d,%d,%d,%d,%d},\n", (int)gm.desc.rings[i].kind,
                gm.desc.rings[i].first, gm.desc.rings[i].count,
                gm.desc.rings[i].source_line, gm.desc.rings[i].source_feature);
    fprintf(fc, "};\nvoid fw_map_limits(skerry_limits *lim)\n{\n"
                "    skerry_limits_default(lim);\n"
                "    lim->max_map_vertices = %d; lim->max_map_rings = %d;\n"
                "    lim->max_generators = %d; lim->max_nodes = %d;\n"
                "    lim->max_path = %d; lim->max_intervals = %d; lim->native_nlp = 1;\n"
                "    /* from skerry_memsize_for on the host */\n"
                "    lim->map_bytes = %luu; lim->steps12_bytes = %luu; lim->steps12_seal = %luul;\n}\n",
            tight.max_map_vertices, tight.max_map_rings, tight.max_generators,
            tight.max_nodes, tight.max_path, tight.max_intervals,
            (unsigned long)tight.map_bytes, (unsigned long)tight.steps12_bytes,
            tight.steps12_seal);
    fprintf(fc, "void fw_map_desc(skerry_map_desc *d)\n{\n"
                "    d->pts = pts; d->npts = %d; d->rings = rings; d->nrings = %d;\n"
                "    d->has_origin = 1; d->lat0_deg = %.17g; d->lon0_deg = %.17g;\n"
                "    d->source = \"%s\";\n}\n",
            gm.desc.npts, gm.desc.nrings, gm.desc.lat0_deg, gm.desc.lon0_deg, name);
    fclose(fc);
    fclose(fh);
    printf("map2c: %d vertices, %d rings; pool %lu bytes\n", gm.desc.npts, gm.desc.nrings,
           (unsigned long)skerry_memsize(&tight));
    geojson_free(&gm);
    return 0;
}
