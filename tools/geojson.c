/* SPDX-License-Identifier: BSD-3-Clause */
/* GeoJSON map import (libcjson) and the equirectangular projection; see geojson.h. */
#include "geojson.h"
#include "map.h"          /* sk_error_set: the core's message format */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GJ_PI 3.14159265358979323846
#define GJ_D2R (GJ_PI / 180.0)

/* Both go through the library's geo API (skerry_geo_to_ned / _from_ned), so the
   tools and firmware share one projection; NaN for out-of-range input. */
void geojson_project(double lat0_deg, double lon0_deg, double lat_deg, double lon_deg,
                     double *north_m, double *east_m)
{
    skerry_point q;
    if (skerry_geo_to_ned(lat0_deg, lon0_deg, lat_deg, lon_deg, &q) != SKERRY_OK)
        q.north_m = q.east_m = NAN;
    *north_m = q.north_m;
    *east_m = q.east_m;
}

void geojson_unproject(double lat0_deg, double lon0_deg, double north_m, double east_m,
                       double *lat_deg, double *lon_deg)
{
    skerry_point q;
    q.north_m = north_m;
    q.east_m = east_m;
    if (skerry_geo_from_ned(lat0_deg, lon0_deg, q, lat_deg, lon_deg) != SKERRY_OK)
        *lat_deg = *lon_deg = NAN;
}

/* ---- loader state --------------------------------------------------------------- */
typedef struct ll { double lon, lat; } ll;

typedef struct gj_ctx {
    const char *source;
    skerry_error *err;
    ll *pts;   size_t npts, cappts;     /* land vertices in lon/lat (projected at the end) */
    skerry_ring *rings; size_t nrings, caprings;   /* land and hole rings */
    int feature;                        /* current feature index */
    int npolygons, nholes;
    double lon_min, lat_min, lon_max, lat_max;
    int have_coord;
} gj_ctx;

static skerry_status gj_fail(gj_ctx *c, int line, int feature, const char *fmt, const char *a1,
                             long n1)
{
    char reason[200];
    skerry_error *e = c->err;
    /* fmt holds at most one %s and one %ld, in that order */
    if (strstr(fmt, "%s") && strstr(fmt, "%ld")) snprintf(reason, sizeof reason, fmt, a1, n1);
    else if (strstr(fmt, "%s")) snprintf(reason, sizeof reason, fmt, a1);
    else if (strstr(fmt, "%ld")) snprintf(reason, sizeof reason, fmt, n1);
    else snprintf(reason, sizeof reason, "%s", fmt);
    sk_error_set(e, SKERRY_E_PARSE, c->source, line, feature, -1, -1, reason);
    return SKERRY_E_PARSE;
}

static skerry_status gj_nomem(gj_ctx *c)
{
    if (c->err) {
        skerry_error_clear(c->err);
        c->err->status = SKERRY_E_NOMEM;
        snprintf(c->err->source, sizeof c->err->source, "%s", c->source ? c->source : "geojson");
        snprintf(c->err->msg, sizeof c->err->msg, "%s: out of memory while reading the map.",
                 c->err->source);
    }
    return SKERRY_E_NOMEM;
}

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    size_t nc;
    void *q;
    if (need <= *cap) return 1;
    nc = *cap ? *cap : 256;
    while (nc < need) {
        if (nc > ((size_t)-1) / 4 / elem) return 0;
        nc *= 2;
    }
    q = realloc(*p, nc * elem);
    if (!q) return 0;
    *p = q;
    *cap = nc;
    return 1;
}

/* a position [lon, lat(, alt)] */
static skerry_status read_pos(gj_ctx *c, const cJSON *pos, int ring, long k, ll *out)
{
    const cJSON *x, *y;
    int n;
    char where[64];
    snprintf(where, sizeof where, "ring %d, position %ld", ring, k);
    if (!cJSON_IsArray(pos))
        return gj_fail(c, 0, c->feature, "%s is not an array [lon, lat]", where, 0);
    n = cJSON_GetArraySize(pos);
    if (n < 2 || n > 3)
        return gj_fail(c, 0, c->feature, "%s has %ld numbers (expected [lon, lat] or [lon, lat, alt])", where, n);
    x = pos->child;
    y = x ? x->next : NULL;
    if (!cJSON_IsNumber(x) || !cJSON_IsNumber(y) || (n == 3 && !cJSON_IsNumber(y->next)))
        return gj_fail(c, 0, c->feature, "%s holds a value that is not a number", where, 0);
    if (!isfinite(x->valuedouble) || !isfinite(y->valuedouble))
        return gj_fail(c, 0, c->feature, "%s has a non-finite coordinate", where, 0);
    if ((fabs(y->valuedouble) > 1000.0 || fabs(x->valuedouble) > 1000.0))
        return gj_fail(c, 0, c->feature, "%s is not a longitude/latitude: the coordinates "
                       "look projected (metres); RFC 7946 GeoJSON is WGS84 [lon, lat]: "
                       "reproject it (ogr2ogr -s_srs EPSG:<its code> -t_srs EPSG:4326)",
                       where, 0);
    if ((y->valuedouble < -90.0 || y->valuedouble > 90.0) && fabs(x->valuedouble) <= 90.0 &&
        fabs(y->valuedouble) <= 180.0)
        return gj_fail(c, 0, c->feature, "%s: latitude out of range [-90, 90]: latitude "
                       "and longitude look swapped (GeoJSON positions are [lon, lat])", where, 0);
    if (y->valuedouble < -90.0 || y->valuedouble > 90.0)
        return gj_fail(c, 0, c->feature, "%s: latitude out of range [-90, 90]", where, 0);
    if (x->valuedouble < -180.0 || x->valuedouble > 180.0)
        return gj_fail(c, 0, c->feature, "%s: longitude out of range [-180, 180]", where, 0);
    out->lon = x->valuedouble;
    out->lat = y->valuedouble;
    return SKERRY_OK;
}

/* one Polygon's coordinates: an array of linear rings */
static skerry_status read_polygon(gj_ctx *c, const cJSON *coords, int *ring_in_feature)
{
    const cJSON *ring;
    int r = 0;
    if (!cJSON_IsArray(coords))
        return gj_fail(c, 0, c->feature, "polygon coordinates are not an array of rings", NULL, 0);
    if (cJSON_GetArraySize(coords) < 1)
        return gj_fail(c, 0, c->feature, "a polygon with no rings", NULL, 0);
    cJSON_ArrayForEach(ring, coords) {
        const cJSON *pos;
        long k = 0, n;
        size_t first = c->npts;
        ll p0, p;
        skerry_status s;
        int rf = *ring_in_feature;
        if (!cJSON_IsArray(ring))
            return gj_fail(c, 0, c->feature, "ring %ld is not an array of positions", NULL, rf);
        n = cJSON_GetArraySize(ring);
        if (n < 4)
            return gj_fail(c, 0, c->feature,
                           "ring %ld has fewer than 4 positions (a closed ring needs at least 4, RFC 7946)",
                           NULL, rf);
        if (!grow((void **)&c->pts, &c->cappts, c->npts + (size_t)n, sizeof(ll))) return gj_nomem(c);
        if (!grow((void **)&c->rings, &c->caprings, c->nrings + 1, sizeof(skerry_ring))) return gj_nomem(c);
        p0.lon = p0.lat = 0.0;
        cJSON_ArrayForEach(pos, ring) {
            s = read_pos(c, pos, rf, k, &p);
            if (s != SKERRY_OK) return s;
            if (k == 0) p0 = p;
            if (k < n - 1) c->pts[c->npts++] = p;   /* the closing position is dropped */
            if (!c->have_coord || p.lon < c->lon_min) c->lon_min = p.lon;
            if (!c->have_coord || p.lon > c->lon_max) c->lon_max = p.lon;
            if (!c->have_coord || p.lat < c->lat_min) c->lat_min = p.lat;
            if (!c->have_coord || p.lat > c->lat_max) c->lat_max = p.lat;
            c->have_coord = 1;
            k++;
        }
        if (p.lon != p0.lon || p.lat != p0.lat)
            return gj_fail(c, 0, c->feature,
                           "ring %ld is not closed (its last position differs from its first)", NULL, rf);
        c->rings[c->nrings].kind = r == 0 ? SKERRY_RING_LAND : SKERRY_RING_HOLE;
        c->rings[c->nrings].first = (int)first;
        c->rings[c->nrings].count = (int)(c->npts - first);
        c->rings[c->nrings].source_line = 0;
        c->rings[c->nrings].source_feature = c->feature;
        c->nrings++;
        if (r == 0) c->npolygons++; else c->nholes++;
        r++;
        (*ring_in_feature)++;
        if (c->npts > 0x3fffffff || c->nrings > 0x3fffffff)
            return gj_fail(c, 0, c->feature, "the map is too large (more than 2^30 vertices)", NULL, 0);
    }
    return SKERRY_OK;
}

static skerry_status read_geometry(gj_ctx *c, const cJSON *g)
{
    const cJSON *type, *coords, *part;
    int rif = 0;
    if (!g || cJSON_IsNull(g))
        return gj_fail(c, 0, c->feature, "the feature has no geometry (null)", NULL, 0);
    if (!cJSON_IsObject(g))
        return gj_fail(c, 0, c->feature, "the geometry is not an object", NULL, 0);
    type = cJSON_GetObjectItemCaseSensitive(g, "type");
    if (!cJSON_IsString(type))
        return gj_fail(c, 0, c->feature, "the geometry has no \"type\" string", NULL, 0);
    coords = cJSON_GetObjectItemCaseSensitive(g, "coordinates");
    if (!strcmp(type->valuestring, "Polygon")) {
        if (!coords) return gj_fail(c, 0, c->feature, "the Polygon has no \"coordinates\"", NULL, 0);
        return read_polygon(c, coords, &rif);
    }
    if (!strcmp(type->valuestring, "MultiPolygon")) {
        if (!cJSON_IsArray(coords))
            return gj_fail(c, 0, c->feature, "the MultiPolygon \"coordinates\" are not an array", NULL, 0);
        cJSON_ArrayForEach(part, coords) {
            skerry_status s = read_polygon(c, part, &rif);
            if (s != SKERRY_OK) return s;
        }
        return SKERRY_OK;
    }
    if (!strcmp(type->valuestring, "LineString") || !strcmp(type->valuestring, "MultiLineString"))
        return gj_fail(c, 0, c->feature,
                       "a %s (a coastline line?): skerry needs land as Polygon or "
                       "MultiPolygon features; close the coast into land polygons (e.g. "
                       "OSM land polygons, or ogr2ogr -nlt POLYGON on closed lines)",
                       type->valuestring, 0);
    return gj_fail(c, 0, c->feature,
                   "geometry type \"%s\" is not supported (only Polygon and MultiPolygon)",
                   type->valuestring, 0);
}

static skerry_status read_feature(gj_ctx *c, const cJSON *f)
{
    const cJSON *type;
    if (!cJSON_IsObject(f)) return gj_fail(c, 0, c->feature, "the feature is not an object", NULL, 0);
    type = cJSON_GetObjectItemCaseSensitive(f, "type");
    if (!cJSON_IsString(type) || strcmp(type->valuestring, "Feature"))
        return gj_fail(c, 0, c->feature, "the element of \"features\" is not a Feature", NULL, 0);
    return read_geometry(c, cJSON_GetObjectItemCaseSensitive(f, "geometry"));
}

/* a [lon_min, lat_min, lon_max, lat_max] box (4 numbers; 6 for 3-D bboxes) */
static int read_bbox(const cJSON *b, double out[4])
{
    const cJSON *x;
    double v[6];
    int n = 0;
    if (!cJSON_IsArray(b)) return 0;
    cJSON_ArrayForEach(x, b) {
        if (n >= 6 || !cJSON_IsNumber(x) || !isfinite(x->valuedouble)) return 0;
        v[n++] = x->valuedouble;
    }
    if (n == 4) { out[0] = v[0]; out[1] = v[1]; out[2] = v[2]; out[3] = v[3]; }
    else if (n == 6) { out[0] = v[0]; out[1] = v[1]; out[2] = v[3]; out[3] = v[4]; }
    else return 0;
    return 1;
}

static int line_of(const char *text, size_t len, const char *at)
{
    size_t i, n;
    int line = 1;
    if (!at || at < text) return 0;
    n = (size_t)(at - text);
    if (n > len) n = len;
    for (i = 0; i < n; i++) if (text[i] == '\n') line++;
    return line;
}

skerry_status geojson_load(const char *text, size_t len, const char *source,
                           const geojson_options *opt, geojson_map *out, skerry_error *err)
{
    gj_ctx c;
    cJSON *root;
    const cJSON *type, *meta, *feats, *f;
    skerry_status s = SKERRY_OK;
    double bb[4], lat0, lon0;
    size_t i;
    if (!out) return SKERRY_E_ARG;
    memset(out, 0, sizeof *out);
    memset(&c, 0, sizeof c);
    c.source = source ? source : "geojson";
    c.err = err;
    c.feature = -1;
    if (!text) return gj_fail(&c, 0, -1, "no text given", NULL, 0);
    root = cJSON_ParseWithLength(text, len);
    if (!root) {
        const char *at = cJSON_GetErrorPtr();
        int line = (at >= text && at <= text + len) ? line_of(text, len, at) : 0;
        return gj_fail(&c, line, -1, "not valid JSON", NULL, 0);
    }
    if (!cJSON_IsObject(root)) { s = gj_fail(&c, 0, -1, "the top level is not a JSON object", NULL, 0); goto done; }
    type = cJSON_GetObjectItemCaseSensitive(root, "type");
    if (!cJSON_IsString(type)) { s = gj_fail(&c, 0, -1, "the top-level object has no \"type\" (not GeoJSON)", NULL, 0); goto done; }
    meta = cJSON_GetObjectItemCaseSensitive(root, "metadata");
    if (!strcmp(type->valuestring, "FeatureCollection")) {
        feats = cJSON_GetObjectItemCaseSensitive(root, "features");
        if (!cJSON_IsArray(feats)) { s = gj_fail(&c, 0, -1, "the FeatureCollection has no \"features\" array", NULL, 0); goto done; }
        c.feature = 0;
        cJSON_ArrayForEach(f, feats) {
            s = read_feature(&c, f);
            if (s != SKERRY_OK) goto done;
            c.feature++;
        }
        out->nfeatures = c.feature;
    } else if (!strcmp(type->valuestring, "Feature")) {
        c.feature = 0;
        s = read_feature(&c, root);
        if (s != SKERRY_OK) goto done;
        out->nfeatures = 1;
    } else if (!strcmp(type->valuestring, "Polygon") || !strcmp(type->valuestring, "MultiPolygon")) {
        c.feature = 0;
        s = read_geometry(&c, root);
        if (s != SKERRY_OK) goto done;
        out->nfeatures = 1;
    } else {
        s = gj_fail(&c, 0, -1, "the top-level type \"%s\" is not a FeatureCollection, Feature, Polygon or MultiPolygon",
                    type->valuestring, 0);
        goto done;
    }
    c.feature = -1;
    /* boundary box */
    if (meta && read_bbox(cJSON_GetObjectItemCaseSensitive(meta, "bbox_lonlat"), bb)) out->bbox_source = 2;
    else if (read_bbox(cJSON_GetObjectItemCaseSensitive(root, "bbox"), bb)) out->bbox_source = 1;
    else if (c.have_coord) {
        bb[0] = c.lon_min; bb[1] = c.lat_min; bb[2] = c.lon_max; bb[3] = c.lat_max;
        out->bbox_source = 0;
    } else {
        s = gj_fail(&c, 0, -1, "the map has no polygons and no bounding box, so it has no extent", NULL, 0);
        goto done;
    }
    /* land beyond the stated box (real data: clean maps have vertices 1e-7 deg
       outside it) grows the box to hold it, so no land is cut or moved */
    if (c.have_coord && out->bbox_source > 0 &&
        (c.lon_min < bb[0] || c.lat_min < bb[1] || c.lon_max > bb[2] || c.lat_max > bb[3])) {
        out->bbox_grown = 1;
        if (c.lon_min < bb[0]) bb[0] = c.lon_min;
        if (c.lat_min < bb[1]) bb[1] = c.lat_min;
        if (c.lon_max > bb[2]) bb[2] = c.lon_max;
        if (c.lat_max > bb[3]) bb[3] = c.lat_max;
    }
    if (!(bb[0] < bb[2]) || !(bb[1] < bb[3]) || bb[0] < -180 || bb[2] > 180 || bb[1] < -90 || bb[3] > 90) {
        s = gj_fail(&c, 0, -1, "the bounding box is empty or outside [-180, 180] x [-90, 90]", NULL, 0);
        goto done;
    }
    /* origin */
    if (opt && opt->has_origin) {
        lat0 = opt->lat0_deg; lon0 = opt->lon0_deg; out->origin_source = 2;
    } else {
        const cJSON *o = meta ? cJSON_GetObjectItemCaseSensitive(meta, "origin") : NULL;
        const cJSON *olat = o ? cJSON_GetObjectItemCaseSensitive(o, "lat") : NULL;
        const cJSON *olon = o ? cJSON_GetObjectItemCaseSensitive(o, "lon") : NULL;
        if (cJSON_IsNumber(olat) && cJSON_IsNumber(olon)) {
            lat0 = olat->valuedouble; lon0 = olon->valuedouble; out->origin_source = 1;
        } else {
            lat0 = 0.5 * (bb[1] + bb[3]); lon0 = 0.5 * (bb[0] + bb[2]); out->origin_source = 0;
        }
    }
    if (!isfinite(lat0) || !isfinite(lon0) || lat0 <= -90.0 || lat0 >= 90.0 || lon0 < -180.0 || lon0 > 180.0) {
        s = gj_fail(&c, 0, -1, "the origin is not a finite lon/lat with |lat| < 90", NULL, 0);
        goto done;
    }
    if (meta) {
        char *mt = cJSON_PrintUnformatted(meta);
        if (mt) { out->osm_credit = strstr(mt, "OpenStreetMap") != NULL; free(mt); }
    }
    /* assemble: boundary ring 0, then the land rings, all projected */
    out->pts = malloc(sizeof(skerry_point) * (c.npts + 4));
    out->rings = malloc(sizeof(skerry_ring) * (c.nrings + 1));
    if (!out->pts || !out->rings) { free(out->pts); free(out->rings); out->pts = NULL; out->rings = NULL; s = gj_nomem(&c); goto done; }
    {
        double nmin, emin, nmax, emax;
        geojson_project(lat0, lon0, bb[1], bb[0], &nmin, &emin);
        geojson_project(lat0, lon0, bb[3], bb[2], &nmax, &emax);
        out->pts[0].north_m = nmin; out->pts[0].east_m = emin;
        out->pts[1].north_m = nmax; out->pts[1].east_m = emin;
        out->pts[2].north_m = nmax; out->pts[2].east_m = emax;
        out->pts[3].north_m = nmin; out->pts[3].east_m = emax;
    }
    out->rings[0].kind = SKERRY_RING_BOUNDARY;
    out->rings[0].first = 0;
    out->rings[0].count = 4;
    out->rings[0].source_line = 0;
    out->rings[0].source_feature = -1;
    for (i = 0; i < c.npts; i++)
        geojson_project(lat0, lon0, c.pts[i].lat, c.pts[i].lon, &out->pts[4 + i].north_m,
                        &out->pts[4 + i].east_m);
    for (i = 0; i < c.nrings; i++) {
        out->rings[1 + i] = c.rings[i];
        out->rings[1 + i].first += 4;
    }
    snprintf(out->source, sizeof out->source, "%s", c.source);
    out->desc.pts = out->pts;
    out->desc.npts = (int)c.npts + 4;
    out->desc.rings = out->rings;
    out->desc.nrings = (int)c.nrings + 1;
    out->desc.has_origin = 1;
    out->desc.lat0_deg = lat0;
    out->desc.lon0_deg = lon0;
    out->desc.source = out->source;
    out->npolygons = c.npolygons;
    out->nholes = c.nholes;
    out->nland_vertices = (int)c.npts;
    for (i = 0; i < 4; i++) out->bbox_lonlat[i] = bb[i];
done:
    cJSON_Delete(root);
    free(c.pts);
    free(c.rings);
    if (s != SKERRY_OK) {
        free(out->pts);
        free(out->rings);
        memset(out, 0, sizeof *out);
    }
    return s;
}

skerry_status geojson_load_file(const char *path, const geojson_options *opt,
                                geojson_map *out, skerry_error *err)
{
    FILE *f;
    char *buf = NULL;
    size_t len = 0, cap = 0, n;
    skerry_status s;
    gj_ctx c;
    memset(&c, 0, sizeof c);
    c.source = path ? path : "(null)";
    c.err = err;
    if (out) memset(out, 0, sizeof *out);
    if (!path || !out) return gj_fail(&c, 0, -1, "geojson_load_file: NULL path or output", NULL, 0), SKERRY_E_ARG;
    f = fopen(path, "rb");
    if (!f) {
        gj_fail(&c, 0, -1, "cannot open the file (%s)", strerror(errno), 0);
        if (err) err->status = SKERRY_E_ARG;
        return SKERRY_E_ARG;
    }
    for (;;) {
        if (len + 65536 > cap) {
            char *q;
            size_t nc = cap ? cap * 2 : (size_t)1 << 20;
            q = realloc(buf, nc);
            if (!q) { free(buf); fclose(f); return gj_nomem(&c); }
            buf = q;
            cap = nc;
        }
        n = fread(buf + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    if (ferror(f)) {
        int en = errno;
        free(buf);
        fclose(f);
        gj_fail(&c, 0, -1, "cannot read the file (%s)", strerror(en), 0);
        if (err) err->status = SKERRY_E_ARG;
        return SKERRY_E_ARG;
    }
    fclose(f);
    s = geojson_load(buf, len, path, opt, out, err);
    free(buf);
    return s;
}

void geojson_free(geojson_map *m)
{
    if (!m) return;
    free(m->pts);
    free(m->rings);
    memset(m, 0, sizeof *m);
}
