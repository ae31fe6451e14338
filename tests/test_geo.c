/* SPDX-License-Identifier: BSD-3-Clause */
/* geo: lat/lon <-> NED about an origin. Checked against an independent oracle (the
   haversine great-circle distance on the same sphere, and the north/east offsets of a
   point reached by a known bearing), round trips, and every argument error. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>
#include "skerry.h"

#define D2R (3.14159265358979323846 / 180.0)

static double haversine_m(double la1, double lo1, double la2, double lo2)
{
    double a = sin((la2 - la1) * D2R / 2), b = sin((lo2 - lo1) * D2R / 2);
    double h = a * a + cos(la1 * D2R) * cos(la2 * D2R) * b * b;
    return 2.0 * SKERRY_EARTH_RADIUS_M * asin(sqrt(h));
}

/* Offsets of 1 km to 20 km from the origin: the projected distance matches the
   great-circle one to the equirectangular scale error (below 0.1 % within 20 km at
   the chart's latitude), and the exact north axis along a meridian. */
static void distances_match_great_circle(void **state)
{
    const double lat0 = 38.7, lon0 = -76.4;
    int k, b;
    (void)state;
    for (k = 1; k <= 20; k++)
        for (b = 0; b < 8; b++) {
            double brg = b * 45.0 * D2R, d = 1000.0 * k;
            /* destination on the sphere by bearing and distance (closed form) */
            double dr = d / SKERRY_EARTH_RADIUS_M, la1 = lat0 * D2R;
            double la2 = asin(sin(la1) * cos(dr) + cos(la1) * sin(dr) * cos(brg));
            double lo2 = lon0 * D2R + atan2(sin(brg) * sin(dr) * cos(la1),
                                            cos(dr) - sin(la1) * sin(la2));
            skerry_point q;
            assert_int_equal(skerry_geo_to_ned(lat0, lon0, la2 / D2R, lo2 / D2R, &q),
                             SKERRY_OK);
            assert_true(fabs(hypot(q.north_m, q.east_m) - d) < 1e-3 * d);
            assert_true(fabs(hypot(q.north_m, q.east_m) -
                             haversine_m(lat0, lon0, la2 / D2R, lo2 / D2R)) < 1e-3 * d);
            /* the bearing of the projected point is the bearing asked for */
            assert_true(fabs(remainder(atan2(q.east_m, q.north_m) - brg, 2 * 3.14159265358979)) <
                        2e-3);
        }
    {   /* along the meridian north is exact: 1 degree = R pi / 180 */
        skerry_point q;
        assert_int_equal(skerry_geo_to_ned(lat0, lon0, lat0 + 1.0, lon0, &q), SKERRY_OK);
        assert_true(fabs(q.north_m - SKERRY_EARTH_RADIUS_M * D2R) < 1e-6);
        assert_true(q.east_m == 0.0);
    }
}

static void round_trip(void **state)
{
    const double lat0 = -33.9, lon0 = 151.2;
    int i;
    (void)state;
    for (i = 0; i < 100; i++) {
        double lat = lat0 + 0.01 * (i % 10) - 0.05, lon = lon0 - 0.013 * (i / 10) + 0.06;
        double la, lo;
        skerry_point q;
        assert_int_equal(skerry_geo_to_ned(lat0, lon0, lat, lon, &q), SKERRY_OK);
        assert_int_equal(skerry_geo_from_ned(lat0, lon0, q, &la, &lo), SKERRY_OK);
        assert_true(fabs(la - lat) < 1e-12 && fabs(lo - lon) < 1e-12);
    }
}

static void map_variants_use_the_origin(void **state)
{
    skerry_map_info mi = { 0 };
    skerry_point q, r;
    double la, lo;
    (void)state;
    assert_int_equal(skerry_map_geo_to_ned(&mi, 59.0, 5.7, &q), SKERRY_E_ARG);
    mi.has_origin = 1;
    mi.lat0_deg = 59.025;
    mi.lon0_deg = 5.7;
    assert_int_equal(skerry_map_geo_to_ned(&mi, 59.03, 5.71, &q), SKERRY_OK);
    assert_int_equal(skerry_geo_to_ned(59.025, 5.7, 59.03, 5.71, &r), SKERRY_OK);
    assert_true(q.north_m == r.north_m && q.east_m == r.east_m);
    assert_int_equal(skerry_map_geo_from_ned(&mi, q, &la, &lo), SKERRY_OK);
    assert_true(fabs(la - 59.03) < 1e-12 && fabs(lo - 5.71) < 1e-12);
    assert_int_equal(skerry_map_geo_from_ned(NULL, q, &la, &lo), SKERRY_E_ARG);
}

static void bad_arguments(void **state)
{
    skerry_point q = { 0, 0 };
    double la, lo;
    (void)state;
    assert_int_equal(skerry_geo_to_ned(38, -76, 91, -76, &q), SKERRY_E_ARG);
    assert_int_equal(skerry_geo_to_ned(38, -76, 38, -181, &q), SKERRY_E_ARG);
    assert_int_equal(skerry_geo_to_ned(38, -76, NAN, -76, &q), SKERRY_E_ARG);
    assert_int_equal(skerry_geo_to_ned(89.95, 0, 89.96, 0, &q), SKERRY_E_ARG);
    assert_int_equal(skerry_geo_to_ned(38, -76, 38, -76, NULL), SKERRY_E_ARG);
    q.east_m = INFINITY;
    assert_int_equal(skerry_geo_from_ned(38, -76, q, &la, &lo), SKERRY_E_ARG);
    q.east_m = 0;
    assert_int_equal(skerry_geo_from_ned(38, -76, q, NULL, &lo), SKERRY_E_ARG);
    assert_int_equal(skerry_geo_from_ned(38, 200, q, &la, &lo), SKERRY_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(distances_match_great_circle),
        cmocka_unit_test(round_trip),
        cmocka_unit_test(map_variants_use_the_origin),
        cmocka_unit_test(bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
