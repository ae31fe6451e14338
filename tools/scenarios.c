/* SPDX-License-Identifier: BSD-3-Clause */
/* Scenarios file reader (libcjson); see scenarios.h. */
#include "scenarios.h"
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void set_err(char *err, size_t cap, const char *path, const char *what, const char *arg)
{
    if (!err || cap == 0) return;
    if (arg) snprintf(err, cap, "%s: %s '%s'.", path, what, arg);
    else snprintf(err, cap, "%s: %s.", path, what);
}

void scen_map_key(const char *map_file, char *key, size_t keycap)
{
    const char *b, *s;
    size_t n;
    if (!key || keycap == 0) return;
    key[0] = '\0';
    if (!map_file) return;
    b = strrchr(map_file, '/');
    s = b ? b + 1 : map_file;
    b = strrchr(s, '\\');
    if (b) s = b + 1;
    n = strlen(s);
    if (n > 8 && !strcmp(s + n - 8, ".geojson")) n -= 8;
    else if (n > 5 && !strcmp(s + n - 5, ".json")) n -= 5;
    else if (n > 4 && !strcmp(s + n - 4, ".map")) n -= 4;
    else if (n > 4 && !strcmp(s + n - 4, ".txt")) n -= 4;
    if (n > 6 && !strncmp(s + n - 6, "_clean", 6)) n -= 6;
    if (n > 4 && !strncmp(s + n - 4, "_osm", 4)) n -= 4;
    if (n >= keycap) n = keycap - 1;
    memcpy(key, s, n);
    key[n] = '\0';
}

static cJSON *load_json(const char *path, char *err, size_t errcap)
{
    FILE *f;
    char *buf = NULL;
    size_t len = 0, cap = 0, n;
    cJSON *root;
    if (!path) { set_err(err, errcap, "(null)", "no scenarios file given", NULL); return NULL; }
    f = fopen(path, "rb");
    if (!f) { set_err(err, errcap, path, "cannot open the scenarios file:", strerror(errno)); return NULL; }
    for (;;) {
        if (len + 4096 > cap) {
            size_t nc = cap ? 2 * cap : 65536;
            char *q = realloc(buf, nc);
            if (!q) { free(buf); fclose(f); set_err(err, errcap, path, "out of memory", NULL); return NULL; }
            buf = q;
            cap = nc;
        }
        n = fread(buf + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    fclose(f);
    root = cJSON_ParseWithLength(buf, len);
    free(buf);
    if (!root) set_err(err, errcap, path, "not valid JSON", NULL);
    return root;
}

/* the map object selected by map_file, or NULL (err set) */
static const cJSON *find_map(const cJSON *root, const char *path, const char *map_file,
                             char *err, size_t errcap, const char **key_out)
{
    const cJSON *maps = cJSON_GetObjectItemCaseSensitive(root, "maps"), *m;
    char want[128], k2[128];
    scen_map_key(map_file, want, sizeof want);
    if (!cJSON_IsObject(maps)) { set_err(err, errcap, path, "no \"maps\" object", NULL); return NULL; }
    cJSON_ArrayForEach(m, maps) {
        const cJSON *file = cJSON_GetObjectItemCaseSensitive(m, "file");
        if (m->string && !strcmp(m->string, want)) { *key_out = m->string; return m; }
        if (cJSON_IsString(file)) {
            scen_map_key(file->valuestring, k2, sizeof k2);
            if (!strcmp(k2, want)) { *key_out = m->string; return m; }
        }
    }
    set_err(err, errcap, path, "no map in the scenarios file matches the map file", map_file ? map_file : "(null)");
    return NULL;
}

/* the "scenarios" array of the map selected by map_file (its object in *map_out, its
   key in *key_out), or NULL (err set) */
static const cJSON *find_scenarios(const cJSON *root, const char *path, const char *map_file,
                                   char *err, size_t errcap, const cJSON **map_out,
                                   const char **key_out)
{
    const cJSON *m, *list;
    if (!cJSON_GetObjectItemCaseSensitive(root, "maps") &&
        cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(root, "scenarios"))) {
        /* a chart scenarios file: {"chart": F, "draft_m", "under_keel_m", "scenarios": [
           {"name", "start_ll": [lat, lon, hdg], "goal_ll": [lat, lon(, hdg)]}]} */
        const cJSON *ch = cJSON_GetObjectItemCaseSensitive(root, "chart");
        *map_out = root;
        *key_out = cJSON_IsString(ch) ? ch->valuestring : "chart";
        return cJSON_GetObjectItemCaseSensitive(root, "scenarios");
    }
    m = find_map(root, path, map_file, err, errcap, key_out);
    *map_out = m;
    if (!m) return NULL;
    list = cJSON_GetObjectItemCaseSensitive(m, "scenarios");
    if (!cJSON_IsArray(list)) {
        set_err(err, errcap, path, "the map has no \"scenarios\" array:", *key_out);
        return NULL;
    }
    return list;
}

static int num_array(const cJSON *a, double *v, int minn, int maxn)
{
    const cJSON *x;
    int n = 0;
    if (!cJSON_IsArray(a)) return -1;
    cJSON_ArrayForEach(x, a) {
        if (n >= maxn || !cJSON_IsNumber(x) || !isfinite(x->valuedouble)) return -1;
        v[n++] = x->valuedouble;
    }
    return n >= minn ? n : -1;
}

int scen_find(const char *scenarios_json_path, const char *map_file, const char *name,
              scen_t *out, char *err, size_t errcap)
{
    cJSON *root = load_json(scenarios_json_path, err, errcap);
    const cJSON *m, *list, *s, *cl, *orig;
    const char *key = NULL;
    int rc = -1;
    if (!root) return -1;
    if (!out || !name) { set_err(err, errcap, scenarios_json_path, "scen_find: NULL output or name", NULL); goto done; }
    memset(out, 0, sizeof *out);
    list = find_scenarios(root, scenarios_json_path, map_file, err, errcap, &m, &key);
    if (!list) goto done;
    cJSON_ArrayForEach(s, list) {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(s, "name");
        double st[3], gl[3];
        int ng;
        if (!cJSON_IsString(nm) || strcmp(nm->valuestring, name)) continue;
        if (cJSON_GetObjectItemCaseSensitive(s, "start_ll")) {   /* lat/lon scenario */
            const cJSON *dr = cJSON_GetObjectItemCaseSensitive(root, "draft_m");
            const cJSON *uk = cJSON_GetObjectItemCaseSensitive(root, "under_keel_m");
            if (num_array(cJSON_GetObjectItemCaseSensitive(s, "start_ll"), st, 2, 3) < 2 ||
                fabs(st[0]) > 90.0 || fabs(st[1]) > 180.0) {
                set_err(err, errcap, scenarios_json_path, "\"start_ll\" must be [lat_deg, "
                        "lon_deg(, heading_deg)] in scenario", name);
                goto done;
            }
            ng = num_array(cJSON_GetObjectItemCaseSensitive(s, "goal_ll"), gl, 2, 3);
            if (ng < 0 || fabs(gl[0]) > 90.0 || fabs(gl[1]) > 180.0) {
                set_err(err, errcap, scenarios_json_path, "\"goal_ll\" must be [lat_deg, "
                        "lon_deg(, heading_deg)] in scenario", name);
                goto done;
            }
            if (num_array(cJSON_GetObjectItemCaseSensitive(s, "start_ll"), st, 3, 3) != 3)
                st[2] = 0.0;
            snprintf(out->map, sizeof out->map, "%s", key ? key : "");
            snprintf(out->name, sizeof out->name, "%s", name);
            out->ll = 1;
            out->start_lat_deg = st[0];
            out->start_lon_deg = st[1];
            out->start_heading_deg = st[2];
            out->goal_lat_deg = gl[0];
            out->goal_lon_deg = gl[1];
            out->goal_heading_set = ng == 3;
            out->goal_heading_deg = ng == 3 ? gl[2] : 0.0;
            out->draft_m = cJSON_IsNumber(dr) ? dr->valuedouble : -1.0;
            out->under_keel_m = cJSON_IsNumber(uk) ? uk->valuedouble : -1.0;
            cl = cJSON_GetObjectItemCaseSensitive(root, "clearance_m");
            out->clearance_m = cJSON_IsNumber(cl) ? cl->valuedouble : -1.0;
            rc = 0;
            goto done;
        }
        if (num_array(cJSON_GetObjectItemCaseSensitive(s, "start"), st, 3, 3) != 3) {
            set_err(err, errcap, scenarios_json_path, "\"start\" must be [north_m, east_m, heading_deg] in scenario", name);
            goto done;
        }
        ng = num_array(cJSON_GetObjectItemCaseSensitive(s, "goal"), gl, 2, 3);
        if (ng < 0) {
            set_err(err, errcap, scenarios_json_path, "\"goal\" must be [north_m, east_m(, heading_deg)] in scenario", name);
            goto done;
        }
        snprintf(out->map, sizeof out->map, "%s", key ? key : "");
        {
            const cJSON *file = cJSON_GetObjectItemCaseSensitive(m, "file");
            if (cJSON_IsString(file)) snprintf(out->file, sizeof out->file, "%s", file->valuestring);
        }
        snprintf(out->name, sizeof out->name, "%s", name);
        orig = cJSON_GetObjectItemCaseSensitive(m, "origin");
        if (orig) {
            const cJSON *la = cJSON_GetObjectItemCaseSensitive(orig, "lat");
            const cJSON *lo = cJSON_GetObjectItemCaseSensitive(orig, "lon");
            if (cJSON_IsNumber(la) && cJSON_IsNumber(lo)) {
                out->has_origin = 1;
                out->lat0_deg = la->valuedouble;
                out->lon0_deg = lo->valuedouble;
            }
        }
        out->start_north_m = st[0];
        out->start_east_m = st[1];
        out->start_heading_deg = st[2];
        out->goal_north_m = gl[0];
        out->goal_east_m = gl[1];
        out->goal_heading_set = ng == 3;
        out->goal_heading_deg = ng == 3 ? gl[2] : 0.0;
        out->draft_m = out->under_keel_m = -1.0;
        cl = cJSON_GetObjectItemCaseSensitive(root, "clearance_m");
        out->clearance_m = cJSON_IsNumber(cl) ? cl->valuedouble : -1.0;
        rc = 0;
        goto done;
    }
    {
        char what[160];
        snprintf(what, sizeof what, "map '%s' has no scenario named", key ? key : "?");
        set_err(err, errcap, scenarios_json_path, what, name);
    }
done:
    cJSON_Delete(root);
    return rc;
}

int scen_list(const char *scenarios_json_path, const char *map_file, char (*names)[64],
              int cap, int *count, char *err, size_t errcap)
{
    cJSON *root = load_json(scenarios_json_path, err, errcap);
    const cJSON *m, *list, *s;
    const char *key = NULL;
    int n = 0, rc = -1;
    if (!root) return -1;
    if (count) *count = 0;
    list = find_scenarios(root, scenarios_json_path, map_file, err, errcap, &m, &key);
    if (!list) goto done;
    cJSON_ArrayForEach(s, list) {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(s, "name");
        if (!cJSON_IsString(nm)) continue;
        if (names && n < cap) snprintf(names[n], 64, "%s", nm->valuestring);
        n++;
    }
    if (count) *count = n;
    rc = 0;
done:
    cJSON_Delete(root);
    return rc;
}
