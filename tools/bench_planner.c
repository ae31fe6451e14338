/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_planner: the whole pipeline through the public API on the bundled maps, and
   the memory the planner really uses against skerry_memsize().

   For each clean map: the map region (bytes per vertex), then every scenario of
   maps/scenarios.json with the default settings (status, Ipopt iterations, energy,
   per-step times, pool high-water and plan work per shooting interval); for
   Stavanger also the 50 m grid (steps 1-2) and the Voronoi roadmap alone. The
   headline scenario is run 3 times (best and median total time). Run from the
   project root (make bench). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trajcheck.h"
#include "skerry.h"
#include "skerry_port.h"
#include "planner_int.h"
#include "geojson.h"
#include "scenarios.h"

#define MAX_SCEN 64

typedef struct run_t { skerry_status st; skerry_info info; int n_rm, n_ref; } run_t;

static run_t plan_one(skerry_planner *p, const scen_t *sc, const skerry_settings *s)
{
    skerry_pose a, g;
    skerry_result r;
    run_t o;
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = sc->start_north_m; a.east_m = sc->start_east_m;
    a.psi_rad = sc->start_heading_deg * 3.14159265358979323846 / 180.0;
    g.north_m = sc->goal_north_m; g.east_m = sc->goal_east_m;
    o.st = skerry_plan(p, &a, &g, s, &r, &o.info);
    trajcheck_or_exit("bench_planner", &r, &a, s->vessel ? s->vessel->params : NULL);
    o.n_rm = r.n_roadmap_path;
    o.n_ref = r.n_refined_path;
    return o;
}

static int bench_map(const char *file, const skerry_limits *lim)
{
    static char names[MAX_SCEN][64];
    skerry_port port;
    skerry_planner *p;
    skerry_error err;
    skerry_settings s;
    geojson_map gm;
    geojson_options go;
    scen_t sc;
    char emsg[256];
    int count = 0, i, ok = 0, nrun = 0;
    size_t need = skerry_memsize(lim), hmax = 0;
    double wmax = 0.0;
    void *buf = malloc(need);
    if (!buf) { fprintf(stderr, "bench_planner: out of memory\n"); return 1; }
    skerry_port_posix(&port, SKERRY_LOG_ERROR);
    if (skerry_create(lim, buf, need, &port, &p) != SKERRY_OK) { free(buf); return 1; }
    if (scen_list("maps/scenarios.json", file, names, MAX_SCEN, &count, emsg, sizeof emsg) != 0 ||
        scen_find("maps/scenarios.json", file, names[0], &sc, emsg, sizeof emsg) != 0) {
        fprintf(stderr, "bench_planner: %s\n", emsg);
        free(buf);
        return 1;
    }
    memset(&go, 0, sizeof go);
    go.has_origin = sc.has_origin; go.lat0_deg = sc.lat0_deg; go.lon0_deg = sc.lon0_deg;
    if (geojson_load_file(file, &go, &gm, &err) != SKERRY_OK ||
        skerry_set_map(p, &gm.desc, &err) != SKERRY_OK) {
        fprintf(stderr, "bench_planner: %s\n", err.msg);
        free(buf);
        return 1;
    }
    printf("\n%s: %d vertices, %d rings; map region %lu B (%.1f B/vertex)\n", file,
           gm.desc.npts, gm.desc.nrings, (unsigned long)p->map_mark,
           (double)p->map_mark / (double)gm.desc.npts);
    printf("%-8s %-3s %6s %6s %5s %4s %8s %8s %8s %8s %8s %9s %7s\n", "scenario", "st",
           "nodes", "gens", "N", "it", "E_J", "rm_ms", "ocp_ms", "cb_ms", "tot_ms",
           "hw_B", "B/int");
    skerry_settings_default(&s);
    s.budget_s = 30.0;
    if (count > MAX_SCEN) count = MAX_SCEN;
    for (i = 0; i < count; i++) {
        run_t o;
        size_t work;
        double per;
        if (scen_find("maps/scenarios.json", file, names[i], &sc, emsg, sizeof emsg) != 0) continue;
        o = plan_one(p, &sc, &s);
        work = o.info.memory_bytes - sizeof(skerry_planner) - p->map_mark;
        per = o.info.intervals > 0 ? (double)work / o.info.intervals : 0.0;
        printf("%-8s %-3d %6d %6d %5d %4d %8.3g %8.1f %8.1f %8.1f %8.1f %9lu %7.0f\n", names[i],
               (int)o.st, o.info.roadmap_nodes, o.info.generators, o.info.intervals,
               o.info.iterations, o.info.energy_J, o.info.roadmap_ms, o.info.ocp_ms,
               o.info.callback_ms, o.info.total_ms, (unsigned long)o.info.memory_bytes, per);
        nrun++;
        if (o.st == SKERRY_OK) ok++;
        if (o.info.memory_bytes > hmax) hmax = o.info.memory_bytes;
        if (per > wmax) wmax = per;
    }
    printf("%s: %d/%d OK; max high-water %lu B (memsize of the limits %lu B); max plan work "
           "per interval %.0f B\n", file, ok, nrun, (unsigned long)hmax, (unsigned long)need, wmax);
    if (strstr(file, "stavanger")) {
        double t[3], tmp;
        int k, j;
        run_t o;
        scen_find("maps/scenarios.json", file, "paper", &sc, emsg, sizeof emsg);
        for (k = 0; k < 3; k++) { o = plan_one(p, &sc, &s); t[k] = o.info.total_ms; }
        for (k = 0; k < 3; k++)
            for (j = k + 1; j < 3; j++) if (t[j] < t[k]) { tmp = t[k]; t[k] = t[j]; t[j] = tmp; }
        printf("paper, whole pipeline x3: best %.1f ms, median %.1f ms; status %d, %d iterations, "
               "energy %.4g J, high-water %lu B\n", t[0], t[1], (int)o.st, o.info.iterations,
               o.info.energy_J, (unsigned long)o.info.memory_bytes);
        s.steps = 1;
        o = plan_one(p, &sc, &s);
        printf("paper, Voronoi 100 m, step 1 only: %d nodes, %d generators, %.1f ms, high-water %lu B\n",
               o.info.roadmap_nodes, o.info.generators, o.info.roadmap_ms,
               (unsigned long)o.info.memory_bytes);
        s.steps = 2; s.roadmap = SKERRY_ROADMAP_GRID; s.dd_m = 50.0;
        o = plan_one(p, &sc, &s);
        printf("paper, grid 50 m, steps 1-2: status %d, %d nodes, step 1 %.1f ms, step 2 %.1f ms, "
               "refined %.1f m, high-water %lu B (%.0f B/node of plan work)\n", (int)o.st,
               o.info.roadmap_nodes, o.info.roadmap_ms, o.info.refine_ms, o.info.refined_length_m,
               (unsigned long)o.info.memory_bytes,
               (double)(o.info.memory_bytes - sizeof(skerry_planner) - p->map_mark) /
                   (o.info.roadmap_nodes > 0 ? o.info.roadmap_nodes : 1));
    }
    geojson_free(&gm);
    free(buf);
    return 0;
}

int main(void)
{
    static const char *const maps[] = {
        "maps/stavanger_north_osm_clean.geojson",
        "maps/stockholm_vaxholm_osm_clean.geojson",
        "maps/froya_skerries_osm_clean.geojson",
        "maps/froya_skerries_osm.geojson",
    };
    skerry_limits lim;
    int i, bad = 0;
    skerry_limits_default(&lim);
    printf("bench_planner: default limits, skerry_memsize = %lu B; sizeof(skerry_planner) = %lu B\n",
           (unsigned long)skerry_memsize(&lim), (unsigned long)sizeof(skerry_planner));
    for (i = 0; i < (int)(sizeof maps / sizeof maps[0]); i++) bad |= bench_map(maps[i], &lim);
    return bad;
}
