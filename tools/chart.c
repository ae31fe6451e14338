/* SPDX-License-Identifier: BSD-3-Clause */
/* Charts and other vector maps through GDAL/OGR: see chart.h for the rules. */
#define _POSIX_C_SOURCE 200809L
#include "chart.h"

#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>
#include <cpl_error.h>
#include <cpl_string.h>

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

void chart_options_default(chart_options *o)
{
    memset(o, 0, sizeof *o);
    o->draft_m = 0.0;
    o->under_keel_m = 0.5;
    o->point_radius_m = 10.0;
    o->margin_m = 0.0;
}

static double ch_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int ends_with(const char *s, const char *ext)
{
    size_t n = strlen(s), m = strlen(ext), i;
    if (n < m) return 0;
    for (i = 0; i < m; i++)
        if (tolower((unsigned char)s[n - m + i]) != tolower((unsigned char)ext[i])) return 0;
    return 1;
}

int chart_is_gdal_path(const char *path)
{
    struct stat sb;
    size_t n = strlen(path);
    static const char *const exts[] = { ".shp", ".gpkg", ".fgb", ".gml", ".kml", ".sqlite",
                                        ".zip", ".gdb" };
    size_t i;
    if (n > 4 && path[n - 4] == '.' && isdigit((unsigned char)path[n - 3]) &&
        isdigit((unsigned char)path[n - 2]) && isdigit((unsigned char)path[n - 1]))
        return 1;   /* an S-57 cell: .000 (base), .001 ... (updates; GDAL reads the base) */
    for (i = 0; i < sizeof exts / sizeof exts[0]; i++)
        if (ends_with(path, exts[i])) return 1;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* ---- errors ---------------------------------------------------------------------- */
static int ch_fail(char *err, size_t cap, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, cap, fmt, ap);
    va_end(ap);
    return -1;
}

/* ---- geometry walking: every vertex of a geometry, any nesting ---------------------- */
typedef int (*vertex_fn)(void *ctx, double *x, double *y);

static int geom_walk(OGRGeometryH g, vertex_fn fn, void *ctx)
{
    OGRGeometryH stack[256];
    int n = 0;
    stack[n++] = g;
    while (n > 0) {
        OGRGeometryH h = stack[--n];
        int k = OGR_G_GetGeometryCount(h), i;
        if (k > 0) {
            for (i = 0; i < k; i++) {
                if (n >= 256) return -2;
                stack[n++] = OGR_G_GetGeometryRef(h, i);
            }
            continue;
        }
        k = OGR_G_GetPointCount(h);
        for (i = 0; i < k; i++) {
            double x = OGR_G_GetX(h, i), y = OGR_G_GetY(h, i);
            int r = fn(ctx, &x, &y);
            if (r < 0) return r;
            if (r > 0) OGR_G_SetPoint_2D(h, i, x, y);
        }
    }
    return 0;
}

typedef struct lonlat_check { double x, y; int bad; } lonlat_check;

static int vx_check(void *ctx, double *x, double *y)
{
    lonlat_check *c = (lonlat_check *)ctx;
    if (!isfinite(*x) || !isfinite(*y) || fabs(*x) > 180.0 || fabs(*y) > 90.0) {
        c->x = *x;
        c->y = *y;
        c->bad = 1;
        return -1;
    }
    return 0;
}

typedef struct bbox_acc { double b[4]; } bbox_acc;   /* lon_min, lat_min, lon_max, lat_max */

static int vx_bbox(void *ctx, double *x, double *y)
{
    bbox_acc *a = (bbox_acc *)ctx;
    if (*x < a->b[0]) a->b[0] = *x;
    if (*y < a->b[1]) a->b[1] = *y;
    if (*x > a->b[2]) a->b[2] = *x;
    if (*y > a->b[3]) a->b[3] = *y;
    return 0;
}

typedef struct ned_ctx { double lat0, lon0; } ned_ctx;

static int vx_count(void *ctx, double *x, double *y)
{
    (void)x;
    (void)y;
    (*(long *)ctx)++;
    return 0;
}

/* lon/lat -> (x east, y north) metres through the library's projection */
static int vx_ned(void *ctx, double *x, double *y)
{
    const ned_ctx *c = (const ned_ctx *)ctx;
    skerry_point q;
    if (skerry_geo_to_ned(c->lat0, c->lon0, *y, *x, &q) != SKERRY_OK) return -1;
    *x = q.east_m;
    *y = q.north_m;
    return 1;
}

/* ---- collected geometries ----------------------------------------------------------- */
enum { IT_NOGO = 0, IT_COVER = 1, IT_LAND = 2, IT_AREA = 3 };

typedef struct item {
    OGRGeometryH g;
    int kind, layer;
    long feature;
    double depth;        /* DRVAL1 of IT_AREA */
    int dredged;
} item;

typedef struct collect {
    item *it;
    int n, cap;
} collect;

static int add_item(collect *c, OGRGeometryH g, int kind, int layer, long feature,
                    double depth, int dredged)
{
    if (c->n == c->cap) {
        int nc = c->cap ? 2 * c->cap : 1024;
        item *ni = realloc(c->it, sizeof *ni * (size_t)nc);
        if (!ni) return -1;
        c->it = ni;
        c->cap = nc;
    }
    c->it[c->n].g = g;
    c->it[c->n].kind = kind;
    c->it[c->n].layer = layer;
    c->it[c->n].feature = feature;
    c->it[c->n].depth = depth;
    c->it[c->n].dredged = dredged;
    c->n++;
    return 0;
}

static void free_items(collect *c)
{
    int i;
    for (i = 0; i < c->n; i++) OGR_G_DestroyGeometry(c->it[i].g);
    free(c->it);
    c->it = NULL;
    c->n = c->cap = 0;
}

/* ---- ring output -------------------------------------------------------------------- */
typedef struct ringbuf {
    skerry_point *pts; int npts, cap;
    skerry_ring *rings; int nrings, rcap;
} ringbuf;

static int rb_ring(ringbuf *b, OGRGeometryH ring, skerry_ring_kind kind, int feature)
{
    int n = OGR_G_GetPointCount(ring), i, first;
    if (n >= 2 && OGR_G_GetX(ring, 0) == OGR_G_GetX(ring, n - 1) &&
        OGR_G_GetY(ring, 0) == OGR_G_GetY(ring, n - 1))
        n--;   /* the closing vertex is not repeated in a skerry ring */
    if (b->npts + n > b->cap) {
        int nc = b->cap ? b->cap : 4096;
        skerry_point *np;
        while (nc < b->npts + n) nc *= 2;
        np = realloc(b->pts, sizeof *np * (size_t)nc);
        if (!np) return -1;
        b->pts = np;
        b->cap = nc;
    }
    if (b->nrings == b->rcap) {
        int nc = b->rcap ? 2 * b->rcap : 256;
        skerry_ring *nr = realloc(b->rings, sizeof *nr * (size_t)nc);
        if (!nr) return -1;
        b->rings = nr;
        b->rcap = nc;
    }
    first = b->npts;
    for (i = 0; i < n; i++) {
        b->pts[first + i].north_m = OGR_G_GetY(ring, i);
        b->pts[first + i].east_m = OGR_G_GetX(ring, i);
    }
    b->npts += n;
    b->rings[b->nrings].kind = kind;
    b->rings[b->nrings].first = first;
    b->rings[b->nrings].count = n;
    b->rings[b->nrings].source_line = 0;
    b->rings[b->nrings].source_feature = feature;
    b->nrings++;
    return 0;
}

/* a polygon: LAND outer ring, HOLE inner rings. With slivers set (merged chart
   polygons): holes under CHART_MIN_HOLE_M2 are filled (water slivers inside land that
   no vessel fits through; more land, never less) and counted in slivers[0]; shells under
   CHART_MIN_HOLE_M2 are counted in slivers[1] and kept unless below the core's 1e-6 m^2
   zero-area test, which a union leaves only for degenerate slivers. */
static int rb_polygon_x(ringbuf *b, OGRGeometryH poly, int feature, int *nholes,
                        int *slivers)
{
    int k = OGR_G_GetGeometryCount(poly), i;
    if (k < 1) return 0;
    if (slivers) {
        double a = fabs(OGR_G_Area(OGR_G_GetGeometryRef(poly, 0)));
        if (a < CHART_MIN_HOLE_M2) slivers[1]++;
        if (a < 1e-3) return 0;
    }
    if (rb_ring(b, OGR_G_GetGeometryRef(poly, 0), SKERRY_RING_LAND, feature)) return -1;
    for (i = 1; i < k; i++) {
        if (slivers && fabs(OGR_G_Area(OGR_G_GetGeometryRef(poly, i))) < CHART_MIN_HOLE_M2) {
            slivers[0]++;
            continue;
        }
        if (rb_ring(b, OGR_G_GetGeometryRef(poly, i), SKERRY_RING_HOLE, feature)) return -1;
        (*nholes)++;
    }
    return 0;
}

static int rb_polygon(ringbuf *b, OGRGeometryH poly, int feature, int *nholes)
{
    return rb_polygon_x(b, poly, feature, nholes, NULL);
}

/* Adds the polygons of g (Polygon, MultiPolygon or a collection holding them) to the
   multipolygon mp; returns how many. Parts of lower dimension are left out: they are
   what a repair of a degenerate polygon leaves (zero-area slivers). */
static int add_polygons(OGRGeometryH mp, OGRGeometryH g)
{
    OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    int n = 0, i, k;
    if (t == wkbPolygon) {
        if (OGR_G_Area(g) > 0.0 && OGR_G_AddGeometry(mp, g) == OGRERR_NONE) n = 1;
        return n;
    }
    if (t == wkbMultiPolygon || t == wkbGeometryCollection) {
        k = OGR_G_GetGeometryCount(g);
        for (i = 0; i < k; i++) {
            OGRGeometryH s = OGR_G_GetGeometryRef(g, i);
            if (wkbFlatten(OGR_G_GetGeometryType(s)) == wkbPolygon && OGR_G_Area(s) > 0.0 &&
                OGR_G_AddGeometry(mp, s) == OGRERR_NONE)
                n++;
        }
    }
    return n;
}

static int is_areal(OGRGeometryH g)
{
    OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    return t == wkbPolygon || t == wkbMultiPolygon;
}

/* ---- S-57 classes -------------------------------------------------------------------- */
enum { L_LNDARE, L_DEPARE, L_DRGARE, L_UNSARE, L_OBSTRN, L_WRECKS, L_UWTROC, L_SLCONS,
       L_M_COVR, L_COUNT };
static const char *const s57_names[L_COUNT] = { "LNDARE", "DEPARE", "DRGARE", "UNSARE",
    "OBSTRN", "WRECKS", "UWTROC", "SLCONS", "M_COVR" };

static int field_double(OGRFeatureH f, const char *name, double *v)
{
    int idx = OGR_F_GetFieldIndex(f, name);
    if (idx < 0 || !OGR_F_IsFieldSetAndNotNull(f, idx)) return 0;
    *v = OGR_F_GetFieldAsDouble(f, idx);
    return isfinite(*v);
}

static void stat_depth(chart_layer_stat *s, int known, double d)
{
    if (!known) {
        s->unknown_depth++;
        return;
    }
    if (isnan(s->min_depth_m) || d < s->min_depth_m) s->min_depth_m = d;
}

/* ---- the loader ----------------------------------------------------------------------- */
int chart_load(const char *path, const chart_options *opt, chart_map *out, char *err,
               size_t errcap)
{
    chart_options def;
    GDALDriverH drv;
    GDALDatasetH ds = NULL;
    OGRSpatialReferenceH wgs84 = NULL;
    collect col = { NULL, 0, 0 };
    ringbuf rb, sh;
    const char *dname;
    char *open_opts[3] = { NULL, NULL, NULL };
    double t0 = ch_now_s(), t1, safety;
    bbox_acc box = { { 1e300, 1e300, -1e300, -1e300 } };
    ned_ctx nc;
    int nl, li, i, rc = -1, have_box = 0;
    OGRGeometryH nogo = NULL, uni = NULL, cover = NULL, outer = NULL, inset = NULL,
                 land = NULL, holes = NULL;

    memset(out, 0, sizeof *out);
    memset(&rb, 0, sizeof rb);
    memset(&sh, 0, sizeof sh);
    if (!opt) {
        chart_options_default(&def);
        opt = &def;
    }
    snprintf(out->source, sizeof out->source, "%s", path);
    safety = opt->draft_m + opt->under_keel_m;
    out->safety_depth_m = safety;
    if (!(opt->point_radius_m > 0.0) || !(opt->margin_m >= 0.0) || !(opt->under_keel_m >= 0.0) ||
        !(opt->draft_m >= 0.0))
        return ch_fail(err, errcap, "%s: bad chart options (radius, margin, draft or "
                       "under-keel clearance negative or not a number)", path);

    GDALAllRegister();
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
    drv = GDALIdentifyDriverEx(path, GDAL_OF_VECTOR, NULL, NULL);
    if (!drv) {
        ch_fail(err, errcap, "%s: not a vector map GDAL can read (%s)", path,
                CPLGetLastErrorMsg()[0] ? CPLGetLastErrorMsg() : "no driver recognises it");
        goto done;
    }
    dname = GDALGetDriverShortName(drv);
    snprintf(out->driver, sizeof out->driver, "%s", dname);
    out->is_chart = strcmp(dname, "S57") == 0;
    if (out->is_chart) {
        /* apply the cell's update files .001, .002, ... in order (the driver's default,
           stated so a changed default cannot drop them) */
        open_opts[0] = (char *)"UPDATES=APPLY";
        if (!(opt->draft_m > 0.0)) {
            ch_fail(err, errcap, "%s: a nautical chart needs the vessel's draft: give "
                    "--draft METRES or draft_m in the vessel file", path);
            goto done;
        }
    }
    ds = GDALOpenEx(path, GDAL_OF_VECTOR | GDAL_OF_READONLY, NULL,
                    (const char *const *)open_opts, NULL);
    if (!ds) {
        ch_fail(err, errcap, "%s: GDAL cannot open it: %s", path, CPLGetLastErrorMsg());
        goto done;
    }
    wgs84 = OSRNewSpatialReference(NULL);
    OSRImportFromEPSG(wgs84, 4326);
    OSRSetAxisMappingStrategy(wgs84, OAMS_TRADITIONAL_GIS_ORDER);

    /* pass 1: read, reproject to WGS84 lon/lat, classify */
    nl = GDALDatasetGetLayerCount(ds);
    for (li = 0; li < nl; li++) {
        OGRLayerH lay = GDALDatasetGetLayer(ds, li);
        const char *lname = OGR_L_GetName(lay);
        OGRSpatialReferenceH srs = OGR_L_GetSpatialRef(lay);
        OGRCoordinateTransformationH ct = NULL;
        OGRFeatureH f;
        int cls = -1, si;
        long fi = -1;
        chart_layer_stat *st;
        if (out->is_chart) {
            for (i = 0; i < L_COUNT; i++)
                if (strcmp(lname, s57_names[i]) == 0) cls = i;
            if (cls < 0) continue;
            si = cls;
            if (out->nlayers < cls + 1) {
                int j;
                for (j = out->nlayers; j <= cls; j++) {
                    snprintf(out->layers[j].name, sizeof out->layers[j].name, "%s",
                             s57_names[j]);
                    out->layers[j].min_depth_m = NAN;
                }
                out->nlayers = cls + 1;
            }
        } else {
            si = out->nlayers < CHART_MAX_LAYERS ? out->nlayers++ : CHART_MAX_LAYERS - 1;
            if (si == out->nlayers - 1) {
                snprintf(out->layers[si].name, sizeof out->layers[si].name, "%s", lname);
                out->layers[si].min_depth_m = NAN;
            }
        }
        st = &out->layers[si];
        if (srs && !(OSRIsGeographic(srs) && OSRIsSameGeogCS(srs, wgs84))) {
            ct = OCTNewCoordinateTransformation(srs, wgs84);
            if (!ct) {
                ch_fail(err, errcap, "%s: layer %s: cannot reproject its CRS to WGS84: %s",
                        path, lname, CPLGetLastErrorMsg());
                goto done;
            }
        }
        OGR_L_ResetReading(lay);
        while ((f = OGR_L_GetNextFeature(lay)) != NULL) {
            OGRGeometryH g0 = OGR_F_GetGeometryRef(f), g;
            lonlat_check chk = { 0, 0, 0 };
            int kind = -1, dredged = 0, shade = 0, grown;
            double d = NAN;
            fi++;
            st->features++;
            if (!g0 || OGR_G_IsEmpty(g0)) {
                OGR_F_Destroy(f);
                if (out->is_chart) continue;   /* S-57 features may carry no geometry */
                ch_fail(err, errcap, "%s: layer %s, feature %ld: no geometry (every feature "
                        "of a map must be a land polygon)", path, lname, fi);
                goto done_ct;
            }
            grown = !is_areal(g0);
            if (out->is_chart) {
                int known = 0;
                switch (cls) {
                case L_LNDARE: case L_UNSARE: case L_SLCONS:
                    kind = IT_NOGO;
                    break;
                case L_DEPARE: case L_DRGARE:
                    known = field_double(f, "DRVAL1", &d);
                    dredged = cls == L_DRGARE;
                    shade = is_areal(g0);
                    if (!known || d < safety) {
                        kind = IT_NOGO;
                        stat_depth(st, known, d);
                    }
                    break;
                case L_OBSTRN: case L_WRECKS: case L_UWTROC:
                    known = field_double(f, "VALSOU", &d);
                    if (!known || d < safety) {
                        kind = IT_NOGO;
                        stat_depth(st, known, d);
                    }
                    break;
                default: {   /* M_COVR */
                    int idx = OGR_F_GetFieldIndex(f, "CATCOV");
                    if (idx >= 0 && OGR_F_GetFieldAsInteger(f, idx) == 1 && is_areal(g0))
                        kind = IT_COVER;
                    break;
                }
                }
            } else {
                OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g0));
                if (t == wkbLineString || t == wkbMultiLineString) {
                    ch_fail(err, errcap, "%s: layer %s, feature %ld is a %s: skerry needs "
                            "land as polygons, not a coastline line; close the coast into "
                            "land polygons (e.g. OSM land polygons, or ogr2ogr with "
                            "-nlt POLYGON on closed lines)", path, lname, fi,
                            OGRGeometryTypeToName(t));
                    OGR_F_Destroy(f);
                    goto done_ct;
                }
                if (!is_areal(g0)) {
                    ch_fail(err, errcap, "%s: layer %s, feature %ld is a %s, not a land "
                            "polygon", path, lname, fi, OGRGeometryTypeToName(t));
                    OGR_F_Destroy(f);
                    goto done_ct;
                }
                kind = IT_LAND;
            }
            if (kind < 0 && !shade) {
                OGR_F_Destroy(f);
                continue;
            }
            g = OGR_G_Clone(g0);
            OGR_F_Destroy(f);
            if (ct && OGR_G_Transform(g, ct) != OGRERR_NONE) {
                OGR_G_DestroyGeometry(g);
                ch_fail(err, errcap, "%s: layer %s, feature %ld: reprojection to WGS84 "
                        "failed: %s", path, lname, fi, CPLGetLastErrorMsg());
                goto done_ct;
            }
            if (geom_walk(g, vx_check, &chk) != 0) {
                OGR_G_DestroyGeometry(g);
                if (chk.bad && fabs(chk.x) <= 90.0 && fabs(chk.y) <= 180.0)
                    ch_fail(err, errcap, "%s: layer %s, feature %ld: position (%g, %g) has "
                            "a latitude beyond 90 degrees: latitude and longitude look "
                            "swapped (GeoJSON and OGR order is lon, lat)", path, lname, fi,
                            chk.x, chk.y);
                else if (chk.bad && (fabs(chk.x) > 1000.0 || fabs(chk.y) > 1000.0))
                    ch_fail(err, errcap, "%s: layer %s, feature %ld: position (%.10g, %.10g) "
                            "is not a longitude/latitude: the coordinates look projected "
                            "(metres) while the file %s; reproject it to WGS84 (ogr2ogr "
                            "-s_srs EPSG:<its code> -t_srs EPSG:4326)", path, lname, fi,
                            chk.x, chk.y, srs ? "declares a geographic CRS"
                                              : "states no CRS");
                else
                    ch_fail(err, errcap, "%s: layer %s, feature %ld: position (%g, %g) is "
                            "outside [-180, 180] x [-90, 90] or not finite", path, lname,
                            fi, chk.x, chk.y);
                goto done_ct;
            }
            if (shade) {
                OGRGeometryH gs = kind >= 0 ? OGR_G_Clone(g) : g;
                if (add_item(&col, gs, IT_AREA, si, fi, d, dredged)) {
                    OGR_G_DestroyGeometry(gs);
                    if (kind >= 0) OGR_G_DestroyGeometry(g);
                    ch_fail(err, errcap, "%s: out of memory", path);
                    goto done_ct;
                }
                if (kind < 0) continue;
            }
            if (add_item(&col, g, kind, si, fi, d, dredged)) {
                OGR_G_DestroyGeometry(g);
                ch_fail(err, errcap, "%s: out of memory", path);
                goto done_ct;
            }
            if (kind == IT_NOGO || kind == IT_LAND) {
                st->nogo++;
                st->grown += grown;
            }
            if (kind == IT_COVER) st->nogo++;
            continue;
        done_ct:
            if (ct) OCTDestroyCoordinateTransformation(ct);
            goto done;
        }
        if (ct) OCTDestroyCoordinateTransformation(ct);
    }

    /* the box: the coverage (charts) or all land (other formats) */
    for (i = 0; i < col.n; i++)
        if (col.it[i].kind == (out->is_chart ? IT_COVER : IT_LAND)) {
            geom_walk(col.it[i].g, vx_bbox, &box);
            have_box = 1;
        }
    if (!have_box) {
        if (out->is_chart)
            ch_fail(err, errcap, "%s: an S-57 cell without coverage (no M_COVR area with "
                    "CATCOV = 1): skerry cannot tell charted water from unknown water; use "
                    "the complete cell (with its M_COVR), or export its no-go areas to a "
                    "GeoPackage and plan on that with --margin", path);
        else
            ch_fail(err, errcap, "%s: no land polygons in any layer (a map needs at least "
                    "one, and its box is the boundary)", path);
        goto done;
    }
    if (opt->has_origin) {
        nc.lat0 = opt->lat0_deg;
        nc.lon0 = opt->lon0_deg;
        out->origin_source = 2;
    } else {
        nc.lat0 = 0.5 * (box.b[1] + box.b[3]);
        nc.lon0 = 0.5 * (box.b[0] + box.b[2]);
        out->origin_source = 0;
    }
    {
        skerry_point q;
        if (skerry_geo_to_ned(nc.lat0, nc.lon0, nc.lat0, nc.lon0, &q) != SKERRY_OK) {
            ch_fail(err, errcap, "%s: origin %g, %g is not usable (latitude within 0.1 "
                    "degree of a pole, or out of range)", path, nc.lat0, nc.lon0);
            goto done;
        }
    }
    memcpy(out->bbox_lonlat, box.b, sizeof box.b);
    for (i = 0; i < col.n; i++)
        if (geom_walk(col.it[i].g, vx_ned, &nc) < 0) {
            ch_fail(err, errcap, "%s: feature %ld: cannot project to the local frame about "
                    "%g, %g", path, col.it[i].feature, nc.lat0, nc.lon0);
            goto done;
        }
    t1 = ch_now_s();
    out->read_ms = 1e3 * (t1 - t0);

    if (out->is_chart) {
        double best = -1.0;
        int k;
        /* coverage: the largest part's outer ring is the boundary */
        cover = OGR_G_CreateGeometry(wkbMultiPolygon);
        for (i = 0; i < col.n; i++)
            if (col.it[i].kind == IT_COVER) add_polygons(cover, col.it[i].g);
        uni = OGR_G_UnionCascaded(cover);
        if (!uni) {
            ch_fail(err, errcap, "%s: the union of the M_COVR areas failed: %s", path,
                    CPLGetLastErrorMsg());
            goto done;
        }
        OGR_G_DestroyGeometry(cover);
        cover = OGR_G_CreateGeometry(wkbMultiPolygon);
        add_polygons(cover, uni);
        OGR_G_DestroyGeometry(uni);
        uni = NULL;
        k = OGR_G_GetGeometryCount(cover);
        for (i = 0; i < k; i++) {
            double a = OGR_G_Area(OGR_G_GetGeometryRef(cover, i));
            if (a > best) {
                best = a;
                outer = OGR_G_GetGeometryRef(cover, i);
            }
        }
        out->coverage_parts_ignored = k - 1;
        if (!outer) {
            ch_fail(err, errcap, "%s: the M_COVR coverage has no area", path);
            goto done;
        }
        holes = OGR_G_CreateGeometry(wkbMultiPolygon);
        for (i = 1; i < OGR_G_GetGeometryCount(outer); i++) {
            OGRGeometryH hp = OGR_G_CreateGeometry(wkbPolygon);
            OGR_G_AddGeometry(hp, OGR_G_GetGeometryRef(outer, i));
            OGR_G_AddGeometryDirectly(holes, hp);
        }
        {
            OGRGeometryH shell = OGR_G_CreateGeometry(wkbPolygon);
            OGR_G_AddGeometry(shell, OGR_G_GetGeometryRef(outer, 0));
            inset = OGR_G_Buffer(shell, -CHART_EDGE_INSET_M, 8);
            if (rb_ring(&rb, OGR_G_GetGeometryRef(shell, 0), SKERRY_RING_BOUNDARY, -1)) {
                OGR_G_DestroyGeometry(shell);
                ch_fail(err, errcap, "%s: out of memory", path);
                goto done;
            }
            out->boundary_vertices = rb.rings[0].count;
            OGR_G_DestroyGeometry(shell);
        }
        /* the no-go set: areas as they are (repaired if invalid), points and lines grown */
        nogo = OGR_G_CreateGeometry(wkbMultiPolygon);
        for (i = 0; i < col.n; i++) {
            OGRGeometryH g = col.it[i].g, v = NULL;
            if (col.it[i].kind != IT_NOGO) continue;
            if (!is_areal(g)) {
                v = OGR_G_Buffer(g, opt->point_radius_m, 2);
            } else if (!OGR_G_IsValid(g)) {
                v = OGR_G_MakeValid(g);
            }
            geom_walk(g, vx_count, &out->raw_nogo_vertices);
            if (v) {
                add_polygons(nogo, v);
                OGR_G_DestroyGeometry(v);
            } else {
                add_polygons(nogo, g);
            }
        }
        uni = OGR_G_UnionCascaded(nogo);
        if (!uni || !inset) {
            ch_fail(err, errcap, "%s: merging the no-go areas failed: %s", path,
                    CPLGetLastErrorMsg());
            goto done;
        }
        land = OGR_G_Intersection(uni, inset);
        if (!land) {
            ch_fail(err, errcap, "%s: clipping the no-go areas to the coverage failed: %s",
                    path, CPLGetLastErrorMsg());
            goto done;
        }
        if (OGR_G_GetGeometryCount(holes) > 0) {
            OGRGeometryH both = OGR_G_CreateGeometry(wkbMultiPolygon), u2;
            add_polygons(both, land);
            add_polygons(both, holes);
            u2 = OGR_G_UnionCascaded(both);
            OGR_G_DestroyGeometry(both);
            if (!u2) {
                ch_fail(err, errcap, "%s: merging the coverage holes failed", path);
                goto done;
            }
            OGR_G_DestroyGeometry(land);
            land = u2;
        }
        {
            OGRGeometryH mp = OGR_G_CreateGeometry(wkbMultiPolygon);
            add_polygons(mp, land);
            k = OGR_G_GetGeometryCount(mp);
            for (i = 0; i < k; i++)
                if (rb_polygon_x(&rb, OGR_G_GetGeometryRef(mp, i), i, &out->nholes,
                                 out->slivers)) {
                    OGR_G_DestroyGeometry(mp);
                    ch_fail(err, errcap, "%s: out of memory", path);
                    goto done;
                }
            out->npolygons = k;
            OGR_G_DestroyGeometry(mp);
        }
        /* depth areas for pictures */
        for (i = 0; i < col.n; i++) {
            OGRGeometryH mp;
            int j, kk;
            if (col.it[i].kind != IT_AREA) continue;
            mp = OGR_G_CreateGeometry(wkbMultiPolygon);
            add_polygons(mp, col.it[i].g);
            kk = OGR_G_GetGeometryCount(mp);
            for (j = 0; j < kk; j++) {
                chart_area *na;
                int h = 0, r0 = sh.nrings;
                if (rb_polygon(&sh, OGR_G_GetGeometryRef(mp, j), (int)col.it[i].feature, &h))
                    break;
                na = realloc(out->areas, sizeof *na * (size_t)(out->nareas + 1));
                if (!na) break;
                out->areas = na;
                na[out->nareas].first_ring = r0;
                na[out->nareas].nrings = sh.nrings - r0;
                na[out->nareas].drval1_m = col.it[i].depth;
                na[out->nareas].dredged = col.it[i].dredged;
                out->nareas++;
            }
            OGR_G_DestroyGeometry(mp);
        }
    } else {
        /* other formats: the land polygons as given, the box grown by the margin */
        skerry_point a, b;
        skerry_ring r;
        skerry_geo_to_ned(nc.lat0, nc.lon0, box.b[1], box.b[0], &a);
        skerry_geo_to_ned(nc.lat0, nc.lon0, box.b[3], box.b[2], &b);
        a.north_m -= opt->margin_m; a.east_m -= opt->margin_m;
        b.north_m += opt->margin_m; b.east_m += opt->margin_m;
        rb.pts = malloc(sizeof *rb.pts * 4096);
        rb.rings = malloc(sizeof *rb.rings * 256);
        if (!rb.pts || !rb.rings) {
            ch_fail(err, errcap, "%s: out of memory", path);
            goto done;
        }
        rb.cap = 4096;
        rb.rcap = 256;
        rb.pts[0].north_m = a.north_m; rb.pts[0].east_m = a.east_m;
        rb.pts[1].north_m = b.north_m; rb.pts[1].east_m = a.east_m;
        rb.pts[2].north_m = b.north_m; rb.pts[2].east_m = b.east_m;
        rb.pts[3].north_m = a.north_m; rb.pts[3].east_m = b.east_m;
        rb.npts = 4;
        r.kind = SKERRY_RING_BOUNDARY; r.first = 0; r.count = 4;
        r.source_line = 0; r.source_feature = -1;
        rb.rings[0] = r;
        rb.nrings = 1;
        out->boundary_vertices = 4;
        /* the box in lon/lat, margin included */
        skerry_geo_from_ned(nc.lat0, nc.lon0, a, &out->bbox_lonlat[1], &out->bbox_lonlat[0]);
        skerry_geo_from_ned(nc.lat0, nc.lon0, b, &out->bbox_lonlat[3], &out->bbox_lonlat[2]);
        for (i = 0; i < col.n; i++) {
            OGRGeometryH g = col.it[i].g;
            int j, k;
            if (col.it[i].kind != IT_LAND) continue;
            if (wkbFlatten(OGR_G_GetGeometryType(g)) == wkbPolygon) {
                if (rb_polygon(&rb, g, (int)col.it[i].feature, &out->nholes)) goto oom;
                out->npolygons++;
                continue;
            }
            k = OGR_G_GetGeometryCount(g);
            for (j = 0; j < k; j++) {
                if (rb_polygon(&rb, OGR_G_GetGeometryRef(g, j), (int)col.it[i].feature,
                               &out->nholes)) goto oom;
                out->npolygons++;
            }
        }
    }
    out->pts = rb.pts;
    out->rings = rb.rings;
    rb.pts = NULL;
    rb.rings = NULL;
    out->desc.pts = out->pts;
    out->desc.npts = rb.npts;
    out->desc.rings = out->rings;
    out->desc.nrings = rb.nrings;
    out->desc.has_origin = 1;
    out->desc.lat0_deg = nc.lat0;
    out->desc.lon0_deg = nc.lon0;
    out->desc.source = out->source;
    out->nland_vertices = rb.npts - out->boundary_vertices;
    out->shade_pts = sh.pts;
    out->nshade_pts = sh.npts;
    out->shade_rings = sh.rings;
    out->nshade_rings = sh.nrings;
    sh.pts = NULL;
    sh.rings = NULL;
    out->build_ms = 1e3 * (ch_now_s() - t1);
    rc = 0;
    goto done;
oom:
    ch_fail(err, errcap, "%s: out of memory", path);
done:
    if (nogo) OGR_G_DestroyGeometry(nogo);
    if (uni) OGR_G_DestroyGeometry(uni);
    if (cover) OGR_G_DestroyGeometry(cover);
    if (inset) OGR_G_DestroyGeometry(inset);
    if (land) OGR_G_DestroyGeometry(land);
    if (holes) OGR_G_DestroyGeometry(holes);
    free_items(&col);
    free(rb.pts);
    free(rb.rings);
    free(sh.pts);
    free(sh.rings);
    if (rc != 0) {
        free(out->areas);
        out->areas = NULL;
        out->nareas = 0;
    }
    if (wgs84) OSRDestroySpatialReference(wgs84);
    if (ds) GDALClose(ds);
    CPLPopErrorHandler();
    return rc;
}

void chart_free(chart_map *m)
{
    free(m->pts);
    free(m->rings);
    free(m->areas);
    free(m->shade_pts);
    free(m->shade_rings);
    m->pts = NULL;
    m->rings = NULL;
    m->areas = NULL;
    m->shade_pts = NULL;
    m->shade_rings = NULL;
}

int chart_write_map_text(FILE *f, const skerry_map_desc *d, const char *comment)
{
    int i, j;
    if (comment) {
        const char *p = comment;
        while (*p) {
            const char *e = strchr(p, '\n');
            size_t n = e ? (size_t)(e - p) : strlen(p);
            fprintf(f, "# %.*s\n", (int)n, p);
            p += n + (e ? 1 : 0);
        }
    }
    fprintf(f, "skerry-map 1\n");
    if (d->has_origin) fprintf(f, "origin %.17g %.17g\n", d->lat0_deg, d->lon0_deg);
    for (i = 0; i < d->nrings; i++) {
        const skerry_ring *r = &d->rings[i];
        fprintf(f, "%s %d\n", r->kind == SKERRY_RING_BOUNDARY ? "boundary"
                              : r->kind == SKERRY_RING_LAND ? "land" : "hole", r->count);
        for (j = 0; j < r->count; j++)
            fprintf(f, "%.17g %.17g\n", d->pts[r->first + j].north_m,
                    d->pts[r->first + j].east_m);
    }
    return ferror(f) ? -1 : 0;
}
