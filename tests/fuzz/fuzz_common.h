/* SPDX-License-Identifier: BSD-3-Clause */
/* Shared by the libFuzzer targets in tests/fuzz/ (and by tests/test_corpus.c, which
   replays the corpus through the same steps): a planner in a heap buffer with small
   limits, and a steps=2 plan whose start, goal and settings are derived from the input
   bytes, so that every input is one deterministic run.

   Each harness is a plain C99 translation unit; libFuzzer supplies main() when the
   target is linked with -fsanitize=fuzzer (see tests/fuzz/fuzz.mk). */
#ifndef SKERRY_FUZZ_COMMON_H
#define SKERRY_FUZZ_COMMON_H
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "skerry.h"
#include "skerry_stage.h"

#if defined(__GNUC__)
#define FZ_UNUSED __attribute__((unused))
#else
#define FZ_UNUSED
#endif

/* Small limits: the inputs are small (libFuzzer -max_len 4096 by default), and a map
   that needs more gets SKERRY_E_CAPACITY, which is one of the paths under test. */
FZ_UNUSED static void fz_limits(skerry_limits *lim)
{
    memset(lim, 0, sizeof *lim);
    lim->max_map_vertices = 1024;
    lim->max_map_rings = 128;
    lim->max_generators = 2048;
    lim->max_nodes = 4096;
    lim->max_path = 512;
    lim->max_intervals = 0;      /* steps 1-2 only */
}

/* One planner for the whole process (created on first use, never freed). */
static skerry_planner *fz_planner(void)
{
    static skerry_planner *p;
    static unsigned char *buf;
    if (!p) {
        skerry_limits lim;
        size_t n;
        fz_limits(&lim);
        n = skerry_memsize(&lim);
        buf = (unsigned char *)malloc(n);
        if (!buf || skerry_create(&lim, buf, n, NULL, &p) != SKERRY_OK) abort();
    }
    return p;
}

/* FNV-1a of the input, then xorshift64: the plan's choices depend on every byte. */
FZ_UNUSED static uint64_t fz_hash(const uint8_t *data, size_t size)
{
    uint64_t h = 1469598103934665603ull;
    size_t i;
    for (i = 0; i < size; i++) { h ^= data[i]; h *= 1099511628211ull; }
    return h ? h : 1;
}
FZ_UNUSED static uint64_t fz_next(uint64_t *s)
{
    *s ^= *s << 13; *s ^= *s >> 7; *s ^= *s << 17;
    return *s;
}
/* uniform in [0, 1) */
FZ_UNUSED static double fz_unit(uint64_t *s) { return (double)(fz_next(s) >> 11) / 9007199254740992.0; }

/* A steps=2 plan on the planner's loaded map. Start and goal: the first of up to 16
   pseudo-random points in the boundary box that are free (else the last one tried,
   which exercises SKERRY_E_START/GOAL). Roadmap kind, spacing and clearance also
   come from the hash, scaled to the map. vessel may be NULL (Telemetron). Every
   return status is acceptable; the harness only cares that nothing crashes and that
   the result is consistent with the status. Returns the status. */
FZ_UNUSED static skerry_status fz_plan(skerry_planner *p, uint64_t seed,
                             const skerry_vessel_params *vessel)
{
    skerry_map_info mi;
    skerry_settings s;
    skerry_pose a, g;
    skerry_result res;
    skerry_info info;
    skerry_vessel v;
    double ext, dn, de;
    int i;
    skerry_status st;
    if (skerry_get_map_info(p, &mi) != SKERRY_OK) return SKERRY_E_NOMAP;
    dn = mi.bmax.north_m - mi.bmin.north_m;
    de = mi.bmax.east_m - mi.bmin.east_m;
    ext = dn > de ? dn : de;
    skerry_settings_default(&s);
    s.steps = 2;
    s.roadmap = (fz_next(&seed) & 1) ? SKERRY_ROADMAP_GRID : SKERRY_ROADMAP_VORONOI;
    /* scaled to the map, inside the range skerry_plan accepts (1 m .. 100 km spacing,
       at most 10 km clearance: outside it is SKERRY_E_ARG, tested elsewhere) */
    s.dd_m = ext / (4.0 + 60.0 * fz_unit(&seed));
    if (!(s.dd_m >= 1.0)) s.dd_m = 1.0;
    if (s.dd_m > 1.0e5) s.dd_m = 1.0e5;
    s.clearance_m = ext * 0.05 * fz_unit(&seed);
    if (!(s.clearance_m <= 1.0e4)) s.clearance_m = 1.0e4;
    s.budget_s = 0;
    if (vessel) { v.params = vessel; s.vessel = &v; }
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    for (i = 0; i < 16; i++) {
        a.north_m = mi.bmin.north_m + dn * fz_unit(&seed);
        a.east_m = mi.bmin.east_m + de * fz_unit(&seed);
        if (skerry_point_is_free(p, (skerry_point){ a.north_m, a.east_m }, s.clearance_m))
            break;
    }
    a.psi_rad = 6.283185307179586 * fz_unit(&seed) - 3.141592653589793;
    for (i = 0; i < 16; i++) {
        g.north_m = mi.bmin.north_m + dn * fz_unit(&seed);
        g.east_m = mi.bmin.east_m + de * fz_unit(&seed);
        if (skerry_point_is_free(p, (skerry_point){ g.north_m, g.east_m }, s.clearance_m))
            break;
    }
    memset(&res, 0, sizeof res);
    st = skerry_plan(p, &a, &g, &s, &res, &info);
#ifdef FZ_REPORT
    FZ_REPORT(p, &s, &a, &g, st, &info);   /* debugging hook of a replay driver */
#endif
    if (info.status != st) abort();
#ifdef FZ_STRICT
    /* Open findings, checked only in strict builds (make fuzz FUZZ_STRICT=1) until
       they are fixed, so that ordinary runs can look for other bugs:
       - settings are valid and the poses finite, so an argument error from inside
         the pipeline is a bug (tests/corpus/fuzz_generator_below_predicate_domain.map);
       - the pool is skerry_memsize(limits), so within the limits it must suffice
         (tests/corpus/fuzz_long_route_steps2_nomem.map). */
    if (st == SKERRY_E_ARG || st == SKERRY_E_NOMEM) abort();
#endif
    if (st == SKERRY_OK) {
        /* a successful steps=2 plan has a path from start to goal */
        if (res.n_roadmap_path < 2 || res.n_refined_path < 2 || !res.refined_path) abort();
        for (i = 0; i < res.n_refined_path; i++) {
            double x = res.refined_path[i].north_m, y = res.refined_path[i].east_m;
            if (!(x == x) || !(y == y)) abort();     /* NaN in a returned path */
        }
    } else if (res.n_trajectory != 0) {
        abort();                                     /* partial result on an error */
    }
    {   /* the roadmap of the call is readable whatever the outcome */
        const skerry_point *nodes; const int *edges; int nn, ne;
        if (skerry_get_roadmap(p, &nodes, &nn, &edges, &ne) != SKERRY_OK) abort();
        for (i = 0; i < 2 * ne; i++) if (edges[i] < 0 || edges[i] >= nn) abort();
    }
#ifdef FZ_STRICT
    if (st == SKERRY_OK) {
        /* the same request in a pool of exactly skerry_memsize_for, by a planner of
           the fitted limits: no SKERRY_E_NOMEM, the same answer */
        double L = info.refined_length_m;
        skerry_limits fl;
        size_t bytes = 0;
        skerry_map_desc md;
        skerry_planner *fp = NULL;
        unsigned char *fb;
        skerry_error err;
        skerry_status fs;
        if (skerry_memsize_for(p, &a, &g, &s, &fl, &bytes) != SKERRY_OK || bytes == 0) abort();
        fb = (unsigned char *)malloc(bytes);
        if (!fb || skerry_create(&fl, fb, bytes, NULL, &fp) != SKERRY_OK) abort();
        if (skerry_get_map(p, &md) != SKERRY_OK) abort();
        fs = skerry_set_map(fp, &md, &err);
        if (fs == SKERRY_E_NOMEM) abort();
        if (fs == SKERRY_OK) {
            fs = skerry_plan(fp, &a, &g, &s, &res, &info);
            if (fs != SKERRY_OK || info.refined_length_m != L) abort();
        }
        free(fb);
    }
#endif
    return st;
}

/* The vessel target's plan: the island map (a 2 km square with a 400 m island) is
   loaded, then a steps=2 plan between fixed ends around it with the given vessel
   (its hull sets the start/goal clearance, the warm start integrates its model); the
   hash picks roadmap kind and spacing. Returns the plan status. */
FZ_UNUSED static skerry_status fz_plan_island(skerry_planner *p, uint64_t seed,
                                              const skerry_vessel_params *vessel)
{
    static const char island_map[] =
        "skerry-map 1\n"
        "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
        "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n";
    skerry_settings s;
    skerry_vessel vs;
    skerry_pose a, g;
    skerry_result res;
    skerry_info info;
    skerry_error err;
    skerry_status st;
    int i;
    if (skerry_load_map_text(p, island_map, sizeof island_map - 1, "island", &err)
        != SKERRY_OK) abort();
    skerry_settings_default(&s);
    s.steps = 2;
    s.roadmap = (fz_next(&seed) & 1) ? SKERRY_ROADMAP_GRID : SKERRY_ROADMAP_VORONOI;
    s.dd_m = 50.0 + 100.0 * fz_unit(&seed);
    s.budget_s = 0;
    vs.params = vessel;
    s.vessel = &vs;
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = 200; a.east_m = 200; a.psi_rad = 0.5;
    g.north_m = 1800; g.east_m = 1800;
    memset(&res, 0, sizeof res);
    st = skerry_plan(p, &a, &g, &s, &res, &info);
    if (info.status != st) abort();
#ifdef FZ_STRICT
    /* the parser accepted the vessel, so the planner must not reject it as an
       argument (open: tests/corpus/fuzz_vessel_no_reverse_thrust.vessel) */
    if (st == SKERRY_E_ARG) abort();
#endif
    if (st == SKERRY_OK) {
        if (res.n_refined_path < 2 || res.n_warmstart < 2) abort();
        for (i = 0; i < res.n_warmstart; i++) {
            const skerry_sample *w = &res.warmstart[i];
            if (!(w->t_s == w->t_s) || !(w->north_m == w->north_m)
                || !(w->east_m == w->east_m) || !(w->psi_rad == w->psi_rad)) abort();
        }
    } else if (res.n_trajectory != 0) {
        abort();
    }
    return st;
}

/* An error must carry a non-empty message naming the source. */
FZ_UNUSED static void fz_check_error(const skerry_error *e, const char *source)
{
    if (e->msg[0] == '\0') abort();
    if (!strstr(e->msg, source)) abort();
}

#endif
