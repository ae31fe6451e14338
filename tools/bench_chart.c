/* SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 200809L
/* bench_chart: the chart reader (tools/chart.c, GDAL/OGR).
 *
 * 1. US4MD81M (NOAA ENC, ../shared/charts or $SKERRY_CHARTS_DIR; skipped when absent)
 *    for a 2.0 m draft and 0.5 m under-keel clearance: OGR read + reprojection, the
 *    GEOS build (grow, merge, clip), skerry_set_map on the result, vertex counts before
 *    and after; median of 3 runs, wall and CPU. Then chart_find_passage (the deepest
 *    way through the depth areas, tools/chart_passage.c) between scenario s00's ends.
 * 2. Reading the bundled GeoJSON maps: our reader (tools/geojson.c, cJSON) against
 *    GDAL's (chart_load), interleaved A, B, A, B (7 pairs), median wall time of each and
 *    the ratio; the two descs compared (same vertex and ring counts).
 * Run from the project root (make bench). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "skerry.h"
#include "chart.h"
#include "geojson.h"
#include "bench_util.h"

static int find_chart(char *path, size_t cap)
{
    const char *c[3];
    int i;
    c[0] = getenv("SKERRY_CHARTS_DIR");
    c[1] = "../shared/charts";
    c[2] = "../../shared/charts";
    for (i = 0; i < 3; i++) {
        if (!c[i]) continue;
        snprintf(path, cap, "%s/US4MD81M/US4MD81M.000", c[i]);
        if (access(path, R_OK) == 0) return 1;
    }
    return 0;
}

static double set_map_ms(const skerry_map_desc *d)
{
    skerry_limits lim;
    skerry_planner *p;
    skerry_error e;
    void *buf;
    size_t sz;
    double t0, t;
    skerry_limits_default(&lim);
    if (lim.max_map_vertices < d->npts + 16) lim.max_map_vertices = d->npts + 16;
    if (lim.max_map_rings < d->nrings + 4) lim.max_map_rings = d->nrings + 4;
    sz = skerry_memsize(&lim);
    buf = malloc(sz);
    if (!buf || skerry_create(&lim, buf, sz, NULL, &p) != SKERRY_OK) {
        free(buf);
        return -1.0;
    }
    t0 = bench_now_ms();
    if (skerry_set_map(p, d, &e) != SKERRY_OK) {
        fprintf(stderr, "bench_chart: %s\n", e.msg);
        free(buf);
        return -1.0;
    }
    t = bench_now_ms() - t0;
    free(buf);
    return t;
}

int main(void)
{
    char path[1200], err[512];
    static const char *const maps[] = { "maps/stavanger_north_osm_clean.geojson",
                                        "maps/froya_skerries_osm_clean.geojson",
                                        "maps/stockholm_vaxholm_osm_clean.geojson" };
    size_t mi;
    int k, rc = 0;

    printf("bench_chart: chart reading through GDAL/OGR (tools/chart.c)\n\n");
    if (!find_chart(path, sizeof path)) {
        printf("US4MD81M: SKIP (not in $SKERRY_CHARTS_DIR, ../shared/charts or "
               "../../shared/charts)\n");
    } else {
        double rd[3], bd[3], wall[3], cpu[3], sm[3];
        chart_map m;
        chart_options o;
        chart_options_default(&o);
        o.draft_m = 2.0;
        o.under_keel_m = 0.5;
        memset(&m, 0, sizeof m);
        for (k = 0; k < 3; k++) {
            double w0 = bench_now_ms(), c0 = bench_cpu_ms();
            if (k) chart_free(&m);
            if (chart_load(path, &o, &m, err, sizeof err) != 0) {
                printf("US4MD81M: FAILED: %s\n", err);
                return 1;
            }
            wall[k] = bench_now_ms() - w0;
            cpu[k] = bench_cpu_ms() - c0;
            rd[k] = m.read_ms;
            bd[k] = m.build_ms;
            sm[k] = set_map_ms(&m.desc);
            if (sm[k] < 0) rc = 1;
        }
        printf("US4MD81M, draft 2.0 m + under-keel 0.5 m (no-go below %.2f m), median of 3:\n",
               m.safety_depth_m);
        printf("  OGR read + reprojection   %8.1f ms wall\n", bench_median(rd, 3));
        printf("  GEOS grow/merge/clip      %8.1f ms wall\n", bench_median(bd, 3));
        printf("  chart_load total          %8.1f ms wall, %8.1f ms CPU\n",
               bench_median(wall, 3), bench_median(cpu, 3));
        printf("  skerry_set_map            %8.1f ms wall\n", bench_median(sm, 3));
        printf("  no-go vertices as read    %8ld\n", m.raw_nogo_vertices);
        printf("  map: boundary %d vertices; %d land polygons, %d holes, %d land vertices; "
               "%d holes < %.0f m^2 filled, %d land polygons < %.0f m^2\n",
               m.boundary_vertices, m.npolygons, m.nholes, m.nland_vertices, m.slivers[0],
               CHART_MIN_HOLE_M2, m.slivers[1], CHART_MIN_HOLE_M2);
        {   /* the deepest way (why a route is blocked): scenario s00's ends */
            skerry_point a, b;
            chart_passage pg;
            double pw[3], pc[3];
            skerry_geo_to_ned(m.desc.lat0_deg, m.desc.lon0_deg, 38.68288, -76.400192, &a);
            skerry_geo_to_ned(m.desc.lat0_deg, m.desc.lon0_deg, 38.835572, -76.319448, &b);
            for (k = 0; k < 3; k++) {
                double w0 = bench_now_ms(), c0 = bench_cpu_ms();
                if (chart_find_passage(&m, a, b, &pg) != 0) rc = 1;
                pw[k] = bench_now_ms() - w0;
                pc[k] = bench_cpu_ms() - c0;
            }
            printf("  chart_find_passage (s00)  %8.1f ms wall, %8.1f ms CPU; grid %.0f m, "
                   "deepest way %.1f m\n", bench_median(pw, 3), bench_median(pc, 3),
                   pg.cell_m, pg.depth_m);
        }
        chart_free(&m);
    }

    printf("\nGeoJSON maps: built-in reader (cJSON) vs GDAL, interleaved, 7 pairs, median wall:\n");
    printf("  %-42s %9s %9s %7s %s\n", "map", "builtin", "gdal", "ratio", "same counts");
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++) {
        double a[7], b[7];
        int same = 1;
        for (k = 0; k < 7; k++) {
            geojson_map g;
            geojson_options go;
            chart_map c;
            chart_options co;
            skerry_error e;
            double t0;
            t0 = bench_now_ms();
            if (geojson_load_file(maps[mi], NULL, &g, &e) != SKERRY_OK) {
                printf("  %s: builtin FAILED: %s\n", maps[mi], e.msg);
                return 1;
            }
            a[k] = bench_now_ms() - t0;
            chart_options_default(&co);
            co.has_origin = 1;   /* the same origin as the file's metadata */
            co.lat0_deg = g.desc.lat0_deg;
            co.lon0_deg = g.desc.lon0_deg;
            memset(&go, 0, sizeof go);
            t0 = bench_now_ms();
            if (chart_load(maps[mi], &co, &c, err, sizeof err) != 0) {
                printf("  %s: gdal FAILED: %s\n", maps[mi], err);
                geojson_free(&g);
                return 1;
            }
            b[k] = bench_now_ms() - t0;
            if (c.desc.npts != g.desc.npts || c.desc.nrings != g.desc.nrings) same = 0;
            chart_free(&c);
            geojson_free(&g);
        }
        {
            double ma = bench_median(a, 7), mb = bench_median(b, 7);
            printf("  %-42s %7.1f ms %7.1f ms %6.2fx %s\n", maps[mi], ma, mb, mb / ma,
                   same ? "yes" : "no");
        }
    }
    return rc;
}
