/* SPDX-License-Identifier: BSD-3-Clause */
/* GeoJSON import and projection, the six real maps against maps/README.md, error
   messages naming file/feature/reason, and the scenarios file reader. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "geojson.h"
#include "scenarios.h"
#include "map.h"
#include "support/maps.h"

static void projection_known_values_and_round_trip(void **state)
{
    double n, e, lat, lon;
    unsigned long long s = 7;
    int i;
    (void)state;
    /* 1 degree of latitude = R pi / 180 = 111195.08023353292 m (R = 6371008.8 m) */
    geojson_project(59.0, 5.7, 60.0, 5.7, &n, &e);
    assert_true(fabs(n - 111195.08023353292) < 1e-6);
    assert_true(fabs(e) < 1e-12);
    /* 1 degree of longitude at 59 N: R cos(59 deg) pi/180 = 57269.700062947806 m */
    geojson_project(59.0, 5.7, 59.0, 6.7, &n, &e);
    assert_true(fabs(n) < 1e-12);
    assert_true(fabs(e - 57269.700062947806) < 1e-6);
    geojson_project(59.0, 5.7, 58.5, 5.2, &n, &e);
    assert_true(n < 0 && e < 0);
    for (i = 0; i < 10000; i++) {
        double lat0 = -80 + 160 * sup_rand01(&s), lon0 = -170 + 340 * sup_rand01(&s);
        double n0 = (sup_rand01(&s) - 0.5) * 4e4, e0 = (sup_rand01(&s) - 0.5) * 4e4, n1, e1;
        geojson_unproject(lat0, lon0, n0, e0, &lat, &lon);
        geojson_project(lat0, lon0, lat, lon, &n1, &e1);
        assert_true(fabs(n1 - n0) < 1e-6 && fabs(e1 - e0) < 1e-6);
    }
}

typedef struct real_map { const char *file; int polygons, vertices_closed; } real_map;

static int count_substr(const char *path, const char *needle)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    int c = 0;
    const char *p;
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) { fclose(f); free(buf); return -1; }
    buf[n] = '\0';
    fclose(f);
    for (p = buf; (p = strstr(p, needle)) != NULL; p += strlen(needle)) c++;
    free(buf);
    return c;
}

static void real_maps_load_and_match_the_readme(void **state)
{
    /* polygons and vertices (closing vertex counted, as in maps/README.md); the clean
       variants have no README numbers: their polygon count is checked against the
       number of "Polygon" geometries in the file */
    static const real_map maps[] = {
        {"../maps/stavanger_north_osm.geojson", 292, 2755},
        {"../maps/stockholm_vaxholm_osm.geojson", 407, 3837},
        {"../maps/froya_skerries_osm.geojson", 3816, 21393},
        {"../maps/stavanger_north_osm_clean.geojson", -1, -1},
        {"../maps/stockholm_vaxholm_osm_clean.geojson", -1, -1},
        {"../maps/froya_skerries_osm_clean.geojson", -1, -1},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof maps / sizeof maps[0]; i++) {
        sup_map sm;
        skerry_error err;
        int st = sup_map_load(&sm, maps[i].file, &err);
        if (st) print_error("%s\n", err.msg);
        assert_int_equal(st, 0);
        if (maps[i].polygons >= 0) {
            assert_int_equal(sm.gj.npolygons, maps[i].polygons);
            assert_int_equal(sm.gj.nland_vertices + sm.gj.npolygons + sm.gj.nholes,
                             maps[i].vertices_closed);
            assert_int_equal(sm.gj.bbox_grown, 0);
        } else {
            assert_int_equal(sm.gj.npolygons, count_substr(maps[i].file, "\"Polygon\""));
        }
        assert_int_equal(sm.gj.nfeatures, count_substr(maps[i].file, "\"Feature\""));
        assert_int_equal(sm.map.npoly, sm.gj.npolygons);
        assert_int_equal(sm.map.nholes, sm.gj.nholes);
        assert_int_equal(sm.gj.origin_source, 1);
        assert_int_equal(sm.gj.osm_credit, 1);
        assert_int_equal(sm.map.has_origin, 1);
        /* the data is already clean of duplicate vertices */
        assert_int_equal(sm.map.repaired_duplicates, 0);
        sup_map_free(&sm);
    }
}

static void stavanger_frame_matches_the_file_metadata(void **state)
{
    sup_map sm;
    skerry_error err;
    (void)state;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm.geojson", &err), 0);
    assert_true(sm.map.lat0_deg == 59.025 && sm.map.lon0_deg == 5.7);
    assert_int_equal(sm.gj.bbox_source, 2);
    /* metadata.bbox_m = [-8584.215984582657, -8339.631017514495, 8584.2159845826, 8339.6310175152]
       as [east_min, north_min, east_max, north_max] */
    assert_true(fabs(sm.map.bmin.y + 8584.215984582657) < 1e-6);
    assert_true(fabs(sm.map.bmax.y - 8584.215984582606) < 1e-6);
    assert_true(fabs(sm.map.bmin.x + 8339.631017514495) < 1e-6);
    assert_true(fabs(sm.map.bmax.x - 8339.631017515285) < 1e-6);
    sup_map_free(&sm);
    /* the clean variant has land 1e-7 deg beyond the box: the box grows by < 1 cm */
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    assert_int_equal(sm.gj.bbox_grown, 1);
    assert_true(sm.map.bmax.y > 8584.2159 && sm.map.bmax.y < 8584.23);
    assert_true(fabs(sm.map.bmin.x + 8339.631017514495) < 1e-6);
    sup_map_free(&sm);
}

static skerry_status load_str(const char *txt, geojson_map *gj, skerry_error *e)
{
    return geojson_load(txt, strlen(txt), "x.geojson", NULL, gj, e);
}

#define SQ "[[5.0,59.0],[5.1,59.0],[5.1,59.1],[5.0,59.1],[5.0,59.0]]"
#define HOLE "[[5.02,59.02],[5.02,59.05],[5.05,59.05],[5.02,59.02]]"

static void small_documents_are_read_exactly(void **state)
{
    geojson_map gj;
    skerry_error e;
    sk_arena a;
    sk_map m;
    static unsigned char pool[1 << 16];
    double n, ea;
    (void)state;
    /* bare Polygon, boundary from its own bbox, origin at the centre */
    assert_int_equal(load_str("{\"type\":\"Polygon\",\"coordinates\":[" SQ "," HOLE "]}", &gj, &e), SKERRY_OK);
    assert_int_equal(gj.npolygons, 1);
    assert_int_equal(gj.nholes, 1);
    assert_int_equal(gj.desc.nrings, 3);
    assert_int_equal(gj.desc.npts, 4 + 4 + 3);
    assert_int_equal(gj.bbox_source, 0);
    assert_int_equal(gj.origin_source, 0);
    assert_true(fabs(gj.desc.lat0_deg - 59.05) < 1e-12 && fabs(gj.desc.lon0_deg - 5.05) < 1e-12);
    assert_int_equal(gj.rings[0].kind, SKERRY_RING_BOUNDARY);
    assert_int_equal(gj.rings[1].kind, SKERRY_RING_LAND);
    assert_int_equal(gj.rings[2].kind, SKERRY_RING_HOLE);
    assert_int_equal(gj.rings[2].source_feature, 0);
    geojson_project(59.05, 5.05, 59.02, 5.02, &n, &ea);
    assert_true(gj.pts[8].north_m == n && gj.pts[8].east_m == ea);
    /* the land fills the box exactly: its vertices lie on the boundary, legal */
    sk_arena_init(&a, pool, sizeof pool);
    assert_int_equal(sk_map_build(&m, &a, &gj.desc, &e), SKERRY_OK);
    geojson_free(&gj);
    /* Feature with a MultiPolygon of two parts, origin override */
    {
        geojson_options o;
        const char *t = "{\"type\":\"Feature\",\"properties\":null,\"geometry\":{\"type\":\"MultiPolygon\","
                        "\"coordinates\":[[" SQ "],[[[6,60],[6.1,60],[6,60.1],[6,60]]]]}}";
        o.has_origin = 1; o.lat0_deg = 59.5; o.lon0_deg = 5.5;
        assert_int_equal(geojson_load(t, strlen(t), "y", &o, &gj, &e), SKERRY_OK);
        assert_int_equal(gj.npolygons, 2);
        assert_int_equal(gj.origin_source, 2);
        assert_true(gj.desc.lat0_deg == 59.5);
        assert_int_equal(gj.rings[2].source_feature, 0);
        geojson_free(&gj);
    }
}

typedef struct gj_bad { const char *text; int feature; const char *needle; } gj_bad;

static void bad_documents_name_feature_and_reason(void **state)
{
    static const gj_bad cases[] = {
        {"{\"type\":", -1, "x.geojson: line 1: not valid JSON"},
        {"[1,2]", -1, "not a JSON object"},
        {"{\"a\":1}", -1, "no \"type\""},
        {"{\"type\":\"FeatureCollection\"}", -1, "no \"features\" array"},
        {"{\"type\":\"Topology\"}", -1, "\"Topology\" is not a FeatureCollection"},
        {"{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[" SQ "]}},"
         "{\"type\":\"Feature\",\"geometry\":{\"type\":\"Point\",\"coordinates\":[5,59]}}]}", 1,
         "x.geojson: feature 1, geometry type \"Point\" is not supported"},
        {"{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"geometry\":null}]}", 0,
         "feature 0, the feature has no geometry"},
        {"{\"type\":\"Polygon\",\"coordinates\":[[[5,59],[5.1,59],[5.1,59.1],[5,59.1]]]}", 0,
         "ring 0 is not closed"},
        {"{\"type\":\"Polygon\",\"coordinates\":[[[5,59],[5.1,59],[5,59]]]}", 0, "fewer than 4 positions"},
        {"{\"type\":\"Polygon\",\"coordinates\":[[[5,59],[5.1,95],[5.1,59.1],[5,59]]]}", 0,
         "ring 0, position 1: latitude out of range"},
        {"{\"type\":\"Polygon\",\"coordinates\":[[[5,59],[185,59],[5.1,59.1],[5,59]]]}", 0,
         "longitude out of range"},
        {"{\"type\":\"Polygon\",\"coordinates\":[[[5,59],[\"5.1\",59],[5.1,59.1],[5,59]]]}", 0,
         "position 1 holds a value that is not a number"},
        {"{\"type\":\"Polygon\",\"coordinates\":[[[5,59],[5.1],[5.1,59.1],[5,59]]]}", 0,
         "position 1 has 1 numbers"},
        {"{\"type\":\"Polygon\",\"coordinates\":[]}", 0, "a polygon with no rings"},
        {"{\"type\":\"Polygon\"}", 0, "no \"coordinates\""},
        {"{\"type\":\"FeatureCollection\",\"features\":[]}", -1, "no polygons and no bounding box"},
        {"{\"type\":\"FeatureCollection\",\"features\":[7]}", 0, "the feature is not an object"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        geojson_map gj;
        skerry_error e;
        skerry_status st = load_str(cases[i].text, &gj, &e);
        if (st == SKERRY_OK || !strstr(e.msg, cases[i].needle) || e.feature != cases[i].feature)
            print_error("case %d: status %d feature %d msg: %s\n", (int)i, st, e.feature, e.msg);
        assert_int_equal(st, SKERRY_E_PARSE);
        assert_non_null(strstr(e.msg, cases[i].needle));
        assert_int_equal(e.feature, cases[i].feature);
        assert_string_equal(e.source, "x.geojson");
        assert_null(gj.pts);
    }
    {
        geojson_map gj;
        skerry_error e;
        assert_int_equal(geojson_load_file("../maps/no_such_map.geojson", NULL, &gj, &e), SKERRY_E_ARG);
        assert_non_null(strstr(e.msg, "../maps/no_such_map.geojson: cannot open the file"));
    }
}

static void scenarios_are_found_by_raw_and_clean_names(void **state)
{
    scen_t s;
    char err[256], key[64];
    char names[32][64];
    int n, i;
    (void)state;
    scen_map_key("maps/stavanger_north_osm_clean.geojson", key, sizeof key);
    assert_string_equal(key, "stavanger_north");
    scen_map_key("stavanger_north_osm.geojson", key, sizeof key);
    assert_string_equal(key, "stavanger_north");
    scen_map_key("froya_skerries", key, sizeof key);
    assert_string_equal(key, "froya_skerries");
    assert_int_equal(scen_find("../maps/scenarios.json", "../maps/stavanger_north_osm.geojson",
                               "paper", &s, err, sizeof err), 0);
    assert_string_equal(s.map, "stavanger_north");
    assert_true(s.start_north_m == 3960.0 && s.start_east_m == -4615.0 && s.start_heading_deg == 129.0);
    assert_true(s.goal_north_m == 660.0 && s.goal_east_m == 1440.0);
    assert_int_equal(s.goal_heading_set, 0);
    assert_true(s.clearance_m == 20.0);
    assert_int_equal(s.has_origin, 1);
    assert_true(s.lat0_deg == 59.025 && s.lon0_deg == 5.7);
    assert_int_equal(scen_find("../maps/scenarios.json", "stavanger_north_osm_clean.geojson",
                               "rand00", &s, err, sizeof err), 0);
    assert_true(s.start_north_m == 2086.4);
    assert_int_equal(scen_list("../maps/scenarios.json", "froya_skerries_osm.geojson", names, 32,
                               &n, err, sizeof err), 0);
    assert_int_equal(n, 20);
    for (i = 0; i < 20; i++) {
        char want[16];
        snprintf(want, sizeof want, "rand%02d", i);
        assert_string_equal(names[i], want);
    }
    assert_int_equal(scen_list("../maps/scenarios.json", "stavanger_north", names, 32, &n, err, sizeof err), 0);
    assert_int_equal(n, 21);
    assert_string_equal(names[0], "paper");
    assert_int_equal(scen_find("../maps/scenarios.json", "stavanger_north", "nope", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "no scenario named 'nope'"));
    assert_int_equal(scen_find("../maps/scenarios.json", "atlantis.geojson", "paper", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "no map in the scenarios file matches"));
    assert_int_equal(scen_find("../maps/none.json", "x", "paper", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
}

/* Every scenario's start and goal lies in water on its clean map, at least 100 m
   from land for the random pairs (maps/README.md): checks projection, origin and
   the scenario reader together, with brute force. */
static void scenario_ends_are_in_water_on_their_maps(void **state)
{
    static const char *files[] = {"../maps/stavanger_north_osm_clean.geojson",
                                  "../maps/stockholm_vaxholm_osm_clean.geojson",
                                  "../maps/froya_skerries_osm_clean.geojson"};
    size_t f;
    (void)state;
    for (f = 0; f < 3; f++) {
        sup_map sm;
        skerry_error e;
        char names[32][64], err[256];
        int n, i;
        assert_int_equal(sup_map_load(&sm, files[f], &e), 0);
        assert_int_equal(scen_list("../maps/scenarios.json", files[f], names, 32, &n, err, sizeof err), 0);
        assert_true(n >= 20);
        for (i = 0; i < n; i++) {
            scen_t s;
            sk_vec2 a, b;
            assert_int_equal(scen_find("../maps/scenarios.json", files[f], names[i], &s, err, sizeof err), 0);
            assert_true(fabs(s.lat0_deg - sm.map.lat0_deg) < 1e-12);
            a = sk_v2(s.start_north_m, s.start_east_m);
            b = sk_v2(s.goal_north_m, s.goal_east_m);
            assert_int_equal(sup_brute_in_water(&sm.map, a), 1);
            assert_int_equal(sup_brute_in_water(&sm.map, b), 1);
            if (strncmp(names[i], "rand", 4) == 0) {
                assert_true(sup_brute_point_dist(&sm.map, a) >= 99.9);
                assert_true(sup_brute_point_dist(&sm.map, b) >= 99.9);
            }
        }
        sup_map_free(&sm);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(projection_known_values_and_round_trip),
        cmocka_unit_test(small_documents_are_read_exactly),
        cmocka_unit_test(bad_documents_name_feature_and_reason),
        cmocka_unit_test(real_maps_load_and_match_the_readme),
        cmocka_unit_test(stavanger_frame_matches_the_file_metadata),
        cmocka_unit_test(scenarios_are_found_by_raw_and_clean_names),
        cmocka_unit_test(scenario_ends_are_in_water_on_their_maps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
