/* SPDX-License-Identifier: BSD-3-Clause */
/* Scenarios file (maps/scenarios.json): named start/goal pairs per map.
 *
 * Structure: {"clearance_m": C, "maps": {NAME: {"file": F, "origin": {"lon", "lat"},
 *   "scenarios": [{"name": S, "start": [north_m, east_m, heading_deg],
 *                  "goal": [north_m, east_m(, heading_deg)]}, ...]}}}
 * Coordinates are in the local NED frame about the map's origin.
 *
 * A map is found from a map file name: the directory and the extension are ignored,
 * and a trailing "_clean" and then "_osm" are stripped, so
 * "maps/stavanger_north_osm.geojson", "stavanger_north_osm_clean.geojson" and
 * "stavanger_north" all select the map "stavanger_north". The map's own "file"
 * entry is normalised the same way and also matches.
 *
 * Functions return 0 on success, -1 with a one-sentence reason in err (naming the
 * scenarios file) otherwise. err may be NULL. Memory: malloc inside, freed before
 * return. */
#ifndef SKERRY_TOOLS_SCENARIOS_H
#define SKERRY_TOOLS_SCENARIOS_H
#include <stddef.h>

typedef struct scen_t {
    char map[64];              /* map key in the file, e.g. "stavanger_north" */
    char file[256];            /* the map's "file" entry */
    char name[64];             /* scenario name */
    int has_origin;            /* 1 if the map entry gives an origin */
    double lat0_deg, lon0_deg;
    double start_north_m, start_east_m, start_heading_deg;
    double goal_north_m, goal_east_m;
    int goal_heading_set;      /* 1 if "goal" has a third number */
    double goal_heading_deg;
    double clearance_m;        /* the file's "clearance_m", or -1 if absent */
    /* A chart scenarios file (../shared/charts/scenarios.json: top-level "scenarios"
       with "start_ll": [lat, lon, heading_deg], "goal_ll": [lat, lon(, heading_deg)],
       any map file): ll = 1 and the ends in WGS84 degrees below (the caller projects
       them about its map's origin; start_/goal_north/east are 0); draft_m and
       under_keel_m from the file, or -1. */
    int ll;
    double start_lat_deg, start_lon_deg, goal_lat_deg, goal_lon_deg;
    double draft_m, under_keel_m;
} scen_t;

/* Reduces a map file name to its map key ("maps/x_osm_clean.geojson" -> "x"). */
void scen_map_key(const char *map_file, char *key, size_t keycap);

/* Looks up scenario `name` of the map selected by map_file (see above). */
int scen_find(const char *scenarios_json_path, const char *map_file, const char *name,
              scen_t *out, char *err, size_t errcap);

/* Names of the scenarios of that map, in file order: writes min(count, cap) names
   into names[i] (each at most 63 chars + NUL) and the full count into *count. */
int scen_list(const char *scenarios_json_path, const char *map_file, char (*names)[64],
              int cap, int *count, char *err, size_t errcap);

#endif
