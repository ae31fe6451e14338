/* SPDX-License-Identifier: BSD-3-Clause */
/* Charts through GDAL (tools/chart.c) on the NOAA cell US4MD81M of ../shared/charts,
 * checked against an independent oracle built here from the raw GDAL layers:
 *
 * - the layer rules: features counted straight from OGR (DRVAL1 / VALSOU against
 *   draft + under-keel) equal what the reader took into the no-go set;
 * - the updates are applied: the cell read with UPDATES=IGNORE has one wreck less,
 *   and the wreck the update adds is no-go in the planner's map;
 * - every scenario of scenarios.json (draft 2.0 m, under-keel 0.5 m) plans (steps
 *   1-2) and its warm start keeps the clearance from the raw no-go features, measured
 *   in UTM zone 18N through PROJ (not our projection): no sample within the clearance
 *   of LNDARE, of DEPARE/DRGARE shallower than 2.5 m, or of an obstruction, wreck or
 *   rock whose sounding is unknown or under 2.5 m; the headline scenario also through
 *   step 3, whose trajectory must verify and pass the same check;
 * - the mission file and the GPX of that trajectory parse back to within the stated
 *   tolerance;
 * - a bundled map converted with ogr2ogr to GeoJSON, Shapefile and GeoPackage gives
 *   the same map and the same plan, bit for bit;
 * - errors that help: a chart needs a draft.
 *
 * The chart is looked for in $SKERRY_CHARTS_DIR, ../../shared/charts (CI: shared/ beside
 * the clone) and ../../../shared/charts (a worktree one level deeper); without it the
 * chart tests are skipped with a message. Run from tests/. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include <cjson/cJSON.h>

#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>
#include <cpl_error.h>

#include "skerry.h"
#include "skerry_stage.h"
#include "chart.h"
#include "mission.h"
#include "trajcheck.h"

#define T_DRAFT 2.0
#define T_UKC 0.5
#define T_CLEAR 20.0

static char g_dir[1024];
static chart_map g_chart;
static int g_have;
typedef struct oracle oracle;
static oracle *g_oracle;   /* built once, by the first test that needs it */
static void oracle_free(oracle *o);

static int find_dir(void)
{
    const char *cands[3];
    char path[1200];
    int i;
    cands[0] = getenv("SKERRY_CHARTS_DIR");
    cands[1] = "../../shared/charts";
    cands[2] = "../../../shared/charts";
    for (i = 0; i < 3; i++) {
        if (!cands[i]) continue;
        snprintf(path, sizeof path, "%s/US4MD81M/US4MD81M.000", cands[i]);
        if (access(path, R_OK) == 0) {
            snprintf(g_dir, sizeof g_dir, "%s", cands[i]);
            return 1;
        }
    }
    return 0;
}

static int setup(void **state)
{
    char path[1200], err[512];
    chart_options o;
    (void)state;
    if (!find_dir()) {
        fprintf(stderr, "test_chart: SKIP chart tests: US4MD81M not found in "
                "$SKERRY_CHARTS_DIR, ../../shared/charts or ../../../shared/charts\n");
        return 0;
    }
    chart_options_default(&o);
    o.draft_m = T_DRAFT;
    o.under_keel_m = T_UKC;
    snprintf(path, sizeof path, "%s/US4MD81M/US4MD81M.000", g_dir);
    if (chart_load(path, &o, &g_chart, err, sizeof err) != 0) {
        fprintf(stderr, "test_chart: %s\n", err);
        return -1;
    }
    g_have = 1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (g_have) chart_free(&g_chart);
    if (g_oracle) {
        oracle_free(g_oracle);
        free(g_oracle);
    }
    return 0;
}

#define NEED_CHART() do { if (!g_have) { skip(); return; } } while (0)

/* ---- the oracle: raw layers in UTM 18N -------------------------------------------- */
struct oracle {
    OGRGeometryH *buf;            /* each no-go feature grown by the clearance (UTM) */
    OGRPreparedGeometryH *prep;   /* the same, prepared for fast point tests */
    double (*env)[4];             /* their envelopes */
    int n;
    OGRCoordinateTransformationH to_utm;
};

static GDALDatasetH open_cell(const char *updates)
{
    char path[1200];
    char opt[32];
    char *oo[2];
    snprintf(path, sizeof path, "%s/US4MD81M/US4MD81M.000", g_dir);
    snprintf(opt, sizeof opt, "UPDATES=%s", updates);
    oo[0] = opt;
    oo[1] = NULL;
    return GDALOpenEx(path, GDAL_OF_VECTOR | GDAL_OF_READONLY, NULL,
                      (const char *const *)oo, NULL);
}

static int raw_nogo(const char *layer, OGRFeatureH f, double safety)
{
    const char *fld = NULL;
    int idx;
    if (!strcmp(layer, "LNDARE")) return 1;
    if (!strcmp(layer, "DEPARE") || !strcmp(layer, "DRGARE")) fld = "DRVAL1";
    if (!strcmp(layer, "OBSTRN") || !strcmp(layer, "WRECKS") || !strcmp(layer, "UWTROC"))
        fld = "VALSOU";
    if (!fld) return 0;
    idx = OGR_F_GetFieldIndex(f, fld);
    if (idx < 0 || !OGR_F_IsFieldSetAndNotNull(f, idx)) return 1;
    return OGR_F_GetFieldAsDouble(f, idx) < safety;
}

static void oracle_build(oracle *o, double clearance)
{
    static const char *const layers[] = { "LNDARE", "DEPARE", "DRGARE", "OBSTRN", "WRECKS",
                                          "UWTROC" };
    GDALDatasetH ds = open_cell("APPLY");
    OGRSpatialReferenceH wgs = OSRNewSpatialReference(NULL), utm = OSRNewSpatialReference(NULL);
    OGRCoordinateTransformationH ct;
    size_t li;
    int cap = 2048;
    assert_non_null(ds);
    OSRImportFromEPSG(wgs, 4326);
    OSRImportFromEPSG(utm, 32618);
    OSRSetAxisMappingStrategy(wgs, OAMS_TRADITIONAL_GIS_ORDER);
    OSRSetAxisMappingStrategy(utm, OAMS_TRADITIONAL_GIS_ORDER);
    ct = OCTNewCoordinateTransformation(wgs, utm);
    assert_non_null(ct);
    o->to_utm = ct;
    o->n = 0;
    o->buf = malloc(sizeof *o->buf * (size_t)cap);
    o->prep = NULL;
    o->env = malloc(sizeof *o->env * (size_t)cap);
    assert_non_null(o->buf);
    assert_non_null(o->env);
    for (li = 0; li < sizeof layers / sizeof layers[0]; li++) {
        OGRLayerH L = GDALDatasetGetLayerByName(ds, layers[li]);
        OGRFeatureH f;
        assert_non_null(L);
        while ((f = OGR_L_GetNextFeature(L)) != NULL) {
            OGRGeometryH g = OGR_F_GetGeometryRef(f);
            if (g && raw_nogo(layers[li], f, T_DRAFT + T_UKC)) {
                OGRGeometryH u = OGR_G_Clone(g), b;
                OGREnvelope e;
                assert_int_equal(OGR_G_Transform(u, ct), OGRERR_NONE);
                b = OGR_G_Buffer(u, clearance, 8);
                OGR_G_DestroyGeometry(u);
                assert_non_null(b);
                OGR_G_GetEnvelope(b, &e);
                if (o->n == cap) {
                    cap *= 2;
                    o->buf = realloc(o->buf, sizeof *o->buf * (size_t)cap);
                    o->env = realloc(o->env, sizeof *o->env * (size_t)cap);
                    assert_non_null(o->buf);
                    assert_non_null(o->env);
                }
                o->buf[o->n] = b;
                o->env[o->n][0] = e.MinX; o->env[o->n][1] = e.MaxX;
                o->env[o->n][2] = e.MinY; o->env[o->n][3] = e.MaxY;
                o->n++;
            }
            OGR_F_Destroy(f);
        }
    }
    GDALClose(ds);
    OSRDestroySpatialReference(wgs);
    OSRDestroySpatialReference(utm);
    o->prep = malloc(sizeof *o->prep * (size_t)(o->n > 0 ? o->n : 1));
    assert_non_null(o->prep);
    {
        int i;
        for (i = 0; i < o->n; i++) o->prep[i] = OGRCreatePreparedGeometry(o->buf[i]);
    }
}

static const oracle *the_oracle(void)
{
    if (!g_oracle) {
        g_oracle = calloc(1, sizeof *g_oracle);
        assert_non_null(g_oracle);
        oracle_build(g_oracle, T_CLEAR);
    }
    return g_oracle;
}

static void oracle_free(oracle *o)
{
    int i;
    for (i = 0; i < o->n; i++) {
        OGRDestroyPreparedGeometry(o->prep[i]);
        OGR_G_DestroyGeometry(o->buf[i]);
    }
    free(o->prep);
    free(o->buf);
    free(o->env);
    OCTDestroyCoordinateTransformation(o->to_utm);
}

/* Index of a sample within the clearance of a raw no-go feature, or -1. */
static int oracle_first_violation(const oracle *o, const skerry_sample *s, int n,
                                  double lat0, double lon0, int *feature)
{
    int i, k;
    for (i = 0; i < n; i++) {
        skerry_point q = { s[i].north_m, s[i].east_m };
        double lat, lon, x, y, z = 0.0;
        assert_int_equal(skerry_geo_from_ned(lat0, lon0, q, &lat, &lon), SKERRY_OK);
        x = lon;
        y = lat;
        assert_true(OCTTransform(o->to_utm, 1, &x, &y, &z));
        for (k = 0; k < o->n; k++) {
            OGRGeometryH pt;
            int hit;
            if (x < o->env[k][0] || x > o->env[k][1] || y < o->env[k][2] || y > o->env[k][3])
                continue;
            pt = OGR_G_CreateGeometry(wkbPoint);
            OGR_G_SetPoint_2D(pt, 0, x, y);
            hit = o->prep[k] ? OGRPreparedGeometryIntersects(o->prep[k], pt)
                             : OGR_G_Intersects(o->buf[k], pt);
            OGR_G_DestroyGeometry(pt);
            if (hit) {
                *feature = k;
                return i;
            }
        }
    }
    return -1;
}

/* ---- a planner on the chart map --------------------------------------------------- */
typedef struct tplan {
    void *buf;
    skerry_planner *p;
} tplan;

static void tplan_make(tplan *t, const skerry_map_desc *d)
{
    skerry_limits lim;
    skerry_error e;
    size_t sz;
    skerry_limits_default(&lim);
    if (lim.max_map_vertices < d->npts + 16) lim.max_map_vertices = d->npts + 16;
    if (lim.max_map_rings < d->nrings + 4) lim.max_map_rings = d->nrings + 4;
    sz = skerry_memsize(&lim);
    t->buf = malloc(sz);
    assert_non_null(t->buf);
    assert_int_equal(skerry_create(&lim, t->buf, sz, NULL, &t->p), SKERRY_OK);
    skerry_error_clear(&e);
    if (skerry_set_map(t->p, d, &e) != SKERRY_OK) fprintf(stderr, "%s\n", e.msg);
    assert_int_equal(skerry_set_map(t->p, d, &e), SKERRY_OK);
}

typedef struct scen { char name[16]; double s[3], g[2]; } scen;

static int load_scenarios(scen *out, int cap)
{
    char path[1200];
    FILE *f;
    long len;
    char *txt;
    cJSON *root, *arr, *it;
    int n = 0;
    snprintf(path, sizeof path, "%s/scenarios.json", g_dir);
    f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    txt = malloc((size_t)len + 1);
    assert_non_null(txt);
    assert_int_equal(fread(txt, 1, (size_t)len, f), (size_t)len);
    txt[len] = '\0';
    fclose(f);
    root = cJSON_Parse(txt);
    free(txt);
    assert_non_null(root);
    assert_true(fabs(cJSON_GetObjectItem(root, "draft_m")->valuedouble - T_DRAFT) < 1e-9);
    assert_true(fabs(cJSON_GetObjectItem(root, "under_keel_m")->valuedouble - T_UKC) < 1e-9);
    arr = cJSON_GetObjectItem(root, "scenarios");
    cJSON_ArrayForEach(it, arr) {
        cJSON *s = cJSON_GetObjectItem(it, "start_ll"), *g = cJSON_GetObjectItem(it, "goal_ll");
        if (n >= cap) break;
        snprintf(out[n].name, sizeof out[n].name, "%s",
                 cJSON_GetObjectItem(it, "name")->valuestring);
        out[n].s[0] = cJSON_GetArrayItem(s, 0)->valuedouble;
        out[n].s[1] = cJSON_GetArrayItem(s, 1)->valuedouble;
        out[n].s[2] = cJSON_GetArrayItem(s, 2)->valuedouble;
        out[n].g[0] = cJSON_GetArrayItem(g, 0)->valuedouble;
        out[n].g[1] = cJSON_GetArrayItem(g, 1)->valuedouble;
        n++;
    }
    cJSON_Delete(root);
    return n;
}

static void ends_of(const scen *sc, const skerry_map_desc *d, skerry_pose *st, skerry_pose *gl)
{
    skerry_point q;
    memset(st, 0, sizeof *st);
    memset(gl, 0, sizeof *gl);
    assert_int_equal(skerry_geo_to_ned(d->lat0_deg, d->lon0_deg, sc->s[0], sc->s[1], &q),
                     SKERRY_OK);
    st->north_m = q.north_m;
    st->east_m = q.east_m;
    st->psi_rad = sc->s[2] * 3.14159265358979323846 / 180.0;
    assert_int_equal(skerry_geo_to_ned(d->lat0_deg, d->lon0_deg, sc->g[0], sc->g[1], &q),
                     SKERRY_OK);
    gl->north_m = q.north_m;
    gl->east_m = q.east_m;
}

/* ---- tests -------------------------------------------------------------------------- */
static void layer_rules_match_raw_counts(void **state)
{
    static const char *const layers[] = { "LNDARE", "DEPARE", "DRGARE", "OBSTRN", "WRECKS",
                                          "UWTROC" };
    GDALDatasetH ds;
    size_t li;
    int i;
    (void)state;
    NEED_CHART();
    assert_true(g_chart.is_chart);
    assert_true(fabs(g_chart.safety_depth_m - 2.5) < 1e-12);
    ds = open_cell("APPLY");
    assert_non_null(ds);
    for (li = 0; li < sizeof layers / sizeof layers[0]; li++) {
        OGRLayerH L = GDALDatasetGetLayerByName(ds, layers[li]);
        OGRFeatureH f;
        int all = 0, nogo = 0, found = 0;
        while ((f = OGR_L_GetNextFeature(L)) != NULL) {
            all++;
            if (OGR_F_GetGeometryRef(f) && raw_nogo(layers[li], f, 2.5)) nogo++;
            OGR_F_Destroy(f);
        }
        for (i = 0; i < g_chart.nlayers; i++)
            if (!strcmp(g_chart.layers[i].name, layers[li])) {
                assert_int_equal(g_chart.layers[i].features, all);
                assert_int_equal(g_chart.layers[i].nogo, nogo);
                found = 1;
            }
        assert_true(found);
        assert_true(nogo > 0);
    }
    GDALClose(ds);
    /* the boundary is the coverage; the no-go set is merged into few rings */
    assert_true(g_chart.boundary_vertices >= 4);
    assert_true(g_chart.npolygons > 0 && g_chart.npolygons < 1000);
}

static void updates_are_applied(void **state)
{
    GDALDatasetH a, b;
    OGRLayerH La, Lb;
    OGRFeatureH f;
    int na, nb, i, checked = 0;
    tplan t;
    (void)state;
    NEED_CHART();
    a = open_cell("APPLY");
    b = open_cell("IGNORE");
    assert_non_null(a);
    assert_non_null(b);
    La = GDALDatasetGetLayerByName(a, "WRECKS");
    Lb = GDALDatasetGetLayerByName(b, "WRECKS");
    na = (int)OGR_L_GetFeatureCount(La, 1);
    nb = (int)OGR_L_GetFeatureCount(Lb, 1);
    assert_true(na > nb);
    for (i = 0; i < g_chart.nlayers; i++)
        if (!strcmp(g_chart.layers[i].name, "WRECKS"))
            assert_int_equal(g_chart.layers[i].features, na);
    /* the wrecks only the updated cell has (by their LNAM) are no-go in our map */
    tplan_make(&t, &g_chart.desc);
    while ((f = OGR_L_GetNextFeature(La)) != NULL) {
        const char *lnam = OGR_F_GetFieldAsString(f, OGR_F_GetFieldIndex(f, "LNAM"));
        OGRFeatureH h;
        int in_base = 0;
        OGR_L_ResetReading(Lb);
        while ((h = OGR_L_GetNextFeature(Lb)) != NULL) {
            if (!strcmp(lnam, OGR_F_GetFieldAsString(h, OGR_F_GetFieldIndex(h, "LNAM"))))
                in_base = 1;
            OGR_F_Destroy(h);
        }
        if (!in_base) {
            OGRGeometryH g = OGR_F_GetGeometryRef(f);
            OGREnvelope e;
            skerry_point q;
            OGR_G_GetEnvelope(g, &e);
            assert_int_equal(skerry_geo_to_ned(g_chart.desc.lat0_deg, g_chart.desc.lon0_deg,
                                               0.5 * (e.MinY + e.MaxY), 0.5 * (e.MinX + e.MaxX),
                                               &q), SKERRY_OK);
            if (raw_nogo("WRECKS", f, 2.5)) assert_false(skerry_point_is_free(t.p, q, 0.0));
            checked++;
        }
        OGR_F_Destroy(f);
    }
    assert_true(checked >= 1);
    free(t.buf);
    GDALClose(a);
    GDALClose(b);
}

/* SKERRY_CHART_FULL=1: every scenario through step 3 (minutes; the default make test
   runs steps 1-2 and the headline through step 3 below). */
static void scenarios_keep_clear_of_raw_nogo(void **state)
{
    scen sc[32];
    int ns, i, full = getenv("SKERRY_CHART_FULL") != NULL || getenv("SKERRY_CHARTS_FULL") != NULL;
    const oracle *o;
    tplan t;
    (void)state;
    NEED_CHART();
    ns = load_scenarios(sc, 32);
    assert_int_equal(ns, 20);
    o = the_oracle();
    tplan_make(&t, &g_chart.desc);
    for (i = 0; i < ns; i++) {
        skerry_pose st, gl;
        skerry_settings set;
        skerry_result res;
        skerry_info info;
        skerry_status s;
        char why[200];
        int feat = -1, bad;
        ends_of(&sc[i], &g_chart.desc, &st, &gl);
        const skerry_sample *smp;
        int n;
        skerry_settings_default(&set);
        set.steps = full ? 3 : 2;
        set.budget_s = 120.0;
        set.clearance_m = T_CLEAR;
        s = skerry_plan(t.p, &st, &gl, &set, &res, &info);
        if (s != SKERRY_OK) fprintf(stderr, "scenario %s: %s\n", sc[i].name, skerry_status_str(s));
        assert_int_equal(s, SKERRY_OK);
        if (trajcheck(&res, &st, NULL, why, sizeof why)) fail_msg("scenario %s: %s", sc[i].name, why);
        assert_true(res.n_warmstart > 2);
        if (full) {
            assert_true(info.verified);
            assert_true(res.n_trajectory > 2);
        }
        smp = full ? res.trajectory : res.warmstart;
        n = full ? res.n_trajectory : res.n_warmstart;
        /* the request: it starts at the start asked for and ends at the goal */
        assert_true(hypot(smp[0].north_m - st.north_m, smp[0].east_m - st.east_m) < 1e-6);
        assert_true(hypot(smp[n - 1].north_m - gl.north_m, smp[n - 1].east_m - gl.east_m) < 1.0);
        bad = oracle_first_violation(o, smp, n, g_chart.desc.lat0_deg, g_chart.desc.lon0_deg,
                                     &feat);
        if (full)
            fprintf(stderr, "scenario %s: step 3 verified, %d samples clear of the raw no-go "
                    "by %g m, min clearance %.1f m\n", sc[i].name, n, T_CLEAR,
                    info.min_clearance_m);
        if (bad >= 0)
            fprintf(stderr, "scenario %s: warm-start sample %d within %g m of raw no-go "
                    "feature %d\n", sc[i].name, bad, T_CLEAR, feat);
        assert_int_equal(bad, -1);
    }
    free(t.buf);
}

/* The oracle is not blind: the straight line of a scenario that crosses shallows
   (straight_crosses_no_go) is caught. */
static void oracle_catches_the_straight_line(void **state)
{
    scen sc[32];
    const oracle *o;
    skerry_sample line[401];
    skerry_pose st, gl;
    int k, feat = -1;
    (void)state;
    NEED_CHART();
    load_scenarios(sc, 32);
    o = the_oracle();
    ends_of(&sc[0], &g_chart.desc, &st, &gl);   /* s00 crosses shallows */
    memset(line, 0, sizeof line);
    for (k = 0; k <= 400; k++) {
        line[k].north_m = st.north_m + (gl.north_m - st.north_m) * k / 400.0;
        line[k].east_m = st.east_m + (gl.east_m - st.east_m) * k / 400.0;
    }
    assert_true(oracle_first_violation(o, line, 401, g_chart.desc.lat0_deg,
                                       g_chart.desc.lon0_deg, &feat) >= 0);
}

/* distance from (n, e) to the polyline */
static double poly_dist(const double (*p)[2], int np, double n, double e)
{
    double best = 1e300;
    int i;
    for (i = 0; i + 1 < np; i++) {
        double dn = p[i + 1][0] - p[i][0], de = p[i + 1][1] - p[i][1], L2 = dn * dn + de * de;
        double t = L2 > 0 ? ((n - p[i][0]) * dn + (e - p[i][1]) * de) / L2 : 0.0, d;
        if (t < 0) t = 0;
        if (t > 1) t = 1;
        d = hypot(n - (p[i][0] + t * dn), e - (p[i][1] + t * de));
        if (d < best) best = d;
    }
    return best;
}

static void headline_step3_verifies_clear_and_exports(void **state)
{
    scen sc[32];
    const oracle *o;
    tplan t;
    skerry_pose st, gl;
    skerry_settings set;
    skerry_result res;
    skerry_info info;
    skerry_status s;
    char why[200];
    int feat = -1, i, nwp = 0, nspeed = 0;
    double (*wp)[2];
    double lat0 = g_chart.desc.lat0_deg, lon0 = g_chart.desc.lon0_deg, tol = 2.0, vmax = 0;
    FILE *f;
    char line[512];
    (void)state;
    NEED_CHART();
    load_scenarios(sc, 32);
    tplan_make(&t, &g_chart.desc);
    ends_of(&sc[0], &g_chart.desc, &st, &gl);
    skerry_settings_default(&set);
    set.clearance_m = T_CLEAR;
    set.budget_s = 120.0;
    s = skerry_plan(t.p, &st, &gl, &set, &res, &info);
    assert_int_equal(s, SKERRY_OK);
    assert_true(info.verified);
    if (trajcheck(&res, &st, NULL, why, sizeof why)) fail_msg("%s", why);
    assert_true(info.min_clearance_m >= T_CLEAR - 1e-6);
    assert_true(hypot(res.trajectory[0].north_m - st.north_m,
                      res.trajectory[0].east_m - st.east_m) < 1e-6);
    o = the_oracle();
    assert_int_equal(oracle_first_violation(o, res.trajectory, res.n_trajectory, lat0, lon0,
                                            &feat), -1);

    /* mission: parse it back */
    f = tmpfile();
    assert_non_null(f);
    assert_true(mission_write_qgc(f, res.trajectory, res.n_trajectory, lat0, lon0, tol,
                                  MISSION_DV_MPS, &nspeed) > 0);
    rewind(f);
    wp = malloc(sizeof *wp * (size_t)res.n_trajectory);
    assert_non_null(wp);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "QGC WPL 110\n");
    while (fgets(line, sizeof line, f)) {
        int seq, cur, frame, cmd, ac;
        double p1, p2, p3, p4, x, y, z;
        assert_int_equal(sscanf(line, "%d\t%d\t%d\t%d\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%d",
                                &seq, &cur, &frame, &cmd, &p1, &p2, &p3, &p4, &x, &y, &z, &ac),
                         12);
        if (cmd == 16) {
            skerry_point q;
            assert_int_equal(skerry_geo_to_ned(lat0, lon0, x, y, &q), SKERRY_OK);
            wp[nwp][0] = q.north_m;
            wp[nwp][1] = q.east_m;
            nwp++;
        } else {
            assert_int_equal(cmd, 178);
            assert_true(p2 > 0.0 && p2 <= 10.0 + 1e-9);   /* Telemetron u_max 10 m/s */
            if (p2 > vmax) vmax = p2;
        }
    }
    fclose(f);
    assert_true(nwp >= 3 && nwp < res.n_trajectory / 4);
    assert_true(nspeed >= 1);
    /* home = the start asked for, last waypoint = the goal within the goal error */
    assert_true(hypot(wp[0][0] - st.north_m, wp[0][1] - st.east_m) < 0.01);
    assert_true(hypot(wp[nwp - 1][0] - gl.north_m, wp[nwp - 1][1] - gl.east_m) <
                info.goal_error_m + 0.01);
    for (i = 0; i < res.n_trajectory; i++)
        assert_true(poly_dist((const double (*)[2])wp, nwp, res.trajectory[i].north_m,
                              res.trajectory[i].east_m) <= tol + 0.01);
    free(wp);

    /* GPX: every sample with its time */
    f = tmpfile();
    assert_non_null(f);
    assert_int_equal(mission_write_gpx(f, res.trajectory, res.n_trajectory, lat0, lon0,
                                       1797606000.0, "s00"), 0);
    rewind(f);
    i = 0;
    while (fgets(line, sizeof line, f)) {
        double la, lo, ts, tu;
        char tm[64];
        skerry_point q;
        if (sscanf(line, "<trkpt lat=\"%lf\" lon=\"%lf\"><time>%40[^<]</time>", &la, &lo, tm) != 3)
            continue;
        assert_true(i < res.n_trajectory);
        assert_int_equal(skerry_geo_to_ned(lat0, lon0, la, lo, &q), SKERRY_OK);
        assert_true(hypot(q.north_m - res.trajectory[i].north_m,
                          q.east_m - res.trajectory[i].east_m) < 1e-3);
        assert_int_equal(mission_parse_utc(tm, &tu), 0);
        ts = tu - 1797606000.0;
        assert_true(fabs(ts - res.trajectory[i].t_s) <= 0.0006);
        i++;
    }
    fclose(f);
    assert_int_equal(i, res.n_trajectory);
    free(t.buf);
}

static void chart_needs_a_draft(void **state)
{
    char path[1200], err[512];
    chart_options o;
    chart_map m;
    (void)state;
    NEED_CHART();
    chart_options_default(&o);
    snprintf(path, sizeof path, "%s/US4MD81M/US4MD81M.000", g_dir);
    assert_int_equal(chart_load(path, &o, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "--draft"));
}

/* An S-57 cell without M_COVR (written here by ogr2ogr from two layers of the cell):
   an error that says what is missing and what to do. */
static void chart_without_coverage_says_so(void **state)
{
    char dir[] = "/tmp/skerry_nocov_XXXXXX", cmd[4096], out[1200], src[1200], err[512];
    chart_options o;
    chart_map m;
    (void)state;
    NEED_CHART();
    if (system("ogr2ogr --version >/dev/null 2>&1") != 0) {
        skip();
        return;
    }
    assert_non_null(mkdtemp(dir));
    snprintf(src, sizeof src, "%s/US4MD81M/US4MD81M.000", g_dir);
    snprintf(out, sizeof out, "%s/NOCOVER.000", dir);
    snprintf(cmd, sizeof cmd, "ogr2ogr -f S57 %s %s LNDARE DEPARE >/dev/null 2>&1", out, src);
    assert_int_equal(system(cmd), 0);
    chart_options_default(&o);
    o.draft_m = T_DRAFT;
    assert_int_equal(chart_load(out, &o, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "without coverage"));
    assert_non_null(strstr(err, "M_COVR"));
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* DRVAL1 of the raw DEPARE/DRGARE features holding (lat, lon), straight from OGR: the
   shallowest of them in *d; the count of features holding the point. */
static int raw_depth_at(GDALDatasetH ds, double lat, double lon, double *d)
{
    static const char *const layers[2] = { "DEPARE", "DRGARE" };
    OGRGeometryH pt = OGR_G_CreateGeometry(wkbPoint);
    int k, n = 0;
    OGR_G_SetPoint_2D(pt, 0, lon, lat);
    *d = INFINITY;
    for (k = 0; k < 2; k++) {
        OGRLayerH l = GDALDatasetGetLayerByName(ds, layers[k]);
        OGRFeatureH f;
        if (!l) continue;
        OGR_L_SetSpatialFilterRect(l, lon - 1e-7, lat - 1e-7, lon + 1e-7, lat + 1e-7);
        OGR_L_ResetReading(l);
        while ((f = OGR_L_GetNextFeature(l)) != NULL) {
            OGRGeometryH g = OGR_F_GetGeometryRef(f);
            int idx = OGR_F_GetFieldIndex(f, "DRVAL1");
            if (g && OGR_G_Intersects(g, pt) && idx >= 0 && OGR_F_IsFieldSet(f, idx)) {
                double v = OGR_F_GetFieldAsDouble(f, idx);
                if (v < *d) *d = v;
                n++;
            }
            OGR_F_Destroy(f);
        }
        OGR_L_SetSpatialFilter(l, NULL);
    }
    OGR_G_DestroyGeometry(pt);
    return n;
}

/* A route blocked by depth while both ends lie in deep enough water: from the main
   channel (18.2 m area) to a separate 18.2 m hole 14 km north-east, for a draft of
   17 m + 0.5 m. The raw layers say the ends are deep enough (so it is the route, not
   an end, that fails); the planner finds no route; chart_find_passage names 10.9 m
   and a place the raw DEPARE layer says is 10.9 m deep; and at a no-go depth of
   exactly 10.9 m (draft 10.4 m) the same ends plan, so that depth is what blocks. */
static void route_blocked_by_depth_names_the_depth(void **state)
{
    static const double A[2] = { 38.7004083, -76.4304083 }, B[2] = { 38.819978, -76.358239 };
    char path[1200], err[512];
    chart_options o;
    chart_map m;
    chart_passage pg;
    GDALDatasetH ds;
    skerry_pose st, gl;
    skerry_settings set;
    skerry_result res;
    skerry_info info;
    skerry_point q;
    double d, lat, lon;
    tplan t;
    int pass;
    (void)state;
    NEED_CHART();
    ds = open_cell("APPLY");
    assert_non_null(ds);
    assert_true(raw_depth_at(ds, A[0], A[1], &d) >= 1 && d >= 17.5);
    assert_true(raw_depth_at(ds, B[0], B[1], &d) >= 1 && d >= 17.5);
    snprintf(path, sizeof path, "%s/US4MD81M/US4MD81M.000", g_dir);
    for (pass = 0; pass < 2; pass++) {
        chart_options_default(&o);
        o.draft_m = pass == 0 ? 17.0 : 10.4;
        o.under_keel_m = 0.5;
        assert_int_equal(chart_load(path, &o, &m, err, sizeof err), 0);
        memset(&st, 0, sizeof st);
        memset(&gl, 0, sizeof gl);
        assert_int_equal(skerry_geo_to_ned(m.desc.lat0_deg, m.desc.lon0_deg, A[0], A[1], &q),
                         SKERRY_OK);
        st.north_m = q.north_m; st.east_m = q.east_m;
        assert_int_equal(skerry_geo_to_ned(m.desc.lat0_deg, m.desc.lon0_deg, B[0], B[1], &q),
                         SKERRY_OK);
        gl.north_m = q.north_m; gl.east_m = q.east_m;
        tplan_make(&t, &m.desc);
        skerry_settings_default(&set);
        set.steps = 1;
        set.clearance_m = T_CLEAR;
        if (pass == 0) {
            skerry_point a = { st.north_m, st.east_m }, b = { gl.north_m, gl.east_m };
            assert_int_equal(skerry_plan(t.p, &st, &gl, &set, &res, &info), SKERRY_E_NOPATH);
            assert_int_equal(chart_find_passage(&m, a, b, &pg), 0);
            assert_true(pg.ends_charted && pg.found);
            assert_true(fabs(pg.depth_m - 10.9) < 1e-9);
            assert_true(pg.stretch_m > 0.0 && pg.stretch_m < 20000.0);
            assert_int_equal(skerry_geo_from_ned(m.desc.lat0_deg, m.desc.lon0_deg, pg.at, &lat,
                                                 &lon), SKERRY_OK);
            assert_true(raw_depth_at(ds, lat, lon, &d) >= 1);
            assert_true(fabs(d - pg.depth_m) < 1e-9);
            fprintf(stderr, "route blocked by %.1f m for %.0f m about %.5f,%.5f (grid %.0f m)\n",
                    pg.depth_m, pg.stretch_m, lat, lon, pg.cell_m);
        } else {
            assert_true(fabs(m.safety_depth_m - 10.9) < 1e-9);
            assert_int_equal(skerry_plan(t.p, &st, &gl, &set, &res, &info), SKERRY_OK);
        }
        free(t.buf);
        chart_free(&m);
    }
    GDALClose(ds);
}

/* GeoJSON, Shapefile and GeoPackage of one map (made here with ogr2ogr) read through
   GDAL give the same map and the same plan. */
static void formats_give_identical_plans(void **state)
{
    static const char *const fmts[3][2] = { { "GeoJSON", "geojson" },
                                            { "ESRI Shapefile", "shp" }, { "GPKG", "gpkg" } };
    char dir[] = "/tmp/skerry_chart_XXXXXX", cmd[4096], path[3][1200], err[512];
    chart_map m[3];
    skerry_sample *ref = NULL;
    int nref = 0, k, i;
    (void)state;
    if (system("ogr2ogr --version >/dev/null 2>&1") != 0) {
        fprintf(stderr, "test_chart: SKIP formats: ogr2ogr not found (apt-get install gdal-bin)\n");
        skip();
        return;
    }
    assert_non_null(mkdtemp(dir));
    for (k = 0; k < 3; k++) {
        snprintf(path[k], sizeof path[k], "%s/map.%s", dir, fmts[k][1]);
        snprintf(cmd, sizeof cmd, "ogr2ogr -f \"%s\" %s ../maps/stavanger_north_osm_clean.geojson "
                 ">/dev/null 2>&1", fmts[k][0], path[k]);
        assert_int_equal(system(cmd), 0);
    }
    for (k = 0; k < 3; k++) {
        chart_options o;
        tplan t;
        skerry_pose st, gl;
        skerry_settings set;
        skerry_result res;
        skerry_info info;
        chart_options_default(&o);
        o.has_origin = 1;
        o.lat0_deg = 59.025;
        o.lon0_deg = 5.7;
        if (chart_load(path[k], &o, &m[k], err, sizeof err) != 0) fprintf(stderr, "%s\n", err);
        assert_false(m[k].is_chart);
        assert_int_equal(m[k].desc.npts, m[0].desc.npts);
        assert_int_equal(m[k].desc.nrings, m[0].desc.nrings);
        tplan_make(&t, &m[k].desc);
        memset(&st, 0, sizeof st);
        memset(&gl, 0, sizeof gl);
        st.north_m = 3960.0; st.east_m = -4615.0; st.psi_rad = 129.0 * 3.14159265358979 / 180.0;
        gl.north_m = 660.0; gl.east_m = 1440.0;
        skerry_settings_default(&set);
        set.steps = 2;
        assert_int_equal(skerry_plan(t.p, &st, &gl, &set, &res, &info), SKERRY_OK);
        if (k == 0) {
            nref = res.n_warmstart;
            ref = malloc(sizeof *ref * (size_t)nref);
            assert_non_null(ref);
            memcpy(ref, res.warmstart, sizeof *ref * (size_t)nref);
        } else {
            assert_int_equal(res.n_warmstart, nref);
            for (i = 0; i < nref; i++) {
                assert_true(res.warmstart[i].north_m == ref[i].north_m);
                assert_true(res.warmstart[i].east_m == ref[i].east_m);
                assert_true(res.warmstart[i].t_s == ref[i].t_s);
            }
        }
        free(t.buf);
    }
    for (k = 0; k < 3; k++) chart_free(&m[k]);
    free(ref);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(layer_rules_match_raw_counts),
        cmocka_unit_test(updates_are_applied),
        cmocka_unit_test(chart_needs_a_draft),
        cmocka_unit_test(chart_without_coverage_says_so),
        cmocka_unit_test(oracle_catches_the_straight_line),
        cmocka_unit_test(scenarios_keep_clear_of_raw_nogo),
        cmocka_unit_test(headline_step3_verifies_clear_and_exports),
        cmocka_unit_test(route_blocked_by_depth_names_the_depth),
        cmocka_unit_test(formats_give_identical_plans),
    };
    CPLPushErrorHandler(CPLQuietErrorHandler);
    GDALAllRegister();
    return cmocka_run_group_tests(tests, setup, teardown);
}
