/* SPDX-License-Identifier: BSD-3-Clause */
/* libFuzzer target: bytes -> a syntactically valid skerry text map (so that the
   fuzzer spends its time on geometry, not on the parser) -> skerry_load_map_text ->
   when the map is accepted, the steps=2 plan of fuzz_common.h. Small integer
   coordinates make duplicates, collinear runs, touching and crossing rings common.

   Layout of the input: byte 0 picks the scale (1e-3 .. 1e4 m per unit), byte 1 the
   boundary (a rectangle, or a ring from the bytes when bit 7 is set), then rings:
   a header byte (bits 0-4: vertices - 3, bit 5: hole, bit 6: stop) and 2 signed
   bytes per vertex (north, east). The boundary rectangle is +-128 units.

   Set SKERRY_FUZZ_DUMP=path to write the generated text map there (to turn a crash
   into a .map reproducer for tests/corpus). */
#include <stdio.h>
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXTEXT 65536

typedef struct tbuf { char s[MAXTEXT]; size_t n; int full; } tbuf;

static void put(tbuf *b, const char *t)
{
    size_t k = strlen(t);
    if (b->n + k >= sizeof b->s) { b->full = 1; return; }
    memcpy(b->s + b->n, t, k);
    b->n += k;
}

static void put_pt(tbuf *b, double n, double e)
{
    char line[80];
    snprintf(line, sizeof line, "%.17g %.17g\n", n, e);
    put(b, line);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static tbuf b;
    static const double scales[8] = { 1e-3, 0.1, 1.0, 3.7, 10.0, 77.0, 1000.0, 1e4 };
    skerry_planner *p = fz_planner();
    skerry_error err;
    skerry_status st;
    size_t i = 2;
    double sc;
    int r;
    const char *dump;
    if (size < 2) return 0;
    sc = scales[data[0] & 7];
    b.n = 0; b.full = 0;
    put(&b, "skerry-map 1\n");
    if (data[1] & 0x80) {                  /* boundary from the bytes */
        int nv = 3 + (data[1] & 31), k;
        char h[32];
        snprintf(h, sizeof h, "boundary %d\n", nv);
        put(&b, h);
        for (k = 0; k < nv; k++, i += 2) {
            int n = i < size ? (int8_t)data[i] : 0, e = i + 1 < size ? (int8_t)data[i + 1] : 0;
            put_pt(&b, n * sc, e * sc);
        }
    } else {
        put(&b, "boundary 4\n");
        put_pt(&b, -128 * sc, -128 * sc); put_pt(&b, 128 * sc, -128 * sc);
        put_pt(&b, 128 * sc, 128 * sc);   put_pt(&b, -128 * sc, 128 * sc);
    }
    for (r = 0; r < 64 && i < size; r++) {
        int hdr = data[i++], nv = 3 + (hdr & 31), k;
        char h[32];
        if (hdr & 0x40) break;
        snprintf(h, sizeof h, "%s %d\n", (hdr & 0x20) ? "hole" : "land", nv);
        put(&b, h);
        for (k = 0; k < nv; k++, i += 2) {
            int n = i < size ? (int8_t)data[i] : 0, e = i + 1 < size ? (int8_t)data[i + 1] : 0;
            put_pt(&b, n * sc, e * sc);
        }
    }
    if (b.full) return 0;
    dump = getenv("SKERRY_FUZZ_DUMP");
    if (dump) {
        FILE *f = fopen(dump, "wb");
        if (f) { fwrite(b.s, 1, b.n, f); fclose(f); }
    }
    st = skerry_load_map_text(p, b.s, b.n, "fuzz.map", &err);
    if (st != SKERRY_OK) {
        if (st != SKERRY_E_MAP && st != SKERRY_E_CAPACITY && st != SKERRY_E_NOMEM
            && st != SKERRY_E_PARSE) abort();
        fz_check_error(&err, "fuzz.map");
        return 0;
    }
    /* seeded by the text, so that the dumped .map replays this exact run */
    (void)fz_plan(p, fz_hash((const uint8_t *)b.s, b.n), NULL);
    return 0;
}
