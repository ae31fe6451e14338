/* SPDX-License-Identifier: BSD-3-Clause */
/* Corpus replay through the public entry points: every file in tests/corpus/ goes
   through the same steps as the fuzz targets of tests/fuzz/ (a heap copy of exactly
   the file's bytes, so a read past the end shows under ASan and valgrind):

     *.map      skerry_load_map_text on a planner, then a steps=2 plan derived from
                the bytes (tests/fuzz/fuzz_common.h);
     *.geojson  geojson_load (tools/geojson.h), then sk_map_build on the description
                and skerry_set_map on a planner (which must agree), then the plan;
     *.vessel   skerry_vessel_parse, then a steps=2 plan with that vessel.

   tests/test_map_text.c replays the .map files through sk_map_parse_text +
   sk_map_build directly; this file adds the planner API, GeoJSON, vessels, the plan,
   the message contents and every truncation of every file.

   Naming (every file must follow it; an unknown extension or prefix fails the test):
     bad_*    must be rejected, with a non-empty message that names the source (and,
              for text maps, a line; for GeoJSON parse errors, the feature or -1);
     good_*   text maps that must load (test_map_text.c requires every good_* file to
              be a valid text map, whatever its extension);
     ok_*     GeoJSON documents and vessel files that must be accepted;
     fuzz_*   inputs found by the fuzzers: any status is fine, a crash is not. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <cmocka.h>
#include "skerry.h"
#include "skerry_stage.h"
#include "map.h"
#include "geojson.h"
#include "fuzz/fuzz_common.h"

typedef enum { K_MAP, K_GEOJSON, K_VESSEL } kind_t;
typedef enum { E_BAD, E_GOOD, E_ANY } expect_t;

typedef struct corpus_file {
    char name[256];
    char path[300];
    char *buf;          /* exactly len bytes (malloc) */
    size_t len;
} corpus_file;

#define MAX_FILES 512
static corpus_file files[MAX_FILES];
static int nfiles;
static int plans_run, plans_ok;   /* steps=2 plans of accepted inputs, and how many found a route */

static int name_cmp(const void *a, const void *b)
{
    return strcmp(((const corpus_file *)a)->name, ((const corpus_file *)b)->name);
}

static int ends_with(const char *s, const char *suf)
{
    size_t n = strlen(s), m = strlen(suf);
    return n >= m && strcmp(s + n - m, suf) == 0;
}

static int setup(void **state)
{
    DIR *dir = opendir("corpus");
    struct dirent *de;
    (void)state;
    if (!dir) return -1;
    nfiles = 0;
    while ((de = readdir(dir)) != NULL && nfiles < MAX_FILES) {
        corpus_file *f = &files[nfiles];
        FILE *fp;
        long n;
        if (de->d_name[0] == '.') continue;
        if (strlen(de->d_name) >= sizeof f->name) return -1;
        strcpy(f->name, de->d_name);
        snprintf(f->path, sizeof f->path, "corpus/%s", de->d_name);
        fp = fopen(f->path, "rb");
        if (!fp) return -1;
        if (fseek(fp, 0, SEEK_END) != 0 || (n = ftell(fp)) < 0 || fseek(fp, 0, SEEK_SET) != 0) {
            fclose(fp);
            return -1;
        }
        f->len = (size_t)n;
        f->buf = malloc(f->len ? f->len : 1);
        if (!f->buf || fread(f->buf, 1, f->len, fp) != f->len) { fclose(fp); return -1; }
        fclose(fp);
        nfiles++;
    }
    closedir(dir);
    qsort(files, (size_t)nfiles, sizeof files[0], name_cmp);
    return 0;
}

static int teardown(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < nfiles; i++) { free(files[i].buf); files[i].buf = NULL; }
    return 0;
}

static int kind_of(const char *name, kind_t *k)
{
    if (ends_with(name, ".map")) { *k = K_MAP; return 1; }
    if (ends_with(name, ".geojson")) { *k = K_GEOJSON; return 1; }
    if (ends_with(name, ".vessel")) { *k = K_VESSEL; return 1; }
    return 0;
}

static int expect_of(const char *name, kind_t k, expect_t *e)
{
    if (!strncmp(name, "bad_", 4)) { *e = E_BAD; return 1; }
    if (!strncmp(name, "good_", 5)) { *e = E_GOOD; return k == K_MAP; }
    if (!strncmp(name, "ok_", 3)) { *e = E_GOOD; return k != K_MAP; }
    if (!strncmp(name, "fuzz_", 5)) { *e = E_ANY; return 1; }
    return 0;
}

/* An error's message and source: non-empty, naming the source. */
static void check_error(const skerry_error *e, skerry_status st, const char *src)
{
    if (e->msg[0] == '\0' || !strstr(e->msg, src) || strcmp(e->source, src) != 0)
        print_error("%s: status %d, source '%s', message '%s'\n", src, (int)st, e->source,
                    e->msg);
    assert_true(e->msg[0] != '\0');
    assert_non_null(strstr(e->msg, src));
    assert_string_equal(e->source, src);
    assert_int_equal(e->status, st);
}

/* One text map through the planner API; returns the load status. */
static skerry_status replay_map(const char *buf, size_t len, const char *src, int plan)
{
    skerry_planner *p = fz_planner();
    skerry_error e;
    skerry_map_info mi;
    skerry_status st = skerry_load_map_text(p, buf, len, src, &e);
    if (st != SKERRY_OK) {
        assert_true(st == SKERRY_E_PARSE || st == SKERRY_E_MAP || st == SKERRY_E_CAPACITY
                    || st == SKERRY_E_NOMEM);
        check_error(&e, st, src);
        /* text parse errors always have a line; so do ring validation errors */
        if (st == SKERRY_E_PARSE || e.ring >= 0) assert_true(e.line >= 1);
        assert_int_equal(e.feature, -1);
        assert_int_equal(skerry_get_map_info(p, &mi), SKERRY_E_NOMAP);   /* no half map */
        return st;
    }
    assert_int_equal(skerry_get_map_info(p, &mi), SKERRY_OK);
    assert_true(mi.rings >= 1 && mi.vertices >= 3 * mi.rings);
    assert_true(mi.bmin.north_m < mi.bmax.north_m && mi.bmin.east_m < mi.bmax.east_m);
    if (plan) {
        plans_run++;
        if (fz_plan(p, fz_hash((const uint8_t *)buf, len), NULL) == SKERRY_OK) plans_ok++;
    }
    return st;
}

/* One GeoJSON document: geojson_load, sk_map_build and skerry_set_map. */
static skerry_status replay_geojson(const char *buf, size_t len, const char *src, int plan)
{
    static unsigned char pool[1 << 22];
    skerry_planner *p = fz_planner();
    geojson_map gm;
    skerry_error e, e2;
    skerry_status st, st2;
    sk_arena a;
    sk_map m;
    st = geojson_load(buf, len, src, NULL, &gm, &e);
    if (st != SKERRY_OK) {
        assert_int_equal(st, SKERRY_E_PARSE);
        check_error(&e, st, src);
        assert_true(e.feature >= -1);
        assert_null(gm.pts);
        assert_null(gm.rings);
        return st;
    }
    assert_true(gm.desc.nrings >= 1 && gm.desc.rings[0].kind == SKERRY_RING_BOUNDARY);
    assert_int_equal(gm.desc.nrings, 1 + gm.npolygons + gm.nholes);
    sk_arena_init(&a, pool, sizeof pool);
    st = sk_map_build(&m, &a, &gm.desc, &e);
    st2 = skerry_set_map(p, &gm.desc, &e2);
    if (st != SKERRY_OK) {
        check_error(&e, st, src);
        assert_true(e.feature >= 0 || e.ring <= 0);
    }
    /* the planner validates with the same code, unless a limit stops it first */
    if (st2 != SKERRY_E_CAPACITY) assert_int_equal(st2, st);
    if (st2 != SKERRY_OK) {
        check_error(&e2, st2, src);
    } else if (plan) {
        plans_run++;
        if (fz_plan(p, fz_hash((const uint8_t *)buf, len), NULL) == SKERRY_OK) plans_ok++;
    }
    geojson_free(&gm);
    return st2;
}

/* One vessel file: parse, then (accepted) a steps=2 plan with it on the island. */
static skerry_status replay_vessel(const char *buf, size_t len, const char *src, int plan)
{
    skerry_vessel_params v;
    skerry_error e;
    skerry_status st;
    memset(&v, 0x5a, sizeof v);
    st = skerry_vessel_parse(&v, buf, len, src, &e);
    if (st != SKERRY_OK) {
        assert_int_equal(st, SKERRY_E_PARSE);
        check_error(&e, st, src);
        assert_int_equal(((unsigned char *)&v)[0], 0x5a);   /* output untouched */
        return st;
    }
    assert_true(v.M[0] > 0 && v.M[4] > 0 && v.M[8] > 0);
    assert_true(v.length_m > 0 && v.beam_m > 0 && v.u_min_mps < v.u_max_mps);
    assert_non_null(memchr(v.name, '\0', sizeof v.name));
    if (plan) {
        plans_run++;
        if (fz_plan_island(fz_planner(), fz_hash((const uint8_t *)buf, len), &v) == SKERRY_OK)
            plans_ok++;
    }
    return st;
}

static skerry_status replay(kind_t k, const char *buf, size_t len, const char *src, int plan)
{
    switch (k) {
    case K_MAP: return replay_map(buf, len, src, plan);
    case K_GEOJSON: return replay_geojson(buf, len, src, plan);
    default: return replay_vessel(buf, len, src, plan);
    }
}

static void every_corpus_file_gives_its_expected_outcome(void **state)
{
    int i, count[3] = { 0, 0, 0 }, nbad = 0, ngood = 0;
    (void)state;
    assert_true(nfiles >= 30);
    for (i = 0; i < nfiles; i++) {
        const corpus_file *f = &files[i];
        kind_t k;
        expect_t x;
        skerry_status st;
        if (!kind_of(f->name, &k) || !expect_of(f->name, k, &x))
            fail_msg("%s: name does not follow the corpus naming (see tests/test_corpus.c)",
                     f->path);
        st = replay(k, f->buf, f->len, f->path, 1);
        if (x == E_BAD && st == SKERRY_OK) fail_msg("%s: accepted, expected an error", f->path);
        if (x == E_GOOD && st != SKERRY_OK) fail_msg("%s: rejected (status %d)", f->path, (int)st);
        count[k]++;
        nbad += x == E_BAD;
        ngood += x == E_GOOD;
    }
    /* each kind has good and bad files */
    assert_true(count[K_MAP] >= 10 && count[K_GEOJSON] >= 5 && count[K_VESSEL] >= 4);
    assert_true(nbad >= 20 && ngood >= 8);
    /* the accepted inputs really reach the planner, and some plans find a route */
    print_message("corpus: %d files, %d plans, %d found a route\n", nfiles, plans_run, plans_ok);
    assert_true(plans_run >= ngood);
    assert_true(plans_ok >= 3);
}

/* Every proper prefix of every file (a truncated download, a partial write): never
   a crash, and a prefix of a text map or GeoJSON file that ends inside a number or
   a JSON token is still just a status. Prefixes of bad files stay rejected unless
   the cut removes what made them bad, so only the absence of crashes and the
   message rules are checked here. */
static void every_truncation_of_every_file_is_handled(void **state)
{
    int i;
    long runs = 0;
    (void)state;
    for (i = 0; i < nfiles; i++) {
        const corpus_file *f = &files[i];
        kind_t k;
        size_t n;
        if (!kind_of(f->name, &k) || f->len > 8192) continue;
        for (n = 0; n < f->len; n++) {
            char *cut = malloc(n ? n : 1);   /* exactly n bytes: overreads show */
            assert_non_null(cut);
            memcpy(cut, f->buf, n);
            (void)replay(k, cut, n, f->path, 0);
            free(cut);
            runs++;
        }
    }
    assert_true(runs > 1000);
}

/* An empty text map and GeoJSON document are errors with a message. */
static void empty_inputs_are_errors(void **state)
{
    (void)state;
    assert_int_equal(replay_map("", 0, "empty.map", 0), SKERRY_E_PARSE);
    assert_int_equal(replay_geojson("", 0, "empty.geojson", 0), SKERRY_E_PARSE);
    assert_int_equal(replay_vessel("", 0, "empty.vessel", 0), SKERRY_E_PARSE);
}

/* Fuzz finding (tests/corpus/bad_tiny_coordinate.*): a nonzero coordinate below
   1e-60 m in magnitude is outside the domain where the exact predicates are exact
   (src/predicates.h). The map used to accept it, and the Delaunay triangulation of the
   roadmap then refused the generators placed on its edges: skerry_plan returned
   SKERRY_E_ARG for a valid map and valid settings. sk_map_build rejects it now, with
   the ring's line and the vertex; 0 and exactly 1e-60 stay legal. */
static void tiny_nonzero_coordinates_are_rejected_with_ring_and_vertex(void **state)
{
    static const char *const tiny[] = { "1e-61", "-1e-61", "4.9e-324", "9.99e-61" };
    static const char *const fine[] = { "0", "-0", "1e-60", "-1e-60", "1e-30" };
    char txt[256];
    skerry_error e;
    size_t i;
    skerry_planner *p = fz_planner();
    (void)state;
    for (i = 0; i < sizeof tiny / sizeof tiny[0]; i++) {
        int n = snprintf(txt, sizeof txt, "skerry-map 1\nboundary 4\n-100 -100\n100 -100\n101 100\n-100 100\n"
                         "land 3\n10 0\n20 %s\n10 2\n", tiny[i]);
        assert_int_equal(skerry_load_map_text(p, txt, (size_t)n, "tiny.map", &e), SKERRY_E_MAP);
        assert_int_equal(e.line, 7);
        assert_int_equal(e.ring, 1);
        assert_int_equal(e.vertex, 1);
        assert_non_null(strstr(e.msg, "tiny.map: line 7"));
        assert_non_null(strstr(e.msg, "vertex 1 has a nonzero coordinate below 1e-60 m"));
    }
    for (i = 0; i < sizeof fine / sizeof fine[0]; i++) {
        int n = snprintf(txt, sizeof txt, "skerry-map 1\nboundary 4\n-100 -100\n100 -100\n101 100\n-100 100\n"
                         "land 3\n10 0\n20 %s\n10 2\n", fine[i]);
        if (skerry_load_map_text(p, txt, (size_t)n, "fine.map", &e) != SKERRY_OK)
            fail_msg("%s: %s", fine[i], e.msg);
    }
    /* small but legal coordinates (the 1e-30 map, loaded last) plan normally */
    {
        skerry_settings s;
        skerry_pose a, g;
        skerry_result r;
        skerry_info in;
        skerry_settings_default(&s);
        s.steps = 2;
        s.dd_m = 2.148;
        s.clearance_m = 1.0;
        memset(&a, 0, sizeof a);
        memset(&g, 0, sizeof g);
        a.north_m = 39.2; a.east_m = 21.5;
        g.north_m = 77.1; g.east_m = 39.9;
        assert_int_equal(skerry_plan(p, &a, &g, &s, &r, &in), SKERRY_OK);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_corpus_file_gives_its_expected_outcome),
        cmocka_unit_test(every_truncation_of_every_file_is_handled),
        cmocka_unit_test(empty_inputs_are_errors),
        cmocka_unit_test(tiny_nonzero_coordinates_are_rejected_with_ring_and_vertex),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
