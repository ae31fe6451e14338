/* SPDX-License-Identifier: BSD-3-Clause */
/* skerry map text parser: a good file (comments, blank lines, CRLF, no NUL
   terminator), each bad case with its message and line, validation errors naming the
   ring's line, OOM loop, and replay of every file in tests/corpus/. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <cmocka.h>
#include "map.h"

static unsigned char pool[1 << 22];

static skerry_status parse(const char *txt, size_t len, skerry_map_desc *d, skerry_error *e,
                           sk_arena *a)
{
    sk_arena_init(a, pool, sizeof pool);
    return sk_map_parse_text(a, txt, len, "t.map", d, e);
}

static const char GOOD[] =
    "# a test map\r\n"
    "skerry-map 1   # header\r\n"
    "\n"
    "origin 59.025 5.7\n"
    "boundary 4\n"
    "  -100 -100\n"
    "100 -100\n"
    "\t100 100  # trailing comment\n"
    "-100 100\n"
    "land 3\n"
    "0 0\n"
    "10 0\n"
    "0 1e1\n"
    "land 4\n"
    "20 20\n"
    "60 20\n"
    "60 60\n"
    "20 60\n"
    "hole 3\n"
    "30 30\n"
    "30 40\n"
    "+40.5 30\n";

static void good_file_is_read_exactly(void **state)
{
    skerry_map_desc d;
    skerry_error e;
    sk_arena a;
    sk_map m;
    char *copy;
    (void)state;
    /* not NUL terminated: copied into a buffer followed by garbage */
    copy = malloc(sizeof GOOD + 16);
    memcpy(copy, GOOD, sizeof GOOD - 1);
    memcpy(copy + sizeof GOOD - 1, "99 99\nland x\n!!", 16);
    assert_int_equal(parse(copy, sizeof GOOD - 1, &d, &e, &a), SKERRY_OK);
    free(copy);
    assert_int_equal(d.nrings, 4);
    assert_int_equal(d.npts, 14);
    assert_int_equal(d.has_origin, 1);
    assert_true(d.lat0_deg == 59.025 && d.lon0_deg == 5.7);
    assert_string_equal(d.source, "t.map");
    assert_int_equal(d.rings[0].kind, SKERRY_RING_BOUNDARY);
    assert_int_equal(d.rings[0].source_line, 5);
    assert_int_equal(d.rings[1].kind, SKERRY_RING_LAND);
    assert_int_equal(d.rings[1].source_line, 10);
    assert_int_equal(d.rings[1].first, 4);
    assert_int_equal(d.rings[1].count, 3);
    assert_int_equal(d.rings[3].kind, SKERRY_RING_HOLE);
    assert_int_equal(d.rings[3].source_line, 19);
    assert_int_equal(d.rings[3].source_feature, -1);
    assert_true(d.pts[0].north_m == -100 && d.pts[0].east_m == -100);
    assert_true(d.pts[6].north_m == 0 && d.pts[6].east_m == 10);
    assert_true(d.pts[13].north_m == 40.5 && d.pts[13].east_m == 30);
    /* everything lives in the arena */
    assert_true((unsigned char *)d.pts >= pool && (unsigned char *)d.pts < pool + sizeof pool);
    assert_int_equal(sk_map_build(&m, &a, &d, &e), SKERRY_OK);
    assert_int_equal(m.npoly, 2);
    assert_int_equal(m.nholes, 1);
    assert_int_equal(sk_map_in_water(&m, sk_v2(50, 50)), 0);
    assert_int_equal(sk_map_in_water(&m, sk_v2(33, 34)), 1);
}

typedef struct bad_case {
    const char *text;
    int line;
    const char *needle;
    skerry_status status;
} bad_case;

static void each_bad_input_names_its_line_and_reason(void **state)
{
    static const bad_case cases[] = {
        {"", 1, "missing header: the text ends before", SKERRY_E_PARSE},
        {"# only a comment\n\n", 2, "missing header", SKERRY_E_PARSE},
        {"boundary 3\n", 1, "missing header: the first line must be 'skerry-map 1', found 'boundary'", SKERRY_E_PARSE},
        {"skerry-map 2\n", 1, "unsupported format version '2'", SKERRY_E_PARSE},
        {"skerry-map\n", 1, "unsupported format version", SKERRY_E_PARSE},
        {"skerry-map 1 x\n", 1, "unexpected text 'x' after the header", SKERRY_E_PARSE},
        {"skerry-map 1\nisland 3\n", 2, "unknown keyword 'island'", SKERRY_E_PARSE},
        {"skerry-map 1\nland\n", 2, "missing vertex count after 'land'", SKERRY_E_PARSE},
        {"skerry-map 1\nland x\n", 2, "bad vertex count 'x'", SKERRY_E_PARSE},
        {"skerry-map 1\nland -3\n", 2, "bad vertex count '-3'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3 4\n", 2, "unexpected text '4' after the vertex count", SKERRY_E_PARSE},
        {"skerry-map 1\nland 9999999999\n", 2, "bad vertex count", SKERRY_E_PARSE},
        {"skerry-map 1\nboundary 3\n0 0\n1 0\n", 4, "too few vertices: 'boundary' at line 2 declares 3 but the text ends after 2", SKERRY_E_PARSE},
        {"skerry-map 1\nland 4\n0 0\n1 0\n1 1\nland 3\n", 6, "too few vertices: 'land' at line 2 declares 4 but only 3 follow before 'land'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1 0\n1 1\n2 2\n", 6, "too many vertices: 'land' at line 2 declares 3", SKERRY_E_PARSE},
        {"skerry-map 1\n0 0\n", 2, "a vertex line before any ring", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1.2.3 0\n", 4, "bad number '1.2.3'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1 0x10\n", 4, "bad number '0x10'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1 nan\n", 4, "non-finite number 'nan'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n-Inf 1\n", 4, "non-finite number '-Inf'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1e999 1\n", 4, "non-finite number (overflow) '1e999'", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n2e7 1\n", 4, "absurd coordinate", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1\n", 4, "a vertex line needs two numbers", SKERRY_E_PARSE},
        {"skerry-map 1\nland 3\n0 0\n1 2 3\n", 4, "unexpected text '3' after the vertex", SKERRY_E_PARSE},
        {"skerry-map 1\nboundary 0\nboundary 0\n", 3, "a second boundary", SKERRY_E_PARSE},
        {"skerry-map 1\nhole 3\n", 2, "a hole before any land ring", SKERRY_E_PARSE},
        {"skerry-map 1\norigin 59 5\norigin 59 5\n", 3, "a second 'origin' line", SKERRY_E_PARSE},
        {"skerry-map 1\norigin 91 5\n", 2, "origin latitude out of range", SKERRY_E_PARSE},
        {"skerry-map 1\norigin 59 181\n", 2, "origin longitude out of range", SKERRY_E_PARSE},
        {"skerry-map 1\norigin 59\n", 2, "the origin line must be 'origin LAT LON'", SKERRY_E_PARSE},
        {"skerry-map 1\n\nland 3\n0 0\0\n", 4, "NUL byte", SKERRY_E_PARSE},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        skerry_map_desc d;
        skerry_error e;
        sk_arena a;
        size_t len = strlen(cases[i].text);
        skerry_status st;
        if (strstr(cases[i].needle, "NUL")) len = 26;
        st = parse(cases[i].text, len, &d, &e, &a);
        if (st != cases[i].status || e.line != cases[i].line || !strstr(e.msg, cases[i].needle))
            print_error("case %d: status %d line %d msg: %s\n", (int)i, st, e.line, e.msg);
        assert_int_equal(st, cases[i].status);
        assert_int_equal(e.line, cases[i].line);
        assert_non_null(strstr(e.msg, cases[i].needle));
        assert_true(strncmp(e.msg, "t.map: line ", 12) == 0);
        assert_int_equal(e.msg[strlen(e.msg) - 1], '.');
    }
}

static void validation_errors_name_the_ring_line(void **state)
{
    static const char txt[] =
        "skerry-map 1\n"
        "boundary 4\n0 0\n100 0\n100 100\n0 100\n"
        "land 4\n"            /* line 7 */
        "10 10\n20 20\n20 10\n10 21\n";
    skerry_map_desc d;
    skerry_error e;
    sk_arena a;
    sk_map m;
    (void)state;
    assert_int_equal(parse(txt, strlen(txt), &d, &e, &a), SKERRY_OK);
    assert_int_equal(sk_map_build(&m, &a, &d, &e), SKERRY_E_MAP);
    assert_int_equal(e.line, 7);
    assert_string_equal(e.msg, "t.map: line 7: land ring 1: self-intersection between edges 0 and 2.");
}

static void parse_survives_every_allocation_failure(void **state)
{
    long k;
    skerry_status st = SKERRY_E_NOMEM;
    (void)state;
    for (k = 1; k < 10; k++) {
        sk_arena a;
        skerry_map_desc d;
        skerry_error e;
        sk_arena_init(&a, pool, sizeof pool);
        a.fail_at = k;
        st = sk_map_parse_text(&a, GOOD, sizeof GOOD - 1, "t.map", &d, &e);
        if (st == SKERRY_OK) break;
        assert_int_equal(st, SKERRY_E_NOMEM);
    }
    assert_int_equal(st, SKERRY_OK);
    assert_true(k > 1);
}

/* Every file in tests/corpus/: parsed (and, when it parses, built) without a crash.
   Files named bad_* must give an error; good_* must build. The parser gets an exact
   heap copy of the file, so reading past len shows up under ASan. */
static void corpus_replays_without_crash(void **state)
{
    DIR *dir = opendir("corpus");
    struct dirent *de;
    int nfiles = 0, nbad = 0, ngood = 0;
    (void)state;
    assert_non_null(dir);
    while ((de = readdir(dir)) != NULL) {
        char path[512];
        FILE *f;
        long n;
        char *buf;
        skerry_map_desc d;
        skerry_error e;
        sk_arena a;
        sk_map m;
        skerry_status st;
        if (de->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "corpus/%s", de->d_name);
        f = fopen(path, "rb");
        if (!f) continue;
        fseek(f, 0, SEEK_END);
        n = ftell(f);
        fseek(f, 0, SEEK_SET);
        buf = malloc(n > 0 ? (size_t)n : 1);
        assert_non_null(buf);
        assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
        fclose(f);
        st = parse(buf, (size_t)n, &d, &e, &a);
        if (st == SKERRY_OK) st = sk_map_build(&m, &a, &d, &e);
        if (st == SKERRY_OK) {
            sk_vec2 p = sk_v2(0.5, 0.5);
            (void)sk_map_in_water(&m, p);
        } else {
            assert_true(strlen(e.msg) > 0);
        }
        if (!strncmp(de->d_name, "bad_", 4)) {
            if (st == SKERRY_OK) print_error("%s: expected an error\n", path);
            assert_true(st != SKERRY_OK);
            nbad++;
        }
        if (!strncmp(de->d_name, "good_", 5)) {
            if (st != SKERRY_OK) print_error("%s: %s\n", path, e.msg);
            assert_int_equal(st, SKERRY_OK);
            ngood++;
        }
        free(buf);
        nfiles++;
    }
    closedir(dir);
    assert_true(nfiles >= 10);
    assert_true(nbad >= 5);
    assert_true(ngood >= 1);
}

/* Deterministic mutations of the good file: byte flips, truncations, insertions;
   the parser must never crash and must reach only OK or an error. */
static void mutated_inputs_never_crash(void **state)
{
    unsigned long long s = 42;
    int i, ok = 0, bad = 0;
    size_t n0 = sizeof GOOD - 1;
    static const char alphabet[] = "0123456789 .-+eE\n#\rlandholeboundaryorigin\0x\t";
    (void)state;
    for (i = 0; i < 20000; i++) {
        char *buf;
        size_t n = n0, k, j;
        skerry_map_desc d;
        skerry_error e;
        sk_arena a;
        sk_map m;
        skerry_status st;
        buf = malloc(n0 + 8);
        memcpy(buf, GOOD, n0);
        for (k = 0; k < 1 + (size_t)(i % 4); k++) {
            s ^= s << 13; s ^= s >> 7; s ^= s << 17;
            j = (size_t)(s % n);
            switch ((s >> 32) % 3) {
            case 0: buf[j] = alphabet[(s >> 40) % (sizeof alphabet - 1)]; break;
            case 1: n = j; break;                          /* truncate */
            default: if (n < n0 + 8) { memmove(buf + j + 1, buf + j, n - j); buf[j] = alphabet[(s >> 40) % (sizeof alphabet - 1)]; n++; }
            }
            if (n == 0) break;
        }
        st = parse(buf, n, &d, &e, &a);
        if (st == SKERRY_OK) st = sk_map_build(&m, &a, &d, &e);
        if (st == SKERRY_OK) ok++; else { bad++; assert_true(strlen(e.msg) > 0); }
        free(buf);
    }
    assert_true(ok > 0 && bad > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(good_file_is_read_exactly),
        cmocka_unit_test(each_bad_input_names_its_line_and_reason),
        cmocka_unit_test(validation_errors_name_the_ring_line),
        cmocka_unit_test(parse_survives_every_allocation_failure),
        cmocka_unit_test(corpus_replays_without_crash),
        cmocka_unit_test(mutated_inputs_never_crash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
