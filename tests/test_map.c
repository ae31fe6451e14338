/* SPDX-License-Identifier: BSD-3-Clause */
/* Map validation (sk_map_build): every bad case gives its own error naming the ring
   and vertex; repairs are counted; orientation is normalised; the brute-force water
   test; the message formatter; OOM loop. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "map.h"

/* a map under construction: boundary 0..100 x 0..100 first unless told otherwise */
typedef struct tmap {
    skerry_point pts[256];
    skerry_ring rings[32];
    skerry_map_desc d;
} tmap;

static void tm_init(tmap *t)
{
    memset(t, 0, sizeof *t);
    t->d.pts = t->pts;
    t->d.rings = t->rings;
    t->d.source = "test.map";
}

static int tm_ring(tmap *t, skerry_ring_kind kind, const double *xy, int n)
{
    int i, r = t->d.nrings;
    t->rings[r].kind = kind;
    t->rings[r].first = t->d.npts;
    t->rings[r].count = n;
    t->rings[r].source_line = 10 * (r + 1);
    t->rings[r].source_feature = -1;
    for (i = 0; i < n; i++) {
        t->pts[t->d.npts].north_m = xy[2 * i];
        t->pts[t->d.npts].east_m = xy[2 * i + 1];
        t->d.npts++;
    }
    t->d.nrings++;
    return r;
}

static const double BOX[] = {0, 0, 100, 0, 100, 100, 0, 100};

static void tm_box(tmap *t) { tm_ring(t, SKERRY_RING_BOUNDARY, BOX, 4); }

static unsigned char pool[1 << 20];

static skerry_status build(tmap *t, sk_map *m, skerry_error *e)
{
    sk_arena a;
    sk_arena_init(&a, pool, sizeof pool);
    return sk_map_build(m, &a, &t->d, e);
}

/* builds, expects SKERRY_E_MAP on `ring` at `vertex`, and `needle` in the message */
static void expect_map_error(tmap *t, int ring, int vertex, const char *needle)
{
    sk_map m;
    skerry_error e;
    skerry_status st = build(t, &m, &e);
    if (st != SKERRY_E_MAP || !strstr(e.msg, needle) || e.ring != ring || e.vertex != vertex)
        print_error("status %d ring %d vertex %d msg: %s\n", st, e.ring, e.vertex, e.msg);
    assert_int_equal(st, SKERRY_E_MAP);
    assert_int_equal(e.status, SKERRY_E_MAP);
    assert_int_equal(e.ring, ring);
    assert_int_equal(e.vertex, vertex);
    assert_non_null(strstr(e.msg, needle));
    assert_non_null(strstr(e.msg, "test.map: "));
    assert_int_equal(e.line, t->rings[ring].source_line);
    assert_int_equal(e.msg[strlen(e.msg) - 1], '.');
    assert_int_equal(m.nring, 0);    /* no half map */
}

static void valid_map_is_copied_with_boundary_first_and_orientation_normalised(void **state)
{
    tmap t;
    sk_map m;
    skerry_error e;
    /* land clockwise (x north, y east), hole counter-clockwise, boundary last and
       clockwise: all must come out normalised */
    static const double land_cw[] = {10, 10, 10, 40, 40, 40, 40, 10};
    static const double hole_ccw[] = {20, 20, 30, 20, 30, 30, 20, 30};
    static const double land2[] = {50, 50, 80, 50, 80, 80};
    static const double box_cw[] = {0, 0, 0, 100, 100, 100, 100, 0};
    int k;
    (void)state;
    tm_init(&t);
    tm_ring(&t, SKERRY_RING_LAND, land_cw, 4);
    tm_ring(&t, SKERRY_RING_HOLE, hole_ccw, 4);
    tm_ring(&t, SKERRY_RING_LAND, land2, 3);
    tm_ring(&t, SKERRY_RING_BOUNDARY, box_cw, 4);
    t.d.has_origin = 1;
    t.d.lat0_deg = 59.0;
    t.d.lon0_deg = 5.7;
    assert_int_equal(build(&t, &m, &e), SKERRY_OK);
    assert_int_equal(m.nring, 4);
    assert_int_equal(m.nv, 15);
    assert_int_equal(m.npoly, 2);
    assert_int_equal(m.nholes, 1);
    assert_int_equal(m.repaired_duplicates, 0);
    assert_int_equal(m.ring[0].kind, SKERRY_RING_BOUNDARY);
    assert_int_equal(m.ring[1].kind, SKERRY_RING_LAND);
    assert_int_equal(m.ring[2].kind, SKERRY_RING_HOLE);
    assert_int_equal(m.ring[3].kind, SKERRY_RING_LAND);
    assert_int_equal(m.ring[0].poly, -1);
    assert_int_equal(m.ring[1].poly, 0);
    assert_int_equal(m.ring[2].poly, 0);
    assert_int_equal(m.ring[3].poly, 1);
    /* signed areas by the shoelace formula written out here */
    for (k = 0; k < 4; k++) {
        const sk_ring *r = &m.ring[k];
        double s = 0;
        int i;
        for (i = 0; i < r->n; i++) {
            sk_vec2 a = m.v[r->first + i], b = m.v[r->first + (i + 1) % r->n];
            s += a.x * b.y - b.x * a.y;
        }
        if (r->kind == SKERRY_RING_HOLE) assert_true(s < 0);
        else assert_true(s > 0);
    }
    assert_true(fabs(sk_ring_area(m.v + m.ring[0].first, 4) - 10000.0) < 1e-9);
    assert_true(fabs(sk_ring_area(m.v + m.ring[2].first, 4) + 100.0) < 1e-9);
    assert_true(m.bmin.x == 0 && m.bmin.y == 0 && m.bmax.x == 100 && m.bmax.y == 100);
    assert_true(m.ring[1].bmin.x == 10 && m.ring[1].bmax.y == 40);
    assert_int_equal(m.has_origin, 1);
    assert_true(m.lat0_deg == 59.0 && m.lon0_deg == 5.7);
    /* water: known points */
    assert_int_equal(sk_map_in_water(&m, sk_v2(5, 5)), 1);
    assert_int_equal(sk_map_in_water(&m, sk_v2(15, 15)), 0);   /* land */
    assert_int_equal(sk_map_in_water(&m, sk_v2(25, 25)), 1);   /* hole */
    assert_int_equal(sk_map_in_water(&m, sk_v2(60, 55)), 0);   /* triangle */
    assert_int_equal(sk_map_in_water(&m, sk_v2(55, 75)), 1);   /* beside it */
    assert_int_equal(sk_map_in_water(&m, sk_v2(-5, 50)), 0);   /* outside */
    assert_int_equal(sk_map_in_water(&m, sk_v2(NAN, 50)), 0);
}

static void duplicate_vertices_are_removed_and_counted(void **state)
{
    tmap t;
    sk_map m;
    skerry_error e;
    /* two inner duplicates, a repeated closing vertex (twice) */
    static const double land[] = {10, 10, 10, 10, 20, 10, 20, 20, 20, 20, 20, 20, 10, 20, 10, 10, 10, 10};
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, land, 9);
    assert_int_equal(build(&t, &m, &e), SKERRY_OK);
    assert_int_equal(m.repaired_duplicates, 5);
    assert_int_equal(m.ring[1].n, 4);
    assert_int_equal(m.nv, 8);
}

static void too_few_vertices(void **state)
{
    tmap t;
    static const double two[] = {10, 10, 20, 20};
    static const double dup[] = {10, 10, 20, 20, 20, 20, 10, 10};
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, two, 2);
    expect_map_error(&t, 1, -1, "at least 3");
    /* 4 given, 2 distinct after the repair */
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, dup, 4);
    expect_map_error(&t, 1, -1, "2 distinct vertices (4 given)");
}

static void non_finite_and_absurd_coordinates(void **state)
{
    tmap t;
    double land[] = {10, 10, 20, 10, 20, 20, 10, 20};
    (void)state;
    tm_init(&t);
    tm_box(&t);
    land[5] = NAN;
    tm_ring(&t, SKERRY_RING_LAND, land, 4);
    expect_map_error(&t, 1, 2, "vertex 2 has a non-finite coordinate");
    tm_init(&t);
    tm_box(&t);
    land[5] = 20;
    land[6] = -INFINITY;
    tm_ring(&t, SKERRY_RING_LAND, land, 4);
    expect_map_error(&t, 1, 3, "non-finite");
    tm_init(&t);
    land[6] = 10;
    land[2] = 2e7;
    tm_ring(&t, SKERRY_RING_LAND, land, 4);
    tm_box(&t);
    expect_map_error(&t, 0, 1, "vertex 1 has an absurd coordinate (20000000.0 m");
    /* the limit itself is accepted (then the ring crosses the boundary) */
    tm_init(&t);
    land[2] = 1e7;
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, land, 4);
    expect_map_error(&t, 1, 0, "edge 0 crosses the map boundary");
}

static void self_intersection_bowtie_names_the_edges(void **state)
{
    tmap t;
    static const double bow[] = {0, 0, 20, 10, 20, 0, 0, 12};       /* area +20 */
    static const double bow_rev[] = {0, 12, 20, 0, 20, 10, 0, 0};   /* area -20 */
    double shifted[8];
    int i;
    (void)state;
    for (i = 0; i < 8; i++) shifted[i] = bow[i] + 30;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shifted, 4);
    expect_map_error(&t, 1, 0, "self-intersection between edges 0 and 2");
    /* the same bowtie in the other order (reversed inside): still edges 0 and 2
       of the ring as given */
    for (i = 0; i < 8; i++) shifted[i] = bow_rev[i] + 30;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shifted, 4);
    expect_map_error(&t, 1, 0, "self-intersection between edges 0 and 2");
}

static void ring_touching_itself_at_a_vertex_is_rejected(void **state)
{
    tmap t;
    static const double eight[] = {10, 10, 20, 10, 15, 15, 20, 20, 10, 20, 15, 15};
    sk_map m;
    skerry_error e;
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, eight, 6);
    assert_int_equal(build(&t, &m, &e), SKERRY_E_MAP);
    assert_non_null(strstr(e.msg, "self-intersection between edges"));
    assert_int_equal(e.ring, 1);
}

static void spike_is_a_self_intersection(void **state)
{
    tmap t;
    static const double spike[] = {10, 10, 20, 10, 20, 20, 20, 15, 10, 20};
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, spike, 5);
    expect_map_error(&t, 1, 2, "vertex 2 fold back");
}

static void zero_area_rings(void **state)
{
    tmap t;
    static const double line[] = {10, 10, 15, 15, 20, 20};
    static const double tiny[] = {10, 10, 10.0001, 10, 10, 10.0001};     /* 5e-9 m^2 */
    static const double small_rock[] = {10, 10, 10.01, 10, 10, 10.01};  /* 5e-5 m^2: kept */
    sk_map m;
    skerry_error e;
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, line, 3);
    expect_map_error(&t, 1, -1, "zero area (all vertices are collinear)");
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, tiny, 3);
    expect_map_error(&t, 1, -1, "zero area (|area| < 1e-6 m^2)");
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, small_rock, 3);
    assert_int_equal(build(&t, &m, &e), SKERRY_OK);
}

static void holes_must_lie_inside_their_shell(void **state)
{
    tmap t;
    static const double shell[] = {10, 10, 40, 10, 40, 40, 10, 40};
    static const double out[] = {60, 60, 70, 60, 70, 70, 60, 70};
    static const double cross[] = {30, 30, 50, 30, 50, 35, 30, 35};
    static const double h1[] = {15, 15, 35, 15, 35, 35, 15, 35};
    static const double h2[] = {20, 20, 25, 20, 25, 25, 20, 25};
    static const double touch[] = {10, 20, 20, 15, 20, 25};   /* one vertex on the shell */
    sk_map m;
    skerry_error e;
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shell, 4);
    tm_ring(&t, SKERRY_RING_HOLE, out, 4);
    /* given counter-clockwise, so reversed inside: the first vertex tested is the
       last one given */
    expect_map_error(&t, 2, 3, "the hole lies outside its shell (land ring 1), see vertex 3");
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shell, 4);
    tm_ring(&t, SKERRY_RING_HOLE, cross, 4);
    {
        sk_map mm;
        skerry_error ee;
        assert_int_equal(build(&t, &mm, &ee), SKERRY_E_MAP);
        assert_int_equal(ee.ring, 2);
        assert_non_null(strstr(ee.msg, "of its shell (land ring 1)"));
        assert_non_null(strstr(ee.msg, "crosses edge"));
    }
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shell, 4);
    tm_ring(&t, SKERRY_RING_HOLE, h1, 4);
    tm_ring(&t, SKERRY_RING_HOLE, h2, 4);
    expect_map_error(&t, 3, 3, "inside another hole of the same polygon (hole ring 2)");
    /* a hole touching its shell at one vertex is fine */
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shell, 4);
    tm_ring(&t, SKERRY_RING_HOLE, touch, 3);
    assert_int_equal(build(&t, &m, &e), SKERRY_OK);
    assert_int_equal(sk_map_in_water(&m, sk_v2(15, 20)), 1);
    assert_int_equal(sk_map_in_water(&m, sk_v2(30, 30)), 0);
}

static void land_must_lie_inside_the_boundary(void **state)
{
    tmap t;
    static const double across[] = {90, 40, 110, 40, 110, 60, 90, 60};
    static const double outside[] = {200, 40, 210, 40, 210, 60};
    static const double on_edge[] = {0, 40, 10, 40, 10, 60, 0, 60};       /* cut along the box */
    static const double corner[] = {90, 90, 100, 90, 100, 100, 90, 100};  /* fills the corner */
    static const double overlap[] = {5, 45, 15, 45, 15, 55, 5, 55};       /* overlaps on_edge */
    static const double touching[] = {10, 60, 20, 60, 20, 70};            /* touches it */
    sk_map m;
    skerry_error e;
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, across, 4);
    expect_map_error(&t, 1, 0, "crosses the map boundary");
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, outside, 3);
    expect_map_error(&t, 1, 0, "vertex 0 lies outside the map boundary");
    /* raw OSM situations: polygons cut along the box, filling a corner, touching and
       overlapping each other: all legal */
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, on_edge, 4);
    tm_ring(&t, SKERRY_RING_LAND, corner, 4);
    tm_ring(&t, SKERRY_RING_LAND, overlap, 4);
    tm_ring(&t, SKERRY_RING_LAND, touching, 3);
    assert_int_equal(build(&t, &m, &e), SKERRY_OK);
    assert_int_equal(m.npoly, 4);
    assert_int_equal(sk_map_in_water(&m, sk_v2(7, 50)), 0);    /* in both: land */
    assert_int_equal(sk_map_in_water(&m, sk_v2(12, 50)), 0);
    assert_int_equal(sk_map_in_water(&m, sk_v2(50, 50)), 1);
}

static void boundary_count_and_hole_order(void **state)
{
    tmap t;
    static const double land[] = {10, 10, 20, 10, 20, 20};
    sk_map m;
    skerry_error e;
    (void)state;
    tm_init(&t);
    tm_ring(&t, SKERRY_RING_LAND, land, 3);
    assert_int_equal(build(&t, &m, &e), SKERRY_E_MAP);
    assert_non_null(strstr(e.msg, "no boundary ring"));
    tm_init(&t);
    tm_box(&t);
    tm_box(&t);
    assert_int_equal(build(&t, &m, &e), SKERRY_E_MAP);
    assert_non_null(strstr(e.msg, "ring 1 is a second boundary (ring 0 is the first)"));
    assert_int_equal(e.ring, 1);
    assert_int_equal(e.line, 20);
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_HOLE, land, 3);
    assert_int_equal(build(&t, &m, &e), SKERRY_E_MAP);
    assert_non_null(strstr(e.msg, "does not follow a land ring"));
    tm_init(&t);
    tm_box(&t);
    t.rings[0].kind = (skerry_ring_kind)7;
    assert_int_equal(build(&t, &m, &e), SKERRY_E_MAP);
    assert_non_null(strstr(e.msg, "unknown kind 7"));
    /* descriptions that point outside their arrays */
    tm_init(&t);
    tm_box(&t);
    t.rings[0].count = 5;
    assert_int_equal(build(&t, &m, &e), SKERRY_E_ARG);
    tm_init(&t);
    t.d.npts = -1;
    assert_int_equal(build(&t, &m, &e), SKERRY_E_ARG);
}

static void geojson_style_messages_name_feature_and_ring(void **state)
{
    tmap t;
    static const double shell[] = {10, 10, 40, 10, 40, 40, 10, 40};
    static const double bow[] = {20, 20, 30, 25, 30, 20, 20, 26};
    sk_map m;
    skerry_error e;
    (void)state;
    tm_init(&t);
    t.d.source = "stavanger.geojson";
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, shell, 4);
    tm_ring(&t, SKERRY_RING_HOLE, bow, 4);
    t.rings[0].source_line = t.rings[1].source_line = t.rings[2].source_line = 0;
    t.rings[1].source_feature = t.rings[2].source_feature = 17;
    assert_int_equal(build(&t, &m, &e), SKERRY_E_MAP);
    assert_string_equal(e.msg,
        "stavanger.geojson: feature 17, ring 1 (hole): self-intersection between edges 0 and 2.");
    assert_int_equal(e.feature, 17);
    assert_int_equal(e.ring, 2);
    assert_int_equal(e.vertex, 0);
    assert_int_equal(e.line, 0);
    assert_string_equal(e.source, "stavanger.geojson");
}

static void build_survives_every_allocation_failure(void **state)
{
    tmap t;
    static const double land[] = {10, 10, 20, 10, 20, 20};
    sk_arena a;
    sk_map m;
    skerry_error e;
    long k;
    skerry_status st = SKERRY_E_NOMEM;
    (void)state;
    tm_init(&t);
    tm_box(&t);
    tm_ring(&t, SKERRY_RING_LAND, land, 3);
    for (k = 1; k < 200; k++) {
        sk_arena_init(&a, pool, sizeof pool);
        a.fail_at = k;
        st = sk_map_build(&m, &a, &t.d, &e);
        if (st == SKERRY_OK) break;
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_non_null(strstr(e.msg, "pool ran out"));
    }
    assert_int_equal(st, SKERRY_OK);
    assert_true(k > 3);
    /* a pool that is simply too small */
    sk_arena_init(&a, pool, 300);
    assert_int_equal(sk_map_build(&m, &a, &t.d, &e), SKERRY_E_NOMEM);
}

static void formatter_writes_ints_and_fixed_point(void **state)
{
    char buf[64];
    sk_strbuf sb;
    skerry_error e;
    (void)state;
    sk_sb_init(&sb, buf, sizeof buf);
    sk_sb_int(&sb, -1234567);
    sk_sb_str(&sb, " ");
    sk_sb_fixed(&sb, 3.14159, 2);
    sk_sb_str(&sb, " ");
    sk_sb_fixed(&sb, -0.004, 2);
    sk_sb_str(&sb, " ");
    sk_sb_fixed(&sb, 12.5, 0);
    sk_sb_str(&sb, " ");
    sk_sb_fixed(&sb, 1.05, 3);
    assert_string_equal(buf, "-1234567 3.14 -0.00 13 1.050");
    sk_sb_init(&sb, buf, sizeof buf);
    sk_sb_fixed(&sb, 2.5e20, 1);
    sk_sb_str(&sb, " ");
    sk_sb_fixed(&sb, NAN, 1);
    sk_sb_str(&sb, " ");
    sk_sb_fixed(&sb, -INFINITY, 1);
    assert_string_equal(buf, "2.500e+20 nan -inf");
    /* truncation keeps a NUL-terminated prefix */
    sk_sb_init(&sb, buf, 6);
    sk_sb_str(&sb, "abcdefgh");
    assert_string_equal(buf, "abcde");
    sk_error_set(&e, SKERRY_E_PARSE, "m.txt", 12, -1, 3, -1, "bad number 'x'");
    assert_string_equal(e.msg, "m.txt: line 12: bad number 'x'.");
    assert_int_equal(e.line, 12);
    assert_int_equal(e.ring, 3);
    assert_int_equal(e.feature, -1);
    assert_int_equal(e.status, SKERRY_E_PARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(valid_map_is_copied_with_boundary_first_and_orientation_normalised),
        cmocka_unit_test(duplicate_vertices_are_removed_and_counted),
        cmocka_unit_test(too_few_vertices),
        cmocka_unit_test(non_finite_and_absurd_coordinates),
        cmocka_unit_test(self_intersection_bowtie_names_the_edges),
        cmocka_unit_test(ring_touching_itself_at_a_vertex_is_rejected),
        cmocka_unit_test(spike_is_a_self_intersection),
        cmocka_unit_test(zero_area_rings),
        cmocka_unit_test(holes_must_lie_inside_their_shell),
        cmocka_unit_test(land_must_lie_inside_the_boundary),
        cmocka_unit_test(boundary_count_and_hole_order),
        cmocka_unit_test(geojson_style_messages_name_feature_and_ring),
        cmocka_unit_test(build_survives_every_allocation_failure),
        cmocka_unit_test(formatter_writes_ints_and_fixed_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
